// shadelab/occlusion.h — exact visibility between points of a scene: the shadow rays of the
// local model with shadows (a light contributes its diffuse and specular terms only where the
// segment to it is unoccluded) and, later, the rays of the path tracer.
//
// The scene's triangles in world space (each object's mesh through its model matrix, each face
// as the fan the renderers draw) in an Embree 3 BVH, built in robust (watertight) mode. A query
// is a segment from a surface point towards a light: the segment starts `kShadowBias` scene
// units along it (so the surface does not shadow itself) and ends just short of the light.
// Answers depend on the geometry alone, not on how the BVH was built, so they are the same for
// any thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <shadelab/math.h>
#include <shadelab/scene.h>

namespace shadelab {

/// Where a query segment starts, as a fraction of the scene's bounding-box diagonal, and where it
/// stops short of its end (also relative): surfaces neither shadow themselves nor are shadowed
/// by a light's own position.
inline constexpr float kShadowBias = 1e-4f;

/// The first thing a segment meets: the object (index into Scene::objects) and the triangle
/// within it, and the distance along the segment.
struct Occluder {
    std::uint32_t object = 0;
    std::uint32_t triangle = 0;
    float distance = 0.0f;
};

/// What a ray meets first (the path tracer's query): the object and triangle (numbered as in
/// Occluder), the distance t along the unit direction, the barycentric coordinates (u, v) of
/// the hit within the triangle's corners: p = (1−u−v)·p0 + u·p1 + v·p2.
struct RayHit {
    std::uint32_t object = 0;
    std::uint32_t triangle = 0;
    float t = 0.0f, u = 0.0f, v = 0.0f;
};

/// One question of OcclusionScene::occludedEach: occludedFrom(object, face, from, light) — with
/// `directional`, occludedTowardsFrom(object, face, from, light), `light` the direction towards it.
struct ShadowQuery {
    Vec3 from{0.0f}, light{0.0f};
    std::uint32_t object = 0, face = 0;
    bool directional = false;
};

class OcclusionScene {
public:
    /// Builds the BVH of the scene's triangles (world space). Throws IoError if Embree fails.
    explicit OcclusionScene(const Scene& scene);
    ~OcclusionScene();
    OcclusionScene(const OcclusionScene&) = delete;
    OcclusionScene& operator=(const OcclusionScene&) = delete;

    /// Whether the segment from `from` to `to` is blocked.
    bool occluded(Vec3 from, Vec3 to) const;
    /// Whether the ray from `from` along `direction` (a directional light: towards it) is
    /// blocked within the scene.
    bool occludedTowards(Vec3 from, Vec3 direction) const;
    /// occluded(from, to) for a point `from` on face `face` (index within the object) of object
    /// `object`: the same question, answered without rays where the object's shape allows — a
    /// flat object cannot block a segment that starts on it, and a closed convex one blocks it
    /// exactly when the light is behind the plane of the face it starts from (the segment then
    /// enters the body and must leave it again; it does not when the light is in front). When
    /// the object is the scene's only one and its shape decides, no ray is traced at all.
    bool occludedFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 to) const;
    /// The face (within its object) that triangle `triangle` of object `object` belongs to.
    std::uint32_t faceOfTriangle(std::uint32_t object, std::uint32_t triangle) const;
    /// occludedTowards likewise, for a directional light.
    bool occludedTowardsFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 direction) const;
    /// Many questions towards one light at once, each answered as one at a time would answer it:
    /// for each i < n with ask[i], blocked[i] = occludedFrom(object, faces[i], from[i], light)
    /// (with `directional`, occludedTowardsFrom(…, from[i], light) — `light` the direction
    /// towards it); with no `faces` (points on no one face, or no object), occluded(from[i],
    /// light) or occludedTowards likewise. blocked[i] = false where not asked. The rays needed
    /// are traced 16 at a time (a packet: Embree's rtcOccluded16), as pixels' rays to one light
    /// are alike; the same geometric test as one ray's (watertight), so the same answers.
    void occludedMany(std::uint32_t object, const std::uint32_t* faces, const Vec3* from, const bool* ask, std::size_t n,
                      Vec3 light, bool directional, bool* blocked) const;
    /// Unrelated questions at once (the path tracer's, from its paths' vertices to the lights):
    /// blocked[i] = the answer to queries[i], as one at a time would give it; the rays needed are
    /// traced 16 at a time, in the order given (put alike rays next to each other).
    void occludedEach(const ShadowQuery* queries, std::size_t n, bool* blocked) const;
    /// The first occluder of the segment, if any (what the probe names).
    std::optional<Occluder> firstOccluder(Vec3 from, Vec3 to) const;
    /// The first occluder of the ray from `from` along `direction`, if any.
    std::optional<Occluder> firstOccluderTowards(Vec3 from, Vec3 direction) const;

    /// The nearest hit of the ray from `origin` along the unit `direction` within (tnear, tfar).
    std::optional<RayHit> intersect(Vec3 origin, Vec3 direction, float tnear, float tfar) const;
    /// One ray of intersectEach: from `origin` along the unit `direction`, within (tnear, tfar).
    struct Ray {
        Vec3 origin{0.0f}, direction{0.0f};
        float tnear = 0.0f, tfar = 0.0f;
    };
    /// Many rays at once (the path tracer's, a batch of paths' next rays): found[i] and hits[i]
    /// are what intersect(rays[i]…) gives, for each i < n. With `packets` (where this build has
    /// them) the rays are traced 16 at a time (Embree's rtcIntersect16, incoherent traversal: each
    /// lane answered as one ray alone, whatever the other lanes), in the order given.
    void intersectEach(const Ray* rays, std::size_t n, RayHit* hits, bool* found, bool packets) const;
    /// Whether anything lies on the ray from `origin` along the unit `direction` within
    /// (tnear, tfar).
    bool occludedRay(Vec3 origin, Vec3 direction, float tnear, float tfar) const;

    std::size_t triangles() const { return triangles_; }
    float bias() const { return bias_; }  ///< kShadowBias × the bounding-box diagonal

private:
    bool blockedFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 dir, float tnear, float tfar,
                     const Vec3* light) const;
    // The segment a query asks about (its direction, and its end along it); false: nothing between.
    bool segment(Vec3 from, Vec3 light, bool directional, Vec3& dir, float& tfar) const;
    // What the object a segment starts on decides without a ray: 1 blocked, 0 clear, −1 the ray decides.
    int decidedByOwn(std::uint32_t object, std::uint32_t face, Vec3 dir, const Vec3* light) const;
    // Answers n questions, the rays left after the shapes' shortcuts 16 at a time; ask(i, scratch)
    // gives question i (q.object = no object: a point on no face), made in `scratch` or kept
    // elsewhere, or null where it is not asked.
    template <class Ask> void answerInPackets(std::size_t n, Ask ask, bool* blocked) const;
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::size_t triangles_ = 0;
    float bias_ = 0.0f, extent_ = 0.0f;
};

}  // namespace shadelab
