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

// One axis of a decoupled block row, in place (eq. 5.5-5.6): the 3x3 blocks at (o, o) of
// L_ii and L_{i+1,i}; p, v, a are the axis' entries of W_{i+1}, prev those of W_i.
bool BlockTridiagonalSchur::factor_axis(int i, int o, double p, double v, double a,
                                        const double* prev) {
  const SampleDynamics& d = stage(i).dynamics;
  const double du = stage(i).d_jerk(o / 3), T = d.T, a13 = d.a13;
  // S_ii = W_{i+1} + du B B^T + A W_i A^T (upper triangle).
  double m00 = p + du * d.b1 * d.b1, m01 = du * d.b1 * d.b2, m02 = du * d.b1 * T;
  double m11 = v + du * d.b2 * d.b2, m12 = du * d.b2 * T, m22 = a + du * T * T;
  if (i > 0) {
    const double pp = prev[0], pv = prev[1], pa = prev[2];
    m00 += pp + T * T * pv + a13 * a13 * pa, m01 += T * pv + a13 * T * pa, m02 += a13 * pa;
    m11 += pv + T * T * pa, m12 += T * pa, m22 += pa;
    const Matrix6& x = l_sub_[i - 1];  // minus L_{i,i-1} L_{i,i-1}^T
    const double x00 = x(o, o), x01 = x(o, o + 1), x02 = x(o, o + 2);
    const double x10 = x(o + 1, o), x11 = x(o + 1, o + 1), x12 = x(o + 1, o + 2);
    const double x20 = x(o + 2, o), x21 = x(o + 2, o + 1), x22 = x(o + 2, o + 2);
    m00 -= x00 * x00 + x01 * x01 + x02 * x02, m01 -= x00 * x10 + x01 * x11 + x02 * x12;
    m02 -= x00 * x20 + x01 * x21 + x02 * x22, m11 -= x10 * x10 + x11 * x11 + x12 * x12;
    m12 -= x10 * x20 + x11 * x21 + x12 * x22, m22 -= x20 * x20 + x21 * x21 + x22 * x22;
  }
  // Cholesky of the 3x3.
  if (!(m00 > 0.0)) return false;
  const double l00 = std::sqrt(m00), l10 = m01 / l00, l20 = m02 / l00;
  const double d11 = m11 - l10 * l10;
  if (!(d11 > 0.0)) return false;
  const double l11 = std::sqrt(d11), l21 = (m12 - l20 * l10) / l11;
  const double d22 = m22 - l20 * l20 - l21 * l21;
  if (!(d22 > 0.0) || !std::isfinite(d22)) return false;
  const double l22 = std::sqrt(d22);
  Matrix6& l = l_diag_[i];
  l(o, o) = l00, l(o + 1, o) = l10, l(o + 2, o) = l20;
  l(o + 1, o + 1) = l11, l(o + 2, o + 1) = l21, l(o + 2, o + 2) = l22;
  l(o, o + 1) = l(o, o + 2) = l(o + 1, o + 2) = 0.0;
  if (i + 1 < n_) {
    // L_{i+1,i} = S_{i+1,i} L_ii^-T with S_{i+1,i} = -A_{i+1} diag(p, v, a): rows of the
    // upper-triangular [p, T' v, a13' a; 0, v, T' a; 0, 0, a], negated.
    const SampleDynamics& dn = stage(i + 1).dynamics;
    const double rows[3][3] = {{-p, -dn.T * v, -dn.a13 * a}, {0.0, -v, -dn.T * a}, {0.0, 0.0, -a}};
    Matrix6& x = l_sub_[i];
    for (int r = 0; r < 3; ++r) {
      const double y0 = rows[r][0] / l00;
      const double y1 = (rows[r][1] - y0 * l10) / l11;
      const double y2 = (rows[r][2] - y0 * l20 - y1 * l21) / l22;
      x(o + r, o) = y0, x(o + r, o + 1) = y1, x(o + r, o + 2) = y2;
    }
  }
  return true;
}

bool BlockTridiagonalSchur::factor(int first) {
  if (first < 0) first = 0;
  for (int i = first; i < n_; ++i) {
    // Block rows up to i are x/y decoupled while no stage up to i couples them (eq. 5.4).
    const bool coupled_before = i > 0 && coupled_[i - 1];
    const RotatedWeights w = rotated(stage(i));
    coupled_[i] = coupled_before || w.zxy != 0.0;
    if (!coupled_[i]) {
      // The x-y blocks are exact zeros: written every time, since an earlier coupled
      // factorisation (of this or a longer problem) may have left entries there.
      l_diag_[i].block<3, 3>(0, 3).setZero(), l_diag_[i].block<3, 3>(3, 0).setZero();
      if (i + 1 < n_) l_sub_[i].block<3, 3>(0, 3).setZero(), l_sub_[i].block<3, 3>(3, 0).setZero();
      double prev_x[3] = {0, 0, 0}, prev_y[3] = {0, 0, 0};
      if (i > 0) {
        const RotatedWeights q = rotated(stage(i - 1));
        prev_x[0] = q.zx, prev_x[1] = q.vx, prev_x[2] = q.ax;
        prev_y[0] = q.zy, prev_y[1] = q.vy, prev_y[2] = q.ay;
      }
      if (!factor_axis(i, 0, w.zx, w.vx, w.ax, prev_x) ||
          !factor_axis(i, 3, w.zy, w.vy, w.ay, prev_y))
        return false;
      continue;
    }
    Matrix6 m = diagonal_block(i);
    if (i > 0) subtract_outer<6>(m, l_sub_[i - 1], 0);  // eq. (5.6)
    if (!cholesky<6>(m, 0)) return false;
    l_diag_[i] = m;
    if (i + 1 < n_) {  // L_{i+1,i} = S_{i+1,i} L_ii^-T
      Matrix6 x = subdiagonal_block(i);
      solve_right_transposed<6>(m, x, 0);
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
