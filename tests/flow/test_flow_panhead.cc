// The panhead in the flow: the `cfd` load model's windows, and the aerodynamic damping of a
// plunging body at a Reynolds number low enough for a steady wake (no shedding to average out).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "panhead_fixture.h"
#include "panto/core/error.h"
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

TEST(CfdAeroLoads, AWindowRepeatedFromTheAcceptedStateGivesTheSameForces) {
  FlowCaseOptions o = CoarsePanheadCase(100.0, 1.8e-5);
  o.run.dt_s = 1e-4;
  const InflowState in{100.0, 101325.0, 1.225};
  CfdAeroLoads model(o, 0.0, in);
  model.Advance(Window(0.0, 2e-3, 0.0, 0.0, in));
  model.Accept();
  // An iteration that moved the strips differently, then the one that is kept: the model must
  // not remember the first.
  const AeroForces other = model.Advance(Window(2e-3, 4e-3, 0.0, 0.01, in));
  const AeroForces first = model.Advance(Window(2e-3, 4e-3, 0.0, 0.002, in));
  const AeroForces again = model.Advance(Window(2e-3, 4e-3, 0.0, 0.002, in));
  EXPECT_EQ(first[AeroBody::kStripSupport], again[AeroBody::kStripSupport]);
  EXPECT_EQ(first[AeroBody::kBracket], again[AeroBody::kBracket]);
  EXPECT_NE(first[AeroBody::kStripSupport], other[AeroBody::kStripSupport]);
  EXPECT_EQ(first[AeroBody::kArms], 0.0);  // the section has no arms
  EXPECT_EQ(model.steps(), 20 + 3 * 20);
  // A window that does not start where the accepted flow is.
  EXPECT_THROW(model.Advance(Window(3e-3, 5e-3, 0.0, 0.0, in)), Error);
  model.Accept();
  EXPECT_NO_THROW(model.Advance(Window(4e-3, 5e-3, 0.002, 0.002, in)));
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
