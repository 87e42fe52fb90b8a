// shadelab-view [SCENE] — the chapter, live: docs/viewer.md.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "util/data_dir.h"
#include "viewer.h"

int main(int argc, char** argv) {
    shadelab::view::Options o;
    o.galleryDir = shadelab::detail::findDataDir("scenes/gallery");  // empty: no figure presets
    o.scenesDir = shadelab::detail::findDataDir("scenes");
    CLI::App app{"shadelab-view — the chapter's lighting and shading, live: change a coefficient and watch the surface\n"
                 "change, click a pixel and read the equation that coloured it.",
                 "shadelab-view"};
    app.add_option("scene", o.scene, "Scene file to open (JSON; see docs/scene-format.md), or a model file (glTF, OBJ, PLY, STL;\n"
                                     "docs/models.md) as a scene; without one, a default scene");
    std::string size = "1280x720";
    app.add_option("--size", size, "The area of the 3D view, WxH (the window adds the panel on the left; the view keeps the scene's aspect)");
    app.add_option("--script", o.script,
                   "Run commands from FILE, one a line, then exit (2 naming the line of a bad one): set KEY=VALUE,\n"
                   "backend NAME, split MODE..., figure N, open FILE, language ko|en, click X Y, wait N, viewport PNG,\n"
                   "screenshot PNG, save-scene PATH, probe-json PATH, status PATH, wait-for FILE, panel help|plots|no-plots,\n"
                   "quit (docs/viewer.md)");
    app.add_option("--bench", o.bench, "Time SCENE (or with --figure, that figure): frames/s with each backend (gl, cpu,\n"
                                       "gl-fixed), the scene drawn again every frame, then exit")
        ->expected(0, 1);
    bool benchFlag = false;
    app.add_option("--figure", o.figure, "Start with a gallery figure's scene and panels side by side (e.g. 10-50)");
    app.add_option("--frames", o.benchFrames, "Frames per backend for --bench")->check(CLI::Range(1, 100000));
    app.add_option("--backend", o.backend, "The renderer to start with")->check(CLI::IsMember({"gl", "cpu", "gl-fixed"}));
    app.add_option("--language", o.language, "en or ko")->check(CLI::IsMember({"en", "ko"}));
    app.add_option("--font-size", o.fontSize, "The panels' text size in pixels (17; 22 or more reads on a projector)")
        ->check(CLI::Range(10, 48));
    app.footer(
        "Mouse: left drag orbits, right drag pans, the wheel zooms, a click probes the pixel, a light marker drags the light.\n"
        "F1 lists the keys. Examples:\n"
        "  shadelab-view scenes/shading.json\n"
        "  shadelab-view scenes/shading.json --script demo.txt --size 960x540\n"
        "  shadelab-view --figure 10-50\n"
        "  shadelab-view --bench scenes/teapot.json");
    try {
        app.parse(argc, argv);
        benchFlag = app.count("--bench") > 0;
        if (benchFlag && o.bench.empty()) o.bench = o.scene.empty() ? "-" : o.scene;  // "-": the figure or the default scene
        if (!shadelab::view::parseSize(size, o.width, o.height))
            throw CLI::ValidationError("--size", "expected WxH with each side in [64, 8192], got '" + size + "'");
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        return 0;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        return 2;
    }
    try {
        return shadelab::view::run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-view: internal error: %s\n", e.what());
        return 1;
    }
}
