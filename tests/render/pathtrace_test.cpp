// The path tracer (pathtrace.h) against answers known in closed form: the radiance inside a
// closed emitting sphere, the irradiance of a parallelogram light (Lambert's polygon formula),
// the local model itself where the two must agree (direct light from delta lights), and the
// 1/√N fall of its error. Plus determinism: any thread count, the same image.
#include <gtest/gtest.h>

#include <atomic>

#include <cmath>
#include <cstring>
#include <iostream>
#include <vector>

#include <shadelab/pathtrace.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>
#include <shadelab/shade.h>
#include <shadelab/shapes.h>

#include "sphere_over_plane.h"

namespace shadelab {
namespace {

Material lambert(Rgb kd, Rgb ke = Rgb(0.0f)) {
    Material m;
    m.ka = Rgb(0.0f);
    m.kd = kd;
    m.ks = Rgb(0.0f);
    m.ke = ke;
    return m;
}

// A camera at the centre of a closed sphere of albedo ρ emitting E sees, along every ray, the
// emission plus one bounce's worth of the same radiance: L = E + ρL, so L = E/(1 − ρ).
// E = 0.2, ρ = 0.6: L = 0.2/0.4 = 0.5.
TEST(PathTrace, ClosedSphereRadianceIsEmissionOverOneMinusAlbedo) {
    Scene s;
    s.image = {32, 32, Rgb(0.0f)};
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.fovY = 90.0f;
    s.camera.nearPlane = 0.01f;
    s.ambient = Rgb(0.0f);
    s.render.reflection = ReflectionModel::Lambert;
    Object ball;
    ball.shape = "sphere";
    ball.mesh = makeSphere(2.0f, 48, 24);
    ball.material = lambert(Rgb(0.6f), Rgb(0.2f));
    s.objects.push_back(ball);
    PathTraceSettings ps;
    ps.samples = 64;
    ps.maxDepth = 200;  // ρ^200: nothing left; Russian roulette ends the paths long before
    const LinearImage img = pathTrace(s, ps);
    double sum = 0, sum2 = 0;
    const std::size_t n = img.rgb.size();
    for (float v : img.rgb) {
        sum += v;
        sum2 += static_cast<double>(v) * v;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean), se = sd / std::sqrt(static_cast<double>(n));
    std::cout << "closed sphere: mean " << mean << " (expected 0.5), standard error " << se << ", relative error "
              << std::abs(mean - 0.5) / 0.5 << " at " << ps.samples << " spp\n";
    RecordProperty("closed_sphere_mean", std::to_string(mean));
    RecordProperty("closed_sphere_standard_error", std::to_string(se));
    EXPECT_NEAR(mean, 0.5, 0.005);  // within 1 %
    EXPECT_NEAR(mean, 0.5, 5.0 * se + 1e-4);
}

// Irradiance at x from a parallelogram emitting radiance Le (Lambert's polygon formula):
// E = Le · ½ Σ_i γ_i (n · (v_i × v_{i+1}) / |v_i × v_{i+1}|), v_i the vectors from x to the
// corners in order, γ_i the angle between v_i and v_{i+1}, n the receiver's normal.
double polygonIrradianceFactor(Vec3 x, Vec3 n, const std::vector<Vec3>& corners) {
    double sum = 0;
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const glm::dvec3 a = glm::dvec3(corners[i] - x), b = glm::dvec3(corners[(i + 1) % corners.size()] - x);
        const glm::dvec3 c = glm::cross(a, b);
        const double gamma = std::acos(glm::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
        sum += gamma * glm::dot(glm::dvec3(n), glm::normalize(c));
    }
    return std::abs(0.5 * sum);
}

// The floor y = 0 (Lambert, Kd = 1) under a 2 × 1.5 light at height 2 facing down, seen from
// straight above through the (invisible) light.
struct AreaScene {
    Scene scene;
    AreaLight light;
    AreaScene(int samplesU, int samplesV) {
        scene.image = {24, 24, Rgb(0.0f)};
        scene.camera.eye = {0.3f, 6.0f, 0.2f};
        scene.camera.target = {0.3f, 0.0f, 0.2f};
        scene.camera.up = {0, 0, -1};
        scene.camera.fovY = 40.0f;
        scene.ambient = Rgb(0.0f);
        scene.render.reflection = ReflectionModel::Lambert;
        Object floor;
        floor.shape = "plane";
        floor.mesh = makePlane(20.0f, 1);
        floor.material = lambert(Rgb(1.0f));
        scene.objects.push_back(floor);
        light.position = {0.5f, 2.0f, 0.3f};
        light.edgeU = {2.0f, 0.0f, 0.0f};
        light.edgeV = {0.0f, 0.0f, 1.5f};  // edge_u × edge_v = (0, −3, 0): it faces down
        light.samplesU = samplesU;
        light.samplesV = samplesV;
        light.color.id = Rgb(1.5f);
        light.attenuation = {0.0f, 0.0f, 1.0f};  // the inverse-square law, for the local model
        light.cosine = true;
        light.visible = false;
        scene.lights = {light};
    }
    std::vector<Vec3> corners() const {
        const Vec3 c = light.position - 0.5f * light.edgeU - 0.5f * light.edgeV;
        return {c, c + light.edgeU, c + light.edgeU + light.edgeV, c + light.edgeV};
    }
    // Kd/π · Le · factor, Le = π·Id/A: Kd·Id·factor/A.
    double closedForm(Vec3 x) const {
        return 1.0 * 1.5 * polygonIrradianceFactor(x, {0, 1, 0}, corners()) / 3.0;
    }
};

// Where the camera's ray through pixel (x, y)'s centre meets the floor.
Vec3 floorPoint(const Scene& s, int x, int y) {
    const Camera& c = s.camera;
    const Vec3 f = glm::normalize(c.target - c.eye), r = glm::normalize(glm::cross(f, c.up)), u = glm::cross(r, f);
    const float t = std::tan(glm::radians(c.fovY) * 0.5f);
    const float aspect = static_cast<float>(s.image.width) / static_cast<float>(s.image.height);
    const Vec3 d = glm::normalize(f + (2.0f * (x + 0.5f) / s.image.width - 1.0f) * t * aspect * r +
                                  (1.0f - 2.0f * (y + 0.5f) / s.image.height) * t * u);
    return c.eye + d * (-c.eye.y / d.y);
}

// The path tracer's parallelogram light, sampled by NEE and the BRDF with MIS, gives the
// polygon formula's radiance at every pixel's floor point, within 1 %.
TEST(PathTrace, AreaLightIrradianceMatchesPolygonFormula) {
    AreaScene a(4, 4);
    a.scene.image.width = a.scene.image.height = 8;  // 64 floor points, each to ±0.2 % (one standard error)
    PathTraceSettings ps;
    ps.samples = 32768;
    ps.maxDepth = 1;
    ps.jitter = false;
    const LinearImage img = pathTrace(a.scene, ps);
    double worst = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const double expected = a.closedForm(floorPoint(a.scene, x, y));
            const double rel = std::abs(img.pixel(x, y)[1] - expected) / expected;
            worst = std::max(worst, rel);
            EXPECT_NEAR(img.pixel(x, y)[1], expected, 0.01 * expected) << "pixel " << x << "," << y;
        }
    std::cout << "area light: worst relative error against the polygon formula " << worst << " at " << ps.samples
              << " spp\n";
    RecordProperty("area_light_worst_relative_error", std::to_string(worst));
}

// The local model's distributed point lights with `cosine` (each a spot of exponent 1, cutoff
// 90°, attenuation 1/D²) converge to the same closed form as the grid is refined: the midpoint
// rule's error falls as 1/k², at least 3× per doubling of k, to under 0.1 % at 64 × 64.
TEST(PathTrace, DistributedPointsConvergeToPolygonFormula) {
    const Vec3 x(0.9f, 0.0f, -0.4f);
    double previous = 1e9;
    for (int k : {2, 4, 8, 16, 32, 64}) {
        const AreaScene a(k, k);
        const std::vector<PunctualLight> lights = expandLights(a.scene.lights);
        SurfacePoint sp;
        sp.P = x;
        sp.N = {0, 1, 0};
        sp.V = glm::normalize(a.scene.camera.eye - x);
        const Rgb I = shadePoint(sp, a.scene.objects[0].material, Reflection(ReflectionModel::Lambert), lights, Rgb(0.0f));
        const double expected = a.closedForm(x);
        const double err = std::abs(I.g - expected) / expected;
        std::cout << "distributed points " << k << "x" << k << ": relative error " << err << "\n";
        if (k >= 8) {
            EXPECT_LT(err, previous / 3.0) << k << "×" << k;
        }
        previous = err;
    }
    EXPECT_LT(previous, 1e-3);
}

// With max depth 1 (direct light only), delta lights and Lambert surfaces, the path tracer is the
// local model without ambient, with shadows: sampled at the pixel centres, every pixel away from
// an object's outline within 1/255 of the cpu renderer's.
TEST(PathTrace, DirectLightingEqualsLocalModelWithoutAmbient) {
    Scene s = test::sphereOverPlane(10.0f, 1);
    s.image = {160, 120, Rgb(0.0f)};
    s.camera.eye = {0.0f, 4.0f, 8.0f};
    s.camera.target = {0.0f, 1.0f, 0.0f};
    s.ambient = Rgb(0.0f);
    s.render.reflection = ReflectionModel::Lambert;
    s.render.shading = ShadingMode::Phong;
    s.render.shadows = true;
    s.objects[0].material = lambert(Rgb(0.7f, 0.6f, 0.5f));
    s.objects[1].material = lambert(Rgb(0.2f, 0.5f, 0.8f));
    PointLight p;
    p.position = {2.0f, 6.0f, 3.0f};
    p.color.id = Rgb(0.8f);
    p.attenuation = {0.5f, 0.05f, 0.01f};
    SpotLight sp;
    sp.position = {-3.0f, 5.0f, 1.0f};
    sp.direction = glm::normalize(Vec3(0.6f, -1.0f, -0.2f));
    sp.cutoff = 35.0f;
    sp.exponent = 4.0f;
    sp.color.id = Rgb(0.5f, 0.4f, 0.2f);
    DirectionalLight dl;
    dl.direction = glm::normalize(Vec3(-1.0f, -2.0f, -0.5f));
    dl.color.id = Rgb(0.15f, 0.2f, 0.3f);
    s.lights = {p, sp, dl};
    // And with the sphere mirrored (scale −1 along x): its outside is still its front, for the
    // shadow rays' convex-body shortcut and the path tracer's face normal alike.
    for (bool mirrored : {false, true}) {
        SCOPED_TRACE(mirrored ? "sphere mirrored" : "sphere as made");
        s.objects[1].transform.scale = mirrored ? Vec3(-1.0f, 1.0f, 1.0f) : Vec3(1.0f);
        IdBuffers ids;
        RenderOptions ro;
        ro.ids = &ids;
        const Image local = renderCpu(s, ro);
        PathTraceSettings ps;
        ps.samples = 1;
        ps.maxDepth = 1;
        ps.jitter = false;
        const Image traced = encodeImage(pathTrace(s, ps), s.render.encoding);

        // Mirrored, the sphere's vertices are not the bit-for-bit mirror images of its own (sin and
        // cos of other angles), and a shadow ray that grazes it at the spot light's terminator
        // (N·L ≈ 0.004) is decided by rounding: two pixels there differ by 2/255. Inside out, most
        // of the lit side would be black (the convex-body test) or faceted (the tracer's normal).
        const int allowed = mirrored ? 2 : 1, allowedOver1 = mirrored ? 3 : 0;
        int compared = 0, worst = 0, over1 = 0;
        for (int y = 1; y + 1 < s.image.height; ++y)
            for (int x = 1; x + 1 < s.image.width; ++x) {
                const std::uint32_t id = ids.object[static_cast<std::size_t>(y) * s.image.width + x];
                bool edge = false;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        edge |= ids.object[static_cast<std::size_t>(y + dy) * s.image.width + x + dx] != id;
                if (edge) continue;
                ++compared;
                for (int c = 0; c < 3; ++c) {
                    const int d = std::abs(int(local.pixel(x, y)[c]) - int(traced.pixel(x, y)[c]));
                    worst = std::max(worst, d);
                    over1 += d > 1;
                    EXPECT_LE(d, allowed) << "pixel " << x << "," << y << " channel " << c << " (object " << id << "): local "
                                    << int(local.pixel(x, y)[c]) << ", traced " << int(traced.pixel(x, y)[c]);
                }
            }
        EXPECT_GT(compared, s.image.width * s.image.height / 2);
        EXPECT_LE(over1, allowedOver1);
        std::cout << "direct lighting" << (mirrored ? ", sphere mirrored: " : ": ") << compared << " pixels compared, largest difference "
                  << worst << "/255\n";
    }
}

// The error against a high-sample render of the Cornell box falls as 1/√N: the log-log slope of
// RMSE over N = 4 … 256 is −0.5 ± 0.1.
TEST(PathTrace, ErrorFallsAsOneOverRootN) {
    Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.image.width = s.image.height = 24;
    PathTraceSettings ps;
    ps.samples = 4096;
    ps.seed = 99;
    const LinearImage reference = pathTrace(s, ps);
    std::vector<double> xs, ys;
    for (int n : {4, 16, 64, 256}) {
        ps.samples = n;
        ps.seed = 1;
        const LinearImage img = pathTrace(s, ps);
        double se = 0;
        for (std::size_t i = 0; i < img.rgb.size(); ++i) {
            const double d = img.rgb[i] - reference.rgb[i];
            se += d * d;
        }
        const double rmse = std::sqrt(se / img.rgb.size());
        std::cout << "cornell box " << n << " spp: RMSE " << rmse << "\n";
        xs.push_back(std::log(n));
        ys.push_back(std::log(rmse));
    }
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        mx += xs[i] / xs.size();
        my += ys[i] / ys.size();
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        sxy += (xs[i] - mx) * (ys[i] - my);
        sxx += (xs[i] - mx) * (xs[i] - mx);
    }
    const double slope = sxy / sxx;
    std::cout << "convergence slope " << slope << " (expected -0.5)\n";
    RecordProperty("convergence_slope", std::to_string(slope));
    EXPECT_NEAR(slope, -0.5, 0.1);
}

// The Cornell box's mean radiance per channel — the image's mean, which with a box filter is the
// radiance integrated over the image plane, the same at any resolution — against a render of its
// own with 268 million paths (128 × 128, 16,384 spp, seed 7):
//   R 0.195788, G 0.127233, B 0.036394,
// which Blender Cycles (../shared/tools/cycles-anchor; 512 × 512, 256 spp) matches to 1.0006,
// 1.0010 and 1.0014. Whatever makes the tracer faster must leave its answer there: 8.4 million
// paths (64 × 64, 2,048 spp; the mean's standard error about 0.1 %) within 0.5 % per channel.
// Regenerate the reference with (about a minute on 2 cores)
//   shadelab render scenes/cornell-box.json -o ref.png --set image.width=128 --set image.height=128 --backend pathtrace --samples 16384 --seed 7 --pfm ref.pfm
TEST(PathTrace, CornellBoxMeanRadianceIsThatOfAHighSampleRender) {
    Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.image.width = s.image.height = 64;
    PathTraceSettings ps;
    ps.samples = 2048;
    const LinearImage img = pathTrace(s, ps);
    const double reference[3] = {0.195788, 0.127233, 0.036394};
    double mean[3] = {0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < img.rgb.size(); ++i) mean[i % 3] += img.rgb[i];
    for (int c = 0; c < 3; ++c) {
        mean[c] /= static_cast<double>(img.rgb.size() / 3);
        std::cout << "cornell box mean, channel " << "RGB"[c] << ": " << mean[c] << " against " << reference[c] << " ("
                  << mean[c] / reference[c] << ")\n";
        EXPECT_NEAR(mean[c] / reference[c], 1.0, 0.005) << "RGB"[c];
    }
}

// The same seed gives the same image for any thread count; another seed, another image.
TEST(PathTrace, DeterministicForAnyThreadCount) {
    Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.image.width = s.image.height = 40;
    PathTraceSettings ps;
    ps.samples = 8;
    ps.threads = 1;
    const LinearImage one = pathTrace(s, ps);
    ps.threads = 2;
    const LinearImage two = pathTrace(s, ps);
    ps.threads = 5;
    const LinearImage five = pathTrace(s, ps);
    EXPECT_EQ(0, std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(one.rgb.data(), five.rgb.data(), one.rgb.size() * sizeof(float)));
    ps.seed = 2;
    const LinearImage other = pathTrace(s, ps);
    EXPECT_NE(0, std::memcmp(one.rgb.data(), other.rgb.data(), one.rgb.size() * sizeof(float)));
}

TEST(PathTrace, SupersampleTracesEachSubPixel) {
    // render.supersample k: each pixel the mean of the k × k sub-pixels' paths, each sub-pixel
    // traced as the pixel of a k× larger image would be (the same random numbers): so the
    // image is the mean of the larger image's blocks, to float rounding, and the same for any
    // thread count.
    Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.image.width = 12;
    s.image.height = 10;
    PathTraceSettings ps;
    ps.samples = 2;
    ps.threads = 1;
    s.render.supersample = 2;
    const LinearImage img = pathTrace(s, ps);
    ASSERT_EQ(img.width, 12);
    ASSERT_EQ(img.height, 10);
    ps.threads = 3;
    EXPECT_EQ(pathTrace(s, ps).rgb, img.rgb);
    Scene big = s;
    big.render.supersample = 1;
    big.image.width = 24;
    big.image.height = 20;
    const LinearImage samples = pathTrace(big, ps);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 12; ++x)
            for (int c = 0; c < 3; ++c) {
                const double mean = (samples.pixel(2 * x, 2 * y)[c] + samples.pixel(2 * x + 1, 2 * y)[c] +
                                     samples.pixel(2 * x, 2 * y + 1)[c] + samples.pixel(2 * x + 1, 2 * y + 1)[c]) / 4.0;
                ASSERT_NEAR(img.pixel(x, y)[c], mean, 1e-5 + 1e-5 * mean) << x << "," << y;
            }
}

// Shadow rays asked 16 to a packet, in the batch's order, answer as one at a time would: the
// same image, bit for bit — point, spot, directional and area lights, shadows from convex
// shapes (their shortcuts) and from meshes, at several bounces.
TEST(PathTrace, PacketsGiveTheImageOfOneRayAtATime) {
    for (const char* name : {"shadows", "lights", "materials", "cornell-box"}) {
        Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/" + name + ".json");
        s.image.width = 48;
        s.image.height = 36;
        PathTraceSettings ps;
        ps.samples = 3;
        ps.threads = 2;
        PathTraceStats packed, single;
        const LinearImage a = pathTrace(s, ps, &packed);
        ps.packets = false;
        const LinearImage b = pathTrace(s, ps, &single);
        EXPECT_GT(packed.shadowRays, 1000u) << name;
        EXPECT_EQ(packed.shadowRays, single.shadowRays) << name;
        EXPECT_EQ(0, std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(float))) << name;
    }
}

// The viewer's live pane: samples added pass by pass, in passes of any size, give pathTrace's
// image for the same total, bit for bit — with supersampling too, whose sub-pixels are summed
// sample by sample whatever the passes. A cancelled pass says so and the tracer adds no more.
TEST(PathTrace, PassesOfAnySizeAreTheOneShotImage) {
    Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/cornell-box.json");
    s.image.width = 24;
    s.image.height = 20;
    for (int k : {1, 2}) {
        s.render.supersample = k;
        PathTraceSettings ps;
        ps.samples = 8;
        ps.threads = 2;
        const LinearImage once = pathTrace(s, ps);
        PathTracer live(s, ps);
        EXPECT_EQ(live.samples(), 0);
        for (int n : {1, 3, 4}) ASSERT_TRUE(live.addSamples(n));
        EXPECT_EQ(live.samples(), 8);
        EXPECT_EQ(0, std::memcmp(live.image().rgb.data(), once.rgb.data(), once.rgb.size() * sizeof(float))) << "supersample " << k;
        // After 4: the one-shot image of 4 samples (a pass of 4 vs passes 1 + 3).
        PathTracer half(s, ps);
        half.addSamples(1);
        half.addSamples(3);
        ps.samples = 4;
        EXPECT_EQ(0, std::memcmp(half.image().rgb.data(), pathTrace(s, ps).rgb.data(), once.rgb.size() * sizeof(float)));
    }
    // A pass in steps of a tile a worker (the page's, with no thread to spare): the same image
    // after 3 passes; a pass begun in steps and finished by addSamples counts once.
    s.render.supersample = 1;
    PathTraceSettings ps;
    ps.samples = 3;
    ps.threads = 2;
    PathTracer steps(s, ps);
    int calls = 0, passes = 0;
    while (steps.samples() < 3) {
        const int before = steps.samples();
        const bool finished = steps.advance(0.0);
        EXPECT_EQ(finished, steps.samples() == before + 1);
        passes += finished;
        ASSERT_LT(++calls, 100);
    }
    // 24 × 20 pixels: 2 × 2 tiles of 16, a tile a worker a step (2 workers, or 1 without oneTBB).
    EXPECT_EQ(passes, 3);
    EXPECT_GE(calls, 6);
    const LinearImage three = pathTrace(s, ps);
    EXPECT_EQ(0, std::memcmp(steps.image().rgb.data(), three.rgb.data(), three.rgb.size() * sizeof(float)));
    PathTracer mixed(s, ps);
    EXPECT_FALSE(mixed.advance(0.0));
    EXPECT_EQ(mixed.samples(), 0);
    ASSERT_TRUE(mixed.addSamples(2));
    EXPECT_EQ(mixed.samples(), 2);
    EXPECT_TRUE(mixed.advance(1e9));
    EXPECT_EQ(0, std::memcmp(mixed.image().rgb.data(), three.rgb.data(), three.rgb.size() * sizeof(float)));
    PathTracer cut(s, {});
    std::atomic<bool> cancel{true};
    EXPECT_FALSE(cut.addSamples(4, &cancel));
    EXPECT_EQ(cut.samples(), 0);
    EXPECT_FALSE(cut.addSamples(1));  // done with
}

}  // namespace
}  // namespace shadelab
