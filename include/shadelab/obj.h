// shadelab/obj.h — Wavefront OBJ meshes (through tinyobjloader) and their MTL materials.
//
// Faces keep their polygons (a quad stays one face). `v`, `vn` and `f` are read; when every
// corner has a `vn` the file's normals are used, otherwise normals are left to eq. 10.9.
// A file using several materials gives one part per material, in order of first use.
#pragma once

#include <cstddef>

#include <optional>
#include <string>
#include <vector>

#include <shadelab/material.h>
#include <shadelab/mesh.h>

namespace shadelab {

struct ObjPart {
    Mesh mesh;  ///< normals empty when the file has none for some corner
    std::optional<Material> material;  ///< from the MTL (Ka, Kd, Ks, Ns, Ke), if any
    std::string materialName;
};

/// Loads an OBJ file. Throws InputError (with `what` naming the file) when it cannot be read
/// or parsed, or holds no faces.
std::vector<ObjPart> loadObj(const std::string& path);

/// The largest OBJ file loadObj reads (1 GiB; a regular file, not a device or a FIFO).
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{1} << 30;

}  // namespace shadelab
