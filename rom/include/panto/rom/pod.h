// Proper orthogonal decomposition of stored fields by the method of snapshots (Sirovich 1987):
// for a snapshot matrix X (n values x m snapshots, m << n) the modes are combinations of the
// snapshots, u = X v / s with X^T W X v = s^2 v, computed here from a thin SVD of W^1/2 X
// (the same modes; the eigenproblem's squared condition number would cost half the digits of
// the smallest modes). W is a diagonal weight (the cells' areas, so that the modes are
// orthonormal in the field's L2 inner product), or the identity.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

struct PodOptions {
  // The rank is the smallest that captures this fraction of the energy (sum of squared singular
  // values), in (0, 1]; 1 keeps every mode with a non-zero singular value.
  double energy = 0.999;
  int max_rank = 0;           // > 0: at most this many modes
  bool subtract_mean = true;  // decompose the fluctuations about the snapshots' mean
  bool IsValid(std::string* error) const;
};

struct Pod {
  Eigen::VectorXd mean;              // n (zero unless subtract_mean)
  Eigen::MatrixXd modes;             // n x r, orthonormal in the weighted inner product
  Eigen::VectorXd singular_values;   // every non-zero one, descending (not only the kept)
  Eigen::VectorXd energy_fractions;  // singular_values^2 / their sum: sums to one
  Eigen::MatrixXd coefficients;      // r x m: the snapshots' coordinates on the modes
  Eigen::VectorXd weights;           // n, the inner product's (empty: the identity)

  int rank() const { return static_cast<int>(modes.cols()); }
  // The fields of the given coefficients (r x k): mean + modes * coefficients.
  Eigen::MatrixXd Reconstruct(const Eigen::MatrixXd& coefficients) const;
  // The coordinates of fields (n x k) on the modes.
  Eigen::MatrixXd Project(const Eigen::MatrixXd& fields) const;
};

// Preconditions: snapshots has at least two columns; weights is empty or has one positive
// entry per row. Throws panto::Error for options out of range.
Pod ComputePod(const Eigen::MatrixXd& snapshots, const PodOptions& options,
               const Eigen::VectorXd& weights = Eigen::VectorXd());

}  // namespace panto::rom
