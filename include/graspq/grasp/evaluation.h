/// @file
/// @brief The evaluation layer under the command line and the Python bindings: preparing an
/// object (its warnings returned as data), resolving a grasp's parameters against defaults,
/// evaluating one grasp or a batch in parallel, the one seeding scheme of sampled grasps, and the
/// records. `graspq eval`, `plan`, `bench`, `compare`, `surface` and graspq.GraspedObject are thin
/// layers over these functions, so that each computes what the others compute, in the same words.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/surface_sampling.h"

namespace graspq {

// ---- objects --------------------------------------------------------------------------------

/// An object loaded from a file, with everything its user should be told about it.
struct LoadedObject {
  std::unique_ptr<const GraspedObject> object;
  std::string source;                 ///< the path as given
  std::string format;                 ///< LoadedMesh::format
  std::vector<std::string> warnings;  ///< the loader's, then objectWarnings()
};

/// The warnings about an object that every front end reports: what its orientation repair did or
/// could not do (OrientationReport::warnings), an open mesh (centre of mass taken
/// as the area centroid), a closed mesh without volume, vertices without a usable normal (left
/// out of the OWS). Each names `source`.
std::vector<std::string> objectWarnings(const GraspedObject& object, const std::string& source);

/// Loads a mesh file into an object. @throws InputError naming the file (loadMesh()).
LoadedObject loadObject(const std::filesystem::path& path, const MeshLoadOptions& options = {});

// ---- grasps ---------------------------------------------------------------------------------

/// The evaluation options of one grasp: `defaults` with the grasp's own "friction",
/// "cone_edges", "contact_model" and "torsional_friction". The contact model of a jaw grasp is
/// its own "contact_model", else defaults.jaw_contact_model (soft unless the user named a model);
/// a contact's own model still overrides either. The torsional friction stays unset when neither
/// the grasp nor `defaults` sets it; the overload with the object then sets the object's default.
EvaluationOptions resolveGraspOptions(const GraspSpec& grasp, const EvaluationOptions& defaults);
/// resolveGraspOptions() with the torsional friction set: the grasp's, the defaults', else the
/// object's default (FrictionModel::kDefaultTorsionalFrictionOfRho times its rho), so that a
/// record says the gamma its grasp was evaluated with.
EvaluationOptions resolveGraspOptions(const GraspSpec& grasp, const EvaluationOptions& defaults,
                                      const GraspedObject& object);

/// A contact given without a normal and moved onto the surface (snapContactsWithoutNormal()).
struct SnapRecord {
  std::size_t contact = 0;   ///< index in the grasp's contacts
  double distance = 0.0;     ///< how far it moved
  Eigen::Vector3d position;  ///< where it went
  Eigen::Vector3d normal;    ///< that triangle's outward unit normal
};

/// Snaps the grasp's contacts without a normal (the surface locator is built on first use) and
/// returns what moved; a grasp whose normals are all given is left unchanged.
std::vector<SnapRecord> snapGrasp(GraspSpec& grasp, const GraspedObject& object);

/// How the contacts of a grasp given by a user are compared with the surface (docs/inputs.md).
/// A contact with a normal is compared with the surface at its closest point: a normal more than
/// 90 degrees from the outward surface normal there (it points into the object) makes the grasp
/// invalid; more than `normal_tolerance_deg`, or a position farther from the surface than
/// `distance_tolerance`, is a warning. A contact without a normal that snapping moved farther than
/// `distance_tolerance` is a warning too. At an edge or a vertex of the mesh, the angle is the
/// smallest to the normals of the triangles that meet there and to the arcs between two of them.
struct ContactCheckOptions {
  /// false skips the check (contacts on the surface by construction, e.g. sampled ones).
  bool enabled = true;
  double normal_tolerance_deg = 30.0;  ///< in [0, 90]
  /// In the mesh's length unit, >= 0; default: defaultDistanceTolerance() (1% of the
  /// bounding-box diagonal).
  std::optional<double> distance_tolerance;
};

/// 1% of the diagonal of the bounding box of the object's vertices
/// (GraspedObject::boundingBoxDiagonal(), computed once per object).
double defaultDistanceTolerance(const GraspedObject& object);

/// The object's weight as a wrench [f; torque about the centre of mass] = [mass * gravity; 0]: it
/// acts at the centre of mass, so it has no torque about it. The wrench of metric resistance for
/// `graspq eval --gravity --mass` and Python's gravity= with mass=.
/// @throws InputError unless the mass is finite and > 0 and gravity is finite and not zero.
Wrench weightWrench(const Eigen::Vector3d& gravity, double mass);

/// @throws InputError for a normal tolerance outside [0, 90] or a distance tolerance that is
/// negative or not finite (the messages name the parameters).
void validateContactCheckOptions(const ContactCheckOptions& options);

/// Checks the contacts of `grasp` (as read: before snapping) with a normal against the surface and
/// returns the warnings, each "grasp <id>: contact <i>: ...". Builds the surface locator on first
/// use. @throws InputError "contact <i>: ..." naming the angle for a normal more than 90 degrees
/// from the surface normal.
std::vector<std::string> checkGivenContacts(const GraspedObject& object, const GraspSpec& grasp,
                                            const ContactCheckOptions& options);

/// The warnings of the contacts that snapping moved farther than `distance_tolerance`, each
/// "grasp <id>: contact <i>: ...".
std::vector<std::string> snapWarnings(const std::string& id, std::span<const SnapRecord> snapped,
                                      double distance_tolerance);

/// One evaluated grasp.
struct GraspEvaluation {
  std::string id;
  GraspQuality quality;
  FrictionModel model;             ///< the grasp's resolved friction model
  OwsModel ows_model = OwsModel::kVertex;  ///< the OWS model of its options
  GwsNorm gws = GwsNorm::kL1;              ///< the GWS norm of its options
  double time_us = 0.0;            ///< the metrics' own compute time (object set-up excluded)
  std::vector<SnapRecord> snapped;  ///< contacts moved onto the surface before evaluation
  std::vector<Contact> contacts;   ///< the contacts as evaluated (after snapping; a jaw grasp's: closeJaws())
  /// A jaw grasp's jaw; its contacts are empty when the jaws did not close (quality.status
  /// kJawsMiss or kJawsCannotClose, with its message).
  std::optional<JawSpec> jaw;
  /// The grasp's own (GraspSpec::warnings: unknown keys), then the contact check's, each naming
  /// where; kept with an error record too.
  std::vector<std::string> warnings;
  /// Set by evaluateGrasps() when the grasp itself was invalid ("grasp <id>: <the InputError's
  /// message>"): the record is then an error record and `quality` is meaningless.
  std::string error;
  bool ok() const { return error.empty(); }
};

/// One grasp: resolves its options, checks its contacts against the surface (`check`; not timed),
/// snaps contacts without a normal or closes a jaw grasp's jaws (closeJaws(); not timed), prepares
/// the object (not timed), evaluates and times. Jaws that miss the object or cannot close on it
/// give that status (metrics 0, nothing evaluated), not an error.
/// @throws InputError for invalid contacts or options, a normal pointing into the object.
GraspEvaluation evaluateGrasp(const GraspedObject& object, const GraspSpec& grasp, const EvaluationOptions& defaults,
                              const ContactCheckOptions& check = {});

/// Many grasps in parallel (TBB, `threads` workers; 0: every core). Results are in input order
/// and, but for time_us, identical for any thread count. The object set-up of every friction
/// model of the batch is built first, so the parallel loop only reads shared structures. An
/// invalid grasp gets its `error` (and keeps its file's warnings) and stops nothing else.
/// @throws InputError for invalid options (before any grasp is evaluated).
std::vector<GraspEvaluation> evaluateGrasps(const GraspedObject& object, std::span<const GraspSpec> grasps,
                                            const EvaluationOptions& defaults, int threads = 0,
                                            const ContactCheckOptions& check = {});

// ---- sampled grasps -------------------------------------------------------------------------

/// The generator of sample `index` under `seed`: std::mt19937_64 seeded by std::seed_seq over the
/// 32-bit halves of (seed, index). Every sampled grasp of graspq (plan's candidates, bench's and
/// compare's grasps, Python's sample_grasps) is drawn from its own generator, so what is drawn
/// depends on (seed, index) alone, not on threads or on other samples.
std::mt19937_64 sampleGenerator(std::uint64_t seed, std::size_t index);

/// `contacts` points uniform by area on the surface, each with its face's outward normal, drawn
/// from sampleGenerator(seed, index).
std::vector<Contact> sampleUniformGrasp(const SurfaceSampler& sampler, int contacts, std::uint64_t seed,
                                        std::size_t index);

// ---- records --------------------------------------------------------------------------------

/// The "snapped" array of a record: [{"contact", "distance", "position", "normal"}].
nlohmann::ordered_json snappedJson(std::span<const SnapRecord> snapped);

/// [{"position", "normal"}] of contacts (a jaw grasp's "jaw_contacts").
nlohmann::ordered_json contactsJson(std::span<const Contact> contacts);

/// The `graspq eval` record of an evaluation (qualityRecord(), "ows_model" when it is not the
/// default vertex model and an OWS metric was computed, "gws": "linf" for the L-infinity GWS,
/// "snapped", for a jaw grasp its "jaw" and the "jaw_contacts" found ([{"position", "normal"}],
/// empty when the jaws did not close), "warnings" when there are any), or its error record (with
/// its "warnings") when the grasp was invalid.
nlohmann::ordered_json evaluationRecord(const GraspEvaluation& evaluation, const MetricSelection& metrics);

/// A `graspq surface` report (surfaceReport()) with its "q_ows" in `ows_model`: for the face model,
/// the face-model Q_OWS of `contacts` by the support method (what `eval --ows-model face` gives),
/// followed by "ows_model"; the disturbance surface, its check and the limiting disturbance stay
/// those of the vertex cones (docs/ows-model.md). The vertex model, or a report without "q_ows"
/// (not force closure), is returned unchanged. `gws`: the report's GWS norm.
nlohmann::ordered_json surfaceReportInModel(const nlohmann::ordered_json& report, const GraspedObject& object,
                                           std::span<const Contact> contacts, const FrictionModel& model,
                                           OwsModel ows_model, GwsNorm gws = GwsNorm::kL1);

/// {"id", "status": "error", "message"}: the record of a grasp that could not be read or used.
nlohmann::ordered_json errorRecord(const std::string& id, const std::string& message);

/// A 3-vector as a JSON array.
nlohmann::ordered_json toJson(const Eigen::Vector3d& v);

}  // namespace graspq
