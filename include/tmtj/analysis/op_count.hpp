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
/// The counting runs live in the `tmtj_op_count` library (src/analysis/op_count*.cpp): the
/// laws instantiated with CountingScalar for N = 1..8, fixed and dynamic, are the heaviest
/// code in the build, so they are compiled once, one file per law family (MB over three), and
/// linked by the `tmtj ops` command and the test. The tally type, the scalar and the closed forms below
/// stay header-only (the benchmarks use the closed forms without linking the library).

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tmtj/control/tmtj.hpp"  // TmtjLaw<>::kRegroupMaxAxes, in the closed form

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


inline constexpr CountedLaw kCountedLaws[] = {CountedLaw::tj, CountedLaw::mtj, CountedLaw::tmtj,
                                              CountedLaw::mb_task_space,
                                              CountedLaw::mb_joint_space};

/// Counts one steady-state update() of `law` with N = M = n (1 <= n <= 8; otherwise all
/// zero). A failed update() (not Status::Ok) gives -1 in every field of `total`.
LawOpCount count_law_ops(CountedLaw law, int n, GainPath gains, Sizing sizing);

/// Every law x sizing x gain path for N = 1..n_max.
std::vector<LawOpCount> count_all_law_ops(int n_max = kMaxCountedN);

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
//      blocks). A fixed 1 x 1 right-hand side is a vector: 1 div (non-unit) only. At fixed
//      N = 2 LuSolver solves the N columns as N vsolves instead (lu_solver.hpp).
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

/// LuSolver's own one-panel loop at 3 <= N <= 4 (lu_solver.hpp): the blocked kernel's
/// arithmetic without its products by a unit diagonal's 1 and its subtraction of the last
/// row's empty dot product; N right-hand sides.
inline void panel_solve(OpCounts& c, std::int64_t N, bool unit_diagonal) {
  const std::int64_t dots = N * (N - 1) / 2;  // one product and one addition each, per column
  c.mul += N * (dots + (unit_diagonal ? 0 : N));
  c.add += N * (dots + (unit_diagonal ? N - 1 : N));
  if (!unit_diagonal) c.div += N;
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
      // 1 div; 1 abs, 1 sqrt, 1 mul; and the range check's smallest and largest |F_prev|,
      // 2 abs: 2 mul, 1 sqrt, 3 abs more than the direct form.
      if (n <= TmtjLaw<>::kRegroupMaxAxes) {
        c.mul += 2 * N;
        c.sqrt += N;
        c.abs += 3 * N;
      }
      break;
    case CountedLaw::mb_task_space:
      detail::lu(c, N);
      c.add += N;  // u += xddot_des
      // W = J^-T H, Hhat = J^-T W^T: two solves with N right-hand sides, each U^T then L^T.
      for (int k = 0; k < 2; ++k) {
        if (sizing == Sizing::fixed && n == 1) {
          c.div += 1;
        } else if (sizing == Sizing::fixed && n == 2) {
          for (int col = 0; col < 2; ++col) detail::vsolve(c, N);  // column by column (LuSolver)
        } else if (sizing == Sizing::fixed && n <= 4) {
          detail::panel_solve(c, N, false);  // LuSolver's one-panel loop
          detail::panel_solve(c, N, true);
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


/// The Markdown tables and their explanations (counted live: nothing there is hard-coded but
/// the chapter's formulas and our closed forms, which tests/test_op_count.cpp checks).
std::string op_count_report();

}  // namespace tmtj::opcount

namespace tmtj {
using opcount::op_count_report;
}
