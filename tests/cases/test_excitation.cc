// Prescribed panhead motion for the surrogates' training runs (panto/cases/excitation.h).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "panto/cases/excitation.h"
#include "panto/core/error.h"
#include "panto/core/io.h"

namespace fs = std::filesystem;

namespace {
constexpr int kStrip = static_cast<int>(panto::AeroBody::kStripSupport);
constexpr int kBracket = static_cast<int>(panto::AeroBody::kBracket);
}  // namespace

TEST(PrescribedMotion, MultisineHasItsLinesItsRmsAndStartsFromRest) {
  panto::ExcitationOptions o;  // 2-40 Hz every 2 Hz, 0.3 m/s RMS, 0.02 s ramp
  o.strip_velocity_rms_mps = 0.5;
  const panto::PrescribedMotion m(o);
  ASSERT_EQ(m.frequencies_hz().size(), 20u);
  EXPECT_DOUBLE_EQ(m.frequencies_hz().front(), 2.0);
  EXPECT_DOUBLE_EQ(m.frequencies_hz().back(), 40.0);
  const panto::AeroKinematics k0 = m.At(0.0);
  EXPECT_EQ(k0.z_m[kStrip], 0.0);
  EXPECT_EQ(k0.w_mps[kStrip], 0.0);
  // Over one period after the ramp the velocity's RMS is the one asked for (to the
  // trapezoid's accuracy on 10^4 points), and the velocity is the displacement's derivative.
  const int n = 10000;
  double sum2[2] = {0, 0}, worst = 0;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 + o.period_s * i / n, h = 1e-6;
    const panto::AeroKinematics k = m.At(t);
    sum2[0] += k.w_mps[kStrip] * k.w_mps[kStrip] / n;
    sum2[1] += k.w_mps[kBracket] * k.w_mps[kBracket] / n;
    const double dz = (m.At(t + h).z_m[kStrip] - m.At(t - h).z_m[kStrip]) / (2 * h);
    worst = std::max(worst, std::abs(dz - k.w_mps[kStrip]));
  }
  EXPECT_NEAR(std::sqrt(sum2[0]), 0.5, 1e-9);
  EXPECT_NEAR(std::sqrt(sum2[1]), 0.3, 1e-9);
  EXPECT_LT(worst, 1e-6);
  // Inside the ramp too (its derivative is part of the velocity).
  const double t = 0.01, h = 1e-7;
  EXPECT_NEAR((m.At(t + h).z_m[kBracket] - m.At(t - h).z_m[kBracket]) / (2 * h),
              m.At(t).w_mps[kBracket], 1e-6);
}

TEST(PrescribedMotion, ARecordedMotionIsTakenFromItsStartAndDifferentiated) {
  const std::string csv = (fs::temp_directory_path() / "panto_recorded_motion.csv").string();
  panto::Table t;
  t.Add("time_s", {0.0, 0.1, 0.2, 0.3});
  t.Add("strip_displacement_m", {0.05, 0.06, 0.08, 0.11});
  panto::WriteCsvAtomic(csv, t);
  panto::ExcitationOptions o;
  o.kind = panto::ExcitationKind::kCsv;
  o.csv_file = csv;
  o.ramp_s = 0.0;
  const panto::PrescribedMotion m(o);
  const panto::AeroKinematics k = m.At(0.1);
  EXPECT_NEAR(k.z_m[kStrip], 0.01, 1e-12);
  EXPECT_NEAR(k.z_m[kBracket], 0.01, 1e-12);        // no bracket column: it moves with the strip
  EXPECT_NEAR(k.w_mps[kStrip], 0.15, 1e-12);        // (0.08 - 0.05) / 0.2
  EXPECT_NEAR(m.At(1.0).z_m[kStrip], 0.06, 1e-12);  // held after the record's end
  EXPECT_EQ(m.At(1.0).w_mps[kStrip], 0.0);
  t.columns[0] = {0.0, 0.1, 0.1, 0.3};
  panto::WriteCsvAtomic(csv, t);
  EXPECT_THROW(panto::PrescribedMotion{o}, panto::Error);
  fs::remove(csv);
}

TEST(ExcitationOptions, RefuseABandWithoutLinesAndARampLongerThanTheRun) {
  panto::ExcitationOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.period_s = 0.01;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("no line (a multiple of 100 Hz)"), std::string::npos) << error;
  o = {};
  o.ramp_s = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("excitation.ramp_s"), std::string::npos) << error;
}
