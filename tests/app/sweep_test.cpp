// `exitance sweep`: the ladder, errors against [[expect]] values and against a reference run,
// the Pareto front, and the two files.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/case_run.h"
#include "sweep.h"

namespace exitance::app {
namespace {

report::SweepRow row(const char* name, double t, double e) {
    report::SweepRow r;
    r.setting = name;
    r.time_s = t;
    r.max_rel_error = e;
    return r;
}

TEST(Sweep, TheParetoFrontKeepsOnlyRowsNoFasterRowBeats) {
    std::vector<report::SweepRow> rows = {row("a", 1.0, 1e-2), row("b", 2.0, 3e-2),
                                          row("c", 3.0, 1e-3), row("d", 0.5, 5e-2),
                                          row("e", 9.0, 2e-3), row("f", 8.0, 1e-4)};
    rows.push_back(row("ref", 100.0, 0.0));
    rows.back().reference = true;
    const std::vector<std::size_t> front = report::pareto_front(rows);
    ASSERT_EQ(front, (std::vector<std::size_t>{3, 0, 2, 5}));
    // Along the front time grows and the error falls.
    for (std::size_t k = 1; k < front.size(); ++k) {
        EXPECT_GT(rows[front[k]].time_s, rows[front[k - 1]].time_s);
        EXPECT_LT(rows[front[k]].max_rel_error, rows[front[k - 1]].max_rel_error);
    }
}

TEST(Sweep, AgainstExpectTheErrorIsTheCheckedValuesRelativeError) {
    RunOptions o;
    o.overrides.push_back({"solver.backend", "\"cpu\""});
    const Sweep sw = run_sweep(testing::case_path("validation/v3_area_source.toml"), o);
    ASSERT_EQ(sw.rows.size(), sweep_ladder(false).size());
    EXPECT_NE(sw.against.find("[[expect]]"), std::string::npos);
    // The sensor below the panel's corner: E = M F(dA -> A) = 138.532 lx (docs/validation.md V3).
    for (const report::SweepRow& r : sw.rows) {
        EXPECT_FALSE(r.reference);
        EXPECT_TRUE(r.converged) << r.setting;
        ASSERT_TRUE(std::isfinite(r.max_rel_error)) << r.setting;
        EXPECT_EQ(r.max_rel_error, r.mean_rel_error) << "one check: max and mean agree";
        EXPECT_LT(r.max_rel_error, 0.01) << r.setting;  // the case's own tolerance
    }
    // Each rung's own solve, rerun, gives the error it reports.
    const report::SweepRow& high = sw.rows.back();
    ASSERT_EQ(high.setting, "high");
    const testing::CaseRun run =
        testing::solve_case("validation/v3_area_source.toml", "cpu",
                            {{"solver.texel_size_m", std::to_string(high.texel_size_m)},
                             {"solver.patch_size_m", std::to_string(high.patch_size_m)},
                             {"solver.converge", std::to_string(high.converge)},
                             {"solver.shooter_samples", "16"},
                             {"solver.refine_cv", "0.1"}});
    EXPECT_NEAR(high.max_rel_error, std::abs(run.s.sensor_lux[0] - 138.532) / 138.532, 1e-12);
}

TEST(Sweep, WithoutExpectEveryRungIsMeasuredAgainstTheReferenceRun) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("exitance-sweep-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "room.toml").string();
    std::ofstream(path) << R"(name = "room"
[[material]]
name = "paint"
reflectance = 0.6
[[surface]]
name = "room"
box = { min = [0, 0, 0], max = [3, 3, 2.5] }
material = "paint"
[[luminaire]]
name = "lamp"
position = [1.5, 1.5, 2.3]
flux_lm = 3000
[[grid]]
name = "floor"
over = "room/floor"
spacing_m = 0.5
height_m = 0.0
)";
    RunOptions o;
    o.overrides = {{"solver.backend", "\"cpu\""},
                   {"solver.texel_size_m", "0.5"},
                   {"solver.patch_size_m", "1.5"},
                   {"solver.converge", "1e-2"}};
    const Sweep sw = run_sweep(path, o);
    std::filesystem::remove_all(dir);
    ASSERT_EQ(sw.rows.size(), sweep_ladder(true).size());
    EXPECT_EQ(sw.against, "the reference run");
    const report::SweepRow& ref = sw.rows.back();
    ASSERT_TRUE(ref.reference);
    EXPECT_DOUBLE_EQ(ref.texel_size_m, 0.125);
    EXPECT_DOUBLE_EQ(ref.converge, 1e-4);
    EXPECT_EQ(ref.max_rel_error, 0.0);  // measured against itself
    for (std::size_t i = 0; i + 1 < sw.rows.size(); ++i) {
        EXPECT_GT(sw.rows[i].max_rel_error, 0.0) << sw.rows[i].setting;
        EXPECT_LE(sw.rows[i].mean_rel_error, sw.rows[i].max_rel_error) << sw.rows[i].setting;
    }
    // An empty box (nothing occludes, light varies smoothly) is meshed well even coarsely, so
    // what is left unshot dominates: stopping at 10 % unshot leaves of the order of that much
    // light off the floor, stopping at 0.1 % far less.
    ASSERT_EQ(sw.rows[2].setting, "normal+converge*10");
    ASSERT_EQ(sw.rows[8].setting, "normal+converge/10");
    EXPECT_GT(sw.rows[2].mean_rel_error, 3.0 * sw.rows[8].mean_rel_error);
}

TEST(Sweep, TheFilesCarryTheSpecColumnsAndOnePointPerSetting) {
    std::vector<report::SweepRow> rows = {row("draft", 0.1, 1e-2), row("a, b", 0.2, 1e-3),
                                          row("high", 1.0, 0.0)};
    const std::string csv = report::sweep_csv(rows);
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "setting,texel_size_m,patch_size_m,converge,time_s,shots,max_rel_error,"
              "mean_rel_error,shooter_samples,near_factor,converged,backend,pareto");
    EXPECT_NE(csv.find("\n\"a, b\","), std::string::npos) << "a name with a comma is quoted";
    const std::string svg = report::sweep_svg(rows, "t", "x");
    std::size_t circles = 0;
    for (std::size_t at = svg.find("<circle"); at != std::string::npos;
         at = svg.find("<circle", at + 1)) {
        ++circles;
    }
    EXPECT_EQ(circles, 3u);
    EXPECT_NE(svg.find("<polyline"), std::string::npos);
    EXPECT_NE(svg.find(">high</text>"), std::string::npos);
}

}  // namespace
}  // namespace exitance::app
