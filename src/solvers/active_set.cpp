// The exact primal active-set method (paper Algorithm 1, made exact; docs/formulation.md
// Sec. 6). An active simple bound fixes its variable, so the equality-constrained QP of each
// iteration is solved through the Schur complement of the free variables, S = E_F D_F E_F^T,
// which stays block tridiagonal; adding or removing a bound at sample j changes the weights
// of that sample only, and the factorisation is redone from block row j-1 on (eq. 5.7).
#include "zmpc/solvers/active_set.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "model/problem_checks.hpp"
#include "zmpc/solvers/schur.hpp"

namespace zmpc {
namespace {
using Matrix2 = Eigen::Matrix2d;
constexpr int kMaxShiftComponents = 2 * kMaxActiveSetFootsteps;
using ReducedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                    kMaxShiftComponents, kMaxShiftComponents>;
using ReducedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxShiftComponents, 1>;

// Both axes at once in the EQP passes: lane 0 the x axis, lane 1 the y axis. Each lane
// computes the per-axis expression term for term (no reassociation), so the results are
// bit for bit those of scalar code (as in src/model/kkt.cpp and schur.cpp).
using Pair = Eigen::Array2d;
// Entries r and r + 3 of a stacked 6-vector (cbar_k, lambda_k, rhs_k): one row, both axes.
inline Pair rows(const double* v, int r) { return Pair(v[r], v[r + 3]); }
inline void store_rows(double* v, int r, const Pair& p) { v[r] = p(0), v[r + 3] = p(1); }
inline Pair pair(const double* v) { return Pair(v[0], v[1]); }
inline void store_pair(double* v, const Pair& p) { v[0] = p(0), v[1] = p(1); }
inline double max_of(const Pair& v) { return std::max(v(0), v(1)); }
// R(theta) v and R(theta)^T v of a pair, with v' = (v_y, v_x):
// R v = c v + (-s, s) v', R^T v = c v + (s, -s) v' (each lane the scalar expression).
inline Pair rotate(double cs, double sn, const Pair& v) {
  return cs * v + Pair(-sn, sn) * v.reverse();
}
inline Pair rotate_back(double cs, double sn, const Pair& v) {
  return cs * v + Pair(sn, -sn) * v.reverse();
}
}  // namespace

void ActiveSetSettings::validate() const {
  auto bad = [](const char* field, double v, const char* what) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "ActiveSetSettings.%s = %.17g: %s", field, v, what);
    throw std::invalid_argument(buf);
  };
  if (max_iterations < 1) bad("max_iterations", max_iterations, "must be at least 1");
  if (!(multiplier_tolerance >= 0.0) || !std::isfinite(multiplier_tolerance))
    bad("multiplier_tolerance", multiplier_tolerance, "must be finite and non-negative");
  if (!(step_tolerance >= 0.0) || !std::isfinite(step_tolerance))
    bad("step_tolerance", step_tolerance, "must be finite and non-negative");
  if (refinement_steps < 0) bad("refinement_steps", refinement_steps, "must be non-negative");
  if (!(refinement_tolerance >= 0.0) || !std::isfinite(refinement_tolerance))
    bad("refinement_tolerance", refinement_tolerance, "must be finite and non-negative");
  if (!(accuracy_tolerance > 0.0) || std::isnan(accuracy_tolerance))
    bad("accuracy_tolerance", accuracy_tolerance, "must be positive");
  if (!(kkt_tolerance > 0.0) || std::isnan(kkt_tolerance))
    bad("kkt_tolerance", kkt_tolerance, "must be positive");
  if (!(regularization > 0.0) || !std::isfinite(regularization))
    bad("regularization", regularization, "must be finite and positive");
}

struct ActiveSetSolver::Workspace {
  ActiveSetSettings settings;
  int capacity = 0;
  int footstep_capacity = 0;
  int n = 0;
  int m = 0;  // footstep variables

  // Problem data in the rotated variables (eq. 3.1-3.4), sample k at column k-1.
  Eigen::Matrix2Xd rot;     // (cos, sin) of theta_k
  Eigen::Matrix2Xd lower;   // bounds on zbar_k
  Eigen::Matrix2Xd upper;
  Eigen::Matrix2Xd ref;     // R_k^T zref_k: the minimiser of the ZMP term
  Vector6 x0;               // initial state, world frame
  double w_zmp = 0, w_jerk = 0;
  Vector6 d_free;           // inverse Hessian of a free cbar_k (eq. 3.3)

  // Iterate: cbar_k (rotated ZMP, world velocities/accelerations) and u_{k-1}.
  Matrix6X cbar, cbar_next;
  Eigen::Matrix2Xd u, u_next;
  Eigen::Matrix2Xd y_zmp;   // y of zbar_k (eq. 5.2); y of the rest of cbar_k and of u is 0
  Matrix6X rhs;             // defect of the dynamics, then the correction of lambda
  Matrix6X lambda;          // multipliers of the dynamics (eq. 5.3)
  ActiveSet working;

  // Footstep variables (docs/formulation.md Sec. 7). Sample k's support moves by
  // off_k = G_k s in its rotated frame (eq. 7.2); G_k is stored per share: the footstep
  // index and a R(theta_k)^T R(theta_i), two per sample.
  Eigen::Matrix2Xd shift, shift_next;    // s, column i
  Eigen::Matrix2Xd shift_lower, shift_upper;
  Eigen::VectorXd shift_weight;          // mu_i
  std::vector<int> share_index;          // [2(k-1) + j]
  std::vector<Matrix2, Eigen::aligned_allocator<Matrix2>> share_map;
  Eigen::Matrix2Xd off, off_next;        // G_k s and G_k s_next, column k-1
  // The EQP as a function of the free shift components (eq. 7.5-7.7): their sensitivity
  // solves (cbar, u, lambda per component) and the reduced system M delta = -q.
  std::vector<Matrix6X, Eigen::aligned_allocator<Matrix6X>> sens_cbar, sens_lambda;
  std::vector<Eigen::Matrix2Xd> sens_u;
  int free_component[kMaxShiftComponents] = {};
  ReducedMatrix reduced;
  ReducedVector reduced_rhs;

  BlockTridiagonalSchur schur;
  Solution solution;
  SolveInfo info;
  char message[256] = {};

  Workspace(int cap, int footsteps, const ActiveSetSettings& s)
      : settings(s), capacity(cap), footstep_capacity(footsteps) {
    rot.resize(2, cap), lower.resize(2, cap), upper.resize(2, cap), ref.resize(2, cap);
    cbar.resize(6, cap), cbar_next.resize(6, cap), u.resize(2, cap), u_next.resize(2, cap);
    rhs.resize(6, cap), lambda.resize(6, cap), y_zmp.resize(2, cap);
    working.state.reserve(2 * static_cast<std::size_t>(cap));
    working.footstep_state.reserve(2 * static_cast<std::size_t>(footsteps));
    schur.reserve(cap);
    solution.resize(cap, footsteps);
    shift.resize(2, footsteps), shift_next.resize(2, footsteps);
    shift_lower.resize(2, footsteps), shift_upper.resize(2, footsteps);
    shift_weight.resize(footsteps);
    if (footsteps > 0) {
      share_index.assign(2 * static_cast<std::size_t>(cap), -1);
      share_map.resize(2 * static_cast<std::size_t>(cap));
      off.resize(2, cap), off_next.resize(2, cap);
      const std::size_t c = 2 * static_cast<std::size_t>(footsteps);
      sens_cbar.assign(c, Matrix6X(6, cap));
      sens_lambda.assign(c, Matrix6X(6, cap));
      sens_u.assign(c, Eigen::Matrix2Xd(2, cap));
    }
  }

  static int component(int axis) { return 3 * axis; }  // zbar_axis inside cbar

  // The samples of p, each checked as check_problem does (problem_checks.hpp) in the same
  // pass: false if one fails (the rest is loaded all the same). Sets shares_used.
  bool load(const Problem& p, const detail::SampleLimits& limits);
  bool shares_used = false;  // some sample names a footstep variable
  // The footstep variables and the samples' shares, once check_footsteps passed.
  void load_footsteps(const Problem& p);
  void compute_offsets(const Eigen::Matrix2Xd& s_value, Eigen::Matrix2Xd& out) const;
  // G_k column c (shift component c = 2 i + axis) for sample k.
  Vector2 share_column(int k, int c) const;
  double regularization_weight(const Weights& w) const {
    return settings.regularization * std::min({w.zmp, w.velocity, w.jerk});
  }
  void set_stage_weights(int k);
  void feasible_start(const Solution* guess);
  // Entry e = 2 (k - 1) + axis of y before the offsets (eq. 5.2): the rotated reference for a
  // free component, the bound of a fixed one.
  struct YSource {
    const double* source[3];  // by BoundState: free (0) ref, lower (1), upper (2)
    const BoundState* state;
    double operator()(std::size_t e) const { return source[static_cast<int>(state[e])][e]; }
  };
  YSource y_source() const {
    static_assert(static_cast<int>(BoundState::free) == 0 &&
                  static_cast<int>(BoundState::lower) == 1 &&
                  static_cast<int>(BoundState::upper) == 2);
    return {{ref.data(), lower.data(), upper.data()}, working.state.data()};
  }
  void fill_y(const Eigen::Matrix2Xd& offsets);
  void fill_y_sensitivity(int c);
  // The EQP for the y in y_zmp: into (c, uu, lam); homogeneous: x0 = 0 (a sensitivity).
  // Returns the relative dynamics defect left; with measure false, NAN: the defect is
  // neither measured nor refined (measure_eqp does both later, if the solution is used).
  // with_y: y_zmp is first made from the working set (no offsets), in the same pass.
  double solve_eqp(bool homogeneous, Matrix6X& c, Eigen::Matrix2Xd& uu, Matrix6X& lam,
                   bool measure = true, bool with_y = false);
  double measure_eqp(Matrix6X& c, Eigen::Matrix2Xd& uu, Matrix6X& lam);
  // The refinement passes after the first (eq. 5.9), from the defect in rhs.
  double refine_eqp(bool homogeneous, Matrix6X& c, Eigen::Matrix2Xd& uu, Matrix6X& lam,
                    double defect);
  // The defect E y - e of v = y, u = 0 (the first pass of eq. 5.9) into r; with_y: y_zmp
  // made first, from the working set (no offsets).
  void start_from_y(bool homogeneous, Matrix6X& r, bool with_y);
  bool solve_eqp_with_footsteps(double& defect);
  // v -= D E^T dlambda (dlambda in dl), then the dynamics defect of v into rhs, in one pass
  // (dl may be rhs itself); or one of the two (the correction alone returns 0). kFromY: the
  // first pass, from v = y, u = 0 (read from y_zmp, not from c and uu).
  enum class Pass { correct, correct_and_measure, measure };
  template <Pass kPass = Pass::correct_and_measure, bool kFromY = false>
  double correct_and_measure(bool homogeneous, Matrix6X& c, Eigen::Matrix2Xd& uu,
                             const Matrix6X& dl);
  double shift_multiplier(int c, double* scale = nullptr) const;
  Vector6 lagrangian_gradient(const Matrix6X& l, int k) const;
  double multiplier(int k, int axis, const Matrix6X& point) const;
  double wrong_sign(int k, int axis, const Matrix6X& point) const;
  int free_wrong_signed();
  // Algorithm 1 from the working set in `working`; guess: the guessed solution for the
  // feasible start (eq. 4.1), which is made only when it is needed.
  SolveStatus run(const Solution* guess);
  // The working set of a solve: the guess where it names a finite bound, free elsewhere;
  // and D of every stage for it.
  void set_working(const ActiveSet& guess);
  bool fixes_none = true;  // set_working fixed no ZMP component
  bool started = false;  // whether cbar, u hold a feasible iterate (run)
  // Whether solve() was given no working set (solve(problem), or an empty ActiveSet): a hot
  // start whose working set is empty mostly has a feasible first EQP, a cold start on a walk
  // does not.
  bool cold_start = true;
  bool eqp_feasible() const;
  bool corrected_inside = false;  // the last correction left every zbar within its bounds
  // The deferred measure (docs/formulation.md Sec. 5.3): with the self-check on, an EQP
  // solution's defect is measured only where the solution is used for a step, a removal or a
  // start; the final one is measured by the self-check, whose dynamics_relative is the same
  // figure. If a deferred measure refines the solution, run() returns not_run and the solve
  // is done again without deferring.
  bool defer_measure = false;
  bool pending_measure = false;  // the defect of the EQP solution in cbar_next is not known
  int refinement_passes = 0;     // of this solve
  bool refined_last = false;     // the previous solve refined an EQP: do not defer
  // Measures (and refines) the pending EQP solution; true if the refinement changed it.
  bool settle(double& defect);
  SolveStatus inaccurate(double defect);
  int add_violation_peaks(bool slide);
  void write_solution();
};

bool ActiveSetSolver::Workspace::load(const Problem& p, const detail::SampleLimits& limits) {
  n = p.size();
  const Weights& w = p.weights;
  w_zmp = w.zmp, w_jerk = w.jerk;
  const double w_acc = w.acceleration > 0.0 ? w.acceleration : regularization_weight(w);
  d_free << 1.0 / w.zmp, 1.0 / w.velocity, 1.0 / w_acc, 1.0 / w.zmp, 1.0 / w.velocity,
      1.0 / w_acc;
  x0 = p.initial.stacked();
  schur.set_size(n);
  // A walk holds theta over a step and T, h over runs of samples: where they repeat, the
  // previous sample's sine, cosine and dynamics are the same numbers, so they are reused.
  double theta = 0.0, cs = 1.0, sn = 0.0;
  double h_before = p.initial.h, T_last = NAN, h_last = NAN, h_before_last = NAN;
  SampleDynamics dynamics;
  const double inv_jerk = 1.0 / w.jerk;
  bool valid = true, shares = false;
  const PreviewSample* previous = nullptr;
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    // The previous sample's T, h, theta and bounds (their bits): check_problem's decision
    // for it (detail::sample_passes), and its theta and (but for h_{k-1}) dynamics again.
    const bool repeat = previous && detail::same_shape(q, *previous);
    valid &= repeat ? detail::reference_ok(q, limits) : detail::sample_ok(q, limits);
    static_assert(kMaxFootstepsPerSample == 2);
    shares |= (q.footsteps[0].index != -1) | (q.footsteps[1].index != -1);
    previous = &q;
    if (!repeat && (k == 1 || q.theta != theta))
      theta = q.theta, cs = std::cos(theta), sn = std::sin(theta);
    if (!((repeat || (q.T == T_last && q.h == h_last)) && h_before == h_before_last)) {
      dynamics = SampleDynamics::make(q.T, h_before, q.h);  // = p.dynamics(k - 1)
      T_last = q.T, h_last = q.h, h_before_last = h_before;
    }
    h_before = q.h;
    rot(0, k - 1) = cs, rot(1, k - 1) = sn;
    lower.col(k - 1) = q.zmp_min;
    upper.col(k - 1) = q.zmp_max;
    ref(0, k - 1) = cs * q.zmp_ref.x() + sn * q.zmp_ref.y();
    ref(1, k - 1) = -sn * q.zmp_ref.x() + cs * q.zmp_ref.y();
    SchurStage& st = schur.stage(k - 1);
    st.dynamics = dynamics;
    st.cos_theta = cs, st.sin_theta = sn;
    st.d_jerk.setConstant(inv_jerk);
  }
  shares_used = shares;
  return valid;
}

void ActiveSetSolver::Workspace::load_footsteps(const Problem& p) {
  m = p.footstep_count();
  for (int i = 0; i < m; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    shift_weight(i) = f.weight;
    shift_lower.col(i) = f.shift_min;
    shift_upper.col(i) = f.shift_max;
  }
  if (m == 0) return;
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      const std::size_t e = 2 * static_cast<std::size_t>(k - 1) + static_cast<std::size_t>(j);
      const FootstepShare& f = q.footsteps[static_cast<std::size_t>(j)];
      share_index[e] = f.index;
      if (f.index < 0) continue;
      const double d = p.footsteps[static_cast<std::size_t>(f.index)].theta - q.theta;
      share_map[e] << std::cos(d), -std::sin(d), std::sin(d), std::cos(d);  // R_k^T R_i
      share_map[e] *= f.share;
    }
  }
}

void ActiveSetSolver::Workspace::compute_offsets(const Eigen::Matrix2Xd& s_value,
                                                 Eigen::Matrix2Xd& out) const {
  for (int k = 1; k <= n; ++k) {
    Vector2 o = Vector2::Zero();
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      const std::size_t e = 2 * static_cast<std::size_t>(k - 1) + static_cast<std::size_t>(j);
      if (share_index[e] >= 0) o += share_map[e] * s_value.col(share_index[e]);
    }
    out.col(k - 1) = o;
  }
}

Vector2 ActiveSetSolver::Workspace::share_column(int k, int c) const {
  Vector2 g = Vector2::Zero();
  for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
    const std::size_t e = 2 * static_cast<std::size_t>(k - 1) + static_cast<std::size_t>(j);
    if (share_index[e] == c / 2) g += share_map[e].col(c % 2);
  }
  return g;
}

// D of cbar_k: zero for a fixed ZMP component (eq. 5.2).
void ActiveSetSolver::Workspace::set_stage_weights(int k) {
  Vector6& d = schur.stage(k - 1).d_state;
  d = d_free;
  for (int a = 0; a < 2; ++a)
    if (working.at(k, a) != BoundState::free) d(component(a)) = 0.0;
}

// A feasible point (paper Sec. V-A, eq. 4.1): choose the ZMP of every sample inside its
// rectangle (on the bound for a fixed component) and solve the dynamics for the jerk. With
// footstep variables the shifts come first (fixed ones on their bound, free ones from the
// guess, clamped, else 0) and the rectangles move with them (eq. 7.1).
void ActiveSetSolver::Workspace::feasible_start(const Solution* guess) {
  if (m > 0) {
    const bool guessed = guess && guess->footstep_count() == m;
    for (int i = 0; i < m; ++i) {
      for (int a = 0; a < 2; ++a) {
        const double lo = shift_lower(a, i), hi = shift_upper(a, i);
        const BoundState b = working.footstep(i, a);
        double v = b == BoundState::lower ? lo : b == BoundState::upper ? hi : 0.0;
        if (b == BoundState::free && guessed && std::isfinite(guess->footstep_shift(a, i)))
          v = std::min(std::max(guess->footstep_shift(a, i), lo), hi);
        shift(a, i) = v;
      }
    }
    compute_offsets(shift, off);
  }
  const int guessed = guess ? guess->size() : 0;
  Vector6 x = x0;
  for (int k = 1; k <= n; ++k) {
    const double cs = rot(0, k - 1), sn = rot(1, k - 1);
    double g[2] = {NAN, NAN};  // the guessed ZMP in the rotated frame
    if (k <= guessed) {
      const Vector2 z = guess->zmp(k);
      g[0] = cs * z.x() + sn * z.y(), g[1] = -sn * z.x() + cs * z.y();
    }
    double zbar[2];
    for (int a = 0; a < 2; ++a) {
      const double o = m > 0 ? off(a, k - 1) : 0.0;
      const double lo = lower(a, k - 1) + o, hi = upper(a, k - 1) + o;
      const BoundState b = working.at(k, a);
      double v = b == BoundState::lower ? lo : hi;
      if (b == BoundState::free) {
        // The guess, else the middle of a finite rectangle, else the reference; inside.
        v = std::min(std::max(g[a], lo), hi);  // NaN stays NaN
        if (!std::isfinite(v)) {
          v = lo > -INFINITY && hi < INFINITY && k > guessed
                  ? 0.5 * (lo + hi)
                  : std::min(std::max(ref(a, k - 1) + o, lo), hi);
        }
      }
      zbar[a] = v;
    }
    // The jerk that takes the ZMP from its free motion A x to z (eq. 4.1), then x = A x + B u.
    const SampleDynamics& d = schur.stage(k - 1).dynamics;
    const double z[2] = {cs * zbar[0] - sn * zbar[1], sn * zbar[0] + cs * zbar[1]};
    for (int a = 0; a < 2; ++a) {
      double* xa = x.data() + 3 * a;
      const double f0 = xa[0] + d.T * xa[1] + d.a13 * xa[2], f1 = xa[1] + d.T * xa[2];
      const double jerk = (z[a] - f0) / d.b1;
      xa[0] = f0 + d.b1 * jerk, xa[1] = f1 + d.b2 * jerk, xa[2] += d.T * jerk;
      u(a, k - 1) = jerk;
    }
    cbar.col(k - 1) = x;
    cbar(0, k - 1) = zbar[0], cbar(3, k - 1) = zbar[1];  // exactly on the chosen point
  }
}

// y of eq. (5.2): the minimiser of the objective alone, fixed variables at their bounds;
// with footstep variables both move by the offsets G_k s (eq. 7.1). Only the rotated ZMP
// entries are nonzero.
void ActiveSetSolver::Workspace::fill_y(const Eigen::Matrix2Xd& offsets) {
  const YSource y_of = y_source();  // working.state and the 2 x N matrices share index e
  double* y = y_zmp.data();
  for (int e = 0; e < 2 * n; ++e)  // entry e: sample e / 2 + 1, axis e % 2
    y[e] = y_of(static_cast<std::size_t>(e)) + offsets.data()[e];
}

// The derivative of y in shift component c: G_k column c on both ZMP components, fixed or
// free (eq. 7.5).
void ActiveSetSolver::Workspace::fill_y_sensitivity(int c) {
  for (int k = 1; k <= n; ++k) y_zmp.col(k - 1) = share_column(k, c);
}

// The equality-constrained QP on the free variables (eq. 5.2-5.3): with y the minimiser of
// the objective alone (fixed variables at their bounds), S lambda = E y - e and
// v = y - D E^T lambda. Iterative refinement (eq. 5.9): the defect of the dynamics of v is
// r - S lambda, computed directly from the dynamics; lambda += S^-1 defect until it is at
// rounding level. homogeneous: e = 0 (x0 = 0), the sensitivity of eq. (7.5).
double ActiveSetSolver::Workspace::solve_eqp(bool homogeneous, Matrix6X& c, Eigen::Matrix2Xd& uu,
                                             Matrix6X& lam, bool measure, bool with_y) {
  // First pass: v = y (lambda = 0), so the defect is E y - e (start_from_y). Each pass
  // applies the correction -D E^T dlambda to v itself: recomputing v from the whole lambda
  // would cancel its large entries again and lose the digits the refinement gained.
  // The first solve in lam itself: lambda = 0 before it, so dlambda is lambda.
  start_from_y(homogeneous, lam, with_y);
  schur.solve_zmp_rows(lam.leftCols(n));
  if (!measure) {
    correct_and_measure<Pass::correct, true>(homogeneous, c, uu, lam);
    return NAN;
  }
  return refine_eqp(homogeneous, c, uu, lam,
                    correct_and_measure<Pass::correct_and_measure, true>(homogeneous, c, uu, lam));
}

double ActiveSetSolver::Workspace::refine_eqp(bool homogeneous, Matrix6X& c,
                                              Eigen::Matrix2Xd& uu, Matrix6X& lam,
                                              double defect) {
  // Pass p + 1 while the defect of pass p is above the tolerance, p < refinement_steps
  // and pass p halved it.
  double previous = INFINITY;
  for (int pass = 1; defect > settings.refinement_tolerance && pass <= settings.refinement_steps &&
                     !(defect > 0.5 * previous);
       ++pass) {
    schur.solve(rhs.leftCols(n));
    lam.leftCols(n) += rhs.leftCols(n);
    ++refinement_passes;
    previous = defect;
    defect = correct_and_measure(homogeneous, c, uu, rhs);  // the defect into rhs
  }
  return defect;
}

// The defect of an EQP solved without measuring it, and its refinement.
double ActiveSetSolver::Workspace::measure_eqp(Matrix6X& c, Eigen::Matrix2Xd& uu, Matrix6X& lam) {
  return refine_eqp(false, c, uu, lam, correct_and_measure<Pass::measure>(false, c, uu, rhs));
}

bool ActiveSetSolver::Workspace::settle(double& defect) {
  pending_measure = false;
  const int passes = refinement_passes;
  defect = measure_eqp(cbar_next, u_next, lambda);
  return refinement_passes != passes;
}

SolveStatus ActiveSetSolver::Workspace::inaccurate(double defect) {
  std::snprintf(message, sizeof message,
                "the dynamics defect %.3g exceeds accuracy_tolerance after refinement: "
                "the problem is too ill-conditioned (horizon too long for its pendulum?)",
                defect);
  info.message = message;
  return SolveStatus::numerical_failure;
}

// r = E y - e, the defect of v = y, u = 0, the first pass of eq. (5.9) (its correction
// reads v from y_zmp). y is zero but for the rotated ZMP and A e1 = e1 (eq. 1.3), so per
// axis the defect of sample k is (z_{k-1} - z_k, 0, 0) with z_k = R_k zbar_k; sample 1
// starts from x0 (0 when homogeneous). Only the ZMP rows are written after the first column
// (the solve that follows, solve_zmp_rows, reads no other).
void ActiveSetSolver::Workspace::start_from_y(bool homogeneous, Matrix6X& rr, bool with_y) {
  Pair prev = Pair::Zero();  // z_{k-1}; for k = 1 the ZMP row of A_0 x0
  const SampleDynamics& d0 = schur.stage(0).dynamics;
  const double* x = x0.data();
  if (!homogeneous) prev = rows(x, 0) + d0.T * rows(x, 1) + d0.a13 * rows(x, 2);
  const YSource y_of = y_source();
  for (int k = 1; k <= n; ++k) {
    double* yk = y_zmp.col(k - 1).data();
    if (with_y) {  // + 0.0: as with offsets of 0 (the same bits, -0 made +0)
      const std::size_t e = 2 * static_cast<std::size_t>(k - 1);
      yk[0] = y_of(e) + 0.0, yk[1] = y_of(e + 1) + 0.0;
    }
    const Pair y = pair(yk);
    const Pair z = rotate(rot(0, k - 1), rot(1, k - 1), y);
    double* r = rr.col(k - 1).data();
    const Pair r0 = prev - z;
    r[0] = r0(0), r[3] = r0(1);  // the other rows: 0 (solve_zmp_rows does not read them)
    prev = z;
  }
  // A_0 x0 - x_1 in the velocities and accelerations of the first column (0 if homogeneous).
  double* r = rr.col(0).data();
  const Pair zero = Pair::Zero();
  store_rows(r, 1, homogeneous ? zero : Pair(rows(x, 1) + d0.T * rows(x, 2)));
  store_rows(r, 2, homogeneous ? zero : rows(x, 2));
}

// The EQP with free shift components (docs/formulation.md Sec. 7.3): the solution is
// affine in them, v = v_base + sum_c delta_c V_c. One solve at the current shifts, one
// sensitivity solve per free component, then the small system M delta = -q of the reduced
// objective (eq. 7.6-7.7), M = mu I + sum w J^T J, positive definite. Results in cbar_next,
// u_next, lambda, shift_next. Returns false when the reduced system breaks down.
bool ActiveSetSolver::Workspace::solve_eqp_with_footsteps(double& defect) {
  fill_y(off);
  defect = solve_eqp(false, cbar_next, u_next, lambda);
  shift_next.leftCols(m) = shift.leftCols(m);
  int nf = 0;
  for (int c = 0; c < 2 * m; ++c)
    if (working.footstep(c / 2, c % 2) == BoundState::free) free_component[nf++] = c;
  if (nf == 0) return true;
  const Vector6 weight = d_free.cwiseInverse();  // the state weights actually minimised
  for (int j = 0; j < nf; ++j) {
    const std::size_t c = static_cast<std::size_t>(free_component[j]);
    fill_y_sensitivity(free_component[j]);
    defect = std::max(defect, solve_eqp(true, sens_cbar[c], sens_u[c], sens_lambda[c]));
  }
  // J_c: the residuals' derivatives (zbar - ref - off, cdot, cddot, u, s); the ZMP residual
  // of a fixed component does not move (V_c = G_c there).
  reduced.setZero(nf, nf);
  reduced_rhs.setZero(nf);
  Vector6 jac[kMaxShiftComponents], weighted[kMaxShiftComponents];  // J_c of sample k
  for (int k = 1; k <= n; ++k) {
    Vector6 base = cbar_next.col(k - 1);
    base(0) -= ref(0, k - 1) + off(0, k - 1);
    base(3) -= ref(1, k - 1) + off(1, k - 1);
    const Vector2 u_base = u_next.col(k - 1);
    for (int j = 0; j < nf; ++j) {
      const int cj = free_component[j];
      jac[j] = sens_cbar[static_cast<std::size_t>(cj)].col(k - 1);
      const Vector2 g = share_column(k, cj);
      jac[j](0) -= g.x(), jac[j](3) -= g.y();
      weighted[j] = weight.cwiseProduct(jac[j]);
    }
    for (int j = 0; j < nf; ++j) {
      const Vector2 uj = w_jerk * sens_u[static_cast<std::size_t>(free_component[j])].col(k - 1);
      reduced_rhs(j) += weighted[j].dot(base) + uj.dot(u_base);
      for (int l = 0; l <= j; ++l) {
        reduced(j, l) += weighted[j].dot(jac[l]) +
                         uj.dot(sens_u[static_cast<std::size_t>(free_component[l])].col(k - 1));
      }
    }
  }
  for (int j = 0; j < nf; ++j) {
    const int c = free_component[j];
    reduced(j, j) += shift_weight(c / 2);
    reduced_rhs(j) += shift_weight(c / 2) * shift(c % 2, c / 2);
    for (int l = 0; l < j; ++l) reduced(l, j) = reduced(j, l);
  }
  Eigen::LLT<ReducedMatrix> llt(reduced);
  if (llt.info() != Eigen::Success) return false;
  const ReducedVector delta = llt.solve(-reduced_rhs);
  if (!delta.allFinite()) return false;
  for (int j = 0; j < nf; ++j) {
    const int c = free_component[j];
    const std::size_t cs = static_cast<std::size_t>(c);
    shift_next(c % 2, c / 2) += delta(j);
    cbar_next.leftCols(n) += delta(j) * sens_cbar[cs].leftCols(n);
    u_next.leftCols(n) += delta(j) * sens_u[cs].leftCols(n);
    lambda.leftCols(n) += delta(j) * sens_lambda[cs].leftCols(n);
  }
  return true;
}

// One pass over the samples (eq. 5.3, 5.9): first v -= D E^T dlambda, dlambda in dl, where
// E^T dlambda for cbar_k is Rbar_k^T (-dlambda_k + A_k^T dlambda_{k+1}) and for u_{k-1} it is
// B_{k-1}^T dlambda_k; then rhs_k = A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k of the corrected
// (c, uu), world frame (x0 = 0 when homogeneous). Sample k reads dlambda_k and dlambda_{k+1}
// only, so its defect can replace dlambda_k at once. Returns the largest defect relative to
// the magnitude of the terms of its sample, as compute_kkt_residuals measures it, and
// infinity when an entry is not finite.
template <ActiveSetSolver::Workspace::Pass kPass, bool kFromY>
double ActiveSetSolver::Workspace::correct_and_measure(bool homogeneous, Matrix6X& c,
                                                       Eigen::Matrix2Xd& uu,
                                                       const Matrix6X& dl) {
  const double inv_jerk = 1.0 / w_jerk;
  Pair p0 = Pair::Zero(), p1 = Pair::Zero(), p2 = Pair::Zero();  // x_{k-1}
  if (!homogeneous) p0 = rows(x0.data(), 0), p1 = rows(x0.data(), 1), p2 = rows(x0.data(), 2);
  double largest = 0.0, probe = 0.0;  // std::max drops NaN: probe sums every entry
  Pair l0 = rows(dl.col(0).data(), 0), l1 = rows(dl.col(0).data(), 1);
  Pair l2 = rows(dl.col(0).data(), 2);  // dlambda_k
  constexpr bool kCorrect = kPass != Pass::measure, kMeasure = kPass != Pass::correct;
  static_assert(kCorrect || !kFromY, "the first pass corrects v = y");
  bool inside = true;
  for (int k = 1; k <= n; ++k) {
    const double cs = rot(0, k - 1), sn = rot(1, k - 1);
    const SchurStage& st = schur.stage(k - 1);
    const SampleDynamics& d = st.dynamics;
    double* ck = c.col(k - 1).data();
    double* uk = uu.col(k - 1).data();
    Pair zbar, x1k, x2k, ua;
    if (kFromY) {  // v = y, u = 0
      zbar = pair(y_zmp.col(k - 1).data()), x1k = x2k = ua = Pair::Zero();
    } else {
      zbar = rows(ck, 0), x1k = rows(ck, 1), x2k = rows(ck, 2), ua = pair(uk);
    }
    if (kCorrect) {
      // The correction of cbar_k and u_{k-1}.
      Pair g0 = -l0, g1 = -l1, g2 = -l2;
      Pair n0 = Pair::Zero(), n1 = Pair::Zero(), n2 = Pair::Zero();  // dlambda_{k+1}
      if (k < n) {
        const SampleDynamics& a = schur.stage(k).dynamics;
        const double* ln = dl.col(k).data();
        n0 = rows(ln, 0), n1 = rows(ln, 1), n2 = rows(ln, 2);
        g0 += n0;
        g1 += a.T * n0 + n1;
        g2 += a.a13 * n0 + a.T * n1 + n2;
      }
      g0 = rotate_back(cs, sn, g0);
      const double* dd = st.d_state.data();
      zbar -= rows(dd, 0) * g0, x1k -= rows(dd, 1) * g1, x2k -= rows(dd, 2) * g2;
      store_rows(ck, 0, zbar), store_rows(ck, 1, x1k), store_rows(ck, 2, x2k);
      // Within the bounds (a fixed component is on its own: D = 0 keeps it at y).
      const double* lo = lower.col(k - 1).data();
      const double* hi = upper.col(k - 1).data();
      inside &= (zbar(0) >= lo[0]) & (zbar(0) <= hi[0]) & (zbar(1) >= lo[1]) &
                (zbar(1) <= hi[1]);
      ua -= inv_jerk * (d.b1 * l0 + d.b2 * l1 + d.T * l2);
      store_pair(uk, ua);
      l0 = n0, l1 = n1, l2 = n2;
    }
    if (!kMeasure) continue;
    // The defect of sample k, into rhs_k (dlambda_k is read).
    const Pair x0k = rotate(cs, sn, zbar);  // z_k = R_k zbar_k
    const Pair r0 = p0 + d.T * p1 + d.a13 * p2 + d.b1 * ua - x0k;
    const Pair r1 = p1 + d.T * p2 + d.b2 * ua - x1k;
    const Pair r2 = p2 + d.T * ua - x2k;
    double* r = rhs.col(k - 1).data();
    store_rows(r, 0, r0), store_rows(r, 1, r1), store_rows(r, 2, r2);
    // The maxima (here and in the scale) in an order of their own: the order matters only
    // when an entry is NaN or infinite, and then the probe is too (its terms enter rhs).
    const double worst = max_of(r0.abs().max(r1.abs()).max(r2.abs()));
    const Pair sum = (r0 + r1) + r2;
    probe += sum(0);
    probe += sum(1);
    // The scale (>= 1) can only lower the ratio: skip it unless the sample could set it.
    if (worst > largest) {
      // |A| |x| + |B| |u| row by row, and |x_k|: the magnitude of the terms.
      const Pair au = ua.abs(), m0 = p0.abs(), m1 = p1.abs(), m2 = p2.abs();
      const Pair e0 = m0 + d.T * m1 + std::abs(d.a13) * m2 + std::abs(d.b1) * au;
      const Pair e1 = m1 + d.T * m2 + d.b2 * au, e2 = m2 + d.T * au;
      const Pair scale = e0.max(e1).max(e2).max(x0k.abs()).max(x1k.abs()).max(x2k.abs());
      largest = std::max(largest, worst / std::max(1.0, max_of(scale)));
    }
    p0 = x0k, p1 = x1k, p2 = x2k;
  }
  if (kCorrect) corrected_inside = inside;
  // Every entry of c and uu enters rhs: a non-finite iterate is never a small defect.
  return std::isfinite(probe) ? largest : INFINITY;
}

// E^T l restricted to cbar_k, in the rotated variables.
Vector6 ActiveSetSolver::Workspace::lagrangian_gradient(const Matrix6X& l, int k) const {
  Vector6 g = -l.col(k - 1);
  if (k < n) g += schur.stage(k).dynamics.transposed_state(l.col(k));
  const double cs = rot(0, k - 1), sn = rot(1, k - 1);
  const double gx = g(0), gy = g(3);
  g(0) = cs * gx + sn * gy, g(3) = -sn * gx + cs * gy;
  return g;
}

// mu of a fixed ZMP component at `point` (the iterate, or before one the EQP solution, which
// holds fixed components on their bounds too): the gradient of the Lagrangian in it,
// eq. (5.8), the reference moved with the footsteps (eq. 7.1).
double ActiveSetSolver::Workspace::multiplier(int k, int a, const Matrix6X& point) const {
  const double o = m > 0 ? off(a, k - 1) : 0.0;
  return w_zmp * (point(component(a), k - 1) - ref(a, k - 1) - o) +
         lagrangian_gradient(lambda, k)(component(a));
}

// omega of eq. (6.2) for the fixed component (k, a) at `point`: > 0 if mu has the wrong
// sign. mu sums w (z - zref) and terms of lambda_k, lambda_{k+1} (eq. 5.8): its rounding
// scales with their magnitudes, so the tolerance does too.
double ActiveSetSolver::Workspace::wrong_sign(int k, int a, const Matrix6X& point) const {
  const double o = m > 0 ? off(a, k - 1) : 0.0;
  const double residual = point(component(a), k - 1) - ref(a, k - 1) - o;
  const double mu = multiplier(k, a, point);
  double lambda_scale = lambda.col(k - 1).cwiseAbs().maxCoeff();
  if (k < n) lambda_scale = std::max(lambda_scale, lambda.col(k).cwiseAbs().maxCoeff());
  const double scale = std::max({1.0, w_zmp * std::abs(residual), lambda_scale});
  // Lower bound: mu >= 0 required; upper: mu <= 0.
  return (working.at(k, a) == BoundState::lower ? -mu : mu) / scale;
}

// nu of shift component c = 2 i + a, eq. (7.4): mu_i s_c + sum_k G_k(:, c)^T g_k with g_k the
// ZMP components of E^T lambda (which equal R_k^T R_k mu_k - w_zmp e_k by stationarity).
// scale: the magnitude of the summed terms, for the removal test.
double ActiveSetSolver::Workspace::shift_multiplier(int c, double* scale) const {
  double nu = shift_weight(c / 2) * shift(c % 2, c / 2);
  double largest = std::max(1.0, std::abs(nu));
  for (int k = 1; k <= n; ++k) {
    const Vector2 g = share_column(k, c);
    if (g.isZero()) continue;
    const Vector6 lg = lagrangian_gradient(lambda, k);
    nu += g.x() * lg(0) + g.y() * lg(3);
    largest = std::max(largest, std::abs(g.x() * lg(0)) + std::abs(g.y() * lg(3)));
  }
  if (scale) *scale = largest;
  return nu;
}

// Whether the EQP solution (cbar_next) keeps every free bound. Without footstep variables it
// is the first iterate then, as a step from any feasible start would reach it (tau = 1).
// The last correction of cbar_next tested it (the bounds without the footstep offsets: with
// footstep variables the start comes first, and this is not asked).
bool ActiveSetSolver::Workspace::eqp_feasible() const { return corrected_inside; }

// The working-set guess of eq. (6.3): along each axis, every run of consecutive samples whose
// free component the EQP solution (cbar_next) puts beyond the same bound contributes its
// farthest sample, fixed on that bound. Returns the first sample changed (n + 1 if none).
// slide (the first round of a hot start): a peak right before a sample fixed on the same
// bound (the same value) takes that bound over, which is freed: a window that moved
// forward by a fraction of a sample maps a bound to the sample after the one that now
// holds it (docs/formulation.md Sec. 6, step 2.3).
int ActiveSetSolver::Workspace::add_violation_peaks(bool slide) {
  int first = n + 1;
  for (int a = 0; a < 2; ++a) {
    const int c = component(a);
    int peak = 0;  // the farthest sample of the current run, 0 outside a run
    BoundState side = BoundState::free;
    double farthest = 0.0;
    for (int k = 1; k <= n + 1; ++k) {
      BoundState s = BoundState::free;
      double beyond = 0.0;
      if (k <= n && working.at(k, a) == BoundState::free) {
        const double v = cbar_next(c, k - 1);
        if (v < lower(a, k - 1)) s = BoundState::lower, beyond = lower(a, k - 1) - v;
        else if (v > upper(a, k - 1)) s = BoundState::upper, beyond = v - upper(a, k - 1);
      }
      if (peak > 0 && s != side) {  // the run ends at k - 1
        working.at(peak, a) = side;
        set_stage_weights(peak);
        first = std::min(first, peak);
        ++info.added;
        if (slide && peak < n && working.at(peak + 1, a) == side &&
            (side == BoundState::lower ? lower(a, peak) == lower(a, peak - 1)
                                       : upper(a, peak) == upper(a, peak - 1))) {
          working.at(peak + 1, a) = BoundState::free;
          set_stage_weights(peak + 1);
          ++info.removed;
        }
        peak = 0;
      }
      if (s == BoundState::free) continue;
      if (peak == 0 || beyond > farthest) peak = k, side = s, farthest = beyond;
    }
  }
  return first;
}

// Before the first iterate: frees every fixed component whose multiplier at the EQP solution
// (cbar_next) has the wrong sign. Returns the first sample changed (n + 1 if none).
int ActiveSetSolver::Workspace::free_wrong_signed() {
  int first = n + 1;
  for (int k = 1; k <= n; ++k) {
    for (int a = 0; a < 2; ++a) {
      if (working.at(k, a) == BoundState::free) continue;
      if (!(wrong_sign(k, a, cbar_next) > settings.multiplier_tolerance)) continue;
      working.at(k, a) = BoundState::free;
      set_stage_weights(k);
      first = std::min(first, k);
      ++info.removed;
    }
  }
  return first;
}

void ActiveSetSolver::Workspace::set_working(const ActiveSet& guess) {
  working.reset(n, m);
  cold_start = guess.samples() == 0 && guess.footsteps() == 0;
  if (guess.footsteps() == m) {
    for (int i = 0; i < m; ++i) {
      for (int a = 0; a < 2; ++a) {
        const BoundState b = guess.footstep(i, a);
        const bool finite = b == BoundState::lower   ? std::isfinite(shift_lower(a, i))
                            : b == BoundState::upper ? std::isfinite(shift_upper(a, i))
                                                     : false;
        if (finite) working.footstep(i, a) = b;
      }
    }
  }
  // With D of every stage (set_stage_weights), in the same pass.
  const int guessed = std::min(n, guess.samples());
  fixes_none = true;
  for (int k = 1; k <= n; ++k) {
    Vector6& d = schur.stage(k - 1).d_state;
    d = d_free;
    if (k > guessed) continue;
    for (int a = 0; a < 2; ++a) {
      const BoundState b = guess.at(k, a);
      const bool finite = b == BoundState::lower   ? std::isfinite(lower(a, k - 1))
                          : b == BoundState::upper ? std::isfinite(upper(a, k - 1))
                                                   : false;
      if (!finite) continue;
      working.at(k, a) = b;
      d(component(a)) = 0.0;
      fixes_none = false;
    }
  }
}

SolveStatus ActiveSetSolver::Workspace::run(const Solution* guess) {
  const bool exact = settings.mode == ActiveSetSettings::Mode::exact;
  // With footsteps the EQP is taken around the start's shifts: start first. Without, the
  // start waits for the first EQP: a hot start's first EQP is mostly feasible already.
  started = m > 0;
  pending_measure = false;
  if (started) feasible_start(guess);
  bool first_round = true;    // of the guess (eq. 6.3)
  bool first_removal = true;  // of the multiplier check (Sec. 6, step 2.5)
  int dirty = 0;  // first block row whose factor is out of date
  int steps = 0;  // blocked steps taken
  // With no ZMP component fixed (set_working) the first EQP is the unconstrained one, whose
  // factor the Schur kernel keeps apart: on a walk it repeats from one QP to the next.
  for (int iter = 0; iter < settings.max_iterations; ++iter) {
    info.iterations = iter + 1;
    const bool unconstrained = iter == 0 && fixes_none;
    if (!(unconstrained ? schur.factor_unconstrained() : schur.factor(dirty))) {
      info.message = "the Schur complement lost positive definiteness";
      return SolveStatus::numerical_failure;
    }
    dirty = n;
    const bool guessing = !started && exact && settings.guess_violation_peaks;
    // A cold start's first EQP (no bound fixed) leaves the bounds on a walk, and then it only
    // names violation peaks (eq. 6.3): its defect is measured only if it is used.
    bool measured = !(guessing && m == 0 && iter == 0 && cold_start);
    // Deferred where the solution is likely the optimum: before any step, and not the first
    // EQP of a cold start (which leaves the bounds on a walk). Elsewhere the fused measure
    // of solve_eqp costs less than a pass of its own.
    pending_measure = measured && defer_measure && steps == 0 && !(iter == 0 && cold_start);
    double defect = 0.0;
    if (m == 0) {
      defect = solve_eqp(false, cbar_next, u_next, lambda, measured && !pending_measure, true);
    } else if (!solve_eqp_with_footsteps(defect)) {
      info.message = "the reduced footstep system lost positive definiteness";
      return SolveStatus::numerical_failure;
    }
    if (m > 0) compute_offsets(shift_next, off_next);
    // Until an iterate exists: a feasible EQP solution is the first iterate, else the step
    // starts from the feasible start.
    bool feasible = false;
    bool guess_round = false;  // the EQP named bounds to fix: solve again
    for (;;) {
      if (measured && !pending_measure && !(defect <= settings.accuracy_tolerance))
        return inaccurate(defect);
      if (started) break;
      feasible = eqp_feasible();
      if (!feasible && pending_measure) {  // used for the start: measured, then decided again
        settle(defect);
        continue;
      }
      // Eq. (6.3): while no iterate exists, an EQP solution beyond the bounds only names
      // bounds to fix, its violation peaks; the EQP is solved again with them.
      if (!feasible && guessing) {
        // The first round also frees the given guess's wrong-signed bounds: the multipliers
        // of an infeasible EQP are no proof, but a wrong hot start shows there (Sec. 6).
        const int freed = first_round ? free_wrong_signed() : n + 1;
        const int first = std::min(add_violation_peaks(first_round && !cold_start), freed);
        first_round = false;
        if (first <= n) {
          dirty = first - 1;
          guess_round = true;
          break;
        }
      }
      if (!measured) {  // used after all: measure and refine it, then decide again
        defect = measure_eqp(cbar_next, u_next, lambda);
        measured = true;
        continue;
      }
      started = true;
      if (!feasible) feasible_start(guess);
    }
    if (guess_round) continue;
    // Ratio test (Algorithm 1, step 2): the largest step that keeps the free bounds. With
    // footsteps the bounded quantity is zbar - off (eq. 7.1), and the free shifts.
    double tau = 1.0;
    int block_k = 0, block_a = 0, block_shift = -1;
    BoundState block_side = BoundState::free;
    auto test = [&](double v, double next, double lo, double hi) {
      // An infinite bound gives t = +inf, which never blocks.
      const double step = next - v;
      if (step > settings.step_tolerance) {
        const double t = (hi - v) / step;
        if (t < tau) return tau = std::max(t, 0.0), BoundState::upper;
      } else if (step < -settings.step_tolerance) {
        const double t = (lo - v) / step;
        if (t < tau) return tau = std::max(t, 0.0), BoundState::lower;
      }
      return BoundState::free;
    };
    for (int k = 1; k <= (feasible ? 0 : n); ++k) {
      for (int a = 0; a < 2; ++a) {
        if (working.at(k, a) != BoundState::free) continue;
        const int c = component(a);
        const double o = m > 0 ? off(a, k - 1) : 0.0, o_next = m > 0 ? off_next(a, k - 1) : 0.0;
        const BoundState side = test(cbar(c, k - 1) - o, cbar_next(c, k - 1) - o_next,
                                     lower(a, k - 1), upper(a, k - 1));
        if (side != BoundState::free) block_k = k, block_a = a, block_side = side;
      }
    }
    for (int c = 0; c < 2 * m; ++c) {
      const int i = c / 2, a = c % 2;
      if (working.footstep(i, a) != BoundState::free) continue;
      const BoundState side =
          test(shift(a, i), shift_next(a, i), shift_lower(a, i), shift_upper(a, i));
      if (side != BoundState::free) block_k = 0, block_shift = c, block_side = side;
    }
    if (pending_measure && (block_side != BoundState::free || !std::isfinite(tau))) {
      if (settle(defect)) return SolveStatus::not_run;  // decided on the unrefined: again
      if (!(defect <= settings.accuracy_tolerance)) return inaccurate(defect);
    }
    // Without footsteps the defect is finite only if cbar_next and u_next are; the
    // footstep step adds the sensitivities after it.
    if (!std::isfinite(tau) ||
        (m > 0 && (!cbar_next.leftCols(n).allFinite() || !u_next.leftCols(n).allFinite() ||
                   !shift_next.leftCols(m).allFinite()))) {
      info.message = "a non-finite step";
      return SolveStatus::numerical_failure;
    }

    if (block_side != BoundState::free) {  // Algorithm 1, step 3: add the blocking bound
      cbar.leftCols(n) += tau * (cbar_next.leftCols(n) - cbar.leftCols(n));
      u.leftCols(n) += tau * (u_next.leftCols(n) - u.leftCols(n));
      if (m > 0) {
        shift.leftCols(m) += tau * (shift_next.leftCols(m) - shift.leftCols(m));
        if (block_shift >= 0) {
          const int i = block_shift / 2, a = block_shift % 2;
          shift(a, i) = block_side == BoundState::lower ? shift_lower(a, i) : shift_upper(a, i);
          working.footstep(i, a) = block_side;  // S does not change (Sec. 7.3)
        }
        compute_offsets(shift, off);
      }
      if (block_shift < 0) {
        const int c = component(block_a);
        const double o = m > 0 ? off(block_a, block_k - 1) : 0.0;
        cbar(c, block_k - 1) = o + (block_side == BoundState::lower ? lower(block_a, block_k - 1)
                                                                    : upper(block_a, block_k - 1));
        working.at(block_k, block_a) = block_side;
        set_stage_weights(block_k);
        dirty = block_k - 1;
      }
      ++info.added;
      ++steps;
      continue;
    }
    if (pending_measure && exact) {  // a removal uses the solution: measured first
      bool wrong = false;
      for (int k = 1; k <= n && !wrong; ++k)
        for (int a = 0; a < 2; ++a)
          wrong |= working.at(k, a) != BoundState::free &&
                   wrong_sign(k, a, cbar_next) > settings.multiplier_tolerance;
      if (!wrong) {  // the optimum: the self-check measures it
        cbar.swap(cbar_next), u.swap(u_next);
        return SolveStatus::solved;
      }
      if (settle(defect)) return SolveStatus::not_run;
      if (!(defect <= settings.accuracy_tolerance)) return inaccurate(defect);
    }
    cbar.swap(cbar_next);  // the next EQP overwrites cbar_next and u_next whole
    u.swap(u_next);
    if (m > 0) {
      shift.leftCols(m) = shift_next.leftCols(m);
      off.leftCols(n) = off_next.leftCols(n);
    }
    if (!exact) return SolveStatus::solved;  // the paper's variant stops here

    // The multiplier check that the paper skipped: drop the most wrong-signed bound; the
    // first removal of a solve without footstep variables frees every wrong-signed one
    // (docs/formulation.md Sec. 6, step 2.5: a wrong hot start is wrong in several places).
    double worst = 0.0;
    int drop_k = 0, drop_a = 0, drop_shift = -1;
    const bool free_all = first_removal && m == 0;
    for (int k = 1; k <= n; ++k) {
      for (int a = 0; a < 2; ++a) {
        const BoundState b = working.at(k, a);
        if (b == BoundState::free) continue;
        const double wrong = wrong_sign(k, a, cbar);
        if (!(wrong > settings.multiplier_tolerance)) continue;
        if (wrong > worst) worst = wrong, drop_k = k, drop_a = a;
        if (free_all) {  // mu of later samples reads cbar and lambda only, not the set
          working.at(k, a) = BoundState::free;
          set_stage_weights(k);
          dirty = std::min(dirty, k - 1);
          ++info.removed;
        }
      }
    }
    for (int c = 0; c < 2 * m; ++c) {
      const BoundState b = working.footstep(c / 2, c % 2);
      if (b == BoundState::free) continue;
      double scale = 1.0;
      const double nu = shift_multiplier(c, &scale);
      const double wrong = (b == BoundState::lower ? -nu : nu) / scale;
      if (wrong > settings.multiplier_tolerance && wrong > worst)
        worst = wrong, drop_k = 0, drop_shift = c;
    }
    if (drop_k == 0 && drop_shift < 0) return SolveStatus::solved;
    first_removal = false;
    if (free_all) continue;
    if (drop_k == 0) {
      working.footstep(drop_shift / 2, drop_shift % 2) = BoundState::free;
    } else {
      working.at(drop_k, drop_a) = BoundState::free;
      set_stage_weights(drop_k);
      dirty = drop_k - 1;
    }
    ++info.removed;
  }
  info.message = "max_iterations reached; the solution is the last feasible iterate";
  return SolveStatus::iteration_limit;
}

void ActiveSetSolver::Workspace::write_solution() {
  // Allocates only when N or the footstep count changes.
  if (solution.size() != n || solution.footstep_count() != m) solution.resize(n, m);
  int active_footsteps = 0, active_samples = 0;
  // At N = capacity the iterate's jerk and lambda have the solution's sizes: their buffers
  // are traded with the solution's after the loop (O(1); the next solve overwrites u and
  // lambda before it reads them), else copied.
  const bool trade = n == capacity;
  for (int c = 0; c < 2 * m; ++c) {
    const int i = c / 2, a = c % 2;
    const bool active = working.footstep(i, a) != BoundState::free;
    solution.footstep_shift(a, i) = shift(a, i);
    solution.footstep_multiplier(a, i) = active ? shift_multiplier(c) : 0.0;
    active_footsteps += active;
  }
  for (int k = 1; k <= n; ++k) {
    // x_k = cbar_k with its ZMP rotated back, z_k = R_k zbar_k, written in place: a 6-vector
    // assembled on the stack from scalar stores and copied stalled the store forwarding.
    const double* c = cbar.col(k - 1).data();
    double* x = solution.state.col(k - 1).data();
    const double cs = rot(0, k - 1), sn = rot(1, k - 1);
    x[0] = cs * c[0] - sn * c[3], x[1] = c[1], x[2] = c[2];
    x[3] = sn * c[0] + cs * c[3], x[4] = c[4], x[5] = c[5];
    if (!trade) {
      solution.jerk.col(k - 1) = u.col(k - 1);
      solution.dynamics_multiplier.col(k - 1) = lambda.col(k - 1);
    }
    for (int a = 0; a < 2; ++a) {
      const bool active = working.at(k, a) != BoundState::free;
      solution.bound_multiplier(a, k - 1) = active ? multiplier(k, a, cbar) : 0.0;
      active_samples += active;
    }
  }
  info.active_set_size = active_footsteps + active_samples;  // working.count()
  if (trade) solution.jerk.swap(u), solution.dynamics_multiplier.swap(lambda);
}

ActiveSetSolver::ActiveSetSolver(int max_samples, ActiveSetSettings settings,
                                 int max_footsteps) {
  settings.validate();
  // At most ProblemLimits::max_samples: the documented memory limit (docs/robustness.md).
  if (max_samples < 1 || max_samples > ProblemLimits{}.max_samples) {
    throw std::invalid_argument("ActiveSetSolver: max_samples = " + std::to_string(max_samples) +
                                ": must lie in [1, " +
                                std::to_string(ProblemLimits{}.max_samples) + "]");
  }
  if (max_footsteps < 0 || max_footsteps > kMaxActiveSetFootsteps) {
    throw std::invalid_argument("ActiveSetSolver: max_footsteps = " +
                                std::to_string(max_footsteps) + ": must lie in [0, " +
                                std::to_string(kMaxActiveSetFootsteps) + "]");
  }
  work_ = std::make_unique<Workspace>(max_samples, max_footsteps, settings);
}

ActiveSetSolver::~ActiveSetSolver() = default;
ActiveSetSolver::ActiveSetSolver(ActiveSetSolver&&) noexcept = default;
ActiveSetSolver& ActiveSetSolver::operator=(ActiveSetSolver&&) noexcept = default;

SolveStatus ActiveSetSolver::solve(const Problem& problem) {
  static const ActiveSet empty;
  return solve(problem, empty, nullptr);
}

SolveStatus ActiveSetSolver::solve(const Problem& problem, const ActiveSet& guess,
                                   const Solution* guess_solution) {
  Workspace& w = *work_;
  const auto start = std::chrono::steady_clock::now();
  w.info = SolveInfo{};
  ProblemLimits limits;
  limits.max_samples = w.capacity;
  limits.max_footsteps = w.footstep_capacity;
  // check_problem in parts, its per-sample checks in load's pass (the same decisions); on
  // any failure check_problem itself names the problem.
  ProblemError error;
  bool valid = detail::check_head(error, problem, limits) &&
               w.load(problem, detail::SampleLimits(limits)) &&
               detail::check_footsteps(error, problem, limits, w.shares_used);
  if (!valid) valid = (error = check_problem(problem, limits)).ok;
  if (!valid) {
    const bool capacity =
        problem.size() > w.capacity || problem.footstep_count() > w.footstep_capacity;
    std::snprintf(w.message, sizeof w.message, "%s%s", error.message,
                  capacity ? " (the solver's capacity)" : "");
    w.info.message = w.message;
    w.info.status = SolveStatus::invalid_problem;
    return w.info.status;
  }
  w.load_footsteps(problem);
  if (guess_solution && guess_solution->size() == 0) guess_solution = nullptr;
  const double measure_bound =
      std::min(w.settings.refinement_tolerance, w.settings.accuracy_tolerance);
  // A second attempt only after a deferred measure refined an EQP solution (run: not_run):
  // it takes the path of a solve that measures every EQP at once, to the same bits.
  w.defer_measure = w.settings.check_kkt && w.m == 0 && !w.refined_last;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (attempt > 0) w.info = SolveInfo{}, w.defer_measure = false;
    w.refinement_passes = 0;
    w.set_working(guess);
    w.info.status = w.run(guess_solution);
    if (w.info.status == SolveStatus::not_run) continue;
    if (!w.started) w.feasible_start(guess_solution);  // failed before its first iterate
    w.write_solution();  // the last feasible iterate, whatever the status
    if (!(w.settings.check_kkt && w.info.status == SolveStatus::solved)) {
      w.info.objective = objective(problem, w.solution);
      break;
    }
    Weights solved_weights = problem.weights;  // the regularised problem actually solved
    if (solved_weights.acceleration == 0.0)
      solved_weights.acceleration = w.regularization_weight(problem.weights);
    // The objective in the same pass (of problem.weights: the problem as posed).
    w.info.kkt = compute_kkt_residuals(problem, w.solution, solved_weights, w.info.objective);
    const KktResiduals& r = w.info.kkt;
    // The final EQP's deferred measure: its defect is r.dynamics_relative (the same terms
    // and scales, eq. 5.9). Above the bound a measure would have refined it, or failed.
    if (w.pending_measure && !(r.dynamics_relative <= measure_bound)) {
      continue;
    }
    const double worst = w.settings.mode == ActiveSetSettings::Mode::exact
                             ? r.max_relative()
                             : std::max({r.stationarity_relative, r.dynamics_relative,
                                         r.bound_violation});
    if (!(worst <= w.settings.kkt_tolerance)) {
      std::snprintf(w.message, sizeof w.message,
                    "the KKT residual %.3g of the result exceeds kkt_tolerance (stationarity %.3g,"
                    " dynamics %.3g, bounds %.3g, complementarity %.3g): too ill-conditioned",
                    worst, r.stationarity_relative, r.dynamics_relative, r.bound_violation,
                    r.complementarity_relative);
      w.info.message = w.message;
      w.info.status = SolveStatus::numerical_failure;
    }
    break;
  }
  w.refined_last = w.refinement_passes > 0;
  w.info.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return w.info.status;
}

const Solution& ActiveSetSolver::solution() const { return work_->solution; }
const ActiveSet& ActiveSetSolver::active_set() const { return work_->working; }
const SolveInfo& ActiveSetSolver::info() const { return work_->info; }
const ActiveSetSettings& ActiveSetSolver::settings() const { return work_->settings; }
int ActiveSetSolver::capacity() const { return work_->capacity; }

}  // namespace zmpc
