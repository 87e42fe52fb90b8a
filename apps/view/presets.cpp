#include "presets.h"

#include <algorithm>
#include <exception>
#include <filesystem>

#include <shadelab/i18n.h>

#include "text.h"  // korean()

namespace shadelab::view {

namespace fs = std::filesystem;

std::string Figure::title() const { return n.title(i18n::language()); }

std::string Figure::captionBeyondTitle() const {
    const std::string caption = n.caption(i18n::language());
    return caption == title() ? std::string() : caption;
}

const std::string& Figure::explain() const {
    const gallery::FigureSpec& f = *n.figure;
    return korean() && !f.explainKo.empty() ? f.explainKo : f.explain;
}

std::string Figure::scene() const { return n.figure->scene.empty() ? std::string() : dir + "/" + n.figure->scene; }

std::string Figure::sceneOf(const gallery::PanelSpec& p) const { return p.scene.empty() ? std::string() : dir + "/" + p.scene; }

const std::string& Figure::label(const gallery::PanelSpec& p) { return korean() && !p.labelKo.empty() ? p.labelKo : p.label; }

std::string Presets::load(const std::string& scenesDir, const std::string& galleryDir) {
    scenes_.clear();
    figures_.clear();
    manifest_.reset();
    if (!scenesDir.empty() && fs::is_directory(scenesDir))
        for (const auto& e : fs::directory_iterator(scenesDir))
            if (e.path().extension() == ".json") scenes_.push_back(e.path().string());
    std::sort(scenes_.begin(), scenes_.end());
#ifdef SHADELAB_FIGURE_PRESETS
    const std::string manifest = galleryDir + "/figures.json";
    if (galleryDir.empty() || !fs::exists(manifest)) return {};
    try {
        // The gallery's own reader: the same figures, checked the same way (located errors).
        manifest_ = std::make_unique<const gallery::Manifest>(gallery::readManifest(manifest));
        for (gallery::FigureNumber& fn : gallery::figureNumbers(*manifest_)) figures_.push_back({std::move(fn), galleryDir});
    } catch (const std::exception& e) {
        figures_.clear();
        return e.what();
    }
#else
    (void)galleryDir;  // without the gallery library: no figure presets
#endif
    return {};
}

std::optional<std::size_t> Presets::find(const std::string& number) const {
    for (std::size_t i = 0; i < figures_.size(); ++i)
        if (figures_[i].number() == number) return i;
    return std::nullopt;
}

std::vector<std::string> Presets::texts() const {
    std::vector<std::string> out;
    for (const Figure& f : figures_) {
        for (const Language l : {Language::English, Language::Korean}) {
            out.push_back(f.n.title(l));
            out.push_back(f.n.caption(l));
        }
        out.push_back(f.n.figure->explain);
        out.push_back(f.n.figure->explainKo);
        for (const gallery::PanelSpec* p : f.n.panels) {
            out.push_back(p->label);
            out.push_back(p->labelKo);
        }
    }
    return out;
}

}  // namespace shadelab::view
