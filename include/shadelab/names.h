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
struct NameTable;  // specialized below: `entries`, every value with its name, in the enum's order

template <class E>
using NameEntries = std::span<const std::pair<E, std::string_view>>;

#define SHADELAB_NAMES(E, N, ...)                                                              \
    template <>                                                                                \
    struct NameTable<E> {                                                                      \
        static constexpr std::array<std::pair<E, std::string_view>, N> entries{{__VA_ARGS__}}; \
    }

SHADELAB_NAMES(ShadingMode, 3, {ShadingMode::Flat, "flat"}, {ShadingMode::Gouraud, "gouraud"}, {ShadingMode::Phong, "phong"});
SHADELAB_NAMES(ReflectionModel, 5, {ReflectionModel::Lambert, "lambert"}, {ReflectionModel::Phong, "phong"},
               {ReflectionModel::BlinnPhong, "blinn-phong"}, {ReflectionModel::CookTorrance, "cook-torrance"},
               {ReflectionModel::OrenNayar, "oren-nayar"});
SHADELAB_NAMES(Distribution, 2, {Distribution::Beckmann, "beckmann"}, {Distribution::GGX, "ggx"});
SHADELAB_NAMES(Geometry, 2, {Geometry::CookTorrance, "cook-torrance"}, {Geometry::Smith, "smith"});
SHADELAB_NAMES(Encoding, 2, {Encoding::Linear, "linear"}, {Encoding::Srgb, "srgb"});
SHADELAB_NAMES(Viewer, 2, {Viewer::Local, "local"}, {Viewer::Infinite, "infinite"});
SHADELAB_NAMES(FlatSource, 2, {FlatSource::Centroid, "centroid"}, {FlatSource::Provoking, "provoking"});
SHADELAB_NAMES(NormalWeighting, 3, {NormalWeighting::Area, "area"}, {NormalWeighting::Uniform, "uniform"},
               {NormalWeighting::Angle, "angle"});
SHADELAB_NAMES(LightKind, 4, {LightKind::Point, "point"}, {LightKind::Directional, "directional"}, {LightKind::Spot, "spot"},
               {LightKind::Area, "area"});
SHADELAB_NAMES(PunctualLight::Type, 3, {PunctualLight::Type::Point, "point"}, {PunctualLight::Type::Directional, "directional"},
               {PunctualLight::Type::Spot, "spot"});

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
