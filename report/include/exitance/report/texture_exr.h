#pragma once
/// textures/<surface>.exr (docs/format.md §10): the radiosity texture of each planar
/// region, one OpenEXR file per region, 32-bit float channels (never half: docs/design.md §10).
///
/// Channels: Y, the exitance B = E + rho H (lm/m^2, luminous); E, the illuminance H (lx); A,
/// the texel's covered fraction of its cell (1 inside the region, in (0, 1) where the region's
/// boundary clips the cell, 0 where the region has no texel; there Y and E are 0 too). So
/// sum(E * A) * |du x dv| over a file is the flux the region receives.
///
/// Pixel (x, y) is the world parallelogram origin + [x, x+1] du + [y, y+1] dv, with the
/// header attributes below: seen from the region's front (the side `normal` points to) the
/// image is upright, x along the region's u axis, y down against its v axis. Pixel (x, y) is
/// the region chart's texel (i, j) = (x, nv - 1 - y).

#include <filesystem>
#include <string>
#include <vector>

#include "exitance/mesh/scene_mesh.h"
#include "exitance/scene/case.h"
#include "exitance/solver/solve.h"

namespace exitance::report {

/// Header attribute names (all written to every file).
inline constexpr const char* kExrSurface = "exitance:surface";    ///< string: "room/floor"
inline constexpr const char* kExrSide = "exitance:side";          ///< string: "front" | "back"
inline constexpr const char* kExrMaterial = "exitance:material";  ///< string
inline constexpr const char* kExrCase = "exitance:case";          ///< string: the case name
inline constexpr const char* kExrOrigin = "exitance:origin";      ///< v3d, m: pixel (0, 0)'s corner
inline constexpr const char* kExrDu = "exitance:du";              ///< v3d, m: one pixel along x
inline constexpr const char* kExrDv = "exitance:dv";              ///< v3d, m: one pixel along y
inline constexpr const char* kExrNormal = "exitance:normal";      ///< v3d: the side's front normal
inline constexpr const char* kExrArea = "exitance:area_m2";       ///< double: the region's area
inline constexpr const char* kExrUnits = "exitance:units";        ///< string: what each channel is

/// Each region's file name (index = region), without the folder: the region name with '/'
/// and '\\' (and control characters, and a leading '.') replaced by '_', "_back" added for the
/// back side of a two-sided surface, then "-2", "-3", ... where a name is taken already
/// (compared ignoring case; a mesh part lying in several planes is several regions of one
/// name), then ".exr".
std::vector<std::string> texture_names(const mesh::SceneMesh& m);

/// Writes dir/textures/<name>.exr for every region of `m` (each under a temporary name, then
/// renamed); returns the paths, in region order.
std::vector<std::filesystem::path> write_textures(const std::filesystem::path& dir,
                                                  const scene::Case& c, const mesh::SceneMesh& m,
                                                  const solver::Solution& s);

}  // namespace exitance::report
