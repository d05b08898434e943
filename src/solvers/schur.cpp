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

// The correction K_{i,i-1} S_{i,i-1}^T that eq. (5.6) subtracts from S_ii, upper triangle
// (00 01 02 11 12 22), from block row i-1's K and -S_{i,i-1} = A_i W_i (eq. 5.5; W_i =
// diag(p, v, a) per axis, the weights of stage i-1; A_i of stage i) = [p, T v, a13 a;
// 0, v, T a; 0, 0, a]: only its upper triangle is nonzero. Negated: + K (A_i W_i)^T.
void pivot_correction(const Pair* k, const SampleDynamics& d, const Pair& p, const Pair& v,
                      const Pair& a, Pair* out) {
  const Pair tv = d.T * v, sa = d.a13 * a, ta = d.T * a;
  out[0] = k[0] * p + k[1] * tv + k[2] * sa;
  out[1] = k[1] * v + k[2] * ta;
  out[2] = k[2] * a;
  out[3] = k[4] * v + k[5] * ta;
  out[4] = k[5] * a;
  out[5] = k[8] * a;
}

bool positive_finite(const Pair& x) {
  return x(0) > 0.0 && x(1) > 0.0 && x(0) < INFINITY && x(1) < INFINITY;
}

}  // namespace

// A decoupled block row, both axes at once (eq. 5.5-5.6 in the form S = K M K^T):
// M_i = S_ii - K_{i,i-1} S_{i,i-1}^T, its LDL^T (no square roots), M_i^-1 and
// K_{i+1,i} = S_{i+1,i} M_i^-1 with S_{i+1,i} = -A_{i+1} W_{i+1}.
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
    const RotatedWeights q = rotated(stage(i - 1));
    const Pair pp(q.zx, q.zy), pv(q.vx, q.vy), pa(q.ax, q.ay);
    m00 += pp + (T * T) * pv + (a13 * a13) * pa, m01 += T * pv + (a13 * T) * pa;
    m02 += a13 * pa, m11 += pv + (T * T) * pa, m12 += T * pa, m22 += pa;
    Pair c[6];
    pivot_correction(rows_[static_cast<std::size_t>(i - 1)].k, d, pp, pv, pa, c);
    m00 += c[0], m01 += c[1], m02 += c[2], m11 += c[3], m12 += c[4], m22 += c[5];
  }
  // M_i = U D U^T, U unit lower: 3 divisions on the recursion's critical path.
  const Pair r0 = m00.inverse(), l10 = m01 * r0, l20 = m02 * r0;
  const Pair d1 = m11 - l10 * m01, t = m12 - l20 * m01;
  const Pair r1 = d1.inverse(), l21 = t * r1;
  const Pair d2 = m22 - l20 * m02 - l21 * t;
  if (!positive_finite(m00) || !positive_finite(d1) || !positive_finite(d2)) return false;
  const Pair r2 = d2.inverse();
  DecoupledRow& row = rows_[static_cast<std::size_t>(i)];
  row.m[0] = m00, row.m[1] = m01, row.m[2] = m02, row.m[3] = m11, row.m[4] = m12, row.m[5] = m22;
  // M^-1 = U^-T D^-1 U^-1, U^-1 = [1 0 0; n10 1 0; n20 n21 1].
  const Pair n10 = -l10, n21 = -l21, n20 = l10 * l21 - l20;
  Pair* mi = row.m_inv;
  mi[5] = r2, mi[4] = n21 * r2, mi[2] = n20 * r2;
  mi[3] = r1 + n21 * mi[4];
  mi[1] = n10 * r1 + n20 * mi[4];
  mi[0] = r0 + n10 * (n10 * r1) + n20 * mi[2];
  if (i + 1 < n_) {
    // K = S_{i+1,i} M^-1 = -[p, T' v, a13' a; 0, v, T' a; 0, 0, a] M^-1.
    const SampleDynamics& dn = stage(i + 1).dynamics;
    const Pair tv = -dn.T * v, sa = -dn.a13 * a, ta = -dn.T * a, np = -p, nv = -v, na = -a;
    const Pair c0[3] = {mi[0], mi[1], mi[2]}, c1[3] = {mi[1], mi[3], mi[4]};
    const Pair c2[3] = {mi[2], mi[4], mi[5]};
    Pair* k = row.k;
    for (int j = 0; j < 3; ++j) {
      k[j] = np * c0[j] + tv * c1[j] + sa * c2[j];
      k[3 + j] = nv * c1[j] + ta * c2[j];
      k[6 + j] = na * c2[j];
    }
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
    } else {
      const RotatedWeights q = rotated(stage(i - 1));
      const Pair pp(q.zx, q.zy), pv(q.vx, q.vy), pa(q.ax, q.ay);
      Pair c[6];
      pivot_correction(rows_[static_cast<std::size_t>(i - 1)].k, stage(i).dynamics, pp, pv, pa,
                       c);
      for (int ax = 0; ax < 2; ++ax) {
        const int o = 3 * ax;
        m(o, o) += c[0](ax), m(o, o + 1) += c[1](ax), m(o, o + 2) += c[2](ax);
        m(o + 1, o + 1) += c[3](ax), m(o + 1, o + 2) += c[4](ax), m(o + 2, o + 2) += c[5](ax);
      }
    }
  }
  if (!cholesky<6>(m, 0)) return false;
  l_diag_[static_cast<std::size_t>(i)] = m;
  l_inv_diag_[static_cast<std::size_t>(i)] = m.diagonal().cwiseInverse();
  if (i + 1 < n_) {  // L_{i+1,i} = S_{i+1,i} L_ii^-T
    Matrix6 x = subdiagonal_block(i);
    solve_right_transposed<6>(m, x, 0);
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
