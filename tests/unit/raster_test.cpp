// The rasterizer: exact shared-edge coverage, perspective-correct attributes, near clipping.
#include <gtest/gtest.h>

#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include <shadelab/raster.h>

using namespace shadelab;
using namespace shadelab::raster;

namespace {

struct Frag {
    int x, y;
    Vec3 bary;  // perspective-correct weights on the original triangle
};

// Clips, sets up and rasterizes one triangle given in clip space; returns its fragments.
std::vector<Frag> rasterizeTriangle(const std::array<Vec4, 3>& v, int w, int h, Cull cull = Cull::None) {
    std::array<ClipVertex, kMaxClipVertices> poly;
    const int n = clipTriangle(v, guardBand(w, h), poly);
    std::vector<Frag> out;
    for (int k = 1; k + 1 < n; ++k) {
        ScreenTriangle t;
        if (!setupTriangle({poly[0], poly[k], poly[k + 1]}, w, h, cull, t)) continue;
        forEachCoveredPixel(t, 0, 0, w - 1, h - 1, [&](int x, int y) {
            EXPECT_TRUE(covers(t, x, y));
            out.push_back({x, y, pixelWeights(t, x, y)});
        });
    }
    return out;
}

// Window pixel coordinates (x right, y down) → clip space with w = 1 for a w×h viewport.
Vec4 fromPixel(double x, double y, int w, int h) {
    return {static_cast<float>(2.0 * x / w - 1.0), static_cast<float>(1.0 - 2.0 * y / h), 0.0f, 1.0f};
}

}  // namespace

TEST(Raster, SharedEdgeCoversEachPixelOnce) {
    // Random quads split along a diagonal, with vertices on a 1/4-pixel lattice so that edges
    // often pass exactly through pixel centres (where the fill rule decides). The two halves
    // must cover every pixel of the quad exactly once: no gaps, no double hits.
    constexpr int W = 48, H = 40;
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> cx(-8, 4 * W + 8), cy(-8, 4 * H + 8);
    // Edge function in double; exact because coordinates are multiples of 1/4 pixel.
    auto cross = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
        return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    };
    // p strictly inside triangle abc, except that the edge c→a may be touched when `onCA`.
    auto inside = [&](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 p, bool onCA) {
        const double s = cross(a, b, c) > 0 ? 1.0 : -1.0;
        const double ca = s * cross(c, a, p);
        return s * cross(a, b, p) > 0 && s * cross(b, c, p) > 0 && (onCA ? ca >= 0 : ca > 0);
    };
    int doubled = 0, gaps = 0, quads = 0;
    while (quads < 400) {
        glm::dvec2 q[4];
        for (auto& v : q) v = {cx(rng) / 4.0, cy(rng) / 4.0};
        // q1 and q3 on opposite sides of the shared diagonal q0–q2, so the halves do not overlap.
        if (!(cross(q[0], q[2], q[1]) * cross(q[0], q[2], q[3]) < 0.0)) continue;
        ++quads;
        Vec4 p[4];
        for (int k = 0; k < 4; ++k) p[k] = fromPixel(q[k].x, q[k].y, W, H);
        std::vector<int> count(W * H, 0);
        for (auto& f : rasterizeTriangle({p[0], p[1], p[2]}, W, H)) ++count[f.y * W + f.x];
        for (auto& f : rasterizeTriangle({p[0], p[2], p[3]}, W, H)) ++count[f.y * W + f.x];
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const glm::dvec2 c(x + 0.5, y + 0.5);
                doubled += count[y * W + x] > 1;
                // Inside the quad, the open diagonal included: exactly one half must draw it.
                const bool mustDraw = inside(q[0], q[1], q[2], c, true) && inside(q[2], q[3], q[0], c, true);
                const bool mustDrawToo = inside(q[0], q[1], q[2], c, false) || inside(q[2], q[3], q[0], c, false);
                if ((mustDraw || mustDrawToo) && count[y * W + x] != 1) ++gaps;
            }
    }
    EXPECT_EQ(doubled, 0) << "pixels drawn twice over " << quads << " quads";
    EXPECT_EQ(gaps, 0) << "pixels inside a quad left undrawn";

    // A fan of 12 triangles round a vertex on a pixel centre: every edge is shared, and the
    // pixels of the enclosing disc are each covered once.
    std::vector<int> count(W * H, 0);
    const double ox = 20.5, oy = 19.5;  // a pixel centre
    for (int k = 0; k < 12; ++k) {
        const double a0 = 2 * M_PI * k / 12, a1 = 2 * M_PI * (k + 1) / 12;
        const std::array<Vec4, 3> tri{fromPixel(ox, oy, W, H),
                                      fromPixel(ox + 15 * std::cos(a0), oy - 15 * std::sin(a0), W, H),
                                      fromPixel(ox + 15 * std::cos(a1), oy - 15 * std::sin(a1), W, H)};
        for (auto& f : rasterizeTriangle(tri, W, H)) ++count[f.y * W + f.x];
    }
    int once = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            EXPECT_LE(count[y * W + x], 1) << x << "," << y;
            const double d = std::hypot(x + 0.5 - ox, y + 0.5 - oy);
            if (d < 12.0) {  // well inside the 12-gon
                EXPECT_EQ(count[y * W + x], 1) << x << "," << y;
            }
            once += count[y * W + x] == 1;
        }
    EXPECT_EQ(count[19 * W + 20], 1);  // the shared centre vertex is drawn exactly once
    EXPECT_GT(once, 600);
}

TEST(Raster, TopLeftRuleOnAnAxisAlignedSquare) {
    // A square from (2, 2) to (6, 6) in pixels, as two triangles: pixel centres 2.5 .. 5.5 in
    // both axes are inside: exactly 4 × 4 = 16 pixels, x and y in [2, 5].
    constexpr int W = 10, H = 10;
    const Vec4 a = fromPixel(2, 2, W, H), b = fromPixel(6, 2, W, H), c = fromPixel(6, 6, W, H), d = fromPixel(2, 6, W, H);
    std::vector<Frag> f = rasterizeTriangle({a, d, c}, W, H);
    const auto g = rasterizeTriangle({a, c, b}, W, H);
    f.insert(f.end(), g.begin(), g.end());
    EXPECT_EQ(f.size(), 16u);
    for (const auto& q : f) {
        EXPECT_GE(q.x, 2);
        EXPECT_LE(q.x, 5);
        EXPECT_GE(q.y, 2);
        EXPECT_LE(q.y, 5);
    }
    // Shifted by half a pixel, the centres x = 2.5 lie on the left edge (drawn) and 6.5 on
    // the right edge (not drawn): x in [2, 5] again, y likewise (top drawn, bottom not).
    const Vec4 a2 = fromPixel(2.5, 2.5, W, H), b2 = fromPixel(6.5, 2.5, W, H), c2 = fromPixel(6.5, 6.5, W, H),
               d2 = fromPixel(2.5, 6.5, W, H);
    std::vector<Frag> f2 = rasterizeTriangle({a2, d2, c2}, W, H);
    const auto g2 = rasterizeTriangle({a2, c2, b2}, W, H);
    f2.insert(f2.end(), g2.begin(), g2.end());
    EXPECT_EQ(f2.size(), 16u);
    for (const auto& q : f2) {
        EXPECT_GE(q.x, 2);
        EXPECT_LE(q.x, 5);
        EXPECT_GE(q.y, 2);
        EXPECT_LE(q.y, 5);
    }
}

TEST(Raster, BackFaceCulling) {
    constexpr int W = 16, H = 16;
    const Vec4 a = fromPixel(2, 2, W, H), b = fromPixel(12, 2, W, H), c = fromPixel(2, 12, W, H);
    // a, c, b is counter-clockwise on screen (y up in NDC): front. a, b, c is a back face.
    EXPECT_FALSE(rasterizeTriangle({a, c, b}, W, H, Cull::Back).empty());
    EXPECT_TRUE(rasterizeTriangle({a, b, c}, W, H, Cull::Back).empty());
    EXPECT_FALSE(rasterizeTriangle({a, b, c}, W, H, Cull::None).empty());
}

namespace {

struct PerspectiveRig {
    int W = 64, H = 48;
    Mat4 view = glm::lookAtRH(Vec3(0, 1, 3), Vec3(0, 0, 0), Vec3(0, 1, 0));
    Mat4 proj = glm::perspectiveRH_NO(glm::radians(60.0f), 64.0f / 48.0f, 0.5f, 50.0f);

    // How far (in pixels) the world point p projects from the centre of pixel (x, y).
    double pixelDistance(const Mat4& vp, glm::dvec3 p, int x, int y) const {
        const glm::dvec4 c = glm::dmat4(vp) * glm::dvec4(p, 1.0);
        const double px = (c.x / c.w + 1.0) * 0.5 * W, py = (1.0 - c.y / c.w) * 0.5 * H;
        return std::hypot(px - (x + 0.5), py - (y + 0.5));
    }
};

}  // namespace

TEST(Raster, PerspectiveCorrectAttributeMatchesRayCast) {
    // A large triangle on the ground plane y = 0, receding into the distance. The attribute is
    // the world position itself, interpolated with the perspective-correct weights; it must equal
    // the analytic ray–plane intersection at each pixel centre. (Affine interpolation would be
    // off by up to several units here.)
    PerspectiveRig rig;
    const glm::dvec3 p0(-4, 0, 2), p1(4, 0, 2), p2(0, 0, -20);
    const std::array<Vec4, 3> clip{rig.proj * rig.view * Vec4(Vec3(p0), 1), rig.proj * rig.view * Vec4(Vec3(p1), 1),
                                   rig.proj * rig.view * Vec4(Vec3(p2), 1)};
    const auto frags = rasterizeTriangle(clip, rig.W, rig.H);
    ASSERT_GT(frags.size(), 300u);
    const Mat4 vp = rig.proj * rig.view;
    double worstPx = 0.0, worstAffinePx = 0.0;
    for (const auto& f : frags) {
        const glm::dvec3 interp = double(f.bary.x) * p0 + double(f.bary.y) * p1 + double(f.bary.z) * p2;
        // The interpolated point lies on the triangle's plane; it is the ray–plane intersection
        // exactly when it projects back onto the pixel centre.
        worstPx = std::max(worstPx, rig.pixelDistance(vp, interp, f.x, f.y));
        // Affine (screen-space) weights would not: recover them from the clip-space w's.
        const double w0 = clip[0].w, w1 = clip[1].w, w2 = clip[2].w;
        const glm::dvec3 q(f.bary.x * w0, f.bary.y * w1, f.bary.z * w2);  // ∝ screen weights
        const glm::dvec3 l = q / (q.x + q.y + q.z);
        worstAffinePx = std::max(worstAffinePx, rig.pixelDistance(vp, l.x * p0 + l.y * p1 + l.z * p2, f.x, f.y));
    }
    // Vertices are snapped to 1/256 px; float setup adds a little: 0.02 px is generous.
    EXPECT_LT(worstPx, 0.02);
    EXPECT_GT(worstAffinePx, 2.0);  // the test would catch affine interpolation
}

TEST(Raster, NearPlaneClipping) {
    PerspectiveRig rig;
    const Mat4 vp = rig.proj * rig.view;
    // A ground triangle reaching behind the eye (z = 3 is the eye's z; z = 10 is behind it).
    const glm::dvec3 p0(-6, 0, 10), p1(6, 0, 10), p2(0, 0, -20);
    const std::array<Vec4, 3> clip{vp * Vec4(Vec3(p0), 1), vp * Vec4(Vec3(p1), 1), vp * Vec4(Vec3(p2), 1)};
    EXPECT_LT(clip[0].w, 0.0f);  // really behind the eye
    const auto frags = rasterizeTriangle(clip, rig.W, rig.H);
    ASSERT_GT(frags.size(), 500u);
    // What is drawn is the part in front of the near plane, at the right place: every pixel's
    // interpolated point is the ray–plane intersection, and it lies inside the triangle.
    double worst = 0.0;
    for (const auto& f : frags) {
        const glm::dvec3 interp = double(f.bary.x) * p0 + double(f.bary.y) * p1 + double(f.bary.z) * p2;
        worst = std::max(worst, rig.pixelDistance(vp, interp, f.x, f.y));
        EXPECT_GE(f.bary.x, -1e-4f);
        EXPECT_GE(f.bary.y, -1e-4f);
        EXPECT_GE(f.bary.z, -1e-4f);
    }
    EXPECT_LT(worst, 0.02);
    // The ground below the horizon fills the bottom rows entirely (the triangle spans the view
    // there): the bottom row is fully covered.
    int bottom = 0;
    for (const auto& f : frags) bottom += f.y == rig.H - 1;
    EXPECT_EQ(bottom, rig.W);

    // Entirely behind the eye: nothing, and no crash.
    const std::array<Vec4, 3> behind{vp * Vec4(-1, 0, 8, 1), vp * Vec4(1, 0, 8, 1), vp * Vec4(0, 1, 9, 1)};
    EXPECT_TRUE(rasterizeTriangle(behind, rig.W, rig.H).empty());
    // A vertex exactly in the eye plane (w = 0) and one at the eye itself.
    const std::array<Vec4, 3> degenerate{vp * Vec4(0, 1, 3, 1), vp * Vec4(1, 0, 0, 1), vp * Vec4(-1, 0, 0, 1)};
    const auto d = rasterizeTriangle(degenerate, rig.W, rig.H);
    for (const auto& f : d) EXPECT_TRUE(std::isfinite(f.bary.x) && std::isfinite(f.bary.y) && std::isfinite(f.bary.z));
    // Huge coordinates (far outside the guard band) are clipped, not overflowed.
    const std::array<Vec4, 3> huge{Vec4(-1e9f, -1e9f, 0, 1), Vec4(1e9f, -1e9f, 0, 1), Vec4(0, 1e9f, 0, 1)};
    EXPECT_EQ(rasterizeTriangle(huge, rig.W, rig.H).size(), static_cast<std::size_t>(rig.W * rig.H));
}
