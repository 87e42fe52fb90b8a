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
/// "area light 0: 8 of its 16 samples reach the point (8 in the shadow of an object) → penumbra".
std::string describe(const AreaSamples& a);
/// "Gouraud: the vertices' (R·V)^n are 3e-12, 1e-09 and 4e-11: no highlight to interpolate; lit here
/// (Phong shading) it would be 0.93 — the highlight inside the face is missed".
std::string describe(const GouraudSpecular& g);
/// What kind of light it is and what that means for its L, D and f_att here, in a line.
std::string describeKind(const PunctualLight& light, const LightTerms& terms);
/// A supersampled pixel: the mean of its k² samples (`pixel`), their spread, and which sample the
/// terms explain.
std::string describe(const ProbeSupersample& s, const std::array<std::uint8_t, 3>& pixel);

}  // namespace shadelab
