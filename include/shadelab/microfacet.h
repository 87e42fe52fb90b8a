// shadelab/microfacet.h — the chapter's microfacet models (§10.3 "microfacet model"):
// Cook–Torrance "metal shading" and the Oren–Nayar directional diffuser.
//
// Arguments are the cosines of unit vectors: NoL = N·L, NoV = N·V, NoH = N·H, VoH = V·H.
// α = roughness² (the glTF / Filament convention); roughness is in [0, 1]. Every function is
// finite for every input in range (no NaN or infinity), including N·V → 0, roughness → 0 and
// grazing light. Sources: Cook & Torrance, "A Reflectance Model for Computer Graphics" (ACM TOG
// 1(1), 1982); Walter et al., "Microfacet Models for Refraction through Rough Surfaces" (EGSR
// 2007); Heitz, "Understanding the Masking-Shadowing Function" (JCGT 3(2), 2014); Schlick,
// "An Inexpensive BRDF Model" (1994); Oren & Nayar, "Generalization of Lambert's Reflectance
// Model" (SIGGRAPH 1994). The formulas are in docs/microfacet.md and docs/shading.md.
#pragma once

#include <shadelab/math.h>

namespace shadelab {

enum class Distribution { Beckmann, GGX };
enum class Geometry { CookTorrance, Smith };

/// `render.microfacet`: which D and which G. The default is the 1982 model.
struct Microfacet {
    Distribution distribution = Distribution::Beckmann;
    Geometry geometry = Geometry::CookTorrance;
    bool operator==(const Microfacet&) const = default;
};

/// The smallest α used: roughness 0 would make D a Dirac delta (a division by zero).
inline constexpr float kMinAlpha = 1e-3f;

/// α = roughness², clamped below at kMinAlpha.
inline float alphaFromRoughness(float roughness) { return glm::max(roughness * roughness, kMinAlpha); }

/// Normalized Beckmann distribution: exp(−tan²θh/α²) / (π·α²·cos⁴θh); 0 for N·H ≤ 0.
/// ∫ D(h)(N·h) dω = 1 over the hemisphere. (The 1982 paper's D has no 1/π; its BRDF has
/// 1/π instead, which the normalized form carries here.)
float D_Beckmann(float NoH, float alpha);

/// GGX / Trowbridge–Reitz: α² / (π·((N·H)²(α² − 1) + 1)²); 0 for N·H ≤ 0.
float D_GGX(float NoH, float alpha);

/// Cook–Torrance geometric attenuation (V-cavities):
/// min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)).
float G_CookTorrance(float NoL, float NoV, float NoH, float VoH);

/// Smith's Λ for one direction of cosine `NoX`, for the given distribution: exact for GGX,
/// Walter et al.'s rational approximation for Beckmann.
float lambdaSmith(float NoX, float alpha, Distribution d);

/// Height-correlated Smith masking-shadowing: 1 / (1 + Λ(v) + Λ(l)).
float G_SmithCorrelated(float NoL, float NoV, float alpha, Distribution d);

/// Schlick's Fresnel approximation with f90 = 1: F0 + (1 − F0)(1 − V·H)⁵, per channel.
Rgb F_Schlick(Rgb f0, float VoH);

/// D and G of the chosen microfacet model.
float microfacetD(float NoH, float alpha, Distribution d);
float microfacetG(float NoL, float NoV, float NoH, float VoH, float alpha, const Microfacet& mf);

/// The Cook–Torrance BRDF D·G·F / (4·(N·L)(N·V)); 0 where N·L ≤ 0 or N·V ≤ 0.
Rgb brdfCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0, const Microfacet& mf);

/// The terms the Cook–Torrance specular S is made of, for the probe and the renderer.
struct CookTorranceTerms {
    float D = 0.0f, G = 0.0f;
    Rgb F{0.0f};
    Rgb S{0.0f};  ///< π·D·G·F / (4·(N·V)) — multiplied by Is and f_att·f_spot to give S
};

/// S / Is = π·D·G·F / (4·(N·V)): the BRDF times N·L, scaled by π as the classic diffuse term
/// Kd·Id·(N·L) is π·(Kd/π)·Id·(N·L). 0 where N·L ≤ 0 or N·V ≤ 0.
CookTorranceTerms specularCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0,
                                       const Microfacet& mf);

/// The Oren–Nayar factor that multiplies Lambert's Kd·Id·(N·L):
/// A + B·max(0, cos(φi − φr))·sin a·tan b, A = 1 − σ²/(2(σ² + 0.33)), B = 0.45σ²/(σ² + 0.09),
/// a = max(θi, θr), b = min(θi, θr); σ in radians. σ = 0 gives exactly 1 (Lambert).
float orenNayarFactor(Vec3 N, Vec3 L, Vec3 V, float sigma);

}  // namespace shadelab
