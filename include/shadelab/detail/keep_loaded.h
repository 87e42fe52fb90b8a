// Under AddressSanitizer only: keeps every shared library loaded right now loaded for the rest
// of the process (dlopen with RTLD_NOLOAD | RTLD_NODELETE on each). Mesa unloads its driver when
// a GL context closes; LeakSanitizer then reports the allocations the driver keeps from an
// "unknown module", which no suppression (tests/lsan.supp) can name. With the driver kept, its
// allocations are attributed to it and suppressed by name. Does nothing in ordinary builds.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define SHADELAB_KEEP_LOADED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHADELAB_KEEP_LOADED 1
#endif
#endif

#if SHADELAB_KEEP_LOADED
#include <dlfcn.h>
#include <link.h>

#include <cstddef>
#endif

namespace shadelab::detail {

inline void keepLoadedLibraries() {
#if SHADELAB_KEEP_LOADED
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void*) -> int {
            if (info->dlpi_name && info->dlpi_name[0]) dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
#endif
}

}  // namespace shadelab::detail
