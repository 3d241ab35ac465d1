// One progressive-refinement shot on a real case (default: the office), on the CPU reference:
// how many receiving texels per second a shot processes, with and without visibility.
//
//   exitance_bench [--case=cases/office/office.toml] [--quality=normal] [benchmark flags]

#include <cstring>
#include <string>

#include <benchmark/benchmark.h>

#include "pipeline.h"

namespace {

using namespace exitance;

std::string g_case = std::string(EXITANCE_SOURCE_DIR) + "/cases/office/office.toml";
std::string g_quality = "normal";

/// The prepared case, loaded once for every benchmark.
app::Prepared& prepared() {
    static app::Prepared p = [] {
        app::RunOptions o;
        o.overrides.push_back({"solver.quality", g_quality});
        return app::prepare(g_case, o);
    }();
    return p;
}

void shot(benchmark::State& state, bool shadows, int samples) {
    app::Prepared& p = prepared();
    auto backend = solver::make_cpu_backend();
    const mesh::VirtualReceivers receivers = mesh::virtual_receivers(p.grids, p.c.sensors);
    solver::Band band;
    for (std::size_t t = 0; t < p.mesh.texels.size(); ++t) {
        const auto& r = p.mesh.regions[static_cast<std::size_t>(p.mesh.texels.region[t])];
        band.rho.push_back(p.c.materials[static_cast<std::size_t>(r.material)].reflectance);
        band.emission.push_back(0.0);
    }
    solver::BackendOptions bo;
    bo.shadows = shadows;
    bo.shooter_samples = samples;
    backend->upload(p.mesh, receivers, band, bo);
    for (const auto& l : p.c.luminaire_instances()) backend->shoot_point({l.position, l.flux_lm});
    for (auto _ : state) {
        const auto [patch, flux] = backend->select_shooter();
        benchmark::DoNotOptimize(backend->shoot_patch(patch));
    }
    const double receivers_per_shot = double(p.mesh.texels.size() + receivers.size());
    state.counters["texels"] = double(p.mesh.texels.size());
    state.counters["patches"] = double(p.mesh.patches.size());
    state.counters["texels/s"] = benchmark::Counter(receivers_per_shot * double(state.iterations()),
                                                    benchmark::Counter::kIsRate);
    state.counters["shots/s"] = benchmark::Counter(double(state.iterations()),
                                                   benchmark::Counter::kIsRate);
}

void BM_CpuShot_NoShadows(benchmark::State& s) { shot(s, false, 1); }
void BM_CpuShot_Shadows1(benchmark::State& s) { shot(s, true, 1); }
void BM_CpuShot_Shadows4(benchmark::State& s) { shot(s, true, 4); }
BENCHMARK(BM_CpuShot_NoShadows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CpuShot_Shadows1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CpuShot_Shadows4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    int kept = 1;
    for (int k = 1; k < argc; ++k) {
        if (std::strncmp(argv[k], "--case=", 7) == 0) {
            g_case = argv[k] + 7;
        } else if (std::strncmp(argv[k], "--quality=", 10) == 0) {
            g_quality = argv[k] + 10;
        } else {
            argv[kept++] = argv[k];
        }
    }
    argc = kept;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    benchmark::AddCustomContext("case", g_case);
    benchmark::AddCustomContext("quality", g_quality);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
