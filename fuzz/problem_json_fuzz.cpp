// libFuzzer target: the JSON problem reader of `zmpc solve` (zmpc::problem_from_json).
// Any text either throws std::invalid_argument with a one-line message, or gives a problem
// that check_problem accepts, that the writer round-trips bit for bit, and that the
// active-set solver handles (check_outcome) when it is small.

#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc::fuzz {
namespace {

constexpr const char* kTarget = "problem_json";

bool same(const Vector2& a, const Vector2& b) {
  return std::memcmp(a.data(), b.data(), 2 * sizeof(double)) == 0;
}
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same(const Problem& a, const Problem& b) {
  if (!same(a.weights.zmp, b.weights.zmp) || !same(a.weights.velocity, b.weights.velocity) ||
      !same(a.weights.acceleration, b.weights.acceleration) ||
      !same(a.weights.jerk, b.weights.jerk) || !same(a.initial.h, b.initial.h) ||
      !same(a.initial.zmp, b.initial.zmp) || !same(a.initial.velocity, b.initial.velocity) ||
      !same(a.initial.acceleration, b.initial.acceleration) || a.size() != b.size())
    return false;
  for (std::size_t i = 0; i < a.preview.size(); ++i) {
    const PreviewSample &x = a.preview[i], &y = b.preview[i];
    if (!same(x.T, y.T) || !same(x.h, y.h) || !same(x.theta, y.theta) ||
        !same(x.zmp_ref, y.zmp_ref) || !same(x.zmp_min, y.zmp_min) ||
        !same(x.zmp_max, y.zmp_max))
      return false;
  }
  return true;
}

}  // namespace

int problem_json(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Problem p;
  try {
    p = problem_from_json(text);
  } catch (const std::invalid_argument& e) {
    const std::string_view message = e.what();
    require(!message.empty(), kTarget, "empty error message");
    require(message.find('\n') == std::string_view::npos, kTarget,
            "error message of more than one line", static_cast<double>(message.size()));
    return 0;
  }
  const ProblemError error = check_problem(p);
  require(error.ok, kTarget, "the reader accepted a problem that check_problem rejects");
  for (int indent : {-1, 2}) {
    const std::string written = problem_to_json(p, indent);
    require(same(problem_from_json(written), p), kTarget, "write/read round trip differs",
            indent);
  }
  if (p.size() <= 64) {
    ActiveSetSolver solver(p.size());
    const SolveStatus status = solver.solve(p);
    Expect expect;
    expect.regularization = solver.settings().regularization;
    check_outcome(kTarget, p, status, solver.solution(), expect);
    const std::string out = solution_to_json(p, solver.solution(), solver.info(), "as");
    require(!out.empty(), kTarget, "empty solution JSON");
  }
  return 0;
}

}  // namespace zmpc::fuzz

#ifndef ZMPC_FUZZ_NO_ENTRY
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return zmpc::fuzz::problem_json(data, size);
}
#endif
