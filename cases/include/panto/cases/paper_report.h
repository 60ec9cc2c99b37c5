// `panto report`: the paper's Table 1 (contact force in the open air at 360 km/h, with its
// errors against the fitted measurement and the EN 50367 limits) and Tables 2-5 (lift per body,
// contact force, strip displacement and acceleration in the tunnel) beside the statistics of
// panto's runs, with the difference columns computed as the paper computes them: (row - base) /
// base in per cent, the base being the 360 km/h run without car-body vibration; and, for the
// tunnel runs, Figures 7-8 as the paper's text describes them: the spectra's peak frequencies
// and the phase diagram's ranges (from DIR/psd.csv and DIR/phase.csv, "-" where absent).
#pragma once

#include <string>
#include <vector>

namespace panto {

// The report in Markdown for the given run directories (each DIR/summary.json of a finished
// run; at most one per paper row). Open-air runs (run.inflow open_air, 360 km/h) are Table 1's
// rows by their aero model: cfd the two-way coupling, prescribed the wind loads as known loads,
// none the run without wind loads. Other runs are Tables 2-5's rows by speed, 360 or 420 km/h,
// and by car body, carbody.model vehicle being the paper's "train disp". The paper's lift is
// shown in panto's convention, uplift positive: the paper counts uplift as negative, so its max
// and min swap and its means change sign. Throws panto::Error naming the directory for a
// missing or failed run, a speed the paper did not run, an open-air run that is none of
// Table 1's rows, or two runs of one row.
std::string PaperComparisonReport(const std::vector<std::string>& run_dirs);

}  // namespace panto
