// The solver table of `zmpc solve` and zmpc.solve() (include/zmpc/io/solve.hpp).

#include "zmpc/io/solve.hpp"

#include <algorithm>

#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

template <class S>
void take(const S& solver, SolverRun& run) {
  run.solution = solver.solution();
  run.info = solver.info();
  run.message = run.info.message != nullptr ? run.info.message : "";
  run.info.message = run.message.c_str();
}

void run_active_set(const Problem& problem, const SolveRequest& request, SolverRun& run) {
  ActiveSetSettings settings;  // defaults, cold start
  if (request.mode == "approximate") settings.mode = ActiveSetSettings::Mode::approximate;
  if (request.max_iterations > 0) settings.max_iterations = request.max_iterations;
  settings.guess_violation_peaks = request.guess_violation_peaks;
  ActiveSetSolver solver(problem.size(), settings,
                         std::min(problem.footstep_count(), kMaxActiveSetFootsteps));
  solver.solve(problem);
  take(solver, run);
}

void run_dense(const Problem& problem, const SolveRequest&, SolverRun& run) {
  DenseSolver solver(problem.size());  // condensed formulation + Goldfarb-Idnani
  solver.solve(problem);
  take(solver, run);
}

void run_interior_point(const Problem& problem, const SolveRequest& request, SolverRun& run) {
  InteriorPointSettings settings;  // defaults (primal-dual, tight), cold start
  if (request.mode == "barrier") settings.method = InteriorPointSettings::Method::barrier;
  if (request.max_iterations > 0) settings.max_iterations = request.max_iterations;
  InteriorPointSolver solver(problem.size(), settings,
                             std::min(problem.footstep_count(), kMaxActiveSetFootsteps));
  solver.solve(problem);
  take(solver, run);
}

constexpr SolverEntry kSolvers[] = {
    {"as", "exact primal active set (ActiveSetSolver), the default", run_active_set,
     "exact, approximate", true, true},
    {"ip", "interior point (InteriorPointSolver)", run_interior_point, "primal-dual, barrier",
     true, false},
    {"dense", "dense condensed formulation, Goldfarb-Idnani (the paper's baseline)", run_dense,
     nullptr, false, false},
};

}  // namespace

const SolverEntry* solver_table(int& count) {
  count = static_cast<int>(sizeof kSolvers / sizeof kSolvers[0]);
  return kSolvers;
}

const SolverEntry* find_solver_entry(const std::string& name) {
  for (const SolverEntry& s : kSolvers)
    if (name == s.name) return &s;
  return nullptr;
}

std::string available_solvers() {
  std::string list;
  for (const SolverEntry& s : kSolvers)
    if (s.solve != nullptr) list += (list.empty() ? "" : ", ") + std::string(s.name);
  return list;
}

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

}  // namespace zmpc
