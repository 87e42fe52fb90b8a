// glTF 2.0's schema and its cross-references, as they bear on drawing the file: each property
// the format defines is checked for its JSON type, its range and its references; what fails is
// refused, repaired with a warning or noted (gltf_validate.h says which; docs/models.md lists
// every class). Properties only animation uses are checked for their type alone.
#include "io/gltf_validate.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <shadelab/error.h>

#include "io/json_reader.h"
#include <shadelab/i18n_format.h>

namespace shadelab::detail {

namespace {

using json = nlohmann::json;

// A JSON pointer (RFC 6901) as it is built, segment by segment.
class Pointer {
public:
    Pointer operator/(std::string_view key) const {
        Pointer p = *this;
        p.parts_.emplace_back(key);
        return p;
    }
    Pointer operator/(std::size_t i) const { return *this / std::string_view(std::to_string(i)); }
    // "materials/0/normalTexture/scale" (a '~' written "~0" and a '/' "~1").
    std::string text() const {
        std::string s;
        for (const std::string& part : parts_) {
            if (!s.empty()) s += '/';
            for (const char c : part) s += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
        }
        return s;
    }
    // The same place as locateJson names it ("materials.0.normalTexture.scale").
    std::string dotted() const {
        std::string s;
        for (const std::string& part : parts_) s += (s.empty() ? "" : ".") + part;
        return s;
    }

private:
    std::vector<std::string> parts_;
};

// The bytes of one element of an accessor: components × size, each column of a matrix of
// bytes or shorts padded to 4 bytes.
std::size_t componentBytes(std::int64_t componentType) {
    switch (componentType) {
        case 5120: case 5121: return 1;
        case 5122: case 5123: return 2;
        default: return 4;
    }
}
int componentCount(const std::string& type) {
    if (type == "SCALAR") return 1;
    if (type == "VEC2") return 2;
    if (type == "VEC3") return 3;
    if (type == "VEC4" || type == "MAT2") return 4;
    if (type == "MAT3") return 9;
    return 16;
}
std::size_t elementBytes(std::int64_t componentType, const std::string& type) {
    const std::size_t c = componentBytes(componentType);
    if (type == "MAT2" && c == 1) return 8;
    if (type == "MAT3" && c < 4) return 12 * c;
    return c * static_cast<std::size_t>(componentCount(type));
}

// The extensions whose properties shadelab reads.
bool readExtension(std::string_view name) {
    return name == "KHR_lights_punctual" || name == "KHR_materials_emissive_strength" || name == "KHR_texture_transform";
}

class Validator {
public:
    Validator(const json& root, const std::string& text, const std::string& file, bool binary)
        : root_(root), text_(text), file_(file), binary_(binary) {}

    GltfFindings run() {
        const Pointer top;
        object(root_, top);
        known(root_, top, {"asset", "scene", "scenes", "nodes", "meshes", "accessors", "bufferViews", "buffers", "materials", "textures",
                           "images", "samplers", "cameras", "skins", "animations", "extensionsUsed", "extensionsRequired"});
        // The collections first: every index is checked against their sizes.
        for (const char* c : {"scenes", "nodes", "meshes", "accessors", "bufferViews", "buffers", "materials", "textures", "images",
                              "samplers", "cameras", "skins", "animations"})
            if (const json* v = member(root_, c)) {
                array(*v, top / c);
                for (std::size_t i = 0; i < v->size(); ++i) object((*v)[i], top / c / i);
            }
        asset();
        extensionLists();
        if (const json* ext = member(root_, "extensions")) rootExtensions(*ext, top / "extensions");
        if (const json* s = member(root_, "scene")) index(*s, top / "scene", "scenes");
        each("scenes", [&](const json& s, const Pointer& at) {
            known(s, at, {"nodes", "name"});
            if (const json* n = member(s, "nodes")) indexList(*n, at / "nodes", "nodes");
            name(s, at);
        });
        each("nodes", [&](const json& n, const Pointer& at) { node(n, at); });
        each("meshes", [&](const json& m, const Pointer& at) { mesh(m, at); });
        each("accessors", [&](const json& a, const Pointer& at) { accessor(a, at); });
        each("bufferViews", [&](const json& v, const Pointer& at) { bufferView(v, at); });
        each("buffers", [&](const json& b, const Pointer& at) {
            known(b, at, {"uri", "byteLength", "name"});
            if (const json* u = member(b, "uri")) string(*u, at / "uri");
            integer(required(b, at, "byteLength"), at / "byteLength", 1);
            name(b, at);
        });
        each("materials", [&](const json& m, const Pointer& at) { material(m, at); });
        each("textures", [&](const json& t, const Pointer& at) {
            known(t, at, {"sampler", "source", "name"});
            if (const json* s = member(t, "sampler")) index(*s, at / "sampler", "samplers");
            if (const json* s = member(t, "source")) index(*s, at / "source", "images");
            name(t, at);
        });
        each("images", [&](const json& i, const Pointer& at) { image(i, at); });
        each("samplers", [&](const json& s, const Pointer& at) {
            known(s, at, {"magFilter", "minFilter", "wrapS", "wrapT", "name"});
            if (const json* f = member(s, "magFilter")) oneOf(*f, at / "magFilter", {9728, 9729});
            if (const json* f = member(s, "minFilter")) oneOf(*f, at / "minFilter", {9728, 9729, 9984, 9985, 9986, 9987});
            if (const json* w = member(s, "wrapS")) oneOf(*w, at / "wrapS", {33071, 33648, 10497});
            if (const json* w = member(s, "wrapT")) oneOf(*w, at / "wrapT", {33071, 33648, 10497});
            name(s, at);
        });
        each("cameras", [&](const json& c, const Pointer& at) { camera(c, at); });
        each("skins", [&](const json& s, const Pointer& at) {
            known(s, at, {"inverseBindMatrices", "skeleton", "joints", "name"});
            if (const json* a = member(s, "inverseBindMatrices")) index(*a, at / "inverseBindMatrices", "accessors");
            if (const json* k = member(s, "skeleton")) index(*k, at / "skeleton", "nodes");
            indexList(required(s, at, "joints"), at / "joints", "nodes");
            name(s, at);
        });
        each("animations", [&](const json& a, const Pointer& at) {
            known(a, at, {"channels", "samplers", "name"});
            array(required(a, at, "channels"), at / "channels");
            array(required(a, at, "samplers"), at / "samplers");
            name(a, at);
        });
        if (const json* a = member(root_, "animations"); a && !a->empty())
            note(Pointer() / "animations", tr("not played: the model is drawn as its nodes stand"));
        return finish();
    }

private:
    // --- what becomes of a violation ------------------------------------------------------

    [[noreturn]] void fail(const Pointer& at, const std::string& what) const {
        std::string where = file_;
        if (!binary_) {
            try {
                where = LocatedJson(file_, text_).where(at.dotted());
            } catch (const InputError&) {
            }
        }
        const std::string p = at.text();
        throw InputError(fmt::format("{}: {}{}", where, p.empty() ? std::string() : p + ": ", what));
    }
    void warn(const Pointer& at, const std::string& what) { findings_.warnings.push_back(fmt::format("{}: {}", at.text(), what)); }
    // One note per kind of thing not drawn, at its first place, with how many more there are.
    void note(const Pointer& at, const std::string& what) {
        auto [it, fresh] = notes_.try_emplace(what, at.text(), 0);
        ++it->second.second;
        if (fresh) noteOrder_.push_back(what);
    }
    GltfFindings finish() {
        for (const std::string& what : noteOrder_) {
            const auto& [first, count] = notes_.at(what);
            findings_.notes.push_back(count == 1 ? fmt::format("{}: {}", first, what)
                                                 : trnf("{}: {} (and {} more place like it)", "{}: {} (and {} more places like it)",
                                                        count - 1, first, what, count - 1));
        }
        if (unknownCount_ > 0)
            findings_.notes.push_back(trnf("{}: not a property of glTF 2.0; not read", "{} (and {} more): not properties of glTF 2.0; not read",
                                           unknownCount_, firstUnknown_, unknownCount_ - 1));
        return std::move(findings_);
    }

    // --- JSON types -------------------------------------------------------------------------

    [[noreturn]] void expected(const Pointer& at, const std::string& what, const json& got) const {
        fail(at, trf("expected {}, got {}", what, describeJson(got)));
    }
    static const json* member(const json& o, const char* key) {
        const auto it = o.find(key);
        return it == o.end() ? nullptr : &*it;
    }
    const json& required(const json& o, const Pointer& at, const char* key) const {
        if (const json* v = member(o, key)) return *v;
        fail(at, trf("the required property '{}' is missing", key));
    }
    void object(const json& j, const Pointer& at) const {
        if (!j.is_object()) expected(at, tr("an object"), j);
    }
    void array(const json& j, const Pointer& at, bool nonEmpty = false) const {
        if (!j.is_array()) expected(at, tr("an array"), j);
        if (nonEmpty && j.empty()) fail(at, tr("expected an array of at least one element, got an empty one"));
    }
    void string(const json& j, const Pointer& at) const {
        if (!j.is_string()) expected(at, tr("a string"), j);
    }
    void boolean(const json& j, const Pointer& at) const {
        if (!j.is_boolean()) expected(at, tr("true or false"), j);
    }
    double number(const json& j, const Pointer& at) const {
        if (!j.is_number()) expected(at, tr("a number"), j);
        return j.get<double>();
    }
    // An integer (1.0 counts: JSON has one kind of number) of at least `min`.
    std::int64_t integer(const json& j, const Pointer& at, std::int64_t min) const {
        const bool whole = j.is_number_integer() || j.is_number_unsigned() ||
                           (j.is_number_float() && std::floor(j.get<double>()) == j.get<double>() && std::abs(j.get<double>()) < 9e15);
        if (!whole || (j.is_number_unsigned() && j.get<std::uint64_t>() > 9000000000000000000ull))
            expected(at, min == 0 ? tr("an integer of at least 0") : trf("an integer of at least {}", min), j);
        const std::int64_t v = j.is_number_float() ? static_cast<std::int64_t>(j.get<double>()) : j.get<std::int64_t>();
        if (v < min) expected(at, min == 0 ? tr("an integer of at least 0") : trf("an integer of at least {}", min), j);
        return v;
    }
    std::size_t count(const char* collection) const {
        const json* c = member(root_, collection);
        return c ? c->size() : 0;
    }
    // An index into a top-level collection (or into `size` elements named `collection`).
    std::size_t index(const json& j, const Pointer& at, const char* collection, std::optional<std::size_t> size = {}) const {
        const std::size_t n = size ? *size : count(collection);
        const bool whole = j.is_number_integer() || j.is_number_unsigned();
        if (!whole || j.get<std::int64_t>() < 0 || static_cast<std::uint64_t>(j.get<std::int64_t>()) >= n)
            expected(at, n == 0 ? trf("an index of {} (the file has none)", collection) : trf("an index of {} (0 to {})", collection, n - 1), j);
        return static_cast<std::size_t>(j.get<std::int64_t>());
    }
    void indexList(const json& j, const Pointer& at, const char* collection) const {
        array(j, at);
        std::set<std::size_t> seen;
        for (std::size_t i = 0; i < j.size(); ++i)
            if (!seen.insert(index(j[i], at / i, collection)).second) fail(at / i, trf("{} is listed twice", j[i].dump()));
    }
    void numbers(const json& j, const Pointer& at, std::size_t n) const {
        if (!j.is_array() || j.size() != n) expected(at, trf("an array of {} numbers", n), j);
        for (std::size_t i = 0; i < n; ++i) number(j[i], at / i);
    }
    template <class T>
    void oneOf(const json& j, const Pointer& at, std::initializer_list<T> values) const {
        std::string list;
        for (const T& v : values) list += fmt::format("{}{}", list.empty() ? "" : ", ", v);
        bool ok = false;
        if constexpr (std::is_same_v<T, const char*>) {
            if (j.is_string())
                for (const char* v : values) ok = ok || j.get<std::string>() == v;
        } else {
            if (j.is_number_integer() || j.is_number_unsigned())
                for (const T v : values) ok = ok || j.get<std::int64_t>() == v;
        }
        if (!ok) expected(at, trf("one of {}", list), j);
    }
    // A number that should lie in [lo, hi]: a warning with the value used when it does not.
    void inRange(const json& j, const Pointer& at, double lo, double hi) {
        const double v = number(j, at);
        if (v < lo || v > hi)
            warn(at, trf("{} is outside [{}, {}]: {} is used", j.dump(), lo, hi, v < lo ? lo : hi));
    }
    void colour(const json& j, const Pointer& at, std::size_t n) {
        numbers(j, at, n);
        for (std::size_t i = 0; i < n; ++i) inRange(j[i], at / i, 0.0, 1.0);
    }
    void name(const json& o, const Pointer& at) const {
        if (const json* n = member(o, "name")) string(*n, at / "name");
    }
    // The properties of an object that glTF does not define (besides extensions and extras,
    // checked here): noted, not read.
    void known(const json& o, const Pointer& at, std::initializer_list<const char*> keys, std::initializer_list<const char*> more = {}) {
        for (const auto& [key, value] : o.items()) {
            if (key == "extras") continue;
            if (key == "extensions") {
                object(value, at / key);
                for (const auto& [ext, body] : value.items()) object(body, at / key / ext);
                continue;
            }
            bool ok = false;
            for (const char* k : keys) ok = ok || key == k;
            for (const char* k : more) ok = ok || key == k;
            if (!ok && unknownCount_++ == 0) firstUnknown_ = (at / key).text();
        }
    }
    template <class F>
    void each(const char* collection, F&& f) {
        if (const json* c = member(root_, collection))
            for (std::size_t i = 0; i < c->size(); ++i) f((*c)[i], Pointer() / collection / i);
    }

    // --- the properties -----------------------------------------------------------------------

    void asset() {
        const Pointer at = Pointer() / "asset";
        const json& a = required(root_, Pointer(), "asset");
        object(a, at);
        known(a, at, {"copyright", "generator", "version", "minVersion"});
        for (const char* k : {"copyright", "generator", "minVersion"})
            if (const json* v = member(a, k)) string(*v, at / k);
        const json& v = required(a, at, "version");
        string(v, at / "version");
        if (v.get<std::string>().rfind("2.", 0) != 0)
            fail(at / "version", trf("glTF {}: shadelab reads glTF 2.0", v.get<std::string>()));
    }

    void extensionLists() {
        std::set<std::string> used;
        for (const char* k : {"extensionsUsed", "extensionsRequired"})
            if (const json* l = member(root_, k)) {
                array(*l, Pointer() / k);
                for (std::size_t i = 0; i < l->size(); ++i) {
                    string((*l)[i], Pointer() / k / i);
                    if (std::string_view(k) == "extensionsUsed") used.insert((*l)[i].get<std::string>());
                }
            }
        if (const json* l = member(root_, "extensionsRequired"))
            for (std::size_t i = 0; i < l->size(); ++i)
                if (const std::string e = (*l)[i].get<std::string>(); e != "KHR_lights_punctual" && e != "KHR_materials_emissive_strength")
                    fail(Pointer() / "extensionsRequired" / i, trf("the file requires extension {}, which shadelab does not read", e));
        if (const json* l = member(root_, "extensionsUsed"))
            for (std::size_t i = 0; i < l->size(); ++i)
                if (!readExtension((*l)[i].get<std::string>()))
                    note(Pointer() / "extensionsUsed" / i, trf("{} is not read", (*l)[i].get<std::string>()));
    }

    void rootExtensions(const json& ext, const Pointer& at) {
        const json* lp = ext.is_object() ? member(ext, "KHR_lights_punctual") : nullptr;
        if (!lp || !lp->is_object()) return;  // the type is checked by known()
        const Pointer l = at / "KHR_lights_punctual";
        known(*lp, l, {"lights"});
        if (const json* lights = member(*lp, "lights")) {
            array(*lights, l / "lights");
            lightCount_ = lights->size();
            for (std::size_t i = 0; i < lights->size(); ++i) light((*lights)[i], l / "lights" / i);
        }
    }

    void light(const json& j, const Pointer& at) {
        object(j, at);
        known(j, at, {"color", "intensity", "spot", "type", "range", "name"});
        const json& type = required(j, at, "type");
        oneOf(type, at / "type", {"directional", "point", "spot"});
        if (const json* c = member(j, "color")) colour(*c, at / "color", 3);
        if (const json* i = member(j, "intensity")) inRange(*i, at / "intensity", 0.0, 1e9);
        if (const json* r = member(j, "range"))
            if (number(*r, at / "range") <= 0.0) warn(at / "range", trf("{} is not positive: no range is used", r->dump()));
        name(j, at);
        const json* spot = member(j, "spot");
        if (type == "spot" && !spot) fail(at, tr("the required property 'spot' is missing (the light's type is spot)"));
        if (!spot) return;
        object(*spot, at / "spot");
        known(*spot, at / "spot", {"innerConeAngle", "outerConeAngle"});
        const double half = std::numbers::pi / 2;
        double outer = std::numbers::pi / 4;
        if (const json* o = member(*spot, "outerConeAngle")) {
            outer = number(*o, at / "spot" / "outerConeAngle");
            if (outer <= 0.0 || outer > half) inRange(*o, at / "spot" / "outerConeAngle", 0.0, half);
        }
        if (const json* i = member(*spot, "innerConeAngle")) {
            const double inner = number(*i, at / "spot" / "innerConeAngle");
            if (inner < 0.0 || inner >= outer) inRange(*i, at / "spot" / "innerConeAngle", 0.0, std::clamp(outer, 0.0, half));
        }
    }

    void node(const json& n, const Pointer& at) {
        known(n, at, {"camera", "children", "skin", "matrix", "mesh", "rotation", "scale", "translation", "weights", "name"});
        if (const json* c = member(n, "camera")) index(*c, at / "camera", "cameras");
        if (const json* c = member(n, "children")) indexList(*c, at / "children", "nodes");
        if (const json* m = member(n, "mesh")) index(*m, at / "mesh", "meshes");
        if (const json* s = member(n, "skin")) {
            index(*s, at / "skin", "skins");
            note(at / "skin", tr("skinning is not applied: the mesh is drawn in its bind pose"));
        }
        if (const json* w = member(n, "weights")) {
            array(*w, at / "weights");
            for (std::size_t i = 0; i < w->size(); ++i) number((*w)[i], at / "weights" / i);
        }
        for (const char* k : {"scale", "translation"})
            if (const json* v = member(n, k)) numbers(*v, at / k, 3);
        if (const json* r = member(n, "rotation")) {
            numbers(*r, at / "rotation", 4);
            double len = 0.0;
            for (std::size_t i = 0; i < 4; ++i) len += (*r)[i].get<double>() * (*r)[i].get<double>();
            len = std::sqrt(len);
            if (!(len > 1e-12)) fail(at / "rotation", tr("a quaternion of length 0 is no rotation"));
            if (std::abs(len - 1.0) > 1e-3) warn(at / "rotation", trf("not a unit quaternion (its length is {:.6g}): it is normalised", len));
        }
        if (const json* m = member(n, "matrix")) {
            numbers(*m, at / "matrix", 16);
            for (const char* k : {"translation", "rotation", "scale"})
                if (member(n, k)) warn(at / k, tr("the node has a matrix too, which is used: translation, rotation and scale are not"));
        }
        name(n, at);
        if (const json* ext = member(n, "extensions"))
            if (const json* lp = ext->is_object() ? member(*ext, "KHR_lights_punctual") : nullptr; lp && lp->is_object()) {
                const Pointer l = at / "extensions" / "KHR_lights_punctual";
                known(*lp, l, {"light"});
                index(required(*lp, l, "light"), l / "light", "lights", lightCount_);
            }
    }

    // A primitive's vertex attribute: its accessor, of the types glTF allows for its semantic.
    std::size_t attribute(const std::string& semantic, const json& j, const Pointer& at) {
        const std::size_t a = index(j, at, "accessors");
        const json& acc = root_["accessors"][a];
        const json* ct = member(acc, "componentType");
        const json* type = member(acc, "type");
        if (!ct || !type || !ct->is_number_integer() || !type->is_string()) return a;  // the accessor's own check says what is missing
        const std::int64_t c = ct->get<std::int64_t>();
        const std::string t = type->get<std::string>();
        const bool normalized = member(acc, "normalized") && acc["normalized"].is_boolean() && acc["normalized"].get<bool>();
        const Pointer ap = Pointer() / "accessors" / a;
        if ((semantic == "POSITION" || semantic == "NORMAL") && (t != "VEC3" || c != 5126))
            fail(ap, trf("{} (used as {} by {}) must be float VEC3, not {} {}", ap.text(), semantic, at.text(), c, t));
        if (semantic.rfind("TEXCOORD_", 0) == 0 && (t != "VEC2" || !(c == 5126 || ((c == 5121 || c == 5123) && normalized))))
            fail(ap, trf("{} (used as {} by {}) must be VEC2 of floats or of normalized unsigned bytes or shorts", ap.text(), semantic,
                         at.text()));
        return a;
    }

    std::int64_t accessorCount(std::size_t a) const {
        const json* c = member(root_["accessors"][a], "count");
        return c && c->is_number_integer() ? c->get<std::int64_t>() : 0;
    }

    void mesh(const json& m, const Pointer& at) {
        known(m, at, {"primitives", "weights", "name"});
        name(m, at);
        if (const json* w = member(m, "weights")) {
            array(*w, at / "weights");
            for (std::size_t i = 0; i < w->size(); ++i) number((*w)[i], at / "weights" / i);
        }
        const json& prims = required(m, at, "primitives");
        array(prims, at / "primitives", true);
        for (std::size_t pi = 0; pi < prims.size(); ++pi) {
            const Pointer p = at / "primitives" / pi;
            const json& prim = prims[pi];
            object(prim, p);
            known(prim, p, {"attributes", "indices", "material", "mode", "targets"});
            const json& attrs = required(prim, p, "attributes");
            object(attrs, p / "attributes");
            std::optional<std::int64_t> vertices;
            std::string first;
            for (const auto& [semantic, value] : attrs.items()) {
                const std::size_t a = attribute(semantic, value, p / "attributes" / semantic);
                const std::int64_t n = accessorCount(a);
                if (vertices && n != *vertices)
                    fail(p / "attributes" / semantic,
                         trf("accessor {} has {} elements, but {} has {}: a primitive's attributes have one element per vertex", a, n,
                             first, *vertices));
                if (!vertices) first = semantic;
                vertices = n;
            }
            std::int64_t mode = 4;
            if (const json* md = member(prim, "mode")) {
                oneOf(*md, p / "mode", {0, 1, 2, 3, 4, 5, 6});
                mode = md->get<std::int64_t>();
            }
            if (const json* mt = member(prim, "material")) index(*mt, p / "material", "materials");
            if (const json* t = member(prim, "targets")) {
                array(*t, p / "targets");
                if (!t->empty()) note(p / "targets", tr("morph targets are not applied"));
            }
            std::optional<std::int64_t> corners = member(attrs, "POSITION") ? vertices : std::nullopt;
            if (const json* ix = member(prim, "indices")) {
                const std::size_t a = index(*ix, p / "indices", "accessors");
                const json& acc = root_["accessors"][a];
                const json* ct = member(acc, "componentType");
                const json* type = member(acc, "type");
                if (ct && type && ct->is_number_integer() && type->is_string() &&
                    (*type != "SCALAR" || !(*ct == 5121 || *ct == 5123 || *ct == 5125)))
                    fail(Pointer() / "accessors" / a,
                         trf("accessors/{} (the indices of {}) must be SCALAR of unsigned bytes, shorts or ints", a, p.text()));
                corners = accessorCount(a);
            }
            if (!member(attrs, "POSITION")) {
                warn(p / "attributes", tr("no POSITION: the primitive has no vertices to draw and is left out"));
                continue;
            }
            if (mode < 4 || !corners) continue;  // points and lines: noted by the reader
            if (*corners < 3)
                warn(p, trf("{} vertices make no triangle: the primitive is left out", *corners));
            else if (mode == 4 && *corners % 3 != 0)
                warn(p, trnf("{} vertices for mode 4 (TRIANGLES), not a multiple of 3: the last {} is left out",
                             "{} vertices for mode 4 (TRIANGLES), not a multiple of 3: the last {} are left out", *corners % 3, *corners,
                             *corners % 3));
        }
    }

    void accessor(const json& a, const Pointer& at) {
        known(a, at, {"bufferView", "byteOffset", "componentType", "normalized", "count", "type", "max", "min", "sparse", "name"});
        name(a, at);
        const json& ct = required(a, at, "componentType");
        oneOf(ct, at / "componentType", {5120, 5121, 5122, 5123, 5125, 5126});
        const json& type = required(a, at, "type");
        oneOf(type, at / "type", {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"});
        const std::int64_t n = integer(required(a, at, "count"), at / "count", 1);
        const std::int64_t c = ct.get<std::int64_t>();
        const std::string t = type.get<std::string>();
        if (const json* nm = member(a, "normalized")) {
            boolean(*nm, at / "normalized");
            if (nm->get<bool>() && (c == 5125 || c == 5126))
                fail(at / "normalized", trf("componentType {} cannot be normalized (only bytes and shorts can)", c));
        }
        for (const char* k : {"max", "min"})
            if (const json* v = member(a, k)) numbers(*v, at / k, static_cast<std::size_t>(componentCount(t)));
        if (const json* s = member(a, "sparse")) {
            object(*s, at / "sparse");
            known(*s, at / "sparse", {"count", "indices", "values"});
            integer(required(*s, at / "sparse", "count"), at / "sparse" / "count", 1);
            object(required(*s, at / "sparse", "indices"), at / "sparse" / "indices");
            object(required(*s, at / "sparse", "values"), at / "sparse" / "values");
        }
        std::int64_t offset = 0;
        if (const json* o = member(a, "byteOffset")) offset = integer(*o, at / "byteOffset", 0);
        const json* bv = member(a, "bufferView");
        if (!bv) {
            if (member(a, "byteOffset")) fail(at / "byteOffset", tr("a byteOffset without a bufferView"));
            return;
        }
        const std::size_t v = index(*bv, at / "bufferView", "bufferViews");
        const std::size_t size = componentBytes(c), element = elementBytes(c, t);
        if (offset % static_cast<std::int64_t>(size) != 0)
            fail(at / "byteOffset", trf("{} is not a multiple of the component's size ({} bytes)", offset, size));
        const json& view = root_["bufferViews"][v];
        const json* len = member(view, "byteLength");
        if (!len || !len->is_number_integer()) return;  // the view's own check says what is wrong
        std::size_t stride = element;
        if (const json* s = member(view, "byteStride"); s && s->is_number_integer()) {
            stride = static_cast<std::size_t>(s->get<std::int64_t>());
            if (stride < element)
                fail(at, trf("an element is {} bytes, but bufferViews/{} steps {} bytes (byteStride) from one to the next", element, v, stride));
        }
        // In doubles, exact below 2^53 (a count and an offset of a 1 GiB file are far below).
        const double end = static_cast<double>(offset) + static_cast<double>(stride) * static_cast<double>(n - 1) + static_cast<double>(element);
        if (end > static_cast<double>(len->get<std::int64_t>()))
            fail(at, trf("{} elements of {} bytes, {} apart from byte {}, end at byte {}: past the {} bytes of bufferViews/{}", n, element,
                         stride, offset, end, len->get<std::int64_t>(), v));
    }

    void bufferView(const json& v, const Pointer& at) {
        known(v, at, {"buffer", "byteOffset", "byteLength", "byteStride", "target", "name"});
        name(v, at);
        const std::size_t b = index(required(v, at, "buffer"), at / "buffer", "buffers");
        std::int64_t offset = 0;
        if (const json* o = member(v, "byteOffset")) offset = integer(*o, at / "byteOffset", 0);
        const std::int64_t length = integer(required(v, at, "byteLength"), at / "byteLength", 1);
        if (const json* s = member(v, "byteStride")) {
            const std::int64_t stride = integer(*s, at / "byteStride", 4);
            if (stride > 252 || stride % 4 != 0) expected(at / "byteStride", tr("a multiple of 4 from 4 to 252"), *s);
        }
        if (const json* t = member(v, "target")) oneOf(*t, at / "target", {34962, 34963});
        const json* total = member(root_["buffers"][b], "byteLength");
        if (total && total->is_number_integer() && static_cast<double>(offset) + static_cast<double>(length) > total->get<double>())
            warn(at, trf("bytes {} to {} are past the {} bytes of buffers/{}: a primitive that reads them is refused", offset, offset + length,
                         total->get<std::int64_t>(), b));
    }

    void textureInfo(const json& j, const Pointer& at, std::initializer_list<const char*> more) {
        object(j, at);
        known(j, at, {"index", "texCoord"}, more);
        index(required(j, at, "index"), at / "index", "textures");
        if (const json* t = member(j, "texCoord")) integer(*t, at / "texCoord", 0);
    }

    void material(const json& m, const Pointer& at) {
        known(m, at, {"name", "pbrMetallicRoughness", "normalTexture", "occlusionTexture", "emissiveTexture", "emissiveFactor", "alphaMode",
                      "alphaCutoff", "doubleSided"});
        name(m, at);
        if (const json* pbr = member(m, "pbrMetallicRoughness")) {
            const Pointer p = at / "pbrMetallicRoughness";
            object(*pbr, p);
            known(*pbr, p, {"baseColorFactor", "baseColorTexture", "metallicFactor", "roughnessFactor", "metallicRoughnessTexture"});
            if (const json* c = member(*pbr, "baseColorFactor")) {
                colour(*c, p / "baseColorFactor", 4);
                if ((*c)[3].get<double>() < 1.0) note(p / "baseColorFactor" / 3, tr("alpha is not drawn: the surface is opaque"));
            }
            if (const json* t = member(*pbr, "baseColorTexture")) textureInfo(*t, p / "baseColorTexture", {});
            for (const char* k : {"metallicFactor", "roughnessFactor"})
                if (const json* f = member(*pbr, k)) inRange(*f, p / k, 0.0, 1.0);
            if (const json* t = member(*pbr, "metallicRoughnessTexture")) {
                textureInfo(*t, p / "metallicRoughnessTexture", {});
                note(p / "metallicRoughnessTexture", tr("not used: of a material's textures, shadelab reads baseColorTexture"));
            }
        }
        if (const json* t = member(m, "normalTexture")) {
            if (const json* s = t->is_object() ? member(*t, "scale") : nullptr) number(*s, at / "normalTexture" / "scale");
            textureInfo(*t, at / "normalTexture", {"scale"});
            note(at / "normalTexture", tr("not used: of a material's textures, shadelab reads baseColorTexture"));
        }
        if (const json* t = member(m, "occlusionTexture")) {
            if (const json* s = t->is_object() ? member(*t, "strength") : nullptr) inRange(*s, at / "occlusionTexture" / "strength", 0.0, 1.0);
            textureInfo(*t, at / "occlusionTexture", {"strength"});
            note(at / "occlusionTexture", tr("not used: of a material's textures, shadelab reads baseColorTexture"));
        }
        if (const json* t = member(m, "emissiveTexture")) {
            textureInfo(*t, at / "emissiveTexture", {});
            note(at / "emissiveTexture", tr("not drawn: its mean colour scales emissiveFactor (Ke)"));
        }
        if (const json* e = member(m, "emissiveFactor")) colour(*e, at / "emissiveFactor", 3);
        if (const json* a = member(m, "alphaMode")) {
            oneOf(*a, at / "alphaMode", {"OPAQUE", "MASK", "BLEND"});
            if (*a != "OPAQUE") note(at / "alphaMode", tr("alpha is not drawn: the surface is opaque"));
        }
        if (const json* c = member(m, "alphaCutoff")) inRange(*c, at / "alphaCutoff", 0.0, 1e9);
        if (const json* d = member(m, "doubleSided")) boolean(*d, at / "doubleSided");
        if (const json* ext = member(m, "extensions"))
            if (const json* es = ext->is_object() ? member(*ext, "KHR_materials_emissive_strength") : nullptr; es && es->is_object()) {
                const Pointer e = at / "extensions" / "KHR_materials_emissive_strength";
                known(*es, e, {"emissiveStrength"});
                if (const json* s = member(*es, "emissiveStrength")) inRange(*s, e / "emissiveStrength", 0.0, 1e9);
            }
    }

    void image(const json& i, const Pointer& at) {
        known(i, at, {"uri", "mimeType", "bufferView", "name"});
        name(i, at);
        if (const json* u = member(i, "uri")) string(*u, at / "uri");
        if (const json* m = member(i, "mimeType")) string(*m, at / "mimeType");
        const json* v = member(i, "bufferView");
        if (v) index(*v, at / "bufferView", "bufferViews");
        if (v && member(i, "uri")) fail(at, tr("an image has a uri or a bufferView, not both"));
        if (!v && !member(i, "uri")) fail(at, tr("an image needs a uri or a bufferView"));
        if (v && !member(i, "mimeType")) warn(at, tr("an image in a bufferView needs a mimeType: its bytes say what it is"));
    }

    void camera(const json& c, const Pointer& at) {
        known(c, at, {"orthographic", "perspective", "type", "name"});
        name(c, at);
        const json& type = required(c, at, "type");
        oneOf(type, at / "type", {"perspective", "orthographic"});
        if (const json* o = member(c, "orthographic")) {
            object(*o, at / "orthographic");
            known(*o, at / "orthographic", {"xmag", "ymag", "zfar", "znear"});
            for (const char* k : {"xmag", "ymag", "zfar", "znear"}) number(required(*o, at / "orthographic", k), at / "orthographic" / k);
        }
        const json* p = member(c, "perspective");
        if (type == "perspective" && !p) fail(at, tr("the required property 'perspective' is missing (the camera's type is perspective)"));
        if (type == "orthographic" && !member(c, "orthographic"))
            fail(at, tr("the required property 'orthographic' is missing (the camera's type is orthographic)"));
        if (!p) return;
        const Pointer pp = at / "perspective";
        object(*p, pp);
        known(*p, pp, {"aspectRatio", "yfov", "zfar", "znear"});
        const double yfov = number(required(*p, pp, "yfov"), pp / "yfov");
        if (!(yfov > 0.0 && yfov < std::numbers::pi)) warn(pp / "yfov", trf("{} is not an angle in (0, π): 45° is used", yfov));
        const double znear = number(required(*p, pp, "znear"), pp / "znear");
        if (!(znear > 0.0)) warn(pp / "znear", trf("{} is not positive: 0.1 is used", znear));
        if (const json* f = member(*p, "zfar"))
            if (!(number(*f, pp / "zfar") > znear)) warn(pp / "zfar", trf("{} is not beyond znear: the far plane is at infinity", f->dump()));
        if (const json* a = member(*p, "aspectRatio"))
            if (!(number(*a, pp / "aspectRatio") > 0.0)) warn(pp / "aspectRatio", trf("{} is not positive: the image's aspect is used", a->dump()));
    }

    const json& root_;
    const std::string& text_;
    const std::string& file_;
    bool binary_;
    std::size_t lightCount_ = 0;
    GltfFindings findings_;
    std::map<std::string, std::pair<std::string, std::size_t>> notes_;  // what → (first place, how many)
    std::vector<std::string> noteOrder_;
    std::string firstUnknown_;  // the first property glTF does not define, and how many there are
    std::size_t unknownCount_ = 0;
};

}  // namespace

GltfFindings validateGltf(const std::string& bytes, const std::string& file) {
    std::string text;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    if (binary) {
        // GLB: a 12-byte header, then the JSON chunk (its length, "JSON", the text).
        if (bytes.size() < 20 || std::memcmp(bytes.data() + 16, "JSON", 4) != 0) return {};
        std::uint32_t length = 0;
        std::memcpy(&length, bytes.data() + 12, 4);
        if (length > bytes.size() - 20) return {};
        text.assign(bytes, 20, length);
    }
    const std::string& json = binary ? text : bytes;
    const nlohmann::json root = parseLocated(file, json);
    Validator v(root, json, file, binary);
    return v.run();
}

}  // namespace shadelab::detail
