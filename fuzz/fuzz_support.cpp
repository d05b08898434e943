#include "fuzz_support.hpp"

#include <algorithm>

namespace zmpc::fuzz {
namespace {

template <typename M>
bool all_finite(const M& m) {
  return m.allFinite();
}

}  // namespace

void check_outcome(const char* target, const Problem& problem, SolveStatus status,
                   const Solution& solution, const Expect& expect) {
  const ProblemError error = check_problem(problem);
  if (!error.ok) {
    require(status == SolveStatus::invalid_problem, target,
            "check_problem failed but the status is not invalid_problem",
            static_cast<double>(status));
    return;
  }
  require(status == SolveStatus::solved || status == SolveStatus::iteration_limit ||
              status == SolveStatus::numerical_failure,
          target, "a valid problem ended with an unexpected status", static_cast<double>(status));
  if (status == SolveStatus::numerical_failure) return;
  if (status == SolveStatus::iteration_limit && !expect.feasible_at_limit) return;
  require(solution.size() == problem.size(), target, "solution size differs from N",
          solution.size());
  require(all_finite(solution.jerk) && all_finite(solution.state), target,
          "non-finite jerk or state");
  Weights weights = problem.weights;
  if (weights.acceleration == 0.0 && expect.regularization > 0.0)
    weights.acceleration = expect.regularization *
                           std::min({weights.zmp, weights.velocity, weights.jerk});
  const KktResiduals r = compute_kkt_residuals(problem, solution, weights);
  if (status == SolveStatus::solved) {
    require(all_finite(solution.dynamics_multiplier) && all_finite(solution.bound_multiplier),
            target, "solved with non-finite multipliers");
    if (!expect.approximate) {
      require(r.max_relative() <= kKktTolerance, target,
              "solved, but the recomputed relative KKT residual is too large", r.max_relative());
      return;
    }
    require(r.stationarity_relative <= kKktTolerance, target,
            "solved (approximate), but stationarity is violated", r.stationarity_relative);
    require(r.dynamics_relative <= kKktTolerance, target,
            "solved (approximate), but the dynamics are violated", r.dynamics_relative);
    require(r.bound_violation <= kKktTolerance, target,
            "solved (approximate), but the bounds are violated", r.bound_violation);
  } else {
    require(r.dynamics_relative <= kKktTolerance, target,
            "iteration_limit point violates the dynamics", r.dynamics_relative);
    require(r.bound_violation <= kKktTolerance, target,
            "iteration_limit point violates the bounds", r.bound_violation);
  }
}

}  // namespace zmpc::fuzz
