// Whole-image invariants and hand-computed pixels of the CPU renderer.
#include <gtest/gtest.h>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/render.h>
#include <shadelab/shapes.h>

using namespace shadelab;

namespace {

Object object(Mesh m, Material mat = defaultMaterial()) {
    Object o;
    o.mesh = std::move(m);
    o.material = mat;
    return o;
}

// A camera straight above the origin looking down, for plane tests; odd sizes put the
// centre pixel's centre exactly on the axis.
Scene topDown(int size = 101) {
    Scene s;
    s.image = {size, size, Rgb(0.0f)};
    s.camera.eye = {0.0f, 5.0f, 0.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.up = {0.0f, 0.0f, -1.0f};
    s.camera.fovY = 40.0f;
    return s;
}

const std::uint8_t* centre(const Image& img) { return img.pixel(img.width / 2, img.height / 2); }

}  // namespace

TEST(Render, ThreadCountDeterminism) {
    // Many kinds of work at once: Gouraud teapot, Phong sphere, flat torus, area and spot
    // lights, two-sided, and a plane reaching behind the camera.
    Scene s;
    s.image = {203, 157, Rgb(0.1f, 0.2f, 0.3f)};
    s.camera.eye = {0.3f, 1.2f, 4.0f};
    s.render.twoSided = true;
    s.render.cullBackfaces = false;
    AreaLight a;
    a.position = {0, 3, 1};
    a.samplesU = a.samplesV = 3;
    a.color.id = a.color.is = Rgb(1.0f);
    SpotLight sp;
    sp.position = {2, 2, 2};
    sp.direction = {-1, -1, -1};
    sp.cutoff = 25;
    sp.exponent = 3;
    sp.color.id = Rgb(0.6f);
    s.lights = {a, sp};
    Object teapot = object(makeTeapot(1.0f, 6), *findMaterialPreset("gold"));
    teapot.shading = ShadingMode::Gouraud;
    teapot.transform.translate = {-1.2f, -0.5f, 0.0f};
    Object sphere = object(makeSphere(0.7f, 48, 24), *findMaterialPreset("red_plastic"));
    Object torus = object(makeTorus(0.6f, 0.2f, 32, 16), *findMaterialPreset("jade"));
    torus.shading = ShadingMode::Flat;
    torus.transform = {{1.3f, 0.0f, 0.0f}, {60.0f, 0.0f, 20.0f}, {1.0f, 1.0f, 1.0f}};
    Object ground = object(makePlane(40.0f, 4));
    ground.transform.translate = {0.0f, -0.6f, 0.0f};
    s.objects = {teapot, sphere, torus, ground};

    const Image ref = renderCpu(s, {1});
    for (int threads : {2, 3, 5, 8}) {
        const Image img = renderCpu(s, {threads});
        EXPECT_EQ(img.rgb, ref.rgb) << "threads = " << threads;
    }
}

TEST(Render, AttenuatedCentrePixel) {
    // Plane y = 0 (kd 0.5, ka 0), point light 2 above the centre, attenuation [0, 0, 1]
    // (Fig 10-29): centre = kd·id·(N·L)/D² = 0.5·1·1/4 = 0.125 → round(31.875) = 32.
    for (const auto& [mode, modeName] : names<ShadingMode>()) {
        Scene s = topDown();
        s.ambient = Rgb(0.0f);
        s.render.shading = mode;
        PointLight p;
        p.position = {0, 2, 0};
        p.color.id = Rgb(1.0f);
        p.attenuation = {0, 0, 1};
        s.lights = {p};
        Material m;
        m.ka = Rgb(0.0f);
        m.kd = Rgb(0.5f);
        // Flat lights the centroid: a 1-face plane's is the origin. Gouraud lights vertices: a
        // 2 × 2 plane has one at the origin. Phong evaluates at the pixel itself.
        s.objects = {object(makePlane(4.0f, mode == ShadingMode::Gouraud ? 2 : 1), m)};
        const Image img = renderCpu(s, {});
        EXPECT_EQ(centre(img)[0], 32) << toString(mode);
        if (mode != ShadingMode::Flat) {  // farther from the light, dimmer
            EXPECT_LT(img.pixel(100, 100)[0], centre(img)[0]) << toString(mode);
        }
    }
}

// A Lambert plane of `size` seen from 5 above, under a directional light at 60° to its normal.
static Scene lambertPlane(float size, int subdivisions) {
    Scene s = topDown(64);
    s.render.reflection = ReflectionModel::Lambert;
    DirectionalLight d;
    d.direction = {std::sin(glm::radians(60.0f)), -0.5f, 0.0f};
    d.color.id = Rgb(0.8f);
    s.lights = {d};
    s.objects = {object(makePlane(size, subdivisions))};
    return s;
}

TEST(Render, FlatGouraudPhongAgreeOnAPlaneUnderADirectionalLight) {
    // Lambert under a directional light on one planar face: the colour is the same constant
    // everywhere in all three modes. 0.2·0.2 + 0.8·0.8·(N·L) with N·L = cos 60° = 0.5:
    // 0.04 + 0.32 = 0.36 → round(91.8) = 92.
    for (const auto& [mode, modeName] : names<ShadingMode>()) {
        Scene s = lambertPlane(10.0f, 3);
        s.render.shading = mode;
        const Image img = renderCpu(s, {});
        for (std::size_t i = 0; i < img.rgb.size(); ++i) ASSERT_EQ(img.rgb[i], 92) << toString(mode) << " byte " << i;
    }
}

// A plane 10⁹ across (the largest size a scene may give) seen from 2 above at a slant, its two
// triangles reaching far behind the eye: clipped to the near plane 0.1 away, it fills the
// image as the 10-unit plane does, with the same constant Lambert colour (0.04 + 0.32 → 92, as
// above), on the fast path and on the reference. In float the crossing points were off by
// tens of units and the plane vanished.
TEST(Render, APlaneAsLargeAsTheLimitsAllowIsClippedExactly) {
    for (const char* simd : {"auto", "off"}) {
        Scene s = lambertPlane(1e9f, 1);
        s.camera.eye = {0.0f, 2.0f, 3.0f};
        s.camera.up = {0.0f, 1.0f, 0.0f};
        s.camera.farPlane = 1e9f;
        RenderOptions o;
        o.simd = simd;
        const Image img = renderCpu(s, o);
        for (std::size_t i = 0; i < img.rgb.size(); ++i) ASSERT_EQ(img.rgb[i], 92) << simd << " byte " << i;
    }
}

TEST(Render, InfiniteViewerMakesBlinnConstantOnAPlane) {
    // With V fixed (infinite viewer) and a directional light, N, L, V and H are the same at
    // every point of a plane, so Blinn–Phong is constant; with a local viewer it is not.
    for (Viewer viewer : {Viewer::Infinite, Viewer::Local}) {
        Scene s = topDown(64);
        s.render.viewer = viewer;
        s.render.reflection = ReflectionModel::BlinnPhong;
        DirectionalLight d;
        d.direction = {0.3f, -1.0f, 0.0f};
        d.color.id = d.color.is = Rgb(1.0f);
        s.lights = {d};
        Material m;
        m.ks = Rgb(1.0f);
        m.shininess = 50.0f;
        s.objects = {object(makePlane(10.0f, 1), m)};
        const Image img = renderCpu(s, {});
        const bool constant = std::all_of(img.rgb.begin(), img.rgb.end(), [&](auto v) { return v == img.rgb[0]; });
        EXPECT_EQ(constant, viewer == Viewer::Infinite);
    }
}

TEST(Render, TwoSidedLighting) {
    // Looking up at the underside of a plane (normal +y) lit from below by a directional light.
    // One-sided: N·L < 0, only ambient: ka·A = 0.2·0.2 = 0.04 → 10.
    // Two-sided: N is flipped for the back face: 0.04 + 0.8·1·1 = 0.84 → 214.
    for (bool twoSided : {false, true}) {
        Scene s = topDown();
        s.camera.eye = {0, -5, 0};
        s.render.cullBackfaces = false;
        s.render.twoSided = twoSided;
        DirectionalLight d;
        d.direction = {0, 1, 0};  // travelling up
        d.color.id = Rgb(1.0f);
        s.lights = {d};
        s.objects = {object(makePlane(4.0f, 1))};
        for (const auto& [mode, modeName] : names<ShadingMode>()) {
            s.render.shading = mode;
            EXPECT_EQ(centre(renderCpu(s, {}))[0], twoSided ? 214 : 10) << toString(mode);
        }
        s.render.cullBackfaces = true;  // and culled, the back face is not drawn at all
        EXPECT_EQ(centre(renderCpu(s, {}))[0], 0);
    }
}

TEST(Render, AMirroringTransformKeepsTheFrontFacesInFront) {
    // The plane (normal +y) seen from above, lit from above by a directional light. A scale of
    // −1 along x or z mirrors it: on screen its triangles wind the other way, but its top side
    // is still its front (the normal matrix keeps N = +y). Lit: ka·A + kd·Id·(N·L) =
    // 0.2·0.2 + 0.8·1·1 = 0.84 → 214. Read as back faces, it would be culled (0) or, two-sided,
    // lit from its other side (ka·A only: 10).
    for (Vec3 scale : {Vec3(-1, 1, 1), Vec3(1, 1, -1), Vec3(-2, 1, 0.5f)})
        for (bool twoSided : {false, true}) {
            Scene s = topDown();
            s.render.twoSided = twoSided;
            s.render.cullBackfaces = !twoSided;
            DirectionalLight d;
            d.direction = {0, -1, 0};  // travelling down
            d.color.id = Rgb(1.0f);
            s.lights = {d};
            Object plane = object(makePlane(4.0f, 2));
            plane.transform.scale = scale;
            plane.transform.rotate = {0.0f, 30.0f, 0.0f};
            s.objects = {plane};
            for (const auto& [mode, modeName] : names<ShadingMode>()) {
                s.render.shading = mode;
                for (const char* simd : {"off", "auto"})
                    EXPECT_EQ(centre(renderCpu(s, {.simd = simd}))[0], 214)
                        << toString(mode) << ", scale " << scale.x << " " << scale.y << " " << scale.z << ", two-sided " << twoSided
                        << ", simd " << simd;
            }
        }
}

TEST(Render, GouraudClampsVertexColoursBeforeInterpolating) {
    // A plane whose vertices are over-lit (colour 2 before clamping) on one side and dark on
    // the other: GL clamps each vertex to 1 first, so the middle is (1 + 0)/2 = 0.5, not 1.
    Scene s = topDown();
    s.ambient = Rgb(0.0f);
    s.render.shading = ShadingMode::Gouraud;
    s.render.reflection = ReflectionModel::Lambert;
    Material m;
    m.ka = Rgb(0.0f);
    m.kd = Rgb(1.0f);
    // A strong spot light (id 4) 1 above the +x edge, pointing down, cutoff 70°.
    SpotLight sp;
    sp.position = {2.0f, 1.0f, 0.0f};
    sp.direction = {0, -1, 0};
    sp.cutoff = 70;
    sp.color.id = Rgb(4.0f);
    s.lights = {sp};
    // Plane of 4 × 4 with one subdivision: vertices at x = ±2. The +x vertices see the spot at
    // angle atan(2/1) = 63.4° < 70° with N·L = 1/√5: id·N·L = 4/√5 = 1.79 → clamped to 1. The −x
    // vertices are at acos(1/√21) = 77.4° > 70°: 0. The centre lies on the diagonal between a +x
    // and a −x vertex: ½(1 + 0) = 0.5 → round(127.5) = 128 (unclamped it would be 0.89 → 228).
    s.objects = {object(makePlane(4.0f, 1), m)};
    EXPECT_EQ(centre(renderCpu(s, {}))[0], 128);
}

TEST(Render, BackgroundAndEncoding) {
    Scene s = topDown(8);
    s.image.background = Rgb(0.5f, 0.0f, 1.0f);
    const Image lin = renderCpu(s, {});
    EXPECT_EQ(lin.pixel(3, 3)[0], 128);
    s.render.encoding = Encoding::Srgb;
    const Image srgb = renderCpu(s, {});
    EXPECT_EQ(srgb.pixel(3, 3)[0], 188);  // 0.5 → 0.7354 (see terms_test)
    EXPECT_EQ(srgb.pixel(3, 3)[2], 255);
}

TEST(Render, DepthTestKeepsTheNearerObject) {
    // Two planes, the red one above the green: seen from above, red everywhere they overlap,
    // whatever the submission order.
    for (bool redFirst : {true, false}) {
        Scene s = topDown(32);
        s.ambient = Rgb(1.0f);
        Material red, green;
        red.ka = {1, 0, 0};
        green.ka = {0, 1, 0};
        Object r = object(makePlane(10.0f, 1), red), g = object(makePlane(10.0f, 1), green);
        r.transform.translate.y = 0.01f;
        s.objects = redFirst ? std::vector<Object>{r, g} : std::vector<Object>{g, r};
        const Image img = renderCpu(s, {});
        EXPECT_EQ(img.pixel(16, 16)[0], 255);
        EXPECT_EQ(img.pixel(16, 16)[1], 0);
    }
}

TEST(Render, FlatSourceCentroidOrProvoking) {
    // One quad face, counter-clockwise seen from above, whose last corner is (2, 0, 2). A point
    // light 1 above that corner, attenuation [0, 0, 1], kd 1, no ambient:
    //   provoking (GL): lit at (2, 0, 2): N·L = 1, D = 1 → 1 → 255;
    //   centroid (the chapter): lit at (0, 0, 0): D² = 4 + 1 + 4 = 9, N·L = 1/3 → 1/27 → round(9.44) = 9.
    Mesh quad;
    for (Vec3 p : {Vec3(-2, 0, -2), Vec3(-2, 0, 2), Vec3(2, 0, -2), Vec3(2, 0, 2)}) quad.addVertex(p, {0, 1, 0});
    // (2,−2) → (−2,−2) → (−2,2) → (2,2) in (x, z): counter-clockwise about +y, last corner (2, 0, 2).
    quad.addFace({2, 0, 1, 3});
    ASSERT_GT(glm::dot(newellNormal(quad, 0), Vec3(0, 1, 0)), 0.0f);
    for (FlatSource src : {FlatSource::Provoking, FlatSource::Centroid}) {
        Scene s = topDown();
        s.ambient = Rgb(0.0f);
        s.render.shading = ShadingMode::Flat;
        s.render.flatSource = src;
        PointLight p;
        p.position = {2, 1, 2};
        p.color.id = Rgb(1.0f);
        p.attenuation = {0, 0, 1};
        s.lights = {p};
        Material m;
        m.ka = Rgb(0.0f);
        m.kd = Rgb(1.0f);
        s.objects = {object(quad, m)};
        EXPECT_EQ(centre(renderCpu(s, {}))[0], src == FlatSource::Provoking ? 255 : 9);
    }
}

TEST(Render, EveryShadingModeWithEveryReflectionModel) {
    // 3 shading modes × 5 reflection models on one scene: each renders, lights the sphere, and
    // differs from the others (every combination really changes the picture).
    Scene s;
    s.image = {64, 64, Rgb(0.0f)};
    s.camera.eye = {0, 0, 3.5f};
    PointLight p;
    p.position = {2, 2, 3};
    p.color = {Rgb(0.1f), Rgb(0.9f), Rgb(1.0f)};
    s.lights = {p};
    Material m = *findMaterialPreset("copper");
    m.roughness = 0.5f;
    s.objects = {object(makeSphere(1.0f, 12, 6), m)};
    std::vector<ImageBytes> images;
    for (const auto& [mode, modeName] : names<ShadingMode>())
        for (const auto& [model, modelName] : names<ReflectionModel>()) {
            s.render.shading = mode;
            s.render.reflection = model;
            const Image img = renderCpu(s, {});
            EXPECT_GT(centre(img)[0], 20) << toString(mode) << " × " << toString(model);
            for (const auto& other : images) EXPECT_NE(img.rgb, other) << toString(mode) << " × " << toString(model);
            images.push_back(img.rgb);
        }
}

namespace {

// A lit sphere over a plane, with edges of every kind in a small image, for the supersample tests.
Scene supersampleScene(int k) {
    Scene s;
    s.image = {41, 29, Rgb(0.1f, 0.2f, 0.3f)};
    s.camera.eye = {0.3f, 1.2f, 4.0f};
    PointLight p;
    p.position = {2.0f, 3.0f, 2.0f};
    p.color.id = p.color.is = Rgb(1.0f);
    s.lights = {p};
    Object sphere = object(makeSphere(0.8f, 24, 12), *findMaterialPreset("red_plastic"));
    Object ground = object(makePlane(6.0f, 2));
    ground.transform.translate = {0.0f, -0.8f, 0.0f};
    ground.shading = ShadingMode::Flat;
    s.objects = {sphere, ground};
    s.render.supersample = k;
    return s;
}

}  // namespace

TEST(Supersample, IsTheRoundedMeanOfTheSamplesImage) {
    // Each pixel the mean of its k × k samples of the render at k× the size with one sample a
    // pixel, (Σ + ⌊k²/2⌋) / k², colour and normals alike; 1 is the plain render.
    for (const Output output : {Output::Color, Output::Normals})
        for (int k : {1, 2, 3}) {
            RenderOptions o;
            o.output = output;
            const Scene s = supersampleScene(k);
            const Image img = renderCpu(s, o);
            ASSERT_EQ(img.width, 41);
            ASSERT_EQ(img.height, 29);
            Scene big = supersampleScene(1);
            big.image.width *= k;
            big.image.height *= k;
            Image samples;
            CpuRenderer(o).render(big, samples);
            for (int y = 0; y < 29; ++y)
                for (int x = 0; x < 41; ++x)
                    for (int c = 0; c < 3; ++c) {
                        int sum = 0;
                        for (int j = 0; j < k; ++j)
                            for (int i = 0; i < k; ++i) sum += samples.pixel(k * x + i, k * y + j)[c];
                        ASSERT_EQ(img.pixel(x, y)[c], (sum + k * k / 2) / (k * k)) << "k " << k << " at " << x << "," << y;
                    }
        }
}

TEST(Supersample, TheSameBytesForAnyThreadCount) {
    for (int k : {2, 3, 4}) {
        const Scene s = supersampleScene(k);
        const Image ref = renderCpu(s, {1});
        for (int threads : {2, 3, 7}) EXPECT_EQ(renderCpu(s, {threads}).rgb, ref.rgb) << "k " << k << ", threads " << threads;
        // Through the Renderer interface too, a frame after a frame.
        const auto r = makeRenderer("cpu", {5});
        Image img;
        r->render(s, img);
        r->render(s, img);
        EXPECT_EQ(img.rgb, ref.rgb) << "k " << k;
    }
}

TEST(Supersample, IdsAreTheCentreSamplesIds) {
    // Pixel (x, y)'s ids are those of sample (k·x + ⌊k/2⌋, k·y + ⌊k/2⌋) of the samples' image.
    for (int k : {2, 3}) {
        IdBuffers ids, bigIds;
        RenderOptions o;
        o.ids = &ids;
        renderCpu(supersampleScene(k), o);
        Scene big = supersampleScene(1);
        big.image.width *= k;
        big.image.height *= k;
        RenderOptions ob;
        ob.ids = &bigIds;
        renderCpu(big, ob);
        ASSERT_EQ(ids.object.size(), 41u * 29u);
        bool sphere = false, ground = false, none = false;
        for (int y = 0; y < 29; ++y)
            for (int x = 0; x < 41; ++x) {
                const std::size_t at = static_cast<std::size_t>(y) * 41 + x;
                const std::size_t from = static_cast<std::size_t>(k * y + k / 2) * (41 * k) + static_cast<std::size_t>(k * x + k / 2);
                ASSERT_EQ(ids.object[at], bigIds.object[from]) << k << ": " << x << "," << y;
                ASSERT_EQ(ids.face[at], bigIds.face[from]) << k << ": " << x << "," << y;
                sphere |= ids.object[at] == 0;
                ground |= ids.object[at] == 1;
                none |= ids.object[at] == IdBuffers::kNone;
            }
        EXPECT_TRUE(sphere && ground && none);  // the test sees all three
    }
}

// The backend table is what callers ask: every name makes its renderer (or, for a GL one
// without a context or a GL build, says why: IoError, exit 1), an unknown name is bad input
// naming the choices, only the backends that can draw the normals view accept it, and what a
// backend cannot draw of a scene it says (gl-fixed: no per-pixel Phong shading).
TEST(Backends, TheTableIsWhatCallersAsk) {
    Scene s;
    s.objects.push_back(Object{});
    s.objects.back().mesh = makeSphere(1.0f, 8, 4);
    s.lights.push_back(PointLight{});
    s.image.width = s.image.height = 8;
    for (const BackendSpec& b : backendTable()) {
        SCOPED_TRACE(b.name);
        EXPECT_EQ(findBackend(b.name), &b);
        RenderOptions o;
        o.samples = 1;
        try {
            const auto r = makeRenderer(b.name, o);
            EXPECT_EQ(r->name(), b.name);
        } catch (const IoError& e) {
            EXPECT_TRUE(b.needsGl) << e.what();
        }
        o.output = Output::Normals;
        if (b.normals) {
            EXPECT_NO_THROW(checkOutput(b.name, Output::Normals));
        } else {
            EXPECT_THROW(checkOutput(b.name, Output::Normals), InputError);
            EXPECT_THROW(makeRenderer(b.name, o), InputError);
        }
        s.render.shading = ShadingMode::Phong;
        if (b.check) EXPECT_THROW(checkDrawable(b.name, s), InputError);
        else EXPECT_NO_THROW(checkDrawable(b.name, s));
    }
    try {
        makeRenderer("vulkan", {});
        ADD_FAILURE() << "an unknown backend was made";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cpu, gl, gl-fixed or pathtrace"), std::string::npos) << e.what();
    }
    EXPECT_EQ(backendNames(true), (std::vector<std::string>{"gl", "cpu", "gl-fixed", "pathtrace"}));  // the viewer's 1, 2, 3, 4
}
