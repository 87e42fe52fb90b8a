// shadelab-view [SCENE] — the chapter, live: docs/viewer.md.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <shadelab/backend.h>
#include <shadelab/i18n.h>

#include "cli_words.h"
#include <shadelab/data_dir.h>
#include <shadelab/i18n_format.h>
#include "viewer.h"

using namespace shadelab;

int main(int argc, char** argv) {
    // The language of --help and of every message: --language, read before any option is made (its
    // descriptions are in that language), else the environment as gettext reads it.
    i18n::setLanguage(cli::languageArgument(argc, argv).value_or(i18n::languageFromEnvironment()));
    view::Options o;
    o.language = i18n::languageCode(i18n::language());
    o.galleryDir = detail::findDataDir("scenes/gallery");  // empty: no figure presets
    o.scenesDir = detail::findDataDir("scenes");
    if (const std::string tours = detail::findDataDir("tours"); !tours.empty()) o.tourDefault = tours + "/chapter10.json";
    CLI::App app{tr("shadelab-view — the chapter's lighting and shading, live: change a coefficient and watch the surface\n"
                     "change, click a pixel and read the equation that coloured it."),
                 "shadelab-view"};
    // --help's own words, as shadelab's. The options' checks are shadelab's too; here their own
    // descriptions ("[10 - 48]") are left out of --help, whose type names say it ("gl|cpu|gl-fixed").
    app.formatter(std::make_shared<cli::HelpFormatter>());
    app.set_help_flag("-h,--help", tr("Print this help message and exit"));
    app.add_option("scene", o.scene, tr("Scene file to open (JSON; see docs/scene-format.md), or a model file (glTF, OBJ, PLY, STL;\n"
                                        "docs/models.md) as a scene; without one, a default scene"))
        ->type_name(tr("FILE"));
    std::string size = "1280x720";
    app.add_option("--size", size, tr("The area of the 3D view, WxH (the window adds the panel on the left; the view keeps the scene's aspect)"))
        ->type_name("WxH");
    app.add_option("--script", o.script,
                   tr("Run commands from FILE, one a line, then exit (2 naming the line of a bad one): set KEY=VALUE,\n"
                      "backend NAME, split MODE..., figure N, open FILE, language ko|en, click X Y, wait N, viewport PNG,\n"
                      "screenshot PNG, save-scene PATH, probe-json PATH, status PATH, wait-for FILE, samples N,\n"
                      "background on|off, drag on|off, shown, settle, labels PATH, panel help|plots|no-plots, tour N|ID, next, back,\n"
                      "show-me task|question, tour-state PATH, quit (docs/viewer.md)"))
        ->type_name(tr("FILE"));
    app.add_option("--bench", o.bench, tr("Time SCENE (or with --figure, that figure): frames/s with each backend (gl, cpu,\n"
                                          "gl-fixed), the scene drawn again every frame, and the path tracer's passes/s, then exit"))
        ->expected(0, 1)
        ->type_name(tr("SCENE"));
    app.add_option("--tour", o.tour, tr("Walk through the chapter step by step (a text, a scene, a task and a question each; docs/tour.md);\n"
                                        "FILE: a tour of your own (without it, the chapter's: tours/chapter10.json). It resumes where it was left"))
        ->expected(0, 1)
        ->type_name(tr("[FILE]"));
    app.add_option("--tour-step", o.tourStep, tr("With --tour: start at step N (1 is the first), not where it was left"))
        ->check(cli::rangeCheck(1, 1000).description(""))
        ->type_name("N");
    app.add_option("--figure", o.figure, tr("Start with a gallery figure's scene and panels side by side (e.g. 10-50)"))->type_name(trc("figure number", "NUMBER"));
    app.add_option("--edit", o.benchEdit, tr("With --bench: each timed frame first changes the first object's Kd (material), moves the first\n"
                                             "light (light) or orbits the camera a degree (camera), as a slider or a drag does"))
        ->check(cli::memberCheck({"material", "light", "camera"}).description(""))
        ->type_name("material|light|camera");
    app.add_option("--frames", o.benchFrames, tr("Frames per backend for --bench (120)"))->check(cli::rangeCheck(1, 100000).description(""))->type_name("N");
    app.add_option("--backend", o.backend, tr("The renderer to start with (without it: gl, or cpu where OpenGL is drawn in software, as\nMesa's llvmpipe draws it: the faster there)"))->check(cli::memberCheck(backendNames(true)).description(""))->type_name(fmt::format("{}", fmt::join(backendNames(true), "|")));
    app.add_option("--language", o.language, tr("The language of the labels and messages (without it, the environment's: LANG=ko_KR.UTF-8)"))
        ->check(cli::memberCheck({"en", "ko"}).description(""))
        ->type_name("en|ko");
    app.add_option("--font-size", o.fontSize, tr("The panels' text size in pixels (17; 22 or more reads on a projector)"))
        ->check(cli::rangeCheck(10, 48).description(""))
        ->type_name(tr("PIXELS"));
    app.footer(tr("Mouse: left drag orbits, right drag pans, the wheel zooms, a click probes the pixel, a light marker drags the light.\n"
                  "F1 lists the keys. Examples:\n"
                  "  shadelab-view scenes/shading.json\n"
                  "  shadelab-view scenes/shading.json --script demo.txt --size 960x540\n"
                  "  shadelab-view --figure 10-50\n"
                  "  shadelab-view --tour --language ko\n"
                  "  shadelab-view --bench scenes/teapot.json"));
    cli::translateGroups(app);
    try {
        app.parse(argc, argv);
        if (app.count("--bench") > 0 && o.bench.empty()) o.bench = o.scene.empty() ? "-" : o.scene;  // "-": the figure or the default scene
        if (app.count("--tour") > 0 && o.tour.empty()) {
            if (o.tourDefault.empty()) throw CLI::ValidationError("--tour", tr("the chapter's tour is not installed here (share/shadelab/tours): pass --tour FILE"));
            o.tour = o.tourDefault;
        }
        if (app.count("--tour-step") > 0 && app.count("--tour") == 0) throw CLI::ValidationError("--tour-step", tr("needs --tour"));
        if (!view::parseSize(size, o.width, o.height))
            throw CLI::ValidationError("--size", trf("expected WxH with each side in [64, 8192], got '{}'", size));
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        return 0;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", cli::parseErrorInWords(e).c_str());
        return 2;
    }
    try {
        return view::run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", trf("internal error: {}", e.what()).c_str());
        return 1;
    }
}
