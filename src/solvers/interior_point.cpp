// Interior-point methods on the sparse QP (paper Sec. V-C; docs/interior_point.md). Both
// keep the bounded ZMP components strictly inside their bounds and take Newton steps on the
// same reduced system: a diagonal G (eq. IP.6) and the block-tridiagonal S = E G^-1 E^T
// (eq. IP.8), factored once per step by BlockTridiagonalSchur.
// - primal_dual: Mehrotra's predictor-corrector with bound multipliers z_l, z_u (Sec. 3).
// - barrier: the paper's log-barrier method, where z = kappa / s (Sec. 4).
// Footstep variables (Sec. 7, eq. IP.21-26) border the system: the shifts s enter the ZMP
// bounds and the reference through w_k = zbar_k - G_k s; one Schur solve per free shift
// component with the same factor, then a small dense system on the shifts.
#include "zmpc/solvers/interior_point.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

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
// The bounded start (eq. IP.27) replaces the centre start (IP.15) when the latter's states
// or jerks exceed this many times the scale of the problem's data: the unstable pendulum
// driven by the centre path (states growing like exp(sqrt(g / h) t)) then makes Newton steps
// from it cancel to rounding noise (N = 100, T = 0.1 s: 1e47).
constexpr double kStartGrowth = 1e6;
// The bounded start fixes a violating ZMP component this fraction of its rectangle's width
// inside (kOneSidedOffset for a one-sided bound), and accepts a free one at least that far
// inside; at most this many EQP solves (a bounded loop; each adds at least one fixed bound).
constexpr double kStartMargin = 0.05;
constexpr int kMaxStartRounds = 30;
// Cold start of a shift whose range has 0 on (or near) a bound: this fraction of the width
// inside (eq. IP.26).
constexpr double kShiftStartFraction = 0.05;
// Warm start: a guessed multiplier whose rounding error alone (eps |v|) exceeds the largest
// gradient term of the objective at the start carries no information about the problem
// (every stationarity row it enters is then rounding noise): it is not used.
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

using Matrix2 = Eigen::Matrix2d;
constexpr int kMaxShiftComponents = 2 * kMaxInteriorPointFootsteps;
using ReducedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                    kMaxShiftComponents, kMaxShiftComponents>;
using ReducedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxShiftComponents, 1>;

// A Newton direction: the step of v = (cbar, u), of lambda and of the shifts (column i),
// and that of w = zbar - G s, the bounded quantity (eq. IP.25), kept apart: near an active
// bound w barely moves while zbar follows the shift, and dzbar - G ds would lose the digits
// of dw that z / s then amplifies.
struct Direction {
  Matrix6X v, lam;
  Eigen::Matrix2Xd u, sh, w;
  void resize(int samples, int footsteps) {
    v.setZero(6, samples), lam.setZero(6, samples), u.setZero(2, samples);
    w.setZero(2, samples), sh.setZero(2, footsteps);
  }
};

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
  int footstep_capacity = 0;
  int n = 0;
  int m = 0;        // footstep variables
  int bounded = 0;  // the number of finite bounds (ZMP, and shifts of a non-zero range)
  double max_coordinate = ProblemLimits{}.max_abs_coordinate;  // of the guesses used

  // Problem data in the rotated variables, sample k at column k-1 (eq. IP.1).
  Eigen::Matrix2Xd rot;                   // (cos, sin) of theta_k
  Eigen::Matrix2Xd lower, upper;          // bounds on zbar_k - off_k (+-inf allowed)
  Eigen::Matrix2Xd has_lower, has_upper;  // 1 for a finite bound, else 0
  Eigen::Matrix2Xd ref;                   // R_k^T zref_k (moved by off_k, eq. IP.21)
  Vector6 x0;                             // initial state, world frame
  double w_zmp = 0, w_vel = 0, w_acc = 0, w_jerk = 0;

  // The iterate v = (cbar, u), lambda, the bound multipliers z and slacks s (eq. IP.2). The
  // slacks are variables: near an active bound s is far smaller than |v|, and v - l would
  // keep only a few of its digits (eq. IP.5).
  Matrix6X cbar, lambda;
  Eigen::Matrix2Xd u, zl, zu, sl, su;
  Matrix6X rd, rp;  // r_d on cbar (eq. IP.3) and r_p = E v - e (eq. IP.4)
  Eigen::Matrix2Xd rdu, mu0;  // r_d on u; the estimated bound multipliers (eq. IP.14)
  Eigen::Matrix2Xd gz;        // G of (IP.6) on zbar (w_zmp + z/s), for the border
  Eigen::Matrix2Xd start_fix;  // the bounded start (eq. IP.27): 0 free, else w fixed there
  Eigen::Matrix2Xd start_fixed;  // 1 where start_fix holds a fixed value
  // Newton right-hand side r~ (eq. IP.7) and the step.
  Matrix6X rt;
  Eigen::Matrix2Xd rtu, dsl, dsu, dzl, dzu, dsl_aff, dsu_aff, dzl_aff, dzu_aff;
  Direction step;
  // The best iterate so far.
  Matrix6X best_cbar, best_lambda;
  Eigen::Matrix2Xd best_u, best_zl, best_zu, best_sl, best_su;
  double best_merit = INFINITY;
  bool best_feasible = false;
  double kappa = 0.0;  // barrier parameter, or the average complementarity mu

  // Footstep variables (eq. IP.21; docs/formulation.md Sec. 7). Sample k's bounds and
  // reference move by off_k = G_k s (formulation eq. 7.2); G_k is stored per share: the
  // footstep index and a_ki R(theta_k)^T R(theta_i), two per sample. Shift component
  // c = 2 i + a is entry (a, i) of the 2 x m arrays.
  std::vector<int> share_index;  // [2(k-1) + j]
  std::vector<double> share_value;
  std::vector<Matrix2, Eigen::aligned_allocator<Matrix2>> share_map;
  Eigen::Matrix2Xd off;                    // G_k s, column k-1
  Eigen::Matrix2Xd sh, sh_lo, sh_hi;       // s and its bounds
  Eigen::Matrix2Xd sh_has_lo, sh_has_hi;   // 1 for a finite bound of a non-zero range
  Eigen::Matrix2Xd sh_fixed;               // 1 for a zero-width range: s = shift_min
  Eigen::VectorXd sh_weight, sh_curv, sh_terms;  // mu_i; mu_i + w_zmp sum_k a_ki^2; scale
  Eigen::Matrix2Xd tl, tu, yl, yu;         // slacks s - lo, hi - s and their multipliers
  Eigen::Matrix2Xd rs, rts, nu0, nu_fixed;  // r_d on s (IP.22), its r~, estimate, fixed nu
  Eigen::Matrix2Xd dtl, dtu, dyl, dyu, dtl_aff, dtu_aff, dyl_aff, dyu_aff, sh_tmp;
  Eigen::Matrix2Xd best_sh, best_tl, best_tu, best_yl, best_yu;
  // The border (eq. IP.24): the free shift components, their Schur solves V_c, Lambda_c,
  // and the reduced system M ds = rhs on the shifts.
  int nf = 0;
  int free_c[kMaxShiftComponents] = {};
  std::vector<Direction> border;
  ReducedMatrix reduced;
  ReducedVector reduced_rhs, reduced_step;
  Eigen::LLT<ReducedMatrix> reduced_llt;

  BlockTridiagonalSchur schur;
  Solution solution;
  ActiveSet active;
  SolveInfo info;
  char message[256] = {};

  Workspace(int cap, int footsteps, const InteriorPointSettings& s)
      : settings(s), capacity(cap), footstep_capacity(footsteps) {
    for (Eigen::Matrix2Xd* mat :
         {&rot, &lower, &upper, &has_lower, &has_upper, &ref, &u, &zl, &zu, &sl, &su, &rdu,
          &mu0, &gz, &start_fix, &start_fixed, &rtu, &dsl, &dsu, &dzl, &dzu, &dsl_aff, &dsu_aff,
          &dzl_aff, &dzu_aff,
          &best_u, &best_zl, &best_zu, &best_sl, &best_su, &off})
      mat->setZero(2, cap);
    for (Matrix6X* mat : {&cbar, &lambda, &rd, &rp, &rt, &best_cbar, &best_lambda})
      mat->setZero(6, cap);
    for (Eigen::Matrix2Xd* mat :
         {&sh, &sh_lo, &sh_hi, &sh_has_lo, &sh_has_hi, &sh_fixed, &tl, &tu, &yl, &yu, &rs, &rts,
          &nu0, &nu_fixed, &dtl, &dtu, &dyl, &dyu, &dtl_aff, &dtu_aff, &dyl_aff, &dyu_aff,
          &sh_tmp, &best_sh, &best_tl, &best_tu, &best_yl, &best_yu})
      mat->setZero(2, footsteps);
    sh_weight.setZero(footsteps), sh_curv.setZero(footsteps), sh_terms.setZero(footsteps);
    step.resize(cap, footsteps);
    if (footsteps > 0) {
      const std::size_t e = 2 * static_cast<std::size_t>(cap);
      share_index.assign(e, -1);
      share_value.assign(e, 0.0);
      share_map.assign(e, Matrix2::Zero());
      border.resize(2 * static_cast<std::size_t>(footsteps));
      for (Direction& b : border) b.resize(cap, 0);
    }
    active.state.reserve(2 * static_cast<std::size_t>(cap));
    active.footstep_state.reserve(2 * static_cast<std::size_t>(footsteps));
    schur.reserve(cap);
    solution.resize(cap, footsteps);
  }

  const SampleDynamics& dyn(int i) const { return schur.stage(i).dynamics; }  // i -> i+1
  bool finite_lower(int a, int j) const { return has_lower(a, j) > 0.0; }
  bool finite_upper(int a, int j) const { return has_upper(a, j) > 0.0; }
  bool shift_lower(int a, int i) const { return sh_has_lo(a, i) > 0.0; }
  bool shift_upper(int a, int i) const { return sh_has_hi(a, i) > 0.0; }
  bool shift_fixed(int a, int i) const { return sh_fixed(a, i) > 0.0; }
  double regularization_weight(const Weights& w) const {
    return settings.regularization * std::min({w.zmp, w.velocity, w.jerk});
  }
  std::size_t share(int j, int e) const {
    return 2 * static_cast<std::size_t>(j) + static_cast<std::size_t>(e);
  }
  // G_k x for shifts x (2 x m), sample k at column j = k-1 (formulation eq. 7.2).
  Vector2 shift_offset(int j, const Eigen::Matrix2Xd& x) const {
    Vector2 o = Vector2::Zero();
    if (m == 0) return o;
    for (int e = 0; e < kMaxFootstepsPerSample; ++e) {
      const int i = share_index[share(j, e)];
      if (i >= 0) o += share_map[share(j, e)] * x.col(i);
    }
    return o;
  }
  // out += G_k^T y (2 x m).
  void add_shift_transpose(int j, const Vector2& y, Eigen::Matrix2Xd& out) const {
    for (int e = 0; e < kMaxFootstepsPerSample; ++e) {
      const int i = share_index[share(j, e)];
      if (i >= 0) out.col(i) += share_map[share(j, e)].transpose() * y;
    }
  }
  // Column c of G_k.
  Vector2 shift_column(int j, int c) const {
    Vector2 g = Vector2::Zero();
    for (int e = 0; e < kMaxFootstepsPerSample; ++e)
      if (share_index[share(j, e)] == c / 2) g += share_map[share(j, e)].col(c % 2);
    return g;
  }

  void load(const Problem& p);
  void offsets() {
    for (int j = 0; j < n; ++j) off.col(j) = shift_offset(j, sh);
  }
  void start(const Solution* guess);
  double start_growth() const;
  bool bounded_start();
  void start_multipliers(const Solution* guess, bool estimated);
  bool start_is_feasible();
  double gradient_scale() const;
  // A guessed coordinate is used when finite and within the problem's max_abs_coordinate
  // (ProblemLimits, the bound of every coordinate of a valid problem).
  bool usable_coordinate(double v) const { return std::fabs(v) <= max_coordinate; }
  Residuals residuals();
  void set_hessian();
  bool factor();
  bool estimate_multipliers();
  void newton(Direction& d, int border_component = -1);
  void lagrangian_gradient(const Matrix6X& l, int j, double g[6]) const;
  void correct(Direction& d, const Matrix6X& l);
  double newton_defect(const Direction& d, bool homogeneous);
  void refine_newton(Direction& d, bool homogeneous);
  bool border_solves();
  bool shift_step(Direction& d);
  void slack_step(Eigen::Matrix2Xd& ds_l, Eigen::Matrix2Xd& ds_u, Eigen::Matrix2Xd& dt_l,
                  Eigen::Matrix2Xd& dt_u) const;
  double max_step(const Eigen::Matrix2Xd& ds_l, const Eigen::Matrix2Xd& ds_u,
                  const Eigen::Matrix2Xd& dt_l, const Eigen::Matrix2Xd& dt_u) const;
  double max_dual_step(const Eigen::Matrix2Xd& dz_l, const Eigen::Matrix2Xd& dz_u,
                       const Eigen::Matrix2Xd& dy_l, const Eigen::Matrix2Xd& dy_u) const;
  bool step_is_finite() const;
  void take_step(double alpha, bool dual);
  void directional(double& slope, double& curvature) const;
  void keep_best(const Residuals& r);
  void restore_best();
  bool converged(const Residuals& r) const;
  SolveStatus reduced_failure();
  SolveStatus run_primal_dual();
  SolveStatus run_barrier(bool warm);
  void write_solution();
};

void InteriorPointSolver::Workspace::load(const Problem& p) {
  n = p.size();
  m = p.footstep_count();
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
  off.leftCols(n).setZero();
  nf = 0;
  if (m == 0) return;
  // Shifts (eq. IP.21): a zero-width range fixes the component (no slack, no border
  // column; its multiplier is that of an equality); the others are free, with slacks on
  // their finite bounds.
  for (int i = 0; i < m; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    sh_weight(i) = f.weight;
    sh_curv(i) = f.weight;
    for (int a = 0; a < 2; ++a) {
      const double lo = f.shift_min(a), hi = f.shift_max(a);
      const bool fixed = !(hi > lo);
      sh_lo(a, i) = lo, sh_hi(a, i) = hi;
      sh_fixed(a, i) = fixed ? 1.0 : 0.0;
      sh_has_lo(a, i) = !fixed && std::isfinite(lo) ? 1.0 : 0.0;
      sh_has_hi(a, i) = !fixed && std::isfinite(hi) ? 1.0 : 0.0;
      bounded += static_cast<int>(sh_has_lo(a, i) + sh_has_hi(a, i));
    }
  }
  for (int c = 0; c < 2 * m; ++c)
    if (!shift_fixed(c % 2, c / 2)) free_c[nf++] = c;
  for (int j = 0; j < n; ++j) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(j)];
    for (int e = 0; e < kMaxFootstepsPerSample; ++e) {
      const FootstepShare& f = q.footsteps[static_cast<std::size_t>(e)];
      share_index[share(j, e)] = f.index;
      share_value[share(j, e)] = f.index >= 0 ? f.share : 0.0;
      if (f.index < 0) continue;
      const double d = p.footsteps[static_cast<std::size_t>(f.index)].theta - q.theta;
      Matrix2& g = share_map[share(j, e)];
      g << std::cos(d), -std::sin(d), std::sin(d), std::cos(d);  // R_k^T R_i
      g *= f.share;
      sh_curv(f.index) += w_zmp * f.share * f.share;
    }
  }
}

// The strictly feasible start (paper Sec. V-A, eq. IP.15): a ZMP path strictly inside the
// bounds, the jerk that reaches it, the states by the dynamics. Cold: the rectangle centres
// (the reference moved inside, for one-sided bounds). Warm: the guess's ZMP path, at least
// warm_start_margin of the width inside (eq. IP.16). With footstep variables the shifts come
// first (eq. IP.26): 0 (the plan) or the guess's, inside their ranges; the rectangles and
// the reference move with them. A guessed coordinate that is not finite or exceeds the
// problem's max_abs_coordinate is not used: that component starts cold (a 1e35 guess on a
// one-sided bound would put the start where rounding, eps |v|, exceeds the bound tolerance).
void InteriorPointSolver::Workspace::start(const Solution* guess) {
  const double margin = settings.warm_start_margin;
  const bool guessed_shifts = guess != nullptr && guess->footstep_count() == m;
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      const double lo = sh_lo(a, i), hi = sh_hi(a, i);
      double v = lo;
      if (!shift_fixed(a, i)) {
        double g = guessed_shifts ? guess->footstep_shift(a, i) : NAN;
        if (!usable_coordinate(g)) g = NAN;
        v = std::isfinite(g) ? g : 0.0;
        const bool fl = shift_lower(a, i), fu = shift_upper(a, i);
        if (fl && fu) {
          const double inside = (std::isfinite(g) ? margin : kShiftStartFraction) * (hi - lo);
          v = min2(max2(v, lo + inside), hi - inside);
        } else {
          if (fl) v = max2(v, lo + max2(kOneSidedOffset, 1e-9 * std::fabs(lo)));
          if (fu) v = min2(v, hi - max2(kOneSidedOffset, 1e-9 * std::fabs(hi)));
        }
      }
      sh(a, i) = v;
      tl(a, i) = shift_lower(a, i) ? v - lo : INFINITY;
      tu(a, i) = shift_upper(a, i) ? hi - v : INFINITY;
    }
  offsets();
  const int guessed =
      guess != nullptr ? std::min<int>(n, static_cast<int>(guess->state.cols())) : 0;
  Vector6 x = x0;
  for (int j = 0; j < n; ++j) {
    const double cs = rot(0, j), sn = rot(1, j);
    Vector2 g(NAN, NAN);  // the guess relative to the moved rectangle
    if (j < guessed) {
      const double gx = guess->state(0, j), gy = guess->state(3, j);
      if (usable_coordinate(gx) && usable_coordinate(gy))  // both: the rotation mixes them
        g << cs * gx + sn * gy - off(0, j), -sn * gx + cs * gy - off(1, j);
    }
    Vector2 w;  // zbar - off, inside [lower, upper]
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
      w(a) = v;
    }
    const Vector2 zbar = w + off.col(j);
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
      sl(a, j) = finite_lower(a, j) ? w(a) - lower(a, j) : INFINITY;
      su(a, j) = finite_upper(a, j) ? upper(a, j) - w(a) : INFINITY;
    }
  }
}

// How far the centre start (eq. IP.15) has run away: its largest state or jerk over the
// scale of the problem's data (1, the initial state, the finite bounds, the reference).
double InteriorPointSolver::Workspace::start_growth() const {
  double data = max2(1.0, x0.cwiseAbs().maxCoeff());
  double v = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < 2; ++a) {
      data = max2(data, std::fabs(ref(a, j)) + std::fabs(off(a, j)));
      if (finite_lower(a, j)) data = max2(data, std::fabs(lower(a, j)) + std::fabs(off(a, j)));
      if (finite_upper(a, j)) data = max2(data, std::fabs(upper(a, j)) + std::fabs(off(a, j)));
      v = max2(v, std::fabs(u(a, j)));
    }
    for (int i = 0; i < 6; ++i) v = max2(v, std::fabs(cbar(i, j)));
  }
  return std::isfinite(v) ? v / data : INFINITY;
}

// The bounded start (eq. IP.27), for previews where the centre path makes the CoM diverge:
// the minimiser of the equality-constrained QP (the bounds dropped) with some ZMP
// components fixed inside their rectangles, as the active set's first EQPs (eq. 6.3): while
// a free component is less than the margin inside (kStartMargin of the width; kOneSidedOffset
// for a one-sided bound), the farthest of each run of consecutive such samples is fixed at
// the margin on its side and the EQP solved again. Each EQP is one factorisation of S with
// D = 0 on the fixed components (as in eq. IP.14) and one Newton step (eq. IP.8, refined as
// IP.13) from a base point v = 0 except the fixed ZMP values, lambda = 0: every quantity is
// of the size of the solution, which stays bounded (the objective penalises a diverging
// CoM). The result is strictly inside every bound (s = w - l exactly), on the dynamics to
// rounding (r_p is not exactly 0: a forward recursion of the jerks would diverge again),
// and its multipliers are those of eq. IP.14 at this point: lambda of the last EQP, and
// mu = (r_d)_zbar, nonzero on the fixed components only. The shifts keep their start
// (eq. IP.26). False (the centre start is kept) if the rounds run out or S fails.
bool InteriorPointSolver::Workspace::bounded_start() {
  start_fix.leftCols(n).setZero();
  start_fixed.leftCols(n).setZero();
  zl.leftCols(n).setZero();
  zu.leftCols(n).setZero();
  yl.leftCols(m).setZero();
  yu.leftCols(m).setZero();
  // The margin inside (a, j)'s lower (side 0) or upper (side 1) bound.
  const auto margin = [&](int a, int j) {
    return finite_lower(a, j) && finite_upper(a, j)
               ? kStartMargin * (upper(a, j) - lower(a, j))
               : max2(kOneSidedOffset, 1e-9 * std::fabs(finite_lower(a, j) ? lower(a, j)
                                                                           : upper(a, j)));
  };
  for (int round = 0; round < kMaxStartRounds; ++round) {
    // The base point: 0, the fixed components at their values (w + off), lambda = 0.
    cbar.leftCols(n).setZero();
    u.leftCols(n).setZero();
    lambda.leftCols(n).setZero();
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a)
        if (start_fixed(a, j) > 0.0) cbar(3 * a, j) = start_fix(a, j) + off(a, j);
    residuals();
    for (int j = 0; j < n; ++j) {
      Vector6& d = schur.stage(j).d_state;
      for (int a = 0; a < 2; ++a) {
        d(3 * a) = start_fixed(a, j) > 0.0 ? 0.0 : 1.0 / w_zmp;
        d(3 * a + 1) = 1.0 / w_vel;
        d(3 * a + 2) = 1.0 / w_acc;
      }
    }
    ++info.iterations;  // one factorisation
    if (!schur.factor()) return false;
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    newton(step);
    refine_newton(step, false);
    cbar.leftCols(n) += step.v.leftCols(n);
    u.leftCols(n) += step.u.leftCols(n);
    lambda.leftCols(n) += step.lam.leftCols(n);
    if (!(cbar.leftCols(n).allFinite() && u.leftCols(n).allFinite() &&
          lambda.leftCols(n).allFinite()))
      return false;
    // Violation peaks of the free components (eq. 6.3 with the margin), per axis.
    bool added = false;
    for (int a = 0; a < 2; ++a) {
      int peak = -1, side = 0;
      double farthest = 0.0;
      for (int j = 0; j <= n; ++j) {
        int s = 0;  // 1: too near (or beyond) the lower bound, 2: the upper
        double beyond = 0.0;
        if (j < n && start_fixed(a, j) == 0.0) {
          const double w = cbar(3 * a, j) - off(a, j), e = margin(a, j);
          if (finite_lower(a, j) && w < lower(a, j) + e) s = 1, beyond = lower(a, j) + e - w;
          else if (finite_upper(a, j) && w > upper(a, j) - e)
            s = 2, beyond = w - (upper(a, j) - e);
        }
        if (peak >= 0 && s != side) {  // the run ends at j - 1
          start_fixed(a, peak) = 1.0;
          start_fix(a, peak) = side == 1 ? lower(a, peak) + margin(a, peak)
                                         : upper(a, peak) - margin(a, peak);
          added = true;
          peak = -1;
        }
        if (s == 0) continue;
        if (peak < 0 || beyond > farthest) peak = j, side = s, farthest = beyond;
      }
    }
    if (added) continue;
    // Strictly inside: the slacks, exactly w - l and u - w; the multipliers (eq. IP.14).
    residuals();
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        const double w = cbar(3 * a, j) - off(a, j);
        sl(a, j) = finite_lower(a, j) ? w - lower(a, j) : INFINITY;
        su(a, j) = finite_upper(a, j) ? upper(a, j) - w : INFINITY;
        mu0(a, j) = rd(3 * a, j);
      }
    nu0.leftCols(m) = rs.leftCols(m);
    return mu0.leftCols(n).allFinite() && nu0.leftCols(m).allFinite();
  }
  return false;
}

// Starting multipliers. Cold: lambda, mu and nu estimated at the start (eq. IP.14). Warm:
// the guess's (zero past its columns; nu when its footstep count is the problem's). Then
// z_l = max(mu, 0), z_u = max(-mu, 0) on top of a floor c w_zmp s, so that
// s z >= c w_zmp s^2 (c = initial_complementarity, times warm_start_complementarity when
// warm); the shifts' y likewise with the floor c h_i t, h_i = mu_i + w_zmp sum_k a_ki^2 the
// curvature of the objective in s_i (eq. IP.26).
// A guessed multiplier that is not finite is 0; one above gradient_scale() / eps (its
// rounding alone would exceed every gradient term of the objective at the start) makes the
// whole set untrustworthy: the multipliers are then estimated as for a cold start.
void InteriorPointSolver::Workspace::start_multipliers(const Solution* guess, bool estimated) {
  double c = settings.initial_complementarity;
  bool estimate = guess == nullptr && !estimated;
  if (!estimated) {
    lambda.leftCols(n).setZero();
    mu0.leftCols(n).setZero();
    nu0.leftCols(m).setZero();
  }
  if (guess != nullptr) {
    c *= settings.warm_start_complementarity;
    const double limit = gradient_scale() / kEpsilon;
    const auto take = [&](double v) {
      if (std::isfinite(v) && std::fabs(v) <= limit) return v;
      if (std::isfinite(v)) estimate = true;  // finite but huge: garbage
      return 0.0;
    };
    const int ml = std::min<int>(n, static_cast<int>(guess->dynamics_multiplier.cols()));
    const int mm = std::min<int>(n, static_cast<int>(guess->bound_multiplier.cols()));
    for (int j = 0; j < ml; ++j)
      for (int i = 0; i < 6; ++i) lambda(i, j) = take(guess->dynamics_multiplier(i, j));
    for (int j = 0; j < mm; ++j)
      for (int a = 0; a < 2; ++a) mu0(a, j) = take(guess->bound_multiplier(a, j));
    if (guess->footstep_multiplier.cols() == m)
      for (int i = 0; i < m; ++i)
        for (int a = 0; a < 2; ++a) nu0(a, i) = take(guess->footstep_multiplier(a, i));
    if (estimate) {
      lambda.leftCols(n).setZero();
      mu0.leftCols(n).setZero();
      nu0.leftCols(m).setZero();
      c = settings.initial_complementarity;
    }
  }
  if (estimate) {
    ++info.iterations;  // one factorisation
    if (!estimate_multipliers()) {
      lambda.leftCols(n).setZero();
      mu0.leftCols(n).setZero();
      nu0.leftCols(m).setZero();
    }
  }
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      const double v = mu0(a, j);
      zl(a, j) = finite_lower(a, j) ? c * w_zmp * sl(a, j) + max2(v, 0.0) : 0.0;
      zu(a, j) = finite_upper(a, j) ? c * w_zmp * su(a, j) + max2(-v, 0.0) : 0.0;
    }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      const double v = nu0(a, i);
      yl(a, i) = shift_lower(a, i) ? c * sh_curv(i) * tl(a, i) + max2(v, 0.0) : 0.0;
      yu(a, i) = shift_upper(a, i) ? c * sh_curv(i) * tu(a, i) + max2(-v, 0.0) : 0.0;
    }
}

// The largest gradient term of the objective at the current primal point, and 1 (the floor
// of compute_kkt_residuals' stationarity scale): |w_zmp (zbar - zref)|, |w_vel cdot|,
// |w_acc cddot|, |w_jerk u|, |mu_i s_i| (eq. IP.3, IP.22).
double InteriorPointSolver::Workspace::gradient_scale() const {
  double g = 1.0;
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      g = max2(g, std::fabs(w_zmp * (cbar(o, j) - off(a, j) - ref(a, j))));
      g = max2(g, max2(std::fabs(w_vel * cbar(o + 1, j)), std::fabs(w_acc * cbar(o + 2, j))));
      g = max2(g, std::fabs(w_jerk * u(a, j)));
    }
  }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) g = max2(g, std::fabs(sh_weight(i) * sh(a, i)));
  return std::isfinite(g) ? g : INFINITY;
}

// A start meets the dynamics and the bounds as keep_best() measures them (within
// kkt_tolerance, the iteration_limit promise): a cold start always does up to rounding.
bool InteriorPointSolver::Workspace::start_is_feasible() {
  const Residuals r = residuals();
  return r.dynamics <= settings.kkt_tolerance && r.bounds <= settings.kkt_tolerance;
}

// r_p = E v - e: A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k (world frame, eq. IP.4), and
// r_d = Q (v - y) + E^T lambda - (z_l - z_u) (eq. IP.3), with the reference and bounds
// moved by off = G s, and r_d on the shifts (eq. IP.22), each with the relative measure of
// compute_kkt_residuals (eq. IP.12); the complementarity of mu = z_l - z_u likewise.
Residuals InteriorPointSolver::Workspace::residuals() {
  Residuals r;
  offsets();
  if (m > 0) rs.leftCols(m).setZero(), sh_terms.head(m).setZero();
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
    Vector2 shift_force;  // mu - w_zmp e: what r_d on the shifts sums (eq. IP.22)
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double mu = zl(a, j) - zu(a, j), v = cbar(o, j) - off(a, j);  // v: zbar - off
      const double grad_z = w_zmp * (v - ref(a, j));
      const double grad_v = w_vel * cbar(o + 1, j), grad_a = w_acc * cbar(o + 2, j);
      const double r0 = grad_z + g[o] - mu, r1 = grad_v + g[o + 1], r2 = grad_a + g[o + 2];
      rd(o, j) = r0, rd(o + 1, j) = r1, rd(o + 2, j) = r2;
      st_scale = max2(st_scale, max2(max2(std::fabs(mu), std::fabs(grad_z)),
                                     max2(std::fabs(grad_v), std::fabs(grad_a))));
      st_norm = max2(st_norm, max2(std::fabs(r0), max2(std::fabs(r1), std::fabs(r2))));
      shift_force(a) = mu - grad_z;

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
    if (m > 0) {
      add_shift_transpose(j, shift_force, rs);
      const double term = max2(std::fabs(zl(0, j) - zu(0, j)), std::fabs(zl(1, j) - zu(1, j)));
      const double err = w_zmp * max2(std::fabs(cbar(0, j) - off(0, j) - ref(0, j)),
                                      std::fabs(cbar(3, j) - off(1, j) - ref(1, j)));
      for (int e = 0; e < kMaxFootstepsPerSample; ++e) {
        const int i = share_index[share(j, e)];
        if (i >= 0) sh_terms(i) = max2(sh_terms(i), share_value[share(j, e)] * max2(term, err));
      }
    }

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
  // The shifts (eq. IP.22): r_s = mu_i s_i + sum_k G_k^T (mu_k - w_zmp e_k) - (y_l - y_u),
  // scaled as compute_kkt_residuals scales eq. (7.3). A zero-width range is an equality:
  // its multiplier is whatever balances the rest (nu_fixed), its residual 0.
  for (int i = 0; i < m; ++i) {
    double scale = max2(1.0, sh_terms(i));
    for (int a = 0; a < 2; ++a)
      scale = max2(scale, max2(sh_weight(i) * std::fabs(sh(a, i)),
                               std::fabs(yl(a, i) - yu(a, i))));
    for (int a = 0; a < 2; ++a) {
      const double full = rs(a, i) + sh_weight(i) * sh(a, i);
      if (shift_fixed(a, i)) {
        nu_fixed(a, i) = full;
        rs(a, i) = 0.0;
        continue;
      }
      const double nu = yl(a, i) - yu(a, i), v = sh(a, i), lo = sh_lo(a, i), hi = sh_hi(a, i);
      rs(a, i) = full - nu;
      r.stationarity = max2(r.stationarity, std::fabs(rs(a, i)) / scale);
      const double am = std::fabs(nu);
      if (am > 0.0) {
        const double dist = nu > 0.0 ? std::fabs(v - lo) : std::fabs(hi - v);
        r.complementarity = max2(r.complementarity, am * dist / max2(1.0, am));
      }
      if (shift_lower(a, i)) {
        r.bounds = max2(r.bounds, max2(lo - v, std::fabs(v - lo - tl(a, i))));
        r.gap += tl(a, i) * yl(a, i);
      }
      if (shift_upper(a, i)) {
        r.bounds = max2(r.bounds, max2(v - hi, std::fabs(hi - v - tu(a, i))));
        r.gap += tu(a, i) * yu(a, i);
      }
    }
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
      gz(a, j) = g;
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

// The multipliers that make the start optimal with its ZMP path and its shifts fixed
// (eq. IP.14): the EQP with D = 0 on every ZMP component (as the active-set method fixes a
// bound) has the start as its only solution; lambda comes from its Schur system, mu from the
// ZMP rows of r_d, nu from the shift rows (eq. IP.22 with y = 0).
bool InteriorPointSolver::Workspace::estimate_multipliers() {
  zl.leftCols(n).setZero();
  zu.leftCols(n).setZero();
  yl.leftCols(m).setZero();
  yu.leftCols(m).setZero();
  residuals();
  for (int j = 0; j < n; ++j)
    schur.stage(j).d_state << 0.0, 1.0 / w_vel, 1.0 / w_acc, 0.0, 1.0 / w_vel, 1.0 / w_acc;
  if (!schur.factor()) return false;
  rt.leftCols(n) = rd.leftCols(n);
  rtu.leftCols(n) = rdu.leftCols(n);
  newton(step);
  lambda.leftCols(n) += step.lam.leftCols(n);
  residuals();
  for (int j = 0; j < n; ++j) mu0(0, j) = rd(0, j), mu0(1, j) = rd(3, j);
  nu0.leftCols(m) = rs.leftCols(m);
  return mu0.leftCols(n).allFinite() && lambda.leftCols(n).allFinite() &&
         nu0.leftCols(m).allFinite();
}

// Solves G dv + E^T dlambda = -r~, E dv = -r_p (eq. IP.7-8) with S factored:
// dv0 = -D r~, S dlambda = r_p + E dv0, dv = dv0 - D E^T dlambda; dw = dzbar. For the border
// column of shift component c (eq. IP.24): r_p = 0 and r~ = -g G_k(:, c) on zbar, whose
// dv0 = D g G_k(:, c) is set to G_k(:, c) exactly, and dw = dzbar - G_k(:, c) is accumulated
// from the corrections alone. The shift step is not touched.
void InteriorPointSolver::Workspace::newton(Direction& dir, int border_component) {
  Matrix6X& dv = dir.v;
  Eigen::Matrix2Xd& du = dir.u;
  Matrix6X& dlam = dir.lam;
  const bool border_column = border_component >= 0;
  const double keep = border_column ? 0.0 : 1.0;
  double px[6] = {0, 0, 0, 0, 0, 0};  // Rbar_{k-1} dv0_{k-1} (0 for k = 1: x_0 is given)
  for (int j = 0; j < n; ++j) {
    const Vector6& d = schur.stage(j).d_state;
    if (border_column) {
      const Vector2 gc = shift_column(j, border_component);
      dv.col(j).setZero();
      dv(0, j) = gc.x(), dv(3, j) = gc.y();
      du.col(j).setZero();
      dir.w.col(j).setZero();
    } else {
      for (int i = 0; i < 6; ++i) dv(i, j) = -d(i) * rt(i, j);
      du(0, j) = -rtu(0, j) / w_jerk, du(1, j) = -rtu(1, j) / w_jerk;
      dir.w(0, j) = dv(0, j), dir.w(1, j) = dv(3, j);
    }
    // dlam <- r_p,k + A_{k-1} Rbar_{k-1} dv0_{k-1} + B_{k-1} du0_{k-1} - Rbar_k dv0_k.
    const SampleDynamics& dk = dyn(j);
    const double cs = rot(0, j), sn = rot(1, j);
    double wx[6];
    for (int i = 0; i < 6; ++i) wx[i] = dv(i, j);
    wx[0] = cs * dv(0, j) - sn * dv(3, j);
    wx[3] = sn * dv(0, j) + cs * dv(3, j);
    for (int o = 0; o < 6; o += 3) {
      const double ua = du(o / 3, j);
      dlam(o, j) =
          keep * rp(o, j) + px[o] + dk.T * px[o + 1] + dk.a13 * px[o + 2] + dk.b1 * ua - wx[o];
      dlam(o + 1, j) = keep * rp(o + 1, j) + px[o + 1] + dk.T * px[o + 2] + dk.b2 * ua - wx[o + 1];
      dlam(o + 2, j) = keep * rp(o + 2, j) + px[o + 2] + dk.T * ua - wx[o + 2];
    }
    for (int i = 0; i < 6; ++i) px[i] = wx[i];
  }
  schur.solve(dlam.leftCols(n));
  correct(dir, dlam);
}

// (E^T l) on cbar_k, k = j+1: Rbar_k^T (-l_k + A_k^T l_{k+1}) (eq. IP.3).
void InteriorPointSolver::Workspace::lagrangian_gradient(const Matrix6X& l, int j,
                                                         double g[6]) const {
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
}

// dv -= D E^T l, du -= B^T l / w_jerk: E^T l is Rbar_k^T (-l_k + A_k^T l_{k+1}) on cbar_k and
// B_{k-1}^T l_k on u_{k-1} (eq. IP.8).
void InteriorPointSolver::Workspace::correct(Direction& dir, const Matrix6X& l) {
  for (int j = 0; j < n; ++j) {
    double g[6];
    lagrangian_gradient(l, j, g);
    const Vector6& d = schur.stage(j).d_state;
    for (int i = 0; i < 6; ++i) dir.v(i, j) -= d(i) * g[i];
    dir.w(0, j) -= d(0) * g[0], dir.w(1, j) -= d(3) * g[3];
    const SampleDynamics& dk = dyn(j);
    for (int o = 0; o < 6; o += 3)
      dir.u(o / 3, j) -= (dk.b1 * l(o, j) + dk.b2 * l(o + 1, j) + dk.T * l(o + 2, j)) / w_jerk;
  }
}

// rt <- r_p + E dv (r_p = 0 when homogeneous): how far the step misses E dv = -r_p,
// returned relative to the size of the iterate and the step (as the dynamics residual is
// measured, eq. IP.12).
double InteriorPointSolver::Workspace::newton_defect(const Direction& dir, bool homogeneous) {
  const Matrix6X& dv = dir.v;
  const double keep = homogeneous ? 0.0 : 1.0;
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
      const double ua = dir.u(o / 3, j);
      rt(o, j) =
          keep * rp(o, j) + px[o] + dk.T * px[o + 1] + dk.a13 * px[o + 2] + dk.b1 * ua - wx[o];
      rt(o + 1, j) = keep * rp(o + 1, j) + px[o + 1] + dk.T * px[o + 2] + dk.b2 * ua - wx[o + 1];
      rt(o + 2, j) = keep * rp(o + 2, j) + px[o + 2] + dk.T * ua - wx[o + 2];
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
void InteriorPointSolver::Workspace::refine_newton(Direction& dir, bool homogeneous) {
  double previous = INFINITY;
  for (int pass = 0; pass < settings.refinement_steps; ++pass) {
    const double defect = newton_defect(dir, homogeneous);
    // Done, or no longer halving (rounding level for this S).
    if (!(defect > 0.1 * settings.dynamics_tolerance) || !(defect < 0.5 * previous)) return;
    previous = defect;
    schur.solve(rt.leftCols(n));
    dir.lam.leftCols(n) += rt.leftCols(n);
    correct(dir, rt);
  }
}

// The border (eq. IP.24): for each free shift component c, the Schur solve of
// G V_c + E^T Lambda_c = -G_vs e_c, E V_c = 0, where G_vs e_c is -g_k G_k(:, c) on zbar_k
// (the bounds and the reference move with the shift, so the curvature g of w = zbar - G s
// couples them); then M = diag(mu_i + y_l / t_l + y_u / t_u) + sum_k G_k^T g_k (G_k - V_c),
// with g_k (G_k - V_c) = (E^T Lambda_c) on zbar_k by the first row: no cancellation.
// Factored by a fixed-size LLT (no allocation).
bool InteriorPointSolver::Workspace::border_solves() {
  if (nf == 0) return true;
  for (int l = 0; l < nf; ++l) {
    const int c = free_c[l];
    newton(border[static_cast<std::size_t>(l)], c);  // refined once combined (shift_step)
  }
  reduced.setZero(nf, nf);
  for (int l = 0; l < nf; ++l) {
    const Direction& b = border[static_cast<std::size_t>(l)];
    sh_tmp.leftCols(m).setZero();
    for (int j = 0; j < n; ++j) {
      double g[6];
      lagrangian_gradient(b.lam, j, g);
      add_shift_transpose(j, Vector2(g[0], g[3]), sh_tmp);
    }
    for (int r = 0; r < nf; ++r) reduced(r, l) = sh_tmp(free_c[r] % 2, free_c[r] / 2);
  }
  for (int r = 0; r < nf; ++r) {
    const int a = free_c[r] % 2, i = free_c[r] / 2;
    double diag = sh_weight(i);
    if (shift_lower(a, i)) diag += yl(a, i) / tl(a, i);
    if (shift_upper(a, i)) diag += yu(a, i) / tu(a, i);
    reduced(r, r) += diag;
    for (int l = 0; l < r; ++l) reduced(r, l) = reduced(l, r) = 0.5 * (reduced(r, l) + reduced(l, r));
  }
  reduced_llt.compute(reduced);
  return reduced_llt.info() == Eigen::Success;
}

// The shift step (eq. IP.25), after the base solve of d with ds = 0 (r~ in rt, rts):
// M ds = -r~_s + sum_k G_k^T g_k dzbar0_k, then dv += V ds, dlambda += Lambda ds, dw += W ds.
// The border columns are not refined one by one: the combined step is (eq. IP.13), which
// costs one pass instead of one per column and was as accurate on the tests' problems; its
// corrections leave the shift rows a rounding-level residual for the next step.
bool InteriorPointSolver::Workspace::shift_step(Direction& d) {
  if (m == 0) return true;
  d.sh.leftCols(m).setZero();
  if (nf == 0) return true;
  sh_tmp.leftCols(m).setZero();
  for (int j = 0; j < n; ++j)
    add_shift_transpose(j, Vector2(gz(0, j) * d.v(0, j), gz(1, j) * d.v(3, j)), sh_tmp);
  reduced_rhs.resize(nf);
  for (int r = 0; r < nf; ++r) {
    const int a = free_c[r] % 2, i = free_c[r] / 2;
    reduced_rhs(r) = sh_tmp(a, i) - rts(a, i);
  }
  reduced_step = reduced_llt.solve(reduced_rhs);
  if (!reduced_step.allFinite()) return false;
  for (int r = 0; r < nf; ++r) {
    const double ds = reduced_step(r);
    const Direction& b = border[static_cast<std::size_t>(r)];
    d.sh(free_c[r] % 2, free_c[r] / 2) = ds;
    d.v.leftCols(n) += ds * b.v.leftCols(n);
    d.u.leftCols(n) += ds * b.u.leftCols(n);
    d.lam.leftCols(n) += ds * b.lam.leftCols(n);
    d.w.leftCols(n) += ds * b.w.leftCols(n);
  }
  return true;
}

// The slack steps of a primal step (eq. IP.5, IP.25): ds_l = dw, ds_u = -dw with
// dw = dzbar - G_k ds (kept with the direction) on the ZMP components, dt_l = ds, dt_u = -ds
// on the shifts. Both
// methods start feasible (s = w - l), so w - l - s stays at rounding level and is not fed
// back: that noise (eps |v|) would be amplified by z / s.
void InteriorPointSolver::Workspace::slack_step(Eigen::Matrix2Xd& ds_l, Eigen::Matrix2Xd& ds_u,
                                                Eigen::Matrix2Xd& dt_l,
                                                Eigen::Matrix2Xd& dt_u) const {
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      const double dw = step.w(a, j);
      ds_l(a, j) = finite_lower(a, j) ? dw : 0.0;
      ds_u(a, j) = finite_upper(a, j) ? -dw : 0.0;
    }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      dt_l(a, i) = shift_lower(a, i) ? step.sh(a, i) : 0.0;
      dt_u(a, i) = shift_upper(a, i) ? -step.sh(a, i) : 0.0;
    }
}

// The largest step (up to 1e300) keeping s + alpha ds > 0 and t + alpha dt > 0 on the finite
// bounds (eq. IP.10, before the step fraction).
double InteriorPointSolver::Workspace::max_step(const Eigen::Matrix2Xd& ds_l,
                                                const Eigen::Matrix2Xd& ds_u,
                                                const Eigen::Matrix2Xd& dt_l,
                                                const Eigen::Matrix2Xd& dt_u) const {
  double alpha = 1e300;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      if (finite_lower(a, j) && ds_l(a, j) < 0.0) alpha = min2(alpha, -sl(a, j) / ds_l(a, j));
      if (finite_upper(a, j) && ds_u(a, j) < 0.0) alpha = min2(alpha, -su(a, j) / ds_u(a, j));
    }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      if (shift_lower(a, i) && dt_l(a, i) < 0.0) alpha = min2(alpha, -tl(a, i) / dt_l(a, i));
      if (shift_upper(a, i) && dt_u(a, i) < 0.0) alpha = min2(alpha, -tu(a, i) / dt_u(a, i));
    }
  return alpha;
}

// The same for z + alpha dz > 0 and y + alpha dy > 0.
double InteriorPointSolver::Workspace::max_dual_step(const Eigen::Matrix2Xd& dz_l,
                                                     const Eigen::Matrix2Xd& dz_u,
                                                     const Eigen::Matrix2Xd& dy_l,
                                                     const Eigen::Matrix2Xd& dy_u) const {
  double alpha = 1e300;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 2; ++a) {
      if (finite_lower(a, j) && dz_l(a, j) < 0.0) alpha = min2(alpha, -zl(a, j) / dz_l(a, j));
      if (finite_upper(a, j) && dz_u(a, j) < 0.0) alpha = min2(alpha, -zu(a, j) / dz_u(a, j));
    }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      if (shift_lower(a, i) && dy_l(a, i) < 0.0) alpha = min2(alpha, -yl(a, i) / dy_l(a, i));
      if (shift_upper(a, i) && dy_u(a, i) < 0.0) alpha = min2(alpha, -yu(a, i) / dy_u(a, i));
    }
  return alpha;
}

bool InteriorPointSolver::Workspace::step_is_finite() const {
  double sum = 0.0;  // NaN or inf anywhere makes the sum non-finite
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 6; ++i) sum += 0.0 * (step.v(i, j) + step.lam(i, j));
    sum += 0.0 * (step.u(0, j) + step.u(1, j) + dzl(0, j) + dzl(1, j) + dzu(0, j) + dzu(1, j));
  }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) sum += 0.0 * (step.sh(a, i) + dyl(a, i) + dyu(a, i));
  return std::isfinite(sum);
}

// v += alpha dv, lambda += alpha dlambda, s += alpha ds, shifts and their slacks likewise
// and, for the primal-dual method, z += alpha dz, y += alpha dy. The step fraction keeps
// s, t, z and y positive.
void InteriorPointSolver::Workspace::take_step(double alpha, bool dual) {
  cbar.leftCols(n) += alpha * step.v.leftCols(n);
  u.leftCols(n) += alpha * step.u.leftCols(n);
  lambda.leftCols(n) += alpha * step.lam.leftCols(n);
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
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      if (shift_fixed(a, i)) continue;
      sh(a, i) += alpha * step.sh(a, i);
      if (shift_lower(a, i)) {
        tl(a, i) = max2(tl(a, i) + alpha * dtl(a, i), 1e-300);
        if (dual) yl(a, i) = max2(yl(a, i) + alpha * dyl(a, i), 1e-300);
      }
      if (shift_upper(a, i)) {
        tu(a, i) = max2(tu(a, i) + alpha * dtu(a, i), 1e-300);
        if (dual) yu(a, i) = max2(yu(a, i) + alpha * dyu(a, i), 1e-300);
      }
    }
}

// The change of f - (z_l - z_u)^T w - (y_l - y_u)^T s along t (dv, ds) is
// t slope + t^2/2 curvature, exactly (no cancellation): slope = (grad f - z)^T (dv, ds),
// curvature = (dv, ds)^T Q (dv, ds), with w = zbar - G s (eq. IP.20, IP.25). Uses off of the
// last residuals().
void InteriorPointSolver::Workspace::directional(double& slope, double& curvature) const {
  slope = 0.0, curvature = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double dw = step.w(a, j);
      const double gw = w_zmp * (cbar(o, j) - off(a, j) - ref(a, j)) - zl(a, j) + zu(a, j);
      slope += gw * dw + w_vel * cbar(o + 1, j) * step.v(o + 1, j) +
               w_acc * cbar(o + 2, j) * step.v(o + 2, j) + w_jerk * u(a, j) * step.u(a, j);
      curvature += w_zmp * dw * dw + w_vel * step.v(o + 1, j) * step.v(o + 1, j) +
                   w_acc * step.v(o + 2, j) * step.v(o + 2, j) + w_jerk * step.u(a, j) * step.u(a, j);
    }
  }
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      const double ds = step.sh(a, i);
      slope += (sh_weight(i) * sh(a, i) - yl(a, i) + yu(a, i)) * ds;
      curvature += sh_weight(i) * ds * ds;
    }
}

// The best iterate: a feasible one (dynamics and bounds within kkt_tolerance, as
// iteration_limit promises, common.hpp) before any infeasible one, then the smallest residual.
void InteriorPointSolver::Workspace::keep_best(const Residuals& r) {
  const bool feasible =
      r.dynamics <= settings.kkt_tolerance && r.bounds <= settings.kkt_tolerance;
  if (best_feasible && !feasible) return;
  const double merit = r.worst();
  if (best_feasible == feasible && !(merit < best_merit)) return;
  best_feasible = feasible;
  best_merit = merit;
  best_cbar.leftCols(n) = cbar.leftCols(n);
  best_lambda.leftCols(n) = lambda.leftCols(n);
  best_u.leftCols(n) = u.leftCols(n);
  best_zl.leftCols(n) = zl.leftCols(n);
  best_zu.leftCols(n) = zu.leftCols(n);
  best_sl.leftCols(n) = sl.leftCols(n);
  best_su.leftCols(n) = su.leftCols(n);
  best_sh.leftCols(m) = sh.leftCols(m);
  best_tl.leftCols(m) = tl.leftCols(m);
  best_tu.leftCols(m) = tu.leftCols(m);
  best_yl.leftCols(m) = yl.leftCols(m);
  best_yu.leftCols(m) = yu.leftCols(m);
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
  sh.leftCols(m) = best_sh.leftCols(m);
  tl.leftCols(m) = best_tl.leftCols(m);
  tu.leftCols(m) = best_tu.leftCols(m);
  yl.leftCols(m) = best_yl.leftCols(m);
  yu.leftCols(m) = best_yu.leftCols(m);
}

bool InteriorPointSolver::Workspace::converged(const Residuals& r) const {
  const InteriorPointSettings& s = settings;
  return r.stationarity <= s.stationarity_tolerance && r.dynamics <= s.dynamics_tolerance &&
         r.complementarity <= s.complementarity_tolerance && r.bounds <= s.bound_tolerance;
}

SolveStatus InteriorPointSolver::Workspace::reduced_failure() {
  info.message = "the reduced system on the footstep shifts lost positive definiteness";
  return SolveStatus::numerical_failure;
}

// Mehrotra's predictor-corrector (docs/interior_point.md, Sec. 3; shifts: Sec. 7).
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
    if (!border_solves()) return reduced_failure();

    // Predictor (affine scaling, eq. IP.11 with sigma = 0): r_c = -s z, r~ = r_d + z_l - z_u;
    // on the shifts r~_s = r_s - sum_k G_k^T (z_l - z_u) + y_l - y_u (eq. IP.23).
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    rts.leftCols(m) = rs.leftCols(m) + yl.leftCols(m) - yu.leftCols(m);
    for (int j = 0; j < n; ++j) {
      const Vector2 c(zl(0, j) - zu(0, j), zl(1, j) - zu(1, j));
      rt(0, j) += c.x(), rt(3, j) += c.y();
      if (m > 0) add_shift_transpose(j, -c, rts);
    }
    newton(step);
    if (!shift_step(step)) return reduced_failure();
    slack_step(dsl_aff, dsu_aff, dtl_aff, dtu_aff);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {  // dz = (r_c - z ds) / s = -z (1 + ds / s)
        dzl_aff(a, j) = finite_lower(a, j) ? -zl(a, j) * (1.0 + dsl_aff(a, j) / sl(a, j)) : 0.0;
        dzu_aff(a, j) = finite_upper(a, j) ? -zu(a, j) * (1.0 + dsu_aff(a, j) / su(a, j)) : 0.0;
      }
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        dyl_aff(a, i) = shift_lower(a, i) ? -yl(a, i) * (1.0 + dtl_aff(a, i) / tl(a, i)) : 0.0;
        dyu_aff(a, i) = shift_upper(a, i) ? -yu(a, i) * (1.0 + dtu_aff(a, i) / tu(a, i)) : 0.0;
      }
    const double alpha_p = min2(1.0, max_step(dsl_aff, dsu_aff, dtl_aff, dtu_aff));
    const double alpha_d = min2(1.0, max_dual_step(dzl_aff, dzu_aff, dyl_aff, dyu_aff));
    double gap_aff = 0.0;
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        if (finite_lower(a, j))
          gap_aff += (sl(a, j) + alpha_p * dsl_aff(a, j)) * (zl(a, j) + alpha_d * dzl_aff(a, j));
        if (finite_upper(a, j))
          gap_aff += (su(a, j) + alpha_p * dsu_aff(a, j)) * (zu(a, j) + alpha_d * dzu_aff(a, j));
      }
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        if (shift_lower(a, i))
          gap_aff += (tl(a, i) + alpha_p * dtl_aff(a, i)) * (yl(a, i) + alpha_d * dyl_aff(a, i));
        if (shift_upper(a, i))
          gap_aff += (tu(a, i) + alpha_p * dtu_aff(a, i)) * (yu(a, i) + alpha_d * dyu_aff(a, i));
      }
    const double ratio = r.gap > 0.0 ? min2(1.0, max2(0.0, gap_aff / r.gap)) : 0.0;
    const double sigma_mu = ratio * ratio * ratio * kappa;  // sigma = (mu_aff / mu)^3

    // Corrector: r_c = sigma mu - s z - ds_aff dz_aff; r~ = r_d - r_cl / s_l + r_cu / s_u
    // (eq. IP.7, IP.11), on the shifts r~_s = r_s - sum_k G_k^T (that change) - r_tl / t_l
    // + r_tu / t_u (eq. IP.23); the r_c wait in dz, dy until ds is known.
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    rts.leftCols(m) = rs.leftCols(m);
    for (int j = 0; j < n; ++j) {
      Vector2 c = Vector2::Zero();
      for (int a = 0; a < 2; ++a) {
        if (finite_lower(a, j)) {
          dzl(a, j) = sigma_mu - sl(a, j) * zl(a, j) - dsl_aff(a, j) * dzl_aff(a, j);
          c(a) -= dzl(a, j) / sl(a, j);
        }
        if (finite_upper(a, j)) {
          dzu(a, j) = sigma_mu - su(a, j) * zu(a, j) - dsu_aff(a, j) * dzu_aff(a, j);
          c(a) += dzu(a, j) / su(a, j);
        }
      }
      rt(0, j) += c.x(), rt(3, j) += c.y();
      if (m > 0) add_shift_transpose(j, -c, rts);
    }
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        if (shift_lower(a, i)) {
          dyl(a, i) = sigma_mu - tl(a, i) * yl(a, i) - dtl_aff(a, i) * dyl_aff(a, i);
          rts(a, i) -= dyl(a, i) / tl(a, i);
        }
        if (shift_upper(a, i)) {
          dyu(a, i) = sigma_mu - tu(a, i) * yu(a, i) - dtu_aff(a, i) * dyu_aff(a, i);
          rts(a, i) += dyu(a, i) / tu(a, i);
        }
      }
    newton(step);
    refine_newton(step, false);
    if (!shift_step(step)) return reduced_failure();
    if (nf > 0) refine_newton(step, false);  // the border columns, on the combined step
    slack_step(dsl, dsu, dtl, dtu);
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {  // dz = (r_c - z ds) / s (eq. IP.9)
        dzl(a, j) = finite_lower(a, j) ? (dzl(a, j) - zl(a, j) * dsl(a, j)) / sl(a, j) : 0.0;
        dzu(a, j) = finite_upper(a, j) ? (dzu(a, j) - zu(a, j) * dsu(a, j)) / su(a, j) : 0.0;
      }
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        dyl(a, i) = shift_lower(a, i) ? (dyl(a, i) - yl(a, i) * dtl(a, i)) / tl(a, i) : 0.0;
        dyu(a, i) = shift_upper(a, i) ? (dyu(a, i) - yu(a, i) * dtu(a, i)) / tu(a, i) : 0.0;
      }
    if (!step_is_finite()) {
      info.message = "a non-finite Newton step";
      return SolveStatus::numerical_failure;
    }
    // The step fraction tends to 1 as the predictor closes the gap (ratio -> 0), which keeps
    // the last steps superlinear (eq. IP.10).
    const double eta = max2(s.step_fraction, 1.0 - ratio);
    take_step(min2(1.0, eta * min2(max_step(dsl, dsu, dtl, dtu),
                                   max_dual_step(dzl, dzu, dyl, dyu))),
              true);
  }
}

// The paper's log-barrier method (docs/interior_point.md, Sec. 4): Newton steps on
// f + kappa phi subject to E v = e (eq. 12-13), kappa decreased geometrically; the shift
// bounds have their own barrier terms (eq. IP.21).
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
    yl.leftCols(m).setZero();
    yu.leftCols(m).setZero();
    residuals();
    ++info.iterations;
    set_hessian();
    if (!factor()) return SolveStatus::numerical_failure;
    if (!border_solves()) return reduced_failure();
    rt.leftCols(n) = rd.leftCols(n);
    rtu.leftCols(n) = rdu.leftCols(n);
    rts.leftCols(m) = rs.leftCols(m);
    newton(step);
    if (!shift_step(step)) return reduced_failure();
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
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        yl(a, i) = shift_lower(a, i) ? kappa / tl(a, i) : 0.0;
        yu(a, i) = shift_upper(a, i) ? kappa / tu(a, i) : 0.0;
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
    if (!border_solves()) return reduced_failure();
    rt.leftCols(n) = rd.leftCols(n);  // the gradient of the Lagrangian of (12)
    rtu.leftCols(n) = rdu.leftCols(n);
    rts.leftCols(m) = rs.leftCols(m);
    newton(step);
    refine_newton(step, false);
    if (!shift_step(step)) return reduced_failure();
    if (nf > 0) refine_newton(step, false);  // the border columns, on the combined step
    dzl.leftCols(n).setZero();
    dzu.leftCols(n).setZero();
    dyl.leftCols(m).setZero();
    dyu.leftCols(m).setZero();
    if (!step_is_finite()) {
      info.message = "a non-finite Newton step";
      return SolveStatus::numerical_failure;
    }
    // Backtracking line search on f + kappa phi (eq. IP.20) from the largest step that keeps
    // strict feasibility; the change is evaluated without cancellation. The merit is the
    // Lagrangian f + kappa phi + nu^T (E v - e), nu = lambda + dlambda (on E v = e it is
    // f + kappa phi); by (IP.7) its slope along dv is -dv^T G dv, summed directly: the
    // product grad^T dv cancels to rounding noise near the centre when the multipliers are
    // large, and nu^T r_p can flip its sign. With shifts, G is the bordered Hessian of
    // (IP.23): the barrier curvature acts on dw = dzbar - G_k ds and on ds.
    double slope = 0.0, curvature = 0.0;
    directional(slope, curvature);  // curvature = (dv, ds)^T Q (dv, ds); slope recomputed
    slack_step(dsl, dsu, dtl, dtu);
    slope = -curvature;
    for (int j = 0; j < n; ++j)
      for (int a = 0; a < 2; ++a) {
        if (finite_lower(a, j)) slope -= zl(a, j) / sl(a, j) * dsl(a, j) * dsl(a, j);
        if (finite_upper(a, j)) slope -= zu(a, j) / su(a, j) * dsu(a, j) * dsu(a, j);
      }
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 2; ++a) {
        if (shift_lower(a, i)) slope -= yl(a, i) / tl(a, i) * dtl(a, i) * dtl(a, i);
        if (shift_upper(a, i)) slope -= yu(a, i) / tu(a, i) * dtu(a, i) * dtu(a, i);
      }
    double t = min2(1.0, s.step_fraction * max_step(dsl, dsu, dtl, dtu));
    if (slope < 0.0) {
      for (int bt = 0; bt < s.max_backtracking; ++bt, t *= s.backtracking) {
        double change = t * slope + 0.5 * t * t * curvature;
        for (int j = 0; j < n; ++j)
          for (int a = 0; a < 2; ++a) {
            if (finite_lower(a, j)) change -= kappa * log1p_nonlinear(t * dsl(a, j) / sl(a, j));
            if (finite_upper(a, j)) change -= kappa * log1p_nonlinear(t * dsu(a, j) / su(a, j));
          }
        for (int i = 0; i < m; ++i)
          for (int a = 0; a < 2; ++a) {
            if (shift_lower(a, i)) change -= kappa * log1p_nonlinear(t * dtl(a, i) / tl(a, i));
            if (shift_upper(a, i)) change -= kappa * log1p_nonlinear(t * dtu(a, i) / tu(a, i));
          }
        if (change <= s.armijo * t * slope) break;
      }
    }
    take_step(t, false);
  }
}

void InteriorPointSolver::Workspace::write_solution() {
  // Allocates only when N or the footstep count changes.
  if (solution.size() != n || solution.footstep_count() != m) solution.resize(n, m);
  active.reset(n, m);
  if (m > 0) residuals();  // off and the multipliers of zero-width ranges at this point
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
  for (int i = 0; i < m; ++i)
    for (int a = 0; a < 2; ++a) {
      solution.footstep_shift(a, i) = sh(a, i);
      if (shift_fixed(a, i)) {
        solution.footstep_multiplier(a, i) = nu_fixed(a, i);
        active.footstep(i, a) = nu_fixed(a, i) >= 0.0 ? BoundState::lower : BoundState::upper;
        continue;
      }
      solution.footstep_multiplier(a, i) = yl(a, i) - yu(a, i);
      // eq. IP.17 for the shifts: the barrier curvature y / t against h_i (eq. IP.26).
      if (shift_lower(a, i) && yl(a, i) > sh_curv(i) * tl(a, i))
        active.footstep(i, a) = BoundState::lower;
      if (shift_upper(a, i) && yu(a, i) > sh_curv(i) * tu(a, i))
        active.footstep(i, a) = BoundState::upper;
    }
  info.active_set_size = active.count();
}

InteriorPointSolver::InteriorPointSolver(int max_samples, InteriorPointSettings settings,
                                         int max_footsteps) {
  settings.validate();
  // At most ProblemLimits::max_samples: the documented memory limit (docs/robustness.md).
  if (max_samples < 1 || max_samples > ProblemLimits{}.max_samples) {
    throw std::invalid_argument("InteriorPointSolver: max_samples = " + std::to_string(max_samples) +
                                ": must lie in [1, " +
                                std::to_string(ProblemLimits{}.max_samples) + "]");
  }
  if (max_footsteps < 0 || max_footsteps > kMaxInteriorPointFootsteps) {
    throw std::invalid_argument("InteriorPointSolver: max_footsteps = " +
                                std::to_string(max_footsteps) + ": must lie in [0, " +
                                std::to_string(kMaxInteriorPointFootsteps) + "]");
  }
  work_ = std::make_unique<Workspace>(max_samples, max_footsteps, settings);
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
  limits.max_footsteps = w.footstep_capacity;
  const ProblemError error = check_problem(problem, limits);
  if (!error.ok) {
    const bool capacity =
        problem.size() > w.capacity || problem.footstep_count() > w.footstep_capacity;
    std::snprintf(w.message, sizeof w.message, "%s%s", error.message,
                  capacity ? " (the solver's capacity)" : "");
    w.info.message = w.message;
    w.info.status = SolveStatus::invalid_problem;
    return w.info.status;
  }
  w.load(problem);
  w.start(guess);
  // A guess must not make the result worse than a cold start: a warm start that misses the
  // dynamics or the bounds (states driven huge by the guessed path, rounding beyond the
  // bound tolerance) is replaced by the cold one, whose best iterate is then feasible.
  if (guess != nullptr && !w.start_is_feasible()) {
    guess = nullptr;
    w.start(nullptr);
  }
  // A centre start that the unstable pendulum has driven far beyond the problem's scale is
  // replaced by the bounded start (eq. IP.27), which also gives the multipliers (IP.14).
  bool estimated = false;
  if (guess == nullptr && w.start_growth() > kStartGrowth) {
    // Kept only if it meets the dynamics and the bounds (the iteration_limit promise):
    // else (S failed, the rounds ran out, or its EQP lost the dynamics to rounding) the
    // centre start after all.
    estimated = w.bounded_start() && w.start_is_feasible();
    if (!estimated) w.start(nullptr);
  }
  w.start_multipliers(guess, estimated);
  w.best_merit = INFINITY;
  w.best_feasible = false;
  w.info.status = s.method == InteriorPointSettings::Method::barrier
                      ? w.run_barrier(guess != nullptr)
                      : w.run_primal_dual();
  if (w.info.status != SolveStatus::solved) w.restore_best();
  w.write_solution();

  if (!(s.check_kkt && w.info.status == SolveStatus::solved)) {
    w.info.objective = objective(problem, w.solution);
  } else {
    Weights solved_weights = problem.weights;  // the regularised problem actually solved
    if (solved_weights.acceleration == 0.0) solved_weights.acceleration = w.w_acc;
    // The objective in the same pass (of problem.weights: the problem as posed).
    w.info.kkt = compute_kkt_residuals(problem, w.solution, solved_weights, w.info.objective);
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
int InteriorPointSolver::footstep_capacity() const { return work_->footstep_capacity; }

}  // namespace zmpc
