// shadelab-view [SCENE] — the chapter, live: docs/viewer.md.
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <shadelab/i18n.h>

#include "util/data_dir.h"
#include "text.h"  // codePoints
#include "util/i18n_format.h"
#include "viewer.h"

namespace {

using namespace shadelab;

// The language of --help and of every message: --language, read before any option is made (its
// descriptions are in that language), else the environment as gettext reads it.
Language chooseLanguage(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--") break;
        std::string v;
        if (a == "--language" && i + 1 < argc) v = argv[i + 1];
        else if (a.rfind("--language=", 0) == 0) v = a.substr(11);
        if (v == "ko") return Language::Korean;
        if (v == "en") return Language::English;
    }
    return i18n::languageFromEnvironment();
}

// Checks that say what they expected in the UI's language (CLI11's own are English).
CLI::Validator oneOf(std::vector<std::string> names) {
    return CLI::Validator(
        [names](std::string& v) {
            for (const std::string& n : names)
                if (v == n) return std::string();
            return trf("expected {}, got '{}'", fmt::join(names, ", "), v);
        },
        "", "");
}

CLI::Validator wholeNumber(int lo, int hi) {
    return CLI::Validator(
        [lo, hi](std::string& v) {
            std::size_t used = 0;
            long n = 0;
            try {
                n = std::stol(v, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != v.size() || n < lo || n > hi) return trf("expected a whole number from {} to {}, got '{}'", lo, hi, v);
            return std::string();
        },
        "", "");
}

// --help's columns counted on screen: a Hangul syllable is two columns wide and three bytes long
// (CLI11 pads by bytes, which puts a Korean placeholder's description out of line).
class Formatter : public CLI::Formatter {
public:
    std::string make_option(const CLI::Option* opt, bool is_positional) const override {
        const std::string name = "  " + make_option_name(opt, is_positional) + make_option_opts(opt);
        const std::string desc = make_option_desc(opt);
        const std::size_t wid = get_column_width(), shown = columns(name);
        std::string out = name;
        if (!desc.empty()) {
            out += shown >= wid ? "\n" + std::string(wid, ' ') : std::string(wid - shown, ' ');
            for (const char c : desc) {
                out += c;
                if (c == '\n') out += std::string(wid, ' ');
            }
        }
        return out + "\n";
    }

private:
    static std::size_t columns(const std::string& s) {
        std::size_t n = 0;
        for (const std::uint32_t cp : view::codePoints(s))
            n += (cp >= 0x1100 && cp <= 0x115F) || (cp >= 0x2E80 && cp <= 0xA4CF) || (cp >= 0xAC00 && cp <= 0xD7A3) ||
                         (cp >= 0xF900 && cp <= 0xFAFF) || (cp >= 0xFF00 && cp <= 0xFF60)
                     ? 2
                     : 1;
        return n;
    }
};

// CLI11's messages for what a user mistypes, in the UI's language; any other as CLI11 says it.
std::string parseMessage(const CLI::ParseError& e) {
    const std::string what = e.what();
    const std::string name = what.substr(0, what.find(':'));
    if (dynamic_cast<const CLI::ExtrasError*>(&e)) return trf("not an option or a scene file: {}", what.substr(what.find(": ") + 2));
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
        if (what.find(" missing") != std::string::npos) return trf("{}: expects a value", name);
        if (what.find("At Most") != std::string::npos) return trf("{}: given more than once", name);
    }
    return what;
}

}  // namespace

int main(int argc, char** argv) {
    i18n::setLanguage(chooseLanguage(argc, argv));
    view::Options o;
    o.language = i18n::languageCode(i18n::language());
    o.galleryDir = detail::findDataDir("scenes/gallery");  // empty: no figure presets
    o.scenesDir = detail::findDataDir("scenes");
    CLI::App app{tr("shadelab-view — the chapter's lighting and shading, live: change a coefficient and watch the surface\n"
                     "change, click a pixel and read the equation that coloured it."),
                 "shadelab-view"};
    // --help's own words.
    auto formatter = std::make_shared<Formatter>();
    formatter->label("Usage", tr("Usage"));
    formatter->label("OPTIONS", tr("OPTIONS"));
    formatter->label("Positionals", tr("Positionals"));
    app.formatter(formatter);
    app.option_defaults()->group(tr("Options"));
    app.set_help_flag("-h,--help", tr("Print this help message and exit"));
    app.add_option("scene", o.scene, tr("Scene file to open (JSON; see docs/scene-format.md), or a model file (glTF, OBJ, PLY, STL;\n"
                                        "docs/models.md) as a scene; without one, a default scene"))
        ->type_name(tr("FILE"));
    std::string size = "1280x720";
    app.add_option("--size", size, tr("The area of the 3D view, WxH (the window adds the panel on the left; the view keeps the scene's aspect)"))
        ->type_name("WxH");
    app.add_option("--script", o.script,
                   tr("Run commands from FILE, one a line, then exit (2 naming the line of a bad one): set KEY=VALUE,\n"
                      "backend NAME, split MODE..., figure N, open FILE, language ko|en, click X Y, wait N, viewport PNG,\n"
                      "screenshot PNG, save-scene PATH, probe-json PATH, status PATH, wait-for FILE, panel help|plots|no-plots,\n"
                      "quit (docs/viewer.md)"))
        ->type_name(tr("FILE"));
    app.add_option("--bench", o.bench, tr("Time SCENE (or with --figure, that figure): frames/s with each backend (gl, cpu,\n"
                                          "gl-fixed), the scene drawn again every frame, then exit"))
        ->expected(0, 1)
        ->type_name(tr("SCENE"));
    app.add_option("--figure", o.figure, tr("Start with a gallery figure's scene and panels side by side (e.g. 10-50)"))->type_name(trc("figure number", "NUMBER"));
    app.add_option("--frames", o.benchFrames, tr("Frames per backend for --bench (120)"))->check(wholeNumber(1, 100000))->type_name("N");
    app.add_option("--backend", o.backend, tr("The renderer to start with"))->check(oneOf({"gl", "cpu", "gl-fixed"}))->type_name("gl|cpu|gl-fixed");
    app.add_option("--language", o.language, tr("The language of the labels and messages (without it, the environment's: LANG=ko_KR.UTF-8)"))
        ->check(oneOf({"en", "ko"}))
        ->type_name("en|ko");
    app.add_option("--font-size", o.fontSize, tr("The panels' text size in pixels (17; 22 or more reads on a projector)"))
        ->check(wholeNumber(10, 48))
        ->type_name(tr("PIXELS"));
    app.footer(tr("Mouse: left drag orbits, right drag pans, the wheel zooms, a click probes the pixel, a light marker drags the light.\n"
                  "F1 lists the keys. Examples:\n"
                  "  shadelab-view scenes/shading.json\n"
                  "  shadelab-view scenes/shading.json --script demo.txt --size 960x540\n"
                  "  shadelab-view --figure 10-50\n"
                  "  shadelab-view --bench scenes/teapot.json"));
    try {
        app.parse(argc, argv);
        if (app.count("--bench") > 0 && o.bench.empty()) o.bench = o.scene.empty() ? "-" : o.scene;  // "-": the figure or the default scene
        if (!view::parseSize(size, o.width, o.height))
            throw CLI::ValidationError("--size", trf("expected WxH with each side in [64, 8192], got '{}'", size));
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        return 0;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", parseMessage(e).c_str());
        return 2;
    }
    try {
        return view::run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", trf("internal error: {}", e.what()).c_str());
        return 1;
    }
}
