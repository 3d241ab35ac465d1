// The runs of texels a patch shot dispatches (gpu/src/texel_runs.h): every texel of the
// reached runs stays covered, and the gaps left open are the widest.

#include <algorithm>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../../gpu/src/texel_runs.h"

namespace {

using exitance::gpu::close_narrowest_gaps;
using exitance::gpu::TexelRun;

std::vector<TexelRun> random_runs(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> length(1, 500), gap(1, 60);
    std::vector<TexelRun> runs;
    std::size_t at = gap(rng);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t end = at + length(rng);
        runs.push_back({at, end});
        at = end + gap(rng);
    }
    return runs;
}

TEST(TexelRuns, FewRunsAreLeftAlone) {
    const std::vector<TexelRun> runs = random_runs(16, 1);
    std::vector<TexelRun> merged = runs;
    close_narrowest_gaps(merged, 16);
    EXPECT_EQ(merged, runs);
}

TEST(TexelRuns, ManyRunsKeepTheWidestGapsAndCoverEveryReachedTexel) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        const std::vector<TexelRun> runs = random_runs(200, seed);
        std::vector<TexelRun> merged = runs;
        close_narrowest_gaps(merged, 16);
        ASSERT_EQ(merged.size(), 16u);
        EXPECT_EQ(merged.front().first, runs.front().first);
        EXPECT_EQ(merged.back().end, runs.back().end);
        // Every original run lies inside one merged run.
        for (const TexelRun& r : runs) {
            const bool inside = std::any_of(merged.begin(), merged.end(), [&](const TexelRun& m) {
                return m.first <= r.first && r.end <= m.end;
            });
            EXPECT_TRUE(inside) << "seed " << seed << ": [" << r.first << ", " << r.end << ")";
        }
        // The 15 gaps left open are 15 of the widest: none closed is wider than one kept.
        std::vector<std::size_t> all, open;
        for (std::size_t k = 1; k < runs.size(); ++k)
            all.push_back(runs[k].first - runs[k - 1].end);
        for (std::size_t k = 1; k < merged.size(); ++k)
            open.push_back(merged[k].first - merged[k - 1].end);
        std::sort(all.begin(), all.end(), std::greater<>());
        std::sort(open.begin(), open.end(), std::greater<>());
        EXPECT_EQ(open, std::vector<std::size_t>(all.begin(), all.begin() + 15)) << "seed " << seed;
    }
}

TEST(TexelRuns, AJoinedRunSkipsClippingOnlyWhereAllItHoldsMaySkipIt) {
    // Five runs, four gaps; keeping two runs closes the three narrowest gaps.
    std::vector<TexelRun> runs = {{0, 10, true, false},
                                  {12, 20, true, false},      // gap 2: nothing to clip in it
                                  {21, 30, true, true},       // gap 1: something to clip
                                  {100, 110, true, false},    // gap 70: kept
                                  {113, 120, false, false}};  // gap 3
    close_narrowest_gaps(runs, 2);
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0], (TexelRun{0, 30, false, false}));     // the clipped gap made it clip
    EXPECT_EQ(runs[1], (TexelRun{100, 120, false, false}));  // so did a clipping neighbour
    std::vector<TexelRun> clean = {{0, 10, true, false}, {12, 20, true, false}};
    close_narrowest_gaps(clean, 1);
    EXPECT_EQ(clean, (std::vector<TexelRun>{{0, 20, true, false}}));
}

}  // namespace
