// libFuzzer targets: the model readers from bytes (OBJ/MTL, glTF/GLB, PLY, STL) and the texture
// decoder. Built once per format with SHADELAB_FUZZ_FORMAT set to 0 (OBJ), 1 (glTF), 2 (PLY),
// 3 (STL) or 4 (an image: decoded, then looked up across its levels). No file is read: external
// buffers and MTL files are refused when parsing from memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include <shadelab/error.h>
#include <shadelab/model.h>
#include <shadelab/obj.h>
#include <shadelab/texture.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
#if SHADELAB_FUZZ_FORMAT == 0
        (void)shadelab::parseObj(bytes, "fuzz.obj", "");
#elif SHADELAB_FUZZ_FORMAT == 1
        (void)shadelab::parseGltf(bytes, "fuzz.gltf", "");
#elif SHADELAB_FUZZ_FORMAT == 2
        (void)shadelab::parsePly(bytes, "fuzz.ply");
#elif SHADELAB_FUZZ_FORMAT == 4
        auto t = shadelab::decodeTexture(bytes, "fuzz.png");
        const shadelab::Wrap wraps[] = {shadelab::Wrap::Repeat, shadelab::Wrap::ClampToEdge, shadelab::Wrap::MirroredRepeat};
        for (int w = 0; w < 3; ++w) {
            t->wrapS = wraps[w];
            t->wrapT = wraps[(w + 1) % 3];
            for (const float rho : {0.0f, 0.7f, 3.0f, 1e6f})
                for (const float s : {-1.5f, 0.0f, 0.37f, 1.0f, 1e8f}) (void)shadelab::sampleTexture(*t, s, 1.0f - s, rho);
        }
#else
        (void)shadelab::parseStl(bytes, "fuzz.stl");
#endif
    } catch (const shadelab::InputError&) {
    }
    return 0;
}
