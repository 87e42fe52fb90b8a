// The microfacet models: hand-computed D, G, F and S; reciprocity; normalization of D; the
// white furnace; Oren–Nayar at σ = 0; energy concentrating at the mirror direction; guards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <shadelab/microfacet.h>
#include <shadelab/shade.h>

using namespace shadelab;

namespace {

const Microfacet kBeckmannCT{Distribution::Beckmann, Geometry::CookTorrance};
const Microfacet kGgxSmith{Distribution::GGX, Geometry::Smith};

void expectRel(double actual, double expected, double rel = 1e-4) {
    EXPECT_NEAR(actual, expected, rel * std::max(1.0, std::abs(expected)));
}

}  // namespace

TEST(Microfacet, DistributionsByHand) {
    // Peak (N·H = 1): tan θh = 0, so both D = 1/(π·α²). Roughness 0.5 → α = 0.25, α² = 0.0625:
    // 1/(π·0.0625) = 16/π = 5.092958.
    expectRel(D_Beckmann(1.0f, 0.25f), 16.0 / M_PI);
    expectRel(D_GGX(1.0f, 0.25f), 16.0 / M_PI);
    // Beckmann, N·H = 0.9, α = 0.5: cos² = 0.81, tan² = 0.19/0.81 = 0.234568; exp(−0.234568/0.25)
    // = exp(−0.938272) = 0.391304; π·α²·cos⁴ = π·0.25·0.6561 = 0.515300 → D = 0.759371.
    expectRel(D_Beckmann(0.9f, 0.5f), 0.759371);
    // GGX, N·H = 0.9, α = 0.5: (N·H)²(α² − 1) + 1 = 0.81·(−0.75) + 1 = 0.3925;
    // α²/(π·0.3925²) = 0.25/(π·0.154056) = 0.516548.
    expectRel(D_GGX(0.9f, 0.5f), 0.516548);
    // Below the horizon: 0.
    EXPECT_EQ(D_Beckmann(0.0f, 0.3f), 0.0f);
    EXPECT_EQ(D_GGX(-0.2f, 0.3f), 0.0f);
}

TEST(Microfacet, GeometryByHand) {
    // Cook–Torrance G, N·L 0.8, N·V 0.3, N·H 0.9, V·H 0.7: 2·N·H/V·H = 1.8/0.7 = 2.571429;
    // ×N·V = 0.771429, ×N·L = 2.057143 → min(1, 0.771429, 2.057143) = 0.771429.
    expectRel(G_CookTorrance(0.8f, 0.3f, 0.9f, 0.7f), 0.771429);
    // With N·V 0.6 nothing is masked: min(1, 1.542857, 2.057143) = 1.
    EXPECT_EQ(G_CookTorrance(0.8f, 0.6f, 0.9f, 0.7f), 1.0f);
    // Height-correlated Smith (GGX), α = 0.5. Λ(c) = ½(√(1 + α²·tan²θ) − 1):
    //   N·V 0.6: tan² = 0.64/0.36 = 1.777778, √(1 + 0.444444) = 1.201850, Λ = 0.100925;
    //   N·L 0.8: tan² = 0.36/0.64 = 0.5625,   √(1 + 0.140625) = 1.068000, Λ = 0.034000;
    //   G = 1/(1 + 0.100925 + 0.034000) = 0.881115.
    expectRel(lambdaSmith(0.6f, 0.5f, Distribution::GGX), 0.100925);
    expectRel(G_SmithCorrelated(0.8f, 0.6f, 0.5f, Distribution::GGX), 0.881115);
    // Λ = 0 at normal incidence: G = 1 when both are along N.
    EXPECT_EQ(G_SmithCorrelated(1.0f, 1.0f, 0.5f, Distribution::GGX), 1.0f);
}

TEST(Microfacet, FresnelByHand) {
    // Schlick, F0 = 0.04, V·H = 0.5: 0.04 + 0.96·0.5⁵ = 0.04 + 0.03 = 0.07. At V·H = 1: F0;
    // at grazing V·H = 0: 1 (f90 = 1).
    const Rgb F = F_Schlick(Rgb(0.04f, 0.5f, 1.0f), 0.5f);
    expectRel(F.r, 0.07);
    expectRel(F.g, 0.5 + 0.5 * 0.03125);  // 0.515625
    expectRel(F.b, 1.0);
    expectRel(F_Schlick(Rgb(0.04f), 1.0f).r, 0.04);
    expectRel(F_Schlick(Rgb(0.04f), 0.0f).r, 1.0);
}

TEST(Microfacet, WholeSpecularByHand) {
    // N = (0,0,1), L = (½, 0, √3/2), V = (−0.6, 0, 0.8): N·L = 0.866025, N·V = 0.8.
    // L + V = (−0.1, 0, 1.666025), |L + V| = 1.669024, H = (−0.059915, 0, 0.998203):
    // N·H = 0.998203, V·H = 0.035949 + 0.798563 = 0.834512. Roughness 0.5 → α = 0.25. F0 = 0.9:
    // F = 0.9 + 0.1·(1 − 0.834512)⁵ = 0.9 + 0.1·0.000124 = 0.900012.
    const Vec3 N(0, 0, 1), L(0.5f, 0.0f, std::sqrt(3.0f) / 2.0f), V(-0.6f, 0.0f, 0.8f);
    const Vec3 H = glm::normalize(L + V);
    const float NoL = glm::dot(N, L), NoV = glm::dot(N, V), NoH = glm::dot(N, H), VoH = glm::dot(V, H);
    expectRel(NoH, 0.998203);
    expectRel(VoH, 0.834512);
    // Beckmann: cos² θh = 0.996410, tan² = 0.003603, /α² = 0.057648, exp(−0.057648) = 0.943982;
    //   π·α²·cos⁴ = π·0.0625·0.992833 = 0.194941 → D = 4.842384.
    //   G: 2·N·H/V·H = 2.392307; ×N·V = 1.913844, ×N·L = 2.071802 → G = 1.
    //   S/Is = π·D·G·F/(4·N·V) = π·4.842384·1·0.900012/3.2 = 4.278658.
    const CookTorranceTerms b = specularCookTorrance(NoL, NoV, NoH, VoH, 0.25f, Rgb(0.9f), kBeckmannCT);
    expectRel(b.D, 4.842384);
    EXPECT_EQ(b.G, 1.0f);
    expectRel(b.F.r, 0.900012);
    expectRel(b.S.r, 4.278658);
    // GGX + Smith: (N·H)²(α² − 1) + 1 = 0.996410·(−0.9375) + 1 = 0.065866; D = 0.0625/(π·0.004338)
    //   = 4.585794. Λ(0.8) = ½(√(1 + 0.0625·0.5625) − 1) = 0.008689, Λ(0.866025) = ½(√(1 +
    //   0.0625·0.333333) − 1) = 0.005194 → G = 1/1.013883 = 0.986307 (0.986296 unrounded).
    //   S/Is = π·4.585794·0.986296·0.900012/3.2 = 3.996410.
    const CookTorranceTerms g = specularCookTorrance(NoL, NoV, NoH, VoH, 0.25f, Rgb(0.9f), kGgxSmith);
    expectRel(g.D, 4.585794);
    expectRel(g.G, 0.986296);
    expectRel(g.S.r, 3.996410);
    // Through the whole equation: a light of Is = 1 in direction L, ks = 0.9, kd = 0, ka = 0.
    Material m;
    m.ka = Rgb(0.0f);
    m.kd = Rgb(0.0f);
    m.ks = Rgb(0.9f);
    m.roughness = 0.5f;
    PunctualLight light;
    light.type = PunctualLight::Type::Directional;
    light.direction = -L;
    light.color.is = Rgb(1.0f);
    const std::vector<PunctualLight> lights{light};
    expectRel(shadePoint({Vec3(0.0f), N, V}, m, {ReflectionModel::CookTorrance, kBeckmannCT}, lights, Rgb(0.0f)).r, 4.278658);
    expectRel(shadePoint({Vec3(0.0f), N, V}, m, {ReflectionModel::CookTorrance, kGgxSmith}, lights, Rgb(0.0f)).r, 3.996410);
    // S = 0 where N·V ≤ 0 or N·L ≤ 0.
    EXPECT_EQ(specularCookTorrance(NoL, -0.1f, NoH, VoH, 0.25f, Rgb(0.9f), kBeckmannCT).S.r, 0.0f);
    EXPECT_EQ(specularCookTorrance(0.0f, NoV, NoH, VoH, 0.25f, Rgb(0.9f), kGgxSmith).S.r, 0.0f);
}

namespace {

// A deterministic spread of unit vectors in the upper hemisphere.
Vec3 hemisphere(int i, int n) {
    const float z = 0.05f + 0.95f * (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
    const float phi = 2.399963f * static_cast<float>(i);  // golden angle
    const float r = std::sqrt(1.0f - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

// The BRDF of the local model's Cook–Torrance term, as the renderer computes it
// (specularCookTorrance: S = π·D·G·F / (4·N·V) multiplies Is directly, so S = π·(N·L)·f):
// f = S / (π·N·L).
Rgb localBrdf(float NoL, float NoV, float NoH, float VoH, float alpha, Rgb f0, const Microfacet& mf) {
    return specularCookTorrance(NoL, NoV, NoH, VoH, alpha, f0, mf).S / (kPi * std::max(NoL, 1e-6f));  // 1e-6: the library's smallest cosine
}

}  // namespace

TEST(Microfacet, Reciprocity) {
    // f(L, V) = f(V, L) for the BRDF the renderer's term implies: D and F depend on H
    // (symmetric), and G is symmetric in L and V.
    const Vec3 N(0, 0, 1);
    for (const Microfacet& mf : {kBeckmannCT, kGgxSmith, Microfacet{Distribution::Beckmann, Geometry::Smith}})
        for (float roughness : {0.2f, 0.5f, 0.9f})
            for (int i = 0; i < 40; ++i) {
                const Vec3 L = hemisphere(i, 40), V = hemisphere(39 - i, 40);
                const Vec3 H = glm::normalize(L + V);
                const float a = alphaFromRoughness(roughness);
                const Rgb f = localBrdf(glm::dot(N, L), glm::dot(N, V), glm::dot(N, H), glm::dot(V, H), a, Rgb(0.5f), mf);
                const Rgb g = localBrdf(glm::dot(N, V), glm::dot(N, L), glm::dot(N, H), glm::dot(L, H), a, Rgb(0.5f), mf);
                expectRel(f.r, g.r, 1e-5);
            }
}

TEST(Microfacet, DistributionsIntegrateToOne) {
    // ∫ D(h)(N·h) dω = 2π ∫₀^{π/2} D(cos θ) cos θ sin θ dθ = 1, by the midpoint rule on 200 000
    // steps (the narrowest lobe, α = 0.0025, spans ~300 of them).
    constexpr int kSteps = 200000;
    for (Distribution d : {Distribution::Beckmann, Distribution::GGX})
        for (float roughness : {0.05f, 0.1f, 0.2f, 0.3f, 0.5f, 0.7f, 0.9f, 1.0f}) {
            const float alpha = alphaFromRoughness(roughness);
            double sum = 0.0;
            const double dt = (M_PI / 2.0) / kSteps;
            for (int i = 0; i < kSteps; ++i) {
                const double t = (i + 0.5) * dt;
                sum += microfacetD(static_cast<float>(std::cos(t)), alpha, d) * std::cos(t) * std::sin(t) * dt;
            }
            const double integral = 2.0 * M_PI * sum;
            std::printf("[normalization] %-8s roughness %.2f  ∫D(N·h)dω = %.5f\n",
                        d == Distribution::GGX ? "ggx" : "beckmann", roughness, integral);
            EXPECT_NEAR(integral, 1.0, 0.01) << "roughness " << roughness;
        }
}

namespace {

// Directional albedo ∫ f(L, V)(N·L) dωL for F0 = 1, by importance sampling the half vector from
// D(h)(N·h) on a stratified grid. The test's own double-precision D gives the pdf; the BRDF of
// the renderer's term (localBrdf: its own D and G) is what is integrated, so errors in either show. Also returns the part
// of the albedo that arrives from within `cone` radians of the mirror direction.
struct Albedo {
    double total = 0.0, nearMirror = 0.0;
};

Albedo albedo(float thetaV, float roughness, const Microfacet& mf, double cone = 0.0, int grid = 256) {
    const double alpha = alphaFromRoughness(roughness);
    const glm::dvec3 N(0, 0, 1), V(std::sin(thetaV), 0, std::cos(thetaV));
    const glm::dvec3 R(-V.x, -V.y, V.z);  // mirror of V about N
    Albedo a;
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
            const double u1 = (i + 0.5) / grid, u2 = (j + 0.5) / grid;
            const double tan2 = mf.distribution == Distribution::GGX ? alpha * alpha * u1 / (1.0 - u1)
                                                                     : -alpha * alpha * std::log(1.0 - u1);
            const double c = 1.0 / std::sqrt(1.0 + tan2), s = std::sqrt(1.0 - c * c), phi = 2.0 * M_PI * u2;
            const glm::dvec3 H(s * std::cos(phi), s * std::sin(phi), c);
            const double VoH = glm::dot(V, H);
            if (VoH <= 0.0) continue;
            const glm::dvec3 L = 2.0 * VoH * H - V;
            if (L.z <= 0.0) continue;
            const double D = mf.distribution == Distribution::GGX
                                 ? alpha * alpha / (M_PI * std::pow(c * c * (alpha * alpha - 1.0) + 1.0, 2.0))
                                 : std::exp(-tan2 / (alpha * alpha)) / (M_PI * alpha * alpha * std::pow(c, 4.0));
            const double pdfL = D * c / (4.0 * VoH);  // pdf of L = pdf of H · |dωh/dωl|
            const double f = localBrdf(static_cast<float>(L.z), static_cast<float>(V.z), static_cast<float>(c),
                                              static_cast<float>(VoH), static_cast<float>(alpha), Rgb(1.0f), mf).r;
            const double w = f * L.z / pdfL / (grid * grid);
            a.total += w;
            if (std::acos(std::clamp(glm::dot(L, R), -1.0, 1.0)) < cone) a.nearMirror += w;
        }
    return a;
}

}  // namespace

TEST(Microfacet, WhiteFurnaceBound) {
    // With F0 = 1 (F = 1) a microfacet BRDF reflects at most what arrives: albedo ≤ 1 for every
    // view angle and roughness (the estimate is within ~0.3 % with these samples).
    for (const Microfacet& mf : {kBeckmannCT, kGgxSmith}) {
        double lo = 2.0, hi = 0.0;
        for (float deg : {0.0f, 15.0f, 30.0f, 45.0f, 60.0f, 75.0f, 85.0f, 89.0f})
            for (float roughness : {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f, 1.0f}) {
                const double e = albedo(deg * kPi / 180.0f, roughness, mf).total;
                EXPECT_LE(e, 1.005) << deg << "° roughness " << roughness;
                lo = std::min(lo, e);
                hi = std::max(hi, e);
            }
        // Smooth surfaces seen head-on lose almost nothing: the bound is not met trivially.
        EXPECT_GT(albedo(0.0f, 0.1f, mf).total, 0.97);
        std::printf("[white furnace] %s: directional albedo in [%.5f, %.5f] over 8 angles × 10 roughnesses\n",
                    mf.distribution == Distribution::GGX ? "ggx+smith" : "beckmann+cook-torrance", lo, hi);
    }
}

TEST(Microfacet, SmallRoughnessConcentratesAtTheMirror) {
    // Roughness 0.1 (α = 0.01): ≥ 95 % of the reflected energy comes from within 5° of the
    // mirror direction; at roughness 0.8 most of it comes from outside that cone.
    const double cone = 5.0 * M_PI / 180.0;
    for (const Microfacet& mf : {kBeckmannCT, kGgxSmith}) {
        const Albedo smooth = albedo(0.5f, 0.1f, mf, cone), rough = albedo(0.5f, 0.8f, mf, cone);
        EXPECT_GT(smooth.nearMirror / smooth.total, 0.95);
        EXPECT_LT(rough.nearMirror / rough.total, 0.5);
    }
}

TEST(Microfacet, NoNanOrInfinity) {
    const float cosines[] = {-1.0f, -1e-8f, 0.0f, 1e-30f, 1e-8f, 1e-4f, 0.3f, 1.0f};
    for (const Microfacet& mf : {kBeckmannCT, kGgxSmith, Microfacet{Distribution::Beckmann, Geometry::Smith},
                                 Microfacet{Distribution::GGX, Geometry::CookTorrance}})
        for (float roughness : {0.0f, 1e-4f, 0.01f, 0.5f, 1.0f})
            for (float NoL : cosines)
                for (float NoV : cosines)
                    for (float NoH : cosines)
                        for (float VoH : cosines) {
                            const auto t = specularCookTorrance(NoL, NoV, NoH, VoH, alphaFromRoughness(roughness),
                                                                Rgb(1.0f), mf);
                            ASSERT_TRUE(std::isfinite(t.S.r) && std::isfinite(t.D) && std::isfinite(t.G))
                                << NoL << " " << NoV << " " << NoH << " " << VoH << " r " << roughness;
                        }
    // Oren–Nayar with grazing and coincident directions.
    const Vec3 N(0, 0, 1);
    for (Vec3 L : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0.6f, 0.8f)})
        for (Vec3 V : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, -1, 0), Vec3(0, 0, -1)})
            EXPECT_TRUE(std::isfinite(orenNayarFactor(N, L, V, 1.0f)));
}

TEST(OrenNayar, SigmaZeroIsLambertExactly) {
    // σ = 0: A = 1, B = 0, so the diffuse term is Lambert's, bit for bit; the specular is
    // Blinn–Phong's, so the whole colour equals blinn-phong's.
    Material m;
    m.ks = Rgb(0.5f);
    m.shininess = 20.0f;
    m.roughness = 0.0f;
    PunctualLight l;
    l.position = {1, 2, 3};
    l.color = {Rgb(0.1f), Rgb(1.0f), Rgb(1.0f)};
    const std::vector<PunctualLight> lights{l};
    for (int i = 0; i < 50; ++i) {
        const Vec3 N = hemisphere(i, 50), V = hemisphere(49 - i, 50);
        const SurfacePoint s{Vec3(0.1f * i, 0, 0), N, V};
        EXPECT_EQ(shadePoint(s, m, ReflectionModel::OrenNayar, lights, Rgb(0.2f)),
                  shadePoint(s, m, ReflectionModel::BlinnPhong, lights, Rgb(0.2f)));
    }
}

TEST(OrenNayar, FactorByHand) {
    // σ = 0.5: σ² = 0.25, A = 1 − 0.25/(2·0.58) = 0.784483, B = 0.45·0.25/0.34 = 0.330882.
    // L at θi = 60° and V at θr = 30° in the same azimuth (cos(φi − φr) = 1): a = 60°, b = 30°:
    // A + B·sin 60°·tan 30° = 0.784483 + 0.330882·0.866025·0.577350 = 0.784483 + 0.165441 = 0.949924.
    const Vec3 N(0, 0, 1);
    const Vec3 L(std::sin(kPi / 3), 0, std::cos(kPi / 3)), V(std::sin(kPi / 6), 0, std::cos(kPi / 6));
    expectRel(orenNayarFactor(N, L, V, 0.5f), 0.949924);
    // Opposite azimuths: max(0, cos 180°) = 0, so only A.
    const Vec3 V2(-std::sin(kPi / 6), 0, std::cos(kPi / 6));
    expectRel(orenNayarFactor(N, L, V2, 0.5f), 0.784483);
}
