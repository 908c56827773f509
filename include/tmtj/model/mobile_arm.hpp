#pragma once
/// \file mobile_arm.hpp
/// The chapter's mobile-base manipulator (Fig 11.6): a base sliding along the world x axis
/// (prismatic joint, q1 = base position in m) carrying the 2R arm of `PlanarArm` (q2, q3 in
/// rad), its shoulder at (q1, 0).
///
/// Task: x = (end-effector x, end-effector y, end-effector angle theta), theta = q2 + q3:
///   x = q1 + l1 cos q2 + l2 cos(q2 + q3),  y = l1 sin q2 + l2 sin(q2 + q3)
/// J is 3 x 3 with det J = l1 cos q2 (singular at q2 = +-pi/2).
/// Dynamics from Lagrange's equations: base mass m_base plus the arm's links (the base's
/// motion carries both links). Gravity is a vector in the plane, zero in the chapter.

#include <Eigen/Core>

#include "tmtj/model/model.hpp"
#include "tmtj/model/planar_arm.hpp"

namespace tmtj {

/// Defaults: the chapter's values (section 11.3.2).
struct MobileArmParams {
  double m_base = 5.0;  ///< kg, mass of the sliding base
  PlanarArmParams arm;  ///< the 2R arm on the base (its `gravity` field is ignored)
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  ///< m/s^2, in the plane (world x, y)

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

namespace mobile_arm {
/// The terms at one state, fixed-size: what `MobileArm`'s kinematics() and all_terms() write
/// into a ModelData.
struct Terms {
  Eigen::Vector3d x;          ///< (3 x 1) task coordinates (x, y, theta), m, m, rad
  Eigen::Matrix3d J;          ///< (3 x 3) Jacobian dx/dq
  Eigen::Vector3d jdot_qdot;  ///< (3 x 1) Jdot(q, qdot) qdot
  Eigen::Matrix3d H;          ///< (3 x 3) joint-space inertia H(q)
  Eigen::Vector3d C;          ///< (3 x 1) C(q, qdot), N, N m, N m
};
/// The parts of H and C that depend on the parameters alone, as planar_arm::Constants: a
/// `MobileArm` forms them once, the free functions on each call, by the same expressions.
struct Constants {
  planar_arm::Constants arm;  ///< the arm's (mA, mB, the elbow coupling, its H block)
  double total_mass = 0.0;    ///< m_base + m1 + m2: H11, kg
};

/// The parameters' constants (see `Constants`).
inline Constants constants(const MobileArmParams& p) noexcept {
  Constants k;
  k.arm = planar_arm::constants(p.arm);
  k.total_mass = p.m_base + p.arm.m1 + p.arm.m2;
  return k;
}

/// t.x and t.J from one set of sines and cosines (the other fields are left as they are);
/// the same bits as position() and jacobian().
void kinematics(const MobileArmParams& p, const Eigen::Vector3d& q, Terms& t) noexcept;
/// Every field of t from one set of sines and cosines; the same bits as position(),
/// jacobian(), jdot_qdot(), inertia() and bias().
void all_terms(const MobileArmParams& p, const Eigen::Vector3d& q, const Eigen::Vector3d& qdot,
               Terms& t) noexcept;
/// (3 x 1) task coordinates (x, y, theta).
Eigen::Vector3d position(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept;
/// (3 x 3) Jacobian.
Eigen::Matrix3d jacobian(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept;
/// (3 x 1) Jdot(q, qdot) qdot.
Eigen::Vector3d jdot_qdot(const MobileArmParams& p, const Eigen::Vector3d& q,
                          const Eigen::Vector3d& qdot) noexcept;
/// (3 x 3) joint-space inertia H(q).
Eigen::Matrix3d inertia(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept;
/// (3 x 1) C(q, qdot): Coriolis, centripetal and gravity forces (N, N m, N m).
Eigen::Vector3d bias(const MobileArmParams& p, const Eigen::Vector3d& q,
                     const Eigen::Vector3d& qdot) noexcept;
/// Potential energy V(q), J.
double potential_energy(const MobileArmParams& p, const Eigen::Vector3d& q) noexcept;
}  // namespace mobile_arm

/// The mobile-base manipulator as a `Model` (n = 3, m = 3, two position axes + one angle).
class MobileArm final : public Model {
 public:
  explicit MobileArm(const MobileArmParams& params = {});
  const MobileArmParams& params() const noexcept { return p_; }

  std::string_view name() const noexcept override { return "mobile_arm"; }
  Eigen::Index dof() const noexcept override { return 3; }
  Eigen::Index task_dim() const noexcept override { return 3; }
  Eigen::Index position_dim() const noexcept override { return 2; }
  std::vector<std::string> joint_names() const override { return {"q1", "q2", "q3"}; }
  std::vector<std::string> task_names() const override { return {"x", "y", "theta"}; }
  bool joint_is_prismatic(Eigen::Index i) const noexcept override { return i == 0; }

  /// kinematics(), jdot_qdot(), dynamics(), all_terms(): the terms of namespace mobile_arm's
  /// functions, from sines and cosines through data's anchor, which they move to q when q
  /// has left its range (see Model::kinematics()).
  void kinematics(const ConstVec& q, ModelData& data) const noexcept override;
  void jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  void dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// One set of sines and cosines for x, J, Jdot qdot, H and C.
  void all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// Closed form: H and C from one set of sines and cosines, qddot by the 3 x 3 cofactor
  /// inverse (one division). Reads data's anchor (anchor_trig()), never moves it.
  void forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                        ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept override;
  /// forward_dynamics() at fixed size, outside the interface: (3 x 1) qddot (m/s^2, rad/s^2)
  /// at q (3 x 1; m, rad) and qdot (3 x 1) under tau (3 x 1; N, N m), the same bits. What
  /// ClosedFormRk4Plant's stages call (no virtual call, no run-time-sized views).
  Eigen::Vector3d forward_dynamics_fixed(const Eigen::Vector3d& q, const Eigen::Vector3d& qdot,
                                         const Eigen::Vector3d& tau, const ModelData& data) const noexcept;
  /// Anchors the joint angles forward_dynamics() reads.
  void anchor_trig(const ConstVec& q, ModelData& data) const noexcept override;
  double potential_energy(const ConstVec& q) const noexcept override;

 private:
  MobileArmParams p_;
  mobile_arm::Constants k_;  ///< p_'s constants, formed once
};

}  // namespace tmtj
