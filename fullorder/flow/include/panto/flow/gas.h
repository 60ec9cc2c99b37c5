// The perfect gas of eq. 9 and the transport laws of eqs. 5-7.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "panto/core/keys.h"

namespace panto::flow {

// Conservative variables (rho, rho u, rho v, rho E) and primitive ones (rho, u, v, p).
using State = Eigen::Vector4d;

enum class ViscosityLaw { kConstant, kSutherland };
const EnumNames<ViscosityLaw>& ViscosityLawNames();

struct GasOptions {
  double gamma = 1.4;                       // ratio of specific heats, > 1
  double gas_constant_j_per_kg_k = 287.05;  // R of eq. 9, > 0
  double prandtl = 0.72;                    // > 0; heat conductivity k = mu cp / Pr
  ViscosityLaw viscosity_law = ViscosityLaw::kSutherland;
  // Constant law: the viscosity. Sutherland: its value at sutherland_reference_k.
  // 0 gives the Euler equations (no viscous or heat fluxes); negative is refused.
  double viscosity_pa_s = 1.716e-5;
  double sutherland_reference_k = 273.15;  // > 0
  double sutherland_constant_k = 110.4;    // S of Sutherland's law, >= 0

  bool IsValid(std::string* error) const;
  bool viscous() const { return viscosity_pa_s > 0; }
  double cp() const { return gamma * gas_constant_j_per_kg_k / (gamma - 1); }
  // Dynamic viscosity (Pa s) at temperature `t_k`.
  double Viscosity(double t_k) const {
    if (viscosity_law == ViscosityLaw::kConstant) return viscosity_pa_s;
    const double ratio = t_k / sutherland_reference_k;
    return viscosity_pa_s * ratio * std::sqrt(ratio) *
           (sutherland_reference_k + sutherland_constant_k) / (t_k + sutherland_constant_k);
  }
};

void BindKeys(KeySchema& schema, GasOptions* options, const std::string& prefix);

inline State ToConservative(const State& w, double gamma) {
  return {w[0], w[0] * w[1], w[0] * w[2],
          w[3] / (gamma - 1) + 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2])};
}
inline State ToPrimitive(const State& u, double gamma) {
  const double rho = u[0], vx = u[1] / rho, vy = u[2] / rho;
  return {rho, vx, vy, (gamma - 1) * (u[3] - 0.5 * rho * (vx * vx + vy * vy))};
}
// Primitive state from density, velocity and temperature.
inline State PrimitiveFromTemperature(double rho, double u, double v, double t_k, double r) {
  return {rho, u, v, rho * r * t_k};
}

}  // namespace panto::flow
