#pragma once
// Order statistics of timing samples (docs/bench.md, Sec. 2).

#include <vector>

namespace zmpc::bench {

/// The q-quantile (0 <= q <= 1) by linear interpolation between the closest ranks (the
/// default of numpy.percentile): with the samples sorted, x_0 <= ... <= x_{n-1}, position
/// p = q (n - 1) gives x_floor(p) + (p - floor(p)) (x_ceil(p) - x_floor(p)). The median is
/// quantile 0.5 (the mean of the two middle samples when n is even). Throws
/// std::invalid_argument for no samples, a non-finite sample or q outside [0, 1].
double quantile(std::vector<double> samples, double q);

struct Statistics {
  int count = 0;
  double median = 0.0;
  double p90 = 0.0;   ///< quantile 0.9
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
};

/// All of Statistics over the samples (the same exceptions as quantile()).
Statistics summarize(const std::vector<double>& samples);

/// Least-squares slope b of log y = a + b log x (x, y > 0, at least two distinct x): the
/// exponent of y ~ x^b. Throws std::invalid_argument otherwise.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace zmpc::bench
