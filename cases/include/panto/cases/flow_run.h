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
//
// With flow.output.checkpoint_every_s > 0 the run keeps OUT_DIR/.partial/checkpoint.h5 (the
// flow, the series and the steps' log so far) until it ends. `resume` continues a run that was
// stopped from it: same case, same outputs, the series whole. Its steps are those of the
// uninterrupted run bit for bit, except that a sparse_lu preconditioner is factorised afresh at
// the resume (factorise_every > 1 reuses it across steps) and a step's first inner iteration
// after it sees a limiter recomputed rather than kept (freeze_limiter_after with
// extrapolate_guess): such runs agree to within their inner tolerance, not bit for bit.
FlowRunResult RunFlowCase(const flow::FlowCase& c, const std::string& out_dir, bool progress,
                          const TunnelFlow* tunnel = nullptr, bool resume = false);

}  // namespace panto
