// The plant interface (sim/plant.hpp), the model's task error in the loop, the joint-space
// terms (control/joint_terms.hpp: gravity compensation, null-space posture) and the Cartesian
// circle trajectory.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "fused_multiply_add.hpp"
#include "tmtj/control/controller.hpp"
#include "tmtj/control/joint_terms.hpp"
#include "tmtj/model/angle_increment.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/plant.hpp"
#include "tmtj/sim/simulator.hpp"
#include "tmtj/sim/trajectory.hpp"

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using tmtj::Controller;
using tmtj::LawKind;

constexpr LawKind kAllLaws[] = {LawKind::tj, LawKind::mtj, LawKind::tmtj, LawKind::mb};

struct Rig {
  std::unique_ptr<tmtj::Model> model;
  std::unique_ptr<tmtj::Trajectory> trajectory;
  VectorXd q0, qdot0;
};

Rig fixed_base(const tmtj::PlanarArmParams& params = {}) {
  Rig s;
  s.model = std::make_unique<tmtj::PlanarArm>(params);
  s.trajectory = std::make_unique<tmtj::PerturbedCircle>(tmtj::PerturbedCircleParams{},
                                                         tmtj::PhaseParams{});
  s.q0 = Eigen::Vector2d(0.03, std::numbers::pi / 2);
  s.qdot0 = Eigen::Vector2d(1.5, -1.0);
  return s;
}

Rig mobile_base() {
  Rig s;
  s.model = std::make_unique<tmtj::MobileArm>();
  s.trajectory = std::make_unique<tmtj::Ellipse>(tmtj::EllipseParams{}, tmtj::PhaseParams{});
  s.q0 = Eigen::Vector3d(1.0 + 0.03, -0.403599 + 0.03, std::numbers::pi - 0.03);
  s.qdot0 = Eigen::Vector3d(0.5, -0.5, 0.5);
  return s;
}

Controller make_law(LawKind kind, Index n, Index m) {
  const MatrixXd kp = 30.0 * MatrixXd::Identity(m, m);
  const MatrixXd kd = 60.0 * MatrixXd::Identity(m, m);
  switch (kind) {
    case LawKind::tj: return Controller{tmtj::TjLaw<>({kp, kd}, n)};
    case LawKind::mtj:
      return Controller{tmtj::MtjLaw<>({kp, kd, VectorXd::Ones(m), VectorXd::Constant(m, 10.0)}, n)};
    case LawKind::tmtj: {
      tmtj::TmtjLaw<>::Params p;
      p.kp = kp;
      p.kd = kd;
      return Controller{tmtj::TmtjLaw<>(p, n)};
    }
    case LawKind::mb: return Controller{tmtj::MbLaw<>({kp, kd}, n)};
  }
  throw std::logic_error("law");
}

/// A plant that delegates to the closed-form RK4 plant and records its calls; optionally it
/// fails (NaN state) from a given time on.
class RecordingPlant final : public tmtj::Plant {
 public:
  explicit RecordingPlant(const tmtj::Model& model, double fail_from = 1e300)
      : inner_(model), fail_from_(fail_from) {}
  std::string_view name() const noexcept override { return "recording"; }
  Index dof() const noexcept override { return inner_.dof(); }
  bool advance(Eigen::Ref<VectorXd> y, const Eigen::Ref<const VectorXd>& q_applied, double t,
               double dt, int substeps) noexcept override {
    times.push_back(t);
    dts.push_back(dt);
    substep_counts.push_back(substeps);
    commands.emplace_back(q_applied);
    if (t >= fail_from_) {
      y.setConstant(std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    return inner_.advance(y, q_applied, t, dt, substeps);
  }
  std::vector<double> times, dts;
  std::vector<int> substep_counts;
  std::vector<VectorXd> commands;

 private:
  tmtj::ClosedFormRk4Plant inner_;
  double fail_from_;
};

TEST(Plant, ExplicitClosedFormPlantGivesTheDefaultRunBitForBit) {
  for (bool mobile : {false, true}) {
    for (LawKind kind : kAllLaws) {
      SCOPED_TRACE(std::string(mobile ? "mobile" : "fixed") + " " + std::string(to_string(kind)));
      Rig rig = mobile ? mobile_base() : fixed_base();
      const Index n = rig.model->dof(), m = rig.model->task_dim();
      tmtj::SimConfig cfg;
      cfg.duration = 2.0;
      cfg.substeps = 2;
      Controller a = make_law(kind, n, m), b = make_law(kind, n, m);
      const auto ra = tmtj::simulate(*rig.model, *rig.trajectory, a, cfg, rig.q0, rig.qdot0);
      tmtj::ClosedFormRk4Plant plant(*rig.model);
      tmtj::Simulation sim(*rig.model, *rig.trajectory, b, cfg, rig.q0, rig.qdot0, &plant);
      EXPECT_EQ(sim.plant().name(), "rk4");
      const auto rb = std::move(sim).run();
      ASSERT_EQ(ra.log.samples, rb.log.samples);
      EXPECT_TRUE(ra.log.q == rb.log.q);
      EXPECT_TRUE(ra.log.qdot == rb.log.qdot);
      EXPECT_TRUE(ra.log.energy == rb.log.energy);
      EXPECT_TRUE(ra.log.Q_applied == rb.log.Q_applied);
    }
  }
}

TEST(Plant, CalledOncePerPeriodWithTheHeldCommand) {
  Rig rig = fixed_base();
  tmtj::SimConfig cfg;
  cfg.duration = 1.0;
  cfg.substeps = 3;
  Controller law = make_law(LawKind::tmtj, 2, 2);
  RecordingPlant plant(*rig.model);
  const auto r = tmtj::simulate(*rig.model, *rig.trajectory, law, cfg, rig.q0, rig.qdot0, &plant);
  ASSERT_FALSE(r.diverged);
  // K samples, K - 1 periods integrated (none after the final sample).
  ASSERT_EQ(static_cast<Index>(plant.times.size()), r.log.samples - 1);
  for (std::size_t k = 0; k < plant.times.size(); ++k) {
    EXPECT_DOUBLE_EQ(plant.times[k], r.log.t(static_cast<Index>(k)));
    EXPECT_EQ(plant.dts[k], cfg.dt);
    EXPECT_EQ(plant.substep_counts[k], 3);
    EXPECT_TRUE(plant.commands[k] == r.log.Q_applied.col(static_cast<Index>(k)));
  }
}

TEST(Plant, AFailingPlantEndsTheRunAsNonFinite) {
  Rig rig = fixed_base();
  tmtj::SimConfig cfg;
  cfg.duration = 3.0;
  Controller law = make_law(LawKind::tj, 2, 2);
  RecordingPlant plant(*rig.model, 1.0);
  const auto r = tmtj::simulate(*rig.model, *rig.trajectory, law, cfg, rig.q0, rig.qdot0, &plant);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, tmtj::DivergenceReason::non_finite_state);
  EXPECT_NEAR(r.diverged_time, 1.01, 1e-9);
  EXPECT_TRUE(r.log.q.leftCols(r.log.samples).allFinite());
}

TEST(Plant, SizeMismatchThrowsNamingThePlant) {
  Rig fixed = fixed_base();
  Rig mobile = mobile_base();
  Controller law = make_law(LawKind::tj, 2, 2);
  tmtj::ClosedFormRk4Plant wrong(*mobile.model);  // 3 joints
  try {
    tmtj::Simulation sim(*fixed.model, *fixed.trajectory, law, {}, fixed.q0, fixed.qdot0, &wrong);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plant 'rk4' has 3 joints"), std::string::npos) << e.what();
  }
}

TEST(Plant, ClosedFormPlantRejectsBadArgumentsWithNaN) {
  const tmtj::PlanarArm arm;
  tmtj::ClosedFormRk4Plant plant(arm);
  VectorXd y = VectorXd::Zero(5);
  const VectorXd Q = VectorXd::Zero(2);
  EXPECT_TRUE(plant.advance(y, Q, 0.0, 0.01, 1));
  EXPECT_TRUE(y.allFinite());
  EXPECT_FALSE(plant.advance(y, Q, 0.0, 0.0, 1));  // dt = 0
  EXPECT_TRUE(y.array().isNaN().all());
  y.setZero();
  EXPECT_FALSE(plant.advance(y, VectorXd::Zero(3), 0.0, 0.01, 1));  // wrong command size
  y.setZero();
  EXPECT_FALSE(plant.advance(y, Q, 0.0, 0.01, 0));  // no substeps
}

TEST(Plant, ClosedFormPlantOneStepIsRk4OfTheModel) {
  // Against a hand-rolled RK4 of H qddot + C = Q with the model's terms.
  const tmtj::PlanarArm arm;
  tmtj::ClosedFormRk4Plant plant(arm);
  tmtj::ModelData d = arm.make_data();
  const Eigen::Vector2d Q(3.0, -1.0);
  auto f = [&](const VectorXd& y) {
    arm.dynamics(y.head(2), y.segment(2, 2), d);
    VectorXd dy(5);
    dy.head(2) = y.segment(2, 2);
    dy.segment(2, 2) = d.H.llt().solve(Q - d.C);
    dy(4) = (Q.array() * y.segment(2, 2).array()).abs().sum();
    return dy;
  };
  VectorXd y0(5);
  y0 << 0.3, 1.1, 0.5, -0.7, 0.0;
  const double h = 0.02;
  const VectorXd k1 = f(y0), k2 = f(y0 + 0.5 * h * k1), k3 = f(y0 + 0.5 * h * k2),
                 k4 = f(y0 + h * k3);
  const VectorXd expected = y0 + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  VectorXd y = y0;
  ASSERT_TRUE(plant.advance(y, Q, 0.0, h, 1));
  EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-14);
}

/// The closed-form models the plant tests spin up: the chapter's arm, its vertical variant
/// (gravity), the mobile manipulator.
struct ClosedFormModels {
  tmtj::PlanarArm planar;
  tmtj::PlanarArm vertical{[] {
    tmtj::PlanarArmParams p;
    p.gravity = Eigen::Vector2d(0.0, -9.81);
    return p;
  }()};
  tmtj::MobileArm mobile;
  std::vector<const tmtj::Model*> all() const { return {&planar, &vertical, &mobile}; }
  std::string label(const tmtj::Model* m) const {
    return std::string(m->name()) + (m == &vertical ? " with gravity" : "");
  }
};

/// A spin-up's start y = (q, qdot, E) ((2n + 1) x 1): q from 0.3 to 1.1 rad, qdot from 0.5
/// to -0.7 rad/s, E = 0.
VectorXd spin_up_start(Index n) {
  VectorXd y = VectorXd::Zero(2 * n + 1);
  y.head(n) = VectorXd::LinSpaced(n, 0.3, 1.1);
  y.segment(n, n) = VectorXd::LinSpaced(n, 0.5, -0.7);
  return y;
}

TEST(Plant, ClosedFormPlantKeepsItsAnchorAcrossStepsWithinRounding) {
  // The plant keeps its trigonometric anchor from step to step while the angles stay near it
  // and sets it anew only when a step would leave the series' range (plant.cpp): 400 steps
  // against a hand-rolled RK4 on libm's sines and cosines (a ModelData without anchor
  // fields), under a constant command that spins the arm up until a step moves the angles
  // by more than the range (1/16 rad). Each model's anchored joints move by several rad.
  const ClosedFormModels models;
  for (const tmtj::Model* m : models.all()) {
    SCOPED_TRACE(models.label(m));
    const Index n = m->dof();
    tmtj::ClosedFormRk4Plant plant(*m);
    tmtj::ModelData bare;  // no anchor fields: libm at every stage
    bare.H.resize(n, n);
    bare.C.resize(n);
    const VectorXd Q = VectorXd::LinSpaced(n, 3.0, -1.0);
    auto f = [&](const VectorXd& y) {
      VectorXd dy(2 * n + 1);
      dy.head(n) = y.segment(n, n);
      m->forward_dynamics(y.head(n), y.segment(n, n), Q, bare, dy.segment(n, n));
      dy(2 * n) = (Q.array() * y.segment(n, n).array()).abs().sum();
      return dy;
    };
    const VectorXd y0 = spin_up_start(n);
    const double h = 0.01;
    VectorXd expected = y0, y = y0;
    double largest_step = 0.0;
    for (int k = 0; k < 400; ++k) {
      const VectorXd k1 = f(expected), k2 = f(expected + 0.5 * h * k1),
                     k3 = f(expected + 0.5 * h * k2), k4 = f(expected + h * k3);
      const VectorXd next = expected + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      largest_step = std::max(largest_step, (next - expected).head(n).cwiseAbs().maxCoeff());
      expected = next;
      ASSERT_TRUE(plant.advance(y, Q, k * h, h, 1)) << "step " << k;
      const double scale = 1.0 + expected.cwiseAbs().maxCoeff();
      ASSERT_LE((y - expected).cwiseAbs().maxCoeff(), 1e-12 * scale) << "step " << k;
    }
    EXPECT_GT(largest_step, tmtj::kMaxAngleIncrement);  // the fallback to libm was reached
    EXPECT_GT((expected - y0).head(n).cwiseAbs().maxCoeff(), 2.0);  // many anchors set
  }
}

/// A model that hands every call to another through the `Model` interface: of no concrete
/// type the plant knows, so ClosedFormRk4Plant takes its generic path for it.
class Forwarding : public tmtj::Model {
 public:
  explicit Forwarding(const tmtj::Model& inner) : inner_(inner) {}
  std::string_view name() const noexcept override { return "forwarding"; }
  Index dof() const noexcept override { return inner_.dof(); }
  Index task_dim() const noexcept override { return inner_.task_dim(); }
  Index position_dim() const noexcept override { return inner_.position_dim(); }
  std::vector<std::string> joint_names() const override { return inner_.joint_names(); }
  std::vector<std::string> task_names() const override { return inner_.task_names(); }
  bool joint_is_prismatic(Index i) const noexcept override { return inner_.joint_is_prismatic(i); }
  tmtj::ModelData make_data() const override { return inner_.make_data(); }
  void kinematics(const ConstVec& q, tmtj::ModelData& d) const noexcept override {
    inner_.kinematics(q, d);
  }
  void jdot_qdot(const ConstVec& q, const ConstVec& qd, tmtj::ModelData& d) const noexcept override {
    inner_.jdot_qdot(q, qd, d);
  }
  void dynamics(const ConstVec& q, const ConstVec& qd, tmtj::ModelData& d) const noexcept override {
    inner_.dynamics(q, qd, d);
  }
  void forward_dynamics(const ConstVec& q, const ConstVec& qd, const ConstVec& tau,
                        tmtj::ModelData& d, Eigen::Ref<VectorXd> qdd) const noexcept override {
    inner_.forward_dynamics(q, qd, tau, d, qdd);
  }
  void anchor_trig(const ConstVec& q, tmtj::ModelData& d) const noexcept override {
    inner_.anchor_trig(q, d);
  }
  double potential_energy(const ConstVec& q) const noexcept override {
    return inner_.potential_energy(q);
  }

 private:
  const tmtj::Model& inner_;
};

TEST(Plant, TheChaptersRobotsDirectPathGivesTheInterfacesBits) {
  // On PlanarArm and MobileArm the plant's stages call forward_dynamics_fixed() on the
  // concrete model; through any other Model, forward_dynamics() via the interface. Both
  // paths, 400 steps under a command that spins the joints through many anchors: the same
  // bits (within rounding where the build contracts multiply-adds: the two callers are
  // compiled apart). Also the model's own two entry points agree.
  const ClosedFormModels models;
  for (const tmtj::Model* m : models.all()) {
    SCOPED_TRACE(models.label(m));
    const Index n = m->dof();
    const Forwarding generic(*m);
    tmtj::ClosedFormRk4Plant direct_plant(*m), generic_plant(generic);
    const VectorXd Q = VectorXd::LinSpaced(n, 3.0, -1.0);
    VectorXd y = spin_up_start(n), z = y;
    const double tol = tmtj::test::fused_or(1e-12);
    for (int k = 0; k < 400; ++k) {
      ASSERT_TRUE(direct_plant.advance(y, Q, k * 0.01, 0.01, 1)) << "step " << k;
      ASSERT_TRUE(generic_plant.advance(z, Q, k * 0.01, 0.01, 1)) << "step " << k;
      ASSERT_LE((y - z).cwiseAbs().maxCoeff(), tol * (1.0 + y.cwiseAbs().maxCoeff())) << "step " << k;
    }
    EXPECT_GT(y.head(n).cwiseAbs().maxCoeff(), 2.0);  // the joints moved through many anchors

    // forward_dynamics_fixed() and forward_dynamics() at the same state and anchor.
    tmtj::ModelData d = m->make_data();
    m->anchor_trig(y.head(n), d);
    VectorXd through_interface(n);
    m->forward_dynamics(y.head(n), y.segment(n, n), Q, d, through_interface);
    VectorXd fixed(n);
    if (n == 2)
      fixed = dynamic_cast<const tmtj::PlanarArm&>(*m).forward_dynamics_fixed(y.head<2>(), y.segment<2>(2), Q.head<2>(), d);
    else
      fixed = models.mobile.forward_dynamics_fixed(y.head<3>(), y.segment<3>(3), Q.head<3>(), d);
    EXPECT_LE((fixed - through_interface).cwiseAbs().maxCoeff(),
              tmtj::test::fused_or(1e-12) * (1.0 + fixed.cwiseAbs().maxCoeff()));
  }
}

// ---------------------------------------------------------------------------------------------
// The model's task error drives the loop.

/// PlanarArm with a scaled task error e = 2 (x_des - x): shows the simulator asks the model.
class ScaledErrorArm final : public Forwarding {
 public:
  ScaledErrorArm() : Forwarding(arm()) {}
  std::string_view name() const noexcept override { return "scaled_error_arm"; }
  void task_error(const ConstVec& x_des, const ConstVec& x,
                  Eigen::Ref<VectorXd> e) const noexcept override {
    e = 2.0 * (x_des - x);
  }

 private:
  static const tmtj::PlanarArm& arm() {
    static const tmtj::PlanarArm a;
    return a;
  }
};

TEST(TaskError, DefaultIsTheDifference) {
  const tmtj::PlanarArm arm;
  VectorXd e(2);
  arm.task_error(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0.25, -1.0), e);
  EXPECT_EQ(e, Eigen::Vector2d(0.75, 3.0));
}

TEST(TaskError, TheSimulatorUsesTheModelsTaskError) {
  const ScaledErrorArm model;
  Rig rig = fixed_base();
  tmtj::SimConfig cfg;
  cfg.duration = 1.0;
  Controller law = make_law(LawKind::tj, 2, 2);
  const auto r = tmtj::simulate(model, *rig.trajectory, law, cfg, rig.q0, rig.qdot0);
  ASSERT_EQ(r.log.samples, 101);
  for (Index k = 0; k < r.log.samples; k += 10) {
    const VectorXd diff = r.log.x_des.col(k) - r.log.x.col(k);
    EXPECT_LT((r.log.e.col(k) - 2.0 * diff).norm(), 1e-12) << "k = " << k;
  }
  // The law saw the scaled error: F = Kp e + Kd edot at k = 0 with e = 2 (x_des - x).
  tmtj::ModelData d = model.make_data();
  model.kinematics(rig.q0, d);
  VectorXd xd(2), xdd(2), xddd(2);
  rig.trajectory->evaluate(0.0, xd, xdd, xddd);
  const VectorXd F = 30.0 * 2.0 * (xd - d.x) + 60.0 * (xdd - d.J * rig.qdot0);
  EXPECT_LT((r.log.F.col(0) - F).norm(), 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Joint-space terms.

MatrixXd random_matrix(Index r, Index c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatrixXd m(r, c);
  for (Index i = 0; i < r; ++i)
    for (Index j = 0; j < c; ++j) m(i, j) = u(rng);
  return m;
}

tmtj::JointTerms unit_posture(Index n) {
  tmtj::JointTerms jt;
  jt.posture_q = VectorXd::Zero(n);
  jt.posture_kp = VectorXd::Ones(n);
  jt.posture_kd = VectorXd::Zero(n);
  return jt;
}

TEST(NullSpacePosture, ProjectsOutTheTaskAndIsIdempotent) {
  std::mt19937_64 rng(11);
  for (Index m : {1, 2, 3, 6}) {
    const Index n = 7;
    SCOPED_TRACE("m = " + std::to_string(m));
    for (int trial = 0; trial < 10; ++trial) {
      const MatrixXd J = random_matrix(m, n, rng);
      const VectorXd tau0 = random_matrix(n, 1, rng);
      tmtj::NullSpacePosture ns(unit_posture(n), n, m);
      // q = -tau0 with Kp = I, Kd = 0, q_posture = 0: tau0 = q_posture - q.
      ASSERT_TRUE(ns.compute(J, -tau0, VectorXd::Zero(n)));
      const VectorXd t1 = ns.term();
      EXPECT_LT((J * t1).norm(), 1e-12 * tau0.norm()) << "J N tau0 must vanish";
      EXPECT_GT(t1.norm(), 1e-3 * tau0.norm()) << "with n > m the term is not zero";
      // Equals the explicit pseudo-inverse projector (I - J^T J^+T) tau0.
      const MatrixXd Jpinv = J.completeOrthogonalDecomposition().pseudoInverse();
      const MatrixXd N = MatrixXd::Identity(n, n) - J.transpose() * Jpinv.transpose();
      EXPECT_LT((t1 - N * tau0).norm(), 1e-12);
      // N N = N: projecting the projected torque changes nothing.
      ASSERT_TRUE(ns.compute(J, -t1, VectorXd::Zero(n)));
      EXPECT_LT((ns.term() - t1).norm(), 1e-12);
    }
  }
}

TEST(NullSpacePosture, SquareJacobianLeavesNoNullSpace) {
  std::mt19937_64 rng(5);
  const MatrixXd J = random_matrix(3, 3, rng) + 3.0 * MatrixXd::Identity(3, 3);
  tmtj::NullSpacePosture ns(unit_posture(3), 3, 3);
  ASSERT_TRUE(ns.compute(J, Eigen::Vector3d(0.5, -1.0, 2.0), Eigen::Vector3d(1.0, 1.0, 1.0)));
  EXPECT_LT(ns.term().norm(), 1e-12);
}

TEST(NullSpacePosture, UsesBothGains) {
  tmtj::JointTerms jt;
  jt.posture_q = Eigen::Vector3d(1.0, 0.0, 0.0);
  jt.posture_kp = Eigen::Vector3d(2.0, 2.0, 2.0);
  jt.posture_kd = Eigen::Vector3d(0.5, 0.5, 0.5);
  tmtj::NullSpacePosture ns(jt, 3, 1);
  MatrixXd J(1, 3);
  J << 0.0, 0.0, 1.0;  // the task is joint 3: the null space is joints 1 and 2
  ASSERT_TRUE(ns.compute(J, Eigen::Vector3d(0.0, 0.5, 7.0), Eigen::Vector3d(1.0, -2.0, 9.0)));
  // tau0 = 2 (q_p - q) - 0.5 qdot = (2 - 0.5, -1 + 1, ...); row 3 projected out.
  EXPECT_NEAR(ns.term()(0), 1.5, 1e-14);
  EXPECT_NEAR(ns.term()(1), 0.0, 1e-14);
  EXPECT_NEAR(ns.term()(2), 0.0, 1e-14);
}

TEST(NullSpacePosture, SingularJacobianNeedsDamping) {
  MatrixXd J(2, 4);
  J << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // rank 1: J J^T singular
  tmtj::JointTerms jt = unit_posture(4);
  tmtj::NullSpacePosture exact(jt, 4, 2);
  EXPECT_FALSE(exact.compute(J, Eigen::Vector4d(1, 1, 1, 1), Eigen::Vector4d::Zero()));
  jt.damping = 1e-3;
  tmtj::NullSpacePosture damped(jt, 4, 2);
  ASSERT_TRUE(damped.compute(J, -Eigen::Vector4d(1, 1, 1, 1), Eigen::Vector4d::Zero()));
  EXPECT_LT(std::abs((J * damped.term())(0)), 1e-5);
  EXPECT_NEAR(damped.term()(3), 1.0, 1e-12);
}

TEST(JointTerms, ValidateNamesTheFieldAndTheRange) {
  auto message = [](const tmtj::JointTerms& jt, Index n) {
    try {
      jt.validate(n);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  tmtj::JointTerms ok = unit_posture(3);
  EXPECT_EQ(message(ok, 3), "accepted");
  EXPECT_EQ(message(tmtj::JointTerms{}, 3), "accepted");
  EXPECT_NE(message(ok, 4).find("JointTerms.posture_q"), std::string::npos);
  tmtj::JointTerms neg = ok;
  neg.posture_kp(1) = -1.0;
  EXPECT_NE(message(neg, 3).find("JointTerms.posture_kp"), std::string::npos);
  EXPECT_NE(message(neg, 3).find(">= 0"), std::string::npos);
  tmtj::JointTerms short_kd = ok;
  short_kd.posture_kd = VectorXd::Zero(2);
  EXPECT_NE(message(short_kd, 3).find("JointTerms.posture_kd"), std::string::npos);
  tmtj::JointTerms damp = ok;
  damp.damping = -0.1;
  EXPECT_NE(message(damp, 3).find("JointTerms.damping"), std::string::npos);
  // Through the simulator's configuration.
  tmtj::SimConfig cfg;
  cfg.joint_terms = neg;
  try {
    cfg.validate(3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SimConfig.JointTerms.posture_kp"), std::string::npos);
  }
}

TEST(GravityCompensation, AddsGOfTheMeasuredQToTheCommand) {
  tmtj::PlanarArmParams p;
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  Rig rig = fixed_base(p);
  tmtj::SimConfig plain;
  plain.duration = 20.0;
  tmtj::SimConfig comp = plain;
  comp.joint_terms.gravity_compensation = true;
  for (LawKind kind : {LawKind::tj, LawKind::mtj, LawKind::tmtj}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    Controller a = make_law(kind, 2, 2), b = make_law(kind, 2, 2);
    const auto ra = tmtj::simulate(*rig.model, *rig.trajectory, a, plain, rig.q0, rig.qdot0);
    const auto rb = tmtj::simulate(*rig.model, *rig.trajectory, b, comp, rig.q0, rig.qdot0);
    ASSERT_FALSE(rb.diverged);
    // At k = 0 the state and the law's output are the same: the difference is G(q0).
    tmtj::ModelData d = rig.model->make_data();
    rig.model->dynamics(rig.q0, VectorXd::Zero(2), d);
    EXPECT_GT(d.C.norm(), 1.0);
    EXPECT_LT((rb.log.Q_cmd.col(0) - ra.log.Q_cmd.col(0) - d.C).norm(), 1e-10);
    // Compensated, the model-free laws track better after the transient.
    auto rms_after = [](const tmtj::SimResult& r) {
      double sum = 0.0;
      int count = 0;
      for (Index k = 0; k < r.log.samples; ++k) {
        if (r.log.t(k) < 5.0) continue;
        sum += r.log.e.col(k).squaredNorm();
        ++count;
      }
      return std::sqrt(sum / count);
    };
    EXPECT_LT(rms_after(rb), 0.8 * rms_after(ra));
  }
}

TEST(GravityCompensation, WithoutGravityChangesNothing) {
  Rig rig = fixed_base();
  tmtj::SimConfig plain;
  plain.duration = 2.0;
  tmtj::SimConfig comp = plain;
  comp.joint_terms.gravity_compensation = true;
  Controller a = make_law(LawKind::tmtj, 2, 2), b = make_law(LawKind::tmtj, 2, 2);
  const auto ra = tmtj::simulate(*rig.model, *rig.trajectory, a, plain, rig.q0, rig.qdot0);
  const auto rb = tmtj::simulate(*rig.model, *rig.trajectory, b, comp, rig.q0, rig.qdot0);
  EXPECT_LT((ra.log.q - rb.log.q).cwiseAbs().maxCoeff(), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// CartesianCircle.

TEST(CartesianCircle, PathRatesAndAccelerationsMatchFiniteDifferences) {
  tmtj::CartesianCircleParams p;
  p.centre = Eigen::Vector3d(0.5, -0.1, 0.4);
  p.radius = 0.15;
  p.phase0 = 0.3;
  p.orientation = Eigen::Vector3d(0.2, -0.1, 0.05);
  tmtj::PhaseParams rising;
  rising.kind = tmtj::PhaseParams::Kind::rising;
  using Plane = tmtj::CartesianCircleParams::Plane;
  for (Plane plane : {Plane::xy, Plane::yz, Plane::xz}) {
    p.plane = plane;
    const tmtj::CartesianCircle c(p, rising);
    ASSERT_EQ(c.dim(), 6);
    VectorXd x(6), xd(6), xdd(6), xp(6), xdp(6), xddp(6), xm(6), xdm(6), xddm(6);
    for (double t : {0.0, 0.7, 2.3}) {
      const double h = 1e-5;
      c.evaluate(t, x, xd, xdd);
      c.evaluate(t + h, xp, xdp, xddp);
      c.evaluate(t - h, xm, xdm, xddm);
      EXPECT_LT(((xp - xm) / (2 * h) - xd).norm(), 1e-8);
      EXPECT_LT(((xdp - xdm) / (2 * h) - xdd).norm(), 1e-7);
      EXPECT_NEAR((x.head(3) - p.centre).norm(), p.radius, 1e-14);
      EXPECT_EQ(x.tail(3), p.orientation);
      EXPECT_EQ(xd.tail(3), Eigen::Vector3d::Zero());
    }
    // The axis normal to the plane stays at the centre's.
    const int normal = plane == Plane::xy ? 2 : plane == Plane::yz ? 0 : 1;
    c.evaluate(1.3, x, xd, xdd);
    EXPECT_EQ(x(normal), p.centre(normal));
  }
  p.with_orientation = false;
  EXPECT_EQ(tmtj::CartesianCircle(p, rising).dim(), 3);
}

TEST(CartesianCircle, RejectsBadParametersNamingThem) {
  auto message = [](const tmtj::CartesianCircleParams& p) {
    try {
      tmtj::CartesianCircle c(p, tmtj::PhaseParams{});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  tmtj::CartesianCircleParams p;
  EXPECT_EQ(message(p), "accepted");
  p.radius = -0.1;
  EXPECT_NE(message(p).find("CartesianCircleParams.radius"), std::string::npos);
  p.radius = 0.1;
  p.orientation = Eigen::Vector3d(4.0, 0.0, 0.0);
  EXPECT_NE(message(p).find("orientation"), std::string::npos);
  p.orientation.setZero();
  p.centre(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(p).find("centre.y"), std::string::npos);
}

}  // namespace
