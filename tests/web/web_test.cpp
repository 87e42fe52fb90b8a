// The browser build (make web) in Debian's Chromium, headless, WebGL 2 on SwiftShader: the page is
// driven once by tests/web/drive.js (playwright-core) as a user would, and what it saw is checked
// here against the native tools: the canvas against `shadelab render --backend cpu` of the scene
// the page shows, within the GL parity bound; the probe panel against `shadelab probe --json`.
// Skips without the web build, node or playwright-core (make test-web builds and installs them),
// unless SHADELAB_REQUIRE_WEB is set.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace fs = std::filesystem;
using shadelab::test::Png;

namespace {

// The page: SHADELAB_WEB_SITE from the environment (make test-web), else the build's default.
const fs::path kSite = std::getenv("SHADELAB_WEB_SITE") ? std::getenv("SHADELAB_WEB_SITE") : SHADELAB_WEB_SITE;
const fs::path kNodeModules = SHADELAB_NODE_MODULES;
const fs::path kSource = SHADELAB_SOURCE_DIR;
fs::path out;  // what the driver wrote
std::string skipWhy, driverLog;

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

// The chapter's tour steps the page is driven through, one a section (1 the first): "4,13,24".
const char* const kTourSteps[] = {"positional-light", "shininess", "phong-shading"};
std::string tourSteps() {
    const nlohmann::json tour = readJson(kSource / "tours/chapter10.json");
    std::string steps;
    for (const char* id : kTourSteps)
        for (std::size_t i = 0; i < tour.at("steps").size(); ++i)
            if (tour["steps"][i].at("id") == id) steps += (steps.empty() ? "" : ",") + std::to_string(i + 1);
    return steps;
}

// The page is served (web/serve.py on a free port) and driven once for the whole suite.
class Page : public ::testing::Environment {
public:
    void SetUp() override {
        if (!fs::exists(kSite / "shadelab.wasm")) skipWhy = "no browser build in " + kSite.string() + " (make web)";
        else if (shadelab::test::runCommand("command -v node").code != 0) skipWhy = "node is not installed";
        else if (!fs::exists(kNodeModules / "playwright-core")) skipWhy = "playwright-core is not in " + kNodeModules.string() + " (make web)";
        else if (!fs::exists("/usr/bin/chromium")) skipWhy = "chromium is not installed (/usr/bin/chromium)";
        if (!skipWhy.empty()) return;
        out = fs::temp_directory_path() / ("shadelab-web-" + std::to_string(getpid()));
        fs::remove_all(out);
        fs::create_directories(out);
        // The server, its address on its first line.
        int fds[2];
        if (pipe(fds) != 0) return;
        server_ = fork();
        if (server_ == 0) {
            dup2(fds[1], 1);
            close(fds[0]);
            execlp("python3", "python3", (kSource / "web/serve.py").c_str(), kSite.c_str(), "0", static_cast<char*>(nullptr));
            _exit(127);
        }
        close(fds[1]);
        std::string url;
        char c;
        while (read(fds[0], &c, 1) == 1 && c != '\n') url += c;
        close(fds[0]);
        if (url.rfind("http://", 0) != 0) {
            driverLog = "web/serve.py did not start: '" + url + "'";
            return;
        }
        const std::string cmd = "NODE_PATH=" + kNodeModules.string() + " timeout 600 node " + (kSource / "tests/web/drive.js").string() +
                                " " + url + " " + out.string() + " " + (kSource / "scenes/lights.json").string() + " " + tourSteps();
        driverLog = shadelab::test::runCommand(cmd).out;
    }
    void TearDown() override {
        if (server_ > 0) {
            kill(server_, SIGTERM);
            waitpid(server_, nullptr, 0);
        }
        // Kept where a test failed, or with SHADELAB_WEB_KEEP=1 (to look at what the page drew).
        if (!out.empty() && !::testing::UnitTest::GetInstance()->Failed() && !std::getenv("SHADELAB_WEB_KEEP")) fs::remove_all(out);
        else if (!out.empty()) std::printf("the page's files are kept in %s\n", out.c_str());
    }

private:
    pid_t server_ = -1;
};

class Web : public ::testing::Test {
protected:
    void SetUp() override {
        if (!skipWhy.empty()) {
            if (std::getenv("SHADELAB_REQUIRE_WEB")) FAIL() << "SHADELAB_REQUIRE_WEB is set but " << skipWhy;
            GTEST_SKIP() << skipWhy;
        }
    }
    static shadelab::test::RunResult cli(const std::string& args) {
        return shadelab::test::runCommand(std::string(SHADELAB_BINARY) + " " + args);
    }
    // The native CPU renderer's image of a scene the page wrote.
    static Png cpuImage(const std::string& scene) {
        const fs::path png = out / (scene + "-native.png");
        const auto r = cli("render " + (out / scene).string() + " --backend cpu -o " + png.string());
        EXPECT_EQ(r.code, 0) << r.out;
        return shadelab::test::loadPng(png);
    }
};

// The GL parity bound (tests/gl/parity_test.cpp): where both cover a pixel with the same surface,
// at most 1/255 per channel; pixels that differ by more (edges rasterized apart) at most 0.1 %.
struct Parity {
    int maxDiff = 0;       // over every pixel (edges rasterized apart included)
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // where the pixels beyond 1/255 are
    double meanDiff = 0.0, beyond = 0.0;  // beyond: the fraction of pixels more than 1/255 apart
};

Parity compare(const Png& a, const Png& b) {
    Parity p;
    long long sum = 0, far = 0;
    for (int y = 0; y < a.h; ++y)
        for (int x = 0; x < a.w; ++x) {
            int m = 0;
            for (int k = 0; k < 3; ++k) {
                const int d = std::abs(int(a.px(x, y)[k]) - int(b.px(x, y)[k]));
                sum += d;
                m = std::max(m, d);
            }
            if (m > 1) {
                ++far;
                p.x0 = std::min(p.x0, x), p.y0 = std::min(p.y0, y), p.x1 = std::max(p.x1, x), p.y1 = std::max(p.y1, y);
            }
            p.maxDiff = std::max(p.maxDiff, m);
        }
    p.meanDiff = double(sum) / (3.0 * a.w * a.h);
    p.beyond = double(far) / (double(a.w) * a.h);
    return p;
}

// The view less its top and bottom kLabelRows rows, where the viewer writes the pane's label and
// the frame rate over the image.
constexpr int kLabelRows = 32;

Png withoutLabels(const Png& p) {
    Png c;
    c.w = p.w;
    c.h = std::max(p.h - 2 * kLabelRows, 0);
    c.rgb.assign(p.rgb.begin() + static_cast<std::ptrdiff_t>(kLabelRows) * p.w * 3,
                 p.rgb.begin() + static_cast<std::ptrdiff_t>(kLabelRows + c.h) * p.w * 3);
    return c;
}

void expectParity(const Png& pageShot, const Png& nativeImage, const char* what) {
    ASSERT_GT(pageShot.w, 0) << what << ": the page's screenshot does not read";
    ASSERT_EQ(pageShot.w, nativeImage.w) << what;
    ASSERT_EQ(pageShot.h, nativeImage.h) << what;
    const Png page = withoutLabels(pageShot), native = withoutLabels(nativeImage);
    const Parity p = compare(page, native);
    std::printf("[web] %s: %.4f %% of pixels beyond 1/255 (at most %d/255, within x %d…%d, y %d…%d below the label rows), mean %.4f/255\n",
                what, 100.0 * p.beyond, p.maxDiff, p.x0, p.x1, p.y0, p.y1, p.meanDiff);
    // The parity tests' bound: 1/255 where both cover a pixel with the same surface, and at most
    // 0.1 % of the pixels covered apart (at an edge), which may differ by anything.
    EXPECT_LE(p.beyond, 0.001) << what;
    EXPECT_LT(p.meanDiff, 0.05) << what;
}

int changedPixels(const Png& a, const Png& b) {
    EXPECT_EQ(a.rgb.size(), b.rgb.size());
    if (a.rgb.size() != b.rgb.size()) return 0;
    int n = 0;
    for (std::size_t i = 0; i + 2 < a.rgb.size(); i += 3)
        if (a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2]) ++n;
    return n;
}

TEST_F(Web, ThePageLoadsWithoutConsoleErrors) {
    ASSERT_TRUE(fs::exists(out / "console.json")) << driverLog;
    int errors = 0;
    for (const auto& m : readJson(out / "console.json")) {
        const std::string type = m.at("type"), text = m.at("text");
        // SwiftShader's note on its own readback of the canvas for the screenshots (ANGLE's
        // debug output) is the one warning expected; anything else counts.
        if (type == "log" || (type == "warning" && text.find("GPU stall due to ReadPixels") != std::string::npos)) continue;
        ADD_FAILURE() << type << ": " << text;
        ++errors;
    }
    EXPECT_EQ(errors, 0) << driverLog;
    EXPECT_TRUE(fs::exists(out / "timing.json")) << "the driver did not finish: " << driverLog;
}

// The default scene, as the gl backend draws it on WebGL 2, is the CPU renderer's image of it.
TEST_F(Web, TheCanvasIsTheCpuRenderersImage) {
    ASSERT_TRUE(fs::exists(out / "scene.json")) << driverLog;
    const nlohmann::json scene = readJson(out / "scene.json");
    EXPECT_EQ(scene.at("objects").size(), 3u);  // the default scene
    expectParity(shadelab::test::loadPng(out / "default.png"), cpuImage("scene.json"), "default scene, gl on WebGL 2");
}

// The GL code window's program in the page, for the view it shows: compiled here as strictly as it
// promises and run headless, it draws the page's scene as the native gl backend does (in a build
// without the GL backends, within the parity bound of the CPU renderer's image).
TEST_F(Web, TheGlCodeOfThePageBuildsAndDrawsItsView) {
    ASSERT_TRUE(fs::exists(out / "code.c")) << driverLog;
    const fs::path exe = out / "code", png = out / "code.png", native = out / "code-native.png";
    auto r = shadelab::test::runCommand("cc -std=c99 -pedantic -Wall -Wextra -Werror -DHEADLESS=1 " + (out / "code.c").string() +
                                        " $(pkg-config --cflags --libs egl gl) -lm -o " + exe.string());
    ASSERT_EQ(r.code, 0) << r.out;
    r = shadelab::test::runCommand(exe.string() + " " + png.string());
    ASSERT_EQ(r.code, 0) << r.out;
    r = cli("render " + (out / "scene.json").string() + (SHADELAB_TESTS_WITH_GL ? " --backend gl" : " --backend cpu") + " -o " +
            native.string());
    ASSERT_EQ(r.code, 0) << r.out;
    expectParity(shadelab::test::loadPng(png), shadelab::test::loadPng(native), "the page's GL code, built and run here, against gl");
}

// Dragging the shininess slider changes the scene and the image, and the new image is again
// the CPU renderer's.
TEST_F(Web, ASliderChangesTheImage) {
    ASSERT_TRUE(fs::exists(out / "slider.json")) << driverLog;
    const double before = readJson(out / "scene.json").at("materials").at("blue").at("shininess");
    const double after = readJson(out / "slider.json").at("materials").at("blue").at("shininess");
    EXPECT_EQ(before, 40.0);
    EXPECT_LT(after, before);
    const Png a = shadelab::test::loadPng(out / "default.png"), b = shadelab::test::loadPng(out / "slider.png");
    EXPECT_GT(changedPixels(a, b), 5000);
    expectParity(b, cpuImage("slider.json"), "after the slider, gl on WebGL 2");
}

// A click on the canvas opens the probe with `shadelab probe --json`'s data for that pixel.
TEST_F(Web, TheProbeAnswersAClickAsTheCliDoes) {
    ASSERT_TRUE(fs::exists(out / "probe.json")) << driverLog;
    const nlohmann::json click = readJson(out / "click.json"), panel = readJson(out / "probe.json");
    const auto r = cli("probe " + (out / "probe-scene.json").string() + " --pixel " + std::to_string(click.at("x").get<int>()) + "," +
                       std::to_string(click.at("y").get<int>()) + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(panel.at("hit").get<bool>());
    EXPECT_EQ(panel, nlohmann::json::parse(r.out));
}

// The cpu backend runs in WebAssembly (the scalar reference, single-threaded): its image is the
// native renderer's within the fast path's bound (1/255).
TEST_F(Web, TheCpuBackendInTheBrowserIsTheNativeOne) {
    ASSERT_TRUE(fs::exists(out / "cpu.json")) << driverLog;
    const Png page = withoutLabels(shadelab::test::loadPng(out / "cpu.png")), native = withoutLabels(cpuImage("cpu.json"));
    ASSERT_EQ(page.w, native.w);
    ASSERT_EQ(page.h, native.h);
    EXPECT_LE(shadelab::test::maxDifference(page, native), 1);
}

// The path tracer runs in the page (WebAssembly: one thread, the page's own BVH instead of
// Embree): after 2 samples per pixel it shows the CLI's 2-sample image of the same scene. Its
// random numbers are drawn from (seed, pixel, sample) alone, so a pixel's paths are the native
// ones wherever the two BVHs' hits agree to the bit, and nearly so elsewhere (a hit's distance
// rounded apart can send a path another way): most pixels are the same, and the image's mean
// is the same within its noise.
TEST_F(Web, ThePathTracerRunsInThePage) {
    ASSERT_TRUE(fs::exists(out / "pathtrace.json")) << driverLog;
    EXPECT_EQ(readJson(out / "pathtrace-state.json").at("samples").get<int>(), 2);
    const fs::path png = out / "pathtrace-native.png";
    const auto r = cli("render " + (out / "pathtrace.json").string() + " --backend pathtrace --samples 2 --supersample 1 -o " + png.string());
    ASSERT_EQ(r.code, 0) << r.out;
    const Png page = withoutLabels(shadelab::test::loadPng(out / "pathtrace.png")), native = withoutLabels(shadelab::test::loadPng(png));
    ASSERT_EQ(page.w, native.w);
    ASSERT_EQ(page.h, native.h);
    long long same = 0, sumPage = 0, sumNative = 0;
    for (int y = 0; y < page.h; ++y)
        for (int x = 0; x < page.w; ++x) {
            int m = 0;
            for (int k = 0; k < 3; ++k) {
                m = std::max(m, std::abs(int(page.px(x, y)[k]) - int(native.px(x, y)[k])));
                sumPage += page.px(x, y)[k];
                sumNative += native.px(x, y)[k];
            }
            if (m <= 1) ++same;
        }
    const double fraction = double(same) / (double(page.w) * page.h), ratio = double(sumPage) / double(sumNative);
    std::printf("[web] path tracer: %.2f %% of pixels within 1/255 of the CLI's, mean %.4f× the CLI's\n", 100.0 * fraction, ratio);
    EXPECT_GT(fraction, 0.9);
    EXPECT_NEAR(ratio, 1.0, 0.01);
    EXPECT_GT(changedPixels(page, withoutLabels(shadelab::test::loadPng(out / "cpu.png"))), 1000);  // not the local model's image
}

// A scene file dropped on the canvas opens (after the page asked whether to discard the change).
TEST_F(Web, ADroppedSceneFileOpens) {
    ASSERT_TRUE(fs::exists(out / "dropped.json")) << driverLog;
    const nlohmann::json dropped = readJson(out / "dropped.json"), file = readJson(kSource / "scenes/lights.json");
    EXPECT_EQ(dropped.at("lights"), file.at("lights"));
}

// Hostile files dropped on the page: a 200 MB model refused by its size before it is read, a
// scene nested 100,000 deep and a malformed glTF refused with their located messages; each
// time the scene shown stays and the page goes on drawing.
TEST_F(Web, HostileDroppedFilesAreRefusedAndThePageGoesOn) {
    ASSERT_TRUE(fs::exists(out / "hostile.json")) << driverLog;
    const nlohmann::json h = readJson(out / "hostile.json");
    ASSERT_EQ(h.size(), 3u) << h.dump(2);
    for (const auto& e : h) {
        const std::string status = e.at("status").get<std::string>();
        EXPECT_NE(status.find(e.at("expect").get<std::string>()), std::string::npos) << e.dump(2);
        EXPECT_TRUE(e.at("sameScene").get<bool>()) << e.dump(2);
        EXPECT_TRUE(e.at("drew").get<bool>()) << e.dump(2);
    }
    EXPECT_NE(h[0].at("status").get<std::string>().find("huge.obj: 200 MB"), std::string::npos) << h[0].dump(2);
    EXPECT_NE(h[2].at("status").get<std::string>().find("bad.gltf:1:"), std::string::npos) << h[2].dump(2);  // located
}

// ?figure= with a number no gallery figure has: the page still opens, and says why.
TEST_F(Web, AnUnknownFigureIsNamedAndThePageOpens) {
    ASSERT_TRUE(fs::exists(out / "bad-figure.json")) << driverLog;
    const nlohmann::json s = readJson(out / "bad-figure.json");
    EXPECT_NE(s.at("status").get<std::string>().find("no gallery figure is numbered 99-99"), std::string::npos) << s.dump();
    EXPECT_GT(s.at("frames").get<int>(), 0) << s.dump();
}

// The page in Korean (?lang=ko): the panel's labels change, the view does not.
TEST_F(Web, ThePageSpeaksKorean) {
    ASSERT_TRUE(fs::exists(out / "ko.png")) << driverLog;
    const Png en = shadelab::test::loadPng(out / "en.png"), ko = shadelab::test::loadPng(out / "ko.png");
    ASSERT_EQ(en.w, ko.w);
    ASSERT_EQ(en.h, ko.h);
    const nlohmann::json view = readJson(out / "view.json");  // the view's rectangle on the page
    const int vx = view.at("x"), vy = view.at("y"), vw = view.at("w"), vh = view.at("h");
    int panel = 0, inView = 0;
    for (int y = 0; y < en.h; ++y)
        for (int x = 0; x < en.w; ++x) {
            bool same = true;
            for (int k = 0; k < 3; ++k) same = same && en.px(x, y)[k] == ko.px(x, y)[k];
            if (same) continue;
            if (y < vy) continue;  // the page's own header (its text changes language too)
            if (x < vx) ++panel;
            else if (x < vx + vw && y >= vy + 40 && y < vy + vh - 40) ++inView;  // less the labels at its top and bottom
        }
    EXPECT_GT(panel, 3000);
    EXPECT_EQ(inView, 0);
    const nlohmann::json t = readJson(out / "timing.json");
    std::printf("[web] wasm %.2f MB; page loaded in %.0f ms; pane frame %.1f ms (gl), %.1f ms (cpu); %.1f frames/s while dragging (gl)\n",
                t.at("wasm_bytes").get<double>() / 1e6, t.at("load_ms").get<double>(), t.at("gl_ms").get<double>(),
                t.at("cpu_ms").get<double>(), t.value("drag_fps", 0.0));
}

// The page's own words are the catalogue's, in the viewer's language: English at first (the
// browser's language, en-US here), Korean with ?lang=ko — the chapter's title 「조명과 음영」 —
// and English again after the L key switched the viewer.
TEST_F(Web, ThePagesOwnWordsFollowTheViewersLanguage) {
    ASSERT_TRUE(fs::exists(out / "page-ko-l.json")) << driverLog;
    const nlohmann::json en = readJson(out / "page-en.json"), ko = readJson(out / "page-ko.json"), back = readJson(out / "page-ko-l.json");
    EXPECT_EQ(en.at("lang"), "en");
    EXPECT_EQ(ko.at("lang"), "ko");
    EXPECT_EQ(back.at("lang"), "en");
    const std::string enHeader = en.at("header"), koHeader = ko.at("header"), koTitle = ko.at("title");
    EXPECT_NE(enHeader.find("The chapter's lighting and shading, live"), std::string::npos) << enHeader;
    EXPECT_NE(koTitle.find("「조명과 음영」"), std::string::npos) << koTitle;
    EXPECT_NE(koHeader.find("「조명과 음영」"), std::string::npos) << koHeader;
    EXPECT_EQ(koHeader.find("The chapter"), std::string::npos) << koHeader;
    EXPECT_EQ(koHeader.find("셰이딩"), std::string::npos) << koHeader;  // the chapter's title is 조명과 음영
    EXPECT_EQ(back.at("header"), en.at("header"));
    EXPECT_EQ(back.at("title"), en.at("title"));
}

// The tour in the page (?tour=chapter10&lang=ko), a step of each section: each opens with its
// task not done, Next reaches the next step, Show me does the task, the page reopened resumes at
// the last step; and each step's view is the native viewer's of the same step at the same size
// (within the parity bound of gl on WebGL 2 against gl native).
TEST_F(Web, TheTourRunsInThePageAsInTheViewer) {
    ASSERT_TRUE(fs::exists(out / "tour3-done.json")) << driverLog;
    const nlohmann::json tour = readJson(kSource / "tours/chapter10.json");
    for (int k = 0; k < 3; ++k) {
        const std::string n = std::to_string(k + 1);
        SCOPED_TRACE(kTourSteps[k]);
        const nlohmann::json at = readJson(out / ("tour" + n + ".json")), done = readJson(out / ("tour" + n + "-done.json"));
        EXPECT_EQ(at.at("id"), kTourSteps[k]);
        EXPECT_EQ(at.at("section"), std::string("10.") + std::to_string(k + 1));
        EXPECT_FALSE(at.at("task").at("done").get<bool>()) << at.dump();
        EXPECT_TRUE(done.at("task").at("done").get<bool>()) << done.dump();
#ifdef SHADELAB_VIEW_BINARY
        // The native viewer at this step, the page's view size.
        const nlohmann::json view = readJson(out / ("tour" + n + "-view.json"));
        const int w = view.at("w"), h = view.at("h"), step = at.at("step");
        const fs::path script = out / ("native" + n + ".txt"), png = out / ("native" + n + ".png");
        std::ofstream(script) << "language ko\nsettle\nviewport " << png.string() << "\n";
        const auto r = shadelab::test::runCommand("XDG_CONFIG_HOME=" + (out / "config").string() + " xvfb-run -a -s '-screen 0 " +
                                                  std::to_string(w + 600) + "x" + std::to_string(h + 100) + "x24' " + SHADELAB_VIEW_BINARY +
                                                  " --tour " + (kSource / "tours/chapter10.json").string() + " --tour-step " +
                                                  std::to_string(step) + " --backend gl --size " + std::to_string(w) + "x" +
                                                  std::to_string(h) + " --script " + script.string());
        ASSERT_EQ(r.code, 0) << r.out;
        expectParity(shadelab::test::loadPng(out / ("tour" + n + ".png")), shadelab::test::loadPng(png),
                     ("tour step " + std::to_string(step) + " " + kTourSteps[k] + ", page against the viewer").c_str());
#endif
    }
    const nlohmann::json resumed = readJson(out / "tour-resumed.json");
    EXPECT_EQ(resumed.at("id"), kTourSteps[2]);  // where the last visit left it (local storage)
    const nlohmann::json bad = readJson(out / "bad-tour.json");
    EXPECT_NE(bad.at("status").get<std::string>().find("none-such.json"), std::string::npos) << bad.dump();
}

// Touch: a finger dragged orbits the camera, two spread apart bring it nearer, a tap probes.
TEST_F(Web, TouchOrbitsZoomsAndProbes) {
    ASSERT_TRUE(fs::exists(out / "touch.json")) << driverLog;
    const nlohmann::json t = readJson(out / "touch.json");
    auto distance = [](const nlohmann::json& cam) {
        double d = 0.0;
        for (int i = 0; i < 3; ++i) d += std::pow(cam.at("eye")[i].get<double>() - cam.at("target")[i].get<double>(), 2);
        return std::sqrt(d);
    };
    EXPECT_NE(t.at("orbited").at("eye"), t.at("before").at("eye")) << t.dump();
    EXPECT_NEAR(distance(t.at("orbited")), distance(t.at("before")), 1e-3) << "an orbit keeps the distance";
    EXPECT_LT(distance(t.at("zoomed")), distance(t.at("orbited")) - 0.05) << t.dump();
    EXPECT_TRUE(t.at("probeBefore").is_null()) << "a drag or a pinch is no click";
    ASSERT_TRUE(t.at("probe").is_object()) << t.dump();
}

// The canvas fills the window below the header at a phone's, a tablet's and a projector's size,
// with no scroll bar; on the phone the panel folds to a button over a view as wide as the window.
TEST_F(Web, ThePageFillsTheWindowAtEverySize) {
    ASSERT_TRUE(fs::exists(out / "sizes.json")) << driverLog;
    const nlohmann::json s = readJson(out / "sizes.json");
    for (const char* name : {"phone", "tablet", "projector"}) {
        SCOPED_TRACE(name);
        const nlohmann::json& z = s.at(name);
        const double W = z.at("window")[0], H = z.at("window")[1];
        EXPECT_NEAR(z.at("canvas")[0].get<double>(), W, 1.0);
        EXPECT_NEAR(z.at("canvas")[1].get<double>() + z.at("top").get<double>(), H, 1.0);
        EXPECT_LE(z.at("scroll")[0].get<double>(), W) << "a horizontal scroll bar";
        EXPECT_LE(z.at("scroll")[1].get<double>(), H) << "a vertical scroll bar";
        EXPECT_GT(z.at("view").at("w").get<double>(), 0.0);
    }
    EXPECT_EQ(s.at("phone").at("view").at("x").get<double>(), 0.0) << "the panel folds away on a phone";
    EXPECT_FALSE(s.at("phone").at("panel").is_null());
    EXPECT_FALSE(s.at("phoneOpened").at("shininess").is_null()) << "the folded panel opens with its controls";
    EXPECT_TRUE(s.at("tablet").at("panel").is_null()) << "a tablet has room for the panel";
    EXPECT_GT(s.at("tablet").at("view").at("x").get<double>(), 0.0);
}

// Every word web/index.html shows is a msgid apps/view/main_web.cpp marks for the catalogue, and
// po/ko.po has its Korean (the page fills its data-msgid elements through shadelab_tr()).
TEST(WebPage, EveryWordOfThePageIsInTheCatalogue) {
    const std::string html = slurp(kSource / "web/index.html"), code = slurp(kSource / "apps/view/main_web.cpp"),
                      po = slurp(kSource / "po/ko.po");
    ASSERT_FALSE(html.empty());
    // The msgids main_web.cpp marks: N_("…" "…"), the adjacent literals joined.
    std::vector<std::string> marked;
    const std::regex mark(R"re(N_\(((?:\s*"(?:[^"\\]|\\.)*")+)\))re");
    const std::regex literal(R"re("((?:[^"\\]|\\.)*)")re");
    for (std::sregex_iterator it(code.begin(), code.end(), mark), end; it != end; ++it) {
        const std::string lits = (*it)[1];
        std::string id;
        for (std::sregex_iterator l(lits.begin(), lits.end(), literal); l != end; ++l) id += (*l)[1];
        marked.push_back(id);
    }
    int words = 0;
    const std::regex attr(R"re(data-msgid="([^"]*)")re");
    for (std::sregex_iterator it(html.begin(), html.end(), attr), end; it != end; ++it, ++words) {
        const std::string id = (*it)[1];
        EXPECT_NE(std::find(marked.begin(), marked.end(), id), marked.end()) << "not marked in apps/view/main_web.cpp: " << id;
        const std::size_t at = po.find("\nmsgid \"" + id + "\"\n");
        ASSERT_NE(at, std::string::npos) << "not in po/ko.po: " << id;
        const std::size_t str = po.find("msgstr \"", at);
        EXPECT_NE(po.compare(str, 9, "msgstr \"\""), 0) << "no Korean in po/ko.po for: " << id;
    }
    EXPECT_GE(words, 2);
}

}  // namespace

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    ::testing::AddGlobalTestEnvironment(new Page);
    const int code = RUN_ALL_TESTS();
    if (code == 0 && !skipWhy.empty() && !std::getenv("SHADELAB_REQUIRE_WEB")) {
        std::printf("skipped: %s\n", skipWhy.c_str());
        return 77;  // CTest's SKIP_RETURN_CODE
    }
    return code;
}
