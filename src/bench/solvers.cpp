#include "zmpc/bench/solvers.hpp"

#include <stdexcept>

#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"
#include "zmpc/walking/preview.hpp"

namespace zmpc::bench {

namespace {

/// Any solver with solve(problem), solution() and info(), started cold on every QP.
template <class Solver>
class Cold : public BenchSolver {
 public:
  template <class Settings>
  Cold(int max_samples, const Settings& settings) : solver_(max_samples, settings) {}
  SolveStatus solve(const Problem& problem) override { return solver_.solve(problem); }
  const Solution& solution() const override { return solver_.solution(); }
  const SolveInfo& info() const override { return solver_.info(); }

 protected:
  Solver solver_;
};

class Dense : public Cold<DenseSolver> {
 public:
  using Cold::Cold;
  bool phase_times(double& form_us, double& qp_us) const override {
    form_us = solver_.dense_info().form_time_us;
    qp_us = solver_.dense_info().qp_time_us;
    return true;
  }
};

/// The exact active set hot-started as walking::WalkSimulation does (docs/walking.md,
/// Sec. 6.2): the previous QP's active set and solution, each new sample taking the old one
/// nearest in time (walking::match_samples), the end of the window the old end
/// (walking::keep_terminal, eq. W6.3).
class HotActiveSet : public BenchSolver {
 public:
  HotActiveSet(int max_samples, const ActiveSetSettings& settings)
      : solver_(max_samples, settings) {}
  void reset() override { have_previous_ = false; }
  void prepare(const QpCase& qp) override {
    use_guess_ = have_previous_ && previous_times_.size() == qp.times.size();
    if (!use_guess_) return;
    const int n = qp.problem.size();
    walking::match_samples(previous_times_, qp.times, from_);
    walking::keep_terminal(from_, static_cast<int>(previous_times_.size()));
    guess_ = solver_.active_set();
    guess_.remap(from_);
    const Solution& old = solver_.solution();
    guess_solution_.resize(n);
    for (int k = 0; k < n; ++k) {
      const int f = from_[static_cast<std::size_t>(k)];
      const int from = f < 0 ? old.size() - 1 : f;
      guess_solution_.jerk.col(k) = old.jerk.col(from);
      guess_solution_.state.col(k) = old.state.col(from);
      guess_solution_.dynamics_multiplier.col(k) = old.dynamics_multiplier.col(from);
      guess_solution_.bound_multiplier.col(k) = old.bound_multiplier.col(from);
    }
  }
  SolveStatus solve(const Problem& problem) override {
    return use_guess_ ? solver_.solve(problem, guess_, &guess_solution_) : solver_.solve(problem);
  }
  void finish(const QpCase& qp) override {
    have_previous_ = solver_.info().status == SolveStatus::solved;
    if (have_previous_) previous_times_ = qp.times;
  }
  const Solution& solution() const override { return solver_.solution(); }
  const SolveInfo& info() const override { return solver_.info(); }

 private:
  ActiveSetSolver solver_;
  bool have_previous_ = false, use_guess_ = false;
  std::vector<Tick> previous_times_;
  std::vector<int> from_;
  ActiveSet guess_;
  Solution guess_solution_;
};

template <class Adapter, class Settings>
std::function<std::unique_ptr<BenchSolver>(int)> maker(const Settings& settings) {
  return [settings](int n) -> std::unique_ptr<BenchSolver> {
    return std::make_unique<Adapter>(n, settings);
  };
}

ActiveSetSettings unchecked(ActiveSetSettings s) {
  s.check_kkt = false;
  return s;
}

ActiveSetSettings one_by_one(ActiveSetSettings s) {
  s.guess_violation_peaks = false;
  return s;
}

}  // namespace

const std::vector<SolverSpec>& solver_table() {
  // One line per solver; the runner, the tables, bench.json and the plots follow this list.
  static const std::vector<SolverSpec> table = {
      {"as-cold", "exact active set, cold start", Accuracy::exact, false,
       maker<Cold<ActiveSetSolver>>(ActiveSetSettings::exact())},
      // The price of adding one bound per iteration (docs/formulation.md eq. 6.3).
      {"as-cold-one-by-one",
       "as-cold adding one bound per iteration from the start point (guess_violation_peaks off)",
       Accuracy::exact, false,
       maker<Cold<ActiveSetSolver>>(one_by_one(ActiveSetSettings::exact())), false},
      {"as-hot", "exact active set, hot start (previous QP's active set, shifted)",
       Accuracy::exact, false, maker<HotActiveSet>(ActiveSetSettings::exact())},
      // The price of the self-check (ActiveSetSettings::check_kkt), measured side by side.
      {"as-hot-unchecked", "as-hot without the KKT self-check of its result (check_kkt off)",
       Accuracy::exact, false, maker<HotActiveSet>(unchecked(ActiveSetSettings::exact())),
       false},
      {"as-paper", "the paper's Algorithm 1 (approximate: adds only), cold start",
       Accuracy::approximate, false,
       maker<Cold<ActiveSetSolver>>(ActiveSetSettings::paper_approximate())},
      {"ip", "interior point, primal-dual Mehrotra (tight tolerances), cold start",
       Accuracy::exact, false, maker<Cold<InteriorPointSolver>>(InteriorPointSettings::tight())},
      {"ip-paper", "the paper's log-barrier interior point (Sec. V-C), cold start",
       Accuracy::exact, false,
       maker<Cold<InteriorPointSolver>>(InteriorPointSettings::paper_barrier()), false},
      {"dense", "condensed QP formed, then solved by Goldfarb-Idnani", Accuracy::exact, true,
       maker<Dense>(DenseSettings{})},
  };
  return table;
}

const SolverSpec& find_solver(const std::string& name) {
  for (const SolverSpec& s : solver_table())
    if (s.name == name) return s;
  throw std::invalid_argument("solver '" + name + "': unknown (one of " + solver_names() + ")");
}

std::string solver_names() {
  std::string out;
  for (const SolverSpec& s : solver_table()) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

}  // namespace zmpc::bench
