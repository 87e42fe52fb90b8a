// PLY (Stanford polygon file format): ASCII and binary, little and big endian.
//
// The header declares elements and their properties; `vertex` (x, y, z, and nx, ny, nz when
// all three are present) and `face` (a list property `vertex_indices` or `vertex_index`) are
// read, every other element or property is skipped by its declared type. Each declared count
// is checked against what the file's remaining bytes can hold before anything is allocated.
#include <shadelab/model.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include <fmt/format.h>

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>
#include "util/parse_number.h"

namespace shadelab {

namespace {

enum class Type : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

int sizeOf(Type t) {
    switch (t) {
    case Type::I8: case Type::U8: return 1;
    case Type::I16: case Type::U16: return 2;
    case Type::I32: case Type::U32: case Type::F32: return 4;
    case Type::F64: return 8;
    }
    return 1;
}

bool typeOf(std::string_view w, Type& t) {
    static constexpr std::pair<std::string_view, Type> names[] = {
        {"char", Type::I8},   {"int8", Type::I8},     {"uchar", Type::U8},  {"uint8", Type::U8},
        {"short", Type::I16}, {"int16", Type::I16},   {"ushort", Type::U16}, {"uint16", Type::U16},
        {"int", Type::I32},   {"int32", Type::I32},   {"uint", Type::U32},  {"uint32", Type::U32},
        {"float", Type::F32}, {"float32", Type::F32}, {"double", Type::F64}, {"float64", Type::F64}};
    for (const auto& [n, ty] : names)
        if (w == n) {
            t = ty;
            return true;
        }
    return false;
}

struct Property {
    std::string name;
    Type type = Type::F32;
    bool list = false;
    Type countType = Type::U8;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

// Reads values one after another from the body, ASCII or binary, with the place for messages.
class Body {
public:
    Body(std::string_view bytes, std::size_t offset, std::size_t line, Format f, const std::string& name)
        : b_(bytes), pos_(offset), line_(line), format_(f), name_(name) {}

    std::size_t remaining() const { return b_.size() - pos_; }
    Format format() const { return format_; }

    [[noreturn]] void fail(const std::string& what) const {
        if (format_ == Format::Ascii) throw InputError(trf("mesh file '{}' line {}: {}", name_, line_, what));
        throw InputError(trf("mesh file '{}' byte {}: {}", name_, pos_, what));
    }

    double read(Type t, const char* what) {
        if (format_ == Format::Ascii) return readAscii(t, what);
        const int n = sizeOf(t);
        if (remaining() < static_cast<std::size_t>(n)) fail(trf("the file ends inside {}", tr(what)));
        unsigned char raw[8];
        std::memcpy(raw, b_.data() + pos_, static_cast<std::size_t>(n));
        pos_ += static_cast<std::size_t>(n);
        if ((format_ == Format::BinaryBE) != (std::endian::native == std::endian::big))
            for (int i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
        switch (t) {
        case Type::I8: return static_cast<std::int8_t>(raw[0]);
        case Type::U8: return raw[0];
        case Type::I16: { std::int16_t v; std::memcpy(&v, raw, 2); return v; }
        case Type::U16: { std::uint16_t v; std::memcpy(&v, raw, 2); return v; }
        case Type::I32: { std::int32_t v; std::memcpy(&v, raw, 4); return v; }
        case Type::U32: { std::uint32_t v; std::memcpy(&v, raw, 4); return v; }
        case Type::F32: { float v; std::memcpy(&v, raw, 4); return v; }
        case Type::F64: { double v; std::memcpy(&v, raw, 8); return v; }
        }
        return 0.0;
    }

private:
    double readAscii(Type t, const char* what) {
        while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) {
            if (b_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == b_.size()) fail(trf("the file ends before {}", tr(what)));
        std::size_t end = pos_;
        while (end < b_.size() && !std::isspace(static_cast<unsigned char>(b_[end]))) ++end;
        const std::string_view word = b_.substr(pos_, end - pos_);
        double v = 0.0;
        if (!detail::parseNumber(word, v) || !std::isfinite(v))
            fail(trf("{}: expected a finite number, got '{}'", tr(what), word.substr(0, 40)));
        if (t != Type::F32 && t != Type::F64 && v != std::floor(v))
            fail(trf("{}: expected an integer, got '{}'", tr(what), word.substr(0, 40)));
        pos_ = end;
        return v;
    }

    std::string_view b_;
    std::size_t pos_, line_;
    Format format_;
    const std::string& name_;
};

}  // namespace

Model parsePly(const std::string& bytes, const std::string& name) {
    const std::string_view all(bytes);
    auto fail = [&](std::size_t line, const std::string& what) -> void {
        throw InputError(trf("mesh file '{}' line {}: {}", name, line, what));
    };
    // The header: lines up to `end_header`.
    std::size_t pos = 0, line = 0;
    auto nextLine = [&](std::string_view& out) {
        if (pos >= all.size()) return false;
        std::size_t e = all.find('\n', pos);
        if (e == std::string_view::npos) e = all.size();
        out = all.substr(pos, e - pos);
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        pos = e == all.size() ? e : e + 1;  // the last line may have no newline
        ++line;
        return true;
    };
    auto words = [](std::string_view l) {
        std::vector<std::string_view> w;
        std::size_t i = 0;
        while (i < l.size()) {
            while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
            std::size_t j = i;
            while (j < l.size() && l[j] != ' ' && l[j] != '\t') ++j;
            if (j > i) w.push_back(l.substr(i, j - i));
            i = j;
        }
        return w;
    };
    std::string_view l;
    if (!nextLine(l) || l != "ply") fail(1, tr("expected a PLY file (its first line 'ply')"));
    Format format = Format::Ascii;
    bool haveFormat = false, ended = false;
    std::vector<Element> elements;
    std::vector<std::size_t> unknownLines;
    std::string textureFile;
    while (nextLine(l)) {
        const auto w = words(l);
        if (w.empty()) continue;
        if (w[0] == "comment" && w.size() >= 3 && w[1] == "TextureFile") {  // MeshLab's and Blender's texture line
            const std::size_t at = l.find("TextureFile") + 11;
            const std::size_t b = l.find_first_not_of(" \t", at);
            if (b != std::string_view::npos) textureFile = std::string(l.substr(b));
            continue;
        }
        if (w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") {
            ended = true;
            break;
        }
        if (w[0] == "format") {
            if (w.size() != 3 || w[2] != "1.0") fail(line, tr("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'"));
            if (w[1] == "ascii") format = Format::Ascii;
            else if (w[1] == "binary_little_endian") format = Format::BinaryLE;
            else if (w[1] == "binary_big_endian") format = Format::BinaryBE;
            else fail(line, trf("unknown format '{}'; expected ascii, binary_little_endian or binary_big_endian", w[1]));
            haveFormat = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) fail(line, tr("expected 'element NAME COUNT'"));
            Element e;
            e.name = std::string(w[1]);
            const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (ec != std::errc() || p != w[2].data() + w[2].size())
                fail(line, trf("element {}: expected a count, got '{}'", e.name, w[2].substr(0, 40)));
            elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (elements.empty()) fail(line, tr("a property before any element"));
            Property p;
            if (w.size() == 5 && w[1] == "list") {
                p.list = true;
                if (!typeOf(w[2], p.countType) || !typeOf(w[3], p.type)) fail(line, tr("expected 'property list COUNTTYPE TYPE NAME'"));
                if (p.countType == Type::F32 || p.countType == Type::F64) fail(line, tr("a list's count must have an integer type"));
                p.name = std::string(w[4]);
            } else if (w.size() == 3) {
                if (!typeOf(w[1], p.type)) fail(line, trf("unknown property type '{}'", w[1].substr(0, 40)));
                p.name = std::string(w[2]);
            } else {
                fail(line, tr("expected 'property TYPE NAME' or 'property list COUNTTYPE TYPE NAME'"));
            }
            elements.back().properties.push_back(std::move(p));
        } else {
            // Some writers break a comment over two lines (Blender 2.47: "Created by …"):
            // an unknown header line is read as a comment, and said.
            unknownLines.push_back(line);
        }
    }
    if (!ended) fail(line, tr("the header has no 'end_header'"));
    if (!haveFormat) fail(line, tr("the header has no 'format' line"));

    Model model;
    model.format = "ply";
    model.textureFile = textureFile;
    if (!unknownLines.empty())
        model.notes.push_back(unknownLines.size() > 1
                                  ? trf("header line {} is not a PLY keyword; read as a comment (and {} more)", unknownLines.front(),
                                        unknownLines.size() - 1)
                                  : trf("header line {} is not a PLY keyword; read as a comment", unknownLines.front()));
    ModelPart part;
    Mesh& mesh = part.mesh;
    std::uint64_t vertexCount = 0;
    bool haveVertices = false;
    Body body(all, pos, line + 1, format, name);
    std::vector<std::uint32_t> corners;
    std::size_t triangles = 0, shortFaces = 0, zeroNormals = 0;
    for (const Element& e : elements) {
        // Each element takes at least one byte (ASCII: a digit) or its fixed size (binary).
        std::size_t least = 0;
        for (const Property& p : e.properties)
            least += format == Format::Ascii ? 1 : static_cast<std::size_t>(sizeOf(p.list ? p.countType : p.type));
        if (least > 0 && e.count > body.remaining() / least)
            body.fail(trf("element {} declares {} entries, more than the rest of the file ({} bytes) can hold", e.name,
                                  e.count, body.remaining()));
        if (least == 0 && e.count > 0 && e.name == "vertex") body.fail(tr("element vertex has no properties"));
        if (e.name == "vertex") {
            if (haveVertices) body.fail(tr("a second element vertex"));
            haveVertices = true;
            vertexCount = e.count;
            int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, st[2] = {-1, -1};
            for (std::size_t i = 0; i < e.properties.size(); ++i) {
                const std::string& n = e.properties[i].name;
                const int k = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
                const int kn = n == "nx" ? 0 : n == "ny" ? 1 : n == "nz" ? 2 : -1;
                // Texture coordinates under the names writers use for them.
                const int kt = n == "u" || n == "s" || n == "texture_u" || n == "texture_s"   ? 0
                               : n == "v" || n == "t" || n == "texture_v" || n == "texture_t" ? 1
                                                                                              : -1;
                if (e.properties[i].list) continue;
                if (k >= 0) xyz[k] = static_cast<int>(i);
                if (kn >= 0) nxyz[kn] = static_cast<int>(i);
                if (kt >= 0) st[kt] = static_cast<int>(i);
            }
            const bool uvs = st[0] >= 0 && st[1] >= 0;
            // What the vertices carry that is not read (colours, confidence, …): said, by name.
            std::string unread;
            for (std::size_t i = 0; i < e.properties.size(); ++i) {
                const int at = static_cast<int>(i);
                const bool read = at == xyz[0] || at == xyz[1] || at == xyz[2] ||
                                  (nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0 && (at == nxyz[0] || at == nxyz[1] || at == nxyz[2])) ||
                                  (uvs && (at == st[0] || at == st[1]));
                if (!read) unread += (unread.empty() ? "" : ", ") + e.properties[i].name;
            }
            if (!unread.empty()) model.notes.push_back(trf("vertex properties not read: {}", unread));
            if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) body.fail(tr("element vertex needs properties x, y and z"));
            const bool normals = nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
            const std::size_t reserve = static_cast<std::size_t>(std::min<std::uint64_t>(e.count, 1u << 22));
            mesh.positions.reserve(reserve);
            if (normals) mesh.normals.reserve(reserve);
            std::vector<double> values(e.properties.size());
            for (std::uint64_t v = 0; v < e.count; ++v) {
                for (std::size_t i = 0; i < e.properties.size(); ++i) {
                    const Property& p = e.properties[i];
                    if (p.list) {
                        const double n = body.read(p.countType, N_("a list count"));
                        if (n < 0 || n > 1e6) body.fail(trf("vertex {}: list {} of {} entries", v, p.name, n));
                        for (int j = 0; j < static_cast<int>(n); ++j) body.read(p.type, N_("a list entry"));
                        continue;
                    }
                    values[i] = body.read(p.type, N_("a vertex property"));
                    const bool used = static_cast<int>(i) == xyz[0] || static_cast<int>(i) == xyz[1] || static_cast<int>(i) == xyz[2] ||
                                      (normals && (static_cast<int>(i) == nxyz[0] || static_cast<int>(i) == nxyz[1] ||
                                                   static_cast<int>(i) == nxyz[2])) ||
                                      (uvs && (static_cast<int>(i) == st[0] || static_cast<int>(i) == st[1]));
                    if (used && !(std::isfinite(values[i]) && std::abs(values[i]) <= 1e9))
                        body.fail(trf("vertex {} {}: expected a finite number within ±1e9, got {}", v, p.name, values[i]));
                }
                mesh.positions.emplace_back(values[static_cast<std::size_t>(xyz[0])], values[static_cast<std::size_t>(xyz[1])],
                                            values[static_cast<std::size_t>(xyz[2])]);
                if (normals) {
                    const Vec3 N(values[static_cast<std::size_t>(nxyz[0])], values[static_cast<std::size_t>(nxyz[1])],
                                 values[static_cast<std::size_t>(nxyz[2])]);
                    const float len = glm::length(N);
                    if (!(len > 0.0f && std::isfinite(len))) ++zeroNormals;
                    mesh.normals.push_back(len > 0.0f && std::isfinite(len) ? N / len : Vec3(0.0f, 1.0f, 0.0f));
                }
                if (uvs) mesh.uvs.emplace_back(values[static_cast<std::size_t>(st[0])], values[static_cast<std::size_t>(st[1])]);
            }
        } else if (e.name == "face") {
            if (!haveVertices) body.fail(tr("element face comes before element vertex"));
            int list = -1;
            for (std::size_t i = 0; i < e.properties.size(); ++i)
                if (e.properties[i].list && (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
                    list = static_cast<int>(i);
            if (list < 0) body.fail(tr("element face needs a list property vertex_indices (or vertex_index)"));
            if (e.properties[static_cast<std::size_t>(list)].type == Type::F32 ||
                e.properties[static_cast<std::size_t>(list)].type == Type::F64)
                body.fail(tr("a face's vertex indices must have an integer type"));
            for (std::uint64_t f = 0; f < e.count; ++f) {
                for (std::size_t i = 0; i < e.properties.size(); ++i) {
                    const Property& p = e.properties[i];
                    if (!p.list) {
                        body.read(p.type, N_("a face property"));
                        continue;
                    }
                    const double n = body.read(p.countType, N_("a face's corner count"));
                    if (n < 0 || n > 65536) body.fail(trf("face {}: {} corners (at most 65,536)", f, n));
                    const bool mine = static_cast<int>(i) == list;
                    if (mine) corners.clear();
                    for (int j = 0; j < static_cast<int>(n); ++j) {
                        const double idx = body.read(p.type, N_("a vertex index"));
                        if (!mine) continue;
                        if (idx < 0 || idx >= static_cast<double>(vertexCount))
                            body.fail(trf("face {} refers to vertex {}, but the file has {} vertices (indices count from 0)",
                                                  f, idx, vertexCount));
                        corners.push_back(static_cast<std::uint32_t>(idx));
                    }
                    if (mine && corners.size() < 3) ++shortFaces;
                    if (mine && corners.size() >= 3) {
                        triangles += corners.size() - 2;
                        if (triangles > kMaxModelTriangles)
                            body.fail(trf("more than {} triangles (the limit for one model)", kMaxModelTriangles));
                        mesh.addFace(corners);
                    }
                }
            }
        } else if (!e.properties.empty()) {  // an element of no properties holds no bytes, whatever its count
            if (e.count > 0) model.notes.push_back(trnf("element {} ({} entry) is not read", "element {} ({} entries) is not read", e.count, e.name, e.count));
            for (std::uint64_t k = 0; k < e.count; ++k)
                for (const Property& p : e.properties) {
                    if (!p.list) {
                        body.read(p.type, N_("a property"));
                        continue;
                    }
                    const double n = body.read(p.countType, N_("a list count"));
                    if (n < 0 || n > 1e6) body.fail(trf("element {} entry {}: list of {} entries", e.name, k, n));
                    for (int j = 0; j < static_cast<int>(n); ++j) body.read(p.type, N_("a list entry"));
                }
        }
    }
    if (mesh.faceCount() == 0)
        throw InputError(trf("mesh file '{}' has no faces (a point cloud? shadelab draws surfaces)", name));
    if (shortFaces)
        model.warnings.push_back(trnf("{} face of fewer than 3 vertices has no surface and is left out",
                                      "{} faces of fewer than 3 vertices have no surface and are left out", shortFaces, shortFaces));
    // A normal of length 0 points nowhere: the file's normals are not used, eq. 10.9 gives them.
    if (zeroNormals) {
        part.mesh.normals.clear();
        model.notes.push_back(trnf("{} vertex normal (nx, ny, nz) of length 0: eq. 10.9 gives the normals in place of the file's",
                                   "{} vertex normals (nx, ny, nz) of length 0: eq. 10.9 gives the normals in place of the file's",
                                   zeroNormals, zeroNormals));
    }
    model.parts.push_back(std::move(part));
    return model;
}

}  // namespace shadelab
