#include <shadelab/obj.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <shadelab/error.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

Material fromMtl(const tinyobj::material_t& m) {
    Material r;
    r.ka = {m.ambient[0], m.ambient[1], m.ambient[2]};
    r.kd = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
    r.ks = {m.specular[0], m.specular[1], m.specular[2]};
    r.ke = {m.emission[0], m.emission[1], m.emission[2]};
    r.shininess = std::max(m.shininess, 0.0f);  // Ns is used as the exponent as it is (it may exceed GL's 128)
    return r;
}

// MTL files named by `mtllib`, beside the OBJ: regular files within the size limit only (a
// `mtllib /dev/zero` would otherwise be read until memory runs out). A missing one is a warning,
// as in tinyobjloader.
class SafeMaterialReader : public tinyobj::MaterialReader {
public:
    explicit SafeMaterialReader(std::string dir) : dir_(std::move(dir)) {}
    bool operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials, std::map<std::string, int>* matMap,
                    std::string* warn, std::string* err) override {
        if (dir_.empty()) {  // parsing from memory: no files
            if (warn) *warn += trf("material file '{}' not read (no folder)\n", matId);
            return false;
        }
        const std::string path = (std::filesystem::path(dir_) / matId).string();
        std::string bytes;
        try {
            bytes = readModelBytes(path, NC_("file kind", "material file"));
        } catch (const InputError& e) {
            if (std::filesystem::exists(path)) throw;  // there, but a device, a folder or too large
            if (warn) *warn += fmt::format("{}\n", e.what());
            return false;
        }
        std::istringstream in(bytes);
        tinyobj::LoadMtl(matMap, materials, &in, warn, err);
        return true;
    }

private:
    std::string dir_;
};

}  // namespace

std::vector<ObjPart> loadObj(const std::string& path, std::vector<std::string>* notes, std::vector<std::string>* warnings) {
    const std::string bytes = readModelBytes(path);
    const std::filesystem::path p(path);
    return parseObj(bytes, path, p.has_parent_path() ? p.parent_path().string() : ".", notes, warnings);
}

std::vector<ObjPart> parseObj(const std::string& bytes, const std::string& path, const std::string& mtlDir,
                              std::vector<std::string>* notes, std::vector<std::string>* warnings) {
    std::vector<std::string> noteStore, warningStore;
    if (!notes) notes = &noteStore;
    if (!warnings) warnings = &warningStore;
    tinyobj::attrib_t attribStore;
    std::vector<tinyobj::shape_t> shapesStore;
    std::vector<tinyobj::material_t> materialsStore;
    std::size_t shortFaces = 0, firstShortFace = 0;  // faces of fewer than 3 corners, counted below
    // The file's lines as tinyobjloader reads them: a "\r" alone ends a line too (classic Mac OS).
    std::string lines = bytes;
    for (std::size_t i = 0; i < lines.size(); ++i)
        if (lines[i] == '\r' && (i + 1 == lines.size() || lines[i + 1] != '\n')) lines[i] = '\n';
    {
        std::string warn, err;
        // Skin weights (`vw` lines) are not read: each goes as an empty comment, so that the lines
        // keep their numbers. tinyobjloader casts a weight's joint to int unchecked (undefined
        // behaviour for 1e13, which the fuzzer found: fuzz/regressions/obj/). Lines end where
        // tinyobjloader ends them: at "\n", "\r\n" or a "\r" alone (a second finding: a `vw`
        // after a lone "\r").
        std::string kept = lines;
        for (std::size_t at = 0; at < kept.size();) {
            std::size_t start = kept.find_first_not_of(" \t", at);
            const std::size_t end = std::min(kept.find('\n', at), kept.size());
            if (start < end && kept.compare(start, 2, "vw") == 0 && (start + 2 == end || kept[start + 2] == ' ' || kept[start + 2] == '\t'))
                kept[start] = '#';
            at = end + 1;
        }
        std::istringstream in(kept);
        SafeMaterialReader mtl(mtlDir);
        // Polygons kept (not triangulated): a face is a polygon as the source gave it.
        if (!tinyobj::LoadObj(&attribStore, &shapesStore, &materialsStore, &warn, &err, &in, &mtl, false, false))
            throw InputError(trf("cannot parse mesh file '{}': {}", path, err));
        // What tinyobjloader says it passed over (a material file or a material it cannot find),
        // in its words, each once.
        std::set<std::string> said;
        std::istringstream lines(warn + "\n" + err);
        for (std::string line; std::getline(lines, line);) {
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
            // A face of fewer than 3 corners is said as a warning, with its line (below); a line
            // of no word (tinyobjloader's "." after it) says nothing.
            if (line == "Degenerated face found" || std::none_of(line.begin(), line.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); }))
                continue;
            if (!line.empty() && said.size() < 8 && said.insert(line).second) notes->push_back(trf("tinyobjloader says: {}", line));
        }
    }
    const tinyobj::attrib_t& attrib = attribStore;
    const auto& materials = materialsStore;

    // Every index in range (below), every number a finite number: tinyobj reads a word that is
    // not a number ("nan") as 0 and one too large for a float as infinity, so the vertex lines are
    // read once more here, with their line numbers.
    {
        std::istringstream in(lines);
        std::string line;
        // The statements read (tinyobjloader passes over the rest: free-form curves and
        // surfaces, display attributes), and the first line of each other one, for the notes.
        static const std::set<std::string_view> statements = {"v", "vn", "vt", "vp", "vw", "f", "l", "p", "g", "o", "s", "usemtl", "mtllib"};
        std::map<std::string, std::pair<std::size_t, std::size_t>> unread;  // statement → (first line, count)
        std::size_t weights = 0;
        for (std::size_t number = 1; std::getline(in, line); ++number) {
            const std::size_t start = line.find_first_not_of(" \t\r");
            if (start == std::string::npos || line[start] == '#') continue;
            const std::string_view rest = std::string_view(line).substr(start);
            const std::size_t keyEnd = rest.find_first_of(" \t\r");
            const std::string_view key = rest.substr(0, keyEnd);
            if (key == "vw") ++weights;
            if (key == "f") {  // tinyobjloader drops a face of fewer than 3 corners ("Degenerated face found")
                int n = 0;
                bool inWord = false;
                for (std::size_t i = keyEnd == std::string_view::npos ? rest.size() : keyEnd; i < rest.size() && n < 3 && rest[i] != '#'; ++i) {
                    const bool space = rest[i] == ' ' || rest[i] == '\t' || rest[i] == '\r';
                    n += !space && !inWord;
                    inWord = !space;
                }
                if (n < 3 && shortFaces++ == 0) firstShortFace = number;
            }
            else if (!statements.count(key) && unread.size() < 64) {
                auto [it, fresh] = unread.try_emplace(std::string(key.substr(0, 40)), number, 0);
                ++it->second.second;
            }
            if (key != "v" && key != "vn" && key != "vt") continue;
            std::istringstream words{std::string(keyEnd == std::string_view::npos ? std::string_view() : rest.substr(keyEnd))};
            for (std::string w; words >> w;) {
                if (w[0] == '#') break;
                char* end = nullptr;
                errno = 0;
                const float v = std::strtof(w.c_str(), &end);
                if (end != w.c_str() + w.size() || !std::isfinite(v) || errno == ERANGE || std::abs(v) > 1e9f)
                    throw InputError(trf("mesh file '{}' line {}: '{}' line: expected finite numbers within ±1e9, got '{}'", path,
                                                 number, key, w));
            }
        }
        for (const auto& [key, at] : unread)
            notes->push_back(trnf("line {}: '{}' is not read (a statement tinyobjloader passes over; {} line)",
                                  "line {}: '{}' is not read (a statement tinyobjloader passes over; {} lines)", at.second, at.first, key,
                                  at.second));
        if (weights) notes->push_back(trnf("{} 'vw' line (skin weights) is not read", "{} 'vw' lines (skin weights) are not read", weights, weights));
    }
    const std::size_t vertexCount = attrib.vertices.size() / 3, normalCount = attrib.normals.size() / 3;
    const std::size_t uvCount = attrib.texcoords.size() / 2;

    // Does every corner carry a normal, and texture coordinates?
    bool allNormals = true, allUvs = true;
    std::size_t cornerCount = 0, faceNumber = 0, triangles = 0;
    for (const auto& shape : shapesStore) {
        std::size_t offset = 0;
        for (const auto n : shape.mesh.num_face_vertices) {
            ++faceNumber;
            if (n >= 3) triangles += n - 2u;
            if (triangles > kMaxModelTriangles)
                throw InputError(trf("mesh file '{}': more than {} triangles (the limit for one model)", path,
                                             kMaxModelTriangles));
            for (std::size_t k = 0; k < n; ++k) {
                const tinyobj::index_t& idx = shape.mesh.indices[offset + k];
                ++cornerCount;
                // tinyobj has turned relative (negative) indices into 0-based ones; what is still
                // out of range names a vertex the file does not have.
                if (idx.vertex_index < 0 || static_cast<std::size_t>(idx.vertex_index) >= vertexCount)
                    throw InputError(trf("mesh file '{}': face {} refers to vertex {}, but the file has {} vertices "
                                                 "('v' lines; indices count from 1, or back from -1)",
                                                 path, faceNumber, static_cast<long long>(idx.vertex_index) + 1, vertexCount));
                if (idx.normal_index >= 0 && static_cast<std::size_t>(idx.normal_index) >= normalCount)
                    throw InputError(trf("mesh file '{}': face {} refers to normal {}, but the file has {} normals "
                                                 "('vn' lines)",
                                                 path, faceNumber, static_cast<long long>(idx.normal_index) + 1, normalCount));
                if (idx.texcoord_index >= 0 && static_cast<std::size_t>(idx.texcoord_index) >= uvCount)
                    throw InputError(trf("mesh file '{}': face {} refers to texture coordinates {}, but the file has {} "
                                                 "('vt' lines)",
                                                 path, faceNumber, static_cast<long long>(idx.texcoord_index) + 1, uvCount));
                if (idx.normal_index < 0) allNormals = false;
                if (idx.texcoord_index < 0) allUvs = false;
            }
            offset += n;
        }
    }
    if (cornerCount == 0) throw InputError(trf("mesh file '{}' has no faces", path));
    std::size_t lineElements = 0, cornersWithNormals = 0;
    for (const auto& shape : shapesStore) {
        lineElements += shape.lines.num_line_vertices.size() + shape.points.indices.size();
        for (const auto& idx : shape.mesh.indices) cornersWithNormals += idx.normal_index >= 0;
    }
    if (lineElements)
        notes->push_back(trnf("{} 'l' or 'p' element (lines, points) has no surface; left out",
                              "{} 'l' and 'p' elements (lines, points) have no surface; left out", lineElements, lineElements));
    if (!allNormals && cornersWithNormals > 0)
        notes->push_back(trf("{} of {} corners have a normal ('vn'): with not every one, the file's normals are not used and "
                             "eq. 10.9 gives them", cornersWithNormals, cornerCount));

    // Diffuse textures, each file read once (several materials may name the same one). One that
    // cannot be read leaves the material's Kd, with a note.
    std::map<std::string, std::shared_ptr<const Texture>> textures;
    auto textureOf = [&](const tinyobj::material_t& m) -> std::shared_ptr<const Texture> {
        if (m.diffuse_texname.empty()) return nullptr;
        std::string file = m.diffuse_texname;
        std::replace(file.begin(), file.end(), '\\', '/');  // written on Windows
        auto [it, fresh] = textures.try_emplace(file);
        if (!fresh) return it->second;
        if (!allUvs) {
            if (notes) notes->push_back(trf("material '{}': map_Kd '{}' not used: not every corner has texture coordinates ('vt')",
                                                    m.name, m.diffuse_texname));
            return nullptr;
        }
        if (mtlDir.empty()) return nullptr;
        try {
            it->second = loadTexture((std::filesystem::path(mtlDir) / file).string());
        } catch (const InputError& e) {
            if (notes) notes->push_back(trf("material '{}': map_Kd not used: {}", m.name, e.what()));
        }
        return it->second;
    };

    struct VertexKey {
        int v, vn, vt;
        bool operator==(const VertexKey&) const = default;
    };
    struct VertexKeyHash {
        std::size_t operator()(const VertexKey& k) const {
            return std::hash<std::uint64_t>()((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.v)) << 32) ^
                                              (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.vn)) * 0x9E3779B97F4A7C15ull) ^
                                              static_cast<std::uint32_t>(k.vt));
        }
    };
    struct Builder {
        ObjPart part;
        std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> vertexOf;  // (v, vn, vt) → mesh vertex
        std::unordered_map<int, std::uint32_t> groupOf;             // v → smoothing group
    };
    std::map<int, std::size_t> partOf;  // material id → builder, in order of first use
    std::size_t zeroNormals = 0;
    std::vector<Builder> builders;

    for (const auto& shape : shapesStore) {
        std::size_t offset = 0;
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            const std::size_t n = shape.mesh.num_face_vertices[f];
            const int mat = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
            if (n < 3) {  // points and lines carry no surface (tinyobjloader has dropped them already)
                offset += n;
                continue;
            }
            auto [it, added] = partOf.try_emplace(mat, builders.size());
            if (added) {
                builders.emplace_back();
                if (mat >= 0 && static_cast<std::size_t>(mat) < materials.size()) {
                    builders.back().part.material = fromMtl(materials[static_cast<std::size_t>(mat)]);
                    builders.back().part.materialName = materials[static_cast<std::size_t>(mat)].name;
                    builders.back().part.texture = textureOf(materials[static_cast<std::size_t>(mat)]);
                }
            }
            Builder& b = builders[it->second];
            std::vector<std::uint32_t> corners;
            for (std::size_t k = 0; k < n; ++k) {
                const tinyobj::index_t idx = shape.mesh.indices[offset + k];
                const int vn = allNormals ? idx.normal_index : -1;
                const int vt = allUvs ? idx.texcoord_index : -1;
                const VertexKey key{idx.vertex_index, vn, vt};
                auto [vit, fresh] = b.vertexOf.try_emplace(key, static_cast<std::uint32_t>(b.part.mesh.positions.size()));
                if (fresh) {
                    const float* p = &attrib.vertices[3 * static_cast<std::size_t>(idx.vertex_index)];
                    b.part.mesh.positions.emplace_back(p[0], p[1], p[2]);
                    if (vn >= 0) {
                        const float* q = &attrib.normals[3 * static_cast<std::size_t>(vn)];
                        const Vec3 N(q[0], q[1], q[2]);
                        const float len = glm::length(N);
                        if (!(len > 0.0f)) ++zeroNormals;
                        b.part.mesh.normals.push_back(len > 0.0f ? N / len : Vec3(0.0f, 1.0f, 0.0f));
                    }
                    if (vt >= 0) {
                        const float* t = &attrib.texcoords[2 * static_cast<std::size_t>(vt)];
                        b.part.mesh.uvs.emplace_back(t[0], t[1]);
                    }
                    auto [git, g] = b.groupOf.try_emplace(idx.vertex_index, static_cast<std::uint32_t>(b.groupOf.size()));
                    b.part.mesh.smoothGroup.push_back(git->second);
                }
                corners.push_back(vit->second);
            }
            b.part.mesh.addFace(corners);
            offset += n;
        }
    }
    if (builders.empty()) throw InputError(trf("mesh file '{}' has no polygons (only points or lines)", path));
    if (shortFaces)
        warnings->push_back(trnf("line {}: a face of fewer than 3 vertices has no surface and is left out ({} such face)",
                                 "line {}: a face of fewer than 3 vertices has no surface and is left out ({} such faces)", shortFaces,
                                 firstShortFace, shortFaces));
    // A normal of length 0 points nowhere: the file's normals are not used, eq. 10.9 gives them.
    if (zeroNormals) {
        for (auto& b : builders) b.part.mesh.normals.clear();
        notes->push_back(trnf("{} vertex normal ('vn') of length 0: eq. 10.9 gives the normals in place of the file's",
                              "{} vertex normals ('vn') of length 0: eq. 10.9 gives the normals in place of the file's", zeroNormals,
                              zeroNormals));
    }
    std::vector<ObjPart> parts;
    for (auto& b : builders) parts.push_back(std::move(b.part));
    return parts;
}

}  // namespace shadelab
