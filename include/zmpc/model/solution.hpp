#pragma once
// A primal-dual solution of the walking QP, in the world frame (docs/formulation.md, Sec. 2).

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "zmpc/model/problem.hpp"

namespace zmpc {

/// 2 x m, m <= kMaxFootstepVariables, stored inline.
using FootstepColumns =
    Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxFootstepVariables>;

struct Solution {
  /// Column k (k = 0..N-1): the jerk u_k applied from sample k to k+1.
  Eigen::Matrix<double, 2, Eigen::Dynamic> jerk;
  /// Column k-1 (k = 1..N): the ZMP-form state x_k = (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y).
  Eigen::Matrix<double, 6, Eigen::Dynamic> state;
  /// Column k-1: the multiplier of the dynamics x_k = A_{k-1} x_{k-1} + B_{k-1} u_{k-1},
  /// eq. (2.4), with the Lagrangian f + sum lambda_k^T (A x_{k-1} + B u_{k-1} - x_k).
  Eigen::Matrix<double, 6, Eigen::Dynamic> dynamics_multiplier;
  /// Column k-1: mu_k, the multiplier of the bounds on R(theta_k)^T z_k; positive when the
  /// lower bound is active, negative when the upper one is, zero when neither is.
  Eigen::Matrix<double, 2, Eigen::Dynamic> bound_multiplier;
  /// Column i: s_i, the shift of footstep variable i in its own frame (eq. 7.1); the world
  /// shift is Problem::footsteps[i].world_shift(s_i). Empty without footstep variables.
  FootstepColumns footstep_shift;
  /// Column i: nu_i, the multiplier of shift_min_i <= s_i <= shift_max_i (same signs as
  /// bound_multiplier).
  FootstepColumns footstep_multiplier;

  /// Throws std::invalid_argument for more than kMaxFootstepVariables footsteps.
  void resize(int n, int footsteps = 0) {
    if (footsteps < 0 || footsteps > kMaxFootstepVariables)
      throw std::invalid_argument("Solution: footsteps = " + std::to_string(footsteps) +
                                  ": must lie in [0, " + std::to_string(kMaxFootstepVariables) +
                                  "]");
    jerk.setZero(2, n);
    state.setZero(6, n);
    dynamics_multiplier.setZero(6, n);
    bound_multiplier.setZero(2, n);
    footstep_shift.setZero(2, footsteps);
    footstep_multiplier.setZero(2, footsteps);
  }
  int size() const { return static_cast<int>(state.cols()); }
  int footstep_count() const { return static_cast<int>(footstep_shift.cols()); }
  Vector2 zmp(int k) const { return {state(0, k - 1), state(3, k - 1)}; }
  Vector2 velocity(int k) const { return {state(1, k - 1), state(4, k - 1)}; }
  Vector2 acceleration(int k) const { return {state(2, k - 1), state(5, k - 1)}; }
  /// The CoM at sample k, c = z + h_k * cddot (eq. 1.2).
  Vector2 com(const Problem& problem, int k) const {
    return zmp(k) + problem.preview[k - 1].h * acceleration(k);
  }
};

}  // namespace zmpc
