#include "dense_reference.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "zmpc/model/kkt.hpp"

namespace zmpc::test {

DenseReference solve_with_fixed_bounds(const Problem& p, const ActiveSet& working) {
  const int n = p.size(), nu = 2 * n;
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
  const Eigen::MatrixXd hess = gamma.transpose() * qd.asDiagonal() * gamma +
                               w.jerk * Eigen::MatrixXd::Identity(nu, nu);
  const Eigen::VectorXd grad = gamma.transpose() * (qd.cwiseProduct(fr) + qlin);

  // Working-set rows: R(theta_k)^T z_k, component a, equals its bound.
  const int m = working.count();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(m, nu);
  Eigen::VectorXd rhs(m);
  int row = 0;
  for (int k = 1; k <= n; ++k) {
    const double cs = std::cos(p.preview[k - 1].theta), sn = std::sin(p.preview[k - 1].theta);
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) == BoundState::free) continue;
      const Vector2 axis = a == 0 ? Vector2(cs, sn) : Vector2(-sn, cs);  // column a of R
      const double bound = working.at(k, a) == BoundState::lower ? p.preview[k - 1].zmp_min(a)
                                                                 : p.preview[k - 1].zmp_max(a);
      c.row(row) = axis.x() * gamma.row(6 * (k - 1)) + axis.y() * gamma.row(6 * (k - 1) + 3);
      rhs(row) = bound - axis.x() * fr(6 * (k - 1)) - axis.y() * fr(6 * (k - 1) + 3);
      ++row;
    }
  }
  // KKT: [H -C^T; C 0] [u; nu] = [-g; rhs]; nu are the bound multipliers mu.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nu + m, nu + m);
  kkt.topLeftCorner(nu, nu) = hess;
  kkt.topRightCorner(nu, m) = -c.transpose();
  kkt.bottomLeftCorner(m, nu) = c;
  Eigen::VectorXd b(nu + m);
  b << -grad, rhs;
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(b);

  DenseReference out;
  Solution& s = out.solution;
  s.resize(n);
  const Eigen::VectorXd states = fr + gamma * sol.head(nu);
  for (int k = 0; k < n; ++k) {
    s.jerk.col(k) = sol.segment<2>(2 * k);
    s.state.col(k) = states.segment<6>(6 * k);
  }
  row = 0;
  out.min_signed_multiplier = INFINITY;
  for (int k = 1; k <= n; ++k) {
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) == BoundState::free) continue;
      const double mu = sol(nu + row++);
      s.bound_multiplier(a, k - 1) = mu;
      out.min_signed_multiplier = std::min(
          out.min_signed_multiplier, working.at(k, a) == BoundState::lower ? mu : -mu);
    }
  }
  if (m == 0) out.min_signed_multiplier = 0.0;
  // lambda_k = grad_{x_k} f + A_k^T lambda_{k+1} - Rbar_k mu_k (stationarity in x_k).
  Vector6 next = Vector6::Zero();
  for (int k = n; k >= 1; --k) {
    Vector6 g = qd.segment<6>(6 * (k - 1)).cwiseProduct(s.state.col(k - 1)) +
                qlin.segment<6>(6 * (k - 1));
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
    const Vector2 z = s.zmp(k);
    const Vector2 local(cs * z.x() + sn * z.y(), -sn * z.x() + cs * z.y());
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) != BoundState::free) continue;
      out.max_free_violation = std::max({out.max_free_violation,
                                         p.preview[k - 1].zmp_min(a) - local(a),
                                         local(a) - p.preview[k - 1].zmp_max(a)});
    }
  }
  return out;
}

}  // namespace zmpc::test
