// Welch's averaged-periodogram estimate of a one-sided power spectral density, on FFTW.
#pragma once

#include <complex>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "panto/core/keys.h"

namespace panto {

enum class Window { kRectangular, kHann, kHamming };
const EnumNames<Window>& WindowNames();

struct WelchOptions {
  // Segment length, s. A segment longer than the record is cut to the record (one segment).
  double segment_s = 2.0;
  // Fraction of a segment shared with the next one, in [0, 1).
  double overlap = 0.5;
  Window window = Window::kHann;
  // Remove each segment's mean before the transform (the mean otherwise floods the lowest bins).
  bool detrend_mean = true;

  bool IsValid(std::string* error) const;
};

struct Spectrum {
  std::vector<double> frequency_hz;  // 0, df, ..., fs/2
  std::vector<double> density;       // one-sided, unit^2/Hz: sum(density) * df = mean square
  int segments = 0;
  double resolution_hz = 0.0;
};

// Preconditions: dt_s > 0, options.IsValid(), x.size() >= 2.
// The density is scaled so that, for a rectangular window and one segment, Parseval's identity
// sum(density) * df = mean(x^2) holds to round-off; other windows preserve it on average.
Spectrum WelchPsd(std::span<const double> x, double dt_s, const WelchOptions& options);

// The one-sided cross-spectral densities of two records of one sampling, by the same segments
// and windows: xx and yy are WelchPsd's densities, xy = 2 E[X conj(Y)] / (fs sum w^2), so that
// sum(Re xy) * df is the covariance of x and y (Parseval's identity for one rectangular segment).
struct CrossSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> xx, yy;
  std::vector<std::complex<double>> xy;
  int segments = 0;
  double resolution_hz = 0.0;
};
// Preconditions: those of WelchPsd, x.size() == y.size().
CrossSpectrum WelchCrossSpectrum(std::span<const double> x, std::span<const double> y, double dt_s,
                                 const WelchOptions& options);

// FFTW's planner is not thread-safe (plans may be executed from any thread, but made and
// destroyed one at a time): every plan in panto is made and destroyed under this lock, so that
// runs on a sweep's threads may compute spectra and track irregularities at once.
std::mutex& FftwPlannerMutex();

// The frequencies of the local maxima of a spectrum above `f_min`, strongest first, at most
// `count` of them.
std::vector<double> DominantFrequencies(const Spectrum& s, double f_min, size_t count);

// The frequency of the highest peak of a signal sampled at times `t` (uniformly), from Welch's
// estimate with segments of two thirds of the record and half overlap; 0 for a record shorter
// than 16 samples or a flat one.
double DominantFrequency(std::span<const double> t, std::span<const double> x);

}  // namespace panto
