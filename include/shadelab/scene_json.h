// shadelab/scene_json.h — reading scene files (docs/scene-format.md).
//
// Every error is an InputError whose message names the file, the line and column, the key
// path (e.g. `lights.0.cutoff`) and what was expected. Unknown keys, wrong types, values out of
// range, unknown materials or shapes, unreadable meshes and over-large images are all errors.
#pragma once

#include <map>
#include <span>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <shadelab/obj.h>
#include <shadelab/scene.h>

namespace shadelab {

/// One `--set KEY.PATH=JSON` override, applied to the parsed document before it is read.
/// Object keys that are absent are created; array elements are not. A value that is not valid
/// JSON is taken as a string (so `--set render.shading=flat` works unquoted).
struct SceneOverride {
    std::string path;   ///< dotted key path, e.g. "lights.0.attenuation"
    std::string value;  ///< JSON text
};

/// Parses "KEY.PATH=JSON"; throws InputError naming the argument when there is no '='.
SceneOverride parseOverride(const std::string& arg);

/// Applies one override to a scene document as `--set` does (the viewer edits its document so).
void applyOverride(nlohmann::ordered_json& doc, const SceneOverride& o, const std::string& file);

/// Tessellated shapes and loaded meshes kept between reads of a changing document (the viewer
/// reads its scene again after every edit): an object whose shape keys (all but material,
/// shading, reflection, microfacet and transform) are unchanged is not tessellated again, and
/// an OBJ is not read again unless its file changed. Entries not used by the latest read are
/// dropped by the next one.
class ShapeCache {
public:
    /// The parts stored under `key` (marked used), or nullptr.
    const std::vector<ObjPart>* find(const std::string& key);
    /// `warnings`: the file's Model::warnings, given again by warnings() on every later read.
    const std::vector<ObjPart>& insert(const std::string& key, std::vector<ObjPart> parts, std::vector<std::string> warnings = {});
    /// The warnings stored with the parts under `key` (none when there is no such entry).
    std::vector<std::string> warnings(const std::string& key) const;
    /// Starts a read: entries the previous read did not use are dropped.
    void beginRead();
    std::size_t hits = 0, misses = 0;  ///< since construction
    std::size_t size() const { return entries_.size(); }

private:
    struct Entry {
        std::vector<ObjPart> parts;
        std::vector<std::string> warnings;
        bool used = false;
    };
    std::map<std::string, Entry> entries_;
};

/// Reads a scene from JSON text. `fileName` is used in messages; mesh paths are resolved
/// against `baseDir`.
Scene parseScene(const std::string& text, const std::string& fileName, const std::string& baseDir,
                 std::span<const SceneOverride> overrides = {}, ShapeCache* cache = nullptr);

/// A model file (model.h: OBJ, glTF, PLY, STL) as a scene document: an object of the file, the
/// file's first camera or one that frames it (`"camera": {"fit": true}`), the file's lights or a
/// white directional key light, and the notes that say which (for stderr). With a cache, the
/// model read here is stored in it, so parsing `text` with the same cache does not read it again.
struct ModelScene {
    std::string text;  ///< the scene JSON; mesh paths relative to the model's folder
    std::vector<std::string> notes;
};
ModelScene modelScene(const std::string& path, ShapeCache* cache = nullptr);

/// After frameObjects: calls `fail` with a message when the framing camera stands (or its far
/// plane reaches) past ±kMaxSceneMagnitude — a narrow fov_y on a thin image.
void checkFramedCamera(const Scene& scene, const std::function<void(const std::string&)>& fail);

/// Reads a scene file (mesh paths relative to the file's folder), or a model file as a scene
/// (modelScene).
Scene loadSceneFile(const std::string& path, std::span<const SceneOverride> overrides = {});

/// Where in a scene file a value is, for messages about it: "FILE:LINE:COLUMN" of the first
/// of `paths` the file gives (else of the nearest enclosing value of the first), "FILE (--set
/// PATH)" for one an override gives, or "FILE" (a model file). `chosen`, when given, is set to
/// the path it located.
std::string locateInSceneFile(const std::string& file, std::span<const SceneOverride> overrides, const std::vector<std::string>& paths,
                              std::string* chosen = nullptr);

/// Limits a scene must keep (refused with a message naming the limit and the value; `shadelab
/// info` lists them):
inline constexpr double kMaxSceneMagnitude = 1e9;            ///< |every number| ≤ 1e9: squares of squares stay finite in float
inline constexpr std::size_t kMaxSceneFileBytes = 64u << 20;  ///< a scene file: 64 MiB
inline constexpr std::size_t kMaxPointLights = 16384;         ///< lights after area lights are expanded into their samples

}  // namespace shadelab
