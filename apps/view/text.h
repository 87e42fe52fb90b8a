// The viewer's words. Every string it shows goes through shadelab::i18n (po/ko.po, in the
// chapter's terms; docs/i18n.md): the panels' labels and tooltips through L() and tooltip()
// (panels.cpp), messages through tr() and trf(). Here: how the menus name enum values, presets
// and shapes, and the set of characters the font atlas must hold (app.cpp builds it).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <shadelab/i18n.h>
#include <shadelab/names.h>

#include <shadelab/i18n_format.h>

namespace shadelab::view {

inline bool korean() { return i18n::language() == Language::Korean; }

/// A word and the scene file's name for it, as a menu shows them: the name alone in English;
/// in Korean the word first and the name after it, "구로 셰이딩 (gouraud)", "쿡/토렌스 (메탈
/// 셰이딩, cook-torrance)" (the name is what the file and `--set` say).
std::string wordAndName(const char* word, std::string_view name);

/// An enum value as the menus show it (displayName, the chapter's word; wordAndName).
template <class E>
std::string enumLabel(E value) {
    return wordAndName(displayName(value), nameOf(value));
}

/// A material as the menus show it: a preset by its word and name ("황동 (brass)"), a scene's
/// own material by its name.
std::string materialLabel(std::string_view name);

/// A shape ("sphere") as the menus show it ("구 (sphere)").
std::string shapeLabel(std::string_view shape);

/// The chapter's two illumination models as split words (`split local global`): the word, the
/// backend that draws it and its name (a msgid, "지역 조명모델"); null for any other word.
struct ModelWord {
    const char *word, *backend, *label;
};
const ModelWord* modelWord(std::string_view word);

/// The characters the viewer has to draw: every Korean text of the catalogue, the gallery's
/// Korean, and the names an opened scene brings (its file, its materials). add() says whether a
/// character was new, so that the font atlas is built again before the next frame.
class Glyphs {
public:
    /// Adds the characters of a UTF-8 text beyond ASCII; true when one was not there yet.
    bool add(std::string_view utf8);
    const std::set<std::uint32_t>& all() const { return chars_; }

private:
    std::set<std::uint32_t> chars_;
};

/// The code points of a UTF-8 text (an invalid byte is U+FFFD).
std::vector<std::uint32_t> codePoints(std::string_view utf8);

}  // namespace shadelab::view
