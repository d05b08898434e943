#pragma once
// The CoM height profile c^z(t) over the walk (paper Sec. IV-B; docs/walking.md, Sec. 4).

#include <vector>

#include "zmpc/walking/time.hpp"

namespace zmpc::walking {

class HeightProfile {
 public:
  enum class Interpolation {
    linear,  ///< straight segments between knots
    smooth,  ///< z0 + (z1 - z0)(3s^2 - 2s^3) per segment: zero vertical speed at knots
  };
  struct Knot {
    Tick t = 0;
    double z = 0.8;  ///< [m]
  };

  HeightProfile() = default;
  /// A constant height, positive and finite (else throws std::invalid_argument).
  explicit HeightProfile(double constant);
  /// Knots with strictly increasing times and positive finite heights (else throws
  /// std::invalid_argument); constant before the first and after the last.
  HeightProfile(std::vector<Knot> knots, Interpolation interpolation);

  double at(Tick t) const;  ///< c^z(t) [m]
  double min() const;
  double max() const;
  /// The largest |d^2 c^z / dt^2| of the profile [m/s^2] (0 for linear: it is impulsive at
  /// the knots, reported as the speed jumps instead, see max_speed_jump()).
  double max_vertical_acceleration() const;
  /// The largest change of vertical speed at a knot [m/s] (linear interpolation only).
  double max_speed_jump() const;
  const std::vector<Knot>& knots() const { return knots_; }
  Interpolation interpolation() const { return interpolation_; }

 private:
  std::vector<Knot> knots_{{0, 0.8}};
  Interpolation interpolation_ = Interpolation::smooth;
};

}  // namespace zmpc::walking
