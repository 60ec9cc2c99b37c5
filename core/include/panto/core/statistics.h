// Signal statistics of the kinds the paper's Tables 1-5 report, and the EN 50367 check.
#pragma once

#include <span>
#include <vector>

namespace panto {

// Population statistics (std divides by N, as a time average over the record does).
struct Statistics {
  double max = 0.0;
  double min = 0.0;
  double mean = 0.0;
  double std = 0.0;
};

// Precondition: `values` is not empty.
Statistics ComputeStatistics(std::span<const double> values);

// Root mean square; 0 for an empty record.
double Rms(std::span<const double> values);

// Frequency (Hz) of a signal sampled at times `t` from its upward crossings of its mean: the
// crossings less one over the time between the first and the last; 0 if fewer than three.
double CrossingFrequency(std::span<const double> t, std::span<const double> x);

// The same frequency with its standard error: the N periods between successive crossings taken
// as independent, the mean period's error is their sample std over sqrt(N), and the
// frequency's is that relative error times the frequency. For vortex shedding, whose phase
// wanders from period to period, this is the honest reading; for a signal whose crossings
// jitter about a fixed clock it overstates the error. All zero with fewer than three crossings.
struct CrossingFrequencyEstimate {
  double frequency_hz = 0;
  double std_error_hz = 0;
  int periods = 0;
};
CrossingFrequencyEstimate EstimateCrossingFrequency(std::span<const double> t,
                                                    std::span<const double> x);

// Standard error of the mean of a correlated record by batch means: the record is cut into
// `batches` consecutive equal batches (the last samples that do not fill one are left out),
// and the error is the sample std of the batch means over sqrt(batches). Honest for a
// signal whose correlation time is well below a batch, such as a shed-vortex lift over many
// periods; a plain std / sqrt(n) would claim far too small an error. Returns 0 for fewer
// samples than batches. Precondition: batches >= 2.
double BatchMeansStandardError(std::span<const double> values, int batches = 10);

// The contact-force statistics of EN 50317/50318 practice: the statistical extremes mean +- 3
// sigma, and the share of samples in which the strip has lost contact (force <= 0).
struct ContactForceStatistics {
  Statistics basic;
  double stat_max = 0.0;      // mean + 3 std
  double stat_min = 0.0;      // mean - 3 std
  double loss_percent = 0.0;  // samples with F <= 0, in percent of all samples
};

// Precondition: `force_n` is uniformly sampled and not empty.
ContactForceStatistics ComputeContactForceStatistics(std::span<const double> force_n);

// The contact force as EN 50317 and EN 50318 take it for statistics: low-pass filtered at
// `cutoff_hz` (20 Hz in the standards), here by a 4th-order Butterworth filter (two bilinear
// biquads) run forward and backward, so without phase lag and with the gain squared (-6 dB at
// the cut-off); the ends are padded by reflection to damp the start-up of the recursion.
// `dt_s` is the sampling interval. The mean is kept to rounding. Throws panto::Error for a
// cut-off at or above the Nyquist frequency.
std::vector<double> LowPassZeroPhase(std::span<const double> x, double dt_s, double cutoff_hz);

// EN 50367 (AC lines): the mean contact force must not exceed F_m = 0.00097 v^2 + 70 N with v
// in km/h, its standard deviation must not exceed 0.3 F_m, and the statistical minimum
// F_m - 3 sigma must stay positive (a contact force that the statistics expect to reach zero
// loses the wire). The paper prints 0.00094 but evaluates 195.712 N at 360 km/h, which is the
// 0.00097 of the standard. The standard also sets a lower curve of the mean at high speed; its
// coefficients could not be confirmed from the standard's text here (docs/verification.md), so
// the curve is the user's: F_min = a v^2 + b, checked when either coefficient is above zero.
struct En50367LowerCurve {
  double a_n_per_kmh2 = 0.0;  // >= 0
  double b_n = 0.0;           // >= 0
  bool set() const { return a_n_per_kmh2 > 0.0 || b_n > 0.0; }
};

struct En50367Check {
  double speed_kmh = 0.0;
  double fm_limit_n = 0.0;
  double fm_min_n = 0.0;  // the lower curve at the speed (0 when none is set)
  bool lower_checked = false;
  double sigma_limit_n = 0.0;
  double stat_min_n = 0.0;  // mean - 3 std
  bool mean_ok = false;     // at most fm_limit_n and, when checked, at least fm_min_n
  bool sigma_ok = false;
  bool stat_min_ok = false;
  bool pass = false;
};

double En50367MeanForceLimit(double speed_kmh);
En50367Check CheckEn50367(double speed_mps, const Statistics& contact_force,
                          const En50367LowerCurve& lower = {});

}  // namespace panto
