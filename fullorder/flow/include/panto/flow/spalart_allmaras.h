// The Spalart-Allmaras one-equation turbulence model, pointwise: its constants, eddy viscosity,
// source terms and diffusion coefficient, as the NASA Turbulence Modeling Resource (TMR) states
// the standard model (SA, with the ft2 term) and its negative form (SA-neg; Allmaras, Johnson
// and Spalart, ICCFD7-1902, 2012).
//
// The transported variable nu~ (m^2/s) obeys, in the conservative form the flow solver
// discretises (FlowSolver, fullorder/flow/src/flow_turbulence.cc),
//   d(rho nu~)/dt + div(rho u nu~) = rho (P - D) + div((mu + rho nu~ fn) / sigma grad nu~)
//                                    + rho cb2 / sigma |grad nu~|^2,
// with fn = 1 for nu~ >= 0. Where nu~ >= 0 this is SA: P = cb1 (1 - ft2) S~ nu~,
// D = (cw1 fw - cb1 ft2 / kappa^2) (nu~ / d)^2, S~ = Omega + S-bar limited as TMR's note (c)
// says so that it stays above 0.1 Omega. Where nu~ < 0 SA-neg takes P = cb1 (1 - ct3)
// Omega nu~, D = -cw1 (nu~ / d)^2 and fn = (cn1 + chi^3) / (cn1 - chi^3), which drive nu~ back
// to zero, and its eddy viscosity is zero. SA itself has no negative branch: its solutions
// that undershoot are clipped to zero after each update.
#pragma once

#include <string>

#include "panto/core/keys.h"

namespace panto::flow {

enum class TurbulenceModel { kNone, kSa, kSaNeg };
const EnumNames<TurbulenceModel>& TurbulenceModelNames();

// How the closure meets a wall: `resolved`, nu~ = 0 on the wall and wall layers down to y+ ~ 1;
// `wall_function`, Spalding's law of the wall sets the wall's shear stress from the first
// cell's velocity and nu~ in the first cells to kappa u_tau d, SA's own near-wall solution, so
// first cells at y+ 30-300 do (docs/design_notes.md, "Wall functions").
enum class WallTreatment { kResolved, kWallFunction };
const EnumNames<WallTreatment>& WallTreatmentNames();

// Which eddy viscosity an inner iteration's mean-flow update takes: `gauss_seidel`, that of the
// nu~ the same iteration has just updated (one more residual evaluation an iteration; what
// converges a wall-resolved layer, where the two updates lagged by an iteration chase each
// other), or `jacobi`, that of the iteration's start (docs/design_notes.md, "nu~ beside the
// mean flow").
enum class TurbulenceCoupling { kGaussSeidel, kJacobi };
const EnumNames<TurbulenceCoupling>& TurbulenceCouplingNames();

struct TurbulenceOptions {
  TurbulenceModel model = TurbulenceModel::kNone;
  WallTreatment wall_treatment = WallTreatment::kResolved;
  TurbulenceCoupling coupling = TurbulenceCoupling::kGaussSeidel;
  // nu~ of the air entering through far-field and inflow boundaries and of the initial field,
  // as a multiple of the local kinematic viscosity: TMR's 3 (eddy viscosity ratio 0.2105).
  double freestream_ratio = 3.0;   // > 0
  double prandtl_turbulent = 0.9;  // the eddy viscosity's heat conduction, > 0
  bool active() const { return model != TurbulenceModel::kNone; }
  bool IsValid(std::string* error) const;
};

void BindKeys(KeySchema& schema, TurbulenceOptions* options, const std::string& prefix);

namespace sa {

inline constexpr double kCb1 = 0.1355, kCb2 = 0.622, kSigma = 2.0 / 3.0, kKappa = 0.41;
inline constexpr double kCw2 = 0.3, kCw3 = 2.0, kCv1 = 7.1, kCt3 = 1.2, kCt4 = 0.5;
inline constexpr double kCv2 = 0.7, kCv3 = 0.9, kCn1 = 16.0;
inline constexpr double kCw1 = kCb1 / (kKappa * kKappa) + (1.0 + kCb2) / kSigma;

// chi^3 / (chi^3 + cv1^3), chi = nu~ / nu.
double Fv1(double chi);
// mu_t = rho nu~ fv1 for nu~ >= 0, 0 below (Pa s). `nu` is the kinematic viscosity.
double EddyViscosity(double rho, double nu_tilde, double nu);
// The modified vorticity S~ (1/s) for nu~ >= 0 at wall distance `d` and vorticity magnitude
// `omega`, with TMR's limiter of S-bar: continuous, and above 0.1 omega.
double ModifiedVorticity(double nu_tilde, double nu, double omega, double d);

// The source rho (P - D) per unit volume (kg/(m s^2)) and its derivative with respect to nu~
// at fixed density, vorticity and wall distance: the part the implicit update needs.
struct Source {
  double production = 0;   // rho P
  double destruction = 0;  // rho D
  double value = 0;        // rho (P - D)
  double derivative = 0;   // d value / d nu~ (kg/(m^3 s))
};
// SA for nu~ >= 0, SA-neg's branch below (SA clips nu~ to zero, so never reaches it).
Source Sources(double rho, double nu_tilde, double nu, double omega, double d);

// The diffusion coefficient (mu + rho nu~ fn) / sigma (Pa s), positive for every nu~: below
// zero fn keeps 1 + chi fn positive (its least is 0.009, near chi = -1.4), where the plain
// mu + rho nu~ would turn negative at chi = -1 and make the equation ill posed.
double DiffusionCoefficient(double rho, double nu_tilde, double nu);

// Spalding's law of the wall (kappa 0.41, B 5.0): y+ as a function of u+, one formula through
// the viscous sublayer (y+ = u+), the buffer layer and the log layer.
double SpaldingYPlus(double u_plus);
// u+ = U / u_tau for a velocity U parallel to the wall at distance y with kinematic viscosity
// nu, from Re_y = U y / nu = u+ y+(u+): the root of a convex increasing function, by Newton from
// above (u+ <= sqrt(Re_y)). 0 for Re_y = 0.
double SpaldingUPlus(double re_y);
// Spalding's law at a wall face, for a velocity U (m/s) parallel to the wall at distance y (m):
// the friction velocity, and the eddy viscosity that makes the thin-layer stress
// (mu + mu_t) U / y equal rho u_tau^2 (0 where the first cell is in the viscous sublayer).
struct WallFriction {
  double u_tau = 0;  // m/s
  double mu_t = 0;   // Pa s
};
WallFriction WallFunction(double rho, double mu, double u, double y);

}  // namespace sa
}  // namespace panto::flow
