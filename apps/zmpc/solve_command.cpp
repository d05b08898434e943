// `zmpc solve`: one problem (JSON) in, its solution (JSON) out. docs/io.md.

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc::cli {
namespace {

struct SolveOptions {
  std::string input = "-";
  std::string output;         // empty or "-": standard output
  std::string solver = "as";
  std::string mode;           // empty: the solver's default
  int max_iterations = 0;     // 0: the solver's default
  bool compact = false;
};

/// What a solver leaves: the solution, its info, and its message (copied: info.message may
/// point into the solver's memory).
struct SolverRun {
  Solution solution;
  SolveInfo info;
  std::string message;
};

void run_active_set(const Problem& problem, const SolveOptions& options, SolverRun& run) {
  ActiveSetSettings settings;  // defaults, cold start
  if (options.mode == "approximate") settings.mode = ActiveSetSettings::Mode::approximate;
  if (options.max_iterations > 0) settings.max_iterations = options.max_iterations;
  ActiveSetSolver solver(problem.size(), settings,
                         std::min(problem.footstep_count(), kMaxActiveSetFootsteps));
  solver.solve(problem);
  run.solution = solver.solution();
  run.info = solver.info();
  run.message = run.info.message != nullptr ? run.info.message : "";
}

void run_dense(const Problem& problem, const SolveOptions&, SolverRun& run) {
  DenseSolver solver(problem.size());  // condensed formulation + Goldfarb-Idnani
  solver.solve(problem);
  run.solution = solver.solution();
  run.info = solver.info();
  run.message = run.info.message != nullptr ? run.info.message : "";
}

void run_interior_point(const Problem& problem, const SolveOptions& options, SolverRun& run) {
  InteriorPointSettings settings;  // defaults (primal-dual, tight), cold start
  if (options.mode == "barrier") settings.method = InteriorPointSettings::Method::barrier;
  if (options.max_iterations > 0) settings.max_iterations = options.max_iterations;
  InteriorPointSolver solver(problem.size(), settings,
                             std::min(problem.footstep_count(), kMaxActiveSetFootsteps));
  solver.solve(problem);
  run.solution = solver.solution();
  run.info = solver.info();
  run.message = run.info.message != nullptr ? run.info.message : "";
}

using SolveFunction = void (*)(const Problem&, const SolveOptions&, SolverRun&);

/// The solvers, one line each; solve == nullptr: named but not written yet.
struct SolverEntry {
  const char* name;
  const char* description;
  SolveFunction solve;
  const char* modes;  // the values of --mode, first the default; nullptr: none
  bool takes_max_iterations;
};

constexpr SolverEntry kSolvers[] = {
    {"as", "exact primal active set (ActiveSetSolver), the default", run_active_set,
     "exact, approximate", true},
    {"ip", "interior point (InteriorPointSolver)", run_interior_point, "primal-dual, barrier",
     true},
    {"dense", "dense condensed formulation, Goldfarb-Idnani (the paper's baseline)", run_dense,
     nullptr, false},
};

std::string available_solvers() {
  std::string list;
  for (const SolverEntry& s : kSolvers)
    if (s.solve != nullptr) list += (list.empty() ? "" : ", ") + std::string(s.name);
  return list;
}

const SolverEntry& find_solver(const std::string& name) {
  for (const SolverEntry& s : kSolvers) {
    if (name != s.name) continue;
    if (s.solve == nullptr)
      throw std::invalid_argument("--solver " + name + ": " + s.description +
                                  " is not available yet (available: " +
                                  available_solvers() + ")");
    return s;
  }
  throw std::invalid_argument("--solver " + name + ": unknown solver (available: " +
                              available_solvers() + ")");
}

/// Whether name is one of the items of a ", "-separated list.
bool is_listed(const std::string& name, const std::string& list) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = list.find(", ", start);
    if (list.compare(start, end == std::string::npos ? std::string::npos : end - start,
                     name) == 0)
      return true;
    if (end == std::string::npos) return false;
    start = end + 2;
  }
}

void write_stdout(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() ||
      std::fflush(stdout) != 0)
    throw std::runtime_error(std::string("<stdout>: cannot write: ") + std::strerror(errno));
}

void run_solve(const SolveOptions& options) {
  const SolverEntry& entry = find_solver(options.solver);
  if (!options.mode.empty()) {
    if (entry.modes == nullptr)
      throw std::invalid_argument("--mode " + options.mode + ": --solver " + entry.name +
                                  " has no modes");
    if (!is_listed(options.mode, entry.modes))
      throw std::invalid_argument("--mode " + options.mode + ": unknown mode of --solver " +
                                  entry.name + " (available: " + entry.modes + ")");
  }
  if (options.max_iterations > 0 && !entry.takes_max_iterations)
    throw std::invalid_argument("--max-iterations: --solver " + std::string(entry.name) +
                                " has no iteration limit");
  const Problem problem = read_problem_file(options.input);

  SolverRun run;
  entry.solve(problem, options, run);
  run.info.message = run.message.c_str();
  const std::string text =
      solution_to_json(problem, run.solution, run.info, entry.name, options.compact ? -1 : 2);
  if (options.output.empty() || options.output == "-")
    write_stdout(text);
  else
    write_text_file(options.output, text);

  if (run.info.status != SolveStatus::solved) {
    const std::string name = options.input == "-" ? "<stdin>" : options.input;
    throw CommandFailure(kExitUnsolved, name + ": solver " + entry.name +
                                            " ended with status " +
                                            to_string(run.info.status) +
                                            (run.message.empty() ? "" : ": " + run.message));
  }
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto options = std::make_shared<SolveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Solve one walking QP read as JSON and write its solution as JSON. Exit code 0: solved; "
      "1: the solver did not reach status solved (the solution is still written); 2: bad "
      "input.");
  cmd->add_option("file", options->input, "Problem file (JSON); - reads standard input")
      ->capture_default_str();
  cmd->add_option("-o,--output", options->output,
                  "Write the solution here (atomically, via FILE.tmp) instead of stdout");
  cmd->add_option("--solver", options->solver, "Solver: as (default), ip, dense")
      ->capture_default_str();
  cmd->add_option("--mode", options->mode,
                  "Active-set mode: exact (default) or approximate (the paper's Algorithm 1); "
                  "interior-point mode: primal-dual (default) or barrier (the paper's)");
  cmd->add_option("--max-iterations", options->max_iterations,
                  "Iteration limit (default: the solver's); a solve that reaches it exits 1")
      ->check(CLI::Range(1, 1000000000));
  cmd->add_flag("--compact", options->compact, "Write the solution on one line");
  cmd->callback([options] { run_solve(*options); });
}

}  // namespace zmpc::cli
