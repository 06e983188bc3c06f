#include "view_page.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "graspq/grasp/jaw.h"
#include "graspq/input_file.h"
#include "graspq/types.h"

namespace graspq::view {
namespace detail {
// The page script (web/dist/viewer.js, three.js bundled in), as literals: a generated source from
// web/embed.mjs, or web/cpp/no_bundle.cpp (no chunks) when graspq is built without the viewer.
extern const char* const kBundleChunks[];
extern const std::size_t kBundleChunkCount;
extern const char* const kThreeVersion;
}  // namespace detail

namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

template <class T>
std::string base64Of(const std::vector<T>& values) {
  return base64Encode(values.data(), values.size() * sizeof(T));
}

nlohmann::json vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// JSON that is safe inside <script>: "</" and "<!--" cannot end or open anything.
std::string scriptSafe(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<') {
      out += "\\u003c";
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// "--" may not appear inside an HTML comment.
std::string commentSafe(std::string text) {
  for (std::size_t i = text.find("--"); i != std::string::npos; i = text.find("--", i)) text.replace(i, 2, "- -");
  return text;
}

}  // namespace

bool viewerAvailable() { return detail::kBundleChunkCount > 0; }

std::string threeVersion() { return detail::kThreeVersion; }

std::string base64Encode(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == size) {
    const unsigned v = bytes[i] << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::vector<unsigned char> base64Decode(const std::string& text) {
  int value[256];
  std::fill(std::begin(value), std::end(value), -1);
  for (int k = 0; k < 64; ++k) value[static_cast<unsigned char>(kAlphabet[k])] = k;
  if (text.size() % 4 != 0) throw InputError("base64: length " + std::to_string(text.size()) + " is not a multiple of 4");
  std::vector<unsigned char> out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    unsigned v = 0;
    int padding = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + static_cast<std::size_t>(k)];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++padding;
        v <<= 6;
        continue;
      }
      const int d = value[static_cast<unsigned char>(c)];
      if (d < 0 || padding > 0) throw InputError("base64: invalid character at " + std::to_string(i + k));
      v = (v << 6) | static_cast<unsigned>(d);
    }
    out.push_back(static_cast<unsigned char>(v >> 16));
    if (padding < 2) out.push_back(static_cast<unsigned char>(v >> 8));
    if (padding < 1) out.push_back(static_cast<unsigned char>(v));
  }
  return out;
}

void applyContactModel(std::vector<ViewGrasp>& grasps, std::optional<ContactModel> contact_model,
                       double torsional_friction) {
  for (ViewGrasp& g : grasps) {
    if (!g.grasp.contact_model) {
      g.grasp.contact_model = contact_model.value_or(g.grasp.jaw ? ContactModel::kSoft : ContactModel::kHard);
    }
    if (!g.grasp.torsional_friction && *g.grasp.contact_model == ContactModel::kSoft) {
      g.grasp.torsional_friction = torsional_friction;
    }
  }
}

ViewGrasp makeViewGrasp(GraspSpec grasp, const GraspedObject& object, double friction, int cone_edges) {
  ViewGrasp view;
  view.friction = grasp.friction.value_or(friction);
  view.cone_edges = grasp.cone_edges.value_or(cone_edges);
  if (!grasp.contacts_without_normal.empty()) view.snapped = snapContactsWithoutNormal(grasp, object.surfaceLocator());
  if (grasp.jaw) {  // a jaw grasp is drawn by the contacts its jaws find (none when they do not close)
    const JawClosure closure = closeJaws(object.surfaceLocator(), *grasp.jaw);
    if (closure.ok()) grasp.contacts.assign(closure.contacts.begin(), closure.contacts.end());
  }
  view.grasp = std::move(grasp);
  return view;
}

std::vector<ViewGrasp> readViewGrasps(const std::filesystem::path& path, const GraspedObject& object, double friction,
                                      int cone_edges, std::vector<std::string>& warnings) {
  std::vector<ViewGrasp> grasps;
  for (GraspLine& line : readGraspFile(path)) {
    if (!line.grasp) {
      warnings.push_back(line.error + " (line skipped)");
      continue;
    }
    ViewGrasp g = makeViewGrasp(std::move(*line.grasp), object, friction, cone_edges);
    g.line = line.line;
    grasps.push_back(std::move(g));
  }
  return grasps;
}

std::vector<nlohmann::json> readResults(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  std::ifstream in = openInputFile(path, "results file");
  std::vector<nlohmann::json> records;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json record = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    const std::string where = path.string() + ":" + std::to_string(line);
    if (record.is_discarded()) {
      warnings.push_back(where + ": not JSON (line skipped)");
    } else if (!record.is_object() || !record.contains("id") || !record["id"].is_string()) {
      warnings.push_back(where + ": not a result record with a string \"id\" (line skipped)");
    } else {
      records.push_back(std::move(record));
    }
  }
  return records;
}

void matchResults(std::vector<ViewGrasp>& grasps, const std::vector<nlohmann::json>& results,
                  std::vector<std::string>& warnings) {
  std::map<std::string, std::vector<const nlohmann::json*>> by_id;
  for (const nlohmann::json& r : results) by_id[r["id"].get<std::string>()].push_back(&r);
  std::map<std::string, std::size_t> used;
  std::size_t unmatched_grasps = 0;
  std::string first_unmatched;
  for (ViewGrasp& g : grasps) {
    auto it = by_id.find(g.grasp.id);
    std::size_t& k = used[g.grasp.id];
    if (it != by_id.end() && k < it->second.size()) {
      g.result = *it->second[k++];
    } else {
      if (unmatched_grasps++ == 0) first_unmatched = g.grasp.id;
    }
  }
  std::size_t unmatched_results = 0;
  for (const auto& [id, records] : by_id) {
    const std::size_t k = used.count(id) ? used[id] : 0;
    unmatched_results += records.size() - k;
  }
  if (unmatched_grasps > 0) {
    warnings.push_back(std::to_string(unmatched_grasps) + " grasp(s) have no result record (the first: '" +
                       first_unmatched + "')");
  }
  if (unmatched_results > 0) {
    warnings.push_back(std::to_string(unmatched_results) + " result record(s) match no grasp id");
  }
}

ViewSurface readSurfacePly(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in = openInputFile(path, "surface file");
  auto fail = [&](const std::string& what) { return InputError(name + ": " + what); };
  std::string line;
  if (!std::getline(in, line) || line.substr(0, 3) != "ply") throw fail("not a PLY file (no 'ply' line)");
  ViewSurface surface;
  surface.name = path.filename().string();
  long long vertex_count = -1, face_count = -1;
  std::vector<std::string> vertex_properties;
  std::string element;
  bool ascii = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") break;
    if (word == "format") {
      std::string format;
      words >> format;
      ascii = format == "ascii";
    } else if (word == "comment") {
      const std::size_t at = line.find(", grasp ");
      if (at != std::string::npos) {
        const std::size_t end = line.find(',', at + 8);
        surface.grasp = line.substr(at + 8, end == std::string::npos ? std::string::npos : end - at - 8);
      }
    } else if (word == "element") {
      long long count = -1;
      words >> element >> count;
      if (element == "vertex") vertex_count = count;
      if (element == "face") face_count = count;
    } else if (word == "property" && element == "vertex") {
      std::string type, property;
      words >> type >> property;
      vertex_properties.push_back(property);
    }
  }
  if (!ascii) throw fail("only ASCII PLY is read (the format graspq surface writes)");
  if (vertex_count < 0 || face_count < 0) throw fail("the header lacks 'element vertex' or 'element face'");
  auto index_of = [&](const std::string& property) -> int {
    for (std::size_t k = 0; k < vertex_properties.size(); ++k) {
      if (vertex_properties[k] == property) return static_cast<int>(k);
    }
    return -1;
  };
  const int ix = index_of("x"), iy = index_of("y"), iz = index_of("z");
  const int ir = index_of("red"), ig = index_of("green"), ib = index_of("blue"), ii = index_of("intensity");
  if (ix < 0 || iy < 0 || iz < 0) throw fail("the vertices have no x, y, z");
  if (ii < 0 && ir < 0) throw fail("the vertices have neither intensity nor red/green/blue colours");
  const auto n = static_cast<std::size_t>(vertex_count);
  surface.vertices.reserve(3 * n);
  std::vector<double> values(vertex_properties.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t v = 0; v < n; ++v) {
    if (!std::getline(in, line)) throw fail("ends after " + std::to_string(v) + " of " + std::to_string(n) + " vertices");
    std::istringstream numbers(line);
    for (double& x : values) {
      if (!(numbers >> x) || !std::isfinite(x)) throw fail("vertex " + std::to_string(v) + ": bad number in '" + line + "'");
    }
    for (int k : {ix, iy, iz}) surface.vertices.push_back(static_cast<float>(values[static_cast<std::size_t>(k)]));
    if (ir >= 0 && ig >= 0 && ib >= 0) {
      for (int k : {ir, ig, ib}) {
        surface.colors.push_back(static_cast<unsigned char>(std::clamp(values[static_cast<std::size_t>(k)], 0.0, 255.0)));
      }
    }
    const double value = ii >= 0 ? values[static_cast<std::size_t>(ii)]
                                 : std::sqrt(values[static_cast<std::size_t>(ix)] * values[static_cast<std::size_t>(ix)] +
                                             values[static_cast<std::size_t>(iy)] * values[static_cast<std::size_t>(iy)] +
                                             values[static_cast<std::size_t>(iz)] * values[static_cast<std::size_t>(iz)]);
    surface.intensity.push_back(static_cast<float>(value));
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  }
  surface.min = n > 0 ? lo : 0.0;
  surface.max = n > 0 ? hi : 0.0;
  if (surface.colors.empty()) {
    // No colours in the file: grey by intensity (the page's colour bar is viridis; graspq writes both).
    for (float value : surface.intensity) {
      const auto g = static_cast<unsigned char>(hi > lo ? std::lround(255.0 * (value - lo) / (hi - lo)) : 128);
      surface.colors.insert(surface.colors.end(), {g, g, g});
    }
  }
  for (long long f = 0; f < face_count; ++f) {
    if (!std::getline(in, line)) throw fail("ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces");
    std::istringstream numbers(line);
    long long count = 0;
    numbers >> count;
    std::vector<long long> corner(static_cast<std::size_t>(std::max(0LL, count)));
    for (long long& c : corner) {
      if (!(numbers >> c) || c < 0 || c >= vertex_count) throw fail("face " + std::to_string(f) + ": bad vertex index in '" + line + "'");
    }
    if (count < 3) throw fail("face " + std::to_string(f) + " has fewer than 3 vertices");
    for (std::size_t k = 1; k + 1 < corner.size(); ++k) {  // fan-triangulated
      surface.triangles.insert(surface.triangles.end(), {static_cast<std::uint32_t>(corner[0]),
                                                         static_cast<std::uint32_t>(corner[k]),
                                                         static_cast<std::uint32_t>(corner[k + 1])});
    }
  }
  return surface;
}

nlohmann::json viewData(const ViewInput& input) {
  if (input.object == nullptr) throw InputError("view: no object");
  const TriangleMesh& mesh = input.object->mesh();
  const MeshProperties& properties = input.object->properties();
  std::vector<float> vertices(static_cast<std::size_t>(mesh.vertices.size()));
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    for (int k = 0; k < 3; ++k) vertices[static_cast<std::size_t>(3 * v + k)] = static_cast<float>(mesh.vertices(v, k));
  }
  const Triangles& oriented = properties.oriented_triangles.rows() == mesh.triangles.rows() ? properties.oriented_triangles
                                                                                            : mesh.triangles;
  std::vector<std::uint32_t> triangles(static_cast<std::size_t>(oriented.size()));
  for (Eigen::Index t = 0; t < oriented.rows(); ++t) {
    for (int k = 0; k < 3; ++k) triangles[static_cast<std::size_t>(3 * t + k)] = static_cast<std::uint32_t>(oriented(t, k));
  }
  nlohmann::json data;
  data["format"] = "graspq-view 1";
  data["generator"] = "graspq " + std::string(GRASPQ_VIEW_VERSION);
  data["title"] = input.title;
  data["three"] = threeVersion();
  data["mesh"] = {{"name", input.mesh_name},
                  {"vertex_count", mesh.vertices.rows()},
                  {"triangle_count", oriented.rows()},
                  {"vertices", base64Of(vertices)},
                  {"triangles", base64Of(triangles)},
                  {"center_of_mass", vector3(properties.center_of_mass)},
                  {"rho", properties.rho}};
  nlohmann::json grasps = nlohmann::json::array();
  for (const ViewGrasp& g : input.grasps) {
    nlohmann::json contacts = nlohmann::json::array();
    for (std::size_t c = 0; c < g.grasp.contacts.size(); ++c) {
      const Contact& contact = g.grasp.contacts[c];
      nlohmann::json item = {{"position", vector3(contact.position)}};
      const bool has_normal = std::find(g.grasp.contacts_without_normal.begin(), g.grasp.contacts_without_normal.end(),
                                        c) == g.grasp.contacts_without_normal.end();
      item["normal"] = has_normal ? vector3(contact.normal) : nlohmann::json(nullptr);
      for (const SnappedContact& s : g.snapped) {
        if (s.contact == c) item["snapped_distance"] = s.distance;
      }
      item["contact_model"] = std::string(toString(contact.model.value_or(g.grasp.contact_model.value_or(ContactModel::kHard))));
      contacts.push_back(std::move(item));
    }
    nlohmann::json item = {{"id", g.grasp.id}, {"friction", g.friction}, {"cone_edges", g.cone_edges},
                           {"contact_model", std::string(toString(g.grasp.contact_model.value_or(ContactModel::kHard)))},
                           {"contacts", std::move(contacts)}, {"result", g.result}};
    if (g.line > 0) item["line"] = g.line;
    if (g.grasp.jaw) item["jaw"] = jawToJson(*g.grasp.jaw);
    grasps.push_back(std::move(item));
  }
  data["grasps"] = std::move(grasps);
  data["results"] = input.results_name.empty() ? nlohmann::json(nullptr) : nlohmann::json(input.results_name);
  if (input.surface) {
    const ViewSurface& s = *input.surface;
    data["surface"] = {{"name", s.name},
                       {"grasp", s.grasp},
                       {"vertex_count", s.intensity.size()},
                       {"triangle_count", s.triangles.size() / 3},
                       {"vertices", base64Of(s.vertices)},
                       {"colors", base64Of(s.colors)},
                       {"intensity", base64Of(s.intensity)},
                       {"triangles", base64Of(s.triangles)},
                       {"min", s.min},
                       {"max", s.max}};
  } else {
    data["surface"] = nullptr;
  }
  data["warnings"] = input.warnings;
  std::filesystem::path stem = std::filesystem::path(input.mesh_name).stem();
  data["png_name"] = stem.empty() ? "graspq-view" : stem.string() + "-grasps";
  return data;
}

void requireViewer() {
  if (!viewerAvailable()) {
    throw InputError(
        "view: this graspq was built without the viewer's page script (npm was not found when it was configured, "
        "or GRASPQ_BUILD_VIEWER was OFF): install nodejs and npm (scripts/setup.sh does) and reconfigure with "
        "-DGRASPQ_BUILD_VIEWER=ON");
  }
}

std::string viewPage(const ViewInput& input) {
  requireViewer();
  // dump() with error_handler replace: a non-UTF-8 id or name cannot make the page unreadable.
  const std::string data =
      scriptSafe(viewData(input).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  std::string page;
  std::size_t bundle_size = 0;
  for (std::size_t k = 0; k < detail::kBundleChunkCount; ++k) bundle_size += std::strlen(detail::kBundleChunks[k]);
  page.reserve(data.size() + bundle_size + 2048);
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page += "<title>" + htmlEscape(input.title.empty() ? "graspq view" : input.title) + "</title>\n";
  page += "<!-- Written by graspq " + std::string(GRASPQ_VIEW_VERSION) + " (graspq view). Self-contained: open it from disk, "
          "no network is used. The script below bundles three.js " + commentSafe(threeVersion()) +
          " (https://threejs.org, MIT licence, copyright 2010-2026 three.js authors). -->\n";
  page += "</head>\n<body>\n<script type=\"application/json\" id=\"graspq-data\">";
  page += data;
  page += "</script>\n<script>\n";
  for (std::size_t k = 0; k < detail::kBundleChunkCount; ++k) page += detail::kBundleChunks[k];
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

void writeViewPage(const ViewInput& input, const std::filesystem::path& path) {
  const std::string page = viewPage(input);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path.string() + ": cannot write the page");
  out << page;
  out.flush();
  if (!out) throw InputError(path.string() + ": error while writing the page");
}

}  // namespace graspq::view
