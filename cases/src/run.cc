#include "panto/cases/run.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>

#include "panto/aero/aero_load_model.h"
#include "panto/cases/models.h"
#include "panto/cases/summary_json.h"
#include "panto/cases/tunnel_run.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/plot.h"
#include "panto/core/spectrum.h"
#include "panto/core/statistics.h"
#include "panto/coupling/windowed_passage.h"
#include "panto/multibody/articulated_pantograph.h"
#include "panto/vehicle/track_irregularity.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

constexpr const char* kCheckpointFile = "checkpoint.h5";

std::span<const double> Tail(const std::vector<double>& v, size_t first) {
  return std::span<const double>(v).subspan(first);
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

// Off the wire (r <= 0), and on it but pulled (eq. 2's damper, F < 0): the two parts of
// loss_percent, which counts every sample with F <= 0.
ContactForceSummary ContactForce(std::span<const double> force, std::span<const double> contact) {
  ContactForceSummary cf;
  cf.stats = ComputeContactForceStatistics(force);
  double off = 0, pulled = 0;
  for (size_t i = 0; i < contact.size(); ++i) {
    if (contact[i] == 0.0)
      ++off;
    else if (force[i] < 0.0)
      ++pulled;
  }
  cf.separation_percent = 100.0 * off / static_cast<double>(contact.size());
  cf.tension_percent = 100.0 * pulled / static_cast<double>(contact.size());
  return cf;
}

Table TimeSeriesTable(const PassageSeries& s) {
  Table t;
  for (const auto& column : s.Columns()) t.Add(column.name, *column.values);
  return t;
}

void WriteFigures(const std::string& dir, const Case& c, const RunSummary& summary,
                  std::vector<std::string>* warnings) {
  const std::string ts = "timeseries.csv", psd = "psd.csv", phase = "phase.csv";
  const std::string where = c.name + ", " + FormatReal(c.options.run.speed_mps * 3.6) + " km/h";
  // The tunnel's portals on every plot against position, where the run passes them.
  std::vector<PlotLine> portals;
  if (c.options.run.inflow == InflowKind::kTunnel) {
    const double entrance = c.options.tunnel.entrance_position_m;
    portals = {{entrance, "entrance portal"},
               {entrance + c.options.tunnel.length_m, "exit portal"}};
  }
  auto line = [&](const char* title, const char* y_label, const char* column, double scale = 1.0) {
    PlotPanel p{std::string(title) + " (" + where + ")",
                "position along the line (m)",
                y_label,
                false,
                false,
                {{ts, "position_m", column, title, 1.0, scale}}};
    p.marks = portals;
    return p;
  };
  // The contact force with its mean, mean +- 3 sigma and EN 50367's limit of the mean.
  PlotPanel force = line("contact force", "F_n (N)", "contact_force_n");
  if (summary.contact_force) {
    const Statistics& st = summary.contact_force->stats.basic;
    force.levels = {{st.mean, "mean " + FormatReal(std::round(st.mean * 100) / 100) + " N"},
                    {st.mean + 3 * st.std, "mean + 3 sigma"},
                    {st.mean - 3 * st.std, "mean - 3 sigma"}};
    if (summary.en50367)
      force.levels.push_back({summary.en50367->fm_limit_n, "EN 50367 limit of the mean"});
    if (summary.contact_force_filter_hz > 0)
      force.title += ", statistics of the force filtered at " +
                     FormatReal(summary.contact_force_filter_hz) + " Hz";
  }
  // Spectra on a linear axis up to 50 Hz, where the catenary's and the pantograph's
  // frequencies are; the segment length sets the resolution.
  const WelchOptions& w = c.options.output.psd;
  const std::string welch = " (Welch, " + NameOf(WindowNames(), w.window) + " segments of " +
                            FormatReal(w.segment_s) + " s)";
  auto spectrum = [&](const char* title, const char* unit, const char* column, const char* label) {
    PlotPanel p{std::string(title) + welch,
                "frequency (Hz)",
                unit,
                false,
                true,
                {{psd, "frequency_hz", column, label}}};
    p.x_min = 0;
    p.x_max = std::min(50.0, 0.5 / c.options.run.output_dt_s);
    return p;
  };
  struct Figure {
    const char* file;
    std::vector<PlotPanel> panels;
  };
  std::vector<Figure> figures = {
      {"contact_force.png", {force}},
      {"strip_displacement.png",
       {line("strip displacement", "u_s (mm)", "strip_displacement_m", 1000.0)}},
      {"strip_acceleration.png",
       {line("strip acceleration", "a_s (m/s^2)", "strip_acceleration_mps2")}},
      {"psd.png",
       {spectrum("PSD of the contact force", "N^2/Hz", "contact_force_n2_per_hz", "contact force"),
        spectrum("PSD of the strip displacement", "m^2/Hz", "strip_displacement_m2_per_hz",
                 "strip displacement"),
        spectrum("PSD of the strip acceleration", "(m/s^2)^2/Hz",
                 "strip_acceleration_m2_per_s4_per_hz", "strip acceleration")}},
      {"phase.png",
       {PlotPanel{
           "phase diagram of the contact strip (" + where +
               ", from x = " + FormatReal(summary.phase_start_m.value_or(0.0)) + " m)",
           "u_s (mm)",
           "du_s/dt (mm/s)",
           false,
           false,
           {{phase, "strip_displacement_m", "strip_velocity_mps", "strip", 1000.0, 1000.0}}}}},
  };
  if (c.options.run.aero_model != "none") {
    PlotPanel lift{"aerodynamic lift (" + where + ")",
                   "position along the line (m)",
                   "lift (N)",
                   false,
                   false,
                   {{ts, "position_m", "lift_strip_support_n", "strip + support"},
                    {ts, "position_m", "lift_bracket_n", "bracket"},
                    {ts, "position_m", "lift_panhead_n", "panhead"}}};
    lift.marks = portals;
    figures.push_back({"aero_lift.png", {lift}});
  }
  for (const auto& f : figures) {
    const std::string problem = PlotPng((fs::path(dir) / f.file).string(), f.panels);
    if (!problem.empty()) {
      warnings->push_back("figure " + std::string(f.file) + " not written: " + problem);
      if (problem.find("not found") != std::string::npos) return;  // same reason for all
    }
  }
}

// Where the phase portrait starts on the line: past the statistics' leading stretch and
// output.phase_skip_m, whichever is longer.
double PhaseStart(const Case& c) {
  const RunOptions& r = c.options.run;
  return r.start_position_m + std::max(r.stats_skip_m, c.options.output.phase_skip_m);
}

// psd.csv over the statistics stretch and phase.csv past the start-up; the PSD's parameters go to
// the summary.
void WriteSpectraAndPhase(const std::string& out_dir, const Case& c, const PassageSeries& s,
                          RunSummary* summary) {
  const fs::path dir(out_dir);
  const size_t first = FirstStatisticsSample(c, s);
  const CaseOptions& o = c.options;
  Table psd;
  psd.names = {"frequency_hz", "contact_force_n2_per_hz", "strip_displacement_m2_per_hz",
               "strip_acceleration_m2_per_s4_per_hz", "lift_panhead_n2_per_hz"};
  const std::vector<const std::vector<double>*> sources = {
      &s.contact_force_n, &s.strip_displacement_m, &s.strip_acceleration_mps2, &s.lift_panhead_n};
  for (const auto* v : sources) {
    const Spectrum sp = WelchPsd(Tail(*v, first), o.run.output_dt_s, o.output.psd);
    if (psd.columns.empty()) {
      psd.columns.push_back(sp.frequency_hz);
      summary->psd = PsdInfo{NameOf(WindowNames(), o.output.psd.window), o.output.psd.segment_s,
                             o.output.psd.overlap, sp.resolution_hz, sp.segments};
    }
    psd.columns.push_back(sp.density);
  }
  WriteCsvAtomic((dir / "psd.csv").string(), psd);
  // The phase portrait leaves out the start-up transient even where the statistics keep it.
  size_t phase_first = first;
  while (phase_first + 1 < s.size() && s.position_m[phase_first] < PhaseStart(c) - 1e-9)
    ++phase_first;
  if (s.size() - phase_first < 2) phase_first = first;  // a run too short for it: all of it
  Table phase;
  phase.names = {"time_s", "position_m", "strip_displacement_m", "strip_velocity_mps"};
  for (const auto* v : {&s.time_s, &s.position_m, &s.strip_displacement_m, &s.strip_velocity_mps})
    phase.columns.emplace_back(v->begin() + static_cast<std::ptrdiff_t>(phase_first), v->end());
  summary->phase_start_m = s.position_m[phase_first];
  WriteCsvAtomic((dir / "phase.csv").string(), phase);
}

// The models of a run, built before anything is written (bad input is refused first). A roof
// or inflow model that fails numerically leaves `failure` set and the later models unbuilt.
struct RunModels {
  std::unique_ptr<Pantograph> pantograph;
  std::unique_ptr<Catenary> catenary;
  std::shared_ptr<const PassageInputs> inputs;
  AeroModels aero;
  std::string failure;
};

RunModels BuildRunModels(const Case& c, std::shared_ptr<const PassageInputs> inputs,
                         bool pressure_field) {
  const CaseOptions& o = c.options;
  RunModels m;
  PantographOptions pantograph_options = o.pantograph;
  // "No wind loads" means none: the articulated model's own strip theory on its bars too.
  if (o.run.aero_model == "none") pantograph_options.articulated.bar_drag = false;
  m.pantograph = MakePantograph(pantograph_options);
  m.catenary = std::make_unique<Catenary>(o.catenary);
  m.inputs = inputs ? std::move(inputs) : BuildPassageInputs(c, pressure_field);
  m.failure = m.inputs->failure();
  if (m.failure.empty()) m.aero = MakeAeroModels(c, m.inputs->inflow.flow->InflowAt(0.0));
  return m;
}

// A run that ends before its passage starts: a roof or inflow model failed numerically. The
// summary says why; there is no series to write.
RunResult FailedBeforeThePassage(const Case& c, const RunModels& m, const std::string& out_dir) {
  RunResult result;
  PassageSummary passage;
  passage.termination = PassageSummary::Termination::kFailure;
  passage.message = m.failure;
  result.summary = SummarizePassage(c, result.series, passage);
  result.summary.carbody_info = m.inputs->roof.info;
  result.summary.inflow_info = m.inputs->inflow.info;
  if (!out_dir.empty())
    CloseRunDirectory(StagedRunDirectory::Fresh(out_dir), c.text, ToJson(result.summary));
  return result;
}

// The windowed passage (run.aero_model cfd, ...): the model and the pantograph coupled window
// by window, with snapshots.h5 and checkpoints.
WindowedPassageSummary RunWindowed(const Case& c, RunModels& m, const PassageModels& models,
                                   const PassageOptions& po, const std::string& out_dir,
                                   bool resume, bool progress, PassageSeries* series) {
  const CaseOptions& o = c.options;
  WindowedPassageOptions wo;
  wo.driver = o.coupling.driver;
  wo.checkpoint_every = o.coupling.checkpoint_every;
  wo.checkpoint_path = out_dir.empty() ? "" : (fs::path(out_dir) / kCheckpointFile).string();
  wo.resume = resume;
  wo.progress = progress;
  const ResumeRecord record = RecordForResume(
      c, [&](const std::string& path) { return LoadCase(path, c.overrides).effective; });
  wo.checkpoint_meta = {{"case_source", record.source},
                        {"case_text", c.text},
                        {"case_effective", record.effective},
                        {"case_overrides", JoinLines(c.overrides)}};
  SnapshotSet snapshots;
  m.aero.windowed->ShowProgress(progress);
  WindowedPassageSummary w =
      RunWindowedPassage(m.aero.windowed.get(), models, po, wo, series, &snapshots);
  if (!out_dir.empty()) {
    DescribeSnapshots(c, *m.aero.windowed, &snapshots);
    WriteSnapshots((fs::path(out_dir) / "snapshots.h5").string(), snapshots);
    // A finished run needs no checkpoint; a failed one keeps its last good one.
    if (w.passage.ok()) fs::remove(wo.checkpoint_path);
  }
  return w;
}

std::optional<PantographInfo> LinkageInfo(const Pantograph& pantograph, const Case& c,
                                          std::string* equivalent_yaml) {
  const auto* linkage = dynamic_cast<const ArticulatedPantograph*>(&pantograph);
  if (!linkage) return std::nullopt;
  const auto lin = linkage->Linearise();
  PantographInfo info;
  info.working_angle_deg = linkage->working_angle_rad() * 180.0 / std::numbers::pi;
  info.lifting_preload_nm = linkage->lifting_preload_nm();
  info.linearised_frequencies_hz = lin.frequencies_hz;
  info.equivalent_masses_kg = lin.equivalent.masses_kg;
  info.equivalent_stiffnesses_n_per_m = lin.equivalent.stiffnesses_n_per_m;
  info.equivalent_dampings_ns_per_m = lin.equivalent.dampings_ns_per_m;
  *equivalent_yaml = EquivalentLumpedYaml(lin.equivalent, c.name);
  return info;
}

}  // namespace

void DescribeSnapshots(const Case& c, const WindowedAeroLoadModel& model, SnapshotSet* snap) {
  const CaseOptions& o = c.options;
  snap->case_yaml = c.text;
  snap->case_name = c.name;
  snap->code_version = PANTO_VERSION;
  snap->parameters = {{"speed_mps", o.run.speed_mps},
                      {"distance_m", o.run.distance_m},
                      {"start_position_m", o.run.start_position_m},
                      {"in_tunnel", o.run.inflow == InflowKind::kTunnel ? 1.0 : 0.0},
                      {"tunnel_length_m", o.tunnel.length_m},
                      {"tunnel_area_m2", o.tunnel.area_m2},
                      {"tunnel_entrance_m", o.tunnel.entrance_position_m},
                      {"train_length_m", o.train.length_m},
                      {"train_area_m2", o.train.area_m2},
                      {"window_s", o.coupling.driver.window_s}};
  for (const auto& [name, value] : model.Parameters()) snap->parameters[name] = value;
}

size_t FirstStatisticsSample(const Case& c, const PassageSeries& series) {
  const double x_first = c.options.run.start_position_m + c.options.run.stats_skip_m;
  size_t i = 0;
  while (i + 1 < series.size() && series.position_m[i] < x_first - 1e-9) ++i;
  return i;
}

const SignalSummary* RunSummary::Signal(const std::string& name) const {
  for (const auto& s : signals)
    if (s.name == name) return &s;
  return nullptr;
}

RunSummary SummarizePassage(const Case& c, const PassageSeries& series,
                            const PassageSummary& passage) {
  const RunOptions& run = c.options.run;
  RunSummary r;
  r.id = {c.name, c.source, c.overrides};
  r.outcome = {passage.ok(), passage.ok() ? "" : passage.message};
  r.speed_mps = run.speed_mps;
  r.aero_model = run.aero_model;
  r.pantograph = NameOf(PantographModelNames(), c.options.pantograph.model);
  r.pantograph_bodies = c.options.pantograph.model == PantographModelKind::kLumped
                            ? c.options.pantograph.masses_kg.size()
                            : static_cast<size_t>(ArticulatedPantograph::kBodies);
  r.carbody = NameOf(BaseModelNames(), c.options.carbody.model);
  r.inflow = NameOf(InflowNames(), run.inflow);
  r.distance_m = run.distance_m;
  r.duration_s = run.duration_s();
  r.output_dt_s = run.output_dt_s;
  r.contact_force_filter_hz = c.options.output.contact_force_filter_hz;
  r.samples = series.size();
  const size_t first = FirstStatisticsSample(c, series);
  r.statistics_from_m = series.size() ? series.position_m[first] : 0.0;
  r.statistics_samples = series.size() - first;
  if (series.size() > first) {
    for (const Signal& s : SummarySignals(series)) {
      const auto values = Tail(*s.values, first);
      if (std::string(s.name) == "contact_force") {
        r.contact_force = ContactForce(values, Tail(series.in_contact, first));
        if (const double fc = c.options.output.contact_force_filter_hz; fc > 0) {
          // The statistics of the filtered force; loss of contact stays the force's own.
          const std::vector<double> filtered = LowPassZeroPhase(*s.values, run.output_dt_s, fc);
          ContactForceSummary f = *r.contact_force;
          f.stats = ComputeContactForceStatistics(Tail(filtered, first));
          f.stats.loss_percent = r.contact_force->stats.loss_percent;
          r.contact_force = f;
        }
        r.signals.push_back({s.name, s.unit, r.contact_force->stats.basic});
        r.en50367 = CheckEn50367(run.speed_mps, r.contact_force->stats.basic,
                                 c.options.output.en50367_lower);
      } else {
        r.signals.push_back({s.name, s.unit, ComputeStatistics(values)});
      }
    }
  }
  r.passage = passage;
  r.wall_time_s = passage.wall_time_s;
  return r;
}

void ValidateRunInputs(const Case& c) {
  const CaseOptions& o = c.options;
  MakePantograph(o.pantograph);
  Catenary catenary(o.catenary);
  if (o.carbody.model == BaseModelKind::kFile)
    ReadBaseExcitation(o.carbody.file, o.run.speed_mps, 0.0, o.run.duration_s(),
                       o.run.start_position_m, o.run.start_position_m + o.run.distance_m);
  if (o.carbody.model == BaseModelKind::kVehicle) TrackSpectrum spectrum(o.carbody.track);
  if (!o.windowed()) {
    // The air at t = 0 as the open air gives it: the load model's start needs only its size.
    InflowState air;
    air.rho_kgm3 = o.air.Density();
    air.p_pa = o.air.pressure_pa;
    air.u_rel_mps = o.run.speed_mps;
    MakeAeroModels(c, air);
  }
}

std::map<std::string, double> RunStatistics(const RunResult& r) {
  const RunSummary& s = r.summary;
  std::map<std::string, double> out;
  if (s.contact_force) {
    const auto& cf = s.contact_force->stats;
    out["contact_force_mean"] = cf.basic.mean;
    out["contact_force_std"] = cf.basic.std;
    out["contact_force_max"] = cf.basic.max;
    out["contact_force_min"] = cf.basic.min;
    out["contact_force_stat_max"] = cf.stat_max;
    out["contact_force_stat_min"] = cf.stat_min;
    out["loss_of_contact_percent"] = cf.loss_percent;
    if (s.en50367) {
      const auto& en = *s.en50367;
      out["en50367_fm_limit_n"] = en.fm_limit_n;
      out["en50367_sigma_limit_n"] = en.sigma_limit_n;
      out["en50367_margin_n"] =
          std::min(en.fm_limit_n - cf.basic.mean, en.sigma_limit_n - cf.basic.std);
      // A failed run has no verdict.
      out["en50367_pass"] =
          s.ok() ? (en.pass ? 1.0 : 0.0) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  for (const char* name : {"lift_strip_support", "lift_bracket", "lift_panhead"}) {
    if (const SignalSummary* sig = s.Signal(name)) {
      out[std::string(name) + "_mean"] = sig->stats.mean;
      out[std::string(name) + "_std"] = sig->stats.std;
    }
  }
  if (const SignalSummary* sig = s.Signal("strip_displacement")) {
    out["strip_displacement_mean"] = sig->stats.mean;
    out["strip_displacement_std"] = sig->stats.std;
    out["strip_displacement_max"] = sig->stats.max;
    out["strip_displacement_min"] = sig->stats.min;
  }
  if (s.inflow_info.tunnel) {
    const TunnelReport& t = *s.inflow_info.tunnel;
    double wave = std::numeric_limits<double>::quiet_NaN();
    for (const auto& p : t.probes)
      wave = std::isnan(wave) ? p.nose_entry_wave_pa : std::max(wave, p.nose_entry_wave_pa);
    out["tunnel_nose_entry_wave_pa"] = wave;
    out["tunnel_largest_pressure_change_pa"] = t.largest_pressure_change_pa;
    out["tunnel_tsi_pass"] = t.tsi_pass ? 1.0 : 0.0;
  }
  if (!r.series.u_rel_mps.empty())
    out["u_rel_max_mps"] = *std::max_element(r.series.u_rel_mps.begin(), r.series.u_rel_mps.end());
  out["warnings"] = static_cast<double>(s.warnings.size());
  return out;
}

std::string PassageInputs::failure() const {
  if (!roof.outcome.ok) return roof.outcome.failure;
  if (!inflow.outcome.ok) return inflow.outcome.failure;
  return "";
}

std::shared_ptr<const PassageInputs> BuildPassageInputs(const Case& c, bool pressure_field) {
  auto inputs = std::make_shared<PassageInputs>();
  inputs->roof = MakeRoofSource(c);
  // A failed roof leaves the inflow unbuilt: the run stops there.
  if (inputs->roof.outcome.ok) inputs->inflow = MakeInflowSource(c, pressure_field);
  return inputs;
}

bool PassageInputsDependOn(const std::string& key) {
  for (const char* section : {"run.", "carbody.", "tunnel.", "train.", "air."})
    if (key.rfind(section, 0) == 0) return true;
  return false;
}

RunResult RunCase(const Case& c, const std::string& out_dir, bool progress, bool resume,
                  std::shared_ptr<const PassageInputs> inputs) {
  const CaseOptions& o = c.options;
  // The tunnel's pressure field only for a run that writes its directory (pressure_xt.*).
  RunModels m = BuildRunModels(c, std::move(inputs), /*pressure_field=*/!out_dir.empty());
  if (!m.failure.empty()) return FailedBeforeThePassage(c, m, out_dir);
  const bool windowed = static_cast<bool>(m.aero.windowed);
  // Written into a staging folder and moved into place when done: an earlier run in out_dir
  // stays whole until this one has finished (core/io.h: StagedRunDirectory).
  std::optional<StagedRunDirectory> staged;
  if (!out_dir.empty())
    staged = resume ? StagedRunDirectory::Resume(out_dir, kCheckpointFile)
                    : StagedRunDirectory::Fresh(out_dir);
  const std::string stage = staged ? staged->path() : "";

  RunResult result;
  PassageOptions po;
  po.speed_mps = o.run.speed_mps;
  po.start_position_m = o.run.start_position_m;
  po.duration_s = o.run.duration_s();
  po.output_dt_s = o.run.output_dt_s;
  po.integrator = o.run.integrator;
  po.progress = progress;
  const NoAeroLoads no_loads;  // windowed: the model gives the loads through the driver
  const PassageModels models{m.pantograph.get(), m.catenary.get(),
                             windowed ? &no_loads : m.aero.instantaneous.get(),
                             m.inputs->roof.base.get(), m.inputs->inflow.flow.get()};
  if (windowed) {
    const WindowedPassageSummary w =
        RunWindowed(c, m, models, po, stage, resume, progress, &result.series);
    result.summary = SummarizePassage(c, result.series, w.passage);
    result.summary.windowed = WindowedRunInfo{o.run.aero_model, o.coupling.driver, w};
    result.summary.warnings = w.warnings;
  } else {
    result.summary =
        SummarizePassage(c, result.series, SimulatePassage(models, po, &result.series));
    result.summary.warnings = m.aero.instantaneous->Warnings();
  }
  RunSummary& summary = result.summary;
  // A start off the wire is the static equilibrium of the free pantograph, which has no lower
  // stop: under a net downward lift it can lie metres below the wire, a state no run should
  // take without saying so.
  if (!summary.passage.initially_in_contact && !result.series.time_s.empty())
    summary.warnings.push_back(
        "the strip starts off the wire: the aerodynamic lift at the start (" +
        FormatReal(result.series.lift_panhead_n.front()) +
        " N) and the static uplift add up to a downward pull, and the free pantograph's "
        "equilibrium puts the strip at a displacement of " +
        FormatReal(result.series.strip_displacement_m.front()) + " m");
  summary.carbody_info = m.inputs->roof.info;
  summary.inflow_info = m.inputs->inflow.info;
  std::string equivalent_yaml;
  summary.pantograph_info = LinkageInfo(*m.pantograph, c, &equivalent_yaml);
  if (out_dir.empty()) return result;

  const PassageSeries& s = result.series;
  const fs::path dir(stage);
  WriteCsvAtomic((dir / "timeseries.csv").string(), TimeSeriesTable(s));
  if (!equivalent_yaml.empty())
    WriteTextFileAtomic((dir / "equivalent_lumped.yaml").string(), equivalent_yaml);
  if (summary.ok() && s.size() - FirstStatisticsSample(c, s) >= 2) {
    WriteSpectraAndPhase(stage, c, s, &summary);
    if (o.output.figures) WriteFigures(stage, c, summary, &summary.warnings);
  }
  if (const TunnelSeries* tunnel = m.inputs->inflow.tunnel_series())
    WritePressureDiagram(stage, c, *tunnel, &summary.warnings);
  CloseRunDirectory(*staged, c.text, ToJson(summary));
  return result;
}

CheckpointCase ReadCheckpointCase(const std::string& dir) {
  const std::string path = FindCheckpoint(dir, kCheckpointFile);
  PANTO_CHECK(!path.empty(), "--resume ", dir,
              ": no checkpoint.h5 there (the run wrote none: coupling.checkpoint_every or "
              "flow.output.checkpoint_every_s is 0, or it finished)");
  CheckpointCase c;
  c.source = ReadCheckpointMeta(path, "case_source");
  c.text = ReadCheckpointMeta(path, "case_text");
  c.overrides = SplitLines(ReadCheckpointMeta(path, "case_overrides"));
  // Checkpoints written before the effective values were kept have only the text.
  if (Hdf5HasDataset(path, "/meta/case_effective"))
    c.effective = ReadCheckpointMeta(path, "case_effective");
  c.path = path;
  c.time_s = CheckpointTime(path);
  return c;
}

namespace {

// "  flow.time.dt_s      = 5e-05 s" -> {"flow.time.dt_s", "5e-05 s"}, per line of
// KeySchema::EffectiveText.
std::map<std::string, std::string> EffectiveValues(const std::string& text) {
  std::map<std::string, std::string> values;
  for (const std::string& line : SplitLines(text)) {
    const size_t eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const size_t first = line.find_first_not_of(' ');
    const size_t last = line.find_last_not_of(' ', eq);
    values[line.substr(first, last + 1 - first)] = line.substr(eq + 3);
  }
  return values;
}

}  // namespace

void CheckCaseUnchanged(const CheckpointCase& saved, const LoadedCaseFile& now) {
  if (saved.effective.empty()) {
    PANTO_CHECK(now.text == saved.text, saved.path, ": the case file ", saved.source,
                " has changed since the checkpoint was written");
    return;
  }
  // Comments and layout may change; a value may not. A key the checkpoint does not know is
  // one panto added since, at the default the run would have had.
  const std::map<std::string, std::string> before = EffectiveValues(saved.effective);
  const std::map<std::string, std::string> after = EffectiveValues(now.effective);
  for (const auto& [key, value] : before) {
    const auto it = after.find(key);
    if (it == after.end()) continue;
    PANTO_CHECK(it->second == value, saved.path, ": ", key, " was ", value,
                " when the checkpoint was written and is ", it->second, " now (", saved.source,
                " or what it includes has changed)");
  }
}

}  // namespace panto
