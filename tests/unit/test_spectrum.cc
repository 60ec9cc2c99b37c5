// Welch PSD: a sinusoid's power lands at its frequency; Parseval's identity.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "panto/core/spectrum.h"

namespace panto {
namespace {

std::vector<double> Sine(double amplitude, double f_hz, double dt, int n, double offset = 0) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i)
    x[i] = offset + amplitude * std::sin(2 * std::numbers::pi * f_hz * i * dt);
  return x;
}

double MeanSquare(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return s / static_cast<double>(x.size());
}

TEST(WelchPsd, SinusoidPeakAtItsFrequencyWithItsPower) {
  const double dt = 1e-3, f = 10.5, a = 2.0;
  const auto x = Sine(a, f, dt, 16000);
  WelchOptions o;  // Hann, 2 s, 50 %
  const Spectrum s = WelchPsd(x, dt, o);
  size_t peak = 0;
  for (size_t k = 1; k < s.density.size(); ++k)
    if (s.density[k] > s.density[peak]) peak = k;
  EXPECT_NEAR(s.frequency_hz[peak], f, s.resolution_hz / 2);
  // The power of the line (a^2/2) is spread over the window's main lobe: sum it there.
  double power = 0;
  for (size_t k = peak - 3; k <= peak + 3; ++k) power += s.density[k] * s.resolution_hz;
  EXPECT_NEAR(power, a * a / 2, 0.01 * a * a / 2);
  EXPECT_EQ(s.segments, 15);  // (16000 - 2000) / 1000 + 1
}

TEST(WelchPsd, ParsevalExactForOneRectangularSegment) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.5);
  std::vector<double> x(4096);
  for (double& v : x) v = noise(rng);
  WelchOptions o;
  o.window = Window::kRectangular;
  o.segment_s = 1e9;  // longer than the record: one segment
  o.detrend_mean = false;
  const Spectrum s = WelchPsd(x, 0.01, o);
  double integral = 0;
  for (double d : s.density) integral += d * s.resolution_hz;
  EXPECT_NEAR(integral, MeanSquare(x), 1e-12 * MeanSquare(x));
  EXPECT_EQ(s.segments, 1);
}

TEST(WelchPsd, ParsevalOnAverageForHannSegments) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(200000);
  for (double& v : x) v = noise(rng);
  const Spectrum s = WelchPsd(x, 1e-3, WelchOptions{});
  double integral = 0;
  for (double d : s.density) integral += d * s.resolution_hz;
  // White noise: the windowed estimate's mean equals the variance; 2 % covers its scatter.
  EXPECT_NEAR(integral, MeanSquare(x), 0.02 * MeanSquare(x));
}

TEST(WelchPsd, MeanRemovalKeepsTheOffsetOutOfTheSpectrum) {
  const auto x = Sine(1.0, 5.0, 1e-3, 8000, 100.0);
  const Spectrum s = WelchPsd(x, 1e-3, WelchOptions{});
  double integral = 0;
  for (double d : s.density) integral += d * s.resolution_hz;
  EXPECT_NEAR(integral, 0.5, 0.01);
}

// The cross spectrum: its auto densities are WelchPsd's, bit for bit, and for one rectangular
// segment its real part integrates to the covariance (Parseval's identity).
TEST(WelchCrossSpectrum, AutoDensitiesAreWelchsAndTheCrossIntegratesToTheCovariance) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(4096), y(4096);
  for (size_t i = 0; i < x.size(); ++i) {
    x[i] = noise(rng);
    y[i] = 0.7 * x[i] + 0.5 * noise(rng);
  }
  const WelchOptions hann;
  const CrossSpectrum c = WelchCrossSpectrum(x, y, 0.01, hann);
  const Spectrum sx = WelchPsd(x, 0.01, hann), sy = WelchPsd(y, 0.01, hann);
  ASSERT_EQ(c.xx.size(), sx.density.size());
  EXPECT_EQ(c.segments, sx.segments);
  for (size_t k = 0; k < c.xx.size(); ++k) {
    EXPECT_DOUBLE_EQ(c.xx[k], sx.density[k]) << k;
    EXPECT_DOUBLE_EQ(c.yy[k], sy.density[k]) << k;
  }
  WelchOptions one;
  one.window = Window::kRectangular;
  one.segment_s = 1e9;
  one.detrend_mean = false;
  const CrossSpectrum r = WelchCrossSpectrum(x, y, 0.01, one);
  double integral = 0, covariance = 0;
  for (const std::complex<double>& d : r.xy) integral += d.real() * r.resolution_hz;
  for (size_t i = 0; i < x.size(); ++i) covariance += x[i] * y[i] / static_cast<double>(x.size());
  EXPECT_NEAR(integral, covariance, 1e-12 * std::abs(covariance));
  // A delayed copy: the cross density's phase is 2 pi f tau (X conj(Y), Y = X e^(-i w tau)).
  std::vector<double> a(8192), d(8192);
  for (size_t i = 0; i < a.size(); ++i) a[i] = noise(rng);
  for (size_t i = 0; i < d.size(); ++i) d[i] = i >= 3 ? a[i - 3] : 0.0;
  WelchOptions w;
  w.segment_s = 2.56;
  const CrossSpectrum p = WelchCrossSpectrum(a, d, 0.01, w);
  for (size_t k = 5; k < 40; k += 7)
    EXPECT_NEAR(std::arg(p.xy[k]), 2 * std::numbers::pi * p.frequency_hz[k] * 0.03, 0.05) << k;
}

TEST(WelchOptions, Validation) {
  std::string error;
  WelchOptions o;
  o.overlap = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "overlap = 1: must be in [0, 1)");
}

}  // namespace
}  // namespace panto
