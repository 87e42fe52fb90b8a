// The body of raster::setupTriangle, inline for the renderer's triangle stage (src/render/
// frame.cpp), which sets up millions of triangles a second; raster::setupTriangle is this.
#pragma once

#include <cstdlib>

#include <shadelab/raster.h>

namespace shadelab::raster {

// The largest |A| + |B| for which a 4×4 block's lane offsets, 256·(3|A| + 3|B|), stay below
// 2^30, so that the SIMD coverage test can work in 32-bit lanes.
inline constexpr std::int64_t kMaxBlockEdge = ((std::int64_t{1} << 30) - 1) / (3 * kSubpixelOne);

[[gnu::always_inline]] inline bool setupTriangleInline(const ProjectedVertex (&pv)[3], const Vec3 (&bary)[3], int width, int height, Cull cull,
                                ScreenTriangle& t, Planes planes) {
    // Twice the signed area in window space (y down). A triangle that is counter-clockwise in
    // NDC (y up) is clockwise here, so front faces have a negative area.
    const std::int64_t X0 = pv[0].X, Y0 = pv[0].Y;
    std::int64_t area2 = (pv[1].X - X0) * (pv[2].Y - Y0) - (pv[2].X - X0) * (pv[1].Y - Y0);
    if (area2 == 0) return false;
    const bool front = area2 < 0;
    if (cull == Cull::Back && !front) return false;
    // Make the area positive: take the vertices as 0, 2, 1.
    const int order[3] = {0, front ? 2 : 1, front ? 1 : 2};
    if (front) area2 = -area2;
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = pv[order[k]].X;
        y[k] = pv[order[k]].Y;
    }

    // Pixel x is a candidate when its centre x·256 + 128 lies in [min x, max x]:
    // ⌈(min − 128)/256⌉ ≤ x ≤ ⌊(max − 128)/256⌋ (arithmetic shifts are floor divisions).
    const std::int64_t half = kSubpixelOne / 2;
    const std::int64_t x0 = std::max<std::int64_t>(0, -((half - std::min({x[0], x[1], x[2]})) >> kSubpixelBits));
    const std::int64_t x1 = std::min<std::int64_t>(width - 1, (std::max({x[0], x[1], x[2]}) - half) >> kSubpixelBits);
    if (x0 > x1) return false;
    const std::int64_t y0 = std::max<std::int64_t>(0, -((half - std::min({y[0], y[1], y[2]})) >> kSubpixelBits));
    const std::int64_t y1 = std::min<std::int64_t>(height - 1, (std::max({y[0], y[1], y[2]}) - half) >> kSubpixelBits);
    if (y0 > y1) return false;
    t.minX = static_cast<std::int16_t>(x0);
    t.maxX = static_cast<std::int16_t>(x1);
    t.minY = static_cast<std::int16_t>(y0);
    t.maxY = static_cast<std::int16_t>(y1);

    const std::int64_t cx = x0 * kSubpixelOne + half, cy = y0 * kSubpixelOne + half;  // centre of (minX, minY)
    t.flags = front ? ScreenTriangle::kFront : 0;
    for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;  // edge a→b is opposite vertex k
        const std::int64_t A = y[a] - y[b], B = x[b] - x[a], C = x[a] * y[b] - y[a] * x[b];
        // Top-left rule (y down, positive area): a top edge is horizontal with the triangle
        // below it (dy = 0, dx > 0); a left edge goes up (dy < 0). Pixels on other edges are
        // left to the neighbouring triangle.
        const std::int64_t dx = x[b] - x[a], dy = y[b] - y[a];
        const bool topLeft = (dy == 0 && dx > 0) || dy < 0;
        t.A[k] = static_cast<std::int32_t>(A);
        t.B[k] = static_cast<std::int32_t>(B);
        t.E0[k] = A * cx + B * cy + C + (topLeft ? 0 : -1);
        if (std::llabs(A) + std::llabs(B) > kMaxBlockEdge) t.flags |= ScreenTriangle::kHuge;
    }
    // Small bounds (most triangles of a dense mesh): test their few pixel centres now, and drop
    // the triangle if it covers none.
    if (x1 - x0 <= 1 && y1 - y0 <= 1) {
        bool any = false;
        for (std::int64_t j = 0; j <= y1 - y0 && !any; ++j)
            for (std::int64_t i = 0; i <= x1 - x0 && !any; ++i) {
                std::int64_t e = 0;
                for (int k = 0; k < 3; ++k) e |= t.E0[k] + std::int64_t{t.A[k]} * kSubpixelOne * i + std::int64_t{t.B[k]} * kSubpixelOne * j;
                any = e >= 0;
            }
        if (!any) return false;
    }

    // Plane equations, in double from the exact integer positions, stored in float. For an
    // attribute with values f_k at the vertices, per 1/256 px:
    //   ∂f/∂X = ((f1−f0)(y2−y0) − (f2−f0)(y1−y0)) / area2,  ∂f/∂Y = ((f2−f0)(x1−x0) − (f1−f0)(x2−x0)) / area2.
    const double dx1 = static_cast<double>(x[1] - x[0]), dy1 = static_cast<double>(y[1] - y[0]);
    const double dx2 = static_cast<double>(x[2] - x[0]), dy2 = static_cast<double>(y[2] - y[0]);
    const double inv = 1.0 / static_cast<double>(area2);
    const double ox = static_cast<double>(cx - x[0]), oy = static_cast<double>(cy - y[0]);
    auto plane = [&](double f0, double f1, double f2) {
        const double df1 = f1 - f0, df2 = f2 - f0;
        const double a = (df1 * dy2 - df2 * dy1) * inv, b = (df2 * dx1 - df1 * dx2) * inv;
        return Plane{static_cast<float>(f0 + a * ox + b * oy), static_cast<float>(a * kSubpixelOne),
                     static_cast<float>(b * kSubpixelOne)};
    };
    const ProjectedVertex &p0 = pv[order[0]], &p1 = pv[order[1]], &p2 = pv[order[2]];
    const Vec3 &w0 = bary[order[0]], &w1 = bary[order[1]], &w2 = bary[order[2]];
    t.z = plane(p0.z, p1.z, p2.z);
    if (planes == Planes::Depth) {
        t.q = t.u = t.v = Plane{0.0f, 0.0f, 0.0f};  // the same bits on every path
        return true;
    }
    t.q = plane(p0.invW, p1.invW, p2.invW);
    t.u = plane(double(w0.y) * p0.invW, double(w1.y) * p1.invW, double(w2.y) * p2.invW);
    t.v = plane(double(w0.z) * p0.invW, double(w1.z) * p1.invW, double(w2.z) * p2.invW);
    return true;
}

}  // namespace shadelab::raster
