// The fast path, by stage: the lane types, the block's lane tables and the fast power, exp2, log2.
//
// A Highway "-inl.h": no include guard of its own but a per-target toggle, because
// src/render/kernels_simd.cpp (read its opening comment first) includes it once for each x86 target
// it compiles.
#if defined(SHADELAB_RENDER_SIMD_FASTMATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHADELAB_RENDER_SIMD_FASTMATH_INL_H_
#undef SHADELAB_RENDER_SIMD_FASTMATH_INL_H_
#else
#define SHADELAB_RENDER_SIMD_FASTMATH_INL_H_
#endif

#include <hwy/highway.h>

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

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target toggle
