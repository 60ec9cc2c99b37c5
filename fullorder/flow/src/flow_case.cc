#include "panto/flow/flow_case.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <set>

#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/progress.h"
#include "panto/core/spectrum.h"
#include "panto/core/statistics.h"
#include "panto/flow/flow_output.h"

namespace panto::flow {

namespace fs = std::filesystem;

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
  NumericsOptions* n = &o->flow.numerics;
  schema.Bool("flow.numerics.second_order", &n->second_order,
              "linear reconstruction (false: first order)");
  schema.Choice("flow.numerics.limiter", &n->limiter, LimiterNames(),
                "slope limiter of the reconstruction");
  schema.Real("flow.numerics.venkatakrishnan_k", &n->venkatakrishnan_k, "", Range::Positive(),
              "Venkatakrishnan's K: larger limits less in smooth regions");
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
  schema.Integer("flow.time.krylov_dimension", &t->krylov_dimension, Range::AtLeast(1),
                 "newton_krylov: GMRES vectors (residual evaluations) per Newton step");
  schema.Real("flow.time.krylov_tolerance", &t->krylov_tolerance, "", Range{0, 1, true, true},
              "newton_krylov: drop of the linear residual that ends a Newton step's GMRES");
  schema.Real("flow.time.cfl", &t->cfl, "", Range::Positive(),
              "acoustic CFL number of the explicit scheme");
  schema.Integer("flow.time.threads", &t->threads, Range::AtLeast(0),
                 "OpenMP threads (0 = all available)");
  schema.String("flow.output.name", &r->name, "case name in outputs (\"\" = the file's stem)");
  schema.Real("flow.output.statistics_start_s", &r->statistics_start_s, "s", Range::NonNegative(),
              "start of the window of the summary statistics");
  schema.StringList("flow.output.force_groups", &r->force_groups,
                    "groups whose forces are written ([] = every wall group)");
  schema.RealList("flow.output.probes_m", &r->probes_m, "m", Range::Any(),
                  "probe points x0, y0, x1, y1, ... (pressure and velocity every step)");
  schema.Real("flow.output.fields_every_s", &r->fields_every_s, "s", Range::NonNegative(),
              "interval of VTU field snapshots (0 = the final field only)");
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
  FlowCase c;
  KeySchema schema;
  BindKeys(schema, &c.options);
  CaseFile file = CaseFile::Load(path, schema);
  static_cast<LoadedCaseFile&>(c) = ApplyAndValidate(file, schema, overrides, c.options);
  if (!c.options.run.name.empty()) c.name = c.options.run.name;
  return c;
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

double CrossingFrequency(const std::vector<double>& t, const std::vector<double>& x) {
  if (x.size() < 3) return 0;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> crossings;
  for (size_t k = 1; k < x.size(); ++k)
    if (x[k - 1] < mean && x[k] >= mean)
      crossings.push_back(t[k - 1] + (mean - x[k - 1]) / (x[k] - x[k - 1]) * (t[k] - t[k - 1]));
  if (crossings.size() < 3) return 0;
  return static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
}

namespace {

nlohmann::json SignalStatistics(const std::vector<double>& x) {
  const Statistics s = ComputeStatistics(x);
  // The mean's standard error by ten batch means: how far a longer run's mean may move, which
  // says whether two runs' means differ by more than their sampling.
  return {{"mean", s.mean},
          {"mean_std_error", BatchMeansStandardError(x)},
          {"std", s.std},
          {"max", s.max},
          {"min", s.min},
          {"amplitude", 0.5 * (s.max - s.min)}};
}

// The frequency of the highest peak of a signal's spectrum (Welch, two segments with half
// overlap), 0 for a record too short or flat.
double DominantFrequency(const std::vector<double>& t, const std::vector<double>& x) {
  if (x.size() < 16 || t.back() <= t.front()) return 0;
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  WelchOptions w;
  w.segment_s = 0.67 * (t.back() - t.front());
  const Spectrum s = WelchPsd(x, dt, w);
  size_t best = 0;
  for (size_t k = 1; k < s.density.size(); ++k)
    if (s.density[k] > s.density[best] || best == 0) best = k;
  return best > 0 && s.density[best] > 0 ? s.frequency_hz[best] : 0.0;
}

}  // namespace

FlowRunResult RunFlowCase(const FlowCase& c, const std::string& out_dir, bool progress,
                          const TunnelFlow* tunnel) {
  const FlowCaseOptions& o = c.options;
  const auto wall_start = std::chrono::steady_clock::now();
  const bool tunnel_fed = o.inflow.source == InflowSource::kTunnel;
  PANTO_CHECK(!tunnel_fed || tunnel,
              c.source + ": flow.inflow.source is tunnel, but no tunnel flow was built for it");
  if (!tunnel_fed) tunnel = nullptr;

  // Everything that can be refused is checked before the run directory is touched.
  std::vector<PeriodicPair> periodic;
  for (size_t k = 0; k + 1 < o.boundary.periodic.size(); k += 2)
    periodic.push_back({o.boundary.periodic[k], o.boundary.periodic[k + 1]});
  const MeshData mesh_data = MakeMeshData(o.mesh);
  const Mesh mesh = Mesh::Build(mesh_data, periodic);
  FlowOptions fo = o.flow;
  fo.reference = o.Reference();
  std::vector<BoundaryCondition> bcs = MakeBoundaryConditions(o, mesh, tunnel);

  // The panhead: forces in newtons, and a body in prescribed plunge on a moving mesh.
  const bool panhead = HasPanheadGroups(mesh);
  const PanheadGeometry& geometry = o.mesh.panhead.geometry;
  const int plunge = FindPanheadBody(o.motion.plunge_body);
  const double amplitude = o.motion.amplitude_m;
  const double omega = 2 * std::numbers::pi * o.motion.frequency_hz;
  std::unique_ptr<MeshMotion> motion;
  std::vector<double> dz(kNumPanheadBodies, 0.0);
  if (plunge >= 0) {
    PANTO_CHECK(panhead, "flow.motion.plunge_body: the mesh (" + mesh.source() +
                             ") has no panhead groups (strip_front, strip_rear, bracket, roof)");
    motion = std::make_unique<MeshMotion>(mesh, PanheadMovingBodies(o.motion.rigid_radius_m));
    for (double sign : {1.0, -1.0}) {  // both extremes, before anything is written
      dz[plunge] = sign * amplitude;
      motion->NodesAt(dz);
    }
    dz[plunge] = 0;
    for (BoundaryCondition& bc : bcs)
      for (const std::string& g : PanheadBodyGroups(plunge))
        if (bc.group == g)
          bc.wall_velocity = [amplitude, omega](double t) {
            return Vec2(0.0, amplitude * omega * std::cos(omega * t));
          };
  }
  FlowSolver solver(mesh, fo, std::move(bcs));

  std::vector<std::string> groups = o.run.force_groups;
  if (groups.empty())
    for (const auto& g : o.boundary.wall) groups.push_back(g);
  for (const auto& g : groups)
    PANTO_CHECK(mesh.FindGroup(g) >= 0,
                "flow.output.force_groups: the mesh has no boundary group '" + g + "'");
  std::vector<Vec2> probes;
  std::vector<int> probe_cells;
  for (size_t k = 0; k + 1 < o.run.probes_m.size(); k += 2) {
    probes.emplace_back(o.run.probes_m[k], o.run.probes_m[k + 1]);
    probe_cells.push_back(mesh.FindCell(probes.back()));
    PANTO_CHECK(probe_cells.back() >= 0, "flow.output.probes_m: probe " + std::to_string(k / 2) +
                                             " at (" + FormatReal(probes.back().x()) + ", " +
                                             FormatReal(probes.back().y()) +
                                             ") m is outside the mesh");
  }

  const ReferenceOptions& ref = fo.reference;
  const double angle = o.freestream.angle_deg * std::numbers::pi / 180;
  const Vec2 drag_dir(std::cos(angle), std::sin(angle)),
      lift_dir(-std::sin(angle), std::cos(angle));
  const double q_ref = 0.5 * ref.density_kg_m3 * ref.velocity_mps * ref.velocity_mps * ref.length_m;
  State w_inf(ref.density_kg_m3, o.freestream.velocity_mps * drag_dir.x(),
              o.freestream.velocity_mps * drag_dir.y(), o.freestream.pressure_pa);
  if (tunnel) {
    const InflowState s = tunnel->InflowAt(o.inflow.time_offset_s);
    w_inf = State(s.rho_kgm3, s.u_rel_mps * drag_dir.x(), s.u_rel_mps * drag_dir.y(), s.p_pa);
  }
  solver.Initialize([w_inf](const Vec2&, double) { return w_inf; });

  OpenRunDirectory(out_dir);
  WriteMshFile(mesh_data, (fs::path(out_dir) / "mesh.msh").string());

  std::vector<double> time;
  std::vector<std::vector<double>> force_cols(groups.size() * 6), probe_cols(probes.size() * 3);
  // Panhead: drag and lift (N) of strip_support, bracket, panhead; plunge; inflow.
  std::vector<std::vector<double>> panhead_cols(panhead ? 6 : 0), plunge_cols(plunge >= 0 ? 2 : 0);
  std::vector<std::vector<double>> inflow_cols(tunnel ? 3 : 0);
  std::vector<double> step_t, step_inner, step_krylov, step_drop, step_converged;
  std::vector<std::pair<double, std::string>> snapshots;
  auto snapshot = [&] {
    char name[64];
    std::snprintf(name, sizeof name, "fields_%04zu.vtu", snapshots.size());
    WriteVtu((fs::path(out_dir) / name).string(), solver);
    snapshots.emplace_back(solver.time(), name);
  };
  auto record = [&] {
    time.push_back(solver.time());
    for (size_t g = 0; g < groups.size(); ++g) {
      const GroupForce f = solver.Force(groups[g]);
      const Vec2 total = f.total();
      const double values[6] = {f.pressure.x(),
                                f.pressure.y(),
                                f.viscous.x(),
                                f.viscous.y(),
                                total.dot(drag_dir) / q_ref,
                                total.dot(lift_dir) / q_ref};
      for (int k = 0; k < 6; ++k) force_cols[6 * g + k].push_back(values[k]);
    }
    if (panhead) {
      const PanheadForces f = PanheadForcesOf(solver, geometry);
      const Vec2 parts[3] = {f.strip_support, f.bracket, f.panhead()};
      for (int k = 0; k < 3; ++k) {
        panhead_cols[2 * k].push_back(parts[k].dot(drag_dir));
        panhead_cols[2 * k + 1].push_back(parts[k].y());
      }
    }
    if (plunge >= 0) {
      plunge_cols[0].push_back(amplitude * std::sin(omega * solver.time()));
      plunge_cols[1].push_back(amplitude * omega * std::cos(omega * solver.time()));
    }
    if (tunnel) {
      const InflowState s = tunnel->InflowAt(o.inflow.time_offset_s + solver.time());
      inflow_cols[0].push_back(s.u_rel_mps);
      inflow_cols[1].push_back(s.p_pa);
      inflow_cols[2].push_back(s.rho_kgm3);
    }
    for (size_t p = 0; p < probes.size(); ++p) {
      if (motion) probe_cells[p] = solver.mesh().FindCell(probes[p]);  // the mesh moves
      if (probe_cells[p] < 0) {
        for (int k = 0; k < 3; ++k) probe_cols[3 * p + k].push_back(std::nan(""));
        continue;
      }
      const State w = solver.PrimitiveAt(probe_cells[p], probes[p]);
      probe_cols[3 * p].push_back(w[3]);
      probe_cols[3 * p + 1].push_back(w[1]);
      probe_cols[3 * p + 2].push_back(w[2]);
    }
  };
  record();
  if (o.run.fields_every_s > 0) snapshot();

  Progress bar("panto flow " + c.name, o.run.end_time_s, progress ? 2.0 : 1e300);
  FlowRunResult result;
  std::string failure;
  int unconverged = 0, max_inner = 0, halved_updates = 0;
  long total_inner = 0;
  double next_snapshot = o.run.fields_every_s;
  const double end = o.run.end_time_s;
  while (solver.time() < end - 1e-9 * o.run.dt_s) {
    double dt = o.run.dt_s;
    if (fo.time.scheme == TimeScheme::kExplicitRk3)
      dt = std::min(dt, solver.StableTimeStep(fo.time.cfl));
    // Land exactly on the end time, without leaving a sliver of a step (nor splitting the last
    // step when the sum of the steps falls short of the end by round-off).
    if (solver.time() + 1.5 * dt > end && solver.time() + dt < end - 1e-9 * o.run.dt_s)
      dt = 0.5 * (end - solver.time());
    dt = std::min(dt, end - solver.time());
    StepReport r;
    if (motion) {
      dz[plunge] = amplitude * std::sin(omega * (solver.time() + dt));
      r = solver.Step(dt, motion->NodesAt(dz, solver.threads()));
    } else {
      r = solver.Step(dt);
    }
    if (r.failed) {
      failure = r.message;
      break;
    }
    step_t.push_back(r.time_s);
    step_inner.push_back(r.inner_iterations);
    step_krylov.push_back(r.krylov_iterations);
    step_drop.push_back(r.residual_drop);
    step_converged.push_back(r.converged ? 1 : 0);
    unconverged += r.converged ? 0 : 1;
    halved_updates += r.halved_updates;
    total_inner += r.inner_iterations;
    max_inner = std::max(max_inner, r.inner_iterations);
    record();
    if (o.run.fields_every_s > 0 && solver.time() >= next_snapshot - 1e-9 * dt) {
      snapshot();
      next_snapshot += o.run.fields_every_s;
    }
    char detail[128];
    std::snprintf(detail, sizeof detail, "t = %.4g s, inner %d", solver.time(), r.inner_iterations);
    bar.Update(solver.time(), detail);
  }
  bar.Finish();
  if (o.run.fields_every_s <= 0 || snapshots.back().first < solver.time()) snapshot();
  WritePvd((fs::path(out_dir) / "fields.pvd").string(), snapshots);
  WriteFieldsHdf5((fs::path(out_dir) / "fields.h5").string(), solver);

  Table forces;
  forces.Add("time_s", time);
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::string& n = groups[g];
    const char* names[6] = {"_fx_pressure_n_per_m",
                            "_fy_pressure_n_per_m",
                            "_fx_viscous_n_per_m",
                            "_fy_viscous_n_per_m",
                            "_cd",
                            "_cl"};
    for (int k = 0; k < 6; ++k) forces.Add(n + names[k], force_cols[6 * g + k]);
  }
  const char* part_names[3] = {"strip_support", "bracket", "panhead"};
  for (int k = 0; k < (panhead ? 3 : 0); ++k) {
    forces.Add(std::string("drag_") + part_names[k] + "_n", panhead_cols[2 * k]);
    forces.Add(std::string("lift_") + part_names[k] + "_n", panhead_cols[2 * k + 1]);
  }
  if (plunge >= 0) {
    forces.Add("plunge_z_m", plunge_cols[0]);
    forces.Add("plunge_w_mps", plunge_cols[1]);
  }
  if (tunnel) {
    forces.Add("inflow_u_rel_mps", inflow_cols[0]);
    forces.Add("inflow_p_pa", inflow_cols[1]);
    forces.Add("inflow_rho_kgm3", inflow_cols[2]);
  }
  WriteCsvAtomic((fs::path(out_dir) / "forces.csv").string(), forces);
  if (!probes.empty()) {
    Table probe_table;
    probe_table.Add("time_s", time);
    for (size_t p = 0; p < probes.size(); ++p) {
      const std::string n = "probe" + std::to_string(p);
      probe_table.Add(n + "_p_pa", probe_cols[3 * p]);
      probe_table.Add(n + "_u_mps", probe_cols[3 * p + 1]);
      probe_table.Add(n + "_v_mps", probe_cols[3 * p + 2]);
    }
    WriteCsvAtomic((fs::path(out_dir) / "probes.csv").string(), probe_table);
  }
  Table steps;
  steps.Add("time_s", step_t);
  steps.Add("inner_iterations", step_inner);
  steps.Add("krylov_iterations", step_krylov);
  steps.Add("residual_drop", step_drop);
  steps.Add("converged", step_converged);
  WriteCsvAtomic((fs::path(out_dir) / "steps.csv").string(), steps);

  nlohmann::json& j = result.summary;
  result.ok = failure.empty();
  j["case"] = c.name;
  j["source"] = c.source;
  j["overrides"] = c.overrides;
  j["status"] = result.ok ? "success" : "failed";
  if (!result.ok) j["failure"] = failure;
  j["mesh"] = {{"cells", mesh.num_cells()},
               {"triangles", mesh.num_triangles()},
               {"quadrilaterals", mesh.num_quadrilaterals()},
               {"faces", mesh.num_faces()},
               {"description", mesh.Describe()}};
  j["reference"] = {
      {"length_m", ref.length_m},
      {"velocity_mps", ref.velocity_mps},
      {"density_kg_m3", ref.density_kg_m3},
      {"sound_speed_mps", ref.sound_speed_mps},
      {"mach", ref.velocity_mps / ref.sound_speed_mps},
      {"reynolds", fo.gas.viscous() ? ref.density_kg_m3 * ref.velocity_mps * ref.length_m /
                                          fo.gas.Viscosity(o.freestream.temperature_k)
                                    : 0.0}};
  j["time_scheme"] = NameOf(TimeSchemeNames(), fo.time.scheme);
  j["end_time_s"] = solver.time();
  j["steps"] = step_t.size();
  j["inner_iterations_mean"] =
      step_t.empty() ? 0.0 : static_cast<double>(total_inner) / static_cast<double>(step_t.size());
  j["inner_iterations_max"] = max_inner;
  j["inner_solver"] = NameOf(InnerSolverNames(), fo.time.inner_solver);
  double krylov_total = 0;
  for (double k : step_krylov) krylov_total += k;
  j["krylov_iterations_mean"] =
      step_t.empty() ? 0.0 : krylov_total / static_cast<double>(step_t.size());
  j["residual_evaluations_per_step"] =
      step_t.empty()
          ? 0.0
          : static_cast<double>(solver.residual_evaluations()) / static_cast<double>(step_t.size());
  j["steps_not_converged"] = unconverged;
  j["inner_updates_halved"] = halved_updates;  // to keep the state physical (FlowSolver)
  j["threads"] = solver.threads();
  j["statistics_start_s"] = o.run.statistics_start_s;
  size_t first = 0;
  while (first + 1 < time.size() && time[first] < o.run.statistics_start_s) ++first;
  const std::vector<double> window_t(time.begin() + static_cast<long>(first), time.end());
  for (size_t g = 0; g < groups.size(); ++g) {
    auto tail = [&](int k) {
      return std::vector<double>(force_cols[6 * g + k].begin() + static_cast<long>(first),
                                 force_cols[6 * g + k].end());
    };
    const std::vector<double> cl = tail(5);
    const double f = CrossingFrequency(window_t, cl);
    j["forces"][groups[g]] = {{"cd", SignalStatistics(tail(4))},
                              {"cl", SignalStatistics(cl)},
                              {"lift_frequency_hz", f},
                              {"strouhal", f * ref.length_m / ref.velocity_mps}};
  }
  auto window = [&](const std::vector<double>& x) {
    return std::vector<double>(x.begin() + static_cast<long>(first), x.end());
  };
  if (panhead) {
    nlohmann::json& p = j["panhead"];
    p["strip_span_m"] = geometry.strip_span_m;
    p["bracket_span_m"] = geometry.bracket_span_m;
    for (int k = 0; k < 3; ++k) {
      const std::vector<double> lift = window(panhead_cols[2 * k + 1]);
      p[std::string("lift_") + part_names[k] + "_n"] = SignalStatistics(lift);
      p[std::string("drag_") + part_names[k] + "_n"] =
          SignalStatistics(window(panhead_cols[2 * k]));
      p[std::string("lift_") + part_names[k] + "_frequency_hz"] = DominantFrequency(window_t, lift);
    }
    if (plunge >= 0) {
      // Aerodynamic damping of the plunge: c = -mean(F w) / mean(w^2), > 0 when the air takes
      // energy out of the motion.
      // (The roof's force is not a panhead force: its plunge reports the motion only.)
      p["plunge"] = {{"body", o.motion.plunge_body},
                     {"amplitude_m", amplitude},
                     {"frequency_hz", o.motion.frequency_hz}};
      if (plunge == kStripSupportBody || plunge == kBracketBody) {
        const std::vector<double> lift = window(panhead_cols[2 * plunge + 1]);
        const std::vector<double> w = window(plunge_cols[1]);
        double fw = 0, ww = 0;
        for (size_t k = 0; k < w.size(); ++k) fw += lift[k] * w[k], ww += w[k] * w[k];
        p["plunge"]["mean_power_w"] = fw / static_cast<double>(w.size());
        p["plunge"]["aero_damping_n_s_per_m"] = ww > 0 ? -fw / ww : 0.0;
      }
    }
  }
  if (tunnel) j["inflow"] = {{"source", "tunnel"}, {"time_offset_s", o.inflow.time_offset_s}};
  j["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  WriteTextFileAtomic((fs::path(out_dir) / "case.yaml").string(), c.text);
  WriteJsonAtomic((fs::path(out_dir) / "summary.json").string(), j);
  return result;
}

}  // namespace panto::flow
