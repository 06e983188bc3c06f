// PLY reader: ASCII and binary (both byte orders), any scalar types, any property order.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "graspq/mesh/mesh_readers.h"
#include "read_common.h"

namespace graspq {
namespace {

using namespace mesh_io;

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

bool typeOf(std::string_view name, Type& type) {
  static constexpr std::pair<std::string_view, Type> kNames[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},      {"uchar", Type::kUInt8},    {"uint8", Type::kUInt8},
      {"short", Type::kInt16},   {"int16", Type::kInt16},    {"ushort", Type::kUInt16},  {"uint16", Type::kUInt16},
      {"int", Type::kInt32},     {"int32", Type::kInt32},    {"uint", Type::kUInt32},    {"uint32", Type::kUInt32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64}, {"float64", Type::kFloat64}};
  for (const auto& [text, value] : kNames) {
    if (name == text) {
      type = value;
      return true;
    }
  }
  return false;
}

std::size_t sizeOf(Type type) {
  switch (type) {
    case Type::kInt8:
    case Type::kUInt8: return 1;
    case Type::kInt16:
    case Type::kUInt16: return 2;
    case Type::kInt32:
    case Type::kUInt32:
    case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 8;
}

bool isInteger(Type type) { return type != Type::kFloat32 && type != Type::kFloat64; }

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::kUInt8;  // lists only
  Type type = Type::kFloat32;      // the value (or list item) type
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::size_t header_line = 0;
};

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

/// Where in the body a value is read, for messages.
struct Place {
  const std::string* element;
  std::uint64_t index;
};

/// ASCII body: whitespace-separated tokens over any number of lines.
class AsciiSource {
 public:
  AsciiSource(const std::string& file, std::string_view body, std::size_t first_line)
      : file_(file), lines_(body), line_offset_(first_line) {}
  /// "f.ply:12: face 3", the line of the next value.
  std::string at(const Place& place) {
    fill();
    return file_ + ":" + std::to_string(line()) + ": " + *place.element + " " + std::to_string(place.index);
  }
  /// The next value, read as `type` (integers exactly, in their type's range).
  double read(Type type, const Place& place, const std::string& property) {
    fill();
    if (index_ >= tokens_.size()) {
      throw InputError(file_ + ": file ends inside " + *place.element + " " + std::to_string(place.index) +
                       " (property " + property + ")");
    }
    const std::string_view token = tokens_[index_++];
    if (isInteger(type)) {
      long long value = 0;
      if (!parseInt(token, value)) {
        throw InputError(at(place) + ": property " + property + ": " + quote(token) + " is not an integer");
      }
      if (!inRange(type, value)) {
        throw InputError(at(place) + ": property " + property + ": " + std::to_string(value) +
                         " is out of the range of its type");
      }
      return static_cast<double>(value);
    }
    double value = 0.0;
    if (!parseDouble(token, value)) throw InputError(at(place) + ": property " + property + ": " + quote(token) + " is not a number");
    return value;
  }
  /// Upper bound on the values left (each takes at least one character and a separator).
  std::uint64_t valuesLeft() const { return (lines_.remaining() + 1) / 2 + (tokens_.size() - index_); }
  bool trailing() {
    fill();
    return index_ < tokens_.size();
  }
  std::string trailingWhere() const { return file_ + ":" + std::to_string(line()); }

 private:
  static bool inRange(Type type, long long v) {
    switch (type) {
      case Type::kInt8: return v >= -128 && v <= 127;
      case Type::kUInt8: return v >= 0 && v <= 255;
      case Type::kInt16: return v >= -32768 && v <= 32767;
      case Type::kUInt16: return v >= 0 && v <= 65535;
      case Type::kInt32: return v >= -2147483648LL && v <= 2147483647LL;
      case Type::kUInt32: return v >= 0 && v <= 4294967295LL;
      default: return true;
    }
  }
  std::size_t line() const { return line_offset_ + lines_.lineNumber(); }
  void fill() {
    std::string_view text;
    while (index_ >= tokens_.size() && lines_.next(text)) {
      splitLine(text, 0, tokens_);
      index_ = 0;
    }
  }
  const std::string& file_;
  LineCursor lines_;
  std::size_t line_offset_;
  std::vector<std::string_view> tokens_;
  std::size_t index_ = 0;
};

/// Binary body, either byte order.
class BinarySource {
 public:
  BinarySource(const std::string& file, std::string_view data, std::size_t start, bool big_endian)
      : file_(file), data_(data), position_(start), swap_(big_endian != (std::endian::native == std::endian::big)) {}
  std::string at(const Place& place) const {
    return file_ + ": " + *place.element + " " + std::to_string(place.index) + " (byte " + std::to_string(position_) + ")";
  }
  double read(Type type, const Place& place, const std::string& property) {
    const std::size_t size = sizeOf(type);
    if (data_.size() - position_ < size) {
      throw InputError(file_ + ": file ends inside " + *place.element + " " + std::to_string(place.index) +
                       " (property " + property + ", byte " + std::to_string(position_) + ")");
    }
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + position_, size);
    position_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    switch (type) {
      case Type::kInt8: return static_cast<double>(static_cast<std::int8_t>(bytes[0]));
      case Type::kUInt8: return static_cast<double>(bytes[0]);
      case Type::kInt16: return static_cast<double>(load<std::int16_t>(bytes));
      case Type::kUInt16: return static_cast<double>(load<std::uint16_t>(bytes));
      case Type::kInt32: return static_cast<double>(load<std::int32_t>(bytes));
      case Type::kUInt32: return static_cast<double>(load<std::uint32_t>(bytes));
      case Type::kFloat32: return static_cast<double>(load<float>(bytes));
      case Type::kFloat64: return load<double>(bytes);
    }
    return 0.0;
  }
  std::uint64_t bytesLeft() const { return data_.size() - position_; }
  bool trailing() const { return position_ < data_.size(); }
  std::string trailingWhere() const { return file_ + ": byte " + std::to_string(position_); }

 private:
  template <typename T>
  static T load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof value);
    return value;
  }
  const std::string& file_;
  std::string_view data_;
  std::size_t position_;
  bool swap_;
};

/// What the body reader collects.
struct Collected {
  MeshBuilder builder;
  std::vector<int> vertex_ids;
  bool have_vertices = false;
  std::vector<long long> corners;  // PLY vertex indices, checked once every element is read
  struct Polygon {
    std::size_t first_corner;
    std::string where;  // "f.ply:12: face 3" or "f.ply: face 3 (byte 120)"
  };
  std::vector<Polygon> polygons;
};

/// Reads a list's count and checks it against what the file can still hold.
template <typename Source>
std::uint64_t readCount(Source& source, const Property& property, const Place& place, std::uint64_t capacity) {
  const std::string where = source.at(place);
  const double count = source.read(property.count_type, place, property.name + " (list count)");
  if (count < 0 || count != std::floor(count)) {
    throw InputError(where + ": property " + property.name + ": list count " + std::to_string(count) +
                     " is not a count");
  }
  if (count > static_cast<double>(capacity)) {
    throw InputError(where + ": property " + property.name + ": list of " +
                     std::to_string(static_cast<std::uint64_t>(count)) + " items, more than the rest of the file holds");
  }
  return static_cast<std::uint64_t>(count);
}

template <typename Source>
std::uint64_t capacityFor(const Source& source, Type type) {
  if constexpr (std::is_same_v<Source, BinarySource>) {
    return source.bytesLeft() / sizeOf(type);
  } else {
    (void)type;
    return source.valuesLeft();
  }
}

template <typename Source>
void readElement(Source& source, const Element& element, Collected& out) {
  const bool is_vertex = element.name == "vertex";
  const bool is_face = element.name == "face" || element.name == "tristrips";
  int x = -1, y = -1, z = -1, indices = -1;
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    if (is_vertex && !property.list) {
      if (property.name == "x") x = static_cast<int>(p);
      if (property.name == "y") y = static_cast<int>(p);
      if (property.name == "z") z = static_cast<int>(p);
    }
    if (is_face && property.list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
      indices = static_cast<int>(p);
    }
  }
  if (element.properties.empty()) return;  // nothing to read, whatever the count
  std::vector<double> strip;
  for (std::uint64_t e = 0; e < element.count; ++e) {
    const Place place{&element.name, e};
    double xyz[3] = {0, 0, 0};
    const std::string where = source.at(place);
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const Property& property = element.properties[p];
      if (!property.list) {
        const double value = source.read(property.type, place, property.name);
        if (static_cast<int>(p) == x) xyz[0] = value;
        if (static_cast<int>(p) == y) xyz[1] = value;
        if (static_cast<int>(p) == z) xyz[2] = value;
        continue;
      }
      const std::uint64_t count = readCount(source, property, place, capacityFor(source, property.type));
      if (static_cast<int>(p) != indices) {
        for (std::uint64_t k = 0; k < count; ++k) source.read(property.type, place, property.name);
        continue;
      }
      auto index = [&]() {
        const double value = source.read(property.type, place, property.name);
        if (value != std::floor(value)) {
          throw InputError(where + ": vertex index " + std::to_string(value) + " is not an integer");
        }
        return value;
      };
      if (element.name == "face") {
        if (count < 3) {
          throw InputError(where + " has " + std::to_string(count) + " corners; a face needs at least 3");
        }
        out.polygons.push_back({out.corners.size(), where});
        for (std::uint64_t k = 0; k < count; ++k) {
          const double value = index();
          out.corners.push_back(static_cast<long long>(std::clamp(value, -9e18, 9e18)));  // range checked at the end
        }
      } else {  // tristrips: -1 restarts a strip; the winding alternates
        strip.clear();
        for (std::uint64_t k = 0; k < count; ++k) {
          const double value = index();
          if (value == -1.0) {
            strip.clear();
            continue;
          }
          strip.push_back(value);
          const std::size_t n = strip.size();
          if (n < 3) continue;
          double a = strip[n - 3], b = strip[n - 2];
          const double c = strip[n - 1];
          if (n % 2 == 0) std::swap(a, b);
          if (a == b || b == c || a == c) continue;  // a degenerate joint of the strip
          out.polygons.push_back({out.corners.size(), where});
          for (double v : {a, b, c}) out.corners.push_back(static_cast<long long>(std::clamp(v, -9e18, 9e18)));
        }
      }
    }
    if (is_vertex) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(xyz[k])) {
          throw InputError(where + ": coordinate " + "xyz"[k] + std::string(" is not finite"));
        }
      }
      out.vertex_ids.push_back(out.builder.addVertex(xyz[0], xyz[1], xyz[2]));
    }
  }
}

}  // namespace

LoadedMesh readPlyData(std::string_view data, const std::string& file) {
  if (data.empty()) throw InputError(file + ": file is empty");
  LineCursor header(data);
  std::string_view text;
  std::vector<std::string_view> tokens;
  auto at = [&]() { return file + ":" + std::to_string(header.lineNumber()); };
  if (!header.next(text) || (text != "ply" && text != "ply\r")) {
    throw InputError(file + ":1: not a PLY file: the first line is not 'ply'");
  }
  Format format = Format::kAscii;
  bool have_format = false;
  std::vector<Element> elements;
  bool ended = false;
  while (!ended && header.next(text)) {
    splitLine(text, 0, tokens);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (tokens.size() != 1) throw InputError(at() + ": unexpected text after 'end_header'");
      ended = true;
    } else if (keyword == "format") {
      if (have_format) throw InputError(at() + ": a second 'format' line");
      if (tokens.size() != 3 || tokens[2] != "1.0") {
        throw InputError(at() + ": expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      }
      if (tokens[1] == "ascii") {
        format = Format::kAscii;
      } else if (tokens[1] == "binary_little_endian") {
        format = Format::kBinaryLittle;
      } else if (tokens[1] == "binary_big_endian") {
        format = Format::kBinaryBig;
      } else {
        throw InputError(at() + ": unknown PLY format " + quote(tokens[1]));
      }
      have_format = true;
    } else if (keyword == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parseInt(tokens[2], count) || count < 0) {
        throw InputError(at() + ": expected 'element <name> <count>'");
      }
      for (const Element& e : elements) {
        if (e.name == tokens[1]) throw InputError(at() + ": element " + quote(tokens[1]) + " is declared twice");
      }
      elements.push_back({std::string(tokens[1]), static_cast<std::uint64_t>(count), {}, header.lineNumber()});
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(at() + ": 'property' before any 'element'");
      Property property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        property.list = true;
        if (!typeOf(tokens[2], property.count_type) || !isInteger(property.count_type)) {
          throw InputError(at() + ": list count type " + quote(tokens[2]) + " is not an integer type");
        }
        if (!typeOf(tokens[3], property.type)) throw InputError(at() + ": unknown property type " + quote(tokens[3]));
        property.name = tokens[4];
      } else if (tokens.size() == 3) {
        if (!typeOf(tokens[1], property.type)) throw InputError(at() + ": unknown property type " + quote(tokens[1]));
        property.name = tokens[2];
      } else {
        throw InputError(at() + ": expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      for (const Property& p : elements.back().properties) {
        if (p.name == property.name) throw InputError(at() + ": property " + quote(property.name) + " is declared twice");
      }
      elements.back().properties.push_back(std::move(property));
    } else {
      throw InputError(at() + ": unknown header line " + quote(text) + " (misspelt 'end_header'?)");
    }
  }
  if (!ended) throw InputError(file + ": the header has no 'end_header' line");
  if (!have_format) throw InputError(file + ": the header has no 'format' line");
  const Element* vertex = nullptr;
  const Element* faces = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face" || (e.name == "tristrips" && faces == nullptr)) faces = &e;
  }
  if (vertex == nullptr) throw InputError(file + ": no 'vertex' element in the header");
  for (const char* name : {"x", "y", "z"}) {
    if (std::none_of(vertex->properties.begin(), vertex->properties.end(),
                     [&](const Property& p) { return p.name == name && !p.list; })) {
      throw InputError(file + ":" + std::to_string(vertex->header_line) + ": element vertex has no scalar property '" +
                       name + "'");
    }
  }
  if (faces == nullptr) throw InputError(file + ": no 'face' element in the header: PLY point clouds are not meshes");
  for (const Element& e : elements) {
    if (e.name != "face" && e.name != "tristrips") continue;
    if (std::none_of(e.properties.begin(), e.properties.end(), [](const Property& p) {
          return p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
        })) {
      throw InputError(file + ":" + std::to_string(e.header_line) + ": element " + e.name +
                       " has no list property 'vertex_indices'");
    }
  }
  // Every element takes at least this much of the body: its counts cannot exceed what is left.
  const std::uint64_t body = data.size() - header.position();
  for (const Element& e : elements) {
    std::uint64_t least = 0;  // bytes (binary) or values (ASCII) per element
    for (const Property& p : e.properties) least += format == Format::kAscii ? 1 : sizeOf(p.list ? p.count_type : p.type);
    if (format == Format::kAscii) least *= 2;  // a character and a separator each, the last one's optional
    std::uint64_t needed = 0;
    if (least > 0 && (!multiply(e.count, least, needed) || needed > body + 1)) {
      throw InputError(file + ":" + std::to_string(e.header_line) + ": element " + e.name + " announces " +
                       std::to_string(e.count) + " entries but the body has only " + std::to_string(body) + " bytes");
    }
  }
  if (vertex->count > kMaxElements) throw InputError(file + ": more vertices than graspq supports (2^31 - 1)");
  Collected collected;
  std::vector<std::string> warnings;
  auto trailing = [&](auto& source) {
    for (const Element& e : elements) readElement(source, e, collected);
    if (source.trailing()) warnings.push_back(source.trailingWhere() + ": data after the last announced element ignored");
  };
  if (format == Format::kAscii) {
    AsciiSource source(file, data.substr(header.position()), header.lineNumber());
    trailing(source);
  } else {
    BinarySource source(file, data, header.position(), format == Format::kBinaryBig);
    trailing(source);
  }
  const auto vertex_count = static_cast<long long>(collected.vertex_ids.size());
  std::vector<int> polygon;
  for (std::size_t f = 0; f < collected.polygons.size(); ++f) {
    const std::size_t end = f + 1 < collected.polygons.size() ? collected.polygons[f + 1].first_corner : collected.corners.size();
    polygon.clear();
    for (std::size_t c = collected.polygons[f].first_corner; c < end; ++c) {
      const long long index = collected.corners[c];
      if (index < 0 || index >= vertex_count) {
        throw InputError(collected.polygons[f].where + ": vertex index " + std::to_string(index) + " out of range [0, " +
                         std::to_string(vertex_count) + ")");
      }
      polygon.push_back(collected.vertex_ids[static_cast<std::size_t>(index)]);
    }
    collected.builder.addPolygon(polygon);
  }
  if (collected.polygons.empty()) throw InputError(file + ": no faces");
  return {collected.builder.build(), format == Format::kAscii ? "ply-ascii" : "ply-binary", std::move(warnings)};
}

}  // namespace graspq
