// The microfacet terms as functions of floats: the scalar instances of the templates in
// shadelab/detail/local_model-inl.h, where each formula is written once for every lane type.
#include <shadelab/microfacet.h>

#include <shadelab/shade.h>  // shadelab/detail/local_model.h

namespace shadelab {

float D_Beckmann(float NoH, float alpha) { return lanes::dBeckmann(NoH, alpha); }

float D_GGX(float NoH, float alpha) { return lanes::dGgx(NoH, alpha); }

float G_CookTorrance(float NoL, float NoV, float NoH, float VoH) { return lanes::gCookTorrance(NoL, NoV, NoH, VoH); }

float lambdaSmith(float NoX, float alpha, Distribution d) { return lanes::lambdaSmithOf(NoX, alpha, d); }

float G_SmithCorrelated(float NoL, float NoV, float alpha, Distribution d) { return lanes::gSmith(NoL, NoV, alpha, d); }

Rgb F_Schlick(Rgb f0, float VoH) { return lanes::fSchlick<float, Rgb>(f0, VoH); }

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
    return D * G * F_Schlick(f0, VoH) / (4.0f * glm::max(NoL, lanes::kMinCos) * glm::max(NoV, lanes::kMinCos));
}

CookTorranceTerms specularCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0,
                                       const Microfacet& mf) {
    const lanes::CookTorranceOf<float, Rgb> ct = lanes::cookTorrance<float, Rgb>(NoL, NoV, NoH, VoH, alpha, f0, mf);
    CookTorranceTerms t;
    t.D = ct.D;
    t.G = ct.G;
    t.F = ct.F;
    t.S = ct.S;
    return t;
}

float orenNayarFactor(Vec3 N, Vec3 L, Vec3 V, float sigma) {
    if (sigma <= 0.0f) return 1.0f;  // A = 1, B = 0: Lambert exactly
    return lanes::orenNayar<float>(N, L, V, lanes::orenNayarA(sigma), lanes::orenNayarB(sigma));
}

}  // namespace shadelab
