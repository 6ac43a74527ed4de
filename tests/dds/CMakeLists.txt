# DDS transport tests: real Cyclone DDS on loopback (deploy/cyclonedds-local.xml), each test with
# its own domain id and run tag. Domains 20-52 (40-43 with a peer process): Cyclone maps domain d
# to UDP ports from 7400 + 250 d, so these stay below Linux's ephemeral range (32768-60999).
add_executable(truav_dds_test_peer peer.cc)
target_link_libraries(truav_dds_test_peer PRIVATE truav_dds)

if(TRUAV_BUILD_TESTS)
  truav_test(truav_dds_tests LIBS truav_dds SOURCES
    wire_test.cc
    pubsub_test.cc
    crossproc_test.cc
    security_config_test.cc
  )
  target_compile_definitions(truav_dds_tests PRIVATE
    TRUAV_DDS_TEST_PEER="$<TARGET_FILE:truav_dds_test_peer>")
  add_dependencies(truav_dds_tests truav_dds_test_peer)
endif()
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_dds_bench LIBS truav_dds SOURCES dds_bench.cc)
  target_compile_definitions(truav_dds_bench PRIVATE
    TRUAV_DDS_TEST_PEER="$<TARGET_FILE:truav_dds_test_peer>")
  add_dependencies(truav_dds_bench truav_dds_test_peer)
endif()
