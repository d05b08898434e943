// The exact active-set solver on seeded random walking problems: KKT conditions recomputed
// from the problem, agreement with an independent dense reference, the paper's approximate
// mode, hot start, the self-check's deferred measure, limits and bad input.
#include <cmath>
#include <cstdint>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "zmpc/bench/sequence.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/preview.hpp"

namespace zmpc {
namespace {

constexpr double kKktTolerance = 1e-9;

struct Case {
  int samples;
  test::RandomProblemOptions options;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int n : {1, 2, 3, 5, 10, 30, 75, 150, 300}) {
    test::RandomProblemOptions o;
    o.samples = n;
    out.push_back({n, o});               // references inside, random T and h, rotated
    o.outside = 0.3;                     // bounds that bind heavily
    out.push_back({n, o});
    o.push = 0.5;                        // and a strong initial velocity
    out.push_back({n, o});
    o.rotate = false, o.uniform_T = true, o.constant_h = true, o.outside = 0.1, o.push = 0.0;
    out.push_back({n, o});               // the paper's setting: uniform T, constant h
  }
  return out;
}

TEST(ActiveSet, KktAndDenseReferenceOnRandomProblems) {
  std::uint64_t seed = 1;
  int binding = 0;
  for (const Case& c : cases()) {
    for (int rep = 0; rep < 3; ++rep, ++seed) {
      const Problem p = test::random_problem(seed, c.options);
      ActiveSetSolver solver(c.samples);
      ASSERT_EQ(solver.solve(p), SolveStatus::solved) << "seed " << seed << " n " << c.samples << ": " << solver.info().message;
      const Solution& s = solver.solution();
      const KktResiduals r = compute_kkt_residuals(p, s);
      EXPECT_LT(r.max_relative(), kKktTolerance) << "seed " << seed << " n " << c.samples
          << " stat " << r.stationarity_relative << " dyn " << r.dynamics_relative
          << " bound " << r.bound_violation << " compl " << r.complementarity;
      EXPECT_NEAR(solver.info().objective, objective(p, s), 1e-12 * std::abs(objective(p, s)));
      binding += solver.info().active_set_size > 0;

      if (c.samples > 150) continue;  // the dense LU grows as N^3
      const test::DenseReference ref = test::solve_with_fixed_bounds(p, solver.active_set());
      EXPECT_GE(ref.min_signed_multiplier, -1e-7 * std::max(1.0, p.weights.zmp)) << "seed " << seed;
      EXPECT_LT(ref.max_free_violation, 1e-9) << "seed " << seed;
      EXPECT_NEAR(ref.objective, solver.info().objective,
                  1e-9 * std::max(1.0, std::abs(ref.objective)))
          << "seed " << seed << " n " << c.samples;
      EXPECT_LT((ref.solution.jerk - s.jerk).lpNorm<Eigen::Infinity>(),
                1e-6 * std::max(1.0, s.jerk.lpNorm<Eigen::Infinity>()))
          << "seed " << seed;
    }
  }
  EXPECT_GT(binding, 50);  // the sweep must exercise active bounds, not only free problems
}

TEST(ActiveSet, ZeroAccelerationWeightUsesRegularisation) {
  test::RandomProblemOptions o;
  o.samples = 60;
  o.acceleration_weight = 0.0;
  o.outside = 0.2;
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSetSolver solver(o.samples);
    ASSERT_EQ(solver.solve(p), SolveStatus::solved) << seed << ": " << solver.info().message;
    const Solution& s = solver.solution();
    const KktResiduals r = compute_kkt_residuals(p, s);
    // The solver minimises f + (eps/2)|cddot|^2: its stationarity differs from that of f by
    // eps * cddot exactly, so the residual of f is bounded by that plus the usual tolerance.
    const Weights& w = p.weights;
    const double eps = solver.settings().regularization * std::min({w.zmp, w.velocity, w.jerk});
    const double allowed = eps * s.state({2, 5}, Eigen::all).lpNorm<Eigen::Infinity>() +
                           kKktTolerance * 10.0;
    EXPECT_LT(r.stationarity, allowed) << seed;
    // The reported objective is f itself, without the regularisation term.
    EXPECT_NEAR(solver.info().objective, objective(p, s), 1e-12 * std::abs(objective(p, s)));
    EXPECT_LT(r.dynamics_relative, kKktTolerance);
    EXPECT_LT(r.bound_violation, kKktTolerance);
    EXPECT_LT(r.complementarity_relative, kKktTolerance);
  }
}

TEST(ActiveSet, ApproximateModeIsFeasibleAndNeverBetterThanExact) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  int differs = 0;
  for (std::uint64_t seed = 200; seed < 230; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSetSolver exact(o.samples), approx(o.samples, ActiveSetSettings::paper_approximate());
    ASSERT_EQ(exact.solve(p), SolveStatus::solved) << seed << ": " << exact.info().message;
    ASSERT_EQ(approx.solve(p), SolveStatus::solved);
    EXPECT_EQ(approx.info().removed, 0);  // Algorithm 1 never removes a constraint
    const KktResiduals r = compute_kkt_residuals(p, approx.solution());
    EXPECT_LT(r.bound_violation, kKktTolerance);
    EXPECT_LT(r.dynamics_relative, kKktTolerance);
    const double fe = exact.info().objective, fa = approx.info().objective;
    EXPECT_GE(fa, fe - 1e-9 * std::abs(fe)) << seed;
    differs += fa > fe + 1e-9 * std::abs(fe);
  }
  // The exact mode must matter somewhere, else this sweep does not test removal.
  EXPECT_GT(differs, 0);
}

// A sequence of control steps of a regular walk: each window is the previous one moved by
// one sample, started from the state reached after one sample.
TEST(ActiveSet, HotStartGivesTheColdOptimumWithFewerIterations) {
  const int n = 75, steps = 60;
  ActiveSetSolver hot(n), cold(n);
  Problem p = test::straight_walk(n, 8, 0.1, 0.1, 0.1, 0);
  ASSERT_EQ(hot.solve(p), SolveStatus::solved);
  int hot_iterations = 0, cold_iterations = 0, one_iteration = 0;
  for (int t = 1; t <= steps; ++t) {
    Problem next = test::straight_walk(n, 8, 0.1, 0.1, 0.1, t);
    const Solution& prev = hot.solution();
    next.initial.zmp = prev.zmp(1);
    next.initial.velocity = prev.velocity(1);
    next.initial.acceleration = prev.acceleration(1);
    ActiveSet guess = hot.active_set();
    guess.shift(1, n);
    Solution prev_shifted = prev;
    prev_shifted.state.leftCols(n - 1) = prev.state.rightCols(n - 1);
    ASSERT_EQ(hot.solve(next, guess, &prev_shifted), SolveStatus::solved) << t;
    ASSERT_EQ(cold.solve(next), SolveStatus::solved) << t;
    EXPECT_NEAR(hot.info().objective, cold.info().objective,
                1e-9 * std::abs(cold.info().objective)) << t;
    EXPECT_LT(compute_kkt_residuals(next, hot.solution()).max_relative(), kKktTolerance);
    hot_iterations += hot.info().iterations;
    cold_iterations += cold.info().iterations;
    one_iteration += hot.info().iterations == 1;
  }
  // Every window has active bounds, so a cold start needs at least two EQPs. The shifted
  // set is the new optimum's unless a step boundary enters the window or its end moves
  // past one: with 8 samples per step, in most control steps one EQP suffices.
  EXPECT_LT(hot_iterations, cold_iterations);
  EXPECT_GT(one_iteration, steps / 2);
}

// Eq. (6.3) on an EQP solution: `set` gains the farthest sample of each run of samples whose
// component, free in `set` and not `on_bound`, lies beyond the same bound. With slide (a hot
// start's first round), a peak's next sample, if `set` fixes it on the same bound of the same
// value, is freed (docs/formulation.md Sec. 6, step 2.3).
ActiveSet with_violation_peaks(const Problem& p, const Solution& eqp, ActiveSet set,
                               const ActiveSet& on_bound, bool slide = false) {
  for (int a = 0; a < 2; ++a) {
    int peak = 0;
    double farthest = 0.0;
    BoundState side = BoundState::free;
    for (int k = 1; k <= p.size() + 1; ++k) {
      BoundState b = BoundState::free;
      double beyond = 0.0;
      if (k <= p.size() && set.at(k, a) == BoundState::free &&
          on_bound.at(k, a) == BoundState::free) {
        const PreviewSample& s = p.preview[static_cast<std::size_t>(k - 1)];
        const Vector2 z = Eigen::Rotation2Dd(s.theta).inverse() * eqp.zmp(k);
        if (z(a) < s.zmp_min(a)) b = BoundState::lower, beyond = s.zmp_min(a) - z(a);
        if (z(a) > s.zmp_max(a)) b = BoundState::upper, beyond = z(a) - s.zmp_max(a);
      }
      if (peak > 0 && b != side) {
        set.at(peak, a) = side;
        const auto bound = [&](int j) {
          const PreviewSample& q = p.preview[static_cast<std::size_t>(j - 1)];
          return side == BoundState::lower ? q.zmp_min(a) : q.zmp_max(a);
        };
        if (slide && peak < p.size() && set.at(peak + 1, a) == side && bound(peak + 1) == bound(peak))
          set.at(peak + 1, a) = BoundState::free;
        peak = 0;
      }
      if (b != BoundState::free && (peak == 0 || beyond > farthest))
        peak = k, side = b, farthest = beyond;
    }
  }
  return set;
}

// The point returned after one iteration of a guess round: the feasible start on `set`.
void expect_start_on(const Problem& p, const ActiveSetSolver& solver, const ActiveSet& set,
                     std::uint64_t seed) {
  const KktResiduals r = compute_kkt_residuals(p, solver.solution());
  EXPECT_LT(r.bound_violation, kKktTolerance) << seed;
  EXPECT_LT(r.dynamics_relative, kKktTolerance) << seed;
  for (int k = 1; k <= p.size(); ++k) {
    const PreviewSample& s = p.preview[static_cast<std::size_t>(k - 1)];
    const Vector2 z = Eigen::Rotation2Dd(s.theta).inverse() * solver.solution().zmp(k);
    for (int a = 0; a < 2; ++a) {
      const BoundState b = set.at(k, a);
      if (b == BoundState::free) continue;
      EXPECT_NEAR(z(a), b == BoundState::lower ? s.zmp_min(a) : s.zmp_max(a), 1e-12) << seed;
    }
  }
}

// Eq. (6.3) against its definition: with one iteration allowed, the working set left is
// the violation peaks of the unconstrained optimum (an independent dense solve), and the
// point returned is the feasible start on them.
TEST(ActiveSet, ViolationPeaksAreTheFarthestSampleOfEachRun) {
  int guessed = 0;
  for (std::uint64_t seed = 600; seed < 640; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 5 + static_cast<int>(seed % 7) * 20;
    o.outside = 0.4;
    const Problem p = test::random_problem(seed, o);
    ActiveSet none;
    none.reset(p.size());
    const Solution free = test::solve_with_fixed_bounds(p, none).solution;
    const ActiveSet expected = with_violation_peaks(p, free, none, none);
    ActiveSetSettings one;
    one.max_iterations = 1;
    ActiveSetSolver solver(p.size(), one);
    const SolveStatus status = solver.solve(p);
    if (expected.count() == 0) {  // the unconstrained optimum is the answer
      EXPECT_EQ(status, SolveStatus::solved) << seed;
      continue;
    }
    ++guessed;
    ASSERT_EQ(status, SolveStatus::iteration_limit) << seed;
    EXPECT_EQ(solver.active_set().state, expected.state) << seed;
    EXPECT_EQ(solver.info().added, expected.count()) << seed;
    expect_start_on(p, solver, expected, seed);
  }
  EXPECT_GT(guessed, 20);  // the sweep must exercise the guess
}

// A hot start whose first EQP leaves the bounds: the first round frees the guessed bounds
// whose multipliers have the wrong sign and adds the violation peaks, both read from that
// EQP (here an independent dense solve on the guessed set).
// The paper's walk at N = 25 (T = 60 ms) with a 20 ms control period: the window slides by a
// third of a sample per QP, and the bound at the first sample of the next single support
// (y, lower) moves from sample 14 to 13 between the first two QPs. The map of the hot start
// (nearest in time) keeps it at 14; the first EQP then leaves the bound at 13, and the guess
// round fixes 13 and frees 14 at once: two EQPs, the cold start's optimum. Without the
// slide the round only adds 13, the second EQP is feasible with 14's multiplier of the wrong
// sign, and a third EQP follows its removal.
// The solution does not depend on the solver's capacity: at N = capacity write_solution
// trades the jerk and lambda buffers with the workspace's instead of copying them, and a
// hot start that passes the solver's own solution as its guess reads only what was not
// traded. The same bits with capacity N, N + 7 and with the guess copied first.
TEST(ActiveSet, SolutionIsTheSameAtAnyCapacityAndWithItsOwnSolutionAsGuess) {
  bench::WalkSetup setup = bench::paper_walk(3);
  setup.samples = 25;
  const bench::WalkSequence seq = bench::make_walk_sequence(setup);
  ActiveSetSolver exact(25), roomy(32), own(25);
  for (int i = 0; i < 6; ++i) {
    const Problem& p = seq.qps[static_cast<std::size_t>(i)].problem;
    const ActiveSet guess = exact.active_set();  // the previous QP's, unshifted
    const Solution copied = exact.solution();
    ASSERT_EQ(exact.solve(p, guess, i > 0 ? &copied : nullptr), SolveStatus::solved) << i;
    ASSERT_EQ(roomy.solve(p, guess, i > 0 ? &copied : nullptr), SolveStatus::solved) << i;
    ASSERT_EQ(own.solve(p, guess, i > 0 ? &own.solution() : nullptr), SolveStatus::solved) << i;
    for (const ActiveSetSolver* other : {&roomy, &own}) {
      const Solution &a = exact.solution(), &b = other->solution();
      EXPECT_EQ(a.jerk, b.jerk) << i;
      EXPECT_EQ(a.state, b.state) << i;
      EXPECT_EQ(a.dynamics_multiplier, b.dynamics_multiplier) << i;
      EXPECT_EQ(a.bound_multiplier, b.bound_multiplier) << i;
      EXPECT_EQ(exact.info().iterations, other->info().iterations) << i;
    }
  }
}

TEST(ActiveSet, HotStartSlidesABoundThatMovedWithTheWindow) {
  bench::WalkSetup setup = bench::paper_walk(3);
  setup.samples = 25;
  const bench::WalkSequence seq = bench::make_walk_sequence(setup);
  const bench::QpCase &first = seq.qps[0], &second = seq.qps[1];
  ActiveSetSolver cold(25), hot(25);
  ASSERT_EQ(cold.solve(first.problem), SolveStatus::solved);
  ActiveSet guess = cold.active_set();
  std::vector<int> from;
  walking::match_samples(first.times, second.times, from);
  walking::keep_terminal(from, 25);
  guess.remap(from);
  ASSERT_EQ(cold.solve(second.problem), SolveStatus::solved);
  // The premise: the bound moved from 14 to 13, the guess keeps it at 14.
  ASSERT_EQ(guess.at(14, 1), BoundState::lower);
  ASSERT_EQ(guess.at(13, 1), BoundState::free);
  ASSERT_EQ(cold.active_set().at(13, 1), BoundState::lower);
  ASSERT_EQ(cold.active_set().at(14, 1), BoundState::free);
  ASSERT_EQ(hot.solve(second.problem, guess), SolveStatus::solved);
  EXPECT_EQ(hot.info().iterations, 2);
  EXPECT_EQ(hot.info().removed, 1);
  EXPECT_EQ(hot.active_set().state, cold.active_set().state);
  EXPECT_NEAR(hot.info().objective, cold.info().objective,
              1e-9 * std::abs(cold.info().objective));
  const KktResiduals r = compute_kkt_residuals(second.problem, hot.solution());
  EXPECT_LT(r.max_relative(), kKktTolerance);
}

TEST(ActiveSet, FirstGuessRoundFreesWrongSignedBoundsAndAddsPeaks) {
  int freed = 0, rounds = 0;
  for (std::uint64_t seed = 650; seed < 680; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 60;
    o.outside = 0.4;
    const Problem p = test::random_problem(seed, o);
    ActiveSet guess;
    guess.reset(p.size());
    for (int k = 1; k <= p.size(); k += 5)  // a sparse guess, both sides
      guess.at(k, k % 2) = (k / 5) % 2 ? BoundState::lower : BoundState::upper;
    const test::DenseReference eqp = test::solve_with_fixed_bounds(p, guess);
    if (!(eqp.max_free_violation > 0.0)) continue;  // a feasible first EQP: no guess round
    ++rounds;
    const double mu_scale = std::max(1.0, eqp.solution.bound_multiplier.cwiseAbs().maxCoeff());
    ActiveSet kept = guess, ambiguous;
    ambiguous.reset(p.size());
    for (int k = 1; k <= p.size(); ++k) {
      for (int a = 0; a < 2; ++a) {
        if (guess.at(k, a) == BoundState::free) continue;
        const double mu = eqp.solution.bound_multiplier(a, k - 1);
        if (std::abs(mu) < 1e-6 * mu_scale) ambiguous.at(k, a) = guess.at(k, a);
        const bool right = guess.at(k, a) == BoundState::lower ? mu > 0.0 : mu < 0.0;
        if (!right) kept.at(k, a) = BoundState::free, ++freed;
      }
    }
    const ActiveSet expected = with_violation_peaks(p, eqp.solution, kept, guess, true);
    ActiveSetSettings one;
    one.max_iterations = 1;
    ActiveSetSolver solver(p.size(), one);
    ASSERT_EQ(solver.solve(p, guess), SolveStatus::iteration_limit) << seed;
    for (int k = 1; k <= p.size(); ++k) {
      for (int a = 0; a < 2; ++a) {
        if (ambiguous.at(k, a) != BoundState::free) continue;
        EXPECT_EQ(solver.active_set().at(k, a), expected.at(k, a)) << seed << " k " << k;
      }
    }
    expect_start_on(p, solver, solver.active_set(), seed);
    ActiveSetSolver full(p.size()), cold(p.size());
    ASSERT_EQ(full.solve(p, guess), SolveStatus::solved) << seed;
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << seed;
    EXPECT_NEAR(full.info().objective, cold.info().objective,
                1e-9 * std::abs(cold.info().objective));
  }
  EXPECT_GT(rounds, 10);
  EXPECT_GT(freed, 5);  // the sweep must free some
}

// The guess changes the path, not the optimum: the same objective and KKT conditions as
// one bound per iteration from the start point, and fewer iterations over the sweep.
TEST(ActiveSet, ViolationPeaksKeepTheOptimumInFewerIterations) {
  ActiveSetSettings plain;
  plain.guess_violation_peaks = false;
  long with_peaks = 0, without = 0;
  std::uint64_t seed = 700;
  for (const Case& c : cases()) {
    for (int r = 0; r < 3; ++r, ++seed) {
      const Problem p = test::random_problem(seed, c.options);
      ActiveSetSolver guessed(c.samples), single(c.samples, plain);
      ASSERT_EQ(guessed.solve(p), SolveStatus::solved) << seed << ": " << guessed.info().message;
      ASSERT_EQ(single.solve(p), SolveStatus::solved) << seed << ": " << single.info().message;
      const double f = single.info().objective;
      EXPECT_NEAR(guessed.info().objective, f, 1e-9 * std::max(1.0, std::abs(f))) << seed;
      EXPECT_LT(compute_kkt_residuals(p, guessed.solution()).max_relative(), kKktTolerance);
      with_peaks += guessed.info().iterations;
      without += single.info().iterations;
    }
  }
  EXPECT_LT(with_peaks, without);
}

// The paper's Algorithm 1 is kept as published: it never guesses (a wrong guess could not
// be removed).
TEST(ActiveSet, ApproximateModeAddsOneBoundPerIteration) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  for (std::uint64_t seed = 760; seed < 770; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSetSolver approx(o.samples, ActiveSetSettings::paper_approximate());
    ASSERT_EQ(approx.solve(p), SolveStatus::solved);
    EXPECT_EQ(approx.info().added, approx.info().iterations - 1) << seed;
  }
}

TEST(ActiveSet, WrongHotStartIsCorrectedByRemovals) {
  test::RandomProblemOptions o;
  o.samples = 50;
  o.outside = 0.2;
  for (std::uint64_t seed = 300; seed < 320; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSetSolver cold(o.samples), hot(o.samples);
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << seed << ": " << cold.info().message;
    ActiveSet guess;
    guess.reset(o.samples);
    for (int k = 1; k <= o.samples; ++k)  // every bound fixed, alternating sides
      for (int a = 0; a < 2; ++a) guess.at(k, a) = (k + a) % 2 ? BoundState::lower : BoundState::upper;
    ASSERT_EQ(hot.solve(p, guess), SolveStatus::solved);
    EXPECT_GT(hot.info().removed, 0);
    EXPECT_NEAR(hot.info().objective, cold.info().objective, 1e-9 * std::abs(cold.info().objective));
    EXPECT_LT(compute_kkt_residuals(p, hot.solution()).max_relative(), kKktTolerance);
  }
}

// Sec. 6 step 2.5: the first removal frees every wrong-signed bound at once. With every bound
// fixed the first EQP is the first iterate; one iteration later the set left must be the
// bounds whose multipliers (an independent dense solve on the same set) have the right sign.
TEST(ActiveSet, FirstRemovalFreesEveryWrongSignedBound) {
  test::RandomProblemOptions o;
  o.samples = 40;
  o.outside = 0.2;
  for (std::uint64_t seed = 330; seed < 340; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSet guess;
    guess.reset(o.samples);
    for (int k = 1; k <= o.samples; ++k)
      for (int a = 0; a < 2; ++a)
        guess.at(k, a) = (k + a) % 3 ? BoundState::lower : BoundState::upper;
    const Solution fixed = test::solve_with_fixed_bounds(p, guess).solution;
    const double mu_scale = std::max(1.0, fixed.bound_multiplier.cwiseAbs().maxCoeff());
    ActiveSetSettings one;
    one.max_iterations = 1;
    ActiveSetSolver solver(o.samples, one);
    ASSERT_EQ(solver.solve(p, guess), SolveStatus::iteration_limit) << seed;
    int wrong = 0;
    for (int k = 1; k <= o.samples; ++k) {
      for (int a = 0; a < 2; ++a) {
        const double mu = fixed.bound_multiplier(a, k - 1);
        if (std::abs(mu) < 1e-6 * mu_scale) continue;  // too near zero to call
        const bool right = guess.at(k, a) == BoundState::lower ? mu > 0.0 : mu < 0.0;
        wrong += !right;
        EXPECT_EQ(solver.active_set().at(k, a), right ? guess.at(k, a) : BoundState::free)
            << seed << " k " << k << " axis " << a << " mu " << mu;
      }
    }
    EXPECT_GT(wrong, 1) << seed;  // several at once, else this tests nothing
    EXPECT_EQ(solver.info().removed, 2 * o.samples - solver.active_set().count()) << seed;
    ActiveSetSolver full(o.samples), cold(o.samples);
    ASSERT_EQ(full.solve(p, guess), SolveStatus::solved) << seed;
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << seed;
    EXPECT_NEAR(full.info().objective, cold.info().objective,
                1e-9 * std::abs(cold.info().objective));
    EXPECT_LT(compute_kkt_residuals(p, full.solution()).max_relative(), kKktTolerance);
  }
}

TEST(ActiveSet, IterationLimitReturnsAFeasiblePoint) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.5;
  const Problem p = test::random_problem(400, o);
  ActiveSetSettings settings;
  settings.max_iterations = 3;
  ActiveSetSolver solver(o.samples, settings);
  ASSERT_EQ(solver.solve(p), SolveStatus::iteration_limit);
  const KktResiduals r = compute_kkt_residuals(p, solver.solution());
  EXPECT_LT(r.bound_violation, kKktTolerance);
  EXPECT_LT(r.dynamics_relative, kKktTolerance);
  EXPECT_EQ(solver.info().iterations, 3);
}

// The feasible start (eq. 4.1) is made only when the first EQP's solution is infeasible; a
// solve that fails before any iterate must still return it, as the status promises.
TEST(ActiveSet, FailureBeforeTheFirstIterateReturnsTheFeasibleStart) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.5;
  for (std::uint64_t seed = 410; seed < 414; ++seed) {
    const Problem p = test::random_problem(seed, o);
    ActiveSetSettings settings;
    settings.accuracy_tolerance = 1e-300;  // no EQP is accurate enough
    ActiveSetSolver solver(o.samples, settings);
    ASSERT_EQ(solver.solve(p), SolveStatus::numerical_failure) << seed;
    // The first EQP of a cold start beyond the bounds only names violation peaks and is not
    // measured; the second, the first that could be an iterate, is.
    EXPECT_EQ(solver.info().iterations, 2);
    const KktResiduals r = compute_kkt_residuals(p, solver.solution());
    EXPECT_LT(r.bound_violation, kKktTolerance) << seed;
    EXPECT_LT(r.dynamics_relative, kKktTolerance) << seed;
  }
}

// A cold start's first EQP is measured (and refined) only when its solution is used: with
// bounds that never bind it is the optimum, and its defect decides the status. The
// approximate mode measures and refines every EQP: with one EQP both modes agree bit for bit.
TEST(ActiveSet, ColdStartMeasuresAFirstEqpThatIsUsed) {
  for (int n : {75, 300}) {
    test::RandomProblemOptions o;
    o.samples = n;
    for (std::uint64_t seed = 420; seed < 426; ++seed) {
      Problem p = test::random_problem(seed, o);
      for (PreviewSample& q : p.preview) q.zmp_min.setConstant(-1e3), q.zmp_max.setConstant(1e3);
      ActiveSetSolver solver(n), paper(n, ActiveSetSettings::paper_approximate());
      ASSERT_EQ(solver.solve(p), SolveStatus::solved) << seed;
      EXPECT_EQ(solver.info().iterations, 1);
      EXPECT_EQ(solver.info().active_set_size, 0);
      EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
      ASSERT_EQ(paper.solve(p), SolveStatus::solved) << seed;
      EXPECT_TRUE(solver.solution().state == paper.solution().state) << n << " " << seed;
      EXPECT_TRUE(solver.solution().jerk == paper.solution().jerk) << n << " " << seed;
      EXPECT_TRUE(solver.solution().dynamics_multiplier == paper.solution().dynamics_multiplier)
          << n << " " << seed;
      ActiveSetSettings settings;
      settings.accuracy_tolerance = 1e-300;
      ActiveSetSolver strict(n, settings);
      ASSERT_EQ(strict.solve(p), SolveStatus::numerical_failure) << seed;
      EXPECT_EQ(strict.info().iterations, 1);
    }
  }
}

// The self-check measures the optimum's dynamics defect for the solver (deferred measure,
// docs/formulation.md Sec. 5.3): with it on, every result is the bits of a solve without it,
// which measures every EQP at once. Cold starts, the optimum's set, a wrong set, in both
// modes; one solver object per setting, so that each solve follows others (refined_last).
// Then with a refinement tolerance that every EQP exceeds, on fresh solvers: every deferred
// measure refines, and the solve is redone (in the iterations, or after the self-check).
void expect_same_solve(ActiveSetSolver& with, ActiveSetSolver& without, const Problem& p,
                       const ActiveSet& guess, std::uint64_t seed) {
  const SolveStatus sw = with.solve(p, guess), so = without.solve(p, guess);
  ASSERT_EQ(sw, so) << seed;
  const Solution &a = with.solution(), &b = without.solution();
  EXPECT_TRUE(a.state == b.state) << seed;
  EXPECT_TRUE(a.jerk == b.jerk) << seed;
  EXPECT_TRUE(a.dynamics_multiplier == b.dynamics_multiplier) << seed;
  EXPECT_TRUE(a.bound_multiplier == b.bound_multiplier) << seed;
  EXPECT_EQ(with.info().iterations, without.info().iterations) << seed;
  EXPECT_EQ(with.info().added, without.info().added) << seed;
  EXPECT_EQ(with.info().removed, without.info().removed) << seed;
  EXPECT_EQ(with.info().objective, without.info().objective) << seed;
  if (sw == SolveStatus::solved) {  // the approximate mode's multipliers may have either sign
    const KktResiduals& r = with.info().kkt;
    const bool exact = with.settings().mode == ActiveSetSettings::Mode::exact;
    EXPECT_LT(exact ? r.max_relative() : r.stationarity_relative, kKktTolerance) << seed;
  }
}

// The optimum's working set, and one with a third of its samples toggled (wrong).
std::pair<ActiveSet, ActiveSet> optimum_and_wrong_sets(const Problem& p, ActiveSetSolver& s) {
  EXPECT_EQ(s.solve(p), SolveStatus::solved);
  ActiveSet wrong = s.active_set();
  for (int k = 1; k <= p.size(); k += 3)
    for (int a = 0; a < 2; ++a)
      wrong.at(k, a) = wrong.at(k, a) == BoundState::free ? BoundState::lower : BoundState::free;
  return {s.active_set(), wrong};
}

TEST(ActiveSet, TheSelfCheckDoesNotChangeTheResult) {
  int compared = 0;
  const ActiveSet none;
  for (const ActiveSetSettings::Mode mode :
       {ActiveSetSettings::Mode::exact, ActiveSetSettings::Mode::approximate}) {
    ActiveSetSettings checked, unchecked;
    checked.mode = unchecked.mode = mode;
    unchecked.check_kkt = false;
    ActiveSetSolver with(300, checked), without(300, unchecked), reference(300);
    std::uint64_t seed = 700;
    for (const Case& c : cases()) {
      for (int r = 0; r < 3; ++r, ++seed) {
        const Problem p = test::random_problem(seed, c.options);
        const auto [optimum, wrong] = optimum_and_wrong_sets(p, reference);
        for (const ActiveSet* g : {&none, &optimum, &wrong}) {
          expect_same_solve(with, without, p, *g, seed);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 36 * 3 * 3);
  ActiveSetSettings refine_all, refine_all_unchecked;
  refine_all.refinement_tolerance = refine_all_unchecked.refinement_tolerance = 1e-300;
  refine_all_unchecked.check_kkt = false;
  std::uint64_t seed = 800;
  for (const Case& c : cases()) {
    const Problem p = test::random_problem(++seed, c.options);
    ActiveSetSolver reference(c.samples);
    const auto [optimum, wrong] = optimum_and_wrong_sets(p, reference);
    for (const ActiveSet* g : {&none, &optimum, &wrong}) {
      ActiveSetSolver with(c.samples, refine_all), without(c.samples, refine_all_unchecked);
      expect_same_solve(with, without, p, *g, seed);
    }
  }
}

TEST(ActiveSet, BadInputIsAStatusWithAMessage) {
  ActiveSetSolver solver(10);
  Problem p = test::random_problem(1, {});
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);  // 75 samples > capacity 10
  EXPECT_NE(std::string(solver.info().message).find("preview.size"), std::string::npos);
  p.preview.resize(5);
  p.preview[3].T = std::nan("");
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[3].T"), std::string::npos);
  EXPECT_THROW(ActiveSetSolver(0), std::invalid_argument);
  ActiveSetSettings bad;
  bad.max_iterations = 0;
  EXPECT_THROW(ActiveSetSolver(5, bad), std::invalid_argument);
}

// The solver checks the samples in its own loading pass (src/model/problem_checks.hpp): it
// refuses exactly what check_problem refuses, with check_problem's message, and a refused
// problem loaded half-way leaves nothing behind: the next hot-started walk QP gives the bits
// of a solver that never saw it. The bad values sit at the first sample, inside a run of
// repeated samples (the repeat path), at a varying one and at the last one.
TEST(ActiveSet, RefusesWhatCheckProblemRefusesAndForgetsIt) {
  bench::WalkSetup setup = bench::paper_walk(3);
  setup.samples = 25;
  const bench::WalkSequence seq = bench::make_walk_sequence(setup);
  const Problem& good = seq.qps[1].problem;
  struct Bad {
    int sample;
    void (*corrupt)(PreviewSample&);
  };
  const Bad bads[] = {
      {0, [](PreviewSample& q) { q.T = std::nan(""); }},
      {5, [](PreviewSample& q) { q.zmp_ref.y() = INFINITY; }},
      {5, [](PreviewSample& q) { q.h = -0.01; }},
      {12, [](PreviewSample& q) { q.zmp_min.x() = q.zmp_max.x() + 1e-9; }},
      {24, [](PreviewSample& q) { q.theta = 1e300; }},
      {7, [](PreviewSample& q) { q.footsteps[0] = {0, 1.0}; }},  // names no footstep variable
  };
  for (const Bad& bad : bads) {
    Problem p = good;
    bad.corrupt(p.preview[static_cast<std::size_t>(bad.sample)]);
    const ProblemError expected = check_problem(p);
    ASSERT_FALSE(expected.ok) << bad.sample;
    ActiveSetSolver fresh(25), used(25);
    ASSERT_EQ(used.solve(seq.qps[0].problem), SolveStatus::solved);
    ASSERT_EQ(fresh.solve(seq.qps[0].problem), SolveStatus::solved);
    EXPECT_EQ(used.solve(p), SolveStatus::invalid_problem) << bad.sample;
    EXPECT_EQ(std::string(used.info().message), std::string(expected.message)) << bad.sample;
    const ActiveSet guess = fresh.active_set();  // the first QP's
    ASSERT_EQ(fresh.solve(good, guess), SolveStatus::solved);
    ASSERT_EQ(used.solve(good, guess), SolveStatus::solved);
    EXPECT_EQ(used.solution().state, fresh.solution().state) << bad.sample;
    EXPECT_EQ(used.solution().dynamics_multiplier, fresh.solution().dynamics_multiplier);
    EXPECT_EQ(used.info().iterations, fresh.info().iterations);
  }
}

TEST(ActiveSet, DeterministicResults) {
  test::RandomProblemOptions o;
  o.samples = 100;
  o.outside = 0.3;
  const Problem p = test::random_problem(500, o);
  ActiveSetSolver a(o.samples), b(o.samples);
  ASSERT_EQ(a.solve(p), SolveStatus::solved);
  ASSERT_EQ(b.solve(p), SolveStatus::solved);
  ASSERT_EQ(a.solve(p), SolveStatus::solved);  // the same object again
  EXPECT_EQ(a.solution().jerk, b.solution().jerk);
  EXPECT_EQ(a.solution().state, b.solution().state);
}


// ActiveSet::remap: sample k takes the state of sample from[k-1] + 1; -1 and backward
// entries are free; the size follows the map; a remap by k + s equals shift(s).
TEST(ActiveSetHotStart, RemapTakesTheMappedSamples) {
  ActiveSet a;
  a.reset(5);
  const BoundState l = BoundState::lower, u = BoundState::upper, f = BoundState::free;
  a.state = {l, f, u, l, f, u, l, l, u, u};
  ActiveSet b = a;
  b.remap({1, 1, 4, -1, 0, 2});
  ASSERT_EQ(b.samples(), 6);
  const std::vector<BoundState> expected = {u, l, u, l, u, u, f, f, f, f, f, f};
  EXPECT_EQ(b.state, expected);  // sample 5 (from 0 < 4) and 6 (from 2 < 5) are free
  for (int s = 0; s <= 3; ++s) {
    ActiveSet shifted = a, mapped = a;
    shifted.shift(s, 5);
    std::vector<int> from(5);
    for (int k = 0; k < 5; ++k) from[static_cast<std::size_t>(k)] = k + s < 5 ? k + s : -1;
    mapped.remap(from);
    EXPECT_EQ(mapped.state, shifted.state) << "shift " << s;
  }
}

}  // namespace
}  // namespace zmpc
