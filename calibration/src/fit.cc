// The fit (panto/calibration/calibration.h): NLopt's global stage, Ceres' bounded least-squares
// finish and Ceres' covariance, in the parameters scaled to their bounds (u = (x - min) /
// (max - min) in [0, 1]), so that one derivative step and one tolerance suit every parameter.
#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <unsupported/Eigen/SpecialFunctions>

#include "panto/calibration/calibration.h"
#include "panto/core/error.h"
#include "panto/core/threads.h"

namespace panto {

namespace {

// Below this fraction of the largest singular value of the whitened Jacobian a direction of
// the scaled parameters is not seen by the statistics: the central differences resolve about
// six digits of a statistic, so smaller singular values are the differences' noise. Ceres'
// covariance drops the same directions (its threshold is on the eigenvalues of J'J, squared).
constexpr double kNullSingularRatio = 1e-6;
// A parameter belongs to a non-identifiable combination when its share of the direction (in
// the scaled parameters) exceeds this.
constexpr double kNullShare = 0.1;

struct Scaling {
  std::vector<double> min, range;
  explicit Scaling(const CalibrationSpec& spec) {
    for (const auto& p : spec.parameters) {
      min.push_back(p.min);
      range.push_back(p.max - p.min);
    }
  }
  std::vector<double> ToX(const double* u) const {
    std::vector<double> x(min.size());
    for (size_t i = 0; i < x.size(); ++i) x[i] = min[i] + std::clamp(u[i], 0.0, 1.0) * range[i];
    return x;
  }
  std::vector<double> ToU(const std::vector<double>& x) const {
    std::vector<double> u(x.size());
    for (size_t i = 0; i < x.size(); ++i) u[i] = (x[i] - min[i]) / range[i];
    return u;
  }
};

// Every evaluation, its stage, and a cache by scaled point: Ceres asks for the residuals at a
// point and then the Jacobian there, and the covariance asks again at the optimum.
class Evaluator {
 public:
  Evaluator(CalibrationObjective* objective, const Scaling& scaling,
            std::vector<HistoryEntry>* history)
      : objective_(objective), scaling_(scaling), history_(history) {}

  void set_stage(const std::string& stage) { stage_ = stage; }
  size_t stage_evaluations() const { return stage_count_; }
  void reset_stage_count() { stage_count_ = 0; }

  std::vector<const CalibrationObjective::Evaluation*> At(
      const std::vector<std::vector<double>>& u) {
    std::vector<std::vector<double>> todo;
    for (const auto& point : u)
      if (!cache_.count(point) && std::find(todo.begin(), todo.end(), point) == todo.end())
        todo.push_back(point);
    if (!todo.empty()) {
      std::vector<std::vector<double>> x;
      for (const auto& point : todo) x.push_back(scaling_.ToX(point.data()));
      auto results = objective_->Evaluate(x);
      for (size_t i = 0; i < todo.size(); ++i) {
        HistoryEntry h;
        h.evaluation = history_->size() + 1;
        h.stage = stage_;
        h.chi_square = results[i].chi_square;
        h.ok = results[i].ok;
        h.x = x[i];
        history_->push_back(std::move(h));
        if (results[i].ok && results[i].chi_square < best_chi_square_) {
          best_chi_square_ = results[i].chi_square;
          best_u_ = todo[i];
        }
        if (!results[i].ok && first_failure_.empty()) first_failure_ = results[i].failure;
        cache_[todo[i]] = std::move(results[i]);
        ++stage_count_;
      }
    }
    std::vector<const CalibrationObjective::Evaluation*> out;
    for (const auto& point : u) out.push_back(&cache_.at(point));
    return out;
  }
  const CalibrationObjective::Evaluation& At(const std::vector<double>& u) {
    return *At(std::vector<std::vector<double>>{u}).front();
  }

  double best_chi_square() const { return best_chi_square_; }
  const std::vector<double>& best_u() const { return best_u_; }
  const std::string& first_failure() const { return first_failure_; }

 private:
  CalibrationObjective* objective_;
  const Scaling& scaling_;
  std::vector<HistoryEntry>* history_;
  std::map<std::vector<double>, CalibrationObjective::Evaluation> cache_;
  std::string stage_ = "start", first_failure_;
  size_t stage_count_ = 0;
  double best_chi_square_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_u_;
};

// The whitened residuals and their Jacobian by central differences of step h in the scaled
// parameters (one-sided within h of a bound), all 2p + 1 passages of a Jacobian at once on the
// thread pool. Ceres' own numeric differentiation would run them one after another.
class StatisticsCost : public ceres::CostFunction {
 public:
  StatisticsCost(Evaluator* evaluator, int residuals, int parameters, double h)
      : evaluator_(evaluator), p_(parameters), h_(h) {
    set_num_residuals(residuals);
    mutable_parameter_block_sizes()->push_back(parameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::vector<double> u(parameters[0], parameters[0] + p_);
    std::vector<std::vector<double>> points = {u};
    std::vector<double> du(p_);
    if (jacobians && jacobians[0]) {
      for (int i = 0; i < p_; ++i) {
        std::vector<double> plus = u, minus = u;
        plus[i] = std::min(1.0, u[i] + h_);
        minus[i] = std::max(0.0, u[i] - h_);
        du[i] = plus[i] - minus[i];
        points.push_back(plus);
        points.push_back(minus);
      }
    }
    const auto e = evaluator_->At(points);
    if (!e[0]->ok) return false;
    const int n = num_residuals();
    std::copy(e[0]->residuals.begin(), e[0]->residuals.end(), residuals);
    if (jacobians && jacobians[0]) {
      for (int i = 0; i < p_; ++i) {
        const auto* plus = e[1 + 2 * i];
        const auto* minus = e[2 + 2 * i];
        if (!plus->ok || !minus->ok) return false;
        for (int r = 0; r < n; ++r)
          jacobians[0][r * p_ + i] = (plus->residuals[r] - minus->residuals[r]) / du[i];
      }
    }
    return true;
  }

 private:
  Evaluator* evaluator_;
  int p_;
  double h_;
};

class ProgressCallback : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const std::string&)>& progress)
      : progress_(progress) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (progress_) {
      char line[160];
      std::snprintf(line, sizeof line, "local (Ceres): iteration %d, chi^2 = %.6g", s.iteration,
                    2.0 * s.cost);
      progress_(line);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const std::string&)>& progress_;
};

struct GlobalContext {
  Evaluator* evaluator;
  const std::function<void(const std::string&)>* progress;
  int max_evaluations;
  std::string method;
};

double GlobalObjective(unsigned n, const double* u, double* /*gradient*/, void* data) {
  auto* g = static_cast<GlobalContext*>(data);
  const auto& e = g->evaluator->At(std::vector<double>(u, u + n));
  const size_t k = g->evaluator->stage_evaluations();
  if (*g->progress && k > 0 && (k % 20 == 0 || static_cast<int>(k) == g->max_evaluations)) {
    char line[160];
    std::snprintf(line, sizeof line, "global (%s): %zu/%d evaluations, best chi^2 = %.6g",
                  g->method.c_str(), k, g->max_evaluations, g->evaluator->best_chi_square());
    (*g->progress)(line);
  }
  // A failed passage is a very bad point, not a stop: the bounds may hold regions where the
  // model cannot run (the strip leaves the wire for good).
  return e.ok ? e.chi_square : 1e30;
}

nlopt::algorithm Algorithm(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::kCrs2:
      return nlopt::GN_CRS2_LM;
    case GlobalMethod::kDirectL:
      return nlopt::GN_DIRECT_L;
    case GlobalMethod::kMlsl:
      return nlopt::G_MLSL_LDS;
    case GlobalMethod::kNone:
      break;
  }
  return nlopt::GN_CRS2_LM;
}

void RunGlobalStage(const CalibrationSpec& spec, const CalibrationOptions& options,
                    Evaluator* evaluator, CalibrationResult* result) {
  const unsigned p = static_cast<unsigned>(spec.parameters.size());
  const int max_evaluations = spec.global_evaluations > 0 ? spec.global_evaluations
                                                          : std::max(100, 40 * static_cast<int>(p));
  evaluator->set_stage("global");
  evaluator->reset_stage_count();
  nlopt::srand(static_cast<unsigned long>(spec.seed));
  nlopt::opt opt(Algorithm(spec.global), p);
  opt.set_lower_bounds(std::vector<double>(p, 0.0));
  opt.set_upper_bounds(std::vector<double>(p, 1.0));
  opt.set_maxeval(max_evaluations);
  if (spec.global == GlobalMethod::kMlsl) {
    // MLSL's local searches: derivative-free (BOBYQA), each to about 1e-3 of the ranges.
    nlopt::opt local(nlopt::LN_BOBYQA, p);
    local.set_xtol_abs(1e-3);
    opt.set_local_optimizer(local);
  }
  GlobalContext context{evaluator, &options.progress, max_evaluations,
                        NameOf(GlobalMethodNames(), spec.global)};
  opt.set_min_objective(GlobalObjective, &context);
  std::vector<double> u = evaluator->best_u();
  double f = 0;
  try {
    opt.optimize(u, f);
  } catch (const std::exception& e) {
    // NLopt stops with roundoff or a forced stop: its best point is still in the evaluator.
    result->warnings.push_back(std::string("global stage stopped early: ") + e.what());
  }
  result->global_evaluations = evaluator->stage_evaluations();
  result->chi_square_global = evaluator->best_chi_square();
}

// The covariance and what the statistics determine, at the scaled optimum u.
void Uncertainty(const CalibrationSpec& spec, const Scaling& scaling, ceres::Problem* problem,
                 StatisticsCost* cost, std::vector<double>* u, CalibrationResult* r) {
  const int p = static_cast<int>(spec.parameters.size());
  const int n = static_cast<int>(spec.residuals());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(n, p);
  Eigen::VectorXd res(n);
  double* jac[] = {J.data()};
  const double* params[] = {u->data()};
  if (!cost->Evaluate(params, res.data(), jac)) {
    r->covariance = "not computed: a passage of the Jacobian at the optimum failed";
    for (auto& e : r->parameters) e.identifiable = false;
    return;
  }
  // Sensitivities in the keys' units: d statistic / d x = J * sigma / range.
  std::vector<double> sigma;
  for (const auto& c : spec.cases)
    for (const auto& m : c.measured) sigma.push_back(m.sigma);
  r->sensitivity.assign(n, std::vector<double>(p));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) r->sensitivity[i][j] = J(i, j) * sigma[i] / scaling.range[j];

  // The directions no statistic sees: the right singular vectors of J with (near) zero
  // singular values, and all of those beyond the number of statistics.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(J), Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double s_max = s.size() ? s(0) : 0.0;
  int rank = 0;
  for (int k = 0; k < p; ++k) {
    const double sk = k < s.size() ? s(k) : 0.0;
    if (s_max > 0 && sk > kNullSingularRatio * s_max) {
      ++rank;
      continue;
    }
    Eigen::VectorXd v = svd.matrixV().col(k);
    const Eigen::Index big = [&] {
      Eigen::Index i;
      v.cwiseAbs().maxCoeff(&i);
      return i;
    }();
    v /= v(big);
    NonIdentifiable ni;
    ni.singular_value_ratio = s_max > 0 ? sk / s_max : 0.0;
    for (int j = 0; j < p; ++j) {
      if (std::fabs(v(j)) < kNullShare) continue;
      ni.step.push_back({spec.parameters[j].key(), v(j) * scaling.range[j]});
      r->parameters[j].identifiable = false;
    }
    r->non_identifiable.push_back(std::move(ni));
  }
  r->dof = n - rank;

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // drop the unseen directions: a pseudo-inverse
  co.min_reciprocal_condition_number = kNullSingularRatio * kNullSingularRatio;
  ceres::Covariance covariance(co);
  std::vector<double> cov(static_cast<size_t>(p) * p);
  const std::vector<std::pair<const double*, const double*>> blocks = {{u->data(), u->data()}};
  if (!covariance.Compute(blocks, problem) ||
      !covariance.GetCovarianceBlock(u->data(), u->data(), cov.data())) {
    r->covariance = "not computed: Ceres' covariance failed";
    for (auto& e : r->parameters) e.identifiable = false;
    return;
  }
  r->covariance = rank == p ? "full rank"
                            : "rank-deficient (" + std::to_string(rank) + " of " +
                                  std::to_string(p) + " directions determined)";
  std::vector<double> sd(p, std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < p; ++j) {
    ParameterEstimate& e = r->parameters[j];
    if (!e.identifiable) continue;
    sd[j] = std::sqrt(std::max(0.0, cov[j * p + j])) * scaling.range[j];
    e.std = sd[j];
    e.ci95_low = e.value - 1.959963984540054 * sd[j];
    e.ci95_high = e.value + 1.959963984540054 * sd[j];
  }
  r->correlation.assign(p, std::vector<double>(p, std::numeric_limits<double>::quiet_NaN()));
  for (int i = 0; i < p; ++i)
    for (int j = 0; j < p; ++j)
      if (r->parameters[i].identifiable && r->parameters[j].identifiable) {
        const double c = cov[i * p + j] * scaling.range[i] * scaling.range[j];
        r->correlation[i][j] = sd[i] > 0 && sd[j] > 0 ? c / (sd[i] * sd[j]) : 0.0;
      }
}

}  // namespace

std::string NonIdentifiable::Describe() const {
  std::string out;
  for (const auto& [key, dx] : step) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%+.4g", dx);
    out += (out.empty() ? "" : ", ") + key + " " + buffer;
  }
  return out + " together change no statistic";
}

CalibrationResult Calibrate(const CalibrationSpec& spec, const CalibrationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PANTO_CHECK(!spec.parameters.empty() && spec.residuals() > 0, spec.source,
              ": nothing to fit (no parameters or no measured statistics)");
  CalibrationResult r;
  r.threads = std::max(1, ResolveThreads(options.threads));
  // The objective builds the roof motion and the inflow (reading any files they need) before
  // the directory is touched: bad input leaves nothing behind.
  CalibrationObjective objective(spec, r.threads);
  if (!options.out_dir.empty()) PrepareCalibrationDirectory(options.out_dir);
  r.reused_inputs = objective.reuses_inputs();
  const Scaling scaling(spec);
  Evaluator evaluator(&objective, scaling, &r.history);

  std::vector<double> start;
  for (const auto& p : spec.parameters) start.push_back(p.start);
  const auto& first = evaluator.At(scaling.ToU(start));
  r.chi_square_start = first.chi_square;
  r.global_method = NameOf(GlobalMethodNames(), spec.global);
  r.chi_square_global = r.chi_square_start;  // no global stage: where the finish starts
  if (spec.global != GlobalMethod::kNone) RunGlobalStage(spec, options, &evaluator, &r);
  if (!std::isfinite(evaluator.best_chi_square())) {
    r.status = "failed";
    r.message = "no evaluation succeeded; the first failure: " + evaluator.first_failure();
  } else {
    std::vector<double> u = evaluator.best_u();
    evaluator.set_stage("local");
    evaluator.reset_stage_count();
    const int p = static_cast<int>(spec.parameters.size());
    // The problem holds the cost function; it lives until the covariance is done.
    auto* cost =
        new StatisticsCost(&evaluator, static_cast<int>(spec.residuals()), p, spec.derivative_step);
    ceres::Problem problem;
    problem.AddResidualBlock(cost, nullptr, u.data());
    for (int i = 0; i < p; ++i) {
      problem.SetParameterLowerBound(u.data(), i, 0.0);
      problem.SetParameterUpperBound(u.data(), i, 1.0);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = spec.local_iterations;
    // The statistics carry the integrator's noise (about 1e-7 relative): tighter tolerances
    // only walk about the noise floor.
    so.function_tolerance = 1e-7;
    so.parameter_tolerance = 1e-7;
    so.gradient_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    so.num_threads = 1;  // the passages of a Jacobian are the parallel work
    ProgressCallback callback(options.progress);
    so.callbacks.push_back(&callback);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    r.local_iterations = static_cast<int>(summary.iterations.size()) - 1;
    r.local_termination = summary.message;
    // Ceres keeps the best point it accepted; an evaluation of the global stage may still be
    // better when Ceres made no progress.
    if (evaluator.best_chi_square() < evaluator.At(u).chi_square) u = evaluator.best_u();
    const auto& best = evaluator.At(u);
    r.chi_square = best.chi_square;
    const std::vector<double> x = scaling.ToX(u.data());
    for (int i = 0; i < p; ++i) {
      const CalibrationParameter& cp = spec.parameters[i];
      ParameterEstimate e;
      e.key = cp.key();
      e.tied.assign(cp.keys.begin() + 1, cp.keys.end());
      e.start = cp.start;
      e.min = cp.min;
      e.max = cp.max;
      e.value = x[i];
      e.ci95_low = e.ci95_high = e.value;
      if (u[i] <= 1e-6) e.bound_hit = "min";
      if (u[i] >= 1.0 - 1e-6) e.bound_hit = "max";
      r.parameters.push_back(e);
    }
    size_t k = 0;
    for (size_t ci = 0; ci < spec.cases.size(); ++ci)
      for (const auto& m : spec.cases[ci].measured) {
        r.statistics.push_back(
            {ci, m.name, m.value, m.sigma, best.statistics[k], best.residuals[k]});
        ++k;
      }
    evaluator.set_stage("uncertainty");
    Uncertainty(spec, scaling, &problem, cost, &u, &r);
    r.local_evaluations = evaluator.stage_evaluations();
    if (r.dof > 0) r.p_value = Eigen::numext::igammac(0.5 * r.dof, 0.5 * r.chi_square);
    for (const auto& e : r.parameters)
      if (!e.bound_hit.empty())
        r.warnings.push_back(e.key + " ended at its " + e.bound_hit +
                             " bound: the data would take it further; its interval is the "
                             "linearisation's there, not a bounded one");
    // A converged fit that does not reproduce the data is said so: the model, not the
    // optimiser, is then what to question.
    if (r.p_value && *r.p_value < 1e-3) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "chi^2 = %.4g on %d degree(s) of freedom (p = %.2g): the model does not "
                    "reproduce the measurements within their sigmas",
                    r.chi_square, r.dof, *r.p_value);
      r.warnings.push_back(line);
    } else if (r.dof == 0 && r.chi_square > static_cast<double>(spec.residuals())) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "chi^2 = %.4g with as many parameters determined as statistics: an exact "
                    "fit was possible in principle, and the bounds or the model prevented it",
                    r.chi_square);
      r.warnings.push_back(line);
    }
    if (summary.termination_type == ceres::CONVERGENCE) {
      r.status = "converged";
    } else {
      r.status = summary.termination_type == ceres::NO_CONVERGENCE ? "not_converged" : "failed";
      r.message = "Ceres: " + summary.message;
    }
  }
  r.evaluations = objective.evaluations();
  r.failed_evaluations = objective.failures();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!options.out_dir.empty()) WriteCalibration(options.out_dir, spec, r, options.figures);
  return r;
}

}  // namespace panto
