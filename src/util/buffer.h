// Frame memory that is allocated once and reused: a growable array of trivially copyable
// values whose pages are faulted in when it grows, not when a frame first writes them.
//
// A fresh page costs a fault, and on a virtual machine a fault is expensive (several µs for
// 4 KiB); a 1080p frame's buffers are thousands of pages. So a PodBuffer takes large blocks
// straight from mmap, asks for transparent huge pages (MADV_HUGEPAGE: one fault per 2 MiB)
// and touches every page at once; later frames find them resident. Capacity only grows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace shadelab::detail {

/// How many blocks of frame memory have been allocated so far (tests: a prepared frame adds none).
std::size_t frameAllocations();

/// Raw memory, touched before it is returned: mmap'd and huge-page-advised for sizes ≥ 1 MiB,
/// aligned new below.
void* allocateFrameMemory(std::size_t bytes);
void freeFrameMemory(void* p, std::size_t bytes);

template <class T>
class PodBuffer {
    static_assert(std::is_trivially_copyable_v<T>, "PodBuffer holds plain values");

public:
    PodBuffer() = default;
    PodBuffer(const PodBuffer&) = delete;
    PodBuffer& operator=(const PodBuffer&) = delete;
    PodBuffer(PodBuffer&& o) noexcept { swap(o); }
    PodBuffer& operator=(PodBuffer&& o) noexcept {
        swap(o);
        return *this;
    }
    ~PodBuffer() { release(); }

    /// Makes room for n values (keeping the current ones); new pages are touched now.
    void reserve(std::size_t n) {
        if (n <= capacity_) return;
        const std::size_t grown = std::max(n, capacity_ + capacity_ / 2);
        T* fresh = static_cast<T*>(allocateFrameMemory(grown * sizeof(T)));
        const std::size_t kept = size_;
        if (kept) std::memcpy(static_cast<void*>(fresh), data_, kept * sizeof(T));
        release();  // (which empties it)
        data_ = fresh;
        size_ = kept;
        capacity_ = grown;
    }
    /// n values; new ones are uninitialized.
    void resize(std::size_t n) {
        reserve(n);
        size_ = n;
    }
    void clear() { size_ = 0; }
    void push_back(const T& v) {
        if (size_ == capacity_) reserve(size_ + 1);
        data_[size_++] = v;
    }
    /// Room for one more value, returned uninitialized; commit it with `commit()`.
    T& next() {
        if (size_ == capacity_) reserve(size_ + 1);
        return data_[size_];
    }
    void commit() { ++size_; }

    T* data() { return data_; }
    const T* data() const { return data_; }
    std::size_t size() const { return size_; }
    std::size_t capacity() const { return capacity_; }
    bool empty() const { return size_ == 0; }
    T& operator[](std::size_t i) { return data_[i]; }
    const T& operator[](std::size_t i) const { return data_[i]; }
    T* begin() { return data_; }
    T* end() { return data_ + size_; }
    const T* begin() const { return data_; }
    const T* end() const { return data_ + size_; }

private:
    void release() {
        if (data_) freeFrameMemory(data_, capacity_ * sizeof(T));
        data_ = nullptr;
        capacity_ = size_ = 0;
    }
    void swap(PodBuffer& o) noexcept {
        std::swap(data_, o.data_);
        std::swap(size_, o.size_);
        std::swap(capacity_, o.capacity_);
    }

    T* data_ = nullptr;
    std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace shadelab::detail
