#include "goldfarb_idnani.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Jacobi>

namespace zmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

GoldfarbIdnani::GoldfarbIdnani(int max_variables, int max_rows)
    : max_n_(std::max(0, max_variables)), max_m_(std::max(0, max_rows)) {
  const std::size_t n = static_cast<std::size_t>(max_n_), m = static_cast<std::size_t>(max_m_);
  j_.assign(n * n, 0.0);
  r_.assign(n * n, 0.0);
  x_.assign(n, 0.0);
  d_.assign(n, 0.0);
  z_.assign(n, 0.0);
  r_dir_.assign(n, 0.0);
  normal_.assign(n, 0.0);
  mult_.assign(n + 1, 0.0);
  active_.assign(n + 1, -1);
  cx_.assign(m, 0.0);
  nu_.assign(m, 0.0);
  side_.assign(m, Side::none);
}

// H = L L^T (left-looking, by columns), L stored in r_; then J = L^-T (eq. D.11 with Q = I)
// in j_, column by column by back substitution on L^T y = e_j.
bool GoldfarbIdnani::factor(Eigen::Ref<const Eigen::MatrixXd> hessian) {
  const int n = n_;
  Map l = r_matrix();
  for (int j = 0; j < n; ++j) {
    auto col = l.col(j).tail(n - j);
    col = hessian.col(j).tail(n - j);
    if (j > 0) col.noalias() -= l.block(j, 0, n - j, j) * l.row(j).head(j).transpose();
    const double pivot = col(0);
    if (!(pivot > 1e-14 * std::abs(hessian(j, j))) || !std::isfinite(pivot)) return false;
    const double ljj = std::sqrt(pivot);
    col(0) = ljj;
    col.tail(n - j - 1) /= ljj;
  }
  Map jm = j_matrix();
  for (int j = 0; j < n; ++j) {
    auto y = jm.col(j);
    y.tail(n - j - 1).setZero();
    y(j) = 1.0 / l(j, j);
    for (int i = j - 1; i >= 0; --i)
      y(i) = -l.col(i).segment(i + 1, j - i).dot(y.segment(i + 1, j - i)) / l(i, i);
  }
  return true;
}

// Eq. (D.14): rotate d = J^T n so that its components q+1..n-1 vanish (J <- J G), then the
// new column of R is d(0..q).
void GoldfarbIdnani::add_constraint() {
  Map jm = j_matrix();
  Map rm = r_matrix();
  VMap d(d_.data(), n_);
  for (int j = n_ - 1; j > q_; --j) {
    if (d(j) == 0.0) continue;
    Eigen::JacobiRotation<double> g;
    double r = 0.0;
    g.makeGivens(d(j - 1), d(j), &r);
    d(j - 1) = r;
    d(j) = 0.0;
    jm.applyOnTheRight(j - 1, j, g);
  }
  rm.col(q_).head(q_ + 1) = d.head(q_ + 1);
  ++q_;
  ++added_;
}

// Eq. (D.15): delete column k of R, restore the triangle by rotations of rows (j, j+1),
// j = k..q-2, applied to the columns of J as well. The pending multiplier mult_[q] moves
// down with the others.
void GoldfarbIdnani::drop_constraint(int k) {
  Map jm = j_matrix();
  Map rm = r_matrix();
  side_[static_cast<std::size_t>(active_[static_cast<std::size_t>(k)])] = Side::none;
  for (int j = k; j < q_ - 1; ++j) rm.col(j).head(j + 2) = rm.col(j + 1).head(j + 2);
  for (int j = k; j < q_ - 1; ++j) {
    Eigen::JacobiRotation<double> g;
    double r = 0.0;
    g.makeGivens(rm(j, j), rm(j + 1, j), &r);
    if (j + 1 < q_ - 1)
      rm.block(0, j + 1, n_, q_ - 2 - j).applyOnTheLeft(j, j + 1, g.adjoint());
    rm(j, j) = r;
    rm(j + 1, j) = 0.0;
    jm.applyOnTheRight(j, j + 1, g);
  }
  for (int j = k; j < q_; ++j) {
    active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j + 1)];
    mult_[static_cast<std::size_t>(j)] = mult_[static_cast<std::size_t>(j + 1)];
  }
  --q_;
  ++dropped_;
}

void GoldfarbIdnani::fill_row_multipliers() {
  VMap nu(nu_.data(), m_);
  nu.setZero();
  for (int j = 0; j < q_; ++j) {
    const int row = active_[static_cast<std::size_t>(j)];
    const double v = mult_[static_cast<std::size_t>(j)];
    nu(row) = side_[static_cast<std::size_t>(row)] == Side::lower ? v : -v;
  }
}

GoldfarbIdnani::Status GoldfarbIdnani::finish(Status s, const char* message) {
  message_ = message;
  fill_row_multipliers();
  if (s != Status::numerical_failure &&
      (!x().allFinite() || !row_multipliers().allFinite())) {
    message_ = "a non-finite number appeared in the iterate";
    s = Status::numerical_failure;
  }
  refinable_ = s == Status::optimal;
  return s;
}

// Eq. (D.19): with J^T N_A = [R; 0] and J J^T = H^-1, the correction of
//   H dx - N_A dl = -rho,  N_A^T dx = -sigma
// is t = R^-T sigma, dx = -(J1 t + J2 J2^T rho), dl = R^-1 (J1^T rho - t).
void GoldfarbIdnani::refine(Eigen::Ref<const Eigen::VectorXd> rho,
                            Eigen::Ref<const Eigen::VectorXd> distance) {
  if (!refinable_ || rho.size() != n_ || distance.size() != m_) return;
  Map jm = j_matrix();
  Map rm = r_matrix();
  VMap x(x_.data(), n_), w(d_.data(), n_), dx(z_.data(), n_);
  VMap t(r_dir_.data(), q_), dl(normal_.data(), q_);
  for (int j = 0; j < q_; ++j) {  // sigma in the sense of the active side: n^T x - b
    const int row = active_[static_cast<std::size_t>(j)];
    const double sign = side_[static_cast<std::size_t>(row)] == Side::lower ? 1.0 : -1.0;
    t(j) = sign * distance(row);
  }
  const auto r = rm.topLeftCorner(q_, q_).triangularView<Eigen::Upper>();
  r.transpose().solveInPlace(t);
  w.noalias() = jm.transpose() * rho;
  dx.noalias() = jm.leftCols(q_) * t;
  if (q_ < n_) dx.noalias() += jm.rightCols(n_ - q_) * w.tail(n_ - q_);
  x -= dx;
  dl = w.head(q_) - t;
  r.solveInPlace(dl);
  for (int j = 0; j < q_; ++j) {
    double& m = mult_[static_cast<std::size_t>(j)];
    m = std::max(0.0, m + dl(j));
  }
  fill_row_multipliers();
}

GoldfarbIdnani::Status GoldfarbIdnani::solve(Eigen::Ref<const Eigen::MatrixXd> hessian,
                                             Eigen::Ref<const Eigen::VectorXd> gradient,
                                             Eigen::Ref<const Eigen::MatrixXd> constraints,
                                             Eigen::Ref<const Eigen::VectorXd> lower,
                                             Eigen::Ref<const Eigen::VectorXd> upper,
                                             const GoldfarbIdnaniSettings& settings) {
  n_ = 0, m_ = 0, q_ = 0;
  iterations_ = added_ = dropped_ = 0;
  const Eigen::Index n = hessian.rows(), m = constraints.rows();
  if (n > max_n_ || m > max_m_ || hessian.cols() != n || gradient.size() != n ||
      (m > 0 && constraints.cols() != n) || lower.size() != m || upper.size() != m)
    return finish(Status::numerical_failure, "sizes do not match or exceed the capacity");
  n_ = static_cast<int>(n), m_ = static_cast<int>(m);
  std::fill(side_.begin(), side_.begin() + m_, Side::none);
  VMap x(x_.data(), n_);
  x.setZero();
  if (!gradient.allFinite()) return finish(Status::numerical_failure, "gradient not finite");
  for (int i = 0; i < m_; ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)))
      return finish(Status::numerical_failure, "a bound is NaN");
    if (lower(i) > upper(i) || lower(i) == kInf || upper(i) == -kInf)
      return finish(Status::infeasible, "a row has lower > upper");
  }
  if (!factor(hessian))
    return finish(Status::numerical_failure, "the Hessian is not positive definite");

  Map jm = j_matrix();
  Map rm = r_matrix();
  VMap d(d_.data(), n_), z(z_.data(), n_), normal(normal_.data(), n_);
  VMap cx(cx_.data(), m_);
  // The unconstrained minimum x = -H^-1 g = -J J^T g.
  d.noalias() = jm.transpose() * gradient;
  x.noalias() = -jm * d;

  const double ftol = settings.feasibility_tolerance;
  const double dtol2 = settings.dependence_tolerance * settings.dependence_tolerance;
  for (;;) {
    // Step 1: the most violated side of an inactive row (eq. D.13).
    if (m_ > 0) cx.noalias() = constraints * x;
    int row = -1;
    Side side = Side::none;
    double worst = 0.0;
    for (int i = 0; i < m_; ++i) {
      if (side_[static_cast<std::size_t>(i)] != Side::none) continue;
      const double lo = lower(i), up = upper(i);
      if (lo > -kInf) {
        const double s = cx(i) - lo;
        if (s < -ftol * std::max(1.0, std::abs(lo)) && s < worst)
          worst = s, row = i, side = Side::lower;
      }
      if (up < kInf) {
        const double s = up - cx(i);
        if (s < -ftol * std::max(1.0, std::abs(up)) && s < worst)
          worst = s, row = i, side = Side::upper;
      }
    }
    if (row < 0) return finish(Status::optimal, "");

    // The new constraint n^T x >= b: n = +-C_row, b = lower or -upper.
    const double sign = side == Side::lower ? 1.0 : -1.0;
    const double bound = side == Side::lower ? lower(row) : -upper(row);
    normal = sign * constraints.row(row).transpose();
    double slack = normal.dot(x) - bound;
    mult_[static_cast<std::size_t>(q_)] = 0.0;

    // Step 2: move towards the new constraint, dropping those whose multipliers vanish.
    for (;;) {
      if (iterations_ >= settings.max_iterations)
        return finish(Status::iteration_limit, "iteration limit reached");
      // Eq. (D.12): d = J^T n, primal direction z = J2 d2, dual direction r = R^-1 d1.
      d.noalias() = jm.transpose() * normal;
      const int free = n_ - q_;
      if (free > 0)
        z.noalias() = jm.rightCols(free) * d.tail(free);
      else
        z.setZero();
      VMap r(r_dir_.data(), q_);
      r = d.head(q_);
      rm.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);

      // Partial (dual) step length t1 and the constraint that limits it.
      double t1 = kInf;
      int drop = -1;
      for (int j = 0; j < q_; ++j) {
        if (r(j) > 0.0) {
          const double t = mult_[static_cast<std::size_t>(j)] / r(j);
          if (t < t1) t1 = t, drop = j;
        }
      }
      // Full (primal) step length t2; infinite when n is dependent on the active normals.
      const double d2 = free > 0 ? d.tail(free).squaredNorm() : 0.0;
      // (slack < 0 in exact arithmetic; max guards against a rounding sign flip.)
      const double t2 =
          d2 > dtol2 * d.squaredNorm() && d2 > 0.0 ? std::max(0.0, -slack) / d2 : kInf;
      if (t1 == kInf && t2 == kInf)
        return finish(Status::infeasible, "a violated constraint cannot be satisfied");
      ++iterations_;
      const double t = std::min(t1, t2);
      if (t2 < kInf) x.noalias() += t * z;
      for (int j = 0; j < q_; ++j) mult_[static_cast<std::size_t>(j)] -= t * r(j);
      mult_[static_cast<std::size_t>(q_)] += t;
      if (t2 <= t1) {  // full step: the constraint joins the active set
        active_[static_cast<std::size_t>(q_)] = row;
        side_[static_cast<std::size_t>(row)] = side;
        add_constraint();
        break;
      }
      drop_constraint(drop);
      slack = normal.dot(x) - bound;
    }
  }
}

}  // namespace zmpc
