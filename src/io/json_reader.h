// What the scene reader and the gallery's manifest reader share: a JSON text parsed with
// located syntax errors, and errors that point at a value (or at its key) as FILE:LINE:COLUMN
// with its key path, or at the --set that gave it (json_locate.h finds the places).
#pragma once

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "io/json_locate.h"
#include <shadelab/i18n_format.h>

namespace shadelab::detail {

/// `key` inside `path`: "objects.0" + "radius" is "objects.0.radius".
inline std::string joinPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// What a value is, for "expected …, got …": null, true, the string "x", an array of 3, an
/// object, or the number itself.
template <class J>
std::string describeJson(const J& j) {
    switch (j.type()) {
        case J::value_t::null: return "null";
        case J::value_t::boolean: return j.template get<bool>() ? "true" : "false";
        case J::value_t::string: return trf("the string \"{}\"", j.template get<std::string>());
        case J::value_t::array: return trf("an array of {}", j.size());
        case J::value_t::object: return tr("an object");
        default: return j.dump();
    }
}

/// Parses `text` (the file `file`); a syntax error is an InputError at its line and column.
nlohmann::json parseLocated(const std::string& file, const std::string& text);

/// Where errors in one JSON text point. The text must outlive it.
class LocatedJson {
public:
    /// `setPaths`: the key paths a --set gave, which errors name instead of a place in the file.
    /// Throws InputError for a text nested deeper than kMaxJsonDepth.
    LocatedJson(std::string file, const std::string& text, std::set<std::string> setPaths = {});

    /// Throws InputError "FILE:LINE:COLUMN: PATH: message", at the key itself when `atKey`
    /// (an unknown key), else at the value (or its nearest enclosing one the text has).
    [[noreturn]] void fail(const std::string& path, const std::string& message, bool atKey = false) const;
    /// "FILE:LINE:COLUMN" (or "FILE (--set PATH)") of the value at `path`.
    std::string where(const std::string& path, bool atKey = false) const;
    /// Whether the text (or a --set) gives the value at `path` itself.
    bool gives(const std::string& path) const;
    const std::string& file() const { return file_; }

private:
    std::string file_;
    const std::string& text_;
    std::set<std::string> setPaths_;
    JsonLocations locations_;
};

}  // namespace shadelab::detail
