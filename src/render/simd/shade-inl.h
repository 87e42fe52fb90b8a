// The fast path, by stage: eq. 10.7 at the lanes' points: packs of vectors, the local model's templates compiled for them, the lights' sum with shadows, the pixel value, and the lighting of vertices and faces.
//
// A Highway "-inl.h": no include guard of its own but a per-target toggle, because
// src/render/kernels_simd.cpp (read its opening comment first) includes it once for each x86 target
// it compiles, after fastmath-inl.h, whose names it uses.
#if defined(SHADELAB_RENDER_SIMD_SHADE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHADELAB_RENDER_SIMD_SHADE_INL_H_
#undef SHADELAB_RENDER_SIMD_SHADE_INL_H_
#else
#define SHADELAB_RENDER_SIMD_SHADE_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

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
// Pow of each vector, the K binary powerings interleaved step by step (the same operations as
// K calls of Pow, so the same bits): one after another, each a chain of dependent products, they
// left the multipliers idle.
template <int K>
HWY_INLINE Pk<K> Pow(const Pk<K>& x, float n) {
    const DF d;
    Pk<K> r;
    if (n == static_cast<float>(static_cast<int>(n)) && n > 0.0f && n <= 1024.0f) {
        Pk<K> base;
        for (int k = 0; k < K; ++k) base.v[k] = hn::IfThenZeroElse(x.v[k] <= hn::Zero(d), x.v[k]);
        unsigned e = static_cast<unsigned>(n);
        bool first = true;
        for (;;) {
            if (e & 1u) {
                for (int k = 0; k < K; ++k) r.v[k] = first ? base.v[k] : r.v[k] * base.v[k];
                first = false;
            }
            e >>= 1;
            if (!e) break;
            for (int k = 0; k < K; ++k) base.v[k] = base.v[k] * base.v[k];
        }
        return r;
    }
    for (int k = 0; k < K; ++k) r.v[k] = Pow(d, x.v[k], n);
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
HWY_INLINE Pk<K> Select(const Mk<K>& m, const Pk<K>& a, const Pk<K>& b) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::IfThenElse(m.m[k], a.v[k], b.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> SelectZero(const Mk<K>& m, const Pk<K>& a) {
    Pk<K> r;
    for (int k = 0; k < K; ++k) r.v[k] = hn::IfThenElseZero(m.m[k], a.v[k]);
    return r;
}
template <int K>
HWY_INLINE Pk<K> ZeroIf(const Mk<K>& m, const Pk<K>& a) {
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
    return {Select(m, a.x, b.x), Select(m, a.y, b.y), Select(m, a.z, b.z)};
}
template <int K>
HWY_INLINE V3<K> SelectZero(const Mk<K>& m, const V3<K>& a) {
    return {SelectZero(m, a.x), SelectZero(m, a.y), SelectZero(m, a.z)};
}
template <int K>
HWY_INLINE Vec3 Lane0(const V3<K>& v) {
    return {Lane0(v.x), Lane0(v.y), Lane0(v.z)};
}
// saturate(): x < 0 → 0, x > 1 → 1, else x (NaN passes, as in the reference).
template <int K>
HWY_INLINE Pk<K> Saturate(const Pk<K>& x) {
    const Pk<K> zero = C<K>(0.0f), one = C<K>(1.0f);
    return Select(x < zero, zero, Select(x > one, one, x));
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

using lanes::kMinCos;
using lanes::LightConstants;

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
        LightTerms r = recordedTerms<LightTerms>(t, index, [](const auto& x) { return Lane0(x); });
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
    // Every lane lit, and the tile replays the light: its next answers, a byte a lane, as masks
    // (the common case of a material edit: no point, no per-lane branch).
    bool all = true;
    for (int k = 0; k < K; ++k) all = all && hn::AllTrue(d, lit.m[k]);
    if (all) {
        if (const std::uint8_t* a = nullptr; f.replayNext(li, K * kN, a)) {
            const hn::Rebind<std::uint8_t, DF> d8;
            const hn::Rebind<std::int32_t, DF> di;
            Mk<K> m;
            for (int k = 0; k < K; ++k) m.m[k] = hn::RebindMask(d, hn::Ne(hn::PromoteTo(di, hn::LoadU(d8, a + k * kN)), hn::Zero(di)));
            return m;
        }
    }
    alignas(64) float x[K * kN], y[K * kN], z[K * kN], b[K * kN], ask[K * kN];
    for (int k = 0; k < K; ++k) hn::Store(hn::IfThenElseZero(lit.m[k], hn::Set(d, 1.0f)), d, ask + k * kN);
    // A light whose answers the tile replays: read in lane order, no point needed.
    if (f.replaysAll(li, ask, K * kN, b)) {
        Mk<K> m;
        for (int k = 0; k < K; ++k) m.m[k] = hn::Gt(hn::Load(d, b + k * kN), hn::Zero(d));
        return m;
    }
    for (int k = 0; k < K; ++k) {
        hn::Store(P.x.v[k], d, x + k * kN);
        hn::Store(P.y.v[k], d, y + k * kN);
        hn::Store(P.z.v[k], d, z + k * kN);
    }
    // Only where the light faces the point (N·L > 0), as shadePoint asks; the lanes' rays as
    // packets (FrameData::shadowedMany: the answers shadowedFrom and shadowed give one by one).
    static_assert(K * kN <= FrameData::kManyMax);
    const auto oi = static_cast<std::uint32_t>(&o - f.objects.data());
    Vec3 at[K * kN];
    bool asked[K * kN], blocked[K * kN];
    std::uint32_t face[K * kN];
    for (std::size_t j = 0; j < K * kN; ++j) {
        at[j] = Vec3(x[j], y[j], z[j]);
        asked[j] = ask[j] > 0.0f;
        if (faces) face[j] = faces[j / kN][j % kN];
    }
    f.shadowedMany(li, at, asked, K * kN, oi, faces ? face : nullptr, blocked);
    for (std::size_t j = 0; j < K * kN; ++j) b[j] = blocked[j] ? 1.0f : 0.0f;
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
        lightTermsOf<kModel, Sink::kRecords>(t, P, N, V, lp, o.modelConstants, kdid);
        const Mk<K> lit = t.NoL > zero;
        if constexpr (Sink::kRecords) t.shadowed = zero;
        bool anyLit = false;  // asked only with shadows on: the unshadowed path pays nothing
        if (lp.shadows)
            for (int kk = 0; kk < K; ++kk) anyLit = anyLit || !hn::AllFalse(DF(), lit.m[kk]);
        if (anyLit) {  // blocked: no diffuse or specular term (shadePoint's zeros, lane-wise)
            const Mk<K> blocked = Blocked<K>(f, o, li, P, lit, faces);
            t.diffuse = {ZeroIf(blocked, t.diffuse.x), ZeroIf(blocked, t.diffuse.y), ZeroIf(blocked, t.diffuse.z)};
            t.specular = {ZeroIf(blocked, t.specular.x), ZeroIf(blocked, t.specular.y),
                          ZeroIf(blocked, t.specular.z)};
            if constexpr (Sink::kRecords) t.shadowed = SelectZero(blocked, one);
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

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target toggle
