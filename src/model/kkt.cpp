#include "zmpc/model/kkt.hpp"

#include <algorithm>
#include <cmath>

namespace zmpc {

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
  // Scalar code (this runs inside every solve as the solvers' self-check), both axes at once
  // (o = 0: x, o = 3: y). Scales are >= 1, so they are computed only where the ratio could
  // be a new maximum. std::max drops NaN: every residual is also summed into `probe`, so
  // that a NaN or an infinity anywhere in the solution poisons the result.
  const double q_diag[3] = {w.zmp, w.velocity, w.acceleration};
  const Vector6 x0 = p.initial.stacked();
  const double* x_prev = x0.data();
  SampleDynamics in = p.dynamics(0);  // from sample k-1 to k
  double probe = 0.0;
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double* x = s.state.col(k - 1).data();
    const double* lambda = s.dynamics_multiplier.col(k - 1).data();
    const double* u = s.jerk.col(k - 1).data();
    const double* mu = s.bound_multiplier.col(k - 1).data();
    const bool last = k == n;
    const SampleDynamics next = last ? SampleDynamics{} : p.dynamics(k);
    const double* lambda_next = last ? nullptr : s.dynamics_multiplier.col(k).data();
    const Vector2 shift = footsteps > 0 ? p.support_shift(k, s.footstep_shift) : Vector2::Zero();
    const double cs = std::cos(q.theta), sn = std::sin(q.theta);  // R(theta_k)
    const double r_mu[2] = {cs * mu[0] - sn * mu[1], sn * mu[0] + cs * mu[1]};
    const double ref[2] = {q.zmp_ref.x() + shift.x(), q.zmp_ref.y() + shift.y()};

    double dyn = 0.0, st_norm = 0.0, su_norm = 0.0;
    double grad[6];  // Q x + q
    for (int o = 0; o < 6; o += 3) {
      const int a = o / 3;
      const double* xp = x_prev + o;
      const double* xa = x + o;
      const double* l = lambda + o;
      // Dynamics, eq. (2.4): A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k.
      const double d0 = xp[0] + in.T * xp[1] + in.a13 * xp[2] + in.b1 * u[a] - xa[0];
      const double d1 = xp[1] + in.T * xp[2] + in.b2 * u[a] - xa[1];
      const double d2 = xp[2] + in.T * u[a] - xa[2];
      dyn = std::max(dyn, std::max(std::abs(d0), std::max(std::abs(d1), std::abs(d2))));
      // Stationarity in x_k, eq. (2.5): Q x + q - lambda_k + A_k^T lambda_{k+1} - Rbar_k mu_k.
      grad[o] = q_diag[0] * xa[0] - w.zmp * ref[a];
      grad[o + 1] = q_diag[1] * xa[1], grad[o + 2] = q_diag[2] * xa[2];
      double c0 = 0.0, c1 = 0.0, c2 = 0.0;
      if (!last) {
        const double* ln = lambda_next + o;
        c0 = ln[0], c1 = next.T * ln[0] + ln[1], c2 = next.a13 * ln[0] + next.T * ln[1] + ln[2];
      }
      const double st0 = grad[o] - l[0] + c0 - r_mu[a], st1 = grad[o + 1] - l[1] + c1;
      const double st2 = grad[o + 2] - l[2] + c2;
      st_norm = std::max(st_norm, std::max(std::abs(st0), std::max(std::abs(st1), std::abs(st2))));
      // Stationarity in u_{k-1}: w_jerk u + B_{k-1}^T lambda_k.
      const double su = w.jerk * u[a] + in.b1 * l[0] + in.b2 * l[1] + in.T * l[2];
      su_norm = std::max(su_norm, std::abs(su));
      probe += (d0 + d1 + d2) + (st0 + st1 + st2) + su;
    }
    r.dynamics = std::max(r.dynamics, dyn);
    r.stationarity = std::max(r.stationarity, std::max(st_norm, su_norm));

    // The scales: the magnitudes of the summed terms, |A| |x| + |B| |u|, |A|^T |lambda| etc.
    // (componentwise backward error), so that a product that cancels does not shrink its
    // own yardstick; each over both axes, as the 6-vector norms of eq. (2.4)-(2.5).
    if (!(dyn <= r.dynamics_relative)) {
      double scale = 1.0;
      for (int o = 0; o < 6; o += 3) {
        const double* xp = x_prev + o;
        const double* xa = x + o;
        const double au = std::abs(u[o / 3]);
        const double m0 = std::abs(xp[0]), m1 = std::abs(xp[1]), m2 = std::abs(xp[2]);
        scale = std::max({scale, m0 + in.T * m1 + std::abs(in.a13) * m2 + std::abs(in.b1) * au,
                          m1 + in.T * m2 + in.b2 * au, m2 + in.T * au, std::abs(xa[0]),
                          std::abs(xa[1]), std::abs(xa[2])});
      }
      r.dynamics_relative = std::max(r.dynamics_relative, dyn / scale);
    }
    if (!(st_norm <= r.stationarity_relative)) {
      double scale = std::max({1.0, std::abs(mu[0]), std::abs(mu[1])});
      for (int o = 0; o < 6; ++o)
        scale = std::max(scale, std::max(std::abs(grad[o]), std::abs(lambda[o])));
      if (!last) {
        for (int o = 0; o < 6; o += 3) {
          const double* ln = lambda_next + o;
          const double n0 = std::abs(ln[0]), n1 = std::abs(ln[1]), n2 = std::abs(ln[2]);
          scale = std::max({scale, n0, next.T * n0 + n1,
                            std::abs(next.a13) * n0 + next.T * n1 + n2});
        }
      }
      r.stationarity_relative = std::max(r.stationarity_relative, st_norm / scale);
    }
    if (!(su_norm <= r.stationarity_relative)) {
      double scale = 1.0;
      for (int o = 0; o < 6; o += 3) {
        const double* l = lambda + o;
        scale = std::max({scale, std::abs(w.jerk * u[o / 3]),
                          std::abs(in.b1) * std::abs(l[0]) + in.b2 * std::abs(l[1]) +
                              in.T * std::abs(l[2])});
      }
      r.stationarity_relative = std::max(r.stationarity_relative, su_norm / scale);
    }

    // Bounds on R^T z and complementarity with mu (positive: lower, negative: upper).
    const double zs[2] = {x[0] - shift.x(), x[3] - shift.y()};
    const double local[2] = {cs * zs[0] + sn * zs[1], -sn * zs[0] + cs * zs[1]};  // R^T (z - shift)
    probe += local[0] + local[1];
    for (int a = 0; a < 2; ++a) {
      const double lo = q.zmp_min(a), hi = q.zmp_max(a), v = local[a];
      r.bound_violation = std::max(r.bound_violation, std::max(lo - v, v - hi));
      if (mu[a] != 0.0) {
        const double gap = mu[a] > 0.0 ? std::abs(v - lo) : std::abs(hi - v);
        const double m = std::abs(mu[a]);
        r.complementarity = std::max(r.complementarity, m * gap);
        r.complementarity_relative = std::max(r.complementarity_relative, m * gap / std::max(1.0, m));
      }
    }
    x_prev = x;
    in = next;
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
    probe += g.sum() + si.sum();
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
  if (!std::isfinite(probe)) {
    r.stationarity = r.dynamics = r.bound_violation = r.complementarity = INFINITY;
    r.stationarity_relative = r.dynamics_relative = r.complementarity_relative = INFINITY;
  }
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
