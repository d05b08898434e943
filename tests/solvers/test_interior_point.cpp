// The interior-point solvers (primal-dual and the paper's barrier method) on the seeded
// random problems of test_active_set.cpp: KKT conditions recomputed from the problem, the
// exact active-set optimum, the barrier path as kappa -> 0, Newton steps over a sweep of N,
// many active bounds, infinite bounds, warm start, limits and bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dense_reference.hpp"
#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

constexpr double kKktTolerance = 1e-9;  // the default (tight) kkt_tolerance
constexpr double kObjectiveTolerance = 1e-6;

using Method = InteriorPointSettings::Method;

InteriorPointSettings settings_for(Method m) {
  return m == Method::barrier ? InteriorPointSettings::paper_barrier()
                              : InteriorPointSettings::tight();
}
const char* name(Method m) { return m == Method::barrier ? "barrier" : "primal-dual"; }

// The exact optimum, from the active-set solver (itself checked against a dense reference in
// test_active_set.cpp).
double exact_objective(const Problem& p) {
  ActiveSetSettings s;
  s.max_iterations = 100000;
  ActiveSetSolver solver(p.size(), s);
  EXPECT_EQ(solver.solve(p), SolveStatus::solved) << solver.info().message;
  return solver.info().objective;
}

void expect_relative_near(double value, double exact, double tolerance, const std::string& what) {
  EXPECT_LE(std::abs(value - exact), tolerance * std::max(1.0, std::abs(exact)))
      << what << ": " << value << " vs " << exact;
}

struct Case {
  int samples;
  test::RandomProblemOptions options;
};

// The cases of test_active_set.cpp.
std::vector<Case> cases() {
  std::vector<Case> out;
  for (int n : {1, 2, 3, 5, 10, 30, 75, 150, 300}) {
    test::RandomProblemOptions o;
    o.samples = n;
    out.push_back({n, o});  // references inside, random T and h, rotated
    o.outside = 0.3;        // bounds that bind heavily
    out.push_back({n, o});
    o.push = 0.5;  // and a strong initial velocity
    out.push_back({n, o});
    o.rotate = false, o.uniform_T = true, o.constant_h = true, o.outside = 0.1, o.push = 0.0;
    out.push_back({n, o});  // the paper's setting: uniform T, constant h
  }
  return out;
}

class BothMethods : public ::testing::TestWithParam<Method> {};

TEST_P(BothMethods, KktAndExactOptimumOnRandomProblems) {
  const Method method = GetParam();
  std::uint64_t seed = 1;
  int certified = 0;
  for (const Case& c : cases()) {
    for (int rep = 0; rep < 3; ++rep, ++seed) {
      const Problem p = test::random_problem(seed, c.options);
      InteriorPointSolver solver(c.samples, settings_for(method));
      ASSERT_EQ(solver.solve(p), SolveStatus::solved)
          << name(method) << " seed " << seed << " n " << c.samples << ": "
          << solver.info().message;
      const Solution& s = solver.solution();
      const KktResiduals r = compute_kkt_residuals(p, s);
      EXPECT_LT(r.max_relative(), kKktTolerance)
          << name(method) << " seed " << seed << " n " << c.samples << " stat "
          << r.stationarity_relative << " dyn " << r.dynamics_relative << " bound "
          << r.bound_violation << " compl " << r.complementarity_relative;
      EXPECT_NEAR(solver.info().objective, objective(p, s), 1e-12 * std::abs(objective(p, s)));
      expect_relative_near(solver.info().objective, exact_objective(p), kObjectiveTolerance,
                           std::string(name(method)) + " seed " + std::to_string(seed));

      // The active set the interior point identifies (eq. IP.17), certified by the
      // independent dense reference: right-signed multipliers, the free bounds hold, and the
      // same trajectory.
      if (c.samples > 150) continue;  // the dense LU grows as N^3
      const test::DenseReference ref = test::solve_with_fixed_bounds(p, solver.active_set());
      EXPECT_GE(ref.min_signed_multiplier, -1e-6 * std::max(1.0, p.weights.zmp)) << seed;
      EXPECT_LT(ref.max_free_violation, 1e-8) << seed;
      EXPECT_LT((ref.solution.jerk - s.jerk).lpNorm<Eigen::Infinity>(),
                1e-5 * std::max(1.0, s.jerk.lpNorm<Eigen::Infinity>()))
          << name(method) << " seed " << seed;
      certified += solver.info().active_set_size > 0;
    }
  }
  EXPECT_GT(certified, 50);  // the sweep must exercise active bounds
}

// Problems with most bounds active: references far outside their rectangles (outside = 1)
// and strong initial velocities, on random problems and on a straight walk.
TEST_P(BothMethods, ManyActiveConstraintsAsTheActiveSet) {
  const Method method = GetParam();
  std::vector<Problem> problems;
  for (std::uint64_t seed = 600; seed < 615; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 75;
    o.outside = 1.0;
    o.push = seed % 2 ? 1.0 : 0.0;
    problems.push_back(test::random_problem(seed, o));
  }
  for (int offset : {0, 11, 23}) {
    Problem p = test::straight_walk(75, 40, 0.15, 0.1, 0.02, offset);
    for (auto& q : p.preview) q.zmp_ref += Vector2(0.3, -0.2);  // 0.3 m ahead, 0.2 m aside
    problems.push_back(p);
    p = test::straight_walk(75, 40, 0.15, 0.1, 0.02, offset);
    p.initial.velocity = {0.4, -0.3};  // a push it cannot recover from within the window
    problems.push_back(p);
  }
  int active = 0, bounds = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const Problem& p = problems[i];
    ActiveSetSettings as_settings;
    as_settings.max_iterations = 100000;
    ActiveSetSolver exact(p.size(), as_settings);
    ASSERT_EQ(exact.solve(p), SolveStatus::solved) << i;
    active += exact.info().active_set_size, bounds += 2 * p.size();
    InteriorPointSolver solver(p.size(), settings_for(method));
    ASSERT_EQ(solver.solve(p), SolveStatus::solved) << name(method) << " " << i << ": "
                                                    << solver.info().message;
    EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance) << i;
    expect_relative_near(solver.info().objective, exact.info().objective, kObjectiveTolerance,
                         std::string(name(method)) + " problem " + std::to_string(i));
    EXPECT_EQ(solver.active_set().state, exact.active_set().state) << name(method) << " " << i;
  }
  EXPECT_GT(active, 0.75 * bounds);  // measured: 88%
}

// Infinite bounds have no barrier term: one-sided bounds, a free axis, and no bounds at all
// (then the QP is an EQP: the primal-dual method needs one Newton step after the estimate).
TEST_P(BothMethods, InfiniteBounds) {
  const Method method = GetParam();
  for (int mode = 0; mode < 3; ++mode) {
    for (std::uint64_t seed = 700; seed < 710; ++seed) {
      test::RandomProblemOptions o;
      o.samples = 40;
      o.outside = 0.4;
      o.push = 0.3;
      Problem p = test::random_problem(seed, o);
      int k = 0;
      for (auto& q : p.preview) {
        ++k;
        for (int a = 0; a < 2; ++a) {
          if (mode == 0 && (k + a) % 3 == 0) q.zmp_min(a) = -INFINITY;
          if (mode == 0 && (k + 2 * a) % 4 == 1) q.zmp_max(a) = INFINITY;
          if (mode == 1 && a == 1) q.zmp_min(a) = -INFINITY, q.zmp_max(a) = INFINITY;
          if (mode == 2) q.zmp_min(a) = -INFINITY, q.zmp_max(a) = INFINITY;
        }
      }
      InteriorPointSolver solver(o.samples, settings_for(method));
      ASSERT_EQ(solver.solve(p), SolveStatus::solved)
          << name(method) << " mode " << mode << " seed " << seed << ": " << solver.info().message;
      EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
      expect_relative_near(solver.info().objective, exact_objective(p), kObjectiveTolerance,
                           "mode " + std::to_string(mode));
      if (mode == 2) {
        EXPECT_EQ(solver.info().active_set_size, 0);
        EXPECT_EQ(solver.solution().bound_multiplier.lpNorm<Eigen::Infinity>(), 0.0);
        if (method == Method::primal_dual) {
          EXPECT_LE(solver.info().iterations, 3);
        }
      }
    }
  }
}

TEST_P(BothMethods, ZeroAccelerationWeightUsesTheActiveSetRegularisation) {
  const Method method = GetParam();
  test::RandomProblemOptions o;
  o.samples = 60;
  o.acceleration_weight = 0.0;
  o.outside = 0.2;
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    const Problem p = test::random_problem(seed, o);
    InteriorPointSolver solver(o.samples, settings_for(method));
    ASSERT_EQ(solver.solve(p), SolveStatus::solved) << seed << ": " << solver.info().message;
    // Both solve f + (eps/2)|cddot|^2 with the same eps: the KKT conditions of that problem
    // hold, and the objectives agree.
    Weights solved = p.weights;
    solved.acceleration = solver.settings().regularization *
                          std::min({p.weights.zmp, p.weights.velocity, p.weights.jerk});
    EXPECT_LT(compute_kkt_residuals(p, solver.solution(), solved).max_relative(), kKktTolerance);
    expect_relative_near(solver.info().objective, exact_objective(p), kObjectiveTolerance,
                         "seed " + std::to_string(seed));
  }
}

// A guess that is wrong (another problem's solution, of another length, or NaN-laden) only
// costs iterations.
TEST_P(BothMethods, WrongWarmStartsStillSolve) {
  const Method method = GetParam();
  test::RandomProblemOptions o;
  o.samples = 50;
  o.outside = 0.3;
  o.push = 0.3;
  InteriorPointSolver other(80, settings_for(method));
  test::RandomProblemOptions o80 = o;
  o80.samples = 80;
  ASSERT_EQ(other.solve(test::random_problem(999, o80)), SolveStatus::solved);
  for (std::uint64_t seed = 800; seed < 810; ++seed) {
    const Problem p = test::random_problem(seed, o);
    const double exact = exact_objective(p);
    Solution longer = other.solution();  // 80 columns for 50 samples
    Solution shorter = other.solution();
    shorter.resize(20);
    shorter.state = other.solution().state.leftCols(20);
    Solution poisoned = other.solution();
    poisoned.state(0, 3) = NAN, poisoned.dynamics_multiplier(2, 7) = INFINITY;
    poisoned.bound_multiplier(1, 5) = NAN;
    for (const Solution* guess : {&longer, &shorter, &poisoned}) {
      InteriorPointSolver solver(o.samples, settings_for(method));
      ASSERT_EQ(solver.solve(p, *guess), SolveStatus::solved) << seed << ": "
                                                              << solver.info().message;
      EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
      expect_relative_near(solver.info().objective, exact, kObjectiveTolerance,
                           "seed " + std::to_string(seed));
    }
  }
}

// A guess with garbage (1e300, +-inf, NaN, or the 1e35 of the fuzz input
// fuzz/regressions/solvers/ip_warm_garbage_guess_bounds.bin) in one field, at the first, a
// middle and the last column, on a problem with one-sided and free ZMP axes (where the start
// cannot clip a guess into the bounds): never worse than a cold start. Without a limit the
// warm solve is solved to the cold optimum; with max_iterations = 3 the point returned meets
// the dynamics and the bounds (common.hpp), all recomputed from the problem. Before the
// guess was sanitised, 1e300 or 1e35 on a one-sided axis gave a non-finite or far-outside
// point, and 1e300 multipliers a numerical_failure.
TEST_P(BothMethods, GarbageInAnyGuessFieldIsNeverWorseThanAColdStart) {
  const Method method = GetParam();
  const double garbage[] = {1e300, -1e300, INFINITY, -INFINITY, NAN, 1e35};
  enum Field { zmp_x, zmp_y, velocity, jerk, lambda, mu, kFields };
  const char* field_name[] = {"zmp x", "zmp y", "velocity", "jerk", "lambda", "mu"};
  int cases = 0;
  for (std::uint64_t seed = 700; seed < 703; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 40;
    o.outside = 0.4;
    o.push = 0.3;
    Problem p = test::random_problem(seed, o);
    int k = 0;
    for (auto& q : p.preview) {  // as InfiniteBounds, mode 0, and one free axis in four
      ++k;
      for (int a = 0; a < 2; ++a) {
        if ((k + a) % 3 == 0) q.zmp_min(a) = -INFINITY;
        if ((k + 2 * a) % 4 == 1) q.zmp_max(a) = INFINITY;
      }
    }
    InteriorPointSolver cold(o.samples, settings_for(method));
    ASSERT_EQ(cold.solve(p), SolveStatus::solved) << cold.info().message;
    const Solution good = cold.solution();
    const double optimum = cold.info().objective;
    for (int f = 0; f < kFields; ++f) {
      for (double value : garbage) {
        Solution guess = good;
        for (int j : {0, o.samples / 2, o.samples - 1}) {
          if (f == zmp_x) guess.state(0, j) = value;
          if (f == zmp_y) guess.state(3, j) = value;
          if (f == velocity) guess.state(1, j) = guess.state(4, j) = value;
          if (f == jerk) guess.jerk.col(j).setConstant(value);
          if (f == lambda) guess.dynamics_multiplier.col(j).setConstant(value);
          if (f == mu) guess.bound_multiplier.col(j).setConstant(value);
        }
        char what[96];
        std::snprintf(what, sizeof what, "%s seed %d, %s = %g", name(method),
                      static_cast<int>(seed), field_name[f], value);
        for (int limit : {200, 3}) {
          InteriorPointSettings settings = settings_for(method);
          settings.max_iterations = limit;
          InteriorPointSolver solver(o.samples, settings);
          const SolveStatus status = solver.solve(p, guess);
          const Solution& s = solver.solution();
          ++cases;
          const bool finite = s.state.allFinite() && s.jerk.allFinite();
          EXPECT_TRUE(finite) << what << ": " << to_string(status);
          if (!finite) continue;
          const KktResiduals r = compute_kkt_residuals(p, s);
          if (limit == 200) {
            EXPECT_EQ(status, SolveStatus::solved)
                << what << ": " << to_string(status) << ", " << solver.info().message;
            if (status != SolveStatus::solved) continue;
            EXPECT_LE(r.max_relative(), kKktTolerance) << what;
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
  EXPECT_EQ(cases, 3 * kFields * 6 * 2);
}

TEST_P(BothMethods, IterationLimitReturnsAFeasiblePoint) {
  const Method method = GetParam();
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.5;
  const Problem p = test::random_problem(400, o);
  InteriorPointSettings settings = settings_for(method);
  settings.max_iterations = 3;
  InteriorPointSolver solver(o.samples, settings);
  ASSERT_EQ(solver.solve(p), SolveStatus::iteration_limit);
  EXPECT_EQ(solver.info().iterations, 3);
  EXPECT_NE(std::string(solver.info().message).find("max_iterations"), std::string::npos);
  // Both methods start feasible and keep to it: the best iterate satisfies the bounds
  // strictly and the dynamics to rounding.
  const KktResiduals r = compute_kkt_residuals(p, solver.solution());
  EXPECT_LE(r.bound_violation, 0.0);
  EXPECT_LT(r.dynamics_relative, kKktTolerance);
  EXPECT_TRUE(solver.solution().jerk.allFinite());
}

INSTANTIATE_TEST_SUITE_P(InteriorPoint, BothMethods,
                         ::testing::Values(Method::primal_dual, Method::barrier),
                         [](const ::testing::TestParamInfo<Method>& param) {
                           return param.param == Method::barrier ? "Barrier" : "PrimalDual";
                         });

// The barrier method's centred points converge to the optimum: for each kappa, the centred
// point is strictly feasible, so f(v(kappa)) >= f*, and on the central path the duality gap
// gives f(v(kappa)) - f* <= m kappa (ref. [11], Sec. 11.2.2; m = number of finite bounds).
TEST(InteriorPoint, BarrierPathConvergesAsKappaGoesToZero) {
  test::RandomProblemOptions o;
  o.samples = 50;
  o.outside = 0.3;
  for (std::uint64_t seed = 900; seed < 905; ++seed) {
    const Problem p = test::random_problem(seed, o);
    const double exact = exact_objective(p);
    const int m = 4 * o.samples;  // every bound is finite here
    double previous_gap = INFINITY;
    int decreased = 0;
    for (double kappa = 1.0; kappa >= 1e-9; kappa *= 0.1) {
      InteriorPointSettings s = InteriorPointSettings::paper_barrier();
      s.barrier_final = kappa;
      InteriorPointSolver solver(o.samples, s);
      ASSERT_EQ(solver.solve(p), SolveStatus::solved) << seed << " kappa " << kappa << ": "
                                                      << solver.info().message;
      EXPECT_LE(solver.final_barrier(), kappa);
      const double gap = solver.info().objective - exact;
      EXPECT_GE(gap, -1e-9 * std::abs(exact)) << "kappa " << kappa;
      EXPECT_LE(gap, m * kappa * (1.0 + 1e-6) + 1e-9 * std::abs(exact)) << "kappa " << kappa;
      // Monotone up to rounding of f (its terms are of size |f|).
      EXPECT_LE(gap, previous_gap + 1e-9 * std::abs(exact)) << "kappa " << kappa;
      decreased += gap < 0.5 * previous_gap;
      previous_gap = gap;
    }
    EXPECT_GE(decreased, 5) << seed;  // the gap does fall with kappa, not only stay put
    EXPECT_LE(previous_gap, kObjectiveTolerance * std::abs(exact));
  }
}

// The Newton steps of both methods stay flat in N (paper Sec. V-B: "only weakly related to
// N"): a 1.5 s preview of a straight walk with T = 1.5/N, N = 10 ... 750, plain, pushed and
// with the reference far outside. Bounds: path-following theory only guarantees
// O(sqrt(m) log(1/eps)) steps, a factor sqrt(75) ~ 9 from N = 10 to 750; measured, the
// primal-dual method takes 6-18 steps and the barrier method 50-82 at every N. We assert
// that no solve needs more than 25 (primal-dual) or 110 (barrier) steps, about 1.4x the
// largest measured, and that the mean at N >= 300 is within 1.5x of the mean at N <= 75:
// the growth is far below sqrt(m).
TEST(InteriorPoint, NewtonStepsAreFlatInN) {
  for (Method method : {Method::primal_dual, Method::barrier}) {
    const int bound = method == Method::barrier ? 110 : 25;
    double small_sum = 0.0, large_sum = 0.0;
    int small_count = 0, large_count = 0;
    for (int n : {10, 25, 75, 150, 300, 500, 750}) {
      const double T = 1.5 / n;
      const int per_step = std::max(1, static_cast<int>(std::lround(0.8 / T)));
      for (int variant = 0; variant < 3; ++variant) {
        for (int offset : {0, per_step / 3, 2 * per_step / 3}) {
          Problem p = test::straight_walk(n, per_step, 0.15, 0.1, T, offset);
          if (variant == 1) p.initial.velocity = {0.4, -0.3};
          if (variant == 2)
            for (auto& q : p.preview) q.zmp_ref += Vector2(0.3, -0.2);
          InteriorPointSolver solver(n, settings_for(method));
          ASSERT_EQ(solver.solve(p), SolveStatus::solved)
              << name(method) << " n " << n << ": " << solver.info().message;
          EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
          const int steps = solver.info().iterations;
          EXPECT_LE(steps, bound) << name(method) << " n " << n << " variant " << variant;
          if (n <= 75) small_sum += steps, ++small_count;
          if (n >= 300) large_sum += steps, ++large_count;
          if (n <= 300)  // beyond, the active set needs thousands of changes
            expect_relative_near(solver.info().objective, exact_objective(p),
                                 kObjectiveTolerance, "n " + std::to_string(n));
        }
      }
    }
    EXPECT_LE(large_sum / large_count, 1.5 * (small_sum / small_count)) << name(method);
  }
}

// A closed-loop walk: each window is the previous one moved by one sample, from the state
// that the previous solution reaches after one sample; the warm start is that solution
// shifted by one sample. It must reach the cold optimum, and the primal-dual method in
// far fewer Newton steps (measured: 60% fewer; the barrier method: 25% fewer).
TEST(InteriorPoint, WarmStartGivesTheColdOptimumWithFewerSteps) {
  const int n = 75, steps = 60;
  for (Method method : {Method::primal_dual, Method::barrier}) {
    for (const Vector2& shift : {Vector2(0.0, 0.0), Vector2(0.3, -0.2)}) {
      InteriorPointSolver warm(n, settings_for(method)), cold(n, settings_for(method));
      auto window = [&](int t) {
        Problem p = test::straight_walk(n, 40, 0.15, 0.1, 0.02, t);
        for (auto& q : p.preview) q.zmp_ref += shift;
        return p;
      };
      Problem p = window(0);
      ASSERT_EQ(warm.solve(p), SolveStatus::solved);
      int warm_steps = 0, cold_steps = 0;
      for (int t = 1; t <= steps; ++t) {
        Problem next = window(t);
        const Solution& prev = warm.solution();
        next.initial.zmp = prev.zmp(1);
        next.initial.velocity = prev.velocity(1);
        next.initial.acceleration = prev.acceleration(1);
        Solution guess = prev;
        guess.state.leftCols(n - 1) = prev.state.rightCols(n - 1);
        guess.jerk.leftCols(n - 1) = prev.jerk.rightCols(n - 1);
        guess.dynamics_multiplier.leftCols(n - 1) = prev.dynamics_multiplier.rightCols(n - 1);
        guess.bound_multiplier.leftCols(n - 1) = prev.bound_multiplier.rightCols(n - 1);
        ASSERT_EQ(warm.solve(next, guess), SolveStatus::solved) << name(method) << " " << t;
        ASSERT_EQ(cold.solve(next), SolveStatus::solved) << name(method) << " " << t;
        expect_relative_near(warm.info().objective, cold.info().objective, 1e-8,
                             std::string(name(method)) + " t " + std::to_string(t));
        EXPECT_LT(compute_kkt_residuals(next, warm.solution()).max_relative(), kKktTolerance);
        warm_steps += warm.info().iterations;
        cold_steps += cold.info().iterations;
      }
      if (method == Method::primal_dual) EXPECT_LT(warm_steps, 0.6 * cold_steps);
      else EXPECT_LT(warm_steps, 0.9 * cold_steps);
    }
  }
}

// The primal-dual method needs 3-5x fewer Newton steps than the barrier method at the
// same accuracy (the reason it is the default).
TEST(InteriorPoint, PrimalDualNeedsFewerStepsThanTheBarrier) {
  int pd = 0, barrier = 0;
  for (std::uint64_t seed = 1000; seed < 1020; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 75;
    o.outside = 0.3;
    const Problem p = test::random_problem(seed, o);
    InteriorPointSolver a(75, InteriorPointSettings::tight());
    InteriorPointSolver b(75, InteriorPointSettings::paper_barrier());
    ASSERT_EQ(a.solve(p), SolveStatus::solved);
    ASSERT_EQ(b.solve(p), SolveStatus::solved);
    pd += a.info().iterations, barrier += b.info().iterations;
  }
  EXPECT_LT(3 * pd, barrier);
}

// The fast preset stops at 1e-6 with fewer steps; its KKT check still holds at 1e-6.
TEST(InteriorPoint, FastPresetIsLooserAndShorter) {
  int tight_steps = 0, fast_steps = 0;
  for (std::uint64_t seed = 1100; seed < 1110; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 75;
    o.outside = 0.3;
    const Problem p = test::random_problem(seed, o);
    InteriorPointSolver tight(75), fast(75, InteriorPointSettings::fast());
    ASSERT_EQ(tight.solve(p), SolveStatus::solved);
    ASSERT_EQ(fast.solve(p), SolveStatus::solved);
    EXPECT_LT(compute_kkt_residuals(p, fast.solution()).max_relative(), 1e-6);
    expect_relative_near(fast.info().objective, tight.info().objective, 1e-5, "fast");
    tight_steps += tight.info().iterations, fast_steps += fast.info().iterations;
  }
  EXPECT_LT(fast_steps, tight_steps);
}

// An 8 s preview (N = 20, T = 0.4 s): from the rectangle centres the states of the start
// reach 1e12 (the pendulum is unstable). Before the bounded start (eq. IP.27) the barrier
// method, whose steps must keep the dynamics, lost them to rounding (numerical_failure);
// now both methods start from a bounded point and solve it (2 Newton steps each).
TEST(InteriorPoint, LongPreviewIsSolvedOrReportedNeverWrong) {
  const Problem p = test::straight_walk(20, 4, 0.15, 0.1, 0.4, 0);
  const double exact = exact_objective(p);
  for (Method method : {Method::primal_dual, Method::barrier}) {
    InteriorPointSolver solver(20, settings_for(method));
    ASSERT_EQ(solver.solve(p), SolveStatus::solved)
        << name(method) << ": " << solver.info().message;
    EXPECT_LT(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance);
    expect_relative_near(solver.info().objective, exact, kObjectiveTolerance, name(method));
  }
}

// Long previews (2 s to 60 s) at several sampling periods: from the rectangle centres the
// unstable pendulum drives the states of the start to 1e47 and beyond (N = 100, T = 0.1 s),
// where every Newton step is rounding noise (before: numerical_failure after 2 steps for
// N >= 53 at T = 0.1 s). The start is then the equality-constrained minimiser with its
// violated ZMP components fixed inside (docs/interior_point.md, eq. IP.27): both methods
// must reach the tight tolerance, recomputed from the problem, and the active set's optimum.
TEST(InteriorPoint, LongPreviewsAreSolvedFromABoundedStart) {
  for (const double T : {0.02, 0.05, 0.1, 0.2}) {
    const int per_step = static_cast<int>(std::lround(0.8 / T));
    for (const int n : {60, 100, 200, 300}) {
      if (n * T < 2.0) continue;  // short previews: the centre start is well scaled
      const Problem p = test::straight_walk(n, per_step, 0.1, 0.1, T);
      ActiveSetSettings as_settings;
      as_settings.max_iterations = 100000;
      ActiveSetSolver as(n, as_settings);
      ASSERT_EQ(as.solve(p), SolveStatus::solved) << "T " << T << " n " << n;
      ASSERT_LT(compute_kkt_residuals(p, as.solution()).max_relative(), kKktTolerance);
      for (Method method : {Method::primal_dual, Method::barrier}) {
        const std::string what =
            std::string(name(method)) + " T " + std::to_string(T) + " n " + std::to_string(n);
        InteriorPointSolver solver(n, settings_for(method));
        ASSERT_EQ(solver.solve(p), SolveStatus::solved) << what << ": " << solver.info().message;
        EXPECT_LE(compute_kkt_residuals(p, solver.solution()).max_relative(), kKktTolerance)
            << what;
        expect_relative_near(solver.info().objective, as.info().objective, 1e-9, what);
      }
    }
  }
}

TEST(InteriorPoint, BadInputIsAStatusWithAMessage) {
  InteriorPointSolver solver(10);
  Problem p = test::random_problem(1, {});
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);  // 75 samples > capacity 10
  EXPECT_NE(std::string(solver.info().message).find("preview.size"), std::string::npos);
  EXPECT_NE(std::string(solver.info().message).find("capacity"), std::string::npos);
  p.preview.resize(5);
  p.preview[3].T = std::nan("");
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[3].T"), std::string::npos);
  p.preview[3].T = 0.02;
  p.preview[2].zmp_min.x() = p.preview[2].zmp_max.x() + 0.1;
  Solution guess;
  guess.resize(5);
  EXPECT_EQ(solver.solve(p, guess), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[2].zmp_min.x"), std::string::npos);
  EXPECT_EQ(solver.info().iterations, 0);

  EXPECT_THROW(InteriorPointSolver(0), std::invalid_argument);
  auto rejects = [](auto change, const char* field) {
    InteriorPointSettings s;
    change(s);
    try {
      InteriorPointSolver bad(5, s);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  rejects([](auto& s) { s.max_iterations = 0; }, "max_iterations = 0");
  rejects([](auto& s) { s.stationarity_tolerance = 0.0; }, "stationarity_tolerance");
  rejects([](auto& s) { s.dynamics_tolerance = NAN; }, "dynamics_tolerance");
  rejects([](auto& s) { s.complementarity_tolerance = -1.0; }, "complementarity_tolerance");
  rejects([](auto& s) { s.step_fraction = 1.0; }, "step_fraction = 1");
  rejects([](auto& s) { s.barrier_decrease = 0.0; }, "barrier_decrease");
  rejects([](auto& s) { s.barrier_final = INFINITY; }, "barrier_final");
  rejects([](auto& s) { s.warm_start_margin = 0.5; }, "warm_start_margin");
  rejects([](auto& s) { s.kkt_tolerance = 0.0; }, "kkt_tolerance");
  rejects([](auto& s) { s.regularization = 0.0; }, "regularization");
}

// Tiny ZMP and velocity weights (1e-6) with w_acceleration = 0: the interior point may stop
// at iteration_limit, and then the point it returns must still meet the dynamics and the
// bounds (common.hpp): a feasible iterate is preferred to any infeasible one (before, the
// smallest residual was kept, here one 6e-3 off the dynamics; found by
// tests/robustness/test_extreme.cpp).
TEST(InteriorPoint, IterationLimitPointIsFeasibleOnBadlyScaledWeights) {
  Problem p = test::straight_walk(75, 8, 0.15, 0.2, 0.02);
  for (int k = 3; k <= 75; k += 3)
    p.preview[static_cast<std::size_t>(k - 1)].zmp_ref += Vector2(0.2, -0.2);
  p.initial.zmp = p.preview[0].zmp_ref;
  int limited = 0;
  for (const Weights& w : {Weights{1e-6, 1e-6, 0.0, 1.0}, Weights{1.0, 1e-6, 0.0, 1.0},
                           Weights{1e-6, 1e-6, 0.0, 1e6}, Weights{1.0, 1.0, 0.0, 1e6}}) {
    p.weights = w;
    for (Method method : {Method::primal_dual, Method::barrier}) {
      InteriorPointSolver solver(75, settings_for(method));
      const SolveStatus status = solver.solve(p);
      Weights solved = w;
      solved.acceleration =
          solver.settings().regularization * std::min({w.zmp, w.velocity, w.jerk});
      const KktResiduals r = compute_kkt_residuals(p, solver.solution(), solved);
      if (status == SolveStatus::solved) {
        EXPECT_LE(r.max_relative(), kKktTolerance);
        continue;
      }
      ASSERT_NE(status, SolveStatus::invalid_problem) << name(method);
      if (status != SolveStatus::iteration_limit) continue;  // numerical_failure: reported
      ++limited;
      EXPECT_LE(r.dynamics_relative, kKktTolerance) << name(method) << " w_zmp " << w.zmp;
      EXPECT_LE(r.bound_violation, kKktTolerance) << name(method) << " w_zmp " << w.zmp;
    }
  }
  EXPECT_GT(limited, 0);  // else the case tests nothing
}

TEST(InteriorPoint, DeterministicResults) {
  test::RandomProblemOptions o;
  o.samples = 100;
  o.outside = 0.3;
  const Problem p = test::random_problem(500, o);
  for (Method method : {Method::primal_dual, Method::barrier}) {
    InteriorPointSolver a(o.samples, settings_for(method)), b(150, settings_for(method));
    ASSERT_EQ(a.solve(p), SolveStatus::solved);
    ASSERT_EQ(b.solve(p), SolveStatus::solved);  // another capacity
    const Solution first = a.solution();
    ASSERT_EQ(a.solve(p), SolveStatus::solved);  // the same object again
    EXPECT_EQ(first.jerk, b.solution().jerk);
    EXPECT_EQ(first.state, a.solution().state);
    EXPECT_EQ(first.bound_multiplier, a.solution().bound_multiplier);
  }
}

}  // namespace
}  // namespace zmpc
