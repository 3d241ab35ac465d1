#pragma once
/// Reading OBJ / PLY / OFF / STL files through OpenMesh (private to mesh/).

#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "exitance/scene/source_loc.h"

namespace exitance::mesh {

/// One polygon face of a mesh file, in file coordinates.
struct FileFace {
    std::vector<glm::dvec3> vertices;  ///< in file order (counter-clockwise seen from the front)
    std::string group;                 ///< OBJ `g`/`o` name in force, else empty
    std::string material;              ///< OBJ `usemtl` name in force, else empty
};

struct FileMesh {
    std::vector<FileFace> faces;
    std::vector<std::string> warnings;  ///< "model.obj: face 12 is degenerate (zero area), dropped"
};

/// Loads a mesh file. `where` is the case-file location of the `mesh = ...` key; errors
/// (unreadable file, unknown format, non-finite coordinates, no faces) throw scene::InputError.
/// Degenerate faces (zero area, repeated vertices) are dropped with a warning naming file and face.
FileMesh load_mesh_file(const std::filesystem::path& file, const scene::SourceLoc& where);

}  // namespace exitance::mesh
