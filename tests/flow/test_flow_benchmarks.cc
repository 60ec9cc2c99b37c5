// The flow solver against a published benchmark: Schäfer and Turek's cylinder 2D-2 (laminar
// vortex shedding at Re = 100), run as data/cases/flow_cylinder_2d2.yaml over 80 convective
// times. Several minutes: CTest label `long`, outside the default suite
// (`ctest --test-dir build -L long`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panhead_fixture.h"
#include "panto/flow/flow_case.h"

namespace panto::flow {
namespace {

// The benchmark's accepted intervals (Schäfer, Turek et al. 1996, table 4), widened by 2 % for
// the compressibility of a run at M = 0.1 (the allowance).
struct Interval {
  double lo, hi;
  double wide_lo() const { return lo * 0.98; }
  double wide_hi() const { return hi * 1.02; }
};
constexpr Interval kCdMax{3.22, 3.24}, kClMax{0.99, 1.01}, kStrouhal{0.295, 0.305};

TEST(FlowBenchmark, SchaeferTurekCylinder2D2) {
  const FlowCase c = LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_cylinder_2d2.yaml",
                                  {"flow.output.fields_every_s=0"});
  const auto dir = std::filesystem::temp_directory_path() / "panto_cylinder_2d2";
  const FlowRunResult r = RunFlowCase(c, dir.string(), false);
  ASSERT_TRUE(r.ok()) << r.summary.outcome.failure;
  ASSERT_EQ(r.summary.groups.size(), 1u);
  const FlowGroupSummary& f = r.summary.groups[0];
  ASSERT_EQ(f.group, "cylinder");
  const double cd = f.cd.stats.max, cl = f.cl.stats.max, st = f.strouhal;
  auto check = [](const char* name, double value, const Interval& i) {
    std::printf("%-8s %.4f  benchmark [%.3f, %.3f], widened [%.4f, %.4f]: %s\n", name, value, i.lo,
                i.hi, i.wide_lo(), i.wide_hi(),
                value >= i.wide_lo() && value <= i.wide_hi() ? "pass" : "FAIL");
    EXPECT_GE(value, i.wide_lo()) << name;
    EXPECT_LE(value, i.wide_hi()) << name;
  };
  std::printf("cylinder 2D-2: %d cells, %zu steps, %.1f s wall\n", r.summary.cells, r.summary.steps,
              r.summary.wall_time_s);
  check("cd_max", cd, kCdMax);
  check("cl_max", cl, kClMax);
  check("St", st, kStrouhal);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

// The plunging strips of tests/flow/test_flow_panhead.cc (Re 40, steady wake) on three levels,
// the mesh size and the step halved together: the damping converges.
TEST(FlowBenchmark, PanheadPlungeDampingConverges) {
  const double sizes[3] = {0.008, 0.004, 0.002}, steps[3] = {2e-3, 1e-3, 5e-4};
  double c[3], power[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = testing::PlungeDamping(sizes[k], steps[k], &power[k]);
    std::printf(
        "plunge 5 mm at 20 Hz, 20 m/s, Re 40: body cells %.3f m, dt %.0e s: damping "
        "%.4f N s/m, mean power %.4f W\n",
        sizes[k], steps[k], c[k], power[k]);
    EXPECT_GT(c[k], 0.0);
  }
  const double d1 = std::abs(c[1] - c[0]), d2 = std::abs(c[2] - c[1]);
  const double order = std::log2(d1 / d2);
  std::printf("damping differences %.4f then %.4f: observed order %.2f (must be > 0.5)\n", d1, d2,
              order);
  EXPECT_GT(order, 0.5);
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

// The fixed panhead in the open air (data/cases/flow_panhead_open_360.yaml), `end_s` of flow
// with statistics from 0.05 s: drag and mean lift over the dynamic pressure (m^2), with the
// standard errors of those means (ten batch means): the sampling uncertainty of a run.
struct PanheadMeans {
  double drag_over_q, lift_over_q, drag_error_over_q, lift_error_over_q;
};
PanheadMeans RunPanhead(const std::vector<std::string>& extra, double end_s = 0.4) {
  std::vector<std::string> overrides = {"flow.output.fields_every_s=0",
                                        "flow.time.end_time_s=" + std::to_string(end_s),
                                        "flow.output.statistics_start_s=0.05"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const FlowCase c =
      LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_panhead_open_360.yaml", overrides);
  const auto dir = std::filesystem::temp_directory_path() / "panto_panhead_open";
  const FlowRunResult r = RunFlowCase(c, dir.string(), false);
  EXPECT_TRUE(r.ok()) << r.summary.outcome.failure;
  const double u = r.summary.reference_velocity_mps, rho = r.summary.reference_density_kg_m3;
  const double q = 0.5 * rho * u * u;
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.summary.parts.size(), 3u);
  if (r.summary.parts.size() != 3) return {};
  const PanheadPartSummary& p = r.summary.parts[2];  // strip_support, bracket, panhead
  return {p.drag_n.stats.mean / q, p.lift_n.stats.mean / q, p.drag_n.mean_std_error / q,
          p.lift_n.mean_std_error / q};
}

// The first and last of three runs against the middle one (360 km/h): drag/q within 5 % and
// lift/q within 10 % of drag/q (lift is a small difference of the parts' forces, so it is
// measured against the drag).
void ExpectTheMiddlesForces(const PanheadMeans (&m)[3], const double (&speeds)[3],
                            const char* label) {
  for (int k : {0, 2}) {
    const double drag_change = m[k].drag_over_q / m[1].drag_over_q - 1;
    const double lift_change = (m[k].lift_over_q - m[1].lift_over_q) / m[1].drag_over_q;
    std::printf(
        "%s%.0f against 360 km/h: drag/q %+.1f %% (tolerance 5 %%), lift/q %+.1f %% of "
        "drag/q (tolerance 10 %%)\n",
        label, speeds[k] * 3.6, 100 * drag_change, 100 * lift_change);
    EXPECT_LT(std::abs(drag_change), 0.05);
    EXPECT_LT(std::abs(lift_change), 0.10);
  }
}

// A bluff body's forces scale with the dynamic pressure: from 300 to 420 km/h (Reynolds number
// and Mach number change by 40 %) drag/q and lift/q stay put. Windows of 0.95 s: over 0.35 s
// the drag's mean has a standard error of about 1.5 %, too close to the 5 % tolerance.
TEST(FlowBenchmark, PanheadForcesScaleWithTheDynamicPressure) {
  const double speeds[3] = {83.333, 100.0, 116.667};
  PanheadMeans m[3];
  for (int k = 0; k < 3; ++k) {
    m[k] = RunPanhead({"flow.freestream.velocity_mps=" + std::to_string(speeds[k])}, 1.0);
    std::printf(
        "panhead at %.0f km/h: drag/q %.4f +- %.4f m^2, lift/q %.4f +- %.4f m^2 (standard "
        "errors)\n",
        speeds[k] * 3.6, m[k].drag_over_q, m[k].drag_error_over_q, m[k].lift_over_q,
        m[k].lift_error_over_q);
  }
  ExpectTheMiddlesForces(m, speeds, "");
}

// The bluff-body property itself, at one Mach number: the viscosity scaled so that the 360 km/h
// stream has the Reynolds numbers of 300, 360 and 420 km/h (constant law, mu = mu(288.15 K)
// times 100 m/s over the speed whose Reynolds number is meant). Measured on the default 6 mm
// body cells with the 5e-5 s step (0.35 s windows): drag/q 0.2666, 0.2657, 0.2622 m^2 and
// lift/q 0.0173, 0.0151, 0.0110 m^2 at the Reynolds numbers of 300, 360 and 420 km/h (on the
// earlier 7.5 mm cells: drag/q 0.2693, 0.2678, 0.2747, lift/q -0.0152, -0.0075, -0.0053).
// Changing the Mach number instead (the same stream 73 K colder, so the Mach number of 420 km/h
// at the Reynolds number of 360 km/h) moved lift/q to -0.052 m^2 on the 7.5 mm cells, as 420 km/h
// did: the section's lift depends on the Mach number, not on the Reynolds number
// (docs/verification.md).
TEST(FlowBenchmark, PanheadForcesAreIndependentOfTheReynoldsNumber) {
  GasOptions air;
  const double mu_288 = air.Viscosity(288.15);
  const double reynolds_speeds[3] = {83.333, 100.0, 116.667};
  PanheadMeans m[3];
  for (int k = 0; k < 3; ++k) {
    const double mu = mu_288 * 100.0 / reynolds_speeds[k];
    char viscosity[64];
    std::snprintf(viscosity, sizeof viscosity, "flow.gas.viscosity_pa_s=%.6e", mu);
    m[k] = RunPanhead({"flow.gas.viscosity_law=constant", viscosity});
    std::printf(
        "100 m/s at the Reynolds number of %.0f km/h (mu %.4e Pa s): drag/q %.4f m^2, "
        "lift/q %.4f m^2\n",
        reynolds_speeds[k] * 3.6, mu, m[k].drag_over_q, m[k].lift_over_q);
  }
  ExpectTheMiddlesForces(m, reynolds_speeds, "Reynolds number of ");
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

// The laminar flat plate against Blasius: data/cases/flow_flat_plate_sa.yaml without its
// turbulence model (M 0.2, Re 5e6 per metre, 7680 cells, the first 2 um high), marched by
// Newton-Krylov preconditioned with the factorised operator (flow.time.preconditioner:
// sparse_lu) in ten steps of 0.1 s, the residual down seven orders. Skin friction 0.664 /
// sqrt(Re_x) and the plate's drag coefficient 1.328 / sqrt(Re_L), each within 1 %. About two
// minutes.
TEST(FlowBenchmark, LaminarFlatPlateMatchesBlasius) {
  const std::vector<std::string> overrides = {"flow.turbulence.model=none",
                                              "flow.time.preconditioner=sparse_lu",
                                              "flow.time.inner_solver=newton_krylov",
                                              "flow.time.krylov_dimension=30",
                                              "flow.time.pseudo_cfl=1000",
                                              "flow.time.dt_s=0.1",
                                              "flow.time.end_time_s=1.0",
                                              "flow.time.max_inner=10",
                                              "flow.output.statistics_start_s=0.99",
                                              "flow.output.skin_friction_x_m=[0.25,0.5,0.97,1.5]"};
  const FlowCase c =
      LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_flat_plate_sa.yaml", overrides);
  const auto dir = std::filesystem::temp_directory_path() / "panto_blasius_plate";
  const FlowRunResult r = RunFlowCase(c, dir.string(), false);
  ASSERT_TRUE(r.ok()) << r.summary.outcome.failure;
  const double re_per_m = 5e6;
  std::printf("laminar flat plate: %d cells, residual %.4g -> %.4g, %.1f s wall\n", r.summary.cells,
              r.summary.residual_norm_first, r.summary.residual_norm_last, r.summary.wall_time_s);
  EXPECT_LT(r.summary.residual_norm_last, 1e-5 * r.summary.residual_norm_first);
  ASSERT_EQ(r.summary.skin_friction.size(), 4u);
  for (const auto& [x, cf] : r.summary.skin_friction) {
    const double blasius = 0.664 / std::sqrt(re_per_m * x);
    std::printf("cf at x = %.2f m: %.6f, Blasius %.6f: %+.2f %% (tolerance 1 %%)\n", x, cf, blasius,
                100 * (cf / blasius - 1));
    EXPECT_NEAR(cf / blasius, 1.0, 0.01) << "x = " << x;
  }
  const double cd = r.summary.drag_coefficient, blasius_cd = 1.328 / std::sqrt(re_per_m * 2.0);
  std::printf("drag coefficient %.6f, Blasius %.6f: %+.2f %% (tolerance 1 %%)\n", cd, blasius_cd,
              100 * (cd / blasius_cd - 1));
  EXPECT_NEAR(cd / blasius_cd, 1.0, 0.01);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panto::flow
