// The surrogate's slow band: the broadband lift below the shedding's band, which the pantograph
// and catenary respond to, kept as its measured cross-spectral densities and run as one
// stationary Gaussian realisation of them.
//
// Why a spectrum and not lines: the slow lift of the full order is broadband and intermittent
// (the bracket's switching between its states). A few neutral lines of the same variance put
// that variance at single frequencies; one that falls near the pantograph's own resonance
// (about 3 Hz) drives it far harder than the spread-out forcing does (docs/rom.md, "The slow
// band"). The realisation is a sum of sines at every 1/P cycles per metre of air with random
// phases (the spectral representation of Shinozuka and Deodatis, 1991), the two bodies' lines
// correlated through the Cholesky factor of the 2 x 2 cross-spectral matrix, generated once by
// an inverse FFT and read back through a periodic cubic B-spline (smooth to second derivatives,
// for the integrator; its attenuation divided out of the spectrum).
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

// The slow band of the two bodies (strip+support, bracket): one-sided cross-spectral densities
// in m^4 per cycle per metre of air, at Welch's bins from the first above zero up to the first
// at or above the band's edge; empty = no slow band.
struct SlowSpectrum {
  Eigen::VectorXd frequency_per_m;
  Eigen::MatrixXcd density;  // 3 x bins: G_ss, G_bb (real), G_sb = 2 E[S conj(B)] / ...
  bool empty() const { return frequency_per_m.size() == 0; }
};

// Welch's estimate of a record's slow band: the two bodies' residual (N x 2, sampled at the
// metres of air `air_m`, taken as uniform at their mean spacing) in Hann segments of
// `segment_fraction` of the record, half overlapping.
SlowSpectrum EstimateSlowBand(const Eigen::VectorXd& air_m, const Eigen::MatrixXd& residual,
                              double cut_per_m, double segment_fraction);
// Several records of one trained speed averaged on the finest one's bins (each interpolated
// there by SlowDensityAt's rule).
SlowSpectrum AverageSlowBands(const std::vector<SlowSpectrum>& bands);

// The 2 x 2 cross-spectral matrix at f cycles per metre of air: linear between the bins, the
// first bin's below it (a stationary process's density is finite at zero), zero beyond the last.
Eigen::Matrix2cd SlowDensityAt(const SlowSpectrum& band, double f_per_m);

// The realisation's grid: knots every kSlowKnotsPerCycle-th of the band's shortest wavelength,
// kSlowKnots of them, so that it repeats every kSlowKnots / kSlowKnotsPerCycle / cut metres of
// air (4096 m for the default's edge of 1 cycle per metre).
inline constexpr int kSlowKnots = 16384;
inline constexpr double kSlowKnotsPerCycle = 4.0;
double SlowBandPeriodM(double cut_per_m);

// Each body's variance (m^4) in the realisation: the densities summed over its lines below the
// edge, every 1 / period.
Eigen::Vector2d SlowBandVariance(const SlowSpectrum& band, double cut_per_m);

// One realisation of a band.
class SlowBandSeries {
 public:
  SlowBandSeries() = default;
  // `seed` fixes the phases; an empty band or an edge <= 0 gives an empty series (zero).
  SlowBandSeries(const SlowSpectrum& band, double cut_per_m, unsigned seed);
  bool empty() const { return coefficients_.empty(); }
  // Adds both bodies' slow lift coefficients (m^2) at `air_m` metres of air to out[0], out[1].
  void AddAt(double air_m, double out[2]) const;

 private:
  double knots_per_m_ = 0;
  std::vector<double> coefficients_;  // the B-spline's, knot-major, both bodies
};

}  // namespace panto::rom
