// Bad files (issue 7) that the readers' own tests leave out: deep nesting of every kind,
// sizes at and past the limits, binary garbage, aliases, tags, line endings, N at the
// limits. Each either reads into a valid problem (scenario: a valid first QP) or throws
// std::invalid_argument with one line naming the source. docs/robustness.md, Sec. 1.

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "zmpc/io/problem_json.hpp"
#include "zmpc/walking/scenario.hpp"

namespace zmpc {
namespace {

using walking::parse_scenario;
using walking::Scenario;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string& straight() {
  static const std::string text = slurp(std::string(ZMPC_EXAMPLES_DIR) + "/straight.yaml");
  return text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// "" when the scenario parses into a valid first QP, else the error (checked to be one
/// line starting with the source name).
std::string scenario_error(const std::string& text) {
  try {
    const Scenario sc = parse_scenario(text, "walk.yaml");
    const walking::WalkPlan plan = sc.plan();
    walking::PreviewBuilder builder(sc.preview, sc.control_period);
    Problem p;
    p.weights = sc.weights;
    builder.build(plan, sc.height, 0, walking::CoMState{}, p);
    EXPECT_TRUE(check_problem(p).ok) << check_problem(p).message;
    return "";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("walk.yaml", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_LT(m.size(), 400u) << m;
    return m.empty() ? "(empty message)" : m;
  }
}

std::string json_error(const std::string& text) {
  try {
    const Problem p = problem_from_json(text);
    EXPECT_TRUE(check_problem(p).ok);
    return "";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_LT(m.size(), 400u) << m;
    return m.empty() ? "(empty message)" : m;
  }
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(BadScenario, TheExampleIsGood) { EXPECT_EQ(scenario_error(straight()), ""); }

TEST(BadScenario, DeepNestingOfEveryKind) {
  // Flow collections: refused past 64 levels before yaml-cpp recurses into them.
  EXPECT_TRUE(contains(scenario_error("robot: " + std::string(100000, '[')),
                       "nesting deeper than 64 levels"));
  EXPECT_TRUE(contains(scenario_error("robot: " + std::string(65, '{')), "nesting deeper"));
  // Block sequences on one line, "- - - ... x", two bytes a level.
  std::string dashes;
  for (int i = 0; i < 1000000; ++i) dashes += "- ";
  EXPECT_NE(scenario_error(dashes + "x\n"), "");
  // Block mappings by indentation (n^2 / 2 bytes for n levels: 2800 levels within 4 MiB).
  std::string indented;
  for (int i = 0; i < 2800; ++i) indented += std::string(static_cast<std::size_t>(i), ' ') + "a:\n";
  EXPECT_NE(scenario_error(indented), "");
  // An alias bomb: each level refers to the previous one ten times (yaml-cpp shares the
  // nodes, the reader never expands them: rejected as an unknown key at once).
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 30; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
    for (int j = 1; j < 10; ++j) bomb += ", " + prev;
    bomb += "]\n";
  }
  EXPECT_TRUE(contains(scenario_error(bomb + straight()), "a0: unknown key"));
}

TEST(BadScenario, SizesAtAndPastTheLimits) {
  // Past 4 MiB: refused before parsing.
  const std::string big = straight() + "#" + std::string(walking::kMaxScenarioBytes, 'x') + "\n";
  EXPECT_TRUE(contains(scenario_error(big), "larger than the limit"));
  // A comment that brings the file to exactly the limit still parses.
  std::string at_limit = straight() + "#";
  at_limit += std::string(walking::kMaxScenarioBytes - at_limit.size() - 1, 'x') + "\n";
  ASSERT_EQ(at_limit.size(), walking::kMaxScenarioBytes);
  EXPECT_EQ(scenario_error(at_limit), "");
  // N: 1 .. 10000 samples.
  EXPECT_NE(scenario_error(replaced(straight(), "samples: 75", "samples: 10001")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "samples: 75", "samples: 0")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "samples: 75", "samples: -75")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "samples: 75", "samples: 7.5")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "samples: 75", "samples: 1e100")), "");
  EXPECT_EQ(scenario_error(replaced(straight(), "samples: 75", "samples: 1")), "");
  // A walk of more than 10^8 control steps: 150000 steps (33 hours) at a 1 ms control period.
  const std::string long_walk = replaced(
      replaced(straight(), "steps: 10", "steps: 150000"), "control_period: 0.02",
      "control_period: 0.001");
  EXPECT_TRUE(contains(scenario_error(long_walk), "control steps")) << scenario_error(long_walk);
  // Absurd times: a control period past 1 s, a sample period that makes b1 vanish.
  EXPECT_NE(scenario_error(replaced(straight(), "control_period: 0.02", "control_period: 2")),
            "");
  EXPECT_NE(scenario_error(replaced(straight(), "period: 0.02\n", "period: 0.5\n")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: 1e308")), "");
}

// The preview's sample lengths within ProblemLimits::min_T (10 us): the scenario reader
// used to accept periods from 1 us, and every QP of such a walk was invalid_problem.
TEST(BadScenario, PreviewPeriodBelowTheProblemLimitIsRejected) {
  ASSERT_EQ(ProblemLimits{}.min_T, 1e-5);
  std::string tiny = replaced(straight(), "control_period: 0.02", "control_period: 0.000001");
  const std::string below = replaced(tiny, "period: 0.02\n", "period: 0.000002\n");
  EXPECT_TRUE(contains(scenario_error(below), "preview.period = 0.000002: must be in [1e-05, "))
      << scenario_error(below);
  // At the limit: 10 us samples give valid problems (scenario_error checks the first QP).
  EXPECT_EQ(scenario_error(replaced(tiny, "period: 0.02\n", "period: 0.00001\n")), "");
  // A control period below min_T with samples that can last one control period: the
  // first sample (first_sample = control) or within a phase (sampling = aligned).
  tiny = replaced(tiny, "period: 0.02\n", "period: 0.00002\n");
  EXPECT_EQ(scenario_error(tiny), "");  // uniform, regular: every sample lasts 20 us
  const std::string control = replaced(tiny, "sampling: uniform",
                                       "sampling: uniform\n  first_sample: control");
  EXPECT_TRUE(contains(scenario_error(control), "control_period = 0.000001: must be at least"))
      << scenario_error(control);
  const std::string aligned = replaced(tiny, "sampling: uniform", "sampling: aligned");
  EXPECT_TRUE(contains(scenario_error(aligned), "control_period = 0.000001: must be at least"))
      << scenario_error(aligned);
  // The same control period with first_sample = control gives a first QP whose first sample
  // is 1 us long, which check_problem refuses: what the reader now prevents.
  Problem p;
  walking::PreviewSettings settings;
  settings.samples = 10;
  settings.period = 20;
  settings.first_sample = walking::FirstSample::control;
  walking::PreviewBuilder builder(settings, 1);
  const Scenario sc = parse_scenario(straight(), "walk.yaml");
  builder.build(sc.plan(), sc.height, 0, walking::CoMState{}, p);
  EXPECT_EQ(p.preview[0].T, 1e-6);
  EXPECT_FALSE(check_problem(p).ok);
}

// The other numbers a scenario feeds into the problems: generated footsteps (coordinates,
// angles) and impulses (the CoM velocity) within the ranges of their explicit forms.
TEST(BadScenario, GeneratedFootstepsAndImpulsesWithinTheExplicitRanges) {
  // Explicit footsteps take |x|, |y| <= 1e5 m and |theta| <= 1e3 rad; generated ones now
  // too (they could reach 1e7 m and 1.5e6 rad, past ProblemLimits::max_abs_coordinate).
  const std::string far = replaced(straight(), "first_swing: left",
                                   "first_swing: left\n  start: {x: 99999.9}");
  EXPECT_TRUE(contains(scenario_error(far),
                       "footsteps: generated footstep 2 at (x, y, theta) = (100000.1, "))
      << scenario_error(far);
  EXPECT_EQ(scenario_error(replaced(straight(), "first_swing: left",
                                    "first_swing: left\n  start: {x: 99990}")),
            "");
  const std::string spinning = replaced(replaced(straight(), "steps: 10", "steps: 1000"),
                                        "step_width: 0.2", "step_width: 0.2\n  turn: 1.5");
  EXPECT_TRUE(contains(scenario_error(spinning), "outside |x|, |y| <= 1e5 m, |theta| <= 1e3"))
      << scenario_error(spinning);
  // An impulse over the mass: at most 100 m/s per axis, as a velocity given directly.
  const std::string push = straight() + "disturbances:\n  - {t: 1.0, impulse: [";
  EXPECT_EQ(scenario_error(push + "4000, 0]}\n"), "");  // 100 m/s for 40 kg
  const std::string hard = scenario_error(push + "1e6, 0]}\n");  // 25000 m/s
  EXPECT_TRUE(contains(hard, "disturbances[0].impulse: too large: a velocity jump of 25000"))
      << hard;
  EXPECT_TRUE(contains(scenario_error(straight() + "disturbances:\n  - {t: 1.0, velocity: "
                                                   "[0, 101]}\n"),
                       "too large"));
}

// The reader's ranges for the CoM height lie within ProblemLimits::min_h, max_h: both ends
// give valid problems.
TEST(BadScenario, HeightsAtTheReadersLimitsGiveValidProblems) {
  EXPECT_EQ(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: 0.01")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: 0.0099")), "");
  EXPECT_EQ(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: 10")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: 10.01")), "");
  EXPECT_GE(0.01 / kGravity, ProblemLimits{}.min_h);
  EXPECT_LE(10.0 / kGravity, ProblemLimits{}.max_h);
}

// A quoted value or key holding a newline or another control character: the reader used
// to quote it verbatim, giving an error of two lines (`zmpc walk` printed it as such).
TEST(BadScenario, ValueOrKeyWithANewlineGivesOneLine) {
  // scenario_error checks that the message is one line.
  const std::string value =
      scenario_error(replaced(straight(), "com_height: 0.8", "com_height: \"0.8\\nx\""));
  EXPECT_TRUE(contains(value, "robot.com_height = 0.8\\nx: must be a number")) << value;
  const std::string key = scenario_error("\"na\\nme\": x\n" + straight());
  EXPECT_TRUE(contains(key, "na\\nme: unknown key")) << key;
  const std::string tab = scenario_error(replaced(straight(), "name: straight",
                                                  "name: \"a\\x01b\\tc\"\n\"\\r\": 1"));
  EXPECT_TRUE(contains(tab, "\\r: unknown key")) << tab;
  const std::string other = scenario_error(
      replaced(straight(), "com_height: 0.8", "com_height: \"a\\x01b\\tc\\x7f\""));
  EXPECT_TRUE(contains(other, "robot.com_height = a\\x01b\\tc\\x7f: must be a number"))
      << other;
  // A source name with a newline (a file name may hold one).
  try {
    parse_scenario("x: 1\n", "walk\n.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "walk\\n.yaml:1: x: unknown key (expected one of: name, robot, "
                           "footsteps, timing, control_period, preview, height, weights, "
                           "solver, disturbances, fall, adaptation)");
  }
}

TEST(BadScenario, GarbageTagsAndEncodings) {
  // NUL bytes, invalid UTF-8, control characters: a YAML error or an unknown key.
  std::string nul = straight();
  nul[nul.size() / 2] = '\0';
  EXPECT_NE(scenario_error(nul), "");
  EXPECT_NE(scenario_error(straight() + "\xff\xfe\x80: 1\n"), "");
  EXPECT_NE(scenario_error(std::string("\x01\x02\x03\x04", 4)), "");
  // Tags that turn numbers into NaN, infinity or strings.
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: !!float .nan")),
            "");
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: -.inf")), "");
  EXPECT_NE(scenario_error(replaced(straight(), "com_height: 0.8", "com_height: !!str 0.8x")),
            "");
  // Keys that are not strings, merge keys.
  EXPECT_NE(scenario_error(replaced(straight(), "robot:", "? [robot]\n:")), "");
  EXPECT_NE(scenario_error("<<: {name: x}\n" + straight()), "");
  // Windows line endings and a byte-order mark are fine.
  std::string crlf;
  for (char c : straight()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(scenario_error(crlf), "");
  EXPECT_EQ(scenario_error("\xef\xbb\xbf" + straight()), "");
}

TEST(BadScenario, TruncatedAtEveryLine) {
  // Cut after each line: the prefix is either a complete valid scenario (the optional
  // sections at the end) or an error naming the missing key.
  const std::string& text = straight();
  int rejected = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 1)) {
    if (!scenario_error(text.substr(0, at + 1)).empty()) ++rejected;
    if (!scenario_error(text.substr(0, at / 2)).empty()) ++rejected;
  }
  EXPECT_GT(rejected, 20);
}

TEST(BadJson, DeepNestingAndSampleLimit) {
  for (const char* prefix : {"", "{\"preview\": [{\"zmp_ref\": ", "{\"weights\": "}) {
    const std::string m = json_error(prefix + std::string(1000000, '['));
    EXPECT_NE(m, "") << prefix;
    EXPECT_FALSE(contains(m, "invalid JSON")) << m;  // refused at the first wrong bracket
  }
  EXPECT_NE(json_error(std::string(1000000, '{')), "");
  // One sample more than max_samples: refused while parsing (the default limit is 100000,
  // docs/robustness.md; 1000 here keeps the test fast under the sanitizers).
  EXPECT_EQ(ProblemLimits{}.max_samples, 100000);
  const std::string sample =
      R"({"T": 0.02, "h": 0.08, "theta": 0, "zmp_ref": [0, 0], "zmp_min": [-1, -1],)"
      R"( "zmp_max": [1, 1]})";
  const auto document = [&](int samples) {
    std::string doc = R"({"weights": {"zmp": 1, "velocity": 1, "acceleration": 0, "jerk": 1},)"
                      R"( "initial_state": {"h": 0.08, "zmp": [0, 0], "velocity": [0, 0],)"
                      R"( "acceleration": [0, 0]}, "preview": [)";
    for (int k = 0; k < samples; ++k) (doc += k ? "," : "") += sample;
    return doc + "]}";
  };
  ProblemLimits limits;
  limits.max_samples = 1000;
  EXPECT_EQ(problem_from_json(document(1000), limits).size(), 1000);
  try {
    problem_from_json(document(1001), limits);
    ADD_FAILURE() << "1001 samples accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "preview: more than 1000 samples (max_samples)");
  }
}

TEST(BadJson, NumbersAtTheEdges) {
  const auto doc = [](const std::string& T) {
    return R"({"weights": {"zmp": 1, "velocity": 1, "acceleration": 0, "jerk": 1},)"
           R"( "initial_state": {"h": 0.08, "zmp": [0, 0], "velocity": [0, 0],)"
           R"( "acceleration": [0, 0]}, "preview": [{"T": )" +
           T + R"(, "h": 0.08, "theta": 0, "zmp_ref": [0, 0], "zmp_min": [-1, -1],)"
               R"( "zmp_max": [1, 1]}]})";
  };
  EXPECT_EQ(json_error(doc("0.02")), "");
  EXPECT_TRUE(contains(json_error(doc("1e-400")), "preview[0].T = 0: "));  // underflows to 0
  EXPECT_TRUE(contains(json_error(doc("4.9e-324")), "preview[0].T = 4.9406564584124654e-324"));
  EXPECT_TRUE(contains(json_error(doc("-0")), "preview[0].T = 0: "));  // an integer
  EXPECT_TRUE(contains(json_error(doc("-0.0")), "preview[0].T = -0: "));
  EXPECT_TRUE(contains(json_error(doc("123456789012345678901234567890")), "preview[0].T = "));
  EXPECT_TRUE(contains(json_error(doc("18446744073709551616")), "preview[0].T = "));
  EXPECT_TRUE(contains(json_error(doc("-9223372036854775809")), "preview[0].T = "));
  EXPECT_TRUE(contains(json_error(doc("1e999")), "must be finite"));
  EXPECT_TRUE(contains(json_error(doc("Infinity")), "invalid JSON"));
  EXPECT_TRUE(contains(json_error(doc("0x10")), "invalid JSON"));
  EXPECT_TRUE(contains(json_error(doc("\"\\u0000\"")), "expected a number"));
}

}  // namespace
}  // namespace zmpc
