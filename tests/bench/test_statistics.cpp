// The runner's statistics: quantiles of known samples, log-log slopes of exact power laws,
// and the crossover of two power laws whose meeting point is known in closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "zmpc/bench/runner.hpp"
#include "zmpc/bench/statistics.hpp"

namespace zmpc::bench {
namespace {

TEST(BenchStatistics, QuantilesOfOneToTen) {
  // Sorted x_0..x_9 = 1..10; position q (n - 1) = 9 q.
  const std::vector<double> v = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 5.5);   // p = 4.5: between 5 and 6
  EXPECT_DOUBLE_EQ(quantile(v, 0.9), 9.1);   // p = 8.1: 9 + 0.1 (10 - 9)
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 3.25);  // p = 2.25: 3 + 0.25
  const Statistics s = summarize(v);
  EXPECT_EQ(s.count, 10);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.p90, 9.1);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
}

TEST(BenchStatistics, OddCountAndSingleSample) {
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 100.0}, 0.5), 4.0);  // the middle one
  // p = 0.9 * 2 = 1.8: 4 + 0.8 (100 - 4)
  EXPECT_DOUBLE_EQ(quantile({4.0, 1.0, 100.0}, 0.9), 4.0 + 0.8 * 96.0);
  const Statistics s = summarize({2.5});
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p90, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 2.5);
}

TEST(BenchStatistics, RejectsBadInput) {
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(quantile({1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(quantile({1.0, std::numeric_limits<double>::quiet_NaN()}, 0.5),
               std::invalid_argument);
  EXPECT_THROW(summarize({}), std::invalid_argument);
  EXPECT_THROW(log_log_slope({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(log_log_slope({2.0, 2.0}, {1.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(log_log_slope({1.0, 2.0}, {1.0, 0.0}), std::invalid_argument);
}

TEST(BenchStatistics, SlopeOfPowerLaws) {
  const std::vector<double> n = {10, 25, 75, 150, 300, 750};
  std::vector<double> lin, cub;
  for (double x : n) lin.push_back(0.4 * x), cub.push_back(3e-3 * x * x * x);
  EXPECT_NEAR(log_log_slope(n, lin), 1.0, 1e-12);
  EXPECT_NEAR(log_log_slope(n, cub), 3.0, 1e-12);
}

// sparse = N us, dense = N^3 / 400 us meet where N^2 = 400: N = 20, 20 us. Both are straight
// lines in log-log coordinates, so interpolation and extrapolation are exact.
TEST(BenchStatistics, CrossoverOfPowerLaws) {
  auto curves = [](const std::vector<int>& sizes, std::vector<double>& s, std::vector<double>& d) {
    s.clear(), d.clear();
    for (int n : sizes) s.push_back(n), d.push_back(std::pow(n, 3.0) / 400.0);
  };
  std::vector<double> s, d;
  const std::vector<int> bracketing = {10, 25, 75};
  curves(bracketing, s, d);
  Crossover c = crossover(bracketing, s, d);
  EXPECT_EQ(c.method, "interpolated");
  EXPECT_NEAR(c.samples, 20.0, 1e-9);
  EXPECT_NEAR(c.time_us, 20.0, 1e-9);

  const std::vector<int> above = {25, 75, 150};  // sparse faster everywhere: extrapolate down
  curves(above, s, d);
  c = crossover(above, s, d);
  EXPECT_EQ(c.method, "extrapolated");
  EXPECT_NEAR(c.samples, 20.0, 1e-9);
  EXPECT_NEAR(c.time_us, 20.0, 1e-9);

  const std::vector<int> far = {100, 300};  // would meet at 20 < 100 / 4: not reported
  curves(far, s, d);
  EXPECT_EQ(crossover(far, s, d).method, "none");

  const std::vector<int> below = {8, 12};  // dense faster everywhere: extrapolate up to 20
  curves(below, s, d);
  c = crossover(below, s, d);
  EXPECT_EQ(c.method, "extrapolated");
  EXPECT_NEAR(c.samples, 20.0, 1e-9);
}

}  // namespace
}  // namespace zmpc::bench
