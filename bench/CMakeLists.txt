# The Google Benchmark suite (issue 4). Built by the "bench" preset (Release, -O3
# -march=native); run and documented by scripts/bench.sh, never by the tests.
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

add_executable(tmtj_bench
  bench_main.cpp
  bench_control.cpp
  bench_exp.cpp
  bench_model.cpp
  bench_sim.cpp
)
target_link_libraries(tmtj_bench PRIVATE tmtj::tmtj benchmark::benchmark Threads::Threads
  tmtj_warnings)

# What the binary was built with, recorded in the benchmark context (and so in the JSON).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _tmtj_bench_type)
set(_tmtj_bench_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_tmtj_bench_type}}")
string(STRIP "${_tmtj_bench_flags}" _tmtj_bench_flags)
target_compile_definitions(tmtj_bench PRIVATE
  TMTJ_BENCH_CXX_FLAGS="${_tmtj_bench_flags}"
  TMTJ_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  TMTJ_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# GCC with -march=native on this AVX-512 machine reports diagnostics that are false positives
# and that -Werror turns into a failed build of the core library (only the bench preset uses
# -march=native, so only this build silences them, for the library and the benchmarks; the
# other presets keep every warning):
#  - -Warray-bounds in Eigen's packet paths for small fixed-size objects, in code the size
#    rules out (GCC PR 106247, Eigen issue 2506; GCC 12 and later);
#  - -W(maybe-)uninitialized on '__Y' inside GCC's own avx512fintrin.h
#    (_mm512_undefined_*: GCC PR 105593, fixed in GCC 12.3).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS_RELEASE MATCHES "-march=native")
  set(_tmtj_bench_nowarn -Wno-array-bounds)
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    list(APPEND _tmtj_bench_nowarn -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
  target_compile_options(tmtj PRIVATE ${_tmtj_bench_nowarn})
  target_compile_options(tmtj_bench PRIVATE ${_tmtj_bench_nowarn})
endif()

# The MuJoCo backend (issue 5): only when tmtj_mujoco is built.
if(TARGET tmtj_mujoco)
  target_sources(tmtj_bench PRIVATE bench_mujoco.cpp)
  target_link_libraries(tmtj_bench PRIVATE tmtj_mujoco)
  target_compile_definitions(tmtj_bench PRIVATE TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
