// The DSA380 chain on a fixed base, free of the wire, undamped: its eigenfrequencies measured
// from the simulated signal agree with the eigen-solve and with the published values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "panto/cases/model_checks.h"
#include "panto/core/spectrum.h"
#include "passage_fixture.h"

namespace panto {
namespace {

using testing::PassageFixture;

// Zero crossings of a pure mode over many periods, sampled finely: the period is measured to
// far better than this; the budget is the integrator's phase error (rel_tol 1e-10).
constexpr double kModeFrequencyTolerance = 1e-5;  // relative, simulated vs eigen-solve
constexpr double kPublishedTolerance = 0.002;     // relative, against three printed digits
// A spectral peak of a 60 s record (resolution 1/60 Hz), refined by a parabola through the
// three highest bins of the Hann window: good to a few hundredths of a bin.
constexpr double kSpectralPeakTolerance = 0.003;  // relative

// The measurement is PantographModeFrequency (coupling/model_checks.h), which `panto verify`
// runs too.
TEST(FreeVibration, EachModeOscillatesAtItsEigenfrequency) {
  const double published[] = {0.0116, 6.558, 12.31};
  for (int mode = 0; mode < 3; ++mode) {
    const ModeFrequency f = PantographModeFrequency(mode);
    std::printf("mode %d: simulated %.6f Hz, eigen-solve %.6f Hz, published %.4g Hz\n", mode + 1,
                f.simulated_hz, f.eigen_hz, published[mode]);
    EXPECT_NEAR(f.simulated_hz, f.eigen_hz, kModeFrequencyTolerance * f.eigen_hz);
    EXPECT_NEAR(
        f.simulated_hz, published[mode],
        kPublishedTolerance * published[mode] + (mode == 0 ? 0.00005 : 0.0));  // 0.0116: 3 digits
  }
}

TEST(FreeVibration, SpectrumOfAnImpulseShowsTheUpperModes) {
  PassageFixture fx;
  fx.pantograph = PassageFixture::Undamped();
  fx.pantograph.static_uplift_n = 0.0;
  fx.with_catenary = false;
  fx.options.duration_s = 60.0;
  fx.options.output_dt_s = 1e-3;
  fx.options.initial_state = {0.01, 0.0, 0.0, 0.0, 0.0, 0.0};  // the head lifted by 1 cm
  PassageSeries s;
  ASSERT_TRUE(fx.Run(&s).ok());
  WelchOptions o;
  o.segment_s = 60.0;  // one Hann segment: the finest resolution
  const Spectrum sp = WelchPsd(s.strip_displacement_m, 1e-3, o);
  const auto f = LumpedPantograph(fx.pantograph).NaturalFrequenciesHz(0.0);
  for (int mode = 1; mode < 3; ++mode) {
    // The highest bin within 0.5 Hz of the mode, refined by a parabola in log power.
    size_t peak = 0;
    for (size_t k = 1; k + 1 < sp.density.size(); ++k)
      if (std::fabs(sp.frequency_hz[k] - f[mode]) < 0.5 &&
          (peak == 0 || sp.density[k] > sp.density[peak]))
        peak = k;
    const double a = std::log(sp.density[peak - 1]), b = std::log(sp.density[peak]),
                 c = std::log(sp.density[peak + 1]);
    const double measured =
        sp.frequency_hz[peak] + 0.5 * (a - c) / (a - 2 * b + c) * sp.resolution_hz;
    std::printf("spectral peak %d: %.5f Hz, eigen-solve %.5f Hz\n", mode + 1, measured, f[mode]);
    EXPECT_NEAR(measured, f[mode], kSpectralPeakTolerance * f[mode]);
  }
}

}  // namespace
}  // namespace panto
