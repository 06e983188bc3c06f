#include "graspq/grasp/jaw.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "graspq/mesh/closest_point.h"
#include "../common.h"

namespace graspq {

using detail::formatNumber;

namespace {

enum class JawOutcome { kTouches, kMisses, kStartsInside };

struct JawResult {
  JawOutcome outcome = JawOutcome::kMisses;
  RayHit hit;                   // kTouches: the contact, its distance from this jaw's start
  double first_distance = 0.0;  // kStartsInside: the first crossing's distance from this jaw's start
};

/// Jaw k from the crossings `hits` of the one ray from jaw 0's start along the axis (ascending
/// distance t, equal t by triangle index). Jaw 0 looks at them in order, jaw 1 (distance w - t,
/// closing along -axis) backwards from its start at t = w: the same crossings a ray of its own
/// would find, without a second ray cast.
JawResult readJaw(const std::vector<RayHit>& hits, const Eigen::Vector3d& axis, double width, double tolerance, int k) {
  JawResult result;
  const double facing = k == 0 ? -1.0 : 1.0;  // sign of normal . axis where the jaw enters the object
  if (k == 0) {
    if (hits.empty()) return result;
    // Inside or outside is read from the first crossing ahead, however far: a jaw inside a large
    // object may cross nothing within the width.
    const double first = hits.front().distance;
    result.first_distance = first;
    for (const RayHit& hit : hits) {
      if (hit.distance > first + tolerance) break;
      if (facing * hit.point.normal.dot(axis) > 0.0) {  // the ray enters the object here
        if (hit.distance > width + tolerance) return result;  // beyond the other jaw: a miss
        result.outcome = JawOutcome::kTouches;
        result.hit = hit;
        return result;
      }
    }
    result.outcome = JawOutcome::kStartsInside;
    return result;
  }
  // Jaw 1: the crossings before its start (t < w + tol), nearest to it first. With none, the
  // segment between the jaws crosses no surface: jaw 1 is where jaw 0 is (readJaw(0) decides
  // whether that is inside), so it misses.
  std::size_t end = 0;
  while (end < hits.size() && hits[end].distance <= width + tolerance) ++end;
  if (end == 0) return result;
  const double first = hits[end - 1].distance;  // the nearest to jaw 1
  result.first_distance = width - first;
  std::size_t begin = end;
  while (begin > 0 && hits[begin - 1].distance >= first - tolerance) --begin;
  for (std::size_t i = begin; i < end; ++i) {  // equal distances: lowest triangle index first
    if (facing * hits[i].point.normal.dot(axis) > 0.0) {
      result.outcome = JawOutcome::kTouches;
      result.hit = hits[i];
      result.hit.distance = width - hits[i].distance;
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
  const double tolerance = 1e-9 * jaw.width;
  const std::vector<RayHit> hits = locator.rayHits(starts[0], jaw.axis, -tolerance);
  const std::array<JawResult, 2> jaws = {readJaw(hits, jaw.axis, jaw.width, tolerance, 0),
                                         readJaw(hits, jaw.axis, jaw.width, tolerance, 1)};
  JawClosure closure;
  for (int k = 0; k < 2; ++k) {
    if (jaws[k].outcome != JawOutcome::kStartsInside) continue;
    closure.status = QualityStatus::kJawsCannotClose;
    closure.message = "jaw " + std::to_string(k) + " starts inside the object (the first surface crossing ahead of it, " +
                      formatNumber(jaws[k].first_distance) +
                      " along its closing direction, leaves the object): the object is wider than the jaw width " +
                      formatNumber(jaw.width) + " there";
    return closure;
  }
  for (int k = 0; k < 2; ++k) {
    if (jaws[k].outcome != JawOutcome::kMisses) continue;
    closure.status = QualityStatus::kJawsMiss;
    closure.message = "the jaws miss the object: jaw " + std::to_string(k) + " meets no surface within the width " +
                      formatNumber(jaw.width);
    return closure;
  }
  for (int k = 0; k < 2; ++k) {
    closure.contacts[k] = Contact{jaws[k].hit.point.position, jaws[k].hit.point.normal};
    closure.travel[k] = std::max(0.0, jaws[k].hit.distance);
  }
  return closure;
}

}  // namespace graspq
