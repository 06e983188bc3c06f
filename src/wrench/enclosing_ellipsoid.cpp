#include "graspq/wrench/enclosing_ellipsoid.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "graspq/hull/convex_hull.h"
#include "../common.h"

namespace graspq {

namespace {

using detail::kDim;
constexpr double kDimD = 6.0;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
/// Rows per block of the passes over all points (keeps the transposed copy in L1/L2).
constexpr Eigen::Index kBlock = 2048;
/// delta / max_i H_ii in the Newton system (H + delta I) du = g - nu 1 (WorkingSet::newtonStep):
/// keeps the factorization defined when H is singular, without changing well-posed steps.
constexpr double kNewtonRegularization = 1e-12;
/// Newton steps in a row when each one stops at u_i = 0 (an active-set loop), at most.
constexpr int kNewtonRepeats = 32;

void validateOptions(const EllipsoidOptions& options) {
  if (!(options.epsilon > 0.0 && options.epsilon < 1.0)) {
    throw InputError("ellipsoid: epsilon must be in (0, 1), got " + std::to_string(options.epsilon));
  }
  if (options.max_iterations < 0) throw InputError("ellipsoid: max_iterations must be >= 0");
  if (!(options.rank_tolerance >= 0.0 && options.rank_tolerance < 1.0)) {
    throw InputError("ellipsoid: rank_tolerance must be in [0, 1)");
  }
  if (options.working_set_growth < 1) throw InputError("ellipsoid: working_set_growth must be >= 1");
  if (options.refresh_interval < 1) throw InputError("ellipsoid: refresh_interval must be >= 1");
  if (options.newton_interval < 0) throw InputError("ellipsoid: newton_interval must be >= 0");
}

void validatePoints(const Eigen::Ref<const WrenchPoints>& points) {
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) {
      throw InputError("ellipsoid: point " + std::to_string(i) + " has a coordinate that is not finite");
    }
  }
}

/// The R factor of the N x 6 point matrix by blocked (tall-skinny) Householder QR: the singular
/// values of R are those of the points, without forming the squared Gram matrix.
Matrix6 rFactor(const Eigen::Ref<const WrenchPoints>& points) {
  Matrix6 r = Matrix6::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, 6> stack;
  for (Eigen::Index start = 0; start < points.rows(); start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, points.rows() - start);
    stack.resize(kDim + rows, kDim);
    stack.topRows(kDim) = r;
    stack.bottomRows(rows) = points.middleRows(start, rows);
    const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(stack);
    r = qr.matrixQR().topRows(kDim).triangularView<Eigen::Upper>();
  }
  return r;
}

/// Six points that span R^6 well: Gram-Schmidt with pivoting on the residual norm (the largest
/// residual first, the first index on ties). Assumes rank 6.
std::vector<int> spanningPoints(const Eigen::Ref<const WrenchPoints>& points) {
  Eigen::VectorXd residual = points.rowwise().squaredNorm();
  Matrix6 basis = Matrix6::Zero();  // orthonormal columns
  std::vector<int> chosen;
  for (int k = 0; k < kDim; ++k) {
    Eigen::Index best = 0;
    residual.maxCoeff(&best);
    Wrench q = points.row(best).transpose();
    for (int pass = 0; pass < 2; ++pass) {  // twice is enough (Kahan)
      q -= basis.leftCols(k) * (basis.leftCols(k).transpose() * q);
    }
    q.normalize();
    basis.col(k) = q;
    chosen.push_back(static_cast<int>(best));
    residual -= (points * q).cwiseAbs2();
    residual = residual.cwiseMax(0.0);
    for (int c : chosen) residual(c) = -1.0;  // never chosen twice
  }
  return chosen;
}

/// g_i = v_i^T M^-1 v_i for every point, blocked and coordinate-major so that it vectorizes.
void mahalanobisAll(const Eigen::Ref<const WrenchPoints>& points, const Matrix6& m_inverse, Eigen::VectorXd& g) {
  g.resize(points.rows());
  Eigen::Matrix<double, 6, Eigen::Dynamic> block, product;
  for (Eigen::Index start = 0; start < points.rows(); start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, points.rows() - start);
    block = points.middleRows(start, rows).transpose();
    product.noalias() = m_inverse * block;
    g.segment(start, rows) = block.cwiseProduct(product).colwise().sum().transpose();
  }
}

/// The Wolfe-Atwood iteration on a working set of points, with M(u)^-1 and g kept by rank-one
/// updates and refreshed from u.
class WorkingSet {
 public:
  void add(const Wrench& point, int index, double weight) {
    if (size_ == points_.rows()) points_.conservativeResize(std::max<Eigen::Index>(16, 2 * size_), Eigen::NoChange);
    if (size_ == weights_.size()) {
      weights_.conservativeResize(points_.rows());
      g_.conservativeResize(points_.rows());
    }
    points_.row(size_) = point.transpose();
    weights_(size_) = weight;
    g_(size_) = 0.0;
    indices_.push_back(index);
    ++size_;
  }

  /// M, its Cholesky factor, M^-1 and g from the weights. False if M is not positive definite.
  bool refresh() {
    const auto x = points_.topRows(size_);
    const Matrix6 m = x.transpose() * weights_.head(size_).asDiagonal() * x;
    llt_.compute(m);
    if (llt_.info() != Eigen::Success) return false;
    const Eigen::VectorXd diagonal = llt_.matrixL().toDenseMatrix().diagonal();
    if (!(diagonal.minCoeff() > 0.0) || !diagonal.allFinite()) return false;
    m_ = m;
    m_inverse_ = llt_.solve(Matrix6::Identity());
    m_inverse_ = (0.5 * (m_inverse_ + m_inverse_.transpose())).eval();
    g_.head(size_) = (x * m_inverse_).cwiseProduct(x).rowwise().sum();
    return true;
  }

  /// The larger of the two gaps of the stopping rule: eps_plus = max g / n - 1 and
  /// eps_minus = 1 - min_{u > 0} g / n.
  struct Gaps {
    double plus = 0.0, minus = 0.0;
    Eigen::Index toward = 0, away = -1;
  };
  Gaps gaps() const {
    Gaps gaps;
    double max_g = -std::numeric_limits<double>::infinity();
    double min_g = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < size_; ++i) {
      if (g_(i) > max_g) {
        max_g = g_(i);
        gaps.toward = i;
      }
      if (weights_(i) > 0.0 && g_(i) < min_g) {
        min_g = g_(i);
        gaps.away = i;
      }
    }
    gaps.plus = max_g / kDimD - 1.0;
    gaps.minus = 1.0 - min_g / kDimD;
    return gaps;
  }

  /// One step: toward the point of largest g, or away from the support point of smallest g
  /// (a drop step when the line search hits u_k = 0). Exact line search of log det M along
  /// u <- (1 - lambda) u + lambda e_v: lambda = (g_v - n) / (n (g_v - 1)).
  void step(const Gaps& gaps) {
    Eigen::Index vertex = gaps.toward;
    double lambda = 0.0;
    bool drop = false;
    if (gaps.plus >= gaps.minus || gaps.away < 0 || weights_(gaps.away) >= 1.0) {
      const double g = g_(vertex);
      lambda = (g - kDimD) / (kDimD * (g - 1.0));
    } else {
      vertex = gaps.away;
      const double g = g_(vertex);
      const double u = weights_(vertex);
      const double lowest = -u / (1.0 - u);  // u_vertex becomes 0
      // For g <= 1 log det M increases all the way to u_vertex = 0.
      lambda = g > 1.0 ? std::max((g - kDimD) / (kDimD * (g - 1.0)), lowest) : lowest;
      drop = lambda == lowest;
    }
    const auto x = points_.topRows(size_);
    const Wrench v = points_.row(vertex).transpose();
    const Wrench w = m_inverse_ * v;
    const double g_vertex = v.dot(w);
    const double mu = lambda / (1.0 - lambda + lambda * g_vertex);
    const double shrink = 1.0 / (1.0 - lambda);
    m_inverse_ = shrink * (m_inverse_ - mu * w * w.transpose());
    projections_.noalias() = x * w;
    g_.head(size_) = shrink * (g_.head(size_) - mu * projections_.cwiseAbs2());
    weights_.head(size_) *= 1.0 - lambda;
    weights_(vertex) += lambda;
    if (drop) weights_(vertex) = 0.0;
  }

  /// A Newton step for log det M(u) restricted to the current support {i : u_i > 0} and the
  /// hyperplane sum u = 1: (H + delta I) du = g - nu 1, 1^T du = 0, with H = K o K (the
  /// negated Hessian), K = X M^-1 X^T, g = diag K, then a backtracking line search inside
  /// u >= 0 that accepts only an increase of log det M. H is singular when some du leaves M
  /// unchanged (pairs +-v, more than n (n + 1) / 2 support points); along such a du with
  /// sum du != 0 the regularized step is long, reaches u_i = 0 and drops a point, which is the
  /// improvement wanted (the same M with less total weight, then rescaled). It
  /// turns the linear tail of the Wolfe-Atwood steps into a fast local convergence; the stopping
  /// rule is still checked on Wolfe-Atwood's gaps, so it changes the speed, not the answer.
  /// Says whether a step was taken (M, M^-1 and g are then refreshed) and whether it stopped
  /// at the boundary u_i = 0 (then the caller retries on the smaller support).
  enum class Newton { kRejected, kTaken, kTakenToBoundary, kFailed };
  Newton newtonStep() {
    std::vector<Eigen::Index> support;
    for (Eigen::Index i = 0; i < size_; ++i) {
      if (weights_(i) > 0.0) support.push_back(i);
    }
    const auto k = static_cast<Eigen::Index>(support.size());
    Eigen::Matrix<double, Eigen::Dynamic, 6> x(k, kDim);
    Eigen::VectorXd u(k);
    for (Eigen::Index s = 0; s < k; ++s) {
      x.row(s) = points_.row(support[static_cast<std::size_t>(s)]);
      u(s) = weights_(support[static_cast<std::size_t>(s)]);
    }
    const Eigen::MatrixXd kernel = x * m_inverse_ * x.transpose();
    const Eigen::MatrixXd hessian = kernel.cwiseAbs2();
    const Eigen::VectorXd gradient = kernel.diagonal();
    Eigen::MatrixXd regularized = hessian;
    regularized.diagonal().array() += kNewtonRegularization * hessian.diagonal().maxCoeff();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(regularized);
    if (ldlt.info() != Eigen::Success) return Newton::kRejected;
    // du = (H + delta I)^-1 (g - nu 1) with nu such that 1^T du = 0.
    const Eigen::VectorXd a = ldlt.solve(gradient);
    const Eigen::VectorXd b = ldlt.solve(Eigen::VectorXd::Ones(k));
    if (!(std::abs(b.sum()) > 0.0)) return Newton::kRejected;
    const Eigen::VectorXd direction = a - (a.sum() / b.sum()) * b;
    if (!(gradient.dot(direction) > 0.0)) return Newton::kRejected;
    // The longest step inside u >= 0, and the point that reaches 0 there.
    double step = 1.0;
    Eigen::Index blocking = -1;
    for (Eigen::Index i = 0; i < k; ++i) {
      if (direction(i) < 0.0 && -u(i) / direction(i) < step) {
        step = -u(i) / direction(i);
        blocking = i;
      }
    }
    const double log_det = 2.0 * llt_.matrixLLT().diagonal().array().log().sum();
    for (int attempt = 0; attempt < 20; ++attempt, step *= 0.5, blocking = -1) {
      Eigen::VectorXd trial = (u + step * direction).cwiseMax(0.0);
      if (blocking >= 0) trial(blocking) = 0.0;
      trial /= trial.sum();
      const Matrix6 m = x.transpose() * trial.asDiagonal() * x;
      const Eigen::LLT<Matrix6> llt(m);
      if (llt.info() != Eigen::Success) continue;
      const double trial_log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
      if (!(trial_log_det > log_det)) continue;
      for (Eigen::Index s = 0; s < k; ++s) weights_(support[static_cast<std::size_t>(s)]) = trial(s);
      if (!refresh()) return Newton::kFailed;
      return blocking >= 0 ? Newton::kTakenToBoundary : Newton::kTaken;
    }
    return Newton::kRejected;
  }

  Eigen::Index size() const { return size_; }
  const Matrix6& m() const { return m_; }
  const Matrix6& mInverse() const { return m_inverse_; }
  const Eigen::LLT<Matrix6>& llt() const { return llt_; }
  double weight(Eigen::Index i) const { return weights_(i); }
  int index(Eigen::Index i) const { return indices_[static_cast<std::size_t>(i)]; }
  double g(Eigen::Index i) const { return g_(i); }

 private:
  Eigen::Index size_ = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 6> points_;
  Eigen::VectorXd weights_, g_, projections_;
  std::vector<int> indices_;
  Matrix6 m_ = Matrix6::Zero(), m_inverse_ = Matrix6::Zero();
  Eigen::LLT<Matrix6> llt_;
};

}  // namespace

namespace {
constexpr std::array<NamedValue<EllipsoidStatus>, 4> kEllipsoidStatusNames{{
    {EllipsoidStatus::kConverged, "converged"},
    {EllipsoidStatus::kIterationLimit, "iteration_limit"},
    {EllipsoidStatus::kRankDeficient, "rank_deficient"},
    {EllipsoidStatus::kNumericalFailure, "numerical_failure"},
}};
}  // namespace

std::span<const NamedValue<EllipsoidStatus>> ellipsoidStatusNames() { return kEllipsoidStatusNames; }
std::string_view toString(EllipsoidStatus status) { return nameOf(ellipsoidStatusNames(), status); }

double OriginEllipsoid::supportFunction(const Wrench& direction) const {
  return std::sqrt(std::max(0.0, direction.dot(shape_inverse * direction)));
}

OriginEllipsoid minimumVolumeEnclosingEllipsoid(const Eigen::Ref<const WrenchPoints>& points,
                                                const EllipsoidOptions& options) {
  validateOptions(options);
  validatePoints(points);
  OriginEllipsoid result;
  const Eigen::Index count = points.rows();

  // Linear rank from the singular values of the points (through their R factor).
  if (count > 0) {
    const Eigen::JacobiSVD<Matrix6> svd(rFactor(points));
    const Wrench sigma = svd.singularValues();
    result.rank = 0;
    if (sigma(0) > 0.0) {
      for (int i = 0; i < kDim; ++i) result.rank += sigma(i) > options.rank_tolerance * sigma(0) ? 1 : 0;
    }
  }
  if (result.rank < kDim) {
    result.status = EllipsoidStatus::kRankDeficient;
    result.message = "the points span " + std::to_string(result.rank) +
                     " of 6 dimensions: no bounded origin-centred ellipsoid is the smallest around them";
    return result;
  }

  WorkingSet working;
  std::vector<char> in_working(static_cast<std::size_t>(count), 0);
  for (int i : spanningPoints(points)) {
    working.add(points.row(i).transpose(), i, 1.0 / kDimD);
    in_working[static_cast<std::size_t>(i)] = 1;
  }
  const auto fail = [&](const std::string& where) {
    result.status = EllipsoidStatus::kNumericalFailure;
    result.message = "M(u) is not numerically positive definite " + where + " (after " +
                     std::to_string(result.iterations) + " steps)";
    return result;
  };
  if (!working.refresh()) return fail("on the initial spanning points");

  const double eps = options.epsilon;
  Eigen::VectorXd g_all;
  std::vector<std::pair<double, int>> violators;
  bool converged = false;
  bool at_limit = false;
  while (true) {
    // Wolfe-Atwood on the working set until its stopping rule holds on freshly refreshed values.
    long since_refresh = 0;
    long since_newton = 0;
    while (true) {
      const WorkingSet::Gaps gaps = working.gaps();
      if (gaps.plus <= eps && gaps.minus <= eps) {
        if (since_refresh == 0) break;  // certified on exact values
        if (!working.refresh()) return fail("at a refresh");
        since_refresh = 0;
        continue;
      }
      if (result.iterations >= options.max_iterations) {
        at_limit = true;
        break;
      }
      working.step(gaps);
      ++result.iterations;
      if (++since_refresh >= options.refresh_interval) {
        if (!working.refresh()) return fail("at a refresh");
        since_refresh = 0;
      }
      if (options.newton_interval > 0 && ++since_newton >= options.newton_interval) {
        since_newton = 0;
        // A step that stops at u_i = 0 drops that point; Newton again on the smaller support
        // (an active-set method), at most kNewtonRepeats times in a row.
        for (int repeat = 0; repeat < kNewtonRepeats; ++repeat) {
          const WorkingSet::Newton outcome = working.newtonStep();
          if (outcome == WorkingSet::Newton::kFailed) return fail("after a Newton step");
          if (outcome == WorkingSet::Newton::kRejected) break;
          ++result.newton_steps;
          since_refresh = 0;
          if (outcome != WorkingSet::Newton::kTakenToBoundary) break;
        }
      }
    }
    if (at_limit && !working.refresh()) return fail("at the iteration limit");

    // A full pass: every point's g with the current M^-1.
    mahalanobisAll(points, working.mInverse(), g_all);
    ++result.passes;
    violators.clear();
    const double threshold = (1.0 + eps) * kDimD;
    for (Eigen::Index i = 0; i < count; ++i) {
      if (g_all(i) > threshold && !in_working[static_cast<std::size_t>(i)]) violators.emplace_back(g_all(i), static_cast<int>(i));
    }
    if (violators.empty() && !at_limit) {
      converged = true;
      break;
    }
    if (at_limit) break;
    // The largest violators join the working set (weight 0; the next toward step picks one).
    const std::size_t growth = std::min<std::size_t>(violators.size(), static_cast<std::size_t>(options.working_set_growth));
    std::partial_sort(violators.begin(), violators.begin() + static_cast<std::ptrdiff_t>(growth), violators.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    for (std::size_t k = 0; k < growth; ++k) {
      const int i = violators[k].second;
      working.add(points.row(i).transpose(), i, 0.0);
      in_working[static_cast<std::size_t>(i)] = 1;
    }
    if (!working.refresh()) return fail("after growing the working set");
  }

  // Scale so that the largest g is exactly on the boundary: A = M^-1 / g_max, A^-1 = g_max M.
  const double g_max = g_all.maxCoeff();
  result.status = converged ? EllipsoidStatus::kConverged : EllipsoidStatus::kIterationLimit;
  if (!converged) {
    result.message = "iteration limit (" + std::to_string(options.max_iterations) +
                     " steps) reached: the ellipsoid encloses every point but its volume is only within a factor " +
                     std::to_string(std::pow(g_max / kDimD, kDimD / 2.0)) + " of the minimum";
  }
  result.max_mahalanobis = g_max;
  result.shape = working.mInverse() / g_max;
  result.shape_inverse = g_max * working.m();
  result.shape = (0.5 * (result.shape + result.shape.transpose())).eval();
  result.shape_inverse = (0.5 * (result.shape_inverse + result.shape_inverse.transpose())).eval();
  const double log_det_m = 2.0 * working.llt().matrixLLT().diagonal().array().log().sum();
  result.log_det_shape = -log_det_m - kDimD * std::log(g_max);
  result.log_volume = std::log(std::pow(std::numbers::pi, 3) / 6.0) - 0.5 * result.log_det_shape;
  result.volume_ratio_bound = std::pow(g_max / kDimD, kDimD / 2.0);
  result.working_set_size = static_cast<int>(working.size());  // points are never removed
  result.min_support_mahalanobis = std::numeric_limits<double>::infinity();
  std::vector<std::pair<int, double>> design;
  for (Eigen::Index i = 0; i < working.size(); ++i) {
    if (working.weight(i) > 0.0) {
      design.emplace_back(working.index(i), working.weight(i));
      result.min_support_mahalanobis = std::min(result.min_support_mahalanobis, working.g(i));
    }
  }
  std::sort(design.begin(), design.end());
  result.support.reserve(design.size());
  result.weights.resize(static_cast<Eigen::Index>(design.size()));
  for (std::size_t k = 0; k < design.size(); ++k) {
    result.support.push_back(design[k].first);
    result.weights(static_cast<Eigen::Index>(k)) = design[k].second;
  }
  return result;
}

}  // namespace graspq
