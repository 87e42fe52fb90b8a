// The mouse in the view, as edits of the scene: a drag orbits or pans the camera (camera.eye,
// camera.target) or moves a light (lights.N.position, lights.N.direction), the wheel dollies, a
// drag on a divider moves it, and a click without a drag asks the probe. What a gesture does is
// returned as overrides, applied by the App to its document as a script's `set` is: one kind of
// edit, whichever hand made it.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <imgui.h>

#include <shadelab/scene.h>
#include <shadelab/scene_document.h>

#include "scene_panels.h"  // SceneEdits

namespace shadelab::view {

class Panes;

/// What one frame's input did.
struct ViewGesture {
    SceneEdits edits;  ///< in order
    std::optional<std::pair<int, int>> click;  ///< a click without a drag, at this view pixel
    std::optional<std::size_t> light;          ///< the light whose marker was grabbed (selected in the panel)
};

class ViewInput {
public:
    /// The view's rectangle in the window.
    struct Rect {
        float x, y, w, h;
    };
    /// Window position of a world point as pane `pane` shows it; false behind the eye.
    using Project = std::function<bool(Vec3 point, ImVec2& at, std::size_t pane)>;

    /// Reads ImGui's mouse for this frame. `camera` is the document's camera object (null:
    /// none given), `markers` whether light markers are shown (and can be grabbed).
    ViewGesture handle(const Scene& scene, const SceneDocument::Json* camera, Rect view, Panes& panes, bool markers, const Project& project);
    /// A drag is going on (the frame after it ends, not).
    bool dragging() const { return drag_ != Drag::None; }
    /// The wheel turned within the last 300 ms.
    bool wheeling() const { return std::chrono::steady_clock::now() - lastWheel_ < std::chrono::milliseconds(300); }

private:
    enum class Drag { None, Orbit, Pan, Light, Divider } drag_ = Drag::None;
    std::size_t dragIndex_ = 0;
    ImVec2 pressAt_{0, 0};
    bool pressMoved_ = false;
    std::chrono::steady_clock::time_point lastWheel_{};
};

}  // namespace shadelab::view
