// CouplingDriver: two partitions of a coupled problem advanced together window by window.
//
// The first partition (the flow) takes the second's output as input and the second (the
// pantograph) takes the first's: motion -> flow -> forces -> pantograph -> motion. Across a
// window each input is linear in time between its value at the start (the accepted state) and
// its value at the end, so the interface data cost no order of accuracy.
//
//   tight  iterates the window: x -> flow -> pantograph -> H(x) until the interface residual
//          |H(x) - x| meets `tolerance` relative to |H(x)| (both divided by the interface
//          scales), or `max_iterations` is reached; the next x comes from the accelerator.
//          The first x of a window is the predictor's (`CouplingPredictor`).
//   loose  one pass per window with lagged forces: the pantograph with the forces of the
//          window's start held constant, then the flow with the new motion (first order).
//
// A window that reaches the iteration cap is accepted as it is, counted and listed: the caller
// reports it, the driver never hides it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "panto/core/aero.h"
#include "panto/core/keys.h"
#include "panto/coupling/acceleration.h"

namespace panto {

// One partition, advanced over a window from its accepted state.
class CoupledPartition {
 public:
  virtual ~CoupledPartition() = default;
  // Its output at the accepted state (the start of the next window).
  virtual Eigen::VectorXd AcceptedOutput() const = 0;
  // Advances over [t0, t1] from the accepted state, its input linear in time from
  // `input_begin` to `input_end`, and writes its output at t1. Called again and again while a
  // window is iterated; each call starts from the accepted state. A numerical failure is
  // returned, not thrown; the accepted state is then as it was.
  virtual ModelStatus Advance(double t0, double t1, const Eigen::VectorXd& input_begin,
                              const Eigen::VectorXd& input_end, Eigen::VectorXd* output) = 0;
  // Makes the state of the last Advance the accepted one.
  virtual void Accept() = 0;
};

enum class CouplingMode { kTight, kLoose };
const EnumNames<CouplingMode>& CouplingModeNames();

// Where a tight window's iterations start.
//   structure      the pantograph advanced over the window with the forces extrapolated
//                  linearly from the last two windows. The pantograph is cheap beside the
//                  flow, and its motion then carries the window's own dynamics (contact,
//                  droppers, the strip's response to the shedding); what is left to iterate
//                  away is the forces' extrapolation error after the pantograph's inertia has
//                  filtered it. On the paper's tunnel case the first pass's residual is 2.6
//                  times smaller than with the motion extrapolated (docs/design_notes.md).
//   extrapolation  the motion itself extrapolated linearly from the last two windows; its
//                  error is the motion's second difference over a window.
enum class CouplingPredictor { kStructure, kExtrapolation };
const EnumNames<CouplingPredictor>& CouplingPredictorNames();

struct CouplingOptions {
  CouplingMode mode = CouplingMode::kTight;
  double window_s = 1e-4;   // coupling window; the flow's step divides it, > 0
  double tolerance = 1e-3;  // tight: relative interface residual, in (0, 1)
  int max_iterations = 20;  // tight: iterations per window, >= 1
  CouplingPredictor predictor = CouplingPredictor::kStructure;  // tight: a window's first x
  AccelerationOptions acceleration;
  bool IsValid(std::string* error) const;
};

// The outcome of one window.
struct WindowReport {
  double t_end_s = 0;
  int iterations = 0;
  double residual = 0;  // relative interface residual of the last iteration (tight)
  bool converged = true;
  // A partition's failure: the window is not accepted and both partitions are left at the
  // window's start (the caller ends the run there).
  ModelStatus status;
};

struct CouplingCounters {
  long windows = 0;
  long iterations = 0;  // passes through both partitions
  int max_iterations = 0;
  long windows_at_cap = 0;
  std::vector<double> capped_window_ends_s;  // the first 100 windows that hit the cap
  double max_residual = 0;                   // over the windows at the cap
  double mean_iterations() const {
    return windows ? static_cast<double>(iterations) / static_cast<double>(windows) : 0.0;
  }
};

class CouplingDriver {
 public:
  // `flow` takes the motion and returns forces; `structure` takes forces and returns motion.
  // `motion_scale` and `force_scale` are the interface data's characteristic sizes (what a
  // difference is measured against). Both partitions must outlive the driver.
  CouplingDriver(CoupledPartition* flow, CoupledPartition* structure, Eigen::VectorXd motion_scale,
                 const CouplingOptions& options);

  // Advances both partitions over [t0, t1] and accepts the result, unless a partition failed
  // (report.status).
  WindowReport Advance(double t0, double t1);

  const CouplingCounters& counters() const { return counters_; }
  const CouplingOptions& options() const { return options_; }

  // What a checkpoint needs to continue bit for bit.
  struct State {
    Eigen::VectorXd motion_previous;  // the motion one window back (extrapolation)
    Eigen::VectorXd force_previous;   // the forces one window back (structure predictor)
    bool has_previous = false;
    InterfaceAccelerator::State accelerator;
    CouplingCounters counters;
  };
  State state() const;
  void set_state(const State& s);
  // The state under `group` of a checkpoint, by name; Restore reads it back.
  void Save(Hdf5Writer& h5, const std::string& group) const;
  void Restore(const Hdf5Reader& h5, const std::string& group);

 private:
  WindowReport AdvanceTight(double t0, double t1);
  WindowReport AdvanceLoose(double t0, double t1);

  CoupledPartition* flow_;
  CoupledPartition* structure_;
  Eigen::VectorXd scale_;
  CouplingOptions options_;
  InterfaceAccelerator accelerator_;
  Eigen::VectorXd motion_previous_;
  Eigen::VectorXd force_previous_;
  bool has_previous_ = false;
  CouplingCounters counters_;
};

}  // namespace panto
