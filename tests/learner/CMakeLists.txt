if(TRUAV_BUILD_TESTS)
  truav_test(truav_learner_tests LIBS truav_learner SOURCES
    adam_test.cc
    checkpoint_test.cc
    gae_test.cc
    gradient_test.cc
    learning_test.cc
    loss_test.cc
    policy_test.cc
    eval_policy_test.cc
  )
endif()
if(TRUAV_BUILD_BENCHMARKS)
  truav_bench(truav_learner_bench LIBS truav_learner SOURCES learner_bench.cc)
endif()
