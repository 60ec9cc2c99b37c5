// What a run leaves in its directory: the phase portrait past the start-up, the tunnel's
// position-time diagram. (An earlier run kept whole until the next is done: tests/unit/test_io.cc
// and cli.bad_input.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "panto/cases/case.h"
#include "panto/cases/run.h"
#include "panto/core/io.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

const std::string kSource = PANTO_SOURCE_DIR;

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "panto_test_run_directory" / name;
  fs::remove_all(dir);
  return dir.string();
}

nlohmann::json Summary(const std::string& dir) {
  return nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
}

TEST(RunDirectory, ThePhasePortraitStartsPastTheStartUp) {
  const std::string no_wind = kSource + "/data/cases/open_air_360_no_wind.yaml";
  const std::string dir = TempDir("phase");
  auto first_position = [&] {
    return ReadCsv(dir + "/phase.csv").Column("position_m", "").front();
  };
  // No statistics stretch left out: the portrait still starts 50 m in (output.phase_skip_m).
  RunCase(LoadCase(no_wind, {"run.distance_m=120", "output.figures=false"}), dir);
  EXPECT_NEAR(first_position(), 50.0, 0.05);
  EXPECT_EQ(Summary(dir)["phase_start_m"], first_position());
  // A longer statistics skip wins; a zero phase skip draws from the statistics' start.
  RunCase(LoadCase(no_wind, {"run.distance_m=120", "run.stats_skip_m=70", "output.figures=false"}),
          dir);
  EXPECT_NEAR(first_position(), 70.0, 0.05);
  RunCase(
      LoadCase(no_wind, {"run.distance_m=120", "output.phase_skip_m=0", "output.figures=false"}),
      dir);
  EXPECT_NEAR(first_position(), 0.0, 1e-9);
  // A run shorter than the skip keeps its whole stretch rather than an empty portrait.
  RunCase(LoadCase(no_wind, {"run.distance_m=30", "output.figures=false"}), dir);
  EXPECT_NEAR(first_position(), 0.0, 1e-9);
  fs::remove_all(dir);
}

// A start off the wire (the lift at the start pulling harder than the static uplift) is the
// free pantograph's equilibrium, metres below the wire: the run says so in its warnings.
TEST(RunDirectory, AStartOffTheWireIsWarnedOf) {
  const std::string quasi = kSource + "/data/cases/open_air_360_quasi_steady.yaml";
  auto warned = [](const RunResult& r) {
    return std::any_of(
        r.summary.warnings.begin(), r.summary.warnings.end(),
        [](const std::string& w) { return w.find("the strip starts off the wire") == 0; });
  };
  const RunResult pulled = RunCase(
      LoadCase(quasi, {"run.distance_m=30", "aero.lift_scale=-20", "output.figures=false"}), "");
  EXPECT_FALSE(pulled.summary.passage.initially_in_contact);
  EXPECT_TRUE(warned(pulled));
  const RunResult pressed =
      RunCase(LoadCase(quasi, {"run.distance_m=30", "output.figures=false"}), "");
  EXPECT_TRUE(pressed.summary.passage.initially_in_contact);
  EXPECT_FALSE(warned(pressed));
}

TEST(RunDirectory, ATunnelRunWritesThePositionTimeDiagramOfItsWaves) {
  const std::string dir = TempDir("tunnel");
  const RunResult r = RunCase(
      LoadCase(kSource + "/data/cases/paper_tunnel_360.yaml", {"output.figures=false"}), dir);
  ASSERT_TRUE(r.summary.ok());
  // 101 points along the tunnel each 10 ms over the 8 s passage, a blank line after each time.
  std::ifstream in(dir + "/pressure_xt.dat");
  long points = 0, blanks = 0;
  double largest = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    if (line[0] == '#') continue;
    double t, x, kpa;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf", &t, &x, &kpa), 3) << line;
    largest = std::max(largest, std::abs(kpa));
    ++points;
  }
  EXPECT_EQ(blanks, 801);
  EXPECT_EQ(points, 801 * 101);
  // The same waves the probes saw: the largest gauge pressure anywhere in the tunnel is the
  // largest at any probe or more (within 5 %: the field is read every 10 ms, the probes every
  // millisecond), and of the few kPa the paper's tunnel sees.
  double probe_peak = 0;
  const nlohmann::json summary = Summary(dir);  // kept: the loop reads into it
  for (const auto& p : summary["inflow_info"]["probes"])
    probe_peak = std::max({probe_peak, std::abs(p["max_gauge_pa"].get<double>()),
                           std::abs(p["min_gauge_pa"].get<double>())});
  EXPECT_GE(1e3 * largest, probe_peak * 0.95);
  EXPECT_LT(largest, 20.0);
  EXPECT_TRUE(fs::exists(dir + "/pressure_xt_train.dat"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace panto
