#include "panto/rom/surrogate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <set>

#include <ceres/ceres.h>

#include "panto/core/error.h"
#include "panto/core/io.h"
#include "panto/core/keys.h"
#include "panto/core/spectrum.h"
#include "panto/rom/artefact.h"
#include "panto/rom/dmd.h"

namespace fs = std::filesystem;

namespace panto::rom {

namespace {

using Complex = std::complex<double>;

constexpr const char* kLiftNames[kSurrogateBodies] = {"lift_strip_support_n", "lift_bracket_n"};
constexpr const char* kVelocityNames[kSurrogateInputs] = {"w_strip_support_mps", "w_bracket_mps"};
constexpr AeroBody kBodies[kSurrogateBodies] = {AeroBody::kStripSupport, AeroBody::kBracket};
// Below this air speed the surrogate gives no load (a train at rest: no coefficient means much).
constexpr double kSlowestAirMps = 1.0;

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

// One run turned non-dimensional: angles, lift coefficients and metres of air, after skip_s.
struct Record {
  Eigen::VectorXd air_m;        // s, metres of air / L
  Eigen::MatrixXd angle;        // N x 2: w_i / U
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
  r.coefficient.resize(n, kSurrogateBodies);
  double sum = 0, sum2 = 0, sum_rho = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const size_t i = first + static_cast<size_t>(j);
    PANTO_CHECK(u[i] >= kSlowestAirMps, run.file, ": u_rel_mps = ", FormatReal(u[i]),
                " at t = ", FormatReal(s.time_s[i]),
                " s; a training run needs air moving past the panhead");
    const double q = 0.5 * rho[i] * u[i] * u[i];
    for (int k = 0; k < kSurrogateInputs; ++k)
      r.angle(j, k) = s.inputs.at(kVelocityNames[k])[i] / u[i];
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

// The regressors [1, a_s, a_b, lag states] of a record.
Eigen::MatrixXd Regressors(const Record& r, const Eigen::VectorXd& beta) {
  const Eigen::Index n = r.air_m.size();
  Eigen::MatrixXd phi(n, 1 + kSurrogateInputs + kSurrogateInputs * beta.size());
  phi.col(0).setOnes();
  phi.middleCols(1, kSurrogateInputs) = r.angle;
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

// The linear least squares of every record at once for lag rates beta: a mean per trained
// speed, the motion part's coefficients (shared by every speed: non-dimensional, the air's
// derivatives of a bluff body barely depend on the speed, and the shedding's noise, a hundred
// times the motion's lift, leaves too little in one run to resolve a dependence), and each
// record's shedding modes beside them. Returns per point [mean; D^T; C^T] (rows) and fills, per
// point and record, what the motion part leaves (the shedding included: the DMD's data) and
// what the whole fit leaves.
std::vector<Eigen::MatrixXd> SolveAll(const Points& points, const Bases& shedding,
                                      const Eigen::VectorXd& beta,
                                      std::vector<std::vector<Eigen::MatrixXd>>* motion_residuals,
                                      std::vector<std::vector<Eigen::MatrixXd>>* residuals) {
  const auto np = static_cast<Eigen::Index>(points.size());
  const Eigen::Index motion = kSurrogateInputs + kSurrogateInputs * beta.size();
  Eigen::Index rows = 0, cols = np + motion;
  for (size_t g = 0; g < points.size(); ++g)
    for (size_t k = 0; k < points[g].size(); ++k) {
      rows += points[g][k]->air_m.size();
      if (!shedding[g].empty()) cols += 2 * shedding[g][k].omega.size();
    }
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(rows, cols), c(rows, kSurrogateBodies);
  Eigen::Index at = 0, at_extra = np + motion;
  for (size_t g = 0; g < points.size(); ++g)
    for (size_t k = 0; k < points[g].size(); ++k) {
      const Record& r = *points[g][k];
      const Eigen::Index n = r.air_m.size();
      const Eigen::MatrixXd reg = Regressors(r, beta);
      phi.block(at, static_cast<Eigen::Index>(g), n, 1) = reg.col(0);
      phi.block(at, np, n, motion) = reg.rightCols(motion);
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
    Eigen::MatrixXd t(1 + motion, kSurrogateBodies);
    t.row(0) = theta.row(static_cast<Eigen::Index>(g));
    t.bottomRows(motion) = theta.middleRows(np, motion);
    out.push_back(t);
    for (const Record* r : points[g]) {
      const Eigen::Index n = r->air_m.size();
      if (motion_residuals)
        (*motion_residuals)[g].push_back(
            r->coefficient - phi.block(at, static_cast<Eigen::Index>(g), n, 1) * t.row(0) -
            phi.block(at, np, n, motion) * t.bottomRows(motion));
      if (residuals) (*residuals)[g].push_back(r->coefficient - phi.middleRows(at, n) * theta);
      at += n;
    }
  }
  return out;
}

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
    problem.SetParameterLowerBound(p.data(), j, std::log(1e-2));
    problem.SetParameterUpperBound(p.data(), j, std::log(1e2));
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

Shedding FitShedding(const Record& r, const Eigen::MatrixXd& residual, const FitOptions& o,
                     bool bagged) {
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
    if (fit.model.eigenvalues(k).imag() > 0) keep.push_back(k);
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

double ShedAt(const Eigen::VectorXd& omega, const Eigen::MatrixXcd& amplitude, int body,
              double air_m) {
  double sum = 0;
  for (Eigen::Index k = 0; k < omega.size(); ++k) {
    const double c = std::cos(omega(k) * air_m), s = std::sin(omega(k) * air_m);
    const Complex a = amplitude(body, k);
    sum += 2.0 * (a.real() * c - a.imag() * s);
  }
  return sum;
}

void WriteVec(Hdf5Writer& h5, const std::string& name, const Eigen::VectorXd& v) {
  h5.WriteVector(name, {v.data(), v.data() + v.size()});
}
Eigen::VectorXd ReadVec(const Hdf5Reader& h5, const std::string& name) {
  const std::vector<double> v = h5.Vector(name);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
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
    for (const char* need : {"u_rel_mps", "rho_kgm3", kVelocityNames[0], kVelocityNames[1]})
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
  Surrogate sur;
  sur.code_version = PANTO_VERSION;
  std::vector<Record> records;
  for (const TrainingData& run : runs) {
    records.push_back(MakeRecord(run, o.skip_s, sur.reference_length_m));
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
    for (size_t g = 0; g < points.size(); ++g) {
      basis[g].clear();
      for (size_t k = 0; k < motion_res[g].size(); ++k)
        basis[g].push_back(FitShedding(*points[g][k], motion_res[g][k], o, false).basis);
    }
    sur.lag_rates = FitLagRates(points, basis, sur.lag_rates, residuals);
  }
  {
    std::string rates;
    for (Eigen::Index j = 0; j < sur.lag_rates.size(); ++j)
      rates += (j ? ", " : "") + FormatReal(sur.lag_rates(j));
    say("motion part: " + std::to_string(o.lags) + " lags per input, rates " + rates +
        " per metre of air");
  }
  std::vector<std::vector<Eigen::MatrixXd>> motion_res;
  const std::vector<Eigen::MatrixXd> thetas =
      SolveAll(points, basis, sur.lag_rates, &motion_res, nullptr);
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::vector<Eigen::MatrixXd>& res = motion_res[g];
    const Eigen::MatrixXd& theta = thetas[g];
    SpeedPoint p;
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
    for (size_t k = 0; k < res.size(); ++k)
      sheds.push_back(FitShedding(*points[g][k], res[k], o, true));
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
    const int dom = p.DominantMode(0);
    say("point " + FormatReal(p.air_speed_mps) + " m/s (" + std::to_string(p.runs) +
        " run(s)): mean lift/q " + FormatReal(p.mean_m2(0)) + ", " + FormatReal(p.mean_m2(1)) +
        " m^2; motion explains " + FormatReal(100 * p.motion_explained(0)) + " %, " +
        FormatReal(100 * p.motion_explained(1)) + " %; strips' shedding " +
        (dom >= 0 ? FormatReal(p.shedding_omega(dom) * p.air_speed_mps /
                               (2 * std::numbers::pi * sur.reference_length_m))
                  : std::string("-")) +
        " Hz");
    sur.points.push_back(std::move(p));
  }
  sur.fit_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return sur;
}

void WriteSurrogate(const std::string& path, const Surrogate& s) {
  Hdf5Writer h5(path);
  h5.WriteString("/kind", "panto aerodynamic surrogate");
  h5.WriteString("/code_version", s.code_version);
  h5.WriteScalar("/reference_length_m", s.reference_length_m);
  h5.WriteScalar("/fit_wall_s", s.fit_wall_s);
  WriteVec(h5, "/lag_rates", s.lag_rates);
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
    WriteMatrix(h5, g + "/lag_m2", p.lag_m2);
    WriteVec(h5, g + "/shedding_omega", p.shedding_omega);
    WriteVec(h5, g + "/shedding_omega_std", p.shedding_omega_std);
    WriteComplex(h5, g + "/shedding_amplitude_m2", p.shedding_amplitude_m2);
    WriteVec(h5, g + "/lift_std_m2", p.lift_std_m2);
    WriteVec(h5, g + "/motion_explained", p.motion_explained);
    WriteVec(h5, g + "/residual_std_m2", p.residual_std_m2);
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
    p.mean_m2 = ReadVec(h5, g + "/mean_m2");
    p.direct_m2 = ReadMatrix(h5, g + "/direct_m2");
    p.lag_m2 = ReadMatrix(h5, g + "/lag_m2");
    p.shedding_omega = ReadVec(h5, g + "/shedding_omega");
    p.shedding_omega_std = ReadVec(h5, g + "/shedding_omega_std");
    p.shedding_amplitude_m2 = ReadComplex(h5, g + "/shedding_amplitude_m2");
    p.lift_std_m2 = ReadVec(h5, g + "/lift_std_m2");
    p.motion_explained = ReadVec(h5, g + "/motion_explained");
    p.residual_std_m2 = ReadVec(h5, g + "/residual_std_m2");
    PANTO_CHECK(p.mean_m2.size() == kSurrogateBodies && p.direct_m2.rows() == kSurrogateBodies &&
                    p.direct_m2.cols() == kSurrogateInputs &&
                    p.lag_m2.rows() == (lags ? kSurrogateBodies : p.lag_m2.rows()) &&
                    p.lag_m2.cols() == kSurrogateInputs * lags &&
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
                  "%+.4f\n",
                  p.direct_m2(0, 0), p.direct_m2(0, 1), p.direct_m2(1, 0), p.direct_m2(1, 1));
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
  }
  return out;
}

SurrogateLoadModel::SurrogateLoadModel(Surrogate surrogate) : surrogate_(std::move(surrogate)) {
  PANTO_ASSERT(!surrogate_.points.empty());
}

void SurrogateLoadModel::Bracket(double u, int* lower, double* weight) const {
  const auto& p = surrogate_.points;
  const int n = static_cast<int>(p.size());
  if (u <= p.front().air_speed_mps) {
    below_mps_ = std::max(below_mps_, p.front().air_speed_mps - u);
    *lower = 0;
    *weight = 0.0;
    return;
  }
  if (u >= p.back().air_speed_mps) {
    above_mps_ = std::max(above_mps_, u - p.back().air_speed_mps);
    *lower = n - 1;
    *weight = 0.0;
    return;
  }
  int i = 0;
  while (i + 2 < n && p[static_cast<size_t>(i + 1)].air_speed_mps <= u) ++i;
  *lower = i;
  *weight = (u - p[static_cast<size_t>(i)].air_speed_mps) /
            (p[static_cast<size_t>(i + 1)].air_speed_mps - p[static_cast<size_t>(i)].air_speed_mps);
}

AeroForces SurrogateLoadModel::Forces(const AeroKinematics& k, const InflowState& inflow,
                                      const double* lag_states, double air_m) const {
  AeroForces f;
  const double u = inflow.u_rel_mps;
  if (u < kSlowestAirMps) return f;
  int i = 0;
  double w = 0;
  Bracket(u, &i, &w);
  const SpeedPoint& a = surrogate_.points[static_cast<size_t>(i)];
  const SpeedPoint& b = surrogate_.points[static_cast<size_t>(w > 0 ? i + 1 : i)];
  const double q = inflow.DynamicPressure();
  const int lags = surrogate_.lags();
  double angle[kSurrogateInputs];
  for (int in = 0; in < kSurrogateInputs; ++in)
    angle[in] = k.w_mps[static_cast<int>(kBodies[in])] / u;
  const double wa = std::sqrt(1.0 - w), wb = std::sqrt(w);
  for (int body = 0; body < kSurrogateBodies; ++body) {
    auto linear = [&](const SpeedPoint& p) {
      double c = p.mean_m2(body);
      for (int in = 0; in < kSurrogateInputs; ++in) {
        c += p.direct_m2(body, in) * angle[in];
        for (int j = 0; j < lags; ++j) {
          const double x = lag_states ? lag_states[in * lags + j] : angle[in];
          c += p.lag_m2(body, in * lags + j) * x;
        }
      }
      return c;
    };
    double c = (1.0 - w) * linear(a) + (w > 0 ? w * linear(b) : 0.0);
    if (lag_states) {
      c += wa * ShedAt(a.shedding_omega, a.shedding_amplitude_m2, body, air_m);
      if (w > 0) c += wb * ShedAt(b.shedding_omega, b.shedding_amplitude_m2, body, air_m);
    }
    f[kBodies[body]] = q * c;
  }
  return f;
}

AeroForces SurrogateLoadModel::Evaluate(double, double, const AeroKinematics& k,
                                        const InflowState& inflow) const {
  return Forces(k, inflow, nullptr, 0.0);
}

void SurrogateLoadModel::StartState(const InflowState&, double* state) const {
  std::fill(state, state + state_size(), 0.0);
}

AeroForces SurrogateLoadModel::EvaluateWithState(double, double, const AeroKinematics& k,
                                                 const InflowState& inflow, const double* state,
                                                 double* rate) const {
  const int lags = surrogate_.lags();
  const double u = inflow.u_rel_mps;
  const double per_s = u / surrogate_.reference_length_m;  // metres of air per second / L
  for (int in = 0; in < kSurrogateInputs; ++in) {
    const double angle = u >= kSlowestAirMps ? k.w_mps[static_cast<int>(kBodies[in])] / u : 0.0;
    for (int j = 0; j < lags; ++j)
      rate[in * lags + j] = per_s * surrogate_.lag_rates(j) * (angle - state[in * lags + j]);
  }
  rate[kSurrogateInputs * lags] = per_s;
  return Forces(k, inflow, state, state[kSurrogateInputs * lags]);
}

std::vector<std::string> SurrogateLoadModel::Warnings() const {
  std::vector<std::string> w;
  auto out = [&](double by, const char* side, double edge) {
    if (by > 0)
      w.push_back("rom: the air speed went " + FormatReal(by) + " m/s " + side +
                  " the surrogate's trained range (" + FormatReal(surrogate_.min_speed_mps()) +
                  "-" + FormatReal(surrogate_.max_speed_mps()) + " m/s); the coefficients of " +
                  FormatReal(edge) + " m/s were used there");
  };
  out(below_mps_, "below", surrogate_.min_speed_mps());
  out(above_mps_, "above", surrogate_.max_speed_mps());
  return w;
}

std::array<std::vector<double>, kSurrogateBodies> PredictLifts(const Surrogate& surrogate,
                                                               const SnapshotSet& in) {
  for (const char* need : {"u_rel_mps", "rho_kgm3", kVelocityNames[0], kVelocityNames[1]})
    PANTO_CHECK(in.inputs.count(need), "rom: the record has no input '", need, "'");
  const SurrogateLoadModel model(surrogate);
  const int lags = surrogate.lags();
  std::vector<double> state(static_cast<size_t>(model.state_size()), 0.0);
  std::array<std::vector<double>, kSurrogateBodies> lifts;
  const auto& u = in.inputs.at("u_rel_mps");
  const auto& rho = in.inputs.at("rho_kgm3");
  auto kinematics = [&](size_t i) {
    AeroKinematics k;
    for (int b = 0; b < kSurrogateInputs; ++b)
      k.w_mps[static_cast<int>(kBodies[b])] = in.inputs.at(kVelocityNames[b])[i];
    return k;
  };
  auto angle = [&](size_t i, int b) {
    return u[i] >= kSlowestAirMps ? in.inputs.at(kVelocityNames[b])[i] / u[i] : 0.0;
  };
  std::vector<double> rate(state.size());
  for (size_t i = 0; i < in.size(); ++i) {
    if (i > 0) {
      const double ds = 0.5 * (u[i] + u[i - 1]) * (in.time_s[i] - in.time_s[i - 1]) /
                        surrogate.reference_length_m;
      for (int b = 0; b < kSurrogateInputs; ++b)
        for (int j = 0; j < lags; ++j) {
          // The lag's exact step for an angle linear between the samples (first-order hold).
          const double h = surrogate.lag_rates(j) * ds, a = std::exp(-h);
          const double a0 = angle(i - 1, b), a1 = angle(i, b);
          const double hold = h > 1e-8 ? (1.0 - a) / h : 1.0 - 0.5 * h;
          double& x = state[static_cast<size_t>(b * lags + j)];
          x = a * x + (1.0 - a) * a0 + (a1 - a0) * (1.0 - hold);
        }
      state.back() += ds;
    }
    InflowState air;
    air.u_rel_mps = u[i];
    air.rho_kgm3 = rho[i];
    const AeroForces f =
        model.EvaluateWithState(in.time_s[i], 0.0, kinematics(i), air, state.data(), rate.data());
    for (int b = 0; b < kSurrogateBodies; ++b)
      lifts[static_cast<size_t>(b)].push_back(f[kBodies[b]]);
  }
  return lifts;
}

std::string DefaultSurrogatePath() {
  if (const char* dir = std::getenv("PANTO_DATA_DIR"); dir != nullptr && *dir != '\0') {
    const fs::path path = fs::path(dir) / "surrogates" / "default.h5";
    if (fs::exists(path)) return path.string();
  }
  return (fs::path(PANTO_SOURCE_DATA_DIR) / "surrogates" / "default.h5").string();
}

namespace {

struct RomOptions final : LoadModelOptions {
  std::string file;  // "" = the default surrogate
  std::unique_ptr<LoadModelOptions> Clone() const override {
    return std::make_unique<RomOptions>(*this);
  }
  void BindKeys(KeySchema& schema) override {
    schema.Path("aero.rom_file", &file,
                "rom: the surrogate (HDF5, from panto rom fit; default: data/surrogates/"
                "default.h5)");
  }
};

}  // namespace

void RegisterRomLoadModels(LoadModelRegistry& registry) {
  LoadModelEntry rom;
  rom.name = "rom";
  rom.doc =
      "the aerodynamic surrogate fitted to full-order runs (aero.rom_file; panto rom fit), its "
      "state integrated with the pantograph";
  rom.new_options = [] { return std::make_unique<RomOptions>(); };
  rom.make = [](const LoadModelOptions& o, const LoadModelContext&) {
    const std::string& file = static_cast<const RomOptions&>(o).file;
    const std::string path = file.empty() ? DefaultSurrogatePath() : file;
    PANTO_CHECK(fs::exists(path), "aero.rom_file = ", file.empty() ? "(default)" : file, ": ", path,
                " does not exist",
                file.empty() ? " (bash scripts/train_default_rom.sh regenerates it)" : "");
    return std::make_unique<SurrogateLoadModel>(ReadSurrogate(path));
  };
  registry.Add(std::move(rom));
}

}  // namespace panto::rom
