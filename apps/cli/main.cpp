// shadelab — the command-line tool. Exit status: 0 success; 2 bad usage or bad input (one
// message on stderr naming the file, key path or line:column, and what was expected); 1 any
// other failure.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <regex>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/i18n.h>
#include <shadelab/render.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

#include "commands.h"
#include "util/i18n_format.h"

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
            ->check(memberCheck({"cpu", "gl", "gl-fixed", "pathtrace"}));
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

std::size_t displayWidth(std::string_view s) {
    std::size_t width = 0;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
        char32_t cp = n == 1 ? c : c & (0x7F >> n);
        for (std::size_t k = 1; k < n && i + k < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
        i += n;
        if ((cp >= 0x0300 && cp < 0x0370) || (cp >= 0x1160 && cp < 0x1200) || cp == 0x200B) continue;  // combining, jungseong
        const bool wide = (cp >= 0x1100 && cp < 0x1160) || (cp >= 0x2E80 && cp < 0xA4D0) || (cp >= 0xAC00 && cp < 0xD7A4) ||
                          (cp >= 0xF900 && cp < 0xFB00) || (cp >= 0xFE30 && cp < 0xFE50) || (cp >= 0xFF00 && cp < 0xFF61) ||
                          (cp >= 0xFFE0 && cp < 0xFFE7);
        width += wide ? 2 : 1;
    }
    return width;
}

std::string padRight(std::string_view s, std::size_t width) {
    std::string out(s);
    for (std::size_t w = displayWidth(s); w < width; ++w) out += ' ';
    return out;
}

CLI::Validator rangeCheck(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& input) {
            long long value = 0;
            if (!CLI::detail::lexical_cast(input, value) || value < lo || value > hi)
                return trf("Value {} not in range {} to {}", input, lo, hi);
            return std::string();
        },
        trf("INT in [{} - {}]", lo, hi));
}

CLI::Validator memberCheck(std::vector<std::string> names) {
    std::string set = "{";
    for (std::size_t i = 0; i < names.size(); ++i) set += (i ? "," : "") + names[i];
    set += "}";
    return CLI::Validator(
        [names, set](std::string& input) {
            if (std::find(names.begin(), names.end(), input) != names.end()) return std::string();
            return trf("{} not in {}", input, set);
        },
        set);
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
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i] ? argv[i] : "";
        std::optional<std::string_view> value;
        if (a == "--language" && i + 1 < argc) value = argv[i + 1];
        else if (a.rfind("--language=", 0) == 0) value = a.substr(11);
        if (value && (*value == "ko" || *value == "en")) givenLanguage = *i18n::parseLanguage(*value);
    }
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
    if (o.width) scene.image.width = o.width;
    if (o.height) scene.image.height = o.height;
    if (scene.cameraFit && (o.width || o.height)) frameObjects(scene);  // framed for the new aspect
    if (static_cast<long long>(scene.image.width) * scene.image.height > kMaxImagePixels)
        throw InputError(trf("{}×{} is more than the limit of {} pixels", scene.image.width, scene.image.height, kMaxImagePixels));
    if (!o.shading.empty()) {
        scene.render.shading = *fromName<ShadingMode>(o.shading);
        for (auto& obj : scene.objects) obj.shading.reset();
    }
    if (!o.reflection.empty()) {
        scene.render.reflection = *fromName<ReflectionModel>(o.reflection);
        for (auto& obj : scene.objects) obj.reflection.reset();
    }
    if (!o.noWarnings) {
        const std::size_t n = printWarnings(o, scene);
        if (n && o.warningsAsErrors)
            throw InputError(trnf("{}: {} warning above, and --warnings-as-errors", "{}: {} warnings above, and --warnings-as-errors", n,
                                  o.scene, n));
    }
    return scene;
}

std::unique_ptr<Renderer> makeBackend(const SceneOptions& o, const Scene& scene) {
    if (o.backend == "gl-fixed") checkFixedFunction(scene);
    resolveSimd(o.simd);  // an unknown target is bad input (exit 2), for every backend
    RenderOptions ro;
    ro.threads = o.threads;
    ro.simd = o.simd;
    ro.samples = o.samples;
    ro.maxDepth = o.maxDepth;
    ro.seed = o.seed;
    return makeRenderer(o.backend, ro);
}

namespace {

// CLI11's help in the reader's language: its labels (Usage, OPTIONS, REQUIRED, the type names)
// from the catalogue, and the columns lined up by display width (a Hangul syllable is two
// columns, three bytes), where CLI11 counts bytes.
class HelpFormatter : public CLI::Formatter {
public:
    HelpFormatter() {
        for (const char* l : {N_("Usage"), N_("OPTIONS"), N_("SUBCOMMAND"), N_("SUBCOMMANDS"), N_("Positionals"), N_("REQUIRED"),
                              N_("Env"), N_("Needs"), N_("Excludes"), N_("TEXT"), N_("INT"), N_("UINT"), N_("FLOAT"),
                              N_("NUMBER"), N_("BOOLEAN")})
            label(l, tr(l));
    }

    std::string make_option(const CLI::Option* opt, bool positional) const override {
        return line(make_option_name(opt, positional) + make_option_opts(opt), make_option_desc(opt));
    }

    std::string make_subcommand(const CLI::App* sub) const override { return line(sub->get_display_name(true), sub->get_description()); }

    std::string make_option_opts(const CLI::Option* opt) const override {
        // CLI::Formatter's, with the type name's first word (TEXT, INT, …) translated: what
        // follows a ':' is a check's own description, already in the reader's language.
        std::string out;
        if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
        if (opt->get_type_size() != 0) {
            const std::string type = opt->get_type_name();
            if (!type.empty()) {
                const auto colon = type.find(':');
                out += " " + get_label(type.substr(0, colon)) + (colon == std::string::npos ? "" : type.substr(colon));
            }
            if (!opt->get_default_str().empty()) out += "=" + opt->get_default_str();
            if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
            else if (opt->get_expected_min() > 1) out += " x " + std::to_string(opt->get_expected());
            if (opt->get_required()) out += " " + get_label("REQUIRED");
        }
        return out;
    }

private:
    std::string line(const std::string& name, const std::string& description) const {
        const std::string left = "  " + name;
        std::string out = left;
        if (!description.empty()) {
            if (displayWidth(left) >= column_width_) out += "\n" + std::string(column_width_, ' ');
            else out = padRight(left, column_width_);
            for (const char c : description) {
                out += c;
                if (c == '\n') out += std::string(column_width_, ' ');
            }
        }
        return out + "\n";
    }
};

// The option and subcommand groups CLI11 names ("Options", "Subcommands"), in the reader's language.
void translateGroups(CLI::App& app) {
    for (CLI::Option* o : app.get_options())
        if (o->get_group() == "Options") o->group(tr("Options"));
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        if (sub->get_group() == "Subcommands") sub->group(tr("Subcommands"));
        translateGroups(*sub);
    }
}

// CLI11's parse errors are English sentences with the option names in them; in another language
// they are said again from their kind and those names (an error of a shape not known here is
// left as CLI11 wrote it).
std::string parseErrorInWords(const CLI::ParseError& e) {
    const std::string what = e.what();
    if (i18n::language() == Language::English) return what;
    std::smatch m;
    auto is = [&](const char* pattern) { return std::regex_match(what, m, std::regex(pattern)); };
    if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
        if (is("The following arguments? (?:was|were) not expected: (.*)")) return trf("unexpected arguments: {}", m.str(1));
    } else if (dynamic_cast<const CLI::RequiredError*>(&e)) {
        if (what == "A subcommand is required") return tr("a command is required (render, probe, check, bench, info, …)");
        if (is("(.*) is required")) return trf("{}: required", m.str(1));
    } else if (dynamic_cast<const CLI::ConversionError*>(&e)) {
        if (is("Could not convert: (.*) = (.*)")) return trf("{}: cannot read the value {}", m.str(1), m.str(2));
        if (is("The value (.*) is not an allowed value for (.*)")) return trf("{1}: {0} is not an allowed value", m.str(1), m.str(2));
        if (is("(.*): too many inputs for a flag")) return trf("{}: too many values for a flag", m.str(1));
        if (is("(.*): Should be true/false or a number")) return trf("{}: expected true, false or a number", m.str(1));
    } else if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
        if (is("Expected exactly (\\d+) arguments to (.*), got (\\d+)"))
            return trf("{}: expected exactly {} values, got {}", m.str(2), m.str(1), m.str(3));
        if (is("Expected at least (\\d+) arguments to (.*), got (\\d+)"))
            return trf("{}: expected at least {} values, got {}", m.str(2), m.str(1), m.str(3));
        if (is("(.*): At least (\\d+) required but received (\\d+)"))
            return trf("{}: expected at least {} values, got {}", m.str(1), m.str(2), m.str(3));
        if (is("(.*): At Most (\\d+) required but received (\\d+)"))
            return trf("{}: expected at most {} values, got {}", m.str(1), m.str(2), m.str(3));
        if (is("(.*): (\\d+) required (\\S+) missing")) {
            const std::string type = m.str(3);
            return trf("{}: {} value missing ({})", m.str(1), m.str(2), HelpFormatter().get_label(type));
        }
        if (is("(.*) was given a disallowed flag override")) return trf("{}: a flag that takes no value was given one", m.str(1));
    } else if (dynamic_cast<const CLI::RequiresError*>(&e)) {
        if (is("(.*) requires (.*)")) return trf("{}: needs {} too", m.str(1), m.str(2));
    } else if (dynamic_cast<const CLI::ExcludesError*>(&e)) {
        if (is("(.*) excludes (.*)")) return trf("{}: cannot be given with {}", m.str(1), m.str(2));
    } else if (dynamic_cast<const CLI::FileError*>(&e)) {
        if (is("(.*) was not readable \\(missing\\?\\)")) return trf("{}: not readable (missing?)", m.str(1));
    } else if (dynamic_cast<const CLI::InvalidError*>(&e)) {
        if (is("(.*): Too many positional arguments with unlimited expected args"))
            return trf("{}: too many positional arguments", m.str(1));
    }
    return what;  // ValidationError: "NAME: " and the check's own message, already translated
}

}  // namespace

}  // namespace shadelab::cli

int main(int argc, char** argv) {
    using namespace shadelab;
    // Keep large buffers (images, vertex arrays) in the heap between frames instead of
    // returning them to the kernel: each fresh page costs a fault, and a 1080p frame touches
    // thousands. This makes repeated renders (bench, gallery) measure rendering, not paging.
    mallopt(M_MMAP_THRESHOLD, 512 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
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
                                             cli::addCheck(app), cli::addBench(app), cli::addInfo(app)};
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
