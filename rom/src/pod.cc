#include "panto/rom/pod.h"

#include <cmath>

#include <Eigen/SVD>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto::rom {

bool PodOptions::IsValid(std::string* error) const {
  if (!(energy > 0 && energy <= 1)) {
    *error = "energy = " + FormatReal(energy) + ": must be in (0, 1]";
    return false;
  }
  if (max_rank < 0) {
    *error = "max_rank = " + std::to_string(max_rank) + ": must be >= 0";
    return false;
  }
  return true;
}

Eigen::MatrixXd Pod::Reconstruct(const Eigen::MatrixXd& c) const {
  return (modes * c).colwise() + mean;
}

Eigen::MatrixXd Pod::Project(const Eigen::MatrixXd& fields) const {
  const Eigen::MatrixXd fluctuation = fields.colwise() - mean;
  if (weights.size() == 0) return modes.transpose() * fluctuation;
  return modes.transpose() * weights.asDiagonal() * fluctuation;
}

Pod ComputePod(const Eigen::MatrixXd& snapshots, const PodOptions& options,
               const Eigen::VectorXd& weights) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), "POD: ", error);
  PANTO_CHECK(snapshots.cols() >= 2, "POD: ", snapshots.cols(), " snapshots: give at least two");
  PANTO_CHECK(weights.size() == 0 || weights.size() == snapshots.rows(), "POD: ", weights.size(),
              " weights for ", snapshots.rows(), " values");
  PANTO_CHECK(weights.size() == 0 || (weights.array() > 0).all(), "POD: weights must be positive");
  Pod pod;
  pod.weights = weights;
  const Eigen::Index m = snapshots.cols();
  pod.mean = options.subtract_mean ? Eigen::VectorXd(snapshots.rowwise().mean())
                                   : Eigen::VectorXd::Zero(snapshots.rows());
  const Eigen::MatrixXd x = snapshots.colwise() - pod.mean;
  // The snapshot POD (the modes of the method of snapshots, X^T W X v = s^2 v, u = X v / s)
  // taken from a thin SVD of W^1/2 X: the same modes without squaring the condition number,
  // so that a full-rank decomposition reconstructs the snapshots to round-off.
  const Eigen::VectorXd root =
      weights.size() ? Eigen::VectorXd(weights.cwiseSqrt()) : Eigen::VectorXd::Ones(x.rows());
  Eigen::BDCSVD<Eigen::MatrixXd> svd(root.asDiagonal() * x,
                                     Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  // Singular values below round-off of the largest are the null space that the mean
  // subtraction (or repeated snapshots) left: not modes.
  const double floor = 1e-14 * sigma(0) * static_cast<double>(std::max(x.rows(), m));
  Eigen::Index nonzero = 0;
  while (nonzero < sigma.size() && sigma(nonzero) > floor) ++nonzero;
  PANTO_CHECK(nonzero > 0, "POD: the snapshots do not vary");
  pod.singular_values = sigma.head(nonzero);
  const Eigen::VectorXd lambda = pod.singular_values.cwiseAbs2();
  pod.energy_fractions = lambda / lambda.sum();
  Eigen::Index rank = 0;
  double captured = 0;
  while (rank < nonzero && (options.energy >= 1 || captured < options.energy * (1 - 1e-15))) {
    captured += pod.energy_fractions(rank);
    ++rank;
  }
  if (options.max_rank > 0) rank = std::min<Eigen::Index>(rank, options.max_rank);
  pod.modes = root.cwiseInverse().asDiagonal() * svd.matrixU().leftCols(rank);
  pod.coefficients =
      pod.singular_values.head(rank).asDiagonal() * svd.matrixV().leftCols(rank).transpose();
  return pod;
}

}  // namespace panto::rom
