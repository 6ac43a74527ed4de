if(TRUAV_BUILD_TESTS)
  include(GoogleTest)
endif()

# One test binary per area; gtest_discover_tests registers every TEST with ctest, with the
# PROPERTIES given (e.g. a RESOURCE_LOCK) on each.
# Usage: truav_test(<name> LIBS <libs...> SOURCES <files...> [PROPERTIES <name value...>])
# A test that skips (GTEST_SKIP) fails: ctest's default would report it as skipped and the suite
# as passed, and a test that does not run guards nothing. (The skip expression is replaced by one
# that no test prints, and the skip line is a failure.)
function(truav_test name)
  cmake_parse_arguments(T "" "" "LIBS;SOURCES;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock ${T_LIBS}
                        truav_simd_warnings)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES SKIP_REGULAR_EXPRESSION "^no test of this suite may skip$"
                                  FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ${T_PROPERTIES})
endfunction()

# Google Benchmark binaries: built with the tests, measured by hand or by deploy/bench.sh. Each
# is also a ctest smoke run (label "bench": every benchmark briefly, no timing asserted), so that
# they keep building and running.
function(truav_bench name)
  cmake_parse_arguments(B "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${B_LIBS} truav_simd_warnings)
  add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.01
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name}.smoke PROPERTIES LABELS bench TIMEOUT 300
                       ENVIRONMENT TRUAV_BENCH_MIN_TIME=0.01)
endfunction()

if(TRUAV_BUILD_TESTS)
  # The tree follows .clang-format.
  add_test(NAME FormatCheck COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh)
  set_tests_properties(FormatCheck PROPERTIES LABELS format TIMEOUT 300)
  # Every Python file of the tree passes pyflakes.
  add_test(NAME PyflakesCheck COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pyflakes_check.sh)
  set_tests_properties(PyflakesCheck PROPERTIES LABELS format TIMEOUT 300)
endif()

# Without TRUAV_BUILD_TESTS only the benchmarks (and what they need) are built.
add_subdirectory(common)
add_subdirectory(dds)
if(TRUAV_BUILD_TESTS)
  add_subdirectory(control)
  add_subdirectory(dist)
  add_subdirectory(fuzz)
  add_subdirectory(deploy)   # the experiment pipeline's Python library and data files
  add_subdirectory(python)   # the Python module truav and the PyTorch peer
endif()
add_subdirectory(learner)
add_subdirectory(policy)
