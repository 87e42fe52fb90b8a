// The catalogue's strings with fmt's arguments: trf("{}: cannot open the scene file", path).
// A translation names the same arguments as its msgid and may reorder them ("{1} … {0}"); the
// catalogue test holds every entry to that, and a translation that still does not format is
// replaced by its English rather than lost.
#pragma once

#include <string>

#include <fmt/format.h>

#include <shadelab/i18n.h>

namespace shadelab {

using i18n::tr;
using i18n::trc;
using i18n::trn;

namespace detail {
template <class... Args>
std::string formatTranslated(const char* translated, const char* english, const Args&... args) {
    try {
        return fmt::format(fmt::runtime(translated), args...);
    } catch (const fmt::format_error&) {
        return fmt::format(fmt::runtime(english), args...);
    }
}
}  // namespace detail

/// tr(msgid), formatted with args.
template <class... Args>
std::string trf(const char* msgid, const Args&... args) {
    return detail::formatTranslated(tr(msgid), msgid, args...);
}

/// trc(context, msgid), formatted with args.
template <class... Args>
std::string trcf(const char* context, const char* msgid, const Args&... args) {
    return detail::formatTranslated(trc(context, msgid), msgid, args...);
}

/// trn(singular, plural, n), formatted with args (n is not passed for you: name it among them).
template <class... Args>
std::string trnf(const char* singular, const char* plural, unsigned long n, const Args&... args) {
    return detail::formatTranslated(trn(singular, plural, n), n == 1 ? singular : plural, args...);
}

}  // namespace shadelab
