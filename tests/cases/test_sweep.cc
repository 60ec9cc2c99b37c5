// `panto sweep` (panto/cases/sweep.h): the sweep file, its points, a row against the single run
// of its point, threads against one thread, a resumed sweep, failed points, the check points.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "panto/cases/run.h"
#include "panto/cases/sweep.h"
#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"

namespace fs = std::filesystem;
using namespace panto;

namespace {

const std::string kData = std::string(PANTO_SOURCE_DIR) + "/data";

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_sweep_" + name);
  fs::remove_all(dir);
  return dir.string();
}

// A sweep file written to a temporary folder, its case given by an absolute path.
std::string WriteSweep(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "panto_sweep_files";
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  WriteTextFileAtomic(path, body);
  return path;
}

// Short open-air passages under the surrogate: 60 m, so that a point takes milliseconds.
std::string SmallSweepBody(const std::string& axes, const std::string& extra = "",
                           const std::string& set_extra = "") {
  return "sweep:\n  case: " + kData +
         "/cases/open_air_360_quasi_steady.yaml\n"
         "  aero_model: rom\n" +
         extra + "  set:\n    run.distance_m: 60\n    output.figures: false\n" + set_extra +
         "axes:\n" + axes;
}

const std::string kSpeedAreaAxes =
    "  - key: run.speed_mps\n    values: [250, 330, 410]\n    unit: km/h\n"
    "  - key: catenary.stiffness_max_n_per_m\n    from: 6000\n    to: 9000\n    count: 2\n";

// sweep.csv without its last column (wall time, the one that differs between runs).
std::vector<std::string> RowsWithoutWallTime(const std::string& dir) {
  std::vector<std::string> rows;
  for (const std::string& line : SplitLines(ReadTextFile(dir + "/sweep.csv"))) {
    if (line.empty()) continue;
    rows.push_back(line.substr(0, line.rfind(',')));
  }
  return rows;
}

size_t Column(const std::string& header, const std::string& name) {
  size_t index = 0, b = 0;
  for (;;) {
    const size_t e = header.find(',', b);
    if (header.substr(b, e == std::string::npos ? e : e - b) == name) return index;
    if (e == std::string::npos) return std::string::npos;
    b = e + 1;
    ++index;
  }
}

std::string Field(const std::string& line, size_t index) {
  size_t b = 0;
  for (size_t i = 0; i < index; ++i) b = line.find(',', b) + 1;
  const size_t e = line.find(',', b);
  return line.substr(b, e == std::string::npos ? e : e - b);
}

void ExpectRefused(const std::string& body, const std::string& needle) {
  const std::string path = WriteSweep("bad", body);
  try {
    const SweepSpec spec = LoadSweep(path);
    const std::string dir = TempDir("refused");
    auto transport = MakeSweepTransport();
    SweepOptions o;
    o.out_dir = dir;
    RunSweep(spec, o, *transport);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // Refused before any point ran: no sweep directory.
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "panto_sweep_refused")) << needle;
}

}  // namespace

TEST(SweepFile, GridPointsAreTheProductWithTheLastAxisFastest) {
  const SweepSpec spec = LoadSweep(kData + "/sweeps/speed_tunnel_area.yaml");
  ASSERT_EQ(spec.axes.size(), 2u);
  EXPECT_EQ(spec.axes[0].key, "run.speed_mps");
  ASSERT_EQ(spec.axes[0].values.size(), 18u);
  ASSERT_EQ(spec.axes[1].values.size(), 17u);
  // km/h read as m/s; the ends as written.
  EXPECT_DOUBLE_EQ(spec.axes[0].values.front(), 250.0 / 3.6);
  EXPECT_DOUBLE_EQ(spec.axes[0].values.back(), 420.0 / 3.6);
  EXPECT_EQ(spec.axes[1].values.front(), 40.0);
  EXPECT_EQ(spec.axes[1].values.back(), 120.0);
  const std::vector<SweepPoint> points = SweepPoints(spec);
  ASSERT_EQ(points.size(), 306u);
  EXPECT_EQ(points[1].values[0], points[0].values[0]);
  EXPECT_EQ(points[1].values[1], 45.0);
  EXPECT_EQ(points[17].values[0], 260.0 / 3.6);
  EXPECT_EQ(points[17].values[1], 40.0);
  std::set<std::pair<double, double>> distinct;
  for (const auto& p : points) distinct.insert({p.values[0], p.values[1]});
  EXPECT_EQ(distinct.size(), 306u);
  // Each point's overrides carry 17 digits: read back, the same doubles.
  const std::vector<std::string> o = PointOverrides(spec, points[123]);
  const std::string speed = o[o.size() - 2];
  ASSERT_EQ(speed.rfind("run.speed_mps=", 0), 0u);
  EXPECT_EQ(std::stod(speed.substr(14)), points[123].values[0]);
}

// An axis over one element of a list key: that element varies, the list's others stay the
// file's; an index past the list's end is refused before any point runs.
TEST(SweepFile, AnAxisOverOneElementOfAListKey) {
  const SweepSpec spec = ParseSweep(
      SmallSweepBody("  - key: pantograph.masses_kg[0]\n    values: [6, 8]\n"), "element.yaml");
  const std::vector<SweepPoint> points = SweepPoints(spec);
  ASSERT_EQ(points.size(), 2u);
  const Case c = LoadCase(spec.base_case, PointOverrides(spec, points[1]));
  EXPECT_EQ(c.options.pantograph.masses_kg[0], 8.0);
  EXPECT_EQ(c.options.pantograph.masses_kg[1], 6.0);  // dsa380's
  EXPECT_NO_THROW(ValidateSweepPoints(spec, points));
  const SweepSpec past = ParseSweep(
      SmallSweepBody("  - key: pantograph.masses_kg[3]\n    values: [6]\n"), "past.yaml");
  try {
    ValidateSweepPoints(past, SweepPoints(past));
    ADD_FAILURE() << "an element past the list's end was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pantograph.masses_kg[3]: the list has 3 elements"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      ParseSweep(SmallSweepBody("  - key: pantograph.masses_kg\n    values: [6]\n"), "list.yaml"),
      Error);
}

TEST(SweepFile, LogSpacingAndTheLatinHypercubeStrata) {
  const std::string path = WriteSweep(
      "lhs", SmallSweepBody("  - key: run.speed_mps\n    from: 70\n    to: 110\n    count: 3\n"
                            "    spacing: log\n"
                            "  - key: catenary.stiffness_max_n_per_m\n    from: 5000\n"
                            "    to: 9000\n    count: 2\n",
                            "  sampler: latin_hypercube\n  samples: 8\n  seed: 7\n"));
  const SweepSpec spec = LoadSweep(path);
  EXPECT_NEAR(spec.axes[0].values[1], std::sqrt(70.0 * 110.0), 1e-12);
  const std::vector<SweepPoint> points = SweepPoints(spec);
  ASSERT_EQ(points.size(), 8u);
  // One sample in each of the 8 strata of each axis (log strata for the log axis).
  for (size_t k = 0; k < 2; ++k) {
    std::set<int> strata;
    for (const auto& p : points) {
      const auto& a = spec.axes[k];
      const double w = a.log ? std::log(p.values[k] / a.from) / std::log(a.to / a.from)
                             : (p.values[k] - a.from) / (a.to - a.from);
      ASSERT_GE(w, 0.0);
      ASSERT_LT(w, 1.0);
      strata.insert(static_cast<int>(w * 8));
    }
    EXPECT_EQ(strata.size(), 8u) << spec.axes[k].key;
  }
  // The same seed, the same points; another seed, others.
  const std::vector<SweepPoint> again = SweepPoints(spec);
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(again[i].values, points[i].values);
  SweepSpec other = spec;
  other.seed = 8;
  EXPECT_NE(SweepPoints(other)[0].values, points[0].values);
}

TEST(SweepFile, BadSweepFilesAreRefusedBeforeAnyPointRunsNamingTheAxis) {
  ExpectRefused(SmallSweepBody("  - key: run.sped_mps\n    values: [90]\n"),
                "axes[0] (run.sped_mps): no such case key; did you mean run.speed_mps?");
  ExpectRefused(SmallSweepBody("  - key: tunnel.area_m2\n    values: []\n"),
                "axes[0] (tunnel.area_m2).values: empty axis");
  ExpectRefused(SmallSweepBody("  - key: tunnel.area_m2\n    from: 40\n    to: 80\n    count: 0\n"),
                "axes[0] (tunnel.area_m2).count = 0: must be >= 1");
  ExpectRefused(SmallSweepBody("  - key: tunnel.area_m2\n    values: [60, -5]\n"),
                "axis tunnel.area_m2 = -5: ");
  ExpectRefused(SmallSweepBody("  - key: run.speed_mps\n    values: [90]\n    unit: mph\n"),
                "axes[0] (run.speed_mps).unit = mph: the key is in m/s");
  ExpectRefused(SmallSweepBody("  - key: run.inflow\n    values: [1]\n"),
                "axes[0] (run.inflow): a choice key; an axis varies a number");
  ExpectRefused(SmallSweepBody("  - key: run.speed_mps\n    values: [90]\n"
                               "  - key: run.speed_mps\n    values: [80]\n"),
                "run.speed_mps is an axis twice");
  ExpectRefused(SmallSweepBody("  - key: run.speed_mps\n    values: [90]\n", "  smaple: grid\n"),
                "sweep: unknown key smaple; did you mean sampler?");
  ExpectRefused(SmallSweepBody("  - key: run.speed_mps\n    values: [90]\n"
                               "    from: 1\n    to: 2\n    count: 2\n"),
                "give either values: [...] or from/to");
  // A combination the case refuses: a train as large as the tunnel.
  ExpectRefused("sweep:\n  case: " + kData +
                    "/cases/paper_tunnel_360.yaml\n  aero_model: rom\n"
                    "axes:\n  - key: train.area_m2\n    values: [11.2, 80]\n",
                "train.area_m2 = 80");
}

TEST(Sweep, ARowIsTheSingleRunOfItsPointBitForBitAndThreadsChangeNothing) {
  const std::string path = WriteSweep("rows", SmallSweepBody(kSpeedAreaAxes));
  const SweepSpec spec = LoadSweep(path);
  auto transport = MakeSweepTransport();
  SweepOptions o;
  const std::string one_dir = TempDir("rows_1");
  o.out_dir = one_dir;
  o.threads = 1;
  o.figures = false;
  const SweepSummary one = RunSweep(spec, o, *transport);
  EXPECT_EQ(one.points, 6u);
  EXPECT_EQ(one.ok, 6u);
  o.out_dir = TempDir("rows_2");
  o.threads = 2;
  o.figures = true;
  const SweepSummary two = RunSweep(spec, o, *transport);
  EXPECT_EQ(two.threads, 2);
  // Threads against one thread: every column but the wall time, to the bit.
  EXPECT_EQ(RowsWithoutWallTime(one_dir), RowsWithoutWallTime(o.out_dir));
  EXPECT_TRUE(fs::exists(o.out_dir + "/map_contact_force_std.png"));
  EXPECT_TRUE(fs::exists(o.out_dir + "/summary.json"));

  // Each row against RunCase of its point's case: the statistics equal exactly.
  const std::vector<std::string> lines = SplitLines(ReadTextFile(o.out_dir + "/sweep.csv"));
  const std::string& header = lines[0];
  const std::vector<SweepPoint> points = SweepPoints(spec);
  for (const SweepPoint& p : points) {
    const RunResult r = RunCase(LoadCase(spec.base_case, PointOverrides(spec, p)), "");
    const std::string& line = lines[1 + p.index];
    EXPECT_EQ(std::stod(Field(line, Column(header, "contact_force_mean"))),
              r.summary.contact_force->stats.basic.mean);
    EXPECT_EQ(std::stod(Field(line, Column(header, "contact_force_std"))),
              r.summary.contact_force->stats.basic.std);
    EXPECT_EQ(std::stod(Field(line, Column(header, "lift_panhead_std"))),
              r.summary.Signal("lift_panhead")->stats.std);
    EXPECT_EQ(std::stod(Field(line, Column(header, "strip_displacement_std"))),
              r.summary.Signal("strip_displacement")->stats.std);
    EXPECT_EQ(Field(line, Column(header, "en50367_pass")), r.summary.en50367->pass ? "1" : "0");
  }
  // And against the command line's `panto run` of one point (its summary.json).
  const SweepPoint& p = points[4];
  const std::string run_dir = TempDir("rows_cli");
  std::string command =
      std::string(PANTO_BINARY) + " run " + spec.base_case + " -q --out " + run_dir;
  for (const auto& s : PointOverrides(spec, p)) command += " --set " + s;
  ASSERT_EQ(std::system((command + " >/dev/null 2>&1").c_str()), 0) << command;
  const auto j = nlohmann::json::parse(std::ifstream(run_dir + "/summary.json"));
  const std::string& line = lines[1 + p.index];
  EXPECT_EQ(std::stod(Field(line, Column(header, "contact_force_mean"))),
            j["signals"]["contact_force"]["mean"].get<double>());
  EXPECT_EQ(std::stod(Field(line, Column(header, "contact_force_max"))),
            j["signals"]["contact_force"]["max"].get<double>());
  EXPECT_EQ(std::stod(Field(line, Column(header, "lift_bracket_mean"))),
            j["signals"]["lift_bracket"]["mean"].get<double>());
}

TEST(Sweep, AResumedSweepGivesTheSweepOfAnUninterruptedOne) {
  const std::string path = WriteSweep("resume", SmallSweepBody(kSpeedAreaAxes));
  const SweepSpec spec = LoadSweep(path);
  auto transport = MakeSweepTransport();
  SweepOptions o;
  o.out_dir = TempDir("resume_whole");
  o.figures = false;
  o.threads = 2;
  RunSweep(spec, o, *transport);
  SweepOptions k = o;
  k.out_dir = TempDir("resume_killed");
  RunSweep(spec, k, *transport);
  // What a kill after two points leaves: two points' files, no sweep.csv, no summary.
  for (size_t i = 2; i < 6; ++i)
    fs::remove(k.out_dir + "/points/point_00000" + std::to_string(i) + ".csv");
  fs::remove(k.out_dir + "/sweep.csv");
  fs::remove(k.out_dir + "/summary.json");
  // A new sweep into it is refused; --resume continues it.
  try {
    SweepOptions again = k;
    RunSweep(spec, again, *transport);
    ADD_FAILURE() << "a used sweep directory was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  k.resume = true;
  const SweepSummary r = RunSweep(spec, k, *transport);
  EXPECT_EQ(r.resumed, 2u);
  EXPECT_EQ(RowsWithoutWallTime(k.out_dir), RowsWithoutWallTime(o.out_dir));
  // A sweep file changed since is refused.
  SweepSpec changed = spec;
  changed.text += "# changed\n";
  EXPECT_THROW(RunSweep(changed, k, *transport), Error);
}

TEST(Sweep, APointThatFailsIsARowWithItsStatusNeverALostSweep) {
  // rel_tol = 1e-17 with abs_tol = 1e-30: CVODE refuses (too much accuracy) at t = 0, a
  // numerical failure; with abs_tol = 1e-8 the point runs.
  const std::string path =
      WriteSweep("failing", SmallSweepBody("  - key: run.abs_tol\n    values: [1.0e-8, 1.0e-30]\n",
                                           "  keep: runs\n", "    run.rel_tol: 1.0e-17\n"));
  auto transport = MakeSweepTransport();
  SweepOptions o;
  o.out_dir = TempDir("failing");
  o.figures = false;
  const SweepSummary s = RunSweep(LoadSweep(path), o, *transport);
  EXPECT_EQ(s.points, 2u);
  EXPECT_EQ(s.ok, 1u);
  EXPECT_EQ(s.failed, 1u);
  const std::vector<std::string> lines = SplitLines(ReadTextFile(o.out_dir + "/sweep.csv"));
  const std::string& header = lines[0];
  EXPECT_EQ(Field(lines[1], Column(header, "status")), "ok");
  EXPECT_EQ(Field(lines[2], Column(header, "status")), "failed");
  // No verdict for the failed point, and why it failed.
  EXPECT_EQ(Field(lines[2], Column(header, "en50367_pass")), "");
  EXPECT_NE(lines[2].find("CV_TOO_MUCH_ACC"), std::string::npos) << lines[2];
  const auto j = nlohmann::json::parse(std::ifstream(o.out_dir + "/summary.json"));
  EXPECT_EQ(j["points"]["failed"], 1);
  EXPECT_EQ(j["status"], "some points failed");
  // keep: runs: each point's whole run directory, the failed one's saying so.
  EXPECT_TRUE(fs::exists(o.out_dir + "/runs/point_000000/timeseries.csv"));
  const auto failed =
      nlohmann::json::parse(std::ifstream(o.out_dir + "/runs/point_000001/summary.json"));
  EXPECT_EQ(failed["status"], "failed");
}

TEST(Sweep, CheckPointsAreTheCentreThenTheCorners) {
  const std::string path = WriteSweep(
      "check_points",
      SmallSweepBody("  - key: run.speed_mps\n    from: 70\n    to: 110\n    count: 3\n"
                     "  - key: tunnel.area_m2\n    from: 40\n    to: 120\n    count: 3\n"));
  const SweepSpec spec = LoadSweep(path);
  const std::vector<size_t> c = ChooseCheckPoints(spec, SweepPoints(spec), 5);
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0], 4u);  // the centre of the 3 x 3 grid
  EXPECT_EQ(std::set<size_t>(c.begin() + 1, c.end()), (std::set<size_t>{0, 2, 6, 8}));
  EXPECT_EQ(ChooseCheckPoints(spec, SweepPoints(spec), 20).size(), 9u);
}

TEST(Sweep, CheckDirsCompareTheSurrogateWithTheRunsGiven) {
  // The plumbing of --check-dirs: a finished run directory (here a quasi-steady run standing
  // in for a full-order one, which costs minutes) is rerun with the surrogate and compared.
  const std::string run_dir = TempDir("check_run");
  RunCase(LoadCase(kData + "/cases/open_air_360_quasi_steady.yaml",
                   {"run.distance_m=60", "output.figures=false"}),
          run_dir);
  const std::string path =
      WriteSweep("check_dirs", SmallSweepBody("  - key: run.speed_mps\n    values: [90, 100]\n"));
  auto transport = MakeSweepTransport();
  SweepOptions o;
  o.out_dir = TempDir("check_dirs");
  o.figures = false;
  o.check_dirs = {run_dir};
  const SweepSummary s = RunSweep(LoadSweep(path), o, *transport);
  ASSERT_TRUE(s.check);
  EXPECT_FALSE(s.check->rows.empty());
  EXPECT_TRUE(fs::exists(o.out_dir + "/check/rom_check.json"));
  const auto j = nlohmann::json::parse(std::ifstream(o.out_dir + "/summary.json"));
  EXPECT_TRUE(j.contains("check"));
  EXPECT_EQ(j["check"]["rows"].size(), s.check->rows.size());
}

TEST(Sweep, CheckRunsTheChosenPointAtFullOrderAndComparesTheSurrogate) {
  // --check 1 on a 0.3 m open-air passage (seconds at full order): the centre point is run with
  // the 2D flow (aero_model cfd) into check/full/, then rerun with the surrogate and compared.
  const std::string path = WriteSweep(
      "check_full",
      "sweep:\n  case: " + kData +
          "/cases/coupled_open_360.yaml\n  aero_model: rom\n"
          "  set:\n    run.distance_m: 0.3\n    run.stats_skip_m: 0\n    output.figures: false\n"
          "axes:\n  - key: run.speed_mps\n    values: [95, 100, 105]\n");
  auto transport = MakeSweepTransport();
  SweepOptions o;
  o.out_dir = TempDir("check_full");
  o.figures = false;
  o.check = 1;
  const SweepSummary s = RunSweep(LoadSweep(path), o, *transport);
  EXPECT_EQ(s.ok, 3u);
  ASSERT_EQ(s.check_points, std::vector<size_t>{1});
  ASSERT_TRUE(s.check);
  const std::string full = o.out_dir + "/check/full/point_000001";
  const auto j = nlohmann::json::parse(std::ifstream(full + "/summary.json"));
  EXPECT_EQ(j["aero_model"], "cfd");
  EXPECT_TRUE(fs::exists(full + "/snapshots.h5"));
  // The rows compare the full order's statistics with the surrogate's of that point.
  bool contact_mean = false;
  for (const RomCheckRow& r : s.check->rows)
    if (r.quantity == "contact_force.mean") {
      contact_mean = true;
      EXPECT_GT(r.full_order, 0.0);
      EXPECT_GT(r.rom, 0.0);
    }
  EXPECT_TRUE(contact_mean);
}
