/// @file
/// @brief Comparing two grasp rankings (Q1 against Q_OWS, Fig. 6 of Liu and Carpin's OWS paper, CASE 2015): Kendall's
/// tau-b with ties, and the pairs of grasps the two metrics order most differently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace graspq {

/// Kendall's rank correlation of paired values (x_i, y_i), i = 1..n, with ties (tau-b).
/// With n0 = n(n-1)/2 pairs, n1 pairs tied in x, n2 pairs tied in y (ties are exact equality),
/// C concordant pairs (x and y ordered alike, neither tied) and D discordant ones:
///   tau_b = (C - D) / sqrt((n0 - n1) (n0 - n2)),
/// undefined (NaN) when n < 2 or either variable is constant.
struct KendallTau {
  std::size_t n = 0;
  std::uint64_t pairs = 0;       ///< n0
  std::uint64_t ties_x = 0;      ///< n1: pairs with x_i = x_j (including those also tied in y)
  std::uint64_t ties_y = 0;      ///< n2: pairs with y_i = y_j (including those also tied in x)
  std::uint64_t ties_both = 0;   ///< n3: pairs tied in both
  std::uint64_t concordant = 0;  ///< C
  std::uint64_t discordant = 0;  ///< D
  double tau_b = std::numeric_limits<double>::quiet_NaN();
};

/// Kendall's tau-b by Knight's algorithm (J. Am. Stat. Assoc. 61, 1966), O(n log n): sort by
/// (x, y), count the ties in x and in (x, y) from runs, then merge-sort by y counting the exchanges,
/// which are exactly the discordant pairs (pairs tied in x are already in y order, and pairs tied in
/// y are not exchanged); the ties in y come from the runs of the y-sorted result.
/// @throws InputError if the spans differ in length or a value is not finite.
KendallTau kendallTau(std::span<const double> x, std::span<const double> y);

/// Competition ranks by decreasing value ("1224"): rank 1 is the largest; equal values share the
/// smallest rank of their group.
std::vector<std::size_t> descendingRanks(std::span<const double> values);

/// A pair of items that two positive metrics order in opposite directions.
struct DiscordantPair {
  std::size_t preferred_by_x = 0;  ///< the item with the larger x (and the smaller y)
  std::size_t preferred_by_y = 0;  ///< the item with the larger y (and the smaller x)
  double log_ratio_x = 0.0;        ///< ln(x[preferred_by_x] / x[preferred_by_y]) > 0
  double log_ratio_y = 0.0;        ///< ln(y[preferred_by_y] / y[preferred_by_x]) > 0
  /// sqrt(log_ratio_x * log_ratio_y): the geometric mean of the factors (in log units) by which
  /// each metric prefers its own choice. Dimensionless, independent of the metrics' units and
  /// scales (so of the torque scale of Q1), large only when both metrics disagree strongly.
  double discordance = 0.0;
};

/// The `count` discordant pairs (x_i - x_j and y_i - y_j of opposite signs, neither zero) of
/// largest discordance, largest first; ties by the smaller (preferred_by_x, preferred_by_y).
/// O(n^2) pairs with a bounded heap: meant for n up to about 10^4.
/// @throws InputError if the spans differ in length or a value is not finite and > 0.
std::vector<DiscordantPair> mostDiscordantPairs(std::span<const double> x, std::span<const double> y,
                                                std::size_t count);

}  // namespace graspq
