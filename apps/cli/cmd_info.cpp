#include <thread>

#include <fmt/format.h>

#include <shadelab/model.h>
#include <shadelab/backend.h>
#include <shadelab/material.h>
#include <shadelab/obj.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>
#include <shadelab/scene.h>

#include "commands.h"

namespace shadelab::cli {


Command addInfo(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "Version, backends, threads, SIMD target, limits");
    return {cmd, [] {
                fmt::print("shadelab {}\n", SHADELAB_VERSION);
                fmt::print("backends:     cpu (default){}\n", glBackendsBuilt() ? ", gl (OpenGL 3.3 core, GLSL), gl-fixed (fixed-function GL)" : "");
                const GlInfo gl = probeGl();
                if (gl.available) {
                    fmt::print("GL vendor:    {}\n", gl.vendor);
                    fmt::print("GL renderer:  {}\n", gl.renderer);
                    fmt::print("GL version:   {}\n", gl.version);
                } else {
                    fmt::print("GL:           none — {}\n", gl.error);
                }
                fmt::print("threads:      {} hardware thread(s)\n", resolveThreads(0));
                // The CPU renderer's kernels: chosen when it starts, for this CPU (--simd).
                std::string targets;
                for (const std::string& t : simdTargets()) targets += (targets.empty() ? "" : ", ") + t;
                fmt::print("SIMD target:  {} (runs by default; this CPU can run {}; --simd off: the scalar reference)\n",
                           resolveSimd("auto"), targets);
                fmt::print("shading:      {}\n", nameList<ShadingMode>());
                fmt::print("reflection:   {} (microfacet D: {}; G: {})\n", nameList<ReflectionModel>(),
                           nameList<Distribution>(" | "), nameList<Geometry>(" | "));
                fmt::print("lights:       {}\n", nameList<LightKind>());
                fmt::print("shapes:       sphere, icosphere, cube, plane, cylinder, cone, torus, teapot, mesh (a model file)\n");
                fmt::print("models:       {} (also in place of a scene file)\n", modelExtensions());
                std::string names;
                for (const auto& p : materialPresets()) names += (names.empty() ? "" : " ") + std::string(p.name);
                fmt::print("materials:    {}\n", names);
                fmt::print("image limit:  {} px per side, {} pixels; {} GiB of frame memory for one CPU render\n", kMaxImageSide,
                           kMaxImagePixels, kMaxRenderBytes >> 30);
                fmt::print("textures:     PNG (libpng), JPEG (libjpeg); {} texels per side, {} texels\n", kMaxTextureSide, kMaxTextureTexels);
                fmt::print("scene limits: numbers within ±{:g}; a scene file {} MiB, a model file {} GiB; {} triangles a model and a scene; {} point lights "
                           "(area lights counted as their samples, at most 64 × 64 each); objects and arrays nested 64 deep; "
                           "64 materials in a chain of \"base\"\n",
                           kMaxSceneMagnitude, kMaxSceneFileBytes >> 20, kMaxMeshFileBytes >> 30, kMaxSceneTriangles, kMaxPointLights);
                return 0;
            }};
}

}  // namespace shadelab::cli
