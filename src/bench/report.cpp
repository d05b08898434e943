#include "zmpc/bench/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "zmpc/io/problem_json.hpp"  // write_text_file, require_replaceable
#include "zmpc/io/text.hpp"

namespace zmpc::bench {

namespace {

using nlohmann::json;

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json figure(const SequenceResult& s, const SolverResult& r) {
  json f;
  f["solver"] = r.solver;
  f["N"] = s.setup.samples;
  f["scenario"] = s.setup.scenario;
  f["grid"] = to_string(s.setup.grid);
  f["varying_height"] = s.setup.varying_height;
  f["qps"] = static_cast<int>(r.qp_index.size());
  f["passes"] = r.repeats;
  f["median_us"] = r.time.median;
  f["p90_us"] = r.time.p90;
  f["max_us"] = r.time.max;
  f["min_us"] = r.time.min;
  f["mean_us"] = r.time.mean;
  f["cpu_median_us"] = r.cpu.median;
  f["cpu_p90_us"] = r.cpu.p90;
  f["best_median_us"] = r.best.median;
  f["best_min_us"] = r.best.min;
  f["pass_median_min_us"] = r.pass_median_min;
  f["pass_median_max_us"] = r.pass_median_max;
  f["iterations"] = r.iterations_mean;
  f["iterations_max"] = r.iterations_max;
  f["active_set"] = r.active_set_mean;
  f["active_set_max"] = r.active_set_max;
  f["form_median_us"] = r.has_phases ? json(r.form.median) : json(nullptr);
  f["form_p90_us"] = r.has_phases ? json(r.form.p90) : json(nullptr);
  f["qp_median_us"] = r.has_phases ? json(r.qp.median) : json(nullptr);
  f["qp_p90_us"] = r.has_phases ? json(r.qp.p90) : json(nullptr);
  f["failures"] = r.failures;
  f["accuracy"] = r.accuracy == Accuracy::exact ? "exact" : "approximate";
  f["agrees"] = r.agrees;
  f["objective_error_min"] = number_or_null(r.objective_error_min);
  f["objective_error_max"] = number_or_null(r.objective_error_max);
  f["objective_error_max_abs"] = number_or_null(r.max_abs_objective_error);
  f["com_difference_max_m"] = r.max_com_difference;
  if (!r.first_failure.empty()) f["first_failure"] = r.first_failure;
  return f;
}

json sequence(const SequenceResult& s) {
  return {{"scenario", s.setup.scenario},
          {"N", s.setup.samples},
          {"grid", to_string(s.setup.grid)},
          {"varying_height", s.setup.varying_height},
          {"preview_s", walking::to_seconds(s.setup.preview)},
          {"control_period_s", walking::to_seconds(s.setup.control_period)},
          {"steps", s.setup.steps},
          {"qps", s.qps},
          {"excluded_initial_qps", s.excluded_initial},
          {"first_t_s", s.first_t},
          {"last_t_s", s.last_t},
          {"T_min_s", s.T_min},
          {"T_max_s", s.T_max},
          {"com_height_min_m", s.com_height_min},
          {"com_height_max_m", s.com_height_max}};
}

std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

std::string us(double v) {
  if (!std::isfinite(v)) return "-";
  if (v >= 1e5) return format("%.3g", v);
  if (v >= 100.0) return format("%.0f", v);
  if (v >= 10.0) return format("%.1f", v);
  return format("%.2f", v);
}

}  // namespace

std::string bench_json(const BenchResult& r) {
  json j;
  j["format"] = "zmpc-bench/1";
  j["zmpc_version"] = ZMPC_BENCH_VERSION;
  j["quick"] = r.options.quick;
  j["repeats"] = r.run.repeats;
  j["steps"] = r.options.effective_steps();
  j["elapsed_s"] = r.elapsed_s;
  j["machine"] = {{"cpu", r.machine.cpu},
                  {"cpu_mhz", r.machine.cpu_mhz},
                  {"cores", r.machine.cores},
                  {"load_average_start", r.machine.load_start},
                  {"load_average_end", r.machine.load_end},
                  {"compiler", r.machine.compiler},
                  {"started_utc", r.machine.started_utc}};
  j["timing"] = {
      {"clock", "std::chrono::steady_clock around the solver's solve() only"},
      {"per_qp", "median over the passes; statistics over the QPs of these medians"},
      {"order", "per QP every solver once, the order rotated by QP and pass"},
      {"cubic_full_samples", r.run.cubic_full_samples},
      {"cubic_min_qps", r.run.cubic_min_qps},
      {"cubic_capped_repeats", r.run.cubic_capped_repeats},
      {"objective_tolerance", kObjectiveTolerance}};
  json solvers = json::array();
  for (const SolverResult& s : r.walk.solvers) {
    const SolverSpec& spec = find_solver(s.solver);
    solvers.push_back({{"name", spec.name},
                       {"description", spec.description},
                       {"accuracy", spec.accuracy == Accuracy::exact ? "exact" : "approximate"},
                       {"cubic", spec.cubic}});
  }
  j["solvers"] = solvers;

  // Every distinct sequence once: the sweep (uniform, by N) and the other scenarios.
  std::vector<const SequenceResult*> all;
  for (const SequenceResult& s : r.sweep) all.push_back(&s);
  bool walk_in_sweep = false;
  for (const SequenceResult& s : r.sweep) walk_in_sweep |= s.setup.samples == 75;
  if (!walk_in_sweep) all.insert(all.begin(), &r.walk);
  for (std::size_t i = 1; i < r.scenarios.size(); ++i) all.push_back(&r.scenarios[i]);
  json figures = json::array(), sequences = json::array();
  for (const SequenceResult* s : all) {
    sequences.push_back(sequence(*s));
    for (const SolverResult& sr : s->solvers) figures.push_back(figure(*s, sr));
  }
  j["sequences"] = sequences;
  j["figures"] = figures;

  json walk;
  walk["N"] = r.walk.setup.samples;
  walk["scenario"] = r.walk.setup.scenario;
  walk["t_s"] = r.walk.t;
  walk["active_set_exact"] = r.walk.reference_active_set;
  walk["objective"] = r.walk.reference_objective;
  json ws = json::object();
  for (const SolverResult& s : r.walk.solvers) {
    json e = {{"qp_index", s.qp_index},         {"time_us", s.time_us},
              {"iterations", s.iterations},     {"active_set", s.active_set},
              {"objective_error", s.objective_error}, {"com_difference_m", s.com_difference}};
    if (s.has_phases) e["form_us"] = s.form_us, e["qp_us"] = s.qp_us;
    ws[s.solver] = e;
  }
  walk["solvers"] = ws;
  j["walk"] = walk;

  json sweep;
  std::vector<int> sizes;
  for (const SequenceResult& s : r.sweep) sizes.push_back(s.setup.samples);
  sweep["sizes"] = sizes;
  sweep["preview_s"] = walking::to_seconds(paper_walk().preview);
  json slopes = json::array();
  for (const SlopeFit& f : r.slopes)
    slopes.push_back({{"solver", f.solver},
                      {"slope", f.slope},
                      {"slope_N_ge_75", f.slope_large},
                      {"sizes", f.sizes}});
  sweep["slopes"] = slopes;
  j["sweep"] = sweep;

  json cross = json::array();
  for (const Crossover& c : r.crossovers)
    cross.push_back({{"sparse", c.sparse},
                     {"dense", c.dense},
                     {"method", c.method},
                     {"N", c.method == "none" ? json(nullptr) : json(c.samples)},
                     {"time_us", c.method == "none" ? json(nullptr) : json(c.time_us)}});
  j["crossovers"] = cross;

  json scen = json::array();
  if (!r.scenarios.empty()) {
    const SequenceResult& u = r.scenarios.front();
    for (const SequenceResult& s : r.scenarios) {
      json ratios = json::object();
      for (const SolverResult& sr : s.solvers)
        ratios[sr.solver] = sr.time.median / u.find(sr.solver)->time.median;
      scen.push_back({{"scenario", s.setup.scenario}, {"median_ratio_to_uniform", ratios}});
    }
  }
  j["scenarios"] = scen;

  json aims = json::array();
  for (const Aim& a : r.aims)
    aims.push_back({{"aim", a.aim},
                    {"solver", a.solver},
                    {"value", number_or_null(a.value)},
                    {"target", a.target},
                    {"met", a.met}});
  j["aims"] = aims;
  return j.dump(1) + "\n";
}

std::string bench_table(const BenchResult& r) {
  std::string o;
  const Machine& m = r.machine;
  o += format("zmpc bench%s: %s, %d cores; load average %.2f %.2f %.2f at start, %.2f %.2f "
              "%.2f at end; %d passes; %.0f s\n",
              r.options.quick ? " --quick" : "", m.cpu.c_str(), m.cores, m.load_start[0],
              m.load_start[1], m.load_start[2], m.load_end[0], m.load_end[1], m.load_end[2],
              r.run.repeats, r.elapsed_s);
  o += "Times in us per QP: steady_clock around solve(); per QP the median over the passes, "
       "then median / p90 / max / min over the QPs.\n\n";

  const SequenceResult& w = r.walk;
  o += format("The paper's walk: N = %d, T = %.0f ms, %.1f s preview, %d QPs at t = %.2f..%.2f s "
              "(%d QPs of the initial double support left out, the loop stops where the final "
              "one begins)\n",
              w.setup.samples, 1e3 * w.T_min, walking::to_seconds(w.setup.preview), w.qps,
              w.first_t, w.last_t, w.excluded_initial);
  o += format("%-16s %8s %8s %8s %8s %15s %8s %8s %6s %6s %8s %8s %10s %9s\n", "solver",
              "median", "p90", "max", "min", "pass medians", "best", "cpu", "iter", "active",
              "form", "qp", "obj. err", "CoM diff");
  for (const SolverResult& s : w.solvers) {
    o += format("%-16s %8s %8s %8s %8s %7s-%-7s %8s %8s %6.2f %6.2f %8s %8s %10.1e %9.1e%s\n",
                s.solver.c_str(), us(s.time.median).c_str(), us(s.time.p90).c_str(),
                us(s.time.max).c_str(), us(s.time.min).c_str(), us(s.pass_median_min).c_str(),
                us(s.pass_median_max).c_str(), us(s.best.median).c_str(),
                us(s.cpu.median).c_str(), s.iterations_mean,
                s.active_set_mean,
                s.has_phases ? us(s.form.median).c_str() : "-",
                s.has_phases ? us(s.qp.median).c_str() : "-",
                s.accuracy == Accuracy::exact ? s.max_abs_objective_error : s.objective_error_max,
                s.max_com_difference, s.agrees ? "" : "  DISAGREES");
  }
  o += "(obj. err: the largest |f - f*| / max(|f*|, 1) against the exact active set, the "
       "largest gap f - f* for the approximate as-paper; CoM diff: the largest |c_k - c*_k| [m]; "
       "form / qp: the dense solver's phases, medians; pass medians: the median of each "
       "single pass, lowest-highest; best: the median over the QPs of each QP's fastest pass; "
       "cpu: the median of the thread's CPU time, which leaves out preemption)"
       "\n\n";

  if (!r.sweep.empty()) {
    o += "Scaling: the same walk, uniform T = 1.5 s / N; median [p90] per QP\n";
    o += format("%-6s %7s", "N", "QPs");
    for (const SolverResult& s : r.sweep.front().solvers) o += format(" %19s", s.solver.c_str());
    o += format(" %19s\n", "dense qp only");
    for (const SequenceResult& q : r.sweep) {
      o += format("%-6d %7d", q.setup.samples, q.qps);
      const SolverResult* dense = nullptr;
      for (const SolverResult& s : q.solvers) {
        std::string cell = us(s.time.median) + " [" + us(s.time.p90) + "]";
        if (static_cast<int>(s.qp_index.size()) != q.qps)
          cell = format("%d QPs ", static_cast<int>(s.qp_index.size())) + cell;
        o += format(" %19s", cell.c_str());
        if (s.solver == "dense") dense = &s;
      }
      o += format(" %19s\n", dense ? (us(dense->qp.median) + " [" + us(dense->qp.p90) + "]").c_str() : "-");
    }
    o += format("%-14s", "slope (all N)");
    for (const SlopeFit& f : r.slopes) o += format(" %19.2f", f.slope);
    o += format("\n%-14s", "slope (N>=75)");
    for (const SlopeFit& f : r.slopes) o += format(" %19.2f", f.slope_large);
    o += "\n";
    for (const Crossover& c : r.crossovers) {
      if (c.method == "none")
        o += format("crossover %s = %s: none in range\n", c.sparse.c_str(), c.dense.c_str());
      else
        o += format("crossover %s = %s: N = %.1f (%s), %s us\n", c.sparse.c_str(),
                    c.dense.c_str(), c.samples, c.method.c_str(), us(c.time_us).c_str());
    }
    o += "\n";
  }

  if (!r.scenarios.empty()) {
    o += "Sec. IV: the paper's walk (N = 75, 1.5 s preview) with nonuniform T and / or varying "
         "CoM height; median per QP (ratio to uniform)\n";
    o += format("%-24s %-15s %-13s", "scenario", "T [ms]", "c^z [m]");
    for (const SolverResult& s : r.scenarios.front().solvers) o += format(" %16s", s.solver.c_str());
    o += format(" %12s\n", "dense form");
    const SequenceResult& u = r.scenarios.front();
    for (const SequenceResult& q : r.scenarios) {
      o += format("%-24s %5.1f-%-9.1f %4.2f-%-8.2f", q.setup.scenario.c_str(), 1e3 * q.T_min,
                  1e3 * q.T_max, q.com_height_min, q.com_height_max);
      const SolverResult* dense = nullptr;
      for (const SolverResult& s : q.solvers) {
        const double ratio = s.time.median / u.find(s.solver)->time.median;
        o += format(" %16s", (us(s.time.median) + format(" (%.2f)", ratio)).c_str());
        if (s.solver == "dense") dense = &s;
      }
      o += format(" %12s\n", dense ? us(dense->form.median).c_str() : "-");
      o += format("%-24s %-15s %-13s", "  iterations, us/iter", "", "");
      for (const SolverResult& s : q.solvers)
        o += format(" %16s", format("%.2f, %s", s.iterations_mean,
                                    us(s.time.median / std::max(s.iterations_mean, 1e-9)).c_str())
                                 .c_str());
      o += "\n";
    }
    o += "(the dense baseline forms its condensed Hessian for every QP in every scenario: with "
         "T or h varying it must, and it does not cache it when they are constant either)\n\n";
  }

  if (!r.aims.empty()) {
    o += "The issue's aims (benchmark results on this machine, not tests):\n";
    for (const Aim& a : r.aims)
      o += format("  [%s] %-9s %s: %.3g\n", a.met ? "met" : "not met", a.solver.c_str(),
                  a.aim.c_str(), a.value);
  }
  return o;
}

void check_bench_outputs(const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(directory, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw std::runtime_error(printable_text(directory) + ": exists and is not a directory");
  for (const char* name : kBenchOutputs) require_replaceable((fs::path(directory) / name).string());
  require_replaceable((fs::path(directory) / "bench.json.tmp").string());
}

std::string write_bench_json(const BenchResult& result, const std::string& directory) {
  namespace fs = std::filesystem;
  check_bench_outputs(directory);
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec)
    throw std::runtime_error(printable_text(directory) +
                             ": cannot create the directory: " + ec.message());
  const std::string path = (fs::path(directory) / "bench.json").string();
  write_text_file(path, bench_json(result));
  return path;
}

std::string find_bench_plot_script(const std::string& explicit_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto exists = [&](const fs::path& p) { return !p.empty() && fs::is_regular_file(p, ec); };
  if (!explicit_path.empty()) return exists(explicit_path) ? explicit_path : "";
  if (const char* env = std::getenv("ZMPC_BENCH_PLOT_SCRIPT"); env != nullptr && *env != '\0')
    return exists(env) ? env : "";
  char exe[4096];
  const ssize_t len = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len > 0) {
    exe[len] = '\0';
    const fs::path relocated =
        fs::path(exe).parent_path().parent_path() / "share" / "zmpc" / "plot_bench.py";
    if (exists(relocated)) return relocated.string();
  }
  for (const char* p : {ZMPC_BENCH_PLOT_SCRIPT_INSTALL, ZMPC_BENCH_PLOT_SCRIPT_SOURCE})
    if (exists(p)) return p;
  return "";
}

}  // namespace zmpc::bench
