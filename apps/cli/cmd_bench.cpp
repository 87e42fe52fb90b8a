// shadelab bench: times one scene, or a suite of scenes side by side with the performance
// anchors (Mesa's llvmpipe through glbench, the shading floor shadebench).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/pathtrace.h>
#include <shadelab/png.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

extern char** environ;

namespace shadelab::cli {

namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

struct Timing {
    double prepare = 0.0, first = 0.0, median = 0.0, min = 0.0;
    int frames = 0;
    RenderStats stats;
    // The median of each cpu stage over the timed frames: beginFrame, vertex, triangle, tiles.
    double setupMs = 0.0, vertexMs = 0.0, triangleMs = 0.0, tilesMs = 0.0;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What this machine's cores give side by side: the same fixed work (arithmetic and stores over a
// private 256 KiB buffer) on 1 thread, then on n threads at once, each its own copy, in
// alternating rounds; the median round's n × t(1) / t(n). n on separate idle cores; less when
// the "cores" share execution units or the host is busy. Context for the thread scaling
// measured beside it, not a ceiling: store-heavy work suffers more from a shared core than the
// renderer's mix does.
double hostParallelSpeedup(int n, int rounds = 9) {
    auto work = [] {
        std::vector<float> x(65536, 1.0f);
        for (int pass = 0; pass < 1500; ++pass)
            for (float& v : x) v = v * 0.999f + 0.001f;
        volatile float sink = x[12345];
        (void)sink;
    };
    auto timeWith = [&](int threads) {
        const auto t0 = Clock::now();
        std::vector<std::thread> pool;
        for (int i = 0; i < threads; ++i) pool.emplace_back(work);
        for (std::thread& t : pool) t.join();
        return msSince(t0);
    };
    std::vector<double> ratios;
    for (int round = 0; round < rounds; ++round) {
        const double one = timeWith(1), many = timeWith(n);
        ratios.push_back(static_cast<double>(n) * one / many);
    }
    return median(ratios);
}

// prepare(), then the first frame, `warmup` more, and up to `frames` timed frames (at least 3,
// stopping after `maxSeconds`).
Timing timeFrames(Renderer& r, const Scene& scene, int frames, int warmup, double maxSeconds) {
    Timing t;
    Image image;
    auto t0 = Clock::now();
    r.prepare(scene, image);
    t.prepare = msSince(t0);
    t0 = Clock::now();
    r.draw(scene, &t.stats);
    t.first = msSince(t0);
    for (int i = 0; i < warmup; ++i) r.draw(scene, &t.stats);
    std::vector<double> ms, setup, vertex, triangle, tiles;
    const auto start = Clock::now();
    for (int i = 0; i < frames; ++i) {
        t0 = Clock::now();
        r.draw(scene, &t.stats);
        ms.push_back(msSince(t0));
        setup.push_back(t.stats.setupMs);
        vertex.push_back(t.stats.vertexMs);
        triangle.push_back(t.stats.triangleMs);
        tiles.push_back(t.stats.tilesMs);
        if (ms.size() >= 3 && msSince(start) > maxSeconds * 1000.0) break;
    }
    t.frames = static_cast<int>(ms.size());
    t.median = median(ms);
    t.setupMs = median(setup);
    t.vertexMs = median(vertex);
    t.triangleMs = median(triangle);
    t.tilesMs = median(tiles);
    t.min = *std::min_element(ms.begin(), ms.end());
    return t;
}

// Two renderers of the same scene in turn, in short runs of frames (so that both see the same
// machine), the first frame of each run untimed: a worker pool left idle while the other
// renderer runs falls asleep, and waking it is not what a steady frame costs. The median frame
// of each.
std::pair<double, double> timeAlternating(Renderer& a, Renderer& b, const Scene& scene, int frames, double maxSeconds) {
    constexpr int kRun = 6;
    Image ia, ib;
    a.prepare(scene, ia);
    b.prepare(scene, ib);
    std::vector<double> ta, tb;
    const auto start = Clock::now();
    auto run = [&](Renderer& r, std::vector<double>& out) {
        for (int i = 0; i < kRun; ++i) {
            const auto t0 = Clock::now();
            r.draw(scene);
            if (i > 0) out.push_back(msSince(t0));
        }
    };
    while (static_cast<int>(ta.size()) < frames) {
        run(a, ta);
        run(b, tb);
        if (ta.size() >= 3 * (kRun - 1) && msSince(start) > maxSeconds * 1000.0) break;
    }
    return {median(ta), median(tb)};
}

Json timingJson(const Timing& t, const Scene& s) {
    return {{"median_ms", round3(t.median)},
            {"min_ms", round3(t.min)},
            {"first_ms", round3(t.first)},
            {"prepare_ms", round3(t.prepare)},
            {"frames", t.frames},
            {"mpix_per_s", std::round(static_cast<double>(s.image.width) * s.image.height / (t.median * 1e3) * 10.0) / 10.0}};
}

// Runs a program with extra environment variables; its standard output, or nothing if it could
// not be run or failed.
std::optional<std::string> runProgram(const std::string& path, const std::vector<std::string>& args,
                                      const std::vector<std::string>& env, bool quiet = false) {
    int pipeFd[2];
    if (pipe(pipeFd) != 0) return std::nullopt;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipeFd[1], STDOUT_FILENO);
    if (quiet) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);  // a chatty anchor
    posix_spawn_file_actions_addclose(&actions, pipeFd[0]);
    std::vector<std::string> argStore{path};
    argStore.insert(argStore.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argStore) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> envStore;
    for (char** e = environ; *e; ++e) {
        const std::string kv = *e;
        const std::string key = kv.substr(0, kv.find('='));
        if (key == "LP_NUM_THREADS" || key == "GLIBC_TUNABLES") continue;  // set by the caller only
        envStore.push_back(kv);
    }
    envStore.insert(envStore.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (auto& e : envStore) envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, path.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(pipeFd[1]);
    std::string out;
    if (rc == 0) {
        char buf[4096];
        for (ssize_t n; (n = read(pipeFd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    }
    close(pipeFd[0]);
    if (rc != 0) return std::nullopt;
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
    return out;
}

std::optional<double> field(const std::string& line, const std::string& key) {
    const auto p = line.find(key + "=");
    if (p == std::string::npos) return std::nullopt;
    return std::strtod(line.c_str() + p + key.size() + 1, nullptr);
}

// The program `name` on PATH, or "" where there is none.
std::string onPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    if (!path) return "";
    std::string_view rest(path);
    while (!rest.empty()) {
        const auto colon = rest.find(':');
        const std::string_view entry = rest.substr(0, colon);
        rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
        const fs::path candidate = fs::path(entry.empty() ? "." : std::string(entry)) / name;
        if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return "";
}

// The mean per channel of an H × W × 3 little-endian float32 .npy array (numpy's format: a magic
// string, a version, the header's length and a Python dict with descr, fortran_order and shape),
// as ../shared/tools/cycles-anchor/exr2npy.py writes Cycles' image; none if the file is not one.
std::optional<std::array<double, 3>> npyMeanRgb(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    char magic[8] = {};
    if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) return std::nullopt;
    std::uint32_t headerLength = 0;
    if (magic[6] < 1 || magic[6] > 3) return std::nullopt;  // the format's versions 1.0, 2.0, 3.0
    if (magic[6] == 1) {
        unsigned char b[2];
        if (!in.read(reinterpret_cast<char*>(b), 2)) return std::nullopt;
        headerLength = b[0] | b[1] << 8;
    } else {
        unsigned char b[4];
        if (!in.read(reinterpret_cast<char*>(b), 4)) return std::nullopt;
        headerLength = b[0] | b[1] << 8 | b[2] << 16 | static_cast<std::uint32_t>(b[3]) << 24;
    }
    if (headerLength > (1u << 20)) return std::nullopt;
    std::string header(headerLength, '\0');
    if (!in.read(header.data(), headerLength)) return std::nullopt;
    if (header.find("'<f4'") == std::string::npos || header.find("'fortran_order': False") == std::string::npos)
        return std::nullopt;
    const auto open = header.find('(', header.find("'shape'"));
    if (open == std::string::npos) return std::nullopt;
    std::size_t count = 1, dims = 0, last = 0;
    for (const char* p = header.c_str() + open + 1; *p && *p != ')';) {
        char* end = nullptr;
        const unsigned long v = std::strtoul(p, &end, 10);
        if (end == p) break;
        if (v == 0 || v > (1ul << 27) || count > (std::size_t{1} << 27) / v) return std::nullopt;  // 2²⁷ floats at most
        count *= v;
        last = v;
        ++dims;
        p = end;
        while (*p == ',' || *p == ' ') ++p;
    }
    if (dims != 3 || last != 3 || count == 0) return std::nullopt;
    std::vector<float> v(count);
    if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(float)))) return std::nullopt;
    std::array<double, 3> sum{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < count; ++i) sum[i % 3] += v[i];
    for (double& c : sum) c /= static_cast<double>(count / 3);
    return sum;
}

// The suite's goals for the cpu renderer: against llvmpipe tuned and out of the box (at least),
// against the shading floor on the full-frame plane (at most).
constexpr double kGoalTuned = 5.0, kGoalDefault = 15.0, kGoalShade = 1.5;

struct SuiteOptions {
    std::string suite, anchors, cycles, simd = "auto";
    int frames = 50, threads = 0, rounds = 3;
    bool json = false, noGl = false;
};

std::string cell(const std::optional<double>& v, const char* fmtSpec = "{:.2f}") {
    return v ? fmt::format(fmt::runtime(fmtSpec), *v) : "—";
}

std::string verdict(const std::optional<double>& ratio, double goal, bool atLeast) {
    if (!ratio) return "";
    return (atLeast ? *ratio >= goal : *ratio <= goal) ? " ✓" : " ✗";
}

int runSuite(const SuiteOptions& o) {
    std::ifstream in(o.suite);
    if (!in) throw InputError(trf("{}: cannot open the bench suite", o.suite));
    Json suite;
    try {
        suite = Json::parse(in);
    } catch (const std::exception& e) {
        throw InputError(trf("{}: not valid JSON ({})", o.suite, e.what()));
    }
    if (!suite.contains("runs") || !suite["runs"].is_array())
        throw InputError(trf("{}: expected an object with a \"runs\" array", o.suite));
    const fs::path dir = fs::path(o.suite).parent_path();
    const int threads = resolveThreads(o.threads);
    const std::string glbench = o.anchors.empty() ? "" : (fs::path(o.anchors) / "glbench").string();
    const std::string shadebench = o.anchors.empty() ? "" : (fs::path(o.anchors) / "shadebench").string();
    const bool haveAnchors = !o.anchors.empty() && fs::exists(glbench);
    const std::string tuned = "GLIBC_TUNABLES=glibc.malloc.mmap_threshold=4294967295:glibc.malloc.trim_threshold=4294967295";
    const std::string lpThreads = fmt::format("LP_NUM_THREADS={}", threads);

    std::unique_ptr<Renderer> gl;
    std::string glError;
    if (!o.noGl) {
        try {
            gl = makeRenderer("gl", {});
        } catch (const std::exception& e) {
            glError = e.what();
        }
    }

    Json report = {{"threads", threads}, {"simd", resolveSimd(o.simd)}, {"runs", Json::array()}};
    const double hostSpeedup = threads > 1 ? hostParallelSpeedup(threads) : 0.0;
    const std::optional<double> host = threads > 1 ? std::optional<double>(hostSpeedup) : std::nullopt;
    if (host) report["host_parallel_speedup"] = round3(*host);
    if (!o.json) {
        fmt::print("{}\n", haveAnchors ? trf("shadelab bench: {} thread(s), SIMD {}; llvmpipe through glbench with LP_NUM_THREADS={}",
                                             threads, resolveSimd(o.simd), threads)
                                       : trf("shadelab bench: {} thread(s), SIMD {}; llvmpipe through glbench with LP_NUM_THREADS={} "
                                             "(no anchors: pass --anchors DIR, or run make bench)",
                                             threads, resolveSimd(o.simd), threads));
        if (const double h = hostSpeedup; host)
            fmt::print("{}\n", h < 0.9 * threads
                                   ? trf("host: {} copies of one store-heavy loop side by side run {:.2f}× as fast as one (below {}: the "
                                         "cores share execution units, or the host is busy)",
                                         threads, h, threads)
                                   : trf("host: {} copies of one store-heavy loop side by side run {:.2f}× as fast as one", threads, h));
        fmt::print("{}\n", trf("each figure: the best of {} rounds' median frame (first: the round with the median first/steady ratio)",
                               o.rounds));
        if (!glError.empty()) fmt::print("{}\n", trf("gl: none — {}", glError));
        fmt::print("{:<22} {:>9} {:>8} {:>7} {:>7} {:>7} | {:>10} {:>8} | {:>11} {:>8} | {:>7} {:>8}\n", trc("bench column", "scene"),
                   trc("bench column", "triangles"), "cpu ms", "Mpix/s", trc("bench column", "first"), trc("bench column", "1 thr"),
                   "llvm tuned", "×cpu", "llvm default", "×cpu", "gl ms", "gl/glb");
    }
    std::vector<std::string> failures;
    // The lowest of the values a figure was measured at (the best round).
    const auto best = [](std::optional<double>& slot, std::optional<double> v) {
        if (v && (!slot || *v < *slot)) slot = v;
    };
    for (const Json& run : suite["runs"]) {
        const std::string file = run.value("scene", "");
        const std::string name = fs::path(file).stem().string();
        const Scene scene = loadSceneFile((dir / file).string(), {});
        Json row = {{"scene", name}};

        RenderOptions ro;
        ro.threads = threads;
        ro.simd = o.simd;
        // Each contender timed in `rounds` rounds, one after the other, so that a slow spell of
        // this machine hits them alike; each figure is the best round's median.
        Timing cpu;
        std::vector<std::pair<double, double>> firsts;  // per round: first / that round's median, first
        std::optional<double> glMs, glbTuned, glbDefault, shade, oneThread, nThreads;
        double speedupHost = 0.0;  // independent work side by side, in the round of the best N-thread time
        for (int round = 0; round < o.rounds; ++round) {
            {
                auto r = makeRenderer("cpu", ro);
                // The best round's median; the first frame against its own round's median (the
                // same machine state), the median round of those.
                const Timing t = timeFrames(*r, scene, o.frames, 3, 0.7);
                firsts.emplace_back(t.first / t.median, t.first);
                if (round == 0 || t.median < cpu.median) cpu = t;
            }
            if (gl) {
                try {
                    best(glMs, timeFrames(*gl, scene, o.frames, 3, 0.7).median);
                } catch (const std::exception& e) {
                    row["gl"] = {{"error", e.what()}};
                }
            }
            if (haveAnchors && run.contains("glbench")) {
                std::vector<std::string> args{"-r", fmt::format("{}x{}", scene.image.width, scene.image.height), "-s", "0.7"};
                for (const auto& a : run["glbench"]) args.push_back(a.get<std::string>());
                if (auto out = runProgram(glbench, args, {lpThreads, tuned})) best(glbTuned, field(*out, "median_ms"));
                if (auto out = runProgram(glbench, args, {lpThreads})) best(glbDefault, field(*out, "median_ms"));
            }
            if (haveAnchors && run.value("shadebench", false) && fs::exists(shadebench)) {
                const std::vector<std::string> args{std::to_string(threads), std::to_string(scene.image.width),
                                                    std::to_string(scene.image.height), "100", "1"};
                if (auto out = runProgram(shadebench, args, {})) best(shade, field(*out, "median_ms"));
            }
            if (run.value("threads", false) && threads > 1) {
                RenderOptions one = ro;
                one.threads = 1;
                auto r1 = makeRenderer("cpu", one);
                auto rn = makeRenderer("cpu", ro);
                const auto [t1, tn] = timeAlternating(*r1, *rn, scene, o.frames, 1.0);
                // What the host gave independent work in the same moments (it changes by the second).
                const double hostNow = hostParallelSpeedup(threads, 5);
                // The scaling is best over best, like every figure here: the best of the rounds'
                // 1-thread medians over the best of their N-thread medians. (The best of the
                // rounds' ratios would count a round where only the 1-thread runs were slowed.)
                best(oneThread, t1);
                if (!nThreads || tn < *nThreads) speedupHost = hostNow;
                best(nThreads, tn);
            }
        }
        // The cold path: `shadelab render SCENE -o FILE` as a user runs it once (a process: the
        // scene read and tessellated, frame memory allocated, one frame, the PNG encoded),
        // against what a warm renderer takes for the same frame and its encoding.
        std::optional<double> coldMs, warmMs;
        if (run.value("cold", false)) {
            const std::string png = (fs::temp_directory_path() / fmt::format("shadelab-bench-cold-{}.png", getpid())).string();
            for (int round = 0; round < o.rounds; ++round) {
                const auto t0 = std::chrono::steady_clock::now();
                const auto out = runProgram("/proc/self/exe", {"render", (dir / file).string(), "-o", png, "--threads", std::to_string(threads)}, {});
                if (out) best(coldMs, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                auto r = makeRenderer("cpu", ro);
                Image img;
                r->render(scene, img);  // prepared and warm
                const auto t1 = std::chrono::steady_clock::now();
                r->render(scene, img);
                writePngAtomic(png, img);
                best(warmMs, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
            }
            std::error_code ec;
            fs::remove(png, ec);
            if (coldMs && warmMs) {
                row["cold_render_ms"] = round3(*coldMs);
                row["warm_frame_and_png_ms"] = round3(*warmMs);
                if (*coldMs > 3.0 * *warmMs)
                    failures.push_back(trf("{}: cold render {:.0f} ms, {:.2f}× a warm frame and its PNG (goal ≤ 3×)", name, *coldMs, *coldMs / *warmMs));
            }
        }
        row["triangles"] = cpu.stats.triangles;
        row["rasterized"] = cpu.stats.rasterized;
        row["cpu"] = timingJson(cpu, scene);
        row["cpu"]["stages_ms"] = {{"vertex", round3(cpu.stats.vertexMs)},
                                   {"triangle", round3(cpu.stats.triangleMs)},
                                   {"tiles", round3(cpu.stats.tilesMs)}};
        std::sort(firsts.begin(), firsts.end());
        const double firstRatio = firsts[firsts.size() / 2].first;
        cpu.first = firsts[firsts.size() / 2].second;
        row["first_over_steady"] = std::round(firstRatio * 100.0) / 100.0;
        if (firstRatio > 1.5) failures.push_back(trf("{}: first frame {:.2f}× the steady one (goal ≤ 1.5×)", name, firstRatio));
        if (oneThread) row["cpu_1_thread_ms"] = round3(*oneThread);
        std::optional<double> speedup;
        if (oneThread && nThreads) speedup = *oneThread / *nThreads;
        if (speedup) {
            row["thread_speedup"] = round3(*speedup);
            row["thread_speedup_host"] = round3(speedupHost);
            if (*speedup < 1.8)
                failures.push_back(trf("{}: {} threads {:.2f}× 1 thread (goal ≥ 1.8×); in the best {}-thread round {} copies of "
                                               "independent work ran {:.2f}× as fast as one",
                                               name, threads, *speedup, threads, threads, speedupHost));
        }
        if (glMs) row["gl_ms"] = round3(*glMs);

        std::optional<double> xTuned, xDefault, glRatio, shadeRatio;
        if (glbTuned) {
            xTuned = *glbTuned / cpu.median;
            row["llvmpipe_tuned_ms"] = *glbTuned;
            row["cpu_speedup_tuned"] = round3(*xTuned);
            if (*xTuned < kGoalTuned) failures.push_back(trf("{}: {:.2f}× llvmpipe tuned (goal ≥ {:.0f}×)", name, *xTuned, kGoalTuned));
            if (glMs) {
                glRatio = *glMs / *glbTuned;
                row["gl_over_glbench"] = round3(*glRatio);
                if (*glRatio > 1.25) failures.push_back(trf("{}: gl {:.2f}× glbench (goal ≤ 1.25×)", name, *glRatio));
            }
        }
        if (glbDefault) {
            xDefault = *glbDefault / cpu.median;
            row["llvmpipe_default_ms"] = *glbDefault;
            row["cpu_speedup_default"] = round3(*xDefault);
            if (*xDefault < kGoalDefault) failures.push_back(trf("{}: {:.2f}× llvmpipe out of the box (goal ≥ {:.0f}×)", name, *xDefault, kGoalDefault));
        }
        if (shade) {
            shadeRatio = cpu.median / *shade;
            row["shadebench_ms"] = *shade;
            row["cpu_over_shadebench"] = round3(*shadeRatio);
            if (*shadeRatio > kGoalShade) failures.push_back(trf("{}: {:.2f}× shadebench (goal ≤ {:.1f}×)", name, *shadeRatio, kGoalShade));
        }
        report["runs"].push_back(row);
        if (!o.json) {
            const double mpix = static_cast<double>(scene.image.width) * scene.image.height / (cpu.median * 1e3);
            fmt::print("{:<22} {:>9} {:>8.2f} {:>7.0f} {:>7.2f} {:>7} | {:>10} {:>8} | {:>11} {:>8} | {:>7} {:>8}\n", name,
                       cpu.stats.triangles, cpu.median, mpix, cpu.first, cell(oneThread), cell(glbTuned),
                       cell(xTuned) + verdict(xTuned, kGoalTuned, true), cell(glbDefault), cell(xDefault) + verdict(xDefault, kGoalDefault, true),
                       cell(glMs), cell(glRatio) + verdict(glRatio, 1.25, false));
            if (speedup)
                fmt::print("{:<22} {}\n", "", trf("{} threads {:.2f}× 1 thread{} (independent work, in the best {}-thread round: {:.2f}×)",
                                                  threads, *speedup, verdict(speedup, 1.8, true), threads, speedupHost));
            if (shade)
                fmt::print("{:<22} {}\n", "", trf("shadebench {:.2f} ms: cpu {:.2f}× the shading floor{}", *shade, *shadeRatio,
                                                  verdict(shadeRatio, kGoalShade, false)));
            if (coldMs && warmMs) {
                const std::optional<double> coldRatio = *coldMs / *warmMs;
                fmt::print("{:<22} {}\n", "", trf("cold `shadelab render`: {:.0f} ms, {:.2f}× a warm frame and its PNG ({:.0f} ms){}", *coldMs,
                                                  *coldRatio, *warmMs, verdict(coldRatio, 3.0, false)));
            }
        }
    }
    // The path tracer: its rays in packets against one at a time (the same image), in
    // alternating rounds; a pass is a sample per pixel of the whole image, as in the viewer.
    if (suite.contains("pathtrace") && suite["pathtrace"].is_array()) {
        if (!o.json)
            fmt::print("{}\n{:<22} {:>9} {:>12} {:>12} {:>9} {:>12}\n",
                       tr("path tracer (--backend pathtrace; a pass: a sample per pixel), its rays 16 to a packet (where Embree has packets) against one at a time:"),
                       trc("bench column", "scene"), trc("bench column", "size"), trc("bench column", "packets ms"),
                       trc("bench column", "single ms"), trc("bench column", "×"), trc("bench column", "passes/s"));
        report["pathtrace"] = Json::array();
        for (const Json& run : suite["pathtrace"]) {
            const std::string file = run.value("scene", "");
            Scene scene = loadSceneFile((dir / file).string(), {});
            scene.image.width = run.value("width", scene.image.width);
            scene.image.height = run.value("height", scene.image.height);
            scene.render.supersample = 1;
            PathTraceSettings ps;
            ps.samples = run.value("samples", 4);
            ps.threads = threads;
            std::optional<double> packed, single;
            PathTraceStats stats;
            for (int round = 0; round < o.rounds; ++round)
                for (const bool packets : {true, false}) {
                    ps.packets = packets;
                    PathTraceStats st;
                    (void)pathTrace(scene, ps, &st);
                    best(packets ? packed : single, st.traceMs / ps.samples);
                    if (packets) stats = st;
                }
            const double passes = 1000.0 / *packed, ratio = *single / *packed;
            const std::string name = fs::path(file).stem().string();
            Json row = {{"scene", name}, {"width", scene.image.width}, {"height", scene.image.height},
                        {"pass_ms_packets", round3(*packed)}, {"pass_ms_single", round3(*single)},
                        {"packets_speedup", round3(ratio)}, {"passes_per_s", round3(passes)},
                        {"mrays_per_s", round3(static_cast<double>(stats.rays()) / ps.samples / (*packed * 1e3))}};
            std::optional<double> goal;
            if (run.contains("goal_passes_per_s")) goal = run["goal_passes_per_s"].get<double>();
            if (goal && passes < *goal)
                failures.push_back(trf("{}: the path tracer {:.1f} passes/s at {}×{} (goal ≥ {:.0f})", name, passes,
                                       scene.image.width, scene.image.height, *goal));
            report["pathtrace"].push_back(row);
            if (!o.json)
                fmt::print("{:<22} {:>9} {:>12.1f} {:>12.1f} {:>9.2f} {:>12}\n", name,
                           fmt::format("{}×{}", scene.image.width, scene.image.height), *packed, *single, ratio,
                           fmt::format("{:.1f}", passes) + (goal ? verdict(passes, *goal, true) : std::string()));
        }
    }
    // Blender Cycles on the same Cornell box (../shared/tools/cycles-anchor: the scene built from
    // the project's OBJ, Lambert walls, the one-sided emitter, box filter, no denoising), at the
    // same samples, depth, size and threads: its render time against the path tracer's, in
    // alternating rounds, and the mean radiance of the two images per channel.
    if (suite.contains("cycles") && suite["cycles"].is_object() && !o.cycles.empty()) {
        const Json& cy = suite["cycles"];
        const std::string blender = onPath("blender");
        const fs::path script = fs::path(o.cycles) / "cornell.py", toNpy = fs::path(o.cycles) / "exr2npy.py";
        if (blender.empty() || !fs::exists(script) || !fs::exists(toNpy)) {
            if (!o.json)
                fmt::print("{}\n", blender.empty() ? tr("cycles: no blender on PATH (scripts/install-deps.sh bench installs it): not compared")
                                                   : trf("cycles: {} lacks cornell.py or exr2npy.py: not compared", o.cycles));
        } else {
            const std::string file = cy.value("scene", "");
            Scene scene = loadSceneFile((dir / file).string(), {});
            // cornell.py renders 512 × 512, one sample per pixel position (a box filter over it).
            scene.image.width = scene.image.height = 512;
            scene.render.supersample = 1;
            const std::string obj = (dir / cy.value("obj", "")).string();
            PathTraceSettings ps;
            ps.samples = std::max(1, cy.value("samples", 64));
            ps.maxDepth = std::max(1, cy.value("max_depth", 8));
            ps.threads = threads;
            // Cycles counts bounces after the first surface: 0 is direct light alone, which is the
            // path tracer's max depth 1.
            const int cyclesBounces = ps.maxDepth - 1;
            const double goal = cy.value("goal_speedup", 3.0);
            const int rounds = std::max(1, std::min(o.rounds, cy.value("rounds", 3)));
            std::string tmpName = (fs::temp_directory_path() / "shadelab-bench-cycles-XXXXXX").string();
            if (!mkdtemp(tmpName.data())) throw IoError(trf("{}: cannot make a temporary folder", tmpName));
            const fs::path tmp = tmpName;
            struct RemoveOnExit {
                fs::path path;
                ~RemoveOnExit() {
                    std::error_code ec;
                    fs::remove_all(path, ec);
                }
            } removeTmp{tmp};
            const std::string exr = (tmp / "cycles.exr").string(), npy = (tmp / "cycles.npy").string();
            // blender -b --factory-startup --python-exit-code 1 -P SCRIPT -- ARGS…: a script's error
            // is blender's exit status; its chatter is not shown.
            const auto blenderArgs = [](const fs::path& py, std::vector<std::string> args) {
                std::vector<std::string> all{"-b", "--factory-startup", "--python-exit-code", "1", "-P", py.string(), "--"};
                all.insert(all.end(), args.begin(), args.end());
                return all;
            };
            const std::vector<std::string> renderArgs = blenderArgs(
                script, {obj, exr, std::to_string(ps.samples), std::to_string(threads), std::to_string(cyclesBounces)});
            bool blenderFailed = false;
            std::optional<double> ours, cycles;
            PathTraceStats stats;
            LinearImage image;
            for (int round = 0; round < rounds; ++round) {
                PathTraceStats st;
                image = pathTrace(scene, ps, &st);  // the same image every round (seed, samples, depth)
                if (!ours || st.traceMs < *ours) stats = st;
                best(ours, st.traceMs);
                const auto out = runProgram(blender, renderArgs, {}, true);
                if (out) best(cycles, field(*out, "cycles_ms"));
                else blenderFailed = true;
            }
            std::optional<std::array<double, 3>> cyclesMean;
            if (cycles && runProgram(blender, blenderArgs(toNpy, {exr, npy}), {}, true))
                cyclesMean = npyMeanRgb(npy);
            std::array<double, 3> mean{0.0, 0.0, 0.0};
            for (std::size_t i = 0; i < image.rgb.size(); ++i) mean[i % 3] += image.rgb[i];
            for (double& c : mean) c /= static_cast<double>(image.rgb.size() / 3);
            const double mrays = static_cast<double>(stats.rays()) / (*ours * 1e3);
            Json row = {{"scene", fs::path(file).stem().string()}, {"width", scene.image.width}, {"height", scene.image.height},
                        {"samples", ps.samples}, {"max_depth", ps.maxDepth}, {"cycles_max_bounces", cyclesBounces},
                        {"shadelab_ms", round3(*ours)},
                        {"mrays_per_s", round3(mrays)}, {"rays", stats.rays()}};
            if (!cycles) {
                std::string command = blender;
                for (const std::string& a : renderArgs) command += " " + a;
                const std::string why = blenderFailed ? trf("cycles: blender failed (run by hand: {})", command)
                                                      : tr("cycles: blender ran, but printed no cycles_ms");
                failures.push_back(why);
                if (!o.json) fmt::print("{}\n", why);
            } else {
                const double speedup = *cycles / *ours;
                row["cycles_ms"] = round3(*cycles);
                row["speedup"] = round3(speedup);
                if (speedup < goal)
                    failures.push_back(trf("{}: the path tracer {:.2f}× Cycles at {} spp (goal ≥ {:.0f}×)", row["scene"].get<std::string>(),
                                           speedup, ps.samples, goal));
                std::array<double, 3> ratio{0.0, 0.0, 0.0};
                if (cyclesMean) {
                    for (int c = 0; c < 3; ++c) ratio[c] = mean[c] / (*cyclesMean)[c];
                    const auto round6 = [](double v) { return std::round(v * 1e6) / 1e6; };
                    row["radiance_ratio_rgb"] = {round6(ratio[0]), round6(ratio[1]), round6(ratio[2])};
                    for (int c = 0; c < 3; ++c)
                        if (!(std::abs(ratio[c] - 1.0) <= 0.005)) {
                            failures.push_back(trf("{}: mean radiance {:.4f}× Cycles' in channel {} (goal within 0.5 %)",
                                                   row["scene"].get<std::string>(), ratio[c], "RGB"[c]));
                            break;
                        }
                } else {
                    failures.push_back(tr("cycles: its image could not be read back (exr2npy.py)"));
                }
                if (!o.json) {
                    fmt::print("{}\n", trf("Blender Cycles (CPU, {} threads) on the same Cornell box, {}×{}, {} spp, max depth {} ({} bounces in "
                                           "Cycles' count), best of {} rounds:",
                                           threads, scene.image.width, scene.image.height, ps.samples, ps.maxDepth, cyclesBounces, rounds));
                    fmt::print("  {}\n", trf("shadelab {:.0f} ms ({:.1f} Mrays/s), Cycles {:.0f} ms: {:.2f}× Cycles{}", *ours, mrays, *cycles,
                                             speedup, verdict(speedup, goal, true)));
                    if (cyclesMean)
                        fmt::print("  {}\n", trf("mean radiance shadelab/Cycles: R {:.4f}, G {:.4f}, B {:.4f} (goal within 0.5 %)", ratio[0],
                                                 ratio[1], ratio[2]));
                }
            }
            report["cycles"] = row;
        }
    }
    report["unmet"] = failures;
    if (o.json) {
        fmt::print("{}\n", report.dump());
    } else {
        fmt::print("{}\n", tr("first = the first frame after prepare() (frame memory allocated once, there); ×cpu = llvmpipe ms / cpu ms"));
        if (failures.empty()) fmt::print("{}\n", tr("every goal met"));
        for (const auto& f : failures) fmt::print("{}\n", trf("goal not met: {}", f));
    }
    return 0;
}

}  // namespace

Command addBench(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", tr("Time the rendering of a scene, or a suite side by side with llvmpipe"));
    cmd->footer(tr(
        "One scene: renders --frames frames after a warm-up and prints one line of key=value fields:\n"
        "  backend threads width height triangles rasterized frames median_ms min_ms first_ms mpix_per_s scene\n"
        "  shadelab bench bench/sphere-80k-phong-1.json --threads 2\n"
        "The path tracer adds samples max_depth rays bvh_ms mrays_per_s (rays: camera, bounce and shadow rays):\n"
        "  shadelab bench scenes/cornell-box.json --backend pathtrace --samples 16 --frames 3 --warmup 0\n"
        "A suite (make bench): every scene of bench/suite.json on cpu and gl, and the same scene through\n"
        "Mesa's llvmpipe (glbench, tuned malloc and out of the box) and shadebench from --anchors, in one table:\n"
        "  shadelab bench --suite bench/suite.json --anchors build/anchors\n"
        "Each figure is the best of --rounds rounds' median frame; 1 vs N threads alternate runs of 6 frames\n"
        "(the first of each untimed), and the scaling is the best 1-thread median over the best N-thread one;\n"
        "the first frame after prepare() is compared with its own round's median.\n"
        "The goals (cpu ≥ 5× llvmpipe tuned and ≥ 15× out of the box, the plane within 1.5× of shadebench, gl\n"
        "within 1.25× of glbench, 2 threads ≥ 1.8× 1, first ≤ 1.5× steady) are checked and listed at the end.\n"
        "With --cycles DIR and blender installed, the path tracer against Blender Cycles on the Cornell box (the\n"
        "same samples, depth and threads; goal ≥ 3×, the mean radiance within 0.5 % per channel).\n"
        "--json prints the same as one JSON object. A frame is a whole render: vertex stage, setup, tiles, and\n"
        "the RGB image in memory (gl: the framebuffer, finished, not read back)."));
    auto opts = std::make_shared<SceneOptions>();
    auto frames = std::make_shared<int>(50);
    auto warmup = std::make_shared<int>(3);
    auto asJson = std::make_shared<bool>(false);
    auto suite = std::make_shared<SuiteOptions>();
    addSceneOptions(*cmd, *opts, true, false);
    cmd->add_option("--frames", *frames, tr("Frames to time (after the warm-up)"))->check(rangeCheck(1, 100000));
    cmd->add_option("--warmup", *warmup, tr("Untimed frames rendered first"))->check(rangeCheck(0, 1000));
    cmd->add_flag("--json", *asJson, tr("Print the result as one JSON object"));
    cmd->add_option("--suite", suite->suite, tr("A bench suite (bench/suite.json): time all its scenes side by side"));
    cmd->add_option("--anchors", suite->anchors, tr("Folder with glbench and shadebench (../shared/tools/glbench/build.sh DIR)"));
    cmd->add_option("--cycles", suite->cycles,
                    tr("Suite: the Cycles anchor's folder (../shared/tools/cycles-anchor): Blender Cycles on the Cornell box, where blender is installed"));
    cmd->add_flag("--no-gl", suite->noGl, tr("Suite: leave out the gl backend"));
    cmd->add_option("--rounds", suite->rounds, tr("Suite: rounds per scene (each figure is the best round's median)"))
        ->check(rangeCheck(1, 100));
    return {cmd, [opts, frames, warmup, asJson, suite] {
                if (!suite->suite.empty()) {
                    SuiteOptions s = *suite;
                    s.frames = *frames;
                    s.threads = opts->threads;
                    s.simd = opts->simd;
                    s.json = *asJson;
                    resolveSimd(s.simd);
                    return runSuite(s);
                }
                if (opts->scene.empty()) throw InputError(tr("bench: give a scene file, or --suite FILE"));
                const Scene scene = loadScene(*opts);
                const auto renderer = makeBackend(*opts, scene);
                const Timing t = timeFrames(*renderer, scene, *frames, *warmup, 1e9);
                const double mpix = static_cast<double>(scene.image.width) * scene.image.height / (t.median * 1e3);
                Json j = {{"backend", opts->backend},
                          {"threads", resolveThreads(opts->threads)},
                          {"width", scene.image.width},
                          {"height", scene.image.height},
                          {"triangles", t.stats.triangles},
                          {"rasterized", t.stats.rasterized},
                          {"frames", t.frames},
                          {"median_ms", round3(t.median)},
                          {"min_ms", round3(t.min)},
                          {"first_ms", round3(t.first)},
                          {"mpix_per_s", std::round(mpix * 100.0) / 100.0},
                          {"scene", fs::path(opts->scene).stem().string()}};
                if (opts->backend == "cpu")
                    j["stages_ms"] = {{"setup", round3(t.setupMs)},
                                      {"vertex", round3(t.vertexMs)},
                                      {"triangle", round3(t.triangleMs)},
                                      {"tiles", round3(t.tilesMs)}};
                if (opts->backend == "pathtrace") {  // the last frame's rays, over its tracing time
                    j["samples"] = opts->samples;
                    j["max_depth"] = opts->maxDepth;
                    j["rays"] = t.stats.rays;
                    j["bvh_ms"] = round3(t.stats.setupMs);
                    j["mrays_per_s"] =
                        t.stats.tilesMs > 0.0 ? round3(static_cast<double>(t.stats.rays) / (t.stats.tilesMs * 1e3)) : 0.0;
                }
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
