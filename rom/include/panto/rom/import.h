// Force histories from another solver as training data: a CSV turned into a snapshot set
// (`panto snapshots import`), so that any code's runs can train a surrogate.
//
// The layout (docs/file_formats.md, "Imported snapshots"): a header line, then one row per
// sample, '#' lines are comments. Columns by name, SI units:
//   time_s                                  required, increasing
//   u_rel_mps, rho_kgm3                     required: the air at the panhead
//   w_strip_support_mps, w_bracket_mps      required: the bodies' vertical velocities
//   lift_strip_support_n, lift_bracket_n    required: the lift on each body (N, up)
//   p_pa                                    optional (default 101325)
//   z_strip_support_m, z_bracket_m          optional (default: the velocities integrated)
//   z_roof_m, w_roof_mps                    optional (default 0)
//   drag_strip_support_n, drag_bracket_n    optional
// lift_panhead_n (and drag_panhead_n) are their sums. Any other column is refused.
#pragma once

#include <string>

#include "panto/core/snapshots.h"

namespace panto::rom {

// Throws panto::Error naming the file and the column (missing, unknown, not increasing).
SnapshotSet ImportSnapshotCsv(const std::string& csv_path, const std::string& case_name);

}  // namespace panto::rom
