// The aerodynamic load model `cfd`: the panhead's 2D flow advanced window by window with the
// bodies' motion (mesh motion of strip+support, bracket and roof) and the inflow of the tunnel
// model, returning the lift in newtons on strip+support and bracket. The piece the coupling
// driver iterates (panto/aero/aero_load_model.h, WindowedAeroLoadModel).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "panto/aero/aero_load_model.h"
#include "panto/flow/flow_case.h"
#include "panto/flow/mesh_motion.h"

namespace panto::flow {

class CfdAeroLoads final : public WindowedAeroLoadModel {
 public:
  // The flow of `options` (a panhead mesh and its boundary lists; run.dt_s is the flow's time
  // step, which each window is cut into), started at t0 as a uniform flow at `inflow`. The
  // inflow, outflow and far-field states follow each window's inflow. Throws panto::Error for
  // a mesh without the panhead's groups or invalid options.
  CfdAeroLoads(const FlowCaseOptions& options, double t0_s, const InflowState& inflow);
  // The boundary conditions refer to this object: it stays where it was built.
  CfdAeroLoads(const CfdAeroLoads&) = delete;
  CfdAeroLoads& operator=(const CfdAeroLoads&) = delete;

  std::string name() const override { return "cfd"; }
  // Advances from the accepted state. The first attempt at a window is repeatable bit for bit;
  // a later attempt at the same window (a coupling iteration) starts each flow step's inner
  // iterations from the last attempt's state and measures their tolerance against the first
  // attempt's residual, so it converges to the same tolerance in a fraction of the work (and
  // GMRES stops as soon as that tolerance is within reach).
  AeroForces Advance(const AeroWindow& window) override;
  void Accept() override;

  // Drag and lift in newtons after the last Advance.
  const PanheadForces& forces() const { return forces_; }
  const FlowSolver& solver() const { return *solver_; }
  // Flow steps taken and those whose inner iterations stopped short, over every Advance.
  long steps() const { return steps_; }
  long steps_not_converged() const { return not_converged_; }
  // Inner updates halved to keep the flow physical (FlowSolver), counted since this object was
  // made: a resumed run counts from its resume.
  long halved_updates() const { return halved_updates_; }

  // The accepted flow state, for a checkpoint on disk; restoring it (with the counters) makes
  // the next Advance continue bit for bit.
  const FlowSolver::Checkpoint& accepted() const { return accepted_; }
  void RestoreAccepted(const FlowSolver::Checkpoint& checkpoint, long steps, long not_converged);

 private:
  // The window being advanced, read by the boundary conditions at time t.
  InflowState InflowAt(double t) const;
  double Fraction(double t) const;

  FlowCaseOptions options_;
  Mesh mesh_;
  std::unique_ptr<MeshMotion> motion_;
  std::unique_ptr<FlowSolver> solver_;
  FlowSolver::Checkpoint accepted_;
  AeroWindow window_;
  // The last Advance's states after each flow step and its first attempt's reference norms:
  // a repeated window starts each step from there (FlowSolver::WarmStart).
  std::vector<Eigen::Matrix4Xd> last_states_;
  std::vector<double> reference_norms_;
  double warm_t0_ = std::numeric_limits<double>::quiet_NaN(), warm_t1_ = warm_t0_;
  PanheadForces forces_;
  long steps_ = 0, not_converged_ = 0, halved_updates_ = 0;
};

}  // namespace panto::flow
