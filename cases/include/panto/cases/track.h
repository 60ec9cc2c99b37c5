// `panto track`: the track irregularity and the vehicle's roof motion alone.
#pragma once

#include <string>

#include "panto/cases/case.h"
#include "panto/cases/summary.h"
#include "panto/vehicle/vertical_vehicle.h"

namespace panto {

struct TrackResult {
  RoofSeries roof;
  TrackSummary summary;
};

// Simulates the case's vehicle on its track and, if `out_dir` is not empty, writes
// irregularity.csv, irregularity_psd.csv, carbody.csv (reusable as carbody.model: file),
// summary.json and figures there. Throws panto::Error if the case's carbody.model is not
// `vehicle`.
TrackResult RunTrack(const Case& c, const std::string& out_dir);

}  // namespace panto
