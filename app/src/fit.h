#pragma once
/// `exitance fit`: the case's free materials fitted to its measured sensors, then one full
/// solve at the fitted values (docs/design.md §7).

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "exitance/calibration/fit.h"
#include "exitance/report/html_report.h"
#include "pipeline.h"

namespace exitance::app {

struct FitRun {
    calibration::FitResult fit;
    solver::Solution solution;  ///< the final solve at the fitted reflectances
    double time_s = 0.0;        ///< transport, fit and final solve
};

/// Adds the measurements file's sensors (if any) to the case, computes the transport, fits,
/// sets the fitted reflectances on p.c and solves once more. Throws scene::InputError for a
/// case without [fit] or without enough measurements.
FitRun fit_case(Prepared& p, const RunOptions& options, const std::string& measurements,
                report::RunInfo& info);

/// The fit's part of report.html: fitted reflectances and each reading's residual before
/// (the transport model at the initial reflectances) and after (the final solve).
report::FitSection fit_section(const Prepared& p, const FitRun& r);

/// fit.json (docs/format.md §12, with extensions).
nlohmann::json fit_json(const Prepared& p, const FitRun& r);

}  // namespace exitance::app
