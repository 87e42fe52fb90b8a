// Where each value of a JSON text starts: dotted key path → byte offset, and the line and
// column (1-based, columns in characters) of an offset, computed when an error needs one.
// nlohmann::json keeps no positions for values it has parsed, so this walks the (already
// validated) text once more: iteratively, in time linear in the text, to a bounded depth.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace shadelab::detail {

struct TextPosition {
    int line = 0, column = 0;
};

/// The most levels of objects and arrays a scene file may nest (a scene needs five).
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Thrown by locateJson for a text nested deeper than kMaxJsonDepth, at `offset`.
struct JsonTooDeep : std::runtime_error {
    std::size_t offset;
    explicit JsonTooDeep(std::size_t at) : std::runtime_error("nested too deep"), offset(at) {}
};

struct JsonLocations {
    std::unordered_map<std::string, std::size_t> value;  ///< where the value at a path starts
    std::unordered_map<std::string, std::size_t> key;    ///< where the key naming it starts
    std::vector<std::size_t> lineStart;                  ///< the offset of each line's first byte
    /// Line and column of a byte offset of the text these locations are of.
    TextPosition at(const std::string& text, std::size_t offset) const;
};

/// Precondition: `text` is valid JSON (parse it with nlohmann first). Throws JsonTooDeep.
JsonLocations locateJson(const std::string& text);

/// Line and column of a byte offset.
TextPosition positionOf(const std::string& text, std::size_t offset);

/// "FILE:LINE:COLUMN: invalid JSON: syntax error …" for a parse error nlohmann reported at
/// `byte` (1-based, as its parse_error::byte) with message `what`.
std::string invalidJsonMessage(const std::string& file, const std::string& text, std::size_t byte, const std::string& what);

}  // namespace shadelab::detail
