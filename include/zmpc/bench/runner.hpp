#pragma once
// The runner of `zmpc bench` (docs/bench.md): every solver of the table on the same QP
// sequence, interleaved per QP and repeated, timed with steady_clock around solve() only,
// and checked against the exact active set on every QP.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "zmpc/bench/sequence.hpp"
#include "zmpc/bench/solvers.hpp"
#include "zmpc/bench/statistics.hpp"

namespace zmpc::bench {

/// |f - f*| / max(|f*|, 1) below this counts as the same optimum (f from the problem data,
/// zmpc::objective, for both the solver's and the reference's solution).
inline constexpr double kObjectiveTolerance = 1e-9;

struct RunOptions {
  int repeats = 5;  ///< passes over the sequence; each QP's time is its median over them
  /// Cubic solvers (the dense baseline) get every QP up to this N; above it
  /// max(cubic_min_qps, round(qps (cubic_full_samples / N)^3)) QPs evenly spaced along
  /// the sequence, and at most cubic_capped_repeats passes.
  int cubic_full_samples = 150;
  int cubic_min_qps = 3;
  int cubic_capped_repeats = 2;
  /// Called with one line of progress (may be empty).
  std::function<void(const std::string&)> progress;

  void validate() const;  ///< throws std::invalid_argument naming the field
};

struct SolverResult {
  std::string solver;
  Accuracy accuracy = Accuracy::exact;
  int repeats = 0;                  ///< passes this solver made
  std::vector<int> qp_index;        ///< the QPs of the sequence it solved (all unless capped)
  std::vector<double> time_us;      ///< per QP solved: median over the passes
  std::vector<double> form_us;      ///< idem, forming only (solvers with phase times)
  std::vector<double> qp_us;        ///< idem, the QP solve only
  std::vector<int> iterations;      ///< per QP (first pass)
  std::vector<int> active_set;      ///< per QP: bounds active at the returned point
  std::vector<double> objective_error;  ///< (f - f*) / max(|f*|, 1) per QP (first pass)
  std::vector<double> com_difference;   ///< max_k |c_k - c*_k| per QP [m]
  Statistics time, form, qp;        ///< over the QPs of the per-QP medians
  /// Over the QPs of the per-QP minima over the passes (the least disturbed sample of each
  /// QP: on a loaded machine, the closest to the solver's own cost).
  Statistics best;
  /// Over the QPs of the per-QP medians of the thread's CPU time (CLOCK_THREAD_CPUTIME_ID,
  /// read just outside the steady_clock interval, so it includes about two clock reads):
  /// unlike the wall time it does not count the time the thread was preempted.
  Statistics cpu;
  bool has_phases = false;          ///< form and qp are filled
  /// The median over the QPs of each single pass: its smallest and largest value.
  double pass_median_min = 0.0, pass_median_max = 0.0;
  double iterations_mean = 0.0, active_set_mean = 0.0;
  int iterations_max = 0, active_set_max = 0;
  int failures = 0;                 ///< QPs whose status was not solved (any pass)
  double objective_error_min = 0.0, objective_error_max = 0.0;
  double max_abs_objective_error = 0.0;
  double max_com_difference = 0.0;
  /// exact: failures = 0 and every |objective_error| <= kObjectiveTolerance;
  /// approximate: failures = 0 and every objective_error >= -kObjectiveTolerance (a feasible
  /// point cannot beat the optimum).
  bool agrees = false;
  std::string first_failure;        ///< status and message of the first failed solve
};

struct SequenceResult {
  WalkSetup setup;
  int qps = 0;
  int excluded_initial = 0;
  double first_t = 0.0, last_t = 0.0;  ///< [s]
  double T_min = 0.0, T_max = 0.0, com_height_min = 0.0, com_height_max = 0.0;
  std::vector<double> t;                   ///< per QP [s]
  std::vector<int> reference_active_set;   ///< exact active set size per QP
  std::vector<double> reference_objective;
  std::vector<SolverResult> solvers;       ///< in table order
  const SolverResult* find(const std::string& solver) const;
};

/// Times and checks every solver on the sequence. Throws std::runtime_error if the
/// reference (exact cold active set) fails on a QP.
SequenceResult run_sequence(const WalkSequence& sequence,
                            const std::vector<const SolverSpec*>& solvers,
                            const RunOptions& options);

/// How many QPs (evenly spaced) and passes a cubic solver gets at N.
int cubic_qps(const RunOptions& options, int samples, int qps);
int cubic_repeats(const RunOptions& options, int samples);

struct Machine {
  std::string cpu;           ///< "model name" of /proc/cpuinfo
  double cpu_mhz = 0.0;      ///< "cpu MHz" of the first processor (0 if absent)
  int cores = 0;             ///< processors listed in /proc/cpuinfo
  std::array<double, 3> load_start{}, load_end{};  ///< /proc/loadavg: 1, 5, 15 min
  std::string compiler;
  std::string started_utc;   ///< ISO 8601
};
Machine read_machine();             ///< everything but load_end
std::array<double, 3> load_average();

struct BenchOptions {
  /// quick: a 3-step walk (115 QPs), 3 passes, the dense solver capped above N = 75 (at
  /// least 2 QPs, 1 pass). Else a 10-step walk (395 QPs), 5 passes, the dense solver capped
  /// above N = 150 (at least 5 QPs, 2 passes). See RunOptions.
  bool quick = false;
  int repeats = 0;     ///< 0: 5, or 3 with quick
  std::vector<int> sizes = {10, 25, 75, 150, 300, 750};
  std::vector<std::string> solvers;  ///< empty: the table's by_default entries
  int steps = 0;       ///< walk length; 0: 10, or 3 with quick
  bool scenarios = true;  ///< the Sec. IV discretisation / height comparison
  std::function<void(const std::string&)> progress;

  void validate() const;
  int effective_repeats() const { return repeats > 0 ? repeats : (quick ? 3 : 5); }
  int effective_steps() const { return steps > 0 ? steps : (quick ? 3 : 10); }
};

struct SlopeFit {
  std::string solver;
  double slope = 0.0;        ///< of log median vs log N over every size it ran
  double slope_large = 0.0;  ///< over N >= 75 (0 with fewer than two such sizes)
  std::vector<int> sizes;
};

struct Crossover {
  std::string sparse, dense;  ///< dense: "dense" (forming + solve) or "dense-qp" (solve only)
  /// "interpolated": between two sizes of the sweep, log-log linear; "extrapolated": the
  /// sparse solver is faster (or slower) at every size, N from the lines through the two
  /// smallest (largest) sizes, reported only within a factor 4 of the sweep's range; "none":
  /// the curves do not meet there.
  std::string method = "none";
  double samples = 0.0;  ///< N
  double time_us = 0.0;  ///< the common median there
};

struct Aim {
  std::string aim;      ///< the issue's aim, in words
  std::string solver;
  double value = 0.0;   ///< measured
  double target = 0.0;
  bool met = false;
};

struct BenchResult {
  BenchOptions options;
  RunOptions run;
  Machine machine;
  SequenceResult walk;                    ///< the paper's walk, N = 75 (uniform)
  std::vector<SequenceResult> sweep;      ///< by size (uniform, T = 1.5 s / N)
  std::vector<SequenceResult> scenarios;  ///< Sec. IV variants, uniform first
  std::vector<SlopeFit> slopes;
  std::vector<Crossover> crossovers;
  std::vector<Aim> aims;
  double elapsed_s = 0.0;
};

/// The whole benchmark. Throws std::invalid_argument for bad options.
BenchResult run_bench(const BenchOptions& options);

/// The crossover of two median curves over the same sizes (see Crossover).
Crossover crossover(const std::vector<int>& sizes, const std::vector<double>& sparse_us,
                    const std::vector<double>& dense_us);

}  // namespace zmpc::bench
