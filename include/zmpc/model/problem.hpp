#pragma once
// One preview window of the walking QP (docs/formulation.md, Sec. 2).
//
// Samples are numbered k = 1..N; preview[k-1] holds what belongs to sample k: the length
// T of the interval from sample k-1 to sample k, the height h_k = c^z_k / g at sample k, the
// angle theta_k of the support rectangle in force at sample k, the reference ZMP, and the
// bounds zmp_min <= R(theta_k)^T z_k <= zmp_max, in world units but along the rectangle's
// axes (the rectangle already offset by its position). Unbounded components take -inf/+inf.
//
// The objective, eq. (2.1):
//   f = sum_{k=0}^{N-1} (w_jerk/2)|u_k|^2
//     + sum_{k=1}^{N} (w_zmp/2)|z_k - zref_k|^2 + (w_velocity/2)|cdot_k|^2
//                     + (w_acceleration/2)|cddot_k|^2
//
// Optional footstep variables (paper Sec. IV-C; docs/formulation.md, Sec. 7): footstep i
// has a shift s_i (in its own frame, angle theta_i), Delta r_i = R(theta_i) s_i in the
// world. A sample governed by footsteps i with shares a_i has its rectangle and its
// reference moved by sum_i a_i Delta r_i (eq. 7.1):
//   zmp_min <= R(theta_k)^T (z_k - sum_i a_i Delta r_i) <= zmp_max,
//   zref_k -> zref_k + sum_i a_i Delta r_i,
// and the objective gains sum_i (mu_i/2)|s_i|^2, with shift_min_i <= s_i <= shift_max_i.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "zmpc/model/lipm.hpp"

namespace zmpc {

struct Weights {
  double zmp = 2000.0;         ///< w_zmp > 0, on |z - zref|^2
  double velocity = 150.0;     ///< w_velocity > 0, on |cdot|^2
  double acceleration = 0.02;  ///< w_acceleration >= 0, on |cddot|^2 (0: solvers regularise)
  double jerk = 1.0;           ///< w_jerk > 0, on |u|^2
};

/// The state at sample 0, in ZMP form, and the height h_0 at which it is measured.
struct InitialState {
  double h = 0.0;
  Vector2 zmp = Vector2::Zero();
  Vector2 velocity = Vector2::Zero();
  Vector2 acceleration = Vector2::Zero();

  /// From the CoM position instead of the ZMP: z = c - h * cddot.
  static InitialState from_com(double h, const Vector2& com, const Vector2& velocity,
                               const Vector2& acceleration) {
    return {h, com - h * acceleration, velocity, acceleration};
  }
  Vector2 com() const { return zmp + h * acceleration; }
  /// The 6-vector (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y).
  Vector6 stacked() const {
    Vector6 x;
    x << zmp.x(), velocity.x(), acceleration.x(), zmp.y(), velocity.y(), acceleration.y();
    return x;
  }
};

/// One footstep whose position the QP may adapt (eq. 7.1-7.3).
struct FootstepVariable {
  double weight = 1000.0;  ///< mu_i > 0: the objective gains (mu_i/2)|s_i|^2
  double theta = 0.0;      ///< the footstep's angle: the frame of s_i and of its bounds [rad]
  /// Kinematic limits on s_i around the planned position; each range must contain 0
  /// (the planned footstep is feasible). Infinite limits are allowed.
  Vector2 shift_min = Vector2::Constant(-0.1);
  Vector2 shift_max = Vector2::Constant(0.1);

  Vector2 world_shift(const Vector2& s) const;  ///< Delta r = R(theta) s
};

/// Which footstep variable moves a sample's support, and by which share of its shift
/// (1 in single support; the interpolation fraction in a double support between feet).
struct FootstepShare {
  int index = -1;      ///< into Problem::footsteps; -1: none
  double share = 0.0;  ///< in (0, 1] when index >= 0
};
inline constexpr int kMaxFootstepsPerSample = 2;
/// The most footstep variables a problem may have: solutions store their shifts inline
/// (no heap), so that a solver's solve() allocates nothing when the count changes.
inline constexpr int kMaxFootstepVariables = 16;

struct PreviewSample {
  double T = 0.02;      ///< length of the interval ending at this sample [s], > 0
  double h = 0.0;       ///< c^z / g at this sample [s^2], > 0
  double theta = 0.0;   ///< support rectangle angle [rad]
  Vector2 zmp_ref = Vector2::Zero();
  Vector2 zmp_min = Vector2::Constant(-1.0);  ///< lower bounds on R(theta)^T z
  Vector2 zmp_max = Vector2::Constant(1.0);   ///< upper bounds on R(theta)^T z
  /// The footstep variables that move this sample's support (unused entries: index -1).
  std::array<FootstepShare, kMaxFootstepsPerSample> footsteps{};
};

struct Problem {
  Weights weights;
  InitialState initial;
  std::vector<PreviewSample> preview;  ///< sample k = 1..N is preview[k-1]
  std::vector<FootstepVariable> footsteps;  ///< optional; empty: the footsteps are fixed

  int size() const { return static_cast<int>(preview.size()); }
  int footstep_count() const { return static_cast<int>(footsteps.size()); }
  /// sum_i a_i Delta r_i for sample k (1..N), world frame, for shifts s (column i: s_i).
  /// Requires every share index of sample k below footstep_count() (check_problem).
  template <typename Shifts>
  Vector2 support_shift(int k, const Shifts& s) const {
    Vector2 d = Vector2::Zero();
    for (const FootstepShare& f : preview[static_cast<std::size_t>(k - 1)].footsteps)
      if (f.index >= 0)
        d += f.share * footsteps[static_cast<std::size_t>(f.index)].world_shift(s.col(f.index));
    return d;
  }
  /// The dynamics of the interval from sample k to k+1, k = 0..N-1.
  SampleDynamics dynamics(int k) const {
    const double h_now = k == 0 ? initial.h : preview[k - 1].h;
    return SampleDynamics::make(preview[k].T, h_now, preview[k].h);
  }
};

/// What is wrong with a problem: the field, the sample index (-1 when none) and the value,
/// with a one-line message. Filled without allocating, so that solvers can report it.
struct ProblemError {
  bool ok = true;
  int sample = -1;
  double value = 0.0;
  char message[192] = {};
};

/// The limits that validation enforces besides finiteness and signs (documented in
/// docs/formulation.md, Sec. 2.3).
struct ProblemLimits {
  int max_samples = 100000;
  int max_footsteps = kMaxFootstepVariables;  ///< footstep variables per problem (at most that)
  double min_T = 1e-5, max_T = 10.0;      ///< [s]
  double min_h = 1e-5, max_h = 10.0;      ///< [s^2] (c^z / g)
  /// |T^3/6 - h T| must exceed this times max(T^3/6, h T): the ZMP must be controllable
  /// within one sample (paper Sec. V-A; docs/formulation.md eq. 4.1), else the jerk to reach it is unbounded.
  double min_relative_b1 = 1e-6;
  double max_abs_coordinate = 1e6;        ///< |zmp|, |velocity|, ... and finite bounds
  double max_weight = 1e12;
};

/// Checks every field; never throws, never allocates.
ProblemError check_problem(const Problem& problem, const ProblemLimits& limits = {});
/// Throws std::invalid_argument with the message of check_problem when the problem is bad.
void validate(const Problem& problem, const ProblemLimits& limits = {});

}  // namespace zmpc
