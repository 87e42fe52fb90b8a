// shadelab/bsdf.h — the reflection models as energy-conserving BRDFs: what the path tracer
// (pathtrace.h) scatters light with. docs/pathtrace.md has the formulas and how they relate to
// the local model's terms.
//
// One BRDF per surface point, the sum of a diffuse and a specular lobe, built from the material
// and the reflection model the local model would use there:
//   lambert        Kd/π
//   phong          Kd/π + Ks·(n+2)/(2π)·max(R·ωo, 0)^n            (R: ωi mirrored about N)
//   blinn-phong    Kd/π + Ks·c(n)·max(N·H, 0)^n,  c(n) = (n+2)(n+4) / (8π(n + 2^(−n/2)))
//   oren-nayar     Kd/π·(A + B·max(0, cos(φi−φo))·sin a·tan b) + the blinn-phong lobe
//   cook-torrance  Kd/π + D·G·F/(4(N·ωi)(N·ωo))                     (the local model's D, G, F)
// Directions are unit vectors in world space, both pointing away from the surface: ωo towards
// the viewer (the path's previous vertex), ωi towards the light. N is the shading normal, on
// ωo's side. Values are per unit solid angle, without the cosine N·ωi.
#pragma once

#include <optional>

#include <shadelab/material.h>
#include <shadelab/math.h>
#include <shadelab/shade.h>

namespace shadelab {

struct BsdfSample {
    Vec3 wi{0.0f};
    Rgb f{0.0f};       ///< the BRDF at (ωo, ωi)
    float pdf = 0.0f;  ///< of choosing ωi, per unit solid angle (both lobes' strategies mixed)
    /// f·(N·ωi)/pdf, what a path's throughput is multiplied by: Kd itself for Lambert, whose
    /// cosine-weighted sampling cancels the rest exactly.
    Rgb weight{0.0f};
};

class Bsdf {
public:
    Bsdf() = default;
    Bsdf(const Material& m, const Reflection& r);

    /// f(ωo, ωi); 0 unless both directions are above the surface (N·ω > 0).
    Rgb eval(Vec3 N, Vec3 wo, Vec3 wi) const;
    /// The density with which sample() picks ωi.
    float pdf(Vec3 N, Vec3 wo, Vec3 wi) const;
    /// Picks ωi: the lobe by `uLobe` in proportion to its weight, then a direction distributed
    /// as the lobe is — cosine-weighted for diffuse, the Phong lobe about the mirror direction,
    /// Blinn's and Beckmann's D·(N·H) for the half vector, GGX's visible normals. None where the
    /// direction falls below the surface or the BRDF is black.
    std::optional<BsdfSample> sample(Vec3 N, Vec3 wo, float u1, float u2, float uLobe) const;

    /// Whether it reflects nothing (Kd and Ks both black).
    bool black() const { return diffuseWeight_ + specularWeight_ <= 0.0f; }
    /// The chance that sample() picks the specular lobe.
    float specularChance() const { return specularChance_; }

private:
    Rgb diffuse(Vec3 N, Vec3 wo, Vec3 wi) const;
    Rgb specular(Vec3 N, Vec3 wo, Vec3 wi) const;
    float specularPdf(Vec3 N, Vec3 wo, Vec3 wi) const;

    ReflectionModel model_ = ReflectionModel::Lambert;
    Microfacet microfacet_;
    Rgb kd_{0.0f}, ks_{0.0f};
    float n_ = 0.0f, alpha_ = 1.0f, sigma_ = 0.0f, blinnNorm_ = 1.0f;
    float diffuseWeight_ = 0.0f, specularWeight_ = 0.0f;
    float specularChance_ = 0.0f;  // specularWeight_ / (diffuseWeight_ + specularWeight_)
};

/// A unit vector (to a few units in the last place: it is not renormalized) distributed as cos θ
/// about N (pdf cos θ / π), from two uniforms in [0, 1).
Vec3 sampleCosineHemisphere(Vec3 N, float u1, float u2);

/// sin and cos of the angle 2π·u (u in turns), to float's precision (a quarter-turn reduction and
/// short Taylor series: no libm call).
void sinCosTurn(float u, float& s, float& c);

/// An orthonormal basis (t, b, N) around the unit vector N (Duff et al. 2017's branchless form;
/// the gl shadow maps' axes too, mirrored by lighting.glsl's shadowBasis).
void orthonormalBasis(Vec3 N, Vec3& t, Vec3& b);

}  // namespace shadelab
