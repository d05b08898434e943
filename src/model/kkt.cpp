#include "zmpc/model/kkt.hpp"

#include <algorithm>
#include <cmath>


namespace zmpc {
namespace {

// x_k of the solution, k = 0..N (k = 0 is the initial state).
Vector6 state_at(const Problem& p, const Solution& s, int k) {
  return k == 0 ? p.initial.stacked() : Vector6(s.state.col(k - 1));
}


}  // namespace

double KktResiduals::max_relative() const {
  return std::max({stationarity_relative, dynamics_relative, bound_violation,
                   complementarity_relative});
}

KktResiduals compute_kkt_residuals(const Problem& p, const Solution& s) {
  return compute_kkt_residuals(p, s, p.weights);
}

KktResiduals compute_kkt_residuals(const Problem& p, const Solution& s, const Weights& w) {
  KktResiduals r;
  const int n = p.size();
  const int footsteps = p.footstep_count();
  if (s.size() != n || s.jerk.cols() != n || s.dynamics_multiplier.cols() != n ||
      s.bound_multiplier.cols() != n || s.footstep_shift.cols() != footsteps ||
      s.footstep_multiplier.cols() != footsteps) {
    r.stationarity = r.dynamics = r.bound_violation = r.complementarity = INFINITY;
    r.stationarity_relative = r.dynamics_relative = r.complementarity_relative = INFINITY;
    return r;
  }
  const Vector6 q_diag = (Vector6() << w.zmp, w.velocity, w.acceleration, w.zmp, w.velocity,
                          w.acceleration).finished();
  SampleDynamics next_dynamics = p.dynamics(0);
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const SampleDynamics in = next_dynamics;  // from sample k-1 to k
    const Vector6 x = s.state.col(k - 1);
    const Vector6 lambda = s.dynamics_multiplier.col(k - 1);

    // Dynamics, eq. (2.4): A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k.
    const Vector6 x_prev = state_at(p, s, k - 1);
    const Vector6 predicted = in.step(x_prev, Vector2(s.jerk.col(k - 1)));
    const SampleDynamics in_abs = {in.T, std::abs(in.a13), std::abs(in.b1), in.b2};
    const double dyn = (predicted - x).lpNorm<Eigen::Infinity>();
    r.dynamics = std::max(r.dynamics, dyn);
    // Scales are >= 1, so they are computed only where the ratio could be a new maximum
    // (this runs inside every solve as the solvers' self-check). NaN falls through to poison.
    if (!(dyn <= r.dynamics_relative)) {
      const Vector6 predicted_scale =
          in_abs.step(Vector6(x_prev.cwiseAbs()), Vector2(s.jerk.col(k - 1).cwiseAbs()));
      r.dynamics_relative = std::max(
          r.dynamics_relative, dyn / std::max({1.0, predicted_scale.lpNorm<Eigen::Infinity>(),
                                               x.lpNorm<Eigen::Infinity>()}));
    }

    // Stationarity in x_k, eq. (2.5): Q x + q - lambda_k + A_k^T lambda_{k+1} - Rbar_k mu_k.
    const Vector2 shift = footsteps > 0 ? p.support_shift(k, s.footstep_shift) : Vector2::Zero();
    const Vector2 ref = q.zmp_ref + shift;
    Vector6 grad_f = q_diag.cwiseProduct(x);
    grad_f(0) -= w.zmp * ref.x();
    grad_f(3) -= w.zmp * ref.y();
    // Scales are the magnitudes of the summed terms, |A|^T |lambda| etc. (componentwise
    // backward error): a product that cancels must not shrink its own yardstick.
    Vector6 coupling = Vector6::Zero();
    if (k < n) {
      next_dynamics = p.dynamics(k);
      coupling = next_dynamics.transposed_state(s.dynamics_multiplier.col(k));
    }
    const Vector2 mu = s.bound_multiplier.col(k - 1);
    const double cs = std::cos(q.theta), sn = std::sin(q.theta);  // R(theta_k)
    const Vector2 r_mu(cs * mu.x() - sn * mu.y(), sn * mu.x() + cs * mu.y());
    Vector6 bound_term = Vector6::Zero();
    bound_term(0) = r_mu.x();
    bound_term(3) = r_mu.y();
    const Vector6 st = grad_f - lambda + coupling - bound_term;
    const double st_norm = st.lpNorm<Eigen::Infinity>();
    r.stationarity = std::max(r.stationarity, st_norm);
    if (!(st_norm <= r.stationarity_relative)) {
      Vector6 coupling_scale = Vector6::Zero();
      if (k < n) {
        SampleDynamics a = next_dynamics;
        a.a13 = std::abs(a.a13);
        coupling_scale = a.transposed_state(s.dynamics_multiplier.col(k).cwiseAbs());
      }
      const double st_scale =
          std::max({1.0, grad_f.lpNorm<Eigen::Infinity>(), lambda.lpNorm<Eigen::Infinity>(),
                    coupling_scale.lpNorm<Eigen::Infinity>(), mu.lpNorm<Eigen::Infinity>()});
      r.stationarity_relative = std::max(r.stationarity_relative, st_norm / st_scale);
    }

    // Stationarity in u_{k-1}: w_jerk u + B_{k-1}^T lambda_k.
    const Vector2 ju = w.jerk * s.jerk.col(k - 1);
    const Vector2 bl = in.transposed_input(lambda);
    const double su = (ju + bl).lpNorm<Eigen::Infinity>();
    r.stationarity = std::max(r.stationarity, su);
    if (!(su <= r.stationarity_relative)) {
      const Vector2 bl_scale = in_abs.transposed_input(lambda.cwiseAbs());
      r.stationarity_relative = std::max(
          r.stationarity_relative,
          su / std::max({1.0, ju.lpNorm<Eigen::Infinity>(), bl_scale.lpNorm<Eigen::Infinity>()}));
    }

    // Bounds on R^T z and complementarity with mu (positive: lower, negative: upper).
    const Vector2 zs(x(0) - shift.x(), x(3) - shift.y());
    const Vector2 local(cs * zs.x() + sn * zs.y(), -sn * zs.x() + cs * zs.y());  // R^T (z - shift)
    for (int a = 0; a < 2; ++a) {
      const double lo = q.zmp_min(a), hi = q.zmp_max(a), v = local(a);
      r.bound_violation = std::max({r.bound_violation, lo - v, v - hi});
      const double gap = mu(a) > 0.0 ? std::abs(v - lo) : mu(a) < 0.0 ? std::abs(hi - v) : 0.0;
      const double m = std::abs(mu(a));
      if (m > 0.0) {
        r.complementarity = std::max(r.complementarity, m * gap);
        r.complementarity_relative = std::max(r.complementarity_relative, m * gap / std::max(1.0, m));
      }
    }
  }
  // Stationarity in s_i, eq. (7.3): mu_i s_i + sum_k a_ki R_i^T (R_k mu_k - w_zmp e_k) - nu_i
  // with e_k = z_k - zref_k - shift_k; one pass over the samples per footstep (O(N m), no
  // allocation: solvers call this inside solve()).
  for (int i = 0; i < footsteps; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    const double ci = std::cos(f.theta), si_ = std::sin(f.theta);
    Vector2 sum = Vector2::Zero();
    double terms = 0.0;
    for (int k = 1; k <= n; ++k) {
      const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
      for (const FootstepShare& share : q.footsteps) {
        if (share.index != i) continue;
        const Vector2 e = w.zmp * (s.zmp(k) - q.zmp_ref - p.support_shift(k, s.footstep_shift));
        const Vector2 mu = s.bound_multiplier.col(k - 1);
        const double cs = std::cos(q.theta), sn = std::sin(q.theta);
        const Vector2 t = Vector2(cs * mu.x() - sn * mu.y(), sn * mu.x() + cs * mu.y()) - e;
        sum += share.share * Vector2(ci * t.x() + si_ * t.y(), -si_ * t.x() + ci * t.y());
        terms = std::max({terms, share.share * e.cwiseAbs().maxCoeff(),
                          share.share * mu.cwiseAbs().maxCoeff()});
      }
    }
    const Vector2 si = s.footstep_shift.col(i), nu = s.footstep_multiplier.col(i);
    const Vector2 g = f.weight * si + sum - nu;
    const double scale = std::max({1.0, f.weight * si.cwiseAbs().maxCoeff(), terms,
                                   nu.cwiseAbs().maxCoeff()});
    r.stationarity = std::max(r.stationarity, g.lpNorm<Eigen::Infinity>());
    r.stationarity_relative = std::max(r.stationarity_relative, g.lpNorm<Eigen::Infinity>() / scale);
    for (int a = 0; a < 2; ++a) {
      const double lo = f.shift_min(a), hi = f.shift_max(a), v = si(a);
      r.bound_violation = std::max({r.bound_violation, lo - v, v - hi});
      const double gap = nu(a) > 0.0 ? std::abs(v - lo) : nu(a) < 0.0 ? std::abs(hi - v) : 0.0;
      const double mabs = std::abs(nu(a));
      if (mabs > 0.0) {
        r.complementarity = std::max(r.complementarity, mabs * gap);
        r.complementarity_relative =
            std::max(r.complementarity_relative, mabs * gap / std::max(1.0, mabs));
      }
    }
  }
  // NaN anywhere must not read as a small residual.
  auto poison = [](double& v) { if (std::isnan(v)) v = INFINITY; };
  poison(r.stationarity), poison(r.dynamics), poison(r.bound_violation);
  poison(r.complementarity), poison(r.stationarity_relative), poison(r.dynamics_relative);
  poison(r.complementarity_relative);
  return r;
}

double objective(const Problem& p, const Solution& s) {
  if (s.size() != p.size() || s.jerk.cols() != p.size() ||
      s.footstep_count() != p.footstep_count())
    return std::nan("");  // the solution does not belong to this problem
  const Weights& w = p.weights;
  double f = 0.0;
  for (int k = 1; k <= p.size(); ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    f += 0.5 * w.jerk * s.jerk.col(k - 1).squaredNorm();
    const Vector2 shift =
        p.footstep_count() > 0 ? p.support_shift(k, s.footstep_shift) : Vector2::Zero();
    f += 0.5 * w.zmp * (s.zmp(k) - q.zmp_ref - shift).squaredNorm();
    f += 0.5 * w.velocity * s.velocity(k).squaredNorm();
    f += 0.5 * w.acceleration * s.acceleration(k).squaredNorm();
  }
  for (int i = 0; i < p.footstep_count(); ++i)
    f += 0.5 * p.footsteps[static_cast<std::size_t>(i)].weight *
         s.footstep_shift.col(i).squaredNorm();
  return f;
}

}  // namespace zmpc
