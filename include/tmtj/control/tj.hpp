#pragma once
/// \file tj.hpp
/// Transpose Jacobian control (TJ), eq 11.8:
///
///     F = Kp e + Kd edot,        Q = J(q)^T F
///
/// with e = x_des - x, edot = xdot_des - J(q) qdot. No model of the robot's dynamics is used.
/// J may be non-square (M < N, redundant arms): Q = J^T F needs no inverse.
///
/// Units: e in m (rad for angular task axes), F in N (N m), Q in N m (N for prismatic joints).
/// Real-time: `update()` is noexcept, never allocates, and never writes a non-finite Q; see
/// `Status` for the safe output. Parameters are checked once, by the constructor.

#include <string_view>

#include "tmtj/control/law_io.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/task_gains.hpp"

namespace tmtj {

template <int N = Dynamic, int M = N, typename Scalar = double>
class TjLaw {
 public:
  using Shapes = LawShapes<N, M, Scalar>;
  using Input = TaskInput<N, M, Scalar>;
  using Output = LawOutput<N, M, Scalar>;
  static constexpr std::string_view kName = "tj";

  struct Params {
    typename Shapes::TaskMatrix kp;  ///< (M x M) position gain, symmetric positive definite (1/s^2 scale)
    typename Shapes::TaskMatrix kd;  ///< (M x M) rate gain, symmetric positive definite
  };

  /// Throws std::invalid_argument naming the parameter. `joints` = N (needed for Dynamic N).
  explicit TjLaw(const Params& params, Eigen::Index joints = N)
      : params_(params), gains_(params.kp, params.kd, "TjLaw"), n_(joints) {
    detail::require_joints<N>("TjLaw", joints);
  }

  /// Q = J^T (Kp e + Kd edot). noexcept, allocation-free.
  TMTJ_FLATTEN Status update(const Input& in, Output& out) noexcept {
    const Status s = detail::check_task_input(in, out, n_, gains_.size());
    if (s != Status::Ok) return detail::safe_output(out, s);
    gains_.apply(in.e, in.edot, out.F);
    out.Kt.setZero();
    if (!detail::write_transpose_command(in.J, out))
      return detail::safe_output(out, Status::NonFiniteOutput);
    return Status::Ok;
  }

  /// TJ keeps no state; present for the common shape of the laws.
  void reset() noexcept {}

  Input make_input() const { return make_task_input<Input>(n_, gains_.size()); }
  Output make_output() const { return make_law_output<Output>(n_, gains_.size()); }
  Eigen::Index joints() const noexcept { return n_; }
  Eigen::Index task_dim() const noexcept { return gains_.size(); }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  TaskGains<M, Scalar> gains_;
  Eigen::Index n_;
};

}  // namespace tmtj
