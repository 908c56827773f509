#pragma once
/// \file simulator.hpp
/// The closed loop: a law drives a model's plant along a desired trajectory.
///
/// Each control period k (t_k = k dt, k = 0 .. K-1, K = duration / dt + 1, the final state
/// included):
///   1. measure:   q_m, qdot_m from the true state with sensor noise (sensor.hpp)
///   2. kinematics x(q_m), J(q_m); errors e = task_error(x_des, x) (the model's: x_des - x for
///      positions and planar angles, the rotation vector of R_des R^T for the rx, ry, rz axes
///      of a pose task, see Model::task_error), edot = xdot_des - J qdot_m;
///      for MB also H, C, Jdot qdot at (q_m, qdot_m) and xddot_des (one Model::all_terms
///      call in place of kinematics, so the model's trigonometry is shared)
///   3. the law's update -> Q; if the law's step was Ok, the optional joint-space terms
///      (`SimConfig::joint_terms`, control/joint_terms.hpp: gravity compensation G(q_m), the
///      null-space posture term); the actuator makes Q_a (disturbance, saturation:
///      actuator.hpp)
///   4. log the sample; stop if the run diverged
///   5. hold Q_a (zero-order hold) and advance the plant over the period (sim/plant.hpp):
///      by default classical RK4 of H qddot + C = Q_a with the model's terms
///      (`ClosedFormRk4Plant`, `substeps` steps of dt / substeps); or any `Plant` given to the
///      constructor (e.g. MujocoPlant). The energy integral E = int sum |Q_a,i qdot_i| dt is an
///      extra state of the same integration.
///
/// A run diverges when the state becomes non-finite (that sample is not logged) or the
/// end-effector position-error norm exceeds `divergence_error` (that sample is logged); it
/// ends early and keeps what it logged.
///
/// `Simulation` allocates everything at construction; `step()` never allocates. For the
/// chapter's robots (n = m = 2 or 3) the step runs with compile-time vector sizes over the same
/// run-time-sized storage (chosen once at construction), and fills the Controller's own
/// fixed-size law input in place (Controller::fixed<K>()); other sizes take the same code with
/// run-time sizes and the Controller's run-time-sized Input and Output.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string_view>

#include "tmtj/control/controller.hpp"
#include "tmtj/control/joint_terms.hpp"
#include "tmtj/model/model.hpp"
#include "tmtj/sim/actuator.hpp"
#include "tmtj/sim/plant.hpp"
#include "tmtj/sim/sensor.hpp"
#include "tmtj/sim/sim_log.hpp"
#include "tmtj/sim/trajectory.hpp"

namespace tmtj {

/// Everything about a run except the robot, the trajectory and the law. Defaults: the
/// chapter's (dt = 10 ms, 20 s, one RK4 step per period, "after the transient" = 5 s).
struct SimConfig {
  double dt = 0.01;                 ///< s, > 0: control period
  double duration = 20.0;           ///< s, >= dt: simulated time
  int substeps = 1;                 ///< >= 1: RK4 steps per control period
  double t_after = 5.0;             ///< s, >= 0: start of the "after the transient" window
  ActuatorDisturbance disturbance;  ///< none by default
  SensorNoise noise;                ///< none by default
  TorqueSaturation saturation;      ///< none by default
  double divergence_error = 10.0;   ///< m, > 0: position-error norm that ends a run
  std::uint64_t seed = 7;           ///< seeds every random stream of the run
  JointTerms joint_terms;           ///< gravity compensation / null-space posture; off

  /// Throws std::invalid_argument naming the field ("SimConfig.dt = 0: ...") when a value is
  /// out of range; `joints` checks the saturation vector's length.
  void validate(Eigen::Index joints) const;
};

enum class DivergenceReason { none, non_finite_state, error_threshold };
constexpr std::string_view to_string(DivergenceReason r) noexcept {
  switch (r) {
    case DivergenceReason::none: return "none";
    case DivergenceReason::non_finite_state: return "non_finite_state";
    case DivergenceReason::error_threshold: return "error_threshold";
  }
  return "unknown";
}

struct SimResult {
  SimLog log;
  bool diverged = false;
  DivergenceReason reason = DivergenceReason::none;
  double diverged_time = 0.0;     ///< s, time of the sample at which the run ended early
  Eigen::Index law_faults = 0;    ///< samples whose law status was not Ok (or whose
                                  ///< joint-space terms were not finite: Q = 0 then)
  std::uint64_t seed = 0;
};

/// One closed-loop run, stepped one control period at a time.
class Simulation {
 public:
  /// Validates sizes and config (throws std::invalid_argument) and allocates the log and all
  /// scratch. The model, trajectory and controller (and `plant`, if given) must outlive the
  /// Simulation. `plant`: the true robot (its dof() must be the model's); null: a
  /// `ClosedFormRk4Plant` of `model`, owned by the Simulation.
  ///
  /// `storage`: a log whose memory the run takes over (its contents are discarded; the log is
  /// re-sized and zeroed as a new one would be). Passing the log of a finished run of the same
  /// size makes a sweep allocate no log memory after its first run. On the development VM a
  /// fresh 2001-sample log cost a chapter run about as much as the run's own steps, in page
  /// faults and in the allocator handing the memory back to the kernel (docs/performance.md,
  /// `batch/paper28_fresh_logs`).
  Simulation(const Model& model, const Trajectory& trajectory, Controller& controller,
             const SimConfig& config, const Eigen::VectorXd& q0, const Eigen::VectorXd& qdot0,
             Plant* plant = nullptr, SimLog storage = {});

  /// Processes the next sample (measure, control, log, integrate). Returns false once the
  /// run is over (all samples done or diverged). noexcept, allocation-free.
  bool step() noexcept;
  bool done() const noexcept { return done_; }
  /// Number of samples in the full run, K.
  Eigen::Index total_samples() const noexcept { return samples_; }

  /// Runs to the end and hands over the result.
  SimResult run() &&;

  /// The plant in use ("rk4" unless another was given).
  const Plant& plant() const noexcept { return *plant_; }

 private:
  using StepFn = bool (Simulation::*)() noexcept;

  /// step() with the joint and task vectors at compile-time sizes N x M (2 x 2, 3 x 3) or
  /// run-time sizes (Eigen::Dynamic); chosen once, at construction, by `choose_step`.
  template <int N, int M>
  bool step_sized() noexcept;
  /// The step's body on the law's input and output: the Controller's fixed-size K x K pair
  /// or the run-time-sized input_ and output_. `update()` runs the law on them.
  template <int N, int M, typename In, typename Out, typename Update>
  bool step_through(In& in, Out& out, Update update) noexcept;
  static StepFn choose_step(Eigen::Index n, Eigen::Index m) noexcept;
  /// Adds the joint-space terms to the law's command Q (n x 1), if any are configured; false
  /// if they were not finite.
  bool add_joint_terms(Eigen::Ref<Eigen::VectorXd> Q) noexcept;
  void end(DivergenceReason why, double t) noexcept;

  const Model& model_;
  const Trajectory& trajectory_;
  Controller& controller_;
  SimConfig config_;
  Eigen::Index n_, m_, samples_;
  Eigen::Index position_dim_;   // the model's leading position axes (the divergence norm)
  StepFn step_fn_;
  Eigen::Index k_ = 0;
  bool done_ = false;

  Eigen::VectorXd y_;          // (2n + 1) true state (q, qdot, energy)
  Eigen::VectorXd q_meas_, qdot_meas_, x_true_, x_des_, xdot_des_, xddot_des_, e_true_;
  Eigen::VectorXd q_applied_;  // (n) Q_a held over the period
  Eigen::VectorXd zeros_;      // (n) qdot = 0 for G(q) = C(q, 0)
  ModelData sense_;            // model terms at the measured state
  TrajectoryData desired_;     // the trajectory's anchor, followed from period to period
  ModelData gravity_;          // G(q_m) of the gravity compensation
  std::unique_ptr<Plant> own_plant_;  // the default plant, when none was given
  Plant* plant_ = nullptr;
  std::unique_ptr<NullSpacePosture> posture_;  // the null-space term, when configured
  Controller::Input input_;
  Controller::Output output_;
  std::mt19937_64 noise_rng_, disturbance_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
  SimResult result_;
};

/// Convenience: construct a Simulation and run it. A sweep that keeps only metrics can hand
/// each result's log back as the next run's `storage`:
///
///     SimLog spare;
///     for (const SimConfig& c : configs) {
///       SimResult r = simulate(model, path, law, c, q0, qdot0, nullptr, std::move(spare));
///       use(compute_metrics(r, model.position_dim(), c.t_after));
///       spare = std::move(r.log);
///     }
SimResult simulate(const Model& model, const Trajectory& trajectory, Controller& controller,
                   const SimConfig& config, const Eigen::VectorXd& q0,
                   const Eigen::VectorXd& qdot0, Plant* plant = nullptr, SimLog storage = {});

}  // namespace tmtj
