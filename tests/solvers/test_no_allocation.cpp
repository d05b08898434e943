// solve() allocates nothing: the global operator new is replaced by a counting one, and
// the count is compared before and after solves (cold and hot) on a warmed-up solver.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "random_problem.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace zmpc {
namespace {

TEST(NoAllocation, CounterSeesAllocations) {  // the instrument itself works
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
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

  const long before = g_allocations.load();
  EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
  EXPECT_EQ(solver.solve(p1, guess, &previous), SolveStatus::solved);
  EXPECT_GT(solver.info().iterations, 0);
  EXPECT_EQ(g_allocations.load() - before, 0);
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

    const long before = g_allocations.load();
    EXPECT_EQ(solver.solve(p2), SolveStatus::solved);
    EXPECT_EQ(solver.solve(p1, previous), SolveStatus::solved);
    EXPECT_GT(solver.info().iterations, 0);
    EXPECT_EQ(g_allocations.load() - before, 0);
  }
}

}  // namespace
}  // namespace zmpc
