#pragma once
/// \file packet_split.hpp
/// Fixed-size vectors of odd size (7 task axes or joints) in 4-lane pieces: where a block is
/// split, and an assignment that writes it split. Used by the laws' steps so that each small
/// vector is written and read back in the same widths (a store the core can forward to the
/// next load) and in wide packets. noexcept, allocation-free; no effect at run-time sizes,
/// for other scalars, or where the build has no 4-lane packets.

#include <Eigen/Core>
#include <type_traits>

namespace tmtj::detail {

/// Where a contiguous fixed-size block of doubles is split so that its head fills whole
/// 4-lane packets: the head's length (the largest multiple of 4 below the size), or 0 to
/// leave the block whole. Eigen evaluates a fixed-size block in the largest packet that
/// divides its size, so a 7-vector or a 7 x 7 matrix runs 2 lanes at a time plus a scalar,
/// where 4 fit; split, the head (4 of 7, 48 of 49) runs in 4-lane (or wider) packets and
/// only the tail in narrow ones. Only odd sizes above 4 are split: an even size already
/// runs in packets with no scalar left over, and its split measured slower (bench/ law/tj/
/// fixed/6, the 6-vectors split 4 + 2: two horizontal sums where one did). Not split either:
/// builds without 4-lane packets, and other scalars (the operation counter's: a split
/// changes no count, but it has nothing to vectorise).
template <typename Derived>
constexpr int packet_split() noexcept {
  using Scalar = typename Derived::Scalar;
  constexpr int size = Derived::SizeAtCompileTime;
  if constexpr (!std::is_same_v<Scalar, double> || size == Eigen::Dynamic ||
                !(int(Derived::Flags) & Eigen::DirectAccessBit)) {
    return 0;
  } else {
    // Contiguous: one column, or columns stored back to back.
    if constexpr (Derived::InnerStrideAtCompileTime != 1 ||
                  (Derived::ColsAtCompileTime != 1 && Derived::RowsAtCompileTime != 1 &&
                   Derived::OuterStrideAtCompileTime != Derived::InnerSizeAtCompileTime)) {
      return 0;
    } else {
      constexpr int width = 4;
      constexpr int head = size / width * width;
      return (Eigen::internal::packet_traits<double>::size >= width && size > width && size % 2 == 1) ? head : 0;
    }
  }
}

/// dst = src (an array expression of dst's size), written as head and tail where
/// packet_split() splits dst, else in one assignment. Every vector a law's step writes and
/// reads back goes through it, so a vector is always stored in the pieces it is loaded in.
template <typename Dst, typename Src>
EIGEN_ALWAYS_INLINE void assign_split(Eigen::MatrixBase<Dst>& dst, const Eigen::ArrayBase<Src>& src) noexcept {
  constexpr int head = packet_split<Dst>();
  if constexpr (head > 0) {
    constexpr int tail = Dst::SizeAtCompileTime - head;
    dst.derived().array().template head<head>() = src.derived().template head<head>();
    dst.derived().array().template tail<tail>() = src.derived().template tail<tail>();
  } else {
    dst.derived().array() = src.derived();
  }
}

}  // namespace tmtj::detail
