// The Spalart-Allmaras model, pointwise (panto/flow/spalart_allmaras.h).
#include "panto/flow/spalart_allmaras.h"

#include <algorithm>
#include <cmath>

namespace panto::flow {

const EnumNames<TurbulenceModel>& TurbulenceModelNames() {
  static const EnumNames<TurbulenceModel> names = {{TurbulenceModel::kNone, "none"},
                                                   {TurbulenceModel::kSa, "sa"},
                                                   {TurbulenceModel::kSaNeg, "sa_neg"}};
  return names;
}

const EnumNames<WallTreatment>& WallTreatmentNames() {
  static const EnumNames<WallTreatment> names = {{WallTreatment::kResolved, "resolved"},
                                                 {WallTreatment::kWallFunction, "wall_function"}};
  return names;
}

const EnumNames<TurbulenceCoupling>& TurbulenceCouplingNames() {
  static const EnumNames<TurbulenceCoupling> names = {
      {TurbulenceCoupling::kGaussSeidel, "gauss_seidel"}, {TurbulenceCoupling::kJacobi, "jacobi"}};
  return names;
}

bool TurbulenceOptions::IsValid(std::string* error) const {
  if (wall_treatment == WallTreatment::kWallFunction && !active()) {
    if (error)
      *error =
          "flow.turbulence.wall_treatment = wall_function: needs flow.turbulence.model sa "
          "or sa_neg (a laminar flow resolves its walls)";
    return false;
  }
  if (!(freestream_ratio > 0 && std::isfinite(freestream_ratio))) {
    if (error)
      *error = "flow.turbulence.freestream_ratio = " + FormatReal(freestream_ratio) +
               ": must be > 0 and finite";
    return false;
  }
  if (!(prandtl_turbulent > 0 && std::isfinite(prandtl_turbulent))) {
    if (error)
      *error = "flow.turbulence.prandtl_turbulent = " + FormatReal(prandtl_turbulent) +
               ": must be > 0 and finite";
    return false;
  }
  return true;
}

void BindKeys(KeySchema& schema, TurbulenceOptions* o, const std::string& prefix) {
  schema.Section(prefix, "The turbulence closure: none (laminar) or Spalart-Allmaras (URANS).");
  schema.Choice(prefix + ".model", &o->model, TurbulenceModelNames(),
                "none: laminar; sa: Spalart-Allmaras (nu~ clipped at 0); sa_neg: its negative "
                "form (NASA TMR), robust where nu~ undershoots");
  schema.Choice(prefix + ".wall_treatment", &o->wall_treatment, WallTreatmentNames(),
                "resolved: nu~ = 0 on walls, first cells at y+ ~ 1; wall_function: Spalding's "
                "law sets the wall shear and nu~ = kappa u_tau d in the first cells (y+ 1-300)");
  schema.Choice(prefix + ".coupling", &o->coupling, TurbulenceCouplingNames(),
                "gauss_seidel: each inner iteration's mean-flow update takes the eddy viscosity "
                "of the nu~ just updated (one more residual evaluation; converges wall-resolved "
                "layers); jacobi: that of the iteration's start (enough under the wall function)");
  schema.Real(prefix + ".freestream_ratio", &o->freestream_ratio, "", Range::Positive(),
              "nu~ / nu of the air entering the domain and of the initial field (TMR: 3)");
  schema.Real(prefix + ".prandtl_turbulent", &o->prandtl_turbulent, "", Range::Positive(),
              "turbulent Prandtl number of the eddy viscosity's heat conduction");
}

namespace sa {

double Fv1(double chi) {
  const double c3 = chi * chi * chi;
  return c3 / (c3 + kCv1 * kCv1 * kCv1);
}

double EddyViscosity(double rho, double nu_tilde, double nu) {
  return nu_tilde > 0 ? rho * nu_tilde * Fv1(nu_tilde / nu) : 0.0;
}

namespace {
// S~ and its derivative with respect to nu~ (through fv1 and fv2), from chi = nu~ / nu and
// 1 / (kappa d)^2, which the caller has (0 far from every wall, d = inf).
struct Vorticity {
  double value, derivative;
};
Vorticity ModifiedVorticityAndDerivative(double nu_tilde, double chi, double omega,
                                         double inv_kd2) {
  const double c3 = chi * chi * chi, cv1_3 = kCv1 * kCv1 * kCv1;
  const double fv1 = c3 / (c3 + cv1_3);
  const double dfv1 = 3.0 * chi * chi * cv1_3 / ((c3 + cv1_3) * (c3 + cv1_3));  // d / d chi
  const double q = 1.0 + chi * fv1;
  const double fv2 = 1.0 - chi / q;
  const double dfv2 = -(1.0 - chi * chi * dfv1) / (q * q);  // d / d chi
  const double s_bar = nu_tilde * fv2 * inv_kd2;
  const double ds_bar = (fv2 + chi * dfv2) * inv_kd2;
  if (s_bar >= -kCv2 * omega) return {omega + s_bar, ds_bar};
  // TMR's note (c): below -cv2 Omega, S-bar is replaced by a smooth continuation that takes S~
  // from (1 - cv2) Omega = 0.3 Omega down towards (1 - cv3) Omega = 0.1 Omega, never to zero,
  // so the production never changes sign.
  const double num = kCv2 * kCv2 * omega + kCv3 * s_bar;
  const double den = (kCv3 - 2 * kCv2) * omega - s_bar;
  return {omega + omega * num / den, omega * (kCv3 * den + num) / (den * den) * ds_bar};
}
}  // namespace

double ModifiedVorticity(double nu_tilde, double nu, double omega, double d) {
  return ModifiedVorticityAndDerivative(nu_tilde, nu_tilde / nu, omega,
                                        1.0 / (kKappa * kKappa * d * d))
      .value;
}

namespace {
// SA's production and destruction for nu~ >= 0, each divided by rho, and the derivative of
// their difference with respect to nu~.
struct PositiveTerms {
  double production, destruction, derivative;
};
// cw3^6, exact (64), once rather than a pow per cell and per call.
constexpr double kCw3Pow6 = kCw3 * kCw3 * kCw3 * kCw3 * kCw3 * kCw3;
PositiveTerms PositiveBranch(double nu_tilde, double nu, double omega, double d) {
  const double inv_kd2 = 1.0 / (kKappa * kKappa * d * d);
  const double inv_d2 = 1.0 / (d * d);
  const double chi = nu_tilde / nu;
  const double ft2 = kCt3 * std::exp(-kCt4 * chi * chi);
  const double dft2 = -2.0 * kCt4 * chi * ft2 / nu;  // d ft2 / d nu~

  const Vorticity s_tilde_terms = ModifiedVorticityAndDerivative(nu_tilde, chi, omega, inv_kd2);
  const double s_tilde = s_tilde_terms.value, ds_tilde = s_tilde_terms.derivative;

  double r = 10.0, dr = 0.0;
  if (s_tilde > 0) {
    const double r_free = nu_tilde * inv_kd2 / s_tilde;
    if (r_free < 10.0) {
      r = r_free;
      dr = inv_kd2 / s_tilde - r_free * ds_tilde / s_tilde;
    }
  }
  // Sixth powers multiplied out and the sixth root as a cube root of a square root: pow was an
  // eighth of the wall-function panhead's step.
  auto sixth = [](double x) {
    const double x3 = x * x * x;
    return x3 * x3;
  };
  const double r5 = r * r * r * r * r;
  const double g = r + kCw2 * (r5 * r - r);
  const double dg = dr * (1.0 + kCw2 * (6.0 * r5 - 1.0));
  const double g6 = sixth(g);
  const double root = std::cbrt(std::sqrt((1.0 + kCw3Pow6) / (g6 + kCw3Pow6)));  // fw / g
  const double fw = g * root;
  const double dfw = root * kCw3Pow6 / (g6 + kCw3Pow6) * dg;

  const double p = kCb1 * (1.0 - ft2) * s_tilde;                               // P / nu~
  const double dp = kCb1 * ((1.0 - ft2) * ds_tilde - dft2 * s_tilde);          // d (P / nu~)
  const double dcoef = (kCw1 * fw - kCb1 / (kKappa * kKappa) * ft2) * inv_d2;  // D / nu~^2
  const double ddcoef = (kCw1 * dfw - kCb1 / (kKappa * kKappa) * dft2) * inv_d2;
  const double nt2 = nu_tilde * nu_tilde;
  return {p * nu_tilde, dcoef * nt2, (p + dp * nu_tilde) - (2.0 * dcoef * nu_tilde + ddcoef * nt2)};
}
}  // namespace

Source Sources(double rho, double nu_tilde, double nu, double omega, double d) {
  Source s;
  if (nu_tilde < 0) {
    const double inv_d2 = 1.0 / (d * d);
    const double p = kCb1 * (1.0 - kCt3) * omega;  // P / nu~
    s.production = rho * p * nu_tilde;
    s.destruction = -rho * kCw1 * nu_tilde * nu_tilde * inv_d2;
    s.value = s.production - s.destruction;
    s.derivative = rho * (p + 2.0 * kCw1 * nu_tilde * inv_d2);
    return s;
  }
  const PositiveTerms t = PositiveBranch(nu_tilde, nu, omega, d);
  s.production = rho * t.production;
  s.destruction = rho * t.destruction;
  s.value = s.production - s.destruction;
  // The whole derivative, through S~, fw's r and ft2 as well: near a wall, fw's growth with r
  // makes the destruction's derivative several times its frozen 2 D / nu~, and an implicit
  // update with the frozen one overshoots there by more than the update itself, into a
  // two-cycle that never converges (docs/design_notes.md). Analytic rather than a difference
  // quotient, which took a second evaluation of every term, a tenth of the wall-function
  // panhead's step.
  s.derivative = rho * t.derivative;
  return s;
}

double DiffusionCoefficient(double rho, double nu_tilde, double nu) {
  if (nu_tilde >= 0) return rho * (nu + nu_tilde) / kSigma;
  const double chi = nu_tilde / nu, chi3 = chi * chi * chi;
  const double fn = (kCn1 + chi3) / (kCn1 - chi3);
  return rho * (nu + nu_tilde * fn) / kSigma;
}

namespace {
constexpr double kSpaldingB = 5.0;
}

double SpaldingYPlus(double u_plus) {
  const double k = kKappa * u_plus;
  return u_plus +
         std::exp(-kKappa * kSpaldingB) * (std::exp(k) - 1.0 - k - k * k / 2.0 - k * k * k / 6.0);
}

double SpaldingUPlus(double re_y) {
  if (!(re_y > 0)) return 0.0;
  // Newton on f(u+) = ln(u+ y+(u+) / Re_y), nearly linear in the log layer where u+ y+ grows
  // as an exponential, inside a bracket: f < 0 at 0, and f >= 0 at sqrt(Re_y) (y+ >= u+) and at
  // u+ = 200 (y+ ~ 1e35, beyond any flow). A step that leaves the bracket bisects it.
  const double e = std::exp(-kKappa * kSpaldingB);
  double lo = 0, hi = std::min(std::sqrt(re_y), 200.0), u = hi;
  for (int i = 0; i < 200; ++i) {
    const double k = kKappa * u;
    const double y = SpaldingYPlus(u);
    const double dy = 1.0 + e * kKappa * (std::exp(k) - 1.0 - k - k * k / 2.0);  // dy+/du+
    const double f = std::log(u * y / re_y);
    if (f > 0)
      hi = u;
    else
      lo = u;
    if (f == 0) break;
    double next = u - f / (1.0 / u + dy / y);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - u) <= 1e-14 * u;
    u = next;
    if (done) break;
  }
  return u;
}

WallFriction WallFunction(double rho, double mu, double u, double y) {
  const double re_y = rho * u * y / mu;
  if (!(re_y > 0)) return {};
  const double u_plus = SpaldingUPlus(re_y);
  // tau = rho U^2 / u+^2 = (mu + mu_t) U / y.
  return {u / u_plus, std::max(0.0, mu * (re_y / (u_plus * u_plus) - 1.0))};
}

}  // namespace sa
}  // namespace panto::flow
