#include "zmpc/bench/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zmpc::bench {

double quantile(std::vector<double> samples, double q) {
  if (samples.empty()) throw std::invalid_argument("quantile: no samples");
  if (!(q >= 0.0 && q <= 1.0))
    throw std::invalid_argument("quantile: q = " + std::to_string(q) + ": must be in [0, 1]");
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i]))
      throw std::invalid_argument("quantile: samples[" + std::to_string(i) +
                                  "] is not finite");
  std::sort(samples.begin(), samples.end());
  const double p = q * static_cast<double>(samples.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(p));
  const std::size_t hi = std::min(lo + 1, samples.size() - 1);
  return samples[lo] + (p - static_cast<double>(lo)) * (samples[hi] - samples[lo]);
}

Statistics summarize(const std::vector<double>& samples) {
  Statistics s;
  s.median = quantile(samples, 0.5);  // validates
  s.p90 = quantile(samples, 0.9);
  s.count = static_cast<int>(samples.size());
  s.min = *std::min_element(samples.begin(), samples.end());
  s.max = *std::max_element(samples.begin(), samples.end());
  double sum = 0.0;
  for (double v : samples) sum += v;
  s.mean = sum / static_cast<double>(samples.size());
  return s;
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("log_log_slope: needs at least two (x, y) pairs");
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0 && y[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(y[i])))
      throw std::invalid_argument("log_log_slope: point " + std::to_string(i) +
                                  " is not positive and finite");
    mx += std::log(x[i]), my += std::log(y[i]);
  }
  const double n = static_cast<double>(x.size());
  mx /= n, my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log(x[i]) - mx;
    sxx += dx * dx;
    sxy += dx * (std::log(y[i]) - my);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("log_log_slope: all x are equal");
  return sxy / sxx;
}

}  // namespace zmpc::bench
