/// @file
/// @brief graspq's own mesh readers, on a file's bytes already in memory (loadMesh reads the file
/// and picks one by extension; the fuzz harnesses and tests call them directly).
///
/// Every reader works in double precision, checks every count of a header against the bytes the
/// file really has before it allocates anything, and reports a problem as InputError with a
/// one-line message that starts with `file` and names the line (text) or byte and element
/// (binary). Polygons are fan-triangulated and identical vertices joined (MeshBuilder). The mesh
/// is not yet validated (validateMesh): loadMesh does that.
#pragma once

#include <string>
#include <string_view>

#include "graspq/mesh/load_mesh.h"

namespace graspq {

/// OFF: an optional keyword [ST][C][N]OFF, the counts "vertices faces edges" (on the keyword's
/// line or the next), one vertex a line (x y z, then any colour, normal or texture columns), one
/// face a line (k i_1 ... i_k, then an optional colour). `#` starts a comment.
LoadedMesh readOffData(std::string_view data, const std::string& file);

/// STL, ASCII or binary, told apart as docs/inputs.md describes (a file of exactly 84 + 50 n bytes
/// for the n in its header is binary). `options.strict_stl` makes the soft rules errors.
LoadedMesh readStlData(std::string_view data, const std::string& file, const MeshLoadOptions& options = {});

/// Wavefront OBJ: `v x y z` and `f` statements (v, v/vt, v//vn, v/vt/vn corners, negative indices
/// counted back from the last vertex so far); every other statement is skipped.
LoadedMesh readObjData(std::string_view data, const std::string& file);

/// PLY, ASCII or binary (little or big endian): a `vertex` element with x, y and z of any scalar
/// type among any other properties, a `face` element with a list `vertex_indices` (or
/// `vertex_index`) of any integer count and index types, optionally `tristrips`; other elements
/// are skipped.
LoadedMesh readPlyData(std::string_view data, const std::string& file);

}  // namespace graspq
