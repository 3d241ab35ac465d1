// Soak: seeded random scenes, each solved on both backends and by the Monte Carlo reference
// (issues 23 and 29). Boxes and rectangles of random size and pose, reflectances 0 to 0.95, one
// to eight luminaires (isotropic, IES and EULUMDAT), random grids and sensors. Every run must
// be finite; every sensor, on either backend, must lie within the larger of 3 x the
// reference's 95 % half-width and kSoakBar of the reference (run to a 0.5 % half-width);
// balance_error, each ledger term found on its own, must stay within 1e-2; gl's all-surface
// mean irradiance must be within 2 % of cpu's. EXITANCE_SOAK_SCENES=N runs N scenes instead of
// CI's 50, EXITANCE_SOAK_FIRST=S starts at seed S, EXITANCE_SOAK_DIR=D keeps a copy of each
// scene (to rerun one with `exitance solve` or `exitance reference`); the worst figures are
// printed (docs/ACCURACY.md, "Soak").

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "../support/temp_dir.h"
#include "backends.h"
#include "exitance/reference/reference.h"
#include "pipeline.h"

namespace exitance {
namespace {

constexpr double kPi = std::numbers::pi;
/// How far a sensor may lie from the reference at quality normal, on either backend (beside 3
/// x the reference's interval): the 1 % issue 29 asks for. Sensors gather the solved texels
/// (docs/design.md §3.9); while they summed the coarse level's shots, 5 of CI's 204 values
/// lay beyond it, worst -2.5 % (seed 1018 s0). docs/ACCURACY.md "Soak".
constexpr double kSoakBar = 0.01;

/// A solid box [-sx, sx] x [-sy, sy] x [0, h] as OBJ, its faces counter-clockwise seen from
/// outside.
std::string box_obj(double sx, double sy, double h) {
    std::string s;
    for (int k = 0; k < 8; ++k) {
        s += fmt::format("v {:.6f} {:.6f} {:.6f}\n", (k & 1) ? sx : -sx, (k & 2) ? sy : -sy,
                         (k & 4) ? h : 0.0);
    }
    // Corner k has x from bit 0, y from bit 1, z from bit 2 (1-based in OBJ).
    s += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    return s;
}

/// Scene `seed`: a room W x D x H with up to four solid boxes on its floor, each in a cell of
/// its own (turned about z, never touching another), up to two rectangles hung at random, the
/// luminaires above the boxes, a floor grid and up to four sensors. The boxes' OBJ files go
/// into `dir`.
std::string random_scene(unsigned seed, const testing::TempDir& dir) {
    std::mt19937 rng(seed);
    const auto uniform = [&](double a, double b) {
        return std::uniform_real_distribution<double>(a, b)(rng);
    };
    const auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    const double W = uniform(2.0, 8.0), D = uniform(2.0, 8.0), H = uniform(2.4, 4.0);
    std::string s = fmt::format("name = \"soak-{}\"\n[solver]\nquality = \"normal\"\n", seed);
    const int materials = pick(1, 4);
    for (int k = 0; k < materials; ++k) {
        s += fmt::format("[[material]]\nname = \"m{}\"\nreflectance = {:.4f}\n", k,
                         uniform(0.0, 0.95));
    }
    const auto material = [&] { return fmt::format("m{}", pick(0, materials - 1)); };
    s += fmt::format(
        "[[surface]]\nname = \"room\"\nbox = {{ min = [0, 0, 0], max = [{:.4f}, {:.4f}, {:.4f}] "
        "}}\nmaterial = \"{}\"\nmaterials = {{ floor = \"{}\", ceiling = \"{}\" }}\n",
        W, D, H, material(), material(), material());
    // Boxes: the floor in a 2 x 2 grid of cells; a box's footprint diagonal fits its cell.
    double top = 0.0;
    const int boxes = pick(0, 4);
    for (int k = 0; k < boxes; ++k) {
        const double cw = W / 2.0, cd = D / 2.0;
        const double cx = (k % 2 + 0.5) * cw, cy = (k / 2 + 0.5) * cd;
        const double reach = 0.4 * std::min(cw, cd);  // half the footprint's diagonal at most
        const double a = uniform(0.2, 1.0) * reach, b = uniform(0.2, 1.0) * reach;
        const double h = uniform(0.2, 0.5) * H;
        top = std::max(top, h);
        const double sx = a / std::sqrt(2.0), sy = b / std::sqrt(2.0);
        // A solid box faces out: a mesh (a `box` surface is a room, facing in).
        const std::string obj = fmt::format("soak{}-box{}.obj", seed, k);
        dir.write(obj, box_obj(sx, sy, h));
        s += fmt::format(
            "[[surface]]\nname = \"box{}\"\nmesh = \"{}\"\ntransform = {{ rotate_deg = [0, 0, "
            "{:.2f}], translate = [{:.4f}, {:.4f}, 0] }}\nmaterial = \"{}\"\n",
            k, obj, uniform(0.0, 90.0), cx, cy, material());
    }
    // Rectangles: square panels above the boxes, tilted at random, inside the room.
    const int panels = pick(0, 2);
    for (int k = 0; k < panels; ++k) {
        const double side = uniform(0.2, 0.3) * std::min({W, D, H - top});
        const double z0 = top + 0.5 * (H - top), tilt = uniform(0.0, kPi), turn = uniform(0.0, kPi);
        const double ux = side * std::cos(turn), uy = side * std::sin(turn);
        const double vx = -side * std::sin(turn) * std::cos(tilt),
                     vy = side * std::cos(turn) * std::cos(tilt), vz = side * std::sin(tilt);
        const double ox = uniform(0.3, 0.7) * W - 0.5 * (ux + vx),
                     oy = uniform(0.3, 0.7) * D - 0.5 * (uy + vy), oz = z0 - 0.5 * vz;
        s += fmt::format(
            "[[surface]]\nname = \"panel{}\"\nrectangle = {{ origin = [{:.4f}, {:.4f}, {:.4f}], "
            "u = [{:.4f}, {:.4f}, 0], v = [{:.4f}, {:.4f}, {:.4f}] }}\nmaterial = \"{}\"\n"
            "two_sided = true\n",
            k, ox, oy, oz, ux, uy, vx, vy, vz, material());
    }
    // Luminaires: between the boxes' tops and the ceiling, clear of the panels' band.
    const int lamps = pick(1, 8);
    const std::string office = std::string(EXITANCE_SOURCE_DIR) + "/cases/office/";
    for (int k = 0; k < lamps; ++k) {
        const double x = uniform(0.1, 0.9) * W, y = uniform(0.1, 0.9) * D;
        const double z = H - uniform(0.02, 0.2) * (H - top);
        const int kind = pick(0, 2);
        s += fmt::format("[[luminaire]]\nname = \"lamp{}\"\nposition = [{:.4f}, {:.4f}, {:.4f}]\n",
                         k, x, y, z);
        if (kind == 0) {
            s += fmt::format("flux_lm = {:.1f}\n", uniform(100.0, 5000.0));
        } else {
            s += fmt::format("photometry = \"{}\"\n",
                             office + (kind == 1 ? "downlight.ies" : "linear.ldt"));
        }
    }
    s += fmt::format(
        "[[grid]]\nname = \"floor\"\nover = \"room/floor\"\nheight_m = {:.3f}\n"
        "border_m = {:.3f}\n",
        uniform(0.0, 0.9), uniform(0.0, 0.4));
    const int sensors = pick(0, 4);
    for (int k = 0; k < sensors; ++k) {
        const double th = uniform(0.0, kPi), ph = uniform(0.0, 2.0 * kPi);
        s += fmt::format(
            "[[sensor]]\nname = \"s{}\"\nposition = [{:.4f}, {:.4f}, {:.4f}]\nnormal = [{:.4f}, "
            "{:.4f}, {:.4f}]\n",
            k, uniform(0.05, 0.95) * W, uniform(0.05, 0.95) * D,
            top + uniform(0.05, 0.5) * (H - top), std::sin(th) * std::cos(ph),
            std::sin(th) * std::sin(ph), std::cos(th));
    }
    return s;
}

struct Outcome {
    double mean = 0.0;     ///< all-surface mean irradiance (lx)
    double balance = 0.0;  ///< balance_error
    bool finite = true;
    std::vector<double> sensors;  ///< lux, in the case's order
};

/// The reference at the case's sensors, to a 0.5 % half-width (60 s at most).
reference::Estimate reference_at_sensors(const std::string& path) {
    const app::Prepared p = app::prepare(path, {});
    const mesh::VirtualReceivers r = mesh::virtual_receivers({}, p.c.sensors);
    reference::Options o;
    o.target = 0.005;
    o.time_limit_s = 60.0;
    return reference::estimate(p.c, p.mesh, r, r.size(), o);
}

Outcome solve(const std::string& path, const std::string& backend) {
    app::RunOptions o;
    o.overrides = {{"solver.backend", "\"" + backend + "\""}};
    app::Prepared p = app::prepare(path, o);
    report::RunInfo info;
    const solver::Solution s = app::run(p, o, info);
    Outcome r;
    r.sensors = s.sensor_lux;
    double area = 0.0, incident = 0.0;
    for (std::size_t k = 0; k < p.mesh.patches.size(); ++k) {
        area += p.mesh.patches[k].area_m2;
        incident += s.patches[k].incident_lm;
        r.finite = r.finite && std::isfinite(s.patches[k].incident_lm) &&
                   std::isfinite(s.patches[k].exitance_lm_m2);
    }
    for (double h : s.texel_H) r.finite = r.finite && std::isfinite(h);
    for (const auto& g : s.grids) {
        for (double lux : g.lux) r.finite = r.finite && std::isfinite(lux);
    }
    for (double lux : s.sensor_lux) r.finite = r.finite && std::isfinite(lux);
    r.mean = incident / area;
    r.balance = s.energy.balance_error();
    r.finite = r.finite && std::isfinite(r.mean) && std::isfinite(r.balance);
    return r;
}

TEST(Soak, RandomScenesStayFiniteAndMatchTheReferenceOnBothBackends) {
    const char* env = std::getenv("EXITANCE_SOAK_SCENES");
    const int scenes = env != nullptr ? std::max(1, std::atoi(env)) : 50;
    const char* keep = std::getenv("EXITANCE_SOAK_DIR");    // a copy of each scene there
    const char* from = std::getenv("EXITANCE_SOAK_FIRST");  // the first seed (1000)
    const unsigned first = from != nullptr ? static_cast<unsigned>(std::atoi(from)) : 1000u;
    bool gl = true;
    try {
        app::find_backend("gl")->describe();
    } catch (const solver::BackendError&) {
        gl = false;  // cpu alone, where no EGL context can be had
    }
    const testing::TempDir dir;
    double worst_cpu = 0.0, worst_gl = 0.0, worst_gap = 0.0, worst_ref = 0.0;
    unsigned worst_ref_seed = 0;
    long long points = 0;
    unsigned worst_gap_seed = 0;
    for (int k = 0; k < scenes; ++k) {
        const auto seed = static_cast<unsigned>(first + k);
        const std::string path =
            dir.write(fmt::format("soak{}.toml", seed), random_scene(seed, dir));
        if (keep != nullptr) {
            for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
                if (e.path().filename().string().rfind(fmt::format("soak{}", seed), 0) == 0) {
                    std::filesystem::copy_file(e.path(),
                                               std::filesystem::path(keep) / e.path().filename(),
                                               std::filesystem::copy_options::overwrite_existing);
                }
            }
        }
        const reference::Estimate ref = reference_at_sensors(path);
        // Every sensor against the reference: within 3 x its half-width (a 0.3 % chance of
        // a false alarm per point), or kSoakBar.
        const auto against_reference = [&](const Outcome& o, const char* backend, double bar) {
            ASSERT_EQ(o.sensors.size(), ref.points.size());
            for (std::size_t i = 0; i < ref.points.size(); ++i) {
                const reference::PointEstimate& e = ref.points[i];
                const double diff = o.sensors[i] - e.lux;
                EXPECT_LE(std::abs(diff), std::max(3.0 * e.ci95_lux, bar * std::abs(e.lux)))
                    << "seed " << seed << ", sensor s" << i << " on " << backend << ": "
                    << o.sensors[i] << " lx, reference " << e.lux << " +- " << e.ci95_lux;
                if (e.lux > 0.0 && e.reached) {
                    const double rel = std::abs(diff) / e.lux;
                    if (rel > worst_ref) {
                        worst_ref = rel;
                        worst_ref_seed = seed;
                    }
                }
                ++points;
            }
        };
        // Found term by term (docs/design.md §3.5), the balance is the discretisation's loss
        // or gain plus the rays' estimate of what leaves an open scene: at most 1 %.
        const Outcome cpu = solve(path, "cpu");
        EXPECT_TRUE(cpu.finite) << "seed " << seed;
        EXPECT_LE(cpu.balance, 1e-2) << "seed " << seed;
        worst_cpu = std::max(worst_cpu, cpu.balance);
        against_reference(cpu, "cpu", kSoakBar);
        if (!gl) continue;
        const Outcome g = solve(path, "gl");
        EXPECT_TRUE(g.finite) << "seed " << seed;
        EXPECT_LE(g.balance, 1e-2) << "seed " << seed;
        against_reference(g, "gl", kSoakBar);
        const double gap = std::abs(g.mean - cpu.mean) / cpu.mean;
        EXPECT_LE(gap, 0.02) << "seed " << seed << ": gl " << g.mean << " lx, cpu " << cpu.mean;
        worst_gl = std::max(worst_gl, g.balance);
        if (gap > worst_gap) {
            worst_gap = gap;
            worst_gap_seed = seed;
        }
    }
    std::printf(
        "soak: %d scenes%s; worst balance_error cpu %.2g, gl %.2g; worst gl-cpu gap in the "
        "all-surface mean %.3g %% (seed %u); %lld sensor values against the reference, worst "
        "%.3g %% (seed %u)\n",
        scenes, gl ? " on cpu and gl" : " on cpu (no gl here)", worst_cpu, worst_gl,
        100.0 * worst_gap, worst_gap_seed, points, 100.0 * worst_ref, worst_ref_seed);
}

}  // namespace
}  // namespace exitance
