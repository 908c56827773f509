#pragma once
/// \file plant.hpp
/// The plant: what advances the true robot over one control period with the command held.
///
/// The simulator's state is y = (q, qdot, E), size 2n + 1, with E = int sum_i |Q_a,i qdot_i| dt
/// the energy integral. Each control period the simulator hands the plant y, the applied
/// command Q_a (n x 1, zero-order hold), the period's start time t and length dt, and the
/// number of integration steps per period; the plant overwrites y with the state at t + dt.
///
/// Implementations:
///  - `ClosedFormRk4Plant` (here, the default): classical RK4 of H(q) qddot + C(q, qdot) = Q_a
///    with the terms of a `Model`, `substeps` steps of dt / substeps;
///  - `MujocoPlant` (sim/mujoco_plant.hpp, in tmtj_mujoco): MuJoCo's own mj_step with its RK4.
///
/// Real-time: `advance()` is noexcept and allocation-free once the plant is constructed. It
/// returns false when the new state is not finite (or an input was mis-sized / non-finite);
/// the simulator then ends the run as non-finite at the next sample. One plant per run: a plant
/// holds the scratch of its integration (ClosedFormRk4Plant also its trigonometric anchor).

#include <Eigen/Core>
#include <string_view>

#include "tmtj/model/model.hpp"
#include "tmtj/sim/rk4.hpp"

namespace tmtj {

class PlanarArm;
class MobileArm;

class Plant {
 public:
  virtual ~Plant() = default;
  /// "rk4", "mujoco".
  virtual std::string_view name() const noexcept = 0;
  /// n: the number of joints; the state y has 2n + 1 entries.
  virtual Eigen::Index dof() const noexcept = 0;
  /// Advances y = (q, qdot, E) ((2n + 1) x 1) from time t over one period dt (> 0) with
  /// q_applied ((n x 1), N m / N) held, in `substeps` (>= 1) steps. Returns false if the result
  /// is not finite or the arguments are invalid. noexcept, allocation-free.
  virtual bool advance(Eigen::Ref<Eigen::VectorXd> y,
                       const Eigen::Ref<const Eigen::VectorXd>& q_applied, double t, double dt,
                       int substeps) noexcept = 0;
};

/// Classical RK4 of the closed-form dynamics H(q) qddot + C(q, qdot) = Q_a of a `Model`,
/// qddot from `Model::forward_dynamics` (a Cholesky solve by default; H is symmetric positive
/// definite), the energy integral E an extra state of the same RK4 steps. The closed-form
/// models form the stages' sines and cosines by angle addition from an anchor
/// (`Model::anchor_trig`). The plant keeps the anchor from step to step, and from one
/// advance() to the next, while the step's angles stay within the series' range of it (from
/// q to q + h qdot). Otherwise it sets the anchor anew at the step's start: one libm call per
/// angle every few steps at the chapter's speeds, not one per step. A step's result thus
/// depends on where the anchor was last set, by rounding only: sines and cosines within
/// 2^-52 of libm's (angle_increment.hpp). A new plant per run gives a run the same bits
/// every time (the simulator builds one per run). For 2 and 3 joints
/// the state and the RK4 stages are fixed-size (on the stack, no run-time-size loops), and on
/// the chapter's two robots (`PlanarArm`, `MobileArm`) the stages call the model's
/// `forward_dynamics_fixed()` directly, not through the `Model` interface: the same bits. The
/// model must outlive the plant.
class ClosedFormRk4Plant final : public Plant {
 public:
  explicit ClosedFormRk4Plant(const Model& model);
  std::string_view name() const noexcept override { return "rk4"; }
  Eigen::Index dof() const noexcept override { return n_; }
  bool advance(Eigen::Ref<Eigen::VectorXd> y, const Eigen::Ref<const Eigen::VectorXd>& q_applied,
               double t, double dt, int substeps) noexcept override;
 private:
  /// dy/dt = (qdot, H^-1 (Q_a - C), sum |Q_a qdot|) at y ((2n + 1) x 1) with qa = Q_a
  /// ((n x 1)) held, from `model` (model_ as M: Model, or the concrete PlanarArm / MobileArm).
  /// N: n at compile time (2, 3), or Eigen::Dynamic.
  template <int N, typename M, typename Vec, typename JointVec>
  void derivative(const M& model, const Vec& y, const JointVec& qa, Vec& dydt) noexcept;

  /// advance() with a state of compile-time size D = 2n + 1 (or Dynamic), through `model`.
  template <int D, typename M>
  bool advance_sized(const M& model, Eigen::Ref<Eigen::VectorXd> y,
                     const Eigen::Ref<const Eigen::VectorXd>& q_applied, double t, double h,
                     int substeps) noexcept;

  const Model& model_;
  const PlanarArm* planar_;     // model_ if it is the 2R arm, else null
  const MobileArm* mobile_;     // model_ if it is the mobile manipulator, else null
  Eigen::Index n_;
  ModelData data_;              // model terms inside the RK4 stages
  Rk4Workspace rk4_;            // stages of the run-time-sized path (n > 3)
  Eigen::VectorXd y_;           // (2n + 1) working copy of the state (n > 3)
  Eigen::VectorXd q_applied_;   // (n) Q_a held over the period (n > 3)
};

}  // namespace tmtj
