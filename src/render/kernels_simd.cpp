// The fast path: the tile stage and the lighting of points in SIMD, over 4 × 4 pixel blocks.
//
// One source, compiled by Highway for each x86 target (AVX-512, AVX2, SSE4, and a one-lane
// scalar fallback) and chosen at run time. A block is 16 lanes: one vector on AVX-512, two on
// AVX2, four on SSE4. Every lane's arithmetic is the reference's (src/render/kernels_ref.cpp,
// shade.h, microfacet.cpp) operation for operation — the same order, IEEE division and square
// root, no fused multiply-add — so coverage, depth, weights, positions, normals and every
// comparison (the spot cone, N·L > 0, …) give the same bits as the reference. The one exception
// is the power function and exp: `Pow`/`Exp` below, with a stated error, replace libm's. The
// output is therefore the same on every target, and within 1/255 of the reference.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <cstring>
#include <limits>

#include <shadelab/shade.h>

#include "render/frame.h"

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using D8 = hn::Rebind<std::uint8_t, DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

constexpr std::size_t kN = hn::MaxLanes(DF());  // lanes per vector: 16, 8, 4 or 1
constexpr std::size_t kSub = 16 / kN;           // vectors per 4 × 4 block

// Block lane k is pixel (k & 3, k >> 2) of the block.
alignas(64) constexpr float kLaneXf[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
alignas(64) constexpr float kLaneYf[16] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};
alignas(64) constexpr std::int32_t kLaneXi[16] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
alignas(64) constexpr std::int32_t kLaneYi[16] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};

const char* targetName() {
    switch (HWY_TARGET) {
        case HWY_AVX3: return "avx512";
        case HWY_AVX2: return "avx2";
        case HWY_SSE4: return "sse4";
        case HWY_SSSE3: return "ssse3";
        default: return "scalar";
    }
}

// ---------------------------------------------------------------------------------------------
// Fast power, exp2, log2.
//
// log2 x = e + log2 m with x = m·2^e, m in [√½, √2), and log2 m = (2/ln 2)·atanh t,
// t = (m − 1)/(m + 1), |t| ≤ 0.1716, by its odd series to t⁹ (truncation < 10⁻⁹).
// 2^y = 2^i · 2^f with i = round(y), |f| ≤ ½, 2^f by its Taylor series to f⁷ (truncation
// < 6·10⁻⁹ relative). x^n = 2^(n·log2 x). Measured against libm (tests/unit/fastmath_test.cpp):
// relative error ≤ 4·10⁻⁶ over n in [1, 128] wherever x^n ≥ 10⁻⁶ (and absolute error below
// 10⁻¹¹ elsewhere); results below 2⁻¹²⁵ are flushed to 0. powSafe's conventions: x^0 = 1,
// and 0 for x ≤ 0.

VF Log2(DF d, VF x) {
    const DI di;
    x = hn::Max(x, hn::Set(d, std::numeric_limits<float>::min()));  // denormals and 0 as FLT_MIN
    const VI bits = hn::BitCast(di, x);
    VI e = hn::ShiftRight<23>(bits) - hn::Set(di, 127);
    VF m = hn::BitCast(d, hn::Or(hn::And(bits, hn::Set(di, 0x007fffff)), hn::Set(di, 0x3f800000)));  // [1, 2)
    const MF big = m > hn::Set(d, 1.41421356f);
    m = hn::IfThenElse(big, m * hn::Set(d, 0.5f), m);
    e = hn::IfThenElse(hn::RebindMask(di, big), e + hn::Set(di, 1), e);
    const VF one = hn::Set(d, 1.0f);
    const VF t = (m - one) / (m + one);
    const VF t2 = t * t;
    VF p = hn::Set(d, 0.32059889797532520f);  // (2/ln 2)/9
    p = p * t2 + hn::Set(d, 0.41219858311113244f);
    p = p * t2 + hn::Set(d, 0.57707801635558536f);
    p = p * t2 + hn::Set(d, 0.96179669392597560f);
    p = p * t2 + hn::Set(d, 2.88539008177792681f);  // 2/ln 2
    return hn::ConvertTo(d, e) + t * p;
}

VF Exp2(DF d, VF y) {
    const DI di;
    const MF under = y < hn::Set(d, -125.0f);
    y = hn::Min(hn::Max(y, hn::Set(d, -125.0f)), hn::Set(d, 127.0f));
    const VF i = hn::Round(y);
    const VF f = y - i;
    VF p = hn::Set(d, 1.5252733804059840e-05f);  // (ln 2)^k / k!, k = 7 .. 0
    p = p * f + hn::Set(d, 1.5403530393381608e-04f);
    p = p * f + hn::Set(d, 1.3333558146428443e-03f);
    p = p * f + hn::Set(d, 9.6181291076284772e-03f);
    p = p * f + hn::Set(d, 5.5504108664821580e-02f);
    p = p * f + hn::Set(d, 2.4022650695910071e-01f);
    p = p * f + hn::Set(d, 6.9314718055994531e-01f);
    p = p * f + hn::Set(d, 1.0f);
    const VI scaled = hn::BitCast(di, p) + hn::ShiftLeft<23>(hn::ConvertTo(di, i));
    return hn::IfThenZeroElse(under, hn::BitCast(d, scaled));
}

// powSafe(x, n) with n the same in every lane.
VF Pow(DF d, VF x, float n) {
    if (n == 0.0f) return hn::Set(d, 1.0f);
    const VF r = Exp2(d, hn::Set(d, n) * Log2(d, x));
    return hn::IfThenZeroElse(x <= hn::Zero(d), r);
}

// e^x = 2^(x·log2 e).
VF Exp(DF d, VF x) { return Exp2(d, x * hn::Set(d, 1.44269504088896341f)); }

// ---------------------------------------------------------------------------------------------
// Small vector helpers in the reference's order.

struct V3 {
    VF x, y, z;
};

V3 Splat(DF d, Vec3 v) { return {hn::Set(d, v.x), hn::Set(d, v.y), hn::Set(d, v.z)}; }
V3 Splat(DF d, const float* v) { return {hn::Set(d, v[0]), hn::Set(d, v[1]), hn::Set(d, v[2])}; }
VF Dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }  // ((ax·bx + ay·by) + az·bz)
V3 Add(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 Sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 Scale(const V3& a, VF s) { return {a.x * s, a.y * s, a.z * s}; }
V3 Neg(const V3& a) { return {hn::Neg(a.x), hn::Neg(a.y), hn::Neg(a.z)}; }
V3 Select(MF m, const V3& a, const V3& b) {
    return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}
V3 SelectOrZero(MF m, const V3& a) {
    return {hn::IfThenElseZero(m, a.x), hn::IfThenElseZero(m, a.y), hn::IfThenElseZero(m, a.z)};
}
Vec3 Lane0(const V3& v) { return {hn::GetLane(v.x), hn::GetLane(v.y), hn::GetLane(v.z)}; }
// saturate(): x < 0 → 0, x > 1 → 1, else x (NaN passes, as in the reference).
VF Saturate(DF d, VF x) {
    const VF zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    return hn::IfThenElse(x < zero, zero, hn::IfThenElse(x > one, one, x));
}
// glm::clamp(x, lo, hi) = min(max(x, lo), hi).
VF Clamp(VF x, VF lo, VF hi) { return hn::Min(hn::Max(x, lo), hi); }

// ---------------------------------------------------------------------------------------------
// Eq. 10.7 at the points in the lanes (shade.h's lightTerms and shadePoint, lane-wise).

// What the probe records of one light (lane 0 of each).
struct LaneTerms {
    V3 L{}, R{}, H{}, F{}, ambient{}, diffuse{}, specular{};
    VF distance{}, fAtt{}, fSpot{}, NoL{}, RoV{}, NoH{}, NoV{}, VoH{}, specFactor{}, D{}, G{}, orenNayar{};
};

struct NoSink {
    static constexpr bool kRecords = false;
    void view(const V3&) {}
    void light(int, const LaneTerms&) {}
};

struct Lane0Sink {
    static constexpr bool kRecords = true;
    SurfacePoint* at;
    std::vector<LightTerms>* terms;
    void view(const V3& V) { at->V = Lane0(V); }
    void light(int index, const LaneTerms& t) {
        LightTerms r;
        r.index = index;
        r.inc.L = Lane0(t.L);
        r.inc.distance = hn::GetLane(t.distance);
        r.inc.fAtt = hn::GetLane(t.fAtt);
        r.inc.fSpot = hn::GetLane(t.fSpot);
        r.R = Lane0(t.R);
        r.H = Lane0(t.H);
        r.NoL = hn::GetLane(t.NoL);
        r.RoV = hn::GetLane(t.RoV);
        r.NoH = hn::GetLane(t.NoH);
        r.NoV = hn::GetLane(t.NoV);
        r.VoH = hn::GetLane(t.VoH);
        r.specFactor = hn::GetLane(t.specFactor);
        r.D = hn::GetLane(t.D);
        r.G = hn::GetLane(t.G);
        r.F = Lane0(t.F);
        r.orenNayar = hn::GetLane(t.orenNayar);
        r.ambient = Lane0(t.ambient);
        r.diffuse = Lane0(t.diffuse);
        r.specular = Lane0(t.specular);
        terms->push_back(r);
    }
};

// Oren–Nayar's factor (microfacet.cpp orenNayarFactor) for σ > 0.
VF OrenNayar(DF d, const ObjectFrame& o, const V3& N, const V3& L, const V3& V) {
    const VF one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const VF NoL = Clamp(Dot(N, L), hn::Set(d, -1.0f), one);
    const VF NoV = Clamp(Dot(N, V), hn::Set(d, -1.0f), one);
    const V3 Lp = Sub(L, Scale(N, NoL)), Vp = Sub(V, Scale(N, NoV));
    const VF lp = hn::Sqrt(Dot(Lp, Lp)), vp = hn::Sqrt(Dot(Vp, Vp));
    const MF both = hn::And(lp > zero, vp > zero);
    const VF cosPhi = hn::IfThenElseZero(both, hn::Max(Dot(Lp, Vp) / (lp * vp), zero));
    const VF cosA = hn::Min(NoL, NoV), cosB = hn::Max(NoL, NoV);
    const VF sinA = hn::Sqrt(hn::Max(one - cosA * cosA, zero));
    const VF sinB = hn::Sqrt(hn::Max(one - cosB * cosB, zero));
    const VF tanB = sinB / hn::Max(cosB, hn::Set(d, 1e-6f));
    return hn::Set(d, o.onA) + hn::Set(d, o.onB) * cosPhi * sinA * tanB;
}

// Smith's Λ (microfacet.cpp lambdaSmith).
VF LambdaSmith(DF d, VF NoX, float alpha, Distribution dist) {
    const VF one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const VF c2 = hn::Min(NoX * NoX, one);
    const VF tan2 = (one - c2) / c2;
    VF r;
    if (dist == Distribution::GGX) {
        r = hn::Set(d, 0.5f) * (hn::Sqrt(one + hn::Set(d, alpha * alpha) * tan2) - one);
    } else {
        const VF a = one / (hn::Set(d, alpha) * hn::Sqrt(tan2));
        const VF num = one - hn::Set(d, 1.259f) * a + hn::Set(d, 0.396f) * a * a;
        const VF den = hn::Set(d, 3.535f) * a + hn::Set(d, 2.181f) * a * a;
        r = hn::IfThenZeroElse(hn::Or(tan2 == zero, a >= hn::Set(d, 1.6f)), num / den);
    }
    return hn::IfThenZeroElse(NoX <= zero, r);
}

// Cook–Torrance: D, G, F and S/Is (microfacet.cpp specularCookTorrance), into t.
void CookTorrance(DF d, const ObjectFrame& o, VF NoL, VF NoV, VF NoH, VF VoH, LaneTerms& t, V3& S) {
    const VF one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const float alpha = o.alpha;
    const Microfacet& mf = o.reflection.microfacet;
    const MF valid = hn::And(NoL > zero, NoV > zero);
    const VF a2 = hn::Set(d, alpha * alpha);
    VF D;
    if (mf.distribution == Distribution::GGX) {
        const VF dd = NoH * NoH * (a2 - one) + one;
        D = hn::IfThenElseZero(NoH > zero, a2 / (hn::Set(d, kPi) * dd * dd));
    } else {
        const VF c2 = NoH * NoH;
        const VF e = hn::Max(one - c2, zero) / (c2 * a2);
        const MF live = hn::And(NoH > zero, e < hn::Set(d, 80.0f));
        D = hn::IfThenElseZero(live, Exp(d, hn::Neg(e)) / (hn::Set(d, kPi) * a2 * c2 * c2));
    }
    VF G;
    if (mf.geometry == Geometry::Smith) {
        G = one / (one + LambdaSmith(d, NoV, alpha, mf.distribution) + LambdaSmith(d, NoL, alpha, mf.distribution));
    } else {
        const VF k = hn::Set(d, 2.0f) * NoH / VoH;
        G = hn::IfThenElseZero(VoH > zero, hn::Min(one, hn::Min(k * NoV, k * NoL)));
    }
    const VF m = Clamp(one - VoH, zero, one);
    const VF m5 = (m * m) * (m * m) * m;
    const Rgb& f0 = o.material.ks;
    const V3 F{hn::Set(d, f0.r) + hn::Set(d, 1.0f - f0.r) * m5, hn::Set(d, f0.g) + hn::Set(d, 1.0f - f0.g) * m5,
               hn::Set(d, f0.b) + hn::Set(d, 1.0f - f0.b) * m5};
    t.D = hn::IfThenElseZero(valid, D);
    t.G = hn::IfThenElseZero(valid, G);
    t.F = SelectOrZero(valid, F);
    const VF s = hn::Set(d, kPi) * t.D * t.G / (hn::Set(d, 4.0f) * hn::Max(NoV, hn::Set(d, 1e-6f)));
    S = Scale(t.F, s);
}

// The unclamped colour at the lanes' points (N unit, already flipped); V from P.
template <ReflectionModel kModel, class Sink>
V3 ShadeModel(DF d, const FrameData& f, const ObjectFrame& o, const V3& P, const V3& N, Sink& sink) {
    const VF zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    V3 V;
    if (f.viewer == Viewer::Infinite) {
        V = Splat(d, f.backward);
    } else {
        const V3 e = Sub(Splat(d, f.eye), P);
        V = Scale(e, one / hn::Sqrt(Dot(e, e)));
    }
    if constexpr (Sink::kRecords) sink.view(V);
    V3 I = Splat(d, o.globalTerm);
    const float shininess = o.material.shininess;
    const std::size_t nl = f.lights.size();
    for (std::size_t li = 0; li < nl; ++li) {
        const LightParams& lp = f.lightParams[o.firstLight + li];
        LaneTerms t;
        // Incidence (light.cpp incidence): L, D, f_att, f_spot.
        if (lp.type == static_cast<int>(PunctualLight::Type::Directional)) {
            t.L = Neg(Splat(d, lp.direction));
            t.distance = zero;
            t.fAtt = one;
            t.fSpot = one;
        } else {
            const V3 toLight = Sub(Splat(d, lp.position), P);
            t.distance = hn::Sqrt(Dot(toLight, toLight));
            t.L = SelectOrZero(t.distance > zero, Scale(toLight, one / t.distance));
            const VF denom = hn::Set(d, lp.att[0]) + t.distance * (hn::Set(d, lp.att[1]) + t.distance * hn::Set(d, lp.att[2]));
            t.fAtt = one / hn::Max(denom, hn::Set(d, std::numeric_limits<float>::min()));
            if (lp.type == static_cast<int>(PunctualLight::Type::Spot) && lp.hasCone) {
                const VF cosAngle = Dot(Neg(t.L), Splat(d, lp.direction));
                t.fSpot = hn::IfThenZeroElse(cosAngle < hn::Set(d, lp.cosCutoff), Pow(d, hn::Max(cosAngle, zero), lp.exponent));
            } else {
                t.fSpot = one;
            }
        }
        const VF k = t.fAtt * t.fSpot;
        t.NoL = Dot(N, t.L);
        t.ambient = {k * hn::Set(d, lp.kaia[0]), k * hn::Set(d, lp.kaia[1]), k * hn::Set(d, lp.kaia[2])};
        VF diffuse = hn::Max(t.NoL, zero);
        const MF lit = t.NoL > zero;
        auto halfVector = [&] {
            const V3 LV = Add(t.L, V);
            const VF len = hn::Sqrt(Dot(LV, LV));
            t.H = SelectOrZero(len > zero, Scale(LV, one / len));
            t.NoH = Dot(N, t.H);
        };
        V3 S{zero, zero, zero};
        if constexpr (kModel == ReflectionModel::Phong) {
            const VF twoNoL = hn::Set(d, 2.0f) * t.NoL;
            t.R = Sub(Scale(N, twoNoL), t.L);
            t.RoV = Dot(t.R, V);
            t.specFactor = hn::IfThenElseZero(lit, Pow(d, hn::Max(t.RoV, zero), shininess));
        } else if constexpr (kModel == ReflectionModel::BlinnPhong || kModel == ReflectionModel::OrenNayar) {
            if constexpr (kModel == ReflectionModel::OrenNayar) {
                t.orenNayar = one;
                if (o.material.roughness > 0.0f) t.orenNayar = hn::IfThenElse(lit, OrenNayar(d, o, N, t.L, V), one);
                diffuse = diffuse * t.orenNayar;
            }
            halfVector();
            t.specFactor = hn::IfThenElseZero(lit, Pow(d, hn::Max(t.NoH, zero), shininess));
        } else if constexpr (kModel == ReflectionModel::CookTorrance) {
            halfVector();
            t.NoV = Dot(N, V);
            t.VoH = Dot(V, t.H);
            CookTorrance(d, o, t.NoL, t.NoV, t.NoH, t.VoH, t, S);
        } else {
            t.orenNayar = one;
        }
        if constexpr (kModel != ReflectionModel::OrenNayar) t.orenNayar = one;
        const VF kd = k * diffuse;
        t.diffuse = {kd * hn::Set(d, lp.kdid[0]), kd * hn::Set(d, lp.kdid[1]), kd * hn::Set(d, lp.kdid[2])};
        if constexpr (kModel == ReflectionModel::CookTorrance) {
            t.specular = {k * (hn::Set(d, lp.is[0]) * S.x), k * (hn::Set(d, lp.is[1]) * S.y), k * (hn::Set(d, lp.is[2]) * S.z)};
        } else {
            const VF ks = k * t.specFactor;
            t.specular = {ks * hn::Set(d, lp.ksis[0]), ks * hn::Set(d, lp.ksis[1]), ks * hn::Set(d, lp.ksis[2])};
        }
        I = Add(I, Add(Add(t.ambient, t.diffuse), t.specular));
        if constexpr (Sink::kRecords) sink.light(static_cast<int>(li), t);
    }
    return I;
}

template <class Sink>
V3 Shade(DF d, const FrameData& f, const ObjectFrame& o, const V3& P, const V3& N, Sink& sink) {
    switch (o.reflection.model) {
        case ReflectionModel::Lambert: return ShadeModel<ReflectionModel::Lambert>(d, f, o, P, N, sink);
        case ReflectionModel::Phong: return ShadeModel<ReflectionModel::Phong>(d, f, o, P, N, sink);
        case ReflectionModel::BlinnPhong: return ShadeModel<ReflectionModel::BlinnPhong>(d, f, o, P, N, sink);
        case ReflectionModel::CookTorrance: return ShadeModel<ReflectionModel::CookTorrance>(d, f, o, P, N, sink);
        case ReflectionModel::OrenNayar: return ShadeModel<ReflectionModel::OrenNayar>(d, f, o, P, N, sink);
    }
    return Splat(d, Vec3(0.0f));
}

// The pixel value: clamp (NaN → 0), optional sRGB, then round(255·c) half away from zero, as
// shade.cpp's toByte.
VI ToByte(DF d, VF c, bool srgb) {
    const DI di;
    VF v = hn::Min(hn::Max(c, hn::Zero(d)), hn::Set(d, 1.0f));  // Max(NaN, 0) is 0 on every target
    if (srgb) {
        const VF lin = hn::Set(d, 12.92f) * v;
        const VF gam = hn::Set(d, 1.055f) * Pow(d, v, 1.0f / 2.4f) - hn::Set(d, 0.055f);
        v = hn::IfThenElse(v <= hn::Set(d, 0.0031308f), lin, gam);
    }
    const VF x = hn::Set(d, 255.0f) * v;
    const VF t = hn::Trunc(x);
    const VF r = hn::IfThenElse(x - t >= hn::Set(d, 0.5f), t + hn::Set(d, 1.0f), t);
    return hn::ConvertTo(di, r);
}

// ---------------------------------------------------------------------------------------------
// Lighting points (Gouraud vertices, flat faces).

void ShadePoints(const FrameData& f, const ObjectFrame& o, const Vec3* P, const Vec3* N, bool flip, std::size_t n,
                 Rgb* out) {
    const DF d;
    NoSink sink;
    alignas(64) float tail[6][16];
    for (std::size_t i = 0; i < n; i += kN) {
        V3 p, nn;
        const std::size_t left = n - i;
        if (left >= kN) {
            hn::LoadInterleaved3(d, &P[i].x, p.x, p.y, p.z);
            hn::LoadInterleaved3(d, &N[i].x, nn.x, nn.y, nn.z);
        } else {  // the last, partial vector: pad with the last point
            for (std::size_t k = 0; k < kN; ++k) {
                const std::size_t j = i + std::min(k, left - 1);
                for (int c = 0; c < 3; ++c) {
                    tail[c][k] = P[j][c];
                    tail[3 + c][k] = N[j][c];
                }
            }
            p = {hn::Load(d, tail[0]), hn::Load(d, tail[1]), hn::Load(d, tail[2])};
            nn = {hn::Load(d, tail[3]), hn::Load(d, tail[4]), hn::Load(d, tail[5])};
        }
        if (flip) nn = Neg(nn);
        const V3 I = Shade(d, f, o, p, nn, sink);
        const V3 c{Saturate(d, I.x), Saturate(d, I.y), Saturate(d, I.z)};
        if (left >= kN) {
            hn::StoreInterleaved3(c.x, c.y, c.z, d, &out[i].x);
        } else {
            hn::Store(c.x, d, tail[0]);
            hn::Store(c.y, d, tail[1]);
            hn::Store(c.z, d, tail[2]);
            for (std::size_t k = 0; k < left; ++k) out[i + k] = {tail[0][k], tail[1][k], tail[2][k]};
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The raster pass.

// What a triangle contributes to the tile buffers, per mode: its constants, broadcast once.
struct TriAttributes {
    enum Kind { Constant, Interpolated3, Phong } kind = Constant;
    bool flip = false;
    V3 c{};            // Constant: the value
    V3 a0{}, a1{}, a2{};  // Interpolated3 / Phong: the vertex values (Phong: positions)
    V3 n0{}, n1{}, n2{};  // Phong: the vertex normals
    VF qc{}, qx{}, qy{}, uc{}, ux{}, uy{}, vc{}, vx{}, vy{};
};

void PrepareAttributes(DF d, const FrameData& f, const raster::ScreenTriangle& t, TriAttributes& a) {
    const ObjectFrame& o = f.objects[t.object];
    const int side = (f.twoSided && !t.frontFacing()) ? 1 : 0;
    const bool normals = f.output == Output::Normals;
    auto planes = [&] {
        a.qc = hn::Set(d, t.q.c), a.qx = hn::Set(d, t.q.dx), a.qy = hn::Set(d, t.q.dy);
        a.uc = hn::Set(d, t.u.c), a.ux = hn::Set(d, t.u.dx), a.uy = hn::Set(d, t.u.dy);
        a.vc = hn::Set(d, t.v.c), a.vx = hn::Set(d, t.v.dx), a.vy = hn::Set(d, t.v.dy);
    };
    switch (o.shading) {
        case ShadingMode::Flat: {
            a.kind = TriAttributes::Constant;
            Vec3 c = normals ? f.faceN[t.face] : f.faceColor[side][t.face];
            if (normals && side) c = -c;
            a.c = Splat(d, c);
            break;
        }
        case ShadingMode::Gouraud: {
            a.kind = TriAttributes::Interpolated3;
            const PodBuffer<Vec3>& src = normals ? f.N : f.vertexColor[side];
            a.a0 = Splat(d, src[t.vertex[0]]);
            a.a1 = Splat(d, src[t.vertex[1]]);
            a.a2 = Splat(d, src[t.vertex[2]]);
            planes();
            break;
        }
        case ShadingMode::Phong:
            a.kind = TriAttributes::Phong;
            a.flip = side == 1;
            a.a0 = Splat(d, f.P[t.vertex[0]]);
            a.a1 = Splat(d, f.P[t.vertex[1]]);
            a.a2 = Splat(d, f.P[t.vertex[2]]);
            a.n0 = Splat(d, f.N[t.vertex[0]]);
            a.n1 = Splat(d, f.N[t.vertex[1]]);
            a.n2 = Splat(d, f.N[t.vertex[2]]);
            planes();
            break;
    }
}

V3 Interp(VF w0, VF w1, VF w2, const V3& a0, const V3& a1, const V3& a2) {
    return {w0 * a0.x + w1 * a1.x + w2 * a2.x, w0 * a0.y + w1 * a1.y + w2 * a2.y, w0 * a0.z + w1 * a1.z + w2 * a2.z};
}

// The attributes at lanes (fx, fy) relative to the triangle's (minX, minY) (kernels_ref.cpp
// interpolate, lane-wise).
void Attributes(DF d, const TriAttributes& a, VF fx, VF fy, VF out[6]) {
    if (a.kind == TriAttributes::Constant) {
        out[0] = a.c.x, out[1] = a.c.y, out[2] = a.c.z;
        return;
    }
    const VF q = a.qc + a.qx * fx + a.qy * fy;
    const VF u = a.uc + a.ux * fx + a.uy * fy;
    const VF v = a.vc + a.vx * fx + a.vy * fy;
    const VF r = hn::Set(d, 1.0f) / q;
    const VF b1 = u * r, b2 = v * r;
    const VF b0 = hn::Set(d, 1.0f) - b1 - b2;
    const V3 x = Interp(b0, b1, b2, a.a0, a.a1, a.a2);
    out[0] = x.x, out[1] = x.y, out[2] = x.z;
    if (a.kind == TriAttributes::Phong) {
        V3 n = Interp(b0, b1, b2, a.n0, a.n1, a.n2);
        if (a.flip) n = Neg(n);
        out[3] = n.x, out[4] = n.y, out[5] = n.z;
    }
}

template <class T>
void Blend(MF m, VF v, float* p) {
    const DF d;
    hn::Store(hn::IfThenElse(m, v, hn::Load(d, p)), d, p);
}

void BlendU32(MF m, std::uint32_t value, std::uint32_t* p) {
    const DU du;
    const auto mu = hn::RebindMask(du, m);
    hn::Store(hn::IfThenElse(mu, hn::Set(du, value), hn::Load(du, p)), du, p);
}

// The 16-bit coverage mask of a block for a huge triangle, exactly, with 64-bit edge values.
std::uint32_t HugeBlockMask(const raster::ScreenTriangle& t, int xAbs, int yAbs) {
    std::uint32_t mask = 0xFFFF;
    for (int k = 0; k < 3 && mask; ++k) {
        const std::int64_t A = std::int64_t{t.A[k]} * raster::kSubpixelOne, B = std::int64_t{t.B[k]} * raster::kSubpixelOne;
        const std::int64_t e = raster::biasedEdge(t, k, xAbs, yAbs);
        const std::int64_t lo = e + std::min<std::int64_t>(0, 3 * A) + std::min<std::int64_t>(0, 3 * B);
        const std::int64_t hi = e + std::max<std::int64_t>(0, 3 * A) + std::max<std::int64_t>(0, 3 * B);
        if (hi < 0) return 0;
        if (lo >= 0) continue;
        std::uint32_t m = 0;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                if (e + A * i + B * j >= 0) m |= 1u << (4 * j + i);
        mask &= m;
    }
    return mask;
}

void RasterTriangle(const FrameData& f, const TileTask& tile, TileScratch& s, const raster::ScreenTriangle& t) {
    const DF d;
    const DI di;
    const int bx0 = (std::max<int>(t.minX, tile.x0) - tile.x0) >> 2, bx1 = (std::min<int>(t.maxX, tile.x1) - tile.x0) >> 2;
    const int by0 = (std::max<int>(t.minY, tile.y0) - tile.y0) >> 2, by1 = (std::min<int>(t.maxY, tile.y1) - tile.y0) >> 2;
    if (bx0 > bx1 || by0 > by1) return;
    const bool huge = t.flags & raster::ScreenTriangle::kHuge;
    TriAttributes attrs;
    PrepareAttributes(d, f, t, attrs);
    const int nAttr = attrs.kind == TriAttributes::Phong ? 6 : 3;
    const std::uint32_t objectWord = t.object | ((f.twoSided && !t.frontFacing()) ? kBackSide : 0u);
    const VF zc = hn::Set(d, t.z.c), zx = hn::Set(d, t.z.dx), zy = hn::Set(d, t.z.dy);
    const VF zero = hn::Zero(d);

    // Lane offsets of the edge functions within a block: 256·(A·i + B·j), |·| < 2^30.
    VI off[3][kSub];
    VF lx[kSub], ly[kSub];
    for (std::size_t sv = 0; sv < kSub; ++sv) {
        const VI ix = hn::Load(di, kLaneXi + sv * kN), iy = hn::Load(di, kLaneYi + sv * kN);
        for (int k = 0; k < 3; ++k)
            off[k][sv] = hn::Set(di, t.A[k] * 256) * ix + hn::Set(di, t.B[k] * 256) * iy;
        lx[sv] = hn::Load(d, kLaneXf + sv * kN);
        ly[sv] = hn::Load(d, kLaneYf + sv * kN);
    }
    constexpr std::int64_t kClamp = std::int64_t{1} << 30;
    const std::int64_t stepX[3] = {std::int64_t{t.A[0]} * 1024, std::int64_t{t.A[1]} * 1024, std::int64_t{t.A[2]} * 1024};
    for (int by = by0; by <= by1; ++by) {
        const int yAbs = tile.y0 + 4 * by;
        const int xStart = tile.x0 + 4 * bx0;
        std::int64_t e[3];
        for (int k = 0; k < 3; ++k) e[k] = raster::biasedEdge(t, k, xStart, yAbs);
        const VF fy0 = hn::Set(d, static_cast<float>(yAbs - t.minY));
        for (int bx = bx0; bx <= bx1; ++bx, e[0] += stepX[0], e[1] += stepX[1], e[2] += stepX[2]) {
            const int xAbs = tile.x0 + 4 * bx;
            std::uint32_t hugeMask = 0;
            if (huge) {
                hugeMask = HugeBlockMask(t, xAbs, yAbs);
                if (!hugeMask) continue;
            }
            const VI e0 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[0], -kClamp, kClamp)));
            const VI e1 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[1], -kClamp, kClamp)));
            const VI e2 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[2], -kClamp, kClamp)));
            const VF fx0 = hn::Set(d, static_cast<float>(xAbs - t.minX));
            const int base = 16 * (by * kTileBlocks + bx);
            bool any = false;
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                MF cov;
                if (huge) {
                    std::uint8_t bits[8] = {};
                    const std::uint32_t part = (hugeMask >> (sv * kN)) & ((1u << kN) - 1u);
                    bits[0] = static_cast<std::uint8_t>(part & 0xFF);
                    bits[1] = static_cast<std::uint8_t>(part >> 8);
                    cov = hn::LoadMaskBits(d, bits);
                } else {
                    const VI ev = hn::Or(hn::Or(e0 + off[0][sv], e1 + off[1][sv]), e2 + off[2][sv]);
                    cov = hn::RebindMask(d, ev > hn::Set(di, -1));
                }
                if (hn::AllFalse(d, cov)) continue;
                const VF fx = fx0 + lx[sv], fy = fy0 + ly[sv];
                const VF z = zc + zx * fx + zy * fy;
                float* dp = s.depth + base + sv * kN;
                const VF cur = hn::Load(d, dp);
                const MF m = hn::And(cov, hn::And(z < cur, z >= zero));
                if (hn::AllFalse(d, m)) continue;
                any = true;
                hn::Store(hn::IfThenElse(m, z, cur), d, dp);
                BlendU32(m, objectWord, s.object + base + sv * kN);
                BlendU32(m, t.face, s.face + base + sv * kN);
                VF a[6];
                Attributes(d, attrs, fx, fy, a);
                for (int c = 0; c < nAttr; ++c) Blend<float>(m, a[c], s.attr[c] + base + sv * kN);
            }
            if (any) s.touched[(by * kTileBlocks + bx) >> 6] |= std::uint64_t{1} << ((by * kTileBlocks + bx) & 63);
        }
    }
}

void RasterTile(const FrameData& f, const TileTask& tile, TileScratch& s) {
    const DF d;
    const VF one = hn::Set(d, 1.0f);
    for (int i = 0; i < kTilePixels; i += static_cast<int>(kN)) hn::Store(one, d, s.depth + i);
    s.touched[0] = s.touched[1] = s.touched[2] = s.touched[3] = 0;
    for (const raster::ScreenTriangle* t : s.list) RasterTriangle(f, tile, s, *t);
}

// ---------------------------------------------------------------------------------------------
// The resolve pass.

// The unit normal of Phong pixels from the stored normal n (kernels_ref.cpp phongNormal); lanes
// whose n is 0 take the face's normal (flipped on back faces), looked up one by one.
V3 PhongNormal(DF d, const FrameData& f, const V3& n, MF lanes, const std::uint32_t* face, const std::uint32_t* object) {
    const VF len = hn::Sqrt(Dot(n, n));
    const MF ok = len > hn::Zero(d);
    V3 N = Scale(n, hn::Set(d, 1.0f) / len);
    if (!hn::AllTrue(d, hn::Or(ok, hn::Not(lanes)))) {
        alignas(64) float x[kN], y[kN], z[kN];
        hn::Store(N.x, d, x);
        hn::Store(N.y, d, y);
        hn::Store(N.z, d, z);
        alignas(64) float okBits[kN];
        hn::Store(hn::IfThenElseZero(ok, hn::Set(d, 1.0f)), d, okBits);
        for (std::size_t i = 0; i < kN; ++i) {
            if (okBits[i] != 0.0f) continue;
            Vec3 fn = faceNormalWorld(f, face[i]);
            if (object[i] & kBackSide) fn = -fn;
            x[i] = fn.x, y[i] = fn.y, z[i] = fn.z;
        }
        N = {hn::Load(d, x), hn::Load(d, y), hn::Load(d, z)};
    }
    return N;
}

void ResolveTile(const FrameData& f, const TileTask& tile, const TileScratch& s, Image& img, IdBuffers* ids) {
    const DF d;
    const DU du;
    const D8 d8;
    const VF half = hn::Set(d, 0.5f), oneF = hn::Set(d, 1.0f);
    const std::uint8_t* bg = f.backgroundBytes;
    std::uint8_t bgRow[12];
    for (int i = 0; i < 4; ++i) std::memcpy(bgRow + 3 * i, bg, 3);
    const int W = img.width;
    const int blocksX = (tile.x1 - tile.x0) / 4 + 1, blocksY = (tile.y1 - tile.y0) / 4 + 1;
    NoSink sink;
    for (int by = 0; by < blocksY; ++by)
        for (int bx = 0; bx < blocksX; ++bx) {
            const int xAbs = tile.x0 + 4 * bx, yAbs = tile.y0 + 4 * by;
            const int cols = std::min(4, tile.x1 - xAbs + 1), rows = std::min(4, tile.y1 - yAbs + 1);
            const int block = by * kTileBlocks + bx;
            const int base = 16 * block;
            if (ids) {
                for (int j = 0; j < rows; ++j)
                    for (int i = 0; i < cols; ++i) {
                        const int k = base + 4 * j + i;
                        const std::size_t p = static_cast<std::size_t>(yAbs + j) * W + xAbs + i;
                        const bool hit = s.depth[k] < 1.0f;
                        ids->object[p] = hit ? (s.object[k] & ~kBackSide) : IdBuffers::kNone;
                        ids->face[p] = hit ? s.face[k] : IdBuffers::kNone;
                    }
            }
            if (!((s.touched[block >> 6] >> (block & 63)) & 1)) {
                for (int j = 0; j < rows; ++j)
                    std::memcpy(img.pixel(xAbs, yAbs + j), bgRow, static_cast<std::size_t>(3 * cols));
                continue;
            }
            alignas(64) std::uint8_t out[48];
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                const int k0 = base + static_cast<int>(sv * kN);
                const MF covered = hn::Load(d, s.depth + k0) < oneF;
                V3 c = Splat(d, f.background);
                MF remaining = covered;
                const VU words = hn::And(hn::Load(du, s.object + k0), hn::Set(du, ~kBackSide));
                while (!hn::AllFalse(d, remaining)) {
                    const std::uint32_t oi = s.object[k0 + hn::FindFirstTrue(d, remaining)] & ~kBackSide;
                    const MF mine = hn::And(remaining, hn::RebindMask(d, words == hn::Set(du, oi)));
                    remaining = hn::AndNot(mine, remaining);
                    const ObjectFrame& o = f.objects[oi];
                    V3 col;
                    const V3 a{hn::Load(d, s.attr[0] + k0), hn::Load(d, s.attr[1] + k0), hn::Load(d, s.attr[2] + k0)};
                    if (o.shading != ShadingMode::Phong) {
                        col = f.output == Output::Color ? a : Add(Scale(a, half), Splat(d, Vec3(0.5f)));
                    } else {
                        const V3 n{hn::Load(d, s.attr[3] + k0), hn::Load(d, s.attr[4] + k0), hn::Load(d, s.attr[5] + k0)};
                        const V3 N = PhongNormal(d, f, n, mine, s.face + k0, s.object + k0);
                        col = f.output == Output::Color ? Shade(d, f, o, a, N, sink) : Add(Scale(N, half), Splat(d, Vec3(0.5f)));
                    }
                    c = Select(mine, col, c);
                }
                const auto r8 = hn::DemoteTo(d8, ToByte(d, c.x, f.srgb));
                const auto g8 = hn::DemoteTo(d8, ToByte(d, c.y, f.srgb));
                const auto b8 = hn::DemoteTo(d8, ToByte(d, c.z, f.srgb));
                hn::StoreInterleaved3(r8, g8, b8, d8, out + 3 * sv * kN);
            }
            for (int j = 0; j < rows; ++j) std::memcpy(img.pixel(xAbs, yAbs + j), out + 12 * j, static_cast<std::size_t>(3 * cols));
        }
}

// ---------------------------------------------------------------------------------------------
// The probe's and the tests' entries: one point or one pixel through the same functions.

void InterpolateOne(const FrameData& f, const raster::ScreenTriangle& t, int x, int y, float attr[6]) {
    const DF d;
    TriAttributes a;
    PrepareAttributes(d, f, t, a);
    VF out[6];
    Attributes(d, a, hn::Set(d, static_cast<float>(x - t.minX)), hn::Set(d, static_cast<float>(y - t.minY)), out);
    const int n = a.kind == TriAttributes::Phong ? 6 : 3;
    for (int c = 0; c < n; ++c) attr[c] = hn::GetLane(out[c]);
    for (int c = n; c < 6; ++c) attr[c] = 0.0f;
}

Rgb EvaluateOne(const FrameData& f, const ObjectFrame& o, Vec3 P, Vec3 N, SurfacePoint& at, std::vector<LightTerms>& terms) {
    const DF d;
    at.P = P;
    at.N = N;
    Lane0Sink sink{&at, &terms};
    return Lane0(Shade(d, f, o, Splat(d, P), Splat(d, N), sink));
}

Vec3 PhongNormalOne(const FrameData& f, Vec3 n, std::uint32_t face, bool back) {
    const DF d;
    std::uint32_t faces[kN], objects[kN];
    for (std::size_t i = 0; i < kN; ++i) faces[i] = face, objects[i] = back ? kBackSide : 0u;
    return Lane0(PhongNormal(d, f, Splat(d, n), hn::FirstN(d, 1), faces, objects));
}

void ToBytesN(const float* rgb, std::size_t n, bool srgb, std::uint8_t* out) {
    const DF d;
    const DI di;
    alignas(64) float in[kN];
    alignas(64) std::int32_t b[kN];
    const std::size_t total = 3 * n;
    for (std::size_t i = 0; i < total; i += kN) {
        const std::size_t m = std::min(kN, total - i);
        for (std::size_t k = 0; k < kN; ++k) in[k] = rgb[i + std::min(k, m - 1)];
        hn::Store(ToByte(d, hn::Load(d, in), srgb), di, b);
        for (std::size_t k = 0; k < m; ++k) out[i + k] = static_cast<std::uint8_t>(b[k]);
    }
}

void PowN(const float* x, float n, std::size_t count, float* out) {
    const DF d;
    alignas(64) float in[kN], r[kN];
    for (std::size_t i = 0; i < count; i += kN) {
        const std::size_t m = std::min(kN, count - i);
        for (std::size_t k = 0; k < kN; ++k) in[k] = x[i + std::min(k, m - 1)];
        hn::Store(Pow(d, hn::Load(d, in), n), d, r);
        for (std::size_t k = 0; k < m; ++k) out[i + k] = r[k];
    }
}

}  // namespace

const KernelTable* Table() {
    static const KernelTable table{targetName(), ShadePoints, RasterTile,  ResolveTile, InterpolateOne,
                                   EvaluateOne,  PhongNormalOne, ToBytesN, PowN};
    return &table;
}

}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace shadelab::detail {

HWY_EXPORT(Table);

const std::vector<const KernelTable*>& simdKernels() {
    static const std::vector<const KernelTable*> tables = [] {
        std::vector<const KernelTable*> v;
        // Each target this CPU supports, best first: ask the dispatcher for one target at a time.
        for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
            hwy::SetSupportedTargetsForTest(target);
            v.push_back(HWY_DYNAMIC_DISPATCH(Table)());
        }
        hwy::SetSupportedTargetsForTest(0);
        return v;
    }();
    return tables;
}

}  // namespace shadelab::detail
#endif
