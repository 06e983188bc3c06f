/// @file
/// @brief Method `paper`: Q_OWS by Algorithm 1 of Liu and Carpin, "A Fast Algorithm for Grasp
/// Quality Evaluation Using the Object Wrench Space" (IEEE CASE 2015), faithfully.
///
/// After the partial hull P of the GWS contains the origin, every OWS vertex v is associated with
/// the facet F of P through which its ray from the origin leaves P (the smallest positive
/// r = o_F / (v . n_F) over facets with v . n_F > 0), and each facet keeps r_min(F), the smallest
/// r of its associated vertices (+inf if none). The facet with the smallest r_min is expanded;
/// the vertices of every facet the expansion deleted (all visible facets, not only the expanded
/// one) are re-associated with the new facets only (a ray that left through a deleted facet
/// leaves the new hull through one of the new facets, since the kept facets did not change).
/// When the facet with the smallest r_min has an empty outside set, that r_min is Q_OWS.
/// The vertex set is V(CH(OWS)) (qhull over the OWS, as in the paper) or, equally exact, all OWS
/// points (a point inside CH(OWS) leaves later than some vertex).
#pragma once

#include "graspq/metrics/grasp_quality.h"
#include "graspq/metrics/support_method.h"
#include "graspq/types.h"

namespace graspq {

/// Q_OWS by Algorithm 1 (method "paper"). `ows_vertices` are the OWS points to associate (all OWS
/// points or V(CH(OWS))), torques scaled like the GWS. Force closure as `brute` decides it.
/// Reports facets_built. q1 is not computed.
GraspQuality paperQows(const Eigen::Ref<const WrenchPoints>& gws, const Eigen::Ref<const WrenchPoints>& ows_vertices,
                       const SupportMethodOptions& options = {});

}  // namespace graspq
