#pragma once
// Seeded random walking problems for tests: footstep-like rectangles with random size,
// angle and timing, random heights, and references that sometimes lie far outside.

#include <cstdint>

#include "zmpc/model/problem.hpp"

namespace zmpc::test {

struct RandomProblemOptions {
  int samples = 75;
  bool uniform_T = false;       ///< T = 1.5 s / N everywhere (0.02 at N = 75), else random around 1.6 s / N
  bool constant_h = false;      ///< h = 0.8 / g everywhere, else h in [0.02, 0.1]
  bool rotate = true;           ///< random support angles, else theta = 0
  double push = 0.0;            ///< scale of the random initial velocity [m/s]
  double outside = 0.0;         ///< probability that a reference lies outside its rectangle
  double acceleration_weight = 0.02;
};

Problem random_problem(std::uint64_t seed, const RandomProblemOptions& options = {});

/// A regular forward walk: steps of `step` metres every `samples_per_step` samples,
/// alternating +-width/2 laterally, reference at the rectangle centres (as in Sec. VI).
Problem straight_walk(int samples, int samples_per_step = 8, double step = 0.1,
                      double width = 0.1, double T = 0.1, int offset = 0);

/// p with `count` random footstep variables (Sec. IV-C; docs/formulation.md, Sec. 7): from a
/// random sample on, footstep i governs a contiguous run of samples (share 1), the runs in
/// order; the first samples of a run are sometimes a double support, shares (1 - t, t) with
/// the previous footstep (or t alone after the fixed support), t rising. theta_i is the
/// run's sample angle +-0.2 rad, mu_i in [10, 1e4] (log-uniform), each bound in
/// +-[0.02, 0.3]. The samples after the last run stay fixed, sometimes. count = 0 returns p.
Problem with_random_footsteps(Problem p, std::uint64_t seed, int count);

}  // namespace zmpc::test
