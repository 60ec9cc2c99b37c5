// A flow case: the options of the 2D flow solver run alone (`panto flow CASE`, cases/flow_run.h)
// or as the `cfd` load model, from a case file whose keys all live under `flow:`.
#pragma once

#include <string>
#include <vector>

#include "panto/core/case_file.h"
#include "panto/core/keys.h"
#include "panto/flow/flow_solver.h"
#include "panto/flow/gmsh_mesh.h"
#include "panto/flow/panhead.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto::flow {

enum class InflowProfile { kUniform, kParabolic };
const EnumNames<InflowProfile>& InflowProfileNames();
// What an inflow imposes besides the velocity.
enum class InflowImposes { kTemperature, kDensity };
const EnumNames<InflowImposes>& InflowImposesNames();

// The undisturbed state: the initial condition and the outside state of every characteristic
// boundary.
struct FreestreamOptions {
  double velocity_mps = 34.0;  // speed (parabolic inflow: the mean over the inflow), >= 0
  double angle_deg = 0.0;      // direction, from +x towards +y
  double pressure_pa = 101325.0;
  double temperature_k = 293.15;
};

// Which mesh groups get which condition. Every group of the mesh must appear exactly once.
struct BoundaryOptions {
  std::vector<std::string> farfield, inflow, outflow, wall, slip, symmetry;
  // Pairs of groups glued periodically: [left, right, bottom, top] glues left-right and
  // bottom-top.
  std::vector<std::string> periodic;
  InflowProfile inflow_profile = InflowProfile::kUniform;
  InflowImposes inflow_imposes = InflowImposes::kTemperature;
  double wall_temperature_k = 0;  // 0: adiabatic walls; > 0: isothermal at this temperature
  double relaxation_per_s = 0;    // inflow/outflow: 0 imposed (reflecting), > 0 non-reflecting
};

// Where the characteristic boundaries' outside state comes from: the free stream, or the 1D
// train-tunnel model of a `panto run` case (relative air speed, pressure and density at the
// pantograph, `flow.freestream` then only sets the reference scales).
enum class InflowSource { kFreestream, kTunnel };
const EnumNames<InflowSource>& InflowSourceNames();
struct InflowOptions {
  InflowSource source = InflowSource::kFreestream;
  std::string tunnel_case;     // a `panto run` case with run.inflow: tunnel
  double time_offset_s = 0.0;  // flow time 0 is this time of the passage
};

// Prescribed motion of the panhead's bodies (panhead meshes only): all fixed, or one body in
// harmonic plunge z = A sin(2 pi f t).
struct MotionOptions {
  std::string plunge_body = "none";  // none, strip_support, bracket or roof
  double amplitude_m = 0.0;
  double frequency_hz = 0.0;
  double rigid_radius_m = 0.02;  // the zone round each body that moves with it rigidly
};

struct FlowRunOptions {
  std::string name;               // "" = the case file's stem
  double dt_s = 1e-4;             // physical step (rk3: upper bound; the CFL limit may cut it)
  double end_time_s = 1e-2;       // > dt_s
  double statistics_start_s = 0;  // start of the window for summary statistics, < end_time_s
  std::vector<std::string> force_groups;  // "" = every wall group
  std::vector<double> probes_m;           // x0, y0, x1, y1, ...
  // Where along x the skin friction of the force groups is reported (a flat wall's stations).
  std::vector<double> skin_friction_x_m;
  double fields_every_s = 0;  // interval of VTU snapshots; 0 = the final field only
  // Flow time between the checkpoints `panto flow --resume` continues a stopped run from; 0: none.
  double checkpoint_every_s = 0;
  double reference_length_m = 1.0;    // coefficients and Strouhal number, > 0
  double reference_velocity_mps = 0;  // 0 = the free-stream speed
};

struct FlowCaseOptions {
  MeshOptions mesh;
  FlowOptions flow;  // gas, numerics, time; its reference is derived from the free stream
  FreestreamOptions freestream;
  BoundaryOptions boundary;
  InflowOptions inflow;
  MotionOptions motion;
  FlowRunOptions run;

  bool IsValid(std::string* error) const;
  // The reference scales from the free stream and the run's reference length and velocity.
  ReferenceOptions Reference() const;
};

void BindKeys(KeySchema& schema, FlowCaseOptions* options);

struct FlowCase : LoadedCaseFile {
  FlowCaseOptions options;
};

// Whether the case file at `path` is a flow case (its sections are `flow:` and perhaps the
// panhead geometry `panhead:`), to be run by `panto flow` rather than `panto run`. Throws
// panto::Error for an unreadable file or bad YAML.
bool IsFlowCaseFile(const std::string& path);

// Loads and validates a flow case file. Throws panto::Error with a one-line message.
FlowCase LoadFlowCase(const std::string& path, const std::vector<std::string>& overrides);

// The key reference for flow case files (a section of docs/case_reference.md).
std::string FlowCaseReferenceMarkdown();

// The boundary conditions of a case for `mesh` (throws if a group is missing or doubled). With
// `tunnel`, the outside states follow its inflow in time (from options.inflow.time_offset_s).
std::vector<BoundaryCondition> MakeBoundaryConditions(const FlowCaseOptions& options,
                                                      const Mesh& mesh,
                                                      const TunnelFlow* tunnel = nullptr);

}  // namespace panto::flow
