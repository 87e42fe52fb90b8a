// Whether a text has Korean in it, for the tests that hold a language's output to that language.
#pragma once

#include <string>

namespace shadelab::test {

/// Whether UTF-8 text has a Hangul character: a syllable (U+AC00–U+D7A3), a jamo (U+1100–U+11FF)
/// or a compatibility jamo (U+3130–U+318F).
inline bool hasHangul(const std::string& s) {
    for (std::size_t i = 0; i + 2 < s.size(); ++i) {
        const auto c0 = static_cast<unsigned char>(s[i]), c1 = static_cast<unsigned char>(s[i + 1]),
                   c2 = static_cast<unsigned char>(s[i + 2]);
        if ((c0 & 0xF0) != 0xE0 || (c1 & 0xC0) != 0x80 || (c2 & 0xC0) != 0x80) continue;
        const unsigned cp = ((c0 & 0x0Fu) << 12) | ((c1 & 0x3Fu) << 6) | (c2 & 0x3Fu);
        if ((cp >= 0xAC00 && cp <= 0xD7A3) || (cp >= 0x1100 && cp <= 0x11FF) || (cp >= 0x3130 && cp <= 0x318F)) return true;
    }
    return false;
}

}  // namespace shadelab::test
