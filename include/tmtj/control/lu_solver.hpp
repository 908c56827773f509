#pragma once
/// \file lu_solver.hpp
/// An LU factorisation of a square matrix with partial pivoting (Eigen::PartialPivLU) whose
/// every operation after construction is allocation-free, also for dynamic sizes:
///
///     P A = L U                      (factorise once per step:  compute(A))
///     x = A^-1 b,   X = A^-T B       (solve, solve_transposed)
///     rcond(A) ~ 1 / (|A|_1 |A^-1|_1) (rcond, Hager's estimate with Higham's refinement)
///
/// Why not Eigen's own calls: for Eigen::Dynamic sizes `lu.transpose().solve(B)` permutes
/// its result in place, which allocates a mask, and `lu.rcond()` builds its work vectors
/// on the heap (Eigen 3.4, PermutationMatrix.h and ConditionEstimator.h). Here the same
/// arithmetic runs on scratch reserved by the constructor:
///
///     A^T = U^T L^T P   =>   A^-T B = P^T (L^T)^-1 (U^T)^-1 B.
///
/// The condition estimate follows the algorithm of Eigen's rcond_invmatrix_L1_norm_estimate
/// (Hager 1984, Higham 1988): at most four steps of gradient ascent over the unit vectors
/// for a lower bound of |A^-1|_1, then the alternating-sign vector of Higham as a second
/// bound; so it needs at most 7 solves (O(N^2) each) and gives the same value as Eigen.

#include <Eigen/Core>
#include <Eigen/LU>

namespace tmtj {

template <int N = Eigen::Dynamic, typename Scalar = double>
class LuSolver {
 public:
  using Matrix = Eigen::Matrix<Scalar, N, N>;  ///< (N x N)
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (N x 1)

  /// Sizes the factors and the scratch for n x n matrices (n = N when fixed), factorising
  /// the identity so that a solve before the first compute() is defined.
  explicit LuSolver(Eigen::Index n = (N == Eigen::Dynamic ? 0 : N)) : n_(n) {
    lu_.compute(Matrix::Identity(n, n));
    tmp_.setZero(n, n);
    tmpv_.setZero(n);
    v_.setZero(n);
    w_.setZero(n);
    sign_.setZero(n);
    old_sign_.setZero(n);
  }

  Eigen::Index size() const noexcept { return n_; }

  /// Factorises A (n x n). Allocation-free.
  template <typename Derived>
  void compute(const Eigen::MatrixBase<Derived>& a) noexcept {
    lu_.compute(a);  // also keeps |A|_1, the largest column sum, for rcond()
  }

  /// x = A^-1 b. `b` and `x` must not alias.
  template <typename Rhs, typename Dst>
  void solve(const Eigen::MatrixBase<Rhs>& b, Eigen::MatrixBase<Dst>& x) const noexcept {
    x.derived() = lu_.solve(b);
  }

  /// X = A^-T B for a matrix or vector B (n x k, k <= n). `B` and `X` must not alias.
  template <typename Rhs, typename Dst>
  void solve_transposed(const Eigen::MatrixBase<Rhs>& b, Eigen::MatrixBase<Dst>& x) noexcept {
    if constexpr (Rhs::ColsAtCompileTime == 1) {
      transposed_steps(b, tmpv_, x);
    } else {
      auto t = tmp_.leftCols(b.cols());
      transposed_steps(b, t, x);
    }
  }

  /// Estimate of the reciprocal condition number in the 1-norm of the last factorised A;
  /// 0 when A is exactly singular, 1 for n = 1 (when A != 0). Allocation-free.
  Scalar rcond() noexcept {
    const Eigen::Index n = n_;
    if (n == 0) return Scalar(1);
    const Scalar norm1 = lu_.l1_norm();
    if (norm1 == Scalar(0)) return Scalar(0);
    if (n == 1) return Scalar(1);
    const Scalar inv_norm = inverse_norm1_estimate();
    if (!(inv_norm > Scalar(0))) return Scalar(0);
    return (Scalar(1) / inv_norm) / norm1;
  }

 private:
  // The smallest panel of Eigen's blocked triangular solver, max(mr, nr) with nr = 4 on every
  // target: a triangle up to this size is solved in one panel's scalar loop.
  static constexpr int kOnePanel = 4;

  // (U^T)^-1, then (L^T)^-1 in place, then P^T into x: never an in-place permutation.
  template <typename Rhs, typename Tmp, typename Dst>
  void transposed_steps(const Eigen::MatrixBase<Rhs>& b, Tmp&& t,
                        Eigen::MatrixBase<Dst>& x) const noexcept {
    const auto upper_t = lu_.matrixLU().template triangularView<Eigen::Upper>().transpose();
    const auto unit_lower_t = lu_.matrixLU().template triangularView<Eigen::UnitLower>().transpose();
    if constexpr (N == 2 && Rhs::ColsAtCompileTime != 1) {
      // Column by column at N = 2: Eigen unrolls a fixed-size triangular solve of a vector
      // but sends any matrix right-hand side to its blocked kernel (packing, panels), whose
      // overhead is most of MB's task-space step at N = 2 (law/mb/fixed/2: 190 -> 143 ns
      // in an A/B on the development VM). At N = 3 and 7 the same loop measured slower
      // (333 -> 426 ns, 1.47 -> 2.7 us): each unrolled column divides by every pivot where
      // the blocked kernel multiplies by their reciprocals, so larger N keep Eigen's kernel.
      for (Eigen::Index j = 0; j < b.cols(); ++j) {
        auto tj = t.col(j);
        tj = upper_t.solve(b.col(j));
        unit_lower_t.solveInPlace(tj);
      }
    } else if constexpr (N >= 3 && N <= kOnePanel && Rhs::ColsAtCompileTime != 1) {
      // At N = 3, 4 by hand, in the blocked kernel's own order: a triangle this small fits
      // one of its panels (TriangularSolverMatrix.h, which for every row takes the dot
      // product with the rows solved before it, from the first on, then subtracts it and
      // multiplies by the pivot's reciprocal). So the same bits, without the packing and
      // panel set-up that cost most of MB's task-space step at N = 3.
      // It skips only the kernel's products by the unit diagonal's 1 and subtractions of 0
      // (exact either way).
      const Matrix& lu = lu_.matrixLU();
      Scalar inv_pivot[N];
      for (Eigen::Index i = 0; i < N; ++i) inv_pivot[i] = Scalar(1) / lu(i, i);
      for (Eigen::Index j = 0; j < b.cols(); ++j) {
        // (U^T)^-1 forward, U^T(i, k) = U(k, i).
        for (Eigen::Index i = 0; i < N; ++i) {
          Scalar dot(0);
          for (Eigen::Index k = 0; k < i; ++k) dot += lu(k, i) * t(k, j);
          t(i, j) = (b(i, j) - dot) * inv_pivot[i];
        }
        // (L^T)^-1 backward, L^T(i, k) = L(k, i), unit diagonal (the last row stays).
        for (Eigen::Index i = N - 2; i >= 0; --i) {
          Scalar dot(0);
          for (Eigen::Index k = i + 1; k < N; ++k) dot += lu(k, i) * t(k, j);
          t(i, j) = t(i, j) - dot;
        }
      }
    } else {
      t = upper_t.solve(b);
      unit_lower_t.solveInPlace(t);
    }
    x.derived() = lu_.permutationP().transpose() * t;
  }

  // A lower bound of |A^-1|_1: the 1-norm of A^-1 v at the v found by gradient ascent.
  Scalar inverse_norm1_estimate() noexcept {
    const Eigen::Index n = n_;
    w_.setConstant(Scalar(1) / Scalar(static_cast<double>(n)));
    solve(w_, v_);
    Scalar bound = v_.template lpNorm<1>();
    Scalar old_bound = bound;
    Eigen::Index old_index = -1;
    for (int k = 0; k < 4; ++k) {
      for (Eigen::Index i = 0; i < n; ++i) sign_(i) = v_(i) < Scalar(0) ? Scalar(-1) : Scalar(1);
      if (k > 0 && sign_ == old_sign_) break;  // stagnated
      solve_transposed(sign_, v_);              // the super-gradient A^-T sign(v)
      Eigen::Index index = 0;
      v_.cwiseAbs().maxCoeff(&index);
      if (index == old_index) break;            // stagnated
      w_.setZero();
      w_(index) = Scalar(1);
      solve(w_, v_);                            // v = A^-1 e_index
      bound = v_.template lpNorm<1>();
      if (bound <= old_bound) break;            // no ascent
      old_sign_ = sign_;
      old_index = index;
      old_bound = bound;
    }
    // Higham's second bound from v_i = (-1)^i (1 + i / (n - 1)), robust to cancellation.
    Scalar sign(1);
    for (Eigen::Index i = 0; i < n; ++i) {
      w_(i) = sign * (Scalar(1) + Scalar(static_cast<double>(i)) / Scalar(static_cast<double>(n - 1)));
      sign = -sign;
    }
    solve(w_, v_);
    const Scalar alternate =
        (Scalar(2) * v_.template lpNorm<1>()) / (Scalar(3) * Scalar(static_cast<double>(n)));
    return bound < alternate ? alternate : bound;
  }

  // PartialPivLU computes |A|_1 in compute() for its own rcond(); this exposes it.
  struct Factors : Eigen::PartialPivLU<Matrix> {
    using Eigen::PartialPivLU<Matrix>::PartialPivLU;
    Scalar l1_norm() const noexcept { return this->m_l1_norm; }
  };

  Eigen::Index n_;
  Factors lu_;
  Matrix tmp_;      // (n x n) scratch of solve_transposed, matrix right-hand sides
  Vector tmpv_;     // (n x 1) scratch of solve_transposed, vector right-hand sides
  Vector v_;        // (n x 1) estimator work vectors
  Vector w_;
  Vector sign_;
  Vector old_sign_;
};

}  // namespace tmtj
