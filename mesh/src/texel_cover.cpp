/// The texel cover: each face's chart sized in texel cells, the cells clipped exactly to the
/// face's triangles (Sutherland and Hodgman, "Reentrant polygon clipping", 1974), and each
/// texel owned by the patch triangle that covers most of it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unistd.h>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "scene_mesh_steps.h"

namespace exitance::mesh {
namespace {

using glm::dvec2;

/// Sutherland-Hodgman: keeps the part of `poly` with coord[axis] * sign >= bound * sign.
void clip(std::vector<dvec2>& poly, int axis, double bound, double sign,
          std::vector<dvec2>& scratch) {
    scratch.clear();
    const std::size_t n = poly.size();
    for (std::size_t k = 0; k < n; ++k) {
        const dvec2& a = poly[k];
        const dvec2& b = poly[(k + 1) % n];
        const double da = (a[axis] - bound) * sign, db = (b[axis] - bound) * sign;
        if (da >= 0) scratch.push_back(a);
        if ((da >= 0) != (db >= 0)) {
            const double t = da / (da - db);
            dvec2 p = a + (b - a) * t;
            p[axis] = bound;  // exact on the cell edge, so neighbouring cells tile exactly
            scratch.push_back(p);
        }
    }
    poly.swap(scratch);
}

std::int64_t default_texel_limit() {
    // Each texel costs about 200 bytes across mesh and solver arrays; allow half of RAM.
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 8e9;
    return static_cast<std::int64_t>(0.5 * bytes / 200.0);
}

/// Area (and first moment) of triangle `tri` inside chart cell (i, j) of face f.
double cell_overlap(const Face& f, const std::array<dvec2, 3>& tri, int i, int j, dvec2& moment,
                    std::vector<dvec2>& poly, std::vector<dvec2>& scratch) {
    poly.assign(tri.begin(), tri.end());
    const double x0 = f.lo.x + i * f.cell.x, y0 = f.lo.y + j * f.cell.y;
    clip(poly, 0, x0, 1.0, scratch);
    if (poly.size() >= 3) clip(poly, 0, x0 + f.cell.x, -1.0, scratch);
    if (poly.size() >= 3) clip(poly, 1, y0, 1.0, scratch);
    if (poly.size() >= 3) clip(poly, 1, y0 + f.cell.y, -1.0, scratch);
    if (poly.size() < 3) return 0.0;
    double a;
    polygon_moments(poly, a, moment);
    return a;
}

/// Gives each triangle that owns no texel the texel it covers most, taken from a triangle
/// that owns others, so that every triangle is a patch and the patches tile the face (small
/// triangles along a finely split boundary can lose every cell to larger neighbours).
void steal_texels(const Face& f, std::vector<std::vector<const TexelRecord*>>& owned) {
    std::vector<int> owner_of;  // per cell: the triangle owning its texel (-1: none)
    std::vector<dvec2> poly, scratch;
    for (std::size_t t = 0; t < f.triangles.size(); ++t) {
        if (!owned[t].empty()) continue;
        if (owner_of.empty()) {
            owner_of.assign(std::size_t(f.nu) * std::size_t(f.nv), -1);
            for (std::size_t o = 0; o < owned.size(); ++o) {
                for (const TexelRecord* r : owned[o]) owner_of[std::size_t(r->cell)] = int(o);
            }
        }
        const auto& tri = f.triangles[t];
        const dvec2 lo = glm::min(tri[0], glm::min(tri[1], tri[2])) - f.lo;
        const dvec2 hi = glm::max(tri[0], glm::max(tri[1], tri[2])) - f.lo;
        double best = 0.0;
        int cell = -1;
        for (int j = std::max(0, int(lo.y / f.cell.y));
             j <= std::min(f.nv - 1, int(hi.y / f.cell.y)); ++j) {
            for (int i = std::max(0, int(lo.x / f.cell.x));
                 i <= std::min(f.nu - 1, int(hi.x / f.cell.x)); ++i) {
                const int id = j * f.nu + i;
                const int o = owner_of[std::size_t(id)];
                if (o < 0 || owned[std::size_t(o)].size() < 2) continue;
                dvec2 mom;
                const double a = cell_overlap(f, tri, i, j, mom, poly, scratch);
                if (a > best) {
                    best = a;
                    cell = id;
                }
            }
        }
        if (cell < 0) continue;
        auto& from = owned[std::size_t(owner_of[std::size_t(cell)])];
        const auto it = std::find_if(from.begin(), from.end(),
                                     [&](const TexelRecord* r) { return r->cell == cell; });
        owned[t].push_back(*it);
        from.erase(it);
        owner_of[std::size_t(cell)] = static_cast<int>(t);
    }
}

}  // namespace

void polygon_moments(const std::vector<dvec2>& poly, double& area, dvec2& moment) {
    area = 0.0;
    moment = dvec2(0.0);
    for (std::size_t k = 0; k < poly.size(); ++k) {
        const dvec2& a = poly[k];
        const dvec2& b = poly[(k + 1) % poly.size()];
        const double w = a.x * b.y - b.x * a.y;
        area += w;
        moment += (a + b) * w;
    }
    area *= 0.5;
    moment /= 6.0;  // = centroid * area
}

void clip_half_plane(std::vector<dvec2>& poly, const dvec2& a, const dvec2& b,
                     std::vector<dvec2>& scratch) {
    scratch.clear();
    const dvec2 d = b - a;
    const auto side = [&](const dvec2& p) { return d.x * (p.y - a.y) - d.y * (p.x - a.x); };
    const std::size_t n = poly.size();
    for (std::size_t k = 0; k < n; ++k) {
        const dvec2& p = poly[k];
        const dvec2& q = poly[(k + 1) % n];
        const double sp = side(p), sq = side(q);
        if (sp >= 0) scratch.push_back(p);
        if ((sp >= 0) != (sq >= 0)) scratch.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    poly.swap(scratch);
}

void size_charts(const scene::Case& c, const MeshSettings& settings, std::vector<Face>& faces) {
    double cells = 0.0;
    for (Face& face : faces) {
        dvec2 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
        for (const auto& [a2, b2] : face.boundary) {
            lo = glm::min(lo, glm::min(a2, b2));
            hi = glm::max(hi, glm::max(a2, b2));
        }
        const dvec2 ext = hi - lo;
        const double h = settings.texel_size_m;
        // Counted in double: a texel size 1e-300 of the scene must be refused, not wrap an int.
        const double nu = std::max(1.0, std::ceil(ext.x / h - 1e-9));
        const double nv = std::max(1.0, std::ceil(ext.y / h - 1e-9));
        cells += nu * nv * (face.two_sided ? 2.0 : 1.0);
        if (!(cells <= double(std::numeric_limits<int>::max()))) continue;  // refused below
        face.nu = static_cast<int>(nu);
        face.nv = static_cast<int>(nv);
        face.lo = lo;
        face.cell = {ext.x / face.nu, ext.y / face.nv};
    }
    const std::int64_t limit =
        settings.max_texels > 0 ? settings.max_texels : default_texel_limit();
    if (!(cells <= double(limit))) {
        throw scene::InputError(
            c.solver.loc,
            fmt::format("texel_size_m = {} needs {} texels, more than the {} this machine's "
                        "memory allows; raise texel_size_m",
                        settings.texel_size_m,
                        cells < 1e18           ? fmt::format("up to {:.0f}", cells)
                        : std::isfinite(cells) ? fmt::format("up to {:.3g}", cells)
                                               : std::string("more than 1e308"),
                        limit));
    }
}

Cover cover_cells(const Face& f) {
    const std::size_t ncell = std::size_t(f.nu) * std::size_t(f.nv);
    Cover c{std::vector<double>(ncell, 0.0), std::vector<dvec2>(ncell, dvec2(0.0)),
            std::vector<int>(ncell, -1)};
    std::vector<double> best(ncell, 0.0);
    std::vector<dvec2> poly, scratch;
    for (std::size_t t = 0; t < f.triangles.size(); ++t) {
        const auto& tri = f.triangles[t];
        const dvec2 tlo = glm::min(tri[0], glm::min(tri[1], tri[2])) - f.lo;
        const dvec2 thi = glm::max(tri[0], glm::max(tri[1], tri[2])) - f.lo;
        const int i0 = std::clamp(int(std::floor(tlo.x / f.cell.x)), 0, f.nu - 1);
        const int i1 = std::clamp(int(std::floor(thi.x / f.cell.x)), 0, f.nu - 1);
        const int j0 = std::clamp(int(std::floor(tlo.y / f.cell.y)), 0, f.nv - 1);
        const int j1 = std::clamp(int(std::floor(thi.y / f.cell.y)), 0, f.nv - 1);
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                dvec2 mom;
                const double a = cell_overlap(f, tri, i, j, mom, poly, scratch);
                if (a <= 0.0) continue;
                const std::size_t id = std::size_t(j) * std::size_t(f.nu) + std::size_t(i);
                c.area[id] += a;
                c.moment[id] += mom;
                if (a > best[id]) {
                    best[id] = a;
                    c.owner[id] = static_cast<int>(t);
                }
            }
        }
    }
    return c;
}

std::vector<TexelRecord> texel_records(const Face& f, const Cover& cover, double& area_m2) {
    const double cell_area = f.cell.x * f.cell.y;
    std::vector<TexelRecord> records;
    area_m2 = 0.0;
    for (std::size_t id = 0; id < cover.area.size(); ++id) {
        area_m2 += cover.area[id];
        if (cover.area[id] <= 0.0) continue;
        records.push_back({static_cast<int>(id), cover.area[id],
                           std::min(1.0, cover.area[id] / cell_area),
                           f.to3(cover.moment[id] / cover.area[id]), -1});
    }
    return records;
}

std::vector<std::vector<const TexelRecord*>> own_texels(const Face& f, const Cover& cover,
                                                        const std::vector<TexelRecord>& records) {
    std::vector<std::vector<const TexelRecord*>> owned(f.triangles.size());
    for (const TexelRecord& rec : records) {
        int t = cover.owner[static_cast<std::size_t>(rec.cell)];
        if (t < 0) {  // numerically uncovered: the triangle with the nearest centroid
            const dvec2 q = f.to2(rec.position);
            double best = std::numeric_limits<double>::max();
            for (std::size_t n = 0; n < f.triangles.size(); ++n) {
                const auto& tri = f.triangles[n];
                const dvec2 c = (tri[0] + tri[1] + tri[2]) / 3.0;
                if (glm::dot(c - q, c - q) < best) {
                    best = glm::dot(c - q, c - q);
                    t = static_cast<int>(n);
                }
            }
        }
        owned[static_cast<std::size_t>(t)].push_back(&rec);
    }
    steal_texels(f, owned);
    return owned;
}

}  // namespace exitance::mesh
