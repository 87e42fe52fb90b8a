// A catalogue string's fields filled without fmt, for shadelab::core (which does not link fmt):
//
//     throw InputError(fillFields(tr("texture '{}': {} channels (expected 1 to 4)"), {name, std::to_string(n)}));
//
// The arguments are strings, formatted by the caller; the pattern's fields are fmt's plain ones,
// "{}" (the next argument) or "{0}" (by number: a translation may reorder them), and "{{" and "}}"
// are braces. A field the arguments do not have is left as it is written. xgettext finds the
// msgid in the tr() around the pattern (scripts/po.sh; docs/i18n.md).
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

#include <shadelab/i18n.h>

namespace shadelab {

using i18n::tr;
using i18n::trc;
using i18n::trn;


inline std::string fillFields(std::string_view pattern, std::initializer_list<std::string_view> args) {
    std::string out;
    out.reserve(pattern.size() + 16 * args.size());
    std::size_t next = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        const char c = pattern[i];
        if ((c == '{' || c == '}') && i + 1 < pattern.size() && pattern[i + 1] == c) {
            out += c;
            ++i;
            continue;
        }
        if (c == '{') {
            const std::size_t close = pattern.find('}', i);
            if (close != std::string_view::npos) {
                const std::string_view body = pattern.substr(i + 1, close - i - 1);
                std::size_t index = next;
                bool ok = true;
                if (body.empty()) {
                    ++next;
                } else {
                    index = 0;
                    for (const char d : body) {
                        if (d < '0' || d > '9') ok = false;
                        else index = index * 10 + static_cast<std::size_t>(d - '0');
                    }
                }
                if (ok && index < args.size()) {
                    out += *(args.begin() + index);
                    i = close;
                    continue;
                }
            }
        }
        out += c;
    }
    return out;
}

}  // namespace shadelab
