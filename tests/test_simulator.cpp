// The closed loop (simulator.hpp): the plant and its RK4 integration (energy conservation,
// order of convergence, sub-steps), the MB law on the exact model (xddot = u), the chapter's
// fixed-base and mobile-base loops with every law (log layout and consistency, replay of the
// law from the log, disturbance, noise, saturation, energy), seeding, divergence handling
// and configuration validation.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tmtj/control/controller.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/rk4.hpp"
#include "tmtj/sim/simulator.hpp"
#include "tmtj/sim/trajectory.hpp"

namespace {

using Eigen::Index;
using tmtj::Controller;
using tmtj::DivergenceReason;
using tmtj::LawKind;
using tmtj::MbLaw;
using tmtj::MtjLaw;
using tmtj::SimConfig;
using tmtj::SimLog;
using tmtj::SimResult;
using tmtj::Status;
using tmtj::TjLaw;
using tmtj::TmtjLaw;
using Kind = tmtj::ActuatorDisturbance::Kind;

constexpr LawKind kAllLaws[] = {LawKind::tj, LawKind::mtj, LawKind::tmtj, LawKind::mb};

// ---------------------------------------------------------------------------------------------
// The chapter's setups (docs: interpretations.md, "Robots").

struct Rig {
  std::unique_ptr<tmtj::Model> model;
  std::unique_ptr<tmtj::Trajectory> trajectory;
  Eigen::VectorXd q0, qdot0;
};

Rig fixed_base(const tmtj::PlanarArmParams& params = {}) {
  Rig s;
  s.model = std::make_unique<tmtj::PlanarArm>(params);
  tmtj::PhaseParams w1;  // constant, w = 1 rad/s
  s.trajectory = std::make_unique<tmtj::PerturbedCircle>(tmtj::PerturbedCircleParams{}, w1);
  s.q0 = Eigen::Vector2d(0.03, std::numbers::pi / 2);
  s.qdot0 = Eigen::Vector2d(1.5, -1.0);
  return s;
}

Rig mobile_base(const tmtj::MobileArmParams& params = {}) {
  Rig s;
  s.model = std::make_unique<tmtj::MobileArm>(params);
  s.trajectory = std::make_unique<tmtj::Ellipse>(tmtj::EllipseParams{}, tmtj::PhaseParams{});
  s.q0 = Eigen::Vector3d(1.0 + 0.03, -0.403599 + 0.03, std::numbers::pi - 0.03);
  s.qdot0 = Eigen::Vector3d(0.5, -0.5, 0.5);
  return s;
}

Controller chapter_controller(LawKind kind, Index n, Index m, double kp_value = 30.0,
                              double kd_value = 60.0) {
  const Eigen::MatrixXd kp = kp_value * Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd kd = kd_value * Eigen::MatrixXd::Identity(m, m);
  switch (kind) {
    case LawKind::tj: return Controller(TjLaw<>({kp, kd}, n));
    case LawKind::mtj: {
      Eigen::VectorXd emax = Eigen::VectorXd::Ones(m), edmax = Eigen::VectorXd::Constant(m, 10.0);
      if (m == 3) {
        emax << 1, 1, 3;
        edmax << 10, 10, 30;
      }
      return Controller(MtjLaw<>({kp, kd, emax, edmax}, n));
    }
    case LawKind::tmtj: {
      TmtjLaw<>::Params p;
      p.kp = kp;
      p.kd = kd;  // r = s = 1.5, Butterworth 5 Hz at dt = 10 ms: the defaults
      return Controller(TmtjLaw<>(p, n));
    }
    case LawKind::mb: {
      MbLaw<>::Params p;
      p.kp = kp;
      p.kd = kd;
      return Controller(MbLaw<>(p, n));
    }
  }
  throw std::logic_error("unknown law");
}

SimResult run(const Rig& s, Controller& c, const SimConfig& cfg) {
  return tmtj::simulate(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0);
}

SimResult run(const Rig& s, LawKind kind, const SimConfig& cfg) {
  Controller c = chapter_controller(kind, s.model->dof(), s.model->task_dim());
  return run(s, c, cfg);
}

/// Largest |a - b| over the first `cols` columns.
double max_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Index cols) {
  return (a.leftCols(cols) - b.leftCols(cols)).cwiseAbs().maxCoeff();
}

bool bit_identical(const SimLog& a, const SimLog& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() && (x.array() == y.array()).all();
  };
  return a.samples == b.samples && same(a.t, b.t) && same(a.q, b.q) && same(a.qdot, b.qdot) &&
         same(a.qdot_meas, b.qdot_meas) && same(a.x, b.x) && same(a.x_des, b.x_des) &&
         same(a.e, b.e) && same(a.Q_cmd, b.Q_cmd) && same(a.Q_applied, b.Q_applied) &&
         same(a.F, b.F) && same(a.Kt, b.Kt) && same(a.energy, b.energy) && a.status == b.status;
}

/// Root-mean-square end-effector position error over samples with t >= t_from.
double rms_position_error(const SimLog& log, Index position_dim, double t_from) {
  double sum = 0.0;
  Index count = 0;
  for (Index k = 0; k < log.samples; ++k) {
    if (log.t(k) < t_from - 1e-9) continue;
    sum += log.e.col(k).head(position_dim).squaredNorm();
    ++count;
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : std::nan("");
}

// =============================================================================================
// The plant alone: Q = 0.
//
// How the torque is made zero: the Simulation is given SimConfig.saturation with a limit of
// 1e-300 on every joint, so whatever the law commands, the applied torque is |Q_a| <= 1e-300.
// That drives the library's own plant (its dynamics call, Cholesky solve, RK4 and energy
// state) rather than a copy of it; the 1e-300 N m cannot change any double of the state
// (qddot = H^-1 (Q_a - C) with |C| >> 1e-284 rounds to -H^-1 C, and where C = 0 the change is
// ~1e-300 rad/s^2), and the energy state, the integral of |Q_a qdot|, stays below 1e-290,
// which proves it. A second test integrates H qddot + C = 0 with rk4_step directly and
// checks the Simulation against it.

SimConfig zero_torque_config(Index n, double dt, double duration) {
  SimConfig cfg;
  cfg.dt = dt;
  cfg.duration = duration;
  cfg.saturation.limit = Eigen::VectorXd::Constant(n, 1e-300);
  cfg.divergence_error = 1e6;  // the uncontrolled mobile base drifts away from the path
  return cfg;
}

struct EnergyDrift {
  double max_relative = 0.0;
  double scale = 0.0;
};

EnergyDrift energy_drift(const tmtj::Model& model, const SimLog& log, bool with_potential) {
  tmtj::ModelData d = model.make_data();
  auto total = [&](Index k) {
    const Eigen::VectorXd q = log.q.col(k), qd = log.qdot.col(k);
    return model.kinetic_energy(q, qd, d) + (with_potential ? model.potential_energy(q) : 0.0);
  };
  const double e0 = total(0);
  const Eigen::VectorXd q0 = log.q.col(0), qd0 = log.qdot.col(0);
  // Scale: the initial kinetic energy plus |V0|, so that a total energy near 0 (V < 0) does
  // not inflate the relative drift.
  EnergyDrift r;
  r.scale = model.kinetic_energy(q0, qd0, d) + std::abs(e0 - model.kinetic_energy(q0, qd0, d));
  for (Index k = 0; k < log.samples; ++k)
    r.max_relative = std::max(r.max_relative, std::abs(total(k) - e0) / r.scale);
  return r;
}

class ZeroTorque : public ::testing::TestWithParam<std::pair<bool, bool>> {};  // (mobile, gravity)

struct ZeroTorqueRun {
  SimResult result;
  EnergyDrift drift;
};

ZeroTorqueRun zero_torque_run(bool mobile, bool gravity, double dt, int substeps) {
  tmtj::PlanarArmParams pp;
  tmtj::MobileArmParams mp;
  if (gravity) pp.gravity = mp.gravity = Eigen::Vector2d(0.0, -9.81);
  const Rig s = mobile ? mobile_base(mp) : fixed_base(pp);
  SimConfig cfg = zero_torque_config(s.model->dof(), dt, 10.0);
  cfg.substeps = substeps;
  ZeroTorqueRun z{run(s, LawKind::tj, cfg), {}};
  z.drift = energy_drift(*s.model, z.result.log, gravity);
  return z;
}

TEST_P(ZeroTorque, Rk4At1msConservesEnergyOver10s) {
  const auto [mobile, gravity] = GetParam();
  const ZeroTorqueRun z = zero_torque_run(mobile, gravity, 1e-3, 1);
  const SimResult& r = z.result;
  ASSERT_FALSE(r.diverged) << to_string(r.reason) << " at " << r.diverged_time;
  ASSERT_EQ(r.log.samples, 10001);
  EXPECT_LE(r.log.Q_applied.cwiseAbs().maxCoeff(), 1e-300);
  EXPECT_LE(r.log.energy.maxCoeff(), 1e-290) << "the energy state integrates |Q_a qdot| ~ 0";
  // The run really moves: the arm turns by radians (the base slides by metres).
  EXPECT_GT((r.log.q.col(10000) - r.log.q.col(0)).cwiseAbs().maxCoeff(), 1.0);
  if (!gravity) {
    EXPECT_LT(z.drift.max_relative, 1e-9) << "energy scale " << z.drift.scale << " J";
    return;
  }
  // With gravity the arm is a (chaotic) double pendulum swinging at several rad/s, and a
  // 1 ms RK4 step drifts by ~2e-8 of the energy: more than 1e-9, but it is the integrator's
  // truncation error, not a model inconsistency (a C that is not dV/dq + Coriolis would
  // drift by O(1) at any step): the drift falls as h^4, and with 1 ms control periods
  // integrated in 4 sub-steps of 0.25 ms it is below 1e-9.
  EXPECT_LT(z.drift.max_relative, 1e-7) << "energy scale " << z.drift.scale << " J";
  const ZeroTorqueRun half = zero_torque_run(mobile, gravity, 5e-4, 1);
  EXPECT_NEAR(z.drift.max_relative / half.drift.max_relative, 16.0, 6.0)
      << z.drift.max_relative << " vs " << half.drift.max_relative;
  const ZeroTorqueRun sub = zero_torque_run(mobile, gravity, 1e-3, 4);
  EXPECT_LT(sub.drift.max_relative, 1e-9) << "1 ms periods, 4 RK4 sub-steps";
}

INSTANTIATE_TEST_SUITE_P(Robots, ZeroTorque,
                         ::testing::Values(std::pair{false, false}, std::pair{true, false},
                                           std::pair{false, true}, std::pair{true, true}),
                         [](const auto& p) {
                           return std::string(p.param.first ? "mobile" : "fixed") +
                                  (p.param.second ? "_gravity" : "_horizontal");
                         });

TEST(Plant, SimulationMatchesDirectRk4OfHqddotPlusCEqualsZero) {
  // The same zero-torque run, integrated here with rk4_step and the model's H and C: the
  // Simulation's plant is H qddot + C = Q_a, qdot = dq/dt, with one RK4 step per period.
  for (bool mobile : {false, true}) {
    SCOPED_TRACE(mobile ? "mobile" : "fixed");
    tmtj::PlanarArmParams pp;
    tmtj::MobileArmParams mp;
    pp.gravity = mp.gravity = Eigen::Vector2d(0.0, -9.81);
    const Rig s = mobile ? mobile_base(mp) : fixed_base(pp);
    const Index n = s.model->dof();
    const SimResult r = run(s, LawKind::mtj, zero_torque_config(n, 0.01, 2.0));
    ASSERT_EQ(r.log.samples, 201);

    tmtj::ModelData d = s.model->make_data();
    auto f = [&](double, const Eigen::VectorXd& y, Eigen::VectorXd& dydt) {
      s.model->dynamics(y.head(n), y.tail(n), d);
      dydt.head(n) = y.tail(n);
      dydt.tail(n) = d.H.ldlt().solve(-d.C);
    };
    Eigen::VectorXd y(2 * n);
    y << s.q0, s.qdot0;
    tmtj::Rk4Workspace ws(2 * n);
    double worst = 0.0;
    for (Index k = 0; k < r.log.samples; ++k) {
      worst = std::max(worst, (r.log.q.col(k) - y.head(n)).cwiseAbs().maxCoeff());
      worst = std::max(worst, (r.log.qdot.col(k) - y.tail(n)).cwiseAbs().maxCoeff());
      tmtj::rk4_step(f, 0.01 * static_cast<double>(k), 0.01, y, ws);
    }
    EXPECT_LT(worst, 1e-11);
  }
}

TEST(Plant, Rk4ConvergesAtFourthOrderWithTheCommandHeld) {
  // One control period of 0.1 s: the command is computed once, from the initial state, and
  // held, so only the integration differs between sub-step counts. Global error ~ h^4:
  // halving h divides it by ~16.
  for (bool mobile : {false, true}) {
    for (LawKind kind : {LawKind::tj, LawKind::mb}) {
      SCOPED_TRACE(std::string(mobile ? "mobile " : "fixed ") + std::string(to_string(kind)));
      const Rig s = mobile ? mobile_base() : fixed_base();
      const Index n = s.model->dof();
      auto final_state = [&](int substeps) {
        SimConfig cfg;
        cfg.dt = 0.1;
        cfg.duration = 0.1;
        cfg.substeps = substeps;
        const SimResult r = run(s, kind, cfg);
        EXPECT_EQ(r.log.samples, 2);
        Eigen::VectorXd y(2 * n);
        y << r.log.q.col(1), r.log.qdot.col(1);
        return y;
      };
      const Eigen::VectorXd ref = final_state(512);
      const double e2 = (final_state(2) - ref).norm();
      const double e4 = (final_state(4) - ref).norm();
      const double e8 = (final_state(8) - ref).norm();
      EXPECT_GT(e2, 1e-12) << "the test needs a measurable integration error";
      EXPECT_NEAR(e2 / e4, 16.0, 4.0) << e2 << " " << e4;
      EXPECT_NEAR(e4 / e8, 16.0, 3.0) << e4 << " " << e8;
    }
  }
}

TEST(Plant, SubstepsConvergeOverTheChaptersRun) {
  // The chapter's loop (10 ms periods), integrated with 1, 10 and 20 RK4 steps per period:
  // the trajectory converges (RK4: the difference 10 vs 20 is ~1e-4 of 1 vs 20).
  const Rig s = fixed_base();
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    auto run_with = [&](int substeps) {
      SimConfig cfg;
      cfg.duration = 6.0;
      cfg.substeps = substeps;
      return run(s, kind, cfg);
    };
    const SimResult r1 = run_with(1), r10 = run_with(10), r20 = run_with(20);
    ASSERT_EQ(r1.log.samples, 601);
    ASSERT_EQ(r10.log.samples, 601);
    ASSERT_EQ(r20.log.samples, 601);
    const double d1 = max_diff(r1.log.q, r20.log.q, 601);
    const double d10 = max_diff(r10.log.q, r20.log.q, 601);
    EXPECT_GT(d1, 0.0);
    EXPECT_LT(d10, 1e-3 * d1) << "d(1, 20) = " << d1 << ", d(10, 20) = " << d10;
    // The energy integral converges too (more slowly: |Q_a qdot| has kinks where a rate
    // changes sign, so only a relative bound).
    const double e20 = r20.log.energy(600);
    EXPECT_LT(std::abs(r10.log.energy(600) - e20), 1e-6 * e20);
    EXPECT_LT(std::abs(r1.log.energy(600) - e20), 1e-3 * e20);
  }
}

// =============================================================================================
// MB on the exact model: xddot = u (eq 11.5).

TEST(ModelBased, ExactModelGivesXddotEqualU) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const tmtj::PlanarArm planar;
  tmtj::PlanarArmParams gp;
  gp.gravity = Eigen::Vector2d(0.0, -9.81);
  const tmtj::PlanarArm planar_g(gp);
  tmtj::MobileArmParams mp;
  mp.gravity = Eigen::Vector2d(0.0, -9.81);
  const tmtj::MobileArm mobile, mobile_g(mp);
  const tmtj::Model* models[] = {&planar, &planar_g, &mobile, &mobile_g};
  for (const tmtj::Model* model : models) {
    const Index n = model->dof();
    const bool is_mobile = n == 3;
    for (bool full : {false, true}) {
      Eigen::MatrixXd kp = 30.0 * Eigen::MatrixXd::Identity(n, n);
      Eigen::MatrixXd kd = 60.0 * Eigen::MatrixXd::Identity(n, n);
      if (full) {
        Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
        for (Index i = 0; i < n; ++i)
          for (Index j = 0; j < n; ++j) a(i, j) += 0.4 * u(rng);
        kp = 10.0 * a * a.transpose();
        kd = 20.0 * a.transpose() * a;
      }
      for (auto form : {MbLaw<>::Form::task_space, MbLaw<>::Form::joint_space}) {
        MbLaw<>::Params p;
        p.kp = kp;
        p.kd = kd;
        p.form = form;
        MbLaw<> law(p, n);
        auto in = law.make_input();
        auto out = law.make_output();
        tmtj::ModelData d = model->make_data();
        for (int trial = 0; trial < 200; ++trial) {
          Eigen::VectorXd q(n), qdot(n);
          for (Index i = 0; i < n; ++i) {
            q(i) = std::numbers::pi * u(rng);
            qdot(i) = 2.0 * u(rng);
          }
          // Keep away from the singular configurations (planar: sin q2 = 0; mobile: cos q2 = 0).
          if (is_mobile) q(1) = 1.2 * u(rng);
          else q(1) = (u(rng) > 0 ? 1.0 : -1.0) * (0.3 + 1.25 * (1.0 + u(rng)));
          model->kinematics(q, d);
          model->jdot_qdot(q, qdot, d);
          model->dynamics(q, qdot, d);
          for (Index i = 0; i < n; ++i) {
            in.e(i) = 0.3 * u(rng);
            in.edot(i) = 2.0 * u(rng);
            in.xddot_des(i) = 3.0 * u(rng);
          }
          in.J = d.J;
          in.H = d.H;
          in.C = d.C;
          in.jdot_qdot = d.jdot_qdot;
          ASSERT_EQ(law.update(in, out), Status::Ok);
          const Eigen::VectorXd qddot = d.H.llt().solve(out.Q - d.C);
          const Eigen::VectorXd xddot = d.J * qddot + d.jdot_qdot;
          const Eigen::VectorXd expected = kp * in.e + kd * in.edot + in.xddot_des;
          ASSERT_LT((xddot - expected).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.norm()))
              << model->name() << (form == MbLaw<>::Form::task_space ? " task_space" : " joint_space")
              << " q = " << q.transpose() << "\n xddot = " << xddot.transpose()
              << "\n u = " << expected.transpose();
          // F is the task force: Q = J^T F.
          ASSERT_LT((d.J.transpose() * out.F - out.Q).cwiseAbs().maxCoeff(),
                    1e-9 * (1.0 + out.Q.norm()));
        }
      }
    }
  }
}

TEST(ModelBased, ClosedLoopErrorApproachesLinearDynamicsAsDtShrinks) {
  // MB on the exact model makes e'' + Kd e' + Kp e = 0 (eq 11.5) up to the zero-order hold.
  // The deviation from the analytic solution must shrink ~linearly with dt.
  const Rig s = fixed_base();
  tmtj::ModelData d = s.model->make_data();
  s.model->kinematics(s.q0, d);
  Eigen::VectorXd xd(2), xdd(2), xddd(2);
  s.trajectory->evaluate(0.0, xd, xdd, xddd);
  const Eigen::Vector2d e0 = xd - d.x;
  const Eigen::Vector2d ed0 = xdd - d.J * s.qdot0;
  const double kp = 30.0, kd = 60.0;
  const double disc = std::sqrt(kd * kd - 4.0 * kp);
  const double l1 = 0.5 * (-kd + disc), l2 = 0.5 * (-kd - disc);
  auto analytic = [&](double t) {
    // e = A exp(l1 t) + B exp(l2 t), A + B = e0, l1 A + l2 B = ed0
    const Eigen::Vector2d B = (ed0 - l1 * e0) / (l2 - l1);
    const Eigen::Vector2d A = e0 - B;
    return Eigen::Vector2d(A * std::exp(l1 * t) + B * std::exp(l2 * t));
  };
  auto deviation = [&](double dt) {
    SimConfig cfg;
    cfg.dt = dt;
    cfg.duration = 2.0;
    const SimResult r = run(s, LawKind::mb, cfg);
    double worst = 0.0;
    for (Index k = 0; k < r.log.samples; ++k)
      worst = std::max(worst, (r.log.e.col(k) - analytic(r.log.t(k))).norm());
    return worst;
  };
  const double dev1 = deviation(1e-3), dev2 = deviation(5e-4);
  EXPECT_LT(dev1, 0.02 * e0.norm()) << dev1;
  EXPECT_NEAR(dev1 / dev2, 2.0, 0.3) << dev1 << " " << dev2;
}

// =============================================================================================
// The chapter's closed loops.

/// Replays the law over the log: rebuilds each sample's input from the logged true state
/// (q, the measured qdot, x_des(t_k)) and feeds a fresh controller. With no position noise
/// the simulator's input is exactly that, so Q, F, Kt and the status must be reproduced.
struct Replay {
  double max_q_diff = 0.0, max_f_diff = 0.0, max_kt_diff = 0.0;
  Index status_mismatches = 0;
};

Replay replay(const Rig& s, LawKind kind, const SimLog& log) {
  const Index n = s.model->dof(), m = s.model->task_dim();
  Controller c = chapter_controller(kind, n, m);
  auto in = c.make_input();
  auto out = c.make_output();
  // Fresh data for the model and the trajectory, called at the run's states in its order: the
  // anchors follow the Simulation's, so the replay takes the same bits.
  tmtj::ModelData d = s.model->make_data();
  tmtj::TrajectoryData desired;
  Eigen::VectorXd xd(m), xdd(m), xddd(m);
  Replay r;
  for (Index k = 0; k < log.samples; ++k) {
    const Eigen::VectorXd q = log.q.col(k), qdm = log.qdot_meas.col(k);
    s.model->kinematics(q, d);
    s.trajectory->evaluate_tracked(log.t(k), desired, xd, xdd, xddd);
    in.e = xd - d.x;
    in.edot = xdd;
    in.edot.noalias() -= d.J * qdm;
    in.J = d.J;
    s.model->jdot_qdot(q, qdm, d);
    s.model->dynamics(q, qdm, d);
    in.xddot_des = xddd;
    in.H = d.H;
    in.C = d.C;
    in.jdot_qdot = d.jdot_qdot;
    const Status st = c.update(in, out);
    if (static_cast<std::uint8_t>(st) != log.status[static_cast<std::size_t>(k)]) ++r.status_mismatches;
    auto rel = [](const Eigen::VectorXd& a, const auto& b) {
      return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
    };
    r.max_q_diff = std::max(r.max_q_diff, rel(out.Q, log.Q_cmd.col(k)));
    r.max_f_diff = std::max(r.max_f_diff, rel(out.F, log.F.col(k)));
    r.max_kt_diff = std::max(r.max_kt_diff, rel(out.Kt, log.Kt.col(k)));
  }
  return r;
}

/// The checks every complete, undisturbed, noise-free run must pass.
void expect_consistent_log(const Rig& s, LawKind kind, const SimConfig& cfg, const SimResult& r) {
  const tmtj::Model& model = *s.model;
  const Index n = model.dof(), m = model.task_dim();
  const SimLog& log = r.log;
  const Index K = log.samples;

  ASSERT_FALSE(r.diverged) << to_string(r.reason) << " at t = " << r.diverged_time;
  EXPECT_EQ(r.reason, DivergenceReason::none);
  EXPECT_EQ(r.diverged_time, 0.0);
  EXPECT_EQ(r.law_faults, 0);
  EXPECT_EQ(r.seed, cfg.seed);
  const Index expected_k = static_cast<Index>(std::llround(cfg.duration / cfg.dt)) + 1;
  ASSERT_EQ(K, expected_k);
  // Every field sized n x K or m x K.
  EXPECT_EQ(log.t.size(), K);
  EXPECT_EQ(log.energy.size(), K);
  EXPECT_EQ(static_cast<Index>(log.status.size()), K);
  for (const Eigen::MatrixXd* a : {&log.q, &log.qdot, &log.qdot_meas, &log.Q_cmd, &log.Q_applied}) {
    EXPECT_EQ(a->rows(), n);
    EXPECT_EQ(a->cols(), K);
  }
  for (const Eigen::MatrixXd* a : {&log.x, &log.x_des, &log.e, &log.F, &log.Kt}) {
    EXPECT_EQ(a->rows(), m);
    EXPECT_EQ(a->cols(), K);
  }

  // Samples t_k = k dt, the final state (t = duration) included.
  for (Index k = 0; k < K; ++k) ASSERT_NEAR(log.t(k), static_cast<double>(k) * cfg.dt, 1e-12);
  EXPECT_NEAR(log.t(K - 1), cfg.duration, 1e-9);
  // The initial state is the first sample.
  EXPECT_EQ(Eigen::VectorXd(log.q.col(0)), s.q0);
  EXPECT_EQ(Eigen::VectorXd(log.qdot.col(0)), s.qdot0);
  EXPECT_EQ(log.energy(0), 0.0);

  tmtj::ModelData d = model.make_data();
  Eigen::VectorXd xd(m), xdd(m), xddd(m);
  double worst_x = 0.0, worst_xdes = 0.0, worst_e = 0.0;
  for (Index k = 0; k < K; ++k) {
    model.kinematics(log.q.col(k), d);
    worst_x = std::max(worst_x, (log.x.col(k) - d.x).cwiseAbs().maxCoeff());
    s.trajectory->evaluate(log.t(k), xd, xdd, xddd);
    worst_xdes = std::max(worst_xdes, (log.x_des.col(k) - xd).cwiseAbs().maxCoeff());
    worst_e = std::max(worst_e, (log.e.col(k) - (log.x_des.col(k) - log.x.col(k))).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst_x, 1e-14) << "log.x = x(log.q)";
  EXPECT_LE(worst_xdes, 1e-14) << "log.x_des = x_des(t_k)";
  EXPECT_EQ(worst_e, 0.0) << "log.e = x_des - x";

  // No noise, no disturbance, no saturation: the controller saw the truth and the robot got Q.
  EXPECT_EQ(log.qdot_meas, log.qdot);
  EXPECT_EQ(log.Q_applied, log.Q_cmd);
  EXPECT_TRUE(std::all_of(log.status.begin(), log.status.end(), [](auto v) { return v == 0; }));
  EXPECT_TRUE(log.q.allFinite() && log.qdot.allFinite() && log.Q_cmd.allFinite() &&
              log.F.allFinite() && log.Kt.allFinite() && log.energy.allFinite());

  // Kt: zero for TJ and MB, in (0, 1] for MTJ, [0, 1] for TMTJ (0 at the first step).
  if (kind == LawKind::tj || kind == LawKind::mb) {
    EXPECT_TRUE(log.Kt.isZero(0.0));
  } else {
    EXPECT_GE(log.Kt.minCoeff(), 0.0);
    EXPECT_LE(log.Kt.maxCoeff(), 1.0);
    if (kind == LawKind::tmtj) {
      EXPECT_TRUE(log.Kt.col(0).isZero(0.0)) << "F_prev = 0 at t = 0";
    }
    EXPECT_GT(log.Kt.rightCols(K / 2).mean(), 0.1) << "the memory term is in use";
  }

  // The log reproduces the law exactly.
  const Replay rp = replay(s, kind, log);
  EXPECT_EQ(rp.status_mismatches, 0);
  EXPECT_LE(rp.max_q_diff, 1e-12);
  EXPECT_LE(rp.max_f_diff, 1e-12);
  EXPECT_LE(rp.max_kt_diff, 1e-12);

  // Energy: nondecreasing, and each period's increment is int |Q_a qdot| dt with Q_a held,
  // close to the trapezoid rule on the samples.
  double trapezoid = 0.0;
  for (Index k = 0; k + 1 < K; ++k) {
    ASSERT_GE(log.energy(k + 1), log.energy(k)) << "k = " << k;
    trapezoid += 0.5 * cfg.dt *
                 (log.Q_applied.col(k).cwiseProduct(log.qdot.col(k)).cwiseAbs().sum() +
                  log.Q_applied.col(k).cwiseProduct(log.qdot.col(k + 1)).cwiseAbs().sum());
  }
  EXPECT_GT(log.energy(K - 1), 0.0);
  EXPECT_NEAR(log.energy(K - 1), trapezoid, 0.02 * trapezoid);
}

class ClosedLoop : public ::testing::TestWithParam<std::pair<bool, LawKind>> {};  // (mobile, law)

TEST_P(ClosedLoop, ChaptersSetupLogIsCompleteAndConsistent) {
  const auto [mobile, kind] = GetParam();
  const Rig s = mobile ? mobile_base() : fixed_base();
  SimConfig cfg;  // the chapter's: dt = 10 ms, 20 s
  cfg.seed = 1234;
  Controller c = chapter_controller(kind, s.model->dof(), s.model->task_dim());
  tmtj::Simulation sim(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0);
  EXPECT_EQ(sim.total_samples(), 2001);
  const SimResult r = std::move(sim).run();
  expect_consistent_log(s, kind, cfg, r);
  // Tracking improves: the error after the transient is below the initial one or small.
  const double after = rms_position_error(r.log, s.model->position_dim(), 5.0);
  EXPECT_LT(after, 0.5) << "rms position error after 5 s";
}

INSTANTIATE_TEST_SUITE_P(
    Laws, ClosedLoop,
    ::testing::Values(std::pair{false, LawKind::tj}, std::pair{false, LawKind::mtj},
                      std::pair{false, LawKind::tmtj}, std::pair{false, LawKind::mb},
                      std::pair{true, LawKind::tj}, std::pair{true, LawKind::mtj},
                      std::pair{true, LawKind::tmtj}, std::pair{true, LawKind::mb}),
    [](const auto& p) {
      return std::string(p.param.first ? "mobile_" : "fixed_") +
             std::string(to_string(p.param.second));
    });

TEST(ClosedLoopOrdering, ModelBasedTracksBetterThanTjAfterTheTransient) {
  for (bool mobile : {false, true}) {
    SCOPED_TRACE(mobile ? "mobile" : "fixed");
    const Rig s = mobile ? mobile_base() : fixed_base();
    const Index pd = s.model->position_dim();
    const double tj = rms_position_error(run(s, LawKind::tj, {}).log, pd, 5.0);
    const double mtj = rms_position_error(run(s, LawKind::mtj, {}).log, pd, 5.0);
    const double tmtj = rms_position_error(run(s, LawKind::tmtj, {}).log, pd, 5.0);
    const double mb = rms_position_error(run(s, LawKind::mb, {}).log, pd, 5.0);
    RecordProperty(mobile ? "mobile_rms_after" : "fixed_rms_after",
                   "tj " + std::to_string(tj) + " mtj " + std::to_string(mtj) + " tmtj " +
                       std::to_string(tmtj) + " mb " + std::to_string(mb));
    EXPECT_LT(mb, 0.5 * tj) << "tj " << tj << " mb " << mb;
    // The memory term is the chapter's point: MTJ and TMTJ beat plain TJ.
    EXPECT_LT(mtj, tj) << "tj " << tj << " mtj " << mtj;
    EXPECT_LT(tmtj, tj) << "tj " << tj << " tmtj " << tmtj;
  }
}

TEST(ClosedLoopActuator, ConstantDisturbanceScalesEveryTorqueBy1Point2) {
  const Rig s = fixed_base();
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    SimConfig cfg;
    cfg.disturbance.kind = Kind::constant;  // d = +1, amplitude 0.2
    const SimResult r = run(s, kind, cfg);
    ASSERT_FALSE(r.diverged);
    ASSERT_EQ(r.log.samples, 2001);
    const Eigen::MatrixXd expected = r.log.Q_cmd * (1.0 + 0.2 * 1.0);
    EXPECT_EQ(r.log.Q_applied, expected);
    EXPECT_GT(r.log.Q_cmd.cwiseAbs().maxCoeff(), 1.0);
    // The law stores its own undisturbed command: the replay of an undisturbed law over the
    // disturbed run's states reproduces Q_cmd.
    const Replay rp = replay(s, kind, r.log);
    EXPECT_LE(rp.max_q_diff, 1e-12);
    // The energy integrates the applied torque, not the commanded one (20 % apart here).
    double applied = 0.0, commanded = 0.0;
    for (Index k = 0; k + 1 < r.log.samples; ++k) {
      const Eigen::VectorXd v = 0.5 * (r.log.qdot.col(k).cwiseAbs() + r.log.qdot.col(k + 1).cwiseAbs());
      applied += cfg.dt * r.log.Q_applied.col(k).cwiseAbs().dot(v);
      commanded += cfg.dt * r.log.Q_cmd.col(k).cwiseAbs().dot(v);
    }
    EXPECT_NEAR(r.log.energy(r.log.samples - 1), applied, 0.03 * applied)
        << "commanded-torque energy would be " << commanded;
  }
  // amplitude and constant are honoured as parameters: Q_a = Q (1 + a d).
  SimConfig cfg;
  cfg.disturbance.kind = Kind::constant;
  cfg.disturbance.amplitude = 0.5;
  cfg.disturbance.constant = -0.6;
  const SimResult r = run(s, LawKind::tmtj, cfg);
  EXPECT_EQ(r.log.Q_applied, Eigen::MatrixXd(r.log.Q_cmd * (1.0 + 0.5 * -0.6)));
}

TEST(ClosedLoopActuator, UniformDisturbanceIsWithinTwentyPercentAndVaries) {
  const Rig s = fixed_base();
  SimConfig cfg;
  cfg.disturbance.kind = Kind::uniform;
  const SimResult r = run(s, LawKind::mtj, cfg);
  ASSERT_FALSE(r.diverged);
  const SimLog& log = r.log;
  std::vector<double> d;  // recovered d = (Q_a / Q - 1) / 0.2
  Index same_across_joints = 0;
  for (Index k = 0; k < log.samples; ++k) {
    double dk[2] = {0, 0};
    for (Index i = 0; i < 2; ++i) {
      const double q = log.Q_cmd(i, k), qa = log.Q_applied(i, k);
      if (std::abs(q) < 1e-9) continue;
      const double ratio = qa / q;
      ASSERT_GE(ratio, 0.8 - 1e-12) << "k = " << k;
      ASSERT_LE(ratio, 1.2 + 1e-12) << "k = " << k;
      dk[i] = (ratio - 1.0) / 0.2;
      d.push_back(dk[i]);
    }
    if (std::abs(dk[0] - dk[1]) < 1e-12) ++same_across_joints;
  }
  ASSERT_GT(d.size(), 3000u);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  double var = 0.0;
  for (double v : d) var += (v - mean) * (v - mean);
  var /= static_cast<double>(d.size());
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(var, 1.0 / 3.0, 0.03) << "U[-1, 1] has variance 1/3";
  EXPECT_LT(*std::min_element(d.begin(), d.end()), -0.95);
  EXPECT_GT(*std::max_element(d.begin(), d.end()), 0.95);
  EXPECT_LT(same_across_joints, 5) << "independent per joint";
  // Not a function of the step index alone: consecutive draws differ.
  Index repeats = 0;
  for (std::size_t i = 2; i < d.size(); ++i) repeats += (d[i] == d[i - 2]);
  EXPECT_LT(repeats, 3);
}

TEST(ClosedLoopActuator, SaturationClipsTheAppliedTorqueAfterTheDisturbance) {
  const Rig s = fixed_base();
  const Eigen::Vector2d limit(8.0, 3.0);
  for (Kind kind : {Kind::none, Kind::constant}) {
    SCOPED_TRACE(kind == Kind::none ? "no disturbance" : "constant disturbance");
    SimConfig cfg;
    cfg.disturbance.kind = kind;
    cfg.saturation.limit = limit;
    const SimResult r = run(s, LawKind::tj, cfg);
    ASSERT_FALSE(r.diverged);
    const double gain = kind == Kind::none ? 1.0 : 1.2;
    Index clipped = 0, unclipped = 0;
    for (Index k = 0; k < r.log.samples; ++k) {
      for (Index i = 0; i < 2; ++i) {
        const double want = r.log.Q_cmd(i, k) * gain;
        const double expected = std::clamp(want, -limit(i), limit(i));
        ASSERT_EQ(r.log.Q_applied(i, k), expected) << "k = " << k << ", joint " << i;
        (std::abs(want) > limit(i) ? clipped : unclipped)++;
      }
    }
    EXPECT_GT(clipped, 10) << "the limits must actually bite in this test";
    EXPECT_GT(unclipped, 10);
    for (Index i = 0; i < 2; ++i)
      EXPECT_LE(r.log.Q_applied.row(i).cwiseAbs().maxCoeff(), limit(i));
  }
}

// =============================================================================================
// Noise and seeds.

SimConfig noisy_config(std::uint64_t seed) {
  SimConfig cfg;
  cfg.seed = seed;
  cfg.noise.qdot_relative = 0.01;
  return cfg;
}

TEST(Seeds, SameSeedGivesBitIdenticalLogs) {
  const Rig s = fixed_base();
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    SimConfig cfg = noisy_config(99);
    cfg.noise.q_absolute = 1e-3;
    cfg.disturbance.kind = Kind::uniform;
    cfg.substeps = 2;
    const SimResult a = run(s, kind, cfg);
    const SimResult b = run(s, kind, cfg);
    EXPECT_TRUE(bit_identical(a.log, b.log));
    EXPECT_EQ(a.seed, 99u);
    EXPECT_EQ(b.seed, 99u);
  }
  // A Simulation reuses the controller after reset(): the same controller object run twice
  // gives the same log (the law's memory is cleared at construction).
  Controller c = chapter_controller(LawKind::tmtj, 2, 2);
  const SimResult a = run(s, c, noisy_config(5));
  const SimResult b = run(s, c, noisy_config(5));
  EXPECT_TRUE(bit_identical(a.log, b.log));
}

TEST(LogStorage, AReusedLogGivesTheSameRunAndKeepsItsMemory) {
  // A run handed a finished run's log as `storage` records bit for bit what a run with a new
  // log records, and, at equal sizes, writes into the same memory (no re-allocation).
  const Rig s = fixed_base();
  const SimConfig cfg = noisy_config(3);
  Controller c = chapter_controller(LawKind::tmtj, 2, 2);
  const SimResult fresh = run(s, c, cfg);
  SimResult first = run(s, LawKind::mtj, SimConfig{});
  const double* q_memory = first.log.q.data();
  const std::uint8_t* status_memory = first.log.status.data();
  SimResult reused =
      tmtj::simulate(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0, nullptr, std::move(first.log));
  EXPECT_TRUE(bit_identical(fresh.log, reused.log));
  EXPECT_EQ(reused.log.q.data(), q_memory);
  EXPECT_EQ(reused.log.status.data(), status_memory);

  // A log of other sizes (the mobile base's 3 joints, a run that ended early with a shorter
  // useful part) is re-sized and zeroed: nothing of the old run shows through.
  const Rig mobile = mobile_base();
  Controller c3 = chapter_controller(LawKind::tj, 3, 3);
  SimResult other = run(mobile, c3, SimConfig{});
  ASSERT_EQ(other.log.q.rows(), 3);
  SimConfig short_cfg = cfg;
  short_cfg.divergence_error = 1e-6;  // ends at the first sample
  const SimResult short_fresh = run(s, c, short_cfg);
  const SimResult short_reused =
      tmtj::simulate(*s.model, *s.trajectory, c, short_cfg, s.q0, s.qdot0, nullptr,
                     std::move(other.log));
  ASSERT_TRUE(short_fresh.diverged);
  EXPECT_TRUE(bit_identical(short_fresh.log, short_reused.log));
  EXPECT_TRUE(short_reused.log.q.rightCols(2000).isZero(0.0));

  // At equal sizes too (the memory kept): a full run's values do not show through the
  // columns a short run never reached.
  SimResult full = run(s, LawKind::tmtj, SimConfig{});
  ASSERT_EQ(full.log.samples, 2001);
  ASSERT_FALSE(full.log.q.rightCols(2000).isZero(0.0));
  const double* full_memory = full.log.q.data();
  const SimResult short_same = tmtj::simulate(*s.model, *s.trajectory, c, short_cfg, s.q0,
                                              s.qdot0, nullptr, std::move(full.log));
  EXPECT_EQ(short_same.log.q.data(), full_memory);
  EXPECT_TRUE(bit_identical(short_fresh.log, short_same.log));  // every field, tails included
  EXPECT_TRUE(short_same.log.q.rightCols(2000).isZero(0.0));
}

TEST(Seeds, DifferentSeedsGiveDifferentNoise) {
  const Rig s = fixed_base();
  const SimResult a = run(s, LawKind::tmtj, noisy_config(1));
  const SimResult b = run(s, LawKind::tmtj, noisy_config(2));
  EXPECT_EQ(a.seed, 1u);
  EXPECT_EQ(b.seed, 2u);
  // Already the first sample sees different noise on the same true state.
  EXPECT_EQ(Eigen::VectorXd(a.log.qdot.col(0)), Eigen::VectorXd(b.log.qdot.col(0)));
  EXPECT_NE(a.log.qdot_meas(0, 0), b.log.qdot_meas(0, 0));
  EXPECT_NE(a.log.qdot_meas(1, 0), b.log.qdot_meas(1, 0));
  Index equal = 0;
  for (Index k = 0; k < a.log.samples; ++k) equal += (a.log.qdot_meas(0, k) == b.log.qdot_meas(0, k));
  EXPECT_LT(equal, 5);
}

TEST(Seeds, DifferentSeedsGiveDifferentUniformDisturbance) {
  const Rig s = fixed_base();
  SimConfig ca, cb;
  ca.disturbance.kind = cb.disturbance.kind = Kind::uniform;
  ca.seed = 10;
  cb.seed = 11;
  const SimResult a = run(s, LawKind::tj, ca), a2 = run(s, LawKind::tj, ca);
  const SimResult b = run(s, LawKind::tj, cb);
  EXPECT_TRUE(bit_identical(a.log, a2.log));
  // Same state and command at k = 0, different draws.
  EXPECT_EQ(Eigen::VectorXd(a.log.Q_cmd.col(0)), Eigen::VectorXd(b.log.Q_cmd.col(0)));
  EXPECT_NE(a.log.Q_applied(0, 0), b.log.Q_applied(0, 0));
  EXPECT_NE(a.log.Q_applied(1, 0), b.log.Q_applied(1, 0));
  EXPECT_EQ(a.log.qdot_meas, a.log.qdot) << "a disturbance is not sensor noise";
}

TEST(Seeds, NoiseAndDisturbanceStreamsAreIndependent) {
  // Switching the sensor noise on must not change the disturbance draws d_k (separate
  // streams): recover d from Q_a / Q in both runs and compare.
  const Rig s = fixed_base();
  SimConfig quiet, noisy = noisy_config(7);
  quiet.disturbance.kind = noisy.disturbance.kind = Kind::uniform;
  const SimResult a = run(s, LawKind::tj, quiet), b = run(s, LawKind::tj, noisy);
  Index compared = 0;
  for (Index k = 0; k < a.log.samples; ++k) {
    for (Index i = 0; i < 2; ++i) {
      if (std::abs(a.log.Q_cmd(i, k)) < 1e-6 || std::abs(b.log.Q_cmd(i, k)) < 1e-6) continue;
      const double da = (a.log.Q_applied(i, k) / a.log.Q_cmd(i, k) - 1.0) / 0.2;
      const double db = (b.log.Q_applied(i, k) / b.log.Q_cmd(i, k) - 1.0) / 0.2;
      ASSERT_NEAR(da, db, 1e-8) << "k = " << k << ", joint " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3000);
}

TEST(Noise, RateNoiseIsRelativeGaussianAndLeavesPositionsExact) {
  const Rig s = fixed_base();
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const SimConfig cfg = noisy_config(3);
    const SimResult r = run(s, kind, cfg);
    ASSERT_FALSE(r.diverged);
    const SimLog& log = r.log;
    // n = (qdot_m / qdot - 1) / 0.01 ~ N(0, 1).
    double sum = 0.0, sum_sq = 0.0;
    Index count = 0;
    for (Index k = 0; k < log.samples; ++k) {
      for (Index i = 0; i < 2; ++i) {
        if (std::abs(log.qdot(i, k)) < 1e-3) continue;
        const double nk = (log.qdot_meas(i, k) / log.qdot(i, k) - 1.0) / 0.01;
        sum += nk;
        sum_sq += nk * nk;
        ++count;
      }
    }
    ASSERT_GT(count, 3000);
    const double mean = sum / static_cast<double>(count);
    const double sd = std::sqrt(sum_sq / static_cast<double>(count) - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.1);
    EXPECT_NEAR(sd, 1.0, 0.1);
    // q_meas = q: the law's inputs are rebuilt from the true q and the logged measured rate.
    const Replay rp = replay(s, kind, log);
    EXPECT_EQ(rp.status_mismatches, 0);
    EXPECT_LE(rp.max_q_diff, 1e-12) << "the law saw x(q) of the true q";
    // The log's x and e are the true ones.
    tmtj::ModelData d = s.model->make_data();
    for (Index k = 0; k < log.samples; k += 97) {
      s.model->kinematics(log.q.col(k), d);
      ASSERT_LE((log.x.col(k) - d.x).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

TEST(Noise, PositionNoiseReachesTheLawButNotTheLoggedTruth) {
  const Rig s = fixed_base();
  SimConfig cfg = noisy_config(4);
  cfg.noise.q_absolute = 1e-3;
  const SimResult r = run(s, LawKind::tj, cfg);
  ASSERT_FALSE(r.diverged);
  tmtj::ModelData d = s.model->make_data();
  for (Index k = 0; k < r.log.samples; ++k) {
    s.model->kinematics(r.log.q.col(k), d);
    ASSERT_LE((r.log.x.col(k) - d.x).cwiseAbs().maxCoeff(), 1e-14) << "log.x is x(true q)";
    ASSERT_EQ(Eigen::VectorXd(r.log.e.col(k)), Eigen::VectorXd(r.log.x_des.col(k) - r.log.x.col(k)));
  }
  // The law saw the noisy position, so a replay from the true q does not reproduce it.
  const Replay rp = replay(s, LawKind::tj, r.log);
  EXPECT_GT(rp.max_q_diff, 1e-6);
}

// =============================================================================================
// Divergence.

void expect_logged_part_finite(const SimResult& r) {
  const SimLog& log = r.log;
  const Index K = log.samples;
  EXPECT_TRUE(log.t.head(K).allFinite());
  EXPECT_TRUE(log.q.leftCols(K).allFinite());
  EXPECT_TRUE(log.qdot.leftCols(K).allFinite());
  EXPECT_TRUE(log.qdot_meas.leftCols(K).allFinite());
  EXPECT_TRUE(log.x.leftCols(K).allFinite());
  EXPECT_TRUE(log.e.leftCols(K).allFinite());
  EXPECT_TRUE(log.Q_cmd.leftCols(K).allFinite());
  EXPECT_TRUE(log.Q_applied.leftCols(K).allFinite());
  EXPECT_TRUE(log.F.leftCols(K).allFinite());
  EXPECT_TRUE(log.Kt.leftCols(K).allFinite());
  EXPECT_TRUE(log.energy.head(K).allFinite());
}

TEST(Divergence, ErrorThresholdEndsTheRunAndKeepsTheLog) {
  // A nearly gain-less TJ lets the arm coast off the path; a 0.1 m threshold stops it.
  const Rig s = fixed_base();
  Controller c = chapter_controller(LawKind::tj, 2, 2, 1e-3, 1e-3);
  SimConfig cfg;
  cfg.divergence_error = 0.1;
  tmtj::Simulation sim(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0);
  Index steps = 0;
  while (sim.step()) ++steps;
  EXPECT_TRUE(sim.done());
  EXPECT_FALSE(sim.step());
  const SimResult r = std::move(sim).run();  // already over: hands the result over as is
  const SimLog& log = r.log;
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, DivergenceReason::error_threshold);
  EXPECT_EQ(to_string(r.reason), "error_threshold");
  ASSERT_GT(log.samples, 1);
  ASSERT_LT(log.samples, 2001);
  EXPECT_EQ(log.samples, steps + 1) << "the sample that crossed the threshold is logged";
  EXPECT_DOUBLE_EQ(r.diverged_time, log.t(log.samples - 1));
  EXPECT_GT(log.e.col(log.samples - 1).norm(), 0.1);
  for (Index k = 0; k + 1 < log.samples; ++k) ASSERT_LE(log.e.col(k).norm(), 0.1) << "k = " << k;
  expect_logged_part_finite(r);
  // The columns after the end were never written.
  EXPECT_TRUE(log.q.rightCols(2001 - log.samples).isZero(0.0));
  EXPECT_EQ(log.t.size(), 2001);
}

TEST(Divergence, MobileBaseRunningAwayHitsTheDefaultThreshold) {
  // The base coasts at 3 m/s with almost no gain: the 10 m default threshold ends the run.
  Rig s = mobile_base();
  s.qdot0(0) = 3.0;
  Controller c = chapter_controller(LawKind::tj, 3, 3, 1e-3, 1e-3);
  const SimResult r = run(s, c, SimConfig{});
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, DivergenceReason::error_threshold);
  EXPECT_LT(r.log.samples, 2001);
  EXPECT_GT(r.log.e.col(r.log.samples - 1).head(2).norm(), 10.0);
  EXPECT_LE(r.log.e.col(r.log.samples - 2).head(2).norm(), 10.0);
  expect_logged_part_finite(r);
}

TEST(Divergence, UnstableGainsEndWithANonFiniteState) {
  // Kp = 1e7 with a 10 ms hold is far beyond the sampled loop's stability limit: the rates
  // grow without bound until the state overflows. The planar arm's error cannot exceed its
  // reach (~3.5 m), so only the non-finite check can stop this run.
  const Rig s = fixed_base();
  Controller c = chapter_controller(LawKind::tj, 2, 2, 1e7, 1e5);
  const SimResult r = run(s, c, SimConfig{});
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.reason, DivergenceReason::non_finite_state);
  EXPECT_EQ(to_string(r.reason), "non_finite_state");
  ASSERT_GT(r.log.samples, 0);
  ASSERT_LT(r.log.samples, 2001);
  // The non-finite sample is not logged; the run ended at its time.
  EXPECT_NEAR(r.diverged_time, static_cast<double>(r.log.samples) * 0.01, 1e-12);
  expect_logged_part_finite(r);
}

TEST(Divergence, HugeInitialRateIsReportedAsNonFiniteState) {
  Rig s = fixed_base();
  s.qdot0 = Eigen::Vector2d(1e300, 0.0);
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const SimResult r = run(s, kind, SimConfig{});
    ASSERT_TRUE(r.diverged);
    EXPECT_EQ(r.reason, DivergenceReason::non_finite_state);
    EXPECT_EQ(r.log.samples, 1) << "sample 0 is finite and logged, the first period overflows";
    EXPECT_NEAR(r.diverged_time, 0.01, 1e-15);
    EXPECT_EQ(r.log.qdot(0, 0), 1e300);
    expect_logged_part_finite(r);
  }
}

TEST(Divergence, LawFaultsAreCountedNotFatal) {
  // A singular Jacobian (planar arm stretched out, q2 = 0, resting) makes MB refuse with
  // Status::SingularJacobian and the safe output Q = 0: the run goes on, the faults counted.
  Rig s = fixed_base();
  s.q0 = Eigen::Vector2d(0.3, 0.0);
  s.qdot0 = Eigen::Vector2d(0.0, 0.0);
  SimConfig cfg;
  cfg.duration = 0.05;
  const SimResult r = run(s, LawKind::mb, cfg);
  EXPECT_FALSE(r.diverged);
  ASSERT_EQ(r.log.samples, 6);
  EXPECT_EQ(r.log.status[0], static_cast<std::uint8_t>(Status::SingularJacobian));
  EXPECT_TRUE(r.log.Q_cmd.col(0).isZero(0.0));
  EXPECT_GE(r.law_faults, 1);
  Index faults = 0;
  for (auto st : r.log.status) faults += (st != 0);
  EXPECT_EQ(faults, r.law_faults);
}

// =============================================================================================
// Configuration and sizes.

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

TEST(SimConfigValidation, EveryFieldOutOfRangeThrowsNamingIt) {
  const Rig s = fixed_base();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::string field;
    std::function<void(SimConfig&)> spoil;
  };
  const std::vector<Case> cases = {
      {"dt", [](SimConfig& c) { c.dt = 0.0; }},
      {"dt", [](SimConfig& c) { c.dt = -0.01; }},
      {"dt", [&](SimConfig& c) { c.dt = nan; }},
      {"dt", [&](SimConfig& c) { c.dt = inf; }},
      {"duration", [](SimConfig& c) { c.duration = 0.005; }},  // < dt
      {"duration", [](SimConfig& c) { c.duration = 0.0; }},
      {"duration", [&](SimConfig& c) { c.duration = nan; }},
      {"duration", [&](SimConfig& c) { c.duration = inf; }},
      {"substeps", [](SimConfig& c) { c.substeps = 0; }},
      {"substeps", [](SimConfig& c) { c.substeps = -3; }},
      {"t_after", [](SimConfig& c) { c.t_after = -1.0; }},
      {"t_after", [&](SimConfig& c) { c.t_after = nan; }},
      {"t_after", [&](SimConfig& c) { c.t_after = inf; }},
      {"disturbance.amplitude", [](SimConfig& c) { c.disturbance.amplitude = -0.2; }},
      {"disturbance.amplitude", [&](SimConfig& c) { c.disturbance.amplitude = nan; }},
      {"disturbance.amplitude", [&](SimConfig& c) { c.disturbance.amplitude = inf; }},
      {"disturbance.constant", [](SimConfig& c) { c.disturbance.constant = 1.5; }},
      {"disturbance.constant", [](SimConfig& c) { c.disturbance.constant = -1.0000001; }},
      {"disturbance.constant", [&](SimConfig& c) { c.disturbance.constant = nan; }},
      {"noise.qdot_relative", [](SimConfig& c) { c.noise.qdot_relative = -0.01; }},
      {"noise.qdot_relative", [&](SimConfig& c) { c.noise.qdot_relative = nan; }},
      {"noise.qdot_relative", [&](SimConfig& c) { c.noise.qdot_relative = inf; }},
      {"noise.q_absolute", [](SimConfig& c) { c.noise.q_absolute = -1e-3; }},
      {"noise.q_absolute", [&](SimConfig& c) { c.noise.q_absolute = inf; }},
      {"noise.q_absolute", [&](SimConfig& c) { c.noise.q_absolute = nan; }},
      {"saturation.limit", [](SimConfig& c) { c.saturation.limit = Eigen::Vector3d(1, 1, 1); }},
      {"saturation.limit", [](SimConfig& c) { c.saturation.limit = Eigen::VectorXd::Ones(1); }},
      {"saturation.limit", [](SimConfig& c) { c.saturation.limit = Eigen::Vector2d(1, 0); }},
      {"saturation.limit", [](SimConfig& c) { c.saturation.limit = Eigen::Vector2d(-1, 1); }},
      {"saturation.limit", [&](SimConfig& c) { c.saturation.limit = Eigen::Vector2d(nan, 1); }},
      {"saturation.limit", [&](SimConfig& c) { c.saturation.limit = Eigen::Vector2d(1, inf); }},
      {"divergence_error", [](SimConfig& c) { c.divergence_error = 0.0; }},
      {"divergence_error", [](SimConfig& c) { c.divergence_error = -1.0; }},
      {"divergence_error", [&](SimConfig& c) { c.divergence_error = nan; }},
      {"divergence_error", [&](SimConfig& c) { c.divergence_error = inf; }},
  };
  for (const Case& k : cases) {
    SimConfig cfg;
    k.spoil(cfg);
    const std::string expected = "SimConfig." + k.field + " = ";
    const std::string direct = what_of([&] { cfg.validate(2); });
    EXPECT_NE(direct.find(expected), std::string::npos) << k.field << ": " << direct;
    Controller c = chapter_controller(LawKind::tj, 2, 2);
    const std::string via_sim =
        what_of([&] { tmtj::Simulation(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0); });
    EXPECT_NE(via_sim.find(expected), std::string::npos) << k.field << ": " << via_sim;
  }
}

TEST(SimConfigValidation, BoundaryValuesAreAccepted) {
  SimConfig cfg;
  cfg.duration = cfg.dt;  // the shortest run: two samples
  cfg.substeps = 1;
  cfg.t_after = 0.0;
  cfg.disturbance.amplitude = 0.0;
  cfg.disturbance.constant = -1.0;
  cfg.noise.qdot_relative = 0.0;
  cfg.noise.q_absolute = 0.0;
  cfg.saturation.limit = Eigen::Vector2d(1e-300, 1e300);
  EXPECT_NO_THROW(cfg.validate(2));
  cfg.disturbance.constant = 1.0;
  EXPECT_NO_THROW(cfg.validate(2));
  EXPECT_NO_THROW(SimConfig{}.validate(2));
  EXPECT_NO_THROW(SimConfig{}.validate(7));  // no saturation: any joint count
  const Rig s = fixed_base();
  const SimResult r = run(s, LawKind::tj, cfg);
  EXPECT_EQ(r.log.samples, 2);
}

TEST(SimConfigValidation, SampleCountFollowsDurationOverDt) {
  const Rig s = fixed_base();
  struct Case {
    double dt, duration;
    Index samples;
  };
  // 0.3 / 0.1 = 2.9999999999999996 in doubles: still 4 samples (t = 0, 0.1, 0.2, 0.3).
  // 0.7 / 0.1 = 6.999999999999999 too. (A weak TJ keeps periods of 0.1 s stable.)
  for (const Case& k : {Case{0.1, 0.3, 4}, Case{0.1, 0.7, 8}, Case{0.01, 20.0, 2001},
                        Case{0.001, 1.0, 1001}, Case{0.1, 0.25, 3}, Case{0.07, 0.7, 11}}) {
    SimConfig cfg;
    cfg.dt = k.dt;
    cfg.duration = k.duration;
    Controller c = chapter_controller(LawKind::tj, 2, 2, 1.0, 1.0);
    tmtj::Simulation sim(*s.model, *s.trajectory, c, cfg, s.q0, s.qdot0);
    EXPECT_EQ(sim.total_samples(), k.samples) << k.dt << " " << k.duration;
    const SimResult r = std::move(sim).run();
    EXPECT_EQ(r.log.samples, k.samples);
    EXPECT_LE(r.log.t(r.log.samples - 1), k.duration + 1e-9);
  }
}

TEST(SimulationSizes, MismatchesThrowWithAClearMessage) {
  const Rig fixed = fixed_base();
  const Rig mobile = mobile_base();
  Controller c2 = chapter_controller(LawKind::tj, 2, 2);
  Controller c3 = chapter_controller(LawKind::tmtj, 3, 3);
  Controller c23 = Controller(TjLaw<>({Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(3, 3)}, 2));
  const SimConfig cfg;
  auto make = [&](const Rig& s, const tmtj::Trajectory& tr, Controller& c, const Eigen::VectorXd& q0,
                  const Eigen::VectorXd& qd0) {
    return what_of([&] { tmtj::Simulation(*s.model, tr, c, cfg, q0, qd0); });
  };
  auto contains = [](const std::string& msg, std::initializer_list<const char*> words) {
    for (const char* w : words)
      if (msg.find(w) == std::string::npos) return false;
    return true;
  };
  std::string m;
  m = make(fixed, *fixed.trajectory, c2, Eigen::Vector3d(0, 1, 0), fixed.qdot0);
  EXPECT_TRUE(contains(m, {"q0", "2"})) << m;
  m = make(fixed, *fixed.trajectory, c2, Eigen::VectorXd(), fixed.qdot0);
  EXPECT_TRUE(contains(m, {"q0"})) << m;
  m = make(fixed, *fixed.trajectory, c2, fixed.q0, Eigen::VectorXd::Zero(1));
  EXPECT_TRUE(contains(m, {"qdot0", "2"})) << m;
  m = make(fixed, *fixed.trajectory, c2, Eigen::Vector2d(std::nan(""), 0), fixed.qdot0);
  EXPECT_TRUE(contains(m, {"q0", "finite"})) << m;
  m = make(fixed, *fixed.trajectory, c2, fixed.q0, Eigen::Vector2d(0, std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(contains(m, {"qdot0", "finite"})) << m;
  m = make(fixed, *mobile.trajectory, c2, fixed.q0, fixed.qdot0);  // 3-axis path, 2-axis robot
  EXPECT_TRUE(contains(m, {"trajectory", "3", "2", "planar_arm"})) << m;
  m = make(mobile, *fixed.trajectory, c3, mobile.q0, mobile.qdot0);
  EXPECT_TRUE(contains(m, {"trajectory", "mobile_arm"})) << m;
  m = make(fixed, *fixed.trajectory, c3, fixed.q0, fixed.qdot0);  // 3-joint law, 2-joint robot
  EXPECT_TRUE(contains(m, {"tmtj", "3 joints", "planar_arm"})) << m;
  m = make(mobile, *mobile.trajectory, c2, mobile.q0, mobile.qdot0);
  EXPECT_TRUE(contains(m, {"tj", "2 joints", "mobile_arm"})) << m;
  m = make(fixed, *fixed.trajectory, c23, fixed.q0, fixed.qdot0);  // right joints, 3 task axes
  EXPECT_TRUE(contains(m, {"tj", "3 task axes"})) << m;
  // And the good combinations construct.
  EXPECT_EQ(make(fixed, *fixed.trajectory, c2, fixed.q0, fixed.qdot0), "no exception");
  EXPECT_EQ(make(mobile, *mobile.trajectory, c3, mobile.q0, mobile.qdot0), "no exception");
}

}  // namespace
