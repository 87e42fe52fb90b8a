// Intensity along a row of a rendered panel: measured (Figs 10-39, 10-44), perceived (10-40),
// and the perceived profile shown as an image (10-41, the Mach bands themselves).
//
// The model of perception is lateral inhibition: each receptor's response is its own
// excitation less a share of its neighbours' (Hartline and Ratliff's measurements on the
// Limulus eye, 1957; F. Ratliff, "Mach Bands: Quantitative Studies on Neural Networks in the
// Retina", 1965), written as the centre–surround filter of retinal ganglion cells (Rodieck
// 1965, a difference of Gaussians):
//
//     p(x) = c(x) + k · (c(x) − s(x)),  c = G(σ_c) ∗ m,  s = G(σ_s) ∗ m,
//
// m the measured profile, σ_c = 1 px the centre, σ_s the surround ("surround", pixels), k the
// strength of the inhibition ("inhibition"). On a plateau c = s and p = m; on the bright side
// of a step the surround takes in darker neighbours, s < c, and p rises above the plateau; on the
// dark side it falls below: a bright and a dark band at every step, which the image does not
// contain. The numbers are illustrative (the real ones depend on viewing distance), the shape
// is the model's.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "gallery/figure.h"
#include <shadelab/i18n_format.h>

namespace shadelab::gallery {

using nlohmann::json;

namespace {

std::vector<double> blur(const std::vector<double>& m, double sigma) {
    const int n = static_cast<int>(m.size()), r = static_cast<int>(std::ceil(3 * sigma));
    std::vector<double> w(2 * r + 1);
    double sum = 0;
    for (int i = -r; i <= r; ++i) sum += w[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
    std::vector<double> out(m.size());
    for (int x = 0; x < n; ++x) {
        double acc = 0;
        for (int i = -r; i <= r; ++i) acc += w[i + r] * m[std::clamp(x + i, 0, n - 1)];  // the ends repeat
        out[x] = acc / sum;
    }
    return out;
}

std::vector<double> measuredRow(const Image& img, int row, int x0, int x1) {
    std::vector<double> values;
    for (int x = x0; x <= x1; ++x) {
        const std::uint8_t* p = img.pixel(x, row);
        values.push_back((p[0] + p[1] + p[2]) / 3.0);
    }
    return values;
}

void plotProfiles(Canvas& cv, const FigureContext& fc, int x0, const std::vector<std::vector<double>>& curves,
                  const std::vector<std::string>& names, const std::vector<Rgb>& colors, const std::vector<double>& widths) {
    // One frame for every profile, legend or not (a figure's profiles stand side by side): the
    // legend goes inside, in the corner of the plot farthest from every curve.
    Axes a{{0, 0, fc.drawW(), fc.drawH()}, double(x0), double(x0 + curves[0].size() - 1), 0, 255};
    a.top = 26;
    // Ticks at least 45 units apart (a three-digit number at 11 units is about 25 wide).
    const double span = a.u1 - a.u0, room = (a.plotRight() - a.plotLeft()) / 45.0;
    double step = 10;
    for (double s : {10.0, 20.0, 25.0, 50.0, 100.0, 200.0, 500.0})
        if (step = s; span / s <= room) break;
    drawAxes(cv, a, tr("x along the marked row (pixels)"), "", step, 50);
    cv.text(escapeMarkup(tr("intensity (0–255)")), 4, a.plotTop() - 18, 140, 11, kInk);
    std::vector<Vec2> drawn;
    for (std::size_t k = 0; k < curves.size(); ++k) {
        std::vector<Vec2> pts;
        for (std::size_t i = 0; i < curves[k].size(); ++i) pts.push_back(a.at(double(x0 + i), std::clamp(curves[k][i], 0.0, 255.0)));
        cv.polyline(pts, colors[k], widths[k]);
        drawn.insert(drawn.end(), pts.begin(), pts.end());
    }
    if (names.size() < 2) return;
    // The legend's box as drawLegend() draws it (at 11 units here: the names are short).
    double w = 0;
    for (const auto& n : names) w = std::max(w, cv.textWidth(escapeMarkup(n), 11));
    const double boxW = w + 34, boxH = 15.0 * static_cast<double>(names.size()) + 6;
    double bestRight = a.plotRight() - 4, bestTop = a.plotTop() + 4, bestGap = -1;
    for (const bool right : {true, false})
        for (const bool top : {true, false}) {
            const double r = right ? a.plotRight() - 4 : a.plotLeft() + 6 + boxW;
            const double t = top ? a.plotTop() + 4 : a.plotBottom() - 6 - boxH;
            double gap = 1e9;  // from the box to the nearest point of a curve
            for (const Vec2& p : drawn) {
                const double dx = std::max({r - boxW - p.x, 0.0, p.x - r}), dy = std::max({t - p.y, 0.0, p.y - (t + boxH)});
                gap = std::min(gap, std::hypot(dx, dy));
            }
            if (gap > bestGap + 0.5) bestGap = gap, bestRight = r, bestTop = t;
        }
    drawLegend(cv, bestRight, bestTop, names, colors);
}

}  // namespace

std::vector<double> perceivedProfile(const std::vector<double>& measured, double surroundSigma, double inhibition) {
    const std::vector<double> c = blur(measured, 1.0), s = blur(measured, surroundSigma);
    std::vector<double> p(measured.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = c[i] + inhibition * (c[i] - s[i]);
    return p;
}

void addProfile(const json& plot, FigureContext& fc) {
    const std::string kind = plot.at("kind").get<std::string>();
    const int W = fc.width(), H = fc.height();
    const std::size_t pi = plot.value("panel", 0);
    const int row = std::min(fc.px(plot.at("row").get<int>()), H - 1);
    const int x0 = std::min(fc.px(plot.value("from", 0)), W - 1);
    const int x1 = plot.contains("to") ? std::clamp(fc.px(plot["to"].get<int>()), x0, W - 1) : W - 1;
    Cell& panel = fc.cells.at(pi);
    if (!panel.marked) {  // the row, marked on the panel once (the figure's plots may share it)
        Canvas marked(W, H, kPaper);
        marked.image(panel.image, 0, 0);
        marked.line(x0, row + 0.5, x1, row + 0.5, Rgb(0.95f, 0.2f, 0.2f), 2.5);  // wide enough to see on a projector
        panel.take(marked);
        panel.marked = true;
        panel.marks.push_back("row");
    }
    const std::vector<double> m = measuredRow(panel.clean, row, x0, x1);
    const double surround = plot.value("surround", 6.0), k = plot.value("inhibition", 0.8);
    if (kind == "profile") {
        Cell c = fc.cell(plot, "plot", tr("intensity along the marked row"),
                         tr("the measured pixel intensity along the red row, plotted with axes from 0 to 255"));
        Canvas cv = fc.canvas(kPaper);
        plotProfiles(cv, fc, x0, {m}, {trc("gallery", "measured")}, {kPlotColors[0]}, {1.8});
        c.take(cv);
        fc.cells.push_back(std::move(c));
        fc.data["profile"] = {{"panel", pi}, {"row", row}, {"from", x0}, {"values", m}};
    } else if (kind == "perceived") {
        const std::vector<double> p = perceivedProfile(m, surround, k);
        Cell c = fc.cell(plot, "plot", tr("measured and perceived intensity"),
                         tr("the perceived profile of a centre–surround model, with a bright overshoot and a dark undershoot at "
                            "every step, and over it the measured staircase in dark grey"));
        Canvas cv = fc.canvas(kPaper);
        // The measured line last, thin and dark, so that it shows on top of the perceived one.
        plotProfiles(cv, fc, x0, {p, m}, {tr("perceived (model)"), trc("gallery", "measured")}, {kPlotColors[0], Rgb(0.2f)},
                     {2.4, 1.3});
        c.take(cv);
        fc.cells.push_back(std::move(c));
        fc.data["perceived"] = {{"panel", pi}, {"row", row}, {"from", x0}, {"measured", m}, {"values", p},
                                {"surround_sigma", surround}, {"inhibition", k}};
    } else {  // mach-bands: the measured bars above, what the model says one sees below
        const std::vector<double> p = perceivedProfile(m, surround, k);
        Cell c = fc.cell(plot, "drawing", tr("above: the pixels · below: as seen (model)"),
                         tr("grey bars of the flat-shaded facets; above, uniform as the image holds them; below, with a bright band "
                            "and a dark band at every edge, as the eye reports them"));
        Image img(W, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int i = std::clamp(x - x0, 0, static_cast<int>(m.size()) - 1);
                const double v = y < H / 2 ? m[i] : p[i];
                std::uint8_t* q = img.pixel(x, y);
                q[0] = q[1] = q[2] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
            }
        Canvas cv = fc.canvas(kPaper);
        cv.image(img, 0, 0);
        cv.line(0, fc.drawH() / 2.0, fc.drawW(), fc.drawH() / 2.0, Rgb(0.95f, 0.2f, 0.2f), 1.0);
        c.take(cv);
        fc.cells.push_back(std::move(c));
    }
}

}  // namespace shadelab::gallery
