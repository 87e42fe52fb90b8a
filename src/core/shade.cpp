#include <shadelab/shade.h>

#include <cmath>

namespace shadelab {

std::string_view toString(ReflectionModel m) {
    switch (m) {
        case ReflectionModel::Lambert: return "lambert";
        case ReflectionModel::Phong: return "phong";
        case ReflectionModel::BlinnPhong: return "blinn-phong";
        case ReflectionModel::CookTorrance: return "cook-torrance";
        case ReflectionModel::OrenNayar: return "oren-nayar";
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
    for (auto m : {ReflectionModel::Lambert, ReflectionModel::Phong, ReflectionModel::BlinnPhong,
                   ReflectionModel::CookTorrance, ReflectionModel::OrenNayar})
        if (toString(m) == s) return m;
    return std::nullopt;
}

std::optional<ShadingMode> parseShadingMode(std::string_view s) {
    for (auto m : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong})
        if (toString(m) == s) return m;
    return std::nullopt;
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
