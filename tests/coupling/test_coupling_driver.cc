// The coupling driver and its accelerators on problems with known answers (the two-mass chain
// and the divergent maps are those of `panto verify`, coupling/verification.h).
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "panto/cases/verification.h"
#include "panto/coupling/acceleration.h"
#include "panto/coupling/coupling_driver.h"

namespace panto {
namespace {

TEST(TwoMassChain, LooseCouplingIsFirstOrder) {
  const double e1 = TwoMassChainError(CouplingMode::kLoose, 400);
  const double e2 = TwoMassChainError(CouplingMode::kLoose, 800);
  const double e3 = TwoMassChainError(CouplingMode::kLoose, 1600);
  const double order = std::log2(e2 / e3);
  std::printf("loose: errors %.3e %.3e %.3e, observed order %.2f (expected about 1: 0.8-1.2)\n", e1,
              e2, e3, order);
  EXPECT_NEAR(std::log2(e1 / e2), 1.0, 0.2);
  EXPECT_NEAR(order, 1.0, 0.2);
}

TEST(TwoMassChain, TightCouplingWithLinearInterfaceDataIsSecondOrder) {
  double iterations = 0;
  const double e1 = TwoMassChainError(CouplingMode::kTight, 50);
  const double e2 = TwoMassChainError(CouplingMode::kTight, 100);
  const double e3 = TwoMassChainError(CouplingMode::kTight, 200, &iterations);
  const double order = std::log2(e2 / e3);
  std::printf(
      "tight: errors %.3e %.3e %.3e, observed order %.2f (expected >= 1.9), %.2f "
      "iterations per window\n",
      e1, e2, e3, order, iterations);
  EXPECT_GE(std::log2(e1 / e2), 1.9);
  EXPECT_GE(order, 1.9);
}

// The structure predictor starts a window from the second partition advanced with the forces
// extrapolated, so its first pass already carries the window's own dynamics: fewer passes to
// the same tolerance than with the motion extrapolated, and the same solution: the coupling's
// error stays far below the time discretisation's (1.6e-3 at 200 windows).
TEST(TwoMassChain, StructurePredictorNeedsFewerPassesForTheSameSolution) {
  double structure = 0, extrapolation = 0;
  const double tol = 1e-5;
  const double es =
      TwoMassChainError(CouplingMode::kTight, 200, &structure, CouplingPredictor::kStructure, tol);
  const double ee = TwoMassChainError(CouplingMode::kTight, 200, &extrapolation,
                                      CouplingPredictor::kExtrapolation, tol);
  std::printf(
      "passes per window at tolerance %g: structure %.2f, extrapolation %.2f; errors %.6e and "
      "%.6e (expected: fewer passes, errors equal to 1 %%)\n",
      tol, structure, extrapolation, es, ee);
  EXPECT_LT(structure, extrapolation - 0.5);
  EXPECT_NEAR(es, ee, 1e-2 * ee);
}

int IterationsToRoot(AccelerationKind kind, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                     double tolerance, int cap, double* error) {
  AccelerationOptions options;
  options.kind = kind;
  options.relaxation = 0.1;
  InterfaceAccelerator acc(options);
  const Eigen::VectorXd root =
      (Eigen::MatrixXd::Identity(a.rows(), a.cols()) - a).partialPivLu().solve(b);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  acc.BeginWindow();
  for (int k = 1; k <= cap; ++k) {
    const Eigen::VectorXd h = a * x + b;  // evaluation k
    if ((h - x).norm() <= tolerance * std::max(1.0, h.norm())) {
      *error = (x - root).norm();
      return k;
    }
    x = acc.Next(x, h);
  }
  *error = (x - root).norm();
  return cap + 1;
}

TEST(Acceleration, IqnIlsSolvesAnAffineMapWithinNPlusOneIterations) {
  const int n = 6;
  const Eigen::MatrixXd a = DivergentMatrix(n);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b(i) = std::cos(0.7 * i);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
  const double radius = eig.eigenvalues().cwiseAbs().maxCoeff();
  double error = 0;
  const int k = IterationsToRoot(AccelerationKind::kIqnIls, a, b, 1e-10, 50, &error);
  // The residual vanished at evaluation k: the iterate built from the first k - 1 evaluations
  // (k - 2 difference columns) is the root. With n columns V spans the space, so k - 1 <= n + 1.
  std::printf(
      "affine map, n = %d, spectral radius %.2f: IQN-ILS reached the root after %d "
      "evaluations of H (bound n + 1 = %d), error %.1e\n",
      n, radius, k - 1, n + 1, error);
  EXPECT_GT(radius, 1.0);
  EXPECT_LE(k - 1, n + 1);
  EXPECT_LT(error, 1e-8);
}

TEST(Acceleration, AitkenConvergesWherePlainIterationDiverges) {
  // A scalar linear map with slope -3: plain iteration diverges, Aitken's secant finds the
  // root in two updates; and a vector map.
  Eigen::MatrixXd a(1, 1);
  a << -3.0;
  Eigen::VectorXd b(1);
  b << 2.0;
  double error = 0;
  const int k = IterationsToRoot(AccelerationKind::kAitken, a, b, 1e-12, 50, &error);
  std::printf("scalar map, slope -3: Aitken converged at evaluation %d, error %.1e\n", k, error);
  EXPECT_LE(k, 4);
  EXPECT_LT(error, 1e-10);
  const Eigen::MatrixXd av = DivergentMatrix(4) * 0.5;
  Eigen::VectorXd bv = Eigen::VectorXd::LinSpaced(4, 1.0, 2.0);
  const int kv = IterationsToRoot(AccelerationKind::kAitken, av, bv, 1e-8, 200, &error);
  std::printf("4-vector map: Aitken converged at evaluation %d, error %.1e\n", kv, error);
  EXPECT_LE(kv, 60);
  EXPECT_LT(error, 1e-6);
}

TEST(Acceleration, ConstantRelaxationIsTheDampedIteration) {
  AccelerationOptions options;
  options.kind = AccelerationKind::kConstant;
  options.relaxation = 0.25;
  InterfaceAccelerator acc(options);
  acc.BeginWindow();
  Eigen::VectorXd x(2), h(2);
  x << 1.0, 2.0;
  h << 3.0, -2.0;
  const Eigen::VectorXd next = acc.Next(x, h);
  EXPECT_DOUBLE_EQ(next(0), 1.5);
  EXPECT_DOUBLE_EQ(next(1), 1.0);
}

TEST(Acceleration, IqnIlsFilterDropsDependentColumnsAndReusesWindows) {
  // Reusing the columns of an earlier window on the same affine map: the second window
  // starts with the inverse Jacobian already known and converges in far fewer evaluations.
  const int n = 5;
  const Eigen::MatrixXd a = DivergentMatrix(n);
  AccelerationOptions options;
  options.kind = AccelerationKind::kIqnIls;
  options.relaxation = 0.1;
  options.reuse_windows = 2;
  InterfaceAccelerator acc(options);
  auto solve = [&](const Eigen::VectorXd& b) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    acc.BeginWindow();
    int k = 1;
    for (; k <= 50; ++k) {
      const Eigen::VectorXd h = a * x + b;
      if ((h - x).norm() <= 1e-10) break;
      x = acc.Next(x, h);
    }
    acc.EndWindow();
    return k;
  };
  const int first = solve(Eigen::VectorXd::Ones(n));
  const int second = solve(Eigen::VectorXd::LinSpaced(n, -1.0, 1.0));
  std::printf(
      "IQN-ILS with reuse: %d evaluations in the first window, %d in the second, %d "
      "columns kept of up to %d\n",
      first, second, acc.columns(), 2 * n);
  EXPECT_LE(first, n + 2);
  EXPECT_LE(second, 3);
  EXPECT_LE(acc.columns(), n);  // the filter keeps at most n independent columns
}

TEST(CouplingOptions, BadValuesAreNamed) {
  CouplingOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.tolerance = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("coupling.tolerance"), std::string::npos);
  o = CouplingOptions{};
  o.acceleration.relaxation = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("coupling.relaxation"), std::string::npos);
}

}  // namespace
}  // namespace panto
