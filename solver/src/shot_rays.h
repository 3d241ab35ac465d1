#pragma once
/// What a receiver sees of one shot, on the CPU: the stratified parts of a shooting triangle,
/// Embree occlusion rays toward them, and the form factor averaged over a texel's cell. The
/// CPU reference backend (cpu_backend.cpp) and the coarse transport (two_level.cpp) share it,
/// so a texel, a coarse node and a grid point see a shooter the same way.

#include <array>
#include <cmath>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/solver/form_factor.h"

namespace exitance::solver {

/// Most shooter parts one visibility query weighs (4^5).
inline constexpr int kMaxParts = 1024;

/// Stratified, deterministic parts of a triangle: the 4^level sub-triangles of repeated
/// midpoint subdivision (4^level <= wanted), in barycentric coordinates.
std::vector<std::array<glm::dvec3, 3>> triangle_parts(int wanted);

/// How far cell_form_factor subdivides beside a shooter: up to 2^depth per axis, until the
/// 2 x 2 rule and the centre value agree to `tolerance` (F itself is at most 1).
struct CellRule {
    int depth = 5;
    double tolerance = 1e-5;
};

/// Mean form factor from the cell corner + [0,1] du + [0,1] dv (normal n) to triangle `s`:
/// a 2 x 2 Gauss rule, and beside the shooter (closer than sqrt(A) plus the cell's diagonal,
/// where F varies steeply, log-singular along a shared edge) adaptive subdivision until the
/// rule and the centre value agree to 1e-5. What a receiving cell gets is the integral of F
/// over its area: the centre value alone shows as energy appearing or vanishing in a closed
/// room (measured on a 4 x 4 x 3 m box at 0.1 m texels, 0.5 m patches, over every patch as
/// shooter: mean |closure error| per shot 4.4e-3 at the centroid, 3.7e-6 so).
double cell_form_factor(const glm::dvec3& corner, const glm::dvec3& du, const glm::dvec3& dv,
                        const glm::dvec3& n, const mesh::Patch& s, double near_factor,
                        const CellRule& rule = {});

/// The shooter of one shot as rays see it: a point (a luminaire) or a triangle split into
/// parts, each part's centroid a ray target.
class ShotRays {
public:
    /// `offset`: how far off a surface a ray starts (a small fraction of the scene's size).
    ShotRays(RTCScene scene, double offset, bool shadows, int shooter_samples);

    void aim_at_point(const glm::dvec3& p);
    void aim_at_patch(const mesh::Patch& s);

    /// Fraction of the shooter point o (normal n) sees. For a patch, where only some parts are
    /// seen each counts with its own exact form factor: the fraction of the patch's form factor
    /// that is visible, not of its area (an unweighted count is biased wherever the hidden
    /// part is the near or the far one, and more samples do not cure it). A shooter that
    /// straddles the receiver's plane has parts wholly or partly behind it: those behind are
    /// outside the form factor already and must not count as hidden (that lost 2e-4 of the
    /// flux per bounce around a plate inside a box), and a part cut by the plane is tested at
    /// the mean of its corners in front.
    [[nodiscard]] double visibility(const glm::dvec3& o, const glm::dvec3& n) const;

    [[nodiscard]] bool shadows() const { return shadows_; }
    [[nodiscard]] double offset() const { return offset_; }

    /// Whether nothing lies between org and target (short of it when `on_surface`, so the
    /// surface the target lies on does not occlude it).
    [[nodiscard]] bool clear(const glm::dvec3& org, const glm::dvec3& target,
                             bool on_surface) const;

private:
    RTCScene scene_;
    double offset_;
    bool shadows_;
    bool surface_ = false;
    std::vector<std::array<glm::dvec3, 3>> parts_;  ///< barycentric
    std::vector<glm::dvec3> targets_;               ///< this shot's part centroids
    std::vector<glm::dvec3> corners_;               ///< this shot's parts, 3 corners each
    glm::dvec3 shooter_[3]{};
};

}  // namespace exitance::solver
