#include <shadelab/model.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/obj.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

std::string extensionOf(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

}  // namespace

bool isModelFile(const std::string& path) {
    const std::string e = extensionOf(path);
    return e == ".obj" || e == ".gltf" || e == ".glb" || e == ".ply" || e == ".stl";
}

const char* modelExtensions() { return "obj, gltf, glb, ply, stl"; }

std::string readModelBytes(const std::string& path, const char* what) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);  // follows symlinks; a loop is an error here
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw InputError(trf("cannot open {} '{}': {}", trc("file kind", what), path, systemError(ec)));
    if (!fs::exists(st)) throw InputError(trf("cannot open {} '{}': no such file", trc("file kind", what), path));
    if (fs::is_directory(st)) throw InputError(trf("{} '{}' is a directory", trc("file kind", what), path));
    if (!fs::is_regular_file(st)) throw InputError(trf("{} '{}' is not a regular file (a device or a FIFO?)", trc("file kind", what), path));
    const auto size = fs::file_size(path, ec);
    if (ec) throw InputError(trf("cannot open {} '{}': {}", trc("file kind", what), path, systemError(ec)));
    if (size > kMaxMeshFileBytes)
        throw InputError(trf("{} '{}' is {} bytes, more than the {} GiB a model file may be", trc("file kind", what), path, size,
                                     kMaxMeshFileBytes >> 30));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(trf("cannot open {} '{}': {}", trc("file kind", what), path, systemError(errno)));
    std::string bytes(static_cast<std::size_t>(size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    if (static_cast<std::size_t>(in.gcount()) != size) throw InputError(trf("cannot read {} '{}'", trc("file kind", what), path));
    return bytes;
}

Model loadModel(const std::string& path) {
    const std::string e = extensionOf(path);
    if (e == ".gltf" || e == ".glb") return loadGltf(path);
    if (e == ".ply") return loadPly(path);
    if (e == ".stl") return loadStl(path);
    if (e == ".obj") {
        Model m;
        m.format = "obj";
        m.parts = loadObj(path, &m.notes, &m.warnings);
        return m;
    }
    throw InputError(trf("mesh file '{}': unknown model format '{}'; expected one of {}", path, e, modelExtensions()));
}

Model loadPly(const std::string& path) {
    Model m = parsePly(readModelBytes(path), path);
    if (m.textureFile.empty()) return m;
    if (m.parts.front().mesh.uvs.empty()) {
        m.notes.push_back(trf("TextureFile '{}' not used: the vertices have no texture coordinates (u, v)", m.textureFile));
        return m;
    }
    const std::filesystem::path p(path);
    try {
        m.parts.front().texture = loadTexture(((p.has_parent_path() ? p.parent_path() : std::filesystem::path(".")) / m.textureFile).string());
    } catch (const InputError& e) {
        m.notes.push_back(trf("TextureFile not used: {}", e.what()));
    }
    return m;
}
Model loadStl(const std::string& path) { return parseStl(readModelBytes(path), path); }

}  // namespace shadelab
