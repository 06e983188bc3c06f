#include "support/lp_ray.h"

#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspq::testing {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Tolerances of the second simplex run when the basis of the first fails verification.
constexpr double kTightSimplexTolerance = 1e-12;

using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

/// Switches GLPK's terminal output off for the lifetime of the guard, then restores it.
class QuietGlpk {
 public:
  QuietGlpk() : previous_(glp_term_out(GLP_OFF)) {}
  ~QuietGlpk() { glp_term_out(previous_); }
  QuietGlpk(const QuietGlpk&) = delete;
  QuietGlpk& operator=(const QuietGlpk&) = delete;

 private:
  int previous_;
};

std::string returnCodeName(int code) {
  switch (code) {
    case 0: return "0 (ok)";
    case GLP_EBADB: return "GLP_EBADB (invalid basis)";
    case GLP_ESING: return "GLP_ESING (singular basis matrix)";
    case GLP_ECOND: return "GLP_ECOND (ill-conditioned basis matrix)";
    case GLP_EBOUND: return "GLP_EBOUND (invalid bounds)";
    case GLP_EFAIL: return "GLP_EFAIL (solver failed)";
    case GLP_EOBJLL: return "GLP_EOBJLL (objective lower limit reached)";
    case GLP_EOBJUL: return "GLP_EOBJUL (objective upper limit reached)";
    case GLP_EITLIM: return "GLP_EITLIM (iteration limit exceeded)";
    case GLP_ETMLIM: return "GLP_ETMLIM (time limit exceeded)";
    case GLP_ENOPFS: return "GLP_ENOPFS (no primal feasible solution)";
    case GLP_ENODFS: return "GLP_ENODFS (no dual feasible solution)";
    default: return std::to_string(code) + " (unknown GLPK return code)";
  }
}

std::string statusName(int status) {
  switch (status) {
    case GLP_UNDEF: return "GLP_UNDEF (undefined)";
    case GLP_FEAS: return "GLP_FEAS (feasible, not proven optimal)";
    case GLP_INFEAS: return "GLP_INFEAS (infeasible)";
    case GLP_NOFEAS: return "GLP_NOFEAS (no feasible solution)";
    case GLP_OPT: return "GLP_OPT (optimal)";
    case GLP_UNBND: return "GLP_UNBND (unbounded)";
    default: return std::to_string(status) + " (unknown GLPK status)";
  }
}

/// A maximization's outcome. `duals` (one per row) only after a verified basis.
struct Solution {
  double value = 0.0;
  bool verified = false;
  LongVector duals;
};

/// The bounds and status of one GLPK variable (row auxiliary or column structural).
struct Variable {
  int type, status;
  double lower, upper;
  double nonbasicValue() const {
    switch (status) {
      case GLP_NU: return upper;
      case GLP_NF: return 0.0;
      default: return lower;  // GLP_NL, GLP_NS
    }
  }
};

/// Recomputes, in long double from the stored double data, the basic solution and the duals of
/// GLPK's current basis for  A x - r = 0  (r: row auxiliaries, x: columns), and checks that the
/// basis is primal and dual feasible (hence optimal) for a maximization. Returns "" on success,
/// else what failed.
std::string verifyBasis(glp_prob* lp, double tolerance, Solution& solution) {
  const int m = glp_get_num_rows(lp), n = glp_get_num_cols(lp);
  std::vector<Variable> rows(static_cast<std::size_t>(m)), cols(static_cast<std::size_t>(n));
  for (int i = 1; i <= m; ++i) {
    rows[static_cast<std::size_t>(i - 1)] = {glp_get_row_type(lp, i), glp_get_row_stat(lp, i), glp_get_row_lb(lp, i),
                                             glp_get_row_ub(lp, i)};
  }
  for (int j = 1; j <= n; ++j) {
    cols[static_cast<std::size_t>(j - 1)] = {glp_get_col_type(lp, j), glp_get_col_stat(lp, j), glp_get_col_lb(lp, j),
                                             glp_get_col_ub(lp, j)};
  }
  // Columns of A, dense (the LPs here are small).
  LongMatrix a = LongMatrix::Zero(m, n);
  std::vector<int> index(static_cast<std::size_t>(m) + 1);
  std::vector<double> value(static_cast<std::size_t>(m) + 1);
  for (int j = 1; j <= n; ++j) {
    const int length = glp_get_mat_col(lp, j, index.data(), value.data());
    for (int k = 1; k <= length; ++k) a(index[static_cast<std::size_t>(k)] - 1, j - 1) = value[static_cast<std::size_t>(k)];
  }
  // Basic variables: k < m are rows (column -e_k of [A | -I]), k >= m columns (A_{k-m}).
  std::vector<int> basic;
  for (int i = 0; i < m; ++i) if (rows[static_cast<std::size_t>(i)].status == GLP_BS) basic.push_back(i);
  for (int j = 0; j < n; ++j) if (cols[static_cast<std::size_t>(j)].status == GLP_BS) basic.push_back(m + j);
  if (static_cast<int>(basic.size()) != m) return "the basis has " + std::to_string(basic.size()) + " variables, not " + std::to_string(m);
  LongMatrix b = LongMatrix::Zero(m, m);
  LongVector cost_basic = LongVector::Zero(m);
  for (int k = 0; k < m; ++k) {
    const int var = basic[static_cast<std::size_t>(k)];
    if (var < m) {
      b(var, k) = -1.0L;
    } else {
      b.col(k) = a.col(var - m);
      cost_basic(k) = glp_get_obj_coef(lp, var - m + 1);
    }
  }
  // Right-hand side: -(A x_N) + r_N.
  LongVector rhs = LongVector::Zero(m);
  for (int j = 0; j < n; ++j) {
    const Variable& v = cols[static_cast<std::size_t>(j)];
    if (v.status != GLP_BS && v.nonbasicValue() != 0.0) rhs -= a.col(j) * static_cast<long double>(v.nonbasicValue());
  }
  for (int i = 0; i < m; ++i) {
    const Variable& v = rows[static_cast<std::size_t>(i)];
    if (v.status != GLP_BS) rhs(i) += v.nonbasicValue();
  }
  const Eigen::FullPivLU<LongMatrix> lu(b);
  if (!lu.isInvertible()) return "the basis matrix is singular in long double";
  const LongVector x_basic = lu.solve(rhs);
  const LongVector duals = lu.transpose().solve(cost_basic);  // B^T pi = c_B

  // Primal feasibility of the basic variables; full solution for the objective.
  LongVector x(n);
  for (int j = 0; j < n; ++j) x(j) = cols[static_cast<std::size_t>(j)].nonbasicValue();
  std::ostringstream problem;
  for (int k = 0; k < m; ++k) {
    const int var = basic[static_cast<std::size_t>(k)];
    const Variable& v = var < m ? rows[static_cast<std::size_t>(var)] : cols[static_cast<std::size_t>(var - m)];
    const long double xk = x_basic(k);
    if (var >= m) x(var - m) = xk;
    const bool has_lower = v.type == GLP_LO || v.type == GLP_DB || v.type == GLP_FX;
    const bool has_upper = v.type == GLP_UP || v.type == GLP_DB || v.type == GLP_FX;
    if (has_lower && xk < v.lower - tolerance * (1.0 + std::abs(v.lower))) {
      problem << "basic variable " << var << " = " << static_cast<double>(xk) << " below its bound " << v.lower << "; ";
    }
    if (has_upper && xk > v.upper + tolerance * (1.0 + std::abs(v.upper))) {
      problem << "basic variable " << var << " = " << static_cast<double>(xk) << " above its bound " << v.upper << "; ";
    }
  }
  // Dual feasibility (maximization): d = c - pi^T a for every nonbasic variable of [A | -I].
  auto checkReducedCost = [&](const Variable& v, long double d, long double scale, int var) {
    const long double tol = tolerance * (1.0L + scale);
    const bool bad = (v.status == GLP_NL && d > tol) || (v.status == GLP_NU && d < -tol) ||
                     (v.status == GLP_NF && std::abs(d) > tol);
    if (bad) problem << "nonbasic variable " << var << " has reduced cost " << static_cast<double>(d) << "; ";
  };
  for (int i = 0; i < m; ++i) {
    const Variable& v = rows[static_cast<std::size_t>(i)];
    if (v.status != GLP_BS) checkReducedCost(v, duals(i), std::abs(duals(i)), i);
  }
  for (int j = 0; j < n; ++j) {
    const Variable& v = cols[static_cast<std::size_t>(j)];
    if (v.status == GLP_BS) continue;
    const long double c = glp_get_obj_coef(lp, j + 1);
    checkReducedCost(v, c - duals.dot(a.col(j)), std::abs(c) + (duals.cwiseAbs().transpose() * a.col(j).cwiseAbs())(0), m + j);
  }
  if (!problem.str().empty()) return problem.str();
  long double objective = glp_get_obj_coef(lp, 0);
  for (int j = 0; j < n; ++j) objective += static_cast<long double>(glp_get_obj_coef(lp, j + 1)) * x(j);
  solution.value = static_cast<double>(objective);
  solution.duals = duals;
  solution.verified = true;
  return "";
}

double valueOfStatus(glp_prob* lp, int status, const char* solver, const char* what) {
  switch (status) {
    case GLP_OPT: return glp_get_obj_val(lp);
    case GLP_NOFEAS: return -kInfinity;
    case GLP_UNBND: return kInfinity;
    default:
      throw std::runtime_error(std::string(what) + ": " + solver + " ended with status " + statusName(status));
  }
}

/// Runs glp_simplex (presolve off, messages off) from the current basis, falling back once to
/// the standard basis when the warm basis is invalid or (after a column change) singular, then
/// refines as asked. The value of the maximization: the objective at an optimum, -inf when
/// infeasible, +inf when unbounded.
/// @throws std::runtime_error for any other return code or status, or a basis failing verification.
Solution solveMaximization(glp_prob* lp, const LpRayOptions& options, const char* what) {
  const QuietGlpk quiet;
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  if (options.time_limit_ms > 0) parm.tm_lim = options.time_limit_ms;
  auto simplex = [&] {
    int code = glp_simplex(lp, &parm);
    if (code == GLP_EBADB || code == GLP_ESING || code == GLP_ECOND) {
      glp_std_basis(lp);
      code = glp_simplex(lp, &parm);
    }
    if (code != 0) throw std::runtime_error(std::string(what) + ": glp_simplex returned " + returnCodeName(code));
    return glp_get_status(lp);
  };
  int status = simplex();
  Solution solution;
  switch (options.refinement) {
    case LpRefinement::kNone:
      solution.value = valueOfStatus(lp, status, "glp_simplex", what);
      return solution;
    case LpRefinement::kGlpExact: {
      int code = glp_exact(lp, &parm);
      if (code == GLP_EBADB || code == GLP_ESING) {
        glp_std_basis(lp);
        code = glp_exact(lp, &parm);
      }
      if (code != 0) throw std::runtime_error(std::string(what) + ": glp_exact returned " + returnCodeName(code));
      solution.value = valueOfStatus(lp, glp_get_status(lp), "glp_exact", what);
      return solution;
    }
    case LpRefinement::kVerifiedBasis: break;
  }
  if (status != GLP_OPT) {
    solution.value = valueOfStatus(lp, status, "glp_simplex", what);
    return solution;
  }
  std::string failure = verifyBasis(lp, options.verification_tolerance, solution);
  if (failure.empty()) return solution;
  // GLPK stopped within its own tolerances on a basis that is not exactly optimal: continue from
  // it with tight tolerances.
  parm.tol_bnd = kTightSimplexTolerance;
  parm.tol_dj = kTightSimplexTolerance;
  status = simplex();
  if (status != GLP_OPT) {
    solution.value = valueOfStatus(lp, status, "glp_simplex (tight tolerances)", what);
    return solution;
  }
  const std::string second = verifyBasis(lp, options.verification_tolerance, solution);
  if (!second.empty()) {
    throw std::runtime_error(std::string(what) + ": the optimal basis failed verification in long double (" + failure +
                             "then, with tolerances 1e-12: " + second + ")");
  }
  return solution;
}

void requireFinite(const Eigen::Ref<const WrenchPoints>& points, const char* what) {
  if (points.rows() == 0) throw std::runtime_error(std::string(what) + ": the point set is empty");
  if (!points.allFinite()) throw std::runtime_error(std::string(what) + ": a point coordinate is not finite");
  if (points.rows() > std::numeric_limits<int>::max() / 8) throw std::runtime_error(std::string(what) + ": too many points for GLPK");
}

/// Column `column` := the non-zero entries of [w(0..5); last] in rows 1..7.
void setColumn(glp_prob* lp, int column, const double* w, double last) {
  int index[8];
  double value[8];
  int length = 0;
  for (int k = 0; k < 6; ++k) {
    if (w[k] != 0.0) {
      ++length;
      index[length] = k + 1;
      value[length] = w[k];
    }
  }
  if (last != 0.0) {
    ++length;
    index[length] = 7;
    value[length] = last;
  }
  glp_set_mat_col(lp, column, length, index, value);
}

/// Rows 1..6 fixed at 0 (the wrench balance), row 7 fixed at 1 (the convex weights).
void addBalanceRows(glp_prob* lp) {
  glp_add_rows(lp, 7);
  for (int k = 1; k <= 6; ++k) glp_set_row_bnds(lp, k, GLP_FX, 0.0, 0.0);
  glp_set_row_bnds(lp, 7, GLP_FX, 1.0, 1.0);
}

}  // namespace

RayExitLP::RayExitLP(const Eigen::Ref<const WrenchPoints>& points, LpRayOptions options)
    : points_(points), options_(options) {
  requireFinite(points, "RayExitLP");
  lp_ = glp_create_prob();
  glp_set_obj_dir(lp_, GLP_MAX);
  addBalanceRows(lp_);
  const int n = static_cast<int>(points_.rows());
  glp_add_cols(lp_, n + 1);
  for (int i = 0; i < n; ++i) {
    const Wrench g = points_.row(i).transpose();
    glp_set_col_bnds(lp_, i + 1, GLP_LO, 0.0, 0.0);  // lambda_i >= 0
    setColumn(lp_, i + 1, g.data(), 1.0);
  }
  glp_set_col_bnds(lp_, n + 1, GLP_FR, 0.0, 0.0);  // t free
  glp_set_obj_coef(lp_, n + 1, 1.0);               // maximize t
}

RayExitLP::~RayExitLP() {
  if (lp_ != nullptr) glp_delete_prob(lp_);
}

RayExit RayExitLP::exit(const Wrench& direction) {
  if (!direction.allFinite()) throw std::runtime_error("RayExitLP: the direction is not finite");
  const Wrench minus = -direction;
  setColumn(lp_, static_cast<int>(points_.rows()) + 1, minus.data(), 0.0);  // sum lambda_i g_i - t v = 0
  const Solution solution = solveMaximization(lp_, options_, "RayExitLP");
  RayExit result;
  result.scale = solution.value;
  result.upper_bound = std::numeric_limits<double>::quiet_NaN();
  if (!solution.verified) return result;
  // Dual certificate: n = -pi(0..5) satisfies n . v = 1 and n . g_i <= pi(6); re-evaluate the
  // bound max_i n . g_i / n . v directly.
  const Eigen::Matrix<long double, 6, 1> normal = -solution.duals.head<6>();
  const long double along = normal.dot(direction.cast<long double>());
  if (along > 0.0L) {
    long double support = -std::numeric_limits<long double>::infinity();
    for (Eigen::Index i = 0; i < points_.rows(); ++i) {
      support = std::max(support, normal.dot(points_.row(i).transpose().cast<long double>()));
    }
    result.upper_bound = static_cast<double>(support / along);
    result.exit_normal = normal.normalized().cast<double>();
  }
  return result;
}

double rayExitScaleLP(const Eigen::Ref<const WrenchPoints>& gws, const Wrench& direction, LpRayOptions options) {
  RayExitLP lp(gws, options);
  return lp.exitScale(direction);
}

double axisRayMarginLP(const Eigen::Ref<const WrenchPoints>& gws, LpRayOptions options) {
  RayExitLP lp(gws, options);
  double margin = kInfinity;
  for (int k = 0; k < 6; ++k) {
    for (double sign : {1.0, -1.0}) {
      Wrench axis = Wrench::Zero();
      axis(k) = sign;
      margin = std::min(margin, lp.exitScale(axis));
    }
  }
  return margin;
}

bool originStrictlyInsideLP(const Eigen::Ref<const WrenchPoints>& gws, double margin, LpRayOptions options) {
  return axisRayMarginLP(gws, options) > margin;
}

double positiveCombinationMarginLP(const Eigen::Ref<const WrenchPoints>& gws, LpRayOptions options) {
  requireFinite(gws, "positiveCombinationMarginLP");
  struct Problem {
    glp_prob* lp = glp_create_prob();
    ~Problem() { glp_delete_prob(lp); }
  } problem;
  glp_prob* lp = problem.lp;
  glp_set_obj_dir(lp, GLP_MAX);
  const int n = static_cast<int>(gws.rows());
  addBalanceRows(lp);   // rows 1..7: sum lambda_i g_i = 0, sum lambda_i = 1
  glp_add_rows(lp, n);  // rows 8..n+7: lambda_i - s >= 0
  for (int i = 0; i < n; ++i) glp_set_row_bnds(lp, 8 + i, GLP_LO, 0.0, 0.0);
  glp_add_cols(lp, n + 1);  // columns 1..n: lambda_i (free), column n+1: s (free)
  // Column-wise triplets (1-based, GLPK ignores element 0); the data are used exactly as given.
  std::vector<int> rows(1), columns(1);
  std::vector<double> values(1);
  auto add = [&](int row, int column, double value) {
    if (value == 0.0) return;
    rows.push_back(row);
    columns.push_back(column);
    values.push_back(value);
  };
  for (int i = 0; i < n; ++i) {
    glp_set_col_bnds(lp, i + 1, GLP_FR, 0.0, 0.0);
    for (int k = 0; k < 6; ++k) add(k + 1, i + 1, gws(i, k));
    add(7, i + 1, 1.0);
    add(8 + i, i + 1, 1.0);
    add(8 + i, n + 1, -1.0);
  }
  glp_set_col_bnds(lp, n + 1, GLP_FR, 0.0, 0.0);
  glp_set_obj_coef(lp, n + 1, 1.0);
  glp_load_matrix(lp, static_cast<int>(rows.size()) - 1, rows.data(), columns.data(), values.data());
  return solveMaximization(lp, options, "positiveCombinationMarginLP").value;
}

}  // namespace graspq::testing
