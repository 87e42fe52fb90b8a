#include <chrono>
#include <memory>

#include <fmt/format.h>

#include <shadelab/backend.h>
#include <shadelab/png.h>
#include <shadelab/render.h>

#include "commands.h"

namespace shadelab::cli {

Command addRender(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a scene to a PNG image");
    cmd->footer(
        "Examples:\n"
        "  shadelab render scenes/spheres.json -o spheres.png\n"
        "  shadelab render scenes/spheres.json -o flat.png --shading flat\n"
        "  shadelab render scenes/attenuation.json -o a.png --set 'lights.0.attenuation=[0,0,1]'\n"
        "The PNG is written to a temporary file and renamed into place: a failed run leaves\n"
        "no partial file, and an existing file is only replaced by a complete image.");
    auto opts = std::make_shared<SceneOptions>();
    auto out = std::make_shared<std::string>();
    addSceneOptions(*cmd, *opts);
    cmd->add_option("-o,--output", *out, "Output PNG file")->required();
    return {cmd, [opts, out] {
                using Clock = std::chrono::steady_clock;
                auto ms = [](Clock::time_point a, Clock::time_point b) {
                    return std::chrono::duration<double, std::milli>(b - a).count();
                };
                const auto t0 = Clock::now();
                const Scene scene = loadScene(*opts);
                const auto renderer = makeBackend(*opts, scene);
                const auto t1 = Clock::now();
                RenderStats stats;
                const Image img = renderer->render(scene, &stats);
                const auto t2 = Clock::now();
                writePngAtomic(*out, img);
                const auto t3 = Clock::now();
                const std::string who = opts->backend == "cpu" ? fmt::format("{} thread(s)", resolveThreads(opts->threads))
                                                               : opts->backend;
                fmt::print("{}: {}x{}, {} triangles, {}: scene {:.1f} ms, render {:.1f} ms, PNG {:.1f} ms\n", *out,
                           img.width, img.height, stats.triangles, who, ms(t0, t1), ms(t1, t2), ms(t2, t3));
                return 0;
            }};
}

}  // namespace shadelab::cli
