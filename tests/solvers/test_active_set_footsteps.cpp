// The exact active-set solver with footstep variables (paper Sec. IV-C; docs/formulation.md
// Sec. 7): KKT conditions recomputed from the problem (shift stationarity and bounds
// included), an independent dense reference on the final working set, the limits of mu,
// hot start, the approximate mode, capacity and bad input.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc {
namespace {

constexpr double kKktTolerance = 1e-9;

std::string describe(const KktResiduals& r) {
  return "stat " + std::to_string(r.stationarity_relative) + " dyn " +
         std::to_string(r.dynamics_relative) + " bound " + std::to_string(r.bound_violation) +
         " compl " + std::to_string(r.complementarity_relative);
}

// Random windows with 1..4 footstep variables; pushes and references outside make the
// rectangles bind, so the shifts move and some reach their limits.
TEST(ActiveSetFootsteps, KktAndDenseReferenceOnRandomProblems) {
  std::uint64_t seed = 1000;
  int shifted = 0, shift_active = 0, cases = 0;
  for (int n : {1, 2, 5, 20, 75, 150, 300}) {
    for (int variant = 0; variant < 3; ++variant) {
      for (int count = 1; count <= 4; ++count, ++seed) {
        test::RandomProblemOptions o;
        o.samples = n;
        o.outside = variant == 0 ? 0.0 : 0.3;
        o.push = variant == 2 ? 0.6 : 0.0;
        const Problem p = test::with_random_footsteps(test::random_problem(seed, o), seed, count);
        ActiveSetSolver solver(n);
        ASSERT_EQ(solver.solve(p), SolveStatus::solved)
            << "seed " << seed << " n " << n << ": " << solver.info().message;
        const Solution& s = solver.solution();
        ASSERT_EQ(s.footstep_count(), count);
        const KktResiduals r = compute_kkt_residuals(p, s);
        EXPECT_LT(r.max_relative(), kKktTolerance) << "seed " << seed << " n " << n << " "
                                                   << describe(r);
        EXPECT_NEAR(solver.info().objective, objective(p, s),
                    1e-12 * std::max(1.0, std::abs(objective(p, s))));
        ++cases;
        shifted += s.footstep_shift.lpNorm<Eigen::Infinity>() > 1e-3;
        for (BoundState b : solver.active_set().footstep_state) shift_active += b != BoundState::free;

        if (n > 150) continue;  // the dense LU grows as N^3
        const test::DenseReference ref = test::solve_with_fixed_bounds(p, solver.active_set());
        EXPECT_GE(ref.min_signed_multiplier, -1e-7 * std::max(1.0, p.weights.zmp)) << seed;
        EXPECT_LT(ref.max_free_violation, 1e-9) << "seed " << seed;
        EXPECT_NEAR(ref.objective, solver.info().objective,
                    1e-9 * std::max(1.0, std::abs(ref.objective)))
            << "seed " << seed << " n " << n;
        EXPECT_LT((ref.solution.footstep_shift - s.footstep_shift).lpNorm<Eigen::Infinity>(),
                  1e-7)
            << "seed " << seed;
        EXPECT_LT((ref.solution.jerk - s.jerk).lpNorm<Eigen::Infinity>(),
                  1e-6 * std::max(1.0, s.jerk.lpNorm<Eigen::Infinity>()))
            << "seed " << seed;
        // The reference's multipliers of the shift bounds (eq. 7.4) agree with the solver's.
        EXPECT_LT((ref.solution.footstep_multiplier - s.footstep_multiplier)
                      .lpNorm<Eigen::Infinity>(),
                  1e-6 * std::max(1.0, s.footstep_multiplier.lpNorm<Eigen::Infinity>()))
            << "seed " << seed;
      }
    }
  }
  // The sweep must move footsteps and reach their limits, else it tests little.
  EXPECT_GT(shifted, cases / 3);
  EXPECT_GT(shift_active, 10);
}

// s = 0 is feasible, so freeing the footsteps can only lower the optimum. And the bound that
// strong convexity gives: with phi(s) the optimum for given shifts (convex) and F = phi +
// (mu/2)|s|^2, F(s*) >= F(0) + g^T s* + (mu/2)|s*|^2 and F(0) >= F(s*) + (mu/2)|s*|^2 give
// |s*| <= |g| / mu and F(0) - F(s*) <= |g|^2 / mu, g a subgradient of phi at 0 — the shift
// multipliers nu0 of the pinned problem (range {0}), by eq. (7.3). So a huge mu pins the
// footsteps back onto the plan by a predictable amount.
TEST(ActiveSetFootsteps, FreedFootstepsNeverCostMoreAndHugeWeightsPinThem) {
  int lower = 0;
  for (std::uint64_t seed = 2000; seed < 2030; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 60;
    o.outside = 0.3;
    o.push = 0.4;
    const Problem fixed = test::random_problem(seed, o);
    Problem adaptive = test::with_random_footsteps(fixed, seed, 2);
    ActiveSetSolver a(o.samples), b(o.samples);
    ASSERT_EQ(a.solve(fixed), SolveStatus::solved) << seed;
    ASSERT_EQ(b.solve(adaptive), SolveStatus::solved) << seed << ": " << b.info().message;
    const double ff = a.info().objective, fa = b.info().objective;
    EXPECT_LE(fa, ff + 1e-9 * std::abs(ff)) << seed;
    lower += fa < ff - 1e-6 * std::abs(ff);

    Problem pinned = adaptive;
    for (FootstepVariable& f : pinned.footsteps) f.shift_min.setZero(), f.shift_max.setZero();
    ASSERT_EQ(b.solve(pinned), SolveStatus::solved) << seed << ": " << b.info().message;
    const double g = b.solution().footstep_multiplier.norm();
    const double mu = 1e12;
    for (FootstepVariable& f : adaptive.footsteps) f.weight = mu;
    ASSERT_EQ(b.solve(adaptive), SolveStatus::solved) << seed << ": " << b.info().message;
    EXPECT_LE(b.solution().footstep_shift.norm(), g / mu * (1.0 + 1e-6) + 1e-15) << seed;
    EXPECT_LE(ff - b.info().objective, g * g / mu * (1.0 + 1e-6) + 1e-9 * std::abs(ff)) << seed;
    EXPECT_LE(b.info().objective, ff + 1e-9 * std::abs(ff)) << seed;
    EXPECT_LT(compute_kkt_residuals(adaptive, b.solution()).max_relative(), kKktTolerance);
  }
  EXPECT_GT(lower, 10);  // adaptation must pay off on pushed windows
}

// shift_min = shift_max = 0: the footsteps cannot move; the optimum is the fixed one and
// the shift multipliers carry the force that would move them.
TEST(ActiveSetFootsteps, ZeroRangeIsTheFixedProblem) {
  for (std::uint64_t seed = 2100; seed < 2110; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 40;
    o.outside = 0.3;
    const Problem fixed = test::random_problem(seed, o);
    Problem pinned = test::with_random_footsteps(fixed, seed, 3);
    for (FootstepVariable& f : pinned.footsteps) f.shift_min.setZero(), f.shift_max.setZero();
    ActiveSetSolver a(o.samples), b(o.samples);
    ASSERT_EQ(a.solve(fixed), SolveStatus::solved);
    ASSERT_EQ(b.solve(pinned), SolveStatus::solved) << b.info().message;
    EXPECT_NEAR(a.info().objective, b.info().objective, 1e-9 * std::abs(a.info().objective));
    EXPECT_LT((a.solution().jerk - b.solution().jerk).lpNorm<Eigen::Infinity>(),
              1e-6 * std::max(1.0, a.solution().jerk.lpNorm<Eigen::Infinity>()));
    EXPECT_EQ(b.solution().footstep_shift.lpNorm<Eigen::Infinity>(), 0.0);
  }
}

TEST(ActiveSetFootsteps, HotStartAndWrongHotStartGiveTheColdOptimum) {
  for (std::uint64_t seed = 2200; seed < 2220; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 75;
    o.outside = 0.2;
    o.push = 0.5;
    const Problem p = test::with_random_footsteps(test::random_problem(seed, o), seed, 3);
    ActiveSetSolver cold(o.samples), hot(o.samples), wrong(o.samples);
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << seed << ": " << cold.info().message;
    // The optimum's own working set and solution: one EQP solve, nothing added or removed.
    ASSERT_EQ(hot.solve(p, cold.active_set(), &cold.solution()), SolveStatus::solved);
    EXPECT_EQ(hot.info().iterations, 1) << seed;
    EXPECT_NEAR(hot.info().objective, cold.info().objective, 1e-9 * std::abs(cold.info().objective));
    // Every shift bound fixed at its upper limit: removals must undo it.
    ActiveSet guess;
    guess.reset(o.samples, 3);
    for (BoundState& b : guess.footstep_state) b = BoundState::upper;
    ASSERT_EQ(wrong.solve(p, guess), SolveStatus::solved) << seed << ": " << wrong.info().message;
    EXPECT_GT(wrong.info().removed, 0);
    EXPECT_NEAR(wrong.info().objective, cold.info().objective,
                1e-9 * std::abs(cold.info().objective));
    EXPECT_LT(compute_kkt_residuals(p, wrong.solution()).max_relative(), kKktTolerance);
  }
}

TEST(ActiveSetFootsteps, ApproximateModeIsFeasibleAndNeverBetterThanExact) {
  for (std::uint64_t seed = 2300; seed < 2320; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 75;
    o.outside = 0.3;
    o.push = 0.5;
    const Problem p = test::with_random_footsteps(test::random_problem(seed, o), seed, 2);
    ActiveSetSolver exact(o.samples), approx(o.samples, ActiveSetSettings::paper_approximate());
    ASSERT_EQ(exact.solve(p), SolveStatus::solved);
    ASSERT_EQ(approx.solve(p), SolveStatus::solved);
    EXPECT_EQ(approx.info().removed, 0);
    const KktResiduals r = compute_kkt_residuals(p, approx.solution());
    EXPECT_LT(r.bound_violation, kKktTolerance);
    EXPECT_LT(r.dynamics_relative, kKktTolerance);
    EXPECT_GE(approx.info().objective,
              exact.info().objective - 1e-9 * std::abs(exact.info().objective));
  }
}

TEST(ActiveSetFootsteps, CapacityAndBadInputAreStatusesWithMessages) {
  test::RandomProblemOptions o;
  o.samples = 30;
  Problem p = test::with_random_footsteps(test::random_problem(1, o), 1, 3);
  ActiveSetSolver small(30, {}, 2);
  EXPECT_EQ(small.solve(p), SolveStatus::invalid_problem);
  const std::string capacity = small.info().message;
  EXPECT_NE(capacity.find("footsteps.size = 3"), std::string::npos) << capacity;
  EXPECT_NE(capacity.find("capacity"), std::string::npos) << capacity;
  EXPECT_THROW(ActiveSetSolver(30, {}, kMaxActiveSetFootsteps + 1), std::invalid_argument);
  EXPECT_THROW(ActiveSetSolver(30, {}, -1), std::invalid_argument);

  ActiveSetSolver solver(30);
  Problem bad = p;
  bad.footsteps[1].weight = 0.0;
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[1].weight = 0"), std::string::npos)
      << solver.info().message;
  bad = p;
  bad.footsteps[0].shift_min.y() = 0.01;  // the planned position would be infeasible
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[0].shift_min.y = 0.01"),
            std::string::npos)
      << solver.info().message;
  bad = p;
  bad.preview[7].footsteps[0] = {5, 1.0};  // no footstep 5
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[7].footsteps[0].index = 5"),
            std::string::npos)
      << solver.info().message;
  bad = p;
  bad.preview[7].footsteps[0] = {0, std::nan("")};
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[7].footsteps[0].share"),
            std::string::npos)
      << solver.info().message;
  bad = p;
  bad.preview[7].footsteps = {FootstepShare{0, 0.5}, FootstepShare{0, 0.5}};
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("same footstep twice"), std::string::npos);
}

}  // namespace
}  // namespace zmpc
