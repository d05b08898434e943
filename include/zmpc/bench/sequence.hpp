#pragma once
// The QP sequences of `zmpc bench` (docs/bench.md, Sec. 1): a straight walk with predefined
// footsteps (the setting of the paper's Sec. VI) run in closed loop, one QP per control
// step, built from the walking generator's plan (zmpc::walking::WalkPlan) and height profile.
//
// The preview window at time `now` has N samples ending at t_k = now + P g(k / N), P the
// preview length:
//   uniform:     g(x) = x, every T_k = P / N (rounded to whole microseconds);
//   nonuniform:  g(x) = (x + x^2) / 2, T_k growing linearly from 0.5 P/N to 1.5 P/N (10 ms
//                to 30 ms at N = 75, P = 1.5 s): the same N and the same preview length,
//                finer near now (paper Sec. IV-A).
// Sample k takes h_k = c^z(t_k) / g and the support rectangle in force at t_k, as
// walking::PreviewBuilder does. The loop applies each solution's jerks, piecewise over the
// samples they belong to, for one control period (exact integration), from the CoM at rest
// over the initial support. QPs solved at a time t in the initial or the final double support
// (before the first single support begins, or after the last one ends) are left out of the
// sequence, as the paper left them out of its figures; the loop stops where the final double
// support begins.

#include <string>
#include <vector>

#include "zmpc/model/problem.hpp"
#include "zmpc/walking/plan.hpp"
#include "zmpc/walking/time.hpp"

namespace zmpc::bench {

using walking::Tick;

enum class Grid { uniform, nonuniform };
const char* to_string(Grid grid);

struct WalkSetup {
  std::string scenario = "uniform";  ///< label in tables and bench.json
  int samples = 75;                  ///< N
  Tick preview = 1500000;            ///< P [us]
  Tick control_period = 20000;       ///< dt [us]: one QP per dt
  Grid grid = Grid::uniform;
  /// false: c^z = 0.8 m throughout. true: c^z lowered smoothly to 0.7 m and raised again
  /// during the walk (knots at 15%, 45%, 65% and 95% of the walking part, as
  /// examples/variable_height.yaml).
  bool varying_height = false;
  /// Steps of the straight walk (examples/straight.yaml: 10 steps of 0.2 m, feet 0.2 m apart,
  /// 0.7 s single and 0.1 s double supports, 1 s initial double support).
  int steps = 10;
  /// [rad] per step, positive to the left (walking::FootstepGenerator::turn); 0: the paper's
  /// straight walk. Rotated rectangles couple x and y wherever a bound is active.
  double turn = 0.0;
  Weights weights;  ///< the examples' (2000, 150, 0.02, 1)

  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// The paper's walk: N = 75, T = 20 ms, uniform, constant height.
WalkSetup paper_walk(int steps = 10);
/// The paper's walk turning 0.16 rad per step (as examples/turning.yaml), "turning".
WalkSetup turning_walk(int steps = 10);
/// The four discretisation / height variants of the paper's walk (Sec. IV), uniform first:
/// "uniform", "nonuniform_T", "varying_h", "nonuniform_T+varying_h".
std::vector<WalkSetup> discretisation_scenarios(int steps = 10);

/// One QP of the sequence.
struct QpCase {
  Problem problem;
  Tick t = 0;               ///< the control instant it is solved at
  std::vector<Tick> times;  ///< t_1..t_N (absolute), for the hot-start shift
  int phase = 0;            ///< the support phase at t
  walking::PhaseKind kind = walking::PhaseKind::double_support;
};

struct WalkSequence {
  WalkSetup setup;
  std::vector<QpCase> qps;   ///< the measured QPs, in time order
  int excluded_initial = 0;  ///< QPs solved during the initial double support (left out)
  Tick first_t = 0, last_t = 0;
  double T_min = 0.0, T_max = 0.0;  ///< over every sample of every QP [s]
  double h_min = 0.0, h_max = 0.0;  ///< c^z / g [s^2]
  double com_height_min = 0.0, com_height_max = 0.0;  ///< [m]
};

/// The sample end times of the window at `now` (t_1..t_N), per setup.grid.
void sample_times(const WalkSetup& setup, Tick now, std::vector<Tick>& times);

/// Runs the closed loop with the exact active-set solver (cold starts) and records the QPs.
/// Throws std::invalid_argument for a bad setup, std::runtime_error if a QP of the loop is
/// not solved or the loop diverges (the CoM more than 1 m from the support's centre, as
/// happens with samples much longer than the control period: N <= 8 at P = 1.5 s).
WalkSequence make_walk_sequence(const WalkSetup& setup);

}  // namespace zmpc::bench
