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
#include <shadelab/scene_json.h>

#include "gallery/figure.h"

namespace shadelab {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace gallery;

namespace {

// Layout, in pixels.
constexpr int kMargin = 16;
constexpr int kGap = 12;
constexpr int kLabel = 38;  // room for a cell's label and figure number under it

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

std::string quoteArg(const std::string& s) {
    if (s.find_first_of(" \"'[]{}*?$;&|<>()") == std::string::npos) return s;
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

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
    Builder(const GalleryOptions& o, const Manifest& m) : o_(o), manifest_(m) { renderer_ = makeRenderer(o.backend, {o.threads}); }

    static const std::string& sceneOf(const FigureSpec& f, const PanelSpec& p) { return p.scene.empty() ? f.scene : p.scene; }

    Image renderPanel(const FigureSpec& f, const PanelSpec& p, Scene& scene) {
        std::vector<SceneOverride> sets;
        for (const auto& s : p.sets) sets.push_back(parseOverride(s));
        sets.push_back({"image.width", std::to_string(f.panelW * p.supersample)});
        sets.push_back({"image.height", std::to_string(f.panelH * p.supersample)});
        scene = loadSceneFile((fs::path(o_.sceneDir) / sceneOf(f, p)).string(), sets);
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
        const std::string file = (fs::path("scenes/gallery") / sceneOf(f, p)).lexically_normal().string();
        std::string cmd = fmt::format("shadelab render {} -o panel.png --width {} --height {}", file, f.panelW * p.supersample,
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

    // Lays cells out under the figure's number and title; returns the image and fills `data`.
    Image compose(const std::vector<std::string>& numbers, const FigureSpec& f, std::vector<Cell> cells, json& data) const {
        const int W = f.panelW, H = f.panelH;
        const int columns = std::min<int>(f.columns, static_cast<int>(cells.size()));
        const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
        const int width = 2 * kMargin + columns * W + (columns - 1) * kGap;
        std::string nums;
        for (const auto& n : numbers) nums += (nums.empty() ? "" : ", ") + n;
        const bool single = numbers.size() == 1 && f.numbers.size() > 1;
        const std::string ko = single ? ownCaption(f, numbers[0]) : f.titleKo;
        std::string en = f.title;
        if (single && !f.titlesEn.empty())
            en = f.titlesEn[static_cast<std::size_t>(std::find(f.numbers.begin(), f.numbers.end(), numbers[0]) - f.numbers.begin())];
        // Formulas stay on one line: no break at the spaces around "=".
        std::string enKept = escapeMarkup(en);
        for (std::size_t at; (at = enKept.find(" = ")) != std::string::npos;) enKept.replace(at, 3, "\u00a0=\u00a0");
        const std::string title = ko.empty() ? enKept : keepAll(escapeMarkup(ko)) + " · " + enKept;
        const std::string head = isNumbered(numbers) ? fmt::format("<b>그림 {} · Figure {}</b>   {}", nums, nums, title)
                                                     : fmt::format("<b>{}</b>", title);
        Canvas probe(10, 10, kPaper);
        const int top = kMargin + static_cast<int>(std::ceil(probe.textHeight(head, width - 2 * kMargin, 17))) + 10;
        const int height = top + rows * (H + kLabel) + (rows - 1) * kGap / 2 + kMargin / 2;
        Canvas cv(width, height, kPaper);
        cv.text(head, kMargin, kMargin, width - 2 * kMargin, 17, kInk);
        json panels = json::array();
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
            Cell& c = cells[i];
            c.x = kMargin + col * (W + kGap);
            c.y = top + row * (H + kLabel + kGap / 2);
            cv.image(c.image, c.x, c.y);
            cv.rect(c.x - 0.5, c.y - 0.5, W + 1, H + 1, Rgb(0.8f), false);
            cv.text(escapeMarkup(c.label), c.x, c.y + H + 3, W, 12, kInk, Align::Center);
            // The figure number under every cell: its own, or the figure's.
            const std::string number = !c.figure.empty() ? c.figure : nums;
            if (isNumbered(numbers)) cv.text(fmt::format("그림 {}", escapeMarkup(number)), c.x, c.y + H + 20, W, 10, kMuted, Align::Center);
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
        for (const FigureSpec& f : figures) {
            const std::string stem = fileStem(f.numbers);
            if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), stem, f.title);
            json entry = {{"numbers", f.numbers},         {"section", f.section},       {"title", f.title},
                          {"title_ko", f.titleKo},        {"caption_en", f.captionEn},  {"caption_ko", f.captionKo},
                          {"explain", f.explain},         {"explain_ko", f.explainKo},
                          {"scene", f.scene.empty() ? std::string() : fmt::format("scenes/gallery/{}", f.scene)}};
            json data;
            const std::vector<Cell> cells = figureCells(f, data);
            const Image img = compose(f.numbers, f, cells, data);
            const std::string file = fmt::format("{}.png", stem);
            writeImage(file, img, result);
            entry["file"] = file;
            entry["data"] = data;
            entry["command"] = fmt::format("shadelab gallery -o DIR --only {}", f.numbers.front());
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
        writeText("index.html", pageHtml(list, manifest_.sections, o_.backend));
        result.files.push_back("index.html");
        return result;
    }

    void writeText(const std::string& name, const std::string& text) const { writeFileAtomic((fs::path(o_.outDir) / name).string(), text); }

private:
    const GalleryOptions& o_;
    const Manifest& manifest_;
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
