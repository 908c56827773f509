#pragma once
/// \file near.hpp
/// Elementwise comparison of two Eigen matrices for the tests, with the offending entry in the
/// failure message. With tol = 0 it is bit-for-bit equality (a NaN never equals anything).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace tmtj::test {

/// |a - b| <= tol * max(1, |b|) elementwise, and the same sizes.
template <class A, class B>
testing::AssertionResult near(const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b,
                              double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs "
                                       << b.rows() << "x" << b.cols();
  }
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double x = a(i, j), y = b(i, j);
      if (!(std::abs(x - y) <= tol * std::max(1.0, std::abs(y)))) {
        std::ostringstream os;
        os.precision(17);
        os << "entry (" << i << ", " << j << "): " << x << " vs " << y << " (tol " << tol << ")";
        return testing::AssertionFailure() << os.str();
      }
    }
  }
  return testing::AssertionSuccess();
}

}  // namespace tmtj::test
