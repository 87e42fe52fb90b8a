// reflection.glsl — the reflection models and the illumination equation (chapter eq. 10.7):
//   I = Ke + Ka·A + Σ_i f_att,i · f_spot,i · (Ka·Ia,i + Kd·Id,i·max(N·L,0) + S_i)
// Mirror of include/shadelab/shade.h and src/core/microfacet.cpp; keep in sync.

const int kModelLambert = 0;
const int kModelPhong = 1;
const int kModelBlinnPhong = 2;
const int kModelCookTorrance = 3;
const int kModelOrenNayar = 4;
const int kDistributionBeckmann = 0;
const int kDistributionGGX = 1;
const int kGeometryCookTorrance = 0;
const int kGeometrySmith = 1;
const float kMinAlpha = 1e-3;
const float kMinCos = 1e-6;

struct Material {
    vec3 ka, kd, ks, ke;
    float shininess;
    float roughness;
};

// Mirror of shadelab::diffuseLambert (eq. 10.3, 10.4).
float diffuseLambert(float NoL) { return max(NoL, 0.0); }

// Mirror of shadelab::specularPhong (eq. 10.5). The power is taken for every pixel and then
// selected: a conditional around a function call is compiled as a branch, which costs a
// SIMD rasterizer more than the power does.
float specularPhong(float NoL, float RoV, float n) {
    float s = powShininess(max(RoV, 0.0), n);
    return NoL > 0.0 ? s : 0.0;
}

// Mirror of shadelab::specularBlinnPhong (GL 2.1 eq. 2.2).
float specularBlinnPhong(float NoL, float NoH, float n) {
    float s = powShininess(max(NoH, 0.0), n);
    return NoL > 0.0 ? s : 0.0;
}

// Mirror of shadelab::alphaFromRoughness.
float alphaFromRoughness(float roughness) { return max(roughness * roughness, kMinAlpha); }

// Mirror of shadelab::D_Beckmann.
float D_Beckmann(float NoH, float alpha) {
    if (NoH <= 0.0) return 0.0;
    float c2 = NoH * NoH;
    float a2 = alpha * alpha;
    float e = max(1.0 - c2, 0.0) / (c2 * a2);
    if (!(e < 80.0)) return 0.0;
    return exp(-e) / (kPi * a2 * c2 * c2);
}

// Mirror of shadelab::D_GGX.
float D_GGX(float NoH, float alpha) {
    if (NoH <= 0.0) return 0.0;
    float a2 = alpha * alpha;
    float d = NoH * NoH * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

// Mirror of shadelab::G_CookTorrance.
float G_CookTorrance(float NoL, float NoV, float NoH, float VoH) {
    if (NoL <= 0.0 || NoV <= 0.0 || VoH <= 0.0) return 0.0;
    float k = 2.0 * NoH / VoH;
    return min(1.0, min(k * NoV, k * NoL));
}

// Mirror of shadelab::lambdaSmith.
float lambdaSmith(float NoX, float alpha, int distribution) {
    if (NoX <= 0.0) return 0.0;
    float c2 = min(NoX * NoX, 1.0);
    float tan2 = (1.0 - c2) / c2;
    if (distribution == kDistributionGGX) return 0.5 * (sqrt(1.0 + alpha * alpha * tan2) - 1.0);
    if (tan2 == 0.0) return 0.0;
    float a = 1.0 / (alpha * sqrt(tan2));
    if (a >= 1.6) return 0.0;
    return (1.0 - 1.259 * a + 0.396 * a * a) / (3.535 * a + 2.181 * a * a);
}

// Mirror of shadelab::G_SmithCorrelated.
float G_SmithCorrelated(float NoL, float NoV, float alpha, int distribution) {
    if (NoL <= 0.0 || NoV <= 0.0) return 0.0;
    return 1.0 / (1.0 + lambdaSmith(NoV, alpha, distribution) + lambdaSmith(NoL, alpha, distribution));
}

// Mirror of shadelab::F_Schlick.
vec3 F_Schlick(vec3 f0, float VoH) {
    float m = clamp(1.0 - VoH, 0.0, 1.0);
    float m5 = (m * m) * (m * m) * m;
    return f0 + (vec3(1.0) - f0) * m5;
}

// Mirror of shadelab::microfacetD.
float microfacetD(float NoH, float alpha, int distribution) {
    return distribution == kDistributionGGX ? D_GGX(NoH, alpha) : D_Beckmann(NoH, alpha);
}

// Mirror of shadelab::microfacetG.
float microfacetG(float NoL, float NoV, float NoH, float VoH, float alpha, int distribution, int geometry) {
    return geometry == kGeometrySmith ? G_SmithCorrelated(NoL, NoV, alpha, distribution)
                                      : G_CookTorrance(NoL, NoV, NoH, VoH);
}

// Mirror of shadelab::specularCookTorrance: S / Is = π·D·G·F / (4·(N·V)).
vec3 specularCookTorrance(float NoL, float NoV, float NoH, float VoH, float alpha, vec3 f0, int distribution,
                          int geometry) {
    if (NoL <= 0.0 || NoV <= 0.0) return vec3(0.0);
    float D = microfacetD(NoH, alpha, distribution);
    float G = microfacetG(NoL, NoV, NoH, VoH, alpha, distribution, geometry);
    return (kPi * D * G / (4.0 * max(NoV, kMinCos))) * F_Schlick(f0, VoH);
}

// Mirror of shadelab::orenNayarFactor.
float orenNayarFactor(vec3 N, vec3 L, vec3 V, float sigma) {
    if (sigma <= 0.0) return 1.0;
    float s2 = sigma * sigma;
    float A = 1.0 - s2 / (2.0 * (s2 + 0.33));
    float B = 0.45 * s2 / (s2 + 0.09);
    float NoL = clamp(dot(N, L), -1.0, 1.0);
    float NoV = clamp(dot(N, V), -1.0, 1.0);
    vec3 Lp = L - NoL * N;
    vec3 Vp = V - NoV * N;
    float lp = length(Lp);
    float vp = length(Vp);
    float cosPhi = (lp > 0.0 && vp > 0.0) ? max(dot(Lp, Vp) / (lp * vp), 0.0) : 0.0;
    float cosA = min(NoL, NoV);
    float cosB = max(NoL, NoV);
    float sinA = sqrt(max(1.0 - cosA * cosA, 0.0));
    float sinB = sqrt(max(1.0 - cosB * cosB, 0.0));
    float tanB = sinB / max(cosB, kMinCos);
    return A + B * cosPhi * sinA * tanB;
}

// Mirror of shadelab::lightTerms: one light's ambient + diffuse + specular,
//   k·(Ka·Ia) + (k·d)·(Kd·Id) + (k·s)·(Ks·Is)  computed as  k·(Ka·Ia + Kd·Id·d + Ks·Is·s),
// the same sum with k factored out (a rounding or two apart: fewer operations per light, which
// is what a pixel lit by 8 lights spends its time on). `hasAmbient` false (a light whose Ia is
// 0) leaves out the ambient term, which is then 0 anyway; the specialized programs pass it as
// a constant. kaIa, kdId, ksIs are the products Ka·Ia, Kd·Id, Ks·Is of the material and the
// light (the specialized programs have them precomputed per object, the same float products).
// `oneColor` (Id = Is, a constant too) takes Id·(Kd·d + Ks·s) instead: one colour read per
// light rather than two products.
vec3 lightTermsProducts(vec3 P, vec3 N, vec3 V, Material m, int model, int distribution, int geometry,
                        PunctualLight light, bool hasAmbient, bool oneColor, vec3 kaIa, vec3 kdId, vec3 ksIs) {
    Incidence inc = incidence(light, P);
    float k = inc.fAtt * inc.fSpot;
    vec3 L = inc.L;
    float NoL = dot(N, L);
    float diffuse = diffuseLambert(NoL);
#ifdef SL_SHADOWS
    // The shadow map's answer scales the light's diffuse and specular terms (not its ambient).
    float visible = light.shadow >= 0 && NoL > 0.0 ? shadowVisibility(light, P, L, NoL) : 1.0;
#endif
    vec3 H = vec3(0.0);
    float NoH = 0.0;
    if (model != kModelLambert && model != kModelPhong) {
        vec3 LV = L + V;
        H = LV * inversesqrt(max(dot(LV, LV), kFloatMin));  // 0 when L = −V
        NoH = dot(N, H);
    }
    float specFactor = 0.0;
    if (model == kModelPhong) {
        vec3 R = 2.0 * NoL * N - L;
        specFactor = specularPhong(NoL, dot(R, V), m.shininess);
    } else if (model == kModelBlinnPhong || model == kModelOrenNayar) {
        if (model == kModelOrenNayar && NoL > 0.0) diffuse *= orenNayarFactor(N, L, V, m.roughness);
        specFactor = specularBlinnPhong(NoL, NoH, m.shininess);
    } else if (model == kModelCookTorrance) {
        vec3 S = specularCookTorrance(NoL, dot(N, V), NoH, dot(V, H), alphaFromRoughness(m.roughness), m.ks,
                                      distribution, geometry);
        vec3 sum = oneColor ? light.id * (m.kd * diffuse + S) : kdId * diffuse + light.is * S;
#ifdef SL_SHADOWS
        sum *= visible;
#endif
        return k * (hasAmbient ? kaIa + sum : sum);
    }
    vec3 sum = oneColor ? light.id * (m.kd * diffuse + m.ks * specFactor) : kdId * diffuse + ksIs * specFactor;
#ifdef SL_SHADOWS
    sum *= visible;
#endif
    return k * (hasAmbient ? kaIa + sum : sum);
}

// The diffuse term alone, k·(Kd·Id)·d with Oren–Nayar's factor and the shadow's visibility:
// a textured surface lit per vertex keeps it apart, for the texel to scale per pixel (mirror of
// shadePoint's Terms::Diffuse).
vec3 diffuseTermOnly(vec3 P, vec3 N, vec3 V, Material m, int model, PunctualLight light) {
    Incidence inc = incidence(light, P);
    float k = inc.fAtt * inc.fSpot;
    float NoL = dot(N, inc.L);
    float diffuse = diffuseLambert(NoL);
    if (model == kModelOrenNayar && NoL > 0.0) diffuse *= orenNayarFactor(N, inc.L, V, m.roughness);
#ifdef SL_SHADOWS
    if (light.shadow >= 0 && NoL > 0.0) diffuse *= shadowVisibility(light, P, inc.L, NoL);
#endif
    return (k * diffuse) * (m.kd * light.id);
}

vec3 lightTermsWith(vec3 P, vec3 N, vec3 V, Material m, int model, int distribution, int geometry,
                    PunctualLight light, bool hasAmbient) {
    return lightTermsProducts(P, N, V, m, model, distribution, geometry, light, hasAmbient, false, m.ka * light.ia,
                              m.kd * light.id, m.ks * light.is);
}

vec3 lightTerms(vec3 P, vec3 N, vec3 V, Material m, int model, int distribution, int geometry, PunctualLight light) {
    return lightTermsWith(P, N, V, m, model, distribution, geometry, light, true);
}

// Mirror of shadelab::shadePoint: the unclamped colour of eq. 10.7.
vec3 shadePoint(vec3 P, vec3 N, vec3 V, Material m, int model, int distribution, int geometry, vec3 globalAmbient) {
    vec3 I = m.ke + m.ka * globalAmbient;
    for (int i = 0; i < uLightCount; ++i) I += lightTerms(P, N, V, m, model, distribution, geometry, fetchLight(i));
    return I;
}
