#include "graspq/grasp/grasp_file.h"

#include <algorithm>
#include <cstdio>
#include <array>
#include <limits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>
#include <simdjson.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "graspq/input_file.h"
#include "graspq/mesh/closest_point.h"
#include "../common.h"

namespace graspq {

using detail::vectorText;

namespace {

// Bounds on the numbers of a grasp line (docs/inputs.md): beyond them the wrench arithmetic loses
// every digit (a position of 1e20 times a force of 1) or overflows.
constexpr double kMaxCoordinate = 1e9;  // |x|, |y|, |z| of a position or normal

/// `text` with every byte that is not part of valid UTF-8, and every control character, written
/// as \xNN: messages and ids end up in JSON records, which must be valid UTF-8.
std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  auto escape = [&](unsigned char c) {
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  };
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) {
        escape(c);
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // The length of a well-formed sequence starting with c (RFC 3629: no overlongs, no
    // surrogates, nothing above U+10FFFF), or 0.
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) low = 0xa0;
      if (c == 0xed) high = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) low = 0x90;
      if (c == 0xf4) high = 0x8f;
    }
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = k == 1 ? next >= low && next <= high : next >= 0x80 && next <= 0xbf;
    }
    if (valid) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      escape(c);
      ++i;
    }
  }
  return out;
}

/// The number of a JSON value, as the grasp line wrote it (valid UTF-8).
std::string shown(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Eigen::Vector3d readVector3(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(where + ": missing \"" + key + "\"");
  if (!it->is_array() || it->size() != 3) throw InputError(where + ": \"" + key + "\" must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& value = (*it)[static_cast<std::size_t>(k)];
    if (!value.is_number()) throw InputError(where + ": \"" + key + "\" must be an array of 3 numbers");
    v[k] = value.get<double>();
    if (!std::isfinite(v[k])) throw InputError(where + ": \"" + key + "\" is not finite");
    if (std::abs(v[k]) > kMaxCoordinate) {
      throw InputError(where + ": \"" + key + "\" has a coordinate " + shown(value) + " beyond +-1e9");
    }
  }
  return v;
}

// The keys a grasp line may set, those of a contact, and the keys graspq's own records add (eval,
// plan), which a grasp line read back may carry and which are ignored without a word.
constexpr std::array<std::string_view, 7> kGraspKeys{"id", "contacts", "friction", "cone_edges", "contact_model",
                                                     "torsional_friction", "jaw"};
constexpr std::array<std::string_view, 4> kJawKeys{"center", "axis", "width", "approach"};
constexpr std::array<std::string_view, 3> kContactKeys{"position", "normal", "contact_model"};
constexpr std::array<std::string_view, 22> kRecordKeys{
    "force_closure", "q1",       "qows",     "qellipsoid", "qtws",           "msv",           "isotropy",
    "resistance",    "volume",   "method",   "status",     "message",        "time_us",       "facets_built",
    "full_hull_facets", "ows_model", "contact_models", "snapped", "warnings", "rank", "candidate", "jaw_contacts"};

std::size_t levenshtein(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// A warning for every key of `object` outside `known` and `also_known`.
void warnUnknownKeys(const nlohmann::json& object, std::span<const std::string_view> known,
                     std::span<const std::string_view> also_known, const std::string& where,
                     std::vector<std::string>& warnings) {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (std::find(known.begin(), known.end(), key) != known.end() ||
        std::find(also_known.begin(), also_known.end(), key) != also_known.end()) {
      continue;
    }
    std::string warning = where + ": unknown key \"" + printable(key) + "\" ignored";
    if (const std::string suggestion = closestKey(key, known); !suggestion.empty()) {
      warning += " (did you mean \"" + suggestion + "\"?)";
    }
    warnings.push_back(std::move(warning));
  }
}

ContactModel readContactModel(const nlohmann::json& value, const std::string& where) {
  if (!value.is_string()) throw InputError(where + ": \"contact_model\" must be a string (hard, soft or frictionless)");
  try {
    return parseContactModel(value.get<std::string>());
  } catch (const InputError& e) {
    throw InputError(printable(where + ": " + e.what()));
  }
}

JawSpec readJaw(const nlohmann::json& value, const std::string& at, const std::string& where,
                std::vector<std::string>& warnings) {
  const std::string jaw_where = at + ": jaw";
  if (!value.is_object()) {
    throw InputError(jaw_where + ": must be an object with \"center\", \"axis\", \"width\" and \"approach\"");
  }
  warnUnknownKeys(value, kJawKeys, {}, where + ": jaw", warnings);
  JawSpec jaw;
  jaw.center = readVector3(value, "center", jaw_where);
  jaw.axis = readVector3(value, "axis", jaw_where);
  const auto width = value.find("width");
  if (width == value.end()) throw InputError(jaw_where + ": missing \"width\"");
  if (!width->is_number()) throw InputError(jaw_where + ": \"width\" must be a number");
  jaw.width = width->get<double>();
  jaw.approach = readVector3(value, "approach", jaw_where);
  validateJaw(jaw, jaw_where, &warnings);
  return jaw;
}

}  // namespace

void validateJaw(JawSpec& jaw, const std::string& where, std::vector<std::string>* warnings) {
  if (!jaw.center.allFinite()) throw InputError(where + ": \"center\" is not finite");
  if (jaw.center.cwiseAbs().maxCoeff() > kMaxCoordinate) throw InputError(where + ": \"center\" has a coordinate beyond +-1e9");
  if (!(std::isfinite(jaw.width) && jaw.width > 0.0 && jaw.width <= kMaxCoordinate)) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.6g", jaw.width);
    throw InputError(where + ": \"width\" must be in (0, 1e9], got " + buffer);
  }
  const auto unit = [&](Eigen::Vector3d& v, const char* key) {
    if (!v.allFinite()) throw InputError(where + ": \"" + key + "\" is not finite");
    const double length = v.norm();
    if (!(length > 0.0)) throw InputError(where + ": \"" + key + "\" has zero length");
    if (std::abs(length - 1.0) > 1e-12) v /= length;
  };
  unit(jaw.axis, "axis");
  unit(jaw.approach, "approach");
  const double cosine = jaw.axis.dot(jaw.approach);
  // sin(1 degree)
  if (jaw.axis.cross(jaw.approach).norm() < 0.0174524064372835) {
    throw InputError(where + ": \"approach\" " + vectorText(jaw.approach) + " is parallel to the \"axis\" " +
                     vectorText(jaw.axis) + " (within 1 degree): it must be orthogonal to it");
  }
  if (std::abs(cosine) > 1e-9) {
    jaw.approach = (jaw.approach - cosine * jaw.axis).normalized();
    if (warnings != nullptr) {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.3g", 90.0 - std::acos(std::min(1.0, std::abs(cosine))) * 57.29577951308232);
      warnings->push_back(where + ": \"approach\" is " + buffer +
                          " degrees off orthogonal to the axis: its component along the axis was removed, giving " +
                          vectorText(jaw.approach));
    }
  }
}

std::string closestKey(std::string_view key, std::span<const std::string_view> known) {
  // A key far longer than every known one is no typo of them (and is not worth the quadratic cost).
  if (key.size() > 64) return {};
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view candidate : known) {
    const std::size_t limit = std::max<std::size_t>(1, std::min<std::size_t>(2, candidate.size() / 2));
    const std::size_t distance = levenshtein(key, candidate);
    if (distance <= limit && distance < best_distance) {
      best = std::string(candidate);
      best_distance = distance;
    }
  }
  return best;
}

GraspSpec parseGrasp(const nlohmann::json& object, const std::string& where, const std::string& default_id) {
  if (!object.is_object()) throw InputError(where + ": a grasp must be a JSON object");
  GraspSpec grasp;
  grasp.id = printable(default_id);
  if (const auto id = object.find("id"); id != object.end()) {
    if (id->is_string()) {
      grasp.id = printable(id->get<std::string>());
    } else if (id->is_number_integer()) {
      grasp.id = shown(*id);
    } else {
      throw InputError(where + ": \"id\" must be a string or an integer");
    }
  }
  const std::string at = where + ": grasp " + grasp.id;
  warnUnknownKeys(object, kGraspKeys, kRecordKeys, where, grasp.warnings);
  const auto contacts = object.find("contacts");
  const auto jaw = object.find("jaw");
  if (jaw != object.end() && contacts != object.end()) {
    throw InputError(at + ": give either \"contacts\" or \"jaw\", not both (a jaw grasp's contacts are found by "
                     "closing the jaws)");
  }
  if (jaw != object.end()) {
    grasp.jaw = readJaw(*jaw, at, where, grasp.warnings);
  } else if (contacts == object.end() || !contacts->is_array()) {
    throw InputError(at + ": missing \"contacts\" array (or a \"jaw\")");
  } else if (contacts->empty()) {
    throw InputError(at + ": a grasp needs at least 1 contact");
  }
  for (std::size_t i = 0; !grasp.jaw && i < contacts->size(); ++i) {
    const nlohmann::json& c = (*contacts)[i];
    const std::string contact_where = at + ": contact " + std::to_string(i);
    if (!c.is_object()) throw InputError(contact_where + ": must be an object with \"position\" and \"normal\"");
    warnUnknownKeys(c, kContactKeys, {}, where + ": contact " + std::to_string(i), grasp.warnings);
    if (!c.contains("normal")) {  // to be snapped to the surface: the position must still be valid
      grasp.contacts.push_back({readVector3(c, "position", contact_where), Eigen::Vector3d::Zero()});
      if (const auto m = c.find("contact_model"); m != c.end()) {
        grasp.contacts.back().model = readContactModel(*m, contact_where);
      }
      grasp.contacts_without_normal.push_back(i);
      continue;
    }
    Contact contact{readVector3(c, "position", contact_where), readVector3(c, "normal", contact_where)};
    if (const auto m = c.find("contact_model"); m != c.end()) contact.model = readContactModel(*m, contact_where);
    validateContact(contact, contact_where);
    grasp.contacts.push_back(contact);
  }
  if (const auto m = object.find("contact_model"); m != object.end()) grasp.contact_model = readContactModel(*m, at);
  if (const auto mu = object.find("friction"); mu != object.end()) {
    if (!mu->is_number()) throw InputError(at + ": \"friction\" must be a number");
    grasp.friction = mu->get<double>();
    // 0 only for a frictionless grasp (its contacts transmit no friction); a hard or soft contact
    // of it is refused when the grasp is evaluated (validateContactFriction).
    const bool frictionless = grasp.contact_model == ContactModel::kFrictionless;
    if (!((*grasp.friction > 0.0 || (frictionless && *grasp.friction == 0.0)) && *grasp.friction <= kMaxFriction)) {
      throw InputError(at + ": \"friction\" must be in (0, 1e6]" + (frictionless ? " or 0" : "") + ", got " + shown(*mu));
    }
  }
  if (const auto g = object.find("torsional_friction"); g != object.end()) {
    if (!g->is_number()) throw InputError(at + ": \"torsional_friction\" must be a number");
    grasp.torsional_friction = g->get<double>();
    if (!(*grasp.torsional_friction >= 0.0 && *grasp.torsional_friction <= kMaxCoordinate)) {
      throw InputError(at + ": \"torsional_friction\" must be in [0, 1e9], got " + shown(*g));
    }
  }
  if (const auto d = object.find("cone_edges"); d != object.end()) {
    if (!d->is_number_integer()) throw InputError(at + ": \"cone_edges\" must be an integer");
    // (nlohmann keeps a non-negative integer unsigned, which get<long long> would wrap)
    const bool in_range = d->is_number_unsigned() ? d->get<unsigned long long>() >= kMinConeEdges && d->get<unsigned long long>() <= kMaxConeEdges
                                                  : d->get<long long>() >= kMinConeEdges && d->get<long long>() <= kMaxConeEdges;
    if (!in_range) throw InputError(at + ": \"cone_edges\" must be in [3, 4096], got " + shown(*d));
    const long long edges = d->get<long long>();
    grasp.cone_edges = static_cast<int>(edges);
  }
  return grasp;
}

namespace {

/// One grasp of a file: its JSON text or value, number (line, or element of an array) and place.
GraspLine readGraspValue(const std::function<nlohmann::json()>& parse, std::size_t number, const std::string& where) {
  GraspLine line;
  line.line = number;
  line.id = "line " + std::to_string(number);
  try {
    const nlohmann::json object = parse();
    if (object.is_object()) {
      if (const auto id = object.find("id"); id != object.end() && (id->is_string() || id->is_number_integer())) {
        line.id = id->is_string() ? printable(id->get<std::string>()) : shown(*id);
      }
    }
    line.grasp = parseGrasp(object, where, line.id);
  } catch (const nlohmann::json::exception& e) {  // parse errors (invalid UTF-8 too) and number overflow
    line.error = printable(where + ": not valid JSON: " + e.what());
  } catch (const InputError& e) {
    line.error = printable(e.what());
  } catch (const std::exception& e) {  // std::bad_alloc of a line too large for memory, and the like
    line.error = printable(where + ": cannot read the line: " + e.what());
  }
  return line;
}

/// `element` as the value nlohmann-json's own parser makes of its text: the same types (an integer
/// without a minus sign is unsigned), keys (of repeated keys the last one stays) and bits. Only the
/// integer "-0" differs (nlohmann-json's signed 0): parseJsonLineFast looks for it in the text.
nlohmann::json fromSimdjson(simdjson::dom::element element) {
  using Type = simdjson::dom::element_type;
  switch (element.type()) {
    case Type::OBJECT: {
      nlohmann::json object = nlohmann::json::object();
      const simdjson::dom::object fields = element.get_object().value_unsafe();  // a copy: the result is a temporary
      for (const simdjson::dom::key_value_pair field : fields) object[std::string(field.key)] = fromSimdjson(field.value);
      return object;
    }
    case Type::ARRAY: {
      nlohmann::json array = nlohmann::json::array();
      const simdjson::dom::array items = element.get_array().value_unsafe();
      for (const simdjson::dom::element item : items) array.push_back(fromSimdjson(item));
      return array;
    }
    case Type::STRING: return std::string(element.get_string().value_unsafe());
    case Type::INT64: {
      const std::int64_t value = element.get_int64().value_unsafe();
      if (value >= 0) return static_cast<std::uint64_t>(value);
      return value;
    }
    case Type::UINT64: return element.get_uint64().value_unsafe();
    case Type::DOUBLE: return element.get_double().value_unsafe();
    case Type::BOOL: return element.get_bool().value_unsafe();
    case Type::NULL_VALUE: return nullptr;
  }
  return nullptr;
}

}  // namespace

std::optional<nlohmann::json> parseJsonLineFast(const std::string& line) {
  // The integer "-0" is nlohmann-json's signed 0 and simdjson's int64 0, which fromSimdjson makes
  // unsigned as it does every non-negative integer: a line with one is left to nlohmann-json. In
  // valid JSON a number never follows a letter or a digit, and "-0" followed by a digit, '.', 'e'
  // or 'E' is another number; any other "-0" (in a string: "x -0") only costs the fast path.
  const auto alphanumeric = [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  for (std::size_t at = line.find("-0"); at != std::string::npos; at = line.find("-0", at + 2)) {
    const char next = at + 2 < line.size() ? line[at + 2] : ' ';
    if (next == '.' || next == 'e' || next == 'E' || (next >= '0' && next <= '9')) continue;
    if (at == 0 || !alphanumeric(line[at - 1])) return std::nullopt;
  }
  thread_local simdjson::dom::parser parser;  // keeps its buffers from line to line
  simdjson::dom::element element;
  std::optional<nlohmann::json> value;
  if (!parser.parse(line).get(element)) value = fromSimdjson(element);
  // A huge line would otherwise keep its buffers for the thread's lifetime.
  if (parser.capacity() > (std::size_t{1} << 24)) parser = simdjson::dom::parser{};
  return value;
}

std::vector<GraspLine> readGraspText(const std::string& text, const std::string& name, JsonLineParser json_parser,
                                     int threads) {
  if (threads < 0) throw InputError("readGraspText: threads must be >= 0 (0: every core), got " + std::to_string(threads));
  std::vector<GraspLine> lines;
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return lines;
  // One JSON document: an array of grasps, or one grasp written over several lines.
  const std::size_t first_end = text.find('\n', first);
  const std::string first_line = text.substr(first, first_end == std::string::npos ? std::string::npos : first_end - first);
  const bool array = text[first] == '[';
  if (array || (text[first] == '{' && !nlohmann::json::accept(first_line))) {
    nlohmann::json document;
    try {
      document = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      if (array) throw InputError(printable(name + ": starts as a JSON array of grasps but is not valid JSON: " + e.what()));
      document = nullptr;  // not one document: read as JSON Lines, each malformed line its own error
    }
    if (document.is_array()) {
      for (std::size_t i = 0; i < document.size(); ++i) {
        lines.push_back(readGraspValue([&] { return document[i]; }, i + 1, name + ": grasp " + std::to_string(i)));
      }
      return lines;
    }
    if (document.is_object()) {
      lines.push_back(readGraspValue([&] { return document; }, 1, name));
      return lines;
    }
  }
  const bool fast = json_parser == JsonLineParser::kFast;
  const auto parse = [fast](const std::string& line) {
    if (fast) {
      if (std::optional<nlohmann::json> value = parseJsonLineFast(line)) return std::move(*value);
    }
    return nlohmann::json::parse(line);  // nlohmann-json's error message, or its reading of a negative zero
  };
  // The non-blank lines (what std::getline gives: the text between newlines, a '\r' kept) and
  // their numbers, then each read on its own, in parallel when asked: a line's reading depends on
  // nothing else (the simdjson parser is per thread), so the result is the same for any count.
  struct Text {
    std::size_t number, begin, end;
  };
  std::vector<Text> texts;
  std::size_t number = 1;
  for (std::size_t begin = 0; begin < text.size(); ++number) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    if (text.find_first_not_of(" \t\r", begin) < end) texts.push_back({number, begin, end});
    begin = end + 1;
  }
  lines.resize(texts.size());
  const auto read = [&](std::size_t k) {
    const Text& t = texts[k];
    const std::string line = text.substr(t.begin, t.end - t.begin);
    lines[k] = readGraspValue([&] { return parse(line); }, t.number, name + ":" + std::to_string(t.number));
  };
  constexpr std::size_t kParallelLines = 512;  // below this, a parallel loop costs more than it saves
  if (threads == 1 || texts.size() < kParallelLines) {
    for (std::size_t k = 0; k < texts.size(); ++k) read(k);
    return lines;
  }
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, texts.size(), 64), [&](const tbb::blocked_range<std::size_t>& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) read(k);
    });
  });
  return lines;
}

std::vector<GraspLine> readGraspFile(const std::filesystem::path& path, int threads) {
  if (path == "-") {  // standard input
    std::ostringstream text;
    text << std::cin.rdbuf();
    return readGraspText(text.str(), "<stdin>", JsonLineParser::kFast, threads);
  }
  std::ifstream in = openInputFile(path, "grasp file");
  std::ostringstream text;
  text << in.rdbuf();
  return readGraspText(text.str(), path.string(), JsonLineParser::kFast, threads);
}

nlohmann::json graspToJson(const GraspSpec& grasp) {
  nlohmann::json contacts = nlohmann::json::array();
  const auto& missing = grasp.contacts_without_normal;
  for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {
    const Contact& c = grasp.contacts[i];
    nlohmann::json contact = {{"position", {c.position.x(), c.position.y(), c.position.z()}}};
    if (!std::binary_search(missing.begin(), missing.end(), i)) contact["normal"] = {c.normal.x(), c.normal.y(), c.normal.z()};
    if (c.model) contact["contact_model"] = std::string(toString(*c.model));
    contacts.push_back(std::move(contact));
  }
  nlohmann::json out = {{"id", grasp.id}};
  if (grasp.jaw) {
    out["jaw"] = jawToJson(*grasp.jaw);
  } else {
    out["contacts"] = contacts;
  }
  if (grasp.friction) out["friction"] = *grasp.friction;
  if (grasp.cone_edges) out["cone_edges"] = *grasp.cone_edges;
  if (grasp.contact_model) out["contact_model"] = std::string(toString(*grasp.contact_model));
  if (grasp.torsional_friction) out["torsional_friction"] = *grasp.torsional_friction;
  return out;
}

nlohmann::json jawToJson(const JawSpec& jaw) {
  const auto array = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  return {{"center", array(jaw.center)}, {"axis", array(jaw.axis)}, {"width", jaw.width}, {"approach", array(jaw.approach)}};
}

std::vector<SnappedContact> snapContactsWithoutNormal(GraspSpec& grasp, const SurfaceLocator& locator) {
  std::vector<SnappedContact> snapped;
  snapped.reserve(grasp.contacts_without_normal.size());
  for (std::size_t i : grasp.contacts_without_normal) {
    Contact& contact = grasp.contacts.at(i);
    const ClosestPoint closest = locator.closest(contact.position);
    contact.position = closest.point.position;
    contact.normal = closest.point.normal;
    snapped.push_back({i, closest.distance});
  }
  grasp.contacts_without_normal.clear();
  return snapped;
}

}  // namespace graspq
