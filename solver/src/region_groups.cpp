/// Groups of small curved regions (two_level.h, curved_groups): found by a union of regions
/// that share a vertex and a key (surface, side, cube, normal sector).

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

#include <glm/geometric.hpp>

#include "exitance/solver/two_level.h"

namespace exitance::solver {
namespace {

using glm::dvec3;

/// One of 24 sectors of direction: the dominant axis and its sign, then the signs of the two
/// other components. Two unit vectors of one sector are at most 60 degrees apart (the sector
/// of +z, +x, +y has corners (0, 0, 1), (1, 0, 1) / sqrt 2, (0, 1, 1) / sqrt 2 and
/// (1, 1, 1) / sqrt 3; the middle two are 60 degrees apart).
int normal_sector(const dvec3& n) {
    const dvec3 a = glm::abs(n);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
    const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
    return 8 * axis + (n[axis] < 0.0 ? 4 : 0) + (n[o1] < 0.0 ? 2 : 0) + (n[o2] < 0.0 ? 1 : 0);
}

int find_root(std::vector<int>& parent, int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
        parent[static_cast<std::size_t>(x)] =
            parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        x = parent[static_cast<std::size_t>(x)];
    }
    return x;
}

}  // namespace

RegionGroups curved_groups(const mesh::SceneMesh& m, double size_m) {
    RegionGroups g;
    const std::size_t nr = m.regions.size();
    g.of_region.assign(nr, -1);
    if (!(size_m > 0.0)) return g;
    const double small = 0.25 * size_m * size_m;
    // Vertices are matched after rounding to a micrometre-scale grid tied to the scene.
    const double extent = glm::length(m.bounds_max - m.bounds_min);
    const double quantum = std::max(1e-9, 1e-9 * extent);
    using Key = std::tuple<int, bool, long long, long long, long long, int>;
    std::vector<Key> key(nr);
    std::vector<std::uint8_t> candidate(nr, 0);
    for (std::size_t r = 0; r < nr; ++r) {
        const mesh::Region& reg = m.regions[r];
        if (reg.box_face >= 0 || reg.area_m2 > small || reg.patch_count == 0 ||
            reg.bc.temperature_K || reg.bc.heat_flux_W_m2 || reg.bc.exitance_lm_m2 != 0.0) {
            continue;
        }
        dvec3 c(0.0);
        double a = 0.0;
        for (int k = 0; k < reg.patch_count; ++k) {
            const mesh::Patch& p = m.patches[static_cast<std::size_t>(reg.first_patch + k)];
            c += p.shape_area_m2 * p.centroid;
            a += p.shape_area_m2;
        }
        if (!(a > 0.0)) continue;
        c /= a;
        candidate[r] = 1;
        key[r] = {reg.surface,
                  reg.back,
                  static_cast<long long>(std::floor(c.x / size_m)),
                  static_cast<long long>(std::floor(c.y / size_m)),
                  static_cast<long long>(std::floor(c.z / size_m)),
                  normal_sector(reg.normal)};
    }
    // Union of candidates that share a rounded vertex and a key: per vertex and key, the first
    // region there is the one the later ones join.
    std::vector<int> parent(nr);
    std::iota(parent.begin(), parent.end(), 0);
    std::map<std::pair<std::array<long long, 3>, Key>, int> first_at;
    for (std::size_t r = 0; r < nr; ++r) {
        if (!candidate[r]) continue;
        const mesh::Region& reg = m.regions[r];
        for (int k = 0; k < reg.patch_count; ++k) {
            for (const dvec3& v : m.patches[static_cast<std::size_t>(reg.first_patch + k)].p) {
                const std::array<long long, 3> q = {std::llround(v.x / quantum),
                                                    std::llround(v.y / quantum),
                                                    std::llround(v.z / quantum)};
                const auto [it, fresh] = first_at.try_emplace({q, key[r]}, static_cast<int>(r));
                if (!fresh) {
                    parent[static_cast<std::size_t>(find_root(parent, static_cast<int>(r)))] =
                        find_root(parent, it->second);
                }
            }
        }
    }
    std::vector<int> members(nr, 0);
    for (std::size_t r = 0; r < nr; ++r) {
        if (candidate[r])
            ++members[static_cast<std::size_t>(find_root(parent, static_cast<int>(r)))];
    }
    std::vector<int> group_of_root(nr, -1);
    std::vector<dvec3> sum, centre;
    std::vector<double> area;
    for (std::size_t r = 0; r < nr; ++r) {
        if (!candidate[r]) continue;
        const auto root = static_cast<std::size_t>(find_root(parent, static_cast<int>(r)));
        if (members[root] < 2) continue;
        if (group_of_root[root] < 0) {
            group_of_root[root] = static_cast<int>(sum.size());
            sum.emplace_back(0.0);
            centre.emplace_back(0.0);
            area.push_back(0.0);
        }
        const int id = group_of_root[root];
        g.of_region[r] = id;
        const auto gi = static_cast<std::size_t>(id);
        sum[gi] += m.regions[r].area_m2 * m.regions[r].normal;
        for (int k = 0; k < m.regions[r].patch_count; ++k) {
            const mesh::Patch& p =
                m.patches[static_cast<std::size_t>(m.regions[r].first_patch + k)];
            centre[gi] += p.shape_area_m2 * p.centroid;
            area[gi] += p.shape_area_m2;
        }
    }
    g.normal.reserve(sum.size());
    for (const dvec3& s : sum) {
        const double len = glm::length(s);
        g.normal.push_back(len > 0.0 ? s / len : dvec3(0.0, 0.0, 1.0));
    }
    for (std::size_t k = 0; k < centre.size(); ++k) g.centroid.push_back(centre[k] / area[k]);
    return g;
}

}  // namespace exitance::solver
