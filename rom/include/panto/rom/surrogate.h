// The input-output aerodynamic surrogate: the lift on each body of the panhead (strip+support,
// bracket; the panhead is their sum) driven by the bodies' vertical motion and the inflow,
// fitted to full-order snapshots (snapshots.h5) and run as a load model with a state.
//
// Non-dimensional, so that one model serves any air speed and density in its range: the lift
// of body b is the dynamic pressure q = rho U^2 / 2 times a coefficient c_b (m^2), time is
// measured in metres of air passed, s = integral U dt / L (L = reference_length_m), and the
// motion enters as the angle it gives the air, a_i = w_i / U (rad), and as the gap between the
// strips and the bracket, g = (z_strip_support - z_bracket) / L:
//
//   c_b(s) = cbar_b + sum_i D_bi a_i + G_b g + sum_ij C_bij x_ij + shedding_b(s),
//   dx_ij/ds = beta_j (a_i - x_ij)           (lags, beta_j > 0: stable by construction)
//   shedding_b(s) = sum_k 2 Re(A_bk exp(i omega_k s)) + slow_b(s)
//
// with neutral modes (bounded) above a cut (1 cycle per metre of air by default) and below it a
// stationary Gaussian realisation slow_b of the measured cross spectra (panto/rom/slow_band.h).
//
// The motion part is the air's stiffness and damping on the panhead (Roger's rational form
// with lag states, the unsteady aerodynamics of flutter analysis) and the gap's static
// interference (the strips' lift changes with their height over the bracket: a forced run
// that moves the two bodies apart by 30 mm shifts the strips' mean lift by 100 N, which
// without G lands in the slow band and the mean); the lag rates beta_j are
// shared by every body and speed and fitted with Ceres by variable projection, the
// coefficients linear least squares: cbar and G per trained speed, D and C shared by every
// speed (non-dimensional, so nearly speed-independent). The shedding part is
// the flow's own unsteadiness: optimized DMD (panto/rom/dmd.h, Ceres, stable bound) of what
// the motion part leaves, in metres of air, bagged for each frequency's standard deviation;
// each mode is then kept at its record-mean amplitude (a stationary flow neither grows nor
// decays) and each body's modes are scaled to the residual's variance, so the surrogate
// reproduces the lift's standard deviation and its spectral peaks, not the chaotic phase.
//
// Between trained speeds the coefficients are interpolated linearly in U; the two neighbours'
// shedding sets are both kept, weighted by the square roots of the interpolation weights, so
// that the variance (and the spectrum) is interpolated. Outside the trained range the end
// speed's coefficients are used and the model warns by how much it was out.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "panto/core/aero.h"
#include "panto/core/load_models.h"
#include "panto/core/snapshots.h"
#include "panto/rom/slow_band.h"

namespace panto::rom {

inline constexpr int kSurrogateBodies = 2;  // strip+support, bracket
inline constexpr int kSurrogateInputs = 2;  // their angles w / U

// A full-order run the surrogate was trained on (its provenance).
struct TrainingRun {
  std::string file, case_name, code_version;
  std::string case_hash;  // FNV-1a (64 bits, hex) of the case file as written
  double air_speed_mps = 0, air_speed_std_mps = 0, density_kgm3 = 0;
  double duration_s = 0;
  long samples = 0;  // used (after skip_s)
};

// The non-dimensional model at one trained air speed, and what its fit left.
struct SpeedPoint {
  double air_speed_mps = 0, density_kgm3 = 0;
  int runs = 0;
  Eigen::Vector2d mean_m2 = Eigen::Vector2d::Zero();    // cbar_b
  Eigen::Matrix2d direct_m2 = Eigen::Matrix2d::Zero();  // D (body x input), m^2 per rad
  Eigen::Vector2d gap_m2 = Eigen::Vector2d::Zero();     // G_b, m^2 per unit gap g
  Eigen::MatrixXd lag_m2;                               // C: 2 x (2 lags), input-major
  Eigen::VectorXd shedding_omega;                       // K, rad per metre of air
  Eigen::VectorXd shedding_omega_std;                   // K, the bagged spread
  Eigen::MatrixXcd shedding_amplitude_m2;               // 2 x K
  SlowSpectrum slow;  // below Surrogate::slow_cut_per_m; empty with --slow-band lines
  // The fit's report, per body: the lift coefficient's std, the fraction of its variance the
  // motion part explains, the residual's std; the DMD's relative residual.
  Eigen::Vector2d lift_std_m2 = Eigen::Vector2d::Zero();
  Eigen::Vector2d motion_explained = Eigen::Vector2d::Zero();
  Eigen::Vector2d residual_std_m2 = Eigen::Vector2d::Zero();
  double shedding_fit_residual = 0;
  int bagging_failed = 0;

  // The strongest shedding mode of body b (index into the modes), -1 if none.
  int DominantMode(int body) const;
};

struct Surrogate {
  double reference_length_m = 1.0;
  Eigen::VectorXd lag_rates;       // beta_j, per metre of air
  std::vector<SpeedPoint> points;  // ascending air speed
  std::vector<TrainingRun> runs;
  std::string code_version;
  double fit_wall_s = 0;
  // The slow band's edge, cycles per metre of air (0: no slow band; its modes are among the
  // shedding's), and the seed of its realisation's phases.
  double slow_cut_per_m = 0;
  unsigned slow_seed = 1;

  int lags() const { return static_cast<int>(lag_rates.size()); }
  double min_speed_mps() const { return points.front().air_speed_mps; }
  double max_speed_mps() const { return points.back().air_speed_mps; }
};

// How the surrogate carries the lift below the shedding's band (the broadband flow's slow part,
// which the pantograph responds to): as the records' cross spectra (slow_band.h), or as DMD
// modes kept neutral like the shedding's.
enum class SlowBand { kSpectrum, kLines };

struct FitOptions {
  int lags = 1;            // lag states per input, >= 0
  int shedding_pairs = 4;  // oscillating modes of the shedding per run, >= 1
  // DMD modes below the shedding's band (min_shedding_cycles_per_m) per run, >= 0: fitted
  // beside the shedding's so that the slow part does not leak into the motion part; kept in
  // the model with SlowBand::kLines, replaced by the spectrum with kSpectrum.
  int slow_pairs = 4;
  SlowBand slow_band = SlowBand::kSpectrum;
  double slow_segment_fraction = 0.5;  // Welch's segments of the slow band, of each record
  int bagging_members = 6;             // optimized DMD fits on random halves, >= 2
  unsigned seed = 1;
  double skip_s = 0.02;  // leading time of each run left out (the motion's ramp), >= 0
  // Instead: one skip for every run, or one per run (a coupled passage's settling, a forced
  // run's ramp); empty = skip_s.
  std::vector<double> run_skip_s;
  int decimate = 4;                        // the shedding's DMD takes every n-th sample, >= 1
  double min_shedding_cycles_per_m = 1.0;  // the shedding's peaks are above this, > 0
  double pool_tolerance = 0.02;  // runs whose air speeds differ less (relative) share a point
  int threads = 0;               // records fitted at once; 0 = panto's default (DefaultThreads)
  bool IsValid(std::string* error) const;
};

// A training run read for the fit: the snapshot file's name and its contents.
struct TrainingData {
  std::string file;
  SnapshotSet set;
};

// Reads snapshot files and checks that each holds the series the surrogate needs and no input
// or output it does not know. Throws panto::Error naming the file and the name.
std::vector<TrainingData> ReadTrainingData(const std::vector<std::string>& files);

// Fits the surrogate. `progress` (optional) receives a line per stage. Throws panto::Error for
// options out of range or runs too short to fit.
Surrogate FitSurrogate(const std::vector<TrainingData>& runs, const FitOptions& options,
                       const std::function<void(const std::string&)>& progress = {});

// The artefact (HDF5, atomic); Read throws panto::Error naming the file and the dataset.
void WriteSurrogate(const std::string& path, const Surrogate& s);
Surrogate ReadSurrogate(const std::string& path);
// What `panto rom info` prints: training runs, speeds, ranks, eigenvalues, fit errors.
std::string DescribeSurrogate(const Surrogate& s);

// The surrogate as a load model (run.aero_model: rom): state = the lag states (input-major),
// then the metres of air passed. Coupled to a pantograph it leaves the gap term out (G g):
// the lumped panhead is one body (g = 0), and the articulated pantograph's strips move
// centimetres over its bracket as the frame turns, far outside the few millimetres the forced
// runs identified G on, where G fed back into the linkage and threw its closed loop off
// (docs/rom.md). PredictLifts, driven by a record's own motion, applies it.
class SurrogateLoadModel final : public AeroLoadModel {
 public:
  // Each point's slow-band realisation: made from the surrogate (its slow_seed), or shared
  // with other models of the same surrogate and seed (a sweep's runs), as Realise made it.
  using Realisation = std::vector<SlowBandSeries>;  // per point
  explicit SurrogateLoadModel(Surrogate surrogate);
  SurrogateLoadModel(Surrogate surrogate, std::shared_ptr<const Realisation> slow);
  static std::shared_ptr<const Realisation> Realise(const Surrogate& surrogate);
  std::string name() const override { return "rom"; }
  AeroForces Evaluate(double t_s, double x_m, const AeroKinematics& kinematics,
                      const InflowState& inflow) const override;
  int state_size() const override { return kSurrogateInputs * surrogate_.lags() + 1; }
  void StartState(const InflowState& inflow, double* state) const override;
  AeroForces EvaluateWithState(double t_s, double x_m, const AeroKinematics& kinematics,
                               const InflowState& inflow, const double* state,
                               double* state_rate) const override;
  std::vector<std::string> Warnings() const override;
  const Surrogate& surrogate() const { return surrogate_; }
  // Whether the lifts take the gap term G g (off as a load model; PredictLifts turns it on).
  void ApplyGap(bool on) { apply_gap_ = on; }

 private:
  // The lower neighbour among the trained points and the weight of the upper one.
  void Bracket(double u_mps, int* lower, double* weight) const;
  AeroForces Forces(const AeroKinematics& k, const InflowState& inflow, const double* lag_states,
                    double air_m) const;

  Surrogate surrogate_;
  std::shared_ptr<const Realisation> slow_;       // empty series without a slow band
  mutable double below_mps_ = 0, above_mps_ = 0;  // the farthest excursions out of range
  bool apply_gap_ = false;
};

// The lifts the surrogate gives along a recorded input history (a forced-motion run's
// snapshots: its air and the bodies' velocities), its lag states and metres of air integrated
// exactly for inputs linear between samples, from rest: per body (strip+support, bracket), one
// value per sample. What `panto rom check` compares with a `panto excite` run.
std::array<std::vector<double>, kSurrogateBodies> PredictLifts(const Surrogate& surrogate,
                                                               const SnapshotSet& inputs);

// The default surrogate's file: $PANTO_DATA_DIR/surrogates/default.h5 when that exists, else
// the source tree's data/surrogates/default.h5 (the build knows where it is).
std::string DefaultSurrogatePath();

// Registers `rom` (aero.rom_file) in the load-model registry.
void RegisterRomLoadModels(LoadModelRegistry& registry);

}  // namespace panto::rom
