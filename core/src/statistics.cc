#include "panto/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "panto/core/error.h"

namespace panto {

double Rms(std::span<const double> values) {
  if (values.empty()) return 0.0;
  double s = 0;
  for (double x : values) s += x * x;
  return std::sqrt(s / static_cast<double>(values.size()));
}

CrossingFrequencyEstimate EstimateCrossingFrequency(std::span<const double> t,
                                                    std::span<const double> x) {
  if (x.size() < 3) return {};
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> crossings;
  for (size_t k = 1; k < x.size(); ++k)
    if (x[k - 1] < mean && x[k] >= mean)
      crossings.push_back(t[k - 1] + (mean - x[k - 1]) / (x[k] - x[k - 1]) * (t[k] - t[k - 1]));
  if (crossings.size() < 3) return {};
  const size_t n = crossings.size() - 1;
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(n);
  double sq = 0;
  for (size_t k = 0; k < n; ++k) {
    const double d = crossings[k + 1] - crossings[k] - period;
    sq += d * d;
  }
  const double nd = static_cast<double>(n);
  const double period_error = std::sqrt(sq / (nd - 1)) / std::sqrt(nd);
  return {1.0 / period, period_error / (period * period), static_cast<int>(n)};
}

double CrossingFrequency(std::span<const double> t, std::span<const double> x) {
  return EstimateCrossingFrequency(t, x).frequency_hz;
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

namespace {

// One 2nd-order Butterworth section of a 4th-order low-pass (pole pair at angle `theta` from
// the negative real axis of the analogue prototype), by the bilinear transform with the cut-off
// prewarped.
struct Biquad {
  double b0, b1, b2, a1, a2;
  void Run(std::vector<double>& x) const {
    double x1 = x.front(), x2 = x.front(), y1 = x.front(), y2 = x.front();  // at rest at x[0]
    for (double& v : x) {
      const double y = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = v;
      y2 = y1;
      y1 = y;
      v = y;
    }
  }
};

Biquad ButterworthSection(double k, double q) {
  // H(s) = 1 / (s^2 + s/q + 1) with s = (1/k) (1 - z^-1) / (1 + z^-1), k = tan(pi fc dt).
  const double k2 = k * k, norm = 1.0 / (1.0 + k / q + k2);
  return {k2 * norm, 2.0 * k2 * norm, k2 * norm, 2.0 * (k2 - 1.0) * norm,
          (1.0 - k / q + k2) * norm};
}

}  // namespace

std::vector<double> LowPassZeroPhase(std::span<const double> x, double dt_s, double cutoff_hz) {
  const double nyquist = 0.5 / dt_s;
  PANTO_CHECK(cutoff_hz > 0 && cutoff_hz < nyquist, "low-pass cut-off ", cutoff_hz,
              " Hz: must be above 0 and below the sampling's Nyquist frequency ", nyquist, " Hz");
  if (x.size() < 3) return std::vector<double>(x.begin(), x.end());
  const double k = std::tan(std::numbers::pi * cutoff_hz * dt_s);
  // The two pole pairs of a 4th-order Butterworth: q = 1 / (2 cos(pi/8)), 1 / (2 cos(3 pi/8)).
  const Biquad s1 = ButterworthSection(k, 1.0 / (2.0 * std::cos(std::numbers::pi / 8.0)));
  const Biquad s2 = ButterworthSection(k, 1.0 / (2.0 * std::cos(3.0 * std::numbers::pi / 8.0)));
  // Odd reflection about each end (2 x0 - x[i]) over a few time constants of the filter.
  const size_t pad =
      std::min(x.size() - 1, static_cast<size_t>(std::ceil(3.0 / (cutoff_hz * dt_s))));
  std::vector<double> y;
  y.reserve(x.size() + 2 * pad);
  for (size_t i = pad; i >= 1; --i) y.push_back(2.0 * x.front() - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (size_t i = 1; i <= pad; ++i) y.push_back(2.0 * x.back() - x[x.size() - 1 - i]);
  for (int pass = 0; pass < 2; ++pass) {
    s1.Run(y);
    s2.Run(y);
    std::reverse(y.begin(), y.end());
  }
  return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(pad),
                             y.begin() + static_cast<std::ptrdiff_t>(pad + x.size()));
}

double En50367MeanForceLimit(double speed_kmh) { return 0.00097 * speed_kmh * speed_kmh + 70.0; }

En50367Check CheckEn50367(double speed_mps, const Statistics& contact_force,
                          const En50367LowerCurve& lower) {
  En50367Check check;
  check.speed_kmh = speed_mps * 3.6;
  check.fm_limit_n = En50367MeanForceLimit(check.speed_kmh);
  check.lower_checked = lower.set();
  check.fm_min_n = lower.a_n_per_kmh2 * check.speed_kmh * check.speed_kmh + lower.b_n;
  check.sigma_limit_n = 0.3 * check.fm_limit_n;
  check.mean_ok = contact_force.mean <= check.fm_limit_n &&
                  (!check.lower_checked || contact_force.mean >= check.fm_min_n);
  check.sigma_ok = contact_force.std <= check.sigma_limit_n;
  check.stat_min_n = contact_force.mean - 3.0 * contact_force.std;
  check.stat_min_ok = check.stat_min_n > 0.0;
  check.pass = check.mean_ok && check.sigma_ok && check.stat_min_ok;
  return check;
}

}  // namespace panto
