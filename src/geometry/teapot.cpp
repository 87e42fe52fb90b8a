// Newell's teapot, tessellated from its 32 bicubic Bézier patches.
#include <shadelab/shapes.h>

#include <cmath>

namespace shadelab {

namespace {

#include "teapot_data.inc"

// Cubic Bernstein basis and its derivative at t.
void bernstein(float t, float b[4], float d[4]) {
    const float s = 1.0f - t;
    b[0] = s * s * s;
    b[1] = 3.0f * t * s * s;
    b[2] = 3.0f * t * t * s;
    b[3] = t * t * t;
    d[0] = -3.0f * s * s;
    d[1] = 3.0f * s * s - 6.0f * t * s;
    d[2] = 6.0f * t * s - 3.0f * t * t;
    d[3] = 3.0f * t * t;
}

struct PatchSample {
    Vec3 p, du, dv;
};

// Newell's frame is z up; ours is y up: (x, y, z) → (x, z, −y), a rotation, so handedness and
// winding are kept and the spout stays at +x.
Vec3 toYUp(const float* q) { return {q[0], q[2], -q[1]}; }

PatchSample evalPatch(int patch, float u, float v) {
    float bu[4], du[4], bv[4], dv[4];
    bernstein(u, bu, du);
    bernstein(v, bv, dv);
    PatchSample s{Vec3(0.0f), Vec3(0.0f), Vec3(0.0f)};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const Vec3 c = toYUp(kTeapotPoints[kTeapotPatches[patch][i * 4 + j]]);
            s.p += bu[i] * bv[j] * c;
            s.du += du[i] * bv[j] * c;
            s.dv += bu[i] * dv[j] * c;
        }
    return s;
}

}  // namespace

Mesh makeTeapot(float size, int subdivisions) {
    const int n = subdivisions;
    const float height = 3.15f;  // lid knob top (z = 3.15) minus base centre (z = 0), both patch corners
    const float scale = size / height;
    Mesh m;
    std::vector<std::uint32_t> grid((n + 1) * (n + 1));
    for (int patch = 0; patch < 32; ++patch) {
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const float u = static_cast<float>(i) / static_cast<float>(n);
                const float v = static_cast<float>(j) / static_cast<float>(n);
                const PatchSample s = evalPatch(patch, u, v);
                Vec3 N = glm::cross(s.du, s.dv);
                if (glm::length(N) < 1e-6f) {
                    // A cusp (lid knob, base centre): a patch edge collapses to a point. Take the
                    // normal a little way into the patch instead.
                    const float e = 1e-3f;
                    const PatchSample t = evalPatch(patch, glm::clamp(u, e, 1.0f - e), glm::clamp(v, e, 1.0f - e));
                    N = glm::cross(t.du, t.dv);
                }
                // Newell's patches are wound so that du × dv points inward.
                grid[i * (n + 1) + j] = m.addVertex(s.p * scale, -glm::normalize(N));
            }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const auto a = grid[i * (n + 1) + j], b = grid[(i + 1) * (n + 1) + j];
                const auto c = grid[(i + 1) * (n + 1) + j + 1], d = grid[i * (n + 1) + j + 1];
                // Two triangles per grid cell, counter-clockwise about the outward normal
                // (d, c, b order since du × dv is inward); drop those a cusp collapses.
                auto add = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
                    const Vec3 &px = m.positions[x], &py = m.positions[y], &pz = m.positions[z];
                    if (px == py || py == pz || pz == px) return;
                    m.addFace({x, y, z});
                };
                add(a, d, c);
                add(a, c, b);
            }
    }
    return m;
}

}  // namespace shadelab
