#pragma once
// The solvers `zmpc bench` compares, as a table (docs/bench.md, Sec. 3). Each entry makes an
// adapter that the runner drives the same way: prepare() (not timed: e.g. shift the hot-start
// guess), solve() (timed, steady_clock around it and nothing else), finish() (not timed).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc::bench {

class BenchSolver {
 public:
  virtual ~BenchSolver() = default;
  /// The start of a pass over a sequence: forget any hot-start state.
  virtual void reset() {}
  /// Before the timed solve of `qp` (not timed).
  virtual void prepare(const QpCase& qp) { (void)qp; }
  /// The timed call: the solver's own solve(), nothing else.
  virtual SolveStatus solve(const Problem& problem) = 0;
  /// After the timed solve of `qp` (not timed): e.g. keep the solution for a hot start.
  virtual void finish(const QpCase& qp) { (void)qp; }

  virtual const Solution& solution() const = 0;
  virtual const SolveInfo& info() const = 0;
  /// Forming and QP times of the last solve, for solvers that form a condensed QP.
  virtual bool phase_times(double& form_us, double& qp_us) const {
    (void)form_us, (void)qp_us;
    return false;
  }
};

/// What the runner checks a solver against (the exact cold active set, on every QP).
enum class Accuracy {
  exact,        ///< the objective must match the reference to 1e-9 relative
  approximate,  ///< the paper's Algorithm 1: feasible, objective >= the optimum; gap reported
};

struct SolverSpec {
  std::string name;         ///< e.g. "as-hot"
  std::string description;  ///< one line for tables and docs
  Accuracy accuracy = Accuracy::exact;
  /// O(N^3) per QP (the dense baseline): the runner caps how many QPs it gets at large N.
  bool cubic = false;
  std::function<std::unique_ptr<BenchSolver>(int max_samples)> make;
  /// Run when no solver list is given (else only by name, e.g. `--solvers ip-paper`).
  bool by_default = true;
};

/// Every solver, in table order: as-cold, as-cold-one-by-one (not by default), as-hot,
/// as-hot-unchecked (not by default), as-paper, ip, ip-paper (not by default), dense.
const std::vector<SolverSpec>& solver_table();
/// The entry named `name`; throws std::invalid_argument listing the names if there is none.
const SolverSpec& find_solver(const std::string& name);
/// The names, comma separated.
std::string solver_names();

}  // namespace zmpc::bench
