// Every term of eq. 10.7 against values computed by hand (the arithmetic is in the comments).
#include <gtest/gtest.h>

#include <cmath>

#include <shadelab/light.h>
#include <shadelab/shade.h>

using namespace shadelab;

namespace {

constexpr float kEps = 1e-6f;

void expectRgb(Rgb a, Rgb b, float eps = 1e-5f) {
    EXPECT_NEAR(a.r, b.r, eps);
    EXPECT_NEAR(a.g, b.g, eps);
    EXPECT_NEAR(a.b, b.b, eps);
}

PunctualLight pointLight(Vec3 p, LightColor c, Attenuation a = {}) {
    PunctualLight l;
    l.type = PunctualLight::Type::Point;
    l.position = p;
    l.color = c;
    l.attenuation = a;
    return l;
}

}  // namespace

TEST(Attenuation, HandValues) {
    // [1, 0.1, 0.02] at D = 5: 1 / (1 + 0.5 + 0.02·25) = 1 / 2 = 0.5
    EXPECT_NEAR(attenuationFactor({1.0f, 0.1f, 0.02f}, 5.0f), 0.5f, kEps);
    // Fig 10-29, [0, 0, 1] at D = 2: 1 / 4
    EXPECT_NEAR(attenuationFactor({0.0f, 0.0f, 1.0f}, 2.0f), 0.25f, kEps);
    // Fig 10-30, [0.25, 0.25, 0.5] at D = 2: 1 / (0.25 + 0.5 + 2) = 1 / 2.75
    EXPECT_NEAR(attenuationFactor({0.25f, 0.25f, 0.5f}, 2.0f), 1.0f / 2.75f, kEps);
    // Fig 10-31, [0, 1, 0] at D = 4: 1 / 4
    EXPECT_NEAR(attenuationFactor({0.0f, 1.0f, 0.0f}, 4.0f), 0.25f, kEps);
    // k0 < 1 amplifies (GL does not clamp): [0.5, 0, 0] → 2
    EXPECT_NEAR(attenuationFactor({0.5f, 0.0f, 0.0f}, 3.0f), 2.0f, kEps);
    // A light at the point with a = 0: finite, no infinity or NaN.
    EXPECT_TRUE(std::isfinite(attenuationFactor({0.0f, 0.0f, 1.0f}, 0.0f)));
}

TEST(Spot, HandValues) {
    const float cos30 = std::cos(30.0f * kPi / 180.0f);
    // Cutoff 30°: at 31° off the axis the factor is 0; at 29° it is cos(29°)^0 = 1.
    EXPECT_EQ(spotFactor(std::cos(31.0f * kPi / 180.0f), true, cos30, 0.0f), 0.0f);
    EXPECT_EQ(spotFactor(std::cos(29.0f * kPi / 180.0f), true, cos30, 0.0f), 1.0f);
    // Cutoff 90°, exponent 8, at 60°: cos 60° = 0.5, 0.5^8 = 1/256.
    EXPECT_NEAR(spotFactor(0.5f, true, 0.0f, 8.0f), 1.0f / 256.0f, kEps);
    // Cutoff 180 (no cone): 1 whatever the angle and exponent (GL eq. 2.5).
    EXPECT_EQ(spotFactor(-0.9f, false, -1.0f, 8.0f), 1.0f);
}

TEST(Spot, IncidenceUsesAngleToAxis) {
    // Spot at (0, 2, 0) pointing down (0, −1, 0), cutoff 60°, exponent 2. At P = (1, 0, 0):
    // light→P = (1, −2, 0)/√5, its cosine with the axis is 2/√5 = 0.894 (26.6° < 60°),
    // so f_spot = 0.8.  Distance √5, attenuation [1, 0, 0] → f_att = 1.
    SpotLight s;
    s.position = {0, 2, 0};
    s.direction = {0, -1, 0};
    s.cutoff = 60;
    s.exponent = 2;
    const std::vector<Light> lights{s};
    const auto p = expandLights(lights);
    ASSERT_EQ(p.size(), 1u);
    const Incidence inc = incidence(p[0], {1, 0, 0});
    EXPECT_NEAR(inc.fSpot, 0.8f, 1e-6f);
    EXPECT_NEAR(inc.distance, std::sqrt(5.0f), 1e-6f);
    EXPECT_NEAR(inc.L.y, 2.0f / std::sqrt(5.0f), 1e-6f);
    // At P = (3, 0, 0): cosine 2/√13 = 0.555 → 56.3°, inside; at (4, 0, 0): 2/√20 → 63.4°, outside.
    EXPECT_GT(incidence(p[0], {3, 0, 0}).fSpot, 0.0f);
    EXPECT_EQ(incidence(p[0], {4, 0, 0}).fSpot, 0.0f);
}

TEST(Reflection, PhongAndBlinnFactors) {
    // N = (0,0,1), L = (0,0.6,0.8): N·L = 0.8; R = 2·0.8·N − L = (0,−0.6,0.8).
    // V = N: R·V = 0.8 → Phong n = 2 gives 0.64.
    EXPECT_NEAR(specularPhong(0.8f, 0.8f, 2.0f), 0.64f, kEps);
    // H = normalize(L + V) = normalize(0, 0.6, 1.8): N·H = 1.8/√3.6 → (N·H)² = 3.24/3.6 = 0.9.
    const float NoH = 1.8f / std::sqrt(3.6f);
    EXPECT_NEAR(specularBlinnPhong(0.8f, NoH, 2.0f), 0.9f, kEps);
    // No highlight when the light is behind the surface (N·L ≤ 0), even if R·V > 0.
    EXPECT_EQ(specularPhong(-0.1f, 0.9f, 2.0f), 0.0f);
    EXPECT_EQ(specularBlinnPhong(0.0f, 0.9f, 2.0f), 0.0f);
    // n = 0: x^0 = 1 for any x ≥ 0 (also x = 0), the same on every backend.
    EXPECT_EQ(specularPhong(0.5f, -0.3f, 0.0f), 1.0f);
    EXPECT_EQ(diffuseLambert(-0.5f), 0.0f);
}

TEST(Reflection, LightTermsPhong) {
    // Point light at (0, 3, 4) seen from P = 0 with N = (0, 0, 1): D = 5, L = (0, 0.6, 0.8).
    // V = (0, 0, 1). Attenuation [1, 0.1, 0.02] → f_att = 0.5 (see above).
    // Material ka (0.1, 0.2, 0.3), kd (0.5, 0.25, 1), ks (1, 1, 0.5), n = 2;
    // light ia (1, 1, 1), id (1, 0.5, 1), is (1, 1, 1).
    //   ambient  = 0.5·ka·ia          = (0.05, 0.1, 0.15)
    //   diffuse  = 0.5·kd·id·0.8      = (0.2, 0.05, 0.4)
    //   specular = 0.5·ks·is·0.8²     = (0.32, 0.32, 0.16)
    Material m;
    m.ka = {0.1f, 0.2f, 0.3f};
    m.kd = {0.5f, 0.25f, 1.0f};
    m.ks = {1.0f, 1.0f, 0.5f};
    m.shininess = 2.0f;
    const PunctualLight l = pointLight({0, 3, 4}, {{1, 1, 1}, {1, 0.5f, 1}, {1, 1, 1}}, {1.0f, 0.1f, 0.02f});
    const SurfacePoint s{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}};
    const LightTerms t = lightTerms(s, m, ReflectionModel::Phong, l, 0);
    EXPECT_NEAR(t.inc.fAtt, 0.5f, kEps);
    EXPECT_NEAR(t.NoL, 0.8f, kEps);
    expectRgb(t.R, {0.0f, -0.6f, 0.8f});
    expectRgb(t.ambient, {0.05f, 0.1f, 0.15f});
    expectRgb(t.diffuse, {0.2f, 0.05f, 0.4f});
    expectRgb(t.specular, {0.32f, 0.32f, 0.16f});

    // The whole equation adds emission ke = (0.01, 0, 0) and ka·A with A = 0.2:
    //   I = (0.01, 0, 0) + (0.02, 0.04, 0.06) + (0.57, 0.47, 0.71) = (0.60, 0.51, 0.77)
    m.ke = {0.01f, 0.0f, 0.0f};
    const std::vector<PunctualLight> lights{l};
    expectRgb(shadePoint(s, m, ReflectionModel::Phong, lights, Rgb(0.2f)), {0.60f, 0.51f, 0.77f});
    // Lambert drops the specular: (0.60, 0.51, 0.77) − (0.32, 0.32, 0.16) = (0.28, 0.19, 0.61)
    expectRgb(shadePoint(s, m, ReflectionModel::Lambert, lights, Rgb(0.2f)), {0.28f, 0.19f, 0.61f});
    // Blinn–Phong: (N·H)² = 0.9 → specular 0.5·ks·0.9 = (0.45, 0.45, 0.225)
    //   I = 0.28, 0.19, 0.61 + (0.45, 0.45, 0.225) = (0.73, 0.64, 0.835)
    expectRgb(shadePoint(s, m, ReflectionModel::BlinnPhong, lights, Rgb(0.2f)), {0.73f, 0.64f, 0.835f});
}

TEST(Reflection, AmbientAttenuatedAndSpotted) {
    // A spot light whose cone misses the point contributes nothing, ambient included
    // (f_spot multiplies the whole bracket); emission and global ambient remain.
    PunctualLight l = pointLight({0, 0, 2}, {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}});
    l.type = PunctualLight::Type::Spot;
    l.direction = {1, 0, 0};  // pointing away
    l.hasCone = true;
    l.cosCutoff = std::cos(0.3f);
    Material m;  // GL defaults: ka 0.2, kd 0.8
    m.ke = {0.1f, 0.1f, 0.1f};
    const SurfacePoint s{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}};
    const std::vector<PunctualLight> lights{l};
    // I = ke + ka·A = 0.1 + 0.2·0.5 = 0.2
    expectRgb(shadePoint(s, m, ReflectionModel::Phong, lights, Rgb(0.5f)), Rgb(0.2f));
}

TEST(Reflection, GlDefaultScene) {
    // GL's default material under a white directional light straight on, global ambient 0.2:
    // 0.2·0.2 + 0.8·1 = 0.84 (lighting-spec §1.2).
    DirectionalLight d;
    d.direction = {0, 0, -1};
    d.color = {{0, 0, 0}, {1, 1, 1}, {1, 1, 1}};
    const std::vector<Light> scene{d};
    const auto lights = expandLights(scene);
    const SurfacePoint s{{5, 7, 1}, {0, 0, 1}, {0, 0, 1}};
    expectRgb(shadePoint(s, defaultMaterial(), ReflectionModel::BlinnPhong, lights, Rgb(0.2f)), Rgb(0.84f));
    EXPECT_EQ(incidence(lights[0], s.P).fAtt, 1.0f);  // directional lights are not attenuated
}

TEST(AreaLight, SamplesAndShares) {
    // 2×2 samples of a 2×2 square at (0, 3, 0): cell centres at ±0.5 in x and z; each gets 1/4.
    AreaLight a;
    a.position = {0, 3, 0};
    a.edgeU = {2, 0, 0};
    a.edgeV = {0, 0, 2};
    a.samplesU = 2;
    a.samplesV = 2;
    a.color = {{0.4f, 0.4f, 0.4f}, {1, 1, 1}, {0.8f, 0.8f, 0.8f}};
    const std::vector<Light> scene{a};
    const auto p = expandLights(scene);
    ASSERT_EQ(p.size(), 4u);
    expectRgb(p[0].position, {-0.5f, 3.0f, -0.5f});
    expectRgb(p[1].position, {0.5f, 3.0f, -0.5f});
    expectRgb(p[2].position, {-0.5f, 3.0f, 0.5f});
    expectRgb(p[3].position, {0.5f, 3.0f, 0.5f});
    for (const auto& l : p) {
        expectRgb(l.color.id, Rgb(0.25f));
        expectRgb(l.color.ia, Rgb(0.1f));
        expectRgb(l.color.is, Rgb(0.2f));
        EXPECT_EQ(l.source, 0);
    }
    EXPECT_EQ(p[3].sample, 3);
    // Directly below at P = (0, 0, 0) with N = +y, every sample is at D = √(0.25+9+0.25) = √9.5
    // with N·L = 3/√9.5; kd = 1 → diffuse = 4 · 0.25 · 3/√9.5 = 3/√9.5 = 0.97333.
    Material m;
    m.ka = Rgb(0.0f);
    m.kd = Rgb(1.0f);
    const SurfacePoint s{{0, 0, 0}, {0, 1, 0}, {0, 1, 0}};
    expectRgb(shadePoint(s, m, ReflectionModel::Lambert, p, Rgb(0.0f)), Rgb(3.0f / std::sqrt(9.5f)));
}

TEST(Encoding, ToByte) {
    EXPECT_EQ(toByte(0.5f, false), 128);  // round(127.5) = 128
    EXPECT_EQ(toByte(1.7f, false), 255);  // clamped
    EXPECT_EQ(toByte(-0.2f, false), 0);
    EXPECT_EQ(toByte(std::nanf(""), false), 0);
    // sRGB: 0.5 → 1.055·0.5^(1/2.4) − 0.055 = 0.735357 → round(187.52) = 188
    EXPECT_EQ(toByte(0.5f, true), 188);
    // Linear segment: 0.002 → 12.92·0.002 = 0.02584 → round(6.59) = 7
    EXPECT_EQ(toByte(0.002f, true), 7);
}

TEST(Invariants, PhongAndBlinnSymmetricInLAndV) {
    // The renderer's specular factors are symmetric under L ↔ V where both face the surface:
    // Phong's R·V equals R'·L (R' the mirror of V), and Blinn's H is the same for L + V and V + L.
    // A mistake in either function (R built from the wrong vector, the N·L test on the wrong
    // side, a missing clamp) breaks the equality for some of these pairs.
    const Vec3 N = glm::normalize(Vec3(0.1f, 1.0f, 0.2f));
    int both = 0;
    for (int i = 0; i < 50; ++i) {
        const float a = 0.37f * static_cast<float>(i), b = 0.91f * static_cast<float>(i);
        const Vec3 L = glm::normalize(Vec3(std::cos(a), 1.2f * std::cos(0.3f * static_cast<float>(i)), std::sin(a)));
        const Vec3 V = glm::normalize(Vec3(std::sin(b), 0.8f, std::cos(b)));
        const float NoL = glm::dot(N, L), NoV = glm::dot(N, V);
        const Vec3 R = 2.0f * NoL * N - L, Rv = 2.0f * NoV * N - V;
        for (const float n : {1.0f, 10.0f, 51.2f}) {
            const float phong = specularPhong(NoL, glm::dot(R, V), n), phongSwapped = specularPhong(NoV, glm::dot(Rv, L), n);
            const float blinn = specularBlinnPhong(NoL, glm::dot(N, glm::normalize(L + V)), n);
            const float blinnSwapped = specularBlinnPhong(NoV, glm::dot(N, glm::normalize(V + L)), n);
            if (NoL > 0.0f && NoV > 0.0f) {
                EXPECT_NEAR(phong, phongSwapped, 2e-5f * n) << i;
                EXPECT_NEAR(blinn, blinnSwapped, 1e-6f * n) << i;
            } else if (NoL <= 0.0f) {
                EXPECT_EQ(phong, 0.0f);  // the light behind the surface: no highlight
                EXPECT_EQ(blinn, 0.0f);
            }
        }
        both += NoL > 0.0f && NoV > 0.0f;
    }
    EXPECT_GT(both, 20);  // most pairs test the symmetry itself
}

TEST(Materials, ClassicTable) {
    // 24 presets; gold = teapots.c row: Ka .24725 .1995 .0745, Kd .75164 .60648 .22648,
    // Ks .628281 .555802 .366065, shine 0.4 → GL shininess 0.4 × 128 = 51.2.
    EXPECT_EQ(materialPresets().size(), 24u + 6u);  // the classic table and the metals
    const auto gold = findMaterialPreset("gold");
    ASSERT_TRUE(gold.has_value());
    expectRgb(gold->ka, {0.24725f, 0.1995f, 0.0745f});
    expectRgb(gold->kd, {0.75164f, 0.60648f, 0.22648f});
    expectRgb(gold->ks, {0.628281f, 0.555802f, 0.366065f});
    EXPECT_FLOAT_EQ(gold->shininess, 51.2f);
    // Rubber: shine 0.078125 × 128 = 10.
    EXPECT_FLOAT_EQ(findMaterialPreset("cyan_rubber")->shininess, 10.0f);
    EXPECT_FALSE(findMaterialPreset("unobtainium").has_value());
    // GL's default material.
    const Material d = defaultMaterial();
    expectRgb(d.ka, Rgb(0.2f));
    expectRgb(d.kd, Rgb(0.8f));
    expectRgb(d.ks, Rgb(0.0f));
    EXPECT_EQ(d.shininess, 0.0f);
}
