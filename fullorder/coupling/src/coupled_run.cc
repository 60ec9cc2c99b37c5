#include "panto/coupling/coupled_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/progress.h"
#include "panto/coupling/coupling_driver.h"
#include "panto/flow/cfd_aero.h"
#include "panto/flow/flow_case.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

constexpr int kStrip = static_cast<int>(AeroBody::kStripSupport);
constexpr int kBracket = static_cast<int>(AeroBody::kBracket);

// The interface motion: (z, w) of strip+support and of the bracket, z from the start. What a
// difference in it is measured against: 0.1 mm and 1 mm/s, well below the motion of a strip on
// a catenary (centimetres, tenths of a metre per second).
Eigen::VectorXd MotionScale() { return Eigen::Vector4d(1e-4, 1e-3, 1e-4, 1e-3); }

Eigen::VectorXd MotionOf(const AeroKinematics& k, const AeroKinematics& k0) {
  return Eigen::Vector4d(k.z_m[kStrip] - k0.z_m[kStrip], k.w_mps[kStrip],
                         k.z_m[kBracket] - k0.z_m[kBracket], k.w_mps[kBracket]);
}
AeroKinematics KinematicsOf(const Eigen::VectorXd& m) {
  AeroKinematics k;
  k.z_m[kStrip] = m(0);
  k.w_mps[kStrip] = m(1);
  k.z_m[kBracket] = m(2);
  k.w_mps[kBracket] = m(3);
  return k;
}

// The loads the pantograph feels over a window: linear in time between the forces at its ends.
class WindowLoads final : public AeroLoadModel {
 public:
  std::string name() const override { return "cfd"; }
  void Set(double t0, double t1, const Eigen::VectorXd& f0, const Eigen::VectorXd& f1) {
    t0_ = t0, t1_ = t1, f0_ = f0, f1_ = f1;
  }
  AeroForces Evaluate(double t_s, double, const AeroKinematics&,
                      const InflowState&) const override {
    const double s = t1_ > t0_ ? std::clamp((t_s - t0_) / (t1_ - t0_), 0.0, 1.0) : 1.0;
    AeroForces f;
    f.lift_n[kStrip] = f0_(0) + s * (f1_(0) - f0_(0));
    f.lift_n[kBracket] = f0_(1) + s * (f1_(1) - f0_(1));
    return f;
  }

 private:
  double t0_ = 0, t1_ = 0;
  Eigen::VectorXd f0_ = Eigen::Vector2d::Zero(), f1_ = Eigen::Vector2d::Zero();
};

// The flow partition: motion in, lift on strip+support and bracket out.
class FlowPartition final : public CoupledPartition {
 public:
  FlowPartition(flow::CfdAeroLoads* cfd, const PassageModels& m, const PassageOptions& o)
      : cfd_(cfd), m_(m), o_(o), roof0_(m.base->At(0.0, o.start_position_m)) {}

  Eigen::VectorXd AcceptedOutput() const override { return accepted_; }
  Eigen::VectorXd Advance(double t0, double t1, const Eigen::VectorXd& m0,
                          const Eigen::VectorXd& m1) override {
    AeroWindow w;
    w.t_begin_s = t0;
    w.t_end_s = t1;
    w.begin = KinematicsOf(m0);
    w.end = KinematicsOf(m1);
    const RoofMotion r0 = Roof(t0), r1 = Roof(t1);
    w.roof_z_begin_m = r0.z_m - roof0_.z_m;
    w.roof_z_end_m = r1.z_m - roof0_.z_m;
    w.roof_w_begin_mps = r0.w_mps;
    w.roof_w_end_mps = r1.w_mps;
    w.inflow_begin = m_.inflow->InflowAt(t0);
    w.inflow_end = m_.inflow->InflowAt(t1);
    const AeroForces f = cfd_->Advance(w);
    current_ = Eigen::Vector2d(f.lift_n[kStrip], f.lift_n[kBracket]);
    window_ = w;
    return current_;
  }
  void Accept() override {
    cfd_->Accept();
    accepted_ = current_;
    accepted_window_ = window_;
  }
  void set_accepted(const Eigen::VectorXd& f) { accepted_ = current_ = f; }
  const AeroWindow& accepted_window() const { return accepted_window_; }

 private:
  RoofMotion Roof(double t) const { return m_.base->At(t, o_.start_position_m + o_.speed_mps * t); }

  flow::CfdAeroLoads* cfd_;
  const PassageModels& m_;
  const PassageOptions& o_;
  RoofMotion roof0_;
  Eigen::VectorXd accepted_ = Eigen::Vector2d::Zero(), current_ = Eigen::Vector2d::Zero();
  AeroWindow window_, accepted_window_;
};

// The pantograph partition: lift in (linear over the window), motion out.
class PantographPartition final : public CoupledPartition {
 public:
  PantographPartition(PassageIntegrator* integrator, WindowLoads* loads)
      : integrator_(integrator),
        loads_(loads),
        k0_(integrator->Kinematics()),
        accepted_cp_(integrator->Save()) {
    accepted_ = current_ = MotionOf(k0_, k0_);
  }
  Eigen::VectorXd AcceptedOutput() const override { return accepted_; }
  Eigen::VectorXd Advance(double t0, double t1, const Eigen::VectorXd& f0,
                          const Eigen::VectorXd& f1) override {
    integrator_->Restore(accepted_cp_);
    loads_->Set(t0, t1, f0, f1);
    if (!integrator_->AdvanceTo(t1))
      throw Error("the pantograph's integrator failed at t = " + FormatReal(integrator_->time()) +
                  " s: " + integrator_->Summary().message);
    current_ = MotionOf(integrator_->Kinematics(), k0_);
    return current_;
  }
  void Accept() override {
    accepted_cp_ = integrator_->Save();
    accepted_ = current_;
  }
  // Back to the accepted state (after a failed window: the series ends there).
  void Rewind() { integrator_->Restore(accepted_cp_); }
  const PassageIntegrator::Checkpoint& accepted_checkpoint() const { return accepted_cp_; }
  void set_accepted(const PassageIntegrator::Checkpoint& cp, const Eigen::VectorXd& motion) {
    accepted_cp_ = cp;
    accepted_ = current_ = motion;
    integrator_->Restore(cp);
  }

 private:
  PassageIntegrator* integrator_;
  WindowLoads* loads_;
  AeroKinematics k0_;
  PassageIntegrator::Checkpoint accepted_cp_;
  Eigen::VectorXd accepted_, current_;
};

// ---- checkpoint.h5

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
std::vector<double> Flat(const Eigen::Matrix4Xd& m) { return {m.data(), m.data() + m.size()}; }
Eigen::Matrix4Xd Matrix4(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::Matrix4Xd>(v.data(), 4, static_cast<Eigen::Index>(v.size() / 4));
}
// A list of equally long vectors as one flat vector and a count.
void WriteColumns(Hdf5Writer& h5, const std::string& name,
                  const std::vector<Eigen::VectorXd>& cols) {
  std::vector<double> flat;
  for (const auto& c : cols) flat.insert(flat.end(), c.data(), c.data() + c.size());
  h5.WriteVector(name, flat);
  h5.WriteVector(name + "_count", {static_cast<double>(cols.size())});
}
std::vector<Eigen::VectorXd> ReadColumns(const std::string& path, const std::string& name) {
  const std::vector<double> flat = ReadHdf5Vector(path, name);
  const size_t count = static_cast<size_t>(ReadHdf5Vector(path, name + "_count").at(0));
  std::vector<Eigen::VectorXd> cols;
  if (count == 0) return cols;
  const size_t n = flat.size() / count;
  for (size_t i = 0; i < count; ++i)
    cols.push_back(
        Eigen::Map<const Eigen::VectorXd>(flat.data() + i * n, static_cast<Eigen::Index>(n)));
  return cols;
}
double Scalar(const std::string& path, const std::string& name) {
  const auto v = ReadHdf5Vector(path, name);
  PANTO_CHECK(v.size() == 1, path, ": ", name, " is not one value");
  return v[0];
}

// The columns of a passage series by name (both directions of the checkpoint).
std::vector<std::pair<std::string, std::vector<double>*>> SeriesColumns(PassageSeries& s) {
  return {{"time_s", &s.time_s},
          {"position_m", &s.position_m},
          {"contact_force_n", &s.contact_force_n},
          {"in_contact", &s.in_contact},
          {"strip_displacement_m", &s.strip_displacement_m},
          {"strip_velocity_mps", &s.strip_velocity_mps},
          {"strip_acceleration_mps2", &s.strip_acceleration_mps2},
          {"lift_strip_support_n", &s.lift_n[kStrip]},
          {"lift_bracket_n", &s.lift_n[kBracket]},
          {"lift_arms_n", &s.lift_n[static_cast<int>(AeroBody::kArms)]},
          {"lift_panhead_n", &s.lift_panhead_n},
          {"u_rel_mps", &s.u_rel_mps},
          {"p_pa", &s.p_pa},
          {"rho_kgm3", &s.rho_kgm3},
          {"roof_displacement_m", &s.roof_displacement_m},
          {"roof_velocity_mps", &s.roof_velocity_mps},
          {"state", &s.state}};
}

struct CoupledState {
  long window = 0;  // windows done
  Eigen::VectorXd initial_forces;
  flow::CfdAeroLoads* cfd;
  FlowPartition* flow;
  PantographPartition* pantograph;
  CouplingDriver* driver;
  PassageSeries* series;
  SnapshotSet* snapshots;
  PassageIntegrator* integrator;
};

void WriteCheckpoint(const std::string& path, const Case& c, const CoupledState& s, double t) {
  Hdf5Writer h5(path);
  // The case file by its absolute path: --resume may run from another working directory.
  std::error_code ec;
  const bool is_file = fs::is_regular_file(c.source, ec);
  h5.WriteString("/meta/case_source", is_file ? fs::absolute(c.source).string() : c.source);
  h5.WriteString("/meta/case_text", c.text);
  h5.WriteString("/meta/case_overrides", JoinLines(c.overrides));
  h5.WriteVector("/meta/time_s", {t});
  h5.WriteVector("/meta/window", {static_cast<double>(s.window)});
  h5.WriteVector("/meta/initial_forces", ToVector(s.initial_forces));
  // The flow.
  const flow::FlowSolver::Checkpoint& f = s.cfd->accepted();
  h5.WriteVector("/flow/u", Flat(f.u));
  h5.WriteVector("/flow/u_n", Flat(f.u_n));
  h5.WriteVector("/flow/u_nm1", Flat(f.u_nm1));
  h5.WriteVector("/flow/scalars", {f.time_s, f.dt_previous, static_cast<double>(f.steps_taken),
                                   f.moving ? 1.0 : 0.0, static_cast<double>(s.cfd->steps()),
                                   static_cast<double>(s.cfd->steps_not_converged())});
  std::vector<double> nodes;
  for (const auto& p : f.nodes) nodes.insert(nodes.end(), {p.x(), p.y()});
  h5.WriteVector("/flow/nodes", nodes);
  h5.WriteVector("/flow/swept_previous", f.swept_previous);
  h5.WriteVector("/flow/area_n", f.area_n);
  h5.WriteVector("/flow/area_nm1", f.area_nm1);
  h5.WriteVector("/flow/incoming", f.incoming);
  h5.WriteVector("/flow/accepted_forces", ToVector(s.flow->AcceptedOutput()));
  // The pantograph.
  const PassageIntegrator::Checkpoint& p = s.pantograph->accepted_checkpoint();
  h5.WriteVector("/passage/y", p.y);
  h5.WriteVector("/passage/scalars",
                 {p.t_s, p.in_contact ? 1.0 : 0.0, p.damped ? 1.0 : 0.0, p.t_kink_s,
                  static_cast<double>(p.samples), static_cast<double>(p.events),
                  static_cast<double>(p.contact_losses), static_cast<double>(p.contact_regains),
                  static_cast<double>(p.damping_switches), static_cast<double>(p.kink_restarts)});
  h5.WriteVector("/passage/accepted_motion", ToVector(s.pantograph->AcceptedOutput()));
  std::vector<double> ek, et, er;
  for (const ContactEvent& e : s.integrator->Summary().events) {
    ek.push_back(static_cast<double>(e.kind));
    et.push_back(e.t_s);
    er.push_back(e.r_m);
  }
  h5.WriteVector("/passage/event_kind", ek);
  h5.WriteVector("/passage/event_t", et);
  h5.WriteVector("/passage/event_r", er);
  for (auto& [name, column] : SeriesColumns(*s.series)) h5.WriteVector("/series/" + name, *column);
  // The driver.
  const CouplingDriver::State d = s.driver->state();
  h5.WriteVector("/driver/motion_previous", ToVector(d.motion_previous));
  h5.WriteVector("/driver/force_previous", ToVector(d.force_previous));
  const CouplingCounters& k = d.counters;
  h5.WriteVector("/driver/scalars",
                 {d.has_previous ? 1.0 : 0.0, static_cast<double>(k.windows),
                  static_cast<double>(k.iterations), static_cast<double>(k.max_iterations),
                  static_cast<double>(k.windows_at_cap), k.max_residual, d.accelerator.omega,
                  static_cast<double>(d.accelerator.iteration), d.accelerator.has_last ? 1.0 : 0.0,
                  static_cast<double>(d.accelerator.old_v.size())});
  h5.WriteVector("/driver/capped_window_ends_s", k.capped_window_ends_s);
  h5.WriteVector("/driver/last_r", ToVector(d.accelerator.last_r));
  h5.WriteVector("/driver/last_h", ToVector(d.accelerator.last_h));
  WriteColumns(h5, "/driver/window_v", d.accelerator.window_v);
  WriteColumns(h5, "/driver/window_w", d.accelerator.window_w);
  for (size_t i = 0; i < d.accelerator.old_v.size(); ++i) {
    WriteColumns(h5, "/driver/old_v" + std::to_string(i), d.accelerator.old_v[i]);
    WriteColumns(h5, "/driver/old_w" + std::to_string(i), d.accelerator.old_w[i]);
  }
  // The snapshots so far.
  const SnapshotSet& snap = *s.snapshots;
  h5.WriteVector("/snapshots/time", snap.time_s);
  std::vector<std::string> in_names, out_names;
  for (const auto& [name, v] : snap.inputs) {
    h5.WriteVector("/snapshots/inputs/" + name, v);
    in_names.push_back(name);
  }
  for (const auto& [name, v] : snap.outputs) {
    h5.WriteVector("/snapshots/outputs/" + name, v);
    out_names.push_back(name);
  }
  h5.WriteString("/snapshots/input_names", JoinLines(in_names));
  h5.WriteString("/snapshots/output_names", JoinLines(out_names));
  h5.WriteVector("/snapshots/field_time", snap.field_time_s);
  std::vector<double> fields;
  for (const auto& row : snap.fields) fields.insert(fields.end(), row.begin(), row.end());
  h5.WriteVector("/snapshots/fields", fields);
  h5.Commit();
}

void ReadCheckpoint(const std::string& path, CoupledState* s) {
  const auto u = ReadHdf5Vector(path, "/flow/u");
  flow::FlowSolver::Checkpoint f;
  f.u = Matrix4(u);
  f.u_n = Matrix4(ReadHdf5Vector(path, "/flow/u_n"));
  f.u_nm1 = Matrix4(ReadHdf5Vector(path, "/flow/u_nm1"));
  const auto fs_ = ReadHdf5Vector(path, "/flow/scalars");
  PANTO_CHECK(fs_.size() == 6, path, ": /flow/scalars has ", fs_.size(), " values, not 6");
  f.time_s = fs_[0];
  f.dt_previous = fs_[1];
  f.steps_taken = static_cast<int>(fs_[2]);
  f.moving = fs_[3] != 0.0;
  const auto nodes = ReadHdf5Vector(path, "/flow/nodes");
  for (size_t i = 0; i + 1 < nodes.size(); i += 2) f.nodes.emplace_back(nodes[i], nodes[i + 1]);
  f.swept_previous = ReadHdf5Vector(path, "/flow/swept_previous");
  f.area_n = ReadHdf5Vector(path, "/flow/area_n");
  f.area_nm1 = ReadHdf5Vector(path, "/flow/area_nm1");
  f.incoming = ReadHdf5Vector(path, "/flow/incoming");
  s->cfd->RestoreAccepted(f, static_cast<long>(fs_[4]), static_cast<long>(fs_[5]));
  s->flow->set_accepted(ToEigen(ReadHdf5Vector(path, "/flow/accepted_forces")));

  for (auto& [name, column] : SeriesColumns(*s->series))
    *column = ReadHdf5Vector(path, "/series/" + name);
  const auto ps = ReadHdf5Vector(path, "/passage/scalars");
  PANTO_CHECK(ps.size() == 10, path, ": /passage/scalars has ", ps.size(), " values, not 10");
  PassageIntegrator::Checkpoint p;
  p.y = ReadHdf5Vector(path, "/passage/y");
  p.t_s = ps[0];
  p.in_contact = ps[1] != 0;
  p.damped = ps[2] != 0;
  p.t_kink_s = ps[3];
  p.samples = static_cast<size_t>(ps[4]);
  p.events = static_cast<size_t>(ps[5]);
  p.contact_losses = static_cast<long>(ps[6]);
  p.contact_regains = static_cast<long>(ps[7]);
  p.damping_switches = static_cast<long>(ps[8]);
  p.kink_restarts = static_cast<long>(ps[9]);
  const auto ek = ReadHdf5Vector(path, "/passage/event_kind");
  const auto et = ReadHdf5Vector(path, "/passage/event_t");
  const auto er = ReadHdf5Vector(path, "/passage/event_r");
  std::vector<ContactEvent> events;
  for (size_t i = 0; i < ek.size(); ++i)
    events.push_back({static_cast<ContactEvent::Kind>(static_cast<int>(ek[i])), et[i], er[i]});
  s->integrator->SetEvents(std::move(events));
  s->pantograph->set_accepted(p, ToEigen(ReadHdf5Vector(path, "/passage/accepted_motion")));

  CouplingDriver::State d;
  d.motion_previous = ToEigen(ReadHdf5Vector(path, "/driver/motion_previous"));
  d.force_previous = ToEigen(ReadHdf5Vector(path, "/driver/force_previous"));
  const auto ds = ReadHdf5Vector(path, "/driver/scalars");
  PANTO_CHECK(ds.size() == 10, path, ": /driver/scalars has ", ds.size(), " values, not 10");
  d.has_previous = ds[0] != 0;
  d.counters.windows = static_cast<long>(ds[1]);
  d.counters.iterations = static_cast<long>(ds[2]);
  d.counters.max_iterations = static_cast<int>(ds[3]);
  d.counters.windows_at_cap = static_cast<long>(ds[4]);
  d.counters.max_residual = ds[5];
  d.accelerator.omega = ds[6];
  d.accelerator.iteration = static_cast<int>(ds[7]);
  d.accelerator.has_last = ds[8] != 0;
  d.counters.capped_window_ends_s = ReadHdf5Vector(path, "/driver/capped_window_ends_s");
  d.accelerator.last_r = ToEigen(ReadHdf5Vector(path, "/driver/last_r"));
  d.accelerator.last_h = ToEigen(ReadHdf5Vector(path, "/driver/last_h"));
  d.accelerator.window_v = ReadColumns(path, "/driver/window_v");
  d.accelerator.window_w = ReadColumns(path, "/driver/window_w");
  for (int i = 0; i < static_cast<int>(ds[9]); ++i) {
    d.accelerator.old_v.push_back(ReadColumns(path, "/driver/old_v" + std::to_string(i)));
    d.accelerator.old_w.push_back(ReadColumns(path, "/driver/old_w" + std::to_string(i)));
  }
  s->driver->set_state(d);
  s->window = static_cast<long>(Scalar(path, "/meta/window"));

  SnapshotSet& snap = *s->snapshots;
  snap.time_s = ReadHdf5Vector(path, "/snapshots/time");
  for (const auto& name : SplitLines(ReadHdf5String(path, "/snapshots/input_names")))
    snap.inputs[name] = ReadHdf5Vector(path, "/snapshots/inputs/" + name);
  for (const auto& name : SplitLines(ReadHdf5String(path, "/snapshots/output_names")))
    snap.outputs[name] = ReadHdf5Vector(path, "/snapshots/outputs/" + name);
  snap.field_time_s = ReadHdf5Vector(path, "/snapshots/field_time");
  const auto fields = ReadHdf5Vector(path, "/snapshots/fields");
  snap.fields.clear();
  if (!snap.field_time_s.empty()) {
    const size_t width = fields.size() / snap.field_time_s.size();
    for (size_t r = 0; r < snap.field_time_s.size(); ++r)
      snap.fields.emplace_back(fields.begin() + static_cast<std::ptrdiff_t>(r * width),
                               fields.begin() + static_cast<std::ptrdiff_t>((r + 1) * width));
  }
}

}  // namespace

flow::FlowCaseOptions CoupledFlowOptions(const Case& c, const InflowState& inflow0) {
  const CouplingCaseOptions& o = c.options.coupling;
  flow::FlowCaseOptions f;
  try {
    f = flow::LoadFlowCase(o.flow_case, o.flow_overrides).options;
  } catch (const Error& e) {
    throw Error(c.source + ": coupling.flow_case: " + e.what());
  }
  PANTO_CHECK(
      f.mesh.source == flow::MeshSource::kPanhead || f.mesh.source == flow::MeshSource::kFile,
      c.source, ": coupling.flow_case ", o.flow_case, " has no panhead mesh");
  PANTO_CHECK(f.run.dt_s <= o.driver.window_s * (1 + 1e-9), c.source,
              ": coupling.window_s = ", FormatReal(o.driver.window_s),
              " is shorter than the flow step flow.time.dt_s = ", FormatReal(f.run.dt_s), " of ",
              o.flow_case);
  PANTO_CHECK(f.flow.time.scheme == flow::TimeScheme::kDualTimeBdf2, c.source,
              ": coupling.flow_case ", o.flow_case,
              ": the moving panhead needs flow.time.scheme = bdf2_dual_time");
  f.freestream.velocity_mps = inflow0.u_rel_mps;
  f.freestream.pressure_pa = inflow0.p_pa;
  f.freestream.temperature_k =
      inflow0.p_pa / (inflow0.rho_kgm3 * f.flow.gas.gas_constant_j_per_kg_k);
  return f;
}

namespace {

void AppendSnapshot(SnapshotSet* snap, const AeroWindow& w, const flow::CfdAeroLoads& cfd,
                    int fields_every, long window) {
  const flow::PanheadForces& f = cfd.forces();
  snap->Append(w.t_end_s,
               {{"u_rel_mps", w.inflow_end.u_rel_mps},
                {"p_pa", w.inflow_end.p_pa},
                {"rho_kgm3", w.inflow_end.rho_kgm3},
                {"z_strip_support_m", w.end.z_m[kStrip]},
                {"w_strip_support_mps", w.end.w_mps[kStrip]},
                {"z_bracket_m", w.end.z_m[kBracket]},
                {"w_bracket_mps", w.end.w_mps[kBracket]},
                {"z_roof_m", w.roof_z_end_m},
                {"w_roof_mps", w.roof_w_end_mps}},
               {{"lift_strip_support_n", f.strip_support.y()},
                {"drag_strip_support_n", f.strip_support.x()},
                {"lift_bracket_n", f.bracket.y()},
                {"drag_bracket_n", f.bracket.x()},
                {"lift_panhead_n", f.panhead().y()},
                {"drag_panhead_n", f.panhead().x()}});
  if (fields_every > 0 && window % fields_every == 0) {
    const Eigen::Matrix4Xd& u = cfd.solver().conservative();
    snap->field_time_s.push_back(w.t_end_s);
    snap->fields.emplace_back(u.data(), u.data() + u.size());
  }
}

}  // namespace

CheckpointCase ReadCheckpointCase(const std::string& dir) {
  const std::string path = (fs::path(dir) / "checkpoint.h5").string();
  PANTO_CHECK(fs::exists(path), "--resume ", dir,
              ": no checkpoint.h5 there (the run wrote none, "
              "or coupling.checkpoint_every is 0)");
  CheckpointCase c;
  c.source = ReadHdf5String(path, "/meta/case_source");
  c.text = ReadHdf5String(path, "/meta/case_text");
  c.overrides = SplitLines(ReadHdf5String(path, "/meta/case_overrides"));
  c.time_s = Scalar(path, "/meta/time_s");
  return c;
}

CoupledPassageResult RunCoupledPassage(const Case& c, const PassageModels& models,
                                       const PassageOptions& options, PassageSeries* series,
                                       const std::string& checkpoint_dir, bool resume,
                                       bool progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const CouplingCaseOptions& co = c.options.coupling;
  const InflowState inflow0 = models.inflow->InflowAt(0.0);
  const flow::FlowCaseOptions flow_options = CoupledFlowOptions(c, inflow0);
  const std::string checkpoint_path =
      checkpoint_dir.empty() ? "" : (fs::path(checkpoint_dir) / "checkpoint.h5").string();
  PANTO_CHECK(!resume || fs::exists(checkpoint_path), "--resume: no ", checkpoint_path);

  CoupledPassageResult result;
  // The flow, past its impulsive start with the bodies fixed.
  flow::CfdAeroLoads cfd(flow_options, -co.warmup_s, inflow0);
  Eigen::VectorXd f0(2);
  double warmup_wall_s = 0;
  if (resume) {
    f0 = ToEigen(ReadHdf5Vector(checkpoint_path, "/meta/initial_forces"));
  } else if (co.warmup_s > 0) {
    const auto warmup_start = std::chrono::steady_clock::now();
    AeroWindow w;
    w.t_begin_s = -co.warmup_s;
    w.t_end_s = 0.0;
    w.inflow_begin = w.inflow_end = inflow0;
    const AeroForces f = cfd.Advance(w);
    cfd.Accept();
    f0 << f.lift_n[kStrip], f.lift_n[kBracket];
    warmup_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - warmup_start).count();
  } else {
    f0.setZero();
  }
  // The pantograph, in static equilibrium under those forces.
  WindowLoads loads;
  loads.Set(0.0, 0.0, f0, f0);
  PassageModels pm = models;
  pm.aero = &loads;
  PassageIntegrator integrator(pm, options, series);
  FlowPartition flow(&cfd, pm, options);
  flow.set_accepted(f0);
  PantographPartition pantograph(&integrator, &loads);
  CouplingDriver driver(&flow, &pantograph, MotionScale(), co.driver);

  SnapshotSet& snap = result.snapshots;
  CoupledState state{0, f0, &cfd, &flow, &pantograph, &driver, series, &snap, &integrator};
  if (resume) {
    ReadCheckpoint(checkpoint_path, &state);
    result.resumed = true;
    result.resumed_from_s = integrator.time();
  }

  const double t_end = integrator.end_time();
  const double window = co.driver.window_s;
  const long windows = static_cast<long>(std::ceil(t_end / window - 1e-9));
  const long first_window = state.window;
  Progress line("panto run", t_end);
  std::string failure;
  for (long n = state.window; n < windows; ++n) {
    const double t0 = static_cast<double>(n) * window;
    const double t1 = n + 1 == windows ? t_end : static_cast<double>(n + 1) * window;
    try {
      driver.Advance(t0, t1);
    } catch (const Error& e) {
      failure = "window [" + FormatReal(t0) + ", " + FormatReal(t1) + "] s: " + e.what();
      pantograph.Rewind();  // the series ends at the last accepted window
      break;
    }
    state.window = n + 1;
    AppendSnapshot(&snap, flow.accepted_window(), cfd, co.fields_every, n + 1);
    if (!checkpoint_path.empty() && co.checkpoint_every > 0 &&
        state.window % co.checkpoint_every == 0 && state.window < windows)
      WriteCheckpoint(checkpoint_path, c, state, t1);
    if (progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      char detail[160];
      std::snprintf(detail, sizeof detail,
                    "x = %.1f m, t = %.4f s, %.1f windows/s, %.2f iterations/window",
                    options.start_position_m + options.speed_mps * t1, t1,
                    static_cast<double>(n + 1 - first_window) / std::max(elapsed, 1e-9),
                    driver.counters().mean_iterations());
      line.Update(t1, detail);
    }
  }
  line.Finish();

  result.passage = integrator.Summary();
  if (!failure.empty()) {
    result.passage.termination = PassageSummary::Termination::kFailure;
    result.passage.message = failure;
  }
  result.passage.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const CouplingCounters& k = driver.counters();
  result.coupling = {
      {"mode", NameOf(CouplingModeNames(), co.driver.mode)},
      {"acceleration", NameOf(AccelerationNames(), co.driver.acceleration.kind)},
      {"predictor", NameOf(CouplingPredictorNames(), co.driver.predictor)},
      {"window_s", window},
      {"tolerance", co.driver.tolerance},
      {"max_iterations_allowed", co.driver.max_iterations},
      {"windows", k.windows},
      {"iterations", k.iterations},
      {"mean_iterations", k.mean_iterations()},
      {"max_iterations", k.max_iterations},
      {"windows_at_cap", k.windows_at_cap},
      {"capped_window_ends_s", k.capped_window_ends_s},
      {"max_residual_at_cap", k.max_residual},
      {"flow_case", co.flow_case},
      {"flow_cells", cfd.solver().mesh().num_cells()},
      {"flow_dt_s", flow_options.run.dt_s},
      {"flow_steps", cfd.steps()},
      {"flow_steps_not_converged", cfd.steps_not_converged()},
      {"flow_residual_evaluations", cfd.solver().residual_evaluations()},
      {"flow_halved_updates", cfd.halved_updates()},
      {"warmup_s", co.warmup_s},
      {"warmup_wall_s", warmup_wall_s},
      {"initial_lift_n", {f0(0), f0(1)}},
      {"resumed_from_s", result.resumed ? nlohmann::json(result.resumed_from_s) : nlohmann::json()},
      {"windows_per_s", static_cast<double>(state.window - first_window) /
                            std::max(result.passage.wall_time_s, 1e-9)},
      {"integrator_steps", result.passage.integrator.steps},
      {"contact_losses", result.passage.contact_losses},
      {"contact_regains", result.passage.contact_regains}};

  snap.case_yaml = c.text;
  snap.case_name = c.name;
  snap.code_version = PANTO_VERSION;
  const CaseOptions& o = c.options;
  snap.parameters = {{"speed_mps", o.run.speed_mps},
                     {"distance_m", o.run.distance_m},
                     {"start_position_m", o.run.start_position_m},
                     {"in_tunnel", o.run.inflow == InflowKind::kTunnel ? 1.0 : 0.0},
                     {"tunnel_length_m", o.tunnel.length_m},
                     {"tunnel_area_m2", o.tunnel.area_m2},
                     {"tunnel_entrance_m", o.tunnel.entrance_position_m},
                     {"train_length_m", o.train.length_m},
                     {"train_area_m2", o.train.area_m2},
                     {"window_s", window},
                     {"flow_dt_s", flow_options.run.dt_s}};
  if (co.fields_every > 0) {
    const flow::Mesh& mesh = cfd.solver().mesh();
    for (int i = 0; i < mesh.num_nodes(); ++i)
      snap.mesh_nodes.insert(snap.mesh_nodes.end(), {mesh.nodes()[i].x(), mesh.nodes()[i].y()});
    snap.mesh_cells.assign(4 * static_cast<size_t>(mesh.num_cells()), -1);
    for (int cell = 0; cell < mesh.num_cells(); ++cell)
      for (int j = 0; j < mesh.cell_node_count(cell); ++j)
        snap.mesh_cells[4 * cell + j] = mesh.cell_nodes_begin(cell)[j];
  }
  return result;
}

}  // namespace panto
