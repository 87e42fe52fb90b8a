// shadelab/raster.h — the CPU rasterizer's building blocks: clipping, triangle setup, and
// coverage. Exposed so tests can check coverage and interpolation directly.
//
// Window space: x right, y down (row 0 is the top row), pixel (x, y) sampled at its centre
// (x + ½, y + ½). Vertices are snapped to 1/256 pixel; edge functions are exact 64-bit
// integers, so coverage does not depend on evaluation order, tiling or thread. The top-left
// fill rule decides pixels whose centre lies exactly on an edge. Front faces are
// counter-clockwise in NDC (as glFrontFace(GL_CCW)).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include <shadelab/math.h>

namespace shadelab::raster {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kSubpixelOne = 1 << kSubpixelBits;

/// A clip-space vertex and its weights with respect to the original triangle's three
/// vertices (so attributes of clipped vertices are interpolated from the originals).
struct ClipVertex {
    Vec4 clip;
    Vec3 bary;
};

/// Enough room for a triangle clipped by 6 planes.
inline constexpr int kMaxClipVertices = 9;

/// Clips a triangle against near (z ≥ −w), far (z ≤ w) and the guard-band planes
/// |x|, |y| ≤ guard·w. Returns the number of polygon vertices written (0, or 3 to 9).
int clipTriangle(const std::array<Vec4, 3>& v, float guard, std::array<ClipVertex, kMaxClipVertices>& out);

/// The guard-band factor for an image: keeps window coordinates within ±2^20 pixels, so edge
/// functions fit in 64 bits.
float guardBand(int width, int height);

/// A triangle ready for rasterization.
struct ScreenTriangle {
    std::int64_t A[3], B[3], C[3];  ///< edge k (opposite vertex k): E_k = A·X + B·Y + C, X, Y in 1/256 px
    std::int64_t bias[3];           ///< 0 for top-left edges, −1 otherwise (covered iff E + bias ≥ 0)
    std::int64_t area2;             ///< twice the signed area, > 0 (vertices reordered if needed)
    float z[3];                     ///< window depth in [0, 1] (affine in screen space)
    float invW[3];                  ///< 1/w_clip, for perspective correction
    Vec3 bary[3];                   ///< each vertex's weights on the original triangle
    int minX, minY, maxX, maxY;     ///< inclusive pixel bounds, clamped to the viewport
    std::uint32_t id = 0;           ///< the original triangle's index
    bool frontFacing = true;
};

enum class Cull { None, Back };

/// Sets up a (clipped) triangle. Returns false when it is degenerate, culled, or covers no
/// pixel centre of the viewport.
bool setupTriangle(const std::array<ClipVertex, 3>& v, int width, int height, Cull cull,
                   std::uint32_t id, ScreenTriangle& out);

/// Calls f(x, y, E0, E1, E2) for every covered pixel centre in the triangle's bounds ∩
/// [x0, x1] × [y0, y1] (inclusive), in row-major order.
template <class F>
void forEachCoveredPixel(const ScreenTriangle& t, int x0, int y0, int x1, int y1, F&& f) {
    x0 = std::max(x0, t.minX);
    y0 = std::max(y0, t.minY);
    x1 = std::min(x1, t.maxX);
    y1 = std::min(y1, t.maxY);
    if (x0 > x1 || y0 > y1) return;
    const std::int64_t px0 = x0 * kSubpixelOne + kSubpixelOne / 2;  // pixel centres
    const std::int64_t py0 = y0 * kSubpixelOne + kSubpixelOne / 2;
    std::int64_t row[3], step[3];
    for (int k = 0; k < 3; ++k) {
        row[k] = t.A[k] * px0 + t.B[k] * py0 + t.C[k] + t.bias[k];  // bias folds in the fill rule
        step[k] = t.A[k] * kSubpixelOne;
    }
    for (int y = y0; y <= y1; ++y) {
        std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
        for (int x = x0; x <= x1; ++x) {
            if ((e0 | e1 | e2) >= 0)  // all three non-negative: inside
                f(x, y, e0 - t.bias[0], e1 - t.bias[1], e2 - t.bias[2]);
            e0 += step[0];
            e1 += step[1];
            e2 += step[2];
        }
        for (int k = 0; k < 3; ++k) row[k] += t.B[k] * kSubpixelOne;
    }
}

/// Screen-space (affine) weights of a pixel from its edge values.
inline Vec3 screenWeights(const ScreenTriangle& t, std::int64_t e0, std::int64_t e1, std::int64_t e2) {
    const double inv = 1.0 / static_cast<double>(t.area2);
    return {static_cast<float>(static_cast<double>(e0) * inv),
            static_cast<float>(static_cast<double>(e1) * inv),
            static_cast<float>(static_cast<double>(e2) * inv)};
}

/// Window depth at a pixel: z is affine in screen space.
inline float interpolateDepth(const ScreenTriangle& t, Vec3 l) {
    return l.x * t.z[0] + l.y * t.z[1] + l.z * t.z[2];
}

/// Perspective-correct weights on the original triangle: Σ l_k·B_k/w_k / Σ l_k/w_k.
inline Vec3 perspectiveWeights(const ScreenTriangle& t, Vec3 l) {
    const float q0 = l.x * t.invW[0], q1 = l.y * t.invW[1], q2 = l.z * t.invW[2];
    const float inv = 1.0f / (q0 + q1 + q2);
    return (q0 * t.bary[0] + q1 * t.bary[1] + q2 * t.bary[2]) * inv;
}

}  // namespace shadelab::raster
