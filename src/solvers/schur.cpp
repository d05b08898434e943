#include "zmpc/solvers/schur.hpp"

#include <cmath>

namespace zmpc {
namespace {

// W = Rbar D Rbar^T for one sample (eq. 5.4): the rotation mixes only the two ZMP entries.
struct RotatedWeights {
  double zx, zy, zxy;  // the 2x2 ZMP block [zx zxy; zxy zy]
  double vx, ax, vy, ay;
};

RotatedWeights rotated(const SchurStage& s) {
  const double c = s.cos_theta, sn = s.sin_theta, dx = s.d_state(0), dy = s.d_state(3);
  return {c * c * dx + sn * sn * dy, sn * sn * dx + c * c * dy, c * sn * (dx - dy),
          s.d_state(1), s.d_state(2), s.d_state(4), s.d_state(5)};
}

// Adds A diag(p, v, a) A^T of one axis to the 3x3 block at (o, o) of m (eq. 5.5).
void add_propagated(Matrix6& m, int o, const SampleDynamics& d, double p, double v, double a) {
  const double T = d.T, a13 = d.a13;
  m(o, o) += p + T * T * v + a13 * a13 * a;
  m(o, o + 1) += T * v + a13 * T * a;
  m(o, o + 2) += a13 * a;
  m(o + 1, o + 1) += v + T * T * a;
  m(o + 1, o + 2) += T * a;
  m(o + 2, o + 2) += a;
}

// Adds du B B^T of one axis.
void add_input(Matrix6& m, int o, const SampleDynamics& d, double du) {
  const double b[3] = {d.b1, d.b2, d.T};
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) m(o + r, o + c) += du * b[r] * b[c];
}

// In-place Cholesky of a symmetric 6x6 (upper triangle read, lower written).
bool cholesky6(Matrix6& m) {
  for (int j = 0; j < 6; ++j) {
    for (int i = j; i < 6; ++i) m(i, j) = m(j, i);  // mirror the column from the upper part
  }
  for (int j = 0; j < 6; ++j) {
    double d = m(j, j);
    for (int k = 0; k < j; ++k) d -= m(j, k) * m(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d);
    m(j, j) = l;
    for (int i = j + 1; i < 6; ++i) {
      double v = m(i, j);
      for (int k = 0; k < j; ++k) v -= m(i, k) * m(j, k);
      m(i, j) = v / l;
    }
    for (int i = 0; i < j; ++i) m(i, j) = 0.0;
  }
  return true;
}

}  // namespace

void BlockTridiagonalSchur::reserve(int max_blocks) {
  stages_.resize(static_cast<std::size_t>(max_blocks));
  l_diag_.resize(static_cast<std::size_t>(max_blocks));
  l_sub_.resize(static_cast<std::size_t>(max_blocks));
}

void BlockTridiagonalSchur::set_size(int n) { n_ = n; }

Matrix6 BlockTridiagonalSchur::diagonal_block(int i) const {
  // S_ii = W_{i+1} + B_i Du_i B_i^T + A_i W_i A_i^T, eq. (5.5); upper triangle only.
  Matrix6 m = Matrix6::Zero();
  const SchurStage& s = stage(i);
  const RotatedWeights w = rotated(s);
  m(0, 0) += w.zx, m(1, 1) += w.vx, m(2, 2) += w.ax;
  m(3, 3) += w.zy, m(4, 4) += w.vy, m(5, 5) += w.ay;
  m(0, 3) += w.zxy;
  add_input(m, 0, s.dynamics, s.d_jerk(0));
  add_input(m, 3, s.dynamics, s.d_jerk(1));
  if (i > 0) {
    const RotatedWeights p = rotated(stage(i - 1));
    add_propagated(m, 0, s.dynamics, p.zx, p.vx, p.ax);
    add_propagated(m, 3, s.dynamics, p.zy, p.vy, p.ay);
    m(0, 3) += p.zxy;  // A e1 = e1: the x-y coupling passes A unchanged
  }
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < r; ++c) m(r, c) = m(c, r);
  return m;
}

Matrix6 BlockTridiagonalSchur::subdiagonal_block(int i) const {
  // S_{i+1,i} = -A_{i+1} W_{i+1}, eq. (5.5).
  Matrix6 m = Matrix6::Zero();
  const SampleDynamics& d = stage(i + 1).dynamics;
  const RotatedWeights w = rotated(stage(i));
  const double p[2] = {w.zx, w.zy}, v[2] = {w.vx, w.vy}, a[2] = {w.ax, w.ay};
  for (int ax = 0; ax < 2; ++ax) {
    const int o = 3 * ax;
    m(o, o) = -p[ax], m(o, o + 1) = -d.T * v[ax], m(o, o + 2) = -d.a13 * a[ax];
    m(o + 1, o + 1) = -v[ax], m(o + 1, o + 2) = -d.T * a[ax];
    m(o + 2, o + 2) = -a[ax];
  }
  m(0, 3) = m(3, 0) = -w.zxy;
  return m;
}

bool BlockTridiagonalSchur::factor(int first) {
  for (int i = first < 0 ? 0 : first; i < n_; ++i) {
    Matrix6 m = diagonal_block(i);
    if (i > 0) m.noalias() -= l_sub_[i - 1] * l_sub_[i - 1].transpose();  // eq. (5.6)
    if (!cholesky6(m)) return false;
    l_diag_[i] = m;
    if (i + 1 < n_) {
      // L_{i+1,i} = S_{i+1,i} L_ii^{-T}: solve L_ii X^T = S_{i+1,i}^T.
      Matrix6 x = subdiagonal_block(i).transpose();
      l_diag_[i].triangularView<Eigen::Lower>().solveInPlace(x);
      l_sub_[i] = x.transpose();
    }
  }
  return true;
}

void BlockTridiagonalSchur::solve(Eigen::Ref<Matrix6X> b) const {
  for (int i = 0; i < n_; ++i) {  // forward: L y = b
    if (i > 0) b.col(i).noalias() -= l_sub_[i - 1] * b.col(i - 1);
    l_diag_[i].triangularView<Eigen::Lower>().solveInPlace(b.col(i));
  }
  for (int i = n_ - 1; i >= 0; --i) {  // backward: L^T x = y
    if (i + 1 < n_) b.col(i).noalias() -= l_sub_[i].transpose() * b.col(i + 1);
    l_diag_[i].triangularView<Eigen::Lower>().transpose().solveInPlace(b.col(i));
  }
}

Eigen::MatrixXd BlockTridiagonalSchur::dense_matrix() const {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(6 * n_, 6 * n_);
  for (int i = 0; i < n_; ++i) {
    s.block<6, 6>(6 * i, 6 * i) = diagonal_block(i);
    if (i + 1 < n_) {
      s.block<6, 6>(6 * (i + 1), 6 * i) = subdiagonal_block(i);
      s.block<6, 6>(6 * i, 6 * (i + 1)) = subdiagonal_block(i).transpose();
    }
  }
  return s;
}

Eigen::MatrixXd BlockTridiagonalSchur::dense_factor() const {
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(6 * n_, 6 * n_);
  for (int i = 0; i < n_; ++i) {
    l.block<6, 6>(6 * i, 6 * i) = l_diag_[i];
    if (i + 1 < n_) l.block<6, 6>(6 * (i + 1), 6 * i) = l_sub_[i];
  }
  return l;
}

}  // namespace zmpc
