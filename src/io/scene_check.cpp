// Warnings for plausible mistakes (shadelab/scene_check.h, in shadelab::io; docs/warnings.md
// says what each tests). The scene is sampled where it is lit: every vertex of every object, with its vertex
// normal, and every face's centroid, with the face normal, in world space. A light "reaches" a
// point when the point is inside its cone, faces it, and receives a diffuse or peak specular
// term of at least 1/255 (one step of an 8-bit image).
#include <shadelab/scene_check.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <span>

#include <fmt/format.h>
#include <glm/gtc/matrix_inverse.hpp>

#include <shadelab/names.h>
#include <shadelab/shade.h>
#include <shadelab/shapes.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

constexpr float kStep = 1.0f / 255.0f;           // the smallest change an 8-bit image shows
constexpr float kNarrowCutoffDegrees = 2.0f;     // below this a cutoff was most likely meant in radians
constexpr std::size_t kMaxSamples = 1u << 16;    // per object (more: every k-th vertex and face)
constexpr std::size_t kSaturationSamples = 4096; // per object, for the shaded sum
constexpr double kSaturatedShare = 0.5;          // "most of the object"
// A triangle whose corners reach past this many times the depth of its nearest point in view
// (the near distance where it crosses the near plane): float's 24 bits misplace where GL clips
// it (in float) and the positions interpolated across it (docs/warnings.md, the measurements).
constexpr double kFloatReach = 1e6;

float maxChannel(Rgb c) { return std::max({c.r, c.g, c.b}); }

// x to two figures as a reader writes it: 0.25, 710, and past 10⁴ or below 10⁻³ m·10ⁿ ("7.1·10⁷").
std::string figure(double x) {
    if (x == 0.0 || (std::abs(x) >= 1e-3 && std::abs(x) < 99.5)) return fmt::format("{:.2g}", x);
    int e = static_cast<int>(std::floor(std::log10(std::abs(x))));
    double m = x / std::pow(10.0, e);
    if (std::round(std::abs(m) * 10.0) >= 100.0) m /= 10.0, ++e;  // 9.96 rounds to 10
    if (e >= 2 && e < 4) return fmt::format("{:.0f}", std::round(m * 10.0) * std::pow(10.0, e - 1));  // 709 → "710"
    static constexpr const char* kSuperscript[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    std::string power = e < 0 ? "⁻" : "";
    for (const char c : std::to_string(std::abs(e))) power += kSuperscript[c - '0'];
    return fmt::format("{:.1f}·10{}", m, power);
}

std::string vec(Vec3 v) { return fmt::format("({:.3g}, {:.3g}, {:.3g})", v.x, v.y, v.z); }

struct Sample {
    Vec3 P, N;
    bool vertex;  ///< a vertex (else a face centroid)
};

// An object in world space: its mesh with vertex normals (eq. 10.9 where it had none) and the
// matrices that place it. Not copied or moved: `mesh` may point into `storage`.
struct Placed {
    Mesh storage;
    const Mesh* mesh;
    Mat4 M;
    Mat3 NM;  ///< normals transform by M^-T
    Placed(const Object& o, NormalWeighting w)
        : mesh(&withVertexNormals(o.mesh, w, storage)), M(modelMatrix(o.transform)), NM(glm::inverseTranspose(Mat3(M))) {}
    Placed(const Placed&) = delete;
    Placed& operator=(const Placed&) = delete;
};

// The object's sample points in world space.
std::vector<Sample> samplesOf(const Placed& pl) {
    const Mesh& m = *pl.mesh;
    const std::size_t nv = m.positions.size(), nf = m.faceCount();
    const std::size_t stride = std::max<std::size_t>(1, (nv + nf) / kMaxSamples);
    std::vector<Sample> out;
    out.reserve((nv + nf) / stride + 2);
    auto normal = [&](Vec3 n) {
        const Vec3 t = pl.NM * n;
        const float len = glm::length(t);
        return len > 0.0f ? t / len : Vec3(0.0f);
    };
    for (std::size_t i = 0; i < nv; i += stride)
        out.push_back({Vec3(pl.M * Vec4(m.positions[i], 1.0f)), i < m.normals.size() ? normal(m.normals[i]) : Vec3(0.0f), true});
    for (std::size_t f = 0; f < nf; f += stride)
        out.push_back({Vec3(pl.M * Vec4(faceCentroid(m, f), 1.0f)), normal(newellNormal(m, f)), false});
    return out;
}

// How much of an object's visible surface saturates: points of each face (its centre and
// halfway to each corner, each with its share of the face's area), weighted by area × N·V, the
// area the camera sees.
struct Saturation {
    double visible = 0.0, saturated = 0.0;  ///< weights
    Rgb peak{0.0f};                          ///< the brightest saturated sum
};

Saturation saturationOf(const Object& o, const Placed& pl, const Scene& scene, std::span<const PunctualLight> lights,
                        ShadingMode shading, const Reflection& reflection) {
    Saturation out;
    const Mesh& m = *pl.mesh;
    const std::size_t nf = m.faceCount(), stride = std::max<std::size_t>(1, nf / kSaturationSamples);
    auto sample = [&](Vec3 p, Vec3 n, Vec3 faceN, float weight) {
        if (shading == ShadingMode::Flat || !(glm::length(n) > 0.0f)) n = faceN;
        n = glm::normalize(n);
        const Vec3 V = scene.render.viewer == Viewer::Infinite ? backwardAxis(scene.camera) : glm::normalize(scene.camera.eye - p);
        float seen = glm::dot(faceN, V);
        if (seen <= 0.0f) {
            if (!scene.render.twoSided) return;
            n = -n;
            seen = -seen;
        }
        const double w = static_cast<double>(weight) * seen;
        out.visible += w;
        const Rgb I = shadePoint(SurfacePoint{p, n, V}, o.material, reflection, lights, scene.ambient);
        if (maxChannel(I) > 1.0f + kStep) {
            out.saturated += w;
            out.peak = glm::max(out.peak, I);
        }
    };
    std::vector<Vec3> P, N;
    for (std::size_t f = 0; f < nf; f += stride) {
        P.clear();
        N.clear();
        for (std::uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) {
            P.push_back(Vec3(pl.M * Vec4(m.positions[m.corners[c]], 1.0f)));
            N.push_back(glm::normalize(pl.NM * m.normals[m.corners[c]]));
        }
        Vec3 area(0.0f), centre(0.0f), normal(0.0f);  // Newell's area vector, in world space
        for (std::size_t k = 0; k < P.size(); ++k) {
            area += glm::cross(P[k], P[(k + 1) % P.size()]);
            centre += P[k];
            normal += N[k];
        }
        centre /= static_cast<float>(P.size());
        const float faceArea = 0.5f * glm::length(area);
        if (!(faceArea > 0.0f)) continue;
        // Outward: a mirroring matrix turns the world-space winding round (as the renderer's setup).
        const Vec3 faceN = area / (2.0f * faceArea) * (mirrors(pl.M) ? -1.0f : 1.0f);
        const float share = faceArea / static_cast<float>(P.size() + 1);
        sample(centre, normal, faceN, share);
        for (std::size_t k = 0; k < P.size(); ++k)
            sample(0.5f * (centre + P[k]), 0.5f * (normal / static_cast<float>(P.size())) + 0.5f * N[k], faceN, share);
    }
    return out;
}

// Whether the ray from `origin` along `dir` meets a triangle of the object (its faces fanned
// from their first corner), world space.
bool rayHits(const Object& o, Vec3 origin, Vec3 dir) {
    const Mat4 M = modelMatrix(o.transform);
    const Mesh& m = o.mesh;
    auto world = [&](std::uint32_t v) { return Vec3(M * Vec4(m.positions[v], 1.0f)); };
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
        const std::uint32_t b = m.faceStart[f], e = m.faceStart[f + 1];
        const Vec3 p0 = world(m.corners[b]);
        for (std::uint32_t c = b + 1; c + 1 < e; ++c) {
            // Möller–Trumbore.
            const Vec3 e1 = world(m.corners[c]) - p0, e2 = world(m.corners[c + 1]) - p0;
            const Vec3 p = glm::cross(dir, e2);
            const float det = glm::dot(e1, p);
            if (std::abs(det) < 1e-12f) continue;
            const Vec3 t = origin - p0;
            const float u = glm::dot(t, p) / det;
            if (u < 0.0f || u > 1.0f) continue;
            const Vec3 q = glm::cross(t, e1);
            const float v = glm::dot(dir, q) / det;
            if (v < 0.0f || u + v > 1.0f) continue;
            if (glm::dot(e2, q) / det > 0.0f) return true;
        }
    }
    return false;
}

// What one light does to one sample.
struct Reach {
    bool inCone = false, facing = false;
    float term = 0.0f;  ///< f_att·f_spot·max(N·L)·max(Kd·Id, Ks·Is), the largest channel
};

Reach reachOf(const PunctualLight& l, const Sample& s, const Material& mat, bool twoSided) {
    Reach r;
    const Incidence in = incidence(l, s.P);
    r.inCone = in.fSpot > 0.0f;
    float NoL = glm::dot(s.N, in.L);
    if (twoSided) NoL = std::abs(NoL);
    r.facing = NoL > 0.0f;
    if (!r.inCone || !r.facing) return r;
    const float strength = std::max(maxChannel(mat.kd * l.color.id), maxChannel(mat.ks * l.color.is));
    r.term = in.fAtt * in.fSpot * NoL * strength;
    return r;
}

// The scene file's key path of an object's material, best first.
std::vector<std::string> materialPaths(const Object& o, const char* key) {
    const std::string obj = fmt::format("objects.{}.material", o.source);
    if (o.materialName == "(inline)") return {obj + "." + key, obj};
    return {fmt::format("materials.{}.{}", o.materialName, key), fmt::format("materials.{}", o.materialName), obj};
}

// The triangle of an object that asks most of float: the largest ratio of its farthest corner's
// distance from the eye to the depth of its nearest point in view (the near distance when it
// crosses the near plane, else its nearest corner's depth), over the triangles drawn (each
// face's fan from its first corner), in double. Triangles wholly before the near plane are
// not drawn and do not count.
struct FloatReach {
    double ratio = 0.0, reach = 0.0, nearest = 0.0;
    bool crossesNear = false;
};

FloatReach floatReach(const Object& o, const Camera& c) {
    const glm::dmat4 M(modelMatrix(o.transform));
    const glm::dvec3 eye(c.eye), forward = glm::normalize(glm::dvec3(c.target) - eye);
    const double near = c.nearPlane;
    std::vector<double> depth(o.mesh.positions.size()), dist(o.mesh.positions.size());
    for (std::size_t i = 0; i < o.mesh.positions.size(); ++i) {
        const glm::dvec3 d = glm::dvec3(M * glm::dvec4(glm::dvec3(o.mesh.positions[i]), 1.0)) - eye;
        depth[i] = glm::dot(d, forward);  // −z in eye space: the w the projection divides by
        dist[i] = glm::length(d);
    }
    FloatReach worst;
    for (std::size_t f = 0; f < o.mesh.faceCount(); ++f) {
        const std::uint32_t first = o.mesh.faceStart[f], end = o.mesh.faceStart[f + 1];
        for (std::uint32_t k = first + 1; k + 1 < end; ++k) {
            const std::uint32_t v[3] = {o.mesh.corners[first], o.mesh.corners[k], o.mesh.corners[k + 1]};
            const double lo = std::min({depth[v[0]], depth[v[1]], depth[v[2]]});
            const double hi = std::max({depth[v[0]], depth[v[1]], depth[v[2]]});
            if (hi <= near) continue;
            FloatReach t;
            t.crossesNear = lo < near;
            t.nearest = t.crossesNear ? near : lo;
            t.reach = std::max({dist[v[0]], dist[v[1]], dist[v[2]]});
            t.ratio = t.reach / t.nearest;
            if (t.ratio > worst.ratio) worst = t;
        }
    }
    return worst;
}

std::string lightName(std::size_t i, const Light& l) { return trf("light {} ({})", i, displayName(kindOf(l))); }

}  // namespace

std::vector<SceneWarning> checkScene(const Scene& scene) {
    std::vector<SceneWarning> out;
    using Kind = SceneWarning::Kind;
    auto warn = [&](Kind kind, std::vector<std::string> paths, std::string message) {
        out.push_back({kind, std::move(paths), std::move(message)});
    };
    for (const ModelWarning& m : scene.modelWarnings) warn(Kind::ModelFile, {m.path}, m.message);

    // A spot cutoff below 2°: most likely radians.
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const auto* spot = std::get_if<SpotLight>(&scene.lights[i]);
        if (!spot || spot->cutoff >= kNarrowCutoffDegrees) continue;
        const std::string path = fmt::format("lights.{}.cutoff", i);
        if (spot->cutoff <= 0.0f)
            warn(Kind::NarrowCutoff, {path}, tr("cutoff 0°: the cone is a line and lights nothing; the cutoff is the cone's half-angle in degrees "
                                                "(0 to 90, or 180 for no cone)"));
        else
            warn(Kind::NarrowCutoff, {path}, trf("a cone of {:g}°: the cutoff is in degrees — did you mean {:.1f}° ({:g} radians)?", spot->cutoff,
                                     spot->cutoff * 180.0 / 3.14159265358979323846, spot->cutoff));
    }

    const std::vector<PunctualLight> lights = expandLights(scene.lights);
    // Objects by the scene file's entry they came from (an OBJ gives several).
    std::map<std::size_t, std::vector<std::size_t>> bySource;
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) bySource[scene.objects[oi].source].push_back(oi);
    std::deque<Placed> placed;  // a deque: its elements stay where they are built
    std::vector<std::vector<Sample>> samples(scene.objects.size());
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        placed.emplace_back(scene.objects[oi], scene.render.normalWeighting);
        samples[oi] = samplesOf(placed.back());
    }

    // Which scene light reaches which object, and for those that reach none, why.
    struct LightFinding {
        bool carries = false;  ///< Id or Is is not zero (a light of ambient alone lights nothing directly)
        bool inCone = false, facing = false, reaches = false;
        float best = 0.0f;
    };
    std::vector<LightFinding> found(scene.lights.size());
    std::vector<bool> objectReached(scene.objects.size(), false);
    for (const PunctualLight& l : lights) {
        LightFinding& lf = found[static_cast<std::size_t>(l.source)];
        if (maxChannel(l.color.id) <= 0.0f && maxChannel(l.color.is) <= 0.0f) continue;
        lf.carries = true;
        for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
            const Material& mat = scene.objects[oi].material;
            for (const Sample& s : samples[oi]) {
                const Reach r = reachOf(l, s, mat, scene.render.twoSided);
                lf.inCone |= r.inCone;
                lf.facing |= r.inCone && r.facing;
                lf.best = std::max(lf.best, r.term);
                // A material without diffuse or specular terms (Kd = Ks = 0) is lit as it asks:
                // the light reaches it.
                const bool dark = maxChannel(mat.kd) <= 0.0f && maxChannel(mat.ks) <= 0.0f;
                if (r.term >= kStep || (dark && r.inCone && r.facing)) {
                    lf.reaches = true;
                    objectReached[oi] = true;
                    break;
                }
            }
        }
    }
    bool anyReaches = false;
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const LightFinding& lf = found[i];
        anyReaches |= lf.reaches;
        if (!lf.carries || lf.reaches || scene.objects.empty()) continue;
        const Light& l = scene.lights[i];
        const std::string at = fmt::format("lights.{}", i);
        if (!lf.inCone) {
            const auto* spot = std::get_if<SpotLight>(&l);
            warn(Kind::LightReachesNone, {at + ".direction", at},
                 trf("{} reaches no object: its cone (cutoff {:g}°, axis {}) contains no point of any object", lightName(i, l),
                     spot ? spot->cutoff : 90.0f, spot ? vec(spot->direction) : std::string(tr("the area's normal"))));
        } else if (!lf.facing) {
            const bool directional = std::holds_alternative<DirectionalLight>(l);
            warn(Kind::LightReachesNone, {at + (directional ? ".direction" : ".position"), at},
                 trf("{} reaches no object: every surface it could light faces away from it (N·L ≤ 0 at every point); "
                     "{}",
                     lightName(i, l),
                     directional ? tr("\"direction\" is the way the light travels: towards the objects, not from them")
                                 : tr("is it inside an object, or behind the surfaces the camera sees?")));
        } else {
            warn(Kind::LightReachesNone, {at + ".attenuation", at},
                 trf("{} reaches no object: attenuated below 1/255 everywhere (its largest diffuse or specular term on any "
                             "object is {:.2g}); lower \"attenuation\" or raise its intensities",
                             lightName(i, l), lf.best));
        }
    }

    for (const auto& [source, members] : bySource) {
        const Object& first = scene.objects[members.front()];
        const std::string at = fmt::format("objects.{}", source);
        // No light reaches it (said once per light instead when no light reaches anything).
        bool reached = false;
        for (std::size_t oi : members) reached |= objectReached[oi];
        if (!reached && anyReaches)
            warn(Kind::ObjectUnlit, {at}, trf("no light reaches this {}: only its emission Ke and the ambient terms light it (in the local "
                                              "model, shadows aside)",
                                              shapeDisplayName(first.shape)));

        // So large, seen from so close, that float cannot draw it where it is (said once for the
        // entry, of its member that asks most).
        FloatReach worst;
        for (std::size_t oi : members) {
            const FloatReach r = floatReach(scene.objects[oi], scene.camera);
            if (r.ratio > worst.ratio) worst = r;
        }
        if (worst.ratio > kFloatReach) {
            const std::string error = figure(worst.reach * 0x1p-24);
            if (worst.crossesNear)
                warn(Kind::BeyondFloat, {at, "camera.near"},
                     trf("a triangle of this {} crosses the near plane and reaches {} from the eye, {} times the near distance {}: "
                         "past 10⁶ times, float arithmetic misplaces its edges where it is clipped (the gl backends) and the "
                         "points at which it is lit (by about {}); make it smaller or \"near\" larger",
                         shapeDisplayName(first.shape), figure(worst.reach), figure(worst.ratio), figure(worst.nearest), error));
            else
                warn(Kind::BeyondFloat, {at, "camera.eye"},
                     trf("a triangle of this {} reaches {} from the eye, {} times the depth {} of its nearest corner: past 10⁶ "
                         "times, float arithmetic misplaces its edges where it is clipped (the gl backends) and the points at "
                         "which it is lit (by about {}); make it smaller or see it from further away",
                         shapeDisplayName(first.shape), figure(worst.reach), figure(worst.ratio), figure(worst.nearest), error));
        }

        for (std::size_t oi : members) {
            const Object& o = scene.objects[oi];
            const ShadingMode shading = o.shading.value_or(scene.render.shading);
            const ReflectionModel model = o.reflection.value_or(scene.render.reflection);

            // Gouraud under a spot whose cone falls inside its faces but holds none of its vertices.
            if (shading == ShadingMode::Gouraud)
                for (std::size_t li = 0; li < lights.size(); ++li) {
                    const PunctualLight& l = lights[li];
                    if (l.type != PunctualLight::Type::Spot || !l.hasCone || l.sample >= 0) continue;
                    std::size_t vertices = 0, lit = 0;
                    bool interior = false;
                    for (const Sample& s : samples[oi]) {
                        const Reach r = reachOf(l, s, o.material, scene.render.twoSided);
                        if (s.vertex) {
                            ++vertices;
                            lit += r.inCone && r.facing;
                        } else {
                            interior |= r.inCone && r.facing;
                        }
                    }
                    if (lit > 0 || vertices == 0) continue;
                    if (!interior) interior = rayHits(o, l.position, l.direction);
                    if (!interior) continue;
                    const std::size_t sceneLight = static_cast<std::size_t>(l.source);
                    warn(Kind::TooCoarseGouraud, {fmt::format("objects.{}.shading", o.source), at},
                         trf("too coarse for Gouraud shading: none of its {} vertices is inside the cone of {}, which "
                                     "falls on its faces; Gouraud shading lights the vertices only, so the spot does not show. "
                                     "Shade it \"phong\", or give it more vertices (e.g. \"subdivisions\")",
                                     vertices, lightName(sceneLight, scene.lights[sceneLight])));
                }

            // Shininess 0 with a specular coefficient.
            if ((model == ReflectionModel::Phong || model == ReflectionModel::BlinnPhong) && o.material.shininess <= 0.0f &&
                maxChannel(o.material.ks) > 0.0f)
                warn(Kind::ShininessZero, materialPaths(o, "shininess"),
                     trf("shininess 0 with Ks = {}: (R·V)^0 = 1 wherever N·L > 0, so the specular term adds Ks·Is evenly "
                                 "over the whole lit side instead of a highlight; give a shininess (GL allows 0 to 128; 10 to 100 "
                                 "make highlights), or Ks = 0",
                                 vec(o.material.ks)));

            // Most of the visible surface saturates.
            const Reflection reflection(model, o.microfacet.value_or(scene.render.microfacet));
            const Saturation sat = saturationOf(o, placed[oi], scene, lights, shading, reflection);
            if (sat.visible > 0.0 && sat.saturated > kSaturatedShare * sat.visible) {
                const Rgb base = o.material.ke + o.material.ka * scene.ambient;
                warn(Kind::Saturates, materialPaths(o, "kd"),
                     trf("Ke + Ka·A + the lights' terms exceed 1 over {:.0f} % of the visible surface of this {} (up to {}), "
                         "which clips to a flat colour{}",
                         100.0 * sat.saturated / sat.visible, shapeDisplayName(o.shape), vec(sat.peak),
                         maxChannel(base) >= 1.0f ? trf(": Ke + Ka·A alone is {}", vec(base))
                                                  : std::string(tr(": lower Kd or Ks, or the lights' intensities"))));
            }
        }
    }
    // One warning per place and message (an OBJ's parts share their entry and material).
    std::vector<SceneWarning> unique;
    std::set<std::pair<std::string, std::string>> seen;
    for (SceneWarning& w : out)
        if (seen.insert({w.paths.front(), w.message}).second) unique.push_back(std::move(w));
    return unique;
}

}  // namespace shadelab
