// Extreme but valid data (issue 7): weights from 1e-6 to 1e6, T from 1 ms to 0.5 s, N up to
// 2000, angles of any size, tiny rectangles, far-away coordinates, near-singular samples.
// Each problem passes check_problem; each solver must then either solve it (the KKT
// residual recomputed from the problem data within 1e-6) or report a non-solved status with
// a finite point that meets the dynamics and the bounds; never a NaN. docs/robustness.md,
// Sec. 2.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc {
namespace {

// What "solved" must mean, recomputed from the problem data (compute_kkt_residuals): the
// active-set and interior-point solvers check their result against their own kkt_tolerance
// (1e-9 by default) and report numerical_failure above it, so their tolerance is that one.
// The dense solver checks nothing itself; its contract (docs/robustness.md, Sec. 2) is the
// loosest tolerance any solver preset claims, InteriorPointSettings::fast()'s 1e-6.
const double kDenseTolerance = InteriorPointSettings::fast().kkt_tolerance;

struct Walk {
  int samples = 75;
  double T = 0.02;
  double com_height = 0.8;        // [m]
  Weights weights;
  double half = 0.05;             // rectangle half size [m]
  double step = 0.15;             // footstep advance [m]
  int samples_per_step = 8;
  double offset = 0.0;            // all coordinates shifted by this [m]
  double velocity = 0.0;          // initial CoM velocity [m/s]
  std::function<double(int)> theta = [](int) { return 0.0; };
};

// A forward walk on rectangles of size 2 half, turned by theta(k); the reference at the
// centres, 1/3 of the samples with a reference 0.2 m off (so that bounds become active).
Problem make(const Walk& w) {
  Problem p;
  p.weights = w.weights;
  p.initial.h = w.com_height / kGravity;
  p.initial.zmp = Vector2(w.offset, w.offset);
  p.initial.velocity = Vector2(w.velocity, 0.3 * w.velocity);
  p.preview.resize(static_cast<std::size_t>(w.samples));
  for (int k = 1; k <= w.samples; ++k) {
    const int footstep = k / w.samples_per_step;
    const Vector2 centre = Vector2(w.offset, w.offset) +
                           Vector2(w.step * footstep, footstep % 2 ? 0.1 : -0.1);
    PreviewSample& s = p.preview[static_cast<std::size_t>(k - 1)];
    s.T = w.T;
    s.h = p.initial.h;
    s.theta = w.theta(k);
    const Eigen::Rotation2Dd R(s.theta);
    const Vector2 local = R.inverse() * centre;
    s.zmp_min = local - Vector2::Constant(w.half);
    s.zmp_max = local + Vector2::Constant(w.half);
    s.zmp_ref = centre + (k % 3 == 0 ? Vector2(0.2, -0.2) : Vector2::Zero());
  }
  return p;
}

bool g_strict_ip = false;  // the interior point's iteration_limit point checked too

struct Tally {
  int solved = 0, other = 0;
};

struct Check {
  double tolerance;           // what "solved" must meet (see kDenseTolerance)
  bool not_feasible_at_limit = false;  // Goldfarb-Idnani: a dual method, iterates infeasible
  double regularization = 0;  // the solver's ActiveSetSettings/InteriorPointSettings value
};

// The guarantee, for one solver's outcome on a valid problem: never invalid_problem, a
// finite point whatever the status; solved within the tolerance; at iteration_limit a
// primal method's best point meets the dynamics and the bounds (common.hpp).
// With w_acceleration = 0 the sparse solvers minimise f + (eps/2) sum |cddot|^2 with
// eps = regularization * min(w_zmp, w_velocity, w_jerk) (ActiveSetSettings, Sec. V-C):
// their result is checked against that problem (regularization 0: the problem as given).
void expect_solved_or_reported(const Problem& p, SolveStatus status, const Solution& s,
                               const Check& check, const std::string& what, Tally& tally) {
  ASSERT_NE(status, SolveStatus::invalid_problem) << what;
  ASSERT_NE(status, SolveStatus::not_run) << what;
  ASSERT_EQ(s.size(), p.size()) << what;
  EXPECT_TRUE(s.jerk.allFinite() && s.state.allFinite()) << what << ": " << to_string(status);
  Weights weights = p.weights;
  if (weights.acceleration == 0.0 && check.regularization > 0.0)
    weights.acceleration =
        check.regularization * std::min({weights.zmp, weights.velocity, weights.jerk});
  const KktResiduals r = compute_kkt_residuals(p, s, weights);
  if (status == SolveStatus::solved) {
    ++tally.solved;
    EXPECT_TRUE(s.dynamics_multiplier.allFinite() && s.bound_multiplier.allFinite()) << what;
    EXPECT_LE(r.max_relative(), check.tolerance)
        << what << ": solved with stationarity " << r.stationarity_relative << ", dynamics "
        << r.dynamics_relative << ", bounds " << r.bound_violation << ", complementarity "
        << r.complementarity_relative;
    return;
  }
  ++tally.other;
  if (status != SolveStatus::iteration_limit || check.not_feasible_at_limit) return;
  EXPECT_LE(r.dynamics_relative, check.tolerance) << what << ": " << to_string(status);
  EXPECT_LE(r.bound_violation, check.tolerance) << what << ": " << to_string(status);
}

struct Tallies {
  Tally as, ip, dense;
};

// all: every solver, the active set cold and hot from its own result; sparse: no dense
// solver (N or the conditioning beyond it, docs/dense.md Sec. 5); cold_only: the sparse
// solvers cold (N = 2000).
enum class Run { all, sparse, cold_only };

// Solves p with the active-set solver, the interior-point solver (primal-dual, cold and
// warm from the active-set result) and the dense solver, checks each outcome, and when two
// solve checks that they found the same optimum (a strictly convex QP has one; each is
// within 1e-6 relative of its KKT conditions, to which the objective error is first order).
void check_all(const Problem& p, const std::string& what, Tallies& t, Run run = Run::all) {
  const ProblemError e = check_problem(p);
  ASSERT_TRUE(e.ok) << what << ": " << e.message;
  const bool verbose = std::getenv("ZMPC_EXTREME_VERBOSE") != nullptr;
  ActiveSetSolver as(p.size());
  const SolveStatus s = as.solve(p);
  if (s != SolveStatus::solved && verbose)
    std::printf("  as, %s: %s after %d iterations: %s\n", what.c_str(), to_string(s),
                as.info().iterations, as.info().message);
  const Check as_check{as.settings().kkt_tolerance, false, as.settings().regularization};
  expect_solved_or_reported(p, s, as.solution(), as_check, "as, " + what, t.as);
  const Solution as_solution = as.solution();
  if (run != Run::cold_only) {
    const SolveStatus hot = as.solve(p, as.active_set(), &as_solution);
    expect_solved_or_reported(p, hot, as.solution(), as_check, "as hot, " + what, t.as);
  }

  InteriorPointSolver ip(p.size());
  // Known gap (reported): at iteration_limit the interior-point point can be off the
  // dynamics (relative 2e-9 .. 1 on these families), which docs/interior_point.md promises
  // only "normally"; checked by InteriorPointLimitPointMeetsTheDynamics. Until it
  // is fixed, only finiteness is required of it there.
  const Check ip_check{ip.settings().kkt_tolerance, !g_strict_ip, ip.settings().regularization};
  const SolveStatus is = ip.solve(p);
  if (is != SolveStatus::solved && verbose)
    std::printf("  ip, %s: %s after %d iterations: %s\n", what.c_str(), to_string(is),
                ip.info().iterations, ip.info().message);
  expect_solved_or_reported(p, is, ip.solution(), ip_check, "ip, " + what, t.ip);
  const bool same_qp = p.weights.acceleration > 0.0;  // else each regularises its own way
  if (s == SolveStatus::solved && is == SolveStatus::solved && same_qp) {
    const double fa = objective(p, as_solution), fi = objective(p, ip.solution());
    EXPECT_NEAR(fa, fi, 1e-6 * std::max(1.0, std::abs(fa))) << "as and ip, " << what;
  }
  if (run != Run::cold_only) {
    const SolveStatus iw = ip.solve(p, as_solution);
    expect_solved_or_reported(p, iw, ip.solution(), ip_check, "ip warm, " + what, t.ip);
  }
  if (run != Run::all) return;

  DenseSolver d(p.size());
  const SolveStatus ds = d.solve(p);
  const Check dense_check{kDenseTolerance, ds == SolveStatus::iteration_limit, 0.0};
  expect_solved_or_reported(p, ds, d.solution(), dense_check, "dense, " + what, t.dense);
  if (s == SolveStatus::solved && ds == SolveStatus::solved && same_qp) {
    const double fa = objective(p, as_solution), fd = objective(p, d.solution());
    EXPECT_NEAR(fa, fd, 1e-6 * std::max(1.0, std::abs(fd))) << "as and dense, " << what;
  }
}

void print(const char* family, const Tallies& t) {
  std::printf("%-26s as: %d solved, %d reported; ip: %d solved, %d reported; dense: %d "
              "solved, %d reported\n",
              family, t.as.solved, t.as.other, t.ip.solved, t.ip.other, t.dense.solved,
              t.dense.other);
}

// Every combination of the four weights in {1e-6, 1, 1e6} (w_acceleration also 0).
// The sparse solvers work on S = E G^-1 E^T (eq. 5.5), whose conditioning grows with the
// spread of G's diagonal, i.e. of the weights: beyond about 1e9 apart the assembled S is
// numerically indefinite (eigenvalues -1e-16 relative, cond >= 1e15 even Jacobi-scaled,
// docs/robustness.md Sec. 2), and a status is all that can be asked. Within 1e6 of each
// other (10x the default weights' spread, w_zmp / w_acceleration = 1e5) both sparse solvers
// must solve every combination, cold and warm/hot.
TEST(Extreme, WeightsFrom1eMinus6To1e6) {
  Tallies t, narrow, medium, wide;
  const double values[] = {1e-6, 1.0, 1e6};
  for (double wz : values)
    for (double wv : values)
      for (double wj : values)
        for (double wa : {0.0, 1e-6, 1e6}) {
          Walk w;
          w.weights = {wz, wv, wa, wj};
          char what[96];
          std::snprintf(what, sizeof what, "weights zmp %g velocity %g acceleration %g jerk %g",
                        wz, wv, wa, wj);
          // w_acceleration = 0: the solvers' regularisation (ActiveSetSettings, 1e-3 of the
          // smallest other weight) is the weight actually used.
          const double acc = wa > 0.0 ? wa : 1e-3 * std::min({wz, wv, wj});
          const double spread =
              std::max({wz, wv, acc, wj}) / std::min({wz, wv, acc, wj});
          Tallies one;
          check_all(make(w), what, one);
          Tallies& cls = spread <= 1.000001e6 ? narrow : spread <= 1.000001e9 ? medium : wide;
          for (Tallies* sum : {&t, &cls}) {
            sum->as.solved += one.as.solved, sum->as.other += one.as.other;
            sum->ip.solved += one.ip.solved, sum->ip.other += one.ip.other;
            sum->dense.solved += one.dense.solved, sum->dense.other += one.dense.other;
          }
        }
  print("weights 1e-6..1e6", t);
  print("  spread <= 1e6", narrow);
  print("  spread 1e6..1e9", medium);
  print("  spread > 1e9", wide);
  EXPECT_EQ(t.as.solved + t.as.other, 2 * 81);
  EXPECT_GT(narrow.as.solved, 0);  // the class is not empty
  EXPECT_EQ(narrow.as.other, 0);
  EXPECT_EQ(narrow.ip.other, 0);
  EXPECT_EQ(narrow.dense.other, 0);
  EXPECT_EQ(t.dense.other, 0);  // the condensed Hessian copes with every combination
}

TEST(Extreme, SamplePeriodsFrom1msTo500ms) {
  Tallies t;
  for (double T : {0.001, 0.005, 0.02, 0.1, 0.3, 0.5}) {
    for (double height : {0.3, 0.8, 1.5}) {
      Walk w;
      w.T = T;
      w.com_height = height;
      // T^3/6 - hT = T (T^2/6 - h) must not vanish: skip the pairs near T^2 = 6h.
      if (std::abs(T * T / 6.0 - height / kGravity) < 0.2 * height / kGravity) continue;
      w.samples = std::max(10, std::min(300, static_cast<int>(1.5 / T)));
      w.samples_per_step = std::max(1, static_cast<int>(0.8 / T));
      char what[64];
      std::snprintf(what, sizeof what, "T %g, c^z %g, N %d", T, height, w.samples);
      check_all(make(w), what, t, Run::all);
    }
  }
  print("T 1 ms..0.5 s", t);
  EXPECT_GT(t.as.solved, 0);
}

TEST(Extreme, LongHorizonsUpTo2000Samples) {
  Tallies t;
  Walk w;
  w.samples = 2000;
  w.T = 0.1;  // 200 s of preview
  check_all(make(w), "N 2000, T 0.1", t, Run::cold_only);
  test::RandomProblemOptions o;  // T about 1.6 s / N: 0.8 ms
  o.samples = 2000;
  o.outside = 0.3;
  check_all(test::random_problem(2077, o), "random N 2000", t, Run::cold_only);
  // The dense solver (O(N^3) time, 4 (2N)^2 doubles: 5 MB at N = 200) up to N = 200.
  for (int n : {100, 200}) {
    o.samples = n;
    check_all(test::random_problem(91 + static_cast<std::uint64_t>(n), o),
              "random N " + std::to_string(n), t);
  }
  print("N up to 2000", t);
  EXPECT_GT(t.as.solved, 0);
}

TEST(Extreme, AnglesOfAnySize) {
  Tallies t;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> any(-1e6, 1e6);
  const std::function<double(int)> thetas[] = {
      [](int k) { return 1e3 * k; },                // far past a turn, changing every sample
      [](int) { return -1e6; },                     // at max_abs_coordinate
      [](int k) { return 1e5 + 0.3 * (k / 8); },    // large but walking-like
      [&](int) { return any(rng); },                // anything
      [](int k) { return k % 2 ? M_PI / 2 : -M_PI; },
  };
  int i = 0;
  for (const auto& theta : thetas) {
    Walk w;
    w.theta = theta;
    check_all(make(w), "angles #" + std::to_string(i++), t);
  }
  print("angles of any size", t);
  EXPECT_EQ(t.as.other, 0);  // rotating a rectangle does not change the conditioning
  EXPECT_EQ(t.dense.other, 0);
}

TEST(Extreme, TinyRectanglesAndFarCoordinates) {
  Tallies t;
  for (double half : {1e-3, 1e-6, 1e-9}) {
    Walk w;
    w.half = half;
    check_all(make(w), "half size " + std::to_string(half), t);
  }
  for (double offset : {1e3, 1e5, 9e5}) {
    Walk w;
    w.offset = offset;
    check_all(make(w), "offset " + std::to_string(offset), t);
  }
  for (double v : {10.0, 1e3}) {
    Walk w;
    w.velocity = v;
    w.half = 1e-4;
    check_all(make(w), "velocity " + std::to_string(v), t);
  }
  print("tiny rectangles, far away", t);
  EXPECT_GT(t.as.solved, 0);
}

// Nearly uncontrollable samples: h just outside the band around T^2/6 that check_problem
// rejects (min_relative_b1 = 1e-6), so b1 is tiny and the jerk that moves the ZMP huge.
Walk nearly_uncontrollable(double relative) {
  Walk w;
  w.T = 0.3;
  w.com_height = kGravity * (w.T * w.T / 6.0) * (1.0 + relative);
  w.samples = 10;
  w.samples_per_step = 2;
  return w;
}

TEST(Extreme, NearlyUncontrollableSamples) {
  Tallies t;
  for (double relative : {3e-6, 1e-4, 1e-2})
    check_all(make(nearly_uncontrollable(relative)),
              "b1 relative " + std::to_string(relative), t, Run::sparse);
  print("nearly uncontrollable", t);
}

// Was a known gap: on these the dense solver returned solved with the bounds violated by
// micrometres to kilometres (the condensed Hessian of a long or fast-diverging preview is
// too ill-conditioned). It now checks the KKT residuals of its result against the problem
// (DenseSettings::kkt_tolerance) and reports numerical_failure.
TEST(Extreme, DenseNeverClaimsGarbage) {
  Tallies t;
  Walk slow;  // T = 0.5 s on a 0.3 m pendulum: 4.6e-6 m outside
  slow.T = 0.5;
  slow.com_height = 0.3;
  slow.samples = 10;
  slow.samples_per_step = 1;
  check_all(make(slow), "T 0.5, c^z 0.3, N 10", t);
  Walk long_walk;  // 50 s of preview: 1.7e6 m outside
  long_walk.samples = 500;
  long_walk.T = 0.1;
  check_all(make(long_walk), "N 500, T 0.1", t);
  for (double relative : {3e-6, 1e-4, 1e-2})  // 7e5, 4e4, 1e3 m outside
    check_all(make(nearly_uncontrollable(relative)),
              "b1 relative " + std::to_string(relative), t);
}

// Was a known gap (iteration_limit points off the dynamics, relative 6e-3, 0.45 at N = 2000),
// fixed in 77bfbf8: the best feasible iterate is returned, as common.hpp promises.
TEST(Extreme, InteriorPointLimitPointMeetsTheDynamics) {
  g_strict_ip = true;
  Tallies t;
  Walk w;
  w.weights = {1e-6, 1e-6, 0.0, 1.0};
  check_all(make(w), "weights zmp 1e-6 velocity 1e-6 acceleration 0 jerk 1", t, Run::sparse);
  test::RandomProblemOptions o;
  o.samples = 2000;
  o.outside = 0.3;
  check_all(test::random_problem(2077, o), "random N 2000", t, Run::cold_only);
  g_strict_ip = false;
}

}  // namespace
}  // namespace zmpc
