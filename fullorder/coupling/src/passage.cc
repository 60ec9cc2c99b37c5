#include "panto/coupling/passage.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/progress.h"

namespace panto {

namespace {

// The ODE of the passage: state [y, v] of the chain; events r = 0 and r = d.
class PassageOde final : public OdeSystem {
 public:
  PassageOde(const PassageModels& m, const PassageOptions& o)
      : m_(m), o_(o), np_(m.pantograph->state_size()), n_(np_ + m.aero->state_size()) {}

  int size() const override { return n_; }
  int pantograph_size() const { return np_; }
  int num_roots() const override { return m_.catenary ? 2 : 0; }

  double Position(double t) const { return o_.start_position_m + o_.speed_mps * t; }

  // Everything the outputs need at (t, y), with the current contact mode. The load model's own
  // state, if it has one, follows the pantograph's in y; its rate goes to `aero_rate`.
  struct Point {
    double x, r, r_dot, contact_force;
    RoofMotion roof;
    InflowState inflow;
    AeroForces aero;
  };
  Point Evaluate(double t, const double* y, double* aero_rate) const {
    Point p;
    p.x = Position(t);
    p.roof = m_.base->At(t, p.x);
    p.inflow = m_.inflow->InflowAt(t);
    p.aero = m_.aero->EvaluateWithState(t, p.x, m_.pantograph->AeroKinematicsOf(y, p.roof),
                                        p.inflow, y + np_, aero_rate);
    p.r = 0.0;
    p.r_dot = 0.0;
    p.contact_force = 0.0;
    if (m_.catenary) {
      p.r = m_.pantograph->StripHeight(y, p.roof) - m_.catenary->Unevenness(p.x);
      p.r_dot = m_.pantograph->StripVelocity(y, p.roof) - UnevennessRate(p.x);
      p.contact_force = m_.catenary->ContactForce(p.x, p.r, p.r_dot, mode);
    }
    return p;
  }

  // The derivative at (t, y); `point` receives what the outputs record (with the loads that
  // acted, the pantograph's own included).
  void Derivative(double t, const double* y, double* ydot, Point* point) const {
    *point = Evaluate(t, y, ydot + np_);
    m_.pantograph->Derivatives(t, y, point->contact_force, &point->aero, point->roof, point->inflow,
                               ydot);
  }

  int Rhs(double t, const double* y, double* ydot) override {
    Point p;
    Derivative(t, y, ydot, &p);
    return 0;
  }

  int Roots(double t, const double* y, double* g) override {
    const double x = Position(t);
    const double r = m_.pantograph->StripHeight(y, m_.base->At(t, x)) - m_.catenary->Unevenness(x);
    g[0] = r;
    g[1] = r - m_.catenary->DampingThreshold();
    return 0;
  }

  // d w0 / dt along the line: a |sin(2 pi x / L)| differentiated away from its kinks, where
  // the integrator restarts anyway (the one-sided value from the right is taken there).
  double UnevennessRate(double x) const {
    const auto& c = m_.catenary->options();
    const double k = 2.0 * std::numbers::pi / c.unevenness_wavelength_m;
    const double s = std::sin(k * x);
    const double sign = s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : (std::cos(k * x) >= 0 ? 1.0 : -1.0));
    return c.unevenness_amplitude_m * sign * k * std::cos(k * x) * o_.speed_mps;
  }

  ContactMode mode;

 private:
  const PassageModels& m_;
  const PassageOptions& o_;
  int np_, n_;  // the pantograph's unknowns, and all with the load model's
};

}  // namespace

std::string PassageSummary::BriefReport() const {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "%s: %ld steps, %ld rhs evaluations, %ld restarts (%ld kinks), contact lost %ld "
                "and regained %ld times, %ld damping switches, %.3f s wall%s%s",
                ok() ? "success" : "FAILED", integrator.steps, integrator.rhs_evaluations,
                integrator.reinitialisations, kink_restarts, contact_losses, contact_regains,
                damping_switches, wall_time_s, message.empty() ? "" : ": ", message.c_str());
  return buffer;
}

struct PassageIntegrator::Impl {
  Impl(const PassageModels& m, const PassageOptions& o, PassageSeries* s)
      : models(m), options(o), ode(models, options), series(*s), cvode(&ode, o.integrator) {}

  PassageModels models;
  PassageOptions options;
  PassageOde ode;
  PassageSeries& series;
  Cvode cvode;
  PassageSummary summary;
  std::vector<double> ydot;
  std::vector<double> jumps;  // where the inflow jumps
  size_t samples = 0;         // on the output grid over the whole passage
  double t = 0, t_end = 0, t_kink = 0, kink_tolerance_s = 0;
  std::chrono::steady_clock::duration wall{};

  double SampleTime(size_t i) const {
    return i == samples - 1 ? t_end : static_cast<double>(i) * options.output_dt_s;
  }

  void Record(double t_now, const double* y) {
    PassageOde::Point p;
    ode.Derivative(t_now, y, ydot.data(), &p);
    PassageSeries& s = series;
    s.time_s.push_back(t_now);
    s.position_m.push_back(p.x);
    s.contact_force_n.push_back(p.contact_force);
    s.in_contact.push_back(models.catenary && ode.mode.in_contact ? 1.0 : 0.0);
    s.strip_displacement_m.push_back(models.pantograph->StripHeight(y, p.roof));
    s.strip_velocity_mps.push_back(models.pantograph->StripVelocity(y, p.roof));
    s.strip_acceleration_mps2.push_back(
        models.pantograph->StripAcceleration(y, ydot.data(), p.roof));
    for (int b = 0; b < kNumAeroBodies; ++b) s.lift_n[b].push_back(p.aero.lift_n[b]);
    s.lift_panhead_n.push_back(p.aero.panhead());
    s.u_rel_mps.push_back(p.inflow.u_rel_mps);
    s.p_pa.push_back(p.inflow.p_pa);
    s.rho_kgm3.push_back(p.inflow.rho_kgm3);
    s.roof_displacement_m.push_back(p.roof.z_m);
    s.roof_velocity_mps.push_back(p.roof.w_mps);
    s.state.insert(s.state.end(), y, y + ode.size());
  }

  void Truncate(size_t n) {
    for (const auto& column : series.Columns()) column.values->resize(n);
    series.state.resize(n * static_cast<size_t>(series.state_size));
  }

  // Where the forcing has a kink or a jump next: the catenary's |sin| kinks, the inflow's jumps.
  double NextKinkTime(double t_now) const {
    double next = std::numeric_limits<double>::infinity();
    if (models.catenary) {
      const double x_kink = models.catenary->NextKink(ode.Position(t_now) + 1e-9);
      next = (x_kink - options.start_position_m) / options.speed_mps;
    }
    for (double tj : jumps)
      if (tj > t_now + kink_tolerance_s) {
        next = std::min(next, tj);
        break;
      }
    return next;
  }

  // Integrates to `t_target` without recording; false on failure.
  bool IntegrateTo(double t_target) {
    while (t < t_target - kink_tolerance_s) {
      const double t_stop = std::min(t_kink, t_end);
      const auto result = cvode.Advance(std::min(t_target, t_stop), t_stop);
      if (result.status == Cvode::Status::kFailure) {
        summary.termination = PassageSummary::Termination::kFailure;
        summary.message = result.message;
        return false;
      }
      t = result.t;
      if (result.status == Cvode::Status::kRoot) {
        const auto& found = cvode.roots_found();
        const double r =
            models.pantograph->StripHeight(cvode.state(), models.base->At(t, ode.Position(t))) -
            models.catenary->Unevenness(ode.Position(t));
        using Kind = ContactEvent::Kind;
        if (found[0] != 0) {
          ode.mode.in_contact = found[0] > 0;
          ++(found[0] > 0 ? summary.contact_regains : summary.contact_losses);
          summary.events.push_back({found[0] > 0 ? Kind::kRegain : Kind::kLoss, t, r});
        }
        if (found[1] != 0) {
          ode.mode.damped = found[1] > 0;
          ++summary.damping_switches;
          summary.events.push_back({found[1] > 0 ? Kind::kDampingOn : Kind::kDampingOff, t, r});
        }
        cvode.Restart(t, cvode.state());
      } else if (t >= t_stop - kink_tolerance_s && t_stop == t_kink) {
        ++summary.kink_restarts;
        cvode.Restart(t, cvode.state());
        t_kink = NextKinkTime(t);
      }
    }
    return true;
  }
};

PassageIntegrator::PassageIntegrator(const PassageModels& models, const PassageOptions& options,
                                     PassageSeries* series)
    : impl_(std::make_unique<Impl>(models, options, series)) {
  PANTO_ASSERT(models.pantograph && models.aero && models.base && models.inflow);
  PANTO_ASSERT(options.speed_mps > 0.0 && options.duration_s > 0.0 && options.output_dt_s > 0.0);
  const auto wall_start = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  const int size = m.ode.size();
  const int pantograph_size = m.ode.pantograph_size();

  // Initial state: static equilibrium at t = 0 unless given; then the load model's own state
  // at rest (unless given too).
  std::vector<double> y0(size, 0.0);
  const InflowState inflow0 = models.inflow->InflowAt(0.0);
  if (!options.initial_state.empty()) {
    const int given = static_cast<int>(options.initial_state.size());
    PANTO_ASSERT(given == size || given == pantograph_size);
    std::copy(options.initial_state.begin(), options.initial_state.end(), y0.begin());
    if (given < size) models.aero->StartState(inflow0, y0.data() + pantograph_size);
  } else {
    const double x0 = options.start_position_m;
    const double k = models.catenary ? models.catenary->Stiffness(x0) : 0.0;
    const double w0 = models.catenary ? models.catenary->Unevenness(x0) : 0.0;
    const RoofMotion roof = models.base->At(0.0, x0);
    const AeroForces aero = models.aero->Evaluate(0.0, x0, AeroKinematics{}, inflow0);
    const std::vector<double> at_rest = models.pantograph->StaticState(k, w0, aero, roof, inflow0);
    std::copy(at_rest.begin(), at_rest.end(), y0.begin());
    models.aero->StartState(inflow0, y0.data() + pantograph_size);
  }
  if (models.catenary) {
    const double r0 =
        models.pantograph->StripHeight(y0.data(), models.base->At(0.0, options.start_position_m)) -
        models.catenary->Unevenness(options.start_position_m);
    m.ode.mode = Catenary::ModeOf(r0, models.catenary->DampingThreshold());
    m.summary.initially_in_contact = m.ode.mode.in_contact;
  }

  // Output buffers, allocated once.
  m.samples = static_cast<size_t>(std::floor(options.duration_s / options.output_dt_s + 1e-9)) + 1;
  PassageSeries& s = *series;
  s = PassageSeries{};
  s.state_size = size;
  for (auto* v :
       {&s.time_s, &s.position_m, &s.contact_force_n, &s.in_contact, &s.strip_displacement_m,
        &s.strip_velocity_mps, &s.strip_acceleration_mps2, &s.lift_panhead_n, &s.u_rel_mps, &s.p_pa,
        &s.rho_kgm3, &s.roof_displacement_m, &s.roof_velocity_mps})
    v->reserve(m.samples);
  for (auto& v : s.lift_n) v.reserve(m.samples);
  s.state.reserve(m.samples * size);
  m.ydot.resize(size);

  m.cvode.Restart(0.0, y0.data());
  m.Record(0.0, y0.data());
  if (models.catenary) m.summary.initial_contact_force_n = s.contact_force_n.front();
  m.t_end = static_cast<double>(m.samples - 1) * options.output_dt_s;
  // Kinks closer than this to the current time are taken as passed (round-off in x = x0 + v t).
  m.kink_tolerance_s = 1e-12 * std::max(1.0, m.t_end);
  m.jumps = models.inflow->JumpTimes();
  m.t_kink = m.NextKinkTime(0.0);
  m.wall += std::chrono::steady_clock::now() - wall_start;
}

PassageIntegrator::~PassageIntegrator() = default;

double PassageIntegrator::time() const { return impl_->t; }
double PassageIntegrator::end_time() const { return impl_->t_end; }

std::vector<double> PassageIntegrator::state() const {
  return {impl_->cvode.state(), impl_->cvode.state() + impl_->ode.size()};
}

AeroKinematics PassageIntegrator::Kinematics() const {
  const Impl& m = *impl_;
  const RoofMotion roof = m.models.base->At(m.t, m.ode.Position(m.t));
  return m.models.pantograph->AeroKinematicsOf(m.cvode.state(), roof);
}

bool PassageIntegrator::AdvanceTo(double t_target) {
  const auto wall_start = std::chrono::steady_clock::now();
  Impl& m = *impl_;
  PANTO_ASSERT(t_target <= m.t_end + m.kink_tolerance_s);
  t_target = std::min(t_target, m.t_end);
  bool ok = m.summary.ok();
  // The samples on the output grid up to t_target, each recorded as it is reached.
  for (size_t i = m.series.size(); ok && i < m.samples; ++i) {
    const double t_out = m.SampleTime(i);
    if (t_out > t_target + m.kink_tolerance_s) break;
    ok = m.IntegrateTo(t_out);
    if (ok) m.Record(t_out, m.cvode.state());
  }
  if (ok) ok = m.IntegrateTo(t_target);
  m.wall += std::chrono::steady_clock::now() - wall_start;
  return ok;
}

PassageIntegrator::Checkpoint PassageIntegrator::Save() const {
  const Impl& m = *impl_;
  Checkpoint c;
  c.t_s = m.t;
  c.y.assign(m.cvode.state(), m.cvode.state() + m.ode.size());
  c.in_contact = m.ode.mode.in_contact;
  c.damped = m.ode.mode.damped;
  c.t_kink_s = m.t_kink;
  c.samples = m.series.size();
  c.events = m.summary.events.size();
  c.contact_losses = m.summary.contact_losses;
  c.contact_regains = m.summary.contact_regains;
  c.damping_switches = m.summary.damping_switches;
  c.kink_restarts = m.summary.kink_restarts;
  return c;
}

void PassageIntegrator::Restore(const Checkpoint& c) {
  Impl& m = *impl_;
  PANTO_CHECK(static_cast<int>(c.y.size()) == m.ode.size(), "passage checkpoint: state of size ",
              c.y.size(), ", the pantograph has ", m.ode.size());
  PANTO_CHECK(c.samples >= 1 && c.samples <= m.series.size(), "passage checkpoint: ", c.samples,
              " samples, the series holds ", m.series.size());
  m.t = c.t_s;
  m.ode.mode.in_contact = c.in_contact;
  m.ode.mode.damped = c.damped;
  m.t_kink = c.t_kink_s;
  m.Truncate(c.samples);
  if (c.events < m.summary.events.size()) m.summary.events.resize(c.events);
  m.summary.contact_losses = c.contact_losses;
  m.summary.contact_regains = c.contact_regains;
  m.summary.damping_switches = c.damping_switches;
  m.summary.kink_restarts = c.kink_restarts;
  m.summary.termination = PassageSummary::Termination::kSuccess;
  m.summary.message.clear();
  m.cvode.Restart(c.t_s, c.y.data());
}

void PassageIntegrator::Save(const Checkpoint& c, Hdf5Writer& h5, const std::string& g) const {
  h5.WriteScalar(g + "/t_s", c.t_s);
  h5.WriteVector(g + "/y", c.y);
  h5.WriteScalar(g + "/in_contact", c.in_contact ? 1 : 0);
  h5.WriteScalar(g + "/damped", c.damped ? 1 : 0);
  h5.WriteScalar(g + "/t_kink_s", c.t_kink_s);
  h5.WriteScalar(g + "/samples", static_cast<double>(c.samples));
  h5.WriteScalar(g + "/events", static_cast<double>(c.events));
  h5.WriteScalar(g + "/contact_losses", static_cast<double>(c.contact_losses));
  h5.WriteScalar(g + "/contact_regains", static_cast<double>(c.contact_regains));
  h5.WriteScalar(g + "/damping_switches", static_cast<double>(c.damping_switches));
  h5.WriteScalar(g + "/kink_restarts", static_cast<double>(c.kink_restarts));
  std::vector<double> kind, t, r;
  for (size_t i = 0; i < c.events && i < impl_->summary.events.size(); ++i) {
    const ContactEvent& e = impl_->summary.events[i];
    kind.push_back(static_cast<double>(e.kind));
    t.push_back(e.t_s);
    r.push_back(e.r_m);
  }
  h5.WriteVector(g + "/event_kind", kind);
  h5.WriteVector(g + "/event_t_s", t);
  h5.WriteVector(g + "/event_r_m", r);
  const CvodeCounters k = impl_->cvode.counters();
  h5.WriteScalar(g + "/cvode/steps", static_cast<double>(k.steps));
  h5.WriteScalar(g + "/cvode/rhs_evaluations", static_cast<double>(k.rhs_evaluations));
  h5.WriteScalar(g + "/cvode/error_test_failures", static_cast<double>(k.error_test_failures));
  h5.WriteScalar(g + "/cvode/nonlinear_failures", static_cast<double>(k.nonlinear_failures));
  h5.WriteScalar(g + "/cvode/root_evaluations", static_cast<double>(k.root_evaluations));
  h5.WriteScalar(g + "/cvode/reinitialisations", static_cast<double>(k.reinitialisations));
}

void PassageIntegrator::Restore(const Hdf5Reader& h5, const std::string& g, Checkpoint* c) {
  c->t_s = h5.Scalar(g + "/t_s");
  c->y = h5.Vector(g + "/y");
  c->in_contact = h5.Scalar(g + "/in_contact") != 0;
  c->damped = h5.Scalar(g + "/damped") != 0;
  c->t_kink_s = h5.Scalar(g + "/t_kink_s");
  c->samples = static_cast<size_t>(h5.Scalar(g + "/samples"));
  c->events = static_cast<size_t>(h5.Scalar(g + "/events"));
  c->contact_losses = static_cast<long>(h5.Scalar(g + "/contact_losses"));
  c->contact_regains = static_cast<long>(h5.Scalar(g + "/contact_regains"));
  c->damping_switches = static_cast<long>(h5.Scalar(g + "/damping_switches"));
  c->kink_restarts = static_cast<long>(h5.Scalar(g + "/kink_restarts"));
  const std::vector<double> kind = h5.Vector(g + "/event_kind"), t = h5.Vector(g + "/event_t_s"),
                            r = h5.Vector(g + "/event_r_m");
  PANTO_CHECK(kind.size() == c->events && t.size() == c->events && r.size() == c->events, h5.path(),
              ": ", g, " lists ", kind.size(), " events, not ", c->events);
  std::vector<ContactEvent> events;
  for (size_t i = 0; i < kind.size(); ++i)
    events.push_back({static_cast<ContactEvent::Kind>(static_cast<int>(kind[i])), t[i], r[i]});
  Restore(*c);
  impl_->summary.events = std::move(events);
  CvodeCounters k;
  k.steps = static_cast<long>(h5.Scalar(g + "/cvode/steps"));
  k.rhs_evaluations = static_cast<long>(h5.Scalar(g + "/cvode/rhs_evaluations"));
  k.error_test_failures = static_cast<long>(h5.Scalar(g + "/cvode/error_test_failures"));
  k.nonlinear_failures = static_cast<long>(h5.Scalar(g + "/cvode/nonlinear_failures"));
  k.root_evaluations = static_cast<long>(h5.Scalar(g + "/cvode/root_evaluations"));
  k.reinitialisations = static_cast<long>(h5.Scalar(g + "/cvode/reinitialisations"));
  impl_->cvode.SetCounters(k);
}

std::vector<PassageSeries::Column> PassageSeries::Columns() {
  constexpr int kStrip = static_cast<int>(AeroBody::kStripSupport);
  constexpr int kBracket = static_cast<int>(AeroBody::kBracket);
  constexpr int kArms = static_cast<int>(AeroBody::kArms);
  return {{"time_s", &time_s},
          {"position_m", &position_m},
          {"contact_force_n", &contact_force_n},
          {"in_contact", &in_contact},
          {"strip_displacement_m", &strip_displacement_m},
          {"strip_velocity_mps", &strip_velocity_mps},
          {"strip_acceleration_mps2", &strip_acceleration_mps2},
          {"lift_strip_support_n", &lift_n[kStrip]},
          {"lift_bracket_n", &lift_n[kBracket]},
          {"lift_arms_n", &lift_n[kArms]},
          {"lift_panhead_n", &lift_panhead_n},
          {"u_rel_mps", &u_rel_mps},
          {"p_pa", &p_pa},
          {"rho_kgm3", &rho_kgm3},
          {"roof_displacement_m", &roof_displacement_m},
          {"roof_velocity_mps", &roof_velocity_mps}};
}

std::vector<PassageSeries::ConstColumn> PassageSeries::Columns() const {
  std::vector<ConstColumn> columns;
  for (const Column& c : const_cast<PassageSeries*>(this)->Columns())
    columns.push_back({c.name, c.values});
  return columns;
}

PassageSummary PassageIntegrator::Summary() const {
  PassageSummary s = impl_->summary;
  s.integrator = impl_->cvode.counters();
  s.wall_time_s = std::chrono::duration<double>(impl_->wall).count();
  return s;
}

PassageSummary SimulatePassage(const PassageModels& models, const PassageOptions& options,
                               PassageSeries* series) {
  PassageIntegrator integrator(models, options, series);
  Progress progress("panto run", integrator.end_time());
  // Sample by sample, so that the progress line moves.
  const double dt = options.output_dt_s;
  const double t_end = integrator.end_time();
  bool ok = true;
  for (size_t i = 1; ok && series->size() < static_cast<size_t>(std::llround(t_end / dt)) + 1;
       ++i) {
    ok = integrator.AdvanceTo(std::min(static_cast<double>(i) * dt, t_end));
    if (options.progress) {
      char detail[96];
      const double t = integrator.time();
      std::snprintf(detail, sizeof detail, "x = %.1f m, t = %.3f s",
                    options.start_position_m + options.speed_mps * t, t);
      progress.Update(t, detail);
    }
  }
  progress.Finish();
  return integrator.Summary();
}

}  // namespace panto
