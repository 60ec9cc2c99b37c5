// The 2D compressible Navier-Stokes solver (eqs. 3-9): cell-centred finite volumes on a Mesh.
//
// Space: Roe's flux with Rieper's low-Mach correction (the acoustic waves' velocity jump scaled
// by the local Mach number, which keeps the pressure field right as M -> 0), linear
// reconstruction of the primitive variables from least-squares gradients with an optional
// Venkatakrishnan or Barth-Jespersen limiter, viscous and heat fluxes from face gradients with
// the usual correction along the line of cell centres.
// Time: BDF2 in physical time with dual-time inner iterations (local pseudo-time steps, one
// matrix-free LU-SGS sweep per inner iteration, or Newton-Krylov; for stretched wall cells the
// first-order operator assembled and factorised instead of swept), or explicit SSP
// Runge-Kutta 3 for verification.
// Parallel: OpenMP over cells and faces. Every loop writes only its own cell or face, sums are
// taken in a fixed order, and LU-SGS sweeps colour by colour, so results do not depend on the
// thread count or on scheduling.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "panto/core/keys.h"
#include "panto/flow/gas.h"
#include "panto/flow/mesh.h"
#include "panto/flow/spalart_allmaras.h"
#include "panto/flow/wall_distance.h"

namespace panto::flow {

class BlockSparseLu;  // panto/flow/block_sparse_lu.h

enum class LimiterKind { kNone, kVenkatakrishnan, kBarthJespersen };
const EnumNames<LimiterKind>& LimiterNames();
enum class TimeScheme { kDualTimeBdf2, kExplicitRk3 };
const EnumNames<TimeScheme>& TimeSchemeNames();
// The inner solver of dual time: one LU-SGS sweep per iteration, or a Newton step whose linear
// system is solved by flexible GMRES preconditioned with LU-SGS.
enum class InnerSolver { kLuSgs, kNewtonKrylov };
const EnumNames<InnerSolver>& InnerSolverNames();
// How an inner update (and each GMRES vector) inverts the first-order implicit operator: one
// matrix-free LU-SGS sweep, or the operator assembled and factorised exactly (Eigen's
// SparseLU), which wall layers of cells a thousand times longer than high need.
enum class Preconditioner { kLuSgs, kSparseLu };
const EnumNames<Preconditioner>& PreconditionerNames();
enum class BoundaryKind { kFarfield, kInflow, kOutflow, kWall, kSlip, kSymmetry };
const EnumNames<BoundaryKind>& BoundaryKindNames();

// Scales of the flow: force coefficients, the limiter's smoothness threshold and the norm of
// the inner residual are made dimensionless with them.
struct ReferenceOptions {
  double length_m = 1.0;          // > 0 (the cylinder's diameter, a strip's height)
  double velocity_mps = 1.0;      // > 0
  double density_kg_m3 = 1.2;     // > 0
  double sound_speed_mps = 340.;  // > 0
  double pressure_pa = 101325.0;  // forces are integrals of p - pressure_pa
};

struct NumericsOptions {
  bool second_order = true;  // linear reconstruction; false = first order
  LimiterKind limiter = LimiterKind::kVenkatakrishnan;
  double venkatakrishnan_k = 5.0;  // > 0; larger limits less in smooth regions
  // Dual time: after this many inner iterations of a step its limiter is kept for the rest of
  // the step, so that the step solves a differentiable residual (0: recomputed every time).
  int freeze_limiter_after = 0;
  bool low_mach_fix = true;  // Rieper's correction of Roe's dissipation
};

struct TimeOptions {
  TimeScheme scheme = TimeScheme::kDualTimeBdf2;
  double pseudo_cfl = 20.0;        // CFL number of the local pseudo-time steps, > 0
  int max_inner = 40;              // inner iterations per physical step, >= 1
  double inner_tolerance = 1e-3;   // drop of the unsteady residual that ends a step, in (0, 1)
  bool extrapolate_guess = false;  // start inner iterations from U^n + (U^n - U^n-1) dt/dt_old
  InnerSolver inner_solver = InnerSolver::kLuSgs;
  Preconditioner preconditioner = Preconditioner::kLuSgs;
  int krylov_dimension = 10;  // Newton-Krylov: GMRES vectors per Newton step, >= 1
  // sparse_lu: inner iterations a factorisation serves, counted across steps, >= 1. Also made
  // afresh when BDF2's time term changes, after a restored checkpoint and after a failed step.
  int factorise_every = 1;
  // Dual time: a start (extrapolated or warm) with more than this times the previous state's
  // unsteady residual is replaced by the previous state, and a step's last inner update that
  // multiplies the residual by more than this is taken back along its direction
  // (FlowSolver::BacktrackInnerUpdate); 0: never.
  double jump_growth = 10.0;
  double krylov_tolerance = 0.1;  // Newton-Krylov: linear residual drop per Newton step (or
                                  // less, when half of it reaches the inner tolerance)
  double cfl = 0.8;               // explicit Runge-Kutta: limit on the acoustic CFL number
  int threads = 0;                // OpenMP threads, 0 = ResolveThreads (panto/core/threads.h)
};

struct FlowOptions {
  GasOptions gas;
  ReferenceOptions reference;
  NumericsOptions numerics;
  TimeOptions time;
  TurbulenceOptions turbulence;
  bool IsValid(std::string* error) const;
};

// A state as a function of position and time: primitive (rho, u, v, p).
using StateFunction = std::function<State(const Vec2& x, double t_s)>;

struct BoundaryCondition {
  std::string group;
  BoundaryKind kind = BoundaryKind::kWall;
  // Far field: the outside state (Riemann invariants decide what enters). Inflow: the velocity
  // and the temperature (p/(rho R) of the state) or the density imposed. Outflow: the pressure
  // imposed.
  StateFunction state;
  // Inflow: impose the state's density instead of its temperature, and with it the mass flux.
  bool inflow_imposes_density = false;
  // Wall: velocity of the wall (zero if unset). Its normal part must be zero on a fixed mesh.
  std::function<Vec2(double t_s)> wall_velocity;
  double wall_temperature_k = 0;  // wall: > 0 isothermal at this temperature, 0 adiabatic
  // Inflow and outflow: 0 imposes the velocity (inflow) or pressure (outflow) exactly, which
  // reflects every acoustic wave back into the domain. K > 0 (1/s) makes the boundary
  // non-reflecting: the incoming acoustic characteristic p - rho c u_n is held through each
  // step and relaxed towards the imposed value at the rate K after it (Rudy and Strikwerda;
  // Poinsot and Lele's K = sigma c / L with sigma ~ 0.25), so waves much faster than 1/K leave
  // while the mean velocity or pressure follows the imposed one.
  double relaxation_per_s = 0;
};

// Force per unit span (N/m) on a boundary group, exerted by the fluid.
struct GroupForce {
  Vec2 pressure{0, 0};  // from (p - p_ref) over the faces
  Vec2 viscous{0, 0};
  Vec2 total() const { return pressure + viscous; }
};

struct StepReport {
  double time_s = 0;          // time reached
  int inner_iterations = 0;   // dual time (Newton steps for newton_krylov); 0 for explicit steps
  int krylov_iterations = 0;  // newton_krylov: GMRES vectors (residual evaluations) in the step
  double residual_drop = 0;   // final / first inner residual norm
  double initial_norm = 0;    // dual time: the norm the inner tolerance was measured against
  bool converged = true;      // false: the inner iterations hit max_inner
  int halved_updates = 0;     // dual time: inner updates halved to keep the state physical
  // Dual time: the start and the last inner update, each counted if it was taken back for
  // multiplying the unsteady residual by more than TimeOptions::jump_growth (0, 1 or 2).
  int jumps_taken_back = 0;
  double turbulence_drop = 0;  // Spalart-Allmaras: final / first residual norm of nu~'s equation
  bool failed = false;         // non-physical state (negative density or pressure)
  std::string message;         // what failed, where
};

class FlowSolver {
 public:
  // The solver keeps its own copy of `mesh` (which moves with Step(dt, nodes)). Throws
  // panto::Error if the options are invalid, a group of the mesh has no boundary condition, a
  // condition names a group the mesh lacks, or a condition that needs a state has none.
  FlowSolver(const Mesh& mesh, const FlowOptions& options, std::vector<BoundaryCondition> bcs);
  ~FlowSolver();
  FlowSolver(FlowSolver&&) noexcept;
  FlowSolver& operator=(FlowSolver&&) noexcept;

  // Sets the state from primitive values at the cell centroids, at time t0.
  void Initialize(const StateFunction& primitive, double t0_s = 0.0);

  // Advances one physical step of dt_s. On failure the state is left as it was before the step.
  StepReport Step(double dt_s);
  // Advances one step of dt_s while the mesh's nodes move linearly from where they are to
  // `nodes_at_end` (same order as mesh().nodes()): the arbitrary Lagrangian-Eulerian form, with
  // face fluxes from swept areas so that a uniform flow stays uniform to round-off on any
  // motion (the geometric conservation law). Dual time only. Throws panto::Error if the motion
  // would invert a cell. On a failed step the mesh and state are left as they were.
  StepReport Step(double dt_s, const std::vector<Vec2>& nodes_at_end);
  // The same step again with a better start (the coupling's later iterations of a window):
  // the inner iterations start from `guess` and stop when the unsteady residual is below the
  // inner tolerance times `reference_norm` (the first attempt's StepReport::initial_norm), so
  // that a repeated step with nearly the same motion costs a residual evaluation or two.
  struct WarmStart {
    const Eigen::Matrix4Xd* guess = nullptr;
    double reference_norm = 0;
  };
  StepReport Step(double dt_s, const std::vector<Vec2>& nodes_at_end, const WarmStart& warm);
  // Largest explicit step for the acoustic CFL number `cfl` (viscous limit included).
  double StableTimeStep(double cfl);

  // Everything a step depends on: a checkpoint taken after a step restores the solver to
  // exactly that point (the coupling driver's repeated windows, restarts).
  struct Checkpoint {
    Eigen::Matrix4Xd u, u_n, u_nm1;
    double time_s = 0, dt_previous = 0;
    int steps_taken = 0;
    bool moving = false;
    std::vector<Vec2> nodes;
    std::vector<double> swept_previous, area_n, area_nm1, incoming;
    Eigen::VectorXd nu_tilde, nu_tilde_n, nu_tilde_nm1;  // empty for a laminar flow
  };
  Checkpoint Save() const;
  // Throws panto::Error if `checkpoint` belongs to a mesh of another size.
  void Restore(const Checkpoint& checkpoint);

  double time() const { return time_s_; }
  const Mesh& mesh() const { return mesh_; }
  const FlowOptions& options() const { return options_; }

  // Spatial residual R(U) at the current state and time (sum of outward fluxes per cell, not
  // divided by the area), and with it the forces and gradients; used by benchmarks and tests.
  const Eigen::Matrix4Xd& EvaluateResidual();

  // Force on a boundary group at the state of the last evaluation (every Step ends with one).
  GroupForce Force(const std::string& group) const;
  // The same face by face: what a wall's skin friction and y+ are read from.
  struct FaceLoad {
    Vec2 centroid{0, 0};                 // m
    Vec2 normal{0, 0};                   // unit, out of the fluid
    double length = 0;                   // m
    Vec2 pressure{0, 0}, viscous{0, 0};  // N/m, by the fluid on the face
    int cell = -1;                       // the cell beside it
  };
  std::vector<FaceLoad> FaceLoads(const std::string& group) const;
  // Primitive state at a point of `cell` (Mesh::FindCell): linear reconstruction, unlimited.
  State PrimitiveAt(int cell, const Vec2& point) const;

  const Eigen::Matrix4Xd& conservative() const { return u_; }
  // Primitive variables per cell, from the last evaluation.
  const Eigen::Matrix4Xd& primitive() const { return w_; }
  // Vorticity per cell (1/s), from the last evaluation's gradients.
  double Vorticity(int cell) const;
  int num_colours() const { return static_cast<int>(colour_start_.size()) - 1; }
  // Turbulence (flow.turbulence): nu~ (m^2/s) and the eddy viscosity (Pa s) per cell, and each
  // cell's distance to the nearest wall (m). Empty for a laminar flow; the distance is empty
  // (infinite) for a mesh without a wall.
  const Eigen::VectorXd& nu_tilde() const { return nt_; }
  const std::vector<double>& eddy_viscosity() const { return mu_t_; }
  const std::vector<double>& wall_distance() const;
  // Replaces nu~ (a start that drives it negative, in tests). Throws panto::Error for a laminar
  // solver or a vector of the wrong size.
  void SetNuTilde(const Eigen::VectorXd& nu_tilde);
  // Residual evaluations since the solver was made (every Krylov vector is one): the measure of
  // a step's cost that the machine's load does not blur.
  long residual_evaluations() const { return evaluations_; }
  // sparse_lu: factorisations of the mean flow's operator so far.
  long factorisations() const { return factorisations_; }
  int threads() const { return threads_; }

 private:
  // Geometry-only terms of the residual: least-squares matrices and weights, centre lines.
  void ComputeGeometryTerms();
  // F(u) = R(u) + the BDF2 time derivative times the area, at t (weights in bdf2_).
  void UnsteadyResidual(const Eigen::Matrix4Xd& u, double t, Eigen::Matrix4Xd& r);
  void LuSgsSweep(const Eigen::Matrix4Xd& rhs, Eigen::Matrix4Xd& du);
  // The first-order implicit operator that LU-SGS inverts approximately, assembled from the
  // current spectral radii and state and factorised (flow_direct.cc); false if singular.
  bool FactorizeImplicitOperator();
  // With sparse_lu, factorises the operator when its factorisation is due (factorise_every);
  // false if it is singular.
  bool RefreshImplicitOperator();
  Eigen::Matrix4d BoundaryJacobian(int face) const;  // of the flux through a boundary face
  // du = M^-1 rhs: LU-SGS's sweep, or the factorised operator's exact solve.
  void InvertImplicitOperator(const Eigen::Matrix4Xd& rhs, Eigen::Matrix4Xd& du);
  // nu~'s implicit system (its sweep's coefficients) assembled, factorised and solved for
  // nt_du_; false if singular.
  bool SolveTurbulenceDirect();
  // Sets du_ from residual_ = F(u_); GMRES stops at a drop of linear_tolerance.
  void NewtonKrylovUpdate(double t_new, double linear_tolerance);
  // GMRES's Givens rotations on Hessenberg column j; true when the least-squares residual is
  // at most `residual_target` (or the column is singular): the Krylov space is then complete.
  bool GivensRotateColumn(int j, double residual_target);
  // du_ += Z y for the first j Krylov vectors (H y = g), and u_ back to the step's base state.
  void KrylovCorrection(int j);
  void ComputePrimitives(const Eigen::Matrix4Xd& u);
  // Sets the incoming characteristic of relaxed boundaries from the current state, or relaxes
  // it over a completed step of dt (false if no boundary is relaxed).
  void ResetIncomingCharacteristics();
  bool RelaxIncomingCharacteristics(double dt);
  void ComputeBoundaryStates(double t);
  void ComputeGradients();
  void ComputeLimiters();
  void ComputeFluxes();
  void GatherResidual(Eigen::Matrix4Xd& r) const;
  void ComputeSpectralRadii();
  void Evaluate(const Eigen::Matrix4Xd& u, double t, Eigen::Matrix4Xd& r);
  StepReport StepDualTime(double dt);
  // The pieces of a dual-time step: the BDF2 weights and grid fluxes, the inner iterations'
  // start (returns the reference norm of the inner tolerance, 0 = the first residual's), one
  // inner update with its halvings (false: no physical state found), the step's bookkeeping.
  void BeginDualTimeStep(double dt);
  double InitialGuess(double dt, double t_new);
  bool ApplyInnerUpdate(StepReport* report);
  // An inner update that multiplied the unsteady residual by more than jump_growth, taken back
  // to the part of it (1/2, 1/4, ... 1/64, or none) with the least residual; residual_ and the
  // eddy viscosity are left at the kept state. Returns the kept state's norm.
  double BacktrackInnerUpdate(double t_new, double norm_before);
  // The unsteady residual of u_ at t_new into residual_ (the eddy viscosity first, with SA),
  // and its norm.
  double EvaluateUnsteadyNorm(double t_new);
  double update_fraction_ = 1.0;  // the part of du_ the last ApplyInnerUpdate kept
  void FinishDualTimeStep(double dt, double t_new);
  // A step that found no physical state: the state back to t^n, `report` marked failed.
  StepReport FailStep(int iteration, StepReport report);
  const WarmStart* warm_ = nullptr;  // during Step(dt, nodes, warm) only
  StepReport StepRk3(double dt);
  // Spalart-Allmaras, segregated (flow_turbulence.cc): nu~ is advanced by one symmetric
  // Gauss-Seidel sweep in each inner iteration, from the mean flow's last evaluation, and the
  // eddy viscosity, set from (u_, nu~) at the start of each inner iteration, is held through
  // the iteration's evaluations (the Krylov vectors' included).
  void InitializeTurbulence();
  void ComputeEddyViscosity();  // mu_t_ from u_ and nt_
  // nu~'s unsteady residual at the last evaluation's state and time, with the implicit
  // coefficients of its sweep; returns its norm (scaled like UnsteadyNorm's).
  double TurbulenceResidual();
  // One sweep (or, with the sparse_lu preconditioner, the exact solve of the sweep's system)
  // and the update of nu~ (clipped at 0 for SA); false, with `message` naming the cell, if
  // nu~ is no longer finite or its operator is singular.
  bool TurbulenceUpdate(std::string* message);
  void TurbulenceSweep();                            // nt_du_ by one symmetric sweep
  bool ApplyTurbulenceUpdate(std::string* message);  // nu~ += nt_du_, clipped, checked
  double UnsteadyNorm(const Eigen::Matrix4Xd& r) const;
  bool CheckPhysical(const Eigen::Matrix4Xd& u, std::string* message) const;

  Mesh mesh_;
  FlowOptions options_;
  std::vector<BoundaryCondition> bc_;  // one per mesh group, in the mesh's group order
  int threads_ = 1;
  double time_s_ = 0;
  int steps_taken_ = 0;
  double dt_previous_ = 0;

  struct Bdf2Weights {
    double a0 = 1, a1 = -1, a2 = 0, dt = 1;
  } bdf2_;
  long krylov_iterations_ = 0;
  long evaluations_ = 0;
  bool freeze_limiter_ = false;       // Evaluate keeps limiter_ (Krylov difference quotients)
  bool step_limiter_frozen_ = false;  // ... and for the rest of this step (freeze_limiter_after)
  std::vector<Eigen::Matrix4Xd> krylov_v_, krylov_z_;
  Eigen::Matrix4Xd krylov_weight_, stage_rhs_, u_base_, residual_base_;
  Eigen::MatrixXd h_;                           // GMRES's Hessenberg matrix, rotated to triangular
  Eigen::VectorXd g_, cs_, sn_, y_;             // its right-hand side, rotations and solution
  Eigen::Matrix4Xd base_flux_x_, base_flux_y_;  // per cell: Euler flux of u_ along x and y

  // Workspace, allocated once.
  Eigen::Matrix4Xd u_, u_n_, u_nm1_, u_stage_, w_, residual_, flux_, du_;
  Eigen::Matrix4Xd boundary_w_;   // boundary state per boundary face
  std::vector<double> incoming_;  // per boundary face: p - rho c u_n held by relaxed boundaries
  // Moving mesh: per face the grid flux (swept area rate along the normal, m^2/s) and the
  // swept areas of this and the last step (m^2); per cell the areas at t^n and t^n-1.
  bool moving_ = false;
  std::vector<double> grid_flux_, swept_, swept_previous_, area_n_, area_nm1_;
  std::vector<Vec2> old_nodes_;
  std::vector<Eigen::Matrix<double, 2, 4>> gradient_;  // column k: gradient of primitive k
  Eigen::Matrix4Xd limiter_;
  std::vector<Eigen::Matrix2d> lsq_inverse_;
  std::vector<Vec2> lsq_weight_;         // per cell-face slot (Mesh::cell_face_slot): d / |d|^2
  std::vector<Vec2> centre_line_;        // per face: unit vector along the line of centres
  std::vector<double> centre_distance_;  // per face: length of that line
  std::vector<double> temperature_;      // per cell, from the last evaluation (viscous only)
  std::vector<Vec2> temperature_gradient_;
  std::vector<double> spectral_;            // per face: (|u.n| + c + viscous) * length, m^2/s
  std::vector<double> spectral_sum_;        // per cell: sum over its faces
  std::vector<double> spectral_boundary_;   // per cell: sum over its boundary faces
  std::vector<Vec2> force_p_, force_v_;     // per boundary face
  mutable std::vector<double> norm_terms_;  // partial sums of blocks of cells (BlockSum)
  std::vector<int> colour_cells_, colour_start_, colour_of_;
  // preconditioner: sparse_lu, made at the first use: the mean flow's and nu~'s operators.
  std::unique_ptr<BlockSparseLu> mean_lu_, nt_lu_;
  // The mean flow's factorisation's age (flow.time.factorise_every): whether it holds one,
  // BDF2's a0/dt it was made with, the inner iterations it has served, and the count made.
  bool factorised_ = false;
  double factorised_time_term_ = 0;
  int factorisation_uses_ = 0;
  long factorisations_ = 0;
  bool evaluated_current_ = false;  // residual_ is R(u_) at time_s_
  State limiter_scale_sq_;

  // Turbulence, empty for a laminar flow.
  std::unique_ptr<WallDistance> wall_distance_;
  Eigen::VectorXd nt_, nt_n_, nt_nm1_;  // nu~ per cell (m^2/s): now, at t^n and t^n-1
  Eigen::VectorXd nt_residual_, nt_du_, nt_diagonal_;
  std::vector<double> nt_off_diagonal_;   // per cell-face slot: d R_c / d nu~ of the neighbour
  std::vector<double> nt_boundary_;       // nu~ per boundary face
  std::vector<double> nt_flux_;           // per face: nu~'s flux out of the left cell
  std::vector<double> nt_face_coupling_;  // per face: diffusion's d flux / d (nu~ jump)
  std::vector<Vec2> nt_gradient_;         // per cell
  std::vector<double> mu_t_;              // eddy viscosity per cell (Pa s)
  std::vector<double> nt_nu_;  // kinematic viscosity per cell (m^2/s), set with the eddy viscosity
  double nt_scale_ = 1;        // nu~ of the reference state (its residual's scale)
  double nt_reference_norm_ = 0;  // an extrapolated step's: nu~'s residual at the last state
  // flow.turbulence.wall_treatment: wall_function. Per boundary face, from the last evaluation:
  // Spalding's friction velocity and the eddy viscosity that gives its stress (walls only);
  // the wall faces; per cell, nu~'s first-cell value summed over its wall faces and their count.
  bool wall_function_ = false;
  std::vector<double> wall_u_tau_, wall_mu_t_;
  std::vector<int> wall_faces_;
  std::vector<double> nt_wall_sum_;
  std::vector<int> nt_wall_count_;
};

// The largest deviation of the solver's conservative state from `u_inf` (conservative), each
// variable relative to its free-stream scale (density, momentum magnitude, energy): the
// free-stream preservation measure.
double MaxFreeStreamDeviation(const FlowSolver& solver, const State& u_inf);

}  // namespace panto::flow
