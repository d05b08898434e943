// What load_scenario / parse_scenario accept as input: one YAML document, the nesting limit
// applied to the structure only (not to comments and quoted strings), files that are not
// regular files, and messages that stay valid UTF-8 whatever bytes the file holds.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include "cli_run.hpp"
#include "scenario_text.hpp"
#include "zmpc/walking/scenario.hpp"

namespace zmpc::walking {
namespace {

namespace fs = std::filesystem;
using test::valid_utf8;

using test::error_of;
using test::kBase;
using test::replaced;

TEST(ScenarioInput, ASecondDocumentIsRejectedNamingItsLine) {
  // The base's 19 lines, then the marker on line 20.
  const std::string text = std::string(kBase) + "---\nrobot: {com_height: .nan}\nbogus: [x\n";
  const std::string e = error_of(text);
  EXPECT_EQ(e.rfind("walk.yaml:20: ", 0), 0u) << e;
  EXPECT_NE(e.find("second YAML document"), std::string::npos) << e;
  // An empty second document too; one document with explicit markers is fine.
  EXPECT_NE(error_of(std::string(kBase) + "---\n").find("second YAML document"),
            std::string::npos);
  EXPECT_EQ(error_of("---\n" + std::string(kBase) + "...\n"), "");
  EXPECT_EQ(error_of("%YAML 1.2\n---\n" + std::string(kBase)), "");
}

TEST(ScenarioInput, BracketsInCommentsAndQuotedStringsAreNotNesting) {
  const std::string deep(100, '[');
  EXPECT_EQ(error_of(std::string(kBase) + "# " + deep + "\n"), "");
  EXPECT_EQ(error_of(replaced("name: base", "name: base  # {{{" + deep)), "");
  EXPECT_EQ(parse_scenario(replaced("name: base", "name: \"(( " + deep + " \\\" ))\""),
                           "walk.yaml")
                .name,
            "(( " + deep + " \" ))");
  EXPECT_EQ(parse_scenario(replaced("name: base", "name: 'it''s " + deep + "'"), "walk.yaml")
                .name,
            "it's " + deep);
  EXPECT_EQ(error_of(replaced("  step_width: 0.2", "  step_width: 0.2 #" + deep)), "");
}

TEST(ScenarioInput, RealNestingIsStillRefused) {
  const std::string deep(100, '['), close(100, ']');
  const std::string nesting = "nesting deeper than 64";
  EXPECT_NE(error_of("robot: " + deep + close + "\n").find(nesting), std::string::npos);
  // A quote inside a plain scalar is text, not the start of a quoted string.
  EXPECT_NE(error_of("robot: [a '" + deep + "']\n").find(nesting), std::string::npos);
  EXPECT_NE(error_of("robot: [a#" + deep + "]\n").find(nesting), std::string::npos);
  // A quote that does not close on its line hides nothing on the following lines.
  EXPECT_NE(error_of("a: x\n  '\nb: " + deep + close + "\nc: '\n").find(nesting),
            std::string::npos);
  EXPECT_NE(error_of("a: \"x\n" + deep + "\"\n").find(nesting), std::string::npos);
}

// Numbers as YAML 1.2's core schema reads them (decimal, plain), as strict as the JSON
// reader: a quoted "0.8" is a string there and here.
TEST(ScenarioInput, NumbersAreDecimalPlainScalars) {
  const auto com = [](const std::string& v) {
    return error_of(replaced("com_height: 0.8", "com_height: " + v));
  };
  for (const char* ok : {"0.8", "+0.8", ".8", "8e-1", "0.8E0", "!!float 0.8", "!!int 1"})
    EXPECT_EQ(com(ok), "") << ok;
  EXPECT_NE(com("'0.8'").find("robot.com_height = 0.8: must be a number, not a quoted string"),
            std::string::npos)
      << com("'0.8'");
  EXPECT_NE(com("\"0.8\"").find("not a quoted string"), std::string::npos);
  EXPECT_NE(com("!!str 0.8").find("must be a number (not tagged tag:yaml.org,2002:str)"),
            std::string::npos)
      << com("!!str 0.8");
  EXPECT_NE(com("!mine 0.8").find("(not tagged !mine)"), std::string::npos);
  for (const char* bad : {"0x1p-1", "0x10", "0o7", "inf", "nan", "infinity", "1e", "1.2.3",
                          "0.8m", "1_000"}) {
    const std::string e = com(bad);
    EXPECT_NE(e.find(std::string("robot.com_height = ") + bad + ": must be a number"),
              std::string::npos)
        << bad << ": " << e;
  }
  EXPECT_NE(com(".inf").find("must be finite"), std::string::npos);
  EXPECT_NE(com("1e999").find("must be finite"), std::string::npos);

  const auto samples = [](const std::string& v) {
    return error_of(replaced("samples: 75", "samples: " + v));
  };
  for (const char* ok : {"75", "+75", "075", "!!int 75"}) EXPECT_EQ(samples(ok), "") << ok;
  for (const char* bad : {"7.5e1", "75.0", "0x4b", "1e2"})
    EXPECT_NE(samples(bad).find("preview.samples = " + std::string(bad) + ": must be an integer"),
              std::string::npos)
        << bad << ": " << samples(bad);
  EXPECT_NE(samples("'75'").find("must be an integer, not a quoted string"), std::string::npos);
  EXPECT_NE(samples("!!float 75").find("(not tagged tag:yaml.org,2002:float)"),
            std::string::npos);

  const std::string check = std::string(kBase) + "solver:\n  name: as\n  check_kkt: ";
  EXPECT_EQ(error_of(check + "false\n"), "");
  EXPECT_EQ(error_of(check + "!!bool true\n"), "");
  EXPECT_NE(error_of(check + "'false'\n").find("solver.check_kkt = false: must be true or "
                                               "false, not a quoted string"),
            std::string::npos)
      << error_of(check + "'false'\n");
}

// A walk of more than kLongWalkControlSteps control steps is valid, with a warning of the
// size of its outputs (0.43 kB per step: 256 kB for the 595 steps of examples/straight.yaml).
TEST(ScenarioInput, LongWalksAreWarnedOf) {
  EXPECT_TRUE(parse_scenario(kBase, "walk.yaml").warnings.empty());
  // 1 + 4 * 0.8 + 0.7 + 20000 s at 0.02 s: 1 000 245 control steps.
  const Scenario s = parse_scenario(
      replaced("final_double_support: 2.0", "final_double_support: 20000"), "walk.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("control steps: expect about 430 MB of CSV output"),
            std::string::npos)
      << s.warnings[0];
  EXPECT_TRUE(parse_scenario(replaced("final_double_support: 2.0", "final_double_support: 19990"),
                             "walk.yaml")
                  .warnings.empty());
}

TEST(ScenarioInput, MessagesAreValidUtf8) {
  const std::string bad = error_of(replaced("com_height: 0.8", "com_height: \"\xff\xfe\""));
  EXPECT_NE(bad.find("robot.com_height = \\xff\\xfe: must be a number"), std::string::npos)
      << bad;
  EXPECT_TRUE(valid_utf8(bad)) << bad;
  // Valid UTF-8 passes unchanged; a shortened value does not cut a character in two.
  const std::string e_acute = "\xc3\xa9";
  const std::string accented = error_of(replaced("com_height: 0.8", "com_height: " + e_acute));
  EXPECT_NE(accented.find("= " + e_acute + ": must be a number"), std::string::npos)
      << accented;
  for (int pad = 30; pad < 40; ++pad) {
    std::string value(static_cast<std::size_t>(pad), 'a');
    for (int i = 0; i < 6; ++i) value += e_acute;
    const std::string e = error_of(replaced("com_height: 0.8", "com_height: " + value));
    EXPECT_TRUE(valid_utf8(e)) << e;
    EXPECT_NE(e.find("...: must be a number"), std::string::npos) << e;
  }
  // A lone continuation byte, a truncated sequence, an overlong and a surrogate.
  for (const char* bytes : {"\x80", "\xc3", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80"}) {
    const std::string e = error_of(replaced("com_height: 0.8", std::string("com_height: \"") +
                                                                   bytes + "x\""));
    EXPECT_TRUE(valid_utf8(e)) << e;
    EXPECT_NE(e.find("\\x"), std::string::npos) << e;
  }
}

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = zmpc::test::temp_path("zmpc_scenario_input");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

std::string load_error(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_F(ScratchDir, ADirectoryIsNamedAsSuch) {
  const std::string e = load_error(dir_.string());
  EXPECT_EQ(e, dir_.string() + ": is a directory, not a scenario file");
}

/// Writes `size` bytes of `text` repeated into a FIFO from another thread.
void feed_fifo(const fs::path& fifo, const std::string& text, std::size_t size) {
  const int fd = ::open(fifo.c_str(), O_WRONLY);
  if (fd < 0) return;
  std::size_t written = 0;
  while (written < size) {
    const std::size_t n = std::min(text.size(), size - written);
    const ssize_t w = ::write(fd, text.data(), n);
    if (w <= 0) break;  // the reader stopped (EPIPE; SIGPIPE is ignored)
    written += static_cast<std::size_t>(w);
  }
  ::close(fd);
}

TEST_F(ScratchDir, AFifoIsReadWithTheSizeLimit) {
  ::signal(SIGPIPE, SIG_IGN);
  const fs::path fifo = dir_ / "walk.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  {
    const std::string base = kBase;
    std::thread writer(feed_fifo, fifo, base, base.size());
    std::string error;
    Scenario sc;
    try {
      sc = load_scenario(fifo.string());
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
    writer.join();
    EXPECT_EQ(error, "");
    EXPECT_EQ(sc.name, "base");
  }
  {
    std::thread writer(feed_fifo, fifo, std::string(1 << 16, '#'), kMaxScenarioBytes + 100000);
    const std::string e = load_error(fifo.string());
    writer.join();
    EXPECT_EQ(e, fifo.string() + ": larger than the limit of " +
                     std::to_string(kMaxScenarioBytes) + " bytes");
  }
}

TEST(ScenarioInput, DevNullIsAnEmptyScenario) {
  EXPECT_EQ(load_error("/dev/null"), "/dev/null: empty scenario");
}

}  // namespace
}  // namespace zmpc::walking
