#include "zmpc/walking/height.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace zmpc::walking {

HeightProfile::HeightProfile(std::vector<Knot> knots, Interpolation interpolation)
    : knots_(std::move(knots)), interpolation_(interpolation) {
  if (knots_.empty()) throw std::invalid_argument("height profile: no knots");
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    if (!(std::isfinite(knots_[i].z) && knots_[i].z > 0.0)) {
      char z[32];
      std::snprintf(z, sizeof z, "%.17g", knots_[i].z);
      throw std::invalid_argument("height knot " + std::to_string(i) + ": z = " + z +
                                  ": height must be positive and finite");
    }
    if (i > 0 && knots_[i].t <= knots_[i - 1].t)
      throw std::invalid_argument("height knot " + std::to_string(i) +
                                  ": times must increase strictly");
  }
}

HeightProfile::HeightProfile(double constant)
    : HeightProfile({{0, constant}}, Interpolation::smooth) {}

double HeightProfile::at(Tick t) const {
  if (t <= knots_.front().t) return knots_.front().z;
  if (t >= knots_.back().t) return knots_.back().z;
  auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                             [](Tick v, const Knot& k) { return v < k.t; });
  const Knot& b = *it;
  const Knot& a = *(it - 1);
  double s = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  if (interpolation_ == Interpolation::smooth) s = s * s * (3.0 - 2.0 * s);
  return a.z + s * (b.z - a.z);
}

double HeightProfile::min() const {
  return std::min_element(knots_.begin(), knots_.end(),
                          [](const Knot& a, const Knot& b) { return a.z < b.z; })->z;
}

double HeightProfile::max() const {
  return std::max_element(knots_.begin(), knots_.end(),
                          [](const Knot& a, const Knot& b) { return a.z < b.z; })->z;
}

double HeightProfile::max_vertical_acceleration() const {
  if (interpolation_ != Interpolation::smooth) return 0.0;
  double worst = 0.0;
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    const double d = to_seconds(knots_[i].t - knots_[i - 1].t);
    // d^2/dt^2 of dz (3s^2 - 2s^3), s = t/d, peaks at s = 0 and 1 with 6 |dz| / d^2.
    worst = std::max(worst, 6.0 * std::fabs(knots_[i].z - knots_[i - 1].z) / (d * d));
  }
  return worst;
}

double HeightProfile::max_speed_jump() const {
  if (interpolation_ != Interpolation::linear) return 0.0;
  double worst = 0.0, previous = 0.0;
  for (std::size_t i = 1; i <= knots_.size(); ++i) {
    const double speed =
        i < knots_.size()
            ? (knots_[i].z - knots_[i - 1].z) / to_seconds(knots_[i].t - knots_[i - 1].t)
            : 0.0;
    worst = std::max(worst, std::fabs(speed - previous));
    previous = speed;
  }
  return worst;
}

}  // namespace zmpc::walking
