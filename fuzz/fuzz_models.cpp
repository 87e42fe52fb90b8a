// libFuzzer targets: the model readers from bytes (OBJ/MTL, glTF/GLB, PLY, STL). Built once per
// format with SHADELAB_FUZZ_FORMAT set to 0 (OBJ), 1 (glTF), 2 (PLY) or 3 (STL). No file is
// read: external buffers and MTL files are refused when parsing from memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include <shadelab/error.h>
#include <shadelab/model.h>
#include <shadelab/obj.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
#if SHADELAB_FUZZ_FORMAT == 0
        (void)shadelab::parseObj(bytes, "fuzz.obj", "");
#elif SHADELAB_FUZZ_FORMAT == 1
        (void)shadelab::parseGltf(bytes, "fuzz.gltf", "");
#elif SHADELAB_FUZZ_FORMAT == 2
        (void)shadelab::parsePly(bytes, "fuzz.ply");
#else
        (void)shadelab::parseStl(bytes, "fuzz.stl");
#endif
    } catch (const shadelab::InputError&) {
    }
    return 0;
}
