#pragma once
/// From a case's [solver] settings to the options each library takes, one function per
/// mapping: a new key is wired once, here (docs/extending.md, "A case-file key").

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"
#include "exitance/solver/backend.h"
#include "exitance/solver/plan.h"
#include "exitance/solver/solve.h"

namespace exitance::app {

/// Texel and patch sizes for mesh::build_scene_mesh.
mesh::MeshSettings mesh_settings(const scene::SolverSettings& s);

/// What every shot needs: visibility (from the plan), shooter samples, the near-field rule.
solver::BackendOptions backend_options(const scene::SolverSettings& s,
                                       const solver::EffectPlan& plan);

/// The whole solve: convergence, transport, refinement, overshooting and backend_options.
solver::SolveOptions solve_options(const scene::SolverSettings& s, const solver::EffectPlan& plan);

}  // namespace exitance::app
