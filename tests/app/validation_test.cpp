// The conformance suite: V1-V5 of docs/validation.md end to end, through the same pipeline as
// `exitance solve`, on every backend (cpu, and gl where an EGL context can be made), with
// every grid point checked against its closed form. Then gl against cpu on the office.

#include <cmath>
#include <tuple>
#include <string>

#include <gtest/gtest.h>

#include "exitance/gpu/gl_backend.h"
#include "pipeline.h"
#include "../support/case_run.h"
#include "../support/gl_skip.h"
#include "../support/per_backend.h"
#include "../support/scene_builders.h"

namespace exitance::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

using testing::CaseRun;
using testing::solve_case;

/// Illuminance on the floor from an isotropic point source at height h, horizontal distance s.
double point_source_lux(double flux, double h, double s) {
    return flux / (4 * kPi) * h / std::pow(h * h + s * s, 1.5);
}

using testing::expect_all_checks_pass;

/// Runs on each backend; gl skips cleanly where no headless context can be made.
class Conformance : public testing::PerBackend {
protected:
    /// What rounding leaves where the answer is exact (docs/validation.md, "Tolerances and what
    /// they bound"): float on the GPU, 1.0e-7 to 1.2e-7 measured on V1's and V4's points (gl,
    /// llvmpipe), 1e-6 its bound; double on the cpu, 3e-16 measured, 1e-12.
    [[nodiscard]] double rounding() const { return gl() ? 1e-6 : 1e-12; }
};

TEST_P(Conformance, V1PointSourceEveryGridPoint) {
    const CaseRun r = solve_case("validation/v1_point_source.toml", GetParam());
    ASSERT_EQ(r.s.grids.size(), 1u);
    const solver::GridResult& g = r.s.grids[0];
    ASSERT_EQ(g.points.size(), 49u);
    double worst = 0;
    for (std::size_t k = 0; k < g.points.size(); ++k) {
        const glm::dvec3 p = g.points[k];
        const double exact = point_source_lux(1000, 2.5, std::hypot(p.x - 2, p.y - 2));
        worst = std::max(worst, std::abs(g.lux[k] - exact) / exact);
    }
    // Virtual receivers take the point formula exactly: only rounding remains.
    EXPECT_LT(worst, rounding());
    std::printf("V1 on %s: worst grid point error %.2e, absorbed / emitted - 1 %.2e\n",
                GetParam().c_str(), worst, r.s.energy.absorbed_lm / 1000.0 - 1);
    // The black room absorbs everything: the solid angles of all texels close to 4 pi
    // (float sums of 8000 solid angles on gl: 2.2e-5 measured; double on cpu: 2.4e-15).
    EXPECT_NEAR(r.s.energy.absorbed_lm, 1000.0, (gl() ? 1e-4 : 1e-12) * 1000.0);
    expect_all_checks_pass(r);
}

TEST_P(Conformance, V2FurnaceMeanMatchesPhiOverAOneMinusRho) {
    for (const auto& [file, rho] : {std::pair{"validation/v2_furnace_05.toml", 0.5},
                                    std::pair{"validation/v2_furnace_08.toml", 0.8}}) {
        const CaseRun r = solve_case(file, GetParam());
        const double mean = solver::surface_mean_lux(r.p.mesh, r.s, "room");
        const double exact = 1000.0 / (80.0 * (1.0 - rho));
        // The shortfall is the unshot flux (converge = 1e-4) plus what escaped through
        // quadrature error: 1 % is the bar, 2e-4 what the reference reaches.
        EXPECT_NEAR(mean, exact, 2e-4 * exact) << file;
        // Each ledger term is found on its own (docs/design.md §3.5). In a closed furnace the
        // coarse shots are scaled to close, so what is left is rounding on cpu (2.4e-8 seen)
        // and, on gl, the float textures that hold H (2.2e-5 seen).
        EXPECT_LT(r.s.energy.balance_error(), gl() ? 1e-4 : 1e-7) << file;
        std::printf("V2 %s on %s: furnace error %.2e, balance %.2e, escaped %.2e\n", file,
                    GetParam().c_str(), (mean - exact) / exact, r.s.energy.balance_error(),
                    r.s.energy.escaped_lm / r.s.energy.emitted_lm);
        expect_all_checks_pass(r);
    }
}

TEST_P(Conformance, V2InColourIsTheLuminousSumOfThreeFurnaces) {
    // Each channel is its own furnace: mean H_c = Phi / (A (1 - rho_c)), and Y = sum w_c H_c.
    const double rho[3] = {0.8, 0.5, 0.2};
    const double* w = scene::kLuminousWeights;
    double exact = 0.0, rho_y = 0.0;
    for (int k = 0; k < 3; ++k) {
        exact += w[k] * 1000.0 / (80.0 * (1.0 - rho[k]));
        rho_y += w[k] * rho[k];
    }
    const CaseRun r = solve_case("validation/v2_furnace_colour.toml", GetParam());
    ASSERT_TRUE(r.p.plan.colour.on);
    const double mean = solver::surface_mean_lux(r.p.mesh, r.s, "room");
    // As for the gray furnace: the converge = 1e-4 remainder of each channel.
    EXPECT_NEAR(mean, exact, 2e-4 * exact);
    // As for the gray furnaces: 9.8e-9 seen on cpu, 2.2e-5 on gl.
    EXPECT_LT(r.s.energy.balance_error(), gl() ? 1e-4 : 1e-7);
    // Escaped is the flux of rays that meet nothing (docs/design.md §3.5): none in a closed room,
    // 0 measured on both backends; the bound is rounding's.
    EXPECT_LE(r.s.energy.escaped_lm / r.s.energy.emitted_lm, rounding());
    std::printf("V2 colour on %s: furnace error %.2e in %lld shots, balance %.2e, escaped %.2e\n",
                GetParam().c_str(), (mean - exact) / exact, r.s.shots, r.s.energy.balance_error(),
                r.s.energy.escaped_lm / r.s.energy.emitted_lm);
    expect_all_checks_pass(r);
    if (gl()) return;
    // Forced to one channel, the room is a furnace of the luminous reflectance: 15 % darker.
    const CaseRun one = solve_case("validation/v2_furnace_colour.toml", GetParam(),
                                   {{"effects.colour", "\"off\""}});
    ASSERT_FALSE(one.p.plan.colour.on);
    const double gray = 1000.0 / (80.0 * (1.0 - rho_y));
    const double one_mean = solver::surface_mean_lux(one.p.mesh, one.s, "room");
    EXPECT_NEAR(one_mean, gray, 2e-4 * gray);
    std::printf("V2 colour off on cpu: furnace error %.2e\n", (one_mean - gray) / gray);
}

TEST_P(Conformance, V3AreaSourceToAPoint) {
    const CaseRun r = solve_case("validation/v3_area_source.toml", GetParam());
    ASSERT_EQ(r.s.sensor_lux.size(), 1u);
    // E = M F(dA -> A) for a point 1 m below a corner of the 1 x 1 m panel (A = B = 1):
    // F = (1/2pi)[A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))].
    const double exact =
        1000.0 * 2.0 * (1.0 / std::sqrt(2.0)) * std::atan(1.0 / std::sqrt(2.0)) / (2.0 * kPi);
    EXPECT_NEAR(exact, 138.532, 1e-3);  // docs/validation.md V3's value
    // The luminous panel reaches the point as a light source: its triangles' exact form
    // factors in double (docs/decisions/0012). -2.8e-6 measured on both backends; 1e-4 the
    // bar. (While the point summed the patch shots, texel ownership along patch edges moved
    // the panel's flux by up to a texel: +1.9e-3.)
    EXPECT_NEAR(r.s.sensor_lux[0], exact, 1e-4 * exact);
    std::printf("V3 on %s: error %.2e\n", GetParam().c_str(), r.s.sensor_lux[0] / exact - 1);
    expect_all_checks_pass(r);
}

TEST_P(Conformance, V4HardShadowUmbraAndLitPoints) {
    const CaseRun r = solve_case("validation/v4_hard_shadow.toml", GetParam());
    const solver::GridResult& g = r.s.grids[0];
    const glm::dvec3 src(2, 2, 2.8);
    int umbra = 0, lit = 0;
    double worst_umbra = 0, worst_lit = 0;
    for (std::size_t k = 0; k < g.points.size(); ++k) {
        const glm::dvec3 p = g.points[k];
        const double unshadowed = point_source_lux(1000, 2.8, std::hypot(p.x - 2, p.y - 2));
        // Where the segment to the source crosses z = 1.5.
        const double t = (2.8 - 1.5) / 2.8;
        const glm::dvec3 q = src + (p - src) * t;
        const double margin = 0.02;  // keep clear of the shadow edge (one visibility sample)
        // One visibility ray per point from a point source: the umbra reads exactly 0 and the
        // lit points the formula up to rounding (0 and 3e-16 on cpu, 0 and 1.2e-7 on gl).
        const bool inside = std::abs(q.x - 2) < 0.5 - margin && std::abs(q.y - 2) < 0.5 - margin;
        const bool outside = std::abs(q.x - 2) > 0.5 + margin || std::abs(q.y - 2) > 0.5 + margin;
        if (inside) {
            EXPECT_LE(g.lux[k], rounding() * unshadowed) << p.x << "," << p.y;
            worst_umbra = std::max(worst_umbra, g.lux[k] / unshadowed);
            ++umbra;
        } else if (outside) {
            EXPECT_NEAR(g.lux[k], unshadowed, rounding() * unshadowed) << p.x << "," << p.y;
            worst_lit = std::max(worst_lit, std::abs(g.lux[k] - unshadowed) / unshadowed);
            ++lit;
        }
    }
    std::printf("V4 on %s: %d umbra points, worst %.2e of unshadowed; %d lit, worst error %.2e\n",
                GetParam().c_str(), umbra, worst_umbra, lit, worst_lit);
    EXPECT_GT(umbra, 4);
    EXPECT_GT(lit, 20);
    expect_all_checks_pass(r);
}

TEST_P(Conformance, V5LambertianPhotometryBothFormats) {
    std::vector<double> first;
    for (const char* file :
         {"validation/v5_lambertian_ies.toml", "validation/v5_lambertian_ldt.toml"}) {
        const CaseRun r = solve_case(file, GetParam());
        const solver::GridResult& g = r.s.grids[0];
        double worst = 0;
        for (std::size_t k = 0; k < g.points.size(); ++k) {
            const glm::dvec3 p = g.points[k];
            const double d2 = (p.x - 2) * (p.x - 2) + (p.y - 2) * (p.y - 2) + 2.5 * 2.5;
            const double exact = 1000.0 * 2.5 * 2.5 / (d2 * d2);  // I0 h^2 / d^4
            worst = std::max(worst, std::abs(g.lux[k] - exact) / exact);
        }
        // The table holds cos(gamma) at 5 degree steps; bilinear interpolation errs by at most
        // 1 - sin(5 deg)/(5 deg) = 1.3e-3 of I (the cases' own error budget).
        EXPECT_LT(worst, 1.3e-3) << file;
        std::printf("V5 %s on %s: worst grid point error %.2e\n", file, GetParam().c_str(), worst);
        if (first.empty()) {
            first = g.lux;
        } else {
            // The same distribution as IES and as EULUMDAT gives the same field, to the digits
            // the two files print (seven significant: 1e-6 allows for them; 7e-8 apart measured
            // on cpu, 1.1e-7 on gl).
            double apart = 0;
            for (std::size_t k = 0; k < g.lux.size(); ++k) {
                EXPECT_NEAR(g.lux[k], first[k], 1e-6 * first[k]) << k;
                apart = std::max(apart, std::abs(g.lux[k] - first[k]) / first[k]);
            }
            std::printf("V5 on %s: IES and EULUMDAT %.2e apart at worst\n", GetParam().c_str(),
                        apart);
        }
        expect_all_checks_pass(r);
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(testing::backend_names()),
                         [](const auto& param_info) { return param_info.param; });

TEST(GlAgainstCpu, OfficeMeansAndGridPointsAgree) {
    EXITANCE_SKIP_WITHOUT_GL();
    // Draft quality keeps this inside CI; the normal-quality comparison is in docs/ACCURACY.md.
    const std::vector<scene::Override> draft = {{"solver.quality", "\"draft\""}};
    const CaseRun cpu = solve_case("office/office.toml", "cpu", draft);
    const CaseRun gl = solve_case("office/office.toml", "gl", draft);
    // Both refine their own patches from their own solution, so texels may come in another
    // order: the means are over the same texels all the same.
    ASSERT_EQ(cpu.s.texel_H.size(), gl.s.texel_H.size());
    double ha_cpu = 0, ha_gl = 0, area = 0;
    for (std::size_t t = 0; t < cpu.s.texel_H.size(); ++t) {
        ha_cpu += cpu.s.texel_H[t] * cpu.p.mesh.texels.area_m2[t];
        ha_gl += gl.s.texel_H[t] * gl.p.mesh.texels.area_m2[t];
        area += cpu.p.mesh.texels.area_m2[t];
    }
    EXPECT_NEAR(ha_gl / area, ha_cpu / area, 0.01 * ha_cpu / area);
    const solver::GridResult& gc = cpu.s.grids[0];
    const solver::GridResult& gg = gl.s.grids[0];
    ASSERT_EQ(gc.lux.size(), gg.lux.size());
    double worst = 0;
    for (std::size_t k = 0; k < gc.lux.size(); ++k) {
        worst = std::max(worst, std::abs(gg.lux[k] - gc.lux[k]) / gc.lux[k]);
    }
    std::printf(
        "office draft: mean illuminance gl/cpu - 1 = %.2e, worst grid point %.2e, "
        "balance gl %.1e\n",
        (ha_gl - ha_cpu) / ha_cpu, worst, gl.s.energy.balance_error());
    EXPECT_LT(worst, 0.03);
    // The luminaires' texel shots count 2.2e-4 of the flux more than was shot (cpu shows the
    // same, as discretisation_lm): the balance, found term by term, shows it. 2.0e-4 seen.
    EXPECT_LT(gl.s.energy.balance_error(), 5e-4);
}

TEST(GlAgainstCpu, SensorsBehindAPartitionAgreeWithinOnePercent) {
    EXITANCE_SKIP_WITHOUT_GL();
    // A grey room (rho 0.5) split by a two-sided partition 2 m high, the lamp on one side:
    // the sensors behind the partition see only reflected light (issue 18: gl read 3.1 %
    // high there before the coarse level was shared by both backends).
    scene::Case c = testing::grey_case(0.5);
    c.surfaces.push_back(testing::box("room", glm::dvec3(0), {6, 4, 3}));
    c.surfaces.push_back(testing::rectangle("partition", {3, 0, 0}, {0, 3, 0}, {0, 0, 2}, true));
    c.luminaires.push_back(testing::lamp({1.5, 2.0, 2.5}, 3000));
    for (const auto& [name, x, y] : {std::tuple{"lit", 1.5, 1.0}, std::tuple{"behind", 3.3, 1.0},
                                     std::tuple{"far", 5.0, 1.0}, std::tuple{"corner", 5.7, 0.3}}) {
        scene::Sensor s;
        s.name = name;
        s.position = {x, y, 0.8};
        c.sensors.push_back(s);
    }
    const mesh::SceneMesh m0 = mesh::build_scene_mesh(c, testing::settings(0.05, 0.5));
    const solver::EffectPlan plan = solver::plan_effects(c, m0);
    ASSERT_TRUE(plan.shadows.on);
    solver::SolveOptions so;
    so.converge = 1e-3;
    auto solve = [&](solver::ShootingBackend& b) {
        mesh::SceneMesh m = m0;
        return solver::solve(c, m, {}, plan, b, so).sensor_lux;
    };
    auto cpu_backend = solver::make_cpu_backend();
    auto gl_backend = gpu::make_gl_backend();
    const std::vector<double> cpu = solve(*cpu_backend), gl = solve(*gl_backend);
    ASSERT_EQ(cpu.size(), 4u);
    for (std::size_t k = 0; k < cpu.size(); ++k) {
        std::printf("partition room sensor %s: cpu %.3f lx, gl %.3f lx (%+.2e)\n",
                    c.sensors[k].name.c_str(), cpu[k], gl[k], gl[k] / cpu[k] - 1.0);
        EXPECT_GT(cpu[k], 0.0);
        EXPECT_NEAR(gl[k], cpu[k], 0.01 * cpu[k]) << c.sensors[k].name;
    }
}

TEST(GlAgainstCpu, UndersideOfATwoSidedPlateGetsItsReflectedLight) {
    EXITANCE_SKIP_WITHOUT_GL();
    // A two-sided plate in a grey box, the lamp above it: the underside sees only reflected
    // light. Only the front side is drawn into the item buffer, so the back side must look for
    // the front's id there (it once read 0 on gl).
    scene::Case c = testing::grey_case(0.5);
    c.surfaces.push_back(testing::box("room", glm::dvec3(0), {3, 3, 3}));
    c.surfaces.push_back(testing::rectangle("plate", {1, 1, 1.5}, {1, 0, 0}, {0, 1, 0}, true));
    c.luminaires.push_back(testing::lamp({1.5, 1.5, 2.5}, 1000));
    const mesh::MeshSettings ms = testing::settings(0.1, 1.0);
    mesh::SceneMesh m = mesh::build_scene_mesh(c, ms);
    const solver::EffectPlan plan = solver::plan_effects(c, m);
    solver::SolveOptions so;
    so.converge = 5e-2;  // the first bounces are what reaches the underside
    so.backend.shooter_samples = 4;
    auto underside = [&](solver::ShootingBackend& b) {
        const solver::Solution s = solver::solve(c, m, {}, plan, b, so);
        double lm = 0;
        for (std::size_t p = 0; p < m.patches.size(); ++p) {
            const mesh::Region& r = m.regions[m.patches[p].region.index()];
            if (r.name == "plate" && r.back) lm += s.patches[p].incident_lm;
        }
        return lm;
    };
    auto cpu_backend = solver::make_cpu_backend();
    auto gl_backend = gpu::make_gl_backend();
    const double cpu = underside(*cpu_backend), gl = underside(*gl_backend);
    ASSERT_GT(cpu, 1.0);
    // Both sample visibility (4 rays / one item buffer per shot): 5 % between them.
    EXPECT_NEAR(gl, cpu, 0.05 * cpu);
}

}  // namespace
}  // namespace exitance::app
