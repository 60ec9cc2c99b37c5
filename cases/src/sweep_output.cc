#include "sweep_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panto/core/io.h"
#include "panto/core/plot.h"

namespace fs = std::filesystem;

namespace panto {

namespace {
size_t ColumnOf(const std::string& name) {
  const auto& c = SweepResultColumns();
  return static_cast<size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

bool AnyValue(const std::vector<SweepRow>& rows, const std::string& column) {
  const size_t c = ColumnOf(column);
  return std::any_of(rows.begin(), rows.end(),
                     [&](const SweepRow& r) { return !std::isnan(r.results[c]); });
}

struct Quantity {
  const char* column;
  const char* title;
  const char* unit;
};
const std::vector<Quantity>& MapQuantities() {
  static const std::vector<Quantity> q = {
      {"contact_force_std", "contact force: standard deviation", "N"},
      {"contact_force_mean", "contact force: mean", "N"},
      {"en50367_margin_n", "EN 50367 margin: min(F_m limit - mean, sigma limit - std)", "N"},
      {"tunnel_largest_pressure_change_pa", "largest pressure change on the train", "Pa"}};
  return q;
}

// The axis's key and unit: the SI unit (`si`), or the one the sweep file wrote its values in.
std::string AxisLabel(const SweepAxis& a, bool si = false) {
  if (!si && !a.written_unit.empty()) return a.key + " (in " + a.written_unit + ")";
  for (const auto& k : CaseKeys())
    if (k.name == a.key) return a.key + (k.unit.empty() ? "" : " (" + k.unit + ")");
  return a.key;
}

// The gnuplot column expression of axis `column` (1-based) in the axis's written unit.
std::string AxisColumn(const SweepAxis& a, int column) {
  if (a.written_per_si == 1.0) return std::to_string(column);
  return "($" + std::to_string(column) + "*" + FormatReal(a.written_per_si) + ")";
}

// Whether the values are evenly spaced (an image's cells are then centred on the points).
bool Uniform(const std::vector<double>& v) {
  if (v.size() < 3) return v.size() == 2;
  const double step = v[1] - v[0];
  for (size_t i = 2; i < v.size(); ++i)
    if (std::fabs(v[i] - v[i - 1] - step) > 1e-9 * std::fabs(step)) return false;
  return true;
}
}  // namespace

void WriteSweepCsv(const std::string& path, const SweepSpec& spec,
                   const std::vector<SweepRow>& rows) {
  std::string text = "point";
  for (const auto& a : spec.axes) text += "," + a.key;
  text += ",status";
  for (const auto& c : SweepResultColumns()) text += "," + c;
  text += ",failure,warning_messages,wall_time_s\n";
  for (const auto& r : rows) text += FormatSweepRow(r) + "\n";
  WriteTextFileAtomic(path, text);
}

std::vector<std::string> WriteSweepFigures(const std::string& dir, const SweepSpec& spec,
                                           const std::vector<SweepRow>& rows,
                                           const std::vector<size_t>& check_points) {
  std::vector<std::string> warnings;
  auto note = [&](const std::string& w) {
    if (!w.empty()) warnings.push_back(w);
  };
  const fs::path d(dir);
  const bool tunnel = AnyValue(rows, "tunnel_largest_pressure_change_pa");
  if (spec.axes.size() == 1) {
    // Line plots take sweep.csv's columns, in SI.
    const std::string x = spec.axes[0].key, xl = AxisLabel(spec.axes[0], true);
    std::vector<PlotPanel> panels;
    panels.push_back({"contact force: mean, mean +- 3 sigma, EN 50367 limit of the mean",
                      xl,
                      "N",
                      spec.axes[0].log,
                      false,
                      {{"sweep.csv", x, "contact_force_mean", "mean"},
                       {"sweep.csv", x, "contact_force_stat_max", "mean + 3 sigma"},
                       {"sweep.csv", x, "contact_force_stat_min", "mean - 3 sigma"},
                       {"sweep.csv", x, "en50367_fm_limit_n", "EN 50367 F_m limit"}}});
    panels.push_back({"contact force: standard deviation and its EN 50367 limit",
                      xl,
                      "N",
                      spec.axes[0].log,
                      false,
                      {{"sweep.csv", x, "contact_force_std", "std"},
                       {"sweep.csv", x, "en50367_sigma_limit_n", "EN 50367 limit (0.3 F_m)"}}});
    panels.push_back({"EN 50367 margin (> 0: within both upper limits)",
                      xl,
                      "N",
                      spec.axes[0].log,
                      false,
                      {{"sweep.csv", x, "en50367_margin_n", "margin"}}});
    panels.push_back({"aerodynamic lift on the panhead: mean and std",
                      xl,
                      "N",
                      spec.axes[0].log,
                      false,
                      {{"sweep.csv", x, "lift_panhead_mean", "mean"},
                       {"sweep.csv", x, "lift_panhead_std", "std"}}});
    if (tunnel)
      panels.push_back({"tunnel: largest pressure change on the train (TSI limit 10 kPa)",
                        xl,
                        "Pa",
                        spec.axes[0].log,
                        false,
                        {{"sweep.csv", x, "tunnel_largest_pressure_change_pa", "largest change"},
                         {"sweep.csv", x, "tunnel_nose_entry_wave_pa", "nose-entry wave"}}});
    note(PlotPng((d / "lines.png").string(), panels, 1100, 300));
    return warnings;
  }
  const bool grid = spec.sampler == SweepSampler::kGrid;
  if (grid && spec.axes.size() > 2) {
    warnings.push_back("no maps: the grid has " + std::to_string(spec.axes.size()) +
                       " axes (maps are drawn over two)");
    return warnings;
  }
  // map.dat: x y and the mapped quantities, a blank line after each value of the first axis
  // (gnuplot's grid order for pm3d); NaN where a point failed.
  std::string data = "# " + spec.axes[0].key + " " + spec.axes[1].key;
  for (const auto& q : MapQuantities()) data += std::string(" ") + q.column;
  data += "\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const SweepRow& r = rows[i];
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.10g %.10g", r.axis_values[0], r.axis_values[1]);
    data += buffer;
    for (const auto& q : MapQuantities()) {
      const double v = r.results[ColumnOf(q.column)];
      std::snprintf(buffer, sizeof buffer, " %.10g", v);
      data += std::isnan(v) ? std::string(" NaN") : std::string(buffer);
    }
    data += "\n";
    if (grid && i + 1 < rows.size() && rows[i + 1].axis_values[0] != r.axis_values[0]) data += "\n";
  }
  WriteTextFileAtomic((d / "map.dat").string(), data);
  // The points checked at full order, ringed on every map.
  std::string check;
  if (!check_points.empty()) {
    check =
        "# the points checked at full order: " + spec.axes[0].key + " " + spec.axes[1].key + "\n";
    for (size_t index : check_points) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.10g %.10g\n", rows[index].axis_values[0],
                    rows[index].axis_values[1]);
      check += buffer;
    }
    WriteTextFileAtomic((d / "check_points.dat").string(), check);
  }
  for (size_t k = 0; k < MapQuantities().size(); ++k) {
    const Quantity& q = MapQuantities()[k];
    if (!AnyValue(rows, q.column)) continue;
    std::string gp;
    gp += "set title " + QuoteGnuplot(std::string(q.title) + " (" + q.unit + "), " + spec.name) +
          " noenhanced\n";
    gp += "set xlabel " + QuoteGnuplot(AxisLabel(spec.axes[0])) + " noenhanced\n";
    gp += "set ylabel " + QuoteGnuplot(AxisLabel(spec.axes[1])) + " noenhanced\n";
    if (spec.axes[0].log) gp += "set logscale x\n";
    if (spec.axes[1].log) gp += "set logscale y\n";
    gp += "set cblabel " + QuoteGnuplot(q.unit) + "\nset palette rgbformulae 33,13,10\n";
    if (std::string(q.column) == "en50367_margin_n")
      gp +=
          "set palette defined (-1 'red', 0 'white', 1 'blue')\n"
          "stats 'map.dat' using 5 nooutput\n"
          "m = abs(STATS_min) > abs(STATS_max) ? abs(STATS_min) : abs(STATS_max)\n"
          "set cbrange [-m:m]\n";
    const std::string col = std::to_string(3 + k);
    const std::string xy = AxisColumn(spec.axes[0], 1) + ":" + AxisColumn(spec.axes[1], 2);
    // The full-order check's points (if any), ringed.
    const std::string ringed =
        check.empty()
            ? std::string()
            : ", \\\n     'check_points.dat' using " + xy +
                  " with points pt 6 ps 2.5 lw 2 lc rgb 'black' title 'checked at full order'";
    gp += check.empty() ? "unset key\n" : "set key outside bottom center horizontal\n";
    if (grid && !spec.axes[0].log && !spec.axes[1].log && Uniform(spec.axes[0].values) &&
        Uniform(spec.axes[1].values)) {
      // Evenly spaced: one cell per point, centred on it; the points marked.
      gp += "set autoscale fix\n";
      gp += "plot 'map.dat' using " + xy + ":" + col +
            " with image notitle, \\\n"
            "     'map.dat' using " +
            xy + " with points pt 7 ps 0.3 lc rgb 'black' notitle" + ringed + "\n";
    } else if (grid) {
      gp += "set view map\nset pm3d map corners2color mean\n";
      std::string ringed3 = ringed;
      if (!ringed3.empty()) ringed3.replace(ringed3.find(" with points"), 0, ":(0)");
      gp += "splot 'map.dat' using " + xy + ":" + col +
            " with pm3d notitle, \\\n"
            "      'map.dat' using " +
            xy + ":(0) with points pt 7 ps 0.3 lc rgb 'black' notitle" + ringed3 + "\n";
    } else {
      gp += "plot 'map.dat' using " + xy + ":" + col + " with points pt 7 ps 1.4 palette notitle" +
            ringed + "\n";
    }
    note(RenderGnuplot((d / ("map_" + std::string(q.column) + ".png")).string(), gp, 900, 700));
  }
  return warnings;
}

}  // namespace panto
