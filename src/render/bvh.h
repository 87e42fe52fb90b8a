// A bounding volume hierarchy of triangles for builds without Embree (the WebAssembly page:
// Embree has no build for it): the rays of OcclusionScene there. Binned SAH (Wald 2007) into
// leaves of up to four triangles; the triangle test is watertight (Woop, Benthin, Wald 2013,
// "Watertight Ray/Triangle Intersection"), as Embree's robust mode is, and the boxes' slab test
// is widened by the paper's 1 + 2γ₃ so that rounding never drops a triangle a box holds: the
// hits are exactly those of testing every triangle (tests/render/bvh_test.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include <shadelab/math.h>

namespace shadelab::detail {

class Bvh {
public:
    struct Triangle {
        Vec3 p0, p1, p2;
        std::uint32_t geom = 0, prim = 0;  // the object, and the triangle within it
    };
    /// What a ray meets first: geom and prim as given, the distance t along the direction and the
    /// barycentric coordinates of p1 (u) and p2 (v), as Embree reports them.
    struct Hit {
        std::uint32_t geom = 0, prim = 0;
        float t = 0.0f, u = 0.0f, v = 0.0f;
    };

    Bvh() = default;
    explicit Bvh(std::vector<Triangle> triangles);

    /// The nearest triangle the ray o + t·d meets with tnear ≤ t ≤ tfar, if any (then true, `hit`
    /// filled).
    bool intersect(Vec3 o, Vec3 d, float tnear, float tfar, Hit& hit) const;
    /// Whether any triangle lies on the ray within [tnear, tfar].
    bool occluded(Vec3 o, Vec3 d, float tnear, float tfar) const;
    /// Every triangle tested, no hierarchy: what intersect must agree with (the tests).
    bool intersectAll(Vec3 o, Vec3 d, float tnear, float tfar, Hit& hit) const;

    std::size_t size() const { return tris_.size(); }

private:
    struct Node {
        Vec3 lo, hi;
        std::uint32_t first = 0;  // a leaf: its first triangle; inner: its second child (the first follows it)
        std::uint32_t count = 0;  // triangles of a leaf; 0 inner
    };
    template <bool AnyHit> bool traverse(Vec3 o, Vec3 d, float tnear, float tfar, Hit* hit) const;
    std::vector<Triangle> tris_;
    std::vector<Node> nodes_;
};

}  // namespace shadelab::detail
