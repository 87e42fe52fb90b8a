// The subcommands of `shadelab`. Each registers itself and its options on the app.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include <shadelab/backend.h>
#include <shadelab/i18n.h>
#include <shadelab/names.h>
#include <shadelab/scene.h>

#include "cli_words.h"  // rangeCheck, memberCheck, padRight, the help's words

namespace shadelab::cli {

struct Command {
    CLI::App* app;            ///< the subcommand
    std::function<int()> run; ///< runs it once parsed; returns the exit status
};

/// Options shared by the commands that render a scene.
struct SceneOptions {
    std::string scene;
    int width = 0, height = 0;  ///< 0: the scene's
    int supersample = 0;        ///< render --supersample; 0: the scene's render.supersample
    std::string backend = "cpu";
    std::string shading, reflection;  ///< empty: the scene's (and each object's own)
    int threads = 0;
    std::string simd = "auto";
    std::vector<std::string> sets;
    int samples = 64, maxDepth = 8;  ///< pathtrace
    std::uint64_t seed = 1;
    bool noWarnings = false, warningsAsErrors = false;  ///< the warnings pass (shadelab/scene_check.h)
};

/// `withBackend` false leaves out --backend and --threads (the probe's answer needs neither);
/// --simd is always there (the probe explains the arithmetic it names).
void addSceneOptions(CLI::App& cmd, SceneOptions& o, bool withBackend = true, bool sceneRequired = true);
/// A message on one line: newlines, tabs and other control characters (from names in the input)
/// written as escapes.
std::string oneLine(std::string_view message);
/// Loads the scene with --set applied, then the --width/--height/--supersample/--shading/--reflection options,
/// and prints the warnings pass's findings on stderr (unless --no-warnings; with
/// --warnings-as-errors, any finding is an InputError).
Scene loadScene(const SceneOptions& o);
/// loadScene's part after reading: --width/--height (the camera framed again where it fits),
/// --supersample, --shading, --reflection, and the size limits; for a scene read otherwise (a
/// gallery figure's panel).
void applySceneOptions(const SceneOptions& o, Scene& scene);
/// Sets the process's language from --language (en, ko) anywhere in argv, else from the
/// environment (i18n::languageFromEnvironment), before any option is made; returns it.
Language chooseLanguage(int argc, char** argv);
/// The language --language named, if it was given (the gallery draws that one alone).
std::optional<Language> explicitLanguage();
/// How the tool was called (argv[0]: "build/shadelab"), for the commands it prints.
const std::string& programName();
void setProgramName(std::string name);
/// The warnings for a loaded scene, each on one located line on stderr; how many.
std::size_t printWarnings(const SceneOptions& o, const Scene& scene);
/// The renderer for --backend. What gl-fixed cannot express is reported (exit 2) before any
/// GL context is made, so the answer does not depend on the machine having GL.
std::unique_ptr<Renderer> makeBackend(const SceneOptions& o, const Scene& scene, Output output = Output::Color);

Command addRender(CLI::App& app);
Command addBench(CLI::App& app);
Command addInfo(CLI::App& app);
Command addProbe(CLI::App& app);
Command addGallery(CLI::App& app);
Command addCheck(CLI::App& app);
Command addExport(CLI::App& app);

}  // namespace shadelab::cli
