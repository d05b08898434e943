// `zmpc walk SCENARIO.yaml --out DIR`: a closed-loop walk, one QP per control step, with
// its CSV/JSON outputs and plots. docs/walking.md.
//
// Exit codes: 0 the walk reached the end of its plan (QP failures, if any, are reported
// and counted in summary.json), 2 bad input or unwritable output (stdout included), 3 the
// walk fell. A non-zero exit prints one line on stderr, the warnings folded into it.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "zmpc/io/problem_json.hpp"
#include "zmpc/walking/report.hpp"
#include "zmpc/walking/scenario.hpp"

extern char** environ;

namespace zmpc::cli {
namespace {

constexpr int kExitFell = 3;
constexpr int kPlotNoMatplotlib = 3;  // tools/plot_walk.py's exit code without matplotlib

struct WalkOptions {
  std::string scenario;
  std::string out;
  std::string python = "/usr/bin/python3";
  std::string plot_script;
  bool no_plots = false;
  bool quiet = false;
};

/// Warnings of the run, printed at the end: one line each when the walk exits 0, folded into
/// the one error line otherwise.
using Warnings = std::vector<std::string>;

/// Runs `python script dir`; plotting problems are warnings, never errors.
void make_plots(const WalkOptions& o, Warnings& warnings) {
  const std::string script = walking::find_plot_script(o.plot_script);
  if (script.empty()) {
    warnings.push_back("plots skipped: tools/plot_walk.py not found (use --plot-script or "
                       "$ZMPC_PLOT_SCRIPT)");
    return;
  }
  if (::access(o.python.c_str(), X_OK) != 0) {
    warnings.push_back("plots skipped: " + o.python + " not found");
    return;
  }
  std::vector<std::string> args = {o.python, script, o.out};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  std::fflush(stdout);  // nothing buffered is written twice or out of order by the child
  if (::posix_spawn(&pid, o.python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    warnings.push_back("plots skipped: cannot run " + o.python);
    return;
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    warnings.push_back("plots skipped: the plot script did not finish");
    return;
  }
  const int code = WEXITSTATUS(status);
  if (code == kPlotNoMatplotlib)
    warnings.push_back("plots skipped: matplotlib is not available to " + o.python);
  else if (code != 0)
    warnings.push_back("plots incomplete: " + script + " exited with code " +
                       std::to_string(code));
}

walking::Scenario read_scenario(const std::string& path) {
  if (path != "-") return walking::load_scenario(path);  // throws: exit 2
  // Standard input, with the same size limit as a file.
  return walking::parse_scenario(read_text_file("-", walking::kMaxScenarioBytes), "<stdin>");
}

void run(const WalkOptions& o) {
  const walking::Scenario scenario = read_scenario(o.scenario);
  const walking::WalkSummary summary = walking::write_walk(scenario, o.out);
  Warnings warnings;
  if (!o.no_plots) make_plots(o, warnings);
  if (!o.quiet) {
    std::fputs(walking::summary_text(scenario, summary).c_str(), stdout);
    std::printf("  outputs in %s\n", o.out.c_str());
  }
  // A write error on stdout (a full disk, a closed pipe) is an error, not a lost summary.
  errno = 0;
  const bool stdout_failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int stdout_error = errno;
  if (summary.failures > 0)
    warnings.push_back(std::to_string(summary.failures) + " of " +
                       std::to_string(summary.qps) + " QPs not solved (see solver.csv)");
  std::string failure;
  int code = kExitSuccess;
  if (stdout_failed) {
    failure = std::string("<stdout>: cannot write") +
              (stdout_error != 0 ? std::string(": ") + std::strerror(stdout_error) : "");
    code = kExitBadInput;
  }
  if (summary.fell) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the walk fell at t = %.3f s (summary.json)",
                  walking::to_seconds(summary.fall_time));
    failure += (failure.empty() ? "" : "; ") + std::string(buf);
    if (code == kExitSuccess) code = kExitFell;
  }
  if (code != kExitSuccess) {
    // One line on stderr: the warnings go into it.
    for (const std::string& w : warnings) failure += "; " + w;
    throw CommandFailure(code, failure);
  }
  for (const std::string& w : warnings)
    std::fprintf(stderr, "zmpc walk: warning: %s\n", printable_message(w).c_str());
}

}  // namespace

void add_walk_command(CLI::App& app) {
  auto options = std::make_shared<WalkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "walk",
      "Walk a footstep plan in closed loop, one QP per control step; writes trajectory.csv, "
      "footsteps.csv, solver.csv, summary.json and plots into --out. Exit 3 if it fell.");
  cmd->add_option("scenario", options->scenario,
                  "scenario file (YAML, docs/walking.md); - reads standard input")
      ->required();
  cmd->add_option("-o,--out", options->out, "output directory (created if missing)")
      ->required();
  cmd->add_flag("--no-plots", options->no_plots, "do not run the plotting script");
  cmd->add_option("--plot-script", options->plot_script,
                  "path of tools/plot_walk.py (default: found automatically)");
  cmd->add_option("--python", options->python, "Python interpreter for the plots")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", options->quiet, "no summary on standard output");
  cmd->callback([options] { run(*options); });
}

}  // namespace zmpc::cli
