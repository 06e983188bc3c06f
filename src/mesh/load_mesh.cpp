#include "graspq/mesh/load_mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace graspq {
namespace {

std::string readFile(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path.string() + ": is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return std::move(buffer).str();
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

bool parseDouble(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

bool parseInt(std::string_view token, long long& value) {
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

/// Splits text into whitespace-separated tokens, each with its 1-based line number; `comment`
/// starts a comment that runs to the end of the line (0 for none).
struct Token {
  std::string_view text;
  std::size_t line;
};
std::vector<Token> tokenize(std::string_view text, char comment) {
  std::vector<Token> tokens;
  std::size_t line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (comment != 0 && c == comment) {
      while (i < text.size() && text[i] != '\n') ++i;
    } else {
      const std::size_t start = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) &&
             !(comment != 0 && text[i] == comment)) {
        ++i;
      }
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

std::string quoted(std::string_view text) {
  std::string result(1, '\'');  // (not "'" + string: GCC 12 warns -Wrestrict on it)
  result += text.substr(0, 40);
  result += '\'';
  return result;
}

// ---------------------------------------------------------------------------------------- OFF

/// OFF: an optional header keyword ([ST][C][N][4]OFF; 4-D and BINARY refused), the counts
/// "vertices faces edges", the vertices (x y z, then any colour/normal/texture columns), the
/// faces (k i_1 ... i_k, then an optional colour). Lines are the unit of a record.
LoadedMesh readOff(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = readFile(path);
  if (text.empty()) throw InputError(file + ": file is empty");
  // Group tokens by line: vertex and face records are one line each, extra columns ignored.
  std::vector<std::vector<Token>> lines;
  {
    const std::vector<Token> tokens = tokenize(text, '#');
    for (const Token& token : tokens) {
      if (lines.empty() || lines.back().front().line != token.line) lines.emplace_back();
      lines.back().push_back(token);
    }
  }
  if (lines.empty()) throw InputError(file + ": file holds only comments and blank lines");
  std::size_t record = 0;
  std::size_t first = 0;  // first token of the counts within lines[record]
  const std::string keyword(lines[0][0].text);
  if (keyword.size() >= 3 && keyword.compare(keyword.size() - 3, 3, "OFF") == 0) {
    if (keyword.find('4') != std::string::npos || keyword.find('n') != std::string::npos) {
      throw InputError(file + ":1: " + keyword + " files are not 3-D; only 3-D OFF is supported");
    }
    if (lines[0].size() > 1 && lowercase(std::string(lines[0][1].text)) == "binary") {
      throw InputError(file + ":1: binary OFF is not supported; convert it to ASCII OFF");
    }
    if (lines[0].size() > 1) {
      first = 1;  // counts on the header line
    } else {
      record = 1;
    }
  }
  if (record >= lines.size() || lines[record].size() < first + 2) {
    throw InputError(file + ": missing the counts line 'vertices faces edges'");
  }
  long long vertex_count = 0, face_count = 0;
  const std::size_t counts_line = lines[record][first].line;
  if (!parseInt(lines[record][first].text, vertex_count) || !parseInt(lines[record][first + 1].text, face_count) ||
      vertex_count < 0 || face_count < 0) {
    throw InputError(file + ":" + std::to_string(counts_line) + ": expected the counts 'vertices faces edges', found " +
                     quoted(lines[record][first].text));
  }
  ++record;
  if (static_cast<long long>(lines.size() - record) < vertex_count + face_count) {
    throw InputError(file + ": header announces " + std::to_string(vertex_count) + " vertices and " +
                     std::to_string(face_count) + " faces but the file holds only " +
                     std::to_string(lines.size() - record) + " records after the counts");
  }
  MeshBuilder builder;
  std::vector<int> joined(static_cast<std::size_t>(vertex_count));
  for (long long v = 0; v < vertex_count; ++v, ++record) {
    const std::vector<Token>& line = lines[record];
    const std::string where = file + ":" + std::to_string(line.front().line) + ": vertex " + std::to_string(v);
    if (line.size() < 3) throw InputError(where + " has " + std::to_string(line.size()) + " coordinates, expected 3");
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      if (!parseDouble(line[static_cast<std::size_t>(k)].text, xyz[k])) {
        throw InputError(where + ": " + quoted(line[static_cast<std::size_t>(k)].text) + " is not a number");
      }
      if (!std::isfinite(xyz[k])) throw InputError(where + ": coordinate " + quoted(line[static_cast<std::size_t>(k)].text) + " is not finite");
    }
    joined[static_cast<std::size_t>(v)] = builder.addVertex(xyz[0], xyz[1], xyz[2]);
  }
  std::vector<int> corners;
  for (long long f = 0; f < face_count; ++f, ++record) {
    const std::vector<Token>& line = lines[record];
    const std::string where = file + ":" + std::to_string(line.front().line) + ": face " + std::to_string(f);
    long long k = 0;
    if (!parseInt(line[0].text, k)) throw InputError(where + ": corner count " + quoted(line[0].text) + " is not an integer");
    if (k < 3) throw InputError(where + " has " + std::to_string(k) + " corners; a face needs at least 3");
    if (static_cast<long long>(line.size()) < k + 1) {
      throw InputError(where + " announces " + std::to_string(k) + " corners but lists " + std::to_string(line.size() - 1));
    }
    corners.clear();
    for (long long i = 1; i <= k; ++i) {
      long long index = 0;
      if (!parseInt(line[static_cast<std::size_t>(i)].text, index)) {
        throw InputError(where + ": vertex index " + quoted(line[static_cast<std::size_t>(i)].text) + " is not an integer");
      }
      if (index < 0 || index >= vertex_count) {
        throw InputError(where + ": vertex index " + std::to_string(index) + " out of range [0, " +
                         std::to_string(vertex_count) + ")");
      }
      corners.push_back(joined[static_cast<std::size_t>(index)]);
    }
    builder.addPolygon(corners);
  }
  LoadedMesh loaded{builder.build(), "off", {}};
  if (record < lines.size()) {
    loaded.warnings.push_back(file + ":" + std::to_string(lines[record].front().line) +
                              ": data after the last announced face ignored");
  }
  return loaded;
}

// ---------------------------------------------------------------------------------------- STL

struct StlChecks {
  const std::string& file;
  bool strict;
  std::vector<std::string>& warnings;
  /// A soft rule was broken: an error when strict, else a warning.
  void soft(const std::string& message) const {
    if (strict) throw InputError(message + " (use --lenient-stl to read it anyway)");
    warnings.push_back(message);
  }
  /// The stored normal of a facet must be finite, non-zero and agree with the winding.
  void facet(const std::string& where, const std::array<double, 3>& normal,
             const std::array<std::array<double, 3>, 3>& corners) const {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(normal[static_cast<std::size_t>(k)])) throw InputError(where + ": facet normal is not finite");
      for (const auto& corner : corners) {
        if (!std::isfinite(corner[static_cast<std::size_t>(k)])) throw InputError(where + ": vertex coordinate is not finite");
      }
    }
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    const Eigen::Vector3d a(corners[0][0], corners[0][1], corners[0][2]);
    const Eigen::Vector3d b(corners[1][0], corners[1][1], corners[1][2]);
    const Eigen::Vector3d c(corners[2][0], corners[2][1], corners[2][2]);
    const Eigen::Vector3d winding = (b - a).cross(c - a);
    if (n.squaredNorm() == 0.0) {
      soft(where + ": facet normal is zero");
    } else if (winding.squaredNorm() > 0.0 && n.dot(winding) < 0.0) {
      soft(where + ": facet normal points against the vertex winding (right-hand rule)");
    }
  }
};

LoadedMesh readBinaryStl(const std::string& file, const std::string& data, const StlChecks& checks,
                         std::vector<std::string>& warnings) {
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  if (data.compare(0, 5, "solid") == 0) {
    checks.soft(file + ": binary STL whose 80-byte header starts with 'solid', which marks ASCII STL");
  }
  if (count == 0) throw InputError(file + ": binary STL holds no triangles");
  MeshBuilder builder;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = data.data() + 84 + 50 * static_cast<std::size_t>(t);
    float values[12];
    std::memcpy(values, record, sizeof values);
    std::array<double, 3> normal{values[0], values[1], values[2]};
    std::array<std::array<double, 3>, 3> corners{};
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) corners[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] = values[3 + 3 * c + k];
    }
    checks.facet(file + ": triangle " + std::to_string(t) + " (byte " + std::to_string(84 + 50 * std::size_t{t}) + ")",
                 normal, corners);
    int ids[3];
    for (int c = 0; c < 3; ++c) ids[c] = builder.addVertex(corners[static_cast<std::size_t>(c)][0], corners[static_cast<std::size_t>(c)][1], corners[static_cast<std::size_t>(c)][2]);
    builder.addPolygon(ids);
  }
  return {builder.build(), "stl-binary", std::move(warnings)};
}

LoadedMesh readAsciiStl(const std::string& file, const std::string& data, const StlChecks& checks,
                        std::vector<std::string>& warnings) {
  const std::vector<Token> tokens = tokenize(data, 0);
  std::size_t i = 0;
  auto at = [&](std::size_t k) { return file + ":" + std::to_string(k < tokens.size() ? tokens[k].line : tokens.back().line); };
  auto expect = [&](std::string_view keyword, const std::string& context) {
    if (i >= tokens.size()) throw InputError(file + ": file ends " + context + ", before '" + std::string(keyword) + "'");
    if (tokens[i].text != keyword) {
      throw InputError(at(i) + ": expected '" + std::string(keyword) + "' " + context + ", found " + quoted(tokens[i].text));
    }
    ++i;
  };
  auto numbers = [&](const std::string& what, std::array<double, 3>& out) {
    for (int k = 0; k < 3; ++k) {
      if (i >= tokens.size()) throw InputError(file + ": file ends inside " + what);
      if (!parseDouble(tokens[i].text, out[static_cast<std::size_t>(k)])) {
        throw InputError(at(i) + ": " + what + " needs 3 numbers, found " + quoted(tokens[i].text));
      }
      ++i;
    }
  };
  MeshBuilder builder;
  std::size_t facet_index = 0;
  while (i < tokens.size()) {
    expect("solid", "at the start of a solid");
    // The name is every token up to the end of the 'solid' line.
    const std::size_t solid_line = tokens[i - 1].line;
    std::string name;
    while (i < tokens.size() && tokens[i].line == solid_line) {
      if (!name.empty()) name += ' ';  // (not `"" or " " + string`: GCC 12 warns -Wrestrict on it)
      name += tokens[i].text;
      ++i;
    }
    while (true) {
      if (i >= tokens.size()) throw InputError(file + ": file ends before 'endsolid' (truncated?)");
      if (tokens[i].text == "endsolid") break;
      const std::string where = at(i) + ": facet " + std::to_string(facet_index + 1);
      expect("facet", "to open a facet or 'endsolid' to close the solid");
      expect("normal", "after 'facet'");
      std::array<double, 3> normal{};
      numbers("'facet normal'", normal);
      expect("outer", "after the facet normal");
      expect("loop", "after 'outer'");
      std::array<std::array<double, 3>, 3> corners{};
      for (int c = 0; c < 3; ++c) {
        if (i < tokens.size() && tokens[i].text == "endloop") {
          throw InputError(where + " has only " + std::to_string(c) + " vertices; STL facets are triangles");
        }
        expect("vertex", "in the facet's loop");
        numbers("'vertex'", corners[static_cast<std::size_t>(c)]);
      }
      if (i < tokens.size() && tokens[i].text == "vertex") {
        throw InputError(where + " has more than 3 vertices; STL facets are triangles");
      }
      expect("endloop", "after the third vertex");
      expect("endfacet", "after 'endloop'");
      checks.facet(where, normal, corners);
      int ids[3];
      for (int c = 0; c < 3; ++c) ids[c] = builder.addVertex(corners[static_cast<std::size_t>(c)][0], corners[static_cast<std::size_t>(c)][1], corners[static_cast<std::size_t>(c)][2]);
      builder.addPolygon(ids);
      ++facet_index;
    }
    const std::size_t end_line = tokens[i].line;
    ++i;
    std::string end_name;
    while (i < tokens.size() && tokens[i].line == end_line) {
      if (!end_name.empty()) end_name += ' ';
      end_name += tokens[i].text;
      ++i;
    }
    if (!end_name.empty() && end_name != name) {
      checks.soft(file + ":" + std::to_string(end_line) + ": 'endsolid " + end_name + "' does not match 'solid " + name + "'");
    }
  }
  if (facet_index == 0) throw InputError(file + ": ASCII STL holds no facets");
  return {builder.build(), "stl-ascii", std::move(warnings)};
}

LoadedMesh readStl(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string file = path.string();
  const std::string data = readFile(path);
  std::vector<std::string> warnings;
  const StlChecks checks{file, options.strict_stl, warnings};
  if (data.empty()) throw InputError(file + ": file is empty");
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() == 84 + 50 * std::uint64_t{count}) return readBinaryStl(file, data, checks, warnings);
  }
  const std::size_t start = data.find_first_not_of(" \t\r\n");
  const bool looks_ascii = start != std::string::npos && data.compare(start, 5, "solid") == 0 &&
                           std::none_of(data.begin(), data.end(), [](char c) { return c == '\0'; });
  if (looks_ascii) return readAsciiStl(file, data, checks, warnings);
  if (data.size() < 84) {
    throw InputError(file + ": not an STL file: " + std::to_string(data.size()) +
                     " bytes, too short for binary STL (84-byte header) and not ASCII STL ('solid ...')");
  }
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  throw InputError(file + ": binary STL header announces " + std::to_string(count) + " triangles (" +
                   std::to_string(84 + 50 * std::uint64_t{count}) + " bytes) but the file has " +
                   std::to_string(data.size()) + " bytes (" + std::to_string((data.size() - 84) / 50) +
                   " whole triangles)");
}

// ------------------------------------------------------------------------------------- assimp

LoadedMesh readWithAssimp(const std::filesystem::path& path) {
  const std::string file = path.string();
  {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) throw InputError(file + ": no such file");
    if (std::filesystem::file_size(path, error) == 0) throw InputError(file + ": file is empty");
  }
  Assimp::Importer importer;
  // No joining or triangulation by assimp: graspq joins exactly and fan-triangulates itself.
  const aiScene* scene = importer.ReadFile(file, aiProcess_PreTransformVertices);
  if (scene == nullptr) throw InputError(file + ": " + importer.GetErrorString());
  MeshBuilder builder;
  std::size_t skipped = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    std::vector<int> ids(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(file + ": mesh " + std::to_string(m) + " vertex " + std::to_string(v) + " is not finite");
      }
      ids[v] = builder.addVertex(p.x, p.y, p.z);
    }
    std::vector<int> corners;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) {
        ++skipped;
        continue;
      }
      corners.clear();
      for (unsigned k = 0; k < face.mNumIndices; ++k) corners.push_back(ids[face.mIndices[k]]);
      builder.addPolygon(corners);
    }
  }
  std::string extension = lowercase(path.extension().string());
  if (!extension.empty()) extension.erase(0, 1);
  LoadedMesh loaded{builder.build(), "assimp:" + extension, {}};
  loaded.warnings.push_back(file + ": read by assimp, whose Debian build is single precision: coordinates are rounded to float");
  if (skipped > 0) loaded.warnings.push_back(file + ": " + std::to_string(skipped) + " point and line primitives ignored");
  if (builder.polygonCount() == 0) throw InputError(file + ": no polygons found");
  return loaded;
}

}  // namespace

LoadedMesh loadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw InputError(path.string() + ": no such file");
  const std::string extension = lowercase(path.extension().string());
  LoadedMesh loaded = extension == ".off"   ? readOff(path)
                      : extension == ".stl" ? readStl(path, options)
                                            : readWithAssimp(path);
  validateMesh(loaded.mesh, path.string());
  return loaded;
}

}  // namespace graspq
