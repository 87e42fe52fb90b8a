#include <shadelab/pathtrace.h>
#include <shadelab/supersample.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

#include <shadelab/bsdf.h>
#include <shadelab/error.h>
#include <shadelab/occlusion.h>
#include <shadelab/render.h>

#include "util/parallel.h"
#include "util/i18n_text.h"

namespace shadelab {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// SplitMix64: a well-mixed 64-bit value from any 64-bit input (Steele et al. 2014).
std::uint64_t mix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// PCG32 (O'Neill 2014): the random numbers of one path, seeded from (seed, pixel, sample).
class Rng {
public:
    Rng() = default;
    Rng(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample) {
        state_ = 0;
        inc_ = (mix64(seed ^ mix64(pixel)) << 1) | 1u;
        next();
        state_ += mix64(mix64(seed) + sample * 0x9E3779B97F4A7C15ull + pixel);
        next();
    }
    std::uint32_t next() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    /// Uniform in [0, 1): the top 24 bits, exactly representable.
    float uniform() { return static_cast<float>(next() >> 8) * 0x1p-24f; }

private:
    std::uint64_t state_ = 0, inc_ = 1;
};

float powerHeuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    if (std::isfinite(a2 + b2)) return a2 + b2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
    // Squares past float's range (a light 10⁹ away seen at a grazing angle: a pdf of 10²⁰): the
    // same weight from the ratio of the two.
    if (a >= b) {
        const float r = b / a;
        return 1.0f / (1.0f + r * r);
    }
    const float r = a / b;
    return r * r / (1.0f + r * r);
}

// w/p for a point sampled on an area light with density p = D/G per unit solid angle (D the
// squared distance, G the area times the cosine at the light), w its power-heuristic weight against
// the BSDF's density pB: (D/G)/((D/G)² + pB²) = D·G/(D² + (pB·G)²), in one division; where that
// leaves float's range, as the two are defined.
float weightOverPdf(float D, float G, float pB) {
    const float pg = pB * G, den = D * D + pg * pg, num = D * G;
    if (std::isfinite(den) && std::isfinite(num) && den > 0.0f) return num / den;
    const float p = D / G;
    return powerHeuristic(p, pB) / p;
}

float maxComponent(Rgb c) { return std::max(c.r, std::max(c.g, c.b)); }

struct Surface {
    std::vector<Vec3> P, N;            // world space
    std::vector<std::uint32_t> tri;    // 3 vertex indices per triangle, as OcclusionScene numbers them
    std::vector<Vec3> Ng;              // each triangle's unit geometric normal (0: degenerate), outward
    std::vector<std::uint8_t> uniform; // 1 where a triangle's three vertex normals are one: N needs no interpolating
    bool smooth = true;
    float outward = 1.0f;  // −1 when the model matrix mirrors: the corners' winding is turned round
    Bsdf bsdf;
    Rgb ke{0.0f};
    bool emits = false;  // Ke is not black
    // A diffuse texture: Kd × the texel at the hit (level 0, bilinear: a path has no pixel
    // footprint to choose a level by), the BSDF made again for that Kd.
    const Texture* texture = nullptr;
    std::vector<Vec2> uv;
    Material material;
    Reflection reflection;
};

struct Emitter {  // an area light's parallelogram
    Vec3 corner{0.0f}, u{0.0f}, v{0.0f}, n{0.0f}, cuv{0.0f};
    float area = 0.0f, invCuv2 = 0.0f;
    Rgb Le{0.0f};
    bool visible = true;

    // The front face's hit within (tnear, tfar), if any.
    std::optional<float> intersect(Vec3 o, Vec3 d, float tnear, float tfar) const {
        const float denom = glm::dot(d, n);
        if (!(denom < 0.0f)) return std::nullopt;  // from behind or along it: it emits to the front only
        const float t = glm::dot(corner - o, n) / denom;
        if (!(t > tnear && t < tfar)) return std::nullopt;
        const Vec3 w = o + t * d - corner;
        const float a = glm::dot(glm::cross(w, v), cuv) * invCuv2;
        const float b = glm::dot(glm::cross(u, w), cuv) * invCuv2;
        if (a < 0.0f || a > 1.0f || b < 0.0f || b > 1.0f) return std::nullopt;
        return t;
    }
};

struct Counters {
    std::uint64_t camera = 0, bounce = 0, shadow = 0;
    char pad[64 - 3 * sizeof(std::uint64_t)];  // one cache line per worker
};

// One path of a batch, between its rays: where its next ray goes, what it carries, its random
// numbers, and which vertex the ray will find (1: the camera ray's).
struct PathState {
    Vec3 o{0.0f}, d{0.0f};
    float tnear = 0.0f, tfar = 0.0f;
    Rgb beta{1.0f};
    float prevPdf = 0.0f;  // the BRDF sample's density that chose d (0 for the camera ray)
    Rng rng;
    int depth = 1;
};

// A path's surface point in the round that found it: where, its normals (the interpolated N
// and the geometric Ng, both on the side the path came from), the direction back along the
// path, its BSDF, and the object and face its shadow rays start from.
struct Vertex {
    Vec3 P{0.0f}, N{0.0f}, Ng{0.0f}, wo{0.0f};
    const Bsdf* bsdf = nullptr;
    std::uint32_t path = 0, object = 0, face = 0;
};

// A batch of paths traced together, a ray of each at a time: all their camera rays, then the
// second rays of those still going, and so on, each round's rays traced 16 to a packet. Each
// path's terms are kept in the order its estimator adds them — certain ones (what a surface or a
// light seen emits, the background) and a light's share at a vertex, which counts where its
// shadow ray is clear — and the batch's shadow rays are asked all at once (16 to a packet) when
// its paths are done. Summed term by term in that order, a path's estimate is the one a tracer
// following one path and one ray at a time would sum, bit for bit.
struct alignas(128) Batch {  // one per worker, on lines of its own (its vectors grow by the term)
    struct Term {
        Rgb value;
        std::int32_t query;   // −1: certain
        std::uint32_t path;
    };
    std::vector<PathState> paths;
    std::vector<Term> terms;
    std::vector<ShadowQuery> queries;      // round by round: alike rays together
    std::vector<std::uint32_t> active;     // the paths still going
    std::vector<std::uint32_t> octant, sortedActive;
    std::vector<OcclusionScene::Ray> rays;
    std::vector<RayHit> hits;
    Bsdf textured;                         // the vertex in hand's BSDF, where a texture makes it
    std::vector<Rgb> estimate;             // each path's, once the shadow rays are answered
    std::unique_ptr<bool[]> blocked, found;
    std::size_t capacity = 0;

    void clear() {
        paths.clear();
        terms.clear();
        queries.clear();
    }
    std::size_t size() const { return paths.size(); }
    void add(std::uint32_t path, Rgb value) { addTerm(path, value, -1); }
    void addTerm(std::uint32_t path, Rgb value, std::int32_t query) {
        Term& t = terms.emplace_back();
        t.value = value;
        t.query = query;
        t.path = path;
    }
    // (The query written field by field where it is kept: a whole one built first and copied
    // made the copy wait on a store still in flight.)
    void addIfClear(std::uint32_t path, Rgb value, Vec3 from, Vec3 light, std::uint32_t object, std::uint32_t face,
                    bool directional) {
        addTerm(path, value, static_cast<std::int32_t>(queries.size()));
        ShadowQuery& q = queries.emplace_back();
        q.from = from;
        q.light = light;
        q.object = object;
        q.face = face;
        q.directional = directional;
    }

    // Answers the queries, in the order they were asked: the first vertices' rays of all paths,
    // then the second's… (neighbouring pixels' rays from their first hits are alike: a packet's
    // lanes), or one at a time without packets.
    void answer(const OcclusionScene& occ, bool packets) {
        const std::size_t n = queries.size();
        if (n > capacity) {
            capacity = std::max(n, 2 * capacity);
            blocked = std::make_unique<bool[]>(capacity);
        }
        if (packets) {
            occ.occludedEach(queries.data(), n, blocked.get());
            return;
        }
        for (std::size_t i = 0; i < n; ++i) {
            const ShadowQuery& q = queries[i];
            blocked[i] = q.directional ? occ.occludedTowardsFrom(q.object, q.face, q.from, q.light)
                                       : occ.occludedFrom(q.object, q.face, q.from, q.light);
        }
    }
    // Every path's estimate, its terms summed in order (those of blocked rays left out).
    const std::vector<Rgb>& estimates() {
        estimate.assign(paths.size(), Rgb(0.0f));
        for (const Term& t : terms)
            if (t.query < 0 || !blocked[static_cast<std::size_t>(t.query)]) estimate[t.path] += t.value;
        return estimate;
    }
};

class Tracer {
public:
    Tracer(const Scene& scene, const PathTraceSettings& s) : scene_(scene), settings_(s), occlusion_(scene) {
        for (const Object& obj : scene.objects) {
            Surface sf;
            Mesh storage;
            const Mesh& m = withVertexNormals(obj.mesh, scene.render.normalWeighting, storage);
            const Mat4 M = modelMatrix(obj.transform);
            const Mat3 NM = glm::inverseTranspose(Mat3(M));
            sf.P.reserve(m.positions.size());
            sf.N.reserve(m.positions.size());
            for (std::size_t k = 0; k < m.positions.size(); ++k) {
                sf.P.push_back(Vec3(M * Vec4(m.positions[k], 1.0f)));
                const Vec3 n = NM * m.normals[k];
                const float len = glm::length(n);
                sf.N.push_back(len > 0.0f ? n / len : Vec3(0.0f));
            }
            for (std::size_t f = 0; f < m.faceCount(); ++f) {
                const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
                for (std::uint32_t c = b + 1; c + 1 < e; ++c) {
                    sf.tri.push_back(m.corners[b]);
                    sf.tri.push_back(m.corners[c]);
                    sf.tri.push_back(m.corners[c + 1]);
                }
            }
            sf.outward = mirrors(M) ? -1.0f : 1.0f;
            sf.Ng.reserve(sf.tri.size() / 3);
            for (std::size_t t = 0; t < sf.tri.size(); t += 3) {
                const Vec3 p0 = sf.P[sf.tri[t]], p1 = sf.P[sf.tri[t + 1]], p2 = sf.P[sf.tri[t + 2]];
                const Vec3 n = sf.outward * glm::cross(p1 - p0, p2 - p0);
                const float len = glm::length(n);
                sf.Ng.push_back(len > 0.0f ? n / len : Vec3(0.0f));
                const Vec3 n0 = sf.N[sf.tri[t]];
                sf.uniform.push_back(n0 == sf.N[sf.tri[t + 1]] && n0 == sf.N[sf.tri[t + 2]] && n0 != Vec3(0.0f));
            }
            sf.smooth = obj.shading.value_or(scene.render.shading) != ShadingMode::Flat;
            sf.bsdf = Bsdf(obj.material, Reflection(obj.reflection.value_or(scene.render.reflection),
                                                   obj.microfacet.value_or(scene.render.microfacet)));
            sf.ke = obj.material.ke;
            sf.emits = sf.ke.r != 0.0f || sf.ke.g != 0.0f || sf.ke.b != 0.0f;
            if (obj.texture && !obj.texture->levels.empty() && obj.mesh.uvs.size() == m.positions.size()) {
                sf.texture = obj.texture.get();
                sf.uv = obj.mesh.uvs;
                sf.material = obj.material;
                sf.reflection = Reflection(obj.reflection.value_or(scene.render.reflection),
                                           obj.microfacet.value_or(scene.render.microfacet));
            }
            surfaces_.push_back(std::move(sf));
        }
        for (const Light& l : scene.lights) {
            if (const auto* a = std::get_if<AreaLight>(&l)) {
                Emitter e;
                e.u = a->edgeU;
                e.v = a->edgeV;
                e.corner = a->position - 0.5f * a->edgeU - 0.5f * a->edgeV;
                e.cuv = glm::cross(e.u, e.v);
                e.area = glm::length(e.cuv);
                if (!(e.area > 0.0f)) continue;
                e.n = e.cuv / e.area;
                e.invCuv2 = 1.0f / (e.area * e.area);
                e.Le = areaLightRadiance(*a);
                e.visible = a->visible;
                emitters_.push_back(e);
            }
        }
        for (const PunctualLight& p : expandLights(scene.lights))
            if (p.sample < 0) deltas_.push_back(p);  // area lights are the emitters above
        bias_ = occlusion_.bias();
    }

    // The batch's paths, ray by ray: the radiance each gathers, as its terms (Batch::estimates
    // sums them once the shadow rays are answered). Each round traces the rays of the paths still
    // going, 16 to a packet, then takes each path's vertex — the surface met, the lights sampled
    // from it, the next direction — as one path alone would. (Three loops over all the round's
    // vertices, one per step, were 3 % slower: docs/pathtrace.md.)
    void trace(Batch& batch, Counters& c) const {
        const std::size_t n = batch.size();
        batch.active.resize(n);
        for (std::size_t i = 0; i < n; ++i) batch.active[i] = static_cast<std::uint32_t>(i);
        if (n > batch.rays.size()) {
            batch.rays.resize(n);
            batch.hits.resize(n);
            batch.found = std::make_unique<bool[]>(n);
        }
        for (bool first = true; !batch.active.empty(); first = false) {
            const std::size_t m = batch.active.size();
            if (!first) {  // bounce rays grouped by the octant of their direction: a packet's lanes take alike paths through the BVH
                std::uint32_t count[9] = {};
                batch.octant.resize(m);
                for (std::size_t j = 0; j < m; ++j) {
                    const Vec3 d = batch.paths[batch.active[j]].d;
                    const std::uint32_t o = (d.x < 0.0f) | (d.y < 0.0f) << 1 | (d.z < 0.0f) << 2;
                    batch.octant[j] = o;
                    ++count[o + 1];
                }
                for (int o = 1; o < 9; ++o) count[o] += count[o - 1];
                batch.sortedActive.resize(m);
                for (std::size_t j = 0; j < m; ++j) batch.sortedActive[count[batch.octant[j]]++] = batch.active[j];
                batch.active.swap(batch.sortedActive);
            }
            for (std::size_t j = 0; j < m; ++j) {
                const PathState& st = batch.paths[batch.active[j]];
                OcclusionScene::Ray& r = batch.rays[j];
                r.origin = st.o;
                r.direction = st.d;
                r.tnear = st.tnear;
                r.tfar = st.tfar;
            }
            occlusion_.intersectEach(batch.rays.data(), m, batch.hits.data(), batch.found.get(), settings_.packets);
            if (first) c.camera += m;
            else c.bounce += m;
            std::size_t kept = 0;
            for (std::size_t j = 0; j < m; ++j) {
                Vertex v;
                v.path = batch.active[j];
                PathState& st = batch.paths[v.path];
                if (!surface(st, batch.found[j] ? &batch.hits[j] : nullptr, v, batch)) continue;
                sampleLights(v, st, c, batch);
                if (scatter(v, st)) batch.active[kept++] = v.path;
            }
            batch.active.resize(kept);
        }
    }

    // What the path's ray met (`hit`, or nothing): what it sees emitting, and the surface point as
    // `v` (its BSDF in batch.textured where a texture makes one); false where the path ends there.
    bool surface(PathState& st, const RayHit* hit, Vertex& v, Batch& batch) const {
        const std::uint32_t path = v.path;
        const bool camera = st.depth == 1;
        const Vec3 o = st.o, d = st.d;
        float tHit = hit ? hit->t : st.tfar;
        const Emitter* lightHit = nullptr;
        for (const Emitter& e : emitters_) {
            if (camera && !e.visible) continue;
            if (const auto t = e.intersect(o, d, st.tnear, tHit)) {
                tHit = *t;
                lightHit = &e;
            }
        }
        if (lightHit) {
            if (camera) {
                batch.add(path, st.beta * lightHit->Le);
            } else {  // weighted against sampling the light at the previous vertex
                const float cosL = -glm::dot(d, lightHit->n);
                const float lightPdf = tHit * tHit / (lightHit->area * cosL);
                batch.add(path, st.beta * lightHit->Le * powerHeuristic(st.prevPdf, lightPdf));
            }
            return false;
        }
        if (!hit) {
            if (camera) batch.add(path, scene_.image.background);
            return false;
        }

        const Surface& s = surfaces_[hit->object];
        const std::uint32_t* t3 = &s.tri[3 * static_cast<std::size_t>(hit->triangle)];
        const float w0 = 1.0f - hit->u - hit->v;
        v.P = w0 * s.P[t3[0]] + hit->u * s.P[t3[1]] + hit->v * s.P[t3[2]];
        Vec3 Ng = s.Ng[hit->triangle];
        if (Ng == Vec3(0.0f)) return false;  // degenerate
        Vec3 N = Ng;
        if (s.smooth && s.uniform[hit->triangle]) {
            N = s.N[t3[0]];  // a flat part of the mesh (a box's side): the normal every corner has
        } else if (s.smooth) {
            const Vec3 n = w0 * s.N[t3[0]] + hit->u * s.N[t3[1]] + hit->v * s.N[t3[2]];
            const float len = glm::length(n);
            if (len > 0.0f) N = n * (1.0f / len);
        }
        v.wo = -d;
        if (glm::dot(Ng, v.wo) < 0.0f) {  // both sides reflect: the normals on the viewer's side
            Ng = -Ng;
            N = -N;
        }
        if (glm::dot(N, v.wo) <= 0.0f) N = Ng;  // an interpolated normal facing away at a silhouette
        v.N = N;
        v.Ng = Ng;
        v.bsdf = &s.bsdf;
        if (s.texture) {
            const Vec2 uv = w0 * s.uv[t3[0]] + hit->u * s.uv[t3[1]] + hit->v * s.uv[t3[2]];
            Material m = s.material;
            m.kd = m.kd * sampleTexture(*s.texture, uv.x, uv.y, 0.0f);
            batch.textured = Bsdf(m, s.reflection);
            v.bsdf = &batch.textured;
        }
        if (s.emits) batch.add(path, st.beta * s.ke);
        if (st.depth > settings_.maxDepth) return false;
        v.object = hit->object;
        // Shadow rays ask as the local model's do, from the face the point lies on.
        v.face = occlusion_.faceOfTriangle(hit->object, hit->triangle);
        return true;
    }

    // Next-event estimation at the vertex: every delta light, then a point on every area light.
    void sampleLights(const Vertex& v, PathState& st, Counters& c, Batch& batch) const {
        const Vec3 P = v.P, N = v.N, Ng = v.Ng, wo = v.wo;
        const Bsdf& bsdf = *v.bsdf;
        const Rgb beta = st.beta;
        for (const PunctualLight& light : deltas_) {
            const Incidence inc = incidence(light, P);
            const float NoL = glm::dot(N, inc.L);
            const float k = inc.fAtt * inc.fSpot;
            // As the local model asks (N·L > 0, then the shadow ray): where the face itself turns
            // away from the light, the ray finds the object in the way.
            if (NoL <= 0.0f || !(k > 0.0f)) continue;
            const Rgb f = bsdf.eval(N, wo, inc.L);
            if (maxComponent(f) <= 0.0f) continue;
            ++c.shadow;
            const bool directional = light.type == PunctualLight::Type::Directional;
            batch.addIfClear(v.path, beta * f * light.color.id * (kPi * k * NoL),
                             P, directional ? inc.L : light.position, v.object, v.face, directional);
        }
        for (const Emitter& e : emitters_) {
            const Vec3 y = e.corner + st.rng.uniform() * e.u + st.rng.uniform() * e.v;
            const Vec3 w = y - P;
            const float dist2 = glm::dot(w, w);
            if (!(dist2 > 0.0f)) continue;
            const Vec3 wi = w * (1.0f / std::sqrt(dist2));
            const float cosL = -glm::dot(wi, e.n), NoL = glm::dot(N, wi);
            if (cosL <= 0.0f || NoL <= 0.0f || glm::dot(Ng, wi) <= 0.0f) continue;
            const Rgb f = bsdf.eval(N, wo, wi);
            if (maxComponent(f) <= 0.0f) continue;
            ++c.shadow;
            batch.addIfClear(v.path, beta * f * e.Le * (NoL * weightOverPdf(dist2, e.area * cosL, bsdf.pdf(N, wo, wi))),
                             P, y, v.object, v.face, false);
        }
    }

    // The next direction from the vertex, by the BSDF, and Russian roulette; false where the path
    // ends.
    bool scatter(const Vertex& v, PathState& st) const {
        const Vec3 N = v.N;
        const float u1 = st.rng.uniform(), u2 = st.rng.uniform(), uLobe = st.rng.uniform();
        const std::optional<BsdfSample> bs = v.bsdf->sample(N, v.wo, u1, u2, uLobe);
        if (!bs || glm::dot(v.Ng, bs->wi) <= 0.0f) return false;
        Rgb& beta = st.beta;
        beta *= bs->weight;
        st.prevPdf = bs->pdf;
        if (st.depth >= settings_.rouletteDepth) {
            const float q = maxComponent(beta);
            if (q < 1.0f) {
                const float survive = std::max(q, 0.05f);
                if (st.rng.uniform() >= survive) return false;
                beta *= 1.0f / survive;
            }
        }
        if (!(maxComponent(beta) > 0.0f)) return false;
        st.o = v.P;
        st.d = bs->wi;
        st.tnear = bias_;
        st.tfar = kInf;
        ++st.depth;
        return true;
    }

    const OcclusionScene& occlusion() const { return occlusion_; }

private:
    const Scene& scene_;
    PathTraceSettings settings_;
    OcclusionScene occlusion_;
    std::vector<Surface> surfaces_;
    std::vector<Emitter> emitters_;
    std::vector<PunctualLight> deltas_;
    float bias_ = 0.0f;
};

}  // namespace

Rgb areaLightRadiance(const AreaLight& light) {
    const float area = glm::length(glm::cross(light.edgeU, light.edgeV));
    return area > 0.0f ? light.color.id * (kPi / area) : Rgb(0.0f);
}

Image encodeImage(const LinearImage& image, Encoding encoding) {
    Image out(image.width, image.height);
    const bool srgb = encoding == Encoding::Srgb;
    for (std::size_t i = 0; i < image.rgb.size(); ++i) out.rgb[i] = toByte(image.rgb[i], srgb);
    return out;
}

namespace {

void checkSettings(const PathTraceSettings& settings) {
    if (settings.samples < 1)
        throw InputError(fillFields(i18n::tr("--samples must be at least 1 (got {})"), {std::to_string(settings.samples)}));
    if (settings.maxDepth < 1)
        throw InputError(fillFields(i18n::tr("--max-depth must be at least 1 (got {})"), {std::to_string(settings.maxDepth)}));
}

}  // namespace

struct PathTracer::Impl {
    using Clock = std::chrono::steady_clock;
    Scene scene;  // its own copy: the tracer may run on another thread than the one that edits
    PathTraceSettings settings;
    Clock::time_point start = Clock::now();
    std::optional<Tracer> tracer;
    double buildMs = 0.0, traceMs = 0.0;
    int k = 1, W = 0, H = 0, SW = 0, SH = 0;
    Vec3 forward{0.0f}, right{0.0f}, up{0.0f};
    float tanHalf = 0.0f, aspect = 1.0f;
    static constexpr int kTile = 16;
    int tilesX = 0, tilesY = 0;
    detail::WorkerPool pool;
    std::vector<Counters> counters;
    static constexpr std::size_t kBatch = 256;  // paths traced together (their shadow rays asked at the end)
    std::vector<Batch> batches;                 // one per worker
    std::vector<double*> pixelOf;               // each worker's batch: the pixel sum each path adds to
    std::vector<double> sum;
    int done = 0;
    std::size_t nextTile = 0;  // advance(): the tiles of sample `done` traced so far

    Impl(Scene s, const PathTraceSettings& st) : scene(std::move(s)), settings(st), pool(resolveThreads(st.threads)) {
        checkSettings(settings);
        tracer.emplace(scene, settings);
        buildMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        // render.supersample k: each pixel k × k sub-pixels, as a k·W × k·H image's pixels would
        // be traced (their random numbers drawn for that image's pixel indices).
        checkSupersample(scene);
        k = scene.render.supersample;
        W = scene.image.width;
        H = scene.image.height;
        SW = W * k;
        SH = H * k;
        const Camera& cam = scene.camera;
        forward = glm::normalize(cam.target - cam.eye);
        right = glm::normalize(glm::cross(forward, cam.up));
        up = glm::cross(right, forward);
        tanHalf = std::tan(glm::radians(cam.fovY) * 0.5f);
        aspect = static_cast<float>(W) / static_cast<float>(H);
        tilesX = (W + kTile - 1) / kTile;
        tilesY = (H + kTile - 1) / kTile;
        counters.resize(static_cast<std::size_t>(pool.threads()));
        batches.resize(static_cast<std::size_t>(pool.threads()));
        pixelOf.resize(static_cast<std::size_t>(pool.threads()) * kBatch);
        for (Batch& b : batches) {
            b.paths.reserve(kBatch);
            b.estimate.reserve(kBatch);
        }
        sum.assign(static_cast<std::size_t>(W) * H * 3, 0.0);
    }

    // Samples [s0, s1) of every pixel, each pixel's sum taken sample by sample and within a
    // sample sub-pixel by sub-pixel: the same order however the samples are split into passes.
    std::size_t tiles() const { return static_cast<std::size_t>(tilesX) * tilesY; }

    // Tiles [from, to) of samples [s0, s1) (the whole image by default).
    bool pass(int s0, int s1, const std::atomic<bool>* cancel, std::size_t from = 0, std::size_t to = SIZE_MAX) {
        const auto t0 = Clock::now();
        const Camera& cam = scene.camera;
        std::atomic<bool> stopped{false};
        to = std::min(to, tiles());
        if (from >= to) return true;
        pool.forEach(to - from, [&](std::size_t index, int slot) {
            const std::size_t tile = from + index;
            if (cancel && cancel->load(std::memory_order_relaxed)) {
                stopped.store(true, std::memory_order_relaxed);
                return;
            }
            Counters& c = counters[static_cast<std::size_t>(slot)];
            Batch& batch = batches[static_cast<std::size_t>(slot)];
            const int tx = static_cast<int>(tile % static_cast<std::size_t>(tilesX)) * kTile;
            const int ty = static_cast<int>(tile / static_cast<std::size_t>(tilesX)) * kTile;
            // The tile's paths in batches, each pixel's in sample order; a batch's estimates are
            // added once its shadow rays are answered, in the order its paths were started.
            double** acc = &pixelOf[static_cast<std::size_t>(slot) * kBatch];
            const auto finish = [&] {
                tracer->trace(batch, c);
                batch.answer(tracer->occlusion(), settings.packets);
                const std::vector<Rgb>& L = batch.estimates();
                for (std::size_t p = 0; p < batch.size(); ++p) {
                    acc[p][0] += L[p].r;
                    acc[p][1] += L[p].g;
                    acc[p][2] += L[p].b;
                }
                batch.clear();
            };
            batch.clear();
            for (int y = ty; y < std::min(H, ty + kTile); ++y)
                for (int x = tx; x < std::min(W, tx + kTile); ++x) {
                    double* pixelSum = &sum[(static_cast<std::size_t>(y) * W + x) * 3];
                    for (int s = s0; s < s1; ++s)
                        for (int j = 0; j < k; ++j)
                            for (int i = 0; i < k; ++i) {
                                const int px = k * x + i, py = k * y + j;
                                const std::size_t pixel = static_cast<std::size_t>(py) * SW + px;
                                PathState& st = batch.paths.emplace_back();
                                st.rng = Rng(settings.seed, pixel, static_cast<std::uint64_t>(s));
                                const float jx = settings.jitter ? st.rng.uniform() : 0.5f;
                                const float jy = settings.jitter ? st.rng.uniform() : 0.5f;
                                const float sx = (2.0f * (static_cast<float>(px) + jx) / static_cast<float>(SW) - 1.0f) * tanHalf * aspect;
                                const float sy = (1.0f - 2.0f * (static_cast<float>(py) + jy) / static_cast<float>(SH)) * tanHalf;
                                const Vec3 d = glm::normalize(forward + sx * right + sy * up);
                                const float cosF = glm::dot(d, forward);  // the near and far planes, as the rasterizer clips
                                st.o = cam.eye;
                                st.d = d;
                                const float invCos = 1.0f / cosF;
                                st.tnear = cam.nearPlane * invCos;
                                st.tfar = cam.farPlane * invCos;
                                acc[batch.size() - 1] = pixelSum;
                                if (batch.size() == kBatch) finish();
                            }
                }
            if (batch.size() > 0) finish();
        });
        traceMs += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        return !stopped.load();
    }
};

PathTracer::PathTracer(Scene scene, const PathTraceSettings& settings) : impl_(std::make_unique<Impl>(std::move(scene), settings)) {}
PathTracer::~PathTracer() = default;

bool PathTracer::addSamples(int n, const std::atomic<bool>* cancel) {
    Impl& m = *impl_;
    if (m.done < 0 || n <= 0) return m.done >= 0;
    if (m.nextTile > 0) {  // a pass advance() began: its other tiles first
        if (!m.pass(m.done, m.done + 1, cancel, m.nextTile)) {
            m.done = -1;
            return false;
        }
        m.nextTile = 0;
        ++m.done;
        if (--n == 0) return true;
    }
    if (!m.pass(m.done, m.done + n, cancel)) {
        m.done = -1;  // a pass cut short: the sums are a mixture, the tracer is done with
        return false;
    }
    m.done += n;
    return true;
}

bool PathTracer::advance(double budgetMs) {
    Impl& m = *impl_;
    if (m.done < 0) return false;
    const auto t0 = Impl::Clock::now();
    const auto chunk = static_cast<std::size_t>(m.pool.threads());  // a tile a worker at a time
    while (m.nextTile < m.tiles()) {
        m.pass(m.done, m.done + 1, nullptr, m.nextTile, m.nextTile + chunk);
        m.nextTile += chunk;
        if (std::chrono::duration<double, std::milli>(Impl::Clock::now() - t0).count() >= budgetMs) break;
    }
    if (m.nextTile < m.tiles()) return false;
    m.nextTile = 0;
    ++m.done;
    return true;
}

int PathTracer::samples() const { return std::max(impl_->done, 0); }

const Scene& PathTracer::scene() const { return impl_->scene; }

LinearImage PathTracer::image() const {
    const Impl& m = *impl_;
    LinearImage img(m.W, m.H);
    if (m.done <= 0) return img;
    const double inv = 1.0 / (static_cast<double>(m.done) * m.k * m.k);
    for (std::size_t i = 0; i < m.sum.size(); ++i) img.rgb[i] = static_cast<float>(m.sum[i] * inv);
    return img;
}

Image PathTracer::encoded() const {
    Impl& m = *impl_;
    if (m.done <= 0) return encodeImage(LinearImage(m.W, m.H), m.scene.render.encoding);
    Image out(m.W, m.H);
    const double inv = 1.0 / (static_cast<double>(m.done) * m.k * m.k);
    const bool srgb = m.scene.render.encoding == Encoding::Srgb;
    const std::size_t row = static_cast<std::size_t>(m.W) * 3;
    // Each value as image() then encodeImage make it: the same bytes, rows on the pool.
    m.pool.forEach(static_cast<std::size_t>(m.H), [&](std::size_t y, int) {
        for (std::size_t i = y * row; i < (y + 1) * row; ++i) out.rgb[i] = toByte(static_cast<float>(m.sum[i] * inv), srgb);
    });
    return out;
}

PathTraceStats PathTracer::stats() const {
    const Impl& m = *impl_;
    PathTraceStats st;
    for (const Counters& c : m.counters) {
        st.cameraRays += c.camera;
        st.bounceRays += c.bounce;
        st.shadowRays += c.shadow;
    }
    st.buildMs = m.buildMs;
    st.traceMs = m.traceMs;
    return st;
}

LinearImage pathTrace(const Scene& scene, const PathTraceSettings& settings, PathTraceStats* stats) {
    checkSettings(settings);
    PathTracer t(scene, settings);
    // Passes of a few samples per pixel each, so that progress can be reported (the image does
    // not depend on them, or on the threads).
    const int perPass = std::max(1, settings.samples / 32);
    const auto t0 = std::chrono::steady_clock::now();
    for (int s0 = 0; s0 < settings.samples; s0 += perPass) {
        const int s1 = std::min(settings.samples, s0 + perPass);
        t.addSamples(s1 - s0);
        if (settings.progress)
            settings.progress(s1, settings.samples, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    if (stats) *stats = t.stats();
    return t.image();
}

}  // namespace shadelab
