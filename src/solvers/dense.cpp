#include "zmpc/solvers/dense.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "goldfarb_idnani.hpp"

namespace zmpc {
namespace {

using Clock = std::chrono::steady_clock;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Rot2 = Eigen::Matrix2d;

double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

// A^T y for one axis (A of eq. 1.3): (y0, T y0 + y1, a13 y0 + T y1 + y2).
Vector3 a_transpose_times(const SampleDynamics& d, const Vector3& y) {
  return {y(0), d.T * y(0) + y(1), d.a13 * y(0) + d.T * y(1) + y(2)};
}

Rot2 rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Rot2 r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

void DenseSettings::validate() const {
  auto fail = [](const char* field, double v, const char* what) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "DenseSettings.%s = %.17g: %s", field, v, what);
    throw std::invalid_argument(buf);
  };
  if (max_iterations < 1) fail("max_iterations", max_iterations, "must be positive");
  if (!(feasibility_tolerance >= 0.0) || !std::isfinite(feasibility_tolerance))
    fail("feasibility_tolerance", feasibility_tolerance, "must be finite and >= 0");
  if (!(dependence_tolerance >= 0.0) || !(dependence_tolerance < 1.0))
    fail("dependence_tolerance", dependence_tolerance, "must be in [0, 1)");
  if (refinement_steps < 0 || refinement_steps > 100)
    fail("refinement_steps", refinement_steps, "must be in [0, 100]");
  if (!(kkt_tolerance > 0.0) || std::isnan(kkt_tolerance))
    fail("kkt_tolerance", kkt_tolerance, "must be positive");
}

struct DenseSolver::Workspace {
  DenseSettings settings;
  int capacity = 0;
  int footstep_capacity = 0;
  int n = 0;  // samples of the QP formed last
  int m = 0;  // footstep variables of the QP formed last
  int nv() const { return 2 * n + 2 * m; }  // variables (u, s) = rows (eq. D.20)
  std::vector<double> h_buf, c_buf, g_buf, lower_buf, upper_buf;  // H, C, g, bounds
  std::vector<double> rho_buf, distance_buf;  // residuals for the refinement (eq. D.19)
  double constant = 0.0;
  std::vector<SampleDynamics> dyn;  // dyn[k]: the interval from sample k to k+1
  Matrix3X gamma;                   // column i: Gamma_{j+1,i} during the forward sweep
  Matrix3X sb;                      // column j: S_{j+1} B_j (eq. D.6)
  Matrix6X free;                    // column k-1: the free response Phi_k x_0 (eq. D.7)
  GoldfarbIdnani gi;
  Solution solution;
  ActiveSet active;
  SolveInfo info;
  char kkt_message[256] = {};  // the KKT self-check's message
  DenseInfo dense;
  ProblemError error;

  Eigen::Map<Eigen::MatrixXd> H() { return {h_buf.data(), nv(), nv()}; }
  Eigen::Map<Eigen::MatrixXd> C() { return {c_buf.data(), nv(), nv()}; }
  Eigen::Map<Eigen::VectorXd> vec(std::vector<double>& v) { return {v.data(), nv()}; }

  SolveStatus fail(SolveStatus s, const char* message) {
    info = SolveInfo{};
    info.status = s;
    info.message = message;
    return s;
  }
  SolveStatus form(const Problem& p);
  void recover(const Problem& p);
  void residuals(const Problem& p);
};

// Condensing, docs/dense.md Sec. 2.
SolveStatus DenseSolver::Workspace::form(const Problem& p) {
  error = check_problem(p);
  if (!error.ok) return fail(SolveStatus::invalid_problem, error.message);
  if (p.size() > capacity) {
    std::snprintf(error.message, sizeof error.message,
                  "preview.size = %d: exceeds the capacity %d of the dense solver", p.size(),
                  capacity);
    return fail(SolveStatus::invalid_problem, error.message);
  }
  if (p.footstep_count() > footstep_capacity) {
    std::snprintf(error.message, sizeof error.message,
                  "footsteps.size = %d: exceeds the footstep capacity %d of the dense solver",
                  p.footstep_count(), footstep_capacity);
    return fail(SolveStatus::invalid_problem, error.message);
  }
  n = p.size();
  m = p.footstep_count();
  const int N = n, M = m, ns = 2 * N;  // s_i is variable ns + 2 i (eq. D.20)
  const Weights& w = p.weights;
  const Vector3 q_diag(w.zmp, w.velocity, w.acceleration);  // Q of eq. (D.3)
  for (int k = 0; k < N; ++k) dyn[static_cast<std::size_t>(k)] = p.dynamics(k);

  // Eq. (D.5): S_N = Q, S_m = Q + A_m^T S_{m+1} A_m; sb_j = S_{j+1} B_j.
  Matrix3 s = q_diag.asDiagonal();
  for (int j = N - 1; j >= 0; --j) {
    sb.col(j) = s * dyn[static_cast<std::size_t>(j)].B();
    if (j > 0) {
      const Matrix3 a = dyn[static_cast<std::size_t>(j)].A();
      s = a.transpose() * s * a;
      s.diagonal() += q_diag;
    }
  }

  // Forward sweep, eq. (D.2) and (D.6): after step j, gamma.col(i) = Gamma_{j+1,i}, i <= j;
  // H1(i,j) = Gamma_{j+1,i}^T S_{j+1} B_j; ZMP row of sample j+1 is gamma.row(0) (eq. D.9).
  auto H = this->H();
  auto Cm = C();
  H.setZero();
  Cm.setZero();
  auto h1 = H.topLeftCorner(N, N);
  for (int j = 0; j < N; ++j) {
    const SampleDynamics& d = dyn[static_cast<std::size_t>(j)];
    if (j > 0) {  // gamma <- A_j gamma: row 0 first, it reads the old rows 1 and 2
      gamma.block(0, 0, 1, j) += d.T * gamma.block(1, 0, 1, j) + d.a13 * gamma.block(2, 0, 1, j);
      gamma.block(1, 0, 1, j) += d.T * gamma.block(2, 0, 1, j);
    }
    gamma.col(j) = d.B();
    h1.col(j).head(j + 1).noalias() = gamma.leftCols(j + 1).transpose() * sb.col(j);
    h1(j, j) += w.jerk;
    const double ct = std::cos(p.preview[static_cast<std::size_t>(j)].theta);
    const double st = std::sin(p.preview[static_cast<std::size_t>(j)].theta);
    // (R^T z)_0 = c z_x + s z_y, (R^T z)_1 = -s z_x + c z_y.
    Cm.block(2 * j, 0, 1, j + 1) = ct * gamma.block(0, 0, 1, j + 1);
    Cm.block(2 * j, N, 1, j + 1) = st * gamma.block(0, 0, 1, j + 1);
    Cm.block(2 * j + 1, 0, 1, j + 1) = -st * gamma.block(0, 0, 1, j + 1);
    Cm.block(2 * j + 1, N, 1, j + 1) = ct * gamma.block(0, 0, 1, j + 1);
    // Footstep couplings of sample j+1 (eq. D.21, D.23): z_{j+1} = zf + zeta u per axis,
    // shift = sum a R_i s_i.
    for (const FootstepShare& f : p.preview[static_cast<std::size_t>(j)].footsteps) {
      if (f.index < 0) continue;
      const Rot2 ri = rotation(p.footsteps[static_cast<std::size_t>(f.index)].theta);
      const int col = ns + 2 * f.index;
      // H_us += -w_zmp a zeta^T R_i(axis, :) (upper block; mirrored below).
      for (int axis = 0; axis < 2; ++axis)
        for (int c = 0; c < 2; ++c) {
          const double coef = -w.zmp * f.share * ri(axis, c);
          for (int i = 0; i <= j; ++i) H(axis * N + i, col + c) += coef * gamma(0, i);
        }
      // C rows of sample j+1, s columns: -a R_k^T R_i.
      Rot2 rk;
      rk << ct, -st, st, ct;
      Cm.block(2 * j, col, 2, 2) -= f.share * (rk.transpose() * ri);
    }
  }
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < j; ++i) h1(j, i) = h1(i, j);
  H.block(N, N, N, N) = H.topLeftCorner(N, N);
  // H_ss, eq. (D.22): sum_k w_zmp P_k^T P_k + diag(mu_i); the s rows of H_us mirrored.
  for (int k = 1; k <= N && M > 0; ++k) {
    const auto& shares = p.preview[static_cast<std::size_t>(k - 1)].footsteps;
    for (const FootstepShare& f : shares) {
      if (f.index < 0) continue;
      const Rot2 ri = rotation(p.footsteps[static_cast<std::size_t>(f.index)].theta);
      for (const FootstepShare& f2 : shares) {
        if (f2.index < 0) continue;
        const Rot2 r2 = rotation(p.footsteps[static_cast<std::size_t>(f2.index)].theta);
        H.block(ns + 2 * f.index, ns + 2 * f2.index, 2, 2) +=
            w.zmp * f.share * f2.share * (ri.transpose() * r2);
      }
    }
  }
  for (int i = 0; i < M; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    H(ns + 2 * i, ns + 2 * i) += f.weight;
    H(ns + 2 * i + 1, ns + 2 * i + 1) += f.weight;
  }
  if (M > 0) H.block(ns, 0, 2 * M, ns) = H.block(0, ns, ns, 2 * M).transpose();

  // Free response, eq. (D.7), and the constant, eq. (D.8).
  Vector6 x = p.initial.stacked();
  constant = 0.0;
  for (int k = 1; k <= N; ++k) {
    const SampleDynamics& d = dyn[static_cast<std::size_t>(k - 1)];
    x.head<3>() = d.step(x.head<3>(), 0.0);
    x.tail<3>() = d.step(x.tail<3>(), 0.0);
    free.col(k - 1) = x;
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    constant += 0.5 * w.zmp * (Vector2(x(0), x(3)) - q.zmp_ref).squaredNorm() +
                0.5 * w.velocity * (x(1) * x(1) + x(4) * x(4)) +
                0.5 * w.acceleration * (x(2) * x(2) + x(5) * x(5));
  }
  // Gradient, eq. (D.7): p_k = r_k + A_k^T p_{k+1}, g_{k-1} = B_{k-1}^T p_k per axis.
  auto g = vec(g_buf);
  Vector3 px = Vector3::Zero(), py = Vector3::Zero();
  for (int k = N; k >= 1; --k) {
    const Vector6 xf = free.col(k - 1);
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    Vector3 rx = q_diag.cwiseProduct(xf.head<3>()), ry = q_diag.cwiseProduct(xf.tail<3>());
    rx(0) -= w.zmp * q.zmp_ref.x();
    ry(0) -= w.zmp * q.zmp_ref.y();
    if (k < N) {
      px = rx + a_transpose_times(dyn[static_cast<std::size_t>(k)], px);
      py = ry + a_transpose_times(dyn[static_cast<std::size_t>(k)], py);
    } else {
      px = rx, py = ry;
    }
    const Vector3 b = dyn[static_cast<std::size_t>(k - 1)].B();
    g(k - 1) = b.dot(px);
    g(N + k - 1) = b.dot(py);
  }
  // Gradient in s, eq. (D.22): -w_zmp sum_k a_ki R_i^T (zf_k - zref_k).
  for (int i = 0; i < 2 * M; ++i) g(ns + i) = 0.0;
  for (int k = 1; k <= N && M > 0; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const Vector2 e = Vector2(free(0, k - 1), free(3, k - 1)) - q.zmp_ref;
    for (const FootstepShare& f : q.footsteps) {
      if (f.index < 0) continue;
      const Rot2 ri = rotation(p.footsteps[static_cast<std::size_t>(f.index)].theta);
      g.segment<2>(ns + 2 * f.index) -= w.zmp * f.share * (ri.transpose() * e);
    }
  }
  // Bounds, eq. (D.9): zmp_min - R^T z_free <= C u <= zmp_max - R^T z_free.
  auto lo = vec(lower_buf), up = vec(upper_buf);
  for (int k = 1; k <= N; ++k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double ct = std::cos(q.theta), st = std::sin(q.theta);
    const double zx = free(0, k - 1), zy = free(3, k - 1);
    const Vector2 local(ct * zx + st * zy, -st * zx + ct * zy);
    for (int a = 0; a < 2; ++a) {
      lo(2 * (k - 1) + a) = q.zmp_min(a) - local(a);
      up(2 * (k - 1) + a) = q.zmp_max(a) - local(a);
    }
  }
  // Shift bounds, eq. (D.23): rows ns + 2i + a are s_i(a) itself.
  for (int i = 0; i < M; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    for (int a = 0; a < 2; ++a) {
      Cm(ns + 2 * i + a, ns + 2 * i + a) = 1.0;
      lo(ns + 2 * i + a) = f.shift_min(a);
      up(ns + 2 * i + a) = f.shift_max(a);
    }
  }
  return SolveStatus::solved;
}

// States from the jerks, multipliers (eq. D.16, D.17), active set; docs/dense.md Sec. 4.
void DenseSolver::Workspace::recover(const Problem& p) {
  const int N = n, M = m, ns = 2 * N;
  if (solution.size() != N || solution.jerk.cols() != N || solution.footstep_count() != M)
    solution.resize(N, M);
  active.state.assign(2 * static_cast<std::size_t>(N), BoundState::free);
  active.footstep_state.assign(2 * static_cast<std::size_t>(M), BoundState::free);
  const auto u = gi.x();
  const auto nu = gi.row_multipliers();
  auto to_state = [](GoldfarbIdnani::Side side) {
    return side == GoldfarbIdnani::Side::lower   ? BoundState::lower
           : side == GoldfarbIdnani::Side::upper ? BoundState::upper
                                                 : BoundState::free;
  };
  for (int i = 0; i < M; ++i)
    for (int a = 0; a < 2; ++a) {
      const int row = ns + 2 * i + a;
      solution.footstep_shift(a, i) = u(row);
      solution.footstep_multiplier(a, i) = nu(row);  // eq. (D.24)
      active.footstep(i, a) = to_state(gi.side(row));
    }
  Vector6 x = p.initial.stacked();
  for (int k = 1; k <= N; ++k) {
    const SampleDynamics& d = dyn[static_cast<std::size_t>(k - 1)];
    const double ux = u(k - 1), uy = u(N + k - 1);
    solution.jerk.col(k - 1) = Vector2(ux, uy);
    x.head<3>() = d.step(x.head<3>(), ux);
    x.tail<3>() = d.step(x.tail<3>(), uy);
    solution.state.col(k - 1) = x;
    for (int a = 0; a < 2; ++a) {
      const int row = 2 * (k - 1) + a;
      solution.bound_multiplier(a, k - 1) = nu(row);  // eq. (D.16)
      active.state[static_cast<std::size_t>(row)] = to_state(gi.side(row));
    }
  }
  // Eq. (D.17): lambda_k = grad_{x_k} f + A_k^T lambda_{k+1} - Rbar_k mu_k (no A term at N).
  const Weights& w = p.weights;
  const Vector3 q_diag(w.zmp, w.velocity, w.acceleration);
  Vector3 lx = Vector3::Zero(), ly = Vector3::Zero();
  for (int k = N; k >= 1; --k) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const Vector6 xs = solution.state.col(k - 1);
    Vector3 gx = q_diag.cwiseProduct(xs.head<3>()), gy = q_diag.cwiseProduct(xs.tail<3>());
    // The reference moved with the support, eq. (7.1).
    const Vector2 ref =
        q.zmp_ref + (M > 0 ? p.support_shift(k, solution.footstep_shift) : Vector2::Zero());
    gx(0) -= w.zmp * ref.x();
    gy(0) -= w.zmp * ref.y();
    if (k < N) {
      gx += a_transpose_times(dyn[static_cast<std::size_t>(k)], lx);
      gy += a_transpose_times(dyn[static_cast<std::size_t>(k)], ly);
    }
    const double ct = std::cos(q.theta), st = std::sin(q.theta);
    const double m0 = solution.bound_multiplier(0, k - 1), m1 = solution.bound_multiplier(1, k - 1);
    gx(0) -= ct * m0 - st * m1;  // (R mu)_x
    gy(0) -= st * m0 + ct * m1;  // (R mu)_y
    lx = gx, ly = gy;
    solution.dynamics_multiplier.col(k - 1) << lx, ly;
  }
}

// The residuals of the KKT point for eq. (D.19), from the recomputed states and lambda:
// rho = H u + g - C^T nu, whose entry for u_{k-1} is w_jerk u_{k-1} + B_{k-1}^T lambda_k
// (eq. D.18), and the distance of each active row to its bound, (R^T z_k)_a - bound.
// With footsteps, rho in s_i is the stationarity of eq. (7.4) and the rows of sample k
// measure R_k^T (z_k - shift_k); the shift rows s_i - bound.
void DenseSolver::Workspace::residuals(const Problem& p) {
  const int N = n, M = m, ns = 2 * N;
  auto rho = vec(rho_buf), dist = vec(distance_buf);
  for (int i = 0; i < M; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    rho.segment<2>(ns + 2 * i) =
        f.weight * solution.footstep_shift.col(i) - solution.footstep_multiplier.col(i);
    for (int a = 0; a < 2; ++a) {
      const int row = ns + 2 * i + a;
      const GoldfarbIdnani::Side side = gi.side(row);
      const double v = solution.footstep_shift(a, i);
      dist(row) = side == GoldfarbIdnani::Side::lower   ? v - f.shift_min(a)
                  : side == GoldfarbIdnani::Side::upper ? v - f.shift_max(a)
                                                        : 0.0;
    }
  }
  for (int k = 1; k <= N; ++k) {
    const Vector3 b = dyn[static_cast<std::size_t>(k - 1)].B();
    const auto lambda = solution.dynamics_multiplier.col(k - 1);
    rho(k - 1) = p.weights.jerk * solution.jerk(0, k - 1) + b.dot(lambda.head<3>());
    rho(N + k - 1) = p.weights.jerk * solution.jerk(1, k - 1) + b.dot(lambda.tail<3>());
    const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
    const double ct = std::cos(q.theta), st = std::sin(q.theta);
    const Vector2 shift =
        M > 0 ? p.support_shift(k, solution.footstep_shift) : Vector2::Zero();
    const double zx = solution.state(0, k - 1) - shift.x();
    const double zy = solution.state(3, k - 1) - shift.y();
    const Vector2 local(ct * zx + st * zy, -st * zx + ct * zy);
    if (M > 0) {  // this sample's terms of eq. (7.4)
      const Vector2 mu = solution.bound_multiplier.col(k - 1);
      const Vector2 e = p.weights.zmp * (solution.zmp(k) - q.zmp_ref - shift);
      const Vector2 t = Vector2(ct * mu.x() - st * mu.y(), st * mu.x() + ct * mu.y()) - e;
      for (const FootstepShare& f : q.footsteps) {
        if (f.index < 0) continue;
        const Rot2 ri = rotation(p.footsteps[static_cast<std::size_t>(f.index)].theta);
        rho.segment<2>(ns + 2 * f.index) += f.share * (ri.transpose() * t);
      }
    }
    for (int a = 0; a < 2; ++a) {
      const int row = 2 * (k - 1) + a;
      const GoldfarbIdnani::Side side = gi.side(row);
      dist(row) = side == GoldfarbIdnani::Side::lower   ? local(a) - q.zmp_min(a)
                  : side == GoldfarbIdnani::Side::upper ? local(a) - q.zmp_max(a)
                                                        : 0.0;
    }
  }
}

DenseSolver::DenseSolver(int max_samples, DenseSettings settings, int max_footsteps)
    : work_(std::make_unique<Workspace>()) {
  if (max_samples < 1 || max_samples > kMaxSamples)
    throw std::invalid_argument("DenseSolver max_samples = " + std::to_string(max_samples) +
                                ": must be in [1, " + std::to_string(kMaxSamples) +
                                "] (the dense matrices grow like N^2)");
  if (max_footsteps < 0 || max_footsteps > ProblemLimits{}.max_footsteps)
    throw std::invalid_argument("DenseSolver max_footsteps = " + std::to_string(max_footsteps) +
                                ": must be in [0, " +
                                std::to_string(ProblemLimits{}.max_footsteps) + "]");
  settings.validate();
  Workspace& wk = *work_;
  wk.settings = settings;
  wk.capacity = max_samples;
  wk.footstep_capacity = max_footsteps;
  const std::size_t n =
      2 * static_cast<std::size_t>(max_samples) + 2 * static_cast<std::size_t>(max_footsteps);
  wk.h_buf.assign(n * n, 0.0);
  wk.c_buf.assign(n * n, 0.0);
  wk.g_buf.assign(n, 0.0);
  wk.lower_buf.assign(n, 0.0);
  wk.upper_buf.assign(n, 0.0);
  wk.rho_buf.assign(n, 0.0);
  wk.distance_buf.assign(n, 0.0);
  wk.dyn.resize(static_cast<std::size_t>(max_samples));
  wk.gamma.setZero(3, max_samples);
  wk.sb.setZero(3, max_samples);
  wk.free.setZero(6, max_samples);
  wk.gi = GoldfarbIdnani(static_cast<int>(n), static_cast<int>(n));
  wk.active.state.reserve(2 * static_cast<std::size_t>(max_samples));
  wk.active.footstep_state.reserve(2 * static_cast<std::size_t>(max_footsteps));
  wk.solution.resize(0);
}

DenseSolver::~DenseSolver() = default;
DenseSolver::DenseSolver(DenseSolver&&) noexcept = default;
DenseSolver& DenseSolver::operator=(DenseSolver&&) noexcept = default;

SolveStatus DenseSolver::form(const Problem& problem) {
  Workspace& wk = *work_;
  const auto t0 = Clock::now();
  const SolveStatus s = wk.form(problem);
  wk.dense = DenseInfo{};
  wk.dense.form_time_us = microseconds(t0, Clock::now());
  if (s == SolveStatus::solved) wk.info = SolveInfo{};  // formed, not solved: not_run
  return s;
}

SolveStatus DenseSolver::solve(const Problem& problem) {
  Workspace& wk = *work_;
  wk.dense = DenseInfo{};
  const auto t0 = Clock::now();
  const SolveStatus formed = wk.form(problem);
  const auto t1 = Clock::now();
  wk.dense.form_time_us = microseconds(t0, t1);
  if (formed != SolveStatus::solved) return formed;

  GoldfarbIdnaniSettings gs;
  gs.max_iterations = wk.settings.max_iterations;
  gs.feasibility_tolerance = wk.settings.feasibility_tolerance;
  gs.dependence_tolerance = wk.settings.dependence_tolerance;
  const GoldfarbIdnani::Status gst =
      wk.gi.solve(wk.H(), wk.vec(wk.g_buf), wk.C(), wk.vec(wk.lower_buf),
                  wk.vec(wk.upper_buf), gs);
  const auto t2 = Clock::now();
  wk.recover(problem);
  if (gst == GoldfarbIdnani::Status::optimal) {
    for (int step = 0; step < wk.settings.refinement_steps; ++step) {
      wk.residuals(problem);
      wk.gi.refine(wk.vec(wk.rho_buf), wk.vec(wk.distance_buf));
      wk.recover(problem);
    }
  }

  SolveInfo& info = wk.info;
  info = SolveInfo{};
  switch (gst) {
    case GoldfarbIdnani::Status::optimal: info.status = SolveStatus::solved; break;
    case GoldfarbIdnani::Status::iteration_limit:
      info.status = SolveStatus::iteration_limit;
      info.message = "iteration limit reached (the point is dual feasible, maybe not primal)";
      break;
    case GoldfarbIdnani::Status::infeasible:
    case GoldfarbIdnani::Status::numerical_failure:
      info.status = SolveStatus::numerical_failure;
      info.message = wk.gi.message();
      break;
  }
  info.iterations = wk.gi.iterations();
  info.added = wk.gi.added();
  info.removed = wk.gi.dropped();
  info.active_set_size = wk.gi.active_count();
  info.objective = objective(problem, wk.solution);
  if (wk.settings.check_kkt && info.status == SolveStatus::solved) {
    info.kkt = compute_kkt_residuals(problem, wk.solution);
    const double worst = info.kkt.max_relative();
    if (!(worst <= wk.settings.kkt_tolerance)) {
      std::snprintf(wk.kkt_message, sizeof wk.kkt_message,
                    "the KKT residual %.3g of the result exceeds kkt_tolerance (stationarity "
                    "%.3g, dynamics %.3g, bounds %.3g): the condensed problem is too "
                    "ill-conditioned",
                    worst, info.kkt.stationarity_relative, info.kkt.dynamics_relative,
                    info.kkt.bound_violation);
      info.message = wk.kkt_message;
      info.status = SolveStatus::numerical_failure;
    }
  }
  const auto t3 = Clock::now();
  wk.dense.qp_time_us = microseconds(t1, t2);
  wk.dense.recover_time_us = microseconds(t2, t3);
  info.solve_time_us = microseconds(t0, t3);
  return info.status;
}

const Solution& DenseSolver::solution() const { return work_->solution; }
const ActiveSet& DenseSolver::active_set() const { return work_->active; }
const SolveInfo& DenseSolver::info() const { return work_->info; }
const DenseInfo& DenseSolver::dense_info() const { return work_->dense; }
const DenseSettings& DenseSolver::settings() const { return work_->settings; }
int DenseSolver::capacity() const { return work_->capacity; }
int DenseSolver::footstep_capacity() const { return work_->footstep_capacity; }

DenseSolver::ConstMatrixMap DenseSolver::hessian() const {
  return {work_->h_buf.data(), work_->nv(), work_->nv()};
}
DenseSolver::ConstVectorMap DenseSolver::gradient() const {
  return {work_->g_buf.data(), work_->nv()};
}
double DenseSolver::constant() const { return work_->constant; }
DenseSolver::ConstMatrixMap DenseSolver::constraint_matrix() const {
  return {work_->c_buf.data(), work_->nv(), work_->nv()};
}
DenseSolver::ConstVectorMap DenseSolver::constraint_lower() const {
  return {work_->lower_buf.data(), work_->nv()};
}
DenseSolver::ConstVectorMap DenseSolver::constraint_upper() const {
  return {work_->upper_buf.data(), work_->nv()};
}

}  // namespace zmpc
