// The lumped pantograph: a chain of N bodies, eq. 1 for each,
//
//   m_i y_i'' + c_i (y_i' - y_{i+1}') + k_i (y_i - y_{i+1})
//             - c_{i-1} (y_{i-1}' - y_i') - k_{i-1} (y_{i-1} - y_i) = F_i,
//
// body 0 on top carrying the contact strip (F_0 includes -F_n, the catenary pushing down), body
// N-1 linked to the roof (y_N = roof displacement), the static uplift F0 on one body and the
// aerodynamic lift on the bodies that carry each aerodynamic body. Gravity is not modelled: as
// in EN 50318 reference models the static uplift is the net upward force at the working height.
//
// Defaults: the DSA380 three-mass values of reference/pantograph.md. The state vector is
// [y_0 .. y_{N-1}, v_0 .. v_{N-1}] (m, m/s; y up, measured from the wire's unloaded height for
// body 0).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/keys.h"
#include "panto/multibody/pantograph.h"
#include "panto/multibody/pantograph_options.h"

namespace panto {

class LumpedPantograph final : public Pantograph {
 public:
  // Throws panto::Error if !options.IsValid().
  explicit LumpedPantograph(const PantographOptions& options);

  // Pantograph
  std::string name() const override { return "lumped"; }
  int num_bodies() const override { return n_; }
  int state_size() const override { return 2 * n_; }
  double StripHeight(const double* state, const RoofMotion&) const override { return state[0]; }
  double StripVelocity(const double* state, const RoofMotion&) const override { return state[n_]; }
  double StripAcceleration(const double*, const double* derivative,
                           const RoofMotion&) const override {
    return derivative[n_];
  }
  AeroKinematics AeroKinematicsOf(const double* state, const RoofMotion&) const override {
    return AeroKinematicsOf(state);
  }
  void Derivatives(double t, const double* state, double contact_force_n, AeroForces* aero,
                   const RoofMotion& roof, const InflowState& inflow,
                   double* derivative) const override;
  std::vector<double> StaticState(double contact_stiffness_n_per_m, double w0_m,
                                  const AeroForces& aero, const RoofMotion& roof,
                                  const InflowState& inflow) const override;
  const PantographOptions& options() const { return options_; }

  // Accelerations (size num_bodies) for the state, the contact force on body 0 (N, pushing
  // down), the aerodynamic lift and the roof motion. Allocation-free.
  void Accelerations(const double* state, double contact_force_n, const AeroForces& aero,
                     const RoofMotion& roof, double* accelerations) const;

  // Where each aerodynamic body is and how fast it moves.
  AeroKinematics AeroKinematicsOf(const double* state) const;

  struct Equilibrium {
    std::vector<double> y_m;  // body positions
    double contact_force_n = 0.0;
    bool in_contact = false;
  };
  // Static equilibrium against the catenary taken as a spring of stiffness `contact_stiffness`
  // with its rest height at `w0_m`; if the strip would pull the wire down (no contact), the
  // equilibrium of the free pantograph (its upper stop is not modelled) is returned.
  Equilibrium StaticEquilibrium(double contact_stiffness_n_per_m, double w0_m,
                                const AeroForces& aero, double roof_z_m) const;

  // Undamped natural frequencies (Hz, ascending) on a fixed base, with a contact spring of
  // stiffness `contact_stiffness` on body 0 (0 for the free pantograph), and the mode shapes
  // (columns, mass-normalised).
  std::vector<double> NaturalFrequenciesHz(
      double contact_stiffness_n_per_m, std::vector<std::vector<double>>* shapes = nullptr) const;

  // Kinetic energy plus the potential of the chain's springs and of the uplift force F0 (taken
  // as a constant force, potential -F0 y). Without damping, contact and forcing it is conserved.
  double MechanicalEnergy(const double* state, const RoofMotion& roof) const;

 private:
  PantographOptions options_;
  int n_;
  std::vector<double> inverse_mass_;
};

}  // namespace panto
