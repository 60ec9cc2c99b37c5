#include "panto/cases/rom_check.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>

#include <nlohmann/json.hpp>

#include "panto/cases/case.h"
#include "panto/cases/run.h"
#include "panto/cases/summary_json.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/plot.h"
#include "panto/core/snapshots.h"
#include "panto/core/spectrum.h"
#include "panto/core/statistics.h"
#include "panto/rom/surrogate.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

// The quantities compared, each with its tolerance (docs/rom.md). An absolute floor makes a
// mean lift near zero comparable: 5 % or 10 N, whichever is larger.
struct Quantity {
  const char* signal;  // summary.json's signal
  const char* stat;    // max, min, mean, std
  double relative;     // tolerance, fraction
  double floor;        // absolute tolerance, in the signal's unit (0: none)
};
constexpr Quantity kQuantities[] = {
    {"contact_force", "mean", 0.03, 0},       {"contact_force", "std", 0.10, 0},
    {"contact_force", "max", 0.10, 0},        {"contact_force", "min", 0.10, 0},
    {"lift_strip_support", "mean", 0.05, 10}, {"lift_strip_support", "std", 0.15, 0},
    {"lift_bracket", "mean", 0.05, 10},       {"lift_bracket", "std", 0.15, 0},
    {"strip_displacement", "std", 0.10, 0},
};

// The dominant frequencies compared (3 %): a lift's peak above 50 Hz (its shedding), the contact
// force's anywhere (the span's passing and the pantograph's modes).
struct Peak {
  const char* column;
  double f_min_hz;
};
constexpr Peak kPeaks[] = {
    {"lift_strip_support_n", 50.0}, {"lift_bracket_n", 50.0}, {"contact_force_n", 0.5}};
constexpr double kFrequencyTolerance = 0.03;

double Stat(const Statistics& s, const std::string& stat) {
  if (stat == "max") return s.max;
  if (stat == "min") return s.min;
  if (stat == "mean") return s.mean;
  return s.std;
}

// The highest peak of a column above f_min over the statistics stretch (Welch, segments of a
// third of the stretch, half overlap).
double PeakHz(const std::vector<double>& x, size_t first, double dt, double f_min) {
  const std::span<const double> tail = std::span<const double>(x).subspan(first);
  if (tail.size() < 16) return 0;
  WelchOptions w;
  w.segment_s = static_cast<double>(tail.size()) * dt / 3.0;
  const std::vector<double> f = DominantFrequencies(WelchPsd(tail, dt, w), f_min, 1);
  return f.empty() ? 0.0 : f.front();
}

size_t FirstSample(const std::vector<double>& position, double from_m) {
  size_t i = 0;
  while (i + 1 < position.size() && position[i] < from_m - 1e-9) ++i;
  return i;
}

// The case of a run directory, with the surrogate in place of its aerodynamic model.
// `seed` > 0 sets the surrogate's slow-band seed (aero.rom_seed).
Case RomCaseOf(const std::string& dir, const nlohmann::json& summary, const std::string& model,
               unsigned seed = 0) {
  std::vector<std::string> overrides = summary.value("overrides", std::vector<std::string>{});
  overrides.push_back("run.aero_model=rom");
  overrides.push_back("aero.rom_file=" + fs::absolute(model).string());
  if (seed > 0) overrides.push_back("aero.rom_seed=" + std::to_string(seed));
  overrides.push_back("output.figures=false");
  const std::string source = summary.value("source", "");
  std::error_code ec;
  if (!source.empty() && fs::is_regular_file(source, ec)) return LoadCase(source, overrides);
  if (source.find("(built in)") != std::string::npos) return LoadCase("", overrides);
  // The case as the run read it (a moved run directory).
  return LoadCase((fs::path(dir) / "case.yaml").string(), overrides);
}

// `rom` holds the surrogate's value for each seed: the row's value is their mean, their
// standard deviation its spread.
void AddRow(RomCheckSummary* s, const std::string& run, std::string quantity, std::string unit,
            double full, const std::vector<double>& rom, double relative, double floor) {
  RomCheckRow r;
  r.run = run;
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.full_order = full;
  const Statistics seeds = ComputeStatistics(rom);
  const auto n = static_cast<double>(rom.size());
  r.rom = seeds.mean;
  r.rom_std = rom.size() > 1 ? seeds.std * std::sqrt(n / (n - 1.0)) : 0.0;  // sample std
  r.seeds = static_cast<int>(rom.size());
  const double diff = std::abs(r.rom - full);
  // Relative unless the absolute floor is the larger tolerance.
  if (floor > relative * std::abs(full)) {
    r.relative = false;
    r.error = diff;
    r.tolerance = floor;
  } else {
    r.error = std::abs(full) > 0 ? diff / std::abs(full) : diff;
    r.tolerance = relative;
  }
  r.pass = r.error <= r.tolerance;
  s->rows.push_back(r);
}

void Overlay(const std::string& out_dir, const std::string& name, const std::string& full_dir,
             const std::string& rom_dir, std::vector<std::string>* warnings) {
  const std::string full_ts = fs::absolute(fs::path(full_dir) / "timeseries.csv").string();
  const std::string rom_ts = fs::absolute(fs::path(rom_dir) / "timeseries.csv").string();
  const std::string full_psd = fs::absolute(fs::path(full_dir) / "psd.csv").string();
  const std::string rom_psd = fs::absolute(fs::path(rom_dir) / "psd.csv").string();
  auto along = [&](const char* title, const char* label, const char* column) {
    return PlotPanel{std::string(title) + " (" + name + ")",
                     "position along the line (m)",
                     label,
                     false,
                     false,
                     {{full_ts, "position_m", column, "full order"},
                      {rom_ts, "position_m", column, "surrogate"}}};
  };
  auto psd = [&](const char* title, const char* label, const char* column) {
    return PlotPanel{title,
                     "frequency (Hz)",
                     label,
                     true,
                     true,
                     {{full_psd, "frequency_hz", column, "full order"},
                      {rom_psd, "frequency_hz", column, "surrogate"}}};
  };
  std::vector<PlotPanel> panels = {
      along("contact force", "F_n (N)", "contact_force_n"),
      along("lift on strip+support", "lift (N)", "lift_strip_support_n"),
      along("lift on bracket", "lift (N)", "lift_bracket_n")};
  if (fs::exists(full_psd) && fs::exists(rom_psd)) {
    panels.push_back(psd("PSD of the contact force", "N^2/Hz", "contact_force_n2_per_hz"));
    panels.push_back(psd("PSD of the panhead's lift", "N^2/Hz", "lift_panhead_n2_per_hz"));
  }
  const std::string problem =
      PlotPng((fs::path(out_dir) / (name + "_overlay.png")).string(), panels);
  if (!problem.empty())
    warnings->push_back("figure " + name + "_overlay.png not written: " + problem);
}

// A forced-motion run (`panto excite`): the surrogate driven by the same recorded air and
// motion, its lifts' statistics after the ramp against the flow's, for each of `seeds` seeds of
// its slow band.
void CheckExcitation(const std::string& dir, const nlohmann::json& full, const std::string& name,
                     const rom::Surrogate& surrogate, int seeds, RomCheckSummary* s) {
  const SnapshotSet set = ReadSnapshots((fs::path(dir) / "snapshots.h5").string());
  std::vector<std::array<std::vector<double>, rom::kSurrogateBodies>> lifts;
  for (int seed = 0; seed < seeds; ++seed) {
    rom::Surrogate seeded = surrogate;
    seeded.slow_seed += static_cast<unsigned>(seed);
    lifts.push_back(rom::PredictLifts(seeded, set));
  }
  const double ramp_s = full["excitation"].value("ramp_s", 0.02);
  size_t first = 0;
  while (first + 1 < set.size() && set.time_s[first] < ramp_s) ++first;
  const char* names[2] = {"lift_strip_support", "lift_bracket"};
  const double dt = (set.time_s.back() - set.time_s.front()) / static_cast<double>(set.size() - 1);
  for (int b = 0; b < 2; ++b) {
    std::vector<double> means, stds, peaks;
    for (const auto& run : lifts) {
      const Statistics r = ComputeStatistics(std::span<const double>(run[b]).subspan(first));
      means.push_back(r.mean);
      stds.push_back(r.std);
      peaks.push_back(PeakHz(run[b], first, dt, 50.0));
    }
    const std::string column = std::string(names[b]) + "_n";  // the excite summary's name
    PANTO_CHECK(full.contains("signals") && full["signals"].contains(column) &&
                    full["signals"][column].contains("mean"),
                "rom check: ", dir, "/summary.json: no signals.", column, ".mean");
    const nlohmann::json& f = full["signals"][column];
    AddRow(s, name, std::string(names[b]) + ".mean", "N", f["mean"].get<double>(), means, 0.05,
           10.0);
    AddRow(s, name, std::string(names[b]) + ".std", "N", f["std"].get<double>(), stds, 0.15, 0);
    AddRow(s, name, "peak_frequency." + column, "Hz",
           PeakHz(set.outputs.at(column), first, dt, 50.0), peaks, kFrequencyTolerance, 0);
  }
}

}  // namespace

bool RomCheckSummary::all_pass() const {
  for (const RomCheckRow& r : rows)
    if (!r.pass) return false;
  return !rows.empty();
}

RomCheckSummary CheckSurrogate(const std::string& model, const std::vector<std::string>& dirs,
                               const std::string& out_dir, double from_m, int seeds) {
  PANTO_CHECK(!dirs.empty(), "rom check: no run directories given");
  PANTO_CHECK(seeds >= 1, "rom check: --seeds = ", seeds, ": must be >= 1");
  PANTO_CHECK(std::isfinite(from_m), "rom check: --from-m must be a finite number");
  RomCheckSummary s;
  s.model = model;
  if (from_m >= 0) s.from_m = from_m;
  // Everything read and refused before anything is run.
  std::vector<nlohmann::json> summaries;
  std::vector<Case> cases;
  for (const std::string& dir : dirs) {
    summaries.push_back(ReadFinishedRunSummary(dir, "rom check"));
    if (summaries.back().contains("excitation")) {
      PANTO_CHECK(from_m < 0, "rom check: --from-m applies to panto run directories; ", dir,
                  " is a panto excite run");
      PANTO_CHECK(fs::exists(fs::path(dir) / "snapshots.h5"), "rom check: ", dir,
                  ": a panto excite run without its snapshots.h5");
      cases.emplace_back();
      continue;
    }
    PANTO_CHECK(fs::exists(fs::path(dir) / "timeseries.csv"), "rom check: ", dir,
                ": no timeseries.csv (give run directories of panto run or panto excite)");
    cases.push_back(RomCaseOf(dir, summaries.back(), model));
    if (from_m >= 0) {
      const RunOptions& run = cases.back().options.run;
      const double end_m = run.start_position_m + run.distance_m;
      PANTO_CHECK(from_m < end_m - run.speed_mps * run.output_dt_s, "rom check: --from-m ",
                  FormatReal(from_m), " leaves fewer than two samples of ", dir, " (it ends at ",
                  FormatReal(end_m), " m)");
      PANTO_CHECK(cases.back().options.output.contact_force_filter_hz == 0, "rom check: ", dir,
                  ": --from-m recomputes the statistics from timeseries.csv, which holds the "
                  "contact force unfiltered; the run filtered it (output.contact_force_filter_hz)");
    }
  }
  const rom::Surrogate surrogate = rom::ReadSurrogate(model);
  OpenRunDirectory(out_dir);
  for (size_t k = 0; k < dirs.size(); ++k) {
    const std::string& dir = dirs[k];
    const nlohmann::json& full = summaries[k];
    const std::string name = full.value("case", fs::path(dir).filename().string());
    s.runs.push_back(dir);
    if (full.contains("excitation")) {
      CheckExcitation(dir, full, name, surrogate, seeds, &s);
      continue;
    }
    const std::string rom_dir = (fs::path(out_dir) / name).string();
    const std::string ts = (fs::path(dir) / "timeseries.csv").string();
    const Table table = ReadCsv(ts);
    const double stats_from_m = s.from_m ? *s.from_m : full.value("statistics_from_m", 0.0);
    const std::vector<double>& position = table.Column("position_m", ts);
    const size_t first_full = FirstSample(position, stats_from_m);
    const double dt = cases[k].options.run.output_dt_s;
    // Per quantity (kQuantities, then kPeaks): the full order's value and each seed's.
    std::vector<double> full_values;
    std::vector<std::vector<double>> rom_values(std::size(kQuantities) + std::size(kPeaks));
    std::vector<std::string> units;
    for (int seed = 0; seed < seeds; ++seed) {
      // The first run with the file's seed, the others with the next seeds on.
      const Case c = seed == 0 ? cases[k]
                               : RomCaseOf(dir, full, model,
                                           surrogate.slow_seed + static_cast<unsigned>(seed));
      const std::string seed_dir = rom_dir + (seed == 0 ? "" : "_seed" + std::to_string(seed));
      const RunResult rom = RunCase(c, seed_dir);
      PANTO_CHECK(rom.summary.ok(), "rom check: the surrogate's run of ", name,
                  " failed: ", rom.summary.outcome.failure);
      if (seed == 0)
        for (const std::string& w : rom.summary.warnings) s.warnings.push_back(name + ": " + w);
      const size_t first_rom = FirstSample(rom.series.position_m, stats_from_m);
      // --from-m was checked against the case before anything ran; a timeseries.csv shorter
      // than its case says is not that run's.
      PANTO_CHECK(position.size() - first_full >= 2 && rom.series.size() - first_rom >= 2,
                  "rom check: ", ts, ": fewer than two samples from ", FormatReal(stats_from_m),
                  " m on");
      size_t at = 0;
      for (const Quantity& q : kQuantities) {
        const SignalSummary* r = rom.summary.Signal(q.signal);
        const nlohmann::json& f = full["signals"][q.signal];
        PANTO_CHECK(r && f.contains(q.stat), "rom check: ", dir, "/summary.json: no ", q.signal,
                    ".", q.stat);
        double full_value = f[q.stat].get<double>(), rom_value = Stat(r->stats, q.stat);
        if (s.from_m) {
          // Both from the series, over the same stretch of the line.
          const std::string column = std::string(q.signal) + (r->unit == "m" ? "_m" : "_n");
          const std::vector<double>& full_column = table.Column(column, ts);
          const std::vector<double>* rom_column = nullptr;
          for (const auto& col : rom.series.Columns())
            if (column == col.name) rom_column = col.values;
          PANTO_ASSERT(rom_column);
          full_value = Stat(ComputeStatistics(std::span(full_column).subspan(first_full)), q.stat);
          rom_value = Stat(ComputeStatistics(std::span(*rom_column).subspan(first_rom)), q.stat);
        }
        if (seed == 0) {
          full_values.push_back(full_value);
          units.push_back(r->unit);
        }
        rom_values[at++].push_back(rom_value);
      }
      PassageSeries series = rom.series;
      for (const Peak& p : kPeaks) {
        std::vector<double>* rom_column = nullptr;
        for (const auto& col : series.Columns())
          if (p.column == std::string(col.name)) rom_column = col.values;
        PANTO_ASSERT(rom_column);
        if (seed == 0) {
          full_values.push_back(PeakHz(table.Column(p.column, ts), first_full, dt, p.f_min_hz));
          units.push_back("Hz");
        }
        rom_values[at++].push_back(PeakHz(*rom_column, first_rom, dt, p.f_min_hz));
      }
    }
    size_t at = 0;
    for (const Quantity& q : kQuantities) {
      AddRow(&s, name, std::string(q.signal) + "." + q.stat, units[at], full_values[at],
             rom_values[at], q.relative, q.floor);
      ++at;
    }
    for (const Peak& p : kPeaks) {
      AddRow(&s, name, std::string("peak_frequency.") + p.column, "Hz", full_values[at],
             rom_values[at], kFrequencyTolerance, 0);
      ++at;
    }
    Overlay(out_dir, name, dir, rom_dir, &s.warnings);
  }
  WriteTextFileAtomic((fs::path(out_dir) / "rom_check.md").string(), RomCheckMarkdown(s));
  WriteJsonAtomic((fs::path(out_dir) / "rom_check.json").string(), ToJson(s));
  return s;
}

std::string RomCheckMarkdown(const RomCheckSummary& s) {
  std::string md = "# The surrogate against the full order\n\nSurrogate: `" + s.model +
                   "`. Each run's case rerun with `run.aero_model: rom` (`panto rom check`); " +
                   "errors relative to the full order's value unless marked N (absolute).\n";
  if (s.from_m)
    md += "Statistics of both from x = " + FormatReal(*s.from_m) +
          " m on (`--from-m`), not from each run's own statistics stretch.\n";
  int seeds = 1;
  for (const RomCheckRow& r : s.rows) seeds = std::max(seeds, r.seeds);
  const bool spread = seeds > 1;
  if (spread)
    md += "The surrogate's value is the mean over " + std::to_string(seeds) +
          " seeds of its slow band (`--seeds`), +- their standard deviation.\n";
  std::string run;
  char line[512];
  for (const RomCheckRow& r : s.rows) {
    if (r.run != run) {
      run = r.run;
      md += "\n## " + run +
            "\n\n| quantity | full order | surrogate | error | tolerance | pass |\n"
            "|---|---|---|---|---|---|\n";
    }
    char value[64];
    if (spread)
      std::snprintf(value, sizeof value, "%.5g +- %.3g", r.rom, r.rom_std);
    else
      std::snprintf(value, sizeof value, "%.5g", r.rom);
    if (r.relative)
      std::snprintf(line, sizeof line, "| %s (%s) | %.5g | %s | %.1f %% | %.0f %% | %s |\n",
                    r.quantity.c_str(), r.unit.c_str(), r.full_order, value, 100 * r.error,
                    100 * r.tolerance, r.pass ? "yes" : "**no**");
    else
      std::snprintf(line, sizeof line, "| %s (%s) | %.5g | %s | %.1f N | %.0f N | %s |\n",
                    r.quantity.c_str(), r.unit.c_str(), r.full_order, value, r.error, r.tolerance,
                    r.pass ? "yes" : "**no**");
    md += line;
  }
  for (const std::string& w : s.warnings) md += "\n- warning: " + w;
  md += "\n";
  return md;
}

}  // namespace panto
