// A whole word as a float or a double, as std::from_chars reads it (no leading space or '+', no hex):
// false when the word is not one number. Emscripten 3.1.6's libc++ (the browser build) has no
// floating-point from_chars: there strtod reads the words that consist of from_chars's
// characters alone.
#pragma once

#include <charconv>
#include <cstdlib>
#include <string>
#include <string_view>
#include <type_traits>

namespace shadelab::detail {

template <class T>
bool parseNumber(std::string_view word, T& v) {
#ifdef __EMSCRIPTEN__
    if (word.empty() || word.front() == '+' || word.size() > 512) return false;
    for (const char c : word)
        if (!((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E')) return false;
    const std::string s(word);
    char* end = nullptr;
    if constexpr (std::is_same_v<T, float>) v = std::strtof(s.c_str(), &end);
    else v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
#else
    const auto [p, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
    return ec == std::errc() && p == word.data() + word.size();
#endif
}

}  // namespace shadelab::detail
