// STL: binary (an 80-byte header, a triangle count, 50 bytes a triangle) and ASCII
// (`solid … facet normal … outer loop vertex … endloop endfacet … endsolid`).
//
// A file is binary when its size is exactly 84 + 50 × its count (some binary files begin
// with "solid" too); otherwise it must be ASCII. STL stores each triangle's corners apart:
// corners at the same position are welded into one vertex, so eq. 10.9 averages the faces
// around it as it does for any mesh. The files' facet normals are not used (many writers leave
// them zero or stale; the winding gives the face normal, as everywhere in shadelab).
#include <shadelab/model.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>
#include "util/parse_number.h"

namespace shadelab {

namespace {

struct Welder {
    struct Key {
        std::uint32_t bits[3];
        bool operator==(const Key& o) const { return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2]; }
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            return static_cast<std::size_t>((k.bits[0] * 0x9E3779B97F4A7C15ull) ^ (k.bits[1] * 0xC2B2AE3D27D4EB4Full) ^
                                            (k.bits[2] * 0x165667B19E3779F9ull));
        }
    };
    Mesh& mesh;
    std::unordered_map<Key, std::uint32_t, Hash> index{};

    std::uint32_t vertex(Vec3 p) {
        Key k;
        for (int i = 0; i < 3; ++i) {
            const float c = p[i] == 0.0f ? 0.0f : p[i];  // −0 and +0 are one position
            std::memcpy(&k.bits[i], &c, 4);
        }
        const auto [it, fresh] = index.try_emplace(k, static_cast<std::uint32_t>(mesh.positions.size()));
        if (fresh) mesh.positions.push_back(p);
        return it->second;
    }
};

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& what) {
    throw InputError(trf("mesh file '{}' line {}: {}", name, line, what));
}

void checkFinite(const std::string& name, std::size_t where, const char* unit, Vec3 p) {
    for (int i = 0; i < 3; ++i)
        if (!std::isfinite(p[i]) || std::abs(p[i]) > 1e9f)
            throw InputError(trf("mesh file '{}' {} {}: expected a vertex of finite numbers within ±1e9, got ({}, {}, {})",
                                         name, tr(unit), where, p.x, p.y, p.z));
}

Model binaryStl(std::string_view b, std::uint32_t count, const std::string& name) {
    Model model;
    model.format = "stl";
    ModelPart part;
    Welder weld{part.mesh};
    if (count > kMaxModelTriangles)
        throw InputError(trf("mesh file '{}': {} triangles, more than the {} one model may have", name, count,
                                     kMaxModelTriangles));
    for (std::uint32_t t = 0; t < count; ++t) {
        const char* rec = b.data() + 84 + 50 * static_cast<std::size_t>(t);
        std::uint32_t c[3];
        for (int k = 0; k < 3; ++k) {
            float xyz[3];
            std::memcpy(xyz, rec + 12 + 12 * k, 12);  // little endian, as the format says
            const Vec3 p(xyz[0], xyz[1], xyz[2]);
            checkFinite(name, t, N_("triangle"), p);
            c[k] = weld.vertex(p);
        }
        part.mesh.addFace({c[0], c[1], c[2]});
    }
    if (part.mesh.faceCount() == 0) throw InputError(trf("mesh file '{}' has no triangles", name));
    model.parts.push_back(std::move(part));
    return model;
}

Model asciiStl(std::string_view b, const std::string& name) {
    Model model;
    model.format = "stl";
    ModelPart part;
    Welder weld{part.mesh};
    std::size_t pos = 0, line = 1;
    auto word = [&]() -> std::string_view {
        while (pos < b.size() && std::isspace(static_cast<unsigned char>(b[pos]))) {
            if (b[pos] == '\n') ++line;
            ++pos;
        }
        const std::size_t s = pos;
        while (pos < b.size() && !std::isspace(static_cast<unsigned char>(b[pos]))) ++pos;
        return b.substr(s, pos - s);
    };
    auto number = [&](const char* what) {
        const std::string_view w = word();
        float v = 0.0f;
        if (!detail::parseNumber(w, v) || !std::isfinite(v) || std::abs(v) > 1e9f)
            fail(name, line, trf("{}: expected a finite number within ±1e9, got '{}'", what, w.substr(0, 40)));
        return v;
    };
    auto restOfLine = [&] {
        while (pos < b.size() && b[pos] != '\n') ++pos;
    };
    if (word() != "solid") fail(name, line, tr("expected an STL file ('solid' first, or a binary file of 84 + 50 × count bytes)"));
    restOfLine();  // the solid's name
    std::vector<std::uint32_t> corners;
    std::size_t triangles = 0;
    for (;;) {
        const std::string_view w = word();
        if (w.empty()) fail(name, line, tr("the file ends before 'endsolid'"));
        if (w == "endsolid") break;
        if (w != "facet") fail(name, line, trf("expected 'facet' or 'endsolid', got '{}'", w.substr(0, 40)));
        if (word() != "normal") fail(name, line, tr("expected 'facet normal nx ny nz'"));
        for (int i = 0; i < 3; ++i) number("facet normal");
        if (word() != "outer" || word() != "loop") fail(name, line, tr("expected 'outer loop'"));
        corners.clear();
        for (std::string_view v = word(); v != "endloop"; v = word()) {
            if (v != "vertex") fail(name, line, trf("expected 'vertex x y z' or 'endloop', got '{}'", v.substr(0, 40)));
            const float x = number("vertex"), y = number("vertex"), z = number("vertex");
            if (corners.size() >= 65536) fail(name, line, tr("a facet of more than 65,536 vertices"));
            corners.push_back(weld.vertex(Vec3(x, y, z)));
        }
        if (word() != "endfacet") fail(name, line, tr("expected 'endfacet'"));
        if (corners.size() < 3) fail(name, line, trf("a facet of {} vertices (at least 3)", corners.size()));
        triangles += corners.size() - 2;
        if (triangles > kMaxModelTriangles)
            fail(name, line, trf("more than {} triangles (the limit for one model)", kMaxModelTriangles));
        part.mesh.addFace(corners);
    }
    if (part.mesh.faceCount() == 0) throw InputError(trf("mesh file '{}' has no facets", name));
    model.parts.push_back(std::move(part));
    return model;
}

}  // namespace

Model parseStl(const std::string& bytes, const std::string& name) {
    const std::string_view b(bytes);
    if (b.size() >= 84) {
        std::uint32_t count;
        std::memcpy(&count, b.data() + 80, 4);
        if (b.size() == 84 + 50 * static_cast<std::uint64_t>(count)) return binaryStl(b, count, name);
    }
    std::size_t i = 0;
    while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
    if (b.substr(i, 5) == "solid") return asciiStl(b, name);
    throw InputError(trf("mesh file '{}': not an STL file: neither ASCII ('solid …') nor binary (84 + 50 × count bytes; "
                                 "this file has {} bytes)",
                                 name, b.size()));
}

}  // namespace shadelab
