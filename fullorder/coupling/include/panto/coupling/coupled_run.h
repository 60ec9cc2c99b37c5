// The full-order passage of `run.aero_model: cfd`: the panhead's 2D flow (fed by the inflow of
// the run, its bodies moving with the pantograph and the roof) and the pantograph on the
// catenary (its base on the roof), advanced together by the CouplingDriver window by window.
//
// Before t = 0 the flow runs alone for coupling.warmup_s with the bodies fixed, past its
// impulsive start; the pantograph then starts in static equilibrium under the flow's forces.
// Every window's end is a sample of snapshots.h5. Every coupling.checkpoint_every windows the
// whole state goes to checkpoint.h5 (flow, pantograph, driver, the series so far), from which
// `panto run --resume DIR` continues to the same time series as an uninterrupted run.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "panto/core/snapshots.h"
#include "panto/coupling/case.h"
#include "panto/coupling/passage.h"
#include "panto/flow/flow_case.h"

namespace panto {

struct CoupledPassageResult {
  PassageSummary passage;
  nlohmann::json coupling;  // mode, windows, iterations, windows at the cap, flow counters
  SnapshotSet snapshots;
  bool resumed = false;
  double resumed_from_s = 0;
};

// Runs the coupled passage of `c` on the given pantograph, catenary, roof and inflow
// (models.aero is not used: the flow gives the loads). With `checkpoint_dir`, checkpoints go
// to checkpoint_dir/checkpoint.h5; with `resume`, the run continues from that file. A flow
// failure or an integrator failure ends the run (result.passage says where and why) and leaves
// the last checkpoint in place. Throws panto::Error on bad input (the flow case).
CoupledPassageResult RunCoupledPassage(const Case& c, const PassageModels& models,
                                       const PassageOptions& options, PassageSeries* series,
                                       const std::string& checkpoint_dir, bool resume,
                                       bool progress);

// The flow case of a coupled case (coupling.flow_case with coupling.flow_overrides), checked
// (a panhead mesh, dual-time BDF2, a flow step no longer than the window) and with its
// reference state set to the run's inflow at t = 0. Throws panto::Error naming the key.
flow::FlowCaseOptions CoupledFlowOptions(const Case& c, const InflowState& inflow0);

// The case file, its source and overrides a checkpoint was written for (for `--resume`).
struct CheckpointCase {
  std::string source, text;
  std::vector<std::string> overrides;
  double time_s = 0;
};
CheckpointCase ReadCheckpointCase(const std::string& dir);

}  // namespace panto
