/// @file
/// @brief The ellipsoid approximation of the object wrench space (Borst, Fischer and Hirzinger,
/// "Grasp planning: how to choose a suitable task wrench space", ICRA 2004), used by the seed
/// paper's Fig. 5 (methods `ellipsoid-qhull`, `ellipsoid-partial`; docs/design.md section 2).
///
/// The OWS points v_i are replaced by the minimum-volume ellipsoid centred at the origin that
/// encloses them, E = {x : x^T A x <= 1}, i.e. the minimum-volume enclosing ellipsoid (MVEE) of
/// the symmetric set {+-v_i} (which is centred at the origin by symmetry and uniqueness). The
/// grasp metric is then the largest inflation of E inside the GWS,
///
///     Q_E = max { t >= 0 : t E inside GWS } = min_j o_j / h_E(n_j),  h_E(n) = sqrt(n^T A^-1 n).
///
/// Because E encloses every OWS point, h_E >= h_OWS and Q_E <= Q_OWS: the approximation is
/// conservative. It is approximate by design (E is larger than the OWS), and results say so.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "graspq/metrics/brute_force.h"
#include "graspq/metrics/grasp_quality.h"
#include "graspq/types.h"
#include "graspq/wrench/enclosing_ellipsoid.h"

namespace graspq {

/// h_E(n_j) = sqrt(n_j^T A^-1 n_j) for each row n_j of `normals`.
/// @throws InputError unless the ellipsoid is valid().
Eigen::VectorXd ellipsoidSupportFunction(const OriginEllipsoid& ellipsoid,
                                         const Eigen::Ref<const WrenchPoints>& normals);

/// Method "ellipsoid-qhull": the full GWS by qhull (convexHull6), force closure by the rule of
/// every method (fullHullClosure), then qellipsoid = Q_E = min_j o_j / h_E(n_j), and q1 =
/// min_j o_j (free from the same hull, in the torque scaling of the GWS points given); qows is
/// not computed (0).
/// @param gws        GWS points, torques divided by the same torque scale as the OWS points
///                   the ellipsoid was computed from (Q_E is invariant under that scale, since
///                   the MVEE is covariant under linear maps: MVEE(L P) = L MVEE(P)).
/// @param ellipsoid  from minimumVolumeEnclosingEllipsoid() of the OWS points; if it is not
///                   valid() the status is kDegenerateInput. An iteration-limit ellipsoid is
///                   used (it still encloses the OWS) and the message says so.
GraspQuality ellipsoidQualityFullHull(const Eigen::Ref<const WrenchPoints>& gws,
                                          const OriginEllipsoid& ellipsoid,
                                          const BruteForceOptions& options = {});

}  // namespace graspq
