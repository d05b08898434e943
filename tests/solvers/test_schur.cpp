// The block-tridiagonal Schur complement and its factorisation, block by block against dense
// Eigen: S against E D E^T assembled from the dynamics, the twisted factor F against Eigen's
// LLT of S in the factor's elimination order (rows before the junction forward, the others
// backward, the junction last: the Cholesky factor of S itself when the junction is the
// last row), and the partial refactorisation after one sample's weights change.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "zmpc/solvers/schur.hpp"

namespace zmpc {
namespace {

Matrix6 rotation6(double c, double s) {
  Matrix6 r = Matrix6::Identity();
  r(0, 0) = c, r(0, 3) = -s, r(3, 0) = s, r(3, 3) = c;
  return r;
}

// E of eq. (3.5) with columns [cbar_1 .. cbar_N, u_0 .. u_{N-1}], and D on the same columns.
void dense_e_d(const BlockTridiagonalSchur& s, Eigen::MatrixXd& e, Eigen::VectorXd& d) {
  const int n = s.size();
  e = Eigen::MatrixXd::Zero(6 * n, 8 * n);
  d = Eigen::VectorXd::Zero(8 * n);
  for (int i = 0; i < n; ++i) {
    const SchurStage& st = s.stage(i);
    e.block<6, 6>(6 * i, 6 * i) = -rotation6(st.cos_theta, st.sin_theta);
    if (i > 0) {
      const SchurStage& prev = s.stage(i - 1);
      e.block<6, 6>(6 * i, 6 * (i - 1)) =
          st.dynamics.A6() * rotation6(prev.cos_theta, prev.sin_theta);
    }
    e.block<6, 2>(6 * i, 6 * n + 2 * i) = st.dynamics.B6();
    d.segment<6>(6 * i) = st.d_state;
    d.segment<2>(6 * n + 2 * i) = st.d_jerk;
  }
}

void randomise(BlockTridiagonalSchur& s, int n, std::mt19937_64& rng, double fixed_probability) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  s.reserve(n);
  s.set_size(n);
  double h = 0.05 + 0.05 * u(rng);
  for (int i = 0; i < n; ++i) {
    const double h_next = 0.02 + 0.08 * u(rng), T = 0.005 + 0.1 * u(rng);
    SchurStage& st = s.stage(i);
    st.dynamics = SampleDynamics::make(T, h, h_next);
    h = h_next;
    const double theta = 6.3 * u(rng);
    st.cos_theta = std::cos(theta), st.sin_theta = std::sin(theta);
    const double wz = 1.0 / (100 + 5000 * u(rng)), wv = 1.0 / (10 + 300 * u(rng));
    const double wa = 1.0 / (0.01 + u(rng));
    st.d_state << wz, wv, wa, wz, wv, wa;
    if (u(rng) < fixed_probability) st.d_state(0) = 0.0;
    if (u(rng) < fixed_probability) st.d_state(3) = 0.0;
    // Interior-point-like weights: the two ZMP entries differ.
    if (u(rng) < 0.3) st.d_state(3) *= 0.1 + u(rng);
    st.d_jerk.setConstant(1.0 / (0.2 + 5 * u(rng)));
  }
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// The twisted factor of S for junction J by a dense LLT (eq. 5.19): block rows eliminated
// in the order 0..J-1, N-1..J+1, J, F = P^T L P with P S P^T = L L^T; L of S when J = N - 1.
Eigen::MatrixXd twisted_reference(const Eigen::MatrixXd& dense, int n, int junction) {
  std::vector<int> order;
  for (int i = 0; i < junction; ++i) order.push_back(i);
  for (int i = n - 1; i > junction; --i) order.push_back(i);
  order.push_back(junction);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int k = 0; k < n; ++k)
    p.block<6, 6>(6 * k, 6 * order[static_cast<std::size_t>(k)]).setIdentity();
  const Eigen::LLT<Eigen::MatrixXd> llt(p * dense * p.transpose());
  EXPECT_EQ(llt.info(), Eigen::Success);
  const Eigen::MatrixXd l = llt.matrixL();
  return p.transpose() * l * p;
}
Eigen::MatrixXd twisted_reference(const BlockTridiagonalSchur& s) {
  return twisted_reference(s.dense_matrix(), s.size(), s.junction());
}

class SchurSweep : public ::testing::TestWithParam<int> {};

TEST_P(SchurSweep, BlocksMatchDenseSchurComplement) {
  const int n = GetParam();
  std::mt19937_64 rng(1000 + n);
  BlockTridiagonalSchur s;
  randomise(s, n, rng, 0.4);
  Eigen::MatrixXd e;
  Eigen::VectorXd d;
  dense_e_d(s, e, d);
  const Eigen::MatrixXd dense = e * d.asDiagonal() * e.transpose();
  EXPECT_LT(relative_error(s.dense_matrix(), dense), 1e-13);
}

TEST_P(SchurSweep, FactorMatchesEigenLlt) {
  const int n = GetParam();
  std::mt19937_64 rng(2000 + n);
  BlockTridiagonalSchur s;
  randomise(s, n, rng, 0.4);
  ASSERT_TRUE(s.factor());
  const Eigen::MatrixXd dense = s.dense_matrix();
  const Eigen::LLT<Eigen::MatrixXd> llt(dense);
  ASSERT_EQ(llt.info(), Eigen::Success);
  EXPECT_LT(relative_error(s.dense_factor(), twisted_reference(s)), 1e-9);
  const Eigen::MatrixXd l = s.dense_factor();
  EXPECT_LT(relative_error(l * l.transpose(), dense), 1e-13);

  // Solve against a random right-hand side: the residual of S x = b.
  Matrix6X b = Matrix6X::Random(6, n);
  Matrix6X x = b;
  s.solve(x);
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), 6 * n), bv(b.data(), 6 * n);
  EXPECT_LT((dense * xv - bv).norm() / bv.norm(), 1e-9);
}

// solve_zmp_rows reads only rows 0 and 3 of the columns after the first: with NaN in their
// other rows it gives the bits of solve() with +0 there, on decoupled and coupled rows and
// either side of the junction.
TEST_P(SchurSweep, ZmpRowsSolveReadsOnlyTheZmpRows) {
  const int n = GetParam();
  std::mt19937_64 rng(2500 + n);
  BlockTridiagonalSchur s;
  randomise(s, n, rng, 0.4);
  ASSERT_TRUE(s.factor());
  Matrix6X b = Matrix6X::Random(6, n), poisoned = b;
  for (int i = 1; i < n; ++i)
    for (const int r : {1, 2, 4, 5}) b(r, i) = 0.0, poisoned(r, i) = std::nan("");
  s.solve(b);
  s.solve_zmp_rows(poisoned);
  EXPECT_TRUE(poisoned.allFinite());
  EXPECT_EQ(std::memcmp(b.data(), poisoned.data(), sizeof(double) * b.size()), 0);
}

// Adding a bound (fixing a ZMP component: a rank-one downdate of S) and removing one
// (a rank-one update) change stage j only; refactoring from block j must equal a fresh
// dense factorisation of the new S.
TEST_P(SchurSweep, PartialRefactorAfterUpdateAndDowndate) {
  const int n = GetParam();
  std::mt19937_64 rng(3000 + n);
  std::uniform_int_distribution<int> pick(0, n - 1);
  BlockTridiagonalSchur s;
  randomise(s, n, rng, 0.3);
  ASSERT_TRUE(s.factor());
  for (int change = 0; change < 6; ++change) {
    const int j = pick(rng);
    const int c = change % 2 == 0 ? 0 : 3;
    Vector6& d = s.stage(j).d_state;
    d(c) = d(c) == 0.0 ? 1.0 / 2000.0 : 0.0;  // toggle: free <-> fixed
    ASSERT_TRUE(s.factor(j));
    EXPECT_LT(relative_error(s.dense_factor(), twisted_reference(s)), 1e-9)
        << "change " << change << " at " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(N, SchurSweep, ::testing::Values(1, 2, 3, 10, 75, 200));

// One object reused across sizes and between coupled and decoupled rows (as a solver reuses
// its kernel from one QP to the next) gives the factor of a fresh dense LLT every time.
TEST(Schur, ReuseAcrossSizesAndCoupling) {
  std::mt19937_64 rng(9);
  BlockTridiagonalSchur s;
  s.reserve(12);
  // Coupled, then shorter and decoupled (its last row keeps the old L_{i+1,i}), then longer.
  const std::pair<int, bool> sequence[] = {{12, true}, {4, false}, {12, false}, {12, true},
                                           {4, false}, {7, true}, {12, false}};
  for (const auto& [n, rotated] : sequence) {
    BlockTridiagonalSchur fresh;
    randomise(fresh, n, rng, 0.4);
    if (!rotated) {  // decoupled: theta = 0 everywhere
      for (int i = 0; i < n; ++i) fresh.stage(i).cos_theta = 1.0, fresh.stage(i).sin_theta = 0.0;
    }
    s.set_size(n);
    for (int i = 0; i < n; ++i) s.stage(i) = fresh.stage(i);
    ASSERT_TRUE(s.factor());
    EXPECT_LT(relative_error(s.dense_factor(), twisted_reference(s)), 1e-9) << "n " << n;
    Matrix6X b = Matrix6X::Random(6, n), x = b;
    s.solve(x);
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), 6 * n), bv(b.data(), 6 * n);
    EXPECT_LT((s.dense_matrix() * xv - bv).norm() / bv.norm(), 1e-9) << "n " << n;
  }
}

// factor() keeps the rows whose inputs repeat, as a walk's next QP repeats the first stages
// of the previous one: at least the forward rows up to the first changed one (stage j's
// weights or rotation: rows 0..j-1; its T and h, which row j - 1 reads through K_{j,j-1}:
// rows 0..j-2; a new size: all), as far as the old and the new junction J both allow; the
// factor and a solve are the bits of a fresh one (the backward rows: DoesNotKeepARowThatFailed
// and KeepsTheBackwardRowsAfterTheLastChange).
TEST(Schur, KeepsTheRowsWhoseInputsRepeat) {
  constexpr int kCap = 40;
  std::mt19937_64 rng(77);
  std::uniform_int_distribution<int> pick(0, kCap - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BlockTridiagonalSchur s;
  randomise(s, kCap, rng, 0.3);
  ASSERT_TRUE(s.factor());
  EXPECT_EQ(s.kept_rows(), 0);
  ASSERT_TRUE(s.factor());
  EXPECT_EQ(s.kept_rows(), kCap) << "nothing changed";
  int n = kCap;
  for (int change = 0; change < 40; ++change) {
    const int j = std::min(pick(rng), n - 1);
    const int junction_before = s.junction();
    SchurStage& st = s.stage(j);
    int forward = j;  // the forward rows kept, before the junctions' limit
    switch (change % 5) {
      case 0:  // toggle the x ZMP: fixed <-> free
        st.d_state(0) = st.d_state(0) == 0.0 ? 1.0 / 2000.0 : 0.0;
        break;
      case 1: {  // rotate the support
        const double theta = 6.3 * u(rng);
        st.cos_theta = std::cos(theta), st.sin_theta = std::sin(theta);
        break;
      }
      case 2:  // the jerk weight
        st.d_jerk *= 1.5;
        break;
      case 3:  // a new sample length: row j - 1 reads it
        st.dynamics = SampleDynamics::make(st.dynamics.T * 1.1, 0.05, 0.06);
        forward = -1;  // below
        break;
      default:  // a new size, the stages kept: every forward row has its K_{i+1,i}
        n = 1 + pick(rng);
        s.set_size(n);
        forward = n;
        break;
    }
    ASSERT_TRUE(s.factor());
    const std::string what = "change " + std::to_string(change) + " at " + std::to_string(j);
    const int limit = std::min(junction_before, s.junction());
    if (forward < 0) forward = j <= limit ? std::max(j - 1, 0) : limit;
    forward = std::min(forward, limit);
    EXPECT_GE(s.kept_rows(), forward) << what;
    EXPECT_LE(s.kept_rows(), n) << what;
    BlockTridiagonalSchur fresh;
    fresh.reserve(n);
    fresh.set_size(n);
    for (int i = 0; i < n; ++i) fresh.stage(i) = s.stage(i);
    ASSERT_TRUE(fresh.factor());
    EXPECT_EQ(s.junction(), fresh.junction()) << what << ": the junction is the stages'";
    Matrix6X b(6, n);
    for (int i = 0; i < b.size(); ++i) b.data()[i] = u(rng) - 0.5;
    Matrix6X x = b, x_fresh = b;
    s.solve(x);
    fresh.solve(x_fresh);
    EXPECT_TRUE(x == x_fresh) << what << ": the kept rows give other bits";
    EXPECT_TRUE(s.dense_factor() == fresh.dense_factor()) << what;
  }
}

// A row whose factor failed is not kept: the next factor() redoes it. Forward rows (theta = 0:
// the junction is the last row), and backward ones after a junction at row 3.
TEST(Schur, DoesNotKeepARowThatFailed) {
  for (const bool twisted : {false, true}) {
    std::mt19937_64 rng(78);
    BlockTridiagonalSchur s;
    randomise(s, 10, rng, 0.0);
    for (int i = 0; i < 10; ++i) {
      SchurStage& st = s.stage(i);
      st.dynamics = SampleDynamics::make(0.02, 0.08, 0.08);  // walking stages
      st.d_state << 1 / 2000.0, 1 / 150.0, 1 / 0.02, 1 / 2000.0, 1 / 150.0, 1 / 0.02;
      st.cos_theta = 1.0, st.sin_theta = 0.0;
    }
    if (twisted) {  // stage 2 couples x and y: the junction is row 3
      s.stage(2).cos_theta = std::cos(0.3), s.stage(2).sin_theta = std::sin(0.3);
      s.stage(2).d_state(0) = 0.0;
    }
    ASSERT_TRUE(s.factor());
    ASSERT_EQ(s.junction(), twisted ? 3 : 9);
    const Vector6 weights = s.stage(6).d_state;
    s.stage(6).d_state.setConstant(-1.0);  // S no longer positive definite at rows 6, 7
    ASSERT_FALSE(s.factor());
    // Forward: rows 0..5 kept, row 6 failed. Backward: rows 8, 9 kept; row 7 reads stage 6.
    EXPECT_EQ(s.kept_rows(), twisted ? 2 : 6);
    s.stage(6).d_state = weights;  // back to the inputs of the first factor
    ASSERT_TRUE(s.factor());
    // Forward: rows 0..5 (row 6 is redone). Backward: the rows factored before the failing
    // one and rows 0..2 before the junction (rows 4..7 are redone, and the junction).
    EXPECT_EQ(s.kept_rows(), twisted ? 5 : 6);
    BlockTridiagonalSchur fresh;
    fresh.reserve(10);
    fresh.set_size(10);
    for (int i = 0; i < 10; ++i) fresh.stage(i) = s.stage(i);
    ASSERT_TRUE(fresh.factor());
    EXPECT_TRUE(s.dense_factor() == fresh.dense_factor()) << twisted;
  }
}

// Walking stages whose only fixed ZMP component is at stage 2, then also at stage 8, on a
// rotated support (x and y coupled there) or not: the junction is the row after the last
// one, and a change keeps the forward rows before it and the backward rows from two after it.
void expect_backward_rows_kept(bool rotated) {
  constexpr int kN = 20;
  BlockTridiagonalSchur s;
  s.reserve(kN);
  s.set_size(kN);
  for (int i = 0; i < kN; ++i) {
    SchurStage& st = s.stage(i);
    st.dynamics = SampleDynamics::make(0.02, 0.08, 0.08);
    st.d_state << 1 / 2000.0, 1 / 150.0, 1 / 0.02, 1 / 2000.0, 1 / 150.0, 1 / 0.02;
    st.d_jerk.setConstant(1.0);
  }
  const auto fix = [&s, rotated](int i) {
    if (rotated) s.stage(i).cos_theta = std::cos(0.3), s.stage(i).sin_theta = std::sin(0.3);
    s.stage(i).d_state(0) = 0.0;
  };
  const auto expect_fresh_bits = [&s, rotated](std::string what) {
    if (rotated) what += " (rotated)";
    BlockTridiagonalSchur fresh;
    fresh.reserve(kN);
    fresh.set_size(kN);
    for (int i = 0; i < kN; ++i) fresh.stage(i) = s.stage(i);
    ASSERT_TRUE(fresh.factor());
    EXPECT_TRUE(s.dense_factor() == fresh.dense_factor()) << what;
    EXPECT_LT(relative_error(s.dense_factor(), twisted_reference(s)), 1e-9) << what;
    Matrix6X b = Matrix6X::Random(6, kN), x = b;
    s.solve(x);
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), 6 * kN), bv(b.data(), 6 * kN);
    const Eigen::MatrixXd dense = s.dense_matrix();
    const Eigen::VectorXd x_ref = dense.llt().solve(bv);
    EXPECT_LT((dense * xv - bv).norm() / bv.norm(),
              std::max(1e-9, 2.0 * (dense * x_ref - bv).norm() / bv.norm())) << what;
  };
  fix(2);
  ASSERT_TRUE(s.factor());
  ASSERT_EQ(s.junction(), 3);
  s.stage(10).d_jerk *= 1.5;  // rows 10 and 11 read stage 10
  ASSERT_TRUE(s.factor(10));
  EXPECT_EQ(s.junction(), 3);
  EXPECT_EQ(s.kept_rows(), 3 + 8) << "rows 0..2 and 12..19";
  expect_fresh_bits("a change after the junction");
  fix(8);
  ASSERT_TRUE(s.factor(8));
  EXPECT_EQ(s.junction(), 9);
  EXPECT_EQ(s.kept_rows(), 3 + 10) << "rows 0..2 and 10..19 (3..8 had no forward factor)";
  expect_fresh_bits("the junction moved");
}
TEST(Schur, KeepsTheBackwardRowsAfterTheLastChange) {
  expect_backward_rows_kept(true);
  expect_backward_rows_kept(false);
}

// Backward rows are taken only where their pivots are well conditioned: on stages whose
// minors cancel (short pendulum, long and uneven samples) the factor stays the forward one,
// however early the last coupling stage.
TEST(Schur, IllConditionedBackwardRowsLeaveTheForwardFactor) {
  constexpr int kN = 30;
  std::mt19937_64 rng(80);
  BlockTridiagonalSchur s;
  randomise(s, kN, rng, 0.0);
  for (int i = 0; i < kN; ++i) s.stage(i).cos_theta = 1.0, s.stage(i).sin_theta = 0.0;
  s.stage(2).cos_theta = std::cos(0.3), s.stage(2).sin_theta = std::sin(0.3);
  s.stage(2).d_state(0) = 0.0;  // the only coupling stage
  ASSERT_TRUE(s.factor());
  EXPECT_EQ(s.junction(), kN - 1);
  const Eigen::MatrixXd dense = s.dense_matrix();
  const Eigen::LLT<Eigen::MatrixXd> llt(dense);
  const Eigen::MatrixXd l_ref = llt.matrixL();
  EXPECT_LT(relative_error(s.dense_factor(), l_ref), 1e-9);
  // The same stages with walking sample lengths and heights take the backward rows.
  for (int i = 0; i < kN; ++i) s.stage(i).dynamics = SampleDynamics::make(0.02, 0.08, 0.08);
  ASSERT_TRUE(s.factor());
  EXPECT_EQ(s.junction(), 3);
}

// The unconstrained factor (every ZMP free: decoupled rows whatever the rotation) is kept
// apart from factor()'s: the next solve's first EQP finds it whole, and factor() after it
// checks its own rows from the first one, so rows made for other stages are never used.
TEST(Schur, KeepsTheUnconstrainedFactorApart) {
  constexpr int kN = 30;
  std::mt19937_64 rng(79);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const auto expect_fresh_bits = [&](const BlockTridiagonalSchur& s, const std::string& what) {
    BlockTridiagonalSchur fresh;
    fresh.reserve(kN);
    fresh.set_size(s.size());
    for (int i = 0; i < s.size(); ++i) fresh.stage(i) = s.stage(i);
    ASSERT_TRUE(fresh.factor());
    Matrix6X b(6, s.size());
    for (int i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
    Matrix6X x = b, x_fresh = b;
    s.solve(x);
    fresh.solve(x_fresh);
    EXPECT_TRUE(x == x_fresh) << what;
    EXPECT_TRUE(s.dense_factor() == fresh.dense_factor()) << what;
  };
  BlockTridiagonalSchur s;
  randomise(s, kN, rng, 0.4);  // fixed components, coupled rows
  ASSERT_TRUE(s.factor());
  const auto free_all = [&s] {
    for (int i = 0; i < kN; ++i) s.stage(i).d_state(3) = s.stage(i).d_state(0) = 1.0 / 2000.0;
  };
  free_all();
  ASSERT_TRUE(s.factor_unconstrained());
  EXPECT_EQ(s.kept_rows(), 0);
  expect_fresh_bits(s, "unconstrained");
  ASSERT_TRUE(s.factor_unconstrained());
  EXPECT_EQ(s.kept_rows(), kN) << "the same stages again";
  expect_fresh_bits(s, "unconstrained, kept");
  // Fix a ZMP component late: factor() must not keep its rows made for the first stages.
  s.stage(kN - 3).d_state(0) = 0.0;
  ASSERT_TRUE(s.factor(kN - 3));
  EXPECT_EQ(s.kept_rows(), 0) << "bank 0 holds the factor of the first, other stages";
  expect_fresh_bits(s, "a bound after the unconstrained factor");
  // The next QP: the unconstrained factor is still whole, and factor() keeps its own rows.
  s.stage(kN - 3).d_state(0) = 1.0 / 2000.0;
  ASSERT_TRUE(s.factor_unconstrained());
  EXPECT_EQ(s.kept_rows(), kN);
  expect_fresh_bits(s, "unconstrained after factor()");
  s.stage(kN - 3).d_state(0) = 0.0;
  ASSERT_TRUE(s.factor(kN - 3));
  EXPECT_EQ(s.kept_rows(), kN) << "factor()'s bank holds these very stages";
  expect_fresh_bits(s, "the bound again");
  // Stages that couple x and y go to factor()'s bank.
  s.stage(5).d_state(3) = 1.0 / 500.0;
  s.stage(5).cos_theta = std::cos(0.3), s.stage(5).sin_theta = std::sin(0.3);
  ASSERT_TRUE(s.factor_unconstrained());
  expect_fresh_bits(s, "coupled stages");
  ASSERT_TRUE(s.factor(0));
  EXPECT_EQ(s.kept_rows(), kN) << "the coupled factor was made in factor()'s bank";
}

// Checks of one factorisation against dense Eigen: S = E D E^T, L against a fresh LLT,
// L L^T = S and the residual of a solve.
void expect_matches_dense(const BlockTridiagonalSchur& s, std::mt19937_64& rng,
                          const std::string& what) {
  const int n = s.size();
  Eigen::MatrixXd e;
  Eigen::VectorXd d;
  dense_e_d(s, e, d);
  const Eigen::MatrixXd dense = s.dense_matrix();
  EXPECT_LT(relative_error(dense, e * d.asDiagonal() * e.transpose()), 1e-13) << what;
  const Eigen::LLT<Eigen::MatrixXd> llt(dense);
  ASSERT_EQ(llt.info(), Eigen::Success) << what;
  const Eigen::MatrixXd l = s.dense_factor();
  EXPECT_LT(relative_error(l, twisted_reference(s)), 1e-9) << what;
  EXPECT_LT(relative_error(l * l.transpose(), dense), 1e-13) << what;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6X b(6, n);
  for (int i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
  Matrix6X x = b;
  s.solve(x);
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), 6 * n), bv(b.data(), 6 * n);
  const Eigen::VectorXd x_ref = llt.solve(bv);
  // The residual within 1e-9, or (S of walking weights, e.g. SchurCoupled: Eigen's own LLT
  // leaves 1.08e-9 at N = 75) within twice that of the dense LLT on the same right-hand side.
  const double ref_residual = (dense * x_ref - bv).norm() / bv.norm();
  EXPECT_LT((dense * xv - bv).norm() / bv.norm(), std::max(1e-9, 2.0 * ref_residual))
      << what << ", LLT's own: " << ref_residual;
  EXPECT_LT((xv - x_ref).norm() / x_ref.norm(), 1e-9) << what;
}

// x and y decoupled everywhere (eq. 5.4): each sample either has both ZMP components free or
// both fixed (then W = D whatever the angle), or theta = 0 and any pattern.
void make_decoupled(BlockTridiagonalSchur& s, std::mt19937_64& rng, bool zero_angles) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < s.size(); ++i) {
    SchurStage& st = s.stage(i);
    if (zero_angles) {
      st.cos_theta = 1.0, st.sin_theta = 0.0;
    } else {
      st.d_state(3) = st.d_state(0) = u(rng) < 0.3 ? 0.0 : st.d_state(1) * 0.1;
    }
  }
}

class SchurDecoupled : public ::testing::TestWithParam<int> {};

// The x/y-decoupled rows (both axes factored at once): with rotations but symmetric x/y
// weights, and without rotations but one component fixed here and there.
TEST_P(SchurDecoupled, MatchesDense) {
  const int n = GetParam();
  for (const bool zero_angles : {false, true}) {
    std::mt19937_64 rng(4000 + n + (zero_angles ? 1 : 0));
    BlockTridiagonalSchur s;
    randomise(s, n, rng, 0.3);
    make_decoupled(s, rng, zero_angles);
    ASSERT_TRUE(s.factor());
    const std::string what = zero_angles ? "theta = 0" : "x/y symmetric";
    expect_matches_dense(s, rng, what);
    // No x-y entries anywhere in L.
    const Eigen::MatrixXd l = s.dense_factor();
    for (int i = 0; i < n; ++i)
      for (int j = std::max(0, i - 1); j <= i; ++j) {
        EXPECT_EQ((l.block<3, 3>(6 * i, 6 * j + 3).norm()), 0.0) << what;
        EXPECT_EQ((l.block<3, 3>(6 * i + 3, 6 * j).norm()), 0.0) << what;
      }
  }
}

// Every sample's x and y weights equal (no bound fixed) but one: fixing one ZMP component of
// sample k (theta = 0) leaves the rows decoupled but makes x and y differ from row k - 1 on.
TEST_P(SchurDecoupled, OneBoundFixedInSymmetricWalk) {
  const int n = GetParam();
  std::mt19937_64 rng(5000 + n);
  for (int k = 1; k <= n; k += std::max(1, n / 7)) {
    for (const int c : {0, 3}) {
      BlockTridiagonalSchur s;
      s.reserve(n);
      s.set_size(n);
      for (int i = 0; i < n; ++i) {
        SchurStage& st = s.stage(i);
        st.dynamics = SampleDynamics::make(0.02, 0.8 / kGravity, 0.8 / kGravity);
        st.d_state << 1 / 2000.0, 1 / 150.0, 1 / 0.02, 1 / 2000.0, 1 / 150.0, 1 / 0.02;
        st.d_jerk.setConstant(1.0);
      }
      ASSERT_TRUE(s.factor());
      s.stage(k - 1).d_state(c) = 0.0;  // sample k lives in stage k - 1
      ASSERT_TRUE(s.factor(k - 1));
      expect_matches_dense(s, rng, "sample " + std::to_string(k) + " component " +
                                       std::to_string(c));
    }
  }
}

// Decoupled rows followed by coupled ones: one bound fixed at a rotated sample couples x and
// y from its block row on. The boundary moves by partial refactorisations both ways.
TEST_P(SchurDecoupled, CouplingFromOneRowOn) {
  const int n = GetParam();
  std::mt19937_64 rng(6000 + n);
  std::uniform_int_distribution<int> pick(0, n - 1);
  BlockTridiagonalSchur s;
  randomise(s, n, rng, 0.3);
  make_decoupled(s, rng, false);
  ASSERT_TRUE(s.factor());
  for (int change = 0; change < 8; ++change) {
    const int j = pick(rng);
    Vector6& d = s.stage(j).d_state;
    // Alternately couple row j (x free, y fixed) and decouple it again (both free).
    if (d(0) == d(3)) d(3) = 0.0, d(0) = 1.0 / 2000.0;
    else d(0) = d(3) = 1.0 / 2000.0;
    ASSERT_TRUE(s.factor(j));
    expect_matches_dense(s, rng, "change " + std::to_string(change) + " at " +
                                     std::to_string(j));
    if (change % 3 == 2) {  // and a full factorisation agrees
      const Eigen::MatrixXd partial = s.dense_factor();
      ASSERT_TRUE(s.factor());
      EXPECT_LT(relative_error(partial, s.dense_factor()), 1e-14);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(N, SchurDecoupled, ::testing::Values(1, 2, 3, 10, 75, 200));

// Coupled block rows (eq. 5.12-5.15): from block row `first` on, every sample has a rotated
// rectangle (theta away from multiples of pi/2) and x/y ZMP weights that differ: one component
// fixed on a random axis, or interior-point-like unequal weights. Rows before `first` are
// decoupled (theta = 0). Walking-like (paper) weights when `paper_weights`, else random ones.
void make_coupled(BlockTridiagonalSchur& s, int n, int first, std::mt19937_64& rng,
                  bool paper_weights) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  randomise(s, n, rng, 0.0);
  for (int i = 0; i < n; ++i) {
    SchurStage& st = s.stage(i);
    if (paper_weights) {
      st.d_state << 1 / 2000.0, 1 / 150.0, 1 / 0.02, 1 / 2000.0, 1 / 150.0, 1 / 0.02;
      st.d_jerk.setConstant(1.0);
    }
    if (i < first) {
      st.cos_theta = 1.0, st.sin_theta = 0.0;
      if (u(rng) < 0.3) st.d_state(u(rng) < 0.5 ? 0 : 3) = 0.0;
      continue;
    }
    const double theta = (0.05 + 1.47 * u(rng)) * (u(rng) < 0.5 ? 1.0 : -1.0) +
                         1.5707963267948966 * std::floor(4.0 * u(rng));
    st.cos_theta = std::cos(theta), st.sin_theta = std::sin(theta);
    const int axis = u(rng) < 0.5 ? 0 : 3;
    if (u(rng) < 0.8) st.d_state(axis) = 0.0;  // one component fixed
    else st.d_state(axis) *= 0.01 + 0.5 * u(rng);  // unequal (interior point)
  }
}

// Every block row from `first` on has x-y entries in L_ii (the coupled path ran), none before.
void expect_coupled_from(const BlockTridiagonalSchur& s, int first, const std::string& what) {
  const Eigen::MatrixXd l = s.dense_factor();
  for (int i = 0; i < s.size(); ++i) {
    const double xy = l.block<3, 3>(6 * i + 3, 6 * i).norm();
    if (i < first) EXPECT_EQ(xy, 0.0) << what << ", row " << i;
    else EXPECT_GT(xy, 0.0) << what << ", row " << i;
  }
}

class SchurCoupled : public ::testing::TestWithParam<int> {};

// Every kernel of the coupled rows (S_ii, Q, M^-1, K, the solve) against dense Eigen, with the
// coupling starting at row 0, 1, the middle and the last row (the first coupled row takes Q
// from a decoupled one), random and walking weights.
TEST_P(SchurCoupled, MatchesDense) {
  const int n = GetParam();
  for (const int first : {0, 1, n / 2, n - 1}) {
    if (first >= n) continue;
    for (const bool paper : {false, true}) {
      std::mt19937_64 rng(7000 + 10 * n + first + (paper ? 5 : 0));
      BlockTridiagonalSchur s;
      make_coupled(s, n, first, rng, paper);
      ASSERT_TRUE(s.factor());
      const std::string what = "first " + std::to_string(first) + (paper ? " paper" : "");
      expect_coupled_from(s, first, what);
      expect_matches_dense(s, rng, what);
    }
  }
}

// Partial refactorisation from any row of the coupled region, and from rows that move the
// boundary, equals a fresh full factorisation of the same stages: the factor and the solve.
TEST_P(SchurCoupled, PartialRefactorEqualsFresh) {
  const int n = GetParam();
  std::mt19937_64 rng(8000 + n);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BlockTridiagonalSchur s;
  make_coupled(s, n, n / 3, rng, false);
  ASSERT_TRUE(s.factor());
  for (int change = 0; change < 10; ++change) {
    const int j = pick(rng);
    SchurStage& st = s.stage(j);
    switch (change % 3) {
      case 0:  // toggle a component (an update or downdate), the rotation stays
        st.d_state(change % 2 == 0 ? 0 : 3) = st.d_state(change % 2 == 0 ? 0 : 3) == 0.0
                                                  ? 1.0 / 2000.0 : 0.0;
        break;
      case 1:  // decouple the row: x and y weights equal
        st.d_state(0) = st.d_state(3) = 1.0 / 1500.0;
        break;
      default:  // couple it: y fixed
        st.d_state(0) = 1.0 / 1500.0, st.d_state(3) = 0.0;
        break;
    }
    ASSERT_TRUE(s.factor(j));
    BlockTridiagonalSchur fresh;
    fresh.reserve(n);
    fresh.set_size(n);
    for (int i = 0; i < n; ++i) fresh.stage(i) = s.stage(i);
    ASSERT_TRUE(fresh.factor());
    const std::string what = "change " + std::to_string(change) + " at " + std::to_string(j);
    EXPECT_LT(relative_error(s.dense_factor(), fresh.dense_factor()), 1e-14) << what;
    Matrix6X b(6, n);
    for (int i = 0; i < b.size(); ++i) b.data()[i] = u(rng);
    Matrix6X x = b, x_fresh = b;
    s.solve(x);
    fresh.solve(x_fresh);
    EXPECT_LT(relative_error(x, x_fresh), 1e-14) << what;
    if (n <= 75 || change % 5 == 0) expect_matches_dense(s, rng, what);  // 1200^2 LLTs
  }
}

INSTANTIATE_TEST_SUITE_P(N, SchurCoupled, ::testing::Values(1, 2, 3, 10, 75, 200));

// A coupled row that is not positive definite (singular: an exact zero pivot; indefinite: a
// finite negative one, so nothing non-finite follows that could hide a missing check), or
// NaN/inf in a coupled stage, is reported.
TEST(Schur, CoupledReportsIndefiniteAndNonFinite) {
  for (const double bad : {-1.0, -2.0, std::nan(""), static_cast<double>(INFINITY)}) {
    std::mt19937_64 rng(10);
    BlockTridiagonalSchur s;
    make_coupled(s, 6, 0, rng, false);
    ASSERT_TRUE(s.factor());
    if (bad == -1.0) {  // row 3 loses its jerk and cbar columns: singular
      s.stage(2).d_state.setZero();
      s.stage(3).d_jerk.setZero();
      s.stage(3).d_state.setZero();
      s.stage(2).d_jerk.setZero();  // the rows stay coupled (from row 0 on)
    } else if (bad == -2.0) {  // du B B^T with du = -1e9 (|B|^2 >= T^2 >= 2.5e-5) dominates
      s.stage(3).d_jerk.setConstant(-1e9);
    } else {
      s.stage(3).d_state(4) = bad;
    }
    EXPECT_FALSE(s.factor(2)) << bad;
    EXPECT_FALSE(s.factor()) << bad;
  }
}

TEST(Schur, AllZmpFixedStaysPositiveDefinite) {
  // Even with every ZMP fixed, the jerk columns keep E_F full row rank (eq. 5.4).
  std::mt19937_64 rng(7);
  BlockTridiagonalSchur s;
  randomise(s, 50, rng, 1.0);
  EXPECT_TRUE(s.factor());
}

TEST(Schur, ReportsIndefinite) {
  std::mt19937_64 rng(8);
  BlockTridiagonalSchur s;
  randomise(s, 5, rng, 0.0);
  s.stage(2).d_state.setZero();
  s.stage(3).d_jerk.setZero();  // row 3 loses its jerk and cbar_3 columns
  s.stage(3).d_state.setZero();
  s.stage(2).d_jerk.setZero();
  EXPECT_FALSE(s.factor());
}

}  // namespace
}  // namespace zmpc
