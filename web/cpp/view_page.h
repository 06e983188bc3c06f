// The page of `graspq view` and graspq.view(): one self-contained HTML file (three.js and the page
// script bundled in, the data embedded as JSON) that draws a mesh, grasps with their friction
// cones, a table of their metrics and a disturbance-force surface. docs/viewer.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"

namespace graspq::view {

/// One grasp of the page: the grasp (contacts snapped where the file gave no normal), its friction
/// model, and the result record matched to it by id (null when none).
struct ViewGrasp {
  GraspSpec grasp;
  double friction = 0.5;
  int cone_edges = 8;
  std::size_t line = 0;                   ///< line in the grasp file (0: not from a file)
  std::vector<SnappedContact> snapped;    ///< contacts moved onto the surface
  nlohmann::json result;                  ///< a `graspq eval` record, or null
};

/// A disturbance-force surface as `graspq surface` writes it (ASCII PLY: x y z red green blue
/// intensity per vertex, triangles), its points I(u) u in force space.
struct ViewSurface {
  std::string name;                       ///< the file it came from
  std::string grasp;                      ///< the grasp named in its header comment, if any
  std::vector<float> vertices;            ///< 3 per vertex
  std::vector<unsigned char> colors;      ///< 3 per vertex (viridis by I)
  std::vector<float> intensity;           ///< I(u) per vertex
  std::vector<std::uint32_t> triangles;   ///< 3 per triangle
  double min = 0.0, max = 0.0;            ///< of the intensities
};

/// What a page shows.
struct ViewInput {
  std::string title;
  std::string mesh_name;
  const GraspedObject* object = nullptr;  ///< the mesh and its centre of mass
  std::vector<ViewGrasp> grasps;
  std::string results_name;               ///< the results' source ("" when none were given)
  std::optional<ViewSurface> surface;
  std::vector<std::string> warnings;      ///< shown on the page (and printed by the caller)
};

/// Whether this graspq was built with the page script (CMake option GRASPQ_BUILD_VIEWER, npm).
bool viewerAvailable();
/// @throws InputError saying how to build the viewer when !viewerAvailable().
void requireViewer();
/// three.js's version in the page script ("" when the viewer is not built in).
std::string threeVersion();

/// The grasps of a grasp file (readGraspFile): a malformed line is skipped with a warning appended
/// to `warnings`, as `graspq eval` reports it; contacts without a normal are snapped to the surface.
/// @throws InputError when the file cannot be read.
std::vector<ViewGrasp> readViewGrasps(const std::filesystem::path& path, const GraspedObject& object,
                                      double friction, int cone_edges, std::vector<std::string>& warnings);
/// One grasp given in memory (snapped like readViewGrasps).
ViewGrasp makeViewGrasp(GraspSpec grasp, const GraspedObject& object, double friction, int cone_edges);

/// Gives each grasp without its own "contact_model" the caller's: `contact_model` when one is
/// named, else hard, and soft for jaw grasps (what `graspq eval` evaluates them with); and a soft
/// grasp without its own "torsional_friction" gets `torsional_friction`. The page shows the model
/// of each grasp and contact.
void applyContactModel(std::vector<ViewGrasp>& grasps, std::optional<ContactModel> contact_model,
                       double torsional_friction);

/// Reads `graspq eval` records, JSON Lines; a line that is not a JSON object with an "id" is
/// skipped with a warning. @throws InputError when the file cannot be read.
std::vector<nlohmann::json> readResults(const std::filesystem::path& path, std::vector<std::string>& warnings);
/// Gives each grasp the record with its id (the k-th grasp of an id gets the k-th record of that
/// id); records without a grasp and grasps without a record are counted in `warnings`.
void matchResults(std::vector<ViewGrasp>& grasps, const std::vector<nlohmann::json>& results,
                  std::vector<std::string>& warnings);

/// Reads the PLY of `graspq surface`. @throws InputError naming the file and what is wrong.
ViewSurface readSurfacePly(const std::filesystem::path& path);

/// The data the page embeds (what viewPage puts in <script id="graspq-data">).
nlohmann::json viewData(const ViewInput& input);
/// The page. @throws InputError when graspq was built without the viewer (viewerAvailable()).
std::string viewPage(const ViewInput& input);
/// Writes viewPage(input) to `path`. @throws InputError when it cannot be written.
void writeViewPage(const ViewInput& input, const std::filesystem::path& path);

/// Base64 (RFC 4648, with padding) of bytes, and back (for the tests).
std::string base64Encode(const void* data, std::size_t size);
std::vector<unsigned char> base64Decode(const std::string& text);

}  // namespace graspq::view
