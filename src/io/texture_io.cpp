// Texture files: PNG through libpng's simplified API, JPEG through libjpeg(-turbo) — the two
// image formats glTF allows and the ones MTL files name — each checked against the limits from
// its header before any pixel is decoded. (stb_image was the first decoder here; its JPEG reader
// in Debian's copy writes past a Huffman table on a crafted file, which fuzz_texture found in
// seconds. libpng and libjpeg-turbo are fuzzed continuously by OSS-Fuzz.)
//
// The browser build (SHADELAB_IMAGES_STB: no libpng or libjpeg for WebAssembly) decodes PNG with
// stb_image's PNG reader alone and refuses JPEG, so that the reader with the known fault is not
// compiled in.
#include <shadelab/texture.h>

#ifdef SHADELAB_IMAGES_STB
#include <stb/stb_image.h>
#else
#include <png.h>
#include <jpeglib.h>
#endif

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/model.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

void checkSize(const std::string& name, unsigned long long w, unsigned long long h) {
    if (w == 0 || h == 0 || w > static_cast<unsigned long long>(kMaxTextureSide) || h > static_cast<unsigned long long>(kMaxTextureSide) ||
        w * h > kMaxTextureTexels)
        throw InputError(trf("texture '{}': {}×{} is outside the limits (sides 1..{}, at most {} texels)", name, w, h,
                                     kMaxTextureSide, kMaxTextureTexels));
}

#ifdef SHADELAB_IMAGES_STB
std::shared_ptr<Texture> decodePng(const std::string& bytes, const std::string& name, bool srgb) {
    int w = 0, h = 0, n = 0;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int size = static_cast<int>(std::min<std::size_t>(bytes.size(), std::numeric_limits<int>::max()));
    if (!stbi_info_from_memory(data, size, &w, &h, &n)) throw InputError(trf("texture '{}': cannot read the PNG: {}", name, stbi_failure_reason()));
    checkSize(name, static_cast<unsigned>(w), static_cast<unsigned>(h));
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(data, size, &w, &h, &n, 4), stbi_image_free);
    if (!pixels) throw InputError(trf("texture '{}': cannot decode the PNG: {}", name, stbi_failure_reason()));
    return makeTexture(name, w, h, 4, pixels.get(), srgb);
}

std::shared_ptr<Texture> decodeJpeg(const std::string&, const std::string& name, bool) {
    throw InputError(trf("texture '{}': JPEG textures are not read in the browser build (convert it to PNG)", name));
}
#else
std::shared_ptr<Texture> decodePng(const std::string& bytes, const std::string& name, bool srgb) {
    png_image img;
    std::memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
        throw InputError(trf("texture '{}': cannot read the PNG: {}", name, img.message));
    struct Free {
        png_image* p;
        ~Free() { png_image_free(p); }
    } hold{&img};
    checkSize(name, img.width, img.height);
    img.format = PNG_FORMAT_RGBA;  // 8-bit sRGB; the alpha channel is not used
    std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, pixels.data(), 0, nullptr))
        throw InputError(trf("texture '{}': cannot decode the PNG: {}", name, img.message));
    return makeTexture(name, static_cast<int>(img.width), static_cast<int>(img.height), 4, pixels.data(), srgb);
}

// libjpeg reports errors through a callback that must not return: it jumps back to the decoder,
// which holds nothing with a destructor between setjmp and the jump (the pixels are malloc'd).
struct JpegErrors {
    jpeg_error_mgr pub;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

void jpegFail(j_common_ptr c) {
    auto* e = reinterpret_cast<JpegErrors*>(c->err);
    (*c->err->format_message)(c, e->message);
    std::longjmp(e->jump, 1);
}

void jpegQuiet(j_common_ptr) {}  // warnings (a truncated file, corrupt data) are not printed

enum class JpegResult { Ok, Error, TooLarge };

// Decodes to malloc'd RGB rows, top to bottom; `message` says why not.
JpegResult decodeJpegRgb(const unsigned char* data, std::size_t size, int& width, int& height, unsigned char*& out, char* message) {
    jpeg_decompress_struct cinfo;
    JpegErrors err;
    cinfo.err = jpeg_std_error(&err.pub);
    err.pub.error_exit = jpegFail;
    err.pub.output_message = jpegQuiet;
    unsigned char* volatile pixels = nullptr;
    if (setjmp(err.jump)) {
        std::free(pixels);
        jpeg_destroy_decompress(&cinfo);
        std::snprintf(message, JMSG_LENGTH_MAX, "%s", err.message);
        return JpegResult::Error;
    }
    jpeg_create_decompress(&cinfo);
    jpeg_mem_src(&cinfo, data, static_cast<unsigned long>(size));
    jpeg_read_header(&cinfo, TRUE);
    width = static_cast<int>(std::min<JDIMENSION>(cinfo.image_width, std::numeric_limits<int>::max()));
    height = static_cast<int>(std::min<JDIMENSION>(cinfo.image_height, std::numeric_limits<int>::max()));
    if (cinfo.image_width == 0 || cinfo.image_height == 0 || cinfo.image_width > static_cast<JDIMENSION>(kMaxTextureSide) ||
        cinfo.image_height > static_cast<JDIMENSION>(kMaxTextureSide) ||
        static_cast<std::size_t>(cinfo.image_width) * cinfo.image_height > kMaxTextureTexels) {
        jpeg_destroy_decompress(&cinfo);
        return JpegResult::TooLarge;
    }
    cinfo.out_color_space = JCS_RGB;
    jpeg_start_decompress(&cinfo);
    const std::size_t row = static_cast<std::size_t>(cinfo.output_width) * 3;
    pixels = static_cast<unsigned char*>(std::malloc(row * cinfo.output_height));
    if (!pixels) {
        jpeg_destroy_decompress(&cinfo);
        std::snprintf(message, JMSG_LENGTH_MAX, "out of memory");
        return JpegResult::Error;
    }
    while (cinfo.output_scanline < cinfo.output_height) {
        JSAMPROW r = pixels + row * cinfo.output_scanline;
        jpeg_read_scanlines(&cinfo, &r, 1);
    }
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
    out = pixels;
    return JpegResult::Ok;
}

std::shared_ptr<Texture> decodeJpeg(const std::string& bytes, const std::string& name, bool srgb) {
    int w = 0, h = 0;
    unsigned char* pixels = nullptr;
    char message[JMSG_LENGTH_MAX] = "";
    const JpegResult r = decodeJpegRgb(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), w, h, pixels, message);
    if (r == JpegResult::TooLarge) checkSize(name, static_cast<unsigned>(w), static_cast<unsigned>(h));
    if (r != JpegResult::Ok) throw InputError(trf("texture '{}': cannot decode the JPEG: {}", name, message));
    std::unique_ptr<unsigned char, void (*)(void*)> hold(pixels, std::free);
    return makeTexture(name, w, h, 3, pixels, srgb);
}

#endif  // SHADELAB_IMAGES_STB

}  // namespace

std::shared_ptr<Texture> decodeTexture(const std::string& bytes, const std::string& name, bool srgb) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
    if (bytes.size() >= 8 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0) return decodePng(bytes, name, srgb);
    if (bytes.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return decodeJpeg(bytes, name, srgb);
    throw InputError(trf("texture '{}': not a PNG or JPEG image (shadelab reads those two; convert others)", name));
}

std::shared_ptr<Texture> loadTexture(const std::string& path, bool srgb) {
    return decodeTexture(readModelBytes(path, NC_("file kind", "texture")), path, srgb);
}

bool isImageFile(const std::string& path) {
    const std::string e = lower(std::filesystem::path(path).extension().string());
    return e == ".png" || e == ".jpg" || e == ".jpeg";
}

}  // namespace shadelab
