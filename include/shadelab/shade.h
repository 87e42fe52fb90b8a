// shadelab/shade.h — the illumination equation at one surface point (chapter eq. 10.7).
//
//   I = Ke + Ka·A + Σ_i f_att,i · f_spot,i · ( Ka·Ia,i + Kd·Id,i·max(N·L,0) + S_i )
//
// evaluated per R, G, B in float, unclamped (the caller clamps). N, L, V, R, H are unit
// vectors in world space: N the normal, L towards the light, V towards the eye,
// R = 2(N·L)N − L, H = normalize(L + V). One light's terms are written once, over a lane type,
// in shadelab/detail/local_model-inl.h: `lightTerms` below is its scalar instance, and the SIMD
// kernels (src/render/kernels_simd.cpp) instantiate the same templates for their packs of lanes.
// `shadePoint` sums them: it is the reference (the CPU renderer's --simd off path and the probe
// call it). It reports each term to a Sink, which the renderer leaves empty (compiled away) and
// the probe fills, so both explain the same arithmetic. The GLSL of the GL backend (shaders/) is
// the equation's twin, held to it by parity tests; the SIMD kernels are held within 1/255 per
// pixel (every scene of the repository and every microfacet branch).
#pragma once

#include <span>
#include <string_view>
#include <cstdint>
#include <optional>

#include <shadelab/light.h>
#include <shadelab/material.h>
#include <shadelab/microfacet.h>

namespace shadelab {

enum class ReflectionModel { Lambert, Phong, BlinnPhong, CookTorrance, OrenNayar };
enum class ShadingMode { Flat, Gouraud, Phong };

std::string_view toString(ReflectionModel m);
std::string_view toString(ShadingMode m);
std::optional<ReflectionModel> parseReflectionModel(std::string_view s);
std::optional<ShadingMode> parseShadingMode(std::string_view s);

/// A reflection model with its parameters: the microfacet D and G for cook-torrance.
struct Reflection {
    ReflectionModel model = ReflectionModel::Phong;
    Microfacet microfacet;
    Reflection() = default;
    Reflection(ReflectionModel m, Microfacet mf = {}) : model(m), microfacet(mf) {}  // NOLINT: implicit on purpose
};

}  // namespace shadelab

#include <shadelab/detail/local_model.h>

namespace shadelab {

/// Lambert's law (eq. 10.3/10.4 without Kd·Id): max(N·L, 0).
inline float diffuseLambert(float NoL) { return glm::max(NoL, 0.0f); }

/// Phong's specular factor (eq. 10.5 without Ks·Is): max(R·V, 0)^n, and 0 where N·L ≤ 0.
inline float specularPhong(float NoL, float RoV, float n) {
    return NoL > 0.0f ? powSafe(glm::max(RoV, 0.0f), n) : 0.0f;
}

/// Blinn's specular factor (GL 2.1 eq. 2.2): max(N·H, 0)^n, and 0 where N·L ≤ 0 (GL's f_i).
inline float specularBlinnPhong(float NoL, float NoH, float n) {
    return NoL > 0.0f ? powSafe(glm::max(NoH, 0.0f), n) : 0.0f;
}

/// Which terms of eq. 10.7 a sum holds: all of them; all but the lights' diffuse terms
/// (Ke + Ka·A + Σ ambient + specular); only the diffuse terms (Σ f_att·f_spot·Kd·Id·max(N·L, 0)).
enum class Terms { All, NoDiffuse, Diffuse };

/// The geometry of one shading evaluation.
struct SurfacePoint {
    Vec3 P{0.0f};  ///< position, world space
    Vec3 N{0.0f, 0.0f, 1.0f};  ///< unit normal, already flipped for a lit back face
    Vec3 V{0.0f, 0.0f, 1.0f};  ///< unit vector towards the eye
};

/// Everything about one light's contribution, as the probe reports it.
struct LightTerms {
    int index = 0;  ///< index into the punctual-light list
    Incidence inc;
    Vec3 R{0.0f}, H{0.0f};
    float NoL = 0.0f;
    float RoV = 0.0f;  ///< phong
    float NoH = 0.0f;  ///< blinn-phong, cook-torrance, oren-nayar
    float NoV = 0.0f, VoH = 0.0f;  ///< cook-torrance
    float specFactor = 0.0f;  ///< phong, blinn-phong, oren-nayar: what Ks·Is is multiplied by
    float D = 0.0f, G = 0.0f;  ///< cook-torrance
    Rgb F{0.0f};               ///< cook-torrance (Schlick, F0 = Ks)
    float orenNayar = 1.0f;    ///< oren-nayar: the factor on Lambert's diffuse term
    Rgb ambient{0.0f};   ///< f_att·f_spot·Ka·Ia
    Rgb diffuse{0.0f};   ///< f_att·f_spot·Kd·Id·max(N·L,0)
    Rgb specular{0.0f};  ///< f_att·f_spot·S
    bool shadowed = false;  ///< render.shadows: the segment to the light is blocked (diffuse, specular 0)
    int occluder = -1;      ///< the probe: the object that blocks it (index into Scene::objects), if shadowed
};

/// A sink that records nothing: the renderer's.
struct NullSink {
    static constexpr bool kRecords = false;
    void light(const LightTerms&) {}
};

/// One light's terms at s, with the light's and the material's constants already formed
/// (shadePoint forms them once per point). The arithmetic is local_model-inl.h's lightTermsOf.
inline LightTerms lightTerms(const SurfacePoint& s, const lanes::LightConstants& lc, const lanes::ModelConstants& mc,
                             ReflectionModel model, int index) {
    lanes::LightTermsOf<float, Vec3> g{};  // zeros: what the model leaves alone reads as 0
    const auto kdid = [&] { return lc.kdid; };
    switch (model) {
        case ReflectionModel::Lambert: lanes::lightTermsOf<ReflectionModel::Lambert, true>(g, s.P, s.N, s.V, lc, mc, kdid); break;
        case ReflectionModel::Phong: lanes::lightTermsOf<ReflectionModel::Phong, true>(g, s.P, s.N, s.V, lc, mc, kdid); break;
        case ReflectionModel::BlinnPhong: lanes::lightTermsOf<ReflectionModel::BlinnPhong, true>(g, s.P, s.N, s.V, lc, mc, kdid); break;
        case ReflectionModel::CookTorrance: lanes::lightTermsOf<ReflectionModel::CookTorrance, true>(g, s.P, s.N, s.V, lc, mc, kdid); break;
        case ReflectionModel::OrenNayar: lanes::lightTermsOf<ReflectionModel::OrenNayar, true>(g, s.P, s.N, s.V, lc, mc, kdid); break;
    }
    return lanes::recordedTerms<LightTerms>(g, index, [](const auto& x) { return x; });
}

/// Per-light terms: ambient, diffuse, specular of eq. 10.7 for one light.
inline LightTerms lightTerms(const SurfacePoint& s, const Material& m, const Reflection& r, const PunctualLight& light, int index) {
    return lightTerms(s, lanes::lightConstants(light, m), lanes::modelConstants(m, r.microfacet), r.model, index);
}

/// No shadows: every light reaches every point.
struct NoShadows {
    bool operator()(std::size_t, Vec3) const { return false; }
};

/// The unclamped colour of eq. 10.7 at s. `sink.light(terms)` is called once per light when
/// Sink::kRecords is true. `shadowed(i, P)` says whether light i is blocked from P (asked only
/// where N·L > 0): its diffuse and specular terms are then 0 (its ambient term stays).
/// `terms` picks part of the sum (a textured Gouraud or flat surface lights its vertices twice:
/// the diffuse terms, which the texel scales per pixel, and the rest); the sink records all.
template <class Sink = NullSink, class Shadowed = NoShadows>
Rgb shadePoint(const SurfacePoint& s, const Material& m, const Reflection& r,
               std::span<const PunctualLight> lights, Rgb globalAmbient, Sink& sink, const Shadowed& shadowed = {},
               Terms terms = Terms::All) {
    Rgb I = terms == Terms::Diffuse ? Rgb(0.0f) : m.ke + m.ka * globalAmbient;
    const lanes::ModelConstants mc = lanes::modelConstants(m, r.microfacet);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        LightTerms t = lightTerms(s, lanes::lightConstants(lights[i], m), mc, r.model, static_cast<int>(i));
        // Only a light that faces the point can be blocked from it: where N·L ≤ 0 its diffuse
        // and specular terms are 0 already, and no shadow ray is cast.
        if (t.NoL > 0.0f && shadowed(i, s.P)) {
            t.diffuse = t.specular = Rgb(0.0f);
            t.shadowed = true;
        }
        if (terms == Terms::All) I += t.ambient + t.diffuse + t.specular;
        else if (terms == Terms::NoDiffuse) I += t.ambient + t.specular;
        else I += t.diffuse;
        if constexpr (Sink::kRecords) sink.light(t);
    }
    return I;
}

inline Rgb shadePoint(const SurfacePoint& s, const Material& m, const Reflection& r,
                      std::span<const PunctualLight> lights, Rgb globalAmbient) {
    NullSink sink;
    return shadePoint(s, m, r, lights, globalAmbient, sink);
}

/// The sRGB transfer function (IEC 61966-2-1) for one channel in [0, 1].
float encodeSrgb(float linear);

/// Final pixel value: clamp to [0, 1], optionally sRGB-encode, then round(255·c).
std::uint8_t toByte(float c, bool srgb);

}  // namespace shadelab
