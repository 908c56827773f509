find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room: test_<room>.cpp. Add new files to the list of their room.
function(tmtj_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tmtj::tmtj GTest::gtest GTest::gtest_main tmtj_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Each test carries its executable's name as a label (the native test preset selects by it).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

tmtj_add_test(test_control test_array_exp.cpp test_butterworth.cpp test_laws.cpp test_lu_solver.cpp
               test_tuning.cpp)
target_compile_definitions(test_control PRIVATE TMTJ_EXPECT_LIBMVEC=$<BOOL:${TMTJ_USE_LIBMVEC}>)
tmtj_add_test(test_model test_model.cpp)
tmtj_add_test(test_sim test_trajectory.cpp test_simulator.cpp test_plant.cpp)
tmtj_add_test(test_analysis test_metrics.cpp)
# Heap-allocation checks: this executable replaces malloc, so it stays on its own.
tmtj_add_test(test_realtime test_realtime.cpp alloc_counter.cpp)
tmtj_add_test(test_io test_scenario.cpp test_scenario_mjcf.cpp)
target_link_libraries(test_io PRIVATE tmtj_io)
target_compile_definitions(test_io PRIVATE TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The MuJoCo backend (cmake/TmtjMujoco.cmake): built only when MuJoCo was found.
if(TARGET tmtj_mujoco)
  tmtj_add_test(test_mujoco test_mujoco.cpp test_mujoco_loop.cpp)
  target_link_libraries(test_mujoco PRIVATE tmtj_mujoco)
  target_compile_definitions(test_mujoco PRIVATE TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Heap-allocation checks on MuJoCo (replaces malloc process-wide, like test_realtime).
  tmtj_add_test(test_realtime_mujoco test_realtime_mujoco.cpp alloc_counter.cpp)
  target_link_libraries(test_realtime_mujoco PRIVATE tmtj_mujoco)
  target_compile_definitions(test_realtime_mujoco PRIVATE TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The outputs: claims, CSV, summary.json, figures, report, atomic output directory.
tmtj_add_test(test_outputs test_outputs.cpp)
target_link_libraries(test_outputs PRIVATE tmtj_io)

# Table 11.1 counted: operation counts of every law equal our derived formulas (op_count.hpp,
# src/analysis/op_count*.cpp).
tmtj_add_test(test_op_count test_op_count.cpp)
target_link_libraries(test_op_count PRIVATE tmtj_op_count)

# End to end through the real executable: reproduce, outputs, malformed scenarios, exit codes.
# Needs the tool itself, so it is left out when TMTJ_BUILD_APPS is OFF.
if(TARGET tmtj_cli)
  tmtj_add_test(test_cli test_cli.cpp)
  target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_cli tmtj_cli)
  target_compile_definitions(test_cli PRIVATE TMTJ_CLI="$<TARGET_FILE:tmtj_cli>"
    TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
