#include "zmpc/solvers/schur.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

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

}  // namespace

void BlockTridiagonalSchur::reserve(int max_blocks) {
  const std::size_t n = static_cast<std::size_t>(max_blocks);
  stages_.resize(n);
  for (int bank = 0; bank < 2; ++bank) {
    banks_[bank].resize(n);
    inputs_[bank].resize(n);
    factored_rows_[bank] = 0;
    bottoms_[bank].resize(n);
    bottom_inputs_[bank].resize(n);
    bottom_from_[bank] = bottom_n_[bank] = 0;
    junction_[bank] = -1;
  }
  coupled_rows_.resize(n);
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
#define ZMPC_INLINE inline __attribute__((always_inline))
#else
#define ZMPC_FLATTEN
#define ZMPC_INLINE inline
#endif
// The 6x6 loops of the coupled rows, unrolled (their bounds are constants or loop indices).
#if defined(__clang__)
#define ZMPC_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define ZMPC_UNROLL _Pragma("GCC unroll 8")
#else
#define ZMPC_UNROLL
#endif

Pair load_pair(const double* b, int j) { return Pair(b[j], b[j + 3]); }
void store_pair(double* b, int j, const Pair& v) { b[j] = v(0), b[j + 3] = v(1); }

bool positive_finite(const Pair& x) {
  return x(0) > 0.0 && x(1) > 0.0 && x(0) < INFINITY && x(1) < INFINITY;
}

// A minor computed as a difference of products is trusted when it keeps at least 8 digits:
// minor > kMinorDigits * (the sum of the magnitudes of its products).
constexpr double kMinorDigits = 1e-8;
// A backward row is taken only when its pivot's minors lose less than 0.6 digits to
// cancellation (minor >= kBackwardConditioning * its terms): walking stages lose under 0.1
// (0.80-0.91), while random ill-conditioned stages (T to 0.1 s, h to 0.02 s^2) lose 2 to 4
// and make the backward solve 50-10^4 times less accurate than the forward one; the factor
// is then the forward one (junction N - 1).
constexpr double kBackwardConditioning = 0.25;

// M^-1 = L^-T L^-1 of the symmetric 3x3 M of each lane (upper triangle m..), through its
// Cholesky factor L; false when a pivot is not positive and finite (M not numerically PD).
bool cholesky_inverse(const Pair& m00, const Pair& m01, const Pair& m02, const Pair& m11,
                      const Pair& m12, const Pair& m22, Pair& i00, Pair& i01, Pair& i02,
                      Pair& i11, Pair& i12, Pair& i22) {
  for (int l = 0; l < 2; ++l) {
    if (!(m00(l) > 0.0 && m00(l) < INFINITY)) return false;
    const double l00 = std::sqrt(m00(l)), l10 = m01(l) / l00, l20 = m02(l) / l00;
    const double d11 = m11(l) - l10 * l10;
    if (!(d11 > 0.0)) return false;
    const double l11 = std::sqrt(d11), l21 = (m12(l) - l20 * l10) / l11;
    const double d22 = m22(l) - l20 * l20 - l21 * l21;
    if (!(d22 > 0.0 && d22 < INFINITY)) return false;
    const double l22 = std::sqrt(d22);
    const double n00 = 1.0 / l00, n11 = 1.0 / l11, n22 = 1.0 / l22;  // L^-1, lower
    const double n10 = -l10 * n00 * n11, n21 = -l21 * n11 * n22;
    const double n20 = -(l20 * n00 + l21 * n10) * n22;
    i00(l) = n00 * n00 + n10 * n10 + n20 * n20;
    i01(l) = n10 * n11 + n20 * n21, i02(l) = n20 * n22;
    i11(l) = n11 * n11 + n21 * n21, i12(l) = n21 * n22, i22(l) = n22 * n22;
  }
  return true;
}

// A zero Q (at namespace scope: a function-local static pays a guard check on every row).
const Pair kZeroBlock[6] = {Pair::Zero(), Pair::Zero(), Pair::Zero(),
                            Pair::Zero(), Pair::Zero(), Pair::Zero()};

// S_ii - Q (eq. 5.5: S_ii = W_{i+1} + du B B^T + A_i W_i A_i^T), upper triangle, of a
// decoupled row, both axes at once; prev: W_i (stage i - 1's rotated weights), null for
// i = 0; q: the upper triangle of Q_i or R_i, or null.
struct DecoupledPivot {
  Pair m00, m01, m02, m11, m12, m22;
  ZMPC_INLINE DecoupledPivot(const SampleDynamics& d, const Pair& p, const Pair& v,
                             const Pair& a, const Pair& du, const Pair* prev, const Pair* q) {
    const double T = d.T, a13 = d.a13, b1 = d.b1, b2 = d.b2;
    m00 = p + du * (b1 * b1), m01 = du * (b1 * b2), m02 = du * (b1 * T);
    m11 = v + du * (b2 * b2), m12 = du * (b2 * T), m22 = a + du * (T * T);
    if (prev) {
      const Pair* z = q ? q : kZeroBlock;  // x - 0 is x: the same bits as without the term
      const Pair &pp = prev[0], &pv = prev[1], &pa = prev[2];
      m00 += pp + (T * T) * pv + (a13 * a13) * pa - z[0];
      m01 += T * pv + (a13 * T) * pa - z[1], m02 += a13 * pa - z[2];
      m11 += pv + (T * T) * pa - z[3], m12 += T * pa - z[4], m22 += pa - z[5];
    } else if (q) {
      subtract(q);
    }
  }
  // Less a symmetric block given by its upper triangle (Q_i or R_i).
  void subtract(const Pair* q) {
    m00 -= q[0], m01 -= q[1], m02 -= q[2], m11 -= q[3], m12 -= q[4], m22 -= q[5];
  }
  // The adjugate j (upper triangle) and r with M^-1 = j r; false if M is not numerically
  // positive definite.
  // conditioning (if given): min(det / its terms, j22 / its terms) per lane, the share of
  // the minors' digits that survive their cancellation (1: none lost).
  bool invert(Pair* j, Pair& r, Pair* conditioning = nullptr) const;
};

// The adjugate, and Sylvester's criterion: M > 0 iff its leading minors are.
// The pivots are near-diagonal after scaling (the x-ZMP, velocity and acceleration entries
// differ by orders of magnitude, not their correlation), so the adjugate loses nothing to
// LDL^T and puts one division, not three, on the recursion's critical path.
ZMPC_INLINE bool DecoupledPivot::invert(Pair* j, Pair& r, Pair* conditioning) const {
  Pair j00 = m11 * m22 - m12 * m12, j01 = m02 * m12 - m01 * m22;
  Pair j02 = m01 * m12 - m02 * m11, j11 = m00 * m22 - m02 * m02;
  Pair j12 = m01 * m02 - m00 * m12, j22 = m00 * m11 - m01 * m01;
  const Pair det = m00 * j00 + m01 * j01 + m02 * j02;
  // The minors cancel when M is ill-conditioned (weights 1e12 apart, a fixed or nearly
  // active ZMP): when det or j22 keeps fewer than 8 digits, the adjugate's M^-1 is too
  // inaccurate for the refinement to converge (eq. 5.9), or its signs wrong, and the pivot
  // is inverted through its Cholesky factor instead (backward stable). Well-conditioned
  // pivots (every walking problem measured) keep the one-division path.
  const Pair det_terms = (m00 * j00).abs() + (m01 * j01).abs() + (m02 * j02).abs();
  const Pair j22_terms = (m00 * m11).abs() + m01 * m01;
  if (conditioning) *conditioning = (det / det_terms).min(j22 / j22_terms);
  if (positive_finite(m00) && positive_finite(det - kMinorDigits * det_terms) &&
      positive_finite(j22 - kMinorDigits * j22_terms)) {
    r = det.inverse();
  } else {
    if (!cholesky_inverse(m00, m01, m02, m11, m12, m22, j00, j01, j02, j11, j12, j22))
      return false;
    r = Pair::Ones();
  }
  j[0] = j00, j[1] = j01, j[2] = j02, j[3] = j11, j[4] = j12, j[5] = j22;
  return true;
}

}  // namespace

// A decoupled forward row, both axes at once (eq. 5.5-5.6 in the form S = K M K^T):
// M_i = S_ii - Q_i with Q_i = K_{i,i-1} M_{i-1} K_{i,i-1}^T (from row i-1), M_i^-1 by its
// adjugate, K_{i+1,i} = S_{i+1,i} M_i^-1 with S_{i+1,i} = -A_{i+1} W_{i+1}, and Q_{i+1}.
// At the junction also less R_i (eq. 5.18), and no K_{i+1,i}.
ZMPC_FLATTEN bool BlockTridiagonalSchur::factor_decoupled(int i, DecoupledRow& row,
                                                          const Pair* r_next, bool with_next) {
  const SchurStage& s = stage(i);
  const RotatedWeights w = rotated(s);
  const Pair p(w.zx, w.zy), v(w.vx, w.vy), a(w.ax, w.ay), du(s.d_jerk(0), s.d_jerk(1));
  DecoupledPivot m(s.dynamics, p, v, a, du, i > 0 ? rows()[i - 1].w : nullptr,
                   i > 0 ? rows()[i - 1].q_next : nullptr);
  if (r_next) m.subtract(r_next);
  Pair j[6], r;
  if (!m.invert(j, r)) return false;
  row.w[0] = p, row.w[1] = v, row.w[2] = a;
  Pair* mi = row.m_inv;
  for (int e = 0; e < 6; ++e) mi[e] = j[e] * r;
  if (with_next) {
    // A_{i+1} W_{i+1} adj(M_i) = [p, T' v, a13' a; 0, v, T' a; 0, 0, a] adj(M_i) =: X;
    // K = -X / det and Q_{i+1} = X (A_{i+1} W_{i+1})^T / det.
    const SampleDynamics& dn = stage(i + 1).dynamics;
    const Pair tv = dn.T * v, sa = dn.a13 * a, ta = dn.T * a;
    const Pair c0[3] = {j[0], j[1], j[2]}, c1[3] = {j[1], j[3], j[4]}, c2[3] = {j[2], j[4], j[5]};
    Pair x[9];
    for (int e = 0; e < 3; ++e) {
      x[e] = p * c0[e] + tv * c1[e] + sa * c2[e];
      x[3 + e] = v * c1[e] + ta * c2[e];
      x[6 + e] = a * c2[e];
    }
    const Pair nr = -r;
    for (int e = 0; e < 9; ++e) row.k[e] = x[e] * nr;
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

// A backward row (eq. 5.16-5.17), decoupled: P_i = S_ii - R_i with R_i from row i + 1 (0 for
// the last row), P_i^-1 by its adjugate; with AW = A_i W_i (A_i of stage i, W_i of stage
// i - 1) and Y = (AW)^T adj(P_i): G_{i-1,i} = S_{i-1,i} P_i^-1 = -Y / det and
// R_{i-1} = (AW)^T P_i^-1 AW = Y AW / det.
ZMPC_FLATTEN BlockTridiagonalSchur::BackwardRow BlockTridiagonalSchur::factor_backward(int i) {
  const SchurStage& s = stage(i);
  const RotatedWeights w = rotated(s);
  const Pair p(w.zx, w.zy), v(w.vx, w.vy), a(w.ax, w.ay), du(s.d_jerk(0), s.d_jerk(1));
  Pair prev[3];  // W_i
  if (i > 0) {
    const RotatedWeights u = rotated(stage(i - 1));
    prev[0] = Pair(u.zx, u.zy), prev[1] = Pair(u.vx, u.vy), prev[2] = Pair(u.ax, u.ay);
  }
  DecoupledRow* bottom = bottoms_[bank_].data();
  DecoupledPivot m(s.dynamics, p, v, a, du, i > 0 ? prev : nullptr,
                   i + 1 < n_ ? bottom[i + 1].q_next : nullptr);
  Pair j[6], r, conditioning;
  if (!m.invert(j, r, &conditioning)) return BackwardRow::not_positive;
  if (!(conditioning.minCoeff() >= kBackwardConditioning)) return BackwardRow::ill_conditioned;
  DecoupledRow& row = bottom[i];
  for (int e = 0; e < 6; ++e) row.m_inv[e] = j[e] * r;
  if (i == 0) return BackwardRow::ok;
  // (AW)^T = [p', 0, 0; T v', v', 0; a13 a', T a', a'] with W_i = diag(p', v', a').
  const double T = s.dynamics.T, a13 = s.dynamics.a13;
  const Pair &pp = prev[0], &pv = prev[1], &pa = prev[2];
  const Pair tv = T * pv, sa = a13 * pa, ta = T * pa;
  const Pair c0[3] = {j[0], j[1], j[2]}, c1[3] = {j[1], j[3], j[4]}, c2[3] = {j[2], j[4], j[5]};
  Pair y[9];
  for (int e = 0; e < 3; ++e) {
    y[e] = pp * c0[e];
    y[3 + e] = tv * c0[e] + pv * c1[e];
    y[6 + e] = sa * c0[e] + ta * c1[e] + pa * c2[e];
  }
  const Pair nr = -r;
  for (int e = 0; e < 9; ++e) row.k[e] = y[e] * nr;
  Pair* q = row.q_next;  // R_{i-1}, upper triangle
  q[0] = y[0] * pp * r;
  q[1] = (y[0] * tv + y[1] * pv) * r;
  q[2] = (y[0] * sa + y[1] * ta + y[2] * pa) * r;
  q[3] = (y[3] * tv + y[4] * pv) * r;
  q[4] = (y[3] * sa + y[4] * ta + y[5] * pa) * r;
  q[5] = (y[6] * sa + y[7] * ta + y[8] * pa) * r;
  return BackwardRow::ok;
}

namespace {
// Index of (r, c), r <= c, in a 6x6 upper triangle stored row by row.
constexpr int up(int r, int c) { return r * 6 - r * (r - 1) / 2 + c - r; }
// The first nonzero column of each row of G (eq. 5.13), and so of Y = G L^-T.
constexpr int kGFirst[6] = {0, 1, 2, 0, 4, 5};

// out = M^-1 z by L y = z, y := diag(rd) y, L^T out = y (eq. 5.14, 5.15) on pairs of entries
// (0 1, 2 3, 4 5), column by column; L is unit lower, so no divisions.
inline double lane(const Pair* v, int k) { return v[k / 2](k % 2); }

ZMPC_FLATTEN inline void apply_m_inv(const Pair* ll, const Pair* lt, const Pair* rd,
                                     const Pair* z, Pair* out) {
  Pair y[3] = {z[0], z[1], z[2]};
  int n = 0;
  ZMPC_UNROLL
  for (int k = 0; k < 5; ++k) {  // y_k is final: eliminate it below
    const double yk = lane(y, k);
    ZMPC_UNROLL
    for (int p = (k + 1) / 2; p < 3; ++p) y[p] -= ll[n++] * yk;
  }
  ZMPC_UNROLL
  for (int p = 0; p < 3; ++p) out[p] = y[p] * rd[p];
  n = 0;
  ZMPC_UNROLL
  for (int k = 5; k > 0; --k) {  // out_k is final: eliminate it above
    const double ok = lane(out, k);
    ZMPC_UNROLL
    for (int p = 0; p <= (k - 1) / 2; ++p) out[p] -= lt[n++] * ok;
  }
}

}  // namespace

// A coupled block row (eq. 5.12-5.14): the 6x6 pivot M_i = S_ii - Q_i and its LDL^T, kept as
// L and 1/d; G_{i+1} = A_{i+1} W_{i+1} = -S_{i+1,i} (14 nonzeros) and, with
// Y = G L^-T, Q_{i+1} = G M_i^-1 G^T = Y diag(1/d) Y^T and K_{i+1,i} = -Y diag(1/d) L^-1. Its predecessor may be decoupled (the
// first coupled row): then Q_i is block diagonal (the decoupled row's q_next).
ZMPC_FLATTEN bool BlockTridiagonalSchur::factor_coupled(int i, CoupledRow& row,
                                                        const Pair* r_next, bool with_next) {
  const std::size_t ui = static_cast<std::size_t>(i);
  const SchurStage& s = stage(i);
  const SampleDynamics& d = s.dynamics;
  const RotatedWeights w = rotated(s);
  const double T = d.T, a13 = d.a13, b1 = d.b1, b2 = d.b2;
  // S_ii = W_{i+1} + du B B^T + A_i W_i A_i^T (eq. 5.5), upper triangle of a full array.
  double m[6][6];
  {
    const double p[2] = {w.zx, w.zy}, v[2] = {w.vx, w.vy}, a[2] = {w.ax, w.ay};
    const double du[2] = {s.d_jerk(0), s.d_jerk(1)};
    double pp[2] = {0.0, 0.0}, pv[2] = {0.0, 0.0}, pa[2] = {0.0, 0.0}, pxy = 0.0;
    if (i > 0) {
      const RotatedWeights q = rotated(stage(i - 1));
      pp[0] = q.zx, pp[1] = q.zy, pv[0] = q.vx, pv[1] = q.vy, pa[0] = q.ax, pa[1] = q.ay;
      pxy = q.zxy;
    }
    ZMPC_UNROLL
    for (int ax = 0; ax < 2; ++ax) {
      const int o = 3 * ax;
      m[o][o] = p[ax] + du[ax] * (b1 * b1) + pp[ax] + (T * T) * pv[ax] + (a13 * a13) * pa[ax];
      m[o][o + 1] = du[ax] * (b1 * b2) + T * pv[ax] + (a13 * T) * pa[ax];
      m[o][o + 2] = du[ax] * (b1 * T) + a13 * pa[ax];
      m[o + 1][o + 1] = v[ax] + du[ax] * (b2 * b2) + pv[ax] + (T * T) * pa[ax];
      m[o + 1][o + 2] = du[ax] * (b2 * T) + T * pa[ax];
      m[o + 2][o + 2] = a[ax] + du[ax] * (T * T) + pa[ax];
    }
    m[0][3] = w.zxy + pxy;  // A e1 = e1: the coupling passes A unchanged
    m[0][4] = m[0][5] = m[1][3] = m[1][4] = m[1][5] = m[2][3] = m[2][4] = m[2][5] = 0.0;
  }
  if (i > 0) {  // - Q_i
    if (coupled(i - 1)) {
      const double* q = coupled_rows_[ui - 1].q_next;
      ZMPC_UNROLL
      for (int r = 0; r < 6; ++r)
        ZMPC_UNROLL
        for (int c = r; c < 6; ++c) m[r][c] -= q[up(r, c)];
    } else {
      const Pair* q = rows()[ui - 1].q_next;
      ZMPC_UNROLL
      for (int ax = 0; ax < 2; ++ax) {
        const int o = 3 * ax;
        m[o][o] -= q[0](ax), m[o][o + 1] -= q[1](ax), m[o][o + 2] -= q[2](ax);
        m[o + 1][o + 1] -= q[3](ax), m[o + 1][o + 2] -= q[4](ax), m[o + 2][o + 2] -= q[5](ax);
      }
    }
  }
  if (r_next) {  // - R_i of the backward rows, at the junction (eq. 5.18): per axis
    ZMPC_UNROLL
    for (int ax = 0; ax < 2; ++ax) {
      const int o = 3 * ax;
      const Pair* q = r_next;
      m[o][o] -= q[0](ax), m[o][o + 1] -= q[1](ax), m[o][o + 2] -= q[2](ax);
      m[o + 1][o + 1] -= q[3](ax), m[o + 1][o + 2] -= q[4](ax), m[o + 2][o + 2] -= q[5](ax);
    }
  }
  // M_i = L diag(d) L^T, L unit lower (eq. 5.14); M_i > 0 iff every d > 0.
  double l[6][6], dd[6], rd[6];
  ZMPC_UNROLL
  for (int j = 0; j < 6; ++j) {
    double t[6], dj = m[j][j];
    ZMPC_UNROLL
    for (int k = 0; k < j; ++k) t[k] = l[j][k] * dd[k], dj -= l[j][k] * t[k];
    if (!(dj > 0.0) || !(dj < INFINITY)) return false;
    dd[j] = dj, rd[j] = 1.0 / dj;
    ZMPC_UNROLL
    for (int r = j + 1; r < 6; ++r) {
      double v = m[j][r];
      ZMPC_UNROLL
      for (int k = 0; k < j; ++k) v -= l[r][k] * t[k];
      l[r][j] = v * rd[j];
    }
  }
  {  // L and L^T by pairs of rows, in the order apply_m_inv reads them
    const auto entry = [&l](int r, int k) { return r > k ? l[r][k] : 0.0; };
    int n = 0;
    ZMPC_UNROLL
    for (int k = 0; k < 5; ++k)
      ZMPC_UNROLL
      for (int p = (k + 1) / 2; p < 3; ++p) row.ll[n++] = Pair(entry(2 * p, k), entry(2 * p + 1, k));
    n = 0;
    ZMPC_UNROLL
    for (int k = 5; k > 0; --k)
      ZMPC_UNROLL
      for (int p = 0; p <= (k - 1) / 2; ++p)
        row.lt[n++] = Pair(entry(k, 2 * p), entry(k, 2 * p + 1));
    row.rd[0] = Pair(rd[0], rd[1]), row.rd[1] = Pair(rd[2], rd[3]), row.rd[2] = Pair(rd[4], rd[5]);
  }
  if (with_next) {
    // G = A_{i+1} W_{i+1} (eq. 5.13): per axis [p, T' v, a13' a; 0, v, T' a; 0, 0, a], and
    // W's x-y entry at (0, 3) and (3, 0).
    const SampleDynamics& dn = stage(i + 1).dynamics;
    const double tn = dn.T, sn = dn.a13;
    double g[13];
    g[0] = w.zx, g[1] = tn * w.vx, g[2] = sn * w.ax, g[3] = w.vx, g[4] = tn * w.ax;
    g[5] = w.ax, g[6] = w.zxy, g[7] = w.zy, g[8] = tn * w.vy, g[9] = sn * w.ay;
    g[10] = w.vy, g[11] = tn * w.ay, g[12] = w.ay;
    // Rows of G as dense 6-vectors (their zeros are skipped below by kGFirst and by hand).
    const double gr[6][6] = {{g[0], g[1], g[2], g[6], 0.0, 0.0}, {0.0, g[3], g[4], 0.0, 0.0, 0.0},
                             {0.0, 0.0, g[5], 0.0, 0.0, 0.0},   {g[6], 0.0, 0.0, g[7], g[8], g[9]},
                             {0.0, 0.0, 0.0, 0.0, g[10], g[11]}, {0.0, 0.0, 0.0, 0.0, 0.0, g[12]}};
    // Y = G L^-T (Y L^T = G by forward substitution, row by row): zero for c < kGFirst[r],
    // and Yd = Y diag(rd).
    double y[6][6], yd[6][6];
    ZMPC_UNROLL
    for (int r = 0; r < 6; ++r)
      ZMPC_UNROLL
      for (int c = kGFirst[r]; c < 6; ++c) {
        double v = gr[r][c];
        ZMPC_UNROLL
        for (int k = kGFirst[r]; k < c; ++k) v -= y[r][k] * l[c][k];
        y[r][c] = v, yd[r][c] = v * rd[c];
      }
    // X = G M_i^-1 = Yd L^-1 (X L = Yd by back substitution, row by row); K_{i+1,i} = -X.
    ZMPC_UNROLL
    for (int r = 0; r < 6; ++r) {
      double x[6];
      ZMPC_UNROLL
      for (int c = 5; c >= 0; --c) {
        double v = c >= kGFirst[r] ? yd[r][c] : 0.0;
        ZMPC_UNROLL
        for (int k = c + 1; k < 6; ++k) v -= x[k] * l[k][c];
        x[c] = v;
      }
      ZMPC_UNROLL
      for (int p = 0; p < 3; ++p) row.kr[3 * r + p] = Pair(-x[2 * p], -x[2 * p + 1]);
      ZMPC_UNROLL
      for (int c = 0; c < 6; ++c) row.kc[3 * c + r / 2](r % 2) = -x[c];
    }
    double* q = row.q_next;  // Q_{i+1} = Yd Y^T, upper triangle
    ZMPC_UNROLL
    for (int r = 0; r < 6; ++r)
      ZMPC_UNROLL
      for (int c = r; c < 6; ++c) {
        const int k0 = kGFirst[r] > kGFirst[c] ? kGFirst[r] : kGFirst[c];
        double v = 0.0;
        ZMPC_UNROLL
        for (int k = k0; k < 6; ++k) v += yd[r][k] * y[c][k];
        q[up(r, c)] = v;
      }
  }
  return true;
}

namespace {
static_assert(sizeof(SchurStage) == 14 * sizeof(double), "SchurStage: doubles, no padding");
inline bool same_bits(const void* a, const void* b, std::size_t size) {
  return std::memcmp(a, b, size) == 0;
}
}  // namespace

bool BlockTridiagonalSchur::factor(int first) {
  // Back from bank 1, the rows of bank 0 are checked from the first one.
  return factor_bank(0, bank_ == 0 ? std::max(first, 0) : 0);
}

bool BlockTridiagonalSchur::factor_unconstrained() { return factor_bank(1, 0); }

int BlockTridiagonalSchur::choose_junction() const {
  // Right after the last stage that fixes a ZMP component (those that couple x and y are
  // among them), so that the coupled rows end there and the backward rows read free stages
  // only, which on a walk repeat from one QP to the next; N - 1 (the forward factor) if none.
  for (int i = n_ - 1; i >= 0; --i) {
    const SchurStage& st = stages_[static_cast<std::size_t>(i)];
    if (st.d_state(0) == 0.0 || st.d_state(3) == 0.0 ||
        (st.sin_theta != 0.0 && rotated(st).zxy != 0.0))
      return std::min(i + 1, n_ - 1);
  }
  return n_ - 1;
}

bool BlockTridiagonalSchur::factor_bank(int bank, int first) {
  bank_ = bank;
  int junction = choose_junction();
  const SchurStage* current = stages_.data();
  // Backward rows (after the junction) keep their factor while their stages i - 1..N-1 did
  // not change since they were factored for this N (eq. 5.16).
  int& bottom_from = bottom_from_[bank];
  SchurStage* bottom_saved = bottom_inputs_[bank].data();
  if (bottom_n_[bank] != n_) bottom_from = n_, bottom_n_[bank] = n_;
  int s = n_ - 1;  // stages s + 1..N-1 are unchanged
  while (s >= std::max(bottom_from - 1, junction) &&
         same_bits(bottom_saved + s, current + s, sizeof(SchurStage)))
    --s;
  const int valid_from = std::min(std::max(bottom_from, s + 2), n_);
  int i = valid_from - 1;
  BackwardRow status = BackwardRow::ok;
  for (; i > junction; --i)
    if ((status = factor_backward(i)) != BackwardRow::ok) break;
  if (valid_from - 1 > junction) {  // the stages the rows just factored read
    const int lo = std::max(i, junction);
    std::copy(current + lo, current + valid_from, bottom_saved + lo);
  }
  bottom_from = status == BackwardRow::ok ? junction + 1 : i + 1;
  int bottom_kept = n_ - std::max(valid_from, junction + 1);
  kept_rows_ = bottom_kept;
  if (status == BackwardRow::not_positive) {
    junction_[bank] = -1;
    return false;
  }
  if (status == BackwardRow::ill_conditioned) junction = n_ - 1, bottom_kept = kept_rows_ = 0;

  int& factored = factored_rows_[bank];
  SchurStage* saved = inputs_[bank].data();
  // Forward rows whose stage did not change since they were factored keep their factor, as
  // long as every row before them does (the factor is a recursion down the rows, eq. 5.6).
  // The last row kept also read the next stage's T and a13 (K_{i+1,i}), saved with it.
  first = std::min(first, factored);
  while (first < junction && first < factored &&
         same_bits(saved + first, current + first, sizeof(SchurStage)))
    ++first;
  if (first > 0 && first < n_) {
    const SampleDynamics &was = saved[first].dynamics, &is = stage(first).dynamics;
    if (!same_bits(&was.T, &is.T, sizeof(double)) || !same_bits(&was.a13, &is.a13, sizeof(double)))
      --first;
  }
  const int top_kept = first;
  kept_rows_ = bottom_kept + std::min(top_kept, junction);
  // Rows from `first` on were not checked: they may have been factored from other stages.
  factored = first;
  // Rows before `first` keep their factor, and so the first coupled row if it is among them.
  if (bank == 0 && (first == 0 || !coupled(first - 1))) first_coupled_ = n_;
  if (first < junction) {
    bool ok = true;
    int r = first;
    for (; r < junction; ++r) {
      // Block rows up to r are x/y decoupled while no stage up to r couples them (eq. 5.4).
      const std::size_t ur = static_cast<std::size_t>(r);
      const bool coupled_before = r > 0 && coupled(r - 1);
      const bool couples = coupled_before || rotated(stage(r)).zxy != 0.0;
      if (couples && bank != 0) {  // bank 1 holds decoupled rows only
        std::copy(current + first, current + r + 1, saved + first);
        factored = r;
        return factor_bank(0, 0);
      }
      if (bank == 0) {
        coupled_[ur] = couples;
        if (couples && !coupled_before) first_coupled_ = r;
      }
      if (!(couples ? factor_coupled(r, coupled_rows_[ur], nullptr, true)
                    : factor_decoupled(r, rows()[ur], nullptr, true))) {
        ok = false;
        break;
      }
      factored = r + 1;
    }
    // The stages of the rows just factored and the next one, read by the last (K_{r+1,r}).
    std::copy(current + first, current + std::min(r + 1, n_), saved + first);
    if (!ok) {
      junction_[bank] = -1;
      return false;
    }
  }
  // The junction row: M_J = S_JJ - Q_J - R_J (eq. 5.18), kept when nothing it reads changed.
  const bool keep_junction = junction_[bank] == junction && top_kept >= junction &&
                             valid_from <= junction + 1 &&
                             same_bits(&junction_inputs_[bank], current + junction,
                                       sizeof(SchurStage));
  kept_rows_ = std::min(top_kept, junction) + bottom_kept + (keep_junction ? 1 : 0);
  if (keep_junction) return true;
  const bool couples =
      (junction > 0 && coupled(junction - 1)) || rotated(stage(junction)).zxy != 0.0;
  if (couples && bank != 0) return factor_bank(0, 0);
  junction_[bank] = -1;
  const Pair* r_next =
      junction + 1 < n_ ? bottoms_[bank][static_cast<std::size_t>(junction) + 1].q_next : nullptr;
  if (!(couples ? factor_coupled(junction, junction_coupled_rows_[bank], r_next, false)
                : factor_decoupled(junction, junction_rows_[bank], r_next, false)))
    return false;
  junction_[bank] = junction;
  junction_coupled_[bank] = couples;
  junction_inputs_[bank] = stage(junction);
  return true;
}

namespace {
// A 3-vector of each axis in a decoupled sweep: entry r of the x and the y axis in lane 0, 1.
struct Triple {
  Pair e0, e1, e2;
};
ZMPC_INLINE Triple load_triple(const double* b) {
  return {load_pair(b, 0), load_pair(b, 1), load_pair(b, 2)};
}
ZMPC_INLINE void store_triple(double* b, const Triple& t) {
  store_pair(b, 0, t.e0), store_pair(b, 1, t.e1), store_pair(b, 2, t.e2);
}
// K u and K^T u for the 3x3 K of each axis, row major (K_{i+1,i} or G_{i-1,i}).
ZMPC_INLINE Triple product(const Pair* k, const Triple& u) {
  return {k[0] * u.e0 + k[1] * u.e1 + k[2] * u.e2, k[3] * u.e0 + k[4] * u.e1 + k[5] * u.e2,
          k[6] * u.e0 + k[7] * u.e1 + k[8] * u.e2};
}
ZMPC_INLINE Triple product_transposed(const Pair* k, const Triple& u) {
  return {k[0] * u.e0 + k[3] * u.e1 + k[6] * u.e2, k[1] * u.e0 + k[4] * u.e1 + k[7] * u.e2,
          k[2] * u.e0 + k[5] * u.e1 + k[8] * u.e2};
}
ZMPC_INLINE void subtract(Triple& v, const Triple& u) { v.e0 -= u.e0, v.e1 -= u.e1, v.e2 -= u.e2; }
// b = M^-1 y with M^-1 by its upper triangle (M_i^-1 or P_i^-1).
ZMPC_INLINE void store_inverse_product(double* b, const Pair* mi, const Triple& y) {
  store_pair(b, 0, mi[0] * y.e0 + mi[1] * y.e1 + mi[2] * y.e2);
  store_pair(b, 1, mi[1] * y.e0 + mi[3] * y.e1 + mi[4] * y.e2);
  store_pair(b, 2, mi[2] * y.e0 + mi[4] * y.e1 + mi[5] * y.e2);
}
}  // namespace

// S x = b by the twisted factor (eq. 5.15, 5.19): forward over the rows before the junction
// (K z = b, w = M^-1 z), backward over those after it (y = b - G y', v = P^-1 y), the
// junction's x from both, then outwards x = w - K^T x' and x = v - G^T x'. On the decoupled
// rows each step one 3x3 product per axis on the critical path, on the coupled rows one 6x6
// product; no divisions.
void BlockTridiagonalSchur::solve(Eigen::Ref<Matrix6X> b) const { solve_impl<false>(b); }
void BlockTridiagonalSchur::solve_zmp_rows(Eigen::Ref<Matrix6X> b) const { solve_impl<true>(b); }

template <bool kZmpRows>
ZMPC_FLATTEN void BlockTridiagonalSchur::solve_impl(Eigen::Ref<Matrix6X> b) const {
  // Column i of b as first read: with kZmpRows only rows 0 and 3 after the first column.
  auto first_read = [](int i, const double* bi) {
    if (kZmpRows && i > 0) return Triple{load_pair(bi, 0), Pair::Zero(), Pair::Zero()};
    return load_triple(bi);
  };
  const int j = junction_[bank_];
  const bool junction_couples = junction_coupled_[bank_];
  const int c = std::min(bank_ == 0 && first_coupled_ < n_ ? first_coupled_ : n_, j);
  const DecoupledRow* bottom = bottoms_[bank_].data();
  Triple z{Pair::Zero(), Pair::Zero(), Pair::Zero()};  // z of the previous row
  for (int i = 0; i < c; ++i) {  // forward over the decoupled rows
    double* bi = b.col(i).data();
    Triple y = first_read(i, bi);
    if (i > 0) subtract(y, product(rows()[i - 1].k, z));
    z = y;
    store_inverse_product(bi, rows()[i].m_inv, y);
  }
  // The coupled rows (and a coupled junction) by pairs of entries (0 1, 2 3, 4 5): b's
  // columns are contiguous. extra: the backward rows' term at the junction, by pairs.
  Pair zp[3] = {Pair::Zero(), Pair::Zero(), Pair::Zero()};  // z of the previous coupled row
  auto coupled_forward = [&](int i, const CoupledRow& row, const Pair* extra) {
    const std::size_t ui = static_cast<std::size_t>(i);
    double* bi = b.col(i).data();
    Pair zi[3];
    if (kZmpRows && i > 0)  // entries 0 and 3 only
      zi[0] = Pair(bi[0], 0.0), zi[1] = Pair(0.0, bi[3]), zi[2] = Pair::Zero();
    else
      zi[0] = Pair(bi[0], bi[1]), zi[1] = Pair(bi[2], bi[3]), zi[2] = Pair(bi[4], bi[5]);
    if (extra)
      for (int p = 0; p < 3; ++p) zi[p] -= extra[p];
    if (i > 0 && i == c) {  // K_{c,c-1} of the last decoupled row, per axis
      const Triple y = product(rows()[ui - 1].k, z);
      zi[0] -= Pair(y.e0(0), y.e1(0)), zi[1] -= Pair(y.e2(0), y.e0(1));
      zi[2] -= Pair(y.e1(1), y.e2(1));
    } else if (i > 0) {  // the critical path: one 6x6 product
      const Pair* k = coupled_rows_[ui - 1].kc;
      ZMPC_UNROLL
      for (int q = 0; q < 6; ++q) {
        const double zq = lane(zp, q);
        ZMPC_UNROLL
        for (int p = 0; p < 3; ++p) zi[p] -= k[3 * q + p] * zq;
      }
    }
    ZMPC_UNROLL
    for (int p = 0; p < 3; ++p) zp[p] = zi[p];
    Pair wi[3];  // off the critical path
    apply_m_inv(row.ll, row.lt, row.rd, zi, wi);
    ZMPC_UNROLL
    for (int p = 0; p < 3; ++p) bi[2 * p] = wi[p](0), bi[2 * p + 1] = wi[p](1);
  };
  for (int i = c; i < j; ++i)  // forward over the coupled rows: K z = b, w = M^-1 z
    coupled_forward(i, coupled_rows_[static_cast<std::size_t>(i)], nullptr);
  // Backward over the rows after the junction: y_i = b_i - G_{i,i+1} y_{i+1}, v_i = P_i^-1 y_i.
  Triple g{Pair::Zero(), Pair::Zero(), Pair::Zero()};  // y of the next row
  for (int i = n_ - 1; i > j; --i) {
    double* bi = b.col(i).data();
    Triple y = first_read(i, bi);
    if (i + 1 < n_) subtract(y, product(bottom[i + 1].k, g));
    g = y;
    store_inverse_product(bi, bottom[i].m_inv, y);
  }
  // The junction: z_J = b_J - K_{J,J-1} z_{J-1} - G_{J,J+1} y_{J+1}, x_J = M_J^-1 z_J.
  Triple e{Pair::Zero(), Pair::Zero(), Pair::Zero()};  // G_{J,J+1} y_{J+1}
  if (j + 1 < n_) e = product(bottom[j + 1].k, g);
  double* bj = b.col(j).data();
  if (junction_couples) {
    const Pair extra[3] = {Pair(e.e0(0), e.e1(0)), Pair(e.e2(0), e.e0(1)),
                           Pair(e.e1(1), e.e2(1))};
    coupled_forward(j, junction_coupled_rows_[bank_], extra);
  } else {  // the rows before are decoupled too
    Triple y = first_read(j, bj);
    subtract(y, e);
    if (j > 0) subtract(y, product(rows()[j - 1].k, z));
    store_inverse_product(bj, junction_rows_[bank_].m_inv, y);
  }
  // Backward over the coupled rows before the junction: x = w - K^T x'.
  Pair xn[3] = {Pair(bj[0], bj[1]), Pair(bj[2], bj[3]), Pair(bj[4], bj[5])};  // x of the next
  for (int i = j - 1; i >= c; --i) {
    double* bi = b.col(i).data();
    Pair x[3] = {Pair(bi[0], bi[1]), Pair(bi[2], bi[3]), Pair(bi[4], bi[5])};
    const Pair* k = coupled_rows_[static_cast<std::size_t>(i)].kr;
    ZMPC_UNROLL
    for (int r = 0; r < 6; ++r) {
      const double xr = lane(xn, r);
      ZMPC_UNROLL
      for (int p = 0; p < 3; ++p) x[p] -= k[3 * r + p] * xr;
    }
    ZMPC_UNROLL
    for (int p = 0; p < 3; ++p) bi[2 * p] = x[p](0), bi[2 * p + 1] = x[p](1), xn[p] = x[p];
  }
  // Outwards over the decoupled rows: x = w - K^T x' before the junction (row c, coupled or
  // the junction, is final), x = v - G^T x' after it.
  Triple x{Pair::Zero(), Pair::Zero(), Pair::Zero()};  // x of the neighbour towards J
  if (c > 0) x = load_triple(b.col(c).data());
  for (int i = c - 1; i >= 0; --i) {
    double* bi = b.col(i).data();
    Triple y = load_triple(bi);
    subtract(y, product_transposed(rows()[i].k, x));
    store_triple(bi, y);
    x = y;
  }
  x = load_triple(bj);
  for (int i = j + 1; i < n_; ++i) {
    double* bi = b.col(i).data();
    Triple y = load_triple(bi);
    subtract(y, product_transposed(bottom[i].k, x));
    store_triple(bi, y);
    x = y;
  }
}

namespace {
// The block-diagonal 6x6 of a decoupled row's symmetric pair (upper triangle per axis).
Matrix6 decoupled_block(const Eigen::Array2d* p) {
  Matrix6 q = Matrix6::Zero();
  for (int ax = 0; ax < 2; ++ax) {
    const int o = 3 * ax;
    const int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) q(o + r, o + c) = p[idx[r][c]](ax);
  }
  return q;
}
}  // namespace

Matrix6 BlockTridiagonalSchur::q_block(int i) const {
  Matrix6 q = Matrix6::Zero();
  if (i == 0 || i > junction_[bank_]) return q;  // after the junction: R_i instead
  const std::size_t up_row = static_cast<std::size_t>(i - 1);
  if (!coupled(i - 1)) return decoupled_block(rows()[up_row].q_next);
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) q(r, c) = q(c, r) = coupled_rows_[up_row].q_next[up(r, c)];
  return q;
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

Matrix6 BlockTridiagonalSchur::r_block(int i) const {
  if (i + 1 >= n_ || i < junction_[bank_]) return Matrix6::Zero();
  return decoupled_block(bottoms_[bank_][static_cast<std::size_t>(i) + 1].q_next);
}

Eigen::MatrixXd BlockTridiagonalSchur::dense_factor() const {
  // F = T D^(1/2): F_ii = chol(D_i) (per axis on decoupled rows), F_{i+1,i} = K_{i+1,i} F_ii
  // before the junction, F_{i-1,i} = G_{i-1,i} F_ii after it (eq. 5.19).
  const int j = junction_[bank_];
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(6 * n_, 6 * n_);
  for (int i = 0; i < n_; ++i) {
    const std::size_t ui = static_cast<std::size_t>(i);
    const Matrix6 m = diagonal_block(i) - q_block(i) - r_block(i);  // D_i (eq. 5.12, 5.18)
    if (i == j ? junction_coupled_[bank_] : i < j && coupled(i)) {
      const Matrix6 li = m.llt().matrixL();
      l.block<6, 6>(6 * i, 6 * i) = li;
      if (i < j) {  // F_{i+1,i} = K_{i+1,i} F_ii
        Matrix6 k;
        for (int r = 0; r < 6; ++r)
          for (int q = 0; q < 6; ++q) k(r, q) = coupled_rows_[ui].kc[3 * q + r / 2](r % 2);
        l.block<6, 6>(6 * (i + 1), 6 * i) = k * li;
      }
      continue;
    }
    for (int ax = 0; ax < 2; ++ax) {
      const Matrix3 mm = m.block<3, 3>(3 * ax, 3 * ax);
      const Matrix3 li = mm.llt().matrixL();
      l.block<3, 3>(6 * i + 3 * ax, 6 * i + 3 * ax) = li;
      if (i == j) continue;
      const Pair* g = i < j ? rows()[ui].k : bottoms_[bank_][ui].k;
      Matrix3 k;
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) k(r, q) = g[3 * r + q](ax);
      const int other = i < j ? i + 1 : i - 1;  // K_{i+1,i} below, G_{i-1,i} above
      l.block<3, 3>(6 * other + 3 * ax, 6 * i + 3 * ax) = k * li;
    }
  }
  return l;
}

}  // namespace zmpc
