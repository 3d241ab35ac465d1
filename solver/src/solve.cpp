/// The progressive loop and the reduction of backend results into what reports need.

#include "exitance/solver/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace exitance::solver {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Band make_band(const scene::Case& c, const mesh::SceneMesh& m, const EffectPlan& plan) {
    Band band;
    const std::size_t n = m.texels.size();
    band.rho.resize(n);
    band.emission.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
        const mesh::Region& r = m.regions[static_cast<std::size_t>(m.texels.region[t])];
        const scene::Material& mat = c.materials[static_cast<std::size_t>(r.material)];
        band.rho[t] = plan.interreflection.on ? mat.reflectance : 0.0;
        band.emission[t] = plan.direct.on ? r.bc.exitance_lm_m2 : 0.0;
    }
    return band;
}

/// Refinement rounds at one checkpoint: split patches above the CV threshold (to half their
/// size, down to min_size_m), and in the first round coarsen patches at or above the starting
/// size whose CV is below a quarter of it (to twice their size, up to max_size_m), until no
/// face changes. Returns, per texel of the new order, its index before (empty: no change).
std::vector<std::int32_t> refine(mesh::SceneMesh& m, std::vector<double>& H,
                                 const RefineOptions& o, bool coarsen, int& rounds) {
    std::vector<std::int32_t> total;
    for (int round = 0; round < o.max_rounds; ++round) {
        // repatch clamps the sizes to [min_size_m, max_size_m]: a patch already at a bound
        // changes nothing there.
        std::vector<double> scale(m.patches.size(), 1.0);
        for (std::size_t p = 0; p < m.patches.size(); ++p) {
            const double cv = patch_cv(m, H, p);
            if (cv > o.cv) {
                scale[p] = 0.5;
            } else if (coarsen && round == 0 && cv < 0.25 * o.cv &&
                       mesh::size_field_at(m, static_cast<int>(p)) >= o.start_size_m) {
                scale[p] = 2.0;
            }
        }
        int changed = 0;
        const std::vector<std::int32_t> old = mesh::repatch(m, scale, o.min_size_m, o.max_size_m, &changed);
        if (changed == 0) break;
        ++rounds;
        std::vector<double> h2(old.size());
        for (std::size_t t = 0; t < old.size(); ++t) h2[t] = H[static_cast<std::size_t>(old[t])];
        H.swap(h2);
        if (total.empty()) {
            total = old;
        } else {
            std::vector<std::int32_t> composed(old.size());
            for (std::size_t t = 0; t < old.size(); ++t) {
                composed[t] = total[static_cast<std::size_t>(old[t])];
            }
            total.swap(composed);
        }
    }
    return total;
}

}  // namespace

double patch_cv(const mesh::SceneMesh& m, const std::vector<double>& texel_H, std::size_t p) {
    const mesh::Patch& pa = m.patches[p];
    CompensatedSum ha, h2a;
    for (int k = 0; k < pa.texel_count; ++k) {
        const std::size_t t = static_cast<std::size_t>(pa.first_texel + k);
        const double a = m.texels.area_m2[t], h = texel_H[t];
        ha.add(h * a);
        h2a.add(h * h * a);
    }
    const double mean = ha.value() / pa.area_m2;
    const double var = std::max(0.0, h2a.value() / pa.area_m2 - mean * mean);
    return mean > 0.0 ? std::sqrt(var) / mean : 0.0;
}

void CompensatedSum::add(double x) {
    const double t = sum_ + x;
    c_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
}

double PointSource::intensity_cd(const glm::dvec3& dir) const {
    if (!photometry) return flux_lm / (4.0 * std::numbers::pi);
    return intensity_scale * scene::intensity_cd(*photometry, frame, dir);
}

double Energy::balance_error() const {
    if (emitted_lm <= 0.0) return 0.0;
    return std::abs(emitted_lm - absorbed_lm - escaped_lm - unshot_lm) / emitted_lm;
}

Solution solve(const scene::Case& c, mesh::SceneMesh& m,
               const std::vector<mesh::GridPoints>& grids, const EffectPlan& plan,
               ShootingBackend& backend, const SolveOptions& options, const Progress& progress) {
    Solution s;
    s.patches_start = m.patches.size();
    Band band = make_band(c, m, plan);
    const mesh::VirtualReceivers receivers = mesh::virtual_receivers(grids, c.sensors);
    BackendOptions bo = options.backend;
    bo.shadows = plan.shadows.on;
    backend.upload(m, receivers, band, bo);

    CompensatedSum emitted, absorbed, escaped;
    for (std::size_t t = 0; t < m.texels.size(); ++t) {
        emitted.add(band.emission[t] * m.texels.area_m2[t]);
    }
    const auto tally = [&](const ShotTally& st) {
        absorbed.add(st.absorbed_lm);
        escaped.add(st.shot_lm - st.arrived_lm);
        ++s.shots;
    };

    auto t0 = std::chrono::steady_clock::now();
    if (plan.direct.on) {
        for (const scene::LuminaireInstance& l : c.luminaire_instances()) {
            emitted.add(l.flux_lm);
            tally(backend.shoot_point(
                {l.position, l.flux_lm, l.photometry, l.frame, l.intensity_scale}));
        }
    }
    s.direct_s = seconds_since(t0);

    // Refinement checkpoints: after the direct light (the luminaires, or the first shot of
    // every self-luminous patch), and after a first solve to ten times the target.
    const RefineOptions& ro = options.refine;
    long long emitters = 0;
    for (const mesh::Patch& p : m.patches) {
        emitters += band.emission[static_cast<std::size_t>(p.first_texel)] > 0.0 ? 1 : 0;
    }
    int checkpoints_done = 0;
    const auto checkpoint = [&](bool coarsen) {
        const auto tr = std::chrono::steady_clock::now();
        std::vector<double> H, vH;
        backend.read_irradiance(H, vH);
        const std::vector<std::int32_t> old = refine(m, H, ro, coarsen, s.refine_rounds);
        if (!old.empty()) {
            band = make_band(c, m, plan);
            backend.repatch(m, band, old);
        }
        ++checkpoints_done;
        s.refine_s += seconds_since(tr);
    };

    t0 = std::chrono::steady_clock::now();
    const double total = emitted.value();
    const double target = options.converge * total;
    if (ro.enabled && s.shots > 0) checkpoint(true);
    double unshot = backend.unshot_lm();
    while (unshot > target && s.shots < options.max_shots) {
        if (ro.enabled && checkpoints_done == 0 && s.shots >= emitters) checkpoint(true);
        if (ro.enabled && checkpoints_done == 1 && unshot <= 10.0 * target) checkpoint(false);
        const auto [patch, flux] = backend.select_shooter();
        if (patch < 0 || flux <= 0.0) break;
        tally(backend.shoot_patch(patch));
        unshot = backend.unshot_lm();
        if (progress && s.shots % 16 == 0 && !progress(s.shots, total > 0 ? unshot / total : 0.0)) {
            break;
        }
    }
    s.solve_s = seconds_since(t0);
    s.converged = unshot <= target;
    s.energy = {total, absorbed.value(), escaped.value(), unshot};
    s.unshot_fraction = total > 0.0 ? unshot / total : 0.0;
    s.stage = backend.times();

    // Gather: per-texel results into patches, grids and sensors.
    t0 = std::chrono::steady_clock::now();
    std::vector<double> virtual_H;
    backend.read_irradiance(s.texel_H, virtual_H);
    const std::size_t nt = m.texels.size();
    s.texel_B.resize(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        s.texel_B[t] = band.emission[t] + band.rho[t] * s.texel_H[t];
    }
    s.patches.resize(m.patches.size());
    std::vector<double> cvs;
    cvs.reserve(m.patches.size());
    for (std::size_t p = 0; p < m.patches.size(); ++p) {
        const mesh::Patch& pa = m.patches[p];
        CompensatedSum ha, ba, aa;
        for (int k = 0; k < pa.texel_count; ++k) {
            const std::size_t t = static_cast<std::size_t>(pa.first_texel + k);
            const double a = m.texels.area_m2[t], h = s.texel_H[t];
            ha.add(h * a);
            ba.add(s.texel_B[t] * a);
            aa.add((1.0 - band.rho[t]) * h * a);
        }
        PatchResult& r = s.patches[p];
        r.incident_lm = ha.value();
        r.absorbed_lm = aa.value();
        r.illuminance_lux = ha.value() / pa.area_m2;
        r.exitance_lm_m2 = ba.value() / pa.area_m2;
        r.cv = patch_cv(m, s.texel_H, p);
        cvs.push_back(r.cv);
    }
    if (!cvs.empty()) {
        std::sort(cvs.begin(), cvs.end());
        const std::size_t k = std::min(cvs.size() - 1,
                                       static_cast<std::size_t>(std::ceil(0.95 * cvs.size())) - 1);
        s.patch_density_cv_p95 = cvs[k];
    }
    for (std::size_t g = 0; g < grids.size(); ++g) {
        GridResult gr;
        gr.name = grids[g].name;
        gr.spacing_m = grids[g].spacing_m;
        gr.points = grids[g].points;
        const auto first = static_cast<std::size_t>(receivers.grid_first[g]);
        gr.lux.assign(virtual_H.begin() + first, virtual_H.begin() + first + gr.points.size());
        CompensatedSum sum;
        for (double e : gr.lux) sum.add(e);
        gr.avg_lux = sum.value() / static_cast<double>(gr.lux.size());
        gr.min_lux = *std::min_element(gr.lux.begin(), gr.lux.end());
        gr.max_lux = *std::max_element(gr.lux.begin(), gr.lux.end());
        gr.u0 = gr.avg_lux > 0.0 ? gr.min_lux / gr.avg_lux : 0.0;
        s.grids.push_back(std::move(gr));
    }
    s.sensor_lux.assign(virtual_H.begin() + receivers.sensor_first, virtual_H.end());
    s.gather_s = seconds_since(t0);
    return s;
}

double surface_mean_lux(const mesh::SceneMesh& m, const Solution& s, const std::string& name) {
    const std::vector<int> regions = mesh::find_regions(m, name);
    CompensatedSum ha, area;
    for (std::size_t t = 0; t < m.texels.size(); ++t) {
        if (std::find(regions.begin(), regions.end(), m.texels.region[t]) == regions.end()) {
            continue;
        }
        ha.add(s.texel_H[t] * m.texels.area_m2[t]);
        area.add(m.texels.area_m2[t]);
    }
    return area.value() > 0.0 ? ha.value() / area.value() : 0.0;
}

}  // namespace exitance::solver
