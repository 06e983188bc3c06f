/// @file
/// @brief Points sampled on a mesh surface, uniformly by area, with the face's outward normal.
#pragma once

#include <random>
#include <vector>

#include "graspq/mesh/mass_properties.h"

namespace graspq {

/// A point on the surface and the outward unit normal of the triangle it lies on.
struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  int triangle = -1;
};

/// Samples points uniformly by area (a triangle is chosen with probability proportional to its
/// area, then a uniform point in it). Zero-area triangles are never chosen. Deterministic for a
/// given generator state.
class SurfaceSampler {
 public:
  SurfaceSampler(const TriangleMesh& mesh, const MeshProperties& properties);
  SurfacePoint sample(std::mt19937_64& random) const;

 private:
  const TriangleMesh& mesh_;
  const MeshProperties& properties_;
  std::vector<double> cumulative_area_;  // prefix sums of triangle areas
};

}  // namespace graspq
