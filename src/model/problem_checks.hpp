#pragma once
// The checks of check_problem (src/model/problem.cpp) in parts, for a solver that validates
// the samples in its own pass over them (ActiveSetSolver::solve: one pass instead of two).
// Internal to the library. A solver that uses them calls check_problem for the message when
// any says no, so that the error is the same.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "zmpc/model/problem.hpp"

namespace zmpc::detail {

/// check_problem's checks before the samples: their count, the weights, the initial state.
bool check_head(ProblemError& e, const Problem& p, const ProblemLimits& lim);
/// Its checks after them: the footstep variables and (shares_used: some sample names one) the
/// samples' shares.
bool check_footsteps(ProblemError& e, const Problem& p, const ProblemLimits& lim,
                     bool shares_used);

// The limits of sample_ok, clamped to the finite range [-DBL_MAX, DBL_MAX]: a comparison with
// them is false for NaN and +-inf, so that no separate isfinite is needed, and for a finite
// value it is the comparison with the limit itself (a NaN limit stays NaN: false).
struct SampleLimits {
  double min_T, max_T, min_h, max_h, max_abs, min_relative_b1;
  explicit SampleLimits(const ProblemLimits& lim)
      : min_T(std::max(lim.min_T, -DBL_MAX)), max_T(std::min(lim.max_T, DBL_MAX)),
        min_h(std::max(lim.min_h, -DBL_MAX)), max_h(std::min(lim.max_h, DBL_MAX)),
        max_abs(std::min(lim.max_abs_coordinate, DBL_MAX)),
        min_relative_b1(lim.min_relative_b1) {}
};

// Every check of one preview sample below at once, without branches on the way (check_problem
// runs inside every solve): true when the sample is valid. It only gates the named checks, so
// it must never pass a sample that they would refuse.
inline bool sample_ok(const PreviewSample& q, const SampleLimits& lim) {
  const double m = lim.max_abs;
  const double a = q.T * q.T * q.T / 6.0, b = q.h * q.T;  // as check_controllable
  bool ok = (q.T >= lim.min_T) & (q.T <= lim.max_T);
  ok &= (q.h >= lim.min_h) & (q.h <= lim.max_h);
  ok &= std::abs(a - b) > lim.min_relative_b1 * std::max(a, b);
  ok &= std::abs(q.theta) <= m;
  for (int k = 0; k < 2; ++k) {
    const double lo = q.zmp_min(k), hi = q.zmp_max(k);
    ok &= std::abs(q.zmp_ref(k)) <= m;
    ok &= (lo < -DBL_MAX) | (std::abs(lo) <= m);  // -inf or within range
    ok &= (hi > DBL_MAX) | (std::abs(hi) <= m);   // +inf or within range
    ok &= lo < hi;
  }
  return ok;
}

// Equal bits: every check of them has the same outcome.
inline bool same_bits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// q has the T, h, theta and bounds of r (walks hold them over a step): then every check of
// sample_ok but the reference's has r's outcome.
inline bool same_shape(const PreviewSample& q, const PreviewSample& r) {
  return same_bits(q.T, r.T) && same_bits(q.h, r.h) && same_bits(q.theta, r.theta) &&
         same_bits(q.zmp_min.x(), r.zmp_min.x()) && same_bits(q.zmp_min.y(), r.zmp_min.y()) &&
         same_bits(q.zmp_max.x(), r.zmp_max.x()) && same_bits(q.zmp_max.y(), r.zmp_max.y());
}
inline bool reference_ok(const PreviewSample& q, const SampleLimits& lim) {
  return (std::abs(q.zmp_ref.x()) <= lim.max_abs) & (std::abs(q.zmp_ref.y()) <= lim.max_abs);
}


/// Sample q, the one after `previous` (null for the first, and all before it passed): what
/// check_problem's loop decides for it.
inline bool sample_passes(const PreviewSample& q, const PreviewSample* previous,
                          const SampleLimits& lim) {
  return previous && same_shape(q, *previous) ? reference_ok(q, lim) : sample_ok(q, lim);
}

}  // namespace zmpc::detail
