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

/// A supersampled scene's pixel (render.supersample k > 1): the mean of k × k samples, of which
/// the probe explains the one nearest the pixel centre (supersample.h's centreSample).
struct ProbeSupersample {
    int k = 1;
    int sampleX = 0, sampleY = 0;  ///< the explained sample in the samples' image (k·width × k·height)
    std::array<std::uint8_t, 3> sample{};    ///< its 8-bit value: what the terms above add up to
    std::array<std::uint8_t, 3> min{}, max{};  ///< the k² samples' smallest and largest value, per channel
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
    std::array<std::uint8_t, 3> rgb8{};  ///< what `render` writes at the pixel (supersampled: the samples' mean)
    /// render.supersample k > 1: the terms, color and clamped are the centre sample's; rgb8 is the
    /// box-filtered mean of the pixel's k² samples, rendered for the probe.
    std::optional<ProbeSupersample> supersample;
};

/// Probes pixel (x, y) of the scene (row 0 at the top) with the arithmetic of `simd` (as
/// RenderOptions::simd). Throws InputError when the pixel is outside the image.
ProbeResult probePixel(const Scene& scene, int x, int y, std::string_view simd = "auto");

/// Why one light's terms at one evaluation are what they are: the spot's angle beside its
/// cutoff, and, where its diffuse and specular terms are zero (or too small to see), the reason.
struct LightWhy {
    enum class Zero {
        None,         ///< it lights the point
        OutsideCone,  ///< f_spot = 0: the angle between −L and the spot axis exceeds the cutoff
        FacingAway,   ///< N·L ≤ 0: the surface faces away from the light
        Shadowed,     ///< render.shadows: something lies between
        Faint,        ///< in the cone and facing it, but attenuated: its terms are below 1/255
    };
    Zero zero = Zero::None;
    float spotAngle = -1.0f;  ///< degrees between −L and the spot axis (lights with a cone; else −1)
    float cutoff = -1.0f;     ///< the cone's half-angle in degrees (else −1)
    float attenuation = 1.0f; ///< f_att·f_spot
};
LightWhy explainLight(const PunctualLight& light, const LightTerms& terms);
/// (describe(LightWhy), in words, is in probe_json.h: shadelab::io.)
/// "outside_cone", "facing_away", "shadowed", "faint", or "lit" (for JSON).
std::string_view nameOf(LightWhy::Zero zero);

/// The term that makes most of the pixel's colour: its share of I (the sum of its channels over
/// the sum of I's; Gouraud: weighted by the vertices' weights), and the factor that shaped it.
struct DominantTerm {
    enum class Kind { None, Emission, GlobalAmbient, Ambient, Diffuse, Specular };
    Kind kind = Kind::None;  ///< None: every term is 0 (or no surface)
    int light = -1;          ///< Ambient, Diffuse, Specular: the light (index into ProbeResult::lights; an area light's first sample)
    int sceneLight = -1;     ///< the scene's light it is (PunctualLight::source)
    int samples = 1;         ///< an area light: its samples, whose terms count together (then no factor)
    float share = 0.0f;      ///< of I, in [0, 1]
    const char* factor = "";  ///< "N·L", "(R·V)^n", "(N·H)^n", "D" (Cook–Torrance), or "" (emission, ambient)
    float factorValue = 0.0f;  ///< at the evaluation (Gouraud: the heaviest vertex)
};
DominantTerm dominantTerm(const ProbeResult& r);

/// An area light's samples at one evaluation, counted together (the chapter's distributed point
/// lights): how many of them the point sees, which is what makes a penumbra.
struct AreaSamples {
    int sceneLight = -1;  ///< the scene's light (PunctualLight::source)
    int first = 0;        ///< the first sample's index into ProbeResult::lights
    int samples = 0;      ///< how many
    int visible = 0;      ///< not shadowed (render.shadows), in the cone, and facing the surface (N·L > 0)
    int shadowed = 0;     ///< blocked by an object
};
/// Each area light of the evaluation, in the order of its first sample.
std::vector<AreaSamples> areaSamples(const ProbeResult& r, const Evaluation& e);

/// A Gouraud pixel's specular term as its vertices made it: the largest specular factor
/// ((R·V)^n, (N·H)^n or D) of each vertex over the lights, and that of the same pixel lit where it
/// is (Phong shading), which is what a highlight inside the face would have been.
struct GouraudSpecular {
    std::array<float, 3> vertex{};  ///< each vertex's largest factor
    float atPixel = 0.0f;           ///< the factor at the pixel itself, with the normal interpolated
    const char* factor = "";        ///< "(R·V)^n", "(N·H)^n" or "D"
};
/// For a Gouraud pixel (three evaluations); probes the pixel again with Phong shading. None for
/// another shading method or a model without a specular lobe (Lambert, Oren–Nayar).
std::optional<GouraudSpecular> gouraudSpecular(const Scene& scene, const ProbeResult& r);
/// "emission", "global_ambient", "ambient", "diffuse", "specular", "none" (for JSON).
std::string_view nameOf(DominantTerm::Kind kind);

}  // namespace shadelab
