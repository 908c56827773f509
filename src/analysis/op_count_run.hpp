#pragma once
/// \file op_count_run.hpp
/// Private to the op-count library (src/analysis/op_count*.cpp): how one steady-state
/// update() of a law is run with CountingScalar and its tally split into the law's
/// arithmetic, the guards and MB's condition estimate (include/tmtj/analysis/op_count.hpp
/// says what is counted).

#include <Eigen/Core>
#include <cstdint>
#include <utility>

#include "tmtj/analysis/op_count.hpp"
#include "tmtj/control/lu_solver.hpp"
#include "tmtj/control/mb.hpp"
#include "tmtj/control/mtj.hpp"
#include "tmtj/control/step_guard.hpp"
#include "tmtj/control/tj.hpp"
#include "tmtj/control/tmtj.hpp"

namespace tmtj::opcount::detail {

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

/// The law families counted, each in its own translation unit (op_count_<family>.cpp; MB's
/// sizes over three, see below): a family's 9 instantiations (N = 1..8 fixed, and dynamic)
/// with CountingScalar are the expensive part of the build, so they are compiled once, side
/// by side, and not in every file that counts.
enum class Family { tj, mtj, tmtj, mb };

constexpr Family family_of(CountedLaw l) noexcept {
  switch (l) {
    case CountedLaw::tj: return Family::tj;
    case CountedLaw::mtj: return Family::mtj;
    case CountedLaw::tmtj: return Family::tmtj;
    case CountedLaw::mb_task_space:
    case CountedLaw::mb_joint_space: return Family::mb;
  }
  return Family::tj;
}

/// One steady-state update() of `which` (of family F) at compile-time size NF (N = n rows;
/// NF = Eigen::Dynamic is the dynamic-size instantiation).
template <Family F, int NF>
LawOpCount count_sized(CountedLaw which, int n, GainPath g) {
  using CS = CountingScalar;
  constexpr int N = NF;  // Eigen::Dynamic or the fixed size
  constexpr Sizing s = N == Eigen::Dynamic ? Sizing::dynamic : Sizing::fixed;
  Lcg rng(static_cast<std::uint64_t>(n) * 7919 + static_cast<std::uint64_t>(which));
  const Mat<CS, N> kp = gain<CS, N>(n, 30.0, 1.0, g);
  const Mat<CS, N> kd = gain<CS, N>(n, 60.0, 2.0, g);
  const bool diagonal_path = n == 1 || g == GainPath::diagonal;
  if constexpr (F == Family::tj) {
    TjLaw<N, N, CS> law({kp, kd}, n);
    auto in = law.make_input();
    fill_task_input(in, n, rng);
    return run_count(law, in, which, g, s, n, diagonal_path);
  } else if constexpr (F == Family::mtj) {
    typename MtjLaw<N, N, CS>::Params p{kp, kd, Vec<CS, N>::Constant(n, 1.0),
                                        Vec<CS, N>::Constant(n, 10.0)};
    MtjLaw<N, N, CS> law(p, n);
    auto in = law.make_input();
    fill_task_input(in, n, rng);
    return run_count(law, in, which, g, s, n, diagonal_path);
  } else if constexpr (F == Family::tmtj) {
    typename TmtjLaw<N, N, CS>::Params p;
    p.kp = kp;
    p.kd = kd;  // r = s = 1.5, Butterworth 5 Hz at dt = 10 ms: the chapter's
    TmtjLaw<N, N, CS> law(p, n);
    auto in = law.make_input();
    fill_task_input(in, n, rng);
    return run_count(law, in, which, g, s, n, diagonal_path);
  } else {
    typename MbLaw<N, N, CS>::Params p;
    p.kp = kp;
    p.kd = kd;
    p.form = which == CountedLaw::mb_task_space ? MbLaw<N, N, CS>::Form::task_space
                                                : MbLaw<N, N, CS>::Form::joint_space;
    MbLaw<N, N, CS> law(p, n);
    auto in = law.make_input();
    fill_task_input(in, n, rng);
    fill_mb_terms(in, n, rng);
    return run_count(law, in, which, g, s, n, diagonal_path);
  }
}

template <Family F, int... Ns>
LawOpCount count_fixed(CountedLaw which, int n, GainPath g, std::integer_sequence<int, Ns...>) {
  LawOpCount r;
  ((n == Ns + 1 ? (void)(r = count_sized<F, Ns + 1>(which, n, g)) : (void)0), ...);
  return r;
}

/// count_law_ops() for the laws of family F, 1 <= n <= kMaxCountedN. Instantiated once per
/// family, in op_count_<family>.cpp (the extern declarations keep every other file from
/// instantiating it again).
template <Family F>
LawOpCount count_family(CountedLaw which, int n, GainPath g, Sizing s) {
  if (s == Sizing::dynamic) return count_sized<F, Eigen::Dynamic>(which, n, g);
  return count_fixed<F>(which, n, g, std::make_integer_sequence<int, kMaxCountedN>{});
}

extern template LawOpCount count_family<Family::tj>(CountedLaw, int, GainPath, Sizing);
extern template LawOpCount count_family<Family::mtj>(CountedLaw, int, GainPath, Sizing);
extern template LawOpCount count_family<Family::tmtj>(CountedLaw, int, GainPath, Sizing);
extern template LawOpCount count_family<Family::mb>(CountedLaw, int, GainPath, Sizing);

// MB's sizes, the heaviest instantiations (the LU and its solves, unrolled), are spread over
// three files so that no single file holds the build up: N = 1..5 in op_count_mb_n1to5.cpp,
// N = 6, 7 in op_count_mb_n6to7.cpp, N = 8 and dynamic with count_family in op_count_mb.cpp.
extern template LawOpCount count_sized<Family::mb, 1>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 2>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 3>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 4>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 5>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 6>(CountedLaw, int, GainPath);
extern template LawOpCount count_sized<Family::mb, 7>(CountedLaw, int, GainPath);

}  // namespace tmtj::opcount::detail
