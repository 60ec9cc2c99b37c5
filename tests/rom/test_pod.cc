// POD by the method of snapshots: a full-rank decomposition reconstructs the snapshots to
// round-off, the energy fractions sum to one, the modes are orthonormal in the weighted inner
// product, and the rank follows the energy asked for.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "panto/core/error.h"
#include "panto/rom/artefact.h"
#include "panto/rom/pod.h"

namespace panto::rom {
namespace {

constexpr double kRoundOff = 1e-12;  // relative, for a few hundred values of order one

// n values x m snapshots of rank `rank`, singular values 10, 5, 2.5, ..., plus a random mean
// when `with_mean`.
Eigen::MatrixXd LowRankSnapshots(int n, int m, int rank, unsigned seed, bool with_mean = true) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(n, rank), b(rank, m);
  for (double& v : a.reshaped()) v = g(rng);
  for (double& v : b.reshaped()) v = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qa(a), qb(b.transpose());
  const Eigen::MatrixXd u = qa.householderQ() * Eigen::MatrixXd::Identity(n, rank);
  const Eigen::MatrixXd v = qb.householderQ() * Eigen::MatrixXd::Identity(m, rank);
  Eigen::VectorXd s(rank);
  for (int k = 0; k < rank; ++k) s(k) = 10.0 / std::pow(2.0, k);
  Eigen::VectorXd mean(n);
  for (double& v2 : mean) v2 = with_mean ? g(rng) : 0.0;
  return (u * s.asDiagonal() * v.transpose()).colwise() + mean;
}

TEST(Pod, FullRankReconstructsTheSnapshotsToRoundOff) {
  const Eigen::MatrixXd x = LowRankSnapshots(300, 40, 12, 3);
  PodOptions o;
  o.energy = 1.0;
  const Pod pod = ComputePod(x, o);
  EXPECT_EQ(pod.rank(), 12);  // the snapshots' rank about their mean
  const double error = (pod.Reconstruct(pod.coefficients) - x).norm() / x.norm();
  std::printf(
      "full-rank POD of 40 snapshots of rank 12: relative reconstruction error %.2e "
      "(round-off %.0e)\n",
      error, kRoundOff);
  EXPECT_LT(error, kRoundOff);
  EXPECT_NEAR(pod.energy_fractions.sum(), 1.0, 1e-14);
  EXPECT_LT((pod.modes.transpose() * pod.modes - Eigen::MatrixXd::Identity(12, 12)).norm(),
            kRoundOff);
  // The projection of the snapshots is their coefficients.
  EXPECT_LT((pod.Project(x) - pod.coefficients).norm(), kRoundOff * pod.coefficients.norm());
}

TEST(Pod, WeightedModesAreOrthonormalInTheWeightedProduct) {
  const Eigen::MatrixXd x = LowRankSnapshots(200, 30, 8, 5);
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(200, 0.5, 2.0);  // e.g. cell areas
  PodOptions o;
  o.energy = 1.0;
  const Pod pod = ComputePod(x, o, w);
  const Eigen::MatrixXd gram = pod.modes.transpose() * w.asDiagonal() * pod.modes;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(pod.rank(), pod.rank())).norm(), kRoundOff);
  EXPECT_LT((pod.Reconstruct(pod.coefficients) - x).norm() / x.norm(), kRoundOff);
}

TEST(Pod, TheRankCapturesTheEnergyAskedFor) {
  const Eigen::MatrixXd x = LowRankSnapshots(100, 30, 6, 7, /*with_mean=*/false);
  // Singular values 10, 5, 2.5, ...: energies 0.750, 0.188, 0.047, 0.012, ... of the total,
  // cumulative 0.750, 0.938, 0.985, 0.996, ...
  PodOptions o;
  o.subtract_mean = false;
  o.energy = 0.9;
  EXPECT_EQ(ComputePod(x, o).rank(), 2);
  o.energy = 0.99;
  EXPECT_EQ(ComputePod(x, o).rank(), 4);
  o.max_rank = 3;
  EXPECT_EQ(ComputePod(x, o).rank(), 3);
  o.energy = 0;
  EXPECT_THROW(ComputePod(x, o), Error);
}

TEST(Pod, RoundTripsThroughItsFileBitForBit) {
  const Pod pod =
      ComputePod(LowRankSnapshots(50, 10, 4, 9), PodOptions{}, Eigen::VectorXd::Constant(50, 0.3));
  const std::string path =
      (std::filesystem::temp_directory_path() / "panto_pod_round_trip.h5").string();
  {
    Hdf5Writer h5(path);
    WritePod(h5, "/pod", pod);
    h5.Commit();
  }
  const Pod back = ReadPod(Hdf5Reader(path), "/pod");
  std::filesystem::remove(path);
  EXPECT_EQ(back.mean, pod.mean);
  EXPECT_EQ(back.modes, pod.modes);
  EXPECT_EQ(back.singular_values, pod.singular_values);
  EXPECT_EQ(back.energy_fractions, pod.energy_fractions);
  EXPECT_EQ(back.coefficients, pod.coefficients);
  EXPECT_EQ(back.weights, pod.weights);
}

}  // namespace
}  // namespace panto::rom
