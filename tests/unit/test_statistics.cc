// Statistics on hand-computed signals; the EN 50367 limits.
#include <gtest/gtest.h>
#include <numbers>

#include <cmath>
#include <vector>

#include "panto/core/error.h"
#include "panto/core/statistics.h"

namespace panto {
namespace {

TEST(Statistics, HandComputed) {
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};  // mean 5, population std 2
  const Statistics s = ComputeStatistics(x);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_DOUBLE_EQ(s.std, 2.0);
}

TEST(Statistics, NoCancellationOnALargeMean) {
  std::vector<double> x;
  for (int i = 0; i < 1000; ++i) x.push_back(1e9 + (i % 2 ? 1.0 : -1.0));
  EXPECT_NEAR(ComputeStatistics(x).std, 1.0, 1e-6);
}

TEST(Statistics, BatchMeansStandardErrorHandComputed) {
  // Ten batches of three samples whose means are 0, 1, ..., 9 (sample std 3.0277), and two
  // samples that fill no batch and are left out.
  std::vector<double> x;
  for (int b = 0; b < 10; ++b)
    for (double d : {-1.0, 0.0, 1.0}) x.push_back(b + d);
  x.push_back(1e6);
  x.push_back(1e6);
  EXPECT_NEAR(BatchMeansStandardError(x), std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-12);
  // A record shorter than the batch count has no estimate.
  EXPECT_EQ(BatchMeansStandardError(std::vector<double>{1.0, 2.0}), 0.0);
}

TEST(Statistics, BatchMeansSeeTheCorrelationThatAPlainStandardErrorMisses) {
  // A sine of 50 periods: batches of whole periods have equal means, so the error is round-off,
  // while std / sqrt(n) would claim 0.707 / sqrt(5000) = 0.01.
  std::vector<double> x(5000);
  for (size_t k = 0; k < x.size(); ++k) x[k] = std::sin(2 * M_PI * static_cast<double>(k) / 100.0);
  EXPECT_LT(BatchMeansStandardError(x), 1e-12);
  // A slow drift over the record, which the batch means do see: a ramp 0..1 has batch means
  // 0.05, 0.15, ..., 0.95 and an error of 0.0957.
  for (size_t k = 0; k < x.size(); ++k)
    x[k] = (static_cast<double>(k) + 0.5) / static_cast<double>(x.size());
  EXPECT_NEAR(BatchMeansStandardError(x), std::sqrt(55.0 / 6.0) / 10.0 / std::sqrt(10.0), 1e-9);
}

// A sine whose periods alternate 0.09 and 0.11 s (20 of them, a quarter period before the
// first upward crossing and after the last): 10 Hz, and the periods' sample std 0.01 sqrt(20/19)
// over sqrt(20) gives the frequency's error 1 / sqrt(19) Hz. A steady sine has none.
TEST(Statistics, CrossingFrequencyAndItsStandardError) {
  const int n = 20;
  std::vector<double> t, x, steady;
  double phase_start = 0;  // the time of phase 0 of the current cycle
  for (int k = 0; k <= n; ++k) {
    const double period = k % 2 ? 0.11 : 0.09;  // cycle k's length (the last is a quarter)
    const double span = k == n ? 0.25 * 0.09 : period;
    const double from = k == 0 ? -0.25 * 0.09 : 0.0;
    for (double s = from; s < span; s += 1e-5) {
      const double time = phase_start + s;
      t.push_back(time);
      x.push_back(std::sin(2 * std::numbers::pi * s / period));
      steady.push_back(std::sin(2 * std::numbers::pi * 10.0 * time));
    }
    phase_start += period;
  }
  const CrossingFrequencyEstimate e = EstimateCrossingFrequency(t, x);
  EXPECT_EQ(e.periods, n);
  EXPECT_NEAR(e.frequency_hz, 10.0, 1e-3);
  EXPECT_NEAR(e.std_error_hz, 1.0 / std::sqrt(19.0), 0.01 / std::sqrt(19.0));
  EXPECT_DOUBLE_EQ(CrossingFrequency(t, x), e.frequency_hz);
  const CrossingFrequencyEstimate s = EstimateCrossingFrequency(t, steady);
  EXPECT_NEAR(s.frequency_hz, 10.0, 1e-6);
  EXPECT_LT(s.std_error_hz, 1e-6);
  const std::vector<double> two = {0, 1};
  EXPECT_EQ(EstimateCrossingFrequency(two, two).periods, 0);
}

TEST(ContactForceStatistics, StatisticalExtremesAndLoss) {
  const std::vector<double> f = {100, 120, 0, 80, -5, 100, 140, 60, 100, 100};
  const auto c = ComputeContactForceStatistics(f);
  EXPECT_DOUBLE_EQ(c.basic.mean, 79.5);
  EXPECT_DOUBLE_EQ(c.stat_max, c.basic.mean + 3 * c.basic.std);
  EXPECT_DOUBLE_EQ(c.stat_min, c.basic.mean - 3 * c.basic.std);
  EXPECT_DOUBLE_EQ(c.loss_percent, 20.0);  // 0 and -5: two samples of ten
}

// The 20 Hz low-pass of EN 50317/50318: forward-backward 4th-order Butterworth, so a gain of
// |H|^2: 1 in the pass band, 1/2 at the cut-off, (f/fc)^-8 far above, and no phase lag.
TEST(LowPassZeroPhase, GainAndPhaseOfTheForwardBackwardButterworth) {
  const double dt = 5e-4, fc = 20.0;
  auto amplitude_after = [&](double f, double* lag_samples) {
    std::vector<double> x(40000);
    for (size_t i = 0; i < x.size(); ++i)
      x[i] = 100.0 + std::sin(2 * std::numbers::pi * f * static_cast<double>(i) * dt);
    const std::vector<double> y = LowPassZeroPhase(x, dt, fc);
    EXPECT_EQ(y.size(), x.size());
    // Amplitude and lag by projection on the sinusoid in the middle (away from the ends).
    double c = 0, s = 0, m = 0;
    const size_t a = 10000, b = 30000;
    for (size_t i = a; i < b; ++i) {
      const double w = 2 * std::numbers::pi * f * static_cast<double>(i) * dt;
      s += (y[i] - 100.0) * std::sin(w);
      c += (y[i] - 100.0) * std::cos(w);
      m += y[i];
    }
    EXPECT_NEAR(m / (b - a), 100.0, 1e-6);  // the mean kept
    *lag_samples = std::atan2(-c, s) / (2 * std::numbers::pi * f * dt);
    return 2.0 * std::hypot(s, c) / (b - a);
  };
  double lag = 0;
  EXPECT_NEAR(amplitude_after(2.0, &lag), 1.0, 1e-3);
  EXPECT_NEAR(lag, 0.0, 1e-3);
  EXPECT_NEAR(amplitude_after(20.0, &lag), 0.5, 2e-3);
  EXPECT_NEAR(lag, 0.0, 1e-2);
  // The analogue 1 / (1 + (f/fc)^8) = 1.53e-5 at 80 Hz; the bilinear map bends it a little.
  EXPECT_NEAR(amplitude_after(80.0, &lag), 1.53e-5, 0.15e-5);
  EXPECT_THROW(LowPassZeroPhase(std::vector<double>(10, 1.0), dt, 1000.0), Error);
}

TEST(En50367, Limits) {
  // 0.00097 v^2 + 70 with v in km/h (reference/pantograph.md); the paper's 195.712 N.
  EXPECT_NEAR(En50367MeanForceLimit(360.0), 195.712, 1e-9);
  EXPECT_NEAR(En50367MeanForceLimit(250.0), 130.625, 1e-9);
  EXPECT_NEAR(En50367MeanForceLimit(300.0), 157.3, 1e-9);
  EXPECT_NEAR(En50367MeanForceLimit(420.0), 241.108, 1e-9);
  const auto check = CheckEn50367(100.0, Statistics{250, 120, 183.56, 25.55});
  EXPECT_NEAR(check.speed_kmh, 360.0, 1e-12);
  EXPECT_NEAR(check.sigma_limit_n, 58.7136, 1e-9);
  EXPECT_TRUE(check.pass);
  EXPECT_FALSE(CheckEn50367(100.0, Statistics{0, 0, 196.0, 10}).pass);
  EXPECT_FALSE(CheckEn50367(100.0, Statistics{0, 0, 150.0, 60}).pass);
  // The statistical minimum: 70 N with a std of 25 N is within both upper limits, but
  // mean - 3 std = -5 N expects the strip to leave the wire.
  const auto low = CheckEn50367(100.0, Statistics{0, 0, 70.0, 25.0});
  EXPECT_TRUE(low.mean_ok);
  EXPECT_TRUE(low.sigma_ok);
  EXPECT_NEAR(low.stat_min_n, -5.0, 1e-12);
  EXPECT_FALSE(low.stat_min_ok);
  EXPECT_FALSE(low.pass);
  EXPECT_TRUE(CheckEn50367(100.0, Statistics{0, 0, 70.0, 22.0}).stat_min_ok);
  EXPECT_FALSE(low.lower_checked);
}

// The lower curve of the mean, when the user sets one: a = 0.00047, b = 60 gives 120.912 N at
// 360 km/h, so a 110 N mean that meets every upper limit fails and 121 N passes.
TEST(En50367, LowerCurveOfTheMean) {
  const En50367LowerCurve lower{0.00047, 60.0};
  const auto below = CheckEn50367(100.0, Statistics{0, 0, 110.0, 20.0}, lower);
  EXPECT_TRUE(below.lower_checked);
  EXPECT_NEAR(below.fm_min_n, 120.912, 1e-9);
  EXPECT_FALSE(below.mean_ok);
  EXPECT_FALSE(below.pass);
  EXPECT_TRUE(CheckEn50367(100.0, Statistics{0, 0, 110.0, 20.0}).pass);
  const auto inside = CheckEn50367(100.0, Statistics{0, 0, 121.0, 20.0}, lower);
  EXPECT_TRUE(inside.mean_ok);
  EXPECT_TRUE(inside.pass);
  EXPECT_FALSE(CheckEn50367(100.0, Statistics{0, 0, 196.0, 20.0}, lower).mean_ok);
}

}  // namespace
}  // namespace panto
