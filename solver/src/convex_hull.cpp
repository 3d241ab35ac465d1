/// The extreme points of a point set, by CGAL: the only points a plane test needs, since every
/// point of the set is a convex combination of them. Kept in its own translation unit so CGAL
/// compiles once (docs/design.md §10).

#include "convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

namespace exitance::solver {

std::vector<glm::dvec3> extreme_points(const std::vector<glm::dvec3>& points) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    std::vector<K::Point_3> in;
    in.reserve(points.size());
    for (const glm::dvec3& p : points) in.emplace_back(p.x, p.y, p.z);
    // extreme_points_3 needs a full-dimensional set; a flat (or smaller) set is its own
    // answer: every point lies on the plane of the others.
    std::size_t i = 1, j, k;
    while (i < in.size() && in[i] == in[0]) ++i;
    for (j = i + 1; j < in.size() && CGAL::collinear(in[0], in[i], in[j]); ++j) {}
    for (k = j + 1; k < in.size() && CGAL::coplanar(in[0], in[i], in[j], in[k]); ++k) {}
    const bool full = k < in.size();
    if (!full) return points;
    std::vector<K::Point_3> out;
    CGAL::extreme_points_3(in, std::back_inserter(out));
    std::vector<glm::dvec3> hull;
    hull.reserve(out.size());
    for (const K::Point_3& p : out) hull.emplace_back(p.x(), p.y(), p.z());
    return hull;
}

}  // namespace exitance::solver
