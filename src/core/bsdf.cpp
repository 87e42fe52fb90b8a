#include <shadelab/bsdf.h>

#include <cmath>

#include <shadelab/microfacet.h>

namespace shadelab {

namespace {

constexpr float kInvPi = 1.0f / kPi;

float mean(Rgb c) { return (c.r + c.g + c.b) * (1.0f / 3.0f); }

Vec3 reflect(Vec3 w, Vec3 N) { return 2.0f * glm::dot(N, w) * N - w; }  // w mirrored about N

// The unit vector at polar angle (cos θ) and azimuth φ about the axis A.
Vec3 aroundAxis(Vec3 A, float cosTheta, float phi) {
    Vec3 t, b;
    orthonormalBasis(A, t, b);
    const float sinTheta = std::sqrt(glm::max(0.0f, 1.0f - cosTheta * cosTheta));
    return glm::normalize(t * (sinTheta * std::cos(phi)) + b * (sinTheta * std::sin(phi)) + A * cosTheta);
}

// A GGX visible normal for the view direction v given in the local frame (z = N), after Heitz,
// "Sampling the GGX Distribution of Visible Normals" (JCGT 7(4), 2018): stretch v to the
// hemisphere configuration, pick a point on the projected disk, unstretch.
Vec3 sampleGgxVisibleNormal(Vec3 v, float alpha, float u1, float u2) {
    const Vec3 vh = glm::normalize(Vec3(alpha * v.x, alpha * v.y, v.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const Vec3 t1 = lensq > 0.0f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq) : Vec3(1.0f, 0.0f, 0.0f);
    const Vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    const float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    const float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * std::sqrt(glm::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    const Vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(glm::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(Vec3(alpha * nh.x, alpha * nh.y, glm::max(0.0f, nh.z)));
}

}  // namespace

void orthonormalBasis(Vec3 N, Vec3& t, Vec3& b) {
    const float sign = N.z >= 0.0f ? 1.0f : -1.0f;  // as lighting.glsl's shadowBasis: −0 counts as +
    const float a = -1.0f / (sign + N.z);
    const float c = N.x * N.y * a;
    t = Vec3(1.0f + sign * N.x * N.x * a, sign * c, -sign * N.x);
    b = Vec3(c, sign + N.y * N.y * a, -N.y);
}

void sinCosTurn(float u, float& s, float& c) {
    // u = q/4 + f with q the nearest quarter turn and f ∈ [−1/8, 1/8]; a = 2πf ∈ [−π/4, π/4], where
    // the Taylor series to a⁹ (sin) and a⁸ (cos) are within 3·10⁻⁹ and 2.5·10⁻⁸: below float's step.
    const float q = std::nearbyint(4.0f * u);
    const float a = (u - 0.25f * q) * (2.0f * kPi), a2 = a * a;
    const float sa = a * (1.0f + a2 * (-1.0f / 6 + a2 * (1.0f / 120 + a2 * (-1.0f / 5040 + a2 * (1.0f / 362880)))));
    const float ca = 1.0f + a2 * (-0.5f + a2 * (1.0f / 24 + a2 * (-1.0f / 720 + a2 * (1.0f / 40320))));
    switch (static_cast<int>(q) & 3) {  // turned by q quarter turns
        case 0: s = sa; c = ca; break;
        case 1: s = ca; c = -sa; break;
        case 2: s = -sa; c = -ca; break;
        default: s = -ca; c = sa; break;
    }
}

Vec3 sampleCosineHemisphere(Vec3 N, float u1, float u2) {
    // Malley's method: a uniform point on the unit disk, lifted to the hemisphere.
    const float r = std::sqrt(u1);
    float sinPhi = 0.0f, cosPhi = 1.0f;
    sinCosTurn(u2, sinPhi, cosPhi);  // φ = 2π·u2
    Vec3 t, b;
    orthonormalBasis(N, t, b);
    const float x = r * cosPhi, y = r * sinPhi;
    // Unit without normalizing: t, b, N are orthonormal and x² + y² + z² = u1 + (1 − u1), to a
    // few units in the last place.
    return t * x + b * y + N * std::sqrt(glm::max(0.0f, 1.0f - u1));
}

Bsdf::Bsdf(const Material& m, const Reflection& r)
    : model_(r.model), microfacet_(r.microfacet), kd_(m.kd), ks_(m.ks), n_(glm::max(m.shininess, 0.0f)),
      alpha_(alphaFromRoughness(m.roughness)), sigma_(m.roughness) {
    // Blinn–Phong's lobe normalized to reflect exactly Ks at normal incidence (docs/pathtrace.md):
    // with ωo = N the half vector is at θ/2, and ∫ cos^n(θ/2) cos θ dω = 8π(n + 2^(−n/2))/((n+2)(n+4)).
    const double n = n_;
    blinnNorm_ = static_cast<float>((n + 2.0) * (n + 4.0) / (8.0 * M_PI * (n + std::exp2(-0.5 * n))));
    diffuseWeight_ = glm::max(mean(kd_), 0.0f);
    switch (model_) {
        case ReflectionModel::Lambert:
            specularWeight_ = 0.0f;
            break;
        case ReflectionModel::CookTorrance:
            // Schlick's F reaches 1 at grazing angles even for F0 = Ks = 0: the lobe is never
            // black, so it is always sampled a little.
            specularWeight_ = glm::max(mean(ks_), 0.05f);
            break;
        case ReflectionModel::Phong:
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::OrenNayar:
            specularWeight_ = glm::max(mean(ks_), 0.0f);
            break;
    }
    specularChance_ = black() ? 0.0f : specularWeight_ / (diffuseWeight_ + specularWeight_);
}

Rgb Bsdf::diffuse(Vec3 N, Vec3 wo, Vec3 wi) const {
    const Rgb lambert = kd_ * kInvPi;
    if (model_ == ReflectionModel::OrenNayar) return lambert * orenNayarFactor(N, wi, wo, sigma_);
    return lambert;
}

Rgb Bsdf::specular(Vec3 N, Vec3 wo, Vec3 wi) const {
    switch (model_) {
        case ReflectionModel::Lambert:
            return Rgb(0.0f);
        case ReflectionModel::Phong: {
            const float RoV = glm::dot(reflect(wi, N), wo);
            return ks_ * ((n_ + 2.0f) / (2.0f * kPi) * powSafe(glm::max(RoV, 0.0f), n_));
        }
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::OrenNayar: {
            const Vec3 H = glm::normalize(wi + wo);
            return ks_ * (blinnNorm_ * powSafe(glm::max(glm::dot(N, H), 0.0f), n_));
        }
        case ReflectionModel::CookTorrance: {
            const Vec3 H = glm::normalize(wi + wo);
            return brdfCookTorrance(glm::dot(N, wi), glm::dot(N, wo), glm::dot(N, H), glm::dot(wo, H), alpha_, ks_,
                                    microfacet_);
        }
    }
    return Rgb(0.0f);
}

float Bsdf::specularPdf(Vec3 N, Vec3 wo, Vec3 wi) const {
    switch (model_) {
        case ReflectionModel::Lambert:
            return 0.0f;
        case ReflectionModel::Phong: {
            const float c = glm::dot(reflect(wo, N), wi);
            return c > 0.0f ? (n_ + 1.0f) / (2.0f * kPi) * powSafe(c, n_) : 0.0f;
        }
        case ReflectionModel::BlinnPhong:
        case ReflectionModel::OrenNayar: {
            const Vec3 H = glm::normalize(wi + wo);
            const float NoH = glm::dot(N, H), WoH = glm::dot(wo, H);
            if (NoH <= 0.0f || WoH <= 0.0f) return 0.0f;
            return (n_ + 1.0f) / (2.0f * kPi) * powSafe(NoH, n_) / (4.0f * WoH);
        }
        case ReflectionModel::CookTorrance: {
            const Vec3 H = glm::normalize(wi + wo);
            const float NoH = glm::dot(N, H), WoH = glm::dot(wo, H), NoV = glm::dot(N, wo);
            if (NoH <= 0.0f || WoH <= 0.0f || NoV <= 0.0f) return 0.0f;
            const float D = microfacetD(NoH, alpha_, microfacet_.distribution);
            if (microfacet_.distribution == Distribution::GGX) {
                // Visible normals: D_v(h) = G1(ωo)·(ωo·h)·D(h)/(N·ωo); p(ωi) = D_v/(4 ωo·h).
                const float G1 = 1.0f / (1.0f + lambdaSmith(NoV, alpha_, Distribution::GGX));
                return G1 * D / (4.0f * NoV);
            }
            return D * NoH / (4.0f * WoH);  // Beckmann: h distributed as D(h)(N·h)
        }
    }
    return 0.0f;
}

Rgb Bsdf::eval(Vec3 N, Vec3 wo, Vec3 wi) const {
    if (glm::dot(N, wi) <= 0.0f || glm::dot(N, wo) <= 0.0f) return Rgb(0.0f);
    if (model_ == ReflectionModel::Lambert) return kd_ * kInvPi;  // + a black specular lobe: the same bits
    return diffuse(N, wo, wi) + specular(N, wo, wi);
}

float Bsdf::pdf(Vec3 N, Vec3 wo, Vec3 wi) const {
    const float NoL = glm::dot(N, wi);
    if (NoL <= 0.0f || glm::dot(N, wo) <= 0.0f || black()) return 0.0f;
    const float ps = specularChance_;
    if (!(ps > 0.0f)) return NoL * kInvPi;  // (1 − 0)·(N·ωi/π): the same bits
    return (1.0f - ps) * (NoL * kInvPi) + ps * specularPdf(N, wo, wi);
}

std::optional<BsdfSample> Bsdf::sample(Vec3 N, Vec3 wo, float u1, float u2, float uLobe) const {
    if (black() || glm::dot(N, wo) <= 0.0f) return std::nullopt;
    Vec3 wi;
    if (uLobe >= specularChance()) {
        wi = sampleCosineHemisphere(N, u1, u2);
    } else {
        switch (model_) {
            case ReflectionModel::Lambert:
                return std::nullopt;  // unreachable: its specular chance is 0
            case ReflectionModel::Phong:
                wi = aroundAxis(reflect(wo, N), std::pow(u1, 1.0f / (n_ + 1.0f)), 2.0f * kPi * u2);
                break;
            case ReflectionModel::BlinnPhong:
            case ReflectionModel::OrenNayar: {
                const Vec3 H = aroundAxis(N, std::pow(u1, 1.0f / (n_ + 1.0f)), 2.0f * kPi * u2);
                wi = reflect(wo, H);
                break;
            }
            case ReflectionModel::CookTorrance: {
                Vec3 H;
                if (microfacet_.distribution == Distribution::GGX) {
                    Vec3 t, b;
                    orthonormalBasis(N, t, b);
                    const Vec3 v(glm::dot(wo, t), glm::dot(wo, b), glm::dot(wo, N));
                    const Vec3 h = sampleGgxVisibleNormal(v, alpha_, u1, u2);
                    H = glm::normalize(t * h.x + b * h.y + N * h.z);
                } else {
                    const float tan2 = -alpha_ * alpha_ * std::log1p(-glm::min(u1, 0.99999994f));
                    H = aroundAxis(N, 1.0f / std::sqrt(1.0f + tan2), 2.0f * kPi * u2);
                }
                wi = reflect(wo, H);
                break;
            }
        }
    }
    const float NoL = glm::dot(N, wi);
    if (NoL <= 0.0f) return std::nullopt;
    BsdfSample s;
    s.wi = wi;
    s.f = eval(N, wo, wi);
    s.pdf = pdf(N, wo, wi);
    if (!(s.pdf > 0.0f)) return std::nullopt;
    // Lambert: (Kd/π)·(N·ωi)/((N·ωi)/π) = Kd exactly.
    s.weight = model_ == ReflectionModel::Lambert ? kd_ : s.f * (NoL / s.pdf);
    return s;
}

}  // namespace shadelab
