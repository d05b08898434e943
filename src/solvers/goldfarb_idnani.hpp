#pragma once
// A dense Goldfarb-Idnani dual active-set QP solver (Goldfarb & Idnani 1983, the method of
// QuadProg and QL), on Eigen (docs/dense.md, Sec. 3):
//
//   min 1/2 x^T H x + g^T x   s.t.   lower <= C x <= upper   (row by row)
//
// H is positive definite; each row has two sides (lower and upper, either may be infinite),
// handled as two constraints of which at most one is active. H = L L^T is factored once,
// J = L^-T Q and the triangular R with Q^T L^-1 N_A = [R; 0] (eq. D.11) are updated by Givens
// rotations when a constraint is added (D.14) or dropped (D.15).
//
// Private to the library (used by DenseSolver); memory is sized at construction and
// solve() allocates nothing.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace zmpc {

struct GoldfarbIdnaniSettings {
  int max_iterations = 10000;  ///< bound on steps (each adds or drops one constraint)
  /// A side counts as violated when its slack is below -tol * max(1, |bound|).
  double feasibility_tolerance = 1e-12;
  /// The new normal counts as linearly dependent on the active ones when the part of
  /// J^T n that is orthogonal to them is below this times |J^T n| (eq. D.12).
  double dependence_tolerance = 1e-12;
};

class GoldfarbIdnani {
 public:
  enum class Status : std::uint8_t {
    optimal,            ///< no side violated beyond the tolerance
    infeasible,         ///< a violated side cannot be satisfied (primal infeasible)
    iteration_limit,    ///< max_iterations steps without reaching the optimum
    numerical_failure,  ///< H not positive definite, bad sizes, or a non-finite number
  };
  /// Which side of a row is in the active set.
  enum class Side : std::int8_t { none = 0, lower = 1, upper = 2 };

  GoldfarbIdnani() = default;
  /// Allocates for up to max_variables variables and max_rows two-sided rows.
  GoldfarbIdnani(int max_variables, int max_rows);

  /// Solves the QP. hessian is n x n (only its lower triangle is read), constraints m x n,
  /// with n <= max_variables and m <= max_rows. Pass plain matrices or Maps: an argument
  /// that Eigen must copy to bind to Ref would allocate.
  Status solve(Eigen::Ref<const Eigen::MatrixXd> hessian,
               Eigen::Ref<const Eigen::VectorXd> gradient,
               Eigen::Ref<const Eigen::MatrixXd> constraints,
               Eigen::Ref<const Eigen::VectorXd> lower, Eigen::Ref<const Eigen::VectorXd> upper,
               const GoldfarbIdnaniSettings& settings = {});

  /// One step of iterative refinement of the last solve's KKT point for its active set
  /// (eq. D.19), from residuals computed elsewhere (more accurately than from H and C):
  /// rho = H x + g - C^T nu (n), and per row the distance of C_row x to the bound of its
  /// active side, C_row x - bound (m; read for active rows only). Multipliers whose sign
  /// flips are set to zero. Does nothing unless the last solve was optimal. Allocates
  /// nothing.
  void refine(Eigen::Ref<const Eigen::VectorXd> rho, Eigen::Ref<const Eigen::VectorXd> distance);

  int variables() const { return n_; }
  int rows() const { return m_; }
  /// The last iterate (the optimum when optimal).
  Eigen::Map<const Eigen::VectorXd> x() const { return {x_.data(), n_}; }
  /// One multiplier per row, of C^T nu = H x + g: positive when the lower side is active,
  /// negative when the upper one is, zero for inactive rows.
  Eigen::Map<const Eigen::VectorXd> row_multipliers() const { return {nu_.data(), m_}; }
  Side side(int row) const { return side_[static_cast<std::size_t>(row)]; }
  int active_count() const { return q_; }
  int iterations() const { return iterations_; }
  int added() const { return added_; }
  int dropped() const { return dropped_; }
  const char* message() const { return message_; }
  int max_variables() const { return max_n_; }
  int max_rows() const { return max_m_; }

 private:
  using Map = Eigen::Map<Eigen::MatrixXd>;
  using VMap = Eigen::Map<Eigen::VectorXd>;
  Map j_matrix() { return {j_.data(), n_, n_}; }
  Map r_matrix() { return {r_.data(), n_, n_}; }
  bool factor(Eigen::Ref<const Eigen::MatrixXd> hessian);
  void add_constraint();       // eq. (D.14), uses d_
  void drop_constraint(int k); // eq. (D.15)
  Status finish(Status s, const char* message);
  void fill_row_multipliers();

  int max_n_ = 0, max_m_ = 0;
  int n_ = 0, m_ = 0, q_ = 0;
  int iterations_ = 0, added_ = 0, dropped_ = 0;
  const char* message_ = "";
  bool refinable_ = false;
  std::vector<double> j_, r_;          // n x n each, column major with leading dimension n
  std::vector<double> x_, d_, z_, r_dir_, normal_, mult_, cx_, nu_;
  std::vector<int> active_;            // active constraint k: its row
  std::vector<Side> side_;             // per row
};

}  // namespace zmpc
