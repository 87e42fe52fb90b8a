// index.html: the figures grouped by the chapter's sections, with a table of contents; Korean
// first, as the chapter, then English; what to look for under each image; how to reproduce a
// panel folded away. Self-contained: no script or style from elsewhere, so it works offline.
#include <algorithm>

#include <fmt/format.h>

#include <sstream>

#include "gallery/figure.h"

namespace shadelab::gallery {

using nlohmann::json;

namespace {

std::string esc(const std::string& s) {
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

std::string s(const json& j, const char* key) { return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : ""; }

bool numbered(const json& numbers) {
    return std::all_of(numbers.begin(), numbers.end(), [](const json& n) { return isChapterNumber(n.get<std::string>()); });
}

std::string numberList(const json& numbers) {
    std::string r;
    for (const auto& n : numbers) r += (r.empty() ? "" : ", ") + n.get<std::string>();
    return r;
}

// "그림 10-29, 10-30 · Figure 10-29, 10-30" (or "Figure 7-1" where the gallery has no Korean);
// unnumbered figures by their title alone.
std::string heading(const json& f, bool korean) {
    const std::string ko = korean ? s(f, "title_ko") : "", en = s(f, "title");
    const std::string title = ko.empty() ? esc(en) : fmt::format("<span lang=\"ko\">{}</span> · {}", esc(ko), esc(en));
    if (!numbered(f["numbers"])) return title;
    const std::string nums = esc(numberList(f["numbers"]));
    return korean ? fmt::format("<span class=\"num\">그림 {} · Figure {}</span> {}", nums, nums, title)
                  : fmt::format("<span class=\"num\">Figure {}</span> {}", nums, title);
}

// What the image shows, for readers who cannot see it: the figure, then each cell.
std::string altText(const json& f) {
    std::string alt = numbered(f["numbers"]) ? fmt::format("Figure {}: {}. ", numberList(f["numbers"]), s(f, "title"))
                                             : fmt::format("{}. ", s(f, "title"));
    int k = 0;
    for (const auto& p : f["data"]["panels"]) {
        const std::string what = s(p, "alt").empty() ? s(p, "label") : s(p, "alt");
        alt += fmt::format("{}{}: {}", k++ ? "; " : "", s(p, "figure").empty() ? s(p, "kind") : "figure " + s(p, "figure"), what);
    }
    return alt + ".";
}

}  // namespace

std::string pageHtml(const json& figures, const std::vector<Section>& sections, const PageInfo& info) {
    std::ostringstream h;
    const bool ko = info.korean;
    int count = 0;
    for (const auto& f : figures)
        if (numbered(f["numbers"])) count += static_cast<int>(f["numbers"].size());
    if (count == 0) count = static_cast<int>(figures.size());  // none numbered: count the figures
    const std::string en = info.title.empty() ? "Figures" : info.title;
    const std::string title = ko && !info.titleKo.empty() ? esc(info.titleKo) + " · " + esc(en) : esc(en);
    h << "<!DOCTYPE html>\n<html lang=\"" << (ko ? "ko" : "en")
      << R"("><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>)" << title << R"( (shadelab)</title>
<style>
 body { font-family: "Noto Sans CJK KR", "DejaVu Sans", sans-serif; margin: 0; color: #1a1a1f; background: #f4f4f6; line-height: 1.5; }
 :lang(ko) { word-break: keep-all; }
 header { background: #22242c; color: #fff; padding: 22px 32px; }
 header h1 { margin: 0 0 6px 0; font-size: 24px; } header p { margin: 0; color: #c8cad4; }
 .layout { display: flex; align-items: flex-start; }
 nav { position: sticky; top: 0; max-height: 100vh; overflow-y: auto; width: 300px; flex: none; padding: 14px 18px;
       background: #fff; border-right: 1px solid #ddd; font-size: 13px; box-sizing: border-box; }
 nav h2 { font-size: 13px; margin: 14px 0 4px; color: #555; } nav ol { margin: 0; padding-left: 0; list-style: none; }
 nav a { color: #3050a0; text-decoration: none; } nav a:hover { text-decoration: underline; }
 main { padding: 8px 28px 40px; max-width: 1300px; min-width: 0; }
 h2.section { margin: 28px 0 6px; font-size: 21px; border-bottom: 2px solid #d9a520; padding-bottom: 4px; }
 article { background: #fff; border-radius: 8px; padding: 18px 22px; margin: 18px 0; box-shadow: 0 1px 3px rgba(0,0,0,.08); }
 h3 { margin: 0 0 6px 0; font-size: 18px; } .num { color: #8a6a10; margin-right: 6px; }
 .cap-ko { font-size: 15px; margin: 2px 0; } .cap-en { color: #555; margin: 2px 0 12px; }
 figure { margin: 0; } img { max-width: 100%; height: auto; border: 1px solid #e2e2e6; }
 .look { background: #f7f3e6; border-left: 4px solid #d9a520; padding: 8px 12px; margin: 12px 0; }
 .look p { margin: 4px 0; } details { margin: 8px 0; font-size: 13px; } summary { cursor: pointer; color: #3050a0; }
 pre { background: #f0f1f4; padding: 8px 12px; overflow-x: auto; font-size: 12px; }
 table { border-collapse: collapse; font-size: 12px; margin: 8px 0; } td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; vertical-align: top; }
 .singles a { margin-right: 10px; } footer { color: #777; padding: 0 32px 24px; font-size: 12px; }
 @media (max-width: 900px) { .layout { display: block; } nav { position: static; width: auto; max-height: none; } }
</style></head><body>
<header><h1>)" << title << "</h1>\n<p>" << count << (count == 1 ? " figure" : " figures")
      << ", each rendered or drawn by shadelab from the scene files in " << esc(info.sceneDir)
      << (ko ? " · 그림마다 장면 파일에서 렌더링" : "") << " (backend: " << esc(info.backend) << R"()</p></header>
<div class="layout"><nav aria-label=")" << (ko ? "차례 · Contents" : "Contents") << R"(">
)";
    // Sections in the manifest's order; figures without one go last, under "Other".
    std::vector<Section> order = sections;
    bool other = false;
    for (const auto& f : figures) other |= s(f, "section").empty();
    // A gallery without sections is one list, under no heading.
    if (other) order.push_back({"", sections.empty() ? "" : "Other figures", sections.empty() ? "" : "그 밖의 그림"});
    auto inSection = [&](const json& f, const Section& sec) { return s(f, "section") == sec.id; };
    // "10.2 지역 조명모델 · The local illumination model"; "Other figures".
    auto sectionName = [&](const Section& sec, bool html) {
        std::string r = sec.id.empty() ? "" : esc(sec.id) + " ";
        if (ko && !sec.ko.empty()) r += (html ? "<span lang=\"ko\">" + esc(sec.ko) + "</span>" : esc(sec.ko)) + " · ";
        return r + esc(sec.en);
    };
    for (const Section& sec : order) {
        if (!sec.en.empty())
            h << "<h2><a href=\"#sec-" << esc(sec.id) << "\">" << sectionName(sec, false) << "</a></h2>\n";
        h << "<ol>\n";
        for (const auto& f : figures)
            if (inSection(f, sec)) {
                const std::string label = numbered(f["numbers"]) ? numberList(f["numbers"]) : std::string("·");
                const std::string t = !ko || s(f, "title_ko").empty() ? s(f, "title") : s(f, "title_ko");
                h << "<li><a href=\"#" << esc(s(f, "file")) << "\">" << esc(label) << " " << esc(t) << "</a></li>\n";
            }
        h << "</ol>\n";
    }
    h << "</nav>\n<main>\n";
    for (const Section& sec : order) {
        if (!sec.en.empty()) h << "<h2 class=\"section\" id=\"sec-" << esc(sec.id) << "\">" << sectionName(sec, true) << "</h2>\n";
        for (const auto& f : figures) {
            if (!inSection(f, sec)) continue;
            h << "<article id=\"" << esc(s(f, "file")) << "\">\n<h3>" << heading(f, ko) << "</h3>\n";
            if (!s(f, "caption_ko").empty() && s(f, "caption_ko") != s(f, "title_ko"))
                h << "<p class=\"cap-ko\" lang=\"ko\">" << esc(s(f, "caption_ko")) << "</p>\n";
            if (!s(f, "caption_en").empty()) h << "<p class=\"cap-en\" lang=\"en\">" << esc(s(f, "caption_en")) << "</p>\n";
            h << "<figure><img src=\"" << esc(s(f, "file")) << "\" alt=\"" << esc(altText(f)) << "\" width=\"" << f["data"]["width"]
              << "\" height=\"" << f["data"]["height"] << "\"></figure>\n";
            if (!s(f, "explain").empty() || !s(f, "explain_ko").empty()) {
                h << "<div class=\"look\">";
                if (!s(f, "explain_ko").empty()) h << "<p lang=\"ko\"><b>볼 것.</b> " << esc(s(f, "explain_ko")) << "</p>";
                if (!s(f, "explain").empty()) h << "<p lang=\"en\"><b>What to look for.</b> " << esc(s(f, "explain")) << "</p>";
                h << "</div>\n";
            }
            if (!f["singles"].empty()) {
                h << "<p class=\"singles\">" << (ko ? "각 그림 · each figure alone: " : "each figure alone: ");
                for (const auto& sg : f["singles"])
                    h << "<a href=\"" << esc(s(sg, "file")) << "\">" << (ko ? "그림 " : "Figure ") << esc(s(sg, "number")) << "</a>";
                h << "</p>\n";
            }
            h << "<details><summary>" << (ko ? "다시 만들기 · Reproduce it" : "Reproduce it") << "</summary>\n<pre>"
              << esc(s(f, "command")) << "</pre>\n";
            bool any = false;
            for (const auto& p : f["data"]["panels"]) any |= p.contains("command");
            if (any) {
                h << "<table><tr><th>panel</th><th>render it alone</th></tr>\n";
                for (const auto& p : f["data"]["panels"])
                    if (p.contains("command"))
                        h << "<tr><td>" << esc(s(p, "label")) << "</td><td><code>" << esc(s(p, "command")) << "</code></td></tr>\n";
                h << "</table>\n";
            }
            h << "</details>\n</article>\n";
        }
    }
    h << R"(</main></div>
<footer id="status">)" << (ko ? "장면 파일 · scene files: " : "Scene files: ") << esc(info.sceneDir) << ". "
      << (ko ? "다시 만들기 · regenerate: " : "Regenerate: ") << "<code>" << esc(info.command) << R"(</code>.</footer>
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
