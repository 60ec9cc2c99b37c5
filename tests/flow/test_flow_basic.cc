// The flow solver's first rungs: free-stream preservation on a distorted mixed mesh, Sod's
// shock tube against the exact solution, reproducibility across thread counts.
#include <gtest/gtest.h>

#include <cmath>

#include "flow_fixture.h"
#include "panto/tunnel/quasi1d.h"

namespace panto::flow {
namespace {

using testing::Condition;
using testing::Uniform;

// Round-off: the residual of a uniform state is a sum of cancelling face fluxes of size p S.
constexpr double kFreeStreamTolerance = 1e-12;

using testing::MaxDeviation;

// testing::Rectangle's four sides as slip walls: a closed channel.
std::vector<BoundaryCondition> SlipBox() {
  std::vector<BoundaryCondition> bcs;
  for (const char* g : {"left", "right", "bottom", "top"})
    bcs.push_back(Condition(g, BoundaryKind::kSlip));
  return bcs;
}

TEST(FlowFreeStream, PreservedOnADistortedMixedMesh) {
  MeshData data = testing::Rectangle(1.0, 1.0, 16, 16, false);
  testing::SplitHalfTheQuads(data);
  testing::Distort(data, 1.0 / 16, 0.3);
  const Mesh mesh = Mesh::Build(data);
  const State w_inf(1.0, 0.3, 0.1, 1.0);  // Mach 0.27, oblique
  const State u_inf = ToConservative(w_inf, 1.4);
  for (TimeScheme scheme : {TimeScheme::kDualTimeBdf2, TimeScheme::kExplicitRk3}) {
    for (LimiterKind limiter : {LimiterKind::kNone, LimiterKind::kVenkatakrishnan}) {
      FlowOptions o = testing::NonDimensional(1e-3);
      o.time.scheme = scheme;
      o.numerics.limiter = limiter;
      o.time.max_inner = 5;
      std::vector<BoundaryCondition> bcs;
      for (const char* g : {"left", "right", "bottom", "top"})
        bcs.push_back(Condition(g, BoundaryKind::kFarfield, Uniform(w_inf)));
      FlowSolver s(mesh, o, bcs);
      s.Initialize(Uniform(w_inf));
      const double dt = scheme == TimeScheme::kExplicitRk3 ? s.StableTimeStep(0.8) : 0.05;
      for (int k = 0; k < 20; ++k) ASSERT_FALSE(s.Step(dt).failed);
      const double deviation = MaxDeviation(s, u_inf);
      std::printf("free stream, %s, limiter %s: max deviation %.3g (tolerance %.0e)\n",
                  NameOf(TimeSchemeNames(), scheme).c_str(),
                  NameOf(LimiterNames(), limiter).c_str(), deviation, kFreeStreamTolerance);
      EXPECT_LT(deviation, kFreeStreamTolerance);
    }
  }
}

TEST(FlowFreeStream, PreservedThroughPeriodicFaces) {
  MeshData data = testing::Rectangle(1.0, 1.0, 12, 12, true);
  testing::Distort(data, 1.0 / 12, 0.25);
  const Mesh mesh = Mesh::Build(data, {{"left", "right"}, {"bottom", "top"}});
  const State w_inf(1.0, 0.5, -0.2, 1.0);
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  FlowSolver s(mesh, o, {});
  s.Initialize(Uniform(w_inf));
  const double dt = s.StableTimeStep(0.8);
  for (int k = 0; k < 30; ++k) ASSERT_FALSE(s.Step(dt).failed);
  EXPECT_LT(MaxDeviation(s, ToConservative(w_inf, 1.4)), kFreeStreamTolerance);
}

// Sod's problem along a channel of slip walls: density against the exact Riemann solution.
double SodL1(int nx, bool triangles, LimiterKind limiter) {
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 0.05, nx, 2, triangles));
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  o.numerics.limiter = limiter;
  o.reference.length_m = 0.05;
  FlowSolver s(mesh, o, SlipBox());
  s.Initialize([](const Vec2& x, double) {
    return x.x() < 0.5 ? State(1.0, 0, 0, 1.0) : State(0.125, 0, 0, 0.1);
  });
  const double t_end = 0.2;
  while (s.time() < t_end - 1e-12) {
    const double dt = std::min(s.StableTimeStep(0.6), t_end - s.time());
    const StepReport r = s.Step(dt);
    EXPECT_FALSE(r.failed) << r.message;
    if (r.failed) return 1.0;
  }
  double l1 = 0, area = 0;
  for (int c = 0; c < mesh.num_cells(); ++c) {
    double rho, u, p;
    ExactRiemann(1.4, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1, (mesh.cell_centroid(c).x() - 0.5) / t_end,
                 &rho, &u, &p);
    l1 += std::abs(s.conservative()(0, c) - rho) * mesh.cell_area(c);
    area += mesh.cell_area(c);
  }
  return l1 / area;
}

TEST(FlowSod, DensityAgainstTheExactSolution) {
  // Second-order limited schemes give L1(rho) of 2e-3 to 4e-3 at 200 cells across; triangles
  // (two per square, diagonals alternating) add dissipation across the diagonals.
  constexpr double kL1At200 = 4.5e-3, kL1TrianglesAt200 = 8e-3;
  const double quads = SodL1(200, false, LimiterKind::kVenkatakrishnan);
  const double tris = SodL1(200, true, LimiterKind::kVenkatakrishnan);
  const double bj = SodL1(200, false, LimiterKind::kBarthJespersen);
  const double coarse = SodL1(100, false, LimiterKind::kVenkatakrishnan);
  std::printf(
      "Sod L1(rho): 200 quads %.4g, 200 triangle columns %.4g, Barth-Jespersen %.4g, "
      "100 quads %.4g (bounds %.1e, triangles %.1e); ratio 100/200 = %.2f\n",
      quads, tris, bj, coarse, kL1At200, kL1TrianglesAt200, coarse / quads);
  EXPECT_LT(quads, kL1At200);
  EXPECT_LT(tris, kL1TrianglesAt200);
  EXPECT_LT(bj, kL1At200);
  // Discontinuities converge at first order or a little less: halving h must cut the error.
  EXPECT_GT(coarse / quads, 1.4);
}

TEST(FlowParallel, ResultsIndependentOfTheThreadCount) {
  MeshData data = testing::Rectangle(1.0, 1.0, 20, 20, true);
  testing::Distort(data, 0.05, 0.2);
  const Mesh mesh = Mesh::Build(data, {{"left", "right"}, {"bottom", "top"}});
  for (InnerSolver inner : {InnerSolver::kLuSgs, InnerSolver::kNewtonKrylov}) {
    Eigen::Matrix4Xd result[2];
    for (int threads : {1, 2}) {
      FlowOptions o = testing::NonDimensional(1e-3);
      o.time.threads = threads;
      o.time.inner_solver = inner;
      FlowSolver s(mesh, o, {});
      s.Initialize([](const Vec2& x, double) {
        return State(1.0, 0.2 + 0.1 * std::sin(6.283 * x.y()), 0.1 * std::cos(6.283 * x.x()), 1.0);
      });
      for (int k = 0; k < 5; ++k) ASSERT_FALSE(s.Step(0.02).failed);
      result[threads - 1] = s.conservative();
    }
    EXPECT_EQ((result[0] - result[1]).cwiseAbs().maxCoeff(), 0.0)
        << NameOf(InnerSolverNames(), inner);
  }
}

// The inner solvers' tests: a distorted periodic unit square of 32 x 32 cells and a smooth
// state with waves in every variable but the pressure.
Mesh DistortedPeriodicSquare() {
  MeshData data = testing::Rectangle(1.0, 1.0, 32, 32, true);
  testing::Distort(data, 1.0 / 32, 0.2);
  return Mesh::Build(data, {{"left", "right"}, {"bottom", "top"}});
}
State WavyState(const Vec2& x, double) {
  return State(1.0 + 0.05 * std::sin(6.283 * x.x()), 0.3 + 0.1 * std::sin(6.283 * x.y()),
               0.1 * std::cos(6.283 * x.x()), 1.0);
}

// Both inner solvers solve the same BDF2 step; Newton-Krylov gets there with fewer residual
// evaluations when the physical step is long (acoustic CFL number about 11 here): each Newton
// step costs at most 21 evaluations and 20 sweeps, an LU-SGS iteration one of each.
TEST(FlowInnerSolver, NewtonKrylovSolvesTheSameStepInFewerIterations) {
  const Mesh mesh = DistortedPeriodicSquare();
  const StateFunction initial = WavyState;
  Eigen::Matrix4Xd result[2];
  int iterations[2];
  double drop[2];
  for (InnerSolver inner : {InnerSolver::kLuSgs, InnerSolver::kNewtonKrylov}) {
    FlowOptions o = testing::NonDimensional(1e-3);
    o.time.inner_solver = inner;
    o.time.inner_tolerance = 1e-8;
    o.time.max_inner = inner == InnerSolver::kLuSgs ? 2000 : 40;
    o.time.krylov_dimension = 20;
    FlowSolver s(mesh, o, {});
    s.Initialize(initial);
    const StepReport r = s.Step(0.3);
    const int k = inner == InnerSolver::kLuSgs ? 0 : 1;
    result[k] = s.conservative();
    iterations[k] = r.inner_iterations;
    drop[k] = r.residual_drop;
  }
  const double difference = (result[0] - result[1]).cwiseAbs().maxCoeff();
  std::printf(
      "one long BDF step: LU-SGS %d iterations (drop %.2g), Newton-Krylov %d Newton "
      "steps (drop %.2g); states differ by %.3g (tolerance 1e-6)\n",
      iterations[0], drop[0], iterations[1], drop[1], difference);
  EXPECT_LE(drop[0], 1e-8);
  EXPECT_LE(drop[1], 1e-8);
  EXPECT_LT(difference, 1e-6);
  EXPECT_LT(iterations[1] * 21, iterations[0]);  // fewer residual evaluations, not only steps
}

// An extrapolated start begins nearer the step's solution; its inner tolerance is still a drop
// from the previous state's residual, so it asks the same of the step as a plain start does:
// the same reference norm (bit for bit on a fixed mesh, where the previous step left the limiter
// of that state), the same tolerance met, fewer residual evaluations.
TEST(FlowInnerSolver, AnExtrapolatedStartMeetsTheSameToleranceInFewerEvaluations) {
  const Mesh mesh = DistortedPeriodicSquare();
  const StateFunction initial = WavyState;
  StepReport second[2];
  long evaluations[2];
  Eigen::Matrix4Xd result[2];
  for (int k = 0; k < 2; ++k) {
    FlowOptions o = testing::NonDimensional(1e-3);
    o.time.inner_solver = InnerSolver::kNewtonKrylov;
    o.time.inner_tolerance = 1e-3;
    o.time.max_inner = 10;
    o.time.krylov_dimension = 20;
    o.time.extrapolate_guess = k == 1;
    FlowSolver s(mesh, o, {});
    s.Initialize(initial);
    ASSERT_TRUE(s.Step(0.02).converged);  // nothing to extrapolate from: the same first step
    const long before = s.residual_evaluations();
    second[k] = s.Step(0.02);
    evaluations[k] = s.residual_evaluations() - before;
    result[k] = s.conservative();
  }
  const double difference = (result[0] - result[1]).cwiseAbs().maxCoeff();
  std::printf(
      "second step: plain start %ld residual evaluations (drop %.2g), extrapolated %ld (drop "
      "%.2g, against the same reference norm %.6g and %.6g); states differ by %.2g\n",
      evaluations[0], second[0].residual_drop, evaluations[1], second[1].residual_drop,
      second[0].initial_norm, second[1].initial_norm, difference);
  EXPECT_EQ(second[1].initial_norm, second[0].initial_norm);
  EXPECT_TRUE(second[0].converged);
  EXPECT_TRUE(second[1].converged);
  EXPECT_LT(evaluations[1], evaluations[0]);
  EXPECT_LT(difference, 1e-4);  // both within the inner tolerance of the same step
}

// A version of Toro's "123" problem (two rarefactions running apart, a low-pressure region
// left in the middle) with implicit steps beyond the acoustic limit: inner updates overshoot
// the low pressure into negative values. They are halved, not fatal, and the step goes on to
// a physical state.
struct VacuumRun {
  int halved = 0, backtracked = 0, failed_steps = 0;
  double min_pressure = 1e300;
  double max_residual_drop = 0;  // the largest final over first residual of a step
};
VacuumRun RunTowardsVacuum(double dt, InnerSolver inner, double speed, int max_inner = 0,
                           double jump_growth = 10) {
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 0.05, 100, 2, false));
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.inner_solver = inner;
  o.time.max_inner = max_inner > 0 ? max_inner : inner == InnerSolver::kLuSgs ? 40 : 6;
  o.time.jump_growth = jump_growth;
  o.time.inner_tolerance = 1e-3;
  o.time.pseudo_cfl = 50;
  o.numerics.limiter = LimiterKind::kVenkatakrishnan;
  o.reference.length_m = 0.05;
  FlowSolver s(mesh, o, SlipBox());
  s.Initialize(
      [speed](const Vec2& x, double) { return State(1.0, x.x() < 0.5 ? -speed : speed, 0, 0.4); });
  VacuumRun out;
  while (s.time() < 0.15 - 1e-12) {
    const StepReport r = s.Step(std::min(dt, 0.15 - s.time()));
    out.halved += r.halved_updates;
    out.backtracked += r.jumps_taken_back;
    out.max_residual_drop = std::max(out.max_residual_drop, r.residual_drop);
    if (r.failed) {
      ++out.failed_steps;
      break;
    }
  }
  for (int c = 0; c < mesh.num_cells(); ++c)
    out.min_pressure = std::min(out.min_pressure, ToPrimitive(s.conservative().col(c), 1.4)[3]);
  return out;
}

TEST(FlowInnerSolver, AnOvershootingUpdateIsHalvedNotFatal) {
  // u = -+1 at dt = 0.02 (acoustic CFL about 3.5), Newton-Krylov: measured 41 updates halved
  // and every step physical. Without the halving the first overshoot ends the run. (At u = -+2
  // Roe's flux itself loses positivity near the vacuum, halved or not.)
  const VacuumRun r = RunTowardsVacuum(0.02, InnerSolver::kNewtonKrylov, 1.0);
  std::printf(
      "123 problem at u = -+1, dt 0.02, newton_krylov: %d updates halved, %d failed "
      "steps, smallest pressure %.3g\n",
      r.halved, r.failed_steps, r.min_pressure);
  EXPECT_GT(r.halved, 0) << "the case no longer exercises the halving";
  EXPECT_EQ(r.failed_steps, 0);
  EXPECT_GT(r.min_pressure, 0.0);
}

TEST(FlowInnerSolver, AStartFarWorseThanThePreviousStateIsDropped) {
  // An acoustic pulse in a closed box, one step, started three ways: from u^n (the plain
  // start), and from a guess with the pressure doubled in the pulse's half of the box (a start
  // with tens of times u^n's residual, as an extrapolated start gave the panhead) with
  // and without flow.time.jump_growth. The guarded step drops the guess and is the plain step.
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 0.05, 100, 2, false));
  auto run = [&](bool guess, double jump_growth) {
    FlowOptions o = testing::NonDimensional(0.0);
    o.time.inner_solver = InnerSolver::kNewtonKrylov;
    o.time.max_inner = 2;
    o.time.jump_growth = jump_growth;
    o.reference.length_m = 0.05;
    FlowSolver s(mesh, o, SlipBox());
    s.Initialize([](const Vec2& x, double) {
      return State(1.0, 0, 0, 1.0 + 0.01 * std::exp(-std::pow((x.x() - 0.3) / 0.05, 2)));
    });
    Eigen::Matrix4Xd start = s.conservative();
    for (int c = 0; c < mesh.num_cells(); ++c)
      if (mesh.cell_centroid(c).x() < 0.5) start(3, c) *= 2;  // total energy: p doubled
    // The plain start's first residual, the guess's reference (as the coupling passes it).
    const FlowSolver::Checkpoint before = s.Save();
    const double reference_norm = s.Step(0.01).initial_norm;
    s.Restore(before);
    FlowSolver::WarmStart warm;
    warm.guess = guess ? &start : nullptr;
    warm.reference_norm = reference_norm;
    const StepReport r = guess ? s.Step(0.01, mesh.nodes(), warm) : s.Step(0.01);
    return std::make_pair(r, Eigen::Matrix4Xd(s.conservative()));
  };
  const auto [plain, plain_u] = run(false, 10);
  const auto [guarded, guarded_u] = run(true, 10);
  const auto [unguarded, unguarded_u] = run(true, 0);
  const double guarded_diff = (guarded_u - plain_u).cwiseAbs().maxCoeff();
  const double unguarded_diff = (unguarded_u - plain_u).cwiseAbs().maxCoeff();
  std::printf(
      "a doubled-pressure start: guarded step %d start dropped, %.3g from the plain step; "
      "unguarded %.3g from it (final/first residual %.3g against the plain %.3g)\n",
      guarded.jumps_taken_back, guarded_diff, unguarded_diff, unguarded.residual_drop,
      plain.residual_drop);
  EXPECT_EQ(guarded.jumps_taken_back, 1);
  EXPECT_EQ(unguarded.jumps_taken_back, 0);
  EXPECT_EQ(plain.jumps_taken_back, 0);
  EXPECT_LT(guarded_diff, 1e-12);
  EXPECT_GT(unguarded_diff, 1e-4) << "the bad start no longer differs from the plain one";
}

TEST(FlowInnerSolver, AStepsLastUpdateThatMultipliedTheResidualIsTakenBack) {
  // The same rarefactions with two Newton steps a step: the last update of one step multiplies
  // the unsteady residual 23 times, and the step would end 4.5 times above its start. Taken
  // back along its direction (flow.time.jump_growth: 10), no step ends above where it started.
  const VacuumRun guarded = RunTowardsVacuum(0.02, InnerSolver::kNewtonKrylov, 1.0, 2, 10);
  const VacuumRun plain = RunTowardsVacuum(0.02, InnerSolver::kNewtonKrylov, 1.0, 2, 0);
  std::printf(
      "123 problem, two Newton steps a step: largest final/first residual %.3g with "
      "jump_growth 10 (%d updates taken back), %.3g with 0\n",
      guarded.max_residual_drop, guarded.backtracked, plain.max_residual_drop);
  EXPECT_GT(plain.max_residual_drop, 2.0) << "the case no longer exercises the guard";
  EXPECT_EQ(plain.backtracked, 0);
  EXPECT_GE(guarded.backtracked, 1);
  EXPECT_LE(guarded.max_residual_drop, 1.0);
  EXPECT_EQ(guarded.failed_steps, 0);
  EXPECT_GT(guarded.min_pressure, 0.0);
}

}  // namespace
}  // namespace panto::flow

namespace panto::flow {
namespace {

// An acoustic pulse runs along a channel into an outflow (right) or inflow (left) boundary.
// Returns the acoustic energy left in the channel after the pulse has reached the boundary and
// had time to come back, relative to the pulse's own.
double ReflectedEnergy(bool towards_outflow, double relaxation_per_s) {
  const Mesh mesh = Mesh::Build(testing::Rectangle(1.0, 0.05, 200, 2, false));
  FlowOptions o = testing::NonDimensional(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  o.numerics.limiter = LimiterKind::kNone;
  o.reference.length_m = 0.05;
  const double rho = 1, p0 = 1, c = std::sqrt(1.4), amplitude = 1e-3;
  const State rest(rho, 0, 0, p0);
  std::vector<BoundaryCondition> bcs = {Condition("bottom", BoundaryKind::kSlip),
                                        Condition("top", BoundaryKind::kSlip)};
  BoundaryCondition open =
      Condition(towards_outflow ? "right" : "left",
                towards_outflow ? BoundaryKind::kOutflow : BoundaryKind::kInflow, Uniform(rest));
  open.relaxation_per_s = relaxation_per_s;
  bcs.push_back(open);
  bcs.push_back(Condition(towards_outflow ? "left" : "right", BoundaryKind::kSlip));
  FlowSolver s(mesh, o, bcs);
  const double direction = towards_outflow ? 1 : -1;
  auto pulse = [&](double x) { return amplitude * std::exp(-std::pow((x - 0.5) / 0.05, 2)); };
  s.Initialize([&](const Vec2& x, double) {
    const double dp = pulse(x.x());  // a simple wave running one way: u' = p' / (rho c)
    return State(rho + dp / (c * c), direction * dp / (rho * c), 0, p0 + dp);
  });
  auto energy = [&] {
    double e = 0;
    for (int k = 0; k < mesh.num_cells(); ++k) {
      const State w = ToPrimitive(s.conservative().col(k), 1.4);
      e += (std::pow(w[3] - p0, 2) / (rho * c * c) + rho * (w[1] * w[1] + w[2] * w[2])) *
           mesh.cell_area(k);
    }
    return e;
  };
  const double e0 = energy();
  const double t_end = 0.75 / c;  // the pulse's centre 0.25 past the boundary
  while (s.time() < t_end - 1e-12) {
    const StepReport r = s.Step(std::min(s.StableTimeStep(0.8), t_end - s.time()));
    EXPECT_FALSE(r.failed) << r.message;
  }
  return energy() / e0;
}

TEST(FlowBoundaries, RelaxedInflowAndOutflowLetSoundOut) {
  constexpr double kMaxReflected = 0.01;         // of the energy; a perfect 1D absorber gives 0
  constexpr double kMinHard = 0.9;               // imposed velocity or pressure reflects nearly all
  const double k = 0.25 * std::sqrt(1.4) / 1.0;  // sigma c / L
  const double out_hard = ReflectedEnergy(true, 0), out_soft = ReflectedEnergy(true, k);
  const double in_hard = ReflectedEnergy(false, 0), in_soft = ReflectedEnergy(false, k);
  std::printf(
      "acoustic energy left after the pulse met the boundary: outflow %.4f imposed, "
      "%.2e relaxed; inflow %.4f imposed, %.2e relaxed (bounds %.2f, %.2f)\n",
      out_hard, out_soft, in_hard, in_soft, kMinHard, kMaxReflected);
  EXPECT_GT(out_hard, kMinHard);
  EXPECT_GT(in_hard, kMinHard);
  EXPECT_LT(out_soft, kMaxReflected);
  EXPECT_LT(in_soft, kMaxReflected);
}

}  // namespace
}  // namespace panto::flow
