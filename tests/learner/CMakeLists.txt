if(TRUAV_BUILD_TESTS)
  truav_test(truav_learner_tests LIBS truav_learner SOURCES
    adam_test.cc
    adaptive_lr_test.cc
    checkpoint_test.cc
    compat_test.cc
    gae_test.cc
    gamma_ramp_test.cc
    learner_gae_test.cc
    reward_scaler_test.cc
    gradient_test.cc
    imitation_test.cc
    learning_test.cc
    loss_test.cc
    policy_test.cc
    eval_policy_test.cc
    run_recorder_test.cc
  )
  # The writer of tests/data/compat/v<N>/ (see its header and tests/data/compat/README.md).
  add_executable(truav-compat-data compat_data_main.cc)
  target_link_libraries(truav-compat-data PRIVATE truav_learner CLI11::CLI11 truav_warnings)
endif()
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_learner_bench LIBS truav_learner SOURCES learner_bench.cc)
endif()
