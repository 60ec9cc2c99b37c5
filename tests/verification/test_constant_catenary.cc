// On a catenary of constant stiffness with no unevenness: the steady contact force equals the
// static uplift, and without damping the total energy is conserved to the integrator tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "panto/cases/model_checks.h"
#include "passage_fixture.h"

namespace panto {
namespace {

using testing::PassageFixture;

using testing::ConstantWire;

// The measurement is SteadyContactOnAConstantWire (coupling/model_checks.h), which `panto
// verify` runs too.
TEST(ConstantCatenary, SteadyContactForceEqualsTheStaticUplift) {
  const SteadyContact c = SteadyContactOnAConstantWire();
  std::printf("steady contact force %.9f N, static uplift less k3*y3 %.9f N (F0 = 70 N)\n",
              c.contact_force_n, c.expected_n);
  EXPECT_NEAR(c.contact_force_n, c.expected_n, 1e-6);
  EXPECT_NEAR(c.contact_force_n, 70.0, 0.01);
  EXPECT_GT(std::fabs(c.initial_force_n - 70.0), 30.0);  // it did start far away
}

TEST(ConstantCatenary, StartedAtEquilibriumItStaysThere) {
  PassageFixture fx;
  fx.catenary = ConstantWire(0.01);
  fx.options.duration_s = 2.0;
  PassageSeries s;
  ASSERT_TRUE(fx.Run(&s).ok());
  const auto [lo, hi] = std::minmax_element(s.contact_force_n.begin(), s.contact_force_n.end());
  EXPECT_NEAR(*lo, *hi, 1e-9);
  EXPECT_NEAR(*lo, 70.0, 0.01);
}

// Energy of the undamped chain pressed on a constant, undamped wire: kinetic + springs
// + uplift potential + the wire's k r^2 / 2.
double TotalEnergy(const LumpedPantograph& p, const PassageSeries& s, size_t i) {
  const double* y = &s.state[i * s.state_size];
  const double r = y[0];
  return p.MechanicalEnergy(y, RoofMotion{}) + 0.5 * 7000.0 * r * r;
}

double EnergyDrift(double rel_tol) {
  PassageFixture fx;
  fx.pantograph = PassageFixture::Undamped();
  fx.catenary = ConstantWire(0.0);
  fx.options.duration_s = 8.0;
  fx.options.output_dt_s = 1e-3;
  fx.options.integrator.rel_tol = rel_tol;
  fx.options.integrator.abs_tol = rel_tol * 1e-2;
  const LumpedPantograph p(fx.pantograph);
  const auto eq = p.StaticEquilibrium(7000.0, 0.0, AeroForces{}, 0.0);
  fx.options.initial_state = {eq.y_m[0] + 0.002, eq.y_m[1] - 0.001, eq.y_m[2], 0.0, 0.0, 0.0};
  PassageSeries s;
  EXPECT_TRUE(fx.Run(&s).ok());
  EXPECT_GT(*std::min_element(s.contact_force_n.begin(), s.contact_force_n.end()), 0.0)
      << "the strip must stay on the wire for the energy balance to hold";
  // The oscillation's energy scale, against which the drift is measured.
  const double scale = 0.5 * 7000.0 * 0.002 * 0.002;
  const double e0 = TotalEnergy(p, s, 0);
  double drift = 0.0;
  for (size_t i = 0; i < s.size(); ++i)
    drift = std::max(drift, std::fabs(TotalEnergy(p, s, i) - e0));
  return drift / scale;
}

TEST(ConstantCatenary, UndampedEnergyIsConservedToTheIntegratorTolerance) {
  const double loose = EnergyDrift(1e-7), tight = EnergyDrift(1e-10);
  std::printf("relative energy drift over 8 s: %.3e at rel_tol 1e-7, %.3e at rel_tol 1e-10\n",
              loose, tight);
  EXPECT_LT(tight, 1e-5);
  EXPECT_LT(loose, 1e-3);
  EXPECT_LT(tight, loose / 10)
      << "the drift must shrink with the tolerance: it is integrator error";
}

}  // namespace
}  // namespace panto
