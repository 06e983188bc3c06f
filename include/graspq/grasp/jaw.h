/// @file
/// @brief Parallel-jaw grasps: closing two jaws on the surface to find their contacts.
///
/// A jaw grasp (JawSpec, grasp/grasp_file.h) places two jaws at center -/+ axis * width / 2. Each
/// jaw closes along the axis towards the other (jaw 0 along +axis, jaw 1 along -axis) and touches
/// the object at its first surface hit from outside, within the width (a jaw may travel past the
/// center when the object is off-center, as far as the other jaw's start). Its contact is that
/// point with the outward unit normal of the triangle hit. docs/inputs.md, "Jaw grasps".
#pragma once

#include <array>
#include <string>

#include "graspq/grasp/grasp_file.h"
#include "graspq/metrics/grasp_quality.h"

namespace graspq {

class SurfaceLocator;

/// What closing the jaws found.
struct JawClosure {
  /// kOk (both jaws touch the object: `contacts` is set), kJawsMiss (a jaw meets no surface
  /// within the width) or kJawsCannotClose (a jaw starts inside the object).
  QualityStatus status = QualityStatus::kOk;
  std::string message;  ///< why, for a status other than kOk
  /// contacts[k]: where jaw k touches (position on the surface, outward unit normal of the
  /// triangle hit); no contact model of its own (the grasp's applies). Set when ok().
  std::array<Contact, 2> contacts{};
  /// travel[k]: how far jaw k moved from its start to its contact, in [0, width].
  std::array<double, 2> travel{0.0, 0.0};
  bool ok() const { return status == QualityStatus::kOk; }
};

/// The two starting points of the jaws: center - axis * width / 2 (jaw 0), center + axis * width / 2.
std::array<Eigen::Vector3d, 2> jawStarts(const JawSpec& jaw);

/// Closes the jaws of `jaw` (already valid: validateJaw()) on the surface of `locator`.
///
/// Jaw k casts a ray from its start along its closing direction (SurfaceLocator::rayHits,
/// crossings at distances > -tol, tol = 1e-9 width: a jaw that starts exactly on the surface
/// touches it there). Among the first crossings (those within tol of the nearest), one whose
/// triangle faces the jaw (outward normal against the closing direction: the ray enters the
/// object there) is the contact, the lowest triangle index first, if it lies within width + tol;
/// farther, or no crossing at all, the jaw misses (kJawsMiss). When every first crossing faces
/// away (the ray leaves the object there, at any distance), the jaw starts inside the object and
/// cannot close (kJawsCannotClose, checked for both jaws before kJawsMiss). On a closed,
/// consistently oriented mesh this is the odd-crossings rule: a point is inside exactly when the
/// first crossing ahead of it leaves the object. One ray cast (from jaw 0's start along the axis)
/// serves both jaws: jaw 1 reads the same crossings backwards from its start. Thread-safe.
JawClosure closeJaws(const SurfaceLocator& locator, const JawSpec& jaw);

}  // namespace graspq
