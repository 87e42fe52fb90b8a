// The fast path against the reference: the SIMD kernels on every target this CPU runs give the
// same image as each other, within 1/255 of the scalar reference (`--simd off`) on every test
// scene, byte-identical for any thread count; the vertex stage and the triangle records are
// the same bits on every path; a prepared renderer allocates no frame memory per frame.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include <shadelab/names.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>
#include <shadelab/shapes.h>

#include "render/frame.h"
#include "util/buffer.h"
#include "util/parallel.h"

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

// The SIMD targets of this build and CPU; a build without Highway has the reference alone ("off").
std::vector<std::string> targets() {
    std::vector<std::string> t = simdTargets();
    if (t.empty()) t.push_back("off");
    return t;
}

Image render(const Scene& s, const std::string& simd, int threads = 2, Output output = Output::Color) {
    RenderOptions o;
    o.simd = simd;
    o.threads = threads;
    o.output = output;
    return renderCpu(s, o);
}

struct Diff {
    int max = 0;
    std::size_t pixelsOff = 0;  // pixels with any channel different
};

Diff compare(const Image& a, const Image& b) {
    Diff d;
    for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
        int m = 0;
        for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])));
        d.max = std::max(d.max, m);
        d.pixelsOff += m > 0;
    }
    return d;
}

Object object(Mesh m, const char* material, ShadingMode shading) {
    Object o;
    o.mesh = std::move(m);
    o.material = *findMaterialPreset(material);
    o.shading = shading;
    return o;
}

// Every light type, every reflection model and shading mode at once, a plane reaching behind
// the camera (clipping, huge triangles), two-sided lighting without culling, and a spot cone
// whose hard edge crosses the objects.
Scene everything(ReflectionModel model, bool twoSided) {
    Scene s;
    s.image = {173, 121, Rgb(0.1f, 0.15f, 0.2f)};
    s.camera.eye = {0.4f, 1.1f, 3.6f};
    s.render.reflection = model;
    s.render.twoSided = twoSided;
    s.render.cullBackfaces = !twoSided;
    s.render.microfacet = {Distribution::GGX, Geometry::Smith};
    PointLight p;
    p.position = {2, 2, 2};
    p.color = {Rgb(0.1f), Rgb(0.8f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.05f, 0.02f};
    DirectionalLight d;
    d.direction = {-1, -0.5f, -0.3f};
    d.color = {Rgb(0.0f), Rgb(0.3f), Rgb(0.4f)};
    SpotLight sp;
    sp.position = {0, 3, 0.5f};
    sp.direction = {0.1f, -1, -0.2f};
    sp.cutoff = 22;
    sp.exponent = 3;
    sp.color = {Rgb(0.05f), Rgb(0.9f), Rgb(0.9f)};
    AreaLight a;
    a.position = {-1.5f, 2.0f, 1.0f};
    a.samplesU = 3;
    a.samplesV = 2;
    a.color = {Rgb(0.1f), Rgb(0.6f), Rgb(0.6f)};
    s.lights = {p, d, sp, a};
    Object sphere = object(makeSphere(0.7f, 40, 20), "gold", ShadingMode::Phong);
    sphere.material.roughness = 0.35f;
    sphere.transform.translate = {-0.7f, 0.1f, 0.0f};
    Object teapot = object(makeTeapot(0.9f, 6), "jade", ShadingMode::Gouraud);
    teapot.transform = {{0.8f, -0.4f, 0.2f}, {0.0f, 30.0f, 0.0f}, {1.0f, 1.0f, 1.0f}};
    Object torus = object(makeTorus(0.4f, 0.15f, 24, 12), "ruby", ShadingMode::Flat);
    torus.transform = {{0.2f, 0.7f, -0.6f}, {60.0f, 0.0f, 20.0f}, {1.0f, 1.3f, 0.8f}};
    Object ground = object(makePlane(60.0f, 3), "white_plastic", ShadingMode::Phong);
    ground.transform.translate = {0.0f, -0.6f, 0.0f};
    s.objects = {sphere, teapot, torus, ground};
    return s;
}

// The scenes of the repository, at most 320 pixels wide (the bench's at a tenth of their area).
std::vector<std::pair<std::string, Scene>> sceneFiles() {
    std::vector<std::pair<std::string, Scene>> out;
    for (const char* dir : {"scenes", "scenes/gallery", "bench"}) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(fs::path(SHADELAB_SOURCE_DIR) / dir))
            if (e.path().extension() == ".json" && e.path().filename() != "figures.json" && e.path().filename() != "suite.json")
                files.push_back(e.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) {
            if (!fs::exists("/usr/share/glmark2/models/bunny.obj") && f.filename() == "bunny-phong-2.json") continue;
            if (f.filename().string().find("1m") != std::string::npos) continue;  // the 80k ones have the same modes
            Scene s = loadSceneFile(f.string());
            if (s.image.width > 320) {
                const float k = 320.0f / static_cast<float>(s.image.width);
                s.image.width = 320;
                s.image.height = std::max(1, static_cast<int>(static_cast<float>(s.image.height) * k));
            }
            out.emplace_back(std::string(dir) + "/" + f.filename().string(), std::move(s));
        }
    }
    return out;
}

}  // namespace

TEST(FastPath, EveryTargetMatchesTheReferenceOnEveryTestScene) {
    if (simdTargets().empty()) GTEST_SKIP() << "a build without Highway has the reference alone: nothing to compare it with";
    auto scenes = sceneFiles();
    for (const auto& [m, mName] : names<ReflectionModel>())
        for (bool twoSided : {false, true})
            scenes.emplace_back("everything " + std::string(toString(m)) + (twoSided ? " two-sided" : " one-sided"), everything(m, twoSided));
    Scene srgb = everything(ReflectionModel::BlinnPhong, false);
    srgb.render.encoding = Encoding::Srgb;
    srgb.render.viewer = Viewer::Infinite;
    srgb.render.flatSource = FlatSource::Provoking;
    scenes.emplace_back("everything srgb, infinite viewer, provoking", srgb);
    // Every microfacet branch of the SIMD kernels against the reference, pixel for pixel: each
    // distribution with each geometry term (everything() itself is GGX × Smith).
    for (const auto& [d, dName] : names<Distribution>())
        for (const auto& [g, gName] : names<Geometry>()) {
            Scene ct = everything(ReflectionModel::CookTorrance, false);
            ct.render.microfacet = {d, g};
            scenes.emplace_back(fmt::format("everything cook-torrance {} × {}", dName, gName), ct);
        }

    int worst = 0;
    std::size_t pixels = 0, off = 0;
    for (const auto& [name, s] : scenes) {
        const Image ref = render(s, "off");
        const Image first = render(s, targets().front());
        for (const std::string& t : targets()) {
            const Image img = t == targets().front() ? first : render(s, t);
            const Diff d = compare(ref, img);
            EXPECT_LE(d.max, 1) << name << " on " << t << ": " << d.pixelsOff << " pixels differ";
            EXPECT_EQ(img.rgb, first.rgb) << name << ": " << t << " differs from " << targets().front();
            worst = std::max(worst, d.max);
        }
        const Diff d = compare(ref, first);
        pixels += ref.rgb.size() / 3;
        off += d.pixelsOff;
        // The normals view too: the same normals, so the same bytes (but for sRGB's power).
        const Image nref = render(s, "off", 2, Output::Normals), nfast = render(s, targets().front(), 2, Output::Normals);
        EXPECT_LE(compare(nref, nfast).max, s.render.encoding == Encoding::Srgb ? 1 : 0) << name << " (normals)";
    }
    std::printf("[fast path] %zu scenes, %zu targets: max %d/255 from the reference; %zu of %zu pixels (%.3f %%) differ by 1\n",
                scenes.size(), targets().size(), worst, off, pixels, 100.0 * static_cast<double>(off) / static_cast<double>(pixels));
}

TEST(FastPath, ByteIdenticalForAnyThreadCountOnEveryTarget) {
    const Scene s = everything(ReflectionModel::Phong, true);
    std::vector<std::string> all = targets();
    all.push_back("off");
    for (const std::string& t : all) {
        const Image one = render(s, t, 1);
        for (int threads : {2, 3, 5, 8}) EXPECT_EQ(render(s, t, threads).rgb, one.rgb) << t << " with " << threads << " threads";
    }
}

TEST(FastPath, VertexStageAndTrianglesAreTheSameBitsOnEveryPath) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    // The geometry does not depend on the kernels: the same world and window positions,
    // outcodes and triangle records (the SIMD triage drops exactly what setup would).
    for (bool twoSided : {false, true}) {
        const Scene s = everything(ReflectionModel::Phong, twoSided);
        auto frame = [&](const detail::KernelTable& k) {
            auto f = std::make_unique<detail::FrameData>();
            NormalCache normals;
            detail::WorkerPool pool(2);
            detail::beginFrame(s, {}, k, normals, *f);
            detail::runGeometry(*f, k, pool);
            return f;
        };
        const auto ref = frame(detail::referenceKernels());
        for (const detail::KernelTable* k : detail::simdKernels()) {
            const auto f = frame(*k);
            ASSERT_EQ(f->P.size(), ref->P.size());
            for (std::size_t v = 0; v < ref->P.size(); ++v) {
                ASSERT_EQ(std::memcmp(&f->P[v], &ref->P[v], sizeof(Vec3)), 0) << k->name << " vertex " << v;
                ASSERT_EQ(std::memcmp(&f->N[v], &ref->N[v], sizeof(Vec3)), 0) << k->name << " vertex " << v;
                ASSERT_EQ(f->outcode[v], ref->outcode[v]) << k->name << " vertex " << v;
                if (ref->outcode[v] == 0) {
                    ASSERT_EQ(f->proj[v].X, ref->proj[v].X) << k->name << " vertex " << v;
                    ASSERT_EQ(f->proj[v].Y, ref->proj[v].Y) << k->name << " vertex " << v;
                    ASSERT_EQ(std::memcmp(&f->proj[v].z, &ref->proj[v].z, 8), 0) << k->name << " vertex " << v;
                }
            }
            std::size_t triangles = 0;
            for (std::size_t c = 0; c < ref->chunks.size(); ++c) {
                const auto &a = ref->chunks[c].tris, &b = f->chunks[c].tris;
                ASSERT_EQ(a.size(), b.size()) << k->name << " chunk " << c;
                for (std::size_t i = 0; i < a.size(); ++i) {
                    // Every field (the record's bytes up to its padding).
                    ASSERT_EQ(std::memcmp(&a[i], &b[i], offsetof(raster::ScreenTriangle, flags) + 1), 0)
                        << k->name << " chunk " << c << " triangle " << i;
                }
                triangles += a.size();
            }
            EXPECT_GT(triangles, 1000u);
        }
    }
}

TEST(FastPath, APreparedRendererAllocatesNoFrameMemoryPerFrame) {
    // Frame memory is allocated once, when the renderer is prepared for the scene (and touched
    // there); frames reuse it.
    for (const std::string& t : {targets().front(), std::string("off")}) {
        Scene s = everything(ReflectionModel::CookTorrance, true);
        RenderOptions o;
        o.simd = t;
        o.threads = 2;
        CpuRenderer r(o);
        Image img;
        r.prepare(s, img);
        const std::size_t before = detail::frameAllocations();
        for (int i = 0; i < 3; ++i) r.render(s, img);
        s.lights.pop_back();  // a changed scene of the same size too
        r.render(s, img);
        EXPECT_EQ(detail::frameAllocations(), before) << t;
    }
}

// Growing keeps what a buffer holds: its size and every value, across a block from the heap
// (< 1 MiB) to a mapped one (≥ 1 MiB), one value at a time (next and commit) and by resize.
TEST(PodBuffer, GrowingKeepsTheValues) {
    detail::PodBuffer<std::uint32_t> b;
    b.reserve(4);
    const std::size_t n = (std::size_t{1} << 20) / sizeof(std::uint32_t) + 1000;  // past 1 MiB
    for (std::uint32_t i = 0; i < n; ++i) {
        if (i % 2) {
            b.next() = i;
            b.commit();
        } else {
            b.push_back(i);
        }
    }
    ASSERT_EQ(b.size(), n);
    for (std::uint32_t i = 0; i < n; ++i) ASSERT_EQ(b[i], i) << i;
    b.resize(3 * n);  // by resize: the first n kept
    ASSERT_EQ(b.size(), 3 * n);
    for (std::uint32_t i = 0; i < n; ++i) ASSERT_EQ(b[i], i) << i;
}

// A one-shot frame (runGeometry without a reservation for everything) makes room for a quarter
// of each chunk's candidate triangles and grows it as the frame needs: the same records as a
// frame that reserved for all of them, and the same image. Two-sided and unculled, the scene
// keeps more than a quarter of some chunks, so their buffers do grow.
TEST(FastPath, AOneShotFrameThatGrowsItsBuffersIsThePreparedFrame) {
    Scene s = everything(ReflectionModel::Phong, true);
    s.render.cullBackfaces = false;
    auto frame = [&](bool reserveAll) {
        auto f = std::make_unique<detail::FrameData>();
        NormalCache normals;
        detail::WorkerPool pool(2);
        detail::beginFrame(s, {}, detail::referenceKernels(), normals, *f);
        if (reserveAll) detail::reserveFrame(*f, pool.threads(), detail::Reserve::Everything);
        detail::runGeometry(*f, detail::referenceKernels(), pool);
        return f;
    };
    const auto all = frame(true), grown = frame(false);
    bool grew = false;
    ASSERT_EQ(all->chunks.size(), grown->chunks.size());
    for (std::size_t c = 0; c < all->chunks.size(); ++c) {
        const auto &a = all->chunks[c], &b = grown->chunks[c];
        grew |= b.tris.size() > b.triangleEstimate / 4 + 16;
        ASSERT_EQ(a.tris.size(), b.tris.size()) << "chunk " << c;
        ASSERT_EQ(std::memcmp(a.tris.data(), b.tris.data(), a.tris.size() * sizeof(raster::ScreenTriangle)), 0) << "chunk " << c;
        ASSERT_EQ(a.binEntries.size(), b.binEntries.size()) << "chunk " << c;
        ASSERT_EQ(std::memcmp(a.binEntries.data(), b.binEntries.data(), a.binEntries.size() * 4), 0) << "chunk " << c;
    }
    EXPECT_TRUE(grew) << "no chunk kept more than a quarter: the test grows nothing";
    RenderOptions o;
    o.threads = 2;
    CpuRenderer prepared(o), oneShot(o);
    Image ia, ib;
    prepared.prepare(s, ia);
    prepared.render(s, ia);
    oneShot.render(s, ib);
    EXPECT_EQ(ia.rgb, ib.rgb);
}

TEST(WorkerPool, RunsEveryIndexOnceWhoeverTakesIt) {
    // Each slot owns a contiguous range and takes from its front, then from the back of the
    // others': whatever the split, every index in [0, n) runs exactly once. Uneven costs (every
    // seventh index spins ~50 µs) make slots finish their own ranges at different times, so the
    // taking from the back is exercised too; the slot an index ran on is recorded.
    for (int threads : {1, 2, 3, 5}) {
        detail::WorkerPool pool(threads);
        for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7},
                              std::size_t{64}, std::size_t{1000}}) {
            for (int call = 0; call < 3; ++call) {  // the ranges are reset per call
                std::vector<std::atomic<int>> runs(n);
                std::vector<int> slotOf(n, -1);
                pool.forEach(n, [&](std::size_t i, int slot) {
                    runs[i].fetch_add(1, std::memory_order_relaxed);
                    slotOf[i] = slot;
                    if (i % 7 == 0) {
                        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
                        while (std::chrono::steady_clock::now() < until) {
                        }
                    }
                });
                for (std::size_t i = 0; i < n; ++i) {
                    ASSERT_EQ(runs[i].load(), 1) << threads << " threads, n " << n << ", index " << i;
                    ASSERT_GE(slotOf[i], 0);
                    ASSERT_LT(slotOf[i], threads);
                }
            }
        }
    }
}
