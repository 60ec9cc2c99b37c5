// The one wrapper of SUNDIALS CVODE in panto (STYLE.md habit 5).
//
// Owns the SUNDIALS context, the state vector, the dense matrix and linear solver (BDF) or the
// fixed-point solver (Adams), and the integrator memory. Every setup call is checked and named
// when it fails; a failure while integrating is returned as a status with CVODE's message,
// never thrown past a callback (exceptions in the model are caught at the boundary and reported).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "panto/core/keys.h"

namespace panto {

// dy/dt = f(t, y), with optional event functions g(t, y) whose zeros CVODE locates.
// Callbacks return 0 on success, > 0 for a recoverable failure (CVODE retries with a smaller
// step) and < 0 for a fatal one, as SUNDIALS expects.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual int Rhs(double t, const double* y, double* ydot) = 0;
  // BDF only: the Jacobian df/dy, column-major size() x size(), if the system has one
  // (else CVODE forms it by difference quotients).
  virtual bool has_jacobian() const { return false; }
  virtual int Jacobian(double /*t*/, const double* /*y*/, double* /*jac*/) { return -1; }
  virtual int num_roots() const { return 0; }
  virtual int Roots(double /*t*/, const double* /*y*/, double* /*g*/) { return 0; }
};

struct CvodeOptions {
  enum class Method { kBdf, kAdams };
  // BDF with a dense Newton solver suits stiff chains; Adams with fixed-point iteration is
  // cheaper for the non-stiff lumped pantograph.
  Method method = Method::kAdams;
  double rel_tol = 1e-8;        // relative tolerance, in (0, 1)
  double abs_tol = 1e-10;       // absolute tolerance, in the state's units (m, m/s), > 0
  double max_step_s = 0.0;      // largest internal step, s; 0 = no limit
  long max_num_steps = 200000;  // internal steps allowed per call to Advance

  bool IsValid(std::string* error) const;
};

const EnumNames<CvodeOptions::Method>& CvodeMethodNames();

struct CvodeCounters {
  long steps = 0;
  long rhs_evaluations = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long root_evaluations = 0;
  long reinitialisations = 0;
};

class Cvode {
 public:
  enum class Status { kReachedTime, kRoot, kFailure };
  struct Result {
    Status status = Status::kReachedTime;
    double t = 0.0;
    std::string message;  // CVODE's (or the model's) message when status == kFailure
  };

  // `system` must outlive the integrator.
  Cvode(OdeSystem* system, const CvodeOptions& options);
  ~Cvode();
  Cvode(Cvode&&) noexcept;
  Cvode& operator=(Cvode&&) noexcept;
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;

  // (Re)starts the integration at t0 from y0 (after a discontinuity, restart with the state
  // there: CVODE's history must not straddle a jump of the right-hand side).
  void Restart(double t0, const double* y0);
  // Advances to `t_out` without stepping past `t_stop` (>= t_out), or to the first event.
  // After the call, state() holds y(result.t).
  Result Advance(double t_out, double t_stop);
  const double* state() const;
  double* mutable_state();
  // For each event function, +1/-1 if it crossed zero upwards/downwards at the last kRoot, else 0.
  const std::vector<int>& roots_found() const { return roots_found_; }
  CvodeCounters counters() const;
  // Makes counters() report `counts` now and count on from there (a run resumed from a
  // checkpoint reports its whole length).
  void SetCounters(const CvodeCounters& counts);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<int> roots_found_;
};

}  // namespace panto
