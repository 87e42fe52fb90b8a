// The gallery's manifest (figures.json) as read: each figure's numbers, texts, scene, panels and
// plots. manifest.cpp reads it with located errors; the gallery and the viewer's presets use it.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <shadelab/i18n.h>

namespace shadelab::gallery {

struct PanelSpec {
    std::string label, labelKo, figure, captionEn, captionKo;  ///< labelKo: "label_ko", the label in Korean (empty: none given)
    std::string scene;  ///< this panel's scene file, when not the figure's
    std::vector<std::string> sets;
    bool normals = false;
    bool pathtrace = false;  ///< "backend": "pathtrace": the global solution, with `samples` paths a pixel
    int samples = 64;
    std::string clips;  ///< why this panel may clip (the exposure rule's exception); empty: it may not
    std::string unlit;  ///< why objects no light reaches are the panel's point (no such warning); empty: warn
    int supersample = 3;  ///< the scene's render.supersample: N × N samples a pixel (default 3; 1 when path-traced or normals)
    std::string where;    ///< "figures.json:LINE:COLUMN" of the panel, for messages about it
    std::string path;     ///< its key path, "figures.3.panels.1"
};

struct FigureSpec {
    std::vector<std::string> numbers;
    std::string section;  ///< the chapter's section it belongs to ("10.2"), a key of Manifest::sections
    std::string title, titleKo, captionEn, captionKo, explain, explainKo, scene;
    std::vector<std::string> titlesEn;  ///< one per number, for the numbers' own images (empty: `title`)
    std::vector<std::string> titlesKo;  ///< "titles_ko": the same in Korean (empty: `titleKo`)
    std::vector<PanelSpec> panels;
    std::vector<nlohmann::json> plots;  ///< validated by readManifest: kinds and keys known, types right
    int panelW = 300, panelH = 225;
    bool panelGiven = false;  ///< the manifest sets "panel" (else the first panel scene's aspect, 300 px on its long side)
    int columns = 4;  ///< cells per row, at most
    /// "order": "panels": the cells as the manifest lists them (a sequence that reads left to
    /// right across numbers, 1 → 4 → 16 → 64 samples); else each number's cells together, in the
    /// order of "numbers".
    bool listedOrder = false;
};

struct Section {
    std::string id, en, ko;
};

struct Manifest {
    std::string title, titleKo;     ///< the page's heading ("title", "title_ko"); empty: "Figures"
    std::vector<Section> sections;  ///< in the chapter's order
    std::vector<FigureSpec> figures;
    std::vector<std::string> absent;  ///< "absent": numbers the chapter skips ("10-36"), said so on the page where they would be
    bool korean = false;  ///< some Korean text is given: headings and labels in both languages
};

/// Whether a figure's number is one of the chapter's ("10-29"), not a name ("10-microfacet").
inline bool isChapterNumber(const std::string& n) { return n.find_first_not_of("0123456789-") == std::string::npos; }

/// The title of the image of one of figure f's numbers in a language: of a number of a group,
/// its own (titles_en, titles_ko), else the figure's (title, title_ko); English where the
/// manifest has no Korean. (The gallery heads its images with it, the viewer names its presets.)
inline std::string numberTitle(const FigureSpec& f, const std::string& number, Language language) {
    const auto it = std::find(f.numbers.begin(), f.numbers.end(), number);
    const std::size_t i = static_cast<std::size_t>(it - f.numbers.begin());
    const bool grouped = f.numbers.size() > 1 && it != f.numbers.end();
    if (language == Language::Korean) {
        if (grouped && i < f.titlesKo.size() && !f.titlesKo[i].empty()) return f.titlesKo[i];
        if (!f.titleKo.empty()) return f.titleKo;
    }
    return grouped && i < f.titlesEn.size() && !f.titlesEn[i].empty() ? f.titlesEn[i] : f.title;
}

/// One number of a figure as it stands alone (its own image, fig10-07.png; the viewer's preset
/// of that number). A number of a group has its own title (titles_en, titles_ko), its own
/// caption (its panels' captions, each once), and its own panels: those tagged with it and the untagged,
/// which belong to every number; a number none is tagged with has all of them.
struct FigureNumber {
    std::string number;                    ///< "10-7"
    const FigureSpec* figure = nullptr;    ///< the figure it is one of (its numbers, explanation and scene)
    std::vector<const PanelSpec*> panels;  ///< this number's, in the manifest's order
    /// Its title (numberTitle) and its caption in a language, English where there is none in it.
    std::string title(Language language) const { return numberTitle(*figure, number, language); }
    std::string caption(Language language) const {
        const bool korean = language == Language::Korean;
        std::string own;
        if (figure->numbers.size() > 1)
            for (const PanelSpec* p : panels)
                if (p->figure == number) {
                    const std::string& c = korean && !p->captionKo.empty() ? p->captionKo : p->captionEn;
                    if (!c.empty() && own.find(c) == std::string::npos) own += (own.empty() ? "" : " ") + c;  // each once
                }
        if (!own.empty()) return own;
        return korean && !figure->captionKo.empty() ? figure->captionKo : figure->captionEn;
    }
};

/// Every number of the manifest, in its order; each points into `m`, which must outlive them.
std::vector<FigureNumber> figureNumbers(const Manifest& m);

/// Reads figures.json; every error names file:line:column and the key path (InputError).
Manifest readManifest(const std::string& path);

/// A figure number with its part after the dash in two digits at least: "10-6" → "10-06" (file
/// names that sort in the chapter's order).
std::string padded(const std::string& number);

}  // namespace shadelab::gallery
