// Scenario parsing and validation: every error names the file, line, YAML path and value.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "scenario_text.hpp"
#include "zmpc/walking/scenario.hpp"

namespace zmpc::walking {
namespace {

using test::error_of;
using test::kBase;
using test::replaced;

TEST(Scenario, BaseParsesWithDefaults) {
  const Scenario s = parse_scenario(kBase, "walk.yaml");
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.source, "walk.yaml");
  EXPECT_DOUBLE_EQ(s.robot.com_height, 0.8);
  EXPECT_DOUBLE_EQ(s.robot.foot.constraint_half_size().x(), 0.09);
  EXPECT_EQ(s.timing.single_support, 700000);
  EXPECT_EQ(s.timing.initial_double_support, 1000000);
  EXPECT_EQ(s.control_period, 20000);
  EXPECT_EQ(s.preview.samples, 75);
  EXPECT_EQ(s.preview.sampling, Sampling::uniform);
  EXPECT_EQ(s.preview.first_sample, FirstSample::regular);
  EXPECT_EQ(s.footsteps.size(), 6u);  // 2 initial feet + 4 steps
  EXPECT_DOUBLE_EQ(s.height.at(123456), 0.8);
  EXPECT_EQ(s.solver.label(), "as");
  EXPECT_TRUE(s.solver.hot_start);
  EXPECT_DOUBLE_EQ(s.weights.zmp, Weights{}.zmp);
  EXPECT_TRUE(s.disturbances.empty());
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Scenario, ErrorNamesFileLinePathAndValue) {
  EXPECT_EQ(error_of(replaced("single_support: 0.7", "single_support: -0.1")),
            "walk.yaml:12: timing.single_support = -0.1: must be positive");
  EXPECT_EQ(error_of(replaced("samples: 75", "samples: 0")),
            "walk.yaml:18: preview.samples = 0: must be in [1, 10000]");
  EXPECT_EQ(error_of(replaced("com_height: 0.8", "com_height: abc")),
            "walk.yaml:3: robot.com_height = abc: must be a number");
}

TEST(Scenario, RejectsUnknownAndDuplicateKeys) {
  const std::string unknown = error_of(replaced("com_height: 0.8", "com_hieght: 0.8"));
  EXPECT_NE(unknown.find("walk.yaml:3: robot.com_hieght: unknown key (expected one of: "
                         "com_height, mass, foot, safety_margin)"),
            std::string::npos)
      << unknown;
  const std::string top = error_of(std::string(kBase) + "extra: 1\n");
  EXPECT_NE(top.find("walk.yaml:20: extra: unknown key"), std::string::npos) << top;
  const std::string dup = error_of(replaced("  mass: 40\n", "  mass: 40\n  mass: 41\n"));
  EXPECT_NE(dup.find("walk.yaml:5: robot.mass: duplicate key"), std::string::npos) << dup;
}

TEST(Scenario, RejectsNonFiniteAndWrongTypes) {
  EXPECT_NE(error_of(replaced("step_length: 0.2", "step_length: .nan"))
                .find("footsteps.step_length = .nan: must be finite"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("step_length: 0.2", "step_length: .inf"))
                .find("must be finite"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("step_length: 0.2", "step_length: 1e999")).find("must be finite"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("steps: 4", "steps: 4.5")).find("footsteps.steps = 4.5: must be "
                                                               "an integer"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("steps: 4", "steps: [4]")).find("footsteps.steps: must be an "
                                                               "integer"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("foot: {length: 0.2, width: 0.1}", "foot: 0.2"))
                .find("robot.foot = 0.2: must be a map"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("  mass: 40\n", "  mass:\n")).find("robot.mass: has no value"),
            std::string::npos);
}

TEST(Scenario, MissingKeysAndEmptyOrBrokenFiles) {
  EXPECT_NE(error_of(replaced("control_period: 0.02\n", ""))
                .find("walk.yaml:1: (top level): missing key 'control_period'"),
            std::string::npos);
  EXPECT_EQ(error_of(""), "walk.yaml: empty scenario");
  EXPECT_EQ(error_of("# only a comment\n"), "walk.yaml: empty scenario");
  EXPECT_NE(error_of("robot: [1, 2\n").find("walk.yaml:"), std::string::npos);
  EXPECT_NE(error_of("robot: [1, 2\n").find("YAML error"), std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2\n").find("(top level): must be a map"), std::string::npos);
  EXPECT_NE(error_of(std::string(100, '[')).find("nesting deeper than 64"), std::string::npos);
  std::string huge(kMaxScenarioBytes + 1, ' ');
  EXPECT_NE(error_of(huge).find("larger than the limit"), std::string::npos);
}

TEST(Scenario, DurationsAreWholeControlPeriods) {
  EXPECT_NE(error_of(replaced("single_support: 0.7", "single_support: 0.71"))
                .find("timing.single_support = 0.71: must be a multiple of control_period "
                      "(0.02 s)"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("control_period: 0.02", "control_period: 0.0000001"))
                .find("control_period = 0.0000001: must be a whole number of microseconds"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("  period: 0.02", "  period: 0.03"))
                .find("preview.period = 0.03: must be a multiple of control_period"),
            std::string::npos);
}

TEST(Scenario, SamplePeriodMustKeepB1AwayFromZero) {
  // h = 0.8 / 9.81: T^2 / 6 <= h / 2 needs T <= sqrt(3 h) = 0.4946 s.
  EXPECT_EQ(error_of(replaced("  period: 0.02", "  period: 0.48")), "");
  const std::string e = error_of(replaced("  period: 0.02", "  period: 0.5"));
  EXPECT_NE(e.find("preview.period = 0.5: too long for the CoM height"), std::string::npos) << e;
}

TEST(Scenario, ExplicitFootstepsAreChecked) {
  const std::string list = R"(footsteps:
  - {x: 0, y: 0.1, side: left}
  - {x: 0, y: -0.1, side: right}
  - {x: 0.2, y: 0.1, theta: 0.1, side: left}
  - {x: 0.2, y: -0.1, theta: 0.1, side: right}
)";
  const std::string gen = "footsteps:\n  steps: 4\n  step_length: 0.2\n  step_width: 0.2\n";
  const Scenario s = parse_scenario(replaced(gen, list), "walk.yaml");
  ASSERT_EQ(s.footsteps.size(), 4u);
  EXPECT_EQ(s.footsteps[2].side, Side::left);
  EXPECT_DOUBLE_EQ(s.footsteps[3].theta, 0.1);

  std::string bad = list;
  bad.replace(bad.find("theta: 0.1, side: left"), 22, "theta: 0.1, side: right");
  EXPECT_NE(error_of(replaced(gen, bad)).find("footsteps[2].side = right: sides must "
                                              "alternate"),
            std::string::npos);
  bad = list;
  bad.replace(bad.find("{x: 0, y: 0.1, side: left}"), 26, "{x: 0, y: 0.1, side: up}");
  EXPECT_NE(error_of(replaced(gen, bad)).find("footsteps[0].side = up: must be one of: left, "
                                              "right"),
            std::string::npos);
  bad = list;
  bad.replace(bad.find("theta: 0.1, side: left"), 10, "theta: 2.0");
  EXPECT_NE(error_of(replaced(gen, bad)).find("footsteps[2].theta = 2: differs from "
                                              "footsteps[1]"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(gen, "footsteps:\n  - {x: 0, y: 0, side: left}\n"))
                .find("footsteps: must list at least the 2 initial feet"),
            std::string::npos);
}

TEST(Scenario, GeneratorTurnAndSafetyMargin) {
  EXPECT_NE(error_of(replaced("step_width: 0.2", "step_width: 0.2\n  turn: 1.6"))
                .find("footsteps.turn = 1.6: must be less than pi/2"),
            std::string::npos);
  EXPECT_NE(error_of(replaced("safety_margin: 0.01", "safety_margin: 0.05"))
                .find("robot.safety_margin = 0.05: must be less than half"),
            std::string::npos);
}

TEST(Scenario, DisturbancesNeedMassForImpulses) {
  const std::string with =
      std::string(kBase) + "disturbances:\n  - {t: 1.5, impulse: [0, 8]}\n"
                           "  - {t: 0.5, velocity: [0.1, 0]}\n";
  const Scenario s = parse_scenario(with, "walk.yaml");
  ASSERT_EQ(s.disturbances.size(), 2u);
  EXPECT_EQ(s.disturbances[0].t, 500000);  // sorted by time
  EXPECT_DOUBLE_EQ(s.disturbances[1].delta_velocity.y(), 8.0 / 40.0);
  std::string no_mass = with;
  no_mass.replace(no_mass.find("  mass: 40\n"), 11, "");
  EXPECT_NE(error_of(no_mass).find("disturbances[0].impulse: needs robot.mass"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "disturbances:\n  - {t: 1.51, velocity: [0, 1]}\n")
                .find("disturbances[0].t = 1.51: must be a multiple of control_period"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "disturbances:\n  - {t: 1.5}\n")
                .find("needs exactly one of 'impulse'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "disturbances:\n  - {t: 1.5, velocity: [0, 1, 2]}\n")
                .find("disturbances[0].velocity: must be a list of 2 numbers"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "disturbances:\n  - {t: 99, velocity: [0, 1]}\n")
                .find("after the end of the walk"),
            std::string::npos);
}

TEST(Scenario, HeightProfileAndSolver) {
  const std::string with = std::string(kBase) +
                           "height:\n  interpolation: linear\n  knots:\n"
                           "    - {t: 1, z: 0.8}\n    - {t: 3, z: 0.7}\n"
                           "solver: {mode: approximate, max_iterations: 50, hot_start: false,\n"
                           "         guess_violation_peaks: false, check_kkt: false}\n";
  const Scenario s = parse_scenario(with, "walk.yaml");
  EXPECT_DOUBLE_EQ(s.height.at(0), 0.8);
  EXPECT_DOUBLE_EQ(s.height.at(2000000), 0.75);  // linear midpoint
  EXPECT_DOUBLE_EQ(s.height.at(9000000), 0.7);
  EXPECT_EQ(s.solver.label(), "as-approximate");
  EXPECT_EQ(s.solver.active_set.max_iterations, 50);
  EXPECT_FALSE(s.solver.hot_start);
  EXPECT_FALSE(s.solver.active_set.guess_violation_peaks);
  EXPECT_FALSE(s.solver.active_set.check_kkt);
  const Scenario defaults = parse_scenario(kBase, "walk.yaml");
  EXPECT_TRUE(defaults.solver.active_set.guess_violation_peaks);
  EXPECT_TRUE(defaults.solver.active_set.check_kkt);
  std::string bad = with;
  bad.replace(bad.find("{t: 3, z: 0.7}"), 14, "{t: 0.5, z: 0.7}");
  EXPECT_NE(error_of(bad).find("height.knots[1].t = 0.5: must be later than the previous"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "solver: {name: qp}\n")
                .find("solver.name = qp: must be one of: as"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "solver: {hot_start: maybe}\n")
                .find("solver.hot_start = maybe: must be true or false"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kBase) + "solver: {check_kkt: 1e-9}\n")
                .find("solver.check_kkt = 1e-9: must be true or false"),
            std::string::npos);
}

TEST(Scenario, AdaptationIsOffByDefaultAndParsedStrictly) {
  const Scenario off = parse_scenario(kBase, "walk.yaml");
  EXPECT_FALSE(off.adaptation.enabled);
  const std::string with = std::string(kBase) +
                           "adaptation:\n  weight: 500\n"
                           "  shift: {x: [-0.15, 0.15], y: [-0.05, 0.1]}\n"
                           "  footsteps: 2\n  freeze_before_landing: 0.1\n  carry: false\n";
  const Scenario s = parse_scenario(with, "walk.yaml");
  const FootstepAdaptation& a = s.adaptation;
  EXPECT_TRUE(a.enabled);
  EXPECT_DOUBLE_EQ(a.weight, 500.0);
  EXPECT_EQ(a.shift_min, Vector2(-0.15, -0.05));
  EXPECT_EQ(a.shift_max, Vector2(0.15, 0.1));
  EXPECT_EQ(a.max_footsteps, 2);
  EXPECT_EQ(a.freeze_before, 100000);
  EXPECT_FALSE(a.carry);
  EXPECT_FALSE(a.mirror_right);
  EXPECT_TRUE(parse_scenario(std::string(kBase) +
                                 "adaptation: {shift: {x: [-0.1, 0.1], y: [-0.05, 0.15], "
                                 "mirror_right: true}}\n",
                             "w")
                  .adaptation.mirror_right);
  // Defaults: the section alone switches it on, all footsteps, freeze at landing, carry.
  const Scenario d = parse_scenario(std::string(kBase) + "adaptation: {weight: 1000}\n", "w");
  EXPECT_TRUE(d.adaptation.enabled);
  EXPECT_EQ(d.adaptation.max_footsteps, 0);
  EXPECT_EQ(d.adaptation.freeze_before, 0);
  EXPECT_TRUE(d.adaptation.carry);
  EXPECT_EQ(parse_scenario(std::string(kBase) + "adaptation: {footsteps: all}\n", "w")
                .adaptation.max_footsteps,
            0);
  EXPECT_FALSE(parse_scenario(std::string(kBase) + "adaptation: {enabled: false}\n", "w")
                   .adaptation.enabled);
  auto error = [&](const std::string& section) {
    return error_of(std::string(kBase) + "adaptation:\n" + section);
  };
  EXPECT_NE(error("  weight: -1\n").find("walk.yaml:21: adaptation.weight = -1: must be positive"),
            std::string::npos)
      << error("  weight: -1\n");
  EXPECT_NE(error("  wieght: 1\n").find("adaptation.wieght: unknown key"), std::string::npos);
  EXPECT_NE(error("  shift: {x: [0.05, 0.1], y: [-0.1, 0.1]}\n")
                .find("adaptation.shift.x[0] = 0.05: must be in [-10, 0]"),
            std::string::npos);
  EXPECT_NE(error("  shift: {x: [-0.1, -0.05], y: [-0.1, 0.1]}\n")
                .find("adaptation.shift.x[1] = -0.05: must be in [0, 10]"),
            std::string::npos);
  EXPECT_NE(error("  shift: {x: [-0.1, 0.1]}\n").find("adaptation.shift: missing key 'y'"),
            std::string::npos);
  EXPECT_NE(error("  shift: {x: [-0.1], y: [-0.1, 0.1]}\n")
                .find("adaptation.shift.x: must be a list of 2 numbers [min, max]"),
            std::string::npos);
  EXPECT_NE(error("  shift: {x: [-0.1, .inf], y: [-0.1, 0.1]}\n").find("must be finite"),
            std::string::npos);
  EXPECT_NE(error("  footsteps: 0\n").find("adaptation.footsteps = 0: must be in [1, "),
            std::string::npos);
  EXPECT_NE(error("  footsteps: some\n").find("adaptation.footsteps = some: must be an integer"),
            std::string::npos);
  EXPECT_NE(error("  freeze_before_landing: 0.01\n")
                .find("adaptation.freeze_before_landing = 0.01: must be a multiple of "
                      "control_period"),
            std::string::npos);
  EXPECT_NE(error("  freeze_before_landing: -0.02\n").find("must be >= 0"), std::string::npos);
  EXPECT_NE(error("  shift: {x: [-0.1, 0.1], y: [-0.1, 0.1], mirror_right: 1}\n")
                .find("adaptation.shift.mirror_right = 1: must be true or false"),
            std::string::npos);
  EXPECT_NE(error("  carry: 2\n").find("adaptation.carry = 2: must be true or false"),
            std::string::npos);
  // Valid but doubtful: freezing before the swing starts.
  const Scenario late =
      parse_scenario(std::string(kBase) + "adaptation: {freeze_before_landing: 0.7}\n", "w");
  ASSERT_EQ(late.warnings.size(), 1u);
  EXPECT_NE(late.warnings[0].find("freezes before its swing starts"), std::string::npos);
}

TEST(Scenario, WarnsAboutShortPreviews) {
  const Scenario s = parse_scenario(replaced("samples: 75", "samples: 20"), "walk.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("shorter than one step"), std::string::npos);
}

TEST(Scenario, WarnsAboutAShortFirstSample) {
  const Scenario s = parse_scenario(
      replaced("  period: 0.02\n", "  period: 0.04\n  first_sample: control\n"), "walk.yaml");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("first_sample = control"), std::string::npos);
  const Scenario same = parse_scenario(
      replaced("  period: 0.02\n", "  period: 0.02\n  first_sample: control\n"), "walk.yaml");
  EXPECT_TRUE(same.warnings.empty());  // dt = T: the first sample is a regular one
  const Scenario sliding =
      parse_scenario(replaced("  period: 0.02\n", "  period: 0.04\n"), "walk.yaml");
  ASSERT_EQ(sliding.warnings.size(), 1u);
  EXPECT_NE(sliding.warnings[0].find("samples slide with the clock"), std::string::npos);
  const Scenario grid = parse_scenario(
      replaced("  period: 0.02\n", "  period: 0.04\n  sampling: aligned\n"), "walk.yaml");
  EXPECT_TRUE(grid.warnings.empty());
}

TEST(Scenario, LoadNamesTheFile) {
  try {
    load_scenario("/nonexistent/walk.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/walk.yaml: cannot open", 0), 0u);
  }
}

// Seeded random byte edits of a valid scenario: each either parses into a scenario whose
// first QP is valid, or fails with std::invalid_argument; nothing else may escape.
TEST(Scenario, RandomEditsParseOrFailCleanly) {
  std::mt19937 rng(12345);
  const std::string base = std::string(kBase) +
                           "height:\n  knots: [{t: 0, z: 0.8}, {t: 2, z: 0.7}]\n"
                           "disturbances:\n  - {t: 1.5, impulse: [0, 8]}\n"
                           "adaptation:\n  weight: 500\n"
                           "  shift: {x: [-0.1, 0.15], y: [-0.05, 0.1]}\n"
                           "  footsteps: 2\n  freeze_before_landing: 0.1\n";
  const char alphabet[] = "0123456789.-e:,[]{}# \nabcxyz";
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: text.erase(at, 1 + rng() % 4); break;
        default: text.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
      }
    }
    try {
      const Scenario sc = parse_scenario(text, "fuzz.yaml");
      const WalkPlan plan = sc.plan();
      PreviewBuilder builder(sc.preview, sc.control_period, sc.adaptation);
      Problem p;
      p.weights = sc.weights;
      for (Tick now : {Tick{0}, Tick{1500000}}) {
        builder.build(plan, sc.height, now, CoMState{}, p);
        EXPECT_TRUE(check_problem(p).ok) << check_problem(p).message << "\n" << text;
      }
      ++parsed;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.yaml", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(parsed, 20);  // both outcomes are exercised (about 2% still parse)
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace zmpc::walking
