truav_test(truav_control_tests LIBS truav_control truav_eval SOURCES
  allocation_test.cc
  pid_controller_test.cc
  mpc_controller_test.cc
  feasibility_test.cc
  eval_test.cc
)
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_mpc_bench LIBS truav_control SOURCES mpc_bench.cc)
endif()
