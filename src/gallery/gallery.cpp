// The chapter gallery: figures.json → rendered panels, plots and captions → PNGs, gallery.json
// and a self-contained index.html.
#include <shadelab/gallery.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/backend.h>
#include <shadelab/pathtrace.h>
#include <shadelab/error.h>
#include <shadelab/microfacet.h>
#include <shadelab/png.h>
#include <shadelab/probe.h>
#include <shadelab/scene_json.h>

#include "gallery/canvas.h"

namespace shadelab {

namespace fs = std::filesystem;
using nlohmann::json;
using gallery::Align;
using gallery::Canvas;
using gallery::escapeMarkup;

namespace {

// Layout, in pixels.
constexpr int kMargin = 16;
constexpr int kGap = 12;
constexpr int kLabel = 40;  // room for a panel's label under it
const Rgb kPaper(1.0f, 1.0f, 1.0f);
const Rgb kInk(0.1f, 0.1f, 0.12f);
const Rgb kMuted(0.38f, 0.4f, 0.45f);
const Rgb kPlotColors[] = {{0.85f, 0.25f, 0.2f}, {0.2f, 0.45f, 0.85f}, {0.15f, 0.6f, 0.3f}, {0.75f, 0.5f, 0.1f}, {0.5f, 0.3f, 0.7f}};

struct PanelSpec {
    std::string label, figure, captionEn, captionKo;
    std::string scene;  ///< this panel's scene file, when not the figure's
    std::vector<std::string> sets;
    bool normals = false;
    bool pathtrace = false;  ///< "backend": "pathtrace": the global solution, with `samples` paths a pixel
    int samples = 64;
};

struct FigureSpec {
    std::vector<std::string> numbers;
    std::string title, captionEn, captionKo, explain, scene;
    std::vector<PanelSpec> panels;
    std::vector<json> plots;
    int panelW = 300, panelH = 225;
    int columns = 4;  ///< cells per row, at most
};

// A cell of a figure: a rendered panel or a plot, with its label and where it was placed.
struct Cell {
    std::string label;
    Image image;
    int x = 0, y = 0;
    std::string command;  // how to render this panel alone (empty for plots)
    std::string kind = "render";
};

[[noreturn]] void bad(const std::string& where, const std::string& what) {
    throw InputError(fmt::format("figures.json: {}: {}", where, what));
}

std::string str(const json& j, const char* key, const std::string& where, bool required = true) {
    if (!j.contains(key)) {
        if (required) bad(where, fmt::format("missing \"{}\"", key));
        return "";
    }
    if (!j[key].is_string()) bad(where + "." + key, "expected a string");
    return j[key].get<std::string>();
}

std::vector<FigureSpec> readManifest(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open the gallery manifest", path));
    json doc;
    try {
        doc = json::parse(in);
    } catch (const json::exception& e) {
        throw InputError(fmt::format("{}: {}", path, e.what()));
    }
    int pw = 300, ph = 225;
    if (doc.contains("panel")) {
        pw = doc["panel"].value("width", pw);
        ph = doc["panel"].value("height", ph);
    }
    std::vector<FigureSpec> out;
    const json& figs = doc.at("figures");
    for (std::size_t i = 0; i < figs.size(); ++i) {
        const json& f = figs[i];
        const std::string where = fmt::format("figures.{}", i);
        FigureSpec s;
        if (!f.is_object() || !f.contains("numbers") || !f["numbers"].is_array())
            bad(where, "missing \"numbers\": the figure numbers, e.g. [\"10-29\"]");
        for (const auto& n : f["numbers"]) {
            if (!n.is_string()) bad(where + ".numbers", "expected strings, e.g. [\"10-29\"]");
            s.numbers.push_back(n.get<std::string>());
        }
        if (s.numbers.empty()) bad(where, "a figure needs at least one number");
        s.title = str(f, "title", where);
        s.captionEn = str(f, "caption_en", where);
        s.captionKo = str(f, "caption_ko", where, false);
        s.explain = str(f, "explain", where);
        s.scene = str(f, "scene", where, false);
        s.panelW = f.contains("panel") ? f["panel"].value("width", pw) : pw;
        s.panelH = f.contains("panel") ? f["panel"].value("height", ph) : ph;
        s.columns = f.value("columns", 4);
        if (f.contains("panels"))
            for (std::size_t k = 0; k < f["panels"].size(); ++k) {
                const json& p = f["panels"][k];
                const std::string pwhere = fmt::format("{}.panels.{}", where, k);
                PanelSpec ps;
                ps.label = str(p, "label", pwhere);
                ps.figure = str(p, "figure", pwhere, false);
                ps.captionEn = str(p, "caption_en", pwhere, false);
                ps.captionKo = str(p, "caption_ko", pwhere, false);
                if (p.contains("set"))
                    for (const auto& v : p["set"]) ps.sets.push_back(v.get<std::string>());
                ps.normals = p.value("output", std::string("color")) == "normals";
                if (p.contains("backend")) {
                    const std::string b = str(p, "backend", pwhere);
                    if (b != "pathtrace") bad(pwhere + ".backend", "a panel's backend can only be \"pathtrace\" (the others follow --backend)");
                    ps.pathtrace = true;
                    ps.samples = p.value("samples", ps.samples);
                    if (ps.samples < 1 || ps.samples > 65536) bad(pwhere + ".samples", "expected paths per pixel in [1, 65536]");
                }
                ps.scene = str(p, "scene", pwhere, false);
                if (s.scene.empty() && ps.scene.empty()) bad(pwhere, "a panel needs a \"scene\" (its own or the figure's)");
                s.panels.push_back(ps);
            }
        if (f.contains("plots"))
            for (const auto& p : f["plots"]) s.plots.push_back(p);
        out.push_back(std::move(s));
    }
    return out;
}

// "10-6" → "10-06": figure numbers in file names have two digits (fig10-06.png).
std::string padded(const std::string& number) {
    const auto dash = number.find('-');
    const std::string tail = dash == std::string::npos ? number : number.substr(dash + 1);
    const bool digits = !tail.empty() && std::all_of(tail.begin(), tail.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (dash == std::string::npos || !digits || tail.size() >= 2) return number;
    return fmt::format("{}-0{}", number.substr(0, dash), tail);
}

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

// ----- plots -----------------------------------------------------------------------------------

struct PlotBox {
    double x, y, w, h;
};

void axes(Canvas& c, PlotBox b, const std::string& xLabel, const std::string& yLabel) {
    c.rect(b.x, b.y, b.w, b.h, Rgb(0.97f), true);
    c.line(b.x + 30, b.y + b.h - 24, b.x + b.w - 8, b.y + b.h - 24, kInk, 1.2);
    c.line(b.x + 30, b.y + 8, b.x + 30, b.y + b.h - 24, kInk, 1.2);
    c.text(escapeMarkup(xLabel), b.x + 30, b.y + b.h - 20, b.w - 40, 11, kMuted, Align::Center);
    c.text(escapeMarkup(yLabel), b.x + 34, b.y + 6, b.w - 40, 11, kMuted);
}

// Maps data (u in [u0,u1], v in [v0,v1]) into the axes' area.
Vec2 toBox(PlotBox b, double u, double v, double u0, double u1, double v0, double v1) {
    const double px = b.x + 30 + (u - u0) / (u1 - u0) * (b.w - 42);
    const double py = b.y + b.h - 24 - (v - v0) / (v1 - v0) * (b.h - 40);
    return {static_cast<float>(px), static_cast<float>(py)};
}

void legend(Canvas& c, PlotBox b, const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size(); ++i) {
        const double y = b.y + 10 + 15.0 * static_cast<double>(i);
        c.line(b.x + b.w - 158, y + 7, b.x + b.w - 140, y + 7, kPlotColors[i % 5], 2.5);
        c.text(escapeMarkup(names[i]), b.x + b.w - 136, y, 134, 11, kInk);
    }
}

// A polar plot of intensity against the angle from the normal, in the plane of incidence; the
// surface is the horizontal line, the normal points up.
void polar(Canvas& c, PlotBox b, const std::vector<std::vector<double>>& r, const std::vector<std::string>& names,
           double incidenceDeg) {
    c.rect(b.x, b.y, b.w, b.h, Rgb(0.97f), true);
    const double cx = b.x + b.w / 2, cy = b.y + b.h - 22, R = std::min(b.w / 2 - 12, b.h - 40);
    c.line(b.x + 8, cy, b.x + b.w - 8, cy, kInk, 1.5);  // the surface
    c.arrow(cx, cy, cx, cy - R * 1.05, kMuted, 1.0);     // N
    c.text("N", cx + 4, cy - R * 1.05 - 4, 20, 11, kMuted);
    if (incidenceDeg >= 0) {  // the incoming light
        const double a = incidenceDeg * M_PI / 180.0;
        c.arrow(cx - R * std::sin(a), cy - R * std::cos(a), cx - 4 * std::sin(a), cy - 4 * std::cos(a), Rgb(0.9f, 0.7f, 0.1f), 2.0);
        c.text("L", cx - R * std::sin(a) - 14, cy - R * std::cos(a) - 8, 20, 11, kMuted);
    }
    double peak = 0.0;
    for (const auto& s : r)
        for (double v : s) peak = std::max(peak, v);
    for (std::size_t k = 0; k < r.size(); ++k) {
        std::vector<Vec2> pts;
        const std::size_t n = r[k].size();
        for (std::size_t i = 0; i < n; ++i) {
            const double a = -M_PI / 2 + M_PI * static_cast<double>(i) / static_cast<double>(n - 1);  // −90° … 90°
            const double len = R * r[k][i] / std::max(peak, 1e-9);
            pts.push_back({static_cast<float>(cx + len * std::sin(a)), static_cast<float>(cy - len * std::cos(a))});
        }
        c.polyline(pts, kPlotColors[k % 5], 2.0);
    }
    legend(c, b, names);
}

// ----- figures --------------------------------------------------------------------------------

class Builder {
public:
    Builder(const GalleryOptions& o, const std::string& sceneDir) : o_(o), sceneDir_(sceneDir) {
        renderer_ = makeRenderer(o.backend, {o.threads});
    }

    static const std::string& sceneOf(const FigureSpec& f, const PanelSpec& p) { return p.scene.empty() ? f.scene : p.scene; }

    Scene loadPanelScene(const FigureSpec& f, const PanelSpec& p, int w, int h) const {
        std::vector<SceneOverride> sets;
        for (const auto& s : p.sets) sets.push_back(parseOverride(s));
        sets.push_back({"image.width", std::to_string(w)});
        sets.push_back({"image.height", std::to_string(h)});
        return loadSceneFile((fs::path(sceneDir_) / sceneOf(f, p)).string(), sets);
    }

    Image renderPanel(const FigureSpec& f, const PanelSpec& p, Scene* sceneOut = nullptr) {
        Scene scene = loadPanelScene(f, p, f.panelW, f.panelH);
        Image img;
        if (p.normals) {
            RenderOptions ro;
            ro.threads = o_.threads;
            ro.output = Output::Normals;
            img = renderCpu(scene, ro);  // the normals view is the CPU reference's
        } else if (p.pathtrace) {
            PathTraceSettings ps;
            ps.samples = p.samples;
            ps.threads = o_.threads;
            img = encodeImage(pathTrace(scene, ps), scene.render.encoding);
        } else {
            img = renderer_->render(scene);
        }
        if (sceneOut) *sceneOut = std::move(scene);
        return img;
    }

    std::string panelCommand(const FigureSpec& f, const PanelSpec& p) const {
        const std::string file = (fs::path("scenes/gallery") / sceneOf(f, p)).lexically_normal().string();
        std::string cmd = fmt::format("shadelab render {} -o panel.png --width {} --height {}", file, f.panelW, f.panelH);
        if (p.pathtrace) cmd += fmt::format(" --backend pathtrace --samples {}", p.samples);
        for (const auto& s : p.sets) cmd += " --set " + quoteArg(s);
        return cmd;
    }

    // A figure's panels, each rendered once: the shared image and the single images of a
    // group are both made from these.
    struct Rendered {
        std::vector<Cell> cells;
        std::vector<Scene> scenes;
    };

    Rendered renderPanels(const FigureSpec& f) {
        Rendered r;
        for (const PanelSpec& p : f.panels) {
            Cell c;
            c.label = p.label;
            Scene s;
            c.image = renderPanel(f, p, &s);
            c.command = panelCommand(f, p);
            r.scenes.push_back(std::move(s));
            r.cells.push_back(std::move(c));
        }
        return r;
    }

    // The cells of the figure (panels, then plots); `onlyNumber` keeps the panels of one figure
    // number and the plots tagged with it (for the single images of a group).
    std::vector<Cell> cells(const FigureSpec& f, const Rendered& rendered, json& data, const std::string& onlyNumber = "") {
        std::vector<Cell> out;
        std::vector<Scene> scenes;
        for (std::size_t i = 0; i < f.panels.size(); ++i) {
            if (!onlyNumber.empty() && f.panels[i].figure != onlyNumber) continue;
            out.push_back(rendered.cells[i]);
            scenes.push_back(rendered.scenes[i]);
        }
        for (const json& plot : f.plots) {
            const bool standalone = plot.value("figure", std::string()) == onlyNumber;
            if (onlyNumber.empty() || standalone) addPlot(f, plot, out, scenes, data);
        }
        return out;
    }

    void addPlot(const FigureSpec& f, const json& plot, std::vector<Cell>& cells, std::vector<Scene>& scenes, json& data) {
        const std::string kind = plot.at("kind").get<std::string>();
        const int W = f.panelW, H = f.panelH;
        auto newCell = [&](const std::string& label) {
            Cell c;
            c.kind = "plot";
            c.label = label;
            return c;
        };
        if (kind == "vectors") {  // Fig 10-14: N, L, V, R, H drawn at a real surface point
            const std::size_t pi = plot.value("panel", 0);
            const int px = plot.at("pixel")[0], py = plot.at("pixel")[1];
            const ProbeResult r = probePixel(scenes.at(pi), px, py);
            if (!r.hit) bad("plots.vectors", fmt::format("pixel {},{} shows no surface", px, py));
            const Evaluation& e = r.evaluations.at(0);
            const Scene& s = scenes[pi];
            const Mat4 vp = projectionMatrix(s.camera, float(W) / float(H)) * viewMatrix(s.camera);
            auto project = [&](Vec3 p) {
                const Vec4 c4 = vp * Vec4(p, 1.0f);
                return Vec2((c4.x / c4.w + 1.0f) * 0.5f * W, (1.0f - c4.y / c4.w) * 0.5f * H);
            };
            Canvas cv(W, H, kPaper);
            cv.image(cells[pi].image, 0, 0);
            const LightTerms& t = e.lights.at(0);
            const float len = plot.value("length", 0.8f);
            const Vec2 o = project(e.at.P);
            // R and H as the chapter defines them (the reflection model in use may need only one).
            const Vec3 R = 2.0f * glm::dot(e.at.N, t.inc.L) * e.at.N - t.inc.L;
            const Vec3 Hv = glm::normalize(t.inc.L + e.at.V);
            const std::pair<const char*, Vec3> vectors[] = {{"N", e.at.N}, {"L", t.inc.L}, {"V", e.at.V}, {"R", R}, {"H", Hv}};
            const Rgb colors[] = {{1, 1, 1}, {1.0f, 0.85f, 0.2f}, {0.4f, 0.9f, 1.0f}, {1.0f, 0.45f, 0.4f}, {0.6f, 1.0f, 0.5f}};
            json vecs;
            for (int k = 0; k < 5; ++k) {
                const Vec3 d = vectors[k].second;
                if (glm::length(d) == 0.0f) continue;
                const Vec2 tip = project(e.at.P + len * d);
                cv.arrow(o.x, o.y, tip.x, tip.y, colors[k], 2.5);
                cv.text(fmt::format("<b>{}</b>", vectors[k].first), tip.x + 3, tip.y - 16, 30, 14, colors[k]);
                vecs[vectors[k].first] = {d.x, d.y, d.z};
            }
            cv.circle(o.x, o.y, 3.5, Rgb(1.0f), true);
            cells[pi].image = cv.toImage();
            // The same five vectors in the plane of N and L, as the chapter draws them (V is
            // seen end-on in the render: it points at the camera).
            const Vec3 e1 = e.at.N;
            Vec3 e2 = t.inc.L - glm::dot(t.inc.L, e1) * e1;
            e2 = glm::length(e2) > 1e-6f ? -glm::normalize(e2) : Vec3(1, 0, 0);
            Cell d = newCell("the same vectors in the plane of N and L");
            Canvas dv(W, H, Rgb(0.97f));
            const double cx = W / 2.0, cy = H - 30.0, radius = std::min(W / 2.0 - 30.0, H - 60.0);
            dv.line(30, cy, W - 30, cy, kInk, 2.0);
            dv.text("surface", W - 90, cy + 4, 60, 11, kMuted);
            const Rgb dark[] = {{0.1f, 0.1f, 0.1f}, {0.8f, 0.6f, 0.0f}, {0.1f, 0.55f, 0.8f}, {0.85f, 0.25f, 0.2f}, {0.2f, 0.6f, 0.2f}};
            for (int k = 0; k < 5; ++k) {
                const Vec3 v = vectors[k].second;
                if (glm::length(v) == 0.0f) continue;
                const double u = glm::dot(v, e2), w = glm::dot(v, e1);
                const double tx = cx + radius * u, ty = cy - radius * w;
                dv.arrow(cx, cy, tx, ty, dark[k], 2.5);
                dv.text(fmt::format("<b>{}</b>", vectors[k].first), tx + (u >= 0 ? 4 : -16), ty - 18, 30, 14, dark[k]);
            }
            dv.text(fmt::format("N·L = {:.3f}   R·V = {:.3f}   N·H = {:.3f}", t.NoL, glm::dot(R, e.at.V), glm::dot(e.at.N, Hv)),
                    10, 8, W - 20, 12, kInk);
            d.image = dv.toImage();
            cells.push_back(std::move(d));
            data["vectors"] = {{"pixel", {px, py}}, {"P", {e.at.P.x, e.at.P.y, e.at.P.z}}, {"directions", vecs}};
        } else if (kind == "polar-diffuse") {  // Fig 10-19/20/21: perfect vs directional diffuser
            const double inc = plot.value("incidence", 45.0);
            std::vector<std::vector<double>> r;
            std::vector<std::string> names;
            const Vec3 N(0, 0, 1);
            const Vec3 L(-std::sin(inc * M_PI / 180.0), 0.0f, std::cos(inc * M_PI / 180.0));
            for (const auto& sj : plot.at("sigma")) {
                const float sigma = sj.get<float>();
                std::vector<double> row;
                for (int i = 0; i <= 180; ++i) {
                    const double a = (-90.0 + i) * M_PI / 180.0;
                    const Vec3 V(static_cast<float>(std::sin(a)), 0.0f, static_cast<float>(std::cos(a)));
                    row.push_back(std::max(glm::dot(N, L), 0.0f) * orenNayarFactor(N, L, V, sigma));
                }
                r.push_back(row);
                names.push_back(sigma == 0.0f ? "Lambert (σ = 0)" : fmt::format("Oren–Nayar σ = {}", sigma));
            }
            Cell c = newCell(fmt::format("reflected intensity against the view angle, light at {}°", inc));
            Canvas cv(W, H, kPaper);
            polar(cv, {0, 0, double(W), double(H)}, r, names, inc);
            c.image = cv.toImage();
            cells.push_back(std::move(c));
        } else if (kind == "polar-specular") {  // Fig 10-26: the specular lobe (cos φ)^n
            std::vector<std::vector<double>> r;
            std::vector<std::string> names;
            const double inc = 40.0;
            for (const auto& nj : plot.at("exponents")) {
                const double n = nj.get<double>();
                std::vector<double> row;
                for (int i = 0; i <= 360; ++i) {
                    const double a = -90.0 + 0.5 * i;  // view angle from N, degrees
                    const double phi = (a - inc) * M_PI / 180.0;  // angle from R (mirror of L at −40°)
                    row.push_back(std::cos(phi) > 0 ? std::pow(std::cos(phi), n) : 0.0);
                }
                r.push_back(row);
                names.push_back(fmt::format("n = {}", n));
            }
            Cell c = newCell("(R·V)ⁿ around the mirror direction R");
            Canvas cv(W, H, kPaper);
            polar(cv, {0, 0, double(W), double(H)}, r, names, inc);
            c.image = cv.toImage();
            cells.push_back(std::move(c));
        } else if (kind == "falloff") {  // Fig 10-29/30/31: f_att against D
            Cell c = newCell("f_att = 1/(a + b·D + c·D²) against the distance D");
            Canvas cv(W, H, kPaper);
            const PlotBox b{0, 0, double(W), double(H)};
            axes(cv, b, "D", "f_att");
            std::vector<std::string> names;
            std::size_t k = 0;
            for (const auto& aj : plot.at("attenuations")) {
                const Attenuation a{aj[0].get<float>(), aj[1].get<float>(), aj[2].get<float>()};
                std::vector<Vec2> pts;
                for (int i = 0; i <= 100; ++i) {
                    const double D = 0.5 + 3.5 * i / 100.0;
                    pts.push_back(toBox(b, D, std::min(1.5, double(attenuationFactor(a, float(D)))), 0.5, 4.0, 0.0, 1.5));
                }
                cv.polyline(pts, kPlotColors[k++ % 5], 2.2);
                names.push_back(plot.at("labels")[k - 1].get<std::string>());
            }
            legend(cv, b, names);
            c.image = cv.toImage();
            cells.push_back(std::move(c));
        } else if (kind == "profile") {  // Fig 10-39/40/41, 10-44: measured intensity along a row
            const std::size_t pi = plot.value("panel", 0);
            const int row = plot.at("row");
            const int x0 = plot.value("from", 0), x1 = plot.value("to", W - 1);
            const Image& img = cells.at(pi).image;
            std::vector<double> values;
            for (int x = x0; x <= x1; ++x) {
                const std::uint8_t* p = img.pixel(x, row);
                values.push_back((p[0] + p[1] + p[2]) / 3.0);
            }
            Canvas marked(W, H, kPaper);  // mark the row on the panel
            marked.image(img, 0, 0);
            marked.line(x0, row + 0.5, x1, row + 0.5, Rgb(1.0f, 0.2f, 0.2f), 1.0);
            cells[pi].image = marked.toImage();
            Cell c = newCell(plot.value("label", std::string("intensity along the marked row")));
            Canvas cv(W, H, kPaper);
            const PlotBox b{0, 0, double(W), double(H)};
            axes(cv, b, "x (pixels)", "intensity (0–255)");
            std::vector<Vec2> pts;
            for (std::size_t i = 0; i < values.size(); ++i)
                pts.push_back(toBox(b, double(i), values[i], 0.0, double(values.size() - 1), 0.0, 255.0));
            cv.polyline(pts, kPlotColors[0], 1.8);
            c.image = cv.toImage();
            cells.push_back(std::move(c));
            data["profile"] = {{"panel", pi}, {"row", row}, {"from", x0}, {"values", values}};
        } else if (kind == "matrices") {  // Fig 10-37/38: the material and light matrices
            const Scene& s = scenes.at(plot.value("panel", 0));
            const Material& m = s.objects.at(0).material;
            const auto lights = expandLights(s.lights);
            const LightColor lc = lights.empty() ? LightColor{} : lights[0].color;
            Cell c = newCell("material [Ka; Kd; Ks] and light [Ia Id Is]");
            Canvas cv(W, H, kPaper);
            std::string mat = "<b>material</b>\n<tt>";
            for (auto [name, v] : {std::pair{"Ka", m.ka}, {"Kd", m.kd}, {"Ks", m.ks}})
                mat += fmt::format("{}  {:5.3f} {:5.3f} {:5.3f}\n", name, v.r, v.g, v.b);
            mat += fmt::format("n   {:.1f}</tt>", m.shininess);
            std::string lt = "<b>light 0</b>\n<tt>    Ia    Id    Is\n";
            for (int ch = 0; ch < 3; ++ch)
                lt += fmt::format("{}  {:5.3f} {:5.3f} {:5.3f}\n", "RGB"[ch], lc.ia[ch], lc.id[ch], lc.is[ch]);
            lt += "</tt>";
            cv.rect(0, 0, W, H, Rgb(0.97f), true);
            cv.text(mat, 14, 12, W - 20, 13, kInk);
            cv.text(lt, 14, H / 2.0 + 4, W - 20, 13, kInk);
            c.image = cv.toImage();
            cells.push_back(std::move(c));
        } else if (kind == "channels") {  // Fig 10-13: each colour channel on its own
            const std::size_t pi = plot.value("panel", 0);
            for (int ch = 0; ch < 3; ++ch) {
                Cell c = newCell(fmt::format("{} channel of “{}”", "RGB"[ch], cells.at(pi).label));
                c.image = Image(W, H);
                for (int y = 0; y < H; ++y)
                    for (int x = 0; x < W; ++x) {
                        const std::uint8_t v = cells[pi].image.pixel(x, y)[ch];
                        std::uint8_t* q = c.image.pixel(x, y);
                        q[0] = q[1] = q[2] = v;
                    }
                cells.push_back(std::move(c));
            }
        } else {
            bad("plots", fmt::format("unknown plot kind \"{}\"", kind));
        }
    }

    // Lays the cells out under a title and captions; returns the image and fills `data`.
    Image compose(const std::vector<std::string>& numbers, const std::string& title, const std::string& en,
                  const std::string& ko, std::vector<Cell>& cells, int W, int H, json& data, int maxColumns) const {
        const int columns = std::min<int>(maxColumns, static_cast<int>(cells.size()));
        const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
        const int width = 2 * kMargin + columns * W + (columns - 1) * kGap;
        std::string nums;
        for (const auto& n : numbers) nums += (nums.empty() ? "" : ", ") + n;
        // Numbered figures are "Figure 10-29"; the unnumbered comparisons (10-microfacet) are
        // named by their title alone.
        const bool numbered = numbers.front().find_first_not_of("0123456789-") == std::string::npos;
        const std::string head = !numbered
                                     ? fmt::format("<b>Chapter 10</b>  {}", escapeMarkup(title))
                                     : fmt::format("<b>Figure {}</b>  {}", nums, escapeMarkup(title));
        Canvas probe(10, 10, kPaper);
        const double headH = probe.textHeight(head, width - 2 * kMargin, 18) +
                             probe.textHeight(escapeMarkup(en), width - 2 * kMargin, 13) +
                             (ko.empty() ? 0 : probe.textHeight(escapeMarkup(ko), width - 2 * kMargin, 14)) + 14;
        const int top = kMargin + static_cast<int>(std::ceil(headH));
        const int height = top + rows * (H + kLabel) + (rows - 1) * kGap / 2 + kMargin / 2;
        Canvas cv(width, height, kPaper);
        double y = kMargin;
        y += cv.text(head, kMargin, y, width - 2 * kMargin, 18, kInk);
        if (!ko.empty()) y += cv.text(escapeMarkup(ko), kMargin, y + 2, width - 2 * kMargin, 14, kInk) + 2;
        cv.text(escapeMarkup(en), kMargin, y + 2, width - 2 * kMargin, 13, kMuted);
        json panels = json::array();
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
            Cell& c = cells[i];
            c.x = kMargin + col * (W + kGap);
            c.y = top + row * (H + kLabel + kGap / 2);
            cv.image(c.image, c.x, c.y);
            cv.rect(c.x - 0.5, c.y - 0.5, W + 1, H + 1, Rgb(0.8f), false);
            cv.text(escapeMarkup(c.label), c.x, c.y + H + 4, W, 12, kInk, Align::Center);
            json p = {{"label", c.label}, {"kind", c.kind}, {"rect", {c.x, c.y, W, H}}};
            if (!c.command.empty()) p["command"] = c.command;
            panels.push_back(p);
        }
        data["panels"] = panels;
        data["width"] = width;
        data["height"] = height;
        return cv.toImage();
    }

    GalleryResult run(const std::vector<FigureSpec>& figures) {
        GalleryResult result;
        fs::create_directories(o_.outDir);
        json manifest = json::array();
        int done = 0;
        for (const FigureSpec& f : figures) {
            const std::string stem = fileStem(f.numbers);
            if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), stem, f.title);
            json entry = {{"numbers", f.numbers}, {"title", f.title}, {"caption_en", f.captionEn}, {"caption_ko", f.captionKo},
                          {"explain", f.explain}, {"scene", f.scene.empty() ? std::string() : fmt::format("scenes/gallery/{}", f.scene)}};
            json data;
            const Rendered rendered = renderPanels(f);
            std::vector<Cell> cs = cells(f, rendered, data);
            const Image img = compose(f.numbers, f.title, f.captionEn, f.captionKo, cs, f.panelW, f.panelH, data, f.columns);
            const std::string file = fmt::format("{}.png", stem);
            writePngAtomic((fs::path(o_.outDir) / file).string(), img);
            result.files.push_back(file);
            entry["file"] = file;
            entry["data"] = data;
            entry["command"] = fmt::format("shadelab gallery -o DIR --only {}", f.numbers.front());
            // Figures that share an image are also written singly: each with its own panels.
            json singles = json::array();
            if (f.numbers.size() > 1)
                for (const std::string& n : f.numbers) {
                    json sd;
                    std::vector<Cell> own = cells(f, rendered, sd, n);
                    const std::string sf = fmt::format("fig{}.png", padded(n));
                    if (own.empty()) {  // nothing of its own: the shared image stands for it
                        writePngAtomic((fs::path(o_.outDir) / sf).string(), img);
                        result.files.push_back(sf);
                        singles.push_back({{"number", n}, {"file", sf}, {"shared", true}, {"width", data["width"]},
                                           {"height", data["height"]}});
                        continue;
                    }
                    std::string en = f.captionEn, ko = f.captionKo;
                    for (const auto& p : f.panels)
                        if (p.figure == n) {
                            if (!p.captionEn.empty()) en = p.captionEn;
                            if (!p.captionKo.empty()) ko = p.captionKo;
                        }
                    const Image single = compose({n}, f.title, en, ko, own, f.panelW, f.panelH, sd, f.columns);
                    writePngAtomic((fs::path(o_.outDir) / sf).string(), single);
                    result.files.push_back(sf);
                    singles.push_back({{"number", n}, {"file", sf}, {"caption_en", en}, {"caption_ko", ko},
                                       {"width", sd["width"]}, {"height", sd["height"]}});
                }
            entry["singles"] = singles;
            manifest.push_back(entry);
            ++done;
        }
        if (o_.progress) o_.progress(done, static_cast<int>(figures.size()), "", "");
        writeText("gallery.json", json({{"backend", o_.backend}, {"figures", manifest}}).dump(1));
        result.files.push_back("gallery.json");
        writeText("index.html", html(manifest));
        result.files.push_back("index.html");
        return result;
    }

    void writeText(const std::string& name, const std::string& text) const {
        writeFileAtomic((fs::path(o_.outDir) / name).string(), text);
    }

    static std::string joined(const json& items, const char* sep) {
        std::string r;
        for (const auto& n : items) {
            if (!r.empty()) r.append(sep);
            r.append(n.get<std::string>());
        }
        return r;
    }

    static std::string esc(const std::string& s) {
        std::string r;
        for (char c : s) {
            switch (c) {
                case '<': r += "&lt;"; break;
                case '>': r += "&gt;"; break;
                case '&': r += "&amp;"; break;
                case '"': r += "&quot;"; break;
                default: r += c;
            }
        }
        return r;
    }

    std::string html(const json& figures) const {
        std::ostringstream h;
        h << R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>shadelab — the chapter's figures (Lighting and Shading)</title>
<style>
 body { font-family: "DejaVu Sans", "Noto Sans CJK KR", sans-serif; margin: 0; color: #1a1a1f; background: #f4f4f6; }
 header { background: #22242c; color: #fff; padding: 24px 32px; }
 header h1 { margin: 0 0 6px 0; font-size: 24px; } header p { margin: 0; color: #c8cad4; }
 nav { padding: 12px 32px; background: #fff; border-bottom: 1px solid #ddd; line-height: 1.9; }
 nav a { margin-right: 12px; color: #3050a0; text-decoration: none; white-space: nowrap; }
 main { padding: 8px 32px 40px; max-width: 1400px; }
 section { background: #fff; border-radius: 8px; padding: 20px 24px; margin: 20px 0; box-shadow: 0 1px 3px rgba(0,0,0,.08); }
 h2 { margin: 0 0 4px 0; font-size: 19px; } .ko { font-size: 16px; margin: 2px 0; } .en { color: #555; margin: 2px 0 12px; }
 img { max-width: 100%; height: auto; border: 1px solid #e2e2e6; }
 .look { background: #f7f3e6; border-left: 4px solid #d9a520; padding: 8px 12px; margin: 12px 0; }
 pre { background: #f0f1f4; padding: 8px 12px; overflow-x: auto; font-size: 12px; }
 table { border-collapse: collapse; font-size: 13px; margin: 8px 0; } td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; }
 .singles a { margin-right: 10px; } footer { color: #777; padding: 0 32px 24px; font-size: 12px; }
</style></head><body>
<header><h1>Lighting and Shading — every figure, rendered by shadelab</h1>
<p>조명과 음영 · the chapter's figures, each rendered from a scene file in scenes/gallery/ (backend: )" << esc(o_.backend) << R"()</p></header>
<nav>)";
        for (const auto& f : figures) {
            const std::string nums = joined(f["numbers"], "/");
            h << "<a href=\"#" << esc(f["file"].get<std::string>()) << "\">" << esc(nums) << "</a>\n";
        }
        h << "</nav>\n<main>\n";
        for (const auto& f : figures) {
            const std::string nums = joined(f["numbers"], ", ");
            const bool numbered = nums.find_first_not_of("0123456789-, ") == std::string::npos;
            h << "<section id=\"" << esc(f["file"].get<std::string>()) << "\">\n<h2>" << (numbered ? "Figure " + esc(nums) : std::string("Chapter 10"))
              << " — "
              << esc(f["title"].get<std::string>()) << "</h2>\n";
            if (!f["caption_ko"].get<std::string>().empty())
                h << "<p class=\"ko\" lang=\"ko\">" << esc(f["caption_ko"].get<std::string>()) << "</p>\n";
            h << "<p class=\"en\">" << esc(f["caption_en"].get<std::string>()) << "</p>\n";
            h << "<img src=\"" << esc(f["file"].get<std::string>()) << "\" alt=\"Figure " << esc(nums) << "\" width=\""
              << f["data"]["width"] << "\" height=\"" << f["data"]["height"] << "\">\n";
            h << "<p class=\"look\"><b>What to look for.</b> " << esc(f["explain"].get<std::string>()) << "</p>\n";
            bool anyCommand = false;
            for (const auto& p : f["data"]["panels"]) anyCommand |= p.contains("command");
            if (anyCommand) {
                h << "<table><tr><th>panel</th><th>reproduce it alone</th></tr>\n";
                for (const auto& p : f["data"]["panels"])
                    if (p.contains("command"))
                        h << "<tr><td>" << esc(p["label"].get<std::string>()) << "</td><td><code>"
                          << esc(p["command"].get<std::string>()) << "</code></td></tr>\n";
                h << "</table>\n";
            }
            h << "<pre>" << esc(f["command"].get<std::string>()) << "</pre>\n";
            if (!f["singles"].empty()) {
                h << "<p class=\"singles\">Also singly: ";
                for (const auto& s : f["singles"])
                    h << "<a href=\"" << esc(s["file"].get<std::string>()) << "\">Figure " << esc(s["number"].get<std::string>())
                      << "</a>";
                h << "</p>\n";
            }
            h << "</section>\n";
        }
        h << R"(</main>
<footer id="status">Scene files: scenes/gallery/ in the shadelab source tree. Regenerate: <code>shadelab gallery -o DIR</code>.</footer>
<script>
 window.addEventListener('load', function () {
   var imgs = document.images, ok = 0;
   for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;
   document.body.setAttribute('data-decoded', ok + '/' + imgs.length);
 });
</script>
</body></html>
)";
        return h.str();
    }

private:
    const GalleryOptions& o_;
    std::string sceneDir_;
    std::unique_ptr<Renderer> renderer_;
};

}  // namespace

GalleryResult makeGallery(const GalleryOptions& options) {
    const std::string manifestPath = (fs::path(options.sceneDir) / "figures.json").string();
    std::vector<FigureSpec> figures = readManifest(manifestPath);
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
    Builder b(options, options.sceneDir);
    return b.run(figures);
}

}  // namespace shadelab
