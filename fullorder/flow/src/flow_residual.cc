// The flow solver's spatial residual: primitives, boundary states, gradients, limiters, fluxes
// (Roe with the low-Mach correction, viscous), spectral radii.
#include "panto/flow/flow_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <Eigen/LU>

#include "panto/core/error.h"
#include "panto/core/threads.h"

#include "flow_kernels.h"

namespace panto::flow {
using namespace kernels;

void FlowSolver::ComputePrimitives(const Eigen::Matrix4Xd& u) {
  const double gamma = options_.gas.gamma;
  const int nc = mesh_.num_cells();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) w_.col(c) = ToPrimitive(u.col(c), gamma);
}

void FlowSolver::ComputeBoundaryStates(double t) {
  const double gamma = options_.gas.gamma, rgas = options_.gas.gas_constant_j_per_kg_k;
  const int first = mesh_.num_interior_faces();
  for (size_t g = 0; g < bc_.size(); ++g) {
    const BoundaryCondition& bc = bc_[g];
    const BoundaryGroup& group = mesh_.groups()[g];
    const Vec2 wall_velocity = bc.wall_velocity ? bc.wall_velocity(t) : Vec2::Zero();
    // The callbacks may not be thread-safe: boundary states are set serially (boundary faces are
    // few).
    for (int f = group.first_face; f < group.end_face; ++f) {
      const Face& face = mesh_.face(f);
      const State wi = w_.col(face.left);
      const Vec2 n = face.normal;
      const double ci = std::sqrt(gamma * wi[3] / wi[0]);
      const double uni = wi[1] * n.x() + wi[2] * n.y();
      State wb = wi;
      switch (bc.kind) {
        case BoundaryKind::kFarfield: {
          const State we = bc.state(face.centroid, t);
          const double ce = std::sqrt(gamma * we[3] / we[0]);
          const double une = we[1] * n.x() + we[2] * n.y();
          if (une <= -ce) {
            wb = we;  // supersonic inflow
          } else if (uni >= ci) {
            wb = wi;  // supersonic outflow
          } else {
            // Riemann invariants: the outgoing one from inside, the incoming one from outside.
            const double r_out = uni + 2 * ci / (gamma - 1);
            const double r_in = une - 2 * ce / (gamma - 1);
            const double unb = 0.5 * (r_out + r_in);
            const double cb = 0.25 * (gamma - 1) * (r_out - r_in);
            const State& ws = unb < 0 ? we : wi;  // entropy and tangential velocity upstream
            const double entropy = ws[3] / std::pow(ws[0], gamma);
            const double usn = ws[1] * n.x() + ws[2] * n.y();
            const double rho = std::pow(cb * cb / (gamma * entropy), 1 / (gamma - 1));
            wb = State(rho, ws[1] + (unb - usn) * n.x(), ws[2] + (unb - usn) * n.y(),
                       rho * cb * cb / gamma);
          }
          break;
        }
        case BoundaryKind::kInflow: {
          // Velocity and temperature imposed; the pressure from the outgoing acoustic
          // characteristic, p + rho c u_n = const along u_n + c. Relaxed: the incoming one,
          // p - rho c u_n, is held instead and the normal velocity follows from both.
          const State we = bc.state(face.centroid, t);
          const double temperature = we[3] / (we[0] * rgas);
          double unb = we[1] * n.x() + we[2] * n.y();
          const double outgoing = wi[3] + wi[0] * ci * uni;
          double p = outgoing - wi[0] * ci * unb;
          auto density = [&](double pb) {
            return bc.inflow_imposes_density ? we[0] : pb / (rgas * temperature);
          };
          if (bc.relaxation_per_s > 0) {
            const double incoming = incoming_[f - first];
            p = 0.5 * (outgoing + incoming);
            const double target = unb;
            unb = (outgoing - incoming) / (2 * wi[0] * ci);
            wb = State(density(p), we[1] + (unb - target) * n.x(), we[2] + (unb - target) * n.y(),
                       p);
          } else {
            wb = State(density(p), we[1], we[2], p);
          }
          break;
        }
        case BoundaryKind::kOutflow: {
          if (uni >= ci) break;  // supersonic: everything from inside
          // Pressure imposed; entropy, tangential velocity and the outgoing acoustic
          // characteristic from inside.
          const double outgoing = wi[3] + wi[0] * ci * uni;
          const double p = bc.relaxation_per_s > 0 ? 0.5 * (outgoing + incoming_[f - first])
                                                   : bc.state(face.centroid, t)[3];
          const double unb = uni + (wi[3] - p) / (wi[0] * ci);
          const double rho = wi[0] * std::pow(p / wi[3], 1 / gamma);
          wb = State(rho, wi[1] + (unb - uni) * n.x(), wi[2] + (unb - uni) * n.y(), p);
          break;
        }
        case BoundaryKind::kWall: {
          wb[1] = wall_velocity.x();
          wb[2] = wall_velocity.y();
          if (bc.wall_temperature_k > 0) wb[0] = wi[3] / (rgas * bc.wall_temperature_k);
          break;
        }
        case BoundaryKind::kSlip:
        case BoundaryKind::kSymmetry: {
          // The normal velocity is the face's own (zero on a fixed mesh).
          const double vn = grid_flux_[f] / face.length;
          wb[1] += (vn - uni) * n.x();
          wb[2] += (vn - uni) * n.y();
          break;
        }
      }
      boundary_w_.col(f - first) = wb;
    }
  }
}

void FlowSolver::ResetIncomingCharacteristics() {
  const double gamma = options_.gas.gamma;
  const int first = mesh_.num_interior_faces();
  for (int f = first; f < mesh_.num_faces(); ++f) {
    const Face& face = mesh_.face(f);
    const State wi = w_.col(face.left);
    const double c = std::sqrt(gamma * wi[3] / wi[0]);
    incoming_[f - first] = wi[3] - wi[0] * c * (wi[1] * face.normal.x() + wi[2] * face.normal.y());
  }
}

bool FlowSolver::RelaxIncomingCharacteristics(double dt) {
  bool any = false;
  // After a step the boundary states are those of the final state (its last evaluation).
  const double gamma = options_.gas.gamma;
  const int first = mesh_.num_interior_faces();
  for (size_t g = 0; g < bc_.size(); ++g) {
    const BoundaryCondition& bc = bc_[g];
    if (bc.relaxation_per_s <= 0) continue;
    any = true;
    const double rate = std::min(1.0, bc.relaxation_per_s * dt);
    const BoundaryGroup& group = mesh_.groups()[g];
    for (int f = group.first_face; f < group.end_face; ++f) {
      const Face& face = mesh_.face(f);
      const State wb = boundary_w_.col(f - first);
      const State target = bc.state(face.centroid, time_s_);
      if (bc.kind == BoundaryKind::kOutflow) {
        incoming_[f - first] -= 2 * rate * (wb[3] - target[3]);
      } else if (bc.kind == BoundaryKind::kInflow) {
        const State wi = w_.col(face.left);
        const double rho_c = wi[0] * std::sqrt(gamma * wi[3] / wi[0]);
        const double un = wb[1] * face.normal.x() + wb[2] * face.normal.y();
        const double un_target = target[1] * face.normal.x() + target[2] * face.normal.y();
        incoming_[f - first] += 2 * rate * rho_c * (un - un_target);
      }
    }
  }
  return any;
}

void FlowSolver::ComputeGradients() {
  const int nc = mesh_.num_cells(), first = mesh_.num_interior_faces();
  const bool viscous = options_.gas.viscous();
  const double rgas = options_.gas.gas_constant_j_per_kg_k;
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    const State wc = w_.col(c);
    Mat24 b = Mat24::Zero();
    const int* faces = mesh_.cell_faces_begin(c);
    const Vec2* weight = &lsq_weight_[mesh_.cell_face_slot(c)];
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const int fi = faces[k];
      const Face& f = mesh_.face(fi);
      const State other = f.boundary()  ? State(boundary_w_.col(fi - first))
                          : f.left == c ? State(w_.col(f.right))
                                        : State(w_.col(f.left));
      b += weight[k] * (other - wc).transpose();
    }
    gradient_[c] = lsq_inverse_[c] * b;
    // The temperature and its gradient, which every face of the cell needs for its heat flux.
    if (viscous) {
      temperature_[c] = wc[3] / (wc[0] * rgas);
      temperature_gradient_[c] = TemperatureGradient(wc, gradient_[c], rgas);
    }
  }
}

void FlowSolver::ComputeLimiters() {
  const int nc = mesh_.num_cells(), first = mesh_.num_interior_faces();
  const LimiterKind kind = options_.numerics.limiter;
  if (kind == LimiterKind::kNone) {
    limiter_.setOnes();
    return;
  }
  const double k3 = std::pow(options_.numerics.venkatakrishnan_k, 3);
  const double l3 = std::pow(options_.reference.length_m, 3);
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    const State wc = w_.col(c);
    State lo = wc, hi = wc;
    const int* faces = mesh_.cell_faces_begin(c);
    const int count = mesh_.cell_face_count(c);
    for (int k = 0; k < count; ++k) {
      const Face& f = mesh_.face(faces[k]);
      const State other = f.boundary()  ? State(boundary_w_.col(faces[k] - first))
                          : f.left == c ? State(w_.col(f.right))
                                        : State(w_.col(f.left));
      lo = lo.cwiseMin(other);
      hi = hi.cwiseMax(other);
    }
    const State d_max = hi - wc, d_min = lo - wc;
    const double h3 = mesh_.cell_area(c) * std::sqrt(mesh_.cell_area(c));
    State phi = State::Ones();
    for (int k = 0; k < count; ++k) {
      const Face& f = mesh_.face(faces[k]);
      const Vec2& r = f.left == c ? f.from_left : f.from_right;
      for (int v = 0; v < 4; ++v) {
        const double d2 = gradient_[c].col(v).dot(r);
        if (std::abs(d2) < 1e-300) continue;
        const double d1 = d2 > 0 ? d_max[v] : d_min[v];
        double psi;
        if (kind == LimiterKind::kBarthJespersen) {
          psi = std::min(1.0, d1 / d2);
        } else {
          psi = Venkatakrishnan(d1, d2, k3 * h3 / l3 * limiter_scale_sq_[v]);
        }
        phi[v] = std::min(phi[v], std::max(psi, 0.0));
      }
    }
    limiter_.col(c) = phi;
  }
}

void FlowSolver::ComputeFluxes() {
  const GasOptions& gas = options_.gas;
  const double gamma = gas.gamma, rgas = gas.gas_constant_j_per_kg_k;
  const bool second = options_.numerics.second_order, viscous = gas.viscous();
  const bool low_mach = options_.numerics.low_mach_fix;
  const double cp_over_pr = gas.cp() / gas.prandtl;
  // The eddy viscosity adds to the viscosity and, over the turbulent Prandtl number, to the
  // heat conductivity (Boussinesq; the 2/3 rho k of the normal stresses is left out, as
  // one-equation models do).
  const bool turbulent = options_.turbulence.active();
  const double cp_over_prt = gas.cp() / options_.turbulence.prandtl_turbulent;
  const int ni = mesh_.num_interior_faces(), nf = mesh_.num_faces();
  const double p_ref = options_.reference.pressure_pa;

  auto reconstruct = [&](int c, const Vec2& r) -> State {
    const State wc = w_.col(c);
    if (!second) return wc;
    State w = wc + limiter_.col(c).cwiseProduct(gradient_[c].transpose() * r);
    // A reconstruction that would make density or pressure non-positive falls back to the
    // cell value: positivity before accuracy at the odd face behind a strong wave.
    if (w[0] <= 0 || w[3] <= 0) return wc;
    return w;
  };

#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = 0; fi < ni; ++fi) {
    const Face& f = mesh_.face(fi);
    const State wl = reconstruct(f.left, f.from_left);
    const State wr = reconstruct(f.right, f.from_right);
    State flux = RoeFlux(wl, wr, f.normal, gamma, low_mach, grid_flux_[fi] / f.length);
    if (viscous) {
      const State a = w_.col(f.left), b = w_.col(f.right);
      const Mat24& ga = gradient_[f.left];
      const Mat24& gb = gradient_[f.right];
      const double dist = centre_distance_[fi];
      const Vec2& e = centre_line_[fi];
      auto corrected = [&](const Vec2& mean, double jump) -> Vec2 {
        return mean + (jump / dist - mean.dot(e)) * e;
      };
      const double ta = temperature_[f.left], tb = temperature_[f.right];
      const Vec2 gu = corrected(0.5 * (ga.col(1) + gb.col(1)), b[1] - a[1]);
      const Vec2 gv = corrected(0.5 * (ga.col(2) + gb.col(2)), b[2] - a[2]);
      const Vec2 gt = corrected(
          0.5 * (temperature_gradient_[f.left] + temperature_gradient_[f.right]), tb - ta);
      const double tf = 0.5 * (ta + tb), mu = gas.Viscosity(tf);
      const double mu_t = turbulent ? 0.5 * (mu_t_[f.left] + mu_t_[f.right]) : 0.0;
      flux -= ViscousFlux(gu, gv, gt, 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]), mu + mu_t,
                          mu * cp_over_pr + mu_t * cp_over_prt, true, f.normal);
    }
    flux_.col(fi) = flux * f.length;
  }

#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = ni; fi < nf; ++fi) {
    const Face& f = mesh_.face(fi);
    const int b = fi - ni;
    const BoundaryKind kind = bc_[f.group].kind;
    const State wb = boundary_w_.col(b);
    State flux;
    double p_face;
    const bool is_wall = kind == BoundaryKind::kWall || kind == BoundaryKind::kSlip ||
                         kind == BoundaryKind::kSymmetry;
    if (is_wall) {
      // No mass crosses a wall; the pressure is the interior's, reconstructed to the face.
      // The wall moves with the mesh, so the work p (w.n) is that of the face's swept area.
      p_face = reconstruct(f.left, f.from_left)[3];
      const double wn = grid_flux_[fi] / f.length;
      flux = State(0.0, p_face * f.normal.x(), p_face * f.normal.y(), p_face * wn);
    } else {
      flux = EulerFlux(wb, f.normal, gamma);
      if (grid_flux_[fi] != 0.0) flux -= grid_flux_[fi] / f.length * ToConservative(wb, gamma);
      p_face = wb[3];
    }
    Vec2 viscous_force = Vec2::Zero();
    if (viscous && kind != BoundaryKind::kSlip && kind != BoundaryKind::kSymmetry) {
      const State a = w_.col(f.left);
      const Mat24& ga = gradient_[f.left];
      const double dist = centre_distance_[fi];
      const Vec2& e = centre_line_[fi];
      auto corrected = [&](const Vec2& g, double jump) -> Vec2 {
        return g + (jump / dist - g.dot(e)) * e;
      };
      const double ta = temperature_[f.left], tb = wb[3] / (wb[0] * rgas);
      const Vec2 gu = corrected(ga.col(1), wb[1] - a[1]);
      const Vec2 gv = corrected(ga.col(2), wb[2] - a[2]);
      const Vec2 gt = corrected(temperature_gradient_[f.left], tb - ta);
      const bool heat = !(kind == BoundaryKind::kWall && bc_[f.group].wall_temperature_k <= 0);
      const double mu = gas.Viscosity(tb);
      // Resolved, nu~ = 0 on a wall, and so is the eddy viscosity; elsewhere the cell's. With
      // the wall function, the eddy viscosity that gives Spalding's stress for the velocity
      // along the wall at the line of centres' distance (so a first cell at y+ ~ 1 has none,
      // and the stress is the resolved one).
      double mu_t = turbulent && kind != BoundaryKind::kWall ? mu_t_[f.left] : 0.0;
      if (wall_function_ && kind == BoundaryKind::kWall) {
        const Vec2 slip(a[1] - wb[1], a[2] - wb[2]);
        const double along = (slip - slip.dot(f.normal) * f.normal).norm();
        const sa::WallFriction wf = sa::WallFunction(wb[0], mu, along, dist);
        mu_t = wf.mu_t;
        wall_u_tau_[b] = wf.u_tau;
        wall_mu_t_[b] = wf.mu_t;
      }
      const State fv = ViscousFlux(gu, gv, gt, wb[1], wb[2], mu + mu_t,
                                   mu * cp_over_pr + mu_t * cp_over_prt, heat, f.normal);
      flux -= fv;
      viscous_force = -Vec2(fv[1], fv[2]) * f.length;
    }
    flux_.col(fi) = flux * f.length;
    // Force by the fluid on the boundary: momentum leaving the fluid through it.
    force_p_[b] = (p_face - p_ref) * f.length * f.normal;
    force_v_[b] = viscous_force;
  }
}

void FlowSolver::GatherResidual(Eigen::Matrix4Xd& r) const {
  const int nc = mesh_.num_cells();
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    State sum = State::Zero();
    const int* faces = mesh_.cell_faces_begin(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const int fi = faces[k];
      if (mesh_.face(fi).left == c)
        sum += flux_.col(fi);
      else
        sum -= flux_.col(fi);
    }
    r.col(c) = sum;
  }
}

void FlowSolver::ComputeSpectralRadii() {
  const GasOptions& gas = options_.gas;
  const double gamma = gas.gamma, rgas = gas.gas_constant_j_per_kg_k;
  const double visc_factor = std::max(4.0 / 3.0, gamma / gas.prandtl);
  const int ni = mesh_.num_interior_faces(), nf = mesh_.num_faces(), nc = mesh_.num_cells();
  const bool turbulent = options_.turbulence.active();
  auto radius = [&](const State& w, const Vec2& n, double vn, double normal_distance, double mu_t) {
    const double c = std::sqrt(gamma * w[3] / w[0]);
    double r = std::abs(w[1] * n.x() + w[2] * n.y() - vn) + c;
    if (gas.viscous()) {
      const double nu = visc_factor * (gas.Viscosity(w[3] / (w[0] * rgas)) + mu_t) / w[0];
      r += 2 * nu / normal_distance;
    }
    return r;
  };
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = 0; fi < nf; ++fi) {
    const Face& f = mesh_.face(fi);
    if (fi < ni) {
      const State w = 0.5 * (w_.col(f.left) + w_.col(f.right));
      const double mu_t = turbulent ? 0.5 * (mu_t_[f.left] + mu_t_[f.right]) : 0.0;
      spectral_[fi] = radius(w, f.normal, grid_flux_[fi] / f.length,
                             std::abs((f.from_left - f.from_right).dot(f.normal)), mu_t) *
                      f.length;
    } else {
      // Half a cell from the centre to the face: the viscous term 2 nu / (2 d) = nu / d.
      spectral_[fi] =
          radius(w_.col(f.left), f.normal, grid_flux_[fi] / f.length,
                 2 * std::abs(f.from_left.dot(f.normal)), turbulent ? mu_t_[f.left] : 0.0) *
          f.length;
    }
  }
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int c = 0; c < nc; ++c) {
    // The flux tensor of the current state, which every LU-SGS sweep differences against.
    const State u = u_.col(c);
    base_flux_x_.col(c) = EulerFluxConservative(u, Vec2(1, 0), gamma);
    base_flux_y_.col(c) = EulerFluxConservative(u, Vec2(0, 1), gamma);
    double sum = 0, boundary = 0;
    const int* faces = mesh_.cell_faces_begin(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      sum += spectral_[faces[k]];
      if (faces[k] >= ni) boundary += spectral_[faces[k]];
    }
    spectral_sum_[c] = sum;
    spectral_boundary_[c] = boundary;
  }
}

void FlowSolver::Evaluate(const Eigen::Matrix4Xd& u, double t, Eigen::Matrix4Xd& r) {
  ++evaluations_;
  ComputePrimitives(u);
  ComputeBoundaryStates(t);
  if (options_.numerics.second_order || options_.gas.viscous()) ComputeGradients();
  // The Krylov solver's difference quotients keep the limiter of the state they perturb:
  // smoother products, and a sixth of the residual's cost saved.
  if (options_.numerics.second_order && !freeze_limiter_ && !step_limiter_frozen_)
    ComputeLimiters();
  ComputeFluxes();
  GatherResidual(r);
}

const Eigen::Matrix4Xd& FlowSolver::EvaluateResidual() {
  Evaluate(u_, time_s_, residual_);
  evaluated_current_ = true;
  return residual_;
}

double FlowSolver::StableTimeStep(double cfl) {
  ComputeSpectralRadii();  // from the primitives of the last evaluation, the current state
  double dt = std::numeric_limits<double>::infinity();
  for (int c = 0; c < mesh_.num_cells(); ++c)
    dt = std::min(dt, cfl * mesh_.cell_area(c) / spectral_sum_[c]);
  return dt;
}

}  // namespace panto::flow
