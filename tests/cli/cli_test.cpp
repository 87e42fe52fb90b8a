// End-to-end: the shadelab binary's exit codes, messages and output files.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <shadelab/png.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "hangul.h"
#include "test_util.h"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using shadelab::test::hasHangul;

using shadelab::test::RunResult;

// Runs the binary with `args` (and `env`, "NAME=value " assignments, before it), in English
// unless `env` or `args` name another language: the expectations here are the English messages,
// whatever the locale of the machine that runs them.
RunResult run(const std::string& args, const std::string& env = "") {
    return shadelab::test::runCommand("env -u LANGUAGE -u LC_ALL -u LC_MESSAGES LANG=C.UTF-8 " + env + std::string(SHADELAB_BINARY) +
                                      " " + args);
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("shadelab_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    std::string write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return (dir_ / name).string();
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    int regularFiles() const {
        int n = 0;
        for (const auto& e : fs::directory_iterator(dir_)) n += e.is_regular_file();
        return n;
    }
    fs::path dir_;
};

const char* kGood = R"({"image": {"width": 32, "height": 24},
  "lights": [{"type": "point", "position": [2, 2, 2]}],
  "objects": [{"shape": "sphere", "segments": 16, "rings": 8, "material": "jade"}]})";

std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST_F(Cli, RenderWritesAPng) {
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("render " + scene + " -o " + path("o.png"));
    EXPECT_EQ(r.code, 0) << r.out;
    const std::string png = slurp(path("o.png"));
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    // No temporary files are left beside it.
    EXPECT_EQ(regularFiles(), 2);
}

struct BadInput {
    const char* name;
    const char* scene;   // scene text ("" for none)
    const char* args;    // extra arguments
    const char* expect;  // part of the message
};

std::ostream& operator<<(std::ostream& os, const BadInput& b) { return os << b.name; }

class CliBadInput : public Cli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneMessageAndWritesNothing) {
    const BadInput& b = GetParam();
    const std::string scene = *b.scene ? write("bad.json", b.scene) : path("missing.json");
    // A fresh output and an existing one: neither is created nor changed.
    for (bool existing : {false, true}) {
        const std::string out = path("out.png");
        fs::remove(out);
        if (existing) write("out.png", "previous contents");
        const RunResult r = run("render " + scene + " -o " + out + " " + b.args);
        EXPECT_EQ(r.code, 2) << r.out;
        EXPECT_THAT(r.out, HasSubstr(b.expect));
        EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), r.out.find("Run with --help") != std::string::npos ? 2 : 1) << r.out;
        if (existing) EXPECT_EQ(slurp(out), "previous contents");
        else EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(regularFiles(), (*b.scene ? 1 : 0) + (existing ? 1 : 0)) << "stray files left behind";
    }
}

INSTANTIATE_TEST_SUITE_P(
    All, CliBadInput,
    ::testing::Values(
        BadInput{"malformed", "{\"image\": {\"width\": 32,,}}", "", "bad.json:1:"},
        BadInput{"unknown_key", "{\"camera\": {\"fovy\": 40}}", "", "camera.fovy: unknown key"},
        BadInput{"wrong_type", "{\"lights\": {\"type\": \"point\"}}", "", "lights: expected an array"},
        BadInput{"negative_shininess", "{\"materials\": {\"m\": {\"shininess\": -3}}}", "", "materials.m.shininess"},
        BadInput{"negative_size", "{\"objects\": [{\"shape\": \"sphere\", \"radius\": -1}]}", "", "objects.0.radius"},
        BadInput{"zero_direction", "{\"lights\": [{\"type\": \"spot\", \"direction\": [0,0,0]}]}", "", "lights.0.direction"},
        BadInput{"cutoff", "{\"lights\": [{\"type\": \"spot\", \"cutoff\": 120}]}", "", "[0, 90] or 180"},
        BadInput{"infinity", "{\"ambient\": [0, 1e400, 0]}", "", "finite"},
        BadInput{"infinity_named", "{\"materials\": {\"m\": {\"shininess\": 1e400}}}", "", "materials.m.shininess: expected a finite"},
        BadInput{"set_infinity", "{}", "--set image.width=1e400", "--set image.width=1e400: expected a finite number"},
        BadInput{"samples", "{\"lights\": [{\"type\": \"area\", \"samples\": [4, 0]}]}", "", "lights.0.samples.1"},
        BadInput{"unknown_material", "{\"objects\": [{\"shape\": \"cube\", \"material\": \"adamant\"}]}", "",
                 "unknown material \"adamant\""},
        BadInput{"unknown_shape", "{\"objects\": [{\"shape\": \"klein-bottle\"}]}", "", "unknown shape"},
        BadInput{"missing_mesh", "{\"objects\": [{\"shape\": \"mesh\", \"file\": \"gone.obj\"}]}", "", "cannot open mesh file"},
        BadInput{"resolution", "{}", "--width 20000", "--width"},
        BadInput{"resolution_in_file", "{\"image\": {\"height\": 99999}}", "", "image.height"},
        BadInput{"bad_set", "{}", "--set render.shading=\"toon\"", "--set render.shading"},
        BadInput{"set_no_equals", "{}", "--set render.shading", "expected KEY.PATH=JSON"},
        BadInput{"missing_scene", "", "", "cannot open the scene file"},
        BadInput{"bad_option", "{}", "--shading toon", "--shading"},
        BadInput{"supersample_zero", "{\"render\": {\"supersample\": 0}}", "", "bad.json:1:28: render.supersample: expected an integer in [1, 8], got 0"},
        BadInput{"supersample_nine", "{\"render\": {\"supersample\": 9}}", "", "bad.json:1:28: render.supersample: expected an integer in [1, 8], got 9"},
        BadInput{"supersample_fraction", "{\"render\": {\"supersample\": 2.5}}", "", "bad.json:1:28: render.supersample: expected an integer in [1, 8], got 2.5"},
        BadInput{"supersample_string", "{\"render\": {\"supersample\": \"x\"}}", "", "bad.json:1:28: render.supersample: expected an integer in [1, 8], got the string \"x\""},
        BadInput{"supersample_set", "{}", "--set render.supersample=0", "(--set render.supersample): render.supersample: expected an integer in [1, 8]"},
        BadInput{"supersample_option", "{}", "--supersample 9", "--supersample"},
        // 2000 × 8 = 16000 a side fits, but 16000 × 16000 samples are more than 8192² in all.
        BadInput{"supersample_too_many", "{\"image\": {\"width\": 2000, \"height\": 2000}, \"render\": {\"supersample\": 8}}", "",
                 "render.supersample: 8 × 8 samples a pixel of a 2000×2000 image are 16000×16000 samples"},
        BadInput{"supersample_option_too_many", "{\"image\": {\"width\": 3000, \"height\": 10}}", "--supersample 6",
                 "render.supersample: 6 × 6 samples a pixel of a 3000×10 image are 18000×60 samples"},
        BadInput{"output_kind", "{}", "--output depth", "--output"},
        BadInput{"normals_pathtrace", "{}", "--output normals --backend pathtrace", "--output normals: backend 'pathtrace' draws the lit colour only"},
        BadInput{"normals_gl", "{}", "--output normals --backend gl", "--output normals: backend 'gl' draws the lit colour only"}),
    [](const auto& p) { return std::string(p.param.name); });

TEST_F(Cli, UnreadableMeshIsAnInputError) {
    // A directory where the mesh should be: unreadable as a file.
    fs::create_directories(dir_ / "dir.obj");
    const std::string scene = write("s.json", R"({"objects": [{"shape": "mesh", "file": "dir.obj"}]})");
    const RunResult r = run("render " + scene + " -o " + path("o.png"));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("objects.0.file"));
}

TEST_F(Cli, UnwritableOutputIsExitOne) {
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("render " + scene + " -o " + path("no/such/dir/o.png"));
    EXPECT_EQ(r.code, 1) << r.out;
}

TEST_F(Cli, BenchPrintsOneMachineReadableLine) {
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("bench " + scene + " --frames 3 --warmup 1 --threads 2");
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* key : {"backend=cpu", "threads=2", "width=32", "height=24", "triangles=", "frames=3",
                            "median_ms=", "min_ms=", "mpix_per_s="})
        EXPECT_THAT(r.out, HasSubstr(key));
    const RunResult j = run("bench " + scene + " --frames 2 --warmup 0 --json");
    EXPECT_THAT(j.out, HasSubstr("\"median_ms\":"));
}

// The suite's Cycles anchor, end to end, with a stand-in for Blender on PATH: cornell.py "renders"
// in 5 s; exr2npy.py writes a 2 × 2 image of one colour. The scene is background only, so the
// path tracer's image (at cornell.py's 512 × 512) is that colour exactly: the same colour is the
// same mean radiance, another blue is named, and 5 s is more than 3× what 262,144 camera rays take.
TEST_F(Cli, BenchComparesThePathTracerWithCyclesThroughItsScripts) {
    write("s.json", R"({"image": {"width": 32, "height": 24, "background": [0.5, 0.25, 0.125]}, "objects": []})");
    write("suite.json", R"({"runs": [], "cycles": {"scene": "s.json", "obj": "box.obj", "samples": 1, "max_depth": 1, "rounds": 1}})");
    fs::create_directories(dir_ / "anchor");
    fs::create_directories(dir_ / "bin");
    write("anchor/cornell.py", "");
    write("anchor/exr2npy.py", "");
    // numpy's .npy: magic, version 1.0, the header's length, a dict padded with spaces to 64 bytes in
    // all, then the floats (little-endian, row by row).
    write("bin/npy.py", "import struct, sys\n"
                        "h = \"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2, 3), }\"\n"
                        "h += ' ' * (63 - (10 + len(h)) % 64) + '\\n'\n"
                        "rgb = [0.5, 0.25, float(sys.argv[2])] * 4\n"
                        "open(sys.argv[1], 'wb').write(b'\\x93NUMPY\\x01\\x00' + struct.pack('<H', len(h)) + h.encode() + struct.pack('<12f', *rgb))\n");
    for (const auto& [blue, expectMet] : {std::pair{"0.125", true}, std::pair{"0.2", false}}) {
        // blender -b --factory-startup --python-exit-code 1 -P SCRIPT -- ARGS…: $6 the script; for
        // exr2npy.py $9 the .npy.
        write("bin/blender", std::string("#!/bin/sh\ncase \"$6\" in\n") +
                                 "  *cornell.py) echo cycles_ms=5000.0 ;;\n"
                                 "  *exr2npy.py) python3 " + path("bin/npy.py") + " \"$9\" " + blue + " ;;\n"
                                 "esac\n");
        fs::permissions(dir_ / "bin/blender", fs::perms::owner_all);
        const RunResult r = run("bench --suite " + path("suite.json") + " --no-gl --rounds 1 --threads 1 --cycles " + path("anchor"),
                                "PATH=" + path("bin") + ":$PATH ");
        EXPECT_EQ(r.code, 0) << r.out;
        EXPECT_THAT(r.out, HasSubstr("Cycles 5000 ms")) << r.out;
        EXPECT_THAT(r.out, HasSubstr("× Cycles ✓")) << r.out;
        if (expectMet) {
            EXPECT_THAT(r.out, HasSubstr("mean radiance shadelab/Cycles: R 1.0000, G 1.0000, B 1.0000")) << r.out;
            EXPECT_THAT(r.out, HasSubstr("every goal met")) << r.out;
        } else {
            EXPECT_THAT(r.out, HasSubstr("mean radiance 0.6250× Cycles' in channel B")) << r.out;
        }
    }
}

TEST_F(Cli, HelpAndInfo) {
    for (const char* cmd : {"--help", "render --help", "bench --help", "info --help"}) {
        const RunResult r = run(cmd);
        EXPECT_EQ(r.code, 0) << cmd;
        EXPECT_THAT(r.out, HasSubstr("Usage")) << cmd;
    }
    const RunResult info = run("info");
    EXPECT_EQ(info.code, 0);
    EXPECT_THAT(info.out, HasSubstr("backends:"));
    EXPECT_THAT(info.out, HasSubstr("SIMD target:"));
    EXPECT_EQ(run("").code, 2);  // a subcommand is required
}

TEST_F(Cli, ThreadsGiveIdenticalFiles) {
    const std::string scene = write("s.json", kGood);
    ASSERT_EQ(run("render " + scene + " -o " + path("a.png") + " --threads 1").code, 0);
    ASSERT_EQ(run("render " + scene + " -o " + path("b.png") + " --threads 2").code, 0);
    EXPECT_EQ(slurp(path("a.png")), slurp(path("b.png")));
}

TEST_F(Cli, FixedFunctionRefusesWhatGl1Lacks) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends";
    // Checked before any GL context is made: the same answer on machines with and without GL.
    const std::string base = R"({"image": {"width": 16, "height": 16}, "render": {"shading": "gouraud",
        "reflection": "blinn-phong"}, "lights": [{"type": "point"}], "objects": [{"shape": "cube"}]})";
    const std::string scene = write("s.json", base);
    const std::string out = path("o.png");
    struct Case {
        const char* args;
        const char* expect;
    };
    for (const Case& c : {Case{"--shading phong", "Phong shading"},
                          Case{"--shading flat", "centroid flat shading"},
                          Case{"--reflection phong", "'phong' reflection"},
                          Case{"--reflection cook-torrance", "'cook-torrance' reflection"},
                          Case{"--set lights.0.type=\"area\" --set lights.0.samples=[3,3]", "more than 8 lights"},
                          Case{"--set render.encoding=srgb", "sRGB"},
                          Case{"--set 'objects.0.material={\"shininess\":200}'", "shininess above 128"}}) {
        const RunResult r = run("render " + scene + " -o " + out + " --backend gl-fixed " + c.args);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
        EXPECT_THAT(r.out, HasSubstr("fixed-function GL has no")) << c.args;
        EXPECT_THAT(r.out, HasSubstr(c.expect)) << c.args;
        EXPECT_FALSE(fs::exists(out));
    }
}

TEST_F(Cli, NoGlContextIsExitOneAndSaysWhatWasTried) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends";
    // Point glvnd at no EGL vendor at all: there is then no way to make a context.
    const std::string noGl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json ";
    const std::string scene = write("s.json", kGood);
    for (const char* backend : {"gl", "gl-fixed"}) {
        const RunResult r = run("render " + scene + " -o " + path("o.png") + " --backend " + backend +
                                    " --shading gouraud --reflection blinn-phong",
                                noGl);
        EXPECT_EQ(r.code, 1) << backend << ": " << r.out;
        EXPECT_THAT(r.out, HasSubstr("no OpenGL context could be created; tried:")) << backend;
        EXPECT_FALSE(fs::exists(path("o.png")));
    }
    const RunResult info = run("info", noGl);
    EXPECT_EQ(info.code, 0);
    EXPECT_THAT(info.out, HasSubstr("GL:           none — no OpenGL context could be created"));
}

TEST_F(Cli, ProbeExplainsAPixel) {
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("probe " + scene + " --pixel 16,12");
    EXPECT_EQ(r.code, 0) << r.out;
    for (const char* part : {"Kd·Id·(N·L)", "Ka·Ia", "Ks·Is·(R·V)^n", "f_att", "8-bit"}) EXPECT_THAT(r.out, HasSubstr(part));
    // Its 8-bit value is the rendered pixel's.
    ASSERT_EQ(run("render " + scene + " -o " + path("o.png")).code, 0);
    const RunResult j = run("probe " + scene + " --pixel 16,12 --json");
    EXPECT_THAT(j.out, HasSubstr("\"rgb8\""));
    EXPECT_THAT(j.out, HasSubstr("\"hit\": true"));
    const RunResult bg = run("probe " + scene + " --pixel 0,0 --json");
    EXPECT_EQ(bg.code, 0);
    EXPECT_THAT(bg.out, HasSubstr("\"hit\": false"));
    const RunResult outside = run("probe " + scene + " --pixel 32,0");
    EXPECT_EQ(outside.code, 2);
    EXPECT_THAT(outside.out, HasSubstr("outside the 32×24 image"));
    const RunResult bad = run("probe " + scene + " --pixel 3x4");
    EXPECT_EQ(bad.code, 2);
    EXPECT_THAT(bad.out, HasSubstr("expected X,Y"));
}

TEST_F(Cli, SetIsRepeatableAndTakesOneValueEach) {
    // --set before the scene must not swallow it; each --set applies.
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("render --set render.shading=flat --set 'lights.0.position=[0,3,3]' " + scene + " -o " +
                            path("o.png"));
    EXPECT_EQ(r.code, 0) << r.out;
    const RunResult bad = run("render " + scene + " -o " + path("o.png") + " --set render.shading=flat --set lights.0.nope=1");
    EXPECT_EQ(bad.code, 2);
    EXPECT_THAT(bad.out, HasSubstr("lights.0.nope"));
}

// render.shadows: cpu traces shadow rays, gl draws shadow maps, fixed-function GL has neither and
// refuses it as bad input.
TEST_F(Cli, ShadowsAreRefusedByFixedFunctionGl) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends";
    const std::string scene = write("s.json", R"({"render": {"shadows": true, "shading": "gouraud", "reflection": "blinn-phong",
        "flat_source": "provoking"}, "lights": [{"type": "point", "position": [0, 3, 0]}], "objects": [{"shape": "cube"}]})");
    const RunResult rr = run("render " + scene + " --backend gl-fixed -o " + path("o.png"));
    EXPECT_EQ(rr.code, 2);
    EXPECT_THAT(rr.out, HasSubstr("fixed-function GL has no shadows"));
    EXPECT_FALSE(fs::exists(path("o.png")));
    const RunResult cpu = run("render " + scene + " -o " + path("c.png"));
    EXPECT_EQ(cpu.code, 0) << cpu.out;
}

// --backend pathtrace: the PNG and the linear PFM, the note about ambient terms, and its errors.
TEST_F(Cli, PathTraceWritesPngAndPfm) {
    const std::string scene = write("p.json", R"({"image": {"width": 24, "height": 16}, "render": {"reflection": "lambert"},
        "lights": [{"type": "point", "position": [0, 3, 2]}], "objects": [{"shape": "sphere", "segments": 12, "rings": 6}]})");
    const RunResult rr = run("render " + scene + " --backend pathtrace --samples 2 --max-depth 2 --seed 7 -o " + path("p.png") +
                             " --pfm " + path("p.pfm"));
    ASSERT_EQ(rr.code, 0) << rr.out;
    EXPECT_THAT(rr.out, HasSubstr("no ambient terms"));
    EXPECT_THAT(rr.out, HasSubstr("Mrays/s"));
    EXPECT_TRUE(fs::exists(path("p.png")));
    const shadelab::LinearImage img = shadelab::readPfm(path("p.pfm"));
    EXPECT_EQ(img.width, 24);
    EXPECT_EQ(img.height, 16);
    // The sphere fills the middle: lit, so some radiance there; the corner is the black background.
    EXPECT_GT(img.pixel(12, 8)[0], 0.0f);
    EXPECT_EQ(img.pixel(0, 0)[0], 0.0f);
    const RunResult pfmOnly = run("render " + scene + " --backend pathtrace --samples 1 -o " + path("only.pfm"));
    EXPECT_EQ(pfmOnly.code, 0) << pfmOnly.out;
    EXPECT_EQ(shadelab::readPfm(path("only.pfm")).width, 24);

    const RunResult cpuPfm = run("render " + scene + " -o " + path("c.pfm"));
    EXPECT_EQ(cpuPfm.code, 2);
    EXPECT_THAT(cpuPfm.out, HasSubstr("--backend pathtrace"));
    EXPECT_FALSE(fs::exists(path("c.pfm")));
    const RunResult zero = run("render " + scene + " --backend pathtrace --samples 0 -o " + path("z.png"));
    EXPECT_EQ(zero.code, 2);
    EXPECT_FALSE(fs::exists(path("z.png")));
}

// -o replaces only regular files: a device or a directory is refused (exit 2, untouched); a
// symbolic link is written through (the link stays, its target is the new image); an existing
// file keeps its permissions.
TEST_F(Cli, OutputGoesOnlyToRegularFiles) {
    const std::string scene = write("s.json", R"({"image": {"width": 8, "height": 8}, "objects": [{"shape": "cube"}]})");
    const RunResult dev = run("render " + scene + " -o /dev/null");
    EXPECT_EQ(dev.code, 2);
    EXPECT_THAT(dev.out, HasSubstr("/dev/null: is a device"));
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
    fs::create_directory(path("dir.png"));
    const RunResult dir = run("render " + scene + " -o " + path("dir.png"));
    EXPECT_EQ(dir.code, 2);
    EXPECT_THAT(dir.out, HasSubstr("is a directory"));

    write("target.png", "old");
    fs::permissions(path("target.png"), fs::perms::owner_read | fs::perms::owner_write);
    fs::create_symlink("target.png", path("link.png"));
    const RunResult link = run("render " + scene + " -o " + path("link.png"));
    ASSERT_EQ(link.code, 0) << link.out;
    EXPECT_TRUE(fs::is_symlink(path("link.png")));
    EXPECT_GT(fs::file_size(path("target.png")), 3u);  // the image, not "old"
    EXPECT_EQ(fs::status(path("target.png")).permissions() & fs::perms::mask,
              fs::perms::owner_read | fs::perms::owner_write);
    fs::create_symlink("loop.png", path("loop.png"));
    const RunResult loop = run("render " + scene + " -o " + path("loop.png"));
    EXPECT_EQ(loop.code, 2);
    EXPECT_THAT(loop.out, HasSubstr("do not end"));
}

// A directory given as the scene, and a pixel too large for an int, are named as what they are.
TEST_F(Cli, DirectorySceneAndHugePixel) {
    fs::create_directory(path("scene.d"));
    const RunResult d = run("render " + path("scene.d") + " -o " + path("o.png"));
    EXPECT_EQ(d.code, 2);
    EXPECT_THAT(d.out, HasSubstr("is a directory, not a scene file"));
    const std::string scene = write("s.json", kGood);
    const RunResult p = run("probe " + scene + " --pixel 99999999999,0");
    EXPECT_EQ(p.code, 2);
    EXPECT_THAT(p.out, HasSubstr("--pixel 99999999999,0: expected X,Y in 0..16383"));
}

// An option error is one line with the prefix, like every other error (CLI11 printed two).
TEST_F(Cli, OptionErrorsAreOneLine) {
    const RunResult r = run("render --shading toon x.json -o " + path("o.png"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "shadelab: --shading: toon not in {flat,gouraud,phong} (shadelab render --help explains the options)\n");
}

// A name with a newline in it (from the scene file) does not split the message: one line, the
// newline written as \n.
TEST_F(Cli, MessagesStayOnOneLine) {
    const std::string scene = write("n.json", R"({"camera": {"fo\nv": 40}})");
    const RunResult r = run("render " + scene + " -o " + path("o.png"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("camera.fo\\nv: unknown key"));
}

// The rows of `img` in [y0, y1) that have ink (a pixel darker than mid-grey) in [x0, x1): how
// tall the text there is drawn, from its highest to its lowest inked row.
int inkHeight(const shadelab::test::Png& img, int x0, int x1, int y0, int y1) {
    int top = -1, bottom = -1;
    for (int y = y0; y < std::min(y1, img.h); ++y)
        for (int x = x0; x < std::min(x1, img.w); ++x)
            if (img.lum(x, y) < 128) {
                if (top < 0) top = y;
                bottom = y;
                break;
            }
    return top < 0 ? 0 : bottom - top + 1;
}

// The README's slide example, as a teacher runs it: three 1920 × 1080 slides from
// examples/slides, labels that read on a projector, and reproduce-it commands that work as
// printed and give the very pixels of the slide's panels.
TEST_F(Cli, TheSlideExampleWorksAsPrinted) {
    if (run("gallery --help").code != 0) GTEST_SKIP() << "this build has no gallery";
    const std::string src = SHADELAB_SOURCE_DIR, bin = SHADELAB_BINARY;
    const std::string out = path("slides");
    // stderr is a pipe here: one progress line per figure, no carriage returns.
    const RunResult r = shadelab::test::runCommand("cd " + src + " && " + bin + " gallery --scenes examples/slides -o " + out + " --slide 16:9");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find('\r'), std::string::npos) << r.out;
    EXPECT_THAT(r.out, HasSubstr("[1/3] fig7-01  Flat, Gouraud and Phong shading of the same sphere\n"));
    EXPECT_THAT(r.out, HasSubstr("[3/3] done\n"));

    std::ifstream in(out + "/gallery.json");
    const nlohmann::json g = nlohmann::json::parse(in);
    ASSERT_EQ(g["figures"].size(), 3u);
    int commands = 0;
    for (const auto& f : g["figures"]) {
        const std::string file = f["file"];
        const shadelab::test::Png slide = shadelab::test::loadPng(out + "/" + file);
        EXPECT_EQ(slide.w, 1920) << file;
        EXPECT_EQ(slide.h, 1080) << file;
        EXPECT_EQ(f["command"].get<std::string>().rfind(bin + " gallery -o " + out + " --scenes examples/slides --slide 16:9 --only 7-", 0), 0u)
            << f["command"];
        for (const auto& p : f["data"]["panels"]) {
            const int x = p["rect"][0], y = p["rect"][1], w = p["rect"][2], h = p["rect"][3];
            // Three panels across a 1920-pixel slide: each well over a quarter of its width.
            EXPECT_GT(w, 500) << file;
            // The label under the panel is drawn 30 px tall (its inked rows: over 20; a page's
            // 12 px labels ink about 11).
            EXPECT_GT(inkHeight(slide, x, x + w, y + h + 2, y + h + 60), 20) << file << " " << p["label"];
            // The panel's command, as printed (the tool as it was called), from the folder the
            // gallery was made in; only its output file moved.
            std::string cmd = p["command"];
            ASSERT_EQ(cmd.rfind(bin + " render ", 0), 0u) << cmd;
            const std::string png = path("panel.png");
            cmd.replace(cmd.find("-o panel.png"), 12, "-o " + png);
            const RunResult pr = shadelab::test::runCommand("cd " + src + " && " + cmd);
            ASSERT_EQ(pr.code, 0) << cmd << "\n" << pr.out;
            const shadelab::test::Png alone = shadelab::test::loadPng(png);
            ASSERT_EQ(alone.w, w);
            ASSERT_EQ(alone.h, h);
            int worst = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i)
                    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(alone.px(i, j)[c] - slide.px(x + i, y + j)[c]));
            EXPECT_EQ(worst, 0) << cmd << ": the panel on the slide and the command's image differ";
            ++commands;
        }
    }
    EXPECT_EQ(commands, 9);
    // The pages are the teacher's: their title, the scene folder they gave; the example has
    // Korean beside its English, so index.html is Korean and index.en.html English.
    std::ifstream page(out + "/index.en.html");
    const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
    EXPECT_THAT(html, HasSubstr("<h1>Lecture 7 — Shading and light sources</h1>"));
    EXPECT_THAT(html, HasSubstr("Figure 7-1</span>"));
    EXPECT_THAT(html, HasSubstr("Regenerate: <code>" + bin + " gallery -o " + out + " --scenes examples/slides --slide 16:9</code>"));
    EXPECT_EQ(html.find("그림"), std::string::npos) << "Korean on the English page";
    EXPECT_EQ(html.find("scenes/gallery"), std::string::npos);
    std::ifstream koPage(out + "/index.html");
    const std::string ko((std::istreambuf_iterator<char>(koPage)), std::istreambuf_iterator<char>());
    EXPECT_THAT(ko, HasSubstr("<h1>7강 — 음영과 광원</h1>"));
    EXPECT_THAT(ko, HasSubstr("그림 7-1</span>"));
    EXPECT_EQ(ko.find("Lecture 7"), std::string::npos) << "English on the Korean page";

    // Without --slide: 1.4 times the manifest's panel size (300 × 225: 420 × 315) and 20 px
    // labels; --label-size 30 makes them larger.
    // (The label's rows only: the figure number under it starts 1.35 label sizes below the panel.)
    for (const auto& [args, size, lo, hi] : {std::tuple<std::string, int, int, int>{"", 20, 15, 26}, {" --label-size 30", 30, 22, 39}}) {
        const std::string page2 = path("page");
        fs::remove_all(page2);
        const RunResult pr = shadelab::test::runCommand("cd " + src + " && " + bin + " gallery --scenes examples/slides -o " + page2 +
                                                        " --only 7-1" + args);
        ASSERT_EQ(pr.code, 0) << pr.out;
        std::ifstream in2(page2 + "/gallery.json");
        const nlohmann::json p = nlohmann::json::parse(in2)["figures"][0]["data"]["panels"][0];
        EXPECT_EQ(p["rect"][2], 420);
        EXPECT_EQ(p["rect"][3], 315);
        const shadelab::test::Png img = shadelab::test::loadPng(page2 + "/fig7-01.png");
        const int x = p["rect"][0], y = p["rect"][1];
        const int ink = inkHeight(img, x, x + 420, y + 315 + 2, y + 315 + size * 13 / 10);
        EXPECT_GE(ink, lo) << args;
        EXPECT_LE(ink, hi) << args;
    }
}

// --slide takes 16:9, 4:3 or WxH; anything else is a located refusal (exit 2).
TEST_F(Cli, SlideSizes) {
    if (run("gallery --help").code != 0) GTEST_SKIP() << "this build has no gallery";
    const std::string src = SHADELAB_SOURCE_DIR;
    for (const char* bad : {"16x", "wide", "100x100", "1920x1080x3"}) {
        const RunResult r = run("gallery --scenes " + src + "/examples/slides -o " + path("s") + " --slide " + bad);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
        EXPECT_THAT(r.out, HasSubstr(std::string("--slide ") + bad)) << r.out;
    }
    const RunResult ok = run("gallery --scenes " + src + "/examples/slides -o " + path("s") + " --slide 4:3 --only 7-3");
    ASSERT_EQ(ok.code, 0) << ok.out;
    const shadelab::test::Png img = shadelab::test::loadPng(path("s") + "/fig7-03.png");
    EXPECT_EQ(img.w, 1440);
    EXPECT_EQ(img.h, 1080);
}

// The warnings pass: a located line on stderr and exit 0; --no-warnings silences it;
// --warnings-as-errors makes it exit 2 with nothing written; `check` runs only the pass.
TEST_F(Cli, WarningsAreLocatedAndCanBeSilencedOrFatal) {
    const std::string scene = write("spot.json", R"({
  "camera": {"eye": [0, 5, 6], "target": [0, 0, 0]},
  "lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0.5}],
  "objects": [{"shape": "plane", "size": 8, "subdivisions": 32, "material": "white_plastic"}]
})");
    const std::string line = "shadelab: " + scene + ":3:89: warning: lights.0.cutoff: a cone of 0.5°: the cutoff is in degrees — did you mean 28.6° (0.5 radians)?\n";
    const RunResult r = run("render " + scene + " -o " + path("a.png") + " --width 64 --height 48");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr(line));
    EXPECT_TRUE(fs::exists(path("a.png")));

    const RunResult quiet = run("render " + scene + " -o " + path("b.png") + " --width 64 --height 48 --no-warnings");
    EXPECT_EQ(quiet.code, 0);
    EXPECT_THAT(quiet.out, Not(HasSubstr("warning")));

    const RunResult fatal = run("render " + scene + " -o " + path("c.png") + " --width 64 --height 48 --warnings-as-errors");
    EXPECT_EQ(fatal.code, 2);
    EXPECT_THAT(fatal.out, HasSubstr(line));
    EXPECT_THAT(fatal.out, HasSubstr("1 warning above, and --warnings-as-errors"));
    EXPECT_FALSE(fs::exists(path("c.png")));

    // check: the same line, a summary, exit 0; the fixed scene (via --set) has none.
    const RunResult c = run("check " + scene);
    EXPECT_EQ(c.code, 0);
    EXPECT_THAT(c.out, HasSubstr(line));
    EXPECT_THAT(c.out, HasSubstr(scene + ": 1 warning\n"));
    const RunResult fixed = run("check " + scene + " --set lights.0.cutoff=28.6");
    EXPECT_EQ(fixed.code, 0);
    EXPECT_EQ(fixed.out, scene + ": no warnings\n");
    // A value a --set gives is located at the --set.
    const RunResult set = run("check " + scene + " --set lights.0.cutoff=0.25");
    EXPECT_THAT(set.out, HasSubstr(scene + " (--set lights.0.cutoff): warning: lights.0.cutoff: a cone of 0.25°"));
    EXPECT_EQ(run("check " + scene + " --warnings-as-errors").code, 2);
    // The probe warns too (and still answers).
    const RunResult p = run("probe " + scene + " --pixel 10,10");
    EXPECT_EQ(p.code, 0);
    EXPECT_THAT(p.out, HasSubstr("warning: lights.0.cutoff"));
}

// The probe says why a light adds nothing (the spot of scenes/lights.json, aimed at the middle,
// seen from a floor point at the left: 66.3° off its axis, cutoff 28°), --brief leaves the zero
// rows out, and the last line (and the JSON's "dominant") names the term that makes the colour.
TEST_F(Cli, TheProbeExplainsItsZeros) {
    const std::string scene = std::string(SHADELAB_SOURCE_DIR) + "/scenes/lights.json";
    const RunResult full = run("probe " + scene + " --pixel 120,200");
    ASSERT_EQ(full.code, 0) << full.out;
    EXPECT_THAT(full.out, HasSubstr("    outside the cone: 66.3° from the spot axis, cutoff 28° (f_spot = 0: no ambient, diffuse or specular)\n"));
    EXPECT_THAT(full.out, HasSubstr("= (0.0000, 0.0000, 0.0000)"));
    EXPECT_THAT(full.out, HasSubstr("\nwhy: mostly the diffuse term of light 0 (93 % of I): N·L = 0.626\n"));
    const RunResult brief = run("probe " + scene + " --pixel 120,200 --brief");
    ASSERT_EQ(brief.code, 0) << brief.out;
    EXPECT_THAT(brief.out, HasSubstr("  light 1 (spot): adds nothing: outside the cone: 66.3° from the spot axis, cutoff 28°"));
    EXPECT_THAT(brief.out, Not(HasSubstr("(0.0000, 0.0000, 0.0000)")));
    EXPECT_THAT(brief.out, HasSubstr("8-bit: (79, 68, 49)\n"));  // the same pixel, the same answer
    EXPECT_THAT(full.out, HasSubstr("8-bit: (79, 68, 49)\n"));
    const RunResult json = run("probe " + scene + " --pixel 120,200 --json");
    ASSERT_EQ(json.code, 0);
    const nlohmann::json j = nlohmann::json::parse(json.out);
    const nlohmann::json& spot = j["lights"][1]["terms"];
    EXPECT_EQ(spot["why"], "outside_cone");
    EXPECT_NEAR(spot["spot_angle"].get<double>(), 66.33, 0.01);
    EXPECT_NEAR(spot["cutoff"].get<double>(), 28.0, 1e-4);
    EXPECT_EQ(j["lights"][0]["terms"]["why"], "lit");
    EXPECT_EQ(j["dominant"]["term"], "diffuse");
    EXPECT_EQ(j["dominant"]["light"], 0);
    EXPECT_EQ(j["dominant"]["text"], "mostly the diffuse term of light 0 (93 % of I): N·L = 0.626");
}

// Your own manifest: a panel's scene is checked for plausible mistakes like any scene (located
// in the scene, with the figure and panel), --warnings-as-errors stops it, and without a
// "panel" size the panels take the scene's aspect (a 900 × 320 scene: 300 × 107, not cropped).
TEST_F(Cli, AGalleryWarnsAboutItsPanelsScenes) {
    if (run("gallery --help").code != 0) GTEST_SKIP() << "this build has no gallery";
    const std::string src = SHADELAB_SOURCE_DIR;
    fs::create_directories(path("mine"));
    fs::copy_file(src + "/examples/slides/spot.json", path("mine/spot.json"));
    fs::copy_file(src + "/scenes/shading.json", path("mine/wide.json"));
    write("mine/figures.json", R"({"figures": [
  {"numbers": ["1-1"], "scene": "spot.json",
   "panels": [{"label": "right", "set": ["lights.0.cutoff=20"]}, {"label": "bad", "set": ["lights.0.cutoff=0.5"]}]},
  {"numbers": ["1-2"], "panels": [{"label": "wide", "scene": "wide.json"}]}
]})");
    const RunResult r = run("gallery --scenes " + path("mine") + " -o " + path("out"));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr(path("mine/spot.json") + " (--set lights.0.cutoff): warning: lights.0.cutoff: a cone of 0.5°"));
    EXPECT_THAT(r.out, HasSubstr("(figure 1-1, panel \"bad\", " + path("mine/figures.json") + ":3:66)"));
    EXPECT_EQ(r.out.find("panel \"right\""), std::string::npos) << r.out;
    std::ifstream in(path("out") + "/gallery.json");
    const nlohmann::json g = nlohmann::json::parse(in);
    const nlohmann::json& rect = g["figures"][1]["data"]["panels"][0]["rect"];
    // 300 × 107 (300 × 320 / 900 = 106.7), on the page 1.4 times that.
    EXPECT_EQ(rect[2], 420);
    EXPECT_EQ(rect[3], 150);
    EXPECT_EQ(g["figures"][0]["data"]["panels"][0]["rect"][3], 315);  // spot.json is 640 × 480: 300 × 225
    const RunResult fatal = run("gallery --scenes " + path("mine") + " -o " + path("out2") + " --warnings-as-errors");
    EXPECT_EQ(fatal.code, 2) << fatal.out;
    EXPECT_FALSE(fs::exists(path("out2") + "/index.html"));
    const RunResult quiet = run("gallery --scenes " + path("mine") + " -o " + path("out3") + " --no-warnings");
    EXPECT_EQ(quiet.code, 0);
    EXPECT_EQ(quiet.out.find("warning"), std::string::npos) << quiet.out;
}

// ---- Korean (docs/i18n.md): --language ko, or LANG=ko_KR.UTF-8 as gettext reads it ----

namespace {


// The runs of three or more English words in a Korean text: an English sentence left in it. Not
// words here: a line that is a command ("  shadelab render …"), anything in backquotes or braces,
// option names (-o, --set), file names and paths, keys (with '.', '_', '=', '/' or digits),
// acronyms and symbols (TEXT, PNG, N·L), and the values the command line and the scene file take
// as they are spelled (phong, gouraud, cpu, pathtrace, …: `values`).
std::vector<std::string> englishRuns(const std::string& text) {
    static const std::set<std::string> values{
        // --backend, --simd, --language, the scene's enums and shapes (shadelab/names.h), the bench's keys
        "cpu", "gl", "gl-fixed", "pathtrace", "auto", "off", "scalar", "en", "ko", "flat", "gouraud", "phong", "lambert", "blinn-phong",
        "cook-torrance", "oren-nayar", "provoking", "centroid", "beckmann", "ggx", "smith", "linear", "srgb", "local", "infinite",
        "point", "directional", "spot", "area", "sphere", "icosphere", "cube", "plane", "cylinder", "cone", "torus", "teapot", "mesh",
        "backend", "threads", "width", "height", "triangles", "rasterized", "frames", "scene", "samples", "rays", "true", "false",
        "null", "obj", "gltf", "glb", "ply", "stl", "llvmpipe", "glbench", "shadebench", "malloc", "libpng", "libjpeg", "shadelab"};
    std::vector<std::string> runs;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t start = line.find_first_not_of(' ');
        if (start == std::string::npos || line.compare(start, 9, "shadelab ") == 0) continue;
        line = std::regex_replace(line, std::regex("`[^`]*`|\\{[^}]*\\}"), " ");
        std::istringstream words(line);
        std::vector<std::string> run;
        auto flush = [&] {
            if (run.size() >= 3) {
                std::string r;
                for (const auto& w : run) r += (r.empty() ? "" : " ") + w;
                runs.push_back(r + "   [in: " + line + "]");
            }
            run.clear();
        };
        for (std::string w; words >> w;) {
            const std::string bare = std::regex_replace(w, std::regex("^[(\\[\"']+|[)\\]\"',.;:!?]+$"), "");
            const bool english = std::regex_match(bare, std::regex("[A-Za-z][a-z]+(-[a-z]+)*('s)?")) && !values.count(bare);
            if (english) run.push_back(bare);
            else flush();
        }
        flush();
    }
    return runs;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
}

// The numbers of a text, in order of size (the Korean transcript says them in another order where
// Korean puts the words round them in another order).
std::vector<std::string> numbers(const std::string& text) {
    std::vector<std::string> out;
    const std::regex number("-?[0-9]+(\\.[0-9]+)?");
    for (std::sregex_iterator m(text.begin(), text.end(), number), end; m != end; ++m) out.push_back(m->str());
    std::sort(out.begin(), out.end());
    return out;
}

const char* kOnlyLang = "LANG=ko_KR.UTF-8 ";  // run() unsets LANGUAGE, LC_ALL and LC_MESSAGES

}  // namespace

// LANG=ko_KR.UTF-8 alone (whether or not this machine has generated that locale) and --language ko
// speak Korean; --language en speaks English whatever LANG says; so does an unknown language.
TEST_F(Cli, TheLanguageComesFromLangOrTheOption) {
    const RunResult byLang = run("info", kOnlyLang);
    EXPECT_EQ(byLang.code, 0) << byLang.out;
    EXPECT_THAT(byLang.out, HasSubstr("렌더러:"));
    EXPECT_THAT(byLang.out, Not(HasSubstr("backends:")));
    const RunResult byOption = run("info --language ko");
    EXPECT_THAT(byOption.out, HasSubstr("렌더러:"));
    const RunResult english = run("info --language en", kOnlyLang);
    EXPECT_EQ(english.code, 0);
    EXPECT_THAT(english.out, HasSubstr("backends:"));
    EXPECT_FALSE(hasHangul(english.out)) << english.out;
    const RunResult list = run("info", "LANGUAGE=fr:ko LANG=C.UTF-8 ");  // the first language shadelab knows
    EXPECT_THAT(list.out, HasSubstr("렌더러:"));
    const RunResult french = run("info", "LANG=fr_FR.UTF-8 ");
    EXPECT_THAT(french.out, HasSubstr("backends:"));
    const RunResult bad = run("info --language fr");
    EXPECT_EQ(bad.code, 2);
    EXPECT_THAT(bad.out, HasSubstr("--language: fr not in {en,ko}"));
}

// A bad scene in Korean: exit 2, one line that starts with the file:line:column and the key path
// as in English, the rest Korean, and nothing written.
TEST_F(Cli, AKoreanErrorIsLocatedFirstAndWritesNothing) {
    struct Case {
        const char* scene;
        const char* args;
        const char* english;  // the English message's location and key path
        const char* korean;   // the words after it
    };
    for (const Case& c : {Case{"{\"camera\": {\"fovy\": 40}}", "", "bad.json:1:13: camera.fovy: ", "알 수 없는 키 \"fovy\"입니다"},
                          Case{"{\"image\": {\"width\": 32,,}}", "", "bad.json:1:24: ", "올바르지 않은 JSON: 구문 오류"},
                          Case{"{\"lights\": [{\"type\": \"spot\", \"cutoff\": 120}]}", "", "bad.json:1:40: lights.0.cutoff: ",
                               "[0, 90] 범위의 숫자나 180이어야 하는데 120입니다"},
                          Case{"{\"objects\": [{\"shape\": \"mesh\", \"file\": \"gone.obj\"}]}", "", "bad.json:1:", "열 수 없습니다"},
                          Case{"{}", "--set render.shading=\"toon\"", "bad.json (--set render.shading): render.shading: ",
                               "가운데 하나여야 하는데 문자열 \"toon\"입니다"}}) {
        const std::string scene = write("bad.json", c.scene);
        const std::string out = path("out.png");
        for (const std::string& env : {std::string(kOnlyLang), std::string()}) {
            const RunResult r = run("render " + scene + " -o " + out + " " + c.args + (env.empty() ? " --language ko" : ""), env);
            EXPECT_EQ(r.code, 2) << r.out;
            EXPECT_EQ(r.out.rfind("shadelab: " + path(c.english), 0), 0u) << r.out;
            EXPECT_THAT(r.out, HasSubstr(c.korean));
            EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
            EXPECT_FALSE(fs::exists(out));
        }
    }
    // The option errors too: one line, the option first, where the help is.
    const RunResult option = run("render --shading toon x.json -o " + path("o.png"), kOnlyLang);
    EXPECT_EQ(option.code, 2);
    EXPECT_EQ(option.out, "shadelab: --shading: {flat,gouraud,phong} 가운데 하나여야 하는데 toon입니다 (옵션 설명: shadelab render --help)\n");
    const RunResult missing = run("render -o " + path("o.png"), kOnlyLang);
    EXPECT_EQ(missing.code, 2);
    EXPECT_EQ(missing.out, "shadelab: scene: 꼭 주어야 합니다 (옵션 설명: shadelab render --help)\n");
    EXPECT_EQ(run("", kOnlyLang).code, 2);
    EXPECT_TRUE(hasHangul(run("", kOnlyLang).out));
    EXPECT_THAT(run("render x.json -o o.png extra", kOnlyLang).out, HasSubstr("받지 않는 인수: extra"));
    EXPECT_THAT(run("probe x.json --pixel", kOnlyLang).out, HasSubstr("--pixel: 값 1개가 빠졌습니다"));
    EXPECT_THAT(run("render x.json -o o.png --width 0", kOnlyLang).out, HasSubstr("--width: 1부터 16384까지의 정수여야 하는데 0입니다"));
}

// The probe of a known pixel (the spot of scenes/lights.json seen from the floor at the left) in
// Korean: the chapter's words, and the very numbers of the English transcript.
TEST_F(Cli, TheKoreanProbeSaysTheChaptersWordsWithTheSameNumbers) {
    const std::string scene = std::string(SHADELAB_SOURCE_DIR) + "/scenes/lights.json";
    for (const char* brief : {"", " --brief"}) {
        const RunResult en = run("probe " + scene + " --pixel 120,200" + brief);
        const RunResult ko = run("probe " + scene + " --pixel 120,200" + brief + " --language ko");
        ASSERT_EQ(en.code, 0) << en.out;
        ASSERT_EQ(ko.code, 0) << ko.out;
        EXPECT_EQ(numbers(ko.out), numbers(en.out)) << ko.out;
        for (const char* word : {"픽셀 (120, 200): 물체 0 (평면, 재질 floor)", "음영방법 퐁 셰이딩, 반사모델 퐁 반사모델", "광원 1 (스포트라이트)",
                                 "원뿔 밖입니다(스포트라이트 축에서 66.3°, 차단각 28°)", "8비트: (79, 68, 49)\n",
                                 "이유: 대부분 광원 0의 확산광 항 (I의 93 %): N·L = 0.626\n"})
            EXPECT_THAT(ko.out, HasSubstr(word)) << brief;
        EXPECT_EQ(joined(englishRuns(ko.out)), "") << ko.out;
    }
    // The chapter's own example pixel, Korean from top to bottom.
    const RunResult shading = run("probe " + std::string(SHADELAB_SOURCE_DIR) + "/scenes/shading.json --pixel 700,120 --language ko");
    ASSERT_EQ(shading.code, 0) << shading.out;
    for (const char* word : {"음영방법 퐁 셰이딩, 반사모델 퐁 반사모델", "정점의 법선벡터", "광원 0 (위치성 광원)", "8비트: (172, 209, 255)",
                             "이유: 대부분 광원 0의 경면광 항 (I의 51 %): (R·V)^n = 0.589"})
        EXPECT_THAT(shading.out, HasSubstr(word));
    EXPECT_EQ(joined(englishRuns(shading.out)), "") << shading.out;
    // --json: the same keys and numbers; its sentences in Korean.
    const nlohmann::json je = nlohmann::json::parse(run("probe " + scene + " --pixel 120,200 --json").out);
    const nlohmann::json jk = nlohmann::json::parse(run("probe " + scene + " --pixel 120,200 --json --language ko").out);
    EXPECT_EQ(jk["dominant"]["text"], "대부분 광원 0의 확산광 항 (I의 93 %): N·L = 0.626");
    EXPECT_EQ(jk["lights"][1]["terms"]["note"], "원뿔 밖입니다(스포트라이트 축에서 66.3°, 차단각 28°). f_spot = 0이라 주변광도 확산광도 경면광도 없습니다");
    nlohmann::json words = je;
    words["dominant"]["text"] = jk["dominant"]["text"];
    for (std::size_t i = 0; i < je["lights"].size(); ++i)
        if (je["lights"][i]["terms"].contains("note")) words["lights"][i]["terms"]["note"] = jk["lights"][i]["terms"]["note"];
    EXPECT_EQ(jk, words) << "the Korean JSON differs from the English in more than its sentences";
}

// The warnings in Korean: located as in English, "경고:" for "warning:", the summary counted.
TEST_F(Cli, KoreanWarningsAreLocated) {
    const std::string scene = write("spot.json", R"({
  "camera": {"eye": [0, 5, 6], "target": [0, 0, 0]},
  "lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0.5}],
  "objects": [{"shape": "plane", "size": 8, "subdivisions": 32, "material": "white_plastic"}]
})");
    const RunResult c = run("check " + scene, kOnlyLang);
    EXPECT_EQ(c.code, 0);
    EXPECT_THAT(c.out, HasSubstr("shadelab: " + scene + ":3:89: 경고: lights.0.cutoff: 원뿔이 0.5°입니다. 차단각의 단위는 도입니다"));
    EXPECT_THAT(c.out, HasSubstr(scene + ": 경고 1개\n"));
    const RunResult fatal = run("render " + scene + " -o " + path("c.png") + " --warnings-as-errors", kOnlyLang);
    EXPECT_EQ(fatal.code, 2);
    EXPECT_THAT(fatal.out, HasSubstr(scene + ": 위에 경고가 1개 있고 --warnings-as-errors가 주어졌습니다"));
    EXPECT_FALSE(fs::exists(path("c.png")));
    EXPECT_EQ(run("check " + scene + " --set lights.0.cutoff=28.6", kOnlyLang).out, scene + ": 경고 없음\n");
}

// Every command's --help in Korean, CLI11's words (Usage, OPTIONS, REQUIRED, the groups, the
// checks' descriptions) included: no English sentence left in it.
TEST_F(Cli, EveryHelpIsKorean) {
    std::vector<std::string> commands{"", "render", "probe", "check", "bench", "info"};
    if (run("gallery --help").code == 0) commands.push_back("gallery");
    for (const std::string& c : commands) {
        const RunResult r = run(c + (c.empty() ? "" : " ") + "--help", kOnlyLang);
        EXPECT_EQ(r.code, 0) << c;
        EXPECT_THAT(r.out, HasSubstr("사용법: shadelab")) << c;
        EXPECT_THAT(r.out, HasSubstr("옵션:")) << c;
        EXPECT_THAT(r.out, Not(HasSubstr("Usage"))) << c;
        EXPECT_EQ(joined(englishRuns(r.out)), "") << "shadelab " << c << " --help:\n" << r.out;
    }
    // The columns line up by display width: a description starts in column 31 after a Korean type name.
    const RunResult render = run("render --help --language ko");
    EXPECT_THAT(render.out, HasSubstr("\n  --seed 부호 없는 정수       pathtrace: "));
}

// A white emitting plane's edge 13 samples of 32 into a 8×8 image at render.supersample 4, the
// rest black: column 3 holds samples 12..15, one white and three black in each of its 4 rows.
// A white emitting plane (size 6, turned to face the camera, its right edge at x = 3 − 3.1875 =
// −0.1875), seen from z = 1 with fov_y 90°: on the plane x_ndc = x, so the edge is at
// x_ndc = 2·13/32 − 1 = −0.1875, 13 samples of 32 into the 8×8 image at render.supersample 4.
// Column 3 holds samples 12..15: in each of its 4 rows one white and three black.
const char* kEdge = R"({"image": {"width": 8, "height": 8, "background": [0, 0, 0]},
  "camera": {"eye": [0, 0, 1], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 90, "near": 0.1, "far": 10},
  "ambient": [0, 0, 0], "lights": [],
  "materials": {"white": {"ka": [0, 0, 0], "kd": [0, 0, 0], "ks": [0, 0, 0], "ke": [1, 1, 1]}},
  "objects": [{"shape": "plane", "size": 6, "material": "white",
               "transform": {"rotate": [90, 0, 0], "translate": [-3.1875, 0, 0]}}]})";

TEST_F(Cli, SupersampleIsTheMeanOfTheSamples) {
    const std::string scene = write("edge.json", kEdge);
    ASSERT_EQ(run("render " + scene + " -o " + path("k4.png") + " --supersample 4").code, 0);
    const shadelab::test::Png img = shadelab::test::loadPng(path("k4.png"));
    ASSERT_EQ(img.w, 8);
    ASSERT_EQ(img.h, 8);
    // The edge is at x_ndc = 2·13/32 − 1 = −0.1875 (the plane at distance 1, fovy 90°: x = x_ndc).
    // Column 3: 4 white samples of 16, (4·255 + ⌊16/2⌋) / 16 = 1028 / 16 = 64 (64.25 floored).
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 8; ++x) {
            const int want = x < 3 ? 255 : x == 3 ? 64 : 0;
            EXPECT_EQ(img.px(x, y)[0], want) << x << "," << y;
            EXPECT_EQ(img.px(x, y)[2], want) << x << "," << y;
        }
    }
    // --set render.supersample and the option give the same file; so do 1 and 3 threads.
    ASSERT_EQ(run("render " + scene + " -o " + path("set.png") + " --set render.supersample=4 --threads 1").code, 0);
    ASSERT_EQ(run("render " + scene + " -o " + path("t3.png") + " --supersample 4 --threads 3").code, 0);
    EXPECT_EQ(slurp(path("k4.png")), slurp(path("set.png")));
    EXPECT_EQ(slurp(path("k4.png")), slurp(path("t3.png")));
    // sRGB: the samples decoded, averaged and encoded: 1/4 of white is 0.25 linear,
    // 255·(1.055·0.25^(1/2.4) − 0.055) = 255·0.53709 = 136.96 → 137.
    ASSERT_EQ(run("render " + scene + " -o " + path("srgb.png") + " --supersample 4 --set render.encoding=srgb").code, 0);
    const shadelab::test::Png s = shadelab::test::loadPng(path("srgb.png"));
    EXPECT_EQ(s.px(3, 0)[0], 137);
    EXPECT_EQ(s.px(2, 0)[0], 255);
    EXPECT_EQ(s.px(4, 0)[0], 0);
    // Without supersampling the edge pixel's centre (x_ndc = 2·3.5/8 − 1 = −0.125) is right of the edge: black.
    ASSERT_EQ(run("render " + scene + " -o " + path("k1.png")).code, 0);
    const shadelab::test::Png one = shadelab::test::loadPng(path("k1.png"));
    EXPECT_EQ(one.px(2, 0)[0], 255);
    EXPECT_EQ(one.px(3, 0)[0], 0);
    // --supersample 1 is the plain render, byte for byte.
    ASSERT_EQ(run("render " + scene + " -o " + path("one.png") + " --supersample 1").code, 0);
    EXPECT_EQ(slurp(path("k1.png")), slurp(path("one.png")));
}

TEST_F(Cli, SupersampleOnEveryBackend) {
    const std::string scene = write("edge.json", kEdge);
    std::vector<std::string> backends{"pathtrace"};
    if (SHADELAB_TESTS_WITH_GL) backends.insert(backends.end(), {"gl", "gl-fixed"});
    for (const std::string& b : backends) {
        const std::string extra = b == "pathtrace" ? " --samples 1" : " --shading gouraud --reflection blinn-phong";
        const RunResult r = run("render " + scene + " -o " + path(b + ".png") + " --supersample 4 --backend " + b + extra);
        if (r.code == 1 && r.out.find("no OpenGL context") != std::string::npos) continue;  // a machine without GL
        ASSERT_EQ(r.code, 0) << b << ": " << r.out;
        const shadelab::test::Png img = shadelab::test::loadPng(path(b + ".png"));
        ASSERT_EQ(img.w, 8) << b;
        EXPECT_EQ(img.px(2, 4)[0], 255) << b;
        EXPECT_EQ(img.px(4, 4)[0], 0) << b;
        // 4 of 16 samples: the bytes' mean (4·255 + 8) / 16 = 64; the path tracer's radiance
        // mean 4·1/16 = 0.25 → 255·0.25 = 63.75 → 64 (its jittered paths stay in their sub-pixel,
        // and the edge is on a sub-pixel boundary).
        EXPECT_EQ(img.px(3, 4)[0], 64) << b;
    }
}

TEST_F(Cli, OutputNormalsIsTheCpuRenderersNormalView) {
    const std::string scene = write("s.json", kGood);
    const RunResult r = run("render " + scene + " -o " + path("n.png") + " --output normals --shading flat");
    ASSERT_EQ(r.code, 0) << r.out;
    const shadelab::test::Png n = shadelab::test::loadPng(path("n.png"));
    ASSERT_EQ(n.w, 32);
    // The sphere's centre faces the camera (on +z, 3 units away by default): N ≈ (0, 0, 1) → (128, 128, 255) within a facet's tilt.
    const unsigned char* c = n.px(16, 12);
    EXPECT_NEAR(c[0], 128, 40);
    EXPECT_NEAR(c[1], 128, 40);
    EXPECT_GT(c[2], 230);
    ASSERT_EQ(run("render " + scene + " -o " + path("c.png") + " --output color").code, 0);
    ASSERT_EQ(run("render " + scene + " -o " + path("d.png")).code, 0);
    EXPECT_EQ(slurp(path("c.png")), slurp(path("d.png")));
    EXPECT_NE(slurp(path("c.png")), slurp(path("n.png")));
}

TEST_F(Cli, TheProbeOfASupersampledPixel) {
    // The probe explains the sample nearest the pixel centre and says the pixel is their mean:
    // its rgb8 is the supersampled render's pixel, its sample_rgb8 the pixel of a render with one
    // sample a pixel at 3× the size, (3x + 1, 3y + 1).
    const std::string scene = write("s.json", kGood);
    ASSERT_EQ(run("render " + scene + " -o " + path("k3.png") + " --set render.supersample=3").code, 0);
    ASSERT_EQ(run("render " + scene + " -o " + path("big.png") + " --width 96 --height 72").code, 0);
    const shadelab::test::Png k3 = shadelab::test::loadPng(path("k3.png")), big = shadelab::test::loadPng(path("big.png"));
    for (const auto& [x, y] : {std::pair{16, 12}, std::pair{9, 12}, std::pair{0, 0}}) {
        const RunResult j = run("probe " + scene + " --pixel " + std::to_string(x) + "," + std::to_string(y) +
                                " --json --set render.supersample=3");
        ASSERT_EQ(j.code, 0) << j.out;
        const nlohmann::json p = nlohmann::json::parse(j.out);
        const nlohmann::json& ss = p.at("supersample");
        EXPECT_EQ(ss.at("k"), 3);
        EXPECT_EQ(ss.at("samples"), 9);
        EXPECT_EQ(ss.at("sample"), nlohmann::json::array({3 * x + 1, 3 * y + 1}));
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(p.at("rgb8")[c], k3.px(x, y)[c]) << x << "," << y;
            EXPECT_EQ(ss.at("sample_rgb8")[c], big.px(3 * x + 1, 3 * y + 1)[c]) << x << "," << y;
            int lo = 255, hi = 0;
            for (int j2 = 0; j2 < 3; ++j2)
                for (int i = 0; i < 3; ++i) {
                    lo = std::min<int>(lo, big.px(3 * x + i, 3 * y + j2)[c]);
                    hi = std::max<int>(hi, big.px(3 * x + i, 3 * y + j2)[c]);
                }
            EXPECT_EQ(ss.at("min")[c], lo);
            EXPECT_EQ(ss.at("max")[c], hi);
        }
    }
    const RunResult t = run("probe " + scene + " --pixel 9,12 --set render.supersample=3");
    ASSERT_EQ(t.code, 0) << t.out;
    EXPECT_THAT(t.out, HasSubstr("pixel (9, 12), its sample (28, 37) of 9:"));
    EXPECT_THAT(t.out, HasSubstr("supersampled: the pixel is the mean of 9 samples (3 × 3, render.supersample 3)"));
}


// `shadelab export`: what fixed-function GL lacks is refused as `--backend gl-fixed` refuses it
// (exit 2, nothing written) with the way out (--glsl) named; a figure without a scene, or a
// panel no GL program draws, by its name; a good scene's program is written whole.
TEST_F(Cli, ExportRefusesByNameAndWritesNothing) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends";
    const std::string scene = write("s.json", kGood);  // Phong shading and the Phong model: the scene format's defaults
    const std::string out = path("demo.c");
    RunResult r = run("export " + scene + " -o " + out);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("--backend gl-fixed: fixed-function GL has no Phong shading"));
    EXPECT_THAT(r.out, HasSubstr("`shadelab export --glsl` exports it"));
    EXPECT_FALSE(fs::exists(out));
    r = run("export --figure 10-1 -o " + out, "");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("figure 10-1 is a drawing"));
    r = run("export --figure 10-5 --panel 3 --glsl -o " + out);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("is path traced"));
    r = run("export --figure 10-5 --panel 9 --glsl -o " + out);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr("figure 10-5 has 3 panels"));
    r = run("export " + scene + " --figure 10-34 -o " + out);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(regularFiles(), 1);  // the scene alone

    r = run("export " + scene + " --glsl -o " + out);
    ASSERT_EQ(r.code, 0) << r.out;
    const std::string c = slurp(out);
    EXPECT_THAT(c, HasSubstr("Made by: shadelab export " + scene + " --glsl -o demo.c"));
    EXPECT_THAT(c, HasSubstr("cc demo.c $(pkg-config --cflags --libs glfw3 gl) -lm -o demo"));
    EXPECT_EQ(c.substr(c.size() - 3), "};\n");  // whole, to the last mesh's last line
    r = run("export " + scene + " --shading gouraud --reflection blinn-phong -o - --language ko");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("glShadeModel(GL_SMOOTH);  /* 구로 셰이딩"));
    EXPECT_THAT(r.out, HasSubstr("(b = c = 0: 광원과의 거리 D에 따라 약해지지 않음)"));
}

// docs/export.md and docs/ko/export.md show examples/export/spotlight.json's program as `export`
// writes it today (scripts/export-listings.py writes them again).
TEST_F(Cli, ExportDocsShowTheProgramAsWritten) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends";
    for (const auto& [page, language] : {std::pair{"docs/export.md", ""}, std::pair{"docs/ko/export.md", " --language ko"}}) {
        const std::string out = path("spotlight.c");
        const RunResult r = shadelab::test::runCommand(std::string("cd ") + SHADELAB_SOURCE_DIR + " && " + SHADELAB_BINARY +
                                                       " export examples/export/spotlight.json" + language + " -o " + out);
        ASSERT_EQ(r.code, 0) << r.out;
        const std::string c = slurp(out);
        const std::size_t end = c.find("\n#if HEADLESS\n", c.find("static void draw_scene"));
        ASSERT_NE(end, std::string::npos);
        const std::string doc = slurp(std::string(SHADELAB_SOURCE_DIR) + "/" + page);
        EXPECT_NE(doc.find("```c\n" + c.substr(0, end + 1) + "```"), std::string::npos)
            << page << " does not show the program export writes now: run scripts/export-listings.py";
    }
}
