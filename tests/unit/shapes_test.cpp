// Built-in shapes: counts, unit outward normals, counter-clockwise faces, closed volumes.
#include <gtest/gtest.h>

#include <cmath>

#include <shadelab/shapes.h>

using namespace shadelab;

namespace {

// Signed volume by the divergence theorem: Σ over triangles p0·(p1 × p2)/6. Positive when
// the faces are counter-clockwise seen from outside.
double signedVolume(const Mesh& m) {
    double v = 0.0;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const auto b = m.faceStart[f], e = m.faceStart[f + 1];
        for (auto k = b + 1; k + 1 < e; ++k) {
            const glm::dvec3 p0 = m.positions[m.corners[b]], p1 = m.positions[m.corners[k]],
                             p2 = m.positions[m.corners[k + 1]];
            v += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
        }
    }
    return v;
}

// Every face's geometric normal agrees with its vertex normals (no face wound backwards).
void expectFacesAgreeWithNormals(const Mesh& m) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    int disagree = 0;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        Vec3 n(0.0f);
        for (auto k = m.faceStart[f]; k < m.faceStart[f + 1]; ++k) n += m.normals[m.corners[k]];
        if (glm::dot(newellNormal(m, f), n) <= 0.0f) ++disagree;
    }
    EXPECT_EQ(disagree, 0);
    for (const auto& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

}  // namespace

TEST(Shapes, SphereCountsAndVolume) {
    const Mesh m = makeSphere(1.0f, 64, 32);
    // 2 cap rings of 64 triangles + 30 rings of 64 quads.
    EXPECT_EQ(m.faceCount(), 64u * 32u);
    EXPECT_EQ(m.triangleCount(), 2u * 64u * 32u - 2u * 64u);
    expectFacesAgreeWithNormals(m);
    // Inscribed polyhedron: a little under 4π/3 = 4.18879.
    const double v = signedVolume(m);
    EXPECT_GT(v, 4.12);
    EXPECT_LT(v, 4.18879);
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(glm::length(m.positions[i] - m.normals[i]), 0.0f, 1e-5f);  // exact normals
}

TEST(Shapes, IcosphereCounts) {
    const Mesh m = makeIcosphere(2.0f, 2);
    EXPECT_EQ(m.faceCount(), 20u * 16u);
    expectFacesAgreeWithNormals(m);
    EXPECT_GT(signedVolume(m), 0.9 * 4.0 / 3.0 * M_PI * 8.0);
}

TEST(Shapes, CubeIsExact) {
    const Mesh m = makeCube(2.0f);
    EXPECT_EQ(m.faceCount(), 6u);
    EXPECT_EQ(m.positions.size(), 24u);  // split at the edges: each face its own normal
    expectFacesAgreeWithNormals(m);
    EXPECT_NEAR(signedVolume(m), 8.0, 1e-5);
}

TEST(Shapes, PlaneFacesUp) {
    const Mesh m = makePlane(4.0f, 3);
    EXPECT_EQ(m.faceCount(), 9u);
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const Vec3 n = glm::normalize(newellNormal(m, f));
        EXPECT_NEAR(n.y, 1.0f, 1e-6f);
    }
}

TEST(Shapes, CylinderConeTorusClosed) {
    const Mesh cyl = makeCylinder(0.5f, 1.0f, 64);
    EXPECT_EQ(cyl.faceCount(), 64u + 2u);  // caps are single polygons
    expectFacesAgreeWithNormals(cyl);
    // Inscribed 64-gon prism: (64/2)·r²·sin(2π/64)·h = 0.78414
    EXPECT_NEAR(signedVolume(cyl), 32.0 * 0.25 * std::sin(2.0 * M_PI / 64.0), 1e-4);
    const Mesh cone = makeCone(0.5f, 1.0f, 64);
    expectFacesAgreeWithNormals(cone);
    EXPECT_NEAR(signedVolume(cone), 32.0 * 0.25 * std::sin(2.0 * M_PI / 64.0) / 3.0, 1e-4);
    const Mesh torus = makeTorus(1.0f, 0.25f, 64, 32);
    expectFacesAgreeWithNormals(torus);
    // 2π²·R·r² = 1.2337; the polyhedron is slightly smaller.
    EXPECT_NEAR(signedVolume(torus), 2.0 * M_PI * M_PI * 0.0625, 0.02);
}

TEST(Shapes, TeapotStandsOnOriginSpoutPlusX) {
    const Mesh m = makeTeapot(1.0f, 8);
    // 32 patches · 2·8² triangles, less the triangles collapsed at the lid knob and base cusps.
    EXPECT_LT(m.triangleCount(), 32u * 2u * 64u);
    EXPECT_GT(m.triangleCount(), 32u * 2u * 64u - 8u * 8u * 2u);
    Vec3 lo(1e9f), hi(-1e9f);
    for (const auto& p : m.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    EXPECT_NEAR(lo.y, 0.0f, 1e-5f);  // base on y = 0
    EXPECT_NEAR(hi.y, 1.0f, 1e-5f);  // size 1 = its height
    EXPECT_GT(hi.x, -lo.x);          // the spout (+x) reaches further than the handle (−x)
    expectFacesAgreeWithNormals(m);
    // Outward winding: the (nearly closed) surface encloses a positive volume.
    EXPECT_GT(signedVolume(m), 0.0);
}

TEST(Normals, WeightingsOnACubeCorner) {
    // A unit cube made of 12 triangles sharing 8 vertices. At a corner, uniform and area
    // weights depend on how the faces were split (trimesh#506); angle weights give (1,1,1)/√3.
    Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
        m.addFace({f[0], f[1], f[2]});
        m.addFace({f[0], f[2], f[3]});
    }
    // Vertex 3 = (1, 1, 0) touches two triangles of the −z face, one of the +y face and one
    // of the +x face.
    const Vec3 diag = glm::normalize(Vec3(1, 1, -1));
    computeVertexNormals(m, NormalWeighting::Angle);
    // Angles at vertex 3: −z 45° + 45°, +y 90°, +x 90° → equal weights → the diagonal.
    EXPECT_NEAR(glm::dot(m.normals[3], diag), 1.0f, 1e-6f);
    // Uniform: unit normals summed, 2·(0,0,−1) + (0,1,0) + (1,0,0) = (1, 1, −2)/√6.
    computeVertexNormals(m, NormalWeighting::Uniform);
    EXPECT_NEAR(glm::dot(m.normals[3], glm::normalize(Vec3(1, 1, -2))), 1.0f, 1e-6f);
    // Area: each triangle's raw cross product has length 1 (area ½), so the same (1, 1, −2)/√6.
    computeVertexNormals(m, NormalWeighting::Area);
    EXPECT_NEAR(glm::dot(m.normals[3], glm::normalize(Vec3(1, 1, -2))), 1.0f, 1e-6f);
}

// What the shapes say they are (Mesh::convexity, which the shadow rays rely on): a closed
// convex shape has every vertex on or behind every face's plane (to rounding: 1e-5 of its
// size), a flat one every vertex in one plane; the others say nothing.
TEST(Shapes, ConvexityIsTrue) {
    auto behindEveryFace = [](const Mesh& m, double size) {
        for (std::size_t f = 0; f < m.faceCount(); ++f) {
            const glm::dvec3 n = glm::normalize(glm::dvec3(newellNormal(m, f)));
            const glm::dvec3 c = faceCentroid(m, f);
            for (const Vec3& p : m.positions)
                if (glm::dot(glm::dvec3(p) - c, n) > 1e-5 * size) return false;
        }
        return true;
    };
    const std::pair<const char*, Mesh> closed[] = {
        {"sphere 64×32", makeSphere(1.0f, 64, 32)}, {"sphere 7×3", makeSphere(2.0f, 7, 3)},
        {"icosphere 0", makeIcosphere(1.0f, 0)},    {"icosphere 3", makeIcosphere(1.0f, 3)},
        {"cube", makeCube(2.0f)},                   {"cylinder", makeCylinder(0.5f, 2.0f, 24)},
        {"cone", makeCone(0.5f, 1.0f, 5)},
    };
    for (const auto& [name, m] : closed) {
        EXPECT_EQ(m.convexity, Convexity::Closed) << name;
        EXPECT_TRUE(behindEveryFace(m, 2.0)) << name;
        EXPECT_GT(signedVolume(m), 0.0) << name;  // closed, outward
    }
    const Mesh plane = makePlane(3.0f, 5);
    EXPECT_EQ(plane.convexity, Convexity::Flat);
    for (const Vec3& p : plane.positions) EXPECT_EQ(p.y, 0.0f);
    EXPECT_EQ(makeTorus(1.0f, 0.25f, 16, 8).convexity, Convexity::None);
    EXPECT_EQ(makeTeapot(1.0f, 4).convexity, Convexity::None);
}

TEST(Normals, CachedNormalsStayWhereTheyAreWhileMoreObjectsAreAsked) {
    // A frame keeps a pointer to each object's normals while it asks for the next object's: the
    // cache may not move an entry it has handed out (ASan found a use after free when its
    // storage grew under a scene of many meshes without normals).
    NormalCache cache;
    Mesh m = makeCube(1.0f);
    m.normals.clear();
    const std::vector<Vec3>* first = &cache.normalsFor(0, m, NormalWeighting::Area);
    const std::vector<Vec3> copy = *first;
    for (std::size_t i = 1; i < 200; ++i) cache.normalsFor(i, m, NormalWeighting::Area);
    EXPECT_EQ(first, &cache.normalsFor(0, m, NormalWeighting::Area));
    EXPECT_EQ(*first, copy);
}
