/// Constrained Delaunay triangulation with Ruppert/Shewchuk refinement (CGAL Mesh_2).
/// Chew, "Guaranteed-quality mesh generation for curved surfaces" (1993); Shewchuk, "Delaunay
/// refinement algorithms for triangular mesh generation" (2002). All CGAL use of mesh/ lives
/// here, behind plain arrays, to keep its compile cost in one translation unit.

#include "triangulate.h"

#include <queue>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

namespace exitance::mesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Delaunay_mesh_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Point = Cdt::Point;

/// Marks faces inside the region: odd nesting depth counted in constrained edges crossed from
/// the infinite face (the CGAL polygon-with-holes example's scheme).
void mark_domain(Cdt& cdt) {
    for (auto f : cdt.all_face_handles()) f->info() = -1;
    auto depth = [](Cdt::Face_handle f) -> int& { return f->info(); };
    std::queue<Cdt::Face_handle> next_level;
    next_level.push(cdt.infinite_face());
    int level = 0;
    while (!next_level.empty()) {
        std::queue<Cdt::Face_handle> frontier;
        frontier.swap(next_level);
        std::queue<Cdt::Face_handle> flood;
        while (!frontier.empty()) {
            auto seed = frontier.front();
            frontier.pop();
            if (depth(seed) != -1) continue;
            flood.push(seed);
            depth(seed) = level;
            while (!flood.empty()) {
                auto f = flood.front();
                flood.pop();
                for (int i = 0; i < 3; ++i) {
                    auto n = f->neighbor(i);
                    if (depth(n) != -1) continue;
                    if (cdt.is_constrained({f, i})) {
                        next_level.push(n);
                    } else {
                        depth(n) = level;
                        flood.push(n);
                    }
                }
            }
        }
        ++level;
    }
    for (auto f : cdt.all_face_handles()) f->set_in_domain(depth(f) % 2 == 1);
}

}  // namespace

std::vector<Triangle2> triangulate_region(const std::vector<Segment2>& boundary,
                                          double max_edge) {
    Cdt cdt;
    for (const auto& [a, b] : boundary) {
        if (a == b) continue;
        cdt.insert_constraint(Point(a.x, a.y), Point(b.x, b.y));
    }
    if (cdt.dimension() < 2) return {};
    mark_domain(cdt);
    // Shape bound 0.125 = sin^2(min angle) -> min angle ~20.7 degrees, which Delaunay
    // refinement is guaranteed to reach; the size bound is the longest edge allowed.
    CGAL::refine_Delaunay_mesh_2(cdt, Criteria(0.125, max_edge), /*domain_specified=*/true);

    std::vector<Triangle2> out;
    for (auto f : cdt.finite_face_handles()) {
        if (!f->is_in_domain()) continue;
        Triangle2 t;
        for (int i = 0; i < 3; ++i) {
            const auto& p = f->vertex(i)->point();
            t[i] = {p.x(), p.y()};
        }
        out.push_back(t);  // CGAL faces are counter-clockwise
    }
    return out;
}

}  // namespace exitance::mesh
