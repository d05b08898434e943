#include "walk_sequence.hpp"

#include <cmath>

#include "zmpc/solvers/active_set.hpp"

namespace zmpc::bench {

namespace {
Problem window(const WalkOptions& o, int t) {
  Problem p;
  p.weights = {2000.0, 150.0, 0.02, 1.0};
  const double g_h = 0.8 / kGravity;
  p.initial.h = g_h;
  p.preview.resize(static_cast<std::size_t>(o.samples));
  for (int k = 1; k <= o.samples; ++k) {
    const int tick = t + k;
    const int footstep = tick / o.step_samples;
    const double side = footstep == 0 ? 0.0 : (footstep % 2 ? 0.5 : -0.5);
    const Vector2 centre(o.step_length * footstep, side * o.step_width);
    PreviewSample& s = p.preview[static_cast<std::size_t>(k - 1)];
    s.T = o.nonuniform ? (k % 2 ? 0.5 : 1.5) * o.T : o.T;
    s.h = o.varying_height ? g_h + 0.03 / kGravity * std::sin(2.0 * M_PI * tick / 100.0) : g_h;
    s.zmp_ref = centre;
    s.zmp_min = centre - Vector2(0.045, 0.025);
    s.zmp_max = centre + Vector2(0.045, 0.025);
  }
  if (o.varying_height) p.initial.h = g_h + 0.03 / kGravity * std::sin(2.0 * M_PI * t / 100.0);
  return p;
}
}  // namespace

std::vector<Problem> walk_sequence(const WalkOptions& o) {
  std::vector<Problem> out;
  ActiveSetSolver solver(o.samples);
  InitialState state = window(o, 0).initial;
  for (int t = 0; t < o.control_steps; ++t) {
    Problem p = window(o, t);
    const double h = p.initial.h;
    p.initial = state;
    p.initial.h = h;
    out.push_back(p);
    if (solver.solve(p) != SolveStatus::solved) break;
    const Solution& s = solver.solution();
    state.zmp = s.zmp(1), state.velocity = s.velocity(1), state.acceleration = s.acceleration(1);
    // z is measured against h_1; the next window starts at that height.
    state.h = p.preview[0].h;
  }
  return out;
}

}  // namespace zmpc::bench
