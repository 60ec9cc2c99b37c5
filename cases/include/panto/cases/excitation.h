// Prescribed panhead motion: what system identification of an aerodynamic model needs. A
// windowed model (run.aero_model: cfd) is advanced window by window with its bodies moving as
// the `excitation` section says, with no pantograph, and writes the same snapshots.h5 as a
// coupled passage: the surrogates (rom/) learn the air's stiffness and damping from it.
//
// The motion is a multisine (velocity lines of equal amplitude at multiples of 1 / period in
// [f_min, f_max], random phases, the strip+support and the bracket with independent phases,
// so that the two transfer functions are separable) or a recorded motion from a CSV file (a
// coupled run's timeseries.csv, say). Either starts from rest: a raised-cosine ramp over the
// first ramp_s multiplies the displacement, and the velocity is its exact derivative, so the
// first window continues the model's warm-up without a jump.
#pragma once

#include <string>
#include <vector>

#include "panto/core/aero.h"
#include "panto/core/keys.h"

namespace panto {

enum class ExcitationKind { kMultisine, kCsv };
const EnumNames<ExcitationKind>& ExcitationKindNames();

struct ExcitationOptions {
  ExcitationKind kind = ExcitationKind::kMultisine;
  double duration_s = 0.5;                 // length of the forced run, > 0
  double ramp_s = 0.02;                    // raised-cosine start from rest, >= 0
  double period_s = 0.5;                   // multisine: its period; lines every 1 / period_s
  double f_min_hz = 2.0, f_max_hz = 40.0;  // multisine: the band, 0 < f_min <= f_max
  double strip_velocity_rms_mps = 0.3;     // multisine: RMS of each body's velocity
  double bracket_velocity_rms_mps = 0.3;
  int seed = 1;          // multisine: the phases' draw
  std::string csv_file;  // csv: time_s, strip_displacement_m [, bracket_displacement_m]
  // Open air: the air speed at the end of the run, reached by a linear ramp from run.speed_mps
  // (0: run.speed_mps throughout). A tunnel case takes the 1D tunnel flow's air as it is.
  double end_air_speed_mps = 0.0;

  bool IsValid(std::string* error) const;
};
void BindKeys(KeySchema& schema, ExcitationOptions* options);

// The bodies' motion over time (strip+support and bracket; the arms stay still).
class PrescribedMotion {
 public:
  // Throws panto::Error naming the file for a CSV without its columns or with too few rows.
  explicit PrescribedMotion(const ExcitationOptions& options);
  AeroKinematics At(double t_s) const;
  // The lines of the multisine (Hz), empty for a recorded motion.
  const std::vector<double>& frequencies_hz() const { return frequencies_hz_; }

 private:
  // The unramped displacement and velocity of body b (0 strip+support, 1 bracket).
  void Raw(int b, double t_s, double* z, double* w) const;

  ExcitationOptions o_;
  std::vector<double> frequencies_hz_, amplitude_[2], phase_[2];  // velocity lines
  std::vector<double> time_s_, z_[2], w_[2];                      // recorded motion
};

}  // namespace panto
