#pragma once
/// \file model.hpp
/// The one interface every robot model implements: the closed-form planar robots of the
/// chapter, and (later) general robots loaded by a rigid-body engine.
///
/// Shape (Pinocchio-like): a `const Model` describes the robot; a `ModelData`, sized once by
/// `Model::make_data()`, receives what the model computes. The per-state calls never allocate
/// and never throw, so a simulator step or a controller loop may call them freely. A model knows
/// nothing of control laws.
///
/// Conventions:
///  - `q` (n x 1): generalized coordinates (rad for revolute joints, m for prismatic ones).
///  - `x` (m x 1): task coordinates. The first `position_dim()` of them are Cartesian
///    positions in metres (the end-effector position used for the error norm); any further
///    ones are orientations in rad.
///  - Dynamics (eq 11.1): H(q) qddot + C(q, qdot) = Q, with C holding the Coriolis,
///    centripetal and gravity terms.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tmtj/model/angle_increment.hpp"

namespace tmtj {

/// Backend-specific scratch a model may need (for example an engine's own data block).
/// The closed-form models need none.
struct ModelScratch {
  virtual ~ModelScratch() = default;
};

/// What a model computes for one state. Sized once by `Model::make_data()`.
struct ModelData {
  Eigen::VectorXd x;          ///< (m x 1) task coordinates x(q)
  Eigen::MatrixXd J;          ///< (m x n) task Jacobian dx/dq
  Eigen::VectorXd jdot_qdot;  ///< (m x 1) Jdot(q, qdot) qdot
  Eigen::MatrixXd H;          ///< (n x n) joint-space inertia, symmetric positive definite
  Eigen::VectorXd C;          ///< (n x 1) Coriolis + centripetal + gravity generalized forces
  /// The trigonometric anchor: (n x 1) joint angles q_a and their sines and cosines. The
  /// closed-form models take sin and cos of a joint within 1/16 rad of its q_a by angle
  /// addition from them (angle_increment.hpp) instead of a libm call: forward_dynamics()
  /// from the anchor `Model::anchor_trig()` set (a plant sets it at the start of a step), the
  /// per-state calls (kinematics(), jdot_qdot(), dynamics(), all_terms()) from one they move
  /// to q themselves when q has left its range (detail::tracked_sincos). A NaN q_a entry
  /// (make_data()'s value) means no anchor there.
  Eigen::VectorXd anchor_q, anchor_sin, anchor_cos;
  std::unique_ptr<ModelScratch> scratch;  ///< backend scratch, or null
};

namespace detail {
/// Whether data's three anchor fields have an entry for joint i (make_data() sizes them).
inline bool has_anchor_slot(const ModelData& data, Eigen::Index i) noexcept {
  return i < data.anchor_q.size() && i < data.anchor_sin.size() && i < data.anchor_cos.size();
}

/// sin and cos of joint i at angle qi: from data's anchor (angle_increment.hpp) when data has
/// one sized for joint i and qi is within 1/16 rad of it, else from libm.
inline SinCos anchored_sincos(const ModelData& data, Eigen::Index i, double qi) noexcept {
  if (!has_anchor_slot(data, i)) return {std::sin(qi), std::cos(qi)};
  return sincos_near(qi, data.anchor_q(i), data.anchor_sin(i), data.anchor_cos(i));
}

/// Sets data's anchor for joint i at angle qi (libm's sin and cos), if data is sized for it.
inline void set_anchor(ModelData& data, Eigen::Index i, double qi) noexcept {
  if (!has_anchor_slot(data, i)) return;
  data.anchor_q(i) = qi;
  data.anchor_sin(i) = std::sin(qi);
  data.anchor_cos(i) = std::cos(qi);
}

/// sin and cos of joint i at angle qi for the per-state calls (kinematics(), jdot_qdot(),
/// dynamics(), all_terms()) of the closed-form models: from data's anchor when qi is within
/// 1/16 rad of it (angle_increment.hpp), else from libm, and then the anchor moves to qi, so
/// that a loop's next calls, a period's motion away, take the series again (at the chapter's
/// speeds an anchor serves several periods). At the anchor itself, and on a fresh
/// make_data(), libm's bits. Without a slot for joint i, libm's.
inline SinCos tracked_sincos(ModelData& data, Eigen::Index i, double qi) noexcept {
  if (!has_anchor_slot(data, i)) return {std::sin(qi), std::cos(qi)};
  return follow_anchor(qi, data.anchor_q(i), data.anchor_sin(i), data.anchor_cos(i));
}

/// data.x = x ((K x 1)) and data.J = J ((K x K)) through fixed-size views where data has those
/// sizes (make_data()), else by resizing copies. A caller reads them back as packets, which
/// element-wise stores of a run-time-sized copy could not forward from the store buffer.
template <int K>
void store_task_terms(const Eigen::Matrix<double, K, 1>& x, const Eigen::Matrix<double, K, K>& J,
                      ModelData& data) noexcept {
  if (data.x.size() == K && data.J.rows() == K && data.J.cols() == K) {
    Eigen::Map<Eigen::Matrix<double, K, 1>>(data.x.data()) = x;
    Eigen::Map<Eigen::Matrix<double, K, K>>(data.J.data()) = J;
  } else {
    data.x = x;
    data.J = J;
  }
}
}  // namespace detail

/// Abstract robot model. Implementations: `PlanarArm`, `MobileArm`.
class Model {
 public:
  using ConstVec = Eigen::Ref<const Eigen::VectorXd>;

  virtual ~Model() = default;

  /// A short identifier, e.g. "planar_arm".
  virtual std::string_view name() const noexcept = 0;
  /// n: number of joints (generalized coordinates).
  virtual Eigen::Index dof() const noexcept = 0;
  /// m: number of task axes.
  virtual Eigen::Index task_dim() const noexcept = 0;
  /// How many leading task axes are Cartesian positions (m); the rest are angles (rad).
  virtual Eigen::Index position_dim() const noexcept = 0;

  /// Names of the joints, e.g. {"q1", "q2"} (size n).
  virtual std::vector<std::string> joint_names() const = 0;
  /// Names of the task axes, e.g. {"x", "y"} or {"x", "y", "theta"} (size m).
  virtual std::vector<std::string> task_names() const = 0;
  /// Whether joint i is prismatic (its coordinate in m, its force in N) or revolute (rad, N m).
  virtual bool joint_is_prismatic(Eigen::Index i) const noexcept = 0;

  /// A `ModelData` with every field sized for this model.
  virtual ModelData make_data() const;

  /// Writes `data.x` and `data.J` for configuration q.
  ///
  /// The per-state calls below (kinematics(), jdot_qdot(), dynamics(), all_terms()) may keep
  /// state in data besides their outputs: the closed-form models take their sines and
  /// cosines from data's anchor (see ModelData) and move it. Their results then depend on
  /// (q, the anchor): within 2^-52 (absolute) of libm's sines and cosines, libm's own bits on
  /// a fresh make_data(); the same history gives the same bits. Give each loop its own data.
  virtual void kinematics(const ConstVec& q, ModelData& data) const noexcept = 0;
  /// Writes `data.jdot_qdot` = Jdot(q, qdot) qdot.
  virtual void jdot_qdot(const ConstVec& q, const ConstVec& qdot,
                         ModelData& data) const noexcept = 0;
  /// Writes `data.H` = H(q) and `data.C` = C(q, qdot).
  virtual void dynamics(const ConstVec& q, const ConstVec& qdot,
                        ModelData& data) const noexcept = 0;
  /// Everything the model-based law reads at (q, qdot): data.x and data.J (kinematics()),
  /// data.jdot_qdot (jdot_qdot()), data.H and data.C (dynamics()), each with the same bits
  /// as its own call writes from the same data. Default: the three calls in turn. The closed-form models
  /// override it to compute their sines and cosines once, as Pinocchio's computeAllTerms
  /// shares one pass over the tree. noexcept, allocation-free.
  virtual void all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept;
  /// Forward dynamics: qddot = H(q)^-1 (tau - C(q, qdot)) ((n x 1), sized), the joint
  /// accelerations under the generalized forces tau ((n x 1)), as Pinocchio's aba. What a
  /// plant integrates. Default: dynamics() into `data`, then a Cholesky solve (fixed-size for
  /// n <= 3, in place of data.H above): data.H and data.C are overwritten. Models with a
  /// cheaper closed form override it (PlanarArm). noexcept, allocation-free.
  virtual void forward_dynamics(const ConstVec& q, const ConstVec& qdot, const ConstVec& tau,
                                ModelData& data, Eigen::Ref<Eigen::VectorXd> qddot) const noexcept;
  /// Stores in data's anchor the sines and cosines at q ((n x 1)) of the joint angles
  /// forward_dynamics() reads, so that its calls at configurations near q (an integrator's
  /// stages, over one step or several: ClosedFormRk4Plant) form them by angle addition. The results of forward_dynamics()
  /// then depend on (q, the anchor): sines and cosines within 2^-52 of libm's (absolute),
  /// and the same bits as without an anchor at q itself. Default: no anchor (entries stay NaN), for
  /// models whose forward dynamics has no such shortcut. noexcept, allocation-free.
  virtual void anchor_trig(const ConstVec& q, ModelData& data) const noexcept;
  /// Potential energy V(q) in J (gravity only; zero without gravity). C(q, 0) = dV/dq.
  virtual double potential_energy(const ConstVec& q) const noexcept = 0;

  /// The task error e ((m x 1), sized) between a desired and an actual task vector (both
  /// (m x 1)), the e the laws act on. Default: e = x_des - x (positions, planar angles).
  /// Models with orientation axes override it: `MujocoModel` puts the rotation vector of
  /// R_des R^T in the rx, ry, rz block (see mujoco_model.hpp). noexcept, allocation-free.
  virtual void task_error(const ConstVec& x_des, const ConstVec& x,
                          Eigen::Ref<Eigen::VectorXd> e) const noexcept {
    // At the chapter's sizes through fixed-size blocks: a law reads e back as packets, which
    // a run-time-sized (element-wise) store could not forward. The same subtractions.
    const bool same_size = x_des.size() == e.size() && x.size() == e.size();
    if (same_size && e.size() == 2) e.head<2>() = x_des.head<2>() - x.head<2>();
    else if (same_size && e.size() == 3) e.head<3>() = x_des.head<3>() - x.head<3>();
    else e = x_des - x;
  }

  /// Kinetic energy 0.5 qdot^T H(q) qdot in J; uses (and overwrites) data.H and data.C.
  double kinetic_energy(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept;
};

}  // namespace tmtj
