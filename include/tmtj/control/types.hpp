#pragma once
/// \file types.hpp
/// Eigen shapes shared by the control laws.
///
/// Every law is a template on the number of joints `N`, the number of task axes `M` and the
/// scalar type. `N` and `M` are either compile-time sizes (no heap at all, for an embedded
/// 1 kHz loop) or `Eigen::Dynamic` (sized once at construction, for scenario files).

#include <Eigen/Core>

/// On a law's update(): every call inside it (Eigen's assignment loops among them) is
/// inlined, so that no small fixed-size vector is passed through memory to an out-of-line
/// copy. GCC otherwise stops inlining in the larger steps (TMTJ at 7 axes). Empty where the
/// compiler has no such attribute.
#if defined(__GNUC__)
#define TMTJ_FLATTEN __attribute__((flatten))
#else
#define TMTJ_FLATTEN
#endif

namespace tmtj {

/// Marker for run-time sizes, Eigen's own.
inline constexpr int Dynamic = Eigen::Dynamic;

/// The shapes one law works with: `N` joints, `M` task axes.
template <int N, int M, typename Scalar = double>
struct LawShapes {
  using JointVector = Eigen::Matrix<Scalar, N, 1>;   ///< (N x 1) joint-space vector
  using TaskVector = Eigen::Matrix<Scalar, M, 1>;    ///< (M x 1) task-space vector
  using TaskMatrix = Eigen::Matrix<Scalar, M, M>;    ///< (M x M) task-space gain
  using JointMatrix = Eigen::Matrix<Scalar, N, N>;   ///< (N x N) joint-space matrix (H)
  using Jacobian = Eigen::Matrix<Scalar, M, N>;      ///< (M x N) task Jacobian dx/dq
};

}  // namespace tmtj
