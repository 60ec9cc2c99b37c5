#include "panto/aero/aero_load_model.h"

#include <algorithm>
#include <cmath>

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto {

void QuasiSteadyOptions::BindKeys(KeySchema& schema) {
  for (int b = 0; b < kNumAeroBodies; ++b) {
    const std::string body = ToString(static_cast<AeroBody>(b));
    schema.Real("aero." + body + ".cl", &cl[b], "", Range::Any(),
                "quasi_steady: lift coefficient of the " + body + " (positive = upwards)");
    schema.Real("aero." + body + ".area_m2", &area_m2[b], "m^2", Range::NonNegative(),
                "quasi_steady: reference area of the " + body);
  }
}

void PrescribedOptions::BindKeys(KeySchema& schema) {
  schema.Path("aero.prescribed_file", &file,
              "prescribed: CSV of lift per body (time_s or position_m, lift_strip_support_n, "
              "lift_bracket_n, optional lift_arms_n)");
}

QuasiSteadyAeroLoads::QuasiSteadyAeroLoads(const QuasiSteadyOptions& options) {
  for (int b = 0; b < kNumAeroBodies; ++b) cl_area_m2_[b] = options.cl[b] * options.area_m2[b];
}

AeroForces QuasiSteadyAeroLoads::Evaluate(double, double, const AeroKinematics&,
                                          const InflowState& inflow) const {
  AeroForces forces;
  const double q = inflow.DynamicPressure();
  for (int b = 0; b < kNumAeroBodies; ++b) forces.lift_n[b] = cl_area_m2_[b] * q;
  return forces;
}

PrescribedAeroLoads::PrescribedAeroLoads(const std::string& path, double t_begin_s, double t_end_s,
                                         double x_begin_m, double x_end_m) {
  PANTO_CHECK(!path.empty(), "aero.prescribed_file: required when run.aero_model = prescribed");
  const Table table = ReadCsv(path);
  by_position_ = table.Find("time_s") < 0 && table.Find("position_m") >= 0;
  const std::string abscissa = by_position_ ? "position_m" : "time_s";
  const std::vector<double>& x = table.Column(abscissa, path);
  const double need_begin = by_position_ ? x_begin_m : t_begin_s;
  const double need_end = by_position_ ? x_end_m : t_end_s;
  // A relative slack of 1e-9 forgives the last digit of a printed end time.
  const double slack = 1e-9 * std::max(1.0, std::fabs(need_end));
  PANTO_CHECK(!x.empty() && x.front() <= need_begin + slack && x.back() >= need_end - slack, path,
              ": column ", abscissa, " covers [", FormatReal(x.empty() ? 0 : x.front()), ", ",
              FormatReal(x.empty() ? 0 : x.back()), "] but the run needs [", FormatReal(need_begin),
              ", ", FormatReal(need_end), "]");
  for (int b = 0; b < kNumAeroBodies; ++b) {
    const std::string column = std::string("lift_") + ToString(static_cast<AeroBody>(b)) + "_n";
    const bool optional = static_cast<AeroBody>(b) == AeroBody::kArms;
    if (optional && table.Find(column) < 0) continue;
    lift_[b] = LinearSignal(x, table.Column(column, path), path);
    present_[b] = true;
  }
}

AeroForces PrescribedAeroLoads::Evaluate(double t_s, double x_m, const AeroKinematics&,
                                         const InflowState&) const {
  AeroForces forces;
  const double at = by_position_ ? x_m : t_s;
  for (int b = 0; b < kNumAeroBodies; ++b)
    if (present_[b]) forces.lift_n[b] = lift_[b](at);
  return forces;
}

void RegisterInstantaneousLoadModels(LoadModelRegistry& registry) {
  LoadModelEntry none;
  none.name = "none";
  none.doc = "no wind loads";
  none.make = [](const LoadModelOptions&, const LoadModelContext&) {
    return std::make_unique<NoAeroLoads>();
  };
  registry.Add(std::move(none));

  LoadModelEntry prescribed;
  prescribed.name = "prescribed";
  prescribed.doc = "wind loads as known loads, from aero.prescribed_file (one-way coupling)";
  prescribed.new_options = [] { return std::make_unique<PrescribedOptions>(); };
  prescribed.make = [](const LoadModelOptions& o, const LoadModelContext& c) {
    return std::make_unique<PrescribedAeroLoads>(static_cast<const PrescribedOptions&>(o).file,
                                                 c.t_begin_s, c.t_end_s, c.x_begin_m, c.x_end_m);
  };
  registry.Add(std::move(prescribed));

  LoadModelEntry quasi;
  quasi.name = "quasi_steady";
  quasi.doc = "lift coefficients times the inflow's dynamic pressure (aero.<body>.cl, .area_m2)";
  quasi.new_options = [] { return std::make_unique<QuasiSteadyOptions>(); };
  quasi.make = [](const LoadModelOptions& o, const LoadModelContext&) {
    return std::make_unique<QuasiSteadyAeroLoads>(static_cast<const QuasiSteadyOptions&>(o));
  };
  registry.Add(std::move(quasi));
}

}  // namespace panto
