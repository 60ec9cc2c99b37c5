// Fitting the surrogate (panto/rom/surrogate.h): training records made non-dimensional, the
// motion part by variable projection in Ceres, the shedding and slow modes by bagged optimized
// DMD, fitted in turn.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include <ceres/ceres.h>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/keys.h"
#include "panto/core/spectrum.h"
#include "panto/core/threads.h"
#include "panto/rom/dmd.h"
#include "panto/rom/slow_band.h"
#include "panto/rom/surrogate.h"
#include "surrogate_names.h"

namespace panto::rom {

namespace {

using Complex = std::complex<double>;
using namespace detail;

// The outputs a surrogate knows: a full-order run's (panto/flow/cfd_aero.h) or an import's.
const std::set<std::string>& KnownOutputs() {
  static const std::set<std::string> names = {"lift_strip_support_n", "drag_strip_support_n",
                                              "lift_bracket_n",       "drag_bracket_n",
                                              "lift_panhead_n",       "drag_panhead_n"};
  return names;
}

std::string Hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

// One run turned non-dimensional: angles, the gap, lift coefficients and metres of air, after
// skip_s.
struct Record {
  Eigen::VectorXd air_m;        // s, metres of air / L
  Eigen::MatrixXd angle;        // N x 2: w_i / U
  Eigen::VectorXd gap;          // N: (z_strip_support - z_bracket) / L
  Eigen::MatrixXd coefficient;  // N x 2: lift_b / q
  double speed = 0, speed_std = 0, density = 0;
};

Record MakeRecord(const TrainingData& run, double skip_s, double length_m) {
  const SnapshotSet& s = run.set;
  size_t first = 0;
  while (first < s.size() && s.time_s[first] < s.time_s.front() + skip_s) ++first;
  const auto n = static_cast<Eigen::Index>(s.size() - first);
  PANTO_CHECK(n >= 64, run.file, ": ", n, " samples after the first ", FormatReal(skip_s),
              " s; a training run needs at least 64");
  const std::vector<double>& u = s.inputs.at("u_rel_mps");
  const std::vector<double>& rho = s.inputs.at("rho_kgm3");
  Record r;
  r.air_m.resize(n);
  r.angle.resize(n, kSurrogateInputs);
  r.gap.resize(n);
  r.coefficient.resize(n, kSurrogateBodies);
  const std::vector<double>& z_strip = s.inputs.at(kPositionNames[0]);
  const std::vector<double>& z_bracket = s.inputs.at(kPositionNames[1]);
  double sum = 0, sum2 = 0, sum_rho = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const size_t i = first + static_cast<size_t>(j);
    PANTO_CHECK(u[i] >= kSlowestAirMps, run.file, ": u_rel_mps = ", FormatReal(u[i]),
                " at t = ", FormatReal(s.time_s[i]),
                " s; a training run needs air moving past the panhead");
    const double q = 0.5 * rho[i] * u[i] * u[i];
    for (int k = 0; k < kSurrogateInputs; ++k)
      r.angle(j, k) = s.inputs.at(kVelocityNames[k])[i] / u[i];
    r.gap(j) = (z_strip[i] - z_bracket[i]) / length_m;
    for (int b = 0; b < kSurrogateBodies; ++b)
      r.coefficient(j, b) = s.outputs.at(kLiftNames[b])[i] / q;
    r.air_m(j) = j == 0 ? 0.0
                        : r.air_m(j - 1) +
                              0.5 * (u[i] + u[i - 1]) * (s.time_s[i] - s.time_s[i - 1]) / length_m;
    sum += u[i];
    sum2 += u[i] * u[i];
    sum_rho += rho[i];
  }
  r.speed = sum / static_cast<double>(n);
  r.speed_std = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - r.speed * r.speed));
  r.density = sum_rho / static_cast<double>(n);
  return r;
}

// The lag states of a record for lag rates beta: x' = beta (a - x) with a linear between
// samples (first-order hold, exact), from x = a at the first sample.
Eigen::MatrixXd LagStates(const Record& r, const Eigen::VectorXd& beta) {
  const Eigen::Index n = r.air_m.size(), lags = beta.size();
  Eigen::MatrixXd x(n, kSurrogateInputs * lags);
  for (int i = 0; i < kSurrogateInputs; ++i)
    for (Eigen::Index j = 0; j < lags; ++j) {
      const Eigen::Index c = i * lags + j;
      x(0, c) = r.angle(0, i);
      for (Eigen::Index m = 1; m < n; ++m) {
        const double h = beta(j) * (r.air_m(m) - r.air_m(m - 1));
        const double a = std::exp(-h);
        const double a0 = r.angle(m - 1, i), a1 = r.angle(m, i);
        const double hold = h > 1e-8 ? (1.0 - a) / h : 1.0 - 0.5 * h;
        x(m, c) = a * x(m - 1, c) + (1.0 - a) * a0 + (a1 - a0) * (1.0 - hold);
      }
    }
  return x;
}

// The regressors [1, a_s, a_b, gap, lag states] of a record.
Eigen::MatrixXd Regressors(const Record& r, const Eigen::VectorXd& beta) {
  const Eigen::Index n = r.air_m.size();
  Eigen::MatrixXd phi(n, 2 + kSurrogateInputs + kSurrogateInputs * beta.size());
  phi.col(0).setOnes();
  phi.middleCols(1, kSurrogateInputs) = r.angle;
  phi.col(1 + kSurrogateInputs) = r.gap;
  phi.rightCols(kSurrogateInputs * beta.size()) = LagStates(r, beta);
  return phi;
}

// The shedding's modes of a record as basis functions in metres of air (cos, sin; growing or
// decaying as fitted): fitted together with the motion part, so that the shedding, ten times the
// motion's lift, does not leak into the motion's coefficients over a finite record.
struct SheddingBasis {
  Eigen::VectorXd sigma, omega;  // per metre of air
};

Eigen::MatrixXd SheddingColumns(const Record& r, const SheddingBasis& basis) {
  const Eigen::Index n = r.air_m.size(), k = basis.omega.size();
  Eigen::MatrixXd theta(n, 2 * k);
  for (Eigen::Index m = 0; m < k; ++m)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double e = std::exp(basis.sigma(m) * r.air_m(j)), a = basis.omega(m) * r.air_m(j);
      theta(j, 2 * m) = e * std::cos(a);
      theta(j, 2 * m + 1) = e * std::sin(a);
    }
  return theta;
}

using Points = std::vector<std::vector<const Record*>>;  // the records of each trained speed
using Bases = std::vector<std::vector<SheddingBasis>>;   // their shedding's modes

// The linear least squares of every record at once for lag rates beta: a mean and a gap
// coefficient per trained speed, the motion part's coefficients (shared by every speed:
// non-dimensional, the air's derivatives of a bluff body barely depend on the speed, and the
// shedding's noise, a hundred times the motion's lift, leaves too little in one run to resolve a
// dependence), and each record's shedding modes beside them. The gap's coefficient is per
// speed: the SA section's two states answer the gap on different bodies (the strips below
// 120 m/s, the bracket in its high-lift state above; docs/rom.md), so one shared G fits
// neither. A point whose runs hold the gap at zero (a coupled passage of the lumped
// pantograph, whose panhead is one body) gets G = 0 (the least squares' basic solution).
// Returns per point [mean; D^T; G^T; C^T] (rows) and fills, per point and record, what the
// motion part leaves (the shedding included: the DMD's data) and what the whole fit leaves.
std::vector<Eigen::MatrixXd> SolveAll(const Points& points, const Bases& shedding,
                                      const Eigen::VectorXd& beta,
                                      std::vector<std::vector<Eigen::MatrixXd>>* motion_residuals,
                                      std::vector<std::vector<Eigen::MatrixXd>>* residuals) {
  const auto np = static_cast<Eigen::Index>(points.size());
  // Regressors' columns: 0 the mean, 1..2 the angles, 3 the gap, then the lag states.
  constexpr Eigen::Index kGapColumn = 1 + kSurrogateInputs;
  const Eigen::Index lags = kSurrogateInputs * beta.size();
  const Eigen::Index shared = kSurrogateInputs + lags;  // D and C
  Eigen::Index rows = 0, cols = 2 * np + shared;
  for (size_t g = 0; g < points.size(); ++g)
    for (size_t k = 0; k < points[g].size(); ++k) {
      rows += points[g][k]->air_m.size();
      if (!shedding[g].empty()) cols += 2 * shedding[g][k].omega.size();
    }
  // Columns: [the points' means | the points' gaps | D | C | each record's shedding].
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(rows, cols), c(rows, kSurrogateBodies);
  Eigen::Index at = 0, at_extra = 2 * np + shared;
  for (size_t g = 0; g < points.size(); ++g)
    for (size_t k = 0; k < points[g].size(); ++k) {
      const Record& r = *points[g][k];
      const Eigen::Index n = r.air_m.size(), gi = static_cast<Eigen::Index>(g);
      const Eigen::MatrixXd reg = Regressors(r, beta);
      phi.block(at, gi, n, 1) = reg.col(0);
      phi.block(at, np + gi, n, 1) = reg.col(kGapColumn);
      phi.block(at, 2 * np, n, kSurrogateInputs) = reg.middleCols(1, kSurrogateInputs);
      phi.block(at, 2 * np + kSurrogateInputs, n, lags) = reg.rightCols(lags);
      if (!shedding[g].empty()) {
        const Eigen::MatrixXd sc = SheddingColumns(r, shedding[g][k]);
        phi.block(at, at_extra, n, sc.cols()) = sc;
        at_extra += sc.cols();
      }
      c.middleRows(at, n) = r.coefficient;
      at += n;
    }
  const Eigen::MatrixXd theta = phi.colPivHouseholderQr().solve(c);
  std::vector<Eigen::MatrixXd> out;
  if (motion_residuals) motion_residuals->assign(points.size(), {});
  if (residuals) residuals->assign(points.size(), {});
  at = 0;
  for (size_t g = 0; g < points.size(); ++g) {
    const auto gi = static_cast<Eigen::Index>(g);
    Eigen::MatrixXd t(2 + shared, kSurrogateBodies);  // in the regressors' order
    t.row(0) = theta.row(gi);
    t.middleRows(1, kSurrogateInputs) = theta.middleRows(2 * np, kSurrogateInputs);
    t.row(kGapColumn) = theta.row(np + gi);
    t.bottomRows(lags) = theta.middleRows(2 * np + kSurrogateInputs, lags);
    out.push_back(t);
    for (const Record* r : points[g]) {
      const Eigen::Index n = r->air_m.size();
      if (motion_residuals)  // the mean, gap and motion columns of phi, without the shedding's
        (*motion_residuals)[g].push_back(r->coefficient - phi.block(at, gi, n, 1) * t.row(0) -
                                         phi.block(at, np + gi, n, 1) * t.row(kGapColumn) -
                                         phi.block(at, 2 * np, n, shared) *
                                             theta.middleRows(2 * np, shared));
      if (residuals) (*residuals)[g].push_back(r->coefficient - phi.middleRows(at, n) * theta);
      at += n;
    }
  }
  return out;
}

// The lag rates' bounds, per metre of air: slower than 100 m of air and a lag is a constant over
// any record; faster than 1/100 m and it is instantaneous (its state follows its input within
// the sampling), so D and C take it between them, and a lag there only makes the surrogate
// stiff for the integrator (at 100 m/s of air, a rate of 1e4 per second).
constexpr double kMinLagRate = 1e-2, kMaxLagRate = 1e2;

// Variable projection over the log lag rates: the residual of the whole linear fit.
struct LagResidual {
  const Points* points;
  const Bases* shedding;
  Eigen::Index parameters = 0;
  bool operator()(double const* const* p, double* out) const {
    Eigen::VectorXd beta(parameters);
    for (Eigen::Index j = 0; j < parameters; ++j) beta(j) = std::exp(p[0][j]);
    std::vector<std::vector<Eigen::MatrixXd>> res;
    SolveAll(*points, *shedding, beta, nullptr, &res);
    Eigen::Index at = 0;
    for (const auto& point : res)
      for (const Eigen::MatrixXd& r : point) {
        Eigen::Map<Eigen::MatrixXd>(out + at, r.rows(), r.cols()) = r;
        at += r.size();
      }
    return true;
  }
};

Eigen::VectorXd FitLagRates(const Points& points, const Bases& shedding,
                            const Eigen::VectorXd& start, long residuals) {
  const int lags = static_cast<int>(start.size());
  Eigen::VectorXd beta(lags);
  if (lags == 0) return beta;
  std::vector<double> p(static_cast<size_t>(lags));
  for (int j = 0; j < lags; ++j) p[static_cast<size_t>(j)] = std::log(start(j));
  auto* cost = new ceres::DynamicNumericDiffCostFunction<LagResidual, ceres::CENTRAL>(
      new LagResidual{&points, &shedding, lags});
  cost->AddParameterBlock(lags);
  cost->SetNumResiduals(static_cast<int>(residuals));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, p.data());
  for (int j = 0; j < lags; ++j) {
    problem.SetParameterLowerBound(p.data(), j, std::log(kMinLagRate));
    problem.SetParameterUpperBound(p.data(), j, std::log(kMaxLagRate));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 50;
  so.function_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  for (int j = 0; j < lags; ++j) beta(j) = std::exp(p[static_cast<size_t>(j)]);
  std::sort(beta.data(), beta.data() + lags);
  return beta;
}

// The shedding of one record's residual (N x 2): optimized DMD in metres of air, started from
// the strongest peaks of the residual's spectrum and bagged.
struct Shedding {
  SheddingBasis basis;  // every fitted pair as it was fitted (for the joint fit)
  Eigen::VectorXd omega, omega_std;
  Eigen::MatrixXcd amplitude;  // 2 x K, at the record-mean level
  double fit_residual = 0;
  int failed = 0;
};

// Modes below `drop_below_per_m` cycles per metre of air are fitted but not kept (the slow band
// carries that part); 0 keeps every mode.
Shedding FitShedding(const Record& r, const Eigen::MatrixXd& residual, const FitOptions& o,
                     bool bagged, double drop_below_per_m = 0.0) {
  const Eigen::Index n = residual.rows();
  const Eigen::Index m = (n + o.decimate - 1) / o.decimate;
  Eigen::MatrixXd x(kSurrogateBodies, m);
  Eigen::VectorXd s(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    x.col(j) = residual.row(j * o.decimate).transpose();
    s(j) = r.air_m(j * o.decimate);
  }
  // Initial frequencies: the highest peaks of both bodies' spectra (summed), in cycles per metre.
  const double ds = s(m - 1) / static_cast<double>(m - 1);
  WelchOptions welch;
  welch.segment_s = s(m - 1) / 4.0;
  Spectrum total;
  for (int b = 0; b < kSurrogateBodies; ++b) {
    std::vector<double> row(static_cast<size_t>(m));
    for (Eigen::Index j = 0; j < m; ++j) row[static_cast<size_t>(j)] = x(b, j);
    const Spectrum sp = WelchPsd(row, ds, welch);
    if (total.density.empty())
      total = sp;
    else
      for (size_t k = 0; k < sp.density.size(); ++k) total.density[k] += sp.density[k];
  }
  std::vector<double> peaks = DominantFrequencies(total, o.min_shedding_cycles_per_m,
                                                  static_cast<size_t>(o.shedding_pairs));
  PANTO_CHECK(!peaks.empty(), "rom fit: no shedding peak above ",
              FormatReal(o.min_shedding_cycles_per_m), " cycles per metre of air");
  // The broadband flow's slow part (the bracket's switching, below the shedding): what the
  // pantograph responds to, carried by modes of its own below the shedding's band.
  if (o.slow_pairs > 0) {
    int added = 0;
    for (double f : DominantFrequencies(total, 0.0, total.density.size()))
      if (f < o.min_shedding_cycles_per_m && added < o.slow_pairs) {
        peaks.push_back(f);
        ++added;
      }
  }
  Eigen::VectorXcd initial(2 * static_cast<Eigen::Index>(peaks.size()));
  for (size_t k = 0; k < peaks.size(); ++k) {
    const double omega = 2.0 * std::numbers::pi * peaks[k];
    initial(2 * static_cast<Eigen::Index>(k)) = Complex(-0.02 * omega, omega);
    initial(2 * static_cast<Eigen::Index>(k) + 1) = Complex(-0.02 * omega, -omega);
  }
  BaggingOptions bag;
  bag.members = o.bagging_members;
  bag.seed = o.seed;
  bag.fit.max_iterations = 100;
  bag.fit.function_tolerance = 1e-10;
  BaggedDmd fit;
  if (bagged) {
    fit = BaggedOptimizedDmd(x, s, initial, bag);
  } else {
    fit.model = OptimizedDmd(x, s, initial, bag.fit);
    fit.imag_std = Eigen::VectorXd::Zero(fit.model.rank());
  }
  Shedding out;
  out.failed = fit.failed_members;
  const Eigen::MatrixXd model = fit.model.Evaluate(s);
  out.fit_residual = (x - model).norm() / x.norm();
  // The positive-frequency member of each pair, at its record-mean amplitude.
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < fit.model.rank(); ++k)
    if (fit.model.eigenvalues(k).imag() > 0 &&
        fit.model.eigenvalues(k).imag() >= 2.0 * std::numbers::pi * drop_below_per_m)
      keep.push_back(k);
  const auto kk = static_cast<Eigen::Index>(keep.size());
  out.omega.resize(kk);
  out.omega_std.resize(kk);
  out.basis.sigma.resize(kk);
  out.basis.omega.resize(kk);
  out.amplitude.resize(kSurrogateBodies, kk);
  for (Eigen::Index c = 0; c < kk; ++c) {
    const Eigen::Index k = keep[static_cast<size_t>(c)];
    const Complex alpha = fit.model.eigenvalues(k);
    const double sigma = alpha.real();
    const double mean_square =
        std::abs(sigma) * s(m - 1) > 1e-12
            ? (std::exp(2.0 * sigma * s(m - 1)) - 1.0) / (2.0 * sigma * s(m - 1))
            : 1.0;
    out.omega(c) = alpha.imag();
    out.omega_std(c) = fit.imag_std(k);
    out.basis.sigma(c) = sigma;
    out.basis.omega(c) = alpha.imag();
    out.amplitude.col(c) =
        fit.model.modes.col(k) * fit.model.amplitudes(k) * std::sqrt(mean_square);
  }
  // Each body's modes scaled to the residual's variance: what the neutral modes leave out of a
  // broadband peak they carry as amplitude.
  for (int b = 0; b < kSurrogateBodies; ++b) {
    const double modelled = std::sqrt(2.0 * out.amplitude.row(b).squaredNorm());
    const double actual =
        std::sqrt((residual.col(b).array() - residual.col(b).mean()).square().mean());
    if (modelled > 0) out.amplitude.row(b) *= actual / modelled;
  }
  return out;
}

// ", slow band RMS a, b m^2" for the progress line ("" without one).
std::string SlowBandSummary(const SpeedPoint& p, double cut_per_m) {
  if (p.slow.empty()) return "";
  const Eigen::Vector2d v = SlowBandVariance(p.slow, cut_per_m);
  return "; slow band RMS " + FormatReal(std::sqrt(v(0))) + ", " + FormatReal(std::sqrt(v(1))) +
         " m^2";
}

}  // namespace

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    *error = what;
    return false;
  };
  if (lags < 0) return fail("--lags = " + std::to_string(lags) + ": must be >= 0");
  if (shedding_pairs < 1)
    return fail("--modes = " + std::to_string(shedding_pairs) + ": must be >= 1");
  if (bagging_members < 2)
    return fail("--bagging = " + std::to_string(bagging_members) + ": must be >= 2");
  if (skip_s < 0) return fail("--skip = " + FormatReal(skip_s) + ": must be >= 0");
  if (decimate < 1) return fail("--decimate = " + std::to_string(decimate) + ": must be >= 1");
  if (slow_pairs < 0)
    return fail("--slow-modes = " + std::to_string(slow_pairs) + ": must be >= 0");
  if (!(min_shedding_cycles_per_m > 0))
    return fail("minimum shedding frequency " + FormatReal(min_shedding_cycles_per_m) +
                ": must be > 0");
  if (!(slow_segment_fraction > 0 && slow_segment_fraction <= 1))
    return fail("slow band's segment fraction " + FormatReal(slow_segment_fraction) +
                ": must be in (0, 1]");
  for (double s : run_skip_s)
    if (s < 0) return fail("--skip = " + FormatReal(s) + ": must be >= 0");
  if (threads < 0) return fail("--threads = " + std::to_string(threads) + ": must be >= 0");
  if (!(pool_tolerance >= 0 && pool_tolerance < 1))
    return fail("pool tolerance " + FormatReal(pool_tolerance) + ": must be in [0, 1)");
  return true;
}

std::vector<TrainingData> ReadTrainingData(const std::vector<std::string>& files) {
  PANTO_CHECK(!files.empty(), "rom fit: no snapshot files given");
  std::set<std::string> known_inputs;
  for (const auto& [name, v] : WindowInputs(AeroWindow{})) known_inputs.insert(name);
  std::string known_list;
  for (const std::string& name : known_inputs)
    known_list += (known_list.empty() ? "" : ", ") + name;
  std::vector<TrainingData> runs;
  for (const std::string& file : files) {
    TrainingData run{file, ReadSnapshots(file)};
    for (const auto& [name, v] : run.set.inputs)
      PANTO_CHECK(known_inputs.count(name), file, ": input '", name,
                  "' is not one the surrogate knows (it knows: ", known_list, ")");
    for (const auto& [name, v] : run.set.outputs)
      PANTO_CHECK(KnownOutputs().count(name), file, ": output '", name,
                  "' is not one the surrogate knows (it knows lift_ and drag_ of strip_support, "
                  "bracket, panhead, in N)");
    for (const char* need : kRequiredInputs)
      PANTO_CHECK(run.set.inputs.count(need), file, ": no input '", need, "'");
    for (const char* need : kLiftNames)
      PANTO_CHECK(run.set.outputs.count(need), file, ": no output '", need, "'");
    runs.push_back(std::move(run));
  }
  return runs;
}

Surrogate FitSurrogate(const std::vector<TrainingData>& runs, const FitOptions& o,
                       const std::function<void(const std::string&)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::string error;
  PANTO_CHECK(o.IsValid(&error), "rom fit: ", error);
  PANTO_CHECK(!runs.empty(), "rom fit: no training runs");
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  PANTO_CHECK(o.run_skip_s.size() <= 1 || o.run_skip_s.size() == runs.size(),
              "rom fit: --skip gives ", o.run_skip_s.size(), " values for ", runs.size(),
              " snapshot files; give one for all or one per file");
  const int threads = ResolveThreads(o.threads);
  Surrogate sur;
  sur.code_version = PANTO_VERSION;
  const bool spectrum = o.slow_band == SlowBand::kSpectrum;
  sur.slow_cut_per_m = spectrum ? o.min_shedding_cycles_per_m : 0.0;
  sur.slow_seed = o.seed;
  std::vector<Record> records;
  for (size_t i = 0; i < runs.size(); ++i) {
    const TrainingData& run = runs[i];
    const double skip = o.run_skip_s.empty()       ? o.skip_s
                        : o.run_skip_s.size() == 1 ? o.run_skip_s.front()
                                                   : o.run_skip_s[i];
    records.push_back(MakeRecord(run, skip, sur.reference_length_m));
    const Record& r = records.back();
    TrainingRun t;
    t.file = run.file;
    t.case_name = run.set.case_name;
    t.code_version = run.set.code_version;
    t.case_hash = Hash(run.set.case_yaml);
    t.air_speed_mps = r.speed;
    t.air_speed_std_mps = r.speed_std;
    t.density_kgm3 = r.density;
    t.duration_s = run.set.time_s.back() - run.set.time_s.front();
    t.samples = static_cast<long>(r.air_m.size());
    sur.runs.push_back(t);
    say("read " + run.file + ": " + run.set.case_name + ", " + FormatReal(r.speed) + " m/s, " +
        std::to_string(t.samples) + " samples");
  }
  // Runs at (nearly) the same air speed share a point.
  std::vector<size_t> order(records.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return records[a].speed < records[b].speed; });
  std::vector<std::vector<size_t>> groups;
  for (size_t i : order) {
    if (!groups.empty() && records[i].speed - records[groups.back().front()].speed <=
                               o.pool_tolerance * records[groups.back().front()].speed)
      groups.back().push_back(i);
    else
      groups.push_back({i});
  }
  Points points;
  long residuals = 0;
  for (const auto& g : groups) {
    points.emplace_back();
    for (size_t i : g) {
      points.back().push_back(&records[i]);
      residuals += records[i].air_m.size() * kSurrogateBodies;
    }
  }
  // The motion part and the shedding fitted in turn: the lags with no shedding, the shedding
  // of what they leave, the lags again beside the shedding's modes, and so on; the last
  // shedding fit is bagged.
  Bases basis(points.size());
  Eigen::VectorXd start(o.lags);
  // Started spread over the reduced frequencies the motion band covers (0.3-3 rad per metre).
  for (int j = 0; j < o.lags; ++j)
    start(j) = 0.3 * std::pow(10.0, o.lags > 1 ? static_cast<double>(j) / (o.lags - 1) : 0.0);
  sur.lag_rates = FitLagRates(points, basis, start, residuals);
  constexpr int kPasses = 2;
  for (int pass = 0; pass < kPasses; ++pass) {
    std::vector<std::vector<Eigen::MatrixXd>> motion_res;
    SolveAll(points, basis, sur.lag_rates, &motion_res, nullptr);
    // Each record's shedding on its own thread (the records are independent).
    std::vector<std::pair<size_t, size_t>> records_of;
    for (size_t g = 0; g < points.size(); ++g) {
      basis[g].assign(motion_res[g].size(), {});
      for (size_t k = 0; k < motion_res[g].size(); ++k) records_of.emplace_back(g, k);
    }
    ParallelFor(records_of.size(), threads, [&](size_t i) {
      const auto [g, k] = records_of[i];
      basis[g][k] = FitShedding(*points[g][k], motion_res[g][k], o, false).basis;
    });
    sur.lag_rates = FitLagRates(points, basis, sur.lag_rates, residuals);
  }
  {
    std::string rates;
    for (Eigen::Index j = 0; j < sur.lag_rates.size(); ++j)
      rates += (j ? ", " : "") + FormatReal(sur.lag_rates(j));
    say("motion part: " + std::to_string(o.lags) + " lags per input, rates " + rates +
        " per metre of air");
    for (Eigen::Index j = 0; j < sur.lag_rates.size(); ++j)
      if (sur.lag_rates(j) > 0.99 * kMaxLagRate)
        say("warning: lag rate " + FormatReal(sur.lag_rates(j)) +
            " per metre of air is at its bound: the data see no lag there, and the surrogate "
            "is stiff for the integrator (--lags " +
            std::to_string(o.lags - 1) + " fits the same without it)");
  }
  std::vector<std::vector<Eigen::MatrixXd>> motion_res;
  const std::vector<Eigen::MatrixXd> thetas =
      SolveAll(points, basis, sur.lag_rates, &motion_res, nullptr);
  // Each trained speed's point on its own thread, reported in order after.
  std::vector<SpeedPoint> fitted(groups.size());
  std::vector<std::string> reports(groups.size());
  ParallelFor(groups.size(), threads, [&](size_t g) {
    const std::vector<Eigen::MatrixXd>& res = motion_res[g];
    const Eigen::MatrixXd& theta = thetas[g];
    SpeedPoint& p = fitted[g];
    p.runs = static_cast<int>(groups[g].size());
    double speed = 0, density = 0;
    for (size_t i : groups[g]) {
      speed += records[i].speed / p.runs;
      density += records[i].density / p.runs;
    }
    p.air_speed_mps = speed;
    p.density_kgm3 = density;
    p.mean_m2 = theta.row(0).transpose();
    p.direct_m2 = theta.middleRows(1, kSurrogateInputs).transpose();
    p.gap_m2 = theta.row(1 + kSurrogateInputs).transpose();
    p.lag_m2 = theta.bottomRows(kSurrogateInputs * o.lags).transpose();
    // What the motion part explains, over the point's records together.
    for (int b = 0; b < kSurrogateBodies; ++b) {
      double var_c = 0, var_r = 0;
      long n = 0;
      for (size_t k = 0; k < res.size(); ++k) {
        const Eigen::VectorXd c = points[g][k]->coefficient.col(b);
        var_c += (c.array() - p.mean_m2(b)).square().sum();
        var_r += (res[k].col(b).array() - res[k].col(b).mean()).square().sum();
        n += c.size();
      }
      p.lift_std_m2(b) = std::sqrt(var_c / static_cast<double>(n));
      p.residual_std_m2(b) = std::sqrt(var_r / static_cast<double>(n));
      p.motion_explained(b) = var_c > 0 ? 1.0 - var_r / var_c : 0.0;
    }
    // The shedding of each run; a pooled point keeps every run's modes at 1 / sqrt(runs).
    std::vector<Shedding> sheds;
    std::vector<SlowSpectrum> slow;
    for (size_t k = 0; k < res.size(); ++k) {
      sheds.push_back(FitShedding(*points[g][k], res[k], o, true, sur.slow_cut_per_m));
      if (spectrum)
        slow.push_back(EstimateSlowBand(points[g][k]->air_m, res[k], sur.slow_cut_per_m,
                                        o.slow_segment_fraction));
    }
    Eigen::Index modes = 0;
    for (const Shedding& s : sheds) modes += s.omega.size();
    p.shedding_omega.resize(modes);
    p.shedding_omega_std.resize(modes);
    p.shedding_amplitude_m2.resize(kSurrogateBodies, modes);
    Eigen::Index at = 0;
    for (const Shedding& s : sheds) {
      p.shedding_omega.segment(at, s.omega.size()) = s.omega;
      p.shedding_omega_std.segment(at, s.omega.size()) = s.omega_std;
      p.shedding_amplitude_m2.middleCols(at, s.omega.size()) =
          s.amplitude / std::sqrt(static_cast<double>(sheds.size()));
      p.shedding_fit_residual += s.fit_residual / static_cast<double>(sheds.size());
      p.bagging_failed += s.failed;
      at += s.omega.size();
    }
    if (spectrum) {
      // The shedding's modes now carry what the slow band does not: each body's variance less
      // the band's.
      p.slow = AverageSlowBands(slow);
      const Eigen::Vector2d slow_variance = SlowBandVariance(p.slow, sur.slow_cut_per_m);
      for (int b = 0; b < kSurrogateBodies; ++b) {
        const double modelled = 2.0 * p.shedding_amplitude_m2.row(b).squaredNorm();
        if (modelled > 0)
          p.shedding_amplitude_m2.row(b) *=
              std::sqrt(std::max(0.0, modelled - slow_variance(b)) / modelled);
      }
    }
    const int dom = p.DominantMode(0);
    reports[g] =
        ("point " + FormatReal(p.air_speed_mps) + " m/s (" + std::to_string(p.runs) +
         " run(s)): mean lift/q " + FormatReal(p.mean_m2(0)) + ", " + FormatReal(p.mean_m2(1)) +
         " m^2; motion explains " + FormatReal(100 * p.motion_explained(0)) + " %, " +
         FormatReal(100 * p.motion_explained(1)) + " %; strips' shedding " +
         (dom >= 0 ? FormatReal(p.shedding_omega(dom) * p.air_speed_mps /
                                (2 * std::numbers::pi * sur.reference_length_m))
                   : std::string("-")) +
         " Hz" + SlowBandSummary(p, sur.slow_cut_per_m));
  });
  for (size_t g = 0; g < groups.size(); ++g) {
    say(reports[g]);
    sur.points.push_back(std::move(fitted[g]));
  }
  sur.fit_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return sur;
}

}  // namespace panto::rom
