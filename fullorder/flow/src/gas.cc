#include "panto/flow/gas.h"

namespace panto::flow {

const EnumNames<ViscosityLaw>& ViscosityLawNames() {
  static const EnumNames<ViscosityLaw> names = {{ViscosityLaw::kConstant, "constant"},
                                                {ViscosityLaw::kSutherland, "sutherland"}};
  return names;
}

bool GasOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error) *error = text;
    return false;
  };
  if (!(gamma > 1)) return fail("flow.gas.gamma = " + FormatReal(gamma) + ": must be > 1");
  if (!(gas_constant_j_per_kg_k > 0))
    return fail("flow.gas.gas_constant_j_per_kg_k = " + FormatReal(gas_constant_j_per_kg_k) +
                ": must be > 0");
  if (!(prandtl > 0)) return fail("flow.gas.prandtl = " + FormatReal(prandtl) + ": must be > 0");
  if (!(viscosity_pa_s >= 0))
    return fail("flow.gas.viscosity_pa_s = " + FormatReal(viscosity_pa_s) +
                ": must be >= 0 (0 gives inviscid flow)");
  if (!(sutherland_reference_k > 0) || !(sutherland_constant_k >= 0))
    return fail("flow.gas: Sutherland's reference temperature must be > 0 and its constant >= 0");
  return true;
}

void BindKeys(KeySchema& schema, GasOptions* o, const std::string& p) {
  schema.Real(p + "gamma", &o->gamma, "", Range{1.0, 5.0, true, false},
              "ratio of specific heats (eq. 9)");
  schema.Real(p + "gas_constant_j_per_kg_k", &o->gas_constant_j_per_kg_k, "J/(kg K)",
              Range::Positive(), "specific gas constant R (eq. 9)");
  schema.Real(p + "prandtl", &o->prandtl, "", Range::Positive(),
              "Prandtl number: heat conductivity k = mu cp / Pr (eq. 7)");
  schema.Choice(p + "viscosity_law", &o->viscosity_law, ViscosityLawNames(),
                "viscosity against temperature: constant, or Sutherland's law");
  schema.Real(p + "viscosity_pa_s", &o->viscosity_pa_s, "Pa s", Range::NonNegative(),
              "dynamic viscosity (Sutherland: at the reference temperature); 0 = inviscid");
  schema.Real(p + "sutherland_reference_k", &o->sutherland_reference_k, "K", Range::Positive(),
              "Sutherland's law: reference temperature");
  schema.Real(p + "sutherland_constant_k", &o->sutherland_constant_k, "K", Range::NonNegative(),
              "Sutherland's law: constant S");
}

}  // namespace panto::flow
