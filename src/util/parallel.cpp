#include "util/parallel.h"

#if SHADELAB_WITH_TBB

#include <memory>
#include <mutex>

#include <tbb/global_control.h>

namespace shadelab::detail {

void allowParallelism(int threads) {
    static std::mutex mutex;
    static std::unique_ptr<tbb::global_control> control;
    const std::lock_guard lock(mutex);
    const auto wanted = static_cast<std::size_t>(threads);
    if (wanted <= tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)) return;
    control.reset();  // one control at a time: TBB takes the smallest of those alive
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, wanted);
}

}  // namespace shadelab::detail
#endif
