// `zmpc solve`: one problem (JSON) in, its solution (JSON) out. docs/io.md.

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/io/solve.hpp"

namespace zmpc::cli {
namespace {

struct SolveOptions {
  std::string input = "-";
  std::string output;         // empty or "-": standard output
  std::string solver = "as";
  std::string mode;           // empty: the solver's default
  int max_iterations = 0;     // 0: the solver's default
  bool no_guess = false;
  bool compact = false;
};

const SolverEntry& find_solver(const std::string& name) {
  const SolverEntry* s = find_solver_entry(name);
  if (s == nullptr)
    throw std::invalid_argument("--solver " + name + ": unknown solver (available: " +
                                available_solvers() + ")");
  if (s->solve == nullptr)
    throw std::invalid_argument("--solver " + name + ": " + s->description +
                                " is not available yet (available: " + available_solvers() +
                                ")");
  return *s;
}

void write_stdout(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() ||
      std::fflush(stdout) != 0)
    throw std::runtime_error(std::string("<stdout>: cannot write: ") + std::strerror(errno));
}

/// -o FILE. A regular file (or none yet) is replaced atomically through FILE.tmp
/// (write_text_file); through a symbolic link, the regular file it points to is, and the
/// link stays. Anything else (a FIFO, a device such as /dev/null, a dangling link) is opened
/// and written as it is, so that it stays what it is: renaming FILE.tmp over it would put a
/// regular file in its place.
void write_output(const std::string& path, const std::string& text) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT)
      throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    write_text_file(path, text);
    return;
  }
  if (S_ISREG(st.st_mode)) {
    write_text_file(path, text);
    return;
  }
  if (S_ISLNK(st.st_mode)) {
    char* resolved = ::realpath(path.c_str(), nullptr);
    const std::string target = resolved != nullptr ? resolved : "";
    std::free(resolved);
    if (!target.empty() && ::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
      write_text_file(target, text);
      return;
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  const bool ok =
      std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
  const int error = errno;
  if (std::fclose(f) != 0 || !ok)
    throw std::runtime_error(path + ": cannot write: " + std::strerror(ok ? errno : error));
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
  if (options.no_guess && !entry.takes_guess)
    throw std::invalid_argument("--no-guess: --solver " + std::string(entry.name) +
                                " has no cold-start guess");
  const Problem problem = read_problem_file(options.input);

  SolveRequest request;
  request.mode = options.mode;
  request.max_iterations = options.max_iterations;
  request.guess_violation_peaks = !options.no_guess;
  SolverRun run;
  entry.solve(problem, request, run);
  run.info.message = run.message.c_str();
  const std::string text =
      solution_to_json(problem, run.solution, run.info, entry.name, options.compact ? -1 : 2);
  if (options.output.empty() || options.output == "-")
    write_stdout(text);
  else
    write_output(options.output, text);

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
                  "Write the solution here instead of stdout (a regular file is replaced "
                  "atomically, via FILE.tmp; a FIFO or device is written as it is)");
  cmd->add_option("--solver", options->solver, "Solver: as (default), ip, dense")
      ->capture_default_str();
  cmd->add_option("--mode", options->mode,
                  "Active-set mode: exact (default) or approximate (the paper's Algorithm 1); "
                  "interior-point mode: primal-dual (default) or barrier (the paper's)");
  cmd->add_option("--max-iterations", options->max_iterations,
                  "Iteration limit (default: the solver's); a solve that reaches it exits 1")
      ->check(CLI::Range(1, 1000000000));
  cmd->add_flag("--no-guess", options->no_guess,
                "Active set: add one bound per iteration from the feasible start instead of "
                "guessing the violation peaks (guess_violation_peaks = false)");
  cmd->add_flag("--compact", options->compact, "Write the solution on one line");
  cmd->callback([options] { run_solve(*options); });
}

}  // namespace zmpc::cli
