// `panto calibrate`: the parameters of a case that reproduce measured statistics, with what the
// measurements determine of them (docs/calibration.md).
//
// A calibration file names one or more base cases (each with its overrides, often its speed),
// the statistics measured on each (value and one-sigma uncertainty, or a measured contact-force
// time series they are computed from), and the parameters: any numeric case keys or list
// elements ("pantograph.masses_kg[0]"), each with bounds and a start, optionally tied (one value
// for several keys). The fit minimises chi^2 = sum ((model - measured) / sigma)^2: NLopt's
// global stage inside the bounds, then Ceres' bounded Levenberg-Marquardt finish, and Ceres'
// covariance at the optimum; a direction of the parameters that no measured statistic sees is
// reported as a non-identifiable combination. The calibration directory holds:
//   calibration.json  parameters (value, std, ci95, bounds hit, identifiable), correlations,
//                     non-identifiable combinations, each statistic measured and fitted,
//                     chi^2 and its p-value, evaluations, status (written last)
//   calibrated.yaml   the fitted parameters as a parameter set to include (one per section)
//   report.md         the same for people, with the figures
//   history.csv       every evaluation: stage, chi^2, parameters
//   statistics.png, convergence.png, correlation.png (with their gnuplot scripts)
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "panto/core/keys.h"

namespace panto {

// A measured statistic: a name of panto/cases/run.h's RunStatistics (contact_force_mean, ...).
struct MeasuredStatistic {
  std::string name;
  double value = 0;
  double sigma = 1;  // one-sigma uncertainty, > 0
};

struct CalibrationCase {
  std::string case_path;               // "" = the built-in default case
  std::vector<std::string> overrides;  // `set:`, then the calibration's aero_model
  std::vector<MeasuredStatistic> measured;
  std::string series_file;  // the measured time series the statistics came from, if any
  std::string label;        // "cases[0] (open_air_360_no_wind, 360 km/h)"
};

struct CalibrationParameter {
  std::vector<std::string> keys;  // the key, then the keys tied to it (all take its value)
  double start = 0, min = 0, max = 0;
  const std::string& key() const { return keys.front(); }
};

enum class GlobalMethod { kCrs2, kDirectL, kMlsl, kNone };
const EnumNames<GlobalMethod>& GlobalMethodNames();

struct CalibrationSpec {
  std::string name, source, text;  // the file's stem, path and text
  std::vector<CalibrationCase> cases;
  std::vector<CalibrationParameter> parameters;
  std::string aero_model;  // "" = each case's own
  GlobalMethod global = GlobalMethod::kCrs2;
  int global_evaluations = 0;  // 0 = 40 per parameter, at least 100
  int local_iterations = 50;   // Ceres iterations at most
  // Central-difference step of the Jacobian, as a fraction of each parameter's range: large
  // enough to step over the solver's tolerance noise and the statistics' kinks (a maximum that
  // moves from one sample to another), small against the range.
  double derivative_step = 1e-3;
  int seed = 1;  // NLopt's random stream (CRS2, MLSL)

  size_t residuals() const;  // measured statistics, over all cases
};

// Reads a calibration file. Throws panto::Error naming the file and the entry: an unknown
// entry or statistic, a case that does not load, a parameter that is not a numeric case key
// (with the nearest) or is given twice, bounds reversed, a start outside them, a parameter a
// case refuses at its start or bounds, no measurements, a time series that is missing, lacks
// its columns or holds a cell that is not a finite number.
CalibrationSpec LoadCalibration(const std::string& path);
CalibrationSpec ParseCalibration(const std::string& text, const std::string& source);

// The contact-force statistics of a measured series, the way a run computes them (the samples
// from run.start_position_m + run.stats_skip_m on): `force_n` with positions (or times at
// `speed_mps` from `start_m`). Throws naming `source` for too few samples.
std::vector<MeasuredStatistic> SeriesStatistics(const std::string& source,
                                                const std::vector<double>& position_m,
                                                const std::vector<double>& force_n,
                                                double first_position_m);

// The overrides that set parameter vector `x`: "key=value" (17 digits, so the value read back
// is x's to the bit) for every key of every parameter, tied keys included.
std::vector<std::string> ParameterOverrides(const CalibrationSpec& spec,
                                            const std::vector<double>& x);

// The fit of every statistic at a parameter vector: the passages of every case, in parallel.
// The roof motion and the tunnel flow are built once per case when no parameter changes them.
class CalibrationObjective {
 public:
  CalibrationObjective(const CalibrationSpec& spec, int threads);
  ~CalibrationObjective();
  CalibrationObjective(const CalibrationObjective&) = delete;
  CalibrationObjective& operator=(const CalibrationObjective&) = delete;

  struct Evaluation {
    bool ok = false;
    std::vector<double> statistics;  // model values, one per measured statistic (all cases)
    std::vector<double> residuals;   // (model - measured) / sigma
    double chi_square = 0;
    std::string failure;  // the first case's failure, when !ok
  };
  // The evaluations at parameter vectors `x` (physical units, one value per parameter), every
  // (x, case) passage on the thread pool. Counts them.
  std::vector<Evaluation> Evaluate(const std::vector<std::vector<double>>& x);
  Evaluation Evaluate(const std::vector<double>& x) {
    return Evaluate(std::vector<std::vector<double>>{x}).front();
  }

  size_t evaluations() const { return evaluations_; }
  size_t failures() const { return failures_; }
  int threads() const { return threads_; }
  bool reuses_inputs() const;  // roof motion and tunnel flow built once per case

 private:
  struct Impl;
  const CalibrationSpec& spec_;
  int threads_;
  size_t evaluations_ = 0, failures_ = 0;
  std::unique_ptr<Impl> impl_;
};

struct CalibrationOptions {
  std::string out_dir;
  int threads = 0;  // 0 = the usable cores
  bool figures = true;
  std::function<void(const std::string&)> progress;  // a line now and then
};

struct ParameterEstimate {
  std::string key;
  std::vector<std::string> tied;  // the keys tied to it
  double start = 0, min = 0, max = 0;
  double value = 0;
  std::optional<double> std;  // absent when not identifiable
  double ci95_low = 0, ci95_high = 0;
  std::string bound_hit;  // "", "min" or "max"
  bool identifiable = true;
};

struct StatisticFit {
  size_t case_index = 0;
  std::string name;
  double measured = 0, sigma = 0, fitted = 0;
  double residual_sigmas = 0;
};

// A combination of the parameters that changes no statistic (to the Jacobian's precision):
// moving every parameter by its `step` together leaves chi^2 as it is.
struct NonIdentifiable {
  std::vector<std::pair<std::string, double>> step;  // key, change in the key's unit
  double singular_value_ratio = 0;                   // to the largest
  std::string Describe() const;  // "+1 aero.bracket.cl = -2.1e-4 aero.bracket.area_m2 ..."
};

struct HistoryEntry {
  size_t evaluation = 0;
  std::string stage;  // start, global, local
  double chi_square = 0;
  bool ok = false;
  std::vector<double> x;
};

struct CalibrationResult {
  std::string status;   // converged, not_converged, failed
  std::string message;  // why, when not converged
  std::vector<ParameterEstimate> parameters;
  std::vector<std::vector<double>> correlation;  // NaN where a parameter is not identifiable
  std::vector<NonIdentifiable> non_identifiable;
  std::vector<StatisticFit> statistics;
  // Sensitivities: d(model statistic)/d(parameter) at the optimum, per statistic and parameter.
  std::vector<std::vector<double>> sensitivity;
  double chi_square = 0, chi_square_start = 0, chi_square_global = 0;
  int dof = 0;                    // measured statistics less the parameters determined
  std::optional<double> p_value;  // P(chi^2_dof >= chi^2); absent for dof = 0
  std::string global_method;
  size_t global_evaluations = 0, local_evaluations = 0, evaluations = 0, failed_evaluations = 0;
  int local_iterations = 0;
  std::string local_termination;  // Ceres' message
  std::string covariance;         // full rank, rank-deficient (k of n), or why none
  int threads = 1;
  bool reused_inputs = false;
  double wall_time_s = 0;
  std::vector<HistoryEntry> history;
  std::vector<std::string> warnings;
  bool ok() const { return status == "converged"; }
};

// Fits the spec. Throws panto::Error only for bad input; a fit that fails numerically or does
// not converge is the result's status. With options.out_dir, writes the calibration directory
// (refusing a directory that holds anything but an earlier calibration).
CalibrationResult Calibrate(const CalibrationSpec& spec, const CalibrationOptions& options);

// Creates `dir` for a calibration (before any passage runs): refuses a directory holding files
// that are not an earlier calibration's, and removes an earlier calibration's files.
void PrepareCalibrationDirectory(const std::string& dir);
// The calibration directory's files (Calibrate writes them when options.out_dir is set).
void WriteCalibration(const std::string& dir, const CalibrationSpec& spec,
                      const CalibrationResult& result, bool figures);

}  // namespace panto
