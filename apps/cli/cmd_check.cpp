#include <fmt/format.h>

#include <shadelab/error.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

Command addCheck(CLI::App& app) {
    auto* cmd = app.add_subcommand("check", tr("Read a scene and report plausible mistakes, without rendering"));
    cmd->footer(tr(
        "Reads the scene as render does (every error is located, exit 2), then runs the warnings\n"
        "pass alone: one located line on stderr for each plausible mistake, and exit 0. It warns of\n"
        "  a spot cutoff below 2° (degrees were meant: 0.5 is 0.5°, not 28.6°);\n"
        "  a light that reaches no object (its cone misses them, every surface faces away from it,\n"
        "  or it is attenuated below 1/255 everywhere), and an object no light reaches;\n"
        "  a Gouraud object whose vertices all lie outside a spot's cone while the cone falls on\n"
        "  its faces (the spot vanishes);\n"
        "  a material whose Ke + Ka·A + the lights' terms exceed 1 over most of the object;\n"
        "  shininess 0 with a non-zero Ks.\n"
        "render, probe and bench run the same pass (--no-warnings, --warnings-as-errors). See\n"
        "docs/warnings.md.\n"
        "Examples:\n"
        "  shadelab check scenes/shading.json\n"
        "  shadelab check my.json --set lights.0.cutoff=0.5 --warnings-as-errors"));
    auto opts = std::make_shared<SceneOptions>();
    addSceneOptions(*cmd, *opts, false);
    return {cmd, [opts] {
                SceneOptions quiet = *opts;
                quiet.noWarnings = true;  // printed once, below
                const Scene scene = loadScene(quiet);
                if (opts->noWarnings) {  // read and checked for errors only
                    fmt::print("{}\n", trf("{}: read without errors (--no-warnings: the warnings pass left out)", opts->scene));
                    return 0;
                }
                const std::size_t n = printWarnings(*opts, scene);
                if (n == 0) fmt::print("{}\n", trf("{}: no warnings", opts->scene));
                else fmt::print("{}\n", trnf("{}: {} warning", "{}: {} warnings", n, opts->scene, n));
                if (n && opts->warningsAsErrors)
                    throw InputError(trnf("{}: {} warning above, and --warnings-as-errors", "{}: {} warnings above, and --warnings-as-errors",
                                          n, opts->scene, n));
                return 0;
            }};
}

}  // namespace shadelab::cli
