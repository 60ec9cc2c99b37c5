// Quasi-one-dimensional unsteady compressible flow in a duct whose area may change in space and
// time (a train moving through a tunnel), by cell-centred finite volumes.
//
// Per unit length, with A(x, t) the free flow area:
//   d(rho A)/dt   + d(rho u A)/dx          = 0
//   d(rho u A)/dt + d((rho u^2 + p) A)/dx  = p dA/dx + f                  (f: friction, losses)
//   d(rho E A)/dt + d((rho E + p) u A)/dx  = -p dA/dt + w                 (w: work of moving walls)
// Scheme: MUSCL reconstruction of (rho, u, p) with a switchable limiter, the HLLC Riemann
// solver times the face area, the area source as p_i (A_{i+1/2} - A_{i-1/2}) so that still
// air at uniform pressure stays still, the moving-wall term from the exact swept area, and
// the two-stage SSP Runge-Kutta (Heun) in time: second order in space and time for smooth
// flow. The time step follows a CFL number on max(|u| + c).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "panto/core/keys.h"

namespace panto {

enum class Limiter { kNone, kMinmod, kVanLeer };
const EnumNames<Limiter>& LimiterNames();

// How each end of the duct behaves.
enum class DuctEnd {
  kWall,          // closed: no mass through the end
  kTransmissive,  // zero-gradient (shock-tube tests)
  kPortal,        // open to the atmosphere, with entry and exit loss coefficients
};

struct Quasi1dOptions {
  double gamma = 1.4;
  double cfl = 0.6;  // in (0, 1]
  Limiter limiter = Limiter::kVanLeer;
  DuctEnd left = DuctEnd::kPortal, right = DuctEnd::kPortal;
  // Atmosphere beyond a portal, and its losses: flow into the duct loses
  // (1 + entry_loss) * q of total pressure, flow out leaves at p_atm + (exit_loss - 1) q, with
  // q = rho u^2 / 2 at the portal (exit_loss = 1: the jet's dynamic pressure is lost).
  double p_atm_pa = 101325.0, rho_atm_kgm3 = 1.225;
  double entry_loss = 0.5, exit_loss = 1.0;
};

// The duct's free area and everything that moves in it, at time t, on the solver's grid.
class DuctGeometry {
 public:
  virtual ~DuctGeometry() = default;
  // Face areas (size cells + 1), cell-average areas and their time derivatives (size cells).
  virtual void Areas(double t, std::vector<double>* face_area, std::vector<double>* cell_area,
                     std::vector<double>* cell_area_rate) const = 0;
  // Momentum and energy sources per unit length (friction, losses, moving-wall work) for the
  // cell states; added to `momentum` and `energy`. Default: none.
  virtual void Sources(double /*t*/, const std::vector<double>& /*rho*/,
                       const std::vector<double>& /*u*/, const std::vector<double>& /*p*/,
                       const std::vector<double>& /*cell_area*/, std::vector<double>* /*momentum*/,
                       std::vector<double>* /*energy*/) const {}
};

// A straight duct of constant area (tests).
class ConstantDuct final : public DuctGeometry {
 public:
  explicit ConstantDuct(double area_m2) : area_(area_m2) {}
  void Areas(double, std::vector<double>* face, std::vector<double>* cell,
             std::vector<double>* rate) const override;

 private:
  double area_;
};

class Quasi1dFlow {
 public:
  // Cells of width length/cells over [x0, x0 + length].
  Quasi1dFlow(double x0_m, double length_m, int cells, const DuctGeometry* geometry,
              const Quasi1dOptions& options);

  // Sets the state from primitive variables at time t (cell centres).
  void Initialise(double t,
                  const std::function<void(double x, double* rho, double* u, double* p)>& f);
  // One step of at most dt_max; returns the step taken.
  double Step(double dt_max);
  // Advances to t_end exactly.
  void AdvanceTo(double t_end);

  double time() const { return t_; }
  int cells() const { return n_; }
  double dx() const { return dx_; }
  double x_centre(int i) const { return x0_ + (i + 0.5) * dx_; }
  // Primitive variables of cell i.
  double rho(int i) const { return m_[i] / area_[i]; }
  double u(int i) const { return q_[i] / m_[i]; }
  double p(int i) const;
  // Linear interpolation between cell centres (ends held) of rho, u, p at x.
  void Sample(double x, double* rho, double* u, double* p) const;
  // Totals over the duct: mass (kg), momentum (kg m/s), energy (J).
  double TotalMass() const;
  double TotalMomentum() const;
  double TotalEnergy() const;
  long steps() const { return steps_; }
  // Whether every cell has a finite, positive density and pressure; else the first bad cell.
  bool IsPhysical(int* bad_cell) const;

 private:
  // The primitives (rho_w_, u_w_, p_w_) of a conserved state and the largest |u| + c; records
  // the first non-physical cell in bad_cell_.
  // Without `check`, only the primitives (and 0 is returned).
  double Primitives(const std::vector<double>& m, const std::vector<double>& q,
                    const std::vector<double>& e, const std::vector<double>& area,
                    bool check = true);
  // The right-hand side at time t of the state whose primitives are in rho_w_, u_w_, p_w_,
  // with the areas (face, cell, cell rate) at t.
  void Residual(double t, const std::vector<double>& fa, const std::vector<double>& ca,
                const std::vector<double>& car, std::vector<double>* dm, std::vector<double>* dq,
                std::vector<double>* de);
  template <Limiter kLimiter>
  void ResidualWith(double t, const std::vector<double>& fa, const std::vector<double>& ca,
                    const std::vector<double>& car, std::vector<double>* dm,
                    std::vector<double>* dq, std::vector<double>* de);
  // The boundary state of a portal end given the adjacent cell's state.
  void PortalState(bool left, double rho_i, double u_i, double p_i, double* rho_b, double* u_b,
                   double* p_b) const;

  double x0_, dx_;
  int n_;
  const DuctGeometry* geometry_;
  Quasi1dOptions o_;
  double t_ = 0.0;
  long steps_ = 0;
  double max_wave_speed_ = 0.0;  // of the state at t_
  int bad_cell_ = -1;            // the state's first non-physical cell, -1 if none
  // Conserved per unit length: rho A, rho u A, rho E A; and the areas at time t_.
  std::vector<double> m_, q_, e_, area_, face_area_, area_rate_;
  // Workspaces, allocated once.
  std::vector<double> m1_, q1_, e1_, dm_, dq_, de_, dm1_, dq1_, de1_;
  std::vector<double> rho_w_, u_w_, p_w_, s_rho_, s_u_, s_p_, wave_, bad_, src_q_, src_e_, fa_, ca_,
      car_;
  std::vector<double> f_m_, f_q_, f_e_;
};

// The exact solution of the Riemann problem (Toro, ch. 4) sampled at x/t, for verification.
void ExactRiemann(double gamma, double rho_l, double u_l, double p_l, double rho_r, double u_r,
                  double p_r, double xi, double* rho, double* u, double* p);

}  // namespace panto
