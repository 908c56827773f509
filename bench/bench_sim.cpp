/// \file bench_sim.cpp
/// The closed loop: the library's Simulation (measure, kinematics, law, actuator, log, RK4)
/// on the chapter's robots, and batches of independent 20 s runs over 1 and 2 threads.
///   closedloop/<fixed_base|mobile_base>/<law>   control steps per second, one 20 s run per
///                                               iteration (construction not timed)
///   closedloop_ref/fixed_base/tmtj              the same loop's arithmetic alone: the same
///                                               model functions, law, RK4 and trajectory at
///                                               fixed size; no log, no noise, no interfaces
///   batch/paper28/threads:T                     the 28 paper simulations (7 experiments of
///                                               docs/interpretations x 4 laws), 20 s each,
///                                               construction included, over T threads; each
///                                               thread hands its last run's log memory to
///                                               its next run (Simulation's `storage`)
///   batch/paper28_fresh_logs/threads:T          the same 28 with a new log allocated (and
///                                               freed) by every run
///   batch/many112/threads:T                     4 seeds x the 28: 112 runs, over T threads

#include <benchmark/benchmark.h>

#include <atomic>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.hpp"
#include "tmtj/control/controller.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/rk4.hpp"
#include "tmtj/sim/simulator.hpp"
#include "tmtj/sim/trajectory.hpp"

namespace tmtj::bench {
namespace {

// ---------------------------------------------------------------------------------------------
// The chapter's experiments (docs: the interpretations file's experiment table).

struct Robots {
  PlanarArm fixed;
  PlanarArm vertical{[] {
    PlanarArmParams p;
    p.gravity = Eigen::Vector2d(0.0, -9.81);
    return p;
  }()};
  MobileArm mobile;
  PerturbedCircle circle{PerturbedCircleParams{}, PhaseParams{}};
  Ellipse ellipse{EllipseParams{}, PhaseParams{}};
  Ellipse ellipse_rising{EllipseParams{}, [] {
    PhaseParams p;
    p.kind = PhaseParams::Kind::rising;
    p.w = 1.0;
    p.w_final = 3.0;
    p.tau = 1.0;
    return p;
  }()};
};

const Robots& robots() {
  static const Robots r;
  return r;
}

enum class Law { tj, mtj, tmtj, mb };
constexpr Law kLaws[] = {Law::tj, Law::mtj, Law::tmtj, Law::mb};
const char* law_name(Law l) {
  switch (l) {
    case Law::tj: return "tj";
    case Law::mtj: return "mtj";
    case Law::tmtj: return "tmtj";
    case Law::mb: return "mb";
  }
  return "?";
}

Controller make_controller(Law l, Eigen::Index n) {
  Eigen::VectorXd e_max = Eigen::VectorXd::Ones(n), edot_max = Eigen::VectorXd::Constant(n, 10.0);
  if (n == 3) {
    e_max(2) = 3.0;
    edot_max(2) = 30.0;
  }
  switch (l) {
    case Law::tj: return Controller(TjLaw<>(tj_params<Dynamic>(n), n));
    case Law::mtj: return Controller(MtjLaw<>({diag_gain<Dynamic>(n, 30.0), diag_gain<Dynamic>(n, 60.0), e_max, edot_max}, n));
    case Law::tmtj: return Controller(TmtjLaw<>(tmtj_params<Dynamic>(n), n));
    case Law::mb: return Controller(MbLaw<>(mb_params<Dynamic>(n, false), n));
  }
  return Controller(TjLaw<>(tj_params<Dynamic>(n), n));
}

struct Experiment {
  const char* id;
  const Model* model;
  const Trajectory* path;
  SimConfig config;
  Eigen::VectorXd q0, qdot0;
};

std::vector<Experiment> experiments() {
  const Robots& r = robots();
  const Eigen::Vector2d fq0(0.03, std::numbers::pi / 2), fqd0(1.5, -1.0);
  const Eigen::Vector3d mq0(1.0 + 0.03, -0.403599 + 0.03, std::numbers::pi - 0.03), mqd0(0.5, -0.5, 0.5);
  std::vector<Experiment> v;
  SimConfig nominal;
  v.push_back({"fig11_3_fixed_nominal", &r.fixed, &r.circle, nominal, fq0, fqd0});
  SimConfig dconst;
  dconst.disturbance.kind = ActuatorDisturbance::Kind::constant;
  v.push_back({"fig11_4_fixed_disturbance_const", &r.fixed, &r.circle, dconst, fq0, fqd0});
  SimConfig duni;
  duni.disturbance.kind = ActuatorDisturbance::Kind::uniform;
  v.push_back({"fig11_4_fixed_disturbance_uniform", &r.fixed, &r.circle, duni, fq0, fqd0});
  SimConfig noise;
  noise.noise.qdot_relative = 0.01;
  v.push_back({"fig11_5_fixed_noise", &r.fixed, &r.circle, noise, fq0, fqd0});
  v.push_back({"fig11_7_mobile_nominal", &r.mobile, &r.ellipse, nominal, mq0, mqd0});
  v.push_back({"fig11_8_mobile_increasing_w", &r.mobile, &r.ellipse_rising, nominal, mq0, mqd0});
  v.push_back({"ext_fixed_gravity", &r.vertical, &r.circle, nominal, fq0, fqd0});
  return v;
}

/// One run from construction to the end; returns the number of control steps done. With
/// `reuse`, the run takes over `spare`'s memory for its log and leaves its own log there (a
/// sweep's pattern); without, each run allocates a new log and frees it at the end.
Eigen::Index run_one(const Experiment& x, Law l, std::uint64_t seed, SimLog& spare, bool reuse) {
  Controller c = make_controller(l, x.model->dof());
  SimConfig cfg = x.config;
  cfg.seed = seed;
  SimResult r = simulate(*x.model, *x.path, c, cfg, x.q0, x.qdot0, nullptr,
                         reuse ? std::move(spare) : SimLog{});
  const Eigen::Index samples = r.log.samples;
  if (reuse) spare = std::move(r.log);
  return samples;
}

// ---------------------------------------------------------------------------------------------

void bench_closed_loop(benchmark::State& state, int experiment, Law l) {
  const Experiment x = experiments()[static_cast<std::size_t>(experiment)];
  std::int64_t steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Controller c = make_controller(l, x.model->dof());
    auto sim = std::make_unique<Simulation>(*x.model, *x.path, c, x.config, x.q0, x.qdot0);
    state.ResumeTiming();
    std::int64_t k = 0;
    while (sim->step()) ++k;
    steps += k + 1;  // the last call processes the final sample, then reports done
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
  state.SetItemsProcessed(steps);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  const bool target = experiment == 0 && l == Law::tmtj;
  state.counters["target_steps_per_s"] = target ? kTargetClosedLoopStepsPerS : 0.0;
}

/// Fixed-size reference: the fixed-base arm's loop with only its arithmetic. The same
/// functions as the library's loop (PlanarArm's kinematics and forward_dynamics_fixed(),
/// called on the concrete final class, so not through the Model interface; TmtjLaw<2, 2> itself, not the
/// Controller; the same RK4 and energy state; the same trajectory), with everything that is
/// not arithmetic removed: no log, no noise or disturbance branches, no run-time sizes. The
/// gap between this and closedloop/fixed_base/tmtj is what the Simulation's bookkeeping costs.
void bench_closed_loop_ref(benchmark::State& state) {
  const PlanarArm& arm = robots().fixed;
  const PerturbedCircle& path = robots().circle;
  using V2 = Eigen::Vector2d;
  using V5 = Eigen::Matrix<double, 5, 1>;
  constexpr double dt = 0.01;
  constexpr int kSamples = 2001;
  ModelData data = arm.make_data();
  std::int64_t steps = 0;
  double checksum = 0.0;
  for (auto _ : state) {
    TmtjLaw<2, 2> law(tmtj_params<2>(2), 2);
    auto in = law.make_input();
    auto out = law.make_output();
    V5 y;
    y << 0.03, std::numbers::pi / 2, 1.5, -1.0, 0.0;
    V2 xd, xdd, xddd;
    V2 qa = V2::Zero();
    TrajectoryData desired;  // as the Simulation holds
    auto f = [&](double, const V5& s, V5& d) noexcept {
      const V2 q = s.head<2>(), qd = s.segment<2>(2);
      const V2 qdd = arm.forward_dynamics_fixed(q, qd, qa, data);  // as ClosedFormRk4Plant
      d << qd, qdd, (qa.array() * qd.array()).abs().sum();
    };
    BasicRk4Workspace<V5> ws;
    for (int k = 0; k < kSamples; ++k) {
      const double t = k * dt;
      arm.kinematics(y.head<2>(), data);
      path.evaluate_tracked(t, desired, xd, xdd, xddd);
      in.e = xd - data.x;
      in.J = data.J;
      in.edot = xdd;
      in.edot.noalias() -= in.J * y.segment<2>(2);
      (void)law.update(in, out);
      qa = out.Q;
      if (k + 1 == kSamples) break;
      arm.anchor_trig(y.head<2>(), data);  // as ClosedFormRk4Plant does
      rk4_step(f, t, dt, y, ws);
    }
    checksum += y(0);
    steps += kSamples;
  }
  benchmark::DoNotOptimize(checksum);
  state.SetItemsProcessed(steps);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["target_steps_per_s"] = 0.0;
}

/// `runs` copies of the 28 paper simulations (seed 7, 8, ...), each constructed and run,
/// spread over `threads` std::threads pulling from one atomic counter. Real (wall) time.
void bench_batch(benchmark::State& state, int copies, bool reuse_logs = true) {
  const int threads = static_cast<int>(state.range(0));
  const std::vector<Experiment> xs = experiments();
  const int per_copy = static_cast<int>(xs.size()) * 4;
  const int total = per_copy * copies;
  std::int64_t steps = 0;
  for (auto _ : state) {
    std::atomic<int> next{0};
    std::atomic<std::int64_t> done_steps{0};
    auto worker = [&] {
      std::int64_t local = 0;
      SimLog spare;  // one log's memory per thread, handed from run to run
      for (int i = next.fetch_add(1); i < total; i = next.fetch_add(1)) {
        const int copy = i / per_copy, j = i % per_copy;
        local += run_one(xs[static_cast<std::size_t>(j / 4)], kLaws[j % 4],
                         7 + static_cast<std::uint64_t>(copy), spare, reuse_logs);
      }
      done_steps += local;
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    steps += done_steps.load();
  }
  state.SetItemsProcessed(steps);
  state.counters["runs"] = static_cast<double>(total);
  state.counters["threads"] = static_cast<double>(threads);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["target_ms"] = copies == 1 && threads == 1 && reuse_logs ? kTargetPaperBatchMs : 0.0;
}

[[maybe_unused]] const bool registered = [] {
  for (Law l : kLaws) {
    benchmark::RegisterBenchmark((std::string("closedloop/fixed_base/") + law_name(l)).c_str(),
                                 [l](benchmark::State& s) { bench_closed_loop(s, 0, l); })
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("closedloop/mobile_base/") + law_name(l)).c_str(),
                                 [l](benchmark::State& s) { bench_closed_loop(s, 4, l); })
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("closedloop_ref/fixed_base/tmtj", bench_closed_loop_ref)
      ->Unit(benchmark::kMicrosecond);
  // The fresh-log batch first: glibc adapts when it hands freed memory back to the kernel to
  // what the process freed before, so after the other batches it would look cheaper than a
  // program that runs a sweep from its start sees it.
  benchmark::RegisterBenchmark("batch/paper28_fresh_logs",
                               [](benchmark::State& s) { bench_batch(s, 1, false); })
      ->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("batch/paper28", [](benchmark::State& s) { bench_batch(s, 1); })
      ->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("batch/many112", [](benchmark::State& s) { bench_batch(s, 4); })
      ->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace tmtj::bench
