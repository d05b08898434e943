#pragma once
// What every solver shares: the outcome of a solve, its info, and the active set used to
// hot-start the next control step.

#include <cstdint>
#include <vector>

#include "zmpc/model/kkt.hpp"

namespace zmpc {

/// How a solve ended. Bad input is reported as invalid_problem (with a message in the
/// info), never thrown from solve().
enum class SolveStatus {
  solved,             ///< converged to the tolerances of the settings
  iteration_limit,    ///< the iteration budget ran out; the solution is the best feasible point
  numerical_failure,  ///< a factorisation broke down or a non-finite number appeared
  invalid_problem,    ///< check_problem() failed or N exceeds the capacity
  not_run,            ///< no solve yet
};
const char* to_string(SolveStatus status);

/// The state of the two ZMP bounds of one sample, per axis of its support rectangle.
enum class BoundState : std::int8_t { free = 0, lower = 1, upper = 2 };

/// A working set: for sample k (column k-1) and rectangle axis a (row a), which bound is
/// fixed. Carried from one control step to the next to hot-start the active-set solver.
struct ActiveSet {
  std::vector<BoundState> state;  ///< 2 per sample: [2*(k-1)] axis x, [2*(k-1)+1] axis y
  /// The shift bounds of the footstep variables: [2*i + a] for footstep i, axis a of its
  /// frame. Empty, or 2 per footstep variable of the problem (else ignored by a hot start).
  std::vector<BoundState> footstep_state;

  void reset(int n, int footsteps = 0) {
    state.assign(2 * static_cast<std::size_t>(n), BoundState::free);
    footstep_state.assign(2 * static_cast<std::size_t>(footsteps), BoundState::free);
  }
  int footsteps() const { return static_cast<int>(footstep_state.size() / 2); }
  BoundState& footstep(int i, int axis) {
    return footstep_state[2 * static_cast<std::size_t>(i) + axis];
  }
  BoundState footstep(int i, int axis) const {
    return footstep_state[2 * static_cast<std::size_t>(i) + axis];
  }
  int samples() const { return static_cast<int>(state.size() / 2); }
  BoundState& at(int k, int axis) { return state[2 * static_cast<std::size_t>(k - 1) + axis]; }
  BoundState at(int k, int axis) const {
    return state[2 * static_cast<std::size_t>(k - 1) + axis];
  }
  int count() const;
  /// The active set of the next control step: sample k takes the state of sample
  /// k + shift, the last samples become free; keeps n samples. Allocates only if n grows.
  /// The footstep states are kept (see drop_footsteps).
  void shift(int shift, int n);
  /// The active set of the next control step by a sample map (walking::match_samples):
  /// sample k takes the state of sample from[k-1] + 1; it is free when from[k-1] is -1, or
  /// earlier than k - 1 (its entry would already be overwritten: a window moving forward
  /// never maps back). Keeps from.size() samples; allocates only if that grows.
  void remap(const std::vector<int>& from);
  /// When the first `count` footstep variables are gone (their feet landed): footstep i
  /// takes the state of i + count; keeps `footsteps` entries, new ones free.
  void drop_footsteps(int count, int footsteps);
};

/// Solver statistics, common to all solvers (fields a solver does not use stay zero).
struct SolveInfo {
  SolveStatus status = SolveStatus::not_run;
  int iterations = 0;         ///< active set: EQP solves; interior point: Newton steps
  int added = 0;              ///< active set: constraints added to the working set
  int removed = 0;            ///< active set: constraints removed from the working set
  int active_set_size = 0;    ///< bounds active at the returned point
  double objective = 0.0;     ///< f of eq. (2.1), constant term included
  double solve_time_us = 0.0; ///< wall time of solve()
  KktResiduals kkt;           ///< of the returned point, when the solver checks them
  const char* message = "";   ///< why, when status is invalid_problem or numerical_failure
};

}  // namespace zmpc
