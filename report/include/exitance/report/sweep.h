#pragma once
/// Writers for `exitance sweep` (docs/format.md §13): sweep.csv and sweep.svg, error against time.

#include <filesystem>
#include <string>
#include <vector>

namespace exitance::report {

/// One rung of the ladder, as run.
struct SweepRow {
    std::string setting;
    double texel_size_m = 0.0, patch_size_m = 0.0, converge = 0.0;
    int shooter_samples = 0;
    double near_factor = 0.0;
    double time_s = 0.0;
    long long shots = 0;
    double max_rel_error = 0.0, mean_rel_error = 0.0;
    bool converged = true;
    bool reference =
        false;  ///< the yardstick the others are measured against (error 0 by definition)
    std::string backend;
};

/// Indices of the rows no other row beats on both time and max_rel_error, fastest first; the
/// reference row is left out.
std::vector<std::size_t> pareto_front(const std::vector<SweepRow>& rows);

/// sweep.csv: setting,texel_size_m,patch_size_m,converge,time_s,shots,max_rel_error,
/// mean_rel_error, then the extensions shooter_samples,near_factor,converged,backend,pareto.
std::string sweep_csv(const std::vector<SweepRow>& rows);

/// sweep.svg: max_rel_error against time_s on log axes, one labelled point per setting, the
/// Pareto front drawn through its points. `against` says what the error is measured against.
std::string sweep_svg(const std::vector<SweepRow>& rows, const std::string& title,
                      const std::string& against);

/// Writes both files into `dir` (created if needed), atomically.
void write_sweep(const std::filesystem::path& dir, const std::vector<SweepRow>& rows,
                 const std::string& title, const std::string& against);

}  // namespace exitance::report
