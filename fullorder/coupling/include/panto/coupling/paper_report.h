// `panto report`: the paper's Tables 2-5 (lift per body, contact force, strip displacement and
// acceleration in the tunnel) beside the statistics of panto's runs, with the difference
// columns computed as the paper computes them: (row - base) / base in per cent, the base being
// the 360 km/h run without car-body vibration.
#pragma once

#include <string>
#include <vector>

namespace panto {

// One run directory's summary.json, placed among the paper's rows.
struct ReportRun {
  std::string dir, case_name, aero_model, inflow;
  double speed_kmh = 0;
  bool vibration = false;  // carbody.model: vehicle
  std::string row;         // the paper's row key: no_disp_360, disp_360, no_disp_420, disp_420
};

// Reads DIR/summary.json. Throws panto::Error naming the directory if it is missing, not a
// finished run, or at a speed that is not one of the paper's (360, 420 km/h).
ReportRun ReadReportRun(const std::string& dir);

// The report in Markdown for the given run directories (at most one per paper row). The
// paper's lift is shown in panto's convention, uplift positive: the paper counts uplift as
// negative, so its max and min swap and its means change sign.
std::string PaperComparisonReport(const std::vector<std::string>& run_dirs);

}  // namespace panto
