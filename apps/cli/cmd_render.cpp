#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/pathtrace.h>
#include <shadelab/png.h>
#include <shadelab/render.h>
#include <shadelab/supersample.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

namespace {

bool endsWith(const std::string& s, std::string_view tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "[#########-----------]  45%  29/64 spp  12.3 s, 15.0 s left", redrawn in place.
void drawProgress(int done, int total, double seconds) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(static_cast<long long>(kWidth) * done / total);
    const double left = done > 0 ? seconds * (total - done) / done : 0.0;
    fmt::print(stderr, "\r  {}", trf("pathtrace [{}{}] {:3d}%  {}/{} spp  {:.1f} s, {:.1f} s left ", std::string(filled, '#'),
                                     std::string(kWidth - filled, '-'), 100 * done / total, done, total, seconds, left));
    if (done == total) std::fputc('\n', stderr);
    std::fflush(stderr);
}

// --backend pathtrace: traced here rather than through the Renderer interface, for the progress
// bar and the linear image.
int renderPathTraced(const SceneOptions& o, const std::string& out, const std::string& pfm) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const Scene scene = loadScene(o);
    const auto t1 = Clock::now();
    PathTraceSettings settings;
    settings.samples = o.samples;
    settings.maxDepth = o.maxDepth;
    settings.seed = o.seed;
    settings.threads = o.threads;
    if (isatty(STDERR_FILENO)) settings.progress = drawProgress;
    fmt::print(stderr, "{}\n", tr("pathtrace: no ambient terms (Ka·Ia, Ka·A): the light reflected between surfaces takes their place"));
    PathTraceStats stats;
    const LinearImage img = pathTrace(scene, settings, &stats);
    const auto t2 = Clock::now();
    if (endsWith(out, ".pfm")) writePfmAtomic(out, img);
    else writePngAtomic(out, encodeImage(img, scene.render.encoding));
    if (!pfm.empty()) writePfmAtomic(pfm, img);
    const auto t3 = Clock::now();
    auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    fmt::print("{}\n", trf("{}: {}x{}, {} spp, max depth {}, {} thread(s): scene {:.1f} ms, BVH {:.1f} ms, trace {:.1f} ms "
                           "({:.1f} Mrays/s), write {:.1f} ms",
                           out, img.width, img.height, settings.samples, settings.maxDepth, resolveThreads(o.threads), ms(t0, t1),
                           stats.buildMs, stats.traceMs, stats.mraysPerSecond(), ms(t2, t3)));
    return 0;
}

}  // namespace

Command addRender(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", tr("Render a scene to a PNG image"));
    cmd->footer(tr("Examples:\n"
                   "  shadelab render scenes/shading.json -o shading.png\n"
                   "  shadelab render scenes/shading.json -o flat.png --shading flat\n"
                   "  shadelab render scenes/attenuation.json -o a.png --set 'lights.0.attenuation=[0,0,1]'\n"
                   "  shadelab render scenes/cornell-box.json -o cornell.png --backend pathtrace --samples 256\n"
                   "  shadelab render model.glb -o model.png   (a model file as a scene: its camera and lights,\n"
                   "                                           or a framing camera and a key light)\n"
                   "The PNG is written to a temporary file and renamed into place: a failed run leaves\n"
                   "no partial file, and an existing file is only replaced by a complete image."));
    auto opts = std::make_shared<SceneOptions>();
    auto out = std::make_shared<std::string>();
    addSceneOptions(*cmd, *opts);
    auto pfm = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>("color");
    cmd->add_option("-o", *out, tr("Output PNG file (with --backend pathtrace, a name ending .pfm writes the linear image)"))
        ->required();
    cmd->add_option("--pfm", *pfm, tr("pathtrace: also write the linear radiance as a PFM (float) image, for checks"));
    cmd->add_option("--supersample", opts->supersample,
                    tr("K × K samples per pixel, box-filtered (overrides render.supersample; 1 to 8). Every backend;\n"
                       "the path tracer traces K² times the paths. `shadelab-view` and `bench` draw one sample a pixel"))
        ->check(rangeCheck(1, kMaxSupersample));
    cmd->add_option("--output", *output,
                    tr("What to draw: color (the lit image) or normals (the normal each shading mode uses, as\n"
                       "0.5 + 0.5·N: flat the face's, Gouraud interpolated, Phong renormalized; --backend cpu only)"))
        ->check(memberCheck({"color", "normals"}));
    return {cmd, [opts, out, pfm, output] {
                const bool normals = *output == "normals";
                checkOutput(opts->backend, normals ? Output::Normals : Output::Color);  // before the path tracer's own path
                if (opts->backend == "pathtrace") return renderPathTraced(*opts, *out, *pfm);
                if (!pfm->empty() || endsWith(*out, ".pfm"))
                    throw InputError(tr("a .pfm image is the path tracer's linear radiance: use it with --backend pathtrace"));
                using Clock = std::chrono::steady_clock;
                auto ms = [](Clock::time_point a, Clock::time_point b) {
                    return std::chrono::duration<double, std::milli>(b - a).count();
                };
                const auto t0 = Clock::now();
                const Scene scene = loadScene(*opts);
                const auto renderer = makeBackend(*opts, scene, normals ? Output::Normals : Output::Color);
                const auto t1 = Clock::now();
                RenderStats stats;
                const Image img = renderer->render(scene, &stats);
                const auto t2 = Clock::now();
                writePngAtomic(*out, img);
                const auto t3 = Clock::now();
                const std::string who = opts->backend == "cpu" ? trf("{} thread(s)", resolveThreads(opts->threads)) : opts->backend;
                fmt::print("{}\n", trf("{}: {}x{}, {} triangles, {}: scene {:.1f} ms, render {:.1f} ms, PNG {:.1f} ms", *out,
                                       img.width, img.height, stats.triangles, who, ms(t0, t1), ms(t1, t2), ms(t2, t3)));
                return 0;
            }};
}

}  // namespace shadelab::cli
