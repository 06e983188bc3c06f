/// @file
/// @brief Loading triangle meshes from OFF, OBJ, STL (ASCII and binary), PLY and the formats assimp
/// reads (docs/inputs.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspq/mesh/triangle_mesh.h"

namespace graspq {

/// The error of a file that only breaks the STL format's soft rules: MeshLoadOptions::strict_stl =
/// false reads it (with warnings). Front ends catch it to name their own way of saying so.
class StrictStlError : public InputError {
 public:
  using InputError::InputError;
};

/// How strictly files are read.
struct MeshLoadOptions {
  /// STL files: treat the format's soft rules as errors (a binary header that starts with
  /// "solid", an `endsolid` name that differs from the `solid` name, a stored facet normal that
  /// is zero or points against the vertex winding). When false these become warnings.
  /// Structural problems (wrong counts, a facet with other than 3 vertices, NaN, truncation)
  /// are always errors.
  bool strict_stl = true;
  /// Formats that go through assimp (everything but OFF, STL, OBJ and PLY) are imported in a
  /// child process, so that a file assimp mishandles cannot crash or hang graspq: the child may
  /// use this much memory beyond what the process already maps (0: no limit; not enforced in
  /// AddressSanitizer builds) ...
  std::size_t assimp_memory_mib = 4096;
  /// ... and this much wall-clock time, after which it is killed and the file refused.
  double assimp_time_limit_s = 60.0;
};

/// A loaded mesh with what the loader noticed on the way.
struct LoadedMesh {
  TriangleMesh mesh;
  /// "off", "stl-ascii", "stl-binary", "obj", "ply-ascii", "ply-binary", or "assimp:<ext>"
  std::string format;
  std::vector<std::string> warnings;  ///< one line each, already naming the file
};

/// Loads a mesh, joining identical vertices exactly and fan-triangulating polygons.
///
/// OFF (with COFF/NOFF/... colour and normal columns and `#` comments), STL, OBJ and PLY are read by
/// graspq's own double-precision readers (graspq/mesh/mesh_readers.h), chosen by the extension
/// (case-insensitive), which report errors with line (text) or byte (binary) positions. Every
/// other format (DAE, glTF, 3DS, ...) goes through assimp in a child process bounded by
/// `options.assimp_memory_mib` and `options.assimp_time_limit_s`; Debian's assimp is built in
/// single precision, so those coordinates are rounded to float, and a warning says so. A warning
/// that repeats (a zero normal on every facet) is one line with a count.
/// @throws InputError with a one-line message that names the file and what is wrong (also when
/// the file is too large for memory).
LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

}  // namespace graspq
