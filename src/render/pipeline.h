// The pieces of the CPU renderer that the probe reuses, so that it explains the same
// arithmetic that coloured the pixel: triangle setup, the visibility rule, and the point and
// normal each shading mode lights.
#pragma once

#include <optional>
#include <vector>

#include <shadelab/raster.h>

#include "render/prepared.h"

namespace shadelab::detail {

/// Geometry stage: clip-space transform, clipping, setup; output in triangle order.
std::vector<raster::ScreenTriangle> setupTriangles(const PreparedScene& s, int threads);

/// The depth test ("less"; fragments behind the near plane never pass).
inline bool depthPasses(float z, float current) { return z < current && z >= 0.0f; }

/// The triangle visible at pixel (x, y) and its perspective-correct weights on the original
/// triangle, found by the same coverage, depth and order rules as the tiled renderer.
struct PixelHit {
    std::uint32_t index;  ///< into the set-up triangles
    Vec3 weights;
};
std::optional<PixelHit> visibleAt(const std::vector<raster::ScreenTriangle>& tris, int x, int y);

/// The perspective-correct weights of pixel (x, y) inside triangle t.
Vec3 pixelWeights(const raster::ScreenTriangle& t, int x, int y);

/// Whether the back colour / flipped normal applies (two-sided lighting on a back face).
inline int sideOf(const PreparedScene& s, const raster::ScreenTriangle& t) {
    return (s.twoSided && !t.frontFacing) ? 1 : 0;
}

/// Phong shading: the interpolated position and renormalized normal (flipped for a lit back
/// face) and V, at weights b of triangle t.
SurfacePoint phongSurface(const PreparedScene& s, const raster::ScreenTriangle& t, Vec3 b);

/// Flat shading: the point and normal a face is lit at (centroid and face normal, or the
/// face's last vertex); `side` 1 flips the normal.
SurfacePoint flatSurface(const PreparedScene& s, std::uint32_t face, int side);

/// Gouraud shading: vertex v's point and normal; `side` 1 flips the normal.
SurfacePoint vertexSurface(const PreparedScene& s, std::uint32_t v, int side);

}  // namespace shadelab::detail
