#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/gallery.h>

#include "commands.h"
#include <shadelab/i18n_format.h>
#include <shadelab/data_dir.h>
#include <shadelab/detail/shell_quote.h>

namespace shadelab::cli {

Command addGallery(CLI::App& app) {
    auto* cmd = app.add_subcommand("gallery", tr("Render a gallery of labelled figures, with index.html: the chapter's, or your own"));
    cmd->footer(std::string(tr(
        "Writes figNN.png for each figure of the manifest (figures.json) in the scene folder — one image\n"
        "per entry; numbers that share an entry also get an image each — with every word in English,\n"
        "and figNN.ko.png with every word in Korean where the manifest has Korean; plus gallery.json\n"
        "and a self-contained page in each language (index.html, Korean where it is drawn;\n"
        "index.en.html), into DIR. --language en or ko draws that language alone. Without --scenes:\n"
        "the chapter's 49 figures (scenes/gallery). Your own figures: a folder with a figures.json and\n"
        "its scene files (docs/gallery.md says every key; examples/slides is a worked example,\n"
        "installed in share/shadelab/examples/slides).\n"
        "Examples:\n")) +
        "  shadelab gallery -o out/gallery\n"
        "  shadelab gallery -o out/gallery --only 10-29,10-50 --backend gl\n"
        "  shadelab gallery --scenes examples/slides -o out/slides --slide 16:9 --language ko\n"
        "  shadelab gallery --tour tours/chapter10.json -o out/tour");
    auto o = std::make_shared<GalleryOptions>();
    auto only = std::make_shared<std::string>();
    auto slide = std::make_shared<std::string>();
    cmd->add_option("-o,--output", o->outDir, tr("Output folder (created if needed)"))->required();
    cmd->add_option("--backend", o->backend, tr("Renderer for the panels: cpu or gl"))->check(memberCheck({"cpu", "gl"}));
    cmd->add_option("--only", *only, tr("Only these figures, by number: e.g. 10-29,10-50"));
    cmd->add_option("--scenes", o->sceneDir, tr("Folder with figures.json and the figure scenes (default: scenes/gallery, the chapter's)"));
    cmd->add_option("--slide", *slide,
                    tr("Each figure as one slide: 16:9 (1920x1080), 4:3 (1440x1080) or WxH in pixels; the panels fill it "
                       "and the text reads on a projector (labels 30 px)"));
    cmd->add_option("--label-size", o->labelSize,
                    tr("Panel label size in pixels (default 20, or 30 on a slide); the heading, the figure numbers and the "
                       "words of plots and diagrams scale with it"))
        ->check(rangeCheck(6, 200));
    cmd->add_flag("--no-title", [o](std::int64_t) { o->title = false; },
                  tr("Leave the heading (figure number and title) out of the images, for slides with a title of their own"));
    cmd->add_flag("--panels", o->panels,
                  tr("Also write each panel as rendered, before its label and overlays, to DIR/panels/figNN-a.png\n"
                     "(named in gallery.json with the command that renders exactly those bytes)"));
    cmd->add_option("--threads", o->threads, tr("Worker threads for the CPU renderer (0: one per core)"))->check(rangeCheck(0, 1024));
    auto tour = std::make_shared<std::string>();
    cmd->add_option("--tour", *tour, tr("Print a tour instead (docs/tour.md): each step's text, picture, task and question on one page a\n"
                                        "language, for students without the viewer (e.g. tours/chapter10.json)"))
        ->type_name(tr("FILE"));
    auto noWarnings = std::make_shared<bool>(false), warningsAsErrors = std::make_shared<bool>(false);
    cmd->add_flag("--no-warnings", *noWarnings, tr("Do not look for plausible mistakes in the panels' scenes (see `shadelab check --help`)"));
    cmd->add_flag("--warnings-as-errors", *warningsAsErrors, tr("A warning about a panel's scene stops the gallery with exit status 2"));
    return {cmd, [o, only, slide, tour, noWarnings, warningsAsErrors] {
                o->program = programName();
                if (o->sceneDir.empty()) {
                    o->sceneDir = std::filesystem::exists("scenes/gallery/figures.json") ? "scenes/gallery"
                                                                                         : detail::findDataDir("scenes/gallery");
                    if (o->sceneDir.empty())
                        throw InputError(tr("no scenes/gallery here or in the installed data (share/shadelab): pass --scenes DIR"));
                } else {
                    o->commandArgs += " --scenes " + detail::shellQuote(o->sceneDir);
                }
                if (!slide->empty()) {
                    if (*slide == "16:9") o->slideWidth = 1920, o->slideHeight = 1080;
                    else if (*slide == "4:3") o->slideWidth = 1440, o->slideHeight = 1080;
                    else {
                        int w = 0, h = 0, end = 0;
                        if (std::sscanf(slide->c_str(), "%dx%d%n", &w, &h, &end) != 2 || end != static_cast<int>(slide->size()))
                            throw InputError(trf("--slide {}: expected 16:9, 4:3 or WxH in pixels (e.g. 1920x1080)", *slide));
                        if (w > 8192 || h > 8192)
                            throw InputError(trf("--slide {}: at most 8192 pixels a side", *slide));
                        o->slideWidth = w, o->slideHeight = h;
                    }
                    if (o->slideWidth < 320 || o->slideHeight < 240)
                        throw InputError(trf("--slide {}: a slide is at least 320x240 pixels", *slide));
                    o->commandArgs += " --slide " + *slide;
                }
                if (o->panels) o->commandArgs += " --panels";
                if (o->labelSize > 0) o->commandArgs += fmt::format(" --label-size {}", o->labelSize);
                if (!o->title) o->commandArgs += " --no-title";
                // --language draws that language alone (and the page's commands say so); without
                // it, English and, where the manifest has Korean, Korean.
                if (const std::optional<Language> language = explicitLanguage()) {
                    o->languages = {*language};
                    o->commandArgs += fmt::format(" --language {}", i18n::languageCode(*language));
                }
                std::stringstream ss(*only);
                for (std::string n; std::getline(ss, n, ',');)
                    if (!n.empty()) o->only.push_back(n);
                // On a terminal one line that is redrawn; otherwise (a log, CI) one line a figure.
                const bool terminal = isatty(fileno(stderr)) != 0;
                o->progress = [terminal](int done, int total, const std::string& file, const std::string& title) {
                    if (!terminal) {
                        if (file.empty()) std::fprintf(stderr, "[%d/%d] done\n", done, total);
                        else std::fprintf(stderr, "[%d/%d] %s  %s\n", done + 1, total, file.c_str(), title.c_str());
                    } else if (file.empty()) {
                        std::fprintf(stderr, "\r\033[K[%d/%d] done\n", done, total);
                    } else {
                        constexpr int kBar = 24;
                        const int filled = total > 0 ? done * kBar / total : 0;
                        std::string bar(static_cast<std::size_t>(filled), '#');
                        bar.append(static_cast<std::size_t>(kBar - filled), '.');
                        std::fprintf(stderr, "\r\033[K[%s] %d/%d %s  %.48s", bar.c_str(), done + 1, total, file.c_str(), title.c_str());
                    }
                    std::fflush(stderr);
                };
                if (!*noWarnings) {
                    o->warn = [terminal, fatal = *warningsAsErrors](const std::string& line) {
                        std::fprintf(stderr, "%sshadelab: %s\n", terminal ? "\r\033[K" : "", oneLine(line).c_str());
                        if (fatal) throw InputError(tr("a warning above, and --warnings-as-errors"));
                    };
                }
                if (!tour->empty()) {  // the tour printed: its figure steps from the gallery (--scenes)
                    if (!only->empty() || !slide->empty() || o->panels)
                        throw InputError(tr("--tour prints a tour: --only, --slide and --panels are the gallery's"));
                    TourPrintOptions t;
                    t.tour = *tour;
                    t.outDir = o->outDir;
                    t.galleryDir = o->sceneDir;
                    t.backend = o->backend;
                    t.threads = o->threads;
                    if (const std::optional<Language> language = explicitLanguage()) t.languages = {*language};
                    t.progress = o->progress;
                    const GalleryResult r = printTour(t);
                    fmt::print("{}\n", trf("{0} files in {1}; open {1}/index.html", r.files.size(), o->outDir));
                    return 0;
                }
                const GalleryResult r = makeGallery(*o);
                fmt::print("{}\n", trf("{0} files in {1}; open {1}/index.html", r.files.size(), o->outDir));
                return 0;
            }};
}

}  // namespace shadelab::cli
