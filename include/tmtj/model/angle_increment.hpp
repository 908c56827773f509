#pragma once
/// \file angle_increment.hpp
/// sin q and cos q for a q near an anchor angle q_a whose sine and cosine are known:
///
///     d = q - q_a,   sin q = s_a + (s_a (cos d - 1) + c_a sin d),
///                    cos q = c_a + (c_a (cos d - 1) - s_a sin d),
///
/// with sin d and cos d - 1 from their Taylor series (to d^9 and d^10) for |d| <= 1/16,
/// where the first omitted terms are below 2^-80 (far under half an ulp of the result); any
/// other d, and a NaN anchor, take libm's sincos. Why: within one RK4 step the plant's
/// stages sit within qdot dt of the step's start, and libm's sincos (about 60 cycles, on the
/// stage's critical path) is most of a stage; the series' chain is about half of that.
///
/// Accuracy: an absolute error of a few 1e-17 beside libm's (tests/test_model.cpp bounds it
/// by 2^-52 over the whole range of d), as for the angle addition the models already use for
/// q1 + q2; near a zero of sin or cos that is not a small relative error. At d = 0 the
/// anchor's own bits. Not bit-identical to libm elsewhere: a plant that uses it integrates a
/// state that differs from libm's in the last bits.

#include <cmath>

namespace tmtj {

/// sin and cos of one angle.
struct SinCos {
  double s = 0.0;  ///< sin q
  double c = 1.0;  ///< cos q
};

/// The largest |q - q_a| served by the series (rad): 1/16, about 3.6 degrees.
inline constexpr double kMaxAngleIncrement = 0.0625;

/// sin q and cos q from the anchor (q_a, sin q_a, cos q_a) when |q - q_a| <= 1/16, else
/// from libm. noexcept, no branch on the result's value beyond that range check.
inline SinCos sincos_near(double q, double qa, double sa, double ca) noexcept {
  const double d = q - qa;
  if (!(std::abs(d) <= kMaxAngleIncrement)) return {std::sin(q), std::cos(q)};
  const double d2 = d * d;
  // sin d = d + d^3 (-1/3! + d^2 (1/5! + d^2 (-1/7! + d^2 / 9!)))
  const double ps = -1.0 / 6.0 + d2 * (1.0 / 120.0 + d2 * (-1.0 / 5040.0 + d2 * (1.0 / 362880.0)));
  const double sin_d = d + d * d2 * ps;
  // cos d - 1 = d^2 (-1/2! + d^2 (1/4! + d^2 (-1/6! + d^2 (1/8! - d^2 / 10!))))
  const double pc = -0.5 + d2 * (1.0 / 24.0 + d2 * (-1.0 / 720.0 +
                                 d2 * (1.0 / 40320.0 + d2 * (-1.0 / 3628800.0))));
  const double cos_d_m1 = d2 * pc;
  return {sa + (sa * cos_d_m1 + ca * sin_d), ca + (ca * cos_d_m1 - sa * sin_d)};
}

/// sin q and cos q for a loop whose angle moves little from one call to the next: from the
/// anchor (q_a, s_a, c_a) by sincos_near() while |q - q_a| <= 1/16; otherwise (a NaN q_a
/// included: no anchor yet) from libm, and the anchor moves to q, so that the next calls take
/// the series again. At the anchor itself, libm's bits. The closed-form models' per-state
/// calls (model.hpp, detail::tracked_sincos) and the trajectories' phase
/// (trajectory.hpp, TrajectoryData) follow their anchors with it.
inline SinCos follow_anchor(double q, double& qa, double& sa, double& ca) noexcept {
  if (std::abs(q - qa) <= kMaxAngleIncrement) return sincos_near(q, qa, sa, ca);
  qa = q;
  sa = std::sin(q);
  ca = std::cos(q);
  return {sa, ca};
}

}  // namespace tmtj
