#include "zmpc/model/problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/problem_checks.hpp"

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

}  // namespace

Vector2 FootstepVariable::world_shift(const Vector2& s) const {
  const double cs = std::cos(theta), sn = std::sin(theta);
  return {cs * s.x() - sn * s.y(), sn * s.x() + cs * s.y()};
}

namespace detail {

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

bool check_head(ProblemError& e, const Problem& p, const ProblemLimits& lim) {
  const int n = p.size();
  if (n == 0) return fail(e, -1, "preview.size", 0.0, "the preview needs at least one sample");
  if (n > lim.max_samples) return fail(e, -1, "preview.size", n, "exceeds max_samples");
  const Weights& w = p.weights;
  const char* positive_weight = "must be positive (and at most max_weight)";
  if (!check_range(e, -1, "weights.zmp", w.zmp, 1e-300, lim.max_weight, positive_weight) ||
      !check_range(e, -1, "weights.velocity", w.velocity, 1e-300, lim.max_weight,
                   positive_weight) ||
      !check_range(e, -1, "weights.jerk", w.jerk, 1e-300, lim.max_weight, positive_weight) ||
      !check_range(e, -1, "weights.acceleration", w.acceleration, 0.0, lim.max_weight,
                   "must be non-negative (and at most max_weight)"))
    return false;

  const InitialState& s = p.initial;
  if (!check_range(e, -1, "initial_state.h", s.h, lim.min_h, lim.max_h,
                   "must lie in [min_h, max_h] (h = c^z / g, in s^2)") ||
      !check_coordinate(e, -1, "initial_state.zmp.x", s.zmp.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.zmp.y", s.zmp.y(), lim) ||
      !check_coordinate(e, -1, "initial_state.velocity.x", s.velocity.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.velocity.y", s.velocity.y(), lim) ||
      !check_coordinate(e, -1, "initial_state.acceleration.x", s.acceleration.x(), lim) ||
      !check_coordinate(e, -1, "initial_state.acceleration.y", s.acceleration.y(), lim))
    return false;
  return true;
}

}  // namespace detail

ProblemError check_problem(const Problem& p, const ProblemLimits& lim) {
  using namespace detail;
  ProblemError e;
  const int n = p.size();
  if (!check_head(e, p, lim)) return e;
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
    if (sample_passes(q, passed, sample_limits)) {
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
