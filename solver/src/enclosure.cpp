/// The enclosure probe: Embree rays from every patch.

#include "exitance/solver/enclosure.h"

#include <cmath>
#include <stdexcept>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "exitance/solver/form_factor.h"

namespace exitance::solver {
namespace {

/// Radical inverse in base 2 (the second Hammersley coordinate).
double radical_inverse(unsigned k) {
    double x = 0.0, f = 0.5;
    for (; k > 0; k >>= 1, f *= 0.5) x += f * double(k & 1u);
    return x;
}

class EmbreeScene {
public:
    explicit EmbreeScene(const mesh::Occluders& occ) {
        device_ = rtcNewDevice("verbose=0");
        if (!device_) throw std::runtime_error("Embree: rtcNewDevice failed");
        scene_ = rtcNewScene(device_);
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        const std::size_t ntri = occ.region.size();
        if (ntri > 0) {
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), occ.vertices.size()));
            for (std::size_t k = 0; k < occ.vertices.size(); ++k) {
                for (int q = 0; q < 3; ++q) v[3 * k + q] = occ.vertices[k][q];
            }
            auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), ntri));
            for (std::size_t k = 0; k < 3 * ntri; ++k) idx[k] = occ.indices[k];
            rtcCommitGeometry(g);
            rtcAttachGeometry(scene_, g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene_);
    }
    ~EmbreeScene() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// The occluder triangle the ray hits first, or -1.
    [[nodiscard]] long hit(const glm::dvec3& o, const glm::dvec3& d) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh{};
        rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
        rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = INFINITY;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &context, &rh);
        return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1L : long(rh.hit.primID);
    }

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

}  // namespace

Enclosure probe_enclosure(const mesh::SceneMesh& m, int rays_per_patch) {
    Enclosure e;
    if (m.patches.empty() || rays_per_patch <= 0) return e;
    const EmbreeScene scene(m.occluders);
    const double offset = 1e-7 * std::max(1e-9, glm::length(m.bounds_max - m.bounds_min));
    for (const mesh::Patch& p : m.patches) {
        const glm::dvec3 n = p.normal;
        const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
        const glm::dvec3 o = p.centroid + offset * n;
        for (int k = 0; k < rays_per_patch; ++k) {
            // Cosine-distributed: uniform on the disc, lifted to the hemisphere.
            const double u = (k + 0.5) / rays_per_patch, phi = 2.0 * kPi * radical_inverse(unsigned(k));
            const double r = std::sqrt(u);
            const glm::dvec3 d = r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(1.0 - u) * n;
            const long tri = scene.hit(o, d);
            ++e.rays;
            if (tri < 0) {
                ++e.escaped;
                continue;
            }
            const mesh::Region& r_hit =
                m.regions[static_cast<std::size_t>(m.occluders.region[static_cast<std::size_t>(tri)])];
            const bool two_sided = m.faces[static_cast<std::size_t>(r_hit.face)].two_sided;
            if (!two_sided && glm::dot(d, r_hit.normal) > 0.0) ++e.escaped;
        }
    }
    return e;
}

}  // namespace exitance::solver
