// The gallery's pages (page.cpp, tour_page.cpp): text made safe inside HTML and its attributes.
#pragma once

#include <string>

namespace shadelab::gallery {

inline std::string htmlEscape(const std::string& s) {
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

}  // namespace shadelab::gallery
