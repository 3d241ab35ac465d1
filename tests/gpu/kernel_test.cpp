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
    ASSERT_EQ(gpu.size(), 2 * probes.size());
    int nonzero = 0, front = 0;
    float worst[4] = {0, 0, 0, 0}, worst_front = 0.0f;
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
        const glm::vec4 g = gpu[2 * k], f = gpu[2 * k + 1];
        worst[0] = std::max(worst[0], std::abs(g.x - exact) / std::max(1e-2f, exact));
        worst[1] = std::max(worst[1], std::abs(g.y - disc) / std::max(1e-2f, disc));
        worst[2] = std::max(worst[2], std::abs(g.z - rule) / std::max(1e-2f, rule));
        worst[3] = std::max(worst[3], std::abs(g.w - omega) / std::max(1e-2f, omega));
        EXPECT_NEAR(g.x, exact, tol * std::max(1e-2f, exact)) << k;
        EXPECT_NEAR(g.y, disc, tol * std::max(1e-2f, disc)) << k;
        EXPECT_NEAR(g.z, rule, tol * std::max(1e-2f, rule)) << k;
        EXPECT_NEAR(g.w, omega, tol * std::max(1e-2f, omega)) << k;
        nonzero += exact > 0.0f ? 1 : 0;
        // The forms without clipping, where the triangle lies wholly in front of the receiver's
        // plane: the same sum as the clipping kernel (the same operations, so equal up to the
        // compiler's contraction: 1e-6), and so the C++ twin's.
        bool in_front = true;
        for (const vec3& v : p.p) in_front = in_front && glm::dot(v - p.r, p.n) > 0.0f;
        if (!in_front) continue;
        ++front;
        worst_front = std::max(worst_front, std::abs(f.x - g.x) / std::max(1e-2f, g.x));
        EXPECT_NEAR(f.x, g.x, 1e-6f * std::max(1e-2f, g.x)) << k;
        EXPECT_NEAR(f.y, g.z, 1e-6f * std::max(1e-2f, g.z)) << k;
        EXPECT_NEAR(f.x, exact, tol * std::max(1e-2f, exact)) << k;
    }
    EXPECT_GT(nonzero, 1000);
    EXPECT_GT(front, 1000);
    std::printf(
        "GLSL vs C++ float, worst relative difference: exact %.2e, disc %.2e, rule %.2e, "
        "solid angle %.2e; unclipped against clipping, %d in front: %.2e\n",
        worst[0], worst[1], worst[2], worst[3], front, worst_front);
}

}  // namespace
}  // namespace exitance::gpu
