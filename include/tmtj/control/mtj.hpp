#pragma once
/// \file mtj.hpp
/// Modified Transpose Jacobian control (MTJ), eqs 11.9 - 11.11:
///
///     F_t   = Kp e + Kd edot + Kt F_{t-dt},          Q = J(q)^T F_t
///     Kt_ii = exp(-(|e_i| / emax_i + |edot_i| / edotmax_i))
///
/// The stored "control command of the previous step" is the law's own task-space command
/// F (not the joint torque), zero before the first step; under an actuator disturbance the
/// law still stores its own undisturbed F. With small errors Kt -> 1 and the stored command
/// approximates the dynamics (feedback linearization without a model); with large errors
/// Kt -> 0 and the law falls back to TJ. emax and edotmax are the sensitivity thresholds
/// the user must tune per robot; TMTJ (tmtj.hpp) removes them.
///
/// Units: emax in m (rad), edotmax in m/s (rad/s). Real-time: see tj.hpp and status.hpp.

#include <Eigen/Core>
#include <string_view>

#include "tmtj/control/array_exp.hpp"
#include "tmtj/control/law_io.hpp"
#include "tmtj/control/packet_split.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/task_gains.hpp"

namespace tmtj {

template <int N = Dynamic, int M = N, typename Scalar = double>
class MtjLaw {
 public:
  using Shapes = LawShapes<N, M, Scalar>;
  using Input = TaskInput<N, M, Scalar>;
  using Output = LawOutput<N, M, Scalar>;
  static constexpr std::string_view kName = "mtj";

  struct Params {
    typename Shapes::TaskMatrix kp;        ///< (M x M) position gain, symmetric positive definite
    typename Shapes::TaskMatrix kd;        ///< (M x M) rate gain, symmetric positive definite
    typename Shapes::TaskVector e_max;     ///< (M x 1) error thresholds, each > 0 (chapter: 1 m)
    typename Shapes::TaskVector edot_max;  ///< (M x 1) rate thresholds, each > 0 (chapter: 10 m/s)
  };

  /// Throws std::invalid_argument naming the parameter.
  explicit MtjLaw(const Params& params, Eigen::Index joints = N)
      : params_(params), gains_(params.kp, params.kd, "MtjLaw"), n_(joints) {
    detail::require_joints<N>("MtjLaw", joints);
    detail::require_positive_vector("MtjLaw", "e_max", params.e_max, gains_.size());
    detail::require_positive_vector("MtjLaw", "edot_max", params.edot_max, gains_.size());
    inv_e_max_ = params.e_max.cwiseInverse();
    inv_edot_max_ = params.edot_max.cwiseInverse();
    // A threshold so small that its reciprocal overflows would turn 0 / emax into NaN.
    if (!inv_e_max_.allFinite())
      detail::throw_param("MtjLaw", "e_max", detail::format_matrix(params.e_max.transpose()),
                          "entries whose reciprocal is finite (>= 1e-300)");
    if (!inv_edot_max_.allFinite())
      detail::throw_param("MtjLaw", "edot_max", detail::format_matrix(params.edot_max.transpose()),
                          "entries whose reciprocal is finite (>= 1e-300)");
    f_prev_.setZero(gains_.size());
  }

  /// One control period. noexcept, allocation-free.
  TMTJ_FLATTEN Status update(const Input& in, Output& out) noexcept {
    const Status s = detail::check_task_input(in, out, n_, gains_.size());
    if (s != Status::Ok) return detail::safe_output(out, s);
    // Switching gain (eq 11.11), then F = Kp e + Kd edot + Kt F_prev (eqs 11.9, 11.10).
    detail::array_exp(-(in.e.array().abs() * inv_e_max_.array() +
                        in.edot.array().abs() * inv_edot_max_.array()),
                      out.Kt);
    gains_.apply(in.e, in.edot, out.F);
    detail::assign_split(out.F, out.F.array() + out.Kt.array() * f_prev_.array());
    if (!detail::write_transpose_command(in.J, out))
      return detail::safe_output(out, Status::NonFiniteOutput);
    detail::assign_split(f_prev_, out.F.array());
    return Status::Ok;
  }

  /// Forgets the stored command: the next step is a TJ step.
  void reset() noexcept { f_prev_.setZero(); }

  /// (M x 1) the stored task command F_{t-dt}.
  const typename Shapes::TaskVector& stored_command() const noexcept { return f_prev_; }
  Input make_input() const { return make_task_input<Input>(n_, gains_.size()); }
  Output make_output() const { return make_law_output<Output>(n_, gains_.size()); }
  Eigen::Index joints() const noexcept { return n_; }
  Eigen::Index task_dim() const noexcept { return gains_.size(); }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  TaskGains<M, Scalar> gains_;
  Eigen::Index n_;
  typename Shapes::TaskVector inv_e_max_;     // 1 / e_max, so the step multiplies
  typename Shapes::TaskVector inv_edot_max_;  // 1 / edot_max
  typename Shapes::TaskVector f_prev_;        // F_{t-dt}
};

}  // namespace tmtj
