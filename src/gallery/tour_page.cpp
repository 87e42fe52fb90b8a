// `shadelab gallery --tour FILE`: a tour (shadelab/tour.h) printed as one page a language — each
// step's text, its picture (the step's scene rendered as the viewer opens it, its split's panes
// side by side; or the gallery's figure), its task with what "show me" does, and its question
// with the answer folded — for a student without the viewer, or a teacher's handout.
#include <shadelab/gallery.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include <shadelab/backend.h>
#include <shadelab/gallery_manifest.h>
#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/png.h>
#include <shadelab/scene_document.h>
#include <shadelab/scene_json.h>
#include <shadelab/tour.h>

#include <shadelab/i18n_format.h>

#include "gallery/html.h"

namespace shadelab {

namespace {

namespace fs = std::filesystem;

std::string esc(const std::string& s) { return gallery::htmlEscape(s); }

// One pane of a step's split, as the viewer makes it: overrides, a shading method or reflection
// model for every object, or the path tracer (`local global`'s global pane). Its label is a
// msgid or a word.
struct PrintPane {
    std::vector<SceneOverride> sets;
    std::optional<ShadingMode> shading;
    std::optional<ReflectionModel> reflection;
    bool traced = false;
    std::string word;   ///< the split's word, or a sweep's first word ("shininess")
    std::string value;  ///< a sweep's value for this pane ("20")
};

// A pane's name in the page's language (a shading method or reflection model by the chapter's word).
std::string labelOf(const PrintPane& p) {
    if (p.shading) return displayName(*p.shading);
    if (p.reflection) return displayName(*p.reflection);
    if (p.word == "local") return tr("local illumination model");
    if (p.traced) return tr("global illumination model (path traced)");
    if (p.word == "shininess") return trf("shininess n = {}", p.value);  // a sweep, as the viewer's panes are named
    if (p.word == "attenuation") return trf("attenuation a, b, c = {}", p.value);
    return p.value.empty() ? p.word : p.word + " = " + p.value;
}

std::vector<PrintPane> panesOf(const tour::Step& s, const SceneDocument& doc) {
    const std::vector<std::string> words = splitWords(s.split);
    if (words.empty()) return {PrintPane{}};
    std::vector<PrintPane> panes;
    if (const auto sweep = sweepOverrides(doc, words); !sweep.empty()) {  // a parameter swept, as the viewer sweeps it
        for (const std::vector<SceneOverride>& sets : sweep) {
            PrintPane p;
            p.sets = sets;
            p.word = words.front();
            p.value = sets.front().value;
            panes.push_back(std::move(p));
        }
        return panes;
    }
    const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
    for (const std::string& w : words) {
        PrintPane p;
        p.word = w;
        if (allShading) p.shading = fromName<ShadingMode>(w);
        else if (w == "global") p.traced = true;
        else if (w != "local") p.reflection = fromName<ReflectionModel>(w);
        panes.push_back(std::move(p));
    }
    return panes;
}

// A scene step as the viewer opens it: its document with its overrides applied, and its panes.
struct PrintScene {
    SceneDocument doc;
    std::vector<PrintPane> panes;
};

std::unique_ptr<PrintScene> openStep(const tour::Step& s) {
    auto p = std::make_unique<PrintScene>();
    p->doc.openFile(s.scene);
    for (const std::string& set : s.set) p->doc.set(parseOverride(set));
    p->panes = panesOf(s, p->doc);
    return p;
}

// Each pane rendered at the scene's aspect, `width` pixels across in all, side by side with a
// 6-pixel gap.
Image renderStep(const PrintScene& step, const TourPrintOptions& o) {
    const std::vector<PrintPane>& panes = step.panes;
    const SceneDocument& doc = step.doc;
    const int n = static_cast<int>(panes.size()), gap = 6;
    const Scene& base = doc.scene();
    const int w = std::max(64, std::min(640, (o.width - gap * (n - 1)) / n));  // one pane: no wider than a page's column
    const int h = std::max(48, static_cast<int>(std::lround(static_cast<double>(w) * base.image.height / std::max(1, base.image.width))));
    Image out(w * n + gap * (n - 1), h);
    std::fill(out.rgb.begin(), out.rgb.end(), std::uint8_t{255});
    for (int i = 0; i < n; ++i) {
        const PrintPane& p = panes[static_cast<std::size_t>(i)];
        Scene scene;
        ShapeCache cache;
        doc.readWith(p.sets, scene, cache);
        if (p.shading) {
            scene.render.shading = *p.shading;
            for (Object& obj : scene.objects) obj.shading.reset();
        }
        if (p.reflection) {
            scene.render.reflection = *p.reflection;
            for (Object& obj : scene.objects) obj.reflection.reset();
        }
        scene.image.width = w;
        scene.image.height = h;
        RenderOptions ro;
        ro.threads = o.threads;
        ro.samples = 64;
        const Image img = makeRenderer(p.traced ? "pathtrace" : o.backend, ro)->render(scene);
        for (int y = 0; y < h; ++y) std::copy_n(img.pixel(0, y), 3 * w, out.pixel(i * (w + gap), y));
    }
    return out;
}

std::string stepFile(std::size_t i, const tour::Step& s, bool languageOwn, Language l) {
    return fmt::format("step{:02}-{}{}.png", i + 1, s.id, languageOwn && l == Language::Korean ? ".ko" : "");
}

}  // namespace

GalleryResult printTour(const TourPrintOptions& o) {
    const tour::Tour t = tour::readTour(o.tour);
    std::error_code ec;
    fs::create_directories(o.outDir, ec);
    if (ec) throw IoError(trf("cannot create the folder {}: {}", o.outDir, ec.message()));
    const std::vector<Language> languages = o.languages.empty() ? std::vector<Language>{Language::Korean, Language::English} : o.languages;
    GalleryResult r;
    // Every step checked before anything is written: its figure in the gallery, its scene, its
    // overrides and split — each mistake said with the step's place in the tour.
    const gallery::Manifest manifest = gallery::readManifest((fs::path(o.galleryDir) / "figures.json").string());
    std::vector<std::unique_ptr<PrintScene>> scenes(t.steps.size());  // each scene step opened once, here
    for (std::size_t i = 0; i < t.steps.size(); ++i) {
        const tour::Step& s = t.steps[i];
        try {
            if (!s.figure.empty()) {
                const bool known = std::any_of(manifest.figures.begin(), manifest.figures.end(), [&](const gallery::FigureSpec& f) {
                    return std::find(f.numbers.begin(), f.numbers.end(), s.figure) != f.numbers.end();
                });
                if (!known) throw InputError(trf("no gallery figure is numbered {}", s.figure));
            } else {
                scenes[i] = openStep(s);
            }
        } catch (const std::exception& e) {
            throw InputError(trf("{}: step {}: {}", s.where, s.id, e.what()));
        }
    }
    // The pictures: a scene's once (it has no words), a figure's in each language.
    const int total = static_cast<int>(t.steps.size());
    for (std::size_t i = 0; i < t.steps.size(); ++i) {
        const tour::Step& s = t.steps[i];
        if (o.progress) o.progress(static_cast<int>(i), total, stepFile(i, s, false, Language::English), s.title.en);
        if (!s.figure.empty()) {
            GalleryOptions g;
            g.sceneDir = o.galleryDir;
            g.backend = o.backend;
            g.threads = o.threads;
            for (Language l : languages) {
                const std::string file = (fs::path(o.outDir) / stepFile(i, s, true, l)).string();
                writePngAtomic(file, drawFigure(g, s.figure, l));
                r.files.push_back(file);
            }
        } else {
            const std::string file = (fs::path(o.outDir) / stepFile(i, s, false, Language::English)).string();
            writePngAtomic(file, renderStep(*scenes[i], o));
            r.files.push_back(file);
        }
    }
    if (o.progress) o.progress(total, total, "", "");
    for (Language l : languages) {
        const i18n::LanguageScope scope(l);
        const bool ko = l == Language::Korean;
        const std::string page = ko || languages.size() == 1 ? "index.html" : "index.en.html";
        std::ostringstream h;
        h << "<!doctype html>\n<html lang=\"" << i18n::languageCode(l) << "\"><head><meta charset=\"utf-8\">\n"
          << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" << esc(t.title.in(l)) << "</title>\n"
          << R"(<style>
 body { font-family: )" << (ko ? R"("Noto Sans CJK KR", "DejaVu Sans")" : R"("DejaVu Sans", "Noto Sans CJK KR")") << R"(, sans-serif; margin: 0 auto; max-width: 1000px; padding: 0 24px 40px; color: #1a1a1f; line-height: 1.55; }
 :lang(ko) { word-break: keep-all; }
 h1 { font-size: 26px; margin: 28px 0 4px; } .lead { color: #555; margin: 0 0 18px; }
 h2 { font-size: 21px; border-bottom: 2px solid #d9a520; padding-bottom: 3px; margin: 34px 0 8px; }
 section.step { break-inside: avoid; page-break-inside: avoid; margin: 18px 0 26px; }
 h3 { font-size: 17px; margin: 0 0 6px; } .num { color: #8a6a10; margin-right: 6px; }
 img { max-width: 100%; height: auto; border: 1px solid #ddd; display: block; margin: 8px 0 4px; }
 .panes { color: #555; font-size: 13px; margin: 0 0 8px; }
 .task { background: #f7f3e6; border-left: 4px solid #d9a520; padding: 6px 12px; margin: 8px 0; }
 .question { background: #eef3fb; border-left: 4px solid #5080c0; padding: 6px 12px; margin: 8px 0; }
 .task p, .question p { margin: 4px 0; } .small { color: #555; font-size: 13px; }
 code { background: #f0f1f4; padding: 1px 4px; font-size: 13px; }
 nav.lang { float: right; margin-top: 32px; }
 @media print { nav.lang { display: none; } details { display: block; } details > summary { list-style: none; } }
</style></head><body>
)";
        if (languages.size() > 1)
            h << "<nav class=\"lang\"><a href=\"" << (ko ? "index.en.html" : "index.html") << "\">" << (ko ? "English" : "한국어") << "</a></nav>\n";
        h << "<h1>" << esc(t.title.in(l)) << "</h1>\n<p class=\"lead\">"
          << esc(trf("{} steps. Live, each step is shadelab-view --tour {} (a task is checked as you do it); here, what to do and "
                     "what to look for.",
                     t.steps.size(), o.tour))
          << "</p>\n";
        std::string section;
        for (std::size_t i = 0; i < t.steps.size(); ++i) {
            const tour::Step& s = t.steps[i];
            if (s.section != section) {
                section = s.section;
                const tour::Section& sec = t.sections[t.sectionOf(s)];
                h << "<h2>" << esc(sec.id) << " " << esc(sec.title.in(l)) << "</h2>\n";
            }
            h << "<section class=\"step\" id=\"" << esc(s.id) << "\"><h3><span class=\"num\">" << i + 1 << ".</span>" << esc(s.title.in(l))
              << "</h3>\n<p>" << esc(s.text.in(l)) << "</p>\n";
            h << "<img src=\"" << esc(stepFile(i, s, !s.figure.empty(), l)) << "\" alt=\"" << esc(s.title.in(l)) << "\">\n";
            if (!s.figure.empty()) h << "<p class=\"panes\">" << esc(trf("Figure {}", s.figure)) << "</p>\n";
            else if (!s.split.empty()) {
                std::string panes;
                for (const PrintPane& p : scenes[i]->panes) panes += (panes.empty() ? "" : " | ") + labelOf(p);
                h << "<p class=\"panes\">" << esc(trf("left to right: {}", panes)) << "</p>\n";
            }
            if (s.task) {
                h << "<div class=\"task\"><p><b>" << esc(tr("Task")) << ":</b> " << esc(s.task->text.in(l)) << "</p>\n";
                h << "<p class=\"small\">" << esc(trf("Hint: {}", s.task->hint.in(l))) << "</p>\n";
                if (!s.task->showMe.set.empty()) {
                    h << "<p class=\"small\">" << esc(tr("Done by")) << ":";
                    for (const std::string& set : s.task->showMe.set) h << " <code>" << esc(set) << "</code>";
                    h << "</p>\n";
                }
                h << "<details><summary>" << esc(tr("What it shows")) << "</summary><p>" << esc(s.task->done.in(l)) << "</p></details></div>\n";
            }
            if (s.question) {
                h << "<div class=\"question\"><p><b>" << esc(tr("Question")) << ":</b> " << esc(s.question->text.in(l)) << "</p>\n";
                h << "<details><summary>" << esc(tr("Answer")) << "</summary><p>" << esc(s.question->answer.in(l)) << "</p></details></div>\n";
            }
            h << "</section>\n";
        }
        h << "</body></html>\n";
        const std::string file = (fs::path(o.outDir) / page).string();
        const std::string tmp = file + ".tmp";
        std::ofstream f(tmp, std::ios::binary);
        f << h.str();
        f.close();
        if (!f) {
            fs::remove(tmp, ec);
            throw IoError(trf("cannot write the file {}", file));
        }
        fs::rename(tmp, file, ec);
        if (ec) throw IoError(trf("cannot write the file {}: {}", file, ec.message()));
        r.files.push_back(file);
    }
    return r;
}

}  // namespace shadelab
