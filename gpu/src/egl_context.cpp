#include "egl_context.h"

#include <cstring>
#include <vector>

#include <EGL/eglext.h>
#include <fmt/format.h>

#include "exitance/gpu/gl_backend.h"

namespace exitance::gpu {
namespace {

/// Tries to initialise `display` and create a 4.5 core context on it.
EGLContext try_context(EGLDisplay display, std::string& why) {
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
        why = fmt::format("eglInitialize failed (0x{:x})", eglGetError());
        return EGL_NO_CONTEXT;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        why = "eglBindAPI(EGL_OPENGL_API) failed";
        return EGL_NO_CONTEXT;
    }
    // No surface is ever made: ask for a pbuffer-capable config (the default asks for window
    // surfaces, which headless platforms lack), or none at all where EGL_KHR_no_config_context
    // allows it.
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) {
        const char* ext = eglQueryString(display, EGL_EXTENSIONS);
        if (!ext || !std::strstr(ext, "EGL_KHR_no_config_context")) {
            why = "no EGL config with OpenGL rendering";
            return EGL_NO_CONTEXT;
        }
        config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      4,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      5,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
    if (ctx == EGL_NO_CONTEXT) {
        why = fmt::format("no OpenGL 4.5 core context (0x{:x})", eglGetError());
        return EGL_NO_CONTEXT;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        why = fmt::format("eglMakeCurrent without a surface failed (0x{:x})", eglGetError());
        eglDestroyContext(display, ctx);
        return EGL_NO_CONTEXT;
    }
    return ctx;
}

}  // namespace

EglContext::EglContext() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    std::vector<std::string> tried;
    std::string why;
    if (get_platform_display && query_devices) {
        EGLDeviceEXT devices[16];
        EGLint n = 0;
        if (query_devices(16, devices, &n)) {
            for (EGLint k = 0; k < n && context_ == EGL_NO_CONTEXT; ++k) {
                display_ = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr);
                context_ = try_context(display_, why);
                if (context_ != EGL_NO_CONTEXT) {
                    platform_ = fmt::format("EGL device {}", k);
                } else {
                    tried.push_back(fmt::format("EGL device {}: {}", k, why));
                    if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
                }
            }
        } else {
            tried.push_back("EGL_EXT_platform_device: eglQueryDevicesEXT failed");
        }
    } else {
        tried.push_back("EGL_EXT_platform_device: not available");
    }
    if (context_ == EGL_NO_CONTEXT && get_platform_display) {
        display_ =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        context_ = try_context(display_, why);
        if (context_ != EGL_NO_CONTEXT) {
            platform_ = "EGL surfaceless (Mesa)";
        } else {
            tried.push_back("EGL_MESA_platform_surfaceless: " + why);
        }
    }
    if (context_ == EGL_NO_CONTEXT) {
        std::string all;
        for (const auto& t : tried) all += (all.empty() ? "" : "; ") + t;
        throw GlError("no headless OpenGL 4.5 context could be made: " + all);
    }
}

EglContext::~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

}  // namespace exitance::gpu
