#pragma once
/// \file trajectory.hpp
/// Desired task-space trajectories x_des(t) with analytic first and second derivatives.
///
/// A trajectory is a path f(phi) driven by a phase phi(t); the derivatives follow from the
/// chain rule: xdot = f'(phi) phidot, xddot = f''(phi) phidot^2 + f'(phi) phiddot.
///  - `Phase` constant:     phi = w t (eqs 11.24, 11.25).
///  - `Phase` rising:       w(t) = w_final - (w_final - w) exp(-t / tau)  (eq 11.26 with
///                          w = 1, w_final = 3, tau = 1 s). Read as the integrated phase
///                          phi = integral of w dt (the project's default), or as the product
///                          phi = w(t) t (the documented alternative).
///
/// A loop that evaluates one trajectory at successive times holds a `TrajectoryData` and calls
/// `evaluate_tracked()`: the path's one sine and cosine per evaluation then come by angle
/// addition from the data's anchor (angle_increment.hpp) instead of a libm call, while the
/// angle stays within 1/16 rad of it. Trajectories themselves stay const, and can be shared
/// by threads; each loop keeps its own data.

#include <Eigen/Core>
#include <limits>
#include <memory>

#include "tmtj/model/angle_increment.hpp"

namespace tmtj {

/// The time law of the phase.
struct PhaseParams {
  enum class Kind { constant, rising };
  enum class Reading { integrated, product };
  Kind kind = Kind::constant;
  double w = 1.0;        ///< rad/s: the rate (constant), or the rate at t = 0 (rising). Finite.
  double w_final = 3.0;  ///< rad/s: the rate as t -> infinity (rising only). Finite.
  double tau = 1.0;      ///< s, > 0: time constant of the rise (rising only)
  Reading reading = Reading::integrated;  ///< rising only: how eq 11.26 enters the path

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// phi(t) and its first two time derivatives.
struct PhaseValue {
  double phi = 0.0;      ///< rad
  double phidot = 0.0;   ///< rad/s
  double phiddot = 0.0;  ///< rad/s^2
};

/// Evaluates the phase at time t (s).
PhaseValue evaluate_phase(const PhaseParams& p, double t) noexcept;

/// A loop's trigonometric anchor for a trajectory's path angle (the phase phi, or phi + phi0
/// where the path turns through it), read and moved by `Trajectory::evaluate_tracked()`.
/// The default (a NaN angle) is no anchor: the first call sets it, with libm's bits.
struct TrajectoryData {
  double angle_a = std::numeric_limits<double>::quiet_NaN();  ///< rad, the anchor's angle
  double sin_a = 0.0;  ///< sin angle_a
  double cos_a = 1.0;  ///< cos angle_a
};

/// Abstract desired trajectory.
class Trajectory {
 public:
  using Vec = Eigen::Ref<Eigen::VectorXd>;
  virtual ~Trajectory() = default;
  /// m: the number of task axes it describes.
  virtual Eigen::Index dim() const noexcept = 0;
  /// Writes x_des(t), xdot_des(t), xddot_des(t), each (m x 1). Never allocates.
  virtual void evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept = 0;
  /// evaluate() for a loop: the path angle's sine and cosine from data's anchor while the
  /// angle is within 1/16 rad of it, else from libm, and then the anchor moves to the angle
  /// (follow_anchor(), angle_increment.hpp). Within 2^-52 of libm's sine and cosine, so the
  /// outputs are within a few ulp of evaluate()'s (tests/test_trajectory.cpp); the same
  /// history of calls gives the same bits. The chapter's loop (dt = 0.01 s, phidot up to about
  /// 3.3 rad/s with the product reading of eq 11.26) moves the angle by at most 0.033 rad per
  /// call, so an anchor serves one call after its own or more.
  /// This default, for a trajectory without an angle to follow, is evaluate().
  virtual void evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                                Vec xddot) const noexcept {
    (void)data;
    evaluate(t, x, xdot, xddot);
  }
};

/// Eq 11.24, the perturbed circle of the fixed-base experiments (m = 2):
///   x = R cos(phi + phi0) + a sin(k phi) + cx,   y = R sin(phi + phi0) + a sin(k phi) + cy
struct PerturbedCircleParams {
  double radius = 1.4142135623730951;  ///< m, > 0 (default sqrt(l1^2 + l2^2) = sqrt 2)
  double phase0 = 0.7853981633974483;  ///< rad (default pi/4)
  double ripple = 0.1;                 ///< m, amplitude a of the sin(k phi) perturbation
  double harmonic = 5.0;               ///< k, multiple of the phase in the perturbation
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< m, (cx, cy)
  void validate() const;
};

/// One libm sincos per evaluation, of phi (evaluate_tracked(): from its anchor): the sine and
/// cosine of phi + phi0 follow by a rotation through phi0 (its sine and cosine kept from
/// construction), and those of k phi, for an integer k with |k| <= kMaxPowerHarmonic (the chapter's
/// k = 5), as the k-th power of cos phi + i sin phi by squaring; any other k takes libm's sin and
/// cos of k phi. Against eq 11.24 in long double, x, xdot and xddot are within (4 + |k|) ulp of
/// their scale (tests/test_trajectory.cpp); libm's sin(k phi) would first round k phi, an error
/// that grows with |k phi|, where the power's grows with |k| only.
class PerturbedCircle final : public Trajectory {
 public:
  /// The largest |k| whose sine and cosine of k phi come from a power (2 log2 |k| + 1 complex
  /// products at most; the power multiplies the half-ulp angle error of cos phi + i sin phi
  /// by |k|).
  static constexpr double kMaxPowerHarmonic = 16.0;

  PerturbedCircle(const PerturbedCircleParams& path, const PhaseParams& phase);
  Eigen::Index dim() const noexcept override { return 2; }
  void evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept override;
  /// The anchor follows phi.
  void evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                        Vec xddot) const noexcept override;

 private:
  /// The outputs at phase ph, given (sin phi, cos phi). Defined, and inlined, in
  /// trajectory.cpp.
  inline void evaluate_at(const PhaseValue& ph, SinCos phi, Vec x, Vec xdot,
                          Vec xddot) const noexcept;

  PerturbedCircleParams path_;
  PhaseParams phase_;
  double cos_phase0_ = 1.0;  ///< cos phi0
  double sin_phase0_ = 0.0;  ///< sin phi0
  int power_ = -1;  ///< |k| when k phi's sine and cosine come from a power (k an integer,
                    ///< |k| <= kMaxPowerHarmonic), else -1
};

/// Eq 11.25, the ellipse with a swinging end-effector angle of the mobile base (m = 3):
///   x = ax cos(phi) + cx,   y = ay sin(phi) + cy,   theta = a_theta cos(phi) + theta0
struct EllipseParams {
  double ax = 1.0;                      ///< m
  double ay = 0.1;                      ///< m
  double a_theta = 0.12;                ///< rad
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< m, (cx, cy)
  double theta0 = 2.6179938779914944;   ///< rad (default 5 pi / 6)
  void validate() const;
};

class Ellipse final : public Trajectory {
 public:
  Ellipse(const EllipseParams& path, const PhaseParams& phase);
  Eigen::Index dim() const noexcept override { return 3; }
  void evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept override;
  /// The anchor follows phi.
  void evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                        Vec xddot) const noexcept override;

 private:
  /// The outputs at phase ph, given (sin phi, cos phi). Defined, and inlined, in
  /// trajectory.cpp.
  inline void evaluate_at(const PhaseValue& ph, SinCos phi, Vec x, Vec xdot,
                          Vec xddot) const noexcept;

  EllipseParams path_;
  PhaseParams phase_;
};

/// A circle in a Cartesian plane with the orientation held (not in the chapter; for general
/// robots with a 3-D position or 6-D pose task), m = 3 (x, y, z) or 6 (x, y, z, rx, ry, rz):
///   p = centre + radius (cos(phi + phi0) u + sin(phi + phi0) v),   orientation = constant
/// with (u, v) the plane's axes: xy (x, y), yz (y, z), xz (x, z). The orientation entries are a
/// constant rotation vector in the convention of the model's rx, ry, rz axes (MujocoModel: the
/// rotation log(R_des R_ref^T)); their rates and accelerations are 0, which is also the desired
/// angular velocity and acceleration.
struct CartesianCircleParams {
  enum class Plane { xy, yz, xz };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       ///< m
  double radius = 0.1;                                    ///< m, >= 0
  double phase0 = 0.0;                                    ///< rad
  Plane plane = Plane::yz;
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  ///< rad, rotation vector, |.| <= pi
  bool with_orientation = true;                           ///< m = 6 (true) or 3 (false)
  void validate() const;
};

class CartesianCircle final : public Trajectory {
 public:
  CartesianCircle(const CartesianCircleParams& path, const PhaseParams& phase);
  Eigen::Index dim() const noexcept override { return path_.with_orientation ? 6 : 3; }
  void evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept override;
  /// The anchor follows phi + phi0.
  void evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                        Vec xddot) const noexcept override;

 private:
  /// The outputs at phase ph, given (sin(phi + phi0), cos(phi + phi0)). Defined, and inlined,
  /// in trajectory.cpp.
  inline void evaluate_at(const PhaseValue& ph, SinCos angle, Vec x, Vec xdot,
                          Vec xddot) const noexcept;

  CartesianCircleParams path_;
  PhaseParams phase_;
  int iu_ = 1, iv_ = 2;  // indices of the plane's axes
};

}  // namespace tmtj
