// `panto calibrate` and `panto sweep` (study_commands.h).
#include "study_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "panto/calibration/calibration.h"
#include "panto/cases/rom_check.h"
#include "panto/cases/sweep.h"
#include "panto/core/error.h"
#include "panto/core/threads.h"

namespace panto::cli {

// `panto calibrate`: the parameters that reproduce measured statistics, and how well the
// measurements determine them.

int Calibrate(const CalibrateArgs& a) {
  const panto::CalibrationSpec spec = panto::LoadCalibration(a.file);
  panto::CalibrationOptions o;
  o.out_dir = a.out_dir.empty() ? (std::filesystem::path("out") / spec.name).string() : a.out_dir;
  o.threads = a.threads;
  o.figures = !a.no_figures;
  if (!a.quiet) {
    std::printf(
        "panto calibrate: %s: %zu parameter(s) to %zu statistic(s) of %zu case(s), "
        "global %s then Ceres, %d thread(s)\n",
        spec.source.c_str(), spec.parameters.size(), spec.residuals(), spec.cases.size(),
        panto::NameOf(panto::GlobalMethodNames(), spec.global).c_str(),
        panto::ResolveThreads(a.threads));
    std::fflush(stdout);
    // The global stage's lines every 20 evaluations, each Ceres iteration.
    o.progress = [](const std::string& line) {
      std::printf("  %s\n", line.c_str());
      std::fflush(stdout);
    };
  }
  const panto::CalibrationResult r = panto::Calibrate(spec, o);
  std::printf("%s: chi^2 = %.6g (start %.6g), %d dof%s; %zu evaluations (%zu failed), %.1f s\n",
              r.status.c_str(), r.chi_square, r.chi_square_start, r.dof,
              r.p_value ? (", p = " + panto::FormatReal(*r.p_value)).c_str() : "", r.evaluations,
              r.failed_evaluations, r.wall_time_s);
  for (const auto& e : r.parameters) {
    if (e.std)
      std::printf("  %-40s %12.6g +- %-10.3g 95%% [%.6g, %.6g]%s\n", e.key.c_str(), e.value, *e.std,
                  e.ci95_low, e.ci95_high,
                  e.bound_hit.empty() ? "" : ("  at its " + e.bound_hit).c_str());
    else
      std::printf("  %-40s %12.6g (not identifiable)\n", e.key.c_str(), e.value);
  }
  for (const auto& n : r.non_identifiable)
    std::printf("  not identifiable: %s\n", n.Describe().c_str());
  for (const auto& s : r.statistics) {
    const std::string name =
        (spec.cases.size() > 1 ? "cases[" + std::to_string(s.case_index) + "] " : "") + s.name;
    std::printf("  %-34s measured %10.6g +- %-8.3g fitted %10.6g (%+.2f sigma)\n", name.c_str(),
                s.measured, s.sigma, s.fitted, s.residual_sigmas);
  }
  if (!r.message.empty())
    std::fprintf(stderr, "panto: calibration %s: %s\n", r.status.c_str(), r.message.c_str());
  PrintWarnings(r.warnings);
  std::printf("wrote %s/\n", o.out_dir.c_str());
  return r.ok() ? 0 : kExitFailure;
}

// `panto sweep`: a grid or hypercube of points, on threads and MPI ranks; rank 0 prints and
// writes, the other ranks only compute.

int Sweep(const SweepArgs& a) {
  std::unique_ptr<panto::SweepTransport> transport = panto::MakeSweepTransport();
  const bool root = transport->rank() == 0;
  panto::SweepSpec spec;
  panto::SweepOptions o;
  if (!a.resume_dir.empty()) {
    PANTO_CHECK(a.file.empty() && a.out_dir.empty(),
                "panto sweep --resume DIR takes the sweep from DIR: give no sweep file or --out");
    const std::string state = a.resume_dir + "/sweep_state.json";
    PANTO_CHECK(std::filesystem::is_regular_file(state), a.resume_dir,
                ": no sweep_state.json (not a sweep directory)");
    nlohmann::json saved;
    try {
      saved = nlohmann::json::parse(std::ifstream(state));
    } catch (const std::exception& e) {
      throw panto::Error(state + ": not JSON: " + e.what());
    }
    spec = panto::ParseSweep(saved.value("sweep_text", ""), saved.value("sweep_source", ""));
    o.out_dir = a.resume_dir;
    o.resume = true;
  } else {
    PANTO_CHECK(!a.file.empty(), "panto sweep: give a sweep file (or --resume DIR)");
    spec = panto::LoadSweep(a.file);
    o.out_dir = a.out_dir.empty() ? (std::filesystem::path("out") / spec.name).string() : a.out_dir;
  }
  o.threads = a.threads;
  o.check = a.check;
  o.check_dirs = a.check_dirs;
  o.figures = !a.no_figures;
  const std::vector<panto::SweepPoint> points = panto::SweepPoints(spec);
  if (root && !a.quiet) {
    std::printf("panto sweep: %s (%s): %zu points of %s, %s", spec.name.c_str(),
                spec.source.c_str(), points.size(),
                spec.base_case.empty() ? "the built-in case" : spec.base_case.c_str(),
                spec.aero_model.c_str());
    for (const auto& ax : spec.axes)
      std::printf("; %s: %zu values in [%g, %g]", ax.key.c_str(), ax.values.size(),
                  *std::min_element(ax.values.begin(), ax.values.end()),
                  *std::max_element(ax.values.begin(), ax.values.end()));
    std::printf("\n%s, %d threads per rank%s\n", transport->Describe().c_str(),
                panto::ResolveThreads(a.threads),
                panto::SweepHasMpi() ? "" : " (this panto is built without MPI)");
    std::fflush(stdout);
    // A line for every 10 % of the points, not for each of hundreds.
    const size_t every = std::max<size_t>(1, points.size() / 10);
    auto count = std::make_shared<size_t>(0);
    o.progress = [every, count, n = points.size()](const std::string& line) {
      if (line.rfind("point ", 0) == 0 && ++*count % every != 0 && *count != n) return;
      std::printf("  %s\n", line.c_str());
      std::fflush(stdout);
    };
  }
  panto::SweepSummary r;
  try {
    r = panto::RunSweep(spec, o, *transport);
  } catch (const std::exception& e) {
    // Over several ranks a rank that stops must not leave the others waiting for its rows.
    if (transport->size() > 1) {
      std::fprintf(stderr, "panto: error (rank %d): %s\n", transport->rank(), e.what());
      transport->Abort(kExitBadInput);
    }
    throw;
  }
  if (!root) return 0;
  std::printf(
      "%zu points: %zu ok, %zu failed, %zu errors (%zu from before --resume), %.2f s wall "
      "(%.2f s of point time)\n",
      r.points, r.ok, r.failed, r.errors, r.resumed, r.wall_time_s, r.point_time_sum_s);
  for (const auto& range : r.ranges)
    for (const char* c : {"contact_force_mean", "contact_force_std", "en50367_margin_n",
                          "tunnel_largest_pressure_change_pa"})
      if (range.column == c) std::printf("  %-34s in [%.6g, %.6g]\n", c, range.min, range.max);
  for (const auto& [w, n] : r.warnings)
    std::fprintf(stderr, "panto: warning: %zu points: %s\n", n, w.c_str());
  PrintWarnings(r.figure_warnings);
  if (r.check) {
    std::fputs(panto::RomCheckMarkdown(*r.check).c_str(), stdout);
    std::printf("full-order check: %s (%s/check/)\n", r.check->all_pass() ? "all pass" : "FAILURES",
                o.out_dir.c_str());
  }
  std::printf("wrote %s/\n", o.out_dir.c_str());
  return r.failed + r.errors == 0 ? 0 : kExitFailure;
}

}  // namespace panto::cli
