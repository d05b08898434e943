// `zmpc walk` end to end: exit codes, one-line errors, no complete-looking output after a
// failure, plots or a warning instead.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using zmpc::test::CliRun;
using zmpc::test::slurp;

CliRun zmpc(const std::string& args, const std::string& tag) {
  return zmpc::test::run_shell("'" + std::string(ZMPC_CLI) + "' " + args,
                               zmpc::test::temp_path("zmpc_cli_" + tag));
}

fs::path fresh_dir(const std::string& tag) {
  const fs::path dir = zmpc::test::temp_path("zmpc_walk_cli_" + tag);
  fs::remove_all(dir);
  return dir;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = zmpc::test::temp_path(name);
  std::ofstream(p) << text;
  return p;
}

std::string example(const std::string& name) {
  return std::string(ZMPC_EXAMPLES_DIR) + "/" + name + ".yaml";
}

std::string with(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(example(name));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

bool is_png(const fs::path& p) {
  const std::string s = slurp(p);
  return s.size() > 1000 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(WalkCli, WalksAndWritesEveryFile) {
  const fs::path out = fresh_dir("ok");
  const CliRun r = zmpc("walk '" + example("straight") + "' --out '" + out.string() +
                         "' --no-plots",
                     "ok");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("walked to the end"), std::string::npos) << r.out;
  for (const char* f : {"trajectory.csv", "footsteps.csv", "solver.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_EQ(j["failures"].get<int>(), 0);
}

TEST(WalkCli, BadInputIsOneLineAndExitCode2) {
  const std::string text = with("straight", "single_support: 0.7", "single_support: -0.1");
  const fs::path bad = write_file("bad_walk.yaml", text);
  const std::string before = text.substr(0, text.find("single_support: -0.1"));
  const auto line = std::count(before.begin(), before.end(), '\n') + 1;
  const fs::path out = fresh_dir("bad");
  const CliRun r = zmpc("walk '" + bad.string() + "' --out '" + out.string() + "'", "bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "zmpc: " + bad.string() + ":" + std::to_string(line) +
                       ": timing.single_support = -0.1: must be positive\n");
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const CliRun missing = zmpc("walk /nonexistent.yaml --out '" + out.string() + "'", "missing");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err.find("zmpc: /nonexistent.yaml: cannot open"), 0u) << missing.err;
  const CliRun usage = zmpc("walk '" + example("straight") + "'", "usage");  // no --out
  EXPECT_EQ(usage.exit_code, 2);
}

TEST(WalkCli, AFallExitsWith3) {
  const fs::path push = write_file(
      "fall_walk.yaml", with("push", "impulse: [0, 4]", "impulse: [0, 20]"));
  const fs::path out = fresh_dir("fall");
  const CliRun r = zmpc("walk '" + push.string() + "' --out '" + out.string() + "' --no-plots",
                     "fall");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("FELL"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("the walk fell at t = "), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(j["fell"].get<bool>());
}

// With footstep adaptation too: a push beyond what adapted steps recover reports a fall and
// exits 3; one they recover exits 0 (examples/push/, docs/walking.md Sec. 11.4).
TEST(WalkCli, AdaptiveWalkReportsAFallOrWalks) {
  const std::string dir = std::string(ZMPC_EXAMPLES_DIR) + "/push/";
  const fs::path out = fresh_dir("adaptive_fall");
  const CliRun r = zmpc("walk '" + dir + "adaptive_10.0.yaml' --out '" + out.string() +
                         "' --no-plots",
                     "adaptive_fall");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("the walk fell at t = "), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(j["fell"].get<bool>());
  EXPECT_TRUE(j["adaptation"]["enabled"].get<bool>());
  const fs::path ok = fresh_dir("adaptive_walks");
  const CliRun w = zmpc("walk '" + dir + "adaptive_9.0.yaml' --out '" + ok.string() +
                         "' --no-plots",
                     "adaptive_walks");
  EXPECT_EQ(w.exit_code, 0) << w.err;
  EXPECT_FALSE(nlohmann::json::parse(slurp(ok / "summary.json"))["fell"].get<bool>());
}

TEST(WalkCli, PlotsOrAWarning) {
  // Without a usable interpreter: a warning, not an error.
  const fs::path out = fresh_dir("nopython");
  const CliRun r = zmpc("walk '" + example("straight") + "' --out '" + out.string() +
                         "' --python /nonexistent/python3",
                     "nopython");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("warning: plots skipped: /nonexistent/python3 not found"),
            std::string::npos)
      << r.err;
  // With /usr/bin/python3 and matplotlib: three PNGs.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const fs::path plots = fresh_dir("plots");
  const CliRun p = zmpc("walk '" + example("turning") + "' --out '" + plots.string() +
                         "' --plot-script '" + ZMPC_PLOT_SCRIPT + "'",
                     "plots");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(p.err, "");
  for (const char* f : {"top_view.png", "time_series.png", "solve_time.png"})
    EXPECT_TRUE(is_png(plots / f)) << f;
}

}  // namespace
