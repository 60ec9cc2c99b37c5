#include "panto/vehicle/track_irregularity.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <random>

#include <fftw3.h>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/spectrum.h"

namespace panto {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// TB/T 3352-2014, vertical profile: S(f) = A / f^n (mm^2/(1/m)) piecewise between breakpoints
// (../shared/reference/track_and_vehicle.md).
double ChineseBallastlessVertical(double f) {
  static constexpr double kBreak[] = {0.0187, 0.0474, 0.1533};
  static constexpr double kA[] = {1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4};
  static constexpr double kN[] = {3.3891, 1.9271, 1.3643, 3.4516};
  int segment = 0;
  while (segment < 3 && f > kBreak[segment]) ++segment;
  return 1e-6 * kA[segment] / std::pow(f, kN[segment]);  // mm^2 -> m^2
}

// German high-speed vertical profile, S_v(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)
// (Omega^2 + Omega_c^2)) in m^2/(rad/m), returned per cycle/m.
double GermanVertical(double f, double a_v) {
  constexpr double kOmegaC = 0.8246, kOmegaR = 0.0206;
  const double omega = kTwoPi * f;
  const double s_omega =
      a_v * kOmegaC * kOmegaC /
      ((omega * omega + kOmegaR * kOmegaR) * (omega * omega + kOmegaC * kOmegaC));
  return kTwoPi * s_omega;
}

}  // namespace

const EnumNames<TrackSpectrumKind>& TrackSpectrumNames() {
  static const EnumNames<TrackSpectrumKind> names = {
      {TrackSpectrumKind::kChineseBallastless, "chinese_ballastless"},
      {TrackSpectrumKind::kGermanLow, "german_low"},
      {TrackSpectrumKind::kGermanHigh, "german_high"},
      {TrackSpectrumKind::kTable, "table"},
      {TrackSpectrumKind::kHarmonic, "harmonic"}};
  return names;
}

bool TrackOptions::IsValid(std::string* error) const {
  if (wavelength_max_m <= wavelength_min_m) {
    *error = "carbody.track.wavelength_max_m = " + FormatReal(wavelength_max_m) +
             ": must exceed carbody.track.wavelength_min_m = " + FormatReal(wavelength_min_m);
    return false;
  }
  if (grid_dx_m > wavelength_min_m / 8.0) {
    *error = "carbody.track.grid_dx_m = " + FormatReal(grid_dx_m) +
             ": must be at most wavelength_min_m / 8 = " + FormatReal(wavelength_min_m / 8.0) +
             " (8 points per shortest wavelength)";
    return false;
  }
  if (spectrum == TrackSpectrumKind::kTable && table_file.empty()) {
    *error = "carbody.track.table_file: required when carbody.track.spectrum = table";
    return false;
  }
  return true;
}

void BindKeys(KeySchema& schema, const std::string& p, TrackOptions* o) {
  schema.Choice(p + "spectrum", &o->spectrum, TrackSpectrumNames(),
                "vertical track irregularity spectrum");
  schema.Real(p + "wavelength_min_m", &o->wavelength_min_m, "m", Range::Positive(),
              "shortest wavelength synthesised");
  schema.Real(p + "wavelength_max_m", &o->wavelength_max_m, "m", Range::Positive(),
              "longest wavelength synthesised");
  schema.Integer(p + "seed", &o->seed, Range::AtLeast(0),
                 "seed of the random phases (same seed, same profile)");
  schema.Real(p + "grid_dx_m", &o->grid_dx_m, "m", Range::Positive(),
              "synthesis grid spacing (at most wavelength_min_m / 8)");
  schema.Path(p + "table_file", &o->table_file,
              "table: CSV of frequency_per_m and psd_m2_per_per_m (one-sided S(f))");
  schema.Real(p + "harmonic_amplitude_m", &o->harmonic_amplitude_m, "m", Range::NonNegative(),
              "harmonic: amplitude of eta = a cos(2 pi x / wavelength)");
  schema.Real(p + "harmonic_wavelength_m", &o->harmonic_wavelength_m, "m", Range::Positive(),
              "harmonic: wavelength");
}

TrackSpectrum::TrackSpectrum(const TrackOptions& options) : options_(options) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), error);
  if (options.spectrum != TrackSpectrumKind::kTable) return;
  const Table t = ReadCsv(options.table_file);
  const auto& f = t.Column("frequency_per_m", options.table_file);
  const auto& s = t.Column("psd_m2_per_per_m", options.table_file);
  PANTO_CHECK(f.size() >= 2, options.table_file, ": needs at least 2 rows");
  for (size_t i = 0; i < f.size(); ++i) {
    PANTO_CHECK(f[i] > 0 && s[i] > 0, options.table_file, ": row ", i + 2,
                ": frequency and density must be > 0 (log-log interpolation)");
    table_log_f_.push_back(std::log(f[i]));
    table_log_s_.push_back(std::log(s[i]));
  }
  // Validates the increasing abscissa and names the file if not.
  LinearSignal(table_log_f_, table_log_s_, options.table_file);
  const double f_lo = 1.0 / options.wavelength_max_m, f_hi = 1.0 / options.wavelength_min_m;
  PANTO_CHECK(f.front() <= f_lo * (1 + 1e-9) && f.back() >= f_hi * (1 - 1e-9), options.table_file,
              ": covers f in [", FormatReal(f.front()), ", ", FormatReal(f.back()),
              "] 1/m but the band needs [", FormatReal(f_lo), ", ", FormatReal(f_hi), "]");
}

double TrackSpectrum::Density(double f) const {
  switch (options_.spectrum) {
    case TrackSpectrumKind::kChineseBallastless:
      return ChineseBallastlessVertical(f);
    case TrackSpectrumKind::kGermanLow:
      return GermanVertical(f, 4.032e-7);
    case TrackSpectrumKind::kGermanHigh:
      return GermanVertical(f, 1.080e-6);
    case TrackSpectrumKind::kTable: {
      const double lf = std::log(f);
      const size_t i = FindInterval(table_log_f_, lf);
      const double s = (lf - table_log_f_[i]) / (table_log_f_[i + 1] - table_log_f_[i]);
      return std::exp(table_log_s_[i] + s * (table_log_s_[i + 1] - table_log_s_[i]));
    }
    case TrackSpectrumKind::kHarmonic:
      return 0.0;  // a line, not a density
  }
  return 0.0;
}

double TrackSpectrum::Variance(double f_lo, double f_hi) const {
  if (options_.spectrum == TrackSpectrumKind::kHarmonic)
    return 0.5 * options_.harmonic_amplitude_m * options_.harmonic_amplitude_m;
  // Simpson's rule in u = ln f: integral of S(f) f du.
  constexpr int kPanels = 4000;
  const double a = std::log(f_lo), b = std::log(f_hi), h = (b - a) / kPanels;
  double sum = 0.0;
  for (int i = 0; i <= kPanels; ++i) {
    const double f = std::exp(a + i * h);
    const double w = (i == 0 || i == kPanels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * Density(f) * f;
  }
  return sum * h / 3.0;
}

std::string TrackSpectrum::name() const { return NameOf(TrackSpectrumNames(), options_.spectrum); }

TrackProfile::TrackProfile(const TrackOptions& options, double x_begin_m, double x_end_m)
    : spectrum_(options) {
  PANTO_ASSERT(x_end_m > x_begin_m);
  const double f_lo = 1.0 / options.wavelength_max_m, f_hi = 1.0 / options.wavelength_min_m;
  target_variance_ = spectrum_.Variance(f_lo, f_hi);
  if (options.spectrum == TrackSpectrumKind::kHarmonic) {
    harmonic_ = true;
    harmonic_k_ = kTwoPi / options.harmonic_wavelength_m;
    harmonic_a_ = options.harmonic_amplitude_m;
    synthesised_variance_ = target_variance_;
    return;
  }
  // Grid: a power of two of points, anchored at x = 0 of the line and periodic, at least
  // 2^17 points (6.5 km at 0.05 m: df fine enough that the sum of S df matches the integral
  // of the steep long-wavelength end to 0.1 %) and at least twice the stretch, so that the
  // profile never repeats within a run and the same seed gives the same rail whatever the
  // run's start, length or lead-in.
  const double needed = 2.0 * (x_end_m - x_begin_m);
  int n = 1 << 17;
  while (n * options.grid_dx_m < needed) n *= 2;
  period_m_ = n * options.grid_dx_m;
  const double length = n * options.grid_dx_m, df = 1.0 / length;

  fftw_complex* spectrum = fftw_alloc_complex(static_cast<size_t>(n / 2 + 1));
  fftw_complex* slope_spectrum = fftw_alloc_complex(static_cast<size_t>(n / 2 + 1));
  double* eta = fftw_alloc_real(static_cast<size_t>(n));
  double* slope = fftw_alloc_real(static_cast<size_t>(n));
  std::mt19937_64 rng(static_cast<std::uint64_t>(options.seed));
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  for (int k = 0; k <= n / 2; ++k) {
    const double f = k * df;
    // Draw a phase for every bin, in the band or not, so a band change does not reshuffle
    // the phases of the harmonics that stay.
    const double phi = phase(rng);
    double amplitude = 0.0;
    if (f >= f_lo && f <= f_hi && k < n / 2) amplitude = std::sqrt(2.0 * spectrum_.Density(f) * df);
    synthesised_variance_ += 0.5 * amplitude * amplitude;
    // c2r computes sum_k X_k e^{2 pi i j k / n} over the full Hermitian spectrum, i.e.
    // X_0 + 2 Re sum_{k>0} X_k e^{...}: X_k = A/2 e^{i phi} gives sum A cos(2 pi f_k x + phi).
    spectrum[k][0] = 0.5 * amplitude * std::cos(phi);
    spectrum[k][1] = 0.5 * amplitude * std::sin(phi);
    // d/dx multiplies by i 2 pi f.
    const double w = kTwoPi * f;
    slope_spectrum[k][0] = -w * spectrum[k][1];
    slope_spectrum[k][1] = w * spectrum[k][0];
  }
  fftw_plan p1, p2;
  {
    const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    p1 = fftw_plan_dft_c2r_1d(n, spectrum, eta, FFTW_ESTIMATE);
    p2 = fftw_plan_dft_c2r_1d(n, slope_spectrum, slope, FFTW_ESTIMATE);
  }
  PANTO_ASSERT(p1 != nullptr && p2 != nullptr, "fftw_plan_dft_c2r_1d failed for n = ", n);
  fftw_execute(p1);
  fftw_execute(p2);
  // One whole period, closed by repeating the first point at x = L.
  std::vector<double> d;
  x_.reserve(n + 1);
  eta_.reserve(n + 1);
  d.reserve(n + 1);
  for (int j = 0; j <= n; ++j) {
    x_.push_back(j * options.grid_dx_m);
    eta_.push_back(eta[j % n]);
    d.push_back(slope[j % n]);
  }
  {
    const std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    fftw_destroy_plan(p1);
    fftw_destroy_plan(p2);
  }
  fftw_free(spectrum);
  fftw_free(slope_spectrum);
  fftw_free(eta);
  fftw_free(slope);
  signal_ = HermiteSignal(x_, eta_, std::move(d), "track profile");
}

void TrackProfile::Evaluate(double x_m, double* eta_m, double* slope) const {
  if (harmonic_) {
    *eta_m = harmonic_a_ * std::cos(harmonic_k_ * x_m);
    *slope = -harmonic_a_ * harmonic_k_ * std::sin(harmonic_k_ * x_m);
    return;
  }
  // The synthesised profile is periodic over the grid: wrap x into [0, L).
  signal_.Evaluate(x_m - period_m_ * std::floor(x_m / period_m_), eta_m, slope);
}

double TrackProfile::Height(double x_m) const {
  double eta, slope;
  Evaluate(x_m, &eta, &slope);
  return eta;
}

}  // namespace panto
