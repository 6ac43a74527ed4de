# Distributed-run tests: the actor and learner loops over in-memory channels (loop_test.cc) and
# the programs as real processes over real DDS on loopback (process_test.cc, domains 56-70), and
# secured runs (security_test.cc, domains 71-74); single bad messages against a running unsecured
# run (wire_fault_test.cc, domains 75-77); multi-host runs in network namespaces (netns_test.sh,
# domain 80 inside its own namespaces).
set(TRUAV_DIST_TEST_DEFS
  TRUAV_DIST_TEST_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/small.pbtxt"
  TRUAV_LEARNER_BIN="$<TARGET_FILE:truav-learner>"
  TRUAV_ACTOR_BIN="$<TARGET_FILE:truav-actor>"
  TRUAV_LAUNCH_BIN="$<TARGET_FILE:truav-launch>"
  TRUAV_MONITOR_BIN="$<TARGET_FILE:truav-monitor>"
  TRUAV_DDS_TEST_PEER="$<TARGET_FILE:truav_dds_test_peer>")

truav_test(truav_dist_loop_tests LIBS truav_actor truav_learner truav_proc truav_monitor
           SOURCES loop_test.cc)
target_compile_definitions(truav_dist_loop_tests PRIVATE ${TRUAV_DIST_TEST_DEFS})

# The process tests each run a learner and one or two actors, which keep both cores of a 2-core
# machine busy: one at a time (they may run beside the unit tests), with the secured runs and the
# multi-host scenarios.
truav_test(truav_dist_process_tests LIBS truav_actor truav_learner truav_proc SOURCES process_test.cc
           PROPERTIES RESOURCE_LOCK dist_processes)
target_compile_definitions(truav_dist_process_tests PRIVATE ${TRUAV_DIST_TEST_DEFS})
add_dependencies(truav_dist_process_tests truav-learner truav-actor truav-launch truav-monitor
                 truav_dds_test_peer)

# Each fault test trains for a minute or so with a learner and an actor: one at a time, with the
# process tests.
add_executable(truav_dist_wire_fault_tests wire_fault_test.cc)
target_link_libraries(truav_dist_wire_fault_tests PRIVATE GTest::gtest_main truav_learner truav_proc
                      truav_simd_warnings)
target_compile_definitions(truav_dist_wire_fault_tests PRIVATE ${TRUAV_DIST_TEST_DEFS})
add_dependencies(truav_dist_wire_fault_tests truav-learner truav-actor truav-monitor)
gtest_discover_tests(truav_dist_wire_fault_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     DISCOVERY_TIMEOUT 60 PROPERTIES RESOURCE_LOCK dist_processes)

truav_test(truav_dist_security_tests LIBS truav_actor truav_learner truav_proc SOURCES security_test.cc
           PROPERTIES RESOURCE_LOCK dist_processes)
target_compile_definitions(truav_dist_security_tests PRIVATE ${TRUAV_DIST_TEST_DEFS}
  TRUAV_IDENTITY_SCRIPT="${PROJECT_SOURCE_DIR}/deploy/security/make_identities.sh")
add_dependencies(truav_dist_security_tests truav-learner truav-actor truav-launch truav-monitor)

# Multi-host runs over network namespaces and veth links (root only; skipped otherwise), one
# ctest per scenario, one at a time (each trains with two actors).
# Sanitizer builds run several times slower: deploy/test.sh scales the script's own bounds by
# TRUAV_TIME_SCALE, and ctest's by this.
set(truav_netns_timeout 1200)
if(TRUAV_SANITIZE)
  set(truav_netns_timeout 12000)
endif()
foreach(scenario learn loss partition resume secure)
  add_test(NAME NetnsTest.${scenario}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh $<TARGET_FILE:truav-learner>
                   $<TARGET_FILE:truav-actor> ${scenario}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(NetnsTest.${scenario} PROPERTIES LABELS netns SKIP_RETURN_CODE 77
                       TIMEOUT ${truav_netns_timeout} RESOURCE_LOCK "netns;dist_processes")
endforeach()
