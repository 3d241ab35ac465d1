#pragma once
/// The coarse level of the two-level transport (docs/decisions/0009-two-level-transport.md).
/// Shots that make detail (luminaires, and patches holding a large share of the flux) land
/// on every texel through a backend; the rest land on a coarse lattice of nodes per region,
/// and every texel reads its share of that light bilinearly from the four nodes around it.
/// Grid points and sensors gather the solved texels (docs/design.md §3.9).
///
/// A node n has a hat function phi_n over its region's texels (bilinear, reaching `stride`
/// texels either way); the hats sum to 1 at every texel. The node stands for the area
/// w_n = sum_t A_t phi_n(t) and receives the phi-weighted mean irradiance of its texels, so
/// what the nodes receive, sum_n w_n H_n, is exactly what the texels hold once interpolated:
/// sum_t A_t sum_n phi_n(t) H_n. The ledger closes at the coarse level with no correction.

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>

#include "exitance/mesh/grid.h"
#include "exitance/mesh/scene_mesh.h"
#include "exitance/solver/backend.h"

namespace exitance::solver {

/// Coarse receivers: per region a lattice of nodes every `stride` texels of its chart.
struct CoarseLattice {
    int stride = 1;
    std::vector<glm::dvec3> position;  ///< phi-weighted centroid of the node's texels
    std::vector<std::int32_t> region;
    std::vector<std::int32_t> a, b;  ///< lattice column and row in its region
    std::vector<double> weight;      ///< w_n = sum_t A_t phi_n(t) (m^2)
    std::vector<double> radius;      ///< from position to the farthest corner of its texels (m)
    /// All its texels are whole cells and its hat is complete: position is the lattice point
    /// and the hat's quadrature rules follow from the chart (CoarseTransport).
    std::vector<std::uint8_t> whole;
    /// Four quadrature points per node (4 n .. 4 n + 3), weights summing to 1: for a whole
    /// node a 2 x 2 rule exact for bicubic fields against the hat, else the phi-weighted
    /// centroids of its four quadrants.
    std::vector<glm::dvec3> quad_point;
    std::vector<double> quad_weight;
    /// Node n's texels: support_texel[k], phi_n there support_phi[k], k in
    /// [support_first[n], support_first[n + 1]).
    std::vector<std::int32_t> support_first;
    std::vector<std::int32_t> support_texel;
    std::vector<float> support_phi;
    /// Per region: the lattice's columns and rows, and where its slots start in slot_node
    /// (slot (a, b) is slot_base + b * columns + a; -1 where no texel lies under the hat).
    std::vector<std::int32_t> columns, rows;
    std::vector<std::int64_t> slot_base;
    std::vector<std::int32_t> slot_node;
    /// Per node the normal it receives with: its region's, or its group's (RegionGroups).
    std::vector<glm::dvec3> normal;
    /// The groups of small curved regions (curved_groups) have no lattice of their own: group
    /// g has kGroupParts parts, its texels in the quadrants about its centroid (in the plane
    /// normal to its normal), and part k = kGroupParts g + q has one node, part_node[k] (-1
    /// where the part has no texel that is not blind), whose hat is 1 over the part's texels.
    /// These nodes are evaluated at every shot and receive with their part's normal.
    static constexpr int kGroupParts = 4;
    std::vector<std::int32_t> region_group;  ///< per region its group, or -1
    std::vector<glm::dvec3> group_normal;    ///< area-weighted, unit
    std::vector<glm::dvec3> group_centroid;  ///< area-weighted
    std::vector<std::int32_t> part_node;
    std::vector<std::int32_t> part;  ///< per node its part, or -1 for a lattice node
    /// Per part kGroupSamples points that stand for its texels beside a shooter (part k's are
    /// k kGroupSamples + [0, kGroupSamples)): the area-weighted centroids and unit normals of
    /// a 4 x 4 split of its extent, weights summing to 1 (0 where empty).
    static constexpr int kGroupSamples = 16;
    std::vector<glm::dvec3> sample_point, sample_normal;
    std::vector<double> sample_weight;
    [[nodiscard]] std::size_t size() const { return weight.size(); }
};

/// Small curved regions of one mesh surface joined into groups that shoot and receive as one
/// (a column's or a chair's facets): regions smaller than a quarter of size_m^2, with no
/// boundary condition of their own, that share a vertex, lie on one side of one surface, in
/// one cube of side size_m and within one of 24 sectors of normal direction (at most about
/// 60 degrees apart). Groups of one region are not formed. Visibility still comes from the
/// real triangles (docs/decisions/0010-curved-groups.md).
struct RegionGroups {
    std::vector<std::int32_t> of_region;  ///< per region its group, or -1
    std::vector<glm::dvec3> normal;       ///< per group, area-weighted, unit
    std::vector<glm::dvec3> centroid;     ///< per group, area-weighted
    [[nodiscard]] std::size_t size() const { return normal.size(); }
};
RegionGroups curved_groups(const mesh::SceneMesh& m, double size_m);

/// An orthonormal frame (u, v) of the plane normal to the unit n, with u x v = n.
std::pair<glm::dvec3, glm::dvec3> plane_frame(const glm::dvec3& n);

/// Texels that see only the backs of one-sided surfaces (the floor inside a closed cabinet):
/// 1 where none of sixteen rays over the hemisphere meets a front, the back of a two-sided
/// surface, or nothing. They receive nothing from other surfaces, so they take no part in the
/// lattice (only the direct shots can reach them, and do not).
std::vector<std::uint8_t> blind_texels(const mesh::SceneMesh& m);

/// The lattice of `m` with nodes every `stride` texels (>= 1; 1 makes a node per texel), over
/// every texel that is not blind, and one node per group of curved_groups(m, group_size_m)
/// (0: no groups).
CoarseLattice build_coarse_lattice(const mesh::SceneMesh& m, int stride, double group_size_m = 0.0);

/// Adds sum_n phi_n(t) node_H[n] to texel_H[t] for every texel.
void add_interpolated(const CoarseLattice& lattice, const std::vector<double>& node_H,
                      std::vector<double>& texel_H);

/// Which nodes of a coarse shot are evaluated: a region's lattice is split into blocks
/// (quadtree over its rows and columns); a block's inner nodes are interpolated from its four
/// corner nodes and its centre node when its diagonal is at most `alpha` times its distance
/// from the shooter and the centre node differs from the corners' bilinear value by at most
/// `tolerance` times the largest of the five.
struct CoarseOptions {
    double alpha = 1.0;
    double tolerance = 0.05;
    /// Coarse shooters are the patches of a region within squares of this side (m), shot
    /// together, each with its own exitance; 0: one shooter per region.
    double cluster_size_m = 1.0;
    /// A closed scene (no ray escapes it): every shooter's form factors to the scene sum to 1,
    /// so each shot's node irradiances are scaled until what arrives is what was shot
    /// (docs/decisions/0009, "Closure"); what that moved is tallied (closure_lm).
    bool closed = false;
    /// Per patch, the shares of its light that rays find meeting nothing and meeting the back
    /// of a one-sided surface (shot_fates.h): each shot's ShotTally::missed_lm and backs_lm,
    /// and in a closed scene what the scaling makes arrive (shot times 1 - both). Unset: none.
    std::function<std::pair<double, double>(std::size_t patch)> fate;
};

/// One band's coarse shooting: unshot flux per patch, irradiance per node, double precision,
/// Embree visibility (the same rays as the CPU reference, for either backend), TBB over
/// nodes, sums in a fixed order (deterministic). Grid points and sensors gather the solved
/// texels instead (docs/design.md §3.9).
class CoarseTransport {
public:
    CoarseTransport(const mesh::SceneMesh& m, std::shared_ptr<const CoarseLattice> lattice,
                    const Band& band, const BackendOptions& options,
                    const CoarseOptions& coarse = {});
    ~CoarseTransport();
    CoarseTransport(const CoarseTransport&) = delete;
    CoarseTransport& operator=(const CoarseTransport&) = delete;

    /// Takes over the unshot flux per patch (lm, signed) from the backend.
    void set_unshot(std::vector<double> patch_flux);
    /// Coarse shooters (clusters of patches, CoarseOptions::cluster_size_m).
    [[nodiscard]] std::size_t shooters() const;
    /// The shooter whose patches hold the most unshot flux in magnitude, and that sum; -1
    /// when none holds any.
    [[nodiscard]] std::pair<int, double> select_shooter() const;
    /// Every patch of the shooter sends omega times its unshot flux (its own exitance over
    /// its triangle) onto the nodes and keeps (1 - omega) of it: 1 is
    /// plain shooting, above 1 overshooting (ShootingBackend::shoot_patch).
    ShotTally shoot(int shooter, double omega);
    [[nodiscard]] double unshot_lm() const;
    [[nodiscard]] double unshot_magnitude_lm() const;
    [[nodiscard]] const std::vector<double>& node_H() const { return node_H_; }
    [[nodiscard]] StageTimes times() const { return times_; }
    /// Nodes evaluated (form factor and visibility) and interpolated, over all shots.
    [[nodiscard]] long long evaluated() const { return evaluated_; }
    [[nodiscard]] long long interpolated() const { return interpolated_; }
    /// Sum over shots of |what should arrive - what arrived before scaling| (lm): the closed
    /// scene's closure correction, or 0.
    [[nodiscard]] double closure_lm() const { return closure_lm_; }

private:
    /// One shot of one sign from the shooter: its members' exitance already in
    /// Impl::member_dB, `flux` their sum (lm), `arriving` what of it should arrive in a closed
    /// scene (CoarseOptions::fate).
    ShotTally shoot_part(int shooter, double flux, double arriving);

    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::vector<double> node_H_;
    StageTimes times_;
    long long evaluated_ = 0, interpolated_ = 0;
    double closure_lm_ = 0.0;
};

}  // namespace exitance::solver
