// Where each value of a JSON text starts: dotted key path → line and column (1-based,
// columns in characters). nlohmann::json keeps no positions for values it has parsed, so this
// walks the (already validated) text once more and records them.
#pragma once

#include <string>
#include <unordered_map>

namespace shadelab::detail {

struct TextPosition {
    int line = 0, column = 0;
};

struct JsonLocations {
    std::unordered_map<std::string, TextPosition> value;  ///< where the value at a path starts
    std::unordered_map<std::string, TextPosition> key;    ///< where the key naming it starts
};

/// Precondition: `text` is valid JSON (parse it with nlohmann first).
JsonLocations locateJson(const std::string& text);

/// Line and column of a byte offset.
TextPosition positionOf(const std::string& text, std::size_t offset);

}  // namespace shadelab::detail
