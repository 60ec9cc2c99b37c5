// The calibration directory (panto/calibration/calibration.h): calibration.json last, the
// calibrated parameter set(s), report.md, history.csv and the figures.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "panto/calibration/calibration.h"
#include "panto/cases/case.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/plot.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

using json = nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string Fmt(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

json ToJson(const CalibrationSpec& spec, const CalibrationResult& r) {
  json j;
  j["calibration"] = spec.name;
  j["source"] = spec.source;
  j["status"] = r.status;
  if (!r.message.empty()) j["message"] = r.message;
  json params = json::object();
  for (const auto& e : r.parameters) {
    json p;
    p["value"] = e.value;
    p["std"] = e.std ? Number(*e.std) : json(nullptr);
    p["ci95"] = e.std ? json::array({e.ci95_low, e.ci95_high}) : json(nullptr);
    p["identifiable"] = e.identifiable;
    p["start"] = e.start;
    p["min"] = e.min;
    p["max"] = e.max;
    p["bound_hit"] = e.bound_hit.empty() ? json(nullptr) : json(e.bound_hit);
    if (!e.tied.empty()) p["tied"] = e.tied;
    params[e.key] = p;
  }
  j["parameters"] = params;
  json keys = json::array();
  for (const auto& e : r.parameters) keys.push_back(e.key);
  json corr = json::array();
  for (const auto& row : r.correlation) {
    json line = json::array();
    for (double v : row) line.push_back(Number(v));
    corr.push_back(line);
  }
  j["correlation"] = {{"keys", keys}, {"matrix", corr}};
  json ni = json::array();
  for (const auto& n : r.non_identifiable) {
    json step = json::object();
    for (const auto& [key, dx] : n.step) step[key] = dx;
    ni.push_back({{"step", step},
                  {"singular_value_ratio", n.singular_value_ratio},
                  {"description", n.Describe()}});
  }
  j["non_identifiable"] = ni;
  json stats = json::array();
  for (size_t i = 0; i < r.statistics.size(); ++i) {
    const StatisticFit& s = r.statistics[i];
    json sens = json::object();
    if (i < r.sensitivity.size())
      for (size_t k = 0; k < r.parameters.size(); ++k)
        sens[r.parameters[k].key] = Number(r.sensitivity[i][k]);
    stats.push_back({{"case", spec.cases[s.case_index].label},
                     {"statistic", s.name},
                     {"measured", s.measured},
                     {"sigma", s.sigma},
                     {"fitted", s.fitted},
                     {"residual_sigmas", s.residual_sigmas},
                     {"sensitivity", sens}});
  }
  j["statistics"] = stats;
  j["chi_square"] = Number(r.chi_square);
  j["chi_square_start"] = Number(r.chi_square_start);
  j["chi_square_after_global"] = Number(r.chi_square_global);
  j["dof"] = r.dof;
  j["p_value"] = r.p_value ? Number(*r.p_value) : json(nullptr);
  j["covariance"] = r.covariance;
  j["evaluations"] = {{"total", r.evaluations},
                      {"global", r.global_evaluations},
                      {"local", r.local_evaluations},
                      {"failed", r.failed_evaluations}};
  j["global"] = {{"method", r.global_method}, {"best_chi_square", Number(r.chi_square_global)}};
  j["local"] = {{"method", "Ceres Levenberg-Marquardt, bounded"},
                {"iterations", r.local_iterations},
                {"termination", r.local_termination},
                {"derivative_step", spec.derivative_step}};
  j["threads"] = r.threads;
  j["reused_roof_and_inflow"] = r.reused_inputs;
  j["wall_time_s"] = r.wall_time_s;
  j["warnings"] = r.warnings;
  return j;
}

// The sections the fitted keys belong to, and each one's parameter set: the first case's
// section at the fitted values (every key that differs from its default, and the fitted ones).
std::map<std::string, std::string> CalibratedSets(const CalibrationSpec& spec,
                                                  const CalibrationResult& r) {
  std::vector<double> x;
  for (const auto& e : r.parameters) x.push_back(e.value);
  std::vector<std::string> o = spec.cases.front().overrides;
  const auto po = ParameterOverrides(spec, x);
  o.insert(o.end(), po.begin(), po.end());
  Case c = LoadCase(spec.cases.front().case_path, o);
  KeySchema schema;
  BindKeys(schema, &c.options);
  std::map<std::string, std::vector<std::string>> fitted;  // section -> base keys
  for (const auto& p : spec.parameters)
    for (const auto& key : p.keys) {
      std::string base = key;
      size_t index = 0;
      SplitElementKey(key, &base, &index);
      fitted[base.substr(0, base.find('.'))].push_back(base);
    }
  std::map<std::string, std::string> sets;
  for (const auto& [section, keys] : fitted) {
    std::string text = "# " + section + " keys calibrated by `panto calibrate " + spec.source +
                       "`\n# (chi^2 = " + Fmt(r.chi_square) + ", status " + r.status +
                       "), on the section of " + spec.cases.front().label +
                       ".\n# Use it in a case file as\n#   " + section +
                       ": {include: ./calibrated.yaml}\n";
    for (const auto& info : schema.Keys()) {
      if (info.name.rfind(section + ".", 0) != 0) continue;
      const std::string current = schema.Current(info.name);
      const bool is_fitted = std::find(keys.begin(), keys.end(), info.name) != keys.end();
      if (!is_fitted && current == info.default_text) continue;
      std::string value = current;
      if (info.kind == KeyKind::kString || info.kind == KeyKind::kPath) {
        YAML::Emitter e;
        e << YAML::DoubleQuoted << current;
        value = e.c_str();
      }
      text += info.name.substr(section.size() + 1) + ": " + value +
              (is_fitted ? "  # fitted" : "") + "\n";
    }
    sets[section] = text;
  }
  return sets;
}

std::string Report(const CalibrationSpec& spec, const CalibrationResult& r,
                   const std::vector<std::pair<std::string, std::string>>& set_files,
                   bool figures) {
  std::string md = "# Calibration " + spec.name + "\n\n";
  md += "From `" + spec.source + "`: " + std::to_string(spec.cases.size()) + " case(s), " +
        std::to_string(spec.residuals()) + " measured statistics, " +
        std::to_string(spec.parameters.size()) + " parameter(s).\n\n";
  md += "**Status: " + r.status + "**" + (r.message.empty() ? "" : " (" + r.message + ")") +
        ". chi^2 = " + Fmt(r.chi_square) + " with " + std::to_string(r.dof) +
        " degree(s) of freedom" +
        (r.p_value ? ", p-value " + Fmt(*r.p_value, "%.3g")
                   : std::string(" (as many parameters as statistics)")) +
        "; chi^2 at the start " + Fmt(r.chi_square_start) + ", after the global stage (" +
        r.global_method + ") " + Fmt(r.chi_square_global) + ".\n\n";
  md +=
      "## Parameters\n\n| key | start | value | std | 95 % interval | bounds | note |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& e : r.parameters) {
    std::string note = e.identifiable ? "" : "not identifiable (below)";
    if (!e.bound_hit.empty())
      note += (note.empty() ? "" : "; ") + std::string("at its ") + e.bound_hit;
    if (!e.tied.empty()) {
      std::string t;
      for (const auto& k : e.tied) t += (t.empty() ? "" : ", ") + k;
      note += (note.empty() ? "" : "; ") + std::string("tied: ") + t;
    }
    if (e.std && e.ci95_high - e.ci95_low > e.max - e.min)
      note += (note.empty() ? "" : "; ") + std::string("interval wider than the bounds");
    md += "| " + e.key + " | " + Fmt(e.start) + " | " + Fmt(e.value) + " | " +
          (e.std ? Fmt(*e.std, "%.3g") : "-") + " | " +
          (e.std ? "[" + Fmt(e.ci95_low) + ", " + Fmt(e.ci95_high) + "]" : "-") + " | [" +
          Fmt(e.min) + ", " + Fmt(e.max) + "] | " + note + " |\n";
  }
  if (!r.non_identifiable.empty()) {
    md +=
        "\n## Not identifiable\n\nThe measured statistics do not see these combinations "
        "(singular value of the whitened Jacobian below 1e-6 of the largest); each is a step "
        "of the parameters that leaves every statistic as it is:\n\n";
    for (const auto& n : r.non_identifiable) md += "- " + n.Describe() + "\n";
  }
  md +=
      "\n## Statistics\n\n| case | statistic | measured | sigma | fitted | residual (sigma) |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& s : r.statistics)
    md += "| " + spec.cases[s.case_index].label + " | " + s.name + " | " + Fmt(s.measured) + " | " +
          Fmt(s.sigma, "%.3g") + " | " + Fmt(s.fitted) + " | " + Fmt(s.residual_sigmas, "%+.3f") +
          " |\n";
  if (!r.correlation.empty() && r.parameters.size() > 1) {
    md += "\n## Correlation\n\n|   |";
    for (const auto& e : r.parameters) md += " " + e.key + " |";
    md += "\n|---|";
    for (size_t i = 0; i < r.parameters.size(); ++i) md += "---|";
    md += "\n";
    for (size_t i = 0; i < r.parameters.size(); ++i) {
      md += "| " + r.parameters[i].key + " |";
      for (double v : r.correlation[i]) md += " " + Fmt(v, "%+.3f") + " |";
      md += "\n";
    }
  }
  md += "\n## The fit\n\n- Evaluations: " + std::to_string(r.evaluations) + " (global " +
        std::to_string(r.global_evaluations) + ", local and covariance " +
        std::to_string(r.local_evaluations) + ", failed " + std::to_string(r.failed_evaluations) +
        "), on " + std::to_string(r.threads) + " thread(s), " + Fmt(r.wall_time_s, "%.1f") +
        " s; roof motion and inflow " +
        (r.reused_inputs ? "built once per case" : "rebuilt each time") +
        ".\n- Ceres: " + std::to_string(r.local_iterations) + " iteration(s), " +
        r.local_termination + "\n- Covariance: " + r.covariance + "\n";
  for (const auto& w : r.warnings) md += "- Warning: " + w + "\n";
  if (!set_files.empty()) {
    md += "\n## Using the result\n\n";
    for (const auto& [section, file] : set_files)
      md += "- `" + file + "`: the " + section +
            " section at the fitted values; in a case file, `" + section + ": {include: ./" + file +
            "}` (the path relative to the case file)\n";
  }
  if (figures)
    md +=
        "\n## Figures\n\n![statistics](statistics.png)\n\n![convergence](convergence.png)\n\n"
        "![correlation](correlation.png)\n";
  return md;
}

void WriteHistory(const fs::path& dir, const CalibrationSpec& spec, const CalibrationResult& r) {
  std::string csv = "evaluation,stage,stage_code,ok,chi_square,best_chi_square";
  for (const auto& p : spec.parameters) csv += "," + p.key();
  csv += "\n";
  double best = INFINITY;
  for (const auto& h : r.history) {
    const int code = h.stage == "start" ? 0 : h.stage == "global" ? 1 : h.stage == "local" ? 2 : 3;
    if (h.ok) best = std::min(best, h.chi_square);
    csv += std::to_string(h.evaluation) + "," + h.stage + "," + std::to_string(code) + "," +
           (h.ok ? "1" : "0") + "," + (h.ok ? Fmt(h.chi_square, "%.10g") : "") + "," +
           (std::isfinite(best) ? Fmt(best, "%.10g") : "");
    for (double v : h.x) csv += "," + Fmt(v, "%.10g");
    csv += "\n";
  }
  WriteTextFileAtomic((dir / "history.csv").string(), csv);
}

std::vector<std::string> WriteFigures(const fs::path& dir, const CalibrationSpec& spec,
                                      const CalibrationResult& r) {
  std::vector<std::string> warnings;
  auto note = [&](const std::string& problem) {
    if (!problem.empty()) warnings.push_back(problem);
  };
  // Measured (with one sigma) and fitted, each statistic in its own units, then residuals.
  std::string data = "# index label measured sigma fitted residual_sigmas\n";
  for (size_t i = 0; i < r.statistics.size(); ++i) {
    const auto& s = r.statistics[i];
    const std::string label =
        (spec.cases.size() > 1 ? "case " + std::to_string(s.case_index) + " " : "") + s.name;
    data += std::to_string(i) + " \"" + label + "\" " + Fmt(s.measured, "%.10g") + " " +
            Fmt(s.sigma, "%.10g") + " " + Fmt(s.fitted, "%.10g") + " " +
            Fmt(s.residual_sigmas, "%.10g") + "\n";
  }
  WriteTextFileAtomic((dir / "statistics.dat").string(), data);
  std::string gp =
      "set multiplot layout 2,1\nset key outside top center horizontal\nset grid ytics\n"
      "set xtics rotate by -30 noenhanced\nset xrange [-0.5:" +
      std::to_string(r.statistics.size()) + "-0.5]\n";
  gp +=
      "set title " + QuoteGnuplot("measured and fitted statistics, " + spec.name) + " noenhanced\n";
  gp += "set ylabel 'value (the statistic''s unit)'\n";
  gp +=
      "plot 'statistics.dat' using 1:3:4:xtic(2) with yerrorbars pt 7 lc rgb 'black' "
      "title 'measured +- sigma', '' using 1:5 with points pt 4 ps 1.6 lw 2 lc rgb 'red' "
      "title 'fitted'\n";
  gp +=
      "set title 'residuals (model - measured) / sigma'\nset ylabel 'sigmas'\n"
      "set yrange [*<-3:3<*]\n"
      "plot 'statistics.dat' using 1:6:xtic(2) with impulses lw 6 lc rgb 'red' notitle, "
      "1 dt 2 lc rgb 'gray' notitle, -1 dt 2 lc rgb 'gray' notitle, 0 lc rgb 'black' notitle\n"
      "unset multiplot\n";
  note(RenderGnuplot((dir / "statistics.png").string(), gp, 1000, 800));

  gp = "set datafile separator ','\nset key outside top center horizontal\nset logscale y\n"
       "set grid\nset format y '%g'\nset xlabel 'evaluation'\nset ylabel 'chi^2'\n";
  gp += "set title " + QuoteGnuplot("convergence, " + spec.name) + " noenhanced\n";
  gp +=
      "plot 'history.csv' using 1:($3==1 ? $5 : 1/0) with points pt 7 ps 0.5 lc rgb '#888888' "
      "title 'global (" +
      r.global_method +
      ")', "
      "'' using 1:($3==2 ? $5 : 1/0) with points pt 7 ps 0.6 lc rgb 'blue' title 'local (Ceres)', "
      "'' using 1:($3==0 ? $5 : 1/0) with points pt 5 ps 1.2 lc rgb 'black' title 'start', "
      "'' using 1:6 with lines lw 2 lc rgb 'red' title 'best so far'\n";
  note(RenderGnuplot((dir / "convergence.png").string(), gp, 1000, 600));

  const size_t p = r.parameters.size();
  if (!r.correlation.empty()) {
    std::string m = "# i j correlation (NaN: not identifiable)\n";
    for (size_t i = 0; i < p; ++i) {
      for (size_t j = 0; j < p; ++j)
        m += std::to_string(j) + " " + std::to_string(i) + " " +
             (std::isfinite(r.correlation[i][j]) ? Fmt(r.correlation[i][j], "%.6f")
                                                 : std::string("NaN")) +
             "\n";
      m += "\n";
    }
    WriteTextFileAtomic((dir / "correlation.dat").string(), m);
    std::string tics;
    for (size_t i = 0; i < p; ++i)
      tics += (i ? ", " : "") + QuoteGnuplot(r.parameters[i].key) + " " + std::to_string(i);
    gp = "set title " + QuoteGnuplot("parameter correlation, " + spec.name) + " noenhanced\n";
    gp += "set xtics (" + tics + ") rotate by -30 noenhanced\nset ytics (" + tics +
          ") noenhanced\nset cbrange [-1:1]\nset palette defined (-1 'blue', 0 'white', 1 'red')\n"
          "set xrange [-0.5:" +
          std::to_string(p) + "-0.5]\nset yrange [" + std::to_string(p) +
          "-0.5:-0.5]\nset size ratio -1\n"
          "plot 'correlation.dat' using 1:2:3 with image notitle, "
          "'' using 1:2:(sprintf('%+.2f', $3)) with labels notitle\n";
    note(RenderGnuplot((dir / "correlation.png").string(), gp, 800, 700));
  }
  return warnings;
}

}  // namespace

const std::vector<std::string>& CalibrationOutputFiles() {
  static const std::vector<std::string> files = {
      "calibration.json", "report.md",       "history.csv",     "statistics.dat",
      "statistics.png",   "statistics.gp",   "convergence.png", "convergence.gp",
      "correlation.dat",  "correlation.png", "correlation.gp",  "calibrated.yaml"};
  return files;
}

void PrepareCalibrationDirectory(const std::string& out_dir) {
  const fs::path dir(out_dir);
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw Error(out_dir + ": not a directory");
    const bool empty = fs::directory_iterator(dir, ec) == fs::directory_iterator();
    if (!empty && !fs::exists(dir / "calibration.json", ec))
      throw Error(out_dir +
                  ": holds files that are not a calibration's; give a new or empty directory");
  }
  OpenRunDirectory(out_dir);
  // An earlier calibration's files go first: a directory with a calibration.json holds one
  // whole calibration.
  for (const auto& f : CalibrationOutputFiles()) fs::remove(dir / f, ec);
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("calibrated_", 0) == 0) fs::remove(entry.path(), ec);
  }
}

void WriteCalibration(const std::string& out_dir, const CalibrationSpec& spec,
                      const CalibrationResult& result, bool figures) {
  const fs::path dir(out_dir);
  CalibrationResult r = result;
  std::vector<std::pair<std::string, std::string>> set_files;  // section, file
  if (!r.parameters.empty()) {
    const auto sets = CalibratedSets(spec, r);
    for (const auto& [section, text] : sets) {
      const std::string file =
          sets.size() == 1 ? "calibrated.yaml" : "calibrated_" + section + ".yaml";
      std::string t = text;
      if (sets.size() > 1) {
        const size_t at = t.find("./calibrated.yaml");
        t.replace(at, std::string("./calibrated.yaml").size(), "./" + file);
      }
      WriteTextFileAtomic((dir / file).string(), t);
      set_files.push_back({section, file});
    }
  }
  WriteHistory(dir, spec, r);
  if (figures)
    for (const auto& w : WriteFigures(dir, spec, r)) r.warnings.push_back("figure: " + w);
  WriteTextFileAtomic((dir / "report.md").string(), Report(spec, r, set_files, figures));
  WriteJsonAtomic((dir / "calibration.json").string(), ToJson(spec, r));
}

}  // namespace panto
