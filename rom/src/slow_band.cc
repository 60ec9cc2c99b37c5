// The surrogate's slow band (panto/rom/slow_band.h): Welch's cross spectra of the training
// records and their stationary Gaussian realisation.
#include "panto/rom/slow_band.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <random>

#include <fftw3.h>

#include "panto/core/error.h"
#include "panto/core/spectrum.h"

namespace panto::rom {

namespace {

using Complex = std::complex<double>;

// The three densities of a band at f (SlowDensityAt's rule).
Eigen::Vector3cd Interpolate(const SlowSpectrum& band, double f) {
  const Eigen::VectorXd& x = band.frequency_per_m;
  const Eigen::Index n = x.size();
  if (n == 0 || f > x(n - 1)) return Eigen::Vector3cd::Zero();
  if (f <= x(0)) return band.density.col(0);
  const Eigen::Index hi = std::upper_bound(x.data(), x.data() + n, f) - x.data();
  if (hi >= n) return band.density.col(n - 1);
  const double w = (f - x(hi - 1)) / (x(hi) - x(hi - 1));
  return (1.0 - w) * band.density.col(hi - 1) + w * band.density.col(hi);
}

// sinc(x) = sin(pi x) / (pi x).
double Sinc(double x) {
  return std::abs(x) < 1e-12 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
}

}  // namespace

SlowSpectrum EstimateSlowBand(const Eigen::VectorXd& air_m, const Eigen::MatrixXd& residual,
                              double cut_per_m, double segment_fraction) {
  const Eigen::Index n = residual.rows();
  PANTO_ASSERT(n >= 16 && residual.cols() == 2 && air_m.size() == n && cut_per_m > 0 &&
               segment_fraction > 0 && segment_fraction <= 1);
  const double ds = (air_m(n - 1) - air_m(0)) / static_cast<double>(n - 1);
  WelchOptions welch;
  welch.segment_s = segment_fraction * (air_m(n - 1) - air_m(0));
  const std::vector<double> s(residual.col(0).data(), residual.col(0).data() + n);
  const std::vector<double> b(residual.col(1).data(), residual.col(1).data() + n);
  const CrossSpectrum cs = WelchCrossSpectrum(s, b, ds, welch);
  size_t last = 1;
  while (last + 1 < cs.frequency_hz.size() && cs.frequency_hz[last] < cut_per_m) ++last;
  const auto bins = static_cast<Eigen::Index>(last);
  SlowSpectrum band;
  band.frequency_per_m.resize(bins);
  band.density.resize(3, bins);
  for (Eigen::Index k = 0; k < bins; ++k) {
    const auto i = static_cast<size_t>(k + 1);
    band.frequency_per_m(k) = cs.frequency_hz[i];
    band.density(0, k) = cs.xx[i];
    band.density(1, k) = cs.yy[i];
    band.density(2, k) = cs.xy[i];
  }
  return band;
}

SlowSpectrum AverageSlowBands(const std::vector<SlowSpectrum>& bands) {
  PANTO_ASSERT(!bands.empty());
  // On the finest bins (the longest record's), so that pooling a long record with short ones
  // keeps its resolution.
  SlowSpectrum out = bands.front();
  for (const SlowSpectrum& b : bands)
    if (b.frequency_per_m.size() > 0 &&
        (out.empty() || b.frequency_per_m(0) < out.frequency_per_m(0)))
      out = b;
  if (out.empty()) return out;
  out.density.setZero();
  for (const SlowSpectrum& b : bands)
    for (Eigen::Index k = 0; k < out.frequency_per_m.size(); ++k)
      out.density.col(k) +=
          Interpolate(b, out.frequency_per_m(k)) / static_cast<double>(bands.size());
  return out;
}

Eigen::Matrix2cd SlowDensityAt(const SlowSpectrum& band, double f_per_m) {
  const Eigen::Vector3cd g = Interpolate(band, f_per_m);
  Eigen::Matrix2cd m;
  m << g(0), g(2), std::conj(g(2)), g(1);
  return m;
}

double SlowBandPeriodM(double cut_per_m) { return kSlowKnots / (kSlowKnotsPerCycle * cut_per_m); }

Eigen::Vector2d SlowBandVariance(const SlowSpectrum& band, double cut_per_m) {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (band.empty() || !(cut_per_m > 0)) return v;
  const double period = SlowBandPeriodM(cut_per_m);
  for (int k = 1; k / period < cut_per_m; ++k) {
    const Eigen::Vector3cd g = Interpolate(band, k / period);
    v += Eigen::Vector2d(g(0).real(), g(1).real()) / period;
  }
  return v;
}

SlowBandSeries::SlowBandSeries(const SlowSpectrum& band, double cut_per_m, unsigned seed) {
  if (band.empty() || !(cut_per_m > 0)) return;
  const double period = SlowBandPeriodM(cut_per_m);
  const double h = period / kSlowKnots;  // metres of air between knots
  knots_per_m_ = 1.0 / h;
  constexpr int kBins = kSlowKnots / 2 + 1;
  fftw_complex* spectrum[2];
  double* series[2];
  fftw_plan plan[2];
  {
    const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    for (int b = 0; b < 2; ++b) {
      spectrum[b] = fftw_alloc_complex(kBins);
      series[b] = fftw_alloc_real(kSlowKnots);
      PANTO_ASSERT(spectrum[b] != nullptr && series[b] != nullptr, "fftw_alloc failed");
      plan[b] = fftw_plan_dft_c2r_1d(kSlowKnots, spectrum[b], series[b], FFTW_ESTIMATE);
      PANTO_ASSERT(plan[b] != nullptr, "fftw_plan_dft_c2r_1d failed");
    }
  }
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < kBins; ++k) spectrum[b][k][0] = spectrum[b][k][1] = 0.0;
  // Phases from a fixed generator and mapping, so that a seed gives the same series everywhere.
  std::mt19937_64 random(seed);
  auto phase = [&random] {
    return 2.0 * std::numbers::pi * static_cast<double>(random() >> 11) * 0x1.0p-53;
  };
  const double df = 1.0 / period;
  for (int k = 1; k / period < cut_per_m; ++k) {
    const double f = k / period;
    const Eigen::Matrix2cd g = SlowDensityAt(band, f);
    // The lower Cholesky factor of the Hermitian cross-spectral matrix.
    const double l00 = std::sqrt(std::max(0.0, g(0, 0).real()));
    const Complex l10 = l00 > 0 ? g(1, 0) / l00 : Complex(0.0);
    const double l11 = std::sqrt(std::max(0.0, g(1, 1).real() - std::norm(l10)));
    const Complex e0 = std::polar(1.0, phase()), e1 = std::polar(1.0, phase());
    // Each line's amplitude a (a cosine of 2|a|, variance 2|a|^2 = G df), divided by the
    // cubic B-spline's attenuation sinc^4(f h).
    const double scale = std::sqrt(0.5 * df) / std::pow(Sinc(f * h), 4);
    const Complex a[2] = {scale * l00 * e0, scale * (l10 * e0 + l11 * e1)};
    for (int b = 0; b < 2; ++b) {
      spectrum[b][k][0] = a[b].real();
      spectrum[b][k][1] = a[b].imag();
    }
  }
  // FFTW's c2r is the unnormalised inverse: x_j = sum_k Y_k e^(2 pi i j k / N) over the whole
  // Hermitian spectrum = 2 Re sum_(k > 0) a_k e^(2 pi i f_k s_j), the lines' sum at the knots.
  for (int b = 0; b < 2; ++b) fftw_execute(plan[b]);
  coefficients_.resize(2 * static_cast<size_t>(kSlowKnots));
  for (int j = 0; j < kSlowKnots; ++j)
    for (int b = 0; b < 2; ++b) coefficients_[2 * static_cast<size_t>(j) + b] = series[b][j];
  const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
  for (int b = 0; b < 2; ++b) {
    fftw_destroy_plan(plan[b]);
    fftw_free(spectrum[b]);
    fftw_free(series[b]);
  }
}

void SlowBandSeries::AddAt(double air_m, double out[2]) const {
  if (coefficients_.empty()) return;
  const double u = air_m * knots_per_m_;
  const double j = std::floor(u), t = u - j;
  // The periodic cubic B-spline: coefficients j-1 .. j+2 with its four cubic weights.
  const double t2 = t * t, t3 = t2 * t, r = 1.0 - t;
  const double w[4] = {r * r * r / 6.0, (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                       (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0, t3 / 6.0};
  constexpr std::int64_t kMask = kSlowKnots - 1;  // kSlowKnots is a power of two
  const auto first = static_cast<std::int64_t>(j) - 1;
  for (int i = 0; i < 4; ++i) {
    const auto knot = static_cast<size_t>((first + i) & kMask);
    out[0] += w[i] * coefficients_[2 * knot];
    out[1] += w[i] * coefficients_[2 * knot + 1];
  }
}

}  // namespace panto::rom
