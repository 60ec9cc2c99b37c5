// The aerodynamic load model `cfd`: the panhead's 2D flow advanced window by window with the
// bodies' motion (mesh motion of strip+support, bracket and roof) and the inflow of the tunnel
// model, returning the lift in newtons on strip+support and bracket. The windowed model the
// coupling driver iterates (panto/core/aero.h, WindowedAeroLoadModel).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/load_models.h"
#include "panto/core/progress.h"
#include "panto/flow/flow_case.h"
#include "panto/flow/mesh_motion.h"

namespace panto::flow {

// From the 2D section's loads to the 3D panhead's (docs/design_notes.md, "From the section to
// the panhead"). The section's loads times each body's span assume them coherent along the whole
// span; a bluff body's fluctuating loads lose coherence over a correlation length. With an
// exponential spanwise correlation exp(-|dz| / Lambda), the spanwise integral of a load whose
// section std is s has std r s L, with
//   r^2 = 2 (Lambda / L) [1 - (Lambda / L) (1 - exp(-L / Lambda))]     (r -> 1 as Lambda -> inf)
// the correlation-length method of wind engineering. Applied to the fluctuations about a
// running mean (a first-order filter of time constant mean_time_s), below whose frequency
// 1 / (2 pi mean_time_s) the loads are taken as coherent.
struct SpanwiseOptions {
  double correlation_length_m = 0.0;  // Lambda; 0 = coherent along the whole span (no change)
  double mean_time_s = 0.05;          // the running mean's time constant, > 0
};
// r for a body of span `span_m`; 1 for a correlation length of 0 (off).
double SpanwiseReduction(double span_m, double correlation_length_m);

// The keys of `run.aero_model: cfd` (section `coupling`, beside the coupling driver's).
struct CfdOptions final : LoadModelOptions {
  // The flow case (a `panto flow` case file with a panhead mesh) whose mesh, numerics,
  // boundaries and time step (flow.time.dt_s) the coupled flow uses; its inflow, motion and
  // end time are the run's.
  std::string flow_case;
  std::vector<std::string> flow_overrides;  // "key=value" applied to the flow case
  double warmup_s = 0.02;  // flow alone, bodies fixed, before t = 0 (impulsive start), >= 0
  // The warm-up's flow step (0: the flow case's). One step for every window length lets a
  // refinement in the window start every level from the same flow at t = 0.
  double warmup_dt_s = 0.0;
  int fields_every = 0;  // windows between flow fields in snapshots.h5; 0: none
  SpanwiseOptions spanwise;

  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<CfdOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override;
  bool IsValid(std::string* error) const override;
};

// The flow case of a coupled run (options.flow_case with options.flow_overrides), checked (a
// panhead mesh, dual-time BDF2, a flow step no longer than the window) and with its reference
// state set to the run's inflow at t = 0. Throws panto::Error naming the case and the key.
FlowCaseOptions CoupledFlowOptions(const CfdOptions& options, const LoadModelContext& context);

class CfdAeroLoads final : public WindowedAeroLoadModel {
 public:
  // The flow of `options` (a panhead mesh and its boundary lists; run.dt_s is the flow's time
  // step, which each window is cut into), started at -warmup_s as a uniform flow at `inflow`.
  // The inflow, outflow and far-field states follow each window's inflow. Every
  // `fields_every` windows (0: never) its field goes to the snapshots. Throws panto::Error for
  // a mesh without the panhead's groups or invalid options. With `spanwise` on, the loads
  // returned (and written to the snapshots) are the 3D panhead's: the running mean plus r times
  // the section's fluctuation about it, r per body (SpanwiseReduction of its span); the mean
  // starts from the warm-up's second half (or the first window, without a warm-up).
  CfdAeroLoads(const FlowCaseOptions& options, double warmup_s, const InflowState& inflow,
               int fields_every = 0, double warmup_dt_s = 0.0, SpanwiseOptions spanwise = {});
  // The boundary conditions refer to this object: it stays where it was built.
  CfdAeroLoads(const CfdAeroLoads&) = delete;
  CfdAeroLoads& operator=(const CfdAeroLoads&) = delete;

  std::string name() const override { return "cfd"; }
  // The flow alone over [-warmup_s, 0] with the bodies fixed, past its impulsive start.
  ModelStatus Start(AeroForces* forces) override;
  // A progress line on stderr over the warm-up's flow steps.
  void ShowProgress(bool show) override { show_progress_ = show; }
  // Advances from the accepted state. The first attempt at a window is repeatable bit for bit;
  // a later attempt at the same window (a coupling iteration) starts each flow step's inner
  // iterations from the last attempt's state and measures their tolerance against the first
  // attempt's residual, so it converges to the same tolerance in a fraction of the work (and
  // GMRES stops as soon as that tolerance is within reach).
  ModelStatus Advance(const AeroWindow& window, AeroForces* forces) override;
  void Accept() override;

  // Lift and drag (N) of strip+support, bracket and panhead after the last Advance.
  std::map<std::string, double> Outputs() const override;
  std::vector<float> Field(long windows) const override;
  void FieldMesh(std::vector<double>* nodes, std::vector<int>* cells) const override;
  std::map<std::string, double> Parameters() const override;
  // Cells, flow step, steps, steps not converged, residual evaluations, halved updates,
  // warm-up: over the whole run, a resumed part included.
  std::vector<ModelCounter> Counters() const override;
  std::vector<std::string> Warnings() const override;
  void Save(Hdf5Writer& h5, const std::string& group) const override;
  void Restore(const Hdf5Reader& h5, const std::string& group) override;

  // Drag and lift in newtons after the last Advance (the 3D panhead's with `spanwise` on).
  const PanheadForces& forces() const { return forces_; }
  // The section's own (span times the 2D forces), whichever `spanwise` is.
  const PanheadForces& section_forces() const { return section_forces_; }
  const FlowSolver& solver() const { return *solver_; }
  long steps() const { return steps_; }
  long steps_not_converged() const { return not_converged_; }
  long halved_updates() const { return halved_updates_; }

 private:
  // Advance with flow steps no longer than `dt_s`. With `average` the section's forces of the
  // second half of the steps are averaged into it.
  ModelStatus AdvanceInSteps(const AeroWindow& window, double dt_s, AeroForces* forces,
                             PanheadForces* average = nullptr);
  // forces_ from section_forces_ (SpanwiseOptions) for a window of `duration_s`.
  void ApplySpanwise(double duration_s);
  // The window being advanced, read by the boundary conditions at time t.
  InflowState InflowAt(double t) const;
  double Fraction(double t) const;

  FlowCaseOptions options_;
  double warmup_s_ = 0, warmup_dt_s_ = 0;
  int fields_every_ = 0;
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
  PanheadForces forces_, section_forces_;
  SpanwiseOptions spanwise_;
  double reduction_strip_ = 1.0, reduction_bracket_ = 1.0;
  // The running mean at the accepted state and after the last Advance.
  PanheadForces mean_accepted_, mean_;
  bool mean_started_ = false;
  long steps_ = 0, not_converged_ = 0, halved_updates_ = 0, jumps_taken_back_ = 0;
  // Residual evaluations before this solver was made (a resumed run's earlier part).
  long evaluations_offset_ = 0;
  double warmup_wall_s_ = 0;
  bool show_progress_ = false;
  Progress* warmup_bar_ = nullptr;  // during Start only
};

// Adds `cfd` to `registry`.
void RegisterCfdLoadModel(LoadModelRegistry& registry);

}  // namespace panto::flow
