// The verification ladder behind `panto verify`: checks with known answers that run in
// seconds to a minute each, from the coupling driver's down to the earlier models'. Each check
// reports what it measured, what was expected, the tolerance and the verdict; the test suite
// asserts the same functions.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "panto/coupling/coupling_driver.h"

namespace panto {

struct CheckResult {
  std::string name;
  double measured = 0, expected = 0, tolerance = 0;
  // How measured is judged: "within" |measured - expected| <= tolerance, "at_least"
  // measured >= expected - tolerance, "at_most" measured <= expected + tolerance.
  std::string comparison = "within";
  std::string unit;
  std::string detail;  // what was run, in a line
  bool pass = false;
};

struct VerificationCheck {
  std::string name, description;
  std::function<CheckResult()> run;
};

// Every check, in ladder order (cheap and basic first).
const std::vector<VerificationCheck>& VerificationChecks();
// Runs one check and judges it. Throws panto::Error if the check could not run.
CheckResult RunVerificationCheck(const VerificationCheck& check);
// verify.json: the results in order, each with every field above.
nlohmann::json VerificationJson(const std::vector<CheckResult>& results);

// The largest error of u1 over t in (0, 1] against u1 = (cos 2 pi t + cos 6 pi t) / 2 for two
// unit masses in a chain of springs 4 pi^2, 16 pi^2, 4 pi^2 (u1(0) = 1, u2(0) = 0, at rest),
// split at the middle spring into two partitions coupled by `mode` over `windows` windows.
double TwoMassChainError(CouplingMode mode, int windows, double* mean_iterations = nullptr,
                         CouplingPredictor predictor = CouplingPredictor::kStructure,
                         double tolerance = 1e-12);

// A dense n x n matrix without structure shifted by -1.6 I: x = A x + b diverges under plain
// iteration (for the accelerators' checks).
Eigen::MatrixXd DivergentMatrix(int n);

// The built-in coupled case coupled_open_360.yaml with the laminar section
// (flow_panhead_open_360.yaml) as its flow case, both written to a scratch folder (so that the
// checks and tests run from any directory); its path.
std::string CoupledVerificationCase();
// Overrides that make it the low-speed coupled panhead on a coarse mesh (20 m/s, constant
// viscosity, Re about 40 on the strip's height) over `distance_m`, with windows and flow
// steps of `window_s`; `converged` also iterates the coupling to 1e-8 and the flow's inner
// iterations deep and lets the flow run alone for 20 ms (5 ms otherwise), for refinement
// studies.
std::vector<std::string> LowSpeedCoupledOverrides(double distance_m, double window_s,
                                                  bool converged,
                                                  const std::string& extra_flow = "");
// Its `coupling.flow_overrides=[...]` item alone: the coarse low-speed flow with steps of
// `window_s`, on one thread (the mesh is too small for more to pay, and the tests run two at
// a time), with `extra_flow` (", key=value, ...") added inside the list; for cases that keep
// their own speed and distance.
std::string LowSpeedFlowOverrides(double window_s, bool converged,
                                  const std::string& extra_flow = "");

}  // namespace panto
