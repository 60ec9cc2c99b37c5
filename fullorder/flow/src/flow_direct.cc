// The first-order implicit operators assembled and factorised exactly (flow.time.
// preconditioner: sparse_lu). nu~'s is its sweep's own, entry for entry. The mean flow's is the
// first-order Roe linearisation that LU-SGS's Rusanov form approximates (docs/design_notes.md,
// "Stretched wall cells").
#include <algorithm>
#include <cmath>

#include "flow_kernels.h"
#include "panto/core/error.h"
#include "panto/flow/block_sparse_lu.h"

namespace panto::flow {

namespace {

// The conservative variables' scales of the reference state: the floor of the difference
// quotients' steps, so that a zero momentum is still perturbed.
State ConservativeScale(const ReferenceOptions& ref) {
  const double c0 = ref.sound_speed_mps, rho0 = ref.density_kg_m3;
  return {rho0, rho0 * c0, rho0 * c0, rho0 * c0 * c0};
}

// d flux(u) / du by forward differences, each step 1e-7 of |u_j| or of the scale, whichever
// is larger; f0 = flux(u).
template <class Flux>
Eigen::Matrix4d DifferenceQuotients(const State& u, const State& scale, const State& f0,
                                    Flux&& flux) {
  Eigen::Matrix4d d;
  for (int j = 0; j < 4; ++j) {
    const double eps = 1e-7 * std::max(std::abs(u[j]), scale[j]);
    State up = u;
    up[j] += eps;
    d.col(j) = (flux(up) - f0) / eps;
  }
  return d;
}

}  // namespace

Eigen::Matrix4d FlowSolver::BoundaryJacobian(int fi) const {
  // d(flux out through boundary face fi)/d(its cell's conservative state), first order:
  //  - walls, slip walls and symmetry planes: only the pressure crosses, and a no-slip wall
  //    adds its viscous stress (thin layer, over the centre's distance to the face) and, when
  //    isothermal, its heat flux;
  //  - the far field, inflow and outflow: a Roe flux against the boundary state held fixed,
  //    the characteristic form their conditions take.
  const GasOptions& gas = options_.gas;
  const double gamma = gas.gamma, g1 = gamma - 1, rgas = gas.gas_constant_j_per_kg_k;
  const Face& f = mesh_.face(fi);
  const int c = f.left;
  const BoundaryCondition& bc = bc_[f.group];
  const State u = u_.col(c), w = w_.col(c);
  const Vec2 n = f.normal;
  const double vn = grid_flux_[fi] / f.length;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  const bool wall = bc.kind == BoundaryKind::kWall;
  if (wall || bc.kind == BoundaryKind::kSlip || bc.kind == BoundaryKind::kSymmetry) {
    const Eigen::RowVector4d dp(0.5 * g1 * (w[1] * w[1] + w[2] * w[2]), -g1 * w[1], -g1 * w[2], g1);
    a.row(1) = n.x() * dp;
    a.row(2) = n.y() * dp;
    a.row(3) = vn * dp;
    if (wall && gas.viscous()) {
      const double mu = gas.Viscosity(w[3] / (w[0] * rgas));
      // The wall function's eddy viscosity at its last evaluation, held fixed.
      const double mu_t = wall_function_ ? wall_mu_t_[fi - mesh_.num_interior_faces()] : 0.0;
      const double g = 1.0 / (w[0] * centre_distance_[fi]);
      a.block<2, 2>(1, 1) +=
          (mu + mu_t) * g * (Eigen::Matrix2d::Identity() + n * n.transpose() / 3);
      if (bc.wall_temperature_k > 0)
        a(3, 3) += gamma * (mu / gas.prandtl + mu_t / options_.turbulence.prandtl_turbulent) * g;
    }
  } else {
    const State wb = boundary_w_.col(fi - mesh_.num_interior_faces());
    const bool low_mach = options_.numerics.low_mach_fix;
    const State f0 = kernels::RoeFlux(w, wb, n, gamma, low_mach, vn);
    a = DifferenceQuotients(u, ConservativeScale(options_.reference), f0, [&](const State& up) {
      return kernels::RoeFlux(ToPrimitive(up, gamma), wb, n, gamma, low_mach, vn);
    });
  }
  return a * f.length;
}

bool FlowSolver::FactorizeImplicitOperator() {
  // M du = rhs, the first-order linearisation of the spatial residual plus the time terms:
  //  - each interior face's first-order Roe flux (Rieper's low-Mach scaling, the grid's motion
  //    included) differentiated by difference quotients with respect to both cells' states:
  //    LU-SGS's Rusanov form would put the sound speed's dissipation on the boundary layer's
  //    shear waves, a hundred times Roe's there, and such an operator preconditions the
  //    second-order residual poorly;
  //  - the viscous fluxes in their thin-layer form (momentum mu/d (I + n n^T / 3), energy
  //    gamma (mu/Pr + mu_t/Pr_t) / d, per unit of the conservative variables);
  //  - boundary faces linearised about their cell (BoundaryJacobian), the local pseudo-time
  //    step and BDF2's term on the diagonal.
  if (!mean_lu_) mean_lu_ = std::make_unique<BlockSparseLu>(mesh_, 4);
  BlockSparseLu& m = *mean_lu_;
  const GasOptions& gas = options_.gas;
  const double gamma = gas.gamma, rgas = gas.gas_constant_j_per_kg_k;
  const bool low_mach = options_.numerics.low_mach_fix, viscous = gas.viscous();
  const bool turbulent = options_.turbulence.active();
  const double prt = options_.turbulence.prandtl_turbulent;
  const double inv_cfl = 1.0 / options_.time.pseudo_cfl;
  const State scale = ConservativeScale(options_.reference);
  const int ni = mesh_.num_interior_faces(), nc = mesh_.num_cells();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    Eigen::Matrix4d diagonal =
        (spectral_sum_[c] * inv_cfl + bdf2_.a0 * mesh_.cell_area(c) / bdf2_.dt) *
        Eigen::Matrix4d::Identity();
    const int* faces = mesh_.cell_faces_begin(c);
    const int slot = mesh_.cell_face_slot(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const int fi = faces[k];
      const Face& f = mesh_.face(fi);
      if (fi >= ni) {
        diagonal += BoundaryJacobian(fi);
        continue;
      }
      const bool left = f.left == c;
      const int other = left ? f.right : f.left;
      const Vec2 n = left ? f.normal : Vec2(-f.normal);
      const double vn = (left ? grid_flux_[fi] : -grid_flux_[fi]) / f.length;
      const State uc = u_.col(c), uo = u_.col(other);
      const State wc = ToPrimitive(uc, gamma), wo = ToPrimitive(uo, gamma);
      const State f0 = kernels::RoeFlux(wc, wo, n, gamma, low_mach, vn);
      Eigen::Matrix4d own =
          DifferenceQuotients(uc, scale, f0,
                              [&](const State& up) {
                                return kernels::RoeFlux(ToPrimitive(up, gamma), wo, n, gamma,
                                                        low_mach, vn);
                              }) *
          f.length;
      Eigen::Matrix4d neighbour =
          DifferenceQuotients(uo, scale, f0,
                              [&](const State& up) {
                                return kernels::RoeFlux(wc, ToPrimitive(up, gamma), n, gamma,
                                                        low_mach, vn);
                              }) *
          f.length;
      if (viscous) {
        const State w = 0.5 * (wc + wo);
        const double mu = gas.Viscosity(w[3] / (w[0] * rgas));
        const double mu_t = turbulent ? 0.5 * (mu_t_[c] + mu_t_[other]) : 0.0;
        const double d = std::abs((f.from_left - f.from_right).dot(f.normal));
        const double g = f.length / (w[0] * d);
        Eigen::Matrix4d v = Eigen::Matrix4d::Zero();
        v.block<2, 2>(1, 1) =
            (mu + mu_t) * g * (Eigen::Matrix2d::Identity() + n * n.transpose() / 3);
        v(3, 3) = gamma * (mu / gas.prandtl + mu_t / prt) * g;
        own += v;
        neighbour -= v;
      }
      diagonal += own;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m.OffDiagonal(slot + k, i, j) = neighbour(i, j);
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m.Diagonal(c, i, j) = diagonal(i, j);
  }
  return m.Factorize();
}

bool FlowSolver::RefreshImplicitOperator() {
  if (options_.time.preconditioner != Preconditioner::kSparseLu) return true;
  // A factorisation about an older state is still a preconditioner, and on a step that
  // resolves the flow it is nearly the current one, where the factorisation is most of an
  // inner iteration's cost. BDF2's term is the one part that changes at once. (Refactorising
  // whenever GMRES ran out of vectors as well refactorised six times a step through the square
  // cylinder's start and more than doubled its cost, for 13 % fewer vectors.)
  const double time_term = bdf2_.a0 / bdf2_.dt;
  const bool due = !factorised_ || time_term != factorised_time_term_ ||
                   factorisation_uses_ >= options_.time.factorise_every;
  if (due) {
    factorised_ = false;
    if (!FactorizeImplicitOperator()) return false;
    factorised_ = true;
    factorised_time_term_ = time_term;
    factorisation_uses_ = 0;
    ++factorisations_;
  }
  ++factorisation_uses_;
  return true;
}

void FlowSolver::InvertImplicitOperator(const Eigen::Matrix4Xd& rhs, Eigen::Matrix4Xd& du) {
  if (options_.time.preconditioner == Preconditioner::kSparseLu)
    mean_lu_->Solve(rhs.data(), du.data());
  else
    LuSgsSweep(rhs, du);
}

bool FlowSolver::SolveTurbulenceDirect() {
  if (!nt_lu_) nt_lu_ = std::make_unique<BlockSparseLu>(mesh_, 1);
  BlockSparseLu& m = *nt_lu_;
  const int nc = mesh_.num_cells();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    m.Diagonal(c, 0, 0) = nt_diagonal_[c];
    nt_du_[c] = -nt_residual_[c];
    const int* faces = mesh_.cell_faces_begin(c);
    const int slot = mesh_.cell_face_slot(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k)
      if (!mesh_.face(faces[k]).boundary())
        m.OffDiagonal(slot + k, 0, 0) = nt_off_diagonal_[slot + k];
  }
  if (!m.Factorize()) return false;
  m.Solve(nt_du_.data(), nt_du_.data());
  return true;
}

}  // namespace panto::flow
