#include "panto/cases/verification.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "panto/cases/model_checks.h"
#include "panto/cases/run.h"
#include "panto/core/case_file.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/coupling/acceleration.h"
#include "panto/flow/flow_solver.h"
#include "panto/flow/gmsh_mesh.h"
#include "panto/flow/mesh_motion.h"
#include "panto/flow/panhead.h"
#include "panto/tunnel/train_tunnel.h"

namespace fs = std::filesystem;

namespace panto {

namespace {

constexpr double kPi = std::numbers::pi;

CheckResult Judge(CheckResult r) {
  if (r.comparison == "within")
    r.pass = std::abs(r.measured - r.expected) <= r.tolerance;
  else if (r.comparison == "at_least")
    r.pass = r.measured >= r.expected - r.tolerance;
  else
    r.pass = r.measured <= r.expected + r.tolerance;
  return r;
}

// One mass of the chain: m u'' = -k_out u + k_mid (u_other(t) - u), u_other linear over the
// window; RK4 on 64 substeps per window, so that its own error is far below the coupling's.
class MassPartition final : public CoupledPartition {
 public:
  MassPartition(double k_out, double k_mid, double u0) : k_out_(k_out), k_mid_(k_mid) {
    accepted_ << u0, 0.0;
    current_ = accepted_;
  }
  Eigen::VectorXd AcceptedOutput() const override { return accepted_.head<1>(); }
  ModelStatus Advance(double t0, double t1, const Eigen::VectorXd& in0, const Eigen::VectorXd& in1,
                      Eigen::VectorXd* output) override {
    constexpr int kSubsteps = 64;
    const double h = (t1 - t0) / kSubsteps;
    auto f = [&](const Eigen::Vector2d& y, double s) {
      const double other = in0(0) + s * (in1(0) - in0(0));
      return Eigen::Vector2d(y(1), -k_out_ * y(0) + k_mid_ * (other - y(0)));
    };
    Eigen::Vector2d y = accepted_;
    for (int i = 0; i < kSubsteps; ++i) {
      const double s0 = double(i) / kSubsteps, sh = (i + 0.5) / kSubsteps,
                   s1 = double(i + 1) / kSubsteps;
      const Eigen::Vector2d a = f(y, s0), b = f(y + 0.5 * h * a, sh), c = f(y + 0.5 * h * b, sh),
                            d = f(y + h * c, s1);
      y += h / 6 * (a + 2 * b + 2 * c + d);
    }
    current_ = y;
    *output = current_.head<1>();
    return ModelStatus::Success();
  }
  void Accept() override { accepted_ = current_; }
  double u() const { return accepted_(0); }

 private:
  double k_out_, k_mid_;
  Eigen::Vector2d accepted_, current_;
};

CheckResult TwoMassOrder(CouplingMode mode) {
  const bool tight = mode == CouplingMode::kTight;
  const int n0 = tight ? 50 : 400;
  const double e1 = TwoMassChainError(mode, 2 * n0), e2 = TwoMassChainError(mode, 4 * n0);
  CheckResult r;
  r.measured = std::log2(e1 / e2);
  r.expected = tight ? 2.0 : 1.0;
  r.tolerance = tight ? 0.1 : 0.2;
  r.comparison = tight ? "at_least" : "within";
  char d[160];
  std::snprintf(d, sizeof d, "errors %.3e, %.3e with %d and %d windows over 1 s", e1, e2, 2 * n0,
                4 * n0);
  r.detail = d;
  return r;
}

CheckResult AcceleratorOnAffineMap(AccelerationKind kind) {
  const int n = kind == AccelerationKind::kIqnIls ? 6 : 1;
  const Eigen::MatrixXd a = kind == AccelerationKind::kIqnIls
                                ? DivergentMatrix(n)
                                : Eigen::MatrixXd::Constant(1, 1, -3.0);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b(i) = std::cos(0.7 * i) + 1.0;
  const Eigen::VectorXd root = (Eigen::MatrixXd::Identity(n, n) - a).partialPivLu().solve(b);
  AccelerationOptions options;
  options.kind = kind;
  options.relaxation = 0.1;
  InterfaceAccelerator acc(options);
  acc.BeginWindow();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  int evaluations = 0;
  for (; evaluations < 50; ++evaluations) {
    const Eigen::VectorXd h = a * x + b;
    if ((h - x).norm() <= 1e-10 * std::max(1.0, h.norm())) break;
    x = acc.Next(x, h);
  }
  CheckResult r;
  // The root is the iterate built from `evaluations` evaluations of H.
  r.measured = evaluations;
  r.expected = kind == AccelerationKind::kIqnIls ? n + 1 : 2;
  r.tolerance = 0;
  r.comparison = "at_most";
  r.unit = "evaluations";
  char d[160];
  std::snprintf(d, sizeof d, "%d unknown%s, plain iteration divergent; error at the end %.1e", n,
                n > 1 ? "s" : "", (x - root).norm());
  r.detail = d;
  return r;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  PANTO_CHECK(a.size() == b.size(), "series of ", a.size(), " and ", b.size(), " samples");
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// The coupled panhead's refinement in the window: windows (= flow steps) of 0.4, 0.2 and
// 0.1 ms over 10 ms, the coupling converged to 1e-8 and the flow's inner iterations deep. Every
// level starts from the same flow at t = 0 (the warm-up's 20 ms in steps of 0.05 ms for all):
// a warm-up in each level's own step left the impulsive start's error in the state at t = 0,
// which moved the pantograph's starting equilibrium by more than the window's error and made
// both the displacement's and the lift's differences erratic. Run once for both checks.
struct PanheadLadder {
  double displacement[2], lift_rms[2];  // differences of successive levels
};

const PanheadLadder& CoupledPanheadLadder() {
  static const PanheadLadder ladder = [] {
    std::vector<PassageSeries> runs;
    for (double w : {4e-4, 2e-4, 1e-4}) {
      std::vector<std::string> o = LowSpeedCoupledOverrides(0.2, w, true);
      o.push_back("coupling.warmup_dt_s=5e-5");
      const RunResult r = RunCase(LoadCase(CoupledVerificationCase(), o), "");
      PANTO_CHECK(r.summary.ok(), "coupled panhead with windows of ", w,
                  " s: ", r.summary.outcome.failure);
      PANTO_CHECK(r.summary.windowed && r.summary.windowed->run.coupling.windows_at_cap == 0,
                  "coupled panhead with windows of ", w, " s: windows at the iteration cap");
      runs.push_back(r.series);
    }
    const int s = static_cast<int>(AeroBody::kStripSupport);
    PanheadLadder l;
    for (int k = 0; k < 2; ++k) {
      l.displacement[k] =
          MaxDifference(runs[k].strip_displacement_m, runs[k + 1].strip_displacement_m);
      // The lift by its RMS difference: its largest is one sample's, which moves from one
      // pair of levels to the next.
      const auto &a = runs[k].lift_n[s], &b = runs[k + 1].lift_n[s];
      PANTO_CHECK(a.size() == b.size(), "series of ", a.size(), " and ", b.size(), " samples");
      double sum = 0;
      for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
      l.lift_rms[k] = std::sqrt(sum / static_cast<double>(a.size()));
    }
    return l;
  }();
  return ladder;
}

// The order of one quantity of the ladder: the strip displacement (by its largest
// differences) or the strip+support lift (by its RMS differences).
CheckResult CoupledPanheadOrder(bool lift) {
  const PanheadLadder& l = CoupledPanheadLadder();
  const double* d = lift ? l.lift_rms : l.displacement;
  CheckResult r;
  r.measured = std::log2(d[0] / d[1]);
  r.expected = lift ? 1.5 : 1.8;
  r.comparison = "at_least";
  char detail[300];
  std::snprintf(detail, sizeof detail,
                lift ? "lift on strip+support, the same runs: RMS differences %.3e, %.3e N (second "
                       "order would be 2: docs/verification.md)"
                     : "strip displacement, windows 0.4/0.2/0.1 ms over 10 ms from one flow at "
                       "t = 0: largest differences %.3e, %.3e m",
                d[0], d[1]);
  r.detail = detail;
  return r;
}

CheckResult NoseEntryWave() {
  // A long lossless, frictionless tunnel and train (blockage 0.15, 300 km/h), the probe read
  // once the front has passed, before any reflection.
  TunnelOptions tunnel;
  tunnel.length_m = 3000.0;
  tunnel.friction_factor = 0.0;
  tunnel.entrance_position_m = 0.0;
  tunnel.probes_m = {400.0};
  TrainOptions train;
  train.length_m = 400.0;
  train.area_m2 = 0.15 * tunnel.area_m2;
  train.friction_factor = train.nose_loss = train.tail_loss = 0.0;
  train.pantograph_from_nose_m = 200.0;
  AirOptions air;
  TunnelRunOptions run;
  run.speed_mps = 300.0 / 3.6;
  run.start_position_m = -train.pantograph_from_nose_m - 5.0;
  const double c0 = std::sqrt(1.4 * air.pressure_pa / air.Density());
  const double t_front = (5.0 + train.nose_length_m) / run.speed_mps + 400.0 / c0;
  run.duration_s = t_front + 0.3;
  TunnelSeries s;
  const TunnelSummary summary = SimulateTunnel(tunnel, train, air, run, &s);
  PANTO_CHECK(summary.ok, "nose-entry wave: ", summary.message);
  const size_t i =
      std::min(s.size() - 1,
               static_cast<size_t>(std::lround((t_front + 0.25) / (s.time_s[1] - s.time_s[0]))));
  const auto theory = SolveNoseEntry(0.15, run.speed_mps, air.pressure_pa, air.Density(), 1.4, 1.0);
  CheckResult r;
  r.measured = s.probe_p_pa[0][i] - air.pressure_pa;
  r.expected = theory.p1_pa - air.pressure_pa;
  r.tolerance = 0.03 * r.expected;
  r.unit = "Pa";
  r.detail = "1D train-tunnel model against the classical nose-entry theory, 3 %";
  return r;
}

CheckResult FreeStreamOnTheMovingPanhead() {
  using namespace flow;
  MeshOptions mo;
  mo.source = MeshSource::kPanhead;
  mo.panhead.body_size_m = 0.012;
  mo.panhead.near_size_m = 0.05;
  mo.panhead.far_size_m = 0.4;
  const Mesh mesh = Mesh::Build(MakeMeshData(mo));
  MeshMotion motion(mesh, PanheadMovingBodies(0.015));
  const State w(1.225, 100.0, 0.0, 101325.0);
  FlowOptions o;
  o.reference = {0.05, 100.0, 1.225, 340.0, 101325.0};
  o.time.max_inner = 3;
  std::vector<BoundaryCondition> bcs;
  for (const auto& g : mesh.groups()) {
    BoundaryCondition bc;
    bc.group = g.name;
    bc.kind = BoundaryKind::kFarfield;
    bc.state = [w](const Vec2&, double) { return w; };
    bcs.push_back(bc);
  }
  FlowSolver s(mesh, o, std::move(bcs));
  s.Initialize([w](const Vec2&, double) { return w; });
  double t = 0;
  for (int k = 0; k < 12; ++k) {
    const double dt = k % 3 ? 2e-4 : 3e-4;
    t += dt;
    const double phase = 2 * kPi * 40.0 * t;
    const StepReport step = s.Step(
        dt,
        motion.NodesAt({0.02 * std::sin(phase), -0.01 * std::sin(phase), 0.004 * std::cos(phase)}));
    PANTO_CHECK(!step.failed, "free stream on the moving panhead: ", step.message);
  }
  const double deviation = MaxFreeStreamDeviation(s, ToConservative(w, o.gas.gamma));
  CheckResult r;
  r.measured = deviation;
  r.expected = 0;
  r.tolerance = 1e-12;
  r.comparison = "at_most";
  r.detail =
      "uniform flow, strips +-20 mm, bracket +-10 mm, roof +-4 mm, 12 BDF2 steps of "
      "2-3e-4 s on " +
      std::to_string(mesh.num_cells()) + " cells (GCL)";
  return r;
}

// The earlier models' rungs: each measurement comes from model_checks.h, which the tests
// assert with the same bounds.

CheckResult PantographModes() {
  double worst = 0;
  std::string detail = "simulated against eigen-solve:";
  for (int mode = 0; mode < 3; ++mode) {
    const ModeFrequency f = PantographModeFrequency(mode);
    worst = std::max(worst, std::abs(f.simulated_hz / f.eigen_hz - 1));
    char d[80];
    std::snprintf(d, sizeof d, " %.6f / %.6f Hz", f.simulated_hz, f.eigen_hz);
    detail += d;
  }
  CheckResult r;
  r.measured = worst;
  r.tolerance = 1e-5;
  r.comparison = "at_most";
  r.detail = "DSA380 chain free of the wire, each mode released alone, ten periods; " + detail +
             " (largest relative difference)";
  return r;
}

CheckResult SteadyContactForce() {
  const SteadyContact c = SteadyContactOnAConstantWire();
  CheckResult r;
  r.measured = c.contact_force_n;
  r.expected = c.expected_n;
  r.tolerance = 1e-6;
  r.unit = "N";
  r.detail = "constant wire, started 5 mm off equilibrium, after 20 s: F0 - k3 y3";
  return r;
}

CheckResult ArticulatedVirtualWork() {
  double worst = 0;
  for (const UpliftPoint& u : ArticulatedStaticCharacteristic())
    worst = std::max(worst, std::abs(u.model_n - u.virtual_work_n) / std::abs(u.model_n));
  CheckResult r;
  r.measured = worst;
  r.tolerance = 1e-6;
  r.comparison = "at_most";
  r.detail =
      "articulated pantograph's static uplift at seven heights against virtual work on the "
      "joints' positions (largest relative difference)";
  return r;
}

CheckResult Quasi1dSod() {
  CheckResult r;
  r.measured = Quasi1dSodL1(400);
  r.tolerance = 3.5e-3;
  r.comparison = "at_most";
  r.detail = "tunnel model's quasi-1D finite volumes, Sod at t = 0.2 on 400 cells: L1(rho)";
  return r;
}

// A fitted order of at least 1.8 over three levels; `what` says what was refined.
CheckResult SecondOrder(const std::vector<double>& h, const std::vector<double>& error,
                        const std::string& what) {
  CheckResult r;
  r.measured = flow::FittedOrder(h, error);
  r.expected = 1.8;
  r.comparison = "at_least";
  char d[80];
  std::snprintf(d, sizeof d, ": errors %.3e, %.3e, %.3e, fitted order", error[0], error[1],
                error[2]);
  r.detail = what + d;
  return r;
}

CheckResult VortexOrder() {
  std::vector<double> h, error;
  for (int n : {20, 40, 80}) {
    h.push_back(10.0 / n);
    error.push_back(flow::IsentropicVortexL1(n, false));
  }
  return SecondOrder(h, error,
                     "Shu's vortex once round, RK3, no limiter, 20/40/80 quadrilaterals across, "
                     "L1(rho)");
}

CheckResult CouetteOrder() {
  std::vector<double> h, error;
  for (int n : {8, 16, 32}) {
    h.push_back(1.0 / n);
    error.push_back(flow::CompressibleCouetteError(n, false).temperature);
  }
  return SecondOrder(h, error,
                     "compressible Couette flow, 8/16/32 cells across, temperature as a fraction "
                     "of the rise");
}

}  // namespace

Eigen::MatrixXd DivergentMatrix(int n) {
  Eigen::MatrixXd a(n, n);
  unsigned state = 12345u;  // a fixed linear congruential sequence in [-0.5, 0.5)
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      state = state * 1664525u + 1013904223u;
      a(i, j) = (i == j ? -1.6 : 0.0) + (state >> 8) / double(1u << 24) - 0.5;
    }
  return a;
}

std::string CoupledVerificationCase() {
  static const std::string path = [] {
    const fs::path dir = fs::temp_directory_path() / "panto_verify_cases";
    fs::create_directories(dir);
    // The coupled case with the laminar section: the checks run it at 20 m/s with a viscosity
    // 1700 times the air's (LowSpeedFlowOverrides), a laminar flow, and they check the coupling,
    // not a closure.
    std::string coupled = ReadDataFile("cases/coupled_open_360.yaml");
    const std::string closure = "flow_case: flow_panhead_open_360_sa_wall_function.yaml";
    const std::size_t at = coupled.find(closure);
    PANTO_CHECK(at != std::string::npos, "cases/coupled_open_360.yaml: no '", closure, "'");
    coupled.replace(at, closure.size(), "flow_case: flow_panhead_open_360.yaml");
    WriteTextFileAtomic((dir / "coupled_open_360.yaml").string(), coupled);
    WriteTextFileAtomic((dir / "flow_panhead_open_360.yaml").string(),
                        ReadDataFile("cases/flow_panhead_open_360.yaml"));
    return (dir / "coupled_open_360.yaml").string();
  }();
  return path;
}

std::string LowSpeedFlowOverrides(double window, bool converged, const std::string& extra_flow) {
  char flow[600];
  std::snprintf(flow, sizeof flow,
                "coupling.flow_overrides=[flow.mesh.panhead.near_size_m=0.04, "
                "flow.mesh.panhead.far_size_m=0.4, flow.mesh.panhead.body_size_m=0.01, "
                "flow.mesh.panhead.wake_length_m=0.3, flow.mesh.panhead.downstream_m=1.5, "
                "flow.gas.viscosity_law=constant, flow.gas.viscosity_pa_s=0.03, "
                "flow.time.threads=1, flow.time.dt_s=%.17g%s%s]",
                window, converged ? ", flow.time.max_inner=10, flow.time.inner_tolerance=1e-6" : "",
                extra_flow.c_str());
  return flow;
}

std::vector<std::string> LowSpeedCoupledOverrides(double distance, double window, bool converged,
                                                  const std::string& extra_flow) {
  const std::string flow = LowSpeedFlowOverrides(window, converged, extra_flow);
  std::vector<std::string> o = {
      "run.speed_mps=20",     "run.distance_m=" + FormatReal(distance),  "run.stats_skip_m=0",
      "output.figures=false", "coupling.window_s=" + FormatReal(window), flow};
  // The refinement study needs the impulsive start resolved and passed (20 ms of flow alone);
  // the other uses only a flow that has started (5 ms).
  o.push_back(converged ? "coupling.warmup_s=0.02" : "coupling.warmup_s=0.005");
  if (converged) {
    o.push_back("coupling.tolerance=1e-8");
    o.push_back("coupling.max_iterations=20");
  }
  return o;
}

double TwoMassChainError(CouplingMode mode, int windows, double* mean_iterations,
                         CouplingPredictor predictor, double tolerance) {
  const double k1 = 4 * kPi * kPi, k2 = 16 * kPi * kPi, k3 = 4 * kPi * kPi;
  MassPartition mass1(k1, k2, 1.0), mass2(k3, k2, 0.0);
  CouplingOptions options;
  options.mode = mode;
  options.predictor = predictor;
  options.tolerance = tolerance;
  options.max_iterations = 50;
  options.acceleration.kind = AccelerationKind::kIqnIls;
  CouplingDriver driver(&mass1, &mass2, Eigen::VectorXd::Ones(1), options);
  const double dt = 1.0 / windows;
  double error = 0.0;
  for (int n = 0; n < windows; ++n) {
    const WindowReport r = driver.Advance(n * dt, (n + 1) * dt);
    PANTO_CHECK(r.converged, "two-mass chain: window ending at ", r.t_end_s, " s did not converge");
    const double t = (n + 1) * dt;
    error = std::max(error,
                     std::abs(mass1.u() - 0.5 * (std::cos(2 * kPi * t) + std::cos(6 * kPi * t))));
  }
  if (mean_iterations) *mean_iterations = driver.counters().mean_iterations();
  return error;
}

const std::vector<VerificationCheck>& VerificationChecks() {
  static const std::vector<VerificationCheck> checks = {
      {"multibody.mode_frequencies",
       "the pantograph's free modes simulated against the eigen-solve", PantographModes},
      {"catenary.steady_contact_force",
       "on a wire of constant stiffness the contact force settles on the static uplift",
       SteadyContactForce},
      {"multibody.articulated_virtual_work",
       "the articulated pantograph's static characteristic against virtual work",
       ArticulatedVirtualWork},
      {"tunnel.quasi1d_sod", "the tunnel model's finite volumes on Sod's shock tube", Quasi1dSod},
      {"tunnel.nose_entry_wave",
       "nose-entry compression wave of the 1D train-tunnel model against the classical theory",
       NoseEntryWave},
      {"flow.free_stream_moving_panhead",
       "uniform flow stays uniform on the moving, deforming panhead mesh (GCL)",
       FreeStreamOnTheMovingPanhead},
      {"flow.isentropic_vortex_order",
       "2D flow solver: Shu's isentropic vortex, observed order with the limiter off", VortexOrder},
      {"flow.couette_order", "2D flow solver: compressible Couette flow, observed order",
       CouetteOrder},
      {"coupling.two_mass_loose_order",
       "two masses, three springs, split at the middle: loose coupling is first order",
       [] { return TwoMassOrder(CouplingMode::kLoose); }},
      {"coupling.two_mass_tight_order",
       "the same, tight coupling with linear interface data: second order",
       [] { return TwoMassOrder(CouplingMode::kTight); }},
      {"coupling.iqn_ils_affine",
       "IQN-ILS on a divergent affine map of 6 unknowns reaches the root within n + 1 "
       "evaluations",
       [] { return AcceleratorOnAffineMap(AccelerationKind::kIqnIls); }},
      {"coupling.aitken_scalar",
       "Aitken on a scalar map of slope -3 (plain iteration diverges): the root in 2 evaluations",
       [] { return AcceleratorOnAffineMap(AccelerationKind::kAitken); }},
      {"coupling.panhead_tight_order",
       "coupled panhead and pantograph, tight coupling: order of the strip displacement by "
       "self-convergence in the window",
       [] { return CoupledPanheadOrder(/*lift=*/false); }},
      {"coupling.panhead_tight_lift_order",
       "the same runs: order of the strip+support lift, at least 1.5 (it reaches 1.6, short of "
       "the second order the displacement shows)",
       [] { return CoupledPanheadOrder(/*lift=*/true); }},
  };
  return checks;
}

nlohmann::json VerificationJson(const std::vector<CheckResult>& results) {
  nlohmann::json all = nlohmann::json::array();
  for (const CheckResult& r : results)
    all.push_back({{"name", r.name},
                   {"measured", r.measured},
                   {"expected", r.expected},
                   {"tolerance", r.tolerance},
                   {"comparison", r.comparison},
                   {"unit", r.unit},
                   {"detail", r.detail},
                   {"pass", r.pass}});
  return all;
}

CheckResult RunVerificationCheck(const VerificationCheck& check) {
  CheckResult r = check.run();
  r.name = check.name;
  return Judge(r);
}

}  // namespace panto
