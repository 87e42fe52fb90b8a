#include <shadelab/light.h>

#include <shadelab/shade.h>  // shadelab/detail/local_model.h

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace shadelab {

float attenuationFactor(const Attenuation& att, float D) {
    const float denom = att.a + D * (att.b + D * att.c);  // a + b·D + c·D², Horner form as Mesa
    return 1.0f / glm::max(denom, std::numeric_limits<float>::min());
}

float spotFactor(float cosAngle, bool hasCone, float cosCutoff, float exponent) {
    if (!hasCone) return 1.0f;                 // cutoff 180: GL's spot_i = 1, exponent unused
    if (cosAngle < cosCutoff) return 0.0f;     // outside the cone (GL 2.1 eq. 2.5)
    return powSafe(glm::max(cosAngle, 0.0f), exponent);
}

Incidence incidence(const PunctualLight& light, Vec3 P) {
    // local_model-inl.h's incidenceOf, the one the renderers' light terms use.
    lanes::LightTermsOf<float, Vec3> t{};
    lanes::incidenceOf(t, lanes::lightConstants(light, Material{}), P);
    return {t.L, t.distance, t.fAtt, t.fSpot};
}

Vec3 areaSamplePosition(const AreaLight& a, int i, int j) {
    const float u = (static_cast<float>(i) + 0.5f) / static_cast<float>(a.samplesU) - 0.5f;
    const float v = (static_cast<float>(j) + 0.5f) / static_cast<float>(a.samplesV) - 0.5f;
    return a.position + a.edgeU * u + a.edgeV * v;
}

namespace {

// cos of a cutoff in degrees, exact at 90° (std::cos(π/2) is 6e-17, not 0).
float cosDegrees(float deg) {
    if (deg == 90.0f) return 0.0f;
    return static_cast<float>(std::cos(static_cast<double>(deg) * (3.14159265358979323846 / 180.0)));
}

struct Expander {
    std::vector<PunctualLight>& out;
    int source;

    void operator()(const PointLight& l) const {
        PunctualLight p;
        p.type = PunctualLight::Type::Point;
        p.position = l.position;
        p.color = l.color;
        p.attenuation = l.attenuation;
        p.source = source;
        p.castsShadow = l.shadows;
        out.push_back(p);
    }
    void operator()(const DirectionalLight& l) const {
        PunctualLight p;
        p.type = PunctualLight::Type::Directional;
        p.direction = glm::normalize(l.direction);
        p.color = l.color;
        p.source = source;
        p.castsShadow = l.shadows;
        out.push_back(p);
    }
    void operator()(const SpotLight& l) const {
        PunctualLight p;
        p.type = PunctualLight::Type::Spot;
        p.position = l.position;
        p.direction = glm::normalize(l.direction);
        p.color = l.color;
        p.attenuation = l.attenuation;
        p.hasCone = l.cutoff != 180.0f;
        p.cosCutoff = p.hasCone ? cosDegrees(l.cutoff) : -1.0f;
        p.cutoff = l.cutoff;
        p.exponent = l.exponent;
        p.source = source;
        p.castsShadow = l.shadows;
        out.push_back(p);
    }
    void operator()(const AreaLight& l) const {
        const float share = 1.0f / static_cast<float>(l.samplesU * l.samplesV);
        for (int j = 0; j < l.samplesV; ++j)
            for (int i = 0; i < l.samplesU; ++i) {
                PunctualLight p;
                p.type = PunctualLight::Type::Point;
                p.position = areaSamplePosition(l, i, j);
                if (l.cosine) {  // a Lambertian emitter: f_spot = max(−L·n, 0), a spot of exponent 1 and cutoff 90°
                    p.type = PunctualLight::Type::Spot;
                    p.direction = glm::normalize(glm::cross(l.edgeU, l.edgeV));
                    p.hasCone = true;
                    p.cosCutoff = 0.0f;
                    p.cutoff = 90.0f;
                    p.exponent = 1.0f;
                }
                p.color = {l.color.ia * share, l.color.id * share, l.color.is * share};
                p.attenuation = l.attenuation;
                p.source = source;
                p.sample = j * l.samplesU + i;
                p.castsShadow = l.shadows;
                out.push_back(p);
            }
    }
};

}  // namespace

std::vector<PunctualLight> expandLights(std::span<const Light> lights) {
    std::vector<PunctualLight> out;
    for (std::size_t k = 0; k < lights.size(); ++k)
        std::visit(Expander{out, static_cast<int>(k)}, lights[k]);
    return out;
}

std::vector<int> areaSampleOrder(int nu, int nv) {
    nu = std::max(nu, 1);
    nv = std::max(nv, 1);
    int levels = 0;
    while ((1 << levels) < std::max(nu, nv)) ++levels;
    const int side = 1 << levels;
    // The Bayer index of cell (x, y) shifted so that (⌊nu/2⌋, ⌊nv/2⌋) is cell (0, 0): the
    // coordinates' lowest bits give its most significant base-4 digit, so each coarser lattice
    // comes first.
    const auto rank = [&](int i, int j) {
        const int x = (i - nu / 2 + side) % side, y = (j - nv / 2 + side) % side;
        long long r = 0;
        for (int l = 0; l < levels; ++l) r = r * 4 + 2 * (((x >> l) ^ (y >> l)) & 1) + ((y >> l) & 1);
        return r;
    };
    std::vector<int> order(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a % nu, a / nu) < rank(b % nu, b / nu); });
    return order;
}

int refinementChunks(std::span<const Light> lights) {
    int fewest = 0;
    for (const Light& l : lights)
        if (const auto* a = std::get_if<AreaLight>(&l); a && a->samplesU * a->samplesV > 1)
            fewest = fewest == 0 ? a->samplesU * a->samplesV : std::min(fewest, a->samplesU * a->samplesV);
    int chunks = 1;
    while (chunks * 2 <= std::min(fewest, 64)) chunks *= 2;
    return chunks;
}

std::vector<Light> partialLights(std::span<const Light> lights, int first, int last, int chunks) {
    std::vector<Light> out;
    for (const Light& l : lights) {
        const auto* a = std::get_if<AreaLight>(&l);
        const int n = a ? a->samplesU * a->samplesV : 1;
        if (!a || n <= 1 || chunks <= 1) {
            out.push_back(l);
            continue;
        }
        const std::vector<int> order = areaSampleOrder(a->samplesU, a->samplesV);
        const auto from = static_cast<std::size_t>(static_cast<long long>(first) * n / chunks);
        const auto to = std::max(from + 1, static_cast<std::size_t>(static_cast<long long>(last) * n / chunks));
        const float share = 1.0f / static_cast<float>(to - from);
        const LightColor color{a->color.ia * share, a->color.id * share, a->color.is * share};
        for (std::size_t k = from; k < to && k < order.size(); ++k) {
            const Vec3 at = areaSamplePosition(*a, order[k] % a->samplesU, order[k] / a->samplesU);
            if (a->cosine) {
                SpotLight s;
                s.position = at;
                s.direction = glm::normalize(glm::cross(a->edgeU, a->edgeV));
                s.cutoff = 90.0f;
                s.exponent = 1.0f;
                s.color = color;
                s.attenuation = a->attenuation;
                s.shadows = a->shadows;
                out.push_back(s);
            } else {
                out.push_back(PointLight{at, color, a->attenuation, a->shadows});
            }
        }
    }
    return out;
}

}  // namespace shadelab
