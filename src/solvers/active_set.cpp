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

#include "zmpc/solvers/schur.hpp"

namespace zmpc {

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
  int n = 0;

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
  Matrix6X y_state;         // y of cbar_k (eq. 5.2); y of the jerk is 0
  Matrix6X rhs;             // defect of the dynamics, then the correction of lambda
  Matrix6X lambda;          // multipliers of the dynamics (eq. 5.3)
  ActiveSet working;

  BlockTridiagonalSchur schur;
  Solution solution;
  SolveInfo info;
  char message[256] = {};

  explicit Workspace(int cap, const ActiveSetSettings& s) : settings(s), capacity(cap) {
    rot.resize(2, cap), lower.resize(2, cap), upper.resize(2, cap), ref.resize(2, cap);
    cbar.resize(6, cap), cbar_next.resize(6, cap), u.resize(2, cap), u_next.resize(2, cap);
    rhs.resize(6, cap), lambda.resize(6, cap), y_state.resize(6, cap);
    working.state.reserve(2 * static_cast<std::size_t>(cap));
    schur.reserve(cap);
    solution.resize(cap);
  }

  Vector2 world_zmp(int k, const Vector6& c) const {  // R_k zbar
    const double cs = rot(0, k - 1), sn = rot(1, k - 1);
    return {cs * c(0) - sn * c(3), sn * c(0) + cs * c(3)};
  }
  Vector6 world(int k, const Vector6& c) const {
    Vector6 x = c;
    const Vector2 z = world_zmp(k, c);
    x(0) = z.x(), x(3) = z.y();
    return x;
  }
  static int component(int axis) { return 3 * axis; }  // zbar_axis inside cbar

  void load(const Problem& p);
  double regularization_weight(const Weights& w) const {
    return settings.regularization * std::min({w.zmp, w.velocity, w.jerk});
  }
  void set_stage_weights(int k);
  void feasible_start(const Solution* guess);
  double solve_eqp();  // returns the relative dynamics defect left
  double dynamics_defect();
  void apply_correction();
  Vector6 lagrangian_gradient(const Matrix6X& l, int k) const;
  double multiplier(int k, int axis) const;
  SolveStatus run();
  void write_solution(const Problem& p);
};

void ActiveSetSolver::Workspace::load(const Problem& p) {
  n = p.size();
  const Weights& w = p.weights;
  w_zmp = w.zmp, w_jerk = w.jerk;
  const double w_acc = w.acceleration > 0.0 ? w.acceleration : regularization_weight(w);
  d_free << 1.0 / w.zmp, 1.0 / w.velocity, 1.0 / w_acc, 1.0 / w.zmp, 1.0 / w.velocity,
      1.0 / w_acc;
  x0 = p.initial.stacked();
  schur.set_size(n);
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double cs = std::cos(q.theta), sn = std::sin(q.theta);
    rot.col(k - 1) << cs, sn;
    lower.col(k - 1) = q.zmp_min;
    upper.col(k - 1) = q.zmp_max;
    ref.col(k - 1) << cs * q.zmp_ref.x() + sn * q.zmp_ref.y(),
        -sn * q.zmp_ref.x() + cs * q.zmp_ref.y();
    SchurStage& st = schur.stage(k - 1);
    st.dynamics = p.dynamics(k - 1);
    st.cos_theta = cs, st.sin_theta = sn;
    st.d_jerk.setConstant(1.0 / w.jerk);
  }
}

// D of cbar_k: zero for a fixed ZMP component (eq. 5.2).
void ActiveSetSolver::Workspace::set_stage_weights(int k) {
  Vector6& d = schur.stage(k - 1).d_state;
  d = d_free;
  for (int a = 0; a < 2; ++a)
    if (working.at(k, a) != BoundState::free) d(component(a)) = 0.0;
}

// A feasible point (paper Sec. V-A, eq. 4.1): choose the ZMP of every sample inside its
// rectangle (on the bound for a fixed component) and solve the dynamics for the jerk.
void ActiveSetSolver::Workspace::feasible_start(const Solution* guess) {
  Vector6 x = x0;
  for (int k = 1; k <= n; ++k) {
    Vector2 zbar;
    for (int a = 0; a < 2; ++a) {
      const double lo = lower(a, k - 1), hi = upper(a, k - 1);
      double v;
      if (working.at(k, a) == BoundState::lower) v = lo;
      else if (working.at(k, a) == BoundState::upper) v = hi;
      else if (guess && k <= guess->size()) {
        const double cs = rot(0, k - 1), sn = rot(1, k - 1);
        const Vector2 z = guess->zmp(k);
        v = a == 0 ? cs * z.x() + sn * z.y() : -sn * z.x() + cs * z.y();
        v = std::min(std::max(v, lo), hi);
        if (!std::isfinite(v)) v = std::min(std::max(ref(a, k - 1), lo), hi);
      } else if (std::isfinite(lo) && std::isfinite(hi)) v = 0.5 * (lo + hi);
      else v = std::min(std::max(ref(a, k - 1), lo), hi);
      zbar(a) = v;
    }
    const Vector6 free_motion = schur.stage(k - 1).dynamics.step(x, Vector2::Zero());
    const SampleDynamics& d = schur.stage(k - 1).dynamics;
    const double cs = rot(0, k - 1), sn = rot(1, k - 1);
    const Vector2 z(cs * zbar.x() - sn * zbar.y(), sn * zbar.x() + cs * zbar.y());
    const Vector2 jerk((z.x() - free_motion(0)) / d.b1, (z.y() - free_motion(3)) / d.b1);
    x = d.step(x, jerk);
    u.col(k - 1) = jerk;
    cbar.col(k - 1) = x;
    cbar(0, k - 1) = zbar.x(), cbar(3, k - 1) = zbar.y();  // exactly on the chosen point
  }
}

// The equality-constrained QP on the free variables (eq. 5.2-5.3): with y the minimiser of
// the objective alone (fixed variables at their bounds), S lambda = E y - e and
// v = y - D E^T lambda. The result goes to cbar_next, u_next; lambda stays in lambda.
// Iterative refinement (eq. 5.9): the defect of the dynamics of v is r - S lambda, computed
// directly from the dynamics; lambda += S^-1 defect until it is at rounding level.
double ActiveSetSolver::Workspace::solve_eqp() {
  for (int k = 1; k <= n; ++k) {
    auto y = y_state.col(k - 1);
    y.setZero();
    for (int a = 0; a < 2; ++a) {
      const BoundState b = working.at(k, a);
      y(component(a)) = b == BoundState::lower   ? lower(a, k - 1)
                        : b == BoundState::upper ? upper(a, k - 1)
                                                 : ref(a, k - 1);
    }
  }
  // First pass: v = y (lambda = 0), so the defect is E y - e. Each pass applies the
  // correction -D E^T dlambda to v itself: recomputing v from the whole lambda would cancel
  // its large entries again and lose the digits the refinement gained.
  cbar_next.leftCols(n) = y_state.leftCols(n);
  u_next.leftCols(n).setZero();
  lambda.leftCols(n).setZero();
  double defect = 0.0, previous = INFINITY;
  for (int pass = 0;; ++pass) {
    defect = dynamics_defect();  // into rhs
    // Stop at the tolerance, when out of passes, or when a pass no longer halves it.
    if (pass > 0 && (!(defect > settings.refinement_tolerance) ||
                     pass > settings.refinement_steps || defect > 0.5 * previous))
      break;
    previous = defect;
    schur.solve(rhs.leftCols(n));
    lambda.leftCols(n) += rhs.leftCols(n);
    apply_correction();
  }
  return defect;
}

// rhs_k = A_{k-1} x_{k-1} + B_{k-1} u_{k-1} - x_k of (cbar_next, u_next), world frame;
// returns its largest entry relative to the magnitude of the terms of sample k, as
// compute_kkt_residuals measures it.
double ActiveSetSolver::Workspace::dynamics_defect() {
  Vector6 prev = x0;
  double largest = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Vector6 xk = world(k, cbar_next.col(k - 1));
    const SampleDynamics& d = schur.stage(k - 1).dynamics;
    double scale = 1.0;
    for (int a = 0; a < 2; ++a) {
      const int o = 3 * a;
      const double ua = u_next(a, k - 1);
      rhs.col(k - 1).segment<3>(o) = d.step(prev.segment<3>(o), ua) - xk.segment<3>(o);
      const Vector3 m = prev.segment<3>(o).cwiseAbs();  // |A| |x| + |B| |u|, row by row
      const double au = std::abs(ua);
      const double magnitude =
          std::max(m(0) + d.T * m(1) + std::abs(d.a13) * m(2) + std::abs(d.b1) * au,
                    std::max(m(1) + d.T * m(2) + d.b2 * au, m(2) + d.T * au));
      scale = std::max(scale, std::max(magnitude, xk.segment<3>(o).cwiseAbs().maxCoeff()));
    }
    largest = std::max(largest, rhs.col(k - 1).cwiseAbs().maxCoeff() / scale);
    prev = xk;
  }
  return largest;
}

// v -= D E^T dlambda, dlambda in rhs: E^T dlambda for cbar_k is
// Rbar_k^T (-dlambda_k + A_k^T dlambda_{k+1}), for u_{k-1} it is B_{k-1}^T dlambda_k (eq. 5.3).
void ActiveSetSolver::Workspace::apply_correction() {
  for (int k = 1; k <= n; ++k) {
    const Vector6 g = lagrangian_gradient(rhs, k);
    cbar_next.col(k - 1) -= schur.stage(k - 1).d_state.cwiseProduct(g);
    u_next.col(k - 1) -= (1.0 / w_jerk) * schur.stage(k - 1).dynamics.transposed_input(rhs.col(k - 1));
  }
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

// mu of a fixed ZMP component: the gradient of the Lagrangian in it, eq. (5.8).
double ActiveSetSolver::Workspace::multiplier(int k, int a) const {
  return w_zmp * (cbar(component(a), k - 1) - ref(a, k - 1)) + lagrangian_gradient(lambda, k)(component(a));
}

SolveStatus ActiveSetSolver::Workspace::run() {
  const bool exact = settings.mode == ActiveSetSettings::Mode::exact;
  int dirty = 0;  // first block row whose factor is out of date
  for (int k = 1; k <= n; ++k) set_stage_weights(k);
  for (int iter = 0; iter < settings.max_iterations; ++iter) {
    info.iterations = iter + 1;
    if (!schur.factor(dirty)) {
      info.message = "the Schur complement lost positive definiteness";
      return SolveStatus::numerical_failure;
    }
    dirty = n;
    const double defect = solve_eqp();
    if (!(defect <= settings.accuracy_tolerance)) {
      std::snprintf(message, sizeof message,
                    "the dynamics defect %.3g exceeds accuracy_tolerance after refinement: "
                    "the problem is too ill-conditioned (horizon too long for its pendulum?)",
                    defect);
      info.message = message;
      return SolveStatus::numerical_failure;
    }

    // Ratio test (Algorithm 1, step 2): the largest step that keeps the free bounds.
    double tau = 1.0;
    int block_k = 0, block_a = 0;
    BoundState block_side = BoundState::free;
    for (int k = 1; k <= n; ++k) {
      for (int a = 0; a < 2; ++a) {
        if (working.at(k, a) != BoundState::free) continue;
        const int c = component(a);
        const double v = cbar(c, k - 1), step = cbar_next(c, k - 1) - v;
        if (step > settings.step_tolerance && std::isfinite(upper(a, k - 1))) {
          const double t = (upper(a, k - 1) - v) / step;
          if (t < tau) tau = std::max(t, 0.0), block_k = k, block_a = a, block_side = BoundState::upper;
        } else if (step < -settings.step_tolerance && std::isfinite(lower(a, k - 1))) {
          const double t = (lower(a, k - 1) - v) / step;
          if (t < tau) tau = std::max(t, 0.0), block_k = k, block_a = a, block_side = BoundState::lower;
        }
      }
    }
    if (!std::isfinite(tau) || !cbar_next.leftCols(n).allFinite() ||
        !u_next.leftCols(n).allFinite()) {
      info.message = "a non-finite step";
      return SolveStatus::numerical_failure;
    }

    if (block_side != BoundState::free) {  // Algorithm 1, step 3: add the blocking bound
      cbar.leftCols(n) += tau * (cbar_next.leftCols(n) - cbar.leftCols(n));
      u.leftCols(n) += tau * (u_next.leftCols(n) - u.leftCols(n));
      const int c = component(block_a);
      cbar(c, block_k - 1) = block_side == BoundState::lower ? lower(block_a, block_k - 1)
                                                             : upper(block_a, block_k - 1);
      working.at(block_k, block_a) = block_side;
      set_stage_weights(block_k);
      dirty = block_k - 1;
      ++info.added;
      continue;
    }
    cbar.leftCols(n) = cbar_next.leftCols(n);
    u.leftCols(n) = u_next.leftCols(n);
    if (!exact) return SolveStatus::solved;  // the paper's variant stops here

    // The multiplier check that the paper skipped: drop the most wrong-signed bound.
    double worst = 0.0;
    int drop_k = 0, drop_a = 0;
    for (int k = 1; k <= n; ++k) {
      for (int a = 0; a < 2; ++a) {
        const BoundState b = working.at(k, a);
        if (b == BoundState::free) continue;
        const double mu = multiplier(k, a);
        // mu sums w (z - zref) and terms of lambda_k, lambda_{k+1} (eq. 5.8): its rounding
        // scales with their magnitudes, so the tolerance does too (eq. 6.2).
        double lambda_scale = lambda.col(k - 1).cwiseAbs().maxCoeff();
        if (k < n) lambda_scale = std::max(lambda_scale, lambda.col(k).cwiseAbs().maxCoeff());
        const double scale = std::max(
            {1.0, w_zmp * std::abs(cbar(component(a), k - 1) - ref(a, k - 1)), lambda_scale});
        // Lower bound: mu >= 0 required; upper: mu <= 0.
        const double wrong = (b == BoundState::lower ? -mu : mu) / scale;
        if (wrong > settings.multiplier_tolerance && wrong > worst) worst = wrong, drop_k = k, drop_a = a;
      }
    }
    if (drop_k == 0) return SolveStatus::solved;
    working.at(drop_k, drop_a) = BoundState::free;
    set_stage_weights(drop_k);
    dirty = drop_k - 1;
    ++info.removed;
  }
  info.message = "max_iterations reached; the solution is the last feasible iterate";
  return SolveStatus::iteration_limit;
}

void ActiveSetSolver::Workspace::write_solution(const Problem& p) {
  if (solution.size() != n) solution.resize(n);  // allocates only when N changes
  for (int k = 1; k <= n; ++k) {
    solution.state.col(k - 1) = world(k, cbar.col(k - 1));
    solution.jerk.col(k - 1) = u.col(k - 1);
    solution.dynamics_multiplier.col(k - 1) = lambda.col(k - 1);
    for (int a = 0; a < 2; ++a)
      solution.bound_multiplier(a, k - 1) =
          working.at(k, a) == BoundState::free ? 0.0 : multiplier(k, a);
  }
  info.objective = objective(p, solution);
  info.active_set_size = working.count();
}

ActiveSetSolver::ActiveSetSolver(int max_samples, ActiveSetSettings settings) {
  settings.validate();
  if (max_samples < 1) {
    throw std::invalid_argument("ActiveSetSolver: max_samples = " + std::to_string(max_samples) +
                                ": must be at least 1");
  }
  work_ = std::make_unique<Workspace>(max_samples, settings);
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
  const ProblemError error = check_problem(problem, limits);
  if (!error.ok) {
    std::snprintf(w.message, sizeof w.message, "%s%s", error.message,
                  problem.size() > w.capacity ? " (the solver's capacity)" : "");
    w.info.message = w.message;
    w.info.status = SolveStatus::invalid_problem;
    return w.info.status;
  }
  w.load(problem);
  // The working set: the guess where it names a finite bound, free elsewhere.
  w.working.reset(w.n);
  for (int k = 1; k <= std::min(w.n, guess.samples()); ++k) {
    for (int a = 0; a < 2; ++a) {
      const BoundState b = guess.at(k, a);
      const bool finite = b == BoundState::lower   ? std::isfinite(w.lower(a, k - 1))
                          : b == BoundState::upper ? std::isfinite(w.upper(a, k - 1))
                                                   : false;
      if (finite) w.working.at(k, a) = b;
    }
  }
  if (guess_solution && guess_solution->size() == 0) guess_solution = nullptr;
  w.feasible_start(guess_solution);
  w.info.status = w.run();
  w.write_solution(problem);  // the last feasible iterate, whatever the status
  if (w.settings.check_kkt && w.info.status == SolveStatus::solved) {
    Weights solved_weights = problem.weights;  // the regularised problem actually solved
    if (solved_weights.acceleration == 0.0)
      solved_weights.acceleration = w.regularization_weight(problem.weights);
    w.info.kkt = compute_kkt_residuals(problem, w.solution, solved_weights);
    const KktResiduals& r = w.info.kkt;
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
  }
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
