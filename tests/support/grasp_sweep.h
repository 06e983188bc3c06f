// Random grasps for the exactness sweeps (tests/metrics/methods_agreement_test.cpp and the soak
// program): contacts uniform by area with face normals, and hand-made degenerate variants.
#pragma once

#include <cstddef>
#include <random>
#include <string_view>
#include <vector>

#include "graspq/mesh/surface_sampling.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq::testing {

/// The degenerate grasp shapes the exactness sweep tries; kNone is a plain random grasp.
enum class Degeneracy { kNone, kTwoContacts, kCoplanar, kRepeated, kParallelNormals, kOnePoint };

std::string_view toString(Degeneracy degeneracy);

/// n contacts sampled by `sampler`, then made degenerate:
/// - kTwoContacts: only the first two contacts are kept;
/// - kCoplanar: positions projected onto the plane through the first three contacts (normals kept);
/// - kRepeated: the second half of the contacts repeats the first;
/// - kParallelNormals: every contact takes the first contact's normal, or its opposite;
/// - kOnePoint: every contact sits at the first contact's position (normals kept).
std::vector<Contact> sweepGrasp(const SurfaceSampler& sampler, int n, Degeneracy degeneracy, std::mt19937_64& random);

/// The number of grasps of a sweep: the environment variable `variable` when it is set (a longer
/// run on demand, e.g. GRASPQ_CONTACT_MODEL_GRASPS=5000), else `fallback`.
std::size_t sweepSize(const char* variable, std::size_t fallback);

}  // namespace graspq::testing
