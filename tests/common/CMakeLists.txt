if(TRUAV_BUILD_TESTS)
  truav_test(truav_common_tests LIBS truav_sim truav_config SOURCES
    atomic_file_test.cc
    data_files_test.cc
    status_test.cc
    config_test.cc
    config_rules_test.cc
    config_ranges_test.cc
    dynamics_test.cc
    rigid_body_test.cc
    env_spec_test.cc
    integrator_test.cc
    tilt_test.cc
    reward_test.cc
    batch_env_test.cc
    start_pool_test.cc
    disturbances_test.cc
    sim_golden_test.cc
  )
  # The recorded simulator digests (tests/data/sim_golden.txt) are kept per build: floating-point
  # results depend on the compiler, its flags and the instruction set (the test adds the latter).
  set(truav_fingerprint "${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}-${CMAKE_BUILD_TYPE}")
  if(TRUAV_SANITIZE)
    string(APPEND truav_fingerprint "-sanitize-${TRUAV_SANITIZE}")
  endif()
  if(TRUAV_COVERAGE)
    string(APPEND truav_fingerprint "-coverage")
  endif()
  if(NOT TRUAV_NATIVE)
    string(APPEND truav_fingerprint "-generic")
  endif()
  target_compile_definitions(truav_common_tests PRIVATE
                             TRUAV_BUILD_FINGERPRINT="${truav_fingerprint}"
                             TRUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_env_bench LIBS truav_sim SOURCES env_bench.cc)
endif()

if(TRUAV_BUILD_TESTS)
  truav_test(truav_proc_tests LIBS truav_proc Threads::Threads SOURCES supervisor_test.cc)

  # truav-config run as a program.
  truav_test(truav_config_tool_tests LIBS truav_config SOURCES config_tool_test.cc)
  target_compile_definitions(truav_config_tool_tests PRIVATE
                             TRUAV_CONFIG_BIN="$<TARGET_FILE:truav-config>"
                             TRUAV_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(truav_config_tool_tests truav-config)
endif()
