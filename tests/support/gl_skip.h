#pragma once
/// The one way tests skip where no headless OpenGL 4.5 context can be made (CI runs the gl
/// half on llvmpipe; elsewhere it skips with the reason).

#include <string>

#include <gtest/gtest.h>

#include "exitance/gpu/gl_backend.h"

/// Skips the current test (returns from the calling function) without a GL context.
#define EXITANCE_SKIP_WITHOUT_GL()                                     \
    do {                                                               \
        try {                                                          \
            ::exitance::gpu::probe_gl();                               \
        } catch (const ::exitance::gpu::GlError& e) {                  \
            GTEST_SKIP() << "no EGL/OpenGL 4.5 context: " << e.what(); \
        }                                                              \
    } while (0)
