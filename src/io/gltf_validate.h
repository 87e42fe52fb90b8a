// glTF 2.0's rules, checked on the JSON before tinygltf reads it (tinygltf passes over a value
// of the wrong type as if it were absent). What breaks the format's structure — a value of the
// wrong JSON type, a required property missing, an index or an enum out of range, an accessor
// outside its buffer view, a view outside its buffer — is refused: InputError
// "FILE:LINE:COLUMN: POINTER: what", POINTER the value's JSON pointer (materials/0/normalTexture/scale).
// What can be repaired without guessing — a factor outside its range, a rotation that is not
// a unit quaternion, both a matrix and TRS — is a warning: the pointer, what was wrong and what
// is used instead. What is valid glTF that shadelab does not draw (other textures than the base
// colour, alpha, animations, unknown properties) is a note. docs/models.md has the table.
#pragma once

#include <string>
#include <vector>

namespace shadelab::detail {

struct GltfFindings {
    std::vector<std::string> warnings;  ///< "POINTER: what was wrong; what is used instead"
    std::vector<std::string> notes;     ///< "POINTER: what is not drawn"
};

/// Checks the JSON of a .gltf text or of a .glb's JSON chunk (`bytes` the whole file; `file`
/// for messages). A GLB whose chunks cannot be found is left to tinygltf's own message.
/// Throws InputError at the first violation of a refused class.
GltfFindings validateGltf(const std::string& bytes, const std::string& file);

}  // namespace shadelab::detail
