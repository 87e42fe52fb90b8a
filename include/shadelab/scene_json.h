// shadelab/scene_json.h — reading scene files (PRODUCT.md "Scene files").
//
// Every error is an InputError whose message names the file, the line and column, the key
// path (e.g. `lights.0.cutoff`) and what was expected. Unknown keys, wrong types, values out of
// range, unknown materials or shapes, unreadable meshes and over-large images are all errors.
#pragma once

#include <span>
#include <string>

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

/// Reads a scene from JSON text. `fileName` is used in messages; mesh paths are resolved
/// against `baseDir`.
Scene parseScene(const std::string& text, const std::string& fileName, const std::string& baseDir,
                 std::span<const SceneOverride> overrides = {});

/// Reads a scene file (mesh paths relative to the file's folder).
Scene loadSceneFile(const std::string& path, std::span<const SceneOverride> overrides = {});

}  // namespace shadelab
