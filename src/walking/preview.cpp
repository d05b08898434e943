#include "zmpc/walking/preview.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace zmpc::walking {

const char* to_string(Sampling sampling) {
  return sampling == Sampling::uniform ? "uniform" : "aligned";
}
const char* to_string(FirstSample first) {
  return first == FirstSample::regular ? "regular" : "control";
}

PreviewBuilder::PreviewBuilder(const PreviewSettings& settings, Tick control_period)
    : settings_(settings), control_period_(control_period) {
  if (settings.samples < 1)
    throw std::invalid_argument("preview.samples = " + std::to_string(settings.samples) +
                                ": must be >= 1");
  if (control_period <= 0)
    throw std::invalid_argument("control_period = " + std::to_string(control_period) +
                                " us: must be positive");
  if (settings.period <= 0 || settings.period % control_period != 0)
    throw std::invalid_argument("preview.period = " + std::to_string(settings.period) +
                                " us: must be a positive multiple of the control period (" +
                                std::to_string(control_period) + " us)");
  times_.resize(static_cast<std::size_t>(settings.samples));
  phases_.resize(static_cast<std::size_t>(settings.samples));
}

void aligned_boundaries(const WalkPlan& plan, Tick period, Tick dt, Tick after, int count,
                        Tick* out) {
  const std::vector<Phase>& phases = plan.phases();
  const Tick end = plan.end();
  int filled = 0;
  Tick cursor = std::max<Tick>(after, 0);
  std::size_t p =
      cursor >= end ? phases.size() : static_cast<std::size_t>(plan.phase_at(cursor));
  while (filled < count) {
    if (p >= phases.size()) {  // after the plan: end + k T
      for (Tick k = (cursor - end) / period + 1; filled < count; ++k)
        out[filled++] = end + k * period;
      break;
    }
    // Phase of D = d_units control periods in n = ceil(D / T) samples: the first `rem`
    // samples last base + 1 periods, the others base; boundary j is at j base + min(j, rem).
    const Phase& ph = phases[p];
    const Tick d_units = (ph.end - ph.start) / dt, t_units = period / dt;
    const Tick n = (d_units + t_units - 1) / t_units;
    const Tick base = d_units / n, rem = d_units % n;
    const Tick a = (cursor - ph.start) / dt;  // boundaries must exceed a periods
    Tick j = a / (base + 1) + 1;
    if (j > rem) j = (a - rem) / base + 1;
    for (; j <= n && filled < count; ++j)
      out[filled++] = ph.start + dt * (j * base + std::min(j, rem));
    cursor = ph.end;
    ++p;
  }
}

void PreviewBuilder::sample_times(const WalkPlan& plan, Tick now,
                                  std::vector<Tick>& times) const {
  const int n = settings_.samples;
  times.resize(static_cast<std::size_t>(n));
  const bool control_first = settings_.first_sample == FirstSample::control;
  if (settings_.sampling == Sampling::uniform) {
    const Tick first = now + (control_first ? control_period_ : settings_.period);
    for (int k = 0; k < n; ++k) times[k] = first + k * settings_.period;
    return;
  }
  if (control_first) {
    times[0] = now + control_period_;
    if (n > 1)
      aligned_boundaries(plan, settings_.period, control_period_, times[0], n - 1,
                         times.data() + 1);
  } else {
    aligned_boundaries(plan, settings_.period, control_period_, now, n, times.data());
  }
}

void PreviewBuilder::build(const WalkPlan& plan, const HeightProfile& height, Tick now,
                           const CoMState& state, Problem& problem) {
  sample_times(plan, now, times_);
  const int n = settings_.samples;
  problem.preview.resize(static_cast<std::size_t>(n));
  phases_.resize(static_cast<std::size_t>(n));
  problem.initial = InitialState::from_com(height.at(now) / kGravity, state.position(),
                                           state.velocity(), state.acceleration());
  Tick previous = now;
  for (int k = 0; k < n; ++k) {
    const Tick t = times_[k];
    PreviewSample& s = problem.preview[k];
    s.T = to_seconds(t - previous);
    s.h = height.at(t) / kGravity;
    const int phase = plan.phase_at(t);
    const Rectangle r = plan.support(phase, t);
    s.theta = r.theta;
    s.zmp_ref = r.centre;
    s.zmp_min = r.lower_bound();
    s.zmp_max = r.upper_bound();
    phases_[k] = phase;
    previous = t;
  }
}

int best_shift(const std::vector<Tick>& old_times, const std::vector<Tick>& new_times,
               int max_shift) {
  const int n_old = static_cast<int>(old_times.size());
  const int n_new = static_cast<int>(new_times.size());
  if (n_old == 0 || n_new == 0) return 0;
  max_shift = std::clamp(max_shift, 0, n_old - 1);
  int best = 0;
  Tick best_cost = std::numeric_limits<Tick>::max();
  for (int s = 0; s <= max_shift; ++s) {
    Tick cost = 0;
    for (int k = 0; k < n_new; ++k)
      cost += std::llabs(old_times[std::min(k + s, n_old - 1)] - new_times[k]);
    if (cost < best_cost) {
      best_cost = cost;
      best = s;
    }
  }
  return best;
}

}  // namespace zmpc::walking
