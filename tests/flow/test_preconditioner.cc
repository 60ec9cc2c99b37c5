// The sparse_lu preconditioner (flow.time.preconditioner): the first-order implicit operator
// assembled in blocks and factorised exactly (panto/flow/block_sparse_lu.h), for the wall
// layers of stretched cells that LU-SGS's one sweep cannot converge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "flow_fixture.h"
#include "panto/cases/flow_run.h"
#include "panto/flow/block_sparse_lu.h"
#include "panto/flow/flow_case.h"

namespace panto::flow {
namespace {

// A random block operator in the mesh's pattern, solved by the factorisation and by a dense LU
// of the same matrix: the assembly puts every block where it belongs; new values are
// factorised afresh, and a singular matrix is reported by Factorize.
TEST(BlockSparseLu, SolvesLikeADenseFactorisation) {
  MeshData data = testing::Rectangle(1.0, 1.0, 5, 4, false);
  testing::SplitHalfTheQuads(data);
  const Mesh mesh = Mesh::Build(data);
  const int b = 3, n = b * mesh.num_cells();
  BlockSparseLu lu(mesh, b);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int c = 0; c < mesh.num_cells(); ++c) {
    for (int i = 0; i < b; ++i)
      for (int j = 0; j < b; ++j) {
        const double v = value(rng) + (i == j ? 8.0 : 0.0);
        lu.Diagonal(c, i, j) = v;
        dense(b * c + i, b * c + j) = v;
      }
    const int* faces = mesh.cell_faces_begin(c);
    for (int k = 0; k < mesh.cell_face_count(c); ++k) {
      const Face& f = mesh.face(faces[k]);
      if (f.boundary()) continue;
      const int other = f.left == c ? f.right : f.left;
      for (int i = 0; i < b; ++i)
        for (int j = 0; j < b; ++j) {
          const double v = value(rng);
          lu.OffDiagonal(mesh.cell_face_slot(c) + k, i, j) = v;
          dense(b * c + i, b * other + j) = v;
        }
    }
  }
  ASSERT_TRUE(lu.Factorize());
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) rhs[i] = value(rng);
  Eigen::VectorXd x(n);
  lu.Solve(rhs.data(), x.data());
  const Eigen::VectorXd expected = dense.partialPivLu().solve(rhs);
  const double error = (x - expected).norm() / expected.norm();
  std::printf("block sparse LU against dense LU, %d unknowns: relative difference %.2e\n", n,
              error);
  EXPECT_LT(error, 1e-12);
  // In place, as nu~'s solve uses it.
  lu.Solve(rhs.data(), rhs.data());
  EXPECT_EQ((rhs - x).norm(), 0.0);
  // New values in the same pattern are factorised afresh (the analysis is kept).
  for (int c = 0; c < mesh.num_cells(); ++c) {
    lu.Diagonal(c, 0, 0) *= 2;
    dense(b * c, b * c) *= 2;
  }
  ASSERT_TRUE(lu.Factorize());
  lu.Solve(expected.data(), x.data());
  const Eigen::VectorXd again = dense.partialPivLu().solve(expected);
  EXPECT_LT((x - again).norm() / again.norm(), 1e-12);
  // A singular matrix (one cell's rows all zero) is reported, not thrown.
  for (int i = 0; i < b; ++i)
    for (int j = 0; j < b; ++j) lu.Diagonal(0, i, j) = 0;
  const int* faces = mesh.cell_faces_begin(0);
  for (int k = 0; k < mesh.cell_face_count(0); ++k)
    if (!mesh.face(faces[k]).boundary())
      for (int i = 0; i < b; ++i)
        for (int j = 0; j < b; ++j) lu.OffDiagonal(mesh.cell_face_slot(0) + k, i, j) = 0;
  EXPECT_FALSE(lu.Factorize());
}

// The laminar flat plate (M 0.2, Re 5e6 per metre) on 720 cells whose first layer is 2 um high
// against 0.5 mm to 8 cm long: two steps of 0.05 s from the uniform stream by Newton-Krylov,
// 30 GMRES vectors and at most 10 Newton steps each. Preconditioned by the factorised operator
// every step reaches the inner tolerance (a residual drop of 1e-3); by LU-SGS neither does.
FlowRunResult RunCoarsePlate(const std::string& preconditioner, int factorise_every = 1,
                             std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {
      "flow.turbulence.model=none",
      "flow.time.factorise_every=" + std::to_string(factorise_every),
      "flow.mesh.flat_plate.cells_plate=24",
      "flow.mesh.flat_plate.cells_upstream=6",
      "flow.mesh.flat_plate.cells_y=24",
      "flow.time.preconditioner=" + preconditioner,
      "flow.time.inner_solver=newton_krylov",
      "flow.time.krylov_dimension=30",
      "flow.time.pseudo_cfl=1000",
      "flow.time.dt_s=0.05",
      "flow.time.end_time_s=0.1",
      "flow.output.statistics_start_s=0.09",
      "flow.time.max_inner=10",
      "flow.time.threads=1"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const FlowCase c =
      LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_flat_plate_sa.yaml", overrides);
  // A name of its own for each run of each test: ctest runs the tests side by side.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("panto_plate_" + preconditioner + "_" + std::to_string(factorise_every) +
                    (extra.empty() ? "" : "_short_steps"));
  FlowRunResult r = RunFlowCase(c, dir.string(), false);
  std::filesystem::remove_all(dir);
  return r;
}

TEST(SparseLuPreconditioner, ConvergesTheStepsOfAStretchedWallLayer) {
  const FlowRunResult direct = RunCoarsePlate("sparse_lu");
  const FlowRunResult sweep = RunCoarsePlate("lu_sgs");
  ASSERT_TRUE(direct.ok()) << direct.summary.outcome.failure;
  ASSERT_TRUE(sweep.ok()) << sweep.summary.outcome.failure;
  for (const auto* r : {&direct, &sweep})
    std::printf(
        "%s: %zu steps, %d not converged, %.1f Newton steps and %.0f GMRES vectors a "
        "step, residual %.4g at the last step's start\n",
        r == &direct ? "sparse_lu" : "lu_sgs", r->summary.steps, r->summary.steps_not_converged,
        r->summary.inner_iterations_mean, r->summary.krylov_iterations_mean,
        r->summary.residual_norm_last);
  EXPECT_EQ(direct.summary.steps, 2u);
  EXPECT_EQ(direct.summary.steps_not_converged, 0);
  EXPECT_EQ(sweep.summary.steps_not_converged, 2);
  // The first step's Newton iteration from the uniform stream leaves the second step a residual
  // about 30 times smaller than LU-SGS's does (4.5 against 128).
  EXPECT_LT(direct.summary.residual_norm_last, 0.1 * sweep.summary.residual_norm_last);
}

// One factorisation kept for several inner iterations (flow.time.factorise_every) is still a
// preconditioner: the same two steps still converge, to the same drag within the inner
// tolerance, with fewer factorisations (at most one per three inner iterations, and one more
// where BDF2's first-order first step gives way to the second-order term).
TEST(SparseLuPreconditioner, AKeptFactorisationStillConverges) {
  // Short steps (2 ms) converged far (a drop of 1e-6): the two runs' states then differ by
  // what that tolerance leaves.
  const std::vector<std::string> tight = {
      "flow.time.dt_s=0.002", "flow.time.end_time_s=0.006", "flow.output.statistics_start_s=0.005",
      "flow.time.inner_tolerance=1e-6", "flow.time.max_inner=30"};
  const FlowRunResult fresh = RunCoarsePlate("sparse_lu", 1, tight);
  const FlowRunResult kept = RunCoarsePlate("sparse_lu", 3, tight);
  ASSERT_TRUE(fresh.ok()) << fresh.summary.outcome.failure;
  ASSERT_TRUE(kept.ok()) << kept.summary.outcome.failure;
  const double cd_fresh = fresh.summary.drag_coefficient, cd_kept = kept.summary.drag_coefficient;
  for (const auto* r : {&fresh, &kept})
    std::printf(
        "factorise_every %d: %.1f factorisations, %.1f Newton steps and %.0f GMRES "
        "vectors a step, %d steps not converged, drag coefficient %.8g\n",
        r == &fresh ? 1 : 3, r->summary.factorisations_per_step, r->summary.inner_iterations_mean,
        r->summary.krylov_iterations_mean, r->summary.steps_not_converged,
        r->summary.drag_coefficient);
  EXPECT_EQ(kept.summary.steps_not_converged, 0);
  EXPECT_DOUBLE_EQ(fresh.summary.factorisations_per_step, fresh.summary.inner_iterations_mean);
  EXPECT_LE(kept.summary.factorisations_per_step, kept.summary.inner_iterations_mean / 3 + 1.0);
  EXPECT_LT(kept.summary.factorisations_per_step, fresh.summary.factorisations_per_step);
  EXPECT_NEAR(cd_kept, cd_fresh, 1e-3 * cd_fresh);
}

// The limiter kept for the rest of a step after a few inner iterations
// (flow.numerics.freeze_limiter_after): on a coarse square cylinder at Re 21 400 (890 cells,
// SA-neg, Venkatakrishnan's limiter, the case's wall layers coarsened to 20 um first cells), the
// impulsive start's first 20 steps. Recomputed at every iteration the limiter switches with the
// corners' shear layers and about half the steps end at max_inner (10); kept from the third
// iteration on, every step reaches the inner tolerance, in fewer iterations.
FlowRunResult RunTinySquareCylinder(int freeze_after) {
  const std::vector<std::string> overrides = {
      "flow.mesh.square.cells_side=8",
      "flow.mesh.square.layers=8",
      "flow.mesh.square.first_cell_m=2e-5",
      "flow.mesh.square.corner_cell_m=5e-4",
      "flow.mesh.square.near_size_m=3e-3",
      "flow.mesh.square.far_size_m=2e-2",
      "flow.mesh.square.upstream_m=0.05",
      "flow.mesh.square.downstream_m=0.08",
      "flow.mesh.square.half_height_m=0.05",
      "flow.mesh.square.wake_length_m=0.04",
      "flow.time.threads=1",
      "flow.time.end_time_s=0.0005",
      "flow.output.statistics_start_s=0",
      "flow.output.fields_every_s=0",
      "flow.numerics.freeze_limiter_after=" + std::to_string(freeze_after)};
  const FlowCase c =
      LoadFlowCase(PANTO_SOURCE_DIR "/data/cases/flow_square_cylinder_re21400.yaml", overrides);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("panto_tiny_square_" + std::to_string(freeze_after));
  FlowRunResult r = RunFlowCase(c, dir.string(), false);
  std::filesystem::remove_all(dir);
  return r;
}

TEST(FrozenLimiter, ConvergesTheStepsASwitchingLimiterStalls) {
  const FlowRunResult switching = RunTinySquareCylinder(0);
  const FlowRunResult frozen = RunTinySquareCylinder(3);
  ASSERT_TRUE(switching.ok()) << switching.summary.outcome.failure;
  ASSERT_TRUE(frozen.ok()) << frozen.summary.outcome.failure;
  for (const auto* r : {&switching, &frozen})
    std::printf(
        "limiter %s: %d cells, %zu steps, %d at max_inner, %.2f inner iterations a step, "
        "mean drag coefficient %.5f\n",
        r == &frozen ? "kept after 3 iterations" : "recomputed every iteration", r->summary.cells,
        r->summary.steps, r->summary.steps_not_converged, r->summary.inner_iterations_mean,
        r->summary.drag_coefficient);
  EXPECT_EQ(frozen.summary.steps, 20u);
  EXPECT_EQ(frozen.summary.steps_not_converged, 0);
  EXPECT_GT(switching.summary.steps_not_converged, 0);
  EXPECT_LT(frozen.summary.inner_iterations_mean, switching.summary.inner_iterations_mean - 2.0);
  // The two start-ups' mean drag over the 20 steps, 0.5 ms of an impulsive start: the same
  // flow to within what the unconverged steps leave (measured: 0.3 % apart).
  EXPECT_NEAR(frozen.summary.drag_coefficient, switching.summary.drag_coefficient,
              0.02 * std::fabs(switching.summary.drag_coefficient));
}

}  // namespace
}  // namespace panto::flow
