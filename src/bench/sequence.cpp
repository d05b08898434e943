#include "zmpc/bench/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/height.hpp"

namespace zmpc::bench {

namespace {

constexpr double kNominalHeight = 0.8;  // [m], examples/straight.yaml
constexpr double kLowHeight = 0.7;      // [m], examples/variable_height.yaml
constexpr double kDivergence = 1.0;     // [m] of the CoM from the support centre

[[noreturn]] void bad(const std::string& field, const std::string& value, const char* why) {
  throw std::invalid_argument("bench walk: " + field + " = " + value + ": " + why);
}

/// One axis of the CoM, (c, cdot, cddot), after `tau` seconds of constant jerk u.
void integrate(double* x, double u, double tau) {
  const double t2 = tau * tau, t3 = t2 * tau;
  x[0] += x[1] * tau + x[2] * t2 / 2.0 + u * t3 / 6.0;
  x[1] += x[2] * tau + u * t2 / 2.0;
  x[2] += u * tau;
}

/// The walking part: from the start of the first single support to the end of the last
/// one (the initial and final double supports, each one or two phases, lie outside).
void walking_part(const walking::WalkPlan& plan, Tick& start, Tick& end) {
  start = end = -1;
  for (const walking::Phase& p : plan.phases()) {
    if (p.kind != walking::PhaseKind::single_support) continue;
    if (start < 0) start = p.start;
    end = p.end;
  }
  if (start < 0) throw std::invalid_argument("bench walk: the plan has no single support");
}

walking::HeightProfile height_profile(const WalkSetup& s, const walking::WalkPlan& plan) {
  if (!s.varying_height) return walking::HeightProfile(kNominalHeight);
  Tick start = 0, end = 0;
  walking_part(plan, start, end);
  const Tick duration = end - start;
  auto at = [&](double f) { return start + static_cast<Tick>(f * static_cast<double>(duration)); };
  return walking::HeightProfile({{0, kNominalHeight},
                                 {at(0.15), kNominalHeight},
                                 {at(0.45), kLowHeight},
                                 {at(0.65), kLowHeight},
                                 {at(0.95), kNominalHeight}},
                                walking::HeightProfile::Interpolation::smooth);
}

}  // namespace

const char* to_string(Grid grid) {
  switch (grid) {
    case Grid::uniform: return "uniform";
    case Grid::nonuniform: return "nonuniform";
  }
  return "?";
}

void WalkSetup::validate() const {
  if (samples < 1 || samples > 100000) bad("samples", std::to_string(samples), "must be in [1, 100000]");
  if (preview <= 0 || preview > 60 * walking::kTicksPerSecond)
    bad("preview", std::to_string(preview) + " us", "must be in (0, 60 s]");
  if (control_period <= 0 || control_period > walking::kTicksPerSecond)
    bad("control_period", std::to_string(control_period) + " us", "must be in (0, 1 s]");
  if (steps < 1 || steps > 1000) bad("steps", std::to_string(steps), "must be in [1, 1000]");
  if (!(std::fabs(turn) < 1.5707963267948966))  // consecutive feet turned by pi/2 or more
    bad("turn", std::to_string(turn) + " rad", "must be finite, below pi/2 in magnitude");
  // The shortest sample must last at least one microsecond.
  const double shortest = static_cast<double>(preview) / samples * (grid == Grid::uniform ? 1.0 : 0.5);
  if (shortest < 1.0)
    bad("samples", std::to_string(samples), "too many for the preview: samples under 1 us");
}

WalkSetup paper_walk(int steps) {
  WalkSetup s;
  s.steps = steps;
  return s;
}

WalkSetup turning_walk(int steps) {
  WalkSetup s = paper_walk(steps);
  s.scenario = "turning";
  s.turn = 0.16;
  return s;
}

std::vector<WalkSetup> discretisation_scenarios(int steps) {
  std::vector<WalkSetup> out(4, paper_walk(steps));
  out[1].scenario = "nonuniform_T";
  out[1].grid = Grid::nonuniform;
  out[2].scenario = "varying_h";
  out[2].varying_height = true;
  out[3].scenario = "nonuniform_T+varying_h";
  out[3].grid = Grid::nonuniform;
  out[3].varying_height = true;
  return out;
}

void sample_times(const WalkSetup& s, Tick now, std::vector<Tick>& times) {
  const int n = s.samples;
  times.resize(static_cast<std::size_t>(n));
  const double p = static_cast<double>(s.preview);
  for (int k = 1; k <= n; ++k) {
    const double x = static_cast<double>(k) / n;
    const double g = s.grid == Grid::uniform ? x : 0.5 * (x + x * x);
    times[static_cast<std::size_t>(k - 1)] = now + std::llround(p * g);
  }
  times.back() = now + s.preview;  // exact, whatever the rounding
}

WalkSequence make_walk_sequence(const WalkSetup& setup) {
  setup.validate();
  walking::FootstepGenerator generator;
  generator.steps = setup.steps;
  generator.step_length = 0.2;
  generator.step_width = 0.2;
  generator.turn = setup.turn;
  walking::Timing timing;
  timing.single_support = 700000;
  timing.double_support = 100000;
  timing.initial_double_support = 1000000;
  timing.final_double_support = 3000000;
  const walking::WalkPlan plan(walking::generate_footsteps(generator), timing,
                               walking::FootGeometry{});
  const walking::HeightProfile height = height_profile(setup, plan);
  const int n = setup.samples;
  Tick walk_start = 0, stop = 0;  // stop: the final double support begins
  walking_part(plan, walk_start, stop);

  WalkSequence seq;
  seq.setup = setup;
  seq.T_min = seq.h_min = seq.com_height_min = std::numeric_limits<double>::infinity();
  seq.T_max = seq.h_max = seq.com_height_max = 0.0;
  ActiveSetSolver solver(n, ActiveSetSettings::exact());
  const Vector2 start = plan.support(0).centre;
  double cx[3] = {start.x(), 0.0, 0.0}, cy[3] = {start.y(), 0.0, 0.0};

  QpCase qp;
  qp.problem.weights = setup.weights;
  qp.problem.preview.resize(static_cast<std::size_t>(n));
  for (Tick now = 0; now < stop; now += setup.control_period) {
    // The window (as walking::PreviewBuilder::build, on this grid).
    sample_times(setup, now, qp.times);
    qp.t = now;
    qp.phase = plan.phase_at(now);
    qp.kind = plan.phases()[static_cast<std::size_t>(qp.phase)].kind;
    Problem& p = qp.problem;
    p.initial = InitialState::from_com(height.at(now) / kGravity, Vector2(cx[0], cy[0]),
                                       Vector2(cx[1], cy[1]), Vector2(cx[2], cy[2]));
    Tick previous = now;
    for (int k = 0; k < n; ++k) {
      const Tick t = qp.times[static_cast<std::size_t>(k)];
      if (t <= previous) bad("samples", std::to_string(n), "gives an empty sample");
      PreviewSample& s = p.preview[static_cast<std::size_t>(k)];
      s.T = walking::to_seconds(t - previous);
      s.h = height.at(t) / kGravity;
      const walking::Rectangle r = plan.support(t);
      s.theta = r.theta;
      s.zmp_ref = r.centre;
      s.zmp_min = r.lower_bound();
      s.zmp_max = r.upper_bound();
      seq.T_min = std::min(seq.T_min, s.T), seq.T_max = std::max(seq.T_max, s.T);
      seq.h_min = std::min(seq.h_min, s.h), seq.h_max = std::max(seq.h_max, s.h);
      seq.com_height_min = std::min(seq.com_height_min, height.at(t));
      seq.com_height_max = std::max(seq.com_height_max, height.at(t));
      previous = t;
    }
    // A closed loop that replans every dt with samples much longer than dt can diverge
    // (seen for T >= 187.5 ms, N <= 8 at P = 1.5 s): say so rather than fail on a huge state.
    const double off = (Vector2(cx[0], cy[0]) - plan.support(now).centre).lpNorm<Eigen::Infinity>();
    if (!(off <= kDivergence)) {
      throw std::runtime_error(
          "bench walk '" + setup.scenario + "', N = " + std::to_string(n) +
          ": the closed loop diverges (the CoM is " + std::to_string(off) +
          " m from the support at t = " + std::to_string(walking::to_seconds(now)) +
          " s): samples of " + std::to_string(1e3 * p.preview[0].T) +
          " ms are too long for a control period of " +
          std::to_string(1e3 * walking::to_seconds(setup.control_period)) + " ms");
    }
    const SolveStatus status = solver.solve(p);
    if (status != SolveStatus::solved) {
      throw std::runtime_error("bench walk '" + setup.scenario + "', N = " + std::to_string(n) +
                               ": the QP at t = " + std::to_string(walking::to_seconds(now)) +
                               " s is not solved (" + to_string(status) + ": " +
                               solver.info().message + ")");
    }
    if (now < walk_start) {
      ++seq.excluded_initial;
    } else {
      if (seq.qps.empty()) seq.first_t = now;
      seq.last_t = now;
      seq.qps.push_back(qp);
    }
    // Apply the jerks of the samples covering [now, now + dt).
    const Solution& sol = solver.solution();
    Tick from = now;
    const Tick until = now + setup.control_period;
    for (int k = 0; k < n && from < until; ++k) {
      const Tick to = std::min(qp.times[static_cast<std::size_t>(k)], until);
      if (to <= from) continue;
      const double tau = walking::to_seconds(to - from);
      integrate(cx, sol.jerk(0, k), tau);
      integrate(cy, sol.jerk(1, k), tau);
      from = to;
    }
    if (from < until) {  // a preview shorter than dt: hold zero jerk
      const double tau = walking::to_seconds(until - from);
      integrate(cx, 0.0, tau);
      integrate(cy, 0.0, tau);
    }
  }
  return seq;
}

}  // namespace zmpc::bench
