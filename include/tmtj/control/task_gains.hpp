#pragma once
/// \file task_gains.hpp
/// The proportional-derivative part every law shares: u = Kp e + Kd edot (eqs 11.6, 11.8).
///
/// Kp and Kd are (M x M) symmetric positive definite matrices, checked once at construction.
/// The chapter uses diagonal gains; when both are diagonal the step multiplies M entries each
/// instead of M^2 (see docs/performance.md), with the same result.

#include <string_view>

#include "tmtj/control/packet_split.hpp"
#include "tmtj/control/param_check.hpp"
#include "tmtj/control/types.hpp"

namespace tmtj {

template <int M = Dynamic, typename Scalar = double>
class TaskGains {
 public:
  using TaskVector = Eigen::Matrix<Scalar, M, 1>;
  using TaskMatrix = Eigen::Matrix<Scalar, M, M>;

  /// Validates Kp and Kd (size `task_dim`, symmetric positive definite). `law` names the law
  /// in error messages. Throws std::invalid_argument.
  TaskGains(const TaskMatrix& kp, const TaskMatrix& kd, std::string_view law)
      : kp_(kp), kd_(kd) {
    const Eigen::Index m = kp.rows();
    if constexpr (M == Dynamic) {
      if (m < 1) detail::throw_param(law, "kp", detail::format_matrix(kp), "an M x M matrix, M >= 1");
    }
    detail::require_spd(law, "kp", kp, m);
    detail::require_spd(law, "kd", kd, m);
    diagonal_ = is_diagonal(kp) && is_diagonal(kd);
    kp_diag_ = kp.diagonal();
    kd_diag_ = kd.diagonal();
  }

  /// Number of task axes M.
  Eigen::Index size() const noexcept { return kp_.rows(); }
  const TaskMatrix& kp() const noexcept { return kp_; }
  const TaskMatrix& kd() const noexcept { return kd_; }
  /// Whether both gains are diagonal (the cheaper path is taken).
  bool diagonal() const noexcept { return diagonal_; }

  /// u = Kp e + Kd edot, written into `u` (M x 1, already sized). Never allocates.
  template <typename E, typename Ed, typename U>
  void apply(const Eigen::MatrixBase<E>& e, const Eigen::MatrixBase<Ed>& edot,
             Eigen::MatrixBase<U>& u) const noexcept {
    if (diagonal_) {
      detail::assign_split(u, kp_diag_.array() * e.array() + kd_diag_.array() * edot.array());
    } else {
      u.noalias() = kp_ * e;
      u.noalias() += kd_ * edot;
    }
  }

 private:
  static bool is_diagonal(const TaskMatrix& a) {
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j)
        if (i != j && a(i, j) != Scalar(0)) return false;
    return true;
  }

  TaskMatrix kp_;
  TaskMatrix kd_;
  TaskVector kp_diag_;
  TaskVector kd_diag_;
  bool diagonal_ = false;
};

/// Diagonal gain matrix from its diagonal, for building Params: diag(30, 30).
template <typename Derived>
auto diagonal_gain(const Eigen::MatrixBase<Derived>& d) {
  using Scalar = typename Derived::Scalar;
  constexpr int M = Derived::SizeAtCompileTime;
  Eigen::Matrix<Scalar, M, M> g = Eigen::Matrix<Scalar, M, M>::Zero(d.size(), d.size());
  g.diagonal() = d;
  return g;
}

}  // namespace tmtj
