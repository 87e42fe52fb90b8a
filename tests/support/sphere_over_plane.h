// The shadow tests' scene: a unit sphere (64 × 32) centred 2 above the xz-plane, and the closed
// form they check against — a point is in the sphere's shadow from a light when the segment
// between them passes within the radius of the centre.
#pragma once

#include <shadelab/scene.h>
#include <shadelab/shapes.h>

namespace shadelab::test {

/// The plane (`planeSize` wide, `planeSubdivisions` a side), then the sphere.
inline Scene sphereOverPlane(float planeSize, int planeSubdivisions) {
    Scene s;
    Object plane;
    plane.shape = "plane";
    plane.mesh = makePlane(planeSize, planeSubdivisions);
    s.objects.push_back(plane);
    Object ball;
    ball.shape = "sphere";
    ball.mesh = makeSphere(1.0f, 64, 32);
    ball.transform.translate = {0, 2, 0};
    s.objects.push_back(ball);
    return s;
}

/// Distance from c to the segment [a, b].
inline float distanceToSegment(Vec3 c, Vec3 a, Vec3 b) {
    const Vec3 ab = b - a;
    const float t = glm::clamp(glm::dot(c - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    return glm::length(a + t * ab - c);
}

}  // namespace shadelab::test
