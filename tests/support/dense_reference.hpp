#pragma once
// An independent dense reference: the QP condensed onto the 2N jerks (states eliminated by
// simulation), with the bounds of a given working set as equalities, solved by a dense LU
// of its KKT system. Its multipliers certify (or refute) optimality of that working set.
// Footstep variables (eq. 7.1) join the jerks as variables (u, s).

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc::test {

struct DenseReference {
  Solution solution;  ///< all fields, lambda by the backward recursion of stationarity
  double objective = 0.0;
  /// min over the working set (footstep shift bounds included) of mu (lower) and -mu
  /// (upper): >= 0 when the set is optimal.
  double min_signed_multiplier = 0.0;
  /// max violation of the bounds that are not in the working set.
  double max_free_violation = 0.0;
};

DenseReference solve_with_fixed_bounds(const Problem& problem, const ActiveSet& working);

}  // namespace zmpc::test
