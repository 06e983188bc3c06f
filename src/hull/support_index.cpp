#include "graspq/hull/support_index.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>

namespace graspq {

SupportIndex::SupportIndex(const Eigen::Ref<const WrenchPoints>& points, const SupportIndexOptions& options)
    : options_(options) {
  if (options_.leaf_size < 1) throw InputError("SupportIndex: leaf_size must be >= 1");
  if (points.rows() == 0) throw InputError("SupportIndex: empty point set");
  const int n = static_cast<int>(points.rows());
  order_.resize(static_cast<std::size_t>(n));
  std::iota(order_.begin(), order_.end(), 0);
  points_ = points.transpose();  // original order for now; permuted after the build
  // v . n is a sum of 6 rounded products: its rounding is far below 1e-12 (F |a| + T |b|).
  norm_.force = points.leftCols<3>().rowwise().norm().maxCoeff();
  norm_.torque = norm_.torque_scale = points.rightCols<3>().rowwise().norm().maxCoeff();
  nodes_.reserve(static_cast<std::size_t>(4 * n / options_.leaf_size + 4));
  build(0, n, 0);
  Eigen::Matrix<double, 6, Eigen::Dynamic> permuted(6, n);
  for (int i = 0; i < n; ++i) permuted.col(i) = points_.col(order_[static_cast<std::size_t>(i)]);
  points_.swap(permuted);
  position_.resize(order_.size());
  for (int i = 0; i < n; ++i) position_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])] = i;
  // The cut for upperBound: the nodes at depth 6 (or leaves above it), breadth first.
  std::vector<int> level{0};
  for (int depth = 0; depth < 6; ++depth) {
    std::vector<int> next;
    for (int node : level) {
      const Node& x = nodes_[static_cast<std::size_t>(node)];
      if (x.left < 0) {
        next.push_back(node);
      } else {
        next.push_back(x.left);
        next.push_back(x.right);
      }
    }
    level.swap(next);
  }
  cut_ = level;
}

int SupportIndex::build(int begin, int end, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.begin = begin;
  node.end = end;
  node.lo.setConstant(std::numeric_limits<double>::infinity());
  node.hi.setConstant(-std::numeric_limits<double>::infinity());
  for (int i = begin; i < end; ++i) {
    const auto p = points_.col(order_[static_cast<std::size_t>(i)]);
    node.lo = node.lo.cwiseMin(p);
    node.hi = node.hi.cwiseMax(p);
  }
  node.centre = 0.5 * (node.lo + node.hi);
  node.radius = 0.0;
  for (int i = begin; i < end; ++i) {
    node.radius = std::max(node.radius, (points_.col(order_[static_cast<std::size_t>(i)]) - node.centre).norm());
  }
  if (end - begin > options_.leaf_size) {
    // Split at the median of the widest coordinate.
    int axis = 0;
    (node.hi - node.lo).maxCoeff(&axis);
    const int middle = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                     [&](int a, int b) { return points_(axis, a) < points_(axis, b); });
    node.left = build(begin, middle, depth + 1);
    node.right = build(middle, end, depth + 1);
  }
  nodes_[static_cast<std::size_t>(index)] = node;
  return index;
}

double SupportIndex::bound(const Node& node, const Wrench& n) const {
  const double box = n.cwiseProduct(node.lo).cwiseMax(n.cwiseProduct(node.hi)).sum();
  const double ball = node.centre.dot(n) + node.radius * n.norm();
  // Rounding: the bound and a point's dot product are computed differently; a relative slack keeps
  // the bound an upper bound of the computed dot products too.
  const double b = std::min(box, ball);
  return b + 1e-14 * (std::abs(b) + n.cwiseAbs().dot(node.hi.cwiseAbs().cwiseMax(node.lo.cwiseAbs())));
}

double SupportIndex::pointValue(int point, const Wrench& direction) const {
  return points_.col(position_[static_cast<std::size_t>(point)]).dot(direction);
}

SupportBound SupportIndex::query(const Wrench& n, std::size_t node_budget, int hint) const {
  SupportBound result{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  if (hint >= 0 && static_cast<std::size_t>(hint) < position_.size()) {
    result.lower = points_.col(position_[static_cast<std::size_t>(hint)]).dot(n);
    result.argmax = hint;
  }
  using Entry = std::pair<double, int>;  // (bound, node)
  std::priority_queue<Entry> frontier;
  frontier.emplace(bound(nodes_[0], n), 0);
  while (!frontier.empty()) {
    const auto [b, index] = frontier.top();
    if (b <= result.lower) {  // nothing left can beat the best point: exact
      result.upper = result.lower;
      return result;
    }
    if (node_budget > 0 && result.nodes_visited >= node_budget) {
      result.upper = std::max(b, result.lower);
      return result;
    }
    frontier.pop();
    ++result.nodes_visited;
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (node.left < 0) {
      const auto block = points_.middleCols(node.begin, node.end - node.begin);
      Eigen::Index best = 0;
      const double value = (n.transpose() * block).maxCoeff(&best);
      result.points_scanned += static_cast<std::size_t>(node.end - node.begin);
      if (value > result.lower) {
        result.lower = value;
        result.argmax = order_[static_cast<std::size_t>(node.begin + best)];
      }
    } else {
      for (int child : {node.left, node.right}) {
        const double child_bound = bound(nodes_[static_cast<std::size_t>(child)], n);
        if (child_bound > result.lower) frontier.emplace(child_bound, child);
      }
    }
  }
  result.upper = result.lower;
  return result;
}

double SupportIndex::upperBound(const Wrench& n) const {
  double upper = -std::numeric_limits<double>::infinity();
  for (int node : cut_) upper = std::max(upper, bound(nodes_[static_cast<std::size_t>(node)], n));
  return upper;
}

double SupportIndex::magnitude() const {
  return nodes_[0].hi.cwiseAbs().cwiseMax(nodes_[0].lo.cwiseAbs()).sum();
}

std::size_t SupportIndex::memoryBytes() const {
  return static_cast<std::size_t>(points_.size()) * sizeof(double) + 2 * order_.size() * sizeof(int) +
         nodes_.size() * sizeof(Node) + cut_.size() * sizeof(int);
}

}  // namespace graspq
