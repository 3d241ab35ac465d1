// The GLSL kernels against their C++ twin (solver/form_factor.h instantiated in float): the
// same inputs must give the same numbers up to float rounding, so any larger difference in a
// backend comparison is a GPU bug, not arithmetic.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "exitance/gpu/gl_backend.h"
#include "../support/gl_skip.h"
#include "exitance/solver/form_factor.h"

namespace exitance::gpu {
namespace {

using glm::vec3;

TEST(GlslKernels, MatchTheCppTwinInFloat) {
    EXITANCE_SKIP_WITHOUT_GL();
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<KernelProbe> probes;
    for (int k = 0; k < 4000; ++k) {
        KernelProbe p;
        p.r = vec3(u(rng), u(rng), u(rng) - 1.5f);
        p.n = glm::normalize(vec3(u(rng), u(rng), 1.0f + std::abs(u(rng))));
        for (auto& v : p.p) v = vec3(u(rng), u(rng), 0.3f * u(rng));
        // Counter-clockwise from below (the receivers sit at z < 0): orient toward -z.
        if (glm::cross(p.p[1] - p.p[0], p.p[2] - p.p[0]).z > 0.0f) std::swap(p.p[1], p.p[2]);
        p.near_factor = k % 2 ? 100.0f : 2.0f;  // both sides of the near/far rule
        probes.push_back(p);
    }
    const std::vector<glm::vec4> gpu = evaluate_kernels(probes);
    ASSERT_EQ(gpu.size(), probes.size());
    int nonzero = 0;
    float worst[4] = {0, 0, 0, 0};
    for (std::size_t k = 0; k < probes.size(); ++k) {
        const KernelProbe& p = probes[k];
        const vec3 c = (p.p[0] + p.p[1] + p.p[2]) / 3.0f;
        const vec3 e = glm::cross(p.p[1] - p.p[0], p.p[2] - p.p[0]);
        const float area = 0.5f * glm::length(e);
        const vec3 ns = glm::normalize(e);
        const float exact = solver::form_factor_exact(p.r, p.n, p.p, 3);
        const float disc = solver::form_factor_disc(p.r, p.n, c, ns, area);
        const float rule = solver::form_factor(p.r, p.n, p.p, 3, c, ns, area, p.near_factor);
        const float omega = solver::solid_angle_triangle(p.r, p.p[0], p.p[1], p.p[2]);
        // Float rounding through a few dozen operations; GLSL leaves the precision of atan
        // unspecified and llvmpipe's differs from libm's by up to 7e-5 relative here (measured),
        // so 2e-4. A wrong edge, sign or clip is an O(1) difference.
        const float tol = 2e-4f;
        worst[0] = std::max(worst[0], std::abs(gpu[k].x - exact) / std::max(1e-2f, exact));
        worst[1] = std::max(worst[1], std::abs(gpu[k].y - disc) / std::max(1e-2f, disc));
        worst[2] = std::max(worst[2], std::abs(gpu[k].z - rule) / std::max(1e-2f, rule));
        worst[3] = std::max(worst[3], std::abs(gpu[k].w - omega) / std::max(1e-2f, omega));
        EXPECT_NEAR(gpu[k].x, exact, tol * std::max(1e-2f, exact)) << k;
        EXPECT_NEAR(gpu[k].y, disc, tol * std::max(1e-2f, disc)) << k;
        EXPECT_NEAR(gpu[k].z, rule, tol * std::max(1e-2f, rule)) << k;
        EXPECT_NEAR(gpu[k].w, omega, tol * std::max(1e-2f, omega)) << k;
        nonzero += exact > 0.0f ? 1 : 0;
    }
    EXPECT_GT(nonzero, 1000);
    std::printf("GLSL vs C++ float, worst relative difference: exact %.2e, disc %.2e, rule %.2e, "
                "solid angle %.2e\n", worst[0], worst[1], worst[2], worst[3]);
}

}  // namespace
}  // namespace exitance::gpu
