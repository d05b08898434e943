#pragma once
// The solvers of `zmpc solve` and of zmpc.solve() in Python, one table for both
// (docs/io.md): each solver by name with its modes, run cold with its default settings.
// The callers name the options their own way in messages (--solver / solver=...), so the
// checks here answer yes or no and the messages stay theirs.

#include <string>

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc {

/// What a solve asks for: mode empty takes the solver's default, max_iterations 0 too.
struct SolveRequest {
  std::string mode;
  int max_iterations = 0;
  /// The active set's cold-start guess (ActiveSetSettings::guess_violation_peaks).
  bool guess_violation_peaks = true;
};

/// What a solver leaves: the solution, its info, and its message (copied: info.message
/// points into the solver; point it at `message` again after copying a SolverRun).
struct SolverRun {
  Solution solution;
  SolveInfo info;
  std::string message;
};

using SolveFunction = void (*)(const Problem&, const SolveRequest&, SolverRun&);

/// One solver of the table; solve == nullptr: named but not available.
struct SolverEntry {
  const char* name;
  const char* description;
  SolveFunction solve;
  const char* modes;  ///< ", "-separated, the default first; nullptr: none
  bool takes_max_iterations;
  bool takes_guess;   ///< whether SolveRequest::guess_violation_peaks applies
};

/// The table ("as", "ip", "dense"), in that order, and its size.
const SolverEntry* solver_table(int& count);
/// The entry named `name`, or nullptr.
const SolverEntry* find_solver_entry(const std::string& name);
/// The available solvers' names, ", "-separated.
std::string available_solvers();
/// Whether `name` is one of the items of a ", "-separated list.
bool is_listed(const std::string& name, const std::string& list);

}  // namespace zmpc
