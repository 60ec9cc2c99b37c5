#include "panto/coupling/paper_report.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "panto/core/case_file.h"
#include "panto/core/error.h"

namespace panto {

namespace {

constexpr const char* kBaseRow = "no_disp_360";
constexpr std::array<const char*, 4> kRows = {"no_disp_360", "disp_360", "no_disp_420", "disp_420"};

// max, min, mean, std of one signal.
using Stats = std::array<double, 4>;
enum { kMax, kMin, kMean, kStd };

std::string RowLabel(const std::string& row) {
  const bool disp = row.rfind("disp", 0) == 0;
  return std::string(disp ? "vibration" : "no vibration") + ", " + row.substr(row.size() - 3) +
         " km/h";
}

// One quantity of the report: the signal in summary.json, the paper's table and row prefix,
// whether the paper counts it with the opposite sign, and the two difference columns.
struct Quantity {
  const char* signal;
  const char* label;
  const char* table;
  const char* paper_prefix;  // "strip_support_" for Table 2's bodies, "" otherwise
  bool paper_sign_flipped;
  int difference_a, difference_b;  // statistics whose differences the paper prints
};

std::string Percent(double value, double base) {
  if (!std::isfinite(value) || !std::isfinite(base) || base == 0) return "-";
  const double percent = 100.0 * (value - base) / base;
  char s[32];
  std::snprintf(s, sizeof s, "%+.2f %%", std::abs(percent) < 0.005 ? 0.0 : percent);
  return s;
}

std::string Number(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char s[32];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

const char* StatName(int k) {
  static const char* names[] = {"max", "min", "mean", "std"};
  return names[k];
}

// One run directory, placed among the paper's rows.
struct ReportRun {
  std::string dir, case_name, aero_model, inflow;
  double speed_kmh = 0;
  bool vibration = false;  // carbody.model: vehicle
  std::string row;         // the paper's row key: no_disp_360, disp_360, no_disp_420, disp_420
};

// DIR/summary.json of a finished run, and the run placed among the paper's rows.
ReportRun LoadRun(const std::string& dir, nlohmann::json* summary) {
  const std::string path = (std::filesystem::path(dir) / "summary.json").string();
  std::ifstream in(path);
  PANTO_CHECK(in.good(), "report: ", path, ": no such file (give run directories of panto run)");
  nlohmann::json& s = *summary;
  try {
    s = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(detail::Concat("report: ", path, ": not JSON: ", e.what()));
  }
  PANTO_CHECK(s.value("status", "") == "success", "report: ", path, ": status is '",
              s.value("status", ""), "', not a finished run");
  ReportRun r;
  r.dir = dir;
  r.case_name = s.value("case", "");
  r.aero_model = s.value("aero_model", "");
  r.inflow = s.value("inflow", "");
  r.speed_kmh = s.value("speed_kmh", 0.0);
  r.vibration = s.value("carbody", "") == "vehicle";
  const long kmh = std::lround(r.speed_kmh);
  PANTO_CHECK(std::abs(r.speed_kmh - static_cast<double>(kmh)) < 0.5 && (kmh == 360 || kmh == 420),
              "report: ", path, ": speed ", r.speed_kmh,
              " km/h is not one of the paper's (360, 420 km/h)");
  r.row = std::string(r.vibration ? "disp_" : "no_disp_") + std::to_string(kmh);
  return r;
}

}  // namespace

std::string PaperComparisonReport(const std::vector<std::string>& run_dirs) {
  PANTO_CHECK(!run_dirs.empty(), "report: no run directories given");
  std::map<std::string, ReportRun> runs;
  std::map<std::string, nlohmann::json> signals;
  for (const std::string& dir : run_dirs) {
    nlohmann::json summary;
    ReportRun r = LoadRun(dir, &summary);
    PANTO_CHECK(!runs.count(r.row), "report: ", dir, " and ", runs[r.row].dir,
                " are both the paper's row '", r.row, "' (", RowLabel(r.row), ")");
    signals[r.row] = summary["signals"];
    runs[r.row] = std::move(r);
  }
  const YAML::Node paper =
      ParseYaml(ReadDataFile("reference/paper_tables.yaml"), "reference/paper_tables.yaml");

  std::string out =
      "# panto's runs beside the paper's Tables 2-5\n\n"
      "Differences are (row - base) / base, the base being the 360 km/h run without car-body\n"
      "vibration, as the paper computes them. Lift is in panto's convention, uplift positive:\n"
      "the paper counts uplift as negative, so its lift is shown with the sign changed (its\n"
      "max and min swap). The paper's own difference columns are recomputed from its values\n"
      "the same way (they agree with the printed ones to 0.05 points but for two misprints,\n"
      "listed in data/reference/paper_tables.yaml).\n\n"
      "| paper row | run directory | case | aero model | inflow |\n|---|---|---|---|---|\n";
  for (const char* row : kRows)
    if (runs.count(row)) {
      const ReportRun& r = runs[row];
      out += "| " + RowLabel(row) + " | " + r.dir + " | " + r.case_name + " | " + r.aero_model +
             " | " + r.inflow + " |\n";
    }
  if (!runs.count(kBaseRow))
    out +=
        "\nNo run at 360 km/h without vibration was given: panto's difference columns are "
        "empty.\n";
  for (const auto& [row, r] : runs)
    if (r.inflow != "tunnel")
      out += "\nNote: " + r.dir + " ran with inflow '" + r.inflow +
             "'; the paper's Tables 2-5 are tunnel passages.\n";

  const Quantity quantities[] = {
      {"lift_strip_support", "Table 2: lift on contact strips + supports (N)", "table2",
       "strip_support_", true, kStd, kMean},
      {"lift_bracket", "Table 2: lift on the bracket (N)", "table2", "bracket_", true, kStd, kMean},
      {"lift_panhead", "Table 2: lift on the panhead (N)", "table2", "panhead_", true, kStd, kMean},
      {"contact_force", "Table 3: contact force (N)", "table3", "", false, kStd, kMin},
      {"strip_displacement", "Table 4: vertical displacement of the strip (m)", "table4", "", false,
       kStd, kMean},
      {"strip_acceleration", "Table 5: vertical acceleration of the strip (m/s^2)", "table5", "",
       false, kStd, kMin},
  };
  for (const Quantity& q : quantities) {
    const bool metres = std::string(q.signal) == "strip_displacement";
    const char* format = metres ? "%.5f" : "%.2f";
    const std::string da = StatName(q.difference_a), db = StatName(q.difference_b);
    out += std::string("\n## ") + q.label + "\n\n| row | | max | min | mean | std | " + da +
           " difference | " + db + " difference |\n|---|---|---|---|---|---|---|---|\n";
    auto paper_stats = [&](const std::string& row) {
      const YAML::Node v = paper[q.table]["rows"][std::string(q.paper_prefix) + row];
      PANTO_CHECK(v && v.size() >= 4, "report: reference/paper_tables.yaml has no ", q.table,
                  " row ", std::string(q.paper_prefix) + row);
      Stats s = {v[0].as<double>(), v[1].as<double>(), v[2].as<double>(), v[3].as<double>()};
      if (q.paper_sign_flipped) s = {-s[kMin], -s[kMax], -s[kMean], s[kStd]};
      return s;
    };
    auto ours = [&](const std::string& row) {
      Stats s;
      const nlohmann::json& j = signals[row][q.signal];
      for (int k = 0; k < 4; ++k)
        s[k] = j.contains(StatName(k)) && j[StatName(k)].is_number() ? j[StatName(k)].get<double>()
                                                                     : std::nan("");
      return s;
    };
    const Stats paper_base = paper_stats(kBaseRow);
    Stats our_base;
    our_base.fill(std::nan(""));
    if (runs.count(kBaseRow)) our_base = ours(kBaseRow);
    for (const char* row : kRows) {
      const bool base_row = std::string(row) == kBaseRow;
      auto line = [&](const char* who, const Stats& s, const Stats& base) {
        auto difference = [&](int k) { return base_row ? "-" : Percent(s[k], base[k]); };
        out += "| " + (std::string(who) == "paper" ? RowLabel(row) : std::string()) + " | " + who +
               " | " + Number(s[kMax], format) + " | " + Number(s[kMin], format) + " | " +
               Number(s[kMean], format) + " | " + Number(s[kStd], format) + " | " +
               difference(q.difference_a) + " | " + difference(q.difference_b) + " |\n";
      };
      line("paper", paper_stats(row), paper_base);
      if (runs.count(row)) line("panto", ours(row), our_base);
    }
  }
  return out;
}

}  // namespace panto
