// LuSolver (include/tmtj/control/lu_solver.hpp): the allocation-free solves and condition
// estimate give what Eigen's own PartialPivLU calls give.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "fused_multiply_add.hpp"
#include "tmtj/control/lu_solver.hpp"

namespace {

using tmtj::LuSolver;

Eigen::MatrixXd random_matrix(Eigen::Index n, std::mt19937_64& rng, double diag) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = u(rng);
  a.diagonal().array() += diag;
  return a;
}

TEST(LuSolver, SolvesEqualEigenDynamic) {
  std::mt19937_64 rng(11);
  for (Eigen::Index n : {1, 2, 3, 5, 6, 7, 9, 16}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::MatrixXd a = random_matrix(n, rng, trial % 2 ? 0.0 : 2.0);
      const Eigen::MatrixXd b = random_matrix(n, rng, 0.0);
      const Eigen::VectorXd c = b.col(0);
      LuSolver<> lu(n);
      lu.compute(a);
      const Eigen::PartialPivLU<Eigen::MatrixXd> ref(a);

      Eigen::MatrixXd x(n, n);
      Eigen::VectorXd y(n), z(n);
      lu.solve_transposed(b, x);
      lu.solve_transposed(c, y);
      lu.solve(c, z);
      const double scale = 1.0 / ref.rcond();
      EXPECT_LE((a.transpose() * x - b).norm(), 1e-12 * scale * b.norm()) << "n = " << n;
      EXPECT_LE((a.transpose() * y - c).norm(), 1e-12 * scale * c.norm()) << "n = " << n;
      EXPECT_LE((a * z - c).norm(), 1e-12 * scale * c.norm()) << "n = " << n;
      // Same algorithm, same arithmetic order for the estimate: equal to rounding.
      EXPECT_NEAR(lu.rcond(), ref.rcond(), 1e-12 * ref.rcond()) << "n = " << n;
    }
  }
}

TEST(LuSolver, FixedSizeMatchesDynamic) {
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd a = random_matrix(6, rng, 1.0);
  const Eigen::MatrixXd b = random_matrix(6, rng, 0.0);
  LuSolver<6> fixed;
  LuSolver<> dyn(6);
  fixed.compute(Eigen::Matrix<double, 6, 6>(a));
  dyn.compute(a);
  Eigen::Matrix<double, 6, 6> xf;
  Eigen::MatrixXd xd(6, 6);
  fixed.solve_transposed(Eigen::Matrix<double, 6, 6>(b), xf);
  dyn.solve_transposed(b, xd);
  EXPECT_LE((Eigen::MatrixXd(xf) - xd).norm(), 1e-13 * xd.norm());
  EXPECT_NEAR(fixed.rcond(), dyn.rcond(), 1e-14);
}

// At N = 2 a matrix right-hand side is solved column by column (lu_solver.hpp): each
// column of X = A^-T B has the bits of the vector solve of that column, and X solves
// A^T X = B as Eigen's own factorisation does, over well and badly conditioned A.
TEST(LuSolver, TwoByTwoMatrixSolveIsItsColumnSolves) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix2d a = random_matrix(2, rng, trial % 2 ? 0.0 : 2.0);
    const Eigen::Matrix2d b = random_matrix(2, rng, 0.0);
    LuSolver<2> lu;
    lu.compute(a);
    Eigen::Matrix2d x;
    lu.solve_transposed(b, x);
    for (Eigen::Index j = 0; j < 2; ++j) {
      Eigen::Vector2d col;
      lu.solve_transposed(Eigen::Vector2d(b.col(j)), col);
      EXPECT_EQ(x(0, j), col(0)) << "trial " << trial << ", column " << j;
      EXPECT_EQ(x(1, j), col(1)) << "trial " << trial << ", column " << j;
    }
    const Eigen::PartialPivLU<Eigen::Matrix2d> ref(a);
    const Eigen::Matrix2d expected = ref.transpose().solve(b);
    EXPECT_LE((x - expected).norm(), 1e-13 * expected.norm() / ref.rcond()) << "trial " << trial;
    EXPECT_LE((a.transpose() * x - b).norm(), 1e-13 * b.norm() / ref.rcond()) << "trial " << trial;
  }
}

// At N = 3, 4 a matrix right-hand side is solved by a loop in the order of Eigen's blocked
// kernel for a triangle within one panel (lu_solver.hpp): the bits of Eigen's own
// `lu.transpose().solve(B)` on the same factors, over well and badly conditioned A, for
// square and narrower B. (Where the build contracts multiply-adds, the loop and Eigen's
// kernel are compiled apart and may fuse differently: within rounding then.)
template <int N>
void expect_blocked_kernels_bits() {
  std::mt19937_64 rng(41 + N);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix<double, N, N> a = random_matrix(N, rng, trial % 2 ? 0.0 : 2.0);
    const Eigen::Matrix<double, N, N> b = random_matrix(N, rng, 0.0);
    LuSolver<N> lu;
    lu.compute(a);
    const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>> ref(a);
    const Eigen::Matrix<double, N, N> expected = ref.transpose().solve(b);
    Eigen::Matrix<double, N, N> x;
    lu.solve_transposed(b, x);
    const double tol = tmtj::test::fused_or(1e-13) * expected.norm() / ref.rcond();
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index j = 0; j < N; ++j)
        ASSERT_LE(std::abs(x(i, j) - expected(i, j)), tol)
            << "N = " << N << ", trial " << trial << ", (" << i << ", " << j << ")";
    // Two columns of B: the leftCols(2) scratch, the same bits per column.
    const Eigen::Matrix<double, N, 2> b2 = b.template leftCols<2>();
    Eigen::Matrix<double, N, 2> x2;
    lu.solve_transposed(b2, x2);
    EXPECT_LE((x2 - x.template leftCols<2>()).cwiseAbs().maxCoeff(), tol) << "N = " << N;
    EXPECT_LE((a.transpose() * x - b).norm(), 1e-12 * b.norm() / ref.rcond()) << "N = " << N;
  }
}

TEST(LuSolver, ThreeAndFourByFourMatrixSolvesHaveTheBlockedKernelsBits) {
  expect_blocked_kernels_bits<3>();
  expect_blocked_kernels_bits<4>();
}

TEST(LuSolver, SingularAndDegenerate) {
  LuSolver<> lu(3);
  lu.compute(Eigen::MatrixXd::Zero(3, 3));
  EXPECT_EQ(lu.rcond(), 0.0);
  Eigen::MatrixXd rank2(3, 3);
  rank2 << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  lu.compute(rank2);
  EXPECT_LT(lu.rcond(), 1e-15);
  LuSolver<1> one;
  one.compute(Eigen::Matrix<double, 1, 1>(5.0));
  EXPECT_EQ(one.rcond(), 1.0);
  // Scale-free: 1e-6 J has the condition of J.
  Eigen::MatrixXd j(2, 2);
  j << 1, 2, 3, 4;
  LuSolver<> two(2);
  two.compute(j);
  const double r = two.rcond();
  two.compute(1e-6 * j);
  EXPECT_NEAR(two.rcond(), r, 1e-12 * r);
  EXPECT_NEAR(r, 1.0 / 21.0, 1e-12);  // |J|_1 = 6, |J^-1|_1 = 3.5: the estimate is exact
}

}  // namespace
