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
double planeDistance(int plane, const glm::dvec4& p, double guard) {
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
    return clipTriangle(v, {glm::dvec4(v[0]), glm::dvec4(v[1]), glm::dvec4(v[2])}, guard, out);
}

int clipTriangle(const std::array<Vec4, 3>& v, const std::array<glm::dvec4, 3>& exact, float guard,
                 std::array<ClipVertex, kMaxClipVertices>& out) {
    // Fast path: every vertex inside every plane.
    unsigned outside = 0;  // the planes of outcode
    for (int k = 0; k < 3; ++k)
        for (int p = 0; p < kPlanes; ++p)
            if (planeDistance(p, exact[k], guard) < 0.0) outside |= 1u << p;
    out[0] = {v[0], {1, 0, 0}};
    out[1] = {v[1], {0, 1, 0}};
    out[2] = {v[2], {0, 0, 1}};
    if (outside == 0) return 3;

    // In double: a triangle 10⁹ across clipped to a near plane 0.1 away needs the digits float
    // lacks (its crossing points would land off the plane, w ≤ 0 among them). The corners that
    // stay keep their float coordinates, the vertex stage's, so that edges shared with
    // triangles drawn unclipped stay watertight.
    struct Corner {
        glm::dvec4 clip;
        glm::dvec3 bary;
        int original;  // the input vertex it is, or −1 for a crossing point
    };
    std::array<Corner, kMaxClipVertices> poly, tmp;
    for (int k = 0; k < 3; ++k) poly[k] = {exact[k], glm::dvec3(out[k].bary), k};
    int n = 3;
    for (int p = 0; p < kPlanes; ++p) {
        if (!(outside & (1u << p))) continue;
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const Corner& a = poly[i];
            const Corner& b = poly[(i + 1) % n];
            const double da = planeDistance(p, a.clip, guard), db = planeDistance(p, b.clip, guard);
            if (da >= 0.0) tmp[m++] = a;
            if ((da >= 0.0) != (db >= 0.0)) {
                const double t = da / (da - db);  // the crossing point along a→b
                tmp[m++] = {a.clip + t * (b.clip - a.clip), a.bary + t * (b.bary - a.bary), -1};
            }
        }
        n = m;
        for (int i = 0; i < n; ++i) poly[i] = tmp[i];
        if (n < 3) return 0;
    }
    for (int i = 0; i < n; ++i)
        out[i] = poly[i].original >= 0 ? ClipVertex{v[static_cast<std::size_t>(poly[i].original)], glm::vec3(poly[i].bary)}
                                       : ClipVertex{Vec4(poly[i].clip), Vec3(poly[i].bary)};
    return n;
}

}  // namespace shadelab::raster
