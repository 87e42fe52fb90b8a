// `shadelab export`: the OpenGL program behind a scene or a figure's panel, as C source
// (shadelab/export.h, docs/export.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include <shadelab/detail/shell_quote.h>
#include <shadelab/error.h>
#include <shadelab/export.h>
#include <shadelab/png.h>
#include <shadelab/scene_check.h>
#include <shadelab/supersample.h>
#ifdef SHADELAB_WITH_GALLERY
#include <shadelab/data_dir.h>
#include <shadelab/gallery.h>
#endif

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

namespace {

struct ExportArgs {
    std::string out, figure, scenes;
    int panel = 1;
    bool fixed = false, glsl = false, headless = false;
};

// The figure's panel as the gallery renders it, with the command-line options applied over it.
Scene figureScene(const SceneOptions& o, const ExportArgs& a, std::string& source) {
#ifdef SHADELAB_WITH_GALLERY
    const std::string dir = !a.scenes.empty()                                       ? a.scenes
                            : std::filesystem::exists("scenes/gallery/figures.json") ? "scenes/gallery"
                                                                                     : detail::findDataDir("scenes/gallery");
    if (dir.empty()) throw InputError(tr("no scenes/gallery here or in the installed data (share/shadelab)"));
    std::vector<SceneOverride> overrides;
    for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
    std::vector<FigurePanel> panels = figurePanels(dir, a.figure, overrides);
    if (a.panel < 1 || a.panel > static_cast<int>(panels.size()))
        throw InputError(trnf("--panel {}: figure {} has {} panel", "--panel {}: figure {} has {} panels", panels.size(), a.panel,
                              a.figure, panels.size()));
    FigurePanel& p = panels[static_cast<std::size_t>(a.panel - 1)];
    if (p.pathtraced)
        throw InputError(trf("figure {}, panel {} (\"{}\") is path traced: no GL program draws light reflected between "
                             "surfaces (its local panels export)",
                             a.figure, a.panel, p.label));
    if (p.normals)
        throw InputError(trf("figure {}, panel {} (\"{}\") draws normals as colours: the CPU renderer's view, not a GL program",
                             a.figure, a.panel, p.label));
    source = trf("figure {}, panel {} (\"{}\"): {}", a.figure, a.panel, p.label, p.sceneFile);
    for (const std::string& s : p.sets) source += " --set " + detail::shellQuote(s);
    return std::move(p.scene);
#else
    (void)o;
    (void)source;
    throw InputError(trf("--figure {}: this build has no gallery (built without SHADELAB_BUILD_GALLERY)", a.figure));
#endif
}

}  // namespace

Command addExport(CLI::App& app) {
    auto* cmd = app.add_subcommand("export", tr("Write the OpenGL program that draws a scene, as C source that builds by itself"));
    cmd->footer(tr("The program is the chapter's \"lighting in GL\" for this scene: glLight* per light, glLightModel*,\n"
                   "glMaterial* and glShadeModel per object, the meshes as arrays with their normals, comments naming\n"
                   "each value's symbol (Ka, Kd, Ks, n, Ia, Id, Is, a, b, c). It opens a window with GLFW, or built\n"
                   "with -DHEADLESS=1 writes a PNG through EGL: the bytes `shadelab render --backend gl-fixed` (or\n"
                   "gl, for --glsl) makes on the same GL. The build command is printed at its top.\n"
                   "Examples:\n"
                   "  shadelab export scenes/fixed-function.json -o demo.c\n"
                   "  cc demo.c $(pkg-config --cflags --libs glfw3 gl) -lm -o demo && ./demo\n"
                   "  shadelab export scenes/shading.json --glsl -o phong.c   (Phong shading: GLSL only)\n"
                   "  shadelab export --figure 10-34 --panel 2 --headless -o fig.c --language ko\n"
                   "The file is written to a temporary name and renamed into place: a refused scene writes nothing."));
    auto opts = std::make_shared<SceneOptions>();
    auto a = std::make_shared<ExportArgs>();
    addSceneOptions(*cmd, *opts, false, false);
    cmd->add_option("-o", a->out, tr("Output C file (- for standard output)"))->required();
    auto* fixed = cmd->add_flag("--gl-fixed", a->fixed,
                                tr("Fixed-function GL (glLight, glMaterial): what --backend gl-fixed draws (the default)"));
    auto* glsl = cmd->add_flag("--glsl", a->glsl,
                               tr("OpenGL 3.3 core with shadelab's shaders, specialized for the scene: what --backend gl draws"));
    fixed->excludes(glsl);
    cmd->add_flag("--headless", a->headless, tr("The program's default: no window, a PNG through EGL (-DHEADLESS=0 gives the window)"));
    cmd->add_option("--figure", a->figure, tr("A figure of the chapter's gallery instead of a scene file (10-34)"));
    cmd->add_option("--scenes", a->scenes, tr("With --figure: the gallery's folder (default: scenes/gallery, the chapter's)"));
    cmd->add_option("--panel", a->panel, tr("With --figure: which panel, from 1 (default 1)"))->check(rangeCheck(1, 64));
    cmd->add_option("--supersample", opts->supersample, tr("K × K samples per pixel, box-filtered (overrides render.supersample)"))
        ->check(rangeCheck(1, kMaxSupersample));
    return {cmd, [opts, a] {
                if (a->figure.empty() == opts->scene.empty())
                    throw InputError(a->figure.empty() ? tr("export: give a scene file, or --figure NUMBER")
                                                       : tr("export: give a scene file or --figure, not both"));
                std::string source;
                Scene scene;
                if (a->figure.empty()) {
                    scene = loadScene(*opts);
                    source = opts->scene;
                } else {
                    scene = figureScene(*opts, *a, source);
                    applySceneOptions(*opts, scene);
                }
                ExportOptions eo;
                eo.kind = a->glsl ? ExportKind::Glsl : ExportKind::Fixed;
                eo.headless = a->headless;
                eo.fileName = a->out == "-" ? "demo.c" : std::filesystem::path(a->out).filename().string();
                eo.source = source;
                // The command as it would be typed again (the program's own name, not its path).
                std::string command = "shadelab export";
                if (a->figure.empty()) command += " " + detail::shellQuote(opts->scene);
                else command += " --figure " + detail::shellQuote(a->figure) + fmt::format(" --panel {}", a->panel);
                if (!a->scenes.empty()) command += " --scenes " + detail::shellQuote(a->scenes);
                if (a->glsl) command += " --glsl";
                if (a->headless) command += " --headless";
                for (const auto& s : opts->sets) command += " --set " + detail::shellQuote(s);
                if (opts->width) command += fmt::format(" --width {}", opts->width);
                if (opts->height) command += fmt::format(" --height {}", opts->height);
                if (opts->supersample) command += fmt::format(" --supersample {}", opts->supersample);
                if (!opts->shading.empty()) command += " --shading " + opts->shading;
                if (!opts->reflection.empty()) command += " --reflection " + opts->reflection;
                if (const auto l = explicitLanguage()) command += l == Language::Korean ? " --language ko" : " --language en";
                command += " -o " + detail::shellQuote(eo.fileName);
                eo.command = command;
                const std::string program = exportProgram(scene, eo);
                if (a->out == "-") {
                    std::fwrite(program.data(), 1, program.size(), stdout);
                    return 0;
                }
                writeFileAtomic(a->out, program);
                fmt::print("{}\n", trf("{}: {} lines, {} KB; build it with the line at its top", a->out,
                                       std::count(program.begin(), program.end(), '\n'), (program.size() + 512) / 1024));
                return 0;
            }};
}

}  // namespace shadelab::cli
