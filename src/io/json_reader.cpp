#include "io/json_reader.h"

#include <fmt/format.h>

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>

namespace shadelab::detail {

namespace {

std::string parent(const std::string& p) {
    const auto dot = p.rfind('.');
    return dot == std::string::npos ? std::string() : p.substr(0, dot);
}

}  // namespace

nlohmann::json parseLocated(const std::string& file, const std::string& text) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(invalidJsonMessage(file, text, e.byte, e.what()));
    } catch (const nlohmann::json::out_of_range& e) {
        // A number too large for a double (1e400): nlohmann names the literal, not its place.
        std::string what = e.what();
        const auto q0 = what.find('\''), q1 = what.rfind('\'');
        const std::string literal = q0 != std::string::npos && q1 > q0 ? what.substr(q0 + 1, q1 - q0 - 1) : "";
        const auto at = literal.empty() ? std::string::npos : text.find(literal);
        const auto pos = positionOf(text, at == std::string::npos ? 0 : at);
        // Which key it is: the text is valid JSON but for the number's range, which the locator
        // does not read.
        std::string key;
        try {
            if (at != std::string::npos)
                for (const auto& [path, where] : locateJson(text).value)
                    if (where == at) key = path + ": ";
        } catch (const std::exception&) {
        }
        throw InputError(trf("{}:{}:{}: {}expected a finite number, got {} (too large for a double)", file, pos.line, pos.column, key,
                             literal.empty() ? std::string(tr("a number")) : literal));
    } catch (const nlohmann::json::exception& e) {
        throw InputError(trf("{}: invalid JSON: {}", file, e.what()));
    }
}

LocatedJson::LocatedJson(std::string file, const std::string& text, std::set<std::string> setPaths)
    : file_(std::move(file)), text_(text), setPaths_(std::move(setPaths)) {
    try {
        locations_ = locateJson(text);
    } catch (const JsonTooDeep& e) {
        const TextPosition p = positionOf(text, e.offset);
        throw InputError(trf("{}:{}:{}: objects and arrays nested deeper than {} levels", file_, p.line, p.column, kMaxJsonDepth));
    }
}

void LocatedJson::fail(const std::string& path, const std::string& message, bool atKey) const {
    throw InputError(fmt::format("{}: {}{}", where(path, atKey), path.empty() ? "" : path + ": ", message));
}

std::string LocatedJson::where(const std::string& path, bool atKey) const {
    for (std::string p = path;; p = parent(p)) {
        if (setPaths_.count(p)) return fmt::format("{} (--set {})", file_, p);
        if (p.empty()) break;
    }
    // The key itself for unknown keys, else the value; a value the text does not give (a
    // default that failed a cross-check) points at its nearest enclosing value.
    auto at = [&](std::size_t offset) {
        const TextPosition t = locations_.at(text_, offset);
        return fmt::format("{}:{}:{}", file_, t.line, t.column);
    };
    if (atKey)
        if (auto it = locations_.key.find(path); it != locations_.key.end()) return at(it->second);
    for (std::string p = path;; p = parent(p)) {
        if (auto it = locations_.value.find(p); it != locations_.value.end()) return at(it->second);
        if (p.empty()) break;
    }
    return file_;
}

bool LocatedJson::gives(const std::string& path) const { return setPaths_.count(path) || locations_.value.count(path); }

}  // namespace shadelab::detail
