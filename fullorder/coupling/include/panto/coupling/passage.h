// A passage: the pantograph on the catenary over a stretch of line, with its base moving with
// the roof and the aerodynamic loads of an instantaneous AeroLoadModel, integrated by CVODE.
//
// Contact is a hybrid state. Between events the contact mode (touching, damped) is held fixed
// so that the right-hand side is smooth; CVODE's root finding locates r = 0 (loss and regain of
// contact) and r = d (the damping switch of eq. 2), and the integration restarts there. The
// kinks of k(x) and w0(x) are known in advance and the integration also restarts at each, so
// no step straddles a discontinuity of the forcing or its slope.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "panto/catenary/catenary.h"
#include "panto/core/aero.h"
#include "panto/core/cvode.h"
#include "panto/multibody/base_excitation.h"
#include "panto/multibody/pantograph.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto {

class Hdf5Writer;
class Hdf5Reader;

struct PassageOptions {
  double speed_mps = 100.0;
  double start_position_m = 0.0;
  double duration_s = 8.0;
  double output_dt_s = 5e-4;
  CvodeOptions integrator;
  // Start from rest at static equilibrium (the default) or from `initial_state`.
  std::vector<double> initial_state;
  // Report progress on stderr for long runs.
  bool progress = false;
};

// The models a passage runs on; all must outlive the call.
struct PassageModels {
  const Pantograph* pantograph = nullptr;
  const Catenary* catenary = nullptr;  // nullptr: no catenary (free pantograph)
  const AeroLoadModel* aero = nullptr;
  const BaseExcitation* base = nullptr;
  const TunnelFlow* inflow = nullptr;
};

// Signals sampled every output_dt_s, from t = 0 to the end inclusive.
struct PassageSeries {
  std::vector<double> time_s, position_m;
  std::vector<double> contact_force_n;
  // 1 while the strip touches the wire (r > 0, the integrator's located mode), else 0. Eq. 2
  // as printed can pull (F < 0) while touching, when r > d and the strip retreats faster than
  // k r / c; such samples are in contact with a negative force.
  std::vector<double> in_contact;
  std::vector<double> strip_displacement_m, strip_velocity_mps, strip_acceleration_mps2;
  std::array<std::vector<double>, kNumAeroBodies> lift_n;
  std::vector<double> lift_panhead_n;
  std::vector<double> u_rel_mps, p_pa, rho_kgm3;
  std::vector<double> roof_displacement_m, roof_velocity_mps;
  // The full state at each sample (for checks: energy, modes); row-major samples x state.
  std::vector<double> state;
  int state_size = 0;

  size_t size() const { return time_s.size(); }

  // Every per-sample column by its name in timeseries.csv (docs/file_formats.md), in the
  // file's order; the one list that the CSV, the checkpoint and truncation all read.
  struct Column {
    const char* name;
    std::vector<double>* values;
  };
  std::vector<Column> Columns();
  // The same, read-only.
  struct ConstColumn {
    const char* name;
    const std::vector<double>* values;
  };
  std::vector<ConstColumn> Columns() const;
};

// A located contact event: where eq. 2 changes branch.
struct ContactEvent {
  enum class Kind { kLoss, kRegain, kDampingOn, kDampingOff };
  Kind kind;
  double t_s;
  double r_m;  // u_s - w0 at the located time (0 or d to the root-finding tolerance)
};

struct PassageSummary {
  enum class Termination { kSuccess, kFailure };
  Termination termination = Termination::kSuccess;
  std::string message;  // why it failed
  CvodeCounters integrator;
  long contact_losses = 0;   // located crossings of r = 0 downwards
  long contact_regains = 0;  // and upwards
  long damping_switches = 0;
  long kink_restarts = 0;
  std::vector<ContactEvent> events;  // every located event, in time order
  double initial_contact_force_n = 0.0;
  bool initially_in_contact = false;
  double wall_time_s = 0.0;

  bool ok() const { return termination == Termination::kSuccess; }
  std::string BriefReport() const;
};

PassageSummary SimulatePassage(const PassageModels& models, const PassageOptions& options,
                               PassageSeries* series);

// The same integration taken piece by piece: what the coupling driver advances window by
// window. Samples are recorded on the output grid (every output_dt_s from 0) as it passes; a
// restored checkpoint drops those recorded after it.
class PassageIntegrator {
 public:
  // Starts at t = 0 (static equilibrium under the aerodynamic loads at t = 0, or
  // options.initial_state) and records the first sample. The models, options and series must
  // outlive the integrator.
  PassageIntegrator(const PassageModels& models, const PassageOptions& options,
                    PassageSeries* series);
  ~PassageIntegrator();
  PassageIntegrator(const PassageIntegrator&) = delete;
  PassageIntegrator& operator=(const PassageIntegrator&) = delete;

  // Integrates to `t_s` (at most the end of the passage). False if the integrator failed; the
  // summary then says why.
  bool AdvanceTo(double t_s);
  double time() const;
  double end_time() const;  // the last sample's time
  std::vector<double> state() const;
  // Where the aerodynamic bodies are and the strip's height, at the current state.
  AeroKinematics Kinematics() const;

  // The integrator's state: restoring it restarts CVODE there (its step history is not kept,
  // so a run that restores at every window start is repeatable from any of them).
  struct Checkpoint {
    double t_s = 0;
    std::vector<double> y;
    bool in_contact = false, damped = false;
    double t_kink_s = 0;
    size_t samples = 0, events = 0;
    long contact_losses = 0, contact_regains = 0, damping_switches = 0, kink_restarts = 0;
  };
  Checkpoint Save() const;
  void Restore(const Checkpoint& checkpoint);
  // A checkpoint on disk under `group`, by name, with the located events and the integrator's
  // counters so far; Restore reads it back (the series must already hold the samples it
  // counts) and makes the summary count the whole run.
  void Save(const Checkpoint& checkpoint, Hdf5Writer& h5, const std::string& group) const;
  void Restore(const Hdf5Reader& h5, const std::string& group, Checkpoint* checkpoint);

  // The summary so far (counters, events, wall time of the integrator).
  PassageSummary Summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace panto
