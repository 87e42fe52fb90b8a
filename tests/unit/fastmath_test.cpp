// The SIMD path's power and exponential against libm (in double), on every target, and the
// pixel conversion against the reference's toByte. The bounds are the ones docs/rasterizer.md
// states:
//   whole exponents n ≤ 1024 (binary powering): relative error ≤ (n − 1)·2⁻²⁴, each of the
//     ⌊log2 n⌋ squarings and the products rounding once (x^(2^k) accumulates (2^k − 1) roundings);
//   other exponents, 2^(n·log2 x): relative error ≤ 5·10⁻⁶ where x^n ≥ 10⁻⁶, absolute
//     ≤ 10⁻¹¹ below;
//   exp(−e) for Beckmann's e in [0, 80): relative error ≤ 2·10⁻⁷·(1 + e).
#include <gtest/gtest.h>

#include <cmath>

#include <shadelab/shade.h>

#include "render/frame.h"

using namespace shadelab;

namespace {

std::vector<float> unitInterval() {
    std::vector<float> x;
    for (int i = 0; i <= 20000; ++i) x.push_back(static_cast<float>(i) / 20000.0f);
    for (float v : {1e-30f, 1e-20f, 1e-10f, 1e-5f, 0.999999f, 1.0000001f, 1.00001f}) x.push_back(v);
    return x;
}

}  // namespace

TEST(FastMath, WholeExponentsWithinTheirRoundingBound) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    const std::vector<float> x = unitInterval();
    std::vector<float> out(x.size());
    for (const detail::KernelTable* k : detail::simdKernels()) {
        double worst = 0.0;
        for (int n = 1; n <= 1024; n = n < 16 ? n + 1 : n + 37) {
            k->pow(x.data(), static_cast<float>(n), x.size(), out.data());
            const double bound = (n - 1) * std::ldexp(1.0, -24) + 1e-12;
            for (std::size_t i = 0; i < x.size(); ++i) {
                const double ref = std::pow(static_cast<double>(x[i]), n);
                if (ref < 1e-30) continue;  // below float's normal range: 0 or denormal either way
                const double rel = std::fabs(out[i] - ref) / ref;
                worst = std::max(worst, rel / std::max(bound, 1e-30));
                ASSERT_LE(rel, bound + 6e-8) << k->name << ": " << x[i] << "^" << n << " = " << out[i] << ", libm " << ref;
            }
        }
        std::printf("[fast math] %s whole n ≤ 1024: worst error %.2f of the bound (n−1)·2⁻²⁴\n", k->name, worst);
    }
}

TEST(FastMath, OtherExponentsWithinTheirStatedError) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    const std::vector<float> x = unitInterval();
    std::vector<float> out(x.size());
    for (const detail::KernelTable* k : detail::simdKernels()) {
        double worstRel = 0.0, worstAbs = 0.0;
        for (float n : {0.4166667f, 0.5f, 1.5f, 2.5f, 7.25f, 12.9f, 33.3f, 64.5f, 100.7f, 127.9f, 250.5f}) {
            k->pow(x.data(), n, x.size(), out.data());
            for (std::size_t i = 0; i < x.size(); ++i) {
                const double ref = std::pow(static_cast<double>(x[i]), static_cast<double>(n));
                const double err = std::fabs(out[i] - ref);
                if (ref >= 1e-6) {
                    worstRel = std::max(worstRel, err / ref);
                    ASSERT_LE(err / ref, 5e-6) << k->name << ": " << x[i] << "^" << n;
                } else {
                    worstAbs = std::max(worstAbs, err);
                    ASSERT_LE(err, 1e-11) << k->name << ": " << x[i] << "^" << n;
                }
            }
        }
        std::printf("[fast math] %s fractional n: worst relative %.2e (≥ 1e-6), absolute %.2e (below)\n", k->name, worstRel, worstAbs);
    }
}

TEST(FastMath, PowSafeConventions) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    // x^0 = 1 for every x (0^0 too), and x ≤ 0 gives 0 for n > 0, as powSafe.
    const std::vector<float> x = {0.0f, -0.0f, -1.0f, 0.5f, 1.0f, 2.0f};
    std::vector<float> out(x.size());
    for (const detail::KernelTable* k : detail::simdKernels()) {
        k->pow(x.data(), 0.0f, x.size(), out.data());
        for (float v : out) EXPECT_EQ(v, 1.0f) << k->name;
        for (float n : {1.0f, 2.5f, 32.0f}) {
            k->pow(x.data(), n, x.size(), out.data());
            for (std::size_t i = 0; i < x.size(); ++i) {
                if (x[i] <= 0.0f) {
                    EXPECT_EQ(out[i], 0.0f) << k->name << " " << x[i] << "^" << n;
                }
            }
            EXPECT_EQ(out[4], 1.0f) << k->name;  // 1^n = 1 exactly
        }
    }
}

TEST(FastMath, ExponentialOfBeckmannsRange) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    std::vector<float> e, x, out;
    for (int i = 0; i <= 80000; ++i) e.push_back(static_cast<float>(i) / 1000.0f);
    for (float v : e) x.push_back(-v);
    out.resize(x.size());
    for (const detail::KernelTable* k : detail::simdKernels()) {
        k->exp(x.data(), x.size(), out.data());
        double worst = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double ref = std::exp(static_cast<double>(x[i]));
            const double rel = std::fabs(out[i] - ref) / ref;
            worst = std::max(worst, rel / (1.0 + e[i]));
            ASSERT_LE(rel, 2e-7 * (1.0 + e[i])) << k->name << ": exp(" << x[i] << ")";
        }
        std::printf("[fast math] %s exp(−e), e in [0, 80]: worst relative error %.2e·(1 + e)\n", k->name, worst);
    }
}

TEST(FastMath, PixelBytesAreTheReferences) {
    if (detail::simdKernels().empty()) GTEST_SKIP() << "a build without Highway has no SIMD kernels to check";
    // Linear: round(255·clamp(c)) half away from zero, bit for bit (k + ½ over 255 included);
    // sRGB within 1 (its power is the fast one).
    std::vector<float> c;
    for (int i = -10; i <= 2560; ++i) c.push_back(static_cast<float>(i) / 2550.0f);
    for (int k = 0; k < 255; ++k) c.push_back((static_cast<float>(k) + 0.5f) / 255.0f);
    // Every float within 512 steps of each rounding boundary (k + ½)/255: the fast path rounds
    // as trunc(255·v + 0.49999997f); trunc(255·v + 0.5f) would be wrong at 255·v = 0.49999997
    // (v = 0x1.0101p-9, in this range), where the float sum rounds up to 1.
    for (int k = 0; k < 255; ++k) {
        float v = (static_cast<float>(k) + 0.5f) / 255.0f;
        for (int i = 0; i < 512; ++i) v = std::nextafter(v, 0.0f);
        for (int i = 0; i < 1024; ++i, v = std::nextafter(v, 2.0f)) c.push_back(v);
    }
    c.push_back(0x1.0101p-9f);
    c.push_back(std::nanf(""));
    c.push_back(INFINITY);
    while (c.size() % 3) c.push_back(0.5f);
    std::vector<std::uint8_t> out(c.size());
    for (const detail::KernelTable* k : detail::simdKernels()) {
        k->toBytes(c.data(), c.size() / 3, false, out.data());
        for (std::size_t i = 0; i < c.size(); ++i) ASSERT_EQ(out[i], toByte(c[i], false)) << k->name << " at " << c[i];
        k->toBytes(c.data(), c.size() / 3, true, out.data());
        for (std::size_t i = 0; i < c.size(); ++i) ASSERT_LE(std::abs(int(out[i]) - int(toByte(c[i], true))), 1) << k->name << " at " << c[i];
    }
}
