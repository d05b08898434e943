// `zmpc` at the edges of its input and output: -o onto a symlink or a FIFO, solver.csv on
// rows without a solution, one stderr line on a failing exit, scenarios that are not
// regular files, stdout write errors, messages that stay valid UTF-8 and escaped, and
// `bench --sizes` against the dense solver's capacity, and bench outputs that are not regular
// files.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "csv.hpp"

namespace {

namespace fs = std::filesystem;
using zmpc::test::CliRun;
using zmpc::test::slurp;
using zmpc::test::valid_utf8;

fs::path scratch(const std::string& tag) {
  const fs::path dir = zmpc::test::temp_path("zmpc_cli_edges_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }
std::string quoted(const fs::path& p) { return quoted(p.string()); }

/// Runs `sh -c SCRIPT` where $Z is the zmpc executable; stdout and stderr are captured
/// unless the script redirects them itself.
CliRun run(const std::string& script, const fs::path& dir) {
  return zmpc::test::run_shell("Z=" + quoted(std::string(ZMPC_CLI)) + "; " + script, dir);
}

/// Exactly one line.
bool one_line(const std::string& s) {
  return !s.empty() && s.back() == '\n' && std::count(s.begin(), s.end(), '\n') == 1;
}

const std::string kData = ZMPC_CLI_DATA;
const std::string kGood = kData + "/good.json";
const std::string kStraight = std::string(ZMPC_EXAMPLES_DIR) + "/straight.yaml";

// --- A: -o onto something that is not a regular file ----------------------------------

TEST(CliOutput, SolveThroughASymlinkWritesItsTarget) {
  const fs::path dir = scratch("symlink");
  std::ofstream(dir / "target") << "keep\n";
  fs::create_symlink("target", dir / "link");
  const CliRun r = run("$Z solve " + quoted(kGood) + " -o " + quoted(dir / "link"), dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_NE(slurp(dir / "target").find("\"status\": \"solved\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "link.tmp"));
  EXPECT_FALSE(fs::exists(dir / "target.tmp"));
  // A dangling link: its target is created, the link stays.
  fs::create_symlink("new_target", dir / "dangling");
  const CliRun d = run("$Z solve " + quoted(kGood) + " -o " + quoted(dir / "dangling"), dir);
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
  EXPECT_NE(slurp(dir / "new_target").find("\"status\": \"solved\""), std::string::npos);
}

TEST(CliOutput, SolveIntoAFifoKeepsTheFifo) {
  const fs::path dir = scratch("fifo");
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliRun r = run("$Z solve " + quoted(kGood) + " -o " + quoted(fifo) + " & pid=$!; " +
                           "timeout 20 cat " + quoted(fifo) + " > " + quoted(dir / "got") +
                           "; wait $pid",
                       dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_NE(slurp(dir / "got").find("\"status\": \"solved\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "fifo.tmp"));
}

TEST(CliOutput, SolveIntoADirectoryFailsInOneLine) {
  const fs::path dir = scratch("outdir");
  fs::create_directories(dir / "d");
  const CliRun r = run("$Z solve " + quoted(kGood) + " -o " + quoted(dir / "d"), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("/d: cannot write: "), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(dir / "d"));
}

// --- B: solver.csv rows of QPs without a solution --------------------------------------

TEST(CliWalk, SolverCsvLeavesUndefinedNumbersEmpty) {
  const fs::path dir = scratch("invalid_rows");
  const CliRun r = run("$Z walk " + quoted(kData + "/walk_invalid_problem_rows.yaml") +
                           " --out " + quoted(dir / "out") + " --no-plots -q",
                       dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const zmpc::test::Csv csv = zmpc::test::read_csv((dir / "out" / "solver.csv").string());
  ASSERT_TRUE(csv.has("status") && csv.has("objective") && csv.has("kkt_relative"));
  int invalid = 0;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    for (const std::string& x : csv.rows[i]) {
      EXPECT_EQ(x.find("inf"), std::string::npos) << "row " << i;
      EXPECT_EQ(x.find("nan"), std::string::npos) << "row " << i;
    }
    // Rows of QPs rejected before a solve: no objective, no residual (empty, not inf).
    if (csv.text(i, "status") == "invalid_problem") {
      ++invalid;
      EXPECT_EQ(csv.text(i, "objective"), "") << "row " << i;
      EXPECT_EQ(csv.text(i, "kkt_relative"), "") << "row " << i;
    }
    if (csv.text(i, "status") == "solved") {
      EXPECT_NE(csv.text(i, "objective"), "") << "row " << i;
    }
  }
  EXPECT_GT(invalid, 0);
}

// --- C: one stderr line when the exit code is not 0 ------------------------------------

TEST(CliWalk, AFallWithUnsolvedQpsIsOneLine) {
  const fs::path dir = scratch("fall_failures");
  const CliRun r = run("$Z walk " + quoted(kData + "/walk_fall_with_failures.yaml") +
                           " --out " + quoted(dir / "out") + " --no-plots -q",
                       dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("zmpc: the walk fell at t = ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("12 of 72 QPs not solved (see solver.csv)"), std::string::npos) << r.err;
  // With plots asked for and no interpreter: that warning is folded in too.
  const CliRun p = run("$Z walk " + quoted(kData + "/walk_fall_with_failures.yaml") +
                           " --out " + quoted(dir / "out") + " --python /nonexistent/py -q",
                       dir);
  EXPECT_EQ(p.exit_code, 3) << p.err;
  EXPECT_TRUE(one_line(p.err)) << p.err;
  EXPECT_NE(p.err.find("plots skipped"), std::string::npos) << p.err;
}

// --- F: scenarios that are not regular files; stdout write errors ----------------------

// The scenario's name goes into the summary on stdout: a control sequence in it (a YAML
// "\e" escape) is printed escaped, not sent to the terminal.
TEST(CliWalk, TheNameInTheSummaryIsEscaped) {
  const fs::path dir = scratch("name_escape");
  std::string text = slurp(std::string(ZMPC_EXAMPLES_DIR) + "/straight.yaml");
  const std::size_t at = text.find("name: straight");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "name: \"bad\\e[31mname\"");
  std::ofstream(dir / "scenario.yaml") << text;
  const CliRun r = run("$Z walk " + quoted(dir / "scenario.yaml") + " --out " +
                           quoted(dir / "out") + " --no-plots",
                       dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.rfind("bad\\x1b[31mname: walked to the end", 0), 0u) << r.out;
}

TEST(CliWalk, ADirectoryIsNotAScenario) {
  const fs::path dir = scratch("dir_scenario");
  const CliRun r = run("$Z walk " + quoted(dir) + " --out " + quoted(dir / "out") + " -q", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "zmpc: " + dir.string() + ": is a directory, not a scenario file\n");
}

TEST(CliWalk, ReadsStdinAndPipes) {
  const fs::path dir = scratch("stdin");
  const CliRun r = run("$Z walk - --out " + quoted(dir / "out") + " --no-plots -q < " +
                           quoted(kStraight),
                       dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(dir / "out" / "summary.json").find("\"source\": \"<stdin>\""),
            std::string::npos);
  const CliRun bad = run("printf 'robot: [1\\n' | $Z walk - --out " + quoted(dir / "out") +
                             " --no-plots -q",
                         dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("zmpc: <stdin>:", 0), 0u) << bad.err;
  EXPECT_TRUE(one_line(bad.err)) << bad.err;
  // A pipe given by name (bash's process substitution).
  const CliRun p = run("bash -c '\"$0\" walk <(cat \"$1\") --out \"$2\" --no-plots -q' \"$Z\" " +
                           quoted(kStraight) + " " + quoted(dir / "out2"),
                       dir);
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_TRUE(fs::exists(dir / "out2" / "summary.json"));
}

TEST(CliWalk, AStdoutWriteErrorFails) {
  const fs::path dir = scratch("stdout_closed");
  // stdout closed: every write to it fails (EBADF).
  const CliRun r = run("$Z walk " + quoted(kStraight) + " --out " + quoted(dir / "out") +
                           " --no-plots >&-; echo $? > " + quoted(dir / "rc"),
                       dir);
  EXPECT_EQ(slurp(dir / "rc"), "2\n");
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("zmpc: <stdout>: cannot write: ", 0), 0u) << r.err;
}

// --- G: messages valid UTF-8, control characters in file names escaped ----------------

TEST(CliMessages, InvalidUtf8InTheInputIsEscaped) {
  const fs::path dir = scratch("utf8");
  std::ofstream(dir / "f.json", std::ios::binary) << "\xff\xfe";
  const CliRun r = run("$Z solve " + quoted(dir / "f.json"), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_TRUE(valid_utf8(r.err)) << r.err;
  EXPECT_NE(r.err.find("\\xff"), std::string::npos) << r.err;
}

TEST(CliMessages, ControlCharactersInFileNamesAreEscaped) {
  const fs::path dir = scratch("esc_name");
  const fs::path bad = dir / "bad\x1b[31m.json";
  std::ofstream(bad) << "{";
  const CliRun r = run("$Z solve " + quoted(bad), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad\\x1b[31m.json: invalid JSON"), std::string::npos) << r.err;
  const CliRun missing = run("$Z solve " + quoted(dir / "no\x1b\xff.json"), dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no\\x1b\\xff.json: cannot open"), std::string::npos)
      << missing.err;
}

// --- H: bench --sizes against the dense solver's capacity ------------------------------

TEST(CliBench, SizesAboveTheDenseLimitNameTheOption) {
  const fs::path dir = scratch("bench_sizes");
  const CliRun r = run("$Z bench --quick --no-plots -q --no-scenarios --out " +
                           quoted(dir / "out") + " --sizes 10,3000",
                       dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  for (const char* part : {"--sizes", "3000", "2000", "dense", "--solvers"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "bench.json"));
}

// An output that is not ours to replace is named before the benchmark runs (one stderr
// line, no progress lines before it), and stays as it is.
TEST(CliBench, OutputsThatAreNotRegularFilesAreRefusedBeforeTheRun) {
  const fs::path dir = scratch("bench_outputs");
  fs::create_directories(dir / "out");
  ASSERT_EQ(::mkfifo((dir / "out" / "fig1.png").c_str(), 0600), 0);
  const CliRun r =
      run("$Z bench --quick --no-scenarios --out " + quoted(dir / "out") + " --sizes 10", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("fig1.png: exists and is not a regular file: not replaced"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_fifo(dir / "out" / "fig1.png"));
  EXPECT_FALSE(fs::exists(dir / "out" / "bench.json"));
  std::ofstream(dir / "file") << "keep";
  const CliRun file = run("$Z bench --quick --out " + quoted(dir / "file"), dir);
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_NE(file.err.find("file: exists and is not a directory"), std::string::npos) << file.err;
  EXPECT_EQ(slurp(dir / "file"), "keep");
}

}  // namespace
