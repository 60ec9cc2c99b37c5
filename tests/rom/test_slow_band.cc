// The surrogate's slow band (panto/rom/slow_band.h): its realisation against the cross spectra
// it was built from.
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "panto/core/spectrum.h"
#include "panto/rom/slow_band.h"

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDelay = 0.5;  // m of air: the bracket's slow lift lags the strips' by this

// A band with known densities: two low-pass shapes, coherence 0.6 and a pure delay between them.
panto::rom::SlowSpectrum KnownBand() {
  panto::rom::SlowSpectrum band;
  const int bins = 51;  // 0.02 ... 1.02 cycles per metre
  band.frequency_per_m.resize(bins);
  band.density.resize(3, bins);
  for (int k = 0; k < bins; ++k) {
    const double f = 0.02 * (k + 1);
    const double gs = 4e-4 / (1 + std::pow(f / 0.2, 2)), gb = 2e-4 / (1 + std::pow(f / 0.1, 2));
    band.frequency_per_m(k) = f;
    band.density(0, k) = gs;
    band.density(1, k) = gb;
    band.density(2, k) = 0.6 * std::sqrt(gs * gb) * std::polar(1.0, 2 * kPi * f * kDelay);
  }
  return band;
}

}  // namespace

TEST(SlowBand, TheRealisationHasTheSpectrumItWasGiven) {
  const panto::rom::SlowSpectrum band = KnownBand();
  const double cut = 1.0;
  const panto::rom::SlowBandSeries series(band, cut, 3);
  ASSERT_FALSE(series.empty());
  // One whole period, sampled finely.
  const double period = panto::rom::SlowBandPeriodM(cut), ds = 0.05;
  EXPECT_EQ(period, 4096.0);
  const auto n = static_cast<size_t>(std::lround(period / ds));
  std::vector<double> s(n), b(n);
  for (size_t j = 0; j < n; ++j) {
    double out[2] = {0, 0};
    series.AddAt(static_cast<double>(j) * ds, out);
    s[j] = out[0];
    b[j] = out[1];
  }
  double mean_s = 0, mean_b = 0;
  for (size_t j = 0; j < n; ++j) {
    mean_s += s[j] / static_cast<double>(n);
    mean_b += b[j] / static_cast<double>(n);
  }
  double var_s = 0, var_b = 0, cov = 0;
  for (size_t j = 0; j < n; ++j) {
    var_s += (s[j] - mean_s) * (s[j] - mean_s) / static_cast<double>(n);
    var_b += (b[j] - mean_b) * (b[j] - mean_b) / static_cast<double>(n);
    cov += (s[j] - mean_s) * (b[j] - mean_b) / static_cast<double>(n);
  }
  const Eigen::Vector2d v = panto::rom::SlowBandVariance(band, cut);
  double expected_cov = 0;
  for (int k = 1; k / period < cut; ++k)
    expected_cov += panto::rom::SlowDensityAt(band, k / period)(0, 1).real() / period;
  // The strips' lines have fixed amplitudes: over a whole period their variance is exact but
  // for the B-spline's images (1e-4). The bracket's lines mix two random phases: on average.
  EXPECT_NEAR(var_s, v(0), 1e-3 * v(0));
  EXPECT_NEAR(var_b, v(1), 0.05 * v(1));
  EXPECT_NEAR(cov, expected_cov, 0.05 * std::abs(expected_cov) + 0.02 * std::sqrt(v(0) * v(1)));
  EXPECT_NEAR(mean_s, 0.0, 1e-12);
  // The densities and the delay, read back by Welch's estimate over 256 m segments.
  panto::WelchOptions w;
  w.segment_s = 256.0;
  const panto::CrossSpectrum cs = panto::WelchCrossSpectrum(s, b, ds, w);
  for (double f : {0.1, 0.25, 0.45}) {
    // The bins within +-0.05 of f, averaged: about 400 of the realisation's lines, whose
    // incoherent part (0.8 of the coherent's 0.6) leaves a phase error of about 0.07 rad.
    double gs = 0, gb = 0;
    std::complex<double> gsb = 0;
    int count = 0;
    for (size_t k = 0; k < cs.frequency_hz.size(); ++k)
      if (std::abs(cs.frequency_hz[k] - f) <= 0.05) {
        gs += cs.xx[k];
        gb += cs.yy[k];
        gsb += cs.xy[k];
        ++count;
      }
    ASSERT_GT(count, 5);
    const Eigen::Matrix2cd g = panto::rom::SlowDensityAt(band, f);
    EXPECT_NEAR(gs / count, g(0, 0).real(), 0.15 * g(0, 0).real()) << f;
    EXPECT_NEAR(gb / count, g(1, 1).real(), 0.15 * g(1, 1).real()) << f;
    EXPECT_NEAR(std::abs(gsb) / count, 0.6 * std::sqrt(g(0, 0).real() * g(1, 1).real()),
                0.15 * std::abs(g(0, 1)))
        << f;
    EXPECT_NEAR(std::arg(gsb), 2 * kPi * f * kDelay, 0.2) << f;
  }
  // Beyond the edge nothing: the band stops at the cut.
  size_t beyond = 0;
  double power_beyond = 0;
  for (size_t k = 0; k < cs.frequency_hz.size(); ++k)
    if (cs.frequency_hz[k] > 1.1 * cut) {
      power_beyond += cs.xx[k] * cs.resolution_hz;
      ++beyond;
    }
  ASSERT_GT(beyond, 0u);
  EXPECT_LT(power_beyond, 1e-3 * v(0));
}

TEST(SlowBand, AnEmptyBandGivesNothing) {
  const panto::rom::SlowBandSeries series(panto::rom::SlowSpectrum{}, 1.0, 1);
  EXPECT_TRUE(series.empty());
  double out[2] = {1.0, 2.0};
  series.AddAt(10.0, out);
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], 2.0);
  EXPECT_EQ(panto::rom::SlowBandVariance(panto::rom::SlowSpectrum{}, 1.0).norm(), 0.0);
}

TEST(SlowBand, RecordsPooledKeepTheFinestBins) {
  // A short record's coarse bins and a long record's fine ones, flat densities 1 and 3.
  panto::rom::SlowSpectrum coarse, fine;
  coarse.frequency_per_m = Eigen::VectorXd::LinSpaced(10, 0.1, 1.0);
  coarse.density = Eigen::MatrixXcd::Constant(3, 10, 1.0);
  fine.frequency_per_m = Eigen::VectorXd::LinSpaced(100, 0.01, 1.0);
  fine.density = Eigen::MatrixXcd::Constant(3, 100, 3.0);
  const panto::rom::SlowSpectrum pooled = panto::rom::AverageSlowBands({coarse, fine});
  ASSERT_EQ(pooled.frequency_per_m.size(), 100);
  EXPECT_EQ(pooled.frequency_per_m, fine.frequency_per_m);
  // Below the coarse record's first bin its density is held: the mean is 2 everywhere.
  for (Eigen::Index k = 0; k < 100; ++k) EXPECT_NEAR(pooled.density(0, k).real(), 2.0, 1e-12);
}
