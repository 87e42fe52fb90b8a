// `shadelab gallery --tour FILE`: a tour (shadelab/tour.h) printed as one page a language — each
// step's text, its picture (the step's scene rendered as the viewer opens it, its split's panes
// side by side; or the gallery's figure), its task with what "show me" does, and its question
// with the answer folded — for a student without the viewer, or a teacher's handout.
#include <shadelab/gallery.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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
    std::string label;
};

std::vector<PrintPane> panesOf(const tour::Step& s, const SceneDocument& doc) {
    std::vector<std::string> words;
    std::istringstream in(s.split);
    for (std::string w; in >> w;) words.push_back(w);
    if (words.empty()) return {PrintPane{}};
    std::vector<PrintPane> panes;
    const std::string& key = words.front();
    if (key == "shininess" || key == "attenuation" || key.find('.') != std::string::npos) {  // a sweep
        std::vector<std::string> paths;
        if (key == "shininess") {  // as the viewer sweeps it: every material of the scene's, and every object's own
            if (const auto* m = doc.at("materials"); m && m->is_object())
                for (const auto& [name, v] : m->items()) paths.push_back("materials." + name + ".shininess");
            if (const auto* objects = doc.at("objects"); objects && objects->is_array())
                for (std::size_t i = 0; i < objects->size(); ++i)
                    if ((*objects)[i].contains("material") && (*objects)[i]["material"].is_object())
                        paths.push_back(fmt::format("objects.{}.material.shininess", i));
        } else if (key == "attenuation") {
            for (std::size_t i = 0; i < doc.scene().lights.size(); ++i)
                if (!std::holds_alternative<DirectionalLight>(doc.scene().lights[i])) paths.push_back(fmt::format("lights.{}.attenuation", i));
        } else {
            paths.push_back(key);
        }
        for (std::size_t v = 1; v < words.size(); ++v) {
            std::string value = words[v];
            if (value.find(',') != std::string::npos && value.front() != '[') value = "[" + value + "]";
            PrintPane p;
            for (const std::string& path : paths) p.sets.push_back({path, value});
            p.label = key + " = " + value;
            panes.push_back(std::move(p));
        }
        if (panes.empty()) throw InputError(trf("split {}: expected one value a pane after it", key));
        return panes;
    }
    const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
    for (const std::string& w : words) {
        PrintPane p;
        p.label = w;
        if (allShading) p.shading = fromName<ShadingMode>(w), p.label = displayName(*p.shading);
        else if (w == "local") p.label = tr("local illumination model");
        else if (w == "global") p.traced = true, p.label = tr("global illumination model (path traced)");
        else if (const auto r = fromName<ReflectionModel>(w)) p.reflection = r, p.label = displayName(*r);
        panes.push_back(std::move(p));
    }
    return panes;
}

// The step's scene as the viewer opens it (its overrides applied), each pane rendered at the
// scene's aspect, `width` pixels across in all, side by side with a 6-pixel gap.
Image renderStep(const tour::Step& s, const TourPrintOptions& o) {
    SceneDocument doc;
    doc.openFile(s.scene);
    for (const std::string& set : s.set) doc.set(parseOverride(set));
    std::vector<PrintPane> panes;
    {
        const i18n::LanguageScope english(Language::English);
        panes = panesOf(s, doc);
    }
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

// What the panes are, left to right, in the page's language.
std::string paneLabels(const tour::Step& s) {
    if (s.split.empty()) return {};
    SceneDocument doc;
    doc.openFile(s.scene);
    for (const std::string& set : s.set) doc.set(parseOverride(set));
    std::string out;
    for (const PrintPane& p : panesOf(s, doc)) out += (out.empty() ? "" : " | ") + p.label;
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
    for (const tour::Step& s : t.steps) {
        try {
            if (!s.figure.empty()) {
                const bool known = std::any_of(manifest.figures.begin(), manifest.figures.end(), [&](const gallery::FigureSpec& f) {
                    return std::find(f.numbers.begin(), f.numbers.end(), s.figure) != f.numbers.end();
                });
                if (!known) throw InputError(trf("no gallery figure is numbered {}", s.figure));
            } else {
                SceneDocument doc;
                doc.openFile(s.scene);
                for (const std::string& set : s.set) doc.set(parseOverride(set));
                panesOf(s, doc);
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
            writePngAtomic(file, renderStep(s, o));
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
            else if (const std::string panes = paneLabels(s); !panes.empty())
                h << "<p class=\"panes\">" << esc(trf("left to right: {}", panes)) << "</p>\n";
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
