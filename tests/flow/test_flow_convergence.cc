// Observed orders of convergence of the flow solver against exact solutions: Shu's isentropic
// vortex (inviscid, unsteady) and compressible Couette flow between isothermal walls (viscous
// and heat fluxes, steady).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flow_fixture.h"

namespace panto::flow {
namespace {

// Least-squares slope of log(error) against log(h): the observed order over all meshes.
double FittedOrder(const std::vector<double>& h, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (size_t k = 0; k < h.size(); ++k) {
    const double x = std::log(h[k]), y = std::log(error[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Shu's isentropic vortex of strength 5 in a 10 x 10 periodic box, carried by (1, 1): after
// t = 10 it is back where it started. R = 1, gamma = 1.4, so T = p / rho.
State Vortex(const Vec2& x) {
  const double beta = 5, gamma = 1.4, pi = std::numbers::pi;
  const double dx = x.x() - 5, dy = x.y() - 5;
  const double e = std::exp(0.5 * (1 - dx * dx - dy * dy));
  const double t = 1 - (gamma - 1) * beta * beta / (8 * gamma * pi * pi) * e * e;
  const double rho = std::pow(t, 1 / (gamma - 1));
  return State(rho, 1 - beta / (2 * pi) * e * dy, 1 + beta / (2 * pi) * e * dx, rho * t);
}

double VortexError(int n, bool triangles) {
  const Mesh mesh = Mesh::Build(testing::Rectangle(10, 10, n, n, triangles),
                                {{"left", "right"}, {"bottom", "top"}});
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  o.numerics.limiter = LimiterKind::kNone;
  FlowSolver s(mesh, o, {});
  s.Initialize([](const Vec2& x, double) { return Vortex(x); });
  const double t_end = 10;
  while (s.time() < t_end - 1e-12) {
    const StepReport r = s.Step(std::min(s.StableTimeStep(0.8), t_end - s.time()));
    EXPECT_FALSE(r.failed) << r.message;
    if (r.failed) return 1.0;
  }
  double l1 = 0;
  for (int c = 0; c < mesh.num_cells(); ++c)
    l1 += std::abs(s.conservative()(0, c) - Vortex(mesh.cell_centroid(c))[0]) * mesh.cell_area(c);
  return l1 / mesh.total_area();
}

TEST(FlowConvergence, IsentropicVortexIsSecondOrder) {
  constexpr double kMinOrder = 1.8;  // the requirement for the unlimited scheme
  for (bool triangles : {false, true}) {
    std::vector<double> h, error;
    for (int n : {20, 40, 80}) {
      h.push_back(10.0 / n);
      error.push_back(VortexError(n, triangles));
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

// Couette flow between isothermal walls at T_w, the top one sliding at U: with constant mu and
// k, u = U y / H exactly and T = T_w + Pr U^2 / (2 cp) (y/H)(1 - y/H) (viscous heating
// conducted into both walls), p uniform.
TEST(FlowConvergence, CompressibleCouetteIsSecondOrder) {
  constexpr double kMinOrder = 1.8;
  const double u_wall = 0.5, t_wall = 1.0, mu = 0.05;
  for (bool triangles : {false, true}) {
    std::vector<double> h, error;
    for (int n : {8, 16, 32}) {
      const Mesh mesh =
          Mesh::Build(testing::Rectangle(0.25, 1, 2, n, triangles), {{"left", "right"}});
      FlowOptions o = testing::NonDimensional(mu);
      o.time.max_inner = 100;
      o.time.inner_tolerance = 1e-8;
      o.time.pseudo_cfl = 10;
      const double cp = o.gas.cp(), pr = o.gas.prandtl;
      const double rise = pr * u_wall * u_wall / (8 * cp);  // temperature rise at mid-gap
      auto temperature = [&](double y) { return t_wall + 4 * rise * y * (1 - y); };
      BoundaryCondition bottom = testing::Condition("bottom", BoundaryKind::kWall);
      BoundaryCondition top = testing::Condition("top", BoundaryKind::kWall);
      bottom.wall_temperature_k = top.wall_temperature_k = t_wall;
      top.wall_velocity = [u_wall](double) { return Vec2(u_wall, 0); };
      FlowSolver s(mesh, o, {bottom, top});
      // Start from the exact velocity at uniform temperature: the heating must build the profile.
      s.Initialize([&](const Vec2& x, double) { return State(1.0, u_wall * x.y(), 0, 1.0); });
      for (int k = 0; k < 40; ++k) ASSERT_FALSE(s.Step(1e6).failed);  // steady: dt >> H^2/nu
      double worst_t = 0, worst_u = 0;
      for (int c = 0; c < mesh.num_cells(); ++c) {
        const State w = ToPrimitive(s.conservative().col(c), 1.4);
        const double y = mesh.cell_centroid(c).y();
        worst_t = std::max(worst_t, std::abs(w[3] / w[0] - temperature(y)) / rise);
        worst_u = std::max(worst_u, std::abs(w[1] - u_wall * y) / u_wall);
      }
      h.push_back(1.0 / n);
      error.push_back(worst_t);
      std::printf(
          "Couette, %s, %d cells across: max T error %.4g of the rise, max u error %.3g "
          "of U\n",
          triangles ? "triangles" : "quadrilaterals", n, worst_t, worst_u);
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
