// AeroLoadModel: the aerodynamic forces on the pantograph's bodies.
//
// The bodies the air acts on are named, not numbered, so that a flow solver, a table of loads
// and a reduced model all speak of the same things; each pantograph model says which of its
// bodies carries which aerodynamic body (PantographOptions::*_body).
//
// This header holds the models whose forces are known at any instant from time, body motion
// and inflow alone (none, prescribed, quasi_steady): the integrator evaluates them inside its
// right-hand side, so they cost no coupling window and no lag. The flow solver's `cfd` model,
// which must be advanced over a window and iterated, has its own interface below
// (WindowedAeroLoadModel, implemented by flow::CfdAeroLoads).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "panto/core/interpolation.h"
#include "panto/core/keys.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto {

enum class AeroBody { kStripSupport = 0, kBracket = 1, kArms = 2 };
inline constexpr int kNumAeroBodies = 3;
// "strip_support", "bracket", "arms": the names used in keys and file columns.
const EnumNames<AeroBody>& AeroBodyNames();
inline const char* ToString(AeroBody body) { return NameOf(AeroBodyNames(), body).c_str(); }

// Vertical lift on each aerodynamic body, N, positive upwards (away from the roof).
struct AeroForces {
  std::array<double, kNumAeroBodies> lift_n{};
  double& operator[](AeroBody b) { return lift_n[static_cast<int>(b)]; }
  double operator[](AeroBody b) const { return lift_n[static_cast<int>(b)]; }
  // The paper's "panhead": contact strips with supports, plus the bracket.
  double panhead() const { return (*this)[AeroBody::kStripSupport] + (*this)[AeroBody::kBracket]; }
};

// Vertical position (m, from static equilibrium) and velocity of each aerodynamic body.
struct AeroKinematics {
  std::array<double, kNumAeroBodies> z_m{};
  std::array<double, kNumAeroBodies> w_mps{};
};

// kCfd is the windowed flow model (WindowedAeroLoadModel below), run by the coupling driver.
enum class AeroModelKind { kNone, kPrescribed, kQuasiSteady, kCfd };
const EnumNames<AeroModelKind>& AeroModelNames();

struct AeroOptions {
  // prescribed: per-body lift from a CSV with a `time_s` or `position_m` column and the
  // columns lift_strip_support_n, lift_bracket_n and optionally lift_arms_n (a run's own
  // timeseries.csv qualifies), interpolated linearly.
  std::string prescribed_file;
  // quasi_steady: lift = cl * area * 0.5 rho u_rel^2 for each body.
  std::array<double, kNumAeroBodies> cl{0.0, 0.0, 0.0};
  std::array<double, kNumAeroBodies> area_m2{0.0, 0.0, 0.0};
};

void BindKeys(KeySchema& schema, AeroOptions* options);

class AeroLoadModel {
 public:
  virtual ~AeroLoadModel() = default;
  virtual std::string name() const = 0;
  // Forces at time t (and strip position x along the line) for the given body motion and inflow.
  virtual AeroForces Evaluate(double t_s, double x_m, const AeroKinematics& kinematics,
                              const InflowState& inflow) const = 0;
};

class NoAeroLoads final : public AeroLoadModel {
 public:
  std::string name() const override { return "none"; }
  AeroForces Evaluate(double, double, const AeroKinematics&, const InflowState&) const override {
    return {};
  }
};

class QuasiSteadyAeroLoads final : public AeroLoadModel {
 public:
  explicit QuasiSteadyAeroLoads(const AeroOptions& options);
  std::string name() const override { return "quasi_steady"; }
  AeroForces Evaluate(double t_s, double x_m, const AeroKinematics& kinematics,
                      const InflowState& inflow) const override;

 private:
  std::array<double, kNumAeroBodies> cl_area_m2_{};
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

// A coupling window for the models whose forces come from advancing a flow (`cfd`): the bodies'
// motion and the inflow at its two ends, linear in time between them (constant data would cost
// the coupling an order of accuracy). Positions are absolute vertical displacements from the
// static equilibrium, the roof's included.
struct AeroWindow {
  double t_begin_s = 0, t_end_s = 0;
  AeroKinematics begin, end;
  double roof_z_begin_m = 0, roof_z_end_m = 0;
  double roof_w_begin_mps = 0, roof_w_end_mps = 0;
  InflowState inflow_begin, inflow_end;
};

// The `cfd` model's interface: the coupling driver calls Advance for a window, again and again
// while it iterates the window, and Accept once the window has converged. Every Advance starts
// from the last accepted state, so an iteration never sees the motion of an earlier one.
class WindowedAeroLoadModel {
 public:
  virtual ~WindowedAeroLoadModel() = default;
  virtual std::string name() const = 0;
  // The forces at t_end after advancing from the accepted state (which must be at t_begin).
  virtual AeroForces Advance(const AeroWindow& window) = 0;
  // Makes the state reached by the last Advance the accepted one.
  virtual void Accept() = 0;
};

// The instantaneous model of `kind` (not kCfd) for a run over [t_begin, t_end] covering [x_begin,
// x_end].
std::unique_ptr<AeroLoadModel> MakeAeroLoadModel(AeroModelKind kind, const AeroOptions& options,
                                                 double t_begin_s, double t_end_s, double x_begin_m,
                                                 double x_end_m);

}  // namespace panto
