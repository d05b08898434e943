#pragma once
// The QP sequence of a straight walk run in closed loop, as in the paper's Sec. VI:
// N samples of T seconds, steps of step_samples samples, predefined footsteps.
#include <vector>

#include "zmpc/model/problem.hpp"

namespace zmpc::bench {

struct WalkOptions {
  int samples = 75;
  double T = 0.02;
  int step_samples = 40;          ///< 0.8 s per step at T = 20 ms
  double step_length = 0.15, step_width = 0.1;
  int control_steps = 300;
  bool nonuniform = false;        ///< T_k alternating 0.5 T and 1.5 T (same mean)
  bool varying_height = false;    ///< CoM height oscillating by +-3 cm over the preview
};

/// The problems met by a closed loop that applies each solution's first sample.
std::vector<Problem> walk_sequence(const WalkOptions& options);

}  // namespace zmpc::bench
