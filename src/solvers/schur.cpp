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

// Small dense kernels on the S x S sub-block at offset o of 6x6 blocks: S = 3 for one axis
// when x and y are decoupled, S = 6 when the rotation couples them (eq. 5.4).

// In-place Cholesky of the symmetric sub-block (upper triangle read, lower written).
template <int S>
bool cholesky(Matrix6& m, int o) {
  for (int j = 0; j < S; ++j) {
    double d = m(o + j, o + j);
    for (int k = 0; k < j; ++k) d -= m(o + j, o + k) * m(o + j, o + k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double l = std::sqrt(d), inv = 1.0 / l;
    m(o + j, o + j) = l;
    for (int i = j + 1; i < S; ++i) {
      double v = m(o + j, o + i);  // the upper triangle holds S_ij
      for (int k = 0; k < j; ++k) v -= m(o + i, o + k) * m(o + j, o + k);
      m(o + i, o + j) = v * inv;
    }
  }
  for (int j = 0; j < S; ++j)
    for (int i = 0; i < j; ++i) m(o + i, o + j) = 0.0;
  return true;
}

// x := X L^-T for the sub-block rows and columns at o (solve X L^T = B row by row).
template <int S>
void solve_right_transposed(const Matrix6& l, Matrix6& x, int o) {
  for (int r = 0; r < S; ++r) {
    for (int j = 0; j < S; ++j) {
      double v = x(o + r, o + j);
      for (int k = 0; k < j; ++k) v -= x(o + r, o + k) * l(o + j, o + k);
      x(o + r, o + j) = v / l(o + j, o + j);
    }
  }
}

// m -= X X^T on the sub-block (upper triangle only).
template <int S>
void subtract_outer(Matrix6& m, const Matrix6& x, int o) {
  for (int r = 0; r < S; ++r)
    for (int c = r; c < S; ++c) {
      double v = 0.0;
      for (int k = 0; k < S; ++k) v += x(o + r, o + k) * x(o + c, o + k);
      m(o + r, o + c) -= v;
    }
}

template <int S>
void forward(const Matrix6& l, double* b, int o) {  // b := L^-1 b
  for (int i = 0; i < S; ++i) {
    double v = b[o + i];
    for (int k = 0; k < i; ++k) v -= l(o + i, o + k) * b[o + k];
    b[o + i] = v / l(o + i, o + i);
  }
}

template <int S>
void backward(const Matrix6& l, double* b, int o) {  // b := L^-T b
  for (int i = S - 1; i >= 0; --i) {
    double v = b[o + i];
    for (int k = i + 1; k < S; ++k) v -= l(o + k, o + i) * b[o + k];
    b[o + i] = v / l(o + i, o + i);
  }
}

template <int S>
void multiply_subtract(const Matrix6& a, const double* x, double* b, int o) {  // b -= A x
  for (int i = 0; i < S; ++i) {
    double v = 0.0;
    for (int k = 0; k < S; ++k) v += a(o + i, o + k) * x[o + k];
    b[o + i] -= v;
  }
}

template <int S>
void multiply_transposed_subtract(const Matrix6& a, const double* x, double* b, int o) {
  for (int i = 0; i < S; ++i) {  // b -= A^T x
    double v = 0.0;
    for (int k = 0; k < S; ++k) v += a(o + k, o + i) * x[o + k];
    b[o + i] -= v;
  }
}

}  // namespace

void BlockTridiagonalSchur::reserve(int max_blocks) {
  stages_.resize(static_cast<std::size_t>(max_blocks));
  l_diag_.resize(static_cast<std::size_t>(max_blocks));
  l_sub_.resize(static_cast<std::size_t>(max_blocks));
  coupled_.assign(static_cast<std::size_t>(max_blocks), 0);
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
  if (first < 0) first = 0;
  for (int i = first; i < n_; ++i) {
    // Block rows up to i are x/y decoupled while no stage up to i couples them (eq. 5.4).
    const bool coupled_before = i > 0 && coupled_[i - 1];
    const RotatedWeights w = rotated(stage(i));
    coupled_[i] = coupled_before || w.zxy != 0.0;
    Matrix6 m = diagonal_block(i);
    bool ok;
    if (!coupled_[i]) {
      if (i > 0) subtract_outer<3>(m, l_sub_[i - 1], 0), subtract_outer<3>(m, l_sub_[i - 1], 3);
      ok = cholesky<3>(m, 0) && cholesky<3>(m, 3);
      m(0, 3) = m(3, 0) = 0.0;  // no coupling: exact zeros, not rounding
    } else {
      if (i > 0) subtract_outer<6>(m, l_sub_[i - 1], 0);  // eq. (5.6)
      ok = cholesky<6>(m, 0);
    }
    if (!ok) return false;
    l_diag_[i] = m;
    if (i + 1 < n_) {  // L_{i+1,i} = S_{i+1,i} L_ii^-T
      Matrix6 x = subdiagonal_block(i);
      if (!coupled_[i]) solve_right_transposed<3>(m, x, 0), solve_right_transposed<3>(m, x, 3);
      else solve_right_transposed<6>(m, x, 0);
      l_sub_[i] = x;
    }
  }
  return true;
}

void BlockTridiagonalSchur::solve(Eigen::Ref<Matrix6X> b) const {
  for (int i = 0; i < n_; ++i) {  // forward: L y = b
    double* bi = b.col(i).data();
    if (coupled_[i]) {
      if (i > 0) multiply_subtract<6>(l_sub_[i - 1], b.col(i - 1).data(), bi, 0);
      forward<6>(l_diag_[i], bi, 0);
    } else {
      if (i > 0) {
        multiply_subtract<3>(l_sub_[i - 1], b.col(i - 1).data(), bi, 0);
        multiply_subtract<3>(l_sub_[i - 1], b.col(i - 1).data(), bi, 3);
      }
      forward<3>(l_diag_[i], bi, 0), forward<3>(l_diag_[i], bi, 3);
    }
  }
  for (int i = n_ - 1; i >= 0; --i) {  // backward: L^T x = y
    double* bi = b.col(i).data();
    if (coupled_[i]) {
      if (i + 1 < n_) multiply_transposed_subtract<6>(l_sub_[i], b.col(i + 1).data(), bi, 0);
      backward<6>(l_diag_[i], bi, 0);
    } else {
      if (i + 1 < n_) {
        multiply_transposed_subtract<3>(l_sub_[i], b.col(i + 1).data(), bi, 0);
        multiply_transposed_subtract<3>(l_sub_[i], b.col(i + 1).data(), bi, 3);
      }
      backward<3>(l_diag_[i], bi, 0), backward<3>(l_diag_[i], bi, 3);
    }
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
