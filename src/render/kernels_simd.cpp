// The fast path: the tile stage and the lighting of points in SIMD, over 4 × 4 pixel blocks.
//
// One source, compiled by Highway for each x86 target (AVX-512, AVX2, SSE4, and a one-lane
// scalar fallback) and chosen at run time. A block is 16 lanes: one vector on AVX-512, two on
// AVX2, four on SSE4. The geometry's arithmetic is the reference's (src/render/kernels_ref.cpp)
// operation for operation — the same order, IEEE division and square root, no fused
// multiply-add — so coverage, depth, weights, positions and normals give the same bits. The
// shading is the reference's own: the templates of shadelab/detail/local_model-inl.h (one
// light's terms of eq. 10.7, the microfacet D, G, F), included below into each target's
// namespace and instantiated for packs of lanes, differing from the scalar instance only in
// `Pow`/`Exp` below, with a stated error, in place of libm's. The output is the same on every
// target, and within 1/255 of the reference (tests/render/fastpath_test.cpp, every microfacet
// branch).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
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
// < 6·10⁻⁹ relative). x^n = 2^(n·log2 x), or for whole n ≤ 1024 binary powering. The errors
// against libm are measured by tests/unit/fastmath_test.cpp and stated in docs/rasterizer.md;
// results below 2⁻¹²⁵ are flushed to 0. powSafe's conventions: x^0 = 1, and 0 for x ≤ 0.

HWY_INLINE VF Log2(DF d, VF x) {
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

HWY_INLINE VF Exp2(DF d, VF y) {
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

// powSafe(x, n) with n the same in every lane. Whole exponents up to 1024 (shininess and spot
// exponents nearly always are) by binary powering: ⌊log2 n⌋ squarings and a product per set bit,
// relative error below n·2⁻²⁴; others as 2^(n·log2 x).
HWY_INLINE VF Pow(DF d, VF x, float n) {
    if (n == 0.0f) return hn::Set(d, 1.0f);
    const VF positive = hn::IfThenZeroElse(x <= hn::Zero(d), x);
    if (n == static_cast<float>(static_cast<int>(n)) && n > 0.0f && n <= 1024.0f) {
        unsigned e = static_cast<unsigned>(n);
        VF base = positive, r = hn::Set(d, 1.0f);
        bool first = true;
        for (;;) {
            if (e & 1u) {
                r = first ? base : r * base;
                first = false;
            }
            e >>= 1;
            if (!e) break;
            base = base * base;
        }
        return r;
    }
    const VF r = Exp2(d, hn::Set(d, n) * Log2(d, x));
    return hn::IfThenZeroElse(x <= hn::Zero(d), r);
}

// e^x = 2^(x·log2 e).
HWY_INLINE VF Exp(DF d, VF x) { return Exp2(d, x * hn::Set(d, 1.44269504088896341f)); }

// ---------------------------------------------------------------------------------------------
// Packs: K vectors handled as one value, so that K independent dependency chains run
// interleaved. Shading one 16-lane vector is a chain of ~40 dependent operations through
// square roots, divisions and the power series; alone it leaves the FP units mostly idle.

template <int K>
struct Pk {
    VF v[K];
};
template <int K>
struct Mk {
    MF m[K];
};

template <int K>
HWY_INLINE Pk<K> C(float x) {
    Pk<K> r;
    const VF s = hn::Set(DF(), x);
    for (int k = 0; k < K; ++k) r.v[k] = s;
    return r;
}
template <int K>
HWY_INLINE Pk<K> operator+(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = a.v[k] + b.v[k];
    return r;
}
template <int K>
HWY_INLINE Pk<K> operator-(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = a.v[k] - b.v[k];
    return r;
}
template <int K>
HWY_INLINE Pk<K> operator*(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = a.v[k] * b.v[k];
    return r;
}
template <int K>
HWY_INLINE Pk<K> operator/(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = a.v[k] / b.v[k];
    return r;
}
template <int K>
HWY_INLINE Pk<K> Neg(const Pk<K>& a) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::Neg(a.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> Sqrt(const Pk<K>& a) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::Sqrt(a.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> Min(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::Min(a.v[k], b.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> Max(const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::Max(a.v[k], b.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> Pow(const Pk<K>& x, float n) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = Pow(DF(), x.v[k], n);
    return r;
}
template <int K>
HWY_INLINE Pk<K> Exp(const Pk<K>& x) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = Exp(DF(), x.v[k]);
    return r;
}
#define SHADELAB_PK_COMPARE(op)                                   \
    template <int K>                                              \
    HWY_INLINE Mk<K> operator op(const Pk<K>& a, const Pk<K>& b) {           \
        Mk<K> r;                                                  \
        for (int k = 0; k < K; ++k) r.m[k] = a.v[k] op b.v[k];    \
        return r;                                                 \
    }
SHADELAB_PK_COMPARE(<)
SHADELAB_PK_COMPARE(>)
SHADELAB_PK_COMPARE(<=)
SHADELAB_PK_COMPARE(>=)
SHADELAB_PK_COMPARE(==)
#undef SHADELAB_PK_COMPARE
template <int K>
HWY_INLINE Mk<K> And(const Mk<K>& a, const Mk<K>& b) {
    Mk<K> r;
    for (int k = 0; k < K; ++k) r.m[k] = hn::And(a.m[k], b.m[k]);
    return r;
}
template <int K>
HWY_INLINE Mk<K> Or(const Mk<K>& a, const Mk<K>& b) {
    Mk<K> r;
    for (int k = 0; k < K; ++k) r.m[k] = hn::Or(a.m[k], b.m[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> IfThenElse(const Mk<K>& m, const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::IfThenElse(m.m[k], a.v[k], b.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> IfThenElseZero(const Mk<K>& m, const Pk<K>& a) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::IfThenElseZero(m.m[k], a.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> IfThenZeroElse(const Mk<K>& m, const Pk<K>& a) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::IfThenZeroElse(m.m[k], a.v[k]);
    return r;
}
template <int K>
HWY_INLINE float Lane0(const Pk<K>& a) {
    return hn::GetLane(a.v[0]);
}

// ---------------------------------------------------------------------------------------------
// Small vector helpers in the reference's order.

template <int K>
struct V3 {
    Pk<K> x, y, z;
};

template <int K>
HWY_INLINE V3<K> Splat(Vec3 v) {
    return {C<K>(v.x), C<K>(v.y), C<K>(v.z)};
}
template <int K>
HWY_INLINE Pk<K> Dot(const V3<K>& a, const V3<K>& b) {  // ((ax·bx + ay·by) + az·bz), as glm::dot
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <int K>
HWY_INLINE V3<K> Add(const V3<K>& a, const V3<K>& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <int K>
HWY_INLINE V3<K> Sub(const V3<K>& a, const V3<K>& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <int K>
HWY_INLINE V3<K> Scale(const V3<K>& a, const Pk<K>& s) {
    return {a.x * s, a.y * s, a.z * s};
}
template <int K>
HWY_INLINE V3<K> Neg(const V3<K>& a) {
    return {Neg(a.x), Neg(a.y), Neg(a.z)};
}
template <int K>
HWY_INLINE V3<K> Select(const Mk<K>& m, const V3<K>& a, const V3<K>& b) {
    return {IfThenElse(m, a.x, b.x), IfThenElse(m, a.y, b.y), IfThenElse(m, a.z, b.z)};
}
template <int K>
HWY_INLINE V3<K> SelectOrZero(const Mk<K>& m, const V3<K>& a) {
    return {IfThenElseZero(m, a.x), IfThenElseZero(m, a.y), IfThenElseZero(m, a.z)};
}
template <int K>
HWY_INLINE Vec3 Lane0(const V3<K>& v) {
    return {Lane0(v.x), Lane0(v.y), Lane0(v.z)};
}
// saturate(): x < 0 → 0, x > 1 → 1, else x (NaN passes, as in the reference).
template <int K>
HWY_INLINE Pk<K> Saturate(const Pk<K>& x) {
    const Pk<K> zero = C<K>(0.0f), one = C<K>(1.0f);
    return IfThenElse(x < zero, zero, IfThenElse(x > one, one, x));
}

// ---------------------------------------------------------------------------------------------
// Eq. 10.7 at the points in the lanes: the templates of shadelab/detail/local_model-inl.h,
// compiled here for this target with a pack as their lane type (what they ask of it:
// local_model.h).

template <int K>
HWY_INLINE Pk<K> operator-(const Pk<K>& a) {
    return Neg(a);
}
template <int K>
HWY_INLINE V3<K> operator+(const V3<K>& a, const V3<K>& b) {
    return Add(a, b);
}
template <int K>
HWY_INLINE V3<K> operator-(const V3<K>& a, const V3<K>& b) {
    return Sub(a, b);
}
template <int K>
HWY_INLINE V3<K> operator-(const V3<K>& a) {
    return Neg(a);
}
template <int K>
HWY_INLINE V3<K> operator*(const V3<K>& a, const Pk<K>& s) {
    return Scale(a, s);
}
template <int K>
HWY_INLINE Pk<K> laneOf(const Pk<K>*, float x) {
    return C<K>(x);
}
template <int K>
HWY_INLINE V3<K> laneOf(const V3<K>*, const Vec3& v) {
    return Splat<K>(v);
}
template <int K>
HWY_INLINE Pk<K> Select(const Mk<K>& m, const Pk<K>& a, const Pk<K>& b) {
    return IfThenElse(m, a, b);
}
template <int K>
HWY_INLINE Pk<K> SelectZero(const Mk<K>& m, const Pk<K>& a) {
    return IfThenElseZero(m, a);
}
template <int K>
HWY_INLINE V3<K> SelectZero(const Mk<K>& m, const V3<K>& a) {
    return SelectOrZero(m, a);
}
template <int K>
HWY_INLINE Pk<K> ZeroIf(const Mk<K>& m, const Pk<K>& a) {
    return IfThenZeroElse(m, a);
}

using lanes::kMinCos;
using lanes::LightConstants;
using lanes::ModelConstants;

#include <shadelab/detail/local_model-inl.h>  // NOLINT(bugprone-suspicious-include): once per target


// One light's terms at the lanes' points (lane 0 of each is what the probe records), and
// whether render.shadows found the light blocked there.
template <int K>
struct LaneTerms : LightTermsOf<Pk<K>, V3<K>> {
    Pk<K> shadowed;  ///< 1 where render.shadows found the light blocked, else 0
};

struct NoSink {
    static constexpr bool kRecords = false;
    template <int K>
    void view(const V3<K>&) {}
    template <int K>
    void light(int, const LaneTerms<K>&) {}
};

struct Lane0Sink {
    static constexpr bool kRecords = true;
    SurfacePoint* at;
    std::vector<LightTerms>* terms;
    template <int K>
    void view(const V3<K>& V) {
        at->V = Lane0(V);
    }
    template <int K>
    void light(int index, const LaneTerms<K>& t) {
        LightTerms r;
        r.index = index;
        r.inc.L = Lane0(t.L);
        r.inc.distance = Lane0(t.distance);
        r.inc.fAtt = Lane0(t.fAtt);
        r.inc.fSpot = Lane0(t.fSpot);
        r.R = Lane0(t.R);
        r.H = Lane0(t.H);
        r.NoL = Lane0(t.NoL);
        r.RoV = Lane0(t.RoV);
        r.NoH = Lane0(t.NoH);
        r.NoV = Lane0(t.NoV);
        r.VoH = Lane0(t.VoH);
        r.specFactor = Lane0(t.specFactor);
        r.D = Lane0(t.D);
        r.G = Lane0(t.G);
        r.F = Lane0(t.F);
        r.orenNayar = Lane0(t.orenNayar);
        r.ambient = Lane0(t.ambient);
        r.diffuse = Lane0(t.diffuse);
        r.specular = Lane0(t.specular);
        r.shadowed = Lane0(t.shadowed) > 0.5f;
        terms->push_back(r);
    }
};

// The unclamped colour at the lanes' points (N unit, already flipped); V from P.
// render.shadows: the lanes whose point light li cannot reach (FrameData::shadowed, one
// occlusion query a lane: the same answers as the reference's, point for point).
// `faces` (Phong pixels): each lane's global face, K pointers to kN each, for
// FrameData::shadowedFrom; null for points not on one face (vertices).
template <int K>
Mk<K> Blocked(const FrameData& f, const ObjectFrame& o, std::size_t li, const V3<K>& P, const Mk<K>& lit,
              const std::uint32_t* const* faces) {
    const DF d;
    alignas(64) float x[K * kN], y[K * kN], z[K * kN], b[K * kN], ask[K * kN];
    for (int k = 0; k < K; ++k) {
        hn::Store(P.x.v[k], d, x + k * kN);
        hn::Store(P.y.v[k], d, y + k * kN);
        hn::Store(P.z.v[k], d, z + k * kN);
        hn::Store(hn::IfThenElseZero(lit.m[k], hn::Set(d, 1.0f)), d, ask + k * kN);
    }
    // Only where the light faces the point (N·L > 0), as shadePoint asks.
    const auto oi = static_cast<std::uint32_t>(&o - f.objects.data());
    for (std::size_t j = 0; j < K * kN; ++j) {
        if (!(ask[j] > 0.0f)) {
            b[j] = 0.0f;
            continue;
        }
        const Vec3 at(x[j], y[j], z[j]);
        const bool blocked = faces ? f.shadowedFrom(li, at, oi, faces[j / kN][j % kN]) : f.shadowed(li, at);
        b[j] = blocked ? 1.0f : 0.0f;
    }
    Mk<K> m;
    for (int k = 0; k < K; ++k) m.m[k] = hn::Gt(hn::Load(d, b + k * kN), hn::Zero(d));
    return m;
}

// `terms`: the part of the sum (shadePoint's); `texel` (textured Phong pixels): each lane's
// texel, by which Kd is scaled, Kd·Id becoming (Kd·T)·Id as shadePoint's material copy has it.
// kTextured false (terms All, no texel: every untextured surface) compiles neither in.
template <ReflectionModel kModel, int K, bool kTextured, class Sink>
V3<K> ShadeModel(const FrameData& f, const ObjectFrame& o, const V3<K>& P, const V3<K>& N, Sink& sink,
                 const std::uint32_t* const* faces, Terms terms, const V3<K>* texel) {
    if constexpr (!kTextured) terms = Terms::All, texel = nullptr;
    const Pk<K> zero = C<K>(0.0f), one = C<K>(1.0f);
    V3<K> V;
    if (f.viewer == Viewer::Infinite) {
        V = Splat<K>(f.backward);
    } else {
        const V3<K> e = Sub(Splat<K>(f.eye), P);
        V = Scale(e, one / Sqrt(Dot(e, e)));
    }
    if constexpr (Sink::kRecords) sink.view(V);
    V3<K> I = kTextured && terms == Terms::Diffuse ? Splat<K>(Vec3(0.0f)) : Splat<K>(o.globalTerm);
    const ModelConstants mc{o.material.shininess, o.material.roughness, o.onA, o.onB, o.alpha, o.material.ks, o.reflection.microfacet};
    const std::size_t nl = f.lights.size();
    for (std::size_t li = 0; li < nl; ++li) {
        const LightConstants& lp = f.lightParams[o.firstLight + li];
        LaneTerms<K> t;
        // Kd·Id; a texel's Kd·T formed here, per light, from memory: held across the loop it
        // would take six registers from the untextured path.
        const auto kdid = [&] {
            if (kTextured && texel)
                return V3<K>{(C<K>(o.material.kd.x) * texel->x) * C<K>(lp.id.r), (C<K>(o.material.kd.y) * texel->y) * C<K>(lp.id.g),
                             (C<K>(o.material.kd.z) * texel->z) * C<K>(lp.id.b)};
            return Splat<K>(lp.kdid);
        };
        lightTermsOf<kModel, Sink::kRecords>(t, P, N, V, lp, mc, kdid);
        const Mk<K> lit = t.NoL > zero;
        if constexpr (Sink::kRecords) t.shadowed = zero;
        bool anyLit = false;  // asked only with shadows on: the unshadowed path pays nothing
        if (lp.shadows)
            for (int kk = 0; kk < K; ++kk) anyLit = anyLit || !hn::AllFalse(DF(), lit.m[kk]);
        if (anyLit) {  // blocked: no diffuse or specular term (shadePoint's zeros, lane-wise)
            const Mk<K> blocked = Blocked<K>(f, o, li, P, lit, faces);
            t.diffuse = {IfThenZeroElse(blocked, t.diffuse.x), IfThenZeroElse(blocked, t.diffuse.y), IfThenZeroElse(blocked, t.diffuse.z)};
            t.specular = {IfThenZeroElse(blocked, t.specular.x), IfThenZeroElse(blocked, t.specular.y),
                          IfThenZeroElse(blocked, t.specular.z)};
            if constexpr (Sink::kRecords) t.shadowed = IfThenElseZero(blocked, one);
        }
        if (!kTextured || terms == Terms::All) I = Add(I, Add(Add(t.ambient, t.diffuse), t.specular));
        else if (terms == Terms::NoDiffuse) I = Add(I, Add(t.ambient, t.specular));
        else I = Add(I, t.diffuse);
        if constexpr (Sink::kRecords) sink.light(static_cast<int>(li), t);
    }
    return I;
}

// `faces`: as Blocked's (null for vertices and face points).
template <bool kTextured, int K, class Sink>
V3<K> ShadeAs(const FrameData& f, const ObjectFrame& o, const V3<K>& P, const V3<K>& N, Sink& sink,
              const std::uint32_t* const* faces, Terms terms, const V3<K>* texel) {
    switch (o.reflection.model) {
        case ReflectionModel::Lambert: return ShadeModel<ReflectionModel::Lambert, K, kTextured>(f, o, P, N, sink, faces, terms, texel);
        case ReflectionModel::Phong: return ShadeModel<ReflectionModel::Phong, K, kTextured>(f, o, P, N, sink, faces, terms, texel);
        case ReflectionModel::BlinnPhong: return ShadeModel<ReflectionModel::BlinnPhong, K, kTextured>(f, o, P, N, sink, faces, terms, texel);
        case ReflectionModel::CookTorrance: return ShadeModel<ReflectionModel::CookTorrance, K, kTextured>(f, o, P, N, sink, faces, terms, texel);
        case ReflectionModel::OrenNayar: return ShadeModel<ReflectionModel::OrenNayar, K, kTextured>(f, o, P, N, sink, faces, terms, texel);
    }
    return Splat<K>(Vec3(0.0f));
}

template <int K, class Sink>
V3<K> Shade(const FrameData& f, const ObjectFrame& o, const V3<K>& P, const V3<K>& N, Sink& sink,
            const std::uint32_t* const* faces = nullptr, Terms terms = Terms::All, const V3<K>* texel = nullptr) {
    if (terms != Terms::All || texel) return ShadeAs<true>(f, o, P, N, sink, faces, terms, texel);
    return ShadeAs<false>(f, o, P, N, sink, faces, terms, texel);
}

// The pixel value: clamp (NaN → 0), optional sRGB, then round(255·c) half away from zero, as
// shade.cpp's toByte.
HWY_INLINE VI ToByte(DF d, VF c, bool srgb) {
    const DI di;
    VF v = hn::Min(hn::Max(c, hn::Zero(d)), hn::Set(d, 1.0f));  // Max(NaN, 0) is 0 on every target
    if (srgb) {
        const VF lin = hn::Set(d, 12.92f) * v;
        const VF gam = hn::Set(d, 1.055f) * Pow(d, v, 1.0f / 2.4f) - hn::Set(d, 0.055f);
        v = hn::IfThenElse(v <= hn::Set(d, 0.0031308f), lin, gam);
    }
    // For x = 255·v in [0, 255], lround(x) = trunc(x + 0.49999997f) (the float below ½), checked
    // for every float v in [0, 1]; x + 0.5f would round 0.49999997 up to 1.
    const VF x = hn::Set(d, 255.0f) * v;
    return hn::ConvertTo(di, x + hn::Set(d, 0.49999997f));  // ConvertTo truncates
}

// ---------------------------------------------------------------------------------------------
// Lighting points (Gouraud vertices, flat faces), two vectors at a time.

void ShadePoints(const FrameData& f, const ObjectFrame& o, const Vec3* P, const Vec3* N, bool flip, std::size_t n, Terms terms,
                 Rgb* out) {
    constexpr int K = 2;
    constexpr std::size_t kStep = K * kN;
    const DF d;
    NoSink sink;
    alignas(64) float tail[6][kStep];
    alignas(64) float res[3][kStep];
    for (std::size_t i = 0; i < n; i += kStep) {
        V3<K> p, nn;
        const std::size_t left = n - i;
        if (left >= kStep) {
            for (int k = 0; k < K; ++k) {
                hn::LoadInterleaved3(d, &P[i + k * kN].x, p.x.v[k], p.y.v[k], p.z.v[k]);
                hn::LoadInterleaved3(d, &N[i + k * kN].x, nn.x.v[k], nn.y.v[k], nn.z.v[k]);
            }
        } else {  // the last, partial step: pad with the last point
            for (std::size_t j = 0; j < kStep; ++j) {
                const std::size_t src = i + std::min(j, left - 1);
                for (int c = 0; c < 3; ++c) {
                    tail[c][j] = P[src][c];
                    tail[3 + c][j] = N[src][c];
                }
            }
            for (int k = 0; k < K; ++k) {
                p.x.v[k] = hn::Load(d, tail[0] + k * kN), p.y.v[k] = hn::Load(d, tail[1] + k * kN);
                p.z.v[k] = hn::Load(d, tail[2] + k * kN), nn.x.v[k] = hn::Load(d, tail[3] + k * kN);
                nn.y.v[k] = hn::Load(d, tail[4] + k * kN), nn.z.v[k] = hn::Load(d, tail[5] + k * kN);
            }
        }
        if (flip) nn = Neg(nn);
        const V3<K> I = Shade(f, o, p, nn, sink, nullptr, terms);
        const V3<K> c{Saturate(I.x), Saturate(I.y), Saturate(I.z)};
        if (left >= kStep) {
            for (int k = 0; k < K; ++k) hn::StoreInterleaved3(c.x.v[k], c.y.v[k], c.z.v[k], d, &out[i + k * kN].x);
        } else {
            for (int k = 0; k < K; ++k) {
                hn::Store(c.x.v[k], d, res[0] + k * kN);
                hn::Store(c.y.v[k], d, res[1] + k * kN);
                hn::Store(c.z.v[k], d, res[2] + k * kN);
            }
            for (std::size_t j = 0; j < left; ++j) out[i + j] = {res[0][j], res[1][j], res[2][j]};
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The vertex stage (kernels_ref.cpp transformVertices, lane-wise; the window transform in double
// as raster::projectVertex does it).

// X or Y in 1/256 px from the NDC coordinate: (n + 1)·½·size or (1 − n)·½·size, snapped half
// away from zero.
HWY_INLINE VI SnapWindow(DF d, VF ndc, double size, bool flipY) {
#if HWY_TARGET == HWY_SCALAR
    (void)d;
    const double n = static_cast<double>(hn::GetLane(ndc));
    const double w = (flipY ? (1.0 - n) : (n + 1.0)) * 0.5 * size * static_cast<double>(raster::kSubpixelOne);
    return hn::Set(DI(), static_cast<std::int32_t>(w < 0.0 ? w - 0.5 : w + 0.5));
#else
    const hn::Half<DF> dh;
    const hn::Rebind<double, hn::Half<DF>> dd;
    const hn::Rebind<std::int32_t, hn::Rebind<double, hn::Half<DF>>> di32;
    auto half = [&](hn::Vec<hn::Half<DF>> v) {
        const auto n = hn::PromoteTo(dd, v);
        const auto one = hn::Set(dd, 1.0);
        const auto w = (flipY ? (one - n) : (n + one)) * hn::Set(dd, 0.5) * hn::Set(dd, size) *
                       hn::Set(dd, static_cast<double>(raster::kSubpixelOne));
        const auto r = hn::IfThenElse(w < hn::Zero(dd), w - hn::Set(dd, 0.5), w + hn::Set(dd, 0.5));
        return hn::DemoteTo(di32, r);  // truncation toward zero
    };
    return hn::Combine(DI(), half(hn::UpperHalf(dh, ndc)), half(hn::LowerHalf(dh, ndc)));
#endif
}

void TransformVertices(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e) {
    const DF d;
    const DI di;
    const hn::Rebind<std::uint8_t, DI> d8;
    const Mesh& mesh = *o.mesh;
    const Vec3* positions = mesh.positions.data();
    const Vec3* normals = o.normals->data();
    const Mat4& M = o.model;
    const Mat3& nm = o.normalMatrix;
    const Mat4& VP = f.viewProj;
    auto S = [&](float v) { return hn::Set(d, v); };
    alignas(64) float in[6][kN];
    alignas(64) float outP[3][kN], outN[3][kN], outProj[4][kN];
    alignas(64) std::uint8_t outOc[kN > 16 ? kN : 16];
    const VF zero = hn::Zero(d), one = S(1.0f), guard = S(f.guard);
    for (std::uint32_t v = b; v < e; v += kN) {
        const std::size_t left = e - v;
        VF px, py, pz, nx, ny, nz;
        if (left >= kN) {
            hn::LoadInterleaved3(d, &positions[v].x, px, py, pz);
            hn::LoadInterleaved3(d, &normals[v].x, nx, ny, nz);
        } else {
            for (std::size_t k = 0; k < kN; ++k) {
                const std::size_t src = v + std::min(k, left - 1);
                for (int c = 0; c < 3; ++c) in[c][k] = positions[src][c], in[3 + c][k] = normals[src][c];
            }
            px = hn::Load(d, in[0]), py = hn::Load(d, in[1]), pz = hn::Load(d, in[2]);
            nx = hn::Load(d, in[3]), ny = hn::Load(d, in[4]), nz = hn::Load(d, in[5]);
        }
        // World position and unit normal.
        const VF Px = S(M[0][0]) * px + S(M[1][0]) * py + S(M[2][0]) * pz + S(M[3][0]);
        const VF Py = S(M[0][1]) * px + S(M[1][1]) * py + S(M[2][1]) * pz + S(M[3][1]);
        const VF Pz = S(M[0][2]) * px + S(M[1][2]) * py + S(M[2][2]) * pz + S(M[3][2]);
        const VF qx = S(nm[0][0]) * nx + S(nm[1][0]) * ny + S(nm[2][0]) * nz;
        const VF qy = S(nm[0][1]) * nx + S(nm[1][1]) * ny + S(nm[2][1]) * nz;
        const VF qz = S(nm[0][2]) * nx + S(nm[1][2]) * ny + S(nm[2][2]) * nz;
        const VF len = hn::Sqrt(qx * qx + qy * qy + qz * qz);
        const MF hasLength = len > zero;
        const VF inv = one / len;
        const VF Nx = hn::IfThenElseZero(hasLength, qx * inv), Ny = hn::IfThenElseZero(hasLength, qy * inv),
                 Nz = hn::IfThenElseZero(hasLength, qz * inv);
        // Clip position, outcode, window position.
        const VF cx = S(VP[0][0]) * Px + S(VP[1][0]) * Py + S(VP[2][0]) * Pz + S(VP[3][0]);
        const VF cy = S(VP[0][1]) * Px + S(VP[1][1]) * Py + S(VP[2][1]) * Pz + S(VP[3][1]);
        const VF cz = S(VP[0][2]) * Px + S(VP[1][2]) * Py + S(VP[2][2]) * Pz + S(VP[3][2]);
        const VF cw = S(VP[0][3]) * Px + S(VP[1][3]) * Py + S(VP[2][3]) * Pz + S(VP[3][3]);
        const MF finite = hn::And(hn::And(hn::IsFinite(cx), hn::IsFinite(cy)), hn::And(hn::IsFinite(cz), hn::IsFinite(cw)));
        const VF gw = guard * cw;
        auto bit = [&](MF m, int value) { return hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, value)); };
        VI oc = hn::Or(hn::Or(bit(cz + cw < zero, 1), bit(cw - cz < zero, 2)),
                       hn::Or(hn::Or(bit(gw - cx < zero, 4), bit(gw + cx < zero, 8)),
                              hn::Or(bit(gw - cy < zero, 16), bit(gw + cy < zero, 32))));
        oc = hn::IfThenElse(hn::RebindMask(di, finite), oc, hn::Set(di, kInvalidVertex));
        const VF invW = one / cw;
        const VF xn = cx * invW, yn = cy * invW, zn = cz * invW;
        const auto inside = hn::RebindMask(d, oc == hn::Zero(di));
        const VI X = hn::IfThenElse(hn::RebindMask(di, inside), SnapWindow(d, xn, static_cast<double>(f.width), false),
                                    hn::Set(di, kOutsideX));
        const VI Y = hn::IfThenElseZero(hn::RebindMask(di, inside), SnapWindow(d, yn, static_cast<double>(f.height), true));
        const VF z = hn::IfThenElseZero(inside, (zn + one) * S(0.5f));
        const VF invWOut = hn::IfThenElseZero(inside, invW);

        const std::uint32_t g = o.firstVertex + v;
        const std::size_t n = std::min<std::size_t>(kN, left);
        if (n == kN) {
            hn::StoreInterleaved3(Px, Py, Pz, d, &f.P[g].x);
            hn::StoreInterleaved3(Nx, Ny, Nz, d, &f.N[g].x);
            hn::StoreInterleaved4(hn::BitCast(d, X), hn::BitCast(d, Y), z, invWOut, d, reinterpret_cast<float*>(&f.proj[g]));
            hn::StoreU(hn::DemoteTo(d8, oc), d8, &f.outcode[g]);
        } else {
            hn::Store(Px, d, outP[0]), hn::Store(Py, d, outP[1]), hn::Store(Pz, d, outP[2]);
            hn::Store(Nx, d, outN[0]), hn::Store(Ny, d, outN[1]), hn::Store(Nz, d, outN[2]);
            hn::Store(hn::BitCast(d, X), d, outProj[0]), hn::Store(hn::BitCast(d, Y), d, outProj[1]);
            hn::Store(z, d, outProj[2]), hn::Store(invWOut, d, outProj[3]);
            hn::StoreU(hn::DemoteTo(d8, oc), d8, outOc);
            for (std::size_t k = 0; k < n; ++k) {
                f.P[g + k] = {outP[0][k], outP[1][k], outP[2][k]};
                f.N[g + k] = {outN[0][k], outN[1][k], outN[2][k]};
                raster::ProjectedVertex pv;
                std::memcpy(&pv.X, &outProj[0][k], 4);
                std::memcpy(&pv.Y, &outProj[1][k], 4);
                pv.z = outProj[2][k];
                pv.invW = outProj[3][k];
                f.proj[g + k] = pv;
                f.outcode[g + k] = outOc[k];
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Triage and setup (raster/setup_impl.h, lane-wise). The rejections in 32-bit integers where
// they are exact: for triangles whose coordinate differences are below 2^14 subpixels (64 px).
// Those that survive and have no vertex outside a clip plane are set up here too: the integer
// edges and bounds as the triage has them, the planes in double as the scalar setup computes
// them (the same operations in the same order, so the same bits).

// The planes of the triangles in lanes [h, h + Lanes(DD)) of the staged inputs.
struct SetupLanes {
    alignas(64) std::int32_t dx1[kN], dy1[kN], dx2[kN], dy2[kN], area[kN], ox[kN], oy[kN];
    alignas(64) float f[4][3][kN];           // z, 1/w, b1/w, b2/w at the ordered vertices
    alignas(64) float plane[4][3][kN];       // c, dx, dy of each plane
};

HWY_INLINE void SetupPlanes(SetupLanes& s, int count) {
    using DD = hn::ScalableTag<double>;
    const DD dd;
    const hn::Rebind<std::int32_t, DD> di32;
    const hn::Rebind<float, DD> df32;
    constexpr std::size_t kND = hn::MaxLanes(dd);
    for (std::size_t h = 0; h < kN; h += kND) {
        auto I = [&](const std::int32_t* p) { return hn::PromoteTo(dd, hn::Load(di32, p + h)); };
        auto F = [&](const float* p) { return hn::PromoteTo(dd, hn::Load(df32, p + h)); };
        const auto dx1 = I(s.dx1), dy1 = I(s.dy1), dx2 = I(s.dx2), dy2 = I(s.dy2);
        const auto inv = hn::Set(dd, 1.0) / I(s.area);
        const auto ox = I(s.ox), oy = I(s.oy);
        const auto sub = hn::Set(dd, static_cast<double>(raster::kSubpixelOne));
        for (int p = 0; p < count; ++p) {
            const auto f0 = F(s.f[p][0]);
            const auto df1 = F(s.f[p][1]) - f0, df2 = F(s.f[p][2]) - f0;
            const auto a = (df1 * dy2 - df2 * dy1) * inv, b = (df2 * dx1 - df1 * dx2) * inv;
            hn::Store(hn::DemoteTo(df32, f0 + a * ox + b * oy), df32, s.plane[p][0] + h);
            hn::Store(hn::DemoteTo(df32, a * sub), df32, s.plane[p][1] + h);
            hn::Store(hn::DemoteTo(df32, b * sub), df32, s.plane[p][2] + h);
        }
    }
}

std::size_t Triage(const FrameData& f, const std::uint32_t* v0, const std::uint32_t* v1, const std::uint32_t* v2,
                   std::size_t n, raster::Planes planes, std::uint32_t* keep, raster::ScreenTriangle* set) {
    const DI di;
    const DF df;
    const VI zero = hn::Zero(di), half = hn::Set(di, 128);
    const VI maxX = hn::Set(di, f.width - 1), maxY = hn::Set(di, f.height - 1);
    const VI limit = hn::Set(di, 1 << 14), outside = hn::Set(di, kOutsideX);
    const bool cullBack = f.cull == raster::Cull::Back;
    const int planeCount = planes == raster::Planes::Depth ? 1 : 4;
    alignas(64) std::uint32_t pad[3][kN];
    alignas(64) std::int32_t laneA[3][kN], laneB[3][kN], laneE[3][kN], box[4][kN];
    alignas(64) std::int32_t laneFront[kN];
    SetupLanes lanes;
    std::size_t kept = 0;
    // A vertex's (X, Y) and (z, 1/w) as two 64-bit values: 16 bytes per vertex.
    const std::uint64_t* words = reinterpret_cast<const std::uint64_t*>(f.proj.data());
    static_assert(sizeof(raster::ProjectedVertex) == 16);
    // The two 64-bit words of each vertex in idx[0..kN): lanes of `lo` and `hi` 32-bit halves.
    // (Recombined in registers: a vector stored as halves and loaded whole stalls.)
    auto gather = [&](const std::uint32_t* idx, std::size_t word, VI& lo, VI& hi) {
#if HWY_TARGET == HWY_SCALAR
        std::uint64_t w;
        std::memcpy(&w, reinterpret_cast<const char*>(&f.proj[idx[0]]) + 8 * word, 8);
        lo = hn::Set(di, static_cast<std::int32_t>(static_cast<std::uint32_t>(w)));
        hi = hn::Set(di, static_cast<std::int32_t>(static_cast<std::uint32_t>(w >> 32)));
        (void)words;
#else
        const DU du;
        const hn::Repartition<std::uint64_t, DI> d64;
        const hn::RebindToSigned<decltype(d64)> di64;
        const hn::Rebind<std::uint32_t, decltype(d64)> d32;
        constexpr std::size_t kN64 = hn::MaxLanes(d64);
        const auto add = hn::Set(di64, static_cast<std::int64_t>(word));
        const auto i0 = hn::BitCast(di64, hn::ShiftLeft<1>(hn::PromoteTo(d64, hn::LoadU(d32, idx)))) + add;
        const auto i1 = hn::BitCast(di64, hn::ShiftLeft<1>(hn::PromoteTo(d64, hn::LoadU(d32, idx + kN64)))) + add;
        const VU w0 = hn::BitCast(du, hn::GatherIndex(d64, words, i0));
        const VU w1 = hn::BitCast(du, hn::GatherIndex(d64, words, i1));
        lo = hn::BitCast(di, hn::ConcatEven(du, w1, w0));
        hi = hn::BitCast(di, hn::ConcatOdd(du, w1, w0));
#endif
    };
    for (std::size_t t = 0; t < n; t += kN) {
        const std::size_t left = n - t;
        const std::uint32_t *a0 = v0 + t, *a1 = v1 + t, *a2 = v2 + t;
        if (left < kN) {
            for (std::size_t k = 0; k < kN; ++k) {
                const std::size_t src = t + std::min(k, left - 1);
                pad[0][k] = v0[src], pad[1][k] = v1[src], pad[2][k] = v2[src];
            }
            a0 = pad[0], a1 = pad[1], a2 = pad[2];
        }
        VI X0, Y0, X1, Y1, X2, Y2;
        gather(a0, 0, X0, Y0);
        gather(a1, 0, X1, Y1);
        gather(a2, 0, X2, Y2);
        // A vertex outside a clip plane: the scalar path decides (it clips, or rejects).
        const auto clipped = hn::Or(hn::Or(X0 == outside, X1 == outside), X2 == outside);
        const VI dx1 = X1 - X0, dy1 = Y1 - Y0, dx2 = X2 - X0, dy2 = Y2 - Y0, dx3 = X2 - X1, dy3 = Y2 - Y1;
        const VI spread = hn::Max(hn::Max(hn::Max(hn::Abs(dx1), hn::Abs(dy1)), hn::Max(hn::Abs(dx2), hn::Abs(dy2))),
                                  hn::Max(hn::Abs(dx3), hn::Abs(dy3)));
        const auto small = spread < limit;  // every product below is then exact in 32 bits
        const VI area2 = dx1 * dy2 - dx2 * dy1;
        const auto front = area2 < zero;
        auto culled = area2 == zero;
        if (cullBack) culled = hn::Or(culled, hn::Not(front));
        // Pixel centres in the bounds: ⌈(min − 128)/256⌉ .. ⌊(max − 128)/256⌋, clamped.
        const VI bx0 = hn::Max(zero, hn::Neg(hn::ShiftRight<8>(half - hn::Min(hn::Min(X0, X1), X2))));
        const VI bx1 = hn::Min(maxX, hn::ShiftRight<8>(hn::Max(hn::Max(X0, X1), X2) - half));
        const VI by0 = hn::Max(zero, hn::Neg(hn::ShiftRight<8>(half - hn::Min(hn::Min(Y0, Y1), Y2))));
        const VI by1 = hn::Min(maxY, hn::ShiftRight<8>(hn::Max(hn::Max(Y0, Y1), Y2) - half));
        const auto empty = hn::Or(bx0 > bx1, by0 > by1);
        // At most 2 × 2 centres: are any covered? The vertices in positive-area order 0, a, b.
        const auto tiny = hn::And(bx1 - bx0 < hn::Set(di, 2), by1 - by0 < hn::Set(di, 2));
        const VI xa = hn::IfThenElse(front, X2, X1), ya = hn::IfThenElse(front, Y2, Y1);
        const VI xb = hn::IfThenElse(front, X1, X2), yb = hn::IfThenElse(front, Y1, Y2);
        const VI xv[3] = {X0, xa, xb}, yv[3] = {Y0, ya, yb};
        VI A[3], B[3], E[3];
        const VI cx = hn::ShiftLeft<8>(bx0) + half, cy = hn::ShiftLeft<8>(by0) + half;  // centre of (x0, y0)
        for (int k = 0; k < 3; ++k) {
            const int a = (k + 1) % 3, b = (k + 2) % 3;
            A[k] = yv[a] - yv[b];
            B[k] = xv[b] - xv[a];
            const VI ex = xv[b] - xv[a], ey = yv[b] - yv[a];
            const auto topLeft = hn::Or(hn::And(ey == zero, ex > zero), ey < zero);
            // E = A·(X − x_a) + B·(Y − y_a) + bias, the same integer as setup's A·X + B·Y + C.
            E[k] = A[k] * (cx - xv[a]) + B[k] * (cy - yv[a]) + hn::IfThenZeroElse(topLeft, hn::Set(di, -1));
        }
        auto covered = [&](int i, int j) {
            VI e = zero;
            for (int k = 0; k < 3; ++k) e = hn::Or(e, E[k] + hn::ShiftLeft<8>(A[k] * hn::Set(di, i) + B[k] * hn::Set(di, j)));
            return e > hn::Set(di, -1);
        };
        const auto wide = bx1 > bx0, tall = by1 > by0;
        const auto anyCovered = hn::Or(hn::Or(covered(0, 0), hn::And(wide, covered(1, 0))),
                                       hn::Or(hn::And(tall, covered(0, 1)), hn::And(hn::And(wide, tall), covered(1, 1))));
        const auto dropTiny = hn::And(hn::And(small, tiny), hn::Not(anyCovered));
        const auto drop = hn::AndNot(clipped, hn::Or(hn::Or(hn::And(small, culled), empty), dropTiny));
        auto keepMask = hn::Not(drop);
        if (left < kN) keepMask = hn::And(keepMask, hn::FirstN(di, left));
        // Set up here: kept, small and inside every clip plane (then not degenerate, not
        // culled, not empty, and covering a centre if tiny: the scalar setup would succeed).
        const auto fast = hn::AndNot(clipped, hn::And(small, keepMask));
        const VI index = hn::Or(hn::Iota(di, static_cast<std::int32_t>(t)),
                                hn::IfThenElseZero(fast, hn::Set(di, static_cast<std::int32_t>(kSetUp))));
        const std::size_t first = kept;
        kept += hn::CompressStore(index, keepMask, di, reinterpret_cast<std::int32_t*>(keep + kept));
        if (hn::AllFalse(di, fast)) continue;

        // The records: integer parts from the lanes above, planes in double.
        for (int k = 0; k < 3; ++k) {
            hn::Store(A[k], di, laneA[k]);
            hn::Store(B[k], di, laneB[k]);
            hn::Store(E[k], di, laneE[k]);
        }
        hn::Store(bx0, di, box[0]);
        hn::Store(by0, di, box[1]);
        hn::Store(bx1, di, box[2]);
        hn::Store(by1, di, box[3]);
        hn::Store(hn::VecFromMask(di, front), di, laneFront);
        hn::Store(xa - X0, di, lanes.dx1);
        hn::Store(ya - Y0, di, lanes.dy1);
        hn::Store(xb - X0, di, lanes.dx2);
        hn::Store(yb - Y0, di, lanes.dy2);
        hn::Store(hn::Abs(area2), di, lanes.area);
        hn::Store(cx - X0, di, lanes.ox);
        hn::Store(cy - Y0, di, lanes.oy);
        VI zw[3], qw[3];
        gather(a0, 1, zw[0], qw[0]);
        gather(a1, 1, zw[1], qw[1]);
        gather(a2, 1, zw[2], qw[2]);
        const auto frontF = hn::RebindMask(df, front);
        const VF z0 = hn::BitCast(df, zw[0]), z1 = hn::BitCast(df, zw[1]), z2 = hn::BitCast(df, zw[2]);
        hn::Store(z0, df, lanes.f[0][0]);
        hn::Store(hn::IfThenElse(frontF, z2, z1), df, lanes.f[0][1]);
        hn::Store(hn::IfThenElse(frontF, z1, z2), df, lanes.f[0][2]);
        if (planeCount == 4) {
            const VF q0 = hn::BitCast(df, qw[0]), q1 = hn::BitCast(df, qw[1]), q2 = hn::BitCast(df, qw[2]);
            const VF fz = hn::Zero(df);
            hn::Store(q0, df, lanes.f[1][0]);
            hn::Store(hn::IfThenElse(frontF, q2, q1), df, lanes.f[1][1]);
            hn::Store(hn::IfThenElse(frontF, q1, q2), df, lanes.f[1][2]);
            // b1/w and b2/w: the ordered vertices' weights on the original triangle are 0 at
            // vertex 0 and 1 at vertex 1 (b1) or 2 (b2), which is a or b by the orientation.
            hn::Store(fz, df, lanes.f[2][0]);
            hn::Store(hn::IfThenElse(frontF, fz, q1), df, lanes.f[2][1]);
            hn::Store(hn::IfThenElse(frontF, q1, fz), df, lanes.f[2][2]);
            hn::Store(fz, df, lanes.f[3][0]);
            hn::Store(hn::IfThenElse(frontF, q2, fz), df, lanes.f[3][1]);
            hn::Store(hn::IfThenElse(frontF, fz, q2), df, lanes.f[3][2]);
        }
        SetupPlanes(lanes, planeCount);

        alignas(8) std::uint8_t keepBits[8] = {}, fastBits[8] = {};
        hn::StoreMaskBits(di, keepMask, keepBits);
        hn::StoreMaskBits(di, fast, fastBits);
        std::uint64_t keepWord = 0, fastWord = 0;
        std::memcpy(&keepWord, keepBits, 8);
        std::memcpy(&fastWord, fastBits, 8);
        for (std::size_t j = first; keepWord; keepWord &= keepWord - 1, ++j) {
            const int l = __builtin_ctzll(keepWord);
            if (!((fastWord >> l) & 1)) continue;
            raster::ScreenTriangle& r = set[j];
            for (int k = 0; k < 3; ++k) {
                r.A[k] = laneA[k][l];
                r.B[k] = laneB[k][l];
                r.E0[k] = laneE[k][l];
            }
            r.minX = static_cast<std::int16_t>(box[0][l]);
            r.minY = static_cast<std::int16_t>(box[1][l]);
            r.maxX = static_cast<std::int16_t>(box[2][l]);
            r.maxY = static_cast<std::int16_t>(box[3][l]);
            raster::Plane* out[4] = {&r.z, &r.q, &r.u, &r.v};
            for (int p = 0; p < 4; ++p)
                *out[p] = p < planeCount ? raster::Plane{lanes.plane[p][0][l], lanes.plane[p][1][l], lanes.plane[p][2][l]}
                                         : raster::Plane{0.0f, 0.0f, 0.0f};
            r.flags = laneFront[l] ? raster::ScreenTriangle::kFront : 0;
        }
    }
    return kept;
}

// ---------------------------------------------------------------------------------------------
// The raster pass.

struct VF3 {
    VF x, y, z;
};
HWY_INLINE VF3 Broadcast(DF d, Vec3 v) { return {hn::Set(d, v.x), hn::Set(d, v.y), hn::Set(d, v.z)}; }

// What a triangle contributes to the tile buffers, per mode: its constants, broadcast once.
// The textured kinds (ConstantSplit, InterpolatedSplit, PhongTextured) also write (s, t, ρ);
// the split ones carry a colour without the diffuse terms and the diffuse terms (0–2, 3–5).
struct TriAttributes {
    enum Kind { Constant, Interpolated3, Phong, ConstantSplit, InterpolatedSplit, PhongTextured } kind = Constant;
    bool flip = false;
    // Only what `kind` uses is set (no zeroing: this is built once per triangle and tile).
    VF3 c;               // Constant: the value
    VF3 a0, a1, a2;      // Interpolated3 / Phong: the vertex values (Phong: positions)
    VF3 n0, n1, n2;      // Phong: the vertex normals; split: the diffuse terms (ConstantSplit: n0)
    VF qc, qx, qy, uc, ux, uy, vc, vx, vy;
    VF s0, s1, s2, t0, t1, t2;  // textured: (s, t) at the vertices,
    VF ds1, ds2, dt1, dt2, w, h;  // the differences from vertex 0 to 1 and 2, the texture's size
};

constexpr bool Textured(TriAttributes::Kind k) { return k >= TriAttributes::ConstantSplit; }

HWY_INLINE void PrepareAttributes(DF d, const FrameData& f, const raster::ScreenTriangle& t, TriAttributes& a) {
    const ObjectFrame& o = f.objects[t.object];
    const int side = (f.twoSided && !t.frontFacing()) ? 1 : 0;
    const bool normals = f.output == Output::Normals;
    auto planes = [&] {
        a.qc = hn::Set(d, t.q.c), a.qx = hn::Set(d, t.q.dx), a.qy = hn::Set(d, t.q.dy);
        a.uc = hn::Set(d, t.u.c), a.ux = hn::Set(d, t.u.dx), a.uy = hn::Set(d, t.u.dy);
        a.vc = hn::Set(d, t.v.c), a.vx = hn::Set(d, t.v.dx), a.vy = hn::Set(d, t.v.dy);
    };
    const bool textured = o.texture != nullptr;  // colour output only
    if (textured) {
        planes();
        const std::vector<Vec2>& uv = *o.uvs;
        const Vec2 p0 = uv[t.vertex[0] - o.firstVertex], p1 = uv[t.vertex[1] - o.firstVertex], p2 = uv[t.vertex[2] - o.firstVertex];
        a.s0 = hn::Set(d, p0.x), a.s1 = hn::Set(d, p1.x), a.s2 = hn::Set(d, p2.x);
        a.t0 = hn::Set(d, p0.y), a.t1 = hn::Set(d, p1.y), a.t2 = hn::Set(d, p2.y);
        a.ds1 = hn::Set(d, p1.x - p0.x), a.ds2 = hn::Set(d, p2.x - p0.x);
        a.dt1 = hn::Set(d, p1.y - p0.y), a.dt2 = hn::Set(d, p2.y - p0.y);
        a.w = hn::Set(d, static_cast<float>(o.texture->width()));
        a.h = hn::Set(d, static_cast<float>(o.texture->height()));
    }
    switch (o.shading) {
        case ShadingMode::Flat: {
            a.kind = textured ? TriAttributes::ConstantSplit : TriAttributes::Constant;
            Vec3 c = normals ? f.faceN[t.face] : f.faceColor[side][t.face];
            if (normals && side) c = -c;
            a.c = Broadcast(d, c);
            if (textured) a.n0 = Broadcast(d, f.faceDiffuse[side][t.face]);
            break;
        }
        case ShadingMode::Gouraud: {
            a.kind = textured ? TriAttributes::InterpolatedSplit : TriAttributes::Interpolated3;
            const PodBuffer<Vec3>& src = normals ? f.N : f.vertexColor[side];
            a.a0 = Broadcast(d, src[t.vertex[0]]);
            a.a1 = Broadcast(d, src[t.vertex[1]]);
            a.a2 = Broadcast(d, src[t.vertex[2]]);
            if (textured) {
                a.n0 = Broadcast(d, f.vertexDiffuse[side][t.vertex[0]]);
                a.n1 = Broadcast(d, f.vertexDiffuse[side][t.vertex[1]]);
                a.n2 = Broadcast(d, f.vertexDiffuse[side][t.vertex[2]]);
            }
            planes();
            break;
        }
        case ShadingMode::Phong:
            a.kind = textured ? TriAttributes::PhongTextured : TriAttributes::Phong;
            a.flip = side == 1;
            a.a0 = Broadcast(d, f.P[t.vertex[0]]);
            a.a1 = Broadcast(d, f.P[t.vertex[1]]);
            a.a2 = Broadcast(d, f.P[t.vertex[2]]);
            a.n0 = Broadcast(d, f.N[t.vertex[0]]);
            a.n1 = Broadcast(d, f.N[t.vertex[1]]);
            a.n2 = Broadcast(d, f.N[t.vertex[2]]);
            planes();
            break;
    }
}

HWY_INLINE VF3 Interp(VF w0, VF w1, VF w2, const VF3& a0, const VF3& a1, const VF3& a2) {
    return {w0 * a0.x + w1 * a1.x + w2 * a2.x, w0 * a0.y + w1 * a1.y + w2 * a2.y, w0 * a0.z + w1 * a1.z + w2 * a2.z};
}

// The attributes at lanes (fx, fy) relative to the triangle's (minX, minY) (kernels_ref.cpp
// interpolate, lane-wise).
template <TriAttributes::Kind kKind>
HWY_INLINE void Attributes(DF d, const TriAttributes& a, VF fx, VF fy, VF out[kAttributes]) {
    constexpr bool kConstant = kKind == TriAttributes::Constant || kKind == TriAttributes::ConstantSplit;
    if constexpr (kConstant) {
        out[0] = a.c.x, out[1] = a.c.y, out[2] = a.c.z;
        if constexpr (kKind == TriAttributes::ConstantSplit) out[3] = a.n0.x, out[4] = a.n0.y, out[5] = a.n0.z;
    }
    if constexpr (!kConstant || Textured(kKind)) {
        const VF q = a.qc + a.qx * fx + a.qy * fy;
        const VF u = a.uc + a.ux * fx + a.uy * fy;
        const VF v = a.vc + a.vx * fx + a.vy * fy;
        const VF r = hn::Set(d, 1.0f) / q;
        const VF b1 = u * r, b2 = v * r;
        const VF b0 = hn::Set(d, 1.0f) - b1 - b2;
        if constexpr (!kConstant) {
            const VF3 x = Interp(b0, b1, b2, a.a0, a.a1, a.a2);
            out[0] = x.x, out[1] = x.y, out[2] = x.z;
        }
        if constexpr (kKind == TriAttributes::Phong || kKind == TriAttributes::PhongTextured) {
            VF3 n = Interp(b0, b1, b2, a.n0, a.n1, a.n2);
            if (a.flip) n = {hn::Neg(n.x), hn::Neg(n.y), hn::Neg(n.z)};
            out[3] = n.x, out[4] = n.y, out[5] = n.z;
        } else if constexpr (kKind == TriAttributes::InterpolatedSplit) {
            const VF3 n = Interp(b0, b1, b2, a.n0, a.n1, a.n2);
            out[3] = n.x, out[4] = n.y, out[5] = n.z;
        }
        if constexpr (Textured(kKind)) {  // frame.h textureCoordinates, lane-wise
            out[6] = b0 * a.s0 + b1 * a.s1 + b2 * a.s2;
            out[7] = b0 * a.t0 + b1 * a.t1 + b2 * a.t2;
            const VF d1x = (a.ux - b1 * a.qx) * r, d2x = (a.vx - b2 * a.qx) * r;
            const VF d1y = (a.uy - b1 * a.qy) * r, d2y = (a.vy - b2 * a.qy) * r;
            const VF ux = a.w * (a.ds1 * d1x + a.ds2 * d2x), vx = a.h * (a.dt1 * d1x + a.dt2 * d2x);
            const VF uy = a.w * (a.ds1 * d1y + a.ds2 * d2y), vy = a.h * (a.dt1 * d1y + a.dt2 * d2y);
            out[8] = hn::Sqrt(hn::Max(ux * ux + vx * vx, uy * uy + vy * vy));
        }
    }
}

HWY_INLINE void Attributes(DF d, const TriAttributes& a, VF fx, VF fy, VF out[kAttributes]) {
    switch (a.kind) {
        case TriAttributes::Constant: return Attributes<TriAttributes::Constant>(d, a, fx, fy, out);
        case TriAttributes::Interpolated3: return Attributes<TriAttributes::Interpolated3>(d, a, fx, fy, out);
        case TriAttributes::Phong: return Attributes<TriAttributes::Phong>(d, a, fx, fy, out);
        case TriAttributes::ConstantSplit: return Attributes<TriAttributes::ConstantSplit>(d, a, fx, fy, out);
        case TriAttributes::InterpolatedSplit: return Attributes<TriAttributes::InterpolatedSplit>(d, a, fx, fy, out);
        case TriAttributes::PhongTextured: return Attributes<TriAttributes::PhongTextured>(d, a, fx, fy, out);
    }
}

HWY_INLINE void StoreMasked(MF m, VF v, float* p) { hn::BlendedStore(v, m, DF(), p); }

HWY_INLINE void StoreMasked(MF m, std::uint32_t value, std::uint32_t* p) {
    const DU du;
    hn::BlendedStore(hn::Set(du, value), hn::RebindMask(du, m), du, p);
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

template <TriAttributes::Kind kKind>
void RasterTriangleT(const FrameData& f, const TileTask& tile, TileScratch& s, const raster::ScreenTriangle& t,
                     const TriAttributes& attrs) {
    const DF d;
    const DI di;
    const int bx0 = (std::max<int>(t.minX, tile.x0) - tile.x0) >> 2, bx1 = (std::min<int>(t.maxX, tile.x1) - tile.x0) >> 2;
    const int by0 = (std::max<int>(t.minY, tile.y0) - tile.y0) >> 2, by1 = (std::min<int>(t.maxY, tile.y1) - tile.y0) >> 2;
    if (bx0 > bx1 || by0 > by1) return;
    const bool huge = t.flags & raster::ScreenTriangle::kHuge;
    constexpr int nAttr = kKind == TriAttributes::Constant || kKind == TriAttributes::Interpolated3 ? 3 : 6;
    const std::uint32_t objectWord = t.object | ((f.twoSided && !t.frontFacing()) ? kBackSide : 0u);
    const VF zc = hn::Set(d, t.z.c), zx = hn::Set(d, t.z.dx), zy = hn::Set(d, t.z.dy);
    const VF zero = hn::Zero(d);

    // Lane offsets of the edge functions within a block: 256·(A·i + B·j), |·| < 2^30.
    VI off[3][kSub];
    VF lx[kSub], ly[kSub];
    for (std::size_t sv = 0; sv < kSub; ++sv) {
        const VI ix = hn::Load(di, kLaneXi + sv * kN), iy = hn::Load(di, kLaneYi + sv * kN);
        for (int k = 0; k < 3 && !huge; ++k)  // |256·A| < 2^29 unless huge
            off[k][sv] = hn::Set(di, t.A[k] * 256) * ix + hn::Set(di, t.B[k] * 256) * iy;
        lx[sv] = hn::Load(d, kLaneXf + sv * kN);
        ly[sv] = hn::Load(d, kLaneYf + sv * kN);
    }
    constexpr std::int64_t kClamp = std::int64_t{1} << 30;
    const std::int64_t stepX[3] = {std::int64_t{t.A[0]} * 1024, std::int64_t{t.A[1]} * 1024, std::int64_t{t.A[2]} * 1024};
    // A huge triangle (a ground plane, a wall) covers most tiles it touches entirely: then no
    // block needs an edge test.
    bool hugeTileFull = false;
    if (huge) {
        hugeTileFull = true;
        for (int k = 0; k < 3; ++k) {
            const std::int64_t A = std::int64_t{t.A[k]} * raster::kSubpixelOne * (kTile - 1);
            const std::int64_t B = std::int64_t{t.B[k]} * raster::kSubpixelOne * (kTile - 1);
            const std::int64_t e = raster::biasedEdge(t, k, tile.x0, tile.y0);
            if (e + std::max<std::int64_t>(0, A) + std::max<std::int64_t>(0, B) < 0) return;  // the tile is outside
            if (e + std::min<std::int64_t>(0, A) + std::min<std::int64_t>(0, B) < 0) hugeTileFull = false;
        }
    }
    for (int by = by0; by <= by1; ++by) {
        const int yAbs = tile.y0 + 4 * by;
        const int xStart = tile.x0 + 4 * bx0;
        std::int64_t e[3];
        for (int k = 0; k < 3; ++k) e[k] = raster::biasedEdge(t, k, xStart, yAbs);
        const VF fy0 = hn::Set(d, static_cast<float>(yAbs - t.minY));
        for (int bx = bx0; bx <= bx1; ++bx, e[0] += stepX[0], e[1] += stepX[1], e[2] += stepX[2]) {
            const int xAbs = tile.x0 + 4 * bx;
            // Coverage of the block's 16 pixels, exactly (32-bit lanes; see kMaxBlockEdge).
            MF cov[kSub];
            bool anyCovered = false;
            if (hugeTileFull) {
                for (std::size_t sv = 0; sv < kSub; ++sv) cov[sv] = hn::FirstN(d, kN);
                anyCovered = true;
            } else if (huge) {
                const std::uint32_t bits16 = HugeBlockMask(t, xAbs, yAbs);
                if (!bits16) continue;
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const std::uint32_t part = (bits16 >> (sv * kN)) & ((1u << kN) - 1u);
                    const std::uint8_t bits[8] = {static_cast<std::uint8_t>(part & 0xFF), static_cast<std::uint8_t>(part >> 8)};
                    cov[sv] = hn::LoadMaskBits(d, bits);
                }
                anyCovered = true;
            } else {
                const VI e0 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[0], -kClamp, kClamp)));
                const VI e1 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[1], -kClamp, kClamp)));
                const VI e2 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[2], -kClamp, kClamp)));
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const VI ev = hn::Or(hn::Or(e0 + off[0][sv], e1 + off[1][sv]), e2 + off[2][sv]);
                    cov[sv] = hn::RebindMask(d, ev > hn::Set(di, -1));
                    anyCovered |= !hn::AllFalse(d, cov[sv]);
                }
            }
            // With native masked stores (AVX-512) a block's work costs less than a mispredicted
            // branch on whether any pixel is covered, so only the other targets test first.
            constexpr bool kBranchFree = HWY_TARGET == HWY_AVX3 && (kKind == TriAttributes::Constant || kKind == TriAttributes::Interpolated3);
            if (!kBranchFree && !anyCovered) continue;
            const int b = by * kTileBlocks + bx;
            TileBlock& blk = s.clearedBlock(b);
            const VF fx0 = hn::Set(d, static_cast<float>(xAbs - t.minX));
            bool any = false;
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                if (!kBranchFree && hn::AllFalse(d, cov[sv])) continue;
                const std::size_t lane = sv * kN;
                const VF fx = fx0 + lx[sv], fy = fy0 + ly[sv];
                const VF z = zc + zx * fx + zy * fy;
                const VF cur = hn::Load(d, blk.depth + lane);
                const MF m = hn::And(cov[sv], hn::And(z < cur, z >= zero));
                if constexpr (kBranchFree) {
                    any |= !hn::AllFalse(d, m);
                } else {
                    if (hn::AllFalse(d, m)) continue;
                    any = true;
                }
                StoreMasked(m, z, blk.depth + lane);
                StoreMasked(m, objectWord, blk.object + lane);
                StoreMasked(m, t.face, blk.face + lane);
                VF a[kAttributes];
                Attributes<kKind>(d, attrs, fx, fy, a);
                for (int c = 0; c < nAttr; ++c) StoreMasked(m, a[c], blk.attr[c] + lane);
                if constexpr (Textured(kKind))
                    for (int c = 0; c < 3; ++c) StoreMasked(m, a[6 + c], s.tex[b].st[c] + lane);
            }
            s.touched[b >> 6] |= static_cast<std::uint64_t>(any) << (b & 63);
        }
    }
}

void RasterTriangle(const FrameData& f, const TileTask& tile, TileScratch& s, const raster::ScreenTriangle& t) {
    TriAttributes attrs;
    PrepareAttributes(DF(), f, t, attrs);
    switch (attrs.kind) {
        case TriAttributes::Constant: return RasterTriangleT<TriAttributes::Constant>(f, tile, s, t, attrs);
        case TriAttributes::Interpolated3: return RasterTriangleT<TriAttributes::Interpolated3>(f, tile, s, t, attrs);
        case TriAttributes::Phong: return RasterTriangleT<TriAttributes::Phong>(f, tile, s, t, attrs);
        case TriAttributes::ConstantSplit: return RasterTriangleT<TriAttributes::ConstantSplit>(f, tile, s, t, attrs);
        case TriAttributes::InterpolatedSplit: return RasterTriangleT<TriAttributes::InterpolatedSplit>(f, tile, s, t, attrs);
        case TriAttributes::PhongTextured: return RasterTriangleT<TriAttributes::PhongTextured>(f, tile, s, t, attrs);
    }
}

void RasterTile(const FrameData& f, const TileTask& tile, TileScratch& s) {
    s.reset();
    const std::size_t n = s.list.size();
    constexpr std::size_t kAhead = 8;  // records were written by setup long ago: fetch them early
    for (std::size_t i = 0; i < n; ++i) {
        if (i + kAhead < n) {
            const char* next = reinterpret_cast<const char*>(s.list[i + kAhead]);
            hwy::Prefetch(next);
            hwy::Prefetch(next + 64);
        }
        RasterTriangle(f, tile, s, *s.list[i]);
    }
}

// ---------------------------------------------------------------------------------------------
// The resolve pass: (1) the pixels that are lit here (Phong) or turned into normal colours are
// grouped by object into units of one vector and done K units at a time, their colour written
// over attr 0–2; (2) every block's colours become bytes.

// The unit normal of Phong pixels from the stored normal n (kernels_ref.cpp phongNormal); lanes
// whose n is 0 take the face's normal (flipped on back faces), looked up one by one.
template <int K>
V3<K> PhongNormal(const FrameData& f, const V3<K>& n, const Mk<K>& lanes, const std::uint32_t* const (&face)[K],
                  const std::uint32_t* const (&object)[K]) {
    const DF d;
    const Pk<K> len = Sqrt(Dot(n, n));
    V3<K> N = Scale(n, C<K>(1.0f) / len);
    for (int k = 0; k < K; ++k) {
        const MF ok = len.v[k] > hn::Zero(d);
        if (hn::AllTrue(d, hn::Or(ok, hn::Not(lanes.m[k])))) continue;
        alignas(64) float x[kN], y[kN], z[kN], okf[kN];
        hn::Store(N.x.v[k], d, x);
        hn::Store(N.y.v[k], d, y);
        hn::Store(N.z.v[k], d, z);
        hn::Store(hn::IfThenElseZero(ok, hn::Set(d, 1.0f)), d, okf);
        for (std::size_t i = 0; i < kN; ++i) {
            if (okf[i] != 0.0f) continue;
            Vec3 fn = faceNormalWorld(f, face[k][i]);
            if (object[k][i] & kBackSide) fn = -fn;
            x[i] = fn.x, y[i] = fn.y, z[i] = fn.z;
        }
        N.x.v[k] = hn::Load(d, x), N.y.v[k] = hn::Load(d, y), N.z.v[k] = hn::Load(d, z);
    }
    return N;
}

#ifndef SHADELAB_RESOLVE_PACK
#define SHADELAB_RESOLVE_PACK 2
#endif
constexpr int kResolvePack = SHADELAB_RESOLVE_PACK;  // units shaded together

// One pack of units of object o: their colours (or normal colours) over attr 0–2.
void ShadeUnits(const FrameData& f, const ObjectFrame& o, TileScratch& s, const std::uint32_t* units, int count) {
    constexpr int K = kResolvePack;
    const DF d;
    const DU du;
    TileBlock* blk[K];
    std::size_t lane[K];
    Mk<K> mine;
    V3<K> a, n;
    const std::uint32_t* faces[K];
    const std::uint32_t* objects[K];
    const std::uint32_t oi = static_cast<std::uint32_t>(&o - f.objects.data());
    for (int k = 0; k < K; ++k) {
        const std::uint32_t u = units[std::min(k, count - 1)];
        blk[k] = &s.blocks[u / kSub];
        lane[k] = (u % kSub) * kN;
        const MF covered = hn::Load(d, blk[k]->depth + lane[k]) < hn::Set(d, 1.0f);
        const VU words = hn::And(hn::Load(du, blk[k]->object + lane[k]), hn::Set(du, ~kBackSide));
        mine.m[k] = k < count ? hn::And(covered, hn::RebindMask(d, words == hn::Set(du, oi))) : hn::FirstN(d, 0);
        a.x.v[k] = hn::Load(d, blk[k]->attr[0] + lane[k]);
        a.y.v[k] = hn::Load(d, blk[k]->attr[1] + lane[k]);
        a.z.v[k] = hn::Load(d, blk[k]->attr[2] + lane[k]);
        faces[k] = blk[k]->face + lane[k];
        objects[k] = blk[k]->object + lane[k];
    }
    V3<K> c;
    const Pk<K> half = C<K>(0.5f);
    // Phong's interpolated normal, or a textured flat or Gouraud pixel's diffuse terms.
    for (int k = 0; k < K; ++k) {
        n.x.v[k] = hn::Load(d, blk[k]->attr[3] + lane[k]);
        n.y.v[k] = hn::Load(d, blk[k]->attr[4] + lane[k]);
        n.z.v[k] = hn::Load(d, blk[k]->attr[5] + lane[k]);
    }
    // A textured object's texels, one lane at a time (sampleTexture: the same lookup on every path).
    V3<K> texel;
    if (o.texture) {
        alignas(64) float tx[K * kN], ty[K * kN], tz[K * kN], ok[K * kN];
        for (int k = 0; k < K; ++k) hn::Store(hn::IfThenElseZero(mine.m[k], hn::Set(d, 1.0f)), d, ok + k * kN);
        for (int k = 0; k < K; ++k) {
            const TexBlock& tb = s.tex[(k < count ? units[k] : units[count - 1]) / kSub];
            for (std::size_t i = 0; i < kN; ++i) {
                const std::size_t j = k * kN + i;
                Rgb v(0.0f);
                if (ok[j] != 0.0f) v = sampleTexture(*o.texture, tb.st[0][lane[k] + i], tb.st[1][lane[k] + i], tb.st[2][lane[k] + i]);
                tx[j] = v.x, ty[j] = v.y, tz[j] = v.z;
            }
        }
        for (int k = 0; k < K; ++k) {
            texel.x.v[k] = hn::Load(d, tx + k * kN);
            texel.y.v[k] = hn::Load(d, ty + k * kN);
            texel.z.v[k] = hn::Load(d, tz + k * kN);
        }
    }
    if (o.shading == ShadingMode::Phong) {
        const V3<K> N = PhongNormal(f, n, mine, faces, objects);
        NoSink sink;
        c = f.output == Output::Color ? Shade(f, o, a, N, sink, faces, Terms::All, o.texture ? &texel : nullptr)
                                      : Add(Scale(N, half), Splat<K>(Vec3(0.5f)));
    } else if (o.texture) {  // textured flat and Gouraud: the rest plus texel × the diffuse terms
        c = {a.x + texel.x * n.x, a.y + texel.y * n.y, a.z + texel.z * n.z};
    } else {  // normals output of flat and Gouraud pixels
        c = Add(Scale(a, half), Splat<K>(Vec3(0.5f)));
    }
    for (int k = 0; k < count; ++k) {
        StoreMasked(mine.m[k], c.x.v[k], blk[k]->attr[0] + lane[k]);
        StoreMasked(mine.m[k], c.y.v[k], blk[k]->attr[1] + lane[k]);
        StoreMasked(mine.m[k], c.z.v[k], blk[k]->attr[2] + lane[k]);
    }
}

// Copies one image row segment; whole cache lines of an aligned destination are streamed.
void WriteRow(std::uint8_t* dst, const std::uint8_t* src, std::size_t bytes) {
    const hn::ScalableTag<std::uint8_t> d8;
    const std::size_t n = hn::Lanes(d8);
    if ((reinterpret_cast<std::uintptr_t>(dst) & 63) != 0 || bytes % 64 != 0 || n > 64) {
        std::memcpy(dst, src, bytes);
        return;
    }
    for (std::size_t i = 0; i < bytes; i += n) hn::Stream(hn::LoadU(d8, src + i), d8, dst + i);
}

void WriteNoIds(IdBuffers* ids, int width, int x0, int y0, int cols, int rows) {
    for (int j = 0; j < rows; ++j) {
        const std::size_t p = static_cast<std::size_t>(y0 + j) * width + x0;
        std::fill_n(ids->object.begin() + static_cast<std::ptrdiff_t>(p), cols, IdBuffers::kNone);
        std::fill_n(ids->face.begin() + static_cast<std::ptrdiff_t>(p), cols, IdBuffers::kNone);
    }
}

// The bytes of one vector of a block (values 0–255, as ToByte gives them) into the block's
// rows, row j of the block at kRowPitch·j. With 128-bit parts each part is one block row of
// 4 pixels: their bytes packed as r | g << 8 | b << 16 and the row's 12 RGB bytes gathered to
// the front of the part (16 bytes a row); one lane at a time (scalar) they are interleaved.
#if HWY_TARGET == HWY_SCALAR
constexpr std::size_t kRowPitch = 12;
HWY_INLINE void StoreBlockRows(DF, VI r, VI g, VI b, std::uint8_t* out) {
    const D8 d8;
    hn::StoreInterleaved3(hn::DemoteTo(d8, r), hn::DemoteTo(d8, g), hn::DemoteTo(d8, b), d8, out);
}
#else
constexpr std::size_t kRowPitch = 16;
HWY_INLINE void StoreBlockRows(DF, VI r, VI g, VI b, std::uint8_t* out) {
    const hn::Repartition<std::uint8_t, DF> d8;
    alignas(64) static constexpr std::uint8_t kGather[64] = {
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80,
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80};
    const VI rgb = hn::Or(hn::Or(r, hn::ShiftLeft<8>(g)), hn::ShiftLeft<16>(b));
    hn::StoreU(hn::TableLookupBytes(hn::BitCast(d8, rgb), hn::Load(d8, kGather)), d8, out);
}
#endif

void ResolveTile(const FrameData& f, const TileTask& tile, TileScratch& s, Image& img, IdBuffers* ids) {
    const DF d;
    const DU du;
    const int blocksX = (tile.x1 - tile.x0) / 4 + 1, blocksY = (tile.y1 - tile.y0) / 4 + 1;

    // (1) Units: (block, vector) × object, for the objects lit here. A tile of one object (its
    // list says so) needs no grouping: a unit per vector with a covered pixel.
    s.units.clear();
    bool mixed = false;
    auto litHere = [&](std::uint32_t oi) {
        const ObjectFrame& o = f.objects[oi];
        return o.shading == ShadingMode::Phong || o.texture || f.output != Output::Color;
    };
    const std::uint32_t sole = s.soleObject;
    const bool grouped = sole == TileScratch::kMixed;
    if (grouped || litHere(sole))
        for (int by = 0; by < blocksY; ++by)
            for (int bx = 0; bx < blocksX; ++bx) {
                const int b = by * kTileBlocks + bx;
                if (!TileScratch::test(s.touched, b)) continue;
                const TileBlock& blk = s.blocks[b];
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const std::size_t k0 = sv * kN;
                    const std::uint64_t unit = static_cast<std::uint64_t>(b) * kSub + sv;
                    MF remaining = hn::Load(d, blk.depth + k0) < hn::Set(d, 1.0f);
                    if (!grouped) {
                        if (!hn::AllFalse(d, remaining)) s.units.push_back((std::uint64_t{sole} << 32) | unit);
                        continue;
                    }
                    const VU words = hn::And(hn::Load(du, blk.object + k0), hn::Set(du, ~kBackSide));
                    while (!hn::AllFalse(d, remaining)) {
                        const std::uint32_t oi = blk.object[k0 + static_cast<std::size_t>(hn::FindFirstTrue(d, remaining))] & ~kBackSide;
                        remaining = hn::AndNot(hn::RebindMask(d, words == hn::Set(du, oi)), remaining);
                        if (!litHere(oi)) continue;
                        if (!s.units.empty() && (s.units.back() >> 32) != oi) mixed = true;
                        s.units.push_back((std::uint64_t{oi} << 32) | unit);
                    }
                }
            }
    if (mixed) std::stable_sort(s.units.begin(), s.units.end(), [](std::uint64_t a, std::uint64_t b) { return (a >> 32) < (b >> 32); });
    for (std::size_t i = 0; i < s.units.size();) {
        const std::uint32_t oi = static_cast<std::uint32_t>(s.units[i] >> 32);
        std::uint32_t pack[kResolvePack];
        int count = 0;
        while (count < kResolvePack && i < s.units.size() && (s.units[i] >> 32) == oi)
            pack[count++] = static_cast<std::uint32_t>(s.units[i++]);
        ShadeUnits(f, f.objects[oi], s, pack, count);
    }

    // (2) Bytes, four image rows at a time: staged, then written whole (streaming stores when
    // the rows are cache-line aligned, as for a 1920-wide image), so that writing the image
    // does not stall on reading it first.
    const int tileWidth = tile.x1 - tile.x0 + 1;
    const std::size_t rowBytes = static_cast<std::size_t>(3 * tileWidth);
    const VF bg[3] = {hn::Set(d, f.background.r), hn::Set(d, f.background.g), hn::Set(d, f.background.b)};
    alignas(64) std::uint8_t blocks[kTileBlocks][64];  // a row of blocks, each as 4 rows of 4 RGB pixels kRowPitch apart
    alignas(64) std::uint8_t stage[4][3 * kTile];     // the same as 4 image rows
    for (int by = 0; by < blocksY; ++by) {
        const int yAbs = tile.y0 + 4 * by;
        const int rows = std::min(4, tile.y1 - yAbs + 1);
        const std::uint64_t rowBits = (s.touched[by >> 2] >> (16 * (by & 3))) & 0xFFFF;
        if (!rowBits) {  // four rows of background
            for (int j = 0; j < rows; ++j) WriteRow(img.pixel(tile.x0, yAbs + j), f.backgroundRow.data(), rowBytes);
            if (ids) WriteNoIds(ids, img.width, tile.x0, yAbs, tileWidth, rows);
            continue;
        }
        for (int bx = 0; bx < blocksX; ++bx) {
            if (!((rowBits >> bx) & 1)) continue;
            const TileBlock& blk = s.blocks[by * kTileBlocks + bx];
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                const std::size_t k0 = sv * kN;
                const MF covered = hn::Load(d, blk.depth + k0) < hn::Set(d, 1.0f);
                const VI r = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[0] + k0), bg[0]), f.srgb);
                const VI g = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[1] + k0), bg[1]), f.srgb);
                const VI b = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[2] + k0), bg[2]), f.srgb);
                StoreBlockRows(d, r, g, b, blocks[bx] + kRowPitch * kN / 4 * sv);
            }
        }
        // Rows from the blocks (read well after they were written: no store-forwarding stall).
        for (int bx = 0; bx < blocksX; ++bx) {
            const bool lit = (rowBits >> bx) & 1;
            for (int j = 0; j < 4; ++j)
                std::memcpy(stage[j] + 12 * bx, lit ? blocks[bx] + kRowPitch * j : f.backgroundRow.data(), 12);
        }
        for (int j = 0; j < rows; ++j) WriteRow(img.pixel(tile.x0, yAbs + j), stage[j], rowBytes);
        if (ids) {
            for (int bx = 0; bx < blocksX; ++bx) {
                const int xAbs = tile.x0 + 4 * bx;
                const int cols = std::min(4, tile.x1 - xAbs + 1);
                const int b = by * kTileBlocks + bx;
                if (!((rowBits >> bx) & 1)) {
                    WriteNoIds(ids, img.width, xAbs, yAbs, cols, rows);
                    continue;
                }
                const TileBlock& blk = s.blocks[b];
                for (int j = 0; j < rows; ++j)
                    for (int i = 0; i < cols; ++i) {
                        const int k = 4 * j + i;
                        const std::size_t p = static_cast<std::size_t>(yAbs + j) * img.width + xAbs + i;
                        const bool hit = blk.depth[k] < 1.0f;
                        ids->object[p] = hit ? (blk.object[k] & ~kBackSide) : IdBuffers::kNone;
                        ids->face[p] = hit ? blk.face[k] : IdBuffers::kNone;
                    }
            }
        }
    }
    hwy::FlushStream();  // order the streaming stores before the tile is reported done
}

// ---------------------------------------------------------------------------------------------
// The probe's and the tests' entries: one point or one pixel through the same functions.

void InterpolateOne(const FrameData& f, const raster::ScreenTriangle& t, int x, int y, float attr[kAttributes]) {
    const DF d;
    TriAttributes a{};  // one pixel: zeroing the unused members costs nothing here
    PrepareAttributes(d, f, t, a);
    VF out[kAttributes];
    for (VF& v : out) v = hn::Zero(d);
    Attributes(d, a, hn::Set(d, static_cast<float>(x - t.minX)), hn::Set(d, static_cast<float>(y - t.minY)), out);
    const int n = a.kind == TriAttributes::Constant || a.kind == TriAttributes::Interpolated3 ? 3 : 6;
    for (int c = 0; c < n; ++c) attr[c] = hn::GetLane(out[c]);
    for (int c = n; c < kAttributes; ++c) attr[c] = 0.0f;
    if (Textured(a.kind))
        for (int c = 6; c < kAttributes; ++c) attr[c] = hn::GetLane(out[c]);
}

Rgb EvaluateOne(const FrameData& f, const ObjectFrame& o, Vec3 P, Vec3 N, std::uint32_t face, const Rgb* texel, SurfacePoint& at,
                std::vector<LightTerms>& terms) {
    at.P = P;
    at.N = N;
    Lane0Sink sink{&at, &terms};
    alignas(64) std::uint32_t lanes[kN];
    std::fill(std::begin(lanes), std::end(lanes), face);
    const std::uint32_t* faces[1] = {lanes};
    const V3<1> t = Splat<1>(texel ? *texel : Rgb(1.0f));
    return Lane0(Shade(f, o, Splat<1>(P), Splat<1>(N), sink, face == FrameData::kNoFace ? nullptr : faces, Terms::All,
                       texel ? &t : nullptr));
}

Vec3 PhongNormalOne(const FrameData& f, Vec3 n, std::uint32_t face, bool back) {
    std::uint32_t faces[kN], objects[kN];
    for (std::size_t i = 0; i < kN; ++i) faces[i] = face, objects[i] = back ? kBackSide : 0u;
    const std::uint32_t* const fp[1] = {faces};
    const std::uint32_t* const op[1] = {objects};
    Mk<1> lanes;
    lanes.m[0] = hn::FirstN(DF(), 1);
    return Lane0(PhongNormal<1>(f, Splat<1>(n), lanes, fp, op));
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

void ExpN(const float* x, std::size_t count, float* out) {
    const DF d;
    alignas(64) float in[kN], r[kN];
    for (std::size_t i = 0; i < count; i += kN) {
        const std::size_t m = std::min(kN, count - i);
        for (std::size_t k = 0; k < kN; ++k) in[k] = x[i + std::min(k, m - 1)];
        hn::Store(Exp(d, hn::Load(d, in)), d, r);
        for (std::size_t k = 0; k < m; ++k) out[i + k] = r[k];
    }
}

}  // namespace

const KernelTable* Table() {
    static const KernelTable table{targetName(), TransformVertices, Triage, ShadePoints, RasterTile,  ResolveTile, InterpolateOne,
                                   EvaluateOne,  PhongNormalOne, ToBytesN, PowN, ExpN};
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
