// `panto calibrate` (panto/calibration/calibration.h): synthetic recovery of known parameters
// (noise-free, from starts 20-30 % off), the coverage of the 95 % intervals over noisy
// replicates, a non-identifiable pair reported as such, statistics from a measured series equal
// to the run's, tied keys, and bad calibration files refused with one line naming the entry.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "panto/calibration/calibration.h"
#include "panto/cases/case.h"
#include "panto/cases/run.h"
#include "panto/cases/study_file.h"
#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"

namespace fs = std::filesystem;
using namespace panto;

namespace {

const std::string kData = std::string(PANTO_SOURCE_DIR) + "/data";
const std::string kNoWind = kData + "/cases/open_air_360_no_wind.yaml";
const std::string kQuasiSteady = kData + "/cases/open_air_360_quasi_steady.yaml";

std::string Exact(double v) { return study::FormatExact(v); }

// The synthetic problem: the no-wind case over 300 m, three pantograph parameters with known
// values, and the contact force's mean, std, max and min.
const std::vector<std::string> kKeys = {"pantograph.static_uplift_n", "pantograph.masses_kg[0]",
                                        "pantograph.dampings_ns_per_m[2]"};
const std::vector<double> kTruth = {90.0, 8.0, 60.0};
const std::vector<double> kStart = {70.0, 6.0, 75.0};  // 22 %, 25 %, 25 % off
const std::vector<std::string> kStatistics = {"contact_force_mean", "contact_force_std",
                                              "contact_force_max", "contact_force_min"};

std::string SyntheticBody(const std::vector<double>& measured, const std::vector<double>& sigma,
                          const std::string& settings, const std::vector<double>& start = kStart) {
  std::string b = "calibration:\n" + settings + "cases:\n  - case: " + kNoWind +
                  "\n    set: {run.distance_m: 300, output.figures: false}\n    measured:\n";
  for (size_t i = 0; i < kStatistics.size(); ++i)
    b += "      " + kStatistics[i] + ": {value: " + Exact(measured[i]) +
         ", sigma: " + Exact(sigma[i]) + "}\n";
  const double lo[] = {40, 3, 10}, hi[] = {150, 12, 200};
  b += "parameters:\n";
  for (size_t i = 0; i < kKeys.size(); ++i)
    b += "  " + kKeys[i] + ": {start: " + Exact(start[i]) + ", min: " + Exact(lo[i]) +
         ", max: " + Exact(hi[i]) + "}\n";
  return b;
}

// The statistics panto gives at the true parameters; on one thread and on two, the same bits
// (the passages share the roof motion and the inflow read-only).
std::vector<double> TrueStatistics() {
  const CalibrationSpec spec =
      ParseCalibration(SyntheticBody({1, 1, 1, 1}, {1, 1, 1, 1}, "  global: none\n"), "truth.yaml");
  CalibrationObjective one(spec, 1), two(spec, 2);
  const auto e = one.Evaluate(kTruth);
  const auto batch = two.Evaluate(std::vector<std::vector<double>>{kStart, kTruth, kTruth});
  EXPECT_TRUE(e.ok) << e.failure;
  EXPECT_TRUE(one.reuses_inputs());
  EXPECT_EQ(batch[1].statistics, e.statistics);
  EXPECT_EQ(batch[2].statistics, e.statistics);
  EXPECT_NE(batch[0].statistics, e.statistics);
  EXPECT_EQ(two.evaluations(), 3u);
  return e.statistics;
}

const std::vector<double> kSigma = {0.1, 0.1, 0.25, 0.25};  // N

TEST(Calibration, RecoversKnownParametersFromStartsOffByAQuarter) {
  const std::vector<double> truth_stats = TrueStatistics();
  for (const char* global : {"none", "crs2"}) {
    const CalibrationSpec spec = ParseCalibration(
        SyntheticBody(truth_stats, kSigma, std::string("  global: ") + global + "\n"), "syn.yaml");
    CalibrationOptions o;  // threads: the environment's (one a test under ctest)
    const CalibrationResult r = Calibrate(spec, o);
    ASSERT_EQ(r.status, "converged") << global << ": " << r.message;
    for (size_t i = 0; i < kKeys.size(); ++i) {
      const double error = std::fabs(r.parameters[i].value / kTruth[i] - 1.0);
      std::printf("global %-5s %-34s truth %6.3f fitted %10.6f (%.2e relative; tolerance 1e-2)\n",
                  global, kKeys[i].c_str(), kTruth[i], r.parameters[i].value, error);
      EXPECT_LT(error, 1e-2) << kKeys[i];
      EXPECT_TRUE(r.parameters[i].identifiable);
      ASSERT_TRUE(r.parameters[i].std.has_value());
    }
    EXPECT_LT(r.chi_square, 1e-3);
    EXPECT_TRUE(r.non_identifiable.empty());
    EXPECT_EQ(r.dof, 1);
  }
}

// Over 100 replicates of the measurements with Gaussian noise of the stated sigmas, the 95 %
// intervals hold the true value in 90-98 % of them (a wrong covariance, or one not scaled back
// from the bounds, fails this by far). Each fit starts at the truth: the coverage is a property
// of the interval at the optimum (the test above covers the way there);
// PANTO_COVERAGE_REPLICATES=N runs N replicates instead.
TEST(Calibration, NinetyFivePercentIntervalsCoverTheTruth) {
  const std::vector<double> truth_stats = TrueStatistics();
  std::mt19937_64 rng(20261217);
  std::normal_distribution<double> normal(0.0, 1.0);
  const char* env = std::getenv("PANTO_COVERAGE_REPLICATES");
  const int replicates = env ? std::max(1, std::atoi(env)) : 100;
  std::vector<int> covered(kKeys.size(), 0);
  int converged = 0;
  for (int k = 0; k < replicates; ++k) {
    std::vector<double> noisy = truth_stats;
    for (size_t i = 0; i < noisy.size(); ++i) noisy[i] += kSigma[i] * normal(rng);
    const CalibrationSpec spec =
        ParseCalibration(SyntheticBody(noisy, kSigma, "  global: none\n", kTruth), "noisy.yaml");
    CalibrationOptions o;  // threads: the environment's (one a test under ctest)
    const CalibrationResult r = Calibrate(spec, o);
    if (r.status != "converged") continue;
    ++converged;
    for (size_t i = 0; i < kKeys.size(); ++i)
      if (r.parameters[i].std && r.parameters[i].ci95_low <= kTruth[i] &&
          kTruth[i] <= r.parameters[i].ci95_high)
        ++covered[i];
  }
  EXPECT_EQ(converged, replicates);
  for (size_t i = 0; i < kKeys.size(); ++i) {
    const double coverage = 100.0 * covered[i] / replicates;
    std::printf(
        "%-34s 95 %% interval covers the truth in %.0f %% of %d replicates "
        "(tolerance 90-98 %%)\n",
        kKeys[i].c_str(), coverage, replicates);
    EXPECT_GE(coverage, 90.0) << kKeys[i];
    EXPECT_LE(coverage, 98.0) << kKeys[i];
  }
}

// The quasi-steady lift is cl * area * q: the statistics see only the product, so the two
// parameters are one combination the data cannot split.
TEST(Calibration, ReportsAPairThatOnlyActsAsAProductAsNotIdentifiable) {
  const std::string body = "calibration: {global: none}\ncases:\n  - case: " + kQuasiSteady +
                           "\n    set: {run.distance_m: 200}\n    measured:\n"
                           "      contact_force_mean: {value: 95, sigma: 0.5}\n"
                           "      contact_force_std: {value: 22.5, sigma: 0.5}\n"
                           "parameters:\n"
                           "  aero.bracket.cl: {start: 0.08, min: 0.01, max: 0.3}\n"
                           "  aero.bracket.area_m2: {start: 0.12, min: 0.02, max: 0.5}\n";
  const CalibrationResult r = Calibrate(ParseCalibration(body, "pair.yaml"), {});
  ASSERT_EQ(r.non_identifiable.size(), 1u) << r.covariance;
  EXPECT_EQ(r.non_identifiable[0].step.size(), 2u);
  for (const auto& e : r.parameters) {
    EXPECT_FALSE(e.identifiable) << e.key;
    EXPECT_FALSE(e.std.has_value()) << e.key;
  }
  EXPECT_NE(r.covariance.find("rank-deficient"), std::string::npos) << r.covariance;
  std::printf("%s (singular value ratio %.2e; threshold 1e-6)\n",
              r.non_identifiable[0].Describe().c_str(), r.non_identifiable[0].singular_value_ratio);
  // The step keeps cl * area: d(cl)/cl = -d(area)/area.
  const double dcl = r.non_identifiable[0].step[0].second;
  const double darea = r.non_identifiable[0].step[1].second;
  EXPECT_NEAR(dcl / r.parameters[0].value, -darea / r.parameters[1].value, 1e-3);
}

// aero.lift_scale multiplies every body's lift of an instantaneous model, so an aerodynamic
// scale can be fitted whatever the model; a windowed model refuses it.
TEST(Calibration, TheLiftScaleIsAParameterOfAnyInstantaneousModel) {
  auto lift = [](double scale) {
    const Case c =
        LoadCase(kQuasiSteady, {"run.distance_m=200", "aero.lift_scale=" + Exact(scale)});
    return RunStatistics(RunCase(c, ""));
  };
  const auto one = lift(1.0), half_again = lift(1.5);
  EXPECT_NEAR(half_again.at("lift_panhead_mean"), 1.5 * one.at("lift_panhead_mean"), 1e-9);
  const std::string body = "calibration: {global: none}\ncases:\n  - case: " + kQuasiSteady +
                           "\n    set: {run.distance_m: 200}\n    measured:\n"
                           "      contact_force_mean: {value: " +
                           Exact(half_again.at("contact_force_mean")) +
                           ", sigma: 0.5}\n"
                           "parameters:\n  aero.lift_scale: {start: 1, min: 0, max: 3}\n";
  const CalibrationResult r = Calibrate(ParseCalibration(body, "scale.yaml"), {});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.parameters[0].value, 1.5, 1e-4);
  EXPECT_THROW(LoadCase(kData + "/cases/coupled_open_360.yaml", {"aero.lift_scale=2"}), Error);
}

TEST(Calibration, SeriesStatisticsAreTheRunsOwn) {
  const fs::path dir = fs::temp_directory_path() / "panto_calibration_series";
  fs::remove_all(dir);
  const Case c =
      LoadCase(kNoWind, {"run.distance_m=200", "run.stats_skip_m=20", "output.figures=false"});
  const RunResult run = RunCase(c, dir.string());
  const auto stats = RunStatistics(run);
  const std::string body = "cases:\n  - case: " + kNoWind +
                           "\n    set: {run.distance_m: 200, run.stats_skip_m: 20}\n"
                           "    measured_series:\n      file: " +
                           (dir / "timeseries.csv").string() +
                           "\n      sigma: {contact_force_mean: 1, contact_force_std: 1, "
                           "contact_force_max: 3, contact_force_min: 3}\n"
                           "parameters:\n  pantograph.static_uplift_n: {start: 70, min: 50, "
                           "max: 100}\n";
  const CalibrationSpec spec = ParseCalibration(body, "series.yaml");
  ASSERT_EQ(spec.cases[0].measured.size(), 4u);
  for (const auto& m : spec.cases[0].measured)
    EXPECT_NEAR(m.value, stats.at(m.name), 1e-6 * std::fabs(stats.at(m.name))) << m.name;
  // A NaN cell, and a file without the force, are refused naming the file.
  WriteTextFileAtomic((dir / "nan.csv").string(),
                      "position_m,contact_force_n\n0,70\n1,nan\n2,71\n");
  WriteTextFileAtomic((dir / "nocol.csv").string(), "position_m,force\n0,70\n1,71\n");
  for (const auto& [file, expected] : std::vector<std::pair<std::string, std::string>>{
           {"nan.csv", "nan.csv:3: column 'contact_force_n' = 'nan': not a finite number"},
           {"nocol.csv", "missing column 'contact_force_n'"}}) {
    std::string b = body;
    b.replace(b.find((dir / "timeseries.csv").string()), (dir / "timeseries.csv").string().size(),
              (dir / file).string());
    try {
      ParseCalibration(b, "series.yaml");
      ADD_FAILURE() << file << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(Calibration, TiedKeysTakeOneValue) {
  const std::string body = "cases:\n  - case: " + kNoWind +
                           "\n    measured: {contact_force_mean: {value: 80, sigma: 1}}\n"
                           "parameters:\n  pantograph.dampings_ns_per_m[0]: {start: 5, min: 0, "
                           "max: 50, tied: ['pantograph.dampings_ns_per_m[1]']}\n";
  const CalibrationSpec spec = ParseCalibration(body, "tied.yaml");
  const auto o = ParameterOverrides(spec, {12.5});
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0], "pantograph.dampings_ns_per_m[0]=12.5");
  EXPECT_EQ(o[1], "pantograph.dampings_ns_per_m[1]=12.5");
  const Case c = LoadCase(kNoWind, o);
  EXPECT_EQ(c.options.pantograph.dampings_ns_per_m[0], 12.5);
  EXPECT_EQ(c.options.pantograph.dampings_ns_per_m[1], 12.5);
  EXPECT_EQ(c.options.pantograph.dampings_ns_per_m[2], 70.0);  // the file's, kept
}

TEST(Calibration, WritesTheDirectoryAndAnIncludableParameterSet) {
  const fs::path dir = fs::temp_directory_path() / "panto_calibration_dir";
  fs::remove_all(dir);
  const std::string body = "calibration: {global: none}\ncases:\n  - case: " + kNoWind +
                           "\n    set: {run.distance_m: 200}\n"
                           "    measured: {contact_force_mean: {value: 85, sigma: 0.5}}\n"
                           "parameters:\n  pantograph.static_uplift_n: {start: 70, min: 50, "
                           "max: 120}\n";
  CalibrationOptions o;
  o.out_dir = dir.string();
  o.figures = false;
  const CalibrationResult r = Calibrate(ParseCalibration(body, "dir.yaml"), o);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto j = nlohmann::json::parse(ReadTextFile((dir / "calibration.json").string()));
  const auto& p = j["parameters"]["pantograph.static_uplift_n"];
  EXPECT_NEAR(p["value"].get<double>(), r.parameters[0].value, 1e-9);
  EXPECT_GT(p["std"].get<double>(), 0.0);
  EXPECT_EQ(p["ci95"].size(), 2u);
  EXPECT_EQ(j["status"], "converged");
  // The calibrated set, included in a case, gives the fitted mean again.
  const fs::path case_path = dir / "uses_it.yaml";
  WriteTextFileAtomic(case_path.string(),
                      "run: {speed_mps: 100, distance_m: 200}\npantograph: {include: "
                      "./calibrated.yaml}\ncatenary: {include: paper_eq2}\n");
  const RunResult again = RunCase(LoadCase(case_path.string(), {}), "");
  EXPECT_NEAR(RunStatistics(again).at("contact_force_mean"), r.statistics[0].fitted, 1e-6);
  // A directory of other files is refused before any passage.
  const fs::path other = fs::temp_directory_path() / "panto_calibration_other";
  fs::create_directories(other);
  WriteTextFileAtomic((other / "notes.txt").string(), "mine\n");
  o.out_dir = other.string();
  EXPECT_THROW(Calibrate(ParseCalibration(body, "dir.yaml"), o), Error);
}

TEST(Calibration, RefusesBadFilesNamingTheEntry) {
  const std::string head = "cases:\n  - case: " + kNoWind + "\n";
  const std::string measured = "    measured: {contact_force_mean: {value: 80, sigma: 1}}\n";
  const std::string param =
      "parameters:\n  pantograph.static_uplift_n: {start: 70, min: 50, max: 100}\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {head + measured + "parameters:\n  pantograph.static_uplft_n: {start: 1, min: 0, max: 2}\n",
       "parameters.pantograph.static_uplft_n: no such case key; did you mean "
       "pantograph.static_uplift_n?"},
      {head + measured +
           "parameters:\n  pantograph.static_uplift_n: {start: 70, min: 100, max: 50}\n",
       "min = 100 is not below max = 50"},
      {head + measured +
           "parameters:\n  pantograph.static_uplift_n: {start: 170, min: 50, max: 100}\n",
       "parameters.pantograph.static_uplift_n.start = 170: outside [50, 100]"},
      {head + param, "cases[0]: no measured statistics"},
      {head + "    measured: {contact_force_avg: {value: 80, sigma: 1}}\n" + param,
       "unknown statistic contact_force_avg; did you mean contact_force_std?"},
      {head + "    measured: {contact_force_mean: {value: 80, sigma: 0}}\n" + param,
       "contact_force_mean.sigma = 0: must be > 0"},
      {head + measured + "parameters:\n  pantograph.masses_kg: {start: 1, min: 0.5, max: 2}\n",
       "a list of reals; fit one element, written pantograph.masses_kg[0]"},
      {head + measured + "parameters:\n  pantograph.masses_kg[5]: {start: 1, min: 0.5, max: 2}\n",
       "pantograph.masses_kg[5]: the list has 3 elements"},
      {head + measured + "parameters:\n  pantograph.masses_kg[0]: {start: 1, min: 0, max: 2}\n",
       "parameters.pantograph.masses_kg[0] = 0 (a bound) in cases[0]"},
      {head + measured + "parameters:\n  pantograph.model: {start: 1, min: 0, max: 2}\n",
       "a choice key; a calibration fits real numbers"},
      {head + measured +
           "parameters:\n  pantograph.static_uplift_n: {start: 70, min: 50, max: 100, "
           "tied: [pantograph.static_uplift_n]}\n",
       "pantograph.static_uplift_n is fitted twice"},
      {head + "    set: {pantograph.static_uplift_n: 80}\n" + measured + param,
       "cases[0].set: pantograph.static_uplift_n is also a fitted parameter"},
      {"cases:\n  - case: " + kData + "/cases/coupled_open_360.yaml\n" + measured + param,
       "run.aero_model = cfd is coupled window by window"},
      {head + "    measured_series: {file: nowhere.csv, sigma: {contact_force_mean: 1}}\n" + param,
       "measured_series.file: nowhere.csv is not a file"},
      {"calibration: {global: simplex}\n" + head + measured + param,
       "calibration.global = simplex: must be one of crs2, direct_l, mlsl, none"},
      {"calibrate: {}\n" + head + measured + param,
       "unknown key calibrate; did you mean calibration?"},
      {head + measured, "parameters: a map of case keys to fit"},
      {"cases: []\n" + param, "cases: a list of at least one case"},
  };
  for (const auto& [text, expected] : bad) {
    try {
      ParseCalibration(text, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const Error& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind("bad.yaml", 0), 0u) << message;
      EXPECT_NE(message.find(expected), std::string::npos) << message << "\nexpected: " << expected;
    }
  }
}

}  // namespace
