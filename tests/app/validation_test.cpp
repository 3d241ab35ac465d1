// V1-V4 of VALIDATION.md end to end, through the same pipeline as `exitance solve`, with every
// grid point checked against its closed form.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "pipeline.h"

namespace exitance::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string case_path(const std::string& name) {
    return std::string(EXITANCE_SOURCE_DIR) + "/cases/validation/" + name;
}

struct CaseRun {
    Prepared p;
    solver::Solution s;
};

CaseRun solve_case(const std::string& name, std::vector<scene::Override> overrides = {}) {
    RunOptions o;
    o.overrides = std::move(overrides);
    CaseRun r{prepare(case_path(name), o), {}};
    report::RunInfo info;
    r.s = app::run(r.p, o, info);
    return r;
}

/// Illuminance on the floor from an isotropic point source at height h, horizontal distance s.
double point_source_lux(double flux, double h, double s) {
    return flux / (4 * kPi) * h / std::pow(h * h + s * s, 1.5);
}

void expect_all_checks_pass(const CaseRun& r) {
    for (const CheckResult& c : check_expectations(r.p, r.s)) {
        EXPECT_TRUE(c.pass) << c.what << ": expected " << c.expected << ", got " << c.got;
    }
}

TEST(Validation, V1PointSourceEveryGridPointWithinOnePercent) {
    const CaseRun r = solve_case("v1_point_source.toml");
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
    EXPECT_LT(worst, 1e-9);
    RecordProperty("v1_worst_point_error", std::to_string(worst));
    // The black room absorbs everything: the solid angles of all texels close to 4 pi.
    EXPECT_NEAR(r.s.energy.absorbed_lm, 1000.0, 1e-9 * 1000.0);
    EXPECT_LT(std::abs(r.s.energy.escaped_lm), 1e-9);
    expect_all_checks_pass(r);
}

TEST(Validation, V2FurnaceMeanMatchesPhiOverAOneMinusRho) {
    for (const auto& [file, rho] : {std::pair{"v2_furnace_05.toml", 0.5},
                                    std::pair{"v2_furnace_08.toml", 0.8}}) {
        const CaseRun r = solve_case(file);
        const double mean = solver::surface_mean_lux(r.p.mesh, r.s, "room");
        const double exact = 1000.0 / (80.0 * (1.0 - rho));
        // The shortfall is the unshot flux plus what escaped through quadrature error, both
        // divided by (1 - rho) through the bounces that did not happen: 1 % is the bar.
        EXPECT_NEAR(mean, exact, 0.01 * exact) << file;
        EXPECT_LT(r.s.energy.balance_error(), 1e-9) << file;
        RecordProperty(std::string("v2_error_") + file, std::to_string((mean - exact) / exact));
        expect_all_checks_pass(r);
    }
}

TEST(Validation, V3AreaSourceToAPoint) {
    const CaseRun r = solve_case("v3_area_source.toml");
    ASSERT_EQ(r.s.sensor_lux.size(), 1u);
    EXPECT_NEAR(r.s.sensor_lux[0], 138.532, 0.01 * 138.532);
    expect_all_checks_pass(r);
}

TEST(Validation, V4HardShadowUmbraAndLitPoints) {
    const CaseRun r = solve_case("v4_hard_shadow.toml");
    const solver::GridResult& g = r.s.grids[0];
    const glm::dvec3 src(2, 2, 2.8);
    int umbra = 0, lit = 0;
    for (std::size_t k = 0; k < g.points.size(); ++k) {
        const glm::dvec3 p = g.points[k];
        const double unshadowed = point_source_lux(1000, 2.8, std::hypot(p.x - 2, p.y - 2));
        // Where the segment to the source crosses z = 1.5.
        const double t = (2.8 - 1.5) / 2.8;
        const glm::dvec3 q = src + (p - src) * t;
        const double margin = 0.02;  // keep clear of the shadow edge (one ray per point)
        const bool inside = std::abs(q.x - 2) < 0.5 - margin && std::abs(q.y - 2) < 0.5 - margin;
        const bool outside = std::abs(q.x - 2) > 0.5 + margin || std::abs(q.y - 2) > 0.5 + margin;
        if (inside) {
            EXPECT_LT(g.lux[k], 0.005 * unshadowed) << p.x << "," << p.y;
            ++umbra;
        } else if (outside) {
            EXPECT_NEAR(g.lux[k], unshadowed, 0.01 * unshadowed) << p.x << "," << p.y;
            ++lit;
        }
    }
    EXPECT_GT(umbra, 4);
    EXPECT_GT(lit, 20);
    expect_all_checks_pass(r);
}

}  // namespace
}  // namespace exitance::app
