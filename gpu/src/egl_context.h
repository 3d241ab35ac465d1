#pragma once
/// A headless OpenGL 4.5 core context through EGL, without any window or surface:
/// EGL_EXT_platform_device first (NVIDIA and other GPUs), EGL_MESA_platform_surfaceless as
/// fallback (Mesa llvmpipe, how CI runs it).

#include <string>

#include <EGL/egl.h>

namespace exitance::gpu {

class EglContext {
public:
    /// Makes the context current on this thread; throws GlError with every reason tried.
    EglContext();
    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    [[nodiscard]] const std::string& platform() const { return platform_; }

private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    std::string platform_;
};

}  // namespace exitance::gpu
