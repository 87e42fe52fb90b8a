#include <shadelab/camera.h>

#include <glm/gtc/matrix_transform.hpp>

namespace shadelab {

Mat4 viewMatrix(const Camera& c) { return glm::lookAtRH(c.eye, c.target, c.up); }

Mat4 projectionMatrix(const Camera& c, float aspect) {
    return glm::perspectiveRH_NO(glm::radians(c.fovY), aspect, c.nearPlane, c.farPlane);
}

Vec3 backwardAxis(const Camera& c) { return glm::normalize(c.eye - c.target); }

}  // namespace shadelab
