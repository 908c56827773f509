#pragma once
/// \file mb.hpp
/// Model-based computed-torque control in task space (MB), eqs 11.3b - 11.6:
///
///     u    = Kp e + Kd edot + xddot_des                         (eq 11.6)
///     Hhat = J^-T H J^-1,   Chat = J^-T C - Hhat Jdot qdot      (eq 11.3b)
///     F    = Hhat u + Chat,  Q = J^T F                          (eq 11.4)
///
/// On the exact model this linearizes and decouples the task dynamics: xddot = u (eq 11.5).
/// It needs H(q), C(q, qdot) and Jdot qdot from a model, and a square, invertible J
/// (M == N): J is factorised once per step (LU with partial pivoting) and every J^-1, J^-T
/// is a solve, never an explicit inverse. qdot is the measured rate.
///
/// `form` selects how the same law is evaluated:
///  - task_space (default): the chapter's equations literally, Hhat and Chat formed;
///  - joint_space: the algebraically equal Q = H J^-1 (u - Jdot qdot) + C, F = J^-T Q,
///    cheaper (one matrix-vector product with H instead of two triangular matrix solves).
///
/// Real-time: noexcept, allocation-free. A J whose reciprocal condition estimate is below
/// `min_rcond` gives Status::SingularJacobian and the safe output (Q = 0).

#include <Eigen/Core>
#include <string_view>

#include "tmtj/control/law_io.hpp"
#include "tmtj/control/lu_solver.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/task_gains.hpp"

namespace tmtj {

template <int N = Dynamic, int M = N, typename Scalar = double>
class MbLaw {
  static_assert(N == M || N == Dynamic || M == Dynamic, "MB needs a square Jacobian: M == N");

 public:
  using Shapes = LawShapes<N, M, Scalar>;
  using Input = MbInput<N, M, Scalar>;
  using Output = LawOutput<N, M, Scalar>;
  static constexpr std::string_view kName = "mb";

  enum class Form { task_space, joint_space };

  struct Params {
    typename Shapes::TaskMatrix kp;  ///< (M x M) position gain, symmetric positive definite
    typename Shapes::TaskMatrix kd;  ///< (M x M) rate gain, symmetric positive definite
    Form form = Form::task_space;    ///< how the law is evaluated (same result)
    double min_rcond = 1e-10;        ///< > 0: J with a smaller reciprocal condition is singular
  };

  /// Throws std::invalid_argument naming the parameter; also when M != N.
  explicit MbLaw(const Params& params, Eigen::Index joints = N)
      : params_(params), gains_(params.kp, params.kd, "MbLaw"), n_(joints),
        // sized before `joints` is checked below: never with a size the type cannot take
        lu_(N == Dynamic ? (joints > 0 ? joints : 0) : N) {
    detail::require_joints<N>("MbLaw", joints);
    if (joints != gains_.size()) {
      detail::throw_param("MbLaw", "joints", std::to_string(joints),
                          "M = N: the model-based law needs a square Jacobian (M = " +
                              std::to_string(gains_.size()) + " task axes)");
    }
    detail::require_greater("MbLaw", "min_rcond", params.min_rcond, 0.0, "a finite number > 0");
    const Eigen::Index n = joints;
    h_hat_.setZero(n, n);
    w_.setZero(n, n);
    u_.setZero(n);
    c_hat_.setZero(n);
  }

  /// One control period. noexcept, allocation-free.
  TMTJ_FLATTEN Status update(const Input& in, Output& out) noexcept {
    const Eigen::Index n = n_;
    Status s = detail::check_task_input(in, out, n, n);
    if (s == Status::Ok) s = check_model_terms(in);
    if (s != Status::Ok) return detail::safe_output(out, s);

    lu_.compute(in.J);
    if (!(lu_.rcond() >= Scalar(params_.min_rcond)))
      return detail::safe_output(out, Status::SingularJacobian);

    gains_.apply(in.e, in.edot, u_);
    u_ += in.xddot_des;  // eq 11.6
    if (params_.form == Form::task_space) {
      // W = J^-T H; then J^-T W^T = J^-T H^T J^-1 = Hhat^T, transposed back in place
      // (square, so no temporary; H need not be symmetric).
      lu_.solve_transposed(in.H, w_);
      w_.transposeInPlace();
      lu_.solve_transposed(w_, h_hat_);
      h_hat_.transposeInPlace();
      // Chat = J^-T C - Hhat Jdot qdot;  F = Hhat u + Chat;  Q = J^T F.
      lu_.solve_transposed(in.C, c_hat_);
      c_hat_.noalias() -= h_hat_ * in.jdot_qdot;
      out.F = c_hat_;
      out.F.noalias() += h_hat_ * u_;
      out.Q.noalias() = in.J.transpose() * out.F;
    } else {
      // Q = H J^-1 (u - Jdot qdot) + C, then F = J^-T Q.
      u_ -= in.jdot_qdot;
      lu_.solve(u_, c_hat_);  // joint acceleration J^-1 (u - Jdot qdot)
      out.Q = in.C;
      out.Q.noalias() += in.H * c_hat_;
      lu_.solve_transposed(out.Q, out.F);
    }
    out.Kt.setZero();
    if (!detail::output_finite(out)) return detail::safe_output(out, Status::NonFiniteOutput);
    return Status::Ok;
  }

  /// MB keeps no state between steps.
  void reset() noexcept {}

  Input make_input() const { return make_mb_input<Input>(n_, n_); }
  Output make_output() const { return make_law_output<Output>(n_, n_); }
  Eigen::Index joints() const noexcept { return n_; }
  Eigen::Index task_dim() const noexcept { return n_; }
  const Params& params() const noexcept { return params_; }

 private:
  Status check_model_terms(const Input& in) const noexcept {
    if constexpr (N == Dynamic || M == Dynamic) {
      if (in.xddot_des.size() != n_ || in.H.rows() != n_ || in.H.cols() != n_ ||
          in.C.size() != n_ || in.jdot_qdot.size() != n_)
        return Status::SizeMismatch;
    }
    if (!detail::all_finite(in.xddot_des) || !detail::all_finite(in.H) ||
        !detail::all_finite(in.C) || !detail::all_finite(in.jdot_qdot))
      return Status::NonFiniteInput;
    return Status::Ok;
  }

  Params params_;
  TaskGains<M, Scalar> gains_;
  Eigen::Index n_;
  LuSolver<N, Scalar> lu_;             // factors of J, allocation-free solves and rcond
  typename Shapes::JointMatrix h_hat_;  // Hhat
  typename Shapes::JointMatrix w_;      // J^-T H
  typename Shapes::TaskVector u_;       // auxiliary control u
  typename Shapes::TaskVector c_hat_;   // Chat (task_space) or J^-1 (u - Jdot qdot)
};

}  // namespace tmtj
