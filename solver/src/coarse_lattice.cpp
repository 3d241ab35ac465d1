/// The coarse lattice of the two-level transport (two_level.h): blind texels, the nodes and
/// their bilinear hats per region chart, and the interpolation back to the texels.

#include "exitance/solver/two_level.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "exitance/solver/form_factor.h"
#include "exitance/solver/solve.h"
#include "occluder_scene.h"
#include "exitance/base/check.h"

namespace exitance::solver {
namespace {

using glm::dvec3;

/// The 2 x 2 rule of a whole hat: per axis the weights 1 - |i| / k over i in (-k, k) have
/// mean 0 and second moment M2 / M0; two points at +-sqrt(M2 / M0) (in texels) match both and
/// the odd moments, so the rule is exact for cubics on each axis.
double hat_moment_offset(int k) {
    double m0 = 0.0, m2 = 0.0;
    for (int i = -(k - 1); i <= k - 1; ++i) {
        const double w = 1.0 - std::abs(i) / double(k);
        m0 += w;
        m2 += w * i * i;
    }
    return std::sqrt(m2 / m0);
}

}  // namespace

std::vector<std::uint8_t> blind_texels(const mesh::SceneMesh& m) {
    std::vector<std::uint8_t> blind(m.texels.size(), 0);
    if (m.occluders.region.empty()) return blind;
    const EmbreeScene scene(m.occluders);
    const double offset = ray_offset(m);
    // Sixteen directions over the hemisphere: four at 30 degrees from the normal, four at 60
    // and eight at 80 (a ceiling just above a one-sided panel sees the room only grazing).
    constexpr int kRays = 16;
    double dirs[kRays][3];
    for (int k = 0; k < kRays; ++k) {
        const double polar = (k < 4 ? 30.0 : k < 8 ? 60.0 : 80.0) * kPi / 180.0;
        const double azimuth = k < 8 ? (90.0 * (k % 4) + (k < 4 ? 0.0 : 45.0)) * kPi / 180.0
                                     : (45.0 * (k - 8) + 22.5) * kPi / 180.0;
        dirs[k][0] = std::sin(polar) * std::cos(azimuth);
        dirs[k][1] = std::sin(polar) * std::sin(azimuth);
        dirs[k][2] = std::cos(polar);
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, m.texels.size(), 256),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t t = range.begin(); t != range.end(); ++t) {
                const mesh::Region& reg = m.regions[static_cast<std::size_t>(m.texels.region[t])];
                const dvec3 u = glm::normalize(reg.u), v = glm::cross(reg.normal, u);
                const dvec3 o = m.texels.position[t] + offset * reg.normal;
                bool sees = false;
                for (int k = 0; k < kRays && !sees; ++k) {
                    const dvec3 d = dirs[k][0] * u + dirs[k][1] * v + dirs[k][2] * reg.normal;
                    const long hit_triangle = scene.hit(o, d);
                    if (hit_triangle < 0) {
                        sees = true;  // out of the scene
                        break;
                    }
                    const auto r = static_cast<std::size_t>(
                        m.occluders.region[static_cast<std::size_t>(hit_triangle)]);
                    const mesh::Region& hit = m.regions[r];
                    // Its front, or the back of a two-sided surface (the region after it).
                    sees = glm::dot(d, hit.normal) < 0.0 ||
                           (r + 1 < m.regions.size() && m.regions[r + 1].back);
                }
                blind[t] = sees ? 0 : 1;
            }
        });
    return blind;
}

CoarseLattice build_coarse_lattice(const mesh::SceneMesh& m, int stride) {
    const std::vector<std::uint8_t> blind = blind_texels(m);
    CoarseLattice L;
    L.stride = std::max(1, stride);
    const int k = L.stride;
    // Node (a, b) sits on texel (a k, b k) of the chart, and texel (i, j) lies between nodes
    // floor(i / k) and floor(i / k) + 1 on each axis.
    const std::size_t nr = m.regions.size();
    L.columns.assign(nr, 0);
    L.rows.assign(nr, 0);
    L.slot_base.assign(nr + 1, 0);
    for (std::size_t r = 0; r < nr; ++r) {
        const int c = m.regions[r].chart;
        if (c >= 0) {
            const mesh::Chart& ch = m.charts[static_cast<std::size_t>(c)];
            L.columns[r] = (ch.nu - 1 + k - 1) / k + 1;
            L.rows[r] = (ch.nv - 1 + k - 1) / k + 1;
        }
        L.slot_base[r + 1] = L.slot_base[r] + std::int64_t(L.columns[r]) * L.rows[r];
    }
    struct Entry {
        std::int64_t slot;
        std::int32_t texel;
        float phi;
    };
    std::vector<Entry> entries;
    entries.reserve(4 * m.texels.size());
    for (std::size_t t = 0; t < m.texels.size(); ++t) {
        if (blind[t]) continue;
        const auto r = static_cast<std::size_t>(m.texels.region[t]);
        const int i = m.texels.i[t], j = m.texels.j[t];
        const int a = i / k, b = j / k;
        const double fx = double(i - a * k) / k, fy = double(j - b * k) / k;
        const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
        for (int q = 0; q < 4; ++q) {
            if (w[q] <= 0.0) continue;
            const std::int64_t slot =
                L.slot_base[r] + std::int64_t(b + q / 2) * L.columns[r] + (a + q % 2);
            entries.push_back({slot, static_cast<std::int32_t>(t), float(w[q])});
        }
    }
    // Nodes in slot order (region, then row, then column), each node's texels in texel order.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const Entry& x, const Entry& y) { return x.slot < y.slot; });
    L.slot_node.assign(static_cast<std::size_t>(L.slot_base[nr]), -1);
    std::vector<std::int64_t> slot_of;
    for (std::size_t e = 0; e < entries.size(); ++e) {
        if (e == 0 || entries[e].slot != entries[e - 1].slot) {
            L.support_first.push_back(static_cast<std::int32_t>(e));
            L.slot_node[static_cast<std::size_t>(entries[e].slot)] =
                static_cast<std::int32_t>(slot_of.size());
            slot_of.push_back(entries[e].slot);
        }
        L.support_texel.push_back(entries[e].texel);
        L.support_phi.push_back(entries[e].phi);
    }
    L.support_first.push_back(static_cast<std::int32_t>(entries.size()));
    const std::size_t nodes = slot_of.size();
    L.position.resize(nodes);
    L.region.resize(nodes);
    L.a.resize(nodes);
    L.b.resize(nodes);
    L.weight.resize(nodes);
    L.radius.resize(nodes);
    L.whole.resize(nodes);
    L.quad_point.resize(4 * nodes);
    L.quad_weight.resize(4 * nodes);
    const double x = hat_moment_offset(k);
    const std::size_t whole_count = std::size_t(2 * k - 1) * std::size_t(2 * k - 1);
    for (std::size_t n = 0; n < nodes; ++n) {
        const auto first = static_cast<std::size_t>(L.support_first[n]);
        const auto last = static_cast<std::size_t>(L.support_first[n + 1]);
        const int region = m.texels.region[static_cast<std::size_t>(L.support_texel[first])];
        const auto rr = static_cast<std::size_t>(region);
        const std::int64_t slot = slot_of[n] - L.slot_base[rr];
        L.region[n] = region;
        L.a[n] = static_cast<std::int32_t>(slot % L.columns[rr]);
        L.b[n] = static_cast<std::int32_t>(slot / L.columns[rr]);
        const mesh::Chart& ch = m.charts[static_cast<std::size_t>(m.regions[rr].chart)];
        CompensatedSum w;
        CompensatedSum qw[4];
        dvec3 c(0.0), qc[4] = {dvec3(0.0), dvec3(0.0), dvec3(0.0), dvec3(0.0)};
        bool whole = last - first == whole_count;
        for (std::size_t e = first; e < last; ++e) {
            const auto t = static_cast<std::size_t>(L.support_texel[e]);
            const double aw = m.texels.area_m2[t] * double(L.support_phi[e]);
            w.add(aw);
            c += aw * m.texels.position[t];
            whole = whole && mesh::whole_cell(m, t);
            // The quadrant of the hat it lies in (texels on the node's row or column count
            // on its low side).
            const int q =
                (m.texels.i[t] > L.a[n] * k ? 1 : 0) + (m.texels.j[t] > L.b[n] * k ? 2 : 0);
            qw[q].add(aw);
            qc[q] += aw * m.texels.position[t];
        }
        L.weight[n] = w.value();
        c /= w.value();
        if (whole) {
            // A whole hat is symmetric: its centroid is the lattice point itself.
            c = ch.origin + (L.a[n] * k + 0.5) * ch.du + (L.b[n] * k + 0.5) * ch.dv;
            int q = 0;
            for (int sb = -1; sb <= 1; sb += 2) {
                for (int sa = -1; sa <= 1; sa += 2, ++q) {
                    L.quad_point[4 * n + std::size_t(q)] = c + (sa * x) * ch.du + (sb * x) * ch.dv;
                    L.quad_weight[4 * n + std::size_t(q)] = 0.25;
                }
            }
        } else {
            for (std::size_t q = 0; q < 4; ++q) {
                const double wq = qw[q].value();
                L.quad_point[4 * n + q] = wq > 0.0 ? qc[q] / wq : c;
                L.quad_weight[4 * n + q] = wq / w.value();
            }
        }
        L.whole[n] = whole ? 1 : 0;
        L.position[n] = c;
        double radius = 0.0;
        for (std::size_t e = first; e < last; ++e) {
            const auto t = static_cast<std::size_t>(L.support_texel[e]);
            radius = std::max(radius, glm::length(m.texels.position[t] - c));
        }
        L.radius[n] = radius + 0.5 * glm::length(ch.du + ch.dv);
    }
    return L;
}

void add_interpolated(const CoarseLattice& L, const std::vector<double>& node_H,
                      std::vector<double>& texel_H) {
    EXITANCE_CHECK(node_H.size() == L.size(), "coarse irradiance for another lattice");
    for (std::size_t n = 0; n < L.size(); ++n) {
        for (auto e = L.support_first[n]; e < L.support_first[n + 1]; ++e) {
            const auto k = static_cast<std::size_t>(e);
            texel_H[static_cast<std::size_t>(L.support_texel[k])] +=
                double(L.support_phi[k]) * node_H[n];
        }
    }
}

}  // namespace exitance::solver
