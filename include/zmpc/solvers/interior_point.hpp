#pragma once
// Interior-point solvers of the sparse QP (paper Sec. V-C; docs/interior_point.md): the
// paper's log-barrier method (eq. 12-13) and a primal-dual Mehrotra predictor-corrector
// method, both taking every Newton step through the block-tridiagonal Schur complement
// S = E G^-1 E^T (eq. IP.8) factored by BlockTridiagonalSchur. Only the 2N ZMP components
// are bounded; an infinite bound simply has no barrier term. Optional footstep variables
// (paper Sec. IV-C; docs/formulation.md Sec. 7) border the Newton system: one extra Schur
// solve per shift component with the same factor, then a small dense system (eq. IP.21-26).

#include <memory>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc {

struct InteriorPointSettings {
  /// primal_dual: Mehrotra predictor-corrector on the KKT conditions with bound multipliers
  /// (docs/interior_point.md, Sec. 3), the default: 4.5-6.5x fewer Newton steps, 4-5x faster.
  /// barrier: the paper's method, Newton steps on f + kappa phi with kappa decreased
  /// geometrically and a backtracking line search (Sec. 4).
  enum class Method { primal_dual, barrier };
  Method method = Method::primal_dual;
  /// Bound on Newton steps per QP: every Schur factorisation counts, including the start's
  /// multiplier estimate (cold start) and the barrier's kappa_0 step.
  int max_iterations = 200;

  /// Termination: every relative residual as compute_kkt_residuals measures it (eq. IP.12):
  /// stationarity, dynamics, complementarity. The final check (kkt_tolerance) is looser so
  /// that the frame in which the solver measures (rotated) cannot make it fail.
  double stationarity_tolerance = 1e-10;
  double dynamics_tolerance = 1e-10;
  double complementarity_tolerance = 1e-10;
  /// [m]: how far the ZMP may be from the point its slacks name, or outside its bounds.
  double bound_tolerance = 1e-10;

  /// Iterative refinement of each Newton step (eq. IP.13): at most this many extra Schur
  /// solves while the step misses the linearised dynamics by more than a tenth of
  /// dynamics_tolerance and each pass at least halves the miss.
  int refinement_steps = 4;

  /// Fraction of the distance to the boundary that a step may cover (eq. IP.10).
  double step_fraction = 0.99;

  /// Primal-dual: the floor of the starting multipliers, z >= c w_zmp s (so s z >= c w_zmp s^2)
  /// with c = initial_complementarity, added to the estimated multipliers (eq. IP.14).
  double initial_complementarity = 1.0;

  /// Barrier: kappa_0 = barrier_initial * (f(start) - f(minimiser without bounds)) / m, the
  /// duality-gap rule of ref. [11] (eq. IP.19), decreased by barrier_decrease after each
  /// centring; a centring stops once the relative stationarity and dynamics residuals of the
  /// barrier problem are below centering_tolerance.
  double barrier_initial = 1.0;
  double barrier_decrease = 0.01;
  double centering_tolerance = 0.1;
  /// > 0: stop once centred (to the stationarity and dynamics tolerances) at the first
  /// kappa <= barrier_final: the solution of the barrier problem (12), not of the QP. The
  /// final check then skips complementarity (which is about kappa by construction).
  double barrier_final = 0.0;
  /// Armijo constant and backtracking factor of the line search on f + kappa phi.
  double armijo = 1e-4;
  double backtracking = 0.5;
  int max_backtracking = 60;

  /// Warm start: the guessed ZMP path is moved at least this fraction of the rectangle's
  /// width away from its bounds (eq. IP.16); the multiplier floor (primal-dual) and kappa_0
  /// (barrier) are multiplied by warm_start_complementarity.
  double warm_start_margin = 0.001;
  double warm_start_complementarity = 0.001;

  /// After the last iteration the KKT residuals are recomputed from the problem
  /// (compute_kkt_residuals); above kkt_tolerance (max_relative) the status is
  /// numerical_failure.
  bool check_kkt = true;
  double kkt_tolerance = 1e-9;
  /// When w_acceleration is 0, as ActiveSetSettings::regularization: the solver minimises
  /// f + (eps/2) sum |cddot_k|^2 with eps = regularization * min(w_zmp, w_velocity, w_jerk).
  double regularization = 1e-3;

  /// The defaults: primal-dual, KKT to 1e-9 relative.
  static InteriorPointSettings tight() { return {}; }
  /// Primal-dual to 1e-6 relative (fewer Newton steps).
  static InteriorPointSettings fast() {
    InteriorPointSettings s;
    s.stationarity_tolerance = s.dynamics_tolerance = s.complementarity_tolerance = 1e-7;
    s.bound_tolerance = 1e-7;
    s.kkt_tolerance = 1e-6;
    return s;
  }
  /// The paper's log-barrier method, to the tight tolerances.
  static InteriorPointSettings paper_barrier() {
    InteriorPointSettings s;
    s.method = Method::barrier;
    return s;
  }
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// The most footstep variables one interior-point solver can take (its reduced system on
/// the shifts is a fixed-size matrix of twice this size, eq. IP.24).
inline constexpr int kMaxInteriorPointFootsteps = 8;

class InteriorPointSolver {
 public:
  /// All memory for problems of up to max_samples samples and max_footsteps footstep
  /// variables (at most kMaxInteriorPointFootsteps) is allocated here.
  explicit InteriorPointSolver(int max_samples, InteriorPointSettings settings = {},
                               int max_footsteps = 4);
  ~InteriorPointSolver();
  InteriorPointSolver(InteriorPointSolver&&) noexcept;
  InteriorPointSolver& operator=(InteriorPointSolver&&) noexcept;

  /// Cold start from the strictly feasible point of Sec. V-A (ZMP at the rectangle centres),
  /// or, when the unstable pendulum drives that point's states beyond 1e6 times the data's
  /// scale (long previews), from the equality-constrained minimiser with its violated ZMP
  /// components fixed inside (eq. IP.27).
  SolveStatus solve(const Problem& problem);
  /// Warm start from a guess, column k-1 used for sample k (e.g. the previous control
  /// step's solution shifted by one sample): its ZMP path, moved into the interior by
  /// warm_start_margin, seeds the Sec. V-A recursion; its dynamics multipliers seed lambda
  /// and its bound multipliers z (the barrier method uses lambda and a smaller kappa_0).
  /// Columns beyond the guess's size, and non-finite entries, start at the rectangle centre
  /// and with zero multipliers; so do guessed ZMP points and shifts beyond
  /// ProblemLimits::max_abs_coordinate. A guessed multiplier too large to carry information
  /// (eps |v| above every gradient term at the start) makes the multipliers start as cold
  /// (estimated, eq. IP.14); a warm start that misses the dynamics or the bounds is
  /// replaced by the cold start. A guess never voids the iteration_limit promise (the
  /// returned point meets the dynamics and the bounds). With footstep variables, the
  /// guess's shifts and their multipliers are used when its footstep count equals the
  /// problem's (else the shifts start at 0, the planned footsteps).
  /// An empty guess (size 0) is a cold start. Measured on closed-loop walks: primal-dual
  /// 60% fewer Newton steps, barrier 25% fewer.
  SolveStatus solve(const Problem& problem, const Solution& guess);

  /// All fields: state, jerk, dynamics multipliers lambda, bound multipliers
  /// mu = mu_lower - mu_upper (solution.hpp), footstep shifts s_i and their multipliers
  /// nu_i (the sign convention of mu). After iteration_limit or numerical_failure: the
  /// iterate with the smallest residual (it satisfies the bounds strictly and, both
  /// methods starting feasible with refined steps, normally the dynamics to rounding).
  const Solution& solution() const;
  /// The bounds whose barrier curvature z/s exceeds w_zmp at the returned point (eq. IP.17):
  /// the interior point's guess of the active set, e.g. to hot-start ActiveSetSolver; the
  /// shift bounds likewise (y / t > mu_i + w_zmp sum_k a_ki^2, eq. IP.26), a zero-width
  /// shift range by the sign of nu.
  const ActiveSet& active_set() const;
  /// iterations = Newton steps; added/removed unused.
  const SolveInfo& info() const;
  /// The last barrier parameter (barrier method) or average complementarity (primal-dual).
  double final_barrier() const;
  const InteriorPointSettings& settings() const;
  int capacity() const;
  int footstep_capacity() const;

 private:
  struct Workspace;
  SolveStatus solve_impl(const Problem& problem, const Solution* guess);
  std::unique_ptr<Workspace> work_;
};

}  // namespace zmpc
