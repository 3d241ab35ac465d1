#pragma once
/// The thermal band as data (DESIGN.md §1, §6): boundary conditions become E and rho per
/// texel, and the shooting loop's irradiance becomes temperatures and net heat.

#include <vector>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"
#include "exitance/solver/backend.h"
#include "exitance/solver/solve.h"

namespace exitance::solver {

/// Stefan-Boltzmann constant (CODATA 2018, exact in the SI), W m^-2 K^-4.
inline constexpr double kSigma = 5.670374419e-8;

/// The condition of region r: its temperature, its heat flux, or reradiating when neither.
ThermalCondition thermal_condition(const mesh::Region& r);

/// E and rho per texel, relative to the environment: a fixed temperature emits
/// eps sigma (T^4 - T_env^4) and reflects 1 - eps; a given flux q emits q and reflects all.
/// Solving with these and the environment at 0 K, then adding sigma T_env^4 to every J and H,
/// is the open scene with the environment at T_env (linearity; net powers are unchanged).
Band make_thermal_band(const scene::Case& c, const mesh::SceneMesh& m);

/// Temperatures and net heat from the irradiance H' the band's solve left per texel
/// (relative to the environment). Fills everything but the shot counts and timings.
void thermal_results(const scene::Case& c, const mesh::SceneMesh& m, const Band& band,
                     const std::vector<double>& texel_H_rel, ThermalSolution& out);

}  // namespace exitance::solver
