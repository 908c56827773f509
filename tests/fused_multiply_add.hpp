#pragma once
/// \file fused_multiply_add.hpp
/// Whether this build may fuse a * b + c into one rounding.
///
/// GCC and Clang contract a * b + c into a fused multiply-add wherever the target has one
/// (x86-64 with -mfma, so -march=native on any recent x86 core; AArch64 always). Two code
/// paths that run the same operations in the same order then round differently when the
/// compiler fused a product in one and not in the other, for instance because one of them was
/// inlined into a larger function. Tests that compare two such paths bit for bit hold only
/// without contraction; with it they compare within a stated tolerance instead.
///
/// The release and sanitizer builds of scripts/test.sh have no FMA (plain x86-64), so they
/// keep the bit-for-bit checks; its native stage (-march=native) runs the same tests with
/// contraction on, and there the tolerances below apply.

namespace tmtj::test {

#if defined(__FMA__) || defined(__FP_FAST_FMA) || defined(__aarch64__)
inline constexpr bool kFusedMultiplyAdd = true;
#else
inline constexpr bool kFusedMultiplyAdd = false;
#endif

/// A comparison's tolerance: `fused` where the build may contract, `otherwise` (by default 0:
/// bit for bit) where it may not.
constexpr double fused_or(double fused, double otherwise = 0.0) {
  return kFusedMultiplyAdd ? fused : otherwise;
}

}  // namespace tmtj::test
