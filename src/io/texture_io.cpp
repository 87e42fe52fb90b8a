// Texture files: images decoded by stb_image, checked against the limits before decoding.
#include <shadelab/texture.h>

#include <cctype>
#include <filesystem>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <stb_image.h>

#include <shadelab/error.h>
#include <shadelab/model.h>

namespace shadelab {

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

std::shared_ptr<Texture> decodeTexture(const std::string& bytes, const std::string& name, bool srgb) {
    if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw InputError(fmt::format("texture '{}': too large to decode", name));
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int size = static_cast<int>(bytes.size());
    int w = 0, h = 0, n = 0;
    // The size first, so that a header claiming 100,000² pixels is refused before any is decoded.
    if (!stbi_info_from_memory(data, size, &w, &h, &n))
        throw InputError(fmt::format("texture '{}': not an image shadelab can read (PNG, JPEG, BMP, TGA, GIF, PNM): {}", name,
                                     stbi_failure_reason() ? stbi_failure_reason() : "unknown format"));
    if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide ||
        static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMaxTextureTexels)
        throw InputError(fmt::format("texture '{}': {}×{} is outside the limits (sides 1..{}, at most {} texels)", name, w, h,
                                     kMaxTextureSide, kMaxTextureTexels));
    const int want = n >= 3 ? 3 : 1;
    stbi_uc* pixels = stbi_load_from_memory(data, size, &w, &h, &n, want);
    if (!pixels)
        throw InputError(fmt::format("texture '{}': cannot decode the image: {}", name,
                                     stbi_failure_reason() ? stbi_failure_reason() : "unknown error"));
    std::unique_ptr<stbi_uc, void (*)(void*)> hold(pixels, stbi_image_free);
    return makeTexture(name, w, h, want, pixels, srgb);
}

std::shared_ptr<Texture> loadTexture(const std::string& path, bool srgb) {
    return decodeTexture(readModelBytes(path, "texture"), path, srgb);
}

bool isImageFile(const std::string& path) {
    const std::string e = lower(std::filesystem::path(path).extension().string());
    return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tga" || e == ".gif" || e == ".pnm" || e == ".ppm" ||
           e == ".pgm";
}

}  // namespace shadelab
