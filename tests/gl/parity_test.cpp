// Parity: the gl and gl-fixed backends against the cpu reference, over scenes × shading ×
// reflection × light types. Bounds (the issue's): max channel difference ≤ 1/255 on pixels away
// from silhouettes and depth edges, coverage equal on all but ≤ 0.1 % of pixels.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include <shadelab/names.h>
#include <shadelab/backend.h>
#include <shadelab/shapes.h>
#include <shadelab/texture.h>

#include <fmt/format.h>

#include "gl_test_env.h"

using namespace shadelab;

namespace {

// A test-name-safe spelling: "blinn-phong" → "blinn_phong".
std::string ident(std::string_view s) {
    std::string r(s);
    for (char& c : r)
        if (c == '-') c = '_';
    return r;
}

// The background is a colour no lit pixel here takes, so coverage can be read off the image.
const Rgb kBackground(1.0f / 255.0f, 254.0f / 255.0f, 3.0f / 255.0f);

enum class Lights { Point, Directional, Spot, Area, All };

const char* name(Lights l) {
    switch (l) {
        case Lights::Point: return "point";
        case Lights::Directional: return "directional";
        case Lights::Spot: return "spot";
        case Lights::Area: return "area";
        default: return "all";
    }
}

Scene makeScene(Lights which, int areaSamples = 3) {
    Scene s;
    s.image = {160, 120, kBackground};
    s.camera.eye = {0.5f, 1.6f, 4.2f};
    s.camera.target = {0.0f, 0.1f, 0.0f};
    s.ambient = Rgb(0.15f);
    PointLight p;
    p.position = {2.0f, 2.5f, 2.5f};
    p.color = {Rgb(0.1f), Rgb(0.8f, 0.75f, 0.7f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.05f, 0.02f};
    DirectionalLight d;
    d.direction = {-0.6f, -0.7f, -0.4f};
    d.color = {Rgb(0.0f), Rgb(0.4f, 0.45f, 0.5f), Rgb(0.6f)};
    SpotLight sp;
    sp.position = {-1.0f, 3.0f, 1.0f};
    sp.direction = {0.35f, -1.0f, -0.3f};
    sp.cutoff = 35.0f;
    sp.exponent = 5.0f;
    sp.color = {Rgb(0.05f), Rgb(1.0f, 0.9f, 0.7f), Rgb(0.9f)};
    AreaLight a;
    a.position = {0.0f, 3.0f, 1.5f};
    a.edgeU = {1.5f, 0.0f, 0.0f};
    a.edgeV = {0.0f, 0.0f, 1.0f};
    a.samplesU = a.samplesV = areaSamples;
    a.color = {Rgb(0.1f), Rgb(1.0f), Rgb(1.0f)};
    a.attenuation = {0.5f, 0.1f, 0.05f};
    switch (which) {
        case Lights::Point: s.lights = {p}; break;
        case Lights::Directional: s.lights = {d}; break;
        case Lights::Spot: s.lights = {sp}; break;
        case Lights::Area: s.lights = {a}; break;
        case Lights::All: s.lights = {p, d, sp}; break;
    }
    Object sphere;
    sphere.mesh = makeSphere(0.7f, 40, 20);
    sphere.material = *findMaterialPreset("copper");
    sphere.material.roughness = 0.4f;
    sphere.transform.translate = {-0.9f, 0.0f, 0.0f};
    Object cube;
    cube.mesh = makeCube(0.9f);
    cube.material = *findMaterialPreset("jade");
    cube.material.roughness = 0.6f;
    cube.transform = {{0.9f, 0.0f, 0.2f}, {20.0f, 35.0f, 0.0f}, {1.0f, 1.2f, 1.0f}};
    Object floor;
    floor.mesh = makePlane(6.0f, 6);
    floor.material.kd = Rgb(0.6f);
    floor.material.ks = Rgb(0.3f);
    floor.material.shininess = 12.0f;
    floor.transform.translate = {0.0f, -0.75f, 0.0f};
    s.objects = {sphere, cube, floor};
    return s;
}

struct Parity {
    int maxDiff = 0;
    double meanDiff = 0.0;
    int compared = 0;
    double coverageMismatch = 0.0;  // fraction of pixels
};

// Pixels whose 3×3 neighbourhood shows one object only (one face only when flat shaded, where
// neighbouring faces differ in colour) are "away from silhouettes and depth edges".
Parity compare(const Image& ref, const IdBuffers& ids, const Image& img, bool byFace) {
    Parity p;
    const int W = ref.width, H = ref.height;
    const auto bg = [](const std::uint8_t* px) { return px[0] == 1 && px[1] == 254 && px[2] == 3; };
    long long sum = 0, mismatched = 0;
    const auto& id = byFace ? ids.face : ids.object;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::uint8_t *a = ref.pixel(x, y), *b = img.pixel(x, y);
            if (bg(a) != bg(b)) ++mismatched;
            const std::uint32_t here = id[static_cast<std::size_t>(y) * W + x];
            if (here == IdBuffers::kNone) continue;
            bool interior = x > 0 && y > 0 && x < W - 1 && y < H - 1;
            for (int dy = -1; interior && dy <= 1; ++dy)
                for (int dx = -1; interior && dx <= 1; ++dx)
                    interior = id[static_cast<std::size_t>(y + dy) * W + x + dx] == here;
            if (!interior) continue;
            for (int c = 0; c < 3; ++c) {
                const int d = std::abs(int(a[c]) - int(b[c]));
                p.maxDiff = std::max(p.maxDiff, d);
                sum += d;
            }
            ++p.compared;
        }
    p.meanDiff = p.compared ? double(sum) / (3.0 * p.compared) : 0.0;
    p.coverageMismatch = double(mismatched) / (W * H);
    return p;
}

struct Totals {
    int cases = 0, maxDiff = 0;
    double sumMean = 0.0, worstCoverage = 0.0;
};

std::map<std::string, Totals>& totals() {
    static std::map<std::string, Totals> t;
    return t;
}

// `maxAllowed`, `meanAllowed` (≤ 0: not checked) in 1/255; the totals are reported under `group`
// (the backend's name when empty).
void checkParity(Renderer& r, Scene s, const std::string& label, int maxAllowed = 1, double meanAllowed = 0.0,
                 const std::string& group = "") {
    IdBuffers ids;
    RenderOptions o;
    o.ids = &ids;
    const Image ref = renderCpu(s, o);
    const Image img = r.render(s);
    const Parity p = compare(ref, ids, img, s.render.shading == ShadingMode::Flat);
    Totals& t = totals()[group.empty() ? std::string(r.name()) : group];
    ++t.cases;
    t.maxDiff = std::max(t.maxDiff, p.maxDiff);
    t.sumMean += p.meanDiff;
    t.worstCoverage = std::max(t.worstCoverage, p.coverageMismatch);
    EXPECT_GT(p.compared, 5000) << label;
    EXPECT_LE(p.maxDiff, maxAllowed) << label << " (mean " << p.meanDiff << ")";
    if (meanAllowed > 0.0) {
        EXPECT_LE(p.meanDiff, meanAllowed) << label;
    }
    EXPECT_LE(p.coverageMismatch, 0.001) << label;
}

class ParityReport : public ::testing::Environment {
public:
    void TearDown() override {
        for (const auto& [backend, t] : totals())
            std::printf("[parity] %-8s %3d cases: max diff %d/255, mean diff %.4f/255, worst coverage mismatch %.4f %%\n",
                        backend.c_str(), t.cases, t.maxDiff, t.sumMean / std::max(t.cases, 1), 100.0 * t.worstCoverage);
    }
};
const auto* kReport = ::testing::AddGlobalTestEnvironment(new ParityReport);

}  // namespace

struct GlCase {
    ShadingMode shading;
    ReflectionModel reflection;
    Lights lights;
};

std::ostream& operator<<(std::ostream& os, const GlCase& c) {
    return os << toString(c.shading) << " × " << toString(c.reflection) << " × " << name(c.lights);
}

class GlslParity : public ::testing::TestWithParam<GlCase> {};

TEST_P(GlslParity, MatchesCpu) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    const GlCase c = GetParam();
    Scene s = makeScene(c.lights);
    s.render.shading = c.shading;
    s.render.reflection = c.reflection;
    checkParity(*r, s, "gl");
    // Each case also with an infinite viewer, two-sided lighting and, for cook-torrance, GGX.
    s.render.viewer = Viewer::Infinite;
    s.render.twoSided = true;
    s.render.cullBackfaces = false;
    s.render.microfacet = {Distribution::GGX, Geometry::Smith};
    s.render.flatSource = FlatSource::Provoking;
    checkParity(*r, s, "gl, infinite viewer, two-sided, ggx, provoking");
}

std::vector<GlCase> allGlCases() {
    std::vector<GlCase> v;
    for (const auto& [m, mName] : names<ShadingMode>())
        for (const auto& [r, rName] : names<ReflectionModel>())
            for (Lights l : {Lights::Point, Lights::Directional, Lights::Spot, Lights::Area, Lights::All})
                v.push_back({m, r, l});
    return v;
}

INSTANTIATE_TEST_SUITE_P(All, GlslParity, ::testing::ValuesIn(allGlCases()), [](const auto& p) {
    return ident(toString(p.param.shading)) + "_" + ident(toString(p.param.reflection)) + "_" + name(p.param.lights);
});

struct FixedCase {
    ShadingMode shading;
    ReflectionModel reflection;
    Viewer viewer;
    Lights lights;
};

std::ostream& operator<<(std::ostream& os, const FixedCase& c) {
    return os << toString(c.shading) << " × " << toString(c.reflection) << " × "
              << (c.viewer == Viewer::Local ? "local" : "infinite") << " × " << name(c.lights);
}

class FixedParity : public ::testing::TestWithParam<FixedCase> {};

TEST_P(FixedParity, MatchesCpu) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl-fixed");
    const FixedCase c = GetParam();
    Scene s = makeScene(c.lights, 2);  // 2 × 2 area samples: 4 of GL's 8 lights
    s.render.shading = c.shading;
    s.render.reflection = c.reflection;
    s.render.viewer = c.viewer;
    s.render.flatSource = FlatSource::Provoking;
    checkParity(*r, s, "gl-fixed");
    s.render.twoSided = true;
    s.render.cullBackfaces = false;
    checkParity(*r, s, "gl-fixed, two-sided");
}

std::vector<FixedCase> allFixedCases() {
    std::vector<FixedCase> v;
    for (ShadingMode m : {ShadingMode::Flat, ShadingMode::Gouraud})
        for (ReflectionModel r : {ReflectionModel::BlinnPhong, ReflectionModel::Lambert})
            for (Viewer w : {Viewer::Local, Viewer::Infinite})
                for (Lights l : {Lights::Point, Lights::Directional, Lights::Spot, Lights::Area, Lights::All})
                    v.push_back({m, r, w, l});
    return v;
}

INSTANTIATE_TEST_SUITE_P(All, FixedParity, ::testing::ValuesIn(allFixedCases()), [](const auto& p) {
    return ident(toString(p.param.shading)) + "_" + ident(toString(p.param.reflection)) + "_" +
           (p.param.viewer == Viewer::Local ? "local" : "infinite") + "_" + name(p.param.lights);
});

// Mirroring transforms (det < 0) on the sphere and the cube: on screen their triangles wind
// the other way, and each backend still takes their outside for the front (glFrontFace(GL_CW)
// for those objects on GL; the cpu setup swaps their corners), culled and two-sided alike.
Scene mirroredScene(Lights l, int areaSamples = 3) {
    Scene s = makeScene(l, areaSamples);
    s.objects[0].transform.scale = {-1.0f, 1.0f, 1.0f};
    s.objects[1].transform.scale = {1.0f, 1.2f, -1.0f};
    return s;
}

TEST(GlslParity, MirroringTransforms) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    for (const auto& [m, mName] : names<ShadingMode>())
        for (bool twoSided : {false, true}) {
            Scene s = mirroredScene(Lights::All);
            s.render.shading = m;
            s.render.twoSided = twoSided;
            s.render.cullBackfaces = !twoSided;
            checkParity(*r, s, fmt::format("gl, mirrored, {}, two-sided {}", toString(m), twoSided));
        }
}

TEST(FixedParity, MirroringTransforms) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl-fixed");
    for (ShadingMode m : {ShadingMode::Flat, ShadingMode::Gouraud})
        for (bool twoSided : {false, true}) {
            Scene s = mirroredScene(Lights::Point, 2);
            s.render.shading = m;
            s.render.reflection = ReflectionModel::BlinnPhong;
            s.render.flatSource = FlatSource::Provoking;
            s.render.twoSided = twoSided;
            s.render.cullBackfaces = !twoSided;
            checkParity(*r, s, fmt::format("gl-fixed, mirrored, {}, two-sided {}", toString(m), twoSided));
        }
}

TEST(GlslParity, TwoHundredFiftySixLights) {
    // No artificial light limit: a 16 × 16 area light is 256 point lights.
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    Scene s = makeScene(Lights::Area, 16);
    for (ShadingMode m : {ShadingMode::Gouraud, ShadingMode::Phong}) {
        s.render.shading = m;
        checkParity(*r, s, "gl, 256 lights");
    }
}

// Textures: Kd × texel per pixel on both backends, with the same texels (the gl backend uploads
// the CPU's mip chain). A 64 × 64 texture of two gradients and a checker on every object, the
// floor seen at a grazing angle (minified, several levels) and the sphere and cube magnified.
// GL takes ρ from the quad's differences of (s, t) where the CPU has the exact derivatives, so
// the two mix the levels of a minified texture a little differently: measured (Mesa 24,
// llvmpipe) max 2/255, mean 0.05/255 over the interior pixels of the 18 cases; bounded at 3 and
// 0.1. Magnified alone (no repeats on the floor) they agree to 1/255.
std::shared_ptr<const Texture> testTexture() {
    std::vector<std::uint8_t> px(64 * 64 * 3);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            std::uint8_t* p = &px[3 * (y * 64 + x)];
            p[0] = static_cast<std::uint8_t>(60 + 3 * x);
            p[1] = static_cast<std::uint8_t>(250 - 3 * y);
            p[2] = ((x / 8 + y / 8) % 2) ? 200 : 70;
        }
    return makeTexture("test", 64, 64, 3, px.data());
}

TEST(GlslParity, Textured) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    const auto tex = testTexture();
    for (Lights l : {Lights::Point, Lights::All})
        for (const auto& [m, mName] : names<ShadingMode>())
            for (ReflectionModel rm : {ReflectionModel::BlinnPhong, ReflectionModel::CookTorrance, ReflectionModel::OrenNayar}) {
                Scene s = makeScene(l);
                for (Object& o : s.objects) o.texture = tex;
                for (Vec2& uv : s.objects[2].mesh.uvs) uv *= 8.0f;  // the floor: 8 × 8 repeats, minified far off
                s.render.shading = m;
                s.render.reflection = rm;
                s.render.twoSided = l == Lights::All;  // the back side's split colours too
                s.render.cullBackfaces = !s.render.twoSided;
                checkParity(*r, s, fmt::format("textured, {} × {} × {}", toString(m), toString(rm), name(l)), 3, 0.1, "gl-tex");
            }
}

// A texture is kept on the GPU while some object draws with it, and let go when none does.
TEST(GlslGeometry, ATextureNoLongerDrawnIsLetGo) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    Scene s = makeScene(Lights::Point);
    const auto tex = testTexture();
    s.objects[0].texture = tex;
    r->draw(s);
    EXPECT_EQ(tex.use_count(), 3);  // this test's, the scene's and the renderer's
    r->draw(s);
    EXPECT_EQ(tex.use_count(), 3);  // still drawn: kept (not uploaded again)
    s.objects[0].texture = nullptr;
    r->draw(s);
    EXPECT_EQ(tex.use_count(), 1);  // no longer drawn: deleted, and let go
}

// The viewer edits materials and lights every frame: the geometry stays on the GPU. Only a
// changed mesh is uploaded again (shadelab-view, docs/gl.md "Geometry").
TEST(GlslGeometry, OnlyAChangedMeshIsUploaded) {
    SHADELAB_GL_RENDERER_OR_SKIP(r, "gl");
    Scene s;
    s.image = {64, 48, Rgb(0.0f)};
    PointLight l;
    l.position = {2, 2, 2};
    l.color.id = Rgb(1.0f);
    s.lights.push_back(l);
    for (float x : {-1.0f, 1.0f}) {
        Object o;
        o.shape = "sphere";
        o.mesh = makeSphere(0.8f, 12, 6);
        o.transform.translate = {x, 0, 0};
        s.objects.push_back(o);
    }
    RenderStats st;
    r->draw(s, &st);
    EXPECT_EQ(st.uploads, 2u);  // the first frame uploads both
    s.objects[0].material.kd = Rgb(1, 0, 0);
    s.objects[1].transform.translate.y = 0.5f;
    std::get<PointLight>(s.lights[0]).position.x = -2;
    r->draw(s, &st);
    EXPECT_EQ(st.uploads, 0u);  // a material, a transform and a light changed: no geometry
    s.objects[1].mesh = makeSphere(0.8f, 16, 8);
    r->draw(s, &st);
    EXPECT_EQ(st.uploads, 1u);  // that sphere alone
}

// render.supersample on the GL backends: Renderer::render draws the samples' image (k× the size,
// one sample a pixel) and box-filters it, byte for byte as the filter applied to that image.
TEST(GlslParity, SupersampleIsTheFilteredSamples) {
    for (const char* backend : {"gl", "gl-fixed"}) {
        SHADELAB_GL_RENDERER_OR_SKIP(r, backend);
        Scene s = makeScene(Lights::Point, 2);
        s.image.width = 37;
        s.image.height = 23;
        s.render.shading = ShadingMode::Gouraud;
        s.render.reflection = ReflectionModel::BlinnPhong;
        s.render.flatSource = FlatSource::Provoking;
        for (int k : {2, 3}) {
            s.render.supersample = k;
            const Image img = r->render(s);
            ASSERT_EQ(img.width, 37);
            ASSERT_EQ(img.height, 23);
            Scene big = s;
            big.image.width *= k;
            big.image.height *= k;
            big.render.supersample = 1;
            const Image samples = r->render(big);
            // The mean of each k × k block, rounded half up: (Σ + ⌊k²/2⌋) / k².
            for (int y = 0; y < 23; ++y)
                for (int x = 0; x < 37; ++x)
                    for (int c = 0; c < 3; ++c) {
                        int sum = 0;
                        for (int j = 0; j < k; ++j)
                            for (int i = 0; i < k; ++i) sum += samples.pixel(k * x + i, k * y + j)[c];
                        ASSERT_EQ(img.pixel(x, y)[c], (sum + k * k / 2) / (k * k)) << backend << " k " << k << " at " << x << "," << y;
                    }
        }
    }
}
