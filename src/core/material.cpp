#include <shadelab/material.h>

#include <shadelab/i18n.h>

#include <array>

namespace shadelab {

namespace {

constexpr Material classic(float kaR, float kaG, float kaB, float kdR, float kdG, float kdB,
                           float ksR, float ksG, float ksB, float shine) {
    Material m;
    m.ka = {kaR, kaG, kaB};
    m.kd = {kdR, kdG, kdB};
    m.ks = {ksR, ksG, ksB};
    m.ke = {0.0f, 0.0f, 0.0f};
    m.shininess = shine * 128.0f;  // teapots.c: glMaterialf(GL_SHININESS, shine * 128.0)
    return m;
}

// Source: Mark Kilgard's teapots.c (OpenGL Red Book demos, © SGI 1993), the classic material
// table; the same numbers are in the SIGGRAPH '99 "Advanced Graphics Programming" notes.
// Columns: Ka rgb, Kd rgb, Ks rgb, shine (× 128 = GL shininess).
// Metals for cook-torrance: ks = F0, the linear reflectance at normal incidence computed from
// measured complex refractive indices, as tabulated by Sébastien Lagarde, "Feeding a physically
// based shading model" (2011). Metals have no diffuse term (kd = 0); ka = 0.2·F0 keeps the
// chapter's ambient term meaningful. shininess is the Blinn exponent of the same lobe width,
// n ≈ 2/α² − 2 with α = roughness² (Walter et al. 2007), so the preset also reads sensibly
// under blinn-phong (see docs/microfacet.md).
constexpr Material metal(float r, float g, float b, float roughness) {
    Material m;
    m.ka = {0.2f * r, 0.2f * g, 0.2f * b};
    m.kd = {0.0f, 0.0f, 0.0f};
    m.ks = {r, g, b};
    m.ke = {0.0f, 0.0f, 0.0f};
    m.roughness = roughness;
    const float a = roughness * roughness;
    m.shininess = 2.0f / (a * a) - 2.0f;
    return m;
}

const std::array<MaterialPreset, 30> kPresets{{
    {NC_("material", "emerald"), classic(0.0215f, 0.1745f, 0.0215f, 0.07568f, 0.61424f, 0.07568f, 0.633f, 0.727811f, 0.633f, 0.6f)},
    {NC_("material", "jade"), classic(0.135f, 0.2225f, 0.1575f, 0.54f, 0.89f, 0.63f, 0.316228f, 0.316228f, 0.316228f, 0.1f)},
    {NC_("material", "obsidian"), classic(0.05375f, 0.05f, 0.06625f, 0.18275f, 0.17f, 0.22525f, 0.332741f, 0.328634f, 0.346435f, 0.3f)},
    {NC_("material", "pearl"), classic(0.25f, 0.20725f, 0.20725f, 1.0f, 0.829f, 0.829f, 0.296648f, 0.296648f, 0.296648f, 0.088f)},
    {NC_("material", "ruby"), classic(0.1745f, 0.01175f, 0.01175f, 0.61424f, 0.04136f, 0.04136f, 0.727811f, 0.626959f, 0.626959f, 0.6f)},
    {NC_("material", "turquoise"), classic(0.1f, 0.18725f, 0.1745f, 0.396f, 0.74151f, 0.69102f, 0.297254f, 0.30829f, 0.306678f, 0.1f)},
    {NC_("material", "brass"), classic(0.329412f, 0.223529f, 0.027451f, 0.780392f, 0.568627f, 0.113725f, 0.992157f, 0.941176f, 0.807843f, 0.21794872f)},
    {NC_("material", "bronze"), classic(0.2125f, 0.1275f, 0.054f, 0.714f, 0.4284f, 0.18144f, 0.393548f, 0.271906f, 0.166721f, 0.2f)},
    {NC_("material", "chrome"), classic(0.25f, 0.25f, 0.25f, 0.4f, 0.4f, 0.4f, 0.774597f, 0.774597f, 0.774597f, 0.6f)},
    {NC_("material", "copper"), classic(0.19125f, 0.0735f, 0.0225f, 0.7038f, 0.27048f, 0.0828f, 0.256777f, 0.137622f, 0.086014f, 0.1f)},
    {NC_("material", "gold"), classic(0.24725f, 0.1995f, 0.0745f, 0.75164f, 0.60648f, 0.22648f, 0.628281f, 0.555802f, 0.366065f, 0.4f)},
    {NC_("material", "silver"), classic(0.19225f, 0.19225f, 0.19225f, 0.50754f, 0.50754f, 0.50754f, 0.508273f, 0.508273f, 0.508273f, 0.4f)},
    {NC_("material", "black_plastic"), classic(0.0f, 0.0f, 0.0f, 0.01f, 0.01f, 0.01f, 0.50f, 0.50f, 0.50f, 0.25f)},
    {NC_("material", "cyan_plastic"), classic(0.0f, 0.1f, 0.06f, 0.0f, 0.50980392f, 0.50980392f, 0.50196078f, 0.50196078f, 0.50196078f, 0.25f)},
    {NC_("material", "green_plastic"), classic(0.0f, 0.0f, 0.0f, 0.1f, 0.35f, 0.1f, 0.45f, 0.55f, 0.45f, 0.25f)},
    {NC_("material", "red_plastic"), classic(0.0f, 0.0f, 0.0f, 0.5f, 0.0f, 0.0f, 0.7f, 0.6f, 0.6f, 0.25f)},
    {NC_("material", "white_plastic"), classic(0.0f, 0.0f, 0.0f, 0.55f, 0.55f, 0.55f, 0.70f, 0.70f, 0.70f, 0.25f)},
    {NC_("material", "yellow_plastic"), classic(0.0f, 0.0f, 0.0f, 0.5f, 0.5f, 0.0f, 0.60f, 0.60f, 0.50f, 0.25f)},
    {NC_("material", "black_rubber"), classic(0.02f, 0.02f, 0.02f, 0.01f, 0.01f, 0.01f, 0.4f, 0.4f, 0.4f, 0.078125f)},
    {NC_("material", "cyan_rubber"), classic(0.0f, 0.05f, 0.05f, 0.4f, 0.5f, 0.5f, 0.04f, 0.7f, 0.7f, 0.078125f)},
    {NC_("material", "green_rubber"), classic(0.0f, 0.05f, 0.0f, 0.4f, 0.5f, 0.4f, 0.04f, 0.7f, 0.04f, 0.078125f)},
    {NC_("material", "red_rubber"), classic(0.05f, 0.0f, 0.0f, 0.5f, 0.4f, 0.4f, 0.7f, 0.04f, 0.04f, 0.078125f)},
    {NC_("material", "white_rubber"), classic(0.05f, 0.05f, 0.05f, 0.5f, 0.5f, 0.5f, 0.7f, 0.7f, 0.7f, 0.078125f)},
    {NC_("material", "yellow_rubber"), classic(0.05f, 0.05f, 0.0f, 0.5f, 0.5f, 0.4f, 0.7f, 0.7f, 0.04f, 0.078125f)},
    // F0 (linear r, g, b) and the default roughness.
    {NC_("material", "metal_gold"), metal(1.000f, 0.766f, 0.336f, 0.30f)},
    {NC_("material", "metal_silver"), metal(0.972f, 0.960f, 0.915f, 0.25f)},
    {NC_("material", "metal_copper"), metal(0.955f, 0.637f, 0.538f, 0.35f)},
    {NC_("material", "metal_aluminium"), metal(0.913f, 0.922f, 0.924f, 0.40f)},
    {NC_("material", "metal_iron"), metal(0.562f, 0.565f, 0.578f, 0.50f)},
    {NC_("material", "metal_chromium"), metal(0.549f, 0.556f, 0.554f, 0.15f)},
}};

}  // namespace

std::span<const MaterialPreset> materialPresets() { return kPresets; }

const char* materialDisplayName(std::string_view name) {
    for (const auto& p : kPresets)
        if (p.name == name) return i18n::trc("material", p.name.data());  // a preset's name is a literal
    return nullptr;
}

std::optional<Material> findMaterialPreset(std::string_view name) {
    for (const auto& p : kPresets)
        if (p.name == name) return p.material;
    return std::nullopt;
}

}  // namespace shadelab
