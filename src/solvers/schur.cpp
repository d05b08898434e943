#include "zmpc/solvers/schur.hpp"

#include <cmath>

#include <Eigen/Cholesky>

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

// x := X L^-T, 6x6 (solve X L^T = B row by row), with the reciprocals of diag(L) given.
void solve_right_transposed(const Matrix6& l, const Vector6& inv, Matrix6& x) {
  for (int r = 0; r < 6; ++r) {
    for (int j = 0; j < 6; ++j) {
      double v = x(r, j);
      for (int k = 0; k < j; ++k) v -= x(r, k) * l(j, k);
      x(r, j) = v * inv(j);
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

// b := L^-1 b and b := L^-T b on a 6-vector, with the reciprocals of diag(L) given.
void forward(const Matrix6& l, const Vector6& inv, double* b) {
  for (int i = 0; i < 6; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= l(i, k) * b[k];
    b[i] = v * inv(i);
  }
}

void backward(const Matrix6& l, const Vector6& inv, double* b) {
  for (int i = 5; i >= 0; --i) {
    double v = b[i];
    for (int k = i + 1; k < 6; ++k) v -= l(k, i) * b[k];
    b[i] = v * inv(i);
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
  const std::size_t n = static_cast<std::size_t>(max_blocks);
  stages_.resize(n);
  rows_.resize(n);
  l_diag_.resize(n);
  l_sub_.resize(n);
  l_inv_diag_.resize(n);
  coupled_.assign(n, 0);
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

namespace {

// The pair kernels of the decoupled rows (x axis in lane 0, y in lane 1).
using Pair = Eigen::Array2d;

// Many small Eigen expressions: without this GCC leaves some of them as calls.
#if defined(__GNUC__)
#define ZMPC_FLATTEN __attribute__((flatten))
#else
#define ZMPC_FLATTEN
#endif

Pair load_pair(const double* b, int j) { return Pair(b[j], b[j + 3]); }
void store_pair(double* b, int j, const Pair& v) { b[j] = v(0), b[j + 3] = v(1); }

bool positive_finite(const Pair& x) {
  return x(0) > 0.0 && x(1) > 0.0 && x(0) < INFINITY && x(1) < INFINITY;
}

}  // namespace

// A decoupled block row, both axes at once (eq. 5.5-5.6 in the form S = K M K^T):
// M_i = S_ii - Q_i with Q_i = K_{i,i-1} M_{i-1} K_{i,i-1}^T (from row i-1), M_i^-1 by its
// adjugate, K_{i+1,i} = S_{i+1,i} M_i^-1 with S_{i+1,i} = -A_{i+1} W_{i+1}, and Q_{i+1}.
// The pivots are near-diagonal after scaling (the x-ZMP, velocity and acceleration entries
// differ by orders of magnitude, not their correlation), so the adjugate loses nothing to
// LDL^T and puts one division, not three, on the recursion's critical path.
ZMPC_FLATTEN bool BlockTridiagonalSchur::factor_decoupled(int i) {
  const SchurStage& s = stage(i);
  const SampleDynamics& d = s.dynamics;
  const RotatedWeights w = rotated(s);
  const Pair p(w.zx, w.zy), v(w.vx, w.vy), a(w.ax, w.ay), du(s.d_jerk(0), s.d_jerk(1));
  const double T = d.T, a13 = d.a13, b1 = d.b1, b2 = d.b2;
  // S_ii = W_{i+1} + du B B^T + A_i W_i A_i^T (eq. 5.5), upper triangle.
  Pair m00 = p + du * (b1 * b1), m01 = du * (b1 * b2), m02 = du * (b1 * T);
  Pair m11 = v + du * (b2 * b2), m12 = du * (b2 * T), m22 = a + du * (T * T);
  if (i > 0) {
    const DecoupledRow& prev = rows_[static_cast<std::size_t>(i - 1)];
    const Pair &pp = prev.w[0], &pv = prev.w[1], &pa = prev.w[2];
    const Pair* q = prev.q_next;
    m00 += pp + (T * T) * pv + (a13 * a13) * pa - q[0];
    m01 += T * pv + (a13 * T) * pa - q[1], m02 += a13 * pa - q[2];
    m11 += pv + (T * T) * pa - q[3], m12 += T * pa - q[4], m22 += pa - q[5];
  }
  // The adjugate, and Sylvester's criterion: M_i > 0 iff its leading minors are.
  const Pair j00 = m11 * m22 - m12 * m12, j01 = m02 * m12 - m01 * m22;
  const Pair j02 = m01 * m12 - m02 * m11, j11 = m00 * m22 - m02 * m02;
  const Pair j12 = m01 * m02 - m00 * m12, j22 = m00 * m11 - m01 * m01;
  const Pair det = m00 * j00 + m01 * j01 + m02 * j02;
  if (!positive_finite(m00) || !positive_finite(j22) || !positive_finite(det)) return false;
  const Pair r = det.inverse();
  DecoupledRow& row = rows_[static_cast<std::size_t>(i)];
  row.w[0] = p, row.w[1] = v, row.w[2] = a;
  row.m[0] = m00, row.m[1] = m01, row.m[2] = m02, row.m[3] = m11, row.m[4] = m12, row.m[5] = m22;
  Pair* mi = row.m_inv;
  mi[0] = j00 * r, mi[1] = j01 * r, mi[2] = j02 * r;
  mi[3] = j11 * r, mi[4] = j12 * r, mi[5] = j22 * r;
  if (i + 1 < n_) {
    // A_{i+1} W_{i+1} adj(M_i) = [p, T' v, a13' a; 0, v, T' a; 0, 0, a] adj(M_i) =: X;
    // K = -X / det and Q_{i+1} = X (A_{i+1} W_{i+1})^T / det.
    const SampleDynamics& dn = stage(i + 1).dynamics;
    const Pair tv = dn.T * v, sa = dn.a13 * a, ta = dn.T * a;
    const Pair c0[3] = {j00, j01, j02}, c1[3] = {j01, j11, j12}, c2[3] = {j02, j12, j22};
    Pair x[9];
    for (int j = 0; j < 3; ++j) {
      x[j] = p * c0[j] + tv * c1[j] + sa * c2[j];
      x[3 + j] = v * c1[j] + ta * c2[j];
      x[6 + j] = a * c2[j];
    }
    const Pair nr = -r;
    for (int j = 0; j < 9; ++j) row.k[j] = x[j] * nr;
    Pair* q = row.q_next;
    q[0] = (x[0] * p + x[1] * tv + x[2] * sa) * r;
    q[1] = (x[1] * v + x[2] * ta) * r;
    q[2] = x[2] * a * r;
    q[3] = (x[4] * v + x[5] * ta) * r;
    q[4] = x[5] * a * r;
    q[5] = x[8] * a * r;
  }
  return true;
}

// A coupled block row (full 6x6, eq. 5.6). Its predecessor may be decoupled (the first
// coupled row): then L_{i,i-1} L_{i,i-1}^T = K_{i,i-1} S_{i,i-1}^T, block diagonal.
bool BlockTridiagonalSchur::factor_coupled(int i) {
  Matrix6 m = diagonal_block(i);
  if (i > 0) {
    if (coupled_[static_cast<std::size_t>(i - 1)]) {
      subtract_outer<6>(m, l_sub_[static_cast<std::size_t>(i - 1)], 0);
    } else {  // Q_i of the last decoupled row (block diagonal)
      const Pair* q = rows_[static_cast<std::size_t>(i - 1)].q_next;
      for (int ax = 0; ax < 2; ++ax) {
        const int o = 3 * ax;
        m(o, o) -= q[0](ax), m(o, o + 1) -= q[1](ax), m(o, o + 2) -= q[2](ax);
        m(o + 1, o + 1) -= q[3](ax), m(o + 1, o + 2) -= q[4](ax), m(o + 2, o + 2) -= q[5](ax);
      }
    }
  }
  if (!cholesky<6>(m, 0)) return false;
  const Vector6 inv = m.diagonal().cwiseInverse();
  l_diag_[static_cast<std::size_t>(i)] = m;
  l_inv_diag_[static_cast<std::size_t>(i)] = inv;
  if (i + 1 < n_) {  // L_{i+1,i} = S_{i+1,i} L_ii^-T
    Matrix6 x = subdiagonal_block(i);
    solve_right_transposed(m, inv, x);
    l_sub_[static_cast<std::size_t>(i)] = x;
  }
  return true;
}

bool BlockTridiagonalSchur::factor(int first) {
  if (first < 0) first = 0;
  // Rows before `first` keep their factor, and so the first coupled row if it is among them.
  if (first == 0 || !coupled_[static_cast<std::size_t>(first - 1)]) first_coupled_ = n_;
  for (int i = first; i < n_; ++i) {
    // Block rows up to i are x/y decoupled while no stage up to i couples them (eq. 5.4).
    const std::size_t ui = static_cast<std::size_t>(i);
    const bool coupled_before = i > 0 && coupled_[ui - 1];
    coupled_[ui] = coupled_before || rotated(stage(i)).zxy != 0.0;
    if (coupled_[ui] && !coupled_before) first_coupled_ = i;
    if (!(coupled_[ui] ? factor_coupled(i) : factor_decoupled(i))) return false;
  }
  return true;
}

// S x = b by S = K M K^T on the decoupled rows (K z = b, w = M^-1 z, K^T x = w: each step
// one 3x3 product on the critical path, no divisions) and by L L^T on the coupled ones.
ZMPC_FLATTEN void BlockTridiagonalSchur::solve(Eigen::Ref<Matrix6X> b) const {
  const int c = first_coupled_ < n_ ? first_coupled_ : n_;
  Pair z0 = Pair::Zero(), z1 = Pair::Zero(), z2 = Pair::Zero();  // z of the previous row
  for (int i = 0; i < c; ++i) {  // forward over the decoupled rows
    double* bi = b.col(i).data();
    Pair y0 = load_pair(bi, 0), y1 = load_pair(bi, 1), y2 = load_pair(bi, 2);
    if (i > 0) {
      const Pair* k = rows_[static_cast<std::size_t>(i - 1)].k;
      y0 -= k[0] * z0 + k[1] * z1 + k[2] * z2;
      y1 -= k[3] * z0 + k[4] * z1 + k[5] * z2;
      y2 -= k[6] * z0 + k[7] * z1 + k[8] * z2;
    }
    z0 = y0, z1 = y1, z2 = y2;
    const Pair* mi = rows_[static_cast<std::size_t>(i)].m_inv;
    store_pair(bi, 0, mi[0] * y0 + mi[1] * y1 + mi[2] * y2);
    store_pair(bi, 1, mi[1] * y0 + mi[3] * y1 + mi[4] * y2);
    store_pair(bi, 2, mi[2] * y0 + mi[4] * y1 + mi[5] * y2);
  }
  for (int i = c; i < n_; ++i) {  // forward over the coupled rows: L y = b
    const std::size_t ui = static_cast<std::size_t>(i);
    double* bi = b.col(i).data();
    if (i > 0 && i == c) {  // L_{c,c-1} y_{c-1} = K_{c,c-1} z_{c-1}
      const Pair* k = rows_[ui - 1].k;
      store_pair(bi, 0, load_pair(bi, 0) - (k[0] * z0 + k[1] * z1 + k[2] * z2));
      store_pair(bi, 1, load_pair(bi, 1) - (k[3] * z0 + k[4] * z1 + k[5] * z2));
      store_pair(bi, 2, load_pair(bi, 2) - (k[6] * z0 + k[7] * z1 + k[8] * z2));
    } else if (i > 0) {
      multiply_subtract<6>(l_sub_[ui - 1], b.col(i - 1).data(), bi, 0);
    }
    forward(l_diag_[ui], l_inv_diag_[ui], bi);
  }
  for (int i = n_ - 1; i >= c; --i) {  // backward over the coupled rows: L^T x = y
    const std::size_t ui = static_cast<std::size_t>(i);
    double* bi = b.col(i).data();
    if (i + 1 < n_) multiply_transposed_subtract<6>(l_sub_[ui], b.col(i + 1).data(), bi, 0);
    backward(l_diag_[ui], l_inv_diag_[ui], bi);
  }
  Pair x0 = Pair::Zero(), x1 = Pair::Zero(), x2 = Pair::Zero();  // x of the next row
  if (c < n_ && c > 0) {
    const double* bn = b.col(c).data();
    x0 = load_pair(bn, 0), x1 = load_pair(bn, 1), x2 = load_pair(bn, 2);
  }
  for (int i = c - 1; i >= 0; --i) {  // backward over the decoupled rows: x = w - K^T x'
    double* bi = b.col(i).data();
    Pair y0 = load_pair(bi, 0), y1 = load_pair(bi, 1), y2 = load_pair(bi, 2);
    if (i + 1 < n_) {
      const Pair* k = rows_[static_cast<std::size_t>(i)].k;
      y0 -= k[0] * x0 + k[3] * x1 + k[6] * x2;
      y1 -= k[1] * x0 + k[4] * x1 + k[7] * x2;
      y2 -= k[2] * x0 + k[5] * x1 + k[8] * x2;
    }
    store_pair(bi, 0, y0), store_pair(bi, 1, y1), store_pair(bi, 2, y2);
    x0 = y0, x1 = y1, x2 = y2;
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
  // Decoupled rows: L_ii = chol(M_i) per axis and L_{i+1,i} = K_{i+1,i} L_ii.
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(6 * n_, 6 * n_);
  for (int i = 0; i < n_; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    if (coupled_[ui]) {
      l.block<6, 6>(6 * i, 6 * i) = l_diag_[ui];
      if (i + 1 < n_) l.block<6, 6>(6 * (i + 1), 6 * i) = l_sub_[ui];
      continue;
    }
    const DecoupledRow& row = rows_[ui];
    for (int ax = 0; ax < 2; ++ax) {
      const Pair* m = row.m;
      Matrix3 mm;
      mm << m[0](ax), m[1](ax), m[2](ax), m[1](ax), m[3](ax), m[4](ax), m[2](ax), m[4](ax),
          m[5](ax);
      const Matrix3 li = mm.llt().matrixL();
      l.block<3, 3>(6 * i + 3 * ax, 6 * i + 3 * ax) = li;
      if (i + 1 < n_) {
        Matrix3 k;
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) k(r, q) = row.k[3 * r + q](ax);
        l.block<3, 3>(6 * (i + 1) + 3 * ax, 6 * i + 3 * ax) = k * li;
      }
    }
  }
  return l;
}

}  // namespace zmpc
