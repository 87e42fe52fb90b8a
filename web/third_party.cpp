// The browser build compiles the header-only libraries' implementations here (the native build
// links Debian's shared libraries): tinyobjloader, tinygltf (its images go through shadelab's own
// callback, so without its stb_image), and stb_image's PNG reader with stb_image_write's PNG
// writer for shadelab's texture and image files (cmake/WebDependencies.cmake).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#define TINYGLTF_IMPLEMENTATION  // TINYGLTF_NO_STB_IMAGE(_WRITE) come with the target
#define TINYGLTF_NO_INCLUDE_JSON
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#include <stb/stb_image.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>
