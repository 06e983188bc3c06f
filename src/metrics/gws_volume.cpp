#include "graspq/metrics/gws_volume.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>

#include <sstream>

namespace graspq {

GwsVolume gwsVolume(const Eigen::Ref<const WrenchPoints>& gws, const ConvexHullOptions& options) {
  GwsVolume out;
  const int rank = numericalRank(gws, options.rank_tolerance);
  if (rank < 6) {  // also every set of fewer than 7 points
    out.status = ConvexHullStatus::kRankDeficient;
    out.message = "points span " + std::to_string(rank) + " of 6 dimensions";
    return out;
  }
  const WrenchPoints contiguous = gws;
  std::ostringstream messages;
  try {
    orgQhull::Qhull qhull;
    qhull.setOutputStream(&messages);
    qhull.setErrorStream(&messages);
    qhull.runQhull("graspq", 6, static_cast<int>(contiguous.rows()), contiguous.data(), options.qhull_options.c_str());
    out.volume = qhull.volume();  // qh_getarea: the sum over facets of area x distance / 6
  } catch (const orgQhull::QhullError& error) {
    out.status = ConvexHullStatus::kQhullError;
    out.message = messages.str().empty() ? std::string(error.what()) : messages.str().substr(0, 400);
    out.volume = 0.0;
  }
  return out;
}

}  // namespace graspq
