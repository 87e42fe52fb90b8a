// The viewer's presets: the demo scenes of a folder, and one figure per number of the gallery's
// manifest (read by the gallery's own reader, shadelab/gallery_manifest.h).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <shadelab/gallery_manifest.h>

#if defined(SHADELAB_WITH_GALLERY) || defined(__EMSCRIPTEN__)
#define SHADELAB_FIGURE_PRESETS 1  // the gallery's manifest reader is built in
#endif

namespace shadelab::view {

/// One figure number as the viewer opens it: the manifest's view of that number, with its files
/// found in the gallery's folder. Its texts are in the UI's language (English where the manifest
/// has no Korean).
struct Figure {
    gallery::FigureNumber n;
    std::string dir;  ///< the gallery's folder, which the manifest's file names are relative to

    const std::string& number() const { return n.number; }
    std::string title() const;
    /// The caption as shown under the title: none where it only repeats the title.
    std::string captionBeyondTitle() const;
    /// What to look for in it (the gallery's "눈여겨볼 점").
    const std::string& explain() const;
    /// The figure's scene file; empty for a drawing (diagrams or plots alone), shown as the
    /// gallery draws it.
    std::string scene() const;
    /// A panel's own scene file (figure 10-46's corrugated surface); empty: the figure's.
    std::string sceneOf(const gallery::PanelSpec& p) const;
    static const std::string& label(const gallery::PanelSpec& p);
};

class Presets {
public:
    /// Lists scenesDir's scenes and reads galleryDir's figures.json (where the viewer is built
    /// with the gallery); a bad manifest leaves no figures. Returns the reason, or "".
    std::string load(const std::string& scenesDir, const std::string& galleryDir);
    const std::vector<std::string>& scenes() const { return scenes_; }
    const std::vector<Figure>& figures() const { return figures_; }
    const Figure& figure(std::size_t i) const { return figures_.at(i); }
    std::optional<std::size_t> find(const std::string& number) const;
    /// Every text a figure can show, in both languages (the font atlas must hold them).
    std::vector<std::string> texts() const;

private:
    std::vector<std::string> scenes_;
    std::unique_ptr<const gallery::Manifest> manifest_;  // what figures_ point into
    std::vector<Figure> figures_;
};

}  // namespace shadelab::view
