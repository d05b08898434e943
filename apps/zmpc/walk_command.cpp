// `zmpc walk SCENARIO.yaml --out DIR`: a closed-loop walk, one QP per control step, with
// its CSV/JSON outputs and plots. docs/walking.md.
//
// Exit codes: 0 the walk reached the end of its plan (QP failures, if any, are reported
// and counted in summary.json), 2 bad input or unwritable output, 3 the walk fell.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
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

void warn(const std::string& message) {
  std::fprintf(stderr, "zmpc walk: warning: %s\n", message.c_str());
}

/// Runs `python script dir`; plotting problems are warnings, never errors.
void make_plots(const WalkOptions& o) {
  const std::string script = walking::find_plot_script(o.plot_script);
  if (script.empty()) {
    warn("plots skipped: tools/plot_walk.py not found (use --plot-script or "
         "$ZMPC_PLOT_SCRIPT)");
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

void run(const WalkOptions& o) {
  const walking::Scenario scenario = walking::load_scenario(o.scenario);  // throws: exit 2
  const walking::WalkSummary summary = walking::write_walk(scenario, o.out);
  if (!o.no_plots) make_plots(o);
  if (!o.quiet) {
    std::fputs(walking::summary_text(scenario, summary).c_str(), stdout);
    std::printf("  outputs in %s\n", o.out.c_str());
    std::fflush(stdout);
  }
  if (summary.failures > 0)
    warn(std::to_string(summary.failures) + " of " + std::to_string(summary.qps) +
         " QPs not solved (see solver.csv)");
  if (summary.fell) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the walk fell at t = %.3f s (summary.json)",
                  walking::to_seconds(summary.fall_time));
    throw CommandFailure(kExitFell, buf);
  }
}

}  // namespace

void add_walk_command(CLI::App& app) {
  auto options = std::make_shared<WalkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "walk",
      "Walk a footstep plan in closed loop, one QP per control step; writes trajectory.csv, "
      "footsteps.csv, solver.csv, summary.json and plots into --out. Exit 3 if it fell.");
  cmd->add_option("scenario", options->scenario, "scenario file (YAML, docs/walking.md)")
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
