/// @file
/// @brief Loading triangle meshes from OFF, OBJ, STL (ASCII and binary) and PLY files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspq/mesh/triangle_mesh.h"

namespace graspq {

/// How strictly files are read.
struct MeshLoadOptions {
  /// STL files: treat the format's soft rules as errors (a binary header that starts with
  /// "solid", an `endsolid` name that differs from the `solid` name, a stored facet normal that
  /// is zero or points against the vertex winding). When false these become warnings.
  /// Structural problems (wrong counts, a facet with other than 3 vertices, NaN, truncation)
  /// are always errors.
  bool strict_stl = true;
};

/// A loaded mesh with what the loader noticed on the way.
struct LoadedMesh {
  TriangleMesh mesh;
  std::string format;                 ///< "off", "stl-ascii", "stl-binary", or "assimp:<ext>"
  std::vector<std::string> warnings;  ///< one line each, already naming the file
};

/// Loads a mesh, joining identical vertices exactly and fan-triangulating polygons.
///
/// OFF (with COFF/NOFF/... colour and normal columns and `#` comments) and STL are read by
/// graspq's own double-precision readers, which report errors with line (ASCII) or byte (binary)
/// positions. Every other format (OBJ, PLY, and the rest assimp knows) goes through assimp.
/// Debian's assimp is built in single precision, so coordinates of text OBJ/PLY files are rounded
/// to float; a warning says so.
/// @throws InputError with a one-line message that names the file and what is wrong.
LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

}  // namespace graspq
