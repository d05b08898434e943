#pragma once
// The O(N) kernel of both sparse solvers: the Schur complement S = E D E^T of the rotated
// sparse QP (paper Sec. V-C; docs/formulation.md, eq. 5.5), block tridiagonal with 6x6 blocks,
// and its block Cholesky factorisation S = L L^T (eq. 5.6), which can be redone from any
// block row onwards after the weights of one sample change (eq. 5.7).
// Block rows where x and y are decoupled (eq. 5.4) are kept as S = K M K^T, the same
// factorisation with M_i = L_ii L_ii^T and K_{i+1,i} = L_{i+1,i} L_ii^-1, both axes at once
// (two-lane arithmetic): the solve then needs no divisions and one 3x3 product per row and pass
// on its critical path. Coupled rows use the same form with 6x6 blocks (eq. 5.12-5.15): M_i^-1
// as its LDL^T factors, K_{i+1,i} through the sparse S_{i+1,i}; no divisions in the solve.
//
// The factor is twisted (eq. 5.16-5.19, docs/formulation.md Sec. 5.7): block rows before a
// junction row J are factored forward from row 0 as above, rows after it backward from row
// N-1 (P_i = S_ii - R_i with R_{i-1} = S_{i-1,i} P_i^-1 S_{i,i-1}, decoupled), and row J takes
// both, M_J = S_JJ - Q_J - R_J. J is the row after the last stage that fixes a ZMP component
// or couples x and y: the coupled rows end there instead of at N-1, and the backward rows read
// free stages, which a walk's next QP repeats; N-1 (the forward factor) when no stage fixes or
// couples, or a backward pivot is ill-conditioned. J is a function of the stages alone, and so
// is every row's factor; a change at stage j refactors the rows between j and J.
//
// Block row i = 0..N-1 is the dynamics from sample i to i+1. Stage i holds what enters
// it: the dynamics of that interval, the rotation of sample i+1, and the diagonal D of the
// inverse Hessian for the variables of sample i+1 (cbar_{i+1}, 6 entries; 0 for a fixed
// variable) and for the jerk u_i (2 entries).

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "zmpc/model/lipm.hpp"

namespace zmpc {

using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct SchurStage {
  SampleDynamics dynamics;  ///< interval i -> i+1
  double cos_theta = 1.0;   ///< rotation of sample i+1
  double sin_theta = 0.0;
  Vector6 d_state = Vector6::Zero();  ///< D of cbar_{i+1}: (zbar_x, cd_x, cdd_x, zbar_y, ...)
  Vector2 d_jerk = Vector2::Zero();   ///< D of u_i
};

class BlockTridiagonalSchur {
 public:
  /// Allocates for up to max_blocks block rows.
  void reserve(int max_blocks);
  /// Sets N (<= the reserved size); does not allocate.
  void set_size(int n);
  int size() const { return n_; }
  SchurStage& stage(int i) { return stages_[static_cast<std::size_t>(i)]; }
  const SchurStage& stage(int i) const { return stages_[static_cast<std::size_t>(i)]; }

  /// Forms S and factors it; rows before `first` keep their forward factor, which is valid
  /// when no stage before `first` changed (eq. 5.7). A change of stage j's weights affects
  /// block rows j and j+1, so refactor from j. Returns false if S is not numerically
  /// positive definite.
  /// Rows whose inputs are the same bits as when they were last factored keep their factor:
  /// forward rows while every row before them does, backward rows while every row after
  /// them does (a row's factor is a function of its inputs and of its neighbour's factor
  /// alone). So a walk's next QP, whose first samples repeat the previous QP's stages and
  /// whose last ones are free, refactors only the rows between its first and last changed
  /// stages and the junction.
  bool factor(int first = 0);
  /// The same into a second factor kept apart, for stages that fix no ZMP component (the
  /// first EQP of a solve with no working set): that factor depends on T, h and the weights
  /// alone, so on a walk it repeats from one QP to the next and is kept whole while factor()
  /// keeps the one of the last working set. The next factor() call starts from the latter
  /// again. Stages that couple x and y (an interior point's weights) go to factor(0).
  bool factor_unconstrained();
  /// The number of block rows the last factor call kept (for tests and benchmarks).
  int kept_rows() const { return kept_rows_; }
  /// The junction row J of the factor in use (N - 1: the plain forward factor).
  int junction() const { return junction_[bank_]; }
  /// Solves S x = b in place, b holding one 6-vector per block row (6 x N).
  void solve(Eigen::Ref<Matrix6X> b) const;
  /// solve() for a b whose columns after the first are zero but for their ZMP rows 0 and 3
  /// (the first EQP pass of the active set, eq. 5.9): their other rows are not read, only
  /// written. The same bits as solve() with those rows +0.
  void solve_zmp_rows(Eigen::Ref<Matrix6X> b) const;

  /// Dense S and a factor F with F F^T = S, assembled from the blocks (tests only:
  /// allocates). F = T D^(1/2) with T the unit twisted factor and D^(1/2) the Cholesky
  /// factors of the pivots: the Cholesky factor L of S when the junction is row N - 1.
  Eigen::MatrixXd dense_matrix() const;
  Eigen::MatrixXd dense_factor() const;
  /// The blocks S_ii and S_{i+1,i} (eq. 5.5).
  Matrix6 diagonal_block(int i) const;
  Matrix6 subdiagonal_block(int i) const;

 private:
  template <bool kZmpRows>
  void solve_impl(Eigen::Ref<Matrix6X> b) const;
  using Pair = Eigen::Array2d;  ///< one entry of the x axis' 3x3 block and of the y axis'
  /// A decoupled block row of S = K M K^T (eq. 5.6 rewritten: M = blockdiag(M_i), the
  /// pivots M_i = L_ii L_ii^T; K unit block lower bidiagonal, K_{i+1,i} = S_{i+1,i} M_i^-1
  /// = L_{i+1,i} L_ii^-1). Each entry is a pair (x axis, y axis): both axes at once.
  struct DecoupledRow {
    Pair m_inv[6];   ///< M_i^-1, upper triangle row by row (00 01 02 11 12 22)
    Pair k[9];       ///< K_{i+1,i}, row major (only when i + 1 < N)
    Pair q_next[6];  ///< Q_{i+1} = K_{i+1,i} M_i K_{i+1,i}^T, upper triangle (i + 1 < N)
    Pair w[3];       ///< W_{i+1} = diag(zbar, cdot, cddot) of stage i's D
  };
  /// A coupled block row of S = K M K^T with 6x6 blocks (eq. 5.12): the dense pivot
  /// M_i = S_ii - Q_i = L diag(d) L^T (eq. 5.14) and the sparse G_{i+1} = -S_{i+1,i},
  /// K_{i+1,i} = -G_{i+1} M_i^-1 (eq. 5.13) from Y = G L^-T. Indices 0..5 = (zbar_x, cd_x,
  /// cdd_x, zbar_y, cd_y, cdd_y) of the world-frame multipliers.
  struct CoupledRow {
    /// L of M_i = L diag(d) L^T (unit lower) by pairs of rows (0 1, 2 3, 4 5): the nonzero
    /// pairs of its strictly lower columns 0..4, then of L^T's columns 5..1 (eq. 5.14-5.15).
    Pair ll[9], lt[9];
    Pair rd[3];         ///< 1 / d of M_i = L diag(d) L^T, by the same pairs
    /// K_{i+1,i} (i + 1 < N): kc[3 c + p] = rows 2p, 2p+1 of column c (for K z), and
    /// kr[3 r + p] = columns 2p, 2p+1 of row r (for K^T x).
    Pair kc[18], kr[18];
    double q_next[21];  ///< Q_{i+1} = G_{i+1} M_i^-1 G_{i+1}^T, upper triangle row by row
  };
  /// Forward row i into `row` (forward rows and the junction): M_i = S_ii - Q_i, less the
  /// backward rows' R_i (r_next: row i + 1's q_next) at the junction; with_next: K_{i+1,i}
  /// and Q_{i+1} too.
  bool factor_decoupled(int i, DecoupledRow& row, const Pair* r_next, bool with_next);
  bool factor_coupled(int i, CoupledRow& row, const Pair* r_next, bool with_next);
  /// Backward row i (decoupled): P_i^-1 in m_inv, G_{i-1,i} = S_{i-1,i} P_i^-1 in k and
  /// R_{i-1} in q_next (eq. 5.16-5.17); w unused. ill_conditioned: not stored (see
  /// kBackwardConditioning in schur.cpp).
  enum class BackwardRow { ok, not_positive, ill_conditioned };
  BackwardRow factor_backward(int i);
  /// factor(first) into bank 0 (any stages) or bank 1 (decoupled stages only).
  bool factor_bank(int bank, int first);
  /// The junction of the current stages (see the class comment).
  int choose_junction() const;
  /// Q_i of block row i - 1 and R_i of block row i + 1 as full 6x6 blocks (tests only).
  Matrix6 q_block(int i) const;
  Matrix6 r_block(int i) const;
  /// The decoupled rows of the factor in use (bank_).
  DecoupledRow* rows() { return banks_[bank_].data(); }
  const DecoupledRow* rows() const { return banks_[bank_].data(); }
  bool coupled(int i) const { return bank_ == 0 && coupled_[static_cast<std::size_t>(i)]; }
  int n_ = 0;
  /// First coupled block row of bank 0 (N if none): coupling, once there, stays (eq. 5.4).
  int first_coupled_ = 0;
  std::vector<SchurStage, Eigen::aligned_allocator<SchurStage>> stages_;
  /// Two factors: bank 0 of factor(), bank 1 of factor_unconstrained() (decoupled rows only);
  /// bank_ is the one solve() uses.
  int bank_ = 0;
  std::vector<DecoupledRow, Eigen::aligned_allocator<DecoupledRow>> banks_[2];
  std::vector<CoupledRow, Eigen::aligned_allocator<CoupledRow>> coupled_rows_;
  /// Whether block row i of bank 0 (and so every later one) couples x and y; 0 rows are
  /// factored as two 3x3 problems, one per axis (eq. 5.4).
  std::vector<char> coupled_;
  /// Per bank: rows 0..factored_rows_-1 hold the factor of the stages saved for them here
  /// (row i < factored_rows_ - 1 read the T and a13 of saved stage i + 1 as well).
  std::vector<SchurStage, Eigen::aligned_allocator<SchurStage>> inputs_[2];
  int factored_rows_[2] = {0, 0};
  int kept_rows_ = 0;
  /// Per bank, the backward rows: row i (bottom_from_ <= i < bottom_n_) holds the factor of
  /// the stages i - 1..N - 1 saved in bottom_inputs_ for a size N = bottom_n_.
  std::vector<DecoupledRow, Eigen::aligned_allocator<DecoupledRow>> bottoms_[2];
  std::vector<SchurStage, Eigen::aligned_allocator<SchurStage>> bottom_inputs_[2];
  int bottom_from_[2] = {0, 0}, bottom_n_[2] = {0, 0};
  /// Per bank, the junction row: its index (-1: none valid) and its pivot.
  int junction_[2] = {-1, -1};
  bool junction_coupled_[2] = {false, false};
  DecoupledRow junction_rows_[2];
  CoupledRow junction_coupled_rows_[2];
  SchurStage junction_inputs_[2];
};

}  // namespace zmpc
