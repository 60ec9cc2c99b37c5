#include "panto/flow/cfd_aero.h"

#include <algorithm>
#include <cmath>

#include "panto/core/error.h"

namespace panto::flow {

CfdAeroLoads::CfdAeroLoads(const FlowCaseOptions& options, double t0_s, const InflowState& inflow)
    : options_(options), mesh_(Mesh::Build(MakeMeshData(options.mesh))) {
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
              const int a = body == kStripSupportBody ? static_cast<int>(AeroBody::kStripSupport)
                                                      : static_cast<int>(AeroBody::kBracket);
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
  forces_ = PanheadForcesOf(*solver_, options_.mesh.panhead.geometry);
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

AeroForces CfdAeroLoads::Advance(const AeroWindow& window) {
  const double t0 = window.t_begin_s, t1 = window.t_end_s;
  PANTO_CHECK(t1 > t0,
              "aero model cfd: window [" + FormatReal(t0) + ", " + FormatReal(t1) + "] s is empty");
  PANTO_CHECK(std::abs(t0 - accepted_.time_s) <= 1e-9 * std::max(1.0, std::abs(t0)),
              "aero model cfd: window starts at " + FormatReal(t0) +
                  " s, but the accepted flow is at " + FormatReal(accepted_.time_s) + " s");
  solver_->Restore(accepted_);
  window_ = window;
  // The window cut into equal flow steps no longer than run.dt_s.
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / options_.run.dt_s - 1e-9)));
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
    const int s = static_cast<int>(AeroBody::kStripSupport),
              b = static_cast<int>(AeroBody::kBracket);
    dz[kStripSupportBody] = window.begin.z_m[s] + f * (window.end.z_m[s] - window.begin.z_m[s]);
    dz[kBracketBody] = window.begin.z_m[b] + f * (window.end.z_m[b] - window.begin.z_m[b]);
    dz[kRoofBody] = window.roof_z_begin_m + f * (window.roof_z_end_m - window.roof_z_begin_m);
    const double step = k == n ? t1 - solver_->time() : dt;
    const std::vector<Vec2>& nodes = motion_->NodesAt(dz, solver_->threads());
    const StepReport r = repeat ? solver_->Step(step, nodes,
                                                {&last_states_[k - 1], reference_norms_[k - 1]})
                                : solver_->Step(step, nodes);
    if (!repeat) reference_norms_[k - 1] = r.initial_norm;
    last_states_[k - 1] = solver_->conservative();
    ++steps_;
    if (!r.converged) ++not_converged_;
    halved_updates_ += r.halved_updates;
    PANTO_CHECK(!r.failed, "aero model cfd: the flow failed at t = " + FormatReal(r.time_s) +
                               " s: " + r.message);
  }
  forces_ = PanheadForcesOf(*solver_, options_.mesh.panhead.geometry);
  AeroForces out;
  out[AeroBody::kStripSupport] = forces_.strip_support.y();
  out[AeroBody::kBracket] = forces_.bracket.y();
  return out;
}

void CfdAeroLoads::Accept() {
  accepted_ = solver_->Save();
  warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();  // the next window is new
}

void CfdAeroLoads::RestoreAccepted(const FlowSolver::Checkpoint& checkpoint, long steps,
                                   long not_converged) {
  solver_->Restore(checkpoint);  // throws for a checkpoint of another mesh
  accepted_ = checkpoint;
  warm_t0_ = warm_t1_ = std::numeric_limits<double>::quiet_NaN();
  steps_ = steps;
  not_converged_ = not_converged;
}

}  // namespace panto::flow
