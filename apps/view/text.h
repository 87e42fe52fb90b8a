// The viewer's words in English and Korean (the chapter's language). Every label and tooltip
// goes through tr(): the English text is the key, the table in text.cpp gives the Korean.
#pragma once

#include <string>
#include <vector>

namespace shadelab::view {

enum class Language { English, Korean };

void setLanguage(Language l);
Language language();

/// The text in the current language. A key without a Korean entry is shown in English and
/// remembered (untranslated()): the scripted tests fail on any.
const char* tr(const char* english);

/// Keys looked up in Korean that the table lacks, in the order first seen.
const std::vector<std::string>& untranslated();

/// Every Korean string of the table (for the font's glyph ranges).
std::vector<const char*> koreanTexts();

}  // namespace shadelab::view
