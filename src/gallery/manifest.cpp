// figures.json: the gallery's manifest, read with the same located errors as scene files —
// file:line:column, the key path, what was expected. Unknown keys are errors too (a typo in
// "caption_ko" would otherwise silently drop a caption).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <shadelab/error.h>
#include <shadelab/gallery.h>

#ifdef __EMSCRIPTEN__
#include <shadelab/gallery_manifest.h>  // figure.h's cells and canvas need cairo
#else
#include "gallery/figure.h"
#endif
#include "io/json_reader.h"

namespace shadelab::gallery {

namespace {

using nlohmann::json;

using detail::describeJson;
using detail::joinPath;

class Reader {
public:
    Reader(std::string file, std::string text)
        : file_(std::move(file)), text_(std::move(text)), doc_(detail::parseLocated(file_, text_)), located_(file_, text_) {}

    const json& doc() const { return doc_; }

    [[noreturn]] void fail(const std::string& path, const std::string& what, bool atKey = false) const { located_.fail(path, what, atKey); }

    // Keys of an object that are not in `known` are errors, located at the key.
    void onlyKeys(const json& j, const std::string& path, std::initializer_list<const char*> known) const {
        for (const auto& [k, v] : j.items()) {
            bool ok = false;
            for (const char* n : known) ok |= k == n;
            if (!ok) fail(joinPath(path, k), fmt::format("unknown key; expected one of {}", fmt::join(known, ", ")), true);
        }
    }

    const json& object(const json& j, const std::string& path) const {
        if (!j.is_object()) fail(path, fmt::format("expected an object, got {}", describeJson(j)));
        return j;
    }
    const json& array(const json& j, const std::string& path) const {
        if (!j.is_array()) fail(path, fmt::format("expected an array, got {}", describeJson(j)));
        return j;
    }

    std::string str(const json& j, const char* key, const std::string& path, bool required, const char* example = "") const {
        if (!j.contains(key)) {
            if (required) fail(path, fmt::format("missing \"{}\"{}", key, *example ? fmt::format(", e.g. {}", example) : ""));
            return "";
        }
        if (!j[key].is_string()) fail(joinPath(path, key), fmt::format("expected a string, got {}", describeJson(j[key])));
        return j[key].get<std::string>();
    }

    int integer(const json& j, const char* key, const std::string& path, int fallback, int lo, int hi) const {
        if (!j.contains(key)) return fallback;
        const json& v = j[key];
        if (!v.is_number_integer() && !v.is_number_unsigned())
            fail(joinPath(path, key), fmt::format("expected a whole number in [{}, {}], got {}", lo, hi, v.is_number() ? v.dump() : describeJson(v)));
        const long long n = v.get<long long>();
        if (n < lo || n > hi) fail(joinPath(path, key), fmt::format("expected a whole number in [{}, {}], got {}", lo, hi, n));
        return static_cast<int>(n);
    }

    void number(const json& j, const char* key, const std::string& path) const {
        if (j.contains(key) && !j[key].is_number())
            fail(joinPath(path, key), fmt::format("expected a number, got {}", describeJson(j[key])));
    }

    // An array of `count` numbers (any count when 0), or of strings when `strings`.
    void list(const json& j, const char* key, const std::string& path, bool required, bool strings, std::size_t count = 0) const {
        if (!j.contains(key)) {
            if (required) fail(path, fmt::format("missing \"{}\"", key));
            return;
        }
        const std::string p = joinPath(path, key);
        array(j[key], p);
        if (count && j[key].size() != count) fail(p, fmt::format("expected {} values, got {}", count, j[key].size()));
        for (std::size_t i = 0; i < j[key].size(); ++i) {
            const json& v = j[key][i];
            if (strings ? !v.is_string() : !v.is_number())
                fail(joinPath(p, std::to_string(i)), fmt::format("expected {}, got {}", strings ? "a string" : "a number", describeJson(v)));
        }
    }

    /// A scene file the manifest names must be there, beside figures.json, before anything renders.
    void sceneExists(const std::string& scene, const std::string& at) const {
#ifdef __EMSCRIPTEN__
        return;  // the page's figure presets: the scenes are in its own data, checked by the native build
#endif
        if (scene.empty()) return;
        const std::filesystem::path folder = std::filesystem::path(file_).parent_path();
        std::error_code ec;
        if (!std::filesystem::is_regular_file(folder / scene, ec))
            fail(at, fmt::format("no scene file \"{}\" in {} (a figure's scenes are found beside figures.json)", scene,
                                 folder.empty() ? std::string(".") : folder.string()));
    }

    /// "figures.json:LINE:COLUMN" of the value at `path` (or of the nearest enclosing one).
    std::string located(const std::string& path) const { return located_.where(path); }

private:
    std::string file_, text_;  // (declared before what is made from them)
    json doc_;
    detail::LocatedJson located_;
};

// Fails at `path` unless `value` is one of `choices`, listing them.
void oneOf(const Reader& r, const std::string& path, const std::string& value, const std::vector<std::string>& choices,
           const char* what) {
    if (choices.empty() || std::find(choices.begin(), choices.end(), value) != choices.end()) return;  // empty: any (the browser build)
    r.fail(path, fmt::format("unknown {} \"{}\"; expected one of {}", what, value, fmt::join(choices, ", ")));
}

// The plots and diagrams the gallery can draw (plots.cpp, diagrams.cpp: cairo). The browser
// build reads the manifest for the viewer's figure presets alone, without cairo: there any name
// passes (it shows the figures the native gallery drew from the same manifest, whose names the
// native build has checked).
#ifdef __EMSCRIPTEN__
const std::vector<std::string>& knownPlotKinds() {
    static const std::vector<std::string> any;
    return any;
}
const std::vector<std::string>& knownDiagrams() { return knownPlotKinds(); }
#else
const std::vector<std::string>& knownPlotKinds() { return plotKinds(); }
const std::vector<std::string>& knownDiagrams() { return diagramNames(); }
#endif

// A plot's keys, by kind ("figure", "label" and "label_ko" are allowed on every kind).
void readPlot(const Reader& r, const json& p, const std::string& path, std::size_t panels) {
    r.object(p, path);
    const std::string kind = r.str(p, "kind", path, true, "\"falloff\"");
    oneOf(r, joinPath(path, "kind"), kind, knownPlotKinds(), "plot kind");
    r.str(p, "figure", path, false);
    r.str(p, "label", path, false);
    r.str(p, "label_ko", path, false);
    auto panel = [&](bool required) {
        if (required && panels == 0) r.fail(path, fmt::format("a \"{}\" plot draws on a rendered panel, and this figure has none", kind));
        r.integer(p, "panel", path, 0, 0, static_cast<int>(panels) - 1);
    };
    if (kind == "vectors") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "panel", "pixel"});
        panel(true);
        r.list(p, "pixel", path, true, false, 2);
    } else if (kind == "polar-diffuse") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "incidence", "sigma"});
        r.number(p, "incidence", path);
        r.list(p, "sigma", path, true, false);
    } else if (kind == "polar-directional") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "incidence", "lambert", "directional", "views"});
        r.number(p, "incidence", path);
        r.number(p, "lambert", path);
        r.list(p, "directional", path, true, false, 3);
        r.list(p, "views", path, false, false);
    } else if (kind == "polar-components") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "incidence", "panel"});
        r.number(p, "incidence", path);
        panel(true);
    } else if (kind == "polar-specular" || kind == "cosine-power") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "incidence", "exponents"});
        r.number(p, "incidence", path);
        r.list(p, "exponents", path, true, false);
    } else if (kind == "falloff") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "attenuations", "labels", "labels_ko", "height", "at"});
        r.list(p, "at", path, false, false);
        if (!p.contains("attenuations")) r.fail(path, "missing \"attenuations\": [[a, b, c], …]");
        r.array(p["attenuations"], joinPath(path, "attenuations"));
        for (std::size_t i = 0; i < p["attenuations"].size(); ++i) {
            const json& a = p["attenuations"][i];
            const std::string ap = fmt::format("{}.attenuations.{}", path, i);
            if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
                r.fail(ap, "expected [a, b, c]: three numbers, the constant, linear and quadratic attenuation");
        }
        r.list(p, "labels", path, true, true, p["attenuations"].size());
        r.list(p, "labels_ko", path, false, true, p["attenuations"].size());
        r.number(p, "height", path);
    } else if (kind == "profile" || kind == "perceived" || kind == "mach-bands") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "panel", "row", "from", "to", "surround", "inhibition"});
        panel(true);
        if (!p.contains("row")) r.fail(path, "missing \"row\": the panel row to follow, in pixels from the top");
        r.integer(p, "row", path, 0, 0, 1 << 15);
        r.integer(p, "from", path, 0, 0, 1 << 15);
        r.integer(p, "to", path, 0, 0, 1 << 15);
        r.number(p, "surround", path);
        r.number(p, "inhibition", path);
    } else if (kind == "matrices" || kind == "gl-calls" || kind == "channels" || kind == "wireframe") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "panel", "outline"});
        panel(true);
        if (p.contains("outline") && kind != "channels") r.fail(joinPath(path, "outline"), "only a \"channels\" plot takes an outline panel", true);
        r.integer(p, "outline", path, 0, 0, static_cast<int>(panels) - 1);
    } else if (kind == "contours") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "levels"});
        r.list(p, "levels", path, true, false);
        if (panels == 0) r.fail(path, "\"contours\" draws on the rendered panels, and this figure has none");
    } else if (kind == "emitters") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko"});
        if (panels == 0) r.fail(path, "\"emitters\" draws the lights on the rendered panels, and this figure has none");
    } else if (kind == "inset") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "at", "size", "zoom"});
        if (!p.contains("at")) r.fail(path, "missing \"at\": [x, y], the pixel of the panels to magnify around");
        r.list(p, "at", path, true, false, 2);
        r.integer(p, "size", path, 20, 4, 200);
        r.integer(p, "zoom", path, 5, 2, 16);
        if (panels == 0) r.fail(path, "\"inset\" magnifies a part of the rendered panels, and this figure has none");
    } else if (kind == "diagram") {
        r.onlyKeys(p, path, {"kind", "figure", "label", "label_ko", "name"});
        oneOf(r, joinPath(path, "name"), r.str(p, "name", path, true, "\"pipeline\""), knownDiagrams(), "diagram");
    }
}

}  // namespace

Manifest readManifest(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open the gallery manifest", path));
    std::stringstream ss;
    ss << in.rdbuf();
    const Reader r(path, ss.str());
    const json& doc = r.object(r.doc(), "");
    r.onlyKeys(doc, "", {"title", "title_ko", "panel", "sections", "absent", "figures"});
    int pw = 300, ph = 225;
    if (doc.contains("panel")) {
        r.object(doc["panel"], "panel");
        r.onlyKeys(doc["panel"], "panel", {"width", "height"});
        pw = r.integer(doc["panel"], "width", "panel", pw, 16, 4096);
        ph = r.integer(doc["panel"], "height", "panel", ph, 16, 4096);
    }
    Manifest m;
    m.title = r.str(doc, "title", "", false);
    m.titleKo = r.str(doc, "title_ko", "", false);
    std::set<std::string> sectionIds;
    if (doc.contains("sections")) {
        const json& secs = r.array(doc["sections"], "sections");
        for (std::size_t i = 0; i < secs.size(); ++i) {
            const std::string where = fmt::format("sections.{}", i);
            r.object(secs[i], where);
            r.onlyKeys(secs[i], where, {"id", "en", "ko"});
            Section s{r.str(secs[i], "id", where, true, "\"10.2\""), r.str(secs[i], "en", where, true),
                      r.str(secs[i], "ko", where, false)};
            if (!sectionIds.insert(s.id).second) r.fail(joinPath(where, "id"), fmt::format("section \"{}\" is given twice", s.id));
            m.sections.push_back(s);
        }
    }
    if (!doc.contains("figures")) r.fail("", "missing \"figures\": the list of figures");
    const json& figs = r.array(doc["figures"], "figures");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < figs.size(); ++i) {
        const json& f = figs[i];
        const std::string where = fmt::format("figures.{}", i);
        r.object(f, where);
        r.onlyKeys(f, where, {"numbers", "section", "title", "title_ko", "titles_en", "titles_ko", "caption_en", "caption_ko", "explain",
                              "explain_ko", "scene", "panel", "columns", "order", "panels", "plots"});
        FigureSpec s;
        r.list(f, "numbers", where, true, true);
        for (std::size_t k = 0; k < f["numbers"].size(); ++k) {
            const std::string n = f["numbers"][k].get<std::string>();
            if (n.empty() || n.find_first_of("/\\ ") != std::string::npos)
                r.fail(fmt::format("{}.numbers.{}", where, k), "expected a figure number such as \"10-29\"");
            if (!seen.insert(n).second) r.fail(fmt::format("{}.numbers.{}", where, k), fmt::format("figure {} is given twice", n));
            s.numbers.push_back(n);
        }
        if (s.numbers.empty()) r.fail(joinPath(where, "numbers"), "a figure needs at least one number, e.g. [\"10-29\"]");
        s.section = r.str(f, "section", where, false);
        if (!s.section.empty() && !sectionIds.count(s.section))
            r.fail(joinPath(where, "section"), fmt::format("no section \"{}\" in \"sections\"", s.section));
        s.title = r.str(f, "title", where, false);
        if (f.contains("titles_en")) {  // one per number, for the numbers' own images
            r.list(f, "titles_en", where, false, true, s.numbers.size());
            for (const auto& t : f["titles_en"]) s.titlesEn.push_back(t.get<std::string>());
        }
        s.titleKo = r.str(f, "title_ko", where, false);
        if (f.contains("titles_ko")) {  // one per number, as titles_en
            r.list(f, "titles_ko", where, false, true, s.numbers.size());
            for (const auto& t : f["titles_ko"]) s.titlesKo.push_back(t.get<std::string>());
        }
        s.captionEn = r.str(f, "caption_en", where, false);
        s.captionKo = r.str(f, "caption_ko", where, false);
        s.explain = r.str(f, "explain", where, false);
        s.explainKo = r.str(f, "explain_ko", where, false);
        s.scene = r.str(f, "scene", where, false);
        r.sceneExists(s.scene, joinPath(where, "scene"));
        s.panelW = pw;
        s.panelH = ph;
        s.panelGiven = doc.contains("panel") || f.contains("panel");
        if (f.contains("panel")) {
            r.object(f["panel"], joinPath(where, "panel"));
            r.onlyKeys(f["panel"], joinPath(where, "panel"), {"width", "height"});
            s.panelW = r.integer(f["panel"], "width", joinPath(where, "panel"), pw, 16, 4096);
            s.panelH = r.integer(f["panel"], "height", joinPath(where, "panel"), ph, 16, 4096);
        }
        s.columns = r.integer(f, "columns", where, 4, 1, 16);
        if (const std::string order = r.str(f, "order", where, false); !order.empty()) {
            oneOf(r, joinPath(where, "order"), order, {"panels", "numbers"}, "order");
            s.listedOrder = order == "panels";
        }
        auto tagged = [&](const std::string& n, const std::string& p) {
            if (!n.empty() && std::find(s.numbers.begin(), s.numbers.end(), n) == s.numbers.end())
                r.fail(joinPath(p, "figure"), fmt::format("\"{}\" is not one of this figure's numbers", n));
        };
        if (f.contains("panels")) {
            const json& panels = r.array(f["panels"], joinPath(where, "panels"));
            for (std::size_t k = 0; k < panels.size(); ++k) {
                const json& p = panels[k];
                const std::string pwhere = fmt::format("{}.panels.{}", where, k);
                r.object(p, pwhere);
                r.onlyKeys(p, pwhere, {"label", "label_ko", "figure", "caption_en", "caption_ko", "set", "output", "backend", "samples", "scene", "clips",
                                          "unlit", "supersample"});
                PanelSpec ps;
                ps.label = r.str(p, "label", pwhere, true);
                ps.labelKo = r.str(p, "label_ko", pwhere, false);
                ps.figure = r.str(p, "figure", pwhere, false);
                tagged(ps.figure, pwhere);
                ps.captionEn = r.str(p, "caption_en", pwhere, false);
                ps.captionKo = r.str(p, "caption_ko", pwhere, false);
                r.list(p, "set", pwhere, false, true);
                if (p.contains("set"))
                    for (const auto& v : p["set"]) ps.sets.push_back(v.get<std::string>());
                const std::string output = r.str(p, "output", pwhere, false);
                if (!output.empty() && output != "color" && output != "normals")
                    r.fail(joinPath(pwhere, "output"), fmt::format("expected \"color\" or \"normals\", got \"{}\"", output));
                ps.normals = output == "normals";
                if (p.contains("backend")) {
                    if (r.str(p, "backend", pwhere, true) != "pathtrace")
                        r.fail(joinPath(pwhere, "backend"), "a panel's backend can only be \"pathtrace\" (the others follow --backend)");
                    ps.pathtrace = true;
                    ps.samples = r.integer(p, "samples", pwhere, ps.samples, 1, 65536);
                } else if (p.contains("samples")) {
                    r.fail(joinPath(pwhere, "samples"), "\"samples\" goes with \"backend\": \"pathtrace\"", true);
                }
                ps.scene = r.str(p, "scene", pwhere, false);
                r.sceneExists(ps.scene, joinPath(pwhere, "scene"));
                ps.where = r.located(pwhere);
                ps.path = pwhere;
                ps.clips = r.str(p, "clips", pwhere, false);
                // Anti-aliased unless the manifest says otherwise: 3 × 3 samples a pixel. A path-traced
                // panel's paths already spread over each pixel, and a normals panel shows each pixel's
                // normal exactly (a mean of normals' colours is no normal's).
                ps.supersample = r.integer(p, "supersample", pwhere, ps.pathtrace || ps.normals ? 1 : 3, 1, 4);
                if (p.contains("clips") && ps.clips.empty()) r.fail(joinPath(pwhere, "clips"), "say why this panel may clip");
                ps.unlit = r.str(p, "unlit", pwhere, false);
                if (p.contains("unlit") && ps.unlit.empty())
                    r.fail(joinPath(pwhere, "unlit"), "say why objects no light reaches are this panel's point");
                if (s.scene.empty() && ps.scene.empty()) r.fail(pwhere, "a panel needs a \"scene\" (its own or the figure's)");
                s.panels.push_back(ps);
            }
        }
        if (f.contains("plots")) {
            const json& plots = r.array(f["plots"], joinPath(where, "plots"));
            for (std::size_t k = 0; k < plots.size(); ++k) {
                const std::string pwhere = fmt::format("{}.plots.{}", where, k);
                readPlot(r, plots[k], pwhere, s.panels.size());
                tagged(plots[k].value("figure", std::string()), pwhere);
                s.plots.push_back(plots[k]);
            }
        }
        if (s.panels.empty() && s.plots.empty()) r.fail(where, "a figure needs \"panels\" or \"plots\"");
        // Any Korean text makes the gallery Korean too (docs/gallery.md, "Languages").
        m.korean |= !s.titleKo.empty() || !s.captionKo.empty() || !s.explainKo.empty() || !s.titlesKo.empty();
        for (const PanelSpec& p : s.panels) m.korean |= !p.captionKo.empty() || !p.labelKo.empty();
        for (const json& p : s.plots) m.korean |= p.contains("label_ko") || p.contains("labels_ko");
        m.figures.push_back(std::move(s));
    }
    // The numbers the chapter skips: each a chapter number that no figure has.
    if (doc.contains("absent")) {
        r.list(doc, "absent", "", false, true);
        for (std::size_t k = 0; k < doc["absent"].size(); ++k) {
            const std::string n = doc["absent"][k].get<std::string>();
            const std::string at = fmt::format("absent.{}", k);
            if (!isChapterNumber(n) || n.find('-') == std::string::npos || n.front() == '-' || n.back() == '-')
                r.fail(at, "expected a figure number such as \"10-36\"");
            if (seen.count(n)) r.fail(at, fmt::format("figure {} is absent, but a figure has it", n));
            m.absent.push_back(n);
        }
    }
    m.korean |= !m.titleKo.empty();
    for (const Section& sec : m.sections) m.korean |= !sec.ko.empty();
    return m;
}

std::vector<FigureNumber> figureNumbers(const Manifest& m) {
    std::vector<FigureNumber> out;
    for (const FigureSpec& f : m.figures)
        for (const std::string& n : f.numbers) {
            FigureNumber fn{n, &f, {}};
            const bool tagged = std::any_of(f.panels.begin(), f.panels.end(), [&](const PanelSpec& p) { return p.figure == n; });
            for (const PanelSpec& p : f.panels)
                if (!tagged || p.figure == n || p.figure.empty()) fn.panels.push_back(&p);
            out.push_back(std::move(fn));
        }
    return out;
}

}  // namespace shadelab::gallery

namespace shadelab {

std::string gallery::padded(const std::string& number) {
    const auto dash = number.find('-');
    const std::string tail = dash == std::string::npos ? number : number.substr(dash + 1);
    const bool digits = !tail.empty() && std::all_of(tail.begin(), tail.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (dash == std::string::npos || !digits || tail.size() >= 2) return number;
    return fmt::format("{}-0{}", number.substr(0, dash), tail);
}

std::string figureFileName(const std::string& number, Language language) {
    return fmt::format("fig{}{}.png", gallery::padded(number), language == Language::Korean ? ".ko" : "");
}

}  // namespace shadelab
