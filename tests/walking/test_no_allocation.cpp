// The control loop allocates nothing once warmed up: the preview builder and a whole
// WalkSimulation::step (build, hot-started solve, KKT check, integration). The global
// operator new is replaced by a counting one (tests/support/counting_new.cpp).
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"

namespace zmpc::walking {
namespace {

std::string example(const char* name) {
  return std::string(ZMPC_EXAMPLES_DIR) + "/" + name + ".yaml";
}

TEST(WalkingNoAllocation, CounterSeesAllocations) {  // the instrument itself works
  // Direct calls of every form (a new-expression's pair may be elided by the optimiser).
  const long before = test::allocation_count();
  ::operator delete(::operator new(8));
  ::operator delete[](::operator new[](8));
  ::operator delete(::operator new(64, std::align_val_t{64}), std::align_val_t{64});
  ::operator delete(::operator new(8, std::nothrow), std::nothrow);
  EXPECT_EQ(test::allocation_count() - before, 4);
}

TEST(WalkingNoAllocation, PreviewBuild) {
  for (const char* name : {"straight", "nonuniform", "variable_height"}) {
    const Scenario s = load_scenario(example(name));
    const WalkPlan plan = s.plan();
    PreviewBuilder builder(s.preview, s.control_period);
    Problem p;
    CoMState state;
    builder.build(plan, s.height, 0, state, p);  // sizes the problem
    const long before = test::allocation_count();
    for (Tick t = 0; t < plan.end() + 1000000; t += s.control_period)
      builder.build(plan, s.height, t, state, p);
    EXPECT_EQ(test::allocation_count() - before, 0) << name;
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
    const long before = test::allocation_count();
    int steps = 0;
    while (!sim.finished()) {
      sim.step(tick, qp);
      ++steps;
    }
    EXPECT_EQ(test::allocation_count() - before, 0) << name << ", " << steps << " steps";
    EXPECT_EQ(sim.summary().failures, 0);
  }
}

}  // namespace
}  // namespace zmpc::walking
