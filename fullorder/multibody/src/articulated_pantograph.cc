#include "panto/multibody/articulated_pantograph.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "panto/core/error.h"
#include "taylor2.h"

namespace panto {

using detail::Taylor2;
using detail::Value;

namespace {

template <class S>
struct Vec {
  S x, y;
};
template <class S>
Vec<S> operator+(const Vec<S>& a, const Vec<S>& b) {
  return {a.x + b.x, a.y + b.y};
}
template <class S>
Vec<S> operator-(const Vec<S>& a, const Vec<S>& b) {
  return {a.x - b.x, a.y - b.y};
}
template <class S>
Vec<S> operator*(S k, const Vec<S>& a) {
  return {k * a.x, k * a.y};
}
template <class S>
Vec<S> Rotate(S angle, double x, double y) {
  using std::cos;
  using std::sin;
  return {cos(angle) * x - sin(angle) * y, sin(angle) * x + cos(angle) * y};
}
template <class S>
Vec<S> Constant(double x, double y) {
  return {S(x), S(y)};
}

// The intersection of the circles (c1, r1) and (c2, r2) on the side `branch` (+1 or -1) of
// the line from c1 to c2: where a four-bar's two links meet.
template <class S>
Vec<S> Intersect(const Vec<S>& c1, double r1, const Vec<S>& c2, double r2, double branch) {
  using std::sqrt;
  const Vec<S> d = c2 - c1;
  const S dist = sqrt(d.x * d.x + d.y * d.y);
  const Vec<S> e = {d.x / dist, d.y / dist};
  const S along = (S(r1 * r1 - r2 * r2) + dist * dist) / (S(2.0) * dist);
  const S h2 = S(r1 * r1) - along * along;
  PANTO_CHECK(Value(h2) >= 0.0, "articulated pantograph: a four-bar cannot close here (the links ",
              r1, " m and ", r2, " m do not reach across ", Value(dist), " m)");
  const S h = sqrt(h2);
  return {c1.x + along * e.x - S(branch) * h * e.y, c1.y + along * e.y + S(branch) * h * e.x};
}

double Norm(double x, double y) { return std::sqrt(x * x + y * y); }

// The four bars that take cross-flow drag, by their end joints.
constexpr int kBars = 4;

}  // namespace

template <class S>
struct ArticulatedPantograph::Pose {
  Vec<S> O, K, P, G, H, Q, B, attach;
  std::array<Vec<S>, 5> centre;  // lower arm, upper arm, lower rod, upper rod, bracket
  std::array<S, 5> angle;
  std::array<Vec<S>, kBars> bar_a, bar_b;  // each bar's ends
};

template <class S>
ArticulatedPantograph::Pose<S> ArticulatedPantograph::PoseAt(S alpha) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  const auto& o = o_;
  Pose<S> p;
  p.O = Constant<S>(0.0, o.base_pivot_height_m);
  p.G = Constant<S>(o.lower_rod_anchor_m[0], o.lower_rod_anchor_m[1]);
  const Vec<S> along = {cos(alpha), sin(alpha)};
  p.K = p.O + S(o.lower_arm_length_m) * along;
  p.P = Intersect(p.K, o.upper_arm_lever_m, p.G, lower_rod_length_, branch_p_);
  const Vec<S> u = S(1.0 / o.upper_arm_lever_m) * (p.K - p.P);
  p.H = p.K + S(o.upper_arm_length_m) * u;
  const Vec<S> across = {-sin(alpha), cos(alpha)};
  p.Q = p.K + S(o.upper_rod_pivot_m[0]) * along + S(o.upper_rod_pivot_m[1]) * across;
  const double b = Norm(o.bracket_rod_point_m[0], o.bracket_rod_point_m[1]);
  p.B = Intersect(p.H, b, p.Q, upper_rod_length_, branch_b_);
  const S phi = atan2(p.B.y - p.H.y, p.B.x - p.H.x) -
                S(std::atan2(o.bracket_rod_point_m[1], o.bracket_rod_point_m[0]));
  p.attach = p.H + Rotate(phi, 0.0, o.strip_offset_m);
  p.centre = {S(0.5) * (p.O + p.K), S(0.5) * (p.P + p.H), S(0.5) * (p.G + p.P),
              S(0.5) * (p.Q + p.B),
              p.H + Rotate(phi, o.bracket_centre_m[0], o.bracket_centre_m[1])};
  p.angle = {alpha, atan2(u.y, u.x), atan2(p.P.y - p.G.y, p.P.x - p.G.x),
             atan2(p.B.y - p.Q.y, p.B.x - p.Q.x), phi};
  p.bar_a = {p.O, p.P, p.G, p.Q};
  p.bar_b = {p.K, p.H, p.P, p.B};
  return p;
}

ArticulatedPantograph::ArticulatedPantograph(const ArticulatedOptions& options,
                                             double static_uplift_n)
    : o_(options), static_uplift_n_(static_uplift_n) {
  std::string error;
  PANTO_CHECK(options.IsValid(&error), error);
  const auto& o = o_;
  // Size the rods at the design angle: the head above O, the bracket level.
  const double ad = o.design_angle_deg * std::numbers::pi / 180.0;
  const double cos_beta = -o.lower_arm_length_m * std::cos(ad) / o.upper_arm_length_m;
  PANTO_CHECK(std::fabs(cos_beta) < 1.0,
              "pantograph.articulated.upper_arm_length_m = ", o.upper_arm_length_m,
              ": too short to bring the head above the pivot at the design angle");
  const double beta = std::acos(cos_beta);
  const Eigen::Vector2d O(0.0, o.base_pivot_height_m),
      G(o.lower_rod_anchor_m[0], o.lower_rod_anchor_m[1]);
  const Eigen::Vector2d along(std::cos(ad), std::sin(ad)), across(-std::sin(ad), std::cos(ad));
  const Eigen::Vector2d u(std::cos(beta), std::sin(beta));
  const Eigen::Vector2d K = O + o.lower_arm_length_m * along;
  const Eigen::Vector2d P = K - o.upper_arm_lever_m * u, H = K + o.upper_arm_length_m * u;
  const Eigen::Vector2d Q = K + o.upper_rod_pivot_m[0] * along + o.upper_rod_pivot_m[1] * across;
  const Eigen::Vector2d B = H + Eigen::Vector2d(o.bracket_rod_point_m[0], o.bracket_rod_point_m[1]);
  lower_rod_length_ = (P - G).norm();
  upper_rod_length_ = (B - Q).norm();
  // The bars as slender rods about their centres; the bracket as given.
  const double bar_lengths[4] = {o.lower_arm_length_m, o.upper_arm_lever_m + o.upper_arm_length_m,
                                 lower_rod_length_, upper_rod_length_};
  for (int i = 0; i < 4; ++i) inertia_[i] = o.masses_kg[i] * bar_lengths[i] * bar_lengths[i] / 12.0;
  inertia_[kBracket] = o.bracket_inertia_kgm2;
  // The assembly branch of each four-bar: the one that reproduces the design pose.
  auto pick = [](const Vec<double>& want, auto solve) {
    const Vec<double> a = solve(1.0);
    return Norm(a.x - want.x, a.y - want.y) < 1e-9 ? 1.0 : -1.0;
  };
  const Vec<double> Kd{K.x(), K.y()}, Gd{G.x(), G.y()}, Hd{H.x(), H.y()}, Qd{Q.x(), Q.y()};
  branch_p_ = pick({P.x(), P.y()}, [&](double s) {
    return Intersect(Kd, o.upper_arm_lever_m, Gd, lower_rod_length_, s);
  });
  const double b = Norm(o.bracket_rod_point_m[0], o.bracket_rod_point_m[1]);
  branch_b_ =
      pick({B.x(), B.y()}, [&](double s) { return Intersect(Hd, b, Qd, upper_rod_length_, s); });

  // The working point: the strips at the working height pressing with the static uplift.
  const double ms = o.masses_kg[kStrip], g = o.gravity_mps2;
  z_w_ = -(static_uplift_n_ + ms * g) / o.head_spring_n_per_m;
  double alpha = ad, reached = 0.0;
  try {
    for (int it = 0; it < 50; ++it) {
      const Pose<Taylor2> p = PoseAt(Taylor2(alpha, 1.0, 0.0));
      const double r = p.attach.y.v + z_w_ - o.working_height_m;
      alpha -= r / p.attach.y.d;
      if (std::fabs(r) < 1e-13) break;
    }
    reached = AttachmentHeight(alpha) + z_w_;
  } catch (const Error&) {
    reached = -1.0;  // the linkage came apart on the way: out of its reach
  }
  PANTO_CHECK(
      std::fabs(reached - o.working_height_m) < 1e-9 && alpha > 0.0 && alpha < std::numbers::pi / 2,
      "pantograph.articulated.working_height_m = ", o.working_height_m,
      ": the linkage cannot bring the strips there");
  alpha_w_ = alpha;
  // Preload: the lifting torque that holds the uplift at the working point.
  double q_alpha, q_z;
  tau_pre_ = 0.0;
  StaticForces(alpha_w_, z_w_, static_uplift_n_, &q_alpha, &q_z);
  tau_pre_ = -q_alpha;
}

template <class P>
ArticulatedPantograph::InertiaTerms ArticulatedPantograph::InertiaOf(const P& p) const {
  InertiaTerms t{0.0, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    const double m = o_.masses_kg[i];
    const auto& c = p.centre[i];
    const auto& a = p.angle[i];
    t.m11 += m * (c.x.d * c.x.d + c.y.d * c.y.d) + inertia_[i] * a.d * a.d;
    t.h11 += m * (c.x.d * c.x.dd + c.y.d * c.y.dd) + inertia_[i] * a.d * a.dd;
    t.weight += m * c.y.d;
  }
  const double ms = o_.masses_kg[kStrip];
  const auto& S = p.attach;
  t.m11 += ms * (S.x.d * S.x.d + S.y.d * S.y.d);
  t.h11 += ms * (S.x.d * S.x.dd + S.y.d * S.y.dd);
  return t;
}

ArticulatedPantograph::Joints ArticulatedPantograph::JointsAt(double alpha) const {
  const Pose<double> p = PoseAt(alpha);
  auto v = [](const Vec<double>& a) { return Eigen::Vector2d(a.x, a.y); };
  return {v(p.O), v(p.K), v(p.P), v(p.G), v(p.H), v(p.Q), v(p.B)};
}

double ArticulatedPantograph::AttachmentHeight(double alpha) const {
  return PoseAt(alpha).attach.y;
}

void ArticulatedPantograph::StaticForces(double alpha, double z_s, double strip_force_n,
                                         double* q_alpha, double* q_z) const {
  const auto& o = o_;
  const Pose<Taylor2> p = PoseAt(Taylor2(alpha, 1.0, 0.0));
  const double g = o.gravity_mps2, ms = o.masses_kg[kStrip];
  const double weight = InertiaOf(p).weight;  // sum of m_i dy_i/dalpha over the frame
  const double jsy = p.attach.y.d;
  const double tau = tau_pre_ + o.lifting_stiffness_nm_per_rad * (alpha_w_ - alpha);
  *q_alpha = tau - g * weight - (ms * g + strip_force_n) * jsy;
  *q_z = -ms * g - o.head_spring_n_per_m * z_s - strip_force_n;
}

double ArticulatedPantograph::StaticUplift(double alpha) const {
  const auto& o = o_;
  const Pose<Taylor2> p = PoseAt(Taylor2(alpha, 1.0, 0.0));
  const double weight = InertiaOf(p).weight;
  const double tau = tau_pre_ + o.lifting_stiffness_nm_per_rad * (alpha_w_ - alpha);
  return (tau - o.gravity_mps2 * weight) / p.attach.y.d - o.masses_kg[kStrip] * o.gravity_mps2;
}

double ArticulatedPantograph::StaticHeight(double alpha) const {
  const double f = StaticUplift(alpha);
  return AttachmentHeight(alpha) -
         (f + o_.masses_kg[kStrip] * o_.gravity_mps2) / o_.head_spring_n_per_m;
}

double ArticulatedPantograph::StripHeight(const double* s, const RoofMotion& roof) const {
  return roof.z_m + AttachmentHeight(s[0]) + s[1] - o_.working_height_m;
}

double ArticulatedPantograph::StripVelocity(const double* s, const RoofMotion& roof) const {
  const Pose<Taylor2> p = PoseAt(Taylor2(s[0], 1.0, 0.0));
  return roof.w_mps + p.attach.y.d * s[2] + s[3];
}

double ArticulatedPantograph::StripAcceleration(const double* s, const double* d,
                                                const RoofMotion& roof) const {
  const Pose<Taylor2> p = PoseAt(Taylor2(s[0], 1.0, 0.0));
  return roof.a_mps2 + p.attach.y.d * d[2] + p.attach.y.dd * s[2] * s[2] + d[3];
}

AeroKinematics ArticulatedPantograph::AeroKinematicsOf(const double* s,
                                                       const RoofMotion& roof) const {
  const Pose<Taylor2> p = PoseAt(Taylor2(s[0], 1.0, 0.0));
  AeroKinematics k;
  k.z_m[static_cast<int>(AeroBody::kStripSupport)] = StripHeight(s, roof);
  k.w_mps[static_cast<int>(AeroBody::kStripSupport)] = StripVelocity(s, roof);
  k.z_m[static_cast<int>(AeroBody::kBracket)] = roof.z_m + p.centre[kBracket].y.v;
  k.w_mps[static_cast<int>(AeroBody::kBracket)] = roof.w_mps + p.centre[kBracket].y.d * s[2];
  k.z_m[static_cast<int>(AeroBody::kArms)] = roof.z_m + p.centre[kUpperArm].y.v;
  k.w_mps[static_cast<int>(AeroBody::kArms)] = roof.w_mps + p.centre[kUpperArm].y.d * s[2];
  return k;
}

void ArticulatedPantograph::Derivatives(double, const double* s, double contact_force_n,
                                        AeroForces* aero, const RoofMotion& roof,
                                        const InflowState& inflow, double* d) const {
  const auto& o = o_;
  const double alpha = s[0], z = s[1], wa = s[2], wz = s[3];
  const Pose<Taylor2> p = PoseAt(Taylor2(alpha, 1.0, 0.0));
  const double g = o.gravity_mps2, ms = o.masses_kg[kStrip];
  // Mass matrix, velocity terms and the base's inertial load, from virtual power.
  const InertiaTerms in = InertiaOf(p);
  const double m11 = in.m11, h1 = in.h11 * wa * wa, weight = in.weight;
  const auto& S = p.attach;
  const double base1 = (weight + ms * S.y.d) * roof.a_mps2;
  const double m12 = ms * S.y.d, m22 = ms;
  const double h2 = ms * S.y.dd * wa * wa, base2 = ms * roof.a_mps2;

  // Generalised forces.
  const double tau = tau_pre_ + o.lifting_stiffness_nm_per_rad * (alpha_w_ - alpha);
  const double lift_strip = (*aero)[AeroBody::kStripSupport];
  const double lift_bracket = (*aero)[AeroBody::kBracket];
  double q1 = tau - o.pivot_damping_nms_per_rad * wa - g * (weight + ms * S.y.d) -
              contact_force_n * S.y.d + lift_strip * S.y.d + lift_bracket * p.centre[kBracket].y.d;
  double q2 = -ms * g - o.head_spring_n_per_m * z - o.head_damping_ns_per_m * wz - contact_force_n +
              lift_strip;
  // Strip theory on the bars: cross-flow drag from the air relative to each bar's midpoint.
  double lift_arms = 0.0;
  for (int j = 0; j < (o.bar_drag ? kBars : 0); ++j) {
    const Vec<Taylor2> mid = Taylor2(0.5) * (p.bar_a[j] + p.bar_b[j]);
    const double ex0 = p.bar_b[j].x.v - p.bar_a[j].x.v, ey0 = p.bar_b[j].y.v - p.bar_a[j].y.v;
    const double length = Norm(ex0, ey0), ex = ex0 / length, ey = ey0 / length;
    const double wx = -inflow.u_rel_mps - mid.x.d * wa;
    const double wy = -roof.w_mps - mid.y.d * wa;
    const double along = wx * ex + wy * ey;
    const double nx = wx - along * ex, ny = wy - along * ey, wn = Norm(nx, ny);
    const double k = 0.5 * inflow.rho_kgm3 * o.drag_coefficient * o.diameters_m[j] * length * wn;
    q1 += k * nx * mid.x.d + k * ny * mid.y.d;
    lift_arms += k * ny;
  }
  (*aero)[AeroBody::kArms] = lift_arms;

  const double r1 = q1 - h1 - base1, r2 = q2 - h2 - base2;
  const double det = m11 * m22 - m12 * m12;
  d[0] = wa;
  d[1] = wz;
  d[2] = (r1 * m22 - m12 * r2) / det;
  d[3] = (m11 * r2 - m12 * r1) / det;
}

std::vector<double> ArticulatedPantograph::StaticState(double k, double w0, const AeroForces& aero,
                                                       const RoofMotion& roof,
                                                       const InflowState& inflow) const {
  // Newton on the accelerations at rest: the state where the pantograph stays put.
  Eigen::Vector2d x(alpha_w_, z_w_);
  auto residual = [&](const Eigen::Vector2d& q) {
    const double state[4] = {q(0), q(1), 0.0, 0.0};
    // The wire as a two-sided spring while iterating: the pantograph at rest presses on it (its
    // uplift), and a start below the wire (r < 0) would otherwise see no force at all and
    // Newton would follow the uplift out of the linkage's reach.
    const double force = k * (StripHeight(state, roof) - w0);
    AeroForces loads = aero;
    double d[4];
    RoofMotion still = roof;
    still.w_mps = 0.0;
    still.a_mps2 = 0.0;
    Derivatives(0.0, state, force, &loads, still, inflow, d);
    return Eigen::Vector2d(d[2], d[3]);
  };
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d r = residual(x);
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xp = x;
      const double h = j == 0 ? 1e-7 : 1e-8;
      xp(j) += h;
      J.col(j) = (residual(xp) - r) / h;
    }
    const Eigen::Vector2d dx = J.partialPivLu().solve(-r);
    x += dx;
    if (std::fabs(dx(0)) < 1e-13 && std::fabs(dx(1)) < 1e-14) break;
  }
  return {x(0), x(1), 0.0, 0.0};
}

double ArticulatedPantograph::KineticEnergy(const double* s) const {
  const Pose<Taylor2> p = PoseAt(Taylor2(s[0], 1.0, 0.0));
  const double m11 = InertiaOf(p).m11, ms = o_.masses_kg[kStrip], jsy = p.attach.y.d;
  return 0.5 * m11 * s[2] * s[2] + ms * jsy * s[2] * s[3] + 0.5 * ms * s[3] * s[3];
}

double ArticulatedPantograph::PotentialEnergy(const double* s) const {
  const auto& o = o_;
  const Pose<double> p = PoseAt(s[0]);
  double v = 0.0;
  for (int i = 0; i < 5; ++i) v += o.masses_kg[i] * o.gravity_mps2 * p.centre[i].y;
  v += o.masses_kg[kStrip] * o.gravity_mps2 * (p.attach.y + s[1]);
  v += 0.5 * o.head_spring_n_per_m * s[1] * s[1];
  // The lifting torque tau = tau_pre + k (alpha_w - alpha) derives from this potential.
  const double a = s[0];
  v -= tau_pre_ * a + o.lifting_stiffness_nm_per_rad * (alpha_w_ * a - 0.5 * a * a);
  return v;
}

ArticulatedPantograph::Linearisation ArticulatedPantograph::Linearise(
    double contact_stiffness_n_per_m) const {
  const auto& o = o_;
  Linearisation lin;
  // The point: the working point under the static uplift, or at rest on the wire.
  double a0 = alpha_w_, z0 = z_w_, load = static_uplift_n_;
  if (contact_stiffness_n_per_m > 0.0) {
    InflowState still;
    still.u_rel_mps = 0.0;
    const auto rest =
        StaticState(contact_stiffness_n_per_m, 0.0, AeroForces{}, RoofMotion{}, still);
    a0 = rest[0], z0 = rest[1];
    load = contact_stiffness_n_per_m * StripHeight(rest.data(), RoofMotion{});
  }
  // Stiffness: minus the derivative of the static generalised forces, the load held dead.
  auto forces = [&](double a, double z) {
    double q1, q2;
    StaticForces(a, z, load, &q1, &q2);
    return Eigen::Vector2d(q1, q2);
  };
  const double ha = 1e-6, hz = 1e-7;
  lin.stiffness.col(0) = -(forces(a0 + ha, z0) - forces(a0 - ha, z0)) / (2 * ha);
  lin.stiffness.col(1) = -(forces(a0, z0 + hz) - forces(a0, z0 - hz)) / (2 * hz);
  // Mass: the kinetic energy's Hessian in the velocities.
  const double unit_a[4] = {a0, z0, 1.0, 0.0}, unit_z[4] = {a0, z0, 0.0, 1.0},
               both[4] = {a0, z0, 1.0, 1.0};
  const double m11 = 2.0 * KineticEnergy(unit_a), m22 = 2.0 * KineticEnergy(unit_z);
  const double m12 = KineticEnergy(both) - 0.5 * m11 - 0.5 * m22;
  lin.mass << m11, m12, m12, m22;
  // The wire on the strips: k (u_s - u_s0) with u_s = h(alpha) + z_s, so dF = k (J da + dz).
  const double Js = PoseAt(Taylor2(a0, 1.0, 0.0)).attach.y.d;
  const Eigen::Matrix2d frame_and_strip = lin.stiffness;
  lin.stiffness(0, 0) += contact_stiffness_n_per_m * Js * Js;
  lin.stiffness(0, 1) += contact_stiffness_n_per_m * Js;
  lin.stiffness(1, 0) += contact_stiffness_n_per_m * Js;
  lin.stiffness(1, 1) += contact_stiffness_n_per_m;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> eig(
      0.5 * (lin.stiffness + lin.stiffness.transpose()), lin.mass);
  for (int i = 0; i < 2; ++i)
    lin.frequencies_hz.push_back(std::sqrt(std::max(0.0, eig.eigenvalues()(i))) /
                                 (2 * std::numbers::pi));
  // The equivalent chain in vertical coordinates: y_frame = J alpha, y_strip = J alpha + z.
  const double J = Js;
  const double ms = o.masses_kg[kStrip];
  PantographOptions& e = lin.equivalent;
  e.model = PantographModelKind::kLumped;
  e.masses_kg = {ms, m11 / (J * J) - ms};
  e.stiffnesses_n_per_m = {o.head_spring_n_per_m, frame_and_strip(0, 0) / (J * J)};
  e.dampings_ns_per_m = {o.head_damping_ns_per_m, o.pivot_damping_nms_per_rad / (J * J)};
  e.static_uplift_n = static_uplift_n_;
  e.uplift_body = 1;
  e.aero_body = {0, 1, 1};
  return lin;
}

}  // namespace panto
