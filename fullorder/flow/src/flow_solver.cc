// The flow solver: options, set-up, the mesh's geometry terms, checkpoints and outputs.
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
#include "panto/flow/block_sparse_lu.h"

namespace panto::flow {
using namespace kernels;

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

const EnumNames<Preconditioner>& PreconditionerNames() {
  static const EnumNames<Preconditioner> names = {{Preconditioner::kLuSgs, "lu_sgs"},
                                                  {Preconditioner::kSparseLu, "sparse_lu"}};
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
  if (numerics.freeze_limiter_after < 0)
    return fail("flow.numerics.freeze_limiter_after = " +
                std::to_string(numerics.freeze_limiter_after) + ": must be >= 0");
  if (!(time.pseudo_cfl > 0))
    return fail("flow.time.pseudo_cfl = " + FormatReal(time.pseudo_cfl) + ": must be > 0");
  if (time.max_inner < 1)
    return fail("flow.time.max_inner = " + std::to_string(time.max_inner) + ": must be >= 1");
  if (!(time.inner_tolerance > 0 && time.inner_tolerance < 1))
    return fail("flow.time.inner_tolerance = " + FormatReal(time.inner_tolerance) +
                ": must be in (0, 1)");
  if (!(time.cfl > 0)) return fail("flow.time.cfl = " + FormatReal(time.cfl) + ": must be > 0");
  if (time.factorise_every < 1)
    return fail("flow.time.factorise_every = " + std::to_string(time.factorise_every) +
                ": must be >= 1");
  if (!(time.jump_growth == 0 || time.jump_growth > 1))
    return fail("flow.time.jump_growth = " + FormatReal(time.jump_growth) +
                ": must be 0 (never take an update back) or > 1");
  if (time.krylov_dimension < 1)
    return fail("flow.time.krylov_dimension = " + std::to_string(time.krylov_dimension) +
                ": must be >= 1");
  if (!(time.krylov_tolerance > 0 && time.krylov_tolerance < 1))
    return fail("flow.time.krylov_tolerance = " + FormatReal(time.krylov_tolerance) +
                ": must be in (0, 1)");
  if (time.threads < 0)
    return fail("flow.time.threads = " + std::to_string(time.threads) + ": must be >= 0");
  if (!turbulence.IsValid(error)) return false;
  if (turbulence.active()) {
    const std::string model = NameOf(TurbulenceModelNames(), turbulence.model);
    if (!gas.viscous())
      return fail("flow.turbulence.model = " + model +
                  " needs a viscous gas (flow.gas.viscosity_pa_s > 0)");
    if (time.scheme != TimeScheme::kDualTimeBdf2)
      return fail("flow.turbulence.model = " + model +
                  " needs flow.time.scheme bdf2_dual_time (rk3 is laminar only)");
  }
  return true;
}

FlowSolver::~FlowSolver() = default;
FlowSolver::FlowSolver(FlowSolver&&) noexcept = default;
FlowSolver& FlowSolver::operator=(FlowSolver&&) noexcept = default;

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

  if (options_.turbulence.active()) {
    std::vector<int> walls;
    for (size_t g = 0; g < bc_.size(); ++g)
      if (bc_[g].kind == BoundaryKind::kWall) walls.push_back(static_cast<int>(g));
    // Without a wall the distance is infinite: no destruction, and S~ is the vorticity (a
    // free shear flow, or a uniform stream that must stay uniform).
    if (!walls.empty()) {
      wall_distance_ = std::make_unique<WallDistance>(mesh_, walls);
      wall_distance_->Update(mesh_, threads_);
    }
    for (Eigen::VectorXd* v : {&nt_, &nt_n_, &nt_nm1_, &nt_residual_, &nt_du_, &nt_diagonal_})
      v->setZero(nc);
    nt_off_diagonal_.assign(mesh.num_cell_face_slots(), 0.0);
    nt_boundary_.assign(nb, 0.0);
    nt_flux_.assign(nf, 0.0);
    nt_face_coupling_.assign(nf, 0.0);
    nt_gradient_.assign(nc, Vec2::Zero());
    mu_t_.assign(nc, 0.0);
    nt_nu_.assign(nc, 0.0);
    wall_function_ = options_.turbulence.wall_treatment == WallTreatment::kWallFunction;
    if (wall_function_) {
      wall_u_tau_.assign(nb, 0.0);
      wall_mu_t_.assign(nb, 0.0);
      for (int b = 0; b < nb; ++b)
        if (bc_[mesh_.face(mesh_.num_interior_faces() + b).group].kind == BoundaryKind::kWall)
          wall_faces_.push_back(mesh_.num_interior_faces() + b);
      nt_wall_sum_.assign(nc, 0.0);
      nt_wall_count_.assign(nc, 0);
    }
    // nu~ of the reference state: its residual's scale.
    const double t_ref = r.pressure_pa / (r.density_kg_m3 * options_.gas.gas_constant_j_per_kg_k);
    nt_scale_ =
        options_.turbulence.freestream_ratio * options_.gas.Viscosity(t_ref) / r.density_kg_m3;
  }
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
  if (options_.turbulence.active()) InitializeTurbulence();
  Evaluate(u_, time_s_, residual_);
  evaluated_current_ = true;
}

FlowSolver::Checkpoint FlowSolver::Save() const {
  return {u_,           u_n_,      u_nm1_,        time_s_,         dt_previous_,
          steps_taken_, moving_,   mesh_.nodes(), swept_previous_, area_n_,
          area_nm1_,    incoming_, nt_,           nt_n_,           nt_nm1_};
}

void FlowSolver::Restore(const Checkpoint& k) {
  factorised_ = false;  // a restored run factorises at once, as a fresh one would
  PANTO_CHECK(k.u.cols() == u_.cols() && k.nodes.size() == mesh_.nodes().size(),
              "flow checkpoint: it holds " + std::to_string(k.u.cols()) +
                  " cells, the solver's mesh " + std::to_string(u_.cols()));
  PANTO_CHECK(k.nu_tilde.size() == nt_.size(),
              options_.turbulence.active()
                  ? "flow checkpoint: it holds no nu~ (a laminar flow's), the solver is turbulent"
                  : "flow checkpoint: it holds nu~ (a turbulent flow's), the solver is laminar");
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
  nt_ = k.nu_tilde;
  nt_n_ = k.nu_tilde_n;
  nt_nm1_ = k.nu_tilde_nm1;
  if (mesh_.nodes() != k.nodes) {
    PANTO_CHECK(mesh_.MoveNodes(k.nodes, threads_) < 0,
                "flow checkpoint: its mesh has an inverted cell");
    ComputeGeometryTerms();
    if (wall_distance_) wall_distance_->Update(mesh_, threads_);
  }
  if (options_.turbulence.active()) ComputeEddyViscosity();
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

std::vector<FlowSolver::FaceLoad> FlowSolver::FaceLoads(const std::string& group) const {
  const int g = mesh_.FindGroup(group);
  PANTO_CHECK(g >= 0, "face loads on '" + group + "': the mesh has no such boundary group");
  const BoundaryGroup& grp = mesh_.groups()[g];
  std::vector<FaceLoad> loads;
  loads.reserve(grp.end_face - grp.first_face);
  for (int f = grp.first_face; f < grp.end_face; ++f) {
    const Face& face = mesh_.face(f);
    const int b = f - mesh_.num_interior_faces();
    loads.push_back({face.centroid, face.normal, face.length, force_p_[b], force_v_[b], face.left});
  }
  return loads;
}

State FlowSolver::PrimitiveAt(int cell, const Vec2& point) const {
  PANTO_ASSERT(cell >= 0 && cell < mesh_.num_cells());
  return w_.col(cell) + gradient_[cell].transpose() * (point - mesh_.cell_centroid(cell));
}

const std::vector<double>& FlowSolver::wall_distance() const {
  static const std::vector<double> none;
  return wall_distance_ ? wall_distance_->distance() : none;
}

void FlowSolver::SetNuTilde(const Eigen::VectorXd& nu_tilde) {
  PANTO_CHECK(options_.turbulence.active(), "SetNuTilde: the flow is laminar");
  PANTO_CHECK(nu_tilde.size() == nt_.size(), "SetNuTilde: " + std::to_string(nu_tilde.size()) +
                                                 " values for " + std::to_string(nt_.size()) +
                                                 " cells");
  nt_ = nu_tilde;
  ComputeEddyViscosity();
  Evaluate(u_, time_s_, residual_);
  evaluated_current_ = true;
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
