#pragma once
/// \file butterworth.hpp
/// Second-order Butterworth low-pass filter, one independent channel per task axis
/// (eq 11.23 filters the TMTJ switching gains with it).
///
/// Design: analog prototype H(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2), discretised with the
/// bilinear transform and the cutoff pre-warped, so the digital filter has exactly -3 dB at
/// `cutoff_hz`. With K = tan(pi fc dt) and a0 = 1 + sqrt(2) K + K^2:
///
///     b0 = K^2 / a0,  b1 = 2 b0,  b2 = b0,  a1 = 2 (K^2 - 1) / a0,  a2 = (1 - sqrt(2) K + K^2) / a0
///     y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2]
///
/// Realised as direct form II transposed; the state starts at zero. The DC gain is 1 up to
/// rounding: (b0 + b1 + b2) / (1 + a1 + a2) loses digits to cancellation when fc dt is tiny
/// (at fc dt = 1e-8 the DC gain is off by 5 %); at the chapter's fc dt = 0.05 it is 1 to 1e-15.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string_view>

#include "tmtj/control/packet_split.hpp"
#include "tmtj/control/param_check.hpp"

namespace tmtj {

/// The five coefficients of the difference equation above.
struct ButterworthCoefficients {
  double b0 = 0.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

/// Coefficients for cutoff `cutoff_hz` at sample time `dt`. Throws std::invalid_argument
/// unless dt > 0 and 0 < cutoff_hz < 1 / (2 dt) (the Nyquist frequency). `owner` prefixes
/// the parameter names in messages.
inline ButterworthCoefficients butterworth_lowpass2(double cutoff_hz, double dt,
                                                    std::string_view owner = "Butterworth") {
  detail::require_greater(owner, "dt", dt, 0.0, "a finite sample time > 0 s");
  const double nyquist = 0.5 / dt;
  if (!(std::isfinite(cutoff_hz) && cutoff_hz > 0.0 && cutoff_hz < nyquist)) {
    detail::throw_param(owner, "cutoff_hz", detail::format_number(cutoff_hz),
                        "0 < cutoff_hz < 1 / (2 dt) = " + detail::format_number(nyquist) + " Hz");
  }
  const double k = std::tan(std::numbers::pi * cutoff_hz * dt);  // pre-warped analog cutoff
  const double k2 = k * k;
  const double a0 = 1.0 + std::numbers::sqrt2 * k + k2;
  ButterworthCoefficients c;
  c.b0 = k2 / a0;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k2 - 1.0) / a0;
  c.a2 = (1.0 - std::numbers::sqrt2 * k + k2) / a0;
  return c;
}

/// `M` independent channels of the filter. noexcept, allocation-free steps.
template <int M = Eigen::Dynamic, typename Scalar = double>
class ButterworthLowpass2 {
 public:
  using Vector = Eigen::Matrix<Scalar, M, 1>;

  /// The filter's memory: the two DF-II-transposed delay registers per channel.
  struct State {
    Vector z1;  ///< (M x 1)
    Vector z2;  ///< (M x 1)
  };

  ButterworthLowpass2(const ButterworthCoefficients& c, Eigen::Index channels) : c_(c) {
    state_.z1.setZero(channels);
    state_.z2.setZero(channels);
  }

  /// y = filter(x) for every channel at once; advances the state. x and y must be distinct.
  template <typename X, typename Y>
  void step(const Eigen::MatrixBase<X>& x, Eigen::MatrixBase<Y>& y) noexcept {
    output(x, y);
    advance(x, y);
  }

  /// The first half of step(): y = filter(x), the state untouched. A caller that may reject
  /// the step (TMTJ on a non-finite command) computes y first and advances only on success.
  template <typename X, typename Y>
  void output(const Eigen::MatrixBase<X>& x, Eigen::MatrixBase<Y>& y) const noexcept {
    detail::assign_split(y, Scalar(c_.b0) * x.array() + state_.z1.array());
  }

  /// The second half of step(): advances the state with the x and y of output(x, y).
  template <typename X, typename Y>
  void advance(const Eigen::MatrixBase<X>& x, const Eigen::MatrixBase<Y>& y) noexcept {
    detail::assign_split(state_.z1, Scalar(c_.b1) * x.array() - Scalar(c_.a1) * y.array() + state_.z2.array());
    detail::assign_split(state_.z2, Scalar(c_.b2) * x.array() - Scalar(c_.a2) * y.array());
  }

  void reset() noexcept {
    state_.z1.setZero();
    state_.z2.setZero();
  }

  const State& state() const noexcept { return state_; }
  /// Restores a state saved with `state()` (same size).
  void set_state(const State& s) noexcept {
    state_.z1 = s.z1;
    state_.z2 = s.z2;
  }
  const ButterworthCoefficients& coefficients() const noexcept { return c_; }
  Eigen::Index channels() const noexcept { return state_.z1.size(); }

 private:
  ButterworthCoefficients c_;
  State state_;
};

}  // namespace tmtj
