#include "zmpc/walking/preview.hpp"

#include <algorithm>
#include <cmath>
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

PreviewBuilder::PreviewBuilder(const PreviewSettings& settings, Tick control_period,
                               const FootstepAdaptation& adaptation)
    : settings_(settings), adaptation_(adaptation), control_period_(control_period) {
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
  if (adaptation.enabled) {
    const FootstepAdaptation& a = adaptation;
    if (!(a.weight > 0.0) || !std::isfinite(a.weight))
      throw std::invalid_argument("adaptation.weight = " + std::to_string(a.weight) +
                                  ": must be positive");
    for (int k = 0; k < 2; ++k)
      if (!(a.shift_min(k) <= 0.0 && a.shift_max(k) >= 0.0))
        throw std::invalid_argument("adaptation.shift: [" + std::to_string(a.shift_min(k)) +
                                    ", " + std::to_string(a.shift_max(k)) +
                                    "]: must contain 0");
    if (a.max_footsteps < 0 || a.freeze_before < 0)
      throw std::invalid_argument("adaptation: footsteps and freeze_before must be >= 0");
  }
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
    s.footsteps = {};
    previous = t;
  }
  first_variable_ = 0;
  variable_count_ = 0;
  problem.footsteps.clear();
  if (adaptation_.enabled) add_footstep_variables(plan, now, problem);
}

void PreviewBuilder::add_footstep_variables(const WalkPlan& plan, Tick now, Problem& problem) {
  // The unfrozen footsteps: first .. (freeze times increase with the index).
  const int count = static_cast<int>(plan.footsteps().size());
  int first = 2;
  while (first < count && now >= adaptation_.freeze_time(plan, first)) ++first;
  int last = first - 1;  // the last one the window uses
  for (int phase : phases_) last = std::max(last, plan.phases()[phase].to);
  if (adaptation_.max_footsteps > 0) last = std::min(last, first + adaptation_.max_footsteps - 1);
  first_variable_ = first;
  variable_count_ = std::max(0, last - first + 1);
  if (variable_count_ == 0) return;
  problem.footsteps.resize(static_cast<std::size_t>(variable_count_));
  for (int v = 0; v < variable_count_; ++v) {
    FootstepVariable& f = problem.footsteps[static_cast<std::size_t>(v)];
    f.weight = adaptation_.weight;
    f.theta = plan.footsteps()[static_cast<std::size_t>(first + v)].theta;
    f.shift_min = adaptation_.shift_min;
    f.shift_max = adaptation_.shift_max;
    if (adaptation_.mirror_right &&
        plan.footsteps()[static_cast<std::size_t>(first + v)].side == Side::right) {
      f.shift_min.y() = -adaptation_.shift_max.y();
      f.shift_max.y() = -adaptation_.shift_min.y();
    }
  }
  auto variable = [&](int footstep) {
    return footstep >= first && footstep <= last ? footstep - first : -1;
  };
  for (int k = 0; k < settings_.samples; ++k) {
    const int phase = phases_[static_cast<std::size_t>(k)];
    const Phase& p = plan.phases()[phase];
    auto& shares = problem.preview[static_cast<std::size_t>(k)].footsteps;
    int j = 0;
    if (p.from == p.to) {  // single support (or a degenerate double): all of it
      const int v = variable(p.from);
      if (v >= 0) shares[j++] = {v, 1.0};
      continue;
    }
    // (W3.1): the centre is (1-s) p_A + s p_B.
    const double s = plan.fraction(phase, times_[static_cast<std::size_t>(k)]);
    const int va = variable(p.from), vb = variable(p.to);
    if (va >= 0 && 1.0 - s > 0.0) shares[j++] = {va, 1.0 - s};
    if (vb >= 0 && s > 0.0) shares[j++] = {vb, s};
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

void match_samples(const std::vector<Tick>& old_times, const std::vector<Tick>& new_times,
                   std::vector<int>& from) {
  const int n_old = static_cast<int>(old_times.size());
  from.resize(new_times.size());
  // Past the old window: free once nearer to where the old window's next sample would be
  // (one more sample of its last length) than to its last one.
  const Tick last = n_old > 0 ? old_times[static_cast<std::size_t>(n_old - 1)] : 0;
  const Tick last_length =
      n_old > 1 ? last - old_times[static_cast<std::size_t>(n_old - 2)] : 0;
  int j = 0;  // both windows are in time order: one sweep
  for (std::size_t k = 0; k < new_times.size(); ++k) {
    const Tick t = new_times[k];
    if (n_old == 0 || (t > last && 2 * (t - last) >= last_length)) {
      from[k] = -1;
      continue;
    }
    while (j + 1 < n_old && old_times[static_cast<std::size_t>(j + 1)] <= t) ++j;
    // old_j <= t (or j = 0) and old_{j+1} > t: the nearer of the two, ties to the later.
    int best = j;
    if (j + 1 < n_old && std::llabs(old_times[static_cast<std::size_t>(j + 1)] - t) <=
                             std::llabs(t - old_times[static_cast<std::size_t>(j)]))
      best = j + 1;
    from[k] = best;
  }
}

void keep_terminal(std::vector<int>& from, int old_samples) {
  const int n = static_cast<int>(from.size());
  if (n == 0 || old_samples < 2) return;
  const int last = old_samples - 1;
  for (int k = 0; k + 1 < n; ++k)
    if (from[static_cast<std::size_t>(k)] == last) from[static_cast<std::size_t>(k)] = last - 1;
  from[static_cast<std::size_t>(n - 1)] = last;
}

}  // namespace zmpc::walking
