// Parallel loops on a persistent oneTBB worker pool (a build without oneTBB,
// SHADELAB_WITH_TBB=OFF, runs every loop on the calling thread: the same results, one core).
//
// A WorkerPool is a task arena of N slots over TBB's process-wide threads: no thread is created
// per frame. `forEach(n, f)` runs f on the indices 0..n−1, each index one unit of work (a chunk
// of vertices, of faces, a tile). Results must not depend on which slot ran an index — every
// caller writes disjoint outputs per index — so the output is the same for any thread count.
//
// Which slot runs an index is nearly the same from one call to the next: slot s owns the s-th
// of N contiguous ranges of [0, n) and takes its indices from the front; a slot whose range is
// empty takes from the back of the others'. So the chunk of vertices a slot transformed is, as
// a rule, the one whose triangles it sets up, and a frame's chunks and tiles go to the cores
// that held their data the frame before. Handing out indices from one shared counter instead
// gave each stage's data to either core by chance: on 2 threads a frame of the 1M sphere took
// 12.5 ms that way and 11.1 ms this way (docs/rasterizer.md "Where the time goes").
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

#if SHADELAB_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace shadelab::detail {

/// forEach's default `last`: nothing.
struct NoLast {
    void operator()(int) const {}
};

#if SHADELAB_WITH_TBB

/// Lets TBB run at least `threads` threads in all (it allows one per core by default), so that
/// --threads N really runs N, even on fewer cores.
void allowParallelism(int threads);

class WorkerPool {
public:
    explicit WorkerPool(int threads)
        : threads_(threads < 1 ? 1 : threads),
          ranges_(std::make_unique<Range[]>(static_cast<std::size_t>(threads_))),
          arena_((allowParallelism(threads_), threads_)) {}

    int threads() const { return threads_; }

    /// Which of the pool's slots (0..threads−1) the calling worker is.
    static int slot() {
        const int s = tbb::this_task_arena::current_thread_index();
        return s < 0 ? 0 : s;
    }

    /// f(i) for i in [0, n) (n < 2³²), on up to threads() workers; f(i, slot) when f takes two
    /// arguments. `last(slot)` runs on each worker that ran any index, after its last one (the
    /// tile stage orders its streaming stores there, once per worker instead of once per tile).
    template <class F, class G = NoLast>
    void forEach(std::size_t n, F&& f, G&& last = {}) {
        if (n == 0) return;
        auto call = [&](std::size_t i, int slot) {
            if constexpr (std::is_invocable_v<F&, std::size_t, int>) f(i, slot);
            else f(i);
        };
        if (threads_ == 1 || n == 1) {
            arena_.execute([&] {
                const int s = slot();
                for (std::size_t i = 0; i < n; ++i) call(i, s);
                last(s);
            });
            return;
        }
        const int workers = static_cast<int>(std::min<std::size_t>(n, static_cast<std::size_t>(threads_)));
        const std::size_t ranges = static_cast<std::size_t>(threads_);
        for (std::size_t r = 0; r < ranges; ++r) ranges_[r].reset(r * n / ranges, (r + 1) * n / ranges);
        // One task per worker — a range split down to single tasks, which idle workers steal.
        // (An integer-range parallel_for with static_partitioner runs them one after the other
        // here: its tasks are bound to threads, and the caller takes every index before the
        // bound worker starts.)
        arena_.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<int>(0, workers, 1),
                [&](const tbb::blocked_range<int>&) {
                    const int s = slot();  // in [0, threads): the range it owns
                    const std::size_t own = static_cast<std::size_t>(s);
                    bool ran = false;
                    // A slot's own indices four to a claim: a claim is a locked instruction, which
                    // waits for the tile stage's streaming stores to drain (one per tile cost the
                    // 80k sphere 3 % of its frame on 2 threads).
                    for (std::size_t i, c; (c = ranges_[own].takeFront(i, 4)) > 0; ran = true)
                        for (std::size_t j = 0; j < c; ++j) call(i + j, s);
                    for (std::size_t k = 1; k < ranges; ++k)
                        for (std::size_t i; ranges_[(own + k) % ranges].takeBack(i); ran = true) call(i, s);
                    if (ran) last(s);
                },
                tbb::simple_partitioner());
        });
    }

    /// Returns once every slot has a thread running in it, or after `limit`. A worker that sat
    /// idle (while the scene loaded, or another program ran) is asleep, and the call that
    /// wakes it runs on fewer threads until it arrives: `CpuRenderer::prepare` calls this last,
    /// so that the first frame starts with every worker awake.
    void wake(std::chrono::microseconds limit = std::chrono::microseconds(20000)) {
        if (threads_ == 1) return;
        std::atomic<int> arrived{0};
        const auto deadline = std::chrono::steady_clock::now() + limit;
        forEach(static_cast<std::size_t>(threads_), [&](std::size_t) {
            arrived.fetch_add(1);
            while (arrived.load() < threads_ && std::chrono::steady_clock::now() < deadline) {
            }
        });
    }

private:
    // Indices [front, back) not yet taken, in one word: front | back << 32.
    struct alignas(64) Range {
        std::atomic<std::uint64_t> word{0};
        void reset(std::size_t front, std::size_t back) {
            word.store(std::uint64_t{front} | std::uint64_t{back} << 32, std::memory_order_relaxed);
        }
        // Up to `most` indices from the front, as one claim: i, i + 1, … (the count is returned).
        std::size_t takeFront(std::size_t& i, std::uint64_t most) {
            std::uint64_t w = word.load(std::memory_order_relaxed);
            for (;;) {
                const std::uint64_t front = w & 0xFFFFFFFFu, end = w >> 32;
                if (front >= end) return 0;
                const std::uint64_t count = std::min(end - front, most);
                if (word.compare_exchange_weak(w, w + count, std::memory_order_relaxed)) {
                    i = static_cast<std::size_t>(front);
                    return static_cast<std::size_t>(count);
                }
            }
        }
        // One index from the back (a slot whose own range is empty helps another).
        bool takeBack(std::size_t& i) {
            std::uint64_t w = word.load(std::memory_order_relaxed);
            for (;;) {
                const std::uint64_t front = w & 0xFFFFFFFFu, end = w >> 32;
                if (front >= end) return false;
                if (word.compare_exchange_weak(w, w - (std::uint64_t{1} << 32), std::memory_order_relaxed)) {
                    i = static_cast<std::size_t>(end - 1);
                    return true;
                }
            }
        }
    };

    int threads_;
    std::unique_ptr<Range[]> ranges_;  // one per slot; forEach is not reentrant
    tbb::task_arena arena_;
};

#else  // one thread: the loops run in order on the caller

inline void allowParallelism(int) {}

class WorkerPool {
public:
    explicit WorkerPool(int) {}
    int threads() const { return 1; }
    static int slot() { return 0; }
    template <class F, class G = NoLast>
    void forEach(std::size_t n, F&& f, G&& last = {}) {
        for (std::size_t i = 0; i < n; ++i) {
            if constexpr (std::is_invocable_v<F&, std::size_t, int>) f(i, 0);
            else f(i);
        }
        if (n > 0) last(0);
    }
    void wake(std::chrono::microseconds = {}) {}
};

#endif

/// For one-off loops outside a renderer: a pool of `threads` for this call.
template <class F>
void parallelFor(std::size_t count, int threads, std::size_t grain, F&& f) {
    if (count == 0) return;
    grain = grain < 1 ? 1 : grain;
    const std::size_t chunks = (count + grain - 1) / grain;
    WorkerPool pool(threads);
    pool.forEach(chunks, [&](std::size_t c) { f(c * grain, std::min(count, (c + 1) * grain)); });
}

}  // namespace shadelab::detail
