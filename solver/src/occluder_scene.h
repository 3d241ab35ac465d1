#pragma once
/// The one place an Embree scene is built from the occluder triangles (the CPU backend's
/// visibility and the enclosure probe share it).

#include <embree3/rtcore.h>

#include "exitance/mesh/scene_mesh.h"

namespace exitance::solver {

/// A committed scene of `occ`'s triangles, robust (watertight along shared edges); the
/// caller releases it.
inline RTCScene occluder_scene(RTCDevice device, const mesh::Occluders& occ,
                               RTCBuildQuality quality) {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene, quality);
    const std::size_t ntri = occ.region.size();
    if (ntri > 0) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), occ.vertices.size()));
        for (std::size_t k = 0; k < occ.vertices.size(); ++k) {
            for (int q = 0; q < 3; ++q) v[3 * k + std::size_t(q)] = occ.vertices[k][q];
        }
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), ntri));
        for (std::size_t k = 0; k < 3 * ntri; ++k) idx[k] = occ.indices[k];
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene, geom);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
    return scene;
}

}  // namespace exitance::solver
