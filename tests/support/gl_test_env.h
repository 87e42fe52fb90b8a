// GL tests run where a context can be made. Without one they skip, unless the environment
// variable SHADELAB_REQUIRE_GL is set (CI sets it), in which case they fail.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <shadelab/backend.h>
#include <shadelab/error.h>

namespace shadelab::test {

inline bool requireGl() {
    const char* v = std::getenv("SHADELAB_REQUIRE_GL");
    return v && *v && std::string(v) != "0";
}

}  // namespace shadelab::test

/// Makes a renderer for a GL backend into `var`, or skips the test (fails it, if GL is required).
#define SHADELAB_GL_RENDERER_OR_SKIP(var, backend)                                                  \
    std::unique_ptr<::shadelab::Renderer> var;                                                      \
    try {                                                                                           \
        var = ::shadelab::makeRenderer(backend, {});                                                \
    } catch (const ::shadelab::IoError& e) {                                                        \
        if (::shadelab::test::requireGl()) FAIL() << "SHADELAB_REQUIRE_GL is set: " << e.what();     \
        GTEST_SKIP() << e.what();                                                                   \
    }
