// Desired trajectories: phase laws (eq 11.26), the perturbed circle (eq 11.24), the ellipse
// (eq 11.25), their chain-rule derivatives and parameter validation.

#include "tmtj/sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "fused_multiply_add.hpp"

namespace {

using tmtj::Ellipse;
using tmtj::EllipseParams;
using tmtj::evaluate_phase;
using tmtj::PerturbedCircle;
using tmtj::PerturbedCircleParams;
using tmtj::PhaseParams;
using Kind = PhaseParams::Kind;
using Reading = PhaseParams::Reading;

PhaseParams make_phase(Kind kind, Reading reading) {
  PhaseParams p;
  p.kind = kind;
  p.reading = reading;
  return p;
}

/// Closed-form eq 11.26 rate w(t) = w_final - (w_final - w) exp(-t / tau).
double rising_rate(const PhaseParams& p, double t) {
  return p.w_final - (p.w_final - p.w) * std::exp(-t / p.tau);
}

TEST(Trajectory, Dim) {
  EXPECT_EQ(PerturbedCircle({}, {}).dim(), 2);
  EXPECT_EQ(Ellipse({}, {}).dim(), 3);
}

TEST(Trajectory, CircleAtTimeZeroByHand) {
  // Defaults, constant phase w = 1: phi = 0, R = sqrt 2, phi0 = pi/4, a = 0.1, k = 5.
  PerturbedCircle c({}, {});
  Eigen::VectorXd x(2), xd(2), xdd(2);
  c.evaluate(0.0, x, xd, xdd);
  // x = sqrt2 cos(pi/4) + 0.1 sin 0 = 1, y = sqrt2 sin(pi/4) = 1
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 1.0, 1e-15);
  // xdot = (-sqrt2 sin(pi/4) + a k cos 0) w = -1 + 0.5, ydot = (sqrt2 cos(pi/4) + 0.5) w = 1.5
  EXPECT_NEAR(xd(0), -0.5, 1e-15);
  EXPECT_NEAR(xd(1), 1.5, 1e-15);
  // xddot = f'' w^2 = (-sqrt2 cos(pi/4) - a k^2 sin 0, -sqrt2 sin(pi/4)) = (-1, -1)
  EXPECT_NEAR(xdd(0), -1.0, 1e-15);
  EXPECT_NEAR(xdd(1), -1.0, 1e-15);
}

TEST(Trajectory, EllipseAtTimeZeroByHand) {
  // Defaults, constant phase w = 1: phi = 0, ax = 1, ay = 0.1, a_theta = 0.12, theta0 = 5 pi/6.
  Ellipse e({}, {});
  Eigen::VectorXd x(3), xd(3), xdd(3);
  e.evaluate(0.0, x, xd, xdd);
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 0.0, 1e-15);
  EXPECT_NEAR(x(2), 0.12 + 5.0 * std::numbers::pi / 6.0, 1e-15);
  EXPECT_NEAR(xd(0), 0.0, 1e-15);   // -ax sin 0
  EXPECT_NEAR(xd(1), 0.1, 1e-15);   // ay cos 0
  EXPECT_NEAR(xd(2), 0.0, 1e-15);   // -a_theta sin 0
  EXPECT_NEAR(xdd(0), -1.0, 1e-15);  // -ax cos 0
  EXPECT_NEAR(xdd(1), 0.0, 1e-15);   // -ay sin 0
  EXPECT_NEAR(xdd(2), -0.12, 1e-15);  // -a_theta cos 0
}

TEST(Trajectory, EvaluateWritesIntoVectorSegments) {
  // Ref arguments bind to blocks of a larger vector: only the addressed entries change.
  PerturbedCircle c({}, {});
  Eigen::VectorXd buf = Eigen::VectorXd::Constant(8, 7.0);
  c.evaluate(0.0, buf.segment(1, 2), buf.segment(3, 2), buf.segment(5, 2));
  EXPECT_EQ(buf(0), 7.0);
  EXPECT_EQ(buf(7), 7.0);
  EXPECT_NEAR(buf(1), 1.0, 1e-15);
  EXPECT_NEAR(buf(3), -0.5, 1e-15);
  EXPECT_NEAR(buf(6), -1.0, 1e-15);
}

/// Eq 11.24 and its chain rule in long double (64-bit mantissa) at phase (phi, phidot,
/// phiddot): the reference for PerturbedCircle's one-sincos evaluation.
void circle_reference(const PerturbedCircleParams& p, const tmtj::PhaseValue& ph, long double x[2],
                      long double xd[2], long double xdd[2]) {
  const long double phi = ph.phi, k = p.harmonic, R = p.radius, a = p.ripple;
  const long double c = std::cos(phi + static_cast<long double>(p.phase0));
  const long double s = std::sin(phi + static_cast<long double>(p.phase0));
  const long double ck = std::cos(k * phi), sk = std::sin(k * phi);  // k phi exact: k has at most 5 significant bits
  const long double f[2] = {R * c + a * sk + p.centre.x(), R * s + a * sk + p.centre.y()};
  const long double df[2] = {-R * s + a * k * ck, R * c + a * k * ck};
  const long double ddf[2] = {-R * c - a * k * k * sk, -R * s - a * k * k * sk};
  const long double v = ph.phidot, acc = ph.phiddot;
  for (int i = 0; i < 2; ++i) {
    x[i] = f[i];
    xd[i] = df[i] * v;
    xdd[i] = ddf[i] * v * v + df[i] * acc;
  }
}

// PerturbedCircle forms sin(phi + phi0) by rotating phi's sine and cosine through phi0, and
// sin(k phi) for an integer |k| <= 16 as a power of cos phi + i sin phi: against eq 11.24 in
// long double, x, xdot and xddot are within (4 + |k|) ulp of their scale for integer and
// non-integer k (libm's sin(k phi) there), positive and negative, over a phase up to 300 rad.
TEST(Trajectory, CircleOneSincosMatchesLongDoubleReference) {
  double worst = 0.0;
  for (double k : {5.0, 0.0, 1.0, -1.0, 2.0, -5.0, 7.0, 16.0, -16.0, 17.0, 2.5, -3.5}) {
    PerturbedCircleParams p;
    p.harmonic = k;
    p.phase0 = -0.3;
    p.centre = Eigen::Vector2d(0.2, -0.4);
    PhaseParams ph = make_phase(Kind::rising, Reading::integrated);
    ph.w = 3.0;
    ph.w_final = 15.0;
    const PerturbedCircle circle(p, ph);
    Eigen::VectorXd x(2), xd(2), xdd(2);
    for (double t = 0.0; t <= 20.0; t += 0.0137) {
      circle.evaluate(t, x, xd, xdd);
      const tmtj::PhaseValue v = evaluate_phase(ph, t);
      long double rx[2], rxd[2], rxdd[2];
      circle_reference(p, v, rx, rxd, rxdd);
      // Each entry's scale: the size of the terms it sums (R + |a| |k|^j, times the rates).
      const double ak = std::abs(p.ripple) * std::max(1.0, std::abs(k));
      const double scale_x = p.radius + std::abs(p.ripple) + 1.0;
      const double scale_xd = (p.radius + ak) * std::abs(v.phidot);
      const double scale_xdd = (p.radius + ak * std::max(1.0, std::abs(k))) * v.phidot * v.phidot +
                               (p.radius + ak) * std::abs(v.phiddot);
      // The power multiplies the angle error of cos phi + i sin phi (half an ulp) by |k|;
      // libm's path rounds k phi itself (half an ulp of |k phi|).
      const bool power = k == std::trunc(k) && std::abs(k) <= PerturbedCircle::kMaxPowerHarmonic;
      const double tol = 2.2e-16 * (4.0 + std::abs(k) + (power ? 0.0 : std::abs(k * v.phi)));
      for (int i = 0; i < 2; ++i) {
        const double ex = std::abs(static_cast<double>(x(i) - rx[i])) / scale_x;
        const double exd = std::abs(static_cast<double>(xd(i) - rxd[i])) / scale_xd;
        const double exdd = std::abs(static_cast<double>(xdd(i) - rxdd[i])) / scale_xdd;
        if (power) worst = std::max({worst, ex, exd, exdd});
        ASSERT_LE(ex, tol) << "k = " << k << " t = " << t << " x(" << i << ")";
        ASSERT_LE(exd, tol) << "k = " << k << " t = " << t << " xdot(" << i << ")";
        ASSERT_LE(exdd, tol) << "k = " << k << " t = " << t << " xddot(" << i << ")";
      }
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_relative_error_power", text);
}

TEST(Phase, ConstantIsLinearAndIgnoresReading) {
  PhaseParams p;
  p.w = 0.7;
  for (Reading reading : {Reading::integrated, Reading::product}) {
    p.reading = reading;
    for (double t : {0.0, 1.3, 20.0}) {
      const auto v = evaluate_phase(p, t);
      EXPECT_DOUBLE_EQ(v.phi, 0.7 * t);
      EXPECT_DOUBLE_EQ(v.phidot, 0.7);
      EXPECT_EQ(v.phiddot, 0.0);
    }
  }
}

TEST(Phase, ChaptersEq1126Integrated) {
  // w = 3 - 2 exp(-t) integrates to phi = 3 t + 2 exp(-t) - 2.
  const PhaseParams p = make_phase(Kind::rising, Reading::integrated);
  for (double t : {0.0, 0.5, 2.0, 10.0, 20.0}) {
    const auto v = evaluate_phase(p, t);
    EXPECT_NEAR(v.phi, 3.0 * t + 2.0 * std::exp(-t) - 2.0, 1e-13) << "t = " << t;
    EXPECT_NEAR(v.phidot, 3.0 - 2.0 * std::exp(-t), 1e-14) << "t = " << t;
    EXPECT_NEAR(v.phiddot, 2.0 * std::exp(-t), 1e-14) << "t = " << t;
  }
  const auto v0 = evaluate_phase(p, 0.0);
  EXPECT_EQ(v0.phi, 0.0);
  EXPECT_DOUBLE_EQ(v0.phidot, 1.0);
}

TEST(Phase, ChaptersEq1126Product) {
  // phi = (3 - 2 e^-t) t: phidot = 3 - 2 e^-t + 2 e^-t t, phiddot = 4 e^-t - 2 e^-t t.
  const PhaseParams p = make_phase(Kind::rising, Reading::product);
  for (double t : {0.0, 0.5, 2.0, 10.0, 20.0}) {
    const double e = std::exp(-t);
    const auto v = evaluate_phase(p, t);
    EXPECT_NEAR(v.phi, (3.0 - 2.0 * e) * t, 1e-13) << "t = " << t;
    EXPECT_NEAR(v.phidot, 3.0 - 2.0 * e + 2.0 * e * t, 1e-14) << "t = " << t;
    EXPECT_NEAR(v.phiddot, 4.0 * e - 2.0 * e * t, 1e-14) << "t = " << t;
  }
}

TEST(Phase, IntegratedMatchesClosedFormRateAndSimpsonIntegral) {
  PhaseParams defaults = make_phase(Kind::rising, Reading::integrated);
  PhaseParams other = defaults;
  other.w = -0.5;
  other.w_final = 2.0;
  other.tau = 3.0;
  for (const PhaseParams& p : {defaults, other}) {
    EXPECT_EQ(evaluate_phase(p, 0.0).phi, 0.0);
    for (double t = 0.0; t <= 20.0; t += 0.5)
      EXPECT_NEAR(evaluate_phase(p, t).phidot, rising_rate(p, t), 1e-14) << "t = " << t;

    // Composite Simpson of w(t) over [0, 20] with n = 20000 panels (error ~ h^4, h = 1e-3).
    const int n = 20000;
    const double T = 20.0;
    const double h = T / n;
    double sum = rising_rate(p, 0.0) + rising_rate(p, T);
    for (int i = 1; i < n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * rising_rate(p, i * h);
    EXPECT_NEAR(evaluate_phase(p, T).phi, sum * h / 3.0, 1e-9);
  }
}

TEST(Phase, ProductAndIntegratedReadingsDiffer) {
  // At t = 2: integrated 6 + 2 e^-2 - 2 = 4.2707, product (3 - 2 e^-2) 2 = 5.4587.
  const auto integ = evaluate_phase(make_phase(Kind::rising, Reading::integrated), 2.0);
  const auto prod = evaluate_phase(make_phase(Kind::rising, Reading::product), 2.0);
  EXPECT_NEAR(integ.phi, 4.2706705664732254, 1e-12);
  EXPECT_NEAR(prod.phi, 5.4586588670535492, 1e-12);
  EXPECT_GT(std::abs(prod.phi - integ.phi), 1.0);
  EXPECT_GT(std::abs(prod.phidot - integ.phidot), 0.1);
}

TEST(Phase, DerivativesMatchFiniteDifferences) {
  const double h = 1e-5;
  for (Reading reading : {Reading::integrated, Reading::product}) {
    PhaseParams p = make_phase(Kind::rising, reading);
    p.w = 0.4;
    p.w_final = -1.2;
    p.tau = 0.8;
    for (double t = 0.0; t <= 20.0; t += 0.25) {
      const auto lo = evaluate_phase(p, t - h);
      const auto hi = evaluate_phase(p, t + h);
      const auto v = evaluate_phase(p, t);
      EXPECT_NEAR(v.phidot, (hi.phi - lo.phi) / (2.0 * h), 1e-7) << "t = " << t;
      EXPECT_NEAR(v.phiddot, (hi.phidot - lo.phidot) / (2.0 * h), 1e-7) << "t = " << t;
    }
  }
}

/// A named trajectory factory for the finite-difference sweep.
struct Case {
  std::string name;
  std::function<std::unique_ptr<tmtj::Trajectory>(const PhaseParams&)> make;
};

std::vector<Case> path_cases() {
  PerturbedCircleParams shifted;
  shifted.radius = 0.8;
  shifted.phase0 = -0.3;
  shifted.ripple = 0.05;
  shifted.harmonic = -2.5;
  shifted.centre = Eigen::Vector2d(0.2, -0.4);
  EllipseParams ellipse;
  ellipse.ax = 0.7;
  ellipse.ay = 0.3;
  ellipse.centre = Eigen::Vector2d(1.5, 0.5);
  return {
      {"circle(defaults)", [](const PhaseParams& ph) {
         return std::make_unique<PerturbedCircle>(PerturbedCircleParams{}, ph);
       }},
      {"circle(shifted)", [shifted](const PhaseParams& ph) {
         return std::make_unique<PerturbedCircle>(shifted, ph);
       }},
      {"ellipse(defaults)", [](const PhaseParams& ph) {
         return std::make_unique<Ellipse>(EllipseParams{}, ph);
       }},
      {"ellipse(shifted)", [ellipse](const PhaseParams& ph) {
         return std::make_unique<Ellipse>(ellipse, ph);
       }},
  };
}

TEST(Trajectory, ChainRuleMatchesFiniteDifferences) {
  const double h = 1e-5;
  for (const Case& c : path_cases()) {
    for (Kind kind : {Kind::constant, Kind::rising}) {
      for (Reading reading : {Reading::integrated, Reading::product}) {
        const auto traj = c.make(make_phase(kind, reading));
        const Eigen::Index m = traj->dim();
        Eigen::VectorXd x(m), xd(m), xdd(m);
        Eigen::VectorXd xl(m), xdl(m), xddl(m), xh(m), xdh(m), xddh(m);
        for (double t = 0.0; t <= 20.0; t += 0.125) {
          traj->evaluate(t, x, xd, xdd);
          traj->evaluate(t - h, xl, xdl, xddl);
          traj->evaluate(t + h, xh, xdh, xddh);
          const Eigen::VectorXd fd1 = (xh - xl) / (2.0 * h);
          const Eigen::VectorXd fd2 = (xdh - xdl) / (2.0 * h);
          for (Eigen::Index i = 0; i < m; ++i) {
            const std::string where = c.name + " kind " + std::to_string(static_cast<int>(kind)) +
                                      " reading " + std::to_string(static_cast<int>(reading)) +
                                      " t = " + std::to_string(t) + " axis " + std::to_string(i);
            ASSERT_NEAR(xd(i), fd1(i), 1e-6) << where;
            ASSERT_NEAR(xdd(i), fd2(i), 1e-5) << where;
          }
        }
      }
    }
  }
}

/// evaluate_tracked() along a loop's times: within rounding of evaluate(), with its anchor
/// lagging the path angle (the series served the call), moving when the angle has left 1/16
/// rad of it, and the same bits for the same history.
TEST(Trajectory, TrackedEvaluationFollowsItsAnchorWithinRounding) {
  std::vector<Case> cases = path_cases();
  for (bool with_orientation : {true, false}) {
    tmtj::CartesianCircleParams cc;
    cc.centre = Eigen::Vector3d(0.4, -0.1, 0.6);
    cc.radius = 0.15;
    cc.phase0 = 0.9;
    cc.orientation = Eigen::Vector3d(0.1, -0.2, 0.3);
    cc.with_orientation = with_orientation;
    cases.push_back({with_orientation ? "cartesian circle(pose)" : "cartesian circle(position)",
                     [cc](const PhaseParams& ph) {
                       return std::make_unique<tmtj::CartesianCircle>(cc, ph);
                     }});
  }
  const double dt = 0.01;  // the chapter's sample period
  const int samples = 2001;
  for (const Case& c : cases) {
    // The angle the anchor follows: phi, or phi + phi0 for the Cartesian circle.
    const double offset = c.name.rfind("cartesian", 0) == 0 ? 0.9 : 0.0;
    for (Kind kind : {Kind::constant, Kind::rising}) {
      for (Reading reading : {Reading::integrated, Reading::product}) {
        const PhaseParams phase = make_phase(kind, reading);
        const auto traj = c.make(phase);
        const Eigen::Index m = traj->dim();
        Eigen::VectorXd x(m), xd(m), xdd(m), xt(m), xdt(m), xddt(m), x2(m), xd2(m), xdd2(m);
        tmtj::TrajectoryData data, twin;
        int lagging = 0, moves = 0;
        double worst = 0.0;
        for (int k = 0; k < samples; ++k) {
          const double t = k * dt;
          const double before = data.angle_a;
          traj->evaluate(t, x, xd, xdd);
          traj->evaluate_tracked(t, data, xt, xdt, xddt);
          traj->evaluate_tracked(t, twin, x2, xd2, xdd2);
          const std::string where = c.name + " kind " + std::to_string(static_cast<int>(kind)) +
                                    " reading " + std::to_string(static_cast<int>(reading)) +
                                    " k = " + std::to_string(k);
          auto rel = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
            return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
          };
          const double angle = evaluate_phase(phase, t).phi + offset;
          if (k == 0) {
            // A fresh data: the anchor at the angle with libm's sine and cosine, so the
            // outputs are evaluate()'s, bit for bit where the build does not fuse
            // multiply-adds (the two callers inline the same arithmetic, and may fuse it
            // differently).
            ASSERT_EQ(data.angle_a, angle) << where;
            ASSERT_EQ(data.sin_a, std::sin(angle)) << where;
            ASSERT_EQ(data.cos_a, std::cos(angle)) << where;
            const double tol = tmtj::test::fused_or(1e-15);
            ASSERT_LE(rel(xt, x), tol) << where;
            ASSERT_LE(rel(xdt, xd), tol) << where;
            ASSERT_LE(rel(xddt, xdd), tol) << where;
          }
          ASSERT_EQ(x2, xt) << where;  // same history, same bits
          ASSERT_EQ(xd2, xdt) << where;
          ASSERT_EQ(xdd2, xddt) << where;
          ASSERT_LE(std::abs(angle - data.angle_a), tmtj::kMaxAngleIncrement) << where;
          if (data.angle_a != before) ++moves;
          if (data.angle_a != angle) ++lagging;
          worst = std::max({worst, rel(xt, x), rel(xdt, xd), rel(xddt, xdd)});
        }
        const std::string where = c.name + " kind " + std::to_string(static_cast<int>(kind)) +
                                  " reading " + std::to_string(static_cast<int>(reading));
        EXPECT_LE(worst, 1e-14) << where;
        // phidot runs 1 to 3 rad/s: an anchor serves 2 to 6 periods of 0.01 s.
        EXPECT_GE(lagging, samples / 2) << where;
        EXPECT_GE(moves, samples / 8) << where;
        EXPECT_LE(moves, samples / 2) << where;
      }
    }
  }
}

/// A trajectory without an angle of its own takes the default: evaluate(), data untouched.
TEST(Trajectory, TrackedEvaluationDefaultsToEvaluate) {
  struct Line final : tmtj::Trajectory {
    Eigen::Index dim() const noexcept override { return 2; }
    void evaluate(double t, Vec x, Vec xdot, Vec xddot) const noexcept override {
      x << 0.5 * t, 1.0 - t;
      xdot << 0.5, -1.0;
      xddot.setZero();
    }
  };
  const Line line;
  tmtj::TrajectoryData data;
  Eigen::VectorXd x(2), xd(2), xdd(2);
  line.evaluate_tracked(0.75, data, x, xd, xdd);
  EXPECT_EQ(x, Eigen::Vector2d(0.375, 0.25));
  EXPECT_EQ(xd, Eigen::Vector2d(0.5, -1.0));
  EXPECT_EQ(xdd, Eigen::Vector2d::Zero());
  EXPECT_TRUE(std::isnan(data.angle_a));
}

/// Expects `f` to throw std::invalid_argument whose message contains `text`.
void expect_invalid(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no throw, expected: " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Trajectory, InvalidPhaseParamsThrowNamingTheField) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  PhaseParams p;
  p.tau = 0.0;
  // The full message: field, value and allowed range.
  try {
    p.validate();
    ADD_FAILURE() << "tau = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PhaseParams.tau = 0: must be > 0 and finite");
  }
  p.tau = -1.0;
  expect_invalid([&] { p.validate(); }, "PhaseParams.tau = -1");
  p.tau = nan;
  expect_invalid([&] { p.validate(); }, "PhaseParams.tau");
  p.tau = inf;
  expect_invalid([&] { p.validate(); }, "PhaseParams.tau = inf");

  p = PhaseParams{};
  p.w = inf;
  expect_invalid([&] { p.validate(); }, "PhaseParams.w = inf: must be finite");
  p = PhaseParams{};
  p.w_final = nan;
  expect_invalid([&] { p.validate(); }, "PhaseParams.w_final");
  p = PhaseParams{};
  p.kind = static_cast<Kind>(7);
  expect_invalid([&] { p.validate(); }, "PhaseParams.kind");

  // Negative rates are valid.
  p = PhaseParams{};
  p.w = -2.0;
  p.w_final = -5.0;
  EXPECT_NO_THROW(p.validate());

  // Constructors validate the phase too.
  PhaseParams bad;
  bad.tau = 0.0;
  expect_invalid([&] { PerturbedCircle c({}, bad); }, "PhaseParams.tau");
  expect_invalid([&] { Ellipse e({}, bad); }, "PhaseParams.tau");
}

TEST(Trajectory, InvalidPathParamsThrowNamingTheField) {
  const double nan = std::nan("");
  PerturbedCircleParams c;
  c.radius = 0.0;
  expect_invalid([&] { c.validate(); }, "PerturbedCircleParams.radius = 0: must be > 0");
  c.radius = -1.0;
  expect_invalid([&] { PerturbedCircle pc(c, {}); }, "PerturbedCircleParams.radius = -1");
  c = PerturbedCircleParams{};
  c.harmonic = nan;
  expect_invalid([&] { PerturbedCircle pc(c, {}); }, "PerturbedCircleParams.harmonic");
  c = PerturbedCircleParams{};
  c.centre.y() = std::numeric_limits<double>::infinity();
  expect_invalid([&] { c.validate(); }, "PerturbedCircleParams.centre.y");
  c = PerturbedCircleParams{};
  c.ripple = nan;
  expect_invalid([&] { c.validate(); }, "PerturbedCircleParams.ripple");
  c = PerturbedCircleParams{};
  c.phase0 = nan;
  expect_invalid([&] { c.validate(); }, "PerturbedCircleParams.phase0");
  // Any real harmonic is allowed.
  c = PerturbedCircleParams{};
  c.harmonic = -3.5;
  EXPECT_NO_THROW(c.validate());

  EllipseParams e;
  e.ax = std::numeric_limits<double>::infinity();
  expect_invalid([&] { Ellipse el(e, {}); }, "EllipseParams.ax = inf: must be finite");
  e = EllipseParams{};
  e.ay = nan;
  expect_invalid([&] { e.validate(); }, "EllipseParams.ay");
  e = EllipseParams{};
  e.a_theta = nan;
  expect_invalid([&] { e.validate(); }, "EllipseParams.a_theta");
  e = EllipseParams{};
  e.centre.x() = nan;
  expect_invalid([&] { e.validate(); }, "EllipseParams.centre.x");
  e = EllipseParams{};
  e.theta0 = nan;
  expect_invalid([&] { e.validate(); }, "EllipseParams.theta0");
  EXPECT_NO_THROW(EllipseParams{}.validate());
  EXPECT_NO_THROW(PerturbedCircleParams{}.validate());
}

}  // namespace
