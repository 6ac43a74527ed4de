truav_test(truav_common_tests LIBS truav_common SOURCES
  config_test.cc
  dynamics_test.cc
)
