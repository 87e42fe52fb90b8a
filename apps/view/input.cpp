#include "input.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>

#include <glm/gtc/matrix_transform.hpp>

#include <fmt/format.h>

#include "panes.h"

namespace shadelab::view {

namespace {

using Json = SceneDocument::Json;

// Where a light's marker is drawn: at its position, or a directional light's half-way from the
// target towards it.
Vec3 markerOf(const Light& light, const Camera& cam) {
    const float dist = glm::length(cam.target - cam.eye);
    return std::visit(
        [&](const auto& l) -> Vec3 {
            using T = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<T, DirectionalLight>) return cam.target - glm::normalize(l.direction) * (0.5f * dist);
            else return l.position;
        },
        light);
}

}  // namespace

ViewGesture ViewInput::handle(const Scene& scene, const Json* camera, Rect view, Panes& panes, bool markers, const Project& project) {
    ViewGesture out;
    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 m = io.MousePos;
    const bool inView = m.x >= view.x && m.x < view.x + view.w && m.y >= view.y && m.y < view.y + view.h;
    const Camera& cam = scene.camera;
    const Vec3 forward = glm::normalize(cam.target - cam.eye);
    const Vec3 right = glm::normalize(glm::cross(forward, cam.up));
    const Vec3 up = glm::cross(right, forward);
    const float dist = glm::length(cam.target - cam.eye);
    const float pixelSize = 2.0f * std::tan(glm::radians(cam.fovY) * 0.5f) / view.h;  // at distance 1

    auto setCamera = [&](Vec3 eye, Vec3 target) {
        Json c = camera ? *camera : Json::object();
        c["eye"] = vec3Json(eye);
        c["target"] = vec3Json(target);
        out.edits.set("camera", std::move(c));
    };

    std::vector<float>& dividers = panes.dividers();
    if (drag_ == Drag::None && inView && !io.WantCaptureMouse) {
        if (io.MouseWheel != 0.0f) {
            const float k = std::pow(0.88f, io.MouseWheel);
            setCamera(cam.target - forward * (dist * k), cam.target);
            lastWheel_ = std::chrono::steady_clock::now();
        }
        for (int button = 0; button < 3; ++button) {
            if (!ImGui::IsMouseClicked(button)) continue;
            pressAt_ = m;
            pressMoved_ = false;
            drag_ = button == 0 ? Drag::Orbit : Drag::Pan;
            if (button != 0) continue;
            // A divider, or a light marker, under the mouse takes the drag.
            for (std::size_t d = 0; d < dividers.size(); ++d)
                if (std::abs(m.x - (view.x + dividers[d] * view.w)) < 5.0f) {
                    drag_ = Drag::Divider;
                    dragIndex_ = d;
                }
            if (markers && drag_ == Drag::Orbit)
                for (std::size_t i = 0; i < scene.lights.size(); ++i) {
                    ImVec2 s;
                    const std::size_t pane = panes.at(static_cast<int>(m.x - view.x), static_cast<int>(view.w));
                    if (project(markerOf(scene.lights[i], cam), s, pane) && std::hypot(s.x - m.x, s.y - m.y) < 9.0f) {
                        drag_ = Drag::Light;
                        dragIndex_ = i;
                        out.light = i;
                    }
                }
        }
    }
    if (drag_ == Drag::None) return out;
    const bool down = ImGui::IsMouseDown(0) || ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2);
    const ImVec2 d = io.MouseDelta;
    if (std::hypot(m.x - pressAt_.x, m.y - pressAt_.y) > 3.0f) pressMoved_ = true;
    if (pressMoved_ && (d.x != 0.0f || d.y != 0.0f)) {
        switch (drag_) {
            case Drag::Orbit: {
                const Vec3 worldUp = glm::normalize(cam.up);
                Vec3 offset = cam.eye - cam.target;
                offset = glm::rotate(Mat4(1.0f), -d.x * 0.008f, worldUp) * Vec4(offset, 0.0f);
                const Vec3 r = glm::normalize(glm::cross(worldUp, offset));
                const Vec3 pitched = glm::rotate(Mat4(1.0f), -d.y * 0.008f, r) * Vec4(offset, 0.0f);
                if (glm::length(glm::cross(glm::normalize(pitched), worldUp)) > 0.02f) offset = pitched;  // not over the pole
                setCamera(cam.target + offset, cam.target);
                break;
            }
            case Drag::Pan: {
                const Vec3 move = (-d.x * right + d.y * up) * (pixelSize * dist);
                setCamera(cam.eye + move, cam.target + move);
                break;
            }
            case Drag::Divider: {
                const std::size_t k = dragIndex_;
                const float lo = k > 0 ? dividers[k - 1] + 0.02f : 0.02f, hi = k + 1 < dividers.size() ? dividers[k + 1] - 0.02f : 0.98f;
                dividers[k] = std::clamp((m.x - view.x) / view.w, lo, hi);
                break;
            }
            case Drag::Light: {
                const std::size_t i = dragIndex_;
                if (i >= scene.lights.size()) break;
                const std::string base = fmt::format("lights.{}", i);
                std::visit(
                    [&](const auto& l) {
                        using T = std::decay_t<decltype(l)>;
                        if constexpr (std::is_same_v<T, DirectionalLight>) {
                            const Vec3 at = markerOf(scene.lights[i], cam);
                            const Vec3 moved = at + (d.x * right - d.y * up) * (pixelSize * glm::dot(at - cam.eye, forward));
                            out.edits.set(base + ".direction", vec3Json(glm::normalize(cam.target - moved)));
                        } else {
                            const float depth = std::max(glm::dot(l.position - cam.eye, forward), 0.01f);
                            out.edits.set(base + ".position", vec3Json(l.position + (d.x * right - d.y * up) * (pixelSize * depth)));
                        }
                    },
                    scene.lights[i]);
                break;
            }
            case Drag::None: break;
        }
    }
    if (!down) {
        if (!pressMoved_ && drag_ == Drag::Orbit && inView)
            out.click = std::pair<int, int>(static_cast<int>(m.x - view.x), static_cast<int>(m.y - view.y));
        drag_ = Drag::None;
    }
    return out;
}

}  // namespace shadelab::view
