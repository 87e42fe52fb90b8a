// The panels that edit the scene: functions of the document that draw their widgets and return
// what the user changed as edits of it (key paths and values, as `--set` and a script's `set`
// name them). They change nothing themselves: the App applies the edits after the panels are
// drawn, so every panel of a frame sees one document.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <shadelab/scene_document.h>
#include <shadelab/shapes.h>

namespace shadelab::view {

inline SceneDocument::Json vec3Json(Vec3 v) { return SceneDocument::Json::array({v.x, v.y, v.z}); }
inline SceneDocument::Json rgbJson(Rgb v) { return SceneDocument::Json::array({v.r, v.g, v.b}); }

/// One change of the document: a value set at a key path, a key erased, or an element appended
/// to an array.
struct SceneEdit {
    enum class Kind { Set, Erase, Append } kind;
    std::string path;
    SceneDocument::Json value;
};

class SceneEdits {
public:
    void set(const std::string& path, SceneDocument::Json value) { edits_.push_back({SceneEdit::Kind::Set, path, std::move(value)}); }
    void erase(const std::string& path) { edits_.push_back({SceneEdit::Kind::Erase, path, nullptr}); }
    void append(const std::string& path, SceneDocument::Json value) { edits_.push_back({SceneEdit::Kind::Append, path, std::move(value)}); }
    const std::vector<SceneEdit>& all() const { return edits_; }
    bool empty() const { return edits_.empty(); }

private:
    std::vector<SceneEdit> edits_;
};

/// "Render": the scene's shading method, reflection model and microfacet terms, viewer, flat
/// source, encoding, two-sided lighting, culling, shadows and global ambient.
void renderPanel(const SceneDocument& doc, SceneEdits& out);
/// "Lights": add, change the type of and remove lights, and each one's keys. `selectedLight` is
/// the light open (a click selects another); `fontScale` the font's size over 17 px.
void lightsPanel(const SceneDocument& doc, int& selectedLight, float fontScale, SceneEdits& out);
/// "Objects and materials": each object's shape and its keys (the shape table), transform,
/// shading and reflection, material preset and coefficients. `noteItem(key)` after the widgets
/// the page's test finds (may be empty).
void objectsPanel(const SceneDocument& doc, int& selectedObject, SceneEdits& out, const std::function<void(const char*)>& noteItem);

/// A shape's keys (the library's shape table), none for a mesh.
const std::vector<ShapeParam>& shapeKeys(const std::string& shape);

}  // namespace shadelab::view
