// shadelab/texture.h — diffuse textures: an image that gives Kd per pixel.
//
// A texture is stored as GL stores one: linear RGB floats (8-bit sRGB images decoded exactly),
// row 0 the image's bottom row, so that texture coordinate (s, t) = (0, 0) is the image's
// lower-left corner and t grows upwards (OBJ's and GL's convention; the glTF loader turns its
// top-left origin into this). Each texture carries its whole mip chain, computed once when it
// is made (a 2 × 2 box filter in linear light), and is sampled as GL samples with
// GL_LINEAR_MIPMAP_LINEAR minification and GL_LINEAR magnification (GL 2.1 §3.8.8): from the
// scale factor ρ, λ = log2 ρ; λ ≤ 0 is bilinear on level 0, else bilinear on levels ⌊λ⌋ and
// ⌊λ⌋ + 1, mixed by λ's fraction. The renderers compute ρ from the exact screen-space
// derivatives of (s·w, t·h) (docs/textures.md); the gl backend uploads these same levels.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <shadelab/math.h>

namespace shadelab {

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct TextureLevel {
    int width = 0, height = 0;
    std::vector<float> rgb;  ///< width × height × 3, linear, row 0 at the bottom
    Rgb texel(int x, int y) const {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

struct Texture {
    std::string name;  ///< the file it came from (messages, the probe)
    std::vector<TextureLevel> levels;  ///< level 0 the image, each next one half the size, down to 1 × 1
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    int width() const { return levels.empty() ? 0 : levels[0].width; }
    int height() const { return levels.empty() ? 0 : levels[0].height; }
};

/// The largest texture side and texel count a file may bring (refused when read).
inline constexpr int kMaxTextureSide = 16384;
inline constexpr std::size_t kMaxTextureTexels = std::size_t{1} << 25;  // 33,554,432: 8192 × 4096 (about 540 MB with its mips)

/// A texture from 8-bit pixels, rows top to bottom as image files store them, `channels` per
/// pixel (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA; alpha is not used). `srgb`: the values are
/// sRGB-encoded (colour images, glTF's baseColorTexture) and are decoded to linear.
std::shared_ptr<Texture> makeTexture(std::string name, int width, int height, int channels, const std::uint8_t* pixels,
                                           bool srgb = true);

/// Decodes a PNG (libpng) or JPEG (libjpeg) image held in memory, recognised by its first bytes.
/// Throws InputError naming `name` for another format, an unreadable image, or one past the
/// limits (read from its header, before any pixel is decoded).
std::shared_ptr<Texture> decodeTexture(const std::string& bytes, const std::string& name, bool srgb = true);

/// Reads and decodes an image file (a regular file of at most 1 GiB). Throws InputError.
std::shared_ptr<Texture> loadTexture(const std::string& path, bool srgb = true);

/// Whether `path`'s extension names an image format decodeTexture reads.
bool isImageFile(const std::string& path);

/// What one lookup did, for the probe.
struct TextureSample {
    Vec2 st{0.0f};       ///< the texture coordinates
    float rho = 0.0f;    ///< the scale factor ρ (texels per pixel)
    float lambda = 0.0f; ///< log2 ρ (−∞ for ρ = 0)
    int level = 0;       ///< the finer level read
    int level2 = 0;      ///< the coarser one (the same when only one is read)
    float mix = 0.0f;    ///< the coarser level's weight
    Rgb value{0.0f};     ///< the filtered colour (linear)
};

/// The filtered colour at (s, t) for scale factor ρ (see the file comment). A non-finite s or t
/// reads (0, 0); a non-finite ρ the coarsest level.
Rgb sampleTexture(const Texture& t, float s, float tc, float rho, TextureSample* info = nullptr);

/// GL's scale factor from the screen derivatives of (s, t):
/// ρ = max(√((w·∂s/∂x)² + (h·∂t/∂x)²), √((w·∂s/∂y)² + (h·∂t/∂y)²)) (GL 2.1 eq. 3.20).
float textureScale(const Texture& t, float dsdx, float dtdx, float dsdy, float dtdy);

}  // namespace shadelab
