// The soak test (issue 7): a long closed-loop walk at 100 Hz with hot start, on a plan that
// goes straight and turns (a square loop, walked again and again), ending at rest. Checks
// that no QP fails, that nothing is allocated per control step after warm-up (the global
// operator new is counted, tests/support/counting_new.cpp) and RSS stays flat, and that the state does not drift: the ZMP
// stays in its rectangles, the capture point in the reach of the feet, the CoM near its
// support, and the walk ends at rest over the final support. ZMPC_SOAK_SECONDS sets the
// simulated duration (default 60 s, the CTest form); tools/soak.sh runs one hour.
// docs/robustness.md, Sec. 4.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <unistd.h>

#include "counting_new.hpp"

#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"

namespace zmpc::walking {
namespace {

// Timing in units of the 10 ms control period: a walk of n footsteps lasts
// initial + (n - 2) single + (n - 3) double + final (docs/walking.md, Sec. 3).
constexpr long kSingle = 70, kDouble = 10, kInitial = 100, kMinFinal = 300;

struct Plan {
  std::string yaml;
  long footsteps = 0;
  long periods = 0;  // control periods of the whole walk
};

// A square loop: 10 straight steps, then 8 steps turning pi/16 each (a right angle), four
// times, repeated; step 0.2 m, feet 0.2 m apart. The walking frame advances as in the
// generator (W2.1); the last footstep lands beside the previous one. The final double
// support takes what is left of `seconds` (at least 3 s), so that the walk lasts exactly
// `seconds` when that is a whole number of control periods.
Plan soak_plan(double seconds) {
  const long total = std::lround(seconds * 100.0);
  long n = std::max(4L, (total - kInitial - kMinFinal + 2 * kSingle + 3 * kDouble) /
                            (kSingle + kDouble));
  long final_periods = total - kInitial - (n - 2) * kSingle - (n - 3) * kDouble;
  while (final_periods < kMinFinal && n > 4) {
    --n;
    final_periods = total - kInitial - (n - 2) * kSingle - (n - 3) * kDouble;
  }
  final_periods = std::max(final_periods, kMinFinal);
  Plan plan;
  plan.footsteps = n;
  plan.periods = kInitial + (n - 2) * kSingle + (n - 3) * kDouble + final_periods;

  std::ostringstream y;
  y.precision(17);
  y << "name: soak\n"
       "robot: {com_height: 0.8, mass: 40, foot: {length: 0.2, width: 0.1}, "
       "safety_margin: 0.01}\n"
       "timing: {single_support: 0.7, double_support: 0.1, initial_double_support: 1.0, "
       "final_double_support: "
    << static_cast<double>(final_periods) / 100.0
    << "}\n"
       "control_period: 0.01\n"
       "preview: {samples: 75, period: 0.02, sampling: aligned}\n"
       "weights: {zmp: 2000, velocity: 150, acceleration: 0.02, jerk: 1}\n"
       "solver: {name: as, mode: exact, hot_start: true}\n"
       "footsteps:\n";
  Vector2 frame = Vector2::Zero();
  double heading = 0.0;
  const double step = 0.2, width = 0.2, turn = M_PI / 16.0;
  auto put = [&](long i) {
    const bool left = i % 2 == 0;  // footstep 0: the left foot, which swings first
    const Vector2 side = Eigen::Rotation2Dd(heading) * Vector2(0.0, left ? width / 2 : -width / 2);
    const Vector2 p = frame + side;
    y << "  - {x: " << p.x() << ", y: " << p.y() << ", theta: " << heading
      << ", side: " << (left ? "left" : "right") << "}\n";
  };
  put(0);
  put(1);
  for (long j = 1; j + 1 < n; ++j) {
    if (j + 2 < n) {  // every step but the last one advances the frame
      const double tau = (j - 1) % 18 >= 10 ? turn : 0.0;
      frame += Eigen::Rotation2Dd(heading + tau / 2) * Vector2(step, 0.0);
      heading += tau;
    }
    put(j + 1);
  }
  plan.yaml = y.str();
  return plan;
}

long resident_kib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

double seconds_from_environment() {
  const char* s = std::getenv("ZMPC_SOAK_SECONDS");
  return s != nullptr ? std::atof(s) : 60.0;
}

TEST(Soak, PlanLastsTheRequestedTime) {
  for (double seconds : {60.0, 3600.0}) {
    const Plan plan = soak_plan(seconds);
    const Scenario sc = parse_scenario(plan.yaml, "soak.yaml");
    EXPECT_EQ(sc.plan().end(), plan.periods * sc.control_period);
    EXPECT_EQ(plan.periods, std::lround(seconds * 100.0));
    EXPECT_EQ(static_cast<long>(sc.footsteps.size()), plan.footsteps);
  }
}

TEST(Soak, ClosedLoopStaysSolvedFlatAndBounded) {
  const double seconds = seconds_from_environment();
  ASSERT_GE(seconds, 20.0);
  const Plan plan = soak_plan(seconds);
  const Scenario sc = parse_scenario(plan.yaml, "soak.yaml");
  ASSERT_TRUE(sc.warnings.empty()) << sc.warnings.front();
  WalkSimulation sim(sc);
  const long steps = plan.periods;
  std::vector<double> times(static_cast<std::size_t>(steps), 0.0);  // touched now
  std::vector<long> rss;
  rss.reserve(static_cast<std::size_t>(steps / 6000 + 2));
  TickRecord tick;
  SolveRecord qp;
  constexpr long kWarmUp = 200;  // 2 s: the first steps size everything
  long done = 0, allocations = 0, worst_allocating_step = -1;
  double max_zmp_violation = 0.0, max_com_outside = 0.0, max_capture_outside = 0.0;
  int not_solved = 0;
  const long rss_start_kib = resident_kib();
  while (!sim.finished()) {
    const long before = test::allocation_count();
    sim.step(tick, qp);
    const long allocated = test::allocation_count() - before;
    if (done >= kWarmUp && allocated != 0) {
      allocations += allocated;
      if (worst_allocating_step < 0) worst_allocating_step = done;
    }
    if (qp.status != SolveStatus::solved) ++not_solved;
    times[static_cast<std::size_t>(done)] = qp.time_us;
    max_zmp_violation = std::max(max_zmp_violation, tick.zmp_violation);
    max_capture_outside = std::max(max_capture_outside, tick.fall_distance);
    max_com_outside = std::max(max_com_outside, tick.support.violation(tick.com.position()));
    if (done % 6000 == kWarmUp) rss.push_back(resident_kib());  // every simulated minute
    ++done;
  }
  const TickRecord last = sim.final_record();
  const WalkSummary& s = sim.summary();
  rss.push_back(resident_kib());

  std::printf("soak: %.0f s simulated, %ld QPs, %d not solved (%d cold retries, %d fallbacks)\n",
              seconds, done, not_solved, s.cold_retries, s.fallbacks);
  std::printf("soak: solve time median %.1f us, p99 %.1f us, max %.1f us; iterations mean "
              "%.2f, max %d; max relative KKT %.2e\n",
              percentile(times, 0.5), percentile(times, 0.99),
              *std::max_element(times.begin(), times.end()), s.iterations_mean,
              s.iterations_max, s.max_kkt_relative);
  std::printf("soak: RSS %ld KiB at start, %ld KiB after warm-up, %ld KiB at the end; "
              "%ld allocations after warm-up\n",
              rss_start_kib, rss.front(), rss.back(), allocations);
  std::printf("soak: ZMP outside its rectangle by %.2e m at most, CoM outside the support "
              "by %.3f m, capture point outside the feet's reach by %.3f m; final speed "
              "%.2e m/s, final CoM %.3f m from the final support centre\n",
              max_zmp_violation, max_com_outside, max_capture_outside,
              last.com.velocity().norm(), (last.com.position() - last.support.centre).norm());

  // Every one of the `steps` control steps solved its QP, hot started.
  EXPECT_EQ(done, steps);
  EXPECT_EQ(s.qps, steps);
  EXPECT_EQ(not_solved, 0);
  EXPECT_EQ(s.failures, 0);
  EXPECT_EQ(s.cold_retries, 0);
  EXPECT_EQ(s.fallbacks, 0);
  EXPECT_LE(s.max_kkt_relative, 1e-9);
  // Memory: nothing allocated per step after warm-up, and RSS flat: at most the pages of
  // the simulation's own per-QP statistics (one double per step, reserved at construction
  // and touched as the walk goes) and 1 MiB of slack.
  EXPECT_EQ(allocations, 0) << "first at step " << worst_allocating_step;
  EXPECT_LE(rss.back() - rss.front(), 1024 + steps * 8 / 1024);
  // No drift: the ZMP in its rectangle (a hard constraint, met exactly by every QP and by
  // the exact integration), the capture point inside the feet's reach (the fall criterion,
  // 0 in normal walking, docs/walking.md Sec. 8), the CoM within half a step length (0.1 m) of its
  // support rectangle, and at the end at rest over the middle of the final feet.
  EXPECT_LE(max_zmp_violation, 1e-9);
  EXPECT_FALSE(s.fell);
  EXPECT_EQ(max_capture_outside, 0.0);
  EXPECT_LE(max_com_outside, 0.1);
  EXPECT_TRUE(s.finished_plan);
  EXPECT_TRUE(s.at_rest);
  EXPECT_LE((last.com.position() - last.support.centre).norm(), 0.01);
}

}  // namespace
}  // namespace zmpc::walking
