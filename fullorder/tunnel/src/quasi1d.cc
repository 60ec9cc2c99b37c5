#include "panto/tunnel/quasi1d.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "panto/core/error.h"

namespace panto {

const EnumNames<Limiter>& LimiterNames() {
  static const EnumNames<Limiter> names = {
      {Limiter::kVanLeer, "van_leer"}, {Limiter::kMinmod, "minmod"}, {Limiter::kNone, "none"}};
  return names;
}

void ConstantDuct::Areas(double, std::vector<double>* face, std::vector<double>* cell,
                         std::vector<double>* rate) const {
  std::fill(face->begin(), face->end(), area_);
  std::fill(cell->begin(), cell->end(), area_);
  std::fill(rate->begin(), rate->end(), 0.0);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Flux {
  double m, q, e;
};

// Physical flux per unit area of the primitive state (rho, u, p).
Flux Physical(double g, double rho, double u, double p) {
  const double E = p / (g - 1.0) + 0.5 * rho * u * u;
  return {rho * u, rho * u * u + p, u * (E + p)};
}

// HLLC (Toro, Riemann Solvers and Numerical Methods, 10.4) with Davis wave-speed estimates.
Flux Hllc(double g, double rl, double ul, double pl, double rr, double ur, double pr) {
  const double cl = std::sqrt(g * pl / rl), cr = std::sqrt(g * pr / rr);
  const double sl = std::min(ul - cl, ur - cr), sr = std::max(ul + cl, ur + cr);
  if (sl >= 0.0) return Physical(g, rl, ul, pl);
  if (sr <= 0.0) return Physical(g, rr, ur, pr);
  const double s_star =
      (pr - pl + rl * ul * (sl - ul) - rr * ur * (sr - ur)) / (rl * (sl - ul) - rr * (sr - ur));
  auto star = [&](double r, double u, double p, double s) {
    const double E = p / (g - 1.0) + 0.5 * r * u * u;
    const Flux f = Physical(g, r, u, p);
    const double k = r * (s - u) / (s - s_star);
    const double um = k, uq = k * s_star,
                 ue = k * (E / r + (s_star - u) * (s_star + p / (r * (s - u))));
    return Flux{f.m + s * (um - r), f.q + s * (uq - r * u), f.e + s * (ue - E)};
  };
  return s_star >= 0.0 ? star(rl, ul, pl, sl) : star(rr, ur, pr, sr);
}

// The same HLLC flux without branches: both star states are formed and the one the wave
// speeds pick is kept, so that the face loop vectorises. Every expression is Hllc's, in the
// same order, so the two give the same bits (a discarded side may divide by zero; it is
// never chosen).
[[gnu::always_inline]] inline void HllcSelect(double g, double rl, double ul, double pl, double rr,
                                              double ur, double pr, double* fm, double* fq,
                                              double* fe) {
  const double cl = std::sqrt(g * pl / rl), cr = std::sqrt(g * pr / rr);
  const double sl = std::min(ul - cl, ur - cr), sr = std::max(ul + cl, ur + cr);
  const double El = pl / (g - 1.0) + 0.5 * rl * ul * ul;
  const double Er = pr / (g - 1.0) + 0.5 * rr * ur * ur;
  const double ml = rl * ul, ql = rl * ul * ul + pl, el = ul * (El + pl);
  const double mr = rr * ur, qr = rr * ur * ur + pr, er = ur * (Er + pr);
  const double s_star =
      (pr - pl + rl * ul * (sl - ul) - rr * ur * (sr - ur)) / (rl * (sl - ul) - rr * (sr - ur));
  const double kl = rl * (sl - ul) / (sl - s_star);
  const double uel = kl * (El / rl + (s_star - ul) * (s_star + pl / (rl * (sl - ul))));
  const double kr = rr * (sr - ur) / (sr - s_star);
  const double uer = kr * (Er / rr + (s_star - ur) * (s_star + pr / (rr * (sr - ur))));
  const double msl = ml + sl * (kl - rl), qsl = ql + sl * (kl * s_star - rl * ul),
               esl = el + sl * (uel - El);
  const double msr = mr + sr * (kr - rr), qsr = qr + sr * (kr * s_star - rr * ur),
               esr = er + sr * (uer - Er);
  const bool left = sl >= 0.0, right = !left && sr <= 0.0, star_left = s_star >= 0.0;
  *fm = left ? ml : right ? mr : star_left ? msl : msr;
  *fq = left ? ql : right ? qr : star_left ? qsl : qsr;
  *fe = left ? el : right ? er : star_left ? esl : esr;
}

double Slope(Limiter limiter, double minus, double plus) {
  switch (limiter) {
    case Limiter::kNone:
      return 0.5 * (minus + plus);
    case Limiter::kMinmod:
      if (minus * plus <= 0.0) return 0.0;
      return std::fabs(minus) < std::fabs(plus) ? minus : plus;
    case Limiter::kVanLeer:
      return minus * plus > 0.0 ? 2.0 * minus * plus / (minus + plus) : 0.0;
  }
  return 0.0;
}

// The hot loops, as functions of restrict pointers: GCC honours restrict on parameters (not on
// local pointers), and without it the possible aliasing between the arrays stops it from
// vectorising them. Each kernel is built twice, for AVX2 and for any x86-64, and the loader
// picks the one the processor runs (the same IEEE operations either way: no FMA, so the same
// bits).
#if defined(__x86_64__) && defined(__GNUC__)
#define PANTO_KERNEL [[gnu::target_clones("avx2", "default")]]
#else
#define PANTO_KERNEL
#endif
PANTO_KERNEL void PrimitivesKernel(int n, double g, const double* __restrict m,
                                   const double* __restrict q, const double* __restrict e,
                                   const double* __restrict area, double* __restrict rw,
                                   double* __restrict uw, double* __restrict pw,
                                   double* __restrict ws, double* __restrict bad) {
  for (int i = 0; i < n; ++i) {
    const double r = m[i] / area[i], u = q[i] / m[i];
    const double p = (g - 1.0) * (e[i] / area[i] - 0.5 * r * u * u);
    rw[i] = r;
    uw[i] = u;
    pw[i] = p;
    ws[i] = std::fabs(u) + std::sqrt(g * p / r);
    // 1 where the state is not physical; written so that NaN fails the test too.
    bad[i] = (r > 0.0) & (p > 0.0) & (r < kInf) & (p < kInf) ? 0.0 : 1.0;
  }
}

template <Limiter kLimiter>
PANTO_KERNEL void SlopesKernel(int n, const double* __restrict w, double* __restrict slope) {
  // First order next to the ends.
  slope[0] = slope[n - 1] = 0.0;
  for (int i = 1; i < n - 1; ++i) slope[i] = Slope(kLimiter, w[i] - w[i - 1], w[i + 1] - w[i]);
}

// Interior faces 1..n-1: MUSCL face states, HLLC, times the face area.
PANTO_KERNEL void FacesKernel(int n, double g, const double* __restrict rw,
                              const double* __restrict uw, const double* __restrict pw,
                              const double* __restrict sr, const double* __restrict su,
                              const double* __restrict sp, const double* __restrict a,
                              double* __restrict fm, double* __restrict fq, double* __restrict fe) {
  for (int f = 1; f < n; ++f) {
    const int l = f - 1, r = f;
    const double rl0 = rw[l] + 0.5 * sr[l], ul0 = uw[l] + 0.5 * su[l], pl0 = pw[l] + 0.5 * sp[l];
    const double rr0 = rw[r] - 0.5 * sr[r], ur0 = uw[r] - 0.5 * su[r], pr0 = pw[r] - 0.5 * sp[r];
    // Keep the states physical: first order where the reconstruction is not.
    const bool first = (rl0 <= 0) | (pl0 <= 0) | (rr0 <= 0) | (pr0 <= 0);
    double m, q, e;
    HllcSelect(g, first ? rw[l] : rl0, first ? uw[l] : ul0, first ? pw[l] : pl0,
               first ? rw[r] : rr0, first ? uw[r] : ur0, first ? pw[r] : pr0, &m, &q, &e);
    fm[f] = m * a[f];
    fq[f] = q * a[f];
    fe[f] = e * a[f];
  }
}

// The right-hand sides from the face fluxes, the area terms and the sources.
PANTO_KERNEL void DivergenceKernel(int n, double dx, const double* __restrict fm,
                                   const double* __restrict fq, const double* __restrict fe,
                                   const double* __restrict pw, const double* __restrict a,
                                   const double* __restrict car, const double* __restrict sq,
                                   const double* __restrict se, double* __restrict dm,
                                   double* __restrict dq, double* __restrict de) {
  for (int i = 0; i < n; ++i) {
    dm[i] = -(fm[i + 1] - fm[i]) / dx;
    dq[i] = -(fq[i + 1] - fq[i]) / dx + pw[i] * (a[i + 1] - a[i]) / dx + sq[i];
    de[i] = -(fe[i + 1] - fe[i]) / dx - pw[i] * car[i] + se[i];
  }
}

// Heun's two stages: u1 = u + dt du (first); u = (u + u1 + dt du1) / 2 (second).
PANTO_KERNEL void EulerKernel(int n, double dt, const double* __restrict u,
                              const double* __restrict du, double* __restrict u1) {
  for (int i = 0; i < n; ++i) u1[i] = u[i] + dt * du[i];
}
PANTO_KERNEL void AverageKernel(int n, double dt, double* __restrict u, const double* __restrict u1,
                                const double* __restrict du1) {
  for (int i = 0; i < n; ++i) u[i] = 0.5 * (u[i] + u1[i] + dt * du1[i]);
}

}  // namespace

Quasi1dFlow::Quasi1dFlow(double x0_m, double length_m, int cells, const DuctGeometry* geometry,
                         const Quasi1dOptions& options)
    : x0_(x0_m), dx_(length_m / cells), n_(cells), geometry_(geometry), o_(options) {
  PANTO_ASSERT(cells >= 4 && length_m > 0.0 && geometry != nullptr);
  const size_t n = static_cast<size_t>(cells);
  for (auto* v : {&m_,   &q_,   &e_,    &area_, &area_rate_, &m1_,    &q1_,  &e1_,  &dm_,
                  &dq_,  &de_,  &dm1_,  &dq1_,  &de1_,       &rho_w_, &u_w_, &p_w_, &s_rho_,
                  &s_u_, &s_p_, &wave_, &bad_,  &src_q_,     &src_e_, &ca_,  &car_})
    v->assign(n, 0.0);
  for (auto* v : {&face_area_, &fa_, &f_m_, &f_q_, &f_e_}) v->assign(n + 1, 0.0);
}

void Quasi1dFlow::Initialise(double t,
                             const std::function<void(double, double*, double*, double*)>& f) {
  t_ = t;
  geometry_->Areas(t, &face_area_, &area_, &area_rate_);
  for (int i = 0; i < n_; ++i) {
    double rho, u, p;
    f(x_centre(i), &rho, &u, &p);
    m_[i] = rho * area_[i];
    q_[i] = rho * u * area_[i];
    e_[i] = (p / (o_.gamma - 1.0) + 0.5 * rho * u * u) * area_[i];
  }
  max_wave_speed_ = Primitives(m_, q_, e_, area_);
}

double Quasi1dFlow::p(int i) const {
  const double r = m_[i] / area_[i], u = q_[i] / m_[i];
  return (o_.gamma - 1.0) * (e_[i] / area_[i] - 0.5 * r * u * u);
}

void Quasi1dFlow::PortalState(bool left, double rho_i, double u_i, double p_i, double* rho_b,
                              double* u_b, double* p_b) const {
  const double g = o_.gamma;
  // Work as at a left end (duct to the right); a right end is its mirror image.
  const double u = left ? u_i : -u_i;
  const double c = std::sqrt(g * p_i / rho_i);
  const double J = u - 2.0 * c / (g - 1.0);  // the invariant arriving from inside
  auto sound = [&](double ub) { return 0.5 * (g - 1.0) * (ub - J); };
  double ub = 0.0, rb = 0.0, pb = 0.0;
  // Outflow: the leaving air keeps its entropy K = p / rho^g, and leaves at
  // p_b = p_atm + (exit_loss - 1) rho u^2 / 2: a fixed point on p_b from p_atm, which the
  // small dynamic pressure makes converge in a few sweeps (exactly one for exit_loss = 1).
  const double K = p_i / std::pow(rho_i, g);
  pb = o_.p_atm_pa;
  for (int it = 0; it < 50; ++it) {
    rb = std::pow(pb / K, 1.0 / g);
    ub = J + 2.0 * std::sqrt(g * pb / rb) / (g - 1.0);
    const double next = o_.p_atm_pa + (o_.exit_loss - 1.0) * 0.5 * rb * ub * ub;
    const bool done = std::fabs(next - pb) <= 1e-12 * pb;
    pb = next;
    if (done) break;
  }
  rb = std::pow(pb / K, 1.0 / g);
  ub = J + 2.0 * std::sqrt(g * pb / rb) / (g - 1.0);
  if (ub >= 0.0) {
    // The inside is below the atmosphere: air flows in, with the atmosphere's total enthalpy
    // and total pressure less (1 + entry_loss) q: c_b^2 / (g - 1) + ub^2 / 2 = h0 with
    // c_b = (g - 1)(ub - J)/2, a quadratic in ub.
    const double h0 = g * o_.p_atm_pa / ((g - 1.0) * o_.rho_atm_kgm3);
    const double a = 0.25 * (g - 1.0) + 0.5, b = -0.5 * (g - 1.0) * J,
                 cc = 0.25 * (g - 1.0) * J * J - h0;
    ub = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * cc))) / (2.0 * a);
    ub = std::max(ub, 0.0);
    const double cb = sound(ub);
    pb = o_.p_atm_pa / (1.0 + (1.0 + o_.entry_loss) * g * ub * ub / (2.0 * cb * cb));
    rb = g * pb / (cb * cb);
  }
  *rho_b = rb;
  *u_b = left ? ub : -ub;
  *p_b = pb;
}

double Quasi1dFlow::Primitives(const std::vector<double>& m, const std::vector<double>& q,
                               const std::vector<double>& e, const std::vector<double>& area,
                               bool check) {
  PrimitivesKernel(n_, o_.gamma, m.data(), q.data(), e.data(), area.data(), rho_w_.data(),
                   u_w_.data(), p_w_.data(), wave_.data(), bad_.data());
  if (!check) return 0.0;
  // The largest wave speed and the first bad cell in a loop of their own (a reduction in the
  // kernel would keep it from vectorising).
  bad_cell_ = -1;
  double s = 0.0, any_bad = 0.0;
  for (int i = 0; i < n_; ++i) {
    s = std::max(s, wave_[i]);
    any_bad += bad_[i];
  }
  if (any_bad > 0.0)
    for (int i = 0; i < n_ && bad_cell_ < 0; ++i)
      if (bad_[i] > 0.0) bad_cell_ = i;
  return s;
}

template <Limiter kLimiter>
void Quasi1dFlow::ResidualWith(double t, const std::vector<double>& fa,
                               const std::vector<double>& ca, const std::vector<double>& car,
                               std::vector<double>* dm, std::vector<double>* dq,
                               std::vector<double>* de) {
  const double g = o_.gamma;
  const int n = n_;
  const double *rw = rho_w_.data(), *uw = u_w_.data(), *pw = p_w_.data(), *a = fa.data();
  double *fm = f_m_.data(), *fq = f_q_.data(), *fe = f_e_.data();
  SlopesKernel<kLimiter>(n, rw, s_rho_.data());
  SlopesKernel<kLimiter>(n, uw, s_u_.data());
  SlopesKernel<kLimiter>(n, pw, s_p_.data());
  FacesKernel(n, g, rw, uw, pw, s_rho_.data(), s_u_.data(), s_p_.data(), a, fm, fq, fe);
  // End faces.
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const int i = left ? 0 : n - 1, f = left ? 0 : n;
    const DuctEnd end = left ? o_.left : o_.right;
    Flux flux{};
    if (end == DuctEnd::kWall) {
      // The mirror state: HLLC then gives exactly zero mass and energy flux.
      flux = left ? Hllc(g, rw[i], -uw[i], pw[i], rw[i], uw[i], pw[i])
                  : Hllc(g, rw[i], uw[i], pw[i], rw[i], -uw[i], pw[i]);
    } else if (end == DuctEnd::kTransmissive) {
      flux = Physical(g, rw[i], uw[i], pw[i]);
    } else {
      double rb, ub, pb;
      PortalState(left, rw[i], uw[i], pw[i], &rb, &ub, &pb);
      flux = Physical(g, rb, ub, pb);
    }
    fm[f] = flux.m * a[f];
    fq[f] = flux.q * a[f];
    fe[f] = flux.e * a[f];
  }
  std::fill(src_q_.begin(), src_q_.end(), 0.0);
  std::fill(src_e_.begin(), src_e_.end(), 0.0);
  geometry_->Sources(t, rho_w_, u_w_, p_w_, ca, &src_q_, &src_e_);
  DivergenceKernel(n, dx_, fm, fq, fe, pw, a, car.data(), src_q_.data(), src_e_.data(), dm->data(),
                   dq->data(), de->data());
}

void Quasi1dFlow::Residual(double t, const std::vector<double>& fa, const std::vector<double>& ca,
                           const std::vector<double>& car, std::vector<double>* dm,
                           std::vector<double>* dq, std::vector<double>* de) {
  switch (o_.limiter) {
    case Limiter::kNone:
      return ResidualWith<Limiter::kNone>(t, fa, ca, car, dm, dq, de);
    case Limiter::kMinmod:
      return ResidualWith<Limiter::kMinmod>(t, fa, ca, car, dm, dq, de);
    case Limiter::kVanLeer:
      return ResidualWith<Limiter::kVanLeer>(t, fa, ca, car, dm, dq, de);
  }
}

double Quasi1dFlow::Step(double dt_max) {
  // The state's primitives, areas and largest wave speed at t_ are those the last step (or
  // Initialise) left, so each step computes the geometry once and the primitives twice.
  const double dt = std::min(dt_max, o_.cfl * dx_ / max_wave_speed_);
  // Heun (SSP-RK2): U1 = U + dt R(U, t); U <- (U + U1 + dt R(U1, t + dt)) / 2.
  Residual(t_, face_area_, area_, area_rate_, &dm_, &dq_, &de_);
  EulerKernel(n_, dt, m_.data(), dm_.data(), m1_.data());
  EulerKernel(n_, dt, q_.data(), dq_.data(), q1_.data());
  EulerKernel(n_, dt, e_.data(), de_.data(), e1_.data());
  geometry_->Areas(t_ + dt, &fa_, &ca_, &car_);
  // The intermediate stage's primitives; its wave speed and physicality are not needed (a bad
  // state there shows in the step's result, which is checked).
  Primitives(m1_, q1_, e1_, ca_, /*check=*/false);
  Residual(t_ + dt, fa_, ca_, car_, &dm1_, &dq1_, &de1_);
  AverageKernel(n_, dt, m_.data(), m1_.data(), dm1_.data());
  AverageKernel(n_, dt, q_.data(), q1_.data(), dq1_.data());
  AverageKernel(n_, dt, e_.data(), e1_.data(), de1_.data());
  t_ += dt;
  // The areas at t_ + dt are the second stage's.
  face_area_.swap(fa_);
  area_.swap(ca_);
  area_rate_.swap(car_);
  max_wave_speed_ = Primitives(m_, q_, e_, area_);
  ++steps_;
  return dt;
}

void Quasi1dFlow::AdvanceTo(double t_end) {
  while (t_ < t_end - 1e-12 * std::max(1.0, std::fabs(t_end))) Step(t_end - t_);
}

void Quasi1dFlow::Sample(double x, double* r, double* uu, double* pp) const {
  const double s = (x - x0_) / dx_ - 0.5;
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, n_ - 2);
  const double w = std::clamp(s - i, 0.0, 1.0);
  *r = (1 - w) * rho(i) + w * rho(i + 1);
  *uu = (1 - w) * u(i) + w * u(i + 1);
  *pp = (1 - w) * p(i) + w * p(i + 1);
}

bool Quasi1dFlow::IsPhysical(int* bad_cell) const {
  if (bad_cell_ < 0) return true;
  *bad_cell = bad_cell_;
  return false;
}

double Quasi1dFlow::TotalMass() const {
  double s = 0.0;
  for (double v : m_) s += v;
  return s * dx_;
}
double Quasi1dFlow::TotalMomentum() const {
  double s = 0.0;
  for (double v : q_) s += v;
  return s * dx_;
}
double Quasi1dFlow::TotalEnergy() const {
  double s = 0.0;
  for (double v : e_) s += v;
  return s * dx_;
}

// ---- exact Riemann solver (Toro, ch. 4), for verification

void ExactRiemann(double g, double rl, double ul, double pl, double rr, double ur, double pr,
                  double xi, double* rho, double* u, double* p) {
  const double cl = std::sqrt(g * pl / rl), cr = std::sqrt(g * pr / rr);
  auto f = [&](double ps, double rk, double pk, double ck, double* df) {
    if (ps > pk) {  // shock
      const double A = 2.0 / ((g + 1.0) * rk), B = (g - 1.0) / (g + 1.0) * pk;
      const double s = std::sqrt(A / (ps + B));
      *df = s * (1.0 - 0.5 * (ps - pk) / (ps + B));
      return (ps - pk) * s;
    }
    const double e = (g - 1.0) / (2.0 * g);  // rarefaction
    *df = 1.0 / (rk * ck) * std::pow(ps / pk, -(g + 1.0) / (2.0 * g));
    return 2.0 * ck / (g - 1.0) * (std::pow(ps / pk, e) - 1.0);
  };
  double ps = std::max(1e-12, 0.5 * (pl + pr));
  for (int it = 0; it < 100; ++it) {
    double dfl, dfr;
    const double r = f(ps, rl, pl, cl, &dfl) + f(ps, rr, pr, cr, &dfr) + (ur - ul);
    const double next = std::max(1e-12, ps - r / (dfl + dfr));
    if (std::fabs(next - ps) < 1e-14 * ps) {
      ps = next;
      break;
    }
    ps = next;
  }
  double dfl, dfr;
  const double us = 0.5 * (ul + ur) + 0.5 * (f(ps, rr, pr, cr, &dfr) - f(ps, rl, pl, cl, &dfl));
  const double gm = (g - 1.0) / (g + 1.0);
  if (xi <= us) {  // left of the contact
    if (ps > pl) {
      const double sl =
          ul - cl * std::sqrt((g + 1.0) / (2.0 * g) * ps / pl + (g - 1.0) / (2.0 * g));
      if (xi <= sl) {
        *rho = rl, *u = ul, *p = pl;
        return;
      }
      *rho = rl * (ps / pl + gm) / (gm * ps / pl + 1.0), *u = us, *p = ps;
      return;
    }
    const double csl = cl * std::pow(ps / pl, (g - 1.0) / (2.0 * g));
    if (xi <= ul - cl) {
      *rho = rl, *u = ul, *p = pl;
      return;
    }
    if (xi >= us - csl) {
      *rho = rl * std::pow(ps / pl, 1.0 / g), *u = us, *p = ps;
      return;
    }
    const double c = 2.0 / (g + 1.0) * (cl + (g - 1.0) / 2.0 * (ul - xi));
    *u = 2.0 / (g + 1.0) * (cl + (g - 1.0) / 2.0 * ul + xi);
    *rho = rl * std::pow(c / cl, 2.0 / (g - 1.0));
    *p = pl * std::pow(c / cl, 2.0 * g / (g - 1.0));
    return;
  }
  if (ps > pr) {
    const double sr = ur + cr * std::sqrt((g + 1.0) / (2.0 * g) * ps / pr + (g - 1.0) / (2.0 * g));
    if (xi >= sr) {
      *rho = rr, *u = ur, *p = pr;
      return;
    }
    *rho = rr * (ps / pr + gm) / (gm * ps / pr + 1.0), *u = us, *p = ps;
    return;
  }
  const double csr = cr * std::pow(ps / pr, (g - 1.0) / (2.0 * g));
  if (xi >= ur + cr) {
    *rho = rr, *u = ur, *p = pr;
    return;
  }
  if (xi <= us + csr) {
    *rho = rr * std::pow(ps / pr, 1.0 / g), *u = us, *p = ps;
    return;
  }
  const double c = 2.0 / (g + 1.0) * (cr - (g - 1.0) / 2.0 * (ur - xi));
  *u = 2.0 / (g + 1.0) * (-cr + (g - 1.0) / 2.0 * ur + xi);
  *rho = rr * std::pow(c / cr, 2.0 / (g - 1.0));
  *p = pr * std::pow(c / cr, 2.0 * g / (g - 1.0));
}

}  // namespace panto
