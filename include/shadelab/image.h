// shadelab/image.h — an 8-bit RGB image, and a linear float one (the path tracer's radiance);
// row 0 is the top row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace shadelab {

/// An allocator of 64-byte-aligned storage: an image's rows then start on cache lines where
/// their length allows (a 1920-wide row is 90 lines), which lets the renderer write them with
/// streaming stores.
template <class T>
struct CacheAlignedAllocator {
    using value_type = T;
    static constexpr std::align_val_t kAlignment{64};
    CacheAlignedAllocator() = default;
    template <class U>
    constexpr CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
    void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlignment); }  // unsized: clang declares the sized form only with -fsized-deallocation
    friend bool operator==(const CacheAlignedAllocator&, const CacheAlignedAllocator&) { return true; }
};

/// An image's bytes: a std::vector on cache-aligned storage.
using ImageBytes = std::vector<std::uint8_t, CacheAlignedAllocator<std::uint8_t>>;

struct Image {
    int width = 0, height = 0;
    ImageBytes rgb;  ///< width·height·3 bytes, row-major from the top (64-byte aligned)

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
