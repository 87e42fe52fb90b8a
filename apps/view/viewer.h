// shadelab-view: the chapter, live. A GLFW window with Dear ImGui panels over the renderers
// (gl in the window's own context, cpu as a texture, gl-fixed in a compatibility context),
// split views, the probe under the mouse, and a scripted mode for tests and demos.
#pragma once

#include <cstdio>
#include <string>

namespace shadelab::view {

struct Options {
    std::string scene;         ///< empty: the default scene
    int width = 1280, height = 720;  ///< the 3D view's size in pixels (the window adds the panel)
    std::string script;        ///< run these commands, then exit
    std::string bench;         ///< a scene to time: frames/s per backend ("-": the figure's, or the default)
    std::string figure;        ///< a gallery figure to start with (its scene and panels)
    int benchFrames = 120;
    std::string benchEdit;     ///< --edit: each timed frame changes a material coefficient, moves the first light or orbits the camera (empty: none)
    std::string backend;       ///< empty: gl, or cpu where the window's OpenGL is drawn in software (llvmpipe: cpu is faster there)
    std::string language;      ///< "en" or "ko"; empty: the environment's (i18n::languageFromEnvironment)
    int fontSize = 17;         ///< pixels; larger for a projector
    std::string galleryDir;    ///< scenes/gallery (figure presets)
    std::string scenesDir;     ///< scenes (the demo scenes)
    std::string drawingsDir;   ///< the browser build: the gallery's images of the drawn figures
    std::string tour;          ///< a tour to start (docs/tour.md); empty: none
    std::string tourDefault;   ///< the chapter's tour (tours/chapter10.json), which the Tour button opens
    int tourStep = 0;          ///< --tour-step N: start at step N (1-based); 0: where it was left
};

/// The view's size from "WxH" (or "WXH"), each side in [64, 8192]; false when it is not that.
inline bool parseSize(const std::string& text, int& width, int& height) {
    int w = 0, h = 0;
    char x = 0;
    if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 64 || h < 64 || w > 8192 || h > 8192)
        return false;
    width = w;
    height = h;
    return true;
}

/// Runs the viewer; the exit code (0, 1 no display or no GL, 2 bad input or a bad script line).
int run(const Options& options);

}  // namespace shadelab::view
