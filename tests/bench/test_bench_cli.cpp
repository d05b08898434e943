// `zmpc bench --quick` end to end: it finishes (CTest TIMEOUT, no timing assertion), exits 0,
// writes a complete bench.json and a table, and plots or warns; bad options exit 2.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using zmpc::test::CliRun;
using zmpc::test::slurp;

CliRun zmpc(const std::string& args, const std::string& tag) {
  return zmpc::test::run_shell("'" + std::string(ZMPC_CLI) + "' " + args,
                               zmpc::test::temp_path("zmpc_bench_cli_" + tag));
}

TEST(BenchCli, QuickRunFinishesWithEveryOutput) {
  const fs::path out = zmpc::test::temp_path("zmpc_bench_quick");
  fs::remove_all(out);
  const CliRun r = zmpc("bench --quick --out '" + out.string() + "' --plot-script '" +
                            ZMPC_BENCH_PLOT_SCRIPT + "'",
                        "quick");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "bench.json"));
  EXPECT_FALSE(fs::exists(out / "bench.json.partial"));
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "bench.json"));
  EXPECT_TRUE(j["quick"].get<bool>());
  EXPECT_EQ(j["sweep"]["sizes"], nlohmann::json({10, 25, 75, 150, 300, 750}));
  for (const auto& f : j["figures"]) {
    EXPECT_TRUE(f["agrees"].get<bool>()) << f["solver"] << " N = " << f["N"];
    for (const char* k : {"solver", "N", "scenario", "median_us", "p90_us", "max_us", "min_us",
                          "iterations", "active_set"})
      EXPECT_TRUE(f.contains(k)) << k;
  }
  EXPECT_NE(r.out.find("The paper's walk"), std::string::npos);
  EXPECT_NE(r.out.find("crossover"), std::string::npos);
  // Plots, or a warning saying why not.
  const bool plots = fs::exists(out / "fig1.png") && fs::exists(out / "scaling.png") &&
                     fs::exists(out / "scenarios.png");
  EXPECT_TRUE(plots || r.err.find("plots skipped") != std::string::npos) << r.err;
}

TEST(BenchCli, BadOptionsExitTwo) {
  const fs::path out = zmpc::test::temp_path("zmpc_bench_bad");
  for (const char* args : {"--repeat 0", "--solvers nope", "--sizes 25,10", "--sizes 1"}) {
    const CliRun r = zmpc(std::string("bench --quick --no-plots -q --out '") + out.string() +
                              "' " + args,
                          "bad");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("zmpc: ", 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(out / "bench.json")) << args;
  }
}

}  // namespace
