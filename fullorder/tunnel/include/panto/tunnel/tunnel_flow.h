// TunnelFlow: the air the pantograph meets, as a function of time along a passage.
//
// Every aerodynamic load model takes its inflow from here: in the open air the undisturbed
// atmosphere met at train speed (plus any head wind); inside a tunnel, later, the 1D
// train-tunnel model's pressure waves and annulus flow.
#pragma once

#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/keys.h"

namespace panto {

// The ambient air (eq. 9 closes it: rho = p / (R T)).
struct AirOptions {
  double pressure_pa = 101325.0;           // > 0
  double temperature_k = 288.15;           // > 0
  double gas_constant_j_per_kgk = 287.05;  // R of dry air, > 0
  double headwind_mps = 0.0;               // wind against the direction of travel (open air)

  double Density() const { return pressure_pa / (gas_constant_j_per_kgk * temperature_k); }
};

void BindKeys(KeySchema& schema, AirOptions* options);

class TunnelFlow {
 public:
  virtual ~TunnelFlow() = default;
  // The inflow at the pantograph at time t of the passage (t = 0 at the run's start).
  virtual InflowState InflowAt(double t_s) const = 0;
  virtual std::string name() const = 0;
  // Times where the inflow jumps (the pantograph passing a portal, from the open air into the
  // annulus), ascending: an integrator driven by it restarts there rather than stepping over.
  virtual std::vector<double> JumpTimes() const { return {}; }
};

// No tunnel: still air (or a steady head wind) at the ambient state.
class OpenAirFlow final : public TunnelFlow {
 public:
  OpenAirFlow(const AirOptions& air, double train_speed_mps);
  InflowState InflowAt(double t_s) const override;
  std::string name() const override { return "open_air"; }

 private:
  InflowState state_;
};

}  // namespace panto
