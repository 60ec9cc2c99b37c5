// The calibration's objective: every case's passage at a parameter vector, on a thread pool
// (panto/calibration/calibration.h).
#include <cmath>
#include <limits>

#include "panto/calibration/calibration.h"
#include "panto/cases/case.h"
#include "panto/cases/run.h"
#include "panto/core/error.h"
#include "panto/core/threads.h"

namespace panto {

struct CalibrationObjective::Impl {
  // Per case: its roof motion and inflow, built once when no parameter can change them.
  std::vector<std::shared_ptr<const PassageInputs>> inputs;
};

CalibrationObjective::CalibrationObjective(const CalibrationSpec& spec, int threads)
    : spec_(spec), threads_(std::max(1, threads)), impl_(std::make_unique<Impl>()) {
  bool reuse = true;
  for (const auto& p : spec.parameters)
    for (const auto& key : p.keys) reuse = reuse && !PassageInputsDependOn(key);
  impl_->inputs.resize(spec.cases.size());
  if (!reuse) return;
  std::vector<double> start;
  for (const auto& p : spec.parameters) start.push_back(p.start);
  const auto overrides = ParameterOverrides(spec, start);
  ParallelFor(spec.cases.size(), threads_, [&](size_t i) {
    std::vector<std::string> o = spec.cases[i].overrides;
    o.insert(o.end(), overrides.begin(), overrides.end());
    impl_->inputs[i] = BuildPassageInputs(LoadCase(spec.cases[i].case_path, o));
  });
}

CalibrationObjective::~CalibrationObjective() = default;

bool CalibrationObjective::reuses_inputs() const {
  return !impl_->inputs.empty() && impl_->inputs.front() != nullptr;
}

std::vector<CalibrationObjective::Evaluation> CalibrationObjective::Evaluate(
    const std::vector<std::vector<double>>& x) {
  const size_t n_cases = spec_.cases.size();
  struct CaseRun {
    std::vector<double> values;
    std::string failure;
  };
  std::vector<CaseRun> runs(x.size() * n_cases);
  ParallelFor(runs.size(), threads_, [&](size_t task) {
    const size_t point = task / n_cases, k = task % n_cases;
    const CalibrationCase& cc = spec_.cases[k];
    CaseRun& out = runs[task];
    try {
      std::vector<std::string> o = cc.overrides;
      const auto po = ParameterOverrides(spec_, x[point]);
      o.insert(o.end(), po.begin(), po.end());
      const Case c = LoadCase(cc.case_path, o);
      const RunResult r = RunCase(c, "", false, false, impl_->inputs[k]);
      if (!r.summary.ok()) {
        out.failure = cc.label + ": " + r.summary.outcome.failure;
        return;
      }
      const auto stats = RunStatistics(r);
      for (const auto& m : cc.measured) {
        const auto it = stats.find(m.name);
        if (it == stats.end() || !std::isfinite(it->second)) {
          out.failure = cc.label + ": the run gives no " + m.name;
          return;
        }
        out.values.push_back(it->second);
      }
    } catch (const Error& e) {
      // A combination of values a case refuses (a cross-key rule) inside the bounds.
      out.failure = cc.label + ": " + e.what();
    }
  });

  std::vector<Evaluation> result(x.size());
  for (size_t point = 0; point < x.size(); ++point) {
    Evaluation& e = result[point];
    e.ok = true;
    for (size_t k = 0; k < n_cases && e.ok; ++k) {
      const CaseRun& run = runs[point * n_cases + k];
      if (!run.failure.empty()) {
        e.ok = false;
        e.failure = run.failure;
        break;
      }
      const auto& measured = spec_.cases[k].measured;
      for (size_t j = 0; j < measured.size(); ++j) {
        e.statistics.push_back(run.values[j]);
        e.residuals.push_back((run.values[j] - measured[j].value) / measured[j].sigma);
      }
    }
    if (e.ok) {
      for (double r : e.residuals) e.chi_square += r * r;
    } else {
      e.statistics.clear();
      e.residuals.clear();
      e.chi_square = std::numeric_limits<double>::infinity();
      ++failures_;
    }
    ++evaluations_;
  }
  return result;
}

}  // namespace panto
