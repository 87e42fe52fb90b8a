// shadelab/gallery.h — a gallery of labelled figures, rendered, in one page: the chapter's, or
// your own.
//
// A gallery is a folder: figures.json (one entry per image: the figure numbers, titles and
// captions, what to look for, a scene file, and panels, each a set of --set overrides with a
// label) and the scene files it names. The chapter's is scenes/gallery; examples/slides is a
// lecture's three slides. Text and plots are drawn with cairo and pango. See docs/gallery.md.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <shadelab/i18n.h>
#include <shadelab/image.h>
#include <shadelab/scene.h>
#include <shadelab/scene_json.h>

namespace shadelab {

struct GalleryOptions {
    std::string outDir;
    std::string sceneDir;          ///< where figures.json and the scenes are
    std::string backend = "cpu";   ///< cpu or gl
    std::vector<std::string> only; ///< figure numbers ("10-29"); empty: all
    int threads = 0;
    /// The languages each figure is drawn in, each a set of images with every word in that
    /// language (docs/i18n.md); empty: English, and Korean too where the manifest has Korean.
    std::vector<Language> languages;
    /// Text size of the panel labels in pixels (the heading is 17/12 of it, the number under a
    /// panel 10/12, and the words of plots and diagrams grow with it); 0: 20, or 30 on a slide.
    int labelSize = 0;
    /// The heading (the figure's number and title, on a slide its caption) at the top of each
    /// image; false (--no-title): left out, the cells from the top margin, for slides that
    /// have their own title.
    bool title = true;
    /// Each figure as one slide of exactly this many pixels (e.g. 1920 × 1080 for 16:9): the
    /// panels scaled to fill it and the text sized for a projector. 0 × 0: the manifest's panel
    /// size, as for a page.
    int slideWidth = 0, slideHeight = 0;
    /// Also write each rendered panel as it was rendered, before labels and overlays, to
    /// panels/<stem>-<a, b, …>.png (gallery.json's "panel_renders": each panel's "file"): the bytes
    /// its "command" reproduces.
    bool panels = false;
    /// The options of this run that the page's reproduce-it commands repeat, each with a
    /// leading space (" --scenes lecture7 --slide 16:9"); empty for the chapter's gallery.
    std::string commandArgs;
    /// How the reproduce-it commands call the tool: as it was called ("build/shadelab"), so that
    /// they work as printed from the folder the gallery was made in.
    std::string program = "shadelab";
    /// Called with one located line per warning of a panel's scene (shadelab/scene_check.h);
    /// empty: the warnings are not looked for.
    std::function<void(const std::string&)> warn;
    /// Called before each image with (done, total, file, title).
    std::function<void(int, int, const std::string&, const std::string&)> progress;
    /// Set: each image is handed here, with the name its file would have had ("fig10-06.ko.png",
    /// "panels/…"), and nothing is written: no folder, image, page or gallery.json (drawFigure).
    std::function<void(const std::string& file, const Image& image)> images;
};

struct GalleryResult {
    std::vector<std::string> files;  ///< every file written, index.html and gallery.json included
};

/// Renders the figures into outDir (created if needed). Throws InputError for a bad manifest
/// or --only, IoError when something cannot be written.
GalleryResult makeGallery(const GalleryOptions& options);

/// One figure drawn in memory as the gallery draws it, in `language` (where the gallery draws
/// none in it, in English): `options` give the gallery (sceneDir), the backend and the sizes;
/// their outDir, only, languages and images are not used. Nothing is written. Throws as
/// makeGallery does, and InputError for a number the gallery does not have.
Image drawFigure(const GalleryOptions& options, const std::string& number, Language language);

/// One panel of a figure as the gallery renders it: its scene (the scene file, the panel's --set
/// overrides, the panel's size and supersampling), its label, and where it came from.
struct FigurePanel {
    Scene scene;
    std::string label;      ///< in the calling thread's language
    std::string sceneFile;  ///< the scene file it was read from
    std::vector<std::string> sets;  ///< the panel's --set overrides, as the manifest gives them
    bool pathtraced = false;  ///< drawn by the path tracer (no GL program draws it)
    bool normals = false;     ///< the normals view (no GL program draws it)
};

/// The panels of figure `number` of the gallery in `sceneDir`, each as FigurePanel says. Throws
/// InputError for a number the gallery does not have, and for a figure that is a drawing (a
/// diagram or plots; "figure 10-1 is a drawing of the gallery: it has no scene"). `extra`:
/// overrides applied after each panel's own (--set on the command line).
std::vector<FigurePanel> figurePanels(const std::string& sceneDir, const std::string& number,
                                      const std::vector<SceneOverride>& extra = {});

/// A tour (shadelab/tour.h, docs/tour.md) printed: `shadelab gallery --tour FILE -o DIR`.
struct TourPrintOptions {
    std::string tour;        ///< the tour file
    std::string outDir;
    std::string galleryDir;  ///< the gallery whose figures the tour's figure steps show (scenes/gallery)
    std::string backend = "cpu";  ///< cpu or gl, for the steps' scenes (a `global` pane is path traced)
    int threads = 0;
    std::vector<Language> languages;  ///< empty: Korean (index.html) and English (index.en.html)
    int width = 960;  ///< a step's picture, all its panes together, in pixels
    /// Called before each step's picture with (done, total, file, title), and once at the end.
    std::function<void(int, int, const std::string&, const std::string&)> progress;
};

/// Writes a page a language (index.html; with two, the other index.en.html) with each step's
/// text, picture (stepNN-ID.png: its scene as the viewer opens it, or its figure as the gallery
/// draws it, stepNN-ID.ko.png in Korean), task and question. Throws InputError for a tour that
/// does not read, IoError when something cannot be written.
GalleryResult printTour(const TourPrintOptions& options);

/// The image file of one figure number: "10-6" → "fig10-06.png" (two-digit numbers in names),
/// in Korean "fig10-06.ko.png".
std::string figureFileName(const std::string& number, Language language = Language::English);

}  // namespace shadelab
