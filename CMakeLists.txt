cmake_minimum_required(VERSION 3.25)
project(tmtj VERSION 0.1.0
  DESCRIPTION "Transpose Jacobian family of control laws (TJ, MTJ, TMTJ) and model-based control"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TMTJ_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(TMTJ_BUILD_APPS "Build the tmtj command-line tool" ON)
option(TMTJ_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(TMTJ_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(TMTJ_WERROR "Treat warnings as errors" OFF)
option(TMTJ_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(cmake/TmtjWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(cmake/TmtjMujoco.cmake)

if(TMTJ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------------------------
# tmtj: the core library (control laws, robot models, simulator, metrics). Depends on Eigen only.
add_library(tmtj
  src/control/tuning.cpp
  src/model/model.cpp
  src/model/planar_arm.cpp
  src/model/mobile_arm.cpp
  src/sim/trajectory.cpp
  src/sim/sim_log.cpp
  src/sim/plant.cpp
  src/sim/simulator.cpp
  src/analysis/metrics.cpp
  src/analysis/claims.cpp
)
add_library(tmtj::tmtj ALIAS tmtj)
target_include_directories(tmtj PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tmtj PUBLIC Eigen3::Eigen PRIVATE tmtj_warnings)
target_compile_features(tmtj PUBLIC cxx_std_20)

# glibc's vector math library (libmvec) for the switching gains' exp (array_exp.hpp): used
# when this toolchain links it and declares the x86-64 vector ABI; Eigen's exp otherwise.
option(TMTJ_USE_LIBMVEC "Use glibc's libmvec exp for MTJ/TMTJ where available" ON)
if(TMTJ_USE_LIBMVEC)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LIBRARIES mvec)
  check_cxx_source_compiles([=[
    #include <immintrin.h>
    extern "C" __m128d _ZGVbN2v_exp(__m128d);
    int main() { return _mm_cvtsd_f64(_ZGVbN2v_exp(_mm_set_sd(0.0))) == 1.0 ? 0 : 1; }
  ]=] TMTJ_LIBMVEC_LINKS)
  unset(CMAKE_REQUIRED_LIBRARIES)
  if(TMTJ_LIBMVEC_LINKS)
    target_link_libraries(tmtj PUBLIC mvec)
    target_compile_definitions(tmtj PUBLIC TMTJ_HAVE_LIBMVEC=1)
  endif()
endif()
set_target_properties(tmtj PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---------------------------------------------------------------------------------------------
# tmtj_io: the top floor's library — scenario files, experiments, CSV/JSON, figures, reports.
# Nothing in tmtj includes it.
if(TMTJ_BUILD_APPS OR TMTJ_BUILD_TESTS OR TMTJ_BUILD_FUZZ)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_library(tmtj_io STATIC
    src/io/scenario.cpp
    src/io/scenario_schema.cpp
    src/io/experiment.cpp
    src/io/csv.cpp
    src/io/summary_json.cpp
    src/io/plot.cpp
    src/io/report.cpp
    src/io/output_dir.cpp
  )
  target_link_libraries(tmtj_io PUBLIC tmtj::tmtj yaml-cpp nlohmann_json::nlohmann_json
    PRIVATE tmtj_warnings)
  # robot.kind mjcf and sim.plant mujoco: only with the MuJoCo backend (else a clear error).
  if(TARGET tmtj_mujoco)
    target_link_libraries(tmtj_io PUBLIC tmtj_mujoco)
    target_compile_definitions(tmtj_io PRIVATE TMTJ_HAVE_MUJOCO=1)
  endif()
endif()

# Table 11.1 counted (include/tmtj/analysis/op_count.hpp): the laws instantiated with the
# counting scalar, one file per law family (MB, the heaviest, over three) so that they compile
# side by side. Linked by `tmtj ops` and test_op_count, not part of the embedded library.
if(TMTJ_BUILD_APPS OR TMTJ_BUILD_TESTS)
  add_library(tmtj_op_count STATIC
    src/analysis/op_count.cpp
    src/analysis/op_count_tj.cpp
    src/analysis/op_count_mtj.cpp
    src/analysis/op_count_tmtj.cpp
    src/analysis/op_count_mb.cpp
    src/analysis/op_count_mb_n1to5.cpp
    src/analysis/op_count_mb_n6to7.cpp
  )
  target_link_libraries(tmtj_op_count PUBLIC tmtj::tmtj PRIVATE tmtj_warnings)
endif()

if(TMTJ_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(TMTJ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TMTJ_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TMTJ_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------------------------------------
# Installation: headers, the library and a CMake package config (find_package(tmtj)).
include(CMakePackageConfigHelpers)
install(TARGETS tmtj EXPORT tmtjTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS tmtj_warnings EXPORT tmtjTargets)
if(TARGET tmtj_op_count)  # what op_count.hpp's count_law_ops() and op_count_report() link to
  install(TARGETS tmtj_op_count EXPORT tmtjTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/tmtj DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT tmtjTargets NAMESPACE tmtj:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tmtj)
configure_package_config_file(cmake/tmtjConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tmtjConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tmtj)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tmtjConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tmtjConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tmtjConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tmtj)
