// shadelab/model.h — model files: Wavefront OBJ, glTF 2.0 (.gltf, .glb), PLY and STL.
//
// A model is a list of parts (a mesh with the material the file gave it, if any), plus the
// cameras and lights a glTF file carries. glTF's node hierarchy is flattened: each mesh
// instance becomes parts whose positions and normals are already in the model's space (the
// node's world matrix applied; a mirroring matrix reverses the winding). docs/models.md gives
// every mapping (glTF's PBR material to cook-torrance, KHR_lights_punctual to the chapter's
// lights, the spot cone to cutoff and exponent).
//
// Every loader checks what it reads (indices in range, counts against the file's size, finite
// numbers within ±1e9) and throws InputError naming the file and the place; none recurses on
// the input's structure.
#pragma once

#include <cstddef>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <shadelab/camera.h>
#include <shadelab/i18n.h>
#include <shadelab/light.h>
#include <shadelab/material.h>
#include <shadelab/mesh.h>
#include <shadelab/shade.h>
#include <shadelab/texture.h>

namespace shadelab {

struct ModelPart {
    Mesh mesh;  ///< normals empty when the file has none for some corner (eq. 10.9 fills them)
    std::optional<Material> material;  ///< from the file (OBJ's MTL, glTF's material), if any
    std::string materialName;
    std::optional<ReflectionModel> reflection;  ///< glTF's PBR materials: cook-torrance
    std::shared_ptr<const Texture> texture;     ///< the diffuse texture (MTL map_Kd, glTF baseColorTexture), if any
};

struct ModelCamera {
    Camera camera;
    float aspect = 0.0f;  ///< glTF's aspectRatio; 0 where the file gives none
    std::string name;
};

struct Model {
    std::string format;  ///< "obj", "gltf", "ply", "stl"
    std::vector<ModelPart> parts;
    std::vector<ModelCamera> cameras;  ///< glTF: the perspective cameras of the default scene, in node order
    std::vector<Light> lights;         ///< glTF: KHR_lights_punctual lights of the default scene
    std::vector<std::string> notes;    ///< valid content not drawn, or approximated (printed on stderr by the CLI)
    /// Where the file breaks its format's rules and was repaired or partly left out (a factor
    /// outside its range, a triangle list whose count is not a multiple of 3): each names the
    /// place (a glTF JSON pointer, an OBJ line) and what is used instead. checkScene reports
    /// them as warnings.
    std::vector<std::string> warnings;
    std::string textureFile;           ///< PLY: the image its "comment TextureFile" line names (loadPly reads it)
};

/// The model formats, by file extension (case-insensitive): obj, gltf, glb, ply, stl.
bool isModelFile(const std::string& path);
/// "obj, gltf, glb, ply, stl" — for messages.
const char* modelExtensions();

/// Reads a model file of any supported format (chosen by extension). Throws InputError.
Model loadModel(const std::string& path);

/// The format readers (loadModel dispatches to these).
Model loadGltf(const std::string& path);
Model loadPly(const std::string& path);
Model loadStl(const std::string& path);
/// PLY and STL from bytes already in memory (the fuzzers' entry points); `name` is for messages.
Model parsePly(const std::string& bytes, const std::string& name);
/// glTF (JSON or GLB) from bytes; external buffers are read from `baseDir` (none when empty).
Model parseGltf(const std::string& bytes, const std::string& name, const std::string& baseDir);
Model parseStl(const std::string& bytes, const std::string& name);

/// The largest model file (and glTF buffer) a loader reads: 1 GiB, a regular file.
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{1} << 30;
/// The most triangles one model may bring (after polygons are split into fans).
inline constexpr std::size_t kMaxModelTriangles = std::size_t{1} << 25;  // 33,554,432

/// Checks that `path` is a regular file of at most kMaxMeshFileBytes and reads it whole.
std::string readModelBytes(const std::string& path, const char* what = NC_("file kind", "mesh file"));

}  // namespace shadelab
