// sweep.csv and the sweep's figures (private to cases/: panto/cases/sweep.h is the interface).
#pragma once

#include <string>
#include <vector>

#include "panto/cases/sweep.h"

namespace panto {

// sweep.csv: the header, then one line per row in point order (atomic).
void WriteSweepCsv(const std::string& path, const SweepSpec& spec,
                   const std::vector<SweepRow>& rows);

// The figures of the sweep directory: one axis, lines.png (the contact force's mean with
// mean +- 3 sigma and the EN 50367 limit, its std with the limit, the EN 50367 margin, the
// tunnel's largest pressure change); two axes (or the first two of a hypercube), a map per
// quantity (map_<column>.png), the full-order check's points ringed. Returns the warnings
// (gnuplot missing, more than two grid axes).
std::vector<std::string> WriteSweepFigures(const std::string& dir, const SweepSpec& spec,
                                           const std::vector<SweepRow>& rows,
                                           const std::vector<size_t>& check_points = {});

}  // namespace panto
