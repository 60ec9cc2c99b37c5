// BaseExcitation: the vertical motion of the car roof at the pantograph's base.
//
// The paper treats the roof vibration as a known condition (the car body is far heavier than
// the pantograph, so the pantograph does not feed back on it). It reaches the pantograph
// through the lowest body's spring and damper.
#pragma once

#include <memory>
#include <string>

#include <vector>

#include "panto/core/aero.h"
#include "panto/core/interpolation.h"

namespace panto {

class BaseExcitation {
 public:
  virtual ~BaseExcitation() = default;
  virtual std::string name() const = 0;
  // Roof motion at time t, when the pantograph is at position x along the line.
  virtual RoofMotion At(double t_s, double x_m) const = 0;
};

class FixedBase final : public BaseExcitation {
 public:
  std::string name() const override { return "none"; }
  RoofMotion At(double, double) const override { return {}; }
};

// Roof motion from samples of displacement and velocity, interpolated by cubic Hermite
// polynomials so that the two stay consistent (velocity = d displacement / dt) and continuous.
// The abscissa is time, or position along the line (then `dzds` is d displacement / dx).
class SampledBase : public BaseExcitation {
 public:
  SampledBase(std::string name, bool by_position, double speed_mps, std::vector<double> s,
              std::vector<double> z_m, std::vector<double> dzds, const std::string& source);
  std::string name() const override { return name_; }
  RoofMotion At(double t_s, double x_m) const override;

 private:
  std::string name_;
  bool by_position_ = false;
  double speed_mps_ = 0.0;
  HermiteSignal signal_;
};

// Roof motion read from a CSV file with a `time_s` or `position_m` column, `displacement_m`,
// and optionally `velocity_mps` (the time derivative; if absent, central differences of the
// displacement). Throws panto::Error for a missing file or column, or one that does not cover
// [t_begin, t_end] (time) or [x_begin, x_end] (position).
std::unique_ptr<BaseExcitation> ReadBaseExcitation(const std::string& path, double speed_mps,
                                                   double t_begin_s, double t_end_s,
                                                   double x_begin_m, double x_end_m);

}  // namespace panto
