#pragma once
/// \file step_guard.hpp
/// The checks at the real-time boundary that every law's `update()` runs first and last:
/// input shapes and finiteness on the way in, a finite command on the way out, and the
/// defined safe output (Q = 0, F = 0, Kt = 0) whenever either fails. noexcept, no allocation.

#include "tmtj/control/law_io.hpp"
#include "tmtj/control/packet_split.hpp"
#include "tmtj/control/status.hpp"

namespace tmtj::detail {

/// Whether every entry of `x` is finite: the same answer as Eigen's allFinite(), computed as
/// a vectorised reduction. x - x is exactly 0 for a finite entry and NaN for an infinite or
/// NaN one, so the sum is 0 exactly when every entry is finite (no overflow: every term is 0).
/// Eigen's allFinite() is !((x - x).hasNaN()), and hasNaN() runs all() coefficient by
/// coefficient with a branch each: 49 scalar compare-and-branch for a 7 x 7 J. Used for the
/// inputs; the outputs keep allFinite(): they were just written element by element, and a
/// vector load of them would wait for those stores (a failed store-to-load forwarding costs
/// more than the scalar checks for the law's few outputs).
template <typename Derived>
EIGEN_ALWAYS_INLINE bool all_finite(const Eigen::DenseBase<Derived>& x) noexcept {
  using Scalar = typename Derived::Scalar;
  constexpr int head = packet_split<Derived>();
  if constexpr (head > 0) {
    constexpr int size = Derived::SizeAtCompileTime;
    const Eigen::Map<const Eigen::Array<Scalar, head, 1>> h(x.derived().data());
    const Eigen::Map<const Eigen::Array<Scalar, size - head, 1>> t(x.derived().data() + head);
    return (h - h).sum() + (t - t).sum() == Scalar(0);
  } else {
    return (x.derived().array() - x.derived().array()).sum() == Scalar(0);
  }
}

/// Whether the output's fields have the law's sizes (always true for fixed sizes).
template <int N, int M, typename S>
bool output_sized(const LawOutput<N, M, S>& out, Eigen::Index n, Eigen::Index m) noexcept {
  return out.Q.size() == n && out.F.size() == m && out.Kt.size() == m;
}

/// Shapes and finiteness of the task input.
template <int N, int M, typename S>
EIGEN_ALWAYS_INLINE Status check_task_input(const TaskInput<N, M, S>& in, const LawOutput<N, M, S>& out,
                        Eigen::Index n, Eigen::Index m) noexcept {
  if constexpr (N == Eigen::Dynamic || M == Eigen::Dynamic) {
    if (in.e.size() != m || in.edot.size() != m || in.J.rows() != m || in.J.cols() != n ||
        !output_sized(out, n, m))
      return Status::SizeMismatch;
  }
  if (!all_finite(in.e) || !all_finite(in.edot) || !all_finite(in.J))
    return Status::NonFiniteInput;
  return Status::Ok;
}

/// Writes the defined safe output and passes the status through.
template <int N, int M, typename S>
Status safe_output(LawOutput<N, M, S>& out, Status why) noexcept {
  out.Q.setZero();
  out.F.setZero();
  out.Kt.setZero();
  return why;
}

/// Whether the command about to be returned is finite.
template <int N, int M, typename S>
bool output_finite(const LawOutput<N, M, S>& out) noexcept {
  return all_finite(out.Q) && all_finite(out.F);
}

/// The transpose-Jacobian laws' last step: Q = J^T F into `out.Q`, and whether Q and F are
/// finite (the same x - x sums as output_finite(), so the same arithmetic).
///
/// Each Q_j = J.col(j) . F is checked in a register as it is stored. Reading out.Q back as a
/// vector after it was written one scalar at a time cannot be served from the store buffer
/// (a store-to-load forwarding stall: about half of a TJ N = 2 step). For the laws' sizes the
/// column dots are also faster than Eigen's general matrix-vector kernel at run-time sizes.
template <int N, int M, typename S, typename JacobianT>
EIGEN_ALWAYS_INLINE bool write_transpose_command(const Eigen::MatrixBase<JacobianT>& J, LawOutput<N, M, S>& out) noexcept {
  const Eigen::Index n = J.cols();
  S q = J.col(0).dot(out.F);
  out.Q(0) = q;
  S acc = q - q;
  for (Eigen::Index j = 1; j < n; ++j) {
    q = J.col(j).dot(out.F);
    out.Q(j) = q;
    acc += q - q;
  }
  return acc == S(0) && all_finite(out.F);
}

}  // namespace tmtj::detail
