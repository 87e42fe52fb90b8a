// Sutherland–Hodgman clipping in homogeneous clip space.
#include <shadelab/raster.h>

namespace shadelab::raster {

float guardBand(int width, int height) {
    // NDC ±g maps to at most g·max(w,h)/2 + max(w,h)/2 pixels from the origin; keep that under
    // 2^20 px, i.e. 2^28 in fixed point, so A·X + B·Y + C stays far inside int64.
    return static_cast<float>(1 << 20) / static_cast<float>(std::max(width, height));
}

namespace {

// Signed distance of p to each plane of `outcode`; ≥ 0 is inside.
float planeDistance(int plane, const Vec4& p, float guard) {
    switch (plane) {
        case 0: return p.z + p.w;              // near
        case 1: return p.w - p.z;              // far
        case 2: return guard * p.w - p.x;      // guard band, right
        case 3: return guard * p.w + p.x;      // left
        case 4: return guard * p.w - p.y;      // top
        default: return guard * p.w + p.y;     // bottom
    }
}

constexpr int kPlanes = 6;

}  // namespace

int clipTriangle(const std::array<Vec4, 3>& v, float guard, std::array<ClipVertex, kMaxClipVertices>& out) {
    auto dist = [guard](int plane, const Vec4& p) { return planeDistance(plane, p, guard); };
    // Fast path: every vertex inside every plane.
    unsigned outside = 0;  // the planes of outcode
    for (int k = 0; k < 3; ++k)
        for (int p = 0; p < kPlanes; ++p)
            if (dist(p, v[k]) < 0.0f) outside |= 1u << p;
    out[0] = {v[0], {1, 0, 0}};
    out[1] = {v[1], {0, 1, 0}};
    out[2] = {v[2], {0, 0, 1}};
    if (outside == 0) return 3;

    std::array<ClipVertex, kMaxClipVertices> tmp;
    int n = 3;
    for (int p = 0; p < kPlanes; ++p) {
        if (!(outside & (1u << p))) continue;
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const ClipVertex& a = out[i];
            const ClipVertex& b = out[(i + 1) % n];
            const float da = dist(p, a.clip), db = dist(p, b.clip);
            if (da >= 0.0f) tmp[m++] = a;
            if ((da >= 0.0f) != (db >= 0.0f)) {
                const float t = da / (da - db);  // the crossing point along a→b
                tmp[m++] = {a.clip + t * (b.clip - a.clip), a.bary + t * (b.bary - a.bary)};
            }
        }
        n = m;
        for (int i = 0; i < n; ++i) out[i] = tmp[i];
        if (n < 3) return 0;
    }
    return n;
}

}  // namespace shadelab::raster
