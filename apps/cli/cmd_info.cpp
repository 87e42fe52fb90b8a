#include <thread>

#include <fmt/format.h>

#include <shadelab/model.h>
#include <shadelab/backend.h>
#include <shadelab/material.h>
#include <shadelab/obj.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>
#include <shadelab/scene.h>
#include <shadelab/shapes.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

namespace {

// The names of E as the command line spells them, and in Korean each with its word:
// "flat (플랫 셰이딩), gouraud (구로 셰이딩), phong (퐁 셰이딩)".
template <class E>
std::string namesShown(std::string_view sep = ", ") {
    std::string out;
    for (const auto& [v, n] : names<E>()) {
        if (!out.empty()) out += sep;
        out += n;
        if (i18n::language() == Language::English) continue;
        // "cook-torrance (쿡/토렌스, 메탈 셰이딩)": a gloss in the word's own parentheses joins the one parenthesis.
        std::string word = displayName(v);
        if (const auto open = word.find(" ("); open != std::string::npos && word.back() == ')')
            word = word.substr(0, open) + ", " + word.substr(open + 2, word.size() - open - 3);
        out += " (" + word + ")";
    }
    return out;
}

// Each built-in shape with its keys, their defaults and a count's range, as the scene reader
// takes them: "sphere (radius 1, segments 64 [3–4096], …); …; mesh (a model file)".
std::string shapesShown() {
    std::string out;
    for (const ShapeSpec& s : shapeTable()) {
        std::string keys;
        for (const ShapeParam& p : s.params)
            keys += (keys.empty() ? "" : ", ") +
                    (p.integer ? fmt::format("{} {:g} [{:g}–{:g}]", p.key, p.def, p.min, p.max) : fmt::format("{} {:g}", p.key, p.def));
        const std::string word = shapeDisplayName(s.name);
        out += fmt::format("{}{}{} ({}); ", s.name, word == s.name ? "" : " ", word == s.name ? "" : word, keys);
    }
    return out + tr("mesh (a model file)");
}

// The backend table as this build has it: "cpu (the reference; default), gl (GLSL), …".
std::string backendsShown() {
    std::string out;
    for (const BackendSpec& b : backendTable()) {
        if (b.needsGl && !glBackendsBuilt()) continue;
        out += fmt::format("{}{} ({}{})", out.empty() ? "" : ", ", b.name, tr(b.label), out.empty() ? tr("; default") : "");
    }
    return out;
}

// "label:" padded to the column the values start in (14, by display width).
void line(const char* label, const std::string& value) { fmt::print("{}{}\n", padRight(std::string(label) + ":", 14), value); }

}  // namespace

Command addInfo(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", tr("Version, backends, threads, SIMD target, limits"));
    return {cmd, [] {
                fmt::print("shadelab {}\n", SHADELAB_VERSION);
                line(trc("info", "backends"), backendsShown());
                const GlInfo gl = probeGl();
                if (gl.available) {
                    line(trc("info", "GL vendor"), gl.vendor);
                    line(trc("info", "GL renderer"), gl.renderer);
                    line(trc("info", "GL version"), gl.version);
                } else {
                    line(trc("info", "GL"), trf("none — {}", gl.error));
                }
                line(trc("info", "threads"), trf("{} hardware thread(s)", resolveThreads(0)));
                // The CPU renderer's kernels: chosen when it starts, for this CPU (--simd).
                std::string targets;
                for (const std::string& t : simdTargets()) targets += (targets.empty() ? "" : ", ") + t;
                line(trc("info", "SIMD target"), trf("{} (runs by default; this CPU can run {}; --simd off: the scalar reference)",
                                            resolveSimd("auto"), targets));
                line(trc("info", "shading"), namesShown<ShadingMode>());
                line(trc("info", "reflection"), trf("{} (microfacet D: {}; G: {})", namesShown<ReflectionModel>(), namesShown<Distribution>(" | "),
                                           namesShown<Geometry>(" | ")));
                line(trc("info", "lights"), namesShown<LightKind>());
                line(trc("info", "shapes"), shapesShown());
                line(trc("info", "models"), trf("{} (also in place of a scene file)", modelExtensions()));
                std::string names;
                for (const auto& p : materialPresets()) names += (names.empty() ? "" : " ") + std::string(p.name);
                line(trc("info", "materials"), names);
                line(trc("info", "image limit"), trf("{} px per side, {} pixels; {} GiB of frame memory for one CPU render", kMaxImageSide,
                                            kMaxImagePixels, kMaxRenderBytes >> 30));
                line(trc("info", "textures"), trf("PNG (libpng), JPEG (libjpeg); {} texels per side, {} texels", kMaxTextureSide, kMaxTextureTexels));
                line(trc("info", "scene limits"),
                     trf("numbers within ±{:g}; a scene file {} MiB, a model file {} GiB; {} triangles a model and a scene; {} point lights "
                         "(area lights counted as their samples, at most 64 × 64 each); objects and arrays nested 64 deep; "
                         "64 materials in a chain of \"base\"",
                         kMaxSceneMagnitude, kMaxSceneFileBytes >> 20, kMaxMeshFileBytes >> 30, kMaxSceneTriangles, kMaxPointLights));
                return 0;
            }};
}

}  // namespace shadelab::cli
