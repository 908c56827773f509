// Real-time guarantees: no heap allocation in the laws' update() (fixed and run-time sizes,
// directly and through Controller), in Simulation::step() (every option that adds work
// switched on), in the models' per-state calls and in the trajectories' evaluate(); and
// update() never hands out a non-finite command, whatever it is fed.
//
// The allocation counter (alloc_counter.{hpp,cpp}) replaces malloc & co. and operator
// new/delete for this whole executable. Under AddressSanitizer it is compiled out and the
// allocation tests skip; the robustness tests still run.
//
// Pattern: everything is built and every input prepared before an AllocationGuard is armed;
// inside the guard only the calls under test run (no gtest assertions, which may allocate);
// the results are checked after the guard has stopped.

#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 at -O2/-O3 reports -Wmaybe-uninitialized inside Eigen for the fixed-size
// PartialPivLU the fixed-size MbLaw holds (include/tmtj/control/lu_solver.hpp). Not this
// test's doing; silenced here so -DTMTJ_WERROR=ON Release builds.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <malloc.h>
#include <memory>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "alloc_counter.hpp"
#include "tmtj/control/controller.hpp"
#include "tmtj/control/joint_terms.hpp"
#include "tmtj/control/mb.hpp"
#include "tmtj/control/mtj.hpp"
#include "tmtj/control/tj.hpp"
#include "tmtj/control/tmtj.hpp"
#include "tmtj/model/mobile_arm.hpp"
#include "tmtj/model/planar_arm.hpp"
#include "tmtj/sim/plant.hpp"
#include "tmtj/sim/simulator.hpp"
#include "tmtj/sim/trajectory.hpp"

namespace {

using tmtj::Controller;
using tmtj::Dynamic;
using tmtj::LawKind;
using tmtj::MbLaw;
using tmtj::MtjLaw;
using tmtj::Status;
using tmtj::TjLaw;
using tmtj::TmtjLaw;
using tmtj_test::AllocationGuard;
using tmtj_test::escape;
using Eigen::Index;

#define SKIP_WITHOUT_ALLOCATION_COUNTER()                                                     \
  do {                                                                                       \
    if (!tmtj_test::kAllocationCountingAvailable)                                            \
      GTEST_SKIP() << "allocation counting is compiled out: a sanitizer (ASan/TSan/MSan) "   \
                      "replaces malloc in this build";                                       \
  } while (0)

// =============================================================================================
// The counter itself: it must be able to fail.

TEST(AllocationCounter, CountsVectorPushBackAndEigenVector) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  std::vector<int> v;
  AllocationGuard g1;
  v.push_back(1);
  escape(v.data());
  const auto c1 = g1.stop();
  EXPECT_GE(c1.allocations, 1u) << "std::vector::push_back into an empty vector allocates";

  AllocationGuard g2;
  {
    Eigen::VectorXd x(100);
    escape(x.data());
  }
  const auto c2 = g2.stop();
  EXPECT_GE(c2.allocations, 1u) << "Eigen::VectorXd(100) allocates";
  EXPECT_GE(c2.deallocations, 1u) << "and frees on destruction";

  // A dynamic-size Eigen temporary, the typical hidden allocation.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(4, 4);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(4);
  Eigen::VectorXd r(4);
  AllocationGuard g3;
  r = a * b;  // without noalias() Eigen evaluates the product into a heap temporary
  escape(r.data());
  EXPECT_GE(g3.stop().allocations, 1u);
}

TEST(AllocationCounter, CountsEveryEntryPoint) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  struct Case {
    const char* name;
    void (*run)();
  };
  const Case cases[] = {
      {"malloc/free", [] { void* p = std::malloc(24); escape(p); std::free(p); }},
      {"calloc/free", [] { void* p = std::calloc(3, 8); escape(p); std::free(p); }},
      {"realloc", [] { void* p = std::realloc(nullptr, 16); escape(p); p = std::realloc(p, 4096); escape(p); std::free(p); }},
      {"posix_memalign", [] { void* p = nullptr; if (posix_memalign(&p, 64, 100) == 0) { escape(p); std::free(p); } }},
      {"aligned_alloc", [] { void* p = std::aligned_alloc(64, 128); escape(p); std::free(p); }},
      {"memalign", [] { void* p = memalign(32, 40); escape(p); std::free(p); }},
      {"new/delete", [] { int* p = new int(3); escape(p); delete p; }},
      {"new[]/delete[]", [] { double* p = new double[7]; escape(p); delete[] p; }},
      {"nothrow new", [] { int* p = new (std::nothrow) int(4); escape(p); delete p; }},
      {"aligned new", [] { struct alignas(128) Big { double d[4]; }; Big* p = new Big; escape(p); delete p; }},
      {"make_unique", [] { auto p = std::make_unique<std::array<double, 50>>(); escape(p.get()); }},
      {"std::string", [] { std::string s(200, 'x'); escape(s.data()); }},
  };
  for (const Case& c : cases) {
    AllocationGuard g;
    c.run();
    const auto counts = g.stop();
    EXPECT_GE(counts.allocations, 1u) << c.name;
    EXPECT_GE(counts.deallocations, 1u) << c.name;
  }
}

TEST(AllocationCounter, CountsOnlyWhileArmed) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  AllocationGuard empty;
  EXPECT_EQ(empty.stop().allocations, 0u) << "the guard itself must not allocate";

  AllocationGuard g;
  void* p = std::malloc(10);
  escape(p);
  EXPECT_EQ(g.allocations(), 1u);
  const auto counts = g.stop();
  void* q = std::malloc(10);  // after stop: not counted
  escape(q);
  std::free(q);
  std::free(p);
  EXPECT_EQ(counts.allocations, 1u);
  EXPECT_EQ(counts.deallocations, 0u);
  EXPECT_EQ(g.stop().allocations, 1u) << "stop() is idempotent";

  // Fixed-size Eigen arithmetic lives on the stack.
  Eigen::Matrix<double, 7, 7> A = Eigen::Matrix<double, 7, 7>::Random();
  Eigen::Matrix<double, 7, 1> x = Eigen::Matrix<double, 7, 1>::Random();
  AllocationGuard h;
  x = A * x;
  escape(x.data());
  EXPECT_EQ(h.stop().allocations, 0u);
}

// =============================================================================================
// Random inputs.

using Rng = std::mt19937_64;

template <typename D>
void fill_uniform(Eigen::DenseBase<D>& x, Rng& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j) x(i, j) = u(rng);
}

Eigen::MatrixXd spd(Index n, Rng& rng, double scale) {
  Eigen::MatrixXd a(n, n);
  fill_uniform(a, rng, -1.0, 1.0);
  return scale * (a * a.transpose() + static_cast<double>(n) * Eigen::MatrixXd::Identity(n, n));
}

Eigen::MatrixXd gain(Index m, double value, bool full, Rng& rng) {
  if (!full) return value * Eigen::MatrixXd::Identity(m, m);
  return spd(m, rng, value / static_cast<double>(m));
}

/// A well-conditioned input of the law's shapes; `In` is a TaskInput or MbInput.
template <typename In>
void randomize_task(In& in, Index n, Index m, Rng& rng) {
  fill_uniform(in.e, rng, -0.5, 0.5);
  fill_uniform(in.edot, rng, -2.0, 2.0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(m, n);
  Eigen::MatrixXd noise(m, n);
  fill_uniform(noise, rng, -0.3, 0.3);
  in.J = J + noise;
}

template <typename In>
void randomize_mb(In& in, Index n, Index m, Rng& rng) {
  randomize_task(in, n, m, rng);
  fill_uniform(in.xddot_des, rng, -3.0, 3.0);
  in.H = spd(n, rng, 1.0);
  fill_uniform(in.C, rng, -5.0, 5.0);
  fill_uniform(in.jdot_qdot, rng, -1.0, 1.0);
}

/// The inputs a law's update() is fed under the guard: mostly good ones, plus the failure
/// paths (non-finite input, overflowing output, singular Jacobian), which must not allocate
/// either.
template <typename Law, typename In>
std::vector<In> make_inputs(const In& prototype, Index n, Index m, Rng& rng, bool mb) {
  std::vector<In> inputs(60, prototype);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    In& in = inputs[k];
    if constexpr (requires { in.H; }) {
      if (mb) randomize_mb(in, n, m, rng);
      else randomize_task(in, n, m, rng);
    } else {
      randomize_task(in, n, m, rng);
    }
  }
  inputs[20].e(0) = std::numeric_limits<double>::quiet_NaN();         // NonFiniteInput
  inputs[30].J(0, 0) = 1e300;                                           // NonFiniteOutput
  inputs[30].e(0) = 1e300;
  inputs[40].J.setZero();                                              // MB: SingularJacobian
  return inputs;
}

struct UpdateRun {
  std::size_t allocations = 0;
  std::size_t ok = 0;
  std::size_t not_ok = 0;
};

template <typename Law, typename In, typename Out>
UpdateRun run_updates(Law& law, const std::vector<In>& inputs, Out& out) {
  std::vector<Status> statuses(inputs.size(), Status::Ok);
  AllocationGuard g;
  for (std::size_t k = 0; k < inputs.size(); ++k) statuses[k] = law.update(inputs[k], out);
  UpdateRun r;
  r.allocations = g.stop().allocations;
  for (Status s : statuses) (s == Status::Ok ? r.ok : r.not_ok)++;
  return r;
}

// ---- law builders (N, M compile-time or Dynamic; n, m the run-time sizes) ----

template <int N, int M>
TjLaw<N, M> make_tj(Index n, Index m, bool full, Rng& rng) {
  typename TjLaw<N, M>::Params p;
  p.kp = gain(m, 30.0, full, rng);
  p.kd = gain(m, 60.0, full, rng);
  return TjLaw<N, M>(p, n);
}

template <int N, int M>
MtjLaw<N, M> make_mtj(Index n, Index m, bool full, Rng& rng) {
  typename MtjLaw<N, M>::Params p;
  p.kp = gain(m, 30.0, full, rng);
  p.kd = gain(m, 60.0, full, rng);
  p.e_max = Eigen::VectorXd::Constant(m, 1.0);
  p.edot_max = Eigen::VectorXd::Constant(m, 10.0);
  return MtjLaw<N, M>(p, n);
}

template <int N, int M>
TmtjLaw<N, M> make_tmtj(Index n, Index m, bool full, Rng& rng, double s = 1.5, bool filter = true) {
  typename TmtjLaw<N, M>::Params p;
  p.kp = gain(m, 30.0, full, rng);
  p.kd = gain(m, 60.0, full, rng);
  p.r = 1.5;
  p.s = s;
  p.filter = filter;
  return TmtjLaw<N, M>(p, n);
}

template <int N>
MbLaw<N, N> make_mb(Index n, bool full, Rng& rng, typename MbLaw<N, N>::Form form) {
  typename MbLaw<N, N>::Params p;
  p.kp = gain(n, 30.0, full, rng);
  p.kd = gain(n, 60.0, full, rng);
  p.form = form;
  return MbLaw<N, N>(p, n);
}

/// Runs every flavour of the task-space laws with compile-time sizes N, M (or Dynamic with
/// run-time n, m) and expects no allocation.
template <int N, int M>
void check_task_laws(Index n, Index m) {
  Rng rng(1000 + static_cast<unsigned>(n * 10 + m));
  for (bool full : {false, true}) {
    SCOPED_TRACE(std::string(full ? "full" : "diagonal") + " gains, n = " + std::to_string(n) +
                 ", m = " + std::to_string(m));
    {
      auto law = make_tj<N, M>(n, m, full, rng);
      auto in = make_inputs<decltype(law)>(law.make_input(), n, m, rng, false);
      auto out = law.make_output();
      const UpdateRun r = run_updates(law, in, out);
      EXPECT_EQ(r.allocations, 0u) << "TjLaw::update";
      EXPECT_GT(r.ok, 0u);
      EXPECT_GT(r.not_ok, 0u);
    }
    {
      auto law = make_mtj<N, M>(n, m, full, rng);
      auto in = make_inputs<decltype(law)>(law.make_input(), n, m, rng, false);
      auto out = law.make_output();
      const UpdateRun r = run_updates(law, in, out);
      EXPECT_EQ(r.allocations, 0u) << "MtjLaw::update";
      EXPECT_GT(r.ok, 0u);
    }
    for (double s : {1.5, 1.0, 2.0, 1.7}) {
      for (bool filter : {true, false}) {
        auto law = make_tmtj<N, M>(n, m, full, rng, s, filter);
        auto in = make_inputs<decltype(law)>(law.make_input(), n, m, rng, false);
        auto out = law.make_output();
        const UpdateRun r = run_updates(law, in, out);
        EXPECT_EQ(r.allocations, 0u) << "TmtjLaw::update, s = " << s << ", filter = " << filter;
        EXPECT_GT(r.ok, 0u);
      }
    }
  }
}

template <int N>
void check_mb_law(Index n) {
  Rng rng(2000 + static_cast<unsigned>(n));
  using Form = typename MbLaw<N, N>::Form;
  for (Form form : {Form::task_space, Form::joint_space}) {
    for (bool full : {false, true}) {
      SCOPED_TRACE(std::string(form == Form::task_space ? "task_space" : "joint_space") +
                   (full ? ", full" : ", diagonal") + " gains, n = " + std::to_string(n));
      auto law = make_mb<N>(n, full, rng, form);
      auto in = make_inputs<decltype(law)>(law.make_input(), n, n, rng, true);
      auto out = law.make_output();
      const UpdateRun r = run_updates(law, in, out);
      EXPECT_EQ(r.allocations, 0u) << "MbLaw::update";
      EXPECT_GT(r.ok, 0u);
      EXPECT_GE(r.not_ok, 3u) << "NaN, overflow and singular-J inputs take the safe path";
    }
  }
}

// =============================================================================================
// The laws.

TEST(NoAllocation, TaskLawsFixedSize) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  check_task_laws<2, 2>(2, 2);
  check_task_laws<3, 3>(3, 3);
  check_task_laws<6, 6>(6, 6);
  check_task_laws<7, 7>(7, 7);
  check_task_laws<7, 3>(7, 3);  // redundant arm: J is 3 x 7
  check_task_laws<6, 2>(6, 2);
}

TEST(NoAllocation, TaskLawsDynamicSize) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  for (auto [n, m] : {std::pair<Index, Index>{2, 2}, {3, 3}, {6, 6}, {7, 7}, {7, 3}, {6, 2}})
    check_task_laws<Dynamic, Dynamic>(n, m);
}

TEST(NoAllocation, MbLawFixedSize) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  check_mb_law<2>(2);
  check_mb_law<3>(3);
  check_mb_law<6>(6);
  check_mb_law<7>(7);
}

TEST(NoAllocation, MbLawDynamicSize) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  for (Index n : {2, 3, 6, 7}) check_mb_law<Dynamic>(n);
}

Controller make_controller(LawKind kind, Index n, Index m, Rng& rng, bool full = false,
                           MbLaw<>::Form form = MbLaw<>::Form::task_space) {
  switch (kind) {
    case LawKind::tj: return Controller(make_tj<Dynamic, Dynamic>(n, m, full, rng));
    case LawKind::mtj: return Controller(make_mtj<Dynamic, Dynamic>(n, m, full, rng));
    case LawKind::tmtj: return Controller(make_tmtj<Dynamic, Dynamic>(n, m, full, rng));
    case LawKind::mb: return Controller(make_mb<Dynamic>(n, full, rng, form));
  }
  throw std::logic_error("unknown law");
}

constexpr LawKind kAllLaws[] = {LawKind::tj, LawKind::mtj, LawKind::tmtj, LawKind::mb};

TEST(NoAllocation, ThroughController) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  Rng rng(3);
  for (Index n : {2, 3, 6, 7}) {
    for (LawKind kind : kAllLaws) {
      for (auto form : {MbLaw<>::Form::task_space, MbLaw<>::Form::joint_space}) {
        if (kind != LawKind::mb && form == MbLaw<>::Form::joint_space) continue;
        SCOPED_TRACE(std::string(to_string(kind)) + ", n = " + std::to_string(n) +
                     (form == MbLaw<>::Form::joint_space ? ", joint_space" : ""));
        Controller c = make_controller(kind, n, n, rng, true, form);
        auto inputs = make_inputs<Controller>(c.make_input(), n, n, rng, true);
        auto out = c.make_output();
        const UpdateRun r = run_updates(c, inputs, out);
        EXPECT_EQ(r.allocations, 0u) << "Controller::update";
        EXPECT_GT(r.ok, 0u);
        AllocationGuard g;
        c.reset();
        EXPECT_EQ(g.stop().allocations, 0u) << "Controller::reset";
      }
    }
  }
}

// =============================================================================================
// The simulator.

struct Robot {
  std::unique_ptr<tmtj::Model> model;
  std::unique_ptr<tmtj::Trajectory> trajectory;
  Eigen::VectorXd q0, qdot0;
};

Robot fixed_base() {
  Robot r;
  r.model = std::make_unique<tmtj::PlanarArm>();
  r.trajectory = std::make_unique<tmtj::PerturbedCircle>(tmtj::PerturbedCircleParams{},
                                                         tmtj::PhaseParams{});
  r.q0 = Eigen::Vector2d(0.03, std::numbers::pi / 2);
  r.qdot0 = Eigen::Vector2d(1.5, -1.0);
  return r;
}

Robot mobile_base() {
  Robot r;
  r.model = std::make_unique<tmtj::MobileArm>();
  tmtj::PhaseParams rising;
  rising.kind = tmtj::PhaseParams::Kind::rising;
  r.trajectory = std::make_unique<tmtj::Ellipse>(tmtj::EllipseParams{}, rising);
  r.q0 = Eigen::Vector3d(1.0 + 0.03, -0.403599 + 0.03, std::numbers::pi - 0.03);
  r.qdot0 = Eigen::Vector3d(0.5, -0.5, 0.5);
  return r;
}

Controller chapter_controller(LawKind kind, Index n, Index m) {
  const Eigen::MatrixXd kp = 30.0 * Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd kd = 60.0 * Eigen::MatrixXd::Identity(m, m);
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
      p.kd = kd;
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

TEST(NoAllocation, SimulationStepEveryOptionOn) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  for (bool mobile : {false, true}) {
    for (LawKind kind : kAllLaws) {
      SCOPED_TRACE(std::string(mobile ? "mobile_arm" : "planar_arm") + ", " +
                   std::string(to_string(kind)));
      Robot robot = mobile ? mobile_base() : fixed_base();
      const Index n = robot.model->dof(), m = robot.model->task_dim();
      Controller c = chapter_controller(kind, n, m);
      tmtj::SimConfig cfg;
      cfg.duration = 5.0;
      cfg.substeps = 3;
      cfg.noise.qdot_relative = 0.01;
      cfg.noise.q_absolute = 1e-4;
      cfg.disturbance.kind = tmtj::ActuatorDisturbance::Kind::uniform;
      cfg.saturation.limit = Eigen::VectorXd::Constant(n, 40.0);
      cfg.divergence_error = 100.0;
      tmtj::Simulation sim(*robot.model, *robot.trajectory, c, cfg, robot.q0, robot.qdot0);
      Index steps = 0;
      AllocationGuard g;
      while (sim.step()) ++steps;
      const bool again = sim.step();  // a finished run stays finished, still without allocating
      const auto counts = g.stop();
      EXPECT_EQ(counts.allocations, 0u) << "Simulation::step allocated";
      EXPECT_EQ(counts.deallocations, 0u);
      EXPECT_FALSE(again);
      EXPECT_TRUE(sim.done());
      EXPECT_EQ(steps + 1, sim.total_samples()) << "the run should not diverge";
    }
  }
}

TEST(NoAllocation, SimulationStepConstantDisturbanceNoNoise) {
  // The option-free path and the constant disturbance, for completeness.
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  for (LawKind kind : kAllLaws) {
    SCOPED_TRACE(std::string(to_string(kind)));
    Robot robot = fixed_base();
    Controller c = chapter_controller(kind, 2, 2);
    tmtj::SimConfig cfg;
    cfg.duration = 2.0;
    cfg.disturbance.kind = tmtj::ActuatorDisturbance::Kind::constant;
    tmtj::Simulation sim(*robot.model, *robot.trajectory, c, cfg, robot.q0, robot.qdot0);
    AllocationGuard g;
    while (sim.step()) {
    }
    EXPECT_EQ(g.stop().allocations, 0u);
  }
}

TEST(NoAllocation, SimulationStepWithJointTermsAndAnExplicitPlant) {
  // Gravity compensation and the null-space posture term switched on (vertical plane), the
  // plant given explicitly: step() still never allocates.
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  for (bool mobile : {false, true}) {
    for (LawKind kind : {LawKind::tj, LawKind::mtj, LawKind::tmtj}) {
      SCOPED_TRACE(std::string(mobile ? "mobile_arm" : "planar_arm") + ", " +
                   std::string(to_string(kind)));
      Robot robot = mobile ? mobile_base() : fixed_base();
      tmtj::PlanarArmParams gp;
      gp.gravity = Eigen::Vector2d(0.0, -9.81);
      tmtj::MobileArmParams mp;
      mp.gravity = Eigen::Vector2d(0.0, -9.81);
      if (mobile) robot.model = std::make_unique<tmtj::MobileArm>(mp);
      else robot.model = std::make_unique<tmtj::PlanarArm>(gp);
      const Index n = robot.model->dof(), m = robot.model->task_dim();
      Controller c = chapter_controller(kind, n, m);
      tmtj::SimConfig cfg;
      cfg.duration = 3.0;
      cfg.substeps = 2;
      cfg.noise.qdot_relative = 0.01;
      cfg.divergence_error = 100.0;
      cfg.joint_terms.gravity_compensation = true;
      cfg.joint_terms.posture_q = robot.q0;
      cfg.joint_terms.posture_kp = Eigen::VectorXd::Constant(n, 5.0);
      cfg.joint_terms.posture_kd = Eigen::VectorXd::Constant(n, 1.0);
      cfg.joint_terms.damping = 1e-3;
      tmtj::ClosedFormRk4Plant plant(*robot.model);
      tmtj::Simulation sim(*robot.model, *robot.trajectory, c, cfg, robot.q0, robot.qdot0, &plant);
      Index steps = 0;
      AllocationGuard g;
      while (sim.step()) ++steps;
      const auto counts = g.stop();
      EXPECT_EQ(counts.allocations, 0u) << "Simulation::step allocated";
      EXPECT_EQ(counts.deallocations, 0u);
      EXPECT_EQ(steps + 1, sim.total_samples()) << "the run should not diverge";
    }
  }
}

TEST(NoAllocation, NullSpacePostureComputeRedundant) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  const Index n = 7, m = 3;
  tmtj::JointTerms jt;
  jt.posture_q = Eigen::VectorXd::LinSpaced(n, -0.5, 0.5);
  jt.posture_kp = Eigen::VectorXd::Constant(n, 10.0);
  jt.posture_kd = Eigen::VectorXd::Constant(n, 2.0);
  tmtj::NullSpacePosture ns(jt, n, m);
  Eigen::MatrixXd J(m, n);
  for (Index i = 0; i < m; ++i)
    for (Index j = 0; j < n; ++j)
      J(i, j) = (i == j ? 2.0 : 0.0) + 0.3 * std::sin(1.0 + static_cast<double>(i + 2 * j));
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.1, 0.9);
  const Eigen::VectorXd qdot = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  bool ok = true;
  double sink = 0.0;
  AllocationGuard g;
  for (int k = 0; k < 10; ++k) {
    ok = ok && ns.compute(J, q, qdot);
    sink += ns.term().sum();
  }
  const auto counts = g.stop();
  escape(&sink);
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_TRUE(ok);
}

TEST(NoAllocation, CartesianCircleEvaluate) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  tmtj::CartesianCircleParams pose, position;
  pose.centre = Eigen::Vector3d(0.5, 0.0, 0.4);
  pose.orientation = Eigen::Vector3d(0.1, -0.2, 0.3);
  position.with_orientation = false;
  position.plane = tmtj::CartesianCircleParams::Plane::xz;
  tmtj::PhaseParams rising;
  rising.kind = tmtj::PhaseParams::Kind::rising;
  const tmtj::CartesianCircle a(pose, rising), b(position, tmtj::PhaseParams{});
  Eigen::VectorXd x(6), xd(6), xdd(6);
  double sink = 0.0;
  AllocationGuard g;
  for (int k = 0; k < 20; ++k) {
    a.evaluate(0.3 * k, x, xd, xdd);
    sink += x.sum() + xd.sum() + xdd.sum();
    b.evaluate(0.3 * k, x.head(3), xd.head(3), xdd.head(3));
    sink += x.sum();
  }
  const auto counts = g.stop();
  escape(&sink);
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

// =============================================================================================
// Models and trajectories.

TEST(NoAllocation, ModelPerStateCalls) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  tmtj::PlanarArmParams gp;
  gp.gravity = Eigen::Vector2d(0.0, -9.81);
  tmtj::MobileArmParams mp;
  mp.gravity = Eigen::Vector2d(0.3, -9.81);
  const tmtj::PlanarArm planar, planar_g(gp);
  const tmtj::MobileArm mobile, mobile_g(mp);
  const tmtj::Model* models[] = {&planar, &planar_g, &mobile, &mobile_g};
  for (const tmtj::Model* model : models) {
    SCOPED_TRACE(std::string(model->name()));
    const Index n = model->dof();
    tmtj::ModelData data = model->make_data();
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.2, 0.9);
    Eigen::VectorXd qdot = Eigen::VectorXd::LinSpaced(n, -0.7, 1.1);
    Eigen::VectorXd state(2 * n + 1);  // the simulator's layout: blocks of one vector
    state << q, qdot, 0.0;
    double sink = 0.0;
    AllocationGuard g;
    for (int k = 0; k < 10; ++k) {
      q(0) += 0.01;
      model->kinematics(q, data);
      model->jdot_qdot(q, qdot, data);
      model->dynamics(q, qdot, data);
      model->kinematics(state.head(n), data);
      model->jdot_qdot(state.head(n), state.segment(n, n), data);
      model->dynamics(state.head(n), state.segment(n, n), data);
      sink += model->potential_energy(q);
      sink += model->kinetic_energy(state.head(n), state.segment(n, n), data);
    }
    const auto counts = g.stop();
    escape(&sink);
    EXPECT_EQ(counts.allocations, 0u);
    EXPECT_TRUE(std::isfinite(sink));
  }
  // The closed-form fixed-size functions too.
  const Eigen::Vector2d q2(0.3, 1.2), qd2(0.5, -0.4);
  const Eigen::Vector3d q3(0.1, 0.3, 1.2), qd3(0.2, 0.5, -0.4);
  double sink = 0.0;
  AllocationGuard g;
  sink += tmtj::planar_arm::position(gp, q2).sum() + tmtj::planar_arm::jacobian(gp, q2).sum() +
          tmtj::planar_arm::jdot_qdot(gp, q2, qd2).sum() + tmtj::planar_arm::inertia(gp, q2).sum() +
          tmtj::planar_arm::bias(gp, q2, qd2).sum() + tmtj::planar_arm::potential_energy(gp, q2);
  sink += tmtj::mobile_arm::position(mp, q3).sum() + tmtj::mobile_arm::jacobian(mp, q3).sum() +
          tmtj::mobile_arm::jdot_qdot(mp, q3, qd3).sum() + tmtj::mobile_arm::inertia(mp, q3).sum() +
          tmtj::mobile_arm::bias(mp, q3, qd3).sum() + tmtj::mobile_arm::potential_energy(mp, q3);
  const auto counts = g.stop();
  escape(&sink);
  EXPECT_EQ(counts.allocations, 0u);
}

TEST(NoAllocation, TrajectoryEvaluate) {
  SKIP_WITHOUT_ALLOCATION_COUNTER();
  using tmtj::PhaseParams;
  PhaseParams constant, integrated, product;
  integrated.kind = product.kind = PhaseParams::Kind::rising;
  product.reading = PhaseParams::Reading::product;
  std::vector<std::unique_ptr<tmtj::Trajectory>> trajectories;
  for (const PhaseParams& ph : {constant, integrated, product}) {
    trajectories.push_back(std::make_unique<tmtj::PerturbedCircle>(tmtj::PerturbedCircleParams{}, ph));
    trajectories.push_back(std::make_unique<tmtj::Ellipse>(tmtj::EllipseParams{}, ph));
  }
  Eigen::VectorXd x(3), xd(3), xdd(3), buf(9);
  double sink = 0.0;
  AllocationGuard g;
  for (const auto& tr : trajectories) {
    const Index m = tr->dim();
    for (int k = 0; k < 20; ++k) {
      const double t = 0.37 * k;
      tr->evaluate(t, x.head(m), xd.head(m), xdd.head(m));
      tr->evaluate(t, buf.segment(0, m), buf.segment(3, m), buf.segment(6, m));
      sink += x.head(m).sum() + xd.head(m).sum() + xdd.head(m).sum() + buf.sum();
      sink += tmtj::evaluate_phase(integrated, t).phiddot;
    }
  }
  const auto counts = g.stop();
  escape(&sink);
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

// =============================================================================================
// Robustness: never a non-finite command, whatever the input.

/// One entry of a garbage input: usually ordinary, sometimes NaN, +-inf, huge, tiny or 0.
double garbage(Rng& rng, double scale) {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf, 1e300, -1e300,
                             1e154, -1e-300, 0.0, std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max()};
  std::uniform_int_distribution<int> pick(0, 39);
  const int p = pick(rng);
  if (p < static_cast<int>(std::size(specials))) return specials[p];
  std::uniform_real_distribution<double> u(-scale, scale);
  return u(rng);
}

template <typename D>
void fill_garbage(Eigen::DenseBase<D>& x, Rng& rng, double scale) {
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < x.cols(); ++j) x(i, j) = garbage(rng, scale);
}

/// The stored command of the law a controller holds (zero-size for TJ and MB).
Eigen::VectorXd stored_command(const Controller& c) { return c.stored_command(); }

struct RobustnessTally {
  std::array<std::size_t, 5> by_status{};  // indexed by Status
};

/// `steps` updates with inputs that are clean (half the time, so the stored command builds
/// up), garbage, mis-sized, or with an all-zero J. Checks every output.
RobustnessTally hammer(Controller& c, Index n, Index m, std::size_t steps, std::uint64_t seed) {
  Rng rng(seed);
  Controller::Input good = c.make_input();
  Controller::Input in = good;
  Controller::Output out = c.make_output();
  Controller::Input wrong = tmtj::make_mb_input<Controller::Input>(n, m + 1);
  RobustnessTally tally;
  std::uniform_int_distribution<int> mode(0, 99);
  std::size_t failures = 0;
  for (std::size_t k = 0; k < steps && failures < 20; ++k) {
    const int md = mode(rng);
    const Controller::Input* feed = &in;
    if (md < 50) {
      randomize_mb(in, n, m, rng);
      in.e *= 0.2;
      in.edot *= 0.2;
    } else if (md < 95) {
      fill_garbage(in.e, rng, 10.0);
      fill_garbage(in.edot, rng, 10.0);
      fill_garbage(in.J, rng, 2.0);
      fill_garbage(in.xddot_des, rng, 10.0);
      fill_garbage(in.H, rng, 10.0);
      fill_garbage(in.C, rng, 10.0);
      fill_garbage(in.jdot_qdot, rng, 10.0);
    } else if (md < 97) {
      randomize_mb(in, n, m, rng);
      in.J.setZero();
    } else {
      feed = &wrong;
    }
    const Eigen::VectorXd before = stored_command(c);
    const Status s = c.update(*feed, out);
    tally.by_status.at(static_cast<std::size_t>(s))++;
    const bool finite = out.Q.allFinite() && out.F.allFinite() && out.Kt.allFinite();
    bool ok = finite && out.Q.size() == n && out.F.size() == m && out.Kt.size() == m;
    if (s == Status::Ok) {
      ok = ok && (out.Kt.array() >= 0.0).all() && (out.Kt.array() <= 1.0).all();
    } else {
      ok = ok && out.Q.isZero(0.0) && out.F.isZero(0.0) && out.Kt.isZero(0.0);
      const Eigen::VectorXd after = stored_command(c);
      ok = ok && after.size() == before.size() && (after.array() == before.array()).all();
    }
    ok = ok && stored_command(c).allFinite();
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "step " << k << " (" << to_string(s) << "): Q = " << out.Q.transpose()
                    << ", F = " << out.F.transpose() << ", Kt = " << out.Kt.transpose()
                    << "\ne = " << feed->e.transpose() << "\nedot = " << feed->edot.transpose()
                    << "\nJ = " << feed->J;
    }
  }
  return tally;
}

TEST(Robustness, NeverANonFiniteCommandUnderGarbageInputs) {
  constexpr std::size_t kSteps = 100000;
  for (LawKind kind : kAllLaws) {
    for (auto [n, m] : {std::pair<Index, Index>{3, 3}, {2, 2}, {7, 3}}) {
      if (kind == LawKind::mb && n != m) continue;
      SCOPED_TRACE(std::string(to_string(kind)) + ", n = " + std::to_string(n) +
                   ", m = " + std::to_string(m));
      Rng rng(11);
      Controller c = make_controller(kind, n, m, rng);
      const std::size_t steps = (n == 3 ? kSteps : kSteps / 10);
      const RobustnessTally t = hammer(c, n, m, steps, 99 + static_cast<std::uint64_t>(n));
      const auto count = [&](Status s) { return t.by_status[static_cast<std::size_t>(s)]; };
      EXPECT_GT(count(Status::Ok), steps / 3);
      EXPECT_GT(count(Status::NonFiniteInput), 0u);
      EXPECT_GT(count(Status::NonFiniteOutput), 0u) << "overflow must be caught, not passed on";
      EXPECT_GT(count(Status::SizeMismatch), 0u);
      if (kind == LawKind::mb) EXPECT_GT(count(Status::SingularJacobian), 0u);
      else EXPECT_EQ(count(Status::SingularJacobian), 0u);
    }
  }
}

TEST(Robustness, FixedSizeLawsNeverEmitNonFinite) {
  // The same property for compile-time sizes, without the Controller wrapper.
  Rng rng(5);
  auto tmtj_law = make_tmtj<2, 2>(2, 2, false, rng);
  auto mtj_law = make_mtj<2, 2>(2, 2, false, rng);
  auto mb_law = make_mb<2>(2, false, rng, MbLaw<2, 2>::Form::joint_space);
  TmtjLaw<2, 2>::Output o1;
  MtjLaw<2, 2>::Output o2;
  MbLaw<2, 2>::Output o3;
  std::size_t bad = 0, ok = 0;
  for (int k = 0; k < 30000; ++k) {
    MbLaw<2, 2>::Input in;
    const bool clean = (k % 2 == 0);
    if (clean) {
      randomize_mb(in, 2, 2, rng);
    } else {
      fill_garbage(in.e, rng, 10.0);
      fill_garbage(in.edot, rng, 10.0);
      fill_garbage(in.J, rng, 2.0);
      fill_garbage(in.xddot_des, rng, 10.0);
      fill_garbage(in.H, rng, 10.0);
      fill_garbage(in.C, rng, 10.0);
      fill_garbage(in.jdot_qdot, rng, 10.0);
    }
    const Status s1 = tmtj_law.update(in, o1);
    const Status s2 = mtj_law.update(in, o2);
    const Status s3 = mb_law.update(in, o3);
    for (Status s : {s1, s2, s3}) (s == Status::Ok ? ok : bad)++;
    if (!(o1.Q.allFinite() && o1.F.allFinite() && o1.Kt.allFinite() && o2.Q.allFinite() &&
          o2.F.allFinite() && o3.Q.allFinite() && o3.F.allFinite()) ||
        !tmtj_law.stored_command().allFinite() || !mtj_law.stored_command().allFinite()) {
      FAIL() << "non-finite output or state at step " << k;
    }
  }
  EXPECT_GT(ok, 0u);
  EXPECT_GT(bad, 0u);
}

}  // namespace
