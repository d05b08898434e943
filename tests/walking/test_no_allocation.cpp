// The control loop allocates nothing once warmed up: the preview builder and a whole
// WalkSimulation::step (build, hot-started solve, KKT check, integration). The global
// operator new is replaced by a counting one.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"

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

namespace zmpc::walking {
namespace {

std::string example(const char* name) {
  return std::string(ZMPC_EXAMPLES_DIR) + "/" + name + ".yaml";
}

TEST(WalkingNoAllocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(WalkingNoAllocation, PreviewBuild) {
  for (const char* name : {"straight", "nonuniform", "variable_height"}) {
    const Scenario s = load_scenario(example(name));
    const WalkPlan plan = s.plan();
    PreviewBuilder builder(s.preview, s.control_period);
    Problem p;
    CoMState state;
    builder.build(plan, s.height, 0, state, p);  // sizes the problem
    const long before = g_allocations.load();
    for (Tick t = 0; t < plan.end() + 1000000; t += s.control_period)
      builder.build(plan, s.height, t, state, p);
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
  }
}

TEST(WalkingNoAllocation, ControlSteps) {
  // push/adaptive_7.0: footstep adaptation (variables appear, freeze and carry the plan).
  for (const char* name : {"straight", "fast_control", "push", "push/adaptive_7.0"}) {
    const Scenario s = load_scenario(example(name));
    WalkSimulation sim(s);
    TickRecord tick;
    SolveRecord qp;
    for (int i = 0; i < 3; ++i) sim.step(tick, qp);  // warm-up
    const long before = g_allocations.load();
    int steps = 0;
    while (!sim.finished()) {
      sim.step(tick, qp);
      ++steps;
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << name << ", " << steps << " steps";
    EXPECT_EQ(sim.summary().failures, 0);
  }
}

}  // namespace
}  // namespace zmpc::walking
