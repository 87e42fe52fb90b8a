// Parallel loops on a persistent oneTBB worker pool (a build without oneTBB,
// SHADELAB_WITH_TBB=OFF, runs every loop on the calling thread: the same results, one core).
//
// A WorkerPool is a task arena of N slots over TBB's process-wide threads: no thread is created
// per frame. `forEach(n, f)` hands out the indices 0..n−1 one at a time from an atomic counter
// to whichever slot is free, so each index is one unit of work (a chunk of vertices, of faces,
// a tile). Results must not depend on which slot ran an index — every caller writes disjoint
// outputs per index — so the output is the same for any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <type_traits>

#if SHADELAB_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace shadelab::detail {

#if SHADELAB_WITH_TBB

/// Lets TBB run at least `threads` threads in all (it allows one per core by default), so that
/// --threads N really runs N, even on fewer cores.
void allowParallelism(int threads);

class WorkerPool {
public:
    explicit WorkerPool(int threads) : threads_(threads < 1 ? 1 : threads), arena_((allowParallelism(threads_), threads_)) {}

    int threads() const { return threads_; }

    /// Which of the pool's slots (0..threads−1) the calling worker is.
    static int slot() {
        const int s = tbb::this_task_arena::current_thread_index();
        return s < 0 ? 0 : s;
    }

    /// f(i) for i in [0, n), on up to threads() workers; f(i, slot) when f takes two arguments.
    template <class F>
    void forEach(std::size_t n, F&& f) {
        if (n == 0) return;
        auto call = [&](std::size_t i) {
            if constexpr (std::is_invocable_v<F&, std::size_t, int>) f(i, slot());
            else f(i);
        };
        if (threads_ == 1 || n == 1) {
            arena_.execute([&] {
                for (std::size_t i = 0; i < n; ++i) call(i);
            });
            return;
        }
        std::atomic<std::size_t> next{0};
        const int workers = static_cast<int>(std::min<std::size_t>(n, static_cast<std::size_t>(threads_)));
        // One task per worker — a range split down to single tasks, which idle workers steal —
        // each pulling indices from the counter. (An integer-range parallel_for with
        // static_partitioner runs them one after the other here: its tasks are bound to
        // threads, and the caller drains the counter before the bound worker starts.)
        arena_.execute([&] {
            tbb::parallel_for(
                tbb::blocked_range<int>(0, workers, 1),
                [&](const tbb::blocked_range<int>&) {
                    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) call(i);
                },
                tbb::simple_partitioner());
        });
    }

private:
    int threads_;
    tbb::task_arena arena_;
};

#else  // one thread: the loops run in order on the caller

inline void allowParallelism(int) {}

class WorkerPool {
public:
    explicit WorkerPool(int) {}
    int threads() const { return 1; }
    static int slot() { return 0; }
    template <class F>
    void forEach(std::size_t n, F&& f) {
        for (std::size_t i = 0; i < n; ++i) {
            if constexpr (std::is_invocable_v<F&, std::size_t, int>) f(i, 0);
            else f(i);
        }
    }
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
