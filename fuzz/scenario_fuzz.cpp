// libFuzzer target: the YAML scenario reader of `zmpc walk` (zmpc::walking::parse_scenario).
// Any text either throws std::invalid_argument with one line that starts with the source
// name, or gives a scenario whose plan builds and whose preview windows (at the start, in
// the middle and after the end of the plan) are valid problems; the first QP is solved and
// checked (check_outcome) when the preview is short.

#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/scenario.hpp"

namespace zmpc::fuzz {
namespace {

constexpr const char* kTarget = "scenario";

}  // namespace

int scenario(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using namespace zmpc::walking;
  Scenario sc;
  try {
    sc = parse_scenario(text, "fuzz.yaml");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    require(message.rfind("fuzz.yaml", 0) == 0, kTarget, "error message without the source");
    require(message.find('\n') == std::string::npos, kTarget,
            "error message of more than one line", static_cast<double>(message.size()));
    return 0;
  }
  // Parsing validated everything: nothing below may throw.
  const WalkPlan plan = sc.plan();
  PreviewBuilder builder(sc.preview, sc.control_period);
  Problem p;
  p.weights = sc.weights;
  const Tick end = plan.end();
  const Tick dt = sc.control_period;
  // At rest over the centre of the support, as WalkSimulation starts.
  for (Tick t : {Tick{0}, end / 2 / dt * dt, end + dt}) {
    const Vector2 c = plan.support(t).centre;
    CoMState state;
    state.x(0) = c.x();
    state.y(0) = c.y();
    builder.build(plan, sc.height, t, state, p);
    const ProblemError error = check_problem(p);
    require(error.ok, kTarget, "a preview window of a valid scenario is invalid",
            static_cast<double>(t));
    if (t == 0 && p.size() <= 200) {
      ActiveSetSolver solver(p.size(), sc.solver.active_set);
      const SolveStatus status = solver.solve(p);
      Expect expect;
      expect.approximate = sc.solver.active_set.mode == ActiveSetSettings::Mode::approximate;
      expect.regularization = sc.solver.active_set.regularization;
      check_outcome(kTarget, p, status, solver.solution(), expect);
    }
  }
  return 0;
}

}  // namespace zmpc::fuzz

#ifndef ZMPC_FUZZ_NO_ENTRY
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return zmpc::fuzz::scenario(data, size);
}
#endif
