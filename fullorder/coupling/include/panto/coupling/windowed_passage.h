// A passage with a windowed aerodynamic model (`cfd`, or any WindowedAeroLoadModel): the model
// (fed by the run's inflow, its bodies moving with the pantograph and the roof) and the
// pantograph on the catenary (its base on the roof), advanced together by the CouplingDriver
// window by window.
//
// The model first brings itself to t = 0 (WindowedAeroLoadModel::Start: the flow's warm-up);
// the pantograph then starts in static equilibrium under its forces. Every window's end is a
// sample of the snapshot set. Every `checkpoint_every` windows the whole state goes to the
// checkpoint file (the model's own state, the pantograph's, the driver's, the series and the
// snapshots so far, each by name), from which a resumed run continues to the same time series
// as an uninterrupted one.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/snapshots.h"
#include "panto/coupling/coupling_driver.h"
#include "panto/coupling/passage.h"

namespace panto {

struct WindowedPassageOptions {
  CouplingOptions driver;
  int checkpoint_every = 1000;  // windows between checkpoints; 0: none
  std::string checkpoint_path;  // "" = no checkpoints
  bool resume = false;          // continue from checkpoint_path
  // Strings kept in the checkpoint's /meta (the case a resume must continue), by name.
  std::vector<std::pair<std::string, std::string>> checkpoint_meta;
  bool progress = false;  // a progress line on stderr
};

struct WindowedPassageSummary {
  PassageSummary passage;  // the pantograph's, with the run's termination
  CouplingCounters coupling;
  std::vector<ModelCounter> model;    // the aerodynamic model's counters
  std::vector<std::string> warnings;  // the aerodynamic model's
  AeroForces initial_forces;          // the model's forces at t = 0
  bool resumed = false;
  double resumed_from_s = 0;
  double windows_per_s = 0;  // windows of this invocation per second of wall time
};

// Runs the passage of `models` (models.aero is not used: `model` gives the loads). `snapshots`
// receives one sample per window (inputs: inflow, body and roof motion; outputs: the model's).
// A failure of the model or of the pantograph's integrator ends the run (summary.passage says
// where and why; the series ends at the last accepted window) and leaves the last checkpoint in
// place. Throws panto::Error for an unreadable checkpoint or one of another model.
WindowedPassageSummary RunWindowedPassage(WindowedAeroLoadModel* model, const PassageModels& models,
                                          const PassageOptions& options,
                                          const WindowedPassageOptions& windowed,
                                          PassageSeries* series, SnapshotSet* snapshots);

// A string of a checkpoint's /meta (for `--resume`: which case, which overrides).
std::string ReadCheckpointMeta(const std::string& checkpoint_path, const std::string& name);
double CheckpointTime(const std::string& checkpoint_path);

}  // namespace panto
