// shadelab/raster.h — the CPU rasterizer's building blocks: clipping, projection, triangle
// setup, and what a set-up triangle says about one pixel (coverage, depth, weights). The tiled
// renderer, its SIMD kernels and the probe all use these, so a pixel's coverage and depth are
// the same integers and floats on every path.
//
// Window space: x right, y down (row 0 is the top row), pixel (x, y) sampled at its centre
// (x + ½, y + ½). Vertices are snapped to 1/256 pixel; edge functions are exact integers, so
// coverage does not depend on evaluation order, tiling, thread or SIMD width. The top-left fill
// rule decides pixels whose centre lies exactly on an edge. Front faces are counter-clockwise in
// NDC (as glFrontFace(GL_CCW)). Depth and the perspective-correct weights come from plane
// equations set up once per triangle and evaluated in float, in one fixed order, with no fused
// multiply-add (the library is built with -ffp-contract=off), so every path gets the same bits.
// (The few inline functions below that do float arithmetic are meant for the library's own
// translation units; code built with contraction on may round them differently.)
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

/// The guard-band factor for an image: keeps window coordinates within ±2^20 pixels, so edge
/// functions fit in 64 bits and snapped coordinates in 32.
float guardBand(int width, int height);

/// Bit p is set when the clip-space vertex is outside plane p: 0 near (z ≥ −w), 1 far
/// (z ≤ w), 2–5 the guard band |x|, |y| ≤ guard·w (right, left, top, bottom). 0: inside all.
inline unsigned outcode(const Vec4& c, float guard) {
    const float gw = guard * c.w;
    return (c.z + c.w < 0.0f ? 1u : 0u) | (c.w - c.z < 0.0f ? 2u : 0u) | (gw - c.x < 0.0f ? 4u : 0u) |
           (gw + c.x < 0.0f ? 8u : 0u) | (gw - c.y < 0.0f ? 16u : 0u) | (gw + c.y < 0.0f ? 32u : 0u);
}

/// Clips a triangle against the six planes of `outcode`. Returns the number of polygon
/// vertices written (0, or 3 to 9).
int clipTriangle(const std::array<Vec4, 3>& v, float guard, std::array<ClipVertex, kMaxClipVertices>& out);
/// The same, the planes tested and the crossing points computed in double from `exact` (the
/// vertices' clip coordinates computed in double); the vertices that stay are written as `v`
/// gives them.
int clipTriangle(const std::array<Vec4, 3>& v, const std::array<glm::dvec4, 3>& exact, float guard,
                 std::array<ClipVertex, kMaxClipVertices>& out);

/// A vertex in window space: snapped position in 1/256 px, depth in [0, 1], 1/w_clip.
struct ProjectedVertex {
    std::int32_t X = 0, Y = 0;
    float z = 0.0f, invW = 0.0f;
};

/// Viewport transform and snapping of a vertex with outcode 0:
/// x_w = (x_ndc + 1)/2·W, y_w = (1 − y_ndc)/2·H (row 0 at the top), z_w = (z_ndc + 1)/2,
/// snapped to 1/256 px rounding half away from zero.
inline ProjectedVertex projectVertex(const Vec4& c, int width, int height) {
    auto snap = [](double v) { return static_cast<std::int32_t>(v < 0.0 ? v - 0.5 : v + 0.5); };
    ProjectedVertex p;
    p.invW = 1.0f / c.w;  // w > 0: the vertex is in front of the near plane
    const float xn = c.x * p.invW, yn = c.y * p.invW, zn = c.z * p.invW;
    const double xw = (static_cast<double>(xn) + 1.0) * 0.5 * width;
    const double yw = (1.0 - static_cast<double>(yn)) * 0.5 * height;
    p.X = snap(xw * static_cast<double>(kSubpixelOne));
    p.Y = snap(yw * static_cast<double>(kSubpixelOne));
    p.z = (zn + 1.0f) * 0.5f;
    return p;
}

/// An attribute that is affine in screen space: its value at pixel (minX + fx, minY + fy) is
/// (c + dx·fx) + dy·fy, in float, in that order.
struct Plane {
    float c = 0.0f, dx = 0.0f, dy = 0.0f;
};

/// A triangle ready for rasterization (128 bytes).
struct ScreenTriangle {
    static constexpr std::uint8_t kFront = 1;  ///< counter-clockwise in NDC
    static constexpr std::uint8_t kHuge = 2;   ///< an edge spans ≥ 5461 px: 32-bit block offsets would overflow

    std::int32_t A[3], B[3];  ///< edge k: E_k = A_k·X + B_k·Y + C_k (X, Y in 1/256 px); k is opposite vertex k
    std::int64_t E0[3];       ///< E_k + bias_k at the centre of pixel (minX, minY): covered iff every E_k + bias_k ≥ 0
    std::int16_t minX, minY, maxX, maxY;  ///< inclusive pixel bounds, clamped to the viewport
    Plane z;                  ///< window depth (affine in screen space)
    Plane q, u, v;            ///< 1/w, b1/w, b2/w: the perspective-correct weights are b1 = u/q, b2 = v/q
    std::uint32_t vertex[3] = {0, 0, 0};  ///< the original triangle's vertices (for the renderer: global indices)
    std::uint32_t face = 0, object = 0;   ///< set by the renderer
    std::uint8_t flags = 0;

    bool frontFacing() const { return flags & kFront; }
};

enum class Cull { None, Back };

/// What setup computes: the depth plane always, the planes of the perspective-correct weights
/// (q, u, v) only when attributes are interpolated (not for flat shading).
enum class Planes { Depth, DepthAndWeights };

/// Sets up a triangle from three projected vertices with their weights on the original
/// triangle. Returns false when it is degenerate, culled, or covers no pixel centre of the
/// viewport (exactly: a triangle whose bounds hold at most 2 × 2 pixel centres is tested at
/// each). `vertex`, `face` and `object` are left for the caller.
bool setupTriangle(const ProjectedVertex (&v)[3], const Vec3 (&bary)[3], int width, int height, Cull cull,
                   ScreenTriangle& out, Planes planes = Planes::DepthAndWeights);

/// The same for a (clipped) triangle in clip space: projects its vertices, then sets it up.
bool setupTriangle(const std::array<ClipVertex, 3>& v, int width, int height, Cull cull, ScreenTriangle& out,
                   Planes planes = Planes::DepthAndWeights);

/// E_k + bias_k at the centre of pixel (x, y), exactly.
inline std::int64_t biasedEdge(const ScreenTriangle& t, int k, int x, int y) {
    return t.E0[k] + std::int64_t{t.A[k]} * kSubpixelOne * (x - t.minX) + std::int64_t{t.B[k]} * kSubpixelOne * (y - t.minY);
}

/// Whether the centre of pixel (x, y) is inside the triangle (fill rule included).
inline bool covers(const ScreenTriangle& t, int x, int y) {
    if (x < t.minX || x > t.maxX || y < t.minY || y > t.maxY) return false;
    return (biasedEdge(t, 0, x, y) | biasedEdge(t, 1, x, y) | biasedEdge(t, 2, x, y)) >= 0;
}

/// Calls f(x, y) for every covered pixel centre in the triangle's bounds ∩ [x0, x1] × [y0, y1]
/// (inclusive), in row-major order.
template <class F>
void forEachCoveredPixel(const ScreenTriangle& t, int x0, int y0, int x1, int y1, F&& f) {
    x0 = std::max(x0, int{t.minX});
    y0 = std::max(y0, int{t.minY});
    x1 = std::min(x1, int{t.maxX});
    y1 = std::min(y1, int{t.maxY});
    if (x0 > x1 || y0 > y1) return;
    std::int64_t row[3], step[3];
    for (int k = 0; k < 3; ++k) {
        row[k] = biasedEdge(t, k, x0, y0);
        step[k] = std::int64_t{t.A[k]} * kSubpixelOne;
    }
    for (int y = y0; y <= y1; ++y) {
        std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
        for (int x = x0; x <= x1; ++x) {
            if ((e0 | e1 | e2) >= 0) f(x, y);  // all three non-negative: inside
            e0 += step[0];
            e1 += step[1];
            e2 += step[2];
        }
        for (int k = 0; k < 3; ++k) row[k] += std::int64_t{t.B[k]} * kSubpixelOne;
    }
}

/// A plane's value at pixel (x, y): (c + dx·fx) + dy·fy with fx = x − minX, fy = y − minY.
float planeAt(const Plane& p, const ScreenTriangle& t, int x, int y);

/// Window depth at the centre of pixel (x, y).
float depthAt(const ScreenTriangle& t, int x, int y);

/// The perspective-correct weights on the original triangle at pixel (x, y):
/// r = 1/q, b1 = u·r, b2 = v·r, b0 = (1 − b1) − b2.
Vec3 pixelWeights(const ScreenTriangle& t, int x, int y);

/// The depth test ("less"; fragments in front of the near plane's z = 0 never pass).
inline bool depthPasses(float z, float current) { return z < current && z >= 0.0f; }

}  // namespace shadelab::raster
