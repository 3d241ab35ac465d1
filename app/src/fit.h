#pragma once
/// `exitance fit`: the case's free materials fitted to its measured sensors, then one full
/// solve at the fitted values (docs/design.md §7).

#include <string>
#include <vector>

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

/// A reading for a sensor the case already has agrees with it within these (m; the normals'
/// difference as vectors).
inline constexpr double kSameSensorM = 1e-3;
inline constexpr double kSameSensorNormal = 1e-3;

/// Attaches a measurements file's reading to the case's sensor of its name and returns true,
/// or returns false where the case has none of that name. Throws scene::InputError (at the
/// reading, naming the case's line) where the two disagree in position or normal, or where
/// both give a reading and the readings differ.
bool attach_reading(std::vector<scene::Sensor>& sensors, const scene::Sensor& reading);

/// Adds the measurements file's sensors (if any) to the case, or their readings to the case's
/// sensors of the same names (attach_reading), computes the transport, fits,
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
