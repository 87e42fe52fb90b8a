// The fuzz builds compile Debian's tinyobjloader and tinygltf from their headers here, with the
// fuzzer's coverage and sanitizers, so that libFuzzer is guided through their parsers too (the
// Debian shared libraries are not instrumented). The executable's definitions take precedence
// over the shared libraries' for every call, shadelab's included. Images are decoded by libpng
// and libjpeg (Debian's, not instrumented here; OSS-Fuzz fuzzes both); tinygltf's stb_image is
// left out (shadelab's glTF reader installs its own image callback).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_INCLUDE_JSON
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
