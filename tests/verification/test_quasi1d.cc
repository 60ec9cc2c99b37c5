// The quasi-1D finite-volume core: Sod's shock tube against the exact Riemann solution, the
// observed order on a smooth acoustic pulse, conservation with closed ends.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "panto/cases/model_checks.h"
#include "panto/tunnel/quasi1d.h"

namespace panto {
namespace {

// L1 density error of MUSCL-HLLC (van Leer) on Sod at t = 0.2 with 400 cells is about 2e-3;
// the tolerance leaves room without letting a broken flux pass (first order alone gives ~5e-3).
constexpr double kSodL1Tolerance = 3.5e-3;
constexpr double kMinimumOrder = 1.8;
constexpr double kConservationTolerance = 1e-13;  // relative, round-off of ~1e4 steps

// The measurement is Quasi1dSodL1 (coupling/model_checks.h), which `panto verify` runs too.
TEST(Quasi1d, SodShockTubeAgainstTheExactSolution) {
  const double coarse = Quasi1dSodL1(200), fine = Quasi1dSodL1(400);
  std::printf("Sod, L1(rho): %.3e (200 cells), %.3e (400 cells), order %.2f\n", coarse, fine,
              std::log2(coarse / fine));
  EXPECT_LT(fine, kSodL1Tolerance);
  EXPECT_GT(std::log2(coarse / fine), 0.6);  // discontinuities: first order at best
}

TEST(Quasi1d, ExactRiemannSolverStarState) {
  // Toro's test 1 (Sod): p* = 0.30313, u* = 0.92745.
  double r, u, p;
  ExactRiemann(1.4, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1, 0.5, &r, &u, &p);
  EXPECT_NEAR(p, 0.30313, 1e-5);
  EXPECT_NEAR(u, 0.92745, 1e-5);
}

// A small smooth pressure pulse in still air: the exact linear solution is two half pulses
// running apart at c0; amplitude 1e-6 keeps the nonlinear correction far below the error.
double AcousticError(int cells) {
  const ConstantDuct duct(1.0);
  Quasi1dOptions o;
  o.left = o.right = DuctEnd::kWall;
  o.limiter = Limiter::kNone;
  o.cfl = 0.5;
  const double length = 100.0, p0 = 1e5, r0 = 1.2, c0 = std::sqrt(1.4 * p0 / r0), eps = 1e-6;
  auto pulse = [&](double x) { return std::exp(-std::pow((x - 50.0) / 5.0, 2)); };
  Quasi1dFlow flow(0.0, length, cells, &duct, o);
  flow.Initialise(0.0, [&](double x, double* r, double* u, double* p) {
    *p = p0 * (1.0 + eps * pulse(x));
    *r = r0 * std::pow(*p / p0, 1.0 / 1.4);  // isentropic
    *u = 0.0;
  });
  const double t = 25.0 / c0;  // each half pulse travels 25 m, far from the walls
  flow.AdvanceTo(t);
  double err = 0.0;
  for (int i = 0; i < cells; ++i) {
    const double x = flow.x_centre(i);
    const double exact = 0.5 * (pulse(x - c0 * t) + pulse(x + c0 * t));
    err += std::fabs((flow.p(i) - p0) / (p0 * eps) - exact) * flow.dx();
  }
  return err / length;
}

TEST(Quasi1d, SecondOrderOnASmoothAcousticPulse) {
  const double e1 = AcousticError(100), e2 = AcousticError(200), e3 = AcousticError(400);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("acoustic pulse, L1 error: %.3e, %.3e, %.3e; observed orders %.2f, %.2f\n", e1, e2,
              e3, o1, o2);
  EXPECT_GE(o2, kMinimumOrder);
  EXPECT_GE(o1, kMinimumOrder - 0.2);
}

// A duct with a moving constriction (the train's piston, crudely), closed at both ends.
class MovingConstriction final : public DuctGeometry {
 public:
  void Areas(double t, std::vector<double>* face, std::vector<double>* cell,
             std::vector<double>* rate) const override {
    const int n = static_cast<int>(cell->size());
    const double dx = 100.0 / n, centre = 30.0 + 40.0 * t;
    auto area = [&](double x) { return 10.0 - 2.0 * std::exp(-std::pow((x - centre) / 5.0, 2)); };
    // Cell averages by the area's exact integral would be ideal; the midpoint rule with the
    // matching rate is consistent for this check of conservation.
    for (int f = 0; f <= n; ++f) (*face)[f] = area(f * dx);
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * dx;
      (*cell)[i] = area(x);
      const double s = (x - centre) / 5.0;
      (*rate)[i] = -2.0 * std::exp(-s * s) * (2.0 * s / 5.0) * 40.0;
    }
  }
};

TEST(Quasi1d, ClosedEndsConserveMassAndEnergyToRoundOff) {
  const ConstantDuct duct(2.0);
  Quasi1dOptions o;
  o.left = o.right = DuctEnd::kWall;
  Quasi1dFlow flow(0.0, 100.0, 200, &duct, o);
  flow.Initialise(0.0, [](double x, double* r, double* u, double* p) {
    *r = 1.2 + 0.3 * std::exp(-std::pow((x - 40.0) / 8.0, 2));
    *u = 10.0 * std::sin(2 * std::numbers::pi * x / 100.0);
    *p = 1e5 * (1.0 + 0.2 * std::exp(-std::pow((x - 60.0) / 8.0, 2)));
  });
  const double m0 = flow.TotalMass(), e0 = flow.TotalEnergy();
  flow.AdvanceTo(0.5);  // many wall reflections
  std::printf("closed duct after %ld steps: mass change %.2e, energy change %.2e (relative)\n",
              flow.steps(), flow.TotalMass() / m0 - 1.0, flow.TotalEnergy() / e0 - 1.0);
  EXPECT_NEAR(flow.TotalMass() / m0, 1.0, kConservationTolerance);
  EXPECT_NEAR(flow.TotalEnergy() / e0, 1.0, kConservationTolerance);
  // With a moving constriction the energy changes by the walls' work; mass still may not.
  const MovingConstriction moving;
  Quasi1dFlow piston(0.0, 100.0, 200, &moving, o);
  piston.Initialise(0.0,
                    [](double, double* r, double* u, double* p) { *r = 1.2, *u = 0.0, *p = 1e5; });
  const double pm0 = piston.TotalMass();
  piston.AdvanceTo(0.5);
  EXPECT_NEAR(piston.TotalMass() / pm0, 1.0, kConservationTolerance);
}

TEST(Quasi1d, StillAirStaysStillInAVaryingDuct) {
  const MovingConstriction duct;
  Quasi1dOptions o;
  o.left = o.right = DuctEnd::kWall;
  // Frozen at t = 0 by a geometry that ignores time would be cleaner; a short time with the
  // constriction moving 0.04 m is enough: the well-balanced area source keeps u tiny.
  Quasi1dFlow flow(0.0, 100.0, 200, &duct, o);
  flow.Initialise(0.0,
                  [](double, double* r, double* u, double* p) { *r = 1.2, *u = 0.0, *p = 1e5; });
  const double t = 1e-3;
  flow.AdvanceTo(t);
  double worst = 0;
  for (int i = 0; i < flow.cells(); ++i) worst = std::max(worst, std::fabs(flow.u(i)));
  // The constriction's own motion displaces air at about its area rate: u ~ 40 * 2/10 m/s at
  // most; far from it the air must not move at all.
  EXPECT_LT(std::fabs(flow.u(0)), 1e-10);
  EXPECT_LT(std::fabs(flow.u(flow.cells() - 1)), 1e-10);
  EXPECT_LT(worst, 10.0);
}

TEST(Quasi1d, NonPhysicalStatesAreDetected) {
  const ConstantDuct duct(1.0);
  Quasi1dFlow flow(0.0, 10.0, 10, &duct, Quasi1dOptions{});
  flow.Initialise(0.0, [](double x, double* r, double* u, double* p) {
    *r = 1.2, *u = 0.0, *p = x > 6.0 && x < 7.0 ? -1.0 : 1e5;  // cell 6 broken
  });
  int bad = -1;
  EXPECT_FALSE(flow.IsPhysical(&bad));
  EXPECT_EQ(bad, 6);
  flow.Initialise(0.0,
                  [](double, double* r, double* u, double* p) { *r = 1.2, *u = 0.0, *p = 1e5; });
  EXPECT_TRUE(flow.IsPhysical(&bad));
}

}  // namespace
}  // namespace panto
