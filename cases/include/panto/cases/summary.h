// What the commands return: typed summaries of a run, a track, a tunnel passage and a flow run.
// The libraries fill them; summary_json.h writes them as summary.json (the one place that
// knows the file's keys, docs/file_formats.md); the command line prints them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/statistics.h"
#include "panto/coupling/coupling_driver.h"
#include "panto/coupling/passage.h"
#include "panto/coupling/windowed_passage.h"
#include "panto/tunnel/train_tunnel.h"
#include "panto/vehicle/vertical_vehicle.h"

namespace panto {

// The case a summary is of.
struct CaseIdentity {
  std::string name, source;
  std::vector<std::string> overrides;
};

// Success, or the numerical failure that ended the computation (where and why).
struct Outcome {
  bool ok = true;
  std::string failure;
};

struct SignalSummary {
  std::string name, unit;
  Statistics stats;
};

// The contact force's statistics of EN 50317/50318 practice, with loss of contact split into
// separation (off the wire) and tension (eq. 2's damper pulling while touching).
struct ContactForceSummary {
  ContactForceStatistics stats;
  double separation_percent = 0, tension_percent = 0;
};

// The coupling block of a run: monolithic (the load model evaluated inside the integrator) or
// windowed (a model advanced window by window, with the driver's options and counters).
struct WindowedRunInfo {
  std::string model;
  CouplingOptions options;
  WindowedPassageSummary run;
};

// The vehicle behind the roof motion (carbody.model: vehicle).
struct VehicleRoofInfo {
  std::string spectrum;
  int seed = 0;
  double irregularity_sigma_target_m = 0;
  double roof_acceleration_rms_mps2 = 0, roof_displacement_rms_m = 0;
  long vehicle_steps = 0;
  double vehicle_wall_time_s = 0;
};
struct RoofInfo {
  std::string model;  // none, file, vehicle
  std::string file;   // model file
  std::optional<VehicleRoofInfo> vehicle;
};

// What a 1D train-tunnel passage says: the wall probes' pressures, the air at the pantograph,
// the largest pressure change on the train against TSI's limit, and the classical theory.
struct TunnelProbeSummary {
  double position_m = 0, nose_entry_wave_pa = 0, max_gauge_pa = 0, min_gauge_pa = 0;
};
struct TunnelReport {
  std::vector<TunnelProbeSummary> probes;
  double pantograph_max_gauge_pa = 0, pantograph_min_gauge_pa = 0;
  double u_rel_max_mps = 0, u_rel_min_mps = 0;
  double largest_pressure_change_pa = 0, at_from_nose_m = 0, tsi_limit_pa = 0;
  bool tsi_pass = true;
  double blockage = 0, theory_nose_entry_wave_pa = 0, theory_annulus_u_rel_mps = 0;
  TunnelSummary grid;
};
struct InflowInfo {
  std::string model;  // open_air, tunnel
  std::optional<TunnelReport> tunnel;
  std::string tunnel_case;  // a flow case's: the run case its tunnel flow came from
};

// The articulated pantograph linearised at its working height.
struct PantographInfo {
  double working_angle_deg = 0, lifting_preload_nm = 0;
  std::vector<double> linearised_frequencies_hz;
  std::vector<double> equivalent_masses_kg, equivalent_stiffnesses_n_per_m,
      equivalent_dampings_ns_per_m;
};

struct PsdInfo {
  std::string window;
  double segment_s = 0, overlap = 0, resolution_hz = 0;
  int segments = 0;
};

// `panto run`.
struct RunSummary {
  CaseIdentity id;
  Outcome outcome;
  double speed_mps = 0;
  std::string aero_model, pantograph, carbody, inflow;
  size_t pantograph_bodies = 0;
  double distance_m = 0, duration_s = 0, output_dt_s = 0;
  double contact_force_filter_hz = 0;   // the contact force's low-pass before statistics (0: none)
  std::optional<double> phase_start_m;  // where phase.csv starts on the line (when written)
  size_t samples = 0;
  double statistics_from_m = 0;
  size_t statistics_samples = 0;
  // Empty when the run ended before its statistics began.
  std::vector<SignalSummary> signals;
  std::optional<ContactForceSummary> contact_force;
  std::optional<En50367Check> en50367;
  PassageSummary passage;                   // the integrator's counters and events
  std::optional<WindowedRunInfo> windowed;  // absent: monolithic
  RoofInfo carbody_info;
  InflowInfo inflow_info;
  std::optional<PantographInfo> pantograph_info;
  std::optional<PsdInfo> psd;
  double wall_time_s = 0;
  std::vector<std::string> warnings;

  bool ok() const { return outcome.ok; }
  // The signal of that name, or nullptr.
  const SignalSummary* Signal(const std::string& name) const;
};

// `panto track`.
struct TrackSummary {
  CaseIdentity id;
  Outcome outcome;
  double speed_mps = 0, distance_m = 0;
  std::string spectrum;
  int seed = 0;
  double band_lo_per_m = 0, band_hi_per_m = 0;
  double sigma_m = 0, sigma_target_m = 0, sigma_synthesised_m = 0, max_m = 0, min_m = 0;
  std::vector<VehicleMode> vehicle_modes;
  struct Roof {
    double acceleration_rms_mps2 = 0, acceleration_peak_mps2 = 0;
    double displacement_rms_m = 0, pitch_rms_rad = 0;
    std::vector<double> dominant_frequencies_hz;
    double pantograph_offset_m = 0;
  };
  std::optional<Roof> roof;  // when the vehicle ran through
  CvodeCounters integrator;
  double vehicle_wall_time_s = 0;
  std::vector<std::string> warnings;
};

// `panto tunnel`.
struct TunnelRunSummary {
  CaseIdentity id;
  Outcome outcome;
  double speed_mps = 0, tunnel_length_m = 0, tunnel_area_m2 = 0, train_area_m2 = 0;
  TunnelReport report;
  std::vector<std::string> warnings;
};

// `panto flow`: statistics of a force signal over the statistics window.
struct ForceStatistics {
  Statistics stats;
  double mean_std_error = 0;  // ten batch means: how far a longer run's mean may move
  double amplitude() const { return 0.5 * (stats.max - stats.min); }
};
struct FlowGroupSummary {
  std::string group;
  ForceStatistics cd, cl;
  double lift_frequency_hz = 0, strouhal = 0;
  // Standard errors of both, the periods between the lift's mean crossings taken as independent
  // (EstimateCrossingFrequency).
  double lift_frequency_std_error_hz = 0, strouhal_std_error = 0;
};
// The first cells on a wall: y+ of their centres, y u_tau / nu with u_tau = sqrt(tau_w / rho).
struct WallLayerSummary {
  std::string group;
  double y_plus_max = 0, y_plus_mean = 0;
};
struct PanheadPartSummary {
  std::string part;  // strip_support, bracket, panhead
  ForceStatistics lift_n, drag_n;
  double lift_frequency_hz = 0;
};
struct PlungeSummary {
  std::string body;
  double amplitude_m = 0, frequency_hz = 0;
  // Strip+support or bracket only: the mean power of the air on the body and the damping
  // c = -mean(F w) / mean(w^2), > 0 when the air takes energy out of the motion.
  std::optional<double> mean_power_w, aero_damping_n_s_per_m;
};
struct FlowRunSummary {
  CaseIdentity id;
  Outcome outcome;
  int cells = 0, triangles = 0, quadrilaterals = 0, faces = 0;
  std::string mesh_description;
  double reference_length_m = 0, reference_velocity_mps = 0, reference_density_kg_m3 = 0,
         reference_sound_speed_mps = 0, mach = 0, reynolds = 0;
  std::string time_scheme, inner_solver;
  double end_time_s = 0;
  size_t steps = 0;
  double inner_iterations_mean = 0;
  int inner_iterations_max = 0;
  double krylov_iterations_mean = 0, residual_evaluations_per_step = 0;
  double factorisations_per_step = 0;  // sparse_lu: the mean flow's operator
  int steps_not_converged = 0, inner_updates_halved = 0, jumps_taken_back = 0;
  int threads = 1;
  double statistics_start_s = 0;
  std::vector<FlowGroupSummary> groups;
  // A panhead mesh: forces in newtons per part.
  bool panhead = false;
  double strip_span_m = 0, bracket_span_m = 0;
  std::vector<PanheadPartSummary> parts;
  std::optional<PlungeSummary> plunge;
  std::optional<double> tunnel_time_offset_s;  // fed by the tunnel flow
  // The turbulence closure: its model, the largest mu_t / mu, and mu_t / mu in the cells where
  // the air enters through a far-field or inflow boundary.
  std::string turbulence_model = "none";
  double eddy_viscosity_ratio_max = 0, freestream_eddy_viscosity_ratio = 0;
  std::vector<WallLayerSummary> walls;                   // every wall group
  std::vector<std::pair<double, double>> skin_friction;  // (x m, cf) at flow.output stations
  double drag_coefficient = 0;                           // the force groups' mean cd, summed
  // The unsteady residual at the start of the first and of the last step: for a run marched
  // to a steady state, how far it has converged.
  double residual_norm_first = 0, residual_norm_last = 0;
  double wall_time_s = 0;      // a resumed run's includes the part before it was stopped
  double resumed_from_s = -1;  // the flow time a resumed run continued from; < 0: not resumed
};

// What a forced run reports (summary.json): the motion, the model's counters and each body's
// lift statistics over the run after the ramp.
struct ExcitationSummary {
  CaseIdentity id;
  Outcome outcome;
  std::string model, kind;
  double duration_s = 0, ramp_s = 0, window_s = 0, speed_mps = 0, end_air_speed_mps = 0;
  std::vector<double> frequencies_hz;
  long windows = 0;
  std::vector<SignalSummary> signals;  // strip/bracket displacement, velocity, lifts
  std::vector<ModelCounter> counters;
  std::vector<std::string> warnings;
  double wall_time_s = 0;
};

// `panto rom check` (panto/cases/rom_check.h): one compared statistic.
struct RomCheckRow {
  std::string run, quantity, unit;
  double full_order = 0, rom = 0;  // rom: the mean over the slow band's seeds
  double rom_std = 0;              // their standard deviation (0 for one seed)
  int seeds = 1;
  double error = 0;      // |rom - full_order| relative to |full_order|, or in `unit` if absolute
  double tolerance = 0;  // on the same scale as error
  bool relative = true;
  bool pass = false;
};

struct RomCheckSummary {
  std::string model;
  std::optional<double> from_m;   // the statistics' start on the line when the user set it
  std::vector<std::string> runs;  // the run directories, in order
  std::vector<RomCheckRow> rows;
  std::vector<std::string> warnings;  // the surrogate's (out of its range, ...)
  bool all_pass() const;
};

}  // namespace panto
