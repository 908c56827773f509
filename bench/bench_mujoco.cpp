/// \file bench_mujoco.cpp
/// The MuJoCo backend (issue 5), built only with tmtj_mujoco:
///   mujoco/panda/terms_tj                 x, J of the 7-DoF Panda (pose task, m = 6) from MuJoCo:
///                                         what TJ, MTJ, TMTJ need per step
///   mujoco/panda/terms_mb                 x, J, Jdot qdot, H, C: what a model-based law needs,
///                                         in one all_terms() pass (as the Simulation asks)
///   mujoco/panda/terms_mb_separate        the same from kinematics(), jdot_qdot(), dynamics()
///   mujoco/panda/tmtj_step                terms_tj + orientation error + TMTJ update (N = 7, M = 6)
///   mujoco/panda/tmtj_step_gravity        the same with gravity compensation (+ G(q) from MuJoCo)
///   mujoco/mobile_arm/mb_step             MB on the 3-DoF mobile arm with MuJoCo-computed terms
///                                         (all_terms(), as the Simulation)
///                                         (MB needs a square J: not applicable to the Panda's
///                                         6 x 7), beside
///   closedform/mobile_arm/mb_step         the same step with the closed-form terms
///   plant/<planar_arm|mobile_arm|panda>/<rk4|mujoco>
///                                         one 10 ms control period of the plant (1 ms for the
///                                         Panda): our RK4 of the model's H, C (closed form for
///                                         the chapter's robots, MuJoCo's terms for the Panda)
///                                         against MuJoCo's own mj_step RK4

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

#include "tmtj/control/controller.hpp"
#include "tmtj/control/tmtj.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/mujoco_model.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/mujoco_plant.hpp"
#include "tmtj/sim/plant.hpp"

#ifndef TMTJ_SOURCE_DIR
#error "TMTJ_SOURCE_DIR must name the source tree (for models/)"
#endif

namespace tmtj::bench {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::filesystem::path model_file(const std::string& name) {
  return std::filesystem::path(TMTJ_SOURCE_DIR) / "models" / name;
}

VectorXd panda_q() { return (VectorXd(7) << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8).finished(); }
VectorXd panda_qdot() { return (VectorXd(7) << 0.2, -0.1, 0.3, 0.1, -0.2, 0.4, 0.1).finished(); }

const MujocoModel& panda() {
  static const MujocoModel m(model_file("panda.xml"), "ee", TaskSelection::pose());
  return m;
}

enum class Terms { task, all, separate };

void bench_panda_terms(benchmark::State& state, Terms terms) {
  const MujocoModel& p = panda();
  ModelData d = p.make_data();
  VectorXd q = panda_q();
  const VectorXd qdot = panda_qdot();
  double dq = 1e-9;
  for (auto _ : state) {
    q(0) += dq;  // a new state each time (no caching anywhere, but keep the compiler honest)
    dq = -dq;
    switch (terms) {
      case Terms::task: p.kinematics(q, d); break;
      case Terms::all: p.all_terms(q, qdot, d); break;
      case Terms::separate:
        p.kinematics(q, d);
        p.jdot_qdot(q, qdot, d);
        p.dynamics(q, qdot, d);
        break;
    }
    benchmark::DoNotOptimize(d.J.data());
    benchmark::DoNotOptimize(d.H.data());
  }
}

void bench_panda_tmtj(benchmark::State& state, bool gravity) {
  const MujocoModel& p = panda();
  ModelData d = p.make_data();
  ModelData g = p.make_data();
  MatrixXd kp = MatrixXd::Zero(6, 6), kd = MatrixXd::Zero(6, 6);
  kp.diagonal() << 2000, 2000, 2000, 50, 50, 50;
  kd.diagonal() << 100, 100, 100, 2, 2, 2;
  TmtjLaw<>::Params params;
  params.kp = kp;
  params.kd = kd;
  params.dt = 0.001;
  TmtjLaw<> law(params, 7);
  auto in = law.make_input();
  auto out = law.make_output();
  VectorXd q = panda_q();
  const VectorXd qdot = panda_qdot();
  const VectorXd zeros = VectorXd::Zero(7);
  p.kinematics(q, d);
  VectorXd x_des = d.x;
  x_des(2) += 0.01;
  x_des(5) += 0.02;
  double dq = 1e-9;
  for (auto _ : state) {
    q(0) += dq;
    dq = -dq;
    p.kinematics(q, d);
    p.task_error(x_des, d.x, in.e);
    in.edot.noalias() = -d.J * qdot;
    in.J = d.J;
    benchmark::DoNotOptimize(law.update(in, out));
    if (gravity) {
      p.dynamics(q, zeros, g);
      out.Q += g.C;
    }
    benchmark::DoNotOptimize(out.Q.data());
  }
}

template <class ModelT>
void bench_mobile_mb(benchmark::State& state, const ModelT& model) {
  ModelData d = model.make_data();
  MbLaw<>::Params params;
  params.kp = 30.0 * MatrixXd::Identity(3, 3);
  params.kd = 60.0 * MatrixXd::Identity(3, 3);
  MbLaw<> law(params, 3);
  auto in = law.make_input();
  auto out = law.make_output();
  VectorXd q = (VectorXd(3) << 1.03, -0.373599, std::numbers::pi - 0.03).finished();
  const VectorXd qdot = (VectorXd(3) << 0.5, -0.5, 0.5).finished();
  const VectorXd x_des = (VectorXd(3) << 1.0, 0.0, 2.6).finished();
  double dq = 1e-9;
  for (auto _ : state) {
    q(0) += dq;
    dq = -dq;
    model.all_terms(q, qdot, d);
    in.e = x_des - d.x;
    in.edot.noalias() = -d.J * qdot;
    in.J = d.J;
    in.H = d.H;
    in.C = d.C;
    in.jdot_qdot = d.jdot_qdot;
    benchmark::DoNotOptimize(law.update(in, out));
    benchmark::DoNotOptimize(out.Q.data());
  }
}

void bench_plant(benchmark::State& state, Plant& plant, VectorXd y0, const VectorXd& Q, double dt) {
  VectorXd y = y0;
  double t = 0.0;
  Eigen::Index k = 0;
  for (auto _ : state) {
    if (++k % 1000 == 0) {  // stay in a realistic region of the state space
      y = y0;
      t = 0.0;
    }
    benchmark::DoNotOptimize(plant.advance(y, Q, t, dt, 1));
    t += dt;
  }
  state.counters["periods_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

[[maybe_unused]] const bool registered = [] {
  benchmark::RegisterBenchmark("mujoco/panda/terms_tj",
                               [](benchmark::State& s) { bench_panda_terms(s, Terms::task); });
  benchmark::RegisterBenchmark("mujoco/panda/terms_mb",
                               [](benchmark::State& s) { bench_panda_terms(s, Terms::all); });
  benchmark::RegisterBenchmark("mujoco/panda/terms_mb_separate",
                               [](benchmark::State& s) { bench_panda_terms(s, Terms::separate); });
  benchmark::RegisterBenchmark("mujoco/panda/tmtj_step",
                               [](benchmark::State& s) { bench_panda_tmtj(s, false); });
  benchmark::RegisterBenchmark("mujoco/panda/tmtj_step_gravity",
                               [](benchmark::State& s) { bench_panda_tmtj(s, true); });
  benchmark::RegisterBenchmark("mujoco/mobile_arm/mb_step", [](benchmark::State& s) {
    static const MujocoModel m(model_file("mobile_arm.xml"), "ee", TaskSelection::planar_pose());
    bench_mobile_mb(s, m);
  });
  benchmark::RegisterBenchmark("closedform/mobile_arm/mb_step", [](benchmark::State& s) {
    static const MobileArm m;
    bench_mobile_mb(s, m);
  });

  struct PlantCase {
    std::string robot;
    std::string file;
    std::string task;
    VectorXd q, qdot, Q;
    double dt;
  };
  static const std::vector<PlantCase> cases = {
      {"planar_arm", "planar_arm.xml", "planar", (VectorXd(2) << 0.03, 1.5707963).finished(),
       (VectorXd(2) << 1.5, -1.0).finished(), (VectorXd(2) << 3.0, -1.0).finished(), 0.01},
      {"mobile_arm", "mobile_arm.xml", "planar_pose",
       (VectorXd(3) << 1.03, -0.373599, 3.1115927).finished(),
       (VectorXd(3) << 0.5, -0.5, 0.5).finished(), (VectorXd(3) << 4.0, -3.0, 1.5).finished(),
       0.01},
      {"panda", "panda.xml", "pose", panda_q(), panda_qdot(), VectorXd::Zero(7), 0.001}};
  for (const PlantCase& c : cases) {
    for (const std::string plant : {"rk4", "mujoco"}) {
      benchmark::RegisterBenchmark(("plant/" + c.robot + "/" + plant).c_str(),
                                   [&c, plant](benchmark::State& s) {
        const MujocoModel mj(model_file(c.file), "ee", TaskSelection::parse(c.task));
        std::unique_ptr<Model> closed;
        if (c.robot == "planar_arm") closed = std::make_unique<PlanarArm>();
        if (c.robot == "mobile_arm") closed = std::make_unique<MobileArm>();
        const Model& model = closed ? *closed : static_cast<const Model&>(mj);
        std::unique_ptr<Plant> p;
        if (plant == "rk4") p = std::make_unique<ClosedFormRk4Plant>(model);
        else p = std::make_unique<MujocoPlant>(mj);
        const Eigen::Index n = model.dof();
        VectorXd y0(2 * n + 1);
        y0 << c.q, c.qdot, 0.0;
        bench_plant(s, *p, y0, c.Q, c.dt);
      });
    }
  }
  return true;
}();

}  // namespace
}  // namespace tmtj::bench
