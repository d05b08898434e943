// run_bench: the paper's walk, the sweep over N, the Sec. IV scenarios, and what is derived
// from them (slopes, crossovers, the aims).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "zmpc/bench/runner.hpp"

namespace zmpc::bench {

namespace {

using Clock = std::chrono::steady_clock;

void say(const BenchOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

const SequenceResult* sweep_at(const BenchResult& r, int n) {
  for (const SequenceResult& s : r.sweep)
    if (s.setup.samples == n) return &s;
  return nullptr;
}

void add_aim(BenchResult& r, const std::string& aim, const std::string& solver, double value,
             double target, bool met) {
  r.aims.push_back({aim, solver, value, target, met});
}

void derive(BenchResult& r) {
  // Slopes of the sweep.
  const std::vector<std::string> names = [&] {
    std::vector<std::string> v;
    if (!r.sweep.empty())
      for (const SolverResult& s : r.sweep.front().solvers) v.push_back(s.solver);
    return v;
  }();
  for (const std::string& name : names) {
    SlopeFit fit;
    fit.solver = name;
    std::vector<double> x, y, xl, yl;
    for (const SequenceResult& s : r.sweep) {
      const SolverResult* sr = s.find(name);
      if (!sr) continue;
      fit.sizes.push_back(s.setup.samples);
      x.push_back(s.setup.samples), y.push_back(sr->time.median);
      if (s.setup.samples >= 75) xl.push_back(s.setup.samples), yl.push_back(sr->time.median);
    }
    if (x.size() >= 2) fit.slope = log_log_slope(x, y);
    if (xl.size() >= 2) fit.slope_large = log_log_slope(xl, yl);
    r.slopes.push_back(fit);
  }

  // Crossovers of every sparse solver with the dense baseline (forming + solve, and the
  // solve alone, which is what the paper timed).
  std::vector<int> sizes;
  for (const SequenceResult& s : r.sweep) sizes.push_back(s.setup.samples);
  if (sizes.size() >= 2 && r.sweep.front().find("dense")) {
    for (const std::string& name : names) {
      if (name == "dense") continue;
      for (int qp_only = 0; qp_only < 2; ++qp_only) {
        std::vector<double> sp, de;
        for (const SequenceResult& s : r.sweep) {
          sp.push_back(s.find(name)->time.median);
          const SolverResult* d = s.find("dense");
          de.push_back(qp_only ? d->qp.median : d->time.median);
        }
        Crossover c = crossover(sizes, sp, de);
        c.sparse = name;
        c.dense = qp_only ? "dense-qp" : "dense";
        r.crossovers.push_back(c);
      }
    }
  }

  // The aims (benchmark results, not tests).
  const SequenceResult& w = r.walk;
  const SolverResult* hot = w.find("as-hot");
  const SolverResult* dense = w.find("dense");
  const SolverResult* cold = w.find("as-cold");
  if (hot) add_aim(r, "median per QP at N = 75 under 5 us", "as-hot", hot->time.median, 5.0,
                   hot->time.median < 5.0);
  if (cold) add_aim(r, "median per QP at N = 75 under 10 us", "as-cold", cold->time.median, 10.0,
                    cold->time.median < 10.0);
  if (hot && dense) {
    const double ratio = dense->time.median / hot->time.median;
    add_aim(r, "dense (forming + solve) / sparse median at N = 75, at least 50", "as-hot", ratio,
            50.0, ratio >= 50.0);
  }
  const SequenceResult* s75 = sweep_at(r, 75);
  const SequenceResult* s750 = sweep_at(r, 750);
  if (s75 && s750) {
    for (const SolverResult& a : s75->solvers) {
      if (a.solver == "dense") continue;
      const SolverResult* b = s750->find(a.solver);
      const double ratio = (b->time.median / 750.0) / (a.time.median / 75.0);
      add_aim(r, "time per QP per sample, N = 750 over N = 75, at most 1.5", a.solver, ratio,
              1.5, ratio <= 1.5);
    }
  }
  for (const SlopeFit& f : r.slopes)
    if (f.solver == "dense" && f.slope_large != 0.0)
      add_aim(r, "dense log-log slope over N >= 75 (cubic: 3)", "dense", f.slope_large, 3.0,
              f.slope_large >= 2.5);
  if (r.scenarios.size() > 1) {
    const SequenceResult& u = r.scenarios.front();
    for (std::size_t i = 1; i < r.scenarios.size(); ++i) {
      for (const SolverResult& a : u.solvers) {
        const SolverResult* b = r.scenarios[i].find(a.solver);
        const double ratio = b->time.median / a.time.median;
        if (a.solver == "dense") continue;  // it re-forms every QP anyway (see the tables)
        add_aim(r, r.scenarios[i].setup.scenario + " / uniform median, at most 1.1", a.solver,
                ratio, 1.1, ratio <= 1.1);
        // The cost of one iteration (EQP or Newton step): what T and h could change.
        const double per = (b->time.median / std::max(b->iterations_mean, 1e-9)) /
                           (a.time.median / std::max(a.iterations_mean, 1e-9));
        add_aim(r, r.scenarios[i].setup.scenario + " / uniform median per iteration, at most 1.1",
                a.solver, per, 1.1, per <= 1.1);
      }
    }
  }
  for (const Crossover& c : r.crossovers)
    if (c.sparse == "as-cold" || c.sparse == "as-paper" || c.sparse == "ip")
      add_aim(r, "crossover N with " + c.dense + " (" + c.method + "), the paper's about 10 " +
                     "(within a factor 2)",
              c.sparse, c.samples, 10.0, c.method != "none" && c.samples >= 5.0 && c.samples <= 20.0);
}

}  // namespace

void BenchOptions::validate() const {
  if (repeats < 0 || repeats > 1000)
    throw std::invalid_argument("bench: repeat = " + std::to_string(repeats) +
                                ": must be in [1, 1000]");
  if (steps < 0 || steps > 1000)
    throw std::invalid_argument("bench: steps = " + std::to_string(steps) + ": must be in [1, 1000]");
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 2 || sizes[i] > 5000)
      throw std::invalid_argument("bench: sizes[" + std::to_string(i) + "] = " +
                                  std::to_string(sizes[i]) + ": must be in [2, 5000]");
    if (i > 0 && sizes[i] <= sizes[i - 1])
      throw std::invalid_argument("bench: sizes[" + std::to_string(i) + "] = " +
                                  std::to_string(sizes[i]) + ": sizes must increase");
  }
  for (const std::string& s : solvers) (void)find_solver(s);  // throws for unknown names
}

std::array<double, 3> load_average() {
  std::array<double, 3> l{};
  std::ifstream f("/proc/loadavg");
  f >> l[0] >> l[1] >> l[2];
  return l;
}

Machine read_machine() {
  Machine m;
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    if (key == "processor") ++m.cores;
    else if (key == "model name" && m.cpu.empty()) m.cpu = value;
    else if (key == "cpu MHz" && m.cpu_mhz == 0.0) m.cpu_mhz = std::atof(value.c_str());
  }
  if (m.cpu.empty()) m.cpu = "unknown";
#if defined(__clang__)
  m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  m.compiler = "gcc " __VERSION__;
#else
  m.compiler = "unknown";
#endif
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  m.started_utc = buf;
  m.load_start = load_average();
  return m;
}

Crossover crossover(const std::vector<int>& sizes, const std::vector<double>& sparse,
                    const std::vector<double>& dense) {
  Crossover c;
  const std::size_t n = sizes.size();
  if (n < 2 || sparse.size() != n || dense.size() != n) return c;
  std::vector<double> x(n), d(n), ls(n), ld(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(sparse[i] > 0.0 && dense[i] > 0.0)) return c;
    x[i] = std::log(static_cast<double>(sizes[i]));
    ls[i] = std::log(sparse[i]), ld[i] = std::log(dense[i]);
    d[i] = ld[i] - ls[i];  // > 0: dense slower
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if ((d[i] <= 0.0) != (d[i + 1] <= 0.0)) {
      const double f = d[i] / (d[i] - d[i + 1]);
      c.method = "interpolated";
      c.samples = std::exp(x[i] + f * (x[i + 1] - x[i]));
      c.time_us = std::exp(ls[i] + f * (ls[i + 1] - ls[i]));
      return c;
    }
  }
  // No sign change: the lines through the two sizes nearest to where they would meet.
  const std::size_t i = d[0] > 0.0 ? 0 : n - 2;
  const double bs = (ls[i + 1] - ls[i]) / (x[i + 1] - x[i]);
  const double bd = (ld[i + 1] - ld[i]) / (x[i + 1] - x[i]);
  if (bd == bs) return c;
  const double xc = x[i] - d[i] / (bd - bs);
  const double reach = std::log(4.0);
  const bool beyond = d[0] > 0.0 ? xc < x[0] && xc >= x[0] - reach
                                 : xc > x[n - 1] && xc <= x[n - 1] + reach;
  if (!beyond || !std::isfinite(xc)) return c;
  c.method = "extrapolated";
  c.samples = std::exp(xc);
  c.time_us = std::exp(ls[i] + bs * (xc - x[i]));
  return c;
}

BenchResult run_bench(const BenchOptions& options) {
  options.validate();
  const auto start = Clock::now();
  BenchResult r;
  r.options = options;
  r.machine = read_machine();
  r.run.repeats = options.effective_repeats();
  r.run.progress = options.progress;
  if (options.quick) {
    r.run.cubic_full_samples = 75;
    r.run.cubic_min_qps = 2;
    r.run.cubic_capped_repeats = 1;
  } else {
    r.run.cubic_min_qps = 5;
  }
  std::vector<const SolverSpec*> specs;
  for (const SolverSpec& s : solver_table())
    if (options.solvers.empty() ? s.by_default
                                : std::find(options.solvers.begin(), options.solvers.end(),
                                            s.name) != options.solvers.end())
      specs.push_back(&s);
  const int steps = options.effective_steps();

  // The paper's walk, which is also the sweep's N = 75 and the uniform scenario.
  say(options, "the paper's walk (N = 75, T = 20 ms)");
  r.walk = run_sequence(make_walk_sequence(paper_walk(steps)), specs, r.run);

  for (int n : options.sizes) {
    if (n == 75) {
      r.sweep.push_back(r.walk);
      continue;
    }
    WalkSetup setup = paper_walk(steps);
    setup.samples = n;
    say(options, "sweep: N = " + std::to_string(n));
    r.sweep.push_back(run_sequence(make_walk_sequence(setup), specs, r.run));
  }
  if (options.scenarios) {
    const std::vector<WalkSetup> setups = discretisation_scenarios(steps);
    r.scenarios.push_back(r.walk);
    for (std::size_t i = 1; i < setups.size(); ++i) {
      say(options, "scenario " + setups[i].scenario);
      r.scenarios.push_back(run_sequence(make_walk_sequence(setups[i]), specs, r.run));
    }
  }
  derive(r);
  r.machine.load_end = load_average();
  r.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace zmpc::bench
