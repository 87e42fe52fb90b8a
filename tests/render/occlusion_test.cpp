// OcclusionScene: exact visibility against the scene's triangles (Embree 3). The answers are
// checked against the analytic solid they tessellate.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include <shadelab/occlusion.h>
#include <shadelab/shapes.h>

#include "sphere_over_plane.h"

using namespace shadelab;

namespace {

using test::distanceToSegment;

// A unit-radius sphere (64 × 32) centred 2 above the xz-plane, the plane 20 wide.
Scene sphereOverPlane() { return test::sphereOverPlane(20.0f, 4); }

}  // namespace

// The shadow of the sphere on the plane from a point light 5 above the plane: a point is in
// shadow exactly when its segment to the light passes within the radius of the centre. The
// tessellated sphere lies between its inscribed radius (cos(π/64)·cos(π/32) ≈ 0.9940 at least,
// the faces' nearest points) and 1, so points whose segment passes closer than 0.99 must be in
// shadow and points whose segment stays farther than 1.001 must not be.
TEST(Occlusion, TheShadowOfASphereIsTheAnalyticOne) {
    const OcclusionScene occ(sphereOverPlane());
    EXPECT_EQ(occ.triangles(), 4u * 4u * 2u + 64u * 30u * 2u + 2u * 64u);
    const Vec3 light(0, 5, 0), centre(0, 2, 0);
    int inShadow = 0, lit = 0, band = 0;
    for (int i = -60; i <= 60; ++i)
        for (int j = -60; j <= 60; ++j) {
            const Vec3 P(0.05f * static_cast<float>(i), 0.0f, 0.05f * static_cast<float>(j));
            const float d = distanceToSegment(centre, P, light);
            const bool blocked = occ.occluded(P, light);
            if (d < 0.99f) {
                ASSERT_TRUE(blocked) << "lit inside the shadow at " << P.x << ", " << P.z;
                ++inShadow;
            } else if (d > 1.001f) {
                ASSERT_FALSE(blocked) << "shadowed outside the shadow at " << P.x << ", " << P.z;
                ++lit;
            } else {
                ++band;
            }
        }
    // The shadow's radius on the plane: the cone tangent to the sphere from the light, half-angle
    // asin(1/3), reaches the plane at 5·tan(asin(1/3)) ≈ 1.768.
    EXPECT_GT(inShadow, 3000);
    EXPECT_GT(lit, 10000);
    EXPECT_LT(band, 300);
}

TEST(Occlusion, SegmentsEndWhereTheyEnd) {
    const OcclusionScene occ(sphereOverPlane());
    // A light below the sphere: the segment from the plane to it does not reach the sphere.
    EXPECT_FALSE(occ.occluded({0, 0, 0}, {0, 0.9f, 0}));
    EXPECT_TRUE(occ.occluded({0, 0, 0}, {0, 3.5f, 0}));
    // A directional light straight above: the ray leaves through the sphere; beside it, nothing.
    EXPECT_TRUE(occ.occludedTowards({0, 0, 0}, {0, 1, 0}));
    EXPECT_FALSE(occ.occludedTowards({5, 0, 5}, {0, 1, 0}));
    // Degenerate: the light at the point.
    EXPECT_FALSE(occ.occluded({1, 0, 1}, {1, 0, 1}));
}

// Surfaces do not shadow themselves: every vertex of the sphere's upper half sees a light above
// it (its segment leaves the sphere at once), and the plane sees a light above it.
TEST(Occlusion, NoSelfShadowing) {
    const Scene s = sphereOverPlane();
    const OcclusionScene occ(s);
    const Vec3 light(0, 8, 0);
    int checked = 0;
    for (const Vec3& p : s.objects[1].mesh.positions) {
        if (p.y < 0.2f) continue;  // the upper cap, which faces the light
        const Vec3 w = p + Vec3(0, 2, 0);
        EXPECT_FALSE(occ.occluded(w, light)) << p.x << ", " << p.y << ", " << p.z;
        ++checked;
    }
    EXPECT_GT(checked, 500);
    EXPECT_FALSE(occ.occluded({6, 0, 6}, {6, 5, 6}));
}

TEST(Occlusion, TheFirstOccluderIsNamed) {
    const OcclusionScene occ(sphereOverPlane());
    const auto hit = occ.firstOccluder({0, 0, 0}, {0, 5, 0});
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->object, 1u);                 // the sphere, not the plane it starts on
    EXPECT_NEAR(hit->distance, 1.0f, 0.01f);    // its lowest point, 1 above the plane
    EXPECT_LT(hit->triangle, 64u * 30u * 2u + 2u * 64u);
    EXPECT_FALSE(occ.firstOccluder({5, 0, 5}, {5, 5, 5}).has_value());
}

// occludedFrom, which lets a flat or convex object's own shape answer for it, gives the answer
// the rays give: from the face centres of the sphere (a closed convex shape) and of the plane
// (flat), to point lights around and inside the sphere's box and to directional lights.
TEST(Occlusion, ConvexShapesAnswerAsTheRaysDo) {
    const Scene scene = test::sphereOverPlane(8.0f, 6);
    const OcclusionScene occ(scene);
    const Vec3 lights[] = {{0, 5, 0}, {3, 2, 1}, {-2, 0.5f, -3}, {0, 2.2f, 0.3f}, {0.5f, -2, 0}};
    const Vec3 directions[] = {{0, 1, 0}, {1, 0.2f, 0}, {-0.3f, 1, 0.6f}};
    int agreed = 0, decidedByShape = 0;
    for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
        const Mesh& m = scene.objects[o].mesh;
        const Mat4 M = modelMatrix(scene.objects[o].transform);
        for (std::uint32_t f = 0; f < m.faceCount(); ++f) {
            const Vec3 P = Vec3(M * Vec4(faceCentroid(m, f), 1.0f));
            for (const Vec3& L : lights) {
                EXPECT_EQ(occ.occludedFrom(o, f, P, L), occ.occluded(P, L)) << "object " << o << " face " << f;
                ++agreed;
            }
            for (const Vec3& d : directions) {
                EXPECT_EQ(occ.occludedTowardsFrom(o, f, P, d), occ.occludedTowards(P, d)) << "object " << o << " face " << f;
                ++agreed;
            }
        }
        decidedByShape += m.convexity != Convexity::None;
    }
    EXPECT_EQ(decidedByShape, 2);
    EXPECT_GT(agreed, 10000);
}

// Alone in the scene, a convex object needs no ray: its lit side is lit, the side the light is
// behind is in its own shadow.
TEST(Occlusion, AConvexObjectAloneShadowsOnlyItsFarSide) {
    Scene s;
    Object ball;
    ball.mesh = makeSphere(1.0f, 32, 16);
    s.objects.push_back(ball);
    const OcclusionScene occ(s);
    const Vec3 L(0, 4, 0);
    std::uint32_t top = 0, bottom = 0;
    for (std::uint32_t f = 0; f < ball.mesh.faceCount(); ++f) {
        const Vec3 c = faceCentroid(ball.mesh, f);
        if (c.y > 0.5f) {
            EXPECT_FALSE(occ.occludedFrom(0, f, c, L));
            ++top;
        }
        if (c.y < -0.5f) {
            EXPECT_TRUE(occ.occludedFrom(0, f, c, L));
            ++bottom;
        }
    }
    EXPECT_GT(top, 50u);
    EXPECT_GT(bottom, 50u);
}

// Packets (occludedMany, 16 rays a trace) answer each question as it is answered alone — on
// faces (with the shapes' shortcuts) and off them, towards points and directions, in batches
// that leave packets part-filled and lanes unasked (false) — including the grazing rays around
// the sphere's silhouette on the plane, where a different test would first disagree.
TEST(Occlusion, PacketsAnswerAsOneRayAtATime) {
    const Scene scene = test::sphereOverPlane(8.0f, 6);
    const OcclusionScene occ(scene);
    const Vec3 lights[] = {{0, 5, 0}, {3, 2, 1}, {-2, 0.5f, -3}, {0.3f, 4.5f, 0.2f}};
    const Vec3 directions[] = {{0, 1, 0}, {1, 0.2f, 0}, {-0.3f, 1, 0.6f}};
    std::vector<Vec3> points;
    std::vector<std::uint32_t> faces;
    std::vector<std::uint32_t> objects;
    for (std::uint32_t o = 0; o < scene.objects.size(); ++o) {
        const Mesh& m = scene.objects[o].mesh;
        const Mat4 M = modelMatrix(scene.objects[o].transform);
        for (std::uint32_t f = 0; f < m.faceCount(); ++f) {
            points.push_back(Vec3(M * Vec4(faceCentroid(m, f), 1.0f)));
            faces.push_back(f);
            objects.push_back(o);
        }
    }
    // The plane around the shadow's edge from (0, 5, 0): radius 2·5/3 ≈ 3.35 (the sphere's
    // tangent cone), a fine ring of points across it.
    for (int k = 0; k < 4000; ++k) {
        const float a = 0.00157f * static_cast<float>(k), r = 3.2f + 0.3f * static_cast<float>(k % 97) / 97.0f;
        points.push_back({r * std::cos(a), 0.0f, r * std::sin(a)});
        faces.push_back(0);
        objects.push_back(0);
    }
    int asked = 0, blockedCount = 0;
    constexpr std::size_t kBatch = 37;
    for (bool directional : {false, true})
        for (std::size_t li = 0; li < (directional ? std::size(directions) : std::size(lights)); ++li) {
            const Vec3 L = directional ? directions[li] : lights[li];
            for (bool onFaces : {true, false})
                for (std::size_t b = 0; b + kBatch <= points.size(); b += kBatch) {
                    // One object a batch (as the renderer asks): its points only.
                    std::vector<Vec3> at;
                    std::vector<std::uint32_t> fs;
                    const std::uint32_t o = objects[b];
                    for (std::size_t i = b; i < b + kBatch; ++i)
                        if (objects[i] == o) at.push_back(points[i]), fs.push_back(faces[i]);
                    bool ask[kBatch], blocked[kBatch];
                    for (std::size_t i = 0; i < at.size(); ++i) ask[i] = (i * 7 + b) % 5 != 0;
                    occ.occludedMany(o, onFaces ? fs.data() : nullptr, at.data(), ask, at.size(), L, directional, blocked);
                    for (std::size_t i = 0; i < at.size(); ++i) {
                        bool alone = false;
                        if (ask[i]) {
                            alone = onFaces ? (directional ? occ.occludedTowardsFrom(o, fs[i], at[i], L) : occ.occludedFrom(o, fs[i], at[i], L))
                                            : (directional ? occ.occludedTowards(at[i], L) : occ.occluded(at[i], L));
                            ++asked;
                            blockedCount += alone;
                        }
                        ASSERT_EQ(blocked[i], alone) << (directional ? "direction " : "light ") << li << " point " << b + i;
                    }
                }
        }
    EXPECT_GT(asked, 50000);
    EXPECT_GT(blockedCount, 5000);
}

// intersectEach, the path tracer's batch of rays 16 to a packet, answers each ray as intersect()
// answers it alone, bit for bit, whatever the ray's packet-mates: rays aimed at the sphere's
// corners and edge midpoints (where two triangles meet and the test decides between them) and
// between, from three eyes, in batches of 0, 1, 17, 23 and all of them, forwards and backwards.
TEST(Occlusion, ManyRaysAtOnceAreEachOneAlone) {
    const Scene scene = sphereOverPlane();
    const OcclusionScene occ(scene);
    std::vector<OcclusionScene::Ray> rays;
    const Vec3 eyes[3] = {{0.3f, 6.0f, 5.0f}, {-4.0f, 2.5f, 0.2f}, {3.0f, 0.5f, -3.0f}};
    for (const Object& o : scene.objects) {
        const Mat4 M = modelMatrix(o.transform);
        const Mesh& m = o.mesh;
        for (std::size_t f = 0; f < m.faceCount(); ++f) {
            const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
            for (std::uint32_t c = b; c < e; ++c) {
                const Vec3 p = Vec3(M * Vec4(m.positions[m.corners[c]], 1.0f));
                const Vec3 q = Vec3(M * Vec4(m.positions[m.corners[c + 1 < e ? c + 1 : b]], 1.0f));
                for (const Vec3 target : {p, 0.5f * (p + q), 0.25f * p + 0.75f * q}) {
                    const Vec3 eye = eyes[(f + c) % 3];
                    rays.push_back({eye, glm::normalize(target - eye), 0.0f, 100.0f});
                }
            }
        }
    }
    ASSERT_GT(rays.size(), 10000u);
    std::size_t hitCount = 0;
    for (const bool backwards : {false, true}) {
        std::vector<OcclusionScene::Ray> order = rays;
        if (backwards) std::reverse(order.begin(), order.end());
        for (const std::size_t batch : {std::size_t{0}, std::size_t{1}, std::size_t{17}, std::size_t{23}, order.size()}) {
            const std::size_t n = std::min(batch, order.size());
            for (std::size_t first = 0; first < order.size(); first += std::max<std::size_t>(n, 1)) {
                const std::size_t count = std::min(n, order.size() - first);
                std::vector<RayHit> hits(count);
                std::unique_ptr<bool[]> found(new bool[count + 1]);
                occ.intersectEach(order.data() + first, count, hits.data(), found.get(), true);
                for (std::size_t i = 0; i < count; ++i) {
                    const OcclusionScene::Ray& r = order[first + i];
                    const std::optional<RayHit> one = occ.intersect(r.origin, r.direction, r.tnear, r.tfar);
                    ASSERT_EQ(found[i], one.has_value()) << "batch " << n << ", ray " << first + i;
                    if (!one) continue;
                    ++hitCount;
                    EXPECT_EQ(hits[i].object, one->object);
                    EXPECT_EQ(hits[i].triangle, one->triangle) << "batch " << n << ", ray " << first + i;
                    EXPECT_EQ(hits[i].t, one->t);
                    EXPECT_EQ(hits[i].u, one->u);
                    EXPECT_EQ(hits[i].v, one->v);
                }
                if (n == 0) break;
            }
        }
    }
    EXPECT_GT(hitCount, rays.size());  // most rays hit (each is asked eight times with a batch)
}
