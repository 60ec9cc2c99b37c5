// The articulated pantograph: loop closure, energy, the static characteristic by virtual
// work, the linearisation against small-amplitude free vibration, the equivalent chain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "panto/cases/model_checks.h"
#include "panto/catenary/catenary.h"
#include "panto/core/error.h"
#include "panto/coupling/passage.h"
#include "panto/multibody/articulated_pantograph.h"
#include "panto/multibody/lumped_pantograph.h"
#include "passage_fixture.h"

namespace panto {
namespace {

constexpr double kLoopClosureTolerance_m = 1e-9;  // the bound
constexpr double kVirtualWorkTolerance = 1e-6;    // relative; central differences of 1e-6 rad
constexpr double kFrequencyTolerance = 2e-3;      // relative; 1e-4 rad amplitude
constexpr double kEnergyTolerance = 1e-6;         // of the oscillation energy, rel_tol 1e-10

using testing::ConstantWire;

ArticulatedOptions Undamped() {
  ArticulatedOptions o;
  o.pivot_damping_nms_per_rad = 0.0;
  o.head_damping_ns_per_m = 0.0;
  o.bar_drag = false;
  return o;
}

struct PassageRun {
  PassageSeries series;
  PassageSummary summary;
};

PassageRun Passage(const ArticulatedPantograph& p, const CatenaryOptions& wire, double duration,
                   double dt, std::vector<double> initial = {}) {
  const Catenary c(wire);
  const NoAeroLoads aero;
  const FixedBase base;
  AirOptions air;
  const OpenAirFlow inflow(air, 100.0);
  PassageOptions o;
  o.duration_s = duration;
  o.output_dt_s = dt;
  o.integrator.rel_tol = 1e-10;
  o.integrator.abs_tol = 1e-12;
  o.initial_state = std::move(initial);
  PassageRun r;
  r.summary = SimulatePassage({&p, &c, &aero, &base, &inflow}, o, &r.series);
  return r;
}

TEST(Articulated, LoopClosureHoldsOverARun) {
  const ArticulatedPantograph p(ArticulatedOptions{}, 70.0);
  const PassageRun r = Passage(p, CatenaryOptions{}, 8.0, 1e-3);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  double worst = 0.0, lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < r.series.size(); ++i) {
    const double alpha = r.series.state[i * 4];
    lo = std::min(lo, alpha), hi = std::max(hi, alpha);
    const auto j = p.JointsAt(alpha);
    worst = std::max(worst, std::fabs((j.P - j.G).norm() - p.lower_rod_length_m()));
    worst = std::max(worst, std::fabs((j.B - j.Q).norm() - p.upper_rod_length_m()));
    worst = std::max(worst, std::fabs((j.K - j.O).norm() - 1.6));
  }
  std::printf("loop closure over 8 s (lower arm %.3f to %.3f deg): worst %.2e m\n",
              lo * 180 / std::numbers::pi, hi * 180 / std::numbers::pi, worst);
  EXPECT_LT(worst, kLoopClosureTolerance_m);
}

TEST(Articulated, UndampedEnergyIsConserved) {
  const ArticulatedPantograph p(Undamped(), 70.0);
  // On a constant, undamped wire, started 1 cm above its static state.
  RoofMotion roof;
  InflowState still;
  std::vector<double> s0 = p.StaticState(7000.0, 0.0, AeroForces{}, roof, still);
  s0[0] += 0.004;
  const PassageRun r = Passage(p, ConstantWire(0.0), 4.0, 1e-3, s0);
  ASSERT_TRUE(r.summary.ok()) << r.summary.message;
  auto energy = [&](size_t i) {
    const double* s = &r.series.state[i * 4];
    const double u = p.StripHeight(s, roof);
    return p.KineticEnergy(s) + p.PotentialEnergy(s) + (u > 0 ? 0.5 * 7000.0 * u * u : 0.0);
  };
  double drift = 0.0, swing = 0.0;
  for (size_t i = 0; i < r.series.size(); ++i) {
    drift = std::max(drift, std::fabs(energy(i) - energy(0)));
    swing = std::max(swing, p.KineticEnergy(&r.series.state[i * 4]));
  }
  std::printf("articulated, undamped, 4 s: energy drift %.2e J for %.3f J of motion\n", drift,
              swing);
  EXPECT_GT(swing, 0.05);
  EXPECT_LT(drift, kEnergyTolerance * swing * 100);  // 1e-4 of the motion's energy
}

// The measurement is ArticulatedStaticCharacteristic (coupling/model_checks.h), which `panto
// verify` runs too.
TEST(Articulated, StaticCharacteristicMatchesVirtualWork) {
  std::printf("static uplift against height (the pantograph's characteristic):\n");
  for (const UpliftPoint& u : ArticulatedStaticCharacteristic()) {
    std::printf("  strip at %.4f m: %.4f N (model), %.4f N (virtual work)\n", u.strip_height_m,
                u.model_n, u.virtual_work_n);
    EXPECT_NEAR(u.model_n, u.virtual_work_n, kVirtualWorkTolerance * std::fabs(u.model_n));
  }
  const ArticulatedOptions o;
  const ArticulatedPantograph p(o, 70.0);
  EXPECT_NEAR(p.StaticUplift(p.working_angle_rad()), 70.0, 1e-9);
  EXPECT_NEAR(p.StaticHeight(p.working_angle_rad()), o.working_height_m, 1e-9);
}

TEST(Articulated, LinearisedFrequenciesMatchSmallFreeVibration) {
  const ArticulatedPantograph p(Undamped(), 70.0);
  const auto lin = p.Linearise(7000.0);
  // Each mode alone, 1e-4 rad of lower-arm amplitude, on the constant undamped wire.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(lin.stiffness, lin.mass);
  RoofMotion roof;
  const std::vector<double> rest = p.StaticState(7000.0, 0.0, AeroForces{}, roof, InflowState{});
  for (int m = 0; m < 2; ++m) {
    const Eigen::Vector2d shape =
        eig.eigenvectors().col(m) / eig.eigenvectors().col(m).cwiseAbs().maxCoeff();
    const double scale = m == 0 ? 1e-4 : 2e-5;
    std::vector<double> s0 = {rest[0] + scale * shape(0), rest[1] + scale * shape(1), 0.0, 0.0};
    const double f = lin.frequencies_hz[m];
    const PassageRun r = Passage(p, ConstantWire(0.0), 20.0 / f, 1.0 / (400.0 * f), s0);
    ASSERT_TRUE(r.summary.ok()) << r.summary.message;
    // Zero crossings of the strip's motion about its mean.
    const auto& u = r.series.strip_displacement_m;
    double mean = 0.0;
    for (double v : u) mean += v / static_cast<double>(u.size());
    std::vector<double> c;
    for (size_t i = 1; i < u.size(); ++i)
      if (u[i - 1] < mean && u[i] >= mean)
        c.push_back(r.series.time_s[i - 1] + (r.series.time_s[i] - r.series.time_s[i - 1]) *
                                                 (mean - u[i - 1]) / (u[i] - u[i - 1]));
    ASSERT_GE(c.size(), 10u);
    const double measured = static_cast<double>(c.size() - 1) / (c.back() - c.front());
    std::printf("mode %d: linearised %.5f Hz, small free vibration %.5f Hz\n", m + 1, f, measured);
    EXPECT_NEAR(measured, f, kFrequencyTolerance * f);
  }
}

TEST(Articulated, EquivalentChainHasTheLinearisedFrequencies) {
  // The chain in vertical coordinates and the linkage in (alpha, z_s), both linearised at the
  // working point: the same system, so the same frequencies.
  const ArticulatedPantograph p(ArticulatedOptions{}, 70.0);
  const auto lin = p.Linearise();
  const LumpedPantograph chain(lin.equivalent);
  const auto f = chain.NaturalFrequenciesHz(0.0);
  std::printf(
      "equivalent chain: masses %.4f, %.4f kg; stiffnesses %.1f, %.3f N/m; free "
      "%.5f, %.5f Hz (linkage %.5f, %.5f Hz)\n",
      chain.options().masses_kg[0], chain.options().masses_kg[1],
      chain.options().stiffnesses_n_per_m[0], chain.options().stiffnesses_n_per_m[1], f[0], f[1],
      lin.frequencies_hz[0], lin.frequencies_hz[1]);
  EXPECT_NEAR(f[0], lin.frequencies_hz[0], 1e-6 * lin.frequencies_hz[0]);
  EXPECT_NEAR(f[1], lin.frequencies_hz[1], 1e-6 * lin.frequencies_hz[1]);
}

TEST(Articulated, EquivalentChainOnTheWireGivesTheLinkagesContactForce) {
  // Cross-model: the paper's no-wind passage with the linkage, and with its equivalent chain.
  // The chain is the linkage linearised at its working height, so the contact force must come
  // out nearly the same (the linkage's characteristic is nearly flat over the wire's motion).
  const ArticulatedPantograph linkage(ArticulatedOptions{}, 70.0);
  const LumpedPantograph chain(linkage.Linearise().equivalent);
  const Catenary wire{CatenaryOptions{}};
  const NoAeroLoads aero;
  const FixedBase base;
  AirOptions air;
  const OpenAirFlow inflow(air, 100.0);
  PassageOptions o;
  o.duration_s = 8.0;
  o.output_dt_s = 5e-4;
  PassageSeries a, b;
  ArticulatedOptions no_drag;
  no_drag.bar_drag = false;
  const ArticulatedPantograph still_air(no_drag, 70.0);
  ASSERT_TRUE(SimulatePassage({&still_air, &wire, &aero, &base, &inflow}, o, &a).ok());
  ASSERT_TRUE(SimulatePassage({&chain, &wire, &aero, &base, &inflow}, o, &b).ok());
  auto stats = [](const std::vector<double>& v, double* mean, double* std) {
    *mean = 0;
    for (double x : v) *mean += x / static_cast<double>(v.size());
    *std = 0;
    for (double x : v) *std += (x - *mean) * (x - *mean) / static_cast<double>(v.size());
    *std = std::sqrt(*std);
  };
  double ma, sa, mb, sb;
  stats(a.contact_force_n, &ma, &sa);
  stats(b.contact_force_n, &mb, &sb);
  std::printf("contact force, linkage: mean %.3f N, std %.3f N; equivalent chain: %.3f N, %.3f N\n",
              ma, sa, mb, sb);
  EXPECT_NEAR(mb, ma, 0.5);
  EXPECT_NEAR(sb, sa, 0.01 * sa);
}

TEST(Articulated, UnreachableWorkingHeightIsRefused) {
  ArticulatedOptions o;
  o.working_height_m = 6.0;
  try {
    ArticulatedPantograph p(o, 70.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pantograph.articulated.working_height_m = 6"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace panto
