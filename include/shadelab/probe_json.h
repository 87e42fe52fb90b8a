// shadelab/probe_json.h — `shadelab probe --json`: a ProbeResult as JSON, and its explanations in words. The schema is
// docs/probe.schema.json (described in docs/probe.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include <shadelab/probe.h>

namespace shadelab {

nlohmann::ordered_json probeToJson(const ProbeResult& r);

/// One line for people: "outside the cone: 34.2° from the spot axis, cutoff 20°"; "" for a lit
/// light without a cone.
std::string describe(const LightWhy& why);
/// "mostly the specular term of light 0 (71 % of I): (R·V)^n = 0.99"; "black: every term is 0".
std::string describe(const DominantTerm& d);
/// A supersampled pixel: the mean of its k² samples (`pixel`), their spread, and which sample the
/// terms explain.
std::string describe(const ProbeSupersample& s, const std::array<std::uint8_t, 3>& pixel);

}  // namespace shadelab
