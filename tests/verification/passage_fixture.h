// Shared set-up for the verification tests: a passage with models chosen per test.
#pragma once

#include <memory>

#include "panto/aero/aero_load_model.h"
#include "panto/catenary/catenary.h"
#include "panto/coupling/passage.h"
#include "panto/multibody/base_excitation.h"
#include "panto/multibody/lumped_pantograph.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto::testing {

struct PassageFixture {
  PantographOptions pantograph;
  CatenaryOptions catenary;
  bool with_catenary = true;
  AirOptions air;
  std::unique_ptr<BaseExcitation> base = std::make_unique<FixedBase>();
  PassageOptions options;

  PassageFixture() {
    options.integrator.rel_tol = 1e-10;
    options.integrator.abs_tol = 1e-12;
  }

  // The DSA380 chain with every damper removed.
  static PantographOptions Undamped() {
    PantographOptions p;
    p.dampings_ns_per_m = {0.0, 0.0, 0.0};
    return p;
  }

  PassageSummary Run(PassageSeries* series) const {
    const LumpedPantograph p(pantograph);
    const Catenary c(catenary);
    const NoAeroLoads a;
    const OpenAirFlow inflow(air, options.speed_mps);
    return SimulatePassage({&p, with_catenary ? &c : nullptr, &a, base.get(), &inflow}, options,
                           series);
  }
};

// A catenary of constant stiffness without unevenness, with the given damping ratio c/k.
inline CatenaryOptions ConstantWire(double damping_per_stiffness_s) {
  CatenaryOptions c;
  c.stiffness_min_n_per_m = c.stiffness_max_n_per_m;
  c.unevenness_amplitude_m = 0.0;
  c.damping_per_stiffness_s = damping_per_stiffness_s;
  return c;
}

}  // namespace panto::testing
