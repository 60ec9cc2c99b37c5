// `panto flow`: a flow case run alone.
//
// The run directory holds forces.csv (force per unit span and coefficients on each force group,
// every step), probes.csv, steps.csv (inner iterations and residual drop per step),
// summary.json (mean, amplitude, max and min of each coefficient over the statistics window,
// the lift's frequency and Strouhal number, solver counters), fields_NNNN.vtu with fields.pvd
// (ParaView), fields.h5 (final conservative fields and mesh), mesh.msh and case.yaml.
#pragma once

#include <string>

#include "panto/cases/summary.h"
#include "panto/flow/flow_case.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto {

struct FlowRunResult {
  FlowRunSummary summary;
  bool ok() const { return summary.outcome.ok; }
};

// Meshes, runs and writes the run directory `out_dir`. `tunnel` is the inflow of a case with
// flow.inflow.source: tunnel (required then; cases/models.h MakeFlowCaseInflow builds it).
// Throws panto::Error on bad input (before anything is written); a step that fails (a
// non-physical state) ends the run with a failed outcome.
FlowRunResult RunFlowCase(const flow::FlowCase& c, const std::string& out_dir, bool progress,
                          const TunnelFlow* tunnel = nullptr);

}  // namespace panto
