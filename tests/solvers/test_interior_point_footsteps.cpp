// The interior-point solvers (primal-dual and the paper's barrier method) with footstep
// variables (paper Sec. IV-C; docs/formulation.md Sec. 7; docs/interior_point.md Sec. 7):
// KKT conditions recomputed from the problem (shift stationarity and bounds included), the
// exact active-set optimum and shifts, zero-width and unbounded shift ranges, warm start,
// the iteration limit and bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

constexpr double kKktTolerance = 1e-9;        // the solvers' default kkt_tolerance
constexpr double kObjectiveTolerance = 1e-6;  // relative, against the exact active set
constexpr double kShiftTolerance = 1e-5;      // [m]

using Method = InteriorPointSettings::Method;

InteriorPointSettings settings_for(Method m) {
  return m == Method::barrier ? InteriorPointSettings::paper_barrier()
                              : InteriorPointSettings::tight();
}
const char* name(Method m) { return m == Method::barrier ? "barrier" : "primal-dual"; }

std::string describe(const KktResiduals& r) {
  return "stat " + std::to_string(r.stationarity_relative) + " dyn " +
         std::to_string(r.dynamics_relative) + " bound " + std::to_string(r.bound_violation) +
         " compl " + std::to_string(r.complementarity_relative);
}

// The exact optimum, from the active-set solver (itself checked against a dense reference
// in test_active_set_footsteps.cpp).
struct Exact {
  double objective = 0.0;
  Solution solution;
  ActiveSet active;
};
Exact exact(const Problem& p) {
  ActiveSetSettings s;
  s.max_iterations = 100000;
  ActiveSetSolver solver(p.size(), s, std::max(4, p.footstep_count()));
  EXPECT_EQ(solver.solve(p), SolveStatus::solved) << solver.info().message;
  return {solver.info().objective, solver.solution(), solver.active_set()};
}

void expect_relative_near(double value, double reference, double tolerance,
                          const std::string& what) {
  EXPECT_LE(std::abs(value - reference), tolerance * std::max(1.0, std::abs(reference)))
      << what << ": " << value << " vs " << reference;
}

Problem footstep_problem(std::uint64_t seed, int n, int count, int variant) {
  test::RandomProblemOptions o;
  o.samples = n;
  o.outside = variant == 0 ? 0.0 : 0.3;
  o.push = variant == 2 ? 0.6 : 0.0;
  return test::with_random_footsteps(test::random_problem(seed, o), seed, count);
}

class BothMethods : public ::testing::TestWithParam<Method> {};

// Random windows with 1..4 footstep variables; pushes and references outside make the
// rectangles bind, so the shifts move and some reach their limits.
TEST_P(BothMethods, KktAndExactOptimumOnRandomProblems) {
  const Method method = GetParam();
  std::uint64_t seed = 1000;  // the seeds of test_active_set_footsteps.cpp
  int shifted = 0, shift_active = 0, cases = 0;
  for (int n : {1, 2, 5, 20, 75, 150, 300}) {
    for (int variant = 0; variant < 3; ++variant) {
      for (int count = 1; count <= 4; ++count, ++seed) {
        const Problem p = footstep_problem(seed, n, count, variant);
        const std::string what =
            std::string(name(method)) + " seed " + std::to_string(seed) + " n " +
            std::to_string(n) + " footsteps " + std::to_string(count);
        InteriorPointSolver solver(n, settings_for(method));
        ASSERT_EQ(solver.solve(p), SolveStatus::solved) << what << ": " << solver.info().message;
        const Solution& s = solver.solution();
        ASSERT_EQ(s.footstep_count(), count);
        const KktResiduals r = compute_kkt_residuals(p, s);
        EXPECT_LE(r.max_relative(), solver.settings().kkt_tolerance) << what << " " << describe(r);
        EXPECT_NEAR(solver.info().objective, objective(p, s),
                    1e-12 * std::max(1.0, std::abs(objective(p, s))));
        const Exact e = exact(p);
        expect_relative_near(solver.info().objective, e.objective, kObjectiveTolerance, what);
        EXPECT_LT((s.footstep_shift - e.solution.footstep_shift).lpNorm<Eigen::Infinity>(),
                  kShiftTolerance)
            << what;
        ++cases;
        shifted += e.solution.footstep_shift.lpNorm<Eigen::Infinity>() > 1e-3;
        for (BoundState b : e.active.footstep_state) shift_active += b != BoundState::free;
      }
    }
  }
  // The sweep must move footsteps and reach their limits, else it tests little.
  EXPECT_GT(shifted, cases / 3);
  EXPECT_GT(shift_active, 10);
}

// Shift bounds of every kind: a zero-width range (the footstep cannot move: an equality,
// whose multiplier is the force that would move it), one-sided and unbounded components.
TEST_P(BothMethods, ZeroWidthOneSidedAndUnboundedShiftRanges) {
  const Method method = GetParam();
  int pinned_force = 0;
  for (std::uint64_t seed = 3000; seed < 3012; ++seed) {
    Problem p = footstep_problem(seed, 60, 3, 1 + static_cast<int>(seed % 2));
    FootstepVariable& a = p.footsteps[0];
    a.shift_min.setZero(), a.shift_max.setZero();  // pinned
    FootstepVariable& b = p.footsteps[1];
    b.shift_min.x() = -INFINITY;  // one-sided in x
    b.shift_max.y() = 0.0;        // 0 on the bound: the start must move inside
    FootstepVariable& c = p.footsteps[2];
    c.shift_min.setConstant(-INFINITY), c.shift_max.setConstant(INFINITY);
    const std::string what = std::string(name(method)) + " seed " + std::to_string(seed);
    InteriorPointSolver solver(60, settings_for(method));
    ASSERT_EQ(solver.solve(p), SolveStatus::solved) << what << ": " << solver.info().message;
    const Solution& s = solver.solution();
    EXPECT_EQ(s.footstep_shift.col(0).lpNorm<Eigen::Infinity>(), 0.0) << what;
    EXPECT_LE(s.footstep_shift(1, 1), 0.0) << what;
    const KktResiduals r = compute_kkt_residuals(p, s);
    EXPECT_LE(r.max_relative(), kKktTolerance) << what << " " << describe(r);
    const Exact e = exact(p);
    expect_relative_near(solver.info().objective, e.objective, kObjectiveTolerance, what);
    EXPECT_LT((s.footstep_shift - e.solution.footstep_shift).lpNorm<Eigen::Infinity>(),
              kShiftTolerance)
        << what;
    // The pinned footstep's multipliers are the active set's (eq. 7.4), to the accuracy
    // of the solutions' multipliers.
    EXPECT_LT((s.footstep_multiplier.col(0) - e.solution.footstep_multiplier.col(0))
                  .lpNorm<Eigen::Infinity>(),
              1e-4 * std::max(1.0, e.solution.footstep_multiplier.col(0).lpNorm<Eigen::Infinity>()))
        << what;
    pinned_force += s.footstep_multiplier.col(0).lpNorm<Eigen::Infinity>() > 1.0;
  }
  EXPECT_GT(pinned_force, 6);  // the pinned footsteps must be pushed on
}

// A guess with garbage (1e300, +-inf, NaN, 1e35) in the shifts, their multipliers or the
// ZMP path, with one-sided and unbounded shift ranges (where the start cannot clip a guessed
// shift into its range): never worse than a cold start. Without a limit the warm solve
// gives the cold optimum; with max_iterations = 3 its point meets the dynamics and the
// bounds (common.hpp), recomputed from the problem (shift bounds included).
TEST_P(BothMethods, GarbageInTheGuessedShiftsIsNeverWorseThanAColdStart) {
  const Method method = GetParam();
  const double garbage[] = {1e300, -1e300, INFINITY, -INFINITY, NAN, 1e35};
  enum Field { shift, shift_multiplier, zmp, kFields };
  const char* field_name[] = {"shift", "shift multiplier", "zmp"};
  int cases = 0;
  for (std::uint64_t seed = 3000; seed < 3002; ++seed) {
    Problem p = footstep_problem(seed, 60, 3, 1);
    p.footsteps[1].shift_min.x() = -INFINITY;  // one-sided in x
    p.footsteps[2].shift_min.setConstant(-INFINITY);
    p.footsteps[2].shift_max.setConstant(INFINITY);  // unbounded
    for (auto& q : p.preview) q.zmp_max.x() = INFINITY;  // the ZMP one-sided in x
    InteriorPointSolver cold(60, settings_for(method));
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << cold.info().message;
    const Solution good = cold.solution();
    const double optimum = cold.info().objective;
    for (int f = 0; f < kFields; ++f) {
      for (double value : garbage) {
        Solution guess = good;
        if (f == shift) guess.footstep_shift.setConstant(value);
        if (f == shift_multiplier) guess.footstep_multiplier.setConstant(value);
        if (f == zmp) guess.state.row(0).setConstant(value);
        char what[96];
        std::snprintf(what, sizeof what, "%s seed %d, %s = %g", name(method),
                      static_cast<int>(seed), field_name[f], value);
        for (int limit : {200, 3}) {
          InteriorPointSettings settings = settings_for(method);
          settings.max_iterations = limit;
          InteriorPointSolver solver(60, settings);
          const SolveStatus status = solver.solve(p, guess);
          const Solution& s = solver.solution();
          ++cases;
          const bool finite =
              s.state.allFinite() && s.jerk.allFinite() && s.footstep_shift.allFinite();
          EXPECT_TRUE(finite) << what << ": " << to_string(status);
          if (!finite) continue;
          const KktResiduals r = compute_kkt_residuals(p, s);
          if (limit == 200) {
            EXPECT_EQ(status, SolveStatus::solved)
                << what << ": " << to_string(status) << ", " << solver.info().message;
            if (status != SolveStatus::solved) continue;
            EXPECT_LE(r.max_relative(), kKktTolerance) << what << " " << describe(r);
            expect_relative_near(solver.info().objective, optimum, kObjectiveTolerance, what);
            continue;
          }
          EXPECT_TRUE(status == SolveStatus::iteration_limit || status == SolveStatus::solved)
              << what << ": " << to_string(status) << ", " << solver.info().message;
          EXPECT_LE(r.dynamics_relative, kKktTolerance) << what << ", max_iterations 3";
          EXPECT_LE(r.bound_violation, kKktTolerance) << what << ", max_iterations 3";
        }
      }
    }
  }
  EXPECT_EQ(cases, 2 * kFields * 6 * 2);
}

INSTANTIATE_TEST_SUITE_P(InteriorPointFootsteps, BothMethods,
                         ::testing::Values(Method::primal_dual, Method::barrier),
                         [](const ::testing::TestParamInfo<Method>& param) {
                           return param.param == Method::barrier ? "barrier" : "primal_dual";
                         });

// Without footstep variables the new code paths change nothing; with shift ranges of zero
// width the problem is the fixed one.
TEST(InteriorPointFootsteps, PinnedFootstepsGiveTheFixedOptimum) {
  for (std::uint64_t seed = 3100; seed < 3110; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 40;
    o.outside = 0.3;
    const Problem fixed = test::random_problem(seed, o);
    Problem pinned = test::with_random_footsteps(fixed, seed, 3);
    for (FootstepVariable& f : pinned.footsteps) f.shift_min.setZero(), f.shift_max.setZero();
    InteriorPointSolver a(o.samples), b(o.samples);
    ASSERT_EQ(a.solve(fixed), SolveStatus::solved);
    ASSERT_EQ(b.solve(pinned), SolveStatus::solved) << b.info().message;
    // Same iterates: a fixed shift adds no variable, no slack and no border column.
    EXPECT_EQ(a.info().iterations, b.info().iterations) << seed;
    EXPECT_NEAR(a.info().objective, b.info().objective, 1e-12 * std::abs(a.info().objective));
    EXPECT_EQ(a.solution().jerk, b.solution().jerk) << seed;
    EXPECT_EQ(b.solution().footstep_shift.lpNorm<Eigen::Infinity>(), 0.0);
    EXPECT_LT(compute_kkt_residuals(pinned, b.solution()).max_relative(), kKktTolerance);
  }
}

// Warm start from the optimum itself, from a guess with the wrong shifts, and along a
// closed loop (the previous solution shifted by one sample, shifts and their multipliers
// carried): the cold optimum, in fewer Newton steps.
TEST(InteriorPointFootsteps, WarmStartGivesTheColdOptimumWithFewerSteps) {
  for (Method method : {Method::primal_dual, Method::barrier}) {
    int warm_steps = 0, cold_steps = 0;
    for (std::uint64_t seed = 3200; seed < 3210; ++seed) {
      const int n = 75;
      const Problem p = footstep_problem(seed, n, 3, 2);
      const std::string what = std::string(name(method)) + " seed " + std::to_string(seed);
      InteriorPointSolver cold(n, settings_for(method)), warm(n, settings_for(method));
      ASSERT_EQ(cold.solve(p), SolveStatus::solved) << what << ": " << cold.info().message;
      const double f = cold.info().objective;
      Solution guess = cold.solution();
      ASSERT_EQ(warm.solve(p, guess), SolveStatus::solved) << what << ": " << warm.info().message;
      expect_relative_near(warm.info().objective, f, 1e-8, what + " (from the optimum)");
      EXPECT_LT(warm.info().iterations, cold.info().iterations) << what;
      // Wrong shifts (the opposite limits) and no multipliers.
      for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 2; ++a)
          guess.footstep_shift(a, i) = guess.footstep_shift(a, i) > 0.0
                                           ? p.footsteps[static_cast<std::size_t>(i)].shift_min(a)
                                           : p.footsteps[static_cast<std::size_t>(i)].shift_max(a);
      guess.footstep_multiplier.setZero();
      ASSERT_EQ(warm.solve(p, guess), SolveStatus::solved) << what << ": " << warm.info().message;
      expect_relative_near(warm.info().objective, f, 1e-8, what + " (wrong shifts)");
      EXPECT_LT(compute_kkt_residuals(p, warm.solution()).max_relative(), kKktTolerance) << what;
      // A guess for another footstep count: its shifts are ignored.
      Solution other = cold.solution();
      other.footstep_shift.setConstant(2, 1, 0.25);
      other.footstep_multiplier.setConstant(2, 1, 1e6);
      ASSERT_EQ(warm.solve(p, other), SolveStatus::solved) << what << ": " << warm.info().message;
      expect_relative_near(warm.info().objective, f, 1e-8, what + " (other count)");

      // The next control step: one sample later, the previous solution shifted.
      Problem next = p;
      next.preview.erase(next.preview.begin());
      next.preview.push_back(next.preview.back());
      const Solution& prev = cold.solution();
      next.initial.h = p.preview[0].h;
      next.initial.zmp = prev.zmp(1);
      next.initial.velocity = prev.velocity(1);
      next.initial.acceleration = prev.acceleration(1);
      Solution shifted = prev;
      shifted.state.leftCols(n - 1) = prev.state.rightCols(n - 1);
      shifted.jerk.leftCols(n - 1) = prev.jerk.rightCols(n - 1);
      shifted.dynamics_multiplier.leftCols(n - 1) = prev.dynamics_multiplier.rightCols(n - 1);
      shifted.bound_multiplier.leftCols(n - 1) = prev.bound_multiplier.rightCols(n - 1);
      InteriorPointSolver next_cold(n, settings_for(method));
      ASSERT_EQ(next_cold.solve(next), SolveStatus::solved) << what;
      ASSERT_EQ(warm.solve(next, shifted), SolveStatus::solved) << what << ": "
                                                                << warm.info().message;
      expect_relative_near(warm.info().objective, next_cold.info().objective, 1e-8,
                           what + " (next step)");
      EXPECT_LT((warm.solution().footstep_shift - next_cold.solution().footstep_shift)
                    .lpNorm<Eigen::Infinity>(),
                kShiftTolerance)
          << what;
      warm_steps += warm.info().iterations, cold_steps += next_cold.info().iterations;
    }
    if (method == Method::primal_dual) EXPECT_LT(warm_steps, 0.7 * cold_steps);
    else EXPECT_LT(warm_steps, 0.9 * cold_steps);
  }
}

// A budget too small to converge: iteration_limit, with a point strictly inside every bound
// (ZMP and shift) that satisfies the dynamics.
TEST(InteriorPointFootsteps, IterationLimitGivesAFeasiblePoint) {
  for (Method method : {Method::primal_dual, Method::barrier}) {
    for (std::uint64_t seed = 3300; seed < 3310; ++seed) {
      const Problem p = footstep_problem(seed, 75, 4, 2);
      InteriorPointSettings s = settings_for(method);
      s.max_iterations = 3;
      InteriorPointSolver solver(75, s);
      ASSERT_EQ(solver.solve(p), SolveStatus::iteration_limit) << name(method) << " " << seed;
      const Solution& sol = solver.solution();
      ASSERT_EQ(sol.footstep_count(), 4);
      const KktResiduals r = compute_kkt_residuals(p, sol);
      EXPECT_LE(r.bound_violation, 0.0) << name(method) << " " << seed;
      EXPECT_LT(r.dynamics_relative, 1e-9) << name(method) << " " << seed;
      for (int i = 0; i < 4; ++i) {
        const FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
        for (int a = 0; a < 2; ++a) {
          EXPECT_GT(sol.footstep_shift(a, i), f.shift_min(a));
          EXPECT_LT(sol.footstep_shift(a, i), f.shift_max(a));
        }
      }
      EXPECT_TRUE(sol.footstep_multiplier.allFinite());
    }
  }
}

// The bounds the interior point names active (eq. IP.17, shifts included) hot-start the
// active-set solver onto the same optimum.
TEST(InteriorPointFootsteps, ActiveSetGuessHotStartsTheActiveSetSolver) {
  int one_iteration = 0, cases = 0;
  for (std::uint64_t seed = 3400; seed < 3420; ++seed, ++cases) {
    const Problem p = footstep_problem(seed, 75, 3, 1 + static_cast<int>(seed % 2));
    InteriorPointSolver ip(75);
    ASSERT_EQ(ip.solve(p), SolveStatus::solved) << seed << ": " << ip.info().message;
    ASSERT_EQ(ip.active_set().footsteps(), 3);
    ActiveSetSolver as(75);
    ASSERT_EQ(as.solve(p, ip.active_set(), &ip.solution()), SolveStatus::solved) << seed;
    expect_relative_near(as.info().objective, ip.info().objective, kObjectiveTolerance,
                         "seed " + std::to_string(seed));
    one_iteration += as.info().iterations == 1;
  }
  EXPECT_GE(one_iteration, cases * 3 / 4);  // mostly the exact active set already
}

TEST(InteriorPointFootsteps, CapacityAndBadInputAreStatusesWithMessages) {
  const Problem p = footstep_problem(1, 30, 3, 0);
  InteriorPointSolver small(30, {}, 2);
  EXPECT_EQ(small.footstep_capacity(), 2);
  EXPECT_EQ(small.solve(p), SolveStatus::invalid_problem);
  const std::string capacity = small.info().message;
  EXPECT_NE(capacity.find("footsteps.size = 3"), std::string::npos) << capacity;
  EXPECT_NE(capacity.find("capacity"), std::string::npos) << capacity;
  EXPECT_EQ(small.info().iterations, 0);
  InteriorPointSolver none(30, {}, 0);
  EXPECT_EQ(none.solve(p), SolveStatus::invalid_problem);
  test::RandomProblemOptions fixed_options;
  fixed_options.samples = 30;
  EXPECT_EQ(none.solve(test::random_problem(1, fixed_options)), SolveStatus::solved);
  EXPECT_THROW(InteriorPointSolver(30, {}, kMaxInteriorPointFootsteps + 1), std::invalid_argument);
  EXPECT_THROW(InteriorPointSolver(30, {}, -1), std::invalid_argument);
  EXPECT_EQ(InteriorPointSolver(30, {}, kMaxInteriorPointFootsteps).footstep_capacity(),
            kMaxInteriorPointFootsteps);

  InteriorPointSolver solver(30);
  Problem bad = p;
  bad.footsteps[1].weight = 0.0;
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[1].weight = 0"), std::string::npos)
      << solver.info().message;
  bad = p;
  bad.footsteps[0].shift_min.y() = 0.01;  // the planned position would be infeasible
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[0].shift_min.y"),
            std::string::npos)
      << solver.info().message;
  bad = p;
  bad.footsteps[2].theta = NAN;
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[2].theta"), std::string::npos)
      << solver.info().message;
  bad = p;
  bad.preview[5].footsteps[0] = {7, 1.0};  // no such footstep
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[5]"), std::string::npos)
      << solver.info().message;
  // After bad input the solver still solves.
  ASSERT_EQ(solver.solve(p), SolveStatus::solved) << solver.info().message;
  EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
}

}  // namespace
}  // namespace zmpc
