#include "panto/cases/paper_report.h"

#include "panto/cases/summary_json.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/statistics.h"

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

// Table 1's rows (open air, 360 km/h) by the aero model that runs them, as the paper's keys.
constexpr std::array<std::pair<const char*, const char*>, 3> kTable1Rows = {
    {{"cfd", "bidirectional_coupling"},
     {"prescribed", "wind_loads_as_known_loads"},
     {"none", "no_wind_loads"}}};
constexpr const char* kMeasuredRow = "fitted_measurement";

std::string Table1Label(const std::string& row) {
  if (row == "bidirectional_coupling") return "two-way coupling";
  if (row == "wind_loads_as_known_loads") return "wind loads as known loads";
  if (row == "no_wind_loads") return "no wind loads";
  return "fitted measurement";
}

// One run directory, placed among the paper's rows.
struct ReportRun {
  std::string dir, case_name, aero_model, inflow;
  double speed_kmh = 0;
  bool vibration = false;  // carbody.model: vehicle
  bool open_air = false;   // Table 1's rows; otherwise Tables 2-5's
  // The paper's row key: Table 1's bidirectional_coupling, wind_loads_as_known_loads,
  // no_wind_loads; Tables 2-5's no_disp_360, disp_360, no_disp_420, disp_420.
  std::string row;
};

// DIR/summary.json of a finished run, and the run placed among the paper's rows.
ReportRun LoadRun(const std::string& dir, nlohmann::json* summary) {
  const std::string path = (std::filesystem::path(dir) / "summary.json").string();
  nlohmann::json& s = *summary;
  s = ReadFinishedRunSummary(dir, "report");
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
  r.open_air = r.inflow == "open_air";
  if (!r.open_air) {
    r.row = std::string(r.vibration ? "disp_" : "no_disp_") + std::to_string(kmh);
    return r;
  }
  PANTO_CHECK(kmh == 360, "report: ", path, ": an open-air run at ", r.speed_kmh,
              " km/h; the paper's open-air Table 1 is at 360 km/h");
  for (const auto& [model, row] : kTable1Rows)
    if (r.aero_model == model) r.row = row;
  PANTO_CHECK(!r.row.empty(), "report: ", path, ": aero model '", r.aero_model,
              "' is none of Table 1's rows (cfd: two-way coupling, prescribed: wind loads as "
              "known loads, none: no wind loads)");
  return r;
}

using Runs = std::map<std::string, ReportRun>;
using Signals = std::map<std::string, nlohmann::json>;

// max, min, mean, std of `signal` in a run's summary (NaN where missing).
Stats RunStats(const nlohmann::json& signals, const char* signal) {
  Stats s;
  const nlohmann::json& j = signals.contains(signal) ? signals[signal] : nlohmann::json::object();
  for (int k = 0; k < 4; ++k)
    s[k] = j.contains(StatName(k)) && j[StatName(k)].is_number() ? j[StatName(k)].get<double>()
                                                                 : std::nan("");
  return s;
}

// The paper's row `key` of `table` as max, min, mean, std.
Stats PaperStats(const YAML::Node& paper, const char* table, const std::string& key) {
  const YAML::Node v = paper[table]["rows"][key];
  PANTO_CHECK(v && v.size() >= 4, "report: reference/paper_tables.yaml has no ", table, " row ",
              key);
  return {v[0].as<double>(), v[1].as<double>(), v[2].as<double>(), v[3].as<double>()};
}

// Table 1: the contact force of the open-air runs at 360 km/h beside the paper's three runs and
// its fitted measurement. The paper's error columns are (row - measured) / measured of the mean
// and of the minimum; its two coupled rows reproduce them, its no-wind row is misprinted.
std::string Table1Section(const Runs& runs, const Signals& signals, const YAML::Node& paper) {
  const Stats measured = PaperStats(paper, "table1", kMeasuredRow);
  std::string out =
      "\n## Table 1: contact force in the open air at 360 km/h (N)\n\n"
      "Errors are (row - measured) / measured, the measured values being the paper's fitted\n"
      "measurement. EN 50367 at 360 km/h: mean at most " +
      Number(En50367MeanForceLimit(360.0), "%.2f") + " N, std at most 0.3 of that, " +
      Number(0.3 * En50367MeanForceLimit(360.0), "%.2f") +
      " N.\n\n| row | | max | min | mean | std | mean error | min error | EN 50367 |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  auto line = [&](const std::string& label, const char* who, const Stats& s, bool errors = true) {
    std::string verdict = "-";
    if (std::isfinite(s[kMean]) && std::isfinite(s[kStd])) {
      const En50367Check en =
          CheckEn50367(360.0 / 3.6, Statistics{s[kMax], s[kMin], s[kMean], s[kStd]});
      verdict = en.pass        ? "pass"
                : !en.mean_ok  ? "fails (mean)"
                : !en.sigma_ok ? "fails (std)"
                               : "fails (mean - 3 std <= 0)";
    }
    out += "| " + label + " | " + who + " | " + Number(s[kMax], "%.2f") + " | " +
           Number(s[kMin], "%.2f") + " | " + Number(s[kMean], "%.2f") + " | " +
           Number(s[kStd], "%.2f") + " | " + (errors ? Percent(s[kMean], measured[kMean]) : "-") +
           " | " + (errors ? Percent(s[kMin], measured[kMin]) : "-") + " | " + verdict + " |\n";
  };
  for (const auto& [model, row] : kTable1Rows) {
    line(Table1Label(row), "paper", PaperStats(paper, "table1", row));
    if (runs.count(row)) line("", "panto", RunStats(signals.at(row), "contact_force"));
  }
  Stats m = measured;
  m[kStd] = std::nan("");  // the paper gives no standard deviation of the measurement
  line(Table1Label(kMeasuredRow), "paper", m, false);
  return out;
}

// Tables 2-5: the tunnel runs beside the paper's four cases, with the difference columns.
std::string Tables2To5Sections(const Runs& runs, const Signals& signals, const YAML::Node& paper) {
  std::string out;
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
      Stats s = PaperStats(paper, q.table, std::string(q.paper_prefix) + row);
      if (q.paper_sign_flipped) s = {-s[kMin], -s[kMax], -s[kMean], s[kStd]};
      return s;
    };
    const Stats paper_base = paper_stats(kBaseRow);
    Stats our_base;
    our_base.fill(std::nan(""));
    if (runs.count(kBaseRow)) our_base = RunStats(signals.at(kBaseRow), q.signal);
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
      if (runs.count(row)) line("panto", RunStats(signals.at(row), q.signal), our_base);
    }
  }
  return out;
}

// The frequency of the largest value of `column` of a psd.csv in [lo, hi] Hz (NaN if the
// band holds no bin).
double PeakFrequency(const Table& psd, const std::string& column, double lo, double hi,
                     const std::string& source) {
  const std::vector<double>& f = psd.Column("frequency_hz", source);
  const std::vector<double>& p = psd.Column(column, source);
  double best = -1, at = std::nan("");
  for (size_t i = 0; i < f.size(); ++i)
    if (f[i] >= lo && f[i] <= hi && p[i] > best) best = p[i], at = f[i];
  return at;
}

// "lo to hi" of a column, "-" if empty.
std::string ValueRange(const std::vector<double>& v, const char* format) {
  if (v.empty()) return "-";
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return Number(*lo, format) + " to " + Number(*hi, format);
}

// Figures 7-8: what the paper's text says of its spectra (section 4.2) and phase diagrams
// (4.3), beside the same readings of each tunnel run's psd.csv and phase.csv.
std::string Figures7And8Section(const Runs& runs) {
  std::string out =
      "\n## Figures 7-8: spectra and phase diagrams of the strip\n\n"
      "The paper describes its spectra in words (section 4.2): the contact force's basic\n"
      "frequency is 2.11 Hz, the strip displacement's largest PSD is near 1.75 Hz and the strip\n"
      "acceleration's near 10.50 Hz, which is the passing frequency of eq. 2's 9.5 m stiffness\n"
      "wavelength at 100 m/s (10.53 Hz). panto's columns are the frequency of each PSD's largest\n"
      "value between 1 and 50 Hz (psd.csv, Welch, bins of its resolution), the acceleration's\n"
      "largest value at any frequency, and the ranges of the phase diagram (phase.csv:\n"
      "displacement against velocity over the statistics window). Of the phase diagrams the\n"
      "paper says (section 4.3) that car-body vibration and 420 km/h extend them to the left,\n"
      "to lower displacements, and that at 420 km/h the displacement becomes negative.\n\n"
      "| row | | contact force peak (Hz) | displacement peak (Hz) | acceleration peak (Hz) | "
      "acceleration peak, all frequencies (Hz) | displacement range (m) | velocity range (m/s) "
      "|\n|---|---|---|---|---|---|---|---|\n";
  out += "| all four cases | paper | 2.11 (basic) | 1.75 | 10.50 | - | - | - |\n";
  for (const char* row : kRows) {
    if (!runs.count(row)) continue;
    const std::string dir = runs.at(row).dir;
    const std::string psd_path = (std::filesystem::path(dir) / "psd.csv").string();
    const std::string phase_path = (std::filesystem::path(dir) / "phase.csv").string();
    std::string cells[6] = {"-", "-", "-", "-", "-", "-"};
    if (std::filesystem::exists(psd_path)) {
      const Table psd = ReadCsv(psd_path);
      const char* columns[] = {"contact_force_n2_per_hz", "strip_displacement_m2_per_hz",
                               "strip_acceleration_m2_per_s4_per_hz"};
      for (int k = 0; k < 3; ++k)
        cells[k] = Number(PeakFrequency(psd, columns[k], 1.0, 50.0, psd_path), "%.2f");
      cells[3] = Number(PeakFrequency(psd, columns[2], 0.0, 1e300, psd_path), "%.1f");
    }
    if (std::filesystem::exists(phase_path)) {
      const Table phase = ReadCsv(phase_path);
      cells[4] = ValueRange(phase.Column("strip_displacement_m", phase_path), "%.5f");
      cells[5] = ValueRange(phase.Column("strip_velocity_mps", phase_path), "%.3f");
    }
    out += "| " + RowLabel(row) + " | panto";
    for (const std::string& c : cells) out += " | " + c;
    out += " |\n";
  }
  return out;
}

}  // namespace

std::string PaperComparisonReport(const std::vector<std::string>& run_dirs) {
  PANTO_CHECK(!run_dirs.empty(), "report: no run directories given");
  Runs runs;
  Signals signals;
  bool open_air = false, tunnel = false;
  for (const std::string& dir : run_dirs) {
    nlohmann::json summary;
    ReportRun r = LoadRun(dir, &summary);
    const std::string label = r.open_air ? Table1Label(r.row) : RowLabel(r.row);
    PANTO_CHECK(!runs.count(r.row), "report: ", dir, " and ", runs[r.row].dir,
                " are both the paper's row '", r.row, "' (", label, ")");
    (r.open_air ? open_air : tunnel) = true;
    signals[r.row] = summary["signals"];
    runs[r.row] = std::move(r);
  }
  const YAML::Node paper =
      ParseYaml(ReadDataFile("reference/paper_tables.yaml"), "reference/paper_tables.yaml");

  std::string out =
      "# panto's runs beside the paper's tables\n\n"
      "Open-air runs at 360 km/h are set beside Table 1 by their aero model (cfd: two-way\n"
      "coupling, prescribed: wind loads as known loads, none: no wind loads), tunnel runs beside\n"
      "Tables 2-5 by speed and car body. In Tables 2-5 differences are (row - base) / base, the\n"
      "base being the 360 km/h run without car-body vibration, as the paper computes them. Lift\n"
      "is in panto's convention, uplift positive: the paper counts uplift as negative, so its\n"
      "lift is shown with the sign changed (its max and min swap). The paper's own difference\n"
      "columns are recomputed from its values the same way (they agree with the printed ones to\n"
      "0.05 points but for the misprints listed in data/reference/paper_tables.yaml).\n\n"
      "| paper row | run directory | case | aero model | inflow |\n|---|---|---|---|---|\n";
  for (const auto& [model, row] : kTable1Rows)
    if (runs.count(row)) {
      const ReportRun& r = runs[row];
      out += "| Table 1, " + Table1Label(row) + " | " + r.dir + " | " + r.case_name + " | " +
             r.aero_model + " | " + r.inflow + " |\n";
    }
  for (const char* row : kRows)
    if (runs.count(row)) {
      const ReportRun& r = runs[row];
      out += "| " + RowLabel(row) + " | " + r.dir + " | " + r.case_name + " | " + r.aero_model +
             " | " + r.inflow + " |\n";
    }
  if (tunnel && !runs.count(kBaseRow))
    out +=
        "\nNo run at 360 km/h without vibration was given: panto's difference columns are "
        "empty.\n";
  for (const auto& [row, r] : runs) {
    if (!r.open_air && r.inflow != "tunnel")
      out += "\nNote: " + r.dir + " ran with inflow '" + r.inflow +
             "'; the paper's Tables 2-5 are tunnel passages.\n";
    if (r.open_air && r.vibration)
      out += "\nNote: " + r.dir +
             " ran with car-body vibration; the paper's Table 1 runs have none.\n";
  }
  if (open_air) out += Table1Section(runs, signals, paper);
  if (tunnel) out += Tables2To5Sections(runs, signals, paper) + Figures7And8Section(runs);
  return out;
}

}  // namespace panto
