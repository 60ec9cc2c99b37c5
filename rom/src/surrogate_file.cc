// The surrogate's file (HDF5) and its description (`panto rom info`).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/rom/artefact.h"
#include "panto/rom/surrogate.h"

namespace fs = std::filesystem;

namespace panto::rom {

namespace {

void WriteVec(Hdf5Writer& h5, const std::string& name, const Eigen::VectorXd& v) {
  h5.WriteVector(name, {v.data(), v.data() + v.size()});
}
Eigen::VectorXd ReadVec(const Hdf5Reader& h5, const std::string& name) {
  const std::vector<double> v = h5.Vector(name);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A per-body pair (the fixed-size vectors of a point), its size checked before it is stored.
Eigen::Vector2d ReadPair(const Hdf5Reader& h5, const std::string& path, const std::string& name) {
  const Eigen::VectorXd v = ReadVec(h5, name);
  PANTO_CHECK(v.size() == kSurrogateBodies, path, ": ", name, " holds ", v.size(), " values, not ",
              kSurrogateBodies);
  return v;
}

}  // namespace

int SpeedPoint::DominantMode(int body) const {
  int best = -1;
  for (Eigen::Index k = 0; k < shedding_omega.size(); ++k)
    if (best < 0 ||
        std::abs(shedding_amplitude_m2(body, k)) > std::abs(shedding_amplitude_m2(body, best)))
      best = static_cast<int>(k);
  return best;
}

void WriteSurrogate(const std::string& path, const Surrogate& s) {
  Hdf5Writer h5(path);
  h5.WriteString("/kind", "panto aerodynamic surrogate");
  h5.WriteString("/code_version", s.code_version);
  h5.WriteScalar("/reference_length_m", s.reference_length_m);
  h5.WriteScalar("/fit_wall_s", s.fit_wall_s);
  WriteVec(h5, "/lag_rates", s.lag_rates);
  h5.WriteScalar("/slow_cut_per_m", s.slow_cut_per_m);
  h5.WriteScalar("/slow_seed", static_cast<double>(s.slow_seed));
  h5.WriteScalar("/runs/count", static_cast<double>(s.runs.size()));
  for (size_t i = 0; i < s.runs.size(); ++i) {
    const TrainingRun& r = s.runs[i];
    const std::string g = "/runs/" + std::to_string(i);
    h5.WriteString(g + "/file", r.file);
    h5.WriteString(g + "/case_name", r.case_name);
    h5.WriteString(g + "/code_version", r.code_version);
    h5.WriteString(g + "/case_hash", r.case_hash);
    h5.WriteVector(g + "/values", {r.air_speed_mps, r.air_speed_std_mps, r.density_kgm3,
                                   r.duration_s, static_cast<double>(r.samples)});
  }
  h5.WriteScalar("/points/count", static_cast<double>(s.points.size()));
  for (size_t i = 0; i < s.points.size(); ++i) {
    const SpeedPoint& p = s.points[i];
    const std::string g = "/points/" + std::to_string(i);
    h5.WriteVector(g + "/values", {p.air_speed_mps, p.density_kgm3, static_cast<double>(p.runs),
                                   p.shedding_fit_residual, static_cast<double>(p.bagging_failed)});
    WriteVec(h5, g + "/mean_m2", p.mean_m2);
    WriteMatrix(h5, g + "/direct_m2", p.direct_m2);
    WriteVec(h5, g + "/gap_m2", p.gap_m2);
    WriteMatrix(h5, g + "/lag_m2", p.lag_m2);
    WriteVec(h5, g + "/shedding_omega", p.shedding_omega);
    WriteVec(h5, g + "/shedding_omega_std", p.shedding_omega_std);
    WriteComplex(h5, g + "/shedding_amplitude_m2", p.shedding_amplitude_m2);
    WriteVec(h5, g + "/lift_std_m2", p.lift_std_m2);
    WriteVec(h5, g + "/motion_explained", p.motion_explained);
    WriteVec(h5, g + "/residual_std_m2", p.residual_std_m2);
    if (!p.slow.empty()) {
      WriteVec(h5, g + "/slow_frequency_per_m", p.slow.frequency_per_m);
      WriteComplex(h5, g + "/slow_density", p.slow.density);
    }
  }
  h5.Commit();
}

Surrogate ReadSurrogate(const std::string& path) {
  PANTO_CHECK(fs::exists(path), path, ": no such surrogate file");
  const Hdf5Reader h5(path);
  PANTO_CHECK(h5.Has("/kind") && h5.String("/kind") == "panto aerodynamic surrogate", path,
              ": not a panto surrogate (no /kind or another kind)");
  Surrogate s;
  s.code_version = h5.String("/code_version");
  s.reference_length_m = h5.Scalar("/reference_length_m");
  s.fit_wall_s = h5.Scalar("/fit_wall_s");
  s.lag_rates = ReadVec(h5, "/lag_rates");
  // Files from before the slow band have none (their slow modes are among the shedding's).
  if (h5.Has("/slow_cut_per_m")) {
    s.slow_cut_per_m = h5.Scalar("/slow_cut_per_m");
    s.slow_seed = static_cast<unsigned>(h5.Scalar("/slow_seed"));
    PANTO_CHECK(s.slow_cut_per_m >= 0, path, ": /slow_cut_per_m = ", s.slow_cut_per_m,
                ": must be >= 0");
  }
  const auto runs = static_cast<size_t>(h5.Scalar("/runs/count"));
  for (size_t i = 0; i < runs; ++i) {
    const std::string g = "/runs/" + std::to_string(i);
    TrainingRun r;
    r.file = h5.String(g + "/file");
    r.case_name = h5.String(g + "/case_name");
    r.code_version = h5.String(g + "/code_version");
    r.case_hash = h5.String(g + "/case_hash");
    const std::vector<double> v = h5.Vector(g + "/values");
    PANTO_CHECK(v.size() == 5, path, ": ", g, "/values holds ", v.size(), " values, not 5");
    r.air_speed_mps = v[0];
    r.air_speed_std_mps = v[1];
    r.density_kgm3 = v[2];
    r.duration_s = v[3];
    r.samples = static_cast<long>(v[4]);
    s.runs.push_back(r);
  }
  const auto points = static_cast<size_t>(h5.Scalar("/points/count"));
  PANTO_CHECK(points >= 1, path, ": a surrogate without trained speeds");
  const Eigen::Index lags = s.lag_rates.size();
  for (size_t i = 0; i < points; ++i) {
    const std::string g = "/points/" + std::to_string(i);
    SpeedPoint p;
    const std::vector<double> v = h5.Vector(g + "/values");
    PANTO_CHECK(v.size() == 5, path, ": ", g, "/values holds ", v.size(), " values, not 5");
    p.air_speed_mps = v[0];
    p.density_kgm3 = v[1];
    p.runs = static_cast<int>(v[2]);
    p.shedding_fit_residual = v[3];
    p.bagging_failed = static_cast<int>(v[4]);
    p.mean_m2 = ReadPair(h5, path, g + "/mean_m2");
    const Eigen::MatrixXd direct = ReadMatrix(h5, g + "/direct_m2");
    PANTO_CHECK(direct.rows() == kSurrogateBodies && direct.cols() == kSurrogateInputs, path, ": ",
                g, "/direct_m2 is ", direct.rows(), " x ", direct.cols(), ", not ",
                kSurrogateBodies, " x ", kSurrogateInputs);
    p.direct_m2 = direct;
    // A surrogate fitted before the gap was an input has none: G = 0.
    if (h5.Has(g + "/gap_m2")) p.gap_m2 = ReadPair(h5, path, g + "/gap_m2");
    p.lag_m2 = ReadMatrix(h5, g + "/lag_m2");
    p.shedding_omega = ReadVec(h5, g + "/shedding_omega");
    p.shedding_omega_std = ReadVec(h5, g + "/shedding_omega_std");
    p.shedding_amplitude_m2 = ReadComplex(h5, g + "/shedding_amplitude_m2");
    p.lift_std_m2 = ReadPair(h5, path, g + "/lift_std_m2");
    p.motion_explained = ReadPair(h5, path, g + "/motion_explained");
    p.residual_std_m2 = ReadPair(h5, path, g + "/residual_std_m2");
    if (h5.Has(g + "/slow_frequency_per_m")) {
      p.slow.frequency_per_m = ReadVec(h5, g + "/slow_frequency_per_m");
      p.slow.density = ReadComplex(h5, g + "/slow_density");
      PANTO_CHECK(
          p.slow.density.rows() == 3 && p.slow.density.cols() == p.slow.frequency_per_m.size(),
          path, ": ", g, ": the slow band's density is not 3 x its bins");
    }
    PANTO_CHECK(
        p.lag_m2.rows() == (lags ? kSurrogateBodies : p.lag_m2.rows()) &&
            p.lag_m2.cols() == kSurrogateInputs * lags &&
            (p.shedding_omega.size() == 0 || p.shedding_amplitude_m2.rows() == kSurrogateBodies) &&
            p.shedding_amplitude_m2.cols() == p.shedding_omega.size() &&
            p.shedding_omega_std.size() == p.shedding_omega.size(),
        path, ": ", g, ": the point's arrays do not fit together");
    PANTO_CHECK(i == 0 || p.air_speed_mps > s.points.back().air_speed_mps, path, ": ", g,
                ": air speeds not ascending");
    s.points.push_back(std::move(p));
  }
  return s;
}

std::string DescribeSurrogate(const Surrogate& s) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line,
                "aerodynamic surrogate (panto %s): %zu training run(s), %zu air speed(s) "
                "%.4g-%.4g m/s, %d lag(s) per input, fitted in %.1f s\n",
                s.code_version.c_str(), s.runs.size(), s.points.size(), s.min_speed_mps(),
                s.max_speed_mps(), s.lags(), s.fit_wall_s);
  out += line;
  out += "lag rates (per metre of air):";
  for (Eigen::Index j = 0; j < s.lag_rates.size(); ++j) {
    std::snprintf(line, sizeof line, " %.4g", s.lag_rates(j));
    out += line;
  }
  out += "\ntraining runs:\n";
  for (const TrainingRun& r : s.runs) {
    std::snprintf(line, sizeof line,
                  "  %-28s %8.3f m/s (std %.2g)  rho %.4g  %6.3f s  %6ld samples  case %s  "
                  "panto %s  %s\n",
                  r.case_name.c_str(), r.air_speed_mps, r.air_speed_std_mps, r.density_kgm3,
                  r.duration_s, r.samples, r.case_hash.c_str(), r.code_version.c_str(),
                  r.file.c_str());
    out += line;
  }
  out += "points (lift/q in m^2; strip+support | bracket):\n";
  for (const SpeedPoint& p : s.points) {
    std::snprintf(line, sizeof line,
                  "  %8.3f m/s: mean %+.4f | %+.4f  std %.4f | %.4f  motion explains %.1f %% | "
                  "%.1f %%  residual std %.4f | %.4f  DMD residual %.3f  bagging failures %d\n",
                  p.air_speed_mps, p.mean_m2(0), p.mean_m2(1), p.lift_std_m2(0), p.lift_std_m2(1),
                  100 * p.motion_explained(0), 100 * p.motion_explained(1), p.residual_std_m2(0),
                  p.residual_std_m2(1), p.shedding_fit_residual, p.bagging_failed);
    out += line;
    std::snprintf(line, sizeof line,
                  "    motion (per rad; strip's, bracket's angle): direct %+.4f %+.4f | %+.4f "
                  "%+.4f\n    gap (per metre of gap over L): %+.4f | %+.4f\n",
                  p.direct_m2(0, 0), p.direct_m2(0, 1), p.direct_m2(1, 0), p.direct_m2(1, 1),
                  p.gap_m2(0), p.gap_m2(1));
    out += line;
    for (int j = 0; j < s.lags(); ++j) {
      std::snprintf(line, sizeof line, "      lag %d: %+.4f %+.4f | %+.4f %+.4f\n", j,
                    p.lag_m2(0, j), p.lag_m2(0, s.lags() + j), p.lag_m2(1, j),
                    p.lag_m2(1, s.lags() + j));
      out += line;
    }
    for (Eigen::Index k = 0; k < p.shedding_omega.size(); ++k) {
      const double hz =
          p.shedding_omega(k) * p.air_speed_mps / (2 * std::numbers::pi * s.reference_length_m);
      const double hz_std =
          p.shedding_omega_std(k) * p.air_speed_mps / (2 * std::numbers::pi * s.reference_length_m);
      std::snprintf(line, sizeof line,
                    "    shedding mode %ld: %.4g rad/m (%.1f +- %.1f Hz), amplitude %.4f | %.4f\n",
                    static_cast<long>(k), p.shedding_omega(k), hz, hz_std,
                    2 * std::abs(p.shedding_amplitude_m2(0, k)),
                    2 * std::abs(p.shedding_amplitude_m2(1, k)));
      out += line;
    }
    if (!p.slow.empty()) {
      const Eigen::Vector2d v = SlowBandVariance(p.slow, s.slow_cut_per_m);
      std::snprintf(line, sizeof line,
                    "    slow band below %.3g cycles per metre of air (%.1f Hz): RMS %.4f | %.4f, "
                    "%ld bins of %.3g cycles/m\n",
                    s.slow_cut_per_m, s.slow_cut_per_m * p.air_speed_mps / s.reference_length_m,
                    std::sqrt(v(0)), std::sqrt(v(1)),
                    static_cast<long>(p.slow.frequency_per_m.size()), p.slow.frequency_per_m(0));
      out += line;
    }
  }
  return out;
}

}  // namespace panto::rom
