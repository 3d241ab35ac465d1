#pragma once

#include <vector>

#include <glm/vec3.hpp>

namespace exitance::solver {

/// The vertices of the convex hull of `points` (CGAL::extreme_points_3); a set of fewer than
/// four points or one that is flat comes back whole.
std::vector<glm::dvec3> extreme_points(const std::vector<glm::dvec3>& points);

}  // namespace exitance::solver
