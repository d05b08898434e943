// Validation names the field, the sample and the value of the first bad entry.
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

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

// "preview[i].field = value: " as check_problem prints it (%.17g).
std::string named(int sample, const char* field, double value) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "preview[%d].%s = %.17g: ", sample, field, value);
  return buf;
}

// Every single-field corruption (NaN, +-inf, out of range) of a random valid problem is
// reported with that field, that sample and that value, whichever sample it hits: the
// one-pass check of valid samples (sample_ok) must never let one through.
TEST(Problem, EverySingleFieldCorruptionIsNamed) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  struct Field {
    const char* name;
    double& (*at)(PreviewSample&);
    std::vector<double> bad;
  };
  const std::vector<Field> fields = {
      {"T", [](PreviewSample& q) -> double& { return q.T; }, {nan, inf, -inf, 0.0, -0.02, 10.5}},
      {"h", [](PreviewSample& q) -> double& { return q.h; }, {nan, inf, -inf, 0.0, -1e-3, 10.5}},
      {"theta", [](PreviewSample& q) -> double& { return q.theta; }, {nan, inf, -inf, 2e6, -2e6}},
      {"zmp_ref.x", [](PreviewSample& q) -> double& { return q.zmp_ref.x(); },
       {nan, inf, -inf, 2e6, -2e6}},
      {"zmp_ref.y", [](PreviewSample& q) -> double& { return q.zmp_ref.y(); },
       {nan, inf, -inf, 2e6, -2e6}},
      // -inf is a valid lower bound, +inf a valid upper bound.
      {"zmp_min.x", [](PreviewSample& q) -> double& { return q.zmp_min.x(); }, {nan, inf, -2e6}},
      {"zmp_min.y", [](PreviewSample& q) -> double& { return q.zmp_min.y(); }, {nan, inf, -2e6}},
      {"zmp_max.x", [](PreviewSample& q) -> double& { return q.zmp_max.x(); }, {nan, -inf, 2e6}},
      {"zmp_max.y", [](PreviewSample& q) -> double& { return q.zmp_max.y(); }, {nan, -inf, 2e6}},
  };
  int cases = 0, repeated = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    test::RandomProblemOptions o;
    o.samples = 30;
    // Walking-like half of the time: T and h constant, theta and the bounds held over each
    // rectangle, so that most samples repeat the previous one's but for the reference.
    o.uniform_T = o.constant_h = seed < 2;
    Problem reference = test::random_problem(200 + seed, o);
    if (seed % 2 == 1) {  // infinite bounds elsewhere must not hide anything
      reference.preview[3].zmp_min.x() = -inf;
      reference.preview[5].zmp_max.y() = inf;
    }
    ASSERT_TRUE(check_problem(reference).ok);
    for (int i = 1; i < reference.size(); ++i) {
      const PreviewSample &q = reference.preview[i], &r = reference.preview[i - 1];
      repeated += q.T == r.T && q.h == r.h && q.theta == r.theta && q.zmp_min == r.zmp_min &&
                  q.zmp_max == r.zmp_max;
    }
    for (int i = 0; i < reference.size(); ++i) {
      for (const Field& f : fields) {
        for (double v : f.bad) {
          Problem p = reference;
          f.at(p.preview[i]) = v;
          const ProblemError e = check_problem(p);
          const std::string want = named(i, f.name, v);
          ASSERT_FALSE(e.ok) << want;
          EXPECT_EQ(e.sample, i) << e.message;
          EXPECT_TRUE(std::isnan(v) ? std::isnan(e.value) : e.value == v) << e.message;
          EXPECT_EQ(std::string(e.message).rfind(want, 0), 0u)
              << "wanted \"" << want << "\", got \"" << e.message << "\"";
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 4 * 30 * (6 + 6 + 3 * 5 + 4 * 3));
  EXPECT_GT(repeated, 30);
}

// Limits that are themselves infinite or NaN: a NaN or infinite value is still refused (the
// one-pass check clamps the limits to the finite range), a NaN limit refuses every value.
TEST(Problem, InfiniteAndNanLimits) {
  const double inf = std::numeric_limits<double>::infinity();
  const Problem reference = test::random_problem(5, {});
  ProblemLimits open;
  open.max_T = inf, open.min_T = -inf, open.max_h = inf, open.max_abs_coordinate = inf;
  ASSERT_TRUE(check_problem(reference, open).ok);
  Problem p = reference;
  p.preview[6].T = inf;
  EXPECT_EQ(std::string(check_problem(p, open).message), "preview[6].T = inf: must be finite");
  p = reference;
  p.preview[7].h = inf;
  EXPECT_EQ(std::string(check_problem(p, open).message), "preview[7].h = inf: must be finite");
  p = reference;
  p.preview[8].theta = -inf;
  EXPECT_EQ(std::string(check_problem(p, open).message),
            "preview[8].theta = -inf: must be finite");
  p = reference;
  p.preview[9].zmp_min.y() = 1e300;
  p.preview[9].zmp_max.y() = 2e300;
  EXPECT_TRUE(check_problem(p, open).ok);  // within an infinite max_abs_coordinate
  ProblemLimits nan_limit;
  nan_limit.max_T = std::nan("");
  const ProblemError e = check_problem(reference, nan_limit);
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.sample, 0);
  EXPECT_EQ(std::string(e.message).rfind("preview[0].T = ", 0), 0u) << e.message;
}

// Footstep shares are checked (after every sample) also when the problem has no footstep
// variables: a sample naming one is an error.
TEST(Problem, FootstepSharesWithoutVariables) {
  Problem p = test::random_problem(6, {});
  ASSERT_TRUE(p.footsteps.empty());
  p.preview[11].footsteps[1] = {0, 1.0};
  EXPECT_EQ(std::string(check_problem(p).message).rfind("preview[11].footsteps[1].index = 0: ", 0),
            0u)
      << check_problem(p).message;
  p.preview[4].footsteps[0] = {-2, 1.0};
  EXPECT_EQ(std::string(check_problem(p).message).rfind("preview[4].footsteps[0].index = -2: ", 0),
            0u)
      << check_problem(p).message;
  p.preview[20].T = -1.0;  // a sample's own fields come first
  EXPECT_EQ(std::string(check_problem(p).message).rfind("preview[20].T = -1: ", 0), 0u);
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
