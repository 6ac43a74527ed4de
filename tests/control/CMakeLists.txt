truav_test(truav_control_tests LIBS truav_control truav_eval SOURCES
  allocation_test.cc
  pid_controller_test.cc
  eval_test.cc
)
