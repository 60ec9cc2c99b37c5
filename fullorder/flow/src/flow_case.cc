#include "panto/flow/flow_case.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "panto/core/case_file.h"
#include "panto/core/error.h"

namespace panto::flow {

const EnumNames<InflowProfile>& InflowProfileNames() {
  static const EnumNames<InflowProfile> names = {{InflowProfile::kUniform, "uniform"},
                                                 {InflowProfile::kParabolic, "parabolic"}};
  return names;
}

const EnumNames<InflowImposes>& InflowImposesNames() {
  static const EnumNames<InflowImposes> names = {{InflowImposes::kTemperature, "temperature"},
                                                 {InflowImposes::kDensity, "density"}};
  return names;
}

const EnumNames<InflowSource>& InflowSourceNames() {
  static const EnumNames<InflowSource> names = {{InflowSource::kFreestream, "freestream"},
                                                {InflowSource::kTunnel, "tunnel"}};
  return names;
}

void BindKeys(KeySchema& schema, FlowCaseOptions* o) {
  schema.Section("flow",
                 "A 2D flow case run alone by `panto flow`: mesh, gas, free stream, boundary "
                 "conditions, numerics, time stepping and outputs.");
  BindKeys(schema, &o->mesh, "flow.mesh.");
  BindKeys(schema, &o->mesh.panhead.geometry);
  BindKeys(schema, &o->flow.gas, "flow.gas.");
  FreestreamOptions* f = &o->freestream;
  schema.Real("flow.freestream.velocity_mps", &f->velocity_mps, "m/s", Range::NonNegative(),
              "free-stream speed (parabolic inflow: its mean over the inflow)");
  schema.Real("flow.freestream.angle_deg", &f->angle_deg, "deg", Range::Closed(-180, 180),
              "free-stream direction from +x towards +y");
  schema.Real("flow.freestream.pressure_pa", &f->pressure_pa, "Pa", Range::Positive(),
              "free-stream pressure");
  schema.Real("flow.freestream.temperature_k", &f->temperature_k, "K", Range::Positive(),
              "free-stream temperature");
  BoundaryOptions* b = &o->boundary;
  schema.StringList("flow.boundary.farfield", &b->farfield,
                    "groups with the characteristic far-field condition (Riemann invariants)");
  schema.StringList(
      "flow.boundary.inflow", &b->inflow,
      "groups where the velocity is imposed with temperature or density (subsonic inflow)");
  schema.StringList("flow.boundary.outflow", &b->outflow,
                    "groups where the free-stream pressure is imposed (subsonic outflow)");
  schema.StringList("flow.boundary.wall", &b->wall, "no-slip walls");
  schema.StringList("flow.boundary.slip", &b->slip, "inviscid (slip) walls");
  schema.StringList("flow.boundary.symmetry", &b->symmetry, "symmetry lines");
  schema.StringList("flow.boundary.periodic", &b->periodic,
                    "pairs of groups glued periodically: [a, b, c, d] glues a-b and c-d");
  schema.Choice("flow.boundary.inflow_profile", &b->inflow_profile, InflowProfileNames(),
                "inflow velocity across the inflow groups: uniform, or parabolic with the "
                "free-stream speed as its mean");
  schema.Choice("flow.boundary.inflow_imposes", &b->inflow_imposes, InflowImposesNames(),
                "what inflows impose besides the velocity: the free-stream temperature, or its "
                "density (and so the mass flux, as an incompressible benchmark does)");
  schema.Real("flow.boundary.wall_temperature_k", &b->wall_temperature_k, "K", Range::NonNegative(),
              "0: adiabatic walls; > 0: isothermal walls at this value");
  schema.Real("flow.boundary.relaxation_per_s", &b->relaxation_per_s, "1/s", Range::NonNegative(),
              "inflow and outflow: 0 imposes velocity or pressure exactly (acoustic waves "
              "reflect); K > 0 lets them leave and relaxes to the imposed value at rate K "
              "(about 0.25 c / L)");
  InflowOptions* in = &o->inflow;
  schema.Choice("flow.inflow.source", &in->source, InflowSourceNames(),
                "outside state of inflow, outflow and far field: the free stream, or the 1D "
                "train-tunnel flow of flow.inflow.tunnel_case");
  schema.Path("flow.inflow.tunnel_case", &in->tunnel_case,
              "a panto run case with run.inflow: tunnel (source: tunnel)");
  schema.Real("flow.inflow.time_offset_s", &in->time_offset_s, "s", Range::NonNegative(),
              "time of the passage at which the flow starts (source: tunnel)");
  MotionOptions* mo = &o->motion;
  schema.String("flow.motion.plunge_body", &mo->plunge_body,
                "panhead body in harmonic plunge: none, strip_support, bracket or roof");
  schema.Real("flow.motion.amplitude_m", &mo->amplitude_m, "m", Range::NonNegative(),
              "plunge amplitude A of z = A sin(2 pi f t)");
  schema.Real("flow.motion.frequency_hz", &mo->frequency_hz, "Hz", Range::NonNegative(),
              "plunge frequency f");
  schema.Real("flow.motion.rigid_radius_m", &mo->rigid_radius_m, "m", Range::NonNegative(),
              "distance round each moving body within which the mesh moves with it rigidly");
  BindKeys(schema, &o->flow.turbulence, "flow.turbulence");
  NumericsOptions* n = &o->flow.numerics;
  schema.Bool("flow.numerics.second_order", &n->second_order,
              "linear reconstruction (false: first order)");
  schema.Choice("flow.numerics.limiter", &n->limiter, LimiterNames(),
                "slope limiter of the reconstruction");
  schema.Real("flow.numerics.venkatakrishnan_k", &n->venkatakrishnan_k, "", Range::Positive(),
              "Venkatakrishnan's K: larger limits less in smooth regions");
  schema.Integer("flow.numerics.freeze_limiter_after", &n->freeze_limiter_after,
                 Range::NonNegative(),
                 "dual time: inner iterations after which a step keeps its limiter for the rest "
                 "of the step, so that Newton's iterations see a differentiable residual (0: "
                 "never)");
  schema.Bool("flow.numerics.low_mach_fix", &n->low_mach_fix,
              "Rieper's low-Mach correction of Roe's dissipation");
  TimeOptions* t = &o->flow.time;
  FlowRunOptions* r = &o->run;
  schema.Choice("flow.time.scheme", &t->scheme, TimeSchemeNames(),
                "BDF2 with dual-time inner iterations, or explicit SSP Runge-Kutta 3");
  schema.Real("flow.time.dt_s", &r->dt_s, "s", Range::Positive(),
              "physical time step (rk3: an upper bound under the CFL limit)");
  schema.Real("flow.time.end_time_s", &r->end_time_s, "s", Range::Positive(), "time simulated");
  schema.Real("flow.time.pseudo_cfl", &t->pseudo_cfl, "", Range::Positive(),
              "CFL number of the local pseudo-time steps (dual time)");
  schema.Integer("flow.time.max_inner", &t->max_inner, Range::AtLeast(1),
                 "inner iterations allowed per physical step (dual time)");
  schema.Real("flow.time.inner_tolerance", &t->inner_tolerance, "", Range{0, 1, true, true},
              "drop of the unsteady residual that ends a step's inner iterations");
  schema.Bool("flow.time.extrapolate_guess", &t->extrapolate_guess,
              "start inner iterations from a linear extrapolation in time");
  schema.Choice("flow.time.inner_solver", &t->inner_solver, InnerSolverNames(),
                "dual time's inner solver: lu_sgs (one sweep per iteration) or newton_krylov "
                "(Newton steps solved by GMRES preconditioned with LU-SGS)");
  schema.Choice("flow.time.preconditioner", &t->preconditioner, PreconditionerNames(),
                "how each inner update (and each GMRES vector) inverts the first-order implicit "
                "operator: lu_sgs (one matrix-free sweep) or sparse_lu (the operator assembled "
                "and factorised exactly: for wall layers of stretched cells)");
  schema.Integer("flow.time.factorise_every", &t->factorise_every, Range::AtLeast(1),
                 "sparse_lu: inner iterations one factorisation serves, counted across steps "
                 "(made afresh when the time step changes)");
  schema.Real("flow.time.jump_growth", &t->jump_growth, "", Range::NonNegative(),
              "dual time: a step's extrapolated or warm start with more than this times the "
              "previous state's unsteady residual starts from the previous state instead, and "
              "a last inner update that multiplies the residual by more than this is taken "
              "back along its direction to the part of it with the least residual (0 or > 1; "
              "0: never)");
  schema.Integer("flow.time.krylov_dimension", &t->krylov_dimension, Range::AtLeast(1),
                 "newton_krylov: GMRES vectors (residual evaluations) per Newton step");
  schema.Real("flow.time.krylov_tolerance", &t->krylov_tolerance, "", Range{0, 1, true, true},
              "newton_krylov: drop of the linear residual that ends a Newton step's GMRES");
  schema.Real("flow.time.cfl", &t->cfl, "", Range::Positive(),
              "acoustic CFL number of the explicit scheme");
  schema.Integer("flow.time.threads", &t->threads, Range::AtLeast(0),
                 "OpenMP threads (0: OMP_NUM_THREADS if set, else the cores this process may use)");
  schema.String("flow.output.name", &r->name, "case name in outputs (\"\" = the file's stem)");
  schema.Real("flow.output.statistics_start_s", &r->statistics_start_s, "s", Range::NonNegative(),
              "start of the window of the summary statistics");
  schema.StringList("flow.output.force_groups", &r->force_groups,
                    "groups whose forces are written ([] = every wall group)");
  schema.RealList("flow.output.probes_m", &r->probes_m, "m", Range::Any(),
                  "probe points x0, y0, x1, y1, ... (pressure and velocity every step)");
  schema.RealList("flow.output.skin_friction_x_m", &r->skin_friction_x_m, "m", Range::Any(),
                  "stations along x where summary.json reports the force groups' skin friction "
                  "coefficient (skin_friction_at_x<x>)");
  schema.Real("flow.output.fields_every_s", &r->fields_every_s, "s", Range::NonNegative(),
              "interval of VTU field snapshots (0 = the final field only)");
  schema.Real("flow.output.checkpoint_every_s", &r->checkpoint_every_s, "s", Range::NonNegative(),
              "flow time between checkpoints (checkpoint.h5 in the run's .partial/) that "
              "`panto flow --resume DIR` continues a stopped run from (0 = none)");
  schema.Real("flow.output.reference_length_m", &r->reference_length_m, "m", Range::Positive(),
              "length of the force coefficients and Strouhal number");
  schema.Real("flow.output.reference_velocity_mps", &r->reference_velocity_mps, "m/s",
              Range::NonNegative(), "velocity of the coefficients (0 = the free-stream speed)");
}

ReferenceOptions FlowCaseOptions::Reference() const {
  const GasOptions& gas = flow.gas;
  ReferenceOptions r;
  r.length_m = run.reference_length_m;
  r.density_kg_m3 =
      freestream.pressure_pa / (gas.gas_constant_j_per_kg_k * freestream.temperature_k);
  r.sound_speed_mps = std::sqrt(gas.gamma * gas.gas_constant_j_per_kg_k * freestream.temperature_k);
  r.velocity_mps = run.reference_velocity_mps > 0 ? run.reference_velocity_mps
                   : freestream.velocity_mps > 0  ? freestream.velocity_mps
                                                  : r.sound_speed_mps;
  r.pressure_pa = freestream.pressure_pa;
  return r;
}

bool FlowCaseOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    *error = text;
    return false;
  };
  if (!mesh.IsValid(error)) return false;
  FlowOptions f = flow;
  f.reference = Reference();
  if (!f.IsValid(error)) return false;
  if (run.end_time_s <= run.dt_s)
    return fail("flow.time.end_time_s = " + FormatReal(run.end_time_s) +
                ": must be longer than flow.time.dt_s = " + FormatReal(run.dt_s));
  if (run.statistics_start_s >= run.end_time_s)
    return fail("flow.output.statistics_start_s = " + FormatReal(run.statistics_start_s) +
                ": must be before flow.time.end_time_s = " + FormatReal(run.end_time_s));
  if (run.probes_m.size() % 2 != 0)
    return fail("flow.output.probes_m has " + std::to_string(run.probes_m.size()) +
                " values: give x, y pairs");
  if (boundary.periodic.size() % 2 != 0)
    return fail("flow.boundary.periodic has " + std::to_string(boundary.periodic.size()) +
                " groups: give them in pairs");
  if (inflow.source == InflowSource::kTunnel && inflow.tunnel_case.empty())
    return fail("flow.inflow.tunnel_case is empty: source 'tunnel' needs a panto run case");
  if (motion.plunge_body != "none") {
    if (FindPanheadBody(motion.plunge_body) < 0)
      return fail("flow.motion.plunge_body = '" + motion.plunge_body +
                  "': must be none, strip_support, bracket or roof");
    if (!(motion.amplitude_m > 0 && motion.frequency_hz > 0))
      return fail("flow.motion: a plunging " + motion.plunge_body +
                  " needs amplitude_m > 0 and frequency_hz > 0");
    if (flow.time.scheme != TimeScheme::kDualTimeBdf2)
      return fail("flow.motion: a moving mesh needs flow.time.scheme bdf2_dual_time");
  }
  std::set<std::string> seen;
  for (const auto* list : {&boundary.farfield, &boundary.inflow, &boundary.outflow, &boundary.wall,
                           &boundary.slip, &boundary.symmetry, &boundary.periodic})
    for (const std::string& g : *list)
      if (!seen.insert(g).second)
        return fail("flow.boundary: group '" + g + "' is given more than one condition");
  return true;
}

bool IsFlowCaseFile(const std::string& path) {
  const YAML::Node root = ParseYaml(ReadTextFile(path), path);
  if (!root.IsMap() || !root["flow"]) return false;
  for (const auto& item : root) {
    const std::string section = item.first.as<std::string>();
    if (section != "flow" && section != "panhead") return false;
  }
  return true;
}

FlowCase LoadFlowCase(const std::string& path, const std::vector<std::string>& overrides) {
  return LoadCaseOf<FlowCase>(path, overrides);
}

std::string FlowCaseReferenceMarkdown() {
  FlowCaseOptions defaults;
  KeySchema schema;
  BindKeys(schema, &defaults);
  return schema.Markdown();
}

std::vector<BoundaryCondition> MakeBoundaryConditions(const FlowCaseOptions& o, const Mesh& mesh,
                                                      const TunnelFlow* tunnel) {
  const GasOptions& gas = o.flow.gas;
  const FreestreamOptions& fs = o.freestream;
  const double angle = fs.angle_deg * std::numbers::pi / 180;
  const double rho = fs.pressure_pa / (gas.gas_constant_j_per_kg_k * fs.temperature_k);
  const State w_inf(rho, fs.velocity_mps * std::cos(angle), fs.velocity_mps * std::sin(angle),
                    fs.pressure_pa);
  StateFunction uniform = [w_inf](const Vec2&, double) { return w_inf; };
  if (tunnel) {
    // The air met by the pantograph: relative speed along the free stream's direction.
    const double offset = o.inflow.time_offset_s;
    const Vec2 dir(std::cos(angle), std::sin(angle));
    uniform = [tunnel, offset, dir](const Vec2&, double t) {
      const InflowState s = tunnel->InflowAt(offset + t);
      return State(s.rho_kgm3, s.u_rel_mps * dir.x(), s.u_rel_mps * dir.y(), s.p_pa);
    };
  }
  std::vector<BoundaryCondition> bcs;
  auto add = [&](const std::vector<std::string>& groups, BoundaryKind kind) {
    for (const std::string& g : groups) {
      PANTO_CHECK(mesh.FindGroup(g) >= 0, "flow.boundary." + NameOf(BoundaryKindNames(), kind) +
                                              ": the mesh (" + mesh.source() +
                                              ") has no boundary group '" + g + "'");
      BoundaryCondition bc;
      bc.group = g;
      bc.kind = kind;
      bc.state = uniform;
      if (kind == BoundaryKind::kWall) bc.wall_temperature_k = o.boundary.wall_temperature_k;
      if (kind == BoundaryKind::kInflow || kind == BoundaryKind::kOutflow)
        bc.relaxation_per_s = o.boundary.relaxation_per_s;
      bc.inflow_imposes_density = o.boundary.inflow_imposes == InflowImposes::kDensity;
      if (kind == BoundaryKind::kInflow && o.boundary.inflow_profile == InflowProfile::kParabolic) {
        // u(s) = 6 U s (1 - s), s across the group's extent normal to the stream: mean U.
        const BoundaryGroup& grp = mesh.groups()[mesh.FindGroup(g)];
        const Vec2 across(-std::sin(angle), std::cos(angle));
        double lo = 1e300, hi = -1e300;
        for (int f = grp.first_face; f < grp.end_face; ++f)
          for (int node : mesh.face(f).nodes) {
            lo = std::min(lo, mesh.nodes()[node].dot(across));
            hi = std::max(hi, mesh.nodes()[node].dot(across));
          }
        bc.state = [uniform, across, lo, hi](const Vec2& x, double t) {
          const double s = (x.dot(across) - lo) / (hi - lo);
          State w = uniform(x, t);
          w[1] *= 6 * s * (1 - s);
          w[2] *= 6 * s * (1 - s);
          return w;
        };
      }
      bcs.push_back(std::move(bc));
    }
  };
  add(o.boundary.farfield, BoundaryKind::kFarfield);
  add(o.boundary.inflow, BoundaryKind::kInflow);
  add(o.boundary.outflow, BoundaryKind::kOutflow);
  add(o.boundary.wall, BoundaryKind::kWall);
  add(o.boundary.slip, BoundaryKind::kSlip);
  add(o.boundary.symmetry, BoundaryKind::kSymmetry);
  for (const auto& g : mesh.groups()) {
    bool found = false;
    for (const auto& bc : bcs) found = found || bc.group == g.name;
    PANTO_CHECK(found, "flow.boundary: the mesh's boundary group '" + g.name +
                           "' has no condition (list it under farfield, inflow, outflow, wall, "
                           "slip, symmetry or periodic)");
  }
  return bcs;
}

}  // namespace panto::flow
