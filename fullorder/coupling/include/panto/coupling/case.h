// A whole case: every section's options, bound to their keys, loaded from a case file.
#pragma once

#include <string>
#include <vector>

#include "panto/aero/aero_load_model.h"
#include "panto/catenary/catenary.h"
#include "panto/core/case_file.h"
#include "panto/core/cvode.h"
#include "panto/core/keys.h"
#include "panto/core/spectrum.h"
#include "panto/coupling/coupling_driver.h"
#include "panto/multibody/base_excitation.h"
#include "panto/multibody/lumped_pantograph.h"
#include "panto/tunnel/train_tunnel.h"
#include "panto/tunnel/tunnel_flow.h"
#include "panto/vehicle/carbody.h"

namespace panto {

enum class InflowKind { kOpenAir, kTunnel };
const EnumNames<InflowKind>& InflowNames();

struct RunOptions {
  std::string name;               // case name in outputs; "" = the case file's stem
  double speed_mps = 100.0;       // train speed (360 km/h), > 0
  double distance_m = 800.0;      // length of line run, > 0
  double start_position_m = 0.0;  // strip position along the line at t = 0
  double output_dt_s = 5e-4;      // sampling interval of the outputs, > 0
  double stats_skip_m = 0.0;      // leading stretch left out of statistics and spectra, >= 0
  AeroModelKind aero_model = AeroModelKind::kNone;
  InflowKind inflow = InflowKind::kOpenAir;  // where the air at the pantograph comes from
  CvodeOptions integrator;

  double duration_s() const { return distance_m / speed_mps; }
};

struct OutputOptions {
  WelchOptions psd;
  bool figures = true;  // PNG figures through gnuplot
};

// The full-order coupling of `run.aero_model: cfd`: the flow of a flow case around the panhead
// and the pantograph, advanced together window by window.
struct CouplingCaseOptions {
  CouplingOptions driver;
  // The flow case (a `panto flow` case file with a panhead mesh) whose mesh, numerics,
  // boundaries and time step (flow.time.dt_s) the coupled flow uses; its inflow, motion and
  // end time are the run's.
  std::string flow_case;
  std::vector<std::string> flow_overrides;  // "key=value" applied to the flow case
  double warmup_s = 0.02;       // flow alone, bodies fixed, before t = 0 (impulsive start), >= 0
  int checkpoint_every = 1000;  // windows between checkpoints (checkpoint.h5); 0: none
  int fields_every = 0;         // windows between flow fields in snapshots.h5; 0: none
};

struct CaseOptions {
  RunOptions run;
  AirOptions air;
  TunnelOptions tunnel;
  TrainOptions train;
  PantographOptions pantograph;
  CatenaryOptions catenary;
  CarbodyOptions carbody;
  AeroOptions aero;
  CouplingCaseOptions coupling;
  OutputOptions output;

  // Cross-section checks (each section's own IsValid, and those between sections).
  bool IsValid(std::string* error) const;
};

// Binds every key of `options` into `schema` (the one place the case's keys are declared).
void BindKeys(KeySchema& schema, CaseOptions* options);

// A loaded and validated case: what LoadedCaseFile keeps (name, source, text as written,
// overrides, every key's effective value, one per line) and the options.
struct Case : LoadedCaseFile {
  CaseOptions options;
};

// Loads `path` ("" = the built-in default case), applies `overrides` ("key=value") and
// validates. Throws panto::Error with a one-line message on any bad input.
Case LoadCase(const std::string& path, const std::vector<std::string>& overrides);

// The name of the built-in default case (data/cases/<name>.yaml).
inline constexpr const char* kDefaultCase = "open_air_360_quasi_steady";

// The key reference page (docs/case_reference.md).
std::string CaseReferenceMarkdown();

}  // namespace panto
