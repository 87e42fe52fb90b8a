// A finely tessellated sphere in Phong shading, compared per pixel with the exact ray–sphere
// solution computed here in double precision (its own implementation of eq. 10.7, not the
// library's). Bounds from the issue: mean ≤ 0.25/255 and max ≤ 2/255 on pixels away from the
// silhouette.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include <shadelab/render.h>
#include <shadelab/shapes.h>

using namespace shadelab;

namespace {

using dvec3 = glm::dvec3;

struct Stats {
    double mean = 0.0;
    int max = 0;
    int compared = 0;
    int coverageMismatch = 0;
};

Scene baseScene(ReflectionModel model) {
    Scene s;
    s.image = {160, 160, Rgb(0.0f)};
    s.camera.eye = {0.0f, 0.5f, 4.0f};
    s.camera.target = {0.0f, 0.0f, 0.0f};
    s.camera.fovY = 36.0f;
    s.render.shading = ShadingMode::Phong;
    s.render.reflection = model;
    s.ambient = Rgb(0.1f);
    Object o;
    o.shape = "sphere";
    o.mesh = makeSphere(1.0f, 384, 192);
    o.material.ka = {0.2f, 0.15f, 0.1f};
    o.material.kd = {0.6f, 0.45f, 0.3f};
    o.material.ks = {0.5f, 0.5f, 0.5f};
    o.material.shininess = 24.0f;
    s.objects.push_back(o);
    return s;
}

// The exact colour of eq. 10.7 for one light at a point of the true sphere.
struct RefLight {
    PunctualLight::Type type;
    dvec3 position, direction;
    dvec3 ia, id, is;
    double a = 1, b = 0, c = 0, cosCutoff = -1, exponent = 0;
    bool cone = false;
};

dvec3 referenceColor(const Scene& s, const std::vector<RefLight>& lights, dvec3 P, dvec3 N, dvec3 V,
                     double& nearestConeEdge) {
    const Material& m = s.objects[0].material;
    const dvec3 ka(m.ka), kd(m.kd), ks(m.ks);
    dvec3 I = ka * dvec3(s.ambient);
    nearestConeEdge = 1.0;
    for (const RefLight& l : lights) {
        dvec3 L;
        double att = 1.0, spot = 1.0;
        if (l.type == PunctualLight::Type::Directional) {
            L = -glm::normalize(l.direction);
        } else {
            const double D = glm::length(l.position - P);
            L = (l.position - P) / D;
            att = 1.0 / (l.a + l.b * D + l.c * D * D);
            if (l.cone) {
                const double cosAngle = glm::dot(-L, glm::normalize(l.direction));
                nearestConeEdge = std::min(nearestConeEdge, std::abs(cosAngle - l.cosCutoff));
                spot = cosAngle < l.cosCutoff ? 0.0 : std::pow(std::max(cosAngle, 0.0), l.exponent);
            }
        }
        const double NoL = glm::dot(N, L), NoV = glm::dot(N, V);
        const dvec3 H = glm::normalize(L + V);
        const double NoH = glm::dot(N, H), VoH = glm::dot(V, H);
        dvec3 spec(0.0);
        double diffuse = std::max(NoL, 0.0);
        const ReflectionModel model = s.render.reflection;
        if (NoL > 0.0) {
            if (model == ReflectionModel::Phong)
                spec = ks * std::pow(std::max(glm::dot(2.0 * NoL * N - L, V), 0.0), double(m.shininess));
            else if (model == ReflectionModel::BlinnPhong || model == ReflectionModel::OrenNayar)
                spec = ks * std::pow(std::max(NoH, 0.0), double(m.shininess));
        }
        if (model == ReflectionModel::OrenNayar && NoL > 0.0) {
            // A + B·max(0, cos(φi − φr))·sin a·tan b, σ = roughness.
            const double s2 = double(m.roughness) * m.roughness;
            const double A = 1.0 - s2 / (2.0 * (s2 + 0.33)), B = 0.45 * s2 / (s2 + 0.09);
            const double ti = std::acos(NoL), tr = std::acos(std::clamp(NoV, -1.0, 1.0));
            const dvec3 Lp = L - NoL * N, Vp = V - NoV * N;
            const double cosPhi = glm::length(Lp) > 0 && glm::length(Vp) > 0
                                      ? std::max(0.0, glm::dot(glm::normalize(Lp), glm::normalize(Vp)))
                                      : 0.0;
            diffuse *= A + B * cosPhi * std::sin(std::max(ti, tr)) * std::tan(std::min(ti, tr));
        }
        if (model == ReflectionModel::CookTorrance && NoL > 0.0 && NoV > 0.0) {
            // S/Is = π·D·G·F/(4·N·V), α = roughness², F0 = ks.
            const double a = std::max(double(m.roughness) * m.roughness, 1e-3), a2 = a * a;
            const double c2 = NoH * NoH, tan2 = (1.0 - c2) / c2;
            const bool ggx = s.render.microfacet.distribution == Distribution::GGX;
            const double D = ggx ? a2 / (M_PI * std::pow(c2 * (a2 - 1.0) + 1.0, 2.0))
                                 : std::exp(-tan2 / a2) / (M_PI * a2 * c2 * c2);
            double G;
            if (s.render.microfacet.geometry == Geometry::Smith) {
                auto lambda = [&](double c) { return 0.5 * (std::sqrt(1.0 + a2 * (1.0 - c * c) / (c * c)) - 1.0); };
                G = 1.0 / (1.0 + lambda(NoV) + lambda(NoL));
            } else {
                G = std::min({1.0, 2.0 * NoH * NoV / VoH, 2.0 * NoH * NoL / VoH});
            }
            const dvec3 F = ks + (dvec3(1.0) - ks) * std::pow(1.0 - VoH, 5.0);
            spec = M_PI * D * G * F / (4.0 * NoV);
        }
        I += att * spot * (ka * l.ia + kd * l.id * diffuse + l.is * spec);
    }
    return I;
}

Stats compare(const Scene& s, const std::vector<RefLight>& lights) {
    const Image img = renderCpu(s, {2});
    const int W = s.image.width, H = s.image.height;
    const glm::dmat4 view = glm::lookAtRH(dvec3(s.camera.eye), dvec3(s.camera.target), dvec3(s.camera.up));
    const glm::dmat4 proj = glm::perspectiveRH_NO(glm::radians(double(s.camera.fovY)), double(W) / H,
                                                  double(s.camera.nearPlane), double(s.camera.farPlane));
    const glm::dmat4 inv = glm::inverse(proj * view);
    const dvec3 eye(s.camera.eye);
    Stats st;
    double sum = 0.0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            // The eye ray through the pixel centre.
            const double xn = 2.0 * (x + 0.5) / W - 1.0, yn = 1.0 - 2.0 * (y + 0.5) / H;
            const glm::dvec4 far4 = inv * glm::dvec4(xn, yn, 1.0, 1.0);
            const dvec3 d = glm::normalize(dvec3(far4) / far4.w - eye);
            // |eye + t·d|² = 1: t² + 2(eye·d)t + |eye|² − 1 = 0
            const double bq = glm::dot(eye, d), cq = glm::dot(eye, eye) - 1.0, disc = bq * bq - cq;
            const std::uint8_t* px = img.pixel(x, y);
            const bool drawn = px[0] || px[1] || px[2];
            if (disc <= 0.0) {
                st.coverageMismatch += drawn;
                continue;
            }
            const dvec3 P = eye + (-bq - std::sqrt(disc)) * d, N = P, V = glm::normalize(eye - P);
            if (glm::dot(N, V) < 0.2) continue;  // near the silhouette: facets differ from the sphere
            double coneEdge;
            const dvec3 I = referenceColor(s, lights, P, N, V, coneEdge);
            if (coneEdge < 2e-3) continue;        // on a spot light's hard cone edge
            for (int c = 0; c < 3; ++c) {
                const int expected = static_cast<int>(std::lround(255.0 * std::clamp(I[c], 0.0, 1.0)));
                const int diff = std::abs(expected - int(px[c]));
                st.max = std::max(st.max, diff);
                sum += diff;
            }
            ++st.compared;
        }
    st.mean = sum / (3.0 * st.compared);
    return st;
}

RefLight refOf(const Light& l) {
    RefLight r{};
    if (const auto* p = std::get_if<PointLight>(&l)) {
        r = {PunctualLight::Type::Point, dvec3(p->position), dvec3(0), dvec3(p->color.ia), dvec3(p->color.id),
             dvec3(p->color.is), p->attenuation.a, p->attenuation.b, p->attenuation.c};
    } else if (const auto* d = std::get_if<DirectionalLight>(&l)) {
        r = {PunctualLight::Type::Directional, dvec3(0), dvec3(d->direction), dvec3(d->color.ia), dvec3(d->color.id),
             dvec3(d->color.is)};
    } else if (const auto* sp = std::get_if<SpotLight>(&l)) {
        r = {PunctualLight::Type::Spot, dvec3(sp->position), dvec3(sp->direction), dvec3(sp->color.ia),
             dvec3(sp->color.id), dvec3(sp->color.is), sp->attenuation.a, sp->attenuation.b, sp->attenuation.c};
        r.cone = sp->cutoff != 180.0f;
        r.cosCutoff = std::cos(double(sp->cutoff) * M_PI / 180.0);
        r.exponent = sp->exponent;
    }
    return r;
}

Light pointLight() {
    PointLight p;
    p.position = {2.0f, 2.5f, 3.0f};
    p.color = {Rgb(0.2f), Rgb(0.9f, 0.8f, 0.7f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.05f, 0.01f};
    return p;
}

Light directionalLight() {
    DirectionalLight d;
    d.direction = {-1.0f, -0.5f, -1.0f};
    d.color = {Rgb(0.0f), Rgb(0.5f, 0.6f, 0.7f), Rgb(0.8f)};
    return d;
}

Light spotLight() {
    SpotLight s;
    s.position = {-1.0f, 3.0f, 2.0f};
    s.direction = {0.3f, -1.0f, -0.6f};
    s.cutoff = 14.0f;  // the cone's edge crosses the sphere
    s.exponent = 6.0f;
    s.color = {Rgb(0.1f), Rgb(1.0f, 0.9f, 0.6f), Rgb(1.0f)};
    s.attenuation = {0.5f, 0.1f, 0.0f};
    return s;
}

void check(const char* name, ReflectionModel model, std::vector<Light> lights, Microfacet mf = {},
           float roughness = 0.4f) {
    Scene s = baseScene(model);
    s.render.microfacet = mf;
    s.objects[0].material.roughness = roughness;
    if (model == ReflectionModel::CookTorrance) s.objects[0].material.ks = {0.95f, 0.64f, 0.54f};  // copper's F0
    s.lights = lights;
    std::vector<RefLight> ref;
    for (const auto& l : lights) ref.push_back(refOf(l));
    const Stats st = compare(s, ref);
    std::printf("[analytic sphere] %-28s pixels %5d  mean %.4f/255  max %d/255  coverage mismatches %d\n", name,
                st.compared, st.mean, st.max, st.coverageMismatch);
    EXPECT_GT(st.compared, 8000);
    EXPECT_LE(st.mean, 0.25) << name;
    EXPECT_LE(st.max, 2) << name;
}

}  // namespace

TEST(AnalyticSphere, PointLightPhong) { check("point, phong", ReflectionModel::Phong, {pointLight()}); }
TEST(AnalyticSphere, DirectionalLightPhong) { check("directional, phong", ReflectionModel::Phong, {directionalLight()}); }
TEST(AnalyticSphere, SpotLightPhong) { check("spot, phong", ReflectionModel::Phong, {spotLight()}); }
TEST(AnalyticSphere, AllThreeBlinnPhong) {
    check("point+directional+spot, blinn", ReflectionModel::BlinnPhong, {pointLight(), directionalLight(), spotLight()});
}
TEST(AnalyticSphere, AllThreeLambert) {
    check("point+directional+spot, lambert", ReflectionModel::Lambert, {pointLight(), directionalLight(), spotLight()});
}
TEST(AnalyticSphere, CookTorranceBeckmann) {
    check("all three, cook-torrance beckmann", ReflectionModel::CookTorrance,
          {pointLight(), directionalLight(), spotLight()}, {Distribution::Beckmann, Geometry::CookTorrance});
}
TEST(AnalyticSphere, CookTorranceGgxSmith) {
    check("all three, cook-torrance ggx+smith", ReflectionModel::CookTorrance,
          {pointLight(), directionalLight(), spotLight()}, {Distribution::GGX, Geometry::Smith});
}
TEST(AnalyticSphere, CookTorranceSmoothBeckmann) {
    check("point, cook-torrance r=0.2", ReflectionModel::CookTorrance, {pointLight()}, {}, 0.2f);
}
TEST(AnalyticSphere, OrenNayar) {
    check("all three, oren-nayar σ=0.8", ReflectionModel::OrenNayar, {pointLight(), directionalLight(), spotLight()}, {},
          0.8f);
}
