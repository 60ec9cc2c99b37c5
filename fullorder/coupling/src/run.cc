#include "panto/coupling/run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <span>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/plot.h"
#include "panto/core/spectrum.h"
#include "panto/core/statistics.h"
#include "panto/coupling/coupled_run.h"
#include "panto/multibody/articulated_pantograph.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

VehicleRunOptions VehicleRunOptionsOf(const Case& c) {
  VehicleRunOptions v;
  v.speed_mps = c.options.run.speed_mps;
  v.start_position_m = c.options.run.start_position_m;
  v.duration_s = c.options.run.duration_s();
  v.sample_dt_s = c.options.carbody.sample_dt_s;
  v.lead_in_m = c.options.carbody.lead_in_m;
  v.integrator.rel_tol = c.options.carbody.rel_tol;  // BDF, as VehicleRunOptions sets it
  return v;
}

// The case's vehicle on its synthesised track, simulated over the lead-in and the run: what
// `carbody.model: vehicle` runs and what `panto track` reports.
struct CaseVehicle {
  VerticalVehicle vehicle;
  VehicleRunOptions options;
  TrackProfile track;
  RoofSeries roof;
  VehicleSummary summary;
};

CaseVehicle SimulateCaseVehicle(const Case& c) {
  const VerticalVehicle vehicle(c.options.carbody.vehicle);
  const VehicleRunOptions options = VehicleRunOptionsOf(c);
  double first, last;
  TrackStretch(vehicle, options, &first, &last);
  CaseVehicle v{vehicle, options, TrackProfile(c.options.carbody.track, first, last), {}, {}};
  v.summary = SimulateVehicle(v.vehicle, v.track, v.options, &v.roof);
  return v;
}

// Local maxima of a spectrum above `f_min`, strongest first.
std::vector<double> DominantFrequencies(const Spectrum& s, double f_min, size_t count) {
  std::vector<std::pair<double, double>> peaks;
  for (size_t k = 1; k + 1 < s.density.size(); ++k)
    if (s.frequency_hz[k] >= f_min && s.density[k] > s.density[k - 1] &&
        s.density[k] >= s.density[k + 1])
      peaks.emplace_back(s.density[k], s.frequency_hz[k]);
  std::sort(peaks.rbegin(), peaks.rend());
  std::vector<double> f;
  for (size_t i = 0; i < std::min(count, peaks.size()); ++i) f.push_back(peaks[i].second);
  return f;
}

double Rms(std::span<const double> v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

nlohmann::json StatisticsJson(const Statistics& s) {
  return {{"max", s.max}, {"min", s.min}, {"mean", s.mean}, {"std", s.std}};
}

// A signal of the summary: its name, unit and samples.
struct Signal {
  const char* name;
  const char* unit;
  const std::vector<double>* values;
};

std::vector<Signal> SummarySignals(const PassageSeries& s) {
  return {{"contact_force", "N", &s.contact_force_n},
          {"strip_displacement", "m", &s.strip_displacement_m},
          {"strip_acceleration", "m/s^2", &s.strip_acceleration_mps2},
          {"lift_strip_support", "N", &s.lift_n[static_cast<int>(AeroBody::kStripSupport)]},
          {"lift_bracket", "N", &s.lift_n[static_cast<int>(AeroBody::kBracket)]},
          {"lift_panhead", "N", &s.lift_panhead_n}};
}

Table TimeSeriesTable(const PassageSeries& s) {
  Table t;
  t.Add("time_s", s.time_s);
  t.Add("position_m", s.position_m);
  t.Add("contact_force_n", s.contact_force_n);
  t.Add("in_contact", s.in_contact);
  t.Add("strip_displacement_m", s.strip_displacement_m);
  t.Add("strip_velocity_mps", s.strip_velocity_mps);
  t.Add("strip_acceleration_mps2", s.strip_acceleration_mps2);
  t.Add("lift_strip_support_n", s.lift_n[static_cast<int>(AeroBody::kStripSupport)]);
  t.Add("lift_bracket_n", s.lift_n[static_cast<int>(AeroBody::kBracket)]);
  t.Add("lift_arms_n", s.lift_n[static_cast<int>(AeroBody::kArms)]);
  t.Add("lift_panhead_n", s.lift_panhead_n);
  t.Add("u_rel_mps", s.u_rel_mps);
  t.Add("p_pa", s.p_pa);
  t.Add("rho_kgm3", s.rho_kgm3);
  t.Add("roof_displacement_m", s.roof_displacement_m);
  t.Add("roof_velocity_mps", s.roof_velocity_mps);
  return t;
}

std::span<const double> Tail(const std::vector<double>& v, size_t first) {
  return std::span<const double>(v).subspan(first);
}

void WriteFigures(const std::string& dir, const Case& c, std::vector<std::string>* warnings) {
  const std::string ts = "timeseries.csv", psd = "psd.csv", phase = "phase.csv";
  const std::string where = c.name + ", " + FormatReal(c.options.run.speed_mps * 3.6) + " km/h";
  auto line = [&](const char* title, const char* y_label, const char* column) {
    return PlotPanel{std::string(title) + " (" + where + ")",
                     "position along the line (m)",
                     y_label,
                     false,
                     false,
                     {{ts, "position_m", column, title}}};
  };
  struct Figure {
    const char* file;
    std::vector<PlotPanel> panels;
  };
  std::vector<Figure> figures = {
      {"contact_force.png", {line("contact force", "F_n (N)", "contact_force_n")}},
      {"strip_displacement.png", {line("strip displacement", "u_s (m)", "strip_displacement_m")}},
      {"strip_acceleration.png",
       {line("strip acceleration", "a_s (m/s^2)", "strip_acceleration_mps2")}},
      {"psd.png",
       {PlotPanel{"PSD of the contact force",
                  "frequency (Hz)",
                  "N^2/Hz",
                  true,
                  true,
                  {{psd, "frequency_hz", "contact_force_n2_per_hz", "contact force"}}},
        PlotPanel{"PSD of the strip displacement",
                  "frequency (Hz)",
                  "m^2/Hz",
                  true,
                  true,
                  {{psd, "frequency_hz", "strip_displacement_m2_per_hz", "strip displacement"}}},
        PlotPanel{
            "PSD of the strip acceleration",
            "frequency (Hz)",
            "(m/s^2)^2/Hz",
            true,
            true,
            {{psd, "frequency_hz", "strip_acceleration_m2_per_s4_per_hz", "strip acceleration"}}}}},
      {"phase.png",
       {PlotPanel{"phase diagram of the contact strip (" + where + ")",
                  "u_s (m)",
                  "du_s/dt (m/s)",
                  false,
                  false,
                  {{phase, "strip_displacement_m", "strip_velocity_mps", "strip"}}}}},
  };
  if (c.options.run.aero_model != AeroModelKind::kNone) {
    figures.push_back({"aero_lift.png",
                       {PlotPanel{"aerodynamic lift (" + where + ")",
                                  "position along the line (m)",
                                  "lift (N)",
                                  false,
                                  false,
                                  {{ts, "position_m", "lift_strip_support_n", "strip + support"},
                                   {ts, "position_m", "lift_bracket_n", "bracket"},
                                   {ts, "position_m", "lift_panhead_n", "panhead"}}}}});
  }
  for (const auto& f : figures) {
    const std::string problem = PlotPng((fs::path(dir) / f.file).string(), f.panels);
    if (!problem.empty()) {
      warnings->push_back("figure " + std::string(f.file) + " not written: " + problem);
      if (problem.find("not found") != std::string::npos) return;  // same reason for all
    }
  }
}

}  // namespace

std::unique_ptr<Pantograph> MakePantograph(const PantographOptions& o) {
  if (o.model == PantographModelKind::kArticulated)
    return std::make_unique<ArticulatedPantograph>(o.articulated, o.static_uplift_n);
  return std::make_unique<LumpedPantograph>(o);
}

std::string EquivalentLumpedYaml(const PantographOptions& e, const std::string& case_name) {
  auto list = [](const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatReal(v[i]);
    return s + "]";
  };
  return "# The lumped chain equivalent to the articulated pantograph of case " + case_name +
         ",\n# linearised at its working height (strips on the head springs, the frame on an\n"
         "# equivalent spring to the roof). Use it as a parameter set:\n"
         "#   pantograph: {include: ./equivalent_lumped.yaml}\n"
         "model: lumped\nmasses_kg: " +
         list(e.masses_kg) + "\nstiffnesses_n_per_m: " + list(e.stiffnesses_n_per_m) +
         "\ndampings_ns_per_m: " + list(e.dampings_ns_per_m) +
         "\nstatic_uplift_n: " + FormatReal(e.static_uplift_n) +
         "\nuplift_body: 1\n"
         "strip_support_body: 0\nbracket_body: 1\narms_body: 1\n";
}

RoofSource MakeRoofSource(const Case& c) {
  const CaseOptions& o = c.options;
  const double t_end = o.run.duration_s();
  const double x_begin = o.run.start_position_m, x_end = x_begin + o.run.distance_m;
  RoofSource source;
  source.info["model"] = NameOf(BaseModelNames(), o.carbody.model);
  switch (o.carbody.model) {
    case BaseModelKind::kNone:
      source.base = std::make_unique<FixedBase>();
      break;
    case BaseModelKind::kFile:
      source.base = ReadBaseExcitation(o.carbody.file, o.run.speed_mps, 0.0, t_end, x_begin, x_end);
      source.info["file"] = o.carbody.file;
      break;
    case BaseModelKind::kVehicle: {
      CaseVehicle run = SimulateCaseVehicle(c);
      const TrackProfile& track = run.track;
      const VehicleSummary& vs = run.summary;
      PANTO_CHECK(vs.ok, "carbody.model = vehicle: the vehicle model failed: ", vs.message);
      source.roof = std::move(run.roof);
      source.base =
          std::make_unique<SampledBase>("vehicle", false, o.run.speed_mps, source.roof.time_s,
                                        source.roof.z_m, source.roof.w_mps, "vehicle roof motion");
      source.info["spectrum"] = track.spectrum().name();
      source.info["seed"] = o.carbody.track.seed;
      source.info["irregularity_sigma_target_m"] = std::sqrt(track.target_variance());
      source.info["roof_acceleration_rms_mps2"] = Rms(source.roof.a_mps2);
      source.info["roof_displacement_rms_m"] = Rms(source.roof.z_m);
      source.info["vehicle_steps"] = vs.integrator.steps;
      source.info["vehicle_wall_time_s"] = vs.wall_time_s;
      break;
    }
  }
  return source;
}

TrackResult RunTrack(const Case& c, const std::string& out_dir) {
  const CaseOptions& o = c.options;
  PANTO_CHECK(o.carbody.model == BaseModelKind::kVehicle, c.source,
              ": panto track needs carbody.model = vehicle (it is ",
              NameOf(BaseModelNames(), o.carbody.model), ")");
  CaseVehicle run = SimulateCaseVehicle(c);  // bad input is refused before anything is written
  if (!out_dir.empty()) OpenRunDirectory(out_dir);
  const VerticalVehicle& vehicle = run.vehicle;
  const VehicleRunOptions& vo = run.options;
  const TrackProfile& track = run.track;
  const VehicleSummary& vs = run.summary;
  TrackResult result;
  result.roof = std::move(run.roof);
  const RoofSeries& r = result.roof;

  // The irregularity over the run's own stretch (the pantograph's positions), its sigma and
  // its spatial PSD against the target spectrum.
  const double x_begin = o.run.start_position_m, x_end = x_begin + o.run.distance_m;
  const double dx = o.carbody.track.grid_dx_m;
  std::vector<double> x_run, eta_run;
  for (double x = x_begin; x <= x_end + 1e-9; x += dx) {
    x_run.push_back(x);
    eta_run.push_back(track.Height(x));
  }
  const Statistics eta_stats = ComputeStatistics(eta_run);
  nlohmann::json& j = result.summary;
  j["case"] = c.name;
  j["source"] = c.source;
  j["status"] = vs.ok ? "success" : "failed";
  if (!vs.ok) j["failure"] = vs.message;
  j["speed_mps"] = o.run.speed_mps;
  j["distance_m"] = o.run.distance_m;
  const double f_lo = 1.0 / o.carbody.track.wavelength_max_m;
  const double f_hi = 1.0 / o.carbody.track.wavelength_min_m;
  j["irregularity"] = {{"spectrum", track.spectrum().name()},
                       {"seed", o.carbody.track.seed},
                       {"band_per_m", {f_lo, f_hi}},
                       {"sigma_m", eta_stats.std},
                       {"sigma_target_m", std::sqrt(track.target_variance())},
                       {"sigma_synthesised_m", std::sqrt(track.synthesised_variance())},
                       {"max_m", eta_stats.max},
                       {"min_m", eta_stats.min}};
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : vehicle.Modes())
    modes.push_back({{"name", m.name},
                     {"undamped_hz", m.undamped_hz},
                     {"damped_hz", m.damped_hz},
                     {"damping_ratio", m.damping_ratio}});
  j["vehicle_modes"] = modes;
  if (vs.ok) {
    WelchOptions wo;
    wo.segment_s = std::min(4.0, o.run.duration_s() / 2);
    const Spectrum sa = WelchPsd(r.a_mps2, vo.sample_dt_s, wo);
    double peak = 0.0;
    for (double a : r.a_mps2) peak = std::max(peak, std::fabs(a));
    j["roof"] = {{"acceleration_rms_mps2", Rms(r.a_mps2)},
                 {"acceleration_peak_mps2", peak},
                 {"displacement_rms_m", Rms(r.z_m)},
                 {"pitch_rms_rad", Rms(r.pitch_rad)},
                 {"dominant_frequencies_hz", DominantFrequencies(sa, 0.2, 3)},
                 {"pantograph_offset_m", o.carbody.vehicle.pantograph_offset_m}};
  }
  j["vehicle_integrator"] = {{"steps", vs.integrator.steps},
                             {"rhs_evaluations", vs.integrator.rhs_evaluations},
                             {"wall_time_s", vs.wall_time_s}};
  if (out_dir.empty()) return result;

  const fs::path dir(out_dir);
  WriteCsvAtomic((dir / "irregularity.csv").string(),
                 Table{{"position_m", "eta_m"}, {x_run, eta_run}});
  WelchOptions spatial;
  spatial.segment_s = std::min(x_end - x_begin, 2.0 * o.carbody.track.wavelength_max_m);
  const Spectrum se = WelchPsd(eta_run, dx, spatial);
  std::vector<double> f, measured, target;
  for (size_t k = 1; k < se.frequency_hz.size(); ++k) {
    if (se.frequency_hz[k] < f_lo || se.frequency_hz[k] > f_hi) continue;
    f.push_back(se.frequency_hz[k]);
    measured.push_back(se.density[k]);
    target.push_back(track.spectrum().Density(se.frequency_hz[k]));
  }
  if (o.carbody.track.spectrum != TrackSpectrumKind::kHarmonic)
    WriteCsvAtomic((dir / "irregularity_psd.csv").string(),
                   Table{{"frequency_per_m", "psd_m2_per_per_m", "target_m2_per_per_m"},
                         {f, measured, target}});
  WriteCsvAtomic(
      (dir / "carbody.csv").string(),
      Table{{"time_s", "position_m", "displacement_m", "velocity_mps", "acceleration_mps2",
             "pitch_rad", "body_bounce_m"},
            {r.time_s, r.position_m, r.z_m, r.w_mps, r.a_mps2, r.pitch_rad, r.body_bounce_m}});
  if (o.output.figures && vs.ok) {
    std::vector<std::pair<std::string, std::vector<PlotPanel>>> figures;
    if (o.carbody.track.spectrum != TrackSpectrumKind::kHarmonic)
      figures.push_back(
          {"irregularity_psd.png",
           {PlotPanel{
               "track irregularity PSD (" + track.spectrum().name() + ", seed " +
                   std::to_string(o.carbody.track.seed) + ")",
               "spatial frequency (1/m)",
               "m^2/(1/m)",
               true,
               true,
               {{"irregularity_psd.csv", "frequency_per_m", "psd_m2_per_per_m", "synthesised"},
                {"irregularity_psd.csv", "frequency_per_m", "target_m2_per_per_m", "target"}}}}});
    figures.push_back(
        {"roof_acceleration.png",
         {PlotPanel{"roof at the pantograph base (" + c.name + ")",
                    "position along the line (m)",
                    "acceleration (m/s^2)",
                    false,
                    false,
                    {{"carbody.csv", "position_m", "acceleration_mps2", "roof acceleration"}}},
          PlotPanel{"",
                    "position along the line (m)",
                    "displacement (m)",
                    false,
                    false,
                    {{"carbody.csv", "position_m", "displacement_m", "roof displacement"},
                     {"irregularity.csv", "position_m", "eta_m", "track under the pantograph"}}}}});
    for (const auto& [file, panels] : figures) {
      const std::string problem = PlotPng((dir / file).string(), panels);
      if (!problem.empty())
        result.warnings.push_back("figure " + file + " not written: " + problem);
    }
  }
  CloseRunDirectory(out_dir, c, &j, result.warnings);
  return result;
}

void CloseRunDirectory(const std::string& dir, const Case& c, nlohmann::json* summary,
                       const std::vector<std::string>& warnings) {
  (*summary)["warnings"] = warnings;
  WriteTextFileAtomic((fs::path(dir) / "case.yaml").string(), c.text);
  WriteJsonAtomic((fs::path(dir) / "summary.json").string(), *summary);
}

size_t FirstStatisticsSample(const Case& c, const PassageSeries& series) {
  const double x_first = c.options.run.start_position_m + c.options.run.stats_skip_m;
  size_t i = 0;
  while (i + 1 < series.size() && series.position_m[i] < x_first - 1e-9) ++i;
  return i;
}

nlohmann::json MakeSummary(const Case& c, const PassageSeries& series,
                           const PassageSummary& passage) {
  const RunOptions& run = c.options.run;
  nlohmann::json j;
  j["case"] = c.name;
  j["source"] = c.source;
  j["overrides"] = c.overrides;
  j["status"] = passage.ok() ? "success" : "failed";
  if (!passage.ok()) j["failure"] = passage.message;
  j["speed_mps"] = run.speed_mps;
  j["speed_kmh"] = run.speed_mps * 3.6;
  j["aero_model"] = NameOf(AeroModelNames(), run.aero_model);
  j["pantograph"] = NameOf(PantographModelNames(), c.options.pantograph.model);
  j["pantograph_bodies"] = c.options.pantograph.model == PantographModelKind::kLumped
                               ? c.options.pantograph.masses_kg.size()
                               : static_cast<size_t>(ArticulatedPantograph::kBodies);
  j["carbody"] = NameOf(BaseModelNames(), c.options.carbody.model);
  j["inflow"] = NameOf(InflowNames(), run.inflow);
  j["distance_m"] = run.distance_m;
  j["duration_s"] = run.duration_s();
  j["output_dt_s"] = run.output_dt_s;
  j["samples"] = series.size();
  const size_t first = FirstStatisticsSample(c, series);
  j["statistics_from_m"] = series.size() ? series.position_m[first] : 0.0;
  j["statistics_samples"] = series.size() - first;

  if (series.size() > first) {
    nlohmann::json signals;
    for (const Signal& s : SummarySignals(series)) {
      const auto values = Tail(*s.values, first);
      if (std::string(s.name) == "contact_force") {
        const auto cf = ComputeContactForceStatistics(values);
        nlohmann::json stats = StatisticsJson(cf.basic);
        stats["stat_max"] = cf.stat_max;
        stats["stat_min"] = cf.stat_min;
        stats["loss_percent"] = cf.loss_percent;
        // Off the wire (r <= 0), and on it but pulled (eq. 2's damper, F < 0): the two parts
        // of loss_percent, which counts every sample with F <= 0.
        const auto contact = Tail(series.in_contact, first);
        double off = 0, pulled = 0;
        for (size_t i = 0; i < contact.size(); ++i) {
          if (contact[i] == 0.0)
            ++off;
          else if (values[i] < 0.0)
            ++pulled;
        }
        stats["separation_percent"] = 100.0 * off / static_cast<double>(contact.size());
        stats["tension_percent"] = 100.0 * pulled / static_cast<double>(contact.size());
        stats["unit"] = s.unit;
        signals[s.name] = stats;
        const auto en = CheckEn50367(run.speed_mps, cf.basic);
        j["en50367"] = {{"speed_kmh", en.speed_kmh},
                        {"fm_limit", en.fm_limit_n},
                        {"sigma_limit", en.sigma_limit_n},
                        {"mean", cf.basic.mean},
                        {"std", cf.basic.std},
                        {"mean_ok", en.mean_ok},
                        {"sigma_ok", en.sigma_ok},
                        {"pass", en.pass}};
      } else {
        nlohmann::json stats = StatisticsJson(ComputeStatistics(values));
        stats["unit"] = s.unit;
        signals[s.name] = stats;
      }
    }
    j["signals"] = signals;
  }
  const auto& k = passage.integrator;
  // No flow solver is iterated with these aerodynamic models: the loads are evaluated inside
  // the integrator's right-hand side, so the coupling is monolithic with zero windows.
  j["coupling"] = {{"mode", "monolithic"},
                   {"windows", 0},
                   {"integrator_steps", k.steps},
                   {"rhs_evaluations", k.rhs_evaluations},
                   {"error_test_failures", k.error_test_failures},
                   {"restarts", k.reinitialisations},
                   {"kink_restarts", passage.kink_restarts},
                   {"contact_losses", passage.contact_losses},
                   {"contact_regains", passage.contact_regains},
                   {"damping_switches", passage.damping_switches},
                   {"initially_in_contact", passage.initially_in_contact},
                   {"initial_contact_force_n", passage.initial_contact_force_n}};
  j["wall_time_s"] = passage.wall_time_s;
  return j;
}

RunResult RunCase(const Case& c, const std::string& out_dir, bool progress, bool resume) {
  const CaseOptions& o = c.options;
  const double t_end = o.run.duration_s();
  const double x_begin = o.run.start_position_m, x_end = x_begin + o.run.distance_m;

  // Build every model first: bad input (a missing file) is refused before anything is written.
  PantographOptions pantograph_options = o.pantograph;
  // "No wind loads" means none: the articulated model's own strip theory on its bars too.
  if (o.run.aero_model == AeroModelKind::kNone) pantograph_options.articulated.bar_drag = false;
  const std::unique_ptr<Pantograph> pantograph = MakePantograph(pantograph_options);
  const Catenary catenary(o.catenary);
  const bool coupled = o.run.aero_model == AeroModelKind::kCfd;
  const NoAeroLoads no_loads;  // cfd: the flow gives the loads (coupled_run.h)
  const auto aero =
      coupled ? nullptr : MakeAeroLoadModel(o.run.aero_model, o.aero, 0.0, t_end, x_begin, x_end);
  RoofSource roof = MakeRoofSource(c);
  const InflowSource inflow = MakeInflowSource(c);

  if (coupled) CoupledFlowOptions(c, inflow.flow->InflowAt(0.0));  // bad flow case: refuse now
  const std::string checkpoint = (fs::path(out_dir) / "checkpoint.h5").string();
  if (!out_dir.empty()) {
    OpenRunDirectory(out_dir);
    // A fresh run must not leave an older run's checkpoint to be resumed.
    if (!resume) fs::remove(checkpoint);
  }

  RunResult result;
  PassageOptions po;
  po.speed_mps = o.run.speed_mps;
  po.start_position_m = x_begin;
  po.duration_s = t_end;
  po.output_dt_s = o.run.output_dt_s;
  po.integrator = o.run.integrator;
  po.progress = progress;
  const PassageModels models{pantograph.get(), &catenary, coupled ? &no_loads : aero.get(),
                             roof.base.get(), inflow.flow.get()};
  CoupledPassageResult coupled_result;
  if (coupled) {
    coupled_result = RunCoupledPassage(c, models, po, &result.series, out_dir, resume, progress);
    result.passage = coupled_result.passage;
  } else {
    result.passage = SimulatePassage(models, po, &result.series);
  }
  result.summary = MakeSummary(c, result.series, result.passage);
  if (coupled) {
    result.summary["coupling"] = coupled_result.coupling;
    if (!out_dir.empty()) {
      WriteSnapshots((fs::path(out_dir) / "snapshots.h5").string(), coupled_result.snapshots);
      // A finished run needs no checkpoint; a failed one keeps its last good one.
      if (result.passage.ok()) fs::remove(checkpoint);
    }
  }
  result.summary["carbody_info"] = roof.info;
  result.summary["inflow_info"] = inflow.info;
  std::string equivalent_yaml;
  if (const auto* linkage = dynamic_cast<const ArticulatedPantograph*>(pantograph.get())) {
    const auto lin = linkage->Linearise();
    result.summary["pantograph_info"] = {
        {"working_angle_deg", linkage->working_angle_rad() * 180.0 / std::numbers::pi},
        {"lifting_preload_nm", linkage->lifting_preload_nm()},
        {"linearised_frequencies_hz", lin.frequencies_hz},
        {"equivalent_masses_kg", lin.equivalent.masses_kg},
        {"equivalent_stiffnesses_n_per_m", lin.equivalent.stiffnesses_n_per_m},
        {"equivalent_dampings_ns_per_m", lin.equivalent.dampings_ns_per_m}};
    equivalent_yaml = EquivalentLumpedYaml(lin.equivalent, c.name);
  }
  if (out_dir.empty()) return result;

  const PassageSeries& s = result.series;
  const fs::path dir(out_dir);
  WriteCsvAtomic((dir / "timeseries.csv").string(), TimeSeriesTable(s));
  if (!equivalent_yaml.empty())
    WriteTextFileAtomic((dir / "equivalent_lumped.yaml").string(), equivalent_yaml);
  const size_t first = FirstStatisticsSample(c, s);
  if (result.passage.ok() && s.size() - first >= 2) {
    Table psd;
    psd.names = {"frequency_hz", "contact_force_n2_per_hz", "strip_displacement_m2_per_hz",
                 "strip_acceleration_m2_per_s4_per_hz", "lift_panhead_n2_per_hz"};
    const std::vector<const std::vector<double>*> sources = {
        &s.contact_force_n, &s.strip_displacement_m, &s.strip_acceleration_mps2, &s.lift_panhead_n};
    for (const auto* v : sources) {
      const Spectrum sp = WelchPsd(Tail(*v, first), o.run.output_dt_s, o.output.psd);
      if (psd.columns.empty()) {
        psd.columns.push_back(sp.frequency_hz);
        result.summary["psd"] = {{"window", NameOf(WindowNames(), o.output.psd.window)},
                                 {"segment_s", o.output.psd.segment_s},
                                 {"overlap", o.output.psd.overlap},
                                 {"resolution_hz", sp.resolution_hz},
                                 {"segments", sp.segments}};
      }
      psd.columns.push_back(sp.density);
    }
    WriteCsvAtomic((dir / "psd.csv").string(), psd);
    Table phase;
    phase.names = {"time_s", "position_m", "strip_displacement_m", "strip_velocity_mps"};
    for (const auto* v : {&s.time_s, &s.position_m, &s.strip_displacement_m, &s.strip_velocity_mps})
      phase.columns.emplace_back(v->begin() + static_cast<std::ptrdiff_t>(first), v->end());
    WriteCsvAtomic((dir / "phase.csv").string(), phase);
    if (o.output.figures) WriteFigures(out_dir, c, &result.warnings);
  }
  CloseRunDirectory(out_dir, c, &result.summary, result.warnings);
  return result;
}

}  // namespace panto
