// Closed-loop walks of every shipped example, checked from the CSV/JSON outputs alone.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csv.hpp"
#include "zmpc/model/lipm.hpp"
#include "zmpc/walking/report.hpp"
#include "zmpc/walking/scenario.hpp"
#include "zmpc/walking/simulation.hpp"
#include "cli_run.hpp"

namespace zmpc::walking {
namespace {

namespace fs = std::filesystem;
using test::Csv;
using test::read_csv;

constexpr double kPi = 3.14159265358979323846;
/// The ZMP at a control tick is the QP's z_1 up to the QP's dynamics residual (relative
/// 1e-9 at most, times coordinates of at most a few metres) and the rounding of the exact
/// integration; the QP's own bounds hold exactly (active set). 1e-8 m covers both.
constexpr double kZmpTolerance = 1e-8;
/// Relative rounding of the CSV round trip and of one integration step.
constexpr double kRounding = 1e-12;

std::vector<std::string> example_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(ZMPC_EXAMPLES_DIR))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Walk {
  Scenario scenario;
  WalkSummary summary;
  Csv trajectory, footsteps, solver;
  nlohmann::json json;
};

Walk walk(const Scenario& scenario, const std::string& tag) {
  const std::string dir = zmpc::test::temp_path("zmpc_walk_" + tag).string();
  Walk w;
  w.scenario = scenario;
  w.summary = write_walk(scenario, dir);
  w.trajectory = read_csv(dir + "/trajectory.csv");
  w.footsteps = read_csv(dir + "/footsteps.csv");
  w.solver = read_csv(dir + "/solver.csv");
  std::ifstream in(dir + "/summary.json");
  w.json = nlohmann::json::parse(in);
  return w;
}

std::string example_path(const std::string& name) {
  return std::string(ZMPC_EXAMPLES_DIR) + "/" + name + ".yaml";
}

/// The checks every walk passes, from the files.
void check_outputs(const Walk& w) {
  const Csv& tr = w.trajectory;
  const double dt = to_seconds(w.scenario.control_period);
  const char* required[] = {"t",       "com_x",         "com_y",         "com_z",
                            "com_vx",  "com_vy",        "com_ax",        "com_ay",
                            "zmp_x",   "zmp_y",         "support_x",     "support_y",
                            "support_theta", "support_min_x", "support_max_x", "support_min_y",
                            "support_max_y"};
  for (std::size_t i = 0; i < std::size(required); ++i) {
    ASSERT_LT(i, tr.header.size());
    EXPECT_EQ(tr.header[i], required[i]);
  }
  ASSERT_GE(tr.size(), 2u);
  for (std::size_t i = 0; i < tr.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "row " << i << " t = " << tr.text(i, "t"));
    const double t = tr.num(i, "t");
    EXPECT_NEAR(t, static_cast<double>(i) * dt, 1e-9);
    // The ZMP recomputed from the CoM, z = c - (c^z / g) cddot, is the reported one.
    const double h = tr.num(i, "com_z") / kGravity;
    const Vector2 c(tr.num(i, "com_x"), tr.num(i, "com_y"));
    const Vector2 a(tr.num(i, "com_ax"), tr.num(i, "com_ay"));
    const Vector2 z = c - h * a;
    const Vector2 reported(tr.num(i, "zmp_x"), tr.num(i, "zmp_y"));
    EXPECT_LE((z - reported).lpNorm<Eigen::Infinity>(), kRounding * (1.0 + c.norm()));
    // ... and lies in the support rectangle in force.
    const Vector2 centre(tr.num(i, "support_x"), tr.num(i, "support_y"));
    const double th = tr.num(i, "support_theta");
    const Vector2 d = z - centre;
    const Vector2 local(std::cos(th) * d.x() + std::sin(th) * d.y(),
                        -std::sin(th) * d.x() + std::cos(th) * d.y());
    EXPECT_GE(local.x(), tr.num(i, "support_min_x") - kZmpTolerance);
    EXPECT_LE(local.x(), tr.num(i, "support_max_x") + kZmpTolerance);
    EXPECT_GE(local.y(), tr.num(i, "support_min_y") - kZmpTolerance);
    EXPECT_LE(local.y(), tr.num(i, "support_max_y") + kZmpTolerance);
    // The next row is this one integrated exactly over dt with this row's jerk, plus the
    // push applied at the next tick.
    if (i + 1 < tr.size()) {
      const std::size_t j = i + 1;
      for (const char* axis : {"x", "y"}) {
        const std::string a_ = axis;
        const Vector3 s(tr.num(i, "com_" + a_), tr.num(i, "com_v" + a_),
                        tr.num(i, "com_a" + a_));
        Vector3 next = integrate_com(s, tr.num(i, "jerk_" + a_), dt);
        next(1) += tr.num(j, "push_v" + a_);
        const Vector3 got(tr.num(j, "com_" + a_), tr.num(j, "com_v" + a_),
                          tr.num(j, "com_a" + a_));
        EXPECT_LE((got - next).lpNorm<Eigen::Infinity>(), kRounding * (1.0 + s.norm()))
            << axis;
      }
    }
  }

  // Footprints: footsteps.csv is the plan, with the contact times of its state machine.
  const Csv& fs_ = w.footsteps;
  const std::vector<Footstep>& plan = w.scenario.footsteps;
  ASSERT_EQ(fs_.size(), plan.size());
  const Timing& tm = w.scenario.timing;
  const double di = to_seconds(tm.initial_double_support), ss = to_seconds(tm.single_support),
               ds = to_seconds(tm.double_support);
  const std::size_t n = plan.size();
  const double nd = static_cast<double>(n);
  const double end = di + (nd - 2) * ss + (nd - 3) * ds + to_seconds(tm.final_double_support);
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(::testing::Message() << "footstep " << i);
    EXPECT_EQ(fs_.num(i, "index"), static_cast<double>(i));
    EXPECT_EQ(fs_.text(i, "side"), plan[i].side == Side::left ? "left" : "right");
    EXPECT_EQ(fs_.num(i, "planned_x"), plan[i].x);
    EXPECT_EQ(fs_.num(i, "planned_y"), plan[i].y);
    EXPECT_NEAR(std::remainder(fs_.num(i, "planned_theta") - plan[i].theta, 2 * kPi), 0.0,
                1e-12);
    // Adaptation moves feet, never turns them.
    EXPECT_NEAR(std::remainder(fs_.num(i, "theta") - plan[i].theta, 2 * kPi), 0.0, 1e-12);
    // Footstep i >= 2 lands at the end of the single support on i - 1 and lifts off at the
    // start of the single support on i + 1.
    const double id = static_cast<double>(i);
    const double land = i < 2 ? 0.0 : di + (id - 1) * ss + (id - 2) * ds;
    const double lift = i + 1 <= n - 2 ? di + id * (ss + ds) : end;
    EXPECT_NEAR(fs_.num(i, "t_start"), land, 1e-9);
    EXPECT_NEAR(fs_.num(i, "t_end"), lift, 1e-9);
  }
  // Where the feet went. Fixed: as planned. Adapted (docs/walking.md, Sec. 11): footstep i
  // lands at its reference plus R(theta_i) s_i, the reference being the plan carried by
  // every earlier frozen footstep's own shift, so x_i - planned_i = sum_{j <= i} Delta r_j
  // over the frozen j (and i itself); every s_i within the kinematic limits.
  const FootstepAdaptation& ad = w.scenario.adaptation;
  const double t_last = tr.num(tr.size() - 1, "t");
  Vector2 carried = Vector2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(::testing::Message() << "footstep " << i);
    const Vector2 s(fs_.num(i, "shift_x"), fs_.num(i, "shift_y"));
    const Vector2 moved(fs_.num(i, "x") - fs_.num(i, "planned_x"),
                        fs_.num(i, "y") - fs_.num(i, "planned_y"));
    if (!ad.enabled || i < 2) {
      EXPECT_EQ(s, Vector2::Zero());
      EXPECT_EQ(moved, Vector2::Zero());
      continue;
    }
    const double th = plan[i].theta;
    const Vector2 delta(std::cos(th) * s.x() - std::sin(th) * s.y(),
                        std::sin(th) * s.x() + std::cos(th) * s.y());
    EXPECT_LE((moved - (carried + delta)).lpNorm<Eigen::Infinity>(), 1e-12);
    Vector2 lo = ad.shift_min, hi = ad.shift_max;
    if (ad.mirror_right && fs_.text(i, "side") == "right") {
      lo.y() = -ad.shift_max.y();
      hi.y() = -ad.shift_min.y();
    }
    for (int a = 0; a < 2; ++a) {
      EXPECT_GE(s(a), lo(a) - 1e-9) << "axis " << a;
      EXPECT_LE(s(a), hi(a) + 1e-9) << "axis " << a;
    }
    const bool frozen = t_last + 1e-9 >= fs_.num(i, "t_start") - to_seconds(ad.freeze_before);
    if (frozen && ad.carry) carried += delta;
  }
  // In single support the rectangle is the stance footprint shrunk by the margin, and that
  // footprint is the only one on the ground.
  const double mx = w.scenario.robot.foot.length / 2 - w.scenario.robot.foot.safety_margin;
  const double my = w.scenario.robot.foot.width / 2 - w.scenario.robot.foot.safety_margin;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double t = tr.num(i, "t");
    std::vector<std::size_t> on_ground;
    for (std::size_t k = 0; k < n; ++k)
      if (fs_.num(k, "t_start") <= t + 1e-9 && t + 1e-9 < fs_.num(k, "t_end"))
        on_ground.push_back(k);
    if (tr.text(i, "phase_kind") != "single") {
      if (t < end - 1e-9) {
        EXPECT_EQ(on_ground.size(), 2u) << "t = " << t;
      }
      continue;
    }
    ASSERT_EQ(on_ground.size(), 1u) << "t = " << t;
    const std::size_t k = on_ground[0];
    EXPECT_NEAR(tr.num(i, "support_x"), fs_.num(k, "x"), 1e-12);
    EXPECT_NEAR(tr.num(i, "support_y"), fs_.num(k, "y"), 1e-12);
    EXPECT_NEAR(std::remainder(tr.num(i, "support_theta") - fs_.num(k, "theta"), 2 * kPi), 0,
                1e-12);
    EXPECT_NEAR(tr.num(i, "support_max_x"), mx, 1e-12);
    EXPECT_NEAR(tr.num(i, "support_max_y"), my, 1e-12);
  }

  // solver.csv: one row per control step but the last.
  const Csv& sv = w.solver;
  ASSERT_EQ(sv.size(), tr.size() - 1);
  int not_solved = 0;
  for (std::size_t i = 0; i < sv.size(); ++i) {
    EXPECT_NEAR(sv.num(i, "t"), tr.num(i, "t"), 1e-12);
    if (sv.text(i, "status") != "solved") ++not_solved;
    EXPECT_GE(sv.num(i, "time_us"), 0.0);
  }
  EXPECT_EQ(w.json["qps"].get<int>(), static_cast<int>(sv.size()));
  EXPECT_EQ(w.json["failures"].get<int>(), not_solved);
  EXPECT_EQ(w.json["fell"].get<bool>(), w.summary.fell);
}

/// The checks of a walk that must succeed: to the end, every QP solved, at rest.
void check_success(const Walk& w) {
  const Csv& tr = w.trajectory;
  const Csv& sv = w.solver;
  for (std::size_t i = 0; i < sv.size(); ++i)
    EXPECT_EQ(sv.text(i, "status"), "solved") << "QP at t = " << sv.text(i, "t");
  EXPECT_FALSE(w.json["fell"].get<bool>());
  EXPECT_TRUE(w.json["finished_plan"].get<bool>());
  EXPECT_EQ(w.json["failures"].get<int>(), 0);
  // At rest over the final double support: the midpoint of the last two footprints.
  const std::size_t last = tr.size() - 1, n = w.footsteps.size();
  EXPECT_NEAR(tr.num(last, "t"), w.footsteps.num(n - 1, "t_end"), 1e-9);
  EXPECT_LE(std::hypot(tr.num(last, "com_vx"), tr.num(last, "com_vy")), 1e-3);
  EXPECT_LE(std::hypot(tr.num(last, "com_ax"), tr.num(last, "com_ay")), 1e-2);
  const double mid_x = 0.5 * (w.footsteps.num(n - 1, "x") + w.footsteps.num(n - 2, "x"));
  const double mid_y = 0.5 * (w.footsteps.num(n - 1, "y") + w.footsteps.num(n - 2, "y"));
  EXPECT_LE(std::hypot(tr.num(last, "com_x") - mid_x, tr.num(last, "com_y") - mid_y), 5e-3);
}

class Example : public ::testing::TestWithParam<std::string> {};

TEST_P(Example, WalksToTheEndConsistently) {
  const Scenario s = load_scenario(example_path(GetParam()));
  const Walk w = walk(s, GetParam());
  check_outputs(w);
  check_success(w);
}

INSTANTIATE_TEST_SUITE_P(Examples, Example, ::testing::ValuesIn(example_names()),
                         [](const auto& param_info) { return param_info.param; });

TEST(Examples, CoverTheIssuesCases) {
  const std::vector<std::string> names = example_names();
  for (const char* n : {"straight", "turning", "variable_height", "nonuniform", "fast_control"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  // Turning: at least 90 degrees in all.
  const Scenario turning = load_scenario(example_path("turning"));
  EXPECT_GE(std::fabs(turning.footsteps.back().theta - turning.footsteps.front().theta),
            kPi / 2);
  // Variable height: the CoM goes down by at least 5 cm and back up.
  const Scenario vh = load_scenario(example_path("variable_height"));
  EXPECT_GE(vh.height.max() - vh.height.min(), 0.05);
  EXPECT_DOUBLE_EQ(vh.height.at(0), vh.height.at(vh.plan().end()));
  // Nonuniform: samples of several lengths; fast control: dt < T.
  const Scenario nu = load_scenario(example_path("nonuniform"));
  EXPECT_EQ(nu.preview.sampling, Sampling::aligned);
  const Scenario fc = load_scenario(example_path("fast_control"));
  EXPECT_LT(fc.control_period, fc.preview.period);
}

TEST(ClosedLoop, VariableHeightFollowsTheProfile) {
  const Scenario s = load_scenario(example_path("variable_height"));
  const Walk w = walk(s, "vh_profile");
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < w.trajectory.size(); ++i) {
    const double z = w.trajectory.num(i, "com_z");
    const Tick t = static_cast<Tick>(std::llround(w.trajectory.num(i, "t") * 1e6));
    EXPECT_NEAR(z, s.height.at(t), 1e-12);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  EXPECT_NEAR(lo, s.height.min(), 1e-12);
  EXPECT_NEAR(hi, s.height.max(), 1e-12);
}

TEST(ClosedLoop, NonuniformSamplesVaryInLength) {
  // From the solver's point of view: N = 20 samples over about 1.6 s.
  Scenario s = load_scenario(example_path("nonuniform"));
  PreviewBuilder b(s.preview, s.control_period);
  const WalkPlan plan = s.plan();
  std::vector<Tick> t;
  b.sample_times(plan, 1500000, t);
  std::vector<Tick> lengths;
  Tick previous = 1500000;
  for (Tick v : t) lengths.push_back(v - std::exchange(previous, v));
  std::sort(lengths.begin(), lengths.end());
  lengths.erase(std::unique(lengths.begin(), lengths.end()), lengths.end());
  EXPECT_GE(lengths.size(), 3u);
  EXPECT_GE(t.back() - 1500000, 1500000);
}

// 5 ms control with 20 ms samples. check_outputs() already holds it to the strict checks
// (exact integration over the 5 ms control period, the ZMP inside the rectangle at every
// tick). Here: against the same walk at 20 ms control, replanning 4 times as often changes
// the motion only a little (measured: CoM 3.8 mm while walking, 8.7 mm during the final
// stop; ZMP 14 mm), bounded by a quarter of the rectangle's 4 cm half width for the CoM
// and a half for the ZMP; and the hot start shifts by one sample exactly when a grid point
// has passed.
TEST(ClosedLoop, FastControlStaysConsistent) {
  const std::string path = example_path("fast_control");
  const Scenario fast = load_scenario(path);
  ASSERT_EQ(fast.control_period, 5000);
  ASSERT_EQ(fast.preview.period, 20000);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("control_period: 0.005");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 21, "control_period: 0.02");
  const Scenario slow = parse_scenario(text, "fast_control@20ms");
  const Walk wf = walk(fast, "fc5"), ws = walk(slow, "fc20");
  check_success(ws);
  ASSERT_EQ(wf.trajectory.size() - 1, 4 * (ws.trajectory.size() - 1));
  double worst = 0.0, worst_zmp = 0.0;
  for (std::size_t i = 0; i < ws.trajectory.size(); ++i) {
    const std::size_t j = 4 * i;
    ASSERT_NEAR(wf.trajectory.num(j, "t"), ws.trajectory.num(i, "t"), 1e-12);
    worst = std::max({worst, std::fabs(wf.trajectory.num(j, "com_x") -
                                       ws.trajectory.num(i, "com_x")),
                      std::fabs(wf.trajectory.num(j, "com_y") - ws.trajectory.num(i, "com_y"))});
    worst_zmp = std::max({worst_zmp,
                          std::fabs(wf.trajectory.num(j, "zmp_x") -
                                    ws.trajectory.num(i, "zmp_x")),
                          std::fabs(wf.trajectory.num(j, "zmp_y") -
                                    ws.trajectory.num(i, "zmp_y"))});
  }
  EXPECT_LT(worst, 0.01) << "CoM";
  EXPECT_LT(worst_zmp, 0.02) << "ZMP";
  const Csv& sv = wf.solver;
  for (std::size_t i = 1; i < sv.size(); ++i) {
    const long us = std::lround(sv.num(i, "t") * 1e6);
    EXPECT_EQ(sv.num(i, "hot"), 1.0);
    EXPECT_EQ(sv.num(i, "shift"), us % 20000 == 0 ? 1.0 : 0.0) << "t = " << sv.text(i, "t");
  }
}

TEST(ClosedLoop, StrongPushFallsAndIsReported) {
  Scenario s = load_scenario(example_path("push"));
  ASSERT_EQ(s.disturbances.size(), 1u);
  s.disturbances[0].delta_velocity *= 5.0;  // 20 N s on 40 kg
  const Walk w = walk(s, "push_fall");
  check_outputs(w);
  EXPECT_TRUE(w.summary.fell);
  EXPECT_TRUE(w.json["fell"].get<bool>());
  EXPECT_FALSE(w.json["finished_plan"].get<bool>());
  const double fall_t = w.json["fall"]["time_s"].get<double>();
  EXPECT_GT(fall_t, to_seconds(s.disturbances[0].t));
  // Stopped stop_after past the fall.
  EXPECT_NEAR(w.trajectory.num(w.trajectory.size() - 1, "t"),
              fall_t + to_seconds(s.fall.stop_after), 1e-9);
  // The push shows in the file at its tick.
  bool seen = false;
  for (std::size_t i = 0; i < w.trajectory.size(); ++i)
    if (w.trajectory.num(i, "push_vy") != 0.0) {
      seen = true;
      EXPECT_NEAR(w.trajectory.num(i, "t"), to_seconds(s.disturbances[0].t), 1e-12);
      EXPECT_DOUBLE_EQ(w.trajectory.num(i, "push_vy"), s.disturbances[0].delta_velocity.y());
    }
  EXPECT_TRUE(seen);
}

// Push recovery (issue 8; examples/push/, docs/walking.md Sec. 11.4): a lateral push of
// 7 N s at mid single support on footstep 3 makes the fixed-footstep walk fall; with
// footstep adaptation the same walk recovers, stepping the next (left) foot outwards, towards
// the push, within the kinematic limits.
std::string push_path(const std::string& name) {
  return std::string(ZMPC_EXAMPLES_DIR) + "/push/" + name + ".yaml";
}

TEST(ClosedLoop, AdaptationRecoversAPushTheFixedWalkFallsAt) {
  const Scenario fixed = load_scenario(push_path("fixed_7.0"));
  const Scenario adaptive = load_scenario(push_path("adaptive_7.0"));
  ASSERT_FALSE(fixed.adaptation.enabled);
  ASSERT_TRUE(adaptive.adaptation.enabled);
  // The same walk and push otherwise.
  ASSERT_EQ(fixed.disturbances.size(), 1u);
  ASSERT_EQ(adaptive.disturbances.size(), 1u);
  EXPECT_EQ(fixed.disturbances[0].t, adaptive.disturbances[0].t);
  EXPECT_EQ(fixed.disturbances[0].delta_velocity, adaptive.disturbances[0].delta_velocity);
  EXPECT_DOUBLE_EQ(fixed.disturbances[0].delta_velocity.y() * fixed.robot.mass, 7.0);
  EXPECT_EQ(fixed.footsteps.size(), adaptive.footsteps.size());

  const Walk wf = walk(fixed, "push7_fixed");
  check_outputs(wf);
  EXPECT_TRUE(wf.json["fell"].get<bool>());
  EXPECT_FALSE(wf.json["finished_plan"].get<bool>());

  const Walk wa = walk(adaptive, "push7_adaptive");
  check_outputs(wa);  // the landings within the shift limits, the carry identity
  check_success(wa);  // walks to the end, every QP solved, at rest between the last feet
  EXPECT_FALSE(wa.json["fell"].get<bool>());
  EXPECT_EQ(wa.json["fall"]["max_distance_m"].get<double>(), 0.0);
  EXPECT_TRUE(wa.json["adaptation"]["enabled"].get<bool>());
  // The first footstep to land after the push (4, left) stepped outwards by centimetres.
  const Tick push_t = adaptive.disturbances[0].t;
  std::size_t first_after = 0;
  while (first_after < wa.footsteps.size() &&
         wa.footsteps.num(first_after, "t_start") * 1e6 <= static_cast<double>(push_t))
    ++first_after;
  ASSERT_EQ(first_after, 4u);
  EXPECT_EQ(wa.footsteps.text(4, "side"), "left");
  EXPECT_GT(wa.footsteps.num(4, "shift_y"), 0.02);
  EXPECT_GT(wa.json["adaptation"]["max_landing_shift_m"].get<double>(), 0.02);
  // Before the push the QP kept to the plan (a few millimetres at mu = 3e6).
  for (std::size_t i = 2; i < 4; ++i)
    EXPECT_LT(std::hypot(wa.footsteps.num(i, "shift_x"), wa.footsteps.num(i, "shift_y")), 0.01)
        << i;
}

TEST(ClosedLoop, FailedQpsAreCountedAndDoNotCrash) {
  Scenario s = load_scenario(example_path("straight"));
  s.solver.active_set.max_iterations = 1;  // many QPs stop at the iteration limit
  const Walk w = walk(s, "qp_failures");
  check_outputs(w);
  EXPECT_GT(w.summary.failures, 0);
  EXPECT_EQ(w.summary.failures, w.summary.iteration_limit);
  int applied_other = 0;
  for (std::size_t i = 0; i < w.solver.size(); ++i) {
    if (w.solver.text(i, "status") == "solved") {
      EXPECT_EQ(w.solver.text(i, "applied"), "solution");
    }
    if (w.solver.text(i, "applied") != "solution") ++applied_other;
  }
  EXPECT_EQ(applied_other, w.summary.fallbacks);
  EXPECT_EQ(w.json["failures_by_status"]["iteration_limit"].get<int>(), w.summary.failures);
}

// A QP that cannot be solved (here: invalid, a footstep moved absurdly far mid-walk) makes
// the loop apply the last applied plan's jerk for that time, then recover once the plan is
// sane again.
TEST(ClosedLoop, InvalidQpFallsBackToThePreviousPlan) {
  const Scenario s = load_scenario(example_path("straight"));
  WalkSimulation sim(s);
  TickRecord tick;
  SolveRecord qp;
  while (sim.now() < 2000000) sim.step(tick, qp);
  ASSERT_EQ(qp.status, SolveStatus::solved);
  const Solution previous = sim.solver().solution();
  const std::vector<Tick> previous_times = sim.preview().times();
  const Tick previous_t = qp.t;

  const Footstep original = sim.plan().footsteps()[3];  // lands at 2.5 s, in the preview
  Footstep far = original;
  far.x = 5e6;  // beyond the problem's coordinate limit
  sim.plan().move_footstep(3, far, true);
  sim.step(tick, qp);
  EXPECT_EQ(qp.status, SolveStatus::invalid_problem);
  EXPECT_EQ(qp.applied, Applied::previous_plan);
  // The previous plan's interval holding this time: sample j covers [t_{j-1}, t_j).
  std::size_t j = 0;
  while (previous_times[j] <= qp.t) ++j;
  ASSERT_GT(qp.t, previous_t);
  EXPECT_EQ(tick.jerk, Vector2(previous.jerk.col(static_cast<Eigen::Index>(j))));
  EXPECT_EQ(sim.summary().fallbacks, 1);
  EXPECT_EQ(sim.summary().invalid_problem, 1);

  sim.plan().move_footstep(3, original, true);
  sim.step(tick, qp);
  EXPECT_EQ(qp.status, SolveStatus::solved);
  EXPECT_FALSE(qp.hot);  // no hot start from a failed QP
  while (!sim.finished()) sim.step(tick, qp);
  const TickRecord last = sim.final_record();
  EXPECT_FALSE(sim.summary().fell);
  EXPECT_TRUE(sim.summary().at_rest);
  EXPECT_EQ(sim.summary().failures, 1);
  EXPECT_LT(last.com.velocity().norm(), 1e-3);
}

}  // namespace
}  // namespace zmpc::walking
