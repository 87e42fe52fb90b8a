// What the gallery's parts share: a figure as the manifest describes it, the cells it is laid
// out from, and the palette. Each kind of cell has its own file:
//   manifest.cpp — figures.json, read with located errors;
//   gallery.cpp  — rendered panels, layout, the files written;
//   plots.cpp    — plots of the model's functions (lobes, falloff, cosⁿ), matrices, channels,
//                  the lighting vectors drawn over a render;
//   profile.cpp  — intensity along a row of a render, measured and perceived (Mach bands);
//   diagrams.cpp — the chapter's drawings (pipeline, paths of light, the laws, the normals);
//   page.cpp     — index.html.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <shadelab/i18n.h>
#include <shadelab/image.h>
#include <shadelab/scene.h>

#include "gallery/canvas.h"
#include <shadelab/gallery_manifest.h>

namespace shadelab::gallery {

// A cell of a figure: a rendered panel, a plot or a diagram, with its label, the figure number
// it belongs to (for figures that share an image) and where it was placed. A figure's cells are
// drawn once per language (the rendered panels only once): the label, the alt text and every
// text drawn on the image are in that language.
struct Cell {
    std::string label, figure;
    Image image;
    int x = 0, y = 0;
    std::string command;  ///< how to render this panel alone (empty for plots and diagrams)
    std::string kind = "render";
    std::string alt;      ///< what the cell shows, for the page's alt text
    std::string clips;    ///< why the cell may clip, where it may
    bool marked = false;  ///< a profile's row is drawn on it
    std::string renderer;  ///< what rendered a panel: "cpu", "gl", "pathtrace"; empty for plots and diagrams
    /// What plots drew on top of a rendered panel, which its command does not make: "lights",
    /// "wireframe", "contours", "row" (a profile's), "point" (the probed point).
    std::vector<std::string> marks;
    Image clean;          ///< a rendered panel as the renderer made it, before anything was drawn on it
    std::vector<std::string> texts;  ///< every text drawn on the image, as plain text
    std::set<std::string> fonts;     ///< the font families they were drawn in
    /// The canvas's pixels become the image; the texts drawn on the canvas are added to the cell's.
    void take(const Canvas& canvas);
};

// What a plot or a diagram is drawn into: the figure, its cells so far (the rendered panels
// first, in the manifest's order), the scenes those were rendered from, and the figure's data
// for gallery.json.
struct FigureContext {
    const FigureSpec& figure;
    std::vector<Cell>& cells;
    std::vector<Scene>& scenes;
    nlohmann::json& data;
    double scale = 1.0;  ///< the panels' size over the manifest's (a page's are kPageScale times, a slide's larger)
    /// How much larger than the manifest's size plots and diagrams are drawn, words, lines and
    /// all (the panels' scale, times a --label-size's share of the default).
    double zoom = 1.0;
    /// The cells' size in pixels.
    int width() const { return figure.panelW; }
    int height() const { return figure.panelH; }
    /// The cells' size in the units plots and diagrams are drawn in (a canvas()'s).
    double drawW() const { return figure.panelW / zoom; }
    double drawH() const { return figure.panelH / zoom; }
    /// A canvas of a cell's size at the drawing's zoom.
    Canvas canvas(Rgb background) const { return Canvas(figure.panelW, figure.panelH, background, zoom); }
    /// A pixel coordinate the manifest gives (a probed pixel, a profile's row) at the panels' size.
    int px(int manifestPixel) const { return static_cast<int>(manifestPixel * scale); }
    /// A new cell of the given kind, tagged with the plot's "figure" number, labelled with the
    /// plot's "label" (in Korean "label_ko"), else `label` (the plot's own, through the catalogue).
    Cell cell(const nlohmann::json& plot, const std::string& kind, const std::string& label, const std::string& alt) const;
};

void addPlot(const nlohmann::json& plot, FigureContext& fc);     // plots.cpp: dispatches every kind
void addProfile(const nlohmann::json& plot, FigureContext& fc);  // profile.cpp
void addDiagram(const nlohmann::json& plot, FigureContext& fc);  // diagrams.cpp

/// The `name`s of a table of named entries, in order.
template <class Entry, std::size_t N>
std::vector<std::string> namesOf(const Entry (&table)[N]) {
    std::vector<std::string> out;
    for (const Entry& e : table) out.push_back(e.name);
    return out;
}

/// The plot kinds and the diagram names figures.json may use.
const std::vector<std::string>& plotKinds();
const std::vector<std::string>& diagramNames();

/// Intensity the eye perceives along a measured profile: lateral inhibition as a
/// centre–surround (difference of Gaussians) filter; see profile.cpp for the model.
std::vector<double> perceivedProfile(const std::vector<double>& measured, double surroundSigma, double inhibition);

/// What a page says about the gallery as a whole.
struct PageInfo {
    std::string title, titleKo;  ///< the manifest's; empty: "Figures"
    Language language = Language::English;  ///< the page's: every word of it, and the images it shows
    std::vector<std::pair<Language, std::string>> pages;  ///< every language's page (index.html, index.en.html), linked at the top
    std::string sceneDir;        ///< where the scene files are, as the commands name it
    std::string command;         ///< the command that makes this gallery again
    std::string backend;
    std::vector<std::string> absent;  ///< numbers the chapter skips (the manifest's "absent")
};

/// Whether a caption says no more than the title: the same text, or the chapter's captions of a
/// group (" · " between them) that repeat one another into it ("스포트라이트 · 스포트라이트").
/// Such a caption is not shown under the title, on a slide or on the page.
bool saysNoMore(const std::string& caption, const std::string& title);

/// The page of gallery.json's figures in info.language (its "images" of that language).
std::string pageHtml(const nlohmann::json& figures, const std::vector<Section>& sections, const PageInfo& info);

// The palette.
inline const Rgb kPaper(1.0f, 1.0f, 1.0f);
inline const Rgb kInk(0.1f, 0.1f, 0.12f);
inline const Rgb kMuted(0.38f, 0.4f, 0.45f);
inline const Rgb kPlotBack(0.97f);
inline const Rgb kPlotColors[] = {{0.85f, 0.25f, 0.2f}, {0.2f, 0.45f, 0.85f}, {0.15f, 0.6f, 0.3f}, {0.75f, 0.5f, 0.1f},
                                  {0.5f, 0.3f, 0.7f}};
// The chapter's vectors, in one colour each wherever they are drawn on paper.
inline const Rgb kVecN(0.1f, 0.1f, 0.1f), kVecL(0.8f, 0.6f, 0.0f), kVecV(0.1f, 0.55f, 0.8f), kVecR(0.85f, 0.25f, 0.2f),
    kVecH(0.2f, 0.6f, 0.2f);

// ----- plot frames (plots.cpp) ---------------------------------------------------------------

struct PlotBox {
    double x, y, w, h;
};

/// Axes with ticks and numbers over [u0,u1] × [v0,v1]; labels carry the units.
struct Axes {
    PlotBox box;      ///< the whole cell
    double u0, u1, v0, v1;
    double left = 44, bottom = 34, top = 10, right = 12;  ///< margins for numbers and labels
    Vec2 at(double u, double v) const;
    double plotLeft() const { return box.x + left; }
    double plotRight() const { return box.x + box.w - right; }
    double plotTop() const { return box.y + top; }
    double plotBottom() const { return box.y + box.h - bottom; }
};
void drawAxes(Canvas& c, const Axes& a, const std::string& xLabel, const std::string& yLabel, double uStep, double vStep,
              const char* uFormat = "{:g}", const char* vFormat = "{:g}");
/// A legend in a box of its own at the top right of the plot area (it takes `names.size()` lines).
void drawLegend(Canvas& c, double right, double top, const std::vector<std::string>& names, const std::vector<Rgb>& colors);

}  // namespace shadelab::gallery
