#include "text.h"

#include <shadelab/material.h>
#include <shadelab/shapes.h>

namespace shadelab::view {

std::string wordAndName(const char* word, std::string_view name) {
    if (!korean() || !word || name == word) return std::string(name);
    std::string out(word);
    if (!out.empty() && out.back() == ')') {  // a word with its gloss, "쿡/토렌스 (메탈 셰이딩)": the name joins the gloss
        out.pop_back();
        out += ", ";
    } else {
        out += " (";
    }
    out += name;
    out += ')';
    return out;
}

std::string materialLabel(std::string_view name) { return wordAndName(materialDisplayName(name), name); }

std::string shapeLabel(std::string_view shape) { return wordAndName(shapeDisplayName(shape).c_str(), shape); }

std::vector<std::uint32_t> codePoints(std::string_view s) {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        std::uint32_t cp = n == 1 ? c : n == 2 ? (c & 0x1Fu) : n == 3 ? (c & 0x0Fu) : (c & 0x07u);
        bool ok = n > 0 && i + static_cast<std::size_t>(n) <= s.size();
        for (int k = 1; ok && k < n; ++k) {
            const auto d = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
            ok = (d >> 6) == 0x2;
            cp = (cp << 6) | (d & 0x3Fu);
        }
        out.push_back(ok ? cp : 0xFFFDu);
        i += ok ? static_cast<std::size_t>(n) : 1;
    }
    return out;
}

const ModelWord* modelWord(std::string_view word) {
    // The local model by its reference renderer, the global one by the path tracer.
    static const ModelWord kModels[] = {{"local", "cpu", N_("local illumination model")}, {"global", "pathtrace", N_("global illumination model")}};
    for (const ModelWord& m : kModels)
        if (word == m.word) return &m;
    return nullptr;
}

bool Glyphs::add(std::string_view utf8) {
    bool added = false;
    for (const std::uint32_t cp : codePoints(utf8))
        if (cp >= 0x80 && chars_.insert(cp).second) added = true;
    return added;
}

}  // namespace shadelab::view
