// The fast path: the tile stage and the lighting of points in SIMD, over 4 × 4 pixel blocks.
//
// One source, compiled by Highway for each x86 target (AVX-512, AVX2, SSE4, and a one-lane
// scalar fallback) and chosen at run time. A block is 16 lanes: one vector on AVX-512, two on
// AVX2, four on SSE4. The geometry's arithmetic is the reference's (src/render/kernels_ref.cpp)
// operation for operation — the same order, IEEE division and square root, no fused
// multiply-add — so coverage, depth, weights, positions and normals give the same bits. The
// shading is the reference's own: the templates of shadelab/detail/local_model-inl.h (one
// light's terms of eq. 10.7, the microfacet D, G, F), included (simd/shade-inl.h) into each target's
// namespace and instantiated for packs of lanes, differing from the scalar instance only in
// `Pow`/`Exp` (simd/fastmath-inl.h), with a stated error, in place of libm's. The output is the same on every
// target, and within 1/255 of the reference (tests/render/fastpath_test.cpp, every microfacet
// branch).
//
// The stages are in src/render/simd/, one Highway "-inl.h" each, included below in this order:
// fastmath (the lane types, Pow, Exp), shade (eq. 10.7 over packs of lanes), setup (the vertex
// stage, triage and setup), raster (coverage and depth), resolve (the pixels lit and written).
// This file keeps the probe's and the tests' one-point entries and the table each target exports.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/kernels_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <cstring>
#include <limits>

#include <shadelab/shade.h>

#include "render/frame.h"

// The stages, each compiled for this target (the anonymous namespace they share is this file's).
#include "render/simd/fastmath-inl.h"
#include "render/simd/shade-inl.h"
#include "render/simd/setup-inl.h"
#include "render/simd/raster-inl.h"
#include "render/simd/resolve-inl.h"

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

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
