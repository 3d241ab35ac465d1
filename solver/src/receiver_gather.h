#pragma once
/// The surfaces' light at the grid points and sensors, gathered from the texels once the band
/// is solved: docs/design.md §3.9, "Gathered, not shot".

#include <vector>

#include "exitance/mesh/grid.h"
#include "exitance/mesh/scene_mesh.h"
#include "exitance/solver/backend.h"

namespace exitance::solver {

/// Adds to virtual_H, at each receiver q, sum_t B_t F(q, t) v(q, t) over every texel t in
/// front of it: B_t = E_t + rho_t H_t the texel's exitance, F(q, t) the receiver's form factor
/// to the texel's cell (exact within 3 cell diagonals of a plane's receiver, the point kernel
/// times the cell's area beyond; a cylinder's or semicylinder's response kernel), v(q, t)
/// whether one ray from q reaches the texel's centre. A region whose texels all emit the
/// same E is a light source, as exact as a luminaire: its patches' triangles send E F(q, p)
/// times their visible share from adaptive_visibility (each part weighed by its exact form
/// factor), and its texels give only rho_t H_t.
/// Each region's exitance where all its texels emit the same (else 0): the light sources
/// among surfaces.
std::vector<double> uniform_emission(const mesh::SceneMesh& m, const Band& band);

/// Adds to virtual_H what the uniformly emitting regions send each receiver directly (as
/// gather_at_receivers does): their direct light, as a luminaire's shot gives its own.
void add_emitters_at_receivers(const mesh::SceneMesh& m, const mesh::VirtualReceivers& receivers,
                               const Band& band, const BackendOptions& o,
                               std::vector<double>& virtual_H);

void gather_at_receivers(const mesh::SceneMesh& m, const mesh::VirtualReceivers& receivers,
                         const Band& band, const std::vector<double>& H, const BackendOptions& o,
                         std::vector<double>& virtual_H);

}  // namespace exitance::solver
