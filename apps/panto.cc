// panto — the command line. Thin by design: parse, validate, print the effective options,
// call the library, print the summary, exit non-zero on failure.
//
// Exit codes: 0 success; 1 a numerical failure (reported in the run's summary); 2 bad input
// (a one-line message names the key or file and what is wrong).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "panto/cases/case.h"
#include "panto/cases/excitation_run.h"
#include "panto/cases/flow_run.h"
#include "panto/cases/models.h"
#include "panto/cases/paper_report.h"
#include "panto/cases/rom_check.h"
#include "panto/cases/run.h"
#include "panto/cases/track.h"
#include "panto/cases/tunnel_run.h"
#include "panto/cases/verification.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/keys.h"
#include "panto/core/threads.h"
#include "panto/flow/cfd_aero.h"
#include "panto/flow/flow_case.h"
#include "panto/rom/field_pod.h"
#include "panto/rom/import.h"
#include "panto/rom/surrogate.h"
#include "study_commands.h"

namespace {

using panto::cli::Calibrate;
using panto::cli::CalibrateArgs;
using panto::cli::kExitBadInput;
using panto::cli::kExitFailure;
using panto::cli::PrintThreads;
using panto::cli::PrintWarnings;
using panto::cli::Sweep;
using panto::cli::SweepArgs;

void PrintStatisticsLine(const panto::RunSummary& r, const char* name, const char* unit) {
  const panto::SignalSummary* s = r.Signal(name);
  if (!s) return;
  std::printf("  %-20s max %11.5g  min %11.5g  mean %11.5g  std %11.5g  %s\n", name, s->stats.max,
              s->stats.min, s->stats.mean, s->stats.std, unit);
}

// Loads the case, fills in the default output folder out/<case><suffix> and, unless quiet,
// prints what is run with every key's effective value.
// --verbose: every key in the effective parameters, not only the case's own choices.
bool g_verbose = false;

panto::Case LoadAndAnnounce(const char* command, const std::string& case_path,
                            const std::vector<std::string>& overrides, const char* suffix,
                            bool quiet, std::string* out_dir) {
  panto::Case c = panto::LoadCase(case_path, overrides);
  if (out_dir->empty()) *out_dir = (std::filesystem::path("out") / (c.name + suffix)).string();
  if (!quiet) {
    std::printf("panto %s: case %s (%s)\n", command, c.name.c_str(), c.source.c_str());
    std::printf("effective parameters:\n%s", panto::EffectiveParameters(c, g_verbose).c_str());
    std::fflush(stdout);
  }
  return c;
}

void PrintWindowed(const panto::WindowedRunInfo& w) {
  const panto::CouplingCounters& k = w.run.coupling;
  std::printf(
      "coupling %s (%s): %ld windows, %.2f iterations per window (max %d), %ld at the cap of %d\n",
      panto::NameOf(panto::CouplingModeNames(), w.options.mode).c_str(),
      panto::NameOf(panto::AccelerationNames(), w.options.acceleration.kind).c_str(), k.windows,
      k.mean_iterations(), k.max_iterations, k.windows_at_cap, w.options.max_iterations);
  std::printf("  %s:", w.model.c_str());
  for (const auto& c : w.run.model)
    std::printf(c.integer ? " %s %.0f" : " %s %.4g", c.name.c_str(), c.value);
  std::printf("\n");
  if (k.windows_at_cap > 0)
    std::fprintf(stderr,
                 "panto: warning: %ld coupling windows reached the iteration cap "
                 "(largest residual %.3g); summary.json lists them\n",
                 k.windows_at_cap, k.max_residual);
}

void PrintRun(const panto::RunSummary& r) {
  std::printf("%s\n", r.passage.BriefReport().c_str());
  if (r.windowed) PrintWindowed(*r.windowed);
  if (!r.signals.empty()) {
    PrintStatisticsLine(r, "contact_force", "N");
    PrintStatisticsLine(r, "strip_displacement", "m");
    PrintStatisticsLine(r, "strip_acceleration", "m/s^2");
    PrintStatisticsLine(r, "lift_panhead", "N");
  }
  if (r.contact_force && r.en50367) {
    const auto& cf = r.contact_force->stats;
    const auto& en = *r.en50367;
    std::printf("  contact force: mean+3s %.2f N, mean-3s %.2f N, loss of contact %.3f %%\n",
                cf.stat_max, cf.stat_min, cf.loss_percent);
    // A failed run's statistics cover part of the line: no verdict is drawn from them.
    if (r.ok()) {
      char mean_bound[96];
      if (en.lower_checked)
        std::snprintf(mean_bound, sizeof mean_bound, "in [%.3f, %.3f] N", en.fm_min_n,
                      en.fm_limit_n);
      else
        std::snprintf(mean_bound, sizeof mean_bound, "<= %.3f N", en.fm_limit_n);
      std::printf(
          "  EN 50367 at %.0f km/h: mean %.2f %s %s, std %.2f <= %.3f N %s, mean-3s %.2f > 0 N "
          "%s: %s\n",
          en.speed_kmh, cf.basic.mean, mean_bound, en.mean_ok ? "yes" : "NO", cf.basic.std,
          en.sigma_limit_n, en.sigma_ok ? "yes" : "NO", en.stat_min_n,
          en.stat_min_ok ? "yes" : "NO", en.pass ? "pass" : "FAIL");
    } else {
      std::printf("  EN 50367: no verdict (the run failed)\n");
    }
  }
  PrintWarnings(r.warnings);
}

int Run(const std::string& case_path, const std::vector<std::string>& overrides,
        std::string out_dir, bool quiet, const std::string& resume_dir) {
  panto::Case c;
  if (!resume_dir.empty()) {
    // The case and overrides the checkpoint was written for, as they were.
    PANTO_CHECK(case_path.empty() && overrides.empty(),
                "--resume takes the case and overrides from the checkpoint: give neither");
    const panto::CheckpointCase saved = panto::ReadCheckpointCase(resume_dir);
    const bool built_in = saved.source.find("(built in)") != std::string::npos;
    out_dir = resume_dir;
    c = LoadAndAnnounce("run", built_in ? "" : saved.source, saved.overrides, "", quiet, &out_dir);
    panto::CheckCaseUnchanged(saved, c);
    if (!quiet) std::printf("resuming from t = %.6g s\n", saved.time_s);
  } else {
    c = LoadAndAnnounce("run", case_path, overrides, "", quiet, &out_dir);
  }
  if (!quiet && c.options.windowed()) PrintThreads(0);
  const panto::RunResult r =
      panto::RunCase(c, out_dir, /*progress=*/!quiet, /*resume=*/!resume_dir.empty());
  PrintRun(r.summary);
  if (!r.summary.ok())
    std::fprintf(stderr, "panto: run failed: %s\n", r.summary.outcome.failure.c_str());
  std::printf("wrote %s/\n", out_dir.c_str());
  return r.summary.ok() ? 0 : kExitFailure;
}

int Track(const std::string& case_path, const std::vector<std::string>& overrides,
          std::string out_dir, bool quiet) {
  const panto::Case c = LoadAndAnnounce("track", case_path, overrides, "_track", quiet, &out_dir);
  const panto::TrackResult r = panto::RunTrack(c, out_dir);
  const panto::TrackSummary& s = r.summary;
  std::printf(
      "track %s (seed %d): sigma %.3f mm over the run, %.3f mm from the spectrum's integral\n",
      s.spectrum.c_str(), s.seed, 1e3 * s.sigma_m, 1e3 * s.sigma_target_m);
  for (const auto& m : s.vehicle_modes) {
    if (m.name == "wheelset") continue;
    std::printf("  mode %-13s %7.3f Hz undamped, %7.3f Hz damped, damping ratio %.3f\n",
                m.name.c_str(), m.undamped_hz, m.damped_hz, m.damping_ratio);
  }
  if (s.roof) {
    std::printf("roof at the pantograph: acceleration rms %.4f m/s^2, peak %.4f m/s^2; dominant",
                s.roof->acceleration_rms_mps2, s.roof->acceleration_peak_mps2);
    for (double f : s.roof->dominant_frequencies_hz) std::printf(" %.2f", f);
    std::printf(" Hz\n");
  }
  std::printf("vehicle: %ld steps, %.3f s wall\n", s.integrator.steps, s.vehicle_wall_time_s);
  PrintWarnings(s.warnings);
  if (!s.outcome.ok) std::fprintf(stderr, "panto: track failed: %s\n", s.outcome.failure.c_str());
  std::printf("wrote %s/\n", out_dir.c_str());
  return s.outcome.ok ? 0 : kExitFailure;
}

int Tunnel(const std::string& case_path, const std::vector<std::string>& overrides,
           std::string out_dir, bool quiet) {
  const panto::Case c = LoadAndAnnounce("tunnel", case_path, overrides, "_tunnel", quiet, &out_dir);
  const panto::TunnelResult r = panto::RunTunnel(c, out_dir);
  if (!r.summary.outcome.ok) {
    std::fprintf(stderr, "panto: tunnel failed: %s\n", r.summary.outcome.failure.c_str());
    std::printf("wrote %s/\n", out_dir.c_str());
    return kExitFailure;
  }
  const panto::TunnelReport& t = r.summary.report;
  for (const auto& p : t.probes)
    std::printf("  probe %6.1f m: nose-entry wave %8.1f Pa, max %8.1f Pa, min %8.1f Pa\n",
                p.position_m, p.nose_entry_wave_pa, p.max_gauge_pa, p.min_gauge_pa);
  std::printf(
      "  classical theory (lossless, no friction): nose-entry wave %.1f Pa, annulus u_rel %.2f "
      "m/s\n",
      t.theory_nose_entry_wave_pa, t.theory_annulus_u_rel_mps);
  std::printf("  pantograph: p - p_atm in [%.1f, %.1f] Pa, u_rel in [%.2f, %.2f] m/s\n",
              t.pantograph_min_gauge_pa, t.pantograph_max_gauge_pa, t.u_rel_min_mps,
              t.u_rel_max_mps);
  std::printf(
      "  largest pressure change on the train %.1f Pa (%.0f m from the nose) <= %.0f Pa (TSI): "
      "%s\n",
      t.largest_pressure_change_pa, t.at_from_nose_m, t.tsi_limit_pa, t.tsi_pass ? "pass" : "FAIL");
  std::printf("  1D flow: %d cells, %ld steps, %.3f s wall\n", t.grid.cells, t.grid.steps,
              t.grid.wall_time_s);
  PrintWarnings(r.summary.warnings);
  std::printf("wrote %s/\n", out_dir.c_str());
  return 0;
}

void PrintFlow(const panto::FlowRunSummary& s) {
  std::printf(
      "flow: %s; %d cells; %zu steps to t = %.6g s, inner iterations mean %.1f max %d, "
      "%d steps not converged; %.1f s wall on %d threads\n",
      s.outcome.ok ? "success" : "failed", s.cells, s.steps, s.end_time_s, s.inner_iterations_mean,
      s.inner_iterations_max, s.steps_not_converged, s.wall_time_s, s.threads);
  std::printf("  Mach %.3f, Reynolds %.4g (reference length %.4g m, velocity %.4g m/s)\n", s.mach,
              s.reynolds, s.reference_length_m, s.reference_velocity_mps);
  for (const auto& g : s.groups)
    std::printf(
        "  %-10s cd mean %8.4f max %8.4f | cl mean %8.4f max %8.4f min %8.4f | "
        "lift frequency %.4g Hz, Strouhal %.4f +- %.4f\n",
        g.group.c_str(), g.cd.stats.mean, g.cd.stats.max, g.cl.stats.mean, g.cl.stats.max,
        g.cl.stats.min, g.lift_frequency_hz, g.strouhal, g.strouhal_std_error);
  for (const auto& p : s.parts)
    std::printf(
        "  %-13s lift mean %8.2f std %7.2f max %8.2f min %8.2f N, dominant %.4g Hz | drag mean "
        "%8.2f N\n",
        p.part.c_str(), p.lift_n.stats.mean, p.lift_n.stats.std, p.lift_n.stats.max,
        p.lift_n.stats.min, p.lift_frequency_hz, p.drag_n.stats.mean);
  for (const auto& [x, cf] : s.skin_friction)
    std::printf("  skin friction at x = %.4g m: %.6g\n", x, cf);
  for (const auto& w : s.walls)
    std::printf("  %-10s first cells' y+ mean %.3g max %.3g\n", w.group.c_str(), w.y_plus_mean,
                w.y_plus_max);
  if (s.turbulence_model != "none")
    std::printf("  turbulence %s: mu_t / mu at most %.4g, %.4g where the air enters\n",
                s.turbulence_model.c_str(), s.eddy_viscosity_ratio_max,
                s.freestream_eddy_viscosity_ratio);
  if (s.plunge && s.plunge->aero_damping_n_s_per_m)
    std::printf("  plunge of %s: aerodynamic damping %.4g N s/m (mean power %.4g W)\n",
                s.plunge->body.c_str(), *s.plunge->aero_damping_n_s_per_m, *s.plunge->mean_power_w);
  if (s.steps_not_converged > 0)
    std::fprintf(stderr,
                 "panto: warning: %d steps ended at flow.time.max_inner before the inner "
                 "residual fell by flow.time.inner_tolerance (see steps.csv)\n",
                 s.steps_not_converged);
  if (s.inner_updates_halved > 0)
    std::fprintf(stderr,
                 "panto: warning: %d inner updates were halved to keep density and pressure "
                 "positive\n",
                 s.inner_updates_halved);
  if (s.jumps_taken_back > 0)
    std::fprintf(stderr,
                 "panto: warning: %d steps' starts or last inner updates multiplied the "
                 "residual by more than flow.time.jump_growth and were taken back (steps.csv's "
                 "jumps_taken_back)\n",
                 s.jumps_taken_back);
  if (!s.outcome.ok) std::fprintf(stderr, "panto: flow failed: %s\n", s.outcome.failure.c_str());
}

int Flow(const std::string& case_path, const std::vector<std::string>& overrides,
         std::string out_dir, bool quiet, const std::string& resume_dir) {
  panto::flow::FlowCase c;
  if (!resume_dir.empty()) {
    // The case and overrides the checkpoint was written for, as they were.
    PANTO_CHECK(case_path.empty() && overrides.empty() && out_dir.empty(),
                "--resume takes the case, overrides and directory from the checkpoint: give none");
    const panto::CheckpointCase saved = panto::ReadCheckpointCase(resume_dir);
    c = panto::flow::LoadFlowCase(saved.source, saved.overrides);
    panto::CheckCaseUnchanged(saved, c);
    out_dir = resume_dir;
    if (!quiet) std::printf("resuming %s from t = %.6g s\n", resume_dir.c_str(), saved.time_s);
  } else {
    c = panto::flow::LoadFlowCase(case_path, overrides);
  }
  if (out_dir.empty()) out_dir = (std::filesystem::path("out") / (c.name + "_flow")).string();
  if (!quiet) {
    std::printf("panto flow: case %s (%s)\neffective parameters:\n%s", c.name.c_str(),
                c.source.c_str(), c.effective.c_str());
    PrintThreads(c.options.flow.time.threads);
    std::fflush(stdout);
  }
  const panto::InflowSource inflow = panto::MakeFlowCaseInflow(c);
  if (!inflow.outcome.ok) {
    std::fprintf(stderr, "panto: the tunnel flow of %s failed: %s\n",
                 c.options.inflow.tunnel_case.c_str(), inflow.outcome.failure.c_str());
    return kExitFailure;
  }
  const panto::FlowRunResult r =
      panto::RunFlowCase(c, out_dir, /*progress=*/!quiet, inflow.flow.get(),
                         /*resume=*/!resume_dir.empty());
  PrintFlow(r.summary);
  std::printf("wrote %s/\n", out_dir.c_str());
  return r.ok() ? 0 : kExitFailure;
}

// `panto excite`: the case's windowed model under prescribed motion (training runs).
int Excite(const std::string& case_path, const std::vector<std::string>& overrides,
           std::string out_dir, bool quiet) {
  const panto::Case c = LoadAndAnnounce("excite", case_path, overrides, "_excite", quiet, &out_dir);
  if (!quiet) PrintThreads(0);
  const panto::ExcitationSummary r = panto::RunExcitation(c, out_dir, /*progress=*/!quiet);
  std::printf("%s: %ld windows of %.3g s (%s, %s), %.1f s wall\n",
              r.outcome.ok ? "success" : "FAILED", r.windows, r.window_s, r.kind.c_str(),
              r.model.c_str(), r.wall_time_s);
  for (const auto& sig : r.signals)
    std::printf("  %-22s mean %11.5g  std %11.5g  %s\n", sig.name.c_str(), sig.stats.mean,
                sig.stats.std, sig.unit.c_str());
  PrintWarnings(r.warnings);
  if (!r.outcome.ok) std::fprintf(stderr, "panto: %s\n", r.outcome.failure.c_str());
  std::printf("wrote %s/\n", out_dir.c_str());
  return r.outcome.ok ? 0 : kExitFailure;
}

// `panto rom fit`: the surrogate from snapshot files, with a line per stage and the fit report.
int RomFit(const std::vector<std::string>& files, const std::string& out,
           const panto::rom::FitOptions& options) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), "panto rom fit: ", error);
  const std::vector<panto::rom::TrainingData> runs = panto::rom::ReadTrainingData(files);
  const panto::rom::Surrogate s = panto::rom::FitSurrogate(runs, options, [](const std::string& l) {
    std::fprintf(stderr, "rom fit: %s\n", l.c_str());
  });
  panto::rom::WriteSurrogate(out, s);
  std::fputs(panto::rom::DescribeSurrogate(s).c_str(), stdout);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

// `panto rom pod`: the POD of a run's stored flow fields, for ParaView and for inspection.
int RomPod(const std::string& file, const std::string& out_dir,
           const panto::rom::PodOptions& options, int written) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), "panto rom pod: ", error);
  PANTO_CHECK(written >= 0, "panto rom pod: --write = ", written, ": must be >= 0");
  const panto::SnapshotSet set = panto::ReadSnapshots(file);
  const panto::rom::FieldPod p = panto::rom::ComputeFieldPod(set, options, file);
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path dir(out_dir);
  panto::rom::WriteFieldPodVtk((dir / "pod_modes.vtk").string(), set, p, written);
  panto::Table energy;
  std::vector<double> index, sv, fraction, cumulative;
  double sum = 0;
  for (Eigen::Index k = 0; k < p.pod.singular_values.size(); ++k) {
    sum += p.pod.energy_fractions(k);
    index.push_back(static_cast<double>(k + 1));
    sv.push_back(p.pod.singular_values(k));
    fraction.push_back(p.pod.energy_fractions(k));
    cumulative.push_back(sum);
  }
  energy.Add("mode", index);
  energy.Add("singular_value", sv);
  energy.Add("energy_fraction", fraction);
  energy.Add("cumulative", cumulative);
  panto::WriteCsvAtomic((dir / "pod_energy.csv").string(), energy);
  panto::Table coefficients;
  coefficients.Add("time_s", set.field_time_s);
  for (int k = 0; k < p.pod.rank(); ++k) {
    const Eigen::VectorXd a = p.pod.coefficients.row(k).transpose();
    coefficients.Add("a_" + std::to_string(k + 1), {a.data(), a.data() + a.size()});
  }
  panto::WriteCsvAtomic((dir / "pod_coefficients.csv").string(), coefficients);
  std::printf(
      "%s: %zu fields of %d cells; rank %d captures %.4f of the energy (first modes:", file.c_str(),
      set.fields.size(), p.cells, p.pod.rank(), cumulative[static_cast<size_t>(p.pod.rank() - 1)]);
  for (int k = 0; k < std::min(p.pod.rank(), 5); ++k) std::printf(" %.4f", fraction[k]);
  std::printf(
      ")\nwrote %s/pod_modes.vtk (mean and %d modes), pod_energy.csv, pod_coefficients.csv\n",
      out_dir.c_str(), std::min(written, p.pod.rank()));
  return 0;
}

int Validate(const std::string& case_path, const std::vector<std::string>& overrides, bool quiet) {
  if (std::filesystem::exists(case_path) && panto::flow::IsFlowCaseFile(case_path)) {
    const panto::flow::FlowCase c = panto::flow::LoadFlowCase(case_path, overrides);
    if (!quiet) {
      std::printf("effective parameters:\n%s", c.effective.c_str());
      PrintThreads(c.options.flow.time.threads);
    }
    std::printf("%s: valid (flow case)\n", c.source.c_str());
    return 0;
  }
  const panto::Case c = panto::LoadCase(case_path, overrides);
  panto::ValidateRunInputs(c);  // the files the case names, as `run` reads them
  if (!quiet) {
    std::printf("effective parameters:\n%s", panto::EffectiveParameters(c, g_verbose).c_str());
    if (c.options.windowed()) PrintThreads(0);
  }
  std::printf("%s: valid\n", c.source.c_str());
  return 0;
}

int Keys(bool markdown) {
  if (markdown) {
    std::fputs(panto::CaseReferenceMarkdown().c_str(), stdout);
    return 0;
  }
  auto print = [](const std::vector<panto::KeyInfo>& keys) {
    for (const auto& k : keys)
      std::printf("%-40s %-8s default %-22s %s. Allowed: %s\n", k.name.c_str(),
                  k.unit == "-" ? "" : k.unit.c_str(), k.default_text.c_str(), k.doc.c_str(),
                  k.allowed_text.c_str());
  };
  std::printf("# case files (panto run, track, tunnel)\n");
  print(panto::CaseKeys());
  std::printf("\n# flow case files (panto flow, and coupling.flow_case of run.aero_model cfd)\n");
  print(panto::FlowCaseKeys());
  return 0;
}

// `panto verify`: the verification ladder, as a table and DIR/verify.json.
int Verify(const std::vector<std::string>& names, std::string out_dir, bool list) {
  const auto& checks = panto::VerificationChecks();
  if (list) {
    for (const auto& c : checks) std::printf("%-36s %s\n", c.name.c_str(), c.description.c_str());
    return 0;
  }
  std::vector<const panto::VerificationCheck*> chosen;
  for (const std::string& name : names) {
    const auto it =
        std::find_if(checks.begin(), checks.end(), [&](const auto& c) { return c.name == name; });
    PANTO_CHECK(it != checks.end(), "panto verify: no check named '", name,
                "' (panto verify --list names them)");
    chosen.push_back(&*it);
  }
  if (chosen.empty())
    for (const auto& c : checks) chosen.push_back(&c);
  if (out_dir.empty()) out_dir = "out/verify";
  panto::OpenRunDirectory(out_dir);
  std::printf("%-36s %14s %14s %12s %-9s %s\n", "check", "measured", "expected", "tolerance", "",
              "pass");
  std::vector<panto::CheckResult> results;
  bool every = true;
  for (const auto* check : chosen) {
    panto::CheckResult r;
    try {
      r = panto::RunVerificationCheck(*check);
    } catch (const panto::Error& e) {
      r.name = check->name;
      r.detail = std::string("could not run: ") + e.what();
      r.pass = false;
    }
    every = every && r.pass;
    std::printf("%-36s %14.6g %14.6g %12.3g %-9s %s\n", r.name.c_str(), r.measured, r.expected,
                r.tolerance, r.comparison.c_str(), r.pass ? "pass" : "FAIL");
    std::printf("    %s%s%s\n", r.detail.c_str(), r.unit.empty() ? "" : "; unit: ", r.unit.c_str());
    std::fflush(stdout);
    results.push_back(r);
  }
  panto::WriteJsonAtomic((std::filesystem::path(out_dir) / "verify.json").string(),
                         panto::VerificationJson(results));
  std::printf("%s: %zu checks, wrote %s/verify.json\n", every ? "all pass" : "FAILURES",
              chosen.size(), out_dir.c_str());
  return every ? 0 : kExitFailure;
}

// `panto report`: the paper's Tables 1-5 beside the given runs, on stdout and in FILE.
int Report(const std::vector<std::string>& dirs, const std::string& out_file) {
  const std::string report = panto::PaperComparisonReport(dirs);
  std::fputs(report.c_str(), stdout);
  if (!out_file.empty()) {
    panto::WriteTextFileAtomic(out_file, report);
    std::fprintf(stderr, "wrote %s\n", out_file.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any OpenMP region: a passive wait unless the user chose one (panto/core/threads.h).
  // Only the commands that can run the flow solver's parallel loops need it: the re-execution
  // doubles a command's start-up (0.15 s of loading libraries), which `validate`, `keys` or
  // `calibrate` (no windowed model) have no reason to pay.
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "run" || command == "flow" || command == "sweep" || command == "excite" ||
      command == "verify")
    panto::ApplyWaitPolicy(argv);

  CLI::App app{
      "panto: pantograph-catenary dynamics of a high-speed train, in the open air and "
      "in tunnels"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("panto ") + PANTO_VERSION);

  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false, markdown = false;

  // A case file, or the name of a built-in example case (`panto cases`).
  const CLI::Validator case_file(
      [](std::string& path) -> std::string {
        std::error_code ec;
        if (std::filesystem::is_regular_file(path, ec)) return "";
        if (std::filesystem::exists(path, ec)) return "not a regular file: " + path;
        for (const auto& [name, doc] : panto::BuiltInCases())
          if (name == path) return "";
        return "no such case file, nor a built-in case of that name (panto cases lists them): " +
               path;
      },
      "FILE|CASE");
  auto* run = app.add_subcommand("run", "Run a case and write its run directory");
  run->add_option("case", case_path,
                  "Case file (YAML) or built-in case name; omitted: the built-in default case")
      ->check(case_file);
  run->add_option("--out,-o", out_dir, "Run directory (default: out/<case name>)");
  run->add_option("--set,-s", overrides, "Override a key: --set run.speed_mps=116.67")->take_all();
  run->add_flag("--verbose,-v", g_verbose, "Print every key's effective value");
  run->add_flag("--quiet,-q", quiet, "Print only the brief report");
  std::string resume_dir;
  run->add_option("--resume", resume_dir,
                  "Continue a coupled (aero_model: cfd) run from DIR/checkpoint.h5")
      ->check(CLI::ExistingDirectory);

  auto* track = app.add_subcommand(
      "track", "Synthesise the track irregularity and the car body's roof motion alone");
  track->add_option("case", case_path, "Case file with carbody.model: vehicle")
      ->required()
      ->check(case_file);
  track->add_option("--out,-o", out_dir, "Output directory (default: out/<case name>_track)");
  track->add_option("--set,-s", overrides, "Override a key")->take_all();
  track->add_flag("--verbose,-v", g_verbose, "Print every key's effective value");
  track->add_flag("--quiet,-q", quiet, "Print only the brief report");

  auto* tunnel = app.add_subcommand("tunnel", "Run the 1D train-tunnel flow alone");
  tunnel->add_option("case", case_path, "Case file with run.inflow: tunnel")
      ->required()
      ->check(case_file);
  tunnel->add_option("--out,-o", out_dir, "Output directory (default: out/<case name>_tunnel)");
  tunnel->add_option("--set,-s", overrides, "Override a key")->take_all();
  tunnel->add_flag("--verbose,-v", g_verbose, "Print every key's effective value");
  tunnel->add_flag("--quiet,-q", quiet, "Print only the brief report");

  auto* flow = app.add_subcommand("flow", "Run a 2D flow case alone (forces, probes, fields)");
  auto* flow_case =
      flow->add_option("case", case_path, "Flow case file (YAML with a flow: section)")
          ->check(CLI::ExistingFile);
  flow->add_option("--out,-o", out_dir, "Output directory (default: out/<case name>_flow)");
  flow->add_option("--set,-s", overrides, "Override a key: --set flow.time.dt_s=1e-4")->take_all();
  flow->add_flag("--quiet,-q", quiet, "Print only the brief report");
  std::string flow_resume_dir;
  flow->add_option("--resume", flow_resume_dir,
                   "Continue a stopped run from DIR/.partial/checkpoint.h5 "
                   "(flow.output.checkpoint_every_s > 0)")
      ->check(CLI::ExistingDirectory);

  auto* excite = app.add_subcommand(
      "excite", "Run a windowed aerodynamic model under prescribed panhead motion (snapshots.h5)");
  excite->add_option("case", case_path, "Case file with a windowed run.aero_model (cfd)")
      ->required()
      ->check(CLI::ExistingFile);
  excite->add_option("--out,-o", out_dir, "Output directory (default: out/<case name>_excite)");
  excite->add_option("--set,-s", overrides, "Override a key")->take_all();
  excite->add_flag("--verbose,-v", g_verbose, "Print every key's effective value");
  excite->add_flag("--quiet,-q", quiet, "Print only the brief report");

  auto* rom = app.add_subcommand("rom", "Aerodynamic surrogates: fit, inspect, check");
  rom->require_subcommand(1);
  auto* rom_fit = rom->add_subcommand("fit", "Fit a surrogate to full-order snapshot files");
  std::vector<std::string> rom_inputs;
  std::string rom_out;
  panto::rom::FitOptions fit_options;
  rom_fit->add_option("snapshots", rom_inputs, "snapshots.h5 files (panto run, excite, import)")
      ->required()
      ->check(CLI::ExistingFile);
  rom_fit->add_option("--out,-o", rom_out, "The surrogate file (HDF5)")->required();
  rom_fit->add_option("--lags", fit_options.lags, "Lag states per input (the motion part)");
  rom_fit->add_option("--modes", fit_options.shedding_pairs, "Shedding modes per run");
  rom_fit->add_option("--slow-modes", fit_options.slow_pairs,
                      "DMD modes below the shedding's band per run (fitted beside it)");
  std::string slow_band = "spectrum";
  rom_fit
      ->add_option("--slow-band", slow_band,
                   "The lift below the shedding's band: its measured spectrum (spectrum, the "
                   "default) or the slow DMD modes kept as lines (lines)")
      ->check(CLI::IsMember({"spectrum", "lines"}));
  rom_fit->add_option("--bagging", fit_options.bagging_members, "Bagged DMD fits per run");
  rom_fit->add_option("--skip", fit_options.run_skip_s,
                      "Leading seconds of each run left out: one for all (default 0.02) or one "
                      "per snapshot file");
  rom_fit->add_option("--seed", fit_options.seed,
                      "Seed of the bagging's subsets and of the slow band's phases");
  rom_fit->add_option("--threads", fit_options.threads,
                      "Records fitted at once (default 0: every usable core)");
  rom_fit->add_option("--min-cycles", fit_options.min_shedding_cycles_per_m,
                      "Lowest shedding peak, cycles per metre of air (default 1)");
  auto* rom_pod = rom->add_subcommand("pod", "POD of a run's stored flow fields (ParaView)");
  panto::rom::PodOptions pod_options;
  int pod_written = 10;
  std::string pod_input;
  rom_pod->add_option("snapshots", pod_input, "snapshots.h5 with /fields")
      ->required()
      ->check(CLI::ExistingFile);
  rom_pod->add_option("--out,-o", rom_out, "Output directory")->required();
  rom_pod->add_option("--energy", pod_options.energy, "Energy fraction the rank captures");
  rom_pod->add_option("--max-rank", pod_options.max_rank, "At most this many modes (0: any)");
  rom_pod->add_option("--write", pod_written, "Modes written to pod_modes.vtk");
  auto* rom_info = rom->add_subcommand("info", "Describe a surrogate file");
  std::string rom_file;
  rom_info->add_option("model", rom_file, "The surrogate file")
      ->required()
      ->check(CLI::ExistingFile);

  auto* rom_check = rom->add_subcommand(
      "check", "Rerun full-order runs with a surrogate and compare their statistics");
  std::vector<std::string> check_dirs;
  rom_check->add_option("model", rom_file, "The surrogate file")
      ->required()
      ->check(CLI::ExistingFile);
  rom_check->add_option("runs", check_dirs, "Run directories of full-order runs")
      ->required()
      ->check(CLI::ExistingDirectory);
  rom_check->add_option("--out,-o", out_dir, "Where rom_check.json, .md and figures go")
      ->required();
  double check_from_m = -1.0;
  rom_check
      ->add_option("--from-m", check_from_m,
                   "Statistics of both from this position on the line (m), not from each run's "
                   "own statistics stretch")
      ->check(CLI::NonNegativeNumber);

  int check_seeds = 1;
  rom_check
      ->add_option("--seeds", check_seeds,
                   "Rerun each run with this many seeds of the surrogate's slow band: its mean "
                   "and spread over them (default 1)")
      ->check(CLI::Range(1, 1000));

  auto* snapshots = app.add_subcommand("snapshots", "Snapshot files (training data)");
  snapshots->require_subcommand(1);
  auto* import = snapshots->add_subcommand(
      "import", "Turn a CSV of force histories (docs/file_formats.md) into a snapshots.h5");
  std::string import_csv, import_name;
  import->add_option("csv", import_csv, "The CSV file")->required()->check(CLI::ExistingFile);
  import->add_option("--out,-o", rom_out, "The snapshot file to write")->required();
  import->add_option("--name", import_name, "Case name in the file (default: the CSV's stem)");

  auto* calibrate = app.add_subcommand(
      "calibrate", "Fit case parameters to measured contact-force statistics (NLopt, Ceres)");
  CalibrateArgs calibrate_args;
  calibrate
      ->add_option("calibration", calibrate_args.file, "Calibration file (data/calibration/*.yaml)")
      ->required();
  calibrate->add_option("--out,-o", calibrate_args.out_dir,
                        "Calibration directory (default out/<calibration>)");
  calibrate->add_option("--threads,-j", calibrate_args.threads,
                        "Passages run at once (default: the usable cores)");
  calibrate->add_flag("--no-figures", calibrate_args.no_figures, "Write no PNG figures");
  calibrate->add_flag("--quiet,-q", calibrate_args.quiet, "Print only the result");
  auto* sweep = app.add_subcommand(
      "sweep", "Run a case over a grid or Latin hypercube of key values (threads, MPI ranks)");
  SweepArgs sweep_args;
  sweep->add_option("sweep", sweep_args.file, "Sweep file (data/sweeps/*.yaml)");
  sweep->add_option("--out,-o", sweep_args.out_dir, "Sweep directory (default out/<sweep>)");
  sweep->add_option("--resume", sweep_args.resume_dir,
                    "Continue a sweep that stopped, in its directory");
  sweep->add_option("--threads,-j", sweep_args.threads,
                    "Points at once on this rank (default: the usable cores)");
  sweep->add_option("--check", sweep_args.check,
                    "Rerun K points (the centre, the extremes) at full order and compare");
  sweep
      ->add_option("--check-dirs", sweep_args.check_dirs,
                   "Full-order run directories to compare the surrogate with")
      ->check(CLI::ExistingDirectory);
  sweep->add_flag("--no-figures", sweep_args.no_figures, "Write no PNG figures");
  sweep->add_flag("--quiet,-q", sweep_args.quiet, "Print only the result");

  auto* validate = app.add_subcommand("validate", "Check a case file without running it");
  validate->add_option("case", case_path, "Case file (YAML) or built-in case name")
      ->required()
      ->check(case_file);
  validate->add_option("--set,-s", overrides, "Override a key")->take_all();
  validate->add_flag("--verbose,-v", g_verbose, "Print every key's effective value");
  validate->add_flag("--quiet,-q", quiet, "Print only the verdict");

  auto* verify =
      app.add_subcommand("verify", "Run the verification ladder (checks with known answers)");
  std::vector<std::string> check_names;
  bool list_checks = false;
  verify->add_option("checks", check_names, "Checks to run (default: all)");
  verify->add_option("--out,-o", out_dir, "Where verify.json goes (default: out/verify)");
  verify->add_flag("--list", list_checks, "Name the checks and stop");

  auto* report = app.add_subcommand(
      "report", "Set runs of the paper's cases beside its Tables 1-5 (Markdown)");
  std::vector<std::string> report_dirs;
  std::string report_file;
  report->add_option("runs", report_dirs, "Run directories (one per paper row)")
      ->required()
      ->check(CLI::ExistingDirectory);
  report->add_option("--out,-o", report_file, "Also write the report to this file");

  auto* cases = app.add_subcommand(
      "cases", "List the built-in example cases (panto run NAME runs one by name)");
  auto* keys = app.add_subcommand(
      "keys", "List every key of case files and flow case files with unit, default and range");
  keys->add_flag("--markdown", markdown, "Print the reference page (docs/case_reference.md)");

  // Bare `panto`: what it can do, not an error.
  if (argc == 1) {
    std::fputs(app.help().c_str(), stdout);
    std::printf(
        "\nEach command's options: panto COMMAND --help. Cases: data/cases/ (README.md).\n");
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "panto: %s\n", e.what());
    return kExitBadInput;
  }

  try {
    if (run->parsed()) return Run(case_path, overrides, out_dir, quiet, resume_dir);
    if (track->parsed()) return Track(case_path, overrides, out_dir, quiet);
    if (tunnel->parsed()) return Tunnel(case_path, overrides, out_dir, quiet);
    if (flow->parsed()) {
      if (flow_resume_dir.empty() && !*flow_case)
        throw panto::Error("panto flow: give a case file, or --resume DIR");
      return Flow(case_path, overrides, out_dir, quiet, flow_resume_dir);
    }
    if (rom_fit->parsed()) {
      fit_options.slow_band =
          slow_band == "lines" ? panto::rom::SlowBand::kLines : panto::rom::SlowBand::kSpectrum;
      return RomFit(rom_inputs, rom_out, fit_options);
    }
    if (import->parsed()) {
      const std::string name =
          import_name.empty() ? std::filesystem::path(import_csv).stem().string() : import_name;
      const panto::SnapshotSet set = panto::rom::ImportSnapshotCsv(import_csv, name);
      panto::WriteSnapshots(rom_out, set);
      std::printf("%s: %zu samples, %.4g-%.4g s; wrote %s\n", import_csv.c_str(), set.size(),
                  set.time_s.front(), set.time_s.back(), rom_out.c_str());
      return 0;
    }
    if (rom_check->parsed()) {
      const panto::RomCheckSummary r =
          panto::CheckSurrogate(rom_file, check_dirs, out_dir, check_from_m, check_seeds);
      std::fputs(panto::RomCheckMarkdown(r).c_str(), stdout);
      std::printf("%s; wrote %s/rom_check.json\n", r.all_pass() ? "all pass" : "FAILURES",
                  out_dir.c_str());
      return r.all_pass() ? 0 : kExitFailure;
    }
    if (rom_pod->parsed()) return RomPod(pod_input, rom_out, pod_options, pod_written);
    if (rom_info->parsed()) {
      std::fputs(panto::rom::DescribeSurrogate(panto::rom::ReadSurrogate(rom_file)).c_str(),
                 stdout);
      return 0;
    }
    if (excite->parsed()) return Excite(case_path, overrides, out_dir, quiet);
    if (validate->parsed()) return Validate(case_path, overrides, quiet);
    if (sweep->parsed()) return Sweep(sweep_args);
    if (calibrate->parsed()) return Calibrate(calibrate_args);
    if (verify->parsed()) return Verify(check_names, out_dir, list_checks);
    if (report->parsed()) return Report(report_dirs, report_file);
    if (keys->parsed()) return Keys(markdown);
    if (cases->parsed()) {
      for (const auto& [name, doc] : panto::BuiltInCases())
        std::printf("%-36s %s\n", name.c_str(), doc.c_str());
      std::printf(
          "\npanto run NAME runs one (a file of that name here comes first); its text: "
          "data/cases/NAME.yaml\n");
      return 0;
    }
  } catch (const panto::Error& e) {
    std::fprintf(stderr, "panto: error: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitFailure;
}
