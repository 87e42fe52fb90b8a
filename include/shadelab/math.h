// shadelab/math.h — vector vocabulary shared by every part of shadelab.
//
// Conventions (the same as OpenGL's): right-handed world, y up; the camera looks down -z in
// eye space. Colours are linear RGB floats, one value per channel, unbounded until the final
// clamp. GLM supplies the vectors and the GLSL names (dot, normalize, reflect, mix); this
// header adds only what GLM lacks.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace shadelab {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using Rgb = glm::vec3;  ///< linear RGB, one float per channel

inline constexpr float kPi = 3.14159265358979323846f;

/// Clamp to [0, 1], as GLSL's saturate / GL's colour clamp.
inline float saturate(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }
inline Rgb saturate(Rgb c) { return {saturate(c.r), saturate(c.g), saturate(c.b)}; }

/// x⊙y of the GL spec: max(dot(x, y), 0).
inline float dotClamped(Vec3 a, Vec3 b) { return glm::max(glm::dot(a, b), 0.0f); }

/// Whether M mirrors (the determinant of its upper 3×3 is negative): it turns every triangle's
/// winding round, and each renderer keeps the object's outside its front (docs/conventions.md).
inline bool mirrors(const Mat4& m) { return glm::determinant(Mat3(m)) < 0.0f; }

/// x^n for x ≥ 0 with the convention x^0 = 1 (also for x = 0), which GLSL's pow leaves
/// undefined. Every exponent in the chapter's model (shininess, spot exponent) goes
/// through this, so 0^0 means the same on every backend.
inline float powSafe(float x, float n) {
    if (n == 0.0f) return 1.0f;
    if (x <= 0.0f) return 0.0f;
    return std::pow(x, n);
}

}  // namespace shadelab
