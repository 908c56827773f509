#pragma once
/// \file array_exp.hpp
/// y = exp(x) (x an array expression, y a vector): the switching gains of MTJ and TMTJ.
///
/// Where the build found glibc's vector math library (libmvec; CMake defines
/// TMTJ_HAVE_LIBMVEC=1 and links it, see CMakeLists.txt) a double-precision x is evaluated
/// lane group by lane group in registers and each group goes to libmvec's exp: groups of 4
/// (`_ZGVdN4v_exp`, the last one filled up with zeros) when the build targets AVX2, else
/// groups of 2 (`_ZGVbN2v_exp`, any x86-64; a last single lane as the low half of a call).
/// The same calls for a fixed and a run-time size, so both give the same bits for the same M.
/// glibc documents its vector functions as within 4 ulp (tests/test_array_exp.cpp checks
/// 4 ulp of std::exp at every lane count from 1 to 9); they are used because
///  - the result never goes through memory before the call: Eigen's exp of a 7-vector, or
///    of a copy padded to 8, reads back lanes just stored one or two at a time, which the
///    core cannot forward from its store buffer (the largest single stall of a 7-joint MTJ
///    step, perf annotate);
///  - libmvec's exp is table-driven without a division: its latency, the part of a TMTJ step
///    that no second controller can hide (bench/ law_x2), is well below that of Eigen's Pade
///    form (bench/ exp/chain/..., side by side with Eigen's).
/// Elsewhere, for non-floating-point scalars (the operation counter, whose M counted exp
/// calls must stay M) and for expressions without packet access, Eigen's exp is called
/// directly. noexcept, allocation-free.

#include <Eigen/Core>
#include <type_traits>

#if TMTJ_HAVE_LIBMVEC
#include <immintrin.h>

// glibc's libmvec, x86-64 vector function ABI (GLIBC_2.22): exp of each lane.
extern "C" __m128d _ZGVbN2v_exp(__m128d x) noexcept;
#if defined(__AVX2__)
extern "C" __m256d _ZGVdN4v_exp(__m256d x) noexcept;
#endif
#endif

namespace tmtj::detail {

/// Whether array_exp(x, y) takes the libmvec path for these types (tests and benches ask).
template <typename X, typename Y>
constexpr bool array_exp_uses_libmvec() noexcept {
#if TMTJ_HAVE_LIBMVEC
  return std::is_same_v<typename X::Scalar, double> &&
         bool(Eigen::internal::evaluator<X>::Flags & Eigen::PacketAccessBit) &&
         bool(Eigen::internal::evaluator<X>::Flags & Eigen::LinearAccessBit) &&
         bool(Y::Flags & Eigen::DirectAccessBit) && Y::InnerStrideAtCompileTime == 1;
#else
  return false;
#endif
}

template <typename X, typename Y>
EIGEN_ALWAYS_INLINE void array_exp(const Eigen::ArrayBase<X>& x, Eigen::MatrixBase<Y>& y) noexcept {
#if TMTJ_HAVE_LIBMVEC
  if constexpr (array_exp_uses_libmvec<X, Y>()) {
    // Reads x[i..i+w) before writing y[i..i+w), so y may be the vector x is formed from.
    const Eigen::internal::evaluator<X> ev(x.derived());
    double* out = y.derived().data();
    const Eigen::Index n = x.size();
    Eigen::Index i = 0;
#if defined(__AVX2__)
    for (; i + 4 <= n; i += 4)
      _mm256_storeu_pd(out + i, _ZGVdN4v_exp(ev.template packet<Eigen::Unaligned, __m256d>(i)));
    if (i < n) {  // 1 to 3 lanes left: one more 4-lane call, its unused lanes exp(0)
      const __m128d lo = n - i >= 2 ? ev.template packet<Eigen::Unaligned, __m128d>(i)
                                    : _mm_set_sd(ev.coeff(i));
      const __m128d hi = n - i == 3 ? _mm_set_sd(ev.coeff(i + 2)) : _mm_setzero_pd();
      const __m256d r = _ZGVdN4v_exp(_mm256_insertf128_pd(_mm256_castpd128_pd256(lo), hi, 1));
      const __m128d r_lo = _mm256_castpd256_pd128(r);
      if (n - i >= 2) _mm_storeu_pd(out + i, r_lo);
      else out[i] = _mm_cvtsd_f64(r_lo);
      if (n - i == 3) out[i + 2] = _mm_cvtsd_f64(_mm256_extractf128_pd(r, 1));
    }
#else
    for (; i + 2 <= n; i += 2)
      _mm_storeu_pd(out + i, _ZGVbN2v_exp(ev.template packet<Eigen::Unaligned, __m128d>(i)));
    if (i < n) out[i] = _mm_cvtsd_f64(_ZGVbN2v_exp(_mm_set_sd(ev.coeff(i))));
#endif
    return;
  }
#endif
  y.array() = x.exp();
}

}  // namespace tmtj::detail
