set(TRUAV_TEST_LIBS truav_common)
truav_test(truav_common_tests
  config_test.cc
  dynamics_test.cc
)
