#include "zmpc/model/problem.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace zmpc {
namespace {

// Fills the error once (the first problem found wins) without allocating.
bool fail(ProblemError& e, int sample, const char* field, double value, const char* what) {
  e.ok = false;
  e.sample = sample;
  e.value = value;
  if (sample >= 0)
    std::snprintf(e.message, sizeof e.message, "preview[%d].%s = %.17g: %s", sample, field,
                  value, what);
  else
    std::snprintf(e.message, sizeof e.message, "%s = %.17g: %s", field, value, what);
  return false;
}

bool check_coordinate(ProblemError& e, int sample, const char* field, double v,
                      const ProblemLimits& lim) {
  if (!std::isfinite(v)) return fail(e, sample, field, v, "must be finite");
  if (std::abs(v) > lim.max_abs_coordinate)
    return fail(e, sample, field, v, "is out of range (|value| > max_abs_coordinate)");
  return true;
}

bool check_range(ProblemError& e, int sample, const char* field, double v, double lo,
                 double hi, const char* what) {
  if (!std::isfinite(v)) return fail(e, sample, field, v, "must be finite");
  if (!(v >= lo && v <= hi)) return fail(e, sample, field, v, what);
  return true;
}

bool check_controllable(ProblemError& e, int sample, double T, double h_next,
                        const ProblemLimits& lim) {
  // b1 = T^3/6 - h T must not vanish: eq. (4.1) divides by it (paper Sec. V-A).
  const double a = T * T * T / 6.0, b = h_next * T;
  if (std::abs(a - b) <= lim.min_relative_b1 * std::max(a, b))
    return fail(e, sample, "T", T, "T^3/6 - h*T is (nearly) zero: the ZMP cannot be controlled");
  return true;
}

bool fail_footstep(ProblemError& e, int footstep, const char* field, double value,
                   const char* what) {
  e.ok = false;
  e.sample = -1;
  e.value = value;
  std::snprintf(e.message, sizeof e.message, "footsteps[%d].%s = %.17g: %s", footstep, field,
                value, what);
  return false;
}

// shares_used: some sample names a footstep variable (else no share can be wrong).
bool check_footsteps(ProblemError& e, const Problem& p, const ProblemLimits& lim,
                     bool shares_used) {
  const int m = p.footstep_count();
  if (m > lim.max_footsteps)
    return fail(e, -1, "footsteps.size", m, "exceeds max_footsteps");
  static const char* const min_names[2] = {"shift_min.x", "shift_min.y"};
  static const char* const max_names[2] = {"shift_max.x", "shift_max.y"};
  for (int i = 0; i < m; ++i) {
    const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    if (!std::isfinite(f.weight) || !(f.weight > 0.0 && f.weight <= lim.max_weight))
      return fail_footstep(e, i, "weight", f.weight, "must be positive (and at most max_weight)");
    if (!std::isfinite(f.theta) || std::abs(f.theta) > lim.max_abs_coordinate)
      return fail_footstep(e, i, "theta", f.theta, "must be finite (and within max_abs_coordinate)");
    for (int a = 0; a < 2; ++a) {
      const double lo = f.shift_min(a), hi = f.shift_max(a);
      if (std::isnan(lo) || !(lo <= 0.0) || (std::isfinite(lo) && -lo > lim.max_abs_coordinate))
        return fail_footstep(e, i, min_names[a], lo,
                             "must be <= 0 (the planned position must be allowed)");
      if (std::isnan(hi) || !(hi >= 0.0) || (std::isfinite(hi) && hi > lim.max_abs_coordinate))
        return fail_footstep(e, i, max_names[a], hi,
                             ">= 0 required (the planned position must be allowed)");
    }
  }
  if (!shares_used) return true;
  static const char* const index_names[2] = {"footsteps[0].index", "footsteps[1].index"};
  static const char* const share_names[2] = {"footsteps[0].share", "footsteps[1].share"};
  for (int k = 0; k < p.size(); ++k) {
    const auto& shares = p.preview[static_cast<std::size_t>(k)].footsteps;
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      const FootstepShare& f = shares[static_cast<std::size_t>(j)];
      if (f.index == -1) continue;
      if (f.index < 0 || f.index >= m)
        return fail(e, k, index_names[j], f.index,
                    "must be -1 (none) or index a footstep variable");
      if (!std::isfinite(f.share) || !(f.share > 0.0 && f.share <= 1.0))
        return fail(e, k, share_names[j], f.share, "must lie in (0, 1]");
      if (j == 1 && shares[0].index == f.index)
        return fail(e, k, index_names[j], f.index, "names the same footstep twice");
    }
  }
  return true;
}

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

}  // namespace

Vector2 FootstepVariable::world_shift(const Vector2& s) const {
  const double cs = std::cos(theta), sn = std::sin(theta);
  return {cs * s.x() - sn * s.y(), sn * s.x() + cs * s.y()};
}

ProblemError check_problem(const Problem& p, const ProblemLimits& lim) {
  ProblemError e;
  const int n = p.size();
  if (n == 0) {
    fail(e, -1, "preview.size", 0.0, "the preview needs at least one sample");
    return e;
  }
  if (n > lim.max_samples) {
    fail(e, -1, "preview.size", n, "exceeds max_samples");
    return e;
  }
  const Weights& w = p.weights;
  const char* positive_weight = "must be positive (and at most max_weight)";
  if (!check_range(e, -1, "weights.zmp", w.zmp, 1e-300, lim.max_weight, positive_weight) ||
      !check_range(e, -1, "weights.velocity", w.velocity, 1e-300, lim.max_weight,
                   positive_weight) ||
      !check_range(e, -1, "weights.jerk", w.jerk, 1e-300, lim.max_weight, positive_weight) ||
      !check_range(e, -1, "weights.acceleration", w.acceleration, 0.0, lim.max_weight,
                   "must be non-negative (and at most max_weight)"))
    return e;

  const InitialState& s = p.initial;
  if (!check_range(e, -1, "initial_state.h", s.h, lim.min_h, lim.max_h,
                   "must lie in [min_h, max_h] (h = c^z / g, in s^2)") ||
      !check_coordinate(e, -1, "initial_state.zmp.x", s.zmp.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.zmp.y", s.zmp.y(), lim) ||
      !check_coordinate(e, -1, "initial_state.velocity.x", s.velocity.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.velocity.y", s.velocity.y(), lim) ||
      !check_coordinate(e, -1, "initial_state.acceleration.x", s.acceleration.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.acceleration.y", s.acceleration.y(), lim))
    return e;

  static const char* const min_names[2] = {"zmp_min.x", "zmp_min.y"};
  static const char* const max_names[2] = {"zmp_max.x", "zmp_max.y"};
  static const char* const ref_names[2] = {"zmp_ref.x", "zmp_ref.y"};
  const SampleLimits sample_limits(lim);
  bool shares_used = false;
  const PreviewSample* passed = nullptr;  // the last sample that sample_ok passed
  for (int i = 0; i < n; ++i) {
    const PreviewSample& q = p.preview[static_cast<std::size_t>(i)];
    static_assert(kMaxFootstepsPerSample == 2);
    shares_used |= (q.footsteps[0].index != -1) | (q.footsteps[1].index != -1);
    if (passed && same_shape(q, *passed) ? reference_ok(q, sample_limits)
                                         : sample_ok(q, sample_limits)) {
      passed = &q;
      continue;
    }  // the checks below, only to name what is wrong
    if (!check_range(e, i, "T", q.T, lim.min_T, lim.max_T, "must lie in [min_T, max_T] seconds") ||
        !check_range(e, i, "h", q.h, lim.min_h, lim.max_h,
                     "must lie in [min_h, max_h] (h = c^z / g, in s^2)") ||
        !check_controllable(e, i, q.T, q.h, lim) ||
        !check_coordinate(e, i, "theta", q.theta, lim))
      return e;
    for (int a = 0; a < 2; ++a) {
      const double lo = q.zmp_min(a), hi = q.zmp_max(a);
      if (!check_coordinate(e, i, ref_names[a], q.zmp_ref(a), lim)) return e;
      if (std::isnan(lo) || lo == INFINITY) {
        fail(e, i, min_names[a], lo, "must be a number below +inf");
        return e;
      }
      if (std::isnan(hi) || hi == -INFINITY) {
        fail(e, i, max_names[a], hi, "must be a number above -inf");
        return e;
      }
      if ((std::isfinite(lo) && !check_coordinate(e, i, min_names[a], lo, lim)) ||
          (std::isfinite(hi) && !check_coordinate(e, i, max_names[a], hi, lim)))
        return e;
      if (!(lo < hi)) {
        fail(e, i, min_names[a], lo, "must be below zmp_max (the rectangle is empty)");
        return e;
      }
    }
  }
  check_footsteps(e, p, lim, shares_used);
  return e;
}

void validate(const Problem& problem, const ProblemLimits& limits) {
  const ProblemError e = check_problem(problem, limits);
  if (!e.ok) throw std::invalid_argument(e.message);
}

}  // namespace zmpc
