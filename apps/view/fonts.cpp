#include "fonts.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <backends/imgui_impl_opengl3.h>
#include <shadelab/gl_api.h>

#include <fmt/format.h>

namespace shadelab::view {

namespace {

std::vector<unsigned char> readFile(const char* path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string utf8(std::uint32_t cp) {
    std::string s;
    if (cp < 0x80) {
        s += static_cast<char>(cp);
    } else if (cp < 0x800) {
        s += static_cast<char>(0xC0 | (cp >> 6));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        s += static_cast<char>(0xE0 | (cp >> 12));
        s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        s += static_cast<char>(0xF0 | (cp >> 18));
        s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    }
    return s;
}

}  // namespace

std::string FontAtlas::load() {
#ifdef __EMSCRIPTEN__
    // The page's own: subsets of the same two fonts made at build time (cmake/WebPage.cmake), the
    // Korean one a plain OpenType file.
    latin_ = readFile("/share/shadelab/fonts/latin.ttf");
    cjk_ = readFile("/share/shadelab/fonts/korean.otf");
#else
    latin_ = readFile("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
    cjk_ = readFile("/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc");
#endif
    // All of the catalogue's Korean (the language changes at any time, and a message may come
    // from any part of the library), and the menu's name of the language.
    for (const std::string_view t : i18n::translations(Language::Korean)) glyphs_.add(t);
    glyphs_.add("한국어");
    stale_ = true;  // built before the first frame
    if (!cjk_.empty()) return {};
    std::string note = tr("no CJK font (fonts-noto-cjk): Korean labels fall back to ImGui's font");
    std::fprintf(stderr, "shadelab-view: %s\n", note.c_str());
    return note;
}

void FontAtlas::want(std::string_view text) {
    if (glyphs_.add(text)) stale_ = true;
}

std::string FontAtlas::beginFrame(float size) {
    std::string said;
    if (stale_) said = build(size);  // between frames: a new scene or figure brought characters the atlas lacks
    ImGui_ImplOpenGL3_NewFrame();
    texture_ = true;
    if (!nearest_ && ImGui::GetIO().Fonts->TexID) {
        // Text is drawn at the atlas's own size on whole pixels: nearest sampling gives the same
        // pixels as bilinear, and on llvmpipe costs less for every fragment of the panels.
        glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(ImGui::GetIO().Fonts->TexID)));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        nearest_ = true;
    }
    return said;
}

// A character drawn that the atlas has no glyph for is drawn as ImGui's fallback glyph (U+FFFD):
// looked for in what the frame drew (a glyph is a quad, its first two corners at the glyph's
// top-left and top-right in the atlas).
std::string FontAtlas::checkDrawn() {
    if (fallbackSaid_) return {};
    const ImFontGlyph* g = ImGui::GetIO().Fonts->Fonts[0]->FallbackGlyph;
    const ImDrawData* dd = ImGui::GetDrawData();
    if (!g || !g->Visible || !dd) return {};
    for (int n = 0; n < dd->CmdListsCount; ++n) {
        const ImVector<ImDrawVert>& v = dd->CmdLists[n]->VtxBuffer;
        for (int i = 0; i + 1 < v.Size; ++i)
            if (v[i].uv.x == g->U0 && v[i].uv.y == g->V0 && v[i + 1].uv.x == g->U1 && v[i + 1].uv.y == g->V0) {
                fallbackSaid_ = true;
                std::string said = tr("a character with no glyph in the fonts was drawn as a replacement mark");
                std::fprintf(stderr, "shadelab-view: %s\n", said.c_str());
                return said;
            }
    }
    return {};
}

// The atlas, from the characters wanted (ImGui 1.86: cleared, the fonts added, built, and the GL
// font texture made again); a character no font has is said once.
std::string FontAtlas::build(float size) {
    stale_ = false;
    ImGuiIO& io = ImGui::GetIO();
    // Latin-1, Greek (α σ θ), punctuation (— …), super- and subscripts (ⁿ), arrows and maths
    // (→ Σ ×), shapes; then every character wanted.
    static const ImWchar symbols[] = {0x0370, 0x03FF, 0x2000, 0x206F, 0x2070, 0x209F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0x25A0, 0x25FF, 0};
    ImFontGlyphRangesBuilder b;
    b.AddRanges(io.Fonts->GetGlyphRangesDefault());
    b.AddRanges(symbols);
    for (const std::uint32_t cp : glyphs_.all())
        if (cp <= IM_UNICODE_CODEPOINT_MAX) b.AddChar(static_cast<ImWchar>(cp));
    b.AddChar(static_cast<ImWchar>(IM_UNICODE_CODEPOINT_INVALID));  // U+FFFD: ImGui's fallback glyph, which checkDrawn looks for
    ranges_.clear();
    b.BuildRanges(&ranges_);
    io.Fonts->Clear();
    if (!latin_.empty()) {
        ImFontConfig cfg;
        cfg.FontDataOwnedByAtlas = false;  // read once, kept here
        io.Fonts->AddFontFromMemoryTTF(latin_.data(), static_cast<int>(latin_.size()), size, &cfg, ranges_.Data);
    } else {
        io.Fonts->AddFontDefault();
    }
    if (!cjk_.empty()) {
        ImFontConfig cfg;
        cfg.MergeMode = true;
        cfg.FontDataOwnedByAtlas = false;
#ifndef __EMSCRIPTEN__
        cfg.FontNo = 1;  // the .ttc's Korean face (Noto Sans CJK KR)
#endif
        // Noto CJK draws smaller than DejaVu at one size.
        io.Fonts->AddFontFromMemoryTTF(cjk_.data(), static_cast<int>(cjk_.size()), size * 1.08f, &cfg, ranges_.Data);
    }
    io.Fonts->Build();
    if (texture_) {  // after the first frame: the texture the GL backend made is made again
        ImGui_ImplOpenGL3_DestroyFontsTexture();
        ImGui_ImplOpenGL3_CreateFontsTexture();
        nearest_ = false;
    }
    // Every character wanted must have a glyph: say which have none, once.
    const ImFont* font = io.Fonts->Fonts[0];
    std::string chars;
    int count = 0;
    for (const std::uint32_t cp : glyphs_.all()) {
        if (missing_.count(cp)) continue;
        if (cp <= IM_UNICODE_CODEPOINT_MAX && font->FindGlyphNoFallback(static_cast<ImWchar>(cp))) continue;
        missing_.insert(cp);
        if (++count <= 40) chars += fmt::format("{}{} (U+{:04X})", chars.empty() ? "" : ", ", utf8(cp), cp);
    }
    if (count == 0) return {};
    if (count > 40) chars += trf(" and {} more", count - 40);
    std::string said = trf("characters with no glyph in the fonts: {}", chars);
    std::fprintf(stderr, "shadelab-view: %s\n", said.c_str());
    return said;
}

}  // namespace shadelab::view
