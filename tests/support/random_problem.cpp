#include "random_problem.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

namespace zmpc::test {

Problem random_problem(std::uint64_t seed, const RandomProblemOptions& options) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };

  Problem p;
  p.weights = {uniform(100.0, 5000.0), uniform(10.0, 300.0), options.acceleration_weight,
               uniform(0.2, 5.0)};
  const double h0 = options.constant_h ? 0.8 / kGravity : uniform(0.02, 0.1);
  p.initial.h = h0;
  p.initial.zmp = {uniform(-0.02, 0.02), uniform(-0.02, 0.02)};
  p.initial.velocity = {options.push * uniform(-1.0, 1.0), options.push * uniform(-1.0, 1.0)};
  p.initial.acceleration = {uniform(-0.1, 0.1), uniform(-0.1, 0.1)};

  // Footstep rectangles: each lasts a random number of samples; the first contains z_0.
  Vector2 centre = p.initial.zmp;
  double theta = options.rotate ? uniform(-M_PI, M_PI) : 0.0;
  Vector2 half = {0.06, 0.04};
  int remaining = 0;
  double h = h0;
  p.preview.resize(static_cast<std::size_t>(options.samples));
  for (auto& s : p.preview) {
    if (remaining == 0) {
      remaining = 1 + static_cast<int>(uniform(0.0, 12.0));
      if (&s != &p.preview.front()) {
        centre += Vector2(uniform(-0.05, 0.25), uniform(-0.15, 0.15));
        if (options.rotate) theta += uniform(-0.6, 0.6);
      }
      half = {uniform(0.005, 0.1), uniform(0.005, 0.08)};
    }
    --remaining;
    // Random lengths around a walking preview of about 1.6 s (longer previews of an
    // unstable pendulum are ill-conditioned whatever the solver).
    const double nominal = std::clamp(1.6 / options.samples, 0.005, 0.1);
    s.T = options.uniform_T ? std::clamp(1.5 / options.samples, 0.005, 0.1)
                            : nominal * uniform(0.5, 1.5);
    // |dh/dt| <= 0.02 s: a CoM rising or sinking at up to 0.2 m/s.
    if (!options.constant_h) h = std::clamp(h + 0.02 * s.T * uniform(-1.0, 1.0), 0.02, 0.1);
    s.h = h;
    s.theta = theta;
    const Eigen::Rotation2Dd R(theta);
    const Vector2 local_centre = R.inverse() * centre;
    s.zmp_min = local_centre - half;
    s.zmp_max = local_centre + half;
    Vector2 local_ref = local_centre + Vector2(uniform(-1.0, 1.0) * half.x(),
                                               uniform(-1.0, 1.0) * half.y());
    if (unit(rng) < options.outside)
      local_ref += Vector2(uniform(-0.5, 0.5), uniform(-0.5, 0.5));
    s.zmp_ref = R * local_ref;
  }
  return p;
}

Problem straight_walk(int samples, int samples_per_step, double step, double width, double T,
                      int offset) {
  Problem p;
  p.initial.h = 0.8 / kGravity;
  p.preview.resize(static_cast<std::size_t>(samples));
  for (int k = 1; k <= samples; ++k) {
    const int footstep = (k + offset) / samples_per_step;
    const Vector2 centre(step * footstep, footstep == 0 ? 0.0 : (footstep % 2 ? 0.5 : -0.5) * width);
    auto& s = p.preview[static_cast<std::size_t>(k - 1)];
    s.T = T;
    s.h = p.initial.h;
    s.theta = 0.0;
    s.zmp_ref = centre;
    s.zmp_min = centre - Vector2(0.045, 0.025);
    s.zmp_max = centre + Vector2(0.045, 0.025);
  }
  return p;
}

Problem with_random_footsteps(Problem p, std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const int n = p.size();
  count = std::max(count, 0);
  p.footsteps.clear();
  for (auto& s : p.preview) s.footsteps = {};
  if (count == 0 || n == 0) return p;

  // The governed samples: [first, last], 1-based; at least one per footstep when N allows.
  const int first = n > count ? 1 + static_cast<int>(uniform(0.0, 0.4) * (n - count)) : 1;
  const int last = unit(rng) < 0.3 ? std::max(first, n - static_cast<int>(uniform(0.0, 0.2) * n))
                                   : n;
  const int span = last - first + 1;
  // Run boundaries: count - 1 distinct cut points in (first, last], sorted.
  std::vector<int> start(static_cast<std::size_t>(count) + 1, first);
  start[static_cast<std::size_t>(count)] = last + 1;
  for (int i = 1; i < count; ++i) {
    const double at = span * (i + uniform(-0.3, 0.3)) / count;
    const int ideal = first + static_cast<int>(std::lround(at));
    start[static_cast<std::size_t>(i)] = std::clamp(ideal, first, last + 1);
  }
  std::sort(start.begin(), start.end());

  p.footsteps.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const int a = start[static_cast<std::size_t>(i)], b = start[static_cast<std::size_t>(i) + 1];
    FootstepVariable& f = p.footsteps[static_cast<std::size_t>(i)];
    const int mid = std::clamp((a + b) / 2, 1, n);
    f.theta = p.preview[static_cast<std::size_t>(mid - 1)].theta + uniform(-0.2, 0.2);
    f.weight = std::pow(10.0, uniform(1.0, 4.0));
    for (int axis = 0; axis < 2; ++axis) {
      f.shift_min(axis) = -uniform(0.02, 0.3);
      f.shift_max(axis) = uniform(0.02, 0.3);
    }
    // A double support at the start of the run, in about half of the runs.
    const int ds = unit(rng) < 0.5 ? std::min(b - a, 1 + static_cast<int>(uniform(0.0, 4.0))) : 0;
    for (int k = a; k < b; ++k) {
      auto& shares = p.preview[static_cast<std::size_t>(k - 1)].footsteps;
      if (k - a < ds) {
        const double t = (k - a + 1.0) / (ds + 1.0);  // in (0, 1)
        shares[0] = {i, t};
        if (i > 0) shares[1] = {i - 1, 1.0 - t};
      } else {
        shares[0] = {i, 1.0};
      }
    }
  }
  return p;
}

}  // namespace zmpc::test
