// Plots of the model's functions (the diffuse and specular lobes, cosⁿ φ, the attenuation
// falloff), the GL parameter matrices, a render's colour channels, and the lighting vectors
// drawn at a probed surface point. Every plot has axes with ticks, numbers and units, and its
// legend where no curve goes: above the curves, in a corner of the polar plots' cell, or inside
// the axes over the far distances (the falloff).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include <shadelab/camera.h>
#include <shadelab/error.h>
#include <shadelab/light.h>
#include <shadelab/microfacet.h>
#include <shadelab/probe.h>
#include <shadelab/scene.h>

#include "gallery/figure.h"
#include <shadelab/i18n_format.h>

namespace shadelab::gallery {

using nlohmann::json;

void Cell::take(const Canvas& canvas) {
    image = canvas.toImage();
    texts.insert(texts.end(), canvas.texts().begin(), canvas.texts().end());
    fonts.insert(canvas.fonts().begin(), canvas.fonts().end());
}

Cell FigureContext::cell(const json& plot, const std::string& kind, const std::string& label, const std::string& alt) const {
    Cell c;
    c.kind = kind;
    // The manifest's label in the image's language; else the plot's own, which the catalogue
    // has in every language (an English "label" is not drawn on a Korean image).
    const char* key = i18n::language() == Language::Korean ? "label_ko" : "label";
    c.label = plot.contains(key) ? plot[key].get<std::string>() : label;
    c.figure = plot.value("figure", std::string());
    c.alt = alt;
    return c;
}


Vec2 Axes::at(double u, double v) const {
    const double px = plotLeft() + (u - u0) / (u1 - u0) * (plotRight() - plotLeft());
    const double py = plotBottom() - (v - v0) / (v1 - v0) * (plotBottom() - plotTop());
    return {static_cast<float>(px), static_cast<float>(py)};
}

void drawAxes(Canvas& c, const Axes& a, const std::string& xLabel, const std::string& yLabel, double uStep, double vStep,
              const char* uFormat, const char* vFormat) {
    c.rect(a.box.x, a.box.y, a.box.w, a.box.h, kPlotBack, true);
    const double l = a.plotLeft(), r = a.plotRight(), t = a.plotTop(), b = a.plotBottom();
    const Rgb grid(0.88f);
    // Ticks at multiples of the step (the first at or after the axis' start).
    for (double u = std::ceil(a.u0 / uStep - 1e-9) * uStep; u <= a.u1 + 1e-9 * uStep; u += uStep) {
        const Vec2 p = a.at(u, a.v0);
        c.line(p.x, t, p.x, b, grid, 0.8);
        c.line(p.x, b, p.x, b + 4, kInk, 1.0);
        c.text(escapeMarkup(fmt::format(fmt::runtime(uFormat), std::abs(u) < 1e-12 ? 0.0 : u)), p.x - 30, b + 3, 60, 11, kMuted,
               Align::Center);
    }
    for (double v = std::ceil(a.v0 / vStep - 1e-9) * vStep; v <= a.v1 + 1e-9 * vStep; v += vStep) {
        const Vec2 p = a.at(a.u0, v);
        c.line(l, p.y, r, p.y, grid, 0.8);
        c.line(l - 4, p.y, l, p.y, kInk, 1.0);
        c.text(escapeMarkup(fmt::format(fmt::runtime(vFormat), std::abs(v) < 1e-12 ? 0.0 : v)), a.box.x + 2, p.y - 8, l - a.box.x - 7, 11,
               kMuted, Align::Right);
    }
    c.line(l, b, r, b, kInk, 1.2);
    c.line(l, t, l, b, kInk, 1.2);
    c.text(escapeMarkup(xLabel), l, b + 18, r - l, 12, kInk, Align::Center);
    c.text(escapeMarkup(yLabel), l + 6, t + 2, r - l - 12, 12, kInk);
}

void drawLegend(Canvas& c, double right, double top, const std::vector<std::string>& names, const std::vector<Rgb>& colors) {
    // At 11 units, or smaller where the longest name would push the box past the drawing's
    // left edge (a long English name in a narrow cell).
    double size = 11, w = 0;
    for (;; size -= 0.5) {
        w = 0;
        for (const auto& n : names) w = std::max(w, c.textWidth(escapeMarkup(n), size));
        if (w + 34 <= right - 4 || size <= 7) break;
    }
    const double boxW = std::min(w + 34, right - 2), boxH = 15.0 * static_cast<double>(names.size()) + 6;
    c.rect(right - boxW, top, boxW, boxH, Rgb(1.0f), true);
    c.rect(right - boxW, top, boxW, boxH, Rgb(0.8f), false);
    for (std::size_t i = 0; i < names.size(); ++i) {
        const double y = top + 4 + 15.0 * static_cast<double>(i);
        c.line(right - boxW + 6, y + 7, right - boxW + 24, y + 7, colors[i % colors.size()], 2.5);
        c.text(escapeMarkup(names[i]), right - boxW + 28, y, w + 4, size, kInk);
    }
}

namespace {

// World points to a panel's pixels, through its scene's camera (and an object's transform).
struct PanelView {
    Mat4 m;
    double W, H;  ///< the panel's size in the units drawn in
    PanelView(const Scene& s, double w, double h) : m(projectionMatrix(s.camera, float(w / h)) * viewMatrix(s.camera)), W(w), H(h) {}
    PanelView(const Mat4& matrix, double w, double h) : m(matrix), W(w), H(h) {}
    PanelView of(const Object& o) const { return {m * modelMatrix(o.transform), W, H}; }
    /// False for a point behind the camera.
    bool project(Vec3 p, Vec2& out) const {
        const Vec4 c4 = m * Vec4(p, 1.0f);
        if (c4.w <= 1e-4f) return false;
        out = Vec2((c4.x / c4.w + 1.0f) * 0.5f * float(W), (1.0f - c4.y / c4.w) * 0.5f * float(H));
        return true;
    }
};

std::vector<Rgb> palette(std::size_t n) {
    std::vector<Rgb> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(kPlotColors[i % 5]);
    return out;
}

// A polar plot's curves: none of them red, yellow or black, the colours of R, L and N drawn
// with them, so that a curve never reads as one of the vectors (its lobe around R least of all).
const Rgb kPolarColors[] = {{0.2f, 0.45f, 0.85f}, {0.15f, 0.6f, 0.3f}, {0.62f, 0.28f, 0.72f}, {0.3f, 0.3f, 0.33f}};

// A box a name or a legend takes, in the drawing's units.
struct Box {
    double x, y, w, h;
    bool overlaps(const Box& o, double gap = 0) const {
        return x < o.x + o.w + gap && o.x < x + w + gap && y < o.y + o.h + gap && o.y < y + h + gap;
    }
};
// A legend's name may take more than one line ("\n" between them), each after the first under it.
std::vector<std::string> linesOf(const std::string& name) {
    std::vector<std::string> out;
    for (std::size_t from = 0;;) {
        const std::size_t to = name.find('\n', from);
        out.push_back(name.substr(from, to == std::string::npos ? std::string::npos : to - from));
        if (to == std::string::npos) return out;
        from = to + 1;
    }
}
// The lines of the legend's row that begins at name `first`: its tallest name's.
std::size_t rowLines(const std::vector<std::string>& names, std::size_t first, std::size_t columns) {
    std::size_t most = 1;
    for (std::size_t i = first; i < std::min(names.size(), first + columns); ++i) most = std::max(most, linesOf(names[i]).size());
    return most;
}
// A legend of coloured lines and names at 11 units in a grid of `columns` columns, its top right
// corner at (right, top): the box it takes (legendBox) and the legend drawn in it (drawLegendGrid).
Box legendBox(Canvas& c, const std::vector<std::string>& names, std::size_t columns, double right, double top) {
    double w = 0;
    std::size_t lines = 0;
    for (const auto& n : names)
        for (const auto& l : linesOf(n)) w = std::max(w, c.textWidth(escapeMarkup(l), 11));
    for (std::size_t first = 0; first < names.size(); first += columns) lines += rowLines(names, first, columns);
    const double cellW = w + 34;
    return {right - cellW * double(columns), top, cellW * double(columns), 15.0 * double(lines) + 6};
}
void drawLegendGrid(Canvas& c, const Box& box, const std::vector<std::string>& names, std::size_t columns, const Rgb (&colors)[4]) {
    c.rect(box.x, box.y, box.w, box.h, Rgb(1.0f), true);
    c.rect(box.x, box.y, box.w, box.h, Rgb(0.8f), false);
    const double cellW = box.w / double(columns);
    double y = box.y + 4;
    for (std::size_t first = 0; first < names.size(); first += columns) {
        for (std::size_t i = first; i < std::min(names.size(), first + columns); ++i) {
            const double x = box.x + cellW * double(i - first);
            c.line(x + 6, y + 7, x + 24, y + 7, colors[i % 4], 2.5);
            const std::vector<std::string> lines = linesOf(names[i]);
            for (std::size_t k = 0; k < lines.size(); ++k) c.text(escapeMarkup(lines[k]), x + 28, y + 15.0 * double(k), cellW - 30, 11, kInk);
        }
        y += 15.0 * double(rowLines(names, first, columns));
    }
}

// A polar plot of intensity against the angle from the normal, in the plane of incidence: the
// surface is the horizontal line, N points up, the light comes in at `incidenceDeg` from the
// left. Rings at 25 %, 50 %, 75 % and 100 % of the peak, angle ticks every 30°. The marks:
// the mirror direction (dashed, its name `mirror`), and views V1, V2, … (dashed grey lines at
// their angles from N, negative on the light's side, each named past the outer ring, where no
// curve goes). The half disc is as large as the cell holds with the legend in a corner or a
// strip above it and every name clear of the legend, the edges and one another.
struct PolarMarks {
    const char* mirror = nullptr;
    std::vector<double> views;
};
// Where polar() put its centre (on the surface line) and the radius of 100 %.
struct PolarFrame {
    double cx, cy, R;
};

PolarFrame polar(Canvas& c, PlotBox b, const std::vector<std::vector<double>>& r, const std::vector<std::string>& names,
                 double incidenceDeg, const PolarMarks& marks = {}) {
    c.rect(b.x, b.y, b.w, b.h, kPlotBack, true);
    const double cx = b.x + b.w / 2, cy = b.y + b.h - 24;
    const double inc = incidenceDeg * M_PI / 180.0;
    struct Label {
        std::string markup;
        Box box;
        double size;
        Rgb color;
    };
    auto at = [&](double rad, double a) { return Vec2(float(cx + rad * std::sin(a)), float(cy - rad * std::cos(a))); };
    // Every name drawn outside the curves, for a radius R: the box of each.
    auto labels = [&](double R) {
        std::vector<Label> out;
        auto centred = [&](const std::string& m, double x, double y, double size, Rgb col) {
            const double w = c.textWidth(m, size) + 2, h = 1.35 * size;
            out.push_back({m, {x - w / 2, y - h / 2, w, h}, size, col});
        };
        // Just past the end of a direction at angle a: the box's nearest side `gap` beyond it.
        auto past = [&](const std::string& m, double rad, double a, double gap, double size, Rgb col) {
            const double w = c.textWidth(m, size) + 2, h = 1.35 * size;
            const Vec2 p = at(rad + gap + 0.5 * (w * std::abs(std::sin(a)) + h * std::abs(std::cos(a))), a);
            out.push_back({m, {p.x - w / 2, p.y - h / 2, w, h}, size, col});
        };
        for (int k = 2; k <= 4; k += 2) centred(fmt::format("{}%", 25 * k), cx + R * k / 4.0, cy + 10, 11, kMuted);
        for (int deg = -60; deg <= 60; deg += 30)
            if (deg != 0) {
                const Vec2 p = at(R + 15, deg * M_PI / 180.0);
                centred(fmt::format("{}°", deg), p.x, p.y, 11, kMuted);
            }
        const double nTop = cy - R * 1.02;
        out.push_back({"<b>N</b>", {cx + 4, nTop - 8, c.textWidth("<b>N</b>", 12) + 2, 16}, 12, kVecN});
        if (incidenceDeg >= 0) {
            // L's name on the side of its tip towards N, clear of a view line beside it.
            const Vec2 tip = at(R, -inc);
            const double w = c.textWidth("<b>L</b>", 12) + 2;
            out.push_back({"<b>L</b>", {tip.x + 5, tip.y - 17, w, 16}, 12, kVecL});
            if (marks.mirror) past(fmt::format("<b>{}</b>", marks.mirror), R, inc, 3, 12, kVecR);
        }
        int k = 0;
        for (double v : marks.views) {
            const std::string m = fmt::format("<b>V{}</b>", ++k);
            if (std::abs(v) < 8) {  // along N: beside N's name, on the other side of the axis
                const double w = c.textWidth(m, 12) + 2;
                out.push_back({m, {cx - 4 - w, nTop - 8, w, 16}, 12, kInk});
            } else {
                past(m, R + 18, v * M_PI / 180.0, 3, 12, kInk);
            }
        }
        return out;
    };
    // The largest R at which every name and the outer ring stay in the cell, off the legend and
    // off one another, for each way of laying the legend out; the best of them.
    double R = 0;
    std::size_t columns = 1;
    Box legend{};
    for (std::size_t cols = 1; cols <= names.size(); ++cols) {
        const Box lb = legendBox(c, names, cols, b.x + b.w - 6, b.y + 6);
        if (lb.x < b.x + 4) break;
        for (double rad = std::min(b.w / 2 - 8, b.h - 30); rad > 20; rad -= 1) {
            const std::vector<Label> ls = labels(rad);
            bool fits = true;
            for (std::size_t i = 0; fits && i < ls.size(); ++i) {
                const Box& q = ls[i].box;
                fits = q.x >= b.x + 3 && q.x + q.w <= b.x + b.w - 3 && q.y >= b.y + 2 && !q.overlaps(lb, 2);
                for (std::size_t j = 0; fits && j < i; ++j) fits = !q.overlaps(ls[j].box, 2);
            }
            for (int i = 0; fits && i <= 90; ++i) {  // the outer ring, off the legend
                const Vec2 p = at(rad + 2, (-90.0 + 2.0 * i) * M_PI / 180.0);
                fits = !Box{p.x - 1, p.y - 1, 2, 2}.overlaps(lb);
            }
            if (!fits) continue;
            if (rad > R + 0.5) R = rad, columns = cols, legend = lb;
            break;
        }
    }
    if (R == 0) R = 20, legend = legendBox(c, names, 1, b.x + b.w - 6, b.y + 6);  // a cell too small for any: at least drawn
    for (int k = 1; k <= 4; ++k) c.arc(cx, cy, R * k / 4.0, M_PI, 2 * M_PI, Rgb(0.85f), 0.8);
    for (int deg = -60; deg <= 60; deg += 30) {  // ±90° lie on the surface line
        const Vec2 p = at(R, deg * M_PI / 180.0);
        c.line(cx, cy, p.x, p.y, Rgb(0.88f), 0.8);
    }
    c.line(b.x + 8, cy, b.x + b.w - 8, cy, kInk, 1.5);  // the surface
    c.text(escapeMarkup(trc("gallery", "surface")), b.x + 8, cy + 4, 120, 11, kMuted);
    for (double v : marks.views)  // under the curves: the curves are what is measured along them
        if (std::abs(v) >= 8) {     // (a view along N is N's arrow)
            const Vec2 p = at(R + 18, v * M_PI / 180.0);
            c.dashed(cx, cy, p.x, p.y, kMuted, 1.0);
        }
    c.arrow(cx, cy, cx, cy - R * 1.02, kVecN, 1.2);
    if (incidenceDeg >= 0) {  // the incoming light, and its mirror direction
        // L as the chapter defines it: from the surface towards the light.
        const Vec2 l = at(R, -inc);
        c.arrow(cx, cy, l.x, l.y, kVecL, 2.0);
        if (marks.mirror) {
            const Vec2 m = at(R, inc);
            c.dashed(cx, cy, m.x, m.y, kVecR, 1.2);
        }
    }
    double peak = 0.0;
    for (const auto& s : r)
        for (double v : s) peak = std::max(peak, v);
    for (std::size_t k = 0; k < r.size(); ++k) {
        std::vector<Vec2> pts;
        const std::size_t n = r[k].size();
        for (std::size_t i = 0; i < n; ++i) {
            const double a = -M_PI / 2 + M_PI * static_cast<double>(i) / static_cast<double>(n - 1);  // −90° … 90°
            pts.push_back(at(R * r[k][i] / std::max(peak, 1e-9), a));
        }
        c.polyline(pts, kPolarColors[k % 4], 2.2);
    }
    for (const Label& l : labels(R)) c.text(l.markup, l.box.x, l.box.y, l.box.w + 2, l.size, l.color, Align::Left);
    drawLegendGrid(c, legend, names, columns, kPolarColors);
    return {cx, cy, R};
}

// Fig 10-14: N, L, V, R, H at a real surface point, over the render and in the plane of N and L
// with the angles θ (N to L, N to R) and φ (R to V). The scene puts the light in the plane of N
// and V at that point, so the drawing is true to the printed numbers; the data records how far
// V is out of the plane.
void vectors(const json& plot, FigureContext& fc) {
    const double W = fc.drawW(), H = fc.drawH();
    const std::size_t pi = plot.value("panel", 0);
    const int px = fc.px(plot.at("pixel")[0]), py = fc.px(plot.at("pixel")[1]);
    const Scene& s = fc.scenes.at(pi);
    const ProbeResult r = probePixel(s, px, py);
    if (!r.hit || r.evaluations.empty() || r.evaluations[0].lights.empty())
        throw InputError(fmt::format("figure {}: vectors: pixel {},{} shows no lit surface", fc.figure.numbers.front(), px, py));
    const Evaluation& e = r.evaluations[0];
    const LightTerms& t = e.lights[0];
    const Vec3 N = e.at.N, L = t.inc.L, V = e.at.V;
    const Vec3 R = 2.0f * glm::dot(N, L) * N - L;  // R and H as the chapter defines them
    const Vec3 Hv = glm::normalize(L + V);
    const std::pair<const char*, Vec3> vecs[] = {{"N", N}, {"L", L}, {"V", V}, {"R", R}, {"H", Hv}};
    const Rgb mark(0.95f);  // below 255: the exposure rule counts what is drawn on a render too
    const Rgb dark[] = {kVecN, kVecL, kVecV, kVecR, kVecH};

    // On the render only the point: the plane of N, L and V contains the eye, so seen from
    // the eye all five vectors lie along one line through it.
    Canvas cv = fc.canvas(kPaper);
    cv.image(fc.cells[pi].image, 0, 0);
    Vec2 o;
    PanelView(s, W, H).project(e.at.P, o);  // in front of the camera: the probe hit it
    json dirs;
    for (int k = 0; k < 5; ++k) dirs[vecs[k].first] = {vecs[k].second.x, vecs[k].second.y, vecs[k].second.z};
    cv.circle(o.x, o.y, 7, mark, false);
    cv.circle(o.x, o.y, 2, mark, true);
    cv.text("<b>P</b>", o.x + 9, o.y - 20, 30, 14, mark);
    fc.cells[pi].take(cv);
    fc.cells[pi].marks.push_back("point");
    fc.cells[pi].alt = trf("the lit sphere with the probed point P (pixel {}, {}) marked", px, py);

    // In the plane of N and L: e1 = N up, e2 along the surface, away from L.
    Vec3 e2 = L - glm::dot(L, N) * N;
    e2 = glm::length(e2) > 1e-6f ? -glm::normalize(e2) : Vec3(1, 0, 0);
    const float outOfPlane = glm::dot(V, glm::normalize(glm::cross(N, e2)));
    const double theta = std::acos(std::clamp(double(glm::dot(N, L)), -1.0, 1.0)) * 180.0 / M_PI;
    const double phi = std::acos(std::clamp(double(glm::dot(R, V)), -1.0, 1.0)) * 180.0 / M_PI;
    Cell d = fc.cell(plot, "diagram", tr("the same vectors in the plane of N, L and V"),
                     trf("N up from the surface; L at θ = {:.0f}° on one side, R at θ on the other, V at φ = {:.0f}° "
                         "from R, H between L and V",
                         theta, phi));
    Canvas dv = fc.canvas(kPlotBack);
    const double cx = W / 2.0, cy = H - 40.0, radius = std::min(W / 2.0 - 40.0, H - 90.0);
    dv.line(30, cy, W - 30, cy, kInk, 2.0);
    dv.text(escapeMarkup(trc("gallery", "surface")), W - 130, cy + 4, 100, 11, kMuted, Align::Right);
    auto dir2 = [&](Vec3 v) { return std::atan2(double(glm::dot(v, e2)), double(glm::dot(v, N))); };  // angle from N, + towards R
    auto arcBetween = [&](double a0, double a1, double rad, Rgb col, const std::string& label) {
        // Screen angle of a direction at angle a from N: −90° (up) + a.
        dv.arc(cx, cy, rad, -M_PI / 2 + std::min(a0, a1), -M_PI / 2 + std::max(a0, a1), col, 1.5);
        const double mid = -M_PI / 2 + (a0 + a1) / 2;
        dv.text(label, cx + (rad + 12) * std::cos(mid) - 10, cy + (rad + 12) * std::sin(mid) - 9, 20, 13, col, Align::Center);
    };
    arcBetween(dir2(N), dir2(L), radius * 0.32, kVecL, "θ");
    arcBetween(dir2(N), dir2(R), radius * 0.32, kVecR, "θ");
    arcBetween(dir2(R), dir2(V), radius * 0.58, kVecV, "φ");
    for (int k = 0; k < 5; ++k) {
        const Vec3 v = vecs[k].second;
        const double u = glm::dot(v, e2), w = glm::dot(v, N);
        const double tx = cx + radius * u, ty = cy - radius * w;
        dv.arrow(cx, cy, tx, ty, dark[k], 2.5);
        dv.text(fmt::format("<b>{}</b>", vecs[k].first), tx + (u >= 0 ? 4 : -16), ty - 18, 30, 14, dark[k]);
    }
    dv.text(fmt::format("θ = {:.1f}°: N·L = cos θ = {:.3f}\nφ = {:.1f}°: R·V = cos φ = {:.3f}\nN·H = {:.3f}", theta, t.NoL, phi,
                        glm::dot(R, V), glm::dot(N, Hv)),
            10, 8, W - 20, 12, kInk);
    d.take(dv);
    fc.cells.push_back(std::move(d));
    fc.data["vectors"] = {{"pixel", {px, py}},           {"P", {e.at.P.x, e.at.P.y, e.at.P.z}}, {"directions", dirs},
                          {"theta_deg", theta},          {"phi_deg", phi},
                          {"v_out_of_plane", outOfPlane}};
}

void polarDiffuse(const json& plot, FigureContext& fc) {
    const double inc = plot.value("incidence", 45.0);
    std::vector<std::vector<double>> r;
    std::vector<std::string> names;
    const Vec3 N(0, 0, 1);
    const Vec3 L(static_cast<float>(-std::sin(inc * M_PI / 180.0)), 0.0f, static_cast<float>(std::cos(inc * M_PI / 180.0)));
    for (const auto& sj : plot.at("sigma")) {
        const float sigma = sj.get<float>();
        // Albedo matched: each rough surface's Kd divided by its A, so that all agree seen along N.
        const double matched = 1.0 / orenNayarFactor(N, L, N, sigma);
        std::vector<double> row;
        for (int i = 0; i <= 180; ++i) {
            const double a = (-90.0 + i) * M_PI / 180.0;
            const Vec3 V(static_cast<float>(std::sin(a)), 0.0f, static_cast<float>(std::cos(a)));
            row.push_back(std::max(glm::dot(N, L), 0.0f) * orenNayarFactor(N, L, V, sigma) * matched);
        }
        r.push_back(row);
        names.push_back(sigma == 0.0f ? tr("Lambert") : trf("Oren–Nayar σ = {}, Kd / A", sigma));
    }
    Cell c = fc.cell(plot, "plot", trf("reflected radiance against the view angle, light at {}°", inc),
                     tr("polar plot: Lambert's reflection is a half circle, the same in every direction; the rough (Oren–Nayar) "
                        "surfaces reflect more back towards the light"));
    Canvas cv = fc.canvas(kPaper);
    polar(cv, {0, 0, fc.drawW(), fc.drawH()}, r, names, inc);
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

void polarSpecular(const json& plot, FigureContext& fc) {
    std::vector<std::vector<double>> r;
    std::vector<std::string> names;
    const double inc = plot.value("incidence", 40.0);
    for (const auto& nj : plot.at("exponents")) {
        const double n = nj.get<double>();
        std::vector<double> row;
        for (int i = 0; i <= 360; ++i) {
            const double a = -90.0 + 0.5 * i;             // view angle from N, degrees
            const double phi = (a - inc) * M_PI / 180.0;  // angle from R, the mirror of L
            row.push_back(std::cos(phi) > 0 ? std::pow(std::cos(phi), n) : 0.0);
        }
        r.push_back(row);
        names.push_back(fmt::format("n = {}", n));
    }
    Cell c = fc.cell(plot, "plot", tr("(R·V)ⁿ = cosⁿ φ around the mirror direction R"),
                     tr("polar plot: lobes around the mirror direction R, narrower as the exponent n grows"));
    Canvas cv = fc.canvas(kPaper);
    polar(cv, {0, 0, fc.drawW(), fc.drawH()}, r, names, inc, {.mirror = "R", .views = {}});
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-21: a perfect diffuser against a directional one, in the chapter's sense: seen from the
// direction it scatters into (around the mirror direction R) the directional diffuser is
// brighter. Lambert: Kd·cos θ; the directional diffuser: Kd·cos θ + Ks·cosⁿ φ, a broad lobe
// around R on a smaller diffuse part ("directional": [Kd, Ks, n]). The views of the rendered
// panels are marked V1, V2, … at their angles from N ("views", degrees, negative on the light's
// side).
void polarDirectional(const json& plot, FigureContext& fc) {
    const double inc = plot.value("incidence", 45.0), kdL = plot.value("lambert", 0.6);
    const json& d = plot.at("directional");
    const double kd = d[0].get<double>(), ks = d[1].get<double>(), n = d[2].get<double>();
    const double cosI = std::cos(inc * M_PI / 180.0);
    std::vector<std::vector<double>> r(2);
    for (int i = 0; i <= 360; ++i) {
        const double a = -90.0 + 0.5 * i;  // view angle from N, degrees
        const double c = std::cos((a - inc) * M_PI / 180.0);
        r[0].push_back(kdL * cosI);
        r[1].push_back(kd * cosI + ks * (c > 0 ? std::pow(c, n) : 0.0));
    }
    const std::vector<std::string> names = {tr("perfect diffuser (Lambert)"), trf("directional diffuser:\nKd·(N·L) + Ks·(R·V)ⁿ, n = {:g}", n)};
    Cell c = fc.cell(plot, "plot", trf("reflected light against the view direction, light at {}°", inc),
                     tr("polar plot: the perfect diffuser is a half circle, the same in every direction; the directional "
                        "diffuser leans towards the mirror direction R, brightest seen from there"));
    Canvas cv = fc.canvas(kPaper);
    PolarMarks marks{.mirror = "R", .views = {}};
    // The rendered panels' views.
    for (const auto& v : plot.value("views", json::array())) marks.views.push_back(v.get<double>());
    polar(cv, {0, 0, fc.drawW(), fc.drawH()}, r, names, inc, marks);
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-35: the components of eq. 10.7 at one surface point lit at `incidence`, against the view
// direction, with the material and light of a rendered panel (its red channel, D = 0 attenuation
// aside): ambient Ka·Ia and diffuse Kd·Id·cos θ are the same seen from anywhere (half circles),
// specular Ks·Is·cosⁿ φ is a lobe around R, and the reflected light is their sum.
void polarComponents(const json& plot, FigureContext& fc) {
    const double inc = plot.value("incidence", 45.0);
    const Scene& s = fc.scenes.at(plot.value("panel", 0));
    if (s.objects.empty() || s.lights.empty())
        throw InputError(fmt::format("figure {}: polar-components: the panel's scene needs an object and a light", fc.figure.numbers.front()));
    const Material& m = s.objects.front().material;
    const LightColor lc = std::visit([](const auto& l) { return l.color; }, s.lights.front());
    const double ambient = double(m.ka.r) * (lc.ia.r + s.ambient.r);
    const double diffuse = double(m.kd.r) * lc.id.r * std::cos(inc * M_PI / 180.0);
    std::vector<std::vector<double>> r(4);
    for (int i = 0; i <= 360; ++i) {
        const double a = -90.0 + 0.5 * i;  // view angle from N, degrees
        const double c = std::cos((a - inc) * M_PI / 180.0);
        const double specular = double(m.ks.r) * lc.is.r * (c > 0 ? std::pow(c, double(m.shininess)) : 0.0);
        r[0].push_back(ambient);
        r[1].push_back(diffuse);
        r[2].push_back(specular);
        r[3].push_back(ambient + diffuse + specular);
    }
    // The terms' names alone: the panels beside the plot are labelled with their formulas.
    const std::vector<std::string> names = {tr("ambient"), tr("diffuse"), tr("specular"), tr("sum")};
    Cell c = fc.cell(plot, "plot", trf("the components against the view direction, light at {}°", inc),
                     tr("polar plot: ambient and diffuse are half circles, the same seen from any direction; specular is a lobe "
                        "around the mirror direction R; their sum is the half circle with the lobe on it"));
    Canvas cv = fc.canvas(kPaper);
    polar(cv, {0, 0, fc.drawW(), fc.drawH()}, r, names, inc, {.mirror = "R", .views = {}});
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-27: the cosine law of Phong's model, cosⁿ φ against φ.
void cosinePower(const json& plot, FigureContext& fc) {
    Cell c = fc.cell(plot, "plot", tr("cosⁿ φ against φ, the angle between R and V"),
                     tr("curves of cos to the power n against the angle φ: the larger n, the narrower the peak at φ = 0"));
    Canvas cv = fc.canvas(kPaper);
    std::vector<std::string> names;
    for (const auto& nj : plot.at("exponents")) names.push_back(fmt::format("n = {}", nj.get<double>()));
    Axes a{{0, 0, fc.drawW(), fc.drawH()}, -90, 90, 0, 1};
    a.top = 14 + 15.0 * static_cast<double>(names.size()) + 10;
    drawAxes(cv, a, tr("φ (degrees)"), "", 30, 0.25, "{:g}°", "{:.2f}");
    cv.text("cosⁿ φ", 4, a.plotTop() - 24, 60, 12, kInk);
    std::size_t k = 0;
    for (const auto& nj : plot.at("exponents")) {
        const double n = nj.get<double>();
        std::vector<Vec2> pts;
        for (int i = 0; i <= 360; ++i) {
            const double deg = -90.0 + 0.5 * i;
            pts.push_back(a.at(deg, std::pow(std::max(0.0, std::cos(deg * M_PI / 180.0)), n)));
        }
        cv.polyline(pts, kPlotColors[k++ % 5], 2.0);
    }
    drawLegend(cv, a.plotRight(), 6, names, palette(names.size()));
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-29/30/31: f_att against D over the distances the renders sample ("at": the cards at
// D = 1, 2, 3, 4, each a dot on every curve), a tenth of a unit beyond them on either side; the
// f axis up to the next quarter above the highest curve, so that every curve is whole. Without
// "at", from `height` (the floor straight below the light; 1 without one) to D = 4.
void falloff(const json& plot, FigureContext& fc) {
    Cell c = fc.cell(plot, "plot", tr("f_att = 1/(a + b·D + c·D²) against the distance D"),
                     tr("three falloff curves against the distance from the light, with ticks: quadratic falls fastest, linear "
                        "slowest"));
    Canvas cv = fc.canvas(kPaper);
    const double height = plot.value("height", 1.0);
    std::vector<std::string> names;
    const char* key = i18n::language() == Language::Korean && plot.contains("labels_ko") ? "labels_ko" : "labels";
    for (const auto& l : plot.at(key)) names.push_back(l.get<std::string>());
    std::vector<double> at;
    for (const auto& d : plot.value("at", json::array())) at.push_back(d.get<double>());
    const double lo = at.empty() ? (height > 0 ? height : 1.0) : *std::min_element(at.begin(), at.end()) - 0.1;
    const double hi = at.empty() ? 4.0 : *std::max_element(at.begin(), at.end()) + 0.1;
    std::vector<Attenuation> atts;
    for (const auto& aj : plot.at("attenuations")) atts.push_back({aj[0].get<float>(), aj[1].get<float>(), aj[2].get<float>()});
    auto dAt = [&](int i) { return lo + (hi - lo) * i / 400.0; };
    double top = 0;
    for (const Attenuation& att : atts)
        for (int i = 0; i <= 400; ++i) top = std::max(top, double(attenuationFactor(att, float(dAt(i)))));
    Axes a{{0, 0, fc.drawW(), fc.drawH()}, lo, hi, 0, std::ceil(top / 0.25 - 1e-6) * 0.25};
    a.top = 30;  // the legend goes inside, over the far distances, where every curve is low
    drawAxes(cv, a, tr("D, distance to the light (scene units)"), "", 0.5, 0.25, "{:g}", "{:.2f}");
    cv.text("f_att", 4, a.plotTop() - 24, 60, 12, kInk);
    // The floor's nearest point: D = height; nearer distances do not occur in the render.
    if (height > lo && height < hi) {
        const Vec2 p = a.at(height, 0);
        cv.dashed(p.x, a.plotTop(), p.x, a.plotBottom(), kMuted, 1.0);
        cv.text(escapeMarkup(trf("straight below the light: D = {:g}", height)), p.x + 4, a.plotTop() + 2, 200, 11, kMuted);
    }
    for (std::size_t k = 0; k < atts.size(); ++k) {
        std::vector<Vec2> pts;
        for (int i = 0; i <= 400; ++i) pts.push_back(a.at(dAt(i), attenuationFactor(atts[k], float(dAt(i)))));
        cv.polyline(pts, kPlotColors[k % 5], 2.2);
        for (double d : at) {
            const Vec2 q = a.at(d, attenuationFactor(atts[k], float(d)));
            cv.circle(q.x, q.y, 3.6, kPlotColors[k % 5], true);
            cv.circle(q.x, q.y, 3.6, kPaper, false);
        }
    }
    drawLegend(cv, a.plotRight() - 4, a.plotTop() + 4, names, palette(names.size()));
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// The first object's material and the first light (none where there is none) of a panel's scene.
std::pair<Material, std::optional<PunctualLight>> materialAndLight(const json& plot, const FigureContext& fc) {
    const Scene& s = fc.scenes.at(plot.value("panel", 0));
    const auto lights = expandLights(s.lights);
    return {s.objects.at(0).material, lights.empty() ? std::nullopt : std::optional<PunctualLight>(lights[0])};
}

// Fig 10-38: the material and light matrices of the chapter, with the panel's numbers.
void matrices(const json& plot, FigureContext& fc) {
    const double W = fc.drawW(), H = fc.drawH();
    const auto [m, light] = materialAndLight(plot, fc);
    const LightColor lc = light ? light->color : LightColor{};
    Cell c = fc.cell(plot, "diagram", tr("material [Ka; Kd; Ks] and light [Ia Id Is]"),
                     tr("the 3 × 3 material matrix, rows Ka, Kd, Ks and columns R, G, B, and the 3 × 3 light matrix, rows R, G, B "
                        "and columns Ia, Id, Is, with the numbers the teapot is lit with"));
    Canvas cv = fc.canvas(kPlotBack);
    // Each as the chapter sets it, a 3 × 3 matrix in parentheses: its columns named above it and
    // its rows to its left, each number right-aligned in its column; the shininess n beside the
    // material's. The two halves of the cell, one matrix each.
    const double size = 14, rowH = 21, colW = 64, nameW = 34, x0 = W / 2 - 1.5 * colW + 10;
    const auto matrix = [&](double y, const std::string& title, const std::array<std::string, 3>& cols,
                            const std::array<std::string, 3>& rows, const std::array<Vec3, 3>& v) {
        cv.text("<b>" + escapeMarkup(title) + "</b>", 14, y, W - 28, 13, kInk);
        const double top = y + 24, m0 = top + rowH + 1, m1 = m0 + 3 * rowH;
        for (int j = 0; j < 3; ++j) cv.text(cols[j], x0 + j * colW, top, colW - 10, size, kMuted, Align::Right);
        for (int i = 0; i < 3; ++i) {
            cv.text(rows[i], x0 - nameW - 10, m0 + i * rowH, nameW, size, kInk, Align::Right);
            for (int j = 0; j < 3; ++j)
                cv.text(fmt::format("{:.3g}", v[i][j]), x0 + j * colW, m0 + i * rowH, colW - 10, size, kInk, Align::Right);
        }
        // The parentheses: arcs of a circle whose chord is the matrix's height, bulging 6 units.
        const double h = m1 - m0 + 4, sag = 6, r = (h * h / 4 + sag * sag) / (2 * sag), half = std::asin(h / 2 / r);
        const double mid = (m0 + m1 - 4) / 2, left = x0 - 2, right = x0 + 3 * colW - 2;
        cv.arc(left + r, mid, r, M_PI - half, M_PI + half, kInk, 1.6);
        cv.arc(right - r, mid, r, -half, half, kInk, 1.6);
        return std::pair{right, mid};
    };
    const auto row = [](Rgb v) { return Vec3(v.r, v.g, v.b); };
    const auto [right, mid] = matrix(10, tr("object parameters"), {"R", "G", "B"}, {"Ka", "Kd", "Ks"}, {row(m.ka), row(m.kd), row(m.ks)});
    cv.text(fmt::format("n = {:.1f}", m.shininess), right + 18, mid - 10, W - right - 24, size, kInk);
    cv.line(8, H / 2.0, W - 8, H / 2.0, Rgb(0.8f), 1.0);
    matrix(H / 2.0 + 10, tr("light parameters (light 0)"), {"Ia", "Id", "Is"}, {"R", "G", "B"},
           {Vec3(lc.ia[0], lc.id[0], lc.is[0]), Vec3(lc.ia[1], lc.id[1], lc.is[1]), Vec3(lc.ia[2], lc.id[2], lc.is[2])});
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-37: the GL calls that give the light and the material those numbers.
void glCalls(const json& plot, FigureContext& fc) {
    const double W = fc.drawW();
    const auto [m, light] = materialAndLight(plot, fc);
    const LightColor lc = light ? light->color : LightColor{};
    auto v4 = [](Rgb v) { return fmt::format("{{{:.3g}, {:.3g}, {:.3g}, 1}}", v.r, v.g, v.b); };
    auto l4 = [&](int k) {
        const Vec3& v = k == 0 ? lc.ia : k == 1 ? lc.id : lc.is;
        return fmt::format("{{{:.3g}, {:.3g}, {:.3g}, 1}}", v[0], v[1], v[2]);
    };
    // Where the light is, as GL takes it: a point (w = 1), or for a directional light the way
    // towards it (w = 0).
    std::string position = "{0, 0, 1, 0}";  // GL's default: towards the viewer
    if (light) {
        const PunctualLight& l = *light;
        position = l.type == PunctualLight::Type::Directional
                       ? fmt::format("{{{:.3g}, {:.3g}, {:.3g}, 0}}", -l.direction.x, -l.direction.y, -l.direction.z)
                       : fmt::format("{{{:.3g}, {:.3g}, {:.3g}, 1}}", l.position.x, l.position.y, l.position.z);
    }
    Cell c = fc.cell(plot, "diagram", tr("the GL calls that set them"),
                     tr("the OpenGL calls glLightfv with GL_AMBIENT, GL_DIFFUSE, GL_SPECULAR and glMaterialfv with the same names "
                        "and GL_SHININESS, with the values of the rendered teapot"));
    Canvas cv = fc.canvas(kPlotBack);
    // The calls as a program has them, each vector an array first (a brace list is no argument in
    // C); only the comments are in the image's language.
    const std::string code = fmt::format(
        "<tt><span foreground='#777777'>// {}</span>\n"
        "GLfloat P[] = {},\n        Ia[] = {},\n        Id[] = {},\n        Is[] = {};\n"
        "glLightfv(GL_LIGHT0, <b>GL_POSITION</b>, P);\n"
        "glLightfv(GL_LIGHT0, <b>GL_AMBIENT</b>, Ia);\n"
        "glLightfv(GL_LIGHT0, <b>GL_DIFFUSE</b>, Id);\n"
        "glLightfv(GL_LIGHT0, <b>GL_SPECULAR</b>, Is);\n"
        "<span foreground='#777777'>// {}</span>\n"
        "GLfloat Ka[] = {},\n        Kd[] = {},\n        Ks[] = {};\n"
        "glMaterialfv(GL_FRONT, <b>GL_AMBIENT</b>, Ka);\n"
        "glMaterialfv(GL_FRONT, <b>GL_DIFFUSE</b>, Kd);\n"
        "glMaterialfv(GL_FRONT, <b>GL_SPECULAR</b>, Ks);\n"
        "glMaterialf(GL_FRONT, <b>GL_SHININESS</b>, {:.3g});\n"
        "{}"
        "glShadeModel(GL_SMOOTH);\n"
        "glEnable(GL_LIGHTING); glEnable(GL_LIGHT0);</tt>",
        escapeMarkup(tr("light: Ia, Id, Is")), position, l4(0), l4(1), l4(2), escapeMarkup(tr("material: Ka, Kd, Ks, n")), v4(m.ka), v4(m.kd),
        v4(m.ks), m.shininess,
        // V from each point, as the scene's viewer is local (GL's default is an infinite viewer).
        fc.scenes.at(plot.value("panel", 0)).render.viewer == Viewer::Local ? "glLightModeli(<b>GL_LIGHT_MODEL_LOCAL_VIEWER</b>, GL_TRUE);\n" : "");
    // As large as the cell holds without a call wrapping: the code is what the figure teaches.
    double size = 15;
    auto fits = [&](double sz) {
        const double h = cv.textHeight(code, W - 16, sz);
        return h <= fc.drawH() - 16 && h <= cv.textHeight(code, 1e6, sz);
    };
    while (size > 10 && !fits(size)) size -= 0.5;
    cv.text(code, 8, 8, W - 16, size, kInk);
    c.take(cv);
    fc.cells.push_back(std::move(c));
}

// Fig 10-13: each colour channel of a panel on its own, as a grey image of its amount (in its own
// colour the B channel would look just like the blue-lit panel). A channel that is zero
// everywhere says so over the objects' outlines (a black panel alone looks like a failure).
void channels(const json& plot, FigureContext& fc) {
    const int W = fc.width(), H = fc.height();
    const std::size_t pi = plot.value("panel", 0);
    const Image src = fc.cells.at(pi).clean;  // copies: cells grow below
    const std::string panelLabel = fc.cells[pi].label;
    // The objects' outlines come from the panel "outline" names (one where every object is lit).
    const Image shape = fc.cells.at(plot.value("outline", static_cast<int>(pi))).clean;
    const Scene& s = fc.scenes.at(pi);
    const std::uint8_t bg[3] = {static_cast<std::uint8_t>(std::lround(255 * std::clamp(s.image.background.r, 0.0f, 1.0f))),
                                static_cast<std::uint8_t>(std::lround(255 * std::clamp(s.image.background.g, 0.0f, 1.0f))),
                                static_cast<std::uint8_t>(std::lround(255 * std::clamp(s.image.background.b, 0.0f, 1.0f)))};
    auto object = [&](int x, int y) {
        const std::uint8_t* p = shape.pixel(x, y);
        return p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2];
    };
    // An object's pixel with the ground beside it: its outline (x, y inside the image's border).
    auto rim = [&](int x, int y) {
        return object(x, y) && (!object(x - 1, y) || !object(x + 1, y) || !object(x, y - 1) || !object(x, y + 1));
    };
    // On the panel itself, the outlines of the objects it shows black (a red ball under blue
    // light): black on the black ground, they would not be seen to be there at all.
    bool outlined = false;
    for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
            const std::uint8_t* p = src.pixel(x, y);
            if (p[0] + p[1] + p[2] > 12 || !rim(x, y)) continue;
            // Only round an object that is dark all through here (not a lit ball's shadowed rim).
            bool dark = true;
            for (int dy = -5; dark && dy <= 5; ++dy)
                for (int dx = -5; dark && dx <= 5; ++dx) {
                    const int u = std::clamp(x + dx, 0, W - 1), v = std::clamp(y + dy, 0, H - 1);
                    const std::uint8_t* o = src.pixel(u, v);
                    dark = !object(u, v) || o[0] + o[1] + o[2] <= 24;
                }
            if (!dark) continue;
            std::uint8_t* q = fc.cells[pi].image.pixel(x, y);
            q[0] = q[1] = q[2] = 150;
            outlined = true;
        }
    if (outlined) fc.cells[pi].marks.push_back("outline");
    for (int ch = 0; ch < 3; ++ch) {
        const char* name[] = {"R", "G", "B"};
        Cell c = fc.cell(json::object(), "render", trf("{} channel of “{}”", name[ch], panelLabel), "");
        c.figure = plot.value("figure", std::string());
        Image img(W, H);
        int peak = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::uint8_t v = src.pixel(x, y)[ch];
                peak = std::max<int>(peak, v);
                std::uint8_t* q = img.pixel(x, y);
                q[0] = q[1] = q[2] = v;  // as a grey: its amount, not its hue
            }
        if (peak == 0) {  // draw the outlines of what is there, and say why it is dark
            for (int y = 1; y + 1 < H; ++y)
                for (int x = 1; x + 1 < W; ++x)
                    if (rim(x, y)) {
                        std::uint8_t* q = img.pixel(x, y);
                        q[0] = q[1] = q[2] = 150;
                    }
            Canvas cv = fc.canvas(Rgb(0.0f));
            cv.image(img, 0, 0);
            const char* why = ch == 0 ? tr("R = 0 everywhere: the light has no red")
                              : ch == 1 ? tr("G = 0 everywhere: the light has no green")
                                        : tr("B = 0 everywhere: the light has no blue");
            cv.text(escapeMarkup(why), 6, fc.drawH() - 26, fc.drawW() - 12, 14, Rgb(0.9f), Align::Center);
            c.take(cv);
            c.alt = trf("the {} channel: zero everywhere, the objects' outlines drawn in grey", name[ch]);
        } else {
            c.image = std::move(img);
            c.alt = trf("the {} channel, its amount shown as grey", name[ch]);
        }
        fc.cells.push_back(std::move(c));
    }
}

// The lights of every rendered panel of the figure, drawn where they are (Figs 10-6 … 10-12):
// a point light as a glowing dot; a spot light as its dot and the cone's edge where it meets
// the ground (y = 0); a directional light as parallel arrows along its direction; an area light
// as its rectangle and the sample points it is expanded into.
void emitters(const json& /*plot*/, FigureContext& fc) {
    const double W = fc.drawW(), H = fc.drawH();
    const Rgb glow(0.95f, 0.85f, 0.35f), edge(0.95f, 0.8f, 0.3f);
    for (std::size_t pi = 0; pi < fc.scenes.size(); ++pi) {
        if (fc.cells[pi].kind != "render") continue;
        const Scene& s = fc.scenes[pi];
        const PanelView view(s, W, H);
        Canvas cv = fc.canvas(kPaper);
        cv.image(fc.cells[pi].image, 0, 0);
        auto dot = [&](Vec3 p, double r) {
            Vec2 q;
            if (!view.project(p, q)) return;
            cv.circle(q.x, q.y, r + (r > 2 ? 3 : 1), Rgb(0.55f, 0.45f, 0.15f), true);
            cv.circle(q.x, q.y, r, glow, true);
        };
        // One branch per light type; a new type fails to compile (the static_assert).
        for (const Light& light : s.lights) std::visit([&](const auto& l) {
            using T = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<T, PointLight>) {
                const PointLight* pl = &l;
                dot(pl->position, 4);
                Vec2 q;
                if (view.project(pl->position, q))  // it radiates in all directions
                    for (int k = 0; k < 8; ++k) {
                        const double a = k * M_PI / 4 + M_PI / 8;
                        cv.arrow(q.x + 9 * std::cos(a), q.y + 9 * std::sin(a), q.x + 24 * std::cos(a), q.y + 24 * std::sin(a), edge, 1.2);
                    }
            } else if constexpr (std::is_same_v<T, SpotLight>) {
                const SpotLight* sl = &l;
                dot(sl->position, 4);
                const Vec3 axis = glm::normalize(sl->direction);
                if (sl->cutoff < 89.0f && axis.y < -1e-3f) {
                    // The cone's edge on the ground: the rays at the cutoff from the axis.
                    const Vec3 side = glm::normalize(glm::abs(axis.x) < 0.9f ? glm::cross(axis, Vec3(1, 0, 0)) : glm::cross(axis, Vec3(0, 0, 1)));
                    const Vec3 up = glm::cross(axis, side);
                    const float t = std::tan(sl->cutoff * float(M_PI) / 180.0f);
                    std::vector<Vec2> ring;
                    for (int k = 0; k <= 96; ++k) {
                        const float a = float(k) * 2.0f * float(M_PI) / 96.0f;
                        const Vec3 d = axis + t * (std::cos(a) * side + std::sin(a) * up);
                        if (d.y >= -1e-4f) continue;
                        const Vec3 g = sl->position + d * (-sl->position.y / d.y);
                        Vec2 q;
                        if (view.project(g, q)) ring.push_back(q);
                    }
                    cv.polyline(ring, edge, 1.2);
                    // The cone's outline as seen: the two generators tangent to the ring, the
                    // ring's points at the least and the greatest angle about the apex (measured
                    // from the direction to the ring's centre), and its axis.
                    Vec2 apex;
                    if (ring.size() > 8 && view.project(sl->position, apex)) {
                        Vec2 centre(0.0f);
                        for (const Vec2& q : ring) centre += q / float(ring.size());
                        const Vec2 mid = glm::normalize(centre - apex);
                        auto angleOf = [&](const Vec2& q) {
                            const Vec2 d = q - apex;
                            return std::atan2(mid.x * d.y - mid.y * d.x, glm::dot(mid, d));
                        };
                        const auto [lo, hi] = std::minmax_element(ring.begin(), ring.end(),
                                                                  [&](const Vec2& a, const Vec2& b) { return angleOf(a) < angleOf(b); });
                        for (const Vec2& q : {*lo, *hi}) cv.dashed(apex.x, apex.y, q.x, q.y, edge, 0.9, 3);
                        Vec2 foot;  // where the axis meets the ground
                        if (axis.y < -1e-3f && view.project(sl->position + axis * (-sl->position.y / axis.y), foot))
                            cv.dashed(apex.x, apex.y, foot.x, foot.y, edge, 0.6, 2);
                    }
                }
            } else if constexpr (std::is_same_v<T, DirectionalLight>) {
                const DirectionalLight* dl = &l;
                // Parallel rays: the direction as seen above the scene's centre, drawn as a row of
                // parallel arrows side by side across the panel (offset across the direction on
                // screen, so that they read as a beam and not as one chain).
                const Vec3 d = glm::normalize(dl->direction);
                const Vec3 end = s.camera.target + Vec3(0, 0.3f, 0);
                Vec2 a, b;
                if (view.project(end - d * 1.4f, a) && view.project(end - d * 0.35f, b) && glm::length(b - a) > 1.0f) {
                    const Vec2 along = glm::normalize(b - a), across(-along.y, along.x);
                    const float len = std::min(glm::length(b - a), float(H) * 0.26f), gap = float(W) * 0.1f;
                    const Vec2 tip0(float(W) * 0.36f, float(H) * 0.4f);
                    for (int k = -2; k <= 2; ++k) {
                        const Vec2 tip = tip0 + across * (gap * float(k));
                        const Vec2 tail = tip - along * len;
                        // Dark under the yellow: seen on a lit floor as on a dark one.
                        cv.arrow(tail.x, tail.y, tip.x, tip.y, Rgb(0.3f, 0.22f, 0.05f), 3.6);
                        cv.arrow(tail.x, tail.y, tip.x, tip.y, edge, 1.8);
                    }
                }
            } else if constexpr (std::is_same_v<T, AreaLight>) {
                const AreaLight* al = &l;
                const Vec3 c0 = al->position - 0.5f * al->edgeU - 0.5f * al->edgeV;
                std::vector<Vec2> rect;
                for (Vec3 corner : {c0, c0 + al->edgeU, c0 + al->edgeU + al->edgeV, c0 + al->edgeV}) {
                    Vec2 q;
                    if (view.project(corner, q)) rect.push_back(q);
                }
                // Many samples stand for the area light itself (Fig 10-6): its whole rectangle glows.
                // A few are the distributed points (Fig 10-8), drawn one by one on its outline.
                const int n = al->samplesU * al->samplesV;
                if (rect.size() == 4 && n > 16) {
                    cv.polygon(rect, Rgb(1.0f, 0.95f, 0.7f), true, 1.0);
                    cv.polygon(rect, edge, false, 1.8);
                    return;
                }
                if (rect.size() == 4 && n > 1) cv.polygon(rect, edge, false, 1.4);
                for (int j = 0; j < al->samplesV; ++j)
                    for (int i = 0; i < al->samplesU; ++i)
                        dot(c0 + al->edgeU * ((i + 0.5f) / float(al->samplesU)) + al->edgeV * ((j + 0.5f) / float(al->samplesV)), n > 4 ? 1.6 : 2.5);
            } else {
                static_assert(sizeof(T) == 0, "emitters: a light type it does not draw");
            }
        }, light);
        fc.cells[pi].take(cv);
        fc.cells[pi].marks.push_back("lights");
    }
}

// A panel's faces drawn over it: every face's edges and its vertices (Fig 10-44: the faces
// the intensity is interpolated across, and the vertices where it is computed).
void wireframe(const json& plot, FigureContext& fc) {
    const std::size_t pi = plot.value("panel", 0);
    const Scene& s = fc.scenes.at(pi);
    const PanelView view(s, fc.drawW(), fc.drawH());
    Canvas cv = fc.canvas(kPaper);
    cv.image(fc.cells[pi].image, 0, 0);
    const Rgb edgeColor(0.95f, 0.75f, 0.3f);
    for (const Object& o : s.objects) {
        const PanelView model = view.of(o);
        std::vector<Vec2> at(o.mesh.positions.size());
        std::vector<bool> seen(o.mesh.positions.size());
        for (std::size_t v = 0; v < at.size(); ++v) seen[v] = model.project(o.mesh.positions[v], at[v]);
        for (std::size_t f = 0; f < o.mesh.faceCount(); ++f) {
            std::vector<Vec2> poly;
            bool all = true;
            for (std::uint32_t k = o.mesh.faceStart[f]; k < o.mesh.faceStart[f + 1]; ++k) {
                all = all && seen[o.mesh.corners[k]];
                poly.push_back(at[o.mesh.corners[k]]);
            }
            if (!all) continue;
            cv.polygon(poly, edgeColor, false, 1.0);
            for (std::size_t k = 2; k + 1 < poly.size(); ++k)  // the fan the face is drawn as triangles by
                cv.dashed(poly[0].x, poly[0].y, poly[k].x, poly[k].y, edgeColor, 0.8, 3);
        }
        for (std::size_t v = 0; v < at.size(); ++v)
            if (seen[v]) cv.circle(at[v].x, at[v].y, 2.5, edgeColor, true);
    }
    fc.cells[pi].take(cv);
    fc.cells[pi].marks.push_back("wireframe");
}

// Contour lines on every rendered panel where the brightness falls to the given fractions of the
// panel's brightest pixel (Figs 10-29/30/31: how far each falloff carries the light).
void contours(const json& plot, FigureContext& fc) {
    const int W = fc.width(), H = fc.height();
    const Rgb colors[] = {{0.95f, 0.55f, 0.1f}, {0.2f, 0.8f, 0.9f}, {0.6f, 0.9f, 0.3f}, {0.9f, 0.4f, 0.8f}};
    std::vector<double> levels;
    for (const auto& l : plot.at("levels")) levels.push_back(l.get<double>());
    json radii = json::array();
    for (std::size_t pi = 0; pi < fc.scenes.size(); ++pi) {
        if (fc.cells[pi].kind != "render") continue;
        Image& img = fc.cells[pi].image;
        std::vector<double> lum(static_cast<std::size_t>(W) * H);
        double peak = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::uint8_t* q = fc.cells[pi].clean.pixel(x, y);
                peak = std::max(peak, lum[static_cast<std::size_t>(y) * W + x] = (q[0] + q[1] + q[2]) / 3.0);
            }
        json own = json::array();
        for (std::size_t k = 0; k < levels.size(); ++k) {
            const double t = levels[k] * peak;
            auto above = [&](int x, int y) { return lum[static_cast<std::size_t>(y) * W + x] >= t; };  // of the clean render
            int area = 0;
            for (int y = 1; y + 1 < H; ++y)
                for (int x = 1; x + 1 < W; ++x) {
                    area += above(x, y);
                    if (above(x, y) && (!above(x - 1, y) || !above(x + 1, y) || !above(x, y - 1) || !above(x, y + 1))) {
                        std::uint8_t* q = img.pixel(x, y);
                        for (int c = 0; c < 3; ++c) q[c] = static_cast<std::uint8_t>(std::lround(255 * (&colors[k % 4].r)[c]));
                    }
                }
            own.push_back(std::sqrt(area / M_PI));  // the radius of a disc of that area, in pixels
        }
        radii.push_back(own);
        fc.cells[pi].marks.push_back("contours");
    }
    fc.data["contours"] = {{"levels", levels}, {"radius_px", radii}};
}

// A square of every rendered panel around the manifest's pixel "at", magnified "zoom" times
// (pixel for pixel, nearest) into the panel's top-right corner and framed, with the square it
// shows outlined where it is (Fig 10-8: the distributed points' highlights, one per point, a
// few pixels each at the panel's size).
void inset(const json& plot, FigureContext& fc) {
    const int W = fc.width(), H = fc.height();
    const int side = std::max(2, fc.px(plot.value("size", 20))), zoom = plot.value("zoom", 5);
    const int cx = fc.px(plot.at("at")[0].get<int>()), cy = fc.px(plot.at("at")[1].get<int>());
    const int sx = std::clamp(cx - side / 2, 0, std::max(0, W - side)), sy = std::clamp(cy - side / 2, 0, std::max(0, H - side));
    const int big = std::min({side * zoom, W / 2, H / 2}), margin = std::max(4, W / 60);
    const int ix = W - margin - big, iy = margin;
    const Rgb frame(0.95f, 0.85f, 0.35f);
    for (std::size_t pi = 0; pi < fc.scenes.size(); ++pi) {
        if (fc.cells[pi].kind != "render") continue;
        const Image& src = fc.cells[pi].clean;
        Image& img = fc.cells[pi].image;
        for (int y = 0; y < big; ++y)
            for (int x = 0; x < big; ++x) {
                const int u = std::min(W - 1, sx + x * side / big), v = std::min(H - 1, sy + y * side / big);
                std::copy_n(src.pixel(u, v), 3, img.pixel(ix + x, iy + y));
            }
        Canvas cv(W, H, kPaper);
        cv.image(img, 0, 0);
        cv.rect(sx - 0.5, sy - 0.5, side + 1, side + 1, frame, false, 1.5);
        cv.rect(ix - 1, iy - 1, big + 2, big + 2, frame, false, 2.0);
        cv.dashed(sx + side, sy, ix, iy + big, frame, 1.0, 3);
        const double size = 14 * fc.zoom;
        cv.text(fmt::format("× {}", zoom), ix + 5, iy + big - 6 - 1.3 * size, big - 10, size, frame, Align::Left);
        fc.cells[pi].take(cv);
        fc.cells[pi].marks.push_back("inset");
    }
    fc.data["inset"] = {{"square", {sx, sy, side, side}}, {"zoom", zoom}, {"at", {ix, iy, big, big}}};
}

// Every plot kind figures.json may name, and what draws it.
struct PlotKind {
    const char* name;
    void (*draw)(const json&, FigureContext&);
};
const PlotKind kPlotKinds[] = {
    {"vectors", vectors},     {"polar-diffuse", polarDiffuse}, {"polar-specular", polarSpecular}, {"polar-components", polarComponents}, {"polar-directional", polarDirectional}, {"cosine-power", cosinePower},
    {"falloff", falloff},     {"profile", addProfile},         {"perceived", addProfile},         {"mach-bands", addProfile},
    {"matrices", matrices},   {"gl-calls", glCalls},           {"channels", channels},            {"emitters", emitters},
    {"contours", contours},   {"wireframe", wireframe},        {"diagram", addDiagram},           {"inset", inset},
};

}  // namespace

const std::vector<std::string>& plotKinds() {
    static const std::vector<std::string> names = namesOf(kPlotKinds);
    return names;
}

void addPlot(const json& plot, FigureContext& fc) {
    const std::string kind = plot.at("kind").get<std::string>();
    for (const PlotKind& k : kPlotKinds)
        if (kind == k.name) return k.draw(plot, fc);
}

}  // namespace shadelab::gallery
