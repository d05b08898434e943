#include "zmpc/walking/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace zmpc::walking {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {  // to (-pi, pi]
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

Eigen::Matrix2d rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

const char* to_string(Side side) { return side == Side::left ? "left" : "right"; }

const char* to_string(PhaseKind kind) {
  return kind == PhaseKind::single_support ? "single" : "double";
}

Vector2 Rectangle::local(const Vector2& p) const {
  return rotation(theta).transpose() * (p - centre);
}
Vector2 Rectangle::lower_bound() const {
  return rotation(theta).transpose() * centre - half_size;
}
Vector2 Rectangle::upper_bound() const {
  return rotation(theta).transpose() * centre + half_size;
}
double Rectangle::violation(const Vector2& p) const {
  const Vector2 excess = local(p).cwiseAbs() - half_size;
  return std::max(0.0, excess.maxCoeff());
}
std::array<Vector2, 4> Rectangle::corners() const {
  const Eigen::Matrix2d r = rotation(theta);
  const double hx = half_size.x(), hy = half_size.y();
  return {centre + r * Vector2(hx, -hy), centre + r * Vector2(hx, hy),
          centre + r * Vector2(-hx, hy), centre + r * Vector2(-hx, -hy)};
}

// (W3.1): (1-s) R_a + s R_b = lambda R(theta_a + psi), so the rectangle of half sizes
// lambda * half at angle theta_a + psi around (1-s) p_a + s p_b is made of the points
// (1-s) q_a + s q_b with q_a, q_b corresponding points of the two feet.
Rectangle interpolate_support(const Vector2& pa, double theta_a, const Vector2& pb,
                              double theta_b, const Vector2& half_size, double s) {
  const double delta = theta_b - theta_a;
  const double a = (1.0 - s) + s * std::cos(delta), b = s * std::sin(delta);
  Rectangle r;
  r.centre = (1.0 - s) * pa + s * pb;
  r.theta = theta_a + std::atan2(b, a);
  r.half_size = std::hypot(a, b) * half_size;
  return r;
}

WalkPlan::WalkPlan(std::vector<Footstep> footsteps, const Timing& timing,
                   const FootGeometry& foot)
    : footsteps_(std::move(footsteps)), timing_(timing), foot_(foot) {
  const int n = static_cast<int>(footsteps_.size());
  if (n < 2)
    throw std::invalid_argument("footsteps: " + std::to_string(n) +
                                " given: at least the 2 initial feet are needed");
  if (!(foot.length > 0.0 && foot.width > 0.0 && foot.safety_margin >= 0.0 &&
        2.0 * foot.safety_margin < std::min(foot.length, foot.width)))
    throw std::invalid_argument("foot: length " + num(foot.length) + ", width " +
                                num(foot.width) + ", safety margin " +
                                num(foot.safety_margin) + ": the margin must leave a rectangle");
  if (timing.single_support <= 0 || timing.double_support <= 0 ||
      timing.initial_double_support <= 0 || timing.final_double_support <= 0)
    throw std::invalid_argument("timing: every duration must be positive");
  for (int i = 0; i < n; ++i) {
    const Footstep& f = footsteps_[i];
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.theta))
      throw std::invalid_argument("footsteps[" + std::to_string(i) + "]: not finite");
    if (i > 0 && f.side == footsteps_[i - 1].side)
      throw std::invalid_argument("footsteps[" + std::to_string(i) + "].side = " +
                                  to_string(f.side) + ": sides must alternate");
  }
  unwrap_angles();

  const Timing& tm = timing_;
  auto add = [&](PhaseKind kind, Tick start, Tick duration, int from, int to, double s0,
                 double s1, int swing) {
    phases_.push_back({kind, start, start + duration, from, to, s0, s1, swing});
    return start + duration;
  };
  const auto ds = PhaseKind::double_support;
  single_support_of_.assign(n, -1);
  Tick t = 0;
  if (n == 2) {  // standing: the midpoint rectangle throughout
    add(ds, 0, tm.initial_double_support + tm.final_double_support, 0, 1, 0.5, 0.5, -1);
    return;
  }
  // Initial double support: hold the midpoint, then shift to footstep 1 over at most one
  // regular double support.
  const Tick shift_in = std::min(tm.double_support, tm.initial_double_support);
  if (tm.initial_double_support > shift_in)
    t = add(ds, t, tm.initial_double_support - shift_in, 0, 1, 0.5, 0.5, -1);
  t = add(ds, t, shift_in, 0, 1, 0.5, 1.0, -1);
  for (int i = 1; i <= n - 2; ++i) {
    single_support_of_[i] = static_cast<int>(phases_.size());
    t = add(PhaseKind::single_support, t, tm.single_support, i, i, 0.0, 0.0, i + 1);
    if (i < n - 2) {
      t = add(ds, t, tm.double_support, i, i + 1, 0.0, 1.0, -1);
    } else {  // final: shift to the midpoint, then hold it
      const Tick shift_out = std::min(tm.double_support, tm.final_double_support);
      t = add(ds, t, shift_out, i, i + 1, 0.0, 0.5, -1);
      if (tm.final_double_support > shift_out)
        add(ds, t, tm.final_double_support - shift_out, i, i + 1, 0.5, 0.5, -1);
    }
  }
}

void WalkPlan::unwrap_angles() {
  for (std::size_t i = 1; i < footsteps_.size(); ++i) {
    Footstep& f = footsteps_[i];
    const double delta = wrap_angle(f.theta - footsteps_[i - 1].theta);
    if (std::fabs(delta) >= kPi / 2.0)
      throw std::invalid_argument("footsteps[" + std::to_string(i) + "].theta = " +
                                  num(f.theta) + ": differs from footsteps[" +
                                  std::to_string(i - 1) + "] by " + num(delta) +
                                  " rad, must be less than pi/2");
    f.theta = footsteps_[i - 1].theta + delta;
  }
}

int WalkPlan::phase_at(Tick t) const {
  if (phases_.empty() || t < phases_.front().start) return 0;
  // The last phase whose start <= t.
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                             [](Tick v, const Phase& p) { return v < p.start; });
  return static_cast<int>(it - phases_.begin()) - 1;
}

double WalkPlan::fraction(int phase, Tick t) const {
  const Phase& p = phases_[phase];
  const double duration = static_cast<double>(p.end - p.start);
  const double tau = std::clamp(static_cast<double>(t - p.start) / duration, 0.0, 1.0);
  return p.s_start + tau * (p.s_end - p.s_start);
}

Rectangle WalkPlan::support(int phase, Tick t) const {
  const Phase& p = phases_[phase];
  const double s = fraction(phase, t);
  const Footstep& a = footsteps_[p.from];
  const Footstep& b = footsteps_[p.to];
  return interpolate_support(a.position(), a.theta, b.position(), b.theta,
                             foot_.constraint_half_size(), s);
}

Rectangle WalkPlan::foot_rectangle(int i) const {
  const Footstep& f = footsteps_[i];
  return {f.position(), f.theta, foot_.half_size()};
}

Contacts WalkPlan::contacts(Tick t) const {
  const Phase& p = phases_[phase_at(t)];
  Contacts c;
  const int n = static_cast<int>(footsteps_.size());
  if (p.kind == PhaseKind::single_support) {
    c.on_ground = {p.from, -1};
    c.next = p.swing_to;
  } else {
    c.on_ground = {p.from, p.to};
    c.next = p.to + 1 < n ? p.to + 1 : -1;
  }
  return c;
}

Tick WalkPlan::landing(int i) const {
  return i < 2 ? 0 : phases_[single_support_of_[i - 1]].end;
}

Tick WalkPlan::lift_off(int i) const {
  const int n = static_cast<int>(footsteps_.size());
  return i + 1 <= n - 2 ? phases_[single_support_of_[i + 1]].start : end();
}

void WalkPlan::move_footstep(int index, const Footstep& pose, bool carry) {
  const int n = static_cast<int>(footsteps_.size());
  if (index < 2 || index >= n)
    throw std::invalid_argument("move_footstep: index " + std::to_string(index) +
                                " out of range [2, " + std::to_string(n - 1) + "]");
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
    throw std::invalid_argument("move_footstep: footsteps[" + std::to_string(index) +
                                "]: pose not finite");
  // Validate first (the angle rules of unwrap_angles), then change in place.
  auto too_far = [&](int i, double delta) {
    return std::invalid_argument("footsteps[" + std::to_string(i) + "].theta: differs from " +
                                 "footsteps[" + std::to_string(i - 1) + "] by " + num(delta) +
                                 " rad, must be less than pi/2");
  };
  const double before = wrap_angle(pose.theta - footsteps_[index - 1].theta);
  if (std::fabs(before) >= kPi / 2.0) throw too_far(index, before);
  // Unwrapped (pose.theta itself when it already is, so that an unchanged angle stays so).
  const double theta = std::fabs(pose.theta - footsteps_[index - 1].theta) < kPi / 2.0
                           ? pose.theta
                           : footsteps_[index - 1].theta + before;
  double after = 0.0;
  if (!carry && index + 1 < n) {
    after = wrap_angle(footsteps_[index + 1].theta - theta);
    if (std::fabs(after) >= kPi / 2.0) throw too_far(index + 1, after);
  }
  const Footstep old = footsteps_[index];
  const double dtheta = theta - old.theta;
  footsteps_[index].x = pose.x;
  footsteps_[index].y = pose.y;
  footsteps_[index].theta = theta;
  if (carry) {  // the same rigid motion for every later footstep
    const Eigen::Matrix2d r = rotation(dtheta);
    for (int j = index + 1; j < n; ++j) {
      Footstep& f = footsteps_[j];
      const Vector2 p = pose.position() + r * (f.position() - old.position());
      f.x = p.x();
      f.y = p.y();
      f.theta += dtheta;
    }
  } else if (index + 1 < n) {  // keep the later angles unwrapped (a multiple of 2 pi)
    const double turn = theta + after - footsteps_[index + 1].theta;
    if (turn != 0.0)
      for (int j = index + 1; j < n; ++j) footsteps_[j].theta += turn;
  }
}

void WalkPlan::set_position(int index, const Vector2& position) {
  const int n = static_cast<int>(footsteps_.size());
  if (index < 0 || index >= n)
    throw std::invalid_argument("set_position: index " + std::to_string(index) +
                                " out of range [0, " + std::to_string(n - 1) + "]");
  if (!position.allFinite())
    throw std::invalid_argument("set_position: footsteps[" + std::to_string(index) +
                                "]: position not finite");
  footsteps_[index].x = position.x();
  footsteps_[index].y = position.y();
}

std::vector<Footstep> generate_footsteps(const FootstepGenerator& g) {
  if (g.steps < 0)
    throw std::invalid_argument("steps = " + std::to_string(g.steps) + ": must be >= 0");
  std::vector<Footstep> steps;
  steps.reserve(static_cast<std::size_t>(g.steps) + 2);
  const Side first = g.first_swing;
  const Side second = first == Side::left ? Side::right : Side::left;
  Vector2 frame(g.x, g.y);
  double heading = g.theta;
  auto place = [&](Side side) {
    const double offset = (side == Side::left ? 0.5 : -0.5) * g.step_width;
    const Vector2 p = frame + rotation(heading) * Vector2(0.0, offset);
    steps.push_back({side, p.x(), p.y(), heading});
  };
  place(first);
  place(second);
  for (int j = 1; j <= g.steps; ++j) {
    if (j < g.steps) {  // advance along the arc's chord, then turn
      frame += rotation(heading + g.turn / 2.0) * Vector2(g.step_length, 0.0);
      heading += g.turn;
    }  // the closing step lands beside the previous one
    place(j % 2 == 1 ? first : second);
  }
  return steps;
}

}  // namespace zmpc::walking
