#pragma once
/// Fitting material reflectances to measured illuminance (docs/design.md §7). Geometry and
/// visibility do not change with reflectance, so the light transport between patches is
/// computed once through the shooting backend and the fit iterates on it:
///   H = D + F B,  B = E + diag(rho) H,  sensors = D_s + G B.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"
#include "exitance/solver/backend.h"

namespace exitance::calibration {

/// The light transport of a scene at patch resolution.
struct Transport {
    std::vector<int> material;  ///< per patch
    Eigen::VectorXd E;          ///< self-emission per patch (lm/m^2)
    Eigen::VectorXd D;          ///< direct irradiance per patch from the luminaires (lux)
    Eigen::MatrixXd F;          ///< F(i, j): mean irradiance of patch i per unit exitance of j
    Eigen::MatrixXd G;          ///< G(s, j): irradiance at sensor s per unit exitance of j
    Eigen::VectorXd Ds;         ///< direct irradiance at the sensors
    long long shots = 0;
    double time_s = 0.0;
};

/// Computes the transport: the luminaires shot once with nothing reflecting (D, D_s), then
/// every patch shot once with unit exitance over its texels (a column of F and G).
/// `sensors` are the points the fit reads.
Transport compute_transport(const scene::Case& c, const mesh::SceneMesh& m,
                            const std::vector<scene::Sensor>& sensors, bool direct,
                            solver::ShootingBackend& backend,
                            const solver::BackendOptions& options);

/// The mesh the transport is computed on: the case's patches with texels no finer than a
/// third of a patch. The fit reads patch means only, and a 3 x 3 texel grid (each texel
/// integrated by 2 x 2 Gauss points) resolves a patch mean; a shot's cost is per texel, so
/// at the office's normal quality (0.05 m texels, 0.5 m patches) the transport costs about
/// a tenth as much.
mesh::MeshSettings transport_mesh_settings(const scene::SolverSettings& s);

/// Patch exitance B for the reflectances `rho` (per patch), by fixed-point iteration of
/// B = E + diag(rho) (D + F B) (converges since rho F has spectral radius below 1).
Eigen::VectorXd solve_exitance(const Transport& t, const Eigen::VectorXd& rho);

struct FitMaterial {
    std::string name;
    int material = -1;
    double initial = 0.0, reflectance = 0.0, std = 0.0;
    bool fitted = true;        ///< false: no sensor is sensitive to it (kept at its initial value)
    double sensitivity = 0.0;  ///< largest |d sensor / d rho| over the sensors, lux
};

struct FitSensor {
    std::string name;
    double measured_lux = 0.0, initial_lux = 0.0, fitted_lux = 0.0;
};

struct FitResult {
    std::vector<FitMaterial> materials;
    std::vector<FitSensor> sensors;
    std::vector<std::string> warnings;  ///< insensitive materials, strongly correlated pairs
    double rms_before = 0.0, rms_after = 0.0, mbe_before = 0.0, mbe_after = 0.0;
    int iterations = 0;
    double transport_s = 0.0, fit_s = 0.0;
    std::vector<std::vector<double>> correlation;  ///< among the fitted materials
};

/// Ceres: the free materials' reflectances in [fit].bounds minimising the (Huber or squared)
/// residuals fitted - measured over `sensors` (each with measured_lux), with std from
/// ceres::Covariance (residuals scaled by the loss scale, the reading's assumed sigma).
FitResult fit_reflectances(const scene::Case& c, const std::vector<scene::Sensor>& sensors,
                           const Transport& t);

/// Reads a measurements CSV (`name,x,y,z,nx,ny,nz,lux`, header required). Throws
/// scene::InputError naming file:line for a bad row.
std::vector<scene::Sensor> read_measurements(const std::string& path);

}  // namespace exitance::calibration
