// shadelab/detail/local_model.h — eq. 10.7 for one light, and the microfacet terms D, G, F, written
// once over a lane type. Included by shade.h, after ReflectionModel (its templates name the models).
//
// The templates are in local_model-inl.h. shade.h instantiates them for `float` (the reference:
// lightTerms, shadePoint, the probe, --simd off); src/render/kernels_simd.cpp includes the same
// file again inside each Highway target's namespace and instantiates them for its packs of SIMD
// lanes (the default CPU path). Both therefore round every operation in the same order; they
// differ only where the lane type's Exp and Pow do (the SIMD ones are series with a stated
// error, docs/rasterizer.md), which keeps the two within 1/255 per pixel
// (tests/render/fastpath_test.cpp).
//
// What a lane type T must bring, found here by ordinary lookup for float and by argument-dependent
// lookup for a SIMD pack: + − × ÷ and unary −; < > <= >= == giving its mask type; Max, Min,
// Sqrt, Exp, Pow(x, n) with powSafe's conventions (x⁰ = 1, and 0 for x ≤ 0); Select(m, a, b),
// SelectZero(m, a) (a where m, else 0), ZeroIf(m, a) (0 where m, else a), And, Or of masks;
// and laneOf(const T*, x), the constant x in every lane. Its 3-vectors V: + −, unary −, × by T,
// Dot (((ax·bx + ay·by) + az·bz), as glm::dot), Select and SelectZero, laneOf(const V*, Vec3),
// and aggregate construction from three T.
#pragma once

#include <cmath>
#include <limits>

#include <shadelab/light.h>
#include <shadelab/material.h>
#include <shadelab/microfacet.h>

namespace shadelab::lanes {

/// One light's constants as eq. 10.7 uses them at an object: its geometry, and its colours
/// multiplied by the object's material once (each product rounded as the reference's
/// k·(Ka·Ia), (k·max(N·L, 0))·(Kd·Id), (k·s)·(Ks·Is) has it).
struct LightConstants {
    PunctualLight::Type type = PunctualLight::Type::Point;
    bool hasCone = false;
    bool shadows = false;  ///< render.shadows and the light casts them: each point asks occlusion
    Vec3 position{0.0f}, direction{0.0f, 0.0f, -1.0f};
    float att[3] = {1.0f, 0.0f, 0.0f};  ///< a, b, c
    float cosCutoff = -1.0f, exponent = 0.0f;
    Rgb kaia{0.0f}, kdid{0.0f}, ksis{0.0f};  ///< Ka·Ia, Kd·Id, Ks·Is
    Rgb is{0.0f}, id{0.0f};                  ///< Is (Cook–Torrance: F carries Ks), Id (a texel scales Kd)
};

/// A light's constants at a material.
inline LightConstants lightConstants(const PunctualLight& l, const Material& m, bool shadows = false) {
    LightConstants c;
    c.type = l.type;
    c.hasCone = l.hasCone;
    c.shadows = shadows;
    c.position = l.position;
    c.direction = l.direction;
    c.att[0] = l.attenuation.a;
    c.att[1] = l.attenuation.b;
    c.att[2] = l.attenuation.c;
    c.cosCutoff = l.cosCutoff;
    c.exponent = l.exponent;
    c.kaia = m.ka * l.color.ia;
    c.kdid = m.kd * l.color.id;
    c.ksis = m.ks * l.color.is;
    c.is = l.color.is;
    c.id = l.color.id;
    return c;
}

/// The material's constants the reflection models read (besides the products above).
struct ModelConstants {
    float shininess = 0.0f;            ///< n of the Phong and Blinn lobes
    float roughness = 0.0f;            ///< Oren–Nayar's σ (0: Lambert exactly)
    float onA = 1.0f, onB = 0.0f;      ///< Oren–Nayar's A and B for σ
    float alpha = kMinAlpha;           ///< microfacet α = max(roughness², kMinAlpha)
    Rgb f0{0.0f};                      ///< Schlick's F0 = Ks
    Microfacet microfacet;
};

/// Oren–Nayar's A = 1 − σ²/(2(σ² + 0.33)) and B = 0.45σ²/(σ² + 0.09).
inline float orenNayarA(float sigma) {
    const float s2 = sigma * sigma;
    return 1.0f - s2 / (2.0f * (s2 + 0.33f));
}
inline float orenNayarB(float sigma) {
    const float s2 = sigma * sigma;
    return 0.45f * s2 / (s2 + 0.09f);
}

inline ModelConstants modelConstants(const Material& m, const Microfacet& mf) {
    ModelConstants c;
    c.shininess = m.shininess;
    c.roughness = m.roughness;
    c.onA = orenNayarA(m.roughness);
    c.onB = orenNayarB(m.roughness);
    c.alpha = alphaFromRoughness(m.roughness);
    c.f0 = m.ks;
    c.microfacet = mf;
    return c;
}

// N·V this small is treated as this (only as a divisor): the BRDF's 1/(N·V) is cancelled by
// G's factor N·V, so S stays finite as the view grazes the surface.
inline constexpr float kMinCos = 1e-6f;

// The scalar lane: float, with bool for its masks.
inline float laneOf(const float*, float x) { return x; }
inline Vec3 laneOf(const Vec3*, const Vec3& v) { return v; }
inline float Max(float a, float b) { return glm::max(a, b); }
inline float Min(float a, float b) { return glm::min(a, b); }
inline float Sqrt(float x) { return std::sqrt(x); }
inline float Exp(float x) { return std::exp(x); }
inline float Pow(float x, float n) { return powSafe(x, n); }
inline float Select(bool m, float a, float b) { return m ? a : b; }
inline float SelectZero(bool m, float a) { return m ? a : 0.0f; }
inline float ZeroIf(bool m, float a) { return m ? 0.0f : a; }
inline bool And(bool a, bool b) { return a && b; }
inline bool Or(bool a, bool b) { return a || b; }
inline float Dot(const Vec3& a, const Vec3& b) { return glm::dot(a, b); }
inline Vec3 Select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
inline Vec3 SelectZero(bool m, const Vec3& a) { return m ? a : Vec3(0.0f); }

#if defined(__GNUC__)
#define SHADELAB_LANES_INLINE inline __attribute__((always_inline))
#else
#define SHADELAB_LANES_INLINE inline
#endif

#include <shadelab/detail/local_model-inl.h>

}  // namespace shadelab::lanes
