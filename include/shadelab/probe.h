// shadelab/probe.h — the illumination equation at one pixel, term by term.
//
// The probe runs the CPU renderer's own pipeline for one pixel: the same vertex stage and
// triangle setup, the same coverage and depth rules pick the visible triangle, and the same
// kernels that coloured the pixel (the SIMD path on the same target, or with simd "off" the
// scalar reference) run again with a recording sink. So its 8-bit value is the pixel that
// `shadelab render` writes with the same --simd, exactly, and its terms are the ones that were
// added up.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <shadelab/scene.h>
#include <shadelab/shade.h>
#include <shadelab/texture.h>

namespace shadelab {

/// A sink that keeps every light's terms (the probe's; the renderer's is NullSink).
struct RecordingSink {
    static constexpr bool kRecords = true;
    std::vector<LightTerms> lights;
    void light(const LightTerms& t) { lights.push_back(t); }
};

/// One evaluation of eq. 10.7, as shadePoint computed it.
struct Evaluation {
    SurfacePoint at;
    Rgb emission{0.0f};       ///< Ke
    Rgb globalAmbient{0.0f};  ///< Ka·A
    std::vector<LightTerms> lights;
    Rgb sum{0.0f};            ///< the unclamped total
};

/// A textured pixel's lookup: where in the texture, which levels, what colour, and how it
/// entered the pixel.
struct ProbeTexture {
    std::string name;  ///< the texture's file
    int width = 0, height = 0, levels = 0;
    TextureSample sample;
    Rgb kd{0.0f};  ///< Kd × texel: the diffuse coefficient at the pixel
    /// flat and Gouraud: the pixel is rest + texel × diffuse, both as interpolated (each clamped
    /// where it was lit: the vertices, or the face)
    Rgb rest{0.0f}, diffuse{0.0f};
};

struct ProbeResult {
    int x = 0, y = 0;
    bool hit = false;
    Rgb background{0.0f};
    bool srgb = false;
    bool shadows = false;  ///< render.shadows: each light's terms say whether it was blocked
    std::vector<PunctualLight> lights;  ///< the lights as shaded (area lights as their samples)

    // When hit:
    int object = -1;
    std::string shape, material;
    std::uint32_t face = 0;      ///< face index within the object, as the source gave it
    std::uint32_t triangle = 0;  ///< triangle index within the object
    bool frontFacing = true;
    ShadingMode shading = ShadingMode::Phong;
    FlatSource flatSource = FlatSource::Centroid;
    Reflection reflection;
    Vec3 position{0.0f};         ///< the surface point seen at the pixel (interpolated)
    std::array<Vec3, 3> triangleVertices{};  ///< world positions of the triangle's vertices
    Vec3 weights{0.0f};          ///< perspective-correct weights on those vertices
    /// phong: one evaluation at the pixel; flat: one at the face's lighting point; gouraud:
    /// three, one per vertex of the triangle.
    std::vector<Evaluation> evaluations;
    std::vector<Rgb> evaluationsClamped;
    std::optional<ProbeTexture> texture;  ///< a textured object's lookup (Phong: its evaluation used kd)

    Rgb color{0.0f};    ///< the unclamped value (Gouraud: Σ weightᵢ·clamp(vertex colourᵢ))
    Rgb clamped{0.0f};  ///< clamped to [0, 1]
    std::array<std::uint8_t, 3> rgb8{};  ///< what `render` writes at the pixel
};

/// Probes pixel (x, y) of the scene (row 0 at the top) with the arithmetic of `simd` (as
/// RenderOptions::simd). Throws InputError when the pixel is outside the image.
ProbeResult probePixel(const Scene& scene, int x, int y, std::string_view simd = "auto");

}  // namespace shadelab
