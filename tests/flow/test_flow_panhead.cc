// The panhead in the flow: the `cfd` load model's windows, and the aerodynamic damping of a
// plunging body at a Reynolds number low enough for a steady wake (no shedding to average out).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panhead_fixture.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/flow/cfd_aero.h"

namespace panto::flow {
namespace {

using testing::CoarsePanheadCase;
using testing::PlungeDamping;

AeroWindow Window(double t0, double t1, double z0, double z1, const InflowState& in) {
  AeroWindow w;
  w.t_begin_s = t0;
  w.t_end_s = t1;
  w.begin.z_m[static_cast<int>(AeroBody::kStripSupport)] = z0;
  w.end.z_m[static_cast<int>(AeroBody::kStripSupport)] = z1;
  const double v = (z1 - z0) / (t1 - t0);
  w.begin.w_mps[static_cast<int>(AeroBody::kStripSupport)] = v;
  w.end.w_mps[static_cast<int>(AeroBody::kStripSupport)] = v;
  w.inflow_begin = w.inflow_end = in;
  return w;
}

// The forces after a window that must not fail.
AeroForces Advanced(CfdAeroLoads& model, const AeroWindow& w) {
  AeroForces f;
  const ModelStatus status = model.Advance(w, &f);
  EXPECT_TRUE(status.ok) << status.message;
  return f;
}

TEST(CfdAeroLoads, AWindowRepeatedFromTheAcceptedStateGivesTheSameForces) {
  FlowCaseOptions o = CoarsePanheadCase(100.0, 1.8e-5);
  o.run.dt_s = 1e-4;
  const InflowState in{100.0, 101325.0, 1.225};
  const AeroWindow kept = Window(2e-3, 4e-3, 0.0, 0.002, in),
                   other = Window(2e-3, 4e-3, 0.0, 0.01, in);
  // Two models through the same first window; one then tries other motion before the kept one.
  CfdAeroLoads a(o, 0.0, in), b(o, 0.0, in), c(o, 0.0, in);
  for (CfdAeroLoads* m : {&a, &b, &c}) {
    Advanced(*m, Window(0.0, 2e-3, 0.0, 0.0, in));
    m->Accept();
  }
  const AeroForces cold = Advanced(a, kept);
  const AeroForces moved = Advanced(b, other);
  const AeroForces warm = Advanced(b, kept);  // starts each step from the last attempt's
  const AeroForces same = Advanced(c, kept);
  // A first attempt from the accepted state is repeatable bit for bit.
  EXPECT_EQ(cold[AeroBody::kStripSupport], same[AeroBody::kStripSupport]);
  EXPECT_EQ(cold[AeroBody::kBracket], same[AeroBody::kBracket]);
  EXPECT_NE(cold[AeroBody::kStripSupport], moved[AeroBody::kStripSupport]);
  // A later attempt converges to the same flow from a better start: against both windows solved
  // to a residual drop of 1e-10, it is as close as the first attempt (both stop at the inner
  // tolerance or cap).
  FlowCaseOptions deep = o;
  deep.flow.time.max_inner = 30;
  deep.flow.time.inner_tolerance = 1e-10;
  CfdAeroLoads d(deep, 0.0, in);
  Advanced(d, Window(0.0, 2e-3, 0.0, 0.0, in));
  d.Accept();
  const AeroForces exact = Advanced(d, kept);
  for (AeroBody body : {AeroBody::kStripSupport, AeroBody::kBracket}) {
    const double cold_error = std::abs(cold[body] - exact[body]);
    const double warm_error = std::abs(warm[body] - exact[body]);
    std::printf(
        "%s: converged %.4f N; first attempt %.4f N (off by %.2e), after another motion "
        "%.4f N (off by %.2e); the other motion's %.4f N\n",
        ToString(body), exact[body], cold[body], cold_error, warm[body], warm_error, moved[body]);
    EXPECT_LT(warm_error, 2 * cold_error + 1e-3 * std::abs(exact[body])) << ToString(body);
  }
  EXPECT_EQ(cold[AeroBody::kArms], 0.0);  // the section has no arms
  EXPECT_EQ(b.steps(), 20 + 2 * 20);
  // A window that does not start where the accepted flow is.
  AeroForces f;
  EXPECT_THROW(a.Advance(Window(3e-3, 5e-3, 0.0, 0.0, in), &f), Error);
  a.Accept();
  EXPECT_TRUE(a.Advance(Window(4e-3, 5e-3, 0.002, 0.002, in), &f).ok);
}

// The correlation-length factor against the double integral of exp(-|z1 - z2| / Lambda) over
// the span, by the midpoint rule.
TEST(SpanwiseReduction, IsTheSpanwiseIntegralOfAnExponentialCorrelation) {
  const double span = 1.2;
  for (double lambda : {0.05, 0.15, 0.6, 5.0, 1e4}) {
    const int n = 2000;
    const double h = span / n;
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) sum += std::exp(-std::abs(i - j) * h / lambda);
    const double r = std::sqrt(sum * h * h) / span;
    EXPECT_NEAR(SpanwiseReduction(span, lambda), r, 2e-4) << lambda;
  }
  EXPECT_EQ(SpanwiseReduction(span, 0.0), 1.0);
  EXPECT_NEAR(SpanwiseReduction(1.2, 0.25), 0.58, 0.01);  // 5 strip heights on the strips
}

// With a correlation length the loads are the running mean plus r times the section's
// fluctuation about it: the same flow (bodies fixed) gives the section's forces either way, and
// the loads follow from them window by window; the mean survives a checkpoint.
TEST(CfdAeroLoads, ASpanwiseCorrelationScalesTheFluctuationsAboutTheRunningMean) {
  FlowCaseOptions o = CoarsePanheadCase(100.0, 1.8e-5);
  o.run.dt_s = 1e-4;
  const InflowState in{100.0, 101325.0, 1.225};
  SpanwiseOptions spanwise;
  spanwise.correlation_length_m = 0.25;
  spanwise.mean_time_s = 2e-3;
  CfdAeroLoads plain(o, 0.0, in), reduced(o, 0.0, in, 0, 0.0, spanwise);
  const PanheadGeometry& g = o.mesh.panhead.geometry;
  const double rs = SpanwiseReduction(g.strip_span_m, 0.25),
               rb = SpanwiseReduction(g.bracket_span_m, 0.25);
  ASSERT_LT(rs, 0.7);
  double mean_s = 0, mean_b = 0;
  const double a = 1 - std::exp(-1e-3 / 2e-3);
  double fluctuation = 0;
  for (int k = 0; k < 8; ++k) {
    const AeroWindow w = Window(k * 1e-3, (k + 1) * 1e-3, 0.0, 0.0, in);
    const AeroForces f0 = Advanced(plain, w);
    if (k == 3) Advanced(reduced, w);  // a coupling iteration: the same window again
    const AeroForces f1 = Advanced(reduced, w);
    plain.Accept();
    reduced.Accept();
    // Before the repeated window the two flows are the same bit for bit; after it the repeat's
    // warm start leaves them within the inner tolerance, so the loads are checked against
    // the model's own section forces.
    if (k < 3) {
      EXPECT_EQ(reduced.section_forces().strip_support.y(), f0[AeroBody::kStripSupport]);
    }
    const double s = reduced.section_forces().strip_support.y(),
                 b = reduced.section_forces().bracket.y();
    if (k == 0) {
      mean_s = s;
      mean_b = b;
    } else {
      mean_s += a * (s - mean_s);
      mean_b += a * (b - mean_b);
    }
    EXPECT_NEAR(f1[AeroBody::kStripSupport], mean_s + rs * (s - mean_s), 1e-9 * std::abs(s)) << k;
    EXPECT_NEAR(f1[AeroBody::kBracket], mean_b + rb * (b - mean_b), 1e-9 * std::abs(b) + 1e-12)
        << k;
    fluctuation = std::max(fluctuation, std::abs(s - mean_s));
  }
  EXPECT_GT(fluctuation, 1.0);  // the start's transient: there is something to scale
  // A checkpoint carries the running mean.
  const std::string path =
      (std::filesystem::temp_directory_path() / "panto_spanwise_checkpoint.h5").string();
  {
    Hdf5Writer h5(path);
    reduced.Save(h5, "/aero");
    h5.Commit();
  }
  CfdAeroLoads restored(o, 0.0, in, 0, 0.0, spanwise);
  restored.Restore(Hdf5Reader(path), "/aero");
  std::filesystem::remove(path);
  const AeroWindow next = Window(8e-3, 9e-3, 0.0, 0.0, in);
  const AeroForces x = Advanced(reduced, next), y = Advanced(restored, next);
  EXPECT_EQ(x[AeroBody::kStripSupport], y[AeroBody::kStripSupport]);
  EXPECT_EQ(x[AeroBody::kBracket], y[AeroBody::kBracket]);
}

TEST(FlowPanheadMesh, AUsersMshWithTheSameGroupsIsAPanhead) {
  const MeshData generated = MakeMeshData(CoarsePanheadCase(100.0, 1.8e-5).mesh);
  const std::string path =
      (std::filesystem::temp_directory_path() / "panto_panhead_test.msh").string();
  WriteMshFile(generated, path);
  MeshOptions from_file;
  from_file.source = MeshSource::kFile;
  from_file.file = path;
  const Mesh a = Mesh::Build(generated), b = Mesh::Build(MakeMeshData(from_file));
  std::filesystem::remove(path);
  EXPECT_TRUE(HasPanheadGroups(b));
  EXPECT_EQ(a.num_cells(), b.num_cells());
  EXPECT_NEAR(a.total_area(), b.total_area(), 1e-12 * a.total_area());
  for (const char* g : {kFrontStripGroup, kRearStripGroup, kBracketGroup, kRoofGroup}) {
    const BoundaryGroup &ga = a.groups()[a.FindGroup(g)], &gb = b.groups()[b.FindGroup(g)];
    EXPECT_EQ(ga.end_face - ga.first_face, gb.end_face - gb.first_face) << g;
  }
}

TEST(FlowPanheadPlunge, TheAirDampsThePlunge) {
  // The mesh and step refinement of the same damping is a long test
  // (FlowBenchmark.PanheadPlungeDampingConverges).
  double power = 0;
  const double c = PlungeDamping(0.008, 2e-3, &power);
  std::printf(
      "plunge 5 mm at 20 Hz, 20 m/s, Re 40, body cells 8 mm, dt 2 ms: damping %.4f N s/m "
      "(must be > 0), mean power %.4f W (must be < 0)\n",
      c, power);
  EXPECT_GT(c, 0.0);      // the force opposes the velocity on average
  EXPECT_LT(power, 0.0);  // the air takes energy out of the motion
}

}  // namespace
}  // namespace panto::flow
