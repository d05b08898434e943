// bench.json of a small run: the documented fields (docs/bench.md, Sec. 5) with consistent
// values, one figure per solver, N and scenario, and the printed table.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "zmpc/bench/report.hpp"
#include "zmpc/bench/runner.hpp"
#include "cli_run.hpp"

namespace zmpc::bench {
namespace {

using nlohmann::json;

const BenchResult& small_run() {
  static const BenchResult r = [] {
    BenchOptions o;
    o.quick = true;
    o.repeats = 1;
    o.steps = 1;
    o.sizes = {10, 25, 75};
    return run_bench(o);
  }();
  return r;
}

void expect_keys(const json& j, const std::vector<std::string>& keys, const std::string& where) {
  for (const std::string& k : keys) EXPECT_TRUE(j.contains(k)) << where << " lacks " << k;
}

TEST(BenchJson, HasTheDocumentedFields) {
  const json j = json::parse(bench_json(small_run()));
  expect_keys(j, {"format", "zmpc_version", "quick", "repeats", "steps", "elapsed_s", "machine",
                  "timing", "solvers", "sequences", "figures", "walk", "sweep", "crossovers",
                  "scenarios", "aims"},
              "bench.json");
  EXPECT_EQ(j["format"], "zmpc-bench/1");
  const json& m = j["machine"];
  expect_keys(m, {"cpu", "cpu_mhz", "cores", "load_average_start", "load_average_end",
                  "compiler", "started_utc"},
              "machine");
  EXPECT_FALSE(m["cpu"].get<std::string>().empty());
  EXPECT_GE(m["cores"].get<int>(), 1);
  EXPECT_EQ(m["load_average_start"].size(), 3u);
  EXPECT_EQ(m["load_average_end"].size(), 3u);

  std::set<std::string> names;
  for (const json& s : j["solvers"]) names.insert(s["name"].get<std::string>());
  std::set<std::string> defaults;
  for (const SolverSpec& s : solver_table())
    if (s.by_default) defaults.insert(s.name);
  EXPECT_EQ(names, defaults);

  std::set<std::tuple<std::string, int, std::string>> seen;
  for (const json& f : j["figures"]) {
    expect_keys(f, {"solver", "N", "scenario", "qps", "passes", "median_us", "p90_us", "max_us",
                    "min_us", "mean_us", "best_median_us", "cpu_median_us", "pass_median_min_us",
                    "pass_median_max_us", "iterations", "iterations_max", "active_set",
                    "active_set_max", "form_median_us", "qp_median_us", "failures", "accuracy",
                    "agrees", "objective_error_max_abs", "com_difference_max_m"},
                "figure");
    const std::string solver = f["solver"];
    EXPECT_TRUE(seen.insert({solver, f["N"].get<int>(), f["scenario"]}).second)
        << "duplicate figure " << solver;
    EXPECT_LE(f["min_us"].get<double>(), f["median_us"].get<double>());
    EXPECT_LE(f["median_us"].get<double>(), f["p90_us"].get<double>());
    EXPECT_LE(f["p90_us"].get<double>(), f["max_us"].get<double>());
    // An active-set solve takes at least one EQP; a Goldfarb-Idnani solve may take no step
    // (when the unconstrained optimum is feasible).
    EXPECT_GE(f["iterations"].get<double>(), solver == "dense" ? 0.0 : 1.0) << solver;
    EXPECT_TRUE(f["agrees"].get<bool>()) << solver;
    EXPECT_EQ(f["failures"].get<int>(), 0) << solver;
    EXPECT_EQ(f["form_median_us"].is_number(), solver == "dense");
    if (f["accuracy"] == "exact") {
      EXPECT_LE(f["objective_error_max_abs"].get<double>(), 1e-9);
    }
  }
  // Every solver at every size of the sweep, and in every scenario at N = 75.
  for (const std::string& s : names) {
    for (int n : {10, 25, 75}) EXPECT_TRUE(seen.count({s, n, "uniform"})) << s << " " << n;
    for (const char* sc : {"nonuniform_T", "varying_h", "nonuniform_T+varying_h"})
      EXPECT_TRUE(seen.count({s, 75, sc})) << s << " " << sc;
  }

  const json& w = j["walk"];
  EXPECT_EQ(w["N"], 75);
  const std::size_t qps = w["t_s"].size();
  EXPECT_EQ(qps, 35u);
  EXPECT_EQ(w["active_set_exact"].size(), qps);
  for (const std::string& s : names) {
    ASSERT_TRUE(w["solvers"].contains(s)) << s;
    EXPECT_EQ(w["solvers"][s]["time_us"].size(), qps);
    EXPECT_EQ(w["solvers"][s]["active_set"].size(), qps);
  }
  EXPECT_TRUE(w["solvers"]["dense"].contains("form_us"));
  EXPECT_EQ(j["sweep"]["sizes"], json({10, 25, 75}));
  EXPECT_EQ(j["sweep"]["slopes"].size(), names.size());
  for (const json& c : j["crossovers"]) expect_keys(c, {"sparse", "dense", "method", "N"}, "crossover");
  EXPECT_EQ(j["scenarios"].size(), 4u);
}

// Issue 2's two time aims, each against the walk's own median.
TEST(BenchJson, AimsCarryTheTimeTargetsOfTheWalk) {
  const BenchResult& r = small_run();
  int found = 0;
  for (const Aim& a : r.aims) {
    const bool hot = a.aim == "median per QP at N = 75 under 5 us";
    const bool cold = a.aim == "median per QP at N = 75 under 10 us";
    if (!hot && !cold) continue;
    ++found;
    EXPECT_EQ(a.solver, hot ? "as-hot" : "as-cold");
    EXPECT_EQ(a.value, r.walk.find(a.solver)->time.median);
    EXPECT_EQ(a.target, hot ? 5.0 : 10.0);
    EXPECT_EQ(a.met, a.value < a.target);
  }
  EXPECT_EQ(found, 2);
}

TEST(BenchJson, TableAndFile) {
  const std::string table = bench_table(small_run());
  for (const char* s : {"The paper's walk", "Scaling", "Sec. IV", "as-hot", "dense", "load average"})
    EXPECT_NE(table.find(s), std::string::npos) << s;
  const std::filesystem::path dir = zmpc::test::temp_path("zmpc_bench_json");
  std::filesystem::remove_all(dir);
  const std::string path = write_bench_json(small_run(), dir.string());
  EXPECT_FALSE(std::filesystem::exists(dir / "bench.json.partial"));
  std::ifstream in(path);
  const json j = json::parse(in);
  EXPECT_EQ(j["figures"].size(), json::parse(bench_json(small_run()))["figures"].size());
}

// bench.json and the plots are replaced only when they are regular files (as `zmpc walk`'s
// outputs): a FIFO, a symlink or a directory of the same name stays as it is.
TEST(BenchJson, OutputsThatAreNotRegularFilesAreRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = zmpc::test::temp_path("zmpc_bench_outputs");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto message = [&](const std::string& out) {
    try {
      write_bench_json(small_run(), out);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ASSERT_EQ(::mkfifo((dir / "bench.json").c_str(), 0600), 0);
  EXPECT_EQ(message(dir.string()),
            (dir / "bench.json").string() + ": exists and is not a regular file: not replaced");
  EXPECT_TRUE(fs::is_fifo(dir / "bench.json"));
  fs::remove(dir / "bench.json");
  std::ofstream(dir / "elsewhere") << "keep";
  fs::create_symlink("elsewhere", dir / "scaling.png");
  EXPECT_NE(message(dir.string()).find("scaling.png: exists and is not a regular file"),
            std::string::npos);
  fs::remove(dir / "scaling.png");
  fs::create_directories(dir / "bench.json.tmp");
  EXPECT_NE(message(dir.string()).find("bench.json.tmp: exists and is not a regular file"),
            std::string::npos);
  fs::remove(dir / "bench.json.tmp");
  EXPECT_FALSE(fs::exists(dir / "bench.json"));
  EXPECT_EQ(message((dir / "elsewhere").string()),
            (dir / "elsewhere").string() + ": exists and is not a directory");
  // Regular files are replaced.
  std::ofstream(dir / "bench.json") << "old";
  EXPECT_EQ(message(dir.string()), "");
  std::ifstream in(dir / "bench.json");
  EXPECT_NO_THROW(json::parse(in));
}

}  // namespace
}  // namespace zmpc::bench
