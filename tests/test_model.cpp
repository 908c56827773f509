/// \file test_model.cpp
/// The closed-form robot models: PlanarArm (fixed-base 2R) and MobileArm (2R on a sliding base).
///
/// The generic checks run for both robots, with and without a tilted gravity, at seeded random
/// states. They tie every output to something independent of it: H to the kinetic energy of the
/// links, C to the Christoffel symbols of H and the gradient of V, V to the heights of the
/// centres of mass, J and Jdot qdot to finite differences of x(q). Hand-computed values pin the
/// chapter's parameters.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/model.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "fused_multiply_add.hpp"
#include "near.hpp"

namespace tmtj {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStep = 1e-6;  // central finite-difference step

/// Gravity with both components nonzero, so every gravity term is exercised.
Eigen::Vector2d tilted_gravity() { return {2.5, -9.81}; }

/// Unequal links and off-centre masses: a swapped l1/l2 or lc1/lc2 changes the numbers.
PlanarArmParams generic_arm() {
  PlanarArmParams p;
  p.m1 = 3.7;
  p.I1 = 0.21;
  p.m2 = 2.3;
  p.I2 = 0.13;
  p.l1 = 1.1;
  p.l2 = 0.8;
  p.lc1 = 0.45;
  p.lc2 = 0.35;
  return p;
}

MobileArmParams generic_mobile() {
  MobileArmParams p;
  p.m_base = 5.5;
  p.arm = generic_arm();
  return p;
}

/// Largest absolute entry of a matrix or vector expression.
template <class Derived>
double max_abs(const Eigen::MatrixBase<Derived>& a) {
  return a.cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// An independent description of each robot: its rigid bodies, from the geometry in the headers.

/// One rigid body: mass, inertia about its centre of mass, and that centre and angle at q.
struct Body {
  double m = 0.0;
  double I = 0.0;
  std::function<Eigen::Vector2d(const VectorXd&)> com;
  std::function<double(const VectorXd&)> angle;
};

/// The two links of `arm` with the shoulder at `shoulder(q)` and joint angles q(i0), q(i0 + 1).
std::vector<Body> arm_bodies(const PlanarArmParams& arm,
                             std::function<Eigen::Vector2d(const VectorXd&)> shoulder, int i0) {
  const auto dir = [](double a) { return Eigen::Vector2d(std::cos(a), std::sin(a)); };
  Body link1{arm.m1, arm.I1,
             [=](const VectorXd& q) { return Eigen::Vector2d(shoulder(q) + arm.lc1 * dir(q(i0))); },
             [=](const VectorXd& q) { return q(i0); }};
  Body link2{arm.m2, arm.I2,
             [=](const VectorXd& q) {
               return Eigen::Vector2d(shoulder(q) + arm.l1 * dir(q(i0)) +
                                      arm.lc2 * dir(q(i0) + q(i0 + 1)));
             },
             [=](const VectorXd& q) { return q(i0) + q(i0 + 1); }};
  return {link1, link2};
}

// ---------------------------------------------------------------------------------------------
// The four generic cases.

struct RobotCase {
  std::string name;
  bool mobile = false;
  bool gravity = false;
};

/// Failure messages name the case rather than dumping its bytes.
void PrintTo(const RobotCase& c, std::ostream* os) { *os << c.name; }

Eigen::Vector2d case_gravity(const RobotCase& c) {
  return c.gravity ? tilted_gravity() : Eigen::Vector2d::Zero();
}

std::unique_ptr<Model> make_model(const RobotCase& c) {
  if (c.mobile) {
    MobileArmParams p = generic_mobile();
    p.gravity = case_gravity(c);
    return std::make_unique<MobileArm>(p);
  }
  PlanarArmParams p = generic_arm();
  p.gravity = case_gravity(c);
  return std::make_unique<PlanarArm>(p);
}

std::vector<Body> make_bodies(const RobotCase& c) {
  if (!c.mobile) {
    const auto origin = [](const VectorXd&) { return Eigen::Vector2d(0.0, 0.0); };
    return arm_bodies(generic_arm(), origin, 0);
  }
  // The base translates only; the shoulder rides on it at (q1, 0).
  const MobileArmParams p = generic_mobile();
  const auto base = [](const VectorXd& q) { return Eigen::Vector2d(q(0), 0.0); };
  std::vector<Body> b{Body{p.m_base, 0.0, base, [](const VectorXd&) { return 0.0; }}};
  for (Body& link : arm_bodies(p.arm, base, 1)) b.push_back(link);
  return b;
}

/// q: revolute joints in [-pi, pi], the base in [-2, 2] m; qdot in [-3, 3].
struct State {
  VectorXd q;
  VectorXd qdot;
};

State random_state(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> base(-2.0, 2.0);
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  State s{VectorXd(model.dof()), VectorXd(model.dof())};
  for (Eigen::Index i = 0; i < model.dof(); ++i) {
    s.q(i) = model.joint_is_prismatic(i) ? base(rng) : angle(rng);
    s.qdot(i) = rate(rng);
  }
  return s;
}

MatrixXd inertia_at(const Model& model, const VectorXd& q) {
  ModelData d = model.make_data();
  model.dynamics(q, VectorXd::Zero(model.dof()), d);
  return d.H;
}

VectorXd bias_at(const Model& model, const VectorXd& q, const VectorXd& qdot) {
  ModelData d = model.make_data();
  model.dynamics(q, qdot, d);
  return d.C;
}

VectorXd task_at(const Model& model, const VectorXd& q) {
  ModelData d = model.make_data();
  model.kinematics(q, d);
  return d.x;
}

MatrixXd jacobian_at(const Model& model, const VectorXd& q) {
  ModelData d = model.make_data();
  model.kinematics(q, d);
  return d.J;
}

class ModelProperties : public ::testing::TestWithParam<RobotCase> {
 protected:
  void SetUp() override {
    model_ = make_model(GetParam());
    rng_.seed(GetParam().mobile ? 1234u : 5678u);
  }
  const Model& model() const { return *model_; }

  std::unique_ptr<Model> model_;
  std::mt19937 rng_;
};

TEST_P(ModelProperties, InertiaIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < 200; ++trial) {
    const State s = random_state(model(), rng_);
    const MatrixXd H = inertia_at(model(), s.q);
    EXPECT_LE(max_abs(H - H.transpose()), 1e-14) << "q = " << s.q.transpose();
    EXPECT_EQ(Eigen::LLT<MatrixXd>(H).info(), Eigen::Success) << "q = " << s.q.transpose();
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(H, Eigen::EigenvaluesOnly);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "q = " << s.q.transpose();
  }
}

TEST_P(ModelProperties, InertiaMatchesLinkKineticEnergy) {
  // 0.5 qdot^T H qdot = sum over bodies of 0.5 m |v_c|^2 + 0.5 I w^2, with the body velocities
  // by central differences of their positions and angles along q + qdot t.
  const std::vector<Body> bodies = make_bodies(GetParam());
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    const VectorXd qp = s.q + kStep * s.qdot;
    const VectorXd qm = s.q - kStep * s.qdot;
    double t_bodies = 0.0;
    for (const Body& b : bodies) {
      const Eigen::Vector2d v = (b.com(qp) - b.com(qm)) / (2.0 * kStep);
      const double w = (b.angle(qp) - b.angle(qm)) / (2.0 * kStep);
      t_bodies += 0.5 * b.m * v.squaredNorm() + 0.5 * b.I * w * w;
    }
    const double t_model = 0.5 * s.qdot.dot(inertia_at(model(), s.q) * s.qdot);
    EXPECT_NEAR(t_model, t_bodies, 1e-7) << "q = " << s.q.transpose();
  }
}

TEST_P(ModelProperties, PotentialEnergyMatchesCentreOfMassHeights) {
  // V = -sum m g . p_c
  const std::vector<Body> bodies = make_bodies(GetParam());
  const Eigen::Vector2d g = case_gravity(GetParam());
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    double v = 0.0;
    for (const Body& b : bodies) v -= b.m * g.dot(b.com(s.q));
    EXPECT_NEAR(model().potential_energy(s.q), v, 1e-12) << "q = " << s.q.transpose();
  }
}

TEST_P(ModelProperties, BiasMatchesChristoffelSymbolsOfInertia) {
  // C_i(q, qdot) - G_i = sum_jk (dH_ij/dq_k - 0.5 dH_jk/dq_i) qdot_j qdot_k, G = C(q, 0)
  const Eigen::Index n = model().dof();
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    std::vector<MatrixXd> dH(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) {
      const VectorXd e = VectorXd::Unit(n, k) * kStep;
      dH[static_cast<std::size_t>(k)] =
          (inertia_at(model(), s.q + e) - inertia_at(model(), s.q - e)) / (2.0 * kStep);
    }
    const auto dHdq = [&](Eigen::Index i, Eigen::Index j, Eigen::Index k) {
      return dH[static_cast<std::size_t>(k)](i, j);
    };
    VectorXd christoffel = VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index k = 0; k < n; ++k)
          christoffel(i) += (dHdq(i, j, k) - 0.5 * dHdq(j, k, i)) * s.qdot(j) * s.qdot(k);
    const VectorXd coriolis =
        bias_at(model(), s.q, s.qdot) - bias_at(model(), s.q, VectorXd::Zero(n));
    EXPECT_LE(max_abs(coriolis - christoffel), 1e-7)
        << "q = " << s.q.transpose() << "\nqdot = " << s.qdot.transpose()
        << "\nC - G = " << coriolis.transpose() << "\nChristoffel = " << christoffel.transpose();
  }
}

TEST_P(ModelProperties, GravityIsGradientOfPotentialEnergy) {
  const Eigen::Index n = model().dof();
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    VectorXd grad(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const VectorXd e = VectorXd::Unit(n, k) * kStep;
      grad(k) = (model().potential_energy(s.q + e) - model().potential_energy(s.q - e)) /
                (2.0 * kStep);
    }
    const VectorXd G = bias_at(model(), s.q, VectorXd::Zero(n));
    EXPECT_LE(max_abs(G - grad), 1e-7)
        << "q = " << s.q.transpose() << "\nG = " << G.transpose()
        << "\ndV/dq = " << grad.transpose();
  }
  if (!GetParam().gravity) {
    const State s = random_state(model(), rng_);
    EXPECT_EQ(model().potential_energy(s.q), 0.0);
    EXPECT_EQ(max_abs(bias_at(model(), s.q, VectorXd::Zero(n))), 0.0);
  }
}

TEST_P(ModelProperties, JacobianMatchesFiniteDifferences) {
  const Eigen::Index n = model().dof();
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    MatrixXd fd(model().task_dim(), n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const VectorXd e = VectorXd::Unit(n, k) * kStep;
      fd.col(k) = (task_at(model(), s.q + e) - task_at(model(), s.q - e)) / (2.0 * kStep);
    }
    EXPECT_LE(max_abs(jacobian_at(model(), s.q) - fd), 1e-8) << "q = " << s.q.transpose();
  }
}

TEST_P(ModelProperties, JdotQdotMatchesFiniteDifferences) {
  // Jdot qdot = d/dt J(q + qdot t) qdot at t = 0
  for (int trial = 0; trial < 100; ++trial) {
    const State s = random_state(model(), rng_);
    const VectorXd fd = (jacobian_at(model(), s.q + kStep * s.qdot) -
                         jacobian_at(model(), s.q - kStep * s.qdot)) *
                        s.qdot / (2.0 * kStep);
    ModelData d = model().make_data();
    model().jdot_qdot(s.q, s.qdot, d);
    EXPECT_LE(max_abs(d.jdot_qdot - fd), 1e-8)
        << "q = " << s.q.transpose() << "\nqdot = " << s.qdot.transpose();
  }
}

// all_terms() (overridden by PlanarArm and MobileArm to share one set of sines and cosines)
// writes what kinematics(), jdot_qdot() and dynamics() write, bit for bit: MB's closed loop
// calls it in their place. Where the build may fuse multiply-adds (fused_multiply_add.hpp),
// the two paths are inlined differently and may fuse different products, so there they agree
// to 1e-14 of max(1, |value|) instead (the terms are sums of a few products of size ~10).
TEST_P(ModelProperties, AllTermsHasTheBitsOfTheSeparateCalls) {
  const double tol = test::fused_or(1e-14);  // 0, bit for bit, without FMA
  ModelData all = model().make_data();
  ModelData each = model().make_data();
  for (int trial = 0; trial < 200; ++trial) {
    const State s = random_state(model(), rng_);
    all.x.setConstant(kNaN);
    all.J.setConstant(kNaN);
    all.jdot_qdot.setConstant(kNaN);
    all.H.setConstant(kNaN);
    all.C.setConstant(kNaN);
    model().all_terms(s.q, s.qdot, all);
    model().kinematics(s.q, each);
    model().jdot_qdot(s.q, s.qdot, each);
    model().dynamics(s.q, s.qdot, each);
    EXPECT_TRUE(test::near(all.x, each.x, tol)) << "x, q = " << s.q.transpose();
    EXPECT_TRUE(test::near(all.J, each.J, tol)) << "J, q = " << s.q.transpose();
    EXPECT_TRUE(test::near(all.jdot_qdot, each.jdot_qdot, tol)) << "jdot_qdot, q = " << s.q.transpose();
    EXPECT_TRUE(test::near(all.H, each.H, tol)) << "H, q = " << s.q.transpose();
    EXPECT_TRUE(test::near(all.C, each.C, tol)) << "C, q = " << s.q.transpose();
  }
}

// The per-state calls take their sines and cosines through data's anchor and move it to q when
// q has left its range (Model::kinematics()). Along a loop's path (q advancing by 0.01 qdot per
// call, |qdot| 1.5-2.5 rad/s: an anchor move every few calls), a data kept from call to call
// stays within rounding of a fresh data's terms (libm's sines and cosines) at every call; the
// anchor lags q at most calls (the series, not libm, served them) and moves many times; and
// all_terms() on one kept data has the bits of the three separate calls on another.
TEST_P(ModelProperties, PerStateCallsFollowTheirAnchorWithinRounding) {
  const double tol = 1e-14;  // of max(1, |value|); the sines and cosines are within 2^-52
  const double same = test::fused_or(1e-14);  // 0, bit for bit, without FMA
  ModelData all = model().make_data();
  ModelData each = model().make_data();
  VectorXd q = random_state(model(), rng_).q;
  VectorXd qdot(model().dof());
  for (Eigen::Index i = 0; i < qdot.size(); ++i) qdot(i) = (i % 2 == 0 ? 1.0 : -1.0) * (1.5 + 0.5 * i);
  int lagging = 0, moves = 0, revolute_calls = 0;
  for (int k = 0; k < 400; ++k, q += 0.01 * qdot) {
    const VectorXd anchor_before = all.anchor_q;
    ModelData fresh = model().make_data();
    model().all_terms(q, qdot, fresh);
    model().all_terms(q, qdot, all);
    model().kinematics(q, each);
    model().jdot_qdot(q, qdot, each);
    model().dynamics(q, qdot, each);
    EXPECT_TRUE(test::near(all.x, fresh.x, tol)) << "x, k = " << k;
    EXPECT_TRUE(test::near(all.J, fresh.J, tol)) << "J, k = " << k;
    EXPECT_TRUE(test::near(all.jdot_qdot, fresh.jdot_qdot, tol)) << "jdot_qdot, k = " << k;
    EXPECT_TRUE(test::near(all.H, fresh.H, tol)) << "H, k = " << k;
    EXPECT_TRUE(test::near(all.C, fresh.C, tol)) << "C, k = " << k;
    EXPECT_TRUE(test::near(all.x, each.x, same) && test::near(all.J, each.J, same) &&
                test::near(all.jdot_qdot, each.jdot_qdot, same) && test::near(all.H, each.H, same) &&
                test::near(all.C, each.C, same))
        << "all_terms() against the separate calls, k = " << k;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (model().joint_is_prismatic(i)) continue;
      ++revolute_calls;
      if (all.anchor_q(i) != q(i)) ++lagging;
      if (!(all.anchor_q(i) == anchor_before(i))) ++moves;
      EXPECT_LE(std::abs(all.anchor_q(i) - q(i)), kMaxAngleIncrement) << "joint " << i << ", k = " << k;
    }
  }
  EXPECT_GT(lagging, revolute_calls / 2) << "the series served most calls";
  EXPECT_GT(moves, revolute_calls / 8) << "the anchor followed q";
}

// The closed-form forward dynamics (PlanarArm, MobileArm override Model::forward_dynamics)
// against the equation of motion itself: H qddot + C = tau, with H and C from dynamics().
TEST_P(ModelProperties, ForwardDynamicsSolvesTheEquationOfMotion) {
  std::uniform_real_distribution<double> torque(-50.0, 50.0);
  ModelData d = model().make_data();
  for (int trial = 0; trial < 200; ++trial) {
    const State s = random_state(model(), rng_);
    VectorXd tau(model().dof());
    for (Eigen::Index i = 0; i < tau.size(); ++i) tau(i) = torque(rng_);
    VectorXd qddot = VectorXd::Constant(model().dof(), kNaN);
    model().forward_dynamics(s.q, s.qdot, tau, d, qddot);
    const MatrixXd H = inertia_at(model(), s.q);
    const VectorXd C = bias_at(model(), s.q, s.qdot);
    const VectorXd residual = H * qddot + C - tau;
    EXPECT_LE(residual.cwiseAbs().maxCoeff(), 1e-12 * (1.0 + tau.cwiseAbs().maxCoeff() + C.cwiseAbs().maxCoeff()))
        << "q = " << s.q.transpose() << ", qdot = " << s.qdot.transpose();
  }
}

// The override agrees with the interface's default (dynamics() then a Cholesky solve), which
// every other model (MujocoModel) uses.
TEST_P(ModelProperties, ForwardDynamicsMatchesTheCholeskyDefault) {
  struct ViaDefault : Model {
    const Model& m;
    explicit ViaDefault(const Model& model) : m(model) {}
    std::string_view name() const noexcept override { return "via_default"; }
    Eigen::Index dof() const noexcept override { return m.dof(); }
    Eigen::Index task_dim() const noexcept override { return m.task_dim(); }
    Eigen::Index position_dim() const noexcept override { return m.position_dim(); }
    std::vector<std::string> joint_names() const override { return m.joint_names(); }
    std::vector<std::string> task_names() const override { return m.task_names(); }
    bool joint_is_prismatic(Eigen::Index i) const noexcept override { return m.joint_is_prismatic(i); }
    void kinematics(const ConstVec& q, ModelData& d) const noexcept override { m.kinematics(q, d); }
    void jdot_qdot(const ConstVec& q, const ConstVec& qd, ModelData& d) const noexcept override {
      m.jdot_qdot(q, qd, d);
    }
    void dynamics(const ConstVec& q, const ConstVec& qd, ModelData& d) const noexcept override {
      m.dynamics(q, qd, d);
    }
    double potential_energy(const ConstVec& q) const noexcept override { return m.potential_energy(q); }
  };
  const ViaDefault reference(model());
  ModelData d = model().make_data();
  ModelData d_ref = reference.make_data();
  std::uniform_real_distribution<double> torque(-50.0, 50.0);
  for (int trial = 0; trial < 200; ++trial) {
    const State s = random_state(model(), rng_);
    VectorXd tau(model().dof());
    for (Eigen::Index i = 0; i < tau.size(); ++i) tau(i) = torque(rng_);
    VectorXd a(model().dof()), a_ref(model().dof());
    model().forward_dynamics(s.q, s.qdot, tau, d, a);
    reference.forward_dynamics(s.q, s.qdot, tau, d_ref, a_ref);
    EXPECT_LE(max_abs(a - a_ref), 1e-12 * (1.0 + a_ref.cwiseAbs().maxCoeff()))
        << "q = " << s.q.transpose() << ", qdot = " << s.qdot.transpose();
  }
}

// Model::anchor_trig: forward dynamics at configurations near the anchor (an RK4 step's
// stages) forms its sines and cosines by angle addition. At the anchor itself it has the
// bits of the call without an anchor; near it, the same accelerations to rounding; beyond
// the series' range (1/16 rad), and with a ModelData that has no anchor fields, the bits of
// the call without an anchor again.
TEST_P(ModelProperties, ForwardDynamicsNearItsTrigAnchor) {
  std::uniform_real_distribution<double> torque(-50.0, 50.0);
  std::uniform_real_distribution<double> step(-kMaxAngleIncrement, kMaxAngleIncrement);
  const Eigen::Index n = model().dof();
  ModelData plain = model().make_data();
  ModelData anchored = model().make_data();
  ModelData bare;  // no anchor fields at all
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const State s = random_state(model(), rng_);
    VectorXd tau(n);
    for (Eigen::Index i = 0; i < n; ++i) tau(i) = torque(rng_);
    model().anchor_trig(s.q, anchored);
    VectorXd a(n), a_ref(n), a_bare(n);
    model().forward_dynamics(s.q, s.qdot, tau, anchored, a);
    model().forward_dynamics(s.q, s.qdot, tau, plain, a_ref);
    model().forward_dynamics(s.q, s.qdot, tau, bare, a_bare);
    EXPECT_TRUE((a.array() == a_ref.array()).all()) << "at the anchor, q = " << s.q.transpose();
    EXPECT_TRUE((a_bare.array() == a_ref.array()).all()) << "without anchor fields, q = " << s.q.transpose();

    VectorXd near = s.q, far = s.q;
    for (Eigen::Index i = 0; i < n; ++i) {
      near(i) += step(rng_);
      far(i) += 0.5;
    }
    model().forward_dynamics(near, s.qdot, tau, anchored, a);
    model().forward_dynamics(near, s.qdot, tau, plain, a_ref);
    const double scale = 1.0 + a_ref.cwiseAbs().maxCoeff();
    worst = std::max(worst, max_abs(a - a_ref) / scale);
    EXPECT_LE(max_abs(a - a_ref), 1e-13 * scale) << "near the anchor, q = " << near.transpose();
    model().forward_dynamics(far, s.qdot, tau, anchored, a);
    model().forward_dynamics(far, s.qdot, tau, plain, a_ref);
    EXPECT_TRUE((a.array() == a_ref.array()).all()) << "beyond the series' range, q = " << far.transpose();
  }
  RecordProperty("worst_relative_difference_in_2^-53", std::to_string(worst / std::ldexp(1.0, -53)));
}

TEST_P(ModelProperties, MakeDataSizesEveryField) {
  const Eigen::Index n = model().dof();
  const Eigen::Index m = model().task_dim();
  const ModelData d = model().make_data();
  EXPECT_EQ(d.x.size(), m);
  EXPECT_EQ(d.J.rows(), m);
  EXPECT_EQ(d.J.cols(), n);
  EXPECT_EQ(d.jdot_qdot.size(), m);
  EXPECT_EQ(d.H.rows(), n);
  EXPECT_EQ(d.H.cols(), n);
  EXPECT_EQ(d.C.size(), n);
  EXPECT_EQ(d.anchor_q.size(), n);
  EXPECT_EQ(d.anchor_sin.size(), n);
  EXPECT_EQ(d.anchor_cos.size(), n);
  EXPECT_TRUE(d.anchor_q.array().isNaN().all());  // no anchor until anchor_trig()
  EXPECT_FALSE(d.scratch);
  EXPECT_EQ(static_cast<Eigen::Index>(model().joint_names().size()), n);
  EXPECT_EQ(static_cast<Eigen::Index>(model().task_names().size()), m);
}

INSTANTIATE_TEST_SUITE_P(Robots, ModelProperties,
                         ::testing::Values(RobotCase{"PlanarArm", false, false},
                                           RobotCase{"PlanarArmGravity", false, true},
                                           RobotCase{"MobileArm", true, false},
                                           RobotCase{"MobileArmGravity", true, true}),
                         [](const ::testing::TestParamInfo<RobotCase>& param_info) {
                           return param_info.param.name;
                         });

// ---------------------------------------------------------------------------------------------
// Invalid parameters.

/// `p` is rejected both by validate() and by the robot's constructor, naming `field`.
template <class Robot, class Params>
void expect_rejected(const Params& p, const std::string& field) {
  EXPECT_THROW(p.validate(), std::invalid_argument) << field;
  try {
    const Robot robot(p);
    ADD_FAILURE() << "accepted an invalid " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message \"" << e.what() << "\" does not name " << field;
  }
}

/// The message of the std::invalid_argument that p.validate() throws, or "" if it throws none.
template <class Params>
std::string rejection(const Params& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// Every way to break one field of a PlanarArmParams, with the field's name.
std::vector<std::pair<std::function<void(PlanarArmParams&)>, std::string>> broken_arms() {
  std::vector<std::pair<std::function<void(PlanarArmParams&)>, std::string>> cases;
  for (const double bad : {-1.0, 0.0, kNaN, kInf}) {
    cases.emplace_back([=](PlanarArmParams& p) { p.m1 = bad; }, "m1");
    cases.emplace_back([=](PlanarArmParams& p) { p.m2 = bad; }, "m2");
    cases.emplace_back([=](PlanarArmParams& p) { p.l1 = bad; }, "l1");
    cases.emplace_back([=](PlanarArmParams& p) { p.l2 = bad; }, "l2");
  }
  for (const double bad : {-0.1, kNaN, kInf}) {
    cases.emplace_back([=](PlanarArmParams& p) { p.I1 = bad; }, "I1");
    cases.emplace_back([=](PlanarArmParams& p) { p.I2 = bad; }, "I2");
  }
  // lc must lie on its link: 0 <= lc <= l (l = 1 by default)
  for (const double bad : {-0.1, 1.1, kNaN, kInf}) {
    cases.emplace_back([=](PlanarArmParams& p) { p.lc1 = bad; }, "lc1");
    cases.emplace_back([=](PlanarArmParams& p) { p.lc2 = bad; }, "lc2");
  }
  // lc2 = 0.5 fits l2 = 1 but not a shortened l2 = 0.4
  cases.emplace_back([](PlanarArmParams& p) { p.l2 = 0.4; }, "lc2");
  return cases;
}

// angle_increment.hpp: sin and cos of q near an anchor q_a by angle addition and a series.
TEST(SinCosNear, WithinTwoToTheMinus52OfLibmOverTheSeriesRange) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> anchor(-20.0, 20.0);
  std::uniform_real_distribution<double> step(-kMaxAngleIncrement, kMaxAngleIncrement);
  double worst = 0.0;
  for (int trial = 0; trial < 200000; ++trial) {
    const double qa = anchor(rng);
    // Every fourth trial at the ends of the range, where the series' truncation is largest.
    const double d = trial % 4 == 0 ? (trial % 8 == 0 ? kMaxAngleIncrement : -kMaxAngleIncrement)
                                     : step(rng);
    const double q = qa + d;
    const SinCos r = sincos_near(q, qa, std::sin(qa), std::cos(qa));
    worst = std::max({worst, std::abs(r.s - std::sin(q)), std::abs(r.c - std::cos(q))});
  }
  EXPECT_LE(worst, std::ldexp(1.0, -52));
  RecordProperty("worst_absolute_difference_in_2^-53", std::to_string(worst / std::ldexp(1.0, -53)));
}

TEST(SinCosNear, AnchorBitsAtZeroIncrementAndLibmOutsideTheRange) {
  for (double qa : {-7.5, -1.0, 0.3, 2.0, 13.0}) {
    const double sa = std::sin(qa), ca = std::cos(qa);
    const SinCos at = sincos_near(qa, qa, sa, ca);
    EXPECT_EQ(at.s, sa);
    EXPECT_EQ(at.c, ca);
    for (double d : {0.0625000001, -0.07, 0.5, 3.0}) {
      const SinCos out = sincos_near(qa + d, qa, sa, ca);
      EXPECT_EQ(out.s, std::sin(qa + d)) << qa << " + " << d;
      EXPECT_EQ(out.c, std::cos(qa + d)) << qa << " + " << d;
    }
  }
  // No anchor (NaN) and non-finite q: libm's values (NaN for an infinite q).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SinCos none = sincos_near(0.4, nan, 0.0, 1.0);
  EXPECT_EQ(none.s, std::sin(0.4));
  EXPECT_EQ(none.c, std::cos(0.4));
  EXPECT_TRUE(std::isnan(sincos_near(std::numeric_limits<double>::infinity(), 1.0, 0.8, 0.5).s));
  EXPECT_TRUE(std::isnan(sincos_near(nan, 1.0, 0.8, 0.5).c));
}

TEST(PlanarArmParamsTest, RejectsEachInvalidField) {
  for (const auto& [breaks, field] : broken_arms()) {
    PlanarArmParams p;
    breaks(p);
    expect_rejected<PlanarArm>(p, "PlanarArmParams." + field);
  }
  for (const double bad : {kNaN, kInf, -kInf}) {
    PlanarArmParams p;
    p.gravity.x() = bad;
    expect_rejected<PlanarArm>(p, "PlanarArmParams.gravity");
    p.gravity = Eigen::Vector2d(0.0, bad);
    expect_rejected<PlanarArm>(p, "PlanarArmParams.gravity");
  }
}

TEST(PlanarArmParamsTest, MessageGivesFieldValueAndRange) {
  PlanarArmParams p;
  p.m1 = -1.0;
  EXPECT_EQ(rejection(p), "PlanarArmParams.m1 = -1: must be > 0 and finite");
  p = PlanarArmParams{};
  p.I2 = -0.5;
  EXPECT_EQ(rejection(p), "PlanarArmParams.I2 = -0.5: must be >= 0 and finite");
  p = PlanarArmParams{};
  p.lc2 = 1.5;
  EXPECT_EQ(rejection(p), "PlanarArmParams.lc2 = 1.5: must be in [0, l2 = 1]");
  p = PlanarArmParams{};
  p.gravity.y() = kNaN;
  EXPECT_EQ(rejection(p), "PlanarArmParams.gravity.y = nan: must be finite");
}

TEST(PlanarArmParamsTest, AcceptsDefaultsAndBoundaryValues) {
  EXPECT_NO_THROW(PlanarArmParams{}.validate());
  EXPECT_NO_THROW(generic_arm().validate());
  PlanarArmParams p;
  p.I1 = 0.0;    // point masses
  p.I2 = 0.0;
  p.lc1 = 0.0;   // mass at the joint
  p.lc2 = p.l2;  // mass at the tip
  p.gravity = tilted_gravity();
  EXPECT_NO_THROW(PlanarArm{p});
}

TEST(MobileArmParamsTest, RejectsEachInvalidField) {
  for (const double bad : {-1.0, 0.0, kNaN, kInf}) {
    MobileArmParams p;
    p.m_base = bad;
    expect_rejected<MobileArm>(p, "MobileArmParams.m_base");
  }
  for (const double bad : {kNaN, kInf}) {
    MobileArmParams p;
    p.gravity.x() = bad;
    expect_rejected<MobileArm>(p, "MobileArmParams.gravity");
    p.gravity = Eigen::Vector2d(0.0, bad);
    expect_rejected<MobileArm>(p, "MobileArmParams.gravity");
  }
  for (const auto& [breaks, field] : broken_arms()) {
    MobileArmParams p;
    breaks(p.arm);
    expect_rejected<MobileArm>(p, "MobileArmParams.arm." + field);
  }
}

TEST(MobileArmParamsTest, MessageGivesFieldValueAndRange) {
  MobileArmParams p;
  p.m_base = 0.0;
  EXPECT_EQ(rejection(p), "MobileArmParams.m_base = 0: must be > 0 and finite");
  p = MobileArmParams{};
  p.arm.lc1 = -0.25;
  EXPECT_EQ(rejection(p), "MobileArmParams.arm.lc1 = -0.25: must be in [0, l1 = 1]");
  p = MobileArmParams{};
  p.gravity.x() = kInf;
  EXPECT_EQ(rejection(p), "MobileArmParams.gravity.x = inf: must be finite");
}

TEST(MobileArmParamsTest, IgnoresTheArmsGravity) {
  // arm.gravity is documented as ignored: it is neither validated nor used.
  MobileArmParams p = generic_mobile();
  p.gravity = tilted_gravity();
  MobileArmParams with_arm_gravity = p;
  with_arm_gravity.arm.gravity = Eigen::Vector2d(kNaN, 7.0);
  EXPECT_NO_THROW(with_arm_gravity.validate());
  const Eigen::Vector3d q(0.3, -1.1, 0.7);
  const Eigen::Vector3d qdot(0.5, 2.0, -1.5);
  EXPECT_EQ(mobile_arm::bias(with_arm_gravity, q, qdot), mobile_arm::bias(p, q, qdot));
  EXPECT_EQ(mobile_arm::potential_energy(with_arm_gravity, q), mobile_arm::potential_energy(p, q));
}

// ---------------------------------------------------------------------------------------------
// PlanarArm by hand.

TEST(PlanarArmTest, RightAngleElbowPose) {
  // q = (0, pi/2), l1 = l2 = 1: link 1 along x to (1, 0), link 2 straight up to (1, 1).
  // J = [[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]] = [[-1, -1], [1, 0]].
  const PlanarArmParams p;
  const Eigen::Vector2d q(0.0, kPi / 2.0);
  EXPECT_LE(max_abs(planar_arm::position(p, q) - Eigen::Vector2d(1.0, 1.0)), 1e-15);
  Eigen::Matrix2d J_hand;
  J_hand << -1.0, -1.0,
             1.0,  0.0;
  EXPECT_LE(max_abs(planar_arm::jacobian(p, q) - J_hand), 1e-15);
}

TEST(PlanarArmTest, JacobianDeterminantIsL1L2SinQ2) {
  const PlanarArmParams p = generic_arm();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2d q(angle(rng), angle(rng));
    EXPECT_NEAR(planar_arm::jacobian(p, q).determinant(), p.l1 * p.l2 * std::sin(q(1)), 1e-14)
        << "q = " << q.transpose();
  }
}

TEST(PlanarArmTest, InertiaByHandAtChapterParameters) {
  // m1 = 4, I1 = 0.333, m2 = 3, I2 = 0.3, l1 = l2 = 1, lc1 = lc2 = 0.5:
  //   H22 = I2 + m2 lc2^2 = 0.3 + 0.75 = 1.05
  //   q2 = 0:    H11 = 0.333 + 0.3 + 4 (0.25) + 3 (1 + 0.25 + 1) = 8.383,
  //              H12 = 0.3 + 3 (0.25 + 0.5) = 2.55
  //   q2 = pi/2: H11 = 0.633 + 1 + 3 (1.25) = 5.383,  H12 = 0.3 + 0.75 = 1.05
  // H does not depend on q1.
  const PlanarArmParams p;
  Eigen::Matrix2d straight;
  straight << 8.383, 2.55,
              2.55,  1.05;
  Eigen::Matrix2d bent;
  bent << 5.383, 1.05,
          1.05,  1.05;
  for (const double q1 : {0.0, 1.3, -2.9}) {
    EXPECT_LE(max_abs(planar_arm::inertia(p, Eigen::Vector2d(q1, 0.0)) - straight), 1e-14);
    EXPECT_LE(max_abs(planar_arm::inertia(p, Eigen::Vector2d(q1, kPi / 2.0)) - bent), 1e-14);
  }
}

TEST(PlanarArmTest, ConstantsByHandAtChapterParameters) {
  // H22 = I2 + m2 lc2^2 = 1.05, H11 at cos q2 = 0: 0.333 + 4 (0.25) + 3 (1) + 1.05 = 5.383,
  // the elbow coupling m2 l1 lc2 = 1.5, mA = m1 lc1 + m2 l1 = 5, mB = m2 lc2 = 1.5; the
  // mobile base adds the total mass 5 + 4 + 3 = 12.
  const planar_arm::Constants k = planar_arm::constants(PlanarArmParams{});
  EXPECT_NEAR(k.h22, 1.05, 1e-15);
  EXPECT_NEAR(k.h11_0, 5.383, 4e-15);
  EXPECT_EQ(k.elbow, 1.5);
  EXPECT_EQ(k.mA, 5.0);
  EXPECT_EQ(k.mB, 1.5);
  const mobile_arm::Constants km = mobile_arm::constants(MobileArmParams{});
  EXPECT_EQ(km.total_mass, 12.0);
  EXPECT_EQ(km.arm.h11_0, k.h11_0);
  // Other parameters, other constants: each field reads its own parameters.
  PlanarArmParams p;
  p.m1 = 2.0, p.I1 = 0.1, p.m2 = 1.5, p.I2 = 0.2, p.l1 = 0.8, p.lc1 = 0.3, p.lc2 = 0.4;
  const planar_arm::Constants k2 = planar_arm::constants(p);
  EXPECT_NEAR(k2.h22, 0.2 + 1.5 * 0.16, 1e-15);
  EXPECT_NEAR(k2.h11_0, 0.1 + 2.0 * 0.09 + 1.5 * 0.64 + k2.h22, 4e-15);
  EXPECT_NEAR(k2.elbow, 1.5 * 0.8 * 0.4, 1e-15);
  EXPECT_NEAR(k2.mA, 2.0 * 0.3 + 1.5 * 0.8, 1e-15);
  EXPECT_NEAR(k2.mB, 1.5 * 0.4, 1e-15);
}

TEST(PlanarArmTest, BiasByHandAtChapterParameters) {
  // Coriolis at q2 = pi/2, h = m2 l1 lc2 = 1.5, qdot = (1, 2):
  //   C1 = -h (2 q1d q2d + q2d^2) = -1.5 (4 + 4) = -12,  C2 = h q1d^2 = 1.5.
  // Gravity of the vertical arm held out straight, q = (0, 0), g = (0, -9.81):
  //   G1 = (m1 lc1 + m2 l1 + m2 lc2) 9.81 = 6.5 (9.81) = 63.765,  G2 = m2 lc2 9.81 = 14.715.
  PlanarArmParams p;
  const Eigen::Vector2d coriolis =
      planar_arm::bias(p, Eigen::Vector2d(0.4, kPi / 2.0), Eigen::Vector2d(1.0, 2.0));
  EXPECT_LE(max_abs(coriolis - Eigen::Vector2d(-12.0, 1.5)), 1e-14);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  const Eigen::Vector2d gravity =
      planar_arm::bias(p, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  EXPECT_LE(max_abs(gravity - Eigen::Vector2d(63.765, 14.715)), 1e-12);
  // Straight out, V = -g . (m1 p_c1 + m2 p_c2) = 0; straight up, V = 9.81 (4 (0.5) + 3 (1.5)).
  EXPECT_EQ(planar_arm::potential_energy(p, Eigen::Vector2d::Zero()), 0.0);
  EXPECT_NEAR(planar_arm::potential_energy(p, Eigen::Vector2d(kPi / 2.0, 0.0)), 63.765, 1e-12);
}

TEST(PlanarArmTest, ModelInterfaceMatchesClosedForm) {
  PlanarArmParams p = generic_arm();
  p.gravity = tilted_gravity();
  const PlanarArm arm(p);
  const Model& model = arm;
  // Bit for bit without FMA; where the build fuses multiply-adds the Model's path and the
  // free functions are inlined differently and may fuse different products
  // (fused_multiply_add.hpp), so there they agree to 1e-14 of max(1, |value|).
  const double tol = test::fused_or(1e-14);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    // A fresh data: its anchor is set at s.q, so the terms have libm's bits (model.hpp).
    ModelData d = model.make_data();
    const State s = random_state(model, rng);
    const Eigen::Vector2d q = s.q;
    const Eigen::Vector2d qdot = s.qdot;
    model.kinematics(s.q, d);
    model.jdot_qdot(s.q, s.qdot, d);
    model.dynamics(s.q, s.qdot, d);
    EXPECT_TRUE(test::near(d.x, VectorXd(planar_arm::position(p, q)), tol));
    EXPECT_TRUE(test::near(d.J, MatrixXd(planar_arm::jacobian(p, q)), tol));
    EXPECT_TRUE(test::near(d.jdot_qdot, VectorXd(planar_arm::jdot_qdot(p, q, qdot)), tol));
    EXPECT_TRUE(test::near(d.H, MatrixXd(planar_arm::inertia(p, q)), tol));
    EXPECT_TRUE(test::near(d.C, VectorXd(planar_arm::bias(p, q, qdot)), tol));
    EXPECT_EQ(model.potential_energy(s.q), planar_arm::potential_energy(p, q));
  }
}

TEST(PlanarArmTest, DescribesItself) {
  const PlanarArm arm;
  const Model& model = arm;
  EXPECT_EQ(model.name(), "planar_arm");
  EXPECT_EQ(model.dof(), 2);
  EXPECT_EQ(model.task_dim(), 2);
  EXPECT_EQ(model.position_dim(), 2);
  EXPECT_EQ(model.joint_names(), (std::vector<std::string>{"q1", "q2"}));
  EXPECT_EQ(model.task_names(), (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(model.joint_is_prismatic(0));
  EXPECT_FALSE(model.joint_is_prismatic(1));
  EXPECT_EQ(arm.params().m1, PlanarArmParams{}.m1);
}

// ---------------------------------------------------------------------------------------------
// MobileArm by hand.

TEST(MobileArmTest, StraightArmPose) {
  // q = (0.5, 0, 0), l1 = l2 = 1: the tip at (0.5 + 2, 0), pointing along x.
  // J = [[1, -l1 s2 - l2 s23, -l2 s23], [0, l1 c2 + l2 c23, l2 c23], [0, 1, 1]].
  const MobileArmParams p;
  const Eigen::Vector3d q(0.5, 0.0, 0.0);
  EXPECT_LE(max_abs(mobile_arm::position(p, q) - Eigen::Vector3d(2.5, 0.0, 0.0)), 1e-15);
  Eigen::Matrix3d J_hand;
  J_hand << 1.0, 0.0, 0.0,
            0.0, 2.0, 1.0,
            0.0, 1.0, 1.0;
  EXPECT_LE(max_abs(mobile_arm::jacobian(p, q) - J_hand), 1e-15);
}

TEST(MobileArmTest, DeterminantIsL1CosQ2AndThetaIsQ2PlusQ3) {
  const MobileArmParams p = generic_mobile();
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> base(-2.0, 2.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d q(base(rng), angle(rng), angle(rng));
    EXPECT_NEAR(mobile_arm::jacobian(p, q).determinant(), p.arm.l1 * std::cos(q(1)), 1e-14)
        << "q = " << q.transpose();
    EXPECT_EQ(mobile_arm::position(p, q)(2), q(1) + q(2));
  }
}

TEST(MobileArmTest, InertiaByHandAtChapterParameters) {
  // m_base = 5 and the chapter's arm: H11 = 5 + 4 + 3 = 12; the arm block as for PlanarArm.
  // Coupling H12 = -(mA s2 + mB s23), H13 = -mB s23 with mA = m1 lc1 + m2 l1 = 5, mB = 1.5:
  //   q = (q1, 0, 0):    H12 = H13 = 0
  //   q = (q1, pi/2, 0): H12 = -6.5, H13 = -1.5, arm block at q3 = 0 (8.383, 2.55, 1.05)
  const MobileArmParams p;
  Eigen::Matrix3d straight;
  straight << 12.0, 0.0,   0.0,
              0.0,  8.383, 2.55,
              0.0,  2.55,  1.05;
  Eigen::Matrix3d raised;
  raised << 12.0, -6.5,  -1.5,
            -6.5,  8.383, 2.55,
            -1.5,  2.55,  1.05;
  for (const double q1 : {0.0, 1.7, -1.2}) {
    EXPECT_LE(max_abs(mobile_arm::inertia(p, Eigen::Vector3d(q1, 0.0, 0.0)) - straight), 1e-14);
    EXPECT_LE(max_abs(mobile_arm::inertia(p, Eigen::Vector3d(q1, kPi / 2.0, 0.0)) - raised),
              1e-14);
  }
}

TEST(MobileArmTest, BiasByHandAtChapterParameters) {
  // Arm raised, q = (0, pi/2, 0), qdot = (0.7, 2, 1): only the base row sees the links'
  // centripetal x force -(mA c2 q2d^2 + mB c23 (q2d + q3d)^2) = 0 (c2 = c23 = 0); the arm rows:
  //   h = m2 l1 lc2 s3 = 0, so C2 = C3 = 0.
  // Arm straight, q = (0, 0, 0), same qdot: C1 = -(5 (4) + 1.5 (9)) = -33.5, C2 = C3 = 0.
  // Gravity g = (2, -9.81) straight: G1 = -M gx = -24, G2 = 6.5 (9.81), G3 = 1.5 (9.81).
  MobileArmParams p;
  const Eigen::Vector3d qdot(0.7, 2.0, 1.0);
  EXPECT_LE(max_abs(mobile_arm::bias(p, Eigen::Vector3d(0.0, kPi / 2.0, 0.0), qdot)), 1e-14);
  const Eigen::Vector3d straight = mobile_arm::bias(p, Eigen::Vector3d::Zero(), qdot);
  EXPECT_LE(max_abs(straight - Eigen::Vector3d(-33.5, 0.0, 0.0)), 1e-13);
  p.gravity = Eigen::Vector2d(2.0, -9.81);
  const Eigen::Vector3d gravity =
      mobile_arm::bias(p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_LE(max_abs(gravity - Eigen::Vector3d(-24.0, 63.765, 14.715)), 1e-12);
}

TEST(MobileArmTest, ArmRowsMatchFixedBaseArm) {
  // With the base moving at any rate, the arm's block of H and rows of C are the fixed-base
  // arm's at (q2, q3); nothing depends on the base position q1.
  MobileArmParams p = generic_mobile();
  p.gravity = tilted_gravity();
  PlanarArmParams arm = p.arm;
  arm.gravity = p.gravity;
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d q(rate(rng), angle(rng), angle(rng));
    const Eigen::Vector3d qdot(rate(rng), rate(rng), rate(rng));
    const Eigen::Vector2d qa = q.tail<2>();
    const Eigen::Vector2d qda = qdot.tail<2>();
    const Eigen::Matrix3d H = mobile_arm::inertia(p, q);
    EXPECT_LE(max_abs(H.bottomRightCorner<2, 2>() - planar_arm::inertia(arm, qa)), 1e-14);
    const Eigen::Vector3d C = mobile_arm::bias(p, q, qdot);
    EXPECT_LE(max_abs(C.tail<2>() - planar_arm::bias(arm, qa, qda)), 1e-12);
    const Eigen::Vector3d shifted(q(0) + 1.5, q(1), q(2));
    EXPECT_EQ(mobile_arm::inertia(p, shifted), H);
    EXPECT_EQ(mobile_arm::bias(p, shifted, qdot), C);
  }
}

TEST(MobileArmTest, ModelInterfaceMatchesClosedForm) {
  MobileArmParams p = generic_mobile();
  p.gravity = tilted_gravity();
  const MobileArm robot(p);
  const Model& model = robot;
  const double tol = test::fused_or(1e-14);  // 0 without FMA, as above
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    ModelData d = model.make_data();  // fresh: libm's bits, as above
    const State s = random_state(model, rng);
    const Eigen::Vector3d q = s.q;
    const Eigen::Vector3d qdot = s.qdot;
    model.kinematics(s.q, d);
    model.jdot_qdot(s.q, s.qdot, d);
    model.dynamics(s.q, s.qdot, d);
    EXPECT_TRUE(test::near(d.x, VectorXd(mobile_arm::position(p, q)), tol));
    EXPECT_TRUE(test::near(d.J, MatrixXd(mobile_arm::jacobian(p, q)), tol));
    EXPECT_TRUE(test::near(d.jdot_qdot, VectorXd(mobile_arm::jdot_qdot(p, q, qdot)), tol));
    EXPECT_TRUE(test::near(d.H, MatrixXd(mobile_arm::inertia(p, q)), tol));
    EXPECT_TRUE(test::near(d.C, VectorXd(mobile_arm::bias(p, q, qdot)), tol));
    EXPECT_EQ(model.potential_energy(s.q), mobile_arm::potential_energy(p, q));
  }
}

TEST(MobileArmTest, DescribesItself) {
  const MobileArm robot;
  const Model& model = robot;
  EXPECT_EQ(model.name(), "mobile_arm");
  EXPECT_EQ(model.dof(), 3);
  EXPECT_EQ(model.task_dim(), 3);
  EXPECT_EQ(model.position_dim(), 2);
  EXPECT_EQ(model.joint_names(), (std::vector<std::string>{"q1", "q2", "q3"}));
  EXPECT_EQ(model.task_names(), (std::vector<std::string>{"x", "y", "theta"}));
  EXPECT_TRUE(model.joint_is_prismatic(0));
  EXPECT_FALSE(model.joint_is_prismatic(1));
  EXPECT_FALSE(model.joint_is_prismatic(2));
  EXPECT_EQ(robot.params().m_base, MobileArmParams{}.m_base);
}

}  // namespace
}  // namespace tmtj
