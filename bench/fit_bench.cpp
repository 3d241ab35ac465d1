// `exitance fit` on the office: 4 free materials, 14 readings (cases/office/office_fit.toml
// and measurements.csv), on the cpu reference: the transport (one shot per patch) and the
// Ceres fit on it, at draft and normal meshes (uniform patches), on the transport mesh
// `exitance fit` uses (texels no finer than a third of a patch).
//
//   exitance_fit_bench [benchmark flags]      Benchmarks: BM_FitOffice/<0 draft, 1 normal>

#include <string>

#include <benchmark/benchmark.h>

#include "exitance/calibration/fit.h"
#include "pipeline.h"
#include "settings.h"

namespace {

using namespace exitance;

void BM_FitOffice(benchmark::State& state) {
    const std::string dir = std::string(EXITANCE_SOURCE_DIR) + "/cases/office/";
    app::RunOptions o;
    o.overrides = {{"solver.backend", "\"cpu\""},
                   {"solver.quality", state.range(0) == 0 ? "\"draft\"" : "\"normal\""},
                   {"solver.adaptive", "false"}};
    app::Prepared p = app::prepare(dir + "office_fit.toml", o);
    p.mesh = mesh::build_scene_mesh(p.c, calibration::transport_mesh_settings(p.c.solver));
    const std::vector<scene::Sensor> readings =
        calibration::read_measurements(dir + "measurements.csv");
    double transport_s = 0.0, fit_s = 0.0;
    for (auto _ : state) {
        auto backend = solver::make_cpu_backend();
        const solver::BackendOptions bo = app::backend_options(p.c.solver, p.plan);
        const calibration::Transport t =
            calibration::compute_transport(p.c, p.mesh, readings, true, *backend, bo);
        const calibration::FitResult r = calibration::fit_reflectances(p.c, readings, t);
        transport_s += r.transport_s;
        fit_s += r.fit_s;
        benchmark::DoNotOptimize(r.rms_after);
    }
    state.counters["patches"] = double(p.mesh.patches.size());
    state.counters["readings"] = double(readings.size());
    state.counters["transport_s"] =
        benchmark::Counter(transport_s, benchmark::Counter::kAvgIterations);
    state.counters["fit_s"] = benchmark::Counter(fit_s, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FitOffice)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
