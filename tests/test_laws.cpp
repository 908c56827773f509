/// \file test_laws.cpp
/// The four control laws (TJ, MTJ, TMTJ, MB) and the run-time Controller handle.
///
/// Every expected number is computed independently of the headers: by hand (arithmetic in
/// the comments, digits from a 30-digit calculation), by a scalar re-implementation of the
/// law written here from docs/interpretations.md (with its own direct-form-I Butterworth),
/// or by the explicit-inverse form of the model-based equations. The real-time contract of
/// status.hpp -- a bad sample gives the safe output and leaves the state as it was -- is
/// checked by running a twin law that never sees the bad sample.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tmtj/control/butterworth.hpp"
#include "tmtj/control/controller.hpp"
#include "tmtj/control/mb.hpp"
#include "tmtj/control/mtj.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/control/task_gains.hpp"
#include "tmtj/control/tj.hpp"
#include "tmtj/control/tmtj.hpp"
#include "fused_multiply_add.hpp"
#include "near.hpp"

namespace tmtj {

// gtest prints a Status by name (internal linkage: other test files may do the same).
[[maybe_unused]] static void PrintTo(Status s, std::ostream* os) { *os << to_string(s); }

namespace {

using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = std::numbers::sqrt2;

// =============================================================================================
// The hand-computed case used throughout
//
//   J = [1 2; 3 4],  J^T = [1 3; 2 4],  det J = -2,  J^-1 = [-2 1; 1.5 -0.5]
//   Kp = diag(30, 30), Kd = diag(60, 60)
//   step 1: e = (0.1, -0.2),  edot = (0.3, 0.05)
//           Kp e = (3, -6), Kd edot = (18, 3), u1 = Kp e + Kd edot = (21, -3)
//   step 2: e = (0.05, 0.1),  edot = (-0.1, 0.2)
//           Kp e = (1.5, 3), Kd edot = (-6, 12), u2 = (-4.5, 15)

Matrix2d hand_J() { return (Matrix2d() << 1.0, 2.0, 3.0, 4.0).finished(); }
const Vector2d kE1(0.1, -0.2), kEdot1(0.3, 0.05);
const Vector2d kE2(0.05, 0.1), kEdot2(-0.1, 0.2);

// =============================================================================================
// Helpers

using test::near;  // near.hpp

/// Same sizes and bit-for-bit equal entries (a NaN never equals anything).
template <class A, class B>
testing::AssertionResult same(const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b) {
  return near(a, b, 0.0);
}

template <class Out>
testing::AssertionResult is_safe_output(const Out& out) {
  if (!out.Q.isZero(0.0) || !out.F.isZero(0.0) || !out.Kt.isZero(0.0)) {
    std::ostringstream os;
    os << "Q = " << out.Q.transpose() << ", F = " << out.F.transpose()
       << ", Kt = " << out.Kt.transpose();
    return testing::AssertionFailure() << "not the safe output: " << os.str();
  }
  return testing::AssertionSuccess();
}

template <class Out>
testing::AssertionResult same_output(const Out& a, const Out& b) {
  if (auto r = same(a.Q, b.Q); !r) return r << " (Q)";
  if (auto r = same(a.F, b.F); !r) return r << " (F)";
  if (auto r = same(a.Kt, b.Kt); !r) return r << " (Kt)";
  return testing::AssertionSuccess();
}

/// The chapter's gains Kp = diag(30), Kd = diag(60) (and MTJ's emax = 1, edotmax = 10) for
/// any law, fixed or dynamic.
template <class Law>
typename Law::Params chapter_params(Eigen::Index m) {
  using TM = typename Law::Shapes::TaskMatrix;
  typename Law::Params p{};
  p.kp = 30.0 * TM::Identity(m, m);
  p.kd = 60.0 * TM::Identity(m, m);
  if constexpr (requires { p.e_max; }) {
    using TV = typename Law::Shapes::TaskVector;
    p.e_max = TV::Ones(m);
    p.edot_max = 10.0 * TV::Ones(m);
  }
  return p;
}

template <typename P>
P unfiltered(P p) {
  p.filter = false;
  return p;
}

/// A task input from its three parts.
template <class Law, class E, class Ed, class Jac>
typename Law::Input input_of(const Law&, const E& e, const Ed& edot, const Jac& J) {
  typename Law::Input in;
  in.e = e;
  in.edot = edot;
  in.J = J;
  return in;
}

/// A deterministic, smoothly varying, well-conditioned input for step k (any law, any size).
template <class In>
void fill_sample(In& in, int k) {
  const Eigen::Index m = in.e.size(), n = in.J.cols();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double di = static_cast<double>(i);
    in.e(i) = 0.3 * std::sin(0.7 * k + 1.3 * di) + 0.05;
    in.edot(i) = 0.5 * std::cos(0.4 * k + 0.9 * di);
    for (Eigen::Index j = 0; j < n; ++j)
      in.J(i, j) = (i == j ? 2.0 : 0.0) + 0.3 * std::sin(0.3 * k + di + 2.0 * static_cast<double>(j));
  }
  if constexpr (requires { in.H; }) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j <= i; ++j) {
        const double v = (i == j ? 3.0 : 0.0) + 0.4 * std::cos(0.2 * k + static_cast<double>(i + 3 * j));
        in.H(i, j) = v;
        in.H(j, i) = v;
      }
      in.C(i) = std::sin(0.5 * k + static_cast<double>(i));
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      in.jdot_qdot(i) = 0.2 * std::cos(0.3 * k + static_cast<double>(i));
      in.xddot_des(i) = 0.7 * std::sin(0.25 * k + static_cast<double>(2 * i));
    }
  }
}

/// Runs `fn` and returns the message of the std::invalid_argument it must throw.
template <class Fn>
std::string invalid_argument_message(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& ex) {
    return ex.what();
  } catch (...) {
    return "<threw something other than std::invalid_argument>";
  }
  return "<did not throw>";
}

#define EXPECT_THROWS_NAMING(expr, name)                                             \
  do {                                                                               \
    const std::string msg_ = invalid_argument_message([&] { (void)(expr); });        \
    EXPECT_NE(msg_.find(std::string("'") + (name) + "'"), std::string::npos)         \
        << #expr << " should name '" << (name) << "'; got: " << msg_;                \
  } while (0)

/// Compares what a law remembers between steps.
template <class Law>
testing::AssertionResult same_state(const Law& a, const Law& b) {
  if constexpr (requires { a.stored_command(); }) {
    if (auto r = same(a.stored_command(), b.stored_command()); !r) return r << " (stored F)";
  }
  if constexpr (requires { a.filter(); }) {
    if (auto r = same(a.filter().state().z1, b.filter().state().z1); !r) return r << " (z1)";
    if (auto r = same(a.filter().state().z2, b.filter().state().z2); !r) return r << " (z2)";
  }
  return testing::AssertionSuccess();
}

/// Warms `law` up, feeds it one bad sample (sample `warmup` changed by `spoil`), expects
/// `expected` and the safe output, then checks that it goes on exactly like a twin that
/// never saw the bad sample.
template <class Law, class Spoil>
void expect_bad_sample_is_harmless(const Law& proto, Spoil spoil, Status expected,
                                   const std::string& what, int warmup = 6) {
  SCOPED_TRACE(what);
  Law law = proto, twin = proto;
  auto in = law.make_input();
  auto out = law.make_output(), out_twin = twin.make_output();
  for (int k = 0; k < warmup; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
    ASSERT_EQ(twin.update(in, out_twin), Status::Ok);
  }
  auto bad = in;
  fill_sample(bad, warmup);
  spoil(bad);
  EXPECT_EQ(law.update(bad, out), expected) << to_string(expected);
  EXPECT_TRUE(is_safe_output(out));
  EXPECT_TRUE(same_state(law, twin));
  for (int k = warmup; k < warmup + 12; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok) << "k " << k;
    ASSERT_EQ(twin.update(in, out_twin), Status::Ok) << "k " << k;
    EXPECT_TRUE(same_output(out, out_twin)) << "k " << k;
  }
}

/// Every (field, index) of an input that can be poisoned with a non-finite value.
template <class In>
std::vector<std::pair<std::string, std::function<void(In&, double)>>> poison_sites(const In& proto) {
  std::vector<std::pair<std::string, std::function<void(In&, double)>>> sites;
  const Eigen::Index m = proto.e.size(), n = proto.J.cols();
  for (Eigen::Index i = 0; i < m; ++i) {
    sites.emplace_back("e(" + std::to_string(i) + ")", [i](In& x, double v) { x.e(i) = v; });
    sites.emplace_back("edot(" + std::to_string(i) + ")", [i](In& x, double v) { x.edot(i) = v; });
    for (Eigen::Index j = 0; j < n; ++j)
      sites.emplace_back("J(" + std::to_string(i) + "," + std::to_string(j) + ")",
                         [i, j](In& x, double v) { x.J(i, j) = v; });
  }
  if constexpr (requires { proto.H; }) {
    for (Eigen::Index i = 0; i < n; ++i) {
      sites.emplace_back("C(" + std::to_string(i) + ")", [i](In& x, double v) { x.C(i) = v; });
      for (Eigen::Index j = 0; j < n; ++j)
        sites.emplace_back("H(" + std::to_string(i) + "," + std::to_string(j) + ")",
                           [i, j](In& x, double v) { x.H(i, j) = v; });
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      sites.emplace_back("jdot_qdot(" + std::to_string(i) + ")",
                         [i](In& x, double v) { x.jdot_qdot(i) = v; });
      sites.emplace_back("xddot_des(" + std::to_string(i) + ")",
                         [i](In& x, double v) { x.xddot_des(i) = v; });
    }
  }
  return sites;
}

template <class Law>
void expect_non_finite_inputs_are_harmless(const Law& proto) {
  const auto in = proto.make_input();
  for (const auto& [where, poison] : poison_sites(in)) {
    for (double v : {kNaN, kInf, -kInf}) {
      expect_bad_sample_is_harmless(
          proto, [&, spoil_at = poison](auto& x) { spoil_at(x, v); }, Status::NonFiniteInput,
          where + " = " + std::to_string(v));
    }
  }
}

// ---- Independent scalar reference implementations, written from docs/interpretations.md ----

/// Direct form I 2nd-order Butterworth with textbook coefficients, one scalar channel.
struct ReferenceButterworth {
  double b0, b1, b2, a1, a2;
  double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
  ReferenceButterworth(double fc, double dt) {
    const double k = std::tan(std::numbers::pi * fc * dt);
    const double a0 = 1.0 + kSqrt2 * k + k * k;
    b0 = k * k / a0;
    b1 = 2.0 * b0;
    b2 = b0;
    a1 = 2.0 * (k * k - 1.0) / a0;
    a2 = (1.0 - kSqrt2 * k + k * k) / a0;
  }
  double step(double x) {
    const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    return y;
  }
};

/// TMTJ with diagonal gains, per axis: k = exp(-|u / (r F_prev)|^s) (0 if F_prev = 0),
/// Kt = clip(filter(k), 0, 1), F = u + Kt F_prev.
struct ReferenceTmtj {
  std::vector<double> kp, kd, f_prev;
  double r, s;
  bool filter;
  std::vector<ReferenceButterworth> filters;
  ReferenceTmtj(std::vector<double> kp_, std::vector<double> kd_, double r_, double s_,
                bool filter_, double fc, double dt)
      : kp(std::move(kp_)), kd(std::move(kd_)), f_prev(kp.size(), 0.0), r(r_), s(s_),
        filter(filter_), filters(kp.size(), ReferenceButterworth(fc, dt)) {}
  /// Returns (Kt, F) for one step.
  std::pair<std::vector<double>, std::vector<double>> step(const std::vector<double>& e,
                                                           const std::vector<double>& edot) {
    std::vector<double> kt(kp.size()), f(kp.size());
    for (std::size_t i = 0; i < kp.size(); ++i) {
      const double u = kp[i] * e[i] + kd[i] * edot[i];
      double k = f_prev[i] == 0.0 ? 0.0 : std::exp(-std::pow(std::abs(u / (r * f_prev[i])), s));
      if (filter) k = std::clamp(filters[i].step(k), 0.0, 1.0);
      kt[i] = k;
      f[i] = u + k * f_prev[i];
    }
    f_prev = f;
    return {kt, f};
  }
};

// =============================================================================================
// TJ

TEST(TjLaw, HandValuesFixedSize) {
  // F = u1 = (21, -3);  Q = J^T F = (1*21 + 3*(-3), 2*21 + 4*(-3)) = (12, 30).
  TjLaw<2, 2> law(chapter_params<TjLaw<2, 2>>(2));
  TjLaw<2, 2>::Input in{kE1, kEdot1, hand_J()};
  TjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(in, out), Status::Ok);
  EXPECT_TRUE(near(out.F, Vector2d(21.0, -3.0), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(12.0, 30.0), 1e-14));
  EXPECT_TRUE(out.Kt.isZero(0.0));
  // Stateless: the same input again gives the same output; reset changes nothing.
  TjLaw<2, 2>::Output again;
  law.reset();
  ASSERT_EQ(law.update(in, again), Status::Ok);
  EXPECT_TRUE(same_output(out, again));
  EXPECT_EQ(law.joints(), 2);
  EXPECT_EQ(law.task_dim(), 2);
}

TEST(TjLaw, HandValuesDynamicEqualFixed) {
  TjLaw<> law(chapter_params<TjLaw<>>(2), 2);
  auto in = law.make_input();
  auto out = law.make_output();
  in.e = kE1;
  in.edot = kEdot1;
  in.J = hand_J();
  ASSERT_EQ(law.update(in, out), Status::Ok);
  EXPECT_TRUE(near(out.F, Vector2d(21.0, -3.0), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(12.0, 30.0), 1e-14));
  EXPECT_TRUE(out.Kt.isZero(0.0));

  TjLaw<2, 2> fixed(chapter_params<TjLaw<2, 2>>(2));
  TjLaw<2, 2>::Input fin{kE1, kEdot1, hand_J()};
  TjLaw<2, 2>::Output fout;
  ASSERT_EQ(fixed.update(fin, fout), Status::Ok);
  EXPECT_TRUE(same(out.Q, fout.Q));
  EXPECT_TRUE(same(out.F, fout.F));
}

TEST(TjLaw, NonDiagonalGainsByHand) {
  // Kp = [30 5; 5 30], Kd = [60 -10; -10 60] (both SPD), e = (0.1, -0.2), edot = (0.3, 0.05):
  //   Kp e    = (3 - 1, 0.5 - 6)     = (2, -5.5)
  //   Kd edot = (18 - 0.5, -3 + 3)   = (17.5, 0)
  //   F = (19.5, -5.5),  Q = J^T F = (19.5 - 16.5, 39 - 22) = (3, 17)
  TjLaw<2, 2>::Params p;
  p.kp << 30.0, 5.0, 5.0, 30.0;
  p.kd << 60.0, -10.0, -10.0, 60.0;
  TjLaw<2, 2> law(p);
  TjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.F, Vector2d(19.5, -5.5), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(3.0, 17.0), 1e-14));
  // A dynamic law with the same gains agrees.
  TjLaw<>::Params pd{p.kp, p.kd};
  TjLaw<> dyn(pd, 2);
  auto dout = dyn.make_output();
  ASSERT_EQ(dyn.update(input_of(dyn, kE1, kEdot1, hand_J()), dout), Status::Ok);
  EXPECT_TRUE(near(dout.Q, Vector2d(3.0, 17.0), 1e-14));
}

TEST(TjLaw, RedundantArmNonSquareJacobian) {
  // M = 2 task axes, N = 3 joints: J = [1 2 3; 4 5 6], F = (21, -3),
  // Q = J^T F = (21 - 12, 42 - 15, 63 - 18) = (9, 27, 45).
  Eigen::Matrix<double, 2, 3> J;
  J << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  TjLaw<3, 2>::Params p{30.0 * Matrix2d::Identity(), 60.0 * Matrix2d::Identity()};
  TjLaw<3, 2> law(p);
  TjLaw<3, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, J), out), Status::Ok);
  EXPECT_TRUE(near(out.Q, Vector3d(9.0, 27.0, 45.0), 1e-14));
  EXPECT_TRUE(near(out.F, Vector2d(21.0, -3.0), 1e-14));

  TjLaw<> dyn(chapter_params<TjLaw<>>(2), 3);
  EXPECT_EQ(dyn.joints(), 3);
  EXPECT_EQ(dyn.task_dim(), 2);
  auto in = dyn.make_input();
  EXPECT_EQ(in.J.rows(), 2);
  EXPECT_EQ(in.J.cols(), 3);
  auto dout = dyn.make_output();
  EXPECT_EQ(dout.Q.size(), 3);
  in.e = kE1;
  in.edot = kEdot1;
  in.J = J;
  ASSERT_EQ(dyn.update(in, dout), Status::Ok);
  EXPECT_TRUE(same(dout.Q, out.Q));
}

// =============================================================================================
// MTJ

TEST(MtjLaw, HandValuesTwoSteps) {
  // emax = (1, 1), edotmax = (10, 10).
  // Step 1: Kt = (exp(-(0.1 + 0.03)), exp(-(0.2 + 0.005))) = (exp(-0.13), exp(-0.205))
  //            = (0.878095430920561324, 0.814647316411414545)
  //         F_prev = 0, so F = u1 = (21, -3), Q = (12, 30).
  // Step 2: Kt = (exp(-(0.05 + 0.01)), exp(-(0.1 + 0.02))) = (exp(-0.06), exp(-0.12))
  //            = (0.941764533584248710, 0.886920436717157516)
  //         F = u2 + Kt F_prev = (-4.5 + 21 * 0.941764533584, 15 - 3 * 0.886920436717)
  //           = (15.2770552052692229, 12.3392386898485275)
  //         Q = (F1 + 3 F2, 2 F1 + 4 F2) = (52.2947712748148053, 79.9110651699325556)
  MtjLaw<2, 2> law(chapter_params<MtjLaw<2, 2>>(2));
  EXPECT_TRUE(law.stored_command().isZero(0.0));
  MtjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.Kt, Vector2d(0.878095430920561324, 0.814647316411414545), 1e-15));
  EXPECT_TRUE(near(out.F, Vector2d(21.0, -3.0), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(12.0, 30.0), 1e-14));
  EXPECT_TRUE(same(law.stored_command(), out.F));

  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.Kt, Vector2d(0.941764533584248710, 0.886920436717157516), 1e-15));
  EXPECT_TRUE(near(out.F, Vector2d(15.2770552052692229, 12.3392386898485275), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(52.2947712748148053, 79.9110651699325556), 1e-14));
  EXPECT_TRUE(same(law.stored_command(), out.F));
}

TEST(MtjLaw, ResetReturnsToTj) {
  MtjLaw<2, 2> law(chapter_params<MtjLaw<2, 2>>(2));
  MtjLaw<2, 2>::Output out;
  for (int k = 0; k < 5; ++k) ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  ASSERT_FALSE(law.stored_command().isZero(0.0));
  law.reset();
  EXPECT_TRUE(law.stored_command().isZero(0.0));
  // After reset the memory term is gone: F = u2 = (-4.5, 15), Q = (-4.5 + 45, -9 + 60).
  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.F, Vector2d(-4.5, 15.0), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(40.5, 51.0), 1e-14));
  // ...and the reset law then runs exactly like a fresh one.
  MtjLaw<2, 2> fresh(chapter_params<MtjLaw<2, 2>>(2));
  law.reset();
  MtjLaw<2, 2>::Input in = {kE1, kEdot1, hand_J()};
  MtjLaw<2, 2>::Output fout;
  for (int k = 0; k < 20; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
    ASSERT_EQ(fresh.update(in, fout), Status::Ok);
    EXPECT_TRUE(same_output(out, fout)) << k;
  }
}

TEST(MtjLaw, ZeroErrorIsPureMemory) {
  // e = edot = 0: Kt = exp(0) = 1 exactly and F = F_prev.
  MtjLaw<2, 2> law(chapter_params<MtjLaw<2, 2>>(2));
  MtjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(law.update(input_of(law, Vector2d::Zero(), Vector2d::Zero(), hand_J()), out), Status::Ok);
    EXPECT_TRUE(same(out.Kt, Vector2d(1.0, 1.0)));
    EXPECT_TRUE(same(out.F, Vector2d(21.0, -3.0)));
  }
}

TEST(MtjLaw, ThresholdsScalePerAxis) {
  // emax = (0.5, 2), edotmax = (3, 0.25), e = (0.1, -0.2), edot = (0.3, 0.05):
  //   Kt = (exp(-(0.2 + 0.1)), exp(-(0.1 + 0.2))) = (exp(-0.3), exp(-0.3)).
  MtjLaw<2, 2>::Params p = chapter_params<MtjLaw<2, 2>>(2);
  p.e_max = Vector2d(0.5, 2.0);
  p.edot_max = Vector2d(3.0, 0.25);
  MtjLaw<2, 2> law(p);
  MtjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.Kt, Vector2d::Constant(std::exp(-0.3)), 1e-15));
}

TEST(MtjLaw, DynamicEqualsFixedOverARun) {
  MtjLaw<2, 2> fixed(chapter_params<MtjLaw<2, 2>>(2));
  MtjLaw<> dyn(chapter_params<MtjLaw<>>(2), 2);
  MtjLaw<2, 2>::Input fin = fixed.make_input();
  MtjLaw<2, 2>::Output fout;
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  for (int k = 0; k < 100; ++k) {
    fill_sample(fin, k);
    fill_sample(din, k);
    ASSERT_EQ(fixed.update(fin, fout), Status::Ok);
    ASSERT_EQ(dyn.update(din, dout), Status::Ok);
    // Bit for bit, unless the build may fuse multiply-adds (fused_multiply_add.hpp): then each
    // path rounds its own way, and the run carries the differences forward in F_prev. Seen at
    // -march=native: at most 1e-13 relative over the 100 steps.
    const double tol = test::fused_or(1e-12);
    ASSERT_TRUE(near(fout.Q, dout.Q, tol)) << k;
    ASSERT_TRUE(near(fout.F, dout.F, tol)) << k;
    ASSERT_TRUE(near(fout.Kt, dout.Kt, tol)) << k;
  }
}

TEST(MtjLaw, MatchesAScalarReferenceOverARun) {
  // Three axes with different thresholds; F_t = u + exp(-(|e|/emax + |edot|/edotmax)) F_prev.
  MtjLaw<>::Params p = chapter_params<MtjLaw<>>(3);
  p.e_max = Vector3d(1.0, 0.5, 3.0);
  p.edot_max = Vector3d(10.0, 2.0, 30.0);
  MtjLaw<> law(p, 3);
  auto in = law.make_input();
  auto out = law.make_output();
  std::vector<double> f_prev(3, 0.0);
  for (int k = 0; k < 300; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
    for (int i = 0; i < 3; ++i) {
      const double kt = std::exp(-(std::abs(in.e(i)) / p.e_max(i) + std::abs(in.edot(i)) / p.edot_max(i)));
      const double f = 30.0 * in.e(i) + 60.0 * in.edot(i) + kt * f_prev[static_cast<std::size_t>(i)];
      ASSERT_NEAR(out.Kt(i), kt, 1e-15) << k;
      ASSERT_NEAR(out.F(i), f, 1e-12 * std::max(1.0, std::abs(f))) << k;
      f_prev[static_cast<std::size_t>(i)] = out.F(i);
    }
    EXPECT_TRUE(near(out.Q, (in.J.transpose() * out.F).eval(), 1e-13));
  }
}

TEST(MtjLaw, RedundantArmNonSquareJacobian) {
  Eigen::Matrix<double, 2, 3> J;
  J << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  MtjLaw<3, 2>::Params p{30.0 * Matrix2d::Identity(), 60.0 * Matrix2d::Identity(),
                         Vector2d::Ones(), Vector2d::Constant(10.0)};
  MtjLaw<3, 2> law(p);
  MtjLaw<2, 2> square(chapter_params<MtjLaw<2, 2>>(2));
  MtjLaw<3, 2>::Output out;
  MtjLaw<2, 2>::Output sq;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, J), out), Status::Ok);
  ASSERT_EQ(square.update(input_of(square, kE1, kEdot1, hand_J()), sq), Status::Ok);
  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, J), out), Status::Ok);
  ASSERT_EQ(square.update(input_of(square, kE2, kEdot2, hand_J()), sq), Status::Ok);
  // F does not depend on J; Q = J^T F has 3 entries.
  EXPECT_TRUE(same(out.F, sq.F));
  EXPECT_EQ(out.Q.size(), 3);
  EXPECT_TRUE(near(out.Q, (J.transpose() * out.F).eval(), 1e-14));
  const double f1 = 15.2770552052692229, f2 = 12.3392386898485275;
  EXPECT_TRUE(near(out.Q, Vector3d(f1 + 4 * f2, 2 * f1 + 5 * f2, 3 * f1 + 6 * f2), 1e-13));

  MtjLaw<> dyn(chapter_params<MtjLaw<>>(2), 3);
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  din.J = J;
  din.e = kE1;
  din.edot = kEdot1;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  din.e = kE2;
  din.edot = kEdot2;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  EXPECT_TRUE(same(dout.Q, out.Q));
}

// =============================================================================================
// TMTJ

TEST(TmtjLaw, FirstStepIsTj) {
  for (bool filter : {true, false}) {
    TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
    p.filter = filter;
    TmtjLaw<2, 2> law(p);
    TmtjLaw<2, 2>::Output out;
    ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
    EXPECT_TRUE(same(out.Kt, Vector2d::Zero())) << filter;
    EXPECT_TRUE(near(out.F, Vector2d(21.0, -3.0), 1e-14)) << filter;
    EXPECT_TRUE(near(out.Q, Vector2d(12.0, 30.0), 1e-14)) << filter;
    EXPECT_TRUE(same(law.stored_command(), out.F)) << filter;
  }
}

TEST(TmtjLaw, UnfilteredSecondStepByHand) {
  // r = s = 1.5, F_prev = (21, -3), u2 = (-4.5, 15):
  //   a1 = |-4.5 / (1.5 * 21)| = 4.5 / 31.5 = 1/7,     a1^1.5 = 0.0539949247156038896
  //   a2 = |15 / (1.5 * -3)|   = 15 / 4.5   = 10/3,    a2^1.5 = 6.08580619450184571
  //   Kt = (exp(-0.05399492...), exp(-6.0858062...)) = (0.947436915001387043, 0.00227492954906689921)
  //   F  = (-4.5 + 21 Kt1, 15 - 3 Kt2) = (15.3961752150291279, 14.9931752113527993)
  //   Q  = (F1 + 3 F2, 2 F1 + 4 F2)     = (60.3757008490875258, 90.7650512754694530)
  TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
  p.filter = false;
  TmtjLaw<2, 2> law(p);
  TmtjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, hand_J()), out), Status::Ok);
  EXPECT_TRUE(near(out.Kt, Vector2d(0.947436915001387043, 0.00227492954906689921), 1e-15));
  EXPECT_NEAR(out.Kt(1), 0.00227492954906689921, 1e-15 * 0.0023);  // relative, small entry
  EXPECT_TRUE(near(out.F, Vector2d(15.3961752150291279, 14.9931752113527993), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(60.3757008490875258, 90.7650512754694530), 1e-14));

  TmtjLaw<> dyn_unf(unfiltered(chapter_params<TmtjLaw<>>(2)), 2);
  auto din = dyn_unf.make_input();
  auto dout = dyn_unf.make_output();
  din.J = hand_J();
  din.e = kE1;
  din.edot = kEdot1;
  ASSERT_EQ(dyn_unf.update(din, dout), Status::Ok);
  din.e = kE2;
  din.edot = kEdot2;
  ASSERT_EQ(dyn_unf.update(din, dout), Status::Ok);
  EXPECT_TRUE(same(dout.Q, out.Q));
  EXPECT_TRUE(same(dout.Kt, out.Kt));
}

TEST(TmtjLaw, FilteredSecondStepByHand) {
  // With the filter on, the raw gains are 0 at step 1 (F_prev = 0) and the values above at
  // step 2; a DF-II-T filter from zero state outputs b0 x0 = 0 then b0 x1 + z1 = b0 x1
  // (z1 = b1 * 0 - a1 * 0 = 0):
  //   b0 = 0.0200833655642112390 (test_butterworth.cpp)
  //   Kt = b0 (0.947436915001387043, 0.00227492954906689921)
  //      = (0.0190277219130013871, 0.0000456882417667367657)
  //   F  = (-4.5 + 21 Kt1, 15 - 3 Kt2) = (-4.10041783982697087, 14.9998629352746998)
  //   Q  = (F1 + 3 F2, 2 F1 + 4 F2)     = (40.8991709659971285, 51.7986160614448574)
  TmtjLaw<2, 2> law(chapter_params<TmtjLaw<2, 2>>(2));
  ASSERT_TRUE(law.params().filter);
  TmtjLaw<2, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
  EXPECT_TRUE(same(out.Kt, Vector2d::Zero()));
  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, hand_J()), out), Status::Ok);
  EXPECT_NEAR(out.Kt(0), 0.0190277219130013871, 1e-15);
  EXPECT_NEAR(out.Kt(1), 0.0000456882417667367657, 1e-18);
  EXPECT_TRUE(near(out.F, Vector2d(-4.10041783982697087, 14.9998629352746998), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector2d(40.8991709659971285, 51.7986160614448574), 1e-14));

  TmtjLaw<> dyn(chapter_params<TmtjLaw<>>(2), 2);
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  din.J = hand_J();
  din.e = kE1;
  din.edot = kEdot1;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  din.e = kE2;
  din.edot = kEdot2;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  EXPECT_TRUE(same(dout.Q, out.Q));
  EXPECT_TRUE(same(dout.F, out.F));
  EXPECT_TRUE(same(dout.Kt, out.Kt));
}

TEST(TmtjLaw, MatchesAScalarReferenceOverARun) {
  for (bool filter : {true, false}) {
    for (double s : {1.5, 2.7, 1.0, 2.0, 0.8}) {
      SCOPED_TRACE("filter " + std::to_string(filter) + " s " + std::to_string(s));
      TmtjLaw<>::Params p = chapter_params<TmtjLaw<>>(3);
      p.kp.diagonal() << 30.0, 20.0, 45.0;
      p.kd.diagonal() << 60.0, 35.0, 80.0;
      p.r = 1.7;
      p.s = s;
      p.filter = filter;
      p.cutoff_hz = 7.0;
      p.dt = 0.004;
      TmtjLaw<> law(p, 3);
      ReferenceTmtj ref({30.0, 20.0, 45.0}, {60.0, 35.0, 80.0}, 1.7, s, filter, 7.0, 0.004);
      auto in = law.make_input();
      auto out = law.make_output();
      for (int k = 0; k < 400; ++k) {
        fill_sample(in, k);
        ASSERT_EQ(law.update(in, out), Status::Ok);
        const auto [kt, f] = ref.step({in.e(0), in.e(1), in.e(2)}, {in.edot(0), in.edot(1), in.edot(2)});
        for (int i = 0; i < 3; ++i) {
          const auto ui = static_cast<std::size_t>(i);
          ASSERT_NEAR(out.Kt(i), kt[ui], 1e-11) << "k " << k << " axis " << i;
          ASSERT_NEAR(out.F(i), f[ui], 1e-10 * std::max(1.0, std::abs(f[ui]))) << "k " << k;
          ref.f_prev[ui] = out.F(i);  // keep the two from drifting apart through rounding
        }
        ASSERT_TRUE(near(out.Q, (in.J.transpose() * out.F).eval(), 1e-13)) << k;
      }
    }
  }
}

TEST(TmtjLaw, FilteredGainIsTheButterworthOfTheRawGain) {
  // Side by side with a ButterworthLowpass2 fed the raw gains computed here.
  TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
  TmtjLaw<2, 2> law(p);
  ButterworthLowpass2<2> ref(butterworth_lowpass2(p.cutoff_hz, p.dt), 2);
  TmtjLaw<2, 2>::Input in{Vector2d::Zero(), Vector2d::Zero(), hand_J()};
  TmtjLaw<2, 2>::Output out;
  Vector2d y;
  for (int k = 0; k < 200; ++k) {
    fill_sample(in, k);
    const Vector2d f_prev = law.stored_command();
    Vector2d raw;
    for (int i = 0; i < 2; ++i) {
      const double u = 30.0 * in.e(i) + 60.0 * in.edot(i);
      raw(i) = f_prev(i) == 0.0 ? 0.0 : std::exp(-std::pow(std::abs(u / (1.5 * f_prev(i))), 1.5));
    }
    ref.step(raw, y);
    ASSERT_EQ(law.update(in, out), Status::Ok);
    for (int i = 0; i < 2; ++i) ASSERT_NEAR(out.Kt(i), std::clamp(y(i), 0.0, 1.0), 1e-12) << k;
  }
}

TEST(TmtjLaw, ClippedOutputUnclippedFilterState) {
  // Raw gain 0 (step 1, F_prev = 0), then 1 for 60 steps (e = edot = 0, so u = 0 and
  // |u / (r F_prev)| = 0): the filter's step response overshoots 1 by ~4 %, so the used Kt
  // must be clipped to exactly 1. Then ~0 for 60 steps (e chosen so that
  // |u / (r F_prev)| = 30 e / (1.5 F_prev) = 20, raw = exp(-20^1.5) = 1e-39): the response
  // undershoots 0 and the used Kt must be exactly 0. Throughout, Kt must follow the
  // unclipped filter (a ButterworthLowpass2 side by side), not a filter fed back its clipped
  // output.
  TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
  TmtjLaw<2, 2> law(p);
  const ButterworthCoefficients c = butterworth_lowpass2(p.cutoff_hz, p.dt);
  ButterworthLowpass2<2> ref(c, 2);
  // A wrong implementation for contrast: its registers are fed the clipped output.
  Vector2d wz1 = Vector2d::Zero(), wz2 = Vector2d::Zero();
  double max_wrong_gap = 0.0;

  TmtjLaw<2, 2>::Output out;
  Vector2d y;
  int clipped_high = 0, clipped_low = 0, after_clip_checked = 0;
  bool was_clipped = false;
  for (int k = 0; k < 121; ++k) {
    const Vector2d f_prev = law.stored_command();
    Vector2d e;
    if (k == 0) e = Vector2d(1.0, -1.0);
    else if (k <= 60) e = Vector2d::Zero();
    else e = f_prev;  // u = 30 F_prev
    Vector2d raw;
    for (int i = 0; i < 2; ++i) {
      const double u = 30.0 * e(i);
      raw(i) = f_prev(i) == 0.0 ? 0.0 : std::exp(-std::pow(std::abs(u / (1.5 * f_prev(i))), 1.5));
    }
    ref.step(raw, y);
    const Vector2d expected = y.cwiseMax(0.0).cwiseMin(1.0);
    // The wrong filter.
    Vector2d wy = (c.b0 * raw + wz1).cwiseMax(0.0).cwiseMin(1.0);
    wz1 = c.b1 * raw - c.a1 * wy + wz2;
    wz2 = c.b2 * raw - c.a2 * wy;
    max_wrong_gap = std::max(max_wrong_gap, (wy - expected).cwiseAbs().maxCoeff());

    ASSERT_EQ(law.update(input_of(law, e, Vector2d::Zero(), hand_J()), out), Status::Ok) << k;
    ASSERT_TRUE(near(out.Kt, expected, 1e-12)) << "k " << k << " unclipped " << y.transpose();
    const bool clipped = (y.array() > 1.0).any() || (y.array() < 0.0).any();
    for (int i = 0; i < 2; ++i) {
      if (y(i) > 1.0) {
        ++clipped_high;
        EXPECT_EQ(out.Kt(i), 1.0) << k;
      }
      if (y(i) < 0.0) {
        ++clipped_low;
        EXPECT_EQ(out.Kt(i), 0.0) << k;
      }
      EXPECT_GE(out.Kt(i), 0.0);
      EXPECT_LE(out.Kt(i), 1.0);
    }
    if (was_clipped && !clipped) ++after_clip_checked;
    was_clipped = clipped;
    // F = u + Kt F_prev with the clipped Kt.
    const Vector2d f = 30.0 * e + out.Kt.cwiseProduct(f_prev);
    ASSERT_TRUE(near(out.F, f, 1e-12)) << k;
  }
  EXPECT_GT(clipped_high, 0) << "the scenario never drove the filter above 1";
  EXPECT_GT(clipped_low, 0) << "the scenario never drove the filter below 0";
  EXPECT_GT(after_clip_checked, 0) << "no unclipped step followed a clipped one";
  EXPECT_GT(max_wrong_gap, 1e-4) << "this test could not tell clipped from unclipped state";
}

TEST(TmtjLaw, ZeroOverZeroAxisGivesZeroGainAndNoNaN) {
  // Three axes; axis 3 has e = edot = 0 from the start (the mobile base's orientation at
  // t = 0): u_3 = 0 and F_prev_3 = 0 forever, 0 / 0 in the ratio. Kt_3 must be 0, never NaN.
  for (bool filter : {true, false}) {
    for (double s : {1.5, 2.7, 1.0, 2.0}) {
      TmtjLaw<3, 3>::Params p = chapter_params<TmtjLaw<3, 3>>(3);
      p.filter = filter;
      p.s = s;
      TmtjLaw<3, 3> law(p);
      TmtjLaw<3, 3>::Input in = law.make_input();
      TmtjLaw<3, 3>::Output out;
      for (int k = 0; k < 200; ++k) {
        fill_sample(in, k);
        in.e(2) = 0.0;
        in.edot(2) = 0.0;
        ASSERT_EQ(law.update(in, out), Status::Ok) << k;
        ASSERT_TRUE(out.Q.allFinite() && out.F.allFinite() && out.Kt.allFinite()) << k;
        ASSERT_EQ(out.Kt(2), 0.0) << "filter " << filter << " s " << s << " k " << k;
        ASSERT_EQ(out.F(2), 0.0) << k;
        ASSERT_TRUE(law.filter().state().z1.allFinite() && law.filter().state().z2.allFinite());
        if (k > 2) {
          ASSERT_GT(out.Kt(0) + out.Kt(1), 0.0) << "other axes must still switch";
        }
      }
      // Axis 3 becomes active later: it starts as TJ on that axis (F_prev_3 = 0) and then
      // picks up memory.
      in.e(2) = 0.2;
      ASSERT_EQ(law.update(in, out), Status::Ok);
      EXPECT_EQ(out.Kt(2), 0.0);
      EXPECT_NEAR(out.F(2), 6.0, 1e-14);
      ASSERT_EQ(law.update(in, out), Status::Ok);
      EXPECT_GT(out.Kt(2), 0.0);
    }
  }
}

TEST(TmtjLaw, ExponentFastPathsEqualTheFormula) {
  // With a1 = 1/7 and a2 = 10/3 (the hand case), Kt = exp(-a^s) at step 2, unfiltered, for
  // the special-cased exponents 1, 1.5, 2 and a general one, 2.7.
  for (double s : {1.0, 1.5, 2.0, 2.7}) {
    TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
    p.filter = false;
    p.s = s;
    TmtjLaw<2, 2> law(p);
    TmtjLaw<2, 2>::Output out;
    ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
    ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, hand_J()), out), Status::Ok);
    const double k1 = std::exp(-std::pow(1.0 / 7.0, s));
    const double k2 = std::exp(-std::pow(10.0 / 3.0, s));
    EXPECT_NEAR(out.Kt(0), k1, 1e-15 * k1) << "s " << s;
    EXPECT_NEAR(out.Kt(1), k2, 1e-14 * k2) << "s " << s;
  }

  // Each fast path against the general pow path at a neighbouring exponent, over a run.
  for (double s : {1.0, 1.5, 2.0}) {
    TmtjLaw<>::Params pa = chapter_params<TmtjLaw<>>(3), pb = pa;
    pa.s = s;
    pb.s = s + 1e-12;
    TmtjLaw<> a(pa, 3), b(pb, 3);
    auto in = a.make_input();
    auto oa = a.make_output(), ob = b.make_output();
    for (int k = 0; k < 100; ++k) {
      fill_sample(in, k);
      ASSERT_EQ(a.update(in, oa), Status::Ok);
      ASSERT_EQ(b.update(in, ob), Status::Ok);
      ASSERT_TRUE(near(oa.Kt, ob.Kt, 1e-10)) << "s " << s << " k " << k;
      ASSERT_TRUE(near(oa.F, ob.F, 1e-9)) << "s " << s << " k " << k;
    }
  }
}

/// A value from everywhere in the double range: 0, ordinary, huge, tiny, denormal.
double wild(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double pick = u01(rng);
  const double sign = u01(rng) < 0.5 ? -1.0 : 1.0;
  if (pick < 0.05) return 0.0;
  if (pick < 0.55) return sign * 2.0 * u01(rng);
  std::uniform_real_distribution<double> exponent(-320.0, 307.0);
  return sign * std::pow(10.0, exponent(rng));
}

template <class Law>
void random_steps_keep_invariants(const Law& proto, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Law law = proto;
  auto in = law.make_input();
  auto out = law.make_output();
  int ok = 0, overflow = 0, interior = 0;
  for (int k = 0; k < 10000; ++k) {
    // Half the steps ordinary (so the gains have room to move), half from the whole range.
    const bool calm = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.5;
    // Now and then forget a huge stored command, so the ordinary steps meet one of their scale.
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.02) law.reset();
    std::uniform_real_distribution<double> ordinary(-1.0, 1.0);
    for (Eigen::Index i = 0; i < in.e.size(); ++i) {
      in.e(i) = calm ? 0.3 * ordinary(rng) : wild(rng);
      in.edot(i) = calm ? ordinary(rng) : wild(rng);
    }
    for (Eigen::Index i = 0; i < in.J.size(); ++i) in.J(i) = calm ? 2.0 * ordinary(rng) : wild(rng);
    const auto f_prev = law.stored_command().eval();
    const Status st = law.update(in, out);
    ASSERT_TRUE(st == Status::Ok || st == Status::NonFiniteOutput) << k << " " << to_string(st);
    ASSERT_TRUE(out.Q.allFinite() && out.F.allFinite() && out.Kt.allFinite()) << k;
    ASSERT_TRUE((out.Kt.array() >= 0.0).all() && (out.Kt.array() <= 1.0).all())
        << k << ": Kt = " << out.Kt.transpose();
    ASSERT_TRUE(law.stored_command().allFinite()) << k;
    if (st == Status::Ok) {
      ++ok;
      if ((out.Kt.array() > 1e-3 && out.Kt.array() < 0.999).any()) ++interior;
      ASSERT_TRUE(same(law.stored_command(), out.F)) << k;
      for (Eigen::Index i = 0; i < out.F.size(); ++i) {
        // F = u + Kt F_prev to a few roundings of its three terms (|30 e|, |60 edot| and
        // |Kt F_prev|, not |u|: the two gains' products may cancel, and a build that fuses
        // multiply-adds rounds them differently from this reference).
        const double pe = 30.0 * in.e(i), de = 60.0 * in.edot(i);
        const double u = pe + de;
        const double mem = out.Kt(i) * f_prev(i);
        const double scale = std::abs(pe) + std::abs(de) + std::abs(mem);
        ASSERT_LE(std::abs(out.F(i) - (u + mem)), 1e-15 * scale) << k;
      }
    } else {
      ++overflow;
      ASSERT_TRUE(is_safe_output(out)) << k;
      ASSERT_TRUE(same(law.stored_command(), f_prev)) << k;
    }
  }
  // The stream must have exercised both outcomes, and gains strictly inside (0, 1).
  EXPECT_GT(ok, 500) << "ok " << ok << " overflow " << overflow;
  EXPECT_GT(overflow, 100) << "ok " << ok << " overflow " << overflow;
  EXPECT_GT(interior, 100) << "interior " << interior;
}

TEST(TmtjLaw, RegroupedPowerMatchesTheDirectFormAcrossTheRangeOfFPrev) {
  // At two axes s = 1.5 is computed as (c^1.5 / F_prev^2) sqrt|F_prev| while 2^-511 <=
  // |F_prev| <= 2^511, and directly as |u / (r F_prev)|^1.5 outside (tmtj.hpp's
  // neg_ratio_to_s). Unfiltered, with J = I and Kd = 0, the first step stores F_prev = Kp e1; the
  // second step's Kt is compared with exp(-|u2 / (r F_prev)|^1.5) by std::pow, for F_prev
  // inside, at and beyond both edges, of either sign, and with a zero u2.
  static_assert(TmtjLaw<2, 2>::kRegroupMaxAxes >= 2);
  const double edge_lo = 0x1p-511, edge_hi = 0x1p511;
  const std::vector<double> f_prevs = {1.0, -3.0, 1e-150, -1e-150, edge_lo, -edge_lo,
                                       edge_lo * 0.5, 1e-200, 1e150, -1e150, edge_hi,
                                       -edge_hi, edge_hi * 2.0, 1e300};
  for (double f : f_prevs) {
    for (double ratio : {0.0, 0.2, 1.0, 3.0}) {
      TmtjLaw<2, 2>::Params p;
      p.kp = Eigen::Matrix2d::Identity();
      p.kd = Eigen::Matrix2d::Identity();  // edot = 0 throughout
      p.filter = false;
      TmtjLaw<2, 2> law(p);
      TmtjLaw<2, 2>::Output out;
      TmtjLaw<2, 2>::Input in;
      in.J = Eigen::Matrix2d::Identity();
      in.edot.setZero();
      in.e = Vector2d(f, 1.0);  // F_prev = (f, 1): axis 1 keeps the other lane ordinary
      ASSERT_EQ(law.update(in, out), Status::Ok);
      ASSERT_EQ(law.stored_command()(0), f);
      in.e = Vector2d(ratio * 1.5 * f, 0.5);
      ASSERT_EQ(law.update(in, out), Status::Ok) << "F_prev " << f << ", ratio " << ratio;
      for (int i = 0; i < 2; ++i) {
        const double fp = i == 0 ? f : 1.0;
        const double want = std::exp(-std::pow(std::abs(in.e(i) / (1.5 * fp)), 1.5));
        EXPECT_TRUE(std::isfinite(out.Kt(i)));
        EXPECT_NEAR(out.Kt(i), want, 1e-14 * want + 1e-300)
            << "F_prev " << f << ", ratio " << ratio << ", axis " << i;
      }
    }
  }
}

TEST(TmtjLaw, GainStaysInUnitIntervalOverRandomSteps) {
  TmtjLaw<>::Params p = chapter_params<TmtjLaw<>>(3);
  random_steps_keep_invariants(TmtjLaw<>(p, 3), 11);
  random_steps_keep_invariants(TmtjLaw<>(unfiltered(p), 3), 12);
  p.s = 2.7;
  p.r = 0.3;
  random_steps_keep_invariants(TmtjLaw<>(p, 3), 13);
  p.s = 0.5;
  p.r = 40.0;
  random_steps_keep_invariants(TmtjLaw<>(unfiltered(p), 3), 14);
}

TEST(MtjLaw, GainStaysInUnitIntervalOverRandomSteps) {
  random_steps_keep_invariants(MtjLaw<>(chapter_params<MtjLaw<>>(3), 3), 21);
}

TEST(TmtjLaw, ResetReturnsToTheFreshLaw) {
  TmtjLaw<> law(chapter_params<TmtjLaw<>>(2), 2);
  TmtjLaw<> fresh(chapter_params<TmtjLaw<>>(2), 2);
  auto in = law.make_input();
  auto out = law.make_output(), fout = fresh.make_output();
  for (int k = 0; k < 30; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
  }
  ASSERT_FALSE(law.filter().state().z1.isZero(0.0));
  law.reset();
  EXPECT_TRUE(law.stored_command().isZero(0.0));
  EXPECT_TRUE(law.filter().state().z1.isZero(0.0));
  EXPECT_TRUE(law.filter().state().z2.isZero(0.0));
  for (int k = 0; k < 30; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
    ASSERT_EQ(fresh.update(in, fout), Status::Ok);
    EXPECT_TRUE(same_output(out, fout)) << k;
    if (k == 0) {
      EXPECT_TRUE(out.Kt.isZero(0.0));
    }
  }
}

TEST(TmtjLaw, DynamicEqualsFixedOverARun) {
  TmtjLaw<3, 3> fixed(chapter_params<TmtjLaw<3, 3>>(3));
  TmtjLaw<> dyn(chapter_params<TmtjLaw<>>(3), 3);
  TmtjLaw<3, 3>::Input fin = fixed.make_input();
  TmtjLaw<3, 3>::Output fout;
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  for (int k = 0; k < 100; ++k) {
    fill_sample(fin, k);
    fill_sample(din, k);
    ASSERT_EQ(fixed.update(fin, fout), Status::Ok);
    ASSERT_EQ(dyn.update(din, dout), Status::Ok);
    // Same arithmetic, possibly a different summation order inside Eigen's products. Where
    // the build may fuse multiply-adds, each path also rounds its own way, and the run carries
    // the differences forward through F_prev, the gain and the filter (seen at -march=native:
    // at most 2.4e-13 relative over the 100 steps).
    const double tol = test::fused_or(1e-12, 1e-14);
    ASSERT_TRUE(near(fout.Q, dout.Q, tol)) << k;
    ASSERT_TRUE(near(fout.F, dout.F, tol)) << k;
    ASSERT_TRUE(near(fout.Kt, dout.Kt, tol)) << k;
  }
}

TEST(TmtjLaw, RedundantArmNonSquareJacobian) {
  Eigen::Matrix<double, 2, 3> J;
  J << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0;
  TmtjLaw<3, 2>::Params p;
  p.kp = 30.0 * Matrix2d::Identity();
  p.kd = 60.0 * Matrix2d::Identity();
  p.filter = false;
  TmtjLaw<3, 2> law(p);
  TmtjLaw<3, 2>::Output out;
  ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, J), out), Status::Ok);
  EXPECT_TRUE(near(out.Q, Vector3d(9.0, 27.0, 45.0), 1e-14));
  ASSERT_EQ(law.update(input_of(law, kE2, kEdot2, J), out), Status::Ok);
  const double f1 = 15.3961752150291279, f2 = 14.9931752113527993;  // the unfiltered hand case
  EXPECT_TRUE(near(out.F, Vector2d(f1, f2), 1e-14));
  EXPECT_TRUE(near(out.Q, Vector3d(f1 + 4 * f2, 2 * f1 + 5 * f2, 3 * f1 + 6 * f2), 1e-13));

  TmtjLaw<> dyn(unfiltered(chapter_params<TmtjLaw<>>(2)), 3);
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  ASSERT_EQ(dout.Q.size(), 3);
  din.J = J;
  din.e = kE1;
  din.edot = kEdot1;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  din.e = kE2;
  din.edot = kEdot2;
  ASSERT_EQ(dyn.update(din, dout), Status::Ok);
  EXPECT_TRUE(same(dout.Q, out.Q));
}

// =============================================================================================
// MB

/// Reference MB from eqs 11.3b - 11.6 with explicit inverses.
template <class In>
std::pair<VectorXd, VectorXd> reference_mb(const In& in, double kp, double kd) {
  const MatrixXd J = in.J, H = in.H;
  const MatrixXd Jinv = J.inverse();
  const VectorXd u = kp * VectorXd(in.e) + kd * VectorXd(in.edot) + VectorXd(in.xddot_des);
  const MatrixXd Hhat = Jinv.transpose() * H * Jinv;
  const VectorXd Chat = Jinv.transpose() * VectorXd(in.C) - Hhat * VectorXd(in.jdot_qdot);
  const VectorXd F = Hhat * u + Chat;
  const VectorXd Q = J.transpose() * F;
  return {Q, F};
}

MbInput<2, 2> hand_mb_input() {
  // H = [2 0.5; 0.5 1], C = (1, -1), Jdot qdot = (0.1, 0.2), xddot_des = (0.5, -0.5).
  MbInput<2, 2> in;
  in.e = kE1;
  in.edot = kEdot1;
  in.J = hand_J();
  in.H << 2.0, 0.5, 0.5, 1.0;
  in.C << 1.0, -1.0;
  in.jdot_qdot << 0.1, 0.2;
  in.xddot_des << 0.5, -0.5;
  return in;
}

TEST(MbLaw, HandValuesBothFormsFixedAndDynamic) {
  // u = u1 + xddot_des = (21.5, -3.5);  u - Jdot qdot = (21.4, -3.7)
  // qddot = J^-1 (u - Jdot qdot) = (-2*21.4 + 1*(-3.7), 1.5*21.4 - 0.5*(-3.7)) = (-46.5, 33.95)
  // Q = H qddot + C = (2*(-46.5) + 0.5*33.95 + 1, 0.5*(-46.5) + 33.95 - 1) = (-75.025, 9.7)
  // F = J^-T Q = ([-2 1.5; 1 -0.5] Q) = (150.05 + 14.55, -75.025 - 4.85) = (164.6, -79.875)
  // check: J^T F = (164.6 - 239.625, 329.2 - 319.5) = (-75.025, 9.7).
  const Vector2d q_expected(-75.025, 9.7), f_expected(164.6, -79.875);
  for (auto form : {MbLaw<2, 2>::Form::task_space, MbLaw<2, 2>::Form::joint_space}) {
    MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
    p.form = form;
    MbLaw<2, 2> law(p);
    MbLaw<2, 2>::Output out;
    ASSERT_EQ(law.update(hand_mb_input(), out), Status::Ok);
    EXPECT_TRUE(near(out.Q, q_expected, 1e-13));
    EXPECT_TRUE(near(out.F, f_expected, 1e-13));
    EXPECT_TRUE(out.Kt.isZero(0.0));

    MbLaw<>::Params pd = chapter_params<MbLaw<>>(2);
    pd.form = form == MbLaw<2, 2>::Form::task_space ? MbLaw<>::Form::task_space
                                                     : MbLaw<>::Form::joint_space;
    MbLaw<> dyn(pd, 2);
    auto din = dyn.make_input();
    const MbInput<2, 2> h = hand_mb_input();
    din.e = h.e;
    din.edot = h.edot;
    din.J = h.J;
    din.H = h.H;
    din.C = h.C;
    din.jdot_qdot = h.jdot_qdot;
    din.xddot_des = h.xddot_des;
    auto dout = dyn.make_output();
    ASSERT_EQ(dyn.update(din, dout), Status::Ok);
    // Joint space: the same arithmetic at both sizes. Task space: at fixed N = 2 LuSolver
    // solves the two matrix right-hand sides column by column (a division per pivot), the
    // dynamic size with Eigen's blocked kernel (a product by each pivot's reciprocal), so
    // the two agree to rounding, not bit for bit (5.9e-15 relative measured with FMA).
    const double tol = form == MbLaw<2, 2>::Form::task_space ? 1e-13 : 1e-15;
    EXPECT_TRUE(near(dout.Q, out.Q, tol));
    EXPECT_TRUE(near(dout.F, out.F, tol));
  }
}

TEST(MbLaw, FormsAgreeAndMatchTheReferenceOnRandomInputs) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {1, 2, 3, 4, 6}) {
    MbLaw<>::Params p = chapter_params<MbLaw<>>(n);
    MbLaw<> task(p, n);
    p.form = MbLaw<>::Form::joint_space;
    MbLaw<> joint(p, n);
    auto in = task.make_input();
    auto ot = task.make_output(), oj = joint.make_output();
    for (int trial = 0; trial < 200; ++trial) {
      // Well-conditioned J: 3 I plus entries in [-1, 1] off... and on the diagonal.
      in.J = 3.0 * MatrixXd::Identity(n, n);
      for (Eigen::Index i = 0; i < in.J.size(); ++i) in.J(i) += u(rng) * (n > 3 ? 0.5 : 1.0);
      MatrixXd A(n, n);
      for (Eigen::Index i = 0; i < A.size(); ++i) A(i) = u(rng);
      in.H = A * A.transpose() + static_cast<double>(n) * MatrixXd::Identity(n, n);  // SPD
      for (Eigen::Index i = 0; i < n; ++i) {
        in.e(i) = u(rng);
        in.edot(i) = 2.0 * u(rng);
        in.C(i) = 10.0 * u(rng);
        in.jdot_qdot(i) = u(rng);
        in.xddot_des(i) = 3.0 * u(rng);
      }
      ASSERT_EQ(task.update(in, ot), Status::Ok);
      ASSERT_EQ(joint.update(in, oj), Status::Ok);
      const double scale = std::max({1.0, ot.F.cwiseAbs().maxCoeff(), ot.Q.cwiseAbs().maxCoeff()});
      EXPECT_LE((ot.F - oj.F).cwiseAbs().maxCoeff(), 1e-10 * scale) << "n " << n;
      EXPECT_LE((ot.Q - oj.Q).cwiseAbs().maxCoeff(), 1e-10 * scale) << "n " << n;
      const auto [q_ref, f_ref] = reference_mb(in, 30.0, 60.0);
      EXPECT_LE((ot.F - f_ref).cwiseAbs().maxCoeff(), 1e-10 * scale) << "n " << n;
      EXPECT_LE((ot.Q - q_ref).cwiseAbs().maxCoeff(), 1e-10 * scale) << "n " << n;
      // Q = J^T F in both forms.
      EXPECT_LE((oj.Q - in.J.transpose() * oj.F).cwiseAbs().maxCoeff(), 1e-10 * scale);
      // Eq 11.5: on the exact model the task acceleration equals u.
      const VectorXd qddot = in.H.ldlt().solve(ot.Q - in.C);
      const VectorXd xddot = in.J * qddot + in.jdot_qdot;
      const VectorXd u_expected = 30.0 * in.e + 60.0 * in.edot + in.xddot_des;
      EXPECT_LE((xddot - u_expected).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, u_expected.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(MbLaw, TaskSpaceFormUsesHAsGivenEvenIfNotSymmetric) {
  // Eq 11.3b is Hhat = J^-T H J^-1. The task_space form builds H J^-1 as (J^-T H)^T, which is
  // H^T J^-1: equal only for a symmetric H, and nothing checks that H is symmetric. The
  // joint_space form uses H as given. Params::form promises "same result".
  MbInput<2, 2> in = hand_mb_input();
  in.H << 2.0, 0.7, 0.1, 1.0;  // not symmetric
  MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
  MbLaw<2, 2> task(p);
  p.form = MbLaw<2, 2>::Form::joint_space;
  MbLaw<2, 2> joint(p);
  MbLaw<2, 2>::Output ot, oj;
  ASSERT_EQ(task.update(in, ot), Status::Ok);
  ASSERT_EQ(joint.update(in, oj), Status::Ok);
  const auto [q_ref, f_ref] = reference_mb(in, 30.0, 60.0);
  EXPECT_TRUE(near(oj.Q, q_ref, 1e-12)) << "joint_space vs eq 11.3b";
  EXPECT_TRUE(near(ot.Q, q_ref, 1e-12)) << "task_space vs eq 11.3b";
  EXPECT_TRUE(near(ot.F, oj.F, 1e-12)) << "the two forms disagree";
}

TEST(MbLaw, SingularJacobian) {
  for (auto form : {MbLaw<2, 2>::Form::task_space, MbLaw<2, 2>::Form::joint_space}) {
    MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
    p.form = form;
    MbLaw<2, 2> law(p);
    MbLaw<2, 2>::Output out;
    MbInput<2, 2> in = hand_mb_input();
    const std::vector<Matrix2d> singular = {
        (Matrix2d() << 1.0, 2.0, 2.0, 4.0).finished(),          // rank 1
        Matrix2d::Zero(),                                        // rank 0
        (Matrix2d() << 1.0, 2.0, 1.0, 2.0 + 1e-13).finished(),  // cond ~ 1e14
        (Matrix2d() << 0.0, 0.0, 3.0, 4.0).finished(),          // a zero row
    };
    for (const Matrix2d& J : singular) {
      in.J = J;
      EXPECT_EQ(law.update(in, out), Status::SingularJacobian) << J;
      EXPECT_TRUE(is_safe_output(out)) << J;
    }
    // Scale does not make a well-conditioned J singular: rcond is scale-free.
    in.J = 1e-6 * hand_J();
    EXPECT_EQ(law.update(in, out), Status::Ok);
    EXPECT_TRUE(out.Q.allFinite());
  }
  // min_rcond sets the threshold: rcond(J) for [1 2; 3 4] is ~1 / (||J||_1 ||J^-1||_1)
  // = 1 / (6 * 3.5) = 0.048.
  MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
  p.min_rcond = 0.5;
  MbLaw<2, 2> strict(p);
  MbLaw<2, 2>::Output out;
  EXPECT_EQ(strict.update(hand_mb_input(), out), Status::SingularJacobian);
  EXPECT_TRUE(is_safe_output(out));
  p.min_rcond = 1e-3;
  MbLaw<2, 2> lax(p);
  EXPECT_EQ(lax.update(hand_mb_input(), out), Status::Ok);
  // A singular step does not prevent the next good one (MB is stateless).
  MbInput<2, 2> bad = hand_mb_input();
  bad.J.setZero();
  EXPECT_EQ(lax.update(bad, out), Status::SingularJacobian);
  EXPECT_EQ(lax.update(hand_mb_input(), out), Status::Ok);
  EXPECT_TRUE(near(out.Q, Vector2d(-75.025, 9.7), 1e-13));
}

TEST(MbLaw, DynamicEqualsFixedOverARun) {
  MbLaw<3, 3> fixed(chapter_params<MbLaw<3, 3>>(3));
  MbLaw<> dyn(chapter_params<MbLaw<>>(3), 3);
  MbLaw<3, 3>::Input fin = fixed.make_input();
  MbLaw<3, 3>::Output fout;
  auto din = dyn.make_input();
  auto dout = dyn.make_output();
  for (int k = 0; k < 50; ++k) {
    fill_sample(fin, k);
    fill_sample(din, k);
    ASSERT_EQ(fixed.update(fin, fout), Status::Ok);
    ASSERT_EQ(dyn.update(din, dout), Status::Ok);
    ASSERT_TRUE(near(fout.Q, dout.Q, 1e-13)) << k;
    ASSERT_TRUE(near(fout.F, dout.F, 1e-13)) << k;
  }
}

TEST(MbLaw, JointsMustEqualTaskAxes) {
  EXPECT_THROWS_NAMING(MbLaw<>(chapter_params<MbLaw<>>(2), 3), "joints");
  EXPECT_THROWS_NAMING(MbLaw<>(chapter_params<MbLaw<>>(3), 2), "joints");
  EXPECT_NO_THROW(MbLaw<>(chapter_params<MbLaw<>>(3), 3));
}

// =============================================================================================
// The real-time boundary, for every law

TEST(AllLaws, NonFiniteInputGivesSafeOutputAndKeepsState) {
  expect_non_finite_inputs_are_harmless(TjLaw<2, 2>(chapter_params<TjLaw<2, 2>>(2)));
  expect_non_finite_inputs_are_harmless(MtjLaw<2, 2>(chapter_params<MtjLaw<2, 2>>(2)));
  expect_non_finite_inputs_are_harmless(TmtjLaw<2, 2>(chapter_params<TmtjLaw<2, 2>>(2)));
  expect_non_finite_inputs_are_harmless(MbLaw<2, 2>(chapter_params<MbLaw<2, 2>>(2)));
  expect_non_finite_inputs_are_harmless(TjLaw<>(chapter_params<TjLaw<>>(2), 3));
  expect_non_finite_inputs_are_harmless(MtjLaw<>(chapter_params<MtjLaw<>>(2), 3));
  expect_non_finite_inputs_are_harmless(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3));
  expect_non_finite_inputs_are_harmless(
      TmtjLaw<>(unfiltered(chapter_params<TmtjLaw<>>(3)), 3));
  MbLaw<>::Params mb = chapter_params<MbLaw<>>(3);
  mb.form = MbLaw<>::Form::joint_space;
  expect_non_finite_inputs_are_harmless(MbLaw<>(mb, 3));
}

template <class Law>
void expect_size_mismatches_are_harmless(const Law& proto) {
  const Eigen::Index m = proto.task_dim(), n = proto.joints();
  using In = typename Law::Input;
  const std::vector<std::pair<std::string, std::function<void(In&)>>> spoilers = {
      {"e too long", [m](In& x) { x.e.setZero(m + 1); }},
      {"e too short", [m](In& x) { x.e.setZero(m - 1); }},
      {"edot too long", [m](In& x) { x.edot.setOnes(m + 1); }},
      {"J one row more", [m, n](In& x) { x.J.setOnes(m + 1, n); }},
      {"J one column more", [m, n](In& x) { x.J.setOnes(m, n + 1); }},
      {"J transposed", [m, n](In& x) { x.J.setOnes(n, m); }},
  };
  for (const auto& [what, spoil] : spoilers) {
    if (what == "J transposed" && m == n) continue;
    expect_bad_sample_is_harmless(proto, spoil, Status::SizeMismatch, what);
  }
  if constexpr (requires(In x) { x.H; }) {
    const std::vector<std::pair<std::string, std::function<void(In&)>>> model = {
        {"H too big", [n](In& x) { x.H.setIdentity(n + 1, n + 1); }},
        {"H not square", [n](In& x) { x.H.setIdentity(n, n + 1); }},
        {"C too short", [n](In& x) { x.C.setZero(n - 1); }},
        {"jdot_qdot too long", [m](In& x) { x.jdot_qdot.setZero(m + 1); }},
        {"xddot_des too long", [m](In& x) { x.xddot_des.setZero(m + 1); }},
    };
    for (const auto& [what, spoil] : model)
      expect_bad_sample_is_harmless(proto, spoil, Status::SizeMismatch, what);
  }
  // A wrongly sized output.
  Law law = proto;
  auto in = law.make_input();
  fill_sample(in, 0);
  auto out = law.make_output();
  out.Q.setZero(n + 1);
  EXPECT_EQ(law.update(in, out), Status::SizeMismatch);
  out = law.make_output();
  out.Kt.setZero(m + 1);
  EXPECT_EQ(law.update(in, out), Status::SizeMismatch);
  out = law.make_output();
  EXPECT_EQ(law.update(in, out), Status::Ok);
}

TEST(AllLaws, DynamicSizeMismatch) {
  expect_size_mismatches_are_harmless(TjLaw<>(chapter_params<TjLaw<>>(2), 3));
  expect_size_mismatches_are_harmless(MtjLaw<>(chapter_params<MtjLaw<>>(2), 2));
  expect_size_mismatches_are_harmless(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3));
  expect_size_mismatches_are_harmless(TmtjLaw<>(chapter_params<TmtjLaw<>>(2), 3));
  expect_size_mismatches_are_harmless(MbLaw<>(chapter_params<MbLaw<>>(3), 3));
}

template <class Law>
void expect_overflow_is_harmless(const Law& proto) {
  using In = typename Law::Input;
  // e = 1e308: Kp e = 3e309 = inf.
  expect_bad_sample_is_harmless(proto, [](In& x) { x.e(0) = 1e308; }, Status::NonFiniteOutput,
                                "e = 1e308");
  expect_bad_sample_is_harmless(proto, [](In& x) { x.edot.setConstant(-1e308); },
                                Status::NonFiniteOutput, "edot = -1e308");
  // Kp e + Kd edot = inf - inf = NaN inside the law (for TMTJ: NaN raw gain into the filter).
  expect_bad_sample_is_harmless(
      proto,
      [](In& x) {
        x.e(0) = 1e308;
        x.edot(0) = -1e308;
      },
      Status::NonFiniteOutput, "inf - inf");
  if constexpr (!requires(In x) { x.H; }) {
    // F finite, Q = J^T F overflows: the law must not keep this step's F (or filter state).
    expect_bad_sample_is_harmless(
        proto,
        [](In& x) {
          x.edot.setConstant(0.5);
          x.J.setZero();
          x.J(0, 0) = 1e308;
        },
        Status::NonFiniteOutput, "J = 1e308");
  } else {
    // MB: a huge (finite) inertia times a large u overflows F.
    expect_bad_sample_is_harmless(
        proto,
        [](In& x) {
          x.H *= 1e300;
          x.e.setConstant(1e10);
        },
        Status::NonFiniteOutput, "H = 1e300");
  }
}

TEST(AllLaws, OverflowGivesNonFiniteOutputAndKeepsState) {
  expect_overflow_is_harmless(TjLaw<2, 2>(chapter_params<TjLaw<2, 2>>(2)));
  expect_overflow_is_harmless(MtjLaw<2, 2>(chapter_params<MtjLaw<2, 2>>(2)));
  expect_overflow_is_harmless(TmtjLaw<2, 2>(chapter_params<TmtjLaw<2, 2>>(2)));
  expect_overflow_is_harmless(TmtjLaw<>(unfiltered(chapter_params<TmtjLaw<>>(3)), 3));
  expect_overflow_is_harmless(TmtjLaw<>(chapter_params<TmtjLaw<>>(2), 3));
  expect_overflow_is_harmless(MbLaw<2, 2>(chapter_params<MbLaw<2, 2>>(2)));
  MbLaw<>::Params mb = chapter_params<MbLaw<>>(3);
  mb.form = MbLaw<>::Form::joint_space;
  expect_overflow_is_harmless(MbLaw<>(mb, 3));
}

TEST(TmtjLaw, OverflowRestoresTheFilterState) {
  // Explicitly: the filter registers after a NonFiniteOutput step are those before it.
  TmtjLaw<2, 2> law(chapter_params<TmtjLaw<2, 2>>(2));
  TmtjLaw<2, 2>::Input in = law.make_input();
  TmtjLaw<2, 2>::Output out;
  for (int k = 0; k < 10; ++k) {
    fill_sample(in, k);
    ASSERT_EQ(law.update(in, out), Status::Ok);
  }
  const auto z1 = law.filter().state().z1, z2 = law.filter().state().z2;
  const Vector2d f = law.stored_command();
  ASSERT_FALSE(z1.isZero(0.0));
  in.e(1) = 1e308;
  EXPECT_EQ(law.update(in, out), Status::NonFiniteOutput);
  EXPECT_TRUE(is_safe_output(out));
  EXPECT_TRUE(same(law.filter().state().z1, z1));
  EXPECT_TRUE(same(law.filter().state().z2, z2));
  EXPECT_TRUE(same(law.stored_command(), f));
}

// =============================================================================================
// Parameters

TEST(Params, GainsMustBeSymmetricPositiveDefinite) {
  auto tj = [](const Matrix2d& kp, const Matrix2d& kd) { return TjLaw<2, 2>(TjLaw<2, 2>::Params{kp, kd}); };
  const Matrix2d good_kp = 30.0 * Matrix2d::Identity(), good_kd = 60.0 * Matrix2d::Identity();
  EXPECT_NO_THROW(tj(good_kp, good_kd));
  const std::vector<Matrix2d> bad = {
      Vector2d(-30.0, 30.0).asDiagonal(),
      Vector2d(30.0, 0.0).asDiagonal(),                     // only semi-definite
      Matrix2d::Zero(),
      (Matrix2d() << 30.0, 1.0, 0.0, 30.0).finished(),     // not symmetric
      (Matrix2d() << 1.0, 2.0, 2.0, 1.0).finished(),       // symmetric, indefinite
      (Matrix2d() << kNaN, 0.0, 0.0, 30.0).finished(),
      (Matrix2d() << kInf, 0.0, 0.0, 30.0).finished(),
  };
  for (const Matrix2d& m : bad) {
    EXPECT_THROWS_NAMING(tj(m, good_kd), "kp");
    EXPECT_THROWS_NAMING(tj(good_kp, m), "kd");
    // The kd message must not blame kp.
    const std::string msg = invalid_argument_message([&] { (void)tj(good_kp, m); });
    EXPECT_EQ(msg.find("'kp'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("TjLaw"), std::string::npos) << msg;
  }
  // Every law checks its gains, and names itself.
  const Matrix2d neg = Vector2d(-30.0, 30.0).asDiagonal();
  {
    MtjLaw<2, 2>::Params p = chapter_params<MtjLaw<2, 2>>(2);
    p.kp = neg;
    EXPECT_THROWS_NAMING((MtjLaw<2, 2>(p)), "kp");
    const std::string law_msg = invalid_argument_message([&] { MtjLaw<2, 2>{p}; });
    EXPECT_NE(law_msg.find("MtjLaw"), std::string::npos) << law_msg;
    p = chapter_params<MtjLaw<2, 2>>(2);
    p.kd = neg;
    EXPECT_THROWS_NAMING((MtjLaw<2, 2>(p)), "kd");
  }
  {
    TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
    p.kp = neg;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "kp");
    const std::string law_msg = invalid_argument_message([&] { TmtjLaw<2, 2>{p}; });
    EXPECT_NE(law_msg.find("TmtjLaw"), std::string::npos) << law_msg;
    p = chapter_params<TmtjLaw<2, 2>>(2);
    p.kd = neg;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "kd");
  }
  {
    MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
    p.kp = neg;
    EXPECT_THROWS_NAMING((MbLaw<2, 2>(p)), "kp");
    const std::string law_msg = invalid_argument_message([&] { MbLaw<2, 2>{p}; });
    EXPECT_NE(law_msg.find("MbLaw"), std::string::npos) << law_msg;
    p = chapter_params<MbLaw<2, 2>>(2);
    p.kd = neg;
    EXPECT_THROWS_NAMING((MbLaw<2, 2>(p)), "kd");
  }
  // A symmetric, positive definite, non-diagonal gain is fine.
  EXPECT_NO_THROW(tj((Matrix2d() << 30.0, 5.0, 5.0, 30.0).finished(), good_kd));
}

TEST(Params, DynamicGainShapes) {
  TjLaw<>::Params p = chapter_params<TjLaw<>>(2);
  p.kd = 60.0 * MatrixXd::Identity(3, 3);  // kd 3x3 with kp 2x2
  EXPECT_THROWS_NAMING(TjLaw<>(p, 2), "kd");
  p = chapter_params<TjLaw<>>(2);
  p.kp = MatrixXd(2, 3);
  p.kp.setOnes();
  EXPECT_THROWS_NAMING(TjLaw<>(p, 2), "kp");
  p.kp = MatrixXd(0, 0);
  p.kd = MatrixXd(0, 0);
  EXPECT_THROWS_NAMING(TjLaw<>(p, 2), "kp");
}

TEST(Params, MtjThresholds) {
  using P = MtjLaw<>::Params;
  const P good = chapter_params<MtjLaw<>>(2);
  EXPECT_NO_THROW(MtjLaw<>(good, 2));
  const std::vector<VectorXd> bad = {Vector2d(0.0, 1.0), Vector2d(1.0, -1.0), Vector2d(kNaN, 1.0),
                                     Vector2d(1.0, kInf), Vector3d(1.0, 1.0, 1.0),
                                     VectorXd::Ones(1), VectorXd()};
  for (const VectorXd& v : bad) {
    P p = good;
    p.e_max = v;
    EXPECT_THROWS_NAMING(MtjLaw<>(p, 2), "e_max");
    p = good;
    p.edot_max = v;
    EXPECT_THROWS_NAMING(MtjLaw<>(p, 2), "edot_max");
    const std::string msg = invalid_argument_message([&] { MtjLaw<>{p, 2}; });
    EXPECT_EQ(msg.find("'e_max'"), std::string::npos) << msg;
  }
  // Fixed size: zero and negative entries.
  MtjLaw<2, 2>::Params pf = chapter_params<MtjLaw<2, 2>>(2);
  pf.e_max = Vector2d(1.0, 0.0);
  EXPECT_THROWS_NAMING((MtjLaw<2, 2>(pf)), "e_max");
  pf = chapter_params<MtjLaw<2, 2>>(2);
  pf.edot_max = Vector2d(-10.0, 10.0);
  EXPECT_THROWS_NAMING((MtjLaw<2, 2>(pf)), "edot_max");
}

TEST(Params, TmtjScalars) {
  using P = TmtjLaw<2, 2>::Params;
  const P good = chapter_params<TmtjLaw<2, 2>>(2);
  EXPECT_NO_THROW((TmtjLaw<2, 2>{good}));
  for (double r : {0.0, -1.5, kNaN, kInf}) {
    P p = good;
    p.r = r;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "r");
    p.filter = false;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "r");
  }
  for (double s : {0.0, -1.0, kNaN, kInf}) {
    P p = good;
    p.s = s;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "s");
  }
  for (double fc : {50.0, 60.0, 0.0, -5.0, kNaN}) {
    P p = good;
    p.cutoff_hz = fc;  // Nyquist at dt = 10 ms is 50 Hz
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "cutoff_hz");
    const std::string law_msg = invalid_argument_message([&] { TmtjLaw<2, 2>{p}; });
    EXPECT_NE(law_msg.find("TmtjLaw"), std::string::npos) << law_msg;
  }
  for (double dt : {0.0, -0.01, kNaN}) {
    P p = good;
    p.dt = dt;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "dt");
  }
  {
    // dt = 0.2 s puts the 5 Hz cutoff above Nyquist (2.5 Hz).
    P p = good;
    p.dt = 0.2;
    EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(p)), "cutoff_hz");
  }
  {
    // Documented: the filter parameters are used (and checked) only with the filter on.
    P p = good;
    p.filter = false;
    p.cutoff_hz = 60.0;
    p.dt = 0.0;
    EXPECT_NO_THROW((TmtjLaw<2, 2>{p}));
  }
  // Values outside Proposition 11.1 (s <= 1) are legal for the law itself.
  P p = good;
  p.s = 0.7;
  p.r = 0.1;
  EXPECT_NO_THROW((TmtjLaw<2, 2>{p}));
}

TEST(Params, TinyPositiveThresholdsAreRejectedOrWork) {
  // e_max = 1e-310 and r = 1e-310 are finite and > 0, so the checks accept them, but their
  // reciprocals overflow to inf, and an exactly zero error then gives 0 * inf = NaN in the
  // gain: every step with e_i = 0 (or u_i = 0 for TMTJ) would be NonFiniteOutput. Either the
  // constructor rejects such a value, or the law must work: mathematically |0| / 1e-310 = 0
  // and |0 / (1e-310 F_prev)| = 0.
  {
    MtjLaw<2, 2>::Params p = chapter_params<MtjLaw<2, 2>>(2);
    p.e_max = Vector2d(1e-310, 1.0);
    const std::string msg = invalid_argument_message([&] { MtjLaw<2, 2>{p}; });
    if (msg.find("'e_max'") == std::string::npos) {
      MtjLaw<2, 2> law(p);
      MtjLaw<2, 2>::Output out;
      // e_1 = 0: Kt_1 = exp(-(0 + 0.1 / 10)) = exp(-0.01).
      EXPECT_EQ(law.update(input_of(law, Vector2d(0.0, 0.1), Vector2d(0.1, 0.1), hand_J()), out),
                Status::Ok)
          << "accepted e_max = 1e-310 but cannot handle e = 0";
      EXPECT_NEAR(out.Kt(0), std::exp(-0.01), 1e-15);
    }
  }
  {
    TmtjLaw<2, 2>::Params p = chapter_params<TmtjLaw<2, 2>>(2);
    p.r = 1e-310;
    p.filter = false;
    const std::string msg = invalid_argument_message([&] { TmtjLaw<2, 2>{p}; });
    if (msg.find("'r'") == std::string::npos) {
      TmtjLaw<2, 2> law(p);
      TmtjLaw<2, 2>::Output out;
      ASSERT_EQ(law.update(input_of(law, kE1, kEdot1, hand_J()), out), Status::Ok);
      // u = 0 with F_prev != 0: ratio 0, Kt = exp(0) = 1, F = F_prev.
      EXPECT_EQ(law.update(input_of(law, Vector2d::Zero(), Vector2d::Zero(), hand_J()), out),
                Status::Ok)
          << "accepted r = 1e-310 but cannot handle u = 0";
      EXPECT_EQ(out.Kt(0), 1.0);
    }
  }
}

TEST(Params, MbMinRcond) {
  for (double v : {0.0, -1e-10, kNaN, kInf}) {
    MbLaw<2, 2>::Params p = chapter_params<MbLaw<2, 2>>(2);
    p.min_rcond = v;
    EXPECT_THROWS_NAMING((MbLaw<2, 2>(p)), "min_rcond");
  }
}

TEST(Params, Joints) {
  // Dynamic: joints >= 1 (and the default, N = Dynamic = -1, is not a joint count).
  EXPECT_THROWS_NAMING(TjLaw<>(chapter_params<TjLaw<>>(2), 0), "joints");
  EXPECT_THROWS_NAMING(TjLaw<>(chapter_params<TjLaw<>>(2), -3), "joints");
  EXPECT_THROWS_NAMING(TjLaw<>(chapter_params<TjLaw<>>(2)), "joints");
  EXPECT_THROWS_NAMING(MtjLaw<>(chapter_params<MtjLaw<>>(2), 0), "joints");
  EXPECT_THROWS_NAMING(TmtjLaw<>(chapter_params<TmtjLaw<>>(2), 0), "joints");
  EXPECT_THROWS_NAMING(MbLaw<>(chapter_params<MbLaw<>>(2), 0), "joints");
  // Fixed: exactly N.
  EXPECT_THROWS_NAMING((TjLaw<2, 2>(chapter_params<TjLaw<2, 2>>(2), 3)), "joints");
  EXPECT_THROWS_NAMING((MtjLaw<2, 2>(chapter_params<MtjLaw<2, 2>>(2), 1)), "joints");
  EXPECT_THROWS_NAMING((TmtjLaw<2, 2>(chapter_params<TmtjLaw<2, 2>>(2), 3)), "joints");
  EXPECT_THROWS_NAMING((MbLaw<2, 2>(chapter_params<MbLaw<2, 2>>(2), 3)), "joints");
  EXPECT_NO_THROW((TjLaw<2, 2>(chapter_params<TjLaw<2, 2>>(2), 2)));
}

TEST(Params, DiagonalGainHelper) {
  const Matrix2d g = diagonal_gain(Vector2d(30.0, 40.0));
  EXPECT_TRUE(same(g, (Matrix2d() << 30.0, 0.0, 0.0, 40.0).finished()));
  const MatrixXd gd = diagonal_gain(VectorXd::Constant(3, 60.0));
  EXPECT_TRUE(same(gd, (60.0 * MatrixXd::Identity(3, 3)).eval()));
}

// =============================================================================================
// Controller

TEST(Controller, LawNames) {
  static_assert(parse_law_kind("tmtj") == LawKind::tmtj);
  EXPECT_EQ(parse_law_kind("tj"), LawKind::tj);
  EXPECT_EQ(parse_law_kind("mtj"), LawKind::mtj);
  EXPECT_EQ(parse_law_kind("tmtj"), LawKind::tmtj);
  EXPECT_EQ(parse_law_kind("mb"), LawKind::mb);
  for (const char* bad : {"", "TMTJ", "tmtj ", "t", "tj2", "MB", "model_based"})
    EXPECT_FALSE(parse_law_kind(bad).has_value()) << "'" << bad << "'";
  for (LawKind k : {LawKind::tj, LawKind::mtj, LawKind::tmtj, LawKind::mb})
    EXPECT_EQ(parse_law_kind(to_string(k)), k);
  EXPECT_EQ(to_string(LawKind::tj), "tj");
  EXPECT_EQ(to_string(LawKind::mtj), "mtj");
  EXPECT_EQ(to_string(LawKind::tmtj), "tmtj");
  EXPECT_EQ(to_string(LawKind::mb), "mb");
  EXPECT_EQ(to_string(Status::Ok), "ok");
  EXPECT_EQ(to_string(Status::SizeMismatch), "size_mismatch");
  EXPECT_EQ(to_string(Status::NonFiniteInput), "non_finite_input");
  EXPECT_EQ(to_string(Status::SingularJacobian), "singular_jacobian");
  EXPECT_EQ(to_string(Status::NonFiniteOutput), "non_finite_output");
}

TEST(Controller, KindNameAndNeedsDynamics) {
  const Controller tj(TjLaw<>(chapter_params<TjLaw<>>(2), 3));
  const Controller mtj(MtjLaw<>(chapter_params<MtjLaw<>>(2), 2));
  const Controller tm(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3));
  const Controller mb(MbLaw<>(chapter_params<MbLaw<>>(3), 3));
  EXPECT_EQ(tj.kind(), LawKind::tj);
  EXPECT_EQ(mtj.kind(), LawKind::mtj);
  EXPECT_EQ(tm.kind(), LawKind::tmtj);
  EXPECT_EQ(mb.kind(), LawKind::mb);
  EXPECT_EQ(tj.name(), "tj");
  EXPECT_EQ(tm.name(), "tmtj");
  EXPECT_FALSE(tj.needs_dynamics());
  EXPECT_FALSE(mtj.needs_dynamics());
  EXPECT_FALSE(tm.needs_dynamics());
  EXPECT_TRUE(mb.needs_dynamics());
  EXPECT_EQ(tj.joints(), 3);
  EXPECT_EQ(tj.task_dim(), 2);
  const Controller::Input in = tj.make_input();
  EXPECT_EQ(in.e.size(), 2);
  EXPECT_EQ(in.edot.size(), 2);
  EXPECT_EQ(in.J.rows(), 2);
  EXPECT_EQ(in.J.cols(), 3);
  EXPECT_EQ(in.H.rows(), 3);
  EXPECT_EQ(in.C.size(), 3);
  EXPECT_EQ(in.xddot_des.size(), 2);
  EXPECT_EQ(in.jdot_qdot.size(), 2);
  const Controller::Output out = tj.make_output();
  EXPECT_EQ(out.Q.size(), 3);
  EXPECT_EQ(out.F.size(), 2);
  EXPECT_EQ(out.Kt.size(), 2);
}

/// Copies the controller's run-time-sized input into a law's own input (any sizes; the model
/// terms only when the law reads them).
template <typename In>
void copy_input(const Controller::Input& from, In& to) {
  to.e = from.e;
  to.edot = from.edot;
  to.J = from.J;
  if constexpr (requires { to.H; }) {
    to.xddot_des = from.xddot_des;
    to.H = from.H;
    to.C = from.C;
    to.jdot_qdot = from.jdot_qdot;
  }
}

/// Steps a Controller holding `proto` and `direct` side by side on the same samples (a bad
/// one, a reset): the controller's output must equal `direct`'s bit for bit. `direct` is the
/// law the controller really runs: `proto` itself, or its fixed-size twin for N = M = 2, 3.
template <class Proto, class Law>
void controller_equals_direct(const Proto& proto, Law direct) {
  Controller c{Proto(proto)};
  Controller::Input in = c.make_input();
  Controller::Output out = c.make_output();
  auto din = direct.make_input();
  auto dout = direct.make_output();
  for (int k = 0; k < 60; ++k) {
    fill_sample(in, k);
    copy_input(in, din);
    if (k == 20) {  // a bad sample goes through the same path
      in.e(0) = kNaN;
      din.e(0) = kNaN;
    }
    if (k == 40) {  // a reset too
      c.reset();
      direct.reset();
    }
    const Status sc = c.update(in, out);
    const Status sd = direct.update(din, dout);
    ASSERT_EQ(sc, sd) << k;
    ASSERT_EQ(sc, k == 20 ? Status::NonFiniteInput : Status::Ok) << k;
    ASSERT_TRUE(same(out.Q, dout.Q)) << k;
    ASSERT_TRUE(same(out.F, dout.F)) << k;
    ASSERT_TRUE(same(out.Kt, dout.Kt)) << k;
  }
}

template <class Law>
void controller_equals_direct(const Law& proto) {
  controller_equals_direct(proto, proto);
}

TEST(Controller, UpdateEqualsDirectUpdate) {
  // N != M and N = M = 4: the run-time-sized law itself.
  controller_equals_direct(TjLaw<>(chapter_params<TjLaw<>>(2), 3));
  controller_equals_direct(MtjLaw<>(chapter_params<MtjLaw<>>(4), 4));
  controller_equals_direct(TmtjLaw<>(chapter_params<TmtjLaw<>>(4), 4));
  controller_equals_direct(MbLaw<>(chapter_params<MbLaw<>>(4), 4));
  EXPECT_FALSE(Controller(TmtjLaw<>(chapter_params<TmtjLaw<>>(4), 4)).fixed_size());
  // N = M = 2, 3: the fixed-size twin, from the same parameters.
  controller_equals_direct(TjLaw<>(chapter_params<TjLaw<>>(2), 2), TjLaw<2, 2>(chapter_params<TjLaw<2, 2>>(2)));
  controller_equals_direct(MtjLaw<>(chapter_params<MtjLaw<>>(3), 3), MtjLaw<3, 3>(chapter_params<MtjLaw<3, 3>>(3)));
  controller_equals_direct(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3), TmtjLaw<3, 3>(chapter_params<TmtjLaw<3, 3>>(3)));
  controller_equals_direct(TmtjLaw<>(unfiltered(chapter_params<TmtjLaw<>>(2)), 2),
                           TmtjLaw<2, 2>(unfiltered(chapter_params<TmtjLaw<2, 2>>(2))));
  controller_equals_direct(MbLaw<>(chapter_params<MbLaw<>>(3), 3), MbLaw<3, 3>(chapter_params<MbLaw<3, 3>>(3)));
  EXPECT_TRUE(Controller(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3)).fixed_size());
}

// The fixed-size twin a Controller runs for N = M = 2, 3 computes what the run-time-sized law
// computes, up to rounding (Eigen's fixed- and dynamic-size kernels sum in different orders).
TEST(Controller, FixedSizeTwinMatchesTheDynamicLaw) {
  auto check = [](auto proto) {
    using Law = decltype(proto);
    Law direct = proto;
    Controller c{Law(proto)};
    ASSERT_TRUE(c.fixed_size());
    ASSERT_EQ(c.name(), Law::kName);
    Controller::Input in = c.make_input();
    Controller::Output out = c.make_output();
    auto din = direct.make_input();
    auto dout = direct.make_output();
    for (int k = 0; k < 60; ++k) {
      fill_sample(in, k);
      copy_input(in, din);
      ASSERT_EQ(c.update(in, out), direct.update(din, dout)) << k;
      const double scale = 1.0 + dout.Q.cwiseAbs().maxCoeff() + dout.F.cwiseAbs().maxCoeff();
      EXPECT_LE((out.Q - dout.Q).cwiseAbs().maxCoeff(), 1e-12 * scale) << Law::kName << " " << k;
      EXPECT_LE((out.F - dout.F).cwiseAbs().maxCoeff(), 1e-12 * scale) << Law::kName << " " << k;
      EXPECT_LE((out.Kt - dout.Kt).cwiseAbs().maxCoeff(), 1e-12) << Law::kName << " " << k;
      // MTJ and TMTJ store the F they returned; TJ and MB store nothing.
      if (c.kind() == LawKind::mtj || c.kind() == LawKind::tmtj)
        EXPECT_TRUE(same(c.stored_command(), out.F)) << k;
      else
        EXPECT_EQ(c.stored_command().size(), 0) << k;
    }
  };
  for (Eigen::Index n : {2, 3}) {
    check(TjLaw<>(chapter_params<TjLaw<>>(n), n));
    check(MtjLaw<>(chapter_params<MtjLaw<>>(n), n));
    check(TmtjLaw<>(chapter_params<TmtjLaw<>>(n), n));
    check(MbLaw<>(chapter_params<MbLaw<>>(n), n));
  }
}

// fixed<K>(): the held K x K law filled and stepped in place (the Simulation's path) gives
// the bits of update(in, out) on the same samples; other sizes have no fixed<K>().
TEST(Controller, FixedInPlaceEqualsUpdate) {
  auto check = [](auto proto, auto k_tag) {
    constexpr int K = decltype(k_tag)::value;
    using Law = decltype(proto);
    Controller c{Law(proto)}, in_place{Law(proto)};
    auto* held = in_place.fixed<K>();
    ASSERT_NE(held, nullptr);
    EXPECT_EQ(in_place.fixed<K == 2 ? 3 : 2>(), nullptr);
    Controller::Input in = c.make_input();
    Controller::Output out = c.make_output();
    for (int k = 0; k < 60; ++k) {
      fill_sample(in, k);
      if (k == 20) in.e(0) = kNaN;  // a bad sample: the same safe output
      copy_input(in, held->in);
      ASSERT_EQ(c.update(in, out), held->update()) << k;
      ASSERT_TRUE(same(out.Q, held->out.Q)) << Law::kName << " " << k;
      ASSERT_TRUE(same(out.F, held->out.F)) << Law::kName << " " << k;
      ASSERT_TRUE(same(out.Kt, held->out.Kt)) << Law::kName << " " << k;
    }
  };
  using Two = std::integral_constant<int, 2>;
  using Three = std::integral_constant<int, 3>;
  check(TjLaw<>(chapter_params<TjLaw<>>(2), 2), Two{});
  check(MtjLaw<>(chapter_params<MtjLaw<>>(3), 3), Three{});
  check(TmtjLaw<>(chapter_params<TmtjLaw<>>(2), 2), Two{});
  check(TmtjLaw<>(chapter_params<TmtjLaw<>>(3), 3), Three{});
  check(MbLaw<>(chapter_params<MbLaw<>>(2), 2), Two{});
  check(MbLaw<>(chapter_params<MbLaw<>>(3), 3), Three{});
  Controller dynamic(TmtjLaw<>(chapter_params<TmtjLaw<>>(4), 4));
  EXPECT_EQ(dynamic.fixed<2>(), nullptr);
  EXPECT_EQ(dynamic.fixed<3>(), nullptr);
}

TEST(Controller, MbMismatchedModelTermsThroughController) {
  Controller c(MbLaw<>(chapter_params<MbLaw<>>(2), 2));
  Controller::Input in = c.make_input();
  Controller::Output out = c.make_output();
  fill_sample(in, 0);
  ASSERT_EQ(c.update(in, out), Status::Ok);
  in.H.setIdentity(3, 3);
  EXPECT_EQ(c.update(in, out), Status::SizeMismatch);
  EXPECT_TRUE(is_safe_output(out));
  // The task laws ignore the model terms entirely.
  Controller t(TjLaw<>(chapter_params<TjLaw<>>(2), 2));
  in.H.setConstant(3, 3, kNaN);
  in.C.setConstant(5, kNaN);
  EXPECT_EQ(t.update(in, out), Status::Ok);
}

}  // namespace
}  // namespace tmtj
