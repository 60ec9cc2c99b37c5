// `panto run`: a case from its options to its run directory.
//
// Run directory (docs/file_formats.md): summary.json, timeseries.csv, psd.csv, phase.csv and
// PNG figures with their gnuplot scripts; with a windowed aerodynamic model also snapshots.h5
// and, while it runs, checkpoint.h5. Each file is written under a temporary name and renamed;
// summary.json is written last, and any old one is removed first, so a directory with a
// summary.json holds one whole run.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "panto/cases/case.h"
#include "panto/cases/models.h"
#include "panto/cases/summary.h"
#include "panto/core/snapshots.h"
#include "panto/coupling/passage.h"

namespace panto {

struct RunResult {
  RunSummary summary;
  PassageSeries series;
};

// What a passage takes from the run, car-body, tunnel, train and air sections alone: the roof
// motion and the air at the pantograph. Built once, one serves every run of cases that differ
// only in other sections (a calibration's pantograph, catenary or aerodynamic coefficients),
// read-only, from any number of threads.
struct PassageInputs {
  RoofSource roof;
  InflowSource inflow;
  // The roof's or the inflow's numerical failure ("" when both were built).
  std::string failure() const;
};
// `pressure_field`: the tunnel flow records its position-time pressure field (a run that writes
// its directory draws it; sweeps and calibrations do not).
std::shared_ptr<const PassageInputs> BuildPassageInputs(const Case& c, bool pressure_field = false);
// Whether a case key can change PassageInputs (its section is one of those above).
bool PassageInputsDependOn(const std::string& key);

// Builds the models of `c` (on `inputs` when given: built for a case that differs from `c` in
// no key PassageInputsDependOn), integrates the passage and, if `out_dir` is not empty, writes
// the run directory. Throws panto::Error for bad input found while building the models (a missing
// or short CSV file, a flow case without a panhead mesh); a numerical failure is returned in
// result.summary.outcome (and summary.json says "status": "failed"). With a windowed model
// (aero_model cfd) the run also writes snapshots.h5 and checkpoints, and `resume` continues
// from out_dir/checkpoint.h5.
RunResult RunCase(const Case& c, const std::string& out_dir, bool progress = false,
                  bool resume = false, std::shared_ptr<const PassageInputs> inputs = nullptr);

// What `panto run` checks before integrating, without integrating: the pantograph and the
// catenary built, every file the case names read and parsed with its columns (roof motion,
// prescribed loads, the track's spectrum table, the surrogate), the instantaneous load model
// built. Throws panto::Error as `run` would. (The vehicle's, the tunnel flow's and a windowed
// model's own runs are left to `run`: they are simulations, not checks.)
void ValidateRunInputs(const Case& c);

// The run's statistics by name, as sweep.csv's columns and calibration files name them:
// contact_force_{mean,std,max,min,stat_max,stat_min}, loss_of_contact_percent, en50367_*
// (the verdict NaN for a failed run), lift_{strip_support,bracket,panhead}_{mean,std},
// strip_displacement_{mean,std,max,min}, tunnel_* (tunnel runs), u_rel_max_mps, warnings.
// A statistic the run has not (no samples, no tunnel) is absent.
std::map<std::string, double> RunStatistics(const RunResult& result);

// The statistics of every signal, the EN 50367 check and the integrator's counters of a
// passage of `c`.
RunSummary SummarizePassage(const Case& c, const PassageSeries& series,
                            const PassageSummary& passage);

// snapshots.h5's description of the run it came from: the case as written, its name, the code
// version and /meta/parameters (speed, tunnel and train sizes, the window, the model's own).
void DescribeSnapshots(const Case& c, const WindowedAeroLoadModel& model, SnapshotSet* set);

// The first sample that counts for statistics and spectra (run.stats_skip_m).
size_t FirstStatisticsSample(const Case& c, const PassageSeries& series);

// The case file, its source and overrides a checkpoint was written for (for `--resume`), and
// every key's effective value then (empty in a checkpoint from before they were kept).
struct CheckpointCase {
  std::string path, source, text, effective;
  std::vector<std::string> overrides;
  double time_s = 0;
};
CheckpointCase ReadCheckpointCase(const std::string& dir);
// Throws panto::Error naming the first key whose effective value differs between `saved` and
// the case as it loads `now` (the file, what it includes, the overrides). A checkpoint without
// effective values needs the case file's text unchanged instead.
void CheckCaseUnchanged(const CheckpointCase& saved, const LoadedCaseFile& now);

}  // namespace panto
