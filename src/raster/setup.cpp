// Triangle setup: culling, fill-rule biases, edge functions at the bounding box, and the plane
// equations of depth and of the perspective-correct weights.
#include <shadelab/raster.h>

#include "raster/setup_impl.h"

#include <cmath>
#include <cstdlib>

namespace shadelab::raster {

bool setupTriangle(const ProjectedVertex (&pv)[3], const Vec3 (&bary)[3], int width, int height, Cull cull,
                   ScreenTriangle& t, Planes planes) {
    return setupTriangleInline(pv, bary, width, height, cull, t, planes);
}

bool setupTriangle(const std::array<ClipVertex, 3>& v, int width, int height, Cull cull, ScreenTriangle& out,
                   Planes planes) {
    // A clipped vertex lies in front of the near plane and inside the guard band; one that does
    // not (rounding at the edge of float's range) is not snapped: its triangle is not drawn.
    const float guard = guardBand(width, height);
    for (const ClipVertex& c : v)
        if (!(c.clip.w > 0.0f) || !(std::abs(c.clip.x) <= 1.001f * guard * c.clip.w) || !(std::abs(c.clip.y) <= 1.001f * guard * c.clip.w) ||
            !std::isfinite(c.clip.z))
            return false;
    const ProjectedVertex pv[3] = {projectVertex(v[0].clip, width, height), projectVertex(v[1].clip, width, height),
                                   projectVertex(v[2].clip, width, height)};
    const Vec3 bary[3] = {v[0].bary, v[1].bary, v[2].bary};
    return setupTriangle(pv, bary, width, height, cull, out, planes);
}

float planeAt(const Plane& p, const ScreenTriangle& t, int x, int y) {
    const float fx = static_cast<float>(x - t.minX), fy = static_cast<float>(y - t.minY);
    return p.c + p.dx * fx + p.dy * fy;
}

float depthAt(const ScreenTriangle& t, int x, int y) { return planeAt(t.z, t, x, y); }

Vec3 pixelWeights(const ScreenTriangle& t, int x, int y) {
    const float r = 1.0f / planeAt(t.q, t, x, y);
    const float b1 = planeAt(t.u, t, x, y) * r, b2 = planeAt(t.v, t, x, y) * r;
    return {(1.0f - b1) - b2, b1, b2};
}

}  // namespace shadelab::raster
