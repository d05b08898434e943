#include "zmpc/walking/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace zmpc::walking {
namespace {

/// The adaptation the builder applies: "all" footsteps means as many as the solver takes.
FootstepAdaptation effective(FootstepAdaptation a) {
  if (a.enabled && (a.max_footsteps <= 0 || a.max_footsteps > kMaxActiveSetFootsteps))
    a.max_footsteps = kMaxActiveSetFootsteps;
  return a;
}

double cross(const Vector2& o, const Vector2& a, const Vector2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double segment_distance(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Distance from p to the convex hull of pts[0..n) (0 inside); monotone chain hull.
double hull_distance(std::array<Vector2, 12>& pts, int n, const Vector2& p) {
  std::sort(pts.begin(), pts.begin() + n, [](const Vector2& a, const Vector2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::array<Vector2, 24> hull;
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  const int m = std::max(1, k - 1);  // the last point repeats the first
  if (m == 1) return (hull[0] - p).norm();
  bool inside = m >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const Vector2& a = hull[i];
    const Vector2& b = hull[(i + 1) % m];
    if (cross(a, b, p) < 0.0) inside = false;
    best = std::min(best, segment_distance(p, a, b));
  }
  return inside ? 0.0 : best;
}

double percentile(std::vector<double> v, double q) {  // nearest rank on a sorted copy
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t i = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return v[std::min(i, v.size() - 1)];
}

bool finite(const Solution& s) {
  return s.jerk.allFinite() && s.state.allFinite();
}

// The values of a scenario that no other part checks, in the ranges load_scenario allows: a
// scenario built or changed in code (the Python bindings) gets the same one-line refusal
// instead of a walk of invalid QPs or a NaN fall test. std::invalid_argument.
void check_in_range(double v, double lo, double hi, const std::string& field) {
  if (v >= lo && v <= hi) return;  // NaN fails
  char buf[160];
  std::snprintf(buf, sizeof buf, " = %.17g: must lie in [%g, %g]", v, lo, hi);
  throw std::invalid_argument("scenario: " + field + buf);
}
const Scenario& checked(const Scenario& sc) {
  const double kMaxWeight = ProblemLimits{}.max_weight;  // as the reader
  check_in_range(sc.weights.zmp, 1e-300, kMaxWeight, "weights.zmp");
  check_in_range(sc.weights.velocity, 1e-300, kMaxWeight, "weights.velocity");
  check_in_range(sc.weights.acceleration, 0.0, kMaxWeight, "weights.acceleration");
  check_in_range(sc.weights.jerk, 1e-300, kMaxWeight, "weights.jerk");
  check_in_range(sc.robot.com_height, 0.01, 10.0, "robot.com_height");
  if (sc.robot.mass != 0.0) check_in_range(sc.robot.mass, 1e-3, 1e6, "robot.mass");
  check_in_range(sc.fall.margin, 0.0, 100.0, "fall.margin");
  if (sc.fall.stop_after < 0)
    throw std::invalid_argument("scenario: fall.stop_after = " +
                                std::to_string(sc.fall.stop_after) + ": must be >= 0");
  for (std::size_t i = 0; i < sc.disturbances.size(); ++i) {
    const Vector2& v = sc.disturbances[i].delta_velocity;
    const std::string at = "disturbances[" + std::to_string(i) + "].delta_velocity";
    check_in_range(v.x(), -100.0, 100.0, at + ".x");
    check_in_range(v.y(), -100.0, 100.0, at + ".y");
  }
  return sc;
}

}  // namespace

const char* to_string(Applied applied) {
  switch (applied) {
    case Applied::solution: return "solution";
    case Applied::previous_plan: return "previous_plan";
    case Applied::zero_jerk: return "zero_jerk";
  }
  return "unknown";
}

double fall_region_distance(const WalkPlan& plan, Tick t, const Vector2& p) {
  const Contacts c = plan.contacts(t);
  std::array<Vector2, 12> pts;
  int n = 0;
  for (int i : {c.on_ground[0], c.on_ground[1], c.next}) {
    if (i < 0) continue;
    for (const Vector2& corner : plan.foot_rectangle(i).corners()) pts[n++] = corner;
  }
  return hull_distance(pts, n, p);
}

WalkSimulation::WalkSimulation(const Scenario& scenario)
    : scenario_(checked(scenario)),
      adaptation_(scenario.adaptation.enabled),
      planned_(scenario.plan()),
      reference_(planned_),
      plan_(planned_),
      builder_(scenario.preview, scenario.control_period, effective(scenario.adaptation)),
      solver_(scenario.preview.samples, scenario.solver.active_set,
              adaptation_ ? effective(scenario.adaptation).max_footsteps : 4) {
  const int n = scenario.preview.samples;
  const std::size_t footsteps = plan_.footsteps().size();
  problem_.weights = scenario.weights;
  problem_.preview.resize(static_cast<std::size_t>(n));
  shifts_.assign(footsteps, Vector2::Zero());
  // At most every footstep is a variable: sized once, so that steps do not allocate.
  problem_.footsteps.reserve(footsteps);
  guess_.footstep_state.reserve(2 * footsteps);
  previous_times_.resize(static_cast<std::size_t>(n));
  from_.reserve(static_cast<std::size_t>(n));
  fallback_times_.resize(static_cast<std::size_t>(n));
  fallback_jerk_.setZero(2, n);
  guess_.reset(n);
  guess_solution_.resize(n);
  solve_times_.reserve(static_cast<std::size_t>(
      std::min<Tick>(plan_.end() / scenario.control_period + 1, Tick{1} << 22)));
  // At rest over the centre of the initial support.
  const Vector2 c = plan_.support(0).centre;
  state_.x = Vector3(c.x(), 0.0, 0.0);
  state_.y = Vector3(c.y(), 0.0, 0.0);
  // Disturbances at t = 0 act on the initial state.
  while (next_disturbance_ < scenario_.disturbances.size() &&
         scenario_.disturbances[next_disturbance_].t <= 0) {
    push_now_ += scenario_.disturbances[next_disturbance_++].delta_velocity;
  }
  state_.x(1) += push_now_.x();
  state_.y(1) += push_now_.y();
}

bool WalkSimulation::finished() const {
  if (now_ >= plan_.end()) return true;
  return summary_.fell && now_ >= summary_.fall_time + scenario_.fall.stop_after;
}

TickRecord WalkSimulation::record(Tick t) const {
  TickRecord r;
  r.t = t;
  r.com = state_;
  r.com_z = scenario_.height.at(t);
  const double h = r.com_z / kGravity;
  r.zmp = {zmp_from_com(state_.x(0), state_.x(2), h), zmp_from_com(state_.y(0), state_.y(2), h)};
  r.push = push_now_;
  r.phase = plan_.phase_at(t);
  r.kind = plan_.phases()[r.phase].kind;
  r.support = plan_.support(r.phase, t);
  r.capture_point = state_.position() + std::sqrt(h) * state_.velocity();
  r.fall_distance = r.capture_point.allFinite()
                        ? fall_region_distance(plan_, t, r.capture_point)
                        : std::numeric_limits<double>::infinity();
  r.zmp_violation = r.zmp.allFinite() ? r.support.violation(r.zmp)
                                      : std::numeric_limits<double>::infinity();
  return r;
}

void WalkSimulation::observe(const TickRecord& r) {
  summary_.max_zmp_violation = std::max(summary_.max_zmp_violation, r.zmp_violation);
  summary_.max_fall_distance = std::max(summary_.max_fall_distance, r.fall_distance);
  if (!summary_.fell && !(r.fall_distance <= scenario_.fall.margin)) {
    summary_.fell = true;
    summary_.fall_time = r.t;
  }
}

Vector2 WalkSimulation::fallback_jerk(Tick t, Applied& applied) const {
  applied = Applied::zero_jerk;
  if (!have_fallback_ || t < fallback_start_) return Vector2::Zero();
  // Interval j of that plan is [times[j-1], times[j]) (times[-1]: its start).
  for (std::size_t j = 0; j < fallback_times_.size(); ++j) {
    if (t < fallback_times_[j]) {
      applied = Applied::previous_plan;
      return fallback_jerk_.col(static_cast<Eigen::Index>(j));
    }
  }
  return Vector2::Zero();
}

// A footstep freezes at its freeze time (landing by default) where the last solution put
// it; with carry, the rest of the plan (the reference and the walked one) moves with it.
void WalkSimulation::freeze_footsteps() {
  const int count = static_cast<int>(plan_.footsteps().size());
  while (frozen_ < count && now_ >= scenario_.adaptation.freeze_time(reference_, frozen_)) {
    const int f = frozen_++;
    const Footstep pose = plan_.footsteps()[static_cast<std::size_t>(f)];
    const Vector2 delta = pose.position() - reference_.footsteps()[f].position();
    summary_.max_landing_shift = std::max(summary_.max_landing_shift, delta.norm());
    if (delta.norm() > 1e-4) ++summary_.footsteps_landed_adapted;
    reference_.move_footstep(f, pose, scenario_.adaptation.carry);
    if (!scenario_.adaptation.carry) continue;
    // The later feet: the new reference plus their current shifts (pure translations: the
    // adapted pose keeps the angle).
    for (int j = f + 1; j < count; ++j) {
      const Footstep& r = reference_.footsteps()[static_cast<std::size_t>(j)];
      const double c = std::cos(r.theta), sn = std::sin(r.theta);
      const Vector2& s = shifts_[static_cast<std::size_t>(j)];
      plan_.set_position(j, r.position() + Vector2(c * s.x() - sn * s.y(), sn * s.x() + c * s.y()));
    }
  }
}

// The walked plan takes the solution's shifts: footstep first + v goes to its reference
// position plus R(theta) s_v (shifts relative to the reference, never to the last adapted
// position: else mu's pull would make it drift tick after tick).
void WalkSimulation::adopt_shifts(const Solution& sol) {
  const int first = builder_.first_variable();
  for (int v = 0; v < builder_.variable_count() && v < sol.footstep_count(); ++v) {
    const int f = first + v;
    const Vector2 s = sol.footstep_shift.col(v);
    shifts_[static_cast<std::size_t>(f)] = s;
    const Vector2 p = reference_.footsteps()[static_cast<std::size_t>(f)].position() +
                      problem_.footsteps[static_cast<std::size_t>(v)].world_shift(s);
    plan_.set_position(f, p);
  }
}

void WalkSimulation::step(TickRecord& tick, SolveRecord& solve) {
  if (adaptation_) freeze_footsteps();
  tick = record(now_);
  observe(tick);
  const int n = scenario_.preview.samples;
  builder_.build(adaptation_ ? reference_ : plan_, scenario_.height, now_, state_, problem_);
  const int m = problem_.footstep_count();

  solve = SolveRecord();
  solve.t = now_;
  solve.samples = n;
  solve.footstep_variables = m;
  SolveStatus status;
  if (have_previous_ && scenario_.solver.hot_start) {
    // Each new sample takes the old one nearest in time (docs/walking.md 6.2, eq. W6.2),
    // the end of the window the old end (W6.3).
    match_samples(previous_times_, builder_.times(), from_);
    solve.shift = from_[0] < 0 ? n : from_[0];
    keep_terminal(from_, static_cast<int>(previous_times_.size()));  // eq. W6.3
    guess_ = solver_.active_set();
    guess_.remap(from_);
    const Solution& old = solver_.solution();
    // Footstep variables: those of feet frozen since then are gone from the front.
    const int dropped = builder_.first_variable() - previous_first_;
    guess_.drop_footsteps(dropped, m);
    if (guess_solution_.footstep_shift.cols() != m) {
      guess_solution_.footstep_shift.setZero(2, m);
      guess_solution_.footstep_multiplier.setZero(2, m);
    }
    for (int v = 0; v < m; ++v) {
      const int from = v + dropped;
      const bool have = from >= 0 && from < old.footstep_count();
      guess_solution_.footstep_shift.col(v) =
          have ? Vector2(old.footstep_shift.col(from)) : Vector2::Zero();
      guess_solution_.footstep_multiplier.col(v) =
          have ? Vector2(old.footstep_multiplier.col(from)) : Vector2::Zero();
    }
    for (int k = 0; k < n; ++k) {
      const int f = from_[static_cast<std::size_t>(k)];
      const int from = f < 0 ? n - 1 : f;  // past the old window: its last sample
      guess_solution_.jerk.col(k) = old.jerk.col(from);
      guess_solution_.state.col(k) = old.state.col(from);
      guess_solution_.dynamics_multiplier.col(k) = old.dynamics_multiplier.col(from);
      guess_solution_.bound_multiplier.col(k) = old.bound_multiplier.col(from);
    }
    solve.hot = true;
    status = solver_.solve(problem_, guess_, &guess_solution_);
    if (status != SolveStatus::solved) {  // a hot start may go astray: try cold
      solve.time_us += solver_.info().solve_time_us;
      solve.retried_cold = true;
      ++summary_.cold_retries;
      status = solver_.solve(problem_);
    }
  } else {
    status = solver_.solve(problem_);
  }
  const SolveInfo& info = solver_.info();
  const Solution& sol = solver_.solution();
  solve.status = status;
  solve.iterations = info.iterations;
  solve.added = info.added;
  solve.removed = info.removed;
  solve.active_set_size = info.active_set_size;
  solve.time_us += info.solve_time_us;
  solve.objective = info.objective;
  solve.kkt = compute_kkt_residuals(problem_, sol);

  // What to apply: the solution when solved, or when the iteration limit left a feasible
  // point (bounds and dynamics hold to 1e-6); else the last applied plan (docs 6.3).
  Vector2 u;
  const bool usable =
      status == SolveStatus::solved ||
      (status == SolveStatus::iteration_limit && finite(sol) &&
       solve.kkt.bound_violation <= 1e-6 && solve.kkt.dynamics_relative <= 1e-6);
  if (usable) {
    u = sol.jerk.col(0);
    solve.applied = Applied::solution;
    have_fallback_ = true;
    fallback_start_ = now_;
    std::copy(builder_.times().begin(), builder_.times().end(), fallback_times_.begin());
    fallback_jerk_ = sol.jerk;
    if (adaptation_) adopt_shifts(sol);
  } else {
    u = fallback_jerk(now_, solve.applied);
  }
  // Hot start only from a solved QP.
  have_previous_ = status == SolveStatus::solved;
  if (have_previous_) {
    std::copy(builder_.times().begin(), builder_.times().end(), previous_times_.begin());
    previous_first_ = builder_.first_variable();
  }

  // Statistics.
  ++summary_.qps;
  if (status == SolveStatus::solved) {
    ++summary_.solved;
  } else {
    ++summary_.failures;
    if (status == SolveStatus::iteration_limit) ++summary_.iteration_limit;
    if (status == SolveStatus::numerical_failure) ++summary_.numerical_failure;
    if (status == SolveStatus::invalid_problem) ++summary_.invalid_problem;
  }
  if (solve.applied != Applied::solution) ++summary_.fallbacks;
  summary_.max_qp_bound_violation =
      std::max(summary_.max_qp_bound_violation, solve.kkt.bound_violation);
  summary_.max_kkt_relative = std::max(summary_.max_kkt_relative, solve.kkt.max_relative());
  solve_times_.push_back(solve.time_us);
  iterations_sum_ += solve.iterations;
  summary_.iterations_max = std::max(summary_.iterations_max, solve.iterations);
  summary_.active_set_max = std::max(summary_.active_set_max, solve.active_set_size);
  summary_.footstep_variables_max = std::max(summary_.footstep_variables_max, m);

  // Apply u for one control period, exactly (the jerk is constant over the first sample,
  // which lasts at least one control period).
  const double dt = to_seconds(scenario_.control_period);
  state_.x = integrate_com(state_.x, u.x(), dt);
  state_.y = integrate_com(state_.y, u.y(), dt);
  tick.jerk = u;
  now_ += scenario_.control_period;
  push_now_.setZero();
  while (next_disturbance_ < scenario_.disturbances.size() &&
         scenario_.disturbances[next_disturbance_].t <= now_) {
    push_now_ += scenario_.disturbances[next_disturbance_++].delta_velocity;
  }
  state_.x(1) += push_now_.x();
  state_.y(1) += push_now_.y();
}

TickRecord WalkSimulation::final_record() {
  TickRecord r = record(now_);
  observe(r);
  summary_.final_state = r;
  summary_.finished_plan = now_ >= plan_.end();
  summary_.at_rest = r.com.velocity().lpNorm<Eigen::Infinity>() <= 1e-3 &&
                     r.com.acceleration().lpNorm<Eigen::Infinity>() <= 1e-2;
  finish_summary();
  return r;
}

void WalkSimulation::finish_summary() {
  if (solve_times_.empty()) return;
  summary_.solve_time_median_us = percentile(solve_times_, 0.5);
  summary_.solve_time_p90_us = percentile(solve_times_, 0.9);
  summary_.solve_time_max_us = *std::max_element(solve_times_.begin(), solve_times_.end());
  double sum = 0.0;
  for (double t : solve_times_) sum += t;
  summary_.solve_time_mean_us = sum / static_cast<double>(solve_times_.size());
  summary_.iterations_mean = iterations_sum_ / static_cast<double>(solve_times_.size());
}

FootstepRow footstep_row(const WalkSimulation& sim, int i) {
  const std::size_t k = static_cast<std::size_t>(i);
  const Footstep& f = sim.plan().footsteps()[k];
  const Footstep& p = sim.planned().footsteps()[k];
  FootstepRow r;
  r.index = i;
  r.side = f.side;
  r.x = f.x;
  r.y = f.y;
  r.theta = f.theta;
  r.t_start = to_seconds(sim.plan().landing(i));
  r.t_end = to_seconds(sim.plan().lift_off(i));
  r.planned_x = p.x;
  r.planned_y = p.y;
  r.planned_theta = p.theta;
  r.shift_x = sim.footstep_shifts()[k].x();
  r.shift_y = sim.footstep_shifts()[k].y();
  return r;
}

WalkSummary run_walk(const Scenario& scenario,
                     const std::function<void(const TickRecord&)>& on_tick,
                     const std::function<void(const SolveRecord&)>& on_solve) {
  WalkSimulation sim(scenario);
  TickRecord tick;
  SolveRecord solve;
  while (!sim.finished()) {
    sim.step(tick, solve);
    if (on_tick) on_tick(tick);
    if (on_solve) on_solve(solve);
  }
  const TickRecord last = sim.final_record();
  if (on_tick) on_tick(last);
  return sim.summary();
}

}  // namespace zmpc::walking
