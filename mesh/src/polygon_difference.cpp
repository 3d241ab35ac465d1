/// Boolean difference of triangulated planar regions (CGAL Boolean_set_operations_2 on an
/// exact kernel), in its own translation unit for its compile cost.

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_set_2.h>

#include "triangulate.h"

namespace exitance::mesh {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

PolygonSet union_of(const std::vector<Triangle2>& triangles) {
    std::vector<Polygon> polys;
    polys.reserve(triangles.size());
    for (const Triangle2& t : triangles) {
        Polygon p;
        for (const glm::dvec2& q : t) p.push_back(K::Point_2(q.x, q.y));
        if (p.is_simple() && p.orientation() != CGAL::ZERO) {
            if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
            polys.push_back(std::move(p));
        }
    }
    PolygonSet set;
    set.join(polys.begin(), polys.end());
    return set;
}

double area_of(const PolygonSet& set) {
    std::vector<PolygonWithHoles> parts;
    set.polygons_with_holes(std::back_inserter(parts));
    K::FT area = 0;
    for (const PolygonWithHoles& p : parts) {
        area += p.outer_boundary().area();
        for (auto h = p.holes_begin(); h != p.holes_end(); ++h) area += h->area();  // negative
    }
    return CGAL::to_double(area);
}

void add_loop(const Polygon& loop, std::vector<Segment2>& out) {
    for (auto e = loop.edges_begin(); e != loop.edges_end(); ++e) {
        out.push_back(
            {glm::dvec2(CGAL::to_double(e->source().x()), CGAL::to_double(e->source().y())),
             glm::dvec2(CGAL::to_double(e->target().x()), CGAL::to_double(e->target().y()))});
    }
}

}  // namespace

Difference subtract_triangles(const std::vector<Triangle2>& a, const std::vector<Triangle2>& b) {
    PolygonSet left = union_of(a);
    const double before = area_of(left);
    left.difference(union_of(b));
    Difference d;
    d.left_m2 = area_of(left);
    d.removed_m2 = before - d.left_m2;
    std::vector<PolygonWithHoles> parts;
    left.polygons_with_holes(std::back_inserter(parts));
    for (const PolygonWithHoles& p : parts) {
        add_loop(p.outer_boundary(), d.boundary);
        for (auto h = p.holes_begin(); h != p.holes_end(); ++h) add_loop(*h, d.boundary);
    }
    return d;
}

}  // namespace exitance::mesh
