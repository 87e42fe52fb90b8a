#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/backend.h>
#include <shadelab/render.h>

#include "commands.h"

namespace shadelab::cli {

Command addBench(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Time the rendering of a scene");
    cmd->footer(
        "Renders --frames frames after a warm-up and prints one line of key=value fields:\n"
        "  backend threads width height triangles frames median_ms min_ms mpix_per_s scene\n"
        "Example:  shadelab bench bench/sphere-80k.json --threads 2");
    auto opts = std::make_shared<SceneOptions>();
    auto frames = std::make_shared<int>(50);
    auto warmup = std::make_shared<int>(3);
    auto asJson = std::make_shared<bool>(false);
    addSceneOptions(*cmd, *opts);
    cmd->add_option("--frames", *frames, "Frames to time (after the warm-up)")->check(CLI::Range(1, 100000));
    cmd->add_option("--warmup", *warmup, "Untimed frames rendered first")->check(CLI::Range(0, 1000));
    cmd->add_flag("--json", *asJson, "Print the result as one JSON object");
    return {cmd, [opts, frames, warmup, asJson] {
                const Scene scene = loadScene(*opts);
                const auto renderer = makeBackend(*opts, scene);
                RenderStats stats;
                Image image;
                renderer->prepare(scene, image);
                for (int i = 0; i < *warmup; ++i) renderer->draw(scene, &stats);
                std::vector<double> ms;
                for (int i = 0; i < *frames; ++i) {
                    const auto t0 = std::chrono::steady_clock::now();
                    renderer->draw(scene, &stats);
                    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                }
                std::vector<double> sorted = ms;
                std::sort(sorted.begin(), sorted.end());
                const std::size_t n = sorted.size();
                const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
                const double mpix = static_cast<double>(scene.image.width) * scene.image.height / (median * 1e3);
                nlohmann::ordered_json j = {{"backend", opts->backend},
                                            {"threads", resolveThreads(opts->threads)},
                                            {"width", scene.image.width},
                                            {"height", scene.image.height},
                                            {"triangles", stats.triangles},
                                            {"rasterized", stats.rasterized},
                                            {"frames", *frames},
                                            {"median_ms", std::round(median * 1000.0) / 1000.0},
                                            {"min_ms", std::round(sorted.front() * 1000.0) / 1000.0},
                                            {"mpix_per_s", std::round(mpix * 100.0) / 100.0},
                                            {"scene", std::filesystem::path(opts->scene).stem().string()}};
                if (*asJson) {
                    fmt::print("{}\n", j.dump());
                } else {
                    std::string line;
                    for (auto it = j.begin(); it != j.end(); ++it)
                        line += fmt::format("{}{}={}", line.empty() ? "" : " ", it.key(),
                                            it->is_string() ? it->get<std::string>() : it->dump());
                    fmt::print("{}\n", line);
                }
                return 0;
            }};
}

}  // namespace shadelab::cli
