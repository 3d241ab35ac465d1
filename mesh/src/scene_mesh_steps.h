#pragma once
/// The steps build_scene_mesh and repatch (scene_mesh.cpp) are made of, each group in its own
/// file; what they hand each other (private to mesh/).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vector_relational.hpp>

#include "exitance/mesh/scene_mesh.h"

namespace exitance::mesh {

// --- faces.cpp: the case's surfaces as planar faces ---

/// One planar face before triangulation: loops in world space, plus what it carries.
struct FaceInput {
    std::string name;
    int surface = -1;
    int box_face = -1;
    int material = -1;
    scene::BoundaryCondition bc;
    bool two_sided = false;
    std::vector<std::vector<glm::dvec3>> loops;  ///< first: outer, counter-clockwise from the front
    /// Boundary segments in world space (mesh regions give segments, not ordered loops).
    std::vector<std::array<glm::dvec3, 2>> segments;
    glm::dvec3 normal{0.0};
    glm::dvec3 u_hint{0.0};  ///< chart axis: the first edge of the outer boundary
};

/// Every surface of the case as planar faces, in surface order: a box gives its six sides, a
/// mesh file one face per planar region. Mesh-file warnings are appended to `warnings`.
void collect_faces(const scene::Case& c, std::vector<FaceInput>& faces,
                   std::vector<std::string>& warnings);

/// Each input's plane frame and its boundary in that frame (faces[k] for inputs[k]); the
/// inputs given as loops get their normal, chart axis and segments here. Throws
/// scene::InputError for a surface of zero area. The chart is not sized yet.
std::vector<Face> frame_faces(const scene::Case& c, std::vector<FaceInput>& inputs);

/// An axis-aligned box in world space; empty until something is added.
struct Box3 {
    glm::dvec3 lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()};
    [[nodiscard]] bool touches(const Box3& o, double tol) const {
        return glm::all(glm::lessThanEqual(lo, o.hi + tol)) &&
               glm::all(glm::lessThanEqual(o.lo, hi + tol));
    }
};

/// The bounds of a face's boundary, in world space.
Box3 face_box(const Face& f);

/// The length under which two points of the mesh count as one: 1e-9 of the largest distance
/// of a boundary point from the world origin (at least 1 m).
double mesh_tolerance(const std::vector<Face>& faces);

}  // namespace exitance::mesh
