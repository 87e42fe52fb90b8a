// shadelab/obj.h — Wavefront OBJ meshes (through tinyobjloader) and their MTL materials.
//
// Faces keep their polygons (a quad stays one face). `v`, `vn`, `vt` and `f` are read; when every
// corner has a `vn` the file's normals are used, otherwise normals are left to eq. 10.9; when
// every corner has a `vt` the mesh has texture coordinates, and a material's `map_Kd` (relative
// to the OBJ's folder) is its diffuse texture.
// A file using several materials gives one part per material, in order of first use.
#pragma once

#include <cstddef>

#include <optional>
#include <string>
#include <vector>

#include <shadelab/model.h>

namespace shadelab {

/// One part of an OBJ file (a mesh of one material).
using ObjPart = ModelPart;

/// Loads an OBJ file. Throws InputError (with `what` naming the file) when it cannot be read
/// or parsed, or holds no faces.
std::vector<ObjPart> loadObj(const std::string& path, std::vector<std::string>* notes = nullptr,
                             std::vector<std::string>* warnings = nullptr);

/// An OBJ from bytes in memory (`name` for messages); `mtllib` files are read from `mtlDir`
/// (none when it is empty). The fuzzers' entry point.
/// `notes` receives what is not drawn (a texture that cannot be read or has no `vt`, lines and
/// points, statements tinyobjloader does not read, what it says itself); `warnings` what breaks
/// the format and was repaired or left out (faces of fewer than 3 vertices, normals of length 0).
std::vector<ObjPart> parseObj(const std::string& bytes, const std::string& name, const std::string& mtlDir,
                              std::vector<std::string>* notes = nullptr, std::vector<std::string>* warnings = nullptr);


}  // namespace shadelab
