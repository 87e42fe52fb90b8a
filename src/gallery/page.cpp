// The gallery's pages, one per language (index.html in the first, Korean where it is drawn;
// index.en.html in English), each entirely in its language and showing that language's images:
// the figures grouped by the chapter's sections, with a table of contents; what to look for
// under each image; how to reproduce a panel folded away; a link to the other language's page
// at the top. Self-contained: no script or style from elsewhere, so it works offline.
#include <algorithm>

#include <fmt/format.h>

#include <sstream>

#include <shadelab/gallery.h>

#include "gallery/figure.h"
#include <shadelab/i18n_format.h>

#include "gallery/html.h"

namespace shadelab::gallery {

using nlohmann::json;

namespace {

std::string esc(const std::string& s) { return gallery::htmlEscape(s); }

std::string s(const json& j, const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : ""; }

bool numbered(const json& numbers) {
    return std::all_of(numbers.begin(), numbers.end(), [](const json& n) { return isChapterNumber(n.get<std::string>()); });
}

std::string numberList(const json& numbers) {
    std::string r;
    for (const auto& n : numbers) r += (r.empty() ? "" : ", ") + n.get<std::string>();
    return r;
}

// The manifest's text in the page's language: its Korean where it has one.
std::string inLanguage(const json& f, const char* en, const char* ko, Language language) {
    return language == Language::Korean && !s(f, ko).empty() ? s(f, ko) : s(f, en);
}

// The figure's anchor on every page: its file's stem ("fig10-29-31"), the same in every language,
// so that a link to a figure works on both pages.
std::string anchorOf(const json& f) {
    const std::string file = s(f, "file");
    return file.substr(0, file.rfind(".png"));
}

// A figure number's anchor: "10-7" → "fig10-07", as its image's file is named; a figure of
// one number has it as its anchor, a group has one for each of its numbers besides its own.
std::string numberAnchor(const std::string& number) {
    const std::string file = figureFileName(number);
    return file.substr(0, file.rfind(".png"));
}

// "10-36" → {10, 36}, to put numbers in the chapter's order; {-1, -1} for a name.
std::pair<int, int> numberKey(const std::string& number) {
    const auto dash = number.find('-');
    if (!isChapterNumber(number) || dash == std::string::npos || dash == 0 || dash + 1 >= number.size()) return {-1, -1};
    return {std::stoi(number.substr(0, dash)), std::stoi(number.substr(dash + 1))};
}

// Which renderer drew a figure's panels, in the page's language: "Rendered by the CPU
// renderer (3 panels)", several where they differ; for a figure of plots and drawings alone,
// that nothing of it is rendered.
std::string drawnBy(const json& panels) {
    std::vector<std::pair<std::string, int>> by;  // in the order met
    int cells = 0;
    for (const auto& p : panels) {
        ++cells;
        const std::string r = s(p, "renderer");
        if (r.empty()) continue;
        auto it = std::find_if(by.begin(), by.end(), [&](const auto& e) { return e.first == r; });
        if (it == by.end()) by.push_back({r, 1});
        else ++it->second;
    }
    if (by.empty()) return tr("Nothing here is rendered: every cell is a plot or a drawing the gallery draws.");
    std::string list;
    for (const auto& [r, n] : by) {
        const std::string name = r == "pathtrace" ? tr("path tracing")
                                 : r == "gl"      ? tr("the OpenGL renderer")
                                                  : tr("the CPU renderer");
        list += (list.empty() ? "" : ", ") + trnf("{0} ({1} panel)", "{0} ({1} panels)", static_cast<unsigned long>(n), name, n);
    }
    int rendered = 0;
    for (const auto& e : by) rendered += e.second;
    return rendered < cells ? trf("Rendered by {}; the other cells are plots and drawings the gallery draws.", list)
                            : trf("Rendered by {}.", list);
}

// What the gallery drew on top of the rendered panels, which their commands do not make: one
// line per kind of mark, with the panels it is on.
std::string marksOn(const json& f, const json& panels) {
    std::vector<std::pair<std::string, std::vector<std::string>>> marks;
    for (const auto& p : panels)
        if (p.contains("marks"))
            for (const auto& m : p["marks"]) {
                auto it = std::find_if(marks.begin(), marks.end(), [&](const auto& e) { return e.first == m.get<std::string>(); });
                if (it == marks.end()) marks.push_back({m.get<std::string>(), {s(p, "label")}});
                else it->second.push_back(s(p, "label"));
            }
    if (marks.empty()) return "";
    std::string out = "<p class=\"marks\">" + esc(tr("Drawn on top of the rendered panels by the gallery, so not in the images the "
                                                     "commands above make:")) + "</p>\n<ul class=\"marks\">\n";
    for (const auto& [kind, on] : marks) {
        std::string what;
        if (kind == "lights")
            what = tr("the lights where they are: a dot with rays for a positional light, the cone's edge on "
                      "the floor and its dashed sides for a spotlight, parallel arrows for a directional light, an area light's "
                      "rectangle with its sample points (filled, without them, where it has more than 16: the area light itself)");
        else if (kind == "wireframe")
            what = tr("the faces' edges and vertices (dashed: the triangles each face is drawn as)");
        else if (kind == "contours") {
            // In the colours plots.cpp draws them in, level by level.
            static const char* const colours[] = {N_("orange"), N_("cyan"), N_("green"), N_("pink")};
            std::string levels;
            std::size_t k = 0;
            if (f.contains("data") && f["data"].contains("contours"))
                for (const auto& l : f["data"]["contours"]["levels"])
                    levels += (levels.empty() ? "" : ", ") + fmt::format("{:g} % ({})", l.get<double>() * 100, tr(colours[k++ % 4]));
            what = trf("contour lines where the brightness falls to a fraction of the panel's brightest pixel: {}", levels);
        } else if (kind == "row")
            what = tr("the red line of the row the intensity is measured along");
        else if (kind == "outline")
            what = tr("grey outlines of the objects the panel shows black (the light has none of their colour)");
        else if (kind == "point")
            what = tr("the probed point P, a ring and a dot");
        else if (kind == "inset" && f.contains("data") && f["data"].contains("inset"))
            what = trf("a magnified view (× {}) of the small framed square, in the top-right corner, pixel for pixel",
                       f["data"]["inset"]["zoom"].get<int>());
        else
            what = kind;
        std::string labels;
        for (const auto& l : on) labels += (labels.empty() ? "" : ", ") + ("“" + l + "”");
        out += "<li>" + esc(what) + " — " + esc(labels) + "</li>\n";
    }
    return out + "</ul>\n";
}

// The figure's image of the page's language ("images" in gallery.json).
const json& imageOf(const json& f, Language language) { return f["images"][i18n::languageCode(language)]; }

// "Figure 10-29, 10-30 Attenuation …" ("그림 10-29, 10-30 약화함수 …"); unnumbered figures by
// their title alone.
std::string heading(const json& f, Language language) {
    const std::string title = esc(inLanguage(f, "title", "title_ko", language));
    if (!numbered(f["numbers"])) return title;
    return fmt::format("<span class=\"num\">{}</span> {}", esc(trf("Figure {}", numberList(f["numbers"]))), title);
}

// What the image shows, for readers who cannot see it: the figure, then each cell, in the
// page's language (the cells' alt texts are the image's).
std::string altText(const json& f, Language language) {
    const std::string title = inLanguage(f, "title", "title_ko", language);
    std::string alt = numbered(f["numbers"]) ? trf("Figure {}", numberList(f["numbers"])) + " " + title + ". " : title + ". ";
    int k = 0;
    for (const auto& p : imageOf(f, language)["panels"]) {
        const std::string what = s(p, "alt").empty() ? s(p, "label") : s(p, "alt");
        const std::string kind = s(p, "kind");
        const std::string which = !s(p, "figure").empty() ? trf("Figure {}", s(p, "figure"))
                                  : kind == "plot"        ? tr("plot")
                                  : kind == "diagram"     ? trc("gallery cell", "drawing")
                                  : kind == "drawing"     ? trc("gallery cell", "drawing")
                                                          : tr("render");
        alt += fmt::format("{}{} — {}", k++ ? "; " : "", which, what);
    }
    return alt + ".";
}

}  // namespace

bool saysNoMore(const std::string& caption, const std::string& title) {
    if (caption == title) return true;
    const std::string sep = " \u00b7 ";
    std::vector<std::string> parts;
    std::string distinct;
    for (std::size_t at = 0;;) {
        const std::size_t next = caption.find(sep, at);
        const std::string part = caption.substr(at, next == std::string::npos ? std::string::npos : next - at);
        if (std::find(parts.begin(), parts.end(), part) == parts.end()) {
            distinct += (parts.empty() ? "" : sep) + part;
            parts.push_back(part);
        }
        if (next == std::string::npos) break;
        at = next + sep.size();
    }
    return distinct == title;
}

std::string pageHtml(const json& figures, const std::vector<Section>& sections, const PageInfo& info) {
    i18n::LanguageScope scope(info.language);
    const Language language = info.language;
    const bool ko = language == Language::Korean;
    std::ostringstream h;
    int count = 0;
    for (const auto& f : figures)
        if (numbered(f["numbers"])) count += static_cast<int>(f["numbers"].size());
    if (count == 0) count = static_cast<int>(figures.size());  // none numbered: count the figures
    const std::string own = ko && !info.titleKo.empty() ? info.titleKo : info.title;
    const std::string title = esc(own.empty() ? tr("Figures") : own);
    h << "<!DOCTYPE html>\n<html lang=\"" << i18n::languageCode(language)
      << R"("><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>)" << title << R"( (shadelab)</title>
)";
    for (const auto& [other, file] : info.pages)
        if (other != language)
            h << "<link rel=\"alternate\" hreflang=\"" << i18n::languageCode(other) << "\" href=\"" << esc(file) << "\">\n";
    h << R"(<style>
 body { font-family: )" << (ko ? R"("Noto Sans CJK KR", "DejaVu Sans")" : R"("DejaVu Sans", "Noto Sans CJK KR")") << R"(, sans-serif; margin: 0; color: #1a1a1f; background: #f4f4f6; line-height: 1.5; }
 :lang(ko) { word-break: keep-all; }
 header { background: #22242c; color: #fff; padding: 22px 32px; }
 header h1 { margin: 0 0 6px 0; font-size: 24px; } header p { margin: 0; color: #c8cad4; }
 header .languages { float: right; margin: 0 0 0 16px; } header .languages a { color: #ffd866; }
 .layout { display: flex; align-items: flex-start; }
 nav { position: sticky; top: 0; max-height: 100vh; overflow-y: auto; width: 300px; flex: none; padding: 14px 18px;
       background: #fff; border-right: 1px solid #ddd; font-size: 13px; box-sizing: border-box; }
 nav h2 { font-size: 13px; margin: 14px 0 4px; color: #555; } nav ol { margin: 0; padding-left: 0; list-style: none; }
 nav a { color: #3050a0; text-decoration: none; } nav a:hover { text-decoration: underline; }
 main { padding: 8px 28px 40px; max-width: 1300px; min-width: 0; }
 h2.section { margin: 28px 0 6px; font-size: 21px; border-bottom: 2px solid #d9a520; padding-bottom: 4px; }
 article { background: #fff; border-radius: 8px; padding: 18px 22px; margin: 18px 0; box-shadow: 0 1px 3px rgba(0,0,0,.08); }
 h3 { margin: 0 0 6px 0; font-size: 18px; } .num { color: #8a6a10; margin-right: 6px; }
 .caption { color: #444; margin: 2px 0 12px; }
 figure { margin: 0; } img { max-width: 100%; height: auto; border: 1px solid #e2e2e6; }
 .look { background: #f7f3e6; border-left: 4px solid #d9a520; padding: 8px 12px; margin: 12px 0; }
 .look h4 { margin: 2px 0; font-size: 14px; } .look p { margin: 4px 0; }
 details { margin: 8px 0; font-size: 13px; } summary { cursor: pointer; color: #3050a0; }
 pre { background: #f0f1f4; padding: 8px 12px; overflow-x: auto; font-size: 12px; }
 table { border-collapse: collapse; font-size: 12px; margin: 8px 0; } td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; vertical-align: top; }
 .drawn { color: #555; font-size: 13px; margin: 6px 0; } .absent { color: #555; font-style: italic; margin: 18px 4px; }
 ul.marks { font-size: 13px; margin: 4px 0 8px; }
 .singles a { margin-left: 10px; } footer { color: #777; padding: 0 32px 24px; font-size: 12px; }
 @media (max-width: 900px) { .layout { display: block; } nav { position: static; width: auto; max-height: none; } }
</style></head><body>
<header>)";
    // The other languages' pages, each named in its own language.
    if (info.pages.size() > 1) {
        h << "<p class=\"languages\">";
        for (const auto& [other, file] : info.pages)
            if (other != language)
                h << "<a href=\"" << esc(file) << "\" hreflang=\"" << i18n::languageCode(other) << "\" lang=\"" << i18n::languageCode(other) << "\">"
                  << (other == Language::Korean ? "한국어" : "English") << "</a>";
        h << "</p>";
    }
    h << "<h1>" << title << "</h1>\n<p>"
      << esc(trnf("{0} figure, rendered or drawn by shadelab from the scene files in {1}; under each, which renderer drew it",
                  "{0} figures, each rendered or drawn by shadelab from the scene files in {1}; under each, which renderer drew it",
                  static_cast<unsigned long>(count), count, info.sceneDir))
      << R"(</p></header>
<div class="layout"><nav aria-label=")" << esc(tr("Contents")) << R"(">
)";
    // Sections in the manifest's order; figures without one go last, under "Other figures".
    std::vector<Section> order = sections;
    bool other = false;
    for (const auto& f : figures) other |= s(f, "section").empty();
    // A gallery without sections is one list, under no heading.
    if (other) order.push_back({"", sections.empty() ? "" : "Other figures", ""});
    auto inSection = [&](const json& f, const Section& sec) { return s(f, "section") == sec.id; };
    // "10.2 지역 조명모델" or "10.2 The local illumination model"; "Other figures".
    auto sectionName = [&](const Section& sec) {
        const std::string name = sec.id.empty() ? tr("Other figures") : ko && !sec.ko.empty() ? sec.ko : sec.en;
        return (sec.id.empty() ? "" : esc(sec.id) + " ") + esc(name);
    };
    for (const Section& sec : order) {
        if (!sec.en.empty()) h << "<h2><a href=\"#sec-" << esc(sec.id) << "\">" << sectionName(sec) << "</a></h2>\n";
        h << "<ol>\n";
        for (const auto& f : figures)
            if (inSection(f, sec)) {
                const std::string label = numbered(f["numbers"]) ? numberList(f["numbers"]) : std::string("·");
                h << "<li><a href=\"#" << esc(anchorOf(f)) << "\">" << esc(label) << " " << esc(inLanguage(f, "title", "title_ko", language))
                  << "</a></li>\n";
            }
        h << "</ol>\n";
    }
    h << "</nav>\n<main>\n";
    // The numbers the chapter skips, each said where it would be: before the first figure after
    // it, where the page has figures on both sides of it.
    std::vector<std::pair<std::pair<int, int>, std::string>> absent;
    for (const std::string& n : info.absent)
        if (numberKey(n).first >= 0) absent.push_back({numberKey(n), n});
    std::sort(absent.begin(), absent.end());
    auto firstKey = [](const json& f) {
        std::pair<int, int> k{-1, -1};
        for (const auto& n : f["numbers"])
            if (const auto nk = numberKey(n.get<std::string>()); nk.first >= 0 && (k.first < 0 || nk < k)) k = nk;
        return k;
    };
    std::pair<int, int> before{-1, -1};  // the highest number of the figures so far
    std::string prevNumber;
    for (const Section& sec : order) {
        if (!sec.en.empty()) h << "<h2 class=\"section\" id=\"sec-" << esc(sec.id) << "\">" << sectionName(sec) << "</h2>\n";
        for (const auto& f : figures) {
            if (!inSection(f, sec)) continue;
            const json& img = imageOf(f, language);
            if (const auto k = firstKey(f); k.first >= 0) {
                for (const auto& [ak, an] : absent)
                    if (before.first >= 0 && before < ak && ak < k)
                        h << "<p class=\"absent\" id=\"" << esc(numberAnchor(an)) << "\">"
                          << esc(trf("The chapter has no Figure {0}: its numbering goes from {1} to {2}.", an, prevNumber,
                                     f["numbers"][0].get<std::string>()))
                          << "</p>\n";
                for (const auto& n : f["numbers"])
                    if (const auto nk = numberKey(n.get<std::string>()); nk.first >= 0 && nk > before) before = nk, prevNumber = n.get<std::string>();
            }
            h << "<article id=\"" << esc(anchorOf(f)) << "\">\n";
            // Each number of a group has its anchor too (#fig10-07 in fig10-06-08).
            for (const auto& n : f["numbers"])
                if (numberAnchor(n.get<std::string>()) != anchorOf(f)) h << "<span id=\"" << esc(numberAnchor(n.get<std::string>())) << "\"></span>";
            h << "<h3>" << heading(f, language) << "</h3>\n";
            // The caption, where it says more than the title.
            const std::string caption = inLanguage(f, "caption_en", "caption_ko", language);
            if (!caption.empty() && !saysNoMore(caption, inLanguage(f, "title", "title_ko", language)))
                h << "<p class=\"caption\">" << esc(caption) << "</p>\n";
            h << "<figure><img src=\"" << esc(s(img, "file")) << "\" alt=\"" << esc(altText(f, language)) << "\" width=\"" << img["width"]
              << "\" height=\"" << img["height"] << "\"></figure>\n";
            h << "<p class=\"drawn\">" << esc(drawnBy(img["panels"])) << "</p>\n";
            if (img.contains("program")) {
                const json& pr = img["program"];
                h << "<p class=\"program\"><a href=\"" << esc(s(pr, "file")) << "\">"
                  << esc(s(pr, "kind") == "glsl" ? trf("The OpenGL program of panel \"{}\" (C, GLSL shaders)", s(pr, "label"))
                                                 : trf("The OpenGL program of panel \"{}\" (C, fixed-function GL)", s(pr, "label")))
                  << "</a></p>\n";
            }
            if (const std::string look = inLanguage(f, "explain", "explain_ko", language); !look.empty())
                h << "<div class=\"look\"><h4>" << esc(tr("What to look for")) << "</h4><p>" << esc(look) << "</p></div>\n";
            if (!img["singles"].empty()) {
                h << "<p class=\"singles\">" << esc(tr("Each figure alone:"));
                for (const auto& sg : img["singles"])
                    h << "<a href=\"" << esc(s(sg, "file")) << "\">" << esc(trf("Figure {}", s(sg, "number"))) << "</a>";
                h << "</p>\n";
            }
            h << "<details><summary>" << esc(tr("Reproduce it")) << "</summary>\n<pre>" << esc(s(f, "command")) << "</pre>\n";
            bool any = false;
            for (const auto& p : img["panels"]) any |= p.contains("command");
            if (any) {
                h << "<table><tr><th>" << esc(tr("panel")) << "</th><th>" << esc(tr("render it alone")) << "</th></tr>\n";
                for (const auto& p : img["panels"])
                    if (p.contains("command"))
                        h << "<tr><td>" << esc(s(p, "label")) << "</td><td><code>" << esc(s(p, "command")) << "</code></td></tr>\n";
                h << "</table>\n";
            }
            h << marksOn(f, img["panels"]);
            h << "</details>\n</article>\n";
        }
    }
    h << R"(</main></div>
<footer id="status">)" << esc(trf("Scene files: {}.", info.sceneDir)) << " "
      << trf("Regenerate: {}.", "<code>" + esc(info.command) + "</code>") << R"(</footer>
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

}  // namespace shadelab::gallery
