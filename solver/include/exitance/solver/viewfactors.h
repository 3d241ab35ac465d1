#pragma once
/// The surface-to-surface view-factor matrix, as thermal engineers compare it against other
/// tools: each surface in turn shoots unit exitance once from every patch through the same
/// backend and loop as a solve, nothing reflects, and what lands on each other surface is
/// A_i F_ij.

#include <string>
#include <vector>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/solver/backend.h"

namespace exitance::solver {

struct ViewFactors {
    std::vector<std::string> surfaces;  ///< a region name; ":back" marks a two-sided surface's back
    std::vector<double> area_m2;
    std::vector<std::vector<double>> F;  ///< F[i][j]: from surface i to surface j
    long long shots = 0;

    [[nodiscard]] double row_sum(std::size_t i) const;
    /// Worst |A_i F_ij - A_j F_ji| / max(A_i F_ij, A_j F_ji) over j (0 where both are 0).
    [[nodiscard]] double reciprocity_error(std::size_t i) const;
};

/// One row per surface side. `options.shadows` decides whether surfaces occlude.
ViewFactors view_factors(const mesh::SceneMesh& m, ShootingBackend& backend,
                         const BackendOptions& options);

}  // namespace exitance::solver
