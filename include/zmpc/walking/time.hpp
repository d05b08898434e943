#pragma once
// Time in the walking generator: integer ticks of one microsecond, so that support phases,
// preview samples and control steps line up exactly (docs/walking.md, Sec. 1).

#include <cmath>
#include <cstdint>

namespace zmpc::walking {

using Tick = std::int64_t;                          ///< microseconds
inline constexpr Tick kTicksPerSecond = 1000000;
/// The longest time a scenario may span (one week), far from any overflow.
inline constexpr Tick kMaxTicks = Tick{7} * 24 * 3600 * kTicksPerSecond;

inline double to_seconds(Tick t) { return static_cast<double>(t) / kTicksPerSecond; }

/// Seconds to ticks: false when s is not finite, |s| exceeds kMaxTicks, or s is not a whole
/// number of microseconds (within 1e-3 us, the rounding of a decimal literal).
inline bool seconds_to_ticks(double s, Tick& out) {
  if (!std::isfinite(s)) return false;
  const double us = s * static_cast<double>(kTicksPerSecond);
  if (std::fabs(us) > static_cast<double>(kMaxTicks)) return false;
  const double rounded = std::nearbyint(us);
  if (std::fabs(us - rounded) > 1e-3) return false;
  out = static_cast<Tick>(rounded);
  return true;
}

}  // namespace zmpc::walking
