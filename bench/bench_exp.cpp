/// \file bench_exp.cpp
/// The switching gains' exp on its own (its own translation unit, so that it does not change
/// how GCC inlines the laws' benchmarks in bench_control.cpp):
///   exp/<chain|pool>/<eigen|array_exp>/<M>   exp of M lanes, Eigen's against the laws' own
///                                           (array_exp.hpp); ns per call

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "tmtj/control/array_exp.hpp"

namespace tmtj::bench {
namespace {

/// exp of M lanes, the switching gains' function: Eigen's own exp against detail::array_exp
/// (libmvec where the build found it, array_exp.hpp). `chain` feeds each result into the next
/// argument (latency, what TMTJ's F_prev chain pays); otherwise the arguments come from a pool
/// and the results are independent (throughput, what MTJ pays). ns per call.
template <int M, bool kChain, bool kEigen>
void bench_exp(benchmark::State& state) {
  using V = Eigen::Matrix<double, M, 1>;
  std::vector<V> pool(kPool);
  std::mt19937_64 rng(0xe4b);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  for (auto& v : pool)
    for (int i = 0; i < M; ++i) v(i) = u(rng);
  V y = pool[0];
  std::size_t k = 0;
  for (auto _ : state) {
    if constexpr (kChain) {
      // y = exp(-(y + 0.1)): stays in (0, 1), so every call sees an ordinary argument
      if constexpr (kEigen) y.array() = (-(y.array() + 0.1)).exp();
      else detail::array_exp(-(y.array() + 0.1), y);
    } else {
      if constexpr (kEigen) y.array() = (-pool[k].array()).exp();
      else detail::array_exp(-pool[k].array(), y);
      k = (k + 1) & (kPool - 1);
    }
    benchmark::DoNotOptimize(y);
  }
  state.counters["M"] = M;
  state.counters["libmvec"] =
      detail::array_exp_uses_libmvec<decltype(-pool[0].array()), V>() && !kEigen ? 1 : 0;
}

template <int M>
void register_exp() {
  const std::string m = "/" + std::to_string(M);
  benchmark::RegisterBenchmark(("exp/chain/eigen" + m).c_str(), bench_exp<M, true, true>);
  benchmark::RegisterBenchmark(("exp/chain/array_exp" + m).c_str(), bench_exp<M, true, false>);
  benchmark::RegisterBenchmark(("exp/pool/eigen" + m).c_str(), bench_exp<M, false, true>);
  benchmark::RegisterBenchmark(("exp/pool/array_exp" + m).c_str(), bench_exp<M, false, false>);
}

[[maybe_unused]] const bool registered = [] {
  register_exp<2>();
  register_exp<7>();
  return true;
}();

}  // namespace
}  // namespace tmtj::bench
