// shadelab/image.h — an 8-bit RGB image, and a linear float one (the path tracer's radiance);
// row 0 is the top row.
#pragma once

#include <cstdint>
#include <vector>

namespace shadelab {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  ///< width·height·3 bytes, row-major from the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
    std::uint8_t* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
    const std::uint8_t* pixel(int x, int y) const {
        return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
    }
};

/// Linear RGB radiance, three floats per pixel: the path tracer's image before encoding.
struct LinearImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  ///< width·height·3 floats, row-major from the top
    LinearImage() = default;
    LinearImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0.0f) {}
    float* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
    const float* pixel(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

}  // namespace shadelab
