// Exact, optimized and bagged DMD on a synthetic system with known eigenvalues: two damped
// oscillators and a decaying mode seen through six random channels (rom/dmd.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "panto/core/error.h"
#include "panto/rom/artefact.h"
#include "panto/rom/dmd.h"

namespace panto::rom {
namespace {

using Complex = std::complex<double>;
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kCleanTolerance = 1e-8;  // relative eigenvalue error on clean data (the issue's)

// The truth: -0.5 +- 6 pi i (3 Hz), -0.2 +- 14 pi i (7 Hz), -1.
Eigen::VectorXcd TrueEigenvalues() {
  Eigen::VectorXcd a(5);
  a << Complex(-0.5, kTwoPi * 3), Complex(-0.5, -kTwoPi * 3), Complex(-0.2, kTwoPi * 7),
      Complex(-0.2, -kTwoPi * 7), Complex(-1.0, 0);
  return a;
}

struct Record {
  Eigen::VectorXd t;
  Eigen::MatrixXd x;  // 6 x m
};

// m samples every dt from 0 of the true system in six channels (fixed random modes), with
// white noise of `noise` times the clean signal's rms.
Record Synthetic(int m, double dt, double noise, unsigned seed) {
  std::mt19937 modes_rng(11);  // the same system for every record
  std::normal_distribution<double> g;
  const Eigen::VectorXcd alpha = TrueEigenvalues();
  Eigen::MatrixXcd phi(6, 5);
  for (int k = 0; k < 5; k += 2) {
    for (int i = 0; i < 6; ++i) phi(i, k) = Complex(g(modes_rng), k < 4 ? g(modes_rng) : 0.0);
    if (k < 4) phi.col(k + 1) = phi.col(k).conjugate();
  }
  Record r;
  r.t = Eigen::VectorXd::LinSpaced(m, 0.0, dt * (m - 1));
  r.x.resize(6, m);
  for (int j = 0; j < m; ++j) {
    Eigen::VectorXcd xj = Eigen::VectorXcd::Zero(6);
    for (int k = 0; k < 5; ++k) xj += phi.col(k) * std::exp(alpha(k) * r.t(j));
    r.x.col(j) = xj.real();
  }
  const double rms = std::sqrt(r.x.squaredNorm() / static_cast<double>(r.x.size()));
  std::mt19937 noise_rng(seed);
  for (double& v : r.x.reshaped()) v += noise * rms * g(noise_rng);
  return r;
}

// The largest relative error of the fitted eigenvalues, each matched to the nearest true one.
double EigenvalueError(const Eigen::VectorXcd& fitted) {
  const Eigen::VectorXcd truth = TrueEigenvalues();
  double worst = 0;
  for (Eigen::Index k = 0; k < truth.size(); ++k) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < fitted.size(); ++j)
      best = std::min(best, std::abs(fitted(j) - truth(k)) / std::abs(truth(k)));
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(Dmd, ExactAndOptimizedRecoverTheEigenvaluesOfCleanData) {
  const Record r = Synthetic(400, 0.01, 0.0, 1);
  const DmdModel exact = ExactDmd(r.x, 0.01, 5);
  OptimizedDmdSummary s;
  const DmdModel opt = OptimizedDmd(r.x, r.t, exact.eigenvalues, OptimizedDmdOptions{}, &s);
  std::printf(
      "clean data: exact DMD eigenvalue error %.2e, optimized %.2e (tolerance %.0e); "
      "optimized fit residual %.2e after %d iterations\n",
      EigenvalueError(exact.eigenvalues), EigenvalueError(opt.eigenvalues), kCleanTolerance,
      s.final_residual, s.iterations);
  EXPECT_LT(EigenvalueError(exact.eigenvalues), kCleanTolerance);
  EXPECT_LT(EigenvalueError(opt.eigenvalues), kCleanTolerance);
  // Both models reproduce the record.
  EXPECT_LT((exact.Evaluate(r.t) - r.x).norm() / r.x.norm(), 1e-8);
  EXPECT_LT((opt.Evaluate(r.t) - r.x).norm() / r.x.norm(), 1e-8);
  EXPECT_TRUE(opt.IsStable());
}

TEST(Dmd, OptimizedBeatsExactOnNoisyData) {
  // 5 % noise: exact DMD's one-step map is biased by the noise (its damping is wrong), the
  // whole-record fit is not. Over ten noise draws, every optimized fit is the better one.
  int better = 0;
  double exact_sum = 0, opt_sum = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Record r = Synthetic(400, 0.01, 0.05, seed);
    const DmdModel exact = ExactDmd(r.x, 0.01, 5);
    const DmdModel opt = OptimizedDmd(r.x, r.t, exact.eigenvalues, OptimizedDmdOptions{});
    const double e = EigenvalueError(exact.eigenvalues), o = EigenvalueError(opt.eigenvalues);
    exact_sum += e, opt_sum += o;
    better += o < e;
  }
  std::printf(
      "5 %% noise, 10 draws: mean eigenvalue error exact %.3e, optimized %.3e; optimized "
      "better in %d of 10\n",
      exact_sum / 10, opt_sum / 10, better);
  EXPECT_LT(opt_sum, exact_sum);
  EXPECT_EQ(better, 10);
}

TEST(Dmd, BaggedIntervalsCoverTheTruth) {
  // 200 noisy records, each fitted by bagging 25 halves: the 95 % intervals (1.96 standard
  // errors about the whole record's fit) of the five real parameters (3 damping rates, 2
  // frequencies) must cover the truth in 90-98 % of the 1000 cases.
  constexpr int kReplicates = 200;
  BaggingOptions o;
  o.members = 25;
  const Eigen::VectorXcd truth = TrueEigenvalues();
  int covered = 0, cases = 0, failed = 0;
  for (int rep = 0; rep < kReplicates; ++rep) {
    const Record r = Synthetic(200, 0.02, 0.05, 1000 + rep);
    const DmdModel exact = ExactDmd(r.x, 0.02, 5);
    o.seed = static_cast<unsigned>(rep + 1);
    const BaggedDmd bag = BaggedOptimizedDmd(r.x, r.t, exact.eigenvalues, o);
    failed += bag.failed_members;
    for (int k : {0, 2, 4}) {
      // The fit's eigenvalue nearest the truth's (pairs carry +- omega: compare the + member).
      Eigen::Index j = 0;
      for (Eigen::Index i = 1; i < bag.model.rank(); ++i)
        if (std::abs(bag.model.eigenvalues(i) - truth(k)) <
            std::abs(bag.model.eigenvalues(j) - truth(k)))
          j = i;
      const Complex fit = bag.model.eigenvalues(j);
      covered += std::abs(fit.real() - truth(k).real()) <= 1.96 * bag.real_std(j);
      ++cases;
      if (k < 4) {
        covered += std::abs(fit.imag() - truth(k).imag()) <= 1.96 * bag.imag_std(j);
        ++cases;
      }
    }
  }
  const double coverage = static_cast<double>(covered) / cases;
  std::printf(
      "bagged optimized DMD, %d records at 5 %% noise, 25 halves each: 95 %% intervals "
      "cover the truth in %.1f %% of %d cases (target 90-98 %%); %d member fits left "
      "out\n",
      kReplicates, 100 * coverage, cases, failed);
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.98);
}

TEST(Dmd, TheStableBoundHoldsAnUnstableStartAtTheLimitCycle) {
  // A growing start (Re = +0.3) on data of a pure oscillation: the bounded fit ends on Re = 0.
  Record r = Synthetic(300, 0.01, 0.0, 1);
  for (int j = 0; j < 300; ++j)
    for (int i = 0; i < 6; ++i) r.x(i, j) = std::cos(kTwoPi * 5 * r.t(j) + i);
  Eigen::VectorXcd start(2);
  start << Complex(0.3, kTwoPi * 5.2), Complex(0.3, -kTwoPi * 5.2);
  const DmdModel fit = OptimizedDmd(r.x, r.t, start, OptimizedDmdOptions{});
  EXPECT_TRUE(fit.IsStable());
  EXPECT_NEAR(fit.eigenvalues(0).real(), 0.0, 1e-8);
  EXPECT_NEAR(std::abs(fit.eigenvalues(0).imag()), kTwoPi * 5, 1e-8);
}

TEST(Dmd, BadInputIsRefused) {
  const Record r = Synthetic(50, 0.01, 0.0, 1);
  EXPECT_THROW(ExactDmd(r.x.leftCols(2), 0.01, 2), Error);
  EXPECT_THROW(ExactDmd(r.x, 0.0, 2), Error);
  EXPECT_THROW(OptimizedDmd(r.x, r.t.head(10), TrueEigenvalues(), {}), Error);
  BaggingOptions o;
  o.members = 1;
  EXPECT_THROW(BaggedOptimizedDmd(r.x, r.t, TrueEigenvalues(), o), Error);
}

TEST(Dmd, RoundTripsThroughItsFileBitForBit) {
  const Record r = Synthetic(100, 0.01, 0.01, 2);
  const DmdModel model = ExactDmd(r.x, 0.01, 5, 0.25);
  const std::string path =
      (std::filesystem::temp_directory_path() / "panto_dmd_round_trip.h5").string();
  {
    Hdf5Writer h5(path);
    WriteDmd(h5, "/model", model);
    h5.Commit();
  }
  const DmdModel back = ReadDmd(Hdf5Reader(path), "/model");
  std::filesystem::remove(path);
  EXPECT_EQ(back.t0_s, model.t0_s);
  EXPECT_EQ(back.eigenvalues, model.eigenvalues);
  EXPECT_EQ(back.modes, model.modes);
  EXPECT_EQ(back.amplitudes, model.amplitudes);
}

}  // namespace
}  // namespace panto::rom
