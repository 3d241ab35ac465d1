#pragma once
/// The OpenGL 4.5 shooting backend (docs/design.md §4.2): radiosity and unshot energy in float
/// textures, visibility from ONE stereographic projection per shot into an item buffer, per-
/// texel form factors in a compute pass, shooter selection by a GPU reduction.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "exitance/solver/backend.h"

namespace exitance::gpu {

/// No EGL display or OpenGL 4.5 core context could be made, or a shader failed to build.
class GlError : public solver::BackendError {
public:
    using solver::BackendError::BackendError;
};

/// What `exitance info` prints about the GL context.
struct GlInfo {
    std::string platform;  ///< "EGL device" or "EGL surfaceless (Mesa)"
    std::string vendor, renderer, version;
};

/// Makes a headless context and reports it; throws GlError with the reason when none can be made.
GlInfo probe_gl();

/// Item-buffer resolution and other GL knobs.
struct GlOptions {
    int item_buffer_size = 1024;  ///< pixels per side of the stereographic item buffer
};

/// Creates the GL backend; throws GlError when no context can be made.
std::unique_ptr<solver::ShootingBackend> make_gl_backend(const GlOptions& options = {});

}  // namespace exitance::gpu

namespace exitance::gpu {

/// One evaluation of the GLSL kernels: receiver r with normal n, triangle p[3].
struct KernelProbe {
    glm::vec3 r{0.0f}, n{0.0f, 0.0f, 1.0f};
    glm::vec3 p[3];
    float near_factor = 100.0f;
};

/// The GLSL twins of solver/form_factor.h evaluated on the GPU, for conformance tests: per
/// probe {form_factor_exact, form_factor_disc, form_factor, solid_angle_triangle}, then
/// {form_factor_exact_front, form_factor_front, 0, 0} (the forms for a triangle wholly in front
/// of the receiver's plane, meaningful only there).
std::vector<glm::vec4> evaluate_kernels(const std::vector<KernelProbe>& probes);

}  // namespace exitance::gpu
