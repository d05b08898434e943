// The KKT residuals measure what they claim, on solutions built by hand.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "random_problem.hpp"
#include "zmpc/model/kkt.hpp"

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
    const double st_scale = std::max({1.0, grad.cwiseAbs().maxCoeff(),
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

}  // namespace
}  // namespace zmpc
