// shadelab-view under Xvfb: scripted runs whose images are checked on their pixels, the probe
// panel's data against `shadelab probe --json`, Korean labels, bad input, and one run driven by
// real X input (xdotool). Skips without Xvfb unless SHADELAB_REQUIRE_VIEWER is set (CI sets it).
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include "test_util.h"

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

namespace {

// Real input reaches a viewer built with AddressSanitizer several times more slowly (its frames
// take longer): the waits below stretch by this factor there (make test-asan).
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSlow = 4;
#else
constexpr int kSlow = 1;
#endif
std::string secs(double s) { return std::to_string(s * kSlow); }
std::chrono::milliseconds ms(int n) { return std::chrono::milliseconds(n * kSlow); }

using shadelab::test::Png;
using shadelab::test::RunResult;
RunResult run(const std::string& cmd) { return shadelab::test::runCommand(cmd); }
Png load(const fs::path& p) { return shadelab::test::loadPng(p); }

using shadelab::test::maxDifference;

// One X server for the whole suite (Xvfb picks a free display number).
class XServer : public ::testing::Environment {
public:
    void SetUp() override {
        if (run("command -v Xvfb").code != 0) return;
        // A display number of its own (tests run side by side), ready when its socket appears.
        for (int attempt = 0; attempt < 20 && display_.empty(); ++attempt) {
            const int n = 100 + static_cast<int>((getpid() * 7 + attempt * 13) % 800);
            if (fs::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
            std::string name(1, ':');
            name += std::to_string(n);
            pid_ = fork();
            if (pid_ == 0) {
                const int null = open("/dev/null", O_WRONLY);
                dup2(null, 1);
                dup2(null, 2);
                execlp("Xvfb", "Xvfb", name.c_str(), "-screen", "0", "1920x1080x24", "-nolisten", "tcp", "-noreset",
                       static_cast<char*>(nullptr));
                _exit(127);
            }
            const std::string socket = "/tmp/.X11-unix/X" + std::to_string(n);
            for (int i = 0; i < 100; ++i) {
                if (fs::exists(socket)) {
                    display_ = name;
                    break;
                }
                if (waitpid(pid_, nullptr, WNOHANG) == pid_) break;  // it did not start (the number was taken)
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
            if (display_.empty() && waitpid(pid_, nullptr, WNOHANG) == 0) {
                kill(pid_, SIGTERM);
                waitpid(pid_, nullptr, 0);
            }
        }
        if (!display_.empty()) setenv("DISPLAY", display_.c_str(), 1);
    }
    void TearDown() override {
        if (pid_ > 0) {
            kill(pid_, SIGTERM);
            waitpid(pid_, nullptr, 0);
        }
    }
    static const std::string& display() { return display_; }

private:
    pid_t pid_ = -1;
    static inline std::string display_;
};

class View : public ::testing::Test {
protected:
    void SetUp() override {
        if (XServer::display().empty()) {
            if (std::getenv("SHADELAB_REQUIRE_VIEWER")) FAIL() << "no Xvfb, and SHADELAB_REQUIRE_VIEWER is set";
            GTEST_SKIP() << "no Xvfb (install xvfb, or run scripts/install-deps.sh)";
        }
        dir_ = fs::temp_directory_path() / ("shadelab_view_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string scene(const std::string& name) const { return std::string(SHADELAB_SOURCE_DIR) + "/scenes/" + name; }
    // Runs the viewer on `sceneFile` with the script's lines.
    // Pane i of n in view v (its columns as the view divides them: dividers at i/n of the width)
    // against `shadelab COMMAND` at the pane's size: the largest difference of a channel (256, more
    // than any, when the command fails or the sizes differ).
    int paneAgainstCli(const Png& v, int i, int n, const std::string& command) {
        const int x0 = i == 0 ? 0 : static_cast<int>(std::lround(static_cast<float>(i) / static_cast<float>(n) * static_cast<float>(v.w)));
        const int x1 = i + 1 == n ? v.w : static_cast<int>(std::lround(static_cast<float>(i + 1) / static_cast<float>(n) * static_cast<float>(v.w)));
        const RunResult r = cli(command + " --width " + std::to_string(x1 - x0) + " --height " + std::to_string(v.h) + " -o " + path("p.png"));
        if (r.code != 0) {
            ADD_FAILURE() << r.out;
            return 256;
        }
        const Png p = load(path("p.png"));
        if (p.w != x1 - x0 || p.h != v.h) return 256;
        int worst = 0;
        for (int y = 0; y < p.h; ++y)
            for (int x = 0; x < p.w; ++x)
                for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(v.px(x0 + x, y)[c]) - int(p.px(x, y)[c])));
        return worst;
    }
    RunResult view(const std::string& sceneFile, const std::string& script, const std::string& size = "640x400",
                   const std::string& extra = "") {
        std::ofstream(dir_ / "script.txt") << script;
        // gl unless the test says: without --backend the viewer starts on cpu where GL is llvmpipe
        // (View.StartsOnTheFasterRendererOfTheMachine).
        const std::string backend = extra.find("--backend") == std::string::npos ? " --backend gl" : "";
        return run(std::string(SHADELAB_VIEW_BINARY) + " " + sceneFile + " --size " + size + " --script " + path("script.txt") + backend + " " + extra);
    }
    RunResult cli(const std::string& args) { return run(std::string(SHADELAB_BINARY) + " " + args); }
    fs::path dir_;
};

// The view's pixels are `shadelab render --backend gl` of the scene it saves, within 1/255 (the
// same shaders in a window's context instead of a headless one), and `--backend cpu`'s exactly.
TEST_F(View, ViewportEqualsTheRendererOfTheSavedScene) {
    for (const std::string s : {"shading.json", "lights.json", "teapot.json", "materials.json"}) {
        for (const std::string backend : {"gl", "cpu"}) {
            SCOPED_TRACE(s + " " + backend);
            const RunResult r = view(scene(s), "backend " + backend + "\nwait 1\nviewport " + path("v.png") + "\nsave-scene " + path("saved.json") + "\n");
            ASSERT_EQ(r.code, 0) << r.out;
            ASSERT_EQ(cli("render " + path("saved.json") + " --backend " + backend + " -o " + path("r.png")).code, 0);
            const Png v = load(path("v.png")), ref = load(path("r.png"));
            // The view has the scene's aspect, as wide or as tall as the 640 × 400 area allows.
            ASSERT_TRUE(v.w == 640 || v.h == 400) << v.w << "×" << v.h;
            ASSERT_EQ(ref.w, v.w);
            ASSERT_EQ(ref.h, v.h);
            EXPECT_LE(maxDifference(v, ref), backend == "cpu" ? 0 : 1);
        }
    }
}

// gl-fixed draws in the window's compatibility context too: Gouraud shading, Blinn-Phong, the provoking
// vertex for flat faces, as `shadelab render --backend gl-fixed` draws them.
TEST_F(View, FixedFunctionDrawsInTheWindow) {
    const RunResult r = view(scene("shading.json"), "backend gl-fixed\nset render.shading=gouraud\nset render.reflection=blinn-phong\nset render.flat_source=provoking\n"
                                                    "set objects.2.shading=gouraud\nviewport " + path("v.png") + "\nsave-scene " + path("s.json") + "\n");
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_EQ(cli("render " + path("s.json") + " --backend gl-fixed -o " + path("r.png")).code, 0);
    const Png v = load(path("v.png")), ref = load(path("r.png"));
    ASSERT_EQ(v.w, ref.w);
    ASSERT_EQ(v.h, ref.h);
    EXPECT_LE(maxDifference(v, ref), 1);
}

// A changed coefficient changes the image where it must and nowhere else: a new material on the
// left sphere of shading.json changes pixels left of x = 345 only, and many of them.
TEST_F(View, ACoefficientChangesOnlyItsObject) {
    const RunResult r = view(scene("shading.json"),
                             "viewport " + path("a.png") + "\nset objects.0.material={\"kd\": [1, 0.2, 0]}\nviewport " + path("b.png") +
                                 "\nsave-scene " + path("b.json") + "\n",
                             "900x320");
    ASSERT_EQ(r.code, 0) << r.out;
    const Png a = load(path("a.png")), b = load(path("b.png"));
    ASSERT_EQ(a.w, 900);
    int changedLeft = 0, changedElsewhere = 0;
    for (int y = 0; y < a.h; ++y)
        for (int x = 0; x < a.w; ++x)
            if (std::memcmp(a.px(x, y), b.px(x, y), 3) != 0) (x < 345 ? changedLeft : changedElsewhere)++;  // the left sphere ends at x ≈ 325, the middle one starts at 355
    EXPECT_GT(changedLeft, 5000);
    EXPECT_EQ(changedElsewhere, 0);
    // And the changed view is the changed scene.
    ASSERT_EQ(cli("render " + path("b.json") + " --backend gl -o " + path("rb.png")).code, 0);
    EXPECT_LE(maxDifference(b, load(path("rb.png"))), 1);
}

// Clicking a pixel gives the data of `shadelab probe --json` for that pixel, from the same code.
TEST_F(View, TheProbePanelIsTheProbe) {
    for (const std::string shading : {"phong", "gouraud", "flat"}) {
        SCOPED_TRACE(shading);
        const RunResult r = view(scene("shading.json"), "set render.shading=" + shading + "\nclick 450 160\nwait 1\nprobe-json " + path("p.json") +
                                                            "\nsave-scene " + path("s.json") + "\nscreenshot " + path("shot.png") + "\n",
                                 "900x320");
        ASSERT_EQ(r.code, 0) << r.out;
        const RunResult p = cli("probe " + path("s.json") + " --pixel 450,160 --json");
        ASSERT_EQ(p.code, 0) << p.out;
        std::ifstream in(path("p.json"));
        const nlohmann::json panel = nlohmann::json::parse(in), probe = nlohmann::json::parse(p.out);
        EXPECT_TRUE(panel.at("hit").get<bool>());
        EXPECT_EQ(panel, probe);
    }
}

// The path tracer live: the pane adds a sample per pixel a pass off the UI thread; after N it is
// `shadelab render --backend pathtrace --samples N` of the scene it saves (at one sub-pixel, as
// the live view draws), byte for byte; an edit starts it again, and the new image is the CLI's too.
TEST_F(View, APathTracedPaneConvergesToTheClisImage) {
    // The limit raised after a trace stopped (2 → 3), and lowered under what a trace has (4 → 2):
    // either way the pane ends with exactly the samples asked.
    const RunResult r = view(scene("cornell-box.json"), "backend pathtrace\nsamples 2\nsamples 3\nviewport " + path("v3.png") +
                                                            "\nsave-scene " + path("s3.json") + "\nset lights.0.id=[2,2,2]\nsamples 4\nsamples 2\nviewport " +
                                                            path("v2.png") + "\nsave-scene " + path("s2.json") + "\n",
                             "160x160");
    ASSERT_EQ(r.code, 0) << r.out;
    for (const std::string n : {"3", "2"}) {
        SCOPED_TRACE(n);
        ASSERT_EQ(cli("render " + path("s" + n + ".json") + " --backend pathtrace --samples " + n + " --supersample 1 -o " + path("r.png")).code, 0);
        const Png v = load(path("v" + n + ".png")), ref = load(path("r.png"));
        ASSERT_EQ(v.w, ref.w);
        ASSERT_EQ(v.h, ref.h);
        EXPECT_EQ(v.rgb, ref.rgb);
    }
    EXPECT_NE(load(path("v3.png")).rgb, load(path("v2.png")).rgb);
}

// Without --backend the viewer starts on gl, or on cpu where the window's GL is drawn in software
// (llvmpipe, as here and in CI), and says so in the status line; either way the view is that
// renderer's image of the scene it saves.
TEST_F(View, StartsOnTheFasterRendererOfTheMachine) {
    std::ofstream(path("script.txt")) << "wait 1\nviewport " << path("v.png") << "\nsave-scene " << path("s.json") << "\nstatus "
                                      << path("status.txt") << "\n";
    const RunResult r = run(std::string(SHADELAB_VIEW_BINARY) + " " + scene("shading.json") + " --size 640x400 --script " + path("script.txt"));
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(path("status.txt"));
    const std::string status((std::istreambuf_iterator<char>(in)), {});
    const bool software = status.find("draws OpenGL in software") != std::string::npos;
    const std::string backend = software ? "cpu" : "gl";
    SCOPED_TRACE(status);
    if (software) {
        EXPECT_THAT(status, HasSubstr("starts on cpu"));
    }
    ASSERT_EQ(cli("render " + path("s.json") + " --backend " + backend + " -o " + path("r.png")).code, 0);
    EXPECT_LE(maxDifference(load(path("v.png")), load(path("r.png"))), software ? 0 : 1);
}

// Interactively the cpu backend draws on a thread of the pane's own and the UI shows the last
// finished frame meanwhile (`background on` in a script): edits made while a frame is being
// drawn are all in the frame that settles, which is `shadelab render` of the saved scene, byte
// for byte.
TEST_F(View, ACpuFrameDrawnOffTheUiThreadSettlesOnTheRenderersImage) {
    const RunResult r = view(scene("shadows.json"), "backend cpu\nbackend cpu\nbackground on\nwait 2\nset ambient=[0.3,0.2,0.1]\nwait 1\n"
                                                    "set lights.0.id=[0.5,0.5,0.5]\nsettle\nviewport " + path("v.png") + "\nsave-scene " +
                                                    path("s.json") + "\n",
                             "480x320");
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_EQ(cli("render " + path("s.json") + " --backend cpu -o " + path("r.png")).code, 0);
    const Png v = load(path("v.png")), ref = load(path("r.png"));
    ASSERT_EQ(v.w, ref.w);
    EXPECT_EQ(v.rgb, ref.rgb);
}

// A light dragged on the Cornell box (64 area-light samples, shadows: a frame of several hundred
// ms): while dragging, the pane is drawn at full size from part of the samples and its label says
// "refining k/64"; the partial image is not the exact one (its soft shadows are made of fewer
// hard ones). When the drag stops, the rest are added and the pane settles on the CLI's image of
// the saved scene, byte for byte, its label without "refining" — also after the drag resumed
// while the view was settling (the stale frame given up). cpu drawn off the UI thread (as
// interactively) and gl (its steps read back and summed).
TEST_F(View, ALightDraggedRefinesAtFullSizeAndSettlesOnTheClisImage) {
    for (const std::string backend : {"cpu", "gl"}) {
        SCOPED_TRACE(backend);
        const RunResult r = view(scene("cornell-box.json"),
                                 "backend " + backend + "\nbackground on\nsettle\ndrag on\nset lights.0.position=[2.6,5.485,2.6]\nwait 2\n"
                                 "set lights.0.position=[2.4,5.485,2.5]\nwait 2\nshown\nlabels " + path("dragging.txt") + "\nviewport " +
                                     path("partial.png") +
                                     // The drag stops, then resumes while the steps or the exact frame are drawn
                                     // (a cpu frame is then cancelled), then stops again.
                                     "\ndrag off\nwait 2\ndrag on\nset lights.0.position=[2.3,5.485,2.45]\nwait 2\n"
                                     "drag off\nsettle\nlabels " + path("settled.txt") + "\nviewport " +
                                     path("v.png") + "\nsave-scene " + path("s.json") + "\n",
                                 "400x400");
        ASSERT_EQ(r.code, 0) << r.out;
        auto text = [&](const std::string& f) {
            std::ifstream in(path(f));
            return std::string(std::istreambuf_iterator<char>(in), {});
        };
        EXPECT_THAT(text("dragging.txt"), HasSubstr("refining "));
        EXPECT_THAT(text("dragging.txt"), HasSubstr("/64"));
        EXPECT_THAT(text("settled.txt"), Not(HasSubstr("refining")));
        ASSERT_EQ(cli("render " + path("s.json") + " --backend " + backend + " -o " + path("r.png")).code, 0);
        const Png v = load(path("v.png")), partial = load(path("partial.png")), ref = load(path("r.png"));
        ASSERT_EQ(v.w, ref.w);
        ASSERT_EQ(partial.w, ref.w);
        EXPECT_EQ(v.rgb, ref.rgb);
        int worst = 0;
        for (std::size_t i = 0; i < ref.rgb.size(); ++i) worst = std::max(worst, std::abs(int(partial.rgb[i]) - int(ref.rgb[i])));
        EXPECT_GT(worst, 10) << "the frame shown while dragging is the partial one";
    }
}

// The probe says what the pixel shows now: clicked in one pane of a split, then the split changed
// or the scene edited, the same pane's pixel is probed again — the CLI's probe of the scene as
// the pane now draws it.
TEST_F(View, AProbeAfterASplitOrAnEditIsOfTheNewPixel) {
    const RunResult r = view(scene("shading.json"),
                             "split flat gouraud\nclick 225 80\nwait 1\nsplit gouraud phong\nwait 1\nprobe-json " + path("split.json") +
                                 "\nset materials.blue.shininess=7\nwait 2\nprobe-json " + path("edit.json") + "\nsave-scene " +
                                 path("s.json") + "\n",
                             "900x320");
    ASSERT_EQ(r.code, 0) << r.out;
    auto read = [&](const std::string& f) {
        std::ifstream in(path(f));
        return nlohmann::json::parse(in);
    };
    const nlohmann::json split = read("split.json"), edit = read("edit.json");
    EXPECT_TRUE(split.at("hit").get<bool>()) << split.dump();
    EXPECT_EQ(split.at("shading").get<std::string>(), "gouraud") << split.dump();  // not the flat pane clicked
    // The edit: the pane is Gouraud over the saved scene (its own setting over the document's).
    const RunResult p = cli("probe " + path("s.json") + " --pixel 225,80 --shading gouraud --json");  // the pane's size: 450 × 160
    ASSERT_EQ(p.code, 0) << p.out;
    EXPECT_EQ(edit, nlohmann::json::parse(p.out));
    EXPECT_NE(edit, split);
}

// What the viewer says on stderr when a string shown in Korean has no translation, or a
// character no glyph (one it was asked to hold, named with its code point, "적 (U+C801)"; or one
// drawn as the fallback glyph), in either language: the message is in the UI's.
void expectEveryWordAndGlyph(const RunResult& r) {
    EXPECT_THAT(r.out, Not(HasSubstr("untranslated into Korean"))) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("한국어 번역이 없는 문자열"))) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("no glyph"))) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("글리프가 없는"))) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("(U+"))) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("fonts-noto-cjk"))) << r.out;  // the CJK font is there
}

// Korean: every label the panels show has a translation and a glyph, and the panel changes.
TEST_F(View, KoreanLabelsRender) {
    auto with = [&](const std::string& lang) {
        return view(scene("lights.json"), "panel help\npanel plots\nclick 320 96\nwait 2\nscreenshot " + path(lang + ".png") + "\n",
                    "640x400", "--language " + lang);
    };
    const RunResult en = with("en"), ko = with("ko");
    ASSERT_EQ(en.code, 0) << en.out;
    ASSERT_EQ(ko.code, 0) << ko.out;
    expectEveryWordAndGlyph(ko);
    const Png a = load(path("en.png")), b = load(path("ko.png"));
    ASSERT_EQ(a.w, b.w);
    int panelChanged = 0;  // the left panel's labels are another language
    for (int y = 0; y < a.h; ++y)
        for (int x = 0; x < 440; ++x) panelChanged += std::memcmp(a.px(x, y), b.px(x, y), 3) != 0;
    EXPECT_GT(panelChanged, 2000);
}

// The gallery's figures in Korean: their titles, captions, panel labels and what to look for
// come from the manifest, not the catalogue, and the atlas is built again for the characters a
// figure brings (figure 10-6's 면적광원 once lacked its 적). Every one has a glyph, and every string
// shown went through the catalogue.
TEST_F(View, KoreanFiguresHaveEveryWordAndGlyph) {
    if (!SHADELAB_TESTS_WITH_GALLERY) GTEST_SKIP() << "built without the gallery";
    const RunResult r = view(scene("shading.json"),
                             "figure 10-6\nwait 2\nstatus " + path("st.txt") + "\nscreenshot " + path("f6.png") + "\nfigure 10-50\nclick 450 150\n"
                             "wait 2\nscreenshot " + path("f50.png") + "\nfigure 10-1\nwait 1\nscreenshot " + path("f1.png") + "\n",
                             "1280x480", "--language ko");
    ASSERT_EQ(r.code, 0) << r.out;
    expectEveryWordAndGlyph(r);
    std::ifstream st(path("st.txt"));
    const std::string status((std::istreambuf_iterator<char>(st)), {});
    EXPECT_THAT(status, HasSubstr("area-light.json 파일을 열었습니다"));
    EXPECT_THAT(status, Not(HasSubstr("글리프가 없는")));
    for (const char* shot : {"f6.png", "f50.png", "f1.png"}) EXPECT_GT(load(path(shot)).w, 0) << shot;
}

// Each number of a grouped figure has its own title in the menu and the overlay (its manifest
// titles_ko, else its part of the group's caption_ko, else the group's title); a caption that only
// repeats the title is not shown again; panels are labelled in the UI's language.
TEST_F(View, EachFigureNumberHasItsOwnTitle) {
    if (!SHADELAB_TESTS_WITH_GALLERY) GTEST_SKIP() << "built without the gallery";
    auto figures = [&](const std::string& lang) {
        const RunResult r = view(scene("shading.json"), "figures " + path("f.tsv") + "\n", "320x200", "--language " + lang);
        EXPECT_EQ(r.code, 0) << r.out;
        std::map<std::string, std::vector<std::string>> rows;  // number → title, caption, panel labels
        std::ifstream in(path("f.tsv"));
        for (std::string line; std::getline(in, line);) {
            std::vector<std::string> cells;
            std::stringstream ls(line);
            for (std::string c; std::getline(ls, c, '\t');) cells.push_back(c);
            cells.resize(4);
            rows[cells[0]] = {cells[1], cells[2], cells[3]};
        }
        return rows;
    };
    const auto ko = figures("ko"), en = figures("en");
    ASSERT_TRUE(ko.count("10-47") && ko.count("10-48") && ko.count("10-49") && ko.count("10-6")) << ko.size();
    // One group's numbers, three titles, none the group's whole one.
    EXPECT_NE(ko.at("10-47")[0], ko.at("10-48")[0]);
    EXPECT_NE(ko.at("10-48")[0], ko.at("10-49")[0]);
    for (const char* n : {"10-6", "10-7", "10-8", "10-47", "10-48", "10-49"}) {
        SCOPED_TRACE(n);
        EXPECT_EQ(ko.at(n)[0].find(" · "), std::string::npos) << ko.at(n)[0];
        EXPECT_NE(ko.at(n)[1], ko.at(n)[0]);  // a caption equal to the title is not repeated
    }
    EXPECT_THAT(ko.at("10-6")[0], HasSubstr("면적광원"));
    EXPECT_EQ(en.at("10-6")[0], "Area light");
    // The panels' labels: label_ko where the manifest gives one, else the label.
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/figures.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    for (const auto& f : manifest["figures"])
        if (f["numbers"] == nlohmann::json::array({"10-50"})) {
            std::string want;
            for (const auto& p : f["panels"]) want += (want.empty() ? "" : " | ") + p.value("label_ko", p["label"].get<std::string>());
            EXPECT_EQ(ko.at("10-50")[2], want);
        }
}

// The language: --language, else the environment as gettext reads it (whether or not the locale
// is generated), and the script's `language` at any time.
TEST_F(View, TheLanguageComesFromTheEnvironmentUnlessGiven) {
    std::ofstream(path("fine.json")) << "{\"lights\": [{\"type\": \"point\", \"position\": [0, 2, 2]}], \"objects\": [{\"shape\": \"sphere\"}]}";
    auto opened = [&](const std::string& env, const std::string& extra, const std::string& first = "") {
        std::ofstream(dir_ / "script.txt") << first << "open " << path("fine.json") << "\nstatus " << path("st.txt") << "\n";
        const RunResult r = run(env + " " + SHADELAB_VIEW_BINARY + " " + scene("shading.json") + " --size 320x200 --script " + path("script.txt") +
                                " " + extra);
        EXPECT_EQ(r.code, 0) << r.out;
        std::ifstream in(path("st.txt"));
        return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    EXPECT_THAT(opened("LANG=ko_KR.UTF-8", ""), HasSubstr("fine.json 파일을 열었습니다"));
    EXPECT_THAT(opened("LANGUAGE=ko:en LANG=C", ""), HasSubstr("파일을 열었습니다"));
    EXPECT_THAT(opened("LANG=ko_KR.UTF-8", "--language en"), HasSubstr("opened "));
    EXPECT_THAT(opened("LANG=C", "--language ko"), HasSubstr("파일을 열었습니다"));
    EXPECT_THAT(opened("LANG=C", ""), HasSubstr("opened "));
    EXPECT_THAT(opened("LANG=C", "", "language ko\n"), HasSubstr("파일을 열었습니다"));
}

// --help in Korean: CLI11's own words too, the columns lined up on screen; in English as before.
TEST(ViewHelp, SpeaksTheLanguageAsked) {
    const RunResult ko = run(std::string(SHADELAB_VIEW_BINARY) + " --help --language ko");
    ASSERT_EQ(ko.code, 0) << ko.out;
    EXPECT_THAT(ko.out, HasSubstr("사용법: shadelab-view [옵션]"));
    EXPECT_THAT(ko.out, HasSubstr("「조명과 음영」"));
    EXPECT_THAT(ko.out, HasSubstr("\n옵션:\n"));
    EXPECT_THAT(ko.out, Not(HasSubstr("Print this help")));
    EXPECT_THAT(ko.out, Not(HasSubstr("Usage")));
    // Each description starts in the same screen column: "  --script 파일" (a Hangul syllable two
    // columns wide) is padded as "  --size WxH" is.
    auto column = [&](const std::string& option) -> std::size_t {
        const std::size_t at = ko.out.find("\n  " + option + " ");
        if (at == std::string::npos) return 0;
        const std::string line = ko.out.substr(at + 1, ko.out.find('\n', at + 1) - at - 1);
        std::size_t col = 0;
        for (std::size_t i = 0; i < line.size(); ++i) {
            const auto c = static_cast<unsigned char>(line[i]);
            if ((c & 0xC0) == 0x80) continue;  // a continuation byte
            if (col > 2 && c != ' ' && line[i - 1] == ' ' && line[i - 2] == ' ') return col;  // the description
            col += c >= 0xEA && c <= 0xED ? 2 : 1;  // a Hangul syllable (U+AC00 … U+D7A3) is two columns
        }
        return 0;
    };
    EXPECT_GT(column("--size"), 10u);
    EXPECT_EQ(column("--script"), column("--size"));
    EXPECT_EQ(column("--font-size"), column("--size"));
    const RunResult en = run("LANG=C " + std::string(SHADELAB_VIEW_BINARY) + " --help");
    EXPECT_THAT(en.out, HasSubstr("Usage: shadelab-view [OPTIONS]"));
    EXPECT_THAT(en.out, HasSubstr("Print this help message and exit"));
    // A mistake on the command line, in the language asked.
    const RunResult bad = run(std::string(SHADELAB_VIEW_BINARY) + " --language ko --frames 0");
    EXPECT_EQ(bad.code, 2);
    EXPECT_THAT(bad.out, HasSubstr("--frames: 1부터 100000까지의 정수여야 하는데 0입니다"));
}

// Every literal the viewer passes to tr(), trf(), L(), tooltip() or marks with N_() has its Korean
// in po/ko.po — tooltips too, which the scripted runs cannot hover — and the labels of comboEnum()
// are marked (xgettext does not know comboEnum).
TEST(ViewTexts, EveryLiteralHasAKoreanEntry) {
    auto read = [](const std::string& p) {
        std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/" + p);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    std::string code;
    // Every source file of the viewer, whatever its parts are called.
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(std::string(SHADELAB_SOURCE_DIR) + "/apps/view"))
        if (e.path().extension() == ".cpp") files.push_back("apps/view/" + e.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_GE(files.size(), 8u);
    for (const std::string& f : files) code += read(f);
    ASSERT_FALSE(code.empty());
    // po/ko.po's entries: msgid (with its context) → msgstr, the strings' continuation lines joined.
    std::map<std::string, std::string> ko;
    {
        std::istringstream po(read("po/ko.po"));
        std::string line, ctx, id, str, *cur = nullptr;
        auto flush = [&] {
            if (!id.empty()) ko[ctx + "\x04" + id] = str;
            ctx.clear(), id.clear(), str.clear(), cur = nullptr;
        };
        auto unquote = [](const std::string& q) {
            std::string out;
            for (std::size_t i = 1; i + 1 < q.size(); ++i) {
                if (q[i] == '\\' && i + 2 < q.size()) {
                    const char e = q[++i];
                    out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
                } else {
                    out += q[i];
                }
            }
            return out;
        };
        while (std::getline(po, line)) {
            if (line.rfind("#~", 0) == 0) continue;
            if (line.empty()) flush();  // entries are separated by blank lines
            else if (line.rfind("msgctxt ", 0) == 0) flush(), ctx = unquote(line.substr(8)), cur = &ctx;
            else if (line.rfind("msgid ", 0) == 0) id = unquote(line.substr(6)), cur = &id;
            else if (line.rfind("msgid_plural ", 0) == 0) cur = nullptr;
            else if (line.rfind("msgstr ", 0) == 0) str = unquote(line.substr(7)), cur = &str;
            else if (line.rfind("msgstr[0] ", 0) == 0) str = unquote(line.substr(10)), cur = &str;
            else if (!line.empty() && line[0] == '"' && cur) *cur += unquote(line);
        }
        flush();
    }
    // Adjacent literals are one string, as the compiler and xgettext join them.
    const std::string lit = R"re("((?:[^"\\]|\\.)*)"(?:\s*"((?:[^"\\]|\\.)*)")*)re";
    const std::regex call(R"re(\b(?:tr|trf|trnf|L|tooltip|N_)\(\s*)re" + lit);
    const std::regex ctxCall(R"re(\b(?:trc|NC_)\(\s*"([^"]*)",\s*"((?:[^"\\]|\\.)*)")re");
    auto joined = [&](const std::string& text) {  // the literals of "a" "b" as one string, escapes undone
        std::string out;
        const std::regex one(R"re("((?:[^"\\]|\\.)*)")re");
        for (std::sregex_iterator it(text.begin(), text.end(), one), end; it != end; ++it) {
            const std::string q = (*it)[1];
            for (std::size_t i = 0; i < q.size(); ++i) {
                if (q[i] == '\\' && i + 1 < q.size()) {
                    const char e = q[++i];
                    out += e == 'n' ? '\n' : e;
                } else {
                    out += q[i];
                }
            }
        }
        return out;
    };
    int keys = 0;
    for (std::sregex_iterator it(code.begin(), code.end(), call), end; it != end; ++it, ++keys) {
        const std::string m = (*it)[0];
        const std::string id = joined(m.substr(m.find('"')));
        const auto e = ko.find(std::string("\x04") + id);
        EXPECT_TRUE(e != ko.end() && !e->second.empty()) << "no Korean in po/ko.po for \"" << id << "\"";
    }
    for (std::sregex_iterator it(code.begin(), code.end(), ctxCall), end; it != end; ++it, ++keys) {
        const auto e = ko.find(std::string((*it)[1]) + "\x04" + std::string((*it)[2]));
        EXPECT_TRUE(e != ko.end() && !e->second.empty()) << "no Korean in po/ko.po for \"" << (*it)[2] << "\" (" << (*it)[1] << ")";
    }
    EXPECT_GT(keys, 200);
    EXPECT_EQ(code.find("comboEnum(\""), std::string::npos) << "a comboEnum label not marked with N_()";
}

// Split view: side by side, each pane the whole scene in its own setting — the image
// `shadelab render --shading …` draws at the pane's size (which the saved scene has).
TEST_F(View, SplitPanesShowTheirSettings) {
    const RunResult r = view(scene("shading.json"), "split flat gouraud phong\nviewport " + path("split.png") + "\nsave-scene " +
                                                        path("s.json") + "\n",
                             "1800x400");
    ASSERT_EQ(r.code, 0) << r.out;
    const Png split = load(path("split.png"));
    // Three panes of shading.json's 900 : 320 aspect side by side: 1800 × 213, 600 × 213 each.
    ASSERT_EQ(split.w, 1800);
    ASSERT_EQ(split.h, 213);
    for (const auto& [pane, shading] : {std::pair{0, "flat"}, std::pair{1, "gouraud"}, std::pair{2, "phong"}}) {
        SCOPED_TRACE(shading);
        ASSERT_EQ(cli("render " + path("s.json") + " --backend gl --shading " + shading + " -o " + path("p.png")).code, 0);
        const Png p = load(path("p.png"));
        ASSERT_EQ(p.w, 600);
        ASSERT_EQ(p.h, 213);
        int worst = 0;
        for (int y = 0; y < p.h; ++y)
            for (int x = 0; x < p.w; ++x)
                for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(split.px(600 * pane + x, y)[c]) - int(p.px(x, y)[c])));
        EXPECT_LE(worst, 1);
    }
}

// A split that sweeps a parameter, as the chapter's comparison figures do: `split shininess 2 20
// 200` sets every material's n in its pane (shading.json has one, "blue"), `split attenuation
// …` every positional light's a, b, c; each pane is `shadelab render --set` of the saved scene
// with that value (gl, within 1/255), and its label names the value ("광택계수 n = 20" in Korean).
// A sweep that cannot apply says why.
TEST_F(View, ASplitSweepsAParameterAcrossThePanes) {
    struct Sweep {
        std::string words;
        std::vector<std::string> sets, labels;
    };
    const std::vector<Sweep> sweeps = {
        {"shininess 2 20 200", {"materials.blue.shininess=2", "materials.blue.shininess=20", "materials.blue.shininess=200"},
         {"광택계수 n = 2", "광택계수 n = 20", "광택계수 n = 200"}},
        {"attenuation 1,0,0 1,0.2,0", {"lights.0.attenuation=[1,0,0]", "lights.0.attenuation=[1,0.2,0]"},
         {"약화함수 a, b, c = [1,0,0]", "약화함수 a, b, c = [1,0.2,0]"}},
    };
    for (const Sweep& sw : sweeps) {
        SCOPED_TRACE(sw.words);
        const RunResult r = view(scene("shading.json"), "language ko\nsplit " + sw.words + "\nviewport " + path("v.png") + "\nlabels " +
                                                            path("labels.txt") + "\nsave-scene " + path("s.json") + "\n",
                                 "1800x400");
        ASSERT_EQ(r.code, 0) << r.out;
        std::ifstream in(path("labels.txt"));
        const std::string labels((std::istreambuf_iterator<char>(in)), {});
        for (const std::string& l : sw.labels) EXPECT_THAT(labels, HasSubstr(l));
        const Png v = load(path("v.png"));
        const int n = static_cast<int>(sw.sets.size());
        for (int i = 0; i < n; ++i) {
            SCOPED_TRACE(sw.sets[i]);
            EXPECT_LE(paneAgainstCli(v, i, n, "render " + path("s.json") + " --set '" + sw.sets[i] + "' --backend gl"), 1);
        }
    }
    const RunResult bad = view(scene("shading.json"), "split nosuch.key 1 2\n", "640x400");
    EXPECT_EQ(bad.code, 2);
    EXPECT_THAT(bad.out, HasSubstr("split nosuch.key 1"));
    const RunResult none = view(scene("shading.json"), "split shininess\n", "640x400");
    EXPECT_EQ(none.code, 2);
    EXPECT_THAT(none.out, HasSubstr("expected one value a pane"));
}

// A gallery figure opens one number at a time, with the panels tagged with that number: figure
// 10-12 is the spot exponent sweep (three of the group's eight panels), each the gallery's `set`
// over the figure's scene; figure 10-46's corrugated panels show their own scene file. Each pane
// is `shadelab render --backend gl` of that scene and those settings at the pane's size.
TEST_F(View, FiguresOpenWithTheirOwnPanelsAndScenes) {
    if (!SHADELAB_TESTS_WITH_GALLERY) GTEST_SKIP() << "built without the gallery";
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/figures.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    const std::string gallery = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/";
    struct Expect {
        std::string scene, sets;
    };
    for (const std::string number : {"10-12", "10-46"}) {
        SCOPED_TRACE(number);
        std::vector<Expect> expected;
        for (const auto& f : manifest["figures"]) {
            if (std::find(f["numbers"].begin(), f["numbers"].end(), number) == f["numbers"].end()) continue;
            for (const auto& p : f["panels"]) {
                if (p.contains("figure") && p["figure"] != number) continue;
                Expect e{gallery + p.value("scene", f["scene"].get<std::string>()), ""};
                for (const auto& s : p["set"]) e.sets += " --set '" + s.get<std::string>() + "'";
                expected.push_back(e);
            }
        }
        ASSERT_EQ(expected.size(), number == "10-12" ? 3u : 4u);
        const RunResult r = view(scene("shading.json"), "figure " + number + "\nwait 1\nviewport " + path("v.png") + "\nsave-scene " +
                                                            path("s.json") + "\n",
                                 "1800x400");
        ASSERT_EQ(r.code, 0) << r.out;
        const Png v = load(path("v.png"));
        const int n = static_cast<int>(expected.size());
        for (int i = 0; i < n; ++i) {
            SCOPED_TRACE(expected[i].scene + expected[i].sets);
            EXPECT_LE(paneAgainstCli(v, i, n, "render " + expected[i].scene + expected[i].sets + " --backend gl"), 1);
        }
    }
}

// A figure with no scene (a drawing of the chapter) opens as the gallery draws it, over the view.
TEST_F(View, ADrawnFigureShowsTheGallerysImage) {
    if (!SHADELAB_TESTS_WITH_GALLERY) GTEST_SKIP() << "built without the gallery";
    const RunResult r = view(scene("shading.json"), "figure 10-1\nwait 1\nstatus " + path("st.txt") + "\nscreenshot " + path("w.png") + "\n",
                             "640x400");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream st(path("st.txt"));
    const std::string status((std::istreambuf_iterator<char>(st)), std::istreambuf_iterator<char>());
    EXPECT_THAT(status, HasSubstr("a drawing"));
    // The drawing's white paper fills the middle of the view (the 3D view there is dark).
    const Png w = load(path("w.png"));
    const int cx = w.w - 320, cy = w.h / 2;
    double sum = 0.0;
    for (int y = cy - 20; y < cy + 20; ++y)
        for (int x = cx - 40; x < cx + 40; ++x) sum += w.lum(x, y);
    EXPECT_GT(sum / (40.0 * 80.0), 200.0);
}

TEST_F(View, ABadScriptLineIsNamed) {
    const RunResult r = view(scene("shading.json"), "wait 1\nset render.shading=glossy\n");
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.out, HasSubstr("script.txt:2: set:"));
    EXPECT_THAT(r.out, HasSubstr("render.shading"));
    const RunResult u = view(scene("shading.json"), "frobnicate\n");
    EXPECT_EQ(u.code, 2);
    EXPECT_THAT(u.out, HasSubstr("script.txt:1: frobnicate: unknown command"));
}

// A scene that reads but is plausibly a mistake opens, and its status line gives the warnings
// `shadelab render` prints, each located in the file (here a cutoff of 0.5, in radians).
TEST_F(View, ASceneWithAMistakeOpensWithItsWarnings) {
    std::ofstream(path("spot.json")) << "{\"lights\": [{\"type\": \"spot\", \"position\": [0, 2, 2], \"direction\": [0, -1, -1],\n"
                                        "  \"cutoff\": 0.5}],\n \"objects\": [{\"shape\": \"sphere\"}]}";
    const RunResult r = view(scene("shading.json"), "open " + path("spot.json") + "\nstatus " + path("status.txt") + "\n");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(path("status.txt"));
    std::string status((std::istreambuf_iterator<char>(in)), {});
    EXPECT_THAT(status, HasSubstr("opened"));
    EXPECT_THAT(status, HasSubstr("warning: "));
    EXPECT_THAT(status, HasSubstr("spot.json:2:13: lights.0.cutoff: a cone of 0.5°"));
    // The same scene without the mistake opens with no warning.
    std::ofstream(path("fine.json")) << "{\"lights\": [{\"type\": \"point\", \"position\": [0, 2, 2]}], \"objects\": [{\"shape\": \"sphere\"}]}";
    const RunResult f = view(scene("shading.json"), "open " + path("fine.json") + "\nstatus " + path("fine.txt") + "\n");
    ASSERT_EQ(f.code, 0) << f.out;
    std::ifstream fin(path("fine.txt"));
    const std::string fineStatus((std::istreambuf_iterator<char>(fin)), {});
    EXPECT_THAT(fineStatus, HasSubstr("opened"));
    EXPECT_THAT(fineStatus, Not(HasSubstr("warning")));
}

// A scene that does not read leaves its located message and the current scene.
TEST_F(View, ASceneThatFailsToLoadKeepsTheCurrentOne) {
    std::ofstream(path("bad.json")) << "{\"lights\": [{\"type\": \"point\", \"position\": [0, 0]}]}";
    const RunResult r = view(scene("shading.json"), "viewport " + path("before.png") + "\nopen " + path("bad.json") + "\nstatus " +
                                                        path("status.txt") + "\nviewport " + path("after.png") + "\n");
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(path("status.txt"));
    std::string status((std::istreambuf_iterator<char>(in)), {});
    EXPECT_THAT(status, HasSubstr("bad.json:1:"));
    EXPECT_THAT(status, HasSubstr("lights.0.position"));
    EXPECT_EQ(load(path("before.png")).rgb, load(path("after.png")).rgb);
    // A bad scene on the command line is bad input, before any window.
    const RunResult c = run(std::string(SHADELAB_VIEW_BINARY) + " " + path("bad.json"));
    EXPECT_EQ(c.code, 2);
    EXPECT_THAT(c.out, HasSubstr("lights.0.position"));
}

TEST_F(View, NoDisplayIsOneLineAndExitOne) {
    const RunResult r = run("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(SHADELAB_VIEW_BINARY) + " " + scene("shading.json"));
    EXPECT_EQ(r.code, 1);
    EXPECT_THAT(r.out, HasSubstr("no display"));
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

// Real input: xdotool drags the ambient colour's R field and clicks a pixel; the saved scene
// has the new ambient and the probe answered the click.
TEST_F(View, RealMouseInputDragsAndProbes) {
    if (run("command -v xdotool").code != 0) {
        if (std::getenv("SHADELAB_REQUIRE_VIEWER")) FAIL() << "no xdotool";
        GTEST_SKIP() << "no xdotool";
    }
    std::ofstream(dir_ / "script.txt") << "wait-for " << path("done") << "\nprobe-json " << path("p.json") << "\nsave-scene "
                                        << path("s.json") << "\nscreenshot " << path("shot.png") << "\n";
    // --backend gl: without it, on llvmpipe, the status line says the view starts on cpu, and the
    // panel's fields sit lower than the positions below.
    const std::string cmd = std::string(SHADELAB_VIEW_BINARY) + " " + scene("shading.json") + " --size 900x480 --backend gl --script " +
                            path("script.txt") + " > " + path("log.txt") + " 2>&1";
    std::thread viewer([&] { std::system(cmd.c_str()); });
    std::string wid;
    for (int i = 0; i < 100 && wid.empty(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        wid = run("xdotool search --name shadelab-view").out;
        if (wid.find_first_not_of("0123456789\n") != std::string::npos) wid.clear();
    }
    if (wid.empty()) {
        std::ofstream(path("done")) << "";
        viewer.join();
        FAIL() << "no window named shadelab-view appeared";
    }
    wid = wid.substr(0, wid.find('\n'));
    std::this_thread::sleep_for(ms(500));
    // The "R:0.150" field of the global ambient colour, dragged 40 px to the right; then a
    // click on the middle sphere (the 900 × 320 view sits 80 px down in the 900 × 480 area, right
    // of the 470-pixel panel: window 920, 240 is view pixel 450, 160).
    const RunResult drag = run("xdotool mousemove --window " + wid + " 50 472 mousedown 1 sleep " + secs(0.2) + " mousemove --window " +
                               wid + " 70 472 sleep " + secs(0.2) + " mousemove --window " + wid + " 90 472 sleep " + secs(0.2) +
                               " mouseup 1 sleep " + secs(0.3) + " mousemove --window " + wid + " 920 240 sleep " + secs(0.2) +
                               " click 1 sleep " + secs(0.5));
    EXPECT_EQ(drag.code, 0) << drag.out;
    std::ofstream(path("done")) << "";
    viewer.join();
    std::ifstream log(path("log.txt"));
    const std::string out((std::istreambuf_iterator<char>(log)), {});
    std::ifstream s(path("s.json"));
    ASSERT_TRUE(s) << out;
    const nlohmann::json saved = nlohmann::json::parse(s);
    EXPECT_GT(saved.at("ambient")[0].get<double>(), 0.151) << saved.at("ambient");
    std::ifstream p(path("p.json"));
    ASSERT_TRUE(p) << "no click reached the probe: " << out;
    const nlohmann::json probe = nlohmann::json::parse(p);
    EXPECT_EQ(probe.at("pixel"), nlohmann::json::array({450, 160}));
    EXPECT_TRUE(probe.at("hit").get<bool>());
}

// Unsaved changes are not lost silently: with an edit made, Ctrl+Q asks (the viewer stays);
// with none, it quits at once.
TEST_F(View, QuitAsksAboutUnsavedChanges) {
    if (run("command -v xdotool").code != 0) {
        if (std::getenv("SHADELAB_REQUIRE_VIEWER")) FAIL() << "no xdotool";
        GTEST_SKIP() << "no xdotool";
    }
    auto start = [&](const std::string& log) {
        std::system((std::string(SHADELAB_VIEW_BINARY) + " " + scene("shading.json") + " --size 900x480 --backend gl > " + path(log) + " 2>&1 & echo $! > " +
                     path(log + ".pid"))
                        .c_str());
        std::this_thread::sleep_for(ms(300));
        std::ifstream in(path(log + ".pid"));
        int pid = 0;
        in >> pid;
        std::string wid;
        for (int i = 0; i < 100 && wid.empty(); ++i) {
            std::this_thread::sleep_for(ms(100));
            wid = run("xdotool search --pid " + std::to_string(pid) + " --name shadelab-view").out;
            if (wid.find_first_not_of("0123456789\n") != std::string::npos) wid.clear();
        }
        return std::pair{pid, wid.substr(0, wid.find('\n'))};
    };
    auto alive = [](int pid) { return kill(pid, 0) == 0 && run("ps -o stat= -p " + std::to_string(pid)).out.find('Z') == std::string::npos; };
    {  // no edit: Ctrl+Q quits
        const auto [pid, wid] = start("clean.txt");
        ASSERT_FALSE(wid.empty());
        std::this_thread::sleep_for(ms(500));
        // Without a window manager the keyboard follows the pointer: move onto the window and
        // press (XTEST), again if a busy machine dropped it.
        bool gone = false;
        for (int attempt = 0; attempt < 3 && !gone; ++attempt) {
            run("xdotool mousemove --window " + wid + " 900 240 sleep " + secs(0.3) + " key ctrl+q");
            for (int i = 0; i < 30 && !gone; ++i) {
                std::this_thread::sleep_for(ms(100));
                gone = !alive(pid);
            }
        }
        EXPECT_TRUE(gone) << "Ctrl+Q did not quit a viewer with nothing to save";
        if (!gone) kill(pid, SIGTERM);
    }
    {  // an edit (the ambient colour dragged): Ctrl+Q asks, the viewer stays
        const auto [pid, wid] = start("edited.txt");
        ASSERT_FALSE(wid.empty());
        std::this_thread::sleep_for(ms(500));
        // The drag, again if a busy machine dropped it, until the window's title says there is
        // something to save.
        bool edited = false;
        for (int attempt = 0; attempt < 3 && !edited; ++attempt) {
            run("xdotool mousemove --window " + wid + " 50 472 mousedown 1 sleep " + secs(0.2) + " mousemove --window " + wid +
                " 90 472 sleep " + secs(0.2) + " mouseup 1 sleep " + secs(0.3));
            for (int i = 0; i < 20 && !edited; ++i) {
                edited = run("xdotool getwindowname " + wid).out.find("shadelab-view *") != std::string::npos;
                if (!edited) std::this_thread::sleep_for(ms(100));
            }
        }
        if (!edited) kill(pid, SIGTERM);
        ASSERT_TRUE(edited) << "the drag did not change the ambient colour";
        for (int attempt = 0; attempt < 3; ++attempt) {
            run("xdotool mousemove --window " + wid + " 900 240 sleep " + secs(0.3) + " key ctrl+q");
            std::this_thread::sleep_for(ms(700));
        }
        EXPECT_TRUE(alive(pid)) << "Ctrl+Q quit with unsaved changes";
        kill(pid, SIGTERM);
    }
}

}  // namespace

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    // The viewer speaks the environment's language: these tests read its English unless they ask
    // for Korean.
    for (const char* v : {"LANGUAGE", "LC_ALL", "LC_MESSAGES"}) unsetenv(v);
    setenv("LANG", "C.UTF-8", 1);
    ::testing::AddGlobalTestEnvironment(new XServer);
    return RUN_ALL_TESTS();
}

// The chapter's tour, every step: it opens (its scene or figure drawn by gl and by cpu, no pane
// failing, the two within a few levels of each other), its task's condition is false as the step
// opens and true after its Show me, and its question is answered by its Show me's click — in
// Korean, as a student would take it.
TEST_F(View, TheChaptersTourWalksEveryStep) {
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/tours/chapter10.json");
    const nlohmann::json tour = nlohmann::json::parse(in);
    const auto& steps = tour["steps"];
    std::string script = "language ko\nsamples 4\n";
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string n = std::to_string(i + 1);
        script += "backend gl\ntour " + n + "\nsettle\ntour-state " + path("a" + n + ".json") + "\nviewport " + path("gl" + n + ".png") +
                  "\nbackend cpu\nsettle\nviewport " + path("cpu" + n + ".png") + "\n";
        if (steps[i].contains("task")) script += "show-me task\nsettle\nwait 1\ntour-state " + path("b" + n + ".json") + "\n";
        if (steps[i].contains("question")) script += "show-me question\nsettle\nwait 2\ntour-state " + path("c" + n + ".json") + "\n";
    }
    setenv("XDG_CONFIG_HOME", path("config").c_str(), 1);  // where it keeps the step: not the user's
    const RunResult r = view("", script, "960x540", "--tour " + std::string(SHADELAB_SOURCE_DIR) + "/tours/chapter10.json --tour-step 1");
    unsetenv("XDG_CONFIG_HOME");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, Not(HasSubstr("untranslated")));
    auto state = [&](const std::string& name) {
        std::ifstream f(path(name));
        return nlohmann::json::parse(f);
    };
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string n = std::to_string(i + 1), id = steps[i]["id"];
        SCOPED_TRACE("step " + n + " " + id);
        const nlohmann::json a = state("a" + n + ".json");
        EXPECT_EQ(a["id"], id);
        EXPECT_TRUE(a["errors"].empty()) << a.dump(1);
        const Png gl = load(path("gl" + n + ".png")), cpu = load(path("cpu" + n + ".png"));
        ASSERT_EQ(gl.w, cpu.w);
        ASSERT_EQ(gl.h, cpu.h);
        int differ = 0, lo = 255, hi = 0;
        for (int y = 0; y < gl.h; ++y)
            for (int x = 0; x < gl.w; ++x) {
                int d = 0;
                for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(gl.px(x, y)[c] - cpu.px(x, y)[c]));
                differ += d > 8;
                lo = std::min(lo, static_cast<int>(gl.lum(x, y)));
                hi = std::max(hi, static_cast<int>(gl.lum(x, y)));
            }
        EXPECT_GT(hi - lo, 20) << "the view shows next to nothing";  // a scene is drawn, not one colour
        EXPECT_LT(differ, gl.w * gl.h / 50) << "gl and cpu differ by more than 8 levels at " << differ << " pixels";
        if (steps[i].contains("task")) {
            EXPECT_FALSE(a["task"]["done"]) << a.dump(1);
            const nlohmann::json b = state("b" + n + ".json");
            EXPECT_TRUE(b["task"]["done"]) << b.dump(1);
        }
        if (steps[i].contains("question")) {
            EXPECT_FALSE(a["question"]["answered"]) << "answered before any click: " << a.dump(1);
            const nlohmann::json c = state("c" + n + ".json");
            EXPECT_TRUE(c["question"]["answered"]) << c.dump(1);
            EXPECT_FALSE(c["question"]["why"].get<std::string>().empty());
        }
    }
}

// The tour resumes where it was left (a file under the user's config folder); Next and Back move
// a step; a bad step or a tour that does not read is bad input.
TEST_F(View, TheTourResumesWhereItWasLeft) {
    const std::string tourFile = std::string(SHADELAB_SOURCE_DIR) + "/examples/tour/three-steps.json";
    const std::string env = "XDG_CONFIG_HOME=" + path("config") + " ";
    const std::string viewer = env + SHADELAB_VIEW_BINARY + " --size 640x400 --backend cpu --tour " + tourFile;
    std::ofstream(path("s1.txt")) << "next\nnext\nback\ntour-state " << path("t1.json") << "\n";
    RunResult r = run(viewer + " --script " + path("s1.txt"));
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream f1(path("t1.json"));
    EXPECT_EQ(nlohmann::json::parse(f1)["id"], "shininess");
    EXPECT_TRUE(fs::exists(path("config/shadelab/tour-three-steps.json")));
    std::ofstream(path("s2.txt")) << "tour-state " << path("t2.json") << "\n";
    r = run(viewer + " --script " + path("s2.txt"));
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream f2(path("t2.json"));
    const nlohmann::json t2 = nlohmann::json::parse(f2);
    EXPECT_EQ(t2["id"], "shininess");  // where the first run left it
    EXPECT_EQ(t2["step"], 2);
    // A step's task done is kept, and a start elsewhere (--tour-step) keeps it too.
    std::ofstream(path("s3.txt")) << "show-me task\nsettle\nwait 1\n";
    r = run(viewer + " --script " + path("s3.txt"));
    ASSERT_EQ(r.code, 0) << r.out;
    r = run(viewer + " --tour-step 1 --script " + path("s2.txt"));
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream kept(path("config/shadelab/tour-three-steps.json"));
    const nlohmann::json k = nlohmann::json::parse(kept);
    EXPECT_EQ(k["step"], "highlight");
    EXPECT_EQ(k["done"], nlohmann::json::array({"shininess"}));
    r = run(viewer + " --tour-step 9 --script " + path("s2.txt"));
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.out, HasSubstr("step 9: the tour three-steps has 3 steps"));
    std::ofstream(path("bad.json")) << "{\"tour\": \"x\",\n \"title\": 3}";
    r = run(env + SHADELAB_VIEW_BINARY + " --size 640x400 --tour " + path("bad.json") + " --script " + path("s2.txt"));
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.out, HasSubstr("bad.json:2:11: title: expected an object"));
}
