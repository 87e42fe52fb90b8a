// Triangle setup: viewport transform, snapping, edge functions, culling, fill-rule biases.
#include <shadelab/raster.h>

#include <cmath>

namespace shadelab::raster {

namespace {

// ⌈a / b⌉ and ⌊a / b⌋ for b > 0, any sign of a.
std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }

}  // namespace

bool setupTriangle(const std::array<ClipVertex, 3>& v, int width, int height, Cull cull,
                   std::uint32_t id, ScreenTriangle& t) {
    std::int64_t X[3], Y[3];
    float z[3], invW[3];
    for (int k = 0; k < 3; ++k) {
        const Vec4& c = v[k].clip;
        invW[k] = 1.0f / c.w;  // w ≥ near > 0 after clipping
        const float xn = c.x * invW[k], yn = c.y * invW[k], zn = c.z * invW[k];
        // Viewport: x_w = (x_ndc + 1)/2·W, y_w = (1 − y_ndc)/2·H (row 0 at the top), z_w = (z_ndc + 1)/2.
        const double xw = (static_cast<double>(xn) + 1.0) * 0.5 * width;
        const double yw = (1.0 - static_cast<double>(yn)) * 0.5 * height;
        X[k] = std::llround(xw * kSubpixelOne);
        Y[k] = std::llround(yw * kSubpixelOne);
        z[k] = (zn + 1.0f) * 0.5f;
    }
    // Twice the signed area in window space (y down). A triangle that is counter-clockwise in
    // NDC (y up) is clockwise here, so front faces have a negative area.
    std::int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (area2 == 0) return false;
    const bool front = area2 < 0;
    if (cull == Cull::Back && !front) return false;

    int order[3] = {0, 1, 2};
    if (area2 < 0) {  // make the area positive: swap vertices 1 and 2
        order[1] = 2;
        order[2] = 1;
        area2 = -area2;
    }
    std::int64_t x[3], y[3];
    for (int k = 0; k < 3; ++k) {
        const int o = order[k];
        x[k] = X[o];
        y[k] = Y[o];
        t.z[k] = z[o];
        t.invW[k] = invW[o];
        t.bary[k] = v[o].bary;
    }
    for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;  // edge a→b is opposite vertex k
        t.A[k] = y[a] - y[b];
        t.B[k] = x[b] - x[a];
        t.C[k] = x[a] * y[b] - y[a] * x[b];
        // Top-left rule (y down, positive area): a top edge is horizontal with the triangle
        // below it (dy = 0, dx > 0); a left edge goes up (dy < 0). Pixels on other edges are
        // left to the neighbouring triangle.
        const std::int64_t dx = x[b] - x[a], dy = y[b] - y[a];
        const bool topLeft = (dy == 0 && dx > 0) || dy < 0;
        t.bias[k] = topLeft ? 0 : -1;
    }
    t.area2 = area2;

    const std::int64_t half = kSubpixelOne / 2;
    const std::int64_t minXf = std::min({x[0], x[1], x[2]}), maxXf = std::max({x[0], x[1], x[2]});
    const std::int64_t minYf = std::min({y[0], y[1], y[2]}), maxYf = std::max({y[0], y[1], y[2]});
    // Pixel x is a candidate when its centre x·256 + 128 lies in [minXf, maxXf].
    const std::int64_t x0 = std::max<std::int64_t>(0, ceilDiv(minXf - half, kSubpixelOne));
    const std::int64_t x1 = std::min<std::int64_t>(width - 1, floorDiv(maxXf - half, kSubpixelOne));
    const std::int64_t y0 = std::max<std::int64_t>(0, ceilDiv(minYf - half, kSubpixelOne));
    const std::int64_t y1 = std::min<std::int64_t>(height - 1, floorDiv(maxYf - half, kSubpixelOne));
    if (x0 > x1 || y0 > y1) return false;
    t.minX = static_cast<int>(x0);
    t.maxX = static_cast<int>(x1);
    t.minY = static_cast<int>(y0);
    t.maxY = static_cast<int>(y1);
    t.id = id;
    t.frontFacing = front;
    return true;
}

}  // namespace shadelab::raster
