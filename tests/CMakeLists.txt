include(GoogleTest)

# One test binary per area; gtest_discover_tests registers every TEST with ctest.
function(truav_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${TRUAV_TEST_LIBS})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(bench)
