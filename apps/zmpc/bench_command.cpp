// `zmpc bench [--quick] [--out DIR] [--repeat R]`: the paper's comparison (Sec. VI, Fig. 1)
// and its scaling claims, every solver on the same QP sequences; bench.json, a printed
// table and plots. docs/bench.md.
//
// Exit codes: 0 done (the figures are results, whatever they show), 1 a solver disagreed with
// the exact active set on some QP (bench.json is still written), 2 bad usage or unwritable
// output.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "zmpc/bench/report.hpp"
#include "zmpc/bench/runner.hpp"
#include "zmpc/bench/solvers.hpp"
#include "zmpc/solvers/dense.hpp"

extern char** environ;

namespace zmpc::cli {
namespace {

constexpr int kPlotNoMatplotlib = 3;  // tools/plot_bench.py's exit code without matplotlib

struct BenchCliOptions {
  bench::BenchOptions bench;
  std::string out = "zmpc-bench";
  std::string python = "/usr/bin/python3";
  std::string plot_script;
  bool no_plots = false;
  bool quiet = false;
};

/// Warnings of the run: printed at the end when it exits 0, folded into the one error line
/// otherwise.
using Warnings = std::vector<std::string>;

/// --sizes against what the selected solvers take: the dense solver (the cubic baseline)
/// allocates its condensed QP up front and takes at most DenseSolver::kMaxSamples samples.
void check_sizes(const bench::BenchOptions& b) {
  std::string dense, others;
  for (const bench::SolverSpec& s : bench::solver_table()) {
    const bool selected =
        b.solvers.empty() ? s.by_default
                          : std::find(b.solvers.begin(), b.solvers.end(), s.name) !=
                                b.solvers.end();
    if (selected && s.cubic && dense.empty()) dense = s.name;
    if (selected && !s.cubic) others += (others.empty() ? "" : ",") + s.name;
  }
  if (dense.empty()) return;
  for (const int n : b.sizes)
    if (n > DenseSolver::kMaxSamples)
      throw std::invalid_argument(
          "--sizes " + std::to_string(n) + ": the " + dense + " solver takes at most N = " +
          std::to_string(DenseSolver::kMaxSamples) +
          " (DenseSolver::kMaxSamples); leave it out with --solvers" +
          (others.empty() ? std::string() : " " + others) + ", or use smaller sizes");
}

/// Runs `python script dir`; plotting problems are warnings, never errors.
void make_plots(const BenchCliOptions& o, Warnings& warnings) {
  auto warn = [&](const std::string& message) { warnings.push_back(message); };
  const std::string script = bench::find_bench_plot_script(o.plot_script);
  if (script.empty()) {
    warn("plots skipped: tools/plot_bench.py not found (use --plot-script or "
         "$ZMPC_BENCH_PLOT_SCRIPT)");
    return;
  }
  if (::access(o.python.c_str(), X_OK) != 0) {
    warn("plots skipped: " + o.python + " not found");
    return;
  }
  std::vector<std::string> args = {o.python, script, o.out};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  std::fflush(stdout);
  std::fflush(stderr);
  if (::posix_spawn(&pid, o.python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    warn("plots skipped: cannot run " + o.python);
    return;
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    warn("plots skipped: the plot script did not finish");
    return;
  }
  const int code = WEXITSTATUS(status);
  if (code == kPlotNoMatplotlib)
    warn("plots skipped: matplotlib is not available to " + o.python);
  else if (code != 0)
    warn("plots incomplete: " + script + " exited with code " + std::to_string(code));
}

void run(BenchCliOptions& o) {
  if (!o.quiet) o.bench.progress = [](const std::string& line) {
    std::fprintf(stderr, "zmpc bench: %s\n", line.c_str());
  };
  check_sizes(o.bench);
  bench::check_bench_outputs(o.out);  // before minutes of benchmarking, not after
  const bench::BenchResult result = bench::run_bench(o.bench);  // invalid options: exit 2
  const std::string path = bench::write_bench_json(result, o.out);
  Warnings warnings;
  if (!o.no_plots) make_plots(o, warnings);
  if (!o.quiet) {
    std::fputs(bench::bench_table(result).c_str(), stdout);
    std::printf("outputs in %s (bench.json%s)\n", o.out.c_str(),
                o.no_plots ? "" : ", fig1.png, scaling.png, scenarios.png");
    std::fflush(stdout);
  }
  std::string disagree;
  auto check = [&](const bench::SequenceResult& s) {
    for (const bench::SolverResult& r : s.solvers)
      if (!r.agrees && disagree.empty())
        disagree = r.solver + " on " + s.setup.scenario + " N = " + std::to_string(s.setup.samples) +
                   (r.first_failure.empty() ? "" : " (" + r.first_failure + ")");
  };
  check(result.walk);
  for (const auto& s : result.sweep) check(s);
  for (const auto& s : result.scenarios) check(s);
  if (!disagree.empty()) {
    std::string message = "a solver disagrees with the exact active set: " + disagree +
                          " (see " + path + ")";
    for (const std::string& w : warnings) message += "; " + w;
    throw CommandFailure(kExitUnsolved, message);
  }
  for (const std::string& w : warnings)
    std::fprintf(stderr, "zmpc bench: warning: %s\n", printable_message(w).c_str());
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Reproduce the paper's comparison (Sec. VI, Fig. 1): every solver on the same walk, the "
      "scaling sweep over N, nonuniform T and varying height; writes bench.json and plots "
      "into --out and prints the tables (docs/bench.md).");
  cmd->add_flag("--quick", options->bench.quick,
                "a short walk, 3 passes, the dense solver capped harder (under a minute)");
  cmd->add_option("-o,--out", options->out, "output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("-r,--repeat", options->bench.repeats,
                  "passes over each sequence (default 5, 3 with --quick)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--sizes", options->bench.sizes, "N of the scaling sweep (increasing)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--solvers", options->bench.solvers,
                  "solvers to run, comma separated, of " + bench::solver_names() +
                      " (default: all but as-cold-one-by-one, as-hot-unchecked, ip-paper)")
      ->delimiter(',');
  cmd->add_option("--steps", options->bench.steps, "steps of the walk (default 10, 3 with --quick)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("!--no-scenarios", options->bench.scenarios,
                "skip the nonuniform-T / varying-height comparison");
  cmd->add_flag("--no-plots", options->no_plots, "do not run the plotting script");
  cmd->add_option("--plot-script", options->plot_script,
                  "path of tools/plot_bench.py (default: found automatically)");
  cmd->add_option("--python", options->python, "Python interpreter for the plots")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", options->quiet, "no progress and no table");
  cmd->callback([options] { run(*options); });
}

}  // namespace zmpc::cli
