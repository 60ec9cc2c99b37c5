// The full-order coupled passage (aero_model: cfd) on a coarse panhead: order of accuracy by
// self-convergence, the snapshot file, restart after a kill, a diverging run's stop, bad input.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "panto/cases/run.h"
#include "panto/cases/verification.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/snapshots.h"
#include "panto/flow/cfd_aero.h"
#include "panto/flow/flow_case.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

std::string CoupledCasePath() { return CoupledVerificationCase(); }
std::vector<std::string> LowSpeedCoupled(double distance, double window) {
  return LowSpeedCoupledOverrides(distance, window, false);
}

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_coupled_" + name);
  fs::remove_all(dir);
  return dir.string();
}

TEST(CoupledPassage, TightCouplingIsSecondOrderInTheWindow) {
  // Windows (= flow steps) of 0.4, 0.2 and 0.1 ms over 10 ms, the coupling converged to 1e-8
  // and the flow's inner iterations deep, every level from the same flow at t = 0, so that the
  // differences are the window's: the strip displacement's order and the lift's, each judged.
  int found = 0;
  for (const auto& check : VerificationChecks()) {
    if (check.name != "coupling.panhead_tight_order" &&
        check.name != "coupling.panhead_tight_lift_order")
      continue;
    ++found;
    const CheckResult r = RunVerificationCheck(check);
    std::printf("%s: observed order %.2f (expected >= %.1f): %s\n", check.name.c_str(), r.measured,
                r.expected, r.detail.c_str());
    EXPECT_TRUE(r.pass) << check.name;
  }
  EXPECT_EQ(found, 2);
}

TEST(CoupledPassage, SnapshotsHoldOneSamplePerWindowAndRoundTrip) {
  const std::string dir = TempDir("snapshots");
  auto overrides = LowSpeedCoupled(0.05, 1e-4);
  overrides.push_back("coupling.fields_every=5");
  const Case c = LoadCase(CoupledCasePath(), overrides);
  const RunResult r = RunCase(c, dir);
  ASSERT_TRUE(r.summary.ok()) << r.summary.outcome.failure;
  const SnapshotSet s = ReadSnapshots(dir + "/snapshots.h5");
  ASSERT_TRUE(r.summary.windowed);
  const long windows = r.summary.windowed->run.coupling.windows;
  EXPECT_EQ(static_cast<long>(s.size()), windows);
  EXPECT_EQ(s.case_yaml, c.text);
  EXPECT_EQ(s.case_name, c.name);
  EXPECT_DOUBLE_EQ(s.parameters.at("speed_mps"), 20.0);
  EXPECT_DOUBLE_EQ(s.parameters.at("tunnel_area_m2"), c.options.tunnel.area_m2);
  for (const char* name :
       {"u_rel_mps", "p_pa", "rho_kgm3", "z_strip_support_m", "w_bracket_mps", "z_roof_m"})
    EXPECT_EQ(s.inputs.count(name), 1u) << name;
  for (const char* name : {"lift_strip_support_n", "lift_bracket_n", "drag_panhead_n"})
    EXPECT_EQ(s.outputs.count(name), 1u) << name;
  EXPECT_EQ(s.field_time_s.size(), static_cast<size_t>(windows / 5));
  EXPECT_EQ(s.mesh_cells.size(), s.fields.front().size());  // 4 per cell each
  // The lift of a window's end is the timeseries' where a sample falls on it (every 5 windows).
  const int b = static_cast<int>(AeroBody::kStripSupport);
  for (size_t k = 4; k < s.size(); k += 5) {
    const size_t i = (k + 1) / 5;
    EXPECT_NEAR(s.outputs.at("lift_strip_support_n")[k], r.series.lift_n[b][i], 1e-9)
        << "window " << k << " against sample " << i;
    EXPECT_NEAR(s.inputs.at("u_rel_mps")[k], 20.0, 1e-12);
  }
  // Written and read back: every value the same.
  SnapshotSet copy = s;
  WriteSnapshots(dir + "/copy.h5", copy);
  const SnapshotSet again = ReadSnapshots(dir + "/copy.h5");
  EXPECT_EQ(again.time_s, s.time_s);
  EXPECT_EQ(again.inputs, s.inputs);
  EXPECT_EQ(again.outputs, s.outputs);
  EXPECT_EQ(again.fields, s.fields);
  EXPECT_EQ(again.parameters, s.parameters);
  fs::remove_all(dir);
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

TEST(CoupledPassage, ResumeAfterAKillGivesTheSameSeries) {
  // The uninterrupted run, and the same run killed (SIGKILL) once it has written a checkpoint,
  // then resumed: the snapshot series must agree exactly.
  const std::string whole = TempDir("whole"), killed = TempDir("killed");
  auto overrides = LowSpeedCoupled(0.2, 1e-4);
  overrides.push_back("coupling.checkpoint_every=30");
  std::string sets;
  for (const auto& o : overrides) sets += " --set " + Quote(o);
  const std::string panto = PANTO_BINARY;
  const std::string run = panto + " run " + CoupledCasePath() + " --quiet" + sets;
  ASSERT_EQ(std::system((run + " --out " + whole + " > /dev/null 2>&1").c_str()), 0);
  // The killed run names its case relative to its working directory and is resumed from
  // another: the checkpoint must not depend on where the run was started.
  const fs::path case_path = CoupledCasePath();
  const std::string relative_run = "cd " + Quote(case_path.parent_path().string()) + " && " +
                                   panto + " run " + case_path.filename().string() + " --quiet" +
                                   sets;
  const std::string kill_script =
      "( " + relative_run + " --out " + killed + " > /dev/null 2>&1 & pid=$!; " + "while [ ! -f " +
      killed + "/.partial/checkpoint.h5 ] && kill -0 $pid 2>/dev/null; do sleep 0.02; " +
      "done; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null; exit 0 )";
  ASSERT_EQ(std::system(kill_script.c_str()), 0);
  // Unfinished, the run is still in its staging folder.
  ASSERT_TRUE(fs::exists(killed + "/.partial/checkpoint.h5")) << "no checkpoint was written";
  ASSERT_FALSE(fs::exists(killed + "/summary.json")) << "the run finished before it was killed";
  ASSERT_EQ(
      std::system(
          ("cd / && " + panto + " run --quiet --resume " + killed + " > /dev/null 2>&1").c_str()),
      0);
  const SnapshotSet a = ReadSnapshots(whole + "/snapshots.h5");
  const SnapshotSet b = ReadSnapshots(killed + "/snapshots.h5");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.time_s, b.time_s);
  for (const auto& [name, v] : a.outputs) EXPECT_EQ(v, b.outputs.at(name)) << name;
  for (const auto& [name, v] : a.inputs) EXPECT_EQ(v, b.inputs.at(name)) << name;
  const Table ta = ReadCsv(whole + "/timeseries.csv"), tb = ReadCsv(killed + "/timeseries.csv");
  ASSERT_EQ(ta.names, tb.names);
  for (size_t k = 0; k < ta.columns.size(); ++k)
    EXPECT_EQ(ta.columns[k], tb.columns[k]) << ta.names[k];
  EXPECT_FALSE(fs::exists(killed + "/checkpoint.h5")) << "a finished run keeps no checkpoint";
  EXPECT_FALSE(fs::exists(killed + "/.partial")) << "the finished run left its staging folder";
  // The resumed run's counters are the whole run's: every window restarts the integrator and
  // repeats the flow's steps from its accepted state, so the counts match exactly.
  const auto ka = nlohmann::json::parse(std::ifstream(whole + "/summary.json"))["coupling"];
  const auto kb = nlohmann::json::parse(std::ifstream(killed + "/summary.json"))["coupling"];
  for (const char* counter : {"windows", "iterations", "integrator_steps", "flow_steps",
                              "flow_residual_evaluations", "flow_steps_not_converged"})
    EXPECT_EQ(ka[counter], kb[counter]) << counter;
  EXPECT_FALSE(kb["resumed_from_s"].is_null());
  std::printf(
      "killed after its first checkpoint and resumed: %zu windows, series and counters "
      "identical\n",
      b.size());
  fs::remove_all(whole);
  fs::remove_all(killed);
}

TEST(CoupledPassage, ADivergingRunStopsWithAMessageAndKeepsItsLastCheckpoint) {
  // Windows of 50 ms at 360 km/h: the coupled solution runs away (the 2D section's lift pulls
  // the strip off the wire and the steps are far too long to follow it) until the motion would
  // invert the mesh. The run must stop there, say so, and leave the last good checkpoint.
  const std::string dir = TempDir("diverging");
  const std::vector<std::string> overrides = {
      "run.distance_m=80",
      "run.stats_skip_m=0",
      "output.figures=false",
      "coupling.window_s=0.05",
      "coupling.checkpoint_every=1",
      "coupling.warmup_s=0",
      LowSpeedFlowOverrides(0.05, false, ", flow.gas.viscosity_law=sutherland")};
  const RunResult r = RunCase(LoadCase(CoupledCasePath(), overrides), dir);
  ASSERT_FALSE(r.summary.ok());
  const std::string& message = r.summary.outcome.failure;
  std::printf("diverging run: %s\n", message.c_str());
  EXPECT_NE(message.find("window ["), std::string::npos);
  EXPECT_NE(message.find("inverts"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/checkpoint.h5"));
  const auto summary = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  const double t_checkpoint = ReadHdf5Vector(dir + "/checkpoint.h5", "/meta/time_s").at(0);
  EXPECT_GT(t_checkpoint, 0.0);
  EXPECT_LE(t_checkpoint, r.series.time_s.back() + 1e-12);
  fs::remove_all(dir);
}

TEST(CoupledPassage, LooseCouplingPassesOncePerWindow) {
  auto overrides = LowSpeedCoupled(0.1, 1e-4);
  overrides.push_back("coupling.mode=loose");
  const RunResult r = RunCase(LoadCase(CoupledCasePath(), overrides), "");
  ASSERT_TRUE(r.summary.ok()) << r.summary.outcome.failure;
  ASSERT_TRUE(r.summary.windowed);
  EXPECT_EQ(r.summary.windowed->options.mode, CouplingMode::kLoose);
  const CouplingCounters& k = r.summary.windowed->run.coupling;
  EXPECT_EQ(k.iterations, k.windows);
}

TEST(CoupledPassage, BadInputIsRefusedNamingTheKey) {
  auto expect_error = [](std::vector<std::string> overrides, const std::string& needle) {
    overrides.push_back("run.distance_m=1");
    overrides.push_back("run.stats_skip_m=0");
    try {
      RunCase(LoadCase(CoupledCasePath(), overrides), "");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({"coupling.flow_case=does_not_exist.yaml"}, "coupling.flow_case: ");
  expect_error({"coupling.flow_case=" + std::string(PANTO_SOURCE_DIR) +
                "/data/cases/flow_cylinder_2d2.yaml"},
               "has no panhead mesh");
  expect_error({"coupling.window_s=2e-5"}, "shorter than the flow step");
  expect_error({"coupling.tolerance=2"}, "coupling.tolerance");
  expect_error({"coupling.acceleration=newton"}, "coupling.acceleration");
  expect_error({"coupling.flow_overrides=[flow.time.scheme=rk3]"}, "bdf2_dual_time");
}

TEST(CoupledPassage, TheShippedCoupledCasesRunSpalartAllmarasWithTheWallFunction) {
  // The full order's default (issue 28): SA-neg with Spalding's wall function on 8 wall layers
  // growing by 1.25 from 0.5 mm, the mean flow's update on the eddy viscosity of the iteration's
  // start (jacobi); the verification's coupled case keeps the laminar section.
  for (const char* name : {"coupled_open_360", "coupled_tunnel_360", "coupled_tunnel_360_vibration",
                           "coupled_tunnel_420", "coupled_tunnel_420_vibration"}) {
    const Case c = LoadCase(std::string(PANTO_SOURCE_DIR) + "/data/cases/" + name + ".yaml", {});
    const auto& cfd = dynamic_cast<const flow::CfdOptions&>(c.options.aero_models.at("cfd"));
    const flow::FlowCaseOptions f = flow::LoadFlowCase(cfd.flow_case, cfd.flow_overrides).options;
    EXPECT_EQ(f.flow.turbulence.model, flow::TurbulenceModel::kSaNeg) << name;
    EXPECT_EQ(f.flow.turbulence.wall_treatment, flow::WallTreatment::kWallFunction) << name;
    EXPECT_EQ(f.mesh.panhead.layers, 8) << name;
    EXPECT_EQ(f.mesh.panhead.layer_growth, 1.25) << name;
    EXPECT_EQ(f.flow.turbulence.coupling, flow::TurbulenceCoupling::kJacobi) << name;
  }
  const Case verification = LoadCase(CoupledCasePath(), {});
  const auto& cfd =
      dynamic_cast<const flow::CfdOptions&>(verification.options.aero_models.at("cfd"));
  EXPECT_EQ(flow::LoadFlowCase(cfd.flow_case, {}).options.flow.turbulence.model,
            flow::TurbulenceModel::kNone);
}

}  // namespace
}  // namespace panto
