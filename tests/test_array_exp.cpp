// detail::array_exp, the switching gains' exp (array_exp.hpp): against std::exp at every lane
// count the laws use and beyond, fixed against run-time sizes bit for bit, in place, and the
// special values a gain can meet (0, the underflow edge, -inf).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tmtj/control/array_exp.hpp"

namespace {

using Eigen::Dynamic;

// Distance in units in the last place between two finite doubles of the same sign.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double spacing = std::nextafter(std::max(std::abs(a), std::abs(b)),
                                        std::numeric_limits<double>::infinity()) -
                         std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) / spacing;
}

template <int M>
void check_size(std::mt19937_64& rng) {
  using Fixed = Eigen::Matrix<double, M, 1>;
  std::uniform_real_distribution<double> arg(-40.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    Fixed x;
    for (int i = 0; i < M; ++i) x(i) = arg(rng);
    Fixed y_fixed;
    tmtj::detail::array_exp(x.array(), y_fixed);
    Eigen::VectorXd xd = x, y_dyn(M);
    tmtj::detail::array_exp(xd.array(), y_dyn);
    for (int i = 0; i < M; ++i) {
      // glibc documents its vector exp as at most 4 ulp from the exact value; Eigen's is
      // within 1 ulp of std::exp here. Either way 4 ulp of std::exp bounds both.
      EXPECT_LE(ulps(y_fixed(i), std::exp(x(i))), 4.0) << "M = " << M << ", x = " << x(i);
      // The same sequence of calls for both size types, so the same bits.
      EXPECT_EQ(y_fixed(i), y_dyn(i)) << "M = " << M << ", lane " << i;
    }
  }
}

TEST(ArrayExp, WithinFourUlpOfStdExpAndFixedEqualsDynamicAtEverySize) {
  std::mt19937_64 rng(0xa77a);
  check_size<1>(rng);
  check_size<2>(rng);
  check_size<3>(rng);
  check_size<4>(rng);
  check_size<5>(rng);
  check_size<6>(rng);
  check_size<7>(rng);
  check_size<8>(rng);
  check_size<9>(rng);
}

TEST(ArrayExp, EvaluatesAnExpressionInPlace) {
  // TMTJ calls array_exp(-work.array(), work): each lane group is read before it is written.
  Eigen::Matrix<double, 7, 1> w;
  w << 0.0, 0.25, 1.0, 2.0, 3.5, 10.0, 0.125;
  const Eigen::Matrix<double, 7, 1> before = w;
  tmtj::detail::array_exp(-w.array(), w);
  for (int i = 0; i < 7; ++i) EXPECT_LE(ulps(w(i), std::exp(-before(i))), 4.0) << "lane " << i;
}

TEST(ArrayExp, SpecialValuesAGainCanMeet) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 5, 1> x;
  x << 0.0, -0.0, -745.2, -1e300, -inf;  // exp: 1, 1, the smallest subnormal's neighbourhood, 0, 0
  Eigen::Matrix<double, 5, 1> y;
  tmtj::detail::array_exp(x.array(), y);
  EXPECT_EQ(y(0), 1.0);
  EXPECT_EQ(y(1), 1.0);
  EXPECT_GE(y(2), 0.0);
  EXPECT_LE(y(2), 1e-320);
  EXPECT_EQ(y(3), 0.0);
  EXPECT_EQ(y(4), 0.0);
}

TEST(ArrayExp, TakesTheLibmvecPathWhereTheBuildFoundIt) {
  using V = Eigen::Matrix<double, 2, 1>;
  constexpr bool vec = tmtj::detail::array_exp_uses_libmvec<decltype(-V().array()), V>();
#if TMTJ_HAVE_LIBMVEC
  EXPECT_TRUE(vec);
#else
  EXPECT_FALSE(vec);
#endif
  // Never for a scalar type that is not double (the operation counter counts M exp calls).
  using F = Eigen::Matrix<float, 2, 1>;
  EXPECT_FALSE((tmtj::detail::array_exp_uses_libmvec<decltype(-F().array()), F>()));
}

#if defined(__x86_64__) && defined(__GLIBC__) && TMTJ_EXPECT_LIBMVEC
TEST(ArrayExp, TheBuildFoundLibmvecOnThisPlatform) {
  // Debian 12's glibc ships libmvec on x86-64; a CMake check that stopped finding it would
  // fall back to Eigen's slower exp without a word (tests/CMakeLists.txt defines
  // TMTJ_EXPECT_LIBMVEC from the TMTJ_USE_LIBMVEC option).
#if TMTJ_HAVE_LIBMVEC
  SUCCEED();
#else
  FAIL() << "TMTJ_USE_LIBMVEC is ON but CMake did not find glibc's libmvec";
#endif
}
#endif

}  // namespace
