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
    std::uint64_t state_, inc_;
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

float maxComponent(Rgb c) { return std::max(c.r, std::max(c.g, c.b)); }

struct Surface {
    std::vector<Vec3> P, N;            // world space
    std::vector<std::uint32_t> tri;    // 3 vertex indices per triangle, as OcclusionScene numbers them
    bool smooth = true;
    float outward = 1.0f;  // −1 when the model matrix mirrors: the corners' winding is turned round
    Bsdf bsdf;
    Rgb ke{0.0f};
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

// A batch of paths traced together: each path's terms in the order its estimator adds them —
// certain ones (what a surface or a light seen emits, the background) and a light's share at a
// vertex, which counts where its shadow ray is clear — and the batch's shadow rays, asked all at
// once (16 to a packet) when its paths are done. Summed term by term in that order, a path's
// estimate is the one a tracer asking each ray at once would sum, bit for bit.
struct Batch {
    struct Term {
        Rgb value;
        std::int32_t query;  // −1: certain
    };
    std::vector<Term> terms;
    std::vector<std::size_t> pathEnd;      // path p's terms: [pathEnd[p − 1], pathEnd[p])
    std::vector<ShadowQuery> queries;
    std::vector<std::uint16_t> depthOf;    // each query's path vertex, to put alike rays together
    std::vector<std::uint32_t> order, count;
    std::vector<ShadowQuery> sorted;
    std::unique_ptr<bool[]> blocked, blockedSorted;
    std::size_t capacity = 0;

    void clear() {
        terms.clear();
        pathEnd.clear();
        queries.clear();
        depthOf.clear();
    }
    void add(Rgb value) { terms.push_back({value, -1}); }
    void addIfClear(Rgb value, const ShadowQuery& q, int depth) {
        terms.push_back({value, static_cast<std::int32_t>(queries.size())});
        queries.push_back(q);
        depthOf.push_back(static_cast<std::uint16_t>(std::min(depth, 0xFFFF)));
    }
    void endPath() { pathEnd.push_back(terms.size()); }
    std::size_t paths() const { return pathEnd.size(); }

    // Answers the queries: the first vertices' rays of all paths first, then the second's…
    // (neighbouring pixels' rays from their first hits are alike: a packet's lanes), or one at a
    // time without packets.
    void answer(const OcclusionScene& occ, bool packets) {
        const std::size_t n = queries.size();
        if (n > capacity) {
            capacity = std::max(n, 2 * capacity);
            blocked = std::make_unique<bool[]>(capacity);
            blockedSorted = std::make_unique<bool[]>(capacity);
        }
        if (!packets) {
            for (std::size_t i = 0; i < n; ++i) {
                const ShadowQuery& q = queries[i];
                blocked[i] = q.directional ? occ.occludedTowardsFrom(q.object, q.face, q.from, q.light)
                                           : occ.occludedFrom(q.object, q.face, q.from, q.light);
            }
            return;
        }
        std::uint16_t deepest = 0;
        for (const std::uint16_t d : depthOf) deepest = std::max(deepest, d);
        count.assign(static_cast<std::size_t>(deepest) + 2, 0);
        for (const std::uint16_t d : depthOf) ++count[d + 1u];
        for (std::size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
        order.resize(n);
        sorted.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t at = count[depthOf[i]]++;
            order[at] = static_cast<std::uint32_t>(i);
            sorted[at] = queries[i];
        }
        occ.occludedEach(sorted.data(), n, blockedSorted.get());
        for (std::size_t k = 0; k < n; ++k) blocked[order[k]] = blockedSorted[k];
    }
    // Path p's estimate, its terms summed in order (those of blocked rays left out).
    Rgb estimate(std::size_t p) const {
        Rgb L(0.0f);
        for (std::size_t t = p == 0 ? 0 : pathEnd[p - 1]; t < pathEnd[p]; ++t)
            if (terms[t].query < 0 || !blocked[static_cast<std::size_t>(terms[t].query)]) L += terms[t].value;
        return L;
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
            sf.smooth = obj.shading.value_or(scene.render.shading) != ShadingMode::Flat;
            sf.bsdf = Bsdf(obj.material, Reflection(obj.reflection.value_or(scene.render.reflection),
                                                   obj.microfacet.value_or(scene.render.microfacet)));
            sf.ke = obj.material.ke;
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

    // The radiance arriving at the camera along the ray (o, d) within (tnear, tfar): the terms
    // of its estimate, as one path of the batch (Batch::estimate sums them once its shadow rays
    // are answered).
    void radiance(Vec3 o, Vec3 d, float tnear, float tfar, Rng& rng, Counters& c, Batch& batch) const {
        Rgb beta(1.0f);
        float prevPdf = 0.0f;  // the BRDF sample's density that chose d (0 for the camera ray)
        for (int depth = 1;; ++depth) {
            const bool camera = depth == 1;
            const std::optional<RayHit> hit = occlusion_.intersect(o, d, tnear, tfar);
            if (camera) ++c.camera;
            else ++c.bounce;
            float tHit = hit ? hit->t : tfar;
            const Emitter* lightHit = nullptr;
            for (const Emitter& e : emitters_) {
                if (camera && !e.visible) continue;
                if (const auto t = e.intersect(o, d, tnear, tHit)) {
                    tHit = *t;
                    lightHit = &e;
                }
            }
            if (lightHit) {
                if (camera) {
                    batch.add(beta * lightHit->Le);
                } else {  // weighted against sampling the light at the previous vertex
                    const float cosL = -glm::dot(d, lightHit->n);
                    const float lightPdf = tHit * tHit / (lightHit->area * cosL);
                    batch.add(beta * lightHit->Le * powerHeuristic(prevPdf, lightPdf));
                }
                break;
            }
            if (!hit) {
                if (camera) batch.add(scene_.image.background);
                break;
            }

            const Surface& s = surfaces_[hit->object];
            const std::uint32_t* t3 = &s.tri[3 * static_cast<std::size_t>(hit->triangle)];
            const float w0 = 1.0f - hit->u - hit->v;
            const Vec3 P = w0 * s.P[t3[0]] + hit->u * s.P[t3[1]] + hit->v * s.P[t3[2]];
            Vec3 Ng = s.outward * glm::cross(s.P[t3[1]] - s.P[t3[0]], s.P[t3[2]] - s.P[t3[0]]);
            const float ngLen = glm::length(Ng);
            if (!(ngLen > 0.0f)) break;
            Ng /= ngLen;
            Vec3 N = Ng;
            if (s.smooth) {
                const Vec3 n = w0 * s.N[t3[0]] + hit->u * s.N[t3[1]] + hit->v * s.N[t3[2]];
                const float len = glm::length(n);
                if (len > 0.0f) N = n / len;
            }
            const Vec3 wo = -d;
            if (glm::dot(Ng, wo) < 0.0f) {  // both sides reflect: the normals on the viewer's side
                Ng = -Ng;
                N = -N;
            }
            if (glm::dot(N, wo) <= 0.0f) N = Ng;  // an interpolated normal facing away at a silhouette
            std::optional<Bsdf> textured;
            if (s.texture) {
                const Vec2 st = w0 * s.uv[t3[0]] + hit->u * s.uv[t3[1]] + hit->v * s.uv[t3[2]];
                Material m = s.material;
                m.kd = m.kd * sampleTexture(*s.texture, st.x, st.y, 0.0f);
                textured.emplace(m, s.reflection);
            }
            const Bsdf& bsdf = textured ? *textured : s.bsdf;
            batch.add(beta * s.ke);
            if (depth > settings_.maxDepth) break;
            // Shadow rays ask as the local model's do, from the face the point lies on.
            const std::uint32_t face = occlusion_.faceOfTriangle(hit->object, hit->triangle);

            // Next-event estimation: every delta light, then a point on every area light.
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
                batch.addIfClear(beta * f * light.color.id * (kPi * k * NoL),
                                 ShadowQuery{P, directional ? inc.L : light.position, hit->object, face, directional}, depth);
            }
            for (const Emitter& e : emitters_) {
                const Vec3 y = e.corner + rng.uniform() * e.u + rng.uniform() * e.v;
                const Vec3 w = y - P;
                const float dist2 = glm::dot(w, w);
                if (!(dist2 > 0.0f)) continue;
                const Vec3 wi = w / std::sqrt(dist2);
                const float cosL = -glm::dot(wi, e.n), NoL = glm::dot(N, wi);
                if (cosL <= 0.0f || NoL <= 0.0f || glm::dot(Ng, wi) <= 0.0f) continue;
                const Rgb f = bsdf.eval(N, wo, wi);
                if (maxComponent(f) <= 0.0f) continue;
                const float lightPdf = dist2 / (e.area * cosL);
                ++c.shadow;
                batch.addIfClear(beta * f * e.Le * (NoL * powerHeuristic(lightPdf, bsdf.pdf(N, wo, wi)) / lightPdf),
                                 ShadowQuery{P, y, hit->object, face, false}, depth);
            }

            // The next direction, by the BRDF.
            const float u1 = rng.uniform(), u2 = rng.uniform(), uLobe = rng.uniform();
            const std::optional<BsdfSample> bs = bsdf.sample(N, wo, u1, u2, uLobe);
            if (!bs || glm::dot(Ng, bs->wi) <= 0.0f) break;
            beta *= bs->f * (glm::dot(N, bs->wi) / bs->pdf);
            prevPdf = bs->pdf;
            if (depth >= settings_.rouletteDepth) {
                const float q = maxComponent(beta);
                if (q < 1.0f) {
                    const float survive = std::max(q, 0.05f);
                    if (rng.uniform() >= survive) break;
                    beta /= survive;
                }
            }
            if (!(maxComponent(beta) > 0.0f)) break;
            o = P;
            d = bs->wi;
            tnear = bias_;
            tfar = kInf;
        }
        batch.endPath();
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
    static constexpr std::size_t kBatch = 64;  // paths traced before their shadow rays are asked
    std::vector<Batch> batches;                // one per worker
    std::vector<double*> pixelOf;              // each worker's batch: the pixel sum each path adds to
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
            // added once its shadow rays are answered, in the order its paths were traced.
            double** acc = &pixelOf[static_cast<std::size_t>(slot) * kBatch];
            const auto finish = [&] {
                batch.answer(tracer->occlusion(), settings.packets);
                for (std::size_t p = 0; p < batch.paths(); ++p) {
                    const Rgb L = batch.estimate(p);
                    acc[p][0] += L.r;
                    acc[p][1] += L.g;
                    acc[p][2] += L.b;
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
                                Rng rng(settings.seed, pixel, static_cast<std::uint64_t>(s));
                                const float jx = settings.jitter ? rng.uniform() : 0.5f;
                                const float jy = settings.jitter ? rng.uniform() : 0.5f;
                                const float sx = (2.0f * (static_cast<float>(px) + jx) / static_cast<float>(SW) - 1.0f) * tanHalf * aspect;
                                const float sy = (1.0f - 2.0f * (static_cast<float>(py) + jy) / static_cast<float>(SH)) * tanHalf;
                                const Vec3 d = glm::normalize(forward + sx * right + sy * up);
                                const float cosF = glm::dot(d, forward);  // the near and far planes, as the rasterizer clips
                                acc[batch.paths()] = pixelSum;
                                tracer->radiance(cam.eye, d, cam.nearPlane / cosF, cam.farPlane / cosF, rng, c, batch);
                                if (batch.paths() == kBatch) finish();
                            }
                }
            if (batch.paths() > 0) finish();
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
