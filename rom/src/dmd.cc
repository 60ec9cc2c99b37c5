#include "panto/rom/dmd.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <ceres/ceres.h>
#include <ceres/dynamic_numeric_diff_cost_function.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "panto/core/error.h"
#include "panto/core/keys.h"

namespace panto::rom {

namespace {

using Complex = std::complex<double>;

// A real-form parameterisation of the eigenvalues: pairs (sigma, omega >= 0), then real
// sigmas. The basis in time has two columns per pair (e^st cos wt, e^st sin wt), one per real.
struct RealForm {
  int pairs = 0, reals = 0;
  int parameters() const { return 2 * pairs + reals; }
  int rank() const { return 2 * pairs + reals; }
};

// Splits eigenvalues into conjugate pairs and reals; p receives the parameters in RealForm
// order. An unpaired complex eigenvalue (a negative real discrete one maps to Im = pi / dt) is
// taken as a pair with |omega|.
RealForm Classify(const Eigen::VectorXcd& alpha, std::vector<double>* p) {
  const int r = static_cast<int>(alpha.size());
  std::vector<bool> used(r, false);
  std::vector<double> pairs, reals;
  for (int k = 0; k < r; ++k) {
    if (used[k]) continue;
    used[k] = true;
    const Complex a = alpha(k);
    const double tol = 1e-10 * std::max(1.0, std::abs(a));
    if (std::abs(a.imag()) <= tol) {
      reals.push_back(a.real());
      continue;
    }
    for (int j = k + 1; j < r; ++j)
      if (!used[j] && std::abs(alpha(j) - std::conj(a)) <= tol * 10) {
        used[j] = true;
        break;
      }
    pairs.push_back(a.real());
    pairs.push_back(std::abs(a.imag()));
  }
  RealForm form;
  form.pairs = static_cast<int>(pairs.size() / 2);
  form.reals = static_cast<int>(reals.size());
  p->assign(pairs.begin(), pairs.end());
  p->insert(p->end(), reals.begin(), reals.end());
  return form;
}

// The basis in time, m x rank.
Eigen::MatrixXd Basis(const RealForm& form, const double* p, const Eigen::VectorXd& tau) {
  Eigen::MatrixXd theta(tau.size(), form.rank());
  for (int k = 0; k < form.pairs; ++k) {
    const double sigma = p[2 * k], omega = p[2 * k + 1];
    for (Eigen::Index j = 0; j < tau.size(); ++j) {
      const double e = std::exp(sigma * tau(j));
      theta(j, 2 * k) = e * std::cos(omega * tau(j));
      theta(j, 2 * k + 1) = e * std::sin(omega * tau(j));
    }
  }
  for (int k = 0; k < form.reals; ++k) {
    const double sigma = p[2 * form.pairs + k];
    for (Eigen::Index j = 0; j < tau.size(); ++j)
      theta(j, 2 * form.pairs + k) = std::exp(sigma * tau(j));
  }
  return theta;
}

// Variable projection: for the eigenvalues p, the coefficients are the least-squares solution
// B = Theta^+ X^T and the residual is X^T - Theta B (m x n, column-major into the residuals).
struct VarProResidual {
  RealForm form;
  const Eigen::VectorXd* tau;
  const Eigen::MatrixXd* xt;  // X^T, m x n
  bool operator()(double const* const* parameters, double* residuals) const {
    const Eigen::MatrixXd theta = Basis(form, parameters[0], *tau);
    const Eigen::MatrixXd b = theta.colPivHouseholderQr().solve(*xt);
    Eigen::Map<Eigen::MatrixXd>(residuals, xt->rows(), xt->cols()) = *xt - theta * b;
    return true;
  }
};

// The complex model of a real-form fit: a pair's cos and sin rows (c, s) are the conjugate
// eigenvalues' coefficients (c -+ i s) / 2.
DmdModel ToModel(const RealForm& form, const std::vector<double>& p, const Eigen::MatrixXd& b,
                 double t0) {
  const Eigen::Index n = b.cols();
  DmdModel m;
  m.t0_s = t0;
  m.eigenvalues.resize(form.rank());
  m.modes.resize(n, form.rank());
  m.amplitudes.resize(form.rank());
  auto put = [&](int k, Complex alpha, const Eigen::VectorXcd& beta) {
    m.eigenvalues(k) = alpha;
    const double norm = beta.norm();
    m.amplitudes(k) = norm;
    m.modes.col(k) = norm > 0 ? Eigen::VectorXcd(beta / norm) : Eigen::VectorXcd::Zero(n);
  };
  for (int k = 0; k < form.pairs; ++k) {
    const Complex alpha(p[2 * k], p[2 * k + 1]);
    const Eigen::VectorXcd beta =
        0.5 * (b.row(2 * k).transpose().cast<Complex>() -
               Complex(0, 1) * b.row(2 * k + 1).transpose().cast<Complex>());
    put(2 * k, alpha, beta);
    put(2 * k + 1, std::conj(alpha), beta.conjugate());
  }
  for (int k = 0; k < form.reals; ++k)
    put(2 * form.pairs + k, Complex(p[2 * form.pairs + k], 0.0),
        b.row(2 * form.pairs + k).transpose().cast<Complex>());
  return m;
}

}  // namespace

Eigen::MatrixXd DmdModel::Evaluate(const Eigen::VectorXd& t_s) const {
  Eigen::MatrixXcd x = Eigen::MatrixXcd::Zero(modes.rows(), t_s.size());
  for (Eigen::Index j = 0; j < t_s.size(); ++j)
    for (int k = 0; k < rank(); ++k)
      x.col(j) += modes.col(k) * (amplitudes(k) * std::exp(eigenvalues(k) * (t_s(j) - t0_s)));
  return x.real();
}

bool DmdModel::IsStable(double tolerance) const {
  return (eigenvalues.real().array() <= tolerance).all();
}

DmdModel ExactDmd(const Eigen::MatrixXd& x, double dt_s, int rank, double t0_s) {
  PANTO_CHECK(x.cols() >= 3, "exact DMD: ", x.cols(), " snapshots: give at least three");
  PANTO_CHECK(dt_s > 0, "exact DMD: dt = ", FormatReal(dt_s), ": must be > 0");
  PANTO_CHECK(rank >= 0, "exact DMD: rank = ", rank, ": must be >= 0");
  const Eigen::Index m = x.cols();
  const Eigen::MatrixXd x1 = x.leftCols(m - 1), x2 = x.rightCols(m - 1);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(x1, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  Eigen::Index nonzero = 0;
  while (nonzero < s.size() && s(nonzero) > 1e-14 * s(0) * static_cast<double>(x.rows() + m))
    ++nonzero;
  PANTO_CHECK(nonzero > 0, "exact DMD: the snapshots are zero");
  const Eigen::Index r = rank == 0 ? nonzero : std::min<Eigen::Index>(rank, nonzero);
  const Eigen::MatrixXd u = svd.matrixU().leftCols(r);
  const Eigen::MatrixXd v_over_s =
      svd.matrixV().leftCols(r) * s.head(r).cwiseInverse().asDiagonal();
  const Eigen::MatrixXd a_tilde = u.transpose() * x2 * v_over_s;
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a_tilde);
  PANTO_CHECK(eig.info() == Eigen::Success, "exact DMD: the eigen-solve failed");
  DmdModel model;
  model.t0_s = t0_s;
  model.eigenvalues = eig.eigenvalues().array().log() / dt_s;
  Eigen::MatrixXcd phi = x2.cast<Complex>() * v_over_s.cast<Complex>() * eig.eigenvectors();
  for (Eigen::Index k = 0; k < r; ++k) {
    const double norm = phi.col(k).norm();
    if (norm > 0) phi.col(k) /= norm;
  }
  model.modes = phi;
  // Amplitudes by least squares over the whole record: x_j = Phi diag(e^(alpha t_j)) b.
  Eigen::MatrixXcd a(x.rows() * m, r);
  Eigen::VectorXcd rhs(x.rows() * m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::VectorXcd growth =
        (model.eigenvalues * Complex(static_cast<double>(j) * dt_s, 0)).array().exp();
    a.middleRows(j * x.rows(), x.rows()) = phi * growth.asDiagonal();
    rhs.segment(j * x.rows(), x.rows()) = x.col(j).cast<Complex>();
  }
  model.amplitudes = a.colPivHouseholderQr().solve(rhs);
  return model;
}

bool OptimizedDmdOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    *error = "max_iterations = " + std::to_string(max_iterations) + ": must be >= 1";
    return false;
  }
  if (!(function_tolerance > 0 && function_tolerance < 1)) {
    *error = "function_tolerance = " + FormatReal(function_tolerance) + ": must be in (0, 1)";
    return false;
  }
  return true;
}

bool BaggingOptions::IsValid(std::string* error) const {
  if (members < 2) {
    *error = "members = " + std::to_string(members) + ": must be >= 2";
    return false;
  }
  if (!(fraction > 0 && fraction < 1)) {
    *error = "fraction = " + FormatReal(fraction) + ": must be in (0, 1)";
    return false;
  }
  return fit.IsValid(error);
}

DmdModel OptimizedDmd(const Eigen::MatrixXd& x, const Eigen::VectorXd& t_s,
                      const Eigen::VectorXcd& initial, const OptimizedDmdOptions& options,
                      OptimizedDmdSummary* summary) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), "optimized DMD: ", error);
  PANTO_CHECK(t_s.size() == x.cols(), "optimized DMD: ", t_s.size(), " times for ", x.cols(),
              " snapshots");
  PANTO_CHECK(initial.size() >= 1, "optimized DMD: no initial eigenvalues");
  std::vector<double> p;
  const RealForm form = Classify(initial, &p);
  PANTO_CHECK(x.cols() > form.rank(), "optimized DMD: ", x.cols(), " snapshots for ", form.rank(),
              " eigenvalues");
  if (options.stable)
    for (int k = 0; k < form.pairs; ++k) p[2 * k] = std::min(p[2 * k], 0.0);
  if (options.stable)
    for (int k = 0; k < form.reals; ++k)
      p[2 * form.pairs + k] = std::min(p[2 * form.pairs + k], 0.0);

  const double t0 = t_s(0);
  const Eigen::VectorXd tau = t_s.array() - t0;
  const Eigen::MatrixXd xt = x.transpose();
  auto* cost = new ceres::DynamicNumericDiffCostFunction<VarProResidual, ceres::CENTRAL>(
      new VarProResidual{form, &tau, &xt});
  cost->AddParameterBlock(form.parameters());
  cost->SetNumResiduals(static_cast<int>(xt.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, p.data());
  for (int k = 0; k < form.pairs; ++k) {
    if (options.stable) problem.SetParameterUpperBound(p.data(), 2 * k, 0.0);
    problem.SetParameterLowerBound(p.data(), 2 * k + 1, 0.0);
  }
  if (options.stable)
    for (int k = 0; k < form.reals; ++k)
      problem.SetParameterUpperBound(p.data(), 2 * form.pairs + k, 0.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);

  const Eigen::MatrixXd theta = Basis(form, p.data(), tau);
  const Eigen::MatrixXd b = theta.colPivHouseholderQr().solve(xt);
  if (summary) {
    summary->converged = s.termination_type == ceres::CONVERGENCE;
    summary->iterations = static_cast<int>(s.iterations.size());
    summary->initial_residual = std::sqrt(2 * s.initial_cost);
    summary->final_residual = (xt - theta * b).norm();
    summary->message = s.BriefReport();
  }
  return ToModel(form, p, b, t0);
}

BaggedDmd BaggedOptimizedDmd(const Eigen::MatrixXd& x, const Eigen::VectorXd& t_s,
                             const Eigen::VectorXcd& initial, const BaggingOptions& options) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), "bagged DMD: ", error);
  BaggedDmd bag;
  bag.model = OptimizedDmd(x, t_s, initial, options.fit);
  const Eigen::Index m = x.cols();
  const Eigen::Index size = std::max<Eigen::Index>(
      bag.model.rank() + 1,
      static_cast<Eigen::Index>(std::lround(options.fraction * static_cast<double>(m))));
  PANTO_CHECK(size < m, "bagged DMD: subsets of ", size, " of ", m, " snapshots are no subsets");
  std::mt19937_64 rng(options.seed);
  std::vector<Eigen::Index> order(m);
  std::iota(order.begin(), order.end(), 0);
  for (int member = 0; member < options.members; ++member) {
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Eigen::Index> pick(order.begin(), order.begin() + size);
    std::sort(pick.begin(), pick.end());
    Eigen::MatrixXd xs(x.rows(), size);
    Eigen::VectorXd ts(size);
    for (Eigen::Index j = 0; j < size; ++j) {
      xs.col(j) = x.col(pick[j]);
      ts(j) = t_s(pick[j]);
    }
    OptimizedDmdSummary s;
    const DmdModel fit = OptimizedDmd(xs, ts, bag.model.eigenvalues, options.fit, &s);
    if (!s.converged) {
      ++bag.failed_members;
      continue;
    }
    bag.members.push_back(fit.eigenvalues);
  }
  const int r = bag.model.rank();
  bag.real_std = Eigen::VectorXd::Zero(r);
  bag.imag_std = Eigen::VectorXd::Zero(r);
  const double count = static_cast<double>(bag.members.size());
  if (count < 2) return bag;
  for (int k = 0; k < r; ++k) {
    double mr = 0, mi = 0;
    for (const auto& e : bag.members) mr += e(k).real(), mi += e(k).imag();
    mr /= count, mi /= count;
    double vr = 0, vi = 0;
    for (const auto& e : bag.members)
      vr += std::norm(e(k).real() - mr), vi += std::norm(e(k).imag() - mi);
    bag.real_std(k) = std::sqrt(vr / (count - 1));
    bag.imag_std(k) = std::sqrt(vi / (count - 1));
  }
  return bag;
}

}  // namespace panto::rom
