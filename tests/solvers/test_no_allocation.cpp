// solve() allocates nothing: the global operator new is replaced by a counting one
// (tests/support/counting_new.cpp), and the count is compared before and after solves (cold
// and hot) on a warmed-up solver.
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "random_problem.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

TEST(NoAllocation, CounterSeesAllocations) {  // the instrument itself works
  // Direct calls of every form (a new-expression's pair may be elided by the optimiser).
  const long before = test::allocation_count();
  ::operator delete(::operator new(8));
  ::operator delete[](::operator new[](8));
  ::operator delete(::operator new(64, std::align_val_t{64}), std::align_val_t{64});
  ::operator delete(::operator new(8, std::nothrow), std::nothrow);
  EXPECT_EQ(test::allocation_count() - before, 4);
}

TEST(NoAllocation, ActiveSetSolveColdAndHot) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  o.push = 0.3;
  const Problem p1 = test::random_problem(11, o), p2 = test::random_problem(12, o);
  ActiveSetSolver solver(100);  // capacity above N
  ActiveSet guess;
  guess.reset(100);
  Solution previous;
  ASSERT_EQ(solver.solve(p1), SolveStatus::solved);  // warm-up: sizes the solution to N
  previous = solver.solution();
  guess = solver.active_set();
  guess.shift(1, o.samples);

  const long before = test::allocation_count();
  EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
  EXPECT_EQ(solver.solve(p1, guess, &previous), SolveStatus::solved);
  EXPECT_GT(solver.info().iterations, 0);
  EXPECT_EQ(test::allocation_count() - before, 0);
}

// A refinement tolerance that every EQP exceeds: the first solve of a solver defers the
// measure of its EQPs, each one refines, and the solve is done again (ActiveSetSettings::
// check_kkt, docs/formulation.md Sec. 5.3). Capacity N: the solution is sized already.
TEST(NoAllocation, ActiveSetSolveDoneAgain) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  const Problem p = test::random_problem(13, o);
  ActiveSetSolver reference(o.samples);
  ASSERT_EQ(reference.solve(p), SolveStatus::solved);
  const ActiveSet optimum = reference.active_set(), none;
  ActiveSetSettings settings;
  settings.refinement_tolerance = 1e-300;
  for (const ActiveSet* guess : {&optimum, &none}) {
    ActiveSetSolver solver(o.samples, settings);
    const long before = test::allocation_count();
    EXPECT_EQ(solver.solve(p, *guess), SolveStatus::solved);
    EXPECT_EQ(test::allocation_count() - before, 0);
  }
}

TEST(NoAllocation, InteriorPointSolveColdAndWarm) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  o.push = 0.3;
  const Problem p1 = test::random_problem(11, o), p2 = test::random_problem(12, o);
  for (const InteriorPointSettings& settings :
       {InteriorPointSettings::tight(), InteriorPointSettings::paper_barrier()}) {
    InteriorPointSolver solver(100, settings);  // capacity above N
    ASSERT_EQ(solver.solve(p1), SolveStatus::solved);  // warm-up: sizes the solution to N
    const Solution previous = solver.solution();

    const long before = test::allocation_count();
    EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
    EXPECT_EQ(solver.solve(p1, previous), SolveStatus::solved);
    EXPECT_GT(solver.info().iterations, 0);
    EXPECT_EQ(test::allocation_count() - before, 0);
  }
}

// A long preview (10 s, T = 0.1 s), whose cold start is the bounded start of eq. IP.27 (the
// centre start's states reach 1e47 there): its EQP rounds allocate nothing either. The second
// problem, a different walk phase, also takes that start.
TEST(NoAllocation, InteriorPointBoundedStart) {
  const Problem p1 = test::straight_walk(100, 8, 0.1, 0.1, 0.1, 0);
  const Problem p2 = test::straight_walk(100, 8, 0.1, 0.1, 0.1, 3);
  for (const InteriorPointSettings& settings :
       {InteriorPointSettings::tight(), InteriorPointSettings::paper_barrier()}) {
    InteriorPointSolver solver(120, settings);
    ASSERT_EQ(solver.solve(p1), SolveStatus::solved) << solver.info().message;
    const long before = test::allocation_count();
    EXPECT_EQ(solver.solve(p2), SolveStatus::solved) << solver.info().message;
    EXPECT_EQ(solver.solve(p1), SolveStatus::solved) << solver.info().message;
    EXPECT_EQ(test::allocation_count() - before, 0);
  }
}

// With footstep variables (the bordered Newton system, docs/interior_point.md Sec. 7): cold,
// warm (shifts and their multipliers from the guess), and a zero-width shift range.
TEST(NoAllocation, InteriorPointSolveWithFootsteps) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  o.push = 0.5;
  const Problem p1 = test::with_random_footsteps(test::random_problem(11, o), 11, 3);
  const Problem p2 = test::with_random_footsteps(test::random_problem(12, o), 12, 3);
  Problem p3 = p2;
  p3.footsteps[1].shift_min.setZero(), p3.footsteps[1].shift_max.setZero();
  for (const InteriorPointSettings& settings :
       {InteriorPointSettings::tight(), InteriorPointSettings::paper_barrier()}) {
    InteriorPointSolver solver(100, settings, 4);  // capacities above N and the footsteps
    ASSERT_EQ(solver.solve(p1), SolveStatus::solved);  // warm-up: sizes the solution
    const Solution previous = solver.solution();

    const long before = test::allocation_count();
    EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
    EXPECT_EQ(solver.solve(p1, previous), SolveStatus::solved);
    EXPECT_EQ(solver.solve(p3), SolveStatus::solved);
    EXPECT_GT(solver.info().iterations, 0);
    EXPECT_EQ(test::allocation_count() - before, 0);
  }
}

TEST(NoAllocation, DenseSolve) {
  test::RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  o.push = 0.3;
  const Problem p1 = test::random_problem(11, o), p2 = test::random_problem(12, o);
  DenseSolver solver(100);  // capacity above N
  ASSERT_EQ(solver.solve(p1), SolveStatus::solved);  // warm-up: sizes the solution to N

  const long before = test::allocation_count();
  EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
  EXPECT_GT(solver.info().active_set_size, 0);
  EXPECT_EQ(solver.solve(p1), SolveStatus::solved);
  EXPECT_EQ(test::allocation_count() - before, 0);
}

}  // namespace
}  // namespace zmpc
