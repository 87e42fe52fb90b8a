#include <shadelab/camera.h>
#include <shadelab/scene.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace shadelab {

Mat4 viewMatrix(const Camera& c) { return glm::lookAtRH(c.eye, c.target, c.up); }

Mat4 projectionMatrix(const Camera& c, float aspect) {
    return glm::perspectiveRH_NO(glm::radians(c.fovY), aspect, c.nearPlane, c.farPlane);
}

Vec3 backwardAxis(const Camera& c) { return glm::normalize(c.eye - c.target); }

Mat4 modelMatrix(const Transform& t) {
    if (t.matrix) return *t.matrix;
    Mat4 m = glm::translate(Mat4(1.0f), t.translate);
    if (t.quaternion) {
        const Vec4& q = *t.quaternion;
        m = m * glm::mat4_cast(glm::normalize(glm::quat(q.w, q.x, q.y, q.z)));
    } else {
        m = glm::rotate(m, glm::radians(t.rotate.z), Vec3(0, 0, 1));
        m = glm::rotate(m, glm::radians(t.rotate.y), Vec3(0, 1, 0));
        m = glm::rotate(m, glm::radians(t.rotate.x), Vec3(1, 0, 0));
    }
    return glm::scale(m, t.scale);
}

Bounds objectBounds(const Object& o) {
    Bounds b;
    const Mat4 m = modelMatrix(o.transform);
    for (const Vec3& p : o.mesh.positions) {
        const Vec3 w = Vec3(m * Vec4(p, 1.0f));
        b.lo = glm::min(b.lo, w);
        b.hi = glm::max(b.hi, w);
    }
    return b;
}

Bounds worldBounds(const std::vector<Object>& objects) {
    Bounds b;
    for (const Object& o : objects) {
        const Bounds ob = objectBounds(o);
        b.lo = glm::min(b.lo, ob.lo);
        b.hi = glm::max(b.hi, ob.hi);
    }
    return b;
}

void frameObjects(Scene& scene) {
    const Bounds b = worldBounds(scene.objects);
    if (b.empty()) return;  // no vertices
    const Vec3 centre = 0.5f * (b.lo + b.hi);
    float radius = 0.0f;
    for (const Object& o : scene.objects) {
        const Mat4 m = modelMatrix(o.transform);
        for (const Vec3& p : o.mesh.positions) radius = std::max(radius, glm::length(Vec3(m * Vec4(p, 1.0f)) - centre));
    }
    radius = std::max(radius, 1e-6f);
    Camera& c = scene.camera;
    const Vec3 dir = glm::normalize(c.target - c.eye);
    const float aspect = static_cast<float>(scene.image.width) / static_cast<float>(scene.image.height);
    const float halfY = glm::radians(c.fovY) * 0.5f;
    const float halfX = std::atan(std::tan(halfY) * aspect);
    const float distance = 1.05f * radius / std::sin(std::min(halfX, halfY));
    c.target = centre;
    c.eye = centre - dir * distance;
    c.nearPlane = std::max(distance - 1.05f * radius, distance * 1e-3f);
    c.farPlane = distance + 1.05f * radius;
}

}  // namespace shadelab
