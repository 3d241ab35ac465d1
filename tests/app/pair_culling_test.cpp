// Pair culling changes no result on either backend: the pairs it skips are those whose form
// factor is zero by geometry (back to back, facing away, beyond each other's planes).

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "exitance/solver/exchange.h"
#include "exitance/solver/plan.h"
#include "exitance/solver/solve.h"
#include "../support/scene_builders.h"
#include "../support/per_backend.h"

namespace exitance {
namespace {

using glm::dvec3;

class PairCulling : public testing::PerBackend {
protected:
    std::unique_ptr<solver::ShootingBackend> backend() {
        scene::SolverSettings s;
        s.item_buffer_px = 1024;
        return app::find_backend(GetParam())->make_shooter(s);
    }
};

TEST_P(PairCulling, SkippingPairsThatCannotExchangeChangesNothing) {
    // The desk room plus a shelf on the wall and a two-sided screen: back-to-back sides,
    // faces turned away from each other, and surfaces beyond each other's planes.
    scene::Case c = testing::desk_room(0.6);
    c.surfaces.push_back(
        testing::rectangle("shelf", {0.0, 1.0, 1.8}, {0.3, 0, 0}, {0, 1.0, 0}, false));
    c.surfaces.push_back(
        testing::rectangle("screen", {2.5, 0.5, 0.75}, {0, 1.0, 0}, {0, 0, 0.8}, true));
    c.luminaires.push_back(testing::lamp({2.0, 1.5, 2.3}, 3000));
    mesh::SceneMesh m = mesh::build_scene_mesh(c, testing::settings(0.2, 1.0));
    const solver::ExchangeTable table(m);
    ASSERT_GT(table.culled_pairs(), table.regions()) << "more than the (region, itself) pairs";
    const solver::EffectPlan plan = solver::plan_effects(c, m);
    solver::SolveOptions so;
    so.converge = 1e-2;
    so.max_shots = 200;  // any prefix of the shooting sequence must agree: 200 shots suffice
    so.refine.enabled = false;
    std::vector<double> H[2];
    long long shots[2] = {0, 0};
    for (int on = 0; on < 2; ++on) {
        auto b = backend();
        so.backend.pair_culling = on == 1;
        const solver::Solution s = solver::solve(c, m, {}, plan, *b, so);
        H[on] = s.texel_H;
        shots[on] = s.shots;
    }
    EXPECT_EQ(shots[0], shots[1]);
    const double top = *std::max_element(H[0].begin(), H[0].end());
    double worst = 0.0;
    for (std::size_t t = 0; t < H[0].size(); ++t)
        worst = std::max(worst, std::abs(H[1][t] - H[0][t]));
    // cpu: the skipped form factors are exactly 0, so the sums are the same sums. gl: the
    // same, in float, up to the order the reductions pick shooters in.
    EXPECT_LE(worst, (GetParam() == "cpu" ? 1e-12 : 1e-5) * top);
    std::printf(
        "pair culling on %s: %zu of %zu region pairs culled, worst texel change %.2e of max\n",
        GetParam().c_str(), table.culled_pairs(), table.regions() * table.regions(), worst / top);
}

INSTANTIATE_TEST_SUITE_P(Backends, PairCulling, ::testing::ValuesIn(testing::backend_names()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace exitance
