#include <shadelab/occlusion.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <shadelab/error.h>

#include "util/i18n_text.h"

#if SHADELAB_WITH_EMBREE
#include <embree3/rtcore.h>
#else
#include "bvh.h"  // Embree has no WebAssembly build: the page's rays go through this BVH
#endif

namespace shadelab {

// One object's triangles in world space (the BVH reads them in place), and what is
// known of its shape.
struct ObjectGeometry {
    std::vector<float> vertices;          // x, y, z per vertex, plus Embree's padding
    std::vector<std::uint32_t> indices;   // 3 per triangle
    Convexity convexity = Convexity::None;
    std::vector<Vec4> planes;             // Closed: each face's plane (n, n·c), n the outward Newell normal
    std::vector<std::uint32_t> faceOf;    // each triangle's face
    Vec3 lo{0.0f}, hi{0.0f};              // world bounding box
};

struct OcclusionScene::Impl {
    std::vector<ObjectGeometry> objects;
    std::size_t nonEmpty = 0;  // objects with triangles
    bool packets = false;      // this Embree traces packets of 16 (built with them)
#if SHADELAB_WITH_EMBREE
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
    RTCScene accel() const { return scene; }
#else
    detail::Bvh bvh;
    const detail::Bvh& accel() const { return bvh; }
#endif
};

namespace {

#if SHADELAB_WITH_EMBREE
void check(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
        throw IoError(fillFields(i18n::tr("Embree: {} failed (error {})"), {i18n::tr(what), std::to_string(static_cast<int>(e))}));
}

RTCRay segmentRay(Vec3 from, Vec3 dir, float tnear, float tfar) {
    RTCRay r{};
    r.org_x = from.x;
    r.org_y = from.y;
    r.org_z = from.z;
    r.dir_x = dir.x;
    r.dir_y = dir.y;
    r.dir_z = dir.z;
    r.tnear = tnear;
    r.tfar = tfar;
    r.mask = 0xFFFFFFFFu;
    r.time = 0.0f;
    r.flags = 0;
    return r;
}

// Lane k of a packet of 16: the ray from `from` along `dir` within (tnear, tfar).
void setLane(RTCRay16& p, int k, Vec3 from, Vec3 dir, float tnear, float tfar) {
    p.org_x[k] = from.x;
    p.org_y[k] = from.y;
    p.org_z[k] = from.z;
    p.dir_x[k] = dir.x;
    p.dir_y[k] = dir.y;
    p.dir_z[k] = dir.z;
    p.tnear[k] = tnear;
    p.tfar[k] = tfar;
    p.time[k] = 0.0f;
    p.mask[k] = 0xFFFFFFFFu;
    p.id[k] = 0;
    p.flags[k] = 0;
}

bool occludedIn(RTCScene scene, Vec3 from, Vec3 dir, float tnear, float tfar) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = segmentRay(from, dir, tnear, tfar);
    rtcOccluded1(scene, &ctx, &r);
    return r.tfar < 0.0f;  // Embree sets tfar to −∞ when something is hit
}

// The nearest hit of the ray within (tnear, tfar), if any.
std::optional<RayHit> intersectIn(RTCScene scene, Vec3 origin, Vec3 dir, float tnear, float tfar) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray = segmentRay(origin, dir, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return RayHit{rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v};
}

RTCGeometry triangleGeometry(RTCDevice device, const ObjectGeometry& o) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, o.vertices.data(), 0, 3 * sizeof(float),
                               (o.vertices.size() - 4) / 3);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, o.indices.data(), 0, 3 * sizeof(std::uint32_t),
                               o.indices.size() / 3);
    rtcCommitGeometry(g);
    return g;
}

#else
bool occludedIn(const detail::Bvh& bvh, Vec3 from, Vec3 dir, float tnear, float tfar) {
    return bvh.occluded(from, dir, tnear, tfar);
}

std::optional<RayHit> intersectIn(const detail::Bvh& bvh, Vec3 origin, Vec3 dir, float tnear, float tfar) {
    detail::Bvh::Hit h;
    if (!bvh.intersect(origin, dir, tnear, tfar, h)) return std::nullopt;
    return RayHit{h.geom, h.prim, h.t, h.u, h.v};
}
#endif

}  // namespace

OcclusionScene::OcclusionScene(const Scene& s) : impl_(std::make_unique<Impl>()) {
#if SHADELAB_WITH_EMBREE
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) throw IoError(i18n::tr("Embree: no device (rtcNewDevice failed)"));
    impl_->packets = rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED) != 0;  // EMBREE_RAY_PACKETS: packets and streams
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);  // watertight: no ray slips between two triangles
#else
    std::vector<detail::Bvh::Triangle> soup;
#endif
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    std::size_t nonEmpty = 0;
    impl_->objects.resize(s.objects.size());
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        const Mesh& m = o.mesh;
        ObjectGeometry& g = impl_->objects[i];
        const std::size_t tris = m.triangleCount();
        if (tris == 0 || m.positions.empty()) continue;
        ++nonEmpty;
        const Mat4 M = modelMatrix(o.transform);
        g.vertices.resize(3 * m.positions.size() + 4);  // Embree reads 16 bytes at a time: padding
        g.lo = Vec3(std::numeric_limits<float>::max());
        g.hi = Vec3(-std::numeric_limits<float>::max());
        for (std::size_t k = 0; k < m.positions.size(); ++k) {
            const Vec3 w = Vec3(M * Vec4(m.positions[k], 1.0f));
            g.vertices[3 * k + 0] = w.x;
            g.vertices[3 * k + 1] = w.y;
            g.vertices[3 * k + 2] = w.z;
            g.lo = glm::min(g.lo, w);
            g.hi = glm::max(g.hi, w);
        }
        lo = glm::min(lo, g.lo);
        hi = glm::max(hi, g.hi);
        // Each face as the renderers draw it: a fan from its first corner, triangles numbered
        // in face order (the probe's and the id buffers' triangle index within the object).
        g.indices.reserve(3 * tris);
        for (std::size_t f = 0; f < m.faceCount(); ++f) {
            const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
            for (std::uint32_t c = b + 1; c + 1 < e; ++c) {
                g.indices.insert(g.indices.end(), {m.corners[b], m.corners[c], m.corners[c + 1]});
                g.faceOf.push_back(static_cast<std::uint32_t>(f));
            }
        }
        g.convexity = m.convexity;
        auto world = [&](std::uint32_t v) { return Vec3(g.vertices[3 * v], g.vertices[3 * v + 1], g.vertices[3 * v + 2]); };
        if (g.convexity == Convexity::Closed) {
            g.planes.reserve(m.faceCount());
            // Outward: a mirroring matrix turns the world-space winding round, and with it Newell's
            // normal (conventions.md: the object's outside stays its front).
            const float outward = mirrors(M) ? -1.0f : 1.0f;
            for (std::size_t f = 0; f < m.faceCount(); ++f) {
                const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
                Vec3 n(0.0f), c(0.0f);
                for (std::uint32_t k = b; k < e; ++k) {  // Newell's normal of the world-space polygon
                    const Vec3 p = world(m.corners[k]), q = world(m.corners[k + 1 < e ? k + 1 : b]);
                    n += Vec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
                    c += p;
                }
                c /= static_cast<float>(e - b);
                n *= outward;
                g.planes.emplace_back(n, glm::dot(n, c));
            }
        }
#if SHADELAB_WITH_EMBREE
        RTCGeometry geom = triangleGeometry(impl_->device, g);
        rtcAttachGeometryByID(impl_->scene, geom, static_cast<unsigned>(i));
        rtcReleaseGeometry(geom);
        check(impl_->device, N_("allocating geometry"));
#else
        for (std::size_t t = 0; 3 * t < g.indices.size(); ++t)
            soup.push_back({world(g.indices[3 * t]), world(g.indices[3 * t + 1]), world(g.indices[3 * t + 2]),
                            static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(t)});
#endif
        triangles_ += tris;
    }
#if SHADELAB_WITH_EMBREE
    rtcCommitScene(impl_->scene);
    check(impl_->device, N_("building the BVH"));
#else
    impl_->bvh = detail::Bvh(std::move(soup));
#endif
    impl_->nonEmpty = nonEmpty;
    extent_ = lo.x <= hi.x ? glm::length(hi - lo) : 1.0f;
    if (!(extent_ > 0.0f) || !std::isfinite(extent_)) extent_ = 1.0f;
    bias_ = kShadowBias * extent_;
}

bool OcclusionScene::blockedFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 dir, float tnear, float tfar,
                                 const Vec3* light) const {
    const int own = decidedByOwn(object, face, dir, light);
    if (own >= 0) return own == 1;
    return occludedIn(impl_->accel(), from, dir, tnear, tfar);
}

int OcclusionScene::decidedByOwn(std::uint32_t object, std::uint32_t face, Vec3 dir, const Vec3* light) const {
    if (object >= impl_->objects.size()) return -1;
    const ObjectGeometry& own = impl_->objects[object];
    bool ownDecided = false;
    if (own.convexity == Convexity::Flat) {
        ownDecided = true;  // the segment leaves the plane at once and never comes back to it
    } else if (own.convexity == Convexity::Closed && face < own.planes.size()) {
        // A convex body lies behind each of its faces' planes. The segment leaves the body at
        // once, and never meets it again, when the light is in front of the plane of the face it
        // starts from; when it is behind it, the segment goes into the body and must leave it
        // again through another face — unless it ends inside (a light inside the object's box:
        // then the rays decide).
        const bool lightInBox = light && glm::all(glm::greaterThanEqual(*light, own.lo)) &&
                                glm::all(glm::lessThanEqual(*light, own.hi));
        if (!lightInBox) {
            const Vec4& pl = own.planes[face];
            const float side = light ? glm::dot(Vec3(pl), *light) - pl.w : glm::dot(Vec3(pl), dir);
            if (!(side > 0.0f)) return 1;
            ownDecided = true;
        }
    }
    // The object alone in the scene, and not in its own way: nothing to trace. Otherwise the ray
    // decides (its own object included, which it will not meet but in the degenerate grazing
    // cases where rounding decides).
    if (ownDecided && impl_->nonEmpty <= 1) return 0;
    return -1;
}

template <class Ask> void OcclusionScene::answerInPackets(std::size_t n, Ask ask, bool* blocked) const {
#if SHADELAB_WITH_EMBREE
    // The rays still to trace, as a packet's lanes (structure of arrays), and the answer each fills.
    alignas(64) RTCRay16 packet;
    alignas(64) int valid[16];
    std::size_t lane[16];
    int count = 0;
    const auto flush = [&] {
        for (int k = count; k < 16; ++k) valid[k] = 0;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        rtcOccluded16(valid, impl_->scene, &ctx, &packet);
        for (int k = 0; k < count; ++k) blocked[lane[k]] = packet.tfar[k] < 0.0f;  // −∞ where something is hit
        count = 0;
    };
#endif
    ShadowQuery scratch;
    for (std::size_t i = 0; i < n; ++i) {
        blocked[i] = false;
        const ShadowQuery* asked = ask(i, scratch);
        if (!asked) continue;
        const ShadowQuery& q = *asked;
        // The segment occludedFrom and the others ask about.
        Vec3 dir;
        float tfar = 0.0f;
        if (!segment(q.from, q.light, q.directional, dir, tfar)) continue;
        const int own = decidedByOwn(q.object, q.face, dir, q.directional ? nullptr : &q.light);
        if (own >= 0) {
            blocked[i] = own == 1;
            continue;
        }
        if (!impl_->packets) {  // an Embree without packets, or none: one ray at a time
            blocked[i] = occludedIn(impl_->accel(), q.from, dir, bias_, tfar);
            continue;
        }
#if SHADELAB_WITH_EMBREE
        const int k = count++;
        setLane(packet, k, q.from, dir, bias_, tfar);
        valid[k] = -1;
        lane[k] = i;
        if (count == 16) flush();
#endif
    }
#if SHADELAB_WITH_EMBREE
    if (count > 0) flush();
#endif
}

void OcclusionScene::occludedMany(std::uint32_t object, const std::uint32_t* faces, const Vec3* from, const bool* ask,
                                  std::size_t n, Vec3 light, bool directional, bool* blocked) const {
    // Without faces the points lie on no object's face: no object's shape decides for them.
    const auto noObject = static_cast<std::uint32_t>(impl_->objects.size());
    answerInPackets(n, [&](std::size_t i, ShadowQuery& q) -> const ShadowQuery* {
        if (!ask[i]) return nullptr;
        q.from = from[i];
        q.light = light;
        q.directional = directional;
        q.object = faces ? object : noObject;
        q.face = faces ? faces[i] : 0;
        return &q;
    }, blocked);
}

void OcclusionScene::occludedEach(const ShadowQuery* queries, std::size_t n, bool* blocked) const {
    answerInPackets(n, [&](std::size_t i, ShadowQuery&) { return &queries[i]; }, blocked);
}

std::uint32_t OcclusionScene::faceOfTriangle(std::uint32_t object, std::uint32_t triangle) const {
    if (object >= impl_->objects.size()) return 0;
    const auto& faceOf = impl_->objects[object].faceOf;
    return triangle < faceOf.size() ? faceOf[triangle] : 0;
}

// The query segment from `from` to the light at `light` (directional: towards the direction
// `light`): its unit direction and where it ends (the ray starts at bias_); false where there is
// nothing between (the light at the point itself, or no direction).
bool OcclusionScene::segment(Vec3 from, Vec3 light, bool directional, Vec3& dir, float& tfar) const {
    if (directional) {
        const float len = glm::length(light);
        if (!(len > 0.0f)) return false;
        dir = light / len;
        tfar = std::numeric_limits<float>::infinity();
        return true;
    }
    const Vec3 d = light - from;
    const float len = glm::length(d);
    if (!(len > 2.0f * bias_)) return false;
    dir = d / len;
    tfar = len - bias_;
    return true;
}

bool OcclusionScene::occludedFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 to) const {
    Vec3 dir;
    float tfar = 0.0f;
    return segment(from, to, false, dir, tfar) && blockedFrom(object, face, from, dir, bias_, tfar, &to);
}

bool OcclusionScene::occludedTowardsFrom(std::uint32_t object, std::uint32_t face, Vec3 from, Vec3 direction) const {
    Vec3 dir;
    float tfar = 0.0f;
    return segment(from, direction, true, dir, tfar) && blockedFrom(object, face, from, dir, bias_, tfar, nullptr);
}

OcclusionScene::~OcclusionScene() = default;

bool OcclusionScene::occluded(Vec3 from, Vec3 to) const {
    Vec3 dir;
    float tfar = 0.0f;
    return segment(from, to, false, dir, tfar) && occludedIn(impl_->accel(), from, dir, bias_, tfar);
}

bool OcclusionScene::occludedTowards(Vec3 from, Vec3 direction) const {
    Vec3 dir;
    float tfar = 0.0f;
    return segment(from, direction, true, dir, tfar) && occludedIn(impl_->accel(), from, dir, bias_, tfar);
}

std::optional<Occluder> OcclusionScene::firstOccluder(Vec3 from, Vec3 to) const {
    const Vec3 d = to - from;
    const float len = glm::length(d);
    if (!(len > 2.0f * bias_)) return std::nullopt;
    const std::optional<RayHit> hit = intersectIn(impl_->accel(), from, d / len, bias_, len - bias_);
    if (!hit) return std::nullopt;
    return Occluder{hit->object, hit->triangle, hit->t};
}

std::optional<Occluder> OcclusionScene::firstOccluderTowards(Vec3 from, Vec3 direction) const {
    const float len = glm::length(direction);
    if (!(len > 0.0f)) return std::nullopt;
    // Far enough to leave the scene: twice its diagonal beyond the point… or from where it is.
    return firstOccluder(from, from + direction * ((2.0f * extent_ + glm::length(from)) / len));
}

std::optional<RayHit> OcclusionScene::intersect(Vec3 origin, Vec3 direction, float tnear, float tfar) const {
    return intersectIn(impl_->accel(), origin, direction, tnear, tfar);
}

void OcclusionScene::intersectEach(const Ray* rays, std::size_t n, RayHit* hits, bool* found, bool packets) const {
#if SHADELAB_WITH_EMBREE
    if (packets && impl_->packets) {
        alignas(64) RTCRayHit16 packet;
        alignas(64) int valid[16];
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        // Always the incoherent traversal: with RTC_INTERSECT_CONTEXT_FLAG_COHERENT a ray that lands
        // on an edge two triangles share can come back with the other triangle, or another t, than
        // rtcIntersect1 gives, depending on the packet's other rays (thousands of
        // Occlusion.ManyRaysAtOnceAreEachOneAlone's edge rays), so the image would depend on how
        // rays are batched. Camera rays pay 8 % of the Cornell box's time for it.
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        for (std::size_t i0 = 0; i0 < n; i0 += 16) {
            const int count = static_cast<int>(std::min<std::size_t>(16, n - i0));
            for (int k = 0; k < 16; ++k) {
                const Ray& r = rays[i0 + static_cast<std::size_t>(k < count ? k : 0)];
                valid[k] = k < count ? -1 : 0;
                setLane(packet.ray, k, r.origin, r.direction, r.tnear, r.tfar);
                packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
                packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, impl_->scene, &ctx, &packet);
            for (int k = 0; k < count; ++k) {
                const std::size_t i = i0 + static_cast<std::size_t>(k);
                found[i] = packet.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
                if (found[i]) hits[i] = RayHit{packet.hit.geomID[k], packet.hit.primID[k], packet.ray.tfar[k], packet.hit.u[k], packet.hit.v[k]};
            }
        }
        return;
    }
#endif
    (void)packets;
    for (std::size_t i = 0; i < n; ++i) {
        const std::optional<RayHit> h = intersectIn(impl_->accel(), rays[i].origin, rays[i].direction, rays[i].tnear, rays[i].tfar);
        found[i] = h.has_value();
        if (h) hits[i] = *h;
    }
}

bool OcclusionScene::occludedRay(Vec3 origin, Vec3 direction, float tnear, float tfar) const {
    if (!(tfar > tnear)) return false;
    return occludedIn(impl_->accel(), origin, direction, tnear, tfar);
}

}  // namespace shadelab
