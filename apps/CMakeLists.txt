find_package(CLI11 REQUIRED)

add_executable(tmtj_example example/fixed_base_tmtj.cpp)
target_link_libraries(tmtj_example PRIVATE tmtj::tmtj tmtj_warnings)

# The tmtj command: one file per sub-command.
add_executable(tmtj_cli
  tmtj/main.cpp
  tmtj/cmd_run.cpp
  tmtj/cmd_design.cpp
  tmtj/cmd_info.cpp
)
set_target_properties(tmtj_cli PROPERTIES OUTPUT_NAME tmtj)
target_link_libraries(tmtj_cli PRIVATE tmtj_io tmtj_op_count CLI11::CLI11 tmtj_warnings)
target_compile_definitions(tmtj_cli PRIVATE TMTJ_VERSION="${PROJECT_VERSION}"
  TMTJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS tmtj_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
