#pragma once
/// CGAL constrained Delaunay triangulation and refinement of one planar region (private).

#include <array>
#include <vector>

#include <glm/vec2.hpp>

namespace exitance::mesh {

using Segment2 = std::array<glm::dvec2, 2>;
using Triangle2 = std::array<glm::dvec2, 3>;

/// Triangulates the region bounded by `boundary` (segments forming closed loops: the outer
/// boundary and holes, any orientation; inside is where a ray crosses an odd number of loops)
/// and refines it (Delaunay refinement, minimum angle about 20.7 degrees) until every edge is
/// at most `max_edge`. Triangles come out counter-clockwise. Empty when nothing is enclosed.
std::vector<Triangle2> triangulate_region(const std::vector<Segment2>& boundary, double max_edge);

}  // namespace exitance::mesh
