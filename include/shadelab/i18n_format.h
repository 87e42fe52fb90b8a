// The catalogue's strings with fmt's arguments: trf("{}: cannot open the scene file", path).
// A translation names the same arguments as its msgid and may reorder them ("{1} … {0}"); the
// catalogue test holds every entry to that, and a translation that still does not format is
// replaced by its English rather than lost.
#pragma once

#include <cstring>
#include <string>
#include <system_error>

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

/// The C library's words for an errno value (strerror's, English where no locale is generated),
/// in the reader's language: the commoner ones are the catalogue's, the rest as strerror says them.
inline std::string systemError(int error) {
    static constexpr const char* kKnown[] = {
        NC_("system error", "No such file or directory"), NC_("system error", "Permission denied"),
        NC_("system error", "Is a directory"), NC_("system error", "Not a directory"),
        NC_("system error", "No space left on device"), NC_("system error", "Read-only file system"),
        NC_("system error", "File exists"), NC_("system error", "Too many levels of symbolic links"),
        NC_("system error", "File name too long"), NC_("system error", "Too many open files"),
        NC_("system error", "Input/output error"), NC_("system error", "Operation not permitted"),
        NC_("system error", "Disk quota exceeded"), NC_("system error", "No such device or address"),
        NC_("system error", "File too large"), NC_("system error", "Invalid argument"), NC_("system error", "Text file busy"),
    };
    const char* said = std::strerror(error);
    for (const char* k : kKnown)
        if (std::strcmp(k, said) == 0) return trc("system error", k);
    return said;
}

/// The same for a std::error_code (of the generic or system category; another's message as it is).
inline std::string systemError(const std::error_code& ec) {
    if (ec.category() == std::generic_category() || ec.category() == std::system_category()) return systemError(ec.value());
    return ec.message();
}

}  // namespace shadelab
