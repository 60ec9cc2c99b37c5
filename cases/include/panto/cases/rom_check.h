// `panto rom check`: a surrogate against the full-order runs it should reproduce. Each run
// directory's case is rerun with `run.aero_model: rom` (same case file, same overrides, same
// seed) and the statistics the surrogate is for are compared with the full order's, each with
// its tolerance (docs/rom.md): the contact force's mean (3 %), std, max and min (10 %), each
// body's mean lift (5 % or 10 N, the larger) and std (15 %), the strip displacement's std
// (10 %) and the dominant frequencies of the lifts and the contact force (3 %). A `panto
// excite` run is checked without a pantograph: the surrogate driven by the run's recorded air
// and motion, each body's lift mean, std and dominant frequency against the flow's.
#pragma once

#include <string>
#include <vector>

#include "panto/cases/summary.h"

namespace panto {

// Reruns and compares; writes into `out_dir` one folder per run (the surrogate's run
// directory), the overlay figures (<run>_overlay.png: contact force and lifts along the line,
// their PSDs), rom_check.json and rom_check.md. Throws panto::Error for a directory that is not
// a finished panto run (no summary.json, no timeseries.csv, a failed run).
// With `from_m` >= 0 both sides' statistics are taken from that position on the line (m)
// instead of each run's own statistics stretch: a full-order run still settling from its start
// past its run.stats_skip_m is compared over the stretch where it has settled. Throws
// panto::Error when `from_m` leaves fewer than two samples of a run.
// With `seeds` > 1 each run is rerun (a forced-motion run's record replayed) with that many
// seeds of the surrogate's slow band (the file's, then the next ones): each row's surrogate
// value is their mean and its rom_std their standard deviation, the surrogate's own
// run-to-run spread.
RomCheckSummary CheckSurrogate(const std::string& model_file,
                               const std::vector<std::string>& run_dirs, const std::string& out_dir,
                               double from_m = -1.0, int seeds = 1);

// The report as Markdown (a table per run).
std::string RomCheckMarkdown(const RomCheckSummary& s);

}  // namespace panto
