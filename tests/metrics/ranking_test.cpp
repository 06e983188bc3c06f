// Kendall's tau-b (Knight's O(n log n) algorithm) against hand-computed examples and an O(n^2)
// reference, and the most discordant pairs against a plain enumeration.
#include "graspq/metrics/ranking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "graspq/types.h"

namespace graspq {
namespace {

/// The definition, pair by pair.
KendallTau quadraticTau(const std::vector<double>& x, const std::vector<double>& y) {
  KendallTau t;
  t.n = x.size();
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      ++t.pairs;
      const bool tx = x[i] == x[j], ty = y[i] == y[j];
      t.ties_x += tx;
      t.ties_y += ty;
      t.ties_both += tx && ty;
      if (tx || ty) continue;
      ((x[i] < x[j]) == (y[i] < y[j]) ? t.concordant : t.discordant) += 1;
    }
  }
  const double denominator =
      std::sqrt(static_cast<double>(t.pairs - t.ties_x) * static_cast<double>(t.pairs - t.ties_y));
  if (denominator > 0.0)
    t.tau_b = (static_cast<double>(t.concordant) - static_cast<double>(t.discordant)) / denominator;
  return t;
}

void expectSamePairCounts(const KendallTau& a, const KendallTau& b) {
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.pairs, b.pairs);
  EXPECT_EQ(a.ties_x, b.ties_x);
  EXPECT_EQ(a.ties_y, b.ties_y);
  EXPECT_EQ(a.ties_both, b.ties_both);
  EXPECT_EQ(a.concordant, b.concordant);
  EXPECT_EQ(a.discordant, b.discordant);
}

void expectSameCounts(const KendallTau& a, const KendallTau& b) {
  expectSamePairCounts(a, b);
  if (std::isnan(b.tau_b)) {
    EXPECT_TRUE(std::isnan(a.tau_b));
  } else {
    EXPECT_NEAR(a.tau_b, b.tau_b, 1e-14);
  }
}

TEST(KendallTau, HandComputedExamples) {
  // Identical and reversed orders.
  EXPECT_DOUBLE_EQ(kendallTau(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{10, 20, 30, 40, 50}).tau_b, 1.0);
  EXPECT_DOUBLE_EQ(kendallTau(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{5, 4, 3, 2, 1}).tau_b, -1.0);

  // x = 12 2 1 12 2, y = 1 4 7 1 0: pairs (0,3) tied in both, (1,4) tied in x; concordant (0,4),
  // (3,4); the other six discordant. tau_b = (2 - 6) / sqrt((10 - 2)(10 - 1)) = -4 / sqrt(72).
  const KendallTau a = kendallTau(std::vector<double>{12, 2, 1, 12, 2}, std::vector<double>{1, 4, 7, 1, 0});
  expectSamePairCounts(
      a, {.n = 5, .pairs = 10, .ties_x = 2, .ties_y = 1, .ties_both = 1, .concordant = 2, .discordant = 6});
  EXPECT_NEAR(a.tau_b, -4.0 / std::sqrt(72.0), 1e-15);

  // x = 1 1 2 2 3, y = 1 2 1 2 3: ties in x (0,1), (2,3); in y (0,2), (1,3); discordant (1,2);
  // concordant (0,3), (0,4), (1,4), (2,4), (3,4). tau_b = (5 - 1) / sqrt(8 * 8) = 0.5.
  const KendallTau b = kendallTau(std::vector<double>{1, 1, 2, 2, 3}, std::vector<double>{1, 2, 1, 2, 3});
  expectSamePairCounts(
      b, {.n = 5, .pairs = 10, .ties_x = 2, .ties_y = 2, .ties_both = 0, .concordant = 5, .discordant = 1});
  EXPECT_DOUBLE_EQ(b.tau_b, 0.5);

  // x = 1 2 2 3, y = 1 3 2 4: one tie in x, five concordant pairs: 5 / sqrt(5 * 6).
  EXPECT_NEAR(kendallTau(std::vector<double>{1, 2, 2, 3}, std::vector<double>{1, 3, 2, 4}).tau_b, 5.0 / std::sqrt(30.0),
              1e-15);

  // A pair tied in both counts in n1, n2 and n3 and leaves tau_b = 1: 2 / sqrt(2 * 2).
  const KendallTau c = kendallTau(std::vector<double>{1, 1, 2}, std::vector<double>{5, 5, 6});
  EXPECT_EQ(c.ties_both, 1u);
  EXPECT_DOUBLE_EQ(c.tau_b, 1.0);

  // Undefined: fewer than two items, or a constant variable.
  EXPECT_TRUE(std::isnan(kendallTau(std::vector<double>{1}, std::vector<double>{2}).tau_b));
  EXPECT_TRUE(std::isnan(kendallTau(std::vector<double>{}, std::vector<double>{}).tau_b));
  EXPECT_TRUE(std::isnan(kendallTau(std::vector<double>{3, 3, 3}, std::vector<double>{1, 2, 3}).tau_b));
}

TEST(KendallTau, RejectsMismatchedOrNonFiniteInput) {
  EXPECT_THROW(kendallTau(std::vector<double>{1, 2}, std::vector<double>{1}), InputError);
  EXPECT_THROW(kendallTau(std::vector<double>{1, NAN}, std::vector<double>{1, 2}), InputError);
  EXPECT_THROW(mostDiscordantPairs(std::vector<double>{1, 0}, std::vector<double>{1, 2}, 1), InputError);
}

TEST(KendallTau, AgreesWithTheQuadraticDefinitionOnRandomData) {
  std::mt19937_64 random(42);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = std::uniform_int_distribution<std::size_t>(0, 400)(random);
    // Few distinct values in some trials (many ties), continuous values in others.
    const int levels = trial % 3 == 0 ? 1000000 : (trial % 3 == 1 ? 7 : 2);
    std::uniform_int_distribution<int> level(0, levels - 1);
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = level(random) * 0.1;
      // Correlated with x half the time.
      y[i] = trial % 2 == 0 ? level(random) * 0.3 : x[i] + (level(random) % 3) * 0.05;
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + " n " + std::to_string(n));
    expectSameCounts(kendallTau(x, y), quadraticTau(x, y));
  }
}

TEST(DescendingRanks, CompetitionRanking) {
  EXPECT_EQ(descendingRanks(std::vector<double>{0.5, 0.9, 0.5, 0.1}), (std::vector<std::size_t>{2, 1, 2, 4}));
  EXPECT_EQ(descendingRanks(std::vector<double>{}), std::vector<std::size_t>{});
}

TEST(MostDiscordantPairs, HandComputedExample) {
  // Every pair is discordant. (0,2): ln 3, ln 4 -> sqrt(ln 3 ln 4) = 1.234; (1,2): ln 2, ln 2 ->
  // 0.693; (0,1): ln 1.5, ln 2 -> 0.530.
  const std::vector<double> x = {3, 2, 1}, y = {1, 2, 4};
  const std::vector<DiscordantPair> pairs = mostDiscordantPairs(x, y, 5);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].preferred_by_x, 0u);
  EXPECT_EQ(pairs[0].preferred_by_y, 2u);
  EXPECT_NEAR(pairs[0].discordance, std::sqrt(std::log(3.0) * std::log(4.0)), 1e-15);
  EXPECT_NEAR(pairs[0].log_ratio_x, std::log(3.0), 1e-15);
  EXPECT_NEAR(pairs[0].log_ratio_y, std::log(4.0), 1e-15);
  EXPECT_EQ(pairs[1].preferred_by_x, 1u);
  EXPECT_NEAR(pairs[1].discordance, std::log(2.0), 1e-15);
  EXPECT_EQ(pairs[2].preferred_by_y, 1u);
  EXPECT_NEAR(pairs[2].discordance, std::sqrt(std::log(1.5) * std::log(2.0)), 1e-15);
  EXPECT_EQ(mostDiscordantPairs(x, y, 1).size(), 1u);
  EXPECT_TRUE(mostDiscordantPairs(x, y, 0).empty());
  // Concordant data has no discordant pair; ties are not discordant either.
  EXPECT_TRUE(mostDiscordantPairs(std::vector<double>{1, 2, 2}, std::vector<double>{1, 2, 1}, 3).empty());
}

TEST(MostDiscordantPairs, MatchesEnumerationAndIgnoresUnits) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> value(0.01, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 5 + static_cast<std::size_t>(trial) * 7;
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = value(random);
      y[i] = 0.5 * x[i] + 0.5 * value(random);
    }
    std::vector<DiscordantPair> all;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (x[i] > x[j] && y[i] < y[j]) {
          all.push_back({i, j, std::log(x[i] / x[j]), std::log(y[j] / y[i]),
                         std::sqrt(std::log(x[i] / x[j]) * std::log(y[j] / y[i]))});
        }
      }
    }
    std::sort(all.begin(), all.end(),
              [](const DiscordantPair& a, const DiscordantPair& b) { return a.discordance > b.discordance; });
    const std::size_t count = 6;
    const std::vector<DiscordantPair> top = mostDiscordantPairs(x, y, count);
    ASSERT_EQ(top.size(), std::min(count, all.size()));
    for (std::size_t k = 0; k < top.size(); ++k) {
      EXPECT_NEAR(top[k].discordance, all[k].discordance, 1e-12);
      EXPECT_GT(top[k].log_ratio_x, 0.0);
      EXPECT_GT(top[k].log_ratio_y, 0.0);
    }
    // Scaling a metric (units, torque scale) changes no pair.
    std::vector<double> scaled = x;
    for (double& v : scaled) v *= 123.0;
    const std::vector<DiscordantPair> again = mostDiscordantPairs(scaled, y, count);
    ASSERT_EQ(again.size(), top.size());
    for (std::size_t k = 0; k < top.size(); ++k) {
      EXPECT_EQ(again[k].preferred_by_x, top[k].preferred_by_x);
      EXPECT_EQ(again[k].preferred_by_y, top[k].preferred_by_y);
      EXPECT_NEAR(again[k].discordance, top[k].discordance, 1e-12);
    }
  }
}

}  // namespace
}  // namespace graspq
