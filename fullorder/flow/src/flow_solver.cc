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

namespace panto::flow {

const EnumNames<LimiterKind>& LimiterNames() {
  static const EnumNames<LimiterKind> names = {{LimiterKind::kNone, "none"},
                                               {LimiterKind::kVenkatakrishnan, "venkatakrishnan"},
                                               {LimiterKind::kBarthJespersen, "barth_jespersen"}};
  return names;
}

const EnumNames<TimeScheme>& TimeSchemeNames() {
  static const EnumNames<TimeScheme> names = {{TimeScheme::kDualTimeBdf2, "bdf2_dual_time"},
                                              {TimeScheme::kExplicitRk3, "rk3"}};
  return names;
}

const EnumNames<InnerSolver>& InnerSolverNames() {
  static const EnumNames<InnerSolver> names = {{InnerSolver::kLuSgs, "lu_sgs"},
                                               {InnerSolver::kNewtonKrylov, "newton_krylov"}};
  return names;
}

const EnumNames<BoundaryKind>& BoundaryKindNames() {
  static const EnumNames<BoundaryKind> names = {
      {BoundaryKind::kFarfield, "farfield"}, {BoundaryKind::kInflow, "inflow"},
      {BoundaryKind::kOutflow, "outflow"},   {BoundaryKind::kWall, "wall"},
      {BoundaryKind::kSlip, "slip"},         {BoundaryKind::kSymmetry, "symmetry"}};
  return names;
}

bool FlowOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error) *error = text;
    return false;
  };
  if (!gas.IsValid(error)) return false;
  const ReferenceOptions& r = reference;
  if (!(r.length_m > 0 && r.velocity_mps > 0 && r.density_kg_m3 > 0 && r.sound_speed_mps > 0))
    return fail("flow.reference: length, velocity, density and sound speed must all be > 0");
  if (!(numerics.venkatakrishnan_k > 0))
    return fail("flow.numerics.venkatakrishnan_k = " + FormatReal(numerics.venkatakrishnan_k) +
                ": must be > 0");
  if (!(time.pseudo_cfl > 0))
    return fail("flow.time.pseudo_cfl = " + FormatReal(time.pseudo_cfl) + ": must be > 0");
  if (time.max_inner < 1)
    return fail("flow.time.max_inner = " + std::to_string(time.max_inner) + ": must be >= 1");
  if (!(time.inner_tolerance > 0 && time.inner_tolerance < 1))
    return fail("flow.time.inner_tolerance = " + FormatReal(time.inner_tolerance) +
                ": must be in (0, 1)");
  if (!(time.cfl > 0)) return fail("flow.time.cfl = " + FormatReal(time.cfl) + ": must be > 0");
  if (time.krylov_dimension < 1)
    return fail("flow.time.krylov_dimension = " + std::to_string(time.krylov_dimension) +
                ": must be >= 1");
  if (!(time.krylov_tolerance > 0 && time.krylov_tolerance < 1))
    return fail("flow.time.krylov_tolerance = " + FormatReal(time.krylov_tolerance) +
                ": must be in (0, 1)");
  if (time.threads < 0)
    return fail("flow.time.threads = " + std::to_string(time.threads) + ": must be >= 0");
  return true;
}

namespace {

using Mat24 = Eigen::Matrix<double, 2, 4>;

std::string PointText(const Vec2& p) {
  return "(" + FormatReal(p.x()) + ", " + FormatReal(p.y()) + ") m";
}

// Sum of term(c) over the cells, taken in blocks of 256 cells: the blocks in parallel, their
// partial sums (in `partial`, at least one per block) added in block order. The result does
// not depend on the thread count, and no thread waits for a serial sum over every cell.
template <class F>
double BlockSum(int cells, int threads, std::vector<double>& partial, F&& term) {
  constexpr int kBlock = 256;
  const int blocks = (cells + kBlock - 1) / kBlock;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int b = 0; b < blocks; ++b) {
    double sum = 0;
    const int end = std::min(cells, (b + 1) * kBlock);
    for (int c = b * kBlock; c < end; ++c) sum += term(c);
    partial[b] = sum;
  }
  double sum = 0;
  for (int b = 0; b < blocks; ++b) sum += partial[b];
  return sum;
}

// Physical flux through a face of unit normal n, per unit length, from a primitive state.
inline State EulerFlux(const State& w, const Vec2& n, double gamma) {
  const double un = w[1] * n.x() + w[2] * n.y();
  const double energy = w[3] / (gamma - 1) + 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2]);
  return {w[0] * un, w[0] * w[1] * un + w[3] * n.x(), w[0] * w[2] * un + w[3] * n.y(),
          (energy + w[3]) * un};
}

// The same from a conservative state (LU-SGS's flux differences).
inline State EulerFluxConservative(const State& u, const Vec2& n, double gamma) {
  const double vx = u[1] / u[0], vy = u[2] / u[0];
  const double p = (gamma - 1) * (u[3] - 0.5 * (u[1] * vx + u[2] * vy));
  const double un = vx * n.x() + vy * n.y();
  return {u[0] * un, u[1] * un + p * n.x(), u[2] * un + p * n.y(), (u[3] + p) * un};
}

// Roe's approximate Riemann solver with Harten's entropy fix on the acoustic waves and, when
// `low_mach`, Rieper's correction: the normal velocity jump in the acoustic waves is scaled by
// z = min(1, max Mach). Without it the pressure dissipation grows like 1/M and the solution at
// M = 0.05 is wrong on any practical mesh.
// On a moving face of normal speed vn the flux is that of the relative motion: the waves travel at
// un - vn and the face sweeps vn U out of the left cell (the ALE form).
inline State RoeFlux(const State& wl, const State& wr, const Vec2& n, double gamma, bool low_mach,
                     double vn = 0.0) {
  const double sl = std::sqrt(wl[0]), sr = std::sqrt(wr[0]);
  const double inv = 1.0 / (sl + sr);
  const double u = (sl * wl[1] + sr * wr[1]) * inv, v = (sl * wl[2] + sr * wr[2]) * inv;
  const double hl = gamma / (gamma - 1) * wl[3] / wl[0] + 0.5 * (wl[1] * wl[1] + wl[2] * wl[2]);
  const double hr = gamma / (gamma - 1) * wr[3] / wr[0] + 0.5 * (wr[1] * wr[1] + wr[2] * wr[2]);
  const double h = (sl * hl + sr * hr) * inv;
  const double q2 = u * u + v * v;
  const double c = std::sqrt(std::max((gamma - 1) * (h - 0.5 * q2), 1e-300));
  const double rho = sl * sr;
  const double un = u * n.x() + v * n.y();

  const double d_rho = wr[0] - wl[0], d_p = wr[3] - wl[3];
  const double dux = wr[1] - wl[1], duy = wr[2] - wl[2];
  double d_un = dux * n.x() + duy * n.y();
  const double dutx = dux - d_un * n.x(), duty = duy - d_un * n.y();
  if (low_mach) {
    const double ml = std::sqrt(wl[1] * wl[1] + wl[2] * wl[2]) / std::sqrt(gamma * wl[3] / wl[0]);
    const double mr = std::sqrt(wr[1] * wr[1] + wr[2] * wr[2]) / std::sqrt(gamma * wr[3] / wr[0]);
    d_un *= std::min(1.0, std::max(ml, mr));
  }
  const double a1 = (d_p - rho * c * d_un) / (2 * c * c);
  const double a2 = d_rho - d_p / (c * c);
  const double a3 = (d_p + rho * c * d_un) / (2 * c * c);
  const double delta = 0.1 * c;
  auto fix = [delta](double lambda) {
    lambda = std::abs(lambda);
    return lambda < delta ? 0.5 * (lambda * lambda + delta * delta) / delta : lambda;
  };
  const double l1 = fix(un - vn - c), l2 = std::abs(un - vn), l3 = fix(un - vn + c);

  State d;
  d[0] = l1 * a1 + l2 * a2 + l3 * a3;
  d[1] = l1 * a1 * (u - c * n.x()) + l2 * (a2 * u + rho * dutx) + l3 * a3 * (u + c * n.x());
  d[2] = l1 * a1 * (v - c * n.y()) + l2 * (a2 * v + rho * duty) + l3 * a3 * (v + c * n.y());
  d[3] = l1 * a1 * (h - c * un) + l2 * (a2 * 0.5 * q2 + rho * (u * dutx + v * duty)) +
         l3 * a3 * (h + c * un);
  State central = EulerFlux(wl, n, gamma) + EulerFlux(wr, n, gamma);
  if (vn != 0.0) central -= vn * (ToConservative(wl, gamma) + ToConservative(wr, gamma));
  return 0.5 * (central - d);
}

// Viscous flux (eqs. 5-7) per unit length from face gradients of u, v, T and face values.
inline State ViscousFlux(const Vec2& gu, const Vec2& gv, const Vec2& gt, double u, double v,
                         double mu, double k, bool heat, const Vec2& n) {
  const double div = gu.x() + gv.y();
  const double txx = mu * (2 * gu.x() - 2.0 / 3.0 * div);
  const double tyy = mu * (2 * gv.y() - 2.0 / 3.0 * div);
  const double txy = mu * (gu.y() + gv.x());
  const double fx = txx * n.x() + txy * n.y(), fy = txy * n.x() + tyy * n.y();
  return {0.0, fx, fy, u * fx + v * fy + (heat ? k * gt.dot(n) : 0.0)};
}

// Gradient of T = p / (rho R) from the primitive gradients.
inline Vec2 TemperatureGradient(const State& w, const Mat24& g, double r) {
  return (g.col(3) / w[0] - w[3] / (w[0] * w[0]) * g.col(0)) / r;
}

// Venkatakrishnan's smooth limiter function for an allowed change d1 and a proposed change d2.
inline double Venkatakrishnan(double d1, double d2, double eps2) {
  const double num = (d1 * d1 + eps2) * d2 + 2 * d2 * d2 * d1;
  const double den = d2 * (d1 * d1 + 2 * d2 * d2 + d1 * d2 + eps2);
  return num / den;
}

}  // namespace

FlowSolver::FlowSolver(const Mesh& mesh, const FlowOptions& options,
                       std::vector<BoundaryCondition> bcs)
    : mesh_(mesh), options_(options) {
  std::string error;
  PANTO_CHECK(options_.IsValid(&error), error);
  // One condition per mesh group, in the mesh's order.
  bc_.resize(mesh.groups().size());
  std::vector<bool> assigned(bc_.size(), false);
  for (BoundaryCondition& bc : bcs) {
    const int g = mesh.FindGroup(bc.group);
    std::string groups;
    for (const auto& grp : mesh.groups()) groups += (groups.empty() ? "" : ", ") + grp.name;
    PANTO_CHECK(g >= 0, "boundary condition for '" + bc.group + "': the mesh (" + mesh.source() +
                            ") has no such boundary group (it has: " + groups + ")");
    PANTO_CHECK(!assigned[g], "boundary group '" + bc.group + "' is given two conditions");
    const bool needs_state = bc.kind == BoundaryKind::kFarfield ||
                             bc.kind == BoundaryKind::kInflow || bc.kind == BoundaryKind::kOutflow;
    PANTO_CHECK(!needs_state || bc.state, "boundary condition " +
                                              NameOf(BoundaryKindNames(), bc.kind) + " on '" +
                                              bc.group + "' needs an outside state");
    PANTO_CHECK(bc.relaxation_per_s >= 0,
                "boundary group '" + bc.group + "': relaxation rate must be >= 0 (0 = imposed)");
    PANTO_CHECK(bc.wall_temperature_k >= 0,
                "boundary group '" + bc.group + "': wall temperature must be >= 0 (0 = adiabatic)");
    assigned[g] = true;
    bc_[g] = std::move(bc);
  }
  for (size_t g = 0; g < bc_.size(); ++g)
    PANTO_CHECK(assigned[g], "boundary group '" + mesh.groups()[g].name + "' of the mesh (" +
                                 mesh.source() + ") has no boundary condition");

#ifdef _OPENMP
  // The cores this process may use (affinity mask, cgroup quota) or OMP_NUM_THREADS, not
  // omp_get_max_threads: Gmsh sets the latter to 1 while it meshes.
  threads_ = ResolveThreads(options_.time.threads);
#else
  threads_ = 1;
#endif

  const int nc = mesh.num_cells(), nf = mesh.num_faces(), nb = nf - mesh.num_interior_faces();
  for (Eigen::Matrix4Xd* m : {&u_, &u_n_, &u_nm1_, &u_stage_, &w_, &residual_, &du_, &limiter_,
                              &stage_rhs_, &u_base_, &residual_base_, &base_flux_x_, &base_flux_y_})
    m->setZero(4, nc);
  flux_.setZero(4, nf);
  boundary_w_.setZero(4, nb);
  incoming_.assign(nb, 0.0);
  grid_flux_.assign(nf, 0.0);
  swept_previous_.assign(nf, 0.0);
  swept_.assign(nf, 0.0);
  area_n_.assign(nc, 0.0);
  area_nm1_.assign(nc, 0.0);
  gradient_.assign(nc, Mat24::Zero());
  temperature_.assign(nc, 0.0);
  temperature_gradient_.assign(nc, Vec2::Zero());
  spectral_.assign(nf, 0.0);
  spectral_sum_.assign(nc, 0.0);
  spectral_boundary_.assign(nc, 0.0);
  force_p_.assign(nb, Vec2::Zero());
  force_v_.assign(nb, Vec2::Zero());
  norm_terms_.assign(nc, 0.0);
  limiter_.setOnes();

  ComputeGeometryTerms();

  // Greedy colouring: no two cells sharing a face have the same colour, so each colour's cells
  // can be swept in parallel with the result of a sequential sweep in colour order.
  std::vector<int> colour(nc, -1);
  int colours = 0;
  for (int c = 0; c < nc; ++c) {
    unsigned used = 0;
    for (int k = 0; k < mesh.cell_face_count(c); ++k) {
      const Face& f = mesh.face(mesh.cell_faces_begin(c)[k]);
      if (f.boundary()) continue;
      const int other = f.left == c ? f.right : f.left;
      if (colour[other] >= 0 && colour[other] < 32) used |= 1u << colour[other];
    }
    int pick = 0;
    while (used & (1u << pick)) ++pick;
    colour[c] = pick;
    colours = std::max(colours, pick + 1);
  }
  colour_start_.assign(colours + 1, 0);
  for (int c = 0; c < nc; ++c) ++colour_start_[colour[c] + 1];
  for (int k = 0; k < colours; ++k) colour_start_[k + 1] += colour_start_[k];
  colour_cells_.resize(nc);
  std::vector<int> fill(colour_start_.begin(), colour_start_.end() - 1);
  for (int c = 0; c < nc; ++c) colour_cells_[fill[colour[c]]++] = c;
  colour_of_ = std::move(colour);

  // Limiter threshold of Venkatakrishnan, eps^2 = (K h / L)^3 scale^2: differences below this
  // fraction of the flow's own scales are left unlimited, so smooth extrema are not clipped.
  const ReferenceOptions& r = options_.reference;
  limiter_scale_sq_ = State(r.density_kg_m3, r.velocity_mps, r.velocity_mps,
                            r.density_kg_m3 * r.velocity_mps * r.velocity_mps)
                          .cwiseAbs2();
}

void FlowSolver::ComputeGeometryTerms() {
  // Least-squares gradient matrices, inverse-distance-squared weights (robust on the stretched
  // cells of boundary layers); boundary faces take part with their face-centre values. The
  // weights d / |d|^2 of each cell's faces and the centroid-to-centroid direction of each face
  // are kept: they change only when the mesh moves, and every residual evaluation uses them.
  const int nc = mesh_.num_cells(), nf = mesh_.num_faces();
  lsq_inverse_.resize(nc);
  lsq_weight_.resize(mesh_.num_cell_face_slots());
  // Every cell writes only its own terms; a cell without a gradient is reported after the loop
  // (the lowest such index, whatever the threads), since nothing may throw out of it.
  int singular = nc;
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(min : singular)
  for (int c = 0; c < nc; ++c) {
    Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
    const int slot0 = mesh_.cell_face_slot(c);
    for (int k = 0; k < mesh_.cell_face_count(c); ++k) {
      const Face& f = mesh_.face(mesh_.cell_faces_begin(c)[k]);
      const Vec2 d = f.boundary()  ? f.from_left
                     : f.left == c ? Vec2(f.from_left - f.from_right)
                                   : Vec2(f.from_right - f.from_left);
      a += d * d.transpose() / d.squaredNorm();
      lsq_weight_[slot0 + k] = d / d.squaredNorm();
    }
    if (!(std::abs(a.determinant()) > 1e-12)) {
      singular = std::min(singular, c);
      continue;
    }
    lsq_inverse_[c] = a.inverse();
  }
  PANTO_CHECK(singular == nc,
              mesh_.source() + ": the cell at " + PointText(mesh_.cell_centroid(singular)) +
                  " has too few neighbours in independent directions for a gradient");
  // Viscous fluxes: the face gradient's correction along the line of centres (from the left
  // centroid to the right one, or to the face centroid at a boundary).
  centre_line_.resize(nf);
  centre_distance_.resize(nf);
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = 0; fi < nf; ++fi) {
    const Face& f = mesh_.face(fi);
    const Vec2 d = f.boundary() ? f.from_left : Vec2(f.from_left - f.from_right);
    centre_distance_[fi] = d.norm();
    centre_line_[fi] = d / centre_distance_[fi];
  }
}

void FlowSolver::Initialize(const StateFunction& primitive, double t0_s) {
  const double gamma = options_.gas.gamma;
  for (int c = 0; c < mesh_.num_cells(); ++c) {
    const State w = primitive(mesh_.cell_centroid(c), t0_s);
    PANTO_CHECK(w[0] > 0 && w[3] > 0, "initial state at " + PointText(mesh_.cell_centroid(c)) +
                                          ": density and pressure must be positive");
    u_.col(c) = ToConservative(w, gamma);
  }
  time_s_ = t0_s;
  steps_taken_ = 0;
  dt_previous_ = 0;
  for (int c = 0; c < mesh_.num_cells(); ++c) area_n_[c] = area_nm1_[c] = mesh_.cell_area(c);
  std::fill(grid_flux_.begin(), grid_flux_.end(), 0.0);
  std::fill(swept_previous_.begin(), swept_previous_.end(), 0.0);
  ComputePrimitives(u_);
  ResetIncomingCharacteristics();
  Evaluate(u_, time_s_, residual_);
  evaluated_current_ = true;
}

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
      flux -= ViscousFlux(gu, gv, gt, 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]), mu, mu * cp_over_pr,
                          true, f.normal);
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
      const State fv = ViscousFlux(gu, gv, gt, wb[1], wb[2], mu, mu * cp_over_pr, heat, f.normal);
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
  auto radius = [&](const State& w, const Vec2& n, double vn, double normal_distance) {
    const double c = std::sqrt(gamma * w[3] / w[0]);
    double r = std::abs(w[1] * n.x() + w[2] * n.y() - vn) + c;
    if (gas.viscous()) {
      const double nu = visc_factor * gas.Viscosity(w[3] / (w[0] * rgas)) / w[0];
      r += 2 * nu / normal_distance;
    }
    return r;
  };
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (int fi = 0; fi < nf; ++fi) {
    const Face& f = mesh_.face(fi);
    if (fi < ni) {
      const State w = 0.5 * (w_.col(f.left) + w_.col(f.right));
      spectral_[fi] = radius(w, f.normal, grid_flux_[fi] / f.length,
                             std::abs((f.from_left - f.from_right).dot(f.normal))) *
                      f.length;
    } else {
      // Half a cell from the centre to the face: the viscous term 2 nu / (2 d) = nu / d.
      spectral_[fi] = radius(w_.col(f.left), f.normal, grid_flux_[fi] / f.length,
                             2 * std::abs(f.from_left.dot(f.normal))) *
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
  if (options_.numerics.second_order && !freeze_limiter_) ComputeLimiters();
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
  moving_ = true;
  const StepReport report = StepDualTime(dt_s);
  if (report.failed) {
    mesh_.MoveNodes(old_nodes_, threads_);  // back to the state before the step
    ComputeGeometryTerms();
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

namespace {

// f(c) for every cell, shared out over the threads.
template <class F>
void ForEachCell(int cells, int threads, F&& f) {
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int c = 0; c < cells; ++c) f(c);
}

}  // namespace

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
    LuSgsSweep(stage_rhs_, zj);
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
  if (!(warm_ && warm_->guess) && steps_taken_ > 0 && options_.time.extrapolate_guess) {
    const double w = dt / dt_previous_;
    u_ = u_n_ + w * (u_n_ - u_nm1_);
    std::string ignored;
    if (!CheckPhysical(u_, &ignored)) {
      u_ = u_n_;
    } else if (!(reference_norm > 0)) {
      // Only a scale: the limiter of u^n, which the last evaluation of the previous step left,
      // serves (and saves computing it again).
      freeze_limiter_ = true;
      UnsteadyResidual(u_n_, t_new, residual_);
      freeze_limiter_ = false;
      reference_norm = UnsteadyNorm(residual_);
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
  return physical;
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
  dt_previous_ = dt;
  time_s_ = t_new;
  ++steps_taken_;
  RelaxIncomingCharacteristics(dt);
  // The last evaluation was at the final state and time: forces and gradients are current, but
  // residual_ holds the unsteady residual, so the next explicit use must re-evaluate.
  evaluated_current_ = false;
}

StepReport FlowSolver::StepDualTime(double dt) {
  StepReport report;
  const double t_new = time_s_ + dt;
  BeginDualTimeStep(dt);
  const double reference_norm = InitialGuess(dt, t_new);
  const bool krylov = options_.time.inner_solver == InnerSolver::kNewtonKrylov;
  const long krylov_before = krylov_iterations_;
  double norm0 = 0, norm = 0;
  int iteration = 0;
  for (;; ++iteration) {
    UnsteadyResidual(u_, t_new, residual_);
    norm = UnsteadyNorm(residual_);
    if (iteration == 0) norm0 = reference_norm > 0 ? reference_norm : norm;
    if (norm <= options_.time.inner_tolerance * norm0 || norm < 1e-14) break;
    if (iteration == options_.time.max_inner) {
      report.converged = false;
      break;
    }
    ComputeSpectralRadii();
    if (krylov) {
      // GMRES need not solve the linear system further than the step's own stop asks: half the
      // remaining way to the inner tolerance is enough (an inexact Newton step's forcing term).
      // A step that starts near its solution, as the coupling's repeated windows do, then
      // costs a few vectors instead of a full Krylov space.
      const double needed = 0.5 * options_.time.inner_tolerance * norm0 / norm;
      NewtonKrylovUpdate(t_new, std::max(options_.time.krylov_tolerance, std::min(0.5, needed)));
    } else {
      stage_rhs_ = -residual_;
      LuSgsSweep(stage_rhs_, du_);
    }
    if (!ApplyInnerUpdate(&report)) {
      u_ = u_n_;
      Evaluate(u_, time_s_, residual_);
      evaluated_current_ = true;
      report.failed = true;
      report.time_s = time_s_;
      report.inner_iterations = iteration + 1;
      return report;
    }
  }
  report.inner_iterations = iteration;
  report.krylov_iterations = static_cast<int>(krylov_iterations_ - krylov_before);
  report.residual_drop = norm0 > 0 ? norm / norm0 : 0.0;
  report.initial_norm = norm0;
  FinishDualTimeStep(dt, t_new);
  report.time_s = time_s_;
  return report;
}

FlowSolver::Checkpoint FlowSolver::Save() const {
  return {u_,      u_n_,          u_nm1_,          time_s_, dt_previous_, steps_taken_,
          moving_, mesh_.nodes(), swept_previous_, area_n_, area_nm1_,    incoming_};
}

void FlowSolver::Restore(const Checkpoint& k) {
  PANTO_CHECK(k.u.cols() == u_.cols() && k.nodes.size() == mesh_.nodes().size(),
              "flow checkpoint: it holds " + std::to_string(k.u.cols()) +
                  " cells, the solver's mesh " + std::to_string(u_.cols()));
  u_ = k.u;
  u_n_ = k.u_n;
  u_nm1_ = k.u_nm1;
  time_s_ = k.time_s;
  dt_previous_ = k.dt_previous;
  steps_taken_ = k.steps_taken;
  moving_ = k.moving;
  swept_previous_ = k.swept_previous;
  area_n_ = k.area_n;
  area_nm1_ = k.area_nm1;
  incoming_ = k.incoming;
  if (mesh_.nodes() != k.nodes) {
    PANTO_CHECK(mesh_.MoveNodes(k.nodes, threads_) < 0,
                "flow checkpoint: its mesh has an inverted cell");
    ComputeGeometryTerms();
  }
  Evaluate(u_, time_s_, residual_);  // primitives, gradients and forces of the restored state
  evaluated_current_ = true;
}

GroupForce FlowSolver::Force(const std::string& group) const {
  const int g = mesh_.FindGroup(group);
  PANTO_CHECK(g >= 0, "force on '" + group + "': the mesh has no such boundary group");
  GroupForce force;
  const BoundaryGroup& grp = mesh_.groups()[g];
  for (int f = grp.first_face; f < grp.end_face; ++f) {
    force.pressure += force_p_[f - mesh_.num_interior_faces()];
    force.viscous += force_v_[f - mesh_.num_interior_faces()];
  }
  return force;
}

State FlowSolver::PrimitiveAt(int cell, const Vec2& point) const {
  PANTO_ASSERT(cell >= 0 && cell < mesh_.num_cells());
  return w_.col(cell) + gradient_[cell].transpose() * (point - mesh_.cell_centroid(cell));
}

double FlowSolver::Vorticity(int cell) const {
  return gradient_[cell](0, 2) - gradient_[cell](1, 1);
}

double MaxFreeStreamDeviation(const FlowSolver& s, const State& u_inf) {
  const double momentum = std::hypot(u_inf[1], u_inf[2]);
  const State scale(u_inf[0], momentum, momentum, u_inf[3]);
  double worst = 0;
  for (int c = 0; c < s.mesh().num_cells(); ++c)
    worst = std::max(
        worst, ((s.conservative().col(c) - u_inf).cwiseQuotient(scale)).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace panto::flow
