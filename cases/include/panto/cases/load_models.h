// The aerodynamic load models a case can name in run.aero_model: every library's, registered
// once (fullorder/aero: none, prescribed, quasi_steady; fullorder/flow: cfd), and any a
// program adds itself before it loads a case (a test's toy model, a plug-in).
#pragma once

#include "panto/core/load_models.h"

namespace panto {

// The registry, filled with the libraries' models on first use. Not thread-safe while being
// added to: register before running cases in parallel.
LoadModelRegistry& LoadModels();

}  // namespace panto
