#include <shadelab/microfacet.h>

#include <cmath>

namespace shadelab {

namespace {

// N·V this small is treated as this (only as a divisor): the BRDF's 1/(N·V) is cancelled by
// G's factor N·V, so S stays finite as the view grazes the surface.
constexpr float kMinCos = 1e-6f;

}  // namespace

float D_Beckmann(float NoH, float alpha) {
    if (NoH <= 0.0f) return 0.0f;
    const float c2 = NoH * NoH;
    const float a2 = alpha * alpha;
    const float e = glm::max(1.0f - c2, 0.0f) / (c2 * a2);  // tan²θh/α², tan² = sin²/cos²
    // Past e = 80, exp(−e) < 2·10⁻³⁵ outruns 1/cos⁴ for every α ≥ kMinAlpha: D is 0 to float
    // precision, and this avoids 0·∞ when cos θh underflows.
    if (!(e < 80.0f)) return 0.0f;
    return std::exp(-e) / (kPi * a2 * c2 * c2);
}

float D_GGX(float NoH, float alpha) {
    if (NoH <= 0.0f) return 0.0f;
    const float a2 = alpha * alpha;
    const float d = NoH * NoH * (a2 - 1.0f) + 1.0f;  // ≥ α² > 0 for NoH in (0, 1]
    return a2 / (kPi * d * d);
}

float G_CookTorrance(float NoL, float NoV, float NoH, float VoH) {
    if (NoL <= 0.0f || NoV <= 0.0f || VoH <= 0.0f) return 0.0f;
    const float k = 2.0f * NoH / VoH;
    return glm::min(1.0f, glm::min(k * NoV, k * NoL));
}

float lambdaSmith(float NoX, float alpha, Distribution d) {
    if (NoX <= 0.0f) return 0.0f;  // unused where N·X ≤ 0 (the BRDF is 0 there)
    const float c2 = glm::min(NoX * NoX, 1.0f);
    const float tan2 = (1.0f - c2) / c2;
    if (d == Distribution::GGX)  // Λ = (−1 + √(1 + α² tan²θ)) / 2
        return 0.5f * (std::sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
    // Beckmann: a = 1/(α tanθ); Λ ≈ (1 − 1.259a + 0.396a²)/(3.535a + 2.181a²) for a < 1.6, else 0.
    if (tan2 == 0.0f) return 0.0f;
    const float a = 1.0f / (alpha * std::sqrt(tan2));
    if (a >= 1.6f) return 0.0f;
    return (1.0f - 1.259f * a + 0.396f * a * a) / (3.535f * a + 2.181f * a * a);
}

float G_SmithCorrelated(float NoL, float NoV, float alpha, Distribution d) {
    if (NoL <= 0.0f || NoV <= 0.0f) return 0.0f;
    return 1.0f / (1.0f + lambdaSmith(NoV, alpha, d) + lambdaSmith(NoL, alpha, d));
}

Rgb F_Schlick(Rgb f0, float VoH) {
    const float m = glm::clamp(1.0f - VoH, 0.0f, 1.0f);
    const float m5 = (m * m) * (m * m) * m;
    return f0 + (Rgb(1.0f) - f0) * m5;
}

float microfacetD(float NoH, float alpha, Distribution d) {
    return d == Distribution::GGX ? D_GGX(NoH, alpha) : D_Beckmann(NoH, alpha);
}

float microfacetG(float NoL, float NoV, float NoH, float VoH, float alpha, const Microfacet& mf) {
    return mf.geometry == Geometry::Smith ? G_SmithCorrelated(NoL, NoV, alpha, mf.distribution)
                                          : G_CookTorrance(NoL, NoV, NoH, VoH);
}

Rgb brdfCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0, const Microfacet& mf) {
    if (NoL <= 0.0f || NoV <= 0.0f) return Rgb(0.0f);
    const float D = microfacetD(NoH, alpha, mf.distribution);
    const float G = microfacetG(NoL, NoV, NoH, VoH, alpha, mf);
    return D * G * F_Schlick(f0, VoH) / (4.0f * glm::max(NoL, kMinCos) * glm::max(NoV, kMinCos));
}

CookTorranceTerms specularCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0,
                                       const Microfacet& mf) {
    CookTorranceTerms t;
    if (NoL <= 0.0f || NoV <= 0.0f) return t;  // S = 0 where N·L ≤ 0 or N·V ≤ 0
    t.D = microfacetD(NoH, alpha, mf.distribution);
    t.G = microfacetG(NoL, NoV, NoH, VoH, alpha, mf);
    t.F = F_Schlick(f0, VoH);
    t.S = (kPi * t.D * t.G / (4.0f * glm::max(NoV, kMinCos))) * t.F;
    return t;
}

float orenNayarFactor(Vec3 N, Vec3 L, Vec3 V, float sigma) {
    if (sigma <= 0.0f) return 1.0f;  // A = 1, B = 0: Lambert exactly
    const float s2 = sigma * sigma;
    const float A = 1.0f - s2 / (2.0f * (s2 + 0.33f));
    const float B = 0.45f * s2 / (s2 + 0.09f);
    const float NoL = glm::clamp(glm::dot(N, L), -1.0f, 1.0f);
    const float NoV = glm::clamp(glm::dot(N, V), -1.0f, 1.0f);
    // cos(φi − φr): the angle between L and V projected onto the tangent plane (0 if either
    // is along N, where φ is undefined and the term vanishes with sin a or tan b).
    const Vec3 Lp = L - NoL * N, Vp = V - NoV * N;
    const float lp = glm::length(Lp), vp = glm::length(Vp);
    const float cosPhi = (lp > 0.0f && vp > 0.0f) ? glm::max(glm::dot(Lp, Vp) / (lp * vp), 0.0f) : 0.0f;
    // a = max(θi, θr) has the smaller cosine, b = min(θi, θr) the larger one.
    const float cosA = glm::min(NoL, NoV), cosB = glm::max(NoL, NoV);
    const float sinA = std::sqrt(glm::max(1.0f - cosA * cosA, 0.0f));
    const float sinB = std::sqrt(glm::max(1.0f - cosB * cosB, 0.0f));
    const float tanB = sinB / glm::max(cosB, kMinCos);  // b < 90° wherever the diffuse term is lit
    return A + B * cosPhi * sinA * tanB;
}

}  // namespace shadelab
