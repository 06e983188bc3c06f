// STL reader, ASCII and binary. How the two are told apart is in docs/inputs.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "graspq/mesh/mesh_readers.h"
#include "read_common.h"

namespace graspq {
namespace {

using namespace mesh_io;

using Corners = std::array<std::array<double, 3>, 3>;

struct StlChecks {
  const std::string& file;
  bool strict;
  Warnings& warnings;
  /// A soft rule was broken: an error when strict, else a warning (collapsed by kind). `prefix`
  /// starts the message ("f.stl:30: facet 4"), `where` names the place in a collapsed warning.
  void soft(const std::string& kind, const std::string& prefix, const std::string& where,
            const std::string& problem) const {
    if (strict) throw StrictStlError(prefix + ": " + problem + " (lenient STL reading accepts it)");
    warnings.add(kind, where, prefix + ": " + problem);
  }
  /// Coordinates must be finite; a zero stored normal is normal practice (readers compute normals
  /// from the winding), a normal against the winding breaks a soft rule.
  void facet(const std::string& prefix, const std::string& where, const std::array<double, 3>& normal,
             const Corners& corners) const {
    for (std::size_t k = 0; k < 3; ++k) {
      if (!std::isfinite(normal[k])) throw InputError(prefix + ": facet normal is not finite");
      for (const auto& corner : corners) {
        if (!std::isfinite(corner[k])) throw InputError(prefix + ": vertex coordinate is not finite");
      }
    }
    const Eigen::Vector3d n(normal[0], normal[1], normal[2]);
    const Eigen::Vector3d a(corners[0][0], corners[0][1], corners[0][2]);
    const Eigen::Vector3d b(corners[1][0], corners[1][1], corners[1][2]);
    const Eigen::Vector3d c(corners[2][0], corners[2][1], corners[2][2]);
    const Eigen::Vector3d winding = (b - a).cross(c - a);
    if (n.squaredNorm() == 0.0) {
      warnings.add("facets have a zero stored normal; the vertex winding is used", where,
                   prefix + ": facet normal is zero; the vertex winding is used");
    } else if (winding.squaredNorm() > 0.0 && n.dot(winding) < 0.0) {
      soft("facets have a stored normal against the vertex winding (right-hand rule)", prefix, where,
           "facet normal points against the vertex winding (right-hand rule)");
    }
  }
};

void addTriangle(MeshBuilder& builder, const Corners& corners) {
  int ids[3];
  for (std::size_t c = 0; c < 3; ++c) ids[c] = builder.addVertex(corners[c][0], corners[c][1], corners[c][2]);
  builder.addPolygon(ids);
}

std::uint32_t binaryCount(std::string_view data) {
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);  // little endian, as the x86 and ARM hosts graspq runs on
  return count;
}

bool exactBinarySize(std::string_view data) {
  return data.size() >= 84 && data.size() == 84 + 50 * std::uint64_t{binaryCount(data)};
}

LoadedMesh readBinary(const std::string& file, std::string_view data, const StlChecks& checks) {
  const std::uint32_t count = binaryCount(data);
  if (count == 0) throw InputError(file + ": binary STL holds no triangles");
  if (count > kMaxElements) throw InputError(file + ": binary STL has more triangles than graspq supports");
  MeshBuilder builder;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = data.data() + 84 + 50 * static_cast<std::size_t>(t);
    float values[12];
    std::memcpy(values, record, sizeof values);
    const std::array<double, 3> normal{values[0], values[1], values[2]};
    Corners corners{};
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t k = 0; k < 3; ++k) corners[c][k] = values[3 + 3 * c + k];
    }
    const std::string where =
        "triangle " + std::to_string(t) + " (byte " + std::to_string(84 + 50 * std::size_t{t}) + ")";
    checks.facet(file + ": " + where, where, normal, corners);
    addTriangle(builder, corners);
  }
  return {builder.build(), "stl-binary", {}};
}

/// ASCII STL keywords are matched without regard to case ("SOLID", "Facet Normal" occur).
bool keywordIs(std::string_view token, std::string_view keyword) {
  return token.size() == keyword.size() &&
         std::equal(token.begin(), token.end(), keyword.begin(),
                    [](char a, char b) { return (a >= 'A' && a <= 'Z' ? a - 'A' + 'a' : a) == b; });
}

/// Tokens of a text with their line numbers, read one at a time.
class TokenCursor {
 public:
  explicit TokenCursor(std::string_view text) : lines_(text) {}
  bool atEnd() {
    fill();
    return index_ >= tokens_.size();
  }
  std::string_view peek() {
    fill();
    return index_ < tokens_.size() ? tokens_[index_] : std::string_view();
  }
  std::string_view take() {
    std::string_view token = peek();
    ++index_;
    return token;
  }
  std::size_t line() const { return lines_.lineNumber(); }
  /// Whether the next token is on the line of the last one taken.
  bool sameLine() { return index_ < tokens_.size(); }

 private:
  void fill() {
    std::string_view text;
    while (index_ >= tokens_.size() && lines_.next(text)) {
      splitLine(text, 0, tokens_);
      index_ = 0;
    }
  }
  LineCursor lines_;
  std::vector<std::string_view> tokens_;
  std::size_t index_ = 0;
};

LoadedMesh readAscii(const std::string& file, std::string_view data, const StlChecks& checks) {
  TokenCursor tokens(data);
  auto at = [&]() { return file + ":" + std::to_string(tokens.line()); };
  auto expect = [&](std::string_view keyword, const std::string& context) {
    if (tokens.atEnd()) throw InputError(file + ": file ends " + context + ", before '" + std::string(keyword) + "'");
    const std::string_view token = tokens.take();
    if (!keywordIs(token, keyword)) {
      throw InputError(at() + ": expected '" + std::string(keyword) + "' " + context + ", found " + quote(token));
    }
  };
  auto numbers = [&](const std::string& what, std::array<double, 3>& out) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (tokens.atEnd()) throw InputError(file + ": file ends inside " + what);
      const std::string_view token = tokens.take();
      if (!parseDouble(token, out[k])) throw InputError(at() + ": " + what + " needs 3 numbers, found " + quote(token));
    }
  };
  auto restOfLine = [&]() {
    std::string text;
    while (tokens.sameLine()) {
      if (!text.empty()) text += ' ';  // (not `"" or " " + string`: GCC 12 warns -Wrestrict on it)
      text += tokens.take();
    }
    return text;
  };
  MeshBuilder builder;
  std::size_t facet_index = 0;
  while (!tokens.atEnd()) {
    expect("solid", "at the start of a solid");
    const std::string name = restOfLine();
    while (true) {
      if (tokens.atEnd()) throw InputError(file + ": file ends before 'endsolid' (truncated?)");
      if (keywordIs(tokens.peek(), "endsolid")) break;
      const std::string line = std::to_string(tokens.line());
      const std::string where = "facet " + std::to_string(facet_index + 1) + " at line " + line;
      const std::string where_line = file + ":" + line + ": facet " + std::to_string(facet_index + 1);
      expect("facet", "to open a facet or 'endsolid' to close the solid");
      expect("normal", "after 'facet'");
      std::array<double, 3> normal{};
      numbers("'facet normal'", normal);
      expect("outer", "after the facet normal");
      expect("loop", "after 'outer'");
      Corners corners{};
      for (std::size_t c = 0; c < 3; ++c) {
        if (!tokens.atEnd() && keywordIs(tokens.peek(), "endloop")) {
          throw InputError(where_line + " has only " + std::to_string(c) + " vertices; STL facets are triangles");
        }
        expect("vertex", "in the facet's loop");
        numbers("'vertex'", corners[c]);
      }
      if (!tokens.atEnd() && keywordIs(tokens.peek(), "vertex")) {
        throw InputError(where_line + " has more than 3 vertices; STL facets are triangles");
      }
      expect("endloop", "after the third vertex");
      expect("endfacet", "after 'endloop'");
      checks.facet(where_line, where, normal, corners);
      addTriangle(builder, corners);
      ++facet_index;
      if (facet_index > kMaxElements) throw InputError(at() + ": more facets than graspq supports");
    }
    tokens.take();
    const std::size_t end_line = tokens.line();
    const std::string end_name = restOfLine();
    if (!end_name.empty() && end_name != name) {
      checks.soft("'endsolid' names that do not match their 'solid'", file + ":" + std::to_string(end_line),
                  "line " + std::to_string(end_line), "'endsolid " + end_name + "' does not match 'solid " + name + "'");
    }
  }
  if (facet_index == 0) throw InputError(file + ": ASCII STL holds no facets");
  return {builder.build(), "stl-ascii", {}};
}

/// Text a binary STL practically never is: no NUL and no other control byte but whitespace.
bool isText(std::string_view data) {
  return std::none_of(data.begin(), data.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 && u != '\n' && u != '\r' && u != '\t' && u != '\f' && u != '\v';
  });
}

bool startsWithSolid(std::string_view data) {
  const std::size_t start = data.find_first_not_of(" \t\r\n");
  return start != std::string_view::npos && data.size() - start >= 5 && keywordIs(data.substr(start, 5), "solid");
}

}  // namespace

LoadedMesh readStlData(std::string_view data, const std::string& file, const MeshLoadOptions& options) {
  if (data.empty()) throw InputError(file + ": file is empty");
  Warnings warnings(file);
  const StlChecks checks{file, options.strict_stl, warnings};
  const bool text = isText(data);
  const bool solid = startsWithSolid(data);
  LoadedMesh loaded;
  if (exactBinarySize(data)) {
    // Binary by its size, whatever its first bytes (CAD exporters write "solid ..." headers). Only
    // a file that is also ASCII STL text is ambiguous.
    bool ascii = false;
    if (text && solid) {
      try {
        Warnings ascii_warnings(file);
        loaded = readAscii(file, data, StlChecks{file, options.strict_stl, ascii_warnings});
        loaded.warnings = ascii_warnings.lines();
        ascii = true;
      } catch (const InputError&) {
      }
    }
    if (ascii) {
      if (options.strict_stl) {
        throw StrictStlError(file + ": ambiguous STL: it is valid ASCII STL and its size is that of a binary STL of " +
                             std::to_string(binaryCount(data)) + " triangles (lenient STL reading reads it as ASCII)");
      }
      loaded.warnings.insert(loaded.warnings.begin(),
                             file + ": ambiguous STL (valid ASCII, and the size of a binary STL): read as ASCII");
      return loaded;
    }
    loaded = readBinary(file, data, checks);
  } else if (solid && text) {
    loaded = readAscii(file, data, checks);
  } else if (data.size() < 84) {
    throw InputError(file + ": not an STL file: " + std::to_string(data.size()) +
                     " bytes, too short for binary STL (84-byte header) and not ASCII STL ('solid ...')");
  } else {
    const std::uint32_t count = binaryCount(data);
    throw InputError(file + ": binary STL header announces " + std::to_string(count) + " triangles (" +
                     std::to_string(84 + 50 * std::uint64_t{count}) + " bytes) but the file has " +
                     std::to_string(data.size()) + " bytes (" + std::to_string((data.size() - 84) / 50) +
                     " whole triangles" + (solid ? "; it starts with 'solid' but is not ASCII text)" : ")"));
  }
  for (std::string& line : warnings.lines()) loaded.warnings.push_back(std::move(line));
  return loaded;
}

}  // namespace graspq
