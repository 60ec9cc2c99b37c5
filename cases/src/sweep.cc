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

// ---- reading the sweep file

std::string Where(const std::string& source, const std::string& what) {
  return source + ": " + what;
}

// The nearest of `choices` to `name` in spelling, as "; did you mean X?" (or "").
std::string DidYouMean(const std::string& name, const std::vector<std::string>& choices) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : choices) {
    const int d = EditDistance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (best.empty() || best_d > std::max<int>(3, static_cast<int>(name.size()) / 3)) return "";
  return "; did you mean " + best + "?";
}

void RefuseUnknownKeys(const YAML::Node& map, const std::vector<std::string>& allowed,
                       const std::string& where) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw Error(where + ": unknown key " + key + DidYouMean(key, allowed) + " (allowed: " + list +
                  ")");
    }
  }
}

double Real(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": must be a number");
  const std::string text = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0')
    throw Error(where + " = " + text + ": not a number");
  if (!std::isfinite(v)) throw Error(where + " = " + text + ": must be finite");
  return v;
}

int Integer(const YAML::Node& node, const std::string& where) {
  const double v = Real(node, where);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    throw Error(where + " = " + node.Scalar() + ": must be a whole number");
  return static_cast<int>(v);
}

std::string Text(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw Error(where + ": must be a single value");
  return node.Scalar();
}

template <class Enum>
Enum Choice(const YAML::Node& node, const std::string& where, const EnumNames<Enum>& names) {
  const std::string t = Text(node, where);
  std::string list;
  for (const auto& [v, name] : names) {
    if (name == t) return v;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw Error(where + " = " + t + ": must be one of " + list);
}

const KeyInfo* FindCaseKey(const std::vector<KeyInfo>& keys, const std::string& name) {
  for (const auto& k : keys)
    if (k.name == name) return &k;
  return nullptr;
}

SweepAxis ParseAxis(const YAML::Node& node, const std::string& where,
                    const std::vector<KeyInfo>& keys) {
  if (!node.IsMap()) throw Error(where + ": an axis is a map with key and values or from/to");
  RefuseUnknownKeys(node, {"key", "values", "from", "to", "count", "step", "spacing", "unit"},
                    where);
  if (!node["key"]) throw Error(where + ": no key (the case key this axis varies)");
  SweepAxis a;
  a.key = Text(node["key"], where + ".key");
  const std::string at = where + " (" + a.key + ")";
  const KeyInfo* info = FindCaseKey(keys, a.key);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& k : keys) names.push_back(k.name);
    throw Error(at + ": no such case key" + DidYouMean(a.key, names) + " (panto keys lists them)");
  }
  if (info->kind != KeyKind::kReal && info->kind != KeyKind::kInteger)
    throw Error(at + ": a " + ToString(info->kind) + " key; an axis varies a number");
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

// 17 significant digits: read back, the same double.
std::string FormatExact(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Uniform in [0, 1) from 53 bits of the generator: the same numbers on every platform.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

}  // namespace

SweepSpec ParseSweep(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ": not valid YAML: " + e.what());
  }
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
  if (sw["case"]) {
    const std::string c = Text(sw["case"], source + ": sweep.case");
    fs::path p(c);
    if (p.is_relative()) p = fs::path(dir.empty() ? "." : dir) / p;
    if (!fs::is_regular_file(p))
      throw Error(source + ": sweep.case = " + c + ": " + p.string() + " is not a file");
    s.base_case = p.lexically_normal().string();
  }
  if (sw["aero_model"]) s.aero_model = Text(sw["aero_model"], source + ": sweep.aero_model");
  if (sw["sampler"])
    s.sampler = Choice(sw["sampler"], source + ": sweep.sampler", SweepSamplerNames());
  if (sw["samples"]) s.samples = Integer(sw["samples"], source + ": sweep.samples");
  if (sw["seed"]) s.seed = Integer(sw["seed"], source + ": sweep.seed");
  if (sw["keep"]) s.keep = Choice(sw["keep"], source + ": sweep.keep", SweepKeepNames());
  std::set<std::string> set_keys;
  if (sw["set"]) {
    const YAML::Node set = sw["set"];
    if (!set.IsMap()) throw Error(source + ": sweep.set: a map of case keys and values");
    for (const auto& kv : set) {
      const std::string key = kv.first.as<std::string>();
      if (key == "run.aero_model")
        throw Error(source + ": sweep.set: run.aero_model is sweep.aero_model");
      if (!kv.second.IsScalar() && !kv.second.IsSequence())
        throw Error(source + ": sweep.set." + key + ": must be a value or a list");
      YAML::Emitter e;
      e << YAML::Flow << kv.second;
      s.overrides.push_back(key + "=" + e.c_str());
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
  const std::vector<KeyInfo> keys = CaseKeys();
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
  auto set = [&](const std::string& column, double v) {
    const auto& c = SweepResultColumns();
    row.results[static_cast<size_t>(std::find(c.begin(), c.end(), column) - c.begin())] = v;
  };
  try {
    const Case c = LoadCase(spec.base_case, PointOverrides(spec, point));
    const RunResult r = RunCase(c, run_dir);
    const RunSummary& s = r.summary;
    row.status = s.ok() ? "ok" : "failed";
    row.failure = s.outcome.failure;
    if (s.contact_force) {
      const auto& cf = s.contact_force->stats;
      set("contact_force_mean", cf.basic.mean);
      set("contact_force_std", cf.basic.std);
      set("contact_force_max", cf.basic.max);
      set("contact_force_min", cf.basic.min);
      set("contact_force_stat_max", cf.stat_max);
      set("contact_force_stat_min", cf.stat_min);
      set("loss_of_contact_percent", cf.loss_percent);
      if (s.en50367) {
        const auto& en = *s.en50367;
        set("en50367_fm_limit_n", en.fm_limit_n);
        set("en50367_sigma_limit_n", en.sigma_limit_n);
        set("en50367_margin_n",
            std::min(en.fm_limit_n - cf.basic.mean, en.sigma_limit_n - cf.basic.std));
        // A failed run has no verdict.
        set("en50367_pass", s.ok() ? (en.pass ? 1.0 : 0.0) : kNaN);
      }
    }
    for (const char* name : {"lift_strip_support", "lift_bracket", "lift_panhead"}) {
      if (const SignalSummary* sig = s.Signal(name)) {
        set(std::string(name) + "_mean", sig->stats.mean);
        set(std::string(name) + "_std", sig->stats.std);
      }
    }
    if (const SignalSummary* sig = s.Signal("strip_displacement")) {
      set("strip_displacement_std", sig->stats.std);
      set("strip_displacement_max", sig->stats.max);
    }
    if (s.inflow_info.tunnel) {
      const TunnelReport& t = *s.inflow_info.tunnel;
      double wave = kNaN;
      for (const auto& p : t.probes)
        wave = std::isnan(wave) ? p.nose_entry_wave_pa : std::max(wave, p.nose_entry_wave_pa);
      set("tunnel_nose_entry_wave_pa", wave);
      set("tunnel_largest_pressure_change_pa", t.largest_pressure_change_pa);
      set("tunnel_tsi_pass", t.tsi_pass ? 1.0 : 0.0);
    }
    if (!r.series.u_rel_mps.empty())
      set("u_rel_max_mps", *std::max_element(r.series.u_rel_mps.begin(), r.series.u_rel_mps.end()));
    set("warnings", static_cast<double>(s.warnings.size()));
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
