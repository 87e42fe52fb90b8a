// The gl backend's shadow maps against the CPU renderer's exact shadow rays (docs/occlusion.md):
// away from the edges of the shadows, every pixel within 1/255; the edge band — the pixels
// within kBand pixels of where the exact shadow begins or ends — is where a shadow map's texels
// and its filtering show, and is measured, not compared.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <span>

#include <shadelab/backend.h>
#include <shadelab/render.h>
#include <shadelab/shapes.h>

#include "gl_test_env.h"
#include "sphere_over_plane.h"

using namespace shadelab;

namespace {

// How far from a shadow's exact edge (in pixels of a 320 × 240 image) the comparison stops.
constexpr int kBand = 2;

Scene shadowScene(const Light& light, ShadingMode shading) {
    Scene s = test::sphereOverPlane(10.0f, 8);
    s.image = {320, 240, Rgb(0.02f, 0.03f, 0.05f)};
    s.camera.eye = {0.0f, 6.0f, 9.0f};
    s.camera.target = {0.0f, 0.8f, 0.0f};
    s.render.shading = shading;
    s.render.reflection = ReflectionModel::BlinnPhong;
    s.render.shadows = true;
    s.ambient = Rgb(0.1f);
    s.objects[0].material.kd = Rgb(0.7f, 0.65f, 0.6f);
    s.objects[1].material = *findMaterialPreset("ruby");
    s.lights = {light};
    return s;
}

struct Agreement {
    int compared = 0, band = 0, maxDiff = 0, maxBandDiff = 0;
};

// Compares gl with cpu on the pixels away from object outlines and from the exact shadow's edges.
Agreement compare(Renderer& gl, const Scene& shadowed) {
    IdBuffers ids;
    RenderOptions o;
    o.ids = &ids;
    const Image exact = renderCpu(shadowed, o);
    Scene lit = shadowed;
    lit.render.shadows = false;
    const Image unshadowed = renderCpu(lit, RenderOptions{});
    const Image maps = gl.render(shadowed);
    const int W = exact.width, H = exact.height;
    // Which lights are blocked at each pixel, one bit per light (an area light's samples each
    // their own, as point lights), from the exact renders: a pixel is in the edge band when a
    // pixel within kBand pixels is blocked from a different set of lights.
    std::vector<Light> single;
    for (const Light& l : shadowed.lights) {
        if (const auto* area = std::get_if<AreaLight>(&l)) {
            for (const PunctualLight& p : expandLights(std::span<const Light>(&l, 1))) {
                PointLight q;
                q.position = p.position;
                q.color = p.color;
                q.attenuation = area->attenuation;
                single.push_back(q);
            }
        } else {
            single.push_back(l);
        }
    }
    std::vector<std::uint64_t> shade(static_cast<std::size_t>(W) * H, 0);
    for (std::size_t k = 0; k < single.size() && k < 64; ++k) {
        Scene one = shadowed;
        one.lights = {single[k]};
        // Bright enough that being blocked changes the bytes wherever the light reaches at all
        // (in the scene itself a sample may add less than 1/255, but several add up).
        std::visit([](auto& l) { l.color = {Rgb(0.0f), Rgb(64.0f), Rgb(64.0f)}; }, one.lights[0]);
        const Image with = renderCpu(one, RenderOptions{});
        one.render.shadows = false;
        const Image without = renderCpu(one, RenderOptions{});
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x)
                if (std::memcmp(with.pixel(x, y), without.pixel(x, y), 3) != 0) shade[static_cast<std::size_t>(y) * W + x] |= 1ull << k;
    }
    Agreement a;
    for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * W + x;
            bool outline = false, edge = false;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) outline |= ids.object[i + dy * W + dx] != ids.object[i];
            for (int dy = -kBand; dy <= kBand && !edge; ++dy)
                for (int dx = -kBand; dx <= kBand && !edge; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < W && yy < H) edge |= shade[static_cast<std::size_t>(yy) * W + xx] != shade[i];
                }
            if (outline || ids.object[i] == IdBuffers::kNone) continue;
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(exact.pixel(x, y)[c]) - int(maps.pixel(x, y)[c])));
            if (edge) {
                ++a.band;
                a.maxBandDiff = std::max(a.maxBandDiff, d);
            } else {
                ++a.compared;
                a.maxDiff = std::max(a.maxDiff, d);
                if (d > 1) ADD_FAILURE() << "pixel " << x << "," << y << " differs by " << d << "/255";
            }
        }
    return a;
}

void check(Renderer& gl, const Scene& s, const std::string& label) {
    SCOPED_TRACE(label);
    const Agreement a = compare(gl, s);
    std::printf("[shadow maps] %-26s %6d pixels within 1/255 (max %d), %5d in the %d-pixel edge band (max %d/255)\n",
                label.c_str(), a.compared, a.maxDiff, a.band, kBand, a.maxBandDiff);
    EXPECT_GT(a.compared, 30000);
    EXPECT_LE(a.maxDiff, 1);
}

PointLight point() {
    PointLight p;
    p.position = {1.5f, 6.0f, 1.0f};
    p.color = {Rgb(0.05f), Rgb(0.9f), Rgb(1.0f)};
    return p;
}

TEST(ShadowMaps, PointLightMatchesCpu) {
    SHADELAB_GL_RENDERER_OR_SKIP(gl, "gl");
    for (ShadingMode m : {ShadingMode::Phong, ShadingMode::Gouraud, ShadingMode::Flat})
        check(*gl, shadowScene(point(), m), std::string("point, ") + std::string(toString(m)));
}

TEST(ShadowMaps, DirectionalAndSpotLightsMatchCpu) {
    SHADELAB_GL_RENDERER_OR_SKIP(gl, "gl");
    DirectionalLight d;
    d.direction = glm::normalize(Vec3(-0.5f, -1.0f, -0.3f));
    d.color = {Rgb(0.0f), Rgb(0.8f), Rgb(0.8f)};
    check(*gl, shadowScene(d, ShadingMode::Phong), "directional, phong");
    SpotLight sp;
    sp.position = {-2.0f, 6.0f, 2.0f};
    sp.direction = glm::normalize(Vec3(0.35f, -1.0f, -0.3f));
    sp.cutoff = 40.0f;
    sp.exponent = 2.0f;
    sp.color = {Rgb(0.0f), Rgb(1.0f, 0.9f, 0.8f), Rgb(1.0f)};
    check(*gl, shadowScene(sp, ShadingMode::Phong), "spot, phong");
}

// An area light's samples are point lights, each with its own map: the soft shadow is their sum.
TEST(ShadowMaps, AreaLightMatchesCpu) {
    SHADELAB_GL_RENDERER_OR_SKIP(gl, "gl");
    AreaLight a;
    a.position = {1.0f, 6.0f, 0.5f};
    a.edgeU = {2.0f, 0.0f, 0.0f};
    a.edgeV = {0.0f, 0.0f, 2.0f};
    a.samplesU = a.samplesV = 3;
    a.color = {Rgb(0.05f), Rgb(1.0f), Rgb(1.0f)};
    check(*gl, shadowScene(a, ShadingMode::Phong), "area 3x3, phong");
    a.shadows = false;
    check(*gl, shadowScene(a, ShadingMode::Phong), "area 3x3, phong, unshadowed");
}

// A light with "shadows": false casts none in gl either; the maps are rendered again only when a
// shadow-casting light or an object moves.
TEST(ShadowMaps, ExcludedLightsAndReuse) {
    SHADELAB_GL_RENDERER_OR_SKIP(gl, "gl");
    PointLight p = point();
    p.shadows = false;
    check(*gl, shadowScene(p, ShadingMode::Phong), "point, no shadows");
    Scene s = shadowScene(point(), ShadingMode::Phong);
    RenderStats st;
    gl->draw(s, &st);
    gl->draw(s, &st);
    EXPECT_EQ(st.shadowMapUpdates, 0u);  // nothing moved
    s.objects[1].material.kd = Rgb(0.0f, 1.0f, 0.0f);
    gl->draw(s, &st);
    EXPECT_EQ(st.shadowMapUpdates, 0u);  // a material is not in the maps
    s.objects[1].transform.translate.x = 0.5f;
    gl->draw(s, &st);
    EXPECT_EQ(st.shadowMapUpdates, 1u);  // the sphere moved
}

// Two point lights: moving one draws its six layers again and keeps the other's, and the frame is
// a fresh renderer's (the kept maps still show the other light's view); moving the sphere draws
// all twelve.
TEST(ShadowMaps, AMovedLightAloneIsDrawnAgain) {
    SHADELAB_GL_RENDERER_OR_SKIP(gl, "gl");
    Scene s = shadowScene(point(), ShadingMode::Phong);
    PointLight second = point();
    second.position = {-2.0f, 5.0f, -1.0f};
    s.lights.push_back(second);
    RenderStats st;
    gl->draw(s, &st);
    EXPECT_EQ(st.shadowLayersDrawn, 12u);
    std::get<PointLight>(s.lights[1]).position.x += 0.4f;
    Image kept;
    gl->render(s, kept, &st);
    EXPECT_EQ(st.shadowLayersDrawn, 6u);
    auto fresh = makeRenderer("gl", {});
    EXPECT_EQ(kept.rgb, fresh->render(s).rgb);
    s.objects[1].transform.translate.x = 0.3f;
    gl->draw(s, &st);
    EXPECT_EQ(st.shadowLayersDrawn, 12u);
}

}  // namespace
