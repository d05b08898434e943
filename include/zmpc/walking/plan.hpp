#pragma once
// The footstep plan and its support state machine (docs/walking.md, Sec. 2 and 3).
//
// Footsteps 0 and 1 are the feet on the ground at the start; footstep i + 2 is placed by
// the foot that stood on footstep i, so sides alternate. The phases, in order:
//   initial double support on {0, 1}, then for i = 1 .. n-2: single support on i (the
//   other foot swings to i + 1) followed by a double support from i to i + 1; the last
//   double support, on {n-2, n-1}, is the final one, which lasts forever after the plan.
// Every support region is a rectangle (the paper assumes rectangles, Sec. III-A):
//   single support: the stance foot, shrunk by the safety margin, rotated with the foot;
//   double support from foot A to foot B at fraction s in [0, 1]: centre (1-s) p_A + s p_B,
//   angle theta_A + psi(s), half sizes lambda(s) times the foot's, eq. (W3.1), which is the
//   largest copy of the foot inside (1-s) A + s B, a subset of the convex hull of A and B.
// Phases refer to footsteps by index, so moving a footstep mid-walk (footstep adaptation)
// moves every support that uses it.

#include <array>
#include <string>
#include <vector>

#include "zmpc/model/lipm.hpp"
#include "zmpc/walking/time.hpp"

namespace zmpc::walking {

enum class Side { left, right };
const char* to_string(Side side);

struct Footstep {
  Side side = Side::left;
  double x = 0.0, y = 0.0;  ///< position of the foot rectangle's centre [m]
  double theta = 0.0;       ///< orientation [rad]
  Vector2 position() const { return {x, y}; }
};

struct FootGeometry {
  double length = 0.2;         ///< along the foot's x axis [m]
  double width = 0.1;          ///< along the foot's y axis [m]
  double safety_margin = 0.01; ///< removed from every side for the ZMP constraints [m]
  Vector2 half_size() const { return {length / 2.0, width / 2.0}; }
  Vector2 constraint_half_size() const {
    return {length / 2.0 - safety_margin, width / 2.0 - safety_margin};
  }
};

/// Phase durations, in ticks.
struct Timing {
  Tick single_support = 700000;
  Tick double_support = 100000;
  Tick initial_double_support = 1000000;
  Tick final_double_support = 1500000;
};

/// A rectangle in the plane: centre, angle and half sizes along its own axes.
struct Rectangle {
  Vector2 centre = Vector2::Zero();
  double theta = 0.0;
  Vector2 half_size = Vector2::Zero();

  /// p expressed in the rectangle's axes, relative to the centre: R(theta)^T (p - centre).
  Vector2 local(const Vector2& p) const;
  /// Bounds on R(theta)^T z in world units (the form of PreviewSample::zmp_min/max).
  Vector2 lower_bound() const;
  Vector2 upper_bound() const;
  /// How far p lies outside, along the rectangle's axes (infinity norm); 0 when inside.
  double violation(const Vector2& p) const;
  std::array<Vector2, 4> corners() const;
};

/// The rectangle between foot rectangles a and b (same half sizes) at fraction s, (W3.1).
Rectangle interpolate_support(const Vector2& pa, double theta_a, const Vector2& pb,
                              double theta_b, const Vector2& half_size, double s);

enum class PhaseKind { double_support, single_support };
const char* to_string(PhaseKind kind);

/// One interval [start, end) of the state machine. The support at fraction tau of the phase
/// is the rectangle between footsteps `from` and `to` at s = s_start + tau (s_end - s_start)
/// (single support: from == to, s = 0).
struct Phase {
  PhaseKind kind = PhaseKind::double_support;
  Tick start = 0, end = 0;
  int from = 0, to = 0;
  double s_start = 0.0, s_end = 0.0;
  int swing_to = -1;  ///< single support: the footstep being stepped to; else -1
};

/// The feet on the ground at some time, and the next one to land (-1 entries: none).
struct Contacts {
  std::array<int, 2> on_ground = {-1, -1};
  int next = -1;
};

class WalkPlan {
 public:
  WalkPlan() = default;
  /// Builds the phases. Throws std::invalid_argument for fewer than 2 footsteps, sides that
  /// do not alternate, consecutive angles differing by pi/2 or more, non-positive durations
  /// or a bad foot geometry. Angles are unwrapped: each differs from the previous by less
  /// than pi.
  WalkPlan(std::vector<Footstep> footsteps, const Timing& timing, const FootGeometry& foot);

  const std::vector<Footstep>& footsteps() const { return footsteps_; }
  const std::vector<Phase>& phases() const { return phases_; }
  const FootGeometry& foot() const { return foot_; }
  const Timing& timing() const { return timing_; }
  /// The end of the final double support; the final support holds after it.
  Tick end() const { return phases_.empty() ? 0 : phases_.back().end; }

  /// The phase in force at t: start <= t < end; the last phase for t >= end(), the first
  /// for t < 0. O(log phases).
  int phase_at(Tick t) const;
  /// The ZMP support rectangle (safety margin applied) in force at t.
  Rectangle support(Tick t) const { return support(phase_at(t), t); }
  Rectangle support(int phase, Tick t) const;
  /// The interpolation fraction s of `phase` at t (clamped to the phase): the support is
  /// the rectangle between footsteps `from` and `to` at s, (W3.1); 0 in single support.
  double fraction(int phase, Tick t) const;
  /// The full foot rectangle (no margin) of footstep i (0 <= i < footsteps().size(), as
  /// for landing and lift_off).
  Rectangle foot_rectangle(int i) const;
  Contacts contacts(Tick t) const;
  /// When footstep i is on the ground: [landing, lift-off) (the last two: until end()).
  Tick landing(int i) const;
  Tick lift_off(int i) const;

  /// Footstep adaptation: moves footstep `index` (>= 2, not yet landed in the caller's
  /// view) to `pose`; with `carry`, every later footstep undergoes the same rigid motion,
  /// so the rest of the plan is moved with it. Sides are kept. Throws std::invalid_argument
  /// (the plan unchanged) for a bad index, a non-finite pose or an angle pi/2 or more from a
  /// neighbour's. In place: allocates nothing (the control loop calls it).
  void move_footstep(int index, const Footstep& pose, bool carry);
  /// Moves footstep `index` (any) to `position`, its angle and the rest of the plan kept.
  /// O(1), no allocation. Throws std::invalid_argument for a bad index or a non-finite
  /// position.
  void set_position(int index, const Vector2& position);

 private:
  void unwrap_angles();
  std::vector<Footstep> footsteps_;
  std::vector<Phase> phases_;
  std::vector<int> single_support_of_;  // phase index of the single support on footstep i
  Timing timing_;
  FootGeometry foot_;
};

/// Regular footsteps: a walking frame that starts at (x, y, theta), advances step_length
/// and turns `turn` per step, with the feet at +-step_width/2 across it; the last step
/// brings the feet side by side (docs/walking.md, Sec. 2.1).
struct FootstepGenerator {
  int steps = 8;             ///< steps taken, the closing one included (>= 0)
  double step_length = 0.2;  ///< [m] along the walking frame
  double step_width = 0.2;   ///< [m] between the feet
  double turn = 0.0;         ///< [rad] per step (positive: to the left)
  Side first_swing = Side::left;
  double x = 0.0, y = 0.0, theta = 0.0;  ///< initial walking frame (midpoint of the feet)
};
std::vector<Footstep> generate_footsteps(const FootstepGenerator& generator);

}  // namespace zmpc::walking
