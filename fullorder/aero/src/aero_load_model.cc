#include "panto/aero/aero_load_model.h"

#include <algorithm>
#include <cmath>

#include "panto/core/error.h"
#include "panto/core/io.h"

namespace panto {

const EnumNames<AeroBody>& AeroBodyNames() {
  static const EnumNames<AeroBody> names = {{AeroBody::kStripSupport, "strip_support"},
                                            {AeroBody::kBracket, "bracket"},
                                            {AeroBody::kArms, "arms"}};
  return names;
}

const EnumNames<AeroModelKind>& AeroModelNames() {
  static const EnumNames<AeroModelKind> names = {{AeroModelKind::kNone, "none"},
                                                 {AeroModelKind::kPrescribed, "prescribed"},
                                                 {AeroModelKind::kQuasiSteady, "quasi_steady"},
                                                 {AeroModelKind::kCfd, "cfd"}};
  return names;
}

void BindKeys(KeySchema& schema, AeroOptions* o) {
  schema.Section("aero",
                 "Parameters of the aerodynamic load models (run.aero_model chooses the model).");
  schema.Path("aero.prescribed_file", &o->prescribed_file,
              "prescribed: CSV of lift per body (time_s or position_m, lift_strip_support_n, "
              "lift_bracket_n, optional lift_arms_n)");
  for (int b = 0; b < kNumAeroBodies; ++b) {
    const std::string body = ToString(static_cast<AeroBody>(b));
    schema.Real("aero." + body + ".cl", &o->cl[b], "", Range::Any(),
                "quasi_steady: lift coefficient of the " + body + " (positive = upwards)");
    schema.Real("aero." + body + ".area_m2", &o->area_m2[b], "m^2", Range::NonNegative(),
                "quasi_steady: reference area of the " + body);
  }
}

QuasiSteadyAeroLoads::QuasiSteadyAeroLoads(const AeroOptions& options) {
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

std::unique_ptr<AeroLoadModel> MakeAeroLoadModel(AeroModelKind kind, const AeroOptions& options,
                                                 double t_begin_s, double t_end_s, double x_begin_m,
                                                 double x_end_m) {
  switch (kind) {
    case AeroModelKind::kNone:
      return std::make_unique<NoAeroLoads>();
    case AeroModelKind::kQuasiSteady:
      return std::make_unique<QuasiSteadyAeroLoads>(options);
    case AeroModelKind::kPrescribed:
      return std::make_unique<PrescribedAeroLoads>(options.prescribed_file, t_begin_s, t_end_s,
                                                   x_begin_m, x_end_m);
    case AeroModelKind::kCfd:
      break;  // windowed: the coupling driver runs it (coupling/coupled_run.h)
  }
  PANTO_ASSERT(false, "no instantaneous load model for ", NameOf(AeroModelNames(), kind));
  return nullptr;
}

}  // namespace panto
