#include <shadelab/shade.h>

#include <cmath>

#include <shadelab/names.h>

namespace shadelab {

std::string_view toString(ReflectionModel m) { return nameOf(m); }
std::string_view toString(ShadingMode m) { return nameOf(m); }
std::optional<ReflectionModel> parseReflectionModel(std::string_view s) { return fromName<ReflectionModel>(s); }
std::optional<ShadingMode> parseShadingMode(std::string_view s) { return fromName<ShadingMode>(s); }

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
