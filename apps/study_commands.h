// The study commands of panto: `panto calibrate` and `panto sweep` (parse, print, exit code;
// the work is panto::calibration's and panto::cases' sweeps).
#pragma once

#include <string>
#include <vector>

namespace panto::cli {

struct CalibrateArgs {
  std::string file, out_dir;
  int threads = 0;
  bool no_figures = false, quiet = false;
};
// Fits the calibration file; prints the parameters and statistics. Exit 0 converged, 1 not.
int Calibrate(const CalibrateArgs& a);

struct SweepArgs {
  std::string file, out_dir, resume_dir;
  int threads = 0, check = 0;
  std::vector<std::string> check_dirs;
  bool no_figures = false, quiet = false;
};
// Runs (or resumes) the sweep on threads and MPI ranks; rank 0 prints. Exit 1 if a point failed.
int Sweep(const SweepArgs& a);

}  // namespace panto::cli
