// Pantograph: what the passage driver needs of any pantograph model (the lumped chain, the
// articulated linkage). The state layout is the model's own; the driver reads the contact
// strip through this interface only.
#pragma once

#include <string>
#include <vector>

#include "panto/core/aero.h"

namespace panto {

class Pantograph {
 public:
  virtual ~Pantograph() = default;
  virtual std::string name() const = 0;
  virtual int state_size() const = 0;
  // Number of bodies (for reports).
  virtual int num_bodies() const = 0;

  // The contact strip's height u_s (m, up, from the wire's unloaded height) and its rate; a
  // model whose coordinates are relative to the roof adds the roof's motion.
  virtual double StripHeight(const double* state, const RoofMotion& roof) const = 0;
  virtual double StripVelocity(const double* state, const RoofMotion& roof) const = 0;
  virtual double StripAcceleration(const double* state, const double* derivative,
                                   const RoofMotion& roof) const = 0;
  // Where each aerodynamic body is and how fast it moves.
  virtual AeroKinematics AeroKinematicsOf(const double* state, const RoofMotion& roof) const = 0;

  // d state / dt for the contact force on the strip (N, pushing down), the aerodynamic loads
  // of the AeroLoadModel, the roof motion and the inflow. A model that computes some loads
  // itself (the articulated model's arms, by strip theory) writes them into `aero`, so the
  // outputs report what acted. Allocation-free.
  virtual void Derivatives(double t, const double* state, double contact_force_n, AeroForces* aero,
                           const RoofMotion& roof, const InflowState& inflow,
                           double* derivative) const = 0;

  // The state at rest in static equilibrium against the wire taken as a spring of stiffness
  // `contact_stiffness` whose rest height is `w0_m`, under the given loads.
  virtual std::vector<double> StaticState(double contact_stiffness_n_per_m, double w0_m,
                                          const AeroForces& aero, const RoofMotion& roof,
                                          const InflowState& inflow) const = 0;
};

}  // namespace panto
