#pragma once
/// Small cases built in code for tests: one grey material, boxes, rectangles, polygons and
/// isotropic lamps, so each test states only what it is about.

#include <string>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"

namespace exitance::testing {

/// A case with one material, "grey", of reflectance rho (index 0).
inline scene::Case grey_case(double rho) {
    scene::Case c;
    c.name = "test";
    c.path = "test.toml";
    scene::Material m;
    m.name = "grey";
    m.reflectance = rho;
    m.reflectance_rgb = glm::dvec3(rho);
    c.materials.push_back(m);
    return c;
}

/// A closed box room (faces inward) from lo to hi, in material 0.
inline scene::Surface box(const std::string& name, const glm::dvec3& lo, const glm::dvec3& hi) {
    scene::Surface s;
    s.name = name;
    s.kind = scene::ShapeKind::box;
    s.box_min = lo;
    s.box_max = hi;
    s.material = 0;
    return s;
}

/// A rectangle origin + [0,1] u + [0,1] v (front normal u x v), in material 0.
inline scene::Surface rectangle(const std::string& name, const glm::dvec3& origin,
                                const glm::dvec3& u, const glm::dvec3& v, bool two_sided) {
    scene::Surface s;
    s.name = name;
    s.kind = scene::ShapeKind::rectangle;
    s.origin = origin;
    s.u = u;
    s.v = v;
    s.two_sided = two_sided;
    s.material = 0;
    return s;
}

/// A planar polygon, counter-clockwise seen from the front, in material 0.
inline scene::Surface polygon(const std::string& name, std::vector<glm::dvec3> points) {
    scene::Surface s;
    s.name = name;
    s.kind = scene::ShapeKind::polygon;
    s.polygon = std::move(points);
    s.material = 0;
    return s;
}

/// A 4 x 3 x 2.5 m box room with a two-sided 1.6 x 0.8 m desk top at z 0.75 (the geometry
/// of cases/refinement/desk_shadow.toml), all in material 0 of reflectance rho.
inline scene::Case desk_room(double rho) {
    scene::Case c = grey_case(rho);
    c.surfaces.push_back(box("room", glm::dvec3(0), glm::dvec3(4, 3, 2.5)));
    c.surfaces.push_back(rectangle("desk", {1.2, 1, 0.75}, {1.6, 0, 0}, {0, 0.8, 0}, true));
    return c;
}

/// An isotropic point source.
inline scene::Luminaire lamp(const glm::dvec3& position, double flux_lm) {
    scene::Luminaire l;
    l.name = "lamp";
    l.position = position;
    l.flux_lm = flux_lm;
    return l;
}

inline mesh::MeshSettings settings(double texel_m, double patch_m) {
    mesh::MeshSettings s;
    s.texel_size_m = texel_m;
    s.patch_size_m = patch_m;
    return s;
}

}  // namespace exitance::testing
