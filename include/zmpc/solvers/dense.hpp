#pragma once
// The dense ("standard", condensed) formulation of the walking QP and a dense
// Goldfarb-Idnani dual active-set solver: the baseline of the paper (Sec. II and VI), and an
// independent reference for the sparse solvers. docs/dense.md.
//
// The states are eliminated through the dynamics; the 2N jerks are the variables, ordered
// axis by axis, u = (u^x_0 .. u^x_{N-1}, u^y_0 .. u^y_{N-1}) (eq. D.1). The QP is
//   min 1/2 u^T H u + g^T u + constant   s.t.  lower <= C u <= upper          (eq. D.10)
// with H dense 2N x 2N (eq. D.5-D.6) and row 2(k-1)+a of C the component a of
// R(theta_k)^T z_k (eq. D.9). Forming is O(N^2); the solve is O(N^3) (Cholesky of H and
// J = L^-T once, O(N^2) per active-set change).
//
// Footstep variables (paper Sec. IV-C; docs/formulation.md Sec. 7, eq. 7.1-7.4), the
// "general constraints" choice of the paper: the variables become v = (u, s) with
// s = (s_0, ..., s_{m-1}) after the jerks (index 2N + 2i + a for axis a of s_i),     (D.20)
// shift_k = P_k s, P_k = sum_i a_ki [0 .. R(theta_i) .. 0] (2 x 2m). Then
//   H_us = -w_zmp sum_k G_k^T P_k  (G_k: the 2 x 2N rows of z_k, zeta_k per axis),    (D.21)
//   H_ss = w_zmp sum_k P_k^T P_k + diag(mu_i),  g_s = -w_zmp sum_k P_k^T (zf_k - zref_k),
//                                                                                    (D.22)
// the constant unchanged; the rows of sample k gain the columns -R(theta_k)^T P_k, and the
// 2m rows 2N + 2i + a are the shift bounds shift_min_i <= s_i <= shift_max_i          (D.23)
// (simple rows of C). Their multipliers are Solution::footstep_multiplier (the signs of
// bound_multiplier), and H, C are (2N + 2m) square.                                  (D.24)

#include <memory>

#include <Eigen/Core>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc {

struct DenseSettings {
  int max_iterations = 10000;  ///< bound on Goldfarb-Idnani steps (each adds or drops one)
  /// A bound counts as violated when C u leaves it by more than this * max(1, |bound|).
  double feasibility_tolerance = 1e-12;
  /// Relative size below which a new constraint normal counts as linearly dependent on
  /// the active ones (eq. D.12); never happens on walking QPs, whose C is invertible.
  double dependence_tolerance = 1e-12;
  /// Steps of iterative refinement of the final KKT point for its active set (eq. D.19),
  /// with the residuals recomputed by the state recursion (eq. D.17) instead of from H and
  /// C; O(N^2) each. 0 returns the plain Goldfarb-Idnani result.
  int refinement_steps = 2;
  /// After the solve the KKT residuals of the result are recomputed from the problem
  /// (compute_kkt_residuals); above kkt_tolerance (max_relative) the status is
  /// numerical_failure instead of solved: on long, fast-diverging previews the condensed
  /// matrices lose every digit (docs/dense.md) and Goldfarb-Idnani may still end "optimal".
  bool check_kkt = true;
  double kkt_tolerance = 1e-6;

  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// Per-phase wall times of the last solve() (SolveInfo::solve_time_us is their sum, the
/// whole call). w_acceleration = 0 needs no regularisation here: the jerk term makes H
/// positive definite.
struct DenseInfo {
  double form_time_us = 0.0;     ///< condensing: H, g, constant, C and bounds (eq. D.4-D.9)
  double qp_time_us = 0.0;       ///< Goldfarb-Idnani, the Cholesky of H included (Sec. 3)
  double recover_time_us = 0.0;  ///< states, multipliers (D.16-17), refinement (D.19), objective
};

class DenseSolver {
 public:
  using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd>;
  using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;
  /// The footstep capacity when none is given (a walking preview holds a few footsteps).
  static constexpr int kDefaultFootsteps = 8;
  /// The largest preview it takes: its matrices need about 4 (2 N)^2 doubles, 490 MiB at
  /// N = 2000 (docs/robustness.md); the sparse solvers take up to ProblemLimits::max_samples.
  static constexpr int kMaxSamples = 2000;

  /// All memory for problems of up to max_samples samples and max_footsteps footstep
  /// variables is allocated here (about 4 (2 max_samples + 2 max_footsteps)^2 doubles).
  /// Throws std::invalid_argument for max_samples outside [1, kMaxSamples], max_footsteps
  /// < 0 (or above the ProblemLimits maximum) or bad settings. A problem with more footstep
  /// variables than max_footsteps is invalid_problem.
  explicit DenseSolver(int max_samples, DenseSettings settings = {},
                       int max_footsteps = kDefaultFootsteps);
  ~DenseSolver();
  DenseSolver(DenseSolver&&) noexcept;
  DenseSolver& operator=(DenseSolver&&) noexcept;

  /// Forms the condensed QP and solves it. Allocates nothing, except that the Solution is
  /// resized when N differs from the previous solve's.
  SolveStatus solve(const Problem& problem);
  /// Forms the condensed QP only (for tests and timing); returns solved or invalid_problem.
  SolveStatus form(const Problem& problem);

  /// All fields filled: jerk, state (recomputed by the dynamics from u), bound multipliers
  /// (eq. D.16), dynamics multipliers (eq. D.17), footstep shifts and their multipliers.
  const Solution& solution() const;
  /// The rows active at the returned point (footstep_state: the shift bounds).
  const ActiveSet& active_set() const;
  const SolveInfo& info() const;
  const DenseInfo& dense_info() const;
  const DenseSettings& settings() const;
  int capacity() const;
  int footstep_capacity() const;

  /// The condensed QP of the last form() or solve() (sizes 2N + 2m), eq. (D.10), (D.20).
  ConstMatrixMap hessian() const;
  ConstVectorMap gradient() const;
  double constant() const;
  ConstMatrixMap constraint_matrix() const;
  ConstVectorMap constraint_lower() const;
  ConstVectorMap constraint_upper() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> work_;
};

}  // namespace zmpc
