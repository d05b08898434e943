#pragma once
// The output of `zmpc walk` (docs/walking.md, Sec. 9): trajectory.csv, footsteps.csv,
// solver.csv and summary.json in one directory.

#include <string>

#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"

namespace zmpc::walking {

/// The column names, in order.
extern const char* const kTrajectoryColumns;
extern const char* const kFootstepColumns;
extern const char* const kSolverColumns;

/// Runs the walk and writes the four files into `directory` (created if missing). Earlier
/// outputs there are removed first; each file is written as NAME.partial and renamed when
/// the walk is over, so an interrupted run leaves nothing that looks complete. Throws
/// std::runtime_error when a file cannot be written.
WalkSummary write_walk(const Scenario& scenario, const std::string& directory);

/// summary.json's text.
std::string summary_json(const Scenario& scenario, const WalkSummary& summary);

/// A one-paragraph human summary of the walk.
std::string summary_text(const Scenario& scenario, const WalkSummary& summary);

/// The plotting script tools/plot_walk.py: `explicit_path` if given, else $ZMPC_PLOT_SCRIPT,
/// else <executable dir>/../share/zmpc/plot_walk.py, else the installed path, else the
/// source tree's; "" when none exists.
std::string find_plot_script(const std::string& explicit_path = "");

}  // namespace zmpc::walking
