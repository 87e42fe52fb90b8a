// The viewer's font atlas: DejaVu Sans for Latin, Greek and symbols, Noto Sans CJK KR merged in
// for Korean, each file read once. The atlas holds the characters of every text the viewer can
// show (not all 11,172 Hangul syllables: a large atlas), built again before a frame when a scene
// or a figure brings new ones.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <imgui.h>

#include "text.h"

namespace shadelab::view {

class FontAtlas {
public:
    /// Reads the fonts' files and wants every Korean text of the catalogue. Returns a note for
    /// the view where Korean cannot be drawn (no CJK font), else "".
    std::string load();
    /// The atlas must hold the characters of `text`: built again before the next frame if new.
    void want(std::string_view text);
    /// Before ImGui's frame: builds the atlas again if it lacks a character wanted, and starts
    /// the GL backend's frame (text sampled nearest). Returns what to say once (characters no
    /// font has), else "".
    std::string beginFrame(float size);
    /// After ImGui::Render: a character drawn without a glyph (ImGui's replacement mark) is
    /// said once. Returns what to say, else "".
    std::string checkDrawn();

private:
    std::string build(float size);

    Glyphs glyphs_;
    bool stale_ = true;
    bool texture_ = false;  // the GL backend has made its font texture (at the first frame)
    bool nearest_ = false;  // that texture samples nearest
    ImVector<ImWchar> ranges_;
    std::vector<unsigned char> latin_, cjk_;
    std::set<std::uint32_t> missing_;
    bool fallbackSaid_ = false;
};

}  // namespace shadelab::view
