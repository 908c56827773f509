/// \file trajectory.cpp
/// Phase laws and the two desired paths of the chapter (eqs 11.24 - 11.26).

#include "tmtj/sim/trajectory.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tmtj {

namespace {

/// Shortest round-trip text of a double ("0", "0.1", "nan", "inf").
std::string format_value(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

[[noreturn]] void reject(const char* field, double value, const char* rule) {
  throw std::invalid_argument(std::string(field) + " = " + format_value(value) + ": " + rule);
}

void require_finite(const char* field, double value) {
  if (!std::isfinite(value)) reject(field, value, "must be finite");
}

void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) reject(field, value, "must be > 0 and finite");
}

}  // namespace

void PhaseParams::validate() const {
  if (kind != Kind::constant && kind != Kind::rising)
    reject("PhaseParams.kind", static_cast<double>(kind), "must be constant or rising");
  if (reading != Reading::integrated && reading != Reading::product)
    reject("PhaseParams.reading", static_cast<double>(reading), "must be integrated or product");
  require_finite("PhaseParams.w", w);
  require_finite("PhaseParams.w_final", w_final);
  require_positive("PhaseParams.tau", tau);
}

PhaseValue evaluate_phase(const PhaseParams& p, double t) noexcept {
  if (p.kind == PhaseParams::Kind::constant) {
    // phi = w t
    return {p.w * t, p.w, 0.0};
  }
  // Eq 11.26: w(t) = w_f - (w_f - w0) e,  e = exp(-t / tau)
  const double dw = p.w_final - p.w;
  const double e = std::exp(-t / p.tau);
  const double rate = p.w_final - dw * e;            // w(t)
  const double rate_d = dw / p.tau * e;              // w'(t)
  const double rate_dd = -dw / (p.tau * p.tau) * e;  // w''(t)
  if (p.reading == PhaseParams::Reading::integrated) {
    // phi = integral_0^t w = w_f t + (w_f - w0) tau (e - 1); expm1 keeps it exact near t = 0
    return {p.w_final * t + dw * p.tau * std::expm1(-t / p.tau), rate, rate_d};
  }
  // phi = w(t) t, so phidot = w + w' t and phiddot = 2 w' + w'' t
  return {rate * t, rate + rate_d * t, 2.0 * rate_d + rate_dd * t};
}

void PerturbedCircleParams::validate() const {
  require_positive("PerturbedCircleParams.radius", radius);
  require_finite("PerturbedCircleParams.phase0", phase0);
  require_finite("PerturbedCircleParams.ripple", ripple);
  require_finite("PerturbedCircleParams.harmonic", harmonic);
  require_finite("PerturbedCircleParams.centre.x", centre.x());
  require_finite("PerturbedCircleParams.centre.y", centre.y());
}

PerturbedCircle::PerturbedCircle(const PerturbedCircleParams& path, const PhaseParams& phase)
    : path_(path), phase_(phase) {
  path_.validate();
  phase_.validate();
  cos_phase0_ = std::cos(path_.phase0);
  sin_phase0_ = std::sin(path_.phase0);
  const double k = path_.harmonic;
  if (k == std::trunc(k) && std::abs(k) <= kMaxPowerHarmonic) power_ = static_cast<int>(std::abs(k));
}

namespace {

/// (c + i s)^p for p >= 0 by squaring: (cos p phi, sin p phi) when (c, s) = (cos phi, sin phi).
EIGEN_ALWAYS_INLINE void rotation_power(double c, double s, int p, double& cp, double& sp) noexcept {
  double rc = 1.0, rs = 0.0;  // the product so far
  while (p > 0) {
    if (p & 1) {
      const double nc = rc * c - rs * s;
      rs = rs * c + rc * s;
      rc = nc;
    }
    p >>= 1;
    if (p > 0) {
      const double nc = c * c - s * s;
      s = 2.0 * c * s;
      c = nc;
    }
  }
  cp = rc;
  sp = rs;
}

}  // namespace

void PerturbedCircle::evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  evaluate_at(ph, {std::sin(ph.phi), std::cos(ph.phi)}, x, xdot, xddot);
}

void PerturbedCircle::evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                                       Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  evaluate_at(ph, follow_anchor(ph.phi, data.angle_a, data.sin_a, data.cos_a), x, xdot, xddot);
}

// Inlined into both callers: the tracked one runs every period of a loop.
EIGEN_ALWAYS_INLINE void PerturbedCircle::evaluate_at(const PhaseValue& ph, SinCos phi, Vec x,
                                                      Vec xdot, Vec xddot) const noexcept {
  const double R = path_.radius;
  const double a = path_.ripple;
  const double k = path_.harmonic;
  // phi's sine and cosine given; phi + phi0 by rotating through phi0, k phi as a power (see
  // the class).
  const double c_phi = phi.c;
  const double s_phi = phi.s;
  const double c = c_phi * cos_phase0_ - s_phi * sin_phase0_;
  const double s = s_phi * cos_phase0_ + c_phi * sin_phase0_;
  double ck, sk;
  if (power_ >= 0) {
    rotation_power(c_phi, s_phi, power_, ck, sk);
    if (k < 0.0) sk = -sk;  // sin(-|k| phi) = -sin(|k| phi)
  } else {
    ck = std::cos(k * ph.phi);
    sk = std::sin(k * ph.phi);
  }

  // f(phi), f'(phi), f''(phi) of eq 11.24; the ripple a sin(k phi) is common to both axes
  const double fx = R * c + a * sk + path_.centre.x();
  const double fy = R * s + a * sk + path_.centre.y();
  const double dfx = -R * s + a * k * ck;
  const double dfy = R * c + a * k * ck;
  const double ddfx = -R * c - a * k * k * sk;
  const double ddfy = -R * s - a * k * k * sk;

  // Chain rule: xdot = f' phidot, xddot = f'' phidot^2 + f' phiddot
  const double v2 = ph.phidot * ph.phidot;
  x(0) = fx;
  x(1) = fy;
  xdot(0) = dfx * ph.phidot;
  xdot(1) = dfy * ph.phidot;
  xddot(0) = ddfx * v2 + dfx * ph.phiddot;
  xddot(1) = ddfy * v2 + dfy * ph.phiddot;
}

void EllipseParams::validate() const {
  require_finite("EllipseParams.ax", ax);
  require_finite("EllipseParams.ay", ay);
  require_finite("EllipseParams.a_theta", a_theta);
  require_finite("EllipseParams.centre.x", centre.x());
  require_finite("EllipseParams.centre.y", centre.y());
  require_finite("EllipseParams.theta0", theta0);
}

Ellipse::Ellipse(const EllipseParams& path, const PhaseParams& phase) : path_(path), phase_(phase) {
  path_.validate();
  phase_.validate();
}

void Ellipse::evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  evaluate_at(ph, {std::sin(ph.phi), std::cos(ph.phi)}, x, xdot, xddot);
}

void Ellipse::evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                               Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  evaluate_at(ph, follow_anchor(ph.phi, data.angle_a, data.sin_a, data.cos_a), x, xdot, xddot);
}

// Inlined into both callers: the tracked one runs every period of a loop.
EIGEN_ALWAYS_INLINE void Ellipse::evaluate_at(const PhaseValue& ph, SinCos phi, Vec x, Vec xdot,
                                              Vec xddot) const noexcept {
  const double c = phi.c;
  const double s = phi.s;
  const double v2 = ph.phidot * ph.phidot;

  // Eq 11.25: f = (ax c, ay s, a_theta c) + offsets, f' = (-ax s, ay c, -a_theta s),
  // f'' = -(ax c, ay s, a_theta c)
  x(0) = path_.ax * c + path_.centre.x();
  x(1) = path_.ay * s + path_.centre.y();
  x(2) = path_.a_theta * c + path_.theta0;
  xdot(0) = -path_.ax * s * ph.phidot;
  xdot(1) = path_.ay * c * ph.phidot;
  xdot(2) = -path_.a_theta * s * ph.phidot;
  // xddot = f'' phidot^2 + f' phiddot
  xddot(0) = -path_.ax * (c * v2 + s * ph.phiddot);
  xddot(1) = path_.ay * (-s * v2 + c * ph.phiddot);
  xddot(2) = -path_.a_theta * (c * v2 + s * ph.phiddot);
}

void CartesianCircleParams::validate() const {
  require_finite("CartesianCircleParams.centre.x", centre.x());
  require_finite("CartesianCircleParams.centre.y", centre.y());
  require_finite("CartesianCircleParams.centre.z", centre.z());
  require_finite("CartesianCircleParams.radius", radius);
  if (!(radius >= 0.0)) reject("CartesianCircleParams.radius", radius, "must be >= 0 m");
  require_finite("CartesianCircleParams.phase0", phase0);
  for (int i = 0; i < 3; ++i) require_finite("CartesianCircleParams.orientation", orientation(i));
  if (!(orientation.norm() <= 3.141592653589793 + 1e-12))
    reject("CartesianCircleParams.orientation (its norm)", orientation.norm(),
           "must be <= pi rad (a rotation vector's angle)");
}

CartesianCircle::CartesianCircle(const CartesianCircleParams& path, const PhaseParams& phase)
    : path_(path), phase_(phase) {
  path_.validate();
  phase_.validate();
  switch (path_.plane) {
    case CartesianCircleParams::Plane::xy: iu_ = 0, iv_ = 1; break;
    case CartesianCircleParams::Plane::yz: iu_ = 1, iv_ = 2; break;
    case CartesianCircleParams::Plane::xz: iu_ = 0, iv_ = 2; break;
  }
}

void CartesianCircle::evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  const double angle = ph.phi + path_.phase0;
  evaluate_at(ph, {std::sin(angle), std::cos(angle)}, x, xdot, xddot);
}

void CartesianCircle::evaluate_tracked(double t, TrajectoryData& data, Vec x, Vec xdot,
                                       Vec xddot) const noexcept {
  const PhaseValue ph = evaluate_phase(phase_, t);
  const double angle = ph.phi + path_.phase0;
  evaluate_at(ph, follow_anchor(angle, data.angle_a, data.sin_a, data.cos_a), x, xdot, xddot);
}

// Inlined into both callers: the tracked one runs every period of a loop.
EIGEN_ALWAYS_INLINE void CartesianCircle::evaluate_at(const PhaseValue& ph, SinCos angle, Vec x,
                                                      Vec xdot, Vec xddot) const noexcept {
  const double c = angle.c;
  const double s = angle.s;
  const double r = path_.radius;
  const double v2 = ph.phidot * ph.phidot;
  x.head<3>() = path_.centre;
  xdot.head<3>().setZero();
  xddot.head<3>().setZero();
  // f = r (c u + s v), f' = r (-s u + c v), f'' = -f; xddot = f'' phidot^2 + f' phiddot.
  x(iu_) += r * c;
  x(iv_) += r * s;
  xdot(iu_) = -r * s * ph.phidot;
  xdot(iv_) = r * c * ph.phidot;
  xddot(iu_) = -r * (c * v2 + s * ph.phiddot);
  xddot(iv_) = r * (-s * v2 + c * ph.phiddot);
  if (path_.with_orientation) {
    x.segment<3>(3) = path_.orientation;
    xdot.segment<3>(3).setZero();
    xddot.segment<3>(3).setZero();
  }
}

}  // namespace tmtj
