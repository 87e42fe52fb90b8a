// shadelab/camera.h — the viewing transform, as gluLookAt and gluPerspective define it.
//
// Right-handed world, y up; eye space looks down -z; clip space and NDC as in OpenGL
// (NDC cube [-1, 1]³, depth mapped to [0, 1] in window space). `fovY` is the vertical field
// of view in degrees; the aspect ratio is width / height.
#pragma once

#include <shadelab/math.h>

namespace shadelab {

struct Camera {
    Vec3 eye{0.0f, 0.0f, 5.0f};
    Vec3 target{0.0f, 0.0f, 0.0f};
    Vec3 up{0.0f, 1.0f, 0.0f};
    float fovY = 45.0f;
    float nearPlane = 0.1f;
    float farPlane = 100.0f;
};

Mat4 viewMatrix(const Camera& c);
Mat4 projectionMatrix(const Camera& c, float aspect);
/// The camera's backward axis, normalize(eye − target): V everywhere for an infinite viewer.
Vec3 backwardAxis(const Camera& c);

}  // namespace shadelab
