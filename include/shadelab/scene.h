// shadelab/scene.h — a scene as the scene file describes it (docs/scene-format.md).
//
// World space, right-handed, y up. Objects are meshes with a material, a transform (scale,
// then rotate about x, y, z in degrees, then translate) and optional per-object shading and
// reflection overrides of the scene's `render` defaults.
#pragma once

#include <cmath>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <shadelab/camera.h>
#include <shadelab/light.h>
#include <shadelab/material.h>
#include <shadelab/mesh.h>
#include <shadelab/shade.h>
#include <shadelab/texture.h>

namespace shadelab {

enum class Viewer { Local, Infinite };      ///< GL's LIGHT_MODEL_LOCAL_VIEWER true / false
enum class Encoding { Linear, Srgb };
enum class FlatSource { Centroid, Provoking };

/// The largest image side `render` accepts, and the largest pixel count.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 8192LL;
/// The most frame memory one CPU render may take (its per-vertex, per-face and per-triangle
/// buffers, the image, the shadow BVH): estimated and refused before anything is allocated.
inline constexpr unsigned long long kMaxRenderBytes = 8ULL << 30;

struct ImageSettings {
    int width = 640;
    int height = 480;
    Rgb background{0.0f};
};

struct RenderSettings {
    ShadingMode shading = ShadingMode::Phong;
    ReflectionModel reflection = ReflectionModel::Phong;
    Encoding encoding = Encoding::Linear;
    Viewer viewer = Viewer::Local;
    FlatSource flatSource = FlatSource::Centroid;
    NormalWeighting normalWeighting = NormalWeighting::Area;
    Microfacet microfacet;  ///< D and G for cook-torrance
    bool twoSided = false;
    bool cullBackfaces = true;
    /// The local model with shadows: a light's diffuse and specular terms count only where the
    /// segment from the point to it is unoccluded (occlusion.h); ambient terms are unaffected.
    bool shadows = false;
    /// k × k samples per pixel, box-filtered (supersample.h); 1: one sample at each pixel centre.
    int supersample = 1;
};

struct Transform {
    Vec3 translate{0.0f};
    Vec3 rotate{0.0f};  ///< degrees about x, then y, then z
    Vec3 scale{1.0f};
    /// A unit quaternion (x, y, z, w, glTF's order) that replaces `rotate`.
    std::optional<Vec4> quaternion{};
    /// An affine matrix that replaces all of the above (the scene file's 16 numbers, column
    /// after column as in glTF and GL).
    std::optional<Mat4> matrix{};
};

/// M = T · Rz · Ry · Rx · S (or T · R(q) · S with a quaternion; or the matrix as given).
Mat4 modelMatrix(const Transform& t);

struct Object {
    std::string shape;      ///< "sphere", "mesh", ...; for messages and the probe
    Mesh mesh;              ///< object space; normals empty where the source had none (eq. 10.9 fills them)
    Material material;
    std::string materialName;
    /// A diffuse texture: Kd at a pixel is Kd × the texel at the mesh's (s, t) (docs/textures.md).
    std::shared_ptr<const Texture> texture;
    std::optional<ShadingMode> shading;
    std::optional<ReflectionModel> reflection;
    std::optional<Microfacet> microfacet;
    Transform transform;
    std::size_t source = 0;  ///< the index of the scene file's `objects` entry it came from (an OBJ gives one per part)
};

/// A model file's breach of its format's rules, repaired or partly left out.
struct ModelWarning {
    std::string path;     ///< the scene key naming the file: "objects.2.file"
    std::string message;  ///< the place in the model file (a glTF JSON pointer) and what is used instead
};

struct Scene {
    ImageSettings image;
    Camera camera;
    RenderSettings render;
    Rgb ambient{0.2f, 0.2f, 0.2f};  ///< global ambient A (GL's LIGHT_MODEL_AMBIENT)
    std::vector<Light> lights;
    std::vector<Object> objects;
    /// What reading the scene approximated or left out (a model's unsupported parts, the
    /// default camera and light a bare model file is given): the CLI prints them on stderr.
    std::vector<std::string> notes;
    /// Where a model file an object reads breaks its format's rules (Model::warnings): checkScene
    /// reports them first.
    std::vector<ModelWarning> modelWarnings;
    bool cameraFit = false;  ///< the camera frames the objects (`"fit": true`; frameObjects)
};

/// The most triangles a scene may hold (all objects together; refused when read).
inline constexpr std::size_t kMaxSceneTriangles = std::size_t{1} << 25;  // 33,554,432

/// Points the camera at the scene's objects (the camera file key `"fit": true`): the view
/// direction (target − eye) and the field of view are kept; the target moves to the centre of
/// the objects' bounding sphere and the eye back along the view direction until the sphere fits
/// the image (both fields of view, 5 % margin); near and far enclose the sphere. No objects:
/// no change.
void frameObjects(Scene& scene);

/// The box around every object's vertices in world space (lo > hi on every axis: no vertices).
struct Bounds {
    Vec3 lo{HUGE_VALF}, hi{-HUGE_VALF};
    bool empty() const { return !(lo.x <= hi.x); }
};
Bounds worldBounds(const std::vector<Object>& objects);
/// The box around one object's vertices in world space.
Bounds objectBounds(const Object& object);

}  // namespace shadelab
