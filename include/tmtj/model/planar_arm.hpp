#pragma once
/// \file planar_arm.hpp
/// The chapter's fixed-base manipulator (Fig 11.2a): a planar two-link (2R) arm.
///
/// Joint 1 turns link 1 about the world origin, joint 2 turns link 2 relative to link 1.
/// Task: the end-effector position x = (x, y) in m, so J is 2 x 2 with det J = l1 l2 sin q2.
///   x = l1 cos q1 + l2 cos(q1 + q2),   y = l1 sin q1 + l2 sin(q1 + q2)
/// Dynamics from Lagrange's equations with each link's mass at its centre of mass (distance
/// lc from its joint) and inertia I about that centre. Gravity is a vector in the plane of
/// motion: zero for the chapter's horizontal arm, (0, -9.81) m/s^2 for the vertical variant.
///
/// The closed-form functions in `namespace planar_arm` work on fixed-size types and are what
/// the `PlanarArm` model (the `Model` interface) and the benchmarks call.

#include <Eigen/Core>

#include "tmtj/model/model.hpp"

namespace tmtj {

/// Mass and geometry of the 2R arm. Defaults: the chapter's values (section 11.3.1).
struct PlanarArmParams {
  double m1 = 4.0;    ///< kg, mass of link 1
  double I1 = 0.333;  ///< kg m^2, inertia of link 1 about its centre of mass
  double m2 = 3.0;    ///< kg, mass of link 2
  double I2 = 0.30;   ///< kg m^2, inertia of link 2 about its centre of mass
  double l1 = 1.0;    ///< m, length of link 1
  double l2 = 1.0;    ///< m, length of link 2
  double lc1 = 0.5;   ///< m, joint 1 to the centre of mass of link 1
  double lc2 = 0.5;   ///< m, joint 2 to the centre of mass of link 2
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();  ///< m/s^2, in the plane (world x, y)

  /// Throws std::invalid_argument naming the field when a value is out of range
  /// (masses, lengths > 0; inertias >= 0; 0 <= lc <= l; everything finite).
  void validate() const;
};

namespace planar_arm {
/// The terms at one state, fixed-size: what `PlanarArm`'s kinematics() and all_terms() write
/// into a ModelData.
struct Terms {
  Eigen::Vector2d x;          ///< (2 x 1) end-effector position x(q), m
  Eigen::Matrix2d J;          ///< (2 x 2) Jacobian dx/dq
  Eigen::Vector2d jdot_qdot;  ///< (2 x 1) Jdot(q, qdot) qdot, m/s^2
  Eigen::Matrix2d H;          ///< (2 x 2) joint-space inertia H(q), kg m^2
  Eigen::Vector2d C;          ///< (2 x 1) C(q, qdot), N m
};
/// t.x and t.J from one set of sines and cosines (the other fields are left as they are);
/// the same bits as position() and jacobian().
void kinematics(const PlanarArmParams& p, const Eigen::Vector2d& q, Terms& t) noexcept;
/// Every field of t from one set of sines and cosines; the same bits as position(),
/// jacobian(), jdot_qdot(), inertia() and bias().
void all_terms(const PlanarArmParams& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qdot,
               Terms& t) noexcept;
/// (2 x 1) end-effector position x(q), m.
Eigen::Vector2d position(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept;
/// (2 x 2) Jacobian dx/dq.
Eigen::Matrix2d jacobian(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept;
/// (2 x 1) Jdot(q, qdot) qdot, m/s^2.
Eigen::Vector2d jdot_qdot(const PlanarArmParams& p, const Eigen::Vector2d& q,
                          const Eigen::Vector2d& qdot) noexcept;
/// (2 x 2) joint-space inertia H(q), kg m^2.
Eigen::Matrix2d inertia(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept;
/// The parts of H and C that depend on the parameters alone. A `PlanarArm` (and a
/// `MobileArm`, for its arm) forms them once, at construction; the free functions form them
/// on each call, by the same expressions in the same order, so both give the same bits.
struct Constants {
  double h22 = 0.0;    ///< I2 + m2 lc2^2: H22, link 2 about joint 2, kg m^2
  double h11_0 = 0.0;  ///< I1 + m1 lc1^2 + m2 l1^2 + h22: H11 less its elbow term, kg m^2
  double elbow = 0.0;  ///< m2 l1 lc2: the elbow coupling, in H (times cos q2) and C (times
                       ///< sin q2), kg m^2
  double mA = 0.0;     ///< m1 lc1 + m2 l1: both links' first moment about joint 1, kg m
  double mB = 0.0;     ///< m2 lc2: link 2's first moment about joint 2, kg m
};

/// The parameters' constants (see `Constants`).
inline Constants constants(const PlanarArmParams& p) noexcept {
  Constants k;
  k.h22 = p.I2 + p.m2 * p.lc2 * p.lc2;
  k.h11_0 = p.I1 + p.m1 * p.lc1 * p.lc1 + p.m2 * p.l1 * p.l1 + k.h22;
  k.elbow = p.m2 * p.l1 * p.lc2;
  k.mA = p.m1 * p.lc1 + p.m2 * p.l1;
  k.mB = p.m2 * p.lc2;
  return k;
}

/// (2 x 2) H from c2 = cos q2 alone (H depends on q only through it), kg m^2. Inline: the
/// plant's RK4 stages call it, and a call returns H through memory.
inline Eigen::Matrix2d inertia_from_cos(const Constants& k, double c2) noexcept {
  // H22 = I2 + m2 lc2^2 (link 2 about joint 2); the elbow term m2 l1 lc2 c2 couples the links.
  const double e = k.elbow * c2;
  const double h11 = k.h11_0 + 2.0 * e;
  const double h12 = k.h22 + e;
  Eigen::Matrix2d H;
  H << h11, h12,
       h12, k.h22;
  return H;
}

/// inertia_from_cos() with the constants formed from p.
inline Eigen::Matrix2d inertia_from_cos(const PlanarArmParams& p, double c2) noexcept {
  return inertia_from_cos(constants(p), c2);
}

/// (2 x 1) C(q, qdot): Coriolis, centripetal and gravity torques, N m.
Eigen::Vector2d bias(const PlanarArmParams& p, const Eigen::Vector2d& q,
                     const Eigen::Vector2d& qdot) noexcept;
/// Potential energy V(q) = -sum m_i g . p_ci, J.
double potential_energy(const PlanarArmParams& p, const Eigen::Vector2d& q) noexcept;
}  // namespace planar_arm

/// The fixed-base 2R arm as a `Model` (n = 2, m = 2, both task axes positions).
class PlanarArm final : public Model {
 public:
  /// Validates the parameters (throws std::invalid_argument).
  explicit PlanarArm(const PlanarArmParams& params = {});
  const PlanarArmParams& params() const noexcept { return p_; }

  std::string_view name() const noexcept override { return "planar_arm"; }
  Eigen::Index dof() const noexcept override { return 2; }
  Eigen::Index task_dim() const noexcept override { return 2; }
  Eigen::Index position_dim() const noexcept override { return 2; }
  std::vector<std::string> joint_names() const override { return {"q1", "q2"}; }
  std::vector<std::string> task_names() const override { return {"x", "y"}; }
  bool joint_is_prismatic(Eigen::Index) const noexcept override { return false; }

  /// kinematics(), jdot_qdot(), dynamics(), all_terms(): the terms of namespace planar_arm's
  /// functions, from sines and cosines through data's anchor, which they move to q when q
  /// has left its range (see Model::kinematics()).
  void kinematics(const ConstVec& q, ModelData& data) const noexcept override;
  void jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  void dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// One set of sines and cosines for x, J, Jdot qdot, H and C.
  void all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// Closed form: H and C from one sin/cos pair of q2 (and of q1 only with gravity), then
  /// qddot by the 2 x 2 inverse (one division). Reads data's anchor (anchor_trig()), never moves it.
  void forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                        ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept override;
  /// forward_dynamics() at fixed size, outside the interface: (2 x 1) qddot, rad/s^2, at q
  /// (2 x 1, rad) and qdot (2 x 1, rad/s) under tau (2 x 1, N m), the same bits. What
  /// ClosedFormRk4Plant's stages call (no virtual call, no run-time-sized views).
  Eigen::Vector2d forward_dynamics_fixed(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot,
                                         const Eigen::Vector2d& tau, const ModelData& data) const noexcept;
  /// Anchors the joint angles forward_dynamics() reads.
  void anchor_trig(const ConstVec& q, ModelData& data) const noexcept override;
  double potential_energy(const ConstVec& q) const noexcept override;

 private:
  PlanarArmParams p_;
  planar_arm::Constants k_;  ///< p_'s constants, formed once
  bool gravity_ = false;     ///< whether gravity acts in the plane (H and C then read q1)
};

}  // namespace tmtj
