#include "panto/cases/model_checks.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "panto/aero/aero_load_model.h"
#include "panto/catenary/catenary.h"
#include "panto/core/error.h"
#include "panto/coupling/passage.h"
#include "panto/flow/flow_solver.h"
#include "panto/flow/gmsh_mesh.h"
#include "panto/multibody/articulated_pantograph.h"
#include "panto/multibody/base_excitation.h"
#include "panto/multibody/lumped_pantograph.h"
#include "panto/tunnel/quasi1d.h"
#include "panto/tunnel/tunnel_flow.h"

namespace panto {

namespace {

// A passage of the lumped chain on a fixed base with no aerodynamic load, tight tolerances.
PassageSummary QuietPassage(const PantographOptions& pantograph, const Catenary* catenary,
                            PassageOptions options, PassageSeries* series) {
  options.integrator.rel_tol = 1e-10;
  options.integrator.abs_tol = 1e-12;
  const LumpedPantograph p(pantograph);
  const NoAeroLoads aero;
  const FixedBase base;
  const OpenAirFlow inflow(AirOptions{}, options.speed_mps);
  return SimulatePassage({&p, catenary, &aero, &base, &inflow}, options, series);
}

}  // namespace

double Quasi1dSodL1(int cells) {
  const ConstantDuct duct(1.0);
  Quasi1dOptions o;
  o.left = o.right = DuctEnd::kTransmissive;
  o.limiter = Limiter::kVanLeer;
  o.cfl = 0.8;
  Quasi1dFlow flow(0.0, 1.0, cells, &duct, o);
  flow.Initialise(0.0, [](double x, double* r, double* u, double* p) {
    *r = x < 0.5 ? 1.0 : 0.125;
    *u = 0.0;
    *p = x < 0.5 ? 1.0 : 0.1;
  });
  flow.AdvanceTo(0.2);
  double l1 = 0.0;
  for (int i = 0; i < cells; ++i) {
    double r, u, p;
    ExactRiemann(1.4, 1.0, 0.0, 1.0, 0.125, 0.0, 0.1, (flow.x_centre(i) - 0.5) / 0.2, &r, &u, &p);
    l1 += std::fabs(flow.rho(i) - r) * flow.dx();
  }
  return l1;
}

ModeFrequency PantographModeFrequency(int mode) {
  PantographOptions undamped;
  undamped.dampings_ns_per_m = {0.0, 0.0, 0.0};
  std::vector<std::vector<double>> shapes;
  const auto f = LumpedPantograph(undamped).NaturalFrequenciesHz(0.0, &shapes);
  PANTO_CHECK(mode >= 0 && mode < static_cast<int>(f.size()), "pantograph mode ", mode,
              ": the chain has ", f.size(), " modes");
  undamped.static_uplift_n = 0.0;  // a constant force shifts the rest position only
  const double period = 1.0 / f[mode];
  PassageOptions o;
  o.duration_s = 10.0 * period;
  o.output_dt_s = period / 2000.0;
  o.initial_state.assign(6, 0.0);
  // The mode shape scaled to 1 cm on its largest component, released from rest.
  int largest = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(shapes[mode][i]) > std::fabs(shapes[mode][largest])) largest = i;
  for (int i = 0; i < 3; ++i)
    o.initial_state[i] = 0.01 * shapes[mode][i] / std::fabs(shapes[mode][largest]);
  PassageSeries s;
  const PassageSummary summary = QuietPassage(undamped, nullptr, o, &s);
  PANTO_CHECK(summary.ok(), "pantograph mode ", mode + 1, ": ", summary.message);
  std::vector<double> crossings;
  for (size_t i = 1; i < s.size(); ++i) {
    const double y0 = s.state[(i - 1) * s.state_size + largest];
    const double y1 = s.state[i * s.state_size + largest];
    if (y0 < 0.0 && y1 >= 0.0)
      crossings.push_back(s.time_s[i - 1] + (s.time_s[i] - s.time_s[i - 1]) * -y0 / (y1 - y0));
  }
  PANTO_CHECK(crossings.size() >= 9, "pantograph mode ", mode + 1, ": only ", crossings.size(),
              " zero crossings in ten periods");
  return {static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front()),
          f[mode]};
}

SteadyContact SteadyContactOnAConstantWire() {
  CatenaryOptions wire;
  wire.stiffness_min_n_per_m = wire.stiffness_max_n_per_m;
  wire.unevenness_amplitude_m = 0.0;
  wire.damping_per_stiffness_s = 0.01;
  const Catenary catenary(wire);
  const PantographOptions pantograph;
  const auto eq = LumpedPantograph(pantograph)
                      .StaticEquilibrium(wire.stiffness_max_n_per_m, 0.0, AeroForces{}, 0.0);
  PassageOptions o;
  o.duration_s = 20.0;
  o.output_dt_s = 1e-3;
  o.initial_state = {eq.y_m[0] + 0.005, eq.y_m[1], eq.y_m[2], 0.0, 0.0, 0.0};
  PassageSeries s;
  const PassageSummary summary = QuietPassage(pantograph, &catenary, o, &s);
  PANTO_CHECK(summary.ok(), "steady contact on a constant wire: ", summary.message);
  // The uplift reaches the wire but for the roof spring's share k3 y3.
  const double k3 = pantograph.stiffnesses_n_per_m.back();
  const double y3 = s.state[(s.size() - 1) * s.state_size + 2];
  return {s.contact_force_n.back(), pantograph.static_uplift_n - k3 * y3,
          s.contact_force_n.front()};
}

std::vector<UpliftPoint> ArticulatedStaticCharacteristic() {
  const ArticulatedOptions o;
  const ArticulatedPantograph p(o, 70.0);
  // The mass-weighted height of the five bars and the strip's height, from the joints alone.
  auto heights = [&](double alpha, double* weight_height, double* strip_height) {
    const auto j = p.JointsAt(alpha);
    const double phi = std::atan2(j.B.y() - j.H.y(), j.B.x() - j.H.x()) -
                       std::atan2(o.bracket_rod_point_m[1], o.bracket_rod_point_m[0]);
    const double bracket_y =
        j.H.y() + std::sin(phi) * o.bracket_centre_m[0] + std::cos(phi) * o.bracket_centre_m[1];
    const double ys[5] = {0.5 * (j.O.y() + j.K.y()), 0.5 * (j.P.y() + j.H.y()),
                          0.5 * (j.G.y() + j.P.y()), 0.5 * (j.Q.y() + j.B.y()), bracket_y};
    *weight_height = 0.0;
    for (int i = 0; i < 5; ++i) *weight_height += o.masses_kg[i] * ys[i];
    *strip_height = j.H.y() + std::cos(phi) * o.strip_offset_m;
  };
  const double h = 1e-6, g = o.gravity_mps2, ms = o.masses_kg[5];
  std::vector<UpliftPoint> points;
  for (int k = -3; k <= 3; ++k) {
    const double a = p.working_angle_rad() + 0.05 * k;
    double wp, sp, wm, sm;
    heights(a + h, &wp, &sp);
    heights(a - h, &wm, &sm);
    const double tau =
        p.lifting_preload_nm() + o.lifting_stiffness_nm_per_rad * (p.working_angle_rad() - a);
    // delta W = tau da - g d(sum m y) - (m_s g + F) dy_strip = 0
    const double virtual_work = (tau * 2 * h - g * (wp - wm)) / (sp - sm) - ms * g;
    points.push_back({p.StaticHeight(a), p.StaticUplift(a), virtual_work});
  }
  return points;
}

namespace flow {

double FittedOrder(const std::vector<double>& h, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (size_t k = 0; k < h.size(); ++k) {
    const double x = std::log(h[k]), y = std::log(error[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

FlowOptions NonDimensionalAir(double viscosity) {
  FlowOptions o;
  o.gas.gas_constant_j_per_kg_k = 1.0;
  o.gas.viscosity_law = ViscosityLaw::kConstant;
  o.gas.viscosity_pa_s = viscosity;
  o.reference = {1.0, 1.0, 1.0, std::sqrt(1.4), 1.0};
  return o;
}

namespace {

MeshData Rectangle(double length, double height, int nx, int ny, bool triangles) {
  MeshOptions o;
  o.source = MeshSource::kRectangle;
  o.rectangle = {0.0, 0.0, length, height, nx, ny, triangles};
  return MakeMeshData(o);
}

// Shu's vortex of strength 5 centred at (5, 5), on a free stream (1, 1).
State Vortex(const Vec2& x) {
  const double beta = 5, gamma = 1.4, pi = std::numbers::pi;
  const double dx = x.x() - 5, dy = x.y() - 5;
  const double e = std::exp(0.5 * (1 - dx * dx - dy * dy));
  const double t = 1 - (gamma - 1) * beta * beta / (8 * gamma * pi * pi) * e * e;
  const double rho = std::pow(t, 1 / (gamma - 1));
  return State(rho, 1 - beta / (2 * pi) * e * dy, 1 + beta / (2 * pi) * e * dx, rho * t);
}

}  // namespace

double IsentropicVortexL1(int n, bool triangles) {
  const Mesh mesh =
      Mesh::Build(Rectangle(10, 10, n, n, triangles), {{"left", "right"}, {"bottom", "top"}});
  FlowOptions o = NonDimensionalAir(0.0);
  o.time.scheme = TimeScheme::kExplicitRk3;
  o.numerics.limiter = LimiterKind::kNone;
  FlowSolver s(mesh, o, {});
  s.Initialize([](const Vec2& x, double) { return Vortex(x); });
  const double t_end = 10;  // once round the periodic box
  while (s.time() < t_end - 1e-12) {
    const StepReport r = s.Step(std::min(s.StableTimeStep(0.8), t_end - s.time()));
    PANTO_CHECK(!r.failed, "isentropic vortex on ", n, " cells across: ", r.message);
  }
  double l1 = 0;
  for (int c = 0; c < mesh.num_cells(); ++c)
    l1 += std::abs(s.conservative()(0, c) - Vortex(mesh.cell_centroid(c))[0]) * mesh.cell_area(c);
  return l1 / mesh.total_area();
}

CouetteError CompressibleCouetteError(int n, bool triangles) {
  // With constant mu and k, u = U y / H exactly and T = T_w + Pr U^2 / (2 cp) (y/H)(1 - y/H)
  // (viscous heating conducted into both walls), p uniform.
  const double u_wall = 0.5, t_wall = 1.0, mu = 0.05;
  const Mesh mesh = Mesh::Build(Rectangle(0.25, 1, 2, n, triangles), {{"left", "right"}});
  FlowOptions o = NonDimensionalAir(mu);
  o.time.max_inner = 100;
  o.time.inner_tolerance = 1e-8;
  o.time.pseudo_cfl = 10;
  const double rise = o.gas.prandtl * u_wall * u_wall / (8 * o.gas.cp());  // at mid-gap
  auto temperature = [&](double y) { return t_wall + 4 * rise * y * (1 - y); };
  BoundaryCondition bottom, top;
  bottom.group = "bottom";
  top.group = "top";
  bottom.kind = top.kind = BoundaryKind::kWall;
  bottom.wall_temperature_k = top.wall_temperature_k = t_wall;
  top.wall_velocity = [u_wall](double) { return Vec2(u_wall, 0); };
  FlowSolver s(mesh, o, {bottom, top});
  // Start from the exact velocity at uniform temperature: the heating must build the profile.
  s.Initialize([&](const Vec2& x, double) { return State(1.0, u_wall * x.y(), 0, 1.0); });
  for (int k = 0; k < 40; ++k) {  // steady: dt >> H^2 / nu
    const StepReport r = s.Step(1e6);
    PANTO_CHECK(!r.failed, "Couette flow on ", n, " cells across: ", r.message);
  }
  CouetteError e;
  for (int c = 0; c < mesh.num_cells(); ++c) {
    const State w = ToPrimitive(s.conservative().col(c), 1.4);
    const double y = mesh.cell_centroid(c).y();
    e.temperature = std::max(e.temperature, std::abs(w[3] / w[0] - temperature(y)) / rise);
    e.velocity = std::max(e.velocity, std::abs(w[1] - u_wall * y) / u_wall);
  }
  return e;
}

}  // namespace flow
}  // namespace panto
