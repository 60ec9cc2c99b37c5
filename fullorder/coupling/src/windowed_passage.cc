#include "panto/coupling/windowed_passage.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/progress.h"
#include "state_io.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

using state_io::ToEigen;
using state_io::ToVector;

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
// The interface forces: the lift on strip+support and on the bracket.
Eigen::VectorXd ForcesOf(const AeroForces& f) {
  return Eigen::Vector2d(f.lift_n[kStrip], f.lift_n[kBracket]);
}

// The loads the pantograph feels over a window: linear in time between the forces at its ends.
class WindowLoads final : public AeroLoadModel {
 public:
  explicit WindowLoads(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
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
  std::string name_;
  double t0_ = 0, t1_ = 0;
  Eigen::VectorXd f0_ = Eigen::Vector2d::Zero(), f1_ = Eigen::Vector2d::Zero();
};

// The aerodynamic partition: motion in, lift on strip+support and bracket out.
class AeroPartition final : public CoupledPartition {
 public:
  AeroPartition(WindowedAeroLoadModel* model, const PassageModels& m, const PassageOptions& o)
      : model_(model), m_(m), o_(o), roof0_(m.base->At(0.0, o.start_position_m)) {}

  Eigen::VectorXd AcceptedOutput() const override { return accepted_; }
  ModelStatus Advance(double t0, double t1, const Eigen::VectorXd& m0, const Eigen::VectorXd& m1,
                      Eigen::VectorXd* output) override {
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
    AeroForces f;
    const ModelStatus status = model_->Advance(w, &f);
    if (!status.ok) return status;
    current_ = ForcesOf(f);
    window_ = w;
    *output = current_;
    return status;
  }
  void Accept() override {
    model_->Accept();
    accepted_ = current_;
    accepted_window_ = window_;
  }
  void set_accepted(const Eigen::VectorXd& f) { accepted_ = current_ = f; }
  const AeroWindow& accepted_window() const { return accepted_window_; }

 private:
  RoofMotion Roof(double t) const { return m_.base->At(t, o_.start_position_m + o_.speed_mps * t); }

  WindowedAeroLoadModel* model_;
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
  ModelStatus Advance(double t0, double t1, const Eigen::VectorXd& f0, const Eigen::VectorXd& f1,
                      Eigen::VectorXd* output) override {
    integrator_->Restore(accepted_cp_);
    loads_->Set(t0, t1, f0, f1);
    if (!integrator_->AdvanceTo(t1))
      return ModelStatus::Failure(
          "the integrator failed at t = " + FormatReal(integrator_->time()) +
          " s: " + integrator_->Summary().message);
    current_ = MotionOf(integrator_->Kinematics(), k0_);
    *output = current_;
    return ModelStatus::Success();
  }
  void Accept() override {
    accepted_cp_ = integrator_->Save();
    accepted_ = current_;
  }
  // Back to the accepted state (after a failed window: the series ends there).
  void Rewind() { integrator_->Restore(accepted_cp_); }
  const PassageIntegrator::Checkpoint& accepted_checkpoint() const { return accepted_cp_; }
  // The accepted state of a checkpoint the integrator has been restored to.
  void set_accepted(const PassageIntegrator::Checkpoint& cp, const Eigen::VectorXd& motion) {
    accepted_cp_ = cp;
    accepted_ = current_ = motion;
  }

 private:
  PassageIntegrator* integrator_;
  WindowLoads* loads_;
  AeroKinematics k0_;
  PassageIntegrator::Checkpoint accepted_cp_;
  Eigen::VectorXd accepted_, current_;
};

// Everything a window loop advances, and what a checkpoint holds of it.
struct Coupled {
  WindowedAeroLoadModel* model;
  AeroPartition* aero;
  PantographPartition* pantograph;
  PassageIntegrator* integrator;
  CouplingDriver* driver;
  PassageSeries* series;
  SnapshotSet* snapshots;
  long window = 0;  // windows done
  AeroForces initial_forces;
};

void WriteCheckpoint(const WindowedPassageOptions& o, const Coupled& s, double t) {
  Hdf5Writer h5(o.checkpoint_path);
  for (const auto& [name, text] : o.checkpoint_meta) h5.WriteString("/meta/" + name, text);
  h5.WriteScalar("/meta/time_s", t);
  h5.WriteScalar("/meta/window", static_cast<double>(s.window));
  h5.WriteVector("/meta/initial_lift_n",
                 {s.initial_forces.lift_n.begin(), s.initial_forces.lift_n.end()});
  s.model->Save(h5, "/model");
  h5.WriteVector("/aero_partition/accepted_forces", ToVector(s.aero->AcceptedOutput()));
  s.integrator->Save(s.pantograph->accepted_checkpoint(), h5, "/passage");
  h5.WriteVector("/passage/accepted_motion", ToVector(s.pantograph->AcceptedOutput()));
  for (const auto& column : std::as_const(*s.series).Columns())
    h5.WriteVector(std::string("/series/") + column.name, *column.values);
  h5.WriteVector("/series/state", s.series->state);
  s.driver->Save(h5, "/driver");
  WriteSnapshots(h5, "/snapshots", *s.snapshots);
  h5.Commit();
}

void ReadCheckpoint(const std::string& path, Coupled* s) {
  const Hdf5Reader h5(path);
  s->model->Restore(h5, "/model");
  s->aero->set_accepted(ToEigen(h5.Vector("/aero_partition/accepted_forces")));
  // The series first: restoring the integrator drops the samples after its checkpoint.
  for (const auto& column : s->series->Columns())
    *column.values = h5.Vector(std::string("/series/") + column.name);
  s->series->state = h5.Vector("/series/state");
  PassageIntegrator::Checkpoint p;
  s->integrator->Restore(h5, "/passage", &p);
  s->pantograph->set_accepted(p, ToEigen(h5.Vector("/passage/accepted_motion")));
  s->driver->Restore(h5, "/driver");
  s->window = static_cast<long>(h5.Scalar("/meta/window"));
  *s->snapshots = ReadSnapshots(h5, "/snapshots");
}

void AppendSnapshot(const Coupled& s) {
  AppendWindowSample(s.aero->accepted_window(), *s.model, s.window, s.snapshots);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string ReadCheckpointMeta(const std::string& checkpoint_path, const std::string& name) {
  return Hdf5Reader(checkpoint_path).String("/meta/" + name);
}

double CheckpointTime(const std::string& checkpoint_path) {
  return Hdf5Reader(checkpoint_path).Scalar("/meta/time_s");
}

WindowedPassageSummary RunWindowedPassage(WindowedAeroLoadModel* model, const PassageModels& models,
                                          const PassageOptions& options,
                                          const WindowedPassageOptions& o, PassageSeries* series,
                                          SnapshotSet* snapshots) {
  const auto wall_start = std::chrono::steady_clock::now();
  PANTO_CHECK(!o.resume || fs::exists(o.checkpoint_path), "--resume: no ", o.checkpoint_path);
  WindowedPassageSummary result;
  // The model at t = 0, and the forces the pantograph starts under.
  AeroForces f0;
  if (o.resume) {
    const std::vector<double> lift = Hdf5Reader(o.checkpoint_path).Vector("/meta/initial_lift_n");
    PANTO_CHECK(lift.size() == f0.lift_n.size(), o.checkpoint_path, ": /meta/initial_lift_n holds ",
                lift.size(), " values, not ", f0.lift_n.size());
    std::copy(lift.begin(), lift.end(), f0.lift_n.begin());
  } else if (const ModelStatus status = model->Start(&f0); !status.ok) {
    result.passage.termination = PassageSummary::Termination::kFailure;
    result.passage.message = "aero model " + model->name() + ": " + status.message;
    result.model = model->Counters();
    return result;
  }
  result.initial_forces = f0;
  const Eigen::VectorXd interface_f0 = ForcesOf(f0);
  // The pantograph, in static equilibrium under those forces.
  WindowLoads loads(model->name());
  loads.Set(0.0, 0.0, interface_f0, interface_f0);
  PassageModels pm = models;
  pm.aero = &loads;
  PassageIntegrator integrator(pm, options, series);
  AeroPartition aero(model, pm, options);
  aero.set_accepted(interface_f0);
  PantographPartition pantograph(&integrator, &loads);
  CouplingDriver driver(&aero, &pantograph, MotionScale(), o.driver);

  Coupled state{model, &aero, &pantograph, &integrator, &driver, series, snapshots, 0, f0};
  if (o.resume) {
    ReadCheckpoint(o.checkpoint_path, &state);
    result.resumed = true;
    result.resumed_from_s = integrator.time();
  }

  const double t_end = integrator.end_time();
  const double window = o.driver.window_s;
  const long windows = static_cast<long>(std::ceil(t_end / window - 1e-9));
  const long first_window = state.window;
  Progress line("panto run", t_end);
  std::string failure;
  for (long n = state.window; n < windows; ++n) {
    const double t0 = static_cast<double>(n) * window;
    const double t1 = n + 1 == windows ? t_end : static_cast<double>(n + 1) * window;
    const WindowReport report = driver.Advance(t0, t1);
    if (!report.status.ok) {
      failure =
          "window [" + FormatReal(t0) + ", " + FormatReal(t1) + "] s: " + report.status.message;
      pantograph.Rewind();  // the series ends at the last accepted window
      break;
    }
    state.window = n + 1;
    AppendSnapshot(state);
    if (!o.checkpoint_path.empty() && o.checkpoint_every > 0 &&
        state.window % o.checkpoint_every == 0 && state.window < windows)
      WriteCheckpoint(o, state, t1);
    if (o.progress) {
      char detail[160];
      std::snprintf(
          detail, sizeof detail, "x = %.1f m, t = %.4f s, %.1f windows/s, %.2f iterations/window",
          options.start_position_m + options.speed_mps * t1, t1,
          static_cast<double>(n + 1 - first_window) / std::max(SecondsSince(wall_start), 1e-9),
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
  result.passage.wall_time_s = SecondsSince(wall_start);
  result.coupling = driver.counters();
  result.model = model->Counters();
  result.warnings = model->Warnings();
  result.windows_per_s =
      static_cast<double>(state.window - first_window) / std::max(result.passage.wall_time_s, 1e-9);
  return result;
}

}  // namespace panto
