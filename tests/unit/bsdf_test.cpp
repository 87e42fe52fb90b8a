// The path tracer's BRDFs (bsdf.h): what each reflects in all (its albedo, integrated by
// quadrature), that sampling finds the same albedo (the furnace test of every strategy), that
// sample() reports the density pdf() gives, reciprocity, and the normalizations by hand.
#include <gtest/gtest.h>

#include <algorithm>

#include <iostream>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <shadelab/bsdf.h>
#include <shadelab/microfacet.h>

namespace shadelab {
namespace {

const Vec3 kN(0.0f, 0.0f, 1.0f);

Vec3 fromAngles(float theta, float phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// ∫ f(ωo, ωi) cos θi dωi over the hemisphere: the midpoint rule in (θ, φ), dω = sin θ dθ dφ,
// 1,000 × 1,000 cells (0.0016 rad in θ, 0.0063 in φ): fine enough for the sharpest lobes here
// (Phong n = 100 and GGX α = 0.09 are ~0.1 rad wide).
Rgb albedoByQuadrature(const Bsdf& b, Vec3 wo) {
    constexpr int kT = 1000, kP = 1000;
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < kT; ++i) {
        const double theta = 0.5 * M_PI * (i + 0.5) / kT;
        const double w = std::cos(theta) * std::sin(theta);
        for (int j = 0; j < kP; ++j) {
            const float phi = static_cast<float>(2.0 * M_PI * (j + 0.5) / kP);
            const Rgb f = b.eval(kN, wo, fromAngles(static_cast<float>(theta), phi));
            for (int c = 0; c < 3; ++c) sum[c] += f[c] * w;
        }
    }
    const double cell = (0.5 * M_PI / kT) * (2.0 * M_PI / kP);
    return Rgb(static_cast<float>(sum[0] * cell), static_cast<float>(sum[1] * cell), static_cast<float>(sum[2] * cell));
}

struct Estimate {
    double mean = 0, stderr_ = 0;
};

// E[f cos θi / pdf] with ωi from sample(), red channel, and its standard error.
Estimate albedoBySampling(const Bsdf& b, Vec3 wo, int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double s = 0, s2 = 0;
    for (int k = 0; k < n; ++k) {
        const float u1 = u(rng), u2 = u(rng), u3 = u(rng);
        double x = 0;
        if (const auto smp = b.sample(kN, wo, u1, u2, u3)) x = smp->f.r * glm::dot(kN, smp->wi) / smp->pdf;
        s += x;
        s2 += x * x;
    }
    const double mean = s / n;
    return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / n)};
}

struct Case {
    std::string name;
    ReflectionModel model;
    float kd, ks, shininess, roughness;
    Microfacet mf;
};

std::vector<Case> cases() {
    const Microfacet beckmannCT{Distribution::Beckmann, Geometry::CookTorrance};
    const Microfacet ggxSmith{Distribution::GGX, Geometry::Smith};
    const Microfacet beckmannSmith{Distribution::Beckmann, Geometry::Smith};
    return {
        {"lambert", ReflectionModel::Lambert, 0.8f, 0.0f, 0.0f, 0.5f, {}},
        {"phong n=1", ReflectionModel::Phong, 0.0f, 1.0f, 1.0f, 0.5f, {}},
        {"phong n=20", ReflectionModel::Phong, 0.3f, 0.6f, 20.0f, 0.5f, {}},
        {"phong n=100", ReflectionModel::Phong, 0.0f, 1.0f, 100.0f, 0.5f, {}},
        {"blinn n=10", ReflectionModel::BlinnPhong, 0.0f, 1.0f, 10.0f, 0.5f, {}},
        {"blinn n=100", ReflectionModel::BlinnPhong, 0.5f, 0.5f, 100.0f, 0.5f, {}},
        {"oren-nayar s=0.5", ReflectionModel::OrenNayar, 0.9f, 0.0f, 0.0f, 0.5f, {}},
        {"cook-torrance beckmann r=0.5", ReflectionModel::CookTorrance, 0.0f, 0.9f, 0.0f, 0.5f, beckmannCT},
        {"cook-torrance beckmann-smith r=0.3", ReflectionModel::CookTorrance, 0.2f, 0.7f, 0.0f, 0.3f, beckmannSmith},
        {"cook-torrance ggx r=0.3", ReflectionModel::CookTorrance, 0.0f, 1.0f, 0.0f, 0.3f, ggxSmith},
        {"cook-torrance ggx r=0.8", ReflectionModel::CookTorrance, 0.5f, 0.04f, 0.0f, 0.8f, ggxSmith},
    };
}

Bsdf makeBsdf(const Case& c) {
    Material m;
    m.kd = Rgb(c.kd);
    m.ks = Rgb(c.ks);
    m.shininess = c.shininess;
    m.roughness = c.roughness;
    return Bsdf(m, Reflection(c.model, c.mf));
}

// The furnace test of every BRDF's sampling: the albedo its samples estimate equals the albedo
// integrated from eval() (within 4 standard errors and 1 %), at four view angles; and no BRDF
// reflects more than comes in (albedo ≤ 1 for coefficients ≤ 1, up to the quadrature's error).
TEST(Bsdf, FurnaceSampledAlbedoEqualsEvaluated) {
    for (const Case& c : cases()) {
        const Bsdf b = makeBsdf(c);
        for (float thetoDeg : {0.0f, 30.0f, 60.0f, 80.0f}) {
            const Vec3 wo = fromAngles(glm::radians(thetoDeg), 0.3f);
            const float expected = albedoByQuadrature(b, wo).r;
            const Estimate e = albedoBySampling(b, wo, 400000, 7u);
            SCOPED_TRACE(c.name + " at θo = " + std::to_string(thetoDeg));
            EXPECT_NEAR(e.mean, expected, std::max(4.0 * e.stderr_, 0.01 * expected) + 1e-4)
                << "sampled " << e.mean << " ± " << e.stderr_ << ", evaluated " << expected;
            EXPECT_LE(expected, 1.0f + 0.005f);
            std::printf("[furnace] %-36s θo %2.0f°: albedo %.4f evaluated, %.4f ± %.4f sampled\n", c.name.c_str(), thetoDeg,
                        expected, e.mean, e.stderr_);
        }
    }
}

// sample() reports the density pdf() gives at the direction it chose, the value eval() gives, and
// the throughput weight f·(N·ωi)/pdf (for Lambert Kd itself: (Kd/π)·cos θ / (cos θ/π)).
TEST(Bsdf, SampleReportsPdfAndValue) {
    for (const Case& c : cases()) {
        const Bsdf b = makeBsdf(c);
        const Vec3 wo = fromAngles(0.7f, 1.1f);
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        for (int k = 0; k < 200; ++k) {
            const auto s = b.sample(kN, wo, u(rng), u(rng), u(rng));
            if (!s) continue;
            SCOPED_TRACE(c.name);
            EXPECT_NEAR(s->pdf, b.pdf(kN, wo, s->wi), 1e-4f * s->pdf);
            EXPECT_EQ(s->f, b.eval(kN, wo, s->wi));
            const Rgb w = s->f * (glm::dot(kN, s->wi) / s->pdf);
            EXPECT_NEAR(s->weight.r, w.r, 1e-5f * std::max(1.0f, w.r));
            EXPECT_NEAR(s->weight.g, w.g, 1e-5f * std::max(1.0f, w.g));
            EXPECT_NEAR(s->weight.b, w.b, 1e-5f * std::max(1.0f, w.b));
        }
    }
}

// sinCosTurn(u) is sin and cos of 2πu to float's precision: against libm in double at 4,097
// points of [0, 1) (every quarter-turn boundary among them, where the reduction switches), within
// 3·10⁻⁷ (a couple of float steps at 1), and exactly 0 and 1 at u = 0.
TEST(Bsdf, SinCosOfATurn) {
    double worst = 0.0;
    for (int i = 0; i <= 4096; ++i) {
        const float u = std::min(static_cast<float>(i) / 4096.0f, 0.99999994f);
        float s = 0.0f, c = 0.0f;
        sinCosTurn(u, s, c);
        const double a = 2.0 * M_PI * static_cast<double>(u);
        worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
    }
    std::cout << "sinCosTurn: worst error " << worst << "\n";
    EXPECT_LT(worst, 3e-7);
    float s = 1.0f, c = 0.0f;
    sinCosTurn(0.0f, s, c);
    EXPECT_EQ(s, 0.0f);
    EXPECT_EQ(c, 1.0f);
}

// Reciprocity: f(ωo, ωi) = f(ωi, ωo) for every model.
TEST(Bsdf, Reciprocal) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (const Case& c : cases()) {
        const Bsdf b = makeBsdf(c);
        for (int k = 0; k < 100; ++k) {
            const Vec3 a = fromAngles(1.5f * u(rng), 6.28f * u(rng)), d = fromAngles(1.5f * u(rng), 6.28f * u(rng));
            const Rgb f1 = b.eval(kN, a, d), f2 = b.eval(kN, d, a);
            SCOPED_TRACE(c.name);
            EXPECT_NEAR(f1.r, f2.r, 1e-5f * std::max(1.0f, f1.r));
        }
    }
}

// The normalizations by hand.
TEST(Bsdf, NormalizationsByHand) {
    // Lambert: f = Kd/π everywhere, so its albedo is ∫ Kd/π cos θ dω = Kd/π · π = Kd.
    Material m;
    m.kd = Rgb(0.8f, 0.5f, 0.2f);
    m.ks = Rgb(0.0f);
    const Bsdf lambert(m, Reflection(ReflectionModel::Lambert));
    EXPECT_FLOAT_EQ(lambert.eval(kN, kN, fromAngles(1.0f, 2.0f)).g, 0.5f / kPi);
    EXPECT_NEAR(albedoByQuadrature(lambert, kN).g, 0.5f, 1e-4f);

    // Phong at normal incidence: R = N, so the lobe is Ks·(n+2)/(2π)·cos^n θ and its albedo
    // Ks·(n+2)/(2π)·∫ cos^(n+1) θ dω = Ks·(n+2)/(2π)·2π/(n+2) = Ks, for every n.
    m.kd = Rgb(0.0f);
    m.ks = Rgb(0.6f);
    for (float n : {0.0f, 1.0f, 10.0f, 50.0f}) {
        m.shininess = n;
        const Bsdf phong(m, Reflection(ReflectionModel::Phong));
        EXPECT_NEAR(albedoByQuadrature(phong, kN).r, 0.6f, 2e-3f) << "n = " << n;
        // At θi = 0 the lobe's peak is Ks·(n+2)/(2π): n = 10 gives 0.6·12/(2π) = 1.14592.
        if (n == 10.0f) {
            EXPECT_NEAR(phong.eval(kN, kN, kN).r, 0.6f * 12.0f / (2.0f * kPi), 1e-6f);
            EXPECT_NEAR(phong.eval(kN, kN, kN).r, 1.14592f, 1e-5f);
        }
    }

    // Blinn–Phong: the lobe's albedo is Ks at normal incidence for every n, by its normalization
    // c(n) = (n+2)(n+4)/(8π(n + 2^(−n/2))); at N = H: Ks·c(n); n = 8: 0.6·10·12/(8π·8.0625) = 0.2842.
    for (float n : {0.0f, 1.0f, 8.0f, 60.0f}) {
        m.shininess = n;
        const Bsdf blinn(m, Reflection(ReflectionModel::BlinnPhong));
        EXPECT_NEAR(albedoByQuadrature(blinn, kN).r, 0.6f, 2e-3f) << "n = " << n;
        if (n == 8.0f) {
            EXPECT_NEAR(blinn.eval(kN, kN, kN).r, 0.6f * 120.0f / (8.0f * kPi * 8.0625f), 1e-6f);
        }
    }
    m.shininess = 0.0f;  // n = 0: c = 8/(8π) = 1/π, the lobe is Lambert's
    EXPECT_NEAR(Bsdf(m, Reflection(ReflectionModel::BlinnPhong)).eval(kN, kN, fromAngles(1.0f, 0.0f)).r, 0.6f / kPi, 1e-6f);

    // Cook–Torrance is the local model's BRDF itself: at ωi = ωo = N, D·G·F/4 with F = F0 = Ks.
    m.roughness = 0.5f;  // α = 0.25: D_GGX(1) = 1/(π α²) = 5.09296, G = 1, F = 0.6: 0.763944
    const Bsdf ct(m, Reflection(ReflectionModel::CookTorrance, Microfacet{Distribution::GGX, Geometry::Smith}));
    EXPECT_NEAR(ct.eval(kN, kN, kN).r, 0.763944f, 1e-4f);
}

// Nothing reflects below the surface, and a black material reflects nothing.
TEST(Bsdf, BelowTheSurfaceAndBlack) {
    Material m;
    m.ks = Rgb(0.5f);
    m.shininess = 10.0f;
    const Bsdf b(m, Reflection(ReflectionModel::Phong));
    const Vec3 below(0.0f, 0.6f, -0.8f);
    EXPECT_EQ(b.eval(kN, kN, below), Rgb(0.0f));
    EXPECT_EQ(b.pdf(kN, kN, below), 0.0f);
    EXPECT_FALSE(b.sample(kN, below, 0.3f, 0.3f, 0.3f));
    m.kd = m.ks = Rgb(0.0f);
    EXPECT_TRUE(Bsdf(m, Reflection(ReflectionModel::Phong)).black());
    EXPECT_FALSE(Bsdf(m, Reflection(ReflectionModel::Phong)).sample(kN, kN, 0.3f, 0.3f, 0.3f));
}

}  // namespace
}  // namespace shadelab
