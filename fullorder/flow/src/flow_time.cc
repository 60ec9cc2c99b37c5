// The flow solver in time: explicit RK3, BDF2 with dual-time inner iterations (LU-SGS, or
// Newton-Krylov with GMRES), the physical check of each step.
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

namespace {
// Spalart-Allmaras sweeps per inner iteration of the mean flow (flow_turbulence.cc).
constexpr int kTurbulenceSweeps = 2;
// The parts of an update that jumped (flow.time.jump_growth) tried: 1/2, 1/4, ... 1/64.
constexpr int kBacktracks = 6;
}  // namespace

double FlowSolver::UnsteadyNorm(const Eigen::Matrix4Xd& r) const {
  const ReferenceOptions& ref = options_.reference;
  const double rho = ref.density_kg_m3, c = ref.sound_speed_mps;
  // Acoustic scales for the conservative variables, times the convective rate U/L.
  const State inv_scale = State(1 / rho, 1 / (rho * c), 1 / (rho * c), 1 / (rho * c * c)) *
                          ref.length_m / ref.velocity_mps;
  const int nc = mesh_.num_cells();
  const double sum = BlockSum(nc, threads_, norm_terms_, [&](int k) {
    return (r.col(k).cwiseProduct(inv_scale) / mesh_.cell_area(k)).squaredNorm();
  });
  return std::sqrt(sum / nc);
}

bool FlowSolver::CheckPhysical(const Eigen::Matrix4Xd& u, std::string* message) const {
  const double gamma = options_.gas.gamma;
  auto bad = [&](int c) {
    const State w = ToPrimitive(u.col(c), gamma);
    return !(w[0] > 0) || !(w[3] > 0) || !std::isfinite(w[1]) || !std::isfinite(w[2]);
  };
  // Counted over the threads; the first bad cell is then found serially (a failure is rare).
  if (BlockSum(mesh_.num_cells(), threads_, norm_terms_,
               [&](int c) { return bad(c) ? 1.0 : 0.0; }) == 0)
    return true;
  for (int c = 0; c < mesh_.num_cells(); ++c) {
    const State w = ToPrimitive(u.col(c), gamma);
    if (bad(c)) {
      *message = "non-physical state (density " + FormatReal(w[0]) + " kg/m^3, pressure " +
                 FormatReal(w[3]) + " Pa) in the cell at " + PointText(mesh_.cell_centroid(c)) +
                 " at t = " + FormatReal(time_s_) + " s";
      return false;
    }
  }
  return true;
}

StepReport FlowSolver::Step(double dt_s) {
  PANTO_CHECK(dt_s > 0 && std::isfinite(dt_s),
              "flow step dt = " + FormatReal(dt_s) + " s: must be positive and finite");
  // Once the mesh has moved, BDF2's grid fluxes remember the last step's motion: a step without
  // new nodes is a step with the nodes held where they are.
  if (moving_) return Step(dt_s, mesh_.nodes());
  return options_.time.scheme == TimeScheme::kExplicitRk3 ? StepRk3(dt_s) : StepDualTime(dt_s);
}

StepReport FlowSolver::Step(double dt_s, const std::vector<Vec2>& nodes_at_end) {
  PANTO_CHECK(dt_s > 0 && std::isfinite(dt_s),
              "flow step dt = " + FormatReal(dt_s) + " s: must be positive and finite");
  PANTO_CHECK(options_.time.scheme == TimeScheme::kDualTimeBdf2,
              "a moving mesh needs flow.time.scheme bdf2_dual_time (rk3 is for fixed meshes)");
  // Swept areas of the faces, nodes moving linearly over the step: the quadrilateral between a
  // face's old and new positions, positive when it moves along its normal. In 2D this is exact,
  // so the discrete geometric conservation law holds to round-off.
  const std::vector<Vec2>& old_nodes = mesh_.nodes();
  PANTO_CHECK(nodes_at_end.size() == old_nodes.size(),
              "moving the flow mesh: " + std::to_string(nodes_at_end.size()) + " nodes given for " +
                  std::to_string(old_nodes.size()));
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = 0; fi < mesh_.num_faces(); ++fi) {
    const Face& f = mesh_.face(fi);
    const Vec2 &a = old_nodes[f.nodes[0]], &b = old_nodes[f.nodes[1]];
    const Vec2 &a1 = nodes_at_end[f.nodes[0]], &b1 = nodes_at_end[f.nodes[1]];
    // Shoelace over (a, a1, b1, b).
    swept_[fi] = 0.5 * ((a.x() * a1.y() - a1.x() * a.y()) + (a1.x() * b1.y() - b1.x() * a1.y()) +
                        (b1.x() * b.y() - b.x() * b1.y()) + (b.x() * a.y() - a.x() * b.y()));
  }
  old_nodes_ = old_nodes;
  const int bad = mesh_.MoveNodes(nodes_at_end, threads_);
  PANTO_CHECK(bad < 0, "moving the flow mesh inverts the cell at " +
                           PointText(mesh_.cell_centroid(bad)) +
                           " at t = " + FormatReal(time_s_ + dt_s) + " s");
  ComputeGeometryTerms();
  // The turbulence model's length scale follows the bodies.
  if (wall_distance_) wall_distance_->Update(mesh_, threads_);
  moving_ = true;
  const StepReport report = StepDualTime(dt_s);
  if (report.failed) {
    mesh_.MoveNodes(old_nodes_, threads_);  // back to the state before the step
    ComputeGeometryTerms();
    if (wall_distance_) wall_distance_->Update(mesh_, threads_);
  }
  return report;
}

StepReport FlowSolver::Step(double dt_s, const std::vector<Vec2>& nodes_at_end,
                            const WarmStart& warm) {
  PANTO_ASSERT(!warm.guess || warm.guess->cols() == mesh_.num_cells());
  warm_ = &warm;
  try {
    const StepReport report = Step(dt_s, nodes_at_end);
    warm_ = nullptr;
    return report;
  } catch (...) {
    warm_ = nullptr;
    throw;
  }
}

StepReport FlowSolver::StepRk3(double dt) {
  StepReport report;
  const int nc = mesh_.num_cells();
  u_n_ = u_;
  if (!evaluated_current_) Evaluate(u_, time_s_, residual_);
  auto update = [&](double a, double b, const Eigen::Matrix4Xd& base, Eigen::Matrix4Xd& out) {
  // out = a * u_n + b * (base - dt R / area)
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int c = 0; c < nc; ++c)
      out.col(c) = a * u_n_.col(c) + b * (base.col(c) - dt / mesh_.cell_area(c) * residual_.col(c));
  };
  update(0.0, 1.0, u_n_, u_stage_);
  Evaluate(u_stage_, time_s_ + dt, residual_);
  update(0.75, 0.25, u_stage_, u_stage_);
  Evaluate(u_stage_, time_s_ + 0.5 * dt, residual_);
  update(1.0 / 3.0, 2.0 / 3.0, u_stage_, u_);
  if (!CheckPhysical(u_, &report.message)) {
    u_ = u_n_;
    evaluated_current_ = false;
    report.failed = true;
    report.time_s = time_s_;
    return report;
  }
  time_s_ += dt;
  ++steps_taken_;
  dt_previous_ = dt;
  Evaluate(u_, time_s_, residual_);
  if (RelaxIncomingCharacteristics(dt))
    Evaluate(u_, time_s_, residual_);  // with the relaxed boundaries: the next step's first stage
  evaluated_current_ = true;
  report.time_s = time_s_;
  return report;
}

void FlowSolver::UnsteadyResidual(const Eigen::Matrix4Xd& u, double t, Eigen::Matrix4Xd& r) {
  Evaluate(u, t, r);
  const int nc = mesh_.num_cells();
  const Bdf2Weights& b = bdf2_;
  if (moving_) {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int c = 0; c < nc; ++c)
      r.col(c) += (b.a0 * mesh_.cell_area(c) * u.col(c) + b.a1 * area_n_[c] * u_n_.col(c) +
                   b.a2 * area_nm1_[c] * u_nm1_.col(c)) /
                  b.dt;
  } else {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int c = 0; c < nc; ++c)
      r.col(c) +=
          mesh_.cell_area(c) / b.dt * (b.a0 * u.col(c) + b.a1 * u_n_.col(c) + b.a2 * u_nm1_.col(c));
  }
}

void FlowSolver::LuSgsSweep(const Eigen::Matrix4Xd& rhs, Eigen::Matrix4Xd& du) {
  // One LU-SGS sweep on (D + L + U) du = rhs, with D = sum of face spectral radii times
  // (1/CFL + 1/2) + a0 area/dt and the off-diagonal blocks from flux differences about the
  // current state (Sharov and Nakahashi's matrix-free form). Spectral radii and the base fluxes
  // must be current (ComputeSpectralRadii).
  const double inv_cfl = 1.0 / options_.time.pseudo_cfl;
  const double gamma = options_.gas.gamma;
  auto off_diagonal = [&](int c, int colour, bool lower) {
    State sum = State::Zero();
    const int* faces = mesh_.cell_faces_begin(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const int fi = faces[k];
      const Face& f = mesh_.face(fi);
      if (f.boundary()) continue;
      const int other = f.left == c ? f.right : f.left;
      if (lower ? colour_of_[other] >= colour : colour_of_[other] <= colour) continue;
      const Vec2 n = f.left == c ? f.normal : Vec2(-f.normal);
      const State uo = u_.col(other), duo = du.col(other);
      const State df = EulerFluxConservative(uo + duo, n, gamma) -
                       (base_flux_x_.col(other) * n.x() + base_flux_y_.col(other) * n.y());
      const double swept = f.left == c ? grid_flux_[fi] : -grid_flux_[fi];
      sum += 0.5 * (df * f.length - swept * duo - spectral_[fi] * duo);
    }
    return sum;
  };
  // A boundary face has no neighbour to share its flux Jacobian with: all of it is diagonal.
  auto diagonal = [&](int c) {
    return spectral_sum_[c] * (inv_cfl + 0.5) + 0.5 * spectral_boundary_[c] +
           bdf2_.a0 * mesh_.cell_area(c) / bdf2_.dt;
  };
  // One parallel region for both sweeps: a colour's cells are shared out, and the barrier at
  // the end of each `omp for` orders the colours (a region per colour costs more than the
  // work of a small colour).
  const int colours = num_colours();
#pragma omp parallel num_threads(threads_)
  {
    for (int colour = 0; colour < colours; ++colour) {
#pragma omp for schedule(static)
      for (int k = colour_start_[colour]; k < colour_start_[colour + 1]; ++k) {
        const int c = colour_cells_[k];
        du.col(c) = (rhs.col(c) - off_diagonal(c, colour, true)) / diagonal(c);
      }
    }
    for (int colour = colours - 1; colour >= 0; --colour) {
#pragma omp for schedule(static)
      for (int k = colour_start_[colour]; k < colour_start_[colour + 1]; ++k) {
        const int c = colour_cells_[k];
        du.col(c) -= off_diagonal(c, colour, false) / diagonal(c);
      }
    }
  }
}

void FlowSolver::NewtonKrylovUpdate(double t_new, double linear_tolerance) {
  // Flexible GMRES, right-preconditioned by one LU-SGS sweep, on J du = -F with J v from a
  // finite difference of the unsteady residual F. Vectors of the residual space are scaled as
  // UnsteadyNorm scales them (per variable, per unit area), so the Krylov inner products weigh
  // cells and variables as the convergence test does. Every vector operation runs over the
  // threads: serial ones would leave the other cores waiting. Each pass over the cells also
  // takes the inner product the next step needs (BlockSum's terms update the vectors they
  // sum): a pass costs about as much as the arithmetic of a small vector operation, and the
  // per-cell arithmetic, hence the result, is that of separate passes.
  const int m = options_.time.krylov_dimension;
  const int nc = mesh_.num_cells();
  if (static_cast<int>(krylov_v_.size()) != m + 1) {
    krylov_v_.assign(m + 1, Eigen::Matrix4Xd::Zero(4, nc));
    krylov_z_.assign(m, Eigen::Matrix4Xd::Zero(4, nc));
    krylov_weight_.setZero(4, nc);
  }
  const ReferenceOptions& ref = options_.reference;
  const double rho = ref.density_kg_m3, c0 = ref.sound_speed_mps;
  // Conservative variables and their residuals in acoustic units.
  const State inv_scale(1 / rho, 1 / (rho * c0), 1 / (rho * c0), 1 / (rho * c0 * c0));
  const State inv_scale_sq = inv_scale.cwiseAbs2();
  auto& W = krylov_weight_;
  Eigen::Matrix4Xd& v0 = krylov_v_[0];
  auto sum_cells = [&](auto&& term) { return BlockSum(nc, threads_, norm_terms_, term); };
  const double beta = std::sqrt(sum_cells([&](int c) {
    W.col(c) = inv_scale / mesh_.cell_area(c);
    v0.col(c) = -residual_.col(c).cwiseProduct(W.col(c));
    du_.col(c).setZero();
    return v0.col(c).dot(v0.col(c));
  }));
  if (!(beta > 0)) return;
  h_.setZero(m + 1, m);
  g_.setZero(m + 1);
  cs_.setZero(m);
  sn_.setZero(m);
  auto& h = h_;
  g_[0] = beta;
  // Norm of the unknowns' state, in acoustic units.
  const double u_norm = std::sqrt(sum_cells([&](int c) {
    u_base_.col(c) = u_.col(c);
    residual_base_.col(c) = residual_.col(c);
    return u_base_.col(c).cwiseAbs2().dot(inv_scale_sq);
  }));
  double scale_vj = 1.0 / beta;  // v_j's normalisation, applied in the pass that reads it
  int j = 0;
  for (; j < m; ++j) {
    // The preconditioner at the residual's own size, where the sweep's flux differences are
    // nearly linear.
    Eigen::Matrix4Xd& vj = krylov_v_[j];
    const bool divide = j == 0;  // v_0 is divided by beta, later vectors multiplied by 1/h
    ForEachCell(nc, threads_, [&](int c) {
      if (divide)
        vj.col(c) /= beta;
      else
        vj.col(c) *= scale_vj;
      stage_rhs_.col(c) = beta * vj.col(c).cwiseQuotient(W.col(c));
    });
    Eigen::Matrix4Xd& zj = krylov_z_[j];
    InvertImplicitOperator(stage_rhs_, zj);
    const double z_norm = std::sqrt(sum_cells([&](int c) {
      zj.col(c) /= beta;
      return zj.col(c).cwiseAbs2().dot(inv_scale_sq);
    }));
    if (!(z_norm > 0)) break;
    const double eps = 1e-7 * (1 + u_norm) / z_norm;
    ForEachCell(nc, threads_, [&](int c) { u_stage_.col(c) = u_base_.col(c) + eps * zj.col(c); });
    freeze_limiter_ = true;
    UnsteadyResidual(u_stage_, t_new, residual_);
    freeze_limiter_ = false;
    Eigen::Matrix4Xd& w = krylov_v_[j + 1];
    h(0, j) = sum_cells([&](int c) {
      w.col(c) = (residual_.col(c) - residual_base_.col(c)).cwiseProduct(W.col(c)) / eps;
      return w.col(c).dot(v0.col(c));
    });
    // Modified Gram-Schmidt: removing v_i's part and taking the product with v_i+1 (or the
    // norm, after the last) in one pass.
    for (int i = 0; i <= j; ++i) {
      const Eigen::Matrix4Xd& vi = krylov_v_[i];
      const double hij = h(i, j);
      if (i < j) {
        const Eigen::Matrix4Xd& next = krylov_v_[i + 1];
        h(i + 1, j) = sum_cells([&](int c) {
          w.col(c) -= hij * vi.col(c);
          return w.col(c).dot(next.col(c));
        });
      } else {
        h(j + 1, j) = std::sqrt(sum_cells([&](int c) {
          w.col(c) -= hij * vi.col(c);
          return w.col(c).dot(w.col(c));
        }));
      }
    }
    // A zero norm ends the iteration below (the residual is then met exactly).
    if (h(j + 1, j) > 0) scale_vj = 1.0 / h(j + 1, j);
    if (GivensRotateColumn(j, linear_tolerance * beta)) {
      ++j;
      break;
    }
  }
  krylov_iterations_ += j;
  KrylovCorrection(j);
}

bool FlowSolver::GivensRotateColumn(int j, double residual_target) {
  auto& h = h_;
  auto& g = g_;
  auto& cs = cs_;
  auto& sn = sn_;
  for (int i = 0; i < j; ++i) {  // earlier rotations on the new column
    const double a = h(i, j), b = h(i + 1, j);
    h(i, j) = cs[i] * a + sn[i] * b;
    h(i + 1, j) = -sn[i] * a + cs[i] * b;
  }
  const double r = std::hypot(h(j, j), h(j + 1, j));
  cs[j] = r > 0 ? h(j, j) / r : 1.0;
  sn[j] = r > 0 ? h(j + 1, j) / r : 0.0;
  h(j, j) = r;
  h(j + 1, j) = 0;
  g[j + 1] = -sn[j] * g[j];
  g[j] = cs[j] * g[j];
  return std::abs(g[j + 1]) <= residual_target || !(h(j, j) > 0);
}

void FlowSolver::KrylovCorrection(int j) {
  // du = Z y with H y = g (upper triangular after the rotations).
  const int m = options_.time.krylov_dimension;
  y_.setZero(m);  // the first j entries are used; a fixed size keeps the heap out of the step
  auto& y = y_;
  for (int i = j - 1; i >= 0; --i) {
    double sum = g_[i];
    for (int k = i + 1; k < j; ++k) sum -= h_(i, k) * y[k];
    y[i] = h_(i, i) != 0 ? sum / h_(i, i) : 0.0;
  }
  ForEachCell(mesh_.num_cells(), threads_, [&](int c) {
    for (int i = 0; i < j; ++i) du_.col(c) += y[i] * krylov_z_[i].col(c);
    u_.col(c) = u_base_.col(c);
  });
}

void FlowSolver::BeginDualTimeStep(double dt) {
  // BDF2 with a variable step (BDF1 on the first step): dU/dt ~ (a0 U + a1 U^n + a2 U^n-1)/dt.
  double a0 = 1, a1 = -1, a2 = 0;
  if (steps_taken_ > 0) {
    const double w = dt / dt_previous_;
    a0 = (1 + 2 * w) / (1 + w);
    a1 = -(1 + w);
    a2 = w * w / (1 + w);
  }
  bdf2_ = {a0, a1, a2, dt};
  if (moving_) {
    // Grid fluxes that make BDF2 keep a uniform flow uniform: with a0 + a1 + a2 = 0,
    // a0 A^n+1 + a1 A^n + a2 A^n-1 = sum over faces of (a0 dA^n+1 - a2 dA^n).
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int fi = 0; fi < mesh_.num_faces(); ++fi)
      grid_flux_[fi] = (a0 * swept_[fi] - a2 * swept_previous_[fi]) / dt;
  }
  u_n_ = u_;
  nt_n_ = nt_;
}

double FlowSolver::InitialGuess(double dt, double t_new) {
  // Initial guess: linear extrapolation in time when asked for (and physical). It saves inner
  // iterations when the step resolves the flow, as the panhead cases' does, but amplifies the
  // error left by unconverged inner iterations when the step is long (docs/design_notes.md), so
  // the solver leaves it off unless a case asks.
  if (warm_ && warm_->guess) {
    u_ = *warm_->guess;
    std::string ignored;
    if (!CheckPhysical(u_, &ignored)) u_ = u_n_;
  }
  // The inner tolerance is a drop from the residual the step starts with. An extrapolated start
  // begins nearer the solution, so its own residual would ask for more than the same tolerance
  // asks of the previous state: the drop is measured from the previous state's residual
  // instead (one evaluation), and the tolerance means the same with or without extrapolation.
  double reference_norm = warm_ ? warm_->reference_norm : 0.0;
  nt_reference_norm_ = 0;
  if (!(warm_ && warm_->guess) && steps_taken_ > 0 && options_.time.extrapolate_guess) {
    const double w = dt / dt_previous_;
    u_ = u_n_ + w * (u_n_ - u_nm1_);
    std::string ignored;
    if (!CheckPhysical(u_, &ignored)) {
      u_ = u_n_;
    } else if (!(reference_norm > 0)) {
      // Only a scale: the limiter of u^n, which the last evaluation of the previous step left,
      // serves (and saves computing it again). The eddy viscosity is still that of u^n.
      freeze_limiter_ = true;
      UnsteadyResidual(u_n_, t_new, residual_);
      freeze_limiter_ = false;
      reference_norm = UnsteadyNorm(residual_);
      if (options_.turbulence.active()) nt_reference_norm_ = TurbulenceResidual();
    }
    // nu~ extrapolated with the mean flow: a step then changes the eddy viscosity little, and
    // the mean flow's first update is not undone by it.
    if (options_.turbulence.active()) {
      nt_ = nt_n_ + w * (nt_n_ - nt_nm1_);
      if (options_.turbulence.model == TurbulenceModel::kSa) nt_ = nt_.cwiseMax(0.0);
    }
  }
  return reference_norm;
}

bool FlowSolver::ApplyInnerUpdate(StepReport* report) {
  // An inexact Newton (or LU-SGS) update can overshoot into negative density or pressure in
  // a cell where the flow changes fast; a shorter step in the same direction is still a
  // descent step. Halve it, down to 1/1024, before giving up; a physical update is untouched,
  // so every run that never overshoots is the same bit for bit.
  constexpr int kMaxHalvings = 10;
  u_ += du_;
  double fraction = 1.0;
  bool physical = CheckPhysical(u_, &report->message);
  for (int h = 0; !physical && h < kMaxHalvings; ++h) {
    fraction *= 0.5;
    u_ -= fraction * du_;  // u = u_before + fraction du
    physical = CheckPhysical(u_, &report->message);
  }
  if (fraction < 1.0 && physical) {
    ++report->halved_updates;
    report->message.clear();
  }
  update_fraction_ = fraction;
  return physical;
}

double FlowSolver::EvaluateUnsteadyNorm(double t_new) {
  if (options_.turbulence.active()) ComputeEddyViscosity();
  UnsteadyResidual(u_, t_new, residual_);
  return UnsteadyNorm(residual_);
}

double FlowSolver::BacktrackInnerUpdate(double t_new, double norm_before) {
  // A Newton update whose linear model said it would lower the residual and which multiplied
  // it instead left the region where the model holds (the 123 problem's last update of a step
  // with two Newton steps: 23 times the residual it started from, the step ending 4.5 times
  // above its start). The same direction, shorter, is what a line search keeps. Every part of
  // the update is physical: the states with positive density and pressure form a convex set,
  // and both ends of the update are in it.
  double fraction = update_fraction_;  // u_ = u_before + fraction du_
  double best_fraction = 0, best_norm = norm_before;
  for (int k = 0; k < kBacktracks; ++k) {
    u_ -= 0.5 * fraction * du_;
    fraction *= 0.5;
    const double norm = EvaluateUnsteadyNorm(t_new);
    if (norm < best_norm) {
      best_norm = norm;
      best_fraction = fraction;
    }
    if (norm <= norm_before) break;
  }
  if (fraction != best_fraction) {
    u_ += (best_fraction - fraction) * du_;
    best_norm = EvaluateUnsteadyNorm(t_new);
  }
  update_fraction_ = best_fraction;
  // The factorisation may be what misled the update: the next one is made afresh.
  factorised_ = false;
  return best_norm;
}

void FlowSolver::FinishDualTimeStep(double dt, double t_new) {
  if (moving_) {
    swept_previous_.swap(swept_);
    for (int c = 0; c < mesh_.num_cells(); ++c) {
      area_nm1_[c] = area_n_[c];
      area_n_[c] = mesh_.cell_area(c);
    }
  }
  u_nm1_ = u_n_;
  nt_nm1_ = nt_n_;
  dt_previous_ = dt;
  time_s_ = t_new;
  ++steps_taken_;
  RelaxIncomingCharacteristics(dt);
  // The last evaluation was at the final state and time: forces and gradients are current, but
  // residual_ holds the unsteady residual, so the next explicit use must re-evaluate.
  evaluated_current_ = false;
}

StepReport FlowSolver::FailStep(int iteration, StepReport report) {
  factorised_ = false;  // the retry starts from the step's own state
  step_limiter_frozen_ = false;
  u_ = u_n_;
  if (options_.turbulence.active()) {
    nt_ = nt_n_;
    ComputeEddyViscosity();
  }
  Evaluate(u_, time_s_, residual_);
  evaluated_current_ = true;
  report.failed = true;
  report.time_s = time_s_;
  report.inner_iterations = iteration + 1;
  return report;
}

StepReport FlowSolver::StepDualTime(double dt) {
  StepReport report;
  const double t_new = time_s_ + dt;
  BeginDualTimeStep(dt);
  const double reference_norm = InitialGuess(dt, t_new);
  const bool krylov = options_.time.inner_solver == InnerSolver::kNewtonKrylov;
  const long krylov_before = krylov_iterations_;
  const bool turbulent = options_.turbulence.active();
  const double tolerance = options_.time.inner_tolerance;
  double norm0 = 0, norm = 0, nt_norm0 = 0, nt_norm = 0;
  double norm_before = 0;  // the norm the last update started from
  int iteration = 0;
  // The limiter switches wherever an extremum of the reconstruction moves past a face, so an
  // inner iteration's residual is not differentiable there, and Newton's iterations can cycle
  // among the switches' sides instead of converging. Kept from `freeze_limiter_after` on, the
  // step converges to the residual of the limiter it last saw (as FUN3D and SU2 freeze theirs).
  // (A first-order scheme has no limiter, and `none`'s is all ones: keeping either is a no-op.)
  const int freeze_after = options_.numerics.freeze_limiter_after;
  step_limiter_frozen_ = false;
  // Residual jumps (flow.time.jump_growth, default 10: the wall-resolved panhead's
  // unconverged steps end at 0.5-2 times the residual they start from, 99 % of them, and a
  // thin tail reaches 3e5; docs/verification.md, "Steps that went wrong").
  // A start that is not the previous state (extrapolated, or the coupling's guess) with far
  // more residual than the previous state has: on the wall-resolved panhead with one Newton
  // step a step the extrapolated start of t = 0.07865 s had 5.4e6 against u^n's 12.5, the
  // one update took it to 2.4e6, and the strips' lift spiked to -2481 N. The step starts
  // from u^n instead.
  const double jump = options_.time.jump_growth;
  for (;; ++iteration) {
    if (freeze_after > 0 && iteration == freeze_after) step_limiter_frozen_ = true;
    norm = EvaluateUnsteadyNorm(t_new);
    if (jump > 0 && iteration == 0 && reference_norm > 0 && norm > jump * reference_norm) {
      u_ = u_n_;
      if (turbulent) nt_ = nt_n_;
      norm = EvaluateUnsteadyNorm(t_new);
      ++report.jumps_taken_back;
    }
    // The last update a step may take, had it multiplied the residual, would be the state the
    // step ends with. (An earlier one is left to the updates after it: through the 123
    // problem's rarefactions Newton passes a residual 23 times its start and converges from
    // there, where taking that update back ends the run.)
    if (jump > 0 && iteration == options_.time.max_inner && iteration > 0 &&
        norm > jump * norm_before && norm > tolerance * norm0) {
      norm = BacktrackInnerUpdate(t_new, norm_before);
      ++report.jumps_taken_back;
    }
    if (turbulent) nt_norm = TurbulenceResidual();
    if (iteration == 0) {
      norm0 = reference_norm > 0 ? reference_norm : norm;
      nt_norm0 = nt_reference_norm_ > 0 ? nt_reference_norm_ : nt_norm;
    }
    // nu~'s equation must drop as far as the mean flow's: the eddy viscosity it gives enters
    // every viscous flux.
    const bool nt_done = !turbulent || nt_norm <= tolerance * nt_norm0 || nt_norm < 1e-14;
    if ((norm <= tolerance * norm0 || norm < 1e-14) && nt_done) break;
    if (iteration == options_.time.max_inner) {
      report.converged = false;
      break;
    }
    // nu~ first, from the evaluation just made. Its sweeps are cheap beside the mean flow's
    // update, so it takes kTurbulenceSweeps of them against the same mean flow, and seldom
    // holds the step back for an extra iteration.
    bool nt_ok = true;
    for (int sweep = 0; turbulent && nt_ok && sweep < kTurbulenceSweeps; ++sweep) {
      if (sweep > 0) TurbulenceResidual();
      nt_ok = TurbulenceUpdate(&report.message);
    }
    if (!nt_ok) return FailStep(iteration, report);
    const bool gauss_seidel =
        turbulent && options_.turbulence.coupling == TurbulenceCoupling::kGaussSeidel;
    if (gauss_seidel) {
      // The mean flow's update then starts from the eddy viscosity of the nu~ just updated, a
      // Gauss-Seidel pass over the two equations for one more evaluation. Lagged by an
      // iteration, the two updates chased each other in the wall layer: on the flat plate the
      // mean flow's residual and nu~'s alternated by a factor of three from one iteration to
      // the next and stopped falling (docs/design_notes.md, the wall layer's two-cycles).
      // Under `jacobi` the update takes the evaluation just made, with the eddy viscosity of
      // the iteration's start, and the next evaluation takes the new nu~'s.
      ComputeEddyViscosity();
      UnsteadyResidual(u_, t_new, residual_);
    }
    // What the last update starts from, for the guard above (with SA, the residual just
    // re-evaluated under gauss_seidel; a norm costs a pass over the cells, so only when the
    // guard reads it).
    if (jump > 0 && iteration + 1 == options_.time.max_inner)
      norm_before = gauss_seidel ? UnsteadyNorm(residual_) : norm;
    ComputeSpectralRadii();
    if (!RefreshImplicitOperator()) {
      report.message = "flow: the implicit operator is singular at t = " + FormatReal(t_new) + " s";
      return FailStep(iteration, report);
    }
    if (krylov) {
      // GMRES need not solve the linear system further than the step's own stop asks: half the
      // remaining way to the inner tolerance is enough (an inexact Newton step's forcing term).
      // A step that starts near its solution, as the coupling's repeated windows do, then
      // costs a few vectors instead of a full Krylov space.
      const double needed = 0.5 * options_.time.inner_tolerance * norm0 / norm;
      NewtonKrylovUpdate(t_new, std::max(options_.time.krylov_tolerance, std::min(0.5, needed)));
    } else {
      stage_rhs_ = -residual_;
      InvertImplicitOperator(stage_rhs_, du_);
    }
    if (!ApplyInnerUpdate(&report)) return FailStep(iteration, report);
  }
  step_limiter_frozen_ = false;
  report.inner_iterations = iteration;
  report.krylov_iterations = static_cast<int>(krylov_iterations_ - krylov_before);
  report.residual_drop = norm0 > 0 ? norm / norm0 : 0.0;
  report.turbulence_drop = nt_norm0 > 0 ? nt_norm / nt_norm0 : 0.0;
  report.initial_norm = norm0;
  FinishDualTimeStep(dt, t_new);
  report.time_s = time_s_;
  return report;
}

}  // namespace panto::flow
