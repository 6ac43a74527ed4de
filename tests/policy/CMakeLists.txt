
# The committed trained policy as a header, exported at build time (truav-export), for the
# export tests and the benchmark of its forward pass.
set(TRUAV_TEST_POLICY ${PROJECT_SOURCE_DIR}/tests/data/policy.bin)
set(TRUAV_EXPORTED_DIR ${CMAKE_CURRENT_BINARY_DIR}/exported)
add_custom_command(
  OUTPUT ${TRUAV_EXPORTED_DIR}/truav_test_policy.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TRUAV_EXPORTED_DIR}
  COMMAND truav-export --policy ${TRUAV_TEST_POLICY} --namespace truav_test_policy
          --config ${PROJECT_SOURCE_DIR}/configs/default.pbtxt
          --out ${TRUAV_EXPORTED_DIR}/truav_test_policy.h
  DEPENDS truav-export ${TRUAV_TEST_POLICY}
  COMMENT "Exporting tests/data/policy.bin as a header")
add_custom_target(truav_exported_test_policy DEPENDS ${TRUAV_EXPORTED_DIR}/truav_test_policy.h)

if(TRUAV_BUILD_TESTS)
  truav_test(truav_export_tests LIBS truav_policy truav_eval SOURCES export_test.cc)
  add_dependencies(truav_export_tests truav_exported_test_policy)
  target_include_directories(truav_export_tests PRIVATE ${TRUAV_EXPORTED_DIR})
  target_compile_definitions(truav_export_tests PRIVATE TRUAV_TEST_POLICY="${TRUAV_TEST_POLICY}"
                             TRUAV_C_COMPILER="${CMAKE_C_COMPILER}")
endif()
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_export_bench LIBS truav_policy SOURCES export_bench.cc)
  add_dependencies(truav_export_bench truav_exported_test_policy)
  target_include_directories(truav_export_bench PRIVATE ${TRUAV_EXPORTED_DIR})
endif()
