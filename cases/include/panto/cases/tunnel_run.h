// `panto tunnel`: the 1D train-tunnel flow alone.
#pragma once

#include <string>

#include "panto/cases/case.h"
#include "panto/cases/summary.h"
#include "panto/tunnel/train_tunnel.h"

namespace panto {

struct TunnelResult {
  TunnelSeries series;
  TunnelRunSummary summary;
};

// Simulates the case's train through its tunnel and, if `out_dir` is not empty, writes
// tunnel.csv, summary.json and a figure of the pressure histories there. Throws panto::Error
// if the case's run.inflow is not `tunnel`.
TunnelResult RunTunnel(const Case& c, const std::string& out_dir);

}  // namespace panto
