#pragma once
/// \file array_exp.hpp
/// y = exp(x) (x an array expression, y a vector): the switching gains of MTJ and TMTJ,
/// vectorised at the sizes where Eigen alone is not.
///
/// Eigen evaluates a fixed-size exp with full packets only when the size is a multiple of the
/// packet width; a 7-vector (56 bytes, not 16-byte aligned) gets a scalar glibc exp for its
/// unaligned head and its tail, several times the cost of a packet exp. With a fixed size
/// M > 4 that is not a multiple of 4 (5, 6, 7: a 7-DOF arm) the values are copied into a
/// zero-padded array of 4 ceil(M / 4), exponentiated as whole packets, and the first M copied
/// back: the same Eigen exp on every entry, the padding lanes discarded. (For M <= 3 the copy
/// costs more than it saves: bench/ law/mtj/fixed/2 and /3.) Dynamic sizes and
/// non-floating-point scalars (the operation counter) call Eigen's exp directly, so the
/// counted exp calls stay M. noexcept, allocation-free.

#include <Eigen/Core>
#include <type_traits>

namespace tmtj::detail {

template <typename X, typename Y>
void array_exp(const Eigen::ArrayBase<X>& x, Eigen::MatrixBase<Y>& y) noexcept {
  using Scalar = typename X::Scalar;
  constexpr int M = X::SizeAtCompileTime;
  if constexpr (M != Eigen::Dynamic && M > 4 && M % 4 != 0 && std::is_floating_point_v<Scalar>) {
    constexpr int P = (M + 3) / 4 * 4;
    Eigen::Array<Scalar, P, 1> padded = Eigen::Array<Scalar, P, 1>::Zero();
    padded.template head<M>() = x;
    padded = padded.exp();
    y.array() = padded.template head<M>();
  } else {
    y.array() = x.exp();
  }
}

}  // namespace tmtj::detail
