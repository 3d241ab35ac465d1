#pragma once
/// What the grid points and sensors (virtual receivers: they neither reflect nor occlude) get
/// from each shot a backend makes, in double precision with Embree occlusion rays: the same
/// kernels and the same visibility as the CPU backend's texels. Both backends use it. There are
/// few such points, and a reading must see a shadow's edge as exactly as a ray can: one
/// item-buffer pixel decides a luminaire all or nothing at a point on the edge (before: the
/// soak's seed 1022, a sensor +7.7 % on gl, -0.1 % on cpu). docs/design.md §4.2.

#include <memory>
#include <vector>

#include "exitance/mesh/grid.h"
#include "exitance/mesh/scene_mesh.h"
#include "exitance/solver/backend.h"

namespace exitance::solver {

class VirtualShots {
public:
    /// Builds its own occluder scene from `m` (receivers copied).
    VirtualShots(const mesh::SceneMesh& m, const mesh::VirtualReceivers& receivers,
                 const BackendOptions& options);
    ~VirtualShots();
    VirtualShots(const VirtualShots&) = delete;
    VirtualShots& operator=(const VirtualShots&) = delete;

    /// A luminaire's direct light (the receivers' `direct` flag weighs it).
    void point(const PointSource& source);
    /// A patch shooting exitance `dB` (lm/m^2 over its triangle).
    void patch(const mesh::Patch& shooter, double dB);
    /// Daylight through an opening's triangle, as ShootingBackend::shoot_glazing.
    void glazing(const mesh::Patch& shooter, const PointSource& through);
    /// Irradiance found elsewhere (the sun), one value per receiver.
    void given(const std::vector<double>& E);

    /// Irradiance (lux) gathered so far, per receiver.
    [[nodiscard]] const std::vector<double>& irradiance() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace exitance::solver
