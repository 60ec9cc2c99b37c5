// The measurements behind the earlier models' rungs of the verification ladder (`panto
// verify`): each runs one model against a known answer and returns what it measured. The
// ladder judges them (verification.h); the test suite asserts the same functions, so the two
// cannot drift apart.
#pragma once

#include <vector>

#include "panto/flow/flow_solver.h"

namespace panto {

// The quasi-1D finite volumes of the tunnel model (MUSCL-HLLC, van Leer) on Sod's shock tube
// over [0, 1] with `cells` cells at t = 0.2: L1 density error against the exact solution.
double Quasi1dSodL1(int cells);

// The DSA380 chain on a fixed base, free of the wire, undamped and without uplift, released
// from rest in mode `mode` (0, 1, 2; 1 cm on its largest component): the frequency of its
// zero crossings over ten periods, and the eigen-solve's.
struct ModeFrequency {
  double simulated_hz = 0, eigen_hz = 0;
};
ModeFrequency PantographModeFrequency(int mode);

// The DSA380 chain pressed on a wire of constant stiffness (7000 N/m, damping 0.01 s k, no
// unevenness), started 5 mm off equilibrium, after 20 s: the contact force, and the static
// uplift less the roof spring's share k3 y3 that it must settle on.
struct SteadyContact {
  double contact_force_n = 0, expected_n = 0, initial_force_n = 0;
};
SteadyContact SteadyContactOnAConstantWire();

// The articulated pantograph's static uplift against strip height at seven lower-arm angles
// (working angle -0.15 ... +0.15 rad): the model's, and the one from virtual work on the
// joints' positions alone (central differences of 1e-6 rad, no Jacobian of the model).
struct UpliftPoint {
  double strip_height_m = 0, model_n = 0, virtual_work_n = 0;
};
std::vector<UpliftPoint> ArticulatedStaticCharacteristic();

namespace flow {

// Non-dimensional air for the exact solutions: R = 1 (so T = p / rho), gamma = 1.4, constant
// viscosity `viscosity`, reference state rho = u = 1.
FlowOptions NonDimensionalAir(double viscosity);

// Least-squares slope of log(error) against log(h): the observed order over all meshes.
double FittedOrder(const std::vector<double>& h, const std::vector<double>& error);

// Shu's isentropic vortex (strength 5) in a 10 x 10 periodic box carried once round by (1, 1)
// with RK3 and no limiter, on n x n quadrilaterals or triangles: the L1 density error.
double IsentropicVortexL1(int n, bool triangles);

// Compressible Couette flow between isothermal walls (the top one sliding at 0.5, mu = 0.05,
// non-dimensional air) on n cells across: the largest temperature error as a fraction of the
// viscous heating's rise, and the largest velocity error as a fraction of the wall's speed.
struct CouetteError {
  double temperature = 0, velocity = 0;
};
CouetteError CompressibleCouetteError(int n, bool triangles);

}  // namespace flow
}  // namespace panto
