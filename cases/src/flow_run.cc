#include "panto/cases/flow_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <numeric>
#include <optional>

#include "panto/cases/summary_json.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/progress.h"
#include "panto/core/spectrum.h"
#include "panto/core/statistics.h"
#include "panto/flow/flow_output.h"
#include "panto/flow/mesh_motion.h"
#include "panto/flow/panhead.h"

namespace fs = std::filesystem;

namespace panto {

using namespace flow;

namespace {

// Everything a flow run needs, built (and so checked) before the run directory is touched.
struct FlowSetup {
  MeshData mesh_data;
  std::unique_ptr<Mesh> mesh;  // at rest: the mesh motion refers to it
  std::unique_ptr<FlowSolver> solver;
  FlowOptions options;
  // The panhead: forces in newtons, and a body in prescribed plunge on a moving mesh.
  bool panhead = false;
  int plunge = -1;  // the plunging body, or -1
  double amplitude = 0, omega = 0;
  std::unique_ptr<MeshMotion> motion;
  std::vector<std::string> groups;  // force groups
  std::vector<Vec2> probes;
  std::vector<int> probe_cells;
  Vec2 drag_dir, lift_dir;
  double q_ref = 0;     // dynamic pressure times reference length: coefficients per unit span
  ResumeRecord resume;  // what the checkpoints record for --resume, made once as the run starts
};

FlowSetup SetUp(const FlowCase& c, const TunnelFlow* tunnel) {
  const FlowCaseOptions& o = c.options;
  FlowSetup s;
  s.resume = RecordForResume(
      c, [&](const std::string& path) { return LoadFlowCase(path, c.overrides).effective; });
  std::vector<PeriodicPair> periodic;
  for (size_t k = 0; k + 1 < o.boundary.periodic.size(); k += 2)
    periodic.push_back({o.boundary.periodic[k], o.boundary.periodic[k + 1]});
  s.mesh_data = MakeMeshData(o.mesh);
  s.mesh = std::make_unique<Mesh>(Mesh::Build(s.mesh_data, periodic));
  const Mesh& mesh = *s.mesh;
  s.options = o.flow;
  s.options.reference = o.Reference();
  std::vector<BoundaryCondition> bcs = MakeBoundaryConditions(o, mesh, tunnel);
  s.panhead = HasPanheadGroups(mesh);
  s.plunge = FindPanheadBody(o.motion.plunge_body);
  s.amplitude = o.motion.amplitude_m;
  s.omega = 2 * std::numbers::pi * o.motion.frequency_hz;
  if (s.plunge >= 0) {
    PANTO_CHECK(s.panhead, "flow.motion.plunge_body: the mesh (" + mesh.source() +
                               ") has no panhead groups (strip_front, strip_rear, bracket, roof)");
    s.motion = std::make_unique<MeshMotion>(mesh, PanheadMovingBodies(o.motion.rigid_radius_m));
    std::vector<double> dz(kNumPanheadBodies, 0.0);
    for (double sign : {1.0, -1.0}) {  // both extremes, before anything is written
      dz[s.plunge] = sign * s.amplitude;
      s.motion->NodesAt(dz);
    }
    const double amplitude = s.amplitude, omega = s.omega;
    for (BoundaryCondition& bc : bcs)
      for (const std::string& g : PanheadBodyGroups(s.plunge))
        if (bc.group == g)
          bc.wall_velocity = [amplitude, omega](double t) {
            return Vec2(0.0, amplitude * omega * std::cos(omega * t));
          };
  }
  s.solver = std::make_unique<FlowSolver>(mesh, s.options, std::move(bcs));

  s.groups = o.run.force_groups;
  if (s.groups.empty())
    for (const auto& g : o.boundary.wall) s.groups.push_back(g);
  for (const auto& g : s.groups)
    PANTO_CHECK(mesh.FindGroup(g) >= 0,
                "flow.output.force_groups: the mesh has no boundary group '" + g + "'");
  // Skin friction stations: between the first and last face centroids of the force groups.
  double x_lo = 1e300, x_hi = -1e300;
  for (const auto& g : s.groups) {
    const BoundaryGroup& grp = mesh.groups()[mesh.FindGroup(g)];
    for (int f = grp.first_face; f < grp.end_face; ++f) {
      x_lo = std::min(x_lo, mesh.face(f).centroid.x());
      x_hi = std::max(x_hi, mesh.face(f).centroid.x());
    }
  }
  for (double x : o.run.skin_friction_x_m)
    PANTO_CHECK(x > x_lo && x < x_hi, "flow.output.skin_friction_x_m: x = " + FormatReal(x) +
                                          " m lies outside the force groups' face centres (" +
                                          FormatReal(x_lo) + " to " + FormatReal(x_hi) + " m)");
  for (size_t k = 0; k + 1 < o.run.probes_m.size(); k += 2) {
    s.probes.emplace_back(o.run.probes_m[k], o.run.probes_m[k + 1]);
    s.probe_cells.push_back(mesh.FindCell(s.probes.back()));
    PANTO_CHECK(s.probe_cells.back() >= 0, "flow.output.probes_m: probe " + std::to_string(k / 2) +
                                               " at (" + FormatReal(s.probes.back().x()) + ", " +
                                               FormatReal(s.probes.back().y()) +
                                               ") m is outside the mesh");
  }
  const ReferenceOptions& ref = s.options.reference;
  const double angle = o.freestream.angle_deg * std::numbers::pi / 180;
  s.drag_dir = Vec2(std::cos(angle), std::sin(angle));
  s.lift_dir = Vec2(-std::sin(angle), std::cos(angle));
  s.q_ref = 0.5 * ref.density_kg_m3 * ref.velocity_mps * ref.velocity_mps * ref.length_m;
  State w_inf(ref.density_kg_m3, o.freestream.velocity_mps * s.drag_dir.x(),
              o.freestream.velocity_mps * s.drag_dir.y(), o.freestream.pressure_pa);
  if (tunnel) {
    const InflowState i = tunnel->InflowAt(o.inflow.time_offset_s);
    w_inf = State(i.rho_kgm3, i.u_rel_mps * s.drag_dir.x(), i.u_rel_mps * s.drag_dir.y(), i.p_pa);
  }
  s.solver->Initialize([w_inf](const Vec2&, double) { return w_inf; });
  return s;
}

// The signals recorded after every step.
struct FlowRecord {
  std::vector<double> time;
  // Per force group: pressure fx, fy, viscous fx, fy (N/m), cd, cl.
  std::vector<std::vector<double>> force_cols;
  // Panhead: drag and lift (N) of strip_support, bracket, panhead.
  std::vector<std::vector<double>> panhead_cols;
  std::vector<std::vector<double>> plunge_cols;  // z, w of the plunging body
  std::vector<std::vector<double>> inflow_cols;  // u_rel, p, rho of the tunnel flow
  std::vector<std::vector<double>> probe_cols;   // p, u, v per probe
};

void Record(FlowSetup& s, const FlowCaseOptions& o, const TunnelFlow* tunnel, FlowRecord* r) {
  const FlowSolver& solver = *s.solver;
  r->time.push_back(solver.time());
  for (size_t g = 0; g < s.groups.size(); ++g) {
    const GroupForce f = solver.Force(s.groups[g]);
    const Vec2 total = f.total();
    const double values[6] = {f.pressure.x(),
                              f.pressure.y(),
                              f.viscous.x(),
                              f.viscous.y(),
                              total.dot(s.drag_dir) / s.q_ref,
                              total.dot(s.lift_dir) / s.q_ref};
    for (int k = 0; k < 6; ++k) r->force_cols[6 * g + k].push_back(values[k]);
  }
  if (s.panhead) {
    const PanheadForces f = PanheadForcesOf(solver, o.mesh.panhead.geometry);
    const Vec2 parts[3] = {f.strip_support, f.bracket, f.panhead()};
    for (int k = 0; k < 3; ++k) {
      r->panhead_cols[2 * k].push_back(parts[k].dot(s.drag_dir));
      r->panhead_cols[2 * k + 1].push_back(parts[k].y());
    }
  }
  if (s.plunge >= 0) {
    r->plunge_cols[0].push_back(s.amplitude * std::sin(s.omega * solver.time()));
    r->plunge_cols[1].push_back(s.amplitude * s.omega * std::cos(s.omega * solver.time()));
  }
  if (tunnel) {
    const InflowState i = tunnel->InflowAt(o.inflow.time_offset_s + solver.time());
    r->inflow_cols[0].push_back(i.u_rel_mps);
    r->inflow_cols[1].push_back(i.p_pa);
    r->inflow_cols[2].push_back(i.rho_kgm3);
  }
  for (size_t p = 0; p < s.probes.size(); ++p) {
    if (s.motion) s.probe_cells[p] = solver.mesh().FindCell(s.probes[p]);  // the mesh moves
    if (s.probe_cells[p] < 0) {
      for (int k = 0; k < 3; ++k) r->probe_cols[3 * p + k].push_back(std::nan(""));
      continue;
    }
    const State w = solver.PrimitiveAt(s.probe_cells[p], s.probes[p]);
    r->probe_cols[3 * p].push_back(w[3]);
    r->probe_cols[3 * p + 1].push_back(w[1]);
    r->probe_cols[3 * p + 2].push_back(w[2]);
  }
}

// Each step's inner iterations and residual drop (steps.csv) and their totals.
struct StepLog {
  std::vector<double> t, inner, krylov, drop, norm, turbulence_drop, converged, jumps_taken_back;
  int unconverged = 0, max_inner = 0, halved_updates = 0;
  long total_inner = 0;
  std::string failure;
  // The run before a resume: the solver's counters and wall time, which a resumed solver starts
  // again from zero.
  long evaluations_before = 0, factorisations_before = 0;
  double wall_before_s = 0;
  double resumed_from_s = -1;  // < 0: not resumed
};

// The snapshots written so far and the time of the next one.
struct SnapshotLog {
  std::vector<std::pair<double, std::string>> files;
  double next_s = 0;
};

constexpr const char* kFlowCheckpointFile = "checkpoint.h5";

// The columns a checkpoint keeps of the record, under /record/<name>_<k>.
std::vector<std::pair<std::string, std::vector<std::vector<double>>*>> RecordColumns(
    FlowRecord* r) {
  return {{"force", &r->force_cols},
          {"panhead", &r->panhead_cols},
          {"plunge", &r->plunge_cols},
          {"inflow", &r->inflow_cols},
          {"probe", &r->probe_cols}};
}
std::vector<std::pair<std::string, std::vector<double>*>> StepColumns(StepLog* l) {
  return {{"t", &l->t},
          {"inner", &l->inner},
          {"krylov", &l->krylov},
          {"drop", &l->drop},
          {"norm", &l->norm},
          {"turbulence_drop", &l->turbulence_drop},
          {"converged", &l->converged},
          {"jumps_taken_back", &l->jumps_taken_back}};
}

// Everything a run needs to continue from the end of its last step, written atomically (a
// run killed while writing keeps the checkpoint before).
void WriteFlowRunCheckpoint(const std::string& path, const FlowCase& c, const FlowSetup& s,
                            FlowRecord& record, StepLog& log, const SnapshotLog& snapshots,
                            double wall_s) {
  Hdf5Writer h5(path);
  h5.WriteString("/meta/case_source", s.resume.source);
  h5.WriteString("/meta/case_text", c.text);
  h5.WriteString("/meta/case_effective", s.resume.effective);
  h5.WriteString("/meta/case_overrides", JoinLines(c.overrides));
  h5.WriteScalar("/meta/time_s", s.solver->time());
  WriteFlowCheckpoint(h5, "/flow", s.solver->Save());
  h5.WriteVector("/record/time", record.time);
  for (const auto& [name, cols] : RecordColumns(&record))
    for (size_t k = 0; k < cols->size(); ++k)
      h5.WriteVector("/record/" + name + "_" + std::to_string(k), (*cols)[k]);
  for (const auto& [name, col] : StepColumns(&log)) h5.WriteVector("/steps/" + name, *col);
  h5.WriteVector("/steps/counters",
                 {static_cast<double>(log.unconverged), static_cast<double>(log.max_inner),
                  static_cast<double>(log.halved_updates), static_cast<double>(log.total_inner),
                  static_cast<double>(log.evaluations_before + s.solver->residual_evaluations()),
                  static_cast<double>(log.factorisations_before + s.solver->factorisations()),
                  log.wall_before_s + wall_s});
  std::vector<double> times;
  for (const auto& f : snapshots.files) times.push_back(f.first);
  h5.WriteVector("/snapshots/times", times);
  h5.WriteScalar("/snapshots/next_s", snapshots.next_s);
  h5.Commit();
}

// The run as its checkpoint left it: the solver restored (Restore refuses another mesh), the
// series, the steps' log and the snapshots so far.
void ReadFlowRunCheckpoint(const std::string& path, FlowSetup& s, FlowRecord* record, StepLog* log,
                           SnapshotLog* snapshots) {
  const Hdf5Reader h5(path);
  s.solver->Restore(ReadFlowCheckpoint(h5, "/flow"));
  record->time = h5.Vector("/record/time");
  for (const auto& [name, cols] : RecordColumns(record))
    for (size_t k = 0; k < cols->size(); ++k) {
      (*cols)[k] = h5.Vector("/record/" + name + "_" + std::to_string(k));
      PANTO_CHECK((*cols)[k].size() == record->time.size(), path, ": /record/", name, "_", k,
                  " holds ", (*cols)[k].size(), " samples, /record/time ", record->time.size());
    }
  for (const auto& [name, col] : StepColumns(log)) {
    // A checkpoint from before flow.time.jump_growth has no such column: none were taken back.
    if (name == "jumps_taken_back" && !h5.Has("/steps/" + name)) {
      col->assign(record->time.empty() ? 0 : record->time.size() - 1, 0.0);
      continue;
    }
    *col = h5.Vector("/steps/" + name);
    PANTO_CHECK(col->size() + 1 == record->time.size(), path, ": /steps/", name, " holds ",
                col->size(), " steps, /record/time ", record->time.size(), " samples");
  }
  const std::vector<double> n = h5.Vector("/steps/counters");
  PANTO_CHECK(n.size() == 7, path, ": /steps/counters holds ", n.size(), " values, not 7");
  log->unconverged = static_cast<int>(n[0]);
  log->max_inner = static_cast<int>(n[1]);
  log->halved_updates = static_cast<int>(n[2]);
  log->total_inner = static_cast<long>(n[3]);
  log->evaluations_before = static_cast<long>(n[4]);
  log->factorisations_before = static_cast<long>(n[5]);
  log->wall_before_s = n[6];
  log->resumed_from_s = s.solver->time();
  for (double t : h5.Vector("/snapshots/times")) {
    char name[64];
    std::snprintf(name, sizeof name, "fields_%04zu.vtu", snapshots->files.size());
    snapshots->files.emplace_back(t, name);
  }
  snapshots->next_s = h5.Scalar("/snapshots/next_s");
}

const char* const kPartNames[3] = {"strip_support", "bracket", "panhead"};

void WriteFlowTables(const std::string& out_dir, const FlowSetup& s, const FlowRecord& r,
                     const StepLog& steps) {
  Table forces;
  forces.Add("time_s", r.time);
  const char* names[6] = {"_fx_pressure_n_per_m",
                          "_fy_pressure_n_per_m",
                          "_fx_viscous_n_per_m",
                          "_fy_viscous_n_per_m",
                          "_cd",
                          "_cl"};
  for (size_t g = 0; g < s.groups.size(); ++g)
    for (int k = 0; k < 6; ++k) forces.Add(s.groups[g] + names[k], r.force_cols[6 * g + k]);
  for (int k = 0; k < (s.panhead ? 3 : 0); ++k) {
    forces.Add(std::string("drag_") + kPartNames[k] + "_n", r.panhead_cols[2 * k]);
    forces.Add(std::string("lift_") + kPartNames[k] + "_n", r.panhead_cols[2 * k + 1]);
  }
  if (s.plunge >= 0) {
    forces.Add("plunge_z_m", r.plunge_cols[0]);
    forces.Add("plunge_w_mps", r.plunge_cols[1]);
  }
  if (!r.inflow_cols.empty()) {
    forces.Add("inflow_u_rel_mps", r.inflow_cols[0]);
    forces.Add("inflow_p_pa", r.inflow_cols[1]);
    forces.Add("inflow_rho_kgm3", r.inflow_cols[2]);
  }
  WriteCsvAtomic((fs::path(out_dir) / "forces.csv").string(), forces);
  if (!s.probes.empty()) {
    Table probe_table;
    probe_table.Add("time_s", r.time);
    for (size_t p = 0; p < s.probes.size(); ++p) {
      const std::string n = "probe" + std::to_string(p);
      probe_table.Add(n + "_p_pa", r.probe_cols[3 * p]);
      probe_table.Add(n + "_u_mps", r.probe_cols[3 * p + 1]);
      probe_table.Add(n + "_v_mps", r.probe_cols[3 * p + 2]);
    }
    WriteCsvAtomic((fs::path(out_dir) / "probes.csv").string(), probe_table);
  }
  Table table;
  table.Add("time_s", steps.t);
  table.Add("inner_iterations", steps.inner);
  table.Add("krylov_iterations", steps.krylov);
  table.Add("residual_drop", steps.drop);
  table.Add("residual_norm", steps.norm);               // at the start of the step
  table.Add("turbulence_drop", steps.turbulence_drop);  // nu~'s equation (0 when laminar)
  table.Add("converged", steps.converged);
  table.Add("jumps_taken_back", steps.jumps_taken_back);  // flow.time.jump_growth: 0, 1 or 2
  WriteCsvAtomic((fs::path(out_dir) / "steps.csv").string(), table);
}

// Steps the flow to its end time, recording every step, writing the VTU snapshots and, every
// flow.output.checkpoint_every_s, the checkpoint a killed run resumes from. `log`, `record` and
// `snapshots` hold what a resumed run had done (empty for a fresh one).
void Integrate(const FlowCase& c, FlowSetup& s, const TunnelFlow* tunnel,
               const std::string& out_dir, bool progress, FlowRecord* record, StepLog* log_out,
               SnapshotLog* snapshot_log) {
  const FlowCaseOptions& o = c.options;
  FlowSolver& solver = *s.solver;
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::pair<double, std::string>>& snapshots = snapshot_log->files;
  double& next_snapshot = snapshot_log->next_s;
  auto snapshot = [&] {
    char name[64];
    std::snprintf(name, sizeof name, "fields_%04zu.vtu", snapshots.size());
    WriteVtu((fs::path(out_dir) / name).string(), solver);
    snapshots.emplace_back(solver.time(), name);
  };
  StepLog& log = *log_out;
  const bool resumed = log.resumed_from_s >= 0;
  if (!resumed) {
    Record(s, o, tunnel, record);
    if (o.run.fields_every_s > 0) snapshot();
    next_snapshot = o.run.fields_every_s;
  }
  const double every = o.run.checkpoint_every_s;
  const std::string checkpoint = (fs::path(out_dir) / kFlowCheckpointFile).string();
  double next_checkpoint = every > 0 ? (std::floor(solver.time() / every + 1e-9) + 1) * every : 0;
  Progress bar("panto flow " + c.name, o.run.end_time_s, progress ? 2.0 : 1e300);
  std::vector<double> dz(kNumPanheadBodies, 0.0);
  const double end = o.run.end_time_s;
  while (solver.time() < end - 1e-9 * o.run.dt_s) {
    double dt = o.run.dt_s;
    if (s.options.time.scheme == TimeScheme::kExplicitRk3)
      dt = std::min(dt, solver.StableTimeStep(s.options.time.cfl));
    // Land exactly on the end time, without leaving a sliver of a step (nor splitting the last
    // step when the sum of the steps falls short of the end by round-off).
    if (solver.time() + 1.5 * dt > end && solver.time() + dt < end - 1e-9 * o.run.dt_s)
      dt = 0.5 * (end - solver.time());
    dt = std::min(dt, end - solver.time());
    StepReport r;
    if (s.motion) {
      dz[s.plunge] = s.amplitude * std::sin(s.omega * (solver.time() + dt));
      r = solver.Step(dt, s.motion->NodesAt(dz, solver.threads()));
    } else {
      r = solver.Step(dt);
    }
    if (r.failed) {
      log.failure = r.message;
      break;
    }
    log.t.push_back(r.time_s);
    log.inner.push_back(r.inner_iterations);
    log.krylov.push_back(r.krylov_iterations);
    log.drop.push_back(r.residual_drop);
    log.norm.push_back(r.initial_norm);
    log.turbulence_drop.push_back(r.turbulence_drop);
    log.converged.push_back(r.converged ? 1 : 0);
    log.jumps_taken_back.push_back(r.jumps_taken_back);
    log.unconverged += r.converged ? 0 : 1;
    log.halved_updates += r.halved_updates;
    log.total_inner += r.inner_iterations;
    log.max_inner = std::max(log.max_inner, r.inner_iterations);
    Record(s, o, tunnel, record);
    if (o.run.fields_every_s > 0 && solver.time() >= next_snapshot - 1e-9 * dt) {
      snapshot();
      next_snapshot += o.run.fields_every_s;
    }
    if (every > 0 && solver.time() >= next_checkpoint - 1e-9 * dt &&
        solver.time() < end - 1e-9 * o.run.dt_s) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      WriteFlowRunCheckpoint(checkpoint, c, s, *record, log, *snapshot_log, wall);
      while (next_checkpoint <= solver.time() + 1e-9 * dt) next_checkpoint += every;
    }
    char detail[128];
    std::snprintf(detail, sizeof detail, "t = %.4g s, inner %d", solver.time(), r.inner_iterations);
    bar.Update(solver.time(), detail);
  }
  bar.Finish();
  if (o.run.fields_every_s <= 0 || snapshots.back().first < solver.time()) snapshot();
  WritePvd((fs::path(out_dir) / "fields.pvd").string(), snapshots);
  WriteFieldsHdf5((fs::path(out_dir) / "fields.h5").string(), solver);
  // A finished run needs no checkpoint, and a failed one would fail again where it did.
  std::error_code ec;
  fs::remove(checkpoint, ec);
}

ForceStatistics ForceStatisticsOf(const std::vector<double>& x) {
  return {ComputeStatistics(x), BatchMeansStandardError(x)};
}

// The statistics of every recorded signal over the statistics window.
void SummarizeSignals(const FlowCaseOptions& o, const FlowSetup& s, const FlowRecord& rec,
                      FlowRunSummary* j) {
  const ReferenceOptions& ref = s.options.reference;
  const std::vector<double>& time = rec.time;
  size_t first = 0;
  while (first + 1 < time.size() && time[first] < o.run.statistics_start_s) ++first;
  auto window = [&](const std::vector<double>& x) {
    return std::vector<double>(x.begin() + static_cast<long>(first), x.end());
  };
  const std::vector<double> window_t = window(time);
  for (size_t g = 0; g < s.groups.size(); ++g) {
    const std::vector<double> cl = window(rec.force_cols[6 * g + 5]);
    const CrossingFrequencyEstimate f = EstimateCrossingFrequency(window_t, cl);
    const double to_strouhal = ref.length_m / ref.velocity_mps;
    j->groups.push_back({s.groups[g], ForceStatisticsOf(window(rec.force_cols[6 * g + 4])),
                         ForceStatisticsOf(cl), f.frequency_hz, f.frequency_hz * to_strouhal,
                         f.std_error_hz, f.std_error_hz * to_strouhal});
  }
  if (!s.panhead) return;
  j->panhead = true;
  j->strip_span_m = o.mesh.panhead.geometry.strip_span_m;
  j->bracket_span_m = o.mesh.panhead.geometry.bracket_span_m;
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> lift = window(rec.panhead_cols[2 * k + 1]);
    j->parts.push_back({kPartNames[k], ForceStatisticsOf(lift),
                        ForceStatisticsOf(window(rec.panhead_cols[2 * k])),
                        DominantFrequency(window_t, lift)});
  }
  if (s.plunge < 0) return;
  PlungeSummary p{o.motion.plunge_body, s.amplitude, o.motion.frequency_hz, {}, {}};
  // Aerodynamic damping of the plunge: c = -mean(F w) / mean(w^2), > 0 when the air takes
  // energy out of the motion. (The roof's force is not a panhead force: its plunge reports
  // the motion only.)
  if (s.plunge == kStripSupportBody || s.plunge == kBracketBody) {
    const std::vector<double> lift = window(rec.panhead_cols[2 * s.plunge + 1]);
    const std::vector<double> w = window(rec.plunge_cols[1]);
    double fw = 0, ww = 0;
    for (size_t k = 0; k < w.size(); ++k) fw += lift[k] * w[k], ww += w[k] * w[k];
    p.mean_power_w = fw / static_cast<double>(w.size());
    p.aero_damping_n_s_per_m = ww > 0 ? -fw / ww : 0.0;
  }
  j->plunge = p;
}

// The walls' first cells, the skin friction at the case's stations and the turbulence closure's
// eddy viscosity, from the final state.
void SummarizeWalls(const FlowCaseOptions& o, const FlowSetup& s, FlowRunSummary* j) {
  const FlowSolver& solver = *s.solver;
  const GasOptions& gas = s.options.gas;
  const Eigen::Matrix4Xd& w = solver.primitive();
  auto viscosity = [&](int c) {
    return gas.Viscosity(w(3, c) / (w(0, c) * gas.gas_constant_j_per_kg_k));
  };
  for (const std::string& group : o.boundary.wall) {
    WallLayerSummary wall{group, 0, 0};
    const std::vector<FlowSolver::FaceLoad> loads = solver.FaceLoads(group);
    for (const FlowSolver::FaceLoad& f : loads) {
      const int c = f.cell;
      const double tau = f.viscous.norm() / f.length, rho = w(0, c);
      const double y = std::abs((solver.mesh().cell_centroid(c) - f.centroid).dot(f.normal));
      const double y_plus = y * std::sqrt(tau / rho) * rho / viscosity(c);
      wall.y_plus_max = std::max(wall.y_plus_max, y_plus);
      wall.y_plus_mean += y_plus / static_cast<double>(loads.size());
    }
    j->walls.push_back(wall);
  }
  // Skin friction along x on the force groups: the shear of the faces either side of each
  // station, interpolated linearly between their centroids.
  const ReferenceOptions& ref = s.options.reference;
  const double q = 0.5 * ref.density_kg_m3 * ref.velocity_mps * ref.velocity_mps;
  std::vector<std::pair<double, double>> shear;  // (x, tau along the drag direction)
  for (const std::string& group : s.groups)
    for (const FlowSolver::FaceLoad& f : solver.FaceLoads(group))
      shear.emplace_back(f.centroid.x(), f.viscous.dot(s.drag_dir) / f.length);
  std::sort(shear.begin(), shear.end());
  for (double x : o.run.skin_friction_x_m) {
    const auto hi = std::lower_bound(shear.begin(), shear.end(), std::pair{x, -1e300});
    PANTO_ASSERT(hi != shear.begin() && hi != shear.end());  // checked by SetUp
    const auto lo = hi - 1;
    const double a = (x - lo->first) / (hi->first - lo->first);
    j->skin_friction.emplace_back(x, ((1 - a) * lo->second + a * hi->second) / q);
  }
  for (const FlowGroupSummary& g : j->groups) j->drag_coefficient += g.cd.stats.mean;
  // The eddy viscosity.
  if (!s.options.turbulence.active()) return;
  j->turbulence_model = NameOf(TurbulenceModelNames(), s.options.turbulence.model);
  const Mesh& mesh = solver.mesh();
  for (int c = 0; c < mesh.num_cells(); ++c)
    j->eddy_viscosity_ratio_max =
        std::max(j->eddy_viscosity_ratio_max, solver.eddy_viscosity()[c] / viscosity(c));
  double sum = 0;
  int n = 0;
  std::vector<std::string> entering = o.boundary.farfield;
  entering.insert(entering.end(), o.boundary.inflow.begin(), o.boundary.inflow.end());
  for (const std::string& group : entering) {
    const BoundaryGroup& g = mesh.groups()[mesh.FindGroup(group)];
    for (int f = g.first_face; f < g.end_face; ++f) {
      const Face& face = mesh.face(f);
      const Vec2 u(w(1, face.left), w(2, face.left));
      if (u.dot(face.normal) >= 0) continue;  // air leaving
      sum += solver.eddy_viscosity()[face.left] / viscosity(face.left);
      ++n;
    }
  }
  j->freestream_eddy_viscosity_ratio = n ? sum / n : 0.0;
}

FlowRunSummary Summarize(const FlowCase& c, const FlowSetup& s, const FlowRecord& rec,
                         const StepLog& log, const TunnelFlow* tunnel) {
  const FlowCaseOptions& o = c.options;
  const FlowSolver& solver = *s.solver;
  const Mesh& mesh = solver.mesh();
  const ReferenceOptions& ref = s.options.reference;
  FlowRunSummary j;
  j.id = {c.name, c.source, c.overrides};
  j.outcome = {log.failure.empty(), log.failure};
  j.cells = mesh.num_cells();
  j.triangles = mesh.num_triangles();
  j.quadrilaterals = mesh.num_quadrilaterals();
  j.faces = mesh.num_faces();
  j.mesh_description = mesh.Describe();
  j.reference_length_m = ref.length_m;
  j.reference_velocity_mps = ref.velocity_mps;
  j.reference_density_kg_m3 = ref.density_kg_m3;
  j.reference_sound_speed_mps = ref.sound_speed_mps;
  j.mach = ref.velocity_mps / ref.sound_speed_mps;
  j.reynolds = s.options.gas.viscous() ? ref.density_kg_m3 * ref.velocity_mps * ref.length_m /
                                             s.options.gas.Viscosity(o.freestream.temperature_k)
                                       : 0.0;
  j.time_scheme = NameOf(TimeSchemeNames(), s.options.time.scheme);
  j.end_time_s = solver.time();
  j.steps = log.t.size();
  const double steps = static_cast<double>(log.t.size());
  j.inner_iterations_mean = log.t.empty() ? 0.0 : static_cast<double>(log.total_inner) / steps;
  j.inner_iterations_max = log.max_inner;
  j.inner_solver = NameOf(InnerSolverNames(), s.options.time.inner_solver);
  double krylov_total = 0;
  for (double k : log.krylov) krylov_total += k;
  j.krylov_iterations_mean = log.t.empty() ? 0.0 : krylov_total / steps;
  j.residual_evaluations_per_step =
      log.t.empty()
          ? 0.0
          : static_cast<double>(log.evaluations_before + solver.residual_evaluations()) / steps;
  j.factorisations_per_step =
      log.t.empty()
          ? 0.0
          : static_cast<double>(log.factorisations_before + solver.factorisations()) / steps;
  j.resumed_from_s = log.resumed_from_s;
  j.steps_not_converged = log.unconverged;
  j.inner_updates_halved = log.halved_updates;
  j.jumps_taken_back = static_cast<int>(
      std::accumulate(log.jumps_taken_back.begin(), log.jumps_taken_back.end(), 0.0));
  j.threads = solver.threads();
  j.statistics_start_s = o.run.statistics_start_s;
  SummarizeSignals(o, s, rec, &j);
  SummarizeWalls(o, s, &j);
  if (!log.norm.empty()) {
    j.residual_norm_first = log.norm.front();
    j.residual_norm_last = log.norm.back();
  }
  if (tunnel) j.tunnel_time_offset_s = o.inflow.time_offset_s;
  return j;
}

}  // namespace

FlowRunResult RunFlowCase(const FlowCase& c, const std::string& out_dir, bool progress,
                          const TunnelFlow* tunnel, bool resume) {
  const FlowCaseOptions& o = c.options;
  const auto wall_start = std::chrono::steady_clock::now();
  const bool tunnel_fed = o.inflow.source == InflowSource::kTunnel;
  PANTO_CHECK(!tunnel_fed || tunnel,
              c.source + ": flow.inflow.source is tunnel, but no tunnel flow was built for it");
  if (!tunnel_fed) tunnel = nullptr;
  // Everything that can be refused is checked before the run directory is touched.
  FlowSetup s = SetUp(c, tunnel);
  FlowRecord record;
  record.force_cols.resize(s.groups.size() * 6);
  record.probe_cols.resize(s.probes.size() * 3);
  record.panhead_cols.resize(s.panhead ? 6 : 0);
  record.plunge_cols.resize(s.plunge >= 0 ? 2 : 0);
  record.inflow_cols.resize(tunnel ? 3 : 0);
  StepLog log;
  SnapshotLog snapshots;
  // A resumed run continues in the staging folder the killed one left (its snapshots are there).
  std::optional<StagedRunDirectory> dir;
  if (resume) {
    dir = StagedRunDirectory::Resume(out_dir, kFlowCheckpointFile);
    ReadFlowRunCheckpoint((fs::path(dir->path()) / kFlowCheckpointFile).string(), s, &record, &log,
                          &snapshots);
  } else {
    dir = StagedRunDirectory::Fresh(out_dir);
  }
  const std::string& stage = dir->path();
  WriteMshFile(s.mesh_data, (fs::path(stage) / "mesh.msh").string());
  Integrate(c, s, tunnel, stage, progress, &record, &log, &snapshots);
  WriteFlowTables(stage, s, record, log);

  FlowRunResult result;
  result.summary = Summarize(c, s, record, log, tunnel);
  result.summary.wall_time_s =
      log.wall_before_s +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  CloseRunDirectory(*dir, c.text, ToJson(result.summary));
  return result;
}

}  // namespace panto
