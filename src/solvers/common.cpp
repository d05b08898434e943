#include "zmpc/solvers/common.hpp"

#include <algorithm>

namespace zmpc {

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::solved: return "solved";
    case SolveStatus::iteration_limit: return "iteration_limit";
    case SolveStatus::numerical_failure: return "numerical_failure";
    case SolveStatus::invalid_problem: return "invalid_problem";
    case SolveStatus::not_run: return "not_run";
  }
  return "unknown";
}

int ActiveSet::count() const {
  const auto active = [](BoundState b) { return b != BoundState::free; };
  return static_cast<int>(std::count_if(state.begin(), state.end(), active) +
                          std::count_if(footstep_state.begin(), footstep_state.end(), active));
}

void ActiveSet::drop_footsteps(int count, int footsteps) {
  const std::size_t old_size = footstep_state.size();
  const std::size_t new_size = 2 * static_cast<std::size_t>(std::max(footsteps, 0));
  const std::size_t offset = 2 * static_cast<std::size_t>(std::max(count, 0));
  if (new_size > old_size) footstep_state.resize(new_size, BoundState::free);
  for (std::size_t i = 0; i < new_size; ++i)
    footstep_state[i] = i + offset < old_size ? footstep_state[i + offset] : BoundState::free;
  footstep_state.resize(new_size);
}

void ActiveSet::shift(int shift, int n) {
  const std::size_t old_size = state.size(), new_size = 2 * static_cast<std::size_t>(n);
  if (shift < 0) {  // backwards: needs a copy (never used in the control loop)
    std::vector<BoundState> old = state;
    state.assign(new_size, BoundState::free);
    for (std::size_t i = 0; i < new_size; ++i) {
      const std::ptrdiff_t from = static_cast<std::ptrdiff_t>(i) + 2 * shift;
      if (from >= 0 && static_cast<std::size_t>(from) < old_size) state[i] = old[from];
    }
    return;
  }
  // Forward: entry i takes entry i + 2 shift, read before it is overwritten.
  if (new_size > old_size) state.resize(new_size, BoundState::free);
  const std::size_t offset = 2 * static_cast<std::size_t>(shift);
  for (std::size_t i = 0; i < new_size; ++i)
    state[i] = i + offset < old_size ? state[i + offset] : BoundState::free;
  state.resize(new_size);
}

void ActiveSet::remap(const std::vector<int>& from) {
  const std::size_t old_samples = state.size() / 2, n = from.size();
  if (n > old_samples) state.resize(2 * n, BoundState::free);
  // In order: entry k reads entry from[k] >= k, which is not yet overwritten.
  for (std::size_t k = 0; k < n; ++k) {
    const int f = from[k];
    const bool usable = f >= static_cast<int>(k) && static_cast<std::size_t>(f) < old_samples;
    for (std::size_t a = 0; a < 2; ++a)
      state[2 * k + a] = usable ? state[2 * static_cast<std::size_t>(f) + a] : BoundState::free;
  }
  state.resize(2 * n);
}

}  // namespace zmpc
