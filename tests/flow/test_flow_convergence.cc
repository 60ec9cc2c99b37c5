// Observed orders of convergence of the flow solver against exact solutions: Shu's isentropic
// vortex (inviscid, unsteady) and compressible Couette flow between isothermal walls (viscous
// and heat fluxes, steady).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flow_fixture.h"
#include "panto/cases/model_checks.h"

namespace panto::flow {
namespace {

// The measurements are panto::flow::IsentropicVortexL1 and CompressibleCouetteError
// (coupling/model_checks.h), which `panto verify` runs too.
TEST(FlowConvergence, IsentropicVortexIsSecondOrder) {
  constexpr double kMinOrder = 1.8;  // the requirement for the unlimited scheme
  for (bool triangles : {false, true}) {
    std::vector<double> h, error;
    for (int n : {20, 40, 80}) {
      h.push_back(10.0 / n);
      error.push_back(IsentropicVortexL1(n, triangles));
    }
    const double order = FittedOrder(h, error);
    std::printf(
        "isentropic vortex, %s: L1(rho) %.4g %.4g %.4g on 20, 40, 80 cells across; "
        "orders %.2f %.2f, fitted %.2f (required >= %.1f)\n",
        triangles ? "triangles" : "quadrilaterals", error[0], error[1], error[2],
        std::log2(error[0] / error[1]), std::log2(error[1] / error[2]), order, kMinOrder);
    EXPECT_GE(order, kMinOrder);
  }
}

// Couette flow between isothermal walls, the top one sliding: u linear exactly, T parabolic
// from the viscous heating conducted into both walls.
TEST(FlowConvergence, CompressibleCouetteIsSecondOrder) {
  constexpr double kMinOrder = 1.8;
  for (bool triangles : {false, true}) {
    std::vector<double> h, error;
    for (int n : {8, 16, 32}) {
      const CouetteError e = CompressibleCouetteError(n, triangles);
      h.push_back(1.0 / n);
      error.push_back(e.temperature);
      std::printf(
          "Couette, %s, %d cells across: max T error %.4g of the rise, max u error %.3g "
          "of U\n",
          triangles ? "triangles" : "quadrilaterals", n, e.temperature, e.velocity);
      // On quadrilaterals the linear velocity is reproduced exactly (least-squares gradients of
      // a linear field are exact and the faces are aligned with it).
      if (!triangles) {
        EXPECT_LT(e.velocity, 1e-9);
      }
    }
    const double order = FittedOrder(h, error);
    std::printf("Couette, %s: fitted order of T %.2f (required >= %.1f)\n",
                triangles ? "triangles" : "quadrilaterals", order, kMinOrder);
    EXPECT_GE(order, kMinOrder);
  }
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

// An isentropic vortex carried once across a periodic box at free-stream Mach number `mach`,
// its swirl half the free-stream speed. Returns the L1 error of the velocity after one
// passage, relative to the swirl speed: Mach-independent for a scheme that is right at low
// Mach numbers, growing like 1/M for Roe's flux without the correction.
double LowMachVortexError(double mach, bool low_mach_fix) {
  const double gamma = 1.4, c_inf = std::sqrt(gamma), u_inf = mach * c_inf, swirl = 0.5 * u_inf;
  auto exact = [=](const Vec2& x) {
    const double dx = x.x() - 5, dy = x.y() - 5;
    const double e = std::exp(0.5 * (1 - dx * dx - dy * dy));
    const double t = 1 - (gamma - 1) / (2 * gamma) * swirl * swirl * e * e;
    const double rho = std::pow(t, 1 / (gamma - 1));
    return State(rho, u_inf - swirl * e * dy, swirl * e * dx, rho * t);
  };
  const Mesh mesh = Mesh::Build(testing::Rectangle(10, 10, 40, 40, false),
                                {{"left", "right"}, {"bottom", "top"}});
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  o.numerics.limiter = LimiterKind::kNone;
  o.numerics.low_mach_fix = low_mach_fix;
  FlowSolver s(mesh, o, {});
  s.Initialize([&](const Vec2& x, double) { return exact(x); });
  const double t_end = 10 / u_inf;
  while (s.time() < t_end - 1e-9 * t_end) {
    const StepReport r = s.Step(std::min(s.StableTimeStep(0.8), t_end - s.time()));
    EXPECT_FALSE(r.failed) << r.message;
    if (r.failed) return 1e9;
  }
  double l1 = 0;
  for (int c = 0; c < mesh.num_cells(); ++c) {
    const State w = ToPrimitive(s.conservative().col(c), gamma), e = exact(mesh.cell_centroid(c));
    l1 += std::hypot(w[1] - e[1], w[2] - e[2]) * mesh.cell_area(c);
  }
  return l1 / mesh.total_area() / swirl;
}

TEST(FlowLowMach, AccuracyHoldsFromMach005To05) {
  // With the correction the error at M = 0.05 may exceed that at M = 0.5 by at most this factor
  // (compressibility changes the vortex a little); without it, the dissipation of Roe's flux
  // grows like 1/M and the error at M = 0.05 is several times that at 0.5.
  constexpr double kMaxRatio = 1.5;
  const double fixed_05 = LowMachVortexError(0.5, true);
  const double fixed_005 = LowMachVortexError(0.05, true);
  const double plain_05 = LowMachVortexError(0.5, false);
  const double plain_005 = LowMachVortexError(0.05, false);
  std::printf(
      "low-Mach vortex, L1 velocity error / swirl after one passage (40 x 40):\n"
      "  with Rieper's correction: M 0.5 %.4g, M 0.05 %.4g (ratio %.2f, bound %.1f)\n"
      "  plain Roe:                M 0.5 %.4g, M 0.05 %.4g (ratio %.2f)\n",
      fixed_05, fixed_005, fixed_005 / fixed_05, kMaxRatio, plain_05, plain_005,
      plain_005 / plain_05);
  EXPECT_LT(fixed_005 / fixed_05, kMaxRatio);
  EXPECT_LT(fixed_005, plain_005 / 2);  // the correction matters where it should
}

}  // namespace
}  // namespace panto::flow
