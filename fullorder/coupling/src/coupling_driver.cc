#include "panto/coupling/coupling_driver.h"

#include <algorithm>
#include <cmath>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "state_io.h"

namespace panto {

const EnumNames<CouplingMode>& CouplingModeNames() {
  static const EnumNames<CouplingMode> names = {{CouplingMode::kTight, "tight"},
                                                {CouplingMode::kLoose, "loose"}};
  return names;
}

const EnumNames<CouplingPredictor>& CouplingPredictorNames() {
  static const EnumNames<CouplingPredictor> names = {
      {CouplingPredictor::kStructure, "structure"},
      {CouplingPredictor::kExtrapolation, "extrapolation"}};
  return names;
}

bool CouplingOptions::IsValid(std::string* error) const {
  if (!(window_s > 0.0)) {
    *error = "coupling.window_s = " + FormatReal(window_s) + ": must be > 0";
    return false;
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    *error = "coupling.tolerance = " + FormatReal(tolerance) + ": must be in (0, 1)";
    return false;
  }
  if (max_iterations < 1) {
    *error = "coupling.max_iterations = " + std::to_string(max_iterations) + ": must be >= 1";
    return false;
  }
  return acceleration.IsValid(error);
}

CouplingDriver::CouplingDriver(CoupledPartition* flow, CoupledPartition* structure,
                               Eigen::VectorXd motion_scale, const CouplingOptions& options)
    : flow_(flow),
      structure_(structure),
      scale_(std::move(motion_scale)),
      options_(options),
      accelerator_(options.acceleration) {
  PANTO_ASSERT(flow_ && structure_);
  PANTO_ASSERT(scale_.size() == structure_->AcceptedOutput().size());
  PANTO_ASSERT((scale_.array() > 0.0).all());
}

WindowReport CouplingDriver::Advance(double t0, double t1) {
  PANTO_ASSERT(t1 > t0);
  const WindowReport report =
      options_.mode == CouplingMode::kTight ? AdvanceTight(t0, t1) : AdvanceLoose(t0, t1);
  if (!report.status.ok) return report;  // not accepted: no window to count
  ++counters_.windows;
  counters_.iterations += report.iterations;
  counters_.max_iterations = std::max(counters_.max_iterations, report.iterations);
  if (!report.converged) {
    ++counters_.windows_at_cap;
    if (counters_.capped_window_ends_s.size() < 100)
      counters_.capped_window_ends_s.push_back(report.t_end_s);
    counters_.max_residual = std::max(counters_.max_residual, report.residual);
  }
  return report;
}

namespace {
WindowReport Failed(double t1, int iterations, const char* partition, const ModelStatus& status) {
  WindowReport report;
  report.t_end_s = t1;
  report.iterations = iterations;
  report.converged = false;
  report.status = ModelStatus::Failure(std::string(partition) + ": " + status.message);
  return report;
}
}  // namespace

WindowReport CouplingDriver::AdvanceLoose(double t0, double t1) {
  const Eigen::VectorXd motion0 = structure_->AcceptedOutput();
  const Eigen::VectorXd force0 = flow_->AcceptedOutput();
  // Lagged forces: the start's, held over the window.
  Eigen::VectorXd motion1, force1;
  if (const ModelStatus s = structure_->Advance(t0, t1, force0, force0, &motion1); !s.ok)
    return Failed(t1, 1, "the pantograph", s);
  if (const ModelStatus s = flow_->Advance(t0, t1, motion0, motion1, &force1); !s.ok)
    return Failed(t1, 1, "the aerodynamic model", s);
  structure_->Accept();
  flow_->Accept();
  motion_previous_ = motion0;
  force_previous_ = force0;
  has_previous_ = true;
  return {t1, 1, 0.0, true, {}};
}

WindowReport CouplingDriver::AdvanceTight(double t0, double t1) {
  const Eigen::VectorXd motion0 = structure_->AcceptedOutput();
  const Eigen::VectorXd force0 = flow_->AcceptedOutput();
  // Unknowns in scaled form: x = motion / scale.
  Eigen::VectorXd x = motion0.cwiseQuotient(scale_);
  if (has_previous_ && options_.predictor == CouplingPredictor::kStructure) {
    const Eigen::VectorXd force1_guess = 2.0 * force0 - force_previous_;
    Eigen::VectorXd predicted;
    if (const ModelStatus s = structure_->Advance(t0, t1, force0, force1_guess, &predicted); !s.ok)
      return Failed(t1, 0, "the pantograph", s);
    x = predicted.cwiseQuotient(scale_);
  } else if (has_previous_) {
    x += x - motion_previous_.cwiseQuotient(scale_);
  }
  accelerator_.BeginWindow();
  WindowReport report;
  report.t_end_s = t1;
  report.converged = false;
  Eigen::VectorXd force1, motion1;
  for (int k = 1; k <= options_.max_iterations; ++k) {
    if (const ModelStatus s = flow_->Advance(t0, t1, motion0, x.cwiseProduct(scale_), &force1);
        !s.ok)
      return Failed(t1, k, "the aerodynamic model", s);
    if (const ModelStatus s = structure_->Advance(t0, t1, force0, force1, &motion1); !s.ok)
      return Failed(t1, k, "the pantograph", s);
    const Eigen::VectorXd h = motion1.cwiseQuotient(scale_);
    report.iterations = k;
    report.residual = (h - x).norm() / std::max(h.norm(), 1.0);
    if (report.residual <= options_.tolerance) {
      report.converged = true;
      break;
    }
    if (k < options_.max_iterations) x = accelerator_.Next(x, h);
  }
  accelerator_.EndWindow();
  flow_->Accept();
  structure_->Accept();
  motion_previous_ = motion0;
  force_previous_ = force0;
  has_previous_ = true;
  return report;
}

CouplingDriver::State CouplingDriver::state() const {
  return {motion_previous_, force_previous_, has_previous_, accelerator_.state(), counters_};
}

void CouplingDriver::set_state(const State& s) {
  motion_previous_ = s.motion_previous;
  force_previous_ = s.force_previous;
  has_previous_ = s.has_previous;
  accelerator_.set_state(s.accelerator);
  counters_ = s.counters;
}

void CouplingDriver::Save(Hdf5Writer& h5, const std::string& g) const {
  using namespace state_io;
  h5.WriteVector(g + "/motion_previous", ToVector(motion_previous_));
  h5.WriteVector(g + "/force_previous", ToVector(force_previous_));
  h5.WriteScalar(g + "/has_previous", has_previous_ ? 1 : 0);
  const CouplingCounters& k = counters_;
  h5.WriteScalar(g + "/windows", static_cast<double>(k.windows));
  h5.WriteScalar(g + "/iterations", static_cast<double>(k.iterations));
  h5.WriteScalar(g + "/max_iterations", k.max_iterations);
  h5.WriteScalar(g + "/windows_at_cap", static_cast<double>(k.windows_at_cap));
  h5.WriteVector(g + "/capped_window_ends_s", k.capped_window_ends_s);
  h5.WriteScalar(g + "/max_residual", k.max_residual);
  accelerator_.Save(h5, g + "/accelerator");
}

void CouplingDriver::Restore(const Hdf5Reader& h5, const std::string& g) {
  using namespace state_io;
  motion_previous_ = ToEigen(h5.Vector(g + "/motion_previous"));
  force_previous_ = ToEigen(h5.Vector(g + "/force_previous"));
  has_previous_ = h5.Scalar(g + "/has_previous") != 0;
  CouplingCounters& k = counters_;
  k.windows = static_cast<long>(h5.Scalar(g + "/windows"));
  k.iterations = static_cast<long>(h5.Scalar(g + "/iterations"));
  k.max_iterations = static_cast<int>(h5.Scalar(g + "/max_iterations"));
  k.windows_at_cap = static_cast<long>(h5.Scalar(g + "/windows_at_cap"));
  k.capped_window_ends_s = h5.Vector(g + "/capped_window_ends_s");
  k.max_residual = h5.Scalar(g + "/max_residual");
  accelerator_.Restore(h5, g + "/accelerator");
}

}  // namespace panto
