// shadelab/export.h — `shadelab export`: the OpenGL program behind a scene, as C source that
// builds and runs by itself (docs/export.md).
//
// The fixed-function program is the chapter's "lighting in GL" as a GL 1.x program writes it:
// glLight* per light, glLightModel*, glMaterial* and glShadeModel per object, the meshes as arrays
// with their normals, the camera as its two matrices. The GLSL program is the gl backend's own
// shaders, specialized for the scene, with a small GL 3.3 core host. Either opens a window with
// GLFW, or, built with -DHEADLESS=1 (or exported with `headless`), renders through EGL and writes
// a PNG: the bytes `shadelab render --backend gl-fixed` (or `gl`) makes, on the same GL.
#pragma once

#include <string>

#include <shadelab/scene.h>

namespace shadelab {

enum class ExportKind {
    Fixed,  ///< legacy fixed-function GL (--gl-fixed): what `--backend gl-fixed` draws
    Glsl,   ///< OpenGL 3.3 core with the project's shaders (--glsl): what `--backend gl` draws
};

struct ExportOptions {
    ExportKind kind = ExportKind::Fixed;
    /// The program's default: without a window (EGL, a PNG) rather than in a GLFW window. Either
    /// way the other is a compile-time switch away (-DHEADLESS=0 or 1).
    bool headless = false;
    /// The command that made it, written at the top ("shadelab export scenes/shading.json -o demo.c").
    std::string command;
    /// The name the program's source is saved as ("demo.c"), for its build line, and the PNG it
    /// writes without a window (its stem + ".png").
    std::string fileName = "demo.c";
    /// Where the scene came from ("scenes/shading.json"; a figure's panel), for the first line.
    std::string source;
    /// false: the program without its meshes' numbers, a comment in their place (what the viewer's
    /// window shows, made again as the scene changes; its Copy and Save make the whole program).
    bool meshes = true;
};

/// Why the scene cannot be exported as `kind`, said as `--backend gl-fixed` says it (and that
/// `--glsl` exports it, where it does); empty when it can.
std::string exportProblem(const Scene& scene, ExportKind kind);

/// The program's C source, its comments in the calling thread's language. Throws InputError
/// with exportProblem's words for a scene it cannot express, IoError in a build without the GL
/// backends' shaders.
std::string exportProgram(const Scene& scene, const ExportOptions& options);

}  // namespace shadelab
