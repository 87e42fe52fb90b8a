#include <shadelab/camera.h>
#include <shadelab/scene.h>

#include <glm/gtc/matrix_transform.hpp>

namespace shadelab {

Mat4 viewMatrix(const Camera& c) { return glm::lookAtRH(c.eye, c.target, c.up); }

Mat4 projectionMatrix(const Camera& c, float aspect) {
    return glm::perspectiveRH_NO(glm::radians(c.fovY), aspect, c.nearPlane, c.farPlane);
}

Vec3 backwardAxis(const Camera& c) { return glm::normalize(c.eye - c.target); }

Mat4 modelMatrix(const Transform& t) {
    Mat4 m = glm::translate(Mat4(1.0f), t.translate);
    m = glm::rotate(m, glm::radians(t.rotate.z), Vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotate.y), Vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotate.x), Vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

}  // namespace shadelab
