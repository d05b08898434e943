// Triage: the problem that the solvers target decodes from a fuzz input, as the JSON of
// `zmpc solve` (any problem, even one that check_problem rejects, is written), so that a
// finding reproduces with `zmpc solve --solver as|dense|ip FILE`.
// Usage: solver_input_to_json INPUT > problem.json

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "zmpc/io/problem_json.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s INPUT\n", argv[0]);
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[1]);
    return 2;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>()};
  const zmpc::Problem p = zmpc::fuzz::solver_problem(
      reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  const zmpc::ProblemError e = zmpc::check_problem(p);
  if (!e.ok) std::fprintf(stderr, "check_problem: %s\n", e.message);
  std::printf("%s\n", zmpc::problem_to_json(p).c_str());
  return 0;
}
