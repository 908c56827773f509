/// \file mobile_arm.cpp
/// Closed-form kinematics and Lagrangian dynamics of the 2R arm on a base sliding along x.
///
/// With the shoulder at (q1, 0), the centres of mass are
///   base (q1, 0),  p_c1 = (q1, 0) + lc1 (c2, s2),  p_c2 = (q1, 0) + l1 (c2, s2) + lc2 (c23, s23)
/// and every body moves with q1, so H11 = m_base + m1 + m2. The arm's own block (q2, q3) is
/// that of the fixed-base arm; the base-arm coupling is the arm's x momentum per unit q2d, q3d.

#include "tmtj/model/mobile_arm.hpp"

#include <Eigen/LU>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tmtj {

namespace {

/// Shortest round-trip text of a double ("0", "0.1", "nan", "inf").
std::string format_value(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

[[noreturn]] void reject(const char* field, double value, const char* rule) {
  throw std::invalid_argument(std::string("MobileArmParams.") + field + " = " +
                              format_value(value) + ": " + rule);
}

/// sin and cos of the arm's link angles q2 and q2 + q3, and of the elbow angle q3.
struct LinkAngles {
  double c2, s2, c3, s3, c23, s23;

  explicit LinkAngles(const Eigen::Vector3d& q) noexcept
      : c2(std::cos(q(1))), s2(std::sin(q(1))), c3(std::cos(q(2))), s3(std::sin(q(2))),
        // angle addition: cos(q2 + q3), sin(q2 + q3) without two more trig calls
        c23(c2 * c3 - s2 * s3), s23(s2 * c3 + c2 * s3) {}
  LinkAngles(SinCos a2, SinCos a3) noexcept
      : c2(a2.c), s2(a2.s), c3(a3.c), s3(a3.s), c23(c2 * c3 - s2 * s3), s23(s2 * c3 + c2 * s3) {}
};

/// The link angles at q from data's tracked anchor (detail::tracked_sincos) of the arm's two
/// joints (q1 is the base's position): what the per-state calls of MobileArm read.
LinkAngles tracked_angles(const Model::ConstVec& q, ModelData& data) noexcept {
  return LinkAngles(detail::tracked_sincos(data, 1, q(1)), detail::tracked_sincos(data, 2, q(2)));
}

/// (3 x 1) (x, y, theta): the fixed-base arm's tip shifted by the base position q1.
Eigen::Vector3d tip(const MobileArmParams& p, const Eigen::Vector3d& q,
                    const LinkAngles& a) noexcept {
  const double l1 = p.arm.l1;
  const double l2 = p.arm.l2;
  return Eigen::Vector3d(q(0) + l1 * a.c2 + l2 * a.c23, l1 * a.s2 + l2 * a.s23, q(1) + q(2));
}

/// (3 x 3) J: the base column is the unit x axis; theta = q2 + q3 gives the row (0, 1, 1).
Eigen::Matrix3d tip_jacobian(const MobileArmParams& p, const LinkAngles& a) noexcept {
  const double l1 = p.arm.l1;
  const double l2 = p.arm.l2;
  Eigen::Matrix3d J;
  J << 1.0, -l1 * a.s2 - l2 * a.s23, -l2 * a.s23,
       0.0,  l1 * a.c2 + l2 * a.c23,  l2 * a.c23,
       0.0,  1.0,                     1.0;
  return J;
}

}  // namespace

void MobileArmParams::validate() const {
  if (!(std::isfinite(m_base) && m_base > 0.0))
    reject("m_base", m_base, "must be > 0 and finite");
  if (!std::isfinite(gravity.x())) reject("gravity.x", gravity.x(), "must be finite");
  if (!std::isfinite(gravity.y())) reject("gravity.y", gravity.y(), "must be finite");
  // The arm's rules live in PlanarArmParams::validate(); its gravity is ignored here, so it is
  // not checked, and its message is re-homed from "PlanarArmParams." to "MobileArmParams.arm.".
  PlanarArmParams link_params = arm;
  link_params.gravity.setZero();
  try {
    link_params.validate();
  } catch (const std::invalid_argument& e) {
    constexpr std::string_view prefix = "PlanarArmParams.";
    std::string_view what = e.what();
    if (what.starts_with(prefix)) what.remove_prefix(prefix.size());
    throw std::invalid_argument("MobileArmParams.arm." + std::string(what));
  }
}

namespace mobile_arm {

Eigen::Vector3d position(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept {
  return tip(p, q, LinkAngles(q));
}

Eigen::Matrix3d jacobian(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept {
  return tip_jacobian(p, LinkAngles(q));
}

namespace {

/// (3 x 1) Jdot qdot from the link angles' sines and cosines.
Eigen::Vector3d jdot_qdot_at(const MobileArmParams& p, const LinkAngles& a,
                             const Eigen::Vector3d& qdot) noexcept {
  // The base column and the theta row are constant; the arm's links give the centripetal
  // terms -l w^2 (c, s) at their absolute rates w = q2d and q2d + q3d.
  const double w2 = qdot(1);
  const double w23 = qdot(1) + qdot(2);
  const double k1 = p.arm.l1 * w2 * w2;
  const double k2 = p.arm.l2 * w23 * w23;
  return Eigen::Vector3d(-k1 * a.c2 - k2 * a.c23, -k1 * a.s2 - k2 * a.s23, 0.0);
}

}  // namespace

Eigen::Vector3d jdot_qdot(const MobileArmParams& p, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qdot) noexcept {
  return jdot_qdot_at(p, LinkAngles(q), qdot);
}

namespace {

Eigen::Matrix3d inertia_at(const Constants& k, const LinkAngles& a) noexcept {
  // Base-arm coupling: x momentum of the links per unit joint rate, with the first moments
  // mA = m1 lc1 + m2 l1 (about the shoulder) and mB = m2 lc2 (about the elbow).
  const double mA = k.arm.mA;
  const double mB = k.arm.mB;
  const double h12 = -(mA * a.s2 + mB * a.s23);
  const double h13 = -mB * a.s23;
  Eigen::Matrix3d H;
  H(0, 0) = k.total_mass;
  H(0, 1) = H(1, 0) = h12;
  H(0, 2) = H(2, 0) = h13;
  // The arm's block is the fixed-base arm's H at (q2, q3).
  H.bottomRightCorner<2, 2>() = planar_arm::inertia_from_cos(k.arm, a.c3);
  return H;
}

EIGEN_ALWAYS_INLINE Eigen::Vector3d bias_at(const MobileArmParams& p, const Constants& k,
                                            const LinkAngles& a,
                                            const Eigen::Vector3d& qdot) noexcept {
  const double q2d = qdot(1);
  const double q3d = qdot(2);
  const double w23 = q2d + q3d;
  const double mA = k.arm.mA;
  const double mB = k.arm.mB;
  // Base: C1 = d/dt(H12) q2d + d/dt(H13) q3d, the links' centripetal x force
  //   -(mA c2 q2d^2 + mB c23 (q2d + q3d)^2). H does not depend on q1, and the Christoffel
  // terms in q1d cancel in rows 2 and 3 (dH12/dq3 = dH13/dq2), so the arm rows keep the
  // fixed-base arm's Coriolis terms with h = m2 l1 lc2 s3.
  const double h = k.arm.elbow * a.s3;
  // Gravity G = dV/dq, V = -g . (M (q1, 0) + mA (c2, s2) + mB (c23, s23)), M the total mass.
  const double gx = p.gravity.x();
  const double gy = p.gravity.y();
  const double total_mass = k.total_mass;
  const double g23 = mB * (gx * a.s23 - gy * a.c23);
  const double g2 = mA * (gx * a.s2 - gy * a.c2) + g23;
  return Eigen::Vector3d(-(mA * a.c2 * q2d * q2d + mB * a.c23 * w23 * w23) - total_mass * gx,
                         -h * (2.0 * q2d * q3d + q3d * q3d) + g2,
                         h * q2d * q2d + g23);
}

}  // namespace

Eigen::Matrix3d inertia(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept {
  return inertia_at(constants(p), LinkAngles(q));
}

Eigen::Vector3d bias(const MobileArmParams& p, const Eigen::Vector3d& q,
                     const Eigen::Vector3d& qdot) noexcept {
  return bias_at(p, constants(p), LinkAngles(q), qdot);
}

namespace {
void kinematics_at(const MobileArmParams& p, const Eigen::Vector3d& q, const LinkAngles& a,
                   Terms& t) noexcept {
  t.x = tip(p, q, a);
  t.J = tip_jacobian(p, a);
}

void all_terms_at(const MobileArmParams& p, const Constants& k, const Eigen::Vector3d& q,
                  const Eigen::Vector3d& qdot, const LinkAngles& a, Terms& t) noexcept {
  t.x = tip(p, q, a);
  t.J = tip_jacobian(p, a);
  t.jdot_qdot = jdot_qdot_at(p, a, qdot);
  t.H = inertia_at(k, a);
  t.C = bias_at(p, k, a, qdot);
}
}  // namespace

void kinematics(const MobileArmParams& p, const Eigen::Vector3d& q, Terms& t) noexcept {
  kinematics_at(p, q, LinkAngles(q), t);
}

void all_terms(const MobileArmParams& p, const Eigen::Vector3d& q, const Eigen::Vector3d& qdot,
               Terms& t) noexcept {
  all_terms_at(p, constants(p), q, qdot, LinkAngles(q), t);
}

double potential_energy(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept {
  // V = -g . (M (q1, 0) + mA (c2, s2) + mB (c23, s23))
  const PlanarArmParams& r = p.arm;
  const LinkAngles a(q);
  const double mA = r.m1 * r.lc1 + r.m2 * r.l1;
  const double mB = r.m2 * r.lc2;
  const double total_mass = p.m_base + r.m1 + r.m2;
  return -(p.gravity.x() * (total_mass * q(0) + mA * a.c2 + mB * a.c23) +
           p.gravity.y() * (mA * a.s2 + mB * a.s23));
}

}  // namespace mobile_arm

MobileArm::MobileArm(const MobileArmParams& params) : p_(params) {
  p_.validate();
  k_ = mobile_arm::constants(p_);
}

// The per-state calls take their sines and cosines from data's tracked anchor (model.hpp).

void MobileArm::kinematics(const ConstVec& q, ModelData& data) const noexcept {
  // One set of sines and cosines serves both x and J.
  mobile_arm::Terms t;
  mobile_arm::kinematics_at(p_, Eigen::Vector3d(q(0), q(1), q(2)), tracked_angles(q, data), t);
  detail::store_task_terms<3>(t.x, t.J, data);
}

void MobileArm::jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  data.jdot_qdot = mobile_arm::jdot_qdot_at(p_, tracked_angles(q, data),
                                            Eigen::Vector3d(qdot(0), qdot(1), qdot(2)));
}

void MobileArm::dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  // One set of sines and cosines serves both H and C.
  const LinkAngles a = tracked_angles(q, data);
  data.H = mobile_arm::inertia_at(k_, a);
  data.C = mobile_arm::bias_at(p_, k_, a, Eigen::Vector3d(qdot(0), qdot(1), qdot(2)));
}

void MobileArm::all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  // kinematics(), jdot_qdot() and dynamics() on one set of sines and cosines.
  mobile_arm::Terms t;
  mobile_arm::all_terms_at(p_, k_, Eigen::Vector3d(q(0), q(1), q(2)),
                           Eigen::Vector3d(qdot(0), qdot(1), qdot(2)), tracked_angles(q, data), t);
  detail::store_task_terms<3>(t.x, t.J, data);
  data.jdot_qdot = t.jdot_qdot;
  data.H = t.H;
  data.C = t.C;
}

Eigen::Vector3d MobileArm::forward_dynamics_fixed(const Eigen::Vector3d& q, const Eigen::Vector3d& qdot,
                                                  const Eigen::Vector3d& tau,
                                                  const ModelData& data) const noexcept {
  // H and C from one set of sines and cosines (from data's anchor near it, anchor_trig(),
  // else from libm), then qddot = adj(H) (tau - C) / det H: one division, where a Cholesky
  // solve chains three square roots and six divisions. adj(H) r is formed beside det H and
  // its reciprocal, so one multiply follows the division on the step's critical path (an
  // explicit inverse would multiply adj(H) by it first, then r). H is symmetric positive
  // definite (the kinetic energy of a system of positive masses), so adj(H) is symmetric:
  // six cofactors; and it is well conditioned for the chapter's parameters.
  const LinkAngles a(detail::anchored_sincos(data, 1, q(1)), detail::anchored_sincos(data, 2, q(2)));
  const Eigen::Matrix3d H = mobile_arm::inertia_at(k_, a);
  const Eigen::Vector3d r = tau - mobile_arm::bias_at(p_, k_, a, qdot);
  const double h11 = H(0, 0), h12 = H(0, 1), h13 = H(0, 2), h22 = H(1, 1), h23 = H(1, 2),
               h33 = H(2, 2);
  const double c11 = h22 * h33 - h23 * h23, c12 = h13 * h23 - h12 * h33,
               c13 = h12 * h23 - h13 * h22, c22 = h11 * h33 - h13 * h13,
               c23 = h12 * h13 - h11 * h23, c33 = h11 * h22 - h12 * h12;
  const double inv_det = 1.0 / (h11 * c11 + h12 * c12 + h13 * c13);
  const Eigen::Vector3d adj_r(c11 * r(0) + c12 * r(1) + c13 * r(2),
                              c12 * r(0) + c22 * r(1) + c23 * r(2),
                              c13 * r(0) + c23 * r(1) + c33 * r(2));
  return adj_r * inv_det;
}

void MobileArm::forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                                 ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept {
  // Through a fixed-size block: a run-time-sized assignment is copied by three memcpy calls
  // (head, packets, tail), and a caller reads qddot straight back.
  qddot.head<3>() = forward_dynamics_fixed(Eigen::Vector3d(q(0), q(1), q(2)),
                                           Eigen::Vector3d(qdot(0), qdot(1), qdot(2)),
                                           Eigen::Vector3d(tau(0), tau(1), tau(2)), data);
}

void MobileArm::anchor_trig(const ConstVec& q, ModelData& data) const noexcept {
  // The arm's two joint angles (q1 is the base's position).
  detail::set_anchor(data, 1, q(1));
  detail::set_anchor(data, 2, q(2));
}

double MobileArm::potential_energy(const ConstVec& q) const noexcept {
  return mobile_arm::potential_energy(p_, Eigen::Vector3d(q(0), q(1), q(2)));
}

}  // namespace tmtj
