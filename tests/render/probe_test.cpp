// The probe explains the arithmetic that coloured the pixel: its 8-bit value is the rendered
// pixel, exactly, for every shading mode × reflection model and every light type, and its
// terms add up to its sum. Plus one breakdown checked by hand.
#include <gtest/gtest.h>

#include <shadelab/names.h>
#include <shadelab/error.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/render.h>
#include <shadelab/shapes.h>
#include <shadelab/texture.h>

using namespace shadelab;

namespace {

Scene probeScene() {
    Scene s;
    s.image = {72, 54, Rgb(0.05f, 0.1f, 0.15f)};
    s.camera.eye = {0.4f, 1.3f, 3.6f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    PointLight p;
    p.position = {2, 2, 2};
    p.color = {Rgb(0.1f), Rgb(0.9f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.05f, 0.02f};
    DirectionalLight d;
    d.direction = {-1, -0.5f, -0.3f};
    d.color = {Rgb(0.0f), Rgb(0.4f), Rgb(0.5f)};
    SpotLight sp;
    sp.position = {0, 3, 0.5f};
    sp.direction = {0, -1, -0.2f};
    sp.cutoff = 30;
    sp.exponent = 4;
    sp.color = {Rgb(0.05f), Rgb(0.8f), Rgb(0.8f)};
    AreaLight a;
    a.position = {-1.5f, 2.0f, 1.0f};
    a.samplesU = a.samplesV = 2;
    a.color = {Rgb(0.1f), Rgb(0.6f), Rgb(0.6f)};
    s.lights = {p, d, sp, a};
    Object sphere;
    sphere.shape = "sphere";
    sphere.mesh = makeSphere(0.8f, 20, 10);
    sphere.material = *findMaterialPreset("gold");
    sphere.material.roughness = 0.4f;
    sphere.transform.translate = {-0.5f, 0.0f, 0.0f};
    Object cube;
    cube.shape = "cube";
    cube.mesh = makeCube(0.8f);
    cube.material = *findMaterialPreset("cyan_plastic");
    cube.transform = {{0.8f, -0.1f, 0.2f}, {10.0f, 40.0f, 0.0f}, {1.0f, 1.0f, 1.0f}};
    Object floor;
    floor.shape = "plane";
    floor.mesh = makePlane(8.0f, 2);
    floor.transform.translate.y = -0.8f;
    s.objects = {sphere, cube, floor};
    return s;
}

void expectTermsAddUp(const Evaluation& e) {
    Rgb I = e.emission + e.globalAmbient;  // the order shadePoint adds in
    for (const LightTerms& t : e.lights) I += t.ambient + t.diffuse + t.specular;
    EXPECT_EQ(I, e.sum);
}

}  // namespace

TEST(Probe, EqualsTheRenderedPixelForEveryModeAndModel) {
    // On every path: the probe with --simd X explains the image rendered with --simd X.
    std::vector<std::string> paths = simdTargets();
    paths.push_back("off");
    int probed = 0, hits = 0;
    for (const std::string& simd : paths)
    for (const auto& [mode, modeName] : names<ShadingMode>())
        for (const auto& [model, modelName] : names<ReflectionModel>())
            for (int variant : {0, 1, 2}) {  // one-sided; two-sided; two-sided and textured
                const bool twoSided = variant > 0;
                Scene s = probeScene();
                if (variant == 2) {
                    // A 4 × 4 texture of distinct colours, repeated 3 times over each object.
                    std::uint8_t px[4 * 4 * 3];
                    for (int i = 0; i < 48; ++i) px[i] = static_cast<std::uint8_t>((i * 97 + 31) % 256);
                    const auto tex = makeTexture("probe", 4, 4, 3, px);
                    for (Object& o : s.objects) {
                        o.texture = tex;
                        for (Vec2& uv : o.mesh.uvs) uv *= 3.0f;
                    }
                }
                s.render.shading = mode;
                s.render.reflection = model;
                s.render.twoSided = twoSided;
                s.render.cullBackfaces = !twoSided;
                s.render.flatSource = twoSided ? FlatSource::Provoking : FlatSource::Centroid;
                RenderOptions o;
                o.simd = simd;
                const Image img = renderCpu(s, o);
                for (int y = 1; y < s.image.height; y += 6)
                    for (int x = 2; x < s.image.width; x += 7) {
                        const ProbeResult r = probePixel(s, x, y, simd);
                        const std::uint8_t* px = img.pixel(x, y);
                        ASSERT_EQ(r.rgb8[0], px[0]) << simd << ": " << toString(mode) << " × " << toString(model) << " at " << x << "," << y;
                        ASSERT_EQ(r.rgb8[1], px[1]);
                        ASSERT_EQ(r.rgb8[2], px[2]);
                        for (const auto& e : r.evaluations) expectTermsAddUp(e);
                        if (r.hit) {
                            ++hits;
                            EXPECT_EQ(r.texture.has_value(), variant == 2);
                            EXPECT_EQ(r.evaluations.size(), mode == ShadingMode::Gouraud ? 3u : 1u);
                            EXPECT_EQ(r.evaluations[0].lights.size(), 3u + 4u);  // the area light as 2 × 2 samples
                            if (mode == ShadingMode::Gouraud && variant < 2) {
                                // The pixel's colour from the vertices the probe lit itself: Σ bᵢ·clamp(Iᵢ)
                                // (the renderer lights only the vertices its triangles use, after setup;
                                // one it skipped would show here as a colour of 0).
                                auto clamp01 = [](Rgb c) { return glm::clamp(c, Rgb(0.0f), Rgb(1.0f)); };
                                const Rgb expected = r.weights[0] * clamp01(r.evaluations[0].sum) +
                                                     r.weights[1] * clamp01(r.evaluations[1].sum) +
                                                     r.weights[2] * clamp01(r.evaluations[2].sum);
                                for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.color[c], expected[c], 2e-6f) << x << "," << y;
                            }
                        }
                        ++probed;
                    }
            }
    EXPECT_GT(hits, probed / 2);
}

TEST(Probe, MirroredObjectsAreProbedAsRendered) {
    // A scale of −1 on the sphere (x) and the cube (z): the probe finds the same triangles as
    // the renderer, front-facing where culling leaves only front faces, with their triangle
    // number in the object's fans (each face fanned from its first corner).
    for (bool twoSided : {false, true})
        for (const auto& [mode, modeName] : names<ShadingMode>()) {
            Scene s = probeScene();
            s.objects[0].transform.scale = {-1.0f, 1.0f, 1.0f};
            s.objects[1].transform.scale = {1.0f, 1.0f, -1.0f};
            s.render.shading = mode;
            s.render.twoSided = twoSided;
            s.render.cullBackfaces = !twoSided;
            const Image img = renderCpu(s, {});
            int hits = 0;
            for (int y = 1; y < s.image.height; y += 2)
                for (int x = 2; x < s.image.width; x += 3) {
                    const ProbeResult r = probePixel(s, x, y, "auto");
                    const std::uint8_t* px = img.pixel(x, y);
                    ASSERT_EQ(r.rgb8[0], px[0]) << toString(mode) << " at " << x << "," << y;
                    ASSERT_EQ(r.rgb8[1], px[1]);
                    ASSERT_EQ(r.rgb8[2], px[2]);
                    if (!r.hit || r.object == 2) continue;
                    ++hits;
                    if (!twoSided) {
                        EXPECT_TRUE(r.frontFacing) << x << "," << y;
                    }
                    // The outside is what is seen: the normal the pixel is lit with faces the viewer
                    // (a flat face's, exactly; Phong's interpolated one here too; Gouraud lights the
                    // vertices, whose normals may face away at the outline).
                    const SurfacePoint& at = r.evaluations.back().at;
                    if (mode != ShadingMode::Gouraud) {
                        EXPECT_GT(glm::dot(at.N, at.V), 0.0f) << toString(mode) << " at " << x << "," << y;
                    }
                    const Mesh& m = s.objects[static_cast<std::size_t>(r.object)].mesh;
                    std::uint32_t fan = 0;
                    for (std::uint32_t f = 0; f < r.face; ++f) fan += m.faceStart[f + 1] - m.faceStart[f] - 2;
                    EXPECT_GE(r.triangle, fan);
                    EXPECT_LT(r.triangle, fan + m.faceStart[r.face + 1] - m.faceStart[r.face] - 2);
                }
            EXPECT_GT(hits, 100) << toString(mode);
        }
}

TEST(Probe, HandCheckedBreakdown) {
    // Plane y = 0 seen from straight above; the centre pixel of a 101 × 101 image looks at
    // P = (0, 0, 0), N = (0, 1, 0), V = (0, 1, 0). Point light at (0, 4, 3): D = 5,
    // L = (0, 0.8, 0.6), N·L = 0.8; R = 2·0.8·N − L = (0, 0.8, −0.6), R·V = 0.8.
    // Attenuation [1, 0.1, 0.02]: f_att = 1/(1 + 0.5 + 0.5) = 0.5.
    // ka 0.1, kd 0.5, ks 1, n = 2, ke 0.01; light ia 1, id 1, is 1; A = 0.2:
    //   ambient  = 0.5·0.1·1     = 0.05
    //   diffuse  = 0.5·0.5·0.8   = 0.2
    //   specular = 0.5·1·0.8²    = 0.32
    //   I = 0.01 + 0.1·0.2 + 0.05 + 0.2 + 0.32 = 0.6 → round(153) = 153.
    Scene s;
    s.image = {101, 101, Rgb(0.0f)};
    s.camera.eye = {0, 5, 0};
    s.camera.up = {0, 0, -1};
    s.ambient = Rgb(0.2f);
    PointLight p;
    p.position = {0, 4, 3};
    p.color = {Rgb(1.0f), Rgb(1.0f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.1f, 0.02f};
    s.lights = {p};
    Object plane;
    plane.shape = "plane";
    plane.mesh = makePlane(4.0f, 1);
    plane.material = {Rgb(0.1f), Rgb(0.5f), Rgb(1.0f), Rgb(0.01f), 2.0f, 0.5f};
    s.objects = {plane};
    const ProbeResult r = probePixel(s, 50, 50);
    ASSERT_TRUE(r.hit);
    ASSERT_EQ(r.evaluations.size(), 1u);
    const Evaluation& e = r.evaluations[0];
    EXPECT_NEAR(e.at.N.y, 1.0f, 1e-6f);
    EXPECT_NEAR(e.at.V.y, 1.0f, 1e-6f);
    ASSERT_EQ(e.lights.size(), 1u);
    const LightTerms& t = e.lights[0];
    EXPECT_NEAR(t.inc.distance, 5.0f, 1e-5f);
    EXPECT_NEAR(t.inc.L.y, 0.8f, 1e-6f);
    EXPECT_NEAR(t.inc.L.z, 0.6f, 1e-6f);
    EXPECT_NEAR(t.inc.fAtt, 0.5f, 1e-6f);
    EXPECT_NEAR(t.NoL, 0.8f, 1e-6f);
    EXPECT_NEAR(t.R.z, -0.6f, 1e-6f);
    EXPECT_NEAR(t.RoV, 0.8f, 1e-6f);
    EXPECT_NEAR(t.ambient.r, 0.05f, 1e-6f);
    EXPECT_NEAR(t.diffuse.r, 0.2f, 1e-6f);
    EXPECT_NEAR(t.specular.r, 0.32f, 1e-6f);
    EXPECT_NEAR(e.emission.r, 0.01f, 1e-7f);
    EXPECT_NEAR(e.globalAmbient.r, 0.02f, 1e-7f);
    EXPECT_NEAR(r.color.r, 0.6f, 1e-6f);
    EXPECT_EQ(r.rgb8[0], 153);
    // The same numbers in the JSON, under the documented names (docs/probe.md).
    const auto j = probeToJson(r);
    EXPECT_EQ(j["pixel"], nlohmann::ordered_json::array({50, 50}));
    EXPECT_EQ(j["hit"], true);
    EXPECT_EQ(j["rgb8"][0], 153);
    EXPECT_NEAR(j["color"][0].get<double>(), 0.6, 1e-6);
    EXPECT_NEAR(j["lights"][0]["terms"]["specular"][0].get<double>(), 0.32, 1e-6);
    EXPECT_NEAR(j["lights"][0]["terms"]["f_att"].get<double>(), 0.5, 1e-6);
}

TEST(Probe, BackgroundAndOutside) {
    Scene s = probeScene();
    const ProbeResult r = probePixel(s, 0, 0);  // above the horizon: no surface
    EXPECT_FALSE(r.hit);
    EXPECT_EQ(r.rgb8[0], toByte(s.image.background.r, false));
    EXPECT_EQ(r.rgb8[2], toByte(s.image.background.b, false));
    EXPECT_THROW(probePixel(s, 72, 0), InputError);
    EXPECT_THROW(probePixel(s, 0, -1), InputError);
}

// ----- why the terms are what they are ----------------------------------------------------

namespace {

// One light's terms at P with normal N (Phong, a white material), and the light as shaded.
std::pair<PunctualLight, LightTerms> termsAt(const Light& light, Vec3 P, Vec3 N) {
    const std::vector<PunctualLight> ls = expandLights(std::span<const Light>(&light, 1));
    Material m;
    m.kd = Rgb(0.8f);
    m.ks = Rgb(0.5f);
    m.shininess = 20;
    const SurfacePoint s{P, N, glm::normalize(Vec3(0, 5, 5) - P)};
    return {ls[0], lightTerms(s, m, Reflection(ReflectionModel::Phong), ls[0], 0)};
}

}  // namespace

TEST(ProbeWhy, ASpotSaysItsAngleBesideItsCutoff) {
    // A spot 4 above the origin pointing down, the floor point (3, 0, 0): −L = (3, −4, 0)/5, so
    // −L·S = 4/5 and the angle is acos(0.8) = 36.87°.
    SpotLight sp;
    sp.position = {0, 4, 0};
    sp.direction = {0, -1, 0};
    sp.cutoff = 20;
    sp.color = {Rgb(0.0f), Rgb(1.0f), Rgb(1.0f)};
    auto [l, t] = termsAt(sp, {3, 0, 0}, {0, 1, 0});
    LightWhy w = explainLight(l, t);
    EXPECT_EQ(w.zero, LightWhy::Zero::OutsideCone);
    EXPECT_NEAR(w.spotAngle, 36.8699f, 1e-3f);
    EXPECT_NEAR(w.cutoff, 20.0f, 1e-3f);
    EXPECT_EQ(describe(w), "outside the cone: 36.9° from the spot axis, cutoff 20° (f_spot = 0: no ambient, diffuse or specular)");
    // A 40° cone holds it: lit, and the angle is still said.
    sp.cutoff = 40;
    std::tie(l, t) = termsAt(sp, {3, 0, 0}, {0, 1, 0});
    w = explainLight(l, t);
    EXPECT_EQ(w.zero, LightWhy::Zero::None);
    EXPECT_EQ(describe(w), "inside the cone: 36.9° from the spot axis, cutoff 40°");
    EXPECT_EQ(nameOf(w.zero), "lit");
}

TEST(ProbeWhy, FacingAwayAndFaintAreNamed) {
    // A point light below a floor that faces up: N·L = −1.
    PointLight below;
    below.position = {0, -2, 0};
    below.color = {Rgb(0.0f), Rgb(1.0f), Rgb(1.0f)};
    auto [l, t] = termsAt(below, {0, 0, 0}, {0, 1, 0});
    EXPECT_EQ(explainLight(l, t).zero, LightWhy::Zero::FacingAway);
    EXPECT_EQ(describe(explainLight(l, t)), "facing away (N·L ≤ 0): no diffuse, no specular");
    // 3 above with attenuation c = 100: f_att = 1/(1 + 900) = 0.00111; Kd·Id·N·L = 0.8 · 0.00111
    // = 0.00089 < 1/255 = 0.0039, and the specular term is at most 0.5 · 0.00111.
    PointLight dim;
    dim.position = {0, 3, 0};
    dim.color = {Rgb(0.0f), Rgb(1.0f), Rgb(1.0f)};
    dim.attenuation = {1, 0, 100};
    std::tie(l, t) = termsAt(dim, {0, 0, 0}, {0, 1, 0});
    const LightWhy w = explainLight(l, t);
    EXPECT_EQ(w.zero, LightWhy::Zero::Faint);
    EXPECT_NEAR(w.attenuation, 1.0f / 901.0f, 1e-6f);
    EXPECT_EQ(describe(w), "attenuated to f_att·f_spot = 0.00111: its diffuse and specular terms are below 1/255");
    // c = 1: f_att = 1/10, diffuse 0.08: lit, nothing to say.
    dim.attenuation = {1, 0, 1};
    std::tie(l, t) = termsAt(dim, {0, 0, 0}, {0, 1, 0});
    EXPECT_EQ(explainLight(l, t).zero, LightWhy::Zero::None);
    EXPECT_EQ(describe(explainLight(l, t)), "");
}

TEST(ProbeWhy, TheDominantTermIsTheLargestShareOfI) {
    // An object lit by emission alone: Ke = 0.5, nothing else. The dominant term is Ke, 100 %.
    Scene s;
    s.image = {32, 32, Rgb(0.0f)};
    s.ambient = Rgb(0.0f);
    Object o;
    o.shape = "sphere";
    o.mesh = makeSphere(1.0f, 24, 12);
    o.material.ke = Rgb(0.5f);
    o.material.ka = o.material.kd = Rgb(0.0f);
    s.objects.push_back(o);
    ProbeResult r = probePixel(s, 16, 16);
    ASSERT_TRUE(r.hit);
    DominantTerm d = dominantTerm(r);
    EXPECT_EQ(d.kind, DominantTerm::Kind::Emission);
    EXPECT_FLOAT_EQ(d.share, 1.0f);
    EXPECT_EQ(describe(d), "the emission Ke alone (all of I)");  // not "mostly": it is all there is
    // Nothing at all: black.
    s.objects[0].material.ke = Rgb(0.0f);
    EXPECT_EQ(describe(dominantTerm(probePixel(s, 16, 16))), "black: every term is 0");
    // The probe scene's pixels, each mode: the share is the term's channels over I's, computed
    // here from the result's own terms.
    const Scene ps = probeScene();
    for (ShadingMode mode : {ShadingMode::Phong, ShadingMode::Flat, ShadingMode::Gouraud}) {
        Scene m = ps;
        m.render.shading = mode;
        r = probePixel(m, 36, 27);
        ASSERT_TRUE(r.hit);
        d = dominantTerm(r);
        ASSERT_NE(d.kind, DominantTerm::Kind::None);
        double part = 0, total = 0;
        for (std::size_t e = 0; e < r.evaluations.size(); ++e) {
            const Evaluation& ev = r.evaluations[e];
            const double w = mode == ShadingMode::Gouraud ? r.weights[static_cast<int>(e)] : 1.0;
            auto sum = [](Rgb c) { return double(c.r) + c.g + c.b; };
            total += w * (sum(ev.emission) + sum(ev.globalAmbient));
            for (const LightTerms& t : ev.lights) total += w * (sum(t.ambient) + sum(t.diffuse) + sum(t.specular));
            if (d.light >= 0) {
                const LightTerms& t = ev.lights[static_cast<std::size_t>(d.light)];
                part += w * sum(d.kind == DominantTerm::Kind::Diffuse ? t.diffuse
                                : d.kind == DominantTerm::Kind::Specular ? t.specular : t.ambient);
            }
        }
        if (d.light >= 0) {
            EXPECT_NEAR(d.share, part / total, 1e-5) << static_cast<int>(mode);
        }
        EXPECT_GT(d.share, 0.0f);
        EXPECT_LE(d.share, 1.0f);
    }
}
