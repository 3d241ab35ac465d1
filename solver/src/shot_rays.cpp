#include "shot_rays.h"

#include <algorithm>

namespace exitance::solver {
namespace {

using glm::dvec3;

/// Gauss-Legendre points on [0, 1] (2-point rule: exact for cubics).
constexpr double kGauss2[2] = {0.5 - 0.28867513459481287, 0.5 + 0.28867513459481287};
/// Beside the shooter: subdivide a cell up to 2^5 per axis.

/// Mean exact form factor over the cell corner + [0,1] du + [0,1] dv: 2 x 2 Gauss, split in
/// four where it disagrees with the centre value by more than `tolerance` (F is at most 1).
double adaptive_form_factor(const dvec3& corner, const dvec3& du, const dvec3& dv, const dvec3& n,
                            const mesh::Patch& s, int depth, double tolerance) {
    double gauss = 0.0;
    for (double ga : kGauss2) {
        for (double gb : kGauss2) gauss += form_factor_exact(corner + ga * du + gb * dv, n, s.p, 3);
    }
    gauss *= 0.25;
    const double centre = form_factor_exact(corner + 0.5 * du + 0.5 * dv, n, s.p, 3);
    if (depth == 0 || std::abs(gauss - centre) <= tolerance) return gauss;
    double sum = 0.0;
    for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
            sum += adaptive_form_factor(corner + (0.5 * a) * du + (0.5 * b) * dv, 0.5 * du,
                                        0.5 * dv, n, s, depth - 1, tolerance);
        }
    }
    return 0.25 * sum;
}

}  // namespace

std::vector<std::array<dvec3, 3>> triangle_parts(int wanted) {
    int level = 0;
    while (std::pow(4.0, level + 1) <= wanted) ++level;
    std::vector<std::array<dvec3, 3>> tris{{{dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)}}};
    for (int l = 0; l < level; ++l) {
        std::vector<std::array<dvec3, 3>> next;
        for (const auto& t : tris) {
            const dvec3 a = 0.5 * (t[0] + t[1]), b = 0.5 * (t[1] + t[2]), c = 0.5 * (t[2] + t[0]);
            next.push_back({t[0], a, c});
            next.push_back({a, t[1], b});
            next.push_back({c, b, t[2]});
            next.push_back({a, b, c});
        }
        tris.swap(next);
    }
    return tris;
}

double cell_form_factor(const dvec3& corner, const dvec3& du, const dvec3& dv, const dvec3& n,
                        const mesh::Patch& s, double near_factor, const CellRule& rule) {
    const dvec3 d = corner + 0.5 * (du + dv) - s.centroid;
    const double reach = std::sqrt(s.shape_area_m2) + glm::length(du + dv);
    if (glm::dot(d, d) < reach * reach) {
        return adaptive_form_factor(corner, du, dv, n, s, rule.depth, rule.tolerance);
    }
    double sum = 0.0;
    for (double ga : kGauss2) {
        for (double gb : kGauss2) {
            const dvec3 q = corner + ga * du + gb * dv;
            sum += form_factor(q, n, s.p, 3, s.centroid, s.normal, s.shape_area_m2, near_factor);
        }
    }
    return 0.25 * sum;
}

ShotRays::ShotRays(RTCScene scene, double offset, bool shadows, int shooter_samples)
    : scene_(scene),
      offset_(offset),
      shadows_(shadows),
      parts_(triangle_parts(std::min(shooter_samples, kMaxParts))) {}

void ShotRays::aim_at_point(const dvec3& p) {
    surface_ = false;
    targets_.assign(1, p);
    corners_.clear();
}

void ShotRays::aim_at_patch(const mesh::Patch& s) {
    surface_ = true;
    targets_.resize(parts_.size());
    corners_.resize(3 * parts_.size());
    const auto at = [&](const dvec3& b) { return b.x * s.p[0] + b.y * s.p[1] + b.z * s.p[2]; };
    for (std::size_t k = 0; k < parts_.size(); ++k) {
        for (std::size_t q = 0; q < 3; ++q) corners_[3 * k + q] = at(parts_[k][q]);
        targets_[k] = (corners_[3 * k] + corners_[3 * k + 1] + corners_[3 * k + 2]) / 3.0;
    }
    for (int q = 0; q < 3; ++q) shooter_[q] = s.p[q];
}

double ShotRays::visibility(const dvec3& o, const dvec3& n) const {
    if (!shadows_) return 1.0;
    const dvec3 org = o + offset_ * n;
    const auto in_front = [&](const dvec3& p) { return glm::dot(p - org, n) > 0.0; };
    const int count = static_cast<int>(targets_.size());
    // A shooter touching the plane (sharing the receiver's edge, as adjacent walls do) does
    // not straddle it: only a vertex clearly behind does.
    bool straddles = false;
    if (surface_) {
        for (int q = 0; q < 3; ++q) straddles |= glm::dot(shooter_[q] - o, n) < -offset_;
    }
    std::array<signed char, kMaxParts> seen_k{};
    int seen = 0;
    if (!straddles) {
        for (int k = 0; k < count; ++k) {
            const bool v = clear(org, targets_[static_cast<std::size_t>(k)], surface_);
            seen_k[static_cast<std::size_t>(k)] = v ? 1 : 0;
            seen += v ? 1 : 0;
        }
        if (!surface_ || seen == 0 || seen == count) return double(seen) / double(count);
    }
    double visible = 0.0, all = 0.0;
    for (int k = 0; k < count; ++k) {
        const dvec3* part = corners_.data() + 3 * k;
        const double f = form_factor_exact(o, n, part, 3);
        if (f <= 0.0) continue;
        bool v = seen_k[static_cast<std::size_t>(k)] > 0;
        if (straddles) {
            dvec3 target = targets_[static_cast<std::size_t>(k)];
            if (!in_front(target)) {
                dvec3 sum(0.0);
                int front = 0;
                for (int q = 0; q < 3; ++q) {
                    if (in_front(part[q])) sum += part[q], ++front;
                }
                target = front > 0 ? sum / double(front) : target;
            }
            v = !in_front(target) || clear(org, target, surface_);
        }
        all += f;
        visible += v ? f : 0.0;
    }
    return all > 0.0 ? visible / all : 1.0;
}

bool ShotRays::clear(const dvec3& org, const dvec3& target, bool on_surface) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const dvec3 dir = target - org;
    const double len = glm::length(dir);
    RTCRay ray{};
    ray.org_x = float(org.x), ray.org_y = float(org.y), ray.org_z = float(org.z);
    ray.dir_x = float(dir.x), ray.dir_y = float(dir.y), ray.dir_z = float(dir.z);
    ray.tnear = 0.0f;
    ray.tfar = float(on_surface ? 1.0 - 1e-4 - 4.0 * offset_ / len : 1.0);
    ray.mask = 0xFFFFFFFFu;
    ray.flags = 0;
    ray.time = 0.0f;
    rtcOccluded1(scene_, &context, &ray);
    return ray.tfar >= 0.0f;
}

}  // namespace exitance::solver
