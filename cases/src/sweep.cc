// The sweep file, its points and one point's row (panto/cases/sweep.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>

#include <yaml-cpp/yaml.h>

#include "panto/cases/run.h"
#include "panto/cases/study_file.h"
#include "panto/cases/sweep.h"
#include "panto/core/error.h"
#include "panto/core/io.h"

namespace fs = std::filesystem;

namespace panto {

const EnumNames<SweepSampler>& SweepSamplerNames() {
  static const EnumNames<SweepSampler> names = {{SweepSampler::kGrid, "grid"},
                                                {SweepSampler::kLatinHypercube, "latin_hypercube"}};
  return names;
}
const EnumNames<SweepKeep>& SweepKeepNames() {
  static const EnumNames<SweepKeep> names = {{SweepKeep::kStatistics, "statistics"},
                                             {SweepKeep::kRuns, "runs"}};
  return names;
}

const std::vector<std::string>& SweepResultColumns() {
  static const std::vector<std::string> columns = {"contact_force_mean",
                                                   "contact_force_std",
                                                   "contact_force_max",
                                                   "contact_force_min",
                                                   "contact_force_stat_max",
                                                   "contact_force_stat_min",
                                                   "loss_of_contact_percent",
                                                   "en50367_fm_limit_n",
                                                   "en50367_sigma_limit_n",
                                                   "en50367_margin_n",
                                                   "en50367_pass",
                                                   "lift_strip_support_mean",
                                                   "lift_strip_support_std",
                                                   "lift_bracket_mean",
                                                   "lift_bracket_std",
                                                   "lift_panhead_mean",
                                                   "lift_panhead_std",
                                                   "strip_displacement_std",
                                                   "strip_displacement_max",
                                                   "tunnel_nose_entry_wave_pa",
                                                   "tunnel_largest_pressure_change_pa",
                                                   "tunnel_tsi_pass",
                                                   "u_rel_max_mps",
                                                   "warnings"};
  return columns;
}

namespace {

constexpr size_t kMaxPoints = 1000000;  // a sweep larger than this is a typo, not a study
const double kNaN = std::numeric_limits<double>::quiet_NaN();

using study::Choice;
using study::DidYouMean;
using study::FormatExact;
using study::Integer;
using study::Real;
using study::RefuseUnknownKeys;
using study::Text;

std::string Where(const std::string& source, const std::string& what) {
  return source + ": " + what;
}

// ---- reading the sweep file

SweepAxis ParseAxis(const YAML::Node& node, const std::string& where, const KeySchema& keys) {
  if (!node.IsMap()) throw Error(where + ": an axis is a map with key and values or from/to");
  RefuseUnknownKeys(node, {"key", "values", "from", "to", "count", "step", "spacing", "unit"},
                    where);
  if (!node["key"]) throw Error(where + ": no key (the case key this axis varies)");
  SweepAxis a;
  a.key = Text(node["key"], where + ".key");
  const std::string at = where + " (" + a.key + ")";
  long element = -1;  // an element of a list of reals: pantograph.masses_kg[0]
  const KeyInfo* info = keys.Lookup(a.key, &element);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& k : keys.Keys()) names.push_back(k.name);
    throw Error(at + ": no such case key" + DidYouMean(a.key, names) + " (panto keys lists them)");
  }
  if (element < 0 && info->kind != KeyKind::kReal && info->kind != KeyKind::kInteger)
    throw Error(at + ": a " + ToString(info->kind) + " key; an axis varies a number" +
                (info->kind == KeyKind::kRealList ? " (one element: " + a.key + "[0])" : ""));
  a.integer = info->kind == KeyKind::kInteger;
  double divisor = 1.0;  // written value / divisor = SI value
  if (node["unit"]) {
    const std::string unit = Text(node["unit"], at + ".unit");
    if (unit == "km/h" && info->unit == "m/s") {
      divisor = 3.6;
      a.written_unit = unit;
      a.written_per_si = divisor;
    } else if (unit != info->unit) {
      throw Error(at + ".unit = " + unit + ": the key is in " +
                  (info->unit.empty() ? std::string("no unit") : info->unit) +
                  (info->unit == "m/s" ? " (km/h is converted)" : ""));
    }
  }
  const bool has_values = static_cast<bool>(node["values"]);
  const bool has_range = node["from"] || node["to"] || node["count"] || node["step"];
  if (has_values == has_range)
    throw Error(at + ": give either values: [...] or from/to with count or step");
  if (has_values) {
    const YAML::Node v = node["values"];
    if (!v.IsSequence()) throw Error(at + ".values: must be a list of numbers");
    if (v.size() == 0) throw Error(at + ".values: empty axis (give at least one value)");
    if (node["spacing"]) throw Error(at + ".spacing: only a from/to range has a spacing");
    for (size_t i = 0; i < v.size(); ++i)
      a.values.push_back(Real(v[i], at + ".values[" + std::to_string(i) + "]") / divisor);
  } else {
    if (!node["from"] || !node["to"]) throw Error(at + ": a range needs both from and to");
    const double from = Real(node["from"], at + ".from"), to = Real(node["to"], at + ".to");
    if (to < from)
      throw Error(at + ": to = " + FormatReal(to) + " is below from = " + FormatReal(from));
    if (static_cast<bool>(node["count"]) == static_cast<bool>(node["step"]))
      throw Error(at + ": a range needs exactly one of count and step");
    std::string spacing = "linear";
    if (node["spacing"]) spacing = Text(node["spacing"], at + ".spacing");
    if (spacing != "linear" && spacing != "log")
      throw Error(at + ".spacing = " + spacing + ": must be linear or log");
    a.log = spacing == "log";
    if (a.log && !(from > 0.0)) throw Error(at + ": log spacing needs from > 0");
    a.range = true;
    a.from = from / divisor;
    a.to = to / divisor;
    if (node["count"]) {
      const int count = Integer(node["count"], at + ".count");
      if (count < 1) throw Error(at + ".count = " + std::to_string(count) + ": must be >= 1");
      if (static_cast<size_t>(count) > kMaxPoints)
        throw Error(at + ".count = " + std::to_string(count) + ": at most " +
                    std::to_string(kMaxPoints));
      for (int i = 0; i < count; ++i) {
        const double w = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
        const double v = a.log ? std::exp(std::log(from) + w * (std::log(to) - std::log(from)))
                               : from + w * (to - from);
        // The ends exactly as written.
        a.values.push_back((i == 0 ? from : i == count - 1 ? to : v) / divisor);
      }
    } else {
      if (a.log) throw Error(at + ": log spacing takes a count, not a step");
      const double step = Real(node["step"], at + ".step");
      if (!(step > 0.0)) throw Error(at + ".step = " + FormatReal(step) + ": must be > 0");
      const double n = std::floor((to - from) / step + 1e-9) + 1.0;
      if (n > static_cast<double>(kMaxPoints))
        throw Error(at + ".step = " + FormatReal(step) + ": gives " + FormatReal(n) +
                    " values, at most " + std::to_string(kMaxPoints));
      // Multiples of the step from `from`, so 250 + 10 k is exact where it can be.
      for (int i = 0; i < static_cast<int>(n); ++i) a.values.push_back((from + i * step) / divisor);
    }
  }
  if (a.integer)
    for (double v : a.values)
      if (v != std::round(v))
        throw Error(at + ": value " + FormatReal(v) + " is not whole (an integer key)");
  return a;
}

// Uniform in [0, 1) from 53 bits of the generator: the same numbers on every platform.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

}  // namespace

SweepSpec ParseSweep(const std::string& text, const std::string& source) {
  const YAML::Node root = study::Parse(text, source);
  if (!root.IsMap()) throw Error(source + ": a sweep file is a map with sections sweep and axes");
  RefuseUnknownKeys(root, {"sweep", "axes"}, source);
  SweepSpec s;
  s.source = source;
  s.text = text;
  s.name = fs::path(source).stem().string();
  const std::string dir = fs::path(source).parent_path().string();
  const YAML::Node sw = root["sweep"];
  if (!sw || !sw.IsMap())
    throw Error(Where(source, "no sweep: section (the base case, the model)"));
  RefuseUnknownKeys(sw, {"case", "aero_model", "sampler", "samples", "seed", "keep", "set"},
                    source + ": sweep");
  if (sw["case"]) s.base_case = study::CasePath(sw["case"], source + ": sweep.case", dir);
  if (sw["aero_model"]) s.aero_model = Text(sw["aero_model"], source + ": sweep.aero_model");
  if (sw["sampler"])
    s.sampler = Choice(sw["sampler"], source + ": sweep.sampler", SweepSamplerNames());
  if (sw["samples"]) s.samples = Integer(sw["samples"], source + ": sweep.samples");
  if (sw["seed"]) s.seed = Integer(sw["seed"], source + ": sweep.seed");
  if (sw["keep"]) s.keep = Choice(sw["keep"], source + ": sweep.keep", SweepKeepNames());
  std::set<std::string> set_keys;
  if (sw["set"]) {
    std::vector<std::string> keys;
    s.overrides = study::SetOverrides(sw["set"], source + ": sweep.set", &keys);
    for (const auto& key : keys) {
      if (key == "run.aero_model")
        throw Error(source + ": sweep.set: run.aero_model is sweep.aero_model");
      set_keys.insert(key);
    }
  }
  s.overrides.push_back("run.aero_model=" + s.aero_model);
  if (s.sampler == SweepSampler::kLatinHypercube && s.samples < 1)
    throw Error(source + ": sweep.samples = " + std::to_string(s.samples) +
                ": a Latin hypercube needs at least 1 sample");
  if (s.sampler == SweepSampler::kGrid && sw["samples"])
    throw Error(source + ": sweep.samples: only a latin_hypercube sampler takes samples");
  if (static_cast<size_t>(std::max(0, s.samples)) > kMaxPoints)
    throw Error(source + ": sweep.samples = " + std::to_string(s.samples) + ": at most " +
                std::to_string(kMaxPoints));

  const YAML::Node axes = root["axes"];
  if (!axes || !axes.IsSequence() || axes.size() == 0)
    throw Error(source + ": axes: a list of at least one axis (key with values or from/to)");
  CaseOptions defaults;
  KeySchema keys;
  BindKeys(keys, &defaults);
  double total = 1.0;
  for (size_t i = 0; i < axes.size(); ++i) {
    SweepAxis a = ParseAxis(axes[i], source + ": axes[" + std::to_string(i) + "]", keys);
    for (const auto& b : s.axes)
      if (b.key == a.key) throw Error(source + ": axes: " + a.key + " is an axis twice");
    if (set_keys.count(a.key))
      throw Error(source + ": axes: " + a.key + " is also in sweep.set (which value wins?)");
    if (a.key == "run.aero_model") throw Error(source + ": axes: run.aero_model is not numeric");
    total *= static_cast<double>(a.values.size());
    s.axes.push_back(std::move(a));
  }
  if (s.sampler == SweepSampler::kGrid && total > static_cast<double>(kMaxPoints))
    throw Error(source + ": the grid has " + FormatReal(total) + " points, at most " +
                std::to_string(kMaxPoints));
  return s;
}

SweepSpec LoadSweep(const std::string& path) {
  PANTO_CHECK(fs::is_regular_file(path), path, ": no such sweep file");
  return ParseSweep(ReadTextFile(path), path);
}

std::vector<SweepPoint> SweepPoints(const SweepSpec& spec) {
  std::vector<SweepPoint> points;
  const size_t d = spec.axes.size();
  if (spec.sampler == SweepSampler::kGrid) {
    size_t total = 1;
    for (const auto& a : spec.axes) total *= a.values.size();
    points.reserve(total);
    std::vector<size_t> at(d, 0);
    for (size_t n = 0; n < total; ++n) {
      SweepPoint p;
      p.index = n;
      for (size_t k = 0; k < d; ++k) p.values.push_back(spec.axes[k].values[at[k]]);
      points.push_back(std::move(p));
      // The last axis fastest.
      for (size_t k = d; k-- > 0;) {
        if (++at[k] < spec.axes[k].values.size()) break;
        at[k] = 0;
      }
    }
    return points;
  }
  // Latin hypercube: each axis cut into `samples` strata, one sample in each, the strata paired
  // at random between the axes. A range axis is sampled within its stratum (uniformly, or
  // log-uniformly for log spacing), a list axis picks the value its stratum falls on.
  const size_t n = static_cast<size_t>(spec.samples);
  std::mt19937_64 rng(static_cast<uint64_t>(spec.seed));
  std::vector<std::vector<double>> column(d);
  for (size_t k = 0; k < d; ++k) {
    const SweepAxis& a = spec.axes[k];
    std::vector<size_t> strata(n);
    for (size_t i = 0; i < n; ++i) strata[i] = i;
    for (size_t i = n; i-- > 1;) std::swap(strata[i], strata[rng() % (i + 1)]);
    for (size_t i = 0; i < n; ++i) {
      const double w = (static_cast<double>(strata[i]) + Uniform(rng)) / static_cast<double>(n);
      double v;
      if (a.range) {
        v = a.log ? std::exp(std::log(a.from) + w * (std::log(a.to) - std::log(a.from)))
                  : a.from + w * (a.to - a.from);
        if (a.integer) v = std::round(v);
      } else {
        v = a.values[std::min(a.values.size() - 1,
                              static_cast<size_t>(w * static_cast<double>(a.values.size())))];
      }
      column[k].push_back(v);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    SweepPoint p;
    p.index = i;
    for (size_t k = 0; k < d; ++k) p.values.push_back(column[k][i]);
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<std::string> PointOverrides(const SweepSpec& spec, const SweepPoint& point) {
  // (An integer key's whole values print as integers: "%.17g" of 3.0 is "3".)
  std::vector<std::string> o = spec.overrides;
  for (size_t k = 0; k < spec.axes.size(); ++k)
    o.push_back(spec.axes[k].key + "=" + FormatExact(point.values[k]));
  return o;
}

namespace {
std::string DescribePoint(const SweepSpec& spec, const SweepPoint& p) {
  std::string text = "point " + std::to_string(p.index) + " (";
  for (size_t k = 0; k < spec.axes.size(); ++k)
    text += (k ? ", " : "") + spec.axes[k].key + " = " + FormatReal(p.values[k]);
  return text + ")";
}
}  // namespace

void ValidateSweepPoints(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  // A value out of its key's range is named by its axis first (one load per distinct value),
  // then every point's whole case is checked for the rules between keys.
  for (size_t k = 0; k < spec.axes.size(); ++k) {
    for (double v : spec.axes[k].values) {
      std::vector<std::string> o = spec.overrides;
      o.push_back(spec.axes[k].key + "=" + FormatExact(v));
      try {
        LoadCase(spec.base_case, o);
      } catch (const Error& e) {
        const std::string what = e.what();
        if (what.find(spec.axes[k].key) != std::string::npos)
          throw Error(spec.source + ": axis " + spec.axes[k].key + " = " + FormatReal(v) + ": " +
                      what);
        throw Error(spec.source + ": the base case with " + spec.axes[k].key + " = " +
                    FormatReal(v) + ": " + what);
      }
    }
  }
  for (const auto& p : points) {
    try {
      LoadCase(spec.base_case, PointOverrides(spec, p));
    } catch (const Error& e) {
      throw Error(spec.source + ": " + DescribePoint(spec, p) + ": " + e.what());
    }
  }
}

// ---- one point

SweepRow RunSweepPoint(const SweepSpec& spec, const SweepPoint& point, const std::string& run_dir) {
  const auto start = std::chrono::steady_clock::now();
  SweepRow row;
  row.index = point.index;
  row.axis_values = point.values;
  row.results.assign(SweepResultColumns().size(), kNaN);
  try {
    const Case c = LoadCase(spec.base_case, PointOverrides(spec, point));
    const RunResult r = RunCase(c, run_dir);
    const RunSummary& s = r.summary;
    row.status = s.ok() ? "ok" : "failed";
    row.failure = s.outcome.failure;
    const auto statistics = RunStatistics(r);
    const auto& columns = SweepResultColumns();
    for (size_t k = 0; k < columns.size(); ++k) {
      const auto it = statistics.find(columns[k]);
      if (it != statistics.end()) row.results[k] = it->second;
    }
    row.warning_texts = s.warnings;
  } catch (const Error& e) {
    row.status = "error";
    row.failure = e.what();
  } catch (const std::exception& e) {
    row.status = "error";
    row.failure = std::string("unexpected: ") + e.what();
  }
  row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

// ---- rows as text

namespace {
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {
      out += ' ';
      continue;
    }
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

std::string NumberField(double v) { return std::isnan(v) ? "" : FormatExact(v); }
double ParseNumberField(const std::string& text) {
  if (text.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  PANTO_CHECK(end != text.c_str() && *end == '\0', "sweep row: ", text, ": not a number");
  return v;
}
}  // namespace

std::string FormatSweepRow(const SweepRow& row) {
  std::string line = std::to_string(row.index);
  for (double v : row.axis_values) line += "," + NumberField(v);
  line += "," + row.status;
  for (double v : row.results) line += "," + NumberField(v);
  line += "," + CsvField(row.failure);
  // Distinct warnings, joined: the summary counts them.
  std::string warnings;
  for (const auto& w : row.warning_texts) warnings += (warnings.empty() ? "" : " | ") + w;
  line += "," + CsvField(warnings);
  line += "," + FormatExact(row.wall_time_s);
  return line;
}

SweepRow ParseSweepRow(const std::string& line, size_t axes) {
  const std::vector<std::string> f = SplitCsvLine(line);
  const size_t results = SweepResultColumns().size();
  PANTO_CHECK(f.size() == 1 + axes + 1 + results + 3, "sweep row: ", f.size(), " fields where ",
              1 + axes + 1 + results + 3, " were expected");
  SweepRow row;
  row.index = static_cast<size_t>(std::stoull(f[0]));
  size_t at = 1;
  for (size_t k = 0; k < axes; ++k) row.axis_values.push_back(ParseNumberField(f[at++]));
  row.status = f[at++];
  for (size_t k = 0; k < results; ++k) row.results.push_back(ParseNumberField(f[at++]));
  row.failure = f[at++];
  const std::string warnings = f[at++];
  for (size_t b = 0; !warnings.empty() && b != std::string::npos;) {
    const size_t e = warnings.find(" | ", b);
    row.warning_texts.push_back(warnings.substr(b, e == std::string::npos ? e : e - b));
    b = e == std::string::npos ? e : e + 3;
  }
  row.wall_time_s = ParseNumberField(f[at++]);
  return row;
}

}  // namespace panto
