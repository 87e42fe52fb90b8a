// The BVH of builds without Embree (src/render/bvh.h): the hits of its hierarchy are those of
// testing every triangle, and its triangle test lets no ray through a closed mesh's shared edges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <shadelab/shapes.h>

#include "render/bvh.h"

namespace shadelab {
namespace {

using detail::Bvh;

Vec3 randomIn(std::mt19937& rng, float lo, float hi) {
    std::uniform_real_distribution<float> u(lo, hi);
    return {u(rng), u(rng), u(rng)};
}

Vec3 randomDirection(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (;;) {
        const Vec3 d(n(rng), n(rng), n(rng));
        if (glm::length(d) > 1e-3f) return glm::normalize(d);
    }
}

// A soup of 3,000 small triangles in a cube, 20,000 rays from inside and outside it (some
// along an axis, where the slab test meets infinities): the same nearest hit — triangle, t,
// u and v, bit for bit — as testing every triangle, and occluded() where that finds one.
TEST(Bvh, HitsAreThoseOfTestingEveryTriangle) {
    std::mt19937 rng(7);
    std::vector<Bvh::Triangle> tris;
    for (std::uint32_t i = 0; i < 3000; ++i) {
        const Vec3 c = randomIn(rng, -1.0f, 1.0f);
        tris.push_back({c + 0.1f * randomIn(rng, -1.0f, 1.0f), c + 0.1f * randomIn(rng, -1.0f, 1.0f),
                        c + 0.1f * randomIn(rng, -1.0f, 1.0f), i % 3, i});
    }
    const Bvh bvh(tris);
    ASSERT_EQ(bvh.size(), 3000u);
    int hits = 0;
    for (int r = 0; r < 20000; ++r) {
        const Vec3 o = randomIn(rng, -2.0f, 2.0f);
        Vec3 d = randomDirection(rng);
        if (r % 10 == 0) d = Vec3(0.0f, 0.0f, r % 20 == 0 ? 1.0f : -1.0f);
        const float tfar = r % 2 == 0 ? std::numeric_limits<float>::infinity() : 1.5f;
        Bvh::Hit a, b;
        const bool ha = bvh.intersect(o, d, 1e-4f, tfar, a), hb = bvh.intersectAll(o, d, 1e-4f, tfar, b);
        ASSERT_EQ(ha, hb) << "ray " << r;
        ASSERT_EQ(bvh.occluded(o, d, 1e-4f, tfar), hb) << "ray " << r;
        if (!ha) continue;
        ++hits;
        ASSERT_EQ(a.prim, b.prim) << "ray " << r;
        ASSERT_EQ(a.geom, b.geom);
        ASSERT_EQ(a.t, b.t);
        ASSERT_EQ(a.u, b.u);
        ASSERT_EQ(a.v, b.v);
    }
    EXPECT_GT(hits, 2000);  // the comparison is of hits (2,730 of them), not only of misses
}

// Axis-aligned walls (a box's faces, as the Cornell box has): triangles lying on the boxes'
// faces, and rays aimed at their shared edges and corners, where two triangles tie — the same
// hit as testing every triangle (the lower triangle of a tie), and the same answer near tfar.
TEST(Bvh, TiesOnAxisAlignedWallsAreThoseOfTestingEveryTriangle) {
    std::vector<Bvh::Triangle> tris;
    const int n = 12;
    auto square = [&](Vec3 o, Vec3 u, Vec3 v) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const Vec3 a = o + (static_cast<float>(i) / n) * u + (static_cast<float>(j) / n) * v;
                const Vec3 b = a + u / static_cast<float>(n), c = a + v / static_cast<float>(n), d = b + v / static_cast<float>(n);
                tris.push_back({a, b, d, 0, static_cast<std::uint32_t>(tris.size())});
                tris.push_back({a, d, c, 0, static_cast<std::uint32_t>(tris.size())});
            }
    };
    square(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1));  // floor y = 0
    square(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));  // wall x = 0
    square(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));  // wall z = 0
    const Bvh bvh(tris);
    std::mt19937 rng(3);
    int hits = 0;
    for (const Bvh::Triangle& t : tris)
        for (const Vec3 target : {t.p0, 0.5f * (t.p0 + t.p1), 0.5f * (t.p0 + t.p2)}) {
            const Vec3 o = randomIn(rng, 0.2f, 1.5f);
            const Vec3 d = glm::normalize(target - o);
            const float dist = glm::length(target - o);
            for (const float tfar : {std::numeric_limits<float>::infinity(), dist, std::nextafter(dist, 0.0f)}) {
                Bvh::Hit a, b;
                const bool ha = bvh.intersect(o, d, 1e-4f, tfar, a), hb = bvh.intersectAll(o, d, 1e-4f, tfar, b);
                ASSERT_EQ(ha, hb);
                ASSERT_EQ(bvh.occluded(o, d, 1e-4f, tfar), hb);
                if (!ha) continue;
                ++hits;
                ASSERT_EQ(a.prim, b.prim);
                ASSERT_EQ(a.t, b.t);
                ASSERT_EQ(a.u, b.u);
                ASSERT_EQ(a.v, b.v);
            }
        }
    EXPECT_GT(hits, 2000);
}

// A hit's t and barycentric coordinates, by hand: the triangle (0,0,0), (2,0,0), (0,2,0) and the
// ray from (0.5, 0.5, 3) straight down meet at t = 3, p = (1−u−v)·p0 + u·p1 + v·p2 with
// u = 0.5/2 = 0.25, v = 0.25.
TEST(Bvh, AHitsDistanceAndBarycentricsByHand) {
    const Bvh bvh({{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), 4, 9}});
    Bvh::Hit h;
    ASSERT_TRUE(bvh.intersect(Vec3(0.5f, 0.5f, 3.0f), Vec3(0, 0, -1), 0.0f, 10.0f, h));
    EXPECT_EQ(h.geom, 4u);
    EXPECT_EQ(h.prim, 9u);
    EXPECT_FLOAT_EQ(h.t, 3.0f);
    EXPECT_FLOAT_EQ(h.u, 0.25f);
    EXPECT_FLOAT_EQ(h.v, 0.25f);
    EXPECT_FALSE(bvh.intersect(Vec3(0.5f, 0.5f, 3.0f), Vec3(0, 0, -1), 0.0f, 2.9f, h));  // beyond tfar
    EXPECT_FALSE(bvh.intersect(Vec3(1.5f, 1.5f, 3.0f), Vec3(0, 0, -1), 0.0f, 10.0f, h));  // outside it
}

// Watertight: rays from inside a closed sphere of 20,000 triangles towards its vertices and the
// midpoints of its edges — where two or more triangles meet — all hit it.
TEST(Bvh, NoRayLeaksThroughAClosedMeshsEdges) {
    const Mesh m = makeSphere(1.0f, 100, 100);
    std::vector<Bvh::Triangle> tris;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
        for (std::uint32_t c = b + 1; c + 1 < e; ++c)
            tris.push_back({m.positions[m.corners[b]], m.positions[m.corners[c]], m.positions[m.corners[c + 1]], 0,
                            static_cast<std::uint32_t>(tris.size())});
    }
    const Bvh bvh(tris);
    const Vec3 o(0.013f, -0.021f, 0.007f);
    int rays = 0;
    for (const Bvh::Triangle& t : tris)
        for (const Vec3 target : {t.p0, 0.5f * (t.p0 + t.p1), 0.5f * (t.p1 + t.p2)}) {
            Bvh::Hit h;
            ASSERT_TRUE(bvh.intersect(o, glm::normalize(target - o), 0.0f, std::numeric_limits<float>::infinity(), h))
                << "towards " << target.x << "," << target.y << "," << target.z;
            ++rays;
        }
    EXPECT_GT(rays, 50000);
}

}  // namespace
}  // namespace shadelab
