// The KKT residuals measure what they claim, on solutions built by hand.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace zmpc
