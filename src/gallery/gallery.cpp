// The chapter gallery: figures.json → rendered panels, plots and diagrams → one PNG per figure
// (and one per figure number where several share an image), gallery.json and index.html.
// The parts: figure.h.
#include <shadelab/gallery.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/pathtrace.h>
#include <shadelab/png.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

#include "gallery/figure.h"
#include "util/shell_quote.h"

namespace shadelab {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace gallery;

namespace {

// Text sizes and spacing of a figure's image, in pixels: a page's (the manifest's panel size,
// 12 px labels), or a slide's (the panels scaled to fill it, 30 px labels).
struct Layout {
    int margin = 16, gap = 12;
    double label = 12, number = 10, heading = 17;
    double caption = 0;  ///< the figure's caption under the heading, at this size; 0: none (the page shows it)
    // Room under a cell for its label and, under that, its figure number.
    int labelRoom(bool withNumber = true) const { return static_cast<int>(std::ceil(label * 1.65 + (withNumber ? number * 1.8 : 0.0))); }
};

Layout layoutFor(const GalleryOptions& o) {
    Layout l;
    const bool slide = o.slideWidth > 0;
    l.label = o.labelSize > 0 ? o.labelSize : slide ? 30 : 12;
    l.number = l.label * 10.0 / 12.0;
    l.heading = l.label * 17.0 / 12.0;
    if (slide) {
        l.margin = static_cast<int>(std::lround(l.label * 1.9));
        l.gap = static_cast<int>(std::lround(l.label * 0.9));
        l.caption = l.label * 0.9;
    }
    return l;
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

std::string quoteArg(const std::string& s) { return detail::shellQuote(s); }

// Each pixel the mean of an n × n block (in the encoded values: a display filter, not lighting).
Image downsample(const Image& big, int n) {
    Image out(big.width / n, big.height / n);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 3; ++c) {
                int sum = 0;
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) sum += big.pixel(x * n + i, y * n + j)[c];
                out.pixel(x, y)[c] = static_cast<std::uint8_t>((sum + n * n / 2) / (n * n));
            }
    return out;
}

// Korean breaks lines between words, not inside them: a word joiner (U+2060) between the
// syllables of each word keeps pango from splitting "광원" into "광" and "원".
std::string keepAll(const std::string& s) {
    std::string out;
    bool prevHangul = false;
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
        const bool hangul = n == 3 && c == 0xEA ? static_cast<unsigned char>(s[i + 1]) >= 0xB0 : n == 3 && c >= 0xEB && c <= 0xED;
        if (hangul && prevHangul) out += "\u2060";
        out.append(s, i, n);
        prevHangul = hangul;
        i += n;
    }
    return out;
}

bool isNumbered(const std::vector<std::string>& numbers) {
    return std::all_of(numbers.begin(), numbers.end(), isChapterNumber);
}

class Builder {
public:
    Builder(const GalleryOptions& o, const Manifest& m) : o_(o), manifest_(m), layout_(layoutFor(o)) {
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

    Image renderPanel(const FigureSpec& f, const PanelSpec& p, Scene& scene) {
        const std::string file = sceneFile(f, p).string();
        std::vector<SceneOverride> sets;
        scene = loadPanelScene(file, p, sets,
                               {{"image.width", std::to_string(f.panelW * p.supersample)},
                                {"image.height", std::to_string(f.panelH * p.supersample)}});
        if (o_.warn) {
            for (const SceneWarning& w : checkScene(scene)) {
                // An object lit by light reflected from others (the path tracer's), or unlit on purpose.
                if (w.kind == SceneWarning::Kind::ObjectUnlit && (p.pathtrace || !p.unlit.empty())) continue;
                std::string path;
                const std::string at = locateInSceneFile(file, sets, w.paths, &path);
                o_.warn(fmt::format("{}: warning: {}: {} (figure {}, panel \"{}\", {})", at, path, w.message, f.numbers.front(), p.label,
                                    p.where));
            }
        }
        if (p.supersample > 1) {
            const Image big = renderer_->render(scene);
            scene.image.width = f.panelW;
            scene.image.height = f.panelH;
            return downsample(big, p.supersample);
        }
        if (p.normals) {
            RenderOptions ro;
            ro.threads = o_.threads;
            ro.output = Output::Normals;
            return renderCpu(scene, ro);  // the normals view is the CPU reference's
        }
        if (p.pathtrace) {
            PathTraceSettings ps;
            ps.samples = p.samples;
            ps.threads = o_.threads;
            return encodeImage(pathTrace(scene, ps), scene.render.encoding);
        }
        return renderer_->render(scene);
    }

    std::string panelCommand(const FigureSpec& f, const PanelSpec& p) const {
        const std::string file = sceneFile(f, p).lexically_normal().string();
        std::string cmd = fmt::format("{} render {} -o panel.png --width {} --height {}", quoteArg(o_.program), quoteArg(file),
                                      f.panelW * p.supersample,
                                      f.panelH * p.supersample);
        if (p.pathtrace) cmd += fmt::format(" --backend pathtrace --samples {}", p.samples);
        for (const auto& s : p.sets) cmd += " --set " + quoteArg(s);
        if (p.supersample > 1) cmd += fmt::format("   # shown {}× smaller, each pixel the mean of {} × {}", p.supersample, p.supersample, p.supersample);
        return cmd;
    }

    // Every cell of a figure: its rendered panels (in the manifest's order), then its plots and
    // diagrams, which may draw on those panels.
    std::vector<Cell> figureCells(const FigureSpec& f, json& data) {
        std::vector<Cell> cells;
        std::vector<Scene> scenes;
        for (const PanelSpec& p : f.panels) {
            Cell c;
            c.label = p.label;
            c.figure = p.figure;
            c.clips = p.clips;
            if (p.normals) c.kind = "normals";
            scenes.emplace_back();
            c.image = renderPanel(f, p, scenes.back());
            c.clean = c.image;
            c.command = panelCommand(f, p);
            cells.push_back(std::move(c));
        }
        FigureContext fc{f, cells, scenes, data};
        for (const json& plot : f.plots) addPlot(plot, fc);
        // In the chapter's order: the cells of each number together, the untagged ones last.
        auto rank = [&](const Cell& c) {
            const auto it = std::find(f.numbers.begin(), f.numbers.end(), c.figure);
            return it == f.numbers.end() ? f.numbers.size() : static_cast<std::size_t>(it - f.numbers.begin());
        };
        std::stable_sort(cells.begin(), cells.end(), [&](const Cell& a, const Cell& b) { return rank(a) < rank(b); });
        return cells;
    }

    // The chapter's own caption of one number of a group: its part of caption_ko, which lists
    // them in order, separated by " · ".
    static std::string ownCaption(const FigureSpec& f, const std::string& number) {
        std::vector<std::string> parts;
        const std::string sep = " · ";
        std::size_t at = 0;
        for (std::size_t next; (next = f.captionKo.find(sep, at)) != std::string::npos; at = next + sep.size())
            parts.push_back(f.captionKo.substr(at, next - at));
        parts.push_back(f.captionKo.substr(at));
        const auto i = std::find(f.numbers.begin(), f.numbers.end(), number) - f.numbers.begin();
        return parts.size() == f.numbers.size() ? parts[static_cast<std::size_t>(i)] : f.titleKo;
    }

    static std::string numberList(const std::vector<std::string>& numbers) {
        std::string nums;
        for (const auto& n : numbers) nums += (nums.empty() ? "" : ", ") + n;
        return nums;
    }

    // "Figure 7-1", or "그림 10-29 · Figure 10-29" where the manifest has Korean.
    std::string figureWord(const std::string& nums) const {
        return manifest_.korean ? fmt::format("그림 {} · Figure {}", nums, nums) : fmt::format("Figure {}", nums);
    }

    // The heading of an image of `numbers` of figure f, as pango markup.
    std::string heading(const std::vector<std::string>& numbers, const FigureSpec& f) const {
        const std::string nums = numberList(numbers);
        const bool single = numbers.size() == 1 && f.numbers.size() > 1;
        const std::string ko = single ? ownCaption(f, numbers[0]) : f.titleKo;
        std::string en = f.title;
        if (single && !f.titlesEn.empty())
            en = f.titlesEn[static_cast<std::size_t>(std::find(f.numbers.begin(), f.numbers.end(), numbers[0]) - f.numbers.begin())];
        // Formulas stay on one line: no break at the spaces around "=".
        std::string enKept = escapeMarkup(en);
        for (std::size_t at; (at = enKept.find(" = ")) != std::string::npos;) enKept.replace(at, 3, "\u00a0=\u00a0");
        const std::string title = ko.empty() || !manifest_.korean ? enKept : keepAll(escapeMarkup(ko)) + " · " + enKept;
        if (!isNumbered(numbers)) return fmt::format("<b>{}</b>", title);
        const std::string word = escapeMarkup(figureWord(nums));
        return title.empty() ? fmt::format("<b>{}</b>", word) : fmt::format("<b>{}</b>   {}", word, title);
    }

    // Where the cells start: under the heading (and on a slide the caption), for an image
    // `width` wide.
    int cellsTop(const std::string& head, const FigureSpec& f, int width) const {
        const Layout& l = layout_;
        Canvas probe(10, 10, kPaper);
        double top = l.margin + std::ceil(probe.textHeight(head, width - 2 * l.margin, l.heading)) + l.heading * 0.6;
        if (l.caption > 0 && !f.captionEn.empty())
            top += std::ceil(probe.textHeight(escapeMarkup(f.captionEn), width - 2 * l.margin, l.caption)) + l.caption * 0.6;
        return static_cast<int>(top);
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

    // A slide: the panel size at which `count` cells of figure f (in its columns, at the
    // manifest's aspect ratio) fill it under its heading.
    FigureSpec fittedToSlide(const FigureSpec& f, int count) const {
        const Layout& l = layout_;
        const int columns = std::max(1, std::min(f.columns, count)), rows = (count + columns - 1) / columns;
        const int top = cellsTop(heading(f.numbers, f), f, o_.slideWidth);
        const double width = (o_.slideWidth - 2.0 * l.margin - (columns - 1) * l.gap) / columns;
        const int room = l.labelRoom(f.numbers.size() > 1);  // a slide of one number: no number under the cells
        const double height = (o_.slideHeight - top - l.margin / 2.0 - rows * room - (rows - 1) * l.gap / 2.0) / rows;
        const double aspect = static_cast<double>(f.panelH) / f.panelW;
        const double w = std::min(width, height / aspect);
        if (w < 16)
            throw InputError(fmt::format("--slide {}x{}: figure {} has {} cells, too many for the slide at labels of {} px "
                                         "(fewer \"columns\", a larger slide or a smaller --label-size)",
                                         o_.slideWidth, o_.slideHeight, f.numbers.front(), count, l.label));
        FigureSpec sized = f;
        sized.panelW = static_cast<int>(w);
        sized.panelH = static_cast<int>(w * aspect);
        return sized;
    }

    // Lays cells out under the figure's number and title; returns the image and fills `data`.
    Image compose(const std::vector<std::string>& numbers, const FigureSpec& f, std::vector<Cell> cells, json& data) const {
        const Layout& l = layout_;
        const int W = f.panelW, H = f.panelH;
        const int columns = std::min<int>(f.columns, static_cast<int>(cells.size()));
        const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
        const int gridW = columns * W + (columns - 1) * l.gap;
        const bool slide = o_.slideWidth > 0;
        const int width = slide ? o_.slideWidth : 2 * l.margin + gridW;
        const std::string head = heading(numbers, f);
        const int top = cellsTop(head, f, width);
        const bool numberUnder = isNumbered(numbers) && !(slide && f.numbers.size() == 1);
        const int room = l.labelRoom(numberUnder);
        const int gridH = rows * (H + room) + (rows - 1) * l.gap / 2;
        const int height = slide ? o_.slideHeight : top + gridH + l.margin / 2;
        // On a slide the grid is centred in the room left under the heading.
        const int x0 = slide ? (width - gridW) / 2 : l.margin;
        const int y0 = slide ? top + std::max(0, (height - l.margin / 2 - top - gridH) / 2) : top;
        const std::string nums = numberList(numbers);
        Canvas cv(width, height, kPaper);
        cv.text(head, l.margin, l.margin, width - 2 * l.margin, l.heading, kInk);
        if (l.caption > 0 && !f.captionEn.empty()) {
            Canvas probe(10, 10, kPaper);
            const double y = l.margin + std::ceil(probe.textHeight(head, width - 2 * l.margin, l.heading)) + l.heading * 0.6;
            cv.text(escapeMarkup(f.captionEn), l.margin, y, width - 2 * l.margin, l.caption, kMuted);
        }
        json panels = json::array();
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
            Cell& c = cells[i];
            c.x = x0 + col * (W + l.gap);
            c.y = y0 + row * (H + room + l.gap / 2);
            cv.image(c.image, c.x, c.y);
            cv.rect(c.x - 0.5, c.y - 0.5, W + 1, H + 1, Rgb(0.8f), false);
            cv.text(escapeMarkup(c.label), c.x, c.y + H + l.label * 0.25, W, l.label, kInk, Align::Center);
            // The figure number under every cell: its own, or the figure's.
            const std::string number = !c.figure.empty() ? c.figure : nums;
            // (On a slide of one number that is the heading's: left out.)
            if (numberUnder)
                cv.text(escapeMarkup(manifest_.korean ? fmt::format("그림 {}", number) : fmt::format("Figure {}", number)), c.x,
                        c.y + H + l.label * 1.65, W, l.number, kMuted, Align::Center);
            json p = {{"label", c.label}, {"kind", c.kind}, {"rect", {c.x, c.y, W, H}}, {"figure", c.figure}, {"alt", c.alt}};
            if (!c.command.empty()) p["command"] = c.command;
            if (!c.clips.empty()) p["clips"] = c.clips;
            panels.push_back(p);
        }
        data["panels"] = panels;
        data["width"] = width;
        data["height"] = height;
        return cv.toImage();
    }

    void writeImage(const std::string& file, const Image& img, GalleryResult& result) const {
        writePngAtomic((fs::path(o_.outDir) / file).string(), img);
        result.files.push_back(file);
    }

    GalleryResult run(const std::vector<FigureSpec>& figures) {
        GalleryResult result;
        fs::create_directories(o_.outDir);
        json list = json::array();
        int done = 0;
        for (const FigureSpec& spec : figures) {
            const std::string stem = fileStem(spec.numbers);
            if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), stem, spec.title);
            json entry = {{"numbers", spec.numbers},      {"section", spec.section},      {"title", spec.title},
                          {"title_ko", spec.titleKo},     {"caption_en", spec.captionEn}, {"caption_ko", spec.captionKo},
                          {"explain", spec.explain},      {"explain_ko", spec.explainKo},
                          {"scene", spec.scene.empty() ? std::string() : (fs::path(o_.sceneDir) / spec.scene).lexically_normal().string()}};
            json data;
            // A slide's panels are rendered at the size that fills it. The cells a figure makes
            // are its panels and (mostly) one per plot; where a plot makes more, it is fitted again.
            const FigureSpec sized = withPanelSize(spec);
            FigureSpec f = sized;
            std::vector<Cell> cells;
            int count = static_cast<int>(spec.panels.size() + spec.plots.size());
            for (int pass = 0; pass < 2; ++pass) {
                if (o_.slideWidth > 0) f = fittedToSlide(sized, count);
                data = json::object();
                cells = figureCells(f, data);
                if (o_.slideWidth == 0 || static_cast<int>(cells.size()) == count) break;
                count = static_cast<int>(cells.size());
            }
            const Image img = compose(f.numbers, f, cells, data);
            const std::string file = fmt::format("{}.png", stem);
            writeImage(file, img, result);
            entry["file"] = file;
            entry["data"] = data;
            entry["command"] = fmt::format("{} gallery -o {}{} --only {}", quoteArg(o_.program), quoteArg(o_.outDir), o_.commandArgs,
                                           quoteArg(f.numbers.front()));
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
                    const std::string sf = figureFileName(n);
                    if (!any) {  // nothing of its own: the shared image stands for it
                        writeImage(sf, img, result);
                        singles.push_back({{"number", n}, {"file", sf}, {"shared", true}, {"width", data["width"]}, {"height", data["height"]}});
                        continue;
                    }
                    json sd;
                    const Image single = compose({n}, f, own, sd);
                    writeImage(sf, single, result);
                    singles.push_back({{"number", n}, {"file", sf}, {"width", sd["width"]}, {"height", sd["height"]}, {"panels", sd["panels"]}});
                }
            entry["singles"] = singles;
            list.push_back(entry);
            ++done;
        }
        if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), "", "");
        writeText("gallery.json", json({{"backend", o_.backend}, {"figures", list}}).dump(1));
        result.files.push_back("gallery.json");
        PageInfo page;
        page.title = manifest_.title;
        page.titleKo = manifest_.titleKo;
        page.korean = manifest_.korean;
        page.sceneDir = o_.sceneDir;
        page.command = fmt::format("{} gallery -o {}{}", quoteArg(o_.program), quoteArg(o_.outDir), o_.commandArgs);
        page.backend = o_.backend;
        writeText("index.html", pageHtml(list, manifest_.sections, page));
        result.files.push_back("index.html");
        return result;
    }

    void writeText(const std::string& name, const std::string& text) const { writeFileAtomic((fs::path(o_.outDir) / name).string(), text); }

private:
    const GalleryOptions& o_;
    const Manifest& manifest_;
    Layout layout_;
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
                throw InputError(fmt::format("--only {}: there is no figure {}; the gallery has {}", n, n, list));
            }
        std::vector<FigureSpec> kept;
        for (const auto& f : figures)
            if (std::any_of(f.numbers.begin(), f.numbers.end(), [&](const std::string& n) {
                    return std::find(options.only.begin(), options.only.end(), n) != options.only.end();
                }))
                kept.push_back(f);
        figures.swap(kept);
    }
    Builder b(options, manifest);
    return b.run(figures);
}


}  // namespace shadelab
