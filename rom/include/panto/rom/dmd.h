// Dynamic mode decomposition: a signal x(t) in R^n (force signals, or the coordinates of fields
// on their POD modes) written as a sum of modes that grow or decay and oscillate,
//
//   x(t) = sum_k  phi_k b_k exp(alpha_k (t - t0)),
//
// with continuous-time eigenvalues alpha_k (1/s; real, or in conjugate pairs for a real signal)
// and complex modes phi_k (unit norm) and amplitudes b_k.
//
//   exact DMD      (Tu et al. 2014) from uniformly sampled snapshots: the eigenvalues of the
//                  best linear map between consecutive snapshots, in a rank-r SVD basis;
//                  alpha = log(lambda) / dt. Biased when the data are noisy.
//   optimized DMD  (Askham & Kutz 2018) by variable projection: the eigenvalues are the
//                  parameters of a least-squares fit of the whole record, the modes and
//                  amplitudes are eliminated (for given eigenvalues they are a linear least-
//                  squares solution). Fitted with Ceres (Levenberg-Marquardt, numeric
//                  derivatives) from exact DMD's eigenvalues, in real form: a pair sigma +-
//                  i omega is two real parameters and two real basis functions e^(sigma t)
//                  cos(omega t), e^(sigma t) sin(omega t), so a real signal gets a real fit.
//                  `stable` bounds every sigma <= 0 (a limit cycle sits at 0). Any sampling.
//   bagging        (Sashidhar & Kutz 2022, BOP-DMD) optimized DMD on random halves of the
//                  snapshots, each started from the whole record's fit: the spread of the
//                  halves' eigenvalues is each eigenvalue's standard error (for halves, the
//                  variance of a half's estimate about the whole record's equals the whole
//                  record's own variance).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

struct DmdModel {
  double t0_s = 0;               // the time the amplitudes refer to
  Eigen::VectorXcd eigenvalues;  // r continuous-time eigenvalues, 1/s; pairs adjacent
  Eigen::MatrixXcd modes;        // n x r, unit norm
  Eigen::VectorXcd amplitudes;   // r

  int rank() const { return static_cast<int>(eigenvalues.size()); }
  // The real part of the model at the times t: n x t.size().
  Eigen::MatrixXd Evaluate(const Eigen::VectorXd& t_s) const;
  // Whether every eigenvalue has Re <= tolerance.
  bool IsStable(double tolerance = 0.0) const;
};

// Exact DMD of snapshots X (n x m, m >= 3) sampled every dt_s from t0_s, on the rank-`rank`
// SVD basis of the first m - 1 (0 = every non-zero singular value). The amplitudes fit the
// whole record by least squares. Throws panto::Error for too few snapshots or a bad rank.
DmdModel ExactDmd(const Eigen::MatrixXd& snapshots, double dt_s, int rank, double t0_s = 0.0);

struct OptimizedDmdOptions {
  bool stable = true;        // Re(alpha) <= 0 for every eigenvalue
  int max_iterations = 200;  // Levenberg-Marquardt iterations, >= 1
  // Relative change of the cost that ends the fit (Ceres' function tolerance), in (0, 1).
  double function_tolerance = 1e-14;
  bool IsValid(std::string* error) const;
};

// How the fit ended.
struct OptimizedDmdSummary {
  bool converged = false;  // Ceres ended on a tolerance, not on the iteration cap or a failure
  int iterations = 0;
  double initial_residual = 0, final_residual = 0;  // ||X - model||_F
  std::string message;                              // Ceres' brief report
};

// Optimized DMD of snapshots X (n x m) at times t_s (m, increasing, any spacing), starting from
// the eigenvalues `initial` (conjugate pairs adjacent, e.g. ExactDmd's; an unpaired complex
// eigenvalue is refused). The model's t0 is t_s(0).
DmdModel OptimizedDmd(const Eigen::MatrixXd& snapshots, const Eigen::VectorXd& t_s,
                      const Eigen::VectorXcd& initial, const OptimizedDmdOptions& options,
                      OptimizedDmdSummary* summary = nullptr);

struct BaggingOptions {
  int members = 50;       // fits on random subsets, >= 2
  double fraction = 0.5;  // of the snapshots in each subset, in (0, 1)
  unsigned seed = 1;
  OptimizedDmdOptions fit;
  bool IsValid(std::string* error) const;
};

// Each eigenvalue of the whole record's fit with the spread of the members' (real and
// imaginary parts separately), in the fit's order; the members' eigenvalues for statistics of
// what the model predicts.
struct BaggedDmd {
  DmdModel model;  // the whole record's optimized fit
  Eigen::VectorXd real_std, imag_std;
  std::vector<Eigen::VectorXcd> members;
  int failed_members = 0;  // members whose fit did not converge (left out)
};
BaggedDmd BaggedOptimizedDmd(const Eigen::MatrixXd& snapshots, const Eigen::VectorXd& t_s,
                             const Eigen::VectorXcd& initial, const BaggingOptions& options);

}  // namespace panto::rom
