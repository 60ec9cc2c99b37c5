#include "panto/flow/cfd_aero.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/flow/flow_output.h"

namespace panto::flow {

namespace {

constexpr int kStrip = static_cast<int>(AeroBody::kStripSupport);
constexpr int kBracket = static_cast<int>(AeroBody::kBracket);

}  // namespace

void CfdOptions::BindKeys(KeySchema& schema) {
  schema.Path("coupling.flow_case", &flow_case,
              "cfd: flow case (panto flow file with a panhead mesh): mesh, numerics, boundaries "
              "and flow step of the coupled flow");
  schema.StringList("coupling.flow_overrides", &flow_overrides,
                    "cfd: key=value overrides applied to the flow case (as panto flow --set)");
  schema.Real("coupling.warmup_s", &warmup_s, "s", Range::NonNegative(),
              "cfd: flow alone with the bodies fixed before t = 0, past the impulsive start");
  schema.Real("coupling.warmup_dt_s", &warmup_dt_s, "s", Range::NonNegative(),
              "cfd: the warm-up's flow step (0: flow.time.dt_s)");
  schema.Integer("coupling.fields_every", &fields_every, Range::AtLeast(0),
                 "cfd: windows between flow fields stored in snapshots.h5 (0: none)");
  schema.Real("coupling.spanwise_correlation_length_m", &spanwise.correlation_length_m, "m",
              Range::NonNegative(),
              "cfd: spanwise correlation length of the section's fluctuating loads (0: coherent "
              "along the whole span, the section's loads times the spans); > 0 scales each "
              "body's fluctuation about the running mean by the correlation-length method's "
              "factor for its span");
  schema.Real("coupling.spanwise_mean_time_s", &spanwise.mean_time_s, "s", Range::Positive(),
              "cfd: time constant of the running mean about which the fluctuations are scaled "
              "(slower changes are taken as coherent)");
}

double SpanwiseReduction(double span_m, double correlation_length_m) {
  if (!(correlation_length_m > 0)) return 1.0;
  const double x = correlation_length_m / span_m;
  // For a long correlation length 1 - (1 - e^(-1/x)) x cancels to round-off: its series.
  const double bracket =
      x > 1e3 ? 1.0 / (2.0 * x) - 1.0 / (6.0 * x * x) : 1.0 - x * (1.0 - std::exp(-1.0 / x));
  return std::sqrt(std::min(1.0, 2.0 * x * bracket));
}

bool CfdOptions::IsValid(std::string* error) const {
  if (flow_case.empty()) {
    *error = "coupling.flow_case is empty: run.aero_model = cfd needs a flow case";
    return false;
  }
  return true;
}

FlowCaseOptions CoupledFlowOptions(const CfdOptions& o, const LoadModelContext& context) {
  const std::string& source = context.case_source;
  FlowCaseOptions f;
  try {
    f = LoadFlowCase(o.flow_case, o.flow_overrides).options;
  } catch (const Error& e) {
    throw Error(source + ": coupling.flow_case: " + e.what());
  }
  PANTO_CHECK(f.mesh.source == MeshSource::kPanhead || f.mesh.source == MeshSource::kFile, source,
              ": coupling.flow_case ", o.flow_case, " has no panhead mesh");
  PANTO_CHECK(f.run.dt_s <= context.window_s * (1 + 1e-9), source,
              ": coupling.window_s = ", FormatReal(context.window_s),
              " is shorter than the flow step flow.time.dt_s = ", FormatReal(f.run.dt_s), " of ",
              o.flow_case);
  PANTO_CHECK(f.flow.time.scheme == TimeScheme::kDualTimeBdf2, source, ": coupling.flow_case ",
              o.flow_case, ": the moving panhead needs flow.time.scheme = bdf2_dual_time");
  const InflowState& inflow0 = context.inflow0;
  f.freestream.velocity_mps = inflow0.u_rel_mps;
  f.freestream.pressure_pa = inflow0.p_pa;
  f.freestream.temperature_k =
      inflow0.p_pa / (inflow0.rho_kgm3 * f.flow.gas.gas_constant_j_per_kg_k);
  return f;
}

CfdAeroLoads::CfdAeroLoads(const FlowCaseOptions& options, double warmup_s,
                           const InflowState& inflow, int fields_every, double warmup_dt_s,
                           SpanwiseOptions spanwise)
    : options_(options),
      warmup_s_(warmup_s),
      warmup_dt_s_(warmup_dt_s > 0 ? warmup_dt_s : options.run.dt_s),
      fields_every_(fields_every),
      mesh_(Mesh::Build(MakeMeshData(options.mesh))) {
  const double t0_s = -warmup_s;
  PANTO_CHECK(HasPanheadGroups(mesh_), "aero model cfd: the flow mesh (" + mesh_.source() +
                                           ") has no panhead groups (strip_front, strip_rear, "
                                           "bracket, roof)");
  window_.t_begin_s = window_.t_end_s = t0_s;
  window_.inflow_begin = window_.inflow_end = inflow;
  motion_ = std::make_unique<MeshMotion>(mesh_, PanheadMovingBodies(options.motion.rigid_radius_m));
  FlowOptions fo = options.flow;
  fo.reference = options.Reference();
  // The outside states follow the window's inflow, in the free stream's direction.
  std::vector<BoundaryCondition> bcs = MakeBoundaryConditions(options, mesh_);
  const double angle = options.freestream.angle_deg * std::acos(-1.0) / 180;
  const Vec2 dir(std::cos(angle), std::sin(angle));
  for (BoundaryCondition& bc : bcs) {
    if (bc.kind == BoundaryKind::kFarfield || bc.kind == BoundaryKind::kInflow ||
        bc.kind == BoundaryKind::kOutflow) {
      PANTO_CHECK(options.boundary.inflow_profile == InflowProfile::kUniform,
                  "aero model cfd: the inflow profile must be uniform");
      bc.state = [this, dir](const Vec2&, double t) {
        const InflowState s = InflowAt(t);
        return State(s.rho_kgm3, s.u_rel_mps * dir.x(), s.u_rel_mps * dir.y(), s.p_pa);
      };
    }
    // Walls of the moving bodies move with them (velocity linear over the window).
    for (int body = 0; body < kNumPanheadBodies; ++body)
      for (const std::string& g : PanheadBodyGroups(body))
        if (bc.group == g)
          bc.wall_velocity = [this, body](double t) {
            const double f = Fraction(t);
            double w0, w1;
            if (body == kRoofBody) {
              w0 = window_.roof_w_begin_mps, w1 = window_.roof_w_end_mps;
            } else {
              const int a = body == kStripSupportBody ? kStrip : kBracket;
              w0 = window_.begin.w_mps[a], w1 = window_.end.w_mps[a];
            }
            return Vec2(0.0, w0 + f * (w1 - w0));
          };
  }
  solver_ = std::make_unique<FlowSolver>(mesh_, fo, std::move(bcs));
  const State w(inflow.rho_kgm3, inflow.u_rel_mps * dir.x(), inflow.u_rel_mps * dir.y(),
                inflow.p_pa);
  solver_->Initialize([w](const Vec2&, double) { return w; }, t0_s);
  accepted_ = solver_->Save();
  forces_ = section_forces_ = PanheadForcesOf(*solver_, options_.mesh.panhead.geometry);
  PANTO_CHECK(spanwise.correlation_length_m >= 0 && spanwise.mean_time_s > 0,
              "aero model cfd: coupling.spanwise_correlation_length_m must be >= 0 and "
              "coupling.spanwise_mean_time_s > 0");
  spanwise_ = spanwise;
  const PanheadGeometry& g = options_.mesh.panhead.geometry;
  reduction_strip_ = SpanwiseReduction(g.strip_span_m, spanwise.correlation_length_m);
  reduction_bracket_ = SpanwiseReduction(g.bracket_span_m, spanwise.correlation_length_m);
}

void CfdAeroLoads::ApplySpanwise(double duration_s) {
  forces_ = section_forces_;
  if (!(spanwise_.correlation_length_m > 0)) return;
  if (!mean_started_) {
    mean_accepted_ = section_forces_;
    mean_started_ = true;
  }
  // The first-order filter's exact step over the window, from the accepted mean.
  const double a = 1.0 - std::exp(-duration_s / spanwise_.mean_time_s);
  mean_.strip_support = mean_accepted_.strip_support +
                        a * (section_forces_.strip_support - mean_accepted_.strip_support);
  mean_.bracket = mean_accepted_.bracket + a * (section_forces_.bracket - mean_accepted_.bracket);
  forces_.strip_support = mean_.strip_support +
                          reduction_strip_ * (section_forces_.strip_support - mean_.strip_support);
  forces_.bracket = mean_.bracket + reduction_bracket_ * (section_forces_.bracket - mean_.bracket);
}

double CfdAeroLoads::Fraction(double t) const {
  const double span = window_.t_end_s - window_.t_begin_s;
  return span > 0 ? std::clamp((t - window_.t_begin_s) / span, 0.0, 1.0) : 1.0;
}

InflowState CfdAeroLoads::InflowAt(double t) const {
  const double f = Fraction(t);
  const InflowState &a = window_.inflow_begin, &b = window_.inflow_end;
  return {a.u_rel_mps + f * (b.u_rel_mps - a.u_rel_mps), a.p_pa + f * (b.p_pa - a.p_pa),
          a.rho_kgm3 + f * (b.rho_kgm3 - a.rho_kgm3)};
}

ModelStatus CfdAeroLoads::Start(AeroForces* forces) {
  *forces = AeroForces{};
  // No warm-up: the pantograph starts without wind loads and meets the impulsive start.
  if (warmup_s_ <= 0) return ModelStatus::Success();
  const auto wall_start = std::chrono::steady_clock::now();
  AeroWindow w;
  w.t_begin_s = -warmup_s_;
  w.t_end_s = 0.0;
  w.inflow_begin = w.inflow_end = window_.inflow_begin;
  std::optional<Progress> bar;
  if (show_progress_) {
    bar.emplace("flow warm-up", warmup_s_);
    warmup_bar_ = &*bar;
  }
  PanheadForces average;
  const ModelStatus status = AdvanceInSteps(w, warmup_dt_s_, forces, &average);
  warmup_bar_ = nullptr;
  if (bar) bar->Finish();
  if (status.ok && spanwise_.correlation_length_m > 0) {
    // The running mean starts from the warm-up's second half, not its last instant.
    mean_accepted_ = mean_ = average;
    mean_started_ = true;
    ApplySpanwise(0.0);
    (*forces)[AeroBody::kStripSupport] = forces_.strip_support.y();
    (*forces)[AeroBody::kBracket] = forces_.bracket.y();
  }
  if (status.ok) Accept();
  warmup_wall_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return status.ok ? status : ModelStatus::Failure("the warm-up: " + status.message);
}

ModelStatus CfdAeroLoads::Advance(const AeroWindow& window, AeroForces* out) {
  return AdvanceInSteps(window, options_.run.dt_s, out);
}

ModelStatus CfdAeroLoads::AdvanceInSteps(const AeroWindow& window, double dt_s, AeroForces* out,
                                         PanheadForces* average) {
  const double t0 = window.t_begin_s, t1 = window.t_end_s;
  PANTO_CHECK(t1 > t0,
              "aero model cfd: window [" + FormatReal(t0) + ", " + FormatReal(t1) + "] s is empty");
  PANTO_CHECK(std::abs(t0 - accepted_.time_s) <= 1e-9 * std::max(1.0, std::abs(t0)),
              "aero model cfd: window starts at " + FormatReal(t0) +
                  " s, but the accepted flow is at " + FormatReal(accepted_.time_s) + " s");
  solver_->Restore(accepted_);
  window_ = window;
  // The window cut into equal flow steps no longer than run.dt_s.
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / dt_s - 1e-9)));
  const double dt = (t1 - t0) / n;
  std::vector<double> dz(kNumPanheadBodies, 0.0);
  // The same window again (a coupling iteration): each step starts from the last attempt's.
  const bool repeat =
      t0 == warm_t0_ && t1 == warm_t1_ && static_cast<int>(last_states_.size()) == n;
  if (!repeat) {
    last_states_.resize(n);
    reference_norms_.assign(n, 0.0);
  }
  warm_t0_ = t0;
  warm_t1_ = t1;
  for (int k = 1; k <= n; ++k) {
    const double t = t0 + k * dt, f = Fraction(t);
    const int s = kStrip, b = kBracket;
    dz[kStripSupportBody] = window.begin.z_m[s] + f * (window.end.z_m[s] - window.begin.z_m[s]);
    dz[kBracketBody] = window.begin.z_m[b] + f * (window.end.z_m[b] - window.begin.z_m[b]);
    dz[kRoofBody] = window.roof_z_begin_m + f * (window.roof_z_end_m - window.roof_z_begin_m);
    const double step = k == n ? t1 - solver_->time() : dt;
    // A motion the mesh cannot absorb (an inverted cell) is the coupled run's numerical
    // failure, not bad input: it comes back as the window's status.
    const std::vector<Vec2>* nodes_at = nullptr;
    try {
      nodes_at = &motion_->NodesAt(dz, solver_->threads());
    } catch (const Error& e) {
      warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();
      return ModelStatus::Failure(std::string("at t = ") + FormatReal(t0 + k * dt) +
                                  " s: " + e.what());
    }
    const std::vector<Vec2>& nodes = *nodes_at;
    const StepReport r =
        repeat ? solver_->Step(step, nodes, {&last_states_[k - 1], reference_norms_[k - 1]})
               : solver_->Step(step, nodes);
    if (!repeat) reference_norms_[k - 1] = r.initial_norm;
    last_states_[k - 1] = solver_->conservative();
    ++steps_;
    if (warmup_bar_)
      warmup_bar_->Update(solver_->time() + warmup_s_, "t = " + FormatReal(solver_->time()) + " s");
    if (!r.converged) ++not_converged_;
    halved_updates_ += r.halved_updates;
    jumps_taken_back_ += r.jumps_taken_back;
    if (r.failed) {
      // The next attempt must not warm-start from a failed state.
      warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();
      return ModelStatus::Failure("the flow failed at t = " + FormatReal(r.time_s) +
                                  " s: " + r.message);
    }
    if (average && 2 * k > n) {
      const PanheadForces step_forces = PanheadForcesOf(*solver_, options_.mesh.panhead.geometry);
      const double weight = 1.0 / static_cast<double>(n - n / 2);
      average->strip_support += weight * step_forces.strip_support;
      average->bracket += weight * step_forces.bracket;
    }
  }
  section_forces_ = PanheadForcesOf(*solver_, options_.mesh.panhead.geometry);
  ApplySpanwise(t1 - t0);
  *out = AeroForces{};
  (*out)[AeroBody::kStripSupport] = forces_.strip_support.y();
  (*out)[AeroBody::kBracket] = forces_.bracket.y();
  return ModelStatus::Success();
}

void CfdAeroLoads::Accept() {
  accepted_ = solver_->Save();
  if (mean_started_) mean_accepted_ = mean_;
  warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();  // the next window is new
}

std::map<std::string, double> CfdAeroLoads::Outputs() const {
  const PanheadForces& f = forces_;
  return {{"lift_strip_support_n", f.strip_support.y()},
          {"drag_strip_support_n", f.strip_support.x()},
          {"lift_bracket_n", f.bracket.y()},
          {"drag_bracket_n", f.bracket.x()},
          {"lift_panhead_n", f.panhead().y()},
          {"drag_panhead_n", f.panhead().x()}};
}

std::vector<float> CfdAeroLoads::Field(long windows) const {
  if (fields_every_ <= 0 || windows % fields_every_ != 0) return {};
  const Eigen::Matrix4Xd& u = solver_->conservative();
  return {u.data(), u.data() + u.size()};
}

void CfdAeroLoads::FieldMesh(std::vector<double>* nodes, std::vector<int>* cells) const {
  nodes->clear();
  for (int i = 0; i < mesh_.num_nodes(); ++i)
    nodes->insert(nodes->end(), {mesh_.nodes()[i].x(), mesh_.nodes()[i].y()});
  cells->assign(4 * static_cast<size_t>(mesh_.num_cells()), -1);
  for (int cell = 0; cell < mesh_.num_cells(); ++cell)
    for (int j = 0; j < mesh_.cell_node_count(cell); ++j)
      (*cells)[4 * cell + j] = mesh_.cell_nodes_begin(cell)[j];
}

std::map<std::string, double> CfdAeroLoads::Parameters() const {
  return {{"flow_dt_s", options_.run.dt_s}};
}

std::vector<ModelCounter> CfdAeroLoads::Counters() const {
  return {{"flow_cells", static_cast<double>(mesh_.num_cells())},
          {"flow_dt_s", options_.run.dt_s, false},
          {"flow_steps", static_cast<double>(steps_)},
          {"flow_steps_not_converged", static_cast<double>(not_converged_)},
          {"flow_residual_evaluations",
           static_cast<double>(evaluations_offset_ + solver_->residual_evaluations())},
          {"flow_halved_updates", static_cast<double>(halved_updates_)},
          {"flow_jumps_taken_back", static_cast<double>(jumps_taken_back_)},
          {"warmup_s", warmup_s_, false},
          {"warmup_wall_s", warmup_wall_s_, false}};
}

std::vector<std::string> CfdAeroLoads::Warnings() const {
  std::vector<std::string> w;
  if (halved_updates_ > 0)
    w.push_back(std::to_string(halved_updates_) +
                " inner updates of the flow were halved to keep density and pressure positive");
  if (jumps_taken_back_ > 0)
    w.push_back(std::to_string(jumps_taken_back_) +
                " flow steps' starts or last inner updates multiplied the residual by more than "
                "flow.time.jump_growth and were taken back");
  if (not_converged_ > 0)
    w.push_back(std::to_string(not_converged_) +
                " flow steps ended at flow.time.max_inner before the inner residual fell by "
                "flow.time.inner_tolerance");
  return w;
}

void CfdAeroLoads::Save(Hdf5Writer& h5, const std::string& g) const {
  const FlowSolver::Checkpoint& f = accepted_;
  h5.WriteString(g + "/model", name());
  h5.WriteScalar(g + "/cells", mesh_.num_cells());
  WriteFlowCheckpoint(h5, g, f);
  h5.WriteScalar(g + "/steps", static_cast<double>(steps_));
  h5.WriteScalar(g + "/steps_not_converged", static_cast<double>(not_converged_));
  h5.WriteScalar(g + "/halved_updates", static_cast<double>(halved_updates_));
  h5.WriteScalar(g + "/jumps_taken_back", static_cast<double>(jumps_taken_back_));
  h5.WriteScalar(g + "/residual_evaluations",
                 static_cast<double>(evaluations_offset_ + solver_->residual_evaluations()));
  h5.WriteScalar(g + "/warmup_wall_s", warmup_wall_s_);
  if (mean_started_)
    h5.WriteVector(g + "/spanwise_mean_n",
                   {mean_accepted_.strip_support.x(), mean_accepted_.strip_support.y(),
                    mean_accepted_.bracket.x(), mean_accepted_.bracket.y()});
}

void CfdAeroLoads::Restore(const Hdf5Reader& h5, const std::string& g) {
  const std::string model = h5.String(g + "/model");
  PANTO_CHECK(model == name(), h5.path(), ": the checkpoint is of aero model ", model, ", not ",
              name());
  const double cells = h5.Scalar(g + "/cells");
  PANTO_CHECK(cells == mesh_.num_cells(), h5.path(), ": the checkpoint's flow has ", cells,
              " cells, the case's mesh ", mesh_.num_cells());
  const FlowSolver::Checkpoint f = ReadFlowCheckpoint(h5, g);
  solver_->Restore(f);  // throws for a checkpoint of another mesh
  accepted_ = f;
  warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();
  steps_ = static_cast<long>(h5.Scalar(g + "/steps"));
  not_converged_ = static_cast<long>(h5.Scalar(g + "/steps_not_converged"));
  halved_updates_ = static_cast<long>(h5.Scalar(g + "/halved_updates"));
  // (A checkpoint from before flow.time.jump_growth has no count: none were taken back.)
  jumps_taken_back_ =
      h5.Has(g + "/jumps_taken_back") ? static_cast<long>(h5.Scalar(g + "/jumps_taken_back")) : 0;
  evaluations_offset_ =
      static_cast<long>(h5.Scalar(g + "/residual_evaluations")) - solver_->residual_evaluations();
  warmup_wall_s_ = h5.Scalar(g + "/warmup_wall_s");
  mean_started_ = h5.Has(g + "/spanwise_mean_n");
  if (mean_started_) {
    const std::vector<double> m = h5.Vector(g + "/spanwise_mean_n");
    PANTO_CHECK(m.size() == 4, h5.path(), ": ", g, "/spanwise_mean_n holds ", m.size(),
                " values, not 4");
    mean_accepted_.strip_support = Vec2(m[0], m[1]);
    mean_accepted_.bracket = Vec2(m[2], m[3]);
    mean_ = mean_accepted_;
  }
}

void RegisterCfdLoadModel(LoadModelRegistry& registry) {
  LoadModelEntry cfd;
  cfd.name = "cfd";
  cfd.doc = "the panhead's 2D flow, coupled window by window (the coupling section)";
  cfd.new_options = [] { return std::make_unique<CfdOptions>(); };
  cfd.make_windowed = [](const LoadModelOptions& o, const LoadModelContext& c) {
    const auto& options = static_cast<const CfdOptions&>(o);
    return std::make_unique<CfdAeroLoads>(CoupledFlowOptions(options, c), options.warmup_s,
                                          c.inflow0, options.fields_every, options.warmup_dt_s,
                                          options.spanwise);
  };
  registry.Add(std::move(cfd));
}

}  // namespace panto::flow
