// A word as a POSIX shell reads it back unchanged: as it is when it holds nothing the shell
// treats specially, otherwise in single quotes (a quote inside as '\''). For the commands the
// tools print for the user to copy.
#pragma once

#include <string>

namespace shadelab::detail {

inline std::string shellQuote(const std::string& s) {
    if (!s.empty() && s.find_first_of(" \t\n\"'\\[]{}*?$;&|<>()`!#~") == std::string::npos) return s;
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

}  // namespace shadelab::detail
