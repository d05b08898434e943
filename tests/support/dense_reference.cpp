#include "dense_reference.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "zmpc/model/kkt.hpp"

namespace zmpc::test {

DenseReference solve_with_fixed_bounds(const Problem& p, const ActiveSet& working) {
  const int n = p.size(), nu = 2 * n;
  const int nf = p.footstep_count(), ns = 2 * nf, nv = nu + ns;  // variables (u, s)
  // psi: the world shift of sample k's support per unit shift component (eq. 7.1), rows
  // 6(k-1) (x) and 6(k-1) + 3 (y) of the state.
  Eigen::MatrixXd psi = Eigen::MatrixXd::Zero(6 * n, ns);
  for (int k = 1; k <= n; ++k) {
    for (const FootstepShare& f : p.preview[k - 1].footsteps) {
      if (f.index < 0) continue;
      const double ci = std::cos(p.footsteps[f.index].theta);
      const double si = std::sin(p.footsteps[f.index].theta);
      psi(6 * (k - 1), 2 * f.index) += f.share * ci;
      psi(6 * (k - 1), 2 * f.index + 1) -= f.share * si;
      psi(6 * (k - 1) + 3, 2 * f.index) += f.share * si;
      psi(6 * (k - 1) + 3, 2 * f.index + 1) += f.share * ci;
    }
  }
  // x_k = Phi_k x_0 + sum_j Gamma_kj u_j: simulate the free response and each unit input.
  Eigen::MatrixXd free_response(6, n), gamma = Eigen::MatrixXd::Zero(6 * n, nu);
  Vector6 x = p.initial.stacked();
  for (int k = 1; k <= n; ++k) {
    x = p.dynamics(k - 1).A6() * x;
    free_response.col(k - 1) = x;
  }
  for (int j = 0; j < nu; ++j) {
    const int step = j / 2;  // u_step, axis j % 2
    Vector6 y = p.dynamics(step).B6().col(j % 2);
    gamma.block<6, 1>(6 * step, j) = y;
    for (int k = step + 2; k <= n; ++k) {
      y = p.dynamics(k - 1).A6() * y;
      gamma.block<6, 1>(6 * (k - 1), j) = y;
    }
  }
  // Objective (1/2) u^T H u + g^T u + const, eq. (2.1).
  const Weights& w = p.weights;
  Eigen::VectorXd qd(6 * n), qlin(6 * n);
  for (int k = 0; k < n; ++k) {
    qd.segment<6>(6 * k) << w.zmp, w.velocity, w.acceleration, w.zmp, w.velocity, w.acceleration;
    qlin.segment<6>(6 * k).setZero();
    qlin(6 * k) = -w.zmp * p.preview[k].zmp_ref.x();
    qlin(6 * k + 3) = -w.zmp * p.preview[k].zmp_ref.y();
  }
  const Eigen::Map<const Eigen::VectorXd> fr(free_response.data(), 6 * n);
  // The state residual is fr + J (u, s) (minus the reference, in qlin) with J = [gamma, -psi].
  Eigen::MatrixXd jac(6 * n, nv);
  jac << gamma, -psi;
  Eigen::MatrixXd hess = jac.transpose() * qd.asDiagonal() * jac;
  hess.topLeftCorner(nu, nu) += w.jerk * Eigen::MatrixXd::Identity(nu, nu);
  for (int i = 0; i < nf; ++i)
    hess.block<2, 2>(nu + 2 * i, nu + 2 * i) += p.footsteps[i].weight * Eigen::Matrix2d::Identity();
  const Eigen::VectorXd grad = jac.transpose() * (qd.cwiseProduct(fr) + qlin);

  // Working-set rows: R(theta_k)^T (z_k - shift_k), component a, equals its bound; then the
  // shift components at their bounds.
  const bool footstep_working = working.footsteps() == nf;
  const int m = footstep_working ? working.count()
                                 : static_cast<int>(std::count_if(
                                       working.state.begin(), working.state.end(),
                                       [](BoundState b) { return b != BoundState::free; }));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(m, nv);
  Eigen::VectorXd rhs(m);
  int row = 0;
  for (int k = 1; k <= n; ++k) {
    const double cs = std::cos(p.preview[k - 1].theta), sn = std::sin(p.preview[k - 1].theta);
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) == BoundState::free) continue;
      const Vector2 axis = a == 0 ? Vector2(cs, sn) : Vector2(-sn, cs);  // column a of R
      const double bound = working.at(k, a) == BoundState::lower ? p.preview[k - 1].zmp_min(a)
                                                                 : p.preview[k - 1].zmp_max(a);
      c.row(row) = axis.x() * jac.row(6 * (k - 1)) + axis.y() * jac.row(6 * (k - 1) + 3);
      rhs(row) = bound - axis.x() * fr(6 * (k - 1)) - axis.y() * fr(6 * (k - 1) + 3);
      ++row;
    }
  }
  for (int i = 0; i < nf && footstep_working; ++i) {
    for (int a = 0; a < 2; ++a) {
      const BoundState side = working.footstep(i, a);
      if (side == BoundState::free) continue;
      c(row, nu + 2 * i + a) = 1.0;
      rhs(row) = side == BoundState::lower ? p.footsteps[i].shift_min(a) : p.footsteps[i].shift_max(a);
      ++row;
    }
  }
  // KKT: [H -C^T; C 0] [u; nu] = [-g; rhs]; nu are the bound multipliers mu.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + m, nv + m);
  kkt.topLeftCorner(nv, nv) = hess;
  kkt.topRightCorner(nv, m) = -c.transpose();
  kkt.bottomLeftCorner(m, nv) = c;
  Eigen::VectorXd b(nv + m);
  b << -grad, rhs;
  // Symmetric scaling by the rows' largest entries: with a pushed pendulum the Hessian
  // reaches 1e11 while a first-sample constraint row is 1e-4, and the LU's rank threshold
  // would otherwise treat such rows as dependent.
  Eigen::VectorXd scale(nv + m);
  for (int i = 0; i < nv + m; ++i) {
    const double big = kkt.row(i).cwiseAbs().maxCoeff();
    scale(i) = big > 0.0 ? 1.0 / std::sqrt(big) : 1.0;
  }
  const Eigen::MatrixXd scaled = scale.asDiagonal() * kkt * scale.asDiagonal();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(scaled);
  Eigen::VectorXd sol = scale.cwiseProduct(lu.solve(scale.cwiseProduct(b)));
  for (int pass = 0; pass < 3; ++pass)  // iterative refinement on the unscaled system
    sol += scale.cwiseProduct(lu.solve(scale.cwiseProduct(b - kkt * sol)));

  DenseReference out;
  Solution& s = out.solution;
  s.resize(n, nf);
  const Eigen::VectorXd states = fr + gamma * sol.head(nu);
  for (int i = 0; i < nf; ++i) s.footstep_shift.col(i) = sol.segment<2>(nu + 2 * i);
  for (int k = 0; k < n; ++k) {
    s.jerk.col(k) = sol.segment<2>(2 * k);
    s.state.col(k) = states.segment<6>(6 * k);
  }
  row = 0;
  out.min_signed_multiplier = INFINITY;
  for (int k = 1; k <= n; ++k) {
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) == BoundState::free) continue;
      const double mu = sol(nv + row++);
      s.bound_multiplier(a, k - 1) = mu;
      out.min_signed_multiplier = std::min(
          out.min_signed_multiplier, working.at(k, a) == BoundState::lower ? mu : -mu);
    }
  }
  for (int i = 0; i < nf && footstep_working; ++i) {
    for (int a = 0; a < 2; ++a) {
      const BoundState side = working.footstep(i, a);
      if (side == BoundState::free) continue;
      const double nu_i = sol(nv + row++);
      s.footstep_multiplier(a, i) = nu_i;
      out.min_signed_multiplier =
          std::min(out.min_signed_multiplier, side == BoundState::lower ? nu_i : -nu_i);
    }
  }
  if (m == 0) out.min_signed_multiplier = 0.0;
  // lambda_k = grad_{x_k} f + A_k^T lambda_{k+1} - Rbar_k mu_k (stationarity in x_k).
  Vector6 next = Vector6::Zero();
  for (int k = n; k >= 1; --k) {
    Vector6 g = qd.segment<6>(6 * (k - 1)).cwiseProduct(s.state.col(k - 1)) +
                qlin.segment<6>(6 * (k - 1));
    if (nf > 0) {
      const Vector2 shift = p.support_shift(k, s.footstep_shift);
      g(0) -= w.zmp * shift.x();
      g(3) -= w.zmp * shift.y();
    }
    if (k < n) g += p.dynamics(k).A6().transpose() * next;
    const double cs = std::cos(p.preview[k - 1].theta), sn = std::sin(p.preview[k - 1].theta);
    const Vector2 mu = s.bound_multiplier.col(k - 1);
    g(0) -= cs * mu.x() - sn * mu.y();
    g(3) -= sn * mu.x() + cs * mu.y();
    s.dynamics_multiplier.col(k - 1) = g;
    next = g;
  }
  out.objective = objective(p, s);
  for (int k = 1; k <= n; ++k) {
    const double cs = std::cos(p.preview[k - 1].theta), sn = std::sin(p.preview[k - 1].theta);
    const Vector2 z =
        s.zmp(k) - (nf > 0 ? p.support_shift(k, s.footstep_shift) : Vector2::Zero());
    const Vector2 local(cs * z.x() + sn * z.y(), -sn * z.x() + cs * z.y());
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) != BoundState::free) continue;
      out.max_free_violation = std::max({out.max_free_violation,
                                         p.preview[k - 1].zmp_min(a) - local(a),
                                         local(a) - p.preview[k - 1].zmp_max(a)});
    }
  }
  for (int i = 0; i < nf; ++i) {
    for (int a = 0; a < 2; ++a) {
      if (footstep_working && working.footstep(i, a) != BoundState::free) continue;
      const double v = s.footstep_shift(a, i);
      out.max_free_violation = std::max({out.max_free_violation,
                                         p.footsteps[i].shift_min(a) - v,
                                         v - p.footsteps[i].shift_max(a)});
    }
  }
  return out;
}

}  // namespace zmpc::test
