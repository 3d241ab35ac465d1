/// The table of shooting backends and how `auto` chooses among them (backends.h).

#include "backends.h"

#include <algorithm>

#include <fmt/format.h>

#include "exitance/gpu/gl_backend.h"
#include "exitance/gpu/view_gl.h"

namespace exitance::app {
namespace {

std::unique_ptr<solver::ShootingBackend> make_cpu(const scene::SolverSettings&) {
    return solver::make_cpu_backend();
}

std::vector<std::string> describe_cpu() {
    return {solver::cpu_backend_summary()};
}

std::unique_ptr<solver::ShootingBackend> make_gl(const scene::SolverSettings& s) {
    gpu::GlOptions go;
    go.item_buffer_size = s.item_buffer_px;
    return gpu::make_gl_backend(go);
}

std::vector<std::string> describe_gl() {
    const gpu::GlInfo gl = gpu::probe_gl();
    return {gl.platform, "GL vendor   " + gl.vendor, "GL renderer " + gl.renderer,
            "GL version  " + gl.version};
}

bool software_rasteriser(const std::string& device) {
    return device.find("llvmpipe") != std::string::npos ||
           device.find("softpipe") != std::string::npos;
}

}  // namespace

const std::vector<BackendKind>& backend_kinds() {
    static const std::vector<BackendKind> kinds = {
        {"cpu", make_cpu, nullptr, describe_cpu, false},
        {"gl", make_gl, gpu::render_views_gl, describe_gl, true},
    };
    return kinds;
}

const BackendKind* find_backend(std::string_view name) {
    for (const BackendKind& k : backend_kinds()) {
        if (name == k.name) return &k;
    }
    return nullptr;
}

std::unique_ptr<solver::ShootingBackend> make_backend(const scene::SolverSettings& settings,
                                                      std::string& note, const Workload& work) {
    note.clear();
    if (settings.backend != "auto") {
        const BackendKind* kind = find_backend(settings.backend);
        if (!kind)
            throw solver::BackendError(fmt::format("unknown backend '{}'", settings.backend));
        try {
            return kind->make_shooter(settings);
        } catch (const solver::BackendError& e) {
            throw solver::BackendError(fmt::format("backend {}: {}", kind->name, e.what()));
        }
    }
    const BackendKind& cpu = *find_backend("cpu");
    const auto preferred = std::find_if(backend_kinds().begin(), backend_kinds().end(),
                                        [](const BackendKind& k) { return k.preferred; });
    try {
        std::unique_ptr<solver::ShootingBackend> fast = preferred->make_shooter(settings);
        if (!software_rasteriser(fast->device()) || work.texels == 0) {
            note = fmt::format("auto: {}", preferred->name);
            return fast;
        }
        // Measured on 2 cores of this project's CI machine kind (docs/PERFORMANCE.md): a
        // texel shot costs the cpu reference about kCpuTexelShotS per texel, and gl on
        // llvmpipe kGlStartS to start plus kGlTexelShotS per texel. Coarse shots run on the
        // CPU either way.
        constexpr double kCpuTexelShotS = 2.1e-6, kGlStartS = 1.5, kGlTexelShotS = 1.5e-7;
        const double shots = double(std::max<std::size_t>(work.texel_shots, 1));
        const double cpu_s = kCpuTexelShotS * double(work.texels) * shots;
        const double gl_s = kGlStartS + kGlTexelShotS * double(work.texels) * shots;
        note = fmt::format(
            "auto: {}, since {} texel shots over {} texels would take about "
            "{:.2g} s on cpu and {:.2g} s on gl ({})",
            cpu_s <= gl_s ? "cpu" : "gl", work.texel_shots, work.texels, cpu_s, gl_s,
            "a software rasteriser");
        if (cpu_s <= gl_s) return cpu.make_shooter(settings);
        return fast;
    } catch (const solver::BackendError& e) {
        note = std::string("auto: cpu, since ") + e.what();
    }
    return cpu.make_shooter(settings);
}

}  // namespace exitance::app
