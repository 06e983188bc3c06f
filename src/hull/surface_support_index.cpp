#include "graspq/hull/surface_support_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace graspq {

SurfaceSupportIndex::SurfaceSupportIndex(const Eigen::Ref<const WrenchPoints>& points, int cone_edges,
                                         const Eigen::Ref<const Points3>& arms,
                                         const SurfaceSupportIndexOptions& options)
    : options_(options), d_(cone_edges) {
  if (options_.leaf_vertices < 1) throw InputError("SurfaceSupportIndex: leaf_vertices must be >= 1");
  if (cone_edges < 1) throw InputError("SurfaceSupportIndex: cone_edges must be >= 1");
  if (arms.rows() == 0) throw InputError("SurfaceSupportIndex: empty point set");
  if (points.rows() != arms.rows() * cone_edges) {
    throw InputError("SurfaceSupportIndex: " + std::to_string(points.rows()) + " points for " +
                     std::to_string(arms.rows()) + " vertices of " + std::to_string(cone_edges) + " cone edges");
  }
  // The bound is only valid for points of the form (f, r x f) with |f| = 1: check it.
  for (Eigen::Index k = 0; k < arms.rows(); ++k) {
    const Eigen::Vector3d r = arms.row(k).transpose();
    for (int j = 0; j < d_; ++j) {
      const Wrench w = points.row(k * d_ + j).transpose();
      const Eigen::Vector3d f = w.head<3>();
      const double torque_error = (r.cross(f) - w.tail<3>()).norm();
      if (std::abs(f.norm() - 1.0) > 1e-9 || torque_error > 1e-9 * (1.0 + r.norm())) {
        throw InputError("SurfaceSupportIndex: point " + std::to_string(k * d_ + j) +
                         " is not (f, r x f) with a unit force f");
      }
    }
  }
  const int vertex_count = static_cast<int>(arms.rows());
  // Each vertex's mean edge direction (its inward normal), for the splits; freed after the build.
  mean_edges_.resize(3, vertex_count);
  for (int k = 0; k < vertex_count; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j = 0; j < d_; ++j) mean += points.row(k * d_ + j).head<3>().transpose();
    mean_edges_.col(k) = mean.normalized();
  }
  std::vector<int> vertices(static_cast<std::size_t>(vertex_count));
  std::iota(vertices.begin(), vertices.end(), 0);
  nodes_.reserve(static_cast<std::size_t>(4 * vertex_count / options_.leaf_vertices + 4));
  build(vertices, 0, vertex_count, points, arms);
  mean_edges_.resize(3, 0);

  points_.resize(6, points.rows());
  order_.resize(static_cast<std::size_t>(points.rows()));
  position_.resize(order_.size());
  for (int k = 0; k < vertex_count; ++k) {
    for (int j = 0; j < d_; ++j) {
      const int original = vertices[static_cast<std::size_t>(k)] * d_ + j;
      const int position = k * d_ + j;
      points_.col(position) = points.row(original).transpose();
      order_[static_cast<std::size_t>(position)] = original;
      position_[static_cast<std::size_t>(original)] = position;
    }
  }
}

int SurfaceSupportIndex::build(std::vector<int>& vertices, int begin, int end, const Eigen::Ref<const WrenchPoints>& points,
                               const Eigen::Ref<const Points3>& arms) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.begin = begin;
  node.end = end;
  // Ball around the arms: centre of their bounding box.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d edge_sum = Eigen::Vector3d::Zero();
  for (int i = begin; i < end; ++i) {
    const int k = vertices[static_cast<std::size_t>(i)];
    lo = lo.cwiseMin(arms.row(k).transpose());
    hi = hi.cwiseMax(arms.row(k).transpose());
    for (int j = 0; j < d_; ++j) edge_sum += points.row(k * d_ + j).head<3>().transpose();
  }
  node.centre = 0.5 * (lo + hi);
  node.radius = 0.0;
  for (int i = begin; i < end; ++i) {
    node.radius = std::max(node.radius, (arms.row(vertices[static_cast<std::size_t>(i)]).transpose() - node.centre).norm());
  }
  // Cone around the edges: axis along their mean, half-angle to the farthest edge.
  node.cos_beta = -1.0;
  node.axis = Eigen::Vector3d::UnitX();
  if (edge_sum.norm() > 1e-9 * (end - begin) * d_) {
    node.axis = edge_sum.normalized();
    node.cos_beta = 1.0;
    for (int i = begin; i < end; ++i) {
      const int k = vertices[static_cast<std::size_t>(i)];
      for (int j = 0; j < d_; ++j) {
        const Eigen::Vector3d f = points.row(k * d_ + j).head<3>().transpose().normalized();
        node.cos_beta = std::min(node.cos_beta, node.axis.dot(f));
      }
    }
    // Rounding in the dot products above: widen the cone slightly.
    node.cos_beta = std::max(-1.0, node.cos_beta - 1e-12);
  }
  node.sin_beta = std::sqrt(std::max(0.0, 1.0 - node.cos_beta * node.cos_beta));

  if (end - begin > options_.leaf_vertices) {
    // Split at the median of the widest coordinate of (arm, scale * mean edge direction): patches
    // that are small in position and in normal give tight bounds. The scale weighs an angle of
    // one radian like the half-size of the patch's bounding box.
    const double scale = 0.5 * (hi - lo).maxCoeff();
    auto coordinate = [&](int k, int axis) {
      return axis < 3 ? arms(k, axis) : scale * mean_edges_(axis - 3, k);
    };
    int axis = 0;
    double widest = -1.0;
    for (int a = 0; a < 6; ++a) {
      double low = std::numeric_limits<double>::infinity(), high = -low;
      for (int i = begin; i < end; ++i) {
        const double x = coordinate(vertices[static_cast<std::size_t>(i)], a);
        low = std::min(low, x);
        high = std::max(high, x);
      }
      if (high - low > widest) {
        widest = high - low;
        axis = a;
      }
    }
    const int middle = begin + (end - begin) / 2;
    std::nth_element(vertices.begin() + begin, vertices.begin() + middle, vertices.begin() + end,
                     [&](int p, int q) { return coordinate(p, axis) < coordinate(q, axis); });
    node.left = build(vertices, begin, middle, points, arms);
    node.right = build(vertices, middle, end, points, arms);
  }
  nodes_[static_cast<std::size_t>(index)] = node;
  return index;
}

double SurfaceSupportIndex::bound(const Node& node, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  double b_norm) const {
  const Eigen::Vector3d g0 = a + b.cross(node.centre);
  const double g_norm = g0.norm();
  const double g_axis = node.axis.dot(g0);
  // |g0| cos(max(0, theta0 - beta)) without trigonometry.
  const double cone = g_axis >= g_norm * node.cos_beta
                          ? g_norm
                          : g_axis * node.cos_beta + std::sqrt(std::max(0.0, g_norm * g_norm - g_axis * g_axis)) * node.sin_beta;
  const double value = cone + b_norm * node.radius;
  // Rounding: the exact scan computes 6-D dot products; a relative slack keeps this an upper
  // bound of those computed values too.
  return value + 1e-12 * (g_norm + b_norm * (node.radius + node.centre.norm()) + a.norm());
}

SupportBound SurfaceSupportIndex::query(const Wrench& n, std::size_t node_budget, int hint) const {
  SupportBound result{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  if (hint >= 0 && static_cast<std::size_t>(hint) < position_.size()) {
    result.lower = points_.col(position_[static_cast<std::size_t>(hint)]).dot(n);
    result.argmax = hint;
  }
  const Eigen::Vector3d a = n.head<3>(), b = n.tail<3>();
  const double b_norm = b.norm();
  using Entry = std::pair<double, int>;  // (bound, node), a max-heap on bound
  thread_local std::vector<Entry> frontier;
  frontier.clear();
  frontier.emplace_back(bound(nodes_[0], a, b, b_norm), 0);
  while (!frontier.empty()) {
    const auto [top, index] = frontier.front();
    if (top <= result.lower) {  // nothing left can beat the best point: exact
      result.upper = result.lower;
      return result;
    }
    if (node_budget > 0 && result.nodes_visited >= node_budget) {
      result.upper = std::max(top, result.lower);
      return result;
    }
    std::pop_heap(frontier.begin(), frontier.end());
    frontier.pop_back();
    ++result.nodes_visited;
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (node.left < 0) {
      const auto block = points_.middleCols(node.begin * d_, (node.end - node.begin) * d_);
      Eigen::Index best = 0;
      const double value = (n.transpose() * block).maxCoeff(&best);
      result.points_scanned += static_cast<std::size_t>(block.cols());
      if (value > result.lower) {
        result.lower = value;
        result.argmax = order_[static_cast<std::size_t>(node.begin * d_ + best)];
      }
    } else {
      for (int child : {node.left, node.right}) {
        const double child_bound = bound(nodes_[static_cast<std::size_t>(child)], a, b, b_norm);
        if (child_bound > result.lower) {
          frontier.emplace_back(child_bound, child);
          std::push_heap(frontier.begin(), frontier.end());
        }
      }
    }
  }
  result.upper = result.lower;
  return result;
}

std::size_t SurfaceSupportIndex::memoryBytes() const {
  return static_cast<std::size_t>(points_.size()) * sizeof(double) + 2 * order_.size() * sizeof(int) +
         nodes_.size() * sizeof(Node);
}

}  // namespace graspq
