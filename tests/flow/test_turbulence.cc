// The Spalart-Allmaras closure: its pointwise terms (panto/flow/spalart_allmaras.h) against
// the model's defining properties, and the solver's segregated nu~ equation: the free stream
// kept to round-off on a deforming mesh, SA-neg through a start that drives nu~ negative, SA's
// clipping, the eddy viscosity's share of the wall stress, and checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "flow_fixture.h"
#include "panto/core/error.h"
#include "panto/flow/spalart_allmaras.h"

namespace panto::flow {
namespace {

using testing::Condition;
using testing::Uniform;

// TMR's free stream nu~ = 3 nu gives mu_t / mu = 3 fv1(3) = 0.2104 (TMR: 0.210438).
TEST(SpalartAllmaras, FreeStreamEddyViscosityRatio) {
  const double ratio = sa::EddyViscosity(1.0, 3.0, 1.0);
  std::printf("free-stream mu_t / mu = %.6f (TMR 0.210438, tolerance 1e-6)\n", ratio);
  EXPECT_NEAR(ratio, 0.210438, 1e-6);
  EXPECT_DOUBLE_EQ(sa::Fv1(sa::kCv1), 0.5);
  EXPECT_EQ(sa::EddyViscosity(1.0, -3.0, 1.0), 0.0);  // SA-neg: no eddy viscosity below zero
}

// In the log layer, nu~ = kappa u_tau y and Omega = u_tau / (kappa y) (chi large, so fv2 and
// ft2 vanish): P - D + (1 + cb2) / sigma |grad nu~|^2 = u_tau^2 (cb1 - kappa^2 cw1 + (1 + cb2)
// kappa^2 / sigma) = 0 by the definition of cw1, the balance the model was calibrated on.
TEST(SpalartAllmaras, TheLogLayerBalances) {
  const double u_tau = 2.0, y = 0.01, nu = 1.5e-5 * 1e-4;  // chi = kappa u_tau y / nu ~ 1e7
  const double nt = sa::kKappa * u_tau * y;
  const sa::Source s = sa::Sources(1.0, nt, nu, u_tau / (sa::kKappa * y), y);
  const double diffusion = (1 + sa::kCb2) / sa::kSigma * std::pow(sa::kKappa * u_tau, 2);
  const double imbalance = (s.value + diffusion) / (sa::kCb1 * u_tau * u_tau);
  // What is left is fv2 ~ 1 / chi and 1 - fv1 ~ 1 / chi^3: a few parts in a million.
  std::printf("log layer: (P - D + diffusion) / (cb1 u_tau^2) = %.2e (tolerance 1e-5)\n",
              imbalance);
  EXPECT_NEAR(imbalance, 0.0, 1e-5);
}

// TMR's limiter of S-bar: continuous where it starts (S-bar = -cv2 Omega, S~ = 0.3 Omega), and
// S~ stays above 0.1 Omega however negative S-bar gets (fv2 < 0 at chi of a few).
TEST(SpalartAllmaras, TheModifiedVorticityIsLimitedContinuously) {
  const double omega = 100.0, nu = 1e-5;
  double lowest = omega;
  for (double chi = 0.5; chi < 200; chi *= 1.05)
    for (double d : {1e-5, 1e-4, 1e-3, 1e-2})
      lowest = std::min(lowest, sa::ModifiedVorticity(chi * nu, nu, omega, d));
  EXPECT_GT(lowest, 0.1 * omega);
  EXPECT_LT(lowest, 0.3 * omega);  // the limiter is reached
  // Across the switch: find d where S-bar = -cv2 Omega at chi = 10 and step either side.
  const double chi = 10, fv2 = 1 - chi / (1 + chi * sa::Fv1(chi));
  ASSERT_LT(fv2, 0);
  const double d = std::sqrt(chi * nu * fv2 / (sa::kKappa * sa::kKappa * -sa::kCv2 * omega));
  const double below = sa::ModifiedVorticity(chi * nu, nu, omega, d * (1 - 1e-9));
  const double above = sa::ModifiedVorticity(chi * nu, nu, omega, d * (1 + 1e-9));
  EXPECT_NEAR(below, 0.3 * omega, 1e-6 * omega);
  EXPECT_NEAR(above, 0.3 * omega, 1e-6 * omega);
}

// The implicit update's source derivative is the whole one, through S~, fw's r and ft2, not the
// frozen P / nu~ - 2 D / nu~: near a wall fw grows with r and the whole derivative is several
// times the frozen one, which made the update overshoot into a two-cycle on the flat plate.
// Checked against one-sided differences of the value either side (the S-bar limiter and r's
// cap at 10 are kinks, where it must lie between the two), over the boundary layer's range.
// The derivative is analytic, so it lies between them to round-off.
TEST(SpalartAllmaras, TheSourceDerivativeIsTheWholeOne) {
  const double rho = 1.3, nu = 1.4e-5;
  auto value = [&](double nt, double omega, double d) {
    return sa::Sources(rho, nt, nu, omega, d).value;
  };
  double worst = 0, frozen_off = 0;
  int points = 0;
  for (double chi : {0.05, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1000.0})
    for (double d : {3e-6, 2e-5, 1e-4, 1e-3, 1e-2})
      for (double omega : {1e2, 1e4, 1e5, 1e6}) {
        const double nt = chi * nu, h = 1e-6 * nt;
        const sa::Source s = sa::Sources(rho, nt, nu, omega, d);
        const double left = (s.value - value(nt - h, omega, d)) / h;
        const double right = (value(nt + h, omega, d) - s.value) / h;
        const double scale = std::abs(left) + std::abs(right) + rho * omega * 1e-6;
        const double outside = std::max(
            {0.0, s.derivative - std::max(left, right), std::min(left, right) - s.derivative});
        worst = std::max(worst, outside / scale);
        // How far the frozen derivative would be, for the record.
        const double frozen = (s.production - 2 * s.destruction) / nt;
        frozen_off = std::max(frozen_off, std::abs(frozen - 0.5 * (left + right)) / scale);
        ++points;
      }
  std::printf(
      "SA source derivative over %d points: at most %.1e outside the one-sided "
      "differences (tolerance 1e-8); the frozen one off by up to %.2f\n",
      points, worst, frozen_off);
  EXPECT_LT(worst, 1e-8);
}

// SA-neg below zero: production and destruction both drive nu~ back up (the source is positive
// and its derivative negative), and the diffusion coefficient stays positive where mu + rho nu~
// would not (its least is 0.9 % of mu / sigma, near chi = -1.4), continuous through zero.
TEST(SpalartAllmaras, TheNegativeBranchDrivesNuTildeBackToZero) {
  const double nu = 1.5e-5;
  for (double chi : {-0.1, -1.0, -5.0, -50.0}) {
    const sa::Source s = sa::Sources(1.2, chi * nu, nu, 500.0, 1e-3);
    EXPECT_GT(s.value, 0) << chi;
    EXPECT_LT(s.derivative, 0) << chi;
  }
  double lowest = 1e300;
  for (double chi = -100; chi <= 100; chi += 0.01)
    lowest = std::min(lowest, sa::DiffusionCoefficient(1.0, chi * nu, nu) / (nu / sa::kSigma));
  std::printf("SA-neg diffusion coefficient over chi in [-100, 100]: at least %.3f of mu/sigma\n",
              lowest);
  EXPECT_GT(lowest, 0.005);
  EXPECT_LT(lowest, 0.02);
  EXPECT_NEAR(sa::DiffusionCoefficient(1.0, -1e-12, nu), sa::DiffusionCoefficient(1.0, 0, nu),
              1e-11);
}

// Spalding's law is one curve through the viscous sublayer (y+ = u+) and the log layer
// (u+ = ln(y+) / kappa + B), and SpaldingUPlus inverts Re_y = u+ y+(u+) over thirteen decades.
TEST(SpalartAllmaras, SpaldingsLawJoinsTheSublayerAndTheLogLayer) {
  const double sublayer = sa::SpaldingYPlus(0.5) / 0.5 - 1;
  const double log_layer = 30.0 - (std::log(sa::SpaldingYPlus(30.0)) / sa::kKappa + 5.0);
  std::printf(
      "Spalding: y+/u+ - 1 at u+ = 0.5: %.2e (tolerance 1e-3); u+ - log law at u+ = 30: "
      "%.2e (tolerance 0.01)\n",
      sublayer, log_layer);
  EXPECT_LT(std::abs(sublayer), 1e-3);
  EXPECT_LT(std::abs(log_layer), 0.01);
  double worst = 0;
  for (double re_y = 1e-4; re_y < 1e9; re_y *= 3.7) {
    const double u = sa::SpaldingUPlus(re_y);
    worst = std::max(worst, std::abs(u * sa::SpaldingYPlus(u) / re_y - 1));
  }
  std::printf(
      "Spalding inverted for Re_y 1e-4..1e9: worst relative residual %.2e (tolerance "
      "1e-10)\n",
      worst);
  EXPECT_LT(worst, 1e-10);
  EXPECT_EQ(sa::SpaldingUPlus(0.0), 0.0);
}

// The wall face's eddy viscosity gives Spalding's stress through the thin-layer form, and none
// in the viscous sublayer, where the stress is the laminar mu U / y.
TEST(SpalartAllmaras, TheWallFunctionGivesSpaldingsStress) {
  const double rho = 1.2, mu = 1.8e-5, y = 5e-4;
  for (double u : {1.0, 30.0, 100.0}) {
    const sa::WallFriction wf = sa::WallFunction(rho, mu, u, y);
    const double y_plus = y * wf.u_tau * rho / mu;
    EXPECT_NEAR((mu + wf.mu_t) * u / y / (rho * wf.u_tau * wf.u_tau), 1.0, 1e-12) << u;
    EXPECT_NEAR(sa::SpaldingYPlus(u / wf.u_tau), y_plus, 1e-9 * y_plus) << u;
  }
  const sa::WallFriction sublayer = sa::WallFunction(rho, mu, 1e-3, 1e-5);  // y+ ~ 0.03
  EXPECT_LT(sublayer.mu_t, 1e-6 * mu);
  const sa::WallFriction still = sa::WallFunction(rho, mu, 0.0, y);
  EXPECT_EQ(still.u_tau, 0.0);
  EXPECT_EQ(still.mu_t, 0.0);
}

FlowOptions Turbulent(TurbulenceModel model) {
  FlowOptions o = testing::NonDimensional(1e-3);
  o.turbulence.model = model;
  return o;
}

// A uniform stream with nu~ = 3 nu on a mixed, distorted mesh whose cells change area by up
// to 15 %: without a wall (infinite distance) and without vorticity the sources vanish, so nu~
// must stay uniform to round-off, which needs its fluxes and time term to satisfy the mesh's
// geometric conservation law as the mean flow's do.
TEST(SpalartAllmarasSolver, AUniformStreamStaysUniformOnADeformingMesh) {
  const Mesh mesh = testing::DistortedMixedSquare();
  const State w_inf(1.0, 0.3, 0.1, 1.0);
  FlowOptions o = Turbulent(TurbulenceModel::kSaNeg);
  o.time.max_inner = 5;
  std::vector<BoundaryCondition> bcs;
  for (const auto& g : mesh.groups())
    bcs.push_back(Condition(g.name, BoundaryKind::kFarfield, Uniform(w_inf)));
  FlowSolver s(mesh, o, bcs);
  s.Initialize(Uniform(w_inf));
  const double nt_inf = 3.0 * 1e-3 / 1.0;  // 3 mu / rho
  ASSERT_NEAR(s.nu_tilde()[0], nt_inf, 1e-15);
  const std::vector<Vec2> reference = mesh.nodes();
  double t = 0;
  for (int k = 0; k < 24; ++k) {
    const double dt = k % 2 ? 0.03 : 0.05;
    t += dt;
    ASSERT_FALSE(s.Step(dt, testing::BumpedNodes(reference, t)).failed);
  }
  const double nt_deviation = (s.nu_tilde().array() / nt_inf - 1.0).abs().maxCoeff();
  const double deviation = testing::MaxDeviation(s, ToConservative(w_inf, 1.4));
  std::printf("deforming mesh with SA-neg: nu~ deviation %.3g, mean flow %.3g (tolerance 1e-12)\n",
              nt_deviation, deviation);
  EXPECT_LT(nt_deviation, 1e-12);
  EXPECT_LT(deviation, 1e-12);
}

// A channel 2 long and 0.1 high between a no-slip floor and a slip lid, driven by a uniform
// inflow at M = 0.2 and a Reynolds number of 1e5 over its length: a developing boundary layer
// some ten cells thick, in which nu~ grows from the free stream's value.
struct Channel {
  Mesh mesh;
  std::vector<BoundaryCondition> bcs;
};
const State kChannelInflow(1.0, 0.2, 0.0, 1.0 / 1.4);  // R = 1, gamma = 1.4: c = 1

Channel MakeChannel() {
  Channel ch{Mesh::Build(testing::Rectangle(2.0, 0.1, 40, 20, false)), {}};
  ch.bcs = {Condition("left", BoundaryKind::kInflow, Uniform(kChannelInflow)),
            Condition("right", BoundaryKind::kOutflow, Uniform(kChannelInflow)),
            Condition("bottom", BoundaryKind::kWall), Condition("top", BoundaryKind::kSlip)};
  return ch;
}

FlowOptions ChannelOptions(TurbulenceModel model) {
  FlowOptions o = testing::NonDimensional(0.2 * 2.0 / 1e5);
  o.turbulence.model = model;
  o.reference.velocity_mps = 0.2;
  o.time.max_inner = 30;
  return o;
}

// SA-neg through a start that puts nu~ at -20 nu over the upstream half of the channel: every
// step succeeds, the eddy viscosity is zero wherever nu~ < 0, and the negative values are
// driven back towards zero as they are carried downstream. SA from the same start clips them
// at the first update.
TEST(SpalartAllmarasSolver, ANegativeStartRunsWithSaNegAndIsClippedBySa) {
  const Channel ch = MakeChannel();
  for (TurbulenceModel model : {TurbulenceModel::kSaNeg, TurbulenceModel::kSa}) {
    const FlowOptions o = ChannelOptions(model);
    FlowSolver s(ch.mesh, o, ch.bcs);
    s.Initialize(Uniform(kChannelInflow));
    const double nu = o.gas.viscosity_pa_s / kChannelInflow[0];
    Eigen::VectorXd start = s.nu_tilde();
    for (int c = 0; c < ch.mesh.num_cells(); ++c)
      if (ch.mesh.cell_centroid(c).x() < 1.0) start[c] = -20.0 * nu;
    s.SetNuTilde(start);
    for (int c = 0; c < ch.mesh.num_cells(); ++c)
      if (start[c] < 0) {
        ASSERT_EQ(s.eddy_viscosity()[c], 0.0);
      }
    const StepReport first = s.Step(0.05);
    ASSERT_FALSE(first.failed) << first.message;
    const double after_one = s.nu_tilde().minCoeff() / nu;
    for (int k = 0; k < 19; ++k) {
      const StepReport r = s.Step(0.05);
      ASSERT_FALSE(r.failed) << r.message;
    }
    const double after_twenty = s.nu_tilde().minCoeff() / nu;
    std::printf("%s from nu~ = -20 nu: min nu~ / nu %.3g after one step, %.3g after twenty\n",
                NameOf(TurbulenceModelNames(), model).c_str(), after_one, after_twenty);
    for (int c = 0; c < ch.mesh.num_cells(); ++c)
      if (s.nu_tilde()[c] < 0) {
        EXPECT_EQ(s.eddy_viscosity()[c], 0.0);
      }
    if (model == TurbulenceModel::kSa) {
      EXPECT_GE(after_one, 0.0);
    } else {
      EXPECT_LT(after_one, -19.0);  // SA-neg keeps the negative values and works them off
      EXPECT_GT(after_twenty, after_one);
    }
  }
}

// SA-neg is SA wherever nu~ stays positive: from the free stream's nu~ the channel's boundary
// layer develops the same under both, to the bit, as long as SA-neg's nu~ never undershoots.
TEST(SpalartAllmarasSolver, SaNegIsSaWhereNuTildeStaysPositive) {
  const Channel ch = MakeChannel();
  double drag[2], lowest = 1e300;
  Eigen::VectorXd nt[2];
  int k = 0;
  for (TurbulenceModel model : {TurbulenceModel::kSa, TurbulenceModel::kSaNeg}) {
    FlowSolver s(ch.mesh, ChannelOptions(model), ch.bcs);
    s.Initialize(Uniform(kChannelInflow));
    for (int n = 0; n < 20; ++n) {
      ASSERT_FALSE(s.Step(0.05).failed);
      if (model == TurbulenceModel::kSaNeg) lowest = std::min(lowest, s.nu_tilde().minCoeff());
    }
    drag[k] = s.Force("bottom").total().x();
    nt[k++] = s.nu_tilde();
  }
  std::printf("channel floor's drag: SA %.10g, SA-neg %.10g; SA-neg's lowest nu~ %.3g m^2/s\n",
              drag[0], drag[1], lowest);
  ASSERT_GE(lowest, 0.0);  // the premise: no undershoot
  EXPECT_EQ(drag[0], drag[1]);
  EXPECT_EQ(nt[0], nt[1]);
}

// The eddy viscosity enters the momentum equation: a shear wave u = U sin(k y) in a periodic
// box decays at (nu + nu_t) k^2. With nu~ = 100 nu (nu_t = 100 fv1(100) nu = 99.97 nu), no
// wall (no destruction) and a weak wave (production raises nu~ by about 1 % over the run), the
// decay rate must be that of the eddy viscosity, within 5 %, and 100 times the laminar one.
TEST(SpalartAllmarasSolver, TheEddyViscosityDiffusesAShearWave) {
  const int n = 32;
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 1.0, n, n, false),
                                {{"left", "right"}, {"bottom", "top"}});
  const double nu = 1e-4, amplitude = 0.05, k = 2 * std::numbers::pi, t_end = 1.0;
  auto wave = [&](const Vec2& x, double) {
    return State(1.0, amplitude * std::sin(k * x.y()), 0.0, 1.0 / 1.4);
  };
  double rate[2];
  int m = 0;
  for (TurbulenceModel model : {TurbulenceModel::kNone, TurbulenceModel::kSaNeg}) {
    FlowOptions o = testing::NonDimensional(nu);
    o.turbulence.model = model;
    o.turbulence.freestream_ratio = 100;
    o.reference.velocity_mps = amplitude;
    FlowSolver s(mesh, o, {});
    s.Initialize(wave);
    for (int step = 0; step < 20; ++step) ASSERT_FALSE(s.Step(t_end / 20).failed);
    // The wave's amplitude: its projection on sin(k y).
    double a = 0;
    for (int c = 0; c < mesh.num_cells(); ++c)
      a += 2 * s.primitive()(1, c) * std::sin(k * mesh.cell_centroid(c).y()) * mesh.cell_area(c);
    rate[m++] = -std::log(a / amplitude) / t_end;
  }
  const double expected = (1 + 100 * sa::Fv1(100)) * nu * k * k;
  std::printf(
      "shear wave decay rate: laminar %.4g (nu k^2 = %.4g), SA-neg %.4g ((nu + nu_t) "
      "k^2 = %.4g, tolerance 5 %%)\n",
      rate[0], nu * k * k, rate[1], expected);
  EXPECT_NEAR(rate[0] / (nu * k * k), 1.0, 0.05);
  EXPECT_NEAR(rate[1] / expected, 1.0, 0.05);
}

// Under the wall function the channel floor's stress is Spalding's for each first cell's
// velocity at its centre's distance (to what the thin-layer form leaves out: the wall-parallel
// derivative of the normal velocity in the developing layer, mu dv/dx), and each first cell's
// nu~ is kappa u_tau d, SA's own near-wall solution (set from the evaluation before the step's
// last mean-flow update, so to the inner iterations' tolerance, not to round-off).
TEST(SpalartAllmarasSolver, TheWallFunctionSetsTheWallStressAndTheFirstCellsNuTilde) {
  const Channel ch = MakeChannel();
  FlowOptions o = ChannelOptions(TurbulenceModel::kSaNeg);
  o.turbulence.wall_treatment = WallTreatment::kWallFunction;
  FlowSolver s(ch.mesh, o, ch.bcs);
  s.Initialize(Uniform(kChannelInflow));
  for (int n = 0; n < 20; ++n) ASSERT_FALSE(s.Step(0.05).failed);
  const double mu = o.gas.viscosity_pa_s;
  double worst_stress = 0, worst_nt = 0, y_plus_max = 0;
  for (const FlowSolver::FaceLoad& f : s.FaceLoads("bottom")) {
    const State w = s.primitive().col(f.cell);
    const double y = (ch.mesh.cell_centroid(f.cell) - f.centroid).norm();
    const sa::WallFriction wf = sa::WallFunction(w[0], mu, std::abs(w[1]), y);
    const double stress = f.viscous.x() / f.length;
    worst_stress = std::max(worst_stress, std::abs(stress / (w[0] * wf.u_tau * wf.u_tau) - 1));
    const double nt = sa::kKappa * wf.u_tau * s.wall_distance()[f.cell];
    worst_nt = std::max(worst_nt, std::abs(s.nu_tilde()[f.cell] / nt - 1));
    y_plus_max = std::max(y_plus_max, y * wf.u_tau * w[0] / mu);
  }
  std::printf(
      "wall function on the channel floor (first cells' y+ up to %.3g): stress against "
      "Spalding's %.2e (tolerance 1e-3), first cells' nu~ against kappa u_tau d %.2e "
      "(tolerance 1e-2)\n",
      y_plus_max, worst_stress, worst_nt);
  EXPECT_LT(worst_stress, 1e-3);
  EXPECT_LT(worst_nt, 1e-2);
}

// `flow.turbulence.coupling: jacobi` (the wall-function cases' choice) gives the mean flow's
// update the eddy viscosity of the iteration's start and saves gauss_seidel's extra residual
// evaluation: under the wall function both converge each step to the inner tolerance, and to
// the same state within it.
TEST(SpalartAllmarasSolver, JacobiSavesAnEvaluationAnIterationAndConvergesToTheSameSteps) {
  const Channel ch = MakeChannel();
  struct Result {
    Eigen::Matrix4Xd u;
    Eigen::VectorXd nu_tilde;
    long evaluations = 0;
    int iterations = 0;
  };
  auto run = [&](TurbulenceCoupling coupling) {
    FlowOptions o = ChannelOptions(TurbulenceModel::kSaNeg);
    o.turbulence.wall_treatment = WallTreatment::kWallFunction;
    o.turbulence.coupling = coupling;
    o.time.inner_solver = InnerSolver::kNewtonKrylov;  // as the panhead's cases
    o.time.inner_tolerance = 1e-4;
    FlowSolver s(ch.mesh, o, ch.bcs);
    s.Initialize(Uniform(kChannelInflow));
    Result r;
    const long before = s.residual_evaluations();
    for (int n = 0; n < 10; ++n) {
      const StepReport step = s.Step(0.05);
      EXPECT_FALSE(step.failed);
      EXPECT_TRUE(step.converged) << "step " << n;
      r.iterations += step.inner_iterations;
    }
    r.evaluations = s.residual_evaluations() - before;
    r.u = s.conservative();
    r.nu_tilde = s.nu_tilde();
    return r;
  };
  const Result gs = run(TurbulenceCoupling::kGaussSeidel);
  const Result jacobi = run(TurbulenceCoupling::kJacobi);
  const double du = (jacobi.u - gs.u).cwiseAbs().maxCoeff() / gs.u.cwiseAbs().maxCoeff();
  const double dnt =
      (jacobi.nu_tilde - gs.nu_tilde).cwiseAbs().maxCoeff() / gs.nu_tilde.cwiseAbs().maxCoeff();
  std::printf(
      "wall-function channel, 10 steps to 1e-4: gauss_seidel %d inner iterations, %ld "
      "evaluations; jacobi %d, %ld; states differ by %.1e (mean flow) and %.1e (nu~) of their "
      "largest (tolerance 1e-6)\n",
      gs.iterations, gs.evaluations, jacobi.iterations, jacobi.evaluations, du, dnt);
  EXPECT_LT(du, 1e-6);
  EXPECT_LT(dnt, 1e-6);
  // One evaluation fewer an inner iteration, less what extra iterations jacobi may take.
  EXPECT_LT(static_cast<double>(jacobi.evaluations) / jacobi.iterations,
            static_cast<double>(gs.evaluations) / gs.iterations - 0.5);
}

// A checkpoint holds nu~ and its history: steps after a restore repeat those after the save
// bit for bit (with the start of each step extrapolated in time too, which reads nu~ at t^n-1,
// there under the wall function), and a laminar checkpoint is refused by a turbulent solver.
TEST(SpalartAllmarasSolver, ACheckpointRestoresNuTilde) {
  const Channel ch = MakeChannel();
  for (bool extrapolate : {false, true}) {
    FlowOptions o = ChannelOptions(TurbulenceModel::kSaNeg);
    o.time.extrapolate_guess = extrapolate;
    // The wall function's stress and first-cell nu~ come from the state alone.
    if (extrapolate) o.turbulence.wall_treatment = WallTreatment::kWallFunction;
    FlowSolver s(ch.mesh, o, ch.bcs);
    s.Initialize(Uniform(kChannelInflow));
    for (int n = 0; n < 3; ++n) ASSERT_FALSE(s.Step(0.05).failed);
    const FlowSolver::Checkpoint saved = s.Save();
    for (int n = 0; n < 2; ++n) ASSERT_FALSE(s.Step(0.05).failed);
    const Eigen::VectorXd first = s.nu_tilde();
    const Eigen::Matrix4Xd first_u = s.conservative();
    s.Restore(saved);
    for (int n = 0; n < 2; ++n) ASSERT_FALSE(s.Step(0.05).failed);
    EXPECT_EQ(s.nu_tilde(), first) << "extrapolate " << extrapolate;
    EXPECT_EQ(s.conservative(), first_u) << "extrapolate " << extrapolate;
  }
  FlowSolver s(ch.mesh, ChannelOptions(TurbulenceModel::kSaNeg), ch.bcs);
  s.Initialize(Uniform(kChannelInflow));

  FlowSolver laminar(ch.mesh, ChannelOptions(TurbulenceModel::kNone), ch.bcs);
  laminar.Initialize(Uniform(kChannelInflow));
  EXPECT_THROW(s.Restore(laminar.Save()), Error);
}

// A turbulent flow needs dual time and a viscous gas.
TEST(SpalartAllmarasSolver, OptionsItCannotRunWithAreRefused) {
  FlowOptions o = ChannelOptions(TurbulenceModel::kSaNeg);
  std::string error;
  o.time.scheme = TimeScheme::kExplicitRk3;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("flow.turbulence.model"), std::string::npos) << error;
  o = ChannelOptions(TurbulenceModel::kSaNeg);
  o.gas.viscosity_pa_s = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("viscous"), std::string::npos) << error;
  o = ChannelOptions(TurbulenceModel::kSaNeg);
  o.turbulence.freestream_ratio = std::nan("");
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("flow.turbulence.freestream_ratio"), std::string::npos) << error;
  o = ChannelOptions(TurbulenceModel::kNone);
  o.turbulence.wall_treatment = WallTreatment::kWallFunction;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("flow.turbulence.wall_treatment"), std::string::npos) << error;
}

}  // namespace
}  // namespace panto::flow
