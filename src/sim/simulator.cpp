#include "tmtj/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "tmtj/control/param_check.hpp"

namespace tmtj {
namespace {

using detail::format_number;

[[noreturn]] void bad(std::string_view field, const std::string& value, std::string_view expected) {
  std::string msg = "SimConfig.";
  msg.append(field).append(" = ").append(value).append(": expected ").append(expected);
  throw std::invalid_argument(msg);
}

void require_finite_at_least(std::string_view field, double v, double lo, bool strict,
                             std::string_view expected) {
  if (!std::isfinite(v) || (strict ? !(v > lo) : !(v >= lo))) bad(field, format_number(v), expected);
}

// SplitMix64: derives independent stream seeds from the run's one seed.
std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// log.col(k) = v (v has log.rows() entries: n or m, as SimLog::allocate sized it) by an
/// element loop. Eigen's run-time-sized copy first works out an aligned packet range, which
/// for the chapter's 2- and 3-entry columns is most of its cost; a step writes ten columns.
template <typename Vec>
void put_column(Eigen::MatrixXd& log, Eigen::Index k, const Vec& v) noexcept {
  double* col = log.data() + k * log.rows();
  for (Eigen::Index i = 0; i < log.rows(); ++i) col[i] = v(i);
}

constexpr std::uint64_t kNoiseStream = 1;
constexpr std::uint64_t kDisturbanceStream = 2;

}  // namespace

void SimConfig::validate(Eigen::Index joints) const {
  require_finite_at_least("dt", dt, 0.0, true, "a finite period > 0 s");
  require_finite_at_least("duration", duration, dt, false, "a finite time >= dt");
  if (substeps < 1) bad("substeps", std::to_string(substeps), "an integer >= 1");
  require_finite_at_least("t_after", t_after, 0.0, false, "a finite time >= 0 s");
  require_finite_at_least("disturbance.amplitude", disturbance.amplitude, 0.0, false,
                          "a finite fraction >= 0");
  if (!(std::isfinite(disturbance.constant) && std::abs(disturbance.constant) <= 1.0))
    bad("disturbance.constant", format_number(disturbance.constant), "a number in [-1, 1]");
  require_finite_at_least("noise.qdot_relative", noise.qdot_relative, 0.0, false,
                          "a finite std-dev >= 0");
  require_finite_at_least("noise.q_absolute", noise.q_absolute, 0.0, false,
                          "a finite std-dev >= 0");
  const auto& lim = saturation.limit;
  if (lim.size() != 0) {
    if (lim.size() != joints)
      bad("saturation.limit", detail::format_matrix(lim.transpose()),
          std::to_string(joints) + " entries (one per joint) or none");
    if (!lim.allFinite() || (lim.array() <= 0.0).any())
      bad("saturation.limit", detail::format_matrix(lim.transpose()), "every entry finite and > 0");
  }
  require_finite_at_least("divergence_error", divergence_error, 0.0, true, "a finite norm > 0 m");
  try {
    joint_terms.validate(joints);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("SimConfig.") + e.what());
  }
}

Simulation::Simulation(const Model& model, const Trajectory& trajectory, Controller& controller,
                       const SimConfig& config, const Eigen::VectorXd& q0,
                       const Eigen::VectorXd& qdot0, Plant* plant, SimLog storage)
    : model_(model),
      trajectory_(trajectory),
      controller_(controller),
      config_(config),
      n_(model.dof()),
      m_(model.task_dim()),
      samples_(0) {
  config_.validate(n_);
  auto size_error = [](const std::string& what) { throw std::invalid_argument("Simulation: " + what); };
  if (trajectory.dim() != m_)
    size_error("the trajectory has " + std::to_string(trajectory.dim()) + " axes, the model " +
               std::string(model.name()) + " has " + std::to_string(m_) + " task axes");
  if (controller.joints() != n_ || controller.task_dim() != m_)
    size_error("the law '" + std::string(controller.name()) + "' is sized for " +
               std::to_string(controller.joints()) + " joints and " +
               std::to_string(controller.task_dim()) + " task axes, the model " +
               std::string(model.name()) + " has " + std::to_string(n_) + " and " +
               std::to_string(m_));
  if (q0.size() != n_ || !q0.allFinite())
    size_error("q0 must hold " + std::to_string(n_) + " finite values");
  if (qdot0.size() != n_ || !qdot0.allFinite())
    size_error("qdot0 must hold " + std::to_string(n_) + " finite values");
  if (plant != nullptr && plant->dof() != n_)
    size_error("the plant '" + std::string(plant->name()) + "' has " +
               std::to_string(plant->dof()) + " joints, the model " + std::string(model.name()) +
               " has " + std::to_string(n_));

  // K samples t_k = k dt, k = 0 .. K-1, the final state included.
  samples_ = static_cast<Eigen::Index>(std::floor(config_.duration / config_.dt + 1e-9)) + 1;

  y_.setZero(2 * n_ + 1);
  y_.head(n_) = q0;
  y_.segment(n_, n_) = qdot0;
  q_meas_.setZero(n_);
  qdot_meas_.setZero(n_);
  x_true_.setZero(m_);
  x_des_.setZero(m_);
  xdot_des_.setZero(m_);
  xddot_des_.setZero(m_);
  e_true_.setZero(m_);
  q_applied_.setZero(n_);
  zeros_.setZero(n_);
  sense_ = model.make_data();
  if (config_.joint_terms.gravity_compensation) gravity_ = model.make_data();
  if (config_.joint_terms.has_posture())
    posture_ = std::make_unique<NullSpacePosture>(config_.joint_terms, n_, m_);
  if (plant == nullptr) {
    own_plant_ = std::make_unique<ClosedFormRk4Plant>(model);
    plant = own_plant_.get();
  }
  plant_ = plant;
  input_ = controller.make_input();
  output_ = controller.make_output();
  noise_rng_.seed(splitmix64(config_.seed ^ kNoiseStream));
  disturbance_rng_.seed(splitmix64(config_.seed ^ (kDisturbanceStream << 32)));
  result_.seed = config_.seed;
  result_.log = std::move(storage);
  result_.log.allocate(n_, m_, samples_);  // re-uses the storage's memory where sizes match
  controller_.reset();
}

bool Simulation::add_joint_terms() noexcept {
  const JointTerms& jt = config_.joint_terms;
  if (jt.gravity_compensation) {
    // G(q) = C(q, 0): the gravity load at the measured configuration.
    model_.dynamics(q_meas_, zeros_, gravity_);
    if (!gravity_.C.allFinite()) return false;
    output_.Q += gravity_.C;
  }
  if (posture_) {
    if (!posture_->compute(sense_.J, q_meas_, qdot_meas_)) return false;
    output_.Q += posture_->term();
  }
  return output_.Q.allFinite();
}

void Simulation::end(DivergenceReason why, double t) noexcept {
  done_ = true;
  if (why != DivergenceReason::none) {
    result_.diverged = true;
    result_.reason = why;
    result_.diverged_time = t;
  }
}

bool Simulation::step() noexcept {
  if (done_) return false;
  const double t = static_cast<double>(k_) * config_.dt;
  const auto q = y_.head(n_);
  const auto qdot = y_.segment(n_, n_);
  if (!y_.allFinite()) {
    end(DivergenceReason::non_finite_state, t);
    return false;
  }

  // 1. Measure.
  const auto& noise = config_.noise;
  for (Eigen::Index i = 0; i < n_; ++i) {
    q_meas_(i) = q(i) + (noise.q_absolute > 0.0 ? noise.q_absolute * normal_(noise_rng_) : 0.0);
    qdot_meas_(i) =
        qdot(i) * (1.0 + (noise.qdot_relative > 0.0 ? noise.qdot_relative * normal_(noise_rng_) : 0.0));
  }

  // 2. Kinematics and errors, at the measured state; the true x for the log.
  if (noise.q_absolute > 0.0) {
    model_.kinematics(q, sense_);
    x_true_ = sense_.x;
  }
  model_.kinematics(q_meas_, sense_);
  if (noise.q_absolute <= 0.0) x_true_ = sense_.x;
  trajectory_.evaluate(t, x_des_, xdot_des_, xddot_des_);
  model_.task_error(x_des_, sense_.x, input_.e);
  input_.edot = xdot_des_;
  input_.edot.noalias() -= sense_.J * qdot_meas_;
  input_.J = sense_.J;
  if (controller_.needs_dynamics()) {
    model_.jdot_qdot(q_meas_, qdot_meas_, sense_);
    model_.dynamics(q_meas_, qdot_meas_, sense_);
    input_.xddot_des = xddot_des_;
    input_.H = sense_.H;
    input_.C = sense_.C;
    input_.jdot_qdot = sense_.jdot_qdot;
  }

  // 3. The law, then the actuator.
  const Status status = controller_.update(input_, output_);
  if (status != Status::Ok) {
    ++result_.law_faults;
  } else if (!add_joint_terms()) {
    // Non-finite joint-space terms: the safe command, as for a law fault.
    output_.Q.setZero();
    ++result_.law_faults;
  }
  const auto& dist = config_.disturbance;
  for (Eigen::Index i = 0; i < n_; ++i) {
    double d = 0.0;
    if (dist.kind == ActuatorDisturbance::Kind::constant) d = dist.constant;
    if (dist.kind == ActuatorDisturbance::Kind::uniform) d = uniform_(disturbance_rng_);
    double qa = output_.Q(i) * (1.0 + dist.amplitude * d);
    if (config_.saturation.limit.size() != 0) {
      const double lim = config_.saturation.limit(i);
      qa = qa > lim ? lim : (qa < -lim ? -lim : qa);
    }
    q_applied_(i) = qa;
  }

  // 4. Log.
  model_.task_error(x_des_, x_true_, e_true_);
  SimLog& log = result_.log;
  log.t(k_) = t;
  put_column(log.q, k_, q);
  put_column(log.qdot, k_, qdot);
  put_column(log.qdot_meas, k_, qdot_meas_);
  put_column(log.x, k_, x_true_);
  put_column(log.x_des, k_, x_des_);
  put_column(log.e, k_, e_true_);
  put_column(log.Q_cmd, k_, output_.Q);
  put_column(log.Q_applied, k_, q_applied_);
  put_column(log.F, k_, output_.F);
  put_column(log.Kt, k_, output_.Kt);
  log.energy(k_) = y_(2 * n_);
  log.status[static_cast<std::size_t>(k_)] = static_cast<std::uint8_t>(status);
  log.samples = k_ + 1;

  const double pos_error = e_true_.head(model_.position_dim()).norm();
  if (!(pos_error <= config_.divergence_error)) {
    end(DivergenceReason::error_threshold, t);
    return false;
  }
  if (k_ + 1 == samples_) {
    end(DivergenceReason::none, t);
    return false;
  }

  // 5. Hold Q_a and advance the plant over the period. A non-finite result ends the run at
  // the next sample (non_finite_state).
  plant_->advance(y_, q_applied_, t, config_.dt, config_.substeps);
  ++k_;
  return true;
}

SimResult Simulation::run() && {
  while (step()) {
  }
  return std::move(result_);
}

SimResult simulate(const Model& model, const Trajectory& trajectory, Controller& controller,
                   const SimConfig& config, const Eigen::VectorXd& q0,
                   const Eigen::VectorXd& qdot0, Plant* plant, SimLog storage) {
  return Simulation(model, trajectory, controller, config, q0, qdot0, plant, std::move(storage))
      .run();
}

}  // namespace tmtj
