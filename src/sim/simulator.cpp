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

/// log.col(k) = v (v has log.rows() entries: n or m, as SimLog::allocate sized it). R: that
/// length at compile time (a fixed-size copy), or Eigen::Dynamic: an element loop, since
/// Eigen's run-time-sized copy first works out an aligned packet range, which for short
/// columns is most of its cost; a step writes ten columns.
template <int R, typename Vec>
void put_column(Eigen::MatrixXd& log, Eigen::Index k, const Vec& v) noexcept {
  double* col = log.data() + k * log.rows();
  if constexpr (R == Eigen::Dynamic) {
    for (Eigen::Index i = 0; i < log.rows(); ++i) col[i] = v(i);
  } else {
    Eigen::Map<Eigen::Matrix<double, R, 1>> dst(col);
    dst = v;
  }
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
      samples_(0),
      position_dim_(model.position_dim()),
      step_fn_(choose_step(n_, m_)) {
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

bool Simulation::add_joint_terms(Eigen::Ref<Eigen::VectorXd> Q) noexcept {
  const JointTerms& jt = config_.joint_terms;
  // Without joint terms Q is the law's Ok output, finite by the law's own guard.
  if (!jt.gravity_compensation && !posture_) return true;
  if (jt.gravity_compensation) {
    // G(q) = C(q, 0): the gravity load at the measured configuration.
    model_.dynamics(q_meas_, zeros_, gravity_);
    if (!gravity_.C.allFinite()) return false;
    Q += gravity_.C;
  }
  if (posture_) {
    if (!posture_->compute(sense_.J, q_meas_, qdot_meas_)) return false;
    Q += posture_->term();
  }
  return Q.allFinite();
}

void Simulation::end(DivergenceReason why, double t) noexcept {
  done_ = true;
  if (why != DivergenceReason::none) {
    result_.diverged = true;
    result_.reason = why;
    result_.diverged_time = t;
  }
}

bool Simulation::step() noexcept { return (this->*step_fn_)(); }

template <int N, int M>
bool Simulation::step_sized() noexcept {
  // At N = M = K the Controller holds the K x K law: fill its own input in place and read its
  // output (no size checks, no copies in and out).
  if constexpr (N != Eigen::Dynamic && N == M) {
    if (auto* held = controller_.fixed<N>())
      return step_through<N, M>(held->in, held->out, [held]() noexcept { return held->update(); });
  }
  return step_through<N, M>(input_, output_,
                            [this]() noexcept { return controller_.update(input_, output_); });
}

template <int N, int M, typename In, typename Out, typename Update>
bool Simulation::step_through(In& in, Out& out, Update update) noexcept {
  // Fixed-size views of the run-time-sized members: for the chapter's robots (N = M = 2 or 3)
  // every copy, product and loop below has compile-time length.
  using VecN = Eigen::Matrix<double, N, 1>;
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatMN = Eigen::Matrix<double, M, N>;
  constexpr int D = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N + 1;
  const Eigen::Index n = N == Eigen::Dynamic ? n_ : N;
  const Eigen::Index m = M == Eigen::Dynamic ? m_ : M;
  using VecD = Eigen::Matrix<double, D, 1>;

  if (done_) return false;
  const double t = static_cast<double>(k_) * config_.dt;
  const Eigen::Map<const VecN> q(y_.data(), n), qdot(y_.data() + n, n);
  if (!Eigen::Map<const VecD>(y_.data(), 2 * n + 1).allFinite()) {
    end(DivergenceReason::non_finite_state, t);
    return false;
  }

  // 1. Measure.
  Eigen::Map<VecN> q_meas(q_meas_.data(), n), qdot_meas(qdot_meas_.data(), n);
  const auto& noise = config_.noise;
  const bool q_noise = noise.q_absolute > 0.0;
  if (q_noise || noise.qdot_relative > 0.0) {
    for (Eigen::Index i = 0; i < n; ++i) {
      q_meas(i) = q(i) + (q_noise ? noise.q_absolute * normal_(noise_rng_) : 0.0);
      qdot_meas(i) = qdot(i) * (1.0 + (noise.qdot_relative > 0.0
                                           ? noise.qdot_relative * normal_(noise_rng_)
                                           : 0.0));
    }
  } else {
    q_meas = q;
    qdot_meas = qdot;
  }

  // 2. Kinematics and errors, at the measured state; the true x for the log.
  Eigen::Map<VecM> x_true(x_true_.data(), m);
  const Eigen::Map<const VecM> x(sense_.x.data(), m);
  if (q_noise) {
    model_.kinematics(q, sense_);
    x_true = x;
  }
  // MB also reads Jdot qdot, H and C: one all_terms() call shares the model's trigonometry.
  const bool mb = controller_.needs_dynamics();
  if (mb) model_.all_terms(q_meas_, qdot_meas_, sense_);
  else model_.kinematics(q_meas_, sense_);
  if (!q_noise) x_true = x;
  trajectory_.evaluate_tracked(t, desired_, x_des_, xdot_des_, xddot_des_);
  model_.task_error(x_des_, sense_.x, in.e);
  const Eigen::Map<const MatMN> J(sense_.J.data(), m, n);
  Eigen::Map<VecM> edot(in.edot.data(), m);
  edot = Eigen::Map<const VecM>(xdot_des_.data(), m);
  edot.noalias() -= J * qdot_meas;  // no temporary, also at run-time sizes
  Eigen::Map<MatMN>(in.J.data(), m, n) = J;
  if (mb) {
    in.xddot_des = xddot_des_;
    in.H = sense_.H;
    in.C = sense_.C;
    in.jdot_qdot = sense_.jdot_qdot;
  }

  // 3. The law, then the actuator.
  const Status status = update();
  if (status != Status::Ok) {
    ++result_.law_faults;
  } else if (!add_joint_terms(out.Q)) {
    // Non-finite joint-space terms: the safe command, as for a law fault.
    out.Q.setZero();
    ++result_.law_faults;
  }
  const Eigen::Map<const VecN> Q(out.Q.data(), n);
  Eigen::Map<VecN> q_applied(q_applied_.data(), n);
  const auto& dist = config_.disturbance;
  switch (dist.kind) {
    case ActuatorDisturbance::Kind::none: q_applied = Q; break;
    case ActuatorDisturbance::Kind::constant:
      q_applied = Q * (1.0 + dist.amplitude * dist.constant);
      break;
    case ActuatorDisturbance::Kind::uniform:
      for (Eigen::Index i = 0; i < n; ++i)
        q_applied(i) = Q(i) * (1.0 + dist.amplitude * uniform_(disturbance_rng_));
      break;
  }
  if (config_.saturation.limit.size() != 0) {
    const Eigen::Map<const VecN> lim(config_.saturation.limit.data(), n);
    for (Eigen::Index i = 0; i < n; ++i)
      q_applied(i) = q_applied(i) > lim(i) ? lim(i) : (q_applied(i) < -lim(i) ? -lim(i) : q_applied(i));
  }

  // 4. Log. Without q noise the true x is the measured one, so the true error is the law's e.
  Eigen::Map<VecM> e_true(e_true_.data(), m);
  if (q_noise) model_.task_error(x_des_, x_true_, e_true_);
  else e_true = Eigen::Map<const VecM>(in.e.data(), m);
  SimLog& log = result_.log;
  log.t(k_) = t;
  put_column<N>(log.q, k_, q);
  put_column<N>(log.qdot, k_, qdot);
  put_column<N>(log.qdot_meas, k_, qdot_meas);
  put_column<M>(log.x, k_, x_true);
  put_column<M>(log.x_des, k_, x_des_);
  put_column<M>(log.e, k_, e_true);
  put_column<N>(log.Q_cmd, k_, Q);
  put_column<N>(log.Q_applied, k_, q_applied);
  put_column<M>(log.F, k_, out.F);
  put_column<M>(log.Kt, k_, out.Kt);
  log.energy(k_) = y_(2 * n);
  log.status[static_cast<std::size_t>(k_)] = static_cast<std::uint8_t>(status);
  log.samples = k_ + 1;

  const double pos_error = e_true.head(position_dim_).norm();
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

Simulation::StepFn Simulation::choose_step(Eigen::Index n, Eigen::Index m) noexcept {
  if (n == 2 && m == 2) return &Simulation::step_sized<2, 2>;
  if (n == 3 && m == 3) return &Simulation::step_sized<3, 3>;
  return &Simulation::step_sized<Eigen::Dynamic, Eigen::Dynamic>;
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
