#pragma once
/// \file mujoco_model.hpp
/// A robot model computed by MuJoCo (2.2): any MJCF or URDF robot behind the `Model` interface.
///
/// From a model file, an end-effector site (or body) and a task selection, `MujocoModel` gives
/// x, J, Jdot qdot, H and C exactly as the closed-form robots do:
///   - H = mj_fullM(qM) after mj_crb (the joint-space inertia, including any joint armature);
///   - C = qfrc_bias from mj_rne (Coriolis, centripetal and gravity; passive forces — joint
///     springs, damping, friction — are NOT in C: they belong to the plant, see mujoco_plant.hpp);
///   - J from mj_jacSite / mj_jacBody (rows selected by the task);
///   - Jdot qdot exactly: the end effector's acceleration at qddot = 0 and zero gravity, from
///     MuJoCo's cvel and cdof_dot (the recursion of mj_rnePostConstraint with qacc = 0 and the
///     world's acceleration zero, then the classical acceleration of the end-effector point,
///     a_p = a_o + alpha x (p - o) + omega x v_p, as mj_objectAcceleration does).
///
/// Requirements on the robot: joints are hinges or slides only (nq = nv = n; no free or ball
/// joints), q(i) is joint i's coordinate in the order of the file. Tendons, actuators,
/// equality constraints and contacts do not enter the model terms.
///
/// Task axes (`TaskAxis`), in the order given, position axes first:
///   x, y, z       world position of the end effector, m; J rows = mj_jac*'s jacp rows.
///   rx, ry, rz    orientation, all three together: x holds the rotation vector
///                 log(R R_ref^T) (world frame, angle in [0, pi]) of the end effector's
///                 rotation R relative to a reference R_ref (`MujocoModelOptions`; default: the
///                 end effector's rotation at the model's qpos0, so x = 0 there). J rows are the
///                 geometric Jacobian's angular rows, omega = J_w qdot (world frame), and the
///                 orientation error a law must use is the rotation vector of R_des R^T — see
///                 `MujocoModel::task_error` — not x_des - x. (J_w is d/dt of that error near
///                 zero error, which is what the laws need; it is not d(log R)/dq.)
///   theta         planar robots only: the end effector's angle about world z, continuous (not
///                 wrapped): theta(q) = theta(qpos0) + w . (q - qpos0), w the (constant) z row
///                 of the angular Jacobian, theta(qpos0) = atan2(R10, R00) at qpos0. The
///                 constructor checks that the chain is planar (the end effector turns about z
///                 only, at a rate independent of q). For the chapter's robots theta = q2 + q3
///                 exactly, as in `MobileArm`.
/// The chapter's robots: models/planar_arm.xml with `TaskSelection::planar()` (x, y) is
/// `PlanarArm`; models/mobile_arm.xml with `TaskSelection::planar_pose()` (x, y, theta) is
/// `MobileArm`.
///
/// Threads: a `const MujocoModel` may be shared; every `ModelData` from `make_data()` owns its
/// own mjData (in `ModelData::scratch`), so runs on different threads, each with its own data,
/// do not interact. The per-state calls never allocate and never throw; a `ModelData` made by
/// another model gets NaN outputs.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tmtj/model/model.hpp"

// MuJoCo's own types, declared so this header does not pull in MuJoCo's headers.
struct mjModel_;
struct mjData_;

namespace tmtj {

/// One task axis of a `MujocoModel` (see the file comment for each axis's meaning).
enum class TaskAxis : std::uint8_t { x, y, z, rx, ry, rz, theta };

/// "x", "y", "z", "rx", "ry", "rz", "theta" — the names in `Model::task_names()`.
std::string_view to_string(TaskAxis a) noexcept;
/// The axis named `name`, or nothing.
std::optional<TaskAxis> parse_task_axis(std::string_view name) noexcept;

/// Which rows of the end effector's motion form the task x. Rules, checked by `validate()`:
/// at least one axis; no axis twice; position axes (x, y, z, any subset, any order) first;
/// then nothing, or rx, ry, rz together in that order, or theta alone.
struct TaskSelection {
  std::vector<TaskAxis> axes;

  static TaskSelection position();     ///< x y z (3 rows)
  static TaskSelection orientation();  ///< rx ry rz (3 rows)
  static TaskSelection pose();         ///< x y z rx ry rz (6 rows)
  static TaskSelection planar();       ///< x y (the chapter's fixed-base arm)
  static TaskSelection planar_pose();  ///< x y theta (the chapter's mobile-base arm)

  /// A preset name — "position", "orientation", "pose", "planar", "planar_pose" — or a list of
  /// axis names separated by commas and/or spaces ("x, y, theta"). Throws
  /// std::invalid_argument naming the offending word or rule.
  static TaskSelection parse(std::string_view text);

  /// Throws std::invalid_argument when a rule above is broken.
  void validate() const;
  /// Number of leading position axes.
  Eigen::Index position_dim() const noexcept;
  /// Whether rx, ry, rz are selected.
  bool has_rotation() const noexcept;
  /// Whether theta is selected.
  bool has_theta() const noexcept;
};

/// Construction options of a `MujocoModel`.
struct MujocoModelOptions {
  /// `Model::name()`; empty: the <mujoco model="..."> name, or the file's stem without one.
  std::string name;
  /// m/s^2, world frame; overrides the file's <option gravity>. For the chapter's planar
  /// robots (plane x-y) the vertical variant is (0, -9.81, 0).
  std::optional<Eigen::Vector3d> gravity;
  /// R_ref of the rx, ry, rz axes (must be a rotation matrix); default: the end effector's
  /// rotation at qpos0.
  std::optional<Eigen::Matrix3d> orientation_reference;
};

/// The MuJoCo data block each `ModelData` of a `MujocoModel` carries in `scratch`.
struct MujocoScratch final : ModelScratch {
  MujocoScratch(const mjModel_* model, mjData_* data, Eigen::Index dofs);
  ~MujocoScratch() override;
  MujocoScratch(const MujocoScratch&) = delete;
  MujocoScratch& operator=(const MujocoScratch&) = delete;

  const mjModel_* owner;  ///< the mjModel this block was made for
  mjData_* data;          ///< owned; freed with mj_deleteData
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp, jacr;  ///< (3 x n) each
};

class MujocoModel final : public Model {
 public:
  /// Loads `file` (MJCF or URDF: mj_loadXML reads both) and selects the end effector: the site
  /// named `end_effector`, else the body of that name (its frame origin and orientation). The
  /// prefixes "site:" and "body:" force one kind. Throws std::invalid_argument (no such file,
  /// no such site/body, an unsupported joint, a bad task or option, a non-planar chain for
  /// theta) or std::runtime_error (MuJoCo's load error, with its text).
  MujocoModel(const std::filesystem::path& file, std::string_view end_effector,
              TaskSelection task, MujocoModelOptions options = {});
  ~MujocoModel() override;
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  std::string_view name() const noexcept override { return name_; }
  Eigen::Index dof() const noexcept override { return n_; }
  Eigen::Index task_dim() const noexcept override { return static_cast<Eigen::Index>(axes_.size()); }
  Eigen::Index position_dim() const noexcept override { return position_dim_; }
  std::vector<std::string> joint_names() const override { return joint_names_; }
  std::vector<std::string> task_names() const override;
  bool joint_is_prismatic(Eigen::Index i) const noexcept override;

  /// Sized fields plus a `MujocoScratch` (its own mjData).
  ModelData make_data() const override;

  void kinematics(const ConstVec& q, ModelData& data) const noexcept override;
  void jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  void dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// The three calls above in one pass: mj_kinematics and mj_comPos run once (three times
  /// in the separate calls), mj_comVel once (twice). The same bits (test_mujoco).
  void all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept override;
  /// V(q) = -sum_b m_b g . p_b over the bodies' centres of mass (MuJoCo's mj_energyPos without
  /// springs). This overload has no `ModelData`, so it uses one internal mjData behind a mutex:
  /// threads calling it serialize. Prefer the overload with `data` in parallel code.
  double potential_energy(const ConstVec& q) const noexcept override;
  /// V(q) computed in `data`'s own mjData; overwrites its kinematics.
  double potential_energy(const ConstVec& q, ModelData& data) const noexcept;

  /// The task error e for x_des and x (both m x 1, `e` sized m): positions and theta
  /// x_des - x; the rx, ry, rz block the rotation vector of R_des R^T, with
  /// R_des = exp(x_des) R_ref and R = exp(x) R_ref (so R_ref cancels): e = log(exp(x_des)
  /// exp(x)^T), angle in [0, pi]. noexcept, allocation-free.
  void task_error(const ConstVec& x_des, const ConstVec& x, Eigen::Ref<Eigen::VectorXd> e) const
      noexcept override;

  /// The end effector's world position and rotation matrix at the state of the last
  /// kinematics / jdot_qdot / dynamics / potential_energy call made with `data`.
  Eigen::Vector3d end_effector_position(const ModelData& data) const noexcept;
  Eigen::Matrix3d end_effector_rotation(const ModelData& data) const noexcept;

  /// The selected task, the end effector and the model file.
  const TaskSelection& task() const noexcept { return task_; }
  const std::string& end_effector_name() const noexcept { return ee_name_; }
  bool end_effector_is_site() const noexcept { return ee_is_site_; }
  const std::filesystem::path& file() const noexcept { return file_; }
  const Eigen::Matrix3d& orientation_reference() const noexcept { return r_ref_; }
  /// The world gravity the model uses (the file's, or the override), m/s^2.
  Eigen::Vector3d gravity() const noexcept;
  /// qpos0 of the file (the reference configuration), size n.
  const Eigen::VectorXd& reference_configuration() const noexcept { return qpos0_; }

  /// The compiled MuJoCo model (for the MuJoCo plant and for tests). Do not modify it.
  const mjModel_* mj_model() const noexcept { return m_; }

 private:
  /// The scratch of `data` if it was made by this model, else null.
  MujocoScratch* scratch_of(ModelData& data) const noexcept;
  const MujocoScratch* scratch_of(const ModelData& data) const noexcept;
  /// Writes q (and qdot) into the mjData and runs mj_kinematics + mj_comPos.
  void set_position(mjData_* d, const ConstVec& q) const noexcept;
  /// World position and rotation (row-major 3x3) of the end effector in d.
  const double* ee_pos(const mjData_* d) const noexcept;
  const double* ee_mat(const mjData_* d) const noexcept;
  static void fill_nan(ModelData& data) noexcept;
  /// Writes q and qdot into data's mjData and runs mj_kinematics, mj_comPos, mj_comVel; its
  /// scratch, or null (data's fields NaN) for foreign data or wrong sizes.
  MujocoScratch* set_state(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept;
  /// The steps of kinematics(), jdot_qdot() and dynamics() after the state is set: x and J
  /// (after set_position); Jdot qdot, and H and C (after set_state).
  void write_task(MujocoScratch& s, const ConstVec& q, ModelData& data) const noexcept;
  void write_bias_acceleration(mjData_* d, ModelData& data) const noexcept;
  void write_dynamics(mjData_* d, ModelData& data) const noexcept;

  mjModel_* m_ = nullptr;
  std::filesystem::path file_;
  std::string name_;
  std::string ee_name_;
  bool ee_is_site_ = true;
  int ee_id_ = -1;    // site or body id
  int ee_body_ = -1;  // the body carrying the end effector
  TaskSelection task_;
  std::vector<TaskAxis> axes_;
  Eigen::Index n_ = 0;
  Eigen::Index position_dim_ = 0;
  std::vector<std::string> joint_names_;
  std::vector<bool> prismatic_;
  Eigen::VectorXd qpos0_;
  Eigen::Matrix3d r_ref_ = Eigen::Matrix3d::Identity();
  double theta0_ = 0.0;      // theta at qpos0
  Eigen::RowVectorXd w_;     // (1 x n) theta's rate row
  mutable std::mutex energy_mutex_;
  mjData_* energy_data_ = nullptr;  // for potential_energy(q) without data
};

/// Rotations (SO(3)) used by the orientation axes; allocation-free.
namespace so3 {
/// The rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix. Accurate near 0
/// and near pi (where the sign of the axis is chosen with a non-negative largest component).
Eigen::Vector3d log(const Eigen::Matrix3d& R) noexcept;
/// The rotation matrix of a rotation vector (Rodrigues).
Eigen::Matrix3d exp(const Eigen::Vector3d& v) noexcept;
/// log(R_des R^T): the world-frame rotation that takes R to R_des.
Eigen::Vector3d error(const Eigen::Matrix3d& R_des, const Eigen::Matrix3d& R) noexcept;
}  // namespace so3

}  // namespace tmtj
