// Shadow maps for the gl backend's render.shadows (docs/occlusion.md has the design and the
// measured agreement with the CPU renderer's exact shadow rays).
//
// Every light that casts shadows gets layers of one R32F texture array: a point or spot light
// (an area light's samples are point lights) six, the faces of a cube about it, each texel the
// distance from the light to the nearest surface in its direction; a directional light one, an
// orthographic view along it of the scene's bounding sphere, each texel the nearest surface's
// depth along the light. lighting.glsl's shadowVisibility reads them back with 3 × 3
// percentage-closer filtering. The maps are re-rendered only when what they show changes: a
// light's layers when that light moves (the others kept), all of them when an object moves or
// its mesh changes, or the lights' layers are laid out anew.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <shadelab/light.h>
#include <shadelab/math.h>

#include "gl/context.h"

namespace shadelab::gl {

/// One object as the shadow pass draws it: its vertex array (positions at attribute 0), how
/// many indices (or vertices, when `arrays`), and its model matrix.
struct ShadowCaster {
    GLuint vao = 0;
    GLsizei count = 0;
    bool arrays = false;
    Mat4 model{1.0f};
};

/// One layer of the maps as the shadow pass draws it: world → the layer's clip space, and what
/// shadow.frag stores (the distance from `origin`, or the depth along `axis` from it).
struct ShadowLayerView {
    int layer = 0;
    Mat4 clip{1.0f};
    Vec3 origin{0.0f}, axis{0.0f};
    bool directional = false;
};

/// The layers of one light whose first layer is `first` (six cube faces about a point or spot
/// light, one orthographic view of the sphere (centre, radius) for a directional light).
std::vector<ShadowLayerView> shadowLayerViews(const PunctualLight& light, int first, Vec3 centre, float radius);

/// The pass's constants: the value a layer is cleared to ("nothing there"), and the bias for a
/// scene of this radius (as the CPU's shadow rays start, relative to the scene's size).
inline constexpr float kShadowClearDistance = 1e30f;
float shadowBias(float radius);

class ShadowMaps {
public:
    ShadowMaps();
    ~ShadowMaps();
    ShadowMaps(const ShadowMaps&) = delete;
    ShadowMaps& operator=(const ShadowMaps&) = delete;

    /// Each light's first layer (−1 for one that casts no shadow), and the texture's size for
    /// that many layers: 1024 texels a side up to 24 layers (four point lights), fewer beyond,
    /// so that the maps stay within 96 MiB (an 8 × 8 area light: 384 layers of 256²).
    static std::vector<int> assignLayers(std::span<const PunctualLight> lights, int& layers, int& size);

    /// Renders the maps for these lights and casters (the scene's bounding sphere given) that do
    /// not show what they showed last time: a moved light's alone while the casters, the layout
    /// and the sphere are unchanged. Leaves the framebuffer binding to the caller.
    void update(std::span<const PunctualLight> lights, std::span<const int> firstLayer, int layers, int size,
                std::span<const ShadowCaster> casters, Vec3 centre, float radius);

    GLuint texture() const { return texture_; }
    int size() const { return size_; }
    /// The constant part of the bias, in scene units (lighting.glsl's uShadowParams.y).
    float bias() const { return bias_; }
    Vec3 centre() const { return centre_; }
    float radius() const { return radius_; }
    /// How many times the maps were rendered (for tests: 0 more when nothing moved), and how
    /// many layers (a point light's 6, a directional light's 1) in all.
    std::uint64_t renders() const { return renders_; }
    std::uint64_t layerRenders() const { return layerRenders_; }

private:
    GLuint program_ = 0, fbo_ = 0, depth_ = 0, texture_ = 0;
    GLint uModel_ = -1, uClip_ = -1, uOrigin_ = -1, uAxis_ = -1, uDirectional_ = -1;
    int size_ = 0, layers_ = 0;
    float bias_ = 0.0f, radius_ = 1.0f;
    Vec3 centre_{0.0f};
    std::vector<float> key_;                     // what every map shows (casters, layout, sphere), to skip re-rendering
    std::vector<std::vector<float>> lightKeys_;  // and each light's own (where it is, its first layer)
    std::uint64_t renders_ = 0, layerRenders_ = 0;
};

}  // namespace shadelab::gl
