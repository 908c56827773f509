#pragma once
/// \file tmtj.hpp
/// Tuned Modified Transpose Jacobian control (TMTJ), eqs 11.9, 11.10, 11.13, 11.23:
///
///     u     = Kp e + Kd edot
///     k_i   = exp(-| u_i / (r F_{t-dt,i}) |^s)            (eq 11.13; k_i = 0 when F_{t-dt,i} = 0)
///     Kt_ii = clip(Butterworth(k_i), 0, 1)                (eq 11.23)
///     F_t   = u + Kt F_{t-dt},        Q = J(q)^T F_t      (eqs 11.9, 11.10)
///
/// The switching gain is computed from the ratio of the PD command to the stored command, so
/// no per-robot sensitivity thresholds are needed (MTJ's emax, edotmax). r and s are
/// non-dimensional; Proposition 11.1 (tuning.hpp) gives the conditions s > 1,
/// r > exp(1/s - 1) (1 - 1/s)^(1 - 1/s) s, which the chapter's r = s = 1.5 meet.
///
/// Choices where the chapter is open (docs/interpretations.md):
///  - the stored command is the law's own task-space F, zero before the first step, so the
///    first step is a TJ step (Kt = 0);
///  - F_{t-dt,i} == 0 gives k_i = 0, which also covers 0/0 (no NaN ever enters);
///  - the filter is a 2nd-order Butterworth low-pass (bilinear, pre-warped), state starting
///    at zero; its output is clipped to [0, 1] before use while its state keeps the
///    unclipped value. `filter = false` uses k directly.
///
/// Units: as tj.hpp; dt in s, cutoff_hz in Hz. Real-time: see status.hpp.

#include <Eigen/Core>
#include <string_view>

#include "tmtj/control/array_exp.hpp"
#include "tmtj/control/butterworth.hpp"
#include "tmtj/control/law_io.hpp"
#include "tmtj/control/packet_split.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/task_gains.hpp"

namespace tmtj {

template <int N = Dynamic, int M = N, typename Scalar = double>
class TmtjLaw {
 public:
  using Shapes = LawShapes<N, M, Scalar>;
  using Input = TaskInput<N, M, Scalar>;
  using Output = LawOutput<N, M, Scalar>;
  static constexpr std::string_view kName = "tmtj";
  /// Up to this many task axes s = 1.5 takes the regrouped form of a^s (see neg_ratio_to_s).
  static constexpr Eigen::Index kRegroupMaxAxes = 2;

  struct Params {
    typename Shapes::TaskMatrix kp;  ///< (M x M) position gain, symmetric positive definite
    typename Shapes::TaskMatrix kd;  ///< (M x M) rate gain, symmetric positive definite
    double r = 1.5;          ///< > 0, non-dimensional scale of the ratio (eq 11.13)
    double s = 1.5;          ///< > 0, exponent of the ratio (eq 11.13)
    bool filter = true;      ///< apply the Butterworth low-pass of eq 11.23 to Kt
    double cutoff_hz = 5.0;  ///< Hz, 0 < cutoff_hz < 1 / (2 dt); used when filter
    double dt = 0.01;        ///< s, > 0: the control period the filter runs at
  };

  /// Throws std::invalid_argument naming the parameter.
  explicit TmtjLaw(const Params& params, Eigen::Index joints = N)
      : params_(params),
        gains_(params.kp, params.kd, "TmtjLaw"),
        n_(joints),
        filter_(params.filter ? butterworth_lowpass2(params.cutoff_hz, params.dt, "TmtjLaw")
                              : ButterworthCoefficients{},
                gains_.size()) {
    detail::require_joints<N>("TmtjLaw", joints);
    detail::require_greater("TmtjLaw", "r", params.r, 0.0, "a finite number > 0");
    detail::require_greater("TmtjLaw", "s", params.s, 0.0, "a finite number > 0");
    const Eigen::Index m = gains_.size();
    if (!std::isfinite(1.0 / params.r))
      detail::throw_param("TmtjLaw", "r", detail::format_number(params.r),
                          "a number whose reciprocal is finite (>= 1e-300)");
    inv_r_ = Scalar(1.0 / params.r);
    power_ = params.s == 1.0   ? Power::one
             : params.s == 1.5 ? (m <= kRegroupMaxAxes ? Power::three_halves_regrouped
                                                       : Power::three_halves)
             : params.s == 2.0 ? Power::two
                               : Power::general;
    f_prev_.setZero(m);
    work_.setZero(m);
    filtered_.setZero(m);
  }

  /// One control period. noexcept, allocation-free.
  TMTJ_FLATTEN Status update(const Input& in, Output& out) noexcept {
    const Status s = detail::check_task_input(in, out, n_, gains_.size());
    if (s != Status::Ok) return detail::safe_output(out, s);
    gains_.apply(in.e, in.edot, out.F);  // u, kept in F until the memory term is added
    if constexpr (M == Dynamic) {
      return finish(in, out, work_, filtered_, out.Kt);
    } else {
      // At a compile-time size the scratch is local, so the chain from this step's F_prev to
      // its F (division, exp, filter, clip, memory term) stays in registers: the members
      // would send it through memory three times, each a store-to-load round trip.
      // (y is read only where the filter wrote it; zeroed so that no path reads it unset.)
      typename Shapes::TaskVector k, kt, y = Shapes::TaskVector::Zero();
      const Status r = finish(in, out, k, y, kt);
      detail::assign_split(out.Kt, kt.array());
      return r;
    }
  }

  /// Forgets the stored command and the filter state: the next step is a TJ step.
  void reset() noexcept {
    f_prev_.setZero();
    filter_.reset();
  }

  /// (M x 1) the stored task command F_{t-dt}.
  const typename Shapes::TaskVector& stored_command() const noexcept { return f_prev_; }
  const ButterworthLowpass2<M, Scalar>& filter() const noexcept { return filter_; }
  Input make_input() const { return make_task_input<Input>(n_, gains_.size()); }
  Output make_output() const { return make_law_output<Output>(n_, gains_.size()); }
  Eigen::Index joints() const noexcept { return n_; }
  Eigen::Index task_dim() const noexcept { return gains_.size(); }
  const Params& params() const noexcept { return params_; }

 private:
  enum class Power { one, three_halves, three_halves_regrouped, two, general };

  // The step from u (in out.F) on: k (M x 1) the switching gains, y (M x 1) the unclipped
  // filter output, kt (M x 1) the gains applied. kt may be out.Kt; the caller copies it there
  // otherwise.
  template <typename K, typename Y, typename KT>
  EIGEN_ALWAYS_INLINE Status finish(const Input& in, Output& out, K& k, Y& y, KT& kt) noexcept {
    // a_i = |u_i / (r F_prev_i)|, then k_i = exp(-a_i^s); k_i = 0 where F_prev_i = 0.
    const bool no_zero = neg_ratio_to_s(out.F, k);
    detail::array_exp(k.array(), k);
    // Eigen 3.4 does not vectorise select() (nor an exp inside one), so the select runs only
    // in the rare step with a zero in F_prev (the first, and after reset()); it discards the
    // inf or NaN the division gave there.
    if (!no_zero && (f_prev_.array() == Scalar(0)).any())
      k.array() = (f_prev_.array() == Scalar(0)).select(Scalar(0), k.array());
    if (params_.filter) {
      filter_.output(k, y);  // the filter advances once the step is accepted
      detail::assign_split(kt, y.array().max(Scalar(0)).min(Scalar(1)));
    } else {
      detail::assign_split(kt, k.array());
    }
    detail::assign_split(out.F, out.F.array() + kt.array() * f_prev_.array());
    if (!detail::write_transpose_command(in.J, out)) {
      kt.setZero();
      return detail::safe_output(out, Status::NonFiniteOutput);
    }
    // F_prev is stored before the filter's state: stored after it, F would be read back from
    // out.F (the compiler cannot tell that the state's stores leave out.F alone), one more
    // store-to-load round trip on the chain from this step's F to the next step's.
    detail::assign_split(f_prev_, out.F.array());
    if (params_.filter) filter_.advance(k, y);
    return Status::Ok;
  }

  // work = -a^s, a = |u / (r F_prev)|, with an exact cheaper form for the common exponents
  // (no pow for s = 1.5); the sign is taken where it runs beside other work, not after the
  // last operation (-x / y z is -(x / y z) to the bit). Returns true when F_prev is known to
  // hold no zero (the regrouped form's range check passed), so the caller skips its own check.
  //
  // s = 1.5 is regrouped so that the step's chain through F_prev (each step's k needs the
  // last step's F: bench/ law_x2 shows the step bound by it) holds a division and a multiply
  // instead of a division, a square root and a multiply: with c = |u| / r (not on the chain),
  //     a^1.5 = c^1.5 / |F_prev|^1.5 = (c^1.5 / F_prev^2) sqrt|F_prev|,
  // where sqrt|F_prev| runs beside the division. It is the same number within a few ulps as
  // long as F_prev^2 is a normal double (|F_prev| in [2^-511, 2^511], about 1.5e-154 to
  // 6.7e153); a step with any F_prev outside (a zero among them: the first step, after
  // reset()) takes the direct form. Either form overflows only to an a^s whose exp is 0,
  // and underflows only to one whose exp is 1. The regrouping costs one more square root
  // and two more multiplies per axis (docs/op-counts.md), which pays only while the chain,
  // not the amount of work, bounds the step: faster at 2 axes, slower at 3 and 7 in quick
  // runs of bench/ law/tmtj/fixed/<N>, hence kRegroupMaxAxes. A run-time size takes the
  // same form as the fixed size of the same M, so both give the same bits.
  template <typename U, typename W>
  EIGEN_ALWAYS_INLINE bool neg_ratio_to_s(const Eigen::MatrixBase<U>& u, W& work) noexcept {
    if (power_ == Power::three_halves_regrouped) {
      // 2^-511 <= |F_prev| <= 2^511: F_prev^2 in [2^-1022, 2^1022]. Checked on the smallest
      // and the largest |F_prev| (two vector reductions, two branches), not entry by entry
      // against both bounds (four compare-and-branch per axis). In double the three |F_prev|
      // below are one and-mask (the counter tallies each: docs/op-counts.md).
      const auto f = f_prev_.array();
      if (f.abs().minCoeff() >= Scalar(0x1p-511) && f.abs().maxCoeff() <= Scalar(0x1p511)) {
        detail::assign_split(work, u.array().abs() * inv_r_);  // c
        detail::assign_split(work, (-(work.array() * work.array().sqrt()) / f.square()) * f.abs().sqrt());
        return true;
      }
    }
    detail::assign_split(work, (u.array() * inv_r_ / f_prev_.array()).abs());
    switch (power_) {
      case Power::one: detail::assign_split(work, -work.array()); break;
      case Power::three_halves:
      case Power::three_halves_regrouped: detail::assign_split(work, -work.array() * work.array().sqrt()); break;
      case Power::two: detail::assign_split(work, -work.array().square()); break;
      case Power::general: detail::assign_split(work, -work.array().pow(Scalar(params_.s))); break;
    }
    return false;
  }

  Params params_;
  TaskGains<M, Scalar> gains_;
  Eigen::Index n_;
  ButterworthLowpass2<M, Scalar> filter_;
  Scalar inv_r_{};
  Power power_ = Power::general;
  typename Shapes::TaskVector f_prev_;    // F_{t-dt}
  typename Shapes::TaskVector work_;      // scratch: |ratio|^s
  typename Shapes::TaskVector filtered_;  // scratch: unclipped filter output
};

}  // namespace tmtj
