#pragma once
// The closed loop: one QP per control step, the first jerk applied for one control period
// by exact integration, hot start from the shifted previous solution (docs/walking.md,
// Sec. 6), impulse disturbances, the fall criterion (Sec. 8) and footstep adaptation
// (Sec. 11).

#include <functional>
#include <vector>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/preview.hpp"
#include "zmpc/walking/scenario.hpp"

namespace zmpc::walking {

/// The state at one control tick (one row of trajectory.csv).
struct TickRecord {
  Tick t = 0;
  CoMState com;                   ///< (c, cdot, cddot) per axis
  double com_z = 0.0;             ///< c^z(t) [m]
  Vector2 zmp = Vector2::Zero();  ///< c - (c^z / g) cddot, eq. (1.1)
  Vector2 jerk = Vector2::Zero(); ///< applied over [t, t + dt) (zero on the last row)
  Vector2 push = Vector2::Zero(); ///< velocity change of the disturbances at t (included)
  Rectangle support;              ///< the ZMP support rectangle in force at t
  int phase = 0;
  PhaseKind kind = PhaseKind::double_support;
  Vector2 capture_point = Vector2::Zero();  ///< c + cdot sqrt(c^z / g)
  double fall_distance = 0.0;     ///< how far the capture point is outside the fall region
  double zmp_violation = 0.0;     ///< how far the ZMP is outside the support rectangle
};

/// What was applied after a QP.
enum class Applied {
  solution,       ///< the QP's first jerk
  previous_plan,  ///< the QP failed: the jerk the last applied plan had for this time
  zero_jerk,      ///< the QP failed and no earlier plan covers this time
};
const char* to_string(Applied applied);

/// One QP (one row of solver.csv).
struct SolveRecord {
  Tick t = 0;
  SolveStatus status = SolveStatus::not_run;
  int iterations = 0, added = 0, removed = 0, active_set_size = 0;
  int samples = 0;
  int footstep_variables = 0;  ///< adaptable footsteps in the QP (adaptation)
  int shift = 0;               ///< samples the hot-start guess was shifted by
  bool hot = false;            ///< hot started (else cold)
  bool retried_cold = false;   ///< the hot start failed and a cold solve followed
  double time_us = 0.0;        ///< the solver's own timing (both solves when retried)
  double objective = 0.0;
  KktResiduals kkt;            ///< recomputed from the problem data
  Applied applied = Applied::solution;
};

struct WalkSummary {
  int qps = 0, solved = 0, failures = 0;  ///< failures: final status not solved
  int iteration_limit = 0, numerical_failure = 0, invalid_problem = 0;
  int cold_retries = 0;        ///< hot starts that failed and were solved again cold
  int fallbacks = 0;           ///< steps that applied anything but the QP's own solution
  double max_zmp_violation = 0.0;       ///< closed loop, at the control ticks [m]
  double max_qp_bound_violation = 0.0;  ///< recomputed on every QP's solution
  double max_kkt_relative = 0.0;        ///< the largest KktResiduals::max_relative()
  double solve_time_median_us = 0.0, solve_time_p90_us = 0.0, solve_time_max_us = 0.0;
  double solve_time_mean_us = 0.0;
  double iterations_mean = 0.0;
  int iterations_max = 0;
  int active_set_max = 0;
  TickRecord final_state;
  bool finished_plan = false;  ///< reached the end of the plan (not stopped by a fall)
  bool fell = false;
  Tick fall_time = -1;
  double max_fall_distance = 0.0;
  bool at_rest = false;        ///< |cdot| <= 1e-3 m/s and |cddot| <= 1e-2 m/s^2 at the end
  // Footstep adaptation (zero without it).
  int footsteps_landed_adapted = 0;  ///< landed (frozen) with a shift above 0.1 mm
  double max_landing_shift = 0.0;    ///< the largest |Delta r| of a frozen footstep [m]
  int footstep_variables_max = 0;    ///< the most footstep variables in one QP
};

class WalkSimulation {
 public:
  /// The CoM starts at rest over the centre of the initial support. Allocates everything.
  /// Throws std::invalid_argument for weights, robot, fall or disturbance values outside the
  /// ranges load_scenario accepts (a scenario built or changed in code).
  explicit WalkSimulation(const Scenario& scenario);

  Tick now() const { return now_; }
  /// At the end of the plan, or stop_after past a fall.
  bool finished() const;
  /// One control step: the record of the state at now(), the QP solved there, then the
  /// state advanced by one control period (disturbances of the next tick applied).
  void step(TickRecord& tick, SolveRecord& solve);
  /// The record of the state at now() once finished (the last row); counted in the summary.
  TickRecord final_record();

  const WalkSummary& summary() const { return summary_; }
  const Scenario& scenario() const { return scenario_; }
  /// The plan walked: with adaptation, the footsteps where they land (frozen) or will land
  /// (the last solution's shifts); the fall region and footsteps.csv use it.
  const WalkPlan& plan() const { return plan_; }
  /// Mutable, for moving footsteps by hand: moved footsteps apply from the next step on.
  /// (With adaptation the QP's reference is reference(): move that one.)
  WalkPlan& plan() { return adaptation_ ? reference_ : plan_; }
  /// With adaptation: the plan the QP's shifts are relative to, i.e. the scenario's plan
  /// with the landed adaptations carried (WalkPlan::move_footstep); else plan().
  const WalkPlan& reference() const { return adaptation_ ? reference_ : plan_; }
  /// The scenario's plan, never moved.
  const WalkPlan& planned() const { return planned_; }
  /// Per footstep: the shift s_i (its own frame) of its last adaptation, relative to
  /// reference() at the time (final once it has frozen); zero if never adapted.
  const std::vector<Vector2>& footstep_shifts() const { return shifts_; }
  const Problem& problem() const { return problem_; }
  const PreviewBuilder& preview() const { return builder_; }
  const ActiveSetSolver& solver() const { return solver_; }
  const CoMState& state() const { return state_; }

 private:
  TickRecord record(Tick t) const;
  void observe(const TickRecord& r);
  void finish_summary();
  Vector2 fallback_jerk(Tick t, Applied& applied) const;
  void freeze_footsteps();
  void adopt_shifts(const Solution& sol);

  Scenario scenario_;
  bool adaptation_ = false;
  WalkPlan planned_;    // the scenario's
  WalkPlan reference_;  // adaptation: what the shifts are relative to
  WalkPlan plan_;       // walked
  std::vector<Vector2> shifts_;
  int frozen_ = 2;      // footsteps below are frozen
  int previous_first_ = 2;  // the last solved QP's first footstep variable
  PreviewBuilder builder_;
  ActiveSetSolver solver_;
  Problem problem_;
  CoMState state_;
  Tick now_ = 0;
  std::size_t next_disturbance_ = 0;
  Vector2 push_now_ = Vector2::Zero();  // applied at now_
  // Hot start: the previous window's times, guesses sized once.
  bool have_previous_ = false;
  std::vector<Tick> previous_times_;
  std::vector<int> from_;  ///< the hot-start sample map (match_samples)
  ActiveSet guess_;
  Solution guess_solution_;
  // Fallback: the last applied plan's jerks and sample times, and when it started.
  bool have_fallback_ = false;
  Tick fallback_start_ = 0;
  std::vector<Tick> fallback_times_;
  Eigen::Matrix<double, 2, Eigen::Dynamic> fallback_jerk_;
  // Statistics.
  WalkSummary summary_;
  std::vector<double> solve_times_;
  double iterations_sum_ = 0.0;
};

/// Runs a whole walk; every tick record (the final one included) and every QP record goes
/// to the callbacks (either may be empty).
WalkSummary run_walk(const Scenario& scenario,
                     const std::function<void(const TickRecord&)>& on_tick,
                     const std::function<void(const SolveRecord&)>& on_solve);

/// The fall region at t (docs/walking.md, Sec. 8): the convex hull of the full foot
/// rectangles (no safety margin) of the feet on the ground and of the next footstep.
/// Returns the distance from p to it (0 inside).
double fall_region_distance(const WalkPlan& plan, Tick t, const Vector2& p);

/// The footsteps.csv row values of footstep i of a simulation: the columns of
/// kFootstepColumns (index, side, x, y, theta, t_start, t_end, planned_x, planned_y,
/// planned_theta, shift_x, shift_y).
struct FootstepRow {
  int index = 0;
  Side side = Side::left;
  double x = 0.0, y = 0.0, theta = 0.0, t_start = 0.0, t_end = 0.0;
  double planned_x = 0.0, planned_y = 0.0, planned_theta = 0.0;
  double shift_x = 0.0, shift_y = 0.0;
};
FootstepRow footstep_row(const WalkSimulation& sim, int i);

}  // namespace zmpc::walking
