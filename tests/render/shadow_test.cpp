// The local model with shadows (render.shadows): a light's diffuse and specular terms count only
// where the segment from the point to it is unoccluded; its ambient term stays. Checked on the
// pixels against the analytic shadow of a sphere, on both arithmetic paths, and by the probe.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include <functional>

#include <shadelab/error.h>
#include <shadelab/probe.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>
#include <shadelab/shapes.h>

#include "sphere_over_plane.h"

using namespace shadelab;

namespace {

// A unit sphere (64 × 32) 2 above a 20-wide plane, a point light 5 above the plane, seen from
// above and in front; Lambert, so a lit plane pixel differs from a shadowed one by its diffuse
// term alone.
Scene sphereOverPlane(ShadingMode shading = ShadingMode::Phong) {
    Scene s = test::sphereOverPlane(20.0f, 40);
    s.image = {240, 180, Rgb(0.0f)};
    s.camera.eye = {0, 9, 7};
    s.camera.target = {0, 0, 0};
    s.camera.fovY = 40;
    s.render.shading = shading;
    s.render.reflection = ReflectionModel::Lambert;
    s.render.shadows = true;
    s.ambient = Rgb(0.1f);
    s.objects[0].material.kd = Rgb(0.8f);
    PointLight l;
    l.position = {0, 5, 0};
    l.color.ia = Rgb(0.05f);
    l.color.id = Rgb(1.0f);
    s.lights.push_back(l);
    return s;
}

// Where the camera ray through the centre of pixel (x, y) meets the plane y = 0.
Vec3 onPlane(const Scene& s, int x, int y) {
    const Mat4 inv = glm::inverse(projectionMatrix(s.camera, float(s.image.width) / float(s.image.height)) * viewMatrix(s.camera));
    const float nx = 2.0f * (float(x) + 0.5f) / float(s.image.width) - 1.0f, ny = 1.0f - 2.0f * (float(y) + 0.5f) / float(s.image.height);
    const Vec4 a = inv * Vec4(nx, ny, -1, 1), b = inv * Vec4(nx, ny, 1, 1);
    const Vec3 p = Vec3(a) / a.w, q = Vec3(b) / b.w;
    return p + (q - p) * (p.y / (p.y - q.y));
}

// The pixel that shows the plane right under the sphere (in its shadow), or (−1, −1).
std::pair<int, int> underTheSphere(const Scene& s) {
    for (int y = 0; y < s.image.height; ++y)
        for (int x = 0; x < s.image.width; ++x)
            if (glm::length(onPlane(s, x, y)) < 0.05f) return {x, y};
    return {-1, -1};
}

using test::distanceToSegment;

}  // namespace

// Every plane pixel whose segment to the light passes within 0.99 of the sphere's centre is the
// ambient-only pixel (the light's Id = 0), byte for byte; every one farther than 1.001 is the
// unshadowed pixel. On the reference and the SIMD path alike.
TEST(Shadows, ThePlaneShowsTheSpheresAnalyticShadow) {
    for (const std::string simd : {"off", "auto"}) {
        SCOPED_TRACE(simd);
        const Scene s = sphereOverPlane();
        Scene unshadowed = s, ambientOnly = s;
        unshadowed.render.shadows = false;
        ambientOnly.render.shadows = false;
        std::get<PointLight>(ambientOnly.lights[0]).color.id = Rgb(0.0f);
        IdBuffers ids;
        RenderOptions o;
        o.simd = simd;
        const Image plain = renderCpu(unshadowed, o), dark = renderCpu(ambientOnly, o);
        o.ids = &ids;
        const Image img = renderCpu(s, o);
        int shadowed = 0, lit = 0;
        for (int y = 0; y < s.image.height; ++y)
            for (int x = 0; x < s.image.width; ++x) {
                if (ids.object[static_cast<std::size_t>(y) * s.image.width + x] != 0) continue;  // the plane's pixels
                const float d = distanceToSegment({0, 2, 0}, onPlane(s, x, y), {0, 5, 0});
                const Image* expected = d < 0.99f ? &dark : d > 1.001f ? &plain : nullptr;
                if (!expected) continue;  // the band where the tessellated sphere is not the analytic one
                (expected == &dark ? shadowed : lit)++;
                for (int c = 0; c < 3; ++c)
                    ASSERT_EQ(img.pixel(x, y)[c], expected->pixel(x, y)[c]) << x << "," << y << (expected == &dark ? " in" : " out of")
                                                                           << " the shadow";
            }
        EXPECT_GT(shadowed, 1000);
        EXPECT_GT(lit, 10000);
    }
}

// A light with "shadows": false lights everything, as without shadows.
TEST(Shadows, ALightCanBeLeftOut) {
    Scene s = sphereOverPlane();
    std::get<PointLight>(s.lights[0]).shadows = false;
    Scene plain = s;
    plain.render.shadows = false;
    EXPECT_EQ(renderCpu(s, {}).rgb, renderCpu(plain, {}).rgb);
}

// Every shading mode: the SIMD path within 1/255 of the reference, the same bytes for 1 and 2
// threads, and the probe equal to the pixel — with its terms saying which light was blocked.
TEST(Shadows, FastPathThreadsAndProbeAgree) {
    for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
        SCOPED_TRACE(std::string(toString(mode)));
        const Scene s = sphereOverPlane(mode);
        RenderOptions ref, one, two;
        ref.simd = "off";
        one.threads = 1;
        two.threads = 2;
        const Image a = renderCpu(s, ref), b = renderCpu(s, one), c = renderCpu(s, two);
        EXPECT_EQ(b.rgb, c.rgb);
        int worst = 0;
        for (std::size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
        EXPECT_LE(worst, 1);
        // The plane right under the sphere is in its shadow: find its pixel, probe it.
        const auto [px, py] = underTheSphere(s);
        ASSERT_GE(px, 0);
        const ProbeResult r = probePixel(s, px, py);
        ASSERT_TRUE(r.hit);
        EXPECT_TRUE(r.shadows);
        EXPECT_EQ(r.object, 0);
        for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(r.rgb8[ch], b.pixel(px, py)[ch]);
        for (const Evaluation& e : r.evaluations) {
            ASSERT_EQ(e.lights.size(), 1u);
            if (mode == ShadingMode::Phong) {
                EXPECT_TRUE(e.lights[0].shadowed);
            }
            if (e.lights[0].shadowed) {
                EXPECT_EQ(e.lights[0].diffuse, Rgb(0.0f));
            }
        }
    }
}

// The sphere mirrored along x is the same sphere (its vertices within rounding of their mirror
// images): with shadows on, each pixel of it is what it is unmirrored. (Its faces' planes face
// out: read inside out, the convex-body test would call the lit side blocked, ambient alone.)
TEST(Shadows, AMirroredBodyIsLitAsItself) {
    const Scene s = sphereOverPlane(ShadingMode::Phong);
    Scene mirrored = s;
    mirrored.objects[1].transform.scale = {-1.0f, 1.0f, 1.0f};
    IdBuffers ids;
    RenderOptions o;
    o.ids = &ids;
    const Image a = renderCpu(s, o);
    const Image b = renderCpu(mirrored, {});
    int onSphere = 0, differ = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            if (ids.object[static_cast<std::size_t>(y) * a.width + x] != 1) continue;
            ++onSphere;
            bool same = true;
            for (int c = 0; c < 3; ++c) same = same && std::abs(int(a.pixel(x, y)[c]) - int(b.pixel(x, y)[c])) <= 1;
            differ += !same;
        }
    EXPECT_GT(onSphere, 2000);
    EXPECT_LE(differ, onSphere / 200) << onSphere << " sphere pixels";  // its outline's pixels at most
    // Its top, straight under the light, is lit on both (the probe agrees).
    int top = 0;
    while (top < a.height && ids.object[static_cast<std::size_t>(top) * a.width + a.width / 2] != 1) ++top;
    const ProbeResult r = probePixel(mirrored, a.width / 2, top + 3);
    ASSERT_TRUE(r.hit);
    EXPECT_EQ(r.object, 1);
    EXPECT_FALSE(r.evaluations[0].lights[0].shadowed);
}

TEST(Shadows, SceneFileKeys) {
    const Scene s = parseScene(R"({"render": {"shadows": true}, "lights": [{"type": "spot", "shadows": false}, {"type": "point"}]})",
                               "s.json", ".");
    EXPECT_TRUE(s.render.shadows);
    EXPECT_FALSE(std::get<SpotLight>(s.lights[0]).shadows);
    EXPECT_TRUE(std::get<PointLight>(s.lights[1]).shadows);
    EXPECT_THROW(parseScene(R"({"render": {"shadows": "yes"}})", "s.json", "."), InputError);
}

// A renderer keeps its BVH between frames while the geometry is unchanged; a moved object is
// seen at once (each frame equals a fresh renderer's).
TEST(Shadows, AKeptRendererFollowsTheGeometry) {
    Scene s = sphereOverPlane();
    CpuRenderer kept;
    Image img;
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
    s.objects[1].transform.translate.x = 1.5f;  // the sphere moves: its shadow too
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
    s.objects[0].material.kd = Rgb(0.5f);  // a material edit: the same BVH
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
    s.objects.pop_back();  // no sphere: no shadow
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
}

// A kept renderer replays the last frame's shadow answers while nothing they depend on changed,
// and asks again when something did: after every edit below, on the reference and the SIMD
// path, its image is a fresh renderer's, byte for byte — the edits that replay (materials,
// reflection models, colours, attenuation, encoding) and those that must not (a light moved, the
// camera, a shading method, an object's shading, two-sided lighting, the size).
TEST(Shadows, AKeptRendererReplaysShadowAnswersOnlyWhileTheyHold) {
    for (const std::string simd : {"off", "auto"}) {
        SCOPED_TRACE(simd);
        RenderOptions o;
        o.simd = simd;
        o.threads = 2;
        Scene s = sphereOverPlane();
        s.lights.push_back(DirectionalLight{});
        std::get<DirectionalLight>(s.lights[1]).direction = Vec3(0.3f, -1.0f, -0.2f);
        // From farther, so that the plane's and the sphere's edges meet the background in tiles
        // (lanes of a tile no surface covers must ask nothing).
        s.camera.eye = s.camera.target + 3.0f * (s.camera.eye - s.camera.target);
        CpuRenderer kept(o);
        Image img;
        kept.render(s, img);
        EXPECT_EQ(img.rgb, renderCpu(s, o).rgb);
        const std::vector<std::pair<const char*, std::function<void(Scene&)>>> edits = {
            {"a material", [](Scene& x) { x.objects[0].material.kd = Rgb(0.2f, 0.6f, 0.3f); }},
            {"shininess", [](Scene& x) { x.objects[1].material.shininess = 5.0f; }},
            {"a reflection model", [](Scene& x) { x.render.reflection = ReflectionModel::CookTorrance; }},
            {"a light's colour", [](Scene& x) { std::get<PointLight>(x.lights[0]).color.id = Rgb(0.4f); }},
            {"attenuation", [](Scene& x) { std::get<PointLight>(x.lights[0]).attenuation = {1.0f, 0.2f, 0.0f}; }},
            {"the encoding", [](Scene& x) { x.render.encoding = Encoding::Srgb; }},
            {"a light moved", [](Scene& x) { std::get<PointLight>(x.lights[0]).position.x += 0.7f; }},
            {"a light's direction", [](Scene& x) { std::get<DirectionalLight>(x.lights[1]).direction = Vec3(-0.4f, -1.0f, 0.1f); }},
            {"a light that casts none", [](Scene& x) { std::get<DirectionalLight>(x.lights[1]).shadows = false; }},
            {"the camera", [](Scene& x) { x.camera.eye.x += 0.3f; }},
            {"gouraud", [](Scene& x) { x.render.shading = ShadingMode::Gouraud; }},
            {"an object's flat shading", [](Scene& x) { x.objects[1].shading = ShadingMode::Flat; }},
            {"two-sided", [](Scene& x) { x.render.twoSided = !x.render.twoSided; }},
            {"the size", [](Scene& x) { x.image.width -= 16; }},
            {"the sphere moved", [](Scene& x) { x.objects[1].transform.translate.y += 0.2f; }},
        };
        for (const auto& [what, edit] : edits) {
            SCOPED_TRACE(what);
            edit(s);
            kept.render(s, img);
            ASSERT_EQ(img.rgb, renderCpu(s, o).rgb);
        }
        // Per light: moving the point light asks its queries again and replays the directional
        // light's (fewer asked than by a fresh renderer, which asks both; none when nothing moved).
        // Phong pixels: the tile stage's queries (Gouraud and flat light vertices and faces
        // before it, unlogged).
        s.render.shading = ShadingMode::Phong;
        s.objects[1].shading.reset();
        std::get<DirectionalLight>(s.lights[1]).shadows = true;
        kept.render(s, img);
        RenderStats all, moved, none;
        CpuRenderer(o).render(s, img, &all);
        kept.render(s, img, &none);
        EXPECT_EQ(none.shadowQueries, 0u);
        std::get<PointLight>(s.lights[0]).position.z += 0.5f;
        kept.render(s, img, &moved);
        ASSERT_EQ(img.rgb, renderCpu(s, o).rgb);
        EXPECT_GT(moved.shadowQueries, 0u);
        EXPECT_LT(moved.shadowQueries, all.shadowQueries);
        std::printf("[replay] %s: a fresh frame asks %llu shadow queries, the point light moved %llu\n", simd.c_str(),
                    static_cast<unsigned long long>(all.shadowQueries), static_cast<unsigned long long>(moved.shadowQueries));
    }
}

// A cancelled frame (RenderOptions::cancel set: the viewer's stale work) throws Cancelled and
// leaves nothing behind: the kept renderer's next frame is a fresh renderer's — also where the
// cancelled frame was recording shadow answers (a light moved) and the next one, a material
// edit, could otherwise replay that frame's empty logs — and a replaying frame cancelled keeps
// its answers.
TEST(Shadows, ACancelledFrameLeavesTheNextWhole) {
    std::atomic<bool> cancel{false};
    RenderOptions o;
    o.cancel = &cancel;
    Scene s = sphereOverPlane();
    CpuRenderer kept(o);
    Image img;
    kept.render(s, img);
    std::get<PointLight>(s.lights[0]).position.x += 0.7f;  // the shadow answers change
    cancel = true;
    EXPECT_THROW(kept.render(s, img), Cancelled);
    cancel = false;
    s.objects[0].material.kd = Rgb(0.3f, 0.5f, 0.7f);  // visibility as in the cancelled frame
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
    s.objects[0].material.kd = Rgb(0.6f, 0.2f, 0.2f);
    cancel = true;
    EXPECT_THROW(kept.render(s, img), Cancelled);  // replaying
    cancel = false;
    kept.render(s, img);
    EXPECT_EQ(img.rgb, renderCpu(s, {}).rgb);
}

// The probe names what blocks a light: the sphere, for the plane under it.
TEST(Shadows, TheProbeNamesTheOccluder) {
    const Scene s = sphereOverPlane();
    const auto [px, py] = underTheSphere(s);
    ASSERT_GE(px, 0);
    const ProbeResult r = probePixel(s, px, py);
    ASSERT_EQ(r.evaluations.size(), 1u);
    ASSERT_TRUE(r.evaluations[0].lights[0].shadowed);
    EXPECT_EQ(r.evaluations[0].lights[0].occluder, 1);  // objects[1], the sphere
}

// Progressive refinement (partialLights): an area light's samples taken in parts. The order is
// the grid's, each sample once; on an 8 × 8 grid the first 4 are every 4th cell each way (from
// the centre cell (4, 4): cells (4,4), (0,0), (0,4), (4,0) — indices 36, 0, 32, 4 in some order)
// and the first 16 every 2nd.
TEST(Refinement, TheSampleOrderIsEveryCellOnceCoarseLatticesFirst) {
    for (auto [nu, nv] : {std::pair{8, 8}, std::pair{4, 4}, std::pair{5, 3}, std::pair{1, 6}}) {
        std::vector<int> order = areaSampleOrder(nu, nv);
        ASSERT_EQ(order.size(), std::size_t(nu * nv));
        EXPECT_EQ(order[0], (nv / 2) * nu + nu / 2) << "the centre cell first";
        std::sort(order.begin(), order.end());
        for (int k = 0; k < nu * nv; ++k) EXPECT_EQ(order[std::size_t(k)], k);
    }
    const std::vector<int> o = areaSampleOrder(8, 8);
    std::vector<int> first4(o.begin(), o.begin() + 4);
    std::sort(first4.begin(), first4.end());
    EXPECT_EQ(first4, (std::vector<int>{0, 4, 32, 36}));
    for (int k = 0; k < 16; ++k) {
        EXPECT_EQ(o[std::size_t(k)] % 2, 0) << "i even";
        EXPECT_EQ((o[std::size_t(k)] / 8) % 2, 0) << "j even";
    }
}

// The parts tile the samples: over parts [0, 1), [1, 2), [2, 4), [4, 16) of 16 a 4 × 4 area
// light's points are its expansion's, each once, and each part's points carry its whole colour
// between them (1 part: 1 point of Id; [4, 16): 12 points of Id/12). Other lights stay.
TEST(Refinement, PartsTileTheSamplesEachCarryingTheWholeLight) {
    AreaLight a;
    a.position = {0, 4, 0};
    a.edgeU = {2, 0, 0};
    a.edgeV = {0, 0, 1};
    a.color.id = Rgb(0.6f, 0.3f, 0.9f);
    a.cosine = true;
    const std::vector<Light> lights = {PointLight{}, a};
    ASSERT_EQ(refinementChunks(lights), 16);
    EXPECT_EQ(refinementChunks(std::vector<Light>{PointLight{}}), 1) << "nothing to refine";
    std::vector<Vec3> seen;
    for (auto [first, last] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 4}, std::pair{4, 16}}) {
        const std::vector<Light> part = partialLights(lights, first, last, 16);
        ASSERT_EQ(part.size(), std::size_t(1 + last - first));
        EXPECT_TRUE(std::holds_alternative<PointLight>(part[0]));
        Rgb sum(0.0f);
        for (std::size_t k = 1; k < part.size(); ++k) {
            const SpotLight& s = std::get<SpotLight>(part[k]);  // cosine: a spot of cutoff 90°, exponent 1
            EXPECT_EQ(s.cutoff, 90.0f);
            EXPECT_EQ(s.exponent, 1.0f);
            sum += s.color.id;
            seen.push_back(s.position);
        }
        EXPECT_NEAR(sum.r, 0.6f, 1e-6f);
        EXPECT_NEAR(sum.b, 0.9f, 1e-6f);
    }
    std::vector<Vec3> all;
    for (const PunctualLight& p : expandLights(std::vector<Light>{a})) all.push_back(p.position);
    const auto less = [](Vec3 p, Vec3 q) { return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z); };
    std::sort(seen.begin(), seen.end(), less);
    std::sort(all.begin(), all.end(), less);
    EXPECT_EQ(seen, all);
}

// Unbiased: the 16 one-part images of a plane and sphere under a 4 × 4 area light with shadows
// (its soft shadow's penumbra made of 16 hard shadows), averaged before encoding, are the full
// image within 1/255 at every pixel (linear encoding, nothing near clamping; each image rounds
// within ½ LSB, so their mean and the full one are within 1 LSB). One part alone is not.
TEST(Refinement, TheMeanOfThePartsIsTheFullImage) {
    Scene s = sphereOverPlane();
    AreaLight a;
    a.position = {0.5f, 5, 0};
    a.edgeU = {3, 0, 0};
    a.edgeV = {0, 0, 3};
    a.color.ia = Rgb(0.05f);
    a.color.id = Rgb(0.6f);
    s.lights = {a};
    const int chunks = refinementChunks(s.lights);
    ASSERT_EQ(chunks, 16);
    const Image full = renderCpu(s, {});
    std::vector<double> mean(full.rgb.size(), 0.0);
    int worstSingle = 0;
    for (int c = 0; c < chunks; ++c) {
        Scene part = s;
        part.lights = partialLights(s.lights, c, c + 1, chunks);
        const Image img = renderCpu(part, {});
        for (std::size_t i = 0; i < mean.size(); ++i) {
            mean[i] += img.rgb[i] / double(chunks);
            if (c == 0) worstSingle = std::max(worstSingle, std::abs(int(img.rgb[i]) - int(full.rgb[i])));
        }
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < mean.size(); ++i) {
        ASSERT_LT(full.rgb[i], 250) << "nothing clamps";
        worst = std::max(worst, std::abs(mean[i] - full.rgb[i]));
    }
    EXPECT_LE(worst, 1.0 + 1e-9);
    EXPECT_GT(worstSingle, 20) << "one part alone shows 1 of the 16 hard shadows";
}
