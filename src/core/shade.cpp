#include <shadelab/shade.h>

#include <cmath>

namespace shadelab {

std::string_view toString(ReflectionModel m) {
    switch (m) {
        case ReflectionModel::Lambert: return "lambert";
        case ReflectionModel::Phong: return "phong";
        case ReflectionModel::BlinnPhong: return "blinn-phong";
    }
    return "?";
}

std::string_view toString(ShadingMode m) {
    switch (m) {
        case ShadingMode::Flat: return "flat";
        case ShadingMode::Gouraud: return "gouraud";
        case ShadingMode::Phong: return "phong";
    }
    return "?";
}

std::optional<ReflectionModel> parseReflectionModel(std::string_view s) {
    for (auto m : {ReflectionModel::Lambert, ReflectionModel::Phong, ReflectionModel::BlinnPhong})
        if (toString(m) == s) return m;
    return std::nullopt;
}

std::optional<ShadingMode> parseShadingMode(std::string_view s) {
    for (auto m : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong})
        if (toString(m) == s) return m;
    return std::nullopt;
}

LightTerms lightTerms(const SurfacePoint& s, const Material& m, ReflectionModel model,
                      const PunctualLight& light, int index) {
    LightTerms t;
    t.index = index;
    t.inc = incidence(light, s.P);
    const float k = t.inc.fAtt * t.inc.fSpot;  // multiplies the whole bracket of eq. 10.7
    const Vec3& N = s.N;
    const Vec3& L = t.inc.L;
    t.NoL = glm::dot(N, L);
    t.ambient = k * m.ka * light.color.ia;
    t.diffuse = k * m.kd * light.color.id * diffuseLambert(t.NoL);
    switch (model) {
        case ReflectionModel::Lambert:
            break;
        case ReflectionModel::Phong:
            t.R = 2.0f * t.NoL * N - L;  // R = 2(N·L)N − L
            t.RoV = glm::dot(t.R, s.V);
            t.specFactor = specularPhong(t.NoL, t.RoV, m.shininess);
            break;
        case ReflectionModel::BlinnPhong: {
            const Vec3 LV = L + s.V;
            const float len = glm::length(LV);
            // L = −V has no half vector; N·H is then taken as 0 (no highlight).
            t.H = len > 0.0f ? LV / len : Vec3(0.0f);
            t.NoH = glm::dot(N, t.H);
            t.specFactor = specularBlinnPhong(t.NoL, t.NoH, m.shininess);
            break;
        }
    }
    t.specular = k * m.ks * light.color.is * t.specFactor;
    return t;
}

float encodeSrgb(float c) {
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

std::uint8_t toByte(float c, bool srgb) {
    float v = saturate(c);
    if (!(v >= 0.0f)) v = 0.0f;  // saturate passes NaN through; a NaN pixel is written as 0
    if (srgb) v = encodeSrgb(v);
    return static_cast<std::uint8_t>(std::lround(255.0f * v));
}

}  // namespace shadelab
