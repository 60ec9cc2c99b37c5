// `panto report`: the paper's own statistics, written as if they were four runs, must give
// back the paper's printed difference columns, and bad run directories are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "panto/cases/paper_report.h"
#include "panto/core/case_file.h"
#include "panto/core/error.h"

namespace fs = std::filesystem;

namespace panto {
namespace {

constexpr double kPrintedPercentTolerance = 0.05;  // the paper prints two decimals

std::string Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_report_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void WriteSummary(const std::string& dir, const nlohmann::json& summary) {
  fs::create_directories(dir);
  std::ofstream(dir + "/summary.json") << summary.dump();
}

// A summary.json whose signals are the paper's row `row`, lift converted to uplift positive.
nlohmann::json PaperRowAsRun(const YAML::Node& paper, const std::string& row) {
  nlohmann::json signals;
  auto put = [&](const char* signal, const char* table, const std::string& key, bool flip) {
    const YAML::Node v = paper[table]["rows"][key];
    const double mx = v[0].as<double>(), mn = v[1].as<double>(), mean = v[2].as<double>();
    signals[signal] = {{"max", flip ? -mn : mx},
                       {"min", flip ? -mx : mn},
                       {"mean", flip ? -mean : mean},
                       {"std", v[3].as<double>()}};
  };
  put("lift_strip_support", "table2", "strip_support_" + row, true);
  put("lift_bracket", "table2", "bracket_" + row, true);
  put("lift_panhead", "table2", "panhead_" + row, true);
  put("contact_force", "table3", row, false);
  put("strip_displacement", "table4", row, false);
  put("strip_acceleration", "table5", row, false);
  const bool disp = row.rfind("disp", 0) == 0;
  return {{"status", "success"},
          {"case", "paper_" + row},
          {"aero_model", "prescribed"},
          {"inflow", "tunnel"},
          {"carbody", disp ? "vehicle" : "none"},
          {"speed_kmh", row.substr(row.size() - 3) == "360" ? 360.0 : 420.0},
          {"signals", signals}};
}

// The report's "panto" lines, by section title and row label: their two difference columns.
std::map<std::string, std::pair<std::string, std::string>> PantoDifferences(
    const std::string& report) {
  std::map<std::string, std::pair<std::string, std::string>> out;
  std::istringstream in(report);
  std::string line, section, label;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) section = line.substr(3);
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) cells.push_back(c);
    if (cells.size() < 8) continue;
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(' '));
      s.erase(s.find_last_not_of(' ') + 1);
      return s;
    };
    if (!trim(cells[0]).empty()) label = trim(cells[0]);
    if (trim(cells[1]) == "panto") out[section + " / " + label] = {trim(cells[6]), trim(cells[7])};
  }
  return out;
}

TEST(PaperReport, ThePapersOwnValuesGiveItsDifferenceColumns) {
  const YAML::Node paper =
      ParseYaml(ReadDataFile("reference/paper_tables.yaml"), "paper_tables.yaml");
  const std::string root = Scratch("paper");
  std::vector<std::string> dirs;
  for (const char* row : {"no_disp_360", "disp_360", "no_disp_420", "disp_420"}) {
    dirs.push_back(root + "/" + row);
    WriteSummary(dirs.back(), PaperRowAsRun(paper, row));
  }
  const auto differences = PantoDifferences(PaperComparisonReport(dirs));
  // Table rows whose printed differences the report must reproduce: section, paper key, the
  // columns of the printed differences (4 and 5 of the YAML rows).
  struct Expect {
    const char* section;
    const char* table;
    const char* prefix;
  };
  const Expect expects[] = {
      {"Table 2: lift on contact strips + supports (N)", "table2", "strip_support_"},
      {"Table 2: lift on the bracket (N)", "table2", "bracket_"},
      {"Table 2: lift on the panhead (N)", "table2", "panhead_"},
      {"Table 3: contact force (N)", "table3", ""},
      {"Table 4: vertical displacement of the strip (m)", "table4", ""},
      {"Table 5: vertical acceleration of the strip (m/s^2)", "table5", ""}};
  const std::map<std::string, std::string> labels = {{"disp_360", "vibration, 360 km/h"},
                                                     {"no_disp_420", "no vibration, 420 km/h"},
                                                     {"disp_420", "vibration, 420 km/h"}};
  int checked = 0;
  for (const Expect& e : expects)
    for (const auto& [row, label] : labels) {
      const auto it = differences.find(std::string(e.section) + " / " + label);
      ASSERT_NE(it, differences.end()) << e.section << " / " << label;
      const YAML::Node v = paper[e.table]["rows"][std::string(e.prefix) + row];
      const double printed[2] = {v[4].as<double>(), v[5].as<double>()};
      const std::string got[2] = {it->second.first, it->second.second};
      for (int k = 0; k < 2; ++k) {
        const double value = std::stod(got[k]);
        // Table 4's std difference of disp_360 is printed with the wrong sign (paper notes).
        const bool misprint = std::string(e.table) == "table4" && row == "disp_360" && k == 0;
        EXPECT_NEAR(value, misprint ? -printed[k] : printed[k], kPrintedPercentTolerance)
            << e.section << " / " << label << " column " << k;
        ++checked;
      }
    }
  EXPECT_EQ(checked, 6 * 3 * 2);
  fs::remove_all(root);
}

// Table 1's rows (open air, 360 km/h) written as runs of the three aero models give back the
// paper's printed errors against the fitted measurement for the two coupled rows; the no-wind
// row's printed errors (+11.56 %, -11.56 %) are not its own (paper notes), and the report
// gives the values its mean and minimum imply.
TEST(PaperReport, TableOneRowsGiveThePapersErrorsAgainstTheMeasurement) {
  const YAML::Node paper =
      ParseYaml(ReadDataFile("reference/paper_tables.yaml"), "paper_tables.yaml");
  const std::string root = Scratch("table1");
  const std::pair<const char*, const char*> rows[] = {{"cfd", "bidirectional_coupling"},
                                                      {"prescribed", "wind_loads_as_known_loads"},
                                                      {"none", "no_wind_loads"}};
  std::vector<std::string> dirs;
  for (const auto& [model, row] : rows) {
    const YAML::Node v = paper["table1"]["rows"][row];
    dirs.push_back(root + "/" + row);
    WriteSummary(dirs.back(), {{"status", "success"},
                               {"case", std::string("paper_") + row},
                               {"aero_model", model},
                               {"inflow", "open_air"},
                               {"carbody", "none"},
                               {"speed_kmh", 360.0},
                               {"signals",
                                {{"contact_force",
                                  {{"max", v[0].as<double>()},
                                   {"min", v[1].as<double>()},
                                   {"mean", v[2].as<double>()},
                                   {"std", v[3].as<double>()}}}}}});
  }
  const std::string report = PaperComparisonReport(dirs);
  EXPECT_EQ(report.find("## Table 2"), std::string::npos) << "no tunnel run was given";
  // The "panto" lines of Table 1 in the order of the rows above: cells 6 and 7 are the errors,
  // cell 8 the EN 50367 verdict.
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(report.substr(report.find("## Table 1")));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line.size() > 1 ? line.substr(1) : "");
    for (std::string c; std::getline(ss, c, '|');) {
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
      cells.push_back(c);
    }
    if (cells.size() >= 9 && cells[1] == "panto") lines.push_back(cells);
  }
  ASSERT_EQ(lines.size(), 3u) << report;
  for (int k = 0; k < 2; ++k) {
    const YAML::Node v = paper["table1"]["rows"][rows[k].second];
    EXPECT_NEAR(std::stod(lines[k][6]), v[4].as<double>(), kPrintedPercentTolerance) << k;
    EXPECT_NEAR(std::stod(lines[k][7]), v[5].as<double>(), kPrintedPercentTolerance) << k;
    EXPECT_EQ(lines[k][8], "pass") << "mean below 195.71 N and std below 58.71 N";
  }
  // No wind: (162.42 - 183.65) / 183.65 and (119.44 - 121.70) / 121.70.
  EXPECT_NEAR(std::stod(lines[2][6]), -11.56, kPrintedPercentTolerance);
  EXPECT_NEAR(std::stod(lines[2][7]), -1.86, kPrintedPercentTolerance);
  fs::remove_all(root);
}

// Figures 7-8: the peaks of psd.csv and the ranges of phase.csv, read back from a run whose
// spectra have their largest values at known bins; a run without them gives "-".
TEST(PaperReport, SpectraPeaksAndPhaseRangesComeFromTheRunsFiles) {
  const YAML::Node paper =
      ParseYaml(ReadDataFile("reference/paper_tables.yaml"), "paper_tables.yaml");
  const std::string root = Scratch("spectra");
  const std::string with = root + "/with", without = root + "/without";
  WriteSummary(with, PaperRowAsRun(paper, "no_disp_360"));
  WriteSummary(without, PaperRowAsRun(paper, "no_disp_420"));
  {
    // Bins every 0.5 Hz to 400 Hz. The contact force peaks at 10.5 Hz, the displacement at
    // 0.5 Hz (below the band) and at 2 Hz, the acceleration at 12 Hz in the band and at 300 Hz.
    std::ofstream psd(with + "/psd.csv");
    psd << "frequency_hz,contact_force_n2_per_hz,strip_displacement_m2_per_hz,"
           "strip_acceleration_m2_per_s4_per_hz,lift_panhead_n2_per_hz\n";
    for (int i = 0; i <= 800; ++i) {
      const double f = 0.5 * i;
      psd << f << "," << (f == 10.5 ? 50.0 : 1.0) << ","
          << (f == 0.5   ? 9.0
              : f == 2.0 ? 5.0
                         : 1.0)
          << ","
          << (f == 12.0    ? 7.0
              : f == 300.0 ? 70.0
                           : 1.0)
          << ",1\n";
    }
    std::ofstream phase(with + "/phase.csv");
    phase << "time_s,position_m,strip_displacement_m,strip_velocity_mps\n"
          << "0.2,20,0.01,-0.5\n0.3,30,-0.002,0.25\n0.4,40,0.03,0.75\n";
  }
  const std::string report = PaperComparisonReport({with, without});
  const auto at = report.find("## Figures 7-8");
  ASSERT_NE(at, std::string::npos);
  const std::string section = report.substr(at);
  EXPECT_NE(section.find("| no vibration, 360 km/h | panto | 10.50 | 2.00 | 12.00 | 300.0 | "
                         "-0.00200 to 0.03000 | -0.500 to 0.750 |"),
            std::string::npos)
      << section;
  EXPECT_NE(section.find("| no vibration, 420 km/h | panto | - | - | - | - | - | - |"),
            std::string::npos)
      << section;
  fs::remove_all(root);
}

TEST(PaperReport, BadRunDirectoriesAreRefusedByName) {
  const std::string root = Scratch("bad");
  auto expect_error = [](const std::vector<std::string>& dirs, const std::string& needle) {
    try {
      PaperComparisonReport(dirs);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({root + "/empty"}, "summary.json: no such file");
  nlohmann::json run = {{"status", "success"},
                        {"speed_kmh", 300.0},
                        {"carbody", "none"},
                        {"signals", nlohmann::json::object()}};
  WriteSummary(root + "/slow", run);
  expect_error({root + "/slow"}, "speed 300 km/h is not one of the paper's");
  run["speed_kmh"] = 360.0;
  run["status"] = "failed";
  WriteSummary(root + "/failed", run);
  expect_error({root + "/failed"}, "status is 'failed'");
  run["status"] = "success";
  WriteSummary(root + "/a", run);
  WriteSummary(root + "/b", run);
  expect_error({root + "/a", root + "/b"}, "are both the paper's row 'no_disp_360'");
  run["inflow"] = "open_air";
  run["aero_model"] = "quasi_steady";
  WriteSummary(root + "/open_quasi_steady", run);
  expect_error({root + "/open_quasi_steady"}, "aero model 'quasi_steady' is none of Table 1's");
  run["speed_kmh"] = 420.0;
  run["aero_model"] = "cfd";
  WriteSummary(root + "/open_420", run);
  expect_error({root + "/open_420"}, "an open-air run at 420 km/h");
  fs::remove_all(root);
}

}  // namespace
}  // namespace panto
