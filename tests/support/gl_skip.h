#pragma once
/// The one way tests skip where no headless OpenGL 4.5 context can be made (CI runs the gl
/// half on llvmpipe; elsewhere it skips with the reason).

#include <string>

#include <gtest/gtest.h>

#include "exitance/gpu/gl_backend.h"

/// Skips the current test (returns from the calling function) without a GL context.
#define EXITANCE_SKIP_WITHOUT_GL()                                              \
    do {                                                                        \
        try {                                                                   \
            ::exitance::gpu::probe_gl();                                        \
        } catch (const ::exitance::gpu::GlError& e) {                           \
            GTEST_SKIP() << "no EGL/OpenGL 4.5 context: " << e.what();          \
        }                                                                       \
    } while (0)

namespace exitance::testing {

/// A test run once per backend name ("cpu", "gl"); the gl run skips without a context.
class PerBackend : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override {
        if (gl()) EXITANCE_SKIP_WITHOUT_GL();
    }
    [[nodiscard]] bool gl() const { return GetParam() == "gl"; }
};

}  // namespace exitance::testing
