// The calibration file (panto/calibration/calibration.h): parsed, and every case loaded at the
// start and at each parameter's bounds, before any passage runs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "panto/calibration/calibration.h"
#include "panto/cases/case.h"
#include "panto/cases/study_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/statistics.h"

namespace fs = std::filesystem;

namespace panto {

const EnumNames<GlobalMethod>& GlobalMethodNames() {
  static const EnumNames<GlobalMethod> names = {{GlobalMethod::kCrs2, "crs2"},
                                                {GlobalMethod::kDirectL, "direct_l"},
                                                {GlobalMethod::kMlsl, "mlsl"},
                                                {GlobalMethod::kNone, "none"}};
  return names;
}

size_t CalibrationSpec::residuals() const {
  size_t n = 0;
  for (const auto& c : cases) n += c.measured.size();
  return n;
}

namespace {

using study::Real;
using study::RefuseUnknownKeys;
using study::Text;

// The statistics a calibration may fit: those of RunStatistics that vary smoothly enough with
// the parameters to be measured and fitted (no verdicts, no counts).
const std::vector<std::string>& FittableStatistics() {
  static const std::vector<std::string> names = {
      "contact_force_mean",      "contact_force_std",       "contact_force_max",
      "contact_force_min",       "contact_force_stat_max",  "contact_force_stat_min",
      "loss_of_contact_percent", "strip_displacement_mean", "strip_displacement_std",
      "strip_displacement_max",  "strip_displacement_min",  "lift_strip_support_mean",
      "lift_strip_support_std",  "lift_bracket_mean",       "lift_bracket_std",
      "lift_panhead_mean",       "lift_panhead_std"};
  return names;
}

std::string StatisticName(const std::string& name, const std::string& where) {
  const auto& names = FittableStatistics();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error(where + ": unknown statistic " + name + study::DidYouMean(name, names) +
                " (allowed: " + list + ")");
  }
  return name;
}

double Sigma(const YAML::Node& node, const std::string& where) {
  const double s = Real(node, where);
  if (!(s > 0)) throw Error(where + " = " + FormatReal(s) + ": must be > 0");
  return s;
}

// A key a parameter may set: a real key or one element of a list of reals.
void CheckParameterKey(const KeySchema& schema, const std::string& key, const std::string& where) {
  long element = -1;
  const KeyInfo* info = schema.Lookup(key, &element);
  if (info == nullptr) {
    std::vector<std::string> names;
    for (const auto& k : schema.Keys()) names.push_back(k.name);
    std::string base;
    size_t index = 0;
    throw Error(where + ": no such case key" +
                study::DidYouMean(SplitElementKey(key, &base, &index) ? base : key, names) +
                " (panto keys lists them; a list element is written key[i])");
  }
  if (element < 0 && info->kind == KeyKind::kRealList)
    throw Error(where + ": a list of reals; fit one element, written " + key + "[0], " + key +
                "[1], ...");
  if (element < 0 && info->kind != KeyKind::kReal)
    throw Error(where + ": a " + std::string(ToString(info->kind)) +
                " key; a calibration fits real numbers");
}

CalibrationParameter ParseParameter(const std::string& key, const YAML::Node& node,
                                    const std::string& where, const KeySchema& schema) {
  if (!node.IsMap()) throw Error(where + ": a map with start, min and max");
  RefuseUnknownKeys(node, {"start", "min", "max", "tied"}, where);
  CheckParameterKey(schema, key, where);
  CalibrationParameter p;
  p.keys = {key};
  for (const char* k : {"start", "min", "max"})
    if (!node[k]) throw Error(where + ": no " + k + " (give start, min and max)");
  p.start = Real(node["start"], where + ".start");
  p.min = Real(node["min"], where + ".min");
  p.max = Real(node["max"], where + ".max");
  if (!(p.min < p.max))
    throw Error(where + ": min = " + FormatReal(p.min) +
                " is not below max = " + FormatReal(p.max));
  if (p.start < p.min || p.start > p.max)
    throw Error(where + ".start = " + FormatReal(p.start) + ": outside [" + FormatReal(p.min) +
                ", " + FormatReal(p.max) + "]");
  if (node["tied"]) {
    const YAML::Node tied = node["tied"];
    if (!tied.IsSequence() || tied.size() == 0)
      throw Error(where + ".tied: a list of the case keys that take this parameter's value");
    for (size_t i = 0; i < tied.size(); ++i) {
      const std::string at = where + ".tied[" + std::to_string(i) + "]";
      const std::string k = Text(tied[i], at);
      CheckParameterKey(schema, k, at + " (" + k + ")");
      p.keys.push_back(k);
    }
  }
  return p;
}

std::vector<MeasuredStatistic> ParseMeasured(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap() || node.size() == 0)
    throw Error(where + ": a map of statistics, each {value: V, sigma: S}");
  std::vector<MeasuredStatistic> out;
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    const std::string at = where + "." + name;
    MeasuredStatistic m;
    m.name = StatisticName(name, at);
    if (!kv.second.IsMap()) throw Error(at + ": must be {value: V, sigma: S}");
    RefuseUnknownKeys(kv.second, {"value", "sigma"}, at);
    if (!kv.second["value"] || !kv.second["sigma"])
      throw Error(at + ": give both value and sigma (its one-sigma uncertainty)");
    m.value = Real(kv.second["value"], at + ".value");
    m.sigma = Sigma(kv.second["sigma"], at + ".sigma");
    out.push_back(m);
  }
  return out;
}

// measured_series: {file, column, sigma: {statistic: S}}: the statistics computed from the
// series the way a run computes them.
std::vector<MeasuredStatistic> ParseSeries(const YAML::Node& node, const std::string& where,
                                           const std::string& dir, const Case& c,
                                           std::string* file) {
  if (!node.IsMap()) throw Error(where + ": a map with file, column and sigma");
  RefuseUnknownKeys(node, {"file", "column", "sigma"}, where);
  if (!node["file"]) throw Error(where + ": no file (a CSV of the measured contact force)");
  if (!node["sigma"])
    throw Error(where + ": no sigma (the one-sigma uncertainty of each statistic to fit)");
  fs::path path(Text(node["file"], where + ".file"));
  if (path.is_relative()) path = fs::path(dir.empty() ? "." : dir) / path;
  *file = path.lexically_normal().string();
  if (!fs::is_regular_file(path)) throw Error(where + ".file: " + *file + " is not a file");
  const std::string column =
      node["column"] ? Text(node["column"], where + ".column") : "contact_force_n";
  const Table t = ReadCsv(*file);
  const std::vector<double>& force = t.Column(column, *file);
  std::vector<double> position;
  const auto has = [&](const char* name) {
    return std::find(t.names.begin(), t.names.end(), name) != t.names.end();
  };
  const RunOptions& run = c.options.run;
  if (has("position_m")) {
    position = t.Column("position_m", *file);
  } else if (has("time_s")) {
    for (double time : t.Column("time_s", *file))
      position.push_back(run.start_position_m + run.speed_mps * time);
  } else {
    throw Error(*file + ": no position_m or time_s column (where each sample was taken)");
  }
  const auto all =
      SeriesStatistics(*file, position, force, run.start_position_m + run.stats_skip_m);
  const YAML::Node sigma = node["sigma"];
  if (!sigma.IsMap() || sigma.size() == 0)
    throw Error(where + ".sigma: a map of statistics and their one-sigma uncertainties");
  std::vector<MeasuredStatistic> out;
  for (const auto& kv : sigma) {
    const std::string name = kv.first.as<std::string>();
    const std::string at = where + ".sigma." + name;
    StatisticName(name, at);
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const MeasuredStatistic& m) { return m.name == name; });
    if (it == all.end())
      throw Error(at +
                  ": a contact-force series gives only contact_force_* and "
                  "loss_of_contact_percent");
    MeasuredStatistic m = *it;
    m.sigma = Sigma(kv.second, at);
    out.push_back(m);
  }
  return out;
}

std::string Label(size_t i, const Case& c) {
  return "cases[" + std::to_string(i) + "] (" + c.name + ", " +
         FormatReal(c.options.run.speed_mps * 3.6) + " km/h)";
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::vector<std::string> ParameterOverrides(const CalibrationSpec& spec,
                                            const std::vector<double>& x) {
  std::vector<std::string> o;
  for (size_t i = 0; i < spec.parameters.size(); ++i)
    for (const auto& key : spec.parameters[i].keys)
      o.push_back(key + "=" + study::FormatExact(x[i]));
  return o;
}

std::vector<MeasuredStatistic> SeriesStatistics(const std::string& source,
                                                const std::vector<double>& position_m,
                                                const std::vector<double>& force_n,
                                                double first_position_m) {
  std::vector<double> kept;
  for (size_t i = 0; i < force_n.size(); ++i)
    if (position_m[i] >= first_position_m - 1e-9) kept.push_back(force_n[i]);
  if (kept.size() < 2)
    throw Error(source + ": " + std::to_string(kept.size()) + " samples from position " +
                FormatReal(first_position_m) +
                " m on (run.start_position_m + run.stats_skip_m); statistics need at least 2");
  const ContactForceStatistics s = ComputeContactForceStatistics(kept);
  return {{"contact_force_mean", s.basic.mean, 1},       {"contact_force_std", s.basic.std, 1},
          {"contact_force_max", s.basic.max, 1},         {"contact_force_min", s.basic.min, 1},
          {"contact_force_stat_max", s.stat_max, 1},     {"contact_force_stat_min", s.stat_min, 1},
          {"loss_of_contact_percent", s.loss_percent, 1}};
}

CalibrationSpec ParseCalibration(const std::string& text, const std::string& source) {
  const YAML::Node root = study::Parse(text, source);
  if (!root.IsMap())
    throw Error(source + ": a calibration file is a map with sections cases and parameters");
  RefuseUnknownKeys(root, {"calibration", "cases", "parameters"}, source);
  CalibrationSpec s;
  s.source = source;
  s.text = text;
  s.name = fs::path(source).stem().string();
  const std::string dir = fs::path(source).parent_path().string();

  if (const YAML::Node o = root["calibration"]) {
    const std::string where = source + ": calibration";
    if (!o.IsMap()) throw Error(where + ": a map of the fit's settings");
    RefuseUnknownKeys(o,
                      {"aero_model", "global", "global_evaluations", "local_iterations",
                       "derivative_step", "seed"},
                      where);
    if (o["aero_model"]) s.aero_model = Text(o["aero_model"], where + ".aero_model");
    if (o["global"]) s.global = study::Choice(o["global"], where + ".global", GlobalMethodNames());
    if (o["global_evaluations"]) {
      s.global_evaluations = study::Integer(o["global_evaluations"], where + ".global_evaluations");
      if (s.global_evaluations < 1 || s.global_evaluations > 1000000)
        throw Error(where + ".global_evaluations = " + std::to_string(s.global_evaluations) +
                    ": must be in [1, 1000000]");
    }
    if (o["local_iterations"]) {
      s.local_iterations = study::Integer(o["local_iterations"], where + ".local_iterations");
      if (s.local_iterations < 1 || s.local_iterations > 10000)
        throw Error(where + ".local_iterations = " + std::to_string(s.local_iterations) +
                    ": must be in [1, 10000]");
    }
    if (o["derivative_step"]) {
      s.derivative_step = Real(o["derivative_step"], where + ".derivative_step");
      if (!(s.derivative_step > 0 && s.derivative_step <= 0.1))
        throw Error(where + ".derivative_step = " + FormatReal(s.derivative_step) +
                    ": must be in (0, 0.1] (a fraction of each parameter's range)");
    }
    if (o["seed"]) s.seed = study::Integer(o["seed"], where + ".seed");
  }

  const YAML::Node params = root["parameters"];
  if (!params || !params.IsMap() || params.size() == 0)
    throw Error(source + ": parameters: a map of case keys to fit, each {start, min, max}");
  CaseOptions defaults;
  KeySchema schema;
  BindKeys(schema, &defaults);
  std::set<std::string> fitted;
  for (const auto& kv : params) {
    const std::string key = kv.first.as<std::string>();
    CalibrationParameter p = ParseParameter(key, kv.second, source + ": parameters." + key, schema);
    for (const auto& k : p.keys)
      if (!fitted.insert(k).second)
        throw Error(source + ": parameters." + key + ": " + k + " is fitted twice");
    s.parameters.push_back(std::move(p));
  }

  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsSequence() || cases.size() == 0)
    throw Error(source + ": cases: a list of at least one case with its measured statistics");
  std::vector<double> start;
  for (const auto& p : s.parameters) start.push_back(p.start);
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string where = source + ": cases[" + std::to_string(i) + "]";
    const YAML::Node n = cases[i];
    if (!n.IsMap()) throw Error(where + ": a map with case, set and measured");
    RefuseUnknownKeys(n, {"case", "set", "measured", "measured_series"}, where);
    CalibrationCase c;
    if (n["case"]) c.case_path = study::CasePath(n["case"], where + ".case", dir);
    if (n["set"]) {
      std::vector<std::string> keys;
      c.overrides = study::SetOverrides(n["set"], where + ".set", &keys);
      for (const auto& k : keys) {
        if (fitted.count(k))
          throw Error(where + ".set: " + k + " is also a fitted parameter (which value wins?)");
        if (k == "run.aero_model" && !s.aero_model.empty())
          throw Error(where + ".set: run.aero_model is also calibration.aero_model");
      }
    }
    if (!s.aero_model.empty()) c.overrides.push_back("run.aero_model=" + s.aero_model);
    if (!n["measured"] && !n["measured_series"])
      throw Error(where + ": no measured statistics (measured: or measured_series:)");
    Case loaded;
    try {
      loaded = LoadCase(c.case_path, Concat(c.overrides, ParameterOverrides(s, start)));
    } catch (const Error& e) {
      throw Error(where + " at the parameters' start: " + e.what());
    }
    if (loaded.options.windowed())
      throw Error(where + ": run.aero_model = " + loaded.options.run.aero_model +
                  " is coupled window by window (hours a passage); calibrate with none, "
                  "quasi_steady or the surrogate rom");
    c.label = Label(i, loaded);
    if (n["measured"]) c.measured = ParseMeasured(n["measured"], where + ".measured");
    if (n["measured_series"]) {
      auto more = ParseSeries(n["measured_series"], where + ".measured_series", dir, loaded,
                              &c.series_file);
      for (const auto& m : more) {
        for (const auto& have : c.measured)
          if (have.name == m.name)
            throw Error(where + ": " + m.name + " is in both measured and measured_series");
        c.measured.push_back(m);
      }
    }
    // Each parameter at each bound, the others at their start: a value the case refuses (a
    // mass of 0) is a bound to correct now, not a failed evaluation later.
    for (size_t k = 0; k < s.parameters.size(); ++k) {
      for (const double bound : {s.parameters[k].min, s.parameters[k].max}) {
        std::vector<double> x = start;
        x[k] = bound;
        try {
          LoadCase(c.case_path, Concat(c.overrides, ParameterOverrides(s, x)));
        } catch (const Error& e) {
          throw Error(source + ": parameters." + s.parameters[k].key() + " = " + FormatReal(bound) +
                      " (a bound) in cases[" + std::to_string(i) + "]: " + e.what());
        }
      }
    }
    s.cases.push_back(std::move(c));
  }
  return s;
}

CalibrationSpec LoadCalibration(const std::string& path) {
  PANTO_CHECK(fs::is_regular_file(path), path, ": no such calibration file");
  return ParseCalibration(ReadTextFile(path), path);
}

}  // namespace panto
