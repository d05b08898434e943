#pragma once
// A walking scenario, read from YAML (the schema: docs/walking.md, Sec. 7).
//
// Every error is a std::invalid_argument with one line naming the file, the line, the YAML
// path and the value, e.g.
//   walk.yaml:7: timing.single_support = -0.1: must be positive
// Unknown and duplicate keys are rejected; so are NaN, infinities and wrong types.

#include <string>
#include <vector>

#include "zmpc/model/problem.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/walking/height.hpp"
#include "zmpc/walking/plan.hpp"
#include "zmpc/walking/preview.hpp"
#include "zmpc/walking/time.hpp"

namespace zmpc::walking {

struct Robot {
  double com_height = 0.8;  ///< nominal c^z [m]
  double mass = 0.0;        ///< [kg]; 0: not given (impulses in N s then need it)
  FootGeometry foot;
};

/// An impulse on the CoM: its velocity jumps by delta_velocity at time t (a control tick),
/// before the QP of that tick is solved.
struct Disturbance {
  Tick t = 0;
  Vector2 delta_velocity = Vector2::Zero();
};

struct SolverChoice {
  std::string name = "as";  ///< "as": ActiveSetSolver (exact or approximate mode)
  ActiveSetSettings active_set;
  bool hot_start = true;
  /// The label of solver.csv: "as" or "as-approximate".
  std::string label() const;
};

/// When the walk counts as fallen (docs/walking.md, Sec. 8).
struct FallCriterion {
  /// The capture point c + cdot sqrt(c^z / g) may leave the convex hull of the feet on the
  /// ground and the next footstep by at most this [m].
  double margin = 0.05;
  /// The simulation stops this long after a fall [ticks].
  Tick stop_after = 500000;
};

struct Scenario {
  std::string name;    ///< optional label
  std::string source;  ///< the file (or name) it was read from
  Robot robot;
  std::vector<Footstep> footsteps;  ///< explicit or generated, angles as given
  Timing timing;
  Tick control_period = 20000;
  PreviewSettings preview;
  HeightProfile height;  ///< constant robot.com_height unless a profile is given
  Weights weights;
  SolverChoice solver;
  std::vector<Disturbance> disturbances;  ///< sorted by time
  FallCriterion fall;
  /// Footstep adaptation (`adaptation:`, docs/walking.md, Sec. 11); off without the section.
  FootstepAdaptation adaptation;
  /// Things that are valid but doubtful (e.g. a preview shorter than one step).
  std::vector<std::string> warnings;

  /// The plan of footsteps and phases (validated at parse time, so this does not throw).
  WalkPlan plan() const { return WalkPlan(footsteps, timing, robot.foot); }
};

/// The largest file load_scenario reads.
inline constexpr std::size_t kMaxScenarioBytes = 4u << 20;
/// Bounds that keep a scenario's memory and run time sane.
inline constexpr int kMaxPreviewSamples = 10000;
inline constexpr int kMaxFootsteps = 1000000;
inline constexpr std::int64_t kMaxControlSteps = 100000000;
/// Longer walks are valid but get a warning (their outputs take hundreds of megabytes).
inline constexpr std::int64_t kLongWalkControlSteps = 1000000;

/// Parses YAML text; `source` names it in messages (e.g. the file name).
Scenario parse_scenario(const std::string& text, const std::string& source);
/// Reads and parses a file (messages name it by the path given).
Scenario load_scenario(const std::string& path);

}  // namespace zmpc::walking
