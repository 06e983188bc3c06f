#include "graspq/hull/convex_hull_names.h"

#include <array>

namespace graspq {
namespace {

constexpr std::array<NamedValue<ConvexHullStatus>, 5> kConvexHullStatusNames{{
    {ConvexHullStatus::kOk, "ok"},
    {ConvexHullStatus::kRankDeficient, "rank_deficient"},
    {ConvexHullStatus::kQhullError, "qhull_error"},
    {ConvexHullStatus::kFacetLimit, "facet_limit"},
    {ConvexHullStatus::kTimeLimit, "time_limit"},
}};

}  // namespace

std::span<const NamedValue<ConvexHullStatus>> convexHullStatusNames() { return kConvexHullStatusNames; }
std::string_view toString(ConvexHullStatus status) { return nameOf(convexHullStatusNames(), status); }

}  // namespace graspq
