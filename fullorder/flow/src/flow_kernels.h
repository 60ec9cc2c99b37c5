// The flow solver's pointwise kernels and loop helpers, shared by its three files
// (flow_solver.cc: set-up, geometry, checkpoints, outputs; flow_residual.cc: the spatial
// residual; flow_time.cc: the time steps and inner solvers). Private to fullorder/flow.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "panto/core/keys.h"
#include "panto/flow/flow_solver.h"

namespace panto::flow::kernels {

using Mat24 = Eigen::Matrix<double, 2, 4>;

inline std::string PointText(const Vec2& p) {
  return "(" + FormatReal(p.x()) + ", " + FormatReal(p.y()) + ") m";
}

// Sum of term(c) over the cells, taken in blocks of 256 cells: the blocks in parallel, their
// partial sums (in `partial`, at least one per block) added in block order. The result does
// not depend on the thread count, and no thread waits for a serial sum over every cell.
template <class F>
double BlockSum(int cells, int threads, std::vector<double>& partial, F&& term) {
  constexpr int kBlock = 256;
  const int blocks = (cells + kBlock - 1) / kBlock;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int b = 0; b < blocks; ++b) {
    double sum = 0;
    const int end = std::min(cells, (b + 1) * kBlock);
    for (int c = b * kBlock; c < end; ++c) sum += term(c);
    partial[b] = sum;
  }
  double sum = 0;
  for (int b = 0; b < blocks; ++b) sum += partial[b];
  return sum;
}

// Physical flux through a face of unit normal n, per unit length, from a primitive state.
inline State EulerFlux(const State& w, const Vec2& n, double gamma) {
  const double un = w[1] * n.x() + w[2] * n.y();
  const double energy = w[3] / (gamma - 1) + 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2]);
  return {w[0] * un, w[0] * w[1] * un + w[3] * n.x(), w[0] * w[2] * un + w[3] * n.y(),
          (energy + w[3]) * un};
}

// The same from a conservative state (LU-SGS's flux differences).
inline State EulerFluxConservative(const State& u, const Vec2& n, double gamma) {
  const double vx = u[1] / u[0], vy = u[2] / u[0];
  const double p = (gamma - 1) * (u[3] - 0.5 * (u[1] * vx + u[2] * vy));
  const double un = vx * n.x() + vy * n.y();
  return {u[0] * un, u[1] * un + p * n.x(), u[2] * un + p * n.y(), (u[3] + p) * un};
}

// Roe's approximate Riemann solver with Harten's entropy fix on the acoustic waves and, when
// `low_mach`, Rieper's correction: the normal velocity jump in the acoustic waves is scaled by
// z = min(1, max Mach). Without it the pressure dissipation grows like 1/M and the solution at
// M = 0.05 is wrong on any practical mesh.
// On a moving face of normal speed vn the flux is that of the relative motion: the waves travel at
// un - vn and the face sweeps vn U out of the left cell (the ALE form).
inline State RoeFlux(const State& wl, const State& wr, const Vec2& n, double gamma, bool low_mach,
                     double vn = 0.0) {
  const double sl = std::sqrt(wl[0]), sr = std::sqrt(wr[0]);
  const double inv = 1.0 / (sl + sr);
  const double u = (sl * wl[1] + sr * wr[1]) * inv, v = (sl * wl[2] + sr * wr[2]) * inv;
  const double hl = gamma / (gamma - 1) * wl[3] / wl[0] + 0.5 * (wl[1] * wl[1] + wl[2] * wl[2]);
  const double hr = gamma / (gamma - 1) * wr[3] / wr[0] + 0.5 * (wr[1] * wr[1] + wr[2] * wr[2]);
  const double h = (sl * hl + sr * hr) * inv;
  const double q2 = u * u + v * v;
  const double c = std::sqrt(std::max((gamma - 1) * (h - 0.5 * q2), 1e-300));
  const double rho = sl * sr;
  const double un = u * n.x() + v * n.y();

  const double d_rho = wr[0] - wl[0], d_p = wr[3] - wl[3];
  const double dux = wr[1] - wl[1], duy = wr[2] - wl[2];
  double d_un = dux * n.x() + duy * n.y();
  const double dutx = dux - d_un * n.x(), duty = duy - d_un * n.y();
  if (low_mach) {
    const double ml = std::sqrt(wl[1] * wl[1] + wl[2] * wl[2]) / std::sqrt(gamma * wl[3] / wl[0]);
    const double mr = std::sqrt(wr[1] * wr[1] + wr[2] * wr[2]) / std::sqrt(gamma * wr[3] / wr[0]);
    d_un *= std::min(1.0, std::max(ml, mr));
  }
  const double a1 = (d_p - rho * c * d_un) / (2 * c * c);
  const double a2 = d_rho - d_p / (c * c);
  const double a3 = (d_p + rho * c * d_un) / (2 * c * c);
  const double delta = 0.1 * c;
  auto fix = [delta](double lambda) {
    lambda = std::abs(lambda);
    return lambda < delta ? 0.5 * (lambda * lambda + delta * delta) / delta : lambda;
  };
  const double l1 = fix(un - vn - c), l2 = std::abs(un - vn), l3 = fix(un - vn + c);

  State d;
  d[0] = l1 * a1 + l2 * a2 + l3 * a3;
  d[1] = l1 * a1 * (u - c * n.x()) + l2 * (a2 * u + rho * dutx) + l3 * a3 * (u + c * n.x());
  d[2] = l1 * a1 * (v - c * n.y()) + l2 * (a2 * v + rho * duty) + l3 * a3 * (v + c * n.y());
  d[3] = l1 * a1 * (h - c * un) + l2 * (a2 * 0.5 * q2 + rho * (u * dutx + v * duty)) +
         l3 * a3 * (h + c * un);
  State central = EulerFlux(wl, n, gamma) + EulerFlux(wr, n, gamma);
  if (vn != 0.0) central -= vn * (ToConservative(wl, gamma) + ToConservative(wr, gamma));
  return 0.5 * (central - d);
}

// Viscous flux (eqs. 5-7) per unit length from face gradients of u, v, T and face values.
inline State ViscousFlux(const Vec2& gu, const Vec2& gv, const Vec2& gt, double u, double v,
                         double mu, double k, bool heat, const Vec2& n) {
  const double div = gu.x() + gv.y();
  const double txx = mu * (2 * gu.x() - 2.0 / 3.0 * div);
  const double tyy = mu * (2 * gv.y() - 2.0 / 3.0 * div);
  const double txy = mu * (gu.y() + gv.x());
  const double fx = txx * n.x() + txy * n.y(), fy = txy * n.x() + tyy * n.y();
  return {0.0, fx, fy, u * fx + v * fy + (heat ? k * gt.dot(n) : 0.0)};
}

// Gradient of T = p / (rho R) from the primitive gradients.
inline Vec2 TemperatureGradient(const State& w, const Mat24& g, double r) {
  return (g.col(3) / w[0] - w[3] / (w[0] * w[0]) * g.col(0)) / r;
}

// Venkatakrishnan's smooth limiter function for an allowed change d1 and a proposed change d2.
inline double Venkatakrishnan(double d1, double d2, double eps2) {
  const double num = (d1 * d1 + eps2) * d2 + 2 * d2 * d2 * d1;
  const double den = d2 * (d1 * d1 + 2 * d2 * d2 + d1 * d2 + eps2);
  return num / den;
}

// f(c) for every cell, shared out over the threads.
template <class F>
void ForEachCell(int cells, int threads, F&& f) {
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int c = 0; c < cells; ++c) f(c);
}

}  // namespace panto::flow::kernels
