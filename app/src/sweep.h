#pragma once
/// `exitance sweep`: the case at a ladder of settings, each timed, each error measured against
/// the case's [[expect]] values or, where it has none, against a reference run.

#include <functional>
#include <string>
#include <vector>

#include "exitance/report/sweep.h"
#include "pipeline.h"

namespace exitance::app {

/// One setting of the ladder, relative to the case's own settings at quality "normal": lengths
/// and converge are factors on those, the rest are values.
struct SweepRung {
    std::string name;
    double texel = 1.0, patch = 1.0, converge = 1.0;
    int shooter_samples = 4;
    double refine_cv = 0.15;
    int item_buffer_px = 512;
    double near_factor = 100.0;
    bool reference = false;
};

/// Draft to high, one knob at a time around normal; `with_reference` appends the reference run
/// (texels a quarter, patches half, converge a hundredth of normal, 16 shooter samples).
std::vector<SweepRung> sweep_ladder(bool with_reference);

struct Sweep {
    std::vector<report::SweepRow> rows;
    std::string name;                   ///< the case's
    std::vector<std::string> warnings;  ///< the case's and its mesh's, from the first rung
    std::string title;
    std::string against;  ///< "[[expect]] values (N checks)" or "the reference run"
};

/// Runs every rung of the ladder; `on_row` sees each row as it is measured (errors against a
/// reference run are filled in only once the reference has run). Throws scene::InputError on
/// bad input before anything runs.
Sweep run_sweep(const std::string& path, const RunOptions& options,
                const std::function<void(const report::SweepRow&)>& on_row = {});

}  // namespace exitance::app
