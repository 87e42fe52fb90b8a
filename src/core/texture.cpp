// Textures: the mip chain and GL's filtered lookup (texture.h). Decoding is in src/io/texture_io.cpp.
#include <shadelab/texture.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <shadelab/error.h>

#include "util/i18n_text.h"

namespace shadelab {

namespace {

// The exact sRGB decoding of the 256 byte values (IEC 61966-2-1), in double, rounded once.
const std::array<float, 256>& srgbTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) {
            const double c = i / 255.0;
            t[static_cast<std::size_t>(i)] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
        }
        return t;
    }();
    return table;
}

// The next level: each texel the mean of the 2 × 2 texels above it (the last row or column
// repeated where the size is odd), in linear light.
TextureLevel halve(const TextureLevel& a) {
    TextureLevel b;
    b.width = std::max(1, a.width / 2);
    b.height = std::max(1, a.height / 2);
    b.rgb.resize(3 * static_cast<std::size_t>(b.width) * static_cast<std::size_t>(b.height));
    for (int y = 0; y < b.height; ++y)
        for (int x = 0; x < b.width; ++x) {
            const int x0 = std::min(2 * x, a.width - 1), x1 = std::min(2 * x + 1, a.width - 1);
            const int y0 = std::min(2 * y, a.height - 1), y1 = std::min(2 * y + 1, a.height - 1);
            const Rgb m = ((a.texel(x0, y0) + a.texel(x1, y0)) + (a.texel(x0, y1) + a.texel(x1, y1))) * 0.25f;
            const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(b.width) + static_cast<std::size_t>(x));
            b.rgb[i] = m.r, b.rgb[i + 1] = m.g, b.rgb[i + 2] = m.b;
        }
    return b;
}

int wrapIndex(int i, int n, Wrap w) {
    switch (w) {
        case Wrap::Repeat: return ((i % n) + n) % n;
        case Wrap::ClampToEdge: return std::clamp(i, 0, n - 1);
        case Wrap::MirroredRepeat: {
            const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
            return m < n ? m : 2 * n - 1 - m;
        }
    }
    return 0;
}

// The coordinate brought into one period of its wrap mode (so that s·w fits an int).
float reduce(float s, Wrap w) {
    if (!std::isfinite(s)) return 0.0f;
    switch (w) {
        case Wrap::Repeat: return s - std::floor(s);
        case Wrap::MirroredRepeat: return s - 2.0f * std::floor(0.5f * s);
        case Wrap::ClampToEdge: return std::clamp(s, -1.0f, 2.0f);
    }
    return s;
}

// Bilinear filtering on one level (GL 2.1 eq. 3.25): i0 = ⌊s·w − ½⌋, α its fraction.
Rgb bilinear(const Texture& t, const TextureLevel& l, float s, float tc) {
    const float x = s * static_cast<float>(l.width) - 0.5f, y = tc * static_cast<float>(l.height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float a = x - fx, b = y - fy;
    const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
    const int xa = wrapIndex(i0, l.width, t.wrapS), xb = wrapIndex(i0 + 1, l.width, t.wrapS);
    const int ya = wrapIndex(j0, l.height, t.wrapT), yb = wrapIndex(j0 + 1, l.height, t.wrapT);
    return ((1.0f - a) * (1.0f - b)) * l.texel(xa, ya) + (a * (1.0f - b)) * l.texel(xb, ya) + ((1.0f - a) * b) * l.texel(xa, yb) +
           (a * b) * l.texel(xb, yb);
}

}  // namespace

std::shared_ptr<Texture> makeTexture(std::string name, int width, int height, int channels, const std::uint8_t* pixels,
                                           bool srgb) {
    if (width <= 0 || height <= 0 || width > kMaxTextureSide || height > kMaxTextureSide ||
        static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxTextureTexels)
        throw InputError(fillFields(tr("texture '{}': {}×{} is outside the limits (sides 1..{}, at most {} texels)"),
                                    {name, std::to_string(width), std::to_string(height), std::to_string(kMaxTextureSide),
                                     std::to_string(kMaxTextureTexels)}));
    if (channels < 1 || channels > 4)
        throw InputError(fillFields(tr("texture '{}': {} channels (expected 1 to 4)"), {name, std::to_string(channels)}));
    auto t = std::make_shared<Texture>();
    t->name = std::move(name);
    TextureLevel base;
    base.width = width;
    base.height = height;
    base.rgb.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    const auto& table = srgbTable();
    auto decode = [&](std::uint8_t v) { return srgb ? table[v] : static_cast<float>(v) / 255.0f; };
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = pixels + static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width) * channels;
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = row + static_cast<std::size_t>(x) * channels;
            const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
            if (channels >= 3) {
                base.rgb[i] = decode(p[0]), base.rgb[i + 1] = decode(p[1]), base.rgb[i + 2] = decode(p[2]);
            } else {
                base.rgb[i] = base.rgb[i + 1] = base.rgb[i + 2] = decode(p[0]);
            }
        }
    }
    t->levels.push_back(std::move(base));
    while (t->levels.back().width > 1 || t->levels.back().height > 1) t->levels.push_back(halve(t->levels.back()));
    return t;
}

float textureScale(const Texture& t, float dsdx, float dtdx, float dsdy, float dtdy) {
    const float w = static_cast<float>(t.width()), h = static_cast<float>(t.height());
    const float ux = w * dsdx, vx = h * dtdx, uy = w * dsdy, vy = h * dtdy;
    return std::sqrt(std::max(ux * ux + vx * vx, uy * uy + vy * vy));
}

Rgb sampleTexture(const Texture& t, float s, float tc, float rho, TextureSample* info) {
    const int q = static_cast<int>(t.levels.size()) - 1;
    const float lambda = std::isnan(rho) ? std::numeric_limits<float>::infinity() : std::log2(std::max(rho, 0.0f));
    const float rs = reduce(s, t.wrapS), rt = reduce(tc, t.wrapT);
    int d1 = 0, d2 = 0;
    float mix = 0.0f;
    Rgb c;
    if (!(lambda > 0.0f)) {  // magnification: GL_LINEAR on level 0
        c = bilinear(t, t.levels[0], rs, rt);
    } else if (lambda >= static_cast<float>(q)) {
        d1 = d2 = q;
        c = bilinear(t, t.levels[static_cast<std::size_t>(q)], rs, rt);
    } else {  // GL_LINEAR_MIPMAP_LINEAR: levels ⌊λ⌋ and ⌊λ⌋ + 1
        d1 = static_cast<int>(std::floor(lambda));
        d2 = d1 + 1;
        mix = lambda - static_cast<float>(d1);
        const Rgb a = bilinear(t, t.levels[static_cast<std::size_t>(d1)], rs, rt);
        const Rgb b = bilinear(t, t.levels[static_cast<std::size_t>(d2)], rs, rt);
        c = (1.0f - mix) * a + mix * b;
    }
    if (info) *info = {{s, tc}, rho, lambda, d1, d2, mix, c};
    return c;
}

}  // namespace shadelab
