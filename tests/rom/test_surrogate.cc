// The input-output surrogate (panto/rom/surrogate.h) against a system with a known answer, its
// file, its refusal of snapshots it does not know, and its closed loop with the pantograph.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "panto/cases/case.h"
#include "panto/cases/models.h"
#include "panto/cases/run.h"
#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/snapshots.h"
#include "panto/coupling/passage.h"
#include "panto/rom/import.h"
#include "panto/rom/surrogate.h"

namespace fs = std::filesystem;
using panto::rom::Surrogate;

namespace {

constexpr double kPi = std::numbers::pi;

// The known system, non-dimensional (panto/rom/surrogate.h): one lag per input.
struct Truth {
  double mean[2] = {-0.02, 0.04};
  double direct[2][2] = {{-0.30, 0.10}, {0.05, -0.20}};  // body x input
  double gap[2] = {-0.15, 0.25};                         // per unit gap (z_s - z_b) / L
  double beta = 0.5;                                     // per metre of air
  double lag[2][2] = {{0.20, -0.05}, {0.02, 0.10}};      // body x input
  double omega[2] = {18.0, 9.5};                         // rad per metre of air
  std::complex<double> amplitude[2][2] = {{{0.020, 0.010}, {0.008, -0.004}},
                                          {{-0.006, 0.012}, {0.015, 0.0}}};  // body x mode
};

// A training run of the known system at air speed u: the bodies' velocities are multisines
// (2-40 Hz), the lags integrated by RK4 on a grid ten times finer than the samples.
// `slow` > 0 adds to each body's lift coefficient a slow broadband part: an Ornstein-Uhlenbeck
// process in metres of air (standard deviation `slow`, correlation length kSlowLength), the
// bracket's half the strip's plus one of its own (slow / 2).
constexpr double kSlowLength = 0.5;  // m of air
panto::SnapshotSet SyntheticRun(const Truth& k, double u, double duration, unsigned seed,
                                double noise, double slow = 0.0) {
  const double dt = 1e-4, rho = 1.225, q = 0.5 * rho * u * u;
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> phase(0, 2 * kPi);
  std::normal_distribution<double> gauss(0, 1);
  double ph[2][20];
  for (auto& body : ph)
    for (double& p : body) p = phase(draw);
  auto velocity = [&](int i, double t) {
    double w = 0;
    for (int line = 0; line < 20; ++line)
      w += 0.5 * std::sqrt(2.0 / 20) * std::cos(2 * kPi * 2.0 * (line + 1) * t + ph[i][line]);
    return w;
  };
  auto position = [&](int i, double t) {  // the velocity's integral from 0
    double z = 0;
    for (int line = 0; line < 20; ++line) {
      const double omega = 2 * kPi * 2.0 * (line + 1);
      z += 0.5 * std::sqrt(2.0 / 20) / omega *
           (std::sin(omega * t + ph[i][line]) - std::sin(ph[i][line]));
    }
    return z;
  };
  panto::SnapshotSet s;
  s.case_name = "synthetic_" + std::to_string(static_cast<int>(u));
  s.case_yaml = "synthetic: " + std::to_string(u) + "\n";
  s.code_version = "test";
  double x[2] = {velocity(0, 0) / u, velocity(1, 0) / u};  // lags at rest on their inputs
  double ou[2] = {slow * gauss(draw), 0.5 * slow * gauss(draw)};
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int m = 0; m <= n; ++m) {
    const double t = m * dt, air = u * t;
    if (m > 0) {
      const int sub = 10;
      const double h = dt / sub;
      for (int j = 0; j < sub; ++j) {
        const double t0 = (m - 1) * dt + j * h;
        for (int i = 0; i < 2; ++i) {
          auto f = [&](double tt, double xx) { return u * k.beta * (velocity(i, tt) / u - xx); };
          const double k1 = f(t0, x[i]), k2 = f(t0 + h / 2, x[i] + h / 2 * k1),
                       k3 = f(t0 + h / 2, x[i] + h / 2 * k2), k4 = f(t0 + h, x[i] + h * k3);
          x[i] += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
      }
    }
    if (m > 0 && slow > 0) {
      // The exact Ornstein-Uhlenbeck step over u dt metres of air.
      const double a = std::exp(-u * dt / kSlowLength), e = std::sqrt(1.0 - a * a);
      ou[0] = a * ou[0] + e * slow * gauss(draw);
      ou[1] = a * ou[1] + e * 0.5 * slow * gauss(draw);
    }
    const double slow_part[2] = {ou[0], 0.5 * ou[0] + ou[1]};
    double lift[2];
    for (int b = 0; b < 2; ++b) {
      double c = k.mean[b] + slow_part[b] + k.gap[b] * (position(0, t) - position(1, t));
      for (int i = 0; i < 2; ++i) c += k.direct[b][i] * velocity(i, t) / u + k.lag[b][i] * x[i];
      for (int mode = 0; mode < 2; ++mode)
        c += 2 * std::real(k.amplitude[b][mode] *
                           std::exp(std::complex<double>(0, k.omega[mode] * air)));
      lift[b] = q * c + noise * gauss(draw);
    }
    s.Append(t,
             {{"u_rel_mps", u},
              {"p_pa", 101325},
              {"rho_kgm3", rho},
              {"z_strip_support_m", position(0, t)},
              {"w_strip_support_mps", velocity(0, t)},
              {"z_bracket_m", position(1, t)},
              {"w_bracket_mps", velocity(1, t)},
              {"z_roof_m", 0},
              {"w_roof_mps", 0}},
             {{"lift_strip_support_n", lift[0]},
              {"lift_bracket_n", lift[1]},
              {"lift_panhead_n", lift[0] + lift[1]}});
  }
  return s;
}

panto::rom::FitOptions KnownOptions() {
  panto::rom::FitOptions o;
  o.lags = 1;
  o.shedding_pairs = 2;
  o.slow_pairs = 0;  // the known system has no slow part
  o.slow_band = panto::rom::SlowBand::kLines;
  o.bagging_members = 4;
  o.skip_s = 0.0;
  return o;
}

Surrogate FitKnown(double noise, std::vector<double> speeds = {80.0, 120.0}) {
  const Truth truth;
  std::vector<panto::rom::TrainingData> runs;
  for (double u : speeds) runs.push_back({"synthetic", SyntheticRun(truth, u, 0.3, 7, noise)});
  return panto::rom::FitSurrogate(runs, KnownOptions());
}

}  // namespace

TEST(Surrogate, RecoversAKnownInputOutputSystemOnCleanData) {
  const Truth k;
  const Surrogate s = FitKnown(0.0);
  ASSERT_EQ(s.points.size(), 2u);
  ASSERT_EQ(s.lags(), 1);
  EXPECT_NEAR(s.lag_rates(0), k.beta, 1e-3 * k.beta);
  for (const auto& p : s.points) {
    for (int b = 0; b < 2; ++b) {
      EXPECT_NEAR(p.mean_m2(b), k.mean[b], 1e-5) << "body " << b << " at " << p.air_speed_mps;
      EXPECT_NEAR(p.gap_m2(b), k.gap[b], 2e-3) << "body " << b;
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(p.direct_m2(b, i), k.direct[b][i], 2e-3) << b << i;
        EXPECT_NEAR(p.lag_m2(b, i), k.lag[b][i], 2e-3) << b << i;
      }
    }
    ASSERT_EQ(p.shedding_omega.size(), 2);
    std::vector<double> omega = {p.shedding_omega(0), p.shedding_omega(1)};
    std::sort(omega.begin(), omega.end());
    EXPECT_NEAR(omega[0], k.omega[1], 1e-6 * k.omega[1]);
    EXPECT_NEAR(omega[1], k.omega[0], 1e-6 * k.omega[0]);
    // Each body's shedding amplitude: the modes' total RMS equals the truth's.
    for (int b = 0; b < 2; ++b) {
      const double truth_rms =
          std::sqrt(2 * (std::norm(k.amplitude[b][0]) + std::norm(k.amplitude[b][1])));
      // Scaled to the record's variance, which differs from the modes' ensemble variance by
      // their cross terms over a finite record (0.3 % here).
      EXPECT_NEAR(std::sqrt(2 * p.shedding_amplitude_m2.row(b).squaredNorm()), truth_rms,
                  1e-2 * truth_rms);
    }
  }
}

TEST(Surrogate, WithNoiseTheMotionPartIsEstimatedWithoutTheSheddingsBias) {
  // White noise of 2 N on lifts whose motion part is about 12 N and whose shedding is about
  // 200 N: the errors are statistical (they grow in proportion to the noise: 2 % in the lag
  // rate at 1 N, 8 % at 3 N, 60 % at 12 N on this record), not the shedding's leakage.
  const Truth k;
  const Surrogate s = FitKnown(2.0);
  EXPECT_NEAR(s.lag_rates(0), k.beta, 0.1 * k.beta);
  for (const auto& p : s.points)
    for (int b = 0; b < 2; ++b) {
      EXPECT_NEAR(p.mean_m2(b), k.mean[b], 1e-3);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(p.direct_m2(b, i), k.direct[b][i], 0.01);
        EXPECT_NEAR(p.direct_m2(b, i) + p.lag_m2(b, i), k.direct[b][i] + k.lag[b][i], 0.02);
      }
    }
}

TEST(Surrogate, DrivenByItsTrainingRecordItReproducesTheLiftsSampleBySample) {
  // Clean data of the model's own structure: the fitted lags, means, motion part and shedding
  // (its phase at the record's start included) give back each lift to a small fraction of its
  // standard deviation; what panto rom check does with a panto excite run. The prediction
  // starts its lags from rest, the record from its moving start: compared after four lag time
  // constants (0.1 s at 80 m/s).
  const Truth k;
  const panto::SnapshotSet run = SyntheticRun(k, 80.0, 0.3, 7, 0.0);
  const auto lifts = panto::rom::PredictLifts(FitKnown(0.0), run);
  for (int b = 0; b < 2; ++b) {
    const std::vector<double>& truth =
        run.outputs.at(b ? "lift_bracket_n" : "lift_strip_support_n");
    double worst = 0, mean = 0, var = 0;
    const double n = static_cast<double>(truth.size());
    for (double v : truth) mean += v / n;
    for (double v : truth) var += (v - mean) * (v - mean) / n;
    for (size_t i = 0; i < truth.size(); ++i)
      worst = std::max(worst, std::abs(lifts[b][i] - truth[i]));
    // What is left is the shedding's scaling to the record's variance (0.3 % of its lift, up to
    // 4 N of about 400 N here).
    EXPECT_LT(worst, 0.04 * std::sqrt(var)) << "body " << b;
  }
}

TEST(Surrogate, InterpolatesBetweenSpeedsAndWarnsOutsideTheirRange) {
  const Truth k;
  const panto::rom::SurrogateLoadModel model(FitKnown(0.0));
  panto::InflowState air;
  air.u_rel_mps = 100;
  const panto::AeroForces f = model.Evaluate(0, 0, {}, air);
  EXPECT_NEAR(f[panto::AeroBody::kStripSupport], air.DynamicPressure() * k.mean[0],
              1e-4 * air.DynamicPressure() * std::abs(k.mean[0]));
  EXPECT_TRUE(model.Warnings().empty());
  air.u_rel_mps = 150;
  model.Evaluate(0, 0, {}, air);
  ASSERT_EQ(model.Warnings().size(), 1u);
  EXPECT_NE(model.Warnings()[0].find("30 m/s above"), std::string::npos) << model.Warnings()[0];
}

TEST(Surrogate, TheGapMovesARecordsLiftsButNotACoupledPantographs) {
  // At a trained speed, at rest but for the strips 10 mm above the bracket. Driven by a record
  // (ApplyGap, as PredictLifts does) each body's lift is q (cbar_b + G_b g), and the bodies moved
  // together (the lumped panhead) change nothing; as a load model the gap term is left out.
  const Surrogate s = FitKnown(0.0);
  panto::rom::SurrogateLoadModel model(s);
  panto::InflowState air;
  air.u_rel_mps = s.points[0].air_speed_mps;
  const double q = air.DynamicPressure();
  panto::AeroKinematics apart, together;
  apart.z_m[static_cast<int>(panto::AeroBody::kStripSupport)] = 0.01;
  together.z_m[static_cast<int>(panto::AeroBody::kStripSupport)] = 0.01;
  together.z_m[static_cast<int>(panto::AeroBody::kBracket)] = 0.01;
  const panto::AeroBody bodies[2] = {panto::AeroBody::kStripSupport, panto::AeroBody::kBracket};
  const panto::AeroForces at_rest = model.Evaluate(0, 0, {}, air);
  const panto::AeroForces coupled = model.Evaluate(0, 0, apart, air);
  model.ApplyGap(true);
  const panto::AeroForces f_apart = model.Evaluate(0, 0, apart, air),
                          f_together = model.Evaluate(0, 0, together, air);
  for (int b = 0; b < 2; ++b) {
    EXPECT_NEAR(f_apart[bodies[b]] - at_rest[bodies[b]], q * s.points[0].gap_m2(b) * 0.01, 1e-9 * q)
        << b;
    EXPECT_NEAR(f_together[bodies[b]], at_rest[bodies[b]], 1e-12 * q) << b;
    EXPECT_EQ(coupled[bodies[b]], at_rest[bodies[b]]) << b;
  }
}

TEST(Surrogate, FileRoundTripIsBitForBit) {
  const Truth truth;
  panto::rom::FitOptions o = KnownOptions();
  o.slow_band = panto::rom::SlowBand::kSpectrum;
  o.seed = 5;
  std::vector<panto::rom::TrainingData> runs;
  for (double u : {80.0, 120.0}) runs.push_back({"synthetic", SyntheticRun(truth, u, 0.3, 7, 0.0)});
  const Surrogate s = panto::rom::FitSurrogate(runs, o);
  ASSERT_FALSE(s.points[0].slow.empty());
  const std::string path = (fs::temp_directory_path() / "panto_surrogate_roundtrip.h5").string();
  panto::rom::WriteSurrogate(path, s);
  const Surrogate r = panto::rom::ReadSurrogate(path);
  EXPECT_EQ(r.lag_rates, s.lag_rates);
  ASSERT_EQ(r.points.size(), s.points.size());
  for (size_t i = 0; i < s.points.size(); ++i) {
    const auto &a = s.points[i], &b = r.points[i];
    EXPECT_EQ(a.air_speed_mps, b.air_speed_mps);
    EXPECT_EQ(a.mean_m2, b.mean_m2);
    EXPECT_EQ(a.direct_m2, b.direct_m2);
    EXPECT_NE(a.gap_m2.norm(), 0.0);
    EXPECT_EQ(a.gap_m2, b.gap_m2);
    EXPECT_EQ(a.lag_m2, b.lag_m2);
    EXPECT_EQ(a.shedding_omega, b.shedding_omega);
    EXPECT_EQ(a.shedding_omega_std, b.shedding_omega_std);
    EXPECT_EQ(a.shedding_amplitude_m2, b.shedding_amplitude_m2);
    EXPECT_EQ(a.motion_explained, b.motion_explained);
    EXPECT_EQ(a.slow.frequency_per_m, b.slow.frequency_per_m);
    EXPECT_EQ(a.slow.density, b.slow.density);
  }
  EXPECT_EQ(r.slow_cut_per_m, s.slow_cut_per_m);
  EXPECT_EQ(r.slow_seed, s.slow_seed);
  ASSERT_EQ(r.runs.size(), s.runs.size());
  EXPECT_EQ(r.runs[0].case_hash, s.runs[0].case_hash);
  EXPECT_EQ(r.runs[1].case_name, "synthetic_120");
  fs::remove(path);
}

// The slow band (panto/rom/slow_band.h) of a record with a known broadband slow part: its
// variance below the cut and the bodies' covariance against the Ornstein-Uhlenbeck process's,
// G(f) = 4 sigma^2 l / (1 + (2 pi f l)^2), whose integral to the cut c is
// (2 sigma^2 / pi) atan(2 pi c l).
TEST(Surrogate, ItsSlowBandIsTheRecordsBroadbandSlowPart) {
  const Truth truth;
  const double sigma = 0.01;
  panto::rom::FitOptions o = KnownOptions();
  o.slow_band = panto::rom::SlowBand::kSpectrum;
  o.slow_pairs = 2;
  std::vector<panto::rom::TrainingData> runs;
  for (double u : {80.0, 120.0})
    runs.push_back({"synthetic", SyntheticRun(truth, u, 2.0, 11, 0.0, sigma)});
  const Surrogate s = panto::rom::FitSurrogate(runs, o);
  ASSERT_EQ(s.slow_cut_per_m, o.min_shedding_cycles_per_m);
  const double below = 2.0 / kPi * std::atan(2 * kPi * s.slow_cut_per_m * kSlowLength);
  for (const auto& p : s.points) {
    ASSERT_FALSE(p.slow.empty());
    const Eigen::Vector2d v = panto::rom::SlowBandVariance(p.slow, s.slow_cut_per_m);
    // 160-240 m of air, 320-480 correlation lengths: the variance's sampling error about 8 %.
    EXPECT_NEAR(v(0), below * sigma * sigma, 0.2 * below * sigma * sigma) << p.air_speed_mps;
    EXPECT_NEAR(v(1), 0.5 * below * sigma * sigma, 0.1 * below * sigma * sigma) << p.air_speed_mps;
    double covariance = 0;
    const double period = panto::rom::SlowBandPeriodM(s.slow_cut_per_m);
    for (int k = 1; k / period < s.slow_cut_per_m; ++k)
      covariance += panto::rom::SlowDensityAt(p.slow, k / period)(0, 1).real() / period;
    EXPECT_NEAR(covariance, 0.5 * below * sigma * sigma, 0.1 * below * sigma * sigma)
        << p.air_speed_mps;
    // The shedding's lines were not moved below the cut, and carry the rest of the variance.
    for (Eigen::Index k = 0; k < p.shedding_omega.size(); ++k)
      EXPECT_GE(p.shedding_omega(k), 2 * kPi * s.slow_cut_per_m);
    for (int b = 0; b < 2; ++b) {
      double shed = 0;
      for (int mode = 0; mode < 2; ++mode) shed += 2 * std::norm(truth.amplitude[b][mode]);
      const double above = (b == 0 ? 1.0 : 0.5) * (1 - below) * sigma * sigma;
      EXPECT_NEAR(2 * p.shedding_amplitude_m2.row(b).squaredNorm(), shed + above,
                  0.05 * (shed + above))
          << "body " << b << " at " << p.air_speed_mps;
    }
  }
}

TEST(Surrogate, TakesOneSkipForAllRunsOrOnePerRun) {
  const Truth truth;
  std::vector<panto::rom::TrainingData> runs;
  for (double u : {80.0, 120.0}) runs.push_back({"synthetic", SyntheticRun(truth, u, 0.3, 7, 0.0)});
  panto::rom::FitOptions o = KnownOptions();
  o.run_skip_s = {0.0, 0.1, 0.2};
  try {
    panto::rom::FitSurrogate(runs, o);
    FAIL() << "three skips for two runs were accepted";
  } catch (const panto::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--skip gives 3 values for 2 snapshot files"),
              std::string::npos)
        << e.what();
  }
  o.run_skip_s = {0.0, 0.1};
  const Surrogate s = panto::rom::FitSurrogate(runs, o);
  EXPECT_EQ(s.runs[0].samples, 3001);
  EXPECT_EQ(s.runs[1].samples, 2001);
}

TEST(Surrogate, RefusesSnapshotsWithNamesItDoesNotKnow) {
  const Truth k;
  const std::string path = (fs::temp_directory_path() / "panto_surrogate_unknown.h5").string();
  panto::SnapshotSet s = SyntheticRun(k, 100, 0.02, 1, 0);
  s.inputs["pitch_rad"] = std::vector<double>(s.size(), 0.0);
  panto::WriteSnapshots(path, s);
  try {
    panto::rom::ReadTrainingData({path});
    FAIL() << "an unknown input was accepted";
  } catch (const panto::Error& e) {
    EXPECT_NE(std::string(e.what()).find("input 'pitch_rad' is not one the surrogate knows"),
              std::string::npos)
        << e.what();
  }
  s = SyntheticRun(k, 100, 0.02, 1, 0);
  s.outputs.erase("lift_bracket_n");
  panto::WriteSnapshots(path, s);
  EXPECT_THROW(panto::rom::ReadTrainingData({path}), panto::Error);
  // The positions give the gap: a record without them is refused, naming the input.
  s = SyntheticRun(k, 100, 0.02, 1, 0);
  s.inputs.erase("z_bracket_m");
  panto::WriteSnapshots(path, s);
  try {
    panto::rom::ReadTrainingData({path});
    FAIL() << "a record without the bracket's position was accepted";
  } catch (const panto::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no input 'z_bracket_m'"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(Surrogate, ImportedCsvTrainsLikeTheSnapshotItCameFrom) {
  const Truth k;
  const panto::SnapshotSet s = SyntheticRun(k, 100, 0.3, 3, 0);
  panto::Table t;
  t.Add("time_s", s.time_s);
  for (const char* name : {"u_rel_mps", "rho_kgm3", "w_strip_support_mps", "w_bracket_mps"})
    t.Add(name, s.inputs.at(name));
  for (const char* name : {"lift_strip_support_n", "lift_bracket_n"})
    t.Add(name, s.outputs.at(name));
  const std::string csv = (fs::temp_directory_path() / "panto_import.csv").string();
  const Surrogate a = panto::rom::FitSurrogate({{"direct", s}}, KnownOptions());
  // Without positions the importer integrates the velocities (the trapezoidal rule): the gap
  // it gives is 1e-5 of the exact one off, and the fit follows.
  panto::WriteCsvAtomic(csv, t);
  const panto::SnapshotSet integrated = panto::rom::ImportSnapshotCsv(csv, "integrated");
  ASSERT_EQ(integrated.size(), s.size());
  const Surrogate c = panto::rom::FitSurrogate({{"integrated", integrated}}, KnownOptions());
  EXPECT_NEAR(a.lag_rates(0), c.lag_rates(0), 1e-4 * a.lag_rates(0));
  EXPECT_NEAR(a.points[0].gap_m2(0), c.points[0].gap_m2(0), 1e-4 * std::abs(k.gap[0]));
  // With them, the CSV keeps ten significant digits: the fits agree to about that.
  for (const char* name : {"z_strip_support_m", "z_bracket_m"}) t.Add(name, s.inputs.at(name));
  panto::WriteCsvAtomic(csv, t);
  const panto::SnapshotSet imported = panto::rom::ImportSnapshotCsv(csv, "imported");
  ASSERT_EQ(imported.size(), s.size());
  const Surrogate b = panto::rom::FitSurrogate({{"imported", imported}}, KnownOptions());
  EXPECT_NEAR(a.lag_rates(0), b.lag_rates(0), 1e-6 * a.lag_rates(0));
  EXPECT_NEAR(a.points[0].mean_m2(0), b.points[0].mean_m2(0), 1e-8);
  EXPECT_NEAR(a.points[0].gap_m2(0), b.points[0].gap_m2(0), 1e-6 * std::abs(k.gap[0]));
  t.Add("yaw_rad", std::vector<double>(t.rows(), 0.0));
  panto::WriteCsvAtomic(csv, t);
  EXPECT_THROW(panto::rom::ImportSnapshotCsv(csv, "bad"), panto::Error);
  fs::remove(csv);
}

// ---- the closed loop: the surrogate's state integrated with the pantograph on the catenary

namespace {

// Roof motion of random sines (0.5-20 Hz, up to 5 mm).
class RandomRoof final : public panto::BaseExcitation {
 public:
  explicit RandomRoof(std::mt19937& draw) {
    std::uniform_real_distribution<double> f(0.5, 20), a(0, 0.005), p(0, 2 * kPi);
    for (int k = 0; k < 3; ++k) lines_.push_back({2 * kPi * f(draw), a(draw), p(draw)});
  }
  std::string name() const override { return "random"; }
  panto::RoofMotion At(double t, double) const override {
    panto::RoofMotion r;
    for (const auto& l : lines_) {
      r.z_m += l.a * std::sin(l.w * t + l.p);
      r.w_mps += l.a * l.w * std::cos(l.w * t + l.p);
      r.a_mps2 -= l.a * l.w * l.w * std::sin(l.w * t + l.p);
    }
    return r;
  }

 private:
  struct Line {
    double w, a, p;
  };
  std::vector<Line> lines_;
};

// Air whose speed swings about u0 (a tunnel's waves) and may leave the trained range.
class SwingingAir final : public panto::TunnelFlow {
 public:
  SwingingAir(double u0, double swing, double hz) : u0_(u0), swing_(swing), w_(2 * kPi * hz) {}
  panto::InflowState InflowAt(double t) const override {
    panto::InflowState s;
    s.u_rel_mps = u0_ + swing_ * std::sin(w_ * t);
    return s;
  }
  std::string name() const override { return "swinging"; }

 private:
  double u0_, swing_, w_;
};

// `runs` closed-loop passages of `duration` s each, randomised; returns how many blew up.
int ClosedLoopBlowUps(const Surrogate& surrogate, int runs, double duration, unsigned seed) {
  const panto::rom::SurrogateLoadModel model(surrogate);
  const panto::Case c = panto::LoadCase(PANTO_SOURCE_DIR "/data/cases/coupled_open_360.yaml", {});
  const panto::Case linkage =
      panto::LoadCase(PANTO_SOURCE_DIR "/data/cases/open_air_360_no_wind_articulated.yaml", {});
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  int blown = 0;
  for (int r = 0; r < runs; ++r) {
    const double lo = surrogate.min_speed_mps(), hi = surrogate.max_speed_mps();
    const double u0 = lo + (hi - lo) * unit(draw);
    // A linkage below 140 m/s, with its case's uplift: faster, the surrogate's net downforce
    // (225 N at 155 m/s) exceeds it and pulls the strip off the wire to the linkage's stop
    // 0.85 m down, and an uplift raised to match throws a kicked linkage past its reach (the
    // pantograph's limits, not the surrogate's).
    const bool articulated = u0 < 140.0 && unit(draw) < 0.3;
    panto::PantographOptions po = articulated ? linkage.options.pantograph : c.options.pantograph;
    if (!articulated) {
      // A chain's uplift set for EN 50367's mean force at this speed over the surrogate's mean
      // lift, as a pantograph's aerodynamic adjustment does: with the case's 162 N a net
      // downforce above it pulls the strip off the wire for good (no end stop holds a chain).
      panto::InflowState at_rest;
      at_rest.u_rel_mps = u0;
      const double kmh = 3.6 * u0;
      po.static_uplift_n = 0.00097 * kmh * kmh + 70.0 - model.Evaluate(0, 0, {}, at_rest).panhead();
    }
    const auto pantograph = panto::MakePantograph(po);
    const panto::Catenary catenary(articulated ? linkage.options.catenary : c.options.catenary);
    const RandomRoof roof(draw);
    const SwingingAir air(u0, 0.1 * u0 * unit(draw), 0.5 + 5 * unit(draw));
    const panto::PassageModels models{pantograph.get(), &catenary, &model, &roof, &air};
    panto::PassageOptions o;
    o.speed_mps = u0;
    o.start_position_m = 50 * unit(draw);
    o.duration_s = duration;
    o.output_dt_s = 1e-3;
    o.integrator.rel_tol = 1e-6;
    o.integrator.abs_tol = 1e-8;
    // A random start: the pantograph at rest at equilibrium, then kicked (+-2 cm and m/s
    // through a chain's state, +-0.005 rad and rad/s through a linkage's), the surrogate's
    // lags and phase random too.
    panto::PassageSeries probe;
    o.duration_s = 4 * o.output_dt_s;
    panto::SimulatePassage(models, o, &probe);
    std::vector<double> y0(probe.state.begin(), probe.state.begin() + probe.state_size);
    for (int i = 0; i < pantograph->state_size(); ++i)
      y0[i] += (articulated ? 0.005 : 0.02) * (2 * unit(draw) - 1);
    for (size_t i = pantograph->state_size(); i < y0.size(); ++i)
      y0[i] = (i + 1 < y0.size() ? 0.01 : 100.0) * (2 * unit(draw) - 1);
    o.initial_state = y0;
    o.duration_s = duration;
    panto::PassageSeries s;
    const panto::PassageSummary summary = panto::SimulatePassage(models, o, &s);
    bool bounded = summary.ok();
    for (size_t i = 0; bounded && i < s.size(); ++i)
      bounded = std::isfinite(s.contact_force_n[i]) && std::abs(s.strip_displacement_m[i]) < 0.5 &&
                std::abs(s.lift_panhead_n[i]) < 2e4;
    if (!bounded) {
      ++blown;
      double zmax = 0, fmax = 0;
      for (size_t i = 0; i < s.size(); ++i) {
        zmax = std::max(zmax, std::abs(s.strip_displacement_m[i]));
        fmax = std::max(fmax, std::abs(s.lift_panhead_n[i]));
      }
      std::printf("run %d (u0 %.1f m/s, %s): %s; |z| up to %.3g m, |lift| up to %.3g N\n", r, u0,
                  articulated ? "linkage" : "chain", summary.BriefReport().c_str(), zmax, fmax);
    }
  }
  return blown;
}

Surrogate DefaultSurrogate() {
  const std::string path = PANTO_SOURCE_DIR "/data/surrogates/default.h5";
  return panto::rom::ReadSurrogate(path);
}

}  // namespace

TEST(SurrogateClosedLoop, FiftyRandomisedPassagesOfTenTrainingHorizonsStayBounded) {
  // Ten times the default campaign's 0.5 s runs, at speeds across its range.
  EXPECT_EQ(ClosedLoopBlowUps(DefaultSurrogate(), 50, 5.0, 11), 0);
}

// The 1000 (ctest -L long; about five minutes).
TEST(SurrogateClosedLoopLong, AThousandRandomisedPassagesStayBounded) {
  EXPECT_EQ(ClosedLoopBlowUps(DefaultSurrogate(), 1000, 5.0, 12), 0);
}

TEST(SurrogateLoadModel, AnyCaseRunsWithTheShippedSurrogateByOneOverride) {
  // `--set run.aero_model=rom` on the built-in default case: aero.rom_file defaults to
  // data/surrogates/default.h5, and over 8 s the shedding averages out of the panhead's mean
  // lift, which is then the surrogate's mean at 100 m/s (its 85 and 115 m/s points
  // interpolated) within 10 N.
  const panto::Case c = panto::LoadCase("", {"run.aero_model=rom"});
  const panto::RunResult r = panto::RunCase(c, "");
  ASSERT_TRUE(r.summary.ok()) << r.summary.outcome.failure;
  const panto::rom::SurrogateLoadModel model(DefaultSurrogate());
  panto::InflowState air;
  air.u_rel_mps = c.options.run.speed_mps;
  const double mean = model.Evaluate(0, 0, {}, air).panhead();
  EXPECT_NEAR(r.summary.Signal("lift_panhead")->stats.mean, mean, 10.0);
  EXPECT_GT(r.summary.Signal("lift_panhead")->stats.std, 100.0);  // the shedding is there
  EXPECT_TRUE(r.summary.warnings.empty());
}
