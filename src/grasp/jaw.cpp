#include "graspq/grasp/jaw.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "graspq/mesh/closest_point.h"

namespace graspq {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

enum class JawOutcome { kTouches, kMisses, kStartsInside };

struct JawResult {
  JawOutcome outcome = JawOutcome::kMisses;
  RayHit hit;
  double first_distance = 0.0;  // the first crossing's distance (kStartsInside)
};

JawResult closeOneJaw(const SurfaceLocator& locator, const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                      double width) {
  const double tolerance = 1e-9 * width;
  const std::vector<RayHit> hits = locator.rayHits(start, direction, -tolerance);
  JawResult result;
  if (hits.empty()) return result;
  // Inside or outside is read from the first crossing ahead, however far: a jaw inside a large
  // object may cross nothing within the width.
  const double first = hits.front().distance;
  result.first_distance = first;
  for (const RayHit& hit : hits) {
    if (hit.distance > first + tolerance) break;
    if (hit.point.normal.dot(direction) < 0.0) {  // the ray enters the object here
      if (hit.distance > width + tolerance) return result;  // beyond the other jaw: a miss
      result.outcome = JawOutcome::kTouches;
      result.hit = hit;
      return result;
    }
  }
  result.outcome = JawOutcome::kStartsInside;
  return result;
}

}  // namespace

std::array<Eigen::Vector3d, 2> jawStarts(const JawSpec& jaw) {
  const Eigen::Vector3d half = 0.5 * jaw.width * jaw.axis;
  return {jaw.center - half, jaw.center + half};
}

JawClosure closeJaws(const SurfaceLocator& locator, const JawSpec& jaw) {
  const std::array<Eigen::Vector3d, 2> starts = jawStarts(jaw);
  const std::array<Eigen::Vector3d, 2> directions = {jaw.axis, -jaw.axis};
  std::array<JawResult, 2> jaws;
  for (int k = 0; k < 2; ++k) jaws[k] = closeOneJaw(locator, starts[k], directions[k], jaw.width);
  JawClosure closure;
  for (int k = 0; k < 2; ++k) {
    if (jaws[k].outcome != JawOutcome::kStartsInside) continue;
    closure.status = QualityStatus::kJawsCannotClose;
    closure.message = "jaw " + std::to_string(k) + " starts inside the object (the first surface crossing ahead of it, " +
                      number(jaws[k].first_distance) +
                      " along its closing direction, leaves the object): the object is wider than the jaw width " +
                      number(jaw.width) + " there";
    return closure;
  }
  for (int k = 0; k < 2; ++k) {
    if (jaws[k].outcome != JawOutcome::kMisses) continue;
    closure.status = QualityStatus::kJawsMiss;
    closure.message = "the jaws miss the object: jaw " + std::to_string(k) + " meets no surface within the width " +
                      number(jaw.width);
    return closure;
  }
  for (int k = 0; k < 2; ++k) {
    closure.contacts[k] = Contact{jaws[k].hit.point.position, jaws[k].hit.point.normal};
    closure.travel[k] = std::max(0.0, jaws[k].hit.distance);
  }
  return closure;
}

}  // namespace graspq
