#include <shadelab/scene_json.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <unordered_map>
#include <unordered_set>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/model.h>
#include <shadelab/obj.h>
#include <shadelab/shapes.h>
#include <shadelab/supersample.h>

#include "io/json_locate.h"
#include "io/json_reader.h"
#include <shadelab/i18n_format.h>

namespace shadelab {

using nlohmann::json;

namespace {

// Limits that keep a scene renderable in memory; documented in docs/scene-format.md.
constexpr int kMaxAreaSamples = 64;        // per side
// The shortest vector read as a direction (a light's, the camera's up and view, an area light's
// edges and their cross product, a quaternion): its squares stay far above float's smallest.
constexpr double kMinDirectionLength = 1e-12;
constexpr double kMinFovY = 1e-3;  // degrees
constexpr double kMinNear = 1e-9;
constexpr double kMinScale = 1e-9;
constexpr float kMinAttenuation = 1e-9f;  // a coefficient of f_att: 1/coefficient stays within float  // |a transform's scale factor|: its inverse stays within the ±1e9 of the numbers

using Context = detail::LocatedJson;  // where errors point: the file's places, or the --set that gave a value
using detail::describeJson;
using detail::joinPath;

// Reads one JSON object: typed getters mark keys as used; finish() rejects the rest.
class ObjectReader {
public:
    ObjectReader(const Context& ctx, const json& j, std::string path) : ctx_(ctx), j_(j), path_(std::move(path)) {
        if (!j.is_object()) ctx.fail(path_, trf("expected an object, got {}", describeJson(j)));
    }

    const std::string& path() const { return path_; }
    std::string child(const std::string& key) const { return joinPath(path_, key); }

    const json& node() const { return j_; }

    const json* find(const std::string& key) {
        allowed_.push_back(key);
        auto it = j_.find(key);
        return it == j_.end() ? nullptr : &*it;
    }
    bool has(const std::string& key) const { return j_.contains(key); }
    void allow(std::initializer_list<const char*> keys) { allowed_.insert(allowed_.end(), keys.begin(), keys.end()); }

    double number(const std::string& key, double def, double lo, double hi, bool loOpen = false) {
        const json* v = find(key);
        return v ? checkNumber(*v, child(key), lo, hi, loOpen) : def;
    }

    int integer(const std::string& key, int def, int lo, int hi) {
        const json* v = find(key);
        return v ? checkInteger(*v, child(key), lo, hi) : def;
    }

    bool boolean(const std::string& key, bool def) {
        const json* v = find(key);
        if (!v) return def;
        if (!v->is_boolean()) ctx_.fail(child(key), trf("expected true or false, got {}", describeJson(*v)));
        return v->get<bool>();
    }

    std::string string(const std::string& key, const std::string& def) {
        const json* v = find(key);
        if (!v) return def;
        if (!v->is_string()) ctx_.fail(child(key), trf("expected a string, got {}", describeJson(*v)));
        return v->get<std::string>();
    }

    /// A string naming a value of E (names.h), or `def` when the key is absent.
    template <class E>
    E choice(const std::string& key, E def) {
        const json* v = find(key);
        if (!v) return def;
        if (v->is_string())
            if (const auto e = fromName<E>(v->get<std::string>())) return *e;
        ctx_.fail(child(key), trf("expected one of \"{}\", got {}", nameList<E>("\", \""), describeJson(*v)));
    }

    Vec3 vec3(const std::string& key, Vec3 def, bool nonZero = false) {
        const json* v = find(key);
        if (!v) return def;
        const Vec3 r = checkVec3(*v, child(key), -HUGE_VAL, HUGE_VAL, N_("3 numbers"));
        if (nonZero && r == Vec3(0.0f)) ctx_.fail(child(key), tr("expected a non-zero vector, got [0, 0, 0]"));
        // A direction floats can normalise: x² must not underflow (1e-30 passes "non-zero" but
        // its length in floats is 0, and its direction NaN).
        if (nonZero && glm::length(glm::dvec3(r)) < kMinDirectionLength)
            ctx_.fail(child(key), trf("expected a vector at least {:g} long (a direction), got {}", kMinDirectionLength, v->dump()));
        return r;
    }

    Rgb color(const std::string& key, Rgb def, double hi = HUGE_VAL) {
        const json* v = find(key);
        if (!v) return def;
        return checkVec3(*v, child(key), 0.0, hi,
                         hi == 1.0 ? N_("3 numbers in [0, 1]") : N_("3 non-negative numbers (R, G, B)"));
    }

    void finish() const {
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            if (std::find(allowed_.begin(), allowed_.end(), it.key()) != allowed_.end()) continue;
            std::string names;
            for (const auto& a : allowed_) names += (names.empty() ? "" : ", ") + a;
            ctx_.fail(child(it.key()), trf("unknown key \"{}\"; expected one of: {}", it.key(), names), true);
        }
    }

    double checkNumber(const json& v, const std::string& path, double lo, double hi, bool loOpen = false) const {
        if (!v.is_number()) ctx_.fail(path, trf("expected a number, got {}", describeJson(v)));
        const double x = v.get<double>();
        if (!std::isfinite(x)) ctx_.fail(path, trf("expected a finite number, got {}", v.dump()));
        checkMagnitude(x, path, v);
        if (x < lo || (loOpen && x == lo) || x > hi) ctx_.fail(path, trf("expected {}, got {}", rangeText(lo, hi, loOpen), v.dump()));
        // A positive quantity must stay positive in float (1e-300 is 0 there).
        if (loOpen && lo == 0.0 && !(std::abs(static_cast<float>(x)) >= 1e-30f))
            ctx_.fail(path, trf("expected a number of at least 1e-30, got {} (0 as a float)", v.dump()));
        return x;
    }

    void checkMagnitude(double x, const std::string& path, const json& v) const {
        if (std::abs(x) > kMaxSceneMagnitude)
            ctx_.fail(path, trf("expected a number within ±{:g} (the limit of a scene's numbers), got {}", kMaxSceneMagnitude,
                                        v.dump()));
    }

    int checkInteger(const json& v, const std::string& path, int lo, int hi) const {
        if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
            ctx_.fail(path, trf("expected an integer in [{}, {}], got {}", lo, hi, describeJson(v)));
        const double x = v.get<double>();
        if (x < lo || x > hi) ctx_.fail(path, trf("expected an integer in [{}, {}], got {}", lo, hi, v.dump()));
        return static_cast<int>(x);
    }

    Vec3 checkVec3(const json& v, const std::string& path, double lo, double hi, const char* what) const {
        if (!v.is_array() || v.size() != 3) ctx_.fail(path, trf("expected {}, got {}", tr(what), describeJson(v)));
        Vec3 r;
        for (int i = 0; i < 3; ++i) {
            const json& c = v[static_cast<std::size_t>(i)];
            const std::string p = joinPath(path, std::to_string(i));
            if (!c.is_number()) ctx_.fail(p, trf("expected {}, got {}", tr(what), describeJson(c)));
            const double x = c.get<double>();
            if (!std::isfinite(x)) ctx_.fail(p, trf("expected a finite number, got {}", c.dump()));
            checkMagnitude(x, p, c);
            if (x < lo || x > hi) ctx_.fail(p, trf("expected {}, got {}", tr(what), c.dump()));
            r[i] = static_cast<float>(x);
        }
        return r;
    }

    const Context& ctx() const { return ctx_; }

private:
    static std::string rangeText(double lo, double hi, bool loOpen) {
        if (hi == HUGE_VAL) return loOpen ? trf("a number > {}", lo) : trf("a number ≥ {}", lo);
        return loOpen ? trf("a number in ({}, {}]", lo, hi) : trf("a number in [{}, {}]", lo, hi);
    }

    const Context& ctx_;
    const json& j_;
    std::string path_;
    std::vector<std::string> allowed_;
};

ImageSettings readImage(ObjectReader r) {
    ImageSettings s;
    s.width = r.integer("width", s.width, 1, kMaxImageSide);
    s.height = r.integer("height", s.height, 1, kMaxImageSide);
    if (static_cast<long long>(s.width) * s.height > kMaxImagePixels)
        r.ctx().fail(r.path(), trf("{}×{} is more than the limit of {} pixels", s.width, s.height, kMaxImagePixels));
    s.background = r.color("background", s.background, 1.0);
    r.finish();
    return s;
}

Camera readCamera(ObjectReader r, bool& fit) {
    Camera c;
    fit = r.boolean("fit", false);
    c.eye = r.vec3("eye", c.eye);
    c.target = r.vec3("target", c.target);
    c.up = r.vec3("up", c.up, true);
    // At least 0.001°: a narrower view would have to stand farther than the scene's limits.
    c.fovY = static_cast<float>(r.number("fov_y", c.fovY, kMinFovY, 180.0));
    if (c.fovY >= 180.0f) r.ctx().fail(r.child("fov_y"), trf("expected a number in [{:g}, 180), got 180", kMinFovY));
    c.nearPlane = static_cast<float>(r.number("near", c.nearPlane, kMinNear, HUGE_VAL));  // 1/w stays finite in float
    c.farPlane = static_cast<float>(r.number("far", c.farPlane, 0.0, HUGE_VAL, true));
    if (c.farPlane <= c.nearPlane)
        r.ctx().fail(r.child("far"), trf("expected a number > near ({}), got {}", c.nearPlane, c.farPlane));
    const Vec3 forward = c.target - c.eye;
    if (forward == Vec3(0.0f)) r.ctx().fail(r.child("target"), tr("expected a target different from eye"));
    if (glm::length(glm::dvec3(forward)) < kMinDirectionLength)
        r.ctx().fail(r.child("target"), trf("expected a target at least {:g} from eye (the view direction is target − eye)", kMinDirectionLength));
    if (glm::length(glm::cross(glm::normalize(forward), glm::normalize(c.up))) < 1e-6f)
        r.ctx().fail(r.child("up"), tr("expected an up vector not parallel to the view direction (target − eye)"));
    r.finish();
    return c;
}

ShadingMode readShading(ObjectReader& r, ShadingMode def) {
    return r.choice("shading", def);
}

ReflectionModel readReflection(ObjectReader& r, ReflectionModel def) {
    return r.choice("reflection", def);
}

Microfacet readMicrofacet(ObjectReader r, Microfacet m) {
    m.distribution = r.choice("distribution", m.distribution);
    m.geometry = r.choice("geometry", m.geometry);
    r.finish();
    return m;
}

RenderSettings readRender(ObjectReader r) {
    RenderSettings s;
    s.shading = readShading(r, s.shading);
    s.reflection = readReflection(r, s.reflection);
    s.encoding = r.choice("encoding", s.encoding);
    s.viewer = r.choice("viewer", s.viewer);
    s.flatSource = r.choice("flat_source", s.flatSource);
    s.normalWeighting = r.choice("normal_weighting", s.normalWeighting);
    if (const json* m = r.find("microfacet")) s.microfacet = readMicrofacet(ObjectReader(r.ctx(), *m, r.child("microfacet")), s.microfacet);
    s.twoSided = r.boolean("two_sided", s.twoSided);
    s.cullBackfaces = r.boolean("cull_backfaces", s.cullBackfaces);
    s.shadows = r.boolean("shadows", s.shadows);
    s.supersample = r.integer("supersample", s.supersample, 1, kMaxSupersample);
    r.finish();
    return s;
}

// The scene's materials read so far, in reading order, found by name in constant time.
struct MaterialTable {
    std::vector<std::pair<std::string, Material>> entries;
    std::unordered_map<std::string, std::size_t> index;
    std::vector<std::size_t> depth;  ///< how many scene materials its chain of bases holds, itself included
    bool contains(const std::string& name) const { return index.count(name) != 0; }
    std::size_t depthOf(const std::string& name) const {
        const auto it = index.find(name);
        return it == index.end() ? 0 : depth[it->second];
    }
    void add(const std::string& name, const Material& m, std::size_t chainDepth) {
        index.emplace(name, entries.size());
        entries.emplace_back(name, m);
        depth.push_back(chainDepth);
    }
};

// The most materials one chain of "base" references may hold (each names the next).
constexpr std::size_t kMaxBaseChain = 64;

// A material by name: the scene's materials first (those defined so far), then the presets.
std::optional<Material> lookupMaterial(const MaterialTable& table, const std::string& name) {
    if (const auto it = table.index.find(name); it != table.index.end()) return table.entries[it->second].second;
    return findMaterialPreset(name);
}

[[noreturn]] void failUnknownMaterial(const Context& ctx, const std::string& path, const std::string& name,
                                      const MaterialTable& table) {
    std::string names;
    constexpr std::size_t kListed = 24;  // of the scene's own; a scene may have thousands
    for (std::size_t i = 0; i < table.entries.size() && i < kListed; ++i) names += table.entries[i].first + ", ";
    if (table.entries.size() > kListed) names += trf("(and {} more of the scene's), ", table.entries.size() - kListed);
    for (const auto& pr : materialPresets()) names += std::string(pr.name) + ", ";
    names.resize(names.size() - 2);
    ctx.fail(path, trf("unknown material \"{}\"; expected one of the scene's materials or a preset: {}", name, names));
}

// Coefficients over GL's defaults, or over `base` (a preset or an earlier scene material).
Material readMaterial(ObjectReader r, const MaterialTable& table) {
    Material m = defaultMaterial();
    if (r.has("base")) {
        const std::string base = r.string("base", "");
        const auto found = lookupMaterial(table, base);
        if (!found) failUnknownMaterial(r.ctx(), r.child("base"), base, table);
        m = *found;
    } else {
        r.allow({"base"});
    }
    m.ka = r.color("ka", m.ka);
    m.kd = r.color("kd", m.kd);
    m.ks = r.color("ks", m.ks);
    m.ke = r.color("ke", m.ke);
    m.shininess = static_cast<float>(r.number("shininess", m.shininess, 0.0, HUGE_VAL));
    m.roughness = static_cast<float>(r.number("roughness", m.roughness, 0.0, 1.0));
    r.finish();
    return m;
}

Attenuation readAttenuation(ObjectReader& r) {
    Attenuation a;
    const json* v = r.find("attenuation");
    if (!v) return a;
    const Vec3 k = r.checkVec3(*v, r.child("attenuation"), 0.0, HUGE_VAL, N_("3 non-negative numbers [a, b, c]"));
    if (k == Vec3(0.0f)) r.ctx().fail(r.child("attenuation"), tr("expected [a, b, c] with at least one positive, got [0, 0, 0]"));
    // f_att = 1/(a + b·d + c·d²): coefficients of 1e-45 make it 1e45, past float (the path
    // tracer's radiance then infinite). Each is 0 or at least kMinAttenuation.
    for (int i = 0; i < 3; ++i)
        if (k[i] > 0.0f && k[i] < kMinAttenuation)
            r.ctx().fail(joinPath(r.child("attenuation"), std::to_string(i)),
                         trf("expected 0 or a coefficient of at least {:g}, got {:g}", kMinAttenuation, (*v)[static_cast<std::size_t>(i)].get<double>()));
    return {k.x, k.y, k.z};
}

LightColor readLightColor(ObjectReader& r) {
    LightColor c;
    const bool any = r.has("ia") || r.has("id") || r.has("is");
    // A light that gives none of its colours is white (id = is = 1), like GL's LIGHT0.
    const Rgb def = any ? Rgb(0.0f) : Rgb(1.0f);
    c.ia = r.color("ia", Rgb(0.0f));
    c.id = r.color("id", def);
    c.is = r.color("is", def);
    return c;
}

Light readLight(ObjectReader r) {
    const std::string type = r.string("type", "");
    if (!r.has("type")) r.ctx().fail(r.path(), trf("a light needs \"type\": one of \"{}\"", nameList<LightKind>("\", \"")));
    const std::optional<LightKind> kind = fromName<LightKind>(type);
    if (!kind) r.ctx().fail(r.child("type"), trf("expected one of \"{}\", got \"{}\"", nameList<LightKind>("\", \""), type));
    switch (*kind) {  // every kind (the compiler checks)
    case LightKind::Point: {
        PointLight l;
        l.position = r.vec3("position", l.position);
        l.color = readLightColor(r);
        l.shadows = r.boolean("shadows", l.shadows);
        l.attenuation = readAttenuation(r);
        r.finish();
        return l;
    }
    case LightKind::Directional: {
        DirectionalLight l;
        l.direction = r.vec3("direction", l.direction, true);
        l.color = readLightColor(r);
        l.shadows = r.boolean("shadows", l.shadows);
        r.finish();
        return l;
    }
    case LightKind::Spot: {
        SpotLight l;
        l.position = r.vec3("position", l.position);
        l.direction = r.vec3("direction", l.direction, true);
        if (const json* v = r.find("cutoff")) {
            const std::string p = r.child("cutoff");
            if (!v->is_number()) r.ctx().fail(p, trf("expected a number in [0, 90] or 180, got {}", describeJson(*v)));
            const double c = v->get<double>();
            if (!std::isfinite(c) || !((c >= 0.0 && c <= 90.0) || c == 180.0))
                r.ctx().fail(p, trf("expected a number in [0, 90] or 180, got {}", v->dump()));
            l.cutoff = static_cast<float>(c);
        }
        l.exponent = static_cast<float>(r.number("exponent", l.exponent, 0.0, HUGE_VAL));
        l.color = readLightColor(r);
        l.shadows = r.boolean("shadows", l.shadows);
        l.attenuation = readAttenuation(r);
        r.finish();
        return l;
    }
    case LightKind::Area: {
        AreaLight l;
        l.position = r.vec3("position", l.position);
        l.edgeU = r.vec3("edge_u", l.edgeU, true);
        l.edgeV = r.vec3("edge_v", l.edgeV, true);
        // The light's normal is edge_u × edge_v: the edges must span an area floats can normalise.
        if (glm::length(glm::cross(glm::normalize(l.edgeU), glm::normalize(l.edgeV))) < 1e-6f)
            r.ctx().fail(r.child("edge_v"), tr("expected an edge not parallel to edge_u (the light would have no area)"));
        if (glm::length(glm::cross(glm::dvec3(l.edgeU), glm::dvec3(l.edgeV))) < kMinDirectionLength)
            r.ctx().fail(r.child("edge_v"), trf("expected edges spanning an area of at least {:g} (|edge_u × edge_v|)", kMinDirectionLength));
        if (const json* v = r.find("samples")) {
            const std::string p = r.child("samples");
            const std::string what = trf("[nu, nv], two integers in [1, {}]", kMaxAreaSamples);
            if (!v->is_array() || v->size() != 2) r.ctx().fail(p, trf("expected {}, got {}", what, describeJson(*v)));
            l.samplesU = r.checkInteger((*v)[0], joinPath(p, "0"), 1, kMaxAreaSamples);
            l.samplesV = r.checkInteger((*v)[1], joinPath(p, "1"), 1, kMaxAreaSamples);
        }
        l.color = readLightColor(r);
        l.shadows = r.boolean("shadows", l.shadows);
        l.visible = r.boolean("visible", l.visible);
        l.cosine = r.boolean("cosine", l.cosine);
        l.attenuation = readAttenuation(r);
        r.finish();
        return l;
    }
    }
    throw std::logic_error("readLight: unreachable");
}

Transform readTransform(ObjectReader r) {
    Transform t;
    if (const json* m = r.find("matrix")) {
        const std::string p = r.child("matrix");
        for (const char* k : {"translate", "rotate", "quaternion", "scale"})
            if (r.has(k)) r.ctx().fail(r.child(k), tr("\"matrix\" replaces translate, rotate, quaternion and scale: give one or the other"));
        const char* what = tr("16 numbers, an affine matrix column after column (as in glTF)");
        if (!m->is_array() || m->size() != 16) r.ctx().fail(p, trf("expected {}, got {}", what, describeJson(*m)));
        Mat4 M;
        for (int i = 0; i < 16; ++i) M[i / 4][i % 4] = static_cast<float>(r.checkNumber((*m)[static_cast<std::size_t>(i)],
                                                                                      joinPath(p, std::to_string(i)), -HUGE_VAL, HUGE_VAL));
        if (M[0][3] != 0.0f || M[1][3] != 0.0f || M[2][3] != 0.0f || M[3][3] != 1.0f)
            r.ctx().fail(p, tr("expected an affine matrix: its last row (elements 3, 7, 11, 15) must be 0, 0, 0, 1"));
        if (glm::determinant(glm::mat3(M)) == 0.0f) r.ctx().fail(p, tr("expected an invertible matrix (its 3×3 part is singular)"));
        // Its inverse (the normal matrix) within the limits too: no scale below kMinScale.
        const glm::dmat3 inverse = glm::inverse(glm::dmat3(glm::mat3(M)));
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                if (!(std::abs(inverse[c][k]) <= 1.0 / kMinScale))
                    r.ctx().fail(p, trf("expected a matrix whose inverse stays within ±{:g} (it scales by less than {:g})", 1.0 / kMinScale,
                                        kMinScale));
        t.matrix = M;
        r.finish();
        return t;
    }
    if (const json* q = r.find("quaternion")) {
        const std::string p = r.child("quaternion");
        if (r.has("rotate")) r.ctx().fail(r.child("rotate"), tr("\"quaternion\" replaces \"rotate\": give one or the other"));
        if (!q->is_array() || q->size() != 4)
            r.ctx().fail(p, trf("expected 4 numbers [x, y, z, w] (a rotation quaternion, glTF's order), got {}", describeJson(*q)));
        Vec4 v;
        for (int i = 0; i < 4; ++i)
            v[i] = static_cast<float>(r.checkNumber((*q)[static_cast<std::size_t>(i)], joinPath(p, std::to_string(i)), -HUGE_VAL, HUGE_VAL));
        if (v == Vec4(0.0f)) r.ctx().fail(p, tr("expected a non-zero quaternion, got [0, 0, 0, 0]"));
        if (glm::length(glm::dvec4(v)) < kMinDirectionLength)
            r.ctx().fail(p, trf("expected a quaternion at least {:g} long (it is normalised), got {}", kMinDirectionLength, q->dump()));
        t.quaternion = v;
    }
    t.translate = r.vec3("translate", t.translate);
    t.rotate = r.vec3("rotate", t.rotate);
    t.scale = r.vec3("scale", t.scale);
    // A factor of 1e-45 is not zero, but the normal matrix (the inverse) is then infinite: the
    // factors' sizes are bounded below as the numbers are above.
    for (int i = 0; i < 3; ++i) {
        if (t.scale[i] == 0.0f) r.ctx().fail(joinPath(r.child("scale"), std::to_string(i)), tr("expected a non-zero scale factor, got 0"));
        if (std::abs(t.scale[i]) < kMinScale)
            r.ctx().fail(joinPath(r.child("scale"), std::to_string(i)),
                         trf("expected a scale factor of at least {:g} in size, got {:g}", kMinScale, t.scale[i]));
    }
    r.finish();
    return t;
}

// An object's material: a name (the scene's materials first, then the presets) or an inline
// object of coefficients.
std::optional<Material> readObjectMaterial(ObjectReader& r, const MaterialTable& table, std::string& name) {
    const json* v = r.find("material");
    if (!v) return std::nullopt;
    const std::string p = r.child("material");
    if (v->is_object()) {
        name = "(inline)";
        return readMaterial(ObjectReader(r.ctx(), *v, p), table);
    }
    if (!v->is_string()) r.ctx().fail(p, trf("expected a material name or an object of coefficients, got {}", describeJson(*v)));
    name = v->get<std::string>();
    if (auto m = lookupMaterial(table, name)) return m;
    failUnknownMaterial(r.ctx(), p, name, table);
}

// A file's entry in the ShapeCache: what it holds ("mesh"), the file, the file's time stamp (a
// file changed on disk is read again).
std::string fileCacheKey(const std::string& kind, const std::string& resolved) {
    std::error_code ec;
    const auto stamp = std::filesystem::last_write_time(resolved, ec);
    return fmt::format("{}|{}|{}", kind, resolved, ec ? 0 : stamp.time_since_epoch().count());
}

void readObject(ObjectReader r, std::size_t source, const MaterialTable& table, const std::string& baseDir,
                const RenderSettings& render, ShapeCache* cache, std::vector<Object>& out, std::vector<std::string>& notes,
                std::vector<ModelWarning>& warnings) {
    Object o;
    o.source = source;
    if (!r.has("shape")) r.ctx().fail(r.path(), tr("an object needs \"shape\""));
    o.shape = r.string("shape", "");
    const std::optional<Material> material = readObjectMaterial(r, table, o.materialName);
    if (r.has("shading")) o.shading = readShading(r, ShadingMode::Phong);
    else r.allow({"shading"});
    if (r.has("reflection")) o.reflection = readReflection(r, ReflectionModel::Phong);
    else r.allow({"reflection"});
    // An object's microfacet keys override the scene's, key by key.
    if (const json* m = r.find("microfacet"))
        o.microfacet = readMicrofacet(ObjectReader(r.ctx(), *m, r.child("microfacet")), render.microfacet);
    if (const json* t = r.find("transform")) o.transform = readTransform(ObjectReader(r.ctx(), *t, r.child("transform")));
    // "texture": an image file (relative to the scene file) whose texels multiply Kd; null
    // takes away a model's own texture.
    std::shared_ptr<const Texture> texture;
    bool textureGiven = false;
    if (const json* t = r.find("texture")) {
        textureGiven = true;
        if (!t->is_null()) {
            if (!t->is_string()) r.ctx().fail(r.child("texture"), trf("expected an image file name (PNG, JPEG, …) or null, got {}", describeJson(*t)));
            const std::string file = t->get<std::string>();
            const std::filesystem::path fp(file);
            const std::string resolved = fp.is_absolute() ? file : (std::filesystem::path(baseDir) / fp).string();
            const std::string key = fileCacheKey("texture", resolved);
            if (const auto* cached = cache ? cache->find(key) : nullptr) {
                texture = cached->front().texture;
            } else {
                try {
                    texture = loadTexture(resolved);
                } catch (const InputError& e) {
                    r.ctx().fail(r.child("texture"), e.what());
                }
                if (cache) {
                    std::vector<ObjPart> holder(1);
                    holder[0].texture = texture;
                    cache->insert(key, std::move(holder));
                }
            }
        }
    }
    // "texture_repeat": s and t multiplied (a number for both, or [s, t]): the texture tiles.
    Vec2 repeat(1.0f);
    if (const json* t = r.find("texture_repeat")) {
        const std::string where = r.child("texture_repeat");
        if (t->is_array()) {
            if (t->size() != 2) r.ctx().fail(where, trf("expected a number or [s, t], got an array of {}", t->size()));
            repeat = Vec2(static_cast<float>(r.checkNumber((*t)[0], where + ".0", 0.0, 1e6, true)),
                          static_cast<float>(r.checkNumber((*t)[1], where + ".1", 0.0, 1e6, true)));
        } else {
            repeat = Vec2(static_cast<float>(r.checkNumber(*t, where, 0.0, 1e6, true)));
        }
    }
    auto noCoordinates = [&](const std::string& what) {
        r.ctx().fail(r.child("texture"), trf("{} has no texture coordinates (the sphere, cube and plane have; a model "
                                                     "needs OBJ 'vt', glTF TEXCOORD_0 or PLY u, v)", what));
    };

    const std::string& s = o.shape;
    if (const ShapeSpec* spec = findShape(s)) {
        // Its keys in the table's order, then the mesh: the shape's name and the values (all its
        // tessellation depends on) name its cache entry, "sphere(1,64,32)".
        std::vector<double> values;
        for (const ShapeParam& p : spec->params)
            values.push_back(p.integer ? r.integer(p.key, static_cast<int>(p.def), static_cast<int>(p.min), static_cast<int>(p.max))
                                       : r.number(p.key, p.def, 0.0, HUGE_VAL, true));
        const std::string key = cache ? fmt::format("{}({})", spec->name, fmt::join(values, ",")) : std::string();
        if (const auto* cached = cache ? cache->find(key) : nullptr) {
            o.mesh = cached->front().mesh;
        } else {
            o.mesh = spec->make(values);
            if (cache) {
                std::vector<ObjPart> parts(1);
                parts[0].mesh = o.mesh;
                cache->insert(key, std::move(parts));
            }
        }
    } else if (s == "mesh") {
        if (!r.has("file")) r.ctx().fail(r.path(), trf("a mesh object needs \"file\" (a model file: {}; relative to the scene file)", modelExtensions()));
        const std::string file = r.string("file", "");
        const std::filesystem::path fp(file);
        const std::string resolved = fp.is_absolute() ? file : (std::filesystem::path(baseDir) / fp).string();
        std::vector<ObjPart> parts;
        std::vector<std::string> fileWarnings;
        const std::string meshKey = fileCacheKey("mesh", resolved);  // the file's parts: its name and time alone
        if (const auto* cached = cache ? cache->find(meshKey) : nullptr) {
            parts = *cached;
            fileWarnings = cache->warnings(meshKey);
        } else {
            try {
                Model model = loadModel(resolved);
                parts = std::move(model.parts);
                fileWarnings = std::move(model.warnings);
                for (const auto& n : model.notes) notes.push_back(fmt::format("{}: {}", file, n));
            } catch (const InputError& e) {
                r.ctx().fail(r.child("file"), e.what());
            }
            if (cache) cache->insert(meshKey, parts, fileWarnings);
        }
        for (std::string& w : fileWarnings) warnings.push_back({r.child("file"), std::move(w)});
        r.finish();
        for (auto& part : parts) {
            Object po = o;
            po.mesh = std::move(part.mesh);
            if (!po.reflection && part.reflection) po.reflection = part.reflection;
            po.texture = textureGiven ? texture : part.texture;
            if (repeat != Vec2(1.0f))
                for (Vec2& uv : po.mesh.uvs) uv *= repeat;
            if (po.texture && po.mesh.uvs.empty())
                noCoordinates(part.materialName.empty() ? trf("mesh '{}' (a part)", file) : trf("mesh '{}' ({})", file, part.materialName));
            if (material) po.material = *material;
            else if (part.material) {
                po.material = *part.material;
                po.materialName = part.materialName;
            }
            out.push_back(std::move(po));
        }
        return;
    } else {
        std::vector<std::string> known;
        for (const ShapeSpec& other : shapeTable()) known.push_back(other.name);
        known.push_back("mesh");
        r.ctx().fail(r.child("shape"), trf("unknown shape \"{}\"; expected one of {}", s, fmt::join(known, ", ")));
    }
    r.finish();
    if (material) o.material = *material;
    if (texture) {
        if (o.mesh.uvs.empty()) noCoordinates(trf("shape \"{}\"", s));
        o.texture = texture;
        if (repeat != Vec2(1.0f))
            for (Vec2& uv : o.mesh.uvs) uv *= repeat;
    }
    out.push_back(std::move(o));
}

// Applies one --set to the document. Object keys that are absent are created; array elements
// are not.
template <class J>
void applyOverrideTo(J& doc, const SceneOverride& o, const std::string& file) {
    J value;
    try {
        value = J::parse(o.value);
    } catch (const typename J::parse_error&) {
        value = o.value;  // not JSON: take it as a string (`--set render.shading=flat`)
    } catch (const typename J::out_of_range&) {
        throw InputError(trf("--set {}={}: expected a finite number, got {} (too large for a double)", o.path, o.value,
                                     o.value));
    }
    std::vector<std::string> keys;
    std::stringstream ss(o.path);
    for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
    if (keys.empty() || std::find(keys.begin(), keys.end(), "") != keys.end())
        throw InputError(trf("--set {}={}: expected KEY.PATH=JSON with a non-empty key path", o.path, o.value));
    J* cur = &doc;
    std::string walked;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const std::string& k = keys[i];
        const bool last = i + 1 == keys.size();
        walked = joinPath(walked, k);
        if (cur->is_object()) {
            if (last) (*cur)[k] = value;
            else {
                if (!cur->contains(k)) (*cur)[k] = J::object();
                cur = &(*cur)[k];
            }
        } else if (cur->is_array()) {
            char* end = nullptr;
            const unsigned long idx = std::strtoul(k.c_str(), &end, 10);
            if (k.empty() || *end != '\0' || idx >= cur->size())
                throw InputError(trf("{}: --set {}: there is no element {} (the array has {}; --set does not add "
                                             "array elements)", file, o.path, walked, cur->size()));
            if (last) (*cur)[idx] = value;
            else cur = &(*cur)[idx];
        } else {
            throw InputError(trf("{}: --set {}: {} is {}, not an object or array", file, o.path,
                                         walked.substr(0, walked.size() - k.size() - (walked.size() > k.size() ? 1 : 0)),
                                         describeJson(*cur)));
        }
    }
}

}  // namespace

void applyOverride(nlohmann::ordered_json& doc, const SceneOverride& o, const std::string& file) {
    applyOverrideTo(doc, o, file);
}

SceneOverride parseOverride(const std::string& arg) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError(trf("--set {}: expected KEY.PATH=JSON, e.g. --set lights.0.attenuation=[0,0,1]", arg));
    return {arg.substr(0, eq), arg.substr(eq + 1)};
}

const std::vector<ObjPart>* ShapeCache::find(const std::string& key) {
    const auto it = entries_.find(key);
    if (it == entries_.end()) {
        ++misses;
        return nullptr;
    }
    ++hits;
    it->second.used = true;
    return &it->second.parts;
}

const std::vector<ObjPart>& ShapeCache::insert(const std::string& key, std::vector<ObjPart> parts, std::vector<std::string> warnings) {
    Entry& e = entries_[key];
    e.parts = std::move(parts);
    e.warnings = std::move(warnings);
    e.used = true;
    return e.parts;
}

std::vector<std::string> ShapeCache::warnings(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? std::vector<std::string>() : it->second.warnings;
}

void ShapeCache::beginRead() {
    std::erase_if(entries_, [](const auto& kv) { return !kv.second.used; });
    for (auto& [k, e] : entries_) e.used = false;
}

Scene parseScene(const std::string& text, const std::string& fileName, const std::string& baseDir,
                 std::span<const SceneOverride> overrides, ShapeCache* cache) {
    if (cache) cache->beginRead();
    json doc = detail::parseLocated(fileName, text);
    std::set<std::string> setPaths;
    for (const auto& o : overrides) {
        applyOverrideTo(doc, o, fileName);
        setPaths.insert(o.path);
    }
    const Context ctx(fileName, text, setPaths);
    ObjectReader root(ctx, doc, "");
    Scene scene;
    if (const json* v = root.find("image")) scene.image = readImage(ObjectReader(ctx, *v, "image"));
    bool fit = false;
    if (const json* v = root.find("camera")) scene.camera = readCamera(ObjectReader(ctx, *v, "camera"), fit);
    if (const json* v = root.find("render")) scene.render = readRender(ObjectReader(ctx, *v, "render"));
    if (const std::string problem = supersampleProblem(scene); !problem.empty())  // the samples' image must fit a render too
        ctx.fail("render.supersample", problem);
    scene.ambient = root.color("ambient", scene.ambient);

    MaterialTable table;
    if (const json* v = root.find("materials")) {
        if (!v->is_object()) ctx.fail("materials", trf("expected an object of named materials, got {}", describeJson(*v)));
        // A material's "base" may name another scene material: read those first, so the order of
        // the keys does not matter. Each chain of bases is walked without recursion to the first
        // material already read (or a preset), then read back to front; a cycle is refused, and
        // so is a material more than kMaxBaseChain deep.
        std::unordered_set<std::string> inChain;
        std::vector<std::string> chain;
        for (auto it = v->begin(); it != v->end(); ++it) {
            chain.clear();
            inChain.clear();
            for (std::string name = it.key(); !table.contains(name);) {
                if (inChain.count(name)) ctx.fail(joinPath(joinPath("materials", name), "base"), tr("materials form a cycle through \"base\""));
                inChain.insert(name);
                chain.push_back(name);
                const json& m = (*v)[name];
                if (!(m.is_object() && m.contains("base") && m["base"].is_string() && v->contains(m["base"].get<std::string>())))
                    break;
                name = m["base"].get<std::string>();
            }
            for (auto n = chain.rbegin(); n != chain.rend(); ++n) {
                const json& m = (*v)[*n];
                const std::size_t depth =
                    1 + (m.is_object() && m.contains("base") && m["base"].is_string() ? table.depthOf(m["base"].get<std::string>()) : 0);
                if (depth > kMaxBaseChain)
                    ctx.fail(joinPath(joinPath("materials", *n), "base"),
                             trf("a chain of more than {} materials through \"base\"", kMaxBaseChain));
                table.add(*n, readMaterial(ObjectReader(ctx, m, joinPath("materials", *n)), table), depth);
            }
        }
    }
    if (const json* v = root.find("lights")) {
        if (!v->is_array()) ctx.fail("lights", trf("expected an array of lights, got {}", describeJson(*v)));
        std::size_t points = 0;
        for (std::size_t i = 0; i < v->size(); ++i) {
            const std::string where = joinPath("lights", std::to_string(i));
            scene.lights.push_back(readLight(ObjectReader(ctx, (*v)[i], where)));
            const auto* a = std::get_if<AreaLight>(&scene.lights.back());
            points += a ? static_cast<std::size_t>(a->samplesU) * static_cast<std::size_t>(a->samplesV) : 1;
            if (points > kMaxPointLights)
                ctx.fail(where, trf("the lights so far are {} point lights (an area light counts as its samples); the "
                                            "limit is {}",
                                            points, kMaxPointLights));
        }
    }
    if (const json* v = root.find("objects")) {
        if (!v->is_array()) ctx.fail("objects", trf("expected an array of objects, got {}", describeJson(*v)));
        for (std::size_t i = 0; i < v->size(); ++i)
            readObject(ObjectReader(ctx, (*v)[i], joinPath("objects", std::to_string(i))), i, table, baseDir, scene.render,
                       cache, scene.objects, scene.notes, scene.modelWarnings);
    }
    root.finish();
    std::size_t triangles = 0;
    for (const Object& o : scene.objects) triangles += o.mesh.triangleCount();
    if (triangles > kMaxSceneTriangles)
        ctx.fail("objects", trf("the objects are {} triangles; the limit for a scene is {}", triangles, kMaxSceneTriangles));
    // Every position the renderers compute stays within the limit of a scene's numbers: an
    // object whose transform takes it past ±1e9 is refused, and so is a framing camera that
    // would have to stand farther (a narrow field of view on a thin image).
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        const Bounds b = objectBounds(o);
        const Vec3 far = glm::max(glm::abs(b.lo), glm::abs(b.hi));
        const float reach = b.empty() ? 0.0f : std::max({far.x, far.y, far.z});
        if (!(reach <= kMaxSceneMagnitude))
            ctx.fail(joinPath("objects", std::to_string(o.source)),
                     trf("this object reaches {:g} from the origin, past the ±{:g} a scene's positions may take (its size and transform)",
                         reach, kMaxSceneMagnitude));
    }
    scene.cameraFit = fit;
    if (fit) {
        frameObjects(scene);
        checkFramedCamera(scene, [&](const std::string& message) { ctx.fail("camera.fit", message); });
    }
    return scene;
}

namespace {

nlohmann::ordered_json vec(Vec3 v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); }

nlohmann::ordered_json lightJson(const Light& light) {
    nlohmann::ordered_json j;
    const auto color = [&](const LightColor& c) {
        j["ia"] = vec(c.ia);
        j["id"] = vec(c.id);
        j["is"] = vec(c.is);
    };
    const auto att = [&](const Attenuation& a) { j["attenuation"] = {a.a, a.b, a.c}; };
    std::visit(
        [&](const auto& l) {
            using T = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<T, PointLight>) {
                j["type"] = "point";
                j["position"] = vec(l.position);
                color(l.color);
                att(l.attenuation);
            } else if constexpr (std::is_same_v<T, DirectionalLight>) {
                j["type"] = "directional";
                j["direction"] = vec(l.direction);
                color(l.color);
            } else if constexpr (std::is_same_v<T, SpotLight>) {
                j["type"] = "spot";
                j["position"] = vec(l.position);
                j["direction"] = vec(l.direction);
                j["cutoff"] = l.cutoff;
                j["exponent"] = l.exponent;
                color(l.color);
                att(l.attenuation);
            } else if constexpr (std::is_same_v<T, AreaLight>) {
                j["type"] = "area";
                j["position"] = vec(l.position);
                j["edge_u"] = vec(l.edgeU);
                j["edge_v"] = vec(l.edgeV);
                j["samples"] = {l.samplesU, l.samplesV};
                color(l.color);
                att(l.attenuation);
                j["visible"] = l.visible;
                j["cosine"] = l.cosine;
            } else {
                static_assert(sizeof(T) == 0, "lightJson: a light type without its keys");
            }
            j["shadows"] = l.shadows;
        },
        light);
    return j;
}

// The key light of a model that brings none: white, at the intensity that keeps each part's
// lit colour below 1 where N·L and the specular term reach 1 — Ke + Ka·A + I·(Kd + Ks) ≤ 0.95
// on every channel, A the global ambient — so that the default view shows the materials, not
// the clipping the warnings pass exists to catch (a base-colour texture only scales Kd down).
// A part that glows by itself (Ke + Ka·A above 0.75) is left out: no light keeps it below 1.
float keyLightIntensity(const Model& model, Rgb ambient) {
    float intensity = 1.0f;
    for (const ModelPart& part : model.parts) {
        const Material m = part.material.value_or(defaultMaterial());
        for (int c = 0; c < 3; ++c) {
            const float base = m.ke[c] + m.ka[c] * ambient[c], gain = m.kd[c] + m.ks[c];
            if (base <= 0.75f && gain > 0.0f) intensity = std::min(intensity, (0.95f - base) / gain);
        }
    }
    return std::max(intensity, 0.2f);
}

// The way the key light travels: into the scene from over the viewer's right shoulder, unless
// no face of the model faces that light (a lone polygon wound the other way), then mirrored
// across the plane of the faces' mean normal, so that it lights the side they face.
Vec3 keyLightDirection(const Model& model) {
    const Vec3 travel = glm::normalize(Vec3(-0.4f, -0.5f, -1.0f));
    Vec3 mean(0.0f);
    for (const ModelPart& part : model.parts) {
        const Mesh& m = part.mesh;
        for (std::size_t f = 0; f < m.faceCount(); ++f) {
            Vec3 area(0.0f);  // Newell's
            for (std::uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) {
                const std::uint32_t next = c + 1 < m.faceStart[f + 1] ? c + 1 : m.faceStart[f];
                area += glm::cross(m.positions[m.corners[c]], m.positions[m.corners[next]]);
            }
            if (glm::dot(area, -travel) > 0.0f) return travel;
            mean += area;
        }
    }
    const float len = glm::length(mean);
    if (!(len > 0.0f)) return travel;
    const Vec3 n = mean / len;
    return glm::normalize(travel - 2.0f * glm::dot(travel, n) * n);
}

}  // namespace

void checkFramedCamera(const Scene& scene, const std::function<void(const std::string&)>& fail) {
    const Camera& c = scene.camera;
    // Objects small for their distance from the origin: floats place the eye in steps too coarse
    // to tell it from the target (3.5e8 is a multiple of 32 in float), and the view has no direction.
    const float from = std::max({std::abs(c.target.x), std::abs(c.target.y), std::abs(c.target.z)});
    const float apart = glm::length(c.target - c.eye);
    if (!(apart > 1e-4f * from))
        fail(trf("the objects are {:g} from the origin, and too small for floats to frame there (the eye would stand {:g} from "
                 "the target, which floats place in steps of {:g}): move them nearer the origin",
                 from, apart, from * std::numeric_limits<float>::epsilon()));
    const float reach = std::max({std::abs(c.eye.x), std::abs(c.eye.y), std::abs(c.eye.z), c.farPlane});
    if (!(reach <= kMaxSceneMagnitude))
        fail(trf("to frame the objects in a {}×{} image at fov_y {:g}°, the eye would stand {:g} away, past the ±{:g} a scene's "
                 "positions may take: widen fov_y or the image",
                 scene.image.width, scene.image.height, c.fovY, reach, kMaxSceneMagnitude));
}

ModelScene modelScene(const std::string& path, ShapeCache* cache) {
    const std::filesystem::path p(path);
    Model model = loadModel(path);
    ModelScene out;
    for (const auto& n : model.notes) out.notes.push_back(fmt::format("{}: {}", p.filename().string(), n));
    nlohmann::ordered_json doc;
    const std::string name = p.filename().string();
    if (!model.cameras.empty()) {
        const ModelCamera& mc = model.cameras.front();
        Camera c = mc.camera;
        if (c.farPlane <= c.nearPlane) {  // glTF's infinite projection: as far as the model reaches
            float reach = 0.0f;
            for (const auto& part : model.parts)
                for (const Vec3& q : part.mesh.positions) reach = std::max(reach, glm::length(q - c.eye));
            c.farPlane = std::max(1.05f * reach, 2.0f * c.nearPlane);
        }
        if (mc.aspect > 0.0f) {
            const int width = std::clamp(static_cast<int>(std::lround(480.0f * mc.aspect)), 1, kMaxImageSide);
            doc["image"] = {{"width", width}, {"height", 480}};
        }
        doc["camera"] = {{"eye", vec(c.eye)}, {"target", vec(c.target)}, {"up", vec(c.up)},
                         {"fov_y", c.fovY},   {"near", c.nearPlane},     {"far", c.farPlane}};
        const std::string camera = mc.name.empty() ? "0" : "\"" + mc.name + "\"";
        out.notes.push_back(model.cameras.size() > 1 ? trf("{}: the view of its camera {} (of {})", name, camera, model.cameras.size())
                                                     : trf("{}: the view of its camera {}", name, camera));
    } else {
        // Looking down −z from a little above, framing the model.
        doc["camera"] = {{"eye", {0.0, 0.25, 1.0}}, {"target", {0.0, 0.0, 0.0}}, {"fit", true}};
        out.notes.push_back(trf("{}: no camera in the file: one that frames the model (\"camera\": {{\"fit\": true}})", name));
    }
    nlohmann::ordered_json lights = nlohmann::ordered_json::array();
    for (const Light& l : model.lights) lights.push_back(lightJson(l));
    if (lights.empty()) {
        // A key light over the viewer's right shoulder, travelling into the scene, as bright as
        // the materials take.
        const double i = std::round(100.0 * keyLightIntensity(model, Scene{}.ambient)) / 100.0;
        const Vec3 d = keyLightDirection(model);
        const bool mirrored = d != glm::normalize(Vec3(-0.4f, -0.5f, -1.0f));
        const auto rounded = [](float v) { return std::round(1000.0 * v) / 1000.0; };
        const nlohmann::ordered_json direction = mirrored ? nlohmann::ordered_json{rounded(d.x), rounded(d.y), rounded(d.z)}
                                                          : nlohmann::ordered_json{-0.4, -0.5, -1.0};
        lights.push_back({{"type", "directional"}, {"direction", direction}, {"ia", {0.0, 0.0, 0.0}},
                          {"id", {i, i, i}}, {"is", {i, i, i}}});
        if (mirrored)
            out.notes.push_back(trf("{}: no lights in the file: a white directional light of intensity {} (Id = Is) on the side its faces "
                                    "face, travelling along {}", name, i, direction.dump()));
        else
            out.notes.push_back(i == 1.0 ? trf("{}: no lights in the file: a white directional light from over the viewer's right shoulder", name)
                                     : trf("{}: no lights in the file: a white directional light from over the viewer's right shoulder, "
                                           "of intensity {} (Id = Is), the most its materials take without passing 1", name, i));
    } else {
        out.notes.push_back(trnf("{}: its {} light (KHR_lights_punctual; docs/models.md gives the mapping)",
                                 "{}: its {} lights (KHR_lights_punctual; docs/models.md gives the mapping)", lights.size(), name,
                                 lights.size()));
    }
    doc["lights"] = lights;
    // Texels are decoded to linear light; written out linearly (GL's default framebuffer, the
    // chapter's) an image texture would look darker than its file. A textured model is shown
    // sRGB-encoded, as model viewers show it.
    if (std::any_of(model.parts.begin(), model.parts.end(), [](const ModelPart& part) { return part.texture != nullptr; })) {
        doc["render"] = {{"encoding", "srgb"}};
        out.notes.push_back(trf("{}: textured: the output is sRGB-encoded (render.encoding \"srgb\"; texels are "
                                        "linear light, docs/textures.md)", name));
    }
    nlohmann::ordered_json object = {{"shape", "mesh"}, {"file", name}};
    doc["objects"] = nlohmann::ordered_json::array({object});
    if (cache) {
        cache->beginRead();
        const std::string baseDir = p.has_parent_path() ? p.parent_path().string() : ".";
        cache->insert(fileCacheKey("mesh", (std::filesystem::path(baseDir) / name).string()), std::move(model.parts),
                      std::move(model.warnings));
    }
    out.text = doc.dump(2);
    return out;
}

std::string locateInSceneFile(const std::string& file, std::span<const SceneOverride> overrides, const std::vector<std::string>& paths,
                              std::string* chosen) {
    const std::string first = paths.empty() ? std::string() : paths.front();
    if (chosen) *chosen = first;
    if (isModelFile(file)) return file;
    std::ifstream in(file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    if (!in || !json::accept(text)) return file;
    std::set<std::string> setPaths;
    for (const auto& o : overrides) setPaths.insert(o.path);
    try {
        const Context ctx(file, text, setPaths);
        for (const std::string& p : paths)
            if (ctx.gives(p)) {
                if (chosen) *chosen = p;
                return ctx.where(p, false);
            }
        return ctx.where(first, false);
    } catch (const InputError&) {
        return file;
    }
}

Scene loadSceneFile(const std::string& path, std::span<const SceneOverride> overrides) {
    namespace fs = std::filesystem;
    if (isModelFile(path)) {
        ShapeCache cache;
        const ModelScene ms = modelScene(path, &cache);
        const fs::path p(path);
        Scene scene = parseScene(ms.text, path, p.has_parent_path() ? p.parent_path().string() : ".", overrides, &cache);
        scene.notes.insert(scene.notes.begin(), ms.notes.begin(), ms.notes.end());
        return scene;
    }
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) throw InputError(trf("{}: is a directory, not a scene file", path));
    if (fs::exists(st) && !fs::is_regular_file(st))
        throw InputError(trf("{}: is not a regular file (a device or a FIFO?); a scene is read from a file", path));
    if (fs::exists(st) && fs::file_size(path, ec) > kMaxSceneFileBytes)
        throw InputError(trf("{}: {} bytes is larger than a scene file may be ({} MiB)", path, fs::file_size(path, ec),
                                     kMaxSceneFileBytes >> 20));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(trf("{}: cannot open the scene file: {}", path, systemError(errno)));
    std::stringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(trf("{}: cannot read the scene file", path));
    const std::filesystem::path p(path);
    return parseScene(ss.str(), path, p.has_parent_path() ? p.parent_path().string() : ".", overrides);
}

}  // namespace shadelab
