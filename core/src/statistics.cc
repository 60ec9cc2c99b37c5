#include "panto/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "panto/core/error.h"

namespace panto {

double Rms(std::span<const double> values) {
  if (values.empty()) return 0.0;
  double s = 0;
  for (double x : values) s += x * x;
  return std::sqrt(s / static_cast<double>(values.size()));
}

double CrossingFrequency(std::span<const double> t, std::span<const double> x) {
  if (x.size() < 3) return 0;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> crossings;
  for (size_t k = 1; k < x.size(); ++k)
    if (x[k - 1] < mean && x[k] >= mean)
      crossings.push_back(t[k - 1] + (mean - x[k - 1]) / (x[k] - x[k - 1]) * (t[k] - t[k - 1]));
  if (crossings.size() < 3) return 0;
  return static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
}

Statistics ComputeStatistics(std::span<const double> values) {
  PANTO_ASSERT(!values.empty());
  Statistics s;
  s.max = *std::max_element(values.begin(), values.end());
  s.min = *std::min_element(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  // Two-pass variance: no cancellation when the mean is large against the spread.
  double sq = 0.0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(values.size()));
  return s;
}

double BatchMeansStandardError(std::span<const double> values, int batches) {
  PANTO_ASSERT(batches >= 2);
  const size_t per = values.size() / static_cast<size_t>(batches);
  if (per == 0) return 0.0;
  std::vector<double> means(static_cast<size_t>(batches), 0.0);
  for (size_t b = 0; b < means.size(); ++b) {
    double sum = 0.0;
    for (size_t k = b * per; k < (b + 1) * per; ++k) sum += values[k];
    means[b] = sum / static_cast<double>(per);
  }
  const Statistics s = ComputeStatistics(means);
  // The population std of the means, made the sample std (n - 1) of an estimate.
  const double n = static_cast<double>(batches);
  return s.std * std::sqrt(n / (n - 1)) / std::sqrt(n);
}

ContactForceStatistics ComputeContactForceStatistics(std::span<const double> force_n) {
  ContactForceStatistics c;
  c.basic = ComputeStatistics(force_n);
  c.stat_max = c.basic.mean + 3.0 * c.basic.std;
  c.stat_min = c.basic.mean - 3.0 * c.basic.std;
  const auto lost =
      std::count_if(force_n.begin(), force_n.end(), [](double f) { return f <= 0.0; });
  c.loss_percent = 100.0 * static_cast<double>(lost) / static_cast<double>(force_n.size());
  return c;
}

double En50367MeanForceLimit(double speed_kmh) { return 0.00097 * speed_kmh * speed_kmh + 70.0; }

En50367Check CheckEn50367(double speed_mps, const Statistics& contact_force) {
  En50367Check check;
  check.speed_kmh = speed_mps * 3.6;
  check.fm_limit_n = En50367MeanForceLimit(check.speed_kmh);
  check.sigma_limit_n = 0.3 * check.fm_limit_n;
  check.mean_ok = contact_force.mean <= check.fm_limit_n;
  check.sigma_ok = contact_force.std <= check.sigma_limit_n;
  check.stat_min_n = contact_force.mean - 3.0 * contact_force.std;
  check.stat_min_ok = check.stat_min_n > 0.0;
  check.pass = check.mean_ok && check.sigma_ok && check.stat_min_ok;
  return check;
}

}  // namespace panto
