# truav_learner: networks, PPO and A2C, the training loop and checkpoints.
add_library(truav_learner STATIC
  rng.cc
  mlp.cc
  init.cc
  normalizer.cc
  adam.cc
  actor_critic.cc
  loss.cc
  policy.cc
  segment.cc
  gae.cc
  reward_scaler.cc
  learner.cc
  env_source.cc
  train.cc
  checkpoint.cc
  policy_controller.cc
  export.cc
)
target_link_libraries(truav_learner PUBLIC truav_common Threads::Threads)
# Eigen stays on one thread: the learner parallelises the update itself (learn.update_threads),
# and the speed figures in the docs are per core.
target_compile_definitions(truav_learner PUBLIC EIGEN_DONT_PARALLELIZE)

# truav-eval: the evaluation tool of common/eval with trained policies added.
add_library(truav_policy_eval STATIC eval_factory.cc)
target_link_libraries(truav_policy_eval PUBLIC truav_learner truav_eval)
add_executable(truav-eval eval_main.cc)
target_link_libraries(truav-eval PRIVATE truav_policy_eval)
# truav-export: a trained policy as a dependency-free C++17 header for flight software.
add_executable(truav-export export_main.cc)
target_link_libraries(truav-export PRIVATE truav_learner CLI11::CLI11 spdlog::spdlog)
add_subdirectory(dist)
