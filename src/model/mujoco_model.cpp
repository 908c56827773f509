/// \file mujoco_model.cpp
/// `MujocoModel`: x, J, Jdot qdot, H and C of an MJCF/URDF robot, computed by MuJoCo 2.2.

#include "tmtj/model/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace tmtj {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

/// mj_loadXML keeps global parser state (the "last XML"): one load at a time.
std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("MujocoModel: " + what);
}

std::string in_quotes(std::string_view s) {
  // Built by appending: g++ 12 at -O3 warns falsely (-Wrestrict) on "'" + std::string(s).
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

std::string axes_text(const std::vector<TaskAxis>& axes) {
  std::string s;
  for (TaskAxis a : axes) {
    if (!s.empty()) s += ' ';
    s += to_string(a);
  }
  return s;
}

bool is_position(TaskAxis a) noexcept {
  return a == TaskAxis::x || a == TaskAxis::y || a == TaskAxis::z;
}

int position_row(TaskAxis a) noexcept { return a == TaskAxis::x ? 0 : (a == TaskAxis::y ? 1 : 2); }

/// An mjData freed on scope exit (construction-time helpers).
struct DataGuard {
  mjData* d;
  ~DataGuard() { mj_deleteData(d); }
};

Eigen::Vector3d cross(const double* a, const double* b) noexcept {
  return Eigen::Vector3d(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Task axes and selections.

std::string_view to_string(TaskAxis a) noexcept {
  switch (a) {
    case TaskAxis::x: return "x";
    case TaskAxis::y: return "y";
    case TaskAxis::z: return "z";
    case TaskAxis::rx: return "rx";
    case TaskAxis::ry: return "ry";
    case TaskAxis::rz: return "rz";
    case TaskAxis::theta: return "theta";
  }
  return "unknown";
}

std::optional<TaskAxis> parse_task_axis(std::string_view name) noexcept {
  for (TaskAxis a : {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::rx, TaskAxis::ry,
                     TaskAxis::rz, TaskAxis::theta})
    if (to_string(a) == name) return a;
  return std::nullopt;
}

TaskSelection TaskSelection::position() { return {{TaskAxis::x, TaskAxis::y, TaskAxis::z}}; }
TaskSelection TaskSelection::orientation() {
  return {{TaskAxis::rx, TaskAxis::ry, TaskAxis::rz}};
}
TaskSelection TaskSelection::pose() {
  return {{TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::rx, TaskAxis::ry, TaskAxis::rz}};
}
TaskSelection TaskSelection::planar() { return {{TaskAxis::x, TaskAxis::y}}; }
TaskSelection TaskSelection::planar_pose() {
  return {{TaskAxis::x, TaskAxis::y, TaskAxis::theta}};
}

TaskSelection TaskSelection::parse(std::string_view text) {
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
  };
  const std::string_view word = trim(text);
  if (word == "position") return position();
  if (word == "orientation") return orientation();
  if (word == "pose") return pose();
  if (word == "planar") return planar();
  if (word == "planar_pose") return planar_pose();
  TaskSelection sel;
  std::size_t i = 0;
  while (i < word.size()) {
    while (i < word.size() && (word[i] == ',' || word[i] == ' ' || word[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < word.size() && word[j] != ',' && word[j] != ' ' && word[j] != '\t') ++j;
    if (j > i) {
      const std::string_view name = word.substr(i, j - i);
      const auto axis = parse_task_axis(name);
      if (!axis)
        throw std::invalid_argument(
            "TaskSelection: unknown task axis " + in_quotes(name) + " in " + in_quotes(text) +
            ": expected a preset (position, orientation, pose, planar, planar_pose) or axes "
            "from x, y, z, rx, ry, rz, theta");
      sel.axes.push_back(*axis);
    }
    i = j;
  }
  sel.validate();
  return sel;
}

void TaskSelection::validate() const {
  const auto bad = [&](const std::string& rule) {
    throw std::invalid_argument("TaskSelection [" + axes_text(axes) + "]: " + rule);
  };
  if (axes.empty()) bad("no task axes: select at least one");
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t j = i + 1; j < axes.size(); ++j)
      if (axes[i] == axes[j]) bad("axis " + std::string(to_string(axes[i])) + " appears twice");
  std::size_t k = 0;
  while (k < axes.size() && is_position(axes[k])) ++k;
  const std::size_t rest = axes.size() - k;
  if (rest == 0) return;
  if (rest == 1 && axes[k] == TaskAxis::theta) return;
  if (rest == 3 && axes[k] == TaskAxis::rx && axes[k + 1] == TaskAxis::ry &&
      axes[k + 2] == TaskAxis::rz)
    return;
  bad("after the position axes (x, y, z) come either nothing, or theta alone, or rx ry rz "
      "together in that order");
}

Eigen::Index TaskSelection::position_dim() const noexcept {
  Eigen::Index k = 0;
  for (TaskAxis a : axes)
    if (is_position(a)) ++k;
  return k;
}

bool TaskSelection::has_rotation() const noexcept {
  return std::find(axes.begin(), axes.end(), TaskAxis::rx) != axes.end();
}

bool TaskSelection::has_theta() const noexcept {
  return std::find(axes.begin(), axes.end(), TaskAxis::theta) != axes.end();
}

// ---------------------------------------------------------------------------------------------
// Scratch.

MujocoScratch::MujocoScratch(const mjModel_* model, mjData_* d, Eigen::Index dofs)
    : owner(model), data(d), jacp(3, dofs), jacr(3, dofs) {
  jacp.setZero();
  jacr.setZero();
}

MujocoScratch::~MujocoScratch() {
  if (data != nullptr) mj_deleteData(data);
}

// ---------------------------------------------------------------------------------------------
// Construction.

MujocoModel::MujocoModel(const std::filesystem::path& file, std::string_view end_effector,
                         TaskSelection task, MujocoModelOptions options)
    : file_(file), task_(std::move(task)) {
  task_.validate();
  axes_ = task_.axes;
  position_dim_ = task_.position_dim();

  std::error_code ec;
  if (!std::filesystem::is_regular_file(file_, ec))
    fail("model file " + in_quotes(file_.string()) + " does not exist or is not a regular file");

  {
    std::array<char, 1024> error{};
    std::lock_guard<std::mutex> lock(load_mutex());
    m_ = mj_loadXML(file_.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
    if (m_ == nullptr)
      throw std::runtime_error("MujocoModel: MuJoCo could not load " + in_quotes(file_.string()) +
                               ": " + std::string(error.data()));
  }
  // From here on the destructor will not run if we throw: free the model ourselves.
  try {
    if (options.gravity) {
      if (!options.gravity->allFinite()) fail("MujocoModelOptions.gravity must be finite");
      for (int i = 0; i < 3; ++i) m_->opt.gravity[i] = (*options.gravity)(i);
    }

    // Joints: hinges and slides only, one coordinate each, in file order.
    if (m_->nv < 1) fail(in_quotes(file_.string()) + " has no joints");
    if (m_->nq != m_->nv || m_->njnt != m_->nv)
      fail(in_quotes(file_.string()) + ": only hinge and slide joints are supported (nq = " +
           std::to_string(m_->nq) + ", nv = " + std::to_string(m_->nv) +
           ", joints = " + std::to_string(m_->njnt) + ")");
    n_ = m_->nv;
    for (int j = 0; j < m_->njnt; ++j) {
      const int type = m_->jnt_type[j];
      const char* jname = mj_id2name(m_, mjOBJ_JOINT, j);
      const std::string label = jname != nullptr && *jname != '\0' ? std::string(jname)
                                                                    : std::string("q").append(std::to_string(j + 1));
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE)
        fail(in_quotes(file_.string()) + ": joint " + in_quotes(label) +
             " is a free or ball joint; only hinge and slide joints are supported");
      if (m_->jnt_qposadr[j] != j || m_->jnt_dofadr[j] != j)
        fail(in_quotes(file_.string()) + ": unexpected coordinate layout at joint " + in_quotes(label));
      joint_names_.push_back(label);
      prismatic_.push_back(type == mjJNT_SLIDE);
    }
    qpos0_ = Eigen::Map<const Eigen::VectorXd>(m_->qpos0, n_);

    // The end effector: "site:NAME", "body:NAME", or NAME (a site first, then a body).
    std::string_view ee = end_effector;
    bool want_site = true;
    bool want_body = true;
    if (ee.starts_with("site:")) {
      ee.remove_prefix(5);
      want_body = false;
    } else if (ee.starts_with("body:")) {
      ee.remove_prefix(5);
      want_site = false;
    }
    ee_name_ = std::string(ee);
    if (ee_name_.empty()) fail("the end-effector name is empty");
    const int site = want_site ? mj_name2id(m_, mjOBJ_SITE, ee_name_.c_str()) : -1;
    const int body = want_body ? mj_name2id(m_, mjOBJ_BODY, ee_name_.c_str()) : -1;
    if (site >= 0) {
      ee_is_site_ = true;
      ee_id_ = site;
      ee_body_ = m_->site_bodyid[site];
    } else if (body >= 0) {
      ee_is_site_ = false;
      ee_id_ = body;
      ee_body_ = body;
    } else {
      std::string what = want_site && want_body ? "site or body" : (want_site ? "site" : "body");
      fail(in_quotes(file_.string()) + " has no " + what + " named " + in_quotes(ee_name_));
    }
    if (ee_body_ == 0) fail("the end effector " + in_quotes(ee_name_) + " is on the world body");

    // Name: the option, the file's model name (names[0]), or the file's stem.
    if (!options.name.empty()) {
      name_ = options.name;
    } else if (m_->names != nullptr && m_->names[0] != '\0') {
      name_ = m_->names;
    } else {
      name_ = file_.stem().string();
    }

    // The reference rotation and theta's planarity, from kinematics at a few configurations.
    DataGuard tmp{mj_makeData(m_)};
    if (tmp.d == nullptr) throw std::runtime_error("MujocoModel: mj_makeData failed");
    set_position(tmp.d, qpos0_);
    const RowMajor3 r0 = Eigen::Map<const RowMajor3>(ee_mat(tmp.d));
    if (options.orientation_reference) {
      const Eigen::Matrix3d& r = *options.orientation_reference;
      const double orth = (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (!r.allFinite() || orth > 1e-9 || r.determinant() < 0.0)
        fail("MujocoModelOptions.orientation_reference must be a rotation matrix (orthonormal, "
             "det = +1)");
      r_ref_ = r;
    } else {
      r_ref_ = r0;
    }

    if (task_.has_theta()) {
      theta0_ = std::atan2(r0(1, 0), r0(0, 0));
      Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jr(3, n_);
      w_.resize(n_);
      Eigen::VectorXd q = qpos0_;
      for (int trial = 0; trial < 4; ++trial) {
        if (trial > 0)
          for (Eigen::Index i = 0; i < n_; ++i)
            q(i) = qpos0_(i) + 0.37 * trial * (1.0 + 0.61 * static_cast<double>(i)) *
                                   (i % 2 == 0 ? 1.0 : -1.0);
        set_position(tmp.d, q);
        if (ee_is_site_)
          mj_jacSite(m_, tmp.d, nullptr, jr.data(), ee_id_);
        else
          mj_jacBody(m_, tmp.d, nullptr, jr.data(), ee_id_);
        if (trial == 0) w_ = jr.row(2);
        const double off_plane = jr.topRows<2>().cwiseAbs().maxCoeff();
        const double rate_change = (jr.row(2) - w_).cwiseAbs().maxCoeff();
        if (off_plane > 1e-9 || rate_change > 1e-9)
          fail("task axis theta needs a planar chain (the end effector turning about world z "
               "only, at a rate independent of q); " +
               in_quotes(ee_name_) + " in " + in_quotes(file_.string()) +
               " does not: use rx ry rz for 3-D orientation");
      }
    }

    energy_data_ = mj_makeData(m_);
    if (energy_data_ == nullptr) throw std::runtime_error("MujocoModel: mj_makeData failed");
  } catch (...) {
    mj_deleteModel(m_);
    m_ = nullptr;
    throw;
  }
}

MujocoModel::~MujocoModel() {
  if (energy_data_ != nullptr) mj_deleteData(energy_data_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

std::vector<std::string> MujocoModel::task_names() const {
  std::vector<std::string> names;
  for (TaskAxis a : axes_) names.emplace_back(to_string(a));
  return names;
}

bool MujocoModel::joint_is_prismatic(Eigen::Index i) const noexcept {
  return i >= 0 && i < n_ && prismatic_[static_cast<std::size_t>(i)];
}

Eigen::Vector3d MujocoModel::gravity() const noexcept {
  if ((m_->opt.disableflags & mjDSBL_GRAVITY) != 0) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(m_->opt.gravity[0], m_->opt.gravity[1], m_->opt.gravity[2]);
}

ModelData MujocoModel::make_data() const {
  ModelData data = Model::make_data();
  mjData* d = mj_makeData(m_);
  if (d == nullptr) throw std::runtime_error("MujocoModel: mj_makeData failed");
  data.scratch = std::make_unique<MujocoScratch>(m_, d, n_);
  return data;
}

// ---------------------------------------------------------------------------------------------
// Per-state calls: no allocation, no exceptions.

MujocoScratch* MujocoModel::scratch_of(ModelData& data) const noexcept {
  auto* s = dynamic_cast<MujocoScratch*>(data.scratch.get());
  return s != nullptr && s->owner == m_ && s->data != nullptr ? s : nullptr;
}

const MujocoScratch* MujocoModel::scratch_of(const ModelData& data) const noexcept {
  const auto* s = dynamic_cast<const MujocoScratch*>(data.scratch.get());
  return s != nullptr && s->owner == m_ && s->data != nullptr ? s : nullptr;
}

void MujocoModel::fill_nan(ModelData& data) noexcept {
  data.x.setConstant(kNaN);
  data.J.setConstant(kNaN);
  data.jdot_qdot.setConstant(kNaN);
  data.H.setConstant(kNaN);
  data.C.setConstant(kNaN);
}

void MujocoModel::set_position(mjData* d, const ConstVec& q) const noexcept {
  for (Eigen::Index i = 0; i < n_; ++i) d->qpos[i] = q(i);
  mj_kinematics(m_, d);
  mj_comPos(m_, d);
}

const double* MujocoModel::ee_pos(const mjData* d) const noexcept {
  return ee_is_site_ ? d->site_xpos + 3 * ee_id_ : d->xpos + 3 * ee_id_;
}

const double* MujocoModel::ee_mat(const mjData* d) const noexcept {
  return ee_is_site_ ? d->site_xmat + 9 * ee_id_ : d->xmat + 9 * ee_id_;
}

void MujocoModel::kinematics(const ConstVec& q, ModelData& data) const noexcept {
  MujocoScratch* s = scratch_of(data);
  if (s == nullptr || q.size() != n_) {
    fill_nan(data);
    return;
  }
  set_position(s->data, q);
  write_task(*s, q, data);
}

void MujocoModel::write_task(MujocoScratch& s, const ConstVec& q, ModelData& data) const noexcept {
  const mjData* d = s.data;
  if (ee_is_site_)
    mj_jacSite(m_, d, s.jacp.data(), s.jacr.data(), ee_id_);
  else
    mj_jacBody(m_, d, s.jacp.data(), s.jacr.data(), ee_id_);
  const double* p = ee_pos(d);
  const Eigen::Index m = task_dim();
  for (Eigen::Index r = 0; r < m; ++r) {
    const TaskAxis a = axes_[static_cast<std::size_t>(r)];
    if (is_position(a)) {
      const int k = position_row(a);
      data.x(r) = p[k];
      data.J.row(r) = s.jacp.row(k);
    } else if (a == TaskAxis::theta) {
      double theta = theta0_;
      for (Eigen::Index i = 0; i < n_; ++i) theta += w_(i) * (q(i) - qpos0_(i));
      data.x(r) = theta;
      data.J.row(r) = s.jacr.row(2);
    } else if (a == TaskAxis::rx) {
      // rx ry rz come together (validated): log(R R_ref^T), the angular rows of J.
      const Eigen::Map<const RowMajor3> R(ee_mat(d));
      const Eigen::Matrix3d rel = R * r_ref_.transpose();
      data.x.segment<3>(r) = so3::log(rel);
      data.J.middleRows<3>(r) = s.jacr;
      r += 2;
    }
  }
}

MujocoScratch* MujocoModel::set_state(const ConstVec& q, const ConstVec& qdot,
                                      ModelData& data) const noexcept {
  MujocoScratch* s = scratch_of(data);
  if (s == nullptr || q.size() != n_ || qdot.size() != n_) {
    fill_nan(data);
    return nullptr;
  }
  mjData* d = s->data;
  for (Eigen::Index i = 0; i < n_; ++i) d->qvel[i] = qdot(i);
  set_position(d, q);
  mj_comVel(m_, d);  // cvel, cdof_dot
  return s;
}

void MujocoModel::jdot_qdot(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  if (MujocoScratch* s = set_state(q, qdot, data)) write_bias_acceleration(s->data, data);
}

void MujocoModel::write_bias_acceleration(mjData* d, ModelData& data) const noexcept {
  // Bias accelerations: cacc[b] = cacc[parent] + sum over b's dofs of cdof_dot qvel (qacc = 0,
  // the world at rest without gravity). Com-based spatial vectors [rot; tran], as MuJoCo's.
  double* cacc = d->cacc;
  for (int k = 0; k < 6; ++k) cacc[k] = 0.0;
  for (int b = 1; b < m_->nbody; ++b) {
    const double* parent = cacc + 6 * m_->body_parentid[b];
    double* acc = cacc + 6 * b;
    for (int k = 0; k < 6; ++k) acc[k] = parent[k];
    const int adr = m_->body_dofadr[b];
    for (int j = 0; j < m_->body_dofnum[b]; ++j)
      for (int k = 0; k < 6; ++k) acc[k] += d->cdof_dot[6 * (adr + j) + k] * d->qvel[adr + j];
  }

  // The end-effector point p: v_p = v_o + w x (p - o), a_p = a_o + alpha x (p - o) + w x v_p,
  // with o the subtree centre of mass the spatial vectors are taken at.
  const int b = ee_body_;
  const double* o = d->subtree_com + 3 * m_->body_rootid[b];
  const double* p = ee_pos(d);
  const double rvec[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  const double* vel = d->cvel + 6 * b;
  const double* acc = cacc + 6 * b;
  const Eigen::Vector3d w_x_r = cross(vel, rvec);
  const double v_p[3] = {vel[3] + w_x_r(0), vel[4] + w_x_r(1), vel[5] + w_x_r(2)};
  const Eigen::Vector3d alpha_x_r = cross(acc, rvec);
  const Eigen::Vector3d w_x_vp = cross(vel, v_p);
  const Eigen::Vector3d a_p(acc[3] + alpha_x_r(0) + w_x_vp(0), acc[4] + alpha_x_r(1) + w_x_vp(1),
                            acc[5] + alpha_x_r(2) + w_x_vp(2));

  const Eigen::Index m = task_dim();
  for (Eigen::Index r = 0; r < m; ++r) {
    const TaskAxis a = axes_[static_cast<std::size_t>(r)];
    if (is_position(a)) {
      data.jdot_qdot(r) = a_p(position_row(a));
    } else if (a == TaskAxis::theta) {
      data.jdot_qdot(r) = acc[2];
    } else if (a == TaskAxis::rx) {
      data.jdot_qdot(r) = acc[0];
      data.jdot_qdot(r + 1) = acc[1];
      data.jdot_qdot(r + 2) = acc[2];
      r += 2;
    }
  }
}

void MujocoModel::dynamics(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  if (MujocoScratch* s = set_state(q, qdot, data)) write_dynamics(s->data, data);
}

void MujocoModel::write_dynamics(mjData* d, ModelData& data) const noexcept {
  mj_crb(m_, d);  // qM (with any armature)
  // mj_fullM writes row-major n x n; H is symmetric and MuJoCo fills both triangles from the
  // same numbers, so the column-major storage holds the same matrix.
  mj_fullM(m_, data.H.data(), d->qM);
  mj_rne(m_, d, 0, d->qfrc_bias);  // C(q, qdot): Coriolis, centripetal, gravity
  for (Eigen::Index i = 0; i < n_; ++i) data.C(i) = d->qfrc_bias[i];
}

void MujocoModel::all_terms(const ConstVec& q, const ConstVec& qdot, ModelData& data) const noexcept {
  // One pass where the separate calls make three: mj_kinematics, mj_comPos and mj_comVel
  // once. Each write_* reads only what these leave in d (mj_rne keeps its accelerations on
  // MuJoCo's stack, so write_bias_acceleration's cacc is not among its inputs; mj_jac* read
  // no velocities).
  MujocoScratch* s = set_state(q, qdot, data);
  if (s == nullptr) return;
  write_task(*s, q, data);
  write_bias_acceleration(s->data, data);
  write_dynamics(s->data, data);
}

double MujocoModel::potential_energy(const ConstVec& q, ModelData& data) const noexcept {
  MujocoScratch* s = scratch_of(data);
  if (s == nullptr || q.size() != n_) return kNaN;
  mjData* d = s->data;
  set_position(d, q);
  const Eigen::Vector3d g = gravity();
  double v = 0.0;
  for (int b = 1; b < m_->nbody; ++b)
    v -= m_->body_mass[b] *
         (g(0) * d->xipos[3 * b] + g(1) * d->xipos[3 * b + 1] + g(2) * d->xipos[3 * b + 2]);
  return v;
}

double MujocoModel::potential_energy(const ConstVec& q) const noexcept {
  if (q.size() != n_) return kNaN;
  std::lock_guard<std::mutex> lock(energy_mutex_);
  mjData* d = energy_data_;
  set_position(d, q);
  const Eigen::Vector3d g = gravity();
  double v = 0.0;
  for (int b = 1; b < m_->nbody; ++b)
    v -= m_->body_mass[b] *
         (g(0) * d->xipos[3 * b] + g(1) * d->xipos[3 * b + 1] + g(2) * d->xipos[3 * b + 2]);
  return v;
}

void MujocoModel::task_error(const ConstVec& x_des, const ConstVec& x,
                             Eigen::Ref<Eigen::VectorXd> e) const noexcept {
  const Eigen::Index m = task_dim();
  if (x_des.size() != m || x.size() != m || e.size() != m) {
    e.setConstant(kNaN);
    return;
  }
  for (Eigen::Index r = 0; r < m; ++r) {
    if (axes_[static_cast<std::size_t>(r)] == TaskAxis::rx) {
      const Eigen::Vector3d vd = x_des.segment<3>(r);
      const Eigen::Vector3d v = x.segment<3>(r);
      e.segment<3>(r) = so3::error(so3::exp(vd), so3::exp(v));
      r += 2;
    } else {
      e(r) = x_des(r) - x(r);
    }
  }
}

Eigen::Vector3d MujocoModel::end_effector_position(const ModelData& data) const noexcept {
  const MujocoScratch* s = scratch_of(data);
  if (s == nullptr) return Eigen::Vector3d::Constant(kNaN);
  return Eigen::Map<const Eigen::Vector3d>(ee_pos(s->data));
}

Eigen::Matrix3d MujocoModel::end_effector_rotation(const ModelData& data) const noexcept {
  const MujocoScratch* s = scratch_of(data);
  if (s == nullptr) return Eigen::Matrix3d::Constant(kNaN);
  return Eigen::Map<const RowMajor3>(ee_mat(s->data));
}

// ---------------------------------------------------------------------------------------------
// SO(3).

namespace so3 {

Eigen::Vector3d log(const Eigen::Matrix3d& R) noexcept {
  // sin(angle) * axis from the skew part, cos(angle) from the trace.
  const Eigen::Vector3d s(0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)),
                          0.5 * (R(1, 0) - R(0, 1)));
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double sn = s.norm();
  const double angle = std::atan2(sn, c);
  if (sn < 1e-300) {
    if (c > 0.0) return Eigen::Vector3d::Zero();  // identity
  } else if (c > -0.5) {
    // angle < 2 pi / 3: the skew part is well conditioned. angle / sin(angle) -> 1 at 0.
    return s * (angle / sn);
  }
  // Near pi: the symmetric part (R + R^T) / 2 - c I = (1 - c) a a^T gives the axis a; the
  // skew part gives its sign (at exactly pi either sign is right: the largest component is
  // kept positive).
  const Eigen::Matrix3d B = 0.5 * (R + R.transpose()) - c * Eigen::Matrix3d::Identity();
  Eigen::Index k = 0;
  B.diagonal().maxCoeff(&k);
  const double one_minus_c = 1.0 - c;
  Eigen::Vector3d a = B.col(k) / std::sqrt(std::max(B(k, k), 0.0) * one_minus_c);
  if (!a.allFinite()) return Eigen::Vector3d::Zero();
  a.normalize();
  if (a.dot(s) < 0.0) a = -a;
  return a * angle;
}

Eigen::Matrix3d exp(const Eigen::Vector3d& v) noexcept {
  const double angle = v.norm();
  Eigen::Matrix3d K;
  K << 0.0, -v(2), v(1),
       v(2), 0.0, -v(0),
       -v(1), v(0), 0.0;
  double a = 1.0;
  double b = 0.5;
  if (angle > 1e-6) {
    a = std::sin(angle) / angle;
    b = (1.0 - std::cos(angle)) / (angle * angle);
  } else {
    const double t2 = angle * angle;
    a = 1.0 - t2 / 6.0;
    b = 0.5 - t2 / 24.0;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * (K * K);
}

Eigen::Vector3d error(const Eigen::Matrix3d& R_des, const Eigen::Matrix3d& R) noexcept {
  return log(R_des * R.transpose());
}

}  // namespace so3

}  // namespace tmtj
