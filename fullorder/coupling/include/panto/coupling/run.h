// `panto run`: a case from its options to its run directory.
//
// Run directory (docs/file_formats.md): summary.json, timeseries.csv, psd.csv, phase.csv and
// PNG figures with their gnuplot scripts. Each file is written under a temporary name and
// renamed; summary.json is written last, and any old one is removed first, so a directory
// with a summary.json holds one whole run.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "panto/core/io.h"
#include "panto/coupling/case.h"
#include "panto/coupling/passage.h"
#include "panto/flow/flow_case.h"
#include "panto/vehicle/vertical_vehicle.h"

namespace panto {

struct RunResult {
  PassageSummary passage;
  PassageSeries series;
  nlohmann::json summary;             // what summary.json holds
  std::vector<std::string> warnings;  // e.g. figures skipped
};

// Builds the models of `c`, integrates the passage and, if `out_dir` is not empty, writes the
// run directory. Throws panto::Error for bad input found while building the models (a missing
// or short CSV file); a numerical failure is returned in result.passage (and summary.json
// says "status": "failed").
// With aero_model cfd the passage is the coupled full-order one (coupled_run.h): it also writes
// snapshots.h5 and checkpoints, and `resume` continues from out_dir/checkpoint.h5.
RunResult RunCase(const Case& c, const std::string& out_dir, bool progress = false,
                  bool resume = false);

// The pantograph model of the options (lumped chain or articulated linkage).
std::unique_ptr<Pantograph> MakePantograph(const PantographOptions& options);
// A parameter-set file (YAML) of an equivalent lumped chain.
std::string EquivalentLumpedYaml(const PantographOptions& equivalent, const std::string& case_name);

// The roof motion of a case's `carbody` section over the run: none, from a file, or from the
// vertical vehicle on a synthesised track (then `vehicle` and `roof` describe it).
struct RoofSource {
  std::unique_ptr<BaseExcitation> base;
  nlohmann::json info;  // for summary.json: model, and for a vehicle its counters and modes
  RoofSeries roof;      // vehicle only: the sampled roof motion
};
RoofSource MakeRoofSource(const Case& c);

// `panto track`: the track irregularity and the vehicle's roof motion alone. Writes
// irregularity.csv, irregularity_psd.csv, carbody.csv (reusable as carbody.model: file),
// summary.json and figures to `out_dir` (if not empty). Throws panto::Error if the case's
// carbody.model is not `vehicle`.
struct TrackResult {
  RoofSeries roof;
  nlohmann::json summary;
  std::vector<std::string> warnings;
};
TrackResult RunTrack(const Case& c, const std::string& out_dir);

// The air at the pantograph over the run: the open air, or the 1D train-tunnel flow (then
// `tunnel` holds the simulated passage).
struct InflowSource {
  std::unique_ptr<TunnelFlow> flow;
  nlohmann::json info;
};
InflowSource MakeInflowSource(const Case& c);
// The tunnel inflow of a flow case with flow.inflow.source: tunnel, from the `panto run` case
// it names (which must have run.inflow: tunnel); an empty source for a free-stream case.
InflowSource MakeFlowCaseInflow(const flow::FlowCase& c);

// `panto tunnel`: the train-tunnel flow alone. Writes tunnel.csv, summary.json and a figure of
// the pressure histories to `out_dir` (if not empty).
struct TunnelResult {
  TunnelSeries series;
  nlohmann::json summary;
  std::vector<std::string> warnings;
};
TunnelResult RunTunnel(const Case& c, const std::string& out_dir);

// The statistics of every signal, the EN 50367 check and the run's counters, as summary.json.
nlohmann::json MakeSummary(const Case& c, const PassageSeries& series,
                           const PassageSummary& passage);

// The run-directory protocol shared by `panto run`, `track`, `tunnel` and `flow`: Open
// (core/io.h) creates the directory and removes any old summary.json (a stale summary would
// vouch for a run that did not finish); Close writes the case as read and, last, summary.json
// with the warnings.
void CloseRunDirectory(const std::string& dir, const Case& c, nlohmann::json* summary,
                       const std::vector<std::string>& warnings);

// The first sample that counts for statistics and spectra (run.stats_skip_m).
size_t FirstStatisticsSample(const Case& c, const PassageSeries& series);

}  // namespace panto
