// The KKT residuals measure what they claim, on solutions built by hand.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <string>
#include <vector>

#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/solvers/active_set.hpp"

namespace zmpc {
namespace {

Solution simulate(const Problem& p, const Eigen::Matrix2Xd& jerk) {
  Solution s;
  s.resize(p.size());
  s.jerk = jerk;
  Vector6 x = p.initial.stacked();
  for (int k = 1; k <= p.size(); ++k) {
    const SampleDynamics d = p.dynamics(k - 1);
    x = d.A6() * x + d.B6() * jerk.col(k - 1);
    s.state.col(k - 1) = x;
  }
  return s;
}


// The residuals of eq. (2.4)-(2.5) written with the 6x6 matrices of eq. (1.4), as a
// reference for the scalar code of compute_kkt_residuals: each figure, and its scale, the
// magnitude of the summed terms (|A| |x|, |A|^T |lambda|, ...).
KktResiduals reference_residuals(const Problem& p, const Solution& s) {
  KktResiduals r;
  const Weights& w = p.weights;
  const Vector6 q_diag = (Vector6() << w.zmp, w.velocity, w.acceleration, w.zmp, w.velocity,
                          w.acceleration).finished();
  const int n = p.size();
  for (int k = 1; k <= n; ++k) {
    const PreviewSample& q = p.preview[k - 1];
    const SampleDynamics in = p.dynamics(k - 1);
    const Vector6 x_prev = k == 1 ? p.initial.stacked() : Vector6(s.state.col(k - 2));
    const Vector6 x = s.state.col(k - 1), lambda = s.dynamics_multiplier.col(k - 1);
    const Vector2 u = s.jerk.col(k - 1);
    const Vector6 d = in.A6() * x_prev + in.B6() * u - x;
    const Vector6 d_scale = in.A6().cwiseAbs() * x_prev.cwiseAbs() + in.B6().cwiseAbs() * u.cwiseAbs();
    r.dynamics = std::max(r.dynamics, d.cwiseAbs().maxCoeff());
    r.dynamics_relative = std::max(
        r.dynamics_relative, d.cwiseAbs().maxCoeff() /
                                 std::max({1.0, d_scale.maxCoeff(), x.cwiseAbs().maxCoeff()}));
    const Vector2 shift = p.support_shift(k, s.footstep_shift);
    const Eigen::Rotation2Dd rot(q.theta);
    Matrix62 rbar = Matrix62::Zero();  // Rbar_k: R(theta_k) on the ZMP components
    rbar(0, 0) = rot.matrix()(0, 0), rbar(0, 1) = rot.matrix()(0, 1);
    rbar(3, 0) = rot.matrix()(1, 0), rbar(3, 1) = rot.matrix()(1, 1);
    Vector6 grad = q_diag.cwiseProduct(x);
    grad(0) -= w.zmp * (q.zmp_ref.x() + shift.x());
    grad(3) -= w.zmp * (q.zmp_ref.y() + shift.y());
    Vector6 coupling = Vector6::Zero(), coupling_scale = Vector6::Zero();
    if (k < n) {
      const Matrix6 a = p.dynamics(k).A6();
      coupling = a.transpose() * s.dynamics_multiplier.col(k);
      coupling_scale = a.cwiseAbs().transpose() * s.dynamics_multiplier.col(k).cwiseAbs();
    }
    const Vector2 mu = s.bound_multiplier.col(k - 1);
    const Vector6 st = grad - lambda + coupling - rbar * mu;
    // Q x_k and q_k = -w_zmp (zref_k + shift_k) are terms of their own (not their sum).
    const Vector2 moved_ref = w.zmp * (q.zmp_ref + shift);
    const double st_scale = std::max({1.0, q_diag.cwiseProduct(x).cwiseAbs().maxCoeff(),
                                      moved_ref.cwiseAbs().maxCoeff(),
                                      lambda.cwiseAbs().maxCoeff(),
                                      coupling_scale.maxCoeff(), mu.cwiseAbs().maxCoeff()});
    r.stationarity = std::max(r.stationarity, st.cwiseAbs().maxCoeff());
    r.stationarity_relative =
        std::max(r.stationarity_relative, st.cwiseAbs().maxCoeff() / st_scale);
    const Vector2 su = w.jerk * u + in.B6().transpose() * lambda;
    const Vector2 su_scale = in.B6().cwiseAbs().transpose() * lambda.cwiseAbs();
    r.stationarity = std::max(r.stationarity, su.cwiseAbs().maxCoeff());
    r.stationarity_relative = std::max(
        r.stationarity_relative,
        su.cwiseAbs().maxCoeff() / std::max({1.0, (w.jerk * u).cwiseAbs().maxCoeff(),
                                             su_scale.maxCoeff()}));
    const Vector2 local = rot.inverse() * (s.zmp(k) - shift);
    for (int a = 0; a < 2; ++a) {
      r.bound_violation =
          std::max({r.bound_violation, q.zmp_min(a) - local(a), local(a) - q.zmp_max(a)});
      const double gap = mu(a) > 0.0   ? std::abs(local(a) - q.zmp_min(a))
                         : mu(a) < 0.0 ? std::abs(q.zmp_max(a) - local(a))
                                       : 0.0;
      r.complementarity = std::max(r.complementarity, std::abs(mu(a)) * gap);
      r.complementarity_relative = std::max(r.complementarity_relative,
                                            std::abs(mu(a)) * gap / std::max(1.0, std::abs(mu(a))));
    }
  }
  return r;
}

// A solution near the dynamics with multipliers of every sign and a few ZMPs on their bounds.
Solution random_solution(const Problem& p, unsigned seed) {
  std::srand(seed);
  Solution s = simulate(p, 10.0 * Eigen::Matrix2Xd::Random(2, p.size()));
  s.state += 1e-6 * Eigen::Matrix<double, 6, Eigen::Dynamic>::Random(6, p.size());
  s.dynamics_multiplier = 100.0 * Eigen::Matrix<double, 6, Eigen::Dynamic>::Random(6, p.size());
  s.bound_multiplier = Eigen::Matrix2Xd::Random(2, p.size());
  for (int k = 1; k <= p.size(); k += 3) s.bound_multiplier.col(k - 1).setZero();
  return s;
}

void expect_same(const KktResiduals& a, const KktResiduals& b) {
  auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(y)); };
  EXPECT_TRUE(near(a.dynamics, b.dynamics)) << a.dynamics << " vs " << b.dynamics;
  EXPECT_TRUE(near(a.dynamics_relative, b.dynamics_relative))
      << a.dynamics_relative << " vs " << b.dynamics_relative;
  EXPECT_TRUE(near(a.stationarity, b.stationarity)) << a.stationarity << " vs " << b.stationarity;
  EXPECT_TRUE(near(a.stationarity_relative, b.stationarity_relative))
      << a.stationarity_relative << " vs " << b.stationarity_relative;
  EXPECT_TRUE(near(a.bound_violation, b.bound_violation))
      << a.bound_violation << " vs " << b.bound_violation;
  EXPECT_TRUE(near(a.complementarity, b.complementarity))
      << a.complementarity << " vs " << b.complementarity;
  EXPECT_TRUE(near(a.complementarity_relative, b.complementarity_relative))
      << a.complementarity_relative << " vs " << b.complementarity_relative;
}

TEST(Kkt, DynamicsResidualMeasuresTheDefect) {
  const Problem p = test::random_problem(5, {});
  Solution s = simulate(p, Eigen::Matrix2Xd::Random(2, p.size()));
  EXPECT_LT(compute_kkt_residuals(p, s).dynamics, 1e-12);
  s.state(4, 10) += 1e-3;
  EXPECT_NEAR(compute_kkt_residuals(p, s).dynamics, 1e-3, 1e-12);
}

TEST(Kkt, BoundViolationAndComplementarity) {
  Problem p = test::random_problem(6, {});
  Solution s = simulate(p, Eigen::Matrix2Xd::Zero(2, p.size()));
  // Widen every rectangle around the simulated path, then move one bound inside by 0.01.
  for (int k = 1; k <= p.size(); ++k) {
    auto& q = p.preview[k - 1];
    const Vector2 local = Eigen::Rotation2Dd(q.theta).inverse() * s.zmp(k);
    q.zmp_min = local - Vector2::Constant(0.5);
    q.zmp_max = local + Vector2::Constant(0.5);
  }
  EXPECT_EQ(compute_kkt_residuals(p, s).bound_violation, 0.0);
  p.preview[3].zmp_max.y() -= 0.51;
  EXPECT_NEAR(compute_kkt_residuals(p, s).bound_violation, 0.01, 1e-12);
  p.preview[3].zmp_max.y() += 0.51;
  s.bound_multiplier(0, 7) = 2.0;  // claims the lower bound, 0.5 away
  EXPECT_NEAR(compute_kkt_residuals(p, s).complementarity, 1.0, 1e-12);
}

TEST(Kkt, StationarityOfTheUnconstrainedOptimum) {
  // With zero multipliers, stationarity in u reduces to w_jerk u = 0: only u = 0 passes,
  // and then lambda is forced by the states; a random u must fail.
  const Problem p = test::random_problem(7, {});
  Solution s = simulate(p, Eigen::Matrix2Xd::Random(2, p.size()));
  EXPECT_GT(compute_kkt_residuals(p, s).stationarity, 1e-3);
}

TEST(Kkt, ObjectiveMatchesItsDefinition) {
  const Problem p = test::random_problem(8, {});
  const Solution s = simulate(p, Eigen::Matrix2Xd::Random(2, p.size()));
  double f = 0.0;
  const Weights& w = p.weights;
  for (int k = 1; k <= p.size(); ++k) {
    f += w.jerk / 2 * s.jerk.col(k - 1).squaredNorm();
    f += w.zmp / 2 * (s.zmp(k) - p.preview[k - 1].zmp_ref).squaredNorm();
    f += w.velocity / 2 * s.velocity(k).squaredNorm() + w.acceleration / 2 * s.acceleration(k).squaredNorm();
  }
  EXPECT_NEAR(objective(p, s), f, 1e-12 * f);
}


// Every figure, absolute and relative, equals the matrix form of eq. (2.4)-(2.5) on random
// problems and solutions (the residuals differ by sample, so every figure's maximum and
// its scale are exercised).
TEST(Kkt, EveryFigureMatchesTheMatrixForm) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 1 + static_cast<int>(seed * 7 % 60);
    o.outside = 0.3;
    const Problem p = test::random_problem(100 + seed, o);
    const Solution s = random_solution(p, seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", N = " + std::to_string(p.size()));
    expect_same(compute_kkt_residuals(p, s), reference_residuals(p, s));
  }
}

// Walking-like problems: T, h and theta held over runs of samples (compute_kkt_residuals then
// reuses the dynamics coefficients and R(theta) of the previous sample), the runs of each
// changing at random places, sometimes by as little as 1e-6. Around every change the solution
// is made 1e3 times worse, so that the samples computed just after a change (fresh values, or
// a stale one if the reuse were wrong) set every figure; each must equal the matrix form.
TEST(Kkt, RepeatedSampleDataMatchesTheMatrixForm) {
  int changes = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 20 + static_cast<int>(seed * 13 % 100);
    o.outside = 0.3;
    Problem p = test::random_problem(300 + seed, o);
    std::srand(seed);
    // A run ends with probability 1/5; the next value is then the random one or, half of
    // the time, the last one changed by 1e-6 to 1e-4 (relative for T and h, in rad for theta).
    auto next = [](double before, double random, bool relative) {
      if (std::rand() % 5 != 0) return before;
      if (std::rand() % 2 == 0) return random;
      const double delta = 1e-6 * (1 + std::rand() % 100);
      return relative ? before * (1.0 + delta) : before + delta;
    };
    std::vector<int> changed;  // samples k whose T, h or theta differ from sample k-1's
    for (int k = 2; k <= p.size(); ++k) {
      PreviewSample& q = p.preview[k - 1];
      const PreviewSample& before = p.preview[k - 2];
      q.T = next(before.T, q.T, true);
      q.h = next(before.h, q.h, true);
      q.theta = next(before.theta, q.theta, false);
      if (q.T != before.T || q.h != before.h || q.theta != before.theta) changed.push_back(k);
    }
    ASSERT_TRUE(check_problem(p).ok);
    changes += static_cast<int>(changed.size());
    const Solution base = random_solution(p, seed);
    for (int k : changed) {
      // x_{k-1}, x_k, lambda_k and mu_k large: the figures of samples k-1 (A_{k-1}^T lambda_k),
      // k (A_{k-1} x_{k-1}, B_{k-1}^T lambda_k, R(theta_k)) and k+1 dominate.
      Solution s = base;
      s.state.col(k - 2) += 1e3 * Vector6::Random();
      s.state.col(k - 1) += 1e3 * Vector6::Random();
      s.dynamics_multiplier.col(k - 1) *= 1e3;
      s.bound_multiplier.col(k - 1) = 1e3 * Vector2::Random();
      SCOPED_TRACE("seed " + std::to_string(seed) + ", change at sample " + std::to_string(k));
      expect_same(compute_kkt_residuals(p, s), reference_residuals(p, s));
    }
  }
  EXPECT_GT(changes, 300);  // the runs did change, at many places
}

// The footstep rows of eq. (7.3), written as a plain O(N m) loop (footstep outer, samples
// inner, rotation matrices), as a reference for the one pass of compute_kkt_residuals: the
// stationarity in s_i and its scale (the magnitudes of its terms), the bounds on s_i and
// their complementarity with nu_i, folded into r (the sample rows' figures).
void add_reference_footstep_rows(const Problem& p, const Solution& s, KktResiduals& r) {
  const double w_zmp = p.weights.zmp;
  for (int i = 0; i < p.footstep_count(); ++i) {
    const FootstepVariable& f = p.footsteps[i];
    const Eigen::Matrix2d r_i = Eigen::Rotation2Dd(f.theta).matrix();
    Vector2 sum = Vector2::Zero();
    double terms = 0.0;
    for (int k = 1; k <= p.size(); ++k) {
      const PreviewSample& q = p.preview[k - 1];
      for (const FootstepShare& share : q.footsteps) {
        if (share.index != i) continue;
        const Vector2 e = s.zmp(k) - q.zmp_ref - p.support_shift(k, s.footstep_shift);
        const Vector2 mu = s.bound_multiplier.col(k - 1);
        const Eigen::Matrix2d r_k = Eigen::Rotation2Dd(q.theta).matrix();
        sum += share.share * r_i.transpose() * (r_k * mu - w_zmp * e);
        // w_zmp e_k and, apart, the terms it is the difference of (w_zmp z_k, the moved
        // reference).
        const Vector2 moved = w_zmp * (q.zmp_ref + p.support_shift(k, s.footstep_shift));
        const double e_terms = std::max({(w_zmp * e).cwiseAbs().maxCoeff(),
                                         (w_zmp * s.zmp(k)).cwiseAbs().maxCoeff(),
                                         moved.cwiseAbs().maxCoeff()});
        terms = std::max({terms, share.share * e_terms, share.share * mu.cwiseAbs().maxCoeff()});
      }
    }
    const Vector2 si = s.footstep_shift.col(i), nu = s.footstep_multiplier.col(i);
    const Vector2 g = f.weight * si + sum - nu;
    const double scale =
        std::max({1.0, f.weight * si.cwiseAbs().maxCoeff(), terms, nu.cwiseAbs().maxCoeff()});
    r.stationarity = std::max(r.stationarity, g.cwiseAbs().maxCoeff());
    r.stationarity_relative = std::max(r.stationarity_relative, g.cwiseAbs().maxCoeff() / scale);
    for (int a = 0; a < 2; ++a) {
      r.bound_violation =
          std::max({r.bound_violation, f.shift_min(a) - si(a), si(a) - f.shift_max(a)});
      const double gap = nu(a) > 0.0   ? std::abs(si(a) - f.shift_min(a))
                         : nu(a) < 0.0 ? std::abs(f.shift_max(a) - si(a))
                                       : 0.0;
      const double m = std::abs(nu(a));
      r.complementarity = std::max(r.complementarity, m * gap);
      r.complementarity_relative =
          std::max(r.complementarity_relative, m * gap / std::max(1.0, m));
    }
  }
}

double uniform(double lo, double hi) { return lo + (hi - lo) * std::rand() / RAND_MAX; }

// A walking-like problem with m footstep variables: runs of samples in single support on
// footstep i (share 1, or a share in (0, 1) alone after the fixed support), double supports
// naming two footsteps with shares (1 - t, t) in either slot order, samples with none; the
// samples' theta held over runs, the footsteps' theta sometimes equal to another's.
Problem random_footstep_problem(unsigned seed, int m) {
  test::RandomProblemOptions o;
  o.samples = 1 + static_cast<int>(seed * 37 % 110);
  o.outside = 0.3;
  Problem p = test::random_problem(900 + seed, o);
  std::srand(seed);
  p.footsteps.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    FootstepVariable& f = p.footsteps[i];
    f.theta = i > 0 && std::rand() % 3 == 0 ? p.footsteps[i - 1].theta : uniform(-3.0, 3.0);
    f.weight = std::pow(10.0, uniform(1.0, 6.0));
    f.shift_min = Vector2(-uniform(0.0, 0.3), std::rand() % 5 == 0 ? -INFINITY : -0.05);
    f.shift_max = Vector2(uniform(0.0, 0.3), std::rand() % 5 == 0 ? INFINITY : 0.05);
  }
  for (int k = 1; k <= p.size(); ++k) {
    PreviewSample& q = p.preview[k - 1];
    if (k > 1 && std::rand() % 4 != 0) q.theta = p.preview[k - 2].theta;  // runs of theta
    q.footsteps = {};
    const int kind = std::rand() % 6, a = std::rand() % m;
    if (kind == 0) continue;  // fixed support
    const double t = uniform(0.01, 0.99);
    if (kind <= 2) q.footsteps[0] = {a, 1.0};
    if (kind == 3) q.footsteps[std::rand() % 2] = {a, t};  // a share alone, either slot
    if (kind >= 4 && m == 1) q.footsteps[1] = {a, 1.0};
    if (kind >= 4 && m > 1) {  // double support between a and another footstep
      const int b = (a + 1 + std::rand() % (m - 1)) % m;
      q.footsteps[0] = {a, 1.0 - t}, q.footsteps[1] = {b, t};
      if (kind == 5) std::swap(q.footsteps[0], q.footsteps[1]);
    }
  }
  return p;
}

// Every figure with footstep variables equals the references: the sample rows in the matrix
// form with the shifted references and rectangles, the footstep rows as the O(N m) loop of
// eq. (7.3), on 1..kMaxFootstepVariables footsteps. For each footstep in turn, its shift,
// its nu and the bound multipliers of the samples it governs are made large, so that its
// rows (the sum over its samples, its scale, its bounds) set the figures.
TEST(Kkt, FootstepRowsMatchTheReference) {
  // How often the footstep rows set each figure (else a wrong footstep row could hide).
  int stationarity = 0, stationarity_relative = 0, bound_violation = 0, complementarity = 0;
  for (unsigned seed = 1; seed <= 48; ++seed) {
    const int m = 1 + static_cast<int>(seed - 1) % kMaxFootstepVariables;
    const Problem p = random_footstep_problem(seed, m);
    ASSERT_TRUE(check_problem(p).ok) << check_problem(p).message;
    Solution base = random_solution(p, seed);
    base.footstep_shift = 0.1 * Eigen::Matrix2Xd::Random(2, m);
    base.footstep_multiplier = 10.0 * Eigen::Matrix2Xd::Random(2, m);
    for (int i = 0; i < m; i += 2) base.footstep_multiplier.col(i).setZero();
    for (int i = -1; i < m; ++i) {
      Solution s = base;
      if (i >= 0) {
        s.footstep_shift.col(i) *= 50.0;  // beyond its bounds, mostly
        s.footstep_multiplier.col(i) *= 1e4;
        for (int k = 1; k <= p.size(); ++k)
          for (const FootstepShare& f : p.preview[k - 1].footsteps)
            if (f.index == i) s.bound_multiplier.col(k - 1) = 1e3 * Vector2::Random();
      }
      for (int j = 0; j < m; ++j) {  // no claim on an infinite bound (its gap is infinite)
        double& nu = s.footstep_multiplier(1, j);
        const bool no_min = p.footsteps[j].shift_min.y() == -INFINITY;
        const bool no_max = p.footsteps[j].shift_max.y() == INFINITY;
        if (no_min) nu = -std::abs(nu);
        if (no_max) nu = no_min ? 0.0 : std::abs(nu);
      }
      KktResiduals without = reference_residuals(p, s), expected = without;
      add_reference_footstep_rows(p, s, expected);
      stationarity += expected.stationarity > without.stationarity;
      stationarity_relative += expected.stationarity_relative > without.stationarity_relative;
      bound_violation += expected.bound_violation > without.bound_violation;
      complementarity += expected.complementarity_relative > without.complementarity_relative;
      SCOPED_TRACE("seed " + std::to_string(seed) + ", m = " + std::to_string(m) +
                   ", footstep " + std::to_string(i) + " made large");
      expect_same(compute_kkt_residuals(p, s), expected);
    }
  }
  // Of 456 cases (48 problems, each with every footstep made large in turn, and none):
  EXPECT_GT(stationarity, 400);
  EXPECT_GT(stationarity_relative, 300);
  EXPECT_GT(bound_violation, 120);
  EXPECT_GT(complementarity, 80);
}

// The objective with footstep variables, eq. (2.1) with the moved references and the
// penalties (mu_i/2)|s_i|^2 of eq. (7.1).
TEST(Kkt, ObjectiveWithFootstepsMatchesItsDefinition) {
  for (unsigned seed = 1; seed <= 32; ++seed) {
    const int m = 1 + static_cast<int>(seed - 1) % kMaxFootstepVariables;
    const Problem p = random_footstep_problem(200 + seed, m);
    Solution s = simulate(p, Eigen::Matrix2Xd::Random(2, p.size()));
    s.footstep_shift = Eigen::Matrix2Xd::Random(2, m);
    s.footstep_multiplier.setZero(2, m);
    const Weights& w = p.weights;
    double f = 0.0;
    for (int k = 1; k <= p.size(); ++k) {
      const Vector2 e = s.zmp(k) - p.preview[k - 1].zmp_ref - p.support_shift(k, s.footstep_shift);
      f += w.jerk / 2 * s.jerk.col(k - 1).squaredNorm() + w.zmp / 2 * e.squaredNorm();
      f += w.velocity / 2 * s.velocity(k).squaredNorm() +
           w.acceleration / 2 * s.acceleration(k).squaredNorm();
    }
    for (int i = 0; i < m; ++i)
      f += p.footsteps[i].weight / 2 * s.footstep_shift.col(i).squaredNorm();
    EXPECT_NEAR(objective(p, s), f, 1e-12 * f) << "seed " << seed << ", m = " << m;
  }
}

// The residuals and the objective in one pass are the bits of the two calls: the residuals
// of the given weights, the objective of the problem's own (a solver checks the regularised
// problem it solved, and reports the objective of the one posed), with and without footstep
// variables.
TEST(Kkt, ResidualsWithTheObjectiveAreTheBitsOfTheTwoCalls) {
  const auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  for (unsigned seed = 1; seed <= 24; ++seed) {
    const int m = static_cast<int>(seed % 4);  // 0: no footstep variables
    test::RandomProblemOptions o;
    o.samples = 1 + static_cast<int>(seed * 7 % 60);
    o.outside = 0.3;
    const Problem p = m == 0 ? test::random_problem(300 + seed, o)
                             : random_footstep_problem(300 + seed, m);
    Solution s = random_solution(p, seed);
    if (m > 0) {
      s.footstep_shift = 0.1 * Eigen::Matrix2Xd::Random(2, m);
      s.footstep_multiplier = Eigen::Matrix2Xd::Random(2, m);
    }
    Weights w = p.weights;
    w.acceleration = seed % 2 == 0 ? w.acceleration : 1e-3 * w.zmp;  // other weights
    double f = -1.0;
    const KktResiduals fused = compute_kkt_residuals(p, s, w, f);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", m = " + std::to_string(m));
    const KktResiduals alone = compute_kkt_residuals(p, s, w);
    const double KktResiduals::*figures[] = {
        &KktResiduals::stationarity, &KktResiduals::dynamics, &KktResiduals::bound_violation,
        &KktResiduals::complementarity, &KktResiduals::stationarity_relative,
        &KktResiduals::dynamics_relative, &KktResiduals::complementarity_relative};
    for (const auto figure : figures) EXPECT_EQ(bits(fused.*figure), bits(alone.*figure));
    EXPECT_EQ(bits(f), bits(objective(p, s))) << f << " against " << objective(p, s);
  }
  // A solution of other sizes: infinite residuals and, as objective(), NaN.
  const Problem p = test::random_problem(9, {});
  test::RandomProblemOptions shorter;
  shorter.samples = p.size() - 1;
  const Solution other = random_solution(test::random_problem(10, shorter), 1);
  ASSERT_NE(other.size(), p.size());
  double f = 0.0;
  EXPECT_EQ(compute_kkt_residuals(p, other, p.weights, f).dynamics, INFINITY);
  EXPECT_TRUE(std::isnan(f));
}

// A NaN or an infinity anywhere in a solution gives infinite residuals, never small ones.
TEST(Kkt, NonFiniteSolutionsGiveInfiniteResiduals) {
  const Problem p = test::random_problem(9, {});
  const Solution good = random_solution(p, 3);
  ASSERT_TRUE(std::isfinite(compute_kkt_residuals(p, good).max_relative()));
  const double bad_values[] = {std::nan(""), INFINITY, -INFINITY};
  for (double bad : bad_values) {
    for (int field = 0; field < 4; ++field) {
      for (int k : {0, p.size() / 2, p.size() - 1}) {
        Solution s = good;
        if (field == 0) s.state(k % 6, k) = bad;
        if (field == 1) s.jerk(k % 2, k) = bad;
        if (field == 2) s.dynamics_multiplier(k % 6, k) = bad;
        if (field == 3) s.bound_multiplier(k % 2, k) = bad;
        const KktResiduals r = compute_kkt_residuals(p, s);
        EXPECT_EQ(r.max_relative(), INFINITY) << "field " << field << " sample " << k << " " << bad;
      }
    }
  }
}

// A share naming a footstep variable the problem does not have (check_problem refuses it):
// the footstep sums would read past the variables. Infinite figures and a NaN objective,
// as for a solution of other sizes, and no read out of bounds (the sanitizer build).
TEST(Kkt, ShareIndicesOutOfRangeGiveInfiniteResiduals) {
  const int m = 3;
  Problem p = random_footstep_problem(7, m);
  ASSERT_TRUE(check_problem(p).ok) << check_problem(p).message;
  Solution s = random_solution(p, 7);
  s.footstep_shift = 0.1 * Eigen::Matrix2Xd::Random(2, m);
  s.footstep_multiplier = Eigen::Matrix2Xd::Random(2, m);
  ASSERT_TRUE(std::isfinite(compute_kkt_residuals(p, s).max_relative()));
  ASSERT_TRUE(std::isfinite(objective(p, s)));
  for (const int bad : {m, m + 1, kMaxFootstepVariables, 100000000}) {
    for (const int k : {0, p.size() - 1}) {
      Problem q = p;
      q.preview[k].footsteps[1] = FootstepShare{bad, 0.5};
      ASSERT_FALSE(check_problem(q).ok);
      double f = 0.0;
      EXPECT_EQ(compute_kkt_residuals(q, s).max_relative(), INFINITY) << bad << " at " << k;
      EXPECT_EQ(compute_kkt_residuals(q, s, q.weights, f).stationarity, INFINITY);
      EXPECT_TRUE(std::isnan(f));
      EXPECT_TRUE(std::isnan(objective(q, s))) << bad << " at " << k;
    }
  }
}

// The relative figures are backward errors, so moving a problem and its solution across the
// plane (every ZMP, reference and bound by the same offset) leaves them at rounding level:
// the terms w_zmp z_k and w_zmp zref_k are measured apart, not by their difference (which
// stays small while their rounding grows with the offset). With the difference as the
// yardstick the stationarity read 3e-11 at 10 km and 4e-10 at 100 km on this walk.
TEST(Kkt, FiguresDoNotGrowWithTheDistanceFromTheOrigin) {
  const Problem base = test::straight_walk(75);
  ActiveSetSolver at_origin(base.size());
  ASSERT_EQ(at_origin.solve(base), SolveStatus::solved);
  for (const double offset : {0.0, 1e3, 1e4, 1e5}) {
    for (const double theta : {0.0, 0.7}) {
      Problem p = base;
      const Vector2 o(offset * std::cos(theta), offset * std::sin(theta));
      p.initial.zmp += o;
      for (PreviewSample& q : p.preview) {
        q.zmp_ref += o;
        const Eigen::Rotation2Dd r(q.theta);
        const Vector2 local = r.inverse() * o;  // the rectangle moves in its own frame
        q.zmp_min += local, q.zmp_max += local;
      }
      // The optimum moves with the problem: the solution at the origin, its ZMPs moved
      // (rounded once per entry).
      Solution s = at_origin.solution();
      for (int k = 1; k <= p.size(); ++k) s.state(0, k - 1) += o.x(), s.state(3, k - 1) += o.y();
      const KktResiduals r = compute_kkt_residuals(p, s);
      SCOPED_TRACE("offset " + std::to_string(offset) + ", theta " + std::to_string(theta));
      EXPECT_LT(r.stationarity_relative, 1e-12);
      EXPECT_LT(r.dynamics_relative, 1e-12);
      // And the solver's self-check of its own result there (it failed some walk QPs).
      ActiveSetSolver moved(p.size());
      EXPECT_EQ(moved.solve(p), SolveStatus::solved) << moved.info().message;
      EXPECT_LT(moved.info().kkt.stationarity_relative, 1e-12);
    }
  }
}

}  // namespace
}  // namespace zmpc
