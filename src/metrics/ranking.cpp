#include "graspq/metrics/ranking.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <string>
#include <tuple>

#include "graspq/types.h"

namespace graspq {
namespace {

/// Sum over runs of equal values (by `equal` on consecutive sorted items) of t (t - 1) / 2.
template <class Equal>
std::uint64_t tiedPairs(std::size_t n, Equal&& equal) {
  std::uint64_t ties = 0;
  std::size_t run = 1;
  for (std::size_t i = 1; i <= n; ++i) {
    if (i < n && equal(i - 1, i)) {
      ++run;
    } else {
      ties += static_cast<std::uint64_t>(run) * (run - 1) / 2;
      run = 1;
    }
  }
  return ties;
}

/// Sorts `items` by key[item] ascending (stable, bottom-up merge sort) and returns the number of
/// exchanges: pairs (i before j) with key[i] > key[j] strictly.
std::uint64_t mergeSortCountingExchanges(std::vector<std::size_t>& items, std::span<const double> key) {
  const std::size_t n = items.size();
  std::vector<std::size_t> buffer(n);
  std::uint64_t exchanges = 0;
  for (std::size_t width = 1; width < n; width *= 2) {
    for (std::size_t lo = 0; lo < n; lo += 2 * width) {
      const std::size_t mid = std::min(lo + width, n), hi = std::min(lo + 2 * width, n);
      std::size_t i = lo, j = mid, out = lo;
      while (i < mid && j < hi) {
        if (key[items[j]] < key[items[i]]) {
          exchanges += mid - i;  // items[j] jumps over every remaining item of the left run
          buffer[out++] = items[j++];
        } else {
          buffer[out++] = items[i++];
        }
      }
      while (i < mid) buffer[out++] = items[i++];
      while (j < hi) buffer[out++] = items[j++];
    }
    items.swap(buffer);
  }
  return exchanges;
}

void checkPaired(std::span<const double> x, std::span<const double> y, bool positive) {
  if (x.size() != y.size()) {
    throw InputError("ranking: " + std::to_string(x.size()) + " values against " + std::to_string(y.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || (positive && !(x[i] > 0.0 && y[i] > 0.0))) {
      throw InputError("ranking: value " + std::to_string(i) + " is not " + (positive ? "finite and > 0" : "finite"));
    }
  }
}

}  // namespace

KendallTau kendallTau(std::span<const double> x, std::span<const double> y) {
  checkPaired(x, y, false);
  KendallTau out;
  const std::size_t n = x.size();
  out.n = n;
  out.pairs = static_cast<std::uint64_t>(n) * (n > 0 ? n - 1 : 0) / 2;
  if (n < 2) return out;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::tie(x[a], y[a]) < std::tie(x[b], y[b]); });
  out.ties_x = tiedPairs(n, [&](std::size_t a, std::size_t b) { return x[order[a]] == x[order[b]]; });
  out.ties_both = tiedPairs(
      n, [&](std::size_t a, std::size_t b) { return x[order[a]] == x[order[b]] && y[order[a]] == y[order[b]]; });
  out.discordant = mergeSortCountingExchanges(order, y);
  out.ties_y = tiedPairs(n, [&](std::size_t a, std::size_t b) { return y[order[a]] == y[order[b]]; });
  out.concordant = out.pairs - out.ties_x - out.ties_y + out.ties_both - out.discordant;
  // One square root of the product: exact when n0 - n1 = n0 - n2, so that tau_b = 1 exactly for
  // identical rankings.
  const double denominator =
      std::sqrt(static_cast<double>(out.pairs - out.ties_x) * static_cast<double>(out.pairs - out.ties_y));
  if (denominator > 0.0) {
    out.tau_b = (static_cast<double>(out.concordant) - static_cast<double>(out.discordant)) / denominator;
  }
  return out;
}

std::vector<std::size_t> descendingRanks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  std::vector<std::size_t> ranks(values.size());
  for (std::size_t position = 0; position < order.size(); ++position) {
    const bool tied = position > 0 && values[order[position]] == values[order[position - 1]];
    ranks[order[position]] = tied ? ranks[order[position - 1]] : position + 1;
  }
  return ranks;
}

std::vector<DiscordantPair> mostDiscordantPairs(std::span<const double> x, std::span<const double> y,
                                                std::size_t count) {
  checkPaired(x, y, true);
  if (count == 0) return {};
  const std::size_t n = x.size();
  std::vector<double> lx(n), ly(n);
  for (std::size_t i = 0; i < n; ++i) {
    lx[i] = std::log(x[i]);
    ly[i] = std::log(y[i]);
  }
  // "Better" = larger discordance, then smaller indices: the heap's top is the worst kept pair.
  auto better = [](const DiscordantPair& a, const DiscordantPair& b) {
    if (a.discordance != b.discordance) return a.discordance > b.discordance;
    return std::tie(a.preferred_by_x, a.preferred_by_y) < std::tie(b.preferred_by_x, b.preferred_by_y);
  };
  std::priority_queue<DiscordantPair, std::vector<DiscordantPair>, decltype(better)> kept(better);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (!((dx > 0.0 && dy < 0.0) || (dx < 0.0 && dy > 0.0))) continue;
      DiscordantPair pair;
      pair.preferred_by_x = dx > 0.0 ? i : j;
      pair.preferred_by_y = dx > 0.0 ? j : i;
      pair.log_ratio_x = lx[pair.preferred_by_x] - lx[pair.preferred_by_y];
      pair.log_ratio_y = ly[pair.preferred_by_y] - ly[pair.preferred_by_x];
      // Distinct doubles can have equal logarithms: such a pair is discordant with discordance 0.
      pair.discordance = std::sqrt(std::max(0.0, pair.log_ratio_x) * std::max(0.0, pair.log_ratio_y));
      if (kept.size() < count) {
        kept.push(pair);
      } else if (better(pair, kept.top())) {
        kept.pop();
        kept.push(pair);
      }
    }
  }
  std::vector<DiscordantPair> out;
  while (!kept.empty()) {
    out.push_back(kept.top());
    kept.pop();
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace graspq
