#include "panto/cases/summary_json.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "panto/cases/sweep.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/coupling/acceleration.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

nlohmann::json StatisticsJson(const Statistics& s) {
  return {{"max", s.max}, {"min", s.min}, {"mean", s.mean}, {"std", s.std}};
}

void PutIdentity(nlohmann::json& j, const CaseIdentity& id, bool overrides) {
  j["case"] = id.name;
  j["source"] = id.source;
  if (overrides) j["overrides"] = id.overrides;
}

void PutOutcome(nlohmann::json& j, const Outcome& o) {
  j["status"] = o.ok ? "success" : "failed";
  if (!o.ok) j["failure"] = o.failure;
}

nlohmann::json SignalsJson(const RunSummary& s) {
  nlohmann::json signals;
  for (const SignalSummary& sig : s.signals) {
    nlohmann::json stats = StatisticsJson(sig.stats);
    if (sig.name == "contact_force" && s.contact_force) {
      const ContactForceSummary& cf = *s.contact_force;
      stats["stat_max"] = cf.stats.stat_max;
      stats["stat_min"] = cf.stats.stat_min;
      stats["loss_percent"] = cf.stats.loss_percent;
      stats["separation_percent"] = cf.separation_percent;
      stats["tension_percent"] = cf.tension_percent;
    }
    stats["unit"] = sig.unit;
    signals[sig.name] = stats;
  }
  return signals;
}

nlohmann::json En50367Json(const En50367Check& en, const Statistics& cf) {
  return {{"speed_kmh", en.speed_kmh},
          {"fm_limit", en.fm_limit_n},
          {"fm_min", en.lower_checked ? nlohmann::json(en.fm_min_n) : nlohmann::json()},
          {"sigma_limit", en.sigma_limit_n},
          {"mean", cf.mean},
          {"std", cf.std},
          {"mean_ok", en.mean_ok},
          {"sigma_ok", en.sigma_ok},
          {"stat_min", en.stat_min_n},
          {"stat_min_ok", en.stat_min_ok},
          {"pass", en.pass}};
}

// No windowed model: the loads are evaluated inside the integrator's right-hand side, so the
// coupling is monolithic with zero windows.
nlohmann::json MonolithicJson(const PassageSummary& p) {
  const CvodeCounters& k = p.integrator;
  return {{"mode", "monolithic"},
          {"windows", 0},
          {"integrator_steps", k.steps},
          {"rhs_evaluations", k.rhs_evaluations},
          {"error_test_failures", k.error_test_failures},
          {"restarts", k.reinitialisations},
          {"kink_restarts", p.kink_restarts},
          {"contact_losses", p.contact_losses},
          {"contact_regains", p.contact_regains},
          {"damping_switches", p.damping_switches},
          {"initially_in_contact", p.initially_in_contact},
          {"initial_contact_force_n", p.initial_contact_force_n}};
}

nlohmann::json WindowedJson(const WindowedRunInfo& w) {
  const CouplingOptions& o = w.options;
  const CouplingCounters& k = w.run.coupling;
  const PassageSummary& p = w.run.passage;
  nlohmann::json j = {
      {"model", w.model},
      {"mode", NameOf(CouplingModeNames(), o.mode)},
      {"acceleration", NameOf(AccelerationNames(), o.acceleration.kind)},
      {"predictor", NameOf(CouplingPredictorNames(), o.predictor)},
      {"window_s", o.window_s},
      {"tolerance", o.tolerance},
      {"max_iterations_allowed", o.max_iterations},
      {"windows", k.windows},
      {"iterations", k.iterations},
      {"mean_iterations", k.mean_iterations()},
      {"max_iterations", k.max_iterations},
      {"windows_at_cap", k.windows_at_cap},
      {"capped_window_ends_s", k.capped_window_ends_s},
      {"max_residual_at_cap", k.max_residual},
      {"initial_lift_n",
       {w.run.initial_forces[AeroBody::kStripSupport], w.run.initial_forces[AeroBody::kBracket]}},
      {"resumed_from_s", w.run.resumed ? nlohmann::json(w.run.resumed_from_s) : nlohmann::json()},
      {"windows_per_s", w.run.windows_per_s},
      {"integrator_steps", p.integrator.steps},
      {"contact_losses", p.contact_losses},
      {"contact_regains", p.contact_regains}};
  for (const ModelCounter& c : w.run.model) {
    if (c.integer)
      j[c.name] = static_cast<long>(c.value);
    else
      j[c.name] = c.value;
  }
  return j;
}

nlohmann::json TunnelReportJson(const TunnelReport& r) {
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : r.probes)
    probes.push_back({{"position_m", p.position_m},
                      {"nose_entry_wave_pa", p.nose_entry_wave_pa},
                      {"max_gauge_pa", p.max_gauge_pa},
                      {"min_gauge_pa", p.min_gauge_pa}});
  nlohmann::json j;
  j["probes"] = probes;
  j["pantograph"] = {{"max_gauge_pa", r.pantograph_max_gauge_pa},
                     {"min_gauge_pa", r.pantograph_min_gauge_pa},
                     {"u_rel_max_mps", r.u_rel_max_mps},
                     {"u_rel_min_mps", r.u_rel_min_mps}};
  j["train"] = {{"largest_pressure_change_pa", r.largest_pressure_change_pa},
                {"at_from_nose_m", r.at_from_nose_m},
                {"tsi_limit_pa", r.tsi_limit_pa},
                {"pass", r.tsi_pass}};
  j["theory"] = {{"blockage", r.blockage},
                 {"nose_entry_wave_pa", r.theory_nose_entry_wave_pa},
                 {"annulus_u_rel_mps", r.theory_annulus_u_rel_mps},
                 {"note", "classical 1D theory: lossless nose, no friction"}};
  j["grid"] = {
      {"cells", r.grid.cells}, {"steps", r.grid.steps}, {"wall_time_s", r.grid.wall_time_s}};
  return j;
}

nlohmann::json RoofInfoJson(const RoofInfo& r) {
  nlohmann::json j;
  j["model"] = r.model;
  if (!r.file.empty()) j["file"] = r.file;
  if (r.vehicle) {
    const VehicleRoofInfo& v = *r.vehicle;
    j["spectrum"] = v.spectrum;
    j["seed"] = v.seed;
    j["irregularity_sigma_target_m"] = v.irregularity_sigma_target_m;
    j["roof_acceleration_rms_mps2"] = v.roof_acceleration_rms_mps2;
    j["roof_displacement_rms_m"] = v.roof_displacement_rms_m;
    j["vehicle_steps"] = v.vehicle_steps;
    j["vehicle_wall_time_s"] = v.vehicle_wall_time_s;
  }
  return j;
}

nlohmann::json InflowInfoJson(const InflowInfo& i) {
  nlohmann::json j;
  j["model"] = i.model;
  if (i.tunnel) j.update(TunnelReportJson(*i.tunnel));
  if (!i.tunnel_case.empty()) j["case"] = i.tunnel_case;
  return j;
}

nlohmann::json ForceStatisticsJson(const ForceStatistics& f) {
  return {{"mean", f.stats.mean}, {"mean_std_error", f.mean_std_error},
          {"std", f.stats.std},   {"max", f.stats.max},
          {"min", f.stats.min},   {"amplitude", f.amplitude()}};
}

}  // namespace

nlohmann::json ToJson(const RunSummary& s) {
  nlohmann::json j;
  PutIdentity(j, s.id, true);
  PutOutcome(j, s.outcome);
  j["speed_mps"] = s.speed_mps;
  j["speed_kmh"] = s.speed_mps * 3.6;
  j["aero_model"] = s.aero_model;
  j["pantograph"] = s.pantograph;
  j["pantograph_bodies"] = s.pantograph_bodies;
  j["carbody"] = s.carbody;
  j["inflow"] = s.inflow;
  j["distance_m"] = s.distance_m;
  j["duration_s"] = s.duration_s;
  j["output_dt_s"] = s.output_dt_s;
  j["contact_force_filter_hz"] = s.contact_force_filter_hz;
  if (s.phase_start_m) j["phase_start_m"] = *s.phase_start_m;
  j["samples"] = s.samples;
  j["statistics_from_m"] = s.statistics_from_m;
  j["statistics_samples"] = s.statistics_samples;
  if (!s.signals.empty()) j["signals"] = SignalsJson(s);
  if (s.en50367 && s.contact_force) {
    j["en50367"] = En50367Json(*s.en50367, s.contact_force->stats.basic);
    // A failed run's statistics cover part of the line: never a pass.
    if (!s.ok()) {
      j["en50367"]["pass"] = false;
      j["en50367"]["reason"] = "no verdict: the run failed (" + s.outcome.failure + ")";
    }
  }
  j["coupling"] = s.windowed ? WindowedJson(*s.windowed) : MonolithicJson(s.passage);
  j["wall_time_s"] = s.wall_time_s;
  j["carbody_info"] = RoofInfoJson(s.carbody_info);
  j["inflow_info"] = InflowInfoJson(s.inflow_info);
  if (s.pantograph_info) {
    const PantographInfo& p = *s.pantograph_info;
    j["pantograph_info"] = {{"working_angle_deg", p.working_angle_deg},
                            {"lifting_preload_nm", p.lifting_preload_nm},
                            {"linearised_frequencies_hz", p.linearised_frequencies_hz},
                            {"equivalent_masses_kg", p.equivalent_masses_kg},
                            {"equivalent_stiffnesses_n_per_m", p.equivalent_stiffnesses_n_per_m},
                            {"equivalent_dampings_ns_per_m", p.equivalent_dampings_ns_per_m}};
  }
  if (s.psd)
    j["psd"] = {{"window", s.psd->window},
                {"segment_s", s.psd->segment_s},
                {"overlap", s.psd->overlap},
                {"resolution_hz", s.psd->resolution_hz},
                {"segments", s.psd->segments}};
  j["warnings"] = s.warnings;
  return j;
}

nlohmann::json ToJson(const TrackSummary& s) {
  nlohmann::json j;
  PutIdentity(j, s.id, false);
  PutOutcome(j, s.outcome);
  j["speed_mps"] = s.speed_mps;
  j["distance_m"] = s.distance_m;
  j["irregularity"] = {{"spectrum", s.spectrum},
                       {"seed", s.seed},
                       {"band_per_m", {s.band_lo_per_m, s.band_hi_per_m}},
                       {"sigma_m", s.sigma_m},
                       {"sigma_target_m", s.sigma_target_m},
                       {"sigma_synthesised_m", s.sigma_synthesised_m},
                       {"max_m", s.max_m},
                       {"min_m", s.min_m}};
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : s.vehicle_modes)
    modes.push_back({{"name", m.name},
                     {"undamped_hz", m.undamped_hz},
                     {"damped_hz", m.damped_hz},
                     {"damping_ratio", m.damping_ratio}});
  j["vehicle_modes"] = modes;
  if (s.roof)
    j["roof"] = {{"acceleration_rms_mps2", s.roof->acceleration_rms_mps2},
                 {"acceleration_peak_mps2", s.roof->acceleration_peak_mps2},
                 {"displacement_rms_m", s.roof->displacement_rms_m},
                 {"pitch_rms_rad", s.roof->pitch_rms_rad},
                 {"dominant_frequencies_hz", s.roof->dominant_frequencies_hz},
                 {"pantograph_offset_m", s.roof->pantograph_offset_m}};
  j["vehicle_integrator"] = {{"steps", s.integrator.steps},
                             {"rhs_evaluations", s.integrator.rhs_evaluations},
                             {"wall_time_s", s.vehicle_wall_time_s}};
  j["warnings"] = s.warnings;
  return j;
}

nlohmann::json ToJson(const TunnelRunSummary& s) {
  nlohmann::json j;
  PutIdentity(j, s.id, false);
  PutOutcome(j, s.outcome);
  j["speed_mps"] = s.speed_mps;
  j["tunnel_length_m"] = s.tunnel_length_m;
  j["tunnel_area_m2"] = s.tunnel_area_m2;
  j["train_area_m2"] = s.train_area_m2;
  if (s.outcome.ok) j.update(TunnelReportJson(s.report));
  j["warnings"] = s.warnings;
  return j;
}

nlohmann::json ReadFinishedRunSummary(const std::string& dir, const std::string& command) {
  const std::string path = (fs::path(dir) / "summary.json").string();
  std::ifstream in(path);
  PANTO_CHECK(in.good(), command, ": ", path, ": no such file (give run directories of panto run)");
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(detail::Concat(command, ": ", path, ": not JSON: ", e.what()));
  }
  PANTO_CHECK(s.value("status", "") == "success", command, ": ", path, ": status is '",
              s.value("status", ""), "', not a finished run");
  return s;
}

nlohmann::json ToJson(const RomCheckSummary& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const RomCheckRow& r : s.rows)
    rows.push_back({{"run", r.run},
                    {"quantity", r.quantity},
                    {"unit", r.unit},
                    {"full_order", r.full_order},
                    {"rom", r.rom},
                    {"rom_std", r.rom_std},
                    {"seeds", r.seeds},
                    {"error", r.error},
                    {"error_kind", r.relative ? "relative" : "absolute"},
                    {"tolerance", r.tolerance},
                    {"pass", r.pass}});
  return rows;
}

nlohmann::json ToJson(const SweepSummary& s) {
  nlohmann::json j;
  j["sweep"] = s.name;
  j["source"] = s.source;
  j["base_case"] = s.base_case;
  j["aero_model"] = s.aero_model;
  j["sampler"] = s.sampler;
  j["axes"] = s.axes;
  j["status"] = s.failed + s.errors == 0 ? "success" : "some points failed";
  j["points"] = {{"total", s.points},
                 {"ok", s.ok},
                 {"failed", s.failed},
                 {"error", s.errors},
                 {"resumed", s.resumed}};
  j["parallel"] = {{"transport", s.transport}, {"ranks", s.ranks}, {"threads_per_rank", s.threads}};
  j["wall_time_s"] = s.wall_time_s;
  j["point_time_sum_s"] = s.point_time_sum_s;
  nlohmann::json ranges = nlohmann::json::object();
  for (const auto& r : s.ranges) ranges[r.column] = {{"min", r.min}, {"max", r.max}};
  j["ranges"] = ranges;
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& [w, n] : s.warnings) warnings.push_back({{"warning", w}, {"points", n}});
  j["warnings"] = warnings;
  j["figure_warnings"] = s.figure_warnings;
  if (s.check) {
    j["check"] = {{"model", s.check->model},
                  {"points", s.check_points},
                  {"runs", s.check->runs},
                  {"all_pass", s.check->all_pass()},
                  {"rows", ToJson(*s.check)}};
  }
  return j;
}

nlohmann::json ToJson(const ExcitationSummary& s) {
  nlohmann::json j;
  PutIdentity(j, s.id, true);
  PutOutcome(j, s.outcome);
  j["aero_model"] = s.model;
  j["excitation"] = {{"kind", s.kind},
                     {"duration_s", s.duration_s},
                     {"ramp_s", s.ramp_s},
                     {"window_s", s.window_s},
                     {"windows", s.windows},
                     {"speed_mps", s.speed_mps},
                     {"end_air_speed_mps", s.end_air_speed_mps},
                     {"frequencies_hz", s.frequencies_hz}};
  for (const SignalSummary& sig : s.signals) {
    nlohmann::json stats = StatisticsJson(sig.stats);
    stats["unit"] = sig.unit;
    j["signals"][sig.name] = stats;
  }
  for (const ModelCounter& k : s.counters) j["model"][k.name] = k.value;
  j["warnings"] = s.warnings;
  j["wall_time_s"] = s.wall_time_s;
  return j;
}

nlohmann::json ToJson(const FlowRunSummary& s) {
  nlohmann::json j;
  PutIdentity(j, s.id, true);
  PutOutcome(j, s.outcome);
  j["mesh"] = {{"cells", s.cells},
               {"triangles", s.triangles},
               {"quadrilaterals", s.quadrilaterals},
               {"faces", s.faces},
               {"description", s.mesh_description}};
  j["reference"] = {{"length_m", s.reference_length_m},
                    {"velocity_mps", s.reference_velocity_mps},
                    {"density_kg_m3", s.reference_density_kg_m3},
                    {"sound_speed_mps", s.reference_sound_speed_mps},
                    {"mach", s.mach},
                    {"reynolds", s.reynolds}};
  j["time_scheme"] = s.time_scheme;
  j["end_time_s"] = s.end_time_s;
  j["steps"] = s.steps;
  j["inner_iterations_mean"] = s.inner_iterations_mean;
  j["inner_iterations_max"] = s.inner_iterations_max;
  j["inner_solver"] = s.inner_solver;
  j["krylov_iterations_mean"] = s.krylov_iterations_mean;
  j["residual_evaluations_per_step"] = s.residual_evaluations_per_step;
  j["factorisations_per_step"] = s.factorisations_per_step;
  if (s.resumed_from_s >= 0) j["resumed_from_s"] = s.resumed_from_s;
  j["steps_not_converged"] = s.steps_not_converged;
  j["inner_updates_halved"] = s.inner_updates_halved;  // to keep the state physical
  j["jumps_taken_back"] = s.jumps_taken_back;          // flow.time.jump_growth
  j["threads"] = s.threads;
  j["statistics_start_s"] = s.statistics_start_s;
  for (const FlowGroupSummary& g : s.groups)
    j["forces"][g.group] = {{"cd", ForceStatisticsJson(g.cd)},
                            {"cl", ForceStatisticsJson(g.cl)},
                            {"lift_frequency_hz", g.lift_frequency_hz},
                            {"lift_frequency_std_error_hz", g.lift_frequency_std_error_hz},
                            {"strouhal", g.strouhal},
                            {"strouhal_std_error", g.strouhal_std_error}};
  // The bluff-body benchmarks' three numbers, of the first force group, at the top level.
  if (!s.groups.empty()) {
    const FlowGroupSummary& g = s.groups.front();
    j["strouhal"] = g.strouhal;
    j["strouhal_std_error"] = g.strouhal_std_error;
    j["cd_mean"] = g.cd.stats.mean;
    j["cl_rms"] = g.cl.stats.std;  // about the lift's mean
  }
  if (s.panhead) {
    nlohmann::json& p = j["panhead"];
    p["strip_span_m"] = s.strip_span_m;
    p["bracket_span_m"] = s.bracket_span_m;
    for (const PanheadPartSummary& part : s.parts) {
      p["lift_" + part.part + "_n"] = ForceStatisticsJson(part.lift_n);
      p["drag_" + part.part + "_n"] = ForceStatisticsJson(part.drag_n);
      p["lift_" + part.part + "_frequency_hz"] = part.lift_frequency_hz;
    }
    if (s.plunge) {
      p["plunge"] = {{"body", s.plunge->body},
                     {"amplitude_m", s.plunge->amplitude_m},
                     {"frequency_hz", s.plunge->frequency_hz}};
      if (s.plunge->mean_power_w) p["plunge"]["mean_power_w"] = *s.plunge->mean_power_w;
      if (s.plunge->aero_damping_n_s_per_m)
        p["plunge"]["aero_damping_n_s_per_m"] = *s.plunge->aero_damping_n_s_per_m;
    }
  }
  if (s.tunnel_time_offset_s)
    j["inflow"] = {{"source", "tunnel"}, {"time_offset_s", *s.tunnel_time_offset_s}};
  j["turbulence"] = {{"model", s.turbulence_model},
                     {"eddy_viscosity_ratio_max", s.eddy_viscosity_ratio_max},
                     {"freestream_eddy_viscosity_ratio", s.freestream_eddy_viscosity_ratio}};
  for (const WallLayerSummary& w : s.walls)
    j["walls"][w.group] = {{"y_plus_max", w.y_plus_max}, {"y_plus_mean", w.y_plus_mean}};
  for (const auto& [x, cf] : s.skin_friction) j[SkinFrictionKey(x)] = cf;
  j["drag_coefficient"] = s.drag_coefficient;
  j["residual_norm"] = {{"first_step", s.residual_norm_first}, {"last_step", s.residual_norm_last}};
  j["wall_time_s"] = s.wall_time_s;
  return j;
}

std::string SkinFrictionKey(double x_m) {
  std::string x = FormatReal(x_m);
  std::replace(x.begin(), x.end(), '.', '_');
  std::replace(x.begin(), x.end(), '-', 'm');
  return "skin_friction_at_x" + x;
}

void CloseRunDirectory(const StagedRunDirectory& dir, const std::string& case_text,
                       const nlohmann::json& summary) {
  WriteTextFileAtomic((fs::path(dir.path()) / "case.yaml").string(), case_text);
  WriteJsonAtomic((fs::path(dir.path()) / "summary.json").string(), summary);
  dir.Commit();
}

}  // namespace panto
