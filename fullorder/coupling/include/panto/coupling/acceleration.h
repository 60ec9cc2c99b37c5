// Acceleration of the fixed-point iteration of a coupling window, x = H(x): the interface data
// x goes through both partitions and comes back as H(x). Plain iteration x <- H(x) converges
// only when H contracts, which a light structure in a dense fluid (the added-mass effect)
// breaks; each accelerator turns the pair (x, H(x)) into a better next x.
//
//   constant  x + omega r, r = H(x) - x.
//   aitken    the same with omega updated from the last two residuals (Kuettler and Wall 2008).
//   iqn_ils   interface quasi-Newton with an inverse Jacobian from least squares on residual
//             differences (Degroote et al. 2009): x = H(x) + W c, c = argmin |V c + r|, where
//             the columns of V and W are differences of residuals and of H(x). Columns of the
//             last `reuse_windows` windows are kept; those nearly dependent on newer ones are
//             filtered out (QR with a relative threshold), which keeps the least squares well
//             posed. On an affine map of n unknowns it reaches the root within n + 1
//             evaluations of H.
//
// Vectors are the interface data already divided by their scales (so that metres and metres per
// second, or newtons, weigh alike in norms and least squares).
#pragma once

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "panto/core/keys.h"

namespace panto {

class Hdf5Writer;
class Hdf5Reader;

enum class AccelerationKind { kConstant, kAitken, kIqnIls };
const EnumNames<AccelerationKind>& AccelerationNames();

struct AccelerationOptions {
  AccelerationKind kind = AccelerationKind::kIqnIls;
  double relaxation = 0.5;  // constant: omega; aitken and iqn_ils: the first step's, in (0, 1]
  int reuse_windows = 8;    // iqn_ils: earlier windows whose columns are kept, >= 0
  double filter = 1e-8;     // iqn_ils: drop a column whose part independent of the newer
                            // columns is below this fraction of its length, in [0, 1)
  bool IsValid(std::string* error) const;
};

class InterfaceAccelerator {
 public:
  explicit InterfaceAccelerator(const AccelerationOptions& options) : options_(options) {}

  // Starts a window (the columns of earlier windows are kept for IQN-ILS, up to reuse_windows).
  void BeginWindow();
  // The next iterate from the current one and its image H(x).
  Eigen::VectorXd Next(const Eigen::VectorXd& x, const Eigen::VectorXd& h);
  // Ends the window whose last iterate converged (its columns join the reused ones).
  void EndWindow();

  double omega() const { return s_.omega; }      // aitken: the last relaxation factor
  int columns() const { return last_columns_; }  // iqn_ils: columns in the last least squares
  const AccelerationOptions& options() const { return options_; }

  // What a checkpoint needs to continue bit for bit.
  struct State {
    std::vector<Eigen::VectorXd> window_v, window_w;  // this window's columns
    std::deque<std::vector<Eigen::VectorXd>> old_v, old_w;
    Eigen::VectorXd last_r, last_h;
    bool has_last = false;
    double omega = 0;
    int iteration = 0;
  };
  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }
  // The state under `group` of a checkpoint, by name; Restore reads it back.
  void Save(Hdf5Writer& h5, const std::string& group) const;
  void Restore(const Hdf5Reader& h5, const std::string& group);

 private:
  Eigen::VectorXd NextIqnIls(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                             const Eigen::VectorXd& r);

  AccelerationOptions options_;
  State s_;
  int last_columns_ = 0;
};

}  // namespace panto
