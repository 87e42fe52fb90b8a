// shadelab — the command-line tool. Exit status: 0 success; 2 bad usage or bad input (one
// message on stderr naming the file, key path or line:column, and what was expected); 1 any
// other failure.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#include <climits>
#include <cstdint>
#include <cstdlib>

#include <cstdio>
#include <exception>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/i18n.h>
#include <shadelab/render.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>
#include <shadelab/supersample.h>

#include "commands.h"
#include <shadelab/i18n_format.h>

namespace shadelab::cli {

void addSceneOptions(CLI::App& cmd, SceneOptions& o, bool withBackend, bool sceneRequired) {
    cmd.add_option("scene", o.scene, tr("Scene file (JSON; see docs/scene-format.md), or a model file (glTF, OBJ, PLY, STL) as a scene"))
        ->required(sceneRequired);
    cmd.add_option("--width", o.width, tr("Image width in pixels (overrides image.width)"))->check(rangeCheck(1, kMaxImageSide));
    cmd.add_option("--height", o.height, tr("Image height in pixels (overrides image.height)"))->check(rangeCheck(1, kMaxImageSide));
    if (withBackend)
        cmd.add_option("--backend", o.backend,
                       tr("Renderer: cpu (the reference), gl (OpenGL 3.3, GLSL), gl-fixed (fixed-function GL: gouraud or\n"
                          "provoking flat, blinn-phong or lambert, up to 8 lights) or pathtrace (global illumination:\n"
                          "light reflected between surfaces, soft shadows of area lights; docs/pathtrace.md)"))
            ->check(memberCheck(backendNames()));
    cmd.add_option("--shading", o.shading, trf("Force one shading mode on every object: {}", nameList<ShadingMode>()))
        ->check(memberCheck(nameStrings<ShadingMode>()));
    cmd.add_option("--reflection", o.reflection, trf("Force one reflection model on every object: {}", nameList<ReflectionModel>()))
        ->check(memberCheck(nameStrings<ReflectionModel>()));
    if (withBackend)
        cmd.add_option("--threads", o.threads, tr("Worker threads (0: one per core); the image is the same for any N"))
            ->check(rangeCheck(0, 1024));
    if (withBackend) {
        cmd.add_option("--samples", o.samples, tr("pathtrace: paths per pixel (noise falls as 1/sqrt(N))"))
            ->check(rangeCheck(1, 1 << 20));
        cmd.add_option("--max-depth", o.maxDepth,
                       tr("pathtrace: bounces per path; 1 is direct lighting only (Russian roulette from the 3rd)"))
            ->check(rangeCheck(1, 1024));
        cmd.add_option("--seed", o.seed, tr("pathtrace: the random sequence; the same seed gives the same image"));
    }
    cmd.add_option("--simd", o.simd,
                   tr("The CPU renderer's arithmetic: auto (the best SIMD target of this CPU), a target\n"
                      "(see `shadelab info`: avx512, avx2, sse4, scalar), or off (the scalar reference;\n"
                      "within 1/255 of the others, which give the same image on every target)"));
    cmd.add_option("--set", o.sets,
                   tr("Override a scene value before rendering: KEY.PATH=JSON, e.g.\n"
                      "--set lights.0.attenuation=[0,0,1]  --set materials.red_plastic.shininess=100"))
        ->allow_extra_args(false)  // one value per --set, repeatable; a positional after it stays positional
        ->take_all();
    cmd.add_flag("--no-warnings", o.noWarnings, tr("Do not print the warnings for plausible mistakes (see `shadelab check --help`)"));
    cmd.add_flag("--warnings-as-errors", o.warningsAsErrors, tr("A warning stops the command with exit status 2, nothing written"));
}

namespace {
std::string& program() {
    static std::string name = "shadelab";
    return name;
}
std::optional<Language> givenLanguage;
}  // namespace

const std::string& programName() { return program(); }
void setProgramName(std::string name) { program() = std::move(name); }

std::optional<Language> explicitLanguage() { return givenLanguage; }

Language chooseLanguage(int argc, char** argv) {
    // Before any option is made: the help and the messages of the parse are in this language.
    givenLanguage = languageArgument(argc, argv);
    const Language l = givenLanguage.value_or(i18n::languageFromEnvironment());
    i18n::setLanguage(l);
    return l;
}

std::size_t printWarnings(const SceneOptions& o, const Scene& scene) {
    std::vector<SceneOverride> overrides;
    for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
    const std::vector<SceneWarning> warnings = checkScene(scene);
    for (const SceneWarning& w : warnings) {
        std::string path;
        const std::string where = locateInSceneFile(o.scene, overrides, w.paths, &path);
        if (w.kind == SceneWarning::Kind::ModelFile && isModelFile(o.scene)) path.clear();  // the model file is the scene
        fmt::print(stderr, "shadelab: {}\n", trf("{}: warning: {}{}", where, path.empty() ? "" : path + ": ", oneLine(w.message)));
    }
    return warnings.size();
}

std::string oneLine(std::string_view message) {
    std::string r;
    for (const char c : message) {
        if (c == '\n') r += "\\n";
        else if (c == '\r') r += "\\r";
        else if (c == '\t') r += "\\t";
        else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) r += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
        else r += c;
    }
    return r;
}

Scene loadScene(const SceneOptions& o) {
    std::vector<SceneOverride> overrides;
    for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
    Scene scene = loadSceneFile(o.scene, overrides);
    for (const auto& note : scene.notes) fmt::print(stderr, "shadelab: {}\n", trf("note: {}", oneLine(note)));
    applySceneOptions(o, scene);
    if (!o.noWarnings) {
        const std::size_t n = printWarnings(o, scene);
        if (n && o.warningsAsErrors)
            throw InputError(trnf("{}: {} warning above, and --warnings-as-errors", "{}: {} warnings above, and --warnings-as-errors", n,
                                  o.scene, n));
    }
    return scene;
}

void applySceneOptions(const SceneOptions& o, Scene& scene) {
    if (o.width) scene.image.width = o.width;
    if (o.height) scene.image.height = o.height;
    if (scene.cameraFit && (o.width || o.height)) {  // framed for the new aspect
        frameObjects(scene);
        checkFramedCamera(scene, [&](const std::string& m) { throw InputError(fmt::format("{}: camera.fit: {}", o.scene, m)); });
    }
    if (static_cast<long long>(scene.image.width) * scene.image.height > kMaxImagePixels)
        throw InputError(trf("{}×{} is more than the limit of {} pixels", scene.image.width, scene.image.height, kMaxImagePixels));
    if (o.supersample) scene.render.supersample = o.supersample;
    checkSupersample(scene);  // the samples' image fits a render at this size too
    if (!o.shading.empty()) {
        scene.render.shading = *fromName<ShadingMode>(o.shading);
        for (auto& obj : scene.objects) obj.shading.reset();
    }
    if (!o.reflection.empty()) {
        scene.render.reflection = *fromName<ReflectionModel>(o.reflection);
        for (auto& obj : scene.objects) obj.reflection.reset();
    }
}

std::unique_ptr<Renderer> makeBackend(const SceneOptions& o, const Scene& scene, Output output) {
    checkDrawable(o.backend, scene);  // what the backend cannot draw, before a context is made
    resolveSimd(o.simd);  // an unknown target is bad input (exit 2), for every backend
    RenderOptions ro;
    ro.threads = o.threads;
    ro.simd = o.simd;
    ro.samples = o.samples;
    ro.maxDepth = o.maxDepth;
    ro.seed = o.seed;
    ro.output = output;
    return makeRenderer(o.backend, ro);
}


}  // namespace shadelab::cli

namespace {

// A one-shot render touches its memory once: ~130 MB for a 1M-triangle sphere at 1080p, 30 000
// faults of 4 KiB pages that cost as much as the scene and the frame together. So the heap's
// next stretch is reserved at once (1 GiB of address space, paged in only where written) and
// marked for transparent huge pages (2 MiB: 500 times fewer faults, and fewer TLB misses), and
// every thread allocates from that one heap (threads allocate rarely: frame memory is kept
// between frames). Advisory: where the kernel has no huge pages it is 4 KiB pages as before,
// and where malloc serves the probe from its own map (a glibc capping M_MMAP_THRESHOLD below
// 512 MiB: before 2.35) nothing is marked.
void preferHugePages() {
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20, kReserve = std::uintptr_t{1} << 30;
    mallopt(M_ARENA_MAX, 1);
    mallopt(M_TOP_PAD, static_cast<int>(kReserve));
    void* probe = std::malloc(1 << 20);  // more than the heap has left: it grows by the pad
    const auto at = reinterpret_cast<std::uintptr_t>(probe), top = reinterpret_cast<std::uintptr_t>(sbrk(0));
    const std::uintptr_t from = (at + kHuge - 1) & ~(kHuge - 1);
    if (probe && at < top && from < top && top - from <= 2 * kReserve)  // the block is in the brk heap
        madvise(reinterpret_cast<void*>(from), top - from, MADV_HUGEPAGE);
    std::free(probe);
    mallopt(M_TOP_PAD, 128 << 10);  // later growth as glibc's default
#endif
}

}  // namespace

int main(int argc, char** argv) {
    using namespace shadelab;
    // Keep large buffers (images, vertex arrays) in the heap between frames instead of
    // returning them to the kernel: each fresh page costs a fault, and a 1080p frame touches
    // thousands. This makes repeated renders (bench, gallery) measure rendering, not paging.
    mallopt(M_MMAP_THRESHOLD, 512 << 20);
    mallopt(M_TRIM_THRESHOLD, INT_MAX);  // (above preferHugePages' reserve: a free never gives it back)
    preferHugePages();
    // The language first: the help and the messages of the parse are in it.
    cli::chooseLanguage(argc, argv);
    CLI::App app{std::string(tr("shadelab — the lighting and shading of the classic OpenGL chapter, exactly.\n"
                                "Render a scene:    shadelab render scenes/shading.json -o out.png\n"
                                "Explain a pixel:   shadelab probe scenes/shading.json --pixel 450,130\n")) +
#ifdef SHADELAB_WITH_GALLERY
                     tr("Every figure:      shadelab gallery -o out/gallery\n") +
#endif
                     tr("Check a scene:     shadelab check scenes/shading.json\n"
                        "Measure it:        shadelab bench bench/sphere-80k-phong-1.json\n"
                        "What is built in:  shadelab info"),
                 "shadelab"};
    app.formatter(std::make_shared<cli::HelpFormatter>());
    app.set_help_flag("-h,--help", tr("Print this help message and exit"));
    app.require_subcommand(1);
    if (argc > 0 && argv[0] && *argv[0]) cli::setProgramName(argv[0]);
    app.set_version_flag("--version", SHADELAB_VERSION, tr("Display program version information and exit"));
    const std::vector<cli::Command> commands{cli::addRender(app), cli::addProbe(app),
#ifdef SHADELAB_WITH_GALLERY
                                             cli::addGallery(app),
#endif
                                             cli::addCheck(app), cli::addExport(app), cli::addBench(app), cli::addInfo(app)};
    // Every command takes --language (chooseLanguage read it already; here it is checked and shown in --help).
    std::string language;
    std::vector<CLI::App*> all{&app};
    for (const cli::Command& c : commands) all.push_back(c.app);
    for (CLI::App* a : all)
        a->add_option("--language", language,
                      tr("The language of the messages and the help: en or ko (default: from LANGUAGE, LC_ALL, LC_MESSAGES or LANG)"))
            ->check(cli::memberCheck({"en", "ko"}));
    cli::translateGroups(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, like every other error: what is wrong, and where the options are explained.
        std::string command;
        for (const CLI::App* sub : app.get_subcommands()) command = sub->get_name() + " ";
        fmt::print(stderr, "shadelab: {}\n",
                   trf("{} (shadelab {}--help explains the options)", cli::oneLine(cli::parseErrorInWords(e)), command));
        return 2;
    }
    try {
        for (const auto& c : commands)
            if (c.app->parsed()) return c.run();
        return 1;
    } catch (const InputError& e) {
        std::fprintf(stderr, "shadelab: %s\n", cli::oneLine(e.what()).c_str());
        return 2;
    } catch (const IoError& e) {
        std::fprintf(stderr, "shadelab: %s\n", cli::oneLine(e.what()).c_str());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab: %s\n", trf("internal error: {}", cli::oneLine(e.what())).c_str());
        return 1;
    }
}
