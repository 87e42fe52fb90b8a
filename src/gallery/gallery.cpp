// The chapter gallery: figures.json → rendered panels, plots and diagrams → one PNG per figure
// and language (and one per figure number where several share an image), gallery.json and a
// page per language (index.html, index.en.html). The panels of a figure are rendered once; its
// plots, diagrams and words are drawn again in each language, under an i18n::LanguageScope, so
// that every word of an image is in one language. The parts: figure.h.
#include <shadelab/gallery.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/export.h>
#include <shadelab/png.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

#include "gallery/figure.h"
#include <shadelab/i18n_format.h>
#include <shadelab/detail/shell_quote.h>

namespace shadelab {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace gallery;

namespace {

// A page's panels, plots and diagrams are this many times the manifest's size: at 20 px
// labels the smallest word a plot or a diagram draws (10 of the manifest's pixels) is 14 px.
constexpr double kPageScale = 1.4;
// The label sizes when --label-size does not give one: a page's, a slide's.
constexpr double kPageLabel = 20, kSlideLabel = 30;

// Text sizes and spacing of a figure's image, in pixels: a page's (the manifest's panel size
// times kPageScale, 20 px labels), or a slide's (the panels scaled to fill it, 30 px labels).
// The heading is 17/12 of the label, the figure number under a cell 10/12.
struct Layout {
    int margin = 22, gap = 16;
    double label = kPageLabel, number = kPageLabel * 10 / 12, heading = kPageLabel * 17 / 12;
    double caption = 0;  ///< the figure's caption under the heading, at this size; 0: none (the page shows it)
};

Layout layoutFor(const GalleryOptions& o) {
    Layout l;
    const bool slide = o.slideWidth > 0;
    l.label = o.labelSize > 0 ? o.labelSize : slide ? kSlideLabel : kPageLabel;
    l.number = l.label * 10.0 / 12.0;
    l.heading = l.label * 17.0 / 12.0;
    if (slide) {
        l.margin = static_cast<int>(std::lround(l.label * 1.9));
        l.gap = static_cast<int>(std::lround(l.label * 0.9));
        l.caption = l.label * 0.9;
    } else {
        l.margin = static_cast<int>(std::lround(l.label * 1.1));
        l.gap = static_cast<int>(std::lround(l.label * 0.8));
    }
    return l;
}

// How much larger than the default a --label-size sets the words: the plots' and diagrams'
// words (and lines) grow with the labels.
double wordScale(const GalleryOptions& o) {
    return o.labelSize > 0 ? o.labelSize / (o.slideWidth > 0 ? kSlideLabel : kPageLabel) : 1.0;
}

// Where a text may break: at spaces, but not inside a phrase of it that fits on a line of
// `width` at `size` (the parts between " · ", as "위치성 광원" or "마하 밴드 효과", each a
// term of the chapter), nor just before a " · ". No-break spaces hold a phrase together.
std::string keepPhrases(const std::string& text, double width, double size) {
    Canvas probe(10, 10, kPaper);
    const std::string sep = " \u00b7 ";
    std::string out;
    for (std::size_t at = 0;;) {
        const std::size_t next = text.find(sep, at);
        std::string part = text.substr(at, next == std::string::npos ? std::string::npos : next - at);
        if (probe.textWidth(escapeMarkup(part), size) <= width)
            for (std::size_t k; (k = part.find(' ')) != std::string::npos;) part.replace(k, 1, "\u00a0");
        out += part;
        if (next == std::string::npos) break;
        out += "\u00a0\u00b7 ";
        at = next + sep.size();
    }
    return out;
}

// "10-6" → "10-06": figure numbers in file names have two digits (fig10-06.png).
// "10-29" → "fig10-29"; several numbers → "fig10-29-31".
std::string fileStem(const std::vector<std::string>& numbers) {
    std::string stem = fmt::format("fig{}", padded(numbers.front()));
    if (numbers.size() > 1) {
        const std::string last = padded(numbers.back());
        stem += last.substr(last.find('-'));
    }
    return stem;
}

// "fig10-29-31" → "fig10-29-31.png", in Korean "fig10-29-31.ko.png" (as figureFileName).
std::string imageFile(const std::string& stem, Language language) {
    return fmt::format("{}{}.png", stem, language == Language::Korean ? ".ko" : "");
}

// The manifest's text in a language: its Korean where it has one, else its English.
const std::string& inLanguage(const std::string& en, const std::string& ko, Language language) {
    return language == Language::Korean && !ko.empty() ? ko : en;
}

std::string quoteArg(const std::string& s) { return detail::shellQuote(s); }

// A panel's letter in its file name: a, b, … z, then p26, p27, ….
std::string panelLetter(std::size_t i) { return i < 26 ? std::string(1, static_cast<char>('a' + i)) : fmt::format("p{}", i); }

bool isNumbered(const std::vector<std::string>& numbers) {
    return std::all_of(numbers.begin(), numbers.end(), isChapterNumber);
}

// The rendered panels of a figure, before anything is drawn on them: the expensive part, done
// once for every language.
struct Rendered {
    std::vector<Cell> cells;
    std::vector<Scene> scenes;
};

class Builder {
public:
    Builder(const GalleryOptions& o, const Manifest& m, std::vector<Language> languages)
        : o_(o), manifest_(m), base_(layoutFor(o)), layout_(base_), languages_(std::move(languages)) {
        renderer_ = makeRenderer(o.backend, {o.threads});
    }

    static const std::string& sceneOf(const FigureSpec& f, const PanelSpec& p) { return p.scene.empty() ? f.scene : p.scene; }
    fs::path sceneFile(const FigureSpec& f, const PanelSpec& p) const { return fs::path(o_.sceneDir) / sceneOf(f, p); }

    // Panel p's scene file with its --set overrides, then `extra`; an error in either is located
    // at the panel too (the manifest made the --set).
    static Scene loadPanelScene(const std::string& file, const PanelSpec& p, std::vector<SceneOverride>& sets,
                                std::vector<SceneOverride> extra = {}) {
        for (const auto& s : p.sets) sets.push_back(parseOverride(s));
        sets.insert(sets.end(), extra.begin(), extra.end());
        try {
            return loadSceneFile(file, sets);
        } catch (const InputError& e) {
            throw InputError(fmt::format("{}: {}: {}", p.where, p.path, e.what()));
        }
    }

    // Panel p at the panel's size: its scene file with its --set overrides, the panel size and
    // render.supersample (the manifest's "supersample"), rendered by --backend, the CPU reference
    // for a normals panel, the path tracer for a path-traced one. What panelCommand prints makes
    // the same bytes.
    Image renderPanel(const FigureSpec& f, const PanelSpec& p, Scene& scene) {
        const std::string file = sceneFile(f, p).string();
        std::vector<SceneOverride> sets;
        std::vector<SceneOverride> extra{{"image.width", std::to_string(f.panelW)}, {"image.height", std::to_string(f.panelH)}};
        if (p.supersample > 1) extra.push_back({"render.supersample", std::to_string(p.supersample)});
        scene = loadPanelScene(file, p, sets, extra);
        if (o_.warn) {
            for (const SceneWarning& w : checkScene(scene)) {
                // An object lit by light reflected from others (the path tracer's), or unlit on purpose.
                if (w.kind == SceneWarning::Kind::ObjectUnlit && (p.pathtrace || !p.unlit.empty())) continue;
                std::string path;
                const std::string at = locateInSceneFile(file, sets, w.paths, &path);
                // In the tool's language, as its other messages.
                o_.warn(trf("{0}: warning: {1}: {2} (figure {3}, panel \"{4}\", {5})", at, path, w.message, f.numbers.front(),
                            inLanguage(p.label, p.labelKo, i18n::language()), p.where));
            }
        }
        // The renderers `shadelab render` uses for the printed command: the normals view on the
        // CPU, the path tracer with the panel's paths (default seed and depth), else --backend's.
        if (p.normals || p.pathtrace) {
            RenderOptions ro;
            ro.threads = o_.threads;
            ro.output = p.normals ? Output::Normals : Output::Color;
            ro.samples = p.samples;
            return makeRenderer(p.pathtrace ? "pathtrace" : "cpu", ro)->render(scene);
        }
        return renderer_->render(scene);
    }

    // The command that renders panel p's bytes (its Cell's clean image) by itself, as the
    // gallery made them: the panel's size, its supersampling and --set overrides, and the
    // renderer (pathtrace with its paths, the normals view on the CPU, else --backend).
    std::string panelCommand(const FigureSpec& f, const PanelSpec& p) const {
        const std::string file = sceneFile(f, p).lexically_normal().string();
        std::string cmd = fmt::format("{} render {} -o panel.png --width {} --height {}", quoteArg(o_.program), quoteArg(file),
                                      f.panelW, f.panelH);
        if (p.supersample > 1) cmd += fmt::format(" --supersample {}", p.supersample);
        if (p.pathtrace) {
            cmd += fmt::format(" --backend pathtrace --samples {}", p.samples);  // the default seed and depth, as the gallery's
        } else if (p.normals) {
            cmd += " --output normals";
        } else if (o_.backend != "cpu") {
            cmd += " --backend " + quoteArg(o_.backend);
        }
        for (const auto& s : p.sets) cmd += " --set " + quoteArg(s);
        return cmd;
    }

    // A figure's rendered panels, in the manifest's order.
    Rendered renderPanels(const FigureSpec& f) {
        Rendered r;
        for (const PanelSpec& p : f.panels) {
            Cell c;
            c.figure = p.figure;
            c.clips = p.clips;
            if (p.normals) c.kind = "normals";
            r.scenes.emplace_back();
            c.image = renderPanel(f, p, r.scenes.back());
            c.clean = c.image;
            c.command = panelCommand(f, p);
            c.renderer = p.pathtrace ? "pathtrace" : p.normals ? "cpu" : o_.backend;
            r.cells.push_back(std::move(c));
        }
        return r;
    }

    // Every cell of a figure in the calling thread's language: its rendered panels with their
    // labels, then its plots and diagrams, which may draw on those panels.
    // (`scale`: the panels' size over the manifest's, for the pixels a plot names; `zoom`: how
    // much larger than the manifest's size plots and diagrams are drawn.)
    static std::vector<Cell> drawCells(const FigureSpec& f, Rendered& r, json& data, double scale, double zoom) {
        const Language language = i18n::language();
        std::vector<Cell> cells = r.cells;
        for (std::size_t i = 0; i < cells.size(); ++i) cells[i].label = inLanguage(f.panels[i].label, f.panels[i].labelKo, language);
        FigureContext fc{f, cells, r.scenes, data, scale, zoom};
        for (const json& plot : f.plots) addPlot(plot, fc);
        // In the chapter's order: the cells of each number together, the untagged ones last.
        auto rank = [&](const Cell& c) {
            const auto it = std::find(f.numbers.begin(), f.numbers.end(), c.figure);
            return it == f.numbers.end() ? f.numbers.size() : static_cast<std::size_t>(it - f.numbers.begin());
        };
        if (!f.listedOrder) std::stable_sort(cells.begin(), cells.end(), [&](const Cell& a, const Cell& b) { return rank(a) < rank(b); });
        return cells;
    }

    static std::string numberList(const std::vector<std::string>& numbers) {
        std::string nums;
        for (const auto& n : numbers) nums += (nums.empty() ? "" : ", ") + n;
        return nums;
    }

    // The title of an image of `numbers` of figure f in the calling thread's language: a number
    // of a group by its own, the group by the figure's.
    static std::string titleOf(const std::vector<std::string>& numbers, const FigureSpec& f) {
        const Language language = i18n::language();
        return numbers.size() == 1 ? numberTitle(f, numbers[0], language) : inLanguage(f.title, f.titleKo, language);
    }

    // The caption a slide shows under the heading, in the calling thread's language: none where
    // it says what the title says.
    std::string captionOf(const std::vector<std::string>& numbers, const FigureSpec& f) const {
        if (layout_.caption <= 0) return "";
        const std::string caption = inLanguage(f.captionEn, f.captionKo, i18n::language());
        return saysNoMore(caption, titleOf(numbers, f)) ? std::string() : caption;
    }

    // The heading of an image of `numbers` of figure f, as pango markup, for a line `width`
    // wide: "Figure 10-29   …", in Korean "그림 10-29   …", as the chapter captions its figures.
    // It breaks after the number and between the parts of the title, not inside a term.
    std::string heading(const std::vector<std::string>& numbers, const FigureSpec& f, double width) const {
        // (Formulas stay on one line: the canvas breaks no line at the spaces around "=".)
        const std::string title = escapeMarkup(keepPhrases(titleOf(numbers, f), width, layout_.heading));
        if (!isNumbered(numbers)) return fmt::format("<b>{}</b>", title);
        const std::string word = escapeMarkup(keepPhrases(trf("Figure {}", numberList(numbers)), width, layout_.heading));
        return title.empty() ? fmt::format("<b>{}</b>", word) : fmt::format("<b>{}</b>   {}", word, title);
    }

    // Where the cells start: under the heading (and on a slide the caption), for an image
    // `width` wide, in the calling thread's language; with --no-title, under the margin.
    int cellsTop(const std::vector<std::string>& numbers, const FigureSpec& f, int width) const {
        const Layout& l = layout_;
        if (!o_.title) return l.margin;
        Canvas probe(10, 10, kPaper);
        const double line = width - 2 * l.margin;
        double top = l.margin + std::ceil(probe.textHeight(heading(numbers, f, line), line, l.heading)) + l.heading * 0.6;
        if (const std::string caption = captionOf(numbers, f); !caption.empty())
            top += std::ceil(probe.textHeight(escapeMarkup(caption), line, l.caption)) + l.caption * 0.6;
        return static_cast<int>(top);
    }

    // A label as drawn under a cell `width` wide: its phrases kept together where they fit.
    std::string labelMarkup(const std::string& label, double width) const { return escapeMarkup(keepPhrases(label, width, layout_.label)); }

    // The room under a row of cells `width` wide: the tallest of their labels (a label that
    // wraps, a line of Korean; one line where there are none) and, where `withNumber`, the
    // figure number under it.
    int rowRoom(const std::vector<std::string>& labels, double width, bool withNumber) const {
        const Layout& l = layout_;
        Canvas probe(10, 10, kPaper);
        double tallest = labels.empty() ? probe.textHeight("Ag", -1, l.label) : 0;
        for (const std::string& label : labels) tallest = std::max(tallest, probe.textHeight(labelMarkup(label, width), width, l.label));
        double room = l.label * 0.25 + tallest;
        if (withNumber) room += l.label * 0.1 + probe.textHeight(escapeMarkup(trf("Figure {}", "10-00")), width, l.number);
        return static_cast<int>(std::ceil(room + l.label * 0.2));
    }

    // The height the labels of a row take, their top to their bottom.
    double labelsHeight(const std::vector<std::string>& labels, double width) const {
        Canvas probe(10, 10, kPaper);
        double tallest = 0;
        for (const std::string& label : labels) tallest = std::max(tallest, probe.textHeight(labelMarkup(label, width), width, layout_.label));
        return tallest;
    }

    // The labels of figure f's cells as the manifest gives them, in each language drawn, in the
    // order of the cells (for a slide's first fit: the plots' own labels are known once they
    // are drawn, and untagged cells go last).
    std::vector<std::vector<std::string>> manifestLabels(const FigureSpec& f) const {
        std::vector<std::vector<std::string>> all;
        for (const Language language : languages_) {
            std::vector<std::pair<std::size_t, std::string>> ranked;
            auto rank = [&](const std::string& n) {
                return static_cast<std::size_t>(std::find(f.numbers.begin(), f.numbers.end(), n) - f.numbers.begin());
            };
            for (const PanelSpec& p : f.panels) ranked.push_back({rank(p.figure), inLanguage(p.label, p.labelKo, language)});
            for (const json& plot : f.plots)
                if (const std::string label = inLanguage(plot.value("label", std::string()), plot.value("label_ko", std::string()), language);
                    !label.empty())
                    ranked.push_back({rank(plot.value("figure", std::string())), label});
            std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            std::vector<std::string> labels;
            for (auto& r : ranked) labels.push_back(std::move(r.second));
            all.push_back(std::move(labels));
        }
        return all;
    }

    // The labels of cells drawn, in each language.
    static std::vector<std::vector<std::string>> labelsOf(const std::vector<std::vector<Cell>>& cells) {
        std::vector<std::vector<std::string>> all;
        for (const auto& own : cells) {
            all.emplace_back();
            for (const Cell& c : own) all.back().push_back(c.label);
        }
        return all;
    }

    // A figure whose manifest gives no "panel" size: its first panel scene's aspect, 300 px on
    // the long side (so that a scene of another shape is not cropped).
    FigureSpec withPanelSize(const FigureSpec& f) const {
        if (f.panelGiven || f.panels.empty()) return f;
        const PanelSpec& p = f.panels.front();
        std::vector<SceneOverride> sets;
        const Scene scene = loadPanelScene(sceneFile(f, p).string(), p, sets);
        FigureSpec sized = f;
        const double w = scene.image.width, h = scene.image.height, side = 300;
        sized.panelW = static_cast<int>(std::lround(w >= h ? side : side * w / h));
        sized.panelH = static_cast<int>(std::lround(w >= h ? side * h / w : side));
        sized.panelW = std::clamp(sized.panelW, 16, 4096);
        sized.panelH = std::clamp(sized.panelH, 16, 4096);
        return sized;
    }

    // A page's figure: its panels kPageScale times the manifest's size.
    static FigureSpec pageSize(const FigureSpec& f) {
        FigureSpec sized = f;
        sized.panelW = static_cast<int>(std::lround(f.panelW * kPageScale));
        sized.panelH = static_cast<int>(std::lround(f.panelH * kPageScale));
        return sized;
    }

    // A slide: the largest panel size at which `count` cells of figure f (in its columns, at
    // the manifest's aspect ratio) fill it under its heading in every language drawn, with room
    // under each row for the tallest of `labels` at that width (a label that wraps, a line of
    // Korean).
    std::optional<FigureSpec> fittedToSlide(const FigureSpec& f, int count, const std::vector<std::vector<std::string>>& labels) const {
        const Layout& l = layout_;
        const int columns = std::max(1, std::min(f.columns, count)), rows = (count + columns - 1) / columns;
        int top = 0;
        for (const Language language : languages_) {
            i18n::LanguageScope scope(language);
            top = std::max(top, cellsTop(f.numbers, f, o_.slideWidth));
        }
        // A slide of one number: no number under the cells (the heading has it), but for --no-title.
        const bool withNumber = f.numbers.size() > 1 || !o_.title;
        const double aspect = static_cast<double>(f.panelH) / f.panelW;
        const double available = o_.slideHeight - top - l.margin / 2.0 - (rows - 1) * l.gap / 2.0;
        const std::vector<std::vector<std::string>> none(1);  // no labels: rows of one line each
        auto fits = [&](int w) {
            for (const auto& own : labels.empty() ? none : labels) {  // each language's cells, row by row
                double height = 0;
                for (int row = 0; row < rows; ++row) {
                    const auto first = std::min(own.size(), static_cast<std::size_t>(row * columns));
                    const auto last = std::min(own.size(), static_cast<std::size_t>((row + 1) * columns));
                    height += static_cast<int>(w * aspect) + rowRoom({own.begin() + first, own.begin() + last}, w, withNumber);
                }
                if (height > available) return false;
            }
            return true;
        };
        // The widest panels the slide's width allows, narrowed until the rows fit its height:
        // in steps of 2 %, then to the pixel. (Narrower panels are shorter but their labels
        // wrap onto more lines, so the widths that fit need not reach down to the narrowest.)
        const int widest = static_cast<int>((o_.slideWidth - 2.0 * l.margin - (columns - 1) * l.gap) / columns);
        int lo = widest, hi = widest;
        while (lo >= 16 && !fits(lo)) hi = lo, lo = std::min(lo - 1, static_cast<int>(lo * 0.98));
        if (lo < 16) return std::nullopt;
        while (lo + 1 < hi) {  // lo fits, hi does not (or is the widest, which lo is then)
            const int mid = (lo + hi) / 2;
            if (fits(mid)) lo = mid;
            else hi = mid;
        }
        FigureSpec sized = f;
        sized.panelW = lo;
        sized.panelH = static_cast<int>(lo * aspect);
        return sized;
    }

    // A slide's panel size, as fittedToSlide. Where long labels, wrapped at the slide's label
    // size, would shrink the panels to under three quarters of what one line each would leave
    // them, the labels are set smaller (down to 60 %) for this figure's images: of the sizes
    // tried, the first that leaves the panels that much, else the one that leaves them most.
    FigureSpec fitSlide(const FigureSpec& f, int count, const std::vector<std::vector<std::string>>& labels) {
        layout_.label = base_.label;
        layout_.number = base_.number;
        const std::optional<FigureSpec> oneLine = fittedToSlide(f, count, {});
        std::optional<FigureSpec> best;
        double bestScale = 1.0;
        for (const double scale : {1.0, 0.9, 0.8, 0.7, 0.6}) {
            layout_.label = base_.label * scale;
            layout_.number = base_.number * scale;
            const std::optional<FigureSpec> fitted = fittedToSlide(f, count, labels);
            if (!fitted) continue;
            if (oneLine && fitted->panelW >= oneLine->panelW * 3 / 4) return *fitted;
            if (!best || fitted->panelW > best->panelW) best = fitted, bestScale = scale;
        }
        if (!best)
            throw InputError(trf("--slide {0}x{1}: figure {2} has {3} cells, too many for the slide at labels of {4} px "
                                 "(fewer \"columns\", a larger slide or a smaller --label-size)",
                                 o_.slideWidth, o_.slideHeight, f.numbers.front(), count, base_.label));
        layout_.label = base_.label * bestScale;
        layout_.number = base_.number * bestScale;
        return *best;
    }

    // Lays cells out under the figure's number and title, in the calling thread's language;
    // returns the image and fills `data` with where each cell went and every text drawn.
    Image compose(const std::vector<std::string>& numbers, const FigureSpec& f, std::vector<Cell> cells, json& data) const {
        const Layout& l = layout_;
        const int W = f.panelW, H = f.panelH;
        const int columns = std::min<int>(f.columns, static_cast<int>(cells.size()));
        const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
        const int gridW = columns * W + (columns - 1) * l.gap;
        const bool slide = o_.slideWidth > 0;
        const int width = slide ? o_.slideWidth : 2 * l.margin + gridW;
        const std::string head = heading(numbers, f, width - 2 * l.margin), caption = captionOf(numbers, f);
        const int top = cellsTop(numbers, f, width);
        // Each cell's number under it where the image has several, or no heading to say it: an
        // image of one number says it once, in its heading.
        const bool numberUnder = isNumbered(numbers) && (numbers.size() > 1 || !o_.title);
        // Each row as tall as its tallest label needs: a label that wraps, or a line of Korean.
        std::vector<int> room(static_cast<std::size_t>(rows), 0);
        std::vector<double> labelsH(static_cast<std::size_t>(rows), 0);
        for (int row = 0; row < rows; ++row) {
            std::vector<std::string> labels;
            for (int i = row * columns; i < std::min<int>((row + 1) * columns, static_cast<int>(cells.size())); ++i)
                labels.push_back(cells[static_cast<std::size_t>(i)].label);
            room[static_cast<std::size_t>(row)] = rowRoom(labels, W, numberUnder);
            labelsH[static_cast<std::size_t>(row)] = labelsHeight(labels, W);
        }
        int gridH = (rows - 1) * l.gap / 2;
        for (int r : room) gridH += H + r;
        const int height = slide ? o_.slideHeight : top + gridH + l.margin / 2;
        // On a slide the grid is centred in the room left under the heading.
        const int x0 = slide ? (width - gridW) / 2 : l.margin;
        const int y0 = slide ? top + std::max(0, (height - l.margin / 2 - top - gridH) / 2) : top;
        const std::string nums = numberList(numbers);
        Canvas cv(width, height, kPaper);
        if (o_.title) cv.text(head, l.margin, l.margin, width - 2 * l.margin, l.heading, kInk);
        if (o_.title && !caption.empty()) {
            Canvas probe(10, 10, kPaper);
            const double y = l.margin + std::ceil(probe.textHeight(head, width - 2 * l.margin, l.heading)) + l.heading * 0.6;
            cv.text(escapeMarkup(caption), l.margin, y, width - 2 * l.margin, l.caption, kMuted);
        }
        json panels = json::array();
        std::set<std::string> fonts;
        std::vector<std::string> texts;
        int rowY = y0;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
            if (i > 0 && col == 0) rowY += H + room[static_cast<std::size_t>(row - 1)] + l.gap / 2;
            Cell& c = cells[i];
            // A short last row is centred under the full ones (a lone cell at the left looks left over).
            const int inRow = std::min<int>(columns, static_cast<int>(cells.size()) - row * columns);
            c.x = x0 + (columns - inRow) * (W + l.gap) / 2 + col * (W + l.gap);
            c.y = rowY;
            cv.image(c.image, c.x, c.y);
            cv.rect(c.x - 0.5, c.y - 0.5, W + 1, H + 1, Rgb(0.8f), false);
            const double labelY = c.y + H + l.label * 0.25;
            cv.text(labelMarkup(c.label, W), c.x, labelY, W, l.label, kInk, Align::Center);
            // The figure number under every cell: its own, or the figure's.
            const std::string number = !c.figure.empty() ? c.figure : nums;
            // (On a slide of one number that is the heading's: left out.)
            if (numberUnder)
                cv.text(escapeMarkup(trf("Figure {}", number)), c.x, labelY + labelsH[static_cast<std::size_t>(row)] + l.label * 0.1, W,
                        l.number, kMuted, Align::Center);
            json p = {{"label", c.label}, {"kind", c.kind},    {"rect", {c.x, c.y, W, H}},
                      {"figure", c.figure}, {"alt", c.alt},    {"label_at", {c.x, labelY, W, l.label}}};
            if (numberUnder) p["number_at"] = {c.x, labelY + labelsH[static_cast<std::size_t>(row)] + l.label * 0.1, W, l.number};
            if (!c.command.empty()) p["command"] = c.command;
            if (!c.clips.empty()) p["clips"] = c.clips;
            if (!c.renderer.empty()) p["renderer"] = c.renderer;
            if (!c.marks.empty()) p["marks"] = c.marks;
            panels.push_back(p);
            texts.insert(texts.end(), c.texts.begin(), c.texts.end());
            fonts.insert(c.fonts.begin(), c.fonts.end());
        }
        // What the image says: its own words (heading, caption, labels, numbers), then its cells'.
        texts.insert(texts.begin(), cv.texts().begin(), cv.texts().end());
        fonts.insert(cv.fonts().begin(), cv.fonts().end());
        data["panels"] = panels;
        data["width"] = width;
        data["height"] = height;
        data["texts"] = texts;
        data["fonts"] = fonts;
        return cv.toImage();
    }

    void writeImage(const std::string& file, const Image& img, GalleryResult& result) const {
        if (o_.images) {
            o_.images(file, img);
            return;
        }
        writePngAtomic((fs::path(o_.outDir) / file).string(), img);
        result.files.push_back(file);
    }

    // One figure's images in the calling thread's language, from its cells in that language:
    // the figure's, and where several numbers share it, each number's own. Returns its record
    // for gallery.json ("images" of the language).
    json writeFigure(const FigureSpec& f, const std::vector<Cell>& cells, GalleryResult& result) const {
        const Language language = i18n::language();
        json data;
        const Image img = compose(f.numbers, f, cells, data);
        const std::string file = imageFile(fileStem(f.numbers), language);
        writeImage(file, img, result);
        json record = {{"file", file},           {"width", data["width"]}, {"height", data["height"]},
                       {"panels", data["panels"]}, {"texts", data["texts"]}, {"fonts", data["fonts"]}};
        // Figures that share an image are also written singly, each with its own cells.
        json singles = json::array();
        if (f.numbers.size() > 1)
            for (const std::string& n : f.numbers) {
                // Its own cells and the untagged ones, which belong to every number.
                std::vector<Cell> own;
                bool any = false;
                for (const Cell& c : cells)
                    if (c.figure == n || c.figure.empty()) {
                        own.push_back(c);
                        any |= c.figure == n;
                    }
                const std::string sf = figureFileName(n, language);
                if (!any) {  // nothing of its own: the shared image stands for it
                    writeImage(sf, img, result);
                    singles.push_back({{"number", n}, {"file", sf}, {"shared", true}, {"width", data["width"]}, {"height", data["height"]},
                                       {"texts", data["texts"]}});
                    continue;
                }
                json sd;
                const Image single = compose({n}, f, own, sd);
                writeImage(sf, single, result);
                singles.push_back({{"number", n},          {"file", sf},           {"width", sd["width"]}, {"height", sd["height"]},
                                   {"panels", sd["panels"]}, {"texts", sd["texts"]}, {"fonts", sd["fonts"]}});
            }
        record["singles"] = singles;
        return record;
    }

    // The OpenGL program behind the figure, in the calling thread's language (its comments): its
    // first lit panel a GL program can draw, fixed-function where GL 1.x can, else GLSL, as
    // code/<stem>.c (code/<stem>.ko.c in Korean). Null where no panel can be drawn by GL (a
    // path-traced or normals panel alone, a texture) or nothing is written.
    json writeProgram(const FigureSpec& f, const Rendered& r, const std::string& stem, GalleryResult& result) const {
        if (o_.images) return nullptr;
        // The first panel with a light (a figure may open on its dark "lights off" panel), else the first.
        std::vector<std::size_t> order(std::min(f.panels.size(), r.scenes.size()));
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        auto lit = [&](std::size_t i) {
            for (const PunctualLight& l : expandLights(r.scenes[i].lights))
                if (l.color.ia != Rgb(0.0f) || l.color.id != Rgb(0.0f) || l.color.is != Rgb(0.0f)) return true;
            return false;
        };
        std::stable_partition(order.begin(), order.end(), lit);
        for (const std::size_t i : order) {
            const PanelSpec& p = f.panels[i];
            if (p.pathtrace || p.normals) continue;
            const Scene& scene = r.scenes[i];
            ExportKind kind = ExportKind::Fixed;
            if (!exportProblem(scene, kind).empty()) kind = ExportKind::Glsl;
            if (!exportProblem(scene, kind).empty()) continue;
            // The panel as `shadelab export --figure N --panel K` names it: K counts the panels of its number.
            const std::string number = p.figure.empty() ? f.numbers.front() : p.figure;
            const bool tagged = std::any_of(f.panels.begin(), f.panels.end(), [&](const PanelSpec& q) { return q.figure == number; });
            int k = 0;
            for (std::size_t j = 0; j <= i; ++j)
                if (!tagged || f.panels[j].figure == number || f.panels[j].figure.empty()) ++k;
            const bool korean = i18n::language() == Language::Korean;
            const std::string file = stem + (korean ? ".ko.c" : ".c");
            ExportOptions eo;
            eo.kind = kind;
            eo.fileName = file;
            // Said as `export --figure` says it (its options in its order), at the size the page drew the panel.
            eo.source = trf("figure {}, panel {} (\"{}\"): {}", number, k, inLanguage(p.label, p.labelKo, i18n::language()),
                            sceneFile(f, p).lexically_normal().string());
            for (const std::string& set : p.sets) eo.source += " --set " + quoteArg(set);
            eo.command = fmt::format("shadelab export --figure {} --panel {}{}{} --width {} --height {} --language {} -o {}", quoteArg(number),
                                     k, o_.commandArgs.find("--scenes") != std::string::npos ? " --scenes " + quoteArg(o_.sceneDir) : "",
                                     kind == ExportKind::Glsl ? " --glsl" : "",
                                     scene.image.width, scene.image.height, i18n::languageCode(i18n::language()), file);
            fs::create_directories(fs::path(o_.outDir) / "code");
            writeFileAtomic((fs::path(o_.outDir) / "code" / file).string(), exportProgram(scene, eo));
            result.files.push_back("code/" + file);
            return {{"file", "code/" + file}, {"panel", i}, {"label", inLanguage(p.label, p.labelKo, i18n::language())},
                    {"kind", kind == ExportKind::Glsl ? "glsl" : "gl-fixed"}};
        }
        return nullptr;
    }

    // A text no installed font can draw fails its figure, naming the text and the image.
    [[noreturn]] static void missingGlyphs(const FigureSpec& f, const MissingGlyphs& e) {
        throw IoError(trf("figure {0} ({1} image): no installed font has {2} of the characters of \"{3}\"; the Korean images need a "
                          "font with Hangul, such as Noto Sans CJK KR (Debian: fonts-noto-cjk), or draw the English alone with "
                          "--language en",
                          f.numbers.front(), i18n::languageCode(i18n::language()), e.count(), e.text()));
    }

    GalleryResult run(const std::vector<FigureSpec>& figures) {
        GalleryResult result;
        if (!o_.images) fs::create_directories(o_.outDir);
        json list = json::array();
        int done = 0;
        const bool slide = o_.slideWidth > 0;
        for (const FigureSpec& spec : figures) {
            const std::string stem = fileStem(spec.numbers);
            if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), stem, inLanguage(spec.title, spec.titleKo, i18n::language()));
            json entry = {{"numbers", spec.numbers},      {"section", spec.section},      {"title", spec.title},
                          {"title_ko", spec.titleKo},     {"caption_en", spec.captionEn}, {"caption_ko", spec.captionKo},
                          {"explain", spec.explain},      {"explain_ko", spec.explainKo},
                          {"scene", spec.scene.empty() ? std::string() : (fs::path(o_.sceneDir) / spec.scene).lexically_normal().string()}};
            if (!spec.titlesEn.empty()) entry["titles_en"] = spec.titlesEn;
            if (!spec.titlesKo.empty()) entry["titles_ko"] = spec.titlesKo;
            // The panels are rendered once, at the size that fits every language's heading and
            // labels on a slide. The cells a figure makes are its panels and its plots' (none for
            // an overlay), its labels mostly the manifest's; where the plots make others, or
            // labels that need more room, it is fitted and rendered again.
            layout_ = base_;
            const FigureSpec sized = withPanelSize(spec);
            FigureSpec f = slide ? sized : pageSize(sized);
            Rendered rendered;
            std::vector<std::vector<Cell>> cells(languages_.size());
            std::vector<json> data(languages_.size());
            int count = static_cast<int>(spec.panels.size());
            for (const json& plot : spec.plots) {
                const std::string kind = plot.at("kind");  // overlays draw on the panels; "channels" makes three
                count += kind == "emitters" || kind == "contours" || kind == "wireframe" ? 0 : kind == "channels" ? 3 : 1;
            }
            std::vector<std::vector<std::string>> labels = manifestLabels(spec);
            for (int pass = 0; pass < 2; ++pass) {
                if (slide) f = fitSlide(sized, count, labels);
                rendered = renderPanels(f);
                for (std::size_t k = 0; k < languages_.size(); ++k) {
                    i18n::LanguageScope scope(languages_[k]);
                    data[k] = json::object();
                    try {
                        const double scale = static_cast<double>(f.panelW) / sized.panelW;
                        cells[k] = drawCells(f, rendered, data[k], scale, scale * wordScale(o_));
                    } catch (const MissingGlyphs& e) {
                        missingGlyphs(f, e);
                    }
                }
                if (!slide) break;
                const std::vector<std::vector<std::string>> drawn = labelsOf(cells);
                const int n = static_cast<int>(cells[0].size());
                if (n == count) {  // the same cells: fitted again with their labels, at the label size found
                    const std::optional<FigureSpec> again = fittedToSlide(sized, n, drawn);
                    if (again && again->panelW == f.panelW) break;
                }
                count = n;
                labels = drawn;
            }
            // Each panel as rendered, with the command that renders the same bytes.
            json renders = json::array();
            for (std::size_t i = 0; i < rendered.cells.size(); ++i) {
                json pr = {{"index", i}, {"label", f.panels[i].label}, {"command", rendered.cells[i].command}};
                if (o_.panels) {
                    const std::string file = fmt::format("panels/{}-{}.png", stem, panelLetter(i));
                    if (!o_.images) fs::create_directories(fs::path(o_.outDir) / "panels");
                    writeImage(file, rendered.cells[i].clean, result);
                    pr["file"] = file;
                }
                renders.push_back(pr);
            }
            entry["panel_renders"] = renders;
            json images = json::object();
            for (std::size_t k = 0; k < languages_.size(); ++k) {
                i18n::LanguageScope scope(languages_[k]);
                try {
                    images[i18n::languageCode(languages_[k])] = writeFigure(f, cells[k], result);
                } catch (const MissingGlyphs& e) {
                    missingGlyphs(f, e);
                }
                if (json program = writeProgram(f, rendered, stem, result); !program.is_null())
                    images[i18n::languageCode(languages_[k])]["program"] = program;
            }
            // The English images where they are drawn (else the one language's) stand for the
            // figure as before: "file", "data" (with what the plots measured), "singles".
            const auto english = std::find(languages_.begin(), languages_.end(), Language::English);
            const std::size_t main = english == languages_.end() ? 0 : static_cast<std::size_t>(english - languages_.begin());
            const json& first = images[i18n::languageCode(languages_[main])];
            json d = data[main];
            d["panels"] = first["panels"];
            d["width"] = first["width"];
            d["height"] = first["height"];
            entry["file"] = first["file"];
            entry["data"] = d;
            entry["singles"] = first["singles"];
            entry["images"] = images;
            entry["command"] = fmt::format("{} gallery -o {}{} --only {}", quoteArg(o_.program), quoteArg(o_.outDir), o_.commandArgs,
                                           quoteArg(f.numbers.front()));
            list.push_back(entry);
            ++done;
        }
        if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), "", "");
        // A page per language, the first (Korean where it is drawn) index.html.
        json pages = json::object(), codes = json::array();
        for (std::size_t k = 0; k < languages_.size(); ++k) {
            pages[i18n::languageCode(languages_[k])] = k == 0 ? "index.html" : fmt::format("index.{}.html", i18n::languageCode(languages_[k]));
            codes.push_back(i18n::languageCode(languages_[k]));
        }
        writeText("gallery.json", json({{"backend", o_.backend}, {"languages", codes}, {"pages", pages}, {"figures", list}}).dump(1));
        result.files.push_back("gallery.json");
        PageInfo page;
        page.title = manifest_.title;
        page.titleKo = manifest_.titleKo;
        page.sceneDir = o_.sceneDir;
        page.command = fmt::format("{} gallery -o {}{}", quoteArg(o_.program), quoteArg(o_.outDir), o_.commandArgs);
        page.backend = o_.backend;
        page.absent = manifest_.absent;
        for (std::size_t k = 0; k < languages_.size(); ++k) {
            page.language = languages_[k];
            page.pages.clear();
            for (const Language other : languages_) page.pages.push_back({other, pages[i18n::languageCode(other)].get<std::string>()});
            const std::string name = pages[i18n::languageCode(languages_[k])];
            writeText(name, pageHtml(list, manifest_.sections, page));
            result.files.push_back(name);
        }
        return result;
    }

    void writeText(const std::string& name, const std::string& text) const {
        if (!o_.images) writeFileAtomic((fs::path(o_.outDir) / name).string(), text);
    }

private:
    const GalleryOptions& o_;
    const Manifest& manifest_;
    Layout base_;    ///< the run's sizes
    Layout layout_;  ///< the figure's: on a slide its labels may be smaller (fitSlide)
    std::vector<Language> languages_;  ///< in the pages' order: Korean first where it is drawn
    std::unique_ptr<Renderer> renderer_;
};

}  // namespace

GalleryResult makeGallery(const GalleryOptions& options) {
    const Manifest manifest = readManifest((fs::path(options.sceneDir) / "figures.json").string());
    std::vector<FigureSpec> figures = manifest.figures;
    if (!options.only.empty()) {
        std::set<std::string> known;
        for (const auto& f : figures) known.insert(f.numbers.begin(), f.numbers.end());
        for (const auto& n : options.only)
            if (!known.count(n)) {
                std::string list;
                for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
                throw InputError(trf("--only {0}: there is no figure {0}; the gallery has {1}", n, list));
            }
        std::vector<FigureSpec> kept;
        for (const auto& f : figures)
            if (std::any_of(f.numbers.begin(), f.numbers.end(), [&](const std::string& n) {
                    return std::find(options.only.begin(), options.only.end(), n) != options.only.end();
                }))
                kept.push_back(f);
        figures.swap(kept);
    }
    // The languages asked for, else English and, where the manifest has Korean, Korean; the
    // pages' order: Korean first, the chapter's language.
    std::vector<Language> languages = options.languages;
    if (languages.empty()) {
        languages.push_back(Language::English);
        if (manifest.korean) languages.push_back(Language::Korean);
    }
    std::vector<Language> ordered;
    for (const Language l : {Language::Korean, Language::English})
        if (std::find(languages.begin(), languages.end(), l) != languages.end()) ordered.push_back(l);
    // The Korean images need a font with Hangul: found now, before anything is rendered. Asked
    // for, they fail without one; drawn by default, they are left out with a warning (an English
    // gallery, or the viewer's drawing, on a machine without a Korean font).
    const char* hangul = "\uac00\ub098\ub2e4 \uad11\uc6d0";  // a sample of Hangul syllables
    if (std::find(ordered.begin(), ordered.end(), Language::Korean) != ordered.end() && unknownGlyphs(hangul) > 0) {
        if (!options.languages.empty())
            throw IoError(tr("no installed font has Hangul, which the Korean images need: install one, such as Noto Sans CJK KR "
                             "(Debian: fonts-noto-cjk), or draw the English alone with --language en"));
        if (options.warn)
            options.warn(tr("warning: no installed font has Hangul: the Korean images and page are left out; install one, such as "
                            "Noto Sans CJK KR (Debian: fonts-noto-cjk)"));
        ordered = {Language::English};
    }
    Builder b(options, manifest, ordered);
    return b.run(figures);
}

Image drawFigure(const GalleryOptions& options, const std::string& number, Language language) {
    GalleryOptions o = options;
    o.only = {number};
    o.panels = false;
    o.progress = nullptr;
    std::optional<Image> drawn;
    for (const Language l : {language, Language::English}) {
        const std::string want = figureFileName(number, l);
        o.languages = {l};
        o.images = [&](const std::string& file, const Image& img) {
            if (file == want) drawn = img;
        };
        makeGallery(o);
        if (drawn) return *drawn;
    }
    throw IoError(trf("figure {}: the gallery drew no image of it", number));
}

std::vector<FigurePanel> figurePanels(const std::string& sceneDir, const std::string& number,
                                      const std::vector<SceneOverride>& extraSets) {
    const Manifest manifest = readManifest((fs::path(sceneDir) / "figures.json").string());
    const std::vector<FigureNumber> numbers = figureNumbers(manifest);
    const auto it = std::find_if(numbers.begin(), numbers.end(), [&](const FigureNumber& n) { return n.number == number; });
    if (it == numbers.end()) {
        std::string known;
        for (const FigureNumber& n : numbers) known += (known.empty() ? "" : ", ") + n.number;
        throw InputError(trf("figure {}: the gallery has no such figure (it has {})", number, known));
    }
    if (it->panels.empty()) throw InputError(trf("figure {} is a drawing of the gallery: it has no scene", number));
    std::vector<FigurePanel> out;
    for (const PanelSpec* p : it->panels) {
        FigurePanel fp;
        const FigureSpec& f = *it->figure;
        fp.sceneFile = (fs::path(sceneDir) / Builder::sceneOf(f, *p)).lexically_normal().string();
        fp.label = inLanguage(p->label, p->labelKo, i18n::language());
        fp.sets = p->sets;
        fp.pathtraced = p->pathtrace;
        fp.normals = p->normals;
        std::vector<SceneOverride> sets;
        std::vector<SceneOverride> extra{{"image.width", std::to_string(f.panelW)}, {"image.height", std::to_string(f.panelH)}};
        if (p->supersample > 1) extra.push_back({"render.supersample", std::to_string(p->supersample)});
        extra.insert(extra.end(), extraSets.begin(), extraSets.end());
        fp.scene = Builder::loadPanelScene(fp.sceneFile, *p, sets, extra);
        out.push_back(std::move(fp));
    }
    return out;
}

}  // namespace shadelab
