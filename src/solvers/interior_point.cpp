// Interior-point methods on the sparse QP (paper Sec. V-C; docs/interior_point.md). Both
// keep the bounded ZMP components strictly inside their bounds and take Newton steps on the
// same reduced system: a diagonal G (eq. IP.6) and the block-tridiagonal S = E G^-1 E^T
// (eq. IP.8), factored once per step by BlockTridiagonalSchur.
// - primal_dual: Mehrotra's predictor-corrector with bound multipliers z_l, z_u (Sec. 3).
// - barrier: the paper's log-barrier method, where z = kappa / s (Sec. 4).
#include "zmpc/solvers/interior_point.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "zmpc/solvers/schur.hpp"

namespace zmpc {

void InteriorPointSettings::validate() const {
  auto bad = [](const char* field, double v, const char* what) {
    char buf[176];
    std::snprintf(buf, sizeof buf, "InteriorPointSettings.%s = %.17g: %s", field, v, what);
    throw std::invalid_argument(buf);
  };
  auto positive = [&](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) bad(field, v, "must be finite and positive");
  };
  auto fraction = [&](const char* field, double v, double hi) {
    if (!(v > 0.0 && v < hi))
      bad(field, v, hi == 1.0 ? "must lie in (0, 1)" : "must lie in (0, 0.5)");
  };
  if (max_iterations < 1) bad("max_iterations", max_iterations, "must be at least 1");
  if (refinement_steps < 0) bad("refinement_steps", refinement_steps, "must be non-negative");
  positive("stationarity_tolerance", stationarity_tolerance);
  positive("dynamics_tolerance", dynamics_tolerance);
  positive("complementarity_tolerance", complementarity_tolerance);
  positive("bound_tolerance", bound_tolerance);
  fraction("step_fraction", step_fraction, 1.0);
  positive("initial_complementarity", initial_complementarity);
  positive("barrier_initial", barrier_initial);
  fraction("barrier_decrease", barrier_decrease, 1.0);
  positive("centering_tolerance", centering_tolerance);
  if (!(barrier_final >= 0.0) || !std::isfinite(barrier_final))
    bad("barrier_final", barrier_final, "must be finite and non-negative");
  fraction("armijo", armijo, 0.5);
  fraction("backtracking", backtracking, 1.0);
  if (max_backtracking < 1) bad("max_backtracking", max_backtracking, "must be at least 1");
  fraction("warm_start_margin", warm_start_margin, 0.5);
  positive("warm_start_complementarity", warm_start_complementarity);
  positive("kkt_tolerance", kkt_tolerance);
  positive("regularization", regularization);
}

namespace {

// Where a one-sided bound puts the starting ZMP when the reference is not well inside [m].
constexpr double kOneSidedOffset = 0.01;
// The barrier method starts on E v = e and keeps to it with refined Newton steps; a relative
// dynamics residual above this means the steps are rounding noise (e.g. states of 1e12 and
// more from a long preview of the unstable pendulum started at the rectangle centres).
constexpr double kLostFeasibility = 1e-4;
// Bound on the decreases of kappa without a Newton step in between (a bounded loop).
constexpr int kMaxBarrierDecreases = 1000;

// max and min that inline (std::fmax is a libm call) and let a NaN in b through, so that a
// NaN residual is seen rather than dropped.
inline double max2(double a, double b) { return a > b ? a : b; }
inline double min2(double a, double b) { return a < b ? a : b; }

// log(1 + x) - x without cancellation: the part of the barrier that the slope leaves out.
double log1p_nonlinear(double x) {
  if (std::fabs(x) < 1e-3) return x * x * (-0.5 + x * (1.0 / 3.0 - 0.25 * x));
  return std::log1p(x) - x;
}

// The relative residuals of an iterate, measured as compute_kkt_residuals does (eq. IP.12).
struct Residuals {
  double stationarity = 0.0, dynamics = 0.0, complementarity = 0.0;
  double bounds = 0.0;  // [m]: the largest bound violation or drift |v - l - s|
  double gap = 0.0;     // sum of s z over the finite bounds
  double worst() const { return std::max({stationarity, dynamics, complementarity, bounds}); }
};

}  // namespace

struct InteriorPointSolver::Workspace {
  InteriorPointSettings settings;
  int capacity = 0;
  int n = 0;
  int bounded = 0;  // the number m of finite bounds

  // Problem data in the rotated variables, sample k at column k-1 (eq. IP.1).
  Eigen::Matrix2Xd rot;                   // (cos, sin) of theta_k
  Eigen::Matrix2Xd lower, upper;          // bounds on zbar_k (+-inf allowed)
  Eigen::Matrix2Xd has_lower, has_upper;  // 1 for a finite bound, else 0
  Eigen::Matrix2Xd ref;                   // R_k^T zref_k
  Vector6 x0;                             // initial state, world frame
  double w_zmp = 0, w_vel = 0, w_acc = 0, w_jerk = 0;

  // The iterate v = (cbar, u), lambda, the bound multipliers z and slacks s (eq. IP.2). The
  // slacks are variables: near an active bound s is far smaller than |v|, and v - l would
  // keep only a few of its digits (eq. IP.5).
  Matrix6X cbar, lambda;
  Eigen::Matrix2Xd u, zl, zu, sl, su;
  Matrix6X rd, rp;  // r_d on cbar (eq. IP.3) and r_p = E v - e (eq. IP.4)
  Eigen::Matrix2Xd rdu, mu0;  // r_d on u; the estimated bound multipliers (eq. IP.14)
  // Newton right-hand side r~ (eq. IP.7) and the step.
  Matrix6X rt, dv, dlam;
  Eigen::Matrix2Xd rtu, du, dsl, dsu, dzl, dzu, dsl_aff, dsu_aff, dzl_aff, dzu_aff;
  // The best iterate so far.
  Matrix6X best_cbar, best_lambda;
  Eigen::Matrix2Xd best_u, best_zl, best_zu, best_sl, best_su;
  double best_merit = INFINITY;
  double kappa = 0.0;  // barrier parameter, or the average complementarity mu

  BlockTridiagonalSchur schur;
  Solution solution;
  ActiveSet active;
  SolveInfo info;
  char message[256] = {};

  Workspace(int cap, const InteriorPointSettings& s) : settings(s), capacity(cap) {
    for (Eigen::Matrix2Xd* m :
         {&rot, &lower, &upper, &has_lower, &has_upper, &ref, &u, &zl, &zu, &sl, &su, &rdu,
          &mu0, &rtu, &du, &dsl, &dsu, &dzl, &dzu, &dsl_aff, &dsu_aff, &dzl_aff, &dzu_aff,
          &best_u, &best_zl, &best_zu, &best_sl, &best_su})
      m->setZero(2, cap);
    for (Matrix6X* m : {&cbar, &lambda, &rd, &rp, &rt, &dv, &dlam, &best_cbar, &best_lambda})
      m->setZero(6, cap);
    active.state.reserve(2 * static_cast<std::size_t>(cap));
    schur.reserve(cap);
    solution.resize(cap);
  }

  const SampleDynamics& dyn(int i) const { return schur.stage(i).dynamics; }  // i -> i+1
  bool finite_lower(int a, int j) const { return has_lower(a, j) > 0.0; }
  bool finite_upper(int a, int j) const { return has_upper(a, j) > 0.0; }
  double regularization_weight(const Weights& w) const {
    return settings.regularization * std::min({w.zmp, w.velocity, w.jerk});
  }

  void load(const Problem& p);
  void start(const Solution* guess);
  void start_multipliers(const Solution* guess);
  Residuals residuals();
  void set_hessian();
  bool factor();
  bool estimate_multipliers();
  void newton();
  void correct(const Matrix6X& l);
  double newton_defect();
  void refine_newton();
  void slack_step(Eigen::Matrix2Xd& ds_l, Eigen::Matrix2Xd& ds_u) const;
  double max_step(const Eigen::Matrix2Xd& ds_l, const Eigen::Matrix2Xd& ds_u) const;
  double max_dual_step(const Eigen::Matrix2Xd& dz_l, const Eigen::Matrix2Xd& dz_u) const;
  bool step_is_finite() const;
  void take_step(double alpha, bool dual);
  void directional(double& slope, double& curvature) const;
  void keep_best(const Residuals& r);
  void restore_best();
  bool converged(const Residuals& r) const;
  SolveStatus run_primal_dual();
  SolveStatus run_barrier(bool warm);
  void write_solution(const Problem& p);
};

void InteriorPointSolver::Workspace::load(const Problem& p) {
  n = p.size();
  const Weights& w = p.weights;
  w_zmp = w.zmp, w_vel = w.velocity, w_jerk = w.jerk;
  w_acc = w.acceleration > 0.0 ? w.acceleration : regularization_weight(w);
  x0 = p.initial.stacked();
  schur.set_size(n);
  bounded = 0;
  for (int j = 0; j < n; ++j) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(j)];
    const double cs = std::cos(q.theta), sn = std::sin(q.theta);
    rot.col(j) << cs, sn;
    ref.col(j) << cs * q.zmp_ref.x() + sn * q.zmp_ref.y(), -sn * q.zmp_ref.x() + cs * q.zmp_ref.y();
    for (int a = 0; a < 2; ++a) {
      lower(a, j) = q.zmp_min(a), upper(a, j) = q.zmp_max(a);
      has_lower(a, j) = std::isfinite(q.zmp_min(a)) ? 1.0 : 0.0;
      has_upper(a, j) = std::isfinite(q.zmp_max(a)) ? 1.0 : 0.0;
      bounded += static_cast<int>(has_lower(a, j) + has_upper(a, j));
    }
    SchurStage& st = schur.stage(j);
    st.dynamics = p.dynamics(j);
    st.cos_theta = cs, st.sin_theta = sn;
    st.d_jerk.setConstant(1.0 / w_jerk);
  }
}

// The strictly feasible start (paper Sec. V-A, eq. IP.15): a ZMP path strictly inside the
// bounds, the jerk that reaches it, the states by the dynamics. Cold: the rectangle centres
// (the reference moved inside, for one-sided bounds). Warm: the guess's ZMP path, at least
// warm_start_margin of the width inside (eq. IP.16).
void InteriorPointSolver::Workspace::start(const Solution* guess) {
  const double margin = settings.warm_start_margin;
  const int guessed =
      guess != nullptr ? std::min<int>(n, static_cast<int>(guess->state.cols())) : 0;
  Vector6 x = x0;
  for (int j = 0; j < n; ++j) {
    const double cs = rot(0, j), sn = rot(1, j);
    Vector2 g(NAN, NAN);
    if (j < guessed) {
      const double gx = guess->state(0, j), gy = guess->state(3, j);
      g << cs * gx + sn * gy, -sn * gx + cs * gy;
    }
    Vector2 zbar;
    for (int a = 0; a < 2; ++a) {
      const double lo = lower(a, j), hi = upper(a, j);
      const bool fl = finite_lower(a, j), fu = finite_upper(a, j);
      double v;
      if (fl && fu) {
        const double width = hi - lo;
        v = std::isfinite(g(a)) ? min2(max2(g(a), lo + margin * width), hi - margin * width)
                                : lo + 0.5 * width;
      } else {
        v = std::isfinite(g(a)) ? g(a) : ref(a, j);
        const double offset = max2(kOneSidedOffset, 1e-9 * std::fabs(fl ? lo : hi));
        if (fl) v = max2(v, lo + offset);
        if (fu) v = min2(v, hi - offset);
      }
      zbar(a) = v;
    }
    // u = (z_{k} - (A x)_z) / b1 per world axis, then x = A x + B u (eq. IP.15).
    const SampleDynamics& d = dyn(j);
    const double z[2] = {cs * zbar.x() - sn * zbar.y(), sn * zbar.x() + cs * zbar.y()};
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double jerk = (z[a] - (x(o) + d.T * x(o + 1) + d.a13 * x(o + 2))) / d.b1;
      u(a, j) = jerk;
      x.segment<3>(o) = d.step(Vector3(x.segment<3>(o)), jerk);
    }
    cbar.col(j) = x;
    cbar(0, j) = zbar.x(), cbar(3, j) = zbar.y();  // exactly the chosen point
    for (int a = 0; a < 2; ++a) {
      sl(a, j) = finite_lower(a, j) ? zbar(a) - lower(a, j) : INFINITY;
      su(a, j) = finite_upper(a, j) ? upper(a, j) - zbar(a) : INFINITY;
    }
  }
}

// Starting multipliers. Cold: lambda and mu estimated at the start (eq. IP.14). Warm: the
// guess's lambda and mu (zero past its columns). Then z_l = max(mu, 0), z_u = max(-mu, 0)
// on top of a floor c w_zmp s, so that s z >= c w_zmp s^2 (c = initial_complementarity,
// times warm_start_complementarity when warm).
void InteriorPointSolver::Workspace::start_multipliers(const Solution* guess) {
  lambda.leftCols(n).setZero();
  mu0.leftCols(n).setZero();
  double c = settings.initial_complementarity;
  if (guess != nullptr) {
    c *= settings.warm_start_complementarity;
    const int ml = std::min<int>(n, static_cast<int>(guess->dynamics_multiplier.cols()));
    const int mm = std::min<int>(n, static_cast<int>(guess->bound_multiplier.cols()));
    for (int j = 0; j < ml; ++j)
      for (int i = 0; i < 6; ++i) {
        const double l = guess->dynamics_multiplier(i, j);
        lambda(i, j) = std::isfinite(l) ? l : 0.0;
      }
    for (int j = 0; j < mm; ++j)
      for (int a = 0; a < 2; ++a) {
        const double m = guess->bound_multiplier(a, j);
        mu0(a, j) = std::isfinite(m) ? m : 0.0;
      }
  } else {
    ++info.iterations;  // one factorisation
    if (!estimate_multipliers()) {
      lambda.leftCols(n).setZero();
      mu0.leftCols(n).setZero();
    }
  }
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      const double m = mu0(a, j);
      zl(a, j) = finite_lower(a, j) ? c * w_zmp * sl(a, j) + max2(m, 0.0) : 0.0;
      zu(a, j) = finite_upper(a, j) ? c * w_zmp * su(a, j) + max2(-m, 0.0) : 0.0;
    }
}

// r_p = E v - e: A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k (world frame, eq. IP.4), and
// r_d = Q (v - y) + E^T lambda - (z_l - z_u) (eq. IP.3), each with the relative measure of
// compute_kkt_residuals (eq. IP.12); the complementarity of mu = z_l - z_u likewise.
Residuals InteriorPointSolver::Workspace::residuals() {
  Residuals r;
  double prev[6];
  for (int i = 0; i < 6; ++i) prev[i] = x0(i);
  for (int j = 0; j < n; ++j) {
    const double cs = rot(0, j), sn = rot(1, j);
    double x[6];
    for (int i = 0; i < 6; ++i) x[i] = cbar(i, j);
    x[0] = cs * cbar(0, j) - sn * cbar(3, j);
    x[3] = sn * cbar(0, j) + cs * cbar(3, j);

    // Dynamics.
    const SampleDynamics& d = dyn(j);
    double dyn_scale = 1.0, dyn_norm = 0.0;
    for (int o = 0; o < 6; o += 3) {
      const double ua = u(o / 3, j);
      const double p0 = prev[o], p1 = prev[o + 1], p2 = prev[o + 2];
      const double r0 = p0 + d.T * p1 + d.a13 * p2 + d.b1 * ua - x[o];
      const double r1 = p1 + d.T * p2 + d.b2 * ua - x[o + 1];
      const double r2 = p2 + d.T * ua - x[o + 2];
      rp(o, j) = r0, rp(o + 1, j) = r1, rp(o + 2, j) = r2;
      dyn_norm = max2(dyn_norm, max2(std::fabs(r0), max2(std::fabs(r1), std::fabs(r2))));
      const double a0 = std::fabs(p0), a1 = std::fabs(p1), a2 = std::fabs(p2);
      const double au = std::fabs(ua);
      dyn_scale = max2(dyn_scale, a0 + d.T * a1 + std::fabs(d.a13) * a2 + std::fabs(d.b1) * au);
      dyn_scale = max2(dyn_scale, max2(a1 + d.T * a2 + d.b2 * au, a2 + d.T * au));
      dyn_scale = max2(dyn_scale, max2(std::fabs(x[o]),
                                       max2(std::fabs(x[o + 1]), std::fabs(x[o + 2]))));
    }
    r.dynamics = max2(r.dynamics, dyn_norm / dyn_scale);
    for (int i = 0; i < 6; ++i) prev[i] = x[i];

    // Stationarity in cbar_k: E^T lambda there is Rbar_k^T (-lambda_k + A_k^T lambda_{k+1});
    // gs holds the magnitudes |A_k|^T |lambda_{k+1}| of the scale.
    double g[6], gs[6];
    double st_scale = 1.0, st_norm = 0.0;
    for (int i = 0; i < 6; ++i) {
      g[i] = -lambda(i, j), gs[i] = 0.0;
      st_scale = max2(st_scale, std::fabs(lambda(i, j)));
    }
    if (j + 1 < n) {
      const SampleDynamics& dn = dyn(j + 1);
      for (int o = 0; o < 6; o += 3) {
        const double l0 = lambda(o, j + 1), l1 = lambda(o + 1, j + 1), l2 = lambda(o + 2, j + 1);
        g[o] += l0, g[o + 1] += dn.T * l0 + l1, g[o + 2] += dn.a13 * l0 + dn.T * l1 + l2;
        const double a0 = std::fabs(l0), a1 = std::fabs(l1), a2 = std::fabs(l2);
        gs[o] = a0, gs[o + 1] = dn.T * a0 + a1, gs[o + 2] = std::fabs(dn.a13) * a0 + dn.T * a1 + a2;
      }
      for (int i = 0; i < 6; ++i) st_scale = max2(st_scale, gs[i]);
    }
    const double gx = g[0], gy = g[3];
    g[0] = cs * gx + sn * gy, g[3] = -sn * gx + cs * gy;
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double mu = zl(a, j) - zu(a, j), v = cbar(o, j);
      const double grad_z = w_zmp * (v - ref(a, j));
      const double grad_v = w_vel * cbar(o + 1, j), grad_a = w_acc * cbar(o + 2, j);
      const double r0 = grad_z + g[o] - mu, r1 = grad_v + g[o + 1], r2 = grad_a + g[o + 2];
      rd(o, j) = r0, rd(o + 1, j) = r1, rd(o + 2, j) = r2;
      st_scale = max2(st_scale, max2(max2(std::fabs(mu), std::fabs(grad_z)),
                                     max2(std::fabs(grad_v), std::fabs(grad_a))));
      st_norm = max2(st_norm, max2(std::fabs(r0), max2(std::fabs(r1), std::fabs(r2))));

      // Complementarity as compute_kkt_residuals measures it: |mu| times the distance to the
      // bound that its sign names, over max(1, |mu|); bounds: violation and slack drift.
      const double lo = lower(a, j), hi = upper(a, j);
      const double am = std::fabs(mu);
      if (am > 0.0) {
        const double dist = mu > 0.0 ? std::fabs(v - lo) : std::fabs(hi - v);
        r.complementarity = max2(r.complementarity, am * dist / max2(1.0, am));
      }
      if (finite_lower(a, j)) {
        r.bounds = max2(r.bounds, max2(lo - v, std::fabs(v - lo - sl(a, j))));
        r.gap += sl(a, j) * zl(a, j);
      }
      if (finite_upper(a, j)) {
        r.bounds = max2(r.bounds, max2(v - hi, std::fabs(hi - v - su(a, j))));
        r.gap += su(a, j) * zu(a, j);
      }
    }
    r.stationarity = max2(r.stationarity, st_norm / st_scale);

    // Stationarity in u_{k-1}: w_jerk u + B^T lambda_k.
    double su_scale = 1.0, su_norm = 0.0;
    for (int o = 0; o < 6; o += 3) {
      const double l0 = lambda(o, j), l1 = lambda(o + 1, j), l2 = lambda(o + 2, j);
      const double ju = w_jerk * u(o / 3, j);
      const double ru = ju + d.b1 * l0 + d.b2 * l1 + d.T * l2;
      rdu(o / 3, j) = ru;
      su_norm = max2(su_norm, std::fabs(ru));
      const double bl = std::fabs(d.b1) * std::fabs(l0) + d.b2 * std::fabs(l1) +
                        d.T * std::fabs(l2);
      su_scale = max2(su_scale, max2(std::fabs(ju), bl));
    }
    r.stationarity = max2(r.stationarity, su_norm / su_scale);
  }
  for (double* v : {&r.stationarity, &r.dynamics, &r.complementarity, &r.bounds, &r.gap})
    if (std::isnan(*v)) *v = INFINITY;
  return r;
}

// D = G^-1 with G = Q + Z_l S_l^-1 + Z_u S_u^-1 on the bounded components (eq. IP.6).
void InteriorPointSolver::Workspace::set_hessian() {
  for (int j = 0; j < n; ++j) {
    Vector6& d = schur.stage(j).d_state;
    for (int a = 0; a < 2; ++a) {
      double g = w_zmp;
      if (finite_lower(a, j)) g += zl(a, j) / sl(a, j);
      if (finite_upper(a, j)) g += zu(a, j) / su(a, j);
      d(3 * a) = 1.0 / g;
      d(3 * a + 1) = 1.0 / w_vel;
      d(3 * a + 2) = 1.0 / w_acc;
    }
  }
}

bool InteriorPointSolver::Workspace::factor() {
  if (schur.factor()) return true;
  info.message = "the Schur complement lost positive definiteness";
  return false;
}

// The multipliers that make the start optimal with its ZMP path fixed (eq. IP.14): the EQP
// with D = 0 on every ZMP component (as the active-set method fixes a bound) has the start
// as its only solution; lambda comes from its Schur system, mu from the ZMP rows of r_d.
bool InteriorPointSolver::Workspace::estimate_multipliers() {
  zl.leftCols(n).setZero();
  zu.leftCols(n).setZero();
  residuals();
  for (int j = 0; j < n; ++j)
    schur.stage(j).d_state << 0.0, 1.0 / w_vel, 1.0 / w_acc, 0.0, 1.0 / w_vel, 1.0 / w_acc;
  if (!schur.factor()) return false;
  rt.leftCols(n) = rd.leftCols(n);
  rtu.leftCols(n) = rdu.leftCols(n);
  newton();
  lambda.leftCols(n) += dlam.leftCols(n);
  residuals();
  for (int j = 0; j < n; ++j) mu0(0, j) = rd(0, j), mu0(1, j) = rd(3, j);
  return mu0.leftCols(n).allFinite() && lambda.leftCols(n).allFinite();
}

// Solves G dv + E^T dlambda = -r~, E dv = -r_p (eq. IP.7-8) with S factored:
// dv0 = -D r~, S dlambda = r_p + E dv0, dv = dv0 - D E^T dlambda.
void InteriorPointSolver::Workspace::newton() {
  double px[6] = {0, 0, 0, 0, 0, 0};  // Rbar_{k-1} dv0_{k-1} (0 for k = 1: x_0 is given)
  for (int j = 0; j < n; ++j) {
    const Vector6& d = schur.stage(j).d_state;
    for (int i = 0; i < 6; ++i) dv(i, j) = -d(i) * rt(i, j);
    du(0, j) = -rtu(0, j) / w_jerk, du(1, j) = -rtu(1, j) / w_jerk;
    // dlam <- r_p,k + A_{k-1} Rbar_{k-1} dv0_{k-1} + B_{k-1} du0_{k-1} - Rbar_k dv0_k.
    const SampleDynamics& dk = dyn(j);
    const double cs = rot(0, j), sn = rot(1, j);
    double wx[6];
    for (int i = 0; i < 6; ++i) wx[i] = dv(i, j);
    wx[0] = cs * dv(0, j) - sn * dv(3, j);
    wx[3] = sn * dv(0, j) + cs * dv(3, j);
    for (int o = 0; o < 6; o += 3) {
      const double ua = du(o / 3, j);
      dlam(o, j) = rp(o, j) + px[o] + dk.T * px[o + 1] + dk.a13 * px[o + 2] + dk.b1 * ua - wx[o];
      dlam(o + 1, j) = rp(o + 1, j) + px[o + 1] + dk.T * px[o + 2] + dk.b2 * ua - wx[o + 1];
      dlam(o + 2, j) = rp(o + 2, j) + px[o + 2] + dk.T * ua - wx[o + 2];
    }
    for (int i = 0; i < 6; ++i) px[i] = wx[i];
  }
  schur.solve(dlam.leftCols(n));
  correct(dlam);
}

// dv -= D E^T l, du -= B^T l / w_jerk: E^T l is Rbar_k^T (-l_k + A_k^T l_{k+1}) on cbar_k and
// B_{k-1}^T l_k on u_{k-1} (eq. IP.8).
void InteriorPointSolver::Workspace::correct(const Matrix6X& l) {
  for (int j = 0; j < n; ++j) {
    double g[6];
    for (int i = 0; i < 6; ++i) g[i] = -l(i, j);
    if (j + 1 < n) {
      const SampleDynamics& dn = dyn(j + 1);
      for (int o = 0; o < 6; o += 3) {
        const double l0 = l(o, j + 1), l1 = l(o + 1, j + 1), l2 = l(o + 2, j + 1);
        g[o] += l0, g[o + 1] += dn.T * l0 + l1, g[o + 2] += dn.a13 * l0 + dn.T * l1 + l2;
      }
    }
    const double cs = rot(0, j), sn = rot(1, j), gx = g[0], gy = g[3];
    g[0] = cs * gx + sn * gy, g[3] = -sn * gx + cs * gy;
    const Vector6& d = schur.stage(j).d_state;
    for (int i = 0; i < 6; ++i) dv(i, j) -= d(i) * g[i];
    const SampleDynamics& dk = dyn(j);
    for (int o = 0; o < 6; o += 3)
      du(o / 3, j) -= (dk.b1 * l(o, j) + dk.b2 * l(o + 1, j) + dk.T * l(o + 2, j)) / w_jerk;
  }
}

// rt <- r_p + E dv: how far the step misses E dv = -r_p, returned relative to the size of the
// iterate and the step (as the dynamics residual is measured, eq. IP.12).
double InteriorPointSolver::Workspace::newton_defect() {
  double px[6] = {0, 0, 0, 0, 0, 0};  // Rbar_{k-1} dv_{k-1}
  double worst = 0.0;
  for (int j = 0; j < n; ++j) {
    const SampleDynamics& dk = dyn(j);
    const double cs = rot(0, j), sn = rot(1, j);
    double wx[6];
    for (int i = 0; i < 6; ++i) wx[i] = dv(i, j);
    wx[0] = cs * dv(0, j) - sn * dv(3, j);
    wx[3] = sn * dv(0, j) + cs * dv(3, j);
    double norm = 0.0, scale = 1.0;
    for (int o = 0; o < 6; o += 3) {
      const double ua = du(o / 3, j);
      rt(o, j) = rp(o, j) + px[o] + dk.T * px[o + 1] + dk.a13 * px[o + 2] + dk.b1 * ua - wx[o];
      rt(o + 1, j) = rp(o + 1, j) + px[o + 1] + dk.T * px[o + 2] + dk.b2 * ua - wx[o + 1];
      rt(o + 2, j) = rp(o + 2, j) + px[o + 2] + dk.T * ua - wx[o + 2];
    }
    for (int i = 0; i < 6; ++i) {
      norm = max2(norm, std::fabs(rt(i, j)));
      scale = max2(scale, max2(std::fabs(wx[i]), std::fabs(cbar(i, j))));
      px[i] = wx[i];
    }
    worst = max2(worst, norm / scale);
  }
  return std::isnan(worst) ? INFINITY : worst;
}

// Iterative refinement of a Newton step (as the active set's eq. 5.9): with rho = r_p + E dv,
// S c = rho, dlambda += c and dv -= D E^T c, until rho is below a tenth of the dynamics
// tolerance or stops halving (at most refinement_steps passes). The stationarity rows are
// unchanged.
void InteriorPointSolver::Workspace::refine_newton() {
  double previous = INFINITY;
  for (int pass = 0; pass < settings.refinement_steps; ++pass) {
    const double defect = newton_defect();
    // Done, or no longer halving (rounding level for this S).
    if (!(defect > 0.1 * settings.dynamics_tolerance) || !(defect < 0.5 * previous)) return;
    previous = defect;
    schur.solve(rt.leftCols(n));
    dlam.leftCols(n) += rt.leftCols(n);
    correct(rt);
  }
}

// The slack steps of a primal step (eq. IP.5): ds_l = dv, ds_u = -dv on the ZMP components.
// Both methods start feasible (s = v - l), so v - l - s stays at rounding level and is not
// fed back: that noise (eps |v|) would be amplified by z / s.
void InteriorPointSolver::Workspace::slack_step(Eigen::Matrix2Xd& ds_l,
                                                Eigen::Matrix2Xd& ds_u) const {
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      const double step = dv(3 * a, j);
      ds_l(a, j) = finite_lower(a, j) ? step : 0.0;
      ds_u(a, j) = finite_upper(a, j) ? -step : 0.0;
    }
}

// The largest step (up to 1e300) keeping s + alpha ds > 0 on the finite bounds (eq. IP.10,
// before the step fraction).
double InteriorPointSolver::Workspace::max_step(const Eigen::Matrix2Xd& ds_l,
                                                 const Eigen::Matrix2Xd& ds_u) const {
  double alpha = 1e300;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      if (finite_lower(a, j) && ds_l(a, j) < 0.0) alpha = min2(alpha, -sl(a, j) / ds_l(a, j));
      if (finite_upper(a, j) && ds_u(a, j) < 0.0) alpha = min2(alpha, -su(a, j) / ds_u(a, j));
    }
  return alpha;
}

// The same for z + alpha dz > 0.
double InteriorPointSolver::Workspace::max_dual_step(const Eigen::Matrix2Xd& dz_l,
                                                      const Eigen::Matrix2Xd& dz_u) const {
  double alpha = 1e300;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      if (finite_lower(a, j) && dz_l(a, j) < 0.0) alpha = min2(alpha, -zl(a, j) / dz_l(a, j));
      if (finite_upper(a, j) && dz_u(a, j) < 0.0) alpha = min2(alpha, -zu(a, j) / dz_u(a, j));
    }
  return alpha;
}

bool InteriorPointSolver::Workspace::step_is_finite() const {
  double sum = 0.0;  // NaN or inf anywhere makes the sum non-finite
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 6; ++i) sum += 0.0 * (dv(i, j) + dlam(i, j));
    sum += 0.0 * (du(0, j) + du(1, j) + dzl(0, j) + dzl(1, j) + dzu(0, j) + dzu(1, j));
  }
  return std::isfinite(sum);
}

// v += alpha dv, lambda += alpha dlambda, s += alpha ds and, for the primal-dual method,
// z += alpha dz. The step fraction keeps s and z positive.
void InteriorPointSolver::Workspace::take_step(double alpha, bool dual) {
  cbar.leftCols(n) += alpha * dv.leftCols(n);
  u.leftCols(n) += alpha * du.leftCols(n);
  lambda.leftCols(n) += alpha * dlam.leftCols(n);
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      if (finite_lower(a, j)) {
        sl(a, j) = max2(sl(a, j) + alpha * dsl(a, j), 1e-300);
        if (dual) zl(a, j) = max2(zl(a, j) + alpha * dzl(a, j), 1e-300);
      }
      if (finite_upper(a, j)) {
        su(a, j) = max2(su(a, j) + alpha * dsu(a, j), 1e-300);
        if (dual) zu(a, j) = max2(zu(a, j) + alpha * dzu(a, j), 1e-300);
      }
    }
}

// The change of f - (z_l - z_u)^T v along t dv is t slope + t^2/2 curvature, exactly (no
// cancellation): slope = (grad f - z_l + z_u)^T dv, curvature = dv^T Q dv (eq. IP.20).
void InteriorPointSolver::Workspace::directional(double& slope, double& curvature) const {
  slope = 0.0, curvature = 0.0;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double gz = w_zmp * (cbar(o, j) - ref(a, j)) - zl(a, j) + zu(a, j);
      slope += gz * dv(o, j) + w_vel * cbar(o + 1, j) * dv(o + 1, j) +
               w_acc * cbar(o + 2, j) * dv(o + 2, j) + w_jerk * u(a, j) * du(a, j);
      curvature += w_zmp * dv(o, j) * dv(o, j) + w_vel * dv(o + 1, j) * dv(o + 1, j) +
                   w_acc * dv(o + 2, j) * dv(o + 2, j) + w_jerk * du(a, j) * du(a, j);
    }
}

void InteriorPointSolver::Workspace::keep_best(const Residuals& r) {
  const double merit = r.worst();
  if (!(merit < best_merit)) return;
  best_merit = merit;
  best_cbar.leftCols(n) = cbar.leftCols(n);
  best_lambda.leftCols(n) = lambda.leftCols(n);
  best_u.leftCols(n) = u.leftCols(n);
  best_zl.leftCols(n) = zl.leftCols(n);
  best_zu.leftCols(n) = zu.leftCols(n);
  best_sl.leftCols(n) = sl.leftCols(n);
  best_su.leftCols(n) = su.leftCols(n);
}

void InteriorPointSolver::Workspace::restore_best() {
  if (!std::isfinite(best_merit)) return;  // never evaluated: keep the start
  cbar.leftCols(n) = best_cbar.leftCols(n);
  lambda.leftCols(n) = best_lambda.leftCols(n);
  u.leftCols(n) = best_u.leftCols(n);
  zl.leftCols(n) = best_zl.leftCols(n);
  zu.leftCols(n) = best_zu.leftCols(n);
  sl.leftCols(n) = best_sl.leftCols(n);
  su.leftCols(n) = best_su.leftCols(n);
}

bool InteriorPointSolver::Workspace::converged(const Residuals& r) const {
  const InteriorPointSettings& s = settings;
  return r.stationarity <= s.stationarity_tolerance && r.dynamics <= s.dynamics_tolerance &&
         r.complementarity <= s.complementarity_tolerance && r.bounds <= s.bound_tolerance;
}

// Mehrotra's predictor-corrector (docs/interior_point.md, Sec. 3).
SolveStatus InteriorPointSolver::Workspace::run_primal_dual() {
  const InteriorPointSettings& s = settings;
  for (;;) {
    const Residuals r = residuals();
    keep_best(r);
    kappa = r.gap / max2(bounded, 1);
    if (converged(r)) return SolveStatus::solved;
    if (!std::isfinite(r.worst())) {
      info.message = "a non-finite residual";
      return SolveStatus::numerical_failure;
    }
    if (info.iterations >= s.max_iterations) {
      info.message = "max_iterations reached; the solution is the best iterate";
      return SolveStatus::iteration_limit;
    }
    ++info.iterations;
    set_hessian();
    if (!factor()) return SolveStatus::numerical_failure;

    // Predictor (affine scaling, eq. IP.11 with sigma = 0): r_c = -s z, r~ = r_d + z_l - z_u.
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) rt(3 * a, j) += zl(a, j) - zu(a, j);
    newton();
    slack_step(dsl_aff, dsu_aff);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {  // dz = (r_c - z ds) / s = -z (1 + ds / s)
        dzl_aff(a, j) = finite_lower(a, j) ? -zl(a, j) * (1.0 + dsl_aff(a, j) / sl(a, j)) : 0.0;
        dzu_aff(a, j) = finite_upper(a, j) ? -zu(a, j) * (1.0 + dsu_aff(a, j) / su(a, j)) : 0.0;
      }
    const double alpha_p = min2(1.0, max_step(dsl_aff, dsu_aff));
    const double alpha_d = min2(1.0, max_dual_step(dzl_aff, dzu_aff));
    double gap_aff = 0.0;
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        if (finite_lower(a, j))
          gap_aff += (sl(a, j) + alpha_p * dsl_aff(a, j)) * (zl(a, j) + alpha_d * dzl_aff(a, j));
        if (finite_upper(a, j))
          gap_aff += (su(a, j) + alpha_p * dsu_aff(a, j)) * (zu(a, j) + alpha_d * dzu_aff(a, j));
      }
    const double ratio = r.gap > 0.0 ? min2(1.0, max2(0.0, gap_aff / r.gap)) : 0.0;
    const double sigma_mu = ratio * ratio * ratio * kappa;  // sigma = (mu_aff / mu)^3

    // Corrector: r_c = sigma mu - s z - ds_aff dz_aff; r~ = r_d - r_cl / s_l + r_cu / s_u
    // (eq. IP.7, IP.11); the r_c wait in dz until ds is known.
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        double& t = rt(3 * a, j);
        if (finite_lower(a, j)) {
          dzl(a, j) = sigma_mu - sl(a, j) * zl(a, j) - dsl_aff(a, j) * dzl_aff(a, j);
          t -= dzl(a, j) / sl(a, j);
        }
        if (finite_upper(a, j)) {
          dzu(a, j) = sigma_mu - su(a, j) * zu(a, j) - dsu_aff(a, j) * dzu_aff(a, j);
          t += dzu(a, j) / su(a, j);
        }
      }
    newton();
    refine_newton();
    slack_step(dsl, dsu);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {  // dz = (r_c - z ds) / s (eq. IP.9)
        dzl(a, j) = finite_lower(a, j) ? (dzl(a, j) - zl(a, j) * dsl(a, j)) / sl(a, j) : 0.0;
        dzu(a, j) = finite_upper(a, j) ? (dzu(a, j) - zu(a, j) * dsu(a, j)) / su(a, j) : 0.0;
      }
    if (!step_is_finite()) {
      info.message = "a non-finite Newton step";
      return SolveStatus::numerical_failure;
    }
    // The step fraction tends to 1 as the predictor closes the gap (ratio -> 0), which keeps
    // the last steps superlinear (eq. IP.10).
    const double eta = max2(s.step_fraction, 1.0 - ratio);
    take_step(min2(1.0, eta * min2(max_step(dsl, dsu), max_dual_step(dzl, dzu))), true);
  }
}

// The paper's log-barrier method (docs/interior_point.md, Sec. 4): Newton steps on
// f + kappa phi subject to E v = e (eq. 12-13), kappa decreased geometrically.
SolveStatus InteriorPointSolver::Workspace::run_barrier(bool warm) {
  const InteriorPointSettings& s = settings;
  if (bounded == 0) {
    kappa = 0.0;
  } else {
    // kappa_0 (eq. IP.19): the gap m kappa of the central path set to the gap between f at
    // the start and its lower bound, f at the minimiser of the QP without bounds (one Newton
    // step with G = Q), as ref. [11], Sec. 11.3.1, recommends.
    zl.leftCols(n).setZero();
    zu.leftCols(n).setZero();
    residuals();
    ++info.iterations;
    set_hessian();
    if (!factor()) return SolveStatus::numerical_failure;
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    newton();
    double slope = 0.0, curvature = 0.0;
    directional(slope, curvature);
    kappa = s.barrier_initial * max2(-(slope + 0.5 * curvature), 0.0) / bounded;
    if (warm) kappa *= s.warm_start_complementarity;
    if (!std::isfinite(kappa)) {
      info.message = "a non-finite Newton step";
      return SolveStatus::numerical_failure;
    }
    kappa = max2(max2(kappa, s.barrier_final), 1e-3 * s.complementarity_tolerance);
  }
  int decreases = 0;
  for (;;) {
    // z = kappa / s (eq. IP.18) makes r_d the gradient of the Lagrangian of (12).
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        zl(a, j) = finite_lower(a, j) ? kappa / sl(a, j) : 0.0;
        zu(a, j) = finite_upper(a, j) ? kappa / su(a, j) : 0.0;
      }
    const Residuals r = residuals();
    keep_best(r);
    const bool stationary = r.stationarity <= s.stationarity_tolerance &&
                            r.dynamics <= s.dynamics_tolerance && r.bounds <= s.bound_tolerance;
    const bool last_kappa = r.complementarity <= s.complementarity_tolerance ||
                            (s.barrier_final > 0.0 && kappa <= s.barrier_final);
    if (stationary && last_kappa) return SolveStatus::solved;
    if (!std::isfinite(r.worst())) {
      info.message = "a non-finite residual";
      return SolveStatus::numerical_failure;
    }
    if (r.dynamics > kLostFeasibility) {  // a feasible method whose steps no longer are
      info.message = "the Newton steps lost the dynamics (ill-conditioned problem)";
      return SolveStatus::numerical_failure;
    }
    if (!last_kappa && r.stationarity <= s.centering_tolerance &&
        r.dynamics <= s.centering_tolerance && decreases < kMaxBarrierDecreases) {
      kappa = max2(kappa * s.barrier_decrease, s.barrier_final);  // centred: the next problem
      ++decreases;
      continue;
    }
    if (info.iterations >= s.max_iterations) {
      info.message = "max_iterations reached; the solution is the best iterate";
      return SolveStatus::iteration_limit;
    }
    ++info.iterations;
    decreases = 0;
    set_hessian();  // G = Q + kappa / s_l^2 + kappa / s_u^2 (eq. 13, IP.18)
    if (!factor()) return SolveStatus::numerical_failure;
    rt.leftCols(n) = rd.leftCols(n);  // the gradient of the Lagrangian of (12)
    rtu.leftCols(n) = rdu.leftCols(n);
    newton();
    refine_newton();
    dzl.leftCols(n).setZero();
    dzu.leftCols(n).setZero();
    if (!step_is_finite()) {
      info.message = "a non-finite Newton step";
      return SolveStatus::numerical_failure;
    }
    // Backtracking line search on f + kappa phi (eq. IP.20) from the largest step that keeps
    // strict feasibility; the change is evaluated without cancellation. The merit is the
    // Lagrangian f + kappa phi + nu^T (E v - e), nu = lambda + dlambda (on E v = e it is
    // f + kappa phi); by (IP.7) its slope along dv is -dv^T G dv, summed directly: the
    // product grad^T dv cancels to rounding noise near the centre when the multipliers are
    // large, and nu^T r_p can flip its sign.
    double slope = 0.0, curvature = 0.0;
    directional(slope, curvature);  // curvature = dv^T Q dv; slope recomputed below
    slope = -curvature;
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        const double step = dv(3 * a, j);
        if (finite_lower(a, j)) slope -= zl(a, j) / sl(a, j) * step * step;
        if (finite_upper(a, j)) slope -= zu(a, j) / su(a, j) * step * step;
      }
    slack_step(dsl, dsu);
    double t = min2(1.0, s.step_fraction * max_step(dsl, dsu));
    if (slope < 0.0) {
      for (int bt = 0; bt < s.max_backtracking; ++bt, t *= s.backtracking) {
        double change = t * slope + 0.5 * t * t * curvature;
        for (int j = 0; j < n; ++j)
          for (int a = 0; a < 2; ++a) {
            if (finite_lower(a, j)) change -= kappa * log1p_nonlinear(t * dsl(a, j) / sl(a, j));
            if (finite_upper(a, j)) change -= kappa * log1p_nonlinear(t * dsu(a, j) / su(a, j));
          }
        if (change <= s.armijo * t * slope) break;
      }
    }
    take_step(t, false);
  }
}

void InteriorPointSolver::Workspace::write_solution(const Problem& p) {
  if (solution.size() != n) solution.resize(n);  // allocates only when N changes
  active.reset(n);
  for (int j = 0; j < n; ++j) {
    const double cs = rot(0, j), sn = rot(1, j);
    solution.state.col(j) = cbar.col(j);
    solution.state(0, j) = cs * cbar(0, j) - sn * cbar(3, j);
    solution.state(3, j) = sn * cbar(0, j) + cs * cbar(3, j);
    solution.jerk.col(j) = u.col(j);
    solution.dynamics_multiplier.col(j) = lambda.col(j);
    for (int a = 0; a < 2; ++a) {
      solution.bound_multiplier(a, j) = zl(a, j) - zu(a, j);
      // eq. IP.17: active where the barrier curvature z / s exceeds the ZMP weight.
      if (finite_lower(a, j) && zl(a, j) > w_zmp * sl(a, j))
        active.at(j + 1, a) = BoundState::lower;
      if (finite_upper(a, j) && zu(a, j) > w_zmp * su(a, j))
        active.at(j + 1, a) = BoundState::upper;
    }
  }
  info.objective = objective(p, solution);
  info.active_set_size = active.count();
}

InteriorPointSolver::InteriorPointSolver(int max_samples, InteriorPointSettings settings) {
  settings.validate();
  if (max_samples < 1) {
    throw std::invalid_argument("InteriorPointSolver: max_samples = " +
                                std::to_string(max_samples) + ": must be at least 1");
  }
  work_ = std::make_unique<Workspace>(max_samples, settings);
}

InteriorPointSolver::~InteriorPointSolver() = default;
InteriorPointSolver::InteriorPointSolver(InteriorPointSolver&&) noexcept = default;
InteriorPointSolver& InteriorPointSolver::operator=(InteriorPointSolver&&) noexcept = default;

SolveStatus InteriorPointSolver::solve(const Problem& problem) {
  return solve_impl(problem, nullptr);
}

SolveStatus InteriorPointSolver::solve(const Problem& problem, const Solution& guess) {
  return solve_impl(problem, guess.size() > 0 ? &guess : nullptr);
}

SolveStatus InteriorPointSolver::solve_impl(const Problem& problem, const Solution* guess) {
  Workspace& w = *work_;
  const InteriorPointSettings& s = w.settings;
  const auto start = std::chrono::steady_clock::now();
  w.info = SolveInfo{};
  w.kappa = 0.0;
  ProblemLimits limits;
  limits.max_samples = w.capacity;
  const ProblemError error = check_problem(problem, limits);
  if (!error.ok) {
    std::snprintf(w.message, sizeof w.message, "%s%s", error.message,
                  problem.size() > w.capacity ? " (the solver's capacity)" : "");
    w.info.message = w.message;
    w.info.status = SolveStatus::invalid_problem;
    return w.info.status;
  }
  if (problem.footstep_count() > 0) {
    w.info.message = "footsteps: footstep variables are not supported by the interior-point "
                     "solver yet (use the active-set solver)";
    w.info.status = SolveStatus::invalid_problem;
    return w.info.status;
  }
  w.load(problem);
  w.start(guess);
  w.start_multipliers(guess);
  w.best_merit = INFINITY;
  w.info.status = s.method == InteriorPointSettings::Method::barrier
                      ? w.run_barrier(guess != nullptr)
                      : w.run_primal_dual();
  if (w.info.status != SolveStatus::solved) w.restore_best();
  w.write_solution(problem);

  if (s.check_kkt && w.info.status == SolveStatus::solved) {
    Weights solved_weights = problem.weights;  // the regularised problem actually solved
    if (solved_weights.acceleration == 0.0) solved_weights.acceleration = w.w_acc;
    w.info.kkt = compute_kkt_residuals(problem, w.solution, solved_weights);
    const KktResiduals& r = w.info.kkt;
    // Stopped on purpose at kappa = barrier_final: complementarity is about kappa.
    const bool barrier_stop =
        s.method == InteriorPointSettings::Method::barrier && s.barrier_final > 0.0;
    const double worst =
        barrier_stop ? std::max({r.stationarity_relative, r.dynamics_relative, r.bound_violation})
                     : r.max_relative();
    if (!(worst <= s.kkt_tolerance)) {
      std::snprintf(w.message, sizeof w.message,
                    "the KKT residual %.3g of the result exceeds kkt_tolerance (stationarity "
                    "%.3g, dynamics %.3g, bounds %.3g, complementarity %.3g)",
                    worst, r.stationarity_relative, r.dynamics_relative, r.bound_violation,
                    r.complementarity_relative);
      w.info.message = w.message;
      w.info.status = SolveStatus::numerical_failure;
    }
  }
  w.info.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return w.info.status;
}

const Solution& InteriorPointSolver::solution() const { return work_->solution; }
const ActiveSet& InteriorPointSolver::active_set() const { return work_->active; }
const SolveInfo& InteriorPointSolver::info() const { return work_->info; }
double InteriorPointSolver::final_barrier() const { return work_->kappa; }
const InteriorPointSettings& InteriorPointSolver::settings() const { return work_->settings; }
int InteriorPointSolver::capacity() const { return work_->capacity; }

}  // namespace zmpc
