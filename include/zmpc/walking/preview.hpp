#pragma once
// The preview window builder: for the control step at time `now`, the N samples of one
// zmpc::Problem (docs/walking.md, Sec. 5).
//
// Sample k (k = 1..N) ends at time t_k; T_k = t_k - t_{k-1} with t_0 = now. At t_k it takes
// h_k = c^z(t_k) / g (Sec. IV-B), and the support rectangle in force at t_k: its angle
// theta_k, its centre as the reference ZMP and zmp_min/max = R(theta_k)^T centre -/+ half.
// The sample times (Sec. IV-A):
//   uniform: t_k = now + k T; with first_sample = control, t_1 = now + dt (the control
//            period) and t_k = t_1 + (k - 1) T, the paper's {2, 20, 20, ...} ms example;
//   aligned: every support phase is cut into ceil(D / T) samples whose lengths are whole
//            control periods and differ by at most one, so that every support switch is a
//            sample boundary; after the plan, samples of length T. The window holds the
//            next N of these boundaries after now (first_sample = regular), or now + dt and
//            then the next N - 1 boundaries after it (first_sample = control).
// With first_sample = control, the ZMP at every control step is a constrained sample.
//
// Footstep adaptation (paper Sec. IV-C; docs/walking.md, Sec. 11): every footstep of the
// window that has not frozen (landed, or is within freeze_before of landing) gets a
// FootstepVariable (theta: its angle in the plan given), and each sample its shares: 1 in
// single support on it; in a double support from A to B at fraction s (W3.1), 1 - s for A
// and s for B. Since the centre of (W3.1) is (1-s) p_A + s p_B and its angle and size do not
// depend on the positions, the shifted rectangle is exactly that of the moved feet.

#include <vector>

#include "zmpc/model/problem.hpp"
#include "zmpc/walking/height.hpp"
#include "zmpc/walking/plan.hpp"
#include "zmpc/walking/time.hpp"

namespace zmpc::walking {

enum class Sampling { uniform, aligned };
enum class FirstSample { regular, control };
const char* to_string(Sampling sampling);
const char* to_string(FirstSample first);

struct PreviewSettings {
  int samples = 75;           ///< N
  Tick period = 20000;        ///< T: the regular sample length, a multiple of dt
  Sampling sampling = Sampling::uniform;
  FirstSample first_sample = FirstSample::regular;
};

/// Which footsteps the QP may move, and how (the scenario's `adaptation:`, docs/walking.md,
/// Sec. 11). Disabled: the problems have no footstep variables.
struct FootstepAdaptation {
  bool enabled = false;
  double weight = 3e6;  ///< mu: the objective gains (mu/2)|s_i|^2 (docs/walking.md 11.3)
  /// Kinematic limits on the shift s_i, in the footstep's frame, around its planned
  /// position (each range contains 0).
  Vector2 shift_min = Vector2(-0.1, -0.1);
  Vector2 shift_max = Vector2(0.1, 0.1);
  /// The y limits are those of a left foot (positive: outwards) and a right foot's are
  /// mirrored: [-shift_max.y, -shift_min.y].
  bool mirror_right = false;
  int max_footsteps = 0;   ///< the next this many unfrozen footsteps at most; 0: all
  Tick freeze_before = 0;  ///< a footstep freezes this long before it lands [ticks]
  bool carry = true;       ///< a landed footstep moves the rest of the plan with it

  /// When footstep i (>= 2) stops being adaptable: landing - freeze_before.
  Tick freeze_time(const WalkPlan& plan, int i) const { return plan.landing(i) - freeze_before; }
};

/// The CoM state, per axis (c, cdot, cddot), with c^z given separately by the profile.
struct CoMState {
  Vector3 x = Vector3::Zero();
  Vector3 y = Vector3::Zero();
  Vector2 position() const { return {x(0), y(0)}; }
  Vector2 velocity() const { return {x(1), y(1)}; }
  Vector2 acceleration() const { return {x(2), y(2)}; }
};

class PreviewBuilder {
 public:
  PreviewBuilder() = default;
  /// Throws std::invalid_argument when N < 1, dt <= 0, or T is not a positive multiple of
  /// dt.
  PreviewBuilder(const PreviewSettings& settings, Tick control_period,
                 const FootstepAdaptation& adaptation = {});

  /// Fills problem.initial (from the CoM state, at h_0 = c^z(now) / g) and problem.preview
  /// (resized to N: no allocation once it has that size); problem.weights is left alone.
  /// With adaptation, also problem.footsteps (variable v: footstep first_variable() + v of
  /// `plan`, shifts relative to its position there) and every sample's shares; else
  /// problem.footsteps is cleared and the shares are -1. The plan's footstep count bounds
  /// problem.footsteps: reserve that much to avoid allocation.
  void build(const WalkPlan& plan, const HeightProfile& height, Tick now,
             const CoMState& state, Problem& problem);
  /// The sample end times t_1..t_N alone.
  void sample_times(const WalkPlan& plan, Tick now, std::vector<Tick>& times) const;

  /// Of the last build: t_k (index k - 1) and the phase in force at t_k.
  const std::vector<Tick>& times() const { return times_; }
  const std::vector<int>& phases() const { return phases_; }
  const PreviewSettings& settings() const { return settings_; }
  const FootstepAdaptation& adaptation() const { return adaptation_; }
  Tick control_period() const { return control_period_; }
  /// Of the last build: the footstep index of footstep variable 0, and how many there are
  /// (0 without adaptation, or when no unfrozen footstep is in the window).
  int first_variable() const { return first_variable_; }
  int variable_count() const { return variable_count_; }

 private:
  PreviewSettings settings_;
  FootstepAdaptation adaptation_;
  int first_variable_ = 0, variable_count_ = 0;
  Tick control_period_ = 20000;
  void add_footstep_variables(const WalkPlan& plan, Tick now, Problem& problem);
  std::vector<Tick> times_;
  std::vector<int> phases_;
};

/// The first `count` aligned-grid boundaries strictly after `after` (a multiple of dt).
void aligned_boundaries(const WalkPlan& plan, Tick period, Tick control_period, Tick after,
                        int count, Tick* out);

/// The hot-start shift from the window with sample times `old_times` to the one with
/// `new_times`: the s in [0, max_shift] that minimises sum_k |old_{k+s} - new_k| (old index
/// clamped to the last sample), i.e. the shift under which the old samples best match the
/// new ones in time (docs/walking.md, Sec. 6.2). Ties go to the smaller shift.
int best_shift(const std::vector<Tick>& old_times, const std::vector<Tick>& new_times,
               int max_shift);

/// The hot-start map from the window with sample times `old_times` to the one with
/// `new_times` (docs/walking.md, eq. W6.2): from[k] is the old sample nearest in time to new
/// sample k (ties to the later one), or -1 past the old window: when new sample k is nearer
/// to where one more old sample (of the last one's length) would be than to the last one.
/// On a grid that moves by whole samples it is the shift k + s of best_shift; on a
/// nonuniform grid that moves with the clock it matches every sample, where one shift can
/// match only part of the window. `from` takes new_times.size() entries (allocates only if
/// that exceeds its capacity).
void match_samples(const std::vector<Tick>& old_times, const std::vector<Tick>& new_times,
                   std::vector<int>& from);

/// Adjusts a map of match_samples for the hot start of the active set (docs/walking.md,
/// eq. W6.3): the end of the preview binds alike from one window to the next, so the new
/// last sample takes the old last one's state, and a sample that would take the old last
/// one (no longer last) takes the one before it. Unchanged when the windows coincide or the
/// old one has fewer than 2 samples.
void keep_terminal(std::vector<int>& from, int old_samples);

}  // namespace zmpc::walking
