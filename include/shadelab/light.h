// shadelab/light.h — the chapter's light sources (§10.1) and how each reaches a surface point.
//
// Space: world coordinates (lighting is computed in world space; it equals GL's eye-space
// result because the view transform is a rigid motion). Colours: linear RGB.
// A scene's lights are a closed set, `Light`, of plain structs named as in the scene file.
// Before shading, area lights are expanded into point lights (the chapter's "distributed
// point light sources", Fig 10-8), so the shading loop only sees `PunctualLight`s.
#pragma once

#include <span>
#include <variant>
#include <vector>

#include <shadelab/math.h>

namespace shadelab {

/// f_att = 1 / (a + b·D + c·D²) (eq. 10.6); GL's constant, linear, quadratic attenuation.
struct Attenuation {
    float a = 1.0f, b = 0.0f, c = 0.0f;
};

/// The three intensities a light carries, one per reflection kind (chapter: Ia, Id, Is).
struct LightColor {
    Rgb ia{0.0f}, id{0.0f}, is{0.0f};
};

/// A light infinitely far away; `direction` is the way the light travels (L = -direction).
struct DirectionalLight {
    Vec3 direction{0.0f, 0.0f, -1.0f};
    LightColor color;
    bool shadows = true;  ///< with render.shadows: whether it casts shadows
};

/// An omnidirectional positional light (the chapter's "positional light", Fig 10-9).
struct PointLight {
    Vec3 position{0.0f};
    LightColor color;
    Attenuation attenuation;
    bool shadows = true;  ///< with render.shadows: whether it casts shadows
};

/// A positional light restricted to a cone (Fig 10-11). `cutoff` is the half-angle in
/// degrees, in [0, 90], or 180 for no cone (as in GL).
struct SpotLight {
    Vec3 position{0.0f};
    Vec3 direction{0.0f, 0.0f, -1.0f};
    float cutoff = 180.0f;
    float exponent = 0.0f;
    LightColor color;
    Attenuation attenuation;
    bool shadows = true;  ///< with render.shadows: whether it casts shadows
};

/// A rectangle centred at `position` with full edges `edgeU`, `edgeV`, sampled by
/// samplesU × samplesV point lights at the cell centres, each with 1/(nu·nv) of the colour
/// (spot lights with `cosine`).
struct AreaLight {
    Vec3 position{0.0f};
    Vec3 edgeU{1.0f, 0.0f, 0.0f};
    Vec3 edgeV{0.0f, 0.0f, 1.0f};
    int samplesU = 4, samplesV = 4;
    LightColor color;
    Attenuation attenuation;
    bool shadows = true;  ///< with render.shadows: whether it casts shadows
    /// pathtrace: whether the camera sees the emitting parallelogram (reflections always do).
    bool visible = true;
    /// Whether each sample emits as a Lambertian surface does, in proportion to the cosine
    /// between −L and the face normal n = normalize(edge_u × edge_v), and only to that side: each
    /// sample is then a spot light of axis n, cutoff 90° and exponent 1. Off, the chapter's
    /// isotropic point lights. On, the grid's limit is the path tracer's emitting parallelogram.
    bool cosine = false;
};

using Light = std::variant<PointLight, DirectionalLight, SpotLight, AreaLight>;

/// A light as the shading loop sees it: directional, point or spot (area lights expanded).
struct PunctualLight {
    enum class Type { Point, Directional, Spot };
    Type type = Type::Point;
    Vec3 position{0.0f};   ///< point, spot
    Vec3 direction{0.0f};  ///< unit; the way light travels (directional, spot axis)
    LightColor color;
    Attenuation attenuation;
    float cosCutoff = -1.0f;  ///< spot: cos(cutoff); no cone when hasCone is false
    float cutoff = 180.0f;    ///< spot: the cutoff in degrees as the scene gives it (GL_SPOT_CUTOFF)
    bool hasCone = false;
    float exponent = 0.0f;
    int source = 0;   ///< index of the scene light this came from
    int sample = -1;  ///< area light: index of the sample (j·nu + i), else -1
    bool castsShadow = true;  ///< the scene light's `shadows` (used with render.shadows)
};

/// What one light delivers to a point: the direction L towards it, the distance D, and the
/// two scalar factors of eq. 10.7.
struct Incidence {
    Vec3 L{0.0f};
    float distance = 0.0f;  ///< infinite for directional lights (reported as 0 there)
    float fAtt = 1.0f;
    float fSpot = 1.0f;
};

/// f_att = 1 / (a + b·D + c·D²) (eq. 10.6). A non-positive denominator (only possible for
/// a = 0 at D = 0) is treated as the smallest positive float, so no infinity escapes.
float attenuationFactor(const Attenuation& att, float D);

/// f_spot: 0 outside the cone (angle between -L and the axis S above the cutoff), else
/// max(-L·S, 0)^exponent; 1 without a cone. `cosAngle` is -L·S.
float spotFactor(float cosAngle, bool hasCone, float cosCutoff, float exponent);

/// L, D, f_att and f_spot for `light` at the surface point P.
Incidence incidence(const PunctualLight& light, Vec3 P);

/// Expands the scene's lights into punctual lights (area lights into their nu × nv samples),
/// normalizing directions. Order: scene order; an area light's samples row by row (v outer).
std::vector<PunctualLight> expandLights(std::span<const Light> lights);

/// The position of sample (i, j) of an area light: position + edgeU·((i+½)/nu − ½) +
/// edgeV·((j+½)/nv − ½).
Vec3 areaSamplePosition(const AreaLight& light, int i, int j);

/// Progressive refinement (the viewer redraws a slow frame while a light or the camera is
/// dragged from part of each area light's samples, then adds the rest): the order in which an
/// area light's nu × nv samples (index j·nu + i) are taken, evenly spread over the rectangle.
/// It is an ordered-dither (Bayer) order centred on the grid: the first sample is the cell at
/// (⌊nu/2⌋, ⌊nv/2⌋), and on a 2^k × 2^k grid the first 4^m samples are a regular sub-grid
/// (every 2^(k−m)-th cell each way).
std::vector<int> areaSampleOrder(int samplesU, int samplesV);

/// The parts a refinement divides every area light's samples into: the largest power of two
/// not above the sample count of any area light of more than one sample, at most 64; 1 where
/// the lights have no such area light (nothing to refine).
int refinementChunks(std::span<const Light> lights);

/// The lights of parts [first, last) of `chunks`: each area light of more than one sample
/// becomes point lights (with `cosine`, spot lights of axis n, cutoff 90° and exponent 1, as its
/// expansion) at its samples areaSampleOrder(nu, nv)[k], k in [⌊first·N/chunks⌋,
/// ⌊last·N/chunks⌋), each carrying 1/count of its colour; every other light is unchanged. An
/// image of these lights estimates the full one: before clamping, the images of parts that
/// tile [0, chunks), weighted by (last − first)/chunks, sum to the full image (exactly where
/// chunks divides each N, as for every 2^k grid).
std::vector<Light> partialLights(std::span<const Light> lights, int first, int last, int chunks);

}  // namespace shadelab
