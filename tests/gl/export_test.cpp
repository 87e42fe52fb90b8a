// `shadelab export`: each exported program is compiled by the system's C compiler as strictly as
// it promises (C99, -Wall -Wextra -Werror -pedantic), run without a window on this machine's GL,
// and its PNG compared with the backend it stands for, rendered here: ≤ 1/255 a channel (the
// programs hand GL the backend's own numbers, so on the same GL they are expected to be equal).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/export.h>
#include <shadelab/gallery.h>
#include <shadelab/scene_json.h>

#include "gl_test_env.h"
#include "test_util.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;

fs::path workDir() {
    static const fs::path d = [] {
        fs::path p = fs::temp_directory_path() / fmt::format("shadelab-export-{}", ::getpid());
        fs::create_directories(p);
        return p;
    }();
    return d;
}

Scene sceneFrom(const std::string& json) { return parseScene(json, "test.json", SHADELAB_SOURCE_DIR "/scenes"); }

struct Outcome {
    bool ok = false;
    std::string log;  // the compiler's or the program's words, when not ok
    int maxDiff = 255;
    int differing = 0;
};

// Exports `scene`, builds it headless, runs it, and compares its PNG with the backend's image.
Outcome exportAndCompare(const Scene& scene, ExportKind kind, const std::string& name) {
    Outcome r;
    const fs::path dir = workDir();
    const fs::path c = dir / (name + ".c"), exe = dir / name, png = dir / (name + ".png");
    ExportOptions o;
    o.kind = kind;
    o.headless = true;
    o.fileName = name + ".c";
    o.command = "shadelab export " + name;
    std::ofstream(c) << exportProgram(scene, o);
    const test::RunResult cc = test::runCommand(fmt::format("cc -Wall -Wextra -Werror -std=c99 -pedantic {} $(pkg-config --cflags --libs egl gl) -lm -o {}",
                                                            c.string(), exe.string()));
    if (cc.code != 0) {
        r.log = "cc: " + cc.out;
        return r;
    }
    const test::RunResult run = test::runCommand(fmt::format("{} {}", exe.string(), png.string()));
    if (run.code != 0) {
        r.log = "the program: " + run.out;
        return r;
    }
    const std::unique_ptr<Renderer> renderer = makeRenderer(kind == ExportKind::Fixed ? "gl-fixed" : "gl", {});
    const Image ref = renderer->render(scene);
    const test::Png got = test::loadPng(png);
    if (got.w != ref.width || got.h != ref.height) {
        r.log = fmt::format("{}×{} where the backend drew {}×{}", got.w, got.h, ref.width, ref.height);
        return r;
    }
    r.maxDiff = 0;
    for (std::size_t i = 0; i < got.rgb.size(); i += 3) {
        int d = 0;
        for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(got.rgb[i + k]) - int(ref.rgb[i + k])));
        r.maxDiff = std::max(r.maxDiff, d);
        r.differing += d > 0;
    }
    r.ok = true;
    fs::remove(exe);
    return r;
}

bool glOrSkip() {
    try {
        makeRenderer("gl", {})->render(sceneFrom(R"({"image": {"width": 4, "height": 4}})"));
        return true;
    } catch (const IoError&) {
        return false;
    }
}

#define GL_OR_SKIP()                                                                          \
    if (!glOrSkip()) {                                                                        \
        if (test::requireGl()) FAIL() << "SHADELAB_REQUIRE_GL is set, and there is no GL";    \
        GTEST_SKIP() << "no GL context";                                                      \
    }

// The scenes each program kind is tried on: every light type, attenuation, a spot's cone and
// none, each shading mode, two-sided and the infinite viewer, a mirroring transform, an area
// light's points; for GLSL the models and modes fixed-function GL lacks.
const char* const kBase = R"("image": {"width": 160, "height": 120, "background": [0.05, 0.1, 0.15]},
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0, 0], "fov_y": 40},
  "ambient": [0.1, 0.1, 0.1],)";

struct Case {
    const char* name;
    const char* json;  // after kBase
};

const Case kFixedCases[] = {
    {"point-gouraud", R"("render": {"shading": "gouraud", "reflection": "blinn-phong"},
      "lights": [{"type": "point", "position": [2, 3, 4], "attenuation": [1, 0.1, 0.02]}],
      "objects": [{"shape": "sphere", "material": "ruby"}, {"shape": "plane", "size": 6, "subdivisions": 8, "material": "white_plastic",
                   "transform": {"translate": [0, -1, 0]}}]})"},
    {"directional-flat", R"("render": {"shading": "flat", "flat_source": "provoking", "reflection": "blinn-phong"},
      "lights": [{"type": "directional", "direction": [-1, -2, -1], "ia": [0.1, 0.1, 0.1]}],
      "objects": [{"shape": "sphere", "segments": 12, "rings": 6, "material": "gold"}]})"},
    {"spot-cone", R"("render": {"shading": "gouraud", "reflection": "blinn-phong"},
      "lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 25, "exponent": 10},
                 {"type": "spot", "position": [3, 2, 2], "direction": [-1, -1, -1], "cutoff": 180, "id": [0.3, 0.3, 0.6]}],
      "objects": [{"shape": "plane", "size": 6, "subdivisions": 30, "material": "white_plastic", "transform": {"translate": [0, -1, 0]}}]})"},
    {"two-sided-infinite-viewer", R"("render": {"shading": "gouraud", "reflection": "lambert", "two_sided": true, "cull_backfaces": false, "viewer": "infinite"},
      "lights": [{"type": "point", "position": [0, 1, -3]}],
      "objects": [{"shape": "plane", "size": 3, "subdivisions": 4, "material": "jade", "transform": {"rotate": [70, 20, 0]}}]})"},
    {"mirrored-area-points", R"("render": {"shading": "gouraud", "reflection": "blinn-phong"},
      "lights": [{"type": "area", "position": [0, 3, 1], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "samples": [2, 2]}],
      "objects": [{"shape": "torus", "material": "copper", "transform": {"scale": [-1, 1, 1], "rotate": [50, 0, 0]}}]})"},
};

const Case kGlslCases[] = {
    {"phong-cook-torrance", R"("render": {"shading": "phong", "reflection": "cook-torrance", "encoding": "srgb"},
      "lights": [{"type": "point", "position": [2, 3, 4]}, {"type": "directional", "direction": [1, -1, -1], "id": [0.2, 0.2, 0.3]}],
      "objects": [{"shape": "sphere", "material": "gold"}]})"},
    {"oren-nayar-supersampled", R"("render": {"shading": "phong", "reflection": "oren-nayar", "supersample": 3, "encoding": "srgb"},
      "lights": [{"type": "spot", "position": [0, 3, 3], "direction": [0, -1, -1], "cutoff": 30, "exponent": 4}],
      "objects": [{"shape": "sphere", "material": {"kd": [0.8, 0.5, 0.3], "roughness": 0.5}}]})"},
    {"centroid-flat-phong-model", R"("render": {"shading": "flat", "reflection": "phong"},
      "lights": [{"type": "point", "position": [2, 3, 4]}],
      "objects": [{"shape": "sphere", "segments": 10, "rings": 5, "material": "ruby"}]})"},
    {"area-light-shadows", R"("render": {"shading": "phong", "reflection": "phong", "shadows": true},
      "lights": [{"type": "area", "position": [0, 3, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "samples": [3, 3]}],
      "objects": [{"shape": "sphere", "material": "ruby"}, {"shape": "plane", "size": 6, "material": "white_plastic", "transform": {"translate": [0, -1, 0]}}]})"},
};

// Each case exported as `kind`, built, run and compared; the differences printed for the note.
void expectCasesDrawn(std::span<const Case> cases, ExportKind kind) {
    const std::string prefix = kind == ExportKind::Fixed ? "fixed-" : "glsl-";
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const Scene scene = sceneFrom(std::string("{") + kBase + c.json);
        const Outcome r = exportAndCompare(scene, kind, prefix + c.name);
        ASSERT_TRUE(r.ok) << r.log;
        EXPECT_LE(r.maxDiff, 1) << r.differing << " pixels differ";
        std::printf("export --%-8s %-28s max difference %d/255, %d pixels differ\n", kind == ExportKind::Fixed ? "gl-fixed" : "glsl",
                    c.name, r.maxDiff, r.differing);
    }
}

TEST(Export, FixedFunctionProgramsDrawWhatGlFixedDraws) {
    GL_OR_SKIP();
    expectCasesDrawn(kFixedCases, ExportKind::Fixed);
}

TEST(Export, GlslProgramsDrawWhatGlDraws) {
    GL_OR_SKIP();
    expectCasesDrawn(kFixedCases, ExportKind::Glsl);  // the same scenes through the shaders
    expectCasesDrawn(kGlslCases, ExportKind::Glsl);
}

// Every panel of every figure of the chapter's gallery that has a scene: exported (fixed-function
// where GL 1.x can draw it, else GLSL), built, run and compared; the path-traced and normals
// panels, which no GL program draws, are the only ones left out.
TEST(Export, EveryGalleryFigureWithAScene) {
    GL_OR_SKIP();
    const std::string dir = SHADELAB_SOURCE_DIR "/scenes/gallery";
    const std::vector<std::string> numbers = {"10-2",  "10-5",  "10-6",  "10-7",  "10-8",  "10-9",  "10-10", "10-11", "10-12", "10-13",
                                              "10-14", "10-17", "10-18", "10-19", "10-20", "10-21", "10-23", "10-24", "10-28", "10-29",
                                              "10-30", "10-31", "10-32", "10-33", "10-34", "10-35", "10-37", "10-39", "10-44", "10-45",
                                              "10-46", "10-50", "10-51", "10-microfacet", "10-roughness"};
    int panels = 0, fixed = 0, worst = 0;
    for (const std::string& n : numbers) {
        const std::vector<FigurePanel> ps = figurePanels(dir, n);
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps[i].pathtraced || ps[i].normals) continue;
            SCOPED_TRACE(fmt::format("figure {}, panel {}", n, i + 1));
            const bool gl1 = exportProblem(ps[i].scene, ExportKind::Fixed).empty();
            const Outcome r = exportAndCompare(ps[i].scene, gl1 ? ExportKind::Fixed : ExportKind::Glsl, fmt::format("fig{}-{}", n, i + 1));
            ASSERT_TRUE(r.ok) << r.log;
            EXPECT_LE(r.maxDiff, 1) << r.differing << " pixels differ";
            ++panels;
            fixed += gl1;
            worst = std::max(worst, r.maxDiff);
        }
    }
    std::printf("gallery: %d panels exported, built and run (%d fixed-function, %d GLSL): max difference %d/255\n", panels, fixed,
                panels - fixed, worst);
    EXPECT_GE(panels, 80);
}

TEST(Export, DiagramsAndPathTracedPanelsAreRefusedByName) {
    const std::string dir = SHADELAB_SOURCE_DIR "/scenes/gallery";
    try {
        figurePanels(dir, "10-1");
        FAIL() << "figure 10-1 is a drawing";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("figure 10-1 is a drawing"), std::string::npos) << e.what();
    }
    const std::vector<FigurePanel> ps = figurePanels(dir, "10-5");
    ASSERT_EQ(ps.size(), 3u);
    EXPECT_TRUE(ps[2].pathtraced);
}

TEST(Export, WhatFixedFunctionGlLacksIsSaidAsGlFixedSaysIt) {
    // Phong shading: gl-fixed's words, and that --glsl exports it.
    const Scene phong = sceneFrom(std::string("{") + kBase + R"("render": {"shading": "phong", "reflection": "blinn-phong"},
      "lights": [{"type": "point", "position": [2, 3, 4]}], "objects": [{"shape": "sphere"}]})");
    std::string gl;
    try {
        checkFixedFunction(phong);
    } catch (const InputError& e) {
        gl = e.what();
    }
    ASSERT_FALSE(gl.empty());
    const std::string said = exportProblem(phong, ExportKind::Fixed);
    EXPECT_EQ(said.rfind(gl, 0), 0u) << said;  // the same message first
    EXPECT_NE(said.find("--glsl"), std::string::npos) << said;
    EXPECT_TRUE(exportProblem(phong, ExportKind::Glsl).empty());
    EXPECT_THROW(exportProgram(phong, {}), InputError);

    // Nine lights: more than GL_MAX_LIGHTS.
    std::string lights;
    for (int i = 0; i < 9; ++i) lights += fmt::format("{}{{\"type\": \"point\", \"position\": [{}, 2, 2]}}", i ? ", " : "", i - 4);
    const Scene nine = sceneFrom(std::string("{") + kBase + R"("render": {"shading": "gouraud", "reflection": "blinn-phong"}, "lights": [)" +
                                 lights + R"(], "objects": [{"shape": "sphere"}]})");
    EXPECT_NE(exportProblem(nine, ExportKind::Fixed).find("more than 8 lights"), std::string::npos);
    EXPECT_NE(exportProblem(nine, ExportKind::Fixed).find("--glsl"), std::string::npos);

    // A texture: neither program carries texels; the message says so and names the object.
    const Scene textured = loadSceneFile(SHADELAB_SOURCE_DIR "/scenes/textured.json");
    const std::string t = exportProblem(textured, ExportKind::Glsl);
    EXPECT_NE(t.find("texture (objects."), std::string::npos) << t;
}

TEST(Export, TheProgramSaysHowToBuildItAndWhatMadeIt) {
    const Scene scene = sceneFrom(std::string("{") + kBase + R"("render": {"shading": "gouraud", "reflection": "blinn-phong"},
      "lights": [{"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoff": 30, "exponent": 2, "attenuation": [1, 0.5, 0.25]}],
      "objects": [{"shape": "sphere", "material": "ruby"}]})");
    ExportOptions o;
    o.fileName = "demo.c";
    o.command = "shadelab export scene.json -o demo.c";
    const std::string c = exportProgram(scene, o);
    EXPECT_NE(c.find("cc demo.c $(pkg-config --cflags --libs glfw3 gl) -lm"), std::string::npos);
    EXPECT_NE(c.find("Made by: shadelab export scene.json -o demo.c"), std::string::npos);
    EXPECT_EQ(c.find("shadelab/"), std::string::npos) << "no shadelab header";
    // The chapter's calls, with its numbers: a = 1, b = 0.5, c = 0.25; cutoff 30°, exponent 2.
    for (const char* call : {"glLightfv(GL_LIGHT0, GL_AMBIENT", "glLightfv(GL_LIGHT0, GL_DIFFUSE", "glLightfv(GL_LIGHT0, GL_SPECULAR",
                             "glLightfv(GL_LIGHT0, GL_POSITION", "glLightf(GL_LIGHT0, GL_CONSTANT_ATTENUATION, 1.0f)",
                             "glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, 0.5f)", "glLightf(GL_LIGHT0, GL_QUADRATIC_ATTENUATION, 0.25f)",
                             "glLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 30.0f)", "glLightf(GL_LIGHT0, GL_SPOT_EXPONENT, 2.0f)",
                             "glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR", "GL_SHININESS", "glShadeModel(GL_SMOOTH)",
                             "glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE)", "glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE)",
                             "GL_LIGHT_MODEL_AMBIENT", "eq. 10.6", "eq. 10.7"})
        EXPECT_NE(c.find(call), std::string::npos) << call;
}

}  // namespace
}  // namespace shadelab
