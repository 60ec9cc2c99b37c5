// What the dual-time inner iterations and the step cost and what they leave: a study of the
// 2D flow's inner solver on a developed flow (docs/verification.md, "Inner iterations against a
// converged reference").
//
// The flow of a case (default: the fixed panhead at 360 km/h) is developed for --develop-s with
// the case's own settings and saved; "dt" below is the case's step (the study in the docs sets
// it to 1e-4 s with --set flow.time.dt_s=1e-4). From that one state every variant runs the same
// --steps steps of dt (in substeps of dt/2 or dt/4 for the shorter steps) and is compared with
// a reference converged in both the step (dt/4) and the inner iterations. Over a horizon of a
// shedding period or a few, the chaos of the flow has not yet taken over, so the differences
// are the variants' own errors, not which state of the bracket's flow a long run drifts into.
//
//   build/bench/bench_inner_accuracy [CASE] [--develop-s 0.03] [--steps 40] [--set KEY=VALUE]...
//       [--reference SPEC] [--variant SPEC]...
//
// SPEC is "MAX_INNER,KRYLOV,TOLERANCE[,SUBSTEPS[,extrapolated]]": the inner iterations' cap, the
// GMRES vectors per Newton step, the stop, and the steps per dt (1, 2 or 4). Without --variant
// the study runs the laminar default's settings of the docs' table; a case whose inner
// iterations stall (the wall-resolved panhead) needs its own.
//
// Prints per variant: residual evaluations and wall seconds per dt, the steps whose inner
// iterations stopped at their cap, and the RMS difference from the reference of the strips'
// and the bracket's lift and of the panhead's drag (N, with the spans of the geometry file).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "panto/core/error.h"
#include "panto/core/keys.h"
#include "panto/flow/flow_case.h"
#include "panto/flow/panhead.h"

namespace {

using panto::flow::FlowSolver;

struct Variant {
  std::string label;
  int max_inner, krylov_dimension;
  double inner_tolerance;
  bool extrapolate = false;
  int substeps = 1;  // steps per reference step (2: half the step)
};

struct Trace {
  std::vector<double> strips, bracket, drag;  // N, at the end of each reference step
  double evaluations_per_dt = 0, wall_s_per_dt = 0;
  int not_converged = 0;
};

struct Study {
  panto::flow::FlowCase c;
  panto::flow::Mesh mesh;
  double dt = 0;
};

FlowSolver MakeSolver(const Study& s, const Variant* v) {
  panto::flow::FlowOptions o = s.c.options.flow;
  o.reference = s.c.options.Reference();
  if (v) {
    o.time.max_inner = v->max_inner;
    o.time.krylov_dimension = v->krylov_dimension;
    o.time.inner_tolerance = v->inner_tolerance;
    o.time.extrapolate_guess = v->extrapolate;
  }
  return FlowSolver(s.mesh, o, panto::flow::MakeBoundaryConditions(s.c.options, s.mesh));
}

// Lift (y) and drag (x) in newtons (PanheadForcesOf: force per span times the spans).
void Record(const Study& s, const FlowSolver& solver, Trace* t) {
  const panto::flow::PanheadForces f =
      panto::flow::PanheadForcesOf(solver, s.c.options.mesh.panhead.geometry);
  t->strips.push_back(f.strip_support.y());
  t->bracket.push_back(f.bracket.y());
  t->drag.push_back(f.panhead().x());
}

Trace Run(const Study& s, const FlowSolver::Checkpoint& start, const Variant& v, int steps) {
  FlowSolver solver = MakeSolver(s, &v);
  solver.Restore(start);
  Trace t;
  const long evaluations_before = solver.residual_evaluations();
  const double dt = s.dt / v.substeps;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    for (int j = 0; j < v.substeps; ++j) {
      const panto::flow::StepReport r = solver.Step(dt);
      PANTO_CHECK(!r.failed, v.label + ": step failed: " + r.message);
      if (!r.converged) ++t.not_converged;
    }
    Record(s, solver, &t);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Per step of the case's dt, whatever the variant's own step.
  t.evaluations_per_dt =
      static_cast<double>(solver.residual_evaluations() - evaluations_before) / steps;
  t.wall_s_per_dt = wall / steps;
  return t;
}

std::string Label(const Variant& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s, %d x %d, stop at %g%s",
                v.substeps == 1 ? "dt" : ("dt/" + std::to_string(v.substeps)).c_str(), v.max_inner,
                v.krylov_dimension, v.inner_tolerance, v.extrapolate ? ", extrapolated" : "");
  return buf;
}

// "MAX_INNER,KRYLOV,TOLERANCE[,SUBSTEPS[,extrapolated]]", checked field by field.
Variant ParseVariant(const std::string& spec) {
  std::vector<std::string> f;
  size_t begin = 0;
  for (size_t end; (end = spec.find(',', begin)) != std::string::npos; begin = end + 1)
    f.push_back(spec.substr(begin, end - begin));
  f.push_back(spec.substr(begin));
  const std::string what = "variant '" + spec + "'";
  PANTO_CHECK(f.size() >= 3 && f.size() <= 5,
              what + ": expected MAX_INNER,KRYLOV,TOLERANCE[,SUBSTEPS[,extrapolated]]");
  Variant v;
  try {
    v.max_inner = std::stoi(f[0]);
    v.krylov_dimension = std::stoi(f[1]);
    v.inner_tolerance = std::stod(f[2]);
    if (f.size() >= 4) v.substeps = std::stoi(f[3]);
  } catch (const std::exception&) {
    throw panto::Error(what + ": MAX_INNER, KRYLOV and SUBSTEPS are integers, TOLERANCE a number");
  }
  PANTO_CHECK(v.max_inner >= 1 && v.krylov_dimension >= 1, what + ": MAX_INNER and KRYLOV >= 1");
  PANTO_CHECK(v.inner_tolerance > 0 && v.inner_tolerance < 1, what + ": TOLERANCE in (0, 1)");
  PANTO_CHECK(v.substeps == 1 || v.substeps == 2 || v.substeps == 4, what + ": SUBSTEPS 1, 2 or 4");
  if (f.size() == 5) {
    PANTO_CHECK(f[4] == "extrapolated", what + ": the fifth field is 'extrapolated' or absent");
    v.extrapolate = true;
  }
  v.label = Label(v);
  return v;
}

double RmsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum / static_cast<double>(a.size()));
}

double RmsAboutMean(const std::vector<double>& a) {
  double mean = 0;
  for (double x : a) mean += x / static_cast<double>(a.size());
  std::vector<double> m(a.size(), mean);
  return RmsDifference(a, m);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Inner iterations of the 2D flow against a converged reference"};
  std::string case_path = PANTO_SOURCE_DIR "/data/cases/flow_panhead_open_360.yaml";
  double develop_s = 0.03;
  int steps = 40;
  std::vector<std::string> overrides;
  // The settings of the docs' table for the laminar default (the first 3 x 8 is the default
  // before 5e-5 s steps).
  std::vector<std::string> variant_specs = {"10,20,1e-4",
                                            "10,20,1e-4,2",
                                            "3,8,0.03",
                                            "2,8,0.03",
                                            "3,8,0.03,1,extrapolated",
                                            "1,8,0.1,2,extrapolated",
                                            "2,8,0.1,2,extrapolated",
                                            "2,8,0.05,2,extrapolated",
                                            "2,8,0.03,2,extrapolated",
                                            "1,8,0.1,4,extrapolated"};
  std::string reference_spec = "10,20,1e-4,4";
  app.add_option("case", case_path, "flow case with a panhead mesh")->check(CLI::ExistingFile);
  app.add_option("--develop-s", develop_s, "flow time developed before the variants start")
      ->check(CLI::PositiveNumber);
  app.add_option("--steps", steps, "physical steps each variant runs")
      ->check(CLI::Range(2, 100000));
  app.add_option("-s,--set", overrides, "override a key of the case: --set flow.time.threads=1");
  app.add_option("--reference", reference_spec,
                 "the converged reference: MAX_INNER,KRYLOV,TOLERANCE[,SUBSTEPS[,extrapolated]]")
      ->capture_default_str();
  app.add_option("--variant", variant_specs,
                 "a setting compared with the reference (repeatable; replaces the default list)");
  CLI11_PARSE(app, argc, argv);
  try {
    Study s{panto::flow::LoadFlowCase(case_path, overrides), {}, 0};
    s.mesh = panto::flow::Mesh::Build(panto::flow::MakeMeshData(s.c.options.mesh));
    PANTO_CHECK(panto::flow::HasPanheadGroups(s.mesh),
                case_path + ": the study needs a panhead mesh (strip_front, strip_rear, bracket)");
    s.dt = s.c.options.run.dt_s;

    // The default reference is converged in both: a quarter of the step, inner iterations to
    // 1e-4.
    Variant reference = ParseVariant(reference_spec);
    reference.label = "reference: " + reference.label;
    std::vector<Variant> variants;
    for (const std::string& spec : variant_specs) variants.push_back(ParseVariant(spec));

    FlowSolver developing = MakeSolver(s, nullptr);
    const panto::flow::FreestreamOptions& f = s.c.options.freestream;
    const panto::flow::ReferenceOptions ref = s.c.options.Reference();
    const panto::flow::State w(ref.density_kg_m3, f.velocity_mps, 0.0, f.pressure_pa);
    developing.Initialize([w](const panto::flow::Vec2&, double) { return w; });
    const int develop_steps = static_cast<int>(std::lround(develop_s / s.dt));
    for (int k = 0; k < develop_steps; ++k) {
      const panto::flow::StepReport r = developing.Step(s.dt);
      PANTO_CHECK(!r.failed, "developing the flow: step failed: " + r.message);
    }
    const FlowSolver::Checkpoint start = developing.Save();
    std::printf("%s: %d cells, dt %g s, developed %d steps to t = %g s, then %d steps each\n",
                s.c.source.c_str(), s.mesh.num_cells(), s.dt, develop_steps, developing.time(),
                steps);

    const Trace r = Run(s, start, reference, steps);
    std::printf("%-44s %6s %8s %8s %9s %9s %9s\n", "step, inner iterations", "evals", "s/dt",
                "capped", "strips N", "bracket N", "drag N");
    std::printf("%-44s %6.1f %8.4f %8d %9s %9s %9s\n", reference.label.c_str(),
                r.evaluations_per_dt, r.wall_s_per_dt, r.not_converged, "-", "-", "-");
    std::printf("%-44s %6s %8s %8s %9.2f %9.2f %9.2f\n", "  (its own RMS about the mean)", "", "",
                "", RmsAboutMean(r.strips), RmsAboutMean(r.bracket), RmsAboutMean(r.drag));
    for (const Variant& v : variants) {
      const Trace x = Run(s, start, v, steps);
      std::printf("%-44s %6.1f %8.4f %8d %9.3f %9.3f %9.3f\n", v.label.c_str(),
                  x.evaluations_per_dt, x.wall_s_per_dt, x.not_converged,
                  RmsDifference(x.strips, r.strips), RmsDifference(x.bracket, r.bracket),
                  RmsDifference(x.drag, r.drag));
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_inner_accuracy: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
