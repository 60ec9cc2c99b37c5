#include "panto/core/spectrum.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fftw3.h>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto {

const EnumNames<Window>& WindowNames() {
  static const EnumNames<Window> names = {{Window::kHann, "hann"},
                                          {Window::kHamming, "hamming"},
                                          {Window::kRectangular, "rectangular"}};
  return names;
}

bool WelchOptions::IsValid(std::string* error) const {
  if (!(segment_s > 0.0)) {
    *error = "segment_s = " + FormatReal(segment_s) + ": must be > 0";
    return false;
  }
  if (!(overlap >= 0.0 && overlap < 1.0)) {
    *error = "overlap = " + FormatReal(overlap) + ": must be in [0, 1)";
    return false;
  }
  return true;
}

std::mutex& FftwPlannerMutex() {
  static std::mutex m;
  return m;
}

namespace {
// Owns an FFTW plan and its aligned buffers.
class RealFft {
 public:
  explicit RealFft(int n) : n_(n) {
    in_ = fftw_alloc_real(static_cast<size_t>(n));
    out_ = fftw_alloc_complex(static_cast<size_t>(n / 2 + 1));
    PANTO_ASSERT(in_ != nullptr && out_ != nullptr, "fftw_alloc failed");
    const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    plan_ = fftw_plan_dft_r2c_1d(n, in_, out_, FFTW_ESTIMATE);
    PANTO_ASSERT(plan_ != nullptr, "fftw_plan_dft_r2c_1d failed for n = ", n);
  }
  ~RealFft() {
    {
      const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
      fftw_destroy_plan(plan_);
    }
    fftw_free(in_);
    fftw_free(out_);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;
  double* in() { return in_; }
  const fftw_complex* Execute() {
    fftw_execute(plan_);
    return out_;
  }

 private:
  int n_;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
};
}  // namespace

namespace {
// Welch's segments of a record: their length, stride, window and the density's scale.
struct WelchSegments {
  int n = 0, step = 0, bins = 0, count = 0;
  std::vector<double> window;
  double denominator = 0;  // density = |X|^2 / denominator (one-sided factor aside)
  double resolution_hz = 0;

  WelchSegments(int n_total, double dt_s, const WelchOptions& options) {
    std::string error;
    PANTO_ASSERT(options.IsValid(&error), error);
    PANTO_ASSERT(dt_s > 0.0 && n_total >= 2);
    n = std::clamp(static_cast<int>(std::lround(options.segment_s / dt_s)), 2, n_total);
    step = std::max(1, static_cast<int>(std::lround(n * (1.0 - options.overlap))));
    window.assign(static_cast<size_t>(n), 1.0);
    for (int i = 0; i < n; ++i) {
      const double phase = 2.0 * std::numbers::pi * i / n;  // periodic form: exact for Welch sums
      if (options.window == Window::kHann) window[i] = 0.5 - 0.5 * std::cos(phase);
      if (options.window == Window::kHamming) window[i] = 0.54 - 0.46 * std::cos(phase);
    }
    double s2 = 0.0;
    for (double v : window) s2 += v * v;
    bins = n / 2 + 1;
    const double fs = 1.0 / dt_s;
    denominator = fs * s2;
    resolution_hz = fs / n;
    for (int start = 0; start + n <= n_total; start += step) ++count;
  }
  // One-sided: every bin but DC and (for even n) Nyquist carries its negative twin.
  double OneSided(int k) const { return k == 0 || (n % 2 == 0 && k == n / 2) ? 1.0 : 2.0; }
  // The windowed segment starting at `start` into fft.in(), its mean removed if asked.
  void Load(std::span<const double> x, int start, bool detrend, RealFft& fft) const {
    double mean = 0.0;
    if (detrend) {
      for (int i = 0; i < n; ++i) mean += x[start + i];
      mean /= n;
    }
    for (int i = 0; i < n; ++i) fft.in()[i] = (x[start + i] - mean) * window[i];
  }
};
}  // namespace

Spectrum WelchPsd(std::span<const double> x, double dt_s, const WelchOptions& options) {
  const WelchSegments seg(static_cast<int>(x.size()), dt_s, options);
  Spectrum spectrum;
  spectrum.resolution_hz = seg.resolution_hz;
  spectrum.frequency_hz.resize(static_cast<size_t>(seg.bins));
  spectrum.density.assign(static_cast<size_t>(seg.bins), 0.0);
  for (int k = 0; k < seg.bins; ++k) spectrum.frequency_hz[k] = k * seg.resolution_hz;
  RealFft fft(seg.n);
  for (int j = 0; j < seg.count; ++j) {
    seg.Load(x, j * seg.step, options.detrend_mean, fft);
    const fftw_complex* X = fft.Execute();
    for (int k = 0; k < seg.bins; ++k)
      spectrum.density[k] +=
          seg.OneSided(k) * (X[k][0] * X[k][0] + X[k][1] * X[k][1]) / seg.denominator;
  }
  spectrum.segments = seg.count;
  for (double& d : spectrum.density) d /= seg.count;
  return spectrum;
}

CrossSpectrum WelchCrossSpectrum(std::span<const double> x, std::span<const double> y, double dt_s,
                                 const WelchOptions& options) {
  PANTO_ASSERT(x.size() == y.size());
  const WelchSegments seg(static_cast<int>(x.size()), dt_s, options);
  CrossSpectrum cs;
  cs.resolution_hz = seg.resolution_hz;
  cs.segments = seg.count;
  cs.frequency_hz.resize(static_cast<size_t>(seg.bins));
  for (int k = 0; k < seg.bins; ++k) cs.frequency_hz[k] = k * seg.resolution_hz;
  cs.xx.assign(static_cast<size_t>(seg.bins), 0.0);
  cs.yy.assign(static_cast<size_t>(seg.bins), 0.0);
  cs.xy.assign(static_cast<size_t>(seg.bins), {0.0, 0.0});
  RealFft fx(seg.n), fy(seg.n);
  for (int j = 0; j < seg.count; ++j) {
    seg.Load(x, j * seg.step, options.detrend_mean, fx);
    seg.Load(y, j * seg.step, options.detrend_mean, fy);
    const fftw_complex* X = fx.Execute();
    const fftw_complex* Y = fy.Execute();
    for (int k = 0; k < seg.bins; ++k) {
      // As WelchPsd sums, so that xx and yy are its densities to the bit.
      cs.xx[k] += seg.OneSided(k) * (X[k][0] * X[k][0] + X[k][1] * X[k][1]) / seg.denominator;
      cs.yy[k] += seg.OneSided(k) * (Y[k][0] * Y[k][0] + Y[k][1] * Y[k][1]) / seg.denominator;
      cs.xy[k] += seg.OneSided(k) * std::complex<double>(X[k][0], X[k][1]) *
                  std::complex<double>(Y[k][0], -Y[k][1]) / seg.denominator;
    }
  }
  for (int k = 0; k < seg.bins; ++k) {
    cs.xx[k] /= seg.count;
    cs.yy[k] /= seg.count;
    cs.xy[k] /= static_cast<double>(seg.count);
  }
  return cs;
}

std::vector<double> DominantFrequencies(const Spectrum& s, double f_min, size_t count) {
  std::vector<std::pair<double, double>> peaks;
  for (size_t k = 1; k + 1 < s.density.size(); ++k)
    if (s.frequency_hz[k] >= f_min && s.density[k] > s.density[k - 1] &&
        s.density[k] >= s.density[k + 1])
      peaks.emplace_back(s.density[k], s.frequency_hz[k]);
  std::sort(peaks.rbegin(), peaks.rend());
  std::vector<double> f;
  for (size_t i = 0; i < std::min(count, peaks.size()); ++i) f.push_back(peaks[i].second);
  return f;
}

double DominantFrequency(std::span<const double> t, std::span<const double> x) {
  if (x.size() < 16 || t.back() <= t.front()) return 0;
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  WelchOptions w;
  w.segment_s = 0.67 * (t.back() - t.front());
  const Spectrum s = WelchPsd(x, dt, w);
  size_t best = 0;
  for (size_t k = 1; k < s.density.size(); ++k)
    if (s.density[k] > s.density[best] || best == 0) best = k;
  return best > 0 && s.density[best] > 0 ? s.frequency_hz[best] : 0.0;
}

}  // namespace panto
