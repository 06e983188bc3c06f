/// @file
/// @brief Grasp files: JSON Lines, one grasp a line (the `graspq eval` input format).
///
/// {"id": "g0", "contacts": [{"position": [x,y,z], "normal": [x,y,z]}, ...],
///  "friction": 0.5, "cone_edges": 8}
/// `normal` is the outward unit surface normal at the contact. It may be omitted: such a contact is
/// snapped to the surface before it is evaluated (snapContactsWithoutNormal). `friction` and
/// `cone_edges` are optional and override the defaults for that grasp; `id` is optional (default
/// "line N").
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspq/wrench/wrench_space.h"

namespace graspq {

class SurfaceLocator;

/// One grasp as read from a file.
struct GraspSpec {
  std::string id;
  /// The contacts. Those listed in contacts_without_normal have a zero normal (so that evaluating
  /// them unsnapped fails loudly, "contact normal has zero length") until they are snapped.
  std::vector<Contact> contacts;
  /// Indices into `contacts`, ascending, of the contacts whose "normal" the file omitted.
  std::vector<std::size_t> contacts_without_normal;
  std::optional<double> friction;   ///< overrides the default friction coefficient
  std::optional<int> cone_edges;    ///< overrides the default cone discretisation
};

/// Parses one grasp object. `where` names the source ("file.jsonl:3") for messages.
/// @throws InputError naming `where` and the offending field.
GraspSpec parseGrasp(const nlohmann::json& object, const std::string& where, const std::string& default_id);

/// One line of a grasp file: a grasp, or the error that line produced.
struct GraspLine {
  std::size_t line = 0;               ///< 1-based line number in the file
  std::string id;                     ///< the grasp id, or "line N" when it has none or the line is malformed
  std::optional<GraspSpec> grasp;     ///< set when the line parsed
  std::string error;                  ///< set when it did not: "file:line: what is wrong"
};

/// Reads every non-blank line of a grasp file. A malformed line becomes a GraspLine with an error
/// and the rest are still read.
/// @throws InputError when the file cannot be opened.
std::vector<GraspLine> readGraspFile(const std::filesystem::path& path);

/// The JSON form of a grasp (the input format), so that outputs can be fed back to `eval`.
/// A contact of contacts_without_normal is written without "normal".
nlohmann::json graspToJson(const GraspSpec& grasp);

/// A contact moved onto the surface.
struct SnappedContact {
  std::size_t contact = 0;  ///< index in GraspSpec::contacts
  double distance = 0.0;    ///< how far it moved: its distance to the surface
};

/// Snaps every contact of grasp.contacts_without_normal: its position becomes the closest surface
/// point and its normal that triangle's outward unit normal. Clears contacts_without_normal and
/// returns what moved, by contact index. A grasp whose normals are all given is left unchanged.
std::vector<SnappedContact> snapContactsWithoutNormal(GraspSpec& grasp, const SurfaceLocator& locator);

}  // namespace graspq
