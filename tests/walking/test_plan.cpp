// Footstep generation, the support state machine and the support rectangles.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "zmpc/walking/plan.hpp"

namespace zmpc::walking {
namespace {

constexpr double kPi = 3.14159265358979323846;

Timing timing() {
  Timing t;
  t.single_support = 700000;
  t.double_support = 100000;
  t.initial_double_support = 1000000;
  t.final_double_support = 1500000;
  return t;
}

/// max over the points p of d . p: the support function of their convex hull.
double support_function(const std::vector<Vector2>& pts, const Vector2& d) {
  double best = -INFINITY;
  for (const Vector2& p : pts) best = std::max(best, d.dot(p));
  return best;
}

/// The largest r such that the disc of radius r around q lies in the hull of pts,
/// estimated over 720 directions (negative: q is outside).
double depth_in_hull(const std::vector<Vector2>& pts, const Vector2& q) {
  double depth = INFINITY;
  for (int i = 0; i < 720; ++i) {
    const double a = 2.0 * kPi * i / 720.0;
    const Vector2 d(std::cos(a), std::sin(a));
    depth = std::min(depth, support_function(pts, d) - d.dot(q));
  }
  return depth;
}

TEST(FootstepGenerator, StraightWalkPositions) {
  FootstepGenerator g;
  g.steps = 5;
  g.step_length = 0.25;
  g.step_width = 0.2;
  g.first_swing = Side::right;
  const std::vector<Footstep> f = generate_footsteps(g);
  ASSERT_EQ(f.size(), 7u);
  // Footstep i >= 2 lands (i - 1) step lengths ahead, the closing one beside the previous.
  const double expected_x[] = {0, 0, 0.25, 0.5, 0.75, 1.0, 1.0};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(f[i].side, i % 2 == 0 ? Side::right : Side::left) << i;
    EXPECT_NEAR(f[i].x, expected_x[i], 1e-15) << i;
    EXPECT_NEAR(f[i].y, f[i].side == Side::left ? 0.1 : -0.1, 1e-15) << i;
    EXPECT_EQ(f[i].theta, 0.0);
  }
}

TEST(FootstepGenerator, TurningWalkTurnsStepsMinusOneTimes) {
  FootstepGenerator g;
  g.steps = 12;
  g.step_length = 0.15;
  g.step_width = 0.2;
  g.turn = 0.16;
  const std::vector<Footstep> f = generate_footsteps(g);
  ASSERT_EQ(f.size(), 14u);
  EXPECT_NEAR(f.back().theta - f.front().theta, 11 * 0.16, 1e-12);
  // Footstep i (2..12) stands on walking frame i - 1, which has turned (i - 1) turns and
  // advanced one step length from the previous frame; 0 and 1 share frame 0.
  auto frame = [&](int i) {
    const double offset = f[i].side == Side::left ? 0.1 : -0.1;
    return Vector2(f[i].position() - offset * Vector2(-std::sin(f[i].theta),
                                                      std::cos(f[i].theta)));
  };
  EXPECT_LT((frame(0) - frame(1)).norm(), 1e-15);
  for (int i = 2; i <= 12; ++i) {
    EXPECT_NEAR(f[i].theta, (i - 1) * 0.16, 1e-12) << i;
    EXPECT_NEAR((frame(i) - frame(i - 1)).norm(), 0.15, 1e-12) << i;
  }
  // The last two are side by side: same angle, 0.2 m apart across it.
  EXPECT_EQ(f[12].theta, f[13].theta);
  EXPECT_NEAR((f[13].position() - f[12].position()).norm(), 0.2, 1e-12);
}

TEST(WalkPlan, PhasesFollowTheStateMachine) {
  FootstepGenerator g;
  g.steps = 4;
  const WalkPlan plan(generate_footsteps(g), timing(), FootGeometry{});
  const std::vector<Phase>& p = plan.phases();
  // hold + shift, SS1 DS SS2 DS SS3 DS SS4, final shift + hold.
  ASSERT_EQ(p.size(), 11u);
  const Tick expected_end = 1000000 + 4 * 700000 + 3 * 100000 + 1500000;
  EXPECT_EQ(plan.end(), expected_end);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_EQ(p[i].start, p[i - 1].end) << i;
  EXPECT_EQ(p[0].start, 0);
  for (int i = 1; i <= 4; ++i) {
    const Phase& ss = p[2 * i];
    EXPECT_EQ(ss.kind, PhaseKind::single_support);
    EXPECT_EQ(ss.from, i);
    EXPECT_EQ(ss.swing_to, i + 1);
    EXPECT_EQ(ss.end - ss.start, 700000);
  }
  EXPECT_EQ(plan.landing(2), p[2].end);
  EXPECT_EQ(plan.lift_off(0), p[2].start);
  EXPECT_EQ(plan.lift_off(5), plan.end());
  // Past the end the final rectangle (the midpoint of the last two feet) holds.
  const Rectangle last = plan.support(plan.end() + 5000000);
  const Vector2 mid = 0.5 * (plan.footsteps()[4].position() + plan.footsteps()[5].position());
  EXPECT_LT((last.centre - mid).norm(), 1e-15);
  EXPECT_EQ(plan.phase_at(plan.end() + 1), static_cast<int>(p.size()) - 1);
}

TEST(WalkPlan, SupportIsContinuousAcrossPhaseSwitches) {
  FootstepGenerator g;
  g.steps = 6;
  g.turn = 0.3;
  g.step_length = 0.15;
  const WalkPlan plan(generate_footsteps(g), timing(), FootGeometry{});
  for (std::size_t i = 1; i < plan.phases().size(); ++i) {
    const Tick t = plan.phases()[i].start;
    const Rectangle before = plan.support(static_cast<int>(i) - 1, t);
    const Rectangle after = plan.support(static_cast<int>(i), t);
    EXPECT_LT((before.centre - after.centre).norm(), 1e-14) << i;
    EXPECT_NEAR(before.theta, after.theta, 1e-14) << i;
    EXPECT_LT((before.half_size - after.half_size).norm(), 1e-14) << i;
  }
}

TEST(WalkPlan, SingleSupportIsTheMarginRectangleOfTheStanceFoot) {
  FootstepGenerator g;
  g.steps = 4;
  g.turn = 0.2;
  FootGeometry foot;
  foot.length = 0.22;
  foot.width = 0.12;
  foot.safety_margin = 0.015;
  const WalkPlan plan(generate_footsteps(g), timing(), foot);
  for (const Phase& p : plan.phases()) {
    if (p.kind != PhaseKind::single_support) continue;
    const Rectangle r = plan.support((p.start + p.end) / 2);
    const Footstep& f = plan.footsteps()[p.from];
    EXPECT_LT((r.centre - f.position()).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(r.theta, f.theta);
    EXPECT_NEAR(r.half_size.x(), 0.11 - 0.015, 1e-15);
    EXPECT_NEAR(r.half_size.y(), 0.06 - 0.015, 1e-15);
  }
}

// (W3.1): every double-support rectangle lies in the convex hull of the two feet, at least
// the safety margin inside it.
TEST(WalkPlan, DoubleSupportRectanglesStayInsideTheFeetsHull) {
  FootGeometry foot;
  foot.safety_margin = 0.01;
  const Vector2 half = foot.half_size();
  const double cases[][6] = {// xa, ya, theta_a, xb, yb, theta_b
                             {0.0, 0.1, 0.0, 0.2, -0.1, 0.0},
                             {0.0, 0.1, 0.0, 0.15, -0.12, 0.5},
                             {0.3, -0.2, 1.0, 0.1, 0.05, 0.2},
                             {0.0, 0.0, -0.7, 0.0, 0.3, 0.7}};
  for (const auto& c : cases) {
    const Vector2 pa(c[0], c[1]), pb(c[3], c[4]);
    std::vector<Vector2> feet;
    for (const Rectangle& r : {Rectangle{pa, c[2], half}, Rectangle{pb, c[5], half}})
      for (const Vector2& q : r.corners()) feet.push_back(q);
    for (int i = 0; i <= 20; ++i) {
      const double s = i / 20.0;
      const Rectangle r =
          interpolate_support(pa, c[2], pb, c[5], foot.constraint_half_size(), s);
      for (const Vector2& q : r.corners())
        EXPECT_GE(depth_in_hull(feet, q), foot.safety_margin - 1e-12) << "s = " << s;
    }
    // The ends are the feet's own margin rectangles.
    const Rectangle r1 = interpolate_support(pa, c[2], pb, c[5], foot.constraint_half_size(),
                                             1.0);
    EXPECT_LT((r1.centre - pb).norm(), 1e-15);
    EXPECT_NEAR(r1.theta, c[5], 1e-15);
    EXPECT_NEAR(r1.half_size.x(), foot.constraint_half_size().x(), 1e-15);
  }
}

TEST(WalkPlan, ContactsFollowThePhases) {
  FootstepGenerator g;
  g.steps = 3;
  const WalkPlan plan(generate_footsteps(g), timing(), FootGeometry{});
  Contacts c = plan.contacts(0);
  EXPECT_EQ(c.on_ground[0], 0);
  EXPECT_EQ(c.on_ground[1], 1);
  EXPECT_EQ(c.next, 2);
  c = plan.contacts(1000000 + 350000);  // single support on footstep 1
  EXPECT_EQ(c.on_ground[0], 1);
  EXPECT_EQ(c.on_ground[1], -1);
  EXPECT_EQ(c.next, 2);
  c = plan.contacts(plan.end() - 1);  // final double support
  EXPECT_EQ(c.on_ground[0], 3);
  EXPECT_EQ(c.on_ground[1], 4);
  EXPECT_EQ(c.next, -1);
}

TEST(WalkPlan, MovingAFootstepCarriesTheRestOfThePlan) {
  FootstepGenerator g;
  g.steps = 5;
  WalkPlan plan(generate_footsteps(g), timing(), FootGeometry{});
  const std::vector<Footstep> before = plan.footsteps();
  Footstep moved = before[3];
  moved.y -= 0.05;
  moved.theta += 0.1;
  plan.move_footstep(3, moved, true);
  const std::vector<Footstep>& after = plan.footsteps();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(after[i].x, before[i].x);
  EXPECT_DOUBLE_EQ(after[3].y, before[3].y - 0.05);
  for (std::size_t i = 4; i < after.size(); ++i) {
    // Rigid motion: distances to footstep 3 and relative angles are kept.
    EXPECT_NEAR((after[i].position() - after[3].position()).norm(),
                (before[i].position() - before[3].position()).norm(), 1e-12);
    EXPECT_NEAR(after[i].theta - after[3].theta, before[i].theta - before[3].theta, 1e-12);
  }
  // The support of the single support on footstep 3 follows the footstep.
  const Phase& ss3 = plan.phases()[plan.phase_at(plan.lift_off(2))];  // lift-off of 2
  ASSERT_EQ(ss3.kind, PhaseKind::single_support);
  EXPECT_LT((plan.support(ss3.start).centre - after[3].position()).norm(), 1e-15);
  EXPECT_THROW(plan.move_footstep(1, moved, true), std::invalid_argument);
  moved.theta += 2.0;
  EXPECT_THROW(plan.move_footstep(3, moved, false), std::invalid_argument);
  EXPECT_DOUBLE_EQ(plan.footsteps()[3].y, before[3].y - 0.05);  // unchanged by the throw
}

TEST(WalkPlan, SetPositionMovesOneFootstepOnly) {
  FootstepGenerator g;
  g.turn = 0.2;
  WalkPlan plan(generate_footsteps(g), timing(), FootGeometry{});
  const std::vector<Footstep> before = plan.footsteps();
  plan.set_position(4, Vector2(1.0, -2.0));
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(plan.footsteps()[i].theta, before[i].theta);
    if (i == 4) continue;
    EXPECT_EQ(plan.footsteps()[i].x, before[i].x);
    EXPECT_EQ(plan.footsteps()[i].y, before[i].y);
  }
  EXPECT_EQ(plan.footsteps()[4].position(), Vector2(1.0, -2.0));
  EXPECT_THROW(plan.set_position(99, Vector2::Zero()), std::invalid_argument);
  EXPECT_THROW(plan.set_position(4, Vector2(NAN, 0.0)), std::invalid_argument);
  // move_footstep with an unchanged angle and carry: a pure translation of the rest.
  WalkPlan carried(generate_footsteps(g), timing(), FootGeometry{});
  Footstep f = carried.footsteps()[3];
  f.x += 0.05;
  f.y -= 0.02;
  carried.move_footstep(3, f, true);
  for (std::size_t i = 3; i < before.size(); ++i) {
    EXPECT_EQ(carried.footsteps()[i].theta, before[i].theta) << i;
    EXPECT_NEAR(carried.footsteps()[i].x, before[i].x + 0.05, 1e-15) << i;
    EXPECT_NEAR(carried.footsteps()[i].y, before[i].y - 0.02, 1e-15) << i;
  }
  // Without carry, a turned footstep keeps the next one unwrapped within pi.
  WalkPlan turned(generate_footsteps(g), timing(), FootGeometry{});
  Footstep t = turned.footsteps()[3];
  t.theta += 2 * kPi;  // the same angle
  turned.move_footstep(3, t, false);
  EXPECT_NEAR(turned.footsteps()[3].theta, before[3].theta, 1e-12);
  EXPECT_NEAR(turned.footsteps()[4].theta, before[4].theta, 1e-12);
}

TEST(WalkPlan, RejectsBadPlans) {
  FootstepGenerator g;
  std::vector<Footstep> f = generate_footsteps(g);
  EXPECT_THROW(WalkPlan(std::vector<Footstep>(f.begin(), f.begin() + 1), timing(),
                        FootGeometry{}),
               std::invalid_argument);
  std::vector<Footstep> same = f;
  same[2].side = same[1].side;
  EXPECT_THROW(WalkPlan(same, timing(), FootGeometry{}), std::invalid_argument);
  Timing t = timing();
  t.double_support = 0;
  EXPECT_THROW(WalkPlan(f, t, FootGeometry{}), std::invalid_argument);
  FootGeometry thin;
  thin.safety_margin = 0.05;
  EXPECT_THROW(WalkPlan(f, timing(), thin), std::invalid_argument);
  // Standing still: one double support on the midpoint for the whole time.
  const WalkPlan stand(std::vector<Footstep>(f.begin(), f.begin() + 2), timing(),
                       FootGeometry{});
  ASSERT_EQ(stand.phases().size(), 1u);
  EXPECT_EQ(stand.end(), 2500000);
}

TEST(WalkPlan, AnglesAreUnwrapped) {
  std::vector<Footstep> f = {{Side::left, 0, 0.1, 3.1}, {Side::right, 0, -0.1, -3.1}};
  const WalkPlan plan(f, timing(), FootGeometry{});
  EXPECT_NEAR(plan.footsteps()[1].theta, 3.1 + (2 * kPi - 6.2), 1e-12);
}

}  // namespace
}  // namespace zmpc::walking
