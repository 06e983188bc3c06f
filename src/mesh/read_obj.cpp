// Wavefront OBJ reader: vertices and polygonal faces in double precision; the rest is skipped.
#include <cmath>

#include "graspq/mesh/mesh_readers.h"
#include "read_common.h"

namespace graspq {

using namespace mesh_io;

LoadedMesh readObjData(std::string_view data, const std::string& file) {
  if (data.empty()) throw InputError(file + ": file is empty");
  Warnings warnings(file);
  LineCursor cursor(data);
  std::string_view text;
  std::vector<std::string_view> tokens;
  std::string joined_line;  // a line continued with a trailing backslash
  MeshBuilder builder;
  std::vector<int> vertex_ids;  // OBJ vertex (0-based) -> joined vertex
  // Faces are resolved after the whole file is read: a positive index may name a vertex defined
  // further down. Corners hold 0-based OBJ indices.
  std::vector<long long> corners;
  struct Face {
    std::size_t first_corner;
    std::size_t line;
  };
  std::vector<Face> faces;
  std::size_t ignored_primitives = 0;
  while (cursor.next(text)) {
    const std::size_t line = cursor.lineNumber();
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (!text.empty() && text.back() == '\\') {
      joined_line.assign(text.substr(0, text.size() - 1));
      while (true) {
        std::string_view more;
        if (!cursor.next(more)) break;
        if (!more.empty() && more.back() == '\r') more.remove_suffix(1);
        joined_line += ' ';
        if (!more.empty() && more.back() == '\\') {
          joined_line += more.substr(0, more.size() - 1);
          continue;
        }
        joined_line += more;
        break;
      }
      text = joined_line;
    }
    splitLine(text, '#', tokens);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    const std::string at = file + ":" + std::to_string(line);
    if (keyword == "v") {
      if (tokens.size() < 4) {
        throw InputError(at + ": vertex " + std::to_string(vertex_ids.size() + 1) + " has " +
                         std::to_string(tokens.size() - 1) + " coordinates, expected 3");
      }
      double xyz[3];
      for (std::size_t k = 0; k < 3; ++k) {
        if (!parseDouble(tokens[k + 1], xyz[k])) {
          throw InputError(at + ": vertex " + std::to_string(vertex_ids.size() + 1) + ": " + quote(tokens[k + 1]) +
                           " is not a number");
        }
        if (!std::isfinite(xyz[k])) {
          throw InputError(at + ": vertex " + std::to_string(vertex_ids.size() + 1) + ": coordinate " +
                           quote(tokens[k + 1]) + " is not finite");
        }
      }
      if (vertex_ids.size() >= kMaxElements) throw InputError(at + ": more vertices than graspq supports");
      vertex_ids.push_back(builder.addVertex(xyz[0], xyz[1], xyz[2]));
    } else if (keyword == "f" || keyword == "fo") {
      const std::string where = at + ": face " + std::to_string(faces.size() + 1);
      if (tokens.size() < 4) {
        throw InputError(where + " has " + std::to_string(tokens.size() - 1) + " corners; a face needs at least 3");
      }
      faces.push_back({corners.size(), line});
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        // v, v/vt, v//vn or v/vt/vn: the vertex index is before the first slash.
        const std::string_view corner = tokens[k];
        const std::string_view index_text = corner.substr(0, corner.find('/'));
        long long index = 0;
        if (!parseInt(index_text, index)) {
          throw InputError(where + ": corner " + quote(corner) + " does not start with a vertex index");
        }
        const auto count = static_cast<long long>(vertex_ids.size());
        if (index == 0) throw InputError(where + ": vertex index 0 (OBJ indices start at 1; negative count back)");
        if (index < 0) {
          if (-index > count) {
            throw InputError(where + ": relative vertex index " + std::to_string(index) + " reaches before the first vertex (" +
                             std::to_string(count) + " defined so far)");
          }
          index = count + index;  // -1 is the last vertex defined so far
        } else {
          index -= 1;
        }
        corners.push_back(index);
      }
    } else if (keyword == "l" || keyword == "p") {
      ++ignored_primitives;
    } else if (keyword == "vt" || keyword == "vn" || keyword == "vp" || keyword == "g" || keyword == "o" ||
               keyword == "s" || keyword == "usemtl" || keyword == "mtllib" || keyword == "usemap" ||
               keyword == "maplib" || keyword == "lod" || keyword == "mg" || keyword == "shadow_obj" ||
               keyword == "trace_obj" || keyword == "bevel" || keyword == "c_interp" || keyword == "d_interp") {
      // Texture, normals, grouping and display: not geometry graspq uses.
    } else if (keyword == "cstype" || keyword == "deg" || keyword == "curv" || keyword == "curv2" ||
               keyword == "surf" || keyword == "parm" || keyword == "trim" || keyword == "hole" || keyword == "scrv" ||
               keyword == "sp" || keyword == "end" || keyword == "con" || keyword == "bmat" || keyword == "step" ||
               keyword == "ctech" || keyword == "stech") {
      warnings.add("lines of free-form geometry (curves, surfaces) ignored", "line " + std::to_string(line),
                   at + ": free-form geometry " + quote(keyword) + " ignored; only polygonal faces are read");
    } else {
      warnings.add("lines with an unknown statement ignored", "line " + std::to_string(line) + ", " + quote(keyword),
                   at + ": unknown statement " + quote(keyword) + " ignored");
    }
  }
  const auto vertex_count = static_cast<long long>(vertex_ids.size());
  std::vector<int> polygon;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::size_t end = f + 1 < faces.size() ? faces[f + 1].first_corner : corners.size();
    polygon.clear();
    for (std::size_t c = faces[f].first_corner; c < end; ++c) {
      if (corners[c] >= vertex_count) {
        throw InputError(file + ":" + std::to_string(faces[f].line) + ": face " + std::to_string(f + 1) +
                         ": vertex index " + std::to_string(corners[c] + 1) + " out of range [1, " +
                         std::to_string(vertex_count) + "]");
      }
      polygon.push_back(vertex_ids[static_cast<std::size_t>(corners[c])]);
    }
    builder.addPolygon(polygon);
  }
  if (faces.empty()) {
    throw InputError(file + ": no faces ('f' lines) found" +
                     (vertex_ids.empty() ? std::string(" and no vertices: not an OBJ mesh") : std::string()));
  }
  LoadedMesh loaded{builder.build(), "obj", warnings.lines()};
  if (ignored_primitives > 0) {
    loaded.warnings.push_back(file + ": " + std::to_string(ignored_primitives) + " point and line primitives ignored");
  }
  return loaded;
}

}  // namespace graspq
