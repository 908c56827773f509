/// \file test_mujoco.cpp
/// The MuJoCo backend: `MujocoModel` (MJCF/URDF robots behind the `Model` interface) and
/// `MujocoPlant` (MuJoCo's own RK4 as the plant).
///
/// Cross-validation:
///  - models/planar_arm.xml and models/mobile_arm.xml against the closed-form `PlanarArm` and
///    `MobileArm`: x, J, Jdot qdot, H, C and V equal to 1e-10 at seeded random states, with and
///    without gravity (the vertical-plane variant and a tilted in-plane gravity);
///  - models/panda.xml (7 DoF, pose task): J against central differences of the pose,
///    Jdot qdot against central differences of J qdot along qdot, H symmetric positive
///    definite, C(q, 0) = dV/dq, the energies against MuJoCo's mj_energyPos / mj_energyVel, and
///    energy conserved by the MuJoCo plant (RK4, 1 ms, 3 s) with zero torque;
///  - the MuJoCo plant against our RK4 of the closed-form models over 2 s, open loop (zero and
///    fixed torques), same dt: states and the energy integral agree to 1e-9.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/mujoco_model.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/mujoco_plant.hpp"
#include "tmtj/sim/rk4.hpp"

#ifndef TMTJ_SOURCE_DIR
#error "TMTJ_SOURCE_DIR must name the source tree (for models/)"
#endif

namespace tmtj {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = std::numbers::pi;

std::filesystem::path model_file(const std::string& name) {
  return std::filesystem::path(TMTJ_SOURCE_DIR) / "models" / name;
}

template <class Derived>
double max_abs(const Eigen::MatrixBase<Derived>& a) {
  return a.size() == 0 ? 0.0 : a.cwiseAbs().maxCoeff();
}

/// A scratch directory for model files written by a test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("tmtj_mujoco_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

struct State {
  VectorXd q, qdot;
};

/// Revolute joints in [-pi, pi], prismatic in [-2, 2] m, rates in [-3, 3].
State random_state(const Model& model, std::mt19937& rng, double rate = 3.0) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> base(-2.0, 2.0);
  std::uniform_real_distribution<double> r(-rate, rate);
  State s{VectorXd(model.dof()), VectorXd(model.dof())};
  for (Eigen::Index i = 0; i < model.dof(); ++i) {
    s.q(i) = model.joint_is_prismatic(i) ? base(rng) : angle(rng);
    s.qdot(i) = r(rng);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Task selections.

TEST(TaskSelection, PresetsAndLists) {
  EXPECT_EQ(TaskSelection::parse("planar").axes, TaskSelection::planar().axes);
  EXPECT_EQ(TaskSelection::parse(" pose ").axes, TaskSelection::pose().axes);
  EXPECT_EQ(TaskSelection::parse("x, y, theta").axes, TaskSelection::planar_pose().axes);
  EXPECT_EQ(TaskSelection::parse("x y z rx ry rz").axes, TaskSelection::pose().axes);
  EXPECT_EQ(TaskSelection::parse("z,x").axes, (std::vector<TaskAxis>{TaskAxis::z, TaskAxis::x}));
  EXPECT_EQ(TaskSelection::parse("orientation").position_dim(), 0);
  EXPECT_EQ(TaskSelection::pose().position_dim(), 3);
  EXPECT_TRUE(TaskSelection::pose().has_rotation());
  EXPECT_TRUE(TaskSelection::planar_pose().has_theta());
  EXPECT_FALSE(TaskSelection::planar().has_theta());
}

TEST(TaskSelection, RejectsBadSelectionsWithTheRule) {
  const auto message = [](const std::string& text) {
    try {
      TaskSelection::parse(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("x, w").find("unknown task axis 'w'"), std::string::npos) << message("x, w");
  EXPECT_NE(message("x x").find("appears twice"), std::string::npos);
  EXPECT_NE(message("").find("no task axes"), std::string::npos);
  EXPECT_NE(message("theta x").find("after the position axes"), std::string::npos);
  EXPECT_NE(message("x rx").find("rx ry rz"), std::string::npos);
  EXPECT_NE(message("x rz ry rx").find("rx ry rz"), std::string::npos);
  EXPECT_NE(message("rx ry rz theta").find("after the position axes"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Construction.

std::string construction_error(const std::filesystem::path& file, const std::string& ee,
                               TaskSelection task = TaskSelection::planar()) {
  try {
    MujocoModel m(file, ee, std::move(task));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

TEST(MujocoModel, MissingFileIsInvalidArgument) {
  const auto file = model_file("no_such_robot.xml");
  EXPECT_THROW(MujocoModel(file, "ee", TaskSelection::planar()), std::invalid_argument);
  const std::string msg = construction_error(file, "ee");
  EXPECT_NE(msg.find("no_such_robot.xml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST(MujocoModel, LoadErrorCarriesMujocosText) {
  TempDir dir;
  const auto bad = dir.write("bad.xml", "<mujoco><worldbody><body><joint type=\"hinge\" "
                                        "axis=\"0 0 1\"/><inertial mass=\"-1\" pos=\"0 0 0\" "
                                        "diaginertia=\"1 1 1\"/></body></worldbody></mujoco>");
  EXPECT_THROW(MujocoModel(bad, "ee", TaskSelection::planar()), std::runtime_error);
  const std::string msg = construction_error(bad, "ee");
  EXPECT_NE(msg.find("MuJoCo could not load"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad.xml"), std::string::npos) << msg;
  const auto broken = dir.write("broken.xml", "<mujoco><worldbody>");
  EXPECT_NE(construction_error(broken, "ee").find("XML"), std::string::npos)
      << construction_error(broken, "ee");
}

TEST(MujocoModel, MissingEndEffectorNamesIt) {
  const std::string msg = construction_error(model_file("planar_arm.xml"), "gripper");
  EXPECT_NE(msg.find("no site or body named 'gripper'"), std::string::npos) << msg;
  EXPECT_NE(construction_error(model_file("planar_arm.xml"), "site:link2").find("no site named"),
            std::string::npos);
  EXPECT_NE(construction_error(model_file("planar_arm.xml"), "body:ee").find("no body named"),
            std::string::npos);
  EXPECT_NE(construction_error(model_file("planar_arm.xml"), "").find("empty"), std::string::npos);
}

TEST(MujocoModel, RejectsFreeJointsAndNonPlanarTheta) {
  TempDir dir;
  const auto free = dir.write("free.xml", R"(<mujoco><worldbody><body name="b"><freejoint/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/><site name="ee"/></body>
      </worldbody></mujoco>)");
  const std::string msg = construction_error(free, "ee", TaskSelection::position());
  EXPECT_NE(msg.find("only hinge and slide joints"), std::string::npos) << msg;
  const std::string panda =
      construction_error(model_file("panda.xml"), "flange", TaskSelection::planar_pose());
  EXPECT_NE(panda.find("theta needs a planar chain"), std::string::npos) << panda;
  MujocoModelOptions bad_ref;
  bad_ref.orientation_reference = Eigen::Matrix3d::Constant(0.5);
  EXPECT_THROW(MujocoModel(model_file("panda.xml"), "flange", TaskSelection::pose(), bad_ref),
               std::invalid_argument);
}

TEST(MujocoModel, DescribesTheChaptersRobots) {
  const MujocoModel arm(model_file("planar_arm.xml"), "ee", TaskSelection::planar());
  EXPECT_EQ(arm.name(), "planar_arm");
  EXPECT_EQ(arm.dof(), 2);
  EXPECT_EQ(arm.task_dim(), 2);
  EXPECT_EQ(arm.position_dim(), 2);
  EXPECT_EQ(arm.joint_names(), (std::vector<std::string>{"q1", "q2"}));
  EXPECT_EQ(arm.task_names(), (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(arm.joint_is_prismatic(0));
  EXPECT_TRUE(arm.end_effector_is_site());
  EXPECT_EQ(max_abs(arm.gravity()), 0.0);

  MujocoModelOptions opt;
  opt.name = "mobile_mj";
  opt.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  const MujocoModel mobile(model_file("mobile_arm.xml"), "ee", TaskSelection::planar_pose(), opt);
  EXPECT_EQ(mobile.name(), "mobile_mj");
  EXPECT_EQ(mobile.dof(), 3);
  EXPECT_EQ(mobile.task_dim(), 3);
  EXPECT_EQ(mobile.position_dim(), 2);
  EXPECT_EQ(mobile.task_names(), (std::vector<std::string>{"x", "y", "theta"}));
  EXPECT_TRUE(mobile.joint_is_prismatic(0));
  EXPECT_FALSE(mobile.joint_is_prismatic(1));
  EXPECT_FALSE(mobile.joint_is_prismatic(7));
  EXPECT_EQ(mobile.gravity(), Eigen::Vector3d(0.0, -9.81, 0.0));

  const MujocoModel panda(model_file("panda.xml"), "flange", TaskSelection::pose());
  EXPECT_EQ(panda.dof(), 7);
  EXPECT_EQ(panda.task_dim(), 6);
  EXPECT_EQ(panda.position_dim(), 3);
  EXPECT_EQ(panda.joint_names().front(), "joint1");
  EXPECT_EQ(panda.gravity(), Eigen::Vector3d(0.0, 0.0, -9.81));
}

// ---------------------------------------------------------------------------------------------
// The MJCF chapter robots against the closed form.

struct ChapterCase {
  std::string name;
  bool mobile = false;
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
};
void PrintTo(const ChapterCase& c, std::ostream* os) { *os << c.name; }

class ChapterRobots : public ::testing::TestWithParam<ChapterCase> {
 protected:
  void SetUp() override {
    const ChapterCase& c = GetParam();
    MujocoModelOptions opt;
    opt.gravity = Eigen::Vector3d(c.gravity.x(), c.gravity.y(), 0.0);
    if (c.mobile) {
      MobileArmParams p;
      p.gravity = c.gravity;
      closed_ = std::make_unique<MobileArm>(p);
      mj_ = std::make_unique<MujocoModel>(model_file("mobile_arm.xml"), "ee",
                                          TaskSelection::planar_pose(), opt);
    } else {
      PlanarArmParams p;
      p.gravity = c.gravity;
      closed_ = std::make_unique<PlanarArm>(p);
      mj_ = std::make_unique<MujocoModel>(model_file("planar_arm.xml"), "ee",
                                          TaskSelection::planar(), opt);
    }
    rng_.seed(c.mobile ? 2024u : 4202u);
  }
  std::unique_ptr<Model> closed_;
  std::unique_ptr<MujocoModel> mj_;
  std::mt19937 rng_;
};

TEST_P(ChapterRobots, SameShape) {
  EXPECT_EQ(mj_->dof(), closed_->dof());
  EXPECT_EQ(mj_->task_dim(), closed_->task_dim());
  EXPECT_EQ(mj_->position_dim(), closed_->position_dim());
  EXPECT_EQ(mj_->joint_names(), closed_->joint_names());
  EXPECT_EQ(mj_->task_names(), closed_->task_names());
  for (Eigen::Index i = 0; i < closed_->dof(); ++i)
    EXPECT_EQ(mj_->joint_is_prismatic(i), closed_->joint_is_prismatic(i));
}

TEST_P(ChapterRobots, AllTermsEqualTheClosedFormTo1e10) {
  ModelData a = closed_->make_data();
  ModelData b = mj_->make_data();
  constexpr double kTol = 1e-10;
  for (int trial = 0; trial < 300; ++trial) {
    const State s = random_state(*closed_, rng_);
    closed_->kinematics(s.q, a);
    mj_->kinematics(s.q, b);
    closed_->jdot_qdot(s.q, s.qdot, a);
    mj_->jdot_qdot(s.q, s.qdot, b);
    closed_->dynamics(s.q, s.qdot, a);
    mj_->dynamics(s.q, s.qdot, b);
    SCOPED_TRACE("q = " + ::testing::PrintToString(s.q.transpose()) +
                 ", qdot = " + ::testing::PrintToString(s.qdot.transpose()));
    EXPECT_LE(max_abs(a.x - b.x), kTol) << a.x.transpose() << " vs " << b.x.transpose();
    EXPECT_LE(max_abs(a.J - b.J), kTol) << a.J << "\nvs\n" << b.J;
    EXPECT_LE(max_abs(a.jdot_qdot - b.jdot_qdot), kTol)
        << a.jdot_qdot.transpose() << " vs " << b.jdot_qdot.transpose();
    EXPECT_LE(max_abs(a.H - b.H), kTol) << a.H << "\nvs\n" << b.H;
    EXPECT_LE(max_abs(a.C - b.C), kTol) << a.C.transpose() << " vs " << b.C.transpose();
    EXPECT_NEAR(closed_->potential_energy(s.q), mj_->potential_energy(s.q), kTol);
    EXPECT_NEAR(closed_->potential_energy(s.q), mj_->potential_energy(s.q, b), kTol);
  }
}

// all_terms() shares one pass over MuJoCo's tree: the bits of the three separate calls.
void expect_all_terms_bits(const MujocoModel& model, std::mt19937& rng) {
  ModelData all = model.make_data();
  ModelData each = model.make_data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model, rng);
    all.x.setConstant(nan);
    all.J.setConstant(nan);
    all.jdot_qdot.setConstant(nan);
    all.H.setConstant(nan);
    all.C.setConstant(nan);
    model.all_terms(s.q, s.qdot, all);
    model.kinematics(s.q, each);
    model.jdot_qdot(s.q, s.qdot, each);
    model.dynamics(s.q, s.qdot, each);
    ASSERT_EQ(all.x, each.x) << "q = " << s.q.transpose();
    ASSERT_EQ(all.J, each.J) << "q = " << s.q.transpose();
    ASSERT_EQ(all.jdot_qdot, each.jdot_qdot) << "q = " << s.q.transpose();
    ASSERT_EQ(all.H, each.H) << "q = " << s.q.transpose();
    ASSERT_EQ(all.C, each.C) << "q = " << s.q.transpose();
  }
}

TEST_P(ChapterRobots, AllTermsHasTheBitsOfTheSeparateCalls) { expect_all_terms_bits(*mj_, rng_); }

INSTANTIATE_TEST_SUITE_P(
    Cases, ChapterRobots,
    ::testing::Values(ChapterCase{"planar_horizontal", false, {0.0, 0.0}},
                      ChapterCase{"planar_vertical", false, {0.0, -9.81}},
                      ChapterCase{"planar_tilted", false, {2.5, -9.81}},
                      ChapterCase{"mobile_horizontal", true, {0.0, 0.0}},
                      ChapterCase{"mobile_vertical", true, {0.0, -9.81}},
                      ChapterCase{"mobile_tilted", true, {2.5, -9.81}}),
    [](const ::testing::TestParamInfo<ChapterCase>& param_info) { return param_info.param.name; });

TEST(MujocoModel, MobileThetaIsTheJointSumBeyondPi) {
  // theta is continuous (q2 + q3), not an angle wrapped to (-pi, pi].
  const MobileArm closed;
  const MujocoModel mj(model_file("mobile_arm.xml"), "ee", TaskSelection::planar_pose());
  ModelData a = closed.make_data();
  ModelData b = mj.make_data();
  for (double q3 : {3.0, 3.2, 6.0, 9.5, -7.0}) {
    const VectorXd q = (VectorXd(3) << 0.4, 1.1, q3).finished();
    closed.kinematics(q, a);
    mj.kinematics(q, b);
    EXPECT_EQ(b.x(2), 1.1 + q3);
    EXPECT_LE(max_abs(a.x - b.x), 1e-10);
    EXPECT_LE(max_abs(a.J - b.J), 1e-10);
  }
}

TEST(MujocoModel, BodyEndEffectorUsesTheBodyFrame) {
  // link2's frame origin is the elbow: (cos q1, sin q1).
  const MujocoModel elbow(model_file("planar_arm.xml"), "body:link2", TaskSelection::planar());
  EXPECT_FALSE(elbow.end_effector_is_site());
  ModelData d = elbow.make_data();
  const VectorXd q = (VectorXd(2) << 0.7, -1.2).finished();
  elbow.kinematics(q, d);
  EXPECT_NEAR(d.x(0), std::cos(0.7), 1e-14);
  EXPECT_NEAR(d.x(1), std::sin(0.7), 1e-14);
  EXPECT_NEAR(d.J(0, 0), -std::sin(0.7), 1e-14);
  EXPECT_NEAR(d.J(0, 1), 0.0, 1e-14);
  const VectorXd qdot = (VectorXd(2) << 1.3, 2.0).finished();
  elbow.jdot_qdot(q, qdot, d);
  EXPECT_NEAR(d.jdot_qdot(0), -1.3 * 1.3 * std::cos(0.7), 1e-12);
  EXPECT_NEAR(d.jdot_qdot(1), -1.3 * 1.3 * std::sin(0.7), 1e-12);
}

TEST(MujocoModel, LoadsUrdf) {
  // The chapter's arm as URDF (no sites in URDF: the end effector is the body link2).
  // Gravity (MuJoCo's URDF default, -9.81 along z) is normal to the plane of motion, so it
  // does not enter C; the dynamics are the horizontal closed form's.
  TempDir dir;
  const auto urdf = dir.write("arm.urdf", R"(<robot name="urdf_arm">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0"/><mass value="4"/>
      <inertia ixx="0.001" iyy="0.333" izz="0.333" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.5 0 0"/><mass value="3"/>
      <inertia ixx="0.001" iyy="0.3" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="q1" type="continuous"><parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="q2" type="continuous"><parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>)");
  const MujocoModel m(urdf, "link2", TaskSelection::planar());
  EXPECT_EQ(m.name(), "urdf_arm");
  EXPECT_EQ(m.joint_names(), (std::vector<std::string>{"q1", "q2"}));
  const PlanarArm closed;
  ModelData a = closed.make_data();
  ModelData b = m.make_data();
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    const State s = random_state(closed, rng);
    closed.dynamics(s.q, s.qdot, a);
    m.dynamics(s.q, s.qdot, b);
    EXPECT_LE(max_abs(a.H - b.H), 1e-10);
    EXPECT_LE(max_abs(a.C - b.C), 1e-10);
    m.kinematics(s.q, b);
    EXPECT_NEAR(b.x(0), std::cos(s.q(0)), 1e-12);
  }
}

TEST(MujocoModel, ForeignDataGivesNaNNotACrash) {
  const MujocoModel arm(model_file("planar_arm.xml"), "ee", TaskSelection::planar());
  const MujocoModel other(model_file("planar_arm.xml"), "ee", TaskSelection::planar());
  const PlanarArm closed;
  ModelData from_closed = closed.make_data();
  ModelData from_other = other.make_data();
  const VectorXd q = VectorXd::Zero(2);
  arm.kinematics(q, from_closed);
  arm.dynamics(q, q, from_other);
  EXPECT_TRUE(from_closed.x.array().isNaN().all());
  EXPECT_TRUE(from_other.H.array().isNaN().all());
  EXPECT_TRUE(std::isnan(arm.potential_energy(q, from_closed)));
  ModelData own = arm.make_data();
  arm.kinematics(VectorXd::Zero(3), own);  // wrong size
  EXPECT_TRUE(own.x.array().isNaN().all());
}

TEST(MujocoModel, OneConstModelServesParallelRuns) {
  const MujocoModel panda(model_file("panda.xml"), "flange", TaskSelection::pose());
  std::mt19937 rng(7);
  std::vector<State> states;
  for (int i = 0; i < 200; ++i) states.push_back(random_state(panda, rng));
  // Serial reference.
  std::vector<MatrixXd> ref_H;
  std::vector<VectorXd> ref_x;
  {
    ModelData d = panda.make_data();
    for (const State& s : states) {
      panda.kinematics(s.q, d);
      panda.dynamics(s.q, s.qdot, d);
      ref_x.push_back(d.x);
      ref_H.push_back(d.H);
    }
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      ModelData d = panda.make_data();
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t i = 0; i < states.size(); ++i) {
          panda.kinematics(states[i].q, d);
          panda.dynamics(states[i].q, states[i].qdot, d);
          if (d.x != ref_x[i] || d.H != ref_H[i]) ++mismatches[static_cast<std::size_t>(t)];
        }
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

// ---------------------------------------------------------------------------------------------
// SO(3) and the orientation error.

TEST(So3, LogInvertsExpUpToPi) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    axis.normalize();
    const double angle = trial < 20 ? kPi - 1e-9 * trial : (trial < 40 ? 1e-9 * trial
                                                                       : kPi * std::abs(u(rng)));
    const Eigen::Vector3d v = angle * axis;
    const Eigen::Matrix3d R = so3::exp(v);
    EXPECT_LE(max_abs(R * R.transpose() - Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Eigen::Vector3d back = so3::log(R);
    // At exactly pi the sign is free; otherwise log(exp(v)) = v.
    if (angle < kPi - 1e-6) {
      EXPECT_LE(max_abs(back - v), 1e-9) << v.transpose() << " -> " << back.transpose();
    } else {
      EXPECT_LE(max_abs(so3::exp(back) - R), 1e-9);
      EXPECT_NEAR(back.norm(), angle, 1e-9);
    }
  }
  EXPECT_EQ(so3::log(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
  // The flange of a Panda pointing down: a half turn about x.
  const Eigen::Matrix3d half_x = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  EXPECT_LE(max_abs(so3::log(half_x) - Eigen::Vector3d(kPi, 0.0, 0.0)), 1e-15);
}

TEST(So3, ErrorIsTheRotationTakingRToRdes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R = so3::exp(Eigen::Vector3d(3 * u(rng), 3 * u(rng), 3 * u(rng)));
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    EXPECT_LE(max_abs(so3::error(so3::exp(a) * R, R) - a), 1e-12);
  }
}

TEST(MujocoModel, PoseTaskErrorUsesRotationVectors) {
  const MujocoModel panda(model_file("panda.xml"), "flange", TaskSelection::pose());
  // The default reference is the flange at qpos0: there the orientation entries are zero.
  ModelData d = panda.make_data();
  panda.kinematics(panda.reference_configuration(), d);
  EXPECT_LE(max_abs(d.x.tail<3>()), 1e-12);
  EXPECT_LE(max_abs(panda.end_effector_rotation(d) - panda.orientation_reference()), 1e-15);
  // Two configurations: the error's rotation block takes one pose's R to the other's.
  const VectorXd q1 = (VectorXd(7) << 0.1, -0.5, 0.2, -2.0, 0.3, 1.6, 0.8).finished();
  const VectorXd q2 = (VectorXd(7) << -0.4, 0.3, -0.2, -1.5, -0.6, 2.2, -0.3).finished();
  panda.kinematics(q1, d);
  const VectorXd x1 = d.x;
  const Eigen::Matrix3d R1 = panda.end_effector_rotation(d);
  const Eigen::Vector3d p1 = panda.end_effector_position(d);
  panda.kinematics(q2, d);
  const VectorXd x2 = d.x;
  const Eigen::Matrix3d R2 = panda.end_effector_rotation(d);
  VectorXd e(6);
  panda.task_error(x1, x2, e);
  EXPECT_LE(max_abs(e.head<3>() - (p1 - panda.end_effector_position(d))), 1e-15);
  EXPECT_LE(max_abs(so3::exp(e.tail<3>()) * R2 - R1), 1e-12);
  // Planar task: plain differences, theta included.
  const MujocoModel mobile(model_file("mobile_arm.xml"), "ee", TaskSelection::planar_pose());
  VectorXd e3(3);
  mobile.task_error((VectorXd(3) << 1.0, 2.0, 7.0).finished(),
                    (VectorXd(3) << 0.5, 1.0, 0.5).finished(), e3);
  EXPECT_EQ(e3, (VectorXd(3) << 0.5, 1.0, 6.5).finished());
}

// ---------------------------------------------------------------------------------------------
// The 7-DoF arm: finite differences and structural properties.

class PandaModel : public ::testing::Test {
 protected:
  PandaModel() : panda_(model_file("panda.xml"), "flange", TaskSelection::pose()), rng_(77) {}
  MujocoModel panda_;
  std::mt19937 rng_;
};

TEST_F(PandaModel, JacobianMatchesFiniteDifferencesOfThePose) {
  ModelData d = panda_.make_data();
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = random_state(panda_, rng_);
    panda_.kinematics(s.q, d);
    const MatrixXd J = d.J;
    MatrixXd Jfd(6, 7);
    for (int i = 0; i < 7; ++i) {
      VectorXd qp = s.q, qm = s.q;
      qp(i) += h;
      qm(i) -= h;
      panda_.kinematics(qp, d);
      const Eigen::Vector3d pp = panda_.end_effector_position(d);
      const Eigen::Matrix3d Rp = panda_.end_effector_rotation(d);
      panda_.kinematics(qm, d);
      const Eigen::Vector3d pm = panda_.end_effector_position(d);
      const Eigen::Matrix3d Rm = panda_.end_effector_rotation(d);
      Jfd.block<3, 1>(0, i) = (pp - pm) / (2 * h);
      Jfd.block<3, 1>(3, i) = so3::log(Rp * Rm.transpose()) / (2 * h);  // world-frame omega
    }
    EXPECT_LE(max_abs(J - Jfd), 1e-8) << "q = " << s.q.transpose() << "\nJ =\n"
                                      << J << "\nfd =\n"
                                      << Jfd;
  }
}

TEST_F(PandaModel, AllTermsHasTheBitsOfTheSeparateCalls) { expect_all_terms_bits(panda_, rng_); }

TEST_F(PandaModel, JdotQdotMatchesFiniteDifferencesAlongQdot) {
  // Jdot qdot = d/dt (J(q + t qdot) qdot) at t = 0, central differences.
  ModelData d = panda_.make_data();
  constexpr double h = 1e-5;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = random_state(panda_, rng_, 2.0);
    panda_.jdot_qdot(s.q, s.qdot, d);
    const VectorXd exact = d.jdot_qdot;
    panda_.kinematics(s.q + h * s.qdot, d);
    const VectorXd vp = d.J * s.qdot;
    panda_.kinematics(s.q - h * s.qdot, d);
    const VectorXd vm = d.J * s.qdot;
    const VectorXd fd = (vp - vm) / (2 * h);
    EXPECT_LE(max_abs(exact - fd), 1e-6 * (1.0 + max_abs(fd)))
        << "exact " << exact.transpose() << "\nfd    " << fd.transpose();
  }
}

TEST_F(PandaModel, PositionTaskSubsetsSelectRows) {
  const MujocoModel zx(model_file("panda.xml"), "flange", TaskSelection::parse("z x"));
  ModelData full = panda_.make_data();
  ModelData sub = zx.make_data();
  const State s = random_state(panda_, rng_);
  panda_.kinematics(s.q, full);
  zx.kinematics(s.q, sub);
  EXPECT_EQ(sub.x(0), full.x(2));
  EXPECT_EQ(sub.x(1), full.x(0));
  EXPECT_EQ(sub.J.row(0), full.J.row(2));
  panda_.jdot_qdot(s.q, s.qdot, full);
  zx.jdot_qdot(s.q, s.qdot, sub);
  EXPECT_EQ(sub.jdot_qdot(1), full.jdot_qdot(0));
}

TEST_F(PandaModel, InertiaIsSymmetricPositiveDefiniteAndGivesKineticEnergy) {
  ModelData d = panda_.make_data();
  // mj_energyPos / mj_energyVel compute only with mjENBL_ENERGY set: a copy of the model.
  mjModel* energy_model = mj_copyModel(nullptr, panda_.mj_model());
  energy_model->opt.enableflags |= mjENBL_ENERGY;
  mjData* ref = mj_makeData(energy_model);
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(panda_, rng_);
    panda_.dynamics(s.q, s.qdot, d);
    EXPECT_EQ(max_abs(d.H - d.H.transpose()), 0.0);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(d.H, Eigen::EigenvaluesOnly);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // MuJoCo's own energies at that state.
    for (int i = 0; i < 7; ++i) {
      ref->qpos[i] = s.q(i);
      ref->qvel[i] = s.qdot(i);
    }
    mj_forward(energy_model, ref);  // computes ref->energy
    const double T = panda_.kinetic_energy(s.q, s.qdot, d);
    EXPECT_NEAR(T, ref->energy[1], 1e-10 * (1.0 + T));
    EXPECT_NEAR(panda_.potential_energy(s.q, d), ref->energy[0], 1e-10);
  }
  mj_deleteData(ref);
  mj_deleteModel(energy_model);
}

TEST_F(PandaModel, GravityTermIsTheGradientOfThePotential) {
  ModelData d = panda_.make_data();
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 30; ++trial) {
    const State s = random_state(panda_, rng_);
    panda_.dynamics(s.q, VectorXd::Zero(7), d);
    VectorXd grad(7);
    for (int i = 0; i < 7; ++i) {
      VectorXd qp = s.q, qm = s.q;
      qp(i) += h;
      qm(i) -= h;
      grad(i) = (panda_.potential_energy(qp) - panda_.potential_energy(qm)) / (2 * h);
    }
    EXPECT_LE(max_abs(d.C - grad), 1e-7) << d.C.transpose() << "\n" << grad.transpose();
  }
}

TEST_F(PandaModel, CoriolisMatchesChristoffelSymbolsOfH) {
  // Without gravity: C_i = sum_jk (dH_ij/dq_k - 0.5 dH_jk/dq_i) qdot_j qdot_k.
  MujocoModelOptions opt;
  opt.gravity = Eigen::Vector3d::Zero();
  const MujocoModel free_fall(model_file("panda.xml"), "flange", TaskSelection::pose(), opt);
  ModelData d = free_fall.make_data();
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const State s = random_state(free_fall, rng_);
    std::vector<MatrixXd> dH(7);
    for (int k = 0; k < 7; ++k) {
      VectorXd qp = s.q, qm = s.q;
      qp(k) += h;
      qm(k) -= h;
      free_fall.dynamics(qp, s.qdot, d);
      const MatrixXd Hp = d.H;
      free_fall.dynamics(qm, s.qdot, d);
      dH[static_cast<std::size_t>(k)] = (Hp - d.H) / (2 * h);
    }
    VectorXd C(7);
    for (int i = 0; i < 7; ++i) {
      double c = 0.0;
      for (int j = 0; j < 7; ++j)
        for (int k = 0; k < 7; ++k)
          c += (dH[static_cast<std::size_t>(k)](i, j) -
                0.5 * dH[static_cast<std::size_t>(i)](j, k)) *
               s.qdot(j) * s.qdot(k);
      C(i) = c;
    }
    free_fall.dynamics(s.q, s.qdot, d);
    EXPECT_LE(max_abs(d.C - C), 1e-6 * (1.0 + max_abs(C))) << d.C.transpose() << "\n"
                                                          << C.transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// The MuJoCo plant.

/// Our plant, as in the simulator: RK4 of (q, qdot, E) with Q held.
void closed_form_advance(const Model& model, ModelData& data, VectorXd& y, const VectorXd& Q,
                         double t, double dt, int substeps, Rk4Workspace& ws) {
  const Eigen::Index n = model.dof();
  Eigen::LLT<MatrixXd> llt(n);
  auto f = [&](double, const VectorXd& yy, VectorXd& dydt) {
    const auto q = yy.head(n);
    const auto qdot = yy.segment(n, n);
    model.dynamics(q, qdot, data);
    llt.compute(data.H);
    auto qddot = dydt.segment(n, n);
    qddot = Q - data.C;
    llt.solveInPlace(qddot);
    dydt.head(n) = qdot;
    dydt(2 * n) = (Q.array() * qdot.array()).abs().sum();
  };
  const double h = dt / substeps;
  for (int j = 0; j < substeps; ++j) rk4_step(f, t + j * h, h, y, ws);
}

struct PlantCase {
  std::string name;
  bool mobile = false;
  bool torque = false;
  bool gravity = false;
  double dt = 0.01;
  int substeps = 1;
};
void PrintTo(const PlantCase& c, std::ostream* os) { *os << c.name; }

class PlantAgreement : public ::testing::TestWithParam<PlantCase> {};

TEST_P(PlantAgreement, MujocoRk4MatchesOurRk4Over2s) {
  const PlantCase& c = GetParam();
  const Eigen::Vector2d g = c.gravity ? Eigen::Vector2d(0.0, -9.81) : Eigen::Vector2d::Zero();
  MujocoModelOptions opt;
  opt.gravity = Eigen::Vector3d(g.x(), g.y(), 0.0);
  std::unique_ptr<Model> closed;
  std::unique_ptr<MujocoModel> mj;
  VectorXd q0, qdot0, Q;
  if (c.mobile) {
    MobileArmParams p;
    p.gravity = g;
    closed = std::make_unique<MobileArm>(p);
    mj = std::make_unique<MujocoModel>(model_file("mobile_arm.xml"), "ee",
                                       TaskSelection::planar_pose(), opt);
    q0 = (VectorXd(3) << 1.03, -0.403599 + 0.03, kPi - 0.03).finished();
    qdot0 = (VectorXd(3) << 0.5, -0.5, 0.5).finished();
    Q = c.torque ? (VectorXd(3) << 4.0, -3.0, 1.5).finished() : VectorXd::Zero(3);
  } else {
    PlanarArmParams p;
    p.gravity = g;
    closed = std::make_unique<PlanarArm>(p);
    mj = std::make_unique<MujocoModel>(model_file("planar_arm.xml"), "ee",
                                       TaskSelection::planar(), opt);
    q0 = (VectorXd(2) << 0.03, kPi / 2).finished();
    qdot0 = (VectorXd(2) << 1.5, -1.0).finished();
    Q = c.torque ? (VectorXd(2) << 5.0, -2.0).finished() : VectorXd::Zero(2);
  }
  const Eigen::Index n = closed->dof();
  MujocoPlant plant(*mj);
  EXPECT_EQ(plant.name(), "mujoco");
  EXPECT_EQ(plant.dof(), n);
  VectorXd y_ref(2 * n + 1), y_mj(2 * n + 1);
  y_ref << q0, qdot0, 0.0;
  y_mj = y_ref;
  ModelData data = closed->make_data();
  Rk4Workspace ws(2 * n + 1);
  const int periods = static_cast<int>(std::lround(2.0 / c.dt));
  double worst = 0.0;
  for (int k = 0; k < periods; ++k) {
    const double t = k * c.dt;
    closed_form_advance(*closed, data, y_ref, Q, t, c.dt, c.substeps, ws);
    ASSERT_TRUE(plant.advance(y_mj, Q, t, c.dt, c.substeps));
    worst = std::max(worst, max_abs(y_ref.head(2 * n) - y_mj.head(2 * n)));
  }
  RecordProperty("max_state_difference", ::testing::PrintToString(worst));
  EXPECT_LE(worst, 1e-9) << "final ours  " << y_ref.transpose() << "\nfinal mujoco "
                         << y_mj.transpose();
  EXPECT_NEAR(y_ref(2 * n), y_mj(2 * n), 1e-9 * (1.0 + std::abs(y_ref(2 * n))));
  EXPECT_TRUE(plant.energy_is_rk4());
  if (c.torque) {
    EXPECT_GT(y_mj(2 * n), 1.0);
  }
  EXPECT_NEAR(plant.mj_data()->time, 2.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlantAgreement,
    ::testing::Values(PlantCase{"planar_free", false, false, false, 0.01, 1},
                      PlantCase{"planar_torque", false, true, false, 0.01, 1},
                      PlantCase{"planar_torque_substeps", false, true, false, 0.01, 4},
                      PlantCase{"planar_gravity", false, false, true, 0.001, 1},
                      PlantCase{"mobile_free", true, false, false, 0.01, 1},
                      PlantCase{"mobile_torque", true, true, false, 0.01, 1},
                      PlantCase{"mobile_torque_gravity", true, true, true, 0.005, 2}),
    [](const ::testing::TestParamInfo<PlantCase>& param_info) { return param_info.param.name; });

/// Largest |E(t) - E(0)| of the Panda under zero torque, MuJoCo's RK4 at step dt for 3 s,
/// E = T + V from the model (V = 0 without gravity).
double panda_energy_drift(bool gravity, double dt, double* speed = nullptr) {
  MujocoModelOptions opt;
  if (!gravity) opt.gravity = Eigen::Vector3d::Zero();
  const MujocoModel panda(model_file("panda.xml"), "flange", TaskSelection::pose(), opt);
  MujocoPlant plant(panda);
  ModelData d = panda.make_data();
  VectorXd y(15);
  y << 0.1, -0.5, 0.2, -2.0, 0.3, 1.6, 0.8,  // q, rad
      1.0, -0.8, 1.2, 0.6, -1.5, 1.0, 2.0,   // qdot, rad/s
      0.0;
  const auto total = [&] {
    return panda.kinetic_energy(y.head(7), y.segment(7, 7), d) +
           panda.potential_energy(y.head(7), d);
  };
  const double e0 = total();
  double worst = 0.0;
  double fastest = 0.0;
  const VectorXd zero = VectorXd::Zero(7);
  const int steps = static_cast<int>(std::lround(3.0 / dt));
  for (int k = 0; k < steps; ++k) {
    if (!plant.advance(y, zero, k * dt, dt, 1)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(total() - e0));
    fastest = std::max(fastest, max_abs(y.segment(7, 7)));
  }
  EXPECT_EQ(y(14), 0.0);  // no work without torque
  if (speed != nullptr) *speed = fastest;
  return worst / std::abs(e0);
}

TEST(MujocoPlant, PandaConservesEnergyWithZeroTorqueAndNoGravity) {
  // Kinetic energy alone (about 4.8 J), RK4 at 1 ms over 3 s.
  double speed = 0.0;
  const double drift = panda_energy_drift(false, 1e-3, &speed);
  RecordProperty("relative_drift", ::testing::PrintToString(drift));
  EXPECT_LE(drift, 1e-9) << "relative drift";
  EXPECT_GT(speed, 1.0);  // the arm did move
}

TEST(MujocoPlant, PandaConservesEnergyUnderGravityToRk4Order) {
  // Falling under gravity the light wrist whips up to ~78 rad/s, so the drift at 1 ms is
  // RK4's truncation error (~1e-7 relative), and halving the step divides it by ~2^4.
  const double coarse = panda_energy_drift(true, 1e-3);
  const double fine = panda_energy_drift(true, 5e-4);
  RecordProperty("relative_drift_1ms", ::testing::PrintToString(coarse));
  RecordProperty("relative_drift_0.5ms", ::testing::PrintToString(fine));
  EXPECT_LE(coarse, 1e-6) << "relative drift at 1 ms";
  EXPECT_GT(coarse / fine, 12.0) << coarse << " / " << fine;
  EXPECT_LT(coarse / fine, 20.0) << coarse << " / " << fine;
}

/// Routes MuJoCo's warnings into a counter for the life of the guard (MuJoCo would otherwise
/// print them and append them to MUJOCO_LOG.TXT in the working directory).
class CaptureMujocoWarnings {
 public:
  CaptureMujocoWarnings() : previous_(mju_user_warning) {
    count_ = 0;
    mju_user_warning = [](const char*) { ++count_; };
  }
  ~CaptureMujocoWarnings() { mju_user_warning = previous_; }
  int count() const { return count_; }

 private:
  void (*previous_)(const char*);
  static inline int count_ = 0;
};

TEST(MujocoPlant, BadStateEndsWithNaN) {
  const CaptureMujocoWarnings warnings;
  const MujocoModel arm(model_file("planar_arm.xml"), "ee", TaskSelection::planar());
  MujocoPlant plant(arm);
  VectorXd y = VectorXd::Zero(5);
  EXPECT_FALSE(plant.advance(y, (VectorXd(2) << 1e300, 0.0).finished(), 0.0, 0.01, 1));
  EXPECT_TRUE(y.array().isNaN().all());
  EXPECT_GE(warnings.count(), 1);
  y.setZero();
  EXPECT_FALSE(plant.advance(y, VectorXd::Zero(3), 0.0, 0.01, 1));  // wrong size
  y.setZero();
  EXPECT_FALSE(plant.advance(y, VectorXd::Zero(2), 0.0, 0.0, 1));  // dt = 0
  // And it recovers for a good state.
  y.setZero();
  EXPECT_TRUE(plant.advance(y, (VectorXd(2) << 1.0, 0.0).finished(), 0.0, 0.01, 1));
  EXPECT_TRUE(y.allFinite());
}

}  // namespace
}  // namespace tmtj
