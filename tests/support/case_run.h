#pragma once
/// Runs a case of cases/ through the same pipeline as `exitance solve`, on a named backend.

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline.h"

namespace exitance::testing {

inline std::string case_path(const std::string& name) {
    return std::string(EXITANCE_SOURCE_DIR) + "/cases/" + name;
}

struct CaseRun {
    app::Prepared p;
    solver::Solution s;
};

inline CaseRun solve_case(const std::string& name, const std::string& backend,
                          std::vector<scene::Override> overrides = {}) {
    app::RunOptions o;
    o.overrides = std::move(overrides);
    o.overrides.push_back({"solver.backend", "\"" + backend + "\""});
    CaseRun r{app::prepare(case_path(name), o), {}};
    report::RunInfo info;
    r.s = app::run(r.p, o, info);
    EXPECT_EQ(info.backend, backend);
    return r;
}

/// Every [[expect]] of the case holds.
inline void expect_all_checks_pass(const CaseRun& r) {
    for (const app::CheckResult& c : app::check_expectations(r.p, r.s)) {
        EXPECT_TRUE(c.pass) << c.what << ": expected " << c.expected << ", got " << c.got;
    }
}

}  // namespace exitance::testing
