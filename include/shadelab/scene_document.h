// shadelab/scene_document.h — a scene file as an editable document (the viewer's scene).
//
// The scene file's JSON document is the truth. Every edit — a slider, a
// gizmo, the camera, a script's `set` — is an override applied to the document exactly as
// `shadelab render --set` applies one, and the document is read again into a Scene (with a
// ShapeCache, so only a changed shape is tessellated again). Saving writes the document: shape
// parameters, preset names and key order are kept, and `shadelab render` reads what the view
// shows.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <shadelab/scene.h>
#include <shadelab/scene_json.h>

namespace shadelab {

/// What the last edit changed, by the document's top-level sections.
struct SceneChanges {
    bool image = false, camera = false, render = false, ambient = false, materials = false, lights = false;
    bool objects = false;  ///< materials, transforms or settings of objects
    bool shapes = false;   ///< a shape was tessellated (or a mesh read) again
};

class SceneDocument {
public:
    using Json = nlohmann::ordered_json;

    /// A new document from JSON text; throws InputError (located) when it does not read.
    /// `filled`: a cache already holding the text's meshes (modelScene's), moved in.
    void open(const std::string& text, const std::string& name, const std::string& baseDir, ShapeCache* filled = nullptr);
    /// Reads a scene file, or a model file as a scene (modelScene; saved as STEM.json beside
    /// it); throws InputError and keeps the current scene on failure.
    void openFile(const std::string& path);

    /// Applies KEY.PATH=JSON (as --set). On an error the document is unchanged and the
    /// located message is thrown.
    void set(const std::string& path, const Json& value);
    void set(const SceneOverride& o);
    /// Removes an array element or an object key (lights.2, objects.0.material).
    void erase(const std::string& path);
    /// Appends to an array (lights, objects), creating it if absent.
    void append(const std::string& arrayPath, const Json& value);

    /// The value at a key path, or nullptr.
    const Json* at(const std::string& path) const;

    /// The document as text (two-space indentation), with image.width/height set to `w`×`h`
    /// when given.
    std::string text(std::optional<std::pair<int, int>> size = std::nullopt) const;
    /// Writes the document (atomically: a temporary file renamed over the target). Mesh paths
    /// are rewritten relative to the new file's folder. Throws IoError.
    void save(const std::string& path, std::optional<std::pair<int, int>> size = std::nullopt);

    const Scene& scene() const { return scene_; }
    const Json& json() const { return doc_; }
    const std::string& name() const { return name_; }
    const std::string& baseDir() const { return baseDir_; }
    bool modified() const { return modified_; }
    void markSaved() { modified_ = false; }
    /// Bumped on every change of the scene: what the panes compare to know they must draw again.
    std::uint64_t version() const { return version_; }
    /// Bumped only when a shape changed (tessellated again): what must be uploaded again.
    std::uint64_t shapeVersion() const { return shapeVersion_; }
    /// What the last change (edit or open) changed.
    const SceneChanges& lastChanges() const { return changes_; }

    /// Reads the document with extra overrides (a split pane's settings) into `out`.
    void readWith(const std::vector<SceneOverride>& extra, Scene& out, ShapeCache& cache) const;

private:
    void reread(Json candidate);

    Json doc_ = Json::object();
    std::string name_ = "untitled.json", baseDir_ = ".";
    Scene scene_;
    ShapeCache cache_;
    bool modified_ = false;
    std::uint64_t version_ = 1, shapeVersion_ = 1;
    SceneChanges changes_;
};

/// Splits a key path "a.b.0.c" into its keys.
std::vector<std::string> splitKeyPath(const std::string& path);

/// The words of a text, split at spaces and tabs ("flat gouraud phong": a split's words).
std::vector<std::string> splitWords(const std::string& text);

/// A split that sweeps a parameter (`split shininess 2 20 200`; docs/viewer.md): the overrides of
/// each pane, one pane a value — `shininess` sets every material's n (the scene's materials and
/// the objects' own), `attenuation` every light's with a position [a, b, c] (a value "1,0.2,0" or
/// [1,0.2,0]), a key path itself. Empty when the first word is none of these; InputError when no
/// value follows it or the scene has nothing it sets. The viewer's split and `shadelab gallery
/// --tour` both make their panes with it.
std::vector<std::vector<SceneOverride>> sweepOverrides(const SceneDocument& doc, const std::vector<std::string>& words);

}  // namespace shadelab
