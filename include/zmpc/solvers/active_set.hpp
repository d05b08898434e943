#pragma once
// The exact primal active-set method on the sparse QP (paper Sec. V-D, Algorithm 1), with
// the multiplier check and constraint removal that make it exact, and hot start; with
// optional footstep variables (paper Sec. IV-C). docs/formulation.md, Sec. 4-7.

#include <memory>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc {

struct ActiveSetSettings {
  /// exact: remove constraints with wrong-signed multipliers until the KKT conditions hold.
  /// approximate: the paper's Algorithm 1, which only adds constraints and stops at the
  /// first full step.
  enum class Mode { exact, approximate };
  Mode mode = Mode::exact;
  int max_iterations = 1000;          ///< bound on EQP solves per QP (each adds or removes one)
  /// A multiplier counts as wrong-signed below -multiplier_tolerance times the magnitude of
  /// the terms it sums: max(1, w_zmp |zbar - zbar_ref|, |lambda_k|, |lambda_{k+1}|).
  double multiplier_tolerance = 1e-9;
  /// Step components smaller than this (absolute) never block.
  double step_tolerance = 1e-13;
  /// Iterative refinement of each equality-constrained solve (eq. 5.9): at most this many
  /// extra Schur solves, stopping once the dynamics defect is below refinement_tolerance
  /// (relative to the magnitude of its terms) or when a pass no longer halves it. The
  /// default is a tenth of accuracy_tolerance: on the paper's walk one solve leaves a median
  /// 2.2e-12 (at most 1.5e-11), so most EQPs need no extra pass (docs/formulation.md 5.3).
  int refinement_steps = 8;
  double refinement_tolerance = 1e-11;
  /// A solve whose dynamics defect stays above this after refinement ends with
  /// numerical_failure instead of returning an inaccurate point as solved.
  double accuracy_tolerance = 1e-10;
  /// After the last iteration the solver recomputes the KKT residuals from the problem
  /// (compute_kkt_residuals, O(N)); above this (max_relative) the status is
  /// numerical_failure. Not checked when check_kkt is false or in approximate mode
  /// (whose multipliers may have either sign by design: only stationarity is checked).
  /// The results are the same bits either way: with the check on, it also measures the
  /// final EQP's dynamics defect for the solver, and a solve whose final EQP needed refining
  /// is done again, up to 2 * max_iterations EQPs in all (rare; docs/formulation.md 5.3).
  bool check_kkt = true;
  /// Exact mode, no footstep variables: while the EQP solutions leave the bounds before a
  /// first iterate exists, each one adds its violation peaks to the working set, the
  /// farthest sample of every run of samples beyond the same bound (docs/formulation.md
  /// eq. 6.3), instead of one bound per iteration from a start point; the first such round
  /// also frees the guess's bounds whose multipliers at that EQP have the wrong sign, and
  /// those a peak on the sample before takes over (a bound that moved one sample earlier
  /// with the window, Sec. 6 step 2.3). The optimum is the same; a cold start on the
  /// paper's walk takes 2.1 iterations, not 5.1.
  bool guess_violation_peaks = true;
  double kkt_tolerance = 1e-9;
  /// When w_acceleration is 0 the Hessian is singular; as in Sec. V-C the solver then
  /// minimises f + (eps/2) sum |cddot_k|^2 with eps = regularization * min(w_zmp,
  /// w_velocity, w_jerk) (relative, so that it does not depend on the weights' scale).
  /// Smaller values make S worse conditioned (its entries span 1/eps): below about 1e-4
  /// the solve loses accuracy (numerical_failure); 1e-3 changes the paper's walks by
  /// well under a millimetre (see docs/formulation.md, Sec. 5.4).
  double regularization = 1e-3;

  static ActiveSetSettings exact() { return {}; }
  static ActiveSetSettings paper_approximate() {
    ActiveSetSettings s;
    s.mode = Mode::approximate;
    return s;
  }
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// The most footstep variables one active-set solver can take (its reduced system is a
/// fixed-size matrix of twice this size, eq. 7.7).
inline constexpr int kMaxActiveSetFootsteps = 8;

class ActiveSetSolver {
 public:
  /// All memory for problems of up to max_samples samples and max_footsteps footstep
  /// variables (at most kMaxActiveSetFootsteps) is allocated here.
  explicit ActiveSetSolver(int max_samples, ActiveSetSettings settings = {},
                           int max_footsteps = 4);
  ~ActiveSetSolver();
  ActiveSetSolver(ActiveSetSolver&&) noexcept;
  ActiveSetSolver& operator=(ActiveSetSolver&&) noexcept;

  /// Cold start from the feasible point of Sec. V-A with an empty working set.
  SolveStatus solve(const Problem& problem);
  /// Hot start: the working set `guess` (e.g. the previous one, shifted) and, optionally,
  /// a previous solution whose ZMP path seeds the free components of the starting point
  /// (column k-1 of guess_solution is used for sample k). Footstep states and shifts of
  /// the guess are used when their count equals the problem's.
  SolveStatus solve(const Problem& problem, const ActiveSet& guess,
                    const Solution* guess_solution = nullptr);

  const Solution& solution() const;
  const ActiveSet& active_set() const;
  const SolveInfo& info() const;
  const ActiveSetSettings& settings() const;
  int capacity() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> work_;
};

}  // namespace zmpc
