#pragma once
/// \file op_count.hpp
/// Table 11.1 reproduced by the code itself: the control laws instantiated with a scalar type
/// that counts the arithmetic it performs.
///
/// `CountingScalar` wraps a double and is a complete Eigen scalar (NumTraits below; its
/// math functions are found by argument-dependent lookup). Every operation on it bumps a
/// thread-local tally (`op_counter()`):
///
///  | field  | what is counted                                                            |
///  | ------ | -------------------------------------------------------------------------- |
///  | mul    | a * b, a *= b                                                              |
///  | add    | a + b, a - b, a += b, a -= b  (additions and subtractions)                 |
///  | div    | a / b, a /= b                                                              |
///  | exp    | exp(a)                                                                     |
///  | sqrt   | sqrt(a)                                                                    |
///  | pow    | pow(a, b)                                                                  |
///  | other  | any other transcendental call: log, log1p, expm1, sin, cos, tan, atan2,... |
///  | abs    | abs(a), fabs(a): a sign-bit clear, tallied but not a flop                  |
///  | neg    | -a: a sign flip, tallied but not a flop                                    |
///
/// Not counted: comparisons (==, <, ..., so also min / max / clipping and select), copies,
/// conversions from double (constants) and integer index arithmetic. `flops()` = mul + add
/// + div + exp + sqrt + pow + other (a transcendental call counts as one operation, as the
/// chapter does not count them at all; they are listed separately).
///
/// `count_law_ops()` runs one steady-state `update()` of a law (TJ, MTJ, TMTJ, MB in both
/// forms) with N = M joints / task axes, fixed-size or dynamic-size, with the chapter's
/// diagonal gains or with full (non-diagonal) gains, and splits the tally into the law's
/// arithmetic, the real-time guards (finiteness checks of the inputs and outputs) and, for
/// MB, the condition estimate of the LU factorisation (data-dependent, see below).
/// `expected_law_ops()` is our derived closed form of the law's part; tests/test_op_count.cpp
/// asserts the two agree for N = 1..8. `op_count_report()` renders the table beside the
/// chapter's formulas (what `tmtj ops` prints; also docs/op-counts.md).
///
/// Header-only on purpose: it needs no entry in the build files, and only the `tmtj ops`
/// command and the test include it.

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tmtj/control/lu_solver.hpp"
#include "tmtj/control/mb.hpp"
#include "tmtj/control/mtj.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/tj.hpp"
#include "tmtj/control/tmtj.hpp"

namespace tmtj::opcount {

/// A tally of arithmetic operations (see the file comment for what each field counts).
struct OpCounts {
  std::int64_t mul = 0;
  std::int64_t add = 0;
  std::int64_t div = 0;
  std::int64_t exp = 0;
  std::int64_t sqrt = 0;
  std::int64_t pow = 0;
  std::int64_t other = 0;
  std::int64_t abs = 0;
  std::int64_t neg = 0;

  /// Transcendental calls: exp + sqrt + pow + other.
  constexpr std::int64_t transcendental() const noexcept { return exp + sqrt + pow + other; }
  /// Floating-point operations: mul + add + div + transcendental calls (abs, neg excluded).
  constexpr std::int64_t flops() const noexcept { return mul + add + div + transcendental(); }

  constexpr OpCounts& operator+=(const OpCounts& o) noexcept {
    mul += o.mul; add += o.add; div += o.div; exp += o.exp; sqrt += o.sqrt; pow += o.pow;
    other += o.other; abs += o.abs; neg += o.neg;
    return *this;
  }
  constexpr OpCounts& operator-=(const OpCounts& o) noexcept {
    mul -= o.mul; add -= o.add; div -= o.div; exp -= o.exp; sqrt -= o.sqrt; pow -= o.pow;
    other -= o.other; abs -= o.abs; neg -= o.neg;
    return *this;
  }
  friend constexpr OpCounts operator+(OpCounts a, const OpCounts& b) noexcept { return a += b; }
  friend constexpr OpCounts operator-(OpCounts a, const OpCounts& b) noexcept { return a -= b; }
  friend constexpr bool operator==(const OpCounts&, const OpCounts&) noexcept = default;
};

/// The calling thread's tally. Reset it (`op_counter() = {}`) before the code to be counted.
inline OpCounts& op_counter() noexcept {
  thread_local OpCounts counts;
  return counts;
}

/// A double that counts the operations done on it. Implicitly constructible from double (a
/// constant; not counted), explicitly convertible back.
class CountingScalar {
 public:
  constexpr CountingScalar() noexcept = default;
  constexpr CountingScalar(double v) noexcept : v_(v) {}  // NOLINT: implicit on purpose
  constexpr explicit operator double() const noexcept { return v_; }
  constexpr double value() const noexcept { return v_; }

  CountingScalar& operator+=(const CountingScalar& o) noexcept { ++op_counter().add; v_ += o.v_; return *this; }
  CountingScalar& operator-=(const CountingScalar& o) noexcept { ++op_counter().add; v_ -= o.v_; return *this; }
  CountingScalar& operator*=(const CountingScalar& o) noexcept { ++op_counter().mul; v_ *= o.v_; return *this; }
  CountingScalar& operator/=(const CountingScalar& o) noexcept { ++op_counter().div; v_ /= o.v_; return *this; }

  friend CountingScalar operator+(CountingScalar a, const CountingScalar& b) noexcept { return a += b; }
  friend CountingScalar operator-(CountingScalar a, const CountingScalar& b) noexcept { return a -= b; }
  friend CountingScalar operator*(CountingScalar a, const CountingScalar& b) noexcept { return a *= b; }
  friend CountingScalar operator/(CountingScalar a, const CountingScalar& b) noexcept { return a /= b; }
  friend CountingScalar operator-(const CountingScalar& a) noexcept { ++op_counter().neg; return CountingScalar(-a.v_); }
  friend CountingScalar operator+(const CountingScalar& a) noexcept { return a; }

  friend constexpr bool operator==(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ == b.v_; }
  friend constexpr bool operator!=(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ != b.v_; }
  friend constexpr bool operator<(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ < b.v_; }
  friend constexpr bool operator<=(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ <= b.v_; }
  friend constexpr bool operator>(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ > b.v_; }
  friend constexpr bool operator>=(const CountingScalar& a, const CountingScalar& b) noexcept { return a.v_ >= b.v_; }

  // Math functions, found by argument-dependent lookup from Eigen's numext and the laws.
  friend CountingScalar abs(const CountingScalar& a) noexcept { ++op_counter().abs; return CountingScalar(std::abs(a.v_)); }
  friend CountingScalar fabs(const CountingScalar& a) noexcept { ++op_counter().abs; return CountingScalar(std::abs(a.v_)); }
  friend CountingScalar exp(const CountingScalar& a) noexcept { ++op_counter().exp; return CountingScalar(std::exp(a.v_)); }
  friend CountingScalar sqrt(const CountingScalar& a) noexcept { ++op_counter().sqrt; return CountingScalar(std::sqrt(a.v_)); }
  friend CountingScalar pow(const CountingScalar& a, const CountingScalar& b) noexcept { ++op_counter().pow; return CountingScalar(std::pow(a.v_, b.v_)); }
  friend CountingScalar log(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::log(a.v_)); }
  friend CountingScalar log1p(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::log1p(a.v_)); }
  friend CountingScalar expm1(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::expm1(a.v_)); }
  friend CountingScalar sin(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::sin(a.v_)); }
  friend CountingScalar cos(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::cos(a.v_)); }
  friend CountingScalar tan(const CountingScalar& a) noexcept { ++op_counter().other; return CountingScalar(std::tan(a.v_)); }
  friend CountingScalar atan2(const CountingScalar& a, const CountingScalar& b) noexcept { ++op_counter().other; return CountingScalar(std::atan2(a.v_, b.v_)); }
  friend constexpr bool isfinite(const CountingScalar& a) noexcept { return a.v_ - a.v_ == 0.0; }
  friend constexpr bool isnan(const CountingScalar& a) noexcept { return a.v_ != a.v_; }
  friend constexpr bool isinf(const CountingScalar& a) noexcept { return !isnan(a) && !isfinite(a); }

 private:
  double v_ = 0.0;
};

}  // namespace tmtj::opcount

namespace tmtj {
using opcount::CountingScalar;
}

namespace Eigen {
/// CountingScalar is a real, signed, non-integer scalar with double's limits and costs (so
/// Eigen makes the same unrolling choices as for double).
template <>
struct NumTraits<tmtj::opcount::CountingScalar> : GenericNumTraits<double> {
  using CS = tmtj::opcount::CountingScalar;
  using Real = CS;
  using NonInteger = CS;
  using Nested = CS;
  using Literal = CS;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static inline CS epsilon() { return CS(std::numeric_limits<double>::epsilon()); }
  static inline CS dummy_precision() { return CS(1e-12); }
  static inline CS highest() { return CS(std::numeric_limits<double>::max()); }
  static inline CS lowest() { return CS(std::numeric_limits<double>::lowest()); }
  static inline CS infinity() { return CS(std::numeric_limits<double>::infinity()); }
  static inline CS quiet_NaN() { return CS(std::numeric_limits<double>::quiet_NaN()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
  static inline int digits() { return std::numeric_limits<double>::digits; }
  static inline int min_exponent() { return std::numeric_limits<double>::min_exponent; }
  static inline int max_exponent() { return std::numeric_limits<double>::max_exponent; }
};
}  // namespace Eigen

namespace tmtj::opcount {

/// The laws that can be counted. MB in both of its forms (mb.hpp).
enum class CountedLaw { tj, mtj, tmtj, mb_task_space, mb_joint_space };
/// Diagonal Kp, Kd (the chapter's; the laws then take TaskGains' M-product path) or full
/// symmetric positive definite ones (M x M matrix-vector products, Table 11.1's assumption).
enum class GainPath { diagonal, full };
/// Fixed-size (Eigen::Matrix<.., N, N>) or dynamic-size (Eigen::Dynamic) instantiation.
enum class Sizing { fixed, dynamic };

inline constexpr int kMaxCountedN = 8;

constexpr std::string_view to_string(CountedLaw l) noexcept {
  switch (l) {
    case CountedLaw::tj: return "TJ";
    case CountedLaw::mtj: return "MTJ";
    case CountedLaw::tmtj: return "TMTJ";
    case CountedLaw::mb_task_space: return "MB (task space)";
    case CountedLaw::mb_joint_space: return "MB (joint space)";
  }
  return "?";
}
constexpr std::string_view to_string(GainPath g) noexcept {
  return g == GainPath::diagonal ? "diagonal gains" : "full gains";
}
constexpr std::string_view to_string(Sizing s) noexcept {
  return s == Sizing::fixed ? "fixed-size" : "dynamic-size";
}
constexpr bool is_mb(CountedLaw l) noexcept {
  return l == CountedLaw::mb_task_space || l == CountedLaw::mb_joint_space;
}

/// The tally of one steady-state update() and how it splits.
struct LawOpCount {
  CountedLaw law = CountedLaw::tj;
  int n = 0;  ///< N = M
  GainPath gains = GainPath::diagonal;
  Sizing sizing = Sizing::fixed;
  /// Whether the law actually took TaskGains' diagonal path (N = 1 "full" gains are diagonal).
  bool took_diagonal_path = false;
  OpCounts total;   ///< the whole update(), as executed
  OpCounts guards;  ///< of which: the finiteness checks of inputs and outputs
  OpCounts rcond;   ///< of which: MB's LU condition estimate (LuSolver::rcond), else 0
  /// The law's own arithmetic: total - guards - rcond.
  OpCounts law_ops() const noexcept { return total - guards - rcond; }
};

namespace detail {

/// Deterministic values in [-1, 1) (no <random>: counts must not depend on the library).
class Lcg {
 public:
  explicit Lcg(std::uint64_t seed) : s_(seed * 6364136223846793005ULL + 1442695040888963407ULL) {}
  double next() noexcept {
    s_ = s_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s_ >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }

 private:
  std::uint64_t s_;
};

template <typename S, int N>
using Mat = Eigen::Matrix<S, N, N>;
template <typename S, int N>
using Vec = Eigen::Matrix<S, N, 1>;

/// Kp (scale 30) and Kd (scale 60): diagonal, or full SPD (off-diagonal 1 resp. 2).
template <typename S, int N>
Mat<S, N> gain(Eigen::Index n, double diag, double off, GainPath g) {
  Mat<S, N> k(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) k(i, j) = S(i == j ? diag : (g == GainPath::full ? off : 0.0));
  return k;
}

/// Fills a task input: e, edot nonzero, J = 2 I + small random part (well conditioned).
template <typename In>
void fill_task_input(In& in, Eigen::Index n, Lcg& rng) {
  for (Eigen::Index i = 0; i < n; ++i) {
    in.e(i) = 0.1 * rng.next() + 0.05;
    in.edot(i) = 0.3 * rng.next() - 0.2;
    for (Eigen::Index j = 0; j < n; ++j) in.J(i, j) = (i == j ? 2.0 : 0.0) + 0.3 * rng.next();
  }
}

template <typename In>
void fill_mb_terms(In& in, Eigen::Index n, Lcg& rng) {
  // H = A A^T + n I (symmetric positive definite), computed in double.
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = rng.next();
  const Eigen::MatrixXd h = a * a.transpose() + static_cast<double>(n) * Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    in.xddot_des(i) = rng.next();
    in.C(i) = rng.next();
    in.jdot_qdot(i) = 0.5 * rng.next();
    for (Eigen::Index j = 0; j < n; ++j) in.H(i, j) = h(i, j);
  }
}

template <typename Law>
LawOpCount run_count(Law& law, typename Law::Input& in, CountedLaw which, GainPath g, Sizing s,
                     int n, bool diagonal_path) {
  typename Law::Output out = law.make_output();
  // Two warm-up steps: from the third on, F_prev is nonzero on every axis (steady state:
  // TMTJ's select then evaluates exp on every axis) and the filter state is nonzero.
  Lcg rng(1000 + static_cast<std::uint64_t>(n));
  for (int k = 0; k < 2; ++k) {
    (void)law.update(in, out);
    for (Eigen::Index i = 0; i < in.e.size(); ++i) {
      in.e(i) += 0.01 * rng.next();
      in.edot(i) += 0.01 * rng.next();
    }
  }
  LawOpCount r;
  r.law = which;
  r.n = n;
  r.gains = g;
  r.sizing = s;
  r.took_diagonal_path = diagonal_path;
  op_counter() = {};
  const Status st = law.update(in, out);
  r.total = op_counter();
  if (st != Status::Ok) r.total = OpCounts{-1, -1, -1, -1, -1, -1, -1, -1, -1};  // surfaced by the test

  // The guards alone, on the same (finite) data: check_task_input at the start of update(),
  // MB's own model-term check, and output_finite at the end.
  op_counter() = {};
  (void)tmtj::detail::check_task_input(in, out, n, n);
  if constexpr (requires { in.H; }) {
    (void)(tmtj::detail::all_finite(in.xddot_des) && tmtj::detail::all_finite(in.H) &&
           tmtj::detail::all_finite(in.C) && tmtj::detail::all_finite(in.jdot_qdot));
  }
  (void)tmtj::detail::output_finite(out);
  r.guards = op_counter();

  // MB: the LU condition estimate alone (its iteration count depends on J), on the same J.
  if constexpr (requires { in.H; }) {
    LuSolver<Law::Shapes::JointMatrix::RowsAtCompileTime, typename Law::Shapes::JointMatrix::Scalar> lu(n);
    lu.compute(in.J);
    op_counter() = {};
    (void)lu.rcond();
    r.rcond = op_counter();
  }
  op_counter() = {};
  return r;
}

template <typename CS, int NF>
LawOpCount count_sized(CountedLaw which, int n, GainPath g, Sizing s) {
  constexpr int N = NF;  // Eigen::Dynamic or the fixed size
  Lcg rng(static_cast<std::uint64_t>(n) * 7919 + static_cast<std::uint64_t>(which));
  const Mat<CS, N> kp = gain<CS, N>(n, 30.0, 1.0, g);
  const Mat<CS, N> kd = gain<CS, N>(n, 60.0, 2.0, g);
  switch (which) {
    case CountedLaw::tj: {
      TjLaw<N, N, CS> law({kp, kd}, n);
      auto in = law.make_input();
      fill_task_input(in, n, rng);
      return run_count(law, in, which, g, s, n, n == 1 || g == GainPath::diagonal);
    }
    case CountedLaw::mtj: {
      typename MtjLaw<N, N, CS>::Params p{kp, kd, Vec<CS, N>::Constant(n, 1.0),
                                                      Vec<CS, N>::Constant(n, 10.0)};
      MtjLaw<N, N, CS> law(p, n);
      auto in = law.make_input();
      fill_task_input(in, n, rng);
      return run_count(law, in, which, g, s, n, n == 1 || g == GainPath::diagonal);
    }
    case CountedLaw::tmtj: {
      typename TmtjLaw<N, N, CS>::Params p;
      p.kp = kp;
      p.kd = kd;  // r = s = 1.5, Butterworth 5 Hz at dt = 10 ms: the chapter's
      TmtjLaw<N, N, CS> law(p, n);
      auto in = law.make_input();
      fill_task_input(in, n, rng);
      return run_count(law, in, which, g, s, n, n == 1 || g == GainPath::diagonal);
    }
    case CountedLaw::mb_task_space:
    case CountedLaw::mb_joint_space: {
      typename MbLaw<N, N, CS>::Params p;
      p.kp = kp;
      p.kd = kd;
      p.form = which == CountedLaw::mb_task_space ? MbLaw<N, N, CS>::Form::task_space
                                                  : MbLaw<N, N, CS>::Form::joint_space;
      MbLaw<N, N, CS> law(p, n);
      auto in = law.make_input();
      fill_task_input(in, n, rng);
      fill_mb_terms(in, n, rng);
      return run_count(law, in, which, g, s, n, n == 1 || g == GainPath::diagonal);
    }
  }
  return {};
}

template <typename CS, int... Ns>
LawOpCount count_fixed(CountedLaw which, int n, GainPath g, std::integer_sequence<int, Ns...>) {
  LawOpCount r;
  ((n == Ns + 1 ? (void)(r = count_sized<CS, Ns + 1>(which, n, g, Sizing::fixed)) : (void)0), ...);
  return r;
}

}  // namespace detail

/// Counts one steady-state update() of `law` with N = M = n (1 <= n <= 8).
/// (A template only so that a file including this header pays for the 45 instantiations of
/// the laws with CountingScalar only when it calls it; call it as count_law_ops(...).)
template <typename CS = CountingScalar>
LawOpCount count_law_ops(CountedLaw law, int n, GainPath gains, Sizing sizing) {
  if (n < 1 || n > kMaxCountedN) return {};
  if (sizing == Sizing::dynamic) return detail::count_sized<CS, Eigen::Dynamic>(law, n, gains, sizing);
  return detail::count_fixed<CS>(law, n, gains, std::make_integer_sequence<int, kMaxCountedN>{});
}

inline constexpr CountedLaw kCountedLaws[] = {CountedLaw::tj, CountedLaw::mtj, CountedLaw::tmtj,
                                              CountedLaw::mb_task_space,
                                              CountedLaw::mb_joint_space};

/// Every law x gain path x sizing for N = 1..n_max.
template <typename CS = CountingScalar>
std::vector<LawOpCount> count_all_law_ops(int n_max = kMaxCountedN) {
  std::vector<LawOpCount> all;
  for (CountedLaw l : kCountedLaws)
    for (Sizing s : {Sizing::fixed, Sizing::dynamic})
      for (GainPath g : {GainPath::diagonal, GainPath::full})
        for (int n = 1; n <= n_max; ++n) all.push_back(count_law_ops<CS>(l, n, g, s));
  return all;
}

// ---------------------------------------------------------------------------------------------
// Our derived formulas (docs/op-counts.md derives each term).
//
// Building blocks, as Eigen 3.4 evaluates them for a scalar it cannot vectorise:
//  - matvec, y = A x (A: N x N) or y += A x / y -= A x:
//      fixed size N <= 7 (coefficient-based lazy product): N dot products of length N:
//        N^2 mul, N(N-1) add for '=', N^2 add for '+=' / '-='.
//      dynamic size, and fixed N = 8 (EIGEN_CACHEFRIENDLY_PRODUCT_THRESHOLD = 8: Eigen uses
//      its GEMV kernel): the kernel accumulates each row from zero (N^2 mul, N^2 add), then
//      y_i += alpha * acc_i (N mul, N add), and alpha is formed as alpha * 1 * 1 (2 mul):
//        N^2 + N + 2 mul, N^2 + N add (for '=', y is zeroed first, no arithmetic);
//      N = 1 at run time: Eigen's inner-product shortcut y += alpha * dot: 2 mul, 1 add.
//  - vsolve, x = LU \ b or LU^T \ b (two triangular solves, one with a unit diagonal):
//      N div, N(N-1) mul, N(N-1) add (fixed: unrolled; dynamic: triangular_solve_vector,
//      one panel for N <= 8).
//  - trsm, one triangular solve with N right-hand sides (triangular_solve_matrix): the
//      triangle is cut in panels of width 4 (max(mr, nr) of the scalar GEBP kernel); inside
//      a panel of width w every right-hand side costs w(w-1)/2 + w mul and as many add
//      (x_i = (b_i - sum) * (1 / d_i), the factor being 1 for a unit diagonal), and 1 / d_i
//      is formed once per row (w div, non-unit only); the L rows below the panel are
//      updated by GEBP: L N (w + 1) mul and add, plus 4 floor(N / 4) add when L is odd
//      (the kernel's single-row path sums two accumulators per column of its 4-column
//      blocks). A fixed 1 x 1 right-hand side is a vector: 1 div (non-unit) only.
//  - LU with partial pivoting (PartialPivLU, unblocked for N <= 16): column k = 0..N-1:
//      N - k abs (pivot search), N - k - 1 div, (N - k - 1)^2 mul and add (rank-1 update);
//      and the 1-norm kept for rcond(): N^2 abs, N(N-1) add.
namespace detail {

enum class Acc { assign, accumulate };

inline void matvec(OpCounts& c, std::int64_t N, bool gemv, Acc acc) {
  if (!gemv) {
    c.mul += N * N;
    c.add += acc == Acc::assign ? N * N - N : N * N;
  } else if (N == 1) {
    c.mul += 2;
    c.add += 1;
  } else {
    c.mul += N * N + N + 2;
    c.add += N * N + N;
  }
}

inline void vsolve(OpCounts& c, std::int64_t N) {
  c.div += N;
  c.mul += N * (N - 1);
  c.add += N * (N - 1);
}

inline void trsm(OpCounts& c, std::int64_t N, bool unit_diagonal) {
  for (std::int64_t k1 = 0; k1 < N; k1 += 4) {
    const std::int64_t w = N - k1 < 4 ? N - k1 : 4;
    const std::int64_t below = N - k1 - w;
    c.mul += N * (w * (w - 1) / 2 + w);
    c.add += N * (w * (w - 1) / 2 + w);
    if (!unit_diagonal) c.div += w;
    if (below > 0) {
      c.mul += below * N * (w + 1);
      c.add += below * N * (w + 1) + (below % 2 == 1 ? 4 * (N / 4) : 0);
    }
  }
}

inline void lu(OpCounts& c, std::int64_t N) {
  for (std::int64_t k = 0; k < N; ++k) {
    const std::int64_t r = N - k - 1;
    c.abs += N - k;
    c.div += r;
    c.mul += r * r;
    c.add += r * r;
  }
  c.abs += N * N;
  c.add += N * (N - 1);
}

}  // namespace detail

/// The guards of one update(). Inputs: detail::all_finite(x) sums x - x over the block (k
/// subtractions and k - 1 additions for k entries): e, edot (M each), J (M N); MB also
/// xddot_des, Jdot qdot (M each), H (N^2), C (N). Outputs: the same check on Q (N) and F (M).
inline OpCounts expected_guard_ops(CountedLaw law, int n) {
  const std::int64_t N = n;
  std::int64_t entries = 2 * N + N * N + 2 * N;  // e, edot, J; Q, F
  std::int64_t blocks = 5;
  if (is_mb(law)) {
    entries += 2 * N + N * N + N;  // xddot_des, jdot_qdot, H, C
    blocks += 4;
  }
  OpCounts c;
  c.add = 2 * entries - blocks;
  return c;
}

/// Our exact count of the law's own arithmetic (LawOpCount::law_ops()) for N = M = n,
/// 1 <= n <= 8, with Eigen 3.4's kernels (building blocks above).
inline OpCounts expected_law_ops(CountedLaw law, int n, GainPath gains, Sizing sizing) {
  using detail::Acc;
  const std::int64_t N = n;
  const bool full = gains == GainPath::full && n > 1;  // a 1 x 1 gain is always diagonal
  const bool gemv = sizing == Sizing::dynamic || n >= 8;
  OpCounts c;
  // u = Kp e + Kd edot: diagonal gains N products each and N additions (TaskGains' fast
  // path); full gains u = Kp e; u += Kd edot.
  if (full) {
    detail::matvec(c, N, gemv, Acc::assign);
    detail::matvec(c, N, gemv, Acc::accumulate);
  } else {
    c.mul += 2 * N;
    c.add += N;
  }
  switch (law) {
    case CountedLaw::tj:
      break;
    case CountedLaw::mtj:
      // Kt_ii = exp(-(|e_i| (1/emax_i) + |edot_i| (1/edotmax_i))): 2 abs, 2 mul, 1 add,
      // 1 neg, 1 exp per axis; F = u + Kt F_prev: 1 mul, 1 add per axis.
      c.abs += 2 * N;
      c.mul += 3 * N;
      c.add += 2 * N;
      c.neg += N;
      c.exp += N;
      break;
    case CountedLaw::tmtj:
      // Per axis: a = |u (1/r) / F_prev|: 1 mul, 1 div, 1 abs; a^1.5 = a sqrt(a): 1 sqrt,
      // 1 mul; k = exp(-a): 1 neg, 1 exp; Butterworth (DF-II transposed): 5 mul, 4 add;
      // clip to [0, 1]: comparisons only; F = u + Kt F_prev: 1 mul, 1 add.
      c.mul += 8 * N;
      c.div += N;
      c.abs += N;
      c.sqrt += N;
      c.neg += N;
      c.exp += N;
      c.add += 5 * N;
      // Up to TmtjLaw's kRegroupMaxAxes axes a^1.5 = (c^1.5 / F_prev^2) sqrt|F_prev|,
      // c = |u| (1/r): per axis 1 abs, 1 mul (c); 1 sqrt, 1 mul (c^1.5); 1 mul (F_prev^2),
      // 1 div; 1 abs, 1 sqrt, 1 mul: 2 mul, 1 sqrt, 1 abs more than the direct form.
      if (n <= TmtjLaw<>::kRegroupMaxAxes) {
        c.mul += 2 * N;
        c.sqrt += N;
        c.abs += N;
      }
      break;
    case CountedLaw::mb_task_space:
      detail::lu(c, N);
      c.add += N;  // u += xddot_des
      // W = J^-T H, Hhat = J^-T W^T: two solves with N right-hand sides, each U^T then L^T.
      for (int k = 0; k < 2; ++k) {
        if (sizing == Sizing::fixed && n == 1) {
          c.div += 1;
        } else {
          detail::trsm(c, N, false);
          detail::trsm(c, N, true);
        }
      }
      detail::vsolve(c, N);                        // J^-T C
      detail::matvec(c, N, gemv, Acc::accumulate);  // Chat -= Hhat Jdot qdot
      detail::matvec(c, N, gemv, Acc::accumulate);  // F = Chat; F += Hhat u
      detail::matvec(c, N, gemv, Acc::assign);      // Q = J^T F (Eigen's product)
      return c;
    case CountedLaw::mb_joint_space:
      detail::lu(c, N);
      c.add += 2 * N;                               // u += xddot_des; u -= Jdot qdot
      detail::vsolve(c, N);                         // J^-1 (u - Jdot qdot)
      detail::matvec(c, N, gemv, Acc::accumulate);  // Q = C; Q += H (...)
      detail::vsolve(c, N);                         // F = J^-T Q
      return c;                                     // no J^T F: Q is already there
  }
  // TJ, MTJ, TMTJ: Q = J^T F as N column dot products of length N at every size
  // (write_transpose_command in control/step_guard.hpp), not Eigen's product kernel.
  detail::matvec(c, N, false, Acc::assign);
  return c;
}

// ---------------------------------------------------------------------------------------------
// The chapter's formulas (Table 11.1 and the paragraph before it).

struct ChapterCount {
  std::int64_t mul = -1;  ///< -1: the chapter gives none
  std::int64_t add = -1;
};

/// TJ 3N^2 / 3N^2 - 2N; MTJ (text) 3N^2 + N + 2 / 3N^2 - N + 1; MB 2N^3 + 7N^2 / the printed
/// "2N + 5N^2 - 4N" (read as 2N^3 + 5N^2 - 4N); nothing for TMTJ.
inline ChapterCount chapter_count(CountedLaw law, int n) {
  const std::int64_t N = n;
  switch (law) {
    case CountedLaw::tj: return {3 * N * N, 3 * N * N - 2 * N};
    case CountedLaw::mtj: return {3 * N * N + N + 2, 3 * N * N - N + 1};
    case CountedLaw::tmtj: return {};
    case CountedLaw::mb_task_space:
    case CountedLaw::mb_joint_space: return {2 * N * N * N + 7 * N * N, 2 * N * N * N + 5 * N * N - 4 * N};
  }
  return {};
}
/// Table 11.1's own MTJ multiplication entry, 3N^2 + 2 (the text says 3N^2 + N + 2).
inline std::int64_t chapter_table_mtj_mul(int n) { return 3 * static_cast<std::int64_t>(n) * n + 2; }

// ---------------------------------------------------------------------------------------------
// The report (`tmtj ops`, docs/op-counts.md).

namespace detail {
inline std::string fmt_trans(const OpCounts& c) {
  std::string s;
  auto part = [&](std::int64_t v, const char* name) {
    if (v == 0) return;
    if (!s.empty()) s += " + ";
    s += std::to_string(v) + " " + name;
  };
  part(c.exp, "exp");
  part(c.sqrt, "sqrt");
  part(c.pow, "pow");
  part(c.other, "other");
  return s.empty() ? "0" : s;
}
inline std::string opt(std::int64_t v) { return v < 0 ? "-" : std::to_string(v); }
}  // namespace detail

/// The Markdown tables and their explanations (counted live: nothing here is hard-coded but
/// the chapter's formulas and our closed forms, which tests/test_op_count.cpp checks).
/// Call it as op_count_report() (a template only to defer the instantiations, see above).
template <typename CS = CountingScalar>
std::string op_count_report() {
  std::ostringstream os;
  os << "# Operation counts per control step: Table 11.1, counted\n\n"
        "Each law is instantiated with `CountingScalar` (include/tmtj/analysis/op_count.hpp), a\n"
        "double that counts every operation done on it, and one steady-state `update()` is run\n"
        "with N = M (the third step: F_prev is then nonzero on every axis, so TMTJ evaluates\n"
        "its exp on every axis). mul = products, add = additions and subtractions, div =\n"
        "divisions, trans. = transcendental calls (exp, sqrt, pow, ...; the chapter counts\n"
        "none). Not flops, listed apart: abs and negation (sign-bit operations). Not counted:\n"
        "comparisons (min / max, the clip to [0, 1], select).\n\n"
        "What a step includes: e, edot and J are inputs. Computing e = x_des - x (N sub) and\n"
        "edot = xdot_des - J qdot (N^2 mul, N^2 add) is the caller's work, not included, as in\n"
        "the chapter; MB's H, C and Jdot qdot come from the model, also not included. The\n"
        "real-time guards (finiteness checks of e, edot, J, MB's model terms, Q and F) and\n"
        "MB's LU condition estimate are counted and shown apart.\n\n";

  os << "## Our closed forms (law arithmetic, fixed-size, N <= 7)\n\n"
        "s2 = (N-1)N(2N-1)/6 = N^3/3 - N^2/2 + N/6 (the LU's rank-1 updates), s1 = N(N-1)/2.\n\n"
        "| law | gains | mul | add | div | trans. | abs, neg |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n"
        "| TJ | diagonal (chapter) | N^2 + 2N | N^2 | 0 | 0 | 0 |\n"
        "| TJ | full | 3N^2 | 3N^2 - 2N | 0 | 0 | 0 |\n"
        "| MTJ | diagonal (chapter) | N^2 + 5N | N^2 + 2N | 0 | N exp | 2N abs, N neg |\n"
        "| MTJ | full | 3N^2 + 3N | 3N^2 | 0 | N exp | 2N abs, N neg |\n"
        "| TMTJ, N >= 3 | diagonal (chapter) | N^2 + 10N | N^2 + 5N | N | N exp, N sqrt | N abs, N neg |\n"
        "| TMTJ, N >= 3 | full | 3N^2 + 8N | 3N^2 + 3N | N | N exp, N sqrt | N abs, N neg |\n"
        "| TMTJ, N <= 2 | diagonal (chapter) | N^2 + 12N | N^2 + 5N | N | N exp, 2N sqrt | 2N abs, N neg |\n"
        "| TMTJ, N <= 2 | full | 3N^2 + 10N | 3N^2 + 3N | N | N exp, 2N sqrt | 2N abs, N neg |\n"
        "| MB task space (2 <= N <= 4) | diagonal | 2N^3 + s2 + 6N^2 + N | 2N^3 + s2 + 7N^2 - N | s1 + 3N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB task space (2 <= N <= 4) | full | 2N^3 + s2 + 8N^2 - N | 2N^3 + s2 + 9N^2 - 3N | s1 + 3N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB joint space | diagonal | s2 + 3N^2 | s2 + 4N^2 | s1 + 2N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB joint space | full | s2 + 5N^2 - 2N | s2 + 6N^2 - 2N | s1 + 2N | 0 | N(N+1)/2 + N^2 abs |\n\n"
        "TJ, MTJ and TMTJ form J^T F as N column dot products at every size (step_guard.hpp's\n"
        "write_transpose_command). Outside those ranges the other products use Eigen's\n"
        "kernels: at N = 8 (and for every dynamic-size instantiation) Eigen switches\n"
        "matrix-vector products (full gains, MB) to its GEMV kernel (N^2 + N + 2 mul, N^2 + N\n"
        "add per product: it scales by alpha and accumulates onto the destination), and MB's\n"
        "solves with N right-hand sides are cut in\n"
        "panels of 4 with a GEBP update below each panel for N >= 5 (`expected_law_ops()` in\n"
        "op_count.hpp spells out every term; tests/test_op_count.cpp checks it for N = 1..8).\n"
        "Guards: the finiteness check of inputs and outputs sums x - x over each block (0\n"
        "exactly when all entries are finite; k sub + k - 1 add for k entries): 2N^2 + 8N - 5\n"
        "for TJ, MTJ, TMTJ (e, edot, J; Q, F) and 4N^2 + 14N - 9 for MB (also xddot_des,\n"
        "Jdot qdot, H, C). MB's condition estimate (rcond(), a few more triangular solves)\n"
        "depends on J.\n\n";

  os << "## Counted, fixed-size, N = 1..8, beside the chapter\n\n"
        "mul / add (div, transcendental) of the law's own arithmetic; `chapter` = Table 11.1\n"
        "(mul / add; a dash: no formula given).\n\n";
  auto cell = [](const OpCounts& c) {
    std::string s = std::to_string(c.mul) + " / " + std::to_string(c.add);
    if (c.div != 0 || c.transcendental() != 0)
      s += " (" + std::to_string(c.div) + " div, " + detail::fmt_trans(c) + ")";
    return s;
  };
  for (CountedLaw l : kCountedLaws) {
    os << "### " << to_string(l) << "\n\n"
       << "| N | diagonal gains (chapter's) | full gains | chapter | guards (add) |"
       << (is_mb(l) ? " rcond estimate (mul / add / div) |" : "") << "\n"
       << "| --- | --- | --- | --- | --- |" << (is_mb(l) ? " --- |" : "") << "\n";
    for (int n = 1; n <= kMaxCountedN; ++n) {
      const LawOpCount d = count_law_ops<CS>(l, n, GainPath::diagonal, Sizing::fixed);
      const LawOpCount f = count_law_ops<CS>(l, n, GainPath::full, Sizing::fixed);
      const ChapterCount ch = chapter_count(l, n);
      os << "| " << n << " | " << cell(d.law_ops()) << " | " << cell(f.law_ops()) << " | "
         << detail::opt(ch.mul) << " / " << detail::opt(ch.add);
      if (l == CountedLaw::mtj) os << " (table: " << chapter_table_mtj_mul(n) << " mul)";
      os << " | " << d.guards.add << " |";
      if (is_mb(l))
        os << " " << d.rcond.mul << " / " << d.rcond.add << " / " << d.rcond.div << " |";
      os << "\n";
    }
    os << "\n";
  }

  os << "## Dynamic-size instantiation (Eigen::Dynamic), counted, mul / add\n\n"
        "The same laws with run-time sizes: J^T F as at fixed sizes; the other matrix-vector\n"
        "products (full gains, MB) go through Eigen's GEMV kernel (above), a few more\n"
        "multiplications per product than the fixed-size types.\n\n"
        "| law, gains | N = 1 | 2 | 3 | 4 | 5 | 6 | 7 | 8 |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (CountedLaw l : kCountedLaws) {
    for (GainPath g : {GainPath::diagonal, GainPath::full}) {
      os << "| " << to_string(l) << ", " << (g == GainPath::diagonal ? "diagonal" : "full") << " |";
      for (int n = 1; n <= kMaxCountedN; ++n) {
        const OpCounts c = count_law_ops<CS>(l, n, g, Sizing::dynamic).law_ops();
        os << " " << c.mul << " / " << c.add << " |";
      }
      os << "\n";
    }
  }
  os << "\n## Why ours differ from the chapter's\n\n"
        "- TJ with full gains is exactly Table 11.1 (3N^2 / 3N^2 - 2N, fixed-size N <= 7): Kp e\n"
        "  and Kd edot are N^2 products each, J^T F another N^2. The chapter's own gains are\n"
        "  diagonal (diag(30, 30), diag(60, 60)); TaskGains then multiplies the diagonals only,\n"
        "  N^2 + 2N / N^2, which is what the chapter's experiments really need.\n"
        "- MTJ: the text says 3N^2 + N + 2 / 3N^2 - N + 1, Table 11.1 prints 3N^2 + 2 mul. Ours\n"
        "  (full gains) is 3N^2 + 3N / 3N^2 = TJ + Kt F_prev (N mul, N add) + the switching\n"
        "  gain, which costs 2 mul and 1 add per axis (|e_i| / emax_i + |edot_i| / edotmax_i,\n"
        "  as products with stored reciprocals). The chapter's +2 and +1 are one axis's worth:\n"
        "  counted N times they turn its formula into ours (3N^2 + N + 2N, 3N^2 - N + N). Its\n"
        "  N exp calls are not in the chapter's count.\n"
        "- TMTJ has no formula in the chapter (\"extremely low computational needs\"). Per axis\n"
        "  it adds to MTJ's structure the ratio u_i (1/r) / F_prev,i (1 mul, 1 div), the power\n"
        "  s = 1.5 as a sqrt(a) (1 sqrt + 1 mul, no pow) and the Butterworth filter of eq 11.23\n"
        "  (5 mul, 4 add): about 5N operations more than MTJ, still O(N^2) overall. At N <= 2\n"
        "  the power is regrouped as (c^1.5 / F_prev^2) sqrt|F_prev|, c = |u| / r, so that the\n"
        "  step's chain through F_prev loses a square root (tmtj.hpp): 2 mul, 1 sqrt and 1 abs\n"
        "  more per axis, bought for latency (docs/performance.md).\n"
        "- MB: the chapter assumes J^-1 and Jdot available symbolically (not counted) and forms\n"
        "  Hhat = J^-T H J^-1 by matrix products, 2N^3 of its 2N^3 + 7N^2. We never invert:\n"
        "  J is LU-factorised every step (s2 ~ N^3/3 multiply-adds, N(N-1)/2 div) and each\n"
        "  J^-1, J^-T is two triangular solves; Hhat is two solves with N right-hand sides\n"
        "  (2N^3 + 2N^2 multiply-adds: the chapter's 2N^3 again). So the task-space form costs\n"
        "  the chapter's MB plus the LU, about 2.3N^3. The joint-space form evaluates the same\n"
        "  law with vector solves only, s2 + 3N^2 mul, below the chapter's MB for every N >= 1.\n"
        "  Jdot qdot is an input from the model (the chapter's \"Jdot available\").\n"
        "- MB's additions are printed \"2N + 5N^2 - 4N\" in Table 11.1; read as 2N^3 + 5N^2 - 4N\n"
        "  (a lost exponent: 2N^3 multiplications in products come with about 2N^3 additions).\n"
        "- The guards and MB's rcond() are not in the chapter: they are what keeps a step from\n"
        "  ever returning a non-finite command or inverting a singular J.\n";
  return os.str();
}

}  // namespace tmtj::opcount

namespace tmtj {
using opcount::op_count_report;
}
