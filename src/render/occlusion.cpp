#include <shadelab/occlusion.h>

#include <cmath>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <shadelab/error.h>

namespace shadelab {

struct OcclusionScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

namespace {

void check(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) throw IoError(fmt::format("Embree: {} failed (error {})", what, static_cast<int>(e)));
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

}  // namespace

OcclusionScene::OcclusionScene(const Scene& s) : impl_(std::make_unique<Impl>()) {
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) throw IoError("Embree: no device (rtcNewDevice failed)");
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);  // watertight: no ray slips between two triangles
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        const Mesh& m = o.mesh;
        const std::size_t tris = m.triangleCount();
        if (tris == 0 || m.positions.empty()) continue;
        RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
        auto* idx = static_cast<std::uint32_t*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), tris));
        check(impl_->device, "allocating geometry");
        const Mat4 M = modelMatrix(o.transform);
        for (std::size_t k = 0; k < m.positions.size(); ++k) {
            const Vec3 w = Vec3(M * Vec4(m.positions[k], 1.0f));
            v[3 * k + 0] = w.x;
            v[3 * k + 1] = w.y;
            v[3 * k + 2] = w.z;
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
        // Each face as the renderers draw it: a fan from its first corner, triangles numbered
        // in face order (the probe's and the id buffers' triangle index within the object).
        std::size_t t = 0;
        for (std::size_t f = 0; f < m.faceCount(); ++f) {
            const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
            for (std::uint32_t c = b + 1; c + 1 < e; ++c, ++t) {
                idx[3 * t + 0] = m.corners[b];
                idx[3 * t + 1] = m.corners[c];
                idx[3 * t + 2] = m.corners[c + 1];
            }
        }
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(impl_->scene, g, static_cast<unsigned>(i));
        rtcReleaseGeometry(g);
        triangles_ += tris;
    }
    rtcCommitScene(impl_->scene);
    check(impl_->device, "building the BVH");
    extent_ = lo.x <= hi.x ? glm::length(hi - lo) : 1.0f;
    if (!(extent_ > 0.0f) || !std::isfinite(extent_)) extent_ = 1.0f;
    bias_ = kShadowBias * extent_;
}

OcclusionScene::~OcclusionScene() = default;

bool OcclusionScene::occluded(Vec3 from, Vec3 to) const {
    const Vec3 d = to - from;
    const float len = glm::length(d);
    if (!(len > 2.0f * bias_)) return false;  // the light at the point itself: nothing between
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = segmentRay(from, d / len, bias_, len - bias_);
    rtcOccluded1(impl_->scene, &ctx, &r);
    return r.tfar < 0.0f;  // Embree sets tfar to −∞ when something is hit
}

bool OcclusionScene::occludedTowards(Vec3 from, Vec3 direction) const {
    const float len = glm::length(direction);
    if (!(len > 0.0f)) return false;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = segmentRay(from, direction / len, bias_, std::numeric_limits<float>::infinity());
    rtcOccluded1(impl_->scene, &ctx, &r);
    return r.tfar < 0.0f;
}

std::optional<Occluder> OcclusionScene::firstOccluder(Vec3 from, Vec3 to) const {
    const Vec3 d = to - from;
    const float len = glm::length(d);
    if (!(len > 2.0f * bias_)) return std::nullopt;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray = segmentRay(from, d / len, bias_, len - bias_);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Occluder{rh.hit.geomID, rh.hit.primID, rh.ray.tfar};
}

std::optional<Occluder> OcclusionScene::firstOccluderTowards(Vec3 from, Vec3 direction) const {
    const float len = glm::length(direction);
    if (!(len > 0.0f)) return std::nullopt;
    // Far enough to leave the scene: twice its diagonal beyond the point… or from where it is.
    return firstOccluder(from, from + direction * ((2.0f * extent_ + glm::length(from)) / len));
}

std::optional<RayHit> OcclusionScene::intersect(Vec3 origin, Vec3 direction, float tnear, float tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray = segmentRay(origin, direction, tnear, tfar);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return RayHit{rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v};
}

bool OcclusionScene::occludedRay(Vec3 origin, Vec3 direction, float tnear, float tfar) const {
    if (!(tfar > tnear)) return false;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = segmentRay(origin, direction, tnear, tfar);
    rtcOccluded1(impl_->scene, &ctx, &r);
    return r.tfar < 0.0f;
}

}  // namespace shadelab
