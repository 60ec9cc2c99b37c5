// Table 1's trio in miniature: a run's own loads fed back as "wind loads as known loads"
// reproduce its contact force; a steady lift raises the mean contact force by itself.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <numbers>

#include "panto/aero/aero_load_model.h"
#include "panto/cases/run.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/statistics.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

const std::string kSource = PANTO_SOURCE_DIR;

RunResult RunIn(const std::string& case_file, const std::vector<std::string>& overrides,
                const std::string& dir) {
  if (!dir.empty()) fs::remove_all(dir);
  return RunCase(LoadCase(kSource + "/data/cases/" + case_file, overrides), dir);
}

TEST(PrescribedLoads, QuasiSteadyLoadsFedBackReproduceTheContactForce) {
  const std::string dir = (fs::temp_directory_path() / "panto_qs").string();
  const RunResult qs = RunIn("open_air_360_quasi_steady.yaml", {"output.figures=false"}, dir);
  ASSERT_TRUE(qs.summary.ok());
  const RunResult known = RunIn("open_air_360_quasi_steady.yaml",
                                {"run.aero_model=prescribed", "output.figures=false",
                                 "aero.prescribed_file=" + dir + "/timeseries.csv"},
                                (fs::temp_directory_path() / "panto_known").string());
  ASSERT_TRUE(known.summary.ok());
  double worst = 0.0;
  for (size_t i = 0; i < qs.series.size(); ++i)
    worst =
        std::max(worst, std::fabs(qs.series.contact_force_n[i] - known.series.contact_force_n[i]));
  std::printf("quasi_steady vs its loads prescribed: largest contact-force difference %.3e N\n",
              worst);
  EXPECT_LT(worst, 1e-5);
}

TEST(PrescribedLoads, VaryingLoadsByPositionAndByTimeAgree) {
  // A 3 Hz lift on the strips, written along the line; the run's timeseries (by time) fed back.
  const fs::path dir = fs::temp_directory_path() / "panto_varying";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Table loads;
  loads.names = {"position_m", "lift_strip_support_n", "lift_bracket_n"};
  loads.columns.resize(3);
  for (int i = 0; i <= 8000; ++i) {
    const double x = 0.1 * i;
    loads.columns[0].push_back(x);
    loads.columns[1].push_back(20.0 + 10.0 * std::sin(2 * std::numbers::pi * 3.0 * x / 100.0));
    loads.columns[2].push_back(-5.0);
  }
  WriteCsvAtomic((dir / "loads.csv").string(), loads);
  const std::vector<std::string> common = {"run.aero_model=prescribed", "output.figures=false",
                                           "run.output_dt_s=0.001"};
  auto with = [&](std::string file) {
    auto o = common;
    o.push_back("aero.prescribed_file=" + file);
    return o;
  };
  const RunResult by_x = RunIn("open_air_360_no_wind.yaml", with((dir / "loads.csv").string()),
                               (dir / "by_x").string());
  const RunResult by_t =
      RunIn("open_air_360_no_wind.yaml", with((dir / "by_x/timeseries.csv").string()),
            (dir / "by_t").string());
  ASSERT_TRUE(by_x.summary.ok() && by_t.summary.ok());
  // The fed-back loads are the first run's loads sampled at 1 kHz and re-interpolated: the
  // difference is the linear interpolation error of a 3 Hz, 10 N sine at 1 ms, ~1e-3 N.
  double worst = 0.0;
  for (size_t i = 0; i < by_x.series.size(); ++i)
    worst =
        std::max(worst, std::fabs(by_x.series.contact_force_n[i] - by_t.series.contact_force_n[i]));
  std::printf("prescribed by position vs by time: largest contact-force difference %.3e N\n",
              worst);
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(by_x.summary.Signal("lift_strip_support")->stats.std, 7.0);
}

TEST(PrescribedLoads, SteadyLiftRaisesTheMeanContactForceByItself) {
  // The chain is linear while in contact: a steady net lift L on the head adds L to the mean
  // contact force (less the roof spring's share, ~1e-4 N).
  const RunResult none = RunIn("open_air_360_no_wind.yaml", {"output.figures=false"}, "");
  const RunResult qs = RunIn("open_air_360_quasi_steady.yaml", {"output.figures=false"}, "");
  const double rise = qs.summary.Signal("contact_force")->stats.mean -
                      none.summary.Signal("contact_force")->stats.mean;
  const double lift = qs.summary.Signal("lift_panhead")->stats.mean;
  std::printf("mean contact force rise %.4f N for a panhead lift of %.4f N\n", rise, lift);
  EXPECT_NEAR(rise, lift, 0.01);
  EXPECT_NEAR(lift, 21.14, 0.01);  // the paper's Table 1 difference the case is set up for
}

TEST(PrescribedLoads, MissingColumnOrShortFileIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "panto_badloads";
  fs::create_directories(dir);
  Table t{{"time_s", "lift_strip_support_n"}, {{0.0, 10.0}, {1.0, 1.0}}};
  WriteCsvAtomic((dir / "nobracket.csv").string(), t);
  try {
    PrescribedAeroLoads((dir / "nobracket.csv").string(), 0.0, 12.0, 0.0, 1200.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("covers [0, 10] but the run needs [0, 12]"),
              std::string::npos)
        << e.what();
  }
  try {
    PrescribedAeroLoads((dir / "nobracket.csv").string(), 0.0, 5.0, 0.0, 500.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing column 'lift_bracket_n'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace panto
