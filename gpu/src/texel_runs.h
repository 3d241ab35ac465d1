#pragma once
/// Runs of consecutive texels a patch shot dispatches (gl_backend.cpp, receive.comp): private
/// to gpu/, free of GL so tests/gpu can check it.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace exitance::gpu {

/// Texels [first, end), one dispatch. `front`: every texel in it that can receive the shot lies
/// in a region with the whole shooter in front of its plane, so the run may use the kernel
/// without clipping. `clipped_gap_before`: the texels between the previous run and this one
/// hold some that the shot could reach only through clipping (their region's plane cuts the
/// shooter or has it behind), so a run closing that gap must clip.
struct TexelRun {
    std::size_t first = 0, end = 0;
    bool front = false;
    bool clipped_gap_before = false;
    friend bool operator==(const TexelRun&, const TexelRun&) = default;
};

/// Joins `runs` (increasing, disjoint) into at most `max_runs` (>= 1) by closing the
/// narrowest gaps between neighbours: the max_runs - 1 widest gaps stay (of equal ones, the
/// earlier), the texels of closed gaps join the runs around them. A joined run is front
/// only where both runs were and the gap held nothing that needs clipping.
inline void close_narrowest_gaps(std::vector<TexelRun>& runs, std::size_t max_runs) {
    if (runs.size() <= max_runs) return;
    std::vector<std::size_t> gaps(runs.size() - 1);  // gap k lies before run k + 1
    for (std::size_t k = 0; k < gaps.size(); ++k) gaps[k] = k;
    const auto wider = [&](std::size_t a, std::size_t b) {
        const std::size_t ga = runs[a + 1].first - runs[a].end,
                          gb = runs[b + 1].first - runs[b].end;
        return ga != gb ? ga > gb : a < b;
    };
    const auto keep = static_cast<std::ptrdiff_t>(max_runs - 1);
    std::nth_element(gaps.begin(), gaps.begin() + keep, gaps.end(), wider);
    std::vector<char> kept(gaps.size(), 0);
    for (std::ptrdiff_t k = 0; k < keep; ++k) kept[gaps[static_cast<std::size_t>(k)]] = 1;
    std::size_t out = 0;
    for (std::size_t k = 1; k < runs.size(); ++k) {
        if (kept[k - 1]) {
            runs[++out] = runs[k];
        } else {
            runs[out].end = runs[k].end;
            runs[out].front = runs[out].front && runs[k].front && !runs[k].clipped_gap_before;
        }
    }
    runs.resize(out + 1);
}

}  // namespace exitance::gpu
