// The preview window builder: sample times, heights, rectangles, and the hot-start shift.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/model/problem.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/preview.hpp"

namespace zmpc::walking {
namespace {

WalkPlan make_plan(Tick ss, Tick ds, double turn = 0.25) {
  FootstepGenerator g;
  g.steps = 6;
  g.turn = turn;
  g.step_length = 0.2;
  Timing t;
  t.single_support = ss;
  t.double_support = ds;
  t.initial_double_support = 1000000;
  t.final_double_support = 1500000;
  return WalkPlan(generate_footsteps(g), t, FootGeometry{});
}

HeightProfile dipping_profile() {
  return HeightProfile({{0, 0.8}, {2000000, 0.8}, {4000000, 0.7}, {6000000, 0.75}},
                       HeightProfile::Interpolation::smooth);
}

struct Case {
  Sampling sampling;
  FirstSample first;
  Tick dt, period;
  int samples;
};

const Case kCases[] = {
    {Sampling::uniform, FirstSample::regular, 20000, 20000, 75},
    {Sampling::uniform, FirstSample::regular, 5000, 20000, 75},
    {Sampling::uniform, FirstSample::control, 5000, 20000, 76},
    {Sampling::aligned, FirstSample::regular, 5000, 20000, 75},
    {Sampling::aligned, FirstSample::regular, 10000, 100000, 20},
    {Sampling::aligned, FirstSample::control, 10000, 100000, 20},
};

/// Checks every sample of the window built at `now` against the plan and the profile.
void check_window(const WalkPlan& plan, const HeightProfile& height, const Case& c, Tick now) {
  PreviewBuilder builder({c.samples, c.period, c.sampling, c.first}, c.dt);
  CoMState state;
  state.x = Vector3(0.1, 0.2, 0.3);
  state.y = Vector3(-0.05, 0.1, -0.2);
  Problem p;
  builder.build(plan, height, now, state, p);
  ASSERT_EQ(p.size(), c.samples);
  const std::vector<Tick>& t = builder.times();

  // The initial state in ZMP form at h_0 = c^z(now) / g.
  EXPECT_DOUBLE_EQ(p.initial.h, height.at(now) / kGravity);
  EXPECT_DOUBLE_EQ(p.initial.zmp.x(), 0.1 - p.initial.h * 0.3);
  EXPECT_DOUBLE_EQ(p.initial.velocity.y(), 0.1);

  double sum_T = 0.0;
  Tick previous = now;
  for (int k = 0; k < c.samples; ++k) {
    const PreviewSample& s = p.preview[k];
    SCOPED_TRACE(::testing::Message() << "now " << now << " sample " << k + 1);
    // T_k: the time from the previous sample, whole control periods, at most T.
    ASSERT_GT(t[k], previous);
    EXPECT_DOUBLE_EQ(s.T, to_seconds(t[k] - previous));
    EXPECT_EQ((t[k] - previous) % c.dt, 0);
    EXPECT_LE(t[k] - previous, c.period);
    if (c.sampling == Sampling::uniform) {
      EXPECT_EQ(t[k] - previous,
                k == 0 && c.first == FirstSample::control ? c.dt : c.period);
    }
    if (k == 0 && c.first == FirstSample::control) {
      EXPECT_EQ(t[0], now + c.dt);
    }
    sum_T += s.T;
    // h_k follows the profile at t_k.
    EXPECT_DOUBLE_EQ(s.h, height.at(t[k]) / kGravity);
    // The rectangle in force at t_k, its centre as the reference, inside the bounds.
    const Rectangle r = plan.support(t[k]);
    EXPECT_DOUBLE_EQ(s.theta, r.theta);
    EXPECT_EQ(s.zmp_ref, r.centre);
    const Eigen::Rotation2Dd rot(s.theta);
    const Vector2 ref_local = rot.inverse() * s.zmp_ref;
    EXPECT_TRUE((s.zmp_min.array() < ref_local.array()).all());
    EXPECT_TRUE((ref_local.array() < s.zmp_max.array()).all());
    EXPECT_NEAR((s.zmp_max - s.zmp_min).x(), 2.0 * r.half_size.x(), 1e-12);
    // Aligned: no sample straddles a support switch.
    if (c.sampling == Sampling::aligned) {
      for (const Phase& ph : plan.phases()) {
        EXPECT_FALSE(previous < ph.start && ph.start < t[k]) << "switch at " << ph.start;
      }
    }
    previous = t[k];
  }
  // The T_k add up to the preview's duration.
  EXPECT_NEAR(sum_T, to_seconds(t.back() - now), 1e-12);
  // Aligned: every support switch inside the window is a sample time.
  if (c.sampling == Sampling::aligned) {
    for (const Phase& ph : plan.phases()) {
      if (ph.start <= now || ph.start > t.back()) continue;
      EXPECT_TRUE(std::binary_search(t.begin(), t.end(), ph.start)) << "switch " << ph.start;
    }
  }
  EXPECT_TRUE(check_problem(p).ok) << check_problem(p).message;
}

TEST(PreviewBuilder, WindowsMatchThePlanAndTheProfile) {
  const WalkPlan plan = make_plan(750000, 150000);
  const HeightProfile height = dipping_profile();
  for (const Case& c : kCases) {
    SCOPED_TRACE(::testing::Message() << to_string(c.sampling) << "/" << to_string(c.first)
                                      << " dt " << c.dt << " T " << c.period);
    for (Tick now = 0; now <= plan.end() + 1000000; now += 7 * c.dt)
      check_window(plan, height, c, now);
  }
}

TEST(PreviewBuilder, AlignedCutsPhasesIntoNearlyEqualSamples) {
  // 0.75 s single supports with T = 100 ms and dt = 10 ms: 8 samples, 3 of 100 ms then 5 of
  // 90 ms; 0.15 s double supports: 2 samples of 80 and 70 ms.
  const WalkPlan plan = make_plan(750000, 150000);
  const Phase& ss = plan.phases()[2];
  ASSERT_EQ(ss.kind, PhaseKind::single_support);
  std::vector<Tick> t(12);
  aligned_boundaries(plan, 100000, 10000, ss.start, 12, t.data());
  const Tick expected[] = {100000, 100000, 100000, 90000, 90000, 90000, 90000, 90000,
                           80000,  70000};
  Tick previous = ss.start;
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(t[k] - previous, expected[k]) << k;
    previous = t[k];
  }
  EXPECT_EQ(t[7], ss.end);
  EXPECT_EQ(t[9], plan.phases()[4].start);
  // Mid-phase, the window starts at the next boundary.
  aligned_boundaries(plan, 100000, 10000, ss.start + 150000, 1, t.data());
  EXPECT_EQ(t[0], ss.start + 200000);
  // After the plan: multiples of T from its end.
  aligned_boundaries(plan, 100000, 10000, plan.end() + 250000, 2, t.data());
  EXPECT_EQ(t[0], plan.end() + 300000);
  EXPECT_EQ(t[1], plan.end() + 400000);
}

TEST(PreviewBuilder, AfterThePlanThePreviewKeepsTheFinalSupport) {
  const WalkPlan plan = make_plan(700000, 100000);
  PreviewBuilder builder({75, 20000, Sampling::uniform, FirstSample::regular}, 20000);
  Problem p;
  builder.build(plan, HeightProfile(0.8), plan.end() - 200000, CoMState{}, p);
  const Rectangle final_rect = plan.support(plan.end());
  for (int k = 10; k < 75; ++k) {
    EXPECT_EQ(p.preview[k].zmp_ref, final_rect.centre) << k;
    EXPECT_DOUBLE_EQ(p.preview[k].theta, final_rect.theta) << k;
  }
}

TEST(PreviewBuilder, RejectsBadSettings) {
  EXPECT_THROW(PreviewBuilder({0, 20000, Sampling::uniform, FirstSample::regular}, 20000),
               std::invalid_argument);
  EXPECT_THROW(PreviewBuilder({75, 25000, Sampling::uniform, FirstSample::regular}, 20000),
               std::invalid_argument);
  EXPECT_THROW(PreviewBuilder({75, 20000, Sampling::uniform, FirstSample::regular}, 0),
               std::invalid_argument);
}

// Footstep adaptation: the shares. The shifted rectangle of every sample, sum_i a_ki Delta r_i
// added to its reference and (in its frame) to its bounds, must be exactly the rectangle of
// the plan whose feet were moved by Delta r_i (W3.1 is affine in the positions).
TEST(PreviewBuilder, FootstepSharesMoveTheRectangleWithTheFeet) {
  const WalkPlan plan = make_plan(700000, 100000, 0.25);  // turning: the frames matter
  const HeightProfile height(0.8);
  FootstepAdaptation a;
  a.enabled = true;
  a.shift_min = Vector2(-0.15, -0.1);
  a.shift_max = Vector2(0.15, 0.1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int with_variables = 0, double_shares = 0;
  for (const Case& c : kCases) {
    SCOPED_TRACE(::testing::Message() << to_string(c.sampling) << "/" << to_string(c.first)
                                      << " dt " << c.dt << " T " << c.period);
    PreviewBuilder adaptive({c.samples, c.period, c.sampling, c.first}, c.dt, a);
    PreviewBuilder fixed({c.samples, c.period, c.sampling, c.first}, c.dt);
    for (Tick now = 0; now <= plan.end() + 500000; now += 9 * c.dt) {
      SCOPED_TRACE(::testing::Message() << "now " << now);
      Problem p, q;
      adaptive.build(plan, height, now, CoMState{}, p);
      ASSERT_TRUE(check_problem(p).ok) << check_problem(p).message;
      const int m = p.footstep_count(), first = adaptive.first_variable();
      ASSERT_EQ(m, adaptive.variable_count());
      // The variables: every footstep from the first not landed to the last the window uses.
      int expected_first = 2;
      while (expected_first < static_cast<int>(plan.footsteps().size()) &&
             plan.landing(expected_first) <= now)
        ++expected_first;
      int last_used = -1;
      for (int phase : adaptive.phases()) last_used = std::max(last_used, plan.phases()[phase].to);
      EXPECT_EQ(first, expected_first);
      EXPECT_EQ(m, std::max(0, last_used - expected_first + 1));
      if (m > 0) ++with_variables;
      // Random shifts within the limits; the plan with the feet moved by them.
      Eigen::Matrix<double, 2, Eigen::Dynamic> shifts(2, m);
      WalkPlan moved = plan;
      for (int v = 0; v < m; ++v) {
        const Footstep& f = plan.footsteps()[first + v];
        EXPECT_EQ(p.footsteps[v].theta, f.theta);
        EXPECT_EQ(p.footsteps[v].shift_min, a.shift_min);
        EXPECT_EQ(p.footsteps[v].weight, a.weight);
        shifts.col(v) = Vector2(0.15 * unit(rng), 0.1 * unit(rng));
        moved.set_position(first + v, f.position() + p.footsteps[v].world_shift(shifts.col(v)));
      }
      fixed.build(moved, height, now, CoMState{}, q);
      EXPECT_EQ(q.footstep_count(), 0);
      for (int k = 1; k <= p.size(); ++k) {
        const PreviewSample& ps = p.preview[k - 1];
        const PreviewSample& qs = q.preview[k - 1];
        SCOPED_TRACE(::testing::Message() << "sample " << k);
        EXPECT_EQ(qs.footsteps[0].index, -1);
        const Phase& ph = plan.phases()[adaptive.phases()[k - 1]];
        int used = 0;
        for (const FootstepShare& f : ps.footsteps) {
          if (f.index < 0) continue;
          ++used;
          const int footstep = first + f.index;
          EXPECT_TRUE(footstep == ph.from || footstep == ph.to);
          if (ph.kind == PhaseKind::single_support) {
            EXPECT_EQ(f.share, 1.0);
          }
        }
        if (used == 2) ++double_shares;
        const Vector2 d = p.support_shift(k, shifts);
        EXPECT_LE((ps.zmp_ref + d - qs.zmp_ref).lpNorm<Eigen::Infinity>(), 1e-14);
        EXPECT_NEAR(ps.theta, qs.theta, 1e-14);
        const Vector2 local = Eigen::Rotation2Dd(ps.theta).inverse() * d;
        EXPECT_LE((ps.zmp_min + local - qs.zmp_min).lpNorm<Eigen::Infinity>(), 1e-14);
        EXPECT_LE((ps.zmp_max + local - qs.zmp_max).lpNorm<Eigen::Infinity>(), 1e-14);
      }
    }
  }
  EXPECT_GT(with_variables, 50);
  EXPECT_GT(double_shares, 10);  // double supports between two adaptable feet were seen
}

TEST(PreviewBuilder, FootstepsFreezeBeforeLandingAndAreCounted) {
  const WalkPlan plan = make_plan(700000, 100000);
  FootstepAdaptation a;
  a.enabled = true;
  a.freeze_before = 200000;
  PreviewBuilder b({75, 20000, Sampling::uniform, FirstSample::regular}, 20000, a);
  Problem p;
  // Footstep 3 lands at the end of the single support on 2.
  const Tick land = plan.landing(3);
  b.build(plan, HeightProfile(0.8), land - 220000, CoMState{}, p);
  EXPECT_EQ(b.first_variable(), 3);
  b.build(plan, HeightProfile(0.8), land - 200000, CoMState{}, p);
  EXPECT_EQ(b.first_variable(), 4);
  EXPECT_TRUE(check_problem(p).ok);
  // A frozen footstep's samples have no share.
  for (int k = 0; k < p.size(); ++k)
    for (const FootstepShare& f : p.preview[k].footsteps)
      if (f.index >= 0) {
        EXPECT_GE(b.first_variable() + f.index, 4);
      }
  // At most max_footsteps variables.
  a.freeze_before = 0;
  a.max_footsteps = 1;
  PreviewBuilder one({75, 20000, Sampling::uniform, FirstSample::regular}, 20000, a);
  for (Tick now = 0; now < plan.end(); now += 20000) {
    one.build(plan, HeightProfile(0.8), now, CoMState{}, p);
    EXPECT_LE(p.footstep_count(), 1);
    EXPECT_TRUE(check_problem(p).ok);
  }
  // Mirrored lateral limits: a right foot's y range is the left one's reflected.
  FootstepAdaptation mirrored;
  mirrored.enabled = true;
  mirrored.shift_min = Vector2(-0.1, -0.05);
  mirrored.shift_max = Vector2(0.1, 0.2);
  mirrored.mirror_right = true;
  PreviewBuilder mb({75, 20000, Sampling::uniform, FirstSample::regular}, 20000, mirrored);
  int lefts = 0, rights = 0;
  for (Tick now = 0; now < plan.end(); now += 100000) {
    mb.build(plan, HeightProfile(0.8), now, CoMState{}, p);
    ASSERT_TRUE(check_problem(p).ok) << check_problem(p).message;
    for (int v = 0; v < p.footstep_count(); ++v) {
      const bool right = plan.footsteps()[mb.first_variable() + v].side == Side::right;
      (right ? rights : lefts)++;
      EXPECT_EQ(p.footsteps[v].shift_min, right ? Vector2(-0.1, -0.2) : Vector2(-0.1, -0.05));
      EXPECT_EQ(p.footsteps[v].shift_max, right ? Vector2(0.1, 0.05) : Vector2(0.1, 0.2));
    }
  }
  EXPECT_GT(lefts, 0);
  EXPECT_GT(rights, 0);
  // Without adaptation: none, and no shares.
  PreviewBuilder none({75, 20000, Sampling::uniform, FirstSample::regular}, 20000);
  none.build(plan, HeightProfile(0.8), land - 300000, CoMState{}, p);
  EXPECT_EQ(p.footstep_count(), 0);
  for (int k = 0; k < p.size(); ++k) EXPECT_EQ(p.preview[k].footsteps[0].index, -1);
  // Bad settings.
  FootstepAdaptation bad = a;
  bad.shift_min.x() = 0.01;
  EXPECT_THROW(PreviewBuilder({75, 20000, Sampling::uniform, FirstSample::regular}, 20000, bad),
               std::invalid_argument);
  bad = a;
  bad.weight = 0.0;
  EXPECT_THROW(PreviewBuilder({75, 20000, Sampling::uniform, FirstSample::regular}, 20000, bad),
               std::invalid_argument);
}

// The sample times of the window built at `now` with the settings of c.
std::vector<Tick> window_times(const WalkPlan& plan, const Case& c, Tick now) {
  PreviewBuilder b({c.samples, c.period, c.sampling, c.first}, c.dt);
  std::vector<Tick> t;
  b.sample_times(plan, now, t);
  return t;
}

TEST(BestShift, MatchesSampleTimes) {
  const WalkPlan plan = make_plan(700000, 100000);
  auto times = [&](const Case& c, Tick now) { return window_times(plan, c, now); };
  // dt = T: one sample has elapsed.
  const Case same{Sampling::uniform, FirstSample::regular, 20000, 20000, 75};
  EXPECT_EQ(best_shift(times(same, 100000), times(same, 120000), 2), 1);
  // Sliding 20 ms samples, 5 ms control: the old samples sit 5 ms from the new: no shift.
  const Case slide{Sampling::uniform, FirstSample::regular, 5000, 20000, 75};
  EXPECT_EQ(best_shift(times(slide, 100000), times(slide, 105000), 2), 0);
  // ... but 15 ms of a 20 ms sample is closer to one sample than to none.
  EXPECT_EQ(best_shift(times(slide, 100000), times(slide, 115000), 2), 1);
  // A fixed grid: 1 when a grid point has passed, else 0 (the same grid points).
  const Case grid{Sampling::aligned, FirstSample::regular, 5000, 20000, 75};
  EXPECT_EQ(best_shift(times(grid, 100000), times(grid, 105000), 2), 0);
  EXPECT_EQ(best_shift(times(grid, 115000), times(grid, 120000), 2), 1);
  const std::vector<Tick> a = times(grid, 105000), b = times(grid, 110000);
  EXPECT_EQ(a, b);  // same window, the first sample shortened
  // Never beyond max_shift.
  EXPECT_EQ(best_shift(times(same, 100000), times(same, 200000), 2), 2);
}


// match_samples gives best_shift's map where one shift matches every sample, and otherwise
// the nearest old sample of each new one (checked against a brute-force search).
TEST(MatchSamples, NearestOldSampleOfEachNewOne) {
  const WalkPlan plan = make_plan(700000, 100000);
  auto times = [&](const Case& c, Tick now) { return window_times(plan, c, now); };
  std::vector<int> from;
  const Case same{Sampling::uniform, FirstSample::regular, 20000, 20000, 75};
  const Case slide{Sampling::uniform, FirstSample::regular, 5000, 20000, 75};
  const Case grid{Sampling::aligned, FirstSample::regular, 5000, 20000, 75};
  struct Step { Case c; Tick before, after; };
  for (const Step& st : {Step{same, 100000, 120000}, Step{slide, 100000, 105000},
                         Step{slide, 100000, 115000}, Step{grid, 100000, 105000},
                         Step{grid, 115000, 120000}}) {
    const std::vector<Tick> old_t = times(st.c, st.before), new_t = times(st.c, st.after);
    const int s = best_shift(old_t, new_t, 2);
    match_samples(old_t, new_t, from);
    ASSERT_EQ(from.size(), new_t.size());
    for (std::size_t k = 0; k + s < old_t.size(); ++k) EXPECT_EQ(from[k], static_cast<int>(k) + s);
    for (std::size_t k = old_t.size() - s; k < new_t.size(); ++k) EXPECT_EQ(from[k], -1);
  }
  // A grid that grows with the horizon and moves with the clock (bench's nonuniform grid):
  // T from 10 to 30 ms; one shift cannot match both ends.
  std::vector<Tick> old_t, new_t;
  for (int k = 1; k <= 75; ++k) {
    const double x = k / 75.0;
    old_t.push_back(100000 + static_cast<Tick>(1.5e6 * (x + x * x) / 2));
    new_t.push_back(120000 + static_cast<Tick>(1.5e6 * (x + x * x) / 2));
  }
  match_samples(old_t, new_t, from);
  for (std::size_t k = 0; k < new_t.size(); ++k) {
    int best = -1;
    Tick best_d = 0;
    for (std::size_t j = 0; j < old_t.size(); ++j) {
      const Tick d = std::llabs(old_t[j] - new_t[k]);
      if (best < 0 || d <= best_d) best = static_cast<int>(j), best_d = d;
      else break;
    }
    const Tick last_length = old_t[74] - old_t[73];
    if (new_t[k] > old_t.back() && 2 * (new_t[k] - old_t.back()) >= last_length) best = -1;
    EXPECT_EQ(from[k], best) << "sample " << k;
  }
  EXPECT_EQ(from[0], 2);   // 10 ms samples near now: two of them elapsed in 20 ms
  EXPECT_EQ(from[60], 61);  // 25 ms samples further on: one
  EXPECT_EQ(from[74], -1);  // past the old window
}

// keep_terminal (eq. W6.3): the new last sample takes the old last one, a sample mapped to
// the old last one takes the one before it, everything else is match_samples' map.
TEST(KeepTerminal, LastTakesLastAndTheOldLastMovesBack) {
  std::vector<int> from = {1, 2, 3, 4, -1};  // a shift by one of a 5-sample window
  keep_terminal(from, 5);
  EXPECT_EQ(from, (std::vector<int>{1, 2, 3, 3, 4}));
  from = {2, 3, 4, -1, -1};  // by two: the sample between stays free
  keep_terminal(from, 5);
  EXPECT_EQ(from, (std::vector<int>{2, 3, 3, -1, 4}));
  from = {0, 1, 2, 3, 4};  // the same window: unchanged
  keep_terminal(from, 5);
  EXPECT_EQ(from, (std::vector<int>{0, 1, 2, 3, 4}));
  from = {-1, -1};  // an old window of one sample: unchanged
  keep_terminal(from, 1);
  EXPECT_EQ(from, (std::vector<int>{-1, -1}));
  from = {0, 0, 1, 2, 2};  // a finer new grid: two samples near the old last one
  keep_terminal(from, 3);
  EXPECT_EQ(from, (std::vector<int>{0, 0, 1, 1, 2}));
  from.clear();
  keep_terminal(from, 4);
  EXPECT_TRUE(from.empty());
}

// On the paper's walk the end of the preview binds alike in successive windows: with the
// terminal rule the hot start needs fewer EQPs, and reaches the same optima (exact mode).
TEST(KeepTerminal, HotStartOfThePaperWalkNeedsFewerIterations) {
  bench::WalkSetup setup = bench::paper_walk(4);
  const bench::WalkSequence seq = bench::make_walk_sequence(setup);
  int iterations[2] = {0, 0};
  for (int terminal = 0; terminal < 2; ++terminal) {
    ActiveSetSolver hot(setup.samples), cold(setup.samples);
    std::vector<Tick> previous;
    std::vector<int> from;
    for (const bench::QpCase& qp : seq.qps) {
      ASSERT_EQ(cold.solve(qp.problem), SolveStatus::solved);
      ActiveSet guess;
      if (!previous.empty()) {
        match_samples(previous, qp.times, from);
        if (terminal) keep_terminal(from, static_cast<int>(previous.size()));
        guess = hot.active_set();
        guess.remap(from);
      }
      ASSERT_EQ(hot.solve(qp.problem, guess), SolveStatus::solved);
      EXPECT_NEAR(hot.info().objective, cold.info().objective,
                  1e-9 * std::max(1.0, std::abs(cold.info().objective)));
      if (!previous.empty()) iterations[terminal] += hot.info().iterations;
      previous = qp.times;
    }
  }
  EXPECT_LT(iterations[1], iterations[0]);
}

}  // namespace
}  // namespace zmpc::walking
