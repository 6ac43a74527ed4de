truav_test(truav_common_tests LIBS truav_common SOURCES
  atomic_file_test.cc
  config_test.cc
  config_rules_test.cc
  dynamics_test.cc
  integrator_test.cc
  tilt_test.cc
  reward_test.cc
  batch_env_test.cc
)

truav_bench(truav_env_bench LIBS truav_common SOURCES env_bench.cc)

truav_test(truav_proc_tests LIBS truav_proc Threads::Threads SOURCES supervisor_test.cc)
