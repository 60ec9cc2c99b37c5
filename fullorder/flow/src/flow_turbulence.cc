// The flow solver's turbulence closure: Spalart-Allmaras (SA, SA-neg) solved segregated inside
// each dual-time inner iteration (docs/design_notes.md says why). The pointwise model is
// panto/flow/spalart_allmaras.h; here is its finite-volume form on the solver's mesh:
// first-order upwind convection by the mean flow's own mass fluxes (so a uniform nu~ in a
// uniform stream stays uniform on a moving mesh, the GCL of the extra variable), diffusion
// from face gradients with the correction along the line of centres, the cb2 term and the
// sources at the cell centres, BDF2 in time on rho nu~ with the mean flow's weights, and one
// symmetric Gauss-Seidel sweep, colour by colour, on the upwind-and-diffusion Jacobian with
// the sources' stabilising part.
#include <algorithm>
#include <cmath>
#include <limits>

#include "panto/core/error.h"
#include "panto/flow/flow_solver.h"

#include "flow_kernels.h"

namespace panto::flow {
using namespace kernels;

namespace {
double KinematicViscosity(const GasOptions& gas, const State& w) {
  return gas.Viscosity(w[3] / (w[0] * gas.gas_constant_j_per_kg_k)) / w[0];
}
}  // namespace

void FlowSolver::InitializeTurbulence() {
  // The free stream's nu~, a multiple of the local viscosity, everywhere (w_ is current).
  const double ratio = options_.turbulence.freestream_ratio;
  ForEachCell(mesh_.num_cells(), threads_,
              [&](int c) { nt_[c] = ratio * KinematicViscosity(options_.gas, w_.col(c)); });
  nt_n_ = nt_;
  nt_nm1_ = nt_;
  ComputeEddyViscosity();
}

void FlowSolver::ComputeEddyViscosity() {
  // From the conservative state itself, not from the last evaluation's primitives: the eddy
  // viscosity is then a function of the state (u, nu~) alone, and a restored checkpoint
  // continues bit for bit.
  // The kinematic viscosity it needs is kept for nu~'s own terms, whose residual is always
  // taken at this state (Sutherland's law once per cell and iteration, not once per face).
  const double gamma = options_.gas.gamma;
  ForEachCell(mesh_.num_cells(), threads_, [&](int c) {
    const State w = ToPrimitive(u_.col(c), gamma);
    nt_nu_[c] = KinematicViscosity(options_.gas, w);
    mu_t_[c] = sa::EddyViscosity(w[0], nt_[c], nt_nu_[c]);
  });
}

double FlowSolver::TurbulenceResidual() {
  const GasOptions& gas = options_.gas;
  const int nc = mesh_.num_cells(), ni = mesh_.num_interior_faces(), nf = mesh_.num_faces();
  const double ratio = options_.turbulence.freestream_ratio;

  // Boundary values: zero on a resolved wall, the free stream's where air enters through a
  // far-field or inflow boundary, the cell's own elsewhere (air leaving, slip and symmetry
  // planes, and a wall under the wall function, whose first cells are set below).
  const bool resolved_walls = !wall_function_;
  ForEachCell(nf - ni, threads_, [&](int b) {
    const Face& f = mesh_.face(ni + b);
    const BoundaryKind kind = bc_[f.group].kind;
    const bool enters =
        (kind == BoundaryKind::kFarfield || kind == BoundaryKind::kInflow) && flux_(0, ni + b) < 0;
    nt_boundary_[b] = kind == BoundaryKind::kWall && resolved_walls ? 0.0
                      : enters ? ratio * KinematicViscosity(gas, boundary_w_.col(b))
                               : nt_[f.left];
  });

  // Least-squares gradients of nu~, with the mean flow's weights.
  ForEachCell(nc, threads_, [&](int c) {
    Vec2 b = Vec2::Zero();
    const int* faces = mesh_.cell_faces_begin(c);
    const Vec2* weight = &lsq_weight_[mesh_.cell_face_slot(c)];
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const Face& f = mesh_.face(faces[k]);
      const double other = f.boundary()  ? nt_boundary_[faces[k] - ni]
                           : f.left == c ? nt_[f.right]
                                         : nt_[f.left];
      b += weight[k] * (other - nt_[c]);
    }
    nt_gradient_[c] = lsq_inverse_[c] * b;
  });

  // Face fluxes out of the left cell: upwind convection by the mean flow's mass flux (which
  // includes the grid's motion), minus diffusion. Walls take diffusion only, slip, symmetry,
  // far field, inflow and outflow convection only.
  ForEachCell(nf, threads_, [&](int fi) {
    const Face& f = mesh_.face(fi);
    const double m = flux_(0, fi);
    const int l = f.left;
    const Vec2& e = centre_line_[fi];
    const double coupling_per_gamma =
        f.length * std::max(e.dot(f.normal), 0.0) / centre_distance_[fi];
    double convection, diffusion = 0, coupling = 0;
    if (!f.boundary()) {
      const int r = f.right;
      convection = m * (m > 0 ? nt_[l] : nt_[r]);
      const State wl = w_.col(l), wr = w_.col(r);
      const double gamma_f = sa::DiffusionCoefficient(
          0.5 * (wl[0] + wr[0]), 0.5 * (nt_[l] + nt_[r]), 0.5 * (nt_nu_[l] + nt_nu_[r]));
      const Vec2 mean = 0.5 * (nt_gradient_[l] + nt_gradient_[r]);
      const Vec2 g = mean + ((nt_[r] - nt_[l]) / centre_distance_[fi] - mean.dot(e)) * e;
      diffusion = gamma_f * g.dot(f.normal) * f.length;
      coupling = gamma_f * coupling_per_gamma;
    } else {
      const double nb = nt_boundary_[fi - ni];
      convection = m * (m > 0 ? nt_[l] : nb);
      if (bc_[f.group].kind == BoundaryKind::kWall && resolved_walls) {
        const double gamma_f = sa::DiffusionCoefficient(w_(0, l), 0.5 * nt_[l], nt_nu_[l]);
        const Vec2& gl = nt_gradient_[l];
        const Vec2 g = gl + ((nb - nt_[l]) / centre_distance_[fi] - gl.dot(e)) * e;
        diffusion = gamma_f * g.dot(f.normal) * f.length;
        coupling = gamma_f * coupling_per_gamma;
      }
    }
    nt_flux_[fi] = convection - diffusion;
    nt_face_coupling_[fi] = coupling;
  });

  // Per cell: the residual (fluxes, sources, BDF2 on rho nu~) and the sweep's coefficients.
  const Bdf2Weights& bw = bdf2_;
  const std::vector<double>* distance = wall_distance_ ? &wall_distance_->distance() : nullptr;
  constexpr double kNoWall = std::numeric_limits<double>::infinity();
  const double inv_cfl = 1.0 / options_.time.pseudo_cfl;
  ForEachCell(nc, threads_, [&](int c) {
    const State w = w_.col(c);
    const double area = mesh_.cell_area(c), rho = w[0];
    double r = 0, diagonal = 0, pseudo = 0;
    const int* faces = mesh_.cell_faces_begin(c);
    const int slot = mesh_.cell_face_slot(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const int fi = faces[k];
      const Face& f = mesh_.face(fi);
      const bool out_of_left = f.left == c;
      const double m_out = out_of_left ? flux_(0, fi) : -flux_(0, fi);
      const double coupling = nt_face_coupling_[fi];
      r += out_of_left ? nt_flux_[fi] : -nt_flux_[fi];
      diagonal += std::max(m_out, 0.0) + coupling;
      pseudo += std::abs(m_out) + coupling;
      nt_off_diagonal_[slot + k] = f.boundary() ? 0.0 : std::min(m_out, 0.0) - coupling;
    }
    const sa::Source s = sa::Sources(rho, nt_[c], nt_nu_[c], std::abs(Vorticity(c)),
                                     distance ? (*distance)[c] : kNoWall);
    const double cb2 = rho * sa::kCb2 / sa::kSigma * nt_gradient_[c].squaredNorm();
    r -= area * (s.value + cb2);
    const double rho_n = u_n_(0, c), rho_nm1 = u_nm1_(0, c);
    if (moving_) {
      r += (bw.a0 * area * rho * nt_[c] + bw.a1 * area_n_[c] * rho_n * nt_n_[c] +
            bw.a2 * area_nm1_[c] * rho_nm1 * nt_nm1_[c]) /
           bw.dt;
    } else {
      r += area / bw.dt *
           (bw.a0 * rho * nt_[c] + bw.a1 * rho_n * nt_n_[c] + bw.a2 * rho_nm1 * nt_nm1_[c]);
    }
    nt_residual_[c] = r;
    nt_diagonal_[c] = diagonal + inv_cfl * pseudo + bw.a0 * area * rho / bw.dt +
                      area * std::max(0.0, -s.derivative);
  });

  // Under the wall function a wall's first cell holds SA's near-wall solution nu~ = kappa u_tau d
  // (d its wall distance; the mean over its wall faces' friction velocities), a row of its own
  // scaled by its diagonal: the log layer the cell cannot resolve is not left to its source,
  // whose vorticity from the cell's gradient is several times u_tau / (kappa d) at y+ ~ 50.
  if (wall_function_) {
    for (int fi : wall_faces_) {
      const int c = mesh_.face(fi).left;
      nt_wall_sum_[c] += sa::kKappa * wall_u_tau_[fi - ni] * (*distance)[c];
      ++nt_wall_count_[c];
    }
    for (int fi : wall_faces_) {
      const int c = mesh_.face(fi).left;
      if (nt_wall_count_[c] == 0) continue;  // a cell with two wall faces, done
      const double target = nt_wall_sum_[c] / nt_wall_count_[c];
      nt_residual_[c] = nt_diagonal_[c] * (nt_[c] - target);
      const int slot = mesh_.cell_face_slot(c);
      for (int k = 0; k < mesh_.cell_face_count(c); ++k) nt_off_diagonal_[slot + k] = 0.0;
      nt_wall_sum_[c] = 0.0;
      nt_wall_count_[c] = 0;
    }
  }

  // The norm, per unit area, in units of the reference state's rho nu~ U / L.
  const ReferenceOptions& ref = options_.reference;
  const double inv_scale = ref.length_m / (ref.density_kg_m3 * nt_scale_ * ref.velocity_mps);
  const double sum = BlockSum(nc, threads_, norm_terms_, [&](int c) {
    const double v = nt_residual_[c] / mesh_.cell_area(c) * inv_scale;
    return v * v;
  });
  return std::sqrt(sum / nc);
}

bool FlowSolver::TurbulenceUpdate(std::string* message) {
  if (options_.time.preconditioner == Preconditioner::kSparseLu) {
    if (!SolveTurbulenceDirect()) {
      *message =
          "Spalart-Allmaras: nu~'s implicit operator is singular at t = " + FormatReal(time_s_) +
          " s";
      return false;
    }
  } else {
    TurbulenceSweep();
  }
  return ApplyTurbulenceUpdate(message);
}

void FlowSolver::TurbulenceSweep() {
  const int colours = num_colours();
  auto off_diagonal = [&](int c, int colour, bool lower) {
    double sum = 0;
    const int* faces = mesh_.cell_faces_begin(c);
    const int slot = mesh_.cell_face_slot(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const Face& f = mesh_.face(faces[k]);
      if (f.boundary()) continue;
      const int other = f.left == c ? f.right : f.left;
      if (lower ? colour_of_[other] >= colour : colour_of_[other] <= colour) continue;
      sum += nt_off_diagonal_[slot + k] * nt_du_[other];
    }
    return sum;
  };
#pragma omp parallel num_threads(threads_)
  {
    for (int colour = 0; colour < colours; ++colour) {
#pragma omp for schedule(static)
      for (int k = colour_start_[colour]; k < colour_start_[colour + 1]; ++k) {
        const int c = colour_cells_[k];
        nt_du_[c] = (-nt_residual_[c] - off_diagonal(c, colour, true)) / nt_diagonal_[c];
      }
    }
    for (int colour = colours - 1; colour >= 0; --colour) {
#pragma omp for schedule(static)
      for (int k = colour_start_[colour]; k < colour_start_[colour + 1]; ++k) {
        const int c = colour_cells_[k];
        nt_du_[c] -= off_diagonal(c, colour, false) / nt_diagonal_[c];
      }
    }
  }
}

bool FlowSolver::ApplyTurbulenceUpdate(std::string* message) {
  const bool clip = options_.turbulence.model == TurbulenceModel::kSa;
  const int nc = mesh_.num_cells();
  const double bad = BlockSum(nc, threads_, norm_terms_, [&](int c) {
    nt_[c] += nt_du_[c];
    if (clip && nt_[c] < 0) nt_[c] = 0;
    return std::isfinite(nt_[c]) ? 0.0 : 1.0;
  });
  if (bad > 0) {
    for (int c = 0; c < nc; ++c)
      if (!std::isfinite(nt_[c])) {
        *message = "Spalart-Allmaras: nu~ is not finite in the cell at " +
                   PointText(mesh_.cell_centroid(c)) + " at t = " + FormatReal(time_s_) + " s";
        break;
      }
    return false;
  }
  return true;
}

}  // namespace panto::flow
