// The subcommands of `shadelab`. Each registers itself and its options on the app.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <shadelab/scene.h>

namespace shadelab::cli {

struct Command {
    CLI::App* app;            ///< the subcommand
    std::function<int()> run; ///< runs it once parsed; returns the exit status
};

/// Options shared by the commands that render a scene.
struct SceneOptions {
    std::string scene;
    int width = 0, height = 0;  ///< 0: the scene's
    std::string backend = "cpu";
    std::string shading, reflection;  ///< empty: the scene's (and each object's own)
    int threads = 0;
    std::vector<std::string> sets;
};

void addSceneOptions(CLI::App& cmd, SceneOptions& o);
/// Loads the scene with --set applied, then the --width/--height/--shading/--reflection options.
Scene loadScene(const SceneOptions& o);
/// Throws unless the backend is one this build can render with.
void checkBackend(const std::string& backend);

Command addRender(CLI::App& app);
Command addBench(CLI::App& app);
Command addInfo(CLI::App& app);

}  // namespace shadelab::cli
