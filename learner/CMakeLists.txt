# truav_learner (namespace truav::learner): what only learning needs: the actor-critic, losses,
# GAE, Adam, PPO and A2C behind one algorithm interface, learner checkpoints, the training loop
# (train.h, over any ExperienceSource) and the run's files (run_recorder.h), and the learner
# process (segments in over DDS, weights and metrics out). truav-learner is its thin main.
add_library(truav_learner STATIC
  init.cc
  adam.cc
  actor_critic.cc
  algorithm.cc
  loss.cc
  segment.cc
  gae.cc
  reward_scaler.cc
  learner.cc
  env_source.cc
  train.cc
  checkpoint.cc
  dds_experience_source.cc
  actors_source.cc
  metrics_csv.cc
  run_recorder.cc
  learner_process.cc
  criterion.cc
  imitation.cc
)
target_link_libraries(truav_learner PUBLIC truav_policy truav_eval truav_dds truav_proc
                      Threads::Threads PRIVATE truav_simd_warnings)
add_executable(truav-learner main.cc)
target_link_libraries(truav-learner PRIVATE truav_learner CLI11::CLI11 truav_warnings)
