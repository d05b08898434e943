// The dense (condensed) formulation and its Goldfarb-Idnani solver (docs/dense.md):
// condensing checked against simulation and against the textbook W^T Q W product, the
// solver checked by KKT residuals recomputed from the problem data (not the solver's word).

#include "zmpc/solvers/dense.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "../../src/solvers/goldfarb_idnani.hpp"
#include "counting_malloc.hpp"
#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

// Heap allocations are counted by tests/support/counting_malloc (malloc interposed).

namespace zmpc {
namespace {

using test::random_problem;
using test::RandomProblemOptions;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The jerks of the condensed vector u = (u^x; u^y) (eq. D.1), states by the 6x6 dynamics.
Solution simulate(const Problem& p, const Eigen::VectorXd& u) {
  const int n = p.size();
  Solution s;
  s.resize(n);
  Vector6 x = p.initial.stacked();
  for (int k = 1; k <= n; ++k) {
    const Vector2 uk(u(k - 1), u(n + k - 1));
    const SampleDynamics d = p.dynamics(k - 1);
    x = d.A6() * x + d.B6() * uk;
    s.jerk.col(k - 1) = uk;
    s.state.col(k - 1) = x;
  }
  return s;
}

struct Condensed {
  double value, scale;
};
Condensed condensed_objective(const DenseSolver& d, const Eigen::VectorXd& u) {
  const double quad = 0.5 * u.dot(d.hessian() * u), lin = d.gradient().dot(u);
  return {quad + lin + d.constant(),
          std::abs(quad) + std::abs(lin) + std::abs(d.constant())};
}

struct Case {
  const char* name;
  RandomProblemOptions options;
};
std::vector<Case> cases() {
  std::vector<Case> out;
  RandomProblemOptions o;
  out.push_back({"default", o});
  o.outside = 0.3;
  out.push_back({"outside", o});
  o.push = 0.5;
  out.push_back({"outside+push", o});
  o.outside = 0.0;
  out.push_back({"push", o});
  o = {};
  o.acceleration_weight = 0.0;
  o.outside = 0.2;
  out.push_back({"no-acceleration-weight", o});
  o = {};
  o.rotate = false;
  o.outside = 0.2;
  out.push_back({"no-rotation", o});
  o = {};
  o.uniform_T = true;
  o.constant_h = true;
  o.outside = 0.2;
  o.push = 0.3;
  out.push_back({"uniform", o});
  return out;
}

const std::vector<int> kSizes = {1, 2, 3, 4, 6, 10, 17, 25, 40, 60, 75, 100};

// ---- condensing (docs/dense.md Sec. 2) ----

TEST(DenseCondensing, ReproducesObjectiveAndZmpOfRandomJerks) {
  DenseSolver solver(100);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  int checked = 0;
  for (const Case& c : cases()) {
    for (int n : kSizes) {
      for (std::uint64_t seed = 0; seed < 2; ++seed) {
        RandomProblemOptions o = c.options;
        o.samples = n;
        const Problem p = random_problem(1000 * seed + n, o);
        ASSERT_EQ(solver.form(p), SolveStatus::solved) << c.name << " N=" << n;
        ASSERT_EQ(solver.hessian().rows(), 2 * n);
        const Eigen::MatrixXd H = solver.hessian();
        EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
        for (double scale : {0.0, 1.0, 30.0, 1000.0}) {
          Eigen::VectorXd u(2 * n);
          for (int i = 0; i < 2 * n; ++i) u(i) = scale * normal(rng);
          const Solution s = simulate(p, u);
          const double f = objective(p, s);
          const Condensed fc = condensed_objective(solver, u);
          EXPECT_NEAR(fc.value, f, 1e-11 * std::max(1.0, fc.scale))
              << c.name << " N=" << n << " scale=" << scale;
          // Row 2(k-1)+a of C u, shifted by the bound offset, is (R(theta_k)^T z_k)_a.
          const Eigen::VectorXd cu = solver.constraint_matrix() * u;
          for (int k = 1; k <= n; ++k) {
            const PreviewSample& q = p.preview[k - 1];
            const Vector2 local = Eigen::Rotation2Dd(q.theta).inverse() * s.zmp(k);
            for (int a = 0; a < 2; ++a) {
              const int row = 2 * (k - 1) + a;
              const double offset = q.zmp_min(a) - solver.constraint_lower()(row);
              EXPECT_NEAR(cu(row) + offset, local(a),
                          1e-11 * std::max(1.0, std::abs(cu(row)) + std::abs(offset)));
              EXPECT_NEAR(q.zmp_max(a) - solver.constraint_upper()(row), offset,
                          1e-12 * std::max(1.0, std::abs(offset)));
            }
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
}

// Paper eq. (2): H = W^T Qbar W + w_jerk I, with W the response of the states to unit
// jerks, built here by simulation — an independent route to H and g.
TEST(DenseCondensing, HessianAndGradientMatchTextbookProduct) {
  DenseSolver solver(40);
  for (int n : {1, 2, 5, 13, 40}) {
    for (const Case& c : cases()) {
      RandomProblemOptions o = c.options;
      o.samples = n;
      const Problem p = random_problem(77 + n, o);
      ASSERT_EQ(solver.form(p), SolveStatus::solved);
      const Weights& w = p.weights;
      Problem p0 = p;
      p0.initial = InitialState{p.initial.h, Vector2::Zero(), Vector2::Zero(), Vector2::Zero()};
      Eigen::MatrixXd W(6 * n, 2 * n);  // rows 6(k-1)..: x_k; response to u = e_j, x_0 = 0
      for (int j = 0; j < 2 * n; ++j) {
        const Solution s = simulate(p0, Eigen::VectorXd::Unit(2 * n, j));
        for (int k = 1; k <= n; ++k) W.block<6, 1>(6 * (k - 1), j) = s.state.col(k - 1);
      }
      Eigen::VectorXd qbar(6 * n), r(6 * n);
      const Solution free = simulate(p, Eigen::VectorXd::Zero(2 * n));
      for (int k = 1; k <= n; ++k) {
        qbar.segment<6>(6 * (k - 1)) << w.zmp, w.velocity, w.acceleration, w.zmp, w.velocity,
            w.acceleration;
        Vector6 grad = qbar.segment<6>(6 * (k - 1)).cwiseProduct(free.state.col(k - 1));
        grad(0) -= w.zmp * p.preview[k - 1].zmp_ref.x();
        grad(3) -= w.zmp * p.preview[k - 1].zmp_ref.y();
        r.segment<6>(6 * (k - 1)) = grad;
      }
      const Eigen::MatrixXd H_ref =
          W.transpose() * qbar.asDiagonal() * W +
          w.jerk * Eigen::MatrixXd::Identity(2 * n, 2 * n);
      const Eigen::VectorXd g_ref = W.transpose() * r;
      const double hs = H_ref.cwiseAbs().maxCoeff(), gs = g_ref.cwiseAbs().maxCoeff();
      EXPECT_LE((solver.hessian() - H_ref).cwiseAbs().maxCoeff(), 1e-12 * hs)
          << c.name << " N=" << n;
      EXPECT_LE((solver.gradient() - g_ref).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, gs))
          << c.name << " N=" << n;
      EXPECT_NEAR(solver.constant(), objective(p, free), 1e-12 * std::max(1.0, solver.constant()));
    }
  }
}

// ---- the solver on walking QPs ----

// The KKT check. Tolerances: stationarity and dynamics relative (per sample, as
// compute_kkt_residuals scales them) and bound violation [m] at 1e-9. Complementarity is
// mu times a distance in metres, and the distance of an active bound can only be known to
// the rounding of the simulated ZMP (~1e-16 m relative to the terms summed), so it is
// scaled by the largest |mu|: an active bound holds to 1e-9 m. Problems whose multipliers
// exceed 1e8 are those where the CoM is already falling (objective 1e8..1e12); there the
// per-sample scaling asks for more digits than double precision holds (the sparse solver
// misses it too), so stationarity is scaled by the largest term of the problem instead.
constexpr double kTol = 1e-9;
constexpr double kWellScaledMultiplier = 1e8;

struct KktCheck {
  bool well_scaled = true;
  double global_stationarity = 0.0;
};

KktCheck expect_kkt(const Problem& p, const Solution& s, const std::string& what) {
  const KktResiduals r = compute_kkt_residuals(p, s);
  const double mu_max = std::max(1.0, s.bound_multiplier.cwiseAbs().maxCoeff());
  const double scale = std::max({mu_max, s.dynamics_multiplier.cwiseAbs().maxCoeff(),
                                 p.weights.jerk * s.jerk.cwiseAbs().maxCoeff()});
  KktCheck c;
  c.well_scaled = mu_max <= kWellScaledMultiplier;
  c.global_stationarity = r.stationarity / scale;
  const std::string detail = what + ": stationarity " + std::to_string(r.stationarity_relative) +
                             " (global " + std::to_string(c.global_stationarity) + ") dynamics " +
                             std::to_string(r.dynamics_relative) + " bounds " +
                             std::to_string(r.bound_violation) + " compl " +
                             std::to_string(r.complementarity) + " |mu| " + std::to_string(mu_max);
  if (c.well_scaled) {
    EXPECT_LE(r.stationarity_relative, kTol) << detail;
  }
  EXPECT_LE(c.global_stationarity, kTol) << detail;
  EXPECT_LE(r.dynamics_relative, kTol) << detail;
  EXPECT_LE(r.bound_violation, kTol) << detail;
  EXPECT_LE(r.complementarity, kTol * mu_max) << detail;
  return c;
}

KktCheck expect_optimal(const Problem& p, const DenseSolver& solver, const std::string& what) {
  const Solution& s = solver.solution();
  EXPECT_EQ(s.size(), p.size()) << what;
  if (s.size() != p.size()) return {};
  const KktCheck c = expect_kkt(p, s, what);
  EXPECT_EQ(solver.info().objective, objective(p, s)) << what;
  // The dense objective at the optimum agrees with f of eq. (2.1) on the simulated states.
  Eigen::VectorXd u(2 * p.size());
  u << s.jerk.row(0).transpose(), s.jerk.row(1).transpose();
  const Condensed fc = condensed_objective(solver, u);
  EXPECT_NEAR(fc.value, solver.info().objective, 1e-10 * std::max(1.0, fc.scale)) << what;
  // The active set and the multiplier signs agree (solution.hpp convention).
  const ActiveSet& as = solver.active_set();
  EXPECT_EQ(as.samples(), p.size()) << what;
  if (as.samples() != p.size()) return c;
  EXPECT_EQ(as.count(), solver.info().active_set_size) << what;
  for (int k = 1; k <= p.size(); ++k) {
    const PreviewSample& q = p.preview[k - 1];
    const Vector2 local = Eigen::Rotation2Dd(q.theta).inverse() * s.zmp(k);
    for (int a = 0; a < 2; ++a) {
      const double mu = s.bound_multiplier(a, k - 1);
      switch (as.at(k, a)) {
        case BoundState::free: EXPECT_EQ(mu, 0.0) << what; break;
        case BoundState::lower:
          EXPECT_GE(mu, 0.0) << what;
          EXPECT_NEAR(local(a), q.zmp_min(a), kTol) << what;
          break;
        case BoundState::upper:
          EXPECT_LE(mu, 0.0) << what;
          EXPECT_NEAR(local(a), q.zmp_max(a), kTol) << what;
          break;
      }
    }
  }
  return c;
}

TEST(DenseSolver, KktOnRandomWalkingProblems) {
  DenseSolver solver(100);
  long active_total = 0, solves = 0, well_scaled = 0;
  for (const Case& c : cases()) {
    for (int n : kSizes) {
      for (std::uint64_t seed = 0; seed < 3; ++seed) {
        RandomProblemOptions o = c.options;
        o.samples = n;
        const Problem p = random_problem(31 * seed + 7 * n + 1, o);
        const std::string what = std::string(c.name) + " N=" + std::to_string(n) +
                                 " seed=" + std::to_string(seed);
        ASSERT_EQ(solver.solve(p), SolveStatus::solved) << what << ": " << solver.info().message;
        well_scaled += expect_optimal(p, solver, what).well_scaled;
        active_total += solver.info().active_set_size;
        ++solves;
      }
    }
  }
  // The problems must exercise the active set, else this test proves little; and most of
  // them must get the strict per-sample check.
  EXPECT_GT(active_total, 5 * solves);
  EXPECT_GT(well_scaled, 8 * solves / 10);
}

// The refinement (eq. D.19) is what brings the active bounds to the rounding of the
// simulated ZMP: without it they hold only to the rounding of C u (larger by the size of
// the terms that cancel).
TEST(DenseSolver, RefinementReducesTheResiduals) {
  DenseSettings plain;
  plain.refinement_steps = 0;
  DenseSolver refined(75), unrefined(75, plain);
  double compl_refined = 0.0, compl_plain = 0.0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    RandomProblemOptions o;
    o.samples = 75;
    o.outside = 0.3;
    const Problem p = random_problem(seed, o);
    ASSERT_EQ(refined.solve(p), SolveStatus::solved);
    ASSERT_EQ(unrefined.solve(p), SolveStatus::solved);
    const double mr = std::max(1.0, refined.solution().bound_multiplier.cwiseAbs().maxCoeff());
    const double mp = std::max(1.0, unrefined.solution().bound_multiplier.cwiseAbs().maxCoeff());
    compl_refined += compute_kkt_residuals(p, refined.solution()).complementarity / mr;
    compl_plain += compute_kkt_residuals(p, unrefined.solution()).complementarity / mp;
    EXPECT_EQ(refined.active_set().state, unrefined.active_set().state);
  }
  EXPECT_LT(compl_refined, 0.5 * compl_plain);
}

// Cross-check with the sparse exact active-set solver (an independent method on an
// independent formulation): same optimum. Not with w_acceleration = 0, which the sparse
// solver regularises (ActiveSetSettings::regularization), so that its optimum differs.
// On the badly scaled problems (|mu| > 1e8, see expect_kkt) a sparse failure is counted and
// printed, not failed: that belongs to the sparse solver's own tests.
TEST(DenseSolver, AgreesWithSparseActiveSet) {
  DenseSolver dense(100);
  ActiveSetSolver sparse(100);
  double worst_objective = 0.0, worst_jerk = 0.0;
  int compared = 0, sparse_failed = 0;
  for (const Case& c : cases()) {
    if (c.options.acceleration_weight == 0.0) continue;
    for (int n : kSizes) {
      for (std::uint64_t seed = 0; seed < 3; ++seed) {
        RandomProblemOptions o = c.options;
        o.samples = n;
        const Problem p = random_problem(31 * seed + 7 * n + 1, o);
        const std::string what = std::string(c.name) + " N=" + std::to_string(n) +
                                 " seed=" + std::to_string(seed);
        ASSERT_EQ(dense.solve(p), SolveStatus::solved) << what;
        const bool well_scaled =
            dense.solution().bound_multiplier.cwiseAbs().maxCoeff() <= kWellScaledMultiplier;
        if (sparse.solve(p) != SolveStatus::solved) {
          if (well_scaled)
            ADD_FAILURE() << what << ": the sparse solver says "
                          << to_string(sparse.info().status);
          else
            std::printf("(%s: |mu| > 1e8, the sparse solver says %s)\n", what.c_str(),
                        to_string(sparse.info().status));
          ++sparse_failed;
          continue;
        }
        const double f = sparse.info().objective;
        const double df = std::abs(dense.info().objective - f) / std::max(1.0, std::abs(f));
        const double ju = sparse.solution().jerk.cwiseAbs().maxCoeff();
        const double dj = (dense.solution().jerk - sparse.solution().jerk).cwiseAbs().maxCoeff() /
                          std::max(1.0, ju);
        EXPECT_LE(df, 1e-9) << what;
        EXPECT_LE(dj, 1e-6) << what << " |jerk| " << ju;
        worst_objective = std::max(worst_objective, df);
        worst_jerk = std::max(worst_jerk, dj);
        ++compared;
      }
    }
  }
  std::printf("dense vs sparse over %d QPs: objective %.2g, jerk %.2g (relative); "
              "%d not solved by the sparse solver\n",
              compared, worst_objective, worst_jerk, sparse_failed);
  EXPECT_GT(compared, 150);
}

TEST(DenseSolver, UnconstrainedEqualsNewtonStep) {
  DenseSolver solver(60);
  for (int n : {1, 3, 20, 60}) {
    for (int variant = 0; variant < 2; ++variant) {
      RandomProblemOptions o;
      o.samples = n;
      o.push = 0.3;
      Problem p = random_problem(500 + n, o);
      for (auto& q : p.preview) {
        if (variant == 0) {
          q.zmp_min = Vector2::Constant(-kInf);
          q.zmp_max = Vector2::Constant(kInf);
        } else {  // finite, but far away
          q.zmp_min.array() -= 100.0;
          q.zmp_max.array() += 100.0;
        }
      }
      ASSERT_EQ(solver.solve(p), SolveStatus::solved);
      EXPECT_EQ(solver.info().active_set_size, 0);
      EXPECT_EQ(solver.info().iterations, 0);
      const Eigen::VectorXd newton = Eigen::MatrixXd(solver.hessian()).llt().solve(
          -Eigen::VectorXd(solver.gradient()));
      const Solution& s = solver.solution();
      Eigen::VectorXd u(2 * n);
      u << s.jerk.row(0).transpose(), s.jerk.row(1).transpose();
      EXPECT_LE((u - newton).cwiseAbs().maxCoeff(),
                1e-10 * std::max(1.0, newton.cwiseAbs().maxCoeff()))
          << "N=" << n << " variant " << variant;
      EXPECT_LE(compute_kkt_residuals(p, s).max_relative(), 1e-9);
    }
  }
}

TEST(DenseSolver, ReuseAcrossSizesMatchesFreshSolver) {
  DenseSolver reused(80);
  RandomProblemOptions o;
  o.outside = 0.3;
  for (int n : {80, 10, 45, 1, 80}) {
    o.samples = n;
    const Problem p = random_problem(900 + n, o);
    DenseSolver fresh(n);
    ASSERT_EQ(reused.solve(p), SolveStatus::solved);
    ASSERT_EQ(fresh.solve(p), SolveStatus::solved);
    EXPECT_EQ(reused.solution().jerk, fresh.solution().jerk) << "N=" << n;
    EXPECT_EQ(reused.solution().bound_multiplier, fresh.solution().bound_multiplier);
    EXPECT_EQ(reused.info().iterations, fresh.info().iterations);
  }
}

TEST(DenseSolver, TimesEachPhase) {
  DenseSolver solver(75);
  RandomProblemOptions o;
  o.outside = 0.3;
  const Problem p = random_problem(3, o);
  ASSERT_EQ(solver.solve(p), SolveStatus::solved);
  const DenseInfo& d = solver.dense_info();
  EXPECT_GT(d.form_time_us, 0.0);
  EXPECT_GT(d.qp_time_us, 0.0);
  EXPECT_GT(d.recover_time_us, 0.0);
  EXPECT_GE(solver.info().solve_time_us, d.form_time_us + d.qp_time_us + d.recover_time_us - 1e-6);
}

TEST(DenseSolver, IterationLimitIsAStatus) {
  DenseSettings settings;
  settings.max_iterations = 2;
  DenseSolver solver(50, settings);
  RandomProblemOptions o;
  o.samples = 50;
  o.outside = 0.5;
  const Problem p = random_problem(11, o);
  DenseSolver reference(50);
  ASSERT_EQ(reference.solve(p), SolveStatus::solved);
  ASSERT_GT(reference.info().iterations, 2);  // else the limit would not bite
  EXPECT_EQ(solver.solve(p), SolveStatus::iteration_limit);
  EXPECT_EQ(solver.info().iterations, 2);
  EXPECT_TRUE(solver.solution().jerk.allFinite());
  EXPECT_TRUE(solver.solution().dynamics_multiplier.allFinite());
  EXPECT_TRUE(std::isfinite(solver.info().objective));
}

TEST(DenseSolver, BadInputIsReportedNotThrown) {
  DenseSolver solver(10);
  RandomProblemOptions o;
  o.samples = 11;
  EXPECT_EQ(solver.solve(random_problem(1, o)), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview.size = 11"), std::string::npos)
      << solver.info().message;
  o.samples = 5;
  Problem p = random_problem(1, o);
  p.preview[3].T = std::nan("");
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);
  EXPECT_NE(std::string(solver.info().message).find("preview[3].T"), std::string::npos)
      << solver.info().message;
  p.preview.clear();
  EXPECT_EQ(solver.solve(p), SolveStatus::invalid_problem);
  EXPECT_EQ(solver.info().status, SolveStatus::invalid_problem);

  EXPECT_THROW(DenseSolver(0), std::invalid_argument);
  DenseSettings s;
  s.max_iterations = 0;
  EXPECT_THROW(DenseSolver(5, s), std::invalid_argument);
  s = {};
  s.feasibility_tolerance = -1.0;
  EXPECT_THROW(DenseSolver(5, s), std::invalid_argument);
}

TEST(DenseSolver, SolveAllocatesNothing) {
#if ZMPC_COUNTING_MALLOC
  DenseSolver solver(75);
  RandomProblemOptions o;
  o.samples = 75;
  o.outside = 0.3;
  o.push = 0.3;
  const Problem first = random_problem(1, o), second = random_problem(2, o);
  ASSERT_EQ(solver.solve(first), SolveStatus::solved);  // sizes the Solution for N = 75
  test::start_counting_malloc();
  const SolveStatus status = solver.solve(second);
  const long allocations = test::stop_counting_malloc();
  ASSERT_EQ(status, SolveStatus::solved);
  ASSERT_GT(solver.info().active_set_size, 0);
  EXPECT_EQ(allocations, 0);
  // The counter works: a direct malloc is seen (volatile: the call is not elided).
  test::start_counting_malloc();
  void* volatile block = std::malloc(64);
  const long seen = test::stop_counting_malloc();
  std::free(block);
  EXPECT_EQ(seen, 1);
#else
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#endif
}

// ---- the Goldfarb-Idnani solver on generic dense QPs ----

struct GenericQp {
  Eigen::MatrixXd H, C;
  Eigen::VectorXd g, lower, upper;
};

// A random feasible QP: H = M M^T + I, rows of several kinds (two-sided, one-sided,
// equality, free, duplicated with other bounds, negated copies), feasible at x0.
GenericQp random_qp(std::mt19937_64& rng, int n, int m) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 6);
  GenericQp q;
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  q.H = M * M.transpose() + Eigen::MatrixXd::Identity(n, n);
  q.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 10.0 * normal(rng); });
  q.C = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return normal(rng); });
  q.lower.resize(m);
  q.upper.resize(m);
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.1 * normal(rng); });
  for (int i = 0; i < m; ++i) {
    const int kd = i > 0 ? kind(rng) : 0;
    if (kd == 5) q.C.row(i) = q.C.row(i - 1);   // duplicate (bounds differ below)
    if (kd == 6) q.C.row(i) = -q.C.row(i - 1);  // negated copy
    const double v = q.C.row(i).dot(x0);
    const double a = std::abs(normal(rng)), b = std::abs(normal(rng));
    switch (kd) {
      case 1: q.lower(i) = v - a, q.upper(i) = kInf; break;
      case 2: q.lower(i) = -kInf, q.upper(i) = v + b; break;
      case 3: q.lower(i) = q.upper(i) = v; break;
      case 4: q.lower(i) = -kInf, q.upper(i) = kInf; break;
      default: q.lower(i) = v - a, q.upper(i) = v + b; break;
    }
  }
  return q;
}

TEST(GoldfarbIdnani, KktOnRandomGenericQps) {
  std::mt19937_64 rng(123);
  GoldfarbIdnani gi(40, 80);
  int with_active = 0, total = 0;
  for (int n : {1, 2, 5, 12, 25, 40}) {
    for (int m : {0, 1, n / 2, n, 2 * n}) {
      for (int rep = 0; rep < 5; ++rep) {
        const GenericQp q = random_qp(rng, n, m);
        const std::string what = "n=" + std::to_string(n) + " m=" + std::to_string(m);
        ASSERT_EQ(gi.solve(q.H, q.g, q.C, q.lower, q.upper), GoldfarbIdnani::Status::optimal)
            << what << ": " << gi.message();
        const Eigen::VectorXd x = gi.x(), nu = gi.row_multipliers();
        const Eigen::VectorXd grad = q.H * x + q.g;
        const Eigen::VectorXd st = grad - q.C.transpose() * nu;
        const double scale = std::max(
            {1.0, grad.cwiseAbs().maxCoeff(), (q.C.transpose() * nu).cwiseAbs().maxCoeff()});
        EXPECT_LE(st.cwiseAbs().maxCoeff(), 1e-10 * scale) << what;
        const Eigen::VectorXd cx = q.C * x;
        for (int i = 0; i < m; ++i) {
          EXPECT_GE(cx(i), q.lower(i) - 1e-10 * std::max(1.0, std::abs(q.lower(i)))) << what;
          EXPECT_LE(cx(i), q.upper(i) + 1e-10 * std::max(1.0, std::abs(q.upper(i)))) << what;
          const GoldfarbIdnani::Side side = gi.side(i);
          if (side == GoldfarbIdnani::Side::none) {
            EXPECT_EQ(nu(i), 0.0) << what;
          }
          if (side == GoldfarbIdnani::Side::lower) {
            EXPECT_GE(nu(i), 0.0) << what;
            EXPECT_NEAR(cx(i), q.lower(i), 1e-10 * std::max(1.0, std::abs(q.lower(i)))) << what;
          }
          if (side == GoldfarbIdnani::Side::upper) {
            EXPECT_LE(nu(i), 0.0) << what;
            EXPECT_NEAR(cx(i), q.upper(i), 1e-10 * std::max(1.0, std::abs(q.upper(i)))) << what;
          }
        }
        with_active += gi.active_count() > 0;
        ++total;
      }
    }
  }
  EXPECT_GT(with_active, total / 2);
}

TEST(GoldfarbIdnani, DropsConstraintsOnTheWay) {
  // Some QP of the batch must need a drop (a multiplier that reaches zero), or the drop
  // update (eq. D.15) would go untested.
  std::mt19937_64 rng(5);
  GoldfarbIdnani gi(30, 60);
  int drops = 0;
  for (int rep = 0; rep < 40; ++rep) {
    const GenericQp q = random_qp(rng, 30, 60);
    ASSERT_EQ(gi.solve(q.H, q.g, q.C, q.lower, q.upper), GoldfarbIdnani::Status::optimal);
    drops += gi.dropped();
    const Eigen::VectorXd st = q.H * gi.x() + q.g - q.C.transpose() * gi.row_multipliers();
    EXPECT_LE(st.cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, q.g.cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(drops, 0);
}

TEST(GoldfarbIdnani, ReportsInfeasibleAndFailures) {
  GoldfarbIdnani gi(3, 4);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(3);
  // x0 >= 1 and x0 <= 0 as two rows: infeasible.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 3);
  C(0, 0) = C(1, 0) = 1.0;
  Eigen::VectorXd lo(2), up(2);
  lo << 1.0, -kInf;
  up << kInf, 0.0;
  EXPECT_EQ(gi.solve(H, g, C, lo, up), GoldfarbIdnani::Status::infeasible);
  // lower > upper on one row.
  lo << 1.0, -kInf;
  up << 0.0, kInf;
  EXPECT_EQ(gi.solve(H, g, C, lo, up), GoldfarbIdnani::Status::infeasible);
  // Not positive definite.
  Eigen::MatrixXd Hbad = H;
  Hbad(2, 2) = -1.0;
  lo << -1.0, -1.0;
  up << 1.0, 1.0;
  EXPECT_EQ(gi.solve(Hbad, g, C, lo, up), GoldfarbIdnani::Status::numerical_failure);
  // Too large for the capacity.
  const Eigen::MatrixXd H4 = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_EQ(gi.solve(H4, Eigen::VectorXd::Zero(4), Eigen::MatrixXd::Zero(0, 4),
                     Eigen::VectorXd(0), Eigen::VectorXd(0)),
            GoldfarbIdnani::Status::numerical_failure);
  // NaN in the gradient.
  Eigen::VectorXd gnan = g;
  gnan(1) = std::nan("");
  EXPECT_EQ(gi.solve(H, gnan, C, lo, up), GoldfarbIdnani::Status::numerical_failure);
  // A correct one still works after failures: min |x - (2,0,0)|^2/2 with x0 <= 1.
  Eigen::VectorXd g2(3);
  g2 << -2.0, 0.0, 0.0;
  lo << -kInf, -kInf;
  up << 1.0, kInf;
  ASSERT_EQ(gi.solve(H, g2, C, lo, up), GoldfarbIdnani::Status::optimal);
  EXPECT_NEAR(gi.x()(0), 1.0, 1e-15);
  EXPECT_NEAR(gi.row_multipliers()(0), -1.0, 1e-15);  // upper side: negative
  EXPECT_EQ(gi.side(0), GoldfarbIdnani::Side::upper);
}

}  // namespace
}  // namespace zmpc
