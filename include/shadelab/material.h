// shadelab/material.h — surface coefficients of the reflection model (chapter §10.2).
//
// One aggregate with GL's fields and GL's defaults (glMaterial, OpenGL 2.1 Table 2.10), plus
// `roughness` for the microfacet models. Colours are linear RGB coefficients in [0, 1]
// (not enforced: values above 1 are allowed, as GL allows them).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <shadelab/math.h>

namespace shadelab {

struct Material {
    Rgb ka{0.2f, 0.2f, 0.2f};  ///< ambient coefficient Ka
    Rgb kd{0.8f, 0.8f, 0.8f};  ///< diffuse coefficient Kd
    Rgb ks{0.0f, 0.0f, 0.0f};  ///< specular coefficient Ks
    Rgb ke{0.0f, 0.0f, 0.0f};  ///< emission Ke
    float shininess = 0.0f;    ///< Phong / Blinn exponent n (GL range [0, 128]; larger allowed)
    float roughness = 0.5f;    ///< microfacet roughness in [0, 1] (α = roughness²)
};

/// GL's default material: ka 0.2, kd 0.8, ks 0, ke 0, shininess 0.
inline Material defaultMaterial() { return Material{}; }

struct MaterialPreset {
    std::string_view name;
    Material material;
};

/// The 24 classic OpenGL materials (Kilgard's teapots.c, © SGI 1993; shininess = shine × 128),
/// named in snake_case: emerald, jade, obsidian, pearl, ruby, turquoise, brass, bronze, chrome,
/// copper, gold, silver, {black,cyan,green,red,white,yellow}_{plastic,rubber}; then 6 measured
/// metals for cook-torrance (ks = F0, kd = 0, a default roughness): metal_gold, metal_silver,
/// metal_copper, metal_aluminium, metal_iron, metal_chromium.
std::span<const MaterialPreset> materialPresets();

/// A preset's name as a reader sees it: the name, or in Korean its word (brass is 황동); null
/// for a name that is no preset (a scene's own material is shown by its name).
const char* materialDisplayName(std::string_view name);

/// The preset called `name`, if there is one.
std::optional<Material> findMaterialPreset(std::string_view name);

}  // namespace shadelab
