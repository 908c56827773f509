/// \file planar_arm.cpp
/// Closed-form kinematics and Lagrangian dynamics of the fixed-base planar 2R arm.

#include "tmtj/model/planar_arm.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tmtj {

namespace {

/// Shortest round-trip text of a double ("0", "0.1", "nan", "inf").
std::string format_value(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

[[noreturn]] void reject(const char* field, double value, const std::string& rule) {
  throw std::invalid_argument(std::string("PlanarArmParams.") + field + " = " +
                              format_value(value) + ": " + rule);
}

void require_finite(const char* field, double value) {
  if (!std::isfinite(value)) reject(field, value, "must be finite");
}

void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(field, value, "must be > 0 and finite");
}

void require_non_negative(const char* field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) reject(field, value, "must be >= 0 and finite");
}

/// 0 <= lc <= l, where l (named `l_field`) has already been checked.
void require_within(const char* field, double lc, const char* l_field, double l) {
  if (!(lc >= 0.0 && lc <= l))
    reject(field, lc, std::string("must be in [0, ") + l_field + " = " + format_value(l) + "]");
}

/// Whether gravity acts in the plane: only then do H and C read q1. PlanarArm keeps it
/// (`gravity_`) for forward_dynamics() and anchor_trig().
bool has_gravity(const PlanarArmParams& p) noexcept {
  return p.gravity.x() != 0.0 || p.gravity.y() != 0.0;
}

/// sin and cos of the two link angles q1 and q1 + q2, and of the elbow angle q2.
struct LinkAngles {
  double c1, s1, c2, s2, c12, s12;

  explicit LinkAngles(const Eigen::Vector2d& q) noexcept
      : c1(std::cos(q(0))), s1(std::sin(q(0))), c2(std::cos(q(1))), s2(std::sin(q(1))),
        // angle addition: cos(q1 + q2), sin(q1 + q2) without two more trig calls
        c12(c1 * c2 - s1 * s2), s12(s1 * c2 + c1 * s2) {}
  LinkAngles(SinCos a1, SinCos a2) noexcept
      : c1(a1.c), s1(a1.s), c2(a2.c), s2(a2.s), c12(c1 * c2 - s1 * s2), s12(s1 * c2 + c1 * s2) {}
};

/// The link angles at q from data's tracked anchor (detail::tracked_sincos): what the
/// per-state calls of PlanarArm read.
LinkAngles tracked_angles(const Model::ConstVec& q, ModelData& data) noexcept {
  return LinkAngles(detail::tracked_sincos(data, 0, q(0)), detail::tracked_sincos(data, 1, q(1)));
}

/// (2 x 1) x = l1 (c1, s1) + l2 (c12, s12).
Eigen::Vector2d tip(const PlanarArmParams& p, const LinkAngles& a) noexcept {
  return Eigen::Vector2d(p.l1 * a.c1 + p.l2 * a.c12, p.l1 * a.s1 + p.l2 * a.s12);
}

/// (2 x 2) J: column 1 turns the whole arm about the origin, column 2 only link 2.
Eigen::Matrix2d tip_jacobian(const PlanarArmParams& p, const LinkAngles& a) noexcept {
  Eigen::Matrix2d J;
  J << -p.l1 * a.s1 - p.l2 * a.s12, -p.l2 * a.s12,
        p.l1 * a.c1 + p.l2 * a.c12,  p.l2 * a.c12;
  return J;
}

}  // namespace

void PlanarArmParams::validate() const {
  require_positive("m1", m1);
  require_non_negative("I1", I1);
  require_positive("m2", m2);
  require_non_negative("I2", I2);
  require_positive("l1", l1);
  require_positive("l2", l2);
  require_within("lc1", lc1, "l1", l1);
  require_within("lc2", lc2, "l2", l2);
  require_finite("gravity.x", gravity.x());
  require_finite("gravity.y", gravity.y());
}

namespace planar_arm {

Eigen::Vector2d position(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept {
  return tip(p, LinkAngles(q));
}

Eigen::Matrix2d jacobian(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept {
  return tip_jacobian(p, LinkAngles(q));
}

namespace {

/// (2 x 1) Jdot qdot from the link angles' sines and cosines.
Eigen::Vector2d jdot_qdot_at(const PlanarArmParams& p, const LinkAngles& a,
                             const Eigen::Vector2d& qdot) noexcept {
  // Each link's term rotates at its absolute rate w: d/dt (c, s) = w (-s, c), so with
  // qddot = 0 its acceleration is -w^2 (c, s): the centripetal pull toward each joint.
  const double w1 = qdot(0);
  const double w12 = qdot(0) + qdot(1);
  const double k1 = p.l1 * w1 * w1;
  const double k2 = p.l2 * w12 * w12;
  return Eigen::Vector2d(-k1 * a.c1 - k2 * a.c12, -k1 * a.s1 - k2 * a.s12);
}

}  // namespace

Eigen::Vector2d jdot_qdot(const PlanarArmParams& p, const Eigen::Vector2d& q,
                          const Eigen::Vector2d& qdot) noexcept {
  return jdot_qdot_at(p, LinkAngles(q), qdot);
}

namespace {

/// Coriolis and centripetal torques; they depend on q only through s2 = sin q2.
EIGEN_ALWAYS_INLINE Eigen::Vector2d coriolis_at(const Constants& k, double s2,
                                                const Eigen::Vector2d& qdot) noexcept {
  const double q1d = qdot(0);
  const double q2d = qdot(1);
  // h = m2 l1 lc2 s2 (= -dH12/dq2):  C1 = -h (2 q1d q2d + q2d^2),  C2 = h q1d^2
  const double h = k.elbow * s2;
  return Eigen::Vector2d(-h * (2.0 * q1d * q2d + q2d * q2d), h * q1d * q1d);
}

/// Gravity torques G = dV/dq with V = -g . (mA (c1, s1) + mB (c12, s12)), the first moments
/// mA = m1 lc1 + m2 l1 and mB = m2 lc2:  d/dq (-g . (c, s)) = gx s - gy c.
EIGEN_ALWAYS_INLINE Eigen::Vector2d gravity_at(const PlanarArmParams& p, const Constants& k,
                                               const LinkAngles& a) noexcept {
  const double gx = p.gravity.x();
  const double gy = p.gravity.y();
  const double g12 = k.mB * (gx * a.s12 - gy * a.c12);
  return Eigen::Vector2d(k.mA * (gx * a.s1 - gy * a.c1) + g12, g12);
}

EIGEN_ALWAYS_INLINE Eigen::Vector2d bias_at(const PlanarArmParams& p, const Constants& k,
                                            const LinkAngles& a,
                                            const Eigen::Vector2d& qdot) noexcept {
  return coriolis_at(k, a.s2, qdot) + gravity_at(p, k, a);
}

}  // namespace

Eigen::Matrix2d inertia(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept {
  return inertia_from_cos(p, std::cos(q(1)));
}

Eigen::Vector2d bias(const PlanarArmParams& p, const Eigen::Vector2d& q,
                     const Eigen::Vector2d& qdot) noexcept {
  return bias_at(p, constants(p), LinkAngles(q), qdot);
}

namespace {
void kinematics_at(const PlanarArmParams& p, const LinkAngles& a, Terms& t) noexcept {
  t.x = tip(p, a);
  t.J = tip_jacobian(p, a);
}

void all_terms_at(const PlanarArmParams& p, const Constants& k, const LinkAngles& a,
                  const Eigen::Vector2d& qdot, Terms& t) noexcept {
  t.x = tip(p, a);
  t.J = tip_jacobian(p, a);
  t.jdot_qdot = jdot_qdot_at(p, a, qdot);
  t.H = inertia_from_cos(k, a.c2);
  t.C = bias_at(p, k, a, qdot);
}
}  // namespace

void kinematics(const PlanarArmParams& p, const Eigen::Vector2d& q, Terms& t) noexcept {
  kinematics_at(p, LinkAngles(q), t);
}

void all_terms(const PlanarArmParams& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qdot,
               Terms& t) noexcept {
  all_terms_at(p, constants(p), LinkAngles(q), qdot, t);
}

double potential_energy(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept {
  // V = -g . (m1 p_c1 + m2 p_c2) = -g . (mA (c1, s1) + mB (c12, s12))
  const LinkAngles a(q);
  const Constants k = constants(p);
  return -(p.gravity.x() * (k.mA * a.c1 + k.mB * a.c12) +
           p.gravity.y() * (k.mA * a.s1 + k.mB * a.s12));
}

}  // namespace planar_arm

PlanarArm::PlanarArm(const PlanarArmParams& params) : p_(params) {
  p_.validate();
  k_ = planar_arm::constants(p_);
  gravity_ = has_gravity(p_);
}

// The per-state calls take their sines and cosines from data's tracked anchor (model.hpp).

void PlanarArm::kinematics(const ConstVec& q, ModelData& data) const noexcept {
  // One set of sines and cosines serves both x and J.
  planar_arm::Terms t;
  planar_arm::kinematics_at(p_, tracked_angles(q, data), t);
  detail::store_task_terms<2>(t.x, t.J, data);
}

void PlanarArm::jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  data.jdot_qdot = planar_arm::jdot_qdot_at(p_, tracked_angles(q, data), Eigen::Vector2d(qdot(0), qdot(1)));
}

void PlanarArm::dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  // One set of sines and cosines serves both H and C.
  const LinkAngles a = tracked_angles(q, data);
  data.H = planar_arm::inertia_from_cos(k_, a.c2);
  data.C = planar_arm::bias_at(p_, k_, a, Eigen::Vector2d(qdot(0), qdot(1)));
}

void PlanarArm::all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  // kinematics(), jdot_qdot() and dynamics() on one set of sines and cosines.
  planar_arm::Terms t;
  planar_arm::all_terms_at(p_, k_, tracked_angles(q, data), Eigen::Vector2d(qdot(0), qdot(1)), t);
  detail::store_task_terms<2>(t.x, t.J, data);
  data.jdot_qdot = t.jdot_qdot;
  data.H = t.H;
  data.C = t.C;
}

Eigen::Vector2d PlanarArm::forward_dynamics_fixed(const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                                  const Eigen::Vector2d& tau,
                                                  const ModelData& data) const noexcept {
  // H and C as dynamics() forms them. Without gravity only the elbow angle enters (H through
  // cos q2, C through sin q2).
  Eigen::Matrix2d H;
  Eigen::Vector2d C;
  // Sines and cosines from data's anchor near it (anchor_trig()), else from libm.
  if (gravity_) {
    const LinkAngles a(detail::anchored_sincos(data, 0, q(0)), detail::anchored_sincos(data, 1, q(1)));
    H = planar_arm::inertia_from_cos(k_, a.c2);
    C = planar_arm::bias_at(p_, k_, a, qd);
  } else {
    const SinCos a2 = detail::anchored_sincos(data, 1, q(1));
    H = planar_arm::inertia_from_cos(k_, a2.c);
    C = planar_arm::coriolis_at(k_, a2.s, qd);
  }
  // qddot = H^-1 (tau - C) by the 2 x 2 inverse, H^-1 = [h22 -h12; -h12 h11] / det: one
  // division where a Cholesky solve chains two square roots and five divisions (the step's
  // critical path). det = h11 h22 - h12^2 = (I1 + m1 lc1^2 + m2 l1^2)(I2 + m2 lc2^2)
  // - (m2 l1 lc2 c2)^2 > 0 unless link 2 has no inertia about its joint (I2 = lc2 = 0),
  // where H is singular for any method (the run then ends as non-finite).
  const double r1 = tau(0) - C(0);
  const double r2 = tau(1) - C(1);
  const double inv_det = 1.0 / (H(0, 0) * H(1, 1) - H(0, 1) * H(0, 1));
  const double a1 = (H(1, 1) * r1 - H(0, 1) * r2) * inv_det;
  const double a2 = (H(0, 0) * r2 - H(0, 1) * r1) * inv_det;
  // One 2-wide value where the plant's RK4 reads qddot back 2 wide: two scalar stores could
  // not be forwarded to that load (a stall on the step's chain, four times per period).
  return Eigen::Vector2d(a1, a2);
}

void PlanarArm::forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                                 ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept {
  qddot.head<2>() = forward_dynamics_fixed(Eigen::Vector2d(q(0), q(1)), Eigen::Vector2d(qdot(0), qdot(1)),
                                           Eigen::Vector2d(tau(0), tau(1)), data);
}

void PlanarArm::anchor_trig(const ConstVec& q, ModelData& data) const noexcept {
  // forward_dynamics() reads q1's sine and cosine only with gravity.
  if (gravity_) detail::set_anchor(data, 0, q(0));
  detail::set_anchor(data, 1, q(1));
}

double PlanarArm::potential_energy(const ConstVec& q) const noexcept {
  return planar_arm::potential_energy(p_, Eigen::Vector2d(q(0), q(1)));
}

}  // namespace tmtj
