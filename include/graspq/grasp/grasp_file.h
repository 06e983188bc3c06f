/// @file
/// @brief Grasp files: JSON Lines, one grasp a line (the `graspq eval` input format).
///
/// {"id": "g0", "contacts": [{"position": [x,y,z], "normal": [x,y,z]}, ...],
///  "friction": 0.5, "cone_edges": 8, "contact_model": "soft", "torsional_friction": 0.01}
/// A contact may carry its own "contact_model" ("hard", "soft" or "frictionless").
/// Instead of "contacts", a parallel-jaw grasp gives its jaws (JawSpec):
/// {"id": "j0", "jaw": {"center": [x,y,z], "axis": [x,y,z], "width": w, "approach": [x,y,z]}}
/// and its two contacts are found by closing the jaws on the surface (closeJaws(), grasp/jaw.h).
/// `normal` is the outward unit surface normal at the contact. It may be omitted: such a contact is
/// snapped to the surface before it is evaluated (snapContactsWithoutNormal). `friction`,
/// `cone_edges`, `contact_model` and `torsional_friction` are optional and override the defaults for that grasp; `id` is optional (default
/// "line N").
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "graspq/wrench/wrench_space.h"

namespace graspq {

class SurfaceLocator;

/// A parallel-jaw gripper placed around the object: its two jaws start at center -/+ axis *
/// width / 2 and close along the axis towards each other; `approach` is the direction the gripper
/// travels towards the object (used by pose perturbations and the viewer, not by closing).
struct JawSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();      ///< unit
  double width = 0.0;                                   ///< > 0, the jaws' opening
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  ///< unit, orthogonal to axis
};

/// Makes `jaw` valid or says why it cannot be (docs/inputs.md): every number finite, the center's
/// coordinates within +-1e9, axis and approach non-zero, width in (0, 1e9]. axis and approach are divided by their length unless
/// already unit to 1e-12 (so that a line graspq wrote reads back bit for bit). An approach more
/// than 1e-9 (in cosine) off orthogonal to the axis has its component along the axis removed
/// (Gram-Schmidt), with a warning in `warnings` naming `where`; an approach within 1 degree of
/// the axis (or of its opposite) is refused: it does not say which way the gripper comes.
/// @throws InputError naming `where` and the field.
void validateJaw(JawSpec& jaw, const std::string& where, std::vector<std::string>* warnings = nullptr);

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
  /// What reading the grasp found worth telling but not refusing (an unknown key, with a
  /// suggestion when it is close to a known one), each naming where ("file.jsonl:3: ..."). The
  /// evaluation layer adds its own (GraspEvaluation::warnings) and front ends print them.
  std::vector<std::string> warnings;
  /// "contact_model": overrides the default contact model (a contact's own "contact_model",
  /// kept in Contact::model, overrides this one).
  std::optional<ContactModel> contact_model;
  std::optional<double> torsional_friction;  ///< "torsional_friction": overrides the default gamma
  /// "jaw": a parallel-jaw grasp (then `contacts` is empty until closeJaws() finds them).
  std::optional<JawSpec> jaw;
};

/// Parses one grasp object. `where` names the source ("file.jsonl:3") for messages. A key it does
/// not know (at the top level or in a contact) is ignored with a warning in GraspSpec::warnings,
/// "did you mean" the known key within Levenshtein distance 2 (1 for "id"); the keys graspq writes
/// in its own records (q1, status, rank, ...) are known, so that records read back silently.
/// @throws InputError naming `where` and the offending field.
GraspSpec parseGrasp(const nlohmann::json& object, const std::string& where, const std::string& default_id);

/// The known key closest to `key` by Levenshtein distance, if within max(1, min(2, |known| / 2))
/// edits of one of `known` (the first of equally close ones), else empty.
std::string closestKey(std::string_view key, std::span<const std::string_view> known);

/// One line of a grasp file: a grasp, or the error that line produced.
struct GraspLine {
  std::size_t line = 0;               ///< 1-based line number in the file (element number in an array)
  std::string id;                     ///< the grasp id, or "line N" when it has none or the line is malformed
  std::optional<GraspSpec> grasp;     ///< set when the line parsed
  std::string error;                  ///< set when it did not: "file:line: what is wrong"
};

/// Reads a grasp file: JSON Lines (one grasp a line; every non-blank line is read, a malformed line
/// becomes a GraspLine with an error and the rest are still read), or one JSON document: an
/// array of grasps (GraspLine::line is then the element's 1-based number) or a single grasp
/// written over several lines. "-" reads standard input.
/// @throws InputError when the file cannot be opened, or starts as a JSON array but is not valid
/// JSON (one message, not one per line).
/// `threads` > 1 (0: every core) parses the lines of JSON Lines in parallel (TBB), each line as
/// alone; the lines, their order and everything in them are the same for any thread count.
std::vector<GraspLine> readGraspFile(const std::filesystem::path& path, int threads = 1);

/// How readGraspText() parses the lines of JSON Lines. kFast: parseJsonLineFast, and nlohmann-json
/// where it gives nothing (so that errors keep nlohmann-json's messages). kNlohmann: nlohmann-json
/// alone, the reference kFast is tested against: both give the same lines, grasps (to the bit),
/// warnings and errors.
enum class JsonLineParser { kFast, kNlohmann };

/// One line of JSON Lines read by simdjson (several times faster than nlohmann-json's parser on
/// grasp lines: docs/inputs.md), as the value nlohmann-json makes of it (the same types, keys and
/// bits); nothing where simdjson finds an error or the line may have the integer "-0"
/// (nlohmann-json's signed 0: any "-0" not after a letter or a digit nor before a digit, '.', 'e'
/// or 'E'), which readGraspText then leaves to nlohmann-json.
std::optional<nlohmann::json> parseJsonLineFast(const std::string& line);

/// readGraspFile() of a file's text; `name` names it in messages.
std::vector<GraspLine> readGraspText(const std::string& text, const std::string& name,
                                     JsonLineParser parser = JsonLineParser::kFast, int threads = 1);

/// The JSON form of a grasp (the input format), so that outputs can be fed back to `eval`.
/// A contact of contacts_without_normal is written without "normal"; a jaw grasp is written with
/// its "jaw" (jawToJson()) and without "contacts".
nlohmann::json graspToJson(const GraspSpec& grasp);

/// {"center", "axis", "width", "approach"}.
nlohmann::json jawToJson(const JawSpec& jaw);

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
