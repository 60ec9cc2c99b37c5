// `panto excite`: a windowed aerodynamic model under prescribed panhead motion
// (panto/cases/excitation.h), the training runs of the surrogates.
#pragma once

#include <string>

#include "panto/cases/case.h"
#include "panto/cases/summary.h"

namespace panto {

// `panto excite`: runs the case's windowed model under the prescribed motion; writes
// snapshots.h5, excitation.csv (every window: time, inputs, outputs) and summary.json to
// `out_dir`. Throws panto::Error for a case whose model is not windowed.
ExcitationSummary RunExcitation(const Case& c, const std::string& out_dir, bool progress);

}  // namespace panto
