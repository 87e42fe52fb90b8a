#include "util/buffer.h"

#include <atomic>
#include <cstring>

#include <sys/mman.h>
#include <unistd.h>

namespace shadelab::detail {

namespace {

constexpr std::size_t kLarge = std::size_t{1} << 20;
constexpr std::size_t kHugePage = std::size_t{2} << 20;

std::size_t roundUp(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

std::atomic<std::size_t> allocations{0};

}  // namespace

std::size_t frameAllocations() { return allocations.load(std::memory_order_relaxed); }

void* allocateFrameMemory(std::size_t bytes) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (bytes < kLarge) {
        void* p = ::operator new(bytes, std::align_val_t{64});
        std::memset(p, 0, bytes);  // touched now, not by the first frame
        return p;
    }
    // Map 2 MiB more than needed so the block can start on a huge-page boundary; the map is
    // released whole in freeFrameMemory (munmap of the aligned range plus the slack).
    const std::size_t length = roundUp(bytes, kHugePage);
    void* raw = mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = roundUp(base, kHugePage);
    if (aligned > base) munmap(raw, aligned - base);
    const std::uintptr_t end = aligned + length, mapEnd = base + length + kHugePage;
    if (mapEnd > end) munmap(reinterpret_cast<void*>(end), mapEnd - end);
    void* p = reinterpret_cast<void*>(aligned);
    madvise(p, length, MADV_HUGEPAGE);  // advisory: without THP it is 4 KiB pages, just slower to fault
    // Touch every page now (one write per 4 KiB), so no frame pays for the faults.
    const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    for (std::size_t off = 0; off < length; off += page) static_cast<volatile char*>(p)[off] = 0;
    return p;
}

void freeFrameMemory(void* p, std::size_t bytes) {
    if (bytes < kLarge) {
        ::operator delete(p, std::align_val_t{64});
        return;
    }
    munmap(p, roundUp(bytes, kHugePage));
}

}  // namespace shadelab::detail
