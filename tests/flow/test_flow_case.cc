// The flow case front end: fields written and read back, a small case run through panto's
// library entry point, and Couette's wall shear as a force.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "flow_fixture.h"
#include "panto/cases/flow_run.h"
#include "panto/core/io.h"
#include "panto/flow/flow_case.h"
#include "panto/flow/flow_output.h"

namespace panto::flow {
namespace {

namespace fs = std::filesystem;

TEST(FlowOutput, FieldsRoundTripThroughHdf5AndVtu) {
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 1.0, 6, 5, false),
                                {{"left", "right"}, {"bottom", "top"}});
  FlowSolver s(mesh, testing::NonDimensional(1e-3), {});
  s.Initialize(
      [](const Vec2& x, double) { return State(1.0 + 0.1 * x.x(), 0.3, -0.1 * x.y(), 1.0); });
  ASSERT_FALSE(s.Step(0.01).failed);
  const fs::path dir = fs::temp_directory_path() / "panto_flow_output";
  fs::create_directories(dir);
  WriteFieldsHdf5((dir / "fields.h5").string(), s);
  const std::vector<double> u =
      ReadHdf5Vector((dir / "fields.h5").string(), "/fields/conservative");
  ASSERT_EQ(u.size(), 4u * mesh.num_cells());
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(u[4 * c + k], s.conservative()(k, c));
  const std::vector<double> cells = ReadHdf5Vector((dir / "fields.h5").string(), "/mesh/cells");
  EXPECT_EQ(cells.size(), 4u * mesh.num_cells());
  EXPECT_EQ(ReadHdf5AttributeReal((dir / "fields.h5").string(), "/fields", "time_s"), s.time());
  WriteVtu((dir / "f.vtu").string(), s);
  std::stringstream text;
  text << std::ifstream(dir / "f.vtu").rdbuf();
  EXPECT_NE(text.str().find("NumberOfCells=\"30\""), std::string::npos);
  EXPECT_NE(text.str().find("Name=\"vorticity\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(FlowCase, ChannelCaseWritesItsRunDirectory) {
  const fs::path dir = fs::temp_directory_path() / "panto_flow_case";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "channel.yaml");
    f << "flow:\n"
         "  mesh: {source: rectangle, rectangle: {length_m: 1.0, height_m: 0.2, cells_x: 20, "
         "cells_y: 6}}\n"
         "  freestream: {velocity_mps: 30}\n"
         "  boundary: {inflow: [left], outflow: [right], wall: [bottom, top]}\n"
         "  time: {dt_s: 1.0e-4, end_time_s: 5.0e-4}\n"
         "  output: {probes_m: [0.5, 0.1], fields_every_s: 2.0e-4}\n";
  }
  const FlowCase c = LoadFlowCase((dir / "channel.yaml").string(), {});
  EXPECT_EQ(c.name, "channel");
  const FlowRunResult r = RunFlowCase(c, (dir / "out").string(), false);
  ASSERT_TRUE(r.ok()) << r.summary.outcome.failure;
  EXPECT_EQ(r.summary.steps, 5u);
  const Table forces = ReadCsv((dir / "out" / "forces.csv").string());
  EXPECT_EQ(forces.rows(), 6u);  // t = 0 and five steps
  EXPECT_GE(forces.Find("top_cd"), 0);
  const Table probes = ReadCsv((dir / "out" / "probes.csv").string());
  EXPECT_EQ(probes.rows(), 6u);
  for (const char* f : {"fields.pvd", "fields_0000.vtu", "fields_0003.vtu", "fields.h5", "mesh.msh",
                        "steps.csv", "summary.json", "case.yaml"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // The mesh written beside the results reads back as the same mesh.
  const Mesh again = Mesh::Build(ReadMshFile((dir / "out" / "mesh.msh").string()));
  EXPECT_EQ(again.num_cells(), 120);
  fs::remove_all(dir);
}

// The top wall of the Couette flow pulls the fluid with the shear stress mu U / H; the fluid
// pulls the wall back with the same force per unit length.
TEST(FlowCase, CouetteWallShearIsTheExactForce) {
  const double u_wall = 0.5, mu = 0.05, width = 0.25;
  const Mesh mesh = Mesh::Build(testing::Rectangle(width, 1, 2, 16, false), {{"left", "right"}});
  FlowOptions o = testing::NonDimensional(mu);
  o.time.max_inner = 100;
  o.time.pseudo_cfl = 10;
  BoundaryCondition bottom = testing::Condition("bottom", BoundaryKind::kWall);
  BoundaryCondition top = testing::Condition("top", BoundaryKind::kWall);
  bottom.wall_temperature_k = top.wall_temperature_k = 1.0;
  top.wall_velocity = [u_wall](double) { return Vec2(u_wall, 0); };
  FlowSolver s(mesh, o, {bottom, top});
  // From the exact solution (the temperature profile of test_flow_convergence.cc): the steady
  // state is reached in a few steps.
  const double rise = o.gas.prandtl * u_wall * u_wall / (8 * o.gas.cp());
  s.Initialize([&](const Vec2& x, double) {
    return State(1.0 / (1.0 + 4 * rise * x.y() * (1 - x.y())), u_wall * x.y(), 0, 1.0);
  });
  for (int k = 0; k < 10; ++k) ASSERT_FALSE(s.Step(1e6).failed);
  const double exact = mu * u_wall * width;  // shear stress times the wall's length
  const Vec2 on_top = s.Force("top").viscous, on_bottom = s.Force("bottom").viscous;
  std::printf("Couette wall force: top %.10g, bottom %.10g N/m, exact -/+ %.10g\n", on_top.x(),
              on_bottom.x(), exact);
  EXPECT_NEAR(on_top.x(), -exact, 1e-9 * exact);
  EXPECT_NEAR(on_bottom.x(), exact, 1e-9 * exact);
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

TEST(FlowGas, SutherlandsLawAndTheGasLaw) {
  GasOptions air;  // Sutherland: 1.716e-5 Pa s at 273.15 K, S = 110.4 K
  // Tabulated viscosity of air (e.g. White, Viscous Fluid Flow, table A-2): 1.846e-5 Pa s at
  // 300 K, 2.286e-5 at 400 K; Sutherland's law is within 0.5 % of them.
  constexpr double kTableTolerance = 5e-3;
  EXPECT_NEAR(air.Viscosity(273.15), 1.716e-5, 1e-20);
  EXPECT_NEAR(air.Viscosity(300.0) / 1.846e-5, 1.0, kTableTolerance);
  EXPECT_NEAR(air.Viscosity(400.0) / 2.286e-5, 1.0, kTableTolerance);
  GasOptions constant = air;
  constant.viscosity_law = ViscosityLaw::kConstant;
  EXPECT_EQ(constant.Viscosity(400.0), air.viscosity_pa_s);
  // Eq. 9: p = rho R T, and the conservative/primitive round trip.
  const State w = PrimitiveFromTemperature(1.2, 30.0, -4.0, 293.15, air.gas_constant_j_per_kg_k);
  EXPECT_NEAR(w[3], 1.2 * 287.05 * 293.15, 1e-9);
  const State back = ToPrimitive(ToConservative(w, air.gamma), air.gamma);
  EXPECT_LT((back - w).cwiseAbs().maxCoeff(), 1e-10);
  std::string error;
  GasOptions bad = air;
  bad.gamma = 1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("flow.gas.gamma = 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace panto::flow
