// OFF reader: line-based records, counts checked against the lines the file really has.
#include <cmath>

#include "graspq/mesh/mesh_readers.h"
#include "read_common.h"

namespace graspq {

using namespace mesh_io;

LoadedMesh readOffData(std::string_view data, const std::string& file) {
  if (data.empty()) throw InputError(file + ": file is empty");
  LineCursor cursor(data);
  std::string_view text;
  std::vector<std::string_view> tokens;
  // The next line that holds something other than comments and blanks.
  auto nextRecord = [&]() {
    while (cursor.next(text)) {
      splitLine(text, '#', tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  auto at = [&]() { return file + ":" + std::to_string(cursor.lineNumber()); };
  if (!nextRecord()) throw InputError(file + ": file holds only comments and blank lines");
  std::size_t first = 0;  // first token of the counts on the current line
  const std::string_view keyword = tokens[0];
  if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF") {
    if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos) {
      throw InputError(at() + ": " + quote(keyword) + " files are not 3-D; only 3-D OFF is supported");
    }
    if (tokens.size() > 1 && (tokens[1] == "BINARY" || tokens[1] == "binary")) {
      throw InputError(at() + ": binary OFF is not supported; convert it to ASCII OFF");
    }
    if (tokens.size() > 1) {
      first = 1;  // counts on the keyword's line
    } else if (!nextRecord()) {
      throw InputError(file + ": missing the counts line 'vertices faces edges'");
    }
  }
  if (tokens.size() < first + 2) throw InputError(at() + ": expected the counts 'vertices faces edges'");
  long long vertex_count = 0, face_count = 0;
  if (!parseInt(tokens[first], vertex_count) || !parseInt(tokens[first + 1], face_count) || vertex_count < 0 ||
      face_count < 0) {
    throw InputError(at() + ": expected the counts 'vertices faces edges', found " + quote(tokens[first]) + " " +
                     quote(tokens[first + 1]));
  }
  // Every record is a line of at least 2 bytes ("x\n"): the counts cannot exceed what is left.
  const auto left = static_cast<unsigned long long>(cursor.remaining());
  const auto vertices = static_cast<unsigned long long>(vertex_count);
  const auto faces = static_cast<unsigned long long>(face_count);
  if (vertices > left || faces > left || vertices + faces > left / 2 + 1) {
    throw InputError(at() + ": header announces " + std::to_string(vertex_count) + " vertices and " +
                     std::to_string(face_count) + " faces but only " + std::to_string(left) +
                     " bytes follow, too few for that many records");
  }
  if (vertices > kMaxElements) throw InputError(at() + ": more vertices than graspq supports (2^31 - 1)");
  MeshBuilder builder;
  std::vector<int> joined;
  joined.reserve(static_cast<std::size_t>(vertex_count));
  for (long long v = 0; v < vertex_count; ++v) {
    if (!nextRecord()) {
      throw InputError(file + ": header announces " + std::to_string(vertex_count) + " vertices and " +
                       std::to_string(face_count) + " faces but the file ends after " + std::to_string(v) +
                       " vertices");
    }
    const std::string where = at() + ": vertex " + std::to_string(v);
    if (tokens.size() < 3) throw InputError(where + " has " + std::to_string(tokens.size()) + " coordinates, expected 3");
    double xyz[3];
    for (std::size_t k = 0; k < 3; ++k) {
      if (!parseDouble(tokens[k], xyz[k])) throw InputError(where + ": " + quote(tokens[k]) + " is not a number");
      if (!std::isfinite(xyz[k])) throw InputError(where + ": coordinate " + quote(tokens[k]) + " is not finite");
    }
    joined.push_back(builder.addVertex(xyz[0], xyz[1], xyz[2]));
  }
  std::vector<int> corners;
  for (long long f = 0; f < face_count; ++f) {
    if (!nextRecord()) {
      throw InputError(file + ": header announces " + std::to_string(vertex_count) + " vertices and " +
                       std::to_string(face_count) + " faces but the file holds only " + std::to_string(f) +
                       " faces after the vertices");
    }
    const std::string where = at() + ": face " + std::to_string(f);
    long long k = 0;
    if (!parseInt(tokens[0], k)) throw InputError(where + ": corner count " + quote(tokens[0]) + " is not an integer");
    if (k < 3) throw InputError(where + " has " + std::to_string(k) + " corners; a face needs at least 3");
    if (static_cast<unsigned long long>(k) > tokens.size() - 1) {
      throw InputError(where + " announces " + std::to_string(k) + " corners but lists " +
                       std::to_string(tokens.size() - 1));
    }
    corners.clear();
    for (std::size_t i = 1; i <= static_cast<std::size_t>(k); ++i) {
      long long index = 0;
      if (!parseInt(tokens[i], index)) throw InputError(where + ": vertex index " + quote(tokens[i]) + " is not an integer");
      if (index < 0 || index >= vertex_count) {
        throw InputError(where + ": vertex index " + std::to_string(index) + " out of range [0, " +
                         std::to_string(vertex_count) + ")");
      }
      corners.push_back(joined[static_cast<std::size_t>(index)]);
    }
    builder.addPolygon(corners);
  }
  LoadedMesh loaded{builder.build(), "off", {}};
  if (nextRecord()) loaded.warnings.push_back(at() + ": data after the last announced face ignored");
  return loaded;
}

}  // namespace graspq
