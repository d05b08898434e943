// The dense solver with footstep variables (paper Sec. IV-C; docs/formulation.md Sec. 7;
// eq. D.20-D.24 of include/zmpc/solvers/dense.hpp), and the random footstep helper of
// tests/support. Results are checked by KKT residuals recomputed from the problem data.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <limits>
#include <string>

#include <atomic>
#include <vector>

#include "counting_malloc.hpp"
#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/dense.hpp"

// Heap allocations are counted by tests/support/counting_malloc (malloc interposed).

namespace zmpc {
namespace {

using test::random_problem;
using test::RandomProblemOptions;
using test::with_random_footsteps;

// ---- the helper -------------------------------------------------------------------------

TEST(RandomFootsteps, ValidContiguousRunsAndDoubleSupports) {
  int double_supports = 0, partial_singles = 0, fixed_tails = 0;
  for (int n : {1, 2, 5, 30, 75, 150}) {
    for (int count = 0; count <= 3; ++count) {
      for (std::uint64_t seed = 0; seed < 40; ++seed) {
        RandomProblemOptions o;
        o.samples = n;
        const Problem p = with_random_footsteps(random_problem(seed, o), seed, count);
        const std::string where = "n " + std::to_string(n) + " count " +
                                  std::to_string(count) + " seed " + std::to_string(seed);
        const ProblemError e = check_problem(p);
        ASSERT_TRUE(e.ok) << where << ": " << e.message;
        ASSERT_EQ(p.footstep_count(), count) << where;
        // The primary footstep (share slot 0) never decreases along the preview, and once
        // governed a sample is followed by governed samples until an optional fixed tail.
        int last_primary = -1;
        bool tail = false;
        std::vector<int> samples_of(static_cast<std::size_t>(count), 0);
        for (int k = 1; k <= n; ++k) {
          const auto& sh = p.preview[static_cast<std::size_t>(k - 1)].footsteps;
          if (sh[0].index < 0) {
            ASSERT_LT(sh[1].index, 0) << where;
            if (last_primary >= 0) tail = true;
            continue;
          }
          ASSERT_FALSE(tail) << where << ": governed sample " << k << " after the fixed tail";
          ASSERT_GE(sh[0].index, last_primary) << where;
          last_primary = sh[0].index;
          ++samples_of[static_cast<std::size_t>(sh[0].index)];
          const double sum = sh[0].share + (sh[1].index >= 0 ? sh[1].share : 0.0);
          ASSERT_LE(sum, 1.0 + 1e-15) << where;
          if (sh[1].index >= 0) {
            ASSERT_EQ(sh[1].index, sh[0].index - 1) << where;
            ASSERT_NEAR(sum, 1.0, 1e-15) << where;
            ++double_supports;
          } else if (sh[0].share < 1.0) {
            ASSERT_EQ(sh[0].index, 0) << where << ": a partial share after the fixed foot only";
            ++partial_singles;
          }
        }
        if (tail) ++fixed_tails;
        if (n >= count) {
          for (int i = 0; i < count; ++i)
            EXPECT_GE(samples_of[static_cast<std::size_t>(i)], 1) << where << " footstep " << i;
        }
        for (const FootstepVariable& f : p.footsteps) {
          EXPECT_GE(f.weight, 10.0 - 1e-9);
          EXPECT_LE(f.weight, 1e4 + 1e-6);
          for (int a = 0; a < 2; ++a) {
            EXPECT_LE(f.shift_min(a), -0.02);
            EXPECT_GE(f.shift_min(a), -0.3);
            EXPECT_GE(f.shift_max(a), 0.02);
            EXPECT_LE(f.shift_max(a), 0.3);
          }
        }
      }
    }
  }
  EXPECT_GT(double_supports, 100);
  EXPECT_GT(partial_singles, 20);
  EXPECT_GT(fixed_tails, 10);
}

TEST(RandomFootsteps, DeterministicAndZeroCountIsIdentity) {
  const Problem base = random_problem(7);
  const Problem a = with_random_footsteps(base, 3, 2), b = with_random_footsteps(base, 3, 2);
  ASSERT_EQ(a.footstep_count(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.footsteps[i].weight, b.footsteps[i].weight);
    EXPECT_EQ(a.footsteps[i].theta, b.footsteps[i].theta);
  }
  for (int k = 0; k < a.size(); ++k)
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      EXPECT_EQ(a.preview[k].footsteps[j].index, b.preview[k].footsteps[j].index);
      EXPECT_EQ(a.preview[k].footsteps[j].share, b.preview[k].footsteps[j].share);
    }
  const Problem none = with_random_footsteps(a, 3, 0);
  EXPECT_EQ(none.footstep_count(), 0);
  for (const auto& s : none.preview)
    for (const auto& f : s.footsteps) EXPECT_EQ(f.index, -1);
}

// ---- the dense solver ----------------------------------------------------------------

// The states of jerks u (condensed order, eq. D.1) and shifts from the condensed vector v.
Solution simulate(const Problem& p, const Eigen::VectorXd& v) {
  const int n = p.size(), m = p.footstep_count();
  Solution s;
  s.resize(n, m);
  Vector6 x = p.initial.stacked();
  for (int k = 1; k <= n; ++k) {
    const Vector2 uk(v(k - 1), v(n + k - 1));
    const SampleDynamics d = p.dynamics(k - 1);
    x.head<3>() = d.step(x.head<3>(), uk.x());
    x.tail<3>() = d.step(x.tail<3>(), uk.y());
    s.jerk.col(k - 1) = uk;
    s.state.col(k - 1) = x;
  }
  for (int i = 0; i < m; ++i) s.footstep_shift.col(i) = v.segment<2>(2 * n + 2 * i);
  return s;
}

Problem footstep_problem(std::uint64_t seed, int n, int count, double push,
                         double outside = 0.2) {
  RandomProblemOptions o;
  o.samples = n;
  o.push = push;
  o.outside = outside;
  return with_random_footsteps(random_problem(seed, o), seed + 1000, count);
}

// Eq. (D.20)-(D.23): 1/2 v^T H v + g^T v + c is the objective of the simulated trajectory
// with the shifts, and C v - lower is R_k^T (z_k - shift_k) - zmp_min_k (rows of sample k),
// s_i - shift_min_i (shift rows).
TEST(DenseFootsteps, CondensedQpReproducesObjectiveAndShiftedBounds) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int count = 1; count <= 3; ++count) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const Problem p = footstep_problem(seed, 30, count, 0.3);
      const int n = p.size(), m = p.footstep_count(), nv = 2 * n + 2 * m;
      DenseSolver solver(n, {}, 3);
      ASSERT_EQ(solver.form(p), SolveStatus::solved);
      ASSERT_EQ(solver.hessian().rows(), nv);
      ASSERT_EQ(solver.constraint_matrix().rows(), nv);
      ASSERT_EQ(solver.constraint_matrix().cols(), nv);
      EXPECT_LT((solver.hessian() - solver.hessian().transpose()).cwiseAbs().maxCoeff(),
                1e-9 * solver.hessian().cwiseAbs().maxCoeff());
      for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd v(nv);
        for (int i = 0; i < nv; ++i) v(i) = (i < 2 * n ? 1.0 : 0.1) * normal(rng);
        const Solution s = simulate(p, v);
        const double condensed = 0.5 * v.dot(solver.hessian() * v) +
                                 solver.gradient().dot(v) + solver.constant();
        const double direct = objective(p, s);
        EXPECT_NEAR(condensed, direct, 1e-9 * std::max(1.0, std::abs(direct)))
            << "count " << count << " seed " << seed;
        const Eigen::VectorXd cv = solver.constraint_matrix() * v;
        for (int k = 1; k <= n; ++k) {
          const PreviewSample& q = p.preview[static_cast<std::size_t>(k - 1)];
          const Vector2 z = s.zmp(k) - p.support_shift(k, s.footstep_shift);
          const double c = std::cos(q.theta), sn = std::sin(q.theta);
          const Vector2 local(c * z.x() + sn * z.y(), -sn * z.x() + c * z.y());
          for (int a = 0; a < 2; ++a) {
            const int row = 2 * (k - 1) + a;
            EXPECT_NEAR(cv(row) - solver.constraint_lower()(row), local(a) - q.zmp_min(a),
                        1e-9 * std::max(1.0, std::abs(local(a))));
            EXPECT_NEAR(cv(row) - solver.constraint_upper()(row), local(a) - q.zmp_max(a),
                        1e-9 * std::max(1.0, std::abs(local(a))));
          }
        }
        for (int i = 0; i < m; ++i)
          for (int a = 0; a < 2; ++a) {
            const int row = 2 * n + 2 * i + a;
            EXPECT_DOUBLE_EQ(cv(row), s.footstep_shift(a, i));
            EXPECT_EQ(solver.constraint_lower()(row), p.footsteps[i].shift_min(a));
            EXPECT_EQ(solver.constraint_upper()(row), p.footsteps[i].shift_max(a));
          }
      }
    }
  }
}

// Footsteps whose shifts are pinned to 0 give the fixed-footstep solution.
TEST(DenseFootsteps, PinnedShiftsReproduceTheFixedProblem) {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    Problem p = footstep_problem(seed, 60, 2, 0.5);
    for (FootstepVariable& f : p.footsteps) f.shift_min = f.shift_max = Vector2::Zero();
    Problem fixed = p;
    fixed.footsteps.clear();
    for (auto& s : fixed.preview) s.footsteps = {};
    DenseSolver a(60), b(60);
    ASSERT_EQ(a.solve(p), SolveStatus::solved);
    ASSERT_EQ(b.solve(fixed), SolveStatus::solved);
    // (The refinement may leave rounding-sized shifts on the pinned bounds.)
    EXPECT_LE(a.solution().footstep_shift.cwiseAbs().maxCoeff(), 1e-15);
    const double scale = std::max(1.0, b.solution().jerk.cwiseAbs().maxCoeff());
    EXPECT_LT((a.solution().jerk - b.solution().jerk).cwiseAbs().maxCoeff(), 1e-8 * scale)
        << "seed " << seed;
    EXPECT_NEAR(a.info().objective, b.info().objective,
                1e-9 * std::max(1.0, std::abs(b.info().objective)));
    EXPECT_LE(compute_kkt_residuals(p, a.solution()).max_relative(), 1e-9);
  }
}

struct Tally {
  int solved = 0, shift_bounds_active = 0, rect_bounds_active = 0, moved = 0;
  double worst = 0.0;
};

void check_random(Tally& t, std::uint64_t seed, int n, int count, double push) {
  const Problem p = footstep_problem(seed, n, count, push);
  const std::string where = "seed " + std::to_string(seed) + " n " + std::to_string(n) +
                            " count " + std::to_string(count) + " push " + std::to_string(push);
  DenseSolver solver(n, {}, 3);
  ASSERT_EQ(solver.solve(p), SolveStatus::solved) << where << ": " << solver.info().message;
  const Solution& s = solver.solution();
  ASSERT_EQ(s.footstep_count(), count) << where;
  const KktResiduals r = compute_kkt_residuals(p, s);
  EXPECT_LE(r.max_relative(), 1e-9)
      << where << ": stat " << r.stationarity_relative << " dyn " << r.dynamics_relative
      << " viol " << r.bound_violation << " compl " << r.complementarity_relative;
  t.worst = std::max(t.worst, r.max_relative());
  ++t.solved;
  // The active set reports the multipliers' sides.
  const ActiveSet& as = solver.active_set();
  ASSERT_EQ(as.footsteps(), count) << where;
  for (int i = 0; i < count; ++i)
    for (int a = 0; a < 2; ++a) {
      const double nu = s.footstep_multiplier(a, i);
      const BoundState b = as.footstep(i, a);
      if (nu > 0.0) {
        EXPECT_EQ(b, BoundState::lower) << where;
      } else if (nu < 0.0) {
        EXPECT_EQ(b, BoundState::upper) << where;
      }
      if (b != BoundState::free) ++t.shift_bounds_active;
      if (std::abs(s.footstep_shift(a, i)) > 1e-6) ++t.moved;
    }
  t.rect_bounds_active += static_cast<int>(std::count_if(
      as.state.begin(), as.state.end(), [](BoundState b) { return b != BoundState::free; }));
  // s = 0 is feasible: the optimum is no worse than the fixed footsteps' one.
  Problem fixed = p;
  fixed.footsteps.clear();
  for (auto& q : fixed.preview) q.footsteps = {};
  DenseSolver reference(n);
  ASSERT_EQ(reference.solve(fixed), SolveStatus::solved) << where;
  EXPECT_LE(solver.info().objective,
            reference.info().objective + 1e-9 * std::max(1.0, reference.info().objective))
      << where;
  EXPECT_NEAR(solver.info().objective, objective(p, s), 1e-12 * std::max(1.0, objective(p, s)));
}

TEST(DenseFootsteps, RandomProblemsSatisfyKkt) {
  Tally t;
  for (int n : {10, 40, 75, 150})
    for (int count = 1; count <= 3; ++count)
      for (double push : {0.0, 0.5, 2.0})
        for (std::uint64_t seed = 0; seed < (n >= 150 ? 2u : 4u); ++seed)
          check_random(t, seed * 31 + static_cast<std::uint64_t>(n + count), n, count, push);
  std::printf("solved %d, worst relative KKT %.3g, shift bounds active %d, shifts moved %d, "
              "rectangle bounds active %d\n",
              t.solved, t.worst, t.shift_bounds_active, t.moved, t.rect_bounds_active);
  // The set exercises what it should: shifts at their bounds, and free nonzero ones.
  EXPECT_GT(t.shift_bounds_active, 20);
  EXPECT_GT(t.moved, t.shift_bounds_active);
  EXPECT_GT(t.rect_bounds_active, 100);
}

// A strong push: the shift of the next footstep runs into its bound (and the QP stays
// solvable, where the rectangle alone would need a larger step).
TEST(DenseFootsteps, StrongPushDrivesShiftToItsBound) {
  Problem p = test::straight_walk(75, 8, 0.1, 0.1, 0.02 * 1.0);
  for (auto& q : p.preview) q.T = 0.02;
  p.initial.velocity = {1.5, 0.4};
  p.footsteps.resize(2);
  for (FootstepVariable& f : p.footsteps) {
    f.weight = 100.0;
    f.shift_min = Vector2(-0.05, -0.05);
    f.shift_max = Vector2(0.08, 0.05);
  }
  for (int k = 1; k <= p.size(); ++k) {
    const int step = k / 8;  // straight_walk's footstep of sample k
    if (step == 1) p.preview[k - 1].footsteps[0] = {0, 1.0};
    if (step >= 2) p.preview[k - 1].footsteps[0] = {1, 1.0};
  }
  ASSERT_TRUE(check_problem(p).ok) << check_problem(p).message;
  DenseSolver solver(75, {}, 2);
  ASSERT_EQ(solver.solve(p), SolveStatus::solved) << solver.info().message;
  const Solution& s = solver.solution();
  EXPECT_LE(compute_kkt_residuals(p, s).max_relative(), 1e-9);
  // Pushed forward: the first adapted footstep goes to its forward limit, multiplier < 0.
  EXPECT_NEAR(s.footstep_shift(0, 0), 0.08, 1e-12);
  EXPECT_LT(s.footstep_multiplier(0, 0), 0.0);
  EXPECT_EQ(solver.active_set().footstep(0, 0), BoundState::upper);
  EXPECT_GT(s.footstep_shift(1, 0), 0.0);  // and to the left, as pushed
}

TEST(DenseFootsteps, CapacityAndArguments) {
  const Problem p = footstep_problem(1, 20, 3, 0.2);
  DenseSolver small(20, {}, 2);
  EXPECT_EQ(small.footstep_capacity(), 2);
  EXPECT_EQ(small.solve(p), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(small.info().message).find("footsteps.size = 3"), std::string::npos)
      << small.info().message;
  DenseSolver none(20, {}, 0);
  EXPECT_EQ(none.solve(p), SolveStatus::invalid_problem);
  EXPECT_EQ(DenseSolver(20).footstep_capacity(), DenseSolver::kDefaultFootsteps);
  EXPECT_THROW(DenseSolver(20, {}, -1), std::invalid_argument);
  EXPECT_THROW(DenseSolver(20, {}, ProblemLimits{}.max_footsteps + 1), std::invalid_argument);
  // A bad share is reported by check_problem's message.
  Problem bad = p;
  bad.preview[5].footsteps[0] = {7, 1.0};
  DenseSolver solver(20, {}, 3);
  EXPECT_EQ(solver.solve(bad), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("footsteps[0].index"), std::string::npos)
      << solver.info().message;
  // And the solver recovers on the next good problem, with fewer footsteps.
  ASSERT_EQ(solver.solve(footstep_problem(2, 20, 1, 0.2)), SolveStatus::solved);
  EXPECT_EQ(solver.solution().footstep_count(), 1);
  ASSERT_EQ(solver.solve(random_problem(3, RandomProblemOptions{20})), SolveStatus::solved);
  EXPECT_EQ(solver.solution().footstep_count(), 0);
  EXPECT_EQ(solver.active_set().footsteps(), 0);
}

TEST(DenseFootsteps, SolveAllocatesNothing) {
#if ZMPC_COUNTING_MALLOC
  DenseSolver solver(75, {}, 3);
  const Problem first = footstep_problem(1, 75, 3, 1.0), second = footstep_problem(2, 75, 3, 1.0);
  ASSERT_EQ(solver.solve(first), SolveStatus::solved);  // sizes the Solution
  test::start_counting_malloc();
  const SolveStatus status = solver.solve(second);
  const long allocations = test::stop_counting_malloc();
  ASSERT_EQ(status, SolveStatus::solved);
  EXPECT_EQ(allocations, 0);
  // The counter works: a direct malloc is seen (volatile: the call is not elided).
  test::start_counting_malloc();
  void* volatile block = std::malloc(64);
  const long seen = test::stop_counting_malloc();
  std::free(block);
  EXPECT_EQ(seen, 1);
#else
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#endif
}

}  // namespace
}  // namespace zmpc
