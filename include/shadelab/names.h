// shadelab/names.h — every enum's names, spelled as the scene file spells them. One table per
// enum, read by the scene parser, the command line, `shadelab info`, the probe's JSON (whose
// schema a test checks against these tables) and the viewer's menus: a new value is named once.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <shadelab/i18n.h>
#include <shadelab/light.h>
#include <shadelab/mesh.h>
#include <shadelab/microfacet.h>
#include <shadelab/scene.h>
#include <shadelab/shade.h>

namespace shadelab {

/// The kinds of scene light, in the order of the `Light` variant's alternatives.
enum class LightKind { Point, Directional, Spot, Area };

/// The kind of a scene light.
inline LightKind kindOf(const Light& l) { return static_cast<LightKind>(l.index()); }

template <class E>
struct NameTable;  // specialized below: `entries`, every value with its name, in the enum's order,
                   // and `context`, the catalogue's context for the names shown as words

template <class E>
using NameEntries = std::span<const std::pair<E, std::string_view>>;

// The names are marked for the catalogue (NC_) in their enum's context: displayName() shows a
// value in the reader's language ("phong" in the context "shading method" is 퐁 셰이딩).
#define SHADELAB_NAMES(E, C, N, ...)                                                           \
    template <>                                                                                \
    struct NameTable<E> {                                                                      \
        static constexpr const char* context = C;                                              \
        static constexpr std::array<std::pair<E, std::string_view>, N> entries{{__VA_ARGS__}}; \
    }

SHADELAB_NAMES(ShadingMode, "shading method", 3, {ShadingMode::Flat, NC_("shading method", "flat")},
               {ShadingMode::Gouraud, NC_("shading method", "gouraud")}, {ShadingMode::Phong, NC_("shading method", "phong")});
SHADELAB_NAMES(ReflectionModel, "reflection model", 5, {ReflectionModel::Lambert, NC_("reflection model", "lambert")},
               {ReflectionModel::Phong, NC_("reflection model", "phong")},
               {ReflectionModel::BlinnPhong, NC_("reflection model", "blinn-phong")},
               {ReflectionModel::CookTorrance, NC_("reflection model", "cook-torrance")},
               {ReflectionModel::OrenNayar, NC_("reflection model", "oren-nayar")});
SHADELAB_NAMES(Distribution, "microfacet distribution", 2, {Distribution::Beckmann, NC_("microfacet distribution", "beckmann")},
               {Distribution::GGX, NC_("microfacet distribution", "ggx")});
SHADELAB_NAMES(Geometry, "microfacet geometry", 2, {Geometry::CookTorrance, NC_("microfacet geometry", "cook-torrance")},
               {Geometry::Smith, NC_("microfacet geometry", "smith")});
SHADELAB_NAMES(Encoding, "encoding", 2, {Encoding::Linear, NC_("encoding", "linear")}, {Encoding::Srgb, NC_("encoding", "srgb")});
SHADELAB_NAMES(Viewer, "viewer", 2, {Viewer::Local, NC_("viewer", "local")}, {Viewer::Infinite, NC_("viewer", "infinite")});
SHADELAB_NAMES(FlatSource, "flat source", 2, {FlatSource::Centroid, NC_("flat source", "centroid")},
               {FlatSource::Provoking, NC_("flat source", "provoking")});
SHADELAB_NAMES(NormalWeighting, "normal weighting", 3, {NormalWeighting::Area, NC_("normal weighting", "area")},
               {NormalWeighting::Uniform, NC_("normal weighting", "uniform")}, {NormalWeighting::Angle, NC_("normal weighting", "angle")});
SHADELAB_NAMES(LightKind, "light type", 4, {LightKind::Point, NC_("light type", "point")},
               {LightKind::Directional, NC_("light type", "directional")}, {LightKind::Spot, NC_("light type", "spot")},
               {LightKind::Area, NC_("light type", "area")});
SHADELAB_NAMES(PunctualLight::Type, "light type", 3, {PunctualLight::Type::Point, "point"},
               {PunctualLight::Type::Directional, "directional"}, {PunctualLight::Type::Spot, "spot"});

#undef SHADELAB_NAMES

/// Every value of E with its name, in the enum's order.
template <class E>
constexpr NameEntries<E> names() {
    return NameTable<E>::entries;
}

/// The name of a value ("?" for a value outside the enum).
template <class E>
constexpr std::string_view nameOf(E e) {
    for (const auto& [v, n] : NameTable<E>::entries)
        if (v == e) return n;
    return "?";
}

/// A value as a reader sees it: its name, or in Korean the chapter's word for it
/// (displayName(ShadingMode::Gouraud) is "gouraud", in Korean 구로 셰이딩).
template <class E>
const char* displayName(E e) {
    for (const auto& [v, n] : NameTable<E>::entries)
        if (v == e) return i18n::trc(NameTable<E>::context, n.data());  // the table's names are literals: NUL-terminated
    return "?";
}

/// The value a name spells, if any.
template <class E>
constexpr std::optional<E> fromName(std::string_view s) {
    for (const auto& [v, n] : NameTable<E>::entries)
        if (n == s) return v;
    return std::nullopt;
}

/// The names joined: "flat, gouraud, phong" (sep ", "), or with a last separator "flat, gouraud or phong".
template <class E>
std::string nameList(std::string_view sep = ", ", std::string_view last = {}) {
    std::string out;
    const auto& e = NameTable<E>::entries;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (i > 0) out += (i + 1 == e.size() && !last.empty()) ? last : sep;
        out += e[i].second;
    }
    return out;
}

/// The names as strings (for option checks and menus).
template <class E>
std::vector<std::string> nameStrings() {
    std::vector<std::string> out;
    for (const auto& [v, n] : NameTable<E>::entries) out.emplace_back(n);
    return out;
}

}  // namespace shadelab
