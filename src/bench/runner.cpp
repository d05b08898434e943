#include "zmpc/bench/runner.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc::bench {

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void bad(const std::string& field, long long value, const char* why) {
  throw std::invalid_argument("bench: " + field + " = " + std::to_string(value) + ": " + why);
}

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double relative_error(double f, double reference) {
  return (f - reference) / std::max(std::fabs(reference), 1.0);
}

double com_difference(const Problem& p, const Solution& a, const Solution& b) {
  double worst = 0.0;
  for (int k = 1; k <= p.size(); ++k) worst = std::max(worst, (a.com(p, k) - b.com(p, k)).lpNorm<Eigen::Infinity>());
  return worst;
}

void progress(const RunOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

}  // namespace

void RunOptions::validate() const {
  if (repeats < 1 || repeats > 1000) bad("repeats", repeats, "must be in [1, 1000]");
  if (cubic_full_samples < 1) bad("cubic_full_samples", cubic_full_samples, "must be positive");
  if (cubic_min_qps < 1) bad("cubic_min_qps", cubic_min_qps, "must be positive");
  if (cubic_capped_repeats < 1) bad("cubic_capped_repeats", cubic_capped_repeats, "must be positive");
}

int cubic_qps(const RunOptions& o, int samples, int qps) {
  if (samples <= o.cubic_full_samples) return qps;
  const double r = static_cast<double>(o.cubic_full_samples) / samples;
  const int m = static_cast<int>(std::lround(qps * r * r * r));
  return std::min(qps, std::max(o.cubic_min_qps, m));
}

int cubic_repeats(const RunOptions& o, int samples) {
  return samples <= o.cubic_full_samples ? o.repeats : std::min(o.repeats, o.cubic_capped_repeats);
}

const SolverResult* SequenceResult::find(const std::string& solver) const {
  for (const SolverResult& r : solvers)
    if (r.solver == solver) return &r;
  return nullptr;
}

SequenceResult run_sequence(const WalkSequence& seq, const std::vector<const SolverSpec*>& specs,
                            const RunOptions& options) {
  options.validate();
  if (seq.qps.empty()) throw std::invalid_argument("bench: the sequence has no QPs");
  const int n = seq.setup.samples;
  const int qps = static_cast<int>(seq.qps.size());
  const int count = static_cast<int>(specs.size());

  SequenceResult out;
  out.setup = seq.setup;
  out.qps = qps;
  out.excluded_initial = seq.excluded_initial;
  out.first_t = walking::to_seconds(seq.first_t);
  out.last_t = walking::to_seconds(seq.last_t);
  out.T_min = seq.T_min, out.T_max = seq.T_max;
  out.com_height_min = seq.com_height_min, out.com_height_max = seq.com_height_max;

  // The reference: the exact active set, cold, on every QP (not timed).
  std::vector<Solution> reference(static_cast<std::size_t>(qps));
  {
    ActiveSetSolver exact(n, ActiveSetSettings::exact());
    for (int i = 0; i < qps; ++i) {
      const QpCase& qp = seq.qps[static_cast<std::size_t>(i)];
      if (exact.solve(qp.problem) != SolveStatus::solved)
        throw std::runtime_error("bench: the reference (exact active set) failed at t = " +
                                 std::to_string(walking::to_seconds(qp.t)) + " s: " +
                                 exact.info().message);
      reference[static_cast<std::size_t>(i)] = exact.solution();
      out.t.push_back(walking::to_seconds(qp.t));
      out.reference_active_set.push_back(exact.info().active_set_size);
      out.reference_objective.push_back(objective(qp.problem, exact.solution()));
    }
  }

  // Which QPs and how many passes each solver gets; per (solver, QP slot) the samples.
  std::vector<std::unique_ptr<BenchSolver>> solvers;
  std::vector<int> passes(static_cast<std::size_t>(count));
  std::vector<std::vector<int>> slot(static_cast<std::size_t>(count));  // QP -> slot or -1
  std::vector<std::vector<double>> times(static_cast<std::size_t>(count)),
      cpu(static_cast<std::size_t>(count)),
      forms(static_cast<std::size_t>(count)), qp_times(static_cast<std::size_t>(count));
  out.solvers.resize(static_cast<std::size_t>(count));
  int max_passes = 0;
  for (int s = 0; s < count; ++s) {
    const SolverSpec& spec = *specs[static_cast<std::size_t>(s)];
    SolverResult& r = out.solvers[static_cast<std::size_t>(s)];
    r.solver = spec.name;
    r.accuracy = spec.accuracy;
    solvers.push_back(spec.make(n));
    const int m = spec.cubic ? cubic_qps(options, n, qps) : qps;
    passes[static_cast<std::size_t>(s)] = spec.cubic ? cubic_repeats(options, n) : options.repeats;
    max_passes = std::max(max_passes, passes[static_cast<std::size_t>(s)]);
    slot[static_cast<std::size_t>(s)].assign(static_cast<std::size_t>(qps), -1);
    for (int j = 0; j < m; ++j) {
      const int i = m == qps ? j : static_cast<int>((j + 0.5) * qps / m);
      slot[static_cast<std::size_t>(s)][static_cast<std::size_t>(i)] = j;
      r.qp_index.push_back(i);
    }
    r.repeats = passes[static_cast<std::size_t>(s)];
    const std::size_t cells = static_cast<std::size_t>(m) * static_cast<std::size_t>(r.repeats);
    times[static_cast<std::size_t>(s)].assign(cells, 0.0);
    cpu[static_cast<std::size_t>(s)].assign(cells, 0.0);
    forms[static_cast<std::size_t>(s)].assign(cells, 0.0);
    qp_times[static_cast<std::size_t>(s)].assign(cells, 0.0);
    r.iterations.assign(static_cast<std::size_t>(m), 0);
    r.active_set.assign(static_cast<std::size_t>(m), 0);
    r.objective_error.assign(static_cast<std::size_t>(m), 0.0);
    r.com_difference.assign(static_cast<std::size_t>(m), 0.0);
  }

  // The passes: per QP every solver once, the order rotated by QP and pass so that no
  // solver always runs first (or right after another one).
  for (int pass = 0; pass < max_passes; ++pass) {
    char line[160];
    std::snprintf(line, sizeof line, "  %s N = %d: pass %d of %d (%d QPs)",
                  seq.setup.scenario.c_str(), n, pass + 1, max_passes, qps);
    progress(options, line);
    for (auto& s : solvers) s->reset();
    for (int i = 0; i < qps; ++i) {
      const QpCase& qp = seq.qps[static_cast<std::size_t>(i)];
      for (int j = 0; j < count; ++j) {
        const int s = (j + i + pass) % count;
        const std::size_t su = static_cast<std::size_t>(s);
        const int m = slot[su][static_cast<std::size_t>(i)];
        if (m < 0 || pass >= passes[su]) continue;
        BenchSolver& solver = *solvers[su];
        solver.prepare(qp);
        const double c0 = thread_cpu_us();
        const auto t0 = Clock::now();
        const SolveStatus status = solver.solve(qp.problem);
        const auto t1 = Clock::now();
        const double c1 = thread_cpu_us();
        solver.finish(qp);
        SolverResult& r = out.solvers[su];
        const std::size_t cell = static_cast<std::size_t>(m) * static_cast<std::size_t>(r.repeats) +
                                 static_cast<std::size_t>(pass);
        times[su][cell] = std::chrono::duration<double, std::micro>(t1 - t0).count();
        cpu[su][cell] = c1 - c0;
        double f_us = 0.0, q_us = 0.0;
        if (solver.phase_times(f_us, q_us)) {
          r.has_phases = true;
          forms[su][cell] = f_us, qp_times[su][cell] = q_us;
        }
        if (status != SolveStatus::solved) {
          if (r.failures++ == 0)
            r.first_failure = std::string(to_string(status)) + " at t = " +
                              std::to_string(walking::to_seconds(qp.t)) + " s: " + solver.info().message;
        }
        if (pass == 0) {
          const std::size_t mu = static_cast<std::size_t>(m);
          r.iterations[mu] = solver.info().iterations;
          r.active_set[mu] = solver.info().active_set_size;
          const Solution& ref = reference[static_cast<std::size_t>(i)];
          r.objective_error[mu] = relative_error(objective(qp.problem, solver.solution()),
                                                 out.reference_objective[static_cast<std::size_t>(i)]);
          r.com_difference[mu] = com_difference(qp.problem, solver.solution(), ref);
        }
      }
    }
  }

  // Statistics.
  for (int s = 0; s < count; ++s) {
    const std::size_t su = static_cast<std::size_t>(s);
    SolverResult& r = out.solvers[su];
    const int m = static_cast<int>(r.qp_index.size());
    const std::size_t reps = static_cast<std::size_t>(r.repeats);
    auto per_qp_median = [&](const std::vector<double>& cells, std::vector<double>& into) {
      into.resize(static_cast<std::size_t>(m));
      for (int q = 0; q < m; ++q) {
        const auto begin = cells.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(q) * reps);
        into[static_cast<std::size_t>(q)] = quantile(std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(reps)), 0.5);
      }
    };
    per_qp_median(times[su], r.time_us);
    r.time = summarize(r.time_us);
    std::vector<double> cpu_us;
    per_qp_median(cpu[su], cpu_us);
    r.cpu = summarize(cpu_us);
    std::vector<double> best(static_cast<std::size_t>(m));
    for (int q = 0; q < m; ++q) {
      const auto begin = times[su].begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(q) * reps);
      best[static_cast<std::size_t>(q)] = *std::min_element(begin, begin + static_cast<std::ptrdiff_t>(reps));
    }
    r.best = summarize(best);
    if (r.has_phases) {
      per_qp_median(forms[su], r.form_us);
      per_qp_median(qp_times[su], r.qp_us);
      r.form = summarize(r.form_us);
      r.qp = summarize(r.qp_us);
    }
    r.pass_median_min = std::numeric_limits<double>::infinity();
    r.pass_median_max = 0.0;
    for (std::size_t pass = 0; pass < reps; ++pass) {
      std::vector<double> v(static_cast<std::size_t>(m));
      for (int q = 0; q < m; ++q) v[static_cast<std::size_t>(q)] = times[su][static_cast<std::size_t>(q) * reps + pass];
      const double med = quantile(v, 0.5);
      r.pass_median_min = std::min(r.pass_median_min, med);
      r.pass_median_max = std::max(r.pass_median_max, med);
    }
    double it = 0.0, as = 0.0;
    r.objective_error_min = std::numeric_limits<double>::infinity();
    r.objective_error_max = -std::numeric_limits<double>::infinity();
    for (int q = 0; q < m; ++q) {
      const std::size_t qu = static_cast<std::size_t>(q);
      it += r.iterations[qu], as += r.active_set[qu];
      r.iterations_max = std::max(r.iterations_max, r.iterations[qu]);
      r.active_set_max = std::max(r.active_set_max, r.active_set[qu]);
      const double e = r.objective_error[qu];
      r.objective_error_min = std::isnan(e) ? e : std::min(r.objective_error_min, e);
      r.objective_error_max = std::isnan(e) ? e : std::max(r.objective_error_max, e);
      r.max_abs_objective_error = std::isnan(e) ? e : std::max(r.max_abs_objective_error, std::fabs(e));
      r.max_com_difference = std::max(r.max_com_difference, r.com_difference[qu]);
    }
    r.iterations_mean = it / m, r.active_set_mean = as / m;
    bool ok = r.failures == 0;
    for (double e : r.objective_error) {
      if (r.accuracy == Accuracy::exact) ok = ok && std::fabs(e) <= kObjectiveTolerance;
      else ok = ok && e >= -kObjectiveTolerance;
    }
    r.agrees = ok;
  }
  return out;
}

}  // namespace zmpc::bench
