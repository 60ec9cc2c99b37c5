// The instantaneous aerodynamic load models that need no flow solver: none, prescribed and
// quasi_steady (panto/core/aero.h states the AeroLoadModel interface they implement).
//
// Their forces are known at any instant from time, body motion and inflow alone: the
// integrator evaluates them inside its right-hand side, so they cost no coupling window and no
// lag. RegisterInstantaneousLoadModels adds them, with their keys, to a registry.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "panto/core/aero.h"
#include "panto/core/interpolation.h"
#include "panto/core/load_models.h"

namespace panto {

class NoAeroLoads final : public AeroLoadModel {
 public:
  std::string name() const override { return "none"; }
  AeroForces Evaluate(double, double, const AeroKinematics&, const InflowState&) const override {
    return {};
  }
};

// quasi_steady: lift = cl * area * 0.5 rho u_rel^2 for each body (keys aero.<body>.cl and
// aero.<body>.area_m2).
struct QuasiSteadyOptions final : LoadModelOptions {
  std::array<double, kNumAeroBodies> cl{0.0, 0.0, 0.0};
  std::array<double, kNumAeroBodies> area_m2{0.0, 0.0, 0.0};

  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<QuasiSteadyOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override;
};

class QuasiSteadyAeroLoads final : public AeroLoadModel {
 public:
  explicit QuasiSteadyAeroLoads(const QuasiSteadyOptions& options);
  std::string name() const override { return "quasi_steady"; }
  AeroForces Evaluate(double t_s, double x_m, const AeroKinematics& kinematics,
                      const InflowState& inflow) const override;

 private:
  std::array<double, kNumAeroBodies> cl_area_m2_{};
};

// prescribed: per-body lift from a CSV with a `time_s` or `position_m` column and the columns
// lift_strip_support_n, lift_bracket_n and optionally lift_arms_n (a run's own timeseries.csv
// qualifies), interpolated linearly (key aero.prescribed_file).
struct PrescribedOptions final : LoadModelOptions {
  std::string file;

  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<PrescribedOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override;
};

class PrescribedAeroLoads final : public AeroLoadModel {
 public:
  // Reads the file; throws panto::Error naming it for a missing file or column, or if it does
  // not cover [t_begin, t_end] (time column) or [x_begin, x_end] (position column).
  PrescribedAeroLoads(const std::string& path, double t_begin_s, double t_end_s, double x_begin_m,
                      double x_end_m);
  std::string name() const override { return "prescribed"; }
  AeroForces Evaluate(double t_s, double x_m, const AeroKinematics& kinematics,
                      const InflowState& inflow) const override;

 private:
  bool by_position_ = false;
  std::array<LinearSignal, kNumAeroBodies> lift_;
  std::array<bool, kNumAeroBodies> present_{};
};

// Adds none, prescribed and quasi_steady to `registry`, in that order.
void RegisterInstantaneousLoadModels(LoadModelRegistry& registry);

}  // namespace panto
