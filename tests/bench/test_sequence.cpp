// The QP sequences: which QPs are kept (the initial and final double supports left out), the
// sample grids, and the closed loop (each QP starts where the previous one's jerks lead).

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc::bench {
namespace {

// examples/straight.yaml's timing: 1 s initial double support, then per step 0.7 s single
// support, with 0.1 s double supports between steps. The walking part of S steps is
// [1.0, 1.0 + 0.8 S - 0.1) s: 40 S - 5 control steps of 20 ms, after 50 left out.
TEST(BenchSequence, KeepsTheWalkingPartOnly) {
  for (int steps : {1, 3}) {
    const WalkSequence seq = make_walk_sequence(paper_walk(steps));
    EXPECT_EQ(seq.excluded_initial, 50);
    ASSERT_EQ(static_cast<int>(seq.qps.size()), 40 * steps - 5) << steps;
    EXPECT_EQ(seq.first_t, 1000000);
    EXPECT_EQ(seq.last_t, 1000000 + (40 * steps - 6) * 20000);
    EXPECT_EQ(seq.qps.front().kind, walking::PhaseKind::single_support);
    EXPECT_EQ(seq.qps.back().kind, walking::PhaseKind::single_support);
    for (std::size_t i = 1; i < seq.qps.size(); ++i)
      EXPECT_EQ(seq.qps[i].t - seq.qps[i - 1].t, 20000);
  }
}

TEST(BenchSequence, UniformGrid) {
  const WalkSequence seq = make_walk_sequence(paper_walk(1));
  EXPECT_NEAR(seq.T_min, 0.02, 1e-15);
  EXPECT_NEAR(seq.T_max, 0.02, 1e-15);
  EXPECT_NEAR(seq.com_height_min, 0.8, 1e-15);
  EXPECT_NEAR(seq.com_height_max, 0.8, 1e-15);
  for (const QpCase& qp : seq.qps) {
    ASSERT_EQ(qp.problem.size(), 75);
    EXPECT_EQ(qp.times.back() - qp.t, 1500000);
    for (const PreviewSample& s : qp.problem.preview) EXPECT_NEAR(s.h, 0.8 / kGravity, 1e-15);
  }
}

// g(x) = (x + x^2) / 2: T_k = P (g(k/N) - g((k-1)/N)) = P (2k - 1 + N) / (2 N^2), from
// 0.5 P/N + P/(2N^2) (k = 1) to 1.5 P/N - P/(2N^2) (k = N), within a microsecond's rounding.
TEST(BenchSequence, NonuniformGridHasTheSamePreviewLength) {
  const std::vector<WalkSetup> setups = discretisation_scenarios(1);
  ASSERT_EQ(setups.size(), 4u);
  EXPECT_EQ(setups[0].scenario, "uniform");
  const WalkSequence seq = make_walk_sequence(setups[1]);
  const double P = 1.5, N = 75;
  EXPECT_NEAR(seq.T_min, 0.5 * P / N + P / (2 * N * N), 1.1e-6);
  EXPECT_NEAR(seq.T_max, 1.5 * P / N - P / (2 * N * N), 1.1e-6);
  for (const QpCase& qp : seq.qps) {
    EXPECT_EQ(qp.times.back() - qp.t, 1500000);
    double sum = 0.0;
    for (const PreviewSample& s : qp.problem.preview) sum += s.T;
    EXPECT_NEAR(sum, 1.5, 1e-12);
  }
}

TEST(BenchSequence, VaryingHeightStaysInItsRange) {
  const WalkSequence seq = make_walk_sequence(discretisation_scenarios(3)[2]);
  EXPECT_NEAR(seq.com_height_min, 0.7, 1e-9);
  EXPECT_NEAR(seq.com_height_max, 0.8, 1e-9);
  bool varies = false;
  for (const QpCase& qp : seq.qps)
    for (const PreviewSample& s : qp.problem.preview) {
      EXPECT_GE(s.h, 0.7 / kGravity - 1e-12);
      EXPECT_LE(s.h, 0.8 / kGravity + 1e-12);
      varies |= std::fabs(s.h - qp.problem.preview.front().h) > 1e-4;
    }
  EXPECT_TRUE(varies);
}

// The next QP's initial state is the current QP's optimum advanced by one control period:
// on the uniform grid (T = dt) it is the solution's state at sample 1; on the nonuniform grid
// (T_1 < dt) it is sample 1's state advanced through part of sample 2 with u_1, by the
// ZMP-form dynamics (eq. 1.3) rather than the sequence's own CoM-form integration.
TEST(BenchSequence, ClosedLoopAppliesTheOptimalJerks) {
  for (const WalkSetup& setup : {paper_walk(1), discretisation_scenarios(1)[3]}) {
    const WalkSequence seq = make_walk_sequence(setup);
    ActiveSetSolver solver(75);
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < seq.qps.size(); ++i) {
      const Problem& p = seq.qps[i].problem;
      ASSERT_EQ(solver.solve(p), SolveStatus::solved);
      const Solution& s = solver.solution();
      const Problem& next = seq.qps[i + 1].problem;
      Vector6 x = s.state.col(0);
      const Tick t1 = seq.qps[i].times[0];
      const Tick until = seq.qps[i].t + setup.control_period;
      if (t1 < until) {
        const double tau = walking::to_seconds(until - t1);
        const SampleDynamics d = SampleDynamics::make(tau, p.preview[0].h, next.initial.h);
        x = d.step(x, Vector2(s.jerk.col(1)));
      } else {
        ASSERT_EQ(t1, until);
        EXPECT_NEAR(next.initial.h, p.preview[0].h, 1e-15);
      }
      worst = std::max(worst, (x - next.initial.stacked()).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LT(worst, 1e-12) << setup.scenario;
  }
}

// N = 6 (T = 250 ms, replanned every 20 ms) diverges in the y axis within the walk: reported
// as such, before a QP becomes invalid.
TEST(BenchSequence, ReportsADivergingLoop) {
  WalkSetup s = paper_walk(10);
  s.samples = 6;
  try {
    make_walk_sequence(s);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("diverges"), std::string::npos) << e.what();
  }
}

// The turning walk: the footsteps of walking::generate_footsteps with turn = 0.16 rad, so
// the preview's angles run from 0 to the last footstep's; the straight walk's are all 0.
// Every QP is solved to the KKT tolerance.
TEST(BenchSequence, TurningWalkRotatesTheSupports) {
  walking::FootstepGenerator g;
  g.steps = 3, g.step_length = 0.2, g.step_width = 0.2, g.turn = 0.16;
  double last = 0.0;
  for (const walking::Footstep& f : walking::generate_footsteps(g))
    last = std::max(last, f.theta);
  ASSERT_GT(last, 0.3);
  const WalkSequence turning = make_walk_sequence(turning_walk(3));
  const WalkSequence straight = make_walk_sequence(paper_walk(3));
  EXPECT_EQ(turning.setup.scenario, "turning");
  ASSERT_EQ(turning.qps.size(), straight.qps.size());
  double lo = INFINITY, hi = -INFINITY;
  ActiveSetSolver solver(75);
  for (const QpCase& qp : turning.qps) {
    for (const PreviewSample& s : qp.problem.preview)
      lo = std::min(lo, s.theta), hi = std::max(hi, s.theta);
    ASSERT_EQ(solver.solve(qp.problem), SolveStatus::solved);
    EXPECT_LE(compute_kkt_residuals(qp.problem, solver.solution()).max_relative(), 1e-9);
  }
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, last, 1e-12);
  for (const QpCase& qp : straight.qps)
    for (const PreviewSample& s : qp.problem.preview) ASSERT_EQ(s.theta, 0.0);
}

TEST(BenchSequence, RejectsBadSetups) {
  WalkSetup s = paper_walk(1);
  s.samples = 0;
  EXPECT_THROW(make_walk_sequence(s), std::invalid_argument);
  s = paper_walk(1);
  s.control_period = 0;
  EXPECT_THROW(make_walk_sequence(s), std::invalid_argument);
  s = paper_walk(1);
  s.samples = 2000000;
  EXPECT_THROW(make_walk_sequence(s), std::invalid_argument);
  s = paper_walk(0);
  EXPECT_THROW(make_walk_sequence(s), std::invalid_argument);
  for (double turn : {1.6, -1.6, static_cast<double>(NAN)}) {
    s = turning_walk(1);
    s.turn = turn;
    EXPECT_THROW(make_walk_sequence(s), std::invalid_argument) << turn;
  }
}

}  // namespace
}  // namespace zmpc::bench
