/// \file bench_model.cpp
/// The full control step on the chapter's robots: forward kinematics x(q), J(q), the errors
/// e = x_des - x and edot = xdot_des - J qdot, and the law (MB also H(q), C(q, qdot) and
/// Jdot qdot), from a pool of 64 states near the chapter's paths:
///   fullstep/<fixed_base|mobile_base>/<law>            fixed-size types, the closed-form
///                                                      functions of namespace planar_arm /
///                                                      mobile_arm (kinematics(); MB
///                                                      all_terms(): one set of sines and
///                                                      cosines per step)
///   fullstep/<fixed_base|mobile_base>/<law>/interface  what the simulator does: the Model
///                                                      interface (virtual, ModelData) and
///                                                      the run-time-sized Controller

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bench_util.hpp"
#include "tmtj/control/controller.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"

namespace tmtj::bench {
namespace {

template <int N>
struct RobotState {
  Eigen::Matrix<double, N, 1> q, qdot, x_des, xdot_des, xddot_des;
};

/// States scattered around the chapter's start (fixed base: q = (0.03, pi/2); mobile base:
/// q = (1, -0.4036, pi)) with desired values near the actual ones.
template <int N, typename Fk>
std::vector<RobotState<N>> make_states(const Eigen::Matrix<double, N, 1>& q0, Fk fk) {
  std::mt19937_64 rng(0xbe7c4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<RobotState<N>> v(kPool);
  for (auto& s : v) {
    for (int i = 0; i < N; ++i) {
      s.q(i) = q0(i) + 0.3 * u(rng);
      s.qdot(i) = u(rng);
      s.xdot_des(i) = 0.5 * u(rng);
      s.xddot_des(i) = 0.5 * u(rng);
    }
    s.x_des = fk(s.q);
    for (int i = 0; i < N; ++i) s.x_des(i) += 0.05 * u(rng);
  }
  return v;
}

/// Fixed-size full step. `Robot` supplies the closed-form functions for N = 2 or 3.
template <int N, typename Law, typename Robot>
void bench_full_step(benchmark::State& state, Law law, const Robot& robot, double target_ns) {
  constexpr bool kMb = requires(typename Law::Input in) { in.H; };
  const auto states = make_states<N>(robot.q0(), [&](const auto& q) { return robot.position(q); });
  auto in = law.make_input();
  auto out = law.make_output();
  typename Robot::Terms terms{};
  std::size_t k = 0;
  int bad = 0;
  for (auto _ : state) {
    const RobotState<N>& s = states[k];
    // One set of sines and cosines per step, as the Model's kinematics() / all_terms().
    if constexpr (kMb) robot.all_terms(s.q, s.qdot, terms);
    else robot.kinematics(s.q, terms);
    in.J = terms.J;
    in.e = s.x_des - terms.x;
    in.edot = s.xdot_des;
    in.edot.noalias() -= in.J * s.qdot;
    if constexpr (kMb) {
      in.H = terms.H;
      in.C = terms.C;
      in.jdot_qdot = terms.jdot_qdot;
      in.xddot_des = s.xddot_des;
    }
    bad += law.update(in, out) != Status::Ok;
    benchmark::DoNotOptimize(out);
    k = (k + 1) & (kPool - 1);
  }
  state.counters["target_ns"] = target_ns;
  if (bad != 0) state.SkipWithError("a step did not return Status::Ok");
}

/// The simulator's path: Model::kinematics (virtual, ModelData), or for MB Model::all_terms,
/// and the Controller (std::variant of run-time-sized laws).
template <int N, typename Robot>
void bench_interface_step(benchmark::State& state, Controller ctrl, const Model& model,
                          const Robot& robot) {
  const auto states = make_states<N>(robot.q0(), [&](const auto& q) { return robot.position(q); });
  ModelData data = model.make_data();
  auto in = ctrl.make_input();
  auto out = ctrl.make_output();
  std::vector<Eigen::VectorXd> q(kPool), qdot(kPool), xd(kPool), xdd(kPool), xddd(kPool);
  for (int i = 0; i < kPool; ++i) {
    q[i] = states[i].q;
    qdot[i] = states[i].qdot;
    xd[i] = states[i].x_des;
    xdd[i] = states[i].xdot_des;
    xddd[i] = states[i].xddot_des;
  }
  std::size_t k = 0;
  int bad = 0;
  for (auto _ : state) {
    if (ctrl.needs_dynamics()) model.all_terms(q[k], qdot[k], data);  // as the Simulation
    else model.kinematics(q[k], data);
    in.e = xd[k] - data.x;
    in.edot = xdd[k];
    in.edot.noalias() -= data.J * qdot[k];
    in.J = data.J;
    if (ctrl.needs_dynamics()) {
      in.xddot_des = xddd[k];
      in.H = data.H;
      in.C = data.C;
      in.jdot_qdot = data.jdot_qdot;
    }
    bad += ctrl.update(in, out) != Status::Ok;
    benchmark::DoNotOptimize(out);
    k = (k + 1) & (kPool - 1);
  }
  if (bad != 0) state.SkipWithError("a step did not return Status::Ok");
}

struct FixedBase {
  PlanarArmParams p;
  Eigen::Vector2d q0() const { return {0.03, std::numbers::pi / 2}; }
  Eigen::Vector2d position(const Eigen::Vector2d& q) const { return planar_arm::position(p, q); }
  Eigen::Matrix2d jacobian(const Eigen::Vector2d& q) const { return planar_arm::jacobian(p, q); }
  using Terms = planar_arm::Terms;
  void kinematics(const Eigen::Vector2d& q, Terms& t) const { planar_arm::kinematics(p, q, t); }
  void all_terms(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, Terms& t) const { planar_arm::all_terms(p, q, qd, t); }
  Eigen::Matrix2d inertia(const Eigen::Vector2d& q) const { return planar_arm::inertia(p, q); }
  Eigen::Vector2d bias(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const { return planar_arm::bias(p, q, qd); }
  Eigen::Vector2d jdot_qdot(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const { return planar_arm::jdot_qdot(p, q, qd); }
};

struct MobileBase {
  MobileArmParams p;
  Eigen::Vector3d q0() const { return {1.0, -0.403599, std::numbers::pi}; }
  Eigen::Vector3d position(const Eigen::Vector3d& q) const { return mobile_arm::position(p, q); }
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& q) const { return mobile_arm::jacobian(p, q); }
  using Terms = mobile_arm::Terms;
  void kinematics(const Eigen::Vector3d& q, Terms& t) const { mobile_arm::kinematics(p, q, t); }
  void all_terms(const Eigen::Vector3d& q, const Eigen::Vector3d& qd, Terms& t) const { mobile_arm::all_terms(p, q, qd, t); }
  Eigen::Matrix3d inertia(const Eigen::Vector3d& q) const { return mobile_arm::inertia(p, q); }
  Eigen::Vector3d bias(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) const { return mobile_arm::bias(p, q, qd); }
  Eigen::Vector3d jdot_qdot(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) const { return mobile_arm::jdot_qdot(p, q, qd); }
};

template <int N, typename Robot>
void register_robot(const std::string& name, const Robot& robot, const Model& model) {
  const std::string base = "fullstep/" + name + "/";
  const double tmtj_target = N == 2 ? kTargetFullStepFixedTmtjNs : 0.0;
  benchmark::RegisterBenchmark((base + "tj").c_str(), [=](benchmark::State& s) {
    bench_full_step<N>(s, TjLaw<N, N>(tj_params<N>(N), N), robot, 0.0);
  });
  benchmark::RegisterBenchmark((base + "mtj").c_str(), [=](benchmark::State& s) {
    bench_full_step<N>(s, MtjLaw<N, N>(mtj_params<N>(N), N), robot, 0.0);
  });
  benchmark::RegisterBenchmark((base + "tmtj").c_str(), [=](benchmark::State& s) {
    bench_full_step<N>(s, TmtjLaw<N, N>(tmtj_params<N>(N), N), robot, tmtj_target);
  });
  benchmark::RegisterBenchmark((base + "mb").c_str(), [=](benchmark::State& s) {
    bench_full_step<N>(s, MbLaw<N, N>(mb_params<N>(N, false), N), robot, 0.0);
  });
  benchmark::RegisterBenchmark((base + "mb_joint").c_str(), [=](benchmark::State& s) {
    bench_full_step<N>(s, MbLaw<N, N>(mb_params<N>(N, true), N), robot, 0.0);
  });
  // The run-time-sized path for TMTJ and MB (the simulator's).
  const Model* m = &model;
  benchmark::RegisterBenchmark((base + "tmtj/interface").c_str(), [=](benchmark::State& s) {
    bench_interface_step<N>(s, Controller(TmtjLaw<>(tmtj_params<Dynamic>(N), N)), *m, robot);
  });
  benchmark::RegisterBenchmark((base + "mb/interface").c_str(), [=](benchmark::State& s) {
    bench_interface_step<N>(s, Controller(MbLaw<>(mb_params<Dynamic>(N, false), N)), *m, robot);
  });
}

[[maybe_unused]] const bool registered = [] {
  static const PlanarArm fixed_model;
  static const MobileArm mobile_model;
  register_robot<2>("fixed_base", FixedBase{}, fixed_model);
  register_robot<3>("mobile_base", MobileBase{}, mobile_model);
  return true;
}();

}  // namespace
}  // namespace tmtj::bench
