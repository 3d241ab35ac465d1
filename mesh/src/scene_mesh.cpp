/// Surfaces -> planar regions -> CGAL patches -> texel charts (DESIGN.md §2).
/// Texels are chart cells clipped exactly to the region's triangulation, so texel areas sum to
/// the region's area; each texel is owned by the patch that covers most of it.

#include "exitance/mesh/scene_mesh.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <unistd.h>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "mesh_io.h"
#include "triangulate.h"

namespace exitance::mesh {
namespace {

using glm::dvec2;
using glm::dvec3;

/// One planar face before triangulation: loops in world space, plus what it carries.
struct FaceInput {
    std::string name;
    int surface = -1;
    int box_face = -1;
    int material = -1;
    scene::BoundaryCondition bc;
    bool two_sided = false;
    std::vector<std::vector<dvec3>> loops;  ///< first: outer, counter-clockwise from the front
    /// Boundary segments in world space (mesh regions give segments, not ordered loops).
    std::vector<std::array<dvec3, 2>> segments;
    dvec3 normal{0.0};
    dvec3 u_hint{0.0};  ///< chart axis: the first edge of the outer boundary
};

dvec3 newell_normal(const std::vector<dvec3>& loop) {
    dvec3 n{0.0};
    for (std::size_t k = 0; k < loop.size(); ++k) {
        const dvec3& a = loop[k];
        const dvec3& b = loop[(k + 1) % loop.size()];
        n += glm::cross(a, b);
    }
    return n * 0.5;  // |n| is the loop's area
}

const scene::BoundaryCondition& face_bc(const scene::Surface& s, int face) {
    return s.face_bc[face] ? *s.face_bc[face] : s.bc;
}

void add_box_faces(const scene::Surface& s, int surface, std::vector<FaceInput>& out) {
    const dvec3 lo = s.box_min, hi = s.box_max;
    // Corners of each face, counter-clockwise seen from inside the box (the front).
    const std::array<std::array<dvec3, 4>, 6> quads = {{
        {{{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}}},  // floor
        {{{lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z}}},  // ceiling
        {{{lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {lo.x, lo.y, hi.z}}},  // x-
        {{{hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z}}},  // x+
        {{{lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, lo.y, lo.z}}},  // y-
        {{{lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}}},  // y+
    }};
    for (int f = 0; f < 6; ++f) {
        FaceInput in;
        in.name = s.name + "/" + scene::kBoxFaces[f];
        in.surface = surface;
        in.box_face = f;
        in.material = s.face_material[f] >= 0 ? s.face_material[f] : s.material;
        in.bc = face_bc(s, f);
        in.two_sided = s.two_sided;
        in.loops.push_back({quads[f].begin(), quads[f].end()});
        out.push_back(std::move(in));
    }
}

/// Groups mesh-file faces into planar regions: connected (shared edge) faces of one group and
/// material that lie in one plane. Each region's boundary is its edges used by one face only.
void add_mesh_faces(const scene::Case& c, const scene::Surface& s, int surface,
                    std::vector<FaceInput>& out, std::vector<std::string>& warnings) {
    FileMesh fm = load_mesh_file(s.mesh_path, s.shape_loc);
    for (auto& w : fm.warnings) warnings.push_back(std::move(w));
    const std::size_t n = fm.faces.size();
    std::vector<std::vector<dvec3>> pts(n);
    std::vector<dvec3> normal(n);
    dvec3 lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()};
    for (std::size_t f = 0; f < n; ++f) {
        for (const auto& p : fm.faces[f].vertices) {
            pts[f].push_back(s.transform.apply_point(p));
            lo = glm::min(lo, pts[f].back());
            hi = glm::max(hi, pts[f].back());
        }
        normal[f] = glm::normalize(newell_normal(pts[f]));
    }
    const double tol = 1e-9 * std::max(1.0, glm::length(hi - lo));
    auto key = [&](const dvec3& p) {
        return std::array<long long, 3>{std::llround(p.x / tol), std::llround(p.y / tol),
                                        std::llround(p.z / tol)};
    };
    using Key = std::array<long long, 3>;
    std::map<std::pair<Key, Key>, std::vector<std::size_t>> edge_faces;
    for (std::size_t f = 0; f < n; ++f) {
        for (std::size_t k = 0; k < pts[f].size(); ++k) {
            Key a = key(pts[f][k]), b = key(pts[f][(k + 1) % pts[f].size()]);
            edge_faces[std::minmax(a, b)].push_back(f);
        }
    }
    auto same_region = [&](std::size_t f, std::size_t g) {
        if (fm.faces[f].group != fm.faces[g].group) return false;
        if (fm.faces[f].material != fm.faces[g].material) return false;
        if (glm::dot(normal[f], normal[g]) < 1.0 - 1e-9) return false;
        return std::abs(glm::dot(normal[f], pts[g][0] - pts[f][0])) <= 1e3 * tol;
    };
    std::vector<int> comp(n, -1);
    int ncomp = 0;
    for (std::size_t f0 = 0; f0 < n; ++f0) {
        if (comp[f0] >= 0) continue;
        std::vector<std::size_t> stack{f0};
        comp[f0] = ncomp;
        while (!stack.empty()) {
            const std::size_t f = stack.back();
            stack.pop_back();
            for (std::size_t k = 0; k < pts[f].size(); ++k) {
                Key a = key(pts[f][k]), b = key(pts[f][(k + 1) % pts[f].size()]);
                for (std::size_t g : edge_faces[std::minmax(a, b)]) {
                    if (comp[g] < 0 && same_region(f0, g)) {
                        comp[g] = ncomp;
                        stack.push_back(g);
                    }
                }
            }
        }
        ++ncomp;
    }
    std::vector<FaceInput> regions(static_cast<std::size_t>(ncomp));
    for (std::size_t f = 0; f < n; ++f) {
        FaceInput& in = regions[static_cast<std::size_t>(comp[f])];
        if (in.surface < 0) {
            const FileFace& ff = fm.faces[f];
            in.name = ff.group.empty() ? s.name : s.name + "/" + ff.group;
            in.surface = surface;
            in.material = s.material;
            if (!ff.material.empty()) {
                const int m = c.find_material(ff.material);
                if (m >= 0) {
                    in.material = m;
                } else {
                    warnings.push_back(fmt::format(
                        "{}: usemtl '{}' names no [[material]]; surface '{}' uses '{}'",
                        s.mesh_path.string(), ff.material, s.name, c.materials[s.material].name));
                }
            }
            in.bc = s.bc;
            in.two_sided = s.two_sided;
            in.normal = normal[f];
            in.u_hint = pts[f][1] - pts[f][0];
        }
        // Boundary: edges no other face of the same region shares.
        for (std::size_t k = 0; k < pts[f].size(); ++k) {
            const dvec3& a = pts[f][k];
            const dvec3& b = pts[f][(k + 1) % pts[f].size()];
            int shared = 0;
            for (std::size_t g : edge_faces[std::minmax(key(a), key(b))]) {
                if (comp[g] == comp[f]) ++shared;
            }
            if (shared == 1) in.segments.push_back({a, b});
        }
    }
    for (auto& r : regions) {
        if (!r.segments.empty()) out.push_back(std::move(r));
    }
}

void collect_faces(const scene::Case& c, std::vector<FaceInput>& faces,
                   std::vector<std::string>& warnings) {
    for (std::size_t si = 0; si < c.surfaces.size(); ++si) {
        const scene::Surface& s = c.surfaces[si];
        const int surface = static_cast<int>(si);
        auto simple = [&](std::vector<std::vector<dvec3>> loops) {
            FaceInput in;
            in.name = s.name;
            in.surface = surface;
            in.material = s.material;
            in.bc = s.bc;
            in.two_sided = s.two_sided;
            for (auto& loop : loops) {
                for (auto& p : loop) p = s.transform.apply_point(p);
            }
            in.loops = std::move(loops);
            faces.push_back(std::move(in));
        };
        switch (s.kind) {
            case scene::ShapeKind::box: {
                std::size_t first = faces.size();
                add_box_faces(s, surface, faces);
                for (std::size_t k = first; k < faces.size(); ++k) {
                    for (auto& p : faces[k].loops[0]) p = s.transform.apply_point(p);
                }
                break;
            }
            case scene::ShapeKind::rectangle:
                simple({{s.origin, s.origin + s.u, s.origin + s.u + s.v, s.origin + s.v}});
                break;
            case scene::ShapeKind::polygon: {
                std::vector<std::vector<dvec3>> loops{s.polygon};
                for (const auto& h : s.holes) loops.push_back(h);
                simple(std::move(loops));
                break;
            }
            case scene::ShapeKind::mesh:
                add_mesh_faces(c, s, surface, faces, warnings);
                break;
        }
    }
}

/// Area and centroid of a convex polygon (counter-clockwise).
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

struct PlaneFrame {
    dvec3 origin, u, v, normal;
    [[nodiscard]] dvec2 to2(const dvec3& p) const {
        return {glm::dot(p - origin, u), glm::dot(p - origin, v)};
    }
    [[nodiscard]] dvec3 to3(const dvec2& q) const { return origin + q.x * u + q.y * v; }
};

}  // namespace

SceneMesh build_scene_mesh(const scene::Case& c, const MeshSettings& settings) {
    SceneMesh m;
    std::vector<FaceInput> faces;
    collect_faces(c, faces, m.warnings);

    // Plane frames and 2-D boundaries; validate geometry before anything large is allocated.
    struct Prepared {
        PlaneFrame frame;
        std::vector<Segment2> boundary;
        dvec2 lo, hi;
        int nu = 0, nv = 0;
    };
    std::vector<Prepared> prep(faces.size());
    std::int64_t cells = 0;
    for (std::size_t k = 0; k < faces.size(); ++k) {
        FaceInput& in = faces[k];
        const scene::Surface& s = c.surfaces[static_cast<std::size_t>(in.surface)];
        if (!in.loops.empty()) {
            const dvec3 n = newell_normal(in.loops[0]);
            if (glm::length(n) <= 0.0) {
                throw scene::InputError(s.loc, fmt::format("surface '{}' has zero area", s.name));
            }
            in.normal = glm::normalize(n);
            in.u_hint = in.loops[0][1] - in.loops[0][0];
            for (const auto& loop : in.loops) {
                for (std::size_t i = 0; i < loop.size(); ++i) {
                    in.segments.push_back({loop[i], loop[(i + 1) % loop.size()]});
                }
            }
        }
        PlaneFrame& f = prep[k].frame;
        f.normal = in.normal;
        f.origin = in.segments[0][0];
        dvec3 u = in.u_hint - glm::dot(in.u_hint, f.normal) * f.normal;
        if (glm::length(u) < 1e-12) u = glm::cross(f.normal, dvec3(1, 0, 0));
        if (glm::length(u) < 1e-12) u = glm::cross(f.normal, dvec3(0, 1, 0));
        f.u = glm::normalize(u);
        f.v = glm::cross(f.normal, f.u);
        prep[k].lo = dvec2(std::numeric_limits<double>::max());
        prep[k].hi = dvec2(-std::numeric_limits<double>::max());
        for (const auto& [a, b] : in.segments) {
            const dvec2 a2 = f.to2(a), b2 = f.to2(b);
            prep[k].boundary.push_back({a2, b2});
            prep[k].lo = glm::min(prep[k].lo, glm::min(a2, b2));
            prep[k].hi = glm::max(prep[k].hi, glm::max(a2, b2));
        }
        const dvec2 ext = prep[k].hi - prep[k].lo;
        const double h = settings.texel_size_m;
        prep[k].nu = std::max(1, static_cast<int>(std::ceil(ext.x / h - 1e-9)));
        prep[k].nv = std::max(1, static_cast<int>(std::ceil(ext.y / h - 1e-9)));
        cells += std::int64_t(prep[k].nu) * prep[k].nv * (in.two_sided ? 2 : 1);
    }
    const std::int64_t limit = settings.max_texels > 0 ? settings.max_texels : default_texel_limit();
    if (cells > limit) {
        throw scene::InputError(
            c.solver.loc,
            fmt::format("texel_size_m = {} needs up to {} texels, more than the {} this machine's "
                        "memory allows; raise texel_size_m",
                        settings.texel_size_m, cells, limit));
    }

    std::vector<dvec2> poly, scratch;
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const FaceInput& in = faces[k];
        const Prepared& pr = prep[k];
        const scene::Surface& s = c.surfaces[static_cast<std::size_t>(in.surface)];
        const std::vector<Triangle2> tris = triangulate_region(pr.boundary, settings.patch_size_m);
        if (tris.empty()) {
            throw scene::InputError(s.loc,
                                    fmt::format("surface '{}' encloses no area", in.name));
        }
        const dvec2 cell{(pr.hi.x - pr.lo.x) / pr.nu, (pr.hi.y - pr.lo.y) / pr.nv};
        const double cell_area = cell.x * cell.y;
        const std::size_t ncell = std::size_t(pr.nu) * std::size_t(pr.nv);

        // Clip every triangle against the cells its bounding box covers.
        std::vector<double> area(ncell, 0.0), best(ncell, 0.0);
        std::vector<dvec2> moment(ncell, dvec2(0.0));
        std::vector<int> owner(ncell, -1);
        for (std::size_t t = 0; t < tris.size(); ++t) {
            const Triangle2& tri = tris[t];
            const dvec2 tlo = glm::min(tri[0], glm::min(tri[1], tri[2])) - pr.lo;
            const dvec2 thi = glm::max(tri[0], glm::max(tri[1], tri[2])) - pr.lo;
            const int i0 = std::clamp(int(std::floor(tlo.x / cell.x)), 0, pr.nu - 1);
            const int i1 = std::clamp(int(std::floor(thi.x / cell.x)), 0, pr.nu - 1);
            const int j0 = std::clamp(int(std::floor(tlo.y / cell.y)), 0, pr.nv - 1);
            const int j1 = std::clamp(int(std::floor(thi.y / cell.y)), 0, pr.nv - 1);
            for (int j = j0; j <= j1; ++j) {
                for (int i = i0; i <= i1; ++i) {
                    poly.assign(tri.begin(), tri.end());
                    const double x0 = pr.lo.x + i * cell.x, y0 = pr.lo.y + j * cell.y;
                    clip(poly, 0, x0, 1.0, scratch);
                    if (poly.size() >= 3) clip(poly, 0, x0 + cell.x, -1.0, scratch);
                    if (poly.size() >= 3) clip(poly, 1, y0, 1.0, scratch);
                    if (poly.size() >= 3) clip(poly, 1, y0 + cell.y, -1.0, scratch);
                    if (poly.size() < 3) continue;
                    double a;
                    dvec2 mom;
                    polygon_moments(poly, a, mom);
                    if (a <= 0.0) continue;
                    const std::size_t id = std::size_t(j) * pr.nu + i;
                    area[id] += a;
                    moment[id] += mom;
                    if (a > best[id]) {
                        best[id] = a;
                        owner[id] = static_cast<int>(t);
                    }
                }
            }
        }

        for (int side = 0; side < (in.two_sided ? 2 : 1); ++side) {
            Region r;
            r.name = in.name;
            r.surface = in.surface;
            r.box_face = in.box_face;
            r.back = side == 1;
            r.material = in.material;
            r.bc = in.bc;
            // The back side mirrors the frame: swapping u and v flips u x v.
            const PlaneFrame& f = pr.frame;
            r.origin = f.to3(pr.lo);
            r.u = side == 0 ? f.u : f.v;
            r.v = side == 0 ? f.v : f.u;
            r.normal = side == 0 ? f.normal : -f.normal;
            const int region = static_cast<int>(m.regions.size());
            r.first_patch = static_cast<int>(m.patches.size());

            // Patches keep CGAL's triangles; those that own no texel merge into their
            // neighbours' texels (the area stays counted) and do not shoot on their own.
            std::vector<int> patch_of(tris.size(), -1);
            std::vector<std::vector<std::size_t>> owned(tris.size());
            for (std::size_t id = 0; id < ncell; ++id) {
                if (owner[id] >= 0) owned[static_cast<std::size_t>(owner[id])].push_back(id);
            }
            for (std::size_t t = 0; t < tris.size(); ++t) {
                dvec3 p[3];
                for (int q = 0; q < 3; ++q) p[q] = f.to3(tris[t][q]);
                if (side == 1) std::swap(p[1], p[2]);
                if (side == 0) {
                    for (int q = 0; q < 3; ++q) {
                        m.occluders.indices.push_back(
                            static_cast<std::uint32_t>(m.occluders.vertices.size()));
                        m.occluders.vertices.emplace_back(p[q]);
                    }
                    m.occluders.region.push_back(region);
                }
                if (owned[t].empty()) continue;
                Patch pa;
                pa.region = region;
                for (int q = 0; q < 3; ++q) pa.p[q] = p[q];
                pa.centroid = (p[0] + p[1] + p[2]) / 3.0;
                pa.normal = r.normal;
                pa.shape_area_m2 = 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
                pa.first_texel = static_cast<int>(m.texels.size());
                const int patch = static_cast<int>(m.patches.size());
                for (std::size_t id : owned[t]) {
                    const int i = int(id % std::size_t(pr.nu)), j = int(id / std::size_t(pr.nu));
                    const dvec2 centroid = moment[id] / area[id];
                    m.texels.position.push_back(f.to3(centroid));
                    m.texels.area_m2.push_back(area[id]);
                    m.texels.cell_fraction.push_back(std::min(1.0, area[id] / cell_area));
                    m.texels.patch.push_back(patch);
                    m.texels.region.push_back(region);
                    // Chart (i, j) in this side's frame: the back side has u and v swapped.
                    m.texels.i.push_back(side == 0 ? i : j);
                    m.texels.j.push_back(side == 0 ? j : i);
                    pa.area_m2 += area[id];
                }
                pa.texel_count = static_cast<int>(owned[t].size());
                m.patches.push_back(pa);
                patch_of[t] = patch;
            }
            r.patch_count = static_cast<int>(m.patches.size()) - r.first_patch;
            for (std::size_t id = 0; id < ncell; ++id) r.area_m2 += area[id];
            Chart ch;
            ch.region = region;
            ch.origin = r.origin;
            ch.du = r.u * (side == 0 ? cell.x : cell.y);
            ch.dv = r.v * (side == 0 ? cell.y : cell.x);
            ch.nu = side == 0 ? pr.nu : pr.nv;
            ch.nv = side == 0 ? pr.nv : pr.nu;
            r.chart = static_cast<int>(m.charts.size());
            m.charts.push_back(ch);
            m.total_area_m2 += r.area_m2;
            if (std::find(m.surface_names.begin(), m.surface_names.end(), r.name) ==
                m.surface_names.end()) {
                m.surface_names.push_back(r.name);
            }
            m.regions.push_back(std::move(r));
        }
    }
    m.bounds_min = dvec3(std::numeric_limits<double>::max());
    m.bounds_max = dvec3(-std::numeric_limits<double>::max());
    for (const auto& p : m.occluders.vertices) {
        m.bounds_min = glm::min(m.bounds_min, dvec3(p));
        m.bounds_max = glm::max(m.bounds_max, dvec3(p));
    }
    return m;
}

std::vector<int> find_regions(const SceneMesh& m, const std::string& name) {
    std::vector<int> out;
    for (std::size_t k = 0; k < m.regions.size(); ++k) {
        const std::string& n = m.regions[k].name;
        if (n == name || (n.size() > name.size() && n.compare(0, name.size(), name) == 0 &&
                          n[name.size()] == '/')) {
            out.push_back(static_cast<int>(k));
        }
    }
    return out;
}

}  // namespace exitance::mesh
