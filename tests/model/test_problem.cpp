// Validation names the field, the sample and the value of the first bad entry.
#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "random_problem.hpp"
#include "zmpc/model/problem.hpp"

namespace zmpc {
namespace {

std::string message_for(const std::function<void(Problem&)>& spoil) {
  Problem p = test::random_problem(3, {});
  spoil(p);
  const ProblemError e = check_problem(p);
  EXPECT_FALSE(e.ok);
  EXPECT_THROW(validate(p), std::invalid_argument);
  return e.message;
}

TEST(Problem, RandomProblemsAreValid) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) EXPECT_TRUE(check_problem(test::random_problem(seed, {})).ok);
}

TEST(Problem, ErrorsNameFieldSampleAndValue) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message_for([](Problem& p) { p.preview[12].T = -0.01; }),
            "preview[12].T = -0.01: must lie in [min_T, max_T] seconds");
  EXPECT_EQ(message_for([&](Problem& p) { p.preview[4].T = nan; }), "preview[4].T = nan: must be finite");
  EXPECT_EQ(message_for([](Problem& p) { p.preview[0].h = 0.0; }).rfind("preview[0].h = 0:", 0), 0u);
  EXPECT_EQ(message_for([&](Problem& p) { p.preview[7].zmp_ref.y() = inf; }),
            "preview[7].zmp_ref.y = inf: must be finite");
  EXPECT_EQ(message_for([](Problem& p) { p.preview[2].zmp_min.x() = p.preview[2].zmp_max.x() + 0.5; })
                .rfind("preview[2].zmp_min.x = ", 0), 0u);
  EXPECT_EQ(message_for([](Problem& p) { p.preview[2].zmp_min.y() = p.preview[2].zmp_max.y(); })
                .rfind("preview[2].zmp_min.y = ", 0), 0u);  // empty rectangle
  EXPECT_EQ(message_for([&](Problem& p) { p.preview[5].zmp_max.x() = nan; }),
            "preview[5].zmp_max.x = nan: must be a number above -inf");
  EXPECT_EQ(message_for([](Problem& p) { p.weights.jerk = 0.0; }).rfind("weights.jerk = 0:", 0), 0u);
  EXPECT_EQ(message_for([](Problem& p) { p.weights.acceleration = -1.0; }).rfind("weights.acceleration = -1:", 0), 0u);
  EXPECT_EQ(message_for([&](Problem& p) { p.initial.velocity.x() = nan; }),
            "initial_state.velocity.x = nan: must be finite");
  EXPECT_EQ(message_for([](Problem& p) { p.preview.clear(); }).rfind("preview.size = 0:", 0), 0u);
  // T^3/6 = h T, i.e. h = T^2 / 6: the ZMP cannot be moved by the jerk.
  const std::string singular = message_for([](Problem& p) {
    p.preview[9].T = 0.3;
    p.preview[9].h = 0.3 * 0.3 / 6.0;
  });
  EXPECT_EQ(singular.rfind("preview[9].T = 0.29999999999999999: T^3/6 - h*T", 0), 0u) << singular;
}

TEST(Problem, InfiniteBoundsAreAllowedOnTheirOwnSide) {
  Problem p = test::random_problem(4, {});
  p.preview[1].zmp_min.x() = -std::numeric_limits<double>::infinity();
  p.preview[1].zmp_max.y() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(check_problem(p).ok);
  p.preview[1].zmp_min.y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(check_problem(p).ok);
}

TEST(Problem, ComFormInitialState) {
  const InitialState s = InitialState::from_com(0.08, {0.1, 0.2}, {0.3, 0.4}, {1.0, -2.0});
  EXPECT_DOUBLE_EQ(s.zmp.x(), 0.1 - 0.08 * 1.0);
  EXPECT_DOUBLE_EQ(s.zmp.y(), 0.2 + 0.08 * 2.0);
  EXPECT_NEAR((s.com() - Vector2(0.1, 0.2)).norm(), 0.0, 1e-16);
}

TEST(Lipm, ZmpFormMatchesComFormIntegration) {
  // Eq. (1.3) follows from integrating the CoM with constant jerk and z = c - h cddot.
  const double T = 0.037, h = 0.07, h_next = 0.083, jerk = 2.5;
  const Vector3 com(0.1, -0.3, 0.7);
  const Vector3 zmp_form(zmp_from_com(com(0), com(2), h), com(1), com(2));
  const Vector3 next_com = integrate_com(com, jerk, T);
  const Vector3 next = SampleDynamics::make(T, h, h_next).step(zmp_form, jerk);
  EXPECT_NEAR(next(0), zmp_from_com(next_com(0), next_com(2), h_next), 1e-15);
  EXPECT_NEAR(next(1), next_com(1), 1e-15);
  EXPECT_NEAR(next(2), next_com(2), 1e-15);
  const SampleDynamics d = SampleDynamics::make(T, h, h_next);
  EXPECT_LT((d.A() * zmp_form + d.B() * jerk - next).norm(), 1e-15);
}

}  // namespace
}  // namespace zmpc
